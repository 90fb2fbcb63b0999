//! The DP PID law (baseline of thesis Ch. 5; gains not given there, §8 #16): pole-placement or
//! bandwidth gains, optional wind feed-forward, and two forms ([`PidForm`]): the nonlinear MIMO
//! PID with the integral in NED, and the body-frame PID with anti-windup of the built-in
//! station-keeping controller (scenario kind `dp`, sweeps, time-domain capability).

use nalgebra::{Matrix3, Vector3};

use crate::error::{MarineError, Result, check};
use crate::math::{rot_z_sc, ssa};

/// PID gain matrices (body frame): `K_p`, `K_d`, `K_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain (N/m, N m/rad).
    pub kp: Matrix3<f64>,
    /// Derivative gain (N s/m, N m s/rad).
    pub kd: Matrix3<f64>,
    /// Integral gain (N/(m s), N m/(rad s)).
    pub ki: Matrix3<f64>,
}

impl PidGains {
    /// Pole placement for `M nu_dot + D nu = tau` at constant heading: closed loop
    /// `M eps''' + (D + K_d) eps'' + K_p eps' + K_i eps = 0` (eps = R^T e) gets, per DOF, the poles
    /// of `(s^2 + 2 zeta w_n s + w_n^2)(s + p)` with `p = integral_ratio * w_n`:
    /// `K_d = M diag(2 zeta w_n + p) - D`, `K_p = M diag(w_n^2 + 2 zeta w_n p)`, `K_i = M diag(w_n^2 p)`.
    /// (Fossen's rule of thumb `K_p = M w_n^2`, `K_d = 2 zeta w_n M - D`, `K_i = w_n/10 K_p` is the
    /// limit `p -> 0` of the first two and `p = w_n/10` of the third.) The placement is exact for a
    /// full (coupled) M because `M^-1 (D + K_d)`, `M^-1 K_p`, `M^-1 K_i` are diagonal by construction.
    pub fn pole_placement(
        m: &Matrix3<f64>,
        d: &Matrix3<f64>,
        w_n: &Vector3<f64>,
        zeta: &Vector3<f64>,
        integral_ratio: f64,
    ) -> Result<Self> {
        check::all_finite("pid.m", m.as_slice())?;
        check::all_finite("pid.d", d.as_slice())?;
        check::non_negative("pid.integral_ratio", integral_ratio)?;
        for i in 0..3 {
            check::positive(&format!("pid.w_n[{i}]"), w_n[i])?;
            check::positive(&format!("pid.zeta[{i}]"), zeta[i])?;
        }
        let p = w_n * integral_ratio;
        let dd = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| 2.0 * zeta[i] * w_n[i] + p[i]));
        let dp = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| w_n[i] * w_n[i] + 2.0 * zeta[i] * w_n[i] * p[i]));
        let di = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| w_n[i] * w_n[i] * p[i]));
        Ok(Self { kp: m * dp, kd: m * dd - d, ki: m * di })
    }

    /// Fossen's rule of thumb on each decoupled DOF `m s^2 + (d + K_d) s + K_p` (diagonal gains):
    /// `K_p = m omega_n^2`, `K_d = max(0, 2 zeta omega_n m - d)`, `K_i = K_p omega_n / 10`, with
    /// `m = M_ii`, `d = D_ii`.
    pub fn from_bandwidth(m: &Matrix3<f64>, d: &Matrix3<f64>, omega_n: &Vector3<f64>, zeta: f64) -> Self {
        Self::from_bandwidth_per_dof(m, d, omega_n, &Vector3::repeat(zeta))
    }

    /// [`PidGains::from_bandwidth`] with one damping ratio per DOF (surge, sway, yaw).
    pub fn from_bandwidth_per_dof(
        m: &Matrix3<f64>,
        d: &Matrix3<f64>,
        omega_n: &Vector3<f64>,
        zeta: &Vector3<f64>,
    ) -> Self {
        let mut kp = Vector3::zeros();
        let mut kd = Vector3::zeros();
        let mut ki = Vector3::zeros();
        for i in 0..3 {
            kp[i] = m[(i, i)] * omega_n[i] * omega_n[i];
            kd[i] = (2.0 * zeta[i] * omega_n[i] * m[(i, i)] - d[(i, i)]).max(0.0);
            ki[i] = kp[i] * omega_n[i] / 10.0;
        }
        Self::diagonal(&kp, &kd, &ki)
    }

    /// Checks the gains of the body-frame form ([`PidForm::Body`]): diagonal, finite and >= 0,
    /// and the anti-windup bounds `integral_limit` >= 0 (inf = none); errors name
    /// `controller.kp[i]` etc.
    pub fn check_body(&self, integral_limit: &Vector3<f64>) -> Result<()> {
        for i in 0..3 {
            for (name, k) in [("kp", &self.kp), ("ki", &self.ki), ("kd", &self.kd)] {
                // the field name is formatted only on failure (the check runs once per simulation)
                if !(k[(i, i)].is_finite() && k[(i, i)] >= 0.0) {
                    check::non_negative(&format!("controller.{name}[{i}]"), k[(i, i)])?;
                }
                if let Some(j) = (0..3).find(|&j| j != i && k[(i, j)] != 0.0) {
                    return Err(MarineError::config(
                        format!("controller.{name}[{i}][{j}]"),
                        k[(i, j)],
                        "0 (the body-frame PID has decoupled gains)",
                    ));
                }
            }
            let l = integral_limit[i];
            if l.is_nan() || l < 0.0 {
                return Err(MarineError::config(
                    format!("controller.integral_limit[{i}]"),
                    l,
                    "a number >= 0 (inf = none)",
                ));
            }
        }
        Ok(())
    }

    /// Decoupled gains `diag(kp)`, `diag(kd)`, `diag(ki)`.
    pub fn diagonal(kp: &Vector3<f64>, kd: &Vector3<f64>, ki: &Vector3<f64>) -> Self {
        Self { kp: Matrix3::from_diagonal(kp), kd: Matrix3::from_diagonal(kd), ki: Matrix3::from_diagonal(ki) }
    }
}

