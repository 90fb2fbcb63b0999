//! Weighted pseudo-inverse allocation over any thruster bank (extended-thrust form of eqs
//! 4.65-4.69 for the steerable azimuths, one column per fixed-direction thruster).

use nalgebra::{DMatrix, Vector3};

use crate::actuator::{ThrusterSpec, config_column};
use crate::error::{MarineError, Result};

/// Minimum-norm allocation `tau -> (f, alpha)`, computed once for a fixed layout.
///
/// Fixed-direction thrusters (main, tunnel, non-steerable azimuth) contribute one column
/// `[cos a; sin a; l_x sin a - l_y cos a]`; each steerable azimuth contributes two
/// extended-thrust columns `[1; 0; -l_y]`, `[0; 1; l_x]` (eq 4.67). The extended thrust is
/// `t = W A^T (A W A^T)^-1 tau`, `W = diag(f_max,i^2)` (so large thrusters take more), then
/// `alpha_i = atan2(t_y,i, t_x,i)`, `f_i = |t_i|` (eq 4.69); finally every thrust is saturated
/// to its limits (the pseudo-inverse does not know them).
#[derive(Debug, Clone, PartialEq)]
pub struct PinvAllocator {
    /// Per thruster, in order.
    lanes: Vec<Lane>,
    /// Whether any thruster is steerable.
    steerable: bool,
}

/// One thruster of [`PinvAllocator`]: its rows of the (n_ext x 3) weighted pseudo-inverse (the
/// second only for a steerable azimuth), whether it is steerable, its thrust limits and fixed angle.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lane {
    rows: [[f64; 3]; 2],
    steer: bool,
    f_min: f64,
    f_max: f64,
    alpha_fixed: f64,
}

/// `x_0 + x_1 + ...` of `terms` summed left to right from the first term (not from 0): the
/// order and start of nalgebra's general matrix product (`gemv`: `y = a_0 b_0`, then
/// `y = a_j b_j + y`), so the products below equal those of `DMatrix` bit for bit, also in the
/// sign of an exact zero.
fn dot_from_first(terms: impl Iterator<Item = f64>) -> f64 {
    let mut terms = terms;
    let first = terms.next().unwrap_or(0.0);
    terms.fold(first, |y, p| p + y)
}

/// `A W A^T` (3 x 3, `[i][l]`) of the columns `cols` of `A` (3 x m) and `W = diag(w)` (m x m),
/// computed as nalgebra's `(&a * &wm) * a.transpose()` with dense `DMatrix`es (every product
/// term, including the off-diagonal zeros of `W`, in the same order), without the matrices.
fn a_w_at(cols: &[Vector3<f64>], w: &[f64]) -> [[f64; 3]; 3] {
    let m = cols.len();
    let wm = |j: usize, k: usize| if j == k { w[j] } else { 0.0 };
    // (A W)[i][k], stored by column k
    let aw: Vec<[f64; 3]> =
        (0..m).map(|k| std::array::from_fn(|i| dot_from_first((0..m).map(|j| cols[j][i] * wm(j, k))))).collect();
    std::array::from_fn(|i| std::array::from_fn(|l| dot_from_first((0..m).map(|j| aw[j][i] * cols[j][l]))))
}

/// `W A^T (A W A^T)^-1` (m x 3, row `j`) as nalgebra's `(&wm * a.transpose()) * inv` with dense
/// `DMatrix`es (same terms, same order).
fn w_at_inv(cols: &[Vector3<f64>], w: &[f64], inv: &DMatrix<f64>) -> Vec<[f64; 3]> {
    let m = cols.len();
    let wm = |j: usize, k: usize| if j == k { w[j] } else { 0.0 };
    (0..m)
        .map(|j| {
            let wat: [f64; 3] = std::array::from_fn(|l| dot_from_first((0..m).map(|k| wm(j, k) * cols[k][l])));
            std::array::from_fn(|l| dot_from_first((0..3).map(|k| wat[k] * inv[(k, l)])))
        })
        .collect()
}

impl PinvAllocator {
    /// Builds the allocator; the layout must span surge, sway and yaw.
    pub fn new(specs: &[ThrusterSpec]) -> Result<Self> {
        // at most two columns per thruster (a steerable one has two): sized once, no regrowth
        let mut cols: Vec<Vector3<f64>> = Vec::with_capacity(2 * specs.len());
        let mut w = Vec::with_capacity(2 * specs.len());
        let mut map = Vec::with_capacity(specs.len());
        for s in specs {
            map.push((cols.len(), s.steerable()));
            let wi = s.f_max.abs().max(s.f_min.abs()).powi(2);
            if s.steerable() {
                cols.push(Vector3::new(1.0, 0.0, -s.l_y));
                cols.push(Vector3::new(0.0, 1.0, s.l_x));
                w.push(wi);
                w.push(wi);
            } else {
                cols.push(config_column(s.alpha0, s.l_x, s.l_y));
                w.push(wi);
            }
        }
        let awa = a_w_at(&cols, &w);
        let awa = DMatrix::from_fn(3, 3, |i, l| awa[i][l]);
        let inv =
            awa.clone().try_inverse().filter(|_| awa.determinant().abs() > 1e-12 * awa.amax().powi(3)).ok_or_else(
                || {
                    MarineError::config(
                        "thrusters",
                        "a layout of rank < 3",
                        "thrusters able to produce surge, sway and yaw (A W A^T invertible)",
                    )
                },
            )?;
        let pinv = w_at_inv(&cols, &w, &inv);
        let row = |j: usize| pinv[j];
        let lanes: Vec<Lane> = map
            .iter()
            .zip(specs)
            .map(|(&(j, steer), s)| Lane {
                rows: [row(j), if steer { row(j + 1) } else { [0.0; 3] }],
                steer,
                f_min: s.f_min,
                f_max: s.f_max,
                alpha_fixed: s.alpha0,
            })
            .collect();
        Ok(Self { steerable: lanes.iter().any(|l| l.steer), lanes })
    }

