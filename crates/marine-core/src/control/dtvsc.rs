//! Discrete-time variable-structure control, thesis Sec 4.4, Theorem 1.
//!
//! Control model (4.20)-(4.23), ZOH with period h: `nu(k+1) = F nu(k) + tau_bar(k) + ...` with
//! `F = exp(-M^-1 D h)` and `tau_bar = G_0 tau` where `G_0 = int_0^h exp(-M^-1 D s) ds M^-1`
//! (tau_bar is a velocity increment per sample, tau the generalised force).
//!
//! Per DOF i (all operations component-wise):
//!
//! ```text
//! nu~(k)    = nu(k) - nu*(k)                                                     (4.25)
//! s(k)      = nu~(k) + lambda1 nu~(k-1) + lambda2 nu~(k-2)                        (4.26)
//! tau_eq(k) = nu*(k) - F nu(k) - lambda1 nu~(k) - lambda2 nu~(k-1)                (4.30)
//! tau_n(k)  = lambda_u sgn(s) (|s| - gamma)       if |s| > gamma                  (4.31a, sgn: §8 #17)
//!           = tau_n(k-1) - s(k)                   if |s| <= gamma (time-delay)    (4.31b / 4.52)
//! tau_bar   = tau_eq + tau_n                                                      (4.29)
//! tau_I(k)  = tau_I(k-1) + K_I h (nu*(k-1) - nu(k-1))    or    -G_0 R(psi)^T b_hat   (4.53, §8 #18)
//! tau       = G_0^-1 (tau_bar + tau_I)                                            (4.54, force demand)
//! ```
//!
//! Stability of the surface (4.27): both roots of `z^2 + lambda1 z + lambda2` inside the unit circle,
//! i.e. (Jury) `|lambda2| < 1` and `|lambda1| < 1 + lambda2`; checked at construction, as `|lambda_u| < 1`
//! (4.34) and `gamma >= 0` (4.32). On the first step the error history is set to the first error
//! (as if the error had been constant), so `s(0) = (1 + lambda1 + lambda2) nu~(0)`.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::{MarineError, Result, check};
use crate::math::{rot_z, zoh};

/// ZOH control model of eqs (4.21)-(4.23): returns `(F, G_0)` with `F = exp(-M^-1 D h)`,
/// `G_0 = int_0^h exp(-M^-1 D s) ds M^-1` (Van Loan, valid for singular D).
#[allow(non_snake_case)]
pub fn control_model(m: &Matrix3<f64>, d: &Matrix3<f64>, h: f64) -> Result<(Matrix3<f64>, Matrix3<f64>)> {
    check::positive("dtvsc.h", h)?;
    check::all_finite("dtvsc.m", m.as_slice())?;
    check::all_finite("dtvsc.d", d.as_slice())?;
    let m_inv = m.try_inverse().ok_or_else(|| {
        MarineError::config("dtvsc.m", format!("det = {:e}", m.determinant()), "an invertible mass matrix")
    })?;
    let a = -m_inv * d;
    let A = DMatrix::from_fn(3, 3, |i, j| a[(i, j)]);
    let B = DMatrix::from_fn(3, 3, |i, j| m_inv[(i, j)]);
    let (f, g) = zoh(&A, &B, h)?;
    Ok((Matrix3::from_fn(|i, j| f[(i, j)]), Matrix3::from_fn(|i, j| g[(i, j)])))
}

