//! The typed description of a DP system ([`DpSystemSpec`]) and the one place it is assembled
//! from a vessel ([`DpSystem::build`]): every EKF configuration, DP law and allocator of the
//! DP studies, the scenario kind `dp`, the sweep batches and the time-domain capability is
//! built here from the vessel's `M`, linearised `D` and thruster list.

use nalgebra::{DMatrix, Vector3};

use super::{Allocation, DpSystem, Estimator, Law, LowPass, ekf_initial_state};
use crate::actuator::{ThrusterSpec, config_column};
use crate::alloc::{
    AzimuthGeometry, DynamicAllocator, DynamicConfig, FixedQpAllocator, FixedQpConfig, PinvAllocator, QpAllocator,
    QpConfig, QpSolver, StaticAllocator,
};
use crate::control::{
    Dtvsc, DtvscConfig, IntegralMode, Pid, PidConfig, PidForm, PidGains, ReferenceFilter, design_gains,
};
use crate::error::{MarineError, Result, check};
use crate::estimate::{Ekf, EkfConfig, GainForm, LinearisePoint};
use crate::fdi::{Reconfigurator, ThrusterConfig};
use crate::vessel::Vessel3;

/// A complete DP system: estimator -> law -> allocation, sampled every `h` seconds behind a
/// reference filter.
#[derive(Debug, Clone, PartialEq)]
pub struct DpSystemSpec {
    /// State estimate source.
    pub estimator: EstimatorSpec,
    /// DP control law.
    pub law: LawSpec,
    /// Thrust allocation.
    pub allocation: AllocSpec,
    /// Reference filter of the set-points (`None`: the set-point itself, `eta_d_dot = 0`).
    pub reference: Option<ReferenceSpec>,
    /// Control (and EKF) sample time, s.
    pub h: f64,
    /// Logged channels.
    pub log: DpLog,
}

/// Channels a [`DpSystem`] logs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DpLog {
    /// The channels of [`super::LOG_NAMES`] (reference, estimate, demand, achieved force, surface;
    /// 24 with the EKF, 23 without: `nis` only with the EKF).
    Full,
    /// Only the force demand, [`super::DEMAND_LOG_NAMES`] (cheaper in long sweeps).
    Demand,
}

/// Third-order reference filter (eq 4.55 form of [`ReferenceFilter`]): natural frequency
/// `omega` (rad/s) and damping `zeta` per DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSpec {
    /// Natural frequencies, rad/s.
    pub omega: Vector3<f64>,
    /// Relative damping.
    pub zeta: Vector3<f64>,
}

impl ReferenceSpec {
    /// `omega` rad/s in every DOF, critically damped.
    pub fn uniform(omega: f64) -> Self {
        Self { omega: Vector3::repeat(omega), zeta: Vector3::repeat(1.0) }
    }
}

/// State estimate source.
#[derive(Debug, Clone, PartialEq)]
pub enum EstimatorSpec {
    /// True low-frequency state (thesis Ch. 5 "state feedback").
    State,
    /// Wave-filtering EKF (15 states, `T_bar = I_3`: the input is the generalised force).
    Ekf(EkfSpec),
    /// Measured pose through a first-order low-pass of time constant `time_constant` (s).
    LowPass {
        /// Filter time constant, s.
        time_constant: f64,
    },
}

/// Tuning of the wave-filtering EKF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EkfSpec {
    /// Explicit tuning (model-scale studies): WF model `omega0`, `zeta`, intensity `sigma_w`
    /// (unit `q_w`), bias random walk `q_b`, velocity process noise `q_nu`, measurement variances
    /// `r`; initial covariance `p0_pose I` except `p0_bias` (N^2, N^2, N^2 m^2) on the bias states.
    Tuned {
        /// WF natural frequencies, rad/s.
        omega0: Vector3<f64>,
        /// WF relative damping.
        zeta: Vector3<f64>,
        /// WF intensities.
        sigma_w: Vector3<f64>,
        /// Bias random-walk intensities.
        q_b: Vector3<f64>,
        /// Velocity process-noise densities.
        q_nu: Vector3<f64>,
        /// Measurement variances (m^2, m^2, rad^2).
        r: Vector3<f64>,
        /// Initial variance of every state but the bias.
        p0_pose: f64,
        /// Initial variances of the bias states.
        p0_bias: Vector3<f64>,
    },
    /// The full-scale rules scaled with the vessel's inertia ([`crate::dpsystem::ekf_for_vessel`]):
    /// WF model `w0`, `lambda`, stationary WF standard deviations `wf_std`, measurement variances `r`.
    Scaled {
        /// WF natural frequency, rad/s.
        w0: f64,
        /// WF relative damping.
        lambda: f64,
        /// Stationary WF standard deviations (m, m, rad).
        wf_std: Vector3<f64>,
        /// Measurement variances (m^2, m^2, rad^2).
        r: Vector3<f64>,
    },
}

