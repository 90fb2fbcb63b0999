//! The complete DP control system of the thesis (Ch. 4-5) as one [`Controller`] of the
//! closed-loop engine: reference model -> state estimate (state feedback or the wave-filtering
//! EKF) -> DP law (DTVSC of Theorem 1 or the PID baseline) -> thrust allocation (dynamic
//! LP+HP+DLS of Sec 4.6, static, Clarabel QP, or the weighted pseudo-inverse).
//!
//! Order of operations at control sample `k` (time `t_k`):
//!
//! 1. the reference filter advances towards the active set-point: `eta_d, eta_d_dot`;
//! 2. the estimator produces `eta_hat, nu_hat, b_hat`: state feedback uses the true LF state
//!    (thesis Ch. 5 "state feedback"); the EKF predicts with the generalised force applied over
//!    the last sample, `tau(k-1) = T(alpha) f` (the EKF is built with `T_bar = I_3`, so its
//!    thruster-disturbance states are per DOF), then updates with the measurements refreshed
//!    since the previous sample (multi-rate, eq 4.19);
//! 3. the law computes the force demand `tau_c`: DTVSC with `nu* = R^T (eta_d_dot + K_p (eta_d - eta_hat))`
//!    (position feedback into the velocity reference, §8 #16), or PID;
//! 4. the allocator maps `tau_c` to thrusts and azimuth angles (commands for the thrusters);
//! 5. an optional [`Supervisor`] (the FDI chain of Ch. 4: `studies::fdi_campaign::FdiSupervisor`)
//!    sees the measurements and the commands; it names the thruster fault the reconfigurable
//!    allocation ([`Allocation::Reconfig`], the bank c0..c6 of eq 4.63) takes into account from
//!    the next sample on, and may give the generalised force the estimator is to take as applied
//!    over the coming sample (e.g. from a nominal actuator model) instead of the allocator's.
//!
//! Without a reference filter ([`DpSystemSpec::reference`] `None`) the set-point is used as it is
//! (`eta_d = eta_ref`, `eta_d_dot = 0`): the built-in station keeping of the scenario kind `dp`.
//! A system is described by a [`DpSystemSpec`] and assembled by [`DpSystem::build`] (module
//! [`spec`]), the only place where an EKF, a law or an allocator is built from a vessel.

pub mod spec;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

pub use spec::{
    AllocSpec, DpLog, DpSystemSpec, DtvscGains, DynamicSpec, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec,
    ReferenceSpec,
};

use crate::alloc::{DynamicAllocator, FixedQpAllocator, PinvAllocator, QpAllocator, StaticAllocator};
use crate::control::{Dtvsc, Pid, ReferenceFilter, velocity_reference};
use crate::error::{MarineError, Result};
use crate::estimate::{Ekf, EkfConfig, GainForm, LinearisePoint};
use crate::fdi::{Reconfigurator, ThrusterFault};
use crate::math::{rot_z, rot_z_sc, ssa};
use crate::sim::{Commands, Controller, Measurements};
use crate::vessel::Vessel3;

/// DP control law.
pub enum Law {
    /// Discrete-time variable-structure control (Theorem 1) with velocity-reference gain `k_p`
    /// (1/s per DOF).
    Dtvsc {
        /// The controller.
        ctrl: Box<Dtvsc>,
        /// Position feedback gain of `nu*`.
        k_p: Vector3<f64>,
    },
    /// PID ([`crate::control::PidForm`]: NED MIMO or body-frame station keeping).
    Pid(Box<Pid>),
}

/// Thrust allocation.
pub enum Allocation {
    /// Thesis Sec 4.6 / Ch. 5: low-pass static + high-pass dynamic allocation with DLS.
    Dynamic(Box<DynamicAllocator>),
    /// Static allocation of the low-passed demand (extended thrust).
    Static(Box<StaticAllocator>),
    /// Constrained QP allocation (Clarabel).
    Qp(Box<QpAllocator>),
    /// Weighted pseudo-inverse over the vessel's thruster bank (any thruster types).
    Pinv(Box<PinvAllocator>),
    /// Fixed-direction QP over thrusters held at the angles `alpha` (rad).
    FixedQp(Box<FixedQpAllocator>, Vec<f64>),
    /// The reconfiguration bank c0..c6 of eq (4.63) over six fixed-direction thrusters held at
    /// the angles `alpha` (rad): c0 while `fault` is `None`, else the law of that fault (set by the
    /// [`Supervisor`]).
    Reconfig {
        /// The bank.
        bank: Box<Reconfigurator>,
        /// The fault the allocation accounts for.
        fault: Option<ThrusterFault>,
        /// The thrusters' fixed angles, rad.
        alpha: Vec<f64>,
    },
}