/// Gains of [`DtvscConfig`] placed from continuous-time targets for the sample time `h` (s):
/// returns `(lambda1, lambda2, lambda_u, k_i)` per DOF.
///
/// On the nominal model (4.23) the law gives `s(k+1) = lambda_u s(k)` outside the sector and the
/// velocity error obeys `(z - lambda_u)(z^2 + lambda1 z + lambda2) e = -(z - 1) z^2 nu*`: closed-loop
/// poles `{lambda_u, z_1, z_2}` where `z_1, z_2` are the surface roots (4.27). Hence:
/// * `lambda_u = exp(-omega_v h)`: the reaching pole, i.e. a velocity-loop bandwidth `omega_v`
///   (rad/s) that does not depend on `h`; the force per unit velocity error is then about
///   `M omega_v` for any `h`.
/// * surface roots `z_1 = z_2 = surface_root` (`lambda1 = -2 z`, `lambda2 = z^2`; Jury holds for
///   `0 <= z < 1`). They are discrete-time poles: for `z > 0` the velocity lag behind a ramp of
///   `nu*` grows as `h / ((1 - z)^2 (1 - lambda_u))` and the gain on sample-to-sample noise as
///   `M / h (|1 + lambda1 - lambda_u| + |lambda2 - lambda_u lambda1| + |lambda_u lambda2|)`. A
///   fixed surface (e.g. roots 0.5, 0.7) tuned at a long sample therefore becomes a high-gain
///   (`~M / h`) loop at a short one; `surface_root = 0` is the rate-invariant choice.
/// * `k_i = omega_i h` for [`IntegralMode::Velocity`]: its increment `k_i h e` per sample is a
///   velocity increment, i.e. an acceleration `(k_i / h) int e dt`; `omega_i` (1/s^2) is that
///   acceleration per unit integrated velocity error, independent of `h`.
///
/// Errors: `h`, `omega_v` not positive, `omega_i` negative, `surface_root` outside `[0, 1)`.
pub fn design_gains(
    h: f64,
    omega_v: &Vector3<f64>,
    surface_root: &Vector3<f64>,
    omega_i: &Vector3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    check::positive("dtvsc.h", h)?;
    let mut out = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for i in 0..3 {
        check::positive(&format!("dtvsc.omega_v[{i}]"), omega_v[i])?;
        check::non_negative(&format!("dtvsc.omega_i[{i}]"), omega_i[i])?;
        let z = surface_root[i];
        if !(z.is_finite() && (0.0..1.0).contains(&z)) {
            return Err(MarineError::config(format!("dtvsc.surface_root[{i}]"), z, "0 <= root < 1 (eq 4.27)"));
        }
        out.0[i] = -2.0 * z;
        out.1[i] = z * z;
        out.2[i] = (-omega_v[i] * h).exp();
        out.3[i] = omega_i[i] * h;
    }
    Ok(out)
}

/// Integral action of eq (4.53).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegralMode {
    /// No integral action.
    None,
    /// `tau_I(k) = tau_I(k-1) + K_I h (nu*(k-1) - nu(k-1))` (K_I in 1/s, per DOF).
    Velocity(Vector3<f64>),
    /// `tau_I(k) = -G_0 R(psi)^T b_hat` from the estimated NED bias (N, N, N m).
    Bias,
}

impl IntegralMode {
    /// By name: "none" (None), "velocity" with the gains `k_i` (1/s) or "bias" (without `k_i`).
    pub fn parse(name: Option<&str>, k_i: Option<Vector3<f64>>) -> Result<Self> {
        match (name.unwrap_or("none"), k_i) {
            ("none", None) => Ok(Self::None),
            ("velocity", Some(k)) => Ok(Self::Velocity(k)),
            ("bias", None) => Ok(Self::Bias),
            ("velocity", None) => Err(MarineError::config("k_i", "None", "gains (3,) for integral='velocity'")),
            (other, _) => {
                Err(MarineError::config("integral", other, "'none', 'velocity' (with k_i) or 'bias' (without k_i)"))
            }
        }
    }
}

/// Configuration of [`Dtvsc`].
#[derive(Debug, Clone, PartialEq)]
pub struct DtvscConfig {
    /// Nominal mass matrix M_hat (3x3, invertible).
    pub m: Matrix3<f64>,
    /// Nominal damping D_hat (3x3).
    pub d: Matrix3<f64>,
    /// Sample time h (s, > 0).
    pub h: f64,
    /// Surface coefficients lambda1 per DOF.
    pub lambda1: Vector3<f64>,
    /// Surface coefficients lambda2 per DOF.
    pub lambda2: Vector3<f64>,
    /// Reaching gains lambda_u per DOF, |lambda_u| < 1 (eq 4.34).
    pub lambda_u: Vector3<f64>,
    /// Sector half-widths gamma per DOF (velocity units m/s, rad/s; >= 0; eq 4.32).
    pub gamma: Vector3<f64>,
    /// Integral action.
    pub integral: IntegralMode,
}

/// One DTVSC step's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtvscOutput {
    /// Force demand `G_0^-1 (tau_bar + tau_I)` (N, N, N m) for allocation.
    pub tau: Vector3<f64>,
    /// Velocity increment `tau_bar = tau_eq + tau_n` (m/s, m/s, rad/s per sample).
    pub tau_bar: Vector3<f64>,
    /// Equivalent control (4.30).
    pub tau_eq: Vector3<f64>,
    /// Discontinuous / time-delay term (4.31).
    pub tau_n: Vector3<f64>,
    /// Integral term (4.53), velocity-increment units.
    pub tau_i: Vector3<f64>,
    /// Sliding variable s(k) (4.26).
    pub s: Vector3<f64>,
    /// Error nu~(k) = nu - nu*.
    pub nu_tilde: Vector3<f64>,
    /// DOFs outside the sector (|s| > gamma: branch 4.31a).
    pub outside: [bool; 3],
}

/// Stateful DTVSC controller (module docs give the law).
#[derive(Debug, Clone)]
pub struct Dtvsc {
    cfg: DtvscConfig,
    f: Matrix3<f64>,
    g0: Matrix3<f64>,
    g0_inv: Matrix3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    tau_n: Vector3<f64>,
    tau_i: Vector3<f64>,
    prev_err: Vector3<f64>,
    started: bool,
}