/// DP control law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LawSpec {
    /// DTVSC of Theorem 1 with sector `gamma` and position gain `k_p` (1/s) in `nu*`.
    Dtvsc {
        /// Surface and reaching gains.
        gains: DtvscGains,
        /// Sector width of the switching term.
        gamma: Vector3<f64>,
        /// Position feedback gain of `nu*`, 1/s.
        k_p: Vector3<f64>,
    },
    /// PID ([`Pid`]) of the given form.
    Pid {
        /// Gains.
        gains: PidGainSpec,
        /// NED MIMO or body-frame form.
        form: PidForm,
    },
    /// NED MIMO PID ([`PidForm::Ned`]) plus the reference model's feed-forward
    /// `M nu_d_dot + D nu_d` (`nu_d = R(psi)^T eta_d_dot`, `M` and linearised `D` of the vessel):
    /// the PID "with reference feed-forward" of DP practice, which tracks the reference
    /// trajectory of a move as the DTVSC does through `nu*`.
    PidFeedforward {
        /// Gains.
        gains: PidGainSpec,
    },
    /// NED MIMO PID ([`PidForm::Ned`]) plus the estimated bias as feed-forward,
    /// `R(psi_hat)^T b_hat` (the fault campaign of Ch. 4: the EKF's slowly-varying environment
    /// estimate compensated directly, the integral left for the rest).
    PidBiasFeedforward {
        /// Gains.
        gains: PidGainSpec,
    },
}

/// Gains of the DTVSC.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DtvscGains {
    /// Fixed surface `lambda1`, `lambda2`, reaching pole `lambda_u` and integral action.
    Fixed {
        /// Surface coefficient 1.
        lambda1: Vector3<f64>,
        /// Surface coefficient 2.
        lambda2: Vector3<f64>,
        /// Reaching pole.
        lambda_u: Vector3<f64>,
        /// Integral action.
        integral: IntegralMode,
    },
    /// Placed for `h` by [`design_gains`]: velocity-loop bandwidth `omega_v` (rad/s), double
    /// surface root, integral gain `omega_i` (1/s^2).
    Designed {
        /// Velocity-loop bandwidth, rad/s.
        omega_v: Vector3<f64>,
        /// Double root of the sliding surface.
        surface_root: Vector3<f64>,
        /// Integral gain target, 1/s^2.
        omega_i: Vector3<f64>,
    },
}

/// Gains of the PID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PidGainSpec {
    /// [`PidGains::pole_placement`] with natural frequencies `w_n`, damping `zeta` and integral
    /// pole `integral_ratio w_n`. With `pi_where_damped`, a DOF whose hull damping dominates
    /// (`D_ii / M_ii >= w_n (2 zeta + integral_ratio)`, e.g. OSV yaw) gets the decoupled PI law
    /// of `D_ii nu_i = tau_i` with a double pole at `-w_n`: `K_p = 2 zeta w_n D_ii`,
    /// `K_i = w_n^2 D_ii`, `K_d = 0` (instead of a negative `K_d`).
    PolePlacement {
        /// Natural frequencies, rad/s.
        w_n: Vector3<f64>,
        /// Relative damping.
        zeta: Vector3<f64>,
        /// Integral pole over `w_n`.
        integral_ratio: f64,
        /// Replace damping-cancelling DOFs by the PI law.
        pi_where_damped: bool,
    },
    /// Fossen's rule of thumb, [`PidGains::from_bandwidth`] (diagonal).
    Bandwidth {
        /// Natural frequencies, rad/s.
        omega_n: Vector3<f64>,
        /// Relative damping.
        zeta: f64,
    },
    /// Explicit gain matrices.
    Gains(PidGains),
}

