//! Built-in baseline DP controller: body-frame PID station keeping with a weighted
//! pseudo-inverse thrust allocation (extended-thrust form of eqs 4.65-4.69 for azimuths).
//! The thesis' DTVSC, EKF and QP/DLS allocation (Ch. 4) plug in through the same
//! [`Controller`](super::Controller) trait.

use nalgebra::{DMatrix, Vector3};

use super::{Commands, Controller, Measurements};
use crate::actuator::{ThrusterSpec, config_column};
use crate::error::{MarineError, Result, check};
use crate::math::{rot_z, ssa};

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
    /// (n_ext x 3) weighted pseudo-inverse.
    pinv: DMatrix<f64>,
    /// For each thruster: index of its first column, and whether it is steerable.
    map: Vec<(usize, bool)>,
    f_min: Vec<f64>,
    f_max: Vec<f64>,
    alpha_fixed: Vec<f64>,
    t: Vec<f64>,
}

impl PinvAllocator {
    /// Builds the allocator; the layout must span surge, sway and yaw.
    pub fn new(specs: &[ThrusterSpec]) -> Result<Self> {
        let mut cols: Vec<Vector3<f64>> = Vec::new();
        let mut w = Vec::new();
        let mut map = Vec::new();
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
        let a = DMatrix::from_fn(3, cols.len(), |i, j| cols[j][i]);
        let wm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(w));
        let awa = &a * &wm * a.transpose();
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
        let pinv = &wm * a.transpose() * inv;
        Ok(Self {
            t: vec![0.0; pinv.nrows()],
            pinv,
            map,
            f_min: specs.iter().map(|s| s.f_min).collect(),
            f_max: specs.iter().map(|s| s.f_max).collect(),
            alpha_fixed: specs.iter().map(|s| s.alpha0).collect(),
        })
    }

    /// Allocates `tau` (N, N, N m) into thrusts `f` and angles `alpha` (steerable azimuths keep
    /// their previous angle in `alpha` when their demanded thrust is below 1e-9 f_max).
    pub fn allocate(&mut self, tau: &Vector3<f64>, f: &mut [f64], alpha: &mut [f64]) {
        for j in 0..self.t.len() {
            self.t[j] = self.pinv[(j, 0)] * tau[0] + self.pinv[(j, 1)] * tau[1] + self.pinv[(j, 2)] * tau[2];
        }
        for (i, &(c, steer)) in self.map.iter().enumerate() {
            if steer {
                let (tx, ty) = (self.t[c], self.t[c + 1]);
                let mag = tx.hypot(ty);
                if mag > 1e-9 * self.f_max[i].abs() {
                    alpha[i] = ty.atan2(tx);
                }
                f[i] = mag.clamp(self.f_min[i], self.f_max[i]);
            } else {
                alpha[i] = self.alpha_fixed[i];
                f[i] = self.t[c].clamp(self.f_min[i], self.f_max[i]);
            }
        }
    }
}

/// Which signals the PID uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feedback {
    /// True low-frequency eta and nu ("state feedback", as assumed in thesis Ch. 5).
    State,
    /// Measured eta (GNSS + compass, with WF motion and noise) through a first-order low-pass
    /// of time constant `filter_time_constant`; the velocity is the filter's own derivative
    /// `(eta_m - eta_f)/T_f`, rotated into the body frame.
    Measured,
}

/// PID gains and limits of [`PidDp`] (per DOF surge, sway, yaw; body frame).
#[derive(Debug, Clone, PartialEq)]
pub struct PidGains {
    /// Proportional gains (N/m, N/m, N m/rad).
    pub kp: Vector3<f64>,
    /// Integral gains (N/(m s), N/(m s), N m/(rad s)).
    pub ki: Vector3<f64>,
    /// Derivative gains (N s/m, N s/m, N m s/rad).
    pub kd: Vector3<f64>,
    /// Bound of the integral force per DOF (anti-windup), N, N, N m.
    pub integral_limit: Vector3<f64>,
    /// Feedback signals.
    pub feedback: Feedback,
    /// Low-pass time constant for [`Feedback::Measured`], s.
    pub filter_time_constant: f64,
}

impl PidGains {
    /// Gains by pole placement on each decoupled DOF `m s^2 + (d + Kd) s + Kp`: natural
    /// frequency `omega_n` (rad/s) and damping `zeta`, `Kp = m omega_n^2`,
    /// `Kd = 2 zeta omega_n m - d`, `Ki = Kp omega_n / 10`, with `m = M_ii`, `d = D_ii`.
    #[allow(non_snake_case)]
    pub fn from_bandwidth(
        M: &nalgebra::Matrix3<f64>,
        D: &nalgebra::Matrix3<f64>,
        omega_n: &Vector3<f64>,
        zeta: f64,
    ) -> Self {
        Self::from_bandwidth_per_dof(M, D, omega_n, &Vector3::repeat(zeta))
    }