impl Dtvsc {
    /// Validates the gains (Jury test of eq 4.27, |lambda_u| < 1, gamma >= 0) and builds F, G_0.
    pub fn new(cfg: DtvscConfig) -> Result<Self> {
        for i in 0..3 {
            let (l1, l2) = (cfg.lambda1[i], cfg.lambda2[i]);
            check::finite(&format!("dtvsc.lambda1[{i}]"), l1)?;
            check::finite(&format!("dtvsc.lambda2[{i}]"), l2)?;
            if l2.abs() >= 1.0 {
                return Err(MarineError::config(format!("dtvsc.lambda2[{i}]"), l2, "|lambda2| < 1 (eq 4.27, Jury)"));
            }
            if l1.abs() >= 1.0 + l2 {
                return Err(MarineError::config(
                    format!("dtvsc.lambda1[{i}]"),
                    l1,
                    format!("|lambda1| < 1 + lambda2 = {} (eq 4.27, Jury)", 1.0 + l2),
                ));
            }
            let lu = cfg.lambda_u[i];
            if !(lu.is_finite() && lu.abs() < 1.0) {
                return Err(MarineError::config(format!("dtvsc.lambda_u[{i}]"), lu, "|lambda_u| < 1 (eq 4.34)"));
            }
            check::non_negative(&format!("dtvsc.gamma[{i}]"), cfg.gamma[i])?;
        }
        if let IntegralMode::Velocity(k) = cfg.integral {
            for i in 0..3 {
                check::non_negative(&format!("dtvsc.k_i[{i}]"), k[i])?;
            }
        }
        let (f, g0) = control_model(&cfg.m, &cfg.d, cfg.h)?;
        let g0_inv = g0
            .try_inverse()
            .ok_or_else(|| MarineError::numerical("dtvsc.g0", format!("G_0 singular, det = {:e}", g0.determinant())))?;
        Ok(Self {
            cfg,
            f,
            g0,
            g0_inv,
            e1: Vector3::zeros(),
            e2: Vector3::zeros(),
            tau_n: Vector3::zeros(),
            tau_i: Vector3::zeros(),
            prev_err: Vector3::zeros(),
            started: false,
        })
    }

    /// One control step.
    ///
    /// `nu` measured/estimated velocity (m/s, m/s, rad/s), `nu_star` reference velocity,
    /// `psi` heading (rad) and `b_hat` NED bias estimate (N, N, N m), used by [`IntegralMode::Bias`] only.
    pub fn step(
        &mut self,
        nu: &Vector3<f64>,
        nu_star: &Vector3<f64>,
        psi: f64,
        b_hat: &Vector3<f64>,
    ) -> Result<DtvscOutput> {
        check::all_finite("dtvsc.nu", nu.as_slice())?;
        check::all_finite("dtvsc.nu_star", nu_star.as_slice())?;
        check::finite("dtvsc.psi", psi)?;
        check::all_finite("dtvsc.b_hat", b_hat.as_slice())?;
        let e = nu - nu_star;
        if !self.started {
            self.e1 = e;
            self.e2 = e;
            self.prev_err = Vector3::zeros();
        }
        let (l1, l2) = (&self.cfg.lambda1, &self.cfg.lambda2);
        let s = e + l1.component_mul(&self.e1) + l2.component_mul(&self.e2);
        let tau_eq = nu_star - self.f * nu - l1.component_mul(&e) - l2.component_mul(&self.e1);
        let mut outside = [false; 3];
        for i in 0..3 {
            let g = self.cfg.gamma[i];
            if s[i].abs() > g {
                outside[i] = true;
                self.tau_n[i] = self.cfg.lambda_u[i] * s[i].signum() * (s[i].abs() - g);
            } else {
                self.tau_n[i] -= s[i];
            }
        }
        match self.cfg.integral {
            IntegralMode::None => self.tau_i = Vector3::zeros(),
            IntegralMode::Velocity(k) => {
                if self.started {
                    // -(nu(k-1) - nu*(k-1)) = -e(k-1)
                    self.tau_i -= (k * self.cfg.h).component_mul(&self.prev_err);
                }
            }
            IntegralMode::Bias => self.tau_i = -(self.g0 * (rot_z(psi).transpose() * b_hat)),
        }
        let tau_bar = tau_eq + self.tau_n;
        let tau = self.g0_inv * (tau_bar + self.tau_i);
        self.e2 = self.e1;
        self.e1 = e;
        self.prev_err = e;
        self.started = true;
        if tau.iter().any(|x| !x.is_finite()) {
            return Err(MarineError::numerical("dtvsc.step", format!("non-finite force demand {tau:?}")));
        }
        Ok(DtvscOutput { tau, tau_bar, tau_eq, tau_n: self.tau_n, tau_i: self.tau_i, s, nu_tilde: e, outside })
    }

