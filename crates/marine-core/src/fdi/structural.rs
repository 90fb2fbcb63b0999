//! Detectability / isolability analysis (thesis Sec 4.5.2, Tables 4.2-4.4) computed from a
//! fault-to-residual (or fault-to-alarm) signature matrix.
//!
//! A fault f_j is **detectable** when column j of the signature matrix is nonzero; f_i and f_j are
//! **structurally isolable** when their Boolean columns differ; they are **directionally isolable**
//! when their numeric columns are not collinear (the residual vector points along the column for a
//! single fault, whatever its size or sign). For the parity residual `r = T_bar f / (s + a)` the
//! signature is `T_bar` itself: structurally only the pairs {1,2}, {3,4}, {5,6} are separated
//! (Table 4.3), while with the alarm vector of Table 4.4 only f5 and f6 stay confused (the
//! thesis' non-isolability of the azimuth thrusters); directionally all six are isolable for
//! the chosen geometry (see [`super::config::supply_six_thrusters`]).

use nalgebra::DMatrix;

/// Result of [`analyse`].
#[derive(Debug, Clone, PartialEq)]
pub struct StructuralReport {
    /// Boolean dependency matrix (rows residuals/alarms, columns faults).
    pub dependency: DMatrix<bool>,
    /// Detectable faults (nonzero column).
    pub detectable: Vec<bool>,
    /// Classes of faults with identical Boolean signatures (each sorted, zero-based): a class with
    /// more than one member is not structurally isolable.
    pub classes: Vec<Vec<usize>>,
    /// Pairs (i, j), i < j, whose numeric columns are collinear within `sin_tol` (not directionally isolable).
    pub collinear: Vec<(usize, usize)>,
}

/// The relative dependency tolerance of [`analyse`] when none is given (the binding's `None`).
pub const REL_TOL: f64 = 1e-9;
/// The collinearity sine tolerance of [`analyse`] when none is given (the binding's `None`).
pub const SIN_TOL: f64 = 1e-6;

/// Analyses signature matrix `s` (residuals x faults): entries with `|s_ij| > rel_tol * max_i |s_ij|`
/// count as dependencies; columns whose angle has `|sin| <= sin_tol` count as collinear (the sine
/// comes from `1 - cos^2`, so use `sin_tol >= 1e-7`).
pub fn analyse(s: &DMatrix<f64>, rel_tol: f64, sin_tol: f64) -> StructuralReport {
    let (nr, nf) = s.shape();
    let dependency = DMatrix::from_fn(nr, nf, |r, j| {
        let cmax = s.column(j).amax();
        s[(r, j)].abs() > rel_tol * cmax && cmax > 0.0
    });
    let detectable: Vec<bool> = (0..nf).map(|j| dependency.column(j).iter().any(|&b| b)).collect();
    let mut classes: Vec<Vec<usize>> = vec![];
    for j in 0..nf {
        if let Some(c) = classes.iter_mut().find(|c| dependency.column(c[0]) == dependency.column(j)) {
            c.push(j);
        } else {
            classes.push(vec![j]);
        }
    }
    let mut collinear = vec![];
    for i in 0..nf {
        for j in i + 1..nf {
            let (a, b) = (s.column(i), s.column(j));
            let (na, nb) = (a.norm(), b.norm());
            if na == 0.0 || nb == 0.0 {
                collinear.push((i, j));
                continue;
            }
            let cos = (a.dot(&b) / (na * nb)).clamp(-1.0, 1.0);
            if (1.0 - cos * cos).max(0.0).sqrt() <= sin_tol {
                collinear.push((i, j));
            }
        }
    }
    StructuralReport { dependency, detectable, classes, collinear }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::config::supply_six_thrusters;
    use crate::fdi::isolation::TABLE_4_4;

    #[test]
    fn parity_signature_separates_the_pairs_only_structurally() {
        let t = supply_six_thrusters().t_bar;
        let rep = analyse(&DMatrix::from_column_slice(3, 6, t.as_slice()), 1e-12, 1e-6);
        assert!(rep.detectable.iter().all(|&d| d));
        assert_eq!(rep.classes, vec![vec![0, 1], vec![2, 3], vec![4, 5]]);
        assert!(rep.collinear.is_empty());
    }

    #[test]
    fn table_4_4_leaves_f5_f6_non_isolable() {
        let s = DMatrix::from_fn(5, 6, |r, j| if TABLE_4_4[r][j] { 1.0 } else { 0.0 });
        let rep = analyse(&s, 0.5, 1e-6);
        assert_eq!(rep.classes, vec![vec![0], vec![1], vec![2], vec![3], vec![4, 5]]);
        assert_eq!(rep.collinear, vec![(4, 5)]);
    }
}