/// What a [`Supervisor`] decides after watching one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Supervision {
    /// The thruster fault the allocation is to account for from the next sample on (only an
    /// [`Allocation::Reconfig`] acts on it; `None`: nominal allocation).
    pub fault: Option<ThrusterFault>,
    /// The generalised force (N, N, N m) the estimator is to take as applied over the coming
    /// sample (`None`: the allocator's achieved force).
    pub tau_applied: Option<Vector3<f64>>,
}

/// A supervisor of the DP loop, called at every control sample after the allocation with the
/// measurements and the commands (the FDI chain of thesis Ch. 4 is one). It may keep its own
/// channels, logged after the DP system's.
pub trait Supervisor: Send + Sync {
    /// Watches sample `t` (s): the measurements and the commands just allocated.
    fn observe(&mut self, t: f64, meas: &Measurements, cmd: &Commands) -> Result<Supervision>;
    /// Names of the supervisor's logged channels.
    fn log_names(&self) -> &[String];
    /// Current values of those channels.
    fn log(&self, out: &mut [f64]);
}

/// State estimate source.
pub enum Estimator {
    /// True low-frequency state (thesis Ch. 5).
    State,
    /// Wave-filtering EKF (multi-rate).
    Ekf(Box<Ekf>),
    /// Measured pose (GNSS + compass) through a first-order low-pass of time constant `time_constant`
    /// (s) sampled every `h` (s); the velocity is the filter's own derivative `(eta_m - eta_f) / T_f`
    /// rotated into the body frame.
    LowPass(LowPass),
}

/// State of [`Estimator::LowPass`].
#[derive(Debug, Clone, PartialEq)]
pub struct LowPass {
    time_constant: f64,
    h: f64,
    eta_f: Vector3<f64>,
    started: bool,
}

impl LowPass {
    /// The time constant (s) of the measured-pose low-pass when none is given (the binding's
    /// `DpLoop` and `Pid` feedback "measured").
    pub const DEFAULT_TIME_CONSTANT: f64 = 10.0;

    /// A filter of time constant `time_constant` (s, > 0) sampled every `h` (s).
    pub fn new(time_constant: f64, h: f64) -> Result<Self> {
        crate::error::check::positive("controller.filter_time_constant", time_constant)?;
        crate::error::check::positive("control_dt", h)?;
        Ok(Self { time_constant, h, eta_f: Vector3::zeros(), started: false })
    }

    fn step(&mut self, eta_m: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let mut y = *eta_m;
        if !self.started {
            self.eta_f = y;
            self.started = true;
        }
        // continuous heading for the filter
        y[2] = self.eta_f[2] + ssa(y[2] - self.eta_f[2]);
        let a = -(-self.h / self.time_constant).exp_m1();
        let eta_dot = (y - self.eta_f) / self.time_constant;
        self.eta_f += (y - self.eta_f) * a;
        (self.eta_f, rot_z(self.eta_f[2]).transpose() * eta_dot)
    }
}

/// Channels logged by [`DpSystem`] (`nis`, the EKF's normalised innovation squared, only with
/// the EKF estimator).
pub const LOG_NAMES: [&str; 24] = [
    "north_d",
    "east_d",
    "psi_d",
    "north_hat",
    "east_hat",
    "psi_hat",
    "u_hat",
    "v_hat",
    "r_hat",
    "b_x",
    "b_y",
    "b_n",
    "tau_c_x",
    "tau_c_y",
    "tau_c_n",
    "tau_a_x",
    "tau_a_y",
    "tau_a_n",
    "s_u",
    "s_v",
    "s_r",
    "nis",
    "u_d",
    "v_d",
];