    /// Forgets the history (errors, tau_n, tau_I).
    pub fn reset(&mut self) {
        self.started = false;
        self.tau_n = Vector3::zeros();
        self.tau_i = Vector3::zeros();
    }

    /// `F = exp(-M^-1 D h)`.
    pub fn f(&self) -> &Matrix3<f64> {
        &self.f
    }

    /// `G_0 = int_0^h exp(-M^-1 D s) ds M^-1`.
    pub fn g0(&self) -> &Matrix3<f64> {
        &self.g0
    }

    /// Configuration in use.
    pub fn config(&self) -> &DtvscConfig {
        &self.cfg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> DtvscConfig {
        DtvscConfig {
            m: Matrix3::from_diagonal(&Vector3::new(25.8, 33.8, 2.76)),
            d: Matrix3::from_diagonal(&Vector3::new(2.0, 7.0, 0.5)),
            h: 0.1,
            lambda1: Vector3::repeat(-0.5),
            lambda2: Vector3::repeat(0.06),
            lambda_u: Vector3::repeat(0.5),
            gamma: Vector3::repeat(1e-3),
            integral: IntegralMode::None,
        }
    }

    #[test]
    fn jury_rejects_unstable_surface() {
        let mut c = cfg();
        c.lambda1[1] = 1.2;
        c.lambda2[1] = 0.1; // |l1| = 1.2 >= 1.1
        let e = Dtvsc::new(c).unwrap_err();
        assert!(e.to_string().starts_with("dtvsc.lambda1[1]"), "{e}");
        let mut c = cfg();
        c.lambda2[0] = -1.0;
        assert!(Dtvsc::new(c).is_err());
        let mut c = cfg();
        c.lambda_u[2] = 1.0;
        assert!(Dtvsc::new(c).is_err());
    }

    #[test]
    fn designed_gains_give_the_reaching_pole() {
        // surface roots at 0: on the nominal plant e(k+1) = lambda_u e(k) exactly (nu* constant,
        // gamma = 0 so the 4.31a branch is always active), lambda_u = exp(-omega_v h)
        let (h, w) = (0.1, 0.8);
        let (l1, l2, lu, _) = design_gains(h, &Vector3::repeat(w), &Vector3::zeros(), &Vector3::zeros()).unwrap();
        let mut c = cfg();
        (c.lambda1, c.lambda2, c.lambda_u, c.gamma) = (l1, l2, lu, Vector3::zeros());
        let mut ctl = Dtvsc::new(c).unwrap();
        let (f, g0) = (*ctl.f(), *ctl.g0());
        let nu_star = Vector3::new(0.1, -0.05, 0.01);
        let mut nu = Vector3::new(0.3, -0.2, 0.05);
        let mut e_prev = nu - nu_star;
        for _ in 0..30 {
            let out = ctl.step(&nu, &nu_star, 0.0, &Vector3::zeros()).unwrap();
            nu = f * nu + g0 * out.tau;
            let e = nu - nu_star;
            for i in 0..3 {
                assert!((e[i] - (-w * h).exp() * e_prev[i]).abs() < 1e-12 * (1.0 + e_prev[i].abs()));
            }
            e_prev = e;
        }
        // roots 0.3: lambda1 = -0.6, lambda2 = 0.09; integral k_i = omega_i h
        let (l1, l2, _, ki) =
            design_gains(0.2, &Vector3::repeat(1.0), &Vector3::repeat(0.3), &Vector3::repeat(0.05)).unwrap();
        assert!((l1[0] + 0.6).abs() < 1e-15 && (l2[0] - 0.09).abs() < 1e-15 && (ki[0] - 0.01).abs() < 1e-15);
        assert!(design_gains(0.1, &Vector3::repeat(1.0), &Vector3::repeat(1.0), &Vector3::zeros()).is_err());
        assert!(design_gains(0.1, &Vector3::repeat(0.0), &Vector3::zeros(), &Vector3::zeros()).is_err());
    }

    #[test]
    fn nominal_plant_tracks() {
        let mut ctl = Dtvsc::new(cfg()).unwrap();
        let (f, g0) = (*ctl.f(), *ctl.g0());
        let mut nu = Vector3::new(0.3, -0.2, 0.05);
        let nu_star = Vector3::new(0.1, 0.0, 0.0);
        for _ in 0..200 {
            let out = ctl.step(&nu, &nu_star, 0.0, &Vector3::zeros()).unwrap();
            nu = f * nu + g0 * out.tau;
        }
        assert!((nu - nu_star).amax() < 1e-10);
    }
}