    /// Number of thrusters.
    pub fn len(&self) -> usize {
        self.lanes.len()
    }

    /// Always false (the layout spans three DOFs).
    pub fn is_empty(&self) -> bool {
        self.lanes.is_empty()
    }

    /// Whether a thruster is steerable (then [`PinvAllocator::allocate`] keeps the previous
    /// angle in `alpha` at (almost) no demand; otherwise it writes every angle).
    pub fn has_steerable(&self) -> bool {
        self.steerable
    }

    /// Allocates `tau` (N, N, N m) into thrusts `f` and angles `alpha` (steerable azimuths keep
    /// their previous angle in `alpha` when their demanded thrust is below 1e-9 f_max).
    /// `f` and `alpha` have one entry per thruster (extra entries are left alone).
    pub fn allocate(&self, tau: &Vector3<f64>, f: &mut [f64], alpha: &mut [f64]) {
        let t = |p: &[f64; 3]| p[0] * tau[0] + p[1] * tau[1] + p[2] * tau[2];
        for ((lane, f), alpha) in self.lanes.iter().zip(f.iter_mut()).zip(alpha.iter_mut()) {
            if lane.steer {
                let (tx, ty) = (t(&lane.rows[0]), t(&lane.rows[1]));
                let mag = tx.hypot(ty);
                if mag > 1e-9 * lane.f_max.abs() {
                    *alpha = ty.atan2(tx);
                }
                *f = mag.clamp(lane.f_min, lane.f_max);
            } else {
                *alpha = lane.alpha_fixed;
                *f = t(&lane.rows[0]).clamp(lane.f_min, lane.f_max);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ThrusterBank;

    /// The dense `DMatrix` products the helpers replace: `(A W A^T, W A^T (A W A^T)^-1)`.
    fn dense(cols: &[Vector3<f64>], w: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let a = DMatrix::from_fn(3, cols.len(), |i, j| cols[j][i]);
        let wm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(w.to_vec()));
        let awa = &a * &wm * a.transpose();
        let inv = awa.clone().try_inverse().unwrap();
        (awa, &wm * a.transpose() * inv)
    }

    fn bits_equal(cols: &[Vector3<f64>], w: &[f64]) {
        let (awa_ref, pinv_ref) = dense(cols, w);
        let awa = a_w_at(cols, w);
        for i in 0..3 {
            for l in 0..3 {
                assert_eq!(awa[i][l].to_bits(), awa_ref[(i, l)].to_bits(), "A W A^T [{i}][{l}]");
            }
        }
        let pinv = w_at_inv(cols, w, &awa_ref.clone().try_inverse().unwrap());
        for (j, row) in pinv.iter().enumerate() {
            for l in 0..3 {
                assert_eq!(row[l].to_bits(), pinv_ref[(j, l)].to_bits(), "pinv [{j}][{l}]");
            }
        }
    }

    #[test]
    fn the_products_equal_nalgebras_dense_products_bit_for_bit() {
        // the columns of the built-in banks (steerable azimuths: two extended-thrust columns)
        for bank in [
            ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap(),
            ThrusterBank::cybership3().unwrap(),
            ThrusterBank::osv().unwrap(),
        ] {
            let (mut cols, mut w) = (Vec::new(), Vec::new());
            for s in bank.specs() {
                let wi = s.f_max.abs().max(s.f_min.abs()).powi(2);
                if s.steerable() {
                    cols.extend([Vector3::new(1.0, 0.0, -s.l_y), Vector3::new(0.0, 1.0, s.l_x)]);
                    w.extend([wi, wi]);
                } else {
                    cols.push(config_column(s.alpha0, s.l_x, s.l_y));
                    w.push(wi);
                }
            }
            bits_equal(&cols, &w);
        }
        // signed zeros (an azimuth on the centre line gives -0.0), negative entries and weights
        // over many orders of magnitude: the sums' order shows in the last bits here
        let cols = [
            Vector3::new(1.0, 0.0, -0.0),
            Vector3::new(0.0, 1.0, -0.0),
            Vector3::new(-0.3, -0.7, -12.5),
            Vector3::new(-0.0, -1.0, -0.0),
            Vector3::new(0.6, -0.8, 31.0),
            Vector3::new(1.0 / 3.0, 0.1, -7.0 / 9.0),
        ];
        bits_equal(&cols, &[4e10, 4e10, 1e6, 2.5e9, 3.3e7, 1.7e11]);
    }
}