/// Channels logged by [`DpSystem`] with [`DpLog::Demand`].
pub const DEMAND_LOG_NAMES: [&str; 3] = ["tau_cmd_x", "tau_cmd_y", "tau_cmd_n"];

/// The assembled DP system (a [`Controller`] of the engine).
pub struct DpSystem {
    law: Law,
    alloc: Allocation,
    est: Estimator,
    reference: Option<ReferenceFilter>,
    full_log: bool,
    tau_prev: Vector3<f64>,
    log_names: Vec<String>,
    log: [f64; 24],
    /// The pseudo-inverse allocation's angles (a steerable azimuth at no demand keeps its own).
    a_buf: Vec<f64>,
    /// Reference feed-forward of the PID ([`LawSpec::PidFeedforward`]): `(M, D)` of the design model.
    pid_ff: Option<(Matrix3<f64>, Matrix3<f64>)>,
    /// Bias feed-forward of the PID ([`LawSpec::PidBiasFeedforward`]): `R(psi_hat)^T b_hat`.
    pid_bias_ff: bool,
    supervisor: Option<Box<dyn Supervisor>>,
    /// The system's channel count (the supervisor's follow in `log_names`).
    n_own_log: usize,
}

impl DpSystem {
    /// Assembles the system; `n_thrusters` is the size of the engine's thruster bank; without a
    /// reference filter the set-point is used directly. Logs [`LOG_NAMES`].
    pub fn new(
        law: Law,
        alloc: Allocation,
        est: Estimator,
        reference: Option<ReferenceFilter>,
        n_thrusters: usize,
    ) -> Result<Self> {
        Self::with_log(law, alloc, est, reference, n_thrusters, true)
    }

    /// [`DpSystem::new`] logging [`LOG_NAMES`] (`full_log`) or [`DEMAND_LOG_NAMES`] (the names
    /// made once, for the log kept).
    fn with_log(
        law: Law,
        alloc: Allocation,
        est: Estimator,
        reference: Option<ReferenceFilter>,
        n_thrusters: usize,
        full_log: bool,
    ) -> Result<Self> {
        if let Estimator::Ekf(e) = &est
            && e.n_u() != 3
        {
            return Err(MarineError::config(
                "dp.ekf.t_bar",
                format!("{} inputs", e.n_u()),
                "an EKF built with T_bar = I_3 (generalised-force input)",
            ));
        }
        // the innovation statistic exists only with the EKF: without it the channel is left out
        // (no all-NaN column)
        let nis = matches!(est, Estimator::Ekf(_));
        let log_names = if full_log { &LOG_NAMES[..] } else { &DEMAND_LOG_NAMES[..] };
        Ok(Self {
            law,
            alloc,
            est,
            reference,
            full_log,
            tau_prev: Vector3::zeros(),
            log_names: log_names.iter().filter(|s| nis || **s != "nis").map(|s| (*s).to_owned()).collect(),
            log: [0.0; 24],
            a_buf: vec![0.0; n_thrusters],
            pid_ff: None,
            pid_bias_ff: false,
            supervisor: None,
            n_own_log: log_names.len() - usize::from(full_log && !nis),
        })
    }

    /// Installs the supervisor of the loop (its channels are logged after the system's).
    pub fn set_supervisor(&mut self, supervisor: Box<dyn Supervisor>) {
        self.log_names.truncate(self.n_own_log);
        self.log_names.extend(supervisor.log_names().iter().cloned());
        self.supervisor = Some(supervisor);
    }