/// Where the PID integrates and what it differentiates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PidForm {
    /// Nonlinear MIMO PID: integral of the NED error, derivative of the error
    /// `R^T (R nu - eta_d_dot)`, no anti-windup.
    Ned,
    /// Body-frame station-keeping PID (Fossen 2021 ch. 12 without wave filter): integral of the
    /// body-frame error `R^T e` bounded so that `|K_i,ii int e_i| <= integral_limit_i` (N, N, N m;
    /// inf = none; needs diagonal gains), derivative on the velocity `nu`:
    /// `tau = -(K_p R^T e + K_i int R^T e dt + K_d nu)`.
    Body {
        /// Bound of the integral force per DOF (anti-windup), N, N, N m.
        integral_limit: Vector3<f64>,
    },
}

/// Configuration of [`Pid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidConfig {
    /// Gains (body frame).
    pub gains: PidGains,
    /// Sample time (s, > 0) of the integrator (forward Euler).
    pub h: f64,
    /// Form of the law.
    pub form: PidForm,
}

/// Nonlinear MIMO PID:
/// `tau = -(K_p R^T e + K_d R^T e_dot + K_i R^T int e) - tau_wind_hat`,
/// with `e = eta - eta_d` (NED, heading wrapped by `ssa`), `e_dot = R(psi) nu - eta_d_dot`.
///
/// Equivalently `tau = -R^T (K_p' e + K_d' e_dot + K_i' int e)` with NED gains `K' = R K R^T`; the
/// integral is kept in NED (where the slowly varying bias is constant) and rotated by the current
/// heading. Wind feed-forward subtracts a measured/estimated wind load (body frame). No anti-windup.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    cfg: PidConfig,
    z: Vector3<f64>,
    /// [`PidForm::Body`]: the bound of the integral per DOF, `integral_limit_i / K_i,ii` (used
    /// where `K_i,ii > 0`; computed once, the same division as per step).
    z_lim: Vector3<f64>,
}

impl Pid {
    /// Builds the controller; gains must be finite.
    pub fn new(cfg: PidConfig) -> Result<Self> {
        check::positive("pid.h", cfg.h)?;
        if let PidForm::Body { integral_limit } = cfg.form {
            cfg.gains.check_body(&integral_limit)?;
        }
        for (name, k) in [("pid.kp", &cfg.gains.kp), ("pid.kd", &cfg.gains.kd), ("pid.ki", &cfg.gains.ki)] {
            check::all_finite(name, k.as_slice())?;
        }
        let mut z_lim = Vector3::repeat(f64::INFINITY);
        if let PidForm::Body { integral_limit } = cfg.form {
            for i in 0..3 {
                let ki = cfg.gains.ki[(i, i)];
                if ki > 0.0 {
                    z_lim[i] = integral_limit[i] / ki;
                }
            }
        }
        Ok(Self { cfg, z: Vector3::zeros(), z_lim })
    }

    /// One step: returns the force demand (N, N, N m, body frame). `tau_wind_hat`: wind load
    /// estimate (body frame) for feed-forward, or zeros.
    pub fn step(
        &mut self,
        eta: &Vector3<f64>,
        nu: &Vector3<f64>,
        eta_d: &Vector3<f64>,
        eta_d_dot: &Vector3<f64>,
        tau_wind_hat: &Vector3<f64>,
    ) -> Result<Vector3<f64>> {
        Self::check_inputs(eta, nu, eta_d, eta_d_dot, tau_wind_hat)?;
        self.step_finite(eta, nu, eta_d, eta_d_dot, tau_wind_hat, eta[2].sin_cos())
    }

    /// The input checks of [`Pid::step`]: every entry finite (errors name `pid.eta` etc.).
    pub fn check_inputs(
        eta: &Vector3<f64>,
        nu: &Vector3<f64>,
        eta_d: &Vector3<f64>,
        eta_d_dot: &Vector3<f64>,
        tau_wind_hat: &Vector3<f64>,
    ) -> Result<()> {
        for (name, v) in [
            ("pid.eta", eta),
            ("pid.nu", nu),
            ("pid.eta_d", eta_d),
            ("pid.eta_d_dot", eta_d_dot),
            ("pid.tau_wind", tau_wind_hat),
        ] {
            check::all_finite(name, v.as_slice())?;
        }
        Ok(())
    }