/// Thrust allocation.
#[derive(Debug, Clone, PartialEq)]
pub enum AllocSpec {
    /// Weighted pseudo-inverse over the thruster list (any thruster types).
    Pinv,
    /// Static extended-thrust allocation of the azimuths (eq 4.69), optionally of the low-passed
    /// demand (time constants, s).
    Static {
        /// LP time constants, s (`None`: raw demand).
        lp_time_constant: Option<Vector3<f64>>,
    },
    /// Sec 4.6: LP static + HP dynamic allocation with DLS (azimuths only).
    Dynamic(DynamicSpec),
    /// Constrained QP over the azimuths: slew limits `rate_max` (rad/s, one per thruster, or the
    /// same for all when of length 1), angle-change weight `w_change`, solved by `solver`
    /// (dense active set with Clarabel as fallback, or Clarabel alone).
    Qp {
        /// Azimuth slew limits, rad/s.
        rate_max: Vec<f64>,
        /// Weight of the angle change.
        w_change: f64,
        /// QP solver.
        solver: QpSolver,
    },
    /// Fixed-direction QP (eq 4.62 with box limits) over the thrusters at their fixed angles.
    FixedQp {
        /// Weight of the thrust change.
        w_change: f64,
        /// QP solver.
        solver: QpSolver,
    },
    /// The reconfiguration bank c0..c6 of eq (4.63) (thesis Sec 4.5, Fig 4.6) over six
    /// fixed-direction thrusters with the pairs of eq (4.7): c0 until a [`super::Supervisor`]
    /// names a fault, then that fault's law; saturated demands fall back to the weighted fit with
    /// the yaw row scaled by `1 / yaw_scale_m`.
    Reconfig {
        /// Length scale of the yaw row in the saturated fallback, m.
        yaw_scale_m: f64,
    },
}

/// The dynamic allocation (thesis Sec 4.6): its settings, with or without the thrusters' lower
/// limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicSpec {
    /// The filters and DLS dampings ([`DynamicConfig`], the one home of their Ch. 5 values).
    pub config: DynamicConfig,
    /// Respect the thrusters' lower limits `f_min` (non-reversible azimuths).
    pub thrust_min: bool,
}

impl DynamicSpec {
    /// The thesis Ch. 5 settings of [`DynamicConfig::chapter5`], with or without the thrusters'
    /// lower limits.
    pub fn chapter5(thrust_min: bool) -> Self {
        Self { config: DynamicConfig::chapter5(), thrust_min }
    }
}

impl DpSystemSpec {
    /// The built-in station keeping (scenario kind `dp`, sweeps, time-domain capability): the
    /// body-frame PID ([`PidForm::Body`], anti-windup bound `integral_limit`) on the set-point
    /// itself (no reference filter), weighted pseudo-inverse allocation, demand-only log.
    pub fn station_keeping(gains: PidGainSpec, integral_limit: Vector3<f64>, estimator: EstimatorSpec, h: f64) -> Self {
        Self {
            estimator,
            law: LawSpec::Pid { gains, form: PidForm::Body { integral_limit } },
            allocation: AllocSpec::Pinv,
            reference: None,
            h,
            log: DpLog::Demand,
        }
    }

    /// Checks the combination before anything is built: a one-line [`MarineError::Config`]
    /// naming the field; the allocations it offers instead are those of [`ALLOCATIONS`] that
    /// take the thruster it names.
    pub fn check(&self, thrusters: &[ThrusterSpec]) -> Result<()> {
        check::positive("control_dt", self.h)?;
        let takes = self.allocation.takes();
        let misfit = thrusters.iter().find(|s| match takes {
            Takes::Any => false,
            Takes::Steerable => !s.steerable(),
            Takes::FixedDirection => s.steerable(),
        });
        if let Some(s) = misfit {
            let (what, other) = if s.steerable() {
                ("the steerable azimuth", Takes::FixedDirection)
            } else {
                ("the fixed-direction thruster", Takes::Steerable)
            };
            let why = if other == Takes::Steerable {
                "allocate steerable azimuths only"
            } else {
                "keep every thruster at its angle"
            };
            return Err(MarineError::config(
                "dp.allocation",
                format!("{} with {what} {:?}", self.allocation.name(), s.name),
                format!("{} ({} {why})", allocation_names(|t| t != other), allocation_names(|t| t == other)),
            ));
        }
        Ok(())
    }
}