    fn allocate(&mut self, tau: &Vector3<f64>, cmd: &mut Commands) -> Result<Vector3<f64>> {
        let n = cmd.thrust.len();
        let copy = |out: &crate::alloc::AllocOutput, cmd: &mut Commands| -> Result<Vector3<f64>> {
            if out.f.len() != n {
                return Err(MarineError::config(
                    "dp.allocation",
                    format!("{} thrusters", out.f.len()),
                    format!("the vessel's {n} thrusters"),
                ));
            }
            cmd.thrust.copy_from_slice(out.f.as_slice());
            cmd.alpha.copy_from_slice(out.alpha.as_slice());
            Ok(out.tau_achieved)
        };
        match &mut self.alloc {
            Allocation::Dynamic(a) => copy(a.step(tau)?, cmd),
            Allocation::Static(a) => copy(a.step(tau)?, cmd),
            Allocation::Qp(a) => copy(a.allocate(tau)?, cmd),
            Allocation::Pinv(a) => {
                pinv_into(a, &mut self.a_buf, tau, cmd)?;
                Ok(*tau)
            }
            Allocation::FixedQp(a, alpha) => {
                let out = a.allocate(tau)?;
                cmd.thrust.copy_from_slice(out.u.as_slice());
                cmd.alpha.copy_from_slice(alpha);
                Ok(out.tau_achieved)
            }
            Allocation::Reconfig { bank, fault, alpha } => {
                let out = bank.allocate(tau, *fault)?;
                cmd.thrust.copy_from_slice(out.u.as_slice());
                cmd.alpha.copy_from_slice(alpha);
                Ok(out.tau)
            }
        }
    }

    /// The force demand `tau_c` (body frame, N, N, N m) of the last [`Controller::step`] (zeros
    /// before the first): the law's output, before allocation (the `tau_c_*` / `tau_cmd_*` log
    /// channel).
    pub fn demand(&self) -> Vector3<f64> {
        let o = if self.full_log { 12 } else { 0 };
        Vector3::new(self.log[o], self.log[o + 1], self.log[o + 2])
    }

    /// The generalised force the allocation delivers for the last demand, `T(alpha) f` (the
    /// `tau_a_*` log channel; the EKF's input at the next sample).
    pub fn tau_achieved(&self) -> Vector3<f64> {
        self.tau_prev
    }
}

impl Controller for DpSystem {
    fn step(&mut self, _k: u64, t: f64, meas: &Measurements, cmd: &mut Commands) -> Result<()> {
        self.step_sc(t, meas, None, cmd)
    }

    fn step_in_engine(
        &mut self,
        _k: u64,
        t: f64,
        meas: &Measurements,
        psi_sin_cos: (f64, f64),
        cmd: &mut Commands,
    ) -> Result<()> {
        self.step_sc(t, meas, Some(psi_sin_cos), cmd)
    }

    fn log_names(&self) -> &[String] {
        &self.log_names
    }

    fn log(&self, out: &mut [f64]) {
        let n = self.n_own_log;
        out[..n].copy_from_slice(&self.log[..n]);
        if let Some(s) = &self.supervisor {
            s.log(&mut out[n..]);
        }
    }
}

