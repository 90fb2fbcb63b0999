//! [`HydroData`]: a validated, dimensional hydrodynamic database (see the module conventions).
//!
//! Layout: matrices are 6x6 `[influenced DOF i][radiating DOF j]` (row-major when flattened),
//! one per frequency; excitation and drift are `[frequency][heading][DOF]`.
//!
//! Validation (every check names the field and the value):
//! * `omega`: 1..=[`MAX_FREQUENCIES`] values, finite, > 0, strictly increasing;
//! * `heading`: 1..=[`MAX_HEADINGS`] values in `[0, 2 pi)`, strictly increasing;
//! * sizes are checked against `(n_omega, n_heading)` before anything is allocated;
//! * A(w), A(inf) and B(w) symmetric: `|X_ij - X_ji| <= tol.symmetry * s_ij`, with the pair scale
//!   `s_ij = max over w of sqrt(|X_ii X_jj|)` (dimensionally consistent for mixed DOF pairs);
//! * diagonal damping not negative: `B_ii(w) >= -tol.negative_damping * max_w |B_ii|`;
//! * the rigid-body mass matrix symmetric and positive definite, `M_RB + A(inf)` positive definite;
//! * excitation and drift finite, one value per (frequency, heading, DOF): a missing heading is
//!   a size error naming the expected shape.

use std::f64::consts::TAU;

use nalgebra::{Complex, Matrix3, Matrix6, Vector3, Vector6};

use crate::error::{MarineError, Result, check};
use crate::quaternion::hmtrx;

/// DOF names in the project's order (Fossen/SNAME).
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
/// Cap on the number of frequencies of a database.
pub const MAX_FREQUENCIES: usize = 4096;
/// Cap on the number of headings of a database.
pub const MAX_HEADINGS: usize = 720;

/// Tolerances of the consistency checks (relative, see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Allowed asymmetry of A and B relative to the pair scale (default 0.05: coarse BEM meshes give 1-2 %).
    pub symmetry: f64,
    /// Allowed negative diagonal damping relative to the largest |B_ii| (default 1e-6).
    pub negative_damping: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { symmetry: 5e-2, negative_damping: 1e-6 }
    }
}

/// Rigid-body mass properties about the reference point's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of gravity relative to the reference point, body axes, m.
    pub r_g: Vector3<f64>,
    /// Inertia tensor about the CG, body axes, kg m^2.
    pub inertia_cg: Matrix3<f64>,
}

impl MassProperties {
    /// `M_RB = H(r_g)^T blockdiag(m I, I_g) H(r_g)` at the reference point (Fossen 2021 eq 3.47).
    pub fn m_rb(&self) -> Result<Matrix6<f64>> {
        check::positive("mass", self.mass)?;
        check::all_finite("r_g", self.r_g.as_slice())?;
        check::all_finite("inertia_cg", self.inertia_cg.as_slice())?;
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia_cg);
        let h = hmtrx(&self.r_g);
        let m = h.transpose() * m * h;
        check_spd("inertia_cg", &m)?;
        Ok(m)
    }
}

/// Raw, flattened input of [`HydroData::new`] (the readers fill it).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HydroInput {
    /// Angular frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Wave headings (from, relative to the bow, clockwise), rad.
    pub heading: Vec<f64>,
    /// A(w), `n_omega * 36`, kg, kg m, kg m^2.
    pub added_mass: Vec<f64>,
    /// B(w), `n_omega * 36`, kg/s, ...
    pub damping: Vec<f64>,
    /// A(inf), 36 values.
    pub added_mass_inf: Vec<f64>,
    /// Hydrostatic (restoring) stiffness C, 36 values, N/m, N, N m.
    pub hydrostatic: Vec<f64>,
    /// Rigid-body mass matrix at the reference point, 36 values.
    pub m_rb: Vec<f64>,
    /// Excitation (Froude-Krylov + diffraction) per m amplitude, real part, `n_omega * n_heading * 6`.
    pub excitation_re: Vec<f64>,
    /// Imaginary part of the excitation.
    pub excitation_im: Vec<f64>,
    /// Mean drift force per m^2 amplitude, `n_omega * n_heading * 6` (empty: absent).
    pub drift: Vec<f64>,
    /// Water density, kg/m^3.
    pub rho: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// Water depth, m (`inf` = deep water).
    pub depth: f64,
    /// Reference point of all moments, body axes (z down) relative to the source's origin, m.
    pub reference_point: [f64; 3],
}