/// The thrusters an allocation takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Takes {
    /// Any thruster (the pseudo-inverse of the configuration matrix at the thrusters' angles).
    Any,
    /// Steerable azimuths only (the angle is an allocation variable).
    Steerable,
    /// Fixed-direction thrusters only (every thruster kept at its angle).
    FixedDirection,
}

/// Every allocation of [`AllocSpec`] by its scenario-file name, with the thrusters it takes:
/// the one list behind every "expected" of an allocation name (a test checks it is complete).
pub const ALLOCATIONS: [(&str, Takes); 6] = [
    ("pinv", Takes::Any),
    ("static", Takes::Steerable),
    ("dynamic", Takes::Steerable),
    ("qp", Takes::Steerable),
    ("fixed_qp", Takes::FixedDirection),
    ("reconfig", Takes::FixedDirection),
];

/// The names of [`ALLOCATIONS`] whose thrusters satisfy `keep`, as `"a", "b" or "c"`.
pub fn allocation_names(keep: impl Fn(Takes) -> bool) -> String {
    let names: Vec<String> = ALLOCATIONS.iter().filter(|(_, t)| keep(*t)).map(|(n, _)| format!("{n:?}")).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

impl AllocSpec {
    /// The variant's name as in a scenario file.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pinv => "pinv",
            Self::Static { .. } => "static",
            Self::Dynamic(_) => "dynamic",
            Self::Qp { .. } => "qp",
            Self::FixedQp { .. } => "fixed_qp",
            Self::Reconfig { .. } => "reconfig",
        }
    }

    /// The thrusters the variant takes ([`ALLOCATIONS`]).
    pub fn takes(&self) -> Takes {
        ALLOCATIONS.iter().find(|(n, _)| *n == self.name()).map_or(Takes::Any, |(_, t)| *t)
    }
}

impl EkfSpec {
    /// The EKF of this tuning for the vessel `v`, sampled at `h` (s).
    pub fn build(&self, v: &Vessel3, h: f64) -> Result<Ekf> {
        match *self {
            EkfSpec::Scaled { w0, lambda, wf_std, r } => super::ekf_for_vessel(v, w0, lambda, &wf_std, &r, h),
            EkfSpec::Tuned { omega0, zeta, sigma_w, q_b, q_nu, r, p0_pose, p0_bias } => {
                let cfg = EkfConfig {
                    m: *v.M(),
                    d: v.linearised_damping(),
                    t_bar: DMatrix::identity(3, 3),
                    estimate_d: false,
                    omega0,
                    zeta,
                    sigma_w,
                    q_w: Vector3::repeat(1.0),
                    q_b,
                    q_d: vec![],
                    q_nu,
                    r,
                    h,
                    gain_form: GainForm::Exact,
                    gate_probability: None,
                    linearise_at: LinearisePoint::Prior,
                };
                let n = 15;
                let mut p0 = DMatrix::<f64>::identity(n, n) * p0_pose;
                for i in 9..12 {
                    p0[(i, i)] = p0_bias[i - 9];
                }
                Ekf::new(cfg, &ekf_initial_state(n, &Vector3::zeros()), &p0)
            }
        }
    }
}

/// The gain matrices of `spec` for the vessel `v`.
pub fn pid_gains(spec: &PidGainSpec, v: &Vessel3) -> Result<PidGains> {
    let (w_n, zeta, ratio, pi) = match *spec {
        PidGainSpec::Gains(g) => return Ok(g),
        PidGainSpec::Bandwidth { omega_n, zeta } => {
            return Ok(PidGains::from_bandwidth(v.M(), &v.linearised_damping(), &omega_n, zeta));
        }
        PidGainSpec::PolePlacement { w_n, zeta, integral_ratio, pi_where_damped } => {
            (w_n, zeta, integral_ratio, pi_where_damped)
        }
    };
    let d = v.linearised_damping();
    let m = v.M();
    let mut g = PidGains::pole_placement(m, &d, &w_n, &zeta, ratio)?;
    if pi {
        for i in 0..3 {
            if d[(i, i)] / m[(i, i)] >= w_n[i] * (2.0 * zeta[i] + ratio) {
                for j in 0..3 {
                    for k in [&mut g.kp, &mut g.kd, &mut g.ki] {
                        k[(i, j)] = 0.0;
                        k[(j, i)] = 0.0;
                    }
                }
                g.kp[(i, i)] = 2.0 * zeta[i] * w_n[i] * d[(i, i)];
                g.ki[(i, i)] = w_n[i] * w_n[i] * d[(i, i)];
            }
        }
    }
    Ok(g)
}