impl DpSystem {
    /// [`Controller::step`]; `engine`: `Some(meas.eta[2].sin_cos())` when called by the engine
    /// ([`Controller::step_in_engine`]: `meas.eta`, `meas.nu`, `meas.eta_ref` finite). With state
    /// feedback the estimate is `meas.eta`, so that `sin_cos` is the law's, and without a reference
    /// filter the PID's inputs are then known finite (not checked again). Same arithmetic either way.
    fn step_sc(&mut self, t: f64, meas: &Measurements, engine: Option<(f64, f64)>, cmd: &mut Commands) -> Result<()> {
        // the built-in station keeping in the engine (state feedback, no reference filter, PID
        // without feed-forward, pseudo-inverse, demand log, no supervisor): the general path below
        // with its constant choices made (same arithmetic)
        if let Some(sc) = engine
            && !self.full_log
            && self.reference.is_none()
            && self.supervisor.is_none()
            && self.pid_ff.is_none()
            && !self.pid_bias_ff
            && let (Estimator::State, Law::Pid(pid), Allocation::Pinv(a)) = (&self.est, &mut self.law, &self.alloc)
        {
            let z = Vector3::zeros();
            let tau_c = pid.step_finite(&meas.eta, &meas.nu, &meas.eta_ref, &z, &z, sc)?;
            pinv_into(a, &mut self.a_buf, &tau_c, cmd)?;
            self.tau_prev = tau_c;
            self.log[0..3].copy_from_slice(tau_c.as_slice());
            return Ok(());
        }
        // sin/cos of psi_hat when known (state feedback: psi_hat = meas.eta[2])
        let psi_sc = match self.est {
            Estimator::State => engine,
            _ => None,
        };
        let inputs_finite = psi_sc.is_some() && self.reference.is_none();
        let (eta_d, eta_d_dot, eta_d_ddot) = match &mut self.reference {
            Some(r) => r.step(&meas.eta_ref)?,
            None => (meas.eta_ref, Vector3::zeros(), Vector3::zeros()),
        };
        // nis: the EKF's innovation statistic (None without an EKF: no log channel)
        let (eta_hat, nu_hat, b_hat, nis) = match &mut self.est {
            Estimator::State => (meas.eta, meas.nu, Vector3::zeros(), None),
            Estimator::LowPass(f) => {
                let (eta, nu) = f.step(&meas.eta_m);
                (eta, nu, Vector3::zeros(), None)
            }
            Estimator::Ekf(ekf) => {
                let z = [meas.eta_m[0], meas.eta_m[1], meas.eta_m[2]];
                let rep = ekf.step(self.tau_prev.as_slice(), &z, &meas.eta_new)?;
                (ekf.eta_lf(), ekf.nu_lf(), ekf.bias(), Some(rep.nis))
            }
        };
        let (tau_c, s, nu_d) = match &mut self.law {
            Law::Dtvsc { ctrl, k_p } => {
                let nu_star = velocity_reference(&eta_hat, &eta_d, &eta_d_dot, k_p);
                let out = ctrl.step(&nu_hat, &nu_star, eta_hat[2], &b_hat)?;
                (out.tau, out.s, nu_star)
            }
            Law::Pid(pid) => {
                // reference feed-forward `M nu_d_dot + D nu_d` with `nu_d = R(psi)^T eta_d_dot`,
                // `nu_d_dot = R^T eta_d_ddot - S(r) R^T eta_d_dot`, passed as a negative "wind" load
                let rot = || psi_sc.map_or_else(|| rot_z(eta_hat[2]), |(s, c)| rot_z_sc(s, c));
                let ff = match &self.pid_ff {
                    _ if self.pid_bias_ff => rot().transpose() * b_hat,
                    Some((m, d)) => {
                        let rt = rot().transpose();
                        let nu_d = rt * eta_d_dot;
                        let r = nu_hat[2];
                        let nu_d_dot = rt * eta_d_ddot - Vector3::new(-r * nu_d[1], r * nu_d[0], 0.0);
                        -(m * nu_d_dot + d * nu_d)
                    }
                    None => Vector3::zeros(),
                };
                if !inputs_finite {
                    Pid::check_inputs(&eta_hat, &nu_hat, &eta_d, &eta_d_dot, &ff)?;
                }
                let sc = psi_sc.unwrap_or_else(|| eta_hat[2].sin_cos());
                let tau = pid.step_finite(&eta_hat, &nu_hat, &eta_d, &eta_d_dot, &ff, sc)?;
                (tau, Vector3::zeros(), Vector3::zeros())
            }
        };
        let tau_a = self.allocate(&tau_c, cmd)?;
        self.tau_prev = tau_a;
        if let Some(sup) = &mut self.supervisor {
            let s = sup.observe(t, meas, cmd)?;
            if let Some(tau) = s.tau_applied {
                self.tau_prev = tau;
            }
            if let Allocation::Reconfig { fault, .. } = &mut self.alloc {
                *fault = s.fault;
            }
        }
        let l = &mut self.log;
        if !self.full_log {
            l[0..3].copy_from_slice(tau_c.as_slice());
            return Ok(());
        }
        let nu_d = if let Law::Pid(_) = self.law {
            psi_sc.map_or_else(|| rot_z(eta_hat[2]), |(s, c)| rot_z_sc(s, c)).transpose() * eta_d_dot
        } else {
            nu_d
        };
        l[0..3].copy_from_slice(eta_d.as_slice());
        l[3..6].copy_from_slice(eta_hat.as_slice());
        l[6..9].copy_from_slice(nu_hat.as_slice());
        l[9..12].copy_from_slice(b_hat.as_slice());
        l[12..15].copy_from_slice(tau_c.as_slice());
        l[15..18].copy_from_slice(tau_a.as_slice());
        l[18..21].copy_from_slice(s.as_slice());
        let k = match nis {
            Some(x) => {
                l[21] = x;
                22
            }
            None => 21,
        };
        l[k] = nu_d[0];
        l[k + 1] = nu_d[1];
        Ok(())
    }
}