/// A validated hydrodynamic database (SI, dimensional, project conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct HydroData {
    omega: Vec<f64>,
    heading: Vec<f64>,
    added_mass: Vec<Matrix6<f64>>,
    damping: Vec<Matrix6<f64>>,
    added_mass_inf: Matrix6<f64>,
    hydrostatic: Matrix6<f64>,
    m_rb: Matrix6<f64>,
    excitation: Vec<Vector6<Complex<f64>>>,
    drift: Option<Vec<Vector6<f64>>>,
    rho: f64,
    g: f64,
    depth: f64,
    reference_point: Vector3<f64>,
}

fn mat6(field: &str, v: &[f64]) -> Result<Matrix6<f64>> {
    check::len(field, v.len(), 36)?;
    check::all_finite(field, v)?;
    Ok(Matrix6::from_row_slice(v))
}

fn check_spd(field: &str, m: &Matrix6<f64>) -> Result<()> {
    let asym = (m - m.transpose()).abs().max();
    if asym > 1e-9 * m.abs().max() {
        return Err(MarineError::config(field, format!("asymmetry {asym:e}"), "a symmetric matrix"));
    }
    if m.cholesky().is_none() {
        let eig = m.symmetric_eigenvalues().min();
        return Err(MarineError::config(field, format!("smallest eigenvalue {eig:e}"), "a positive definite matrix"));
    }
    Ok(())
}