impl LawSpec {
    /// The law for the vessel `v`, sampled at `h` (s).
    pub fn build(&self, v: &Vessel3, h: f64) -> Result<Law> {
        match *self {
            LawSpec::Dtvsc { gains, gamma, k_p } => {
                let (lambda1, lambda2, lambda_u, integral) = match gains {
                    DtvscGains::Fixed { lambda1, lambda2, lambda_u, integral } => {
                        (lambda1, lambda2, lambda_u, integral)
                    }
                    DtvscGains::Designed { omega_v, surface_root, omega_i } => {
                        let (l1, l2, lu, k_i) = design_gains(h, &omega_v, &surface_root, &omega_i)?;
                        (l1, l2, lu, IntegralMode::Velocity(k_i))
                    }
                };
                let ctrl = Dtvsc::new(DtvscConfig {
                    m: *v.M(),
                    d: v.linearised_damping(),
                    h,
                    lambda1,
                    lambda2,
                    lambda_u,
                    gamma,
                    integral,
                })?;
                Ok(Law::Dtvsc { ctrl: Box::new(ctrl), k_p })
            }
            LawSpec::Pid { gains, form } => {
                Ok(Law::Pid(Box::new(Pid::new(PidConfig { gains: pid_gains(&gains, v)?, h, form })?)))
            }
            LawSpec::PidFeedforward { gains } | LawSpec::PidBiasFeedforward { gains } => {
                LawSpec::Pid { gains, form: PidForm::Ned }.build(v, h)
            }
        }
    }
}

fn azimuths(thrusters: &[ThrusterSpec]) -> Result<(AzimuthGeometry, Vec<f64>)> {
    Ok((AzimuthGeometry::of(thrusters)?, thrusters.iter().map(|s| s.f_max).collect()))
}

impl AllocSpec {
    /// The allocator over `thrusters`, sampled at `h` (s).
    pub fn build(&self, thrusters: &[ThrusterSpec], h: f64) -> Result<Allocation> {
        Ok(match self {
            AllocSpec::Pinv => Allocation::Pinv(Box::new(PinvAllocator::new(thrusters)?)),
            AllocSpec::Static { lp_time_constant } => {
                let (geom, f_max) = azimuths(thrusters)?;
                Allocation::Static(Box::new(StaticAllocator::new(geom, &f_max, lp_time_constant.as_ref(), h)?))
            }
            AllocSpec::Dynamic(d) => {
                let (geom, f_max) = azimuths(thrusters)?;
                let mut a = DynamicAllocator::new(geom, &f_max, &d.config, h)?;
                if d.thrust_min {
                    let f_min: Vec<f64> = thrusters.iter().map(|s| s.f_min).collect();
                    a.set_thrust_min(&f_min)?;
                }
                Allocation::Dynamic(Box::new(a))
            }
            AllocSpec::Qp { rate_max, w_change, solver } => {
                let (geom, f_max) = azimuths(thrusters)?;
                let mut qp = QpConfig::new(&f_max, h);
                qp.rate_max = if rate_max.len() == 1 { vec![rate_max[0]; f_max.len()] } else { rate_max.clone() };
                qp.w_change = *w_change;
                qp.solver = *solver;
                Allocation::Qp(Box::new(QpAllocator::new(geom, qp)?))
            }
            AllocSpec::FixedQp { w_change, solver } => {
                let t_bar = DMatrix::from_fn(3, thrusters.len(), |i, j| {
                    config_column(thrusters[j].alpha0, thrusters[j].l_x, thrusters[j].l_y)[i]
                });
                let u_min: Vec<f64> = thrusters.iter().map(|s| s.f_min).collect();
                let u_max: Vec<f64> = thrusters.iter().map(|s| s.f_max).collect();
                let mut cfg = FixedQpConfig::new(t_bar, &u_min, &u_max, h);
                cfg.w_change = *w_change;
                cfg.solver = *solver;
                Allocation::FixedQp(Box::new(FixedQpAllocator::new(cfg)?), thrusters.iter().map(|s| s.alpha0).collect())
            }
            AllocSpec::Reconfig { yaw_scale_m } => Allocation::Reconfig {
                bank: Box::new(Reconfigurator::new(ThrusterConfig::of(thrusters)?, *yaw_scale_m)?),
                fault: None,
                alpha: thrusters.iter().map(|s| s.alpha0).collect(),
            },
        })
    }
}