    /// [`PidGains::from_bandwidth`] with one damping ratio per DOF (surge, sway, yaw).
    #[allow(non_snake_case)]
    pub fn from_bandwidth_per_dof(
        M: &nalgebra::Matrix3<f64>,
        D: &nalgebra::Matrix3<f64>,
        omega_n: &Vector3<f64>,
        zeta: &Vector3<f64>,
    ) -> Self {
        let mut kp = Vector3::zeros();
        let mut kd = Vector3::zeros();
        let mut ki = Vector3::zeros();
        for i in 0..3 {
            kp[i] = M[(i, i)] * omega_n[i] * omega_n[i];
            kd[i] = (2.0 * zeta[i] * omega_n[i] * M[(i, i)] - D[(i, i)]).max(0.0);
            ki[i] = kp[i] * omega_n[i] / 10.0;
        }
        Self {
            kp,
            ki,
            kd,
            integral_limit: Vector3::repeat(f64::INFINITY),
            feedback: Feedback::State,
            filter_time_constant: 10.0,
        }
    }

    /// Validates the gains.
    pub fn validate(&self) -> Result<()> {
        for i in 0..3 {
            // field names formatted only on failure (runs once per simulation)
            for (name, g) in [("kp", self.kp[i]), ("ki", self.ki[i]), ("kd", self.kd[i])] {
                if !(g.is_finite() && g >= 0.0) {
                    check::non_negative(&format!("controller.{name}[{i}]"), g)?;
                }
            }
            let l = self.integral_limit[i];
            if l.is_nan() || l < 0.0 {
                return Err(MarineError::config(
                    format!("controller.integral_limit[{i}]"),
                    l,
                    "a number >= 0 (inf = none)",
                ));
            }
        }
        check::positive("controller.filter_time_constant", self.filter_time_constant)?;
        Ok(())
    }
}

/// Body-frame PID station keeping (Fossen 2021 ch. 12 DP PID without wave filter):
/// `e = R(psi)^T [N - N_d; E - E_d; ssa(psi - psi_d)]`,
/// `tau = -(Kp e + Ki int e dt + Kd nu)`, allocated by [`PinvAllocator`].
#[derive(Debug, Clone)]
pub struct PidDp {
    gains: PidGains,
    alloc: PinvAllocator,
    ts: f64,
    integral: Vector3<f64>,
    eta_f: Vector3<f64>,
    started: bool,
    tau: Vector3<f64>,
    names: Vec<String>,
}

impl PidDp {
    /// A PID sampled every `ts` seconds for the thruster layout `specs`.
    pub fn new(gains: PidGains, specs: &[ThrusterSpec], ts: f64) -> Result<Self> {
        gains.validate()?;
        check::positive("control_dt", ts)?;
        let alloc = PinvAllocator::new(specs)?;
        let names = ["tau_cmd_x", "tau_cmd_y", "tau_cmd_n"].iter().map(|s| (*s).to_owned()).collect();
        Ok(Self {
            gains,
            alloc,
            ts,
            integral: Vector3::zeros(),
            eta_f: Vector3::zeros(),
            started: false,
            tau: Vector3::zeros(),
            names,
        })
    }

    /// Last commanded generalised force (N, N, N m).
    pub fn tau_cmd(&self) -> Vector3<f64> {
        self.tau
    }
}

impl Controller for PidDp {
    fn step(&mut self, _k: u64, _t: f64, meas: &Measurements, cmd: &mut Commands) -> Result<()> {
        let (eta, nu) = match self.gains.feedback {
            Feedback::State => (meas.eta, meas.nu),
            Feedback::Measured => {
                let mut y = meas.eta_m;
                if !self.started {
                    self.eta_f = y;
                    self.started = true;
                }
                // continuous heading for the filter
                y[2] = self.eta_f[2] + ssa(y[2] - self.eta_f[2]);
                let a = -(-self.ts / self.gains.filter_time_constant).exp_m1();
                let eta_dot = (y - self.eta_f) / self.gains.filter_time_constant;
                self.eta_f += (y - self.eta_f) * a;
                (self.eta_f, rot_z(self.eta_f[2]).transpose() * eta_dot)
            }
        };
        let d = Vector3::new(eta[0] - meas.eta_ref[0], eta[1] - meas.eta_ref[1], ssa(eta[2] - meas.eta_ref[2]));
        let e = rot_z(eta[2]).transpose() * d;
        let g = &self.gains;
        for i in 0..3 {
            if g.ki[i] > 0.0 {
                let lim = g.integral_limit[i] / g.ki[i];
                self.integral[i] = (self.integral[i] + e[i] * self.ts).clamp(-lim, lim);
            }
        }
        self.tau = -(g.kp.component_mul(&e) + g.ki.component_mul(&self.integral) + g.kd.component_mul(&nu));
        self.alloc.allocate(&self.tau, &mut cmd.thrust, &mut cmd.alpha);
        Ok(())
    }

    fn log_names(&self) -> &[String] {
        &self.names
    }

    fn log(&self, out: &mut [f64]) {
        out[..3].copy_from_slice(self.tau.as_slice());
    }
}