/// The pseudo-inverse allocation of `tau` written into `cmd` (`a_buf`: the allocator's angles).
fn pinv_into(a: &PinvAllocator, a_buf: &mut [f64], tau: &Vector3<f64>, cmd: &mut Commands) -> Result<()> {
    let n = cmd.thrust.len();
    if a.len() != n || cmd.alpha.len() != n || a_buf.len() != n {
        return Err(MarineError::config(
            "dp.allocation",
            format!("{} thrusters", a.len()),
            format!("the vessel's {n} thrusters"),
        ));
    }
    if a.has_steerable() {
        // a steerable azimuth at (almost) no demand keeps the allocator's previous angle
        a.allocate(tau, &mut cmd.thrust, a_buf);
        cmd.alpha.copy_from_slice(a_buf);
    } else {
        a.allocate(tau, &mut cmd.thrust, &mut cmd.alpha);
    }
    Ok(())
}

/// Initial EKF state for a vessel at rest at `eta0` (all other states zero).
pub fn ekf_initial_state(n: usize, eta0: &Vector3<f64>) -> DVector<f64> {
    let mut x = DVector::zeros(n);
    x[6] = eta0[0];
    x[7] = eta0[1];
    x[8] = eta0[2];
    x
}

/// The 15-state wave-filtering EKF of a full-scale vessel (no thruster-disturbance states,
/// `T_bar = I`: the input is the commanded generalised force) with the full-scale tuning rules
/// (used by [`crate::studies::dp_fullscale`] and the capability time domain):
/// WF model `w0` (rad/s), relative damping `lambda`, stationary WF standard deviations `wf_std`
/// (m, m, rad; floored at 1e-6), measurement variances `r` (m^2, m^2, rad^2), sample time `h` (s);
/// bias random walk `(1e-3 M_ii)^2`, velocity process noise `(1e-2 M_ii)^2` (covers the thruster
/// lags), yaw entries of both `(1e-3 sqrt(M_33 M_22))^2`, `(1e-2 sqrt(M_33 M_22))^2` (N^2 m^2 s).
pub fn ekf_for_vessel(
    v: &Vessel3,
    w0: f64,
    lambda: f64,
    wf_std: &Vector3<f64>,
    r: &Vector3<f64>,
    h: f64,
) -> Result<Ekf> {
    let std = wf_std.map(|s| s.max(1e-6));
    let m = v.M();
    let cfg = EkfConfig {
        m: *m,
        d: v.linearised_damping(),
        t_bar: DMatrix::identity(3, 3),
        estimate_d: false,
        omega0: Vector3::repeat(w0),
        zeta: Vector3::repeat(lambda),
        sigma_w: std / (lambda * w0).sqrt(),
        q_w: Vector3::repeat(1.0),
        // bias random walk ~ 1 % of the vessel's weight-scaled loads per sqrt(s)
        q_b: Vector3::new(
            (1e-3 * m[(0, 0)]).powi(2),
            (1e-3 * m[(1, 1)]).powi(2),
            (1e-3 * m[(2, 2)].sqrt() * m[(1, 1)].sqrt()).powi(2),
        ),
        q_d: vec![],
        // force density covering the thruster lags: ~ (1e-3 g M)^2 s; the yaw moment density is
        // that force at the lever sqrt(M_33 / M_22) (as q_b; DESIGN.md §4 "osvfs": `(1e-2 M_33)^2`,
        // a force at a 500 m lever for the OSV, made the yaw-rate estimate 20x noisier than the truth)
        q_nu: Vector3::new(
            (1e-2 * m[(0, 0)]).powi(2),
            (1e-2 * m[(1, 1)]).powi(2),
            (1e-2 * m[(2, 2)].sqrt() * m[(1, 1)].sqrt()).powi(2),
        ),
        r: *r,
        h,
        gain_form: GainForm::Exact,
        gate_probability: None,
        linearise_at: LinearisePoint::Prior,
    };
    let n = 15;
    let mut p0 = DMatrix::<f64>::identity(n, n);
    for i in 9..12 {
        p0[(i, i)] = (1e-2 * m[(i - 9, i - 9)]).powi(2);
    }
    Ekf::new(cfg, &ekf_initial_state(n, &Vector3::zeros()), &p0)
}