    /// [`Pid::step`] for inputs the caller knows to be finite (checked by [`Pid::check_inputs`] or
    /// guaranteed, e.g. the engine's checked plant state), with `psi_sin_cos = eta[2].sin_cos()`
    /// given (the engine's plant step has it): the same arithmetic, so the same demand bit for bit.
    /// The demand is still checked (a non-finite one is a [`MarineError::Numerical`]).
    pub fn step_finite(
        &mut self,
        eta: &Vector3<f64>,
        nu: &Vector3<f64>,
        eta_d: &Vector3<f64>,
        eta_d_dot: &Vector3<f64>,
        tau_wind_hat: &Vector3<f64>,
        psi_sin_cos: (f64, f64),
    ) -> Result<Vector3<f64>> {
        let r = rot_z_sc(psi_sin_cos.0, psi_sin_cos.1);
        let g = &self.cfg.gains;
        let tau = match self.cfg.form {
            PidForm::Ned => {
                let mut e = eta - eta_d;
                e[2] = ssa(e[2]);
                let e_dot = r * nu - eta_d_dot;
                let rt = r.transpose();
                let tau = -(g.kp * (rt * e) + g.kd * (rt * e_dot) + g.ki * (rt * self.z)) - tau_wind_hat;
                self.z += e * self.cfg.h;
                tau
            }
            PidForm::Body { .. } => {
                let d = Vector3::new(eta[0] - eta_d[0], eta[1] - eta_d[1], ssa(eta[2] - eta_d[2]));
                let e = r.transpose() * d;
                for i in 0..3 {
                    if g.ki[(i, i)] > 0.0 {
                        let lim = self.z_lim[i];
                        self.z[i] = (self.z[i] + e[i] * self.cfg.h).clamp(-lim, lim);
                    }
                }
                let kp = g.kp.diagonal();
                let ki = g.ki.diagonal();
                let kd = g.kd.diagonal();
                -(kp.component_mul(&e) + ki.component_mul(&self.z) + kd.component_mul(nu)) - tau_wind_hat
            }
        };
        if tau.iter().any(|x| !x.is_finite()) {
            return Err(MarineError::numerical("pid.step", format!("non-finite demand {tau:?}")));
        }
        Ok(tau)
    }

    /// Integrator state `int e dt` (NED for [`PidForm::Ned`], body frame for [`PidForm::Body`];
    /// m s, m s, rad s).
    pub fn integral(&self) -> Vector3<f64> {
        self.z
    }

    /// Zeroes the integrator.
    pub fn reset(&mut self) {
        self.z = Vector3::zeros();
    }

    /// Gains in use.
    pub fn gains(&self) -> &PidGains {
        &self.cfg.gains
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_finite_with_the_heading_sin_cos_equals_step_bit_for_bit() {
        // the engine's entry (no input checks, sin/cos given) against the checked one, both forms
        let g = PidGains {
            kp: Matrix3::new(1e5, 2e3, 0.0, -1e3, 2e5, 5e2, 0.0, 1e2, 3e7),
            kd: Matrix3::from_diagonal(&Vector3::new(1e6, 2e6, 4e8)),
            ki: Matrix3::from_diagonal(&Vector3::new(1e3, 2e3, 1e5)),
        };
        let diag = PidGains::diagonal(&g.kp.diagonal(), &g.kd.diagonal(), &g.ki.diagonal());
        let forms =
            [(g, PidForm::Ned), (diag, PidForm::Body { integral_limit: Vector3::new(5e2, 1e3, f64::INFINITY) })];
        for (gains, form) in forms {
            let mut a = Pid::new(PidConfig { gains, h: 0.1, form }).unwrap();
            let mut b = a.clone();
            for k in 0..50 {
                let x = f64::from(k);
                let eta = Vector3::new(3.0 * (0.1 * x).sin(), -2.0 + 0.05 * x, 3.0 - 0.13 * x);
                let nu = Vector3::new(0.1 * (0.2 * x).cos(), -0.05, 0.01 * (0.3 * x).sin());
                let (eta_d, eta_d_dot) = (Vector3::new(1.0, -1.0, 0.5), Vector3::new(0.01, 0.0, -0.001));
                let w = Vector3::new(1e3, -2e3, 5e4);
                let ta = a.step(&eta, &nu, &eta_d, &eta_d_dot, &w).unwrap();
                let tb = b.step_finite(&eta, &nu, &eta_d, &eta_d_dot, &w, eta[2].sin_cos()).unwrap();
                assert_eq!(ta.map(f64::to_bits), tb.map(f64::to_bits), "{form:?} k {k}");
            }
            assert_eq!(a, b);
        }
        assert!(
            Pid::check_inputs(
                &Vector3::zeros(),
                &Vector3::new(0.0, f64::NAN, 0.0),
                &Vector3::zeros(),
                &Vector3::zeros(),
                &Vector3::zeros()
            )
            .unwrap_err()
            .to_string()
            .starts_with("pid.nu")
        );
    }
}