fn check_symmetric(field: &str, mats: &[&Matrix6<f64>], tol: f64) -> Result<()> {
    for i in 0..6 {
        for j in (i + 1)..6 {
            let s = mats.iter().map(|m| (m[(i, i)] * m[(j, j)]).abs().sqrt()).fold(0.0, f64::max);
            for (k, m) in mats.iter().enumerate() {
                let d = (m[(i, j)] - m[(j, i)]).abs();
                if d > tol * s && d > 0.0 {
                    return Err(MarineError::config(
                        format!("{field}[{k}][{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
                        format!("{} vs transpose {}", m[(i, j)], m[(j, i)]),
                        format!("a symmetric matrix within {tol} of the pair scale {s:e}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

impl HydroData {
    /// Validates `input` (see the module doc) into a database.
    pub fn new(input: &HydroInput, tol: &Tolerances) -> Result<Self> {
        check::positive("tolerance.symmetry", tol.symmetry)?;
        check::non_negative("tolerance.negative_damping", tol.negative_damping)?;
        let nw = input.omega.len();
        let nh = input.heading.len();
        if nw == 0 || nw > MAX_FREQUENCIES {
            return Err(MarineError::config("omega", format!("{nw} frequencies"), format!("1..={MAX_FREQUENCIES}")));
        }
        if nh == 0 || nh > MAX_HEADINGS {
            return Err(MarineError::config("heading", format!("{nh} headings"), format!("1..={MAX_HEADINGS}")));
        }
        check::increasing("omega", &input.omega)?;
        for (i, &w) in input.omega.iter().enumerate() {
            check::positive(&format!("omega[{i}]"), w)?;
        }
        check::increasing("heading", &input.heading)?;
        for (i, &h) in input.heading.iter().enumerate() {
            if !(0.0..TAU).contains(&h) {
                return Err(MarineError::config(format!("heading[{i}]"), h, "a heading in [0, 2 pi) rad"));
            }
        }
        let shape = |what: &str, got: usize, per: usize| -> Result<()> {
            if got == nw * per {
                Ok(())
            } else {
                let dims = if per == 36 { format!("({nw}, 6, 6)") } else { format!("({nw}, {nh}, 6)") };
                Err(MarineError::config(what, format!("{got} values"), format!("shape {dims} = {} values", nw * per)))
            }
        };
        shape("added_mass", input.added_mass.len(), 36)?;
        shape("damping", input.damping.len(), 36)?;
        shape("excitation_re", input.excitation_re.len(), nh * 6)?;
        shape("excitation_im", input.excitation_im.len(), nh * 6)?;
        if !input.drift.is_empty() {
            shape("drift", input.drift.len(), nh * 6)?;
        }
        check::all_finite("added_mass", &input.added_mass)?;
        check::all_finite("damping", &input.damping)?;
        check::all_finite("excitation_re", &input.excitation_re)?;
        check::all_finite("excitation_im", &input.excitation_im)?;
        check::all_finite("drift", &input.drift)?;
        check::positive("rho", input.rho)?;
        check::positive("g", input.g)?;
        if input.depth.is_nan() || input.depth <= 0.0 {
            return Err(MarineError::config("depth", input.depth, "a depth > 0 m (inf = deep water)"));
        }
        check::all_finite("reference_point", &input.reference_point)?;
        let added_mass: Vec<Matrix6<f64>> = input.added_mass.chunks_exact(36).map(Matrix6::from_row_slice).collect();
        let damping: Vec<Matrix6<f64>> = input.damping.chunks_exact(36).map(Matrix6::from_row_slice).collect();
        let added_mass_inf = mat6("added_mass_inf", &input.added_mass_inf)?;
        let hydrostatic = mat6("hydrostatic", &input.hydrostatic)?;
        let m_rb = mat6("m_rb", &input.m_rb)?;
        check_spd("m_rb", &m_rb)?;
        let mut all_a: Vec<&Matrix6<f64>> = added_mass.iter().collect();
        all_a.push(&added_mass_inf);
        check_symmetric("added_mass", &all_a, tol.symmetry)?;
        check_symmetric("damping", &damping.iter().collect::<Vec<_>>(), tol.symmetry)?;
        for d in 0..6 {
            let bmax = damping.iter().map(|b| b[(d, d)].abs()).fold(0.0, f64::max);
            if let Some(k) = damping.iter().position(|b| b[(d, d)] < -tol.negative_damping * bmax) {
                return Err(MarineError::config(
                    format!("damping[{k}][{n}][{n}]", n = DOF_NAMES[d]),
                    damping[k][(d, d)],
                    format!("a diagonal damping >= 0 (omega = {} rad/s)", input.omega[k]),
                ));
            }
        }
        let m_total = m_rb + added_mass_inf;
        if m_total.cholesky().is_none() {
            return Err(MarineError::config(
                "added_mass_inf",
                format!("M_RB + A(inf) smallest eigenvalue {:e}", m_total.symmetric_eigenvalues().min()),
                "M_RB + A(inf) positive definite",
            ));
        }
        let excitation = input
            .excitation_re
            .chunks_exact(6)
            .zip(input.excitation_im.chunks_exact(6))
            .map(|(re, im)| Vector6::from_fn(|i, _| Complex::new(re[i], im[i])))
            .collect();
        let drift = if input.drift.is_empty() {
            None
        } else {
            Some(input.drift.chunks_exact(6).map(Vector6::from_column_slice).collect())
        };
        Ok(Self {
            omega: input.omega.clone(),
            heading: input.heading.clone(),
            added_mass,
            damping,
            added_mass_inf,
            hydrostatic,
            m_rb,
            excitation,
            drift,
            rho: input.rho,
            g: input.g,
            depth: input.depth,
            reference_point: Vector3::from_column_slice(&input.reference_point),
        })
    }

    /// Frequencies, rad/s.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }
    /// Headings (from, relative to the bow, clockwise), rad.
    pub fn heading(&self) -> &[f64] {
        &self.heading
    }
    /// A(w_k).
    pub fn added_mass(&self) -> &[Matrix6<f64>] {
        &self.added_mass
    }
    /// B(w_k).
    pub fn damping(&self) -> &[Matrix6<f64>] {
        &self.damping
    }
    /// A(inf).
    pub fn added_mass_inf(&self) -> &Matrix6<f64> {
        &self.added_mass_inf
    }
    /// Hydrostatic stiffness C.
    pub fn hydrostatic(&self) -> &Matrix6<f64> {
        &self.hydrostatic
    }
    /// Rigid-body mass matrix at the reference point.
    pub fn m_rb(&self) -> &Matrix6<f64> {
        &self.m_rb
    }
    /// Excitation per m amplitude at (frequency index, heading index).
    pub fn excitation(&self, iw: usize, ih: usize) -> &Vector6<Complex<f64>> {
        &self.excitation[iw * self.heading.len() + ih]
    }
    /// Mean drift per m^2 amplitude at (frequency index, heading index), if present.
    pub fn drift(&self, iw: usize, ih: usize) -> Option<&Vector6<f64>> {
        self.drift.as_ref().map(|d| &d[iw * self.heading.len() + ih])
    }
    /// Whether mean drift coefficients are present.
    pub fn has_drift(&self) -> bool {
        self.drift.is_some()
    }
    /// Water density, kg/m^3.
    pub fn rho(&self) -> f64 {
        self.rho
    }
    /// Gravity, m/s^2.
    pub fn g(&self) -> f64 {
        self.g
    }
    /// Water depth, m (inf = deep).
    pub fn depth(&self) -> f64 {
        self.depth
    }
    /// Reference point, m.
    pub fn reference_point(&self) -> &Vector3<f64> {
        &self.reference_point
    }

    /// Bracketing indices and weight for `w` on the frequency grid (`None` outside).
    fn bracket_omega(&self, w: f64) -> Option<(usize, usize, f64)> {
        let n = self.omega.len();
        if !(w >= self.omega[0] && w <= self.omega[n - 1]) {
            return None;
        }
        if n == 1 {
            return Some((0, 0, 0.0));
        }
        let i = self.omega.partition_point(|&x| x <= w).clamp(1, n - 1);
        let t = (w - self.omega[i - 1]) / (self.omega[i] - self.omega[i - 1]);
        Some((i - 1, i, t))
    }

    /// Bracketing heading indices and weight, wrapping around 2 pi.
    fn bracket_heading(&self, h: f64) -> (usize, usize, f64) {
        let n = self.heading.len();
        let h = h.rem_euclid(TAU);
        if n == 1 {
            return (0, 0, 0.0);
        }
        let i = self.heading.partition_point(|&x| x <= h);
        let (lo, hi) = if i == 0 || i == n { (n - 1, 0) } else { (i - 1, i) };
        let mut span = self.heading[hi] - self.heading[lo];
        let mut d = h - self.heading[lo];
        if span <= 0.0 {
            span += TAU;
        }
        if d < 0.0 {
            d += TAU;
        }
        (lo, hi, d / span)
    }

    /// A(w), B(w) linearly interpolated in frequency; `None` outside the grid.
    pub fn radiation_at(&self, w: f64) -> Option<(Matrix6<f64>, Matrix6<f64>)> {
        let (i, j, t) = self.bracket_omega(w)?;
        let a = self.added_mass[i] * (1.0 - t) + self.added_mass[j] * t;
        let b = self.damping[i] * (1.0 - t) + self.damping[j] * t;
        Some((a, b))
    }

    /// Excitation per m amplitude (and mean drift per m^2, zero if absent), bilinear in
    /// frequency and heading (real and imaginary parts); `None` outside the frequency grid.
    pub fn excitation_at(&self, w: f64, heading: f64) -> Option<(Vector6<Complex<f64>>, Vector6<f64>)> {
        let (i, j, t) = self.bracket_omega(w)?;
        let (a, b, s) = self.bracket_heading(heading);
        let f = |iw: usize, ih: usize| self.excitation[iw * self.heading.len() + ih];
        let x = (f(i, a) * Complex::from(1.0 - s) + f(i, b) * Complex::from(s)) * Complex::from(1.0 - t)
            + (f(j, a) * Complex::from(1.0 - s) + f(j, b) * Complex::from(s)) * Complex::from(t);
        let d = match &self.drift {
            None => Vector6::zeros(),
            Some(dr) => {
                let g = |iw: usize, ih: usize| dr[iw * self.heading.len() + ih];
                (g(i, a) * (1.0 - s) + g(i, b) * s) * (1.0 - t) + (g(j, a) * (1.0 - s) + g(j, b) * s) * t
            }
        };
        Some((x, d))
    }

    /// Frequency-domain motion RAO per m amplitude at frequency index `iw`, heading index `ih`:
    /// the solution of `(-w^2 (M_RB + A(w)) + i w (B(w) + d_lin) + C) x = F(w)` (time factor
    /// `e^{+i w t}`; the issue's `- i w B` is the same equation in the `e^{-i w t}` convention).
    pub fn motion_rao(&self, iw: usize, ih: usize, d_lin: &Matrix6<f64>) -> Result<Vector6<Complex<f64>>> {
        let w = self.omega[iw];
        let f = self.excitation(iw, ih);
        solve_rao(w, &(self.m_rb + self.added_mass[iw]), &(self.damping[iw] + d_lin), &self.hydrostatic, f)
    }
}

/// Solves `(-w^2 M + i w B + C) x = f` for complex `x`.
pub fn solve_rao(
    w: f64,
    m: &Matrix6<f64>,
    b: &Matrix6<f64>,
    c: &Matrix6<f64>,
    f: &Vector6<Complex<f64>>,
) -> Result<Vector6<Complex<f64>>> {
    let z: Matrix6<Complex<f64>> = Matrix6::from_fn(|i, j| Complex::new(-w * w * m[(i, j)] + c[(i, j)], w * b[(i, j)]));
    z.lu()
        .solve(f)
        .ok_or_else(|| MarineError::numerical("hydro.motion_rao", format!("singular impedance at w = {w} rad/s")))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small consistent database (see memory tests for the kernel); sizes only matter here.
    pub(crate) fn tiny_input() -> HydroInput {
        let omega = vec![0.5, 1.0, 1.5];
        let heading = vec![0.0, std::f64::consts::PI];
        let mut a = Vec::new();
        let mut b = Vec::new();
        for &w in &omega {
            let am = Matrix6::from_diagonal(&Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0)) * (1.0 + 0.1 / w);
            let bm = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 1.0, 1.0, 1.0)) * w;
            a.extend(am.transpose().iter());
            b.extend(bm.transpose().iter());
        }
        let eye: Vec<f64> = Matrix6::<f64>::identity().iter().copied().collect();
        HydroInput {
            excitation_re: vec![1.0; 36],
            excitation_im: vec![0.0; 36],
            omega,
            heading,
            added_mass: a,
            damping: b,
            added_mass_inf: eye.clone(),
            hydrostatic: eye.clone(),
            m_rb: eye,
            drift: Vec::new(),
            rho: 1025.0,
            g: 9.81,
            depth: f64::INFINITY,
            reference_point: [0.0; 3],
        }
    }

    fn err(input: &HydroInput) -> String {
        HydroData::new(input, &Tolerances::default()).unwrap_err().to_string()
    }

    #[test]
    fn valid_input_is_accepted_and_interpolated() {
        let d = HydroData::new(&tiny_input(), &Tolerances::default()).unwrap();
        let (a, _) = d.radiation_at(0.75).unwrap();
        // linear between 1 + 0.2 and 1 + 0.1 (surge)
        assert!((a[(0, 0)] - 0.5 * (1.2 + 1.1)).abs() < 1e-12);
        assert!(d.radiation_at(0.4).is_none());
        // heading wrap: pi/2 sits halfway between 0 and pi; 3 pi/2 halfway between pi and 2 pi
        let (f, _) = d.excitation_at(1.0, 1.5 * std::f64::consts::PI).unwrap();
        assert!((f[2].re - 1.0).abs() < 1e-12);
    }

    #[test]
    fn non_monotone_frequencies_are_rejected() {
        let mut i = tiny_input();
        i.omega = vec![0.5, 1.5, 1.0];
        assert!(err(&i).contains("omega[2]"), "{}", err(&i));
    }

    #[test]
    fn asymmetric_added_mass_is_rejected_with_the_pair() {
        let mut i = tiny_input();
        i.added_mass[36 + 2] = 0.5; // A[1][0][2] surge-heave, transpose 0
        let e = err(&i);
        assert!(e.contains("added_mass[1][surge][heave]") && e.contains("symmetric"), "{e}");
    }

    #[test]
    fn negative_diagonal_damping_is_rejected() {
        let mut i = tiny_input();
        i.damping[3 * 6 + 3] = -0.2; // B[0][roll][roll]
        let e = err(&i);
        assert!(e.contains("damping[0][roll][roll]") && e.contains("-0.2"), "{e}");
    }

    #[test]
    fn missing_heading_is_a_shape_error() {
        let mut i = tiny_input();
        i.excitation_re.truncate(3 * 6);
        let e = err(&i);
        assert!(e.contains("excitation_re") && e.contains("(3, 2, 6)"), "{e}");
    }

    #[test]
    fn oversized_grid_is_rejected_before_allocation() {
        let mut i = tiny_input();
        i.omega = (1..=MAX_FREQUENCIES + 1).map(|k| k as f64).collect();
        assert!(err(&i).contains("1..=4096"));
    }

    #[test]
    fn mass_properties_give_fossen_m_rb() {
        // CG 1 m above the reference point (z down): M_RB[0][4] = m z_g, M_RB[3][3] = Ixx + m z_g^2.
        let mp = MassProperties {
            mass: 2.0,
            r_g: Vector3::new(0.0, 0.0, -1.0),
            inertia_cg: Matrix3::from_diagonal(&Vector3::new(3.0, 4.0, 5.0)),
        };
        let m = mp.m_rb().unwrap();
        assert!((m[(0, 4)] + 2.0).abs() < 1e-12);
        assert!((m[(1, 3)] - 2.0).abs() < 1e-12);
        assert!((m[(3, 3)] - (3.0 + 2.0)).abs() < 1e-12);
    }
}