impl DpSystem {
    /// Assembles the DP system of `spec` for the vessel `v` whose allocation sees the thrusters
    /// `thrusters` (the engine's bank has as many). The only place where an EKF configuration, a
    /// law or an allocator is built from a vessel.
    pub fn build(spec: &DpSystemSpec, v: &Vessel3, thrusters: &[ThrusterSpec]) -> Result<Self> {
        spec.check(thrusters)?;
        let h = spec.h;
        let law = spec.law.build(v, h)?;
        let alloc = spec.allocation.build(thrusters, h)?;
        let est = match &spec.estimator {
            EstimatorSpec::State => Estimator::State,
            EstimatorSpec::Ekf(e) => Estimator::Ekf(Box::new(e.build(v, h)?)),
            EstimatorSpec::LowPass { time_constant } => Estimator::LowPass(LowPass::new(*time_constant, h)?),
        };
        let reference = match &spec.reference {
            Some(r) => Some(ReferenceFilter::new(&r.omega, &r.zeta, h, None, &Vector3::zeros())?),
            None => None,
        };
        let mut sys = Self::with_log(law, alloc, est, reference, thrusters.len(), spec.log != DpLog::Demand)?;
        match spec.law {
            LawSpec::PidFeedforward { .. } => sys.pid_ff = Some((*v.M(), v.linearised_damping())),
            LawSpec::PidBiasFeedforward { .. } => sys.pid_bias_ff = true,
            _ => {}
        }
        // a steerable azimuth with (almost) no demand keeps its angle: start from the bank's
        for (a, s) in sys.a_buf.iter_mut().zip(thrusters) {
            *a = s.alpha0;
        }
        Ok(sys)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::{ThrusterBank, configuration_matrix};
    use crate::sim::{Commands, Controller, Measurements};

    fn spec(allocation: AllocSpec) -> DpSystemSpec {
        DpSystemSpec {
            allocation,
            ..DpSystemSpec::station_keeping(
                PidGainSpec::Bandwidth { omega_n: Vector3::repeat(0.05), zeta: 0.9 },
                Vector3::repeat(f64::INFINITY),
                EstimatorSpec::State,
                0.5,
            )
        }
    }

    #[test]
    fn azimuth_allocators_refuse_fixed_thrusters_in_one_line() {
        let v = Vessel3::supply().unwrap();
        let bank = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let dynamic = crate::studies::dp_cs3::allocation_spec("dynamic").unwrap();
        for a in [dynamic, AllocSpec::Qp { rate_max: vec![1.0], w_change: 0.1, solver: QpSolver::ActiveSet }] {
            let e = DpSystem::build(&spec(a), &v, bank.specs()).err().unwrap().to_string();
            assert!(e.starts_with("dp.allocation") && !e.contains('\n'), "{e}");
        }
        let cs3 = ThrusterBank::cybership3().unwrap();
        let e = DpSystem::build(
            &spec(AllocSpec::FixedQp { w_change: 0.0, solver: QpSolver::ActiveSet }),
            &Vessel3::cybership3().unwrap(),
            cs3.specs(),
        )
        .err()
        .unwrap()
        .to_string();
        assert!(e.starts_with("dp.allocation") && e.contains("fixed_qp"), "{e}");
    }

    #[test]
    fn the_allocation_list_is_complete_and_every_refusal_offers_the_allocations_that_fit() {
        // one value of every variant (the match fails to compile when a variant is added)
        let dynamic = crate::studies::dp_cs3::allocation_spec("dynamic").unwrap();
        let all = [
            AllocSpec::Pinv,
            AllocSpec::Static { lp_time_constant: None },
            dynamic,
            AllocSpec::Qp { rate_max: vec![1.0], w_change: 0.1, solver: QpSolver::ActiveSet },
            AllocSpec::FixedQp { w_change: 0.0, solver: QpSolver::ActiveSet },
            AllocSpec::Reconfig { yaw_scale_m: 10.0 },
        ];
        for a in &all {
            match a {
                AllocSpec::Pinv
                | AllocSpec::Static { .. }
                | AllocSpec::Dynamic(_)
                | AllocSpec::Qp { .. }
                | AllocSpec::FixedQp { .. }
                | AllocSpec::Reconfig { .. } => {}
            }
        }
        let names: Vec<&str> = all.iter().map(AllocSpec::name).collect();
        assert_eq!(names, ALLOCATIONS.map(|(n, _)| n).to_vec());
        // fixed-direction thrusters (supply, Table 4.1) and steerable azimuths (CyberShip 3)
        let supply = (Vessel3::supply().unwrap(), ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap());
        let cs3 = (Vessel3::cybership3().unwrap(), ThrusterBank::cybership3().unwrap());
        let mut offered = std::collections::BTreeSet::new();
        for a in all {
            for (v, bank) in [&supply, &cs3] {
                let refused = bank.specs().iter().any(|s| match a.takes() {
                    Takes::Any => false,
                    Takes::Steerable => !s.steerable(),
                    Takes::FixedDirection => s.steerable(),
                });
                let Err(e) = DpSystem::build(&spec(a.clone()), v, bank.specs()) else {
                    assert!(!refused, "{} accepted", a.name());
                    continue;
                };
                let e = e.to_string();
                assert!(refused && e.starts_with("dp.allocation") && !e.contains('\n'), "{e}");
                // the expected part names every allocation that takes these thrusters, and no other
                let expected = e.split("expected ").nth(1).unwrap_or_default();
                let offer = expected.split(" (").next().unwrap_or_default();
                let steerable = bank.specs()[0].steerable();
                for (n, t) in ALLOCATIONS {
                    let fits = t == Takes::Any || (t == Takes::Steerable) == steerable;
                    assert_eq!(offer.contains(&format!("{n:?}")), fits, "{n} in {e}");
                    if fits {
                        offered.insert(n);
                    }
                }
            }
        }
        assert_eq!(offered.len(), ALLOCATIONS.len(), "{offered:?}");
    }

    #[test]
    fn fixed_qp_allocation_delivers_a_feasible_demand_through_the_configuration_matrix() {
        // the demand is T u0 for thrusts u0 at 20 % of the ratings: feasible, so T u = tau (eq 4.6)
        let v = Vessel3::supply().unwrap();
        let bank = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let s = bank.specs();
        let alpha: Vec<f64> = s.iter().map(|t| t.alpha0).collect();
        let (lx, ly): (Vec<f64>, Vec<f64>) = s.iter().map(|t| (t.l_x, t.l_y)).unzip();
        let t = configuration_matrix(&alpha, &lx, &ly).unwrap();
        let u0 = nalgebra::DVector::from_iterator(s.len(), s.iter().map(|t| 0.2 * t.f_max));
        let tau = t.clone() * &u0;
        let mut sys =
            DpSystem::build(&spec(AllocSpec::FixedQp { w_change: 0.0, solver: QpSolver::ActiveSet }), &v, s).unwrap();
        let mut cmd = Commands { thrust: vec![0.0; s.len()], alpha: vec![9.0; s.len()] };
        let got = sys.allocate(&Vector3::new(tau[0], tau[1], tau[2]), &mut cmd).unwrap();
        let u = nalgebra::DVector::from_column_slice(&cmd.thrust);
        let tu = t * u;
        for i in 0..3 {
            assert!((tu[i] - tau[i]).abs() <= 1e-6 * tau.amax(), "{tu} vs {tau}");
            assert!((got[i] - tu[i]).abs() <= 1e-9 * tau.amax());
        }
        assert_eq!(cmd.alpha, alpha);
    }

    /// The supply vessel at rest 1 m north of a set-point at the origin (six thrusters idle), with
    /// the measured pose `eta_m` (new in every DOF when `eta_new`).
    fn north_offset(eta_m: Vector3<f64>, eta_new: bool) -> Measurements {
        Measurements {
            t: 0.0,
            eta_m,
            eta_new: [eta_new; 3],
            nu_m: Vector3::zeros(),
            nu_new: [false; 3],
            eta: Vector3::new(1.0, 0.0, 0.0),
            nu: Vector3::zeros(),
            eta_ref: Vector3::zeros(),
            thrust: vec![0.0; 6],
            alpha: vec![0.0; 6],
        }
    }

    #[test]
    fn body_pid_integral_never_exceeds_its_bound() {
        // constant 1 m north offset: K_i int e grows by K_i e h per sample until it reaches the bound
        let v = Vessel3::supply().unwrap();
        let bank = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let limit = Vector3::new(1e4, 1e4, 1e5);
        let g = PidGains::diagonal(&Vector3::repeat(0.0), &Vector3::repeat(0.0), &Vector3::new(100.0, 100.0, 1e3));
        let mut s = DpSystemSpec::station_keeping(PidGainSpec::Gains(g), limit, EstimatorSpec::State, 0.5);
        s.log = DpLog::Demand;
        let mut sys = DpSystem::build(&s, &v, bank.specs()).unwrap();
        let meas = north_offset(Vector3::zeros(), false);
        let mut cmd = Commands { thrust: vec![0.0; 6], alpha: vec![0.0; 6] };
        let mut out = [0.0; 3];
        for k in 0..400u32 {
            sys.step(u64::from(k), 0.5 * f64::from(k), &meas, &mut cmd).unwrap();
            sys.log(&mut out);
            // tau_x = -K_i int e: -50 N per sample, then held at -1e4 N
            let expect = -(50.0 * f64::from(k + 1)).min(1e4);
            assert!((out[0] - expect).abs() <= 1e-9 * 1e4, "k {k}: {} vs {expect}", out[0]);
        }
        assert_eq!(sys.log_names(), super::super::DEMAND_LOG_NAMES.map(String::from));
    }

    #[test]
    fn the_full_log_has_nis_only_with_the_ekf_and_every_logged_value_is_finite() {
        // a 1 m north offset: the demand is the law's, the estimate the state (no NaN "no value")
        let v = Vessel3::supply().unwrap();
        let bank = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let g = PidGains::diagonal(&Vector3::repeat(1e4), &Vector3::repeat(1e5), &Vector3::repeat(0.0));
        let ekf = EstimatorSpec::Ekf(EkfSpec::Scaled {
            w0: 0.8,
            lambda: 0.1,
            wf_std: Vector3::new(0.5, 0.5, 0.01),
            r: Vector3::new(0.25, 0.25, 1e-4),
        });
        for (est, with_nis) in
            [(EstimatorSpec::State, false), (EstimatorSpec::LowPass { time_constant: 10.0 }, false), (ekf, true)]
        {
            let mut s = DpSystemSpec::station_keeping(PidGainSpec::Gains(g), Vector3::repeat(f64::INFINITY), est, 0.5);
            s.log = DpLog::Full;
            let mut sys = DpSystem::build(&s, &v, bank.specs()).unwrap();
            let names: Vec<&str> =
                super::super::LOG_NAMES.iter().copied().filter(|n| with_nis || *n != "nis").collect();
            assert_eq!(sys.log_names(), names.iter().map(|n| (*n).to_owned()).collect::<Vec<_>>());
            let meas = north_offset(Vector3::new(1.0, 0.0, 0.0), true);
            let mut cmd = Commands { thrust: vec![0.0; 6], alpha: vec![0.0; 6] };
            let mut out = vec![0.0; names.len()];
            for k in 0..4u32 {
                sys.step(u64::from(k), 0.5 * f64::from(k), &meas, &mut cmd).unwrap();
                sys.log(&mut out);
                assert!(out.iter().all(|x| x.is_finite()), "{names:?}: {out:?}");
                let at = |n: &str| out[names.iter().position(|m| *m == n).unwrap()];
                // the logged demand is the system's demand; no reference filter: nu_d = 0
                assert_eq!(Vector3::new(at("tau_c_x"), at("tau_c_y"), at("tau_c_n")), sys.demand());
                assert_eq!((at("u_d"), at("v_d")), (0.0, 0.0));
            }
        }
    }
}
