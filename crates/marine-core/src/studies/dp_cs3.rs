//! The CyberShip 3 case study of thesis Ch. 5 (Tables 5.1-5.3, Figs 4.3, 5.2-5.4): three
//! set-point cases in wind, current and waves, DTVSC vs PID, 2000 s.
//!
//! Two settings: [`Cs3Options::thesis`], the thesis' own (state feedback, reversible thrusters,
//! environment along north, PID with reference feed-forward; `docs/decisions/dp.md#dpthesis`), and
//! [`Cs3Options::new`], the EKF in the loop described below (the "extension").
//!
//! Choices where the thesis is silent (see DESIGN.md §4 "dpcase"):
//! * **Wind** (Table 5.2 gives only the speed `V_w`): a constant NED bias
//!   `b = 1/2 rho_a V_w^2 [A_F C_X cos(beta); A_L C_Y sin(beta); A_L L C_N sin(2 beta)]` with
//!   `rho_a =` [`crate::RHO_AIR`] (1.225 kg/m^3), model-scale areas `A_F = 0.15 m^2`, `A_L = 0.6 m^2`, `L = 2.275 m`,
//!   `C_X = 0.7`, `C_Y = 0.8`, `C_N = 0.05` and wind towards `beta = 45 deg` ("quartering sea").
//! * **Current**: Table 5.2 speed, flowing towards 45 deg.
//! * **Slowly varying loads** (eq 4.3): first-order Gauss-Markov bias around the wind bias with
//!   intensity `(0.02 N, 0.02 N, 0.005 N m)/sqrt(s)` and time constant 300 s (the seed's only
//!   effect on the loop under state feedback).
//! * **WF motion** (eq 4.4, only `H_s` and `w_0` given): relative damping `lambda = 0.1`,
//!   stationary standard deviation `0.1 H_s` in north and east and `0.5 deg * H_s / 0.1 m` in yaw
//!   (the intensity of [`crate::sim::WfDof`] is `sigma = std / sqrt(lambda w_0)`).
//! * **Control** (default, [`Cs3Options::new`]): control and EKF at `h = 0.1 s` (issue 6), the
//!   EKF tuned per case ([`ekf_spec_for_case`]) in the loop, dynamic LP+HP+DLS allocation with the
//!   thrusters' lower limit (`DynamicAllocator::set_thrust_min`), DTVSC gains placed for h by
//!   [`crate::control::design_gains`] ([`DtvscDesign::default`]). The fixed surface tuned at 0.5 s (roots 0.5,
//!   0.7, `lambda_u = 0.3`) is a `~M/h` high-gain loop at 0.1 s and diverges; the analysis is in
//!   DESIGN.md §4 "dpcase2". The earlier state-feedback configuration (true LF state, weighted
//!   pseudo-inverse, 0.5 s, fixed surface) is [`Cs3Options::state_feedback`].
//! * **ISE** (§8 #25): Table 5.3's e-values are only possible against the smoothed reference
//!   `eta_d` of the reference filter; [`case_ise`] reports both that and the ISE against the
//!   step set-point. Heading errors are wrapped to (-pi, pi] and in rad.

use nalgebra::Vector3;

use crate::actuator::ThrusterBank;
use crate::alloc::{AzimuthGeometry, QpSolver};
use crate::control::{IntegralMode, PidForm};
use crate::dpsystem::{
    AllocSpec, DpLog, DpSystem, DpSystemSpec, DtvscGains, DynamicSpec, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec,
    ReferenceSpec,
};
use crate::error::{MarineError, Result, check};
use crate::math::ssa;
use crate::metrics::ise;
use crate::sensor::SensorSpec;
use crate::sim::{
    BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation, Trajectory, WfDof,
};
use crate::vessel::{Vessel3, catalogue};

/// Control sample time of the state-feedback configuration with the fixed surface (roots 0.5,
/// 0.7) of `tests/dp_closed_loop.rs`, s ([`Cs3Options::state_feedback`]).
pub const CONTROL_DT: f64 = 0.5;
/// Control and EKF sample time of the default configuration (issue 6: "control 10 Hz"), s.
pub const EKF_CONTROL_DT: f64 = 0.1;
/// Simulation step of the case study, s.
pub const SIM_DT: f64 = 0.01;

/// Reference-filter natural frequency of the thesis setting ([`Cs3Options::thesis`]), rad/s.
pub const THESIS_REFERENCE_OMEGA: f64 = 0.05;
/// DTVSC position gain of the thesis setting, 1/s.
pub const THESIS_K_P: f64 = 0.1;
/// PID pole-placement natural frequency of the thesis setting, rad/s.
pub const THESIS_PID_W_N: f64 = 0.15;
/// Intensity of the slowly varying north load of the thesis setting per m/s of the Table 5.2
/// wind speed, N/sqrt(s) per m/s (0.12 N/sqrt(s) in cases 1 and 3, 0.24 in case 2): calibrated on
/// one entry, Table 5.3 case 1 DTVSC n (the thesis gives no drift-load magnitude).
pub const THESIS_BIAS_NOISE_PER_WIND: f64 = 0.08;

/// Options of one case-study run.
#[derive(Debug, Clone, PartialEq)]
pub struct Cs3Options {
    /// Case of Table 5.1 (1, 2 or 3).
    pub case: u8,
    /// `"dtvsc"` or `"pid"`.
    pub law: String,
    /// `"state"` (true LF state, Ch. 5) or `"ekf"`.
    pub estimator: String,
    /// `"pinv"`, `"dynamic"` (Sec 4.6 LP+HP+DLS) or `"qp"`.
    pub allocation: String,
    /// Seed of the environment and sensor noise.
    pub seed: u64,
    /// Duration, s (Table 5.1: 2000 s).
    pub duration: f64,
    /// Control (and EKF) sample time h, s; a multiple of [`SIM_DT`].
    pub control_dt: f64,
    /// DTVSC gains: `Some` placed by [`crate::control::design_gains`] for `control_dt`; `None`: the fixed
    /// surface of the 0.5 s configuration (lambda1 = -1.2, lambda2 = 0.35, lambda_u = 0.3,
    /// K_I = 0.02), unstable at 0.1 s.
    pub dtvsc: Option<DtvscDesign>,
    /// Direction (rad, NED, towards) of the wind, the current and the slowly varying loads.
    pub env_direction: f64,
    /// Intensity of the slowly varying (Gauss-Markov) loads in north, east (N/sqrt(s)) and yaw
    /// (N m/sqrt(s)).
    pub bias_noise: [f64; 3],
    /// Natural frequency of the reference filter, rad/s (critically damped, every DOF).
    pub reference_omega: f64,
    /// Position gain `K_p` (1/s) of the DTVSC velocity reference `nu*`.
    pub k_p: f64,
    /// PID pole-placement natural frequency `w_n`, rad/s (`zeta = 1`, integral pole `0.1 w_n`).
    pub pid_w_n: f64,
    /// PID with the reference model's feed-forward ([`LawSpec::PidFeedforward`]).
    pub pid_feedforward: bool,
    /// Reversible CyberShip 3 thrusters (`f_min = -f_max`, [`ThrusterBank::cybership3_reversible`])
    /// instead of `f_min = 0`.
    pub reversible: bool,
    /// Solver of the `"qp"` allocation (default the active set with Clarabel as fallback).
    pub qp_solver: QpSolver,
}

/// Continuous-time targets of the DTVSC gains ([`crate::control::design_gains`]), the same in every DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtvscDesign {
    /// Velocity-loop bandwidth (rad/s): `lambda_u = exp(-omega_v h)`.
    pub omega_v: f64,
    /// Double root of the sliding surface, `[0, 1)` (0: rate-invariant, `s = nu~`).
    pub surface_root: f64,
    /// Integral gain (1/s^2): `K_I = omega_i h`.
    pub omega_i: f64,
}

impl Default for DtvscDesign {
    /// `omega_v = 1 rad/s`, `surface_root = 0`, `omega_i = 0.01 1/s^2` (DESIGN.md §4 "dpcase2").
    fn default() -> Self {
        Self { omega_v: 1.0, surface_root: 0.0, omega_i: 0.01 }
    }
}

impl Cs3Options {
    /// Default configuration for `case`, `law` and `seed` (issue 6): EKF in the loop (tuned per
    /// case, [`ekf_spec_for_case`]), dynamic LP+HP+DLS allocation with the thrusters' lower limit,
    /// control and EKF at [`EKF_CONTROL_DT`], DTVSC gains from [`DtvscDesign::default`], 2000 s.
    pub fn new(case: u8, law: &str, seed: u64) -> Self {
        Self {
            case,
            law: law.to_owned(),
            estimator: "ekf".to_owned(),
            allocation: "dynamic".to_owned(),
            seed,
            duration: 2000.0,
            control_dt: EKF_CONTROL_DT,
            dtvsc: Some(DtvscDesign::default()),
            env_direction: 45f64.to_radians(),
            bias_noise: [0.02, 0.02, 0.005],
            reference_omega: 0.05,
            k_p: 0.1,
            pid_w_n: 0.15,
            pid_feedforward: false,
            reversible: false,
            qp_solver: QpSolver::ActiveSet,
        }
    }

    /// The thesis' setting of Ch. 5 (the headline of `marine reproduce dp`; choices in
    /// `docs/decisions/dp.md#dpthesis`): state feedback ("Here we assume state feedback"),
    /// dynamic LP+HP+DLS allocation (Sec 4.6 with the Ch. 5 filter constants) over reversible
    /// thrusters (eqs 4.69/4.71, Fig 5.4), control at [`EKF_CONTROL_DT`] with the designed DTVSC,
    /// environment along north so that it loads n and not e (Ch. 5: "quartering sea. This
    /// affects the index for the n direction, which is therefore considerably bigger compared to
    /// e"), and the values of [`THESIS_REFERENCE_OMEGA`], [`THESIS_K_P`], [`THESIS_PID_W_N`].
    pub fn thesis(case: u8, law: &str, seed: u64) -> Self {
        Self {
            estimator: "state".to_owned(),
            env_direction: 0.0,
            bias_noise: [THESIS_BIAS_NOISE_PER_WIND * case_sea_state(case).map_or(0.0, |c| c.2), 0.0, 0.0],
            reference_omega: THESIS_REFERENCE_OMEGA,
            k_p: THESIS_K_P,
            pid_w_n: THESIS_PID_W_N,
            pid_feedforward: true,
            reversible: catalogue::CS3_REVERSIBLE_THESIS,
            ..Self::new(case, law, seed)
        }
    }

    /// The earlier state-feedback configuration (thesis Ch. 5 "state feedback"): true LF state,
    /// weighted pseudo-inverse allocation, [`CONTROL_DT`] = 0.5 s, fixed DTVSC surface.
    pub fn state_feedback(case: u8, law: &str, seed: u64) -> Self {
        Self {
            estimator: "state".to_owned(),
            allocation: "pinv".to_owned(),
            control_dt: CONTROL_DT,
            dtvsc: None,
            ..Self::new(case, law, seed)
        }
    }
}

fn check_case(case: u8) -> Result<()> {
    if (1..=3).contains(&case) {
        Ok(())
    } else {
        Err(MarineError::config("case", case, "1, 2 or 3 (thesis Table 5.1)"))
    }
}

/// Set-point table of thesis Table 5.1 for `case` (NED north, east in m; heading in rad).
/// Case 3 heading is `atan2(east, north)` of each window.
pub fn case_setpoints(case: u8) -> Result<Setpoints> {
    check_case(case)?;
    let (times, values) = if case == 3 {
        let p = |n: f64, e: f64| Vector3::new(n, e, e.atan2(n));
        (vec![0.0, 800.0, 1400.0], vec![p(5.0, 3.0), p(6.0, 3.0), p(6.0, 7.0)])
    } else {
        (vec![0.0, 1000.0], vec![Vector3::zeros(), Vector3::new(10.0, 10.0, 20f64.to_radians())])
    };
    Setpoints::new(times, values)
}

/// Mean wind load as a NED bias (N, N, N m) for wind speed `v_w` (m/s) blowing towards
/// `beta` (rad); the coefficient model of the module documentation ([`crate::wind::mean_wind_bias`]).
pub fn wind_bias(v_w: f64, beta: f64) -> Vector3<f64> {
    let [a_f, a_l] = catalogue::CS3_WIND_AREAS;
    crate::wind::mean_wind_bias(crate::RHO_AIR, v_w, beta, a_f, a_l, catalogue::CS3_WIND_LENGTH)
}

/// Table 5.2 sea state of `case`: (H_s m, w_0 rad/s, wind speed m/s, current speed m/s).
pub fn case_sea_state(case: u8) -> Result<(f64, f64, f64, f64)> {
    check_case(case)?;
    Ok(if case == 2 { (0.3, 1.0003, 3.0, 0.1) } else { (0.1, 1.1109, 1.5, 0.05) })
}

/// Environment of `case` (Table 5.2 with the module's documented wind and WF models), wind and
/// current towards 45 deg.
pub fn case_environment(case: u8) -> Result<BasicEnvironmentSpec> {
    case_environment_towards(case, 45f64.to_radians(), [0.02, 0.02, 0.005])
}

/// Environment of `case` with wind and current towards `beta` (rad, NED) and slowly varying loads
/// of intensity `bias_noise` (north, east N/sqrt(s); yaw N m/sqrt(s)).
pub fn case_environment_towards(case: u8, beta: f64, bias_noise: [f64; 3]) -> Result<BasicEnvironmentSpec> {
    let (hs, w0, vw, vc) = case_sea_state(case)?;
    let lambda = 0.1;
    let k = (lambda * w0).sqrt();
    let std = [0.1 * hs, 0.1 * hs, 0.5f64.to_radians() * hs / 0.1];
    let wf = std.map(|s| WfDof { w0, lambda, sigma: s / k });
    Ok(BasicEnvironmentSpec {
        current_speed: vc,
        current_direction: beta,
        bias_mean: wind_bias(vw, beta),
        bias_noise: Vector3::from(bias_noise),
        bias_time_constant: Vector3::repeat(300.0),
        wf,
        ..BasicEnvironmentSpec::default()
    })
}

/// CyberShip 3 azimuth geometry of the Ch. 5 thruster table ([`catalogue::CS3_THRUSTER_X`], `_Y`).
pub fn cs3_geometry() -> Result<AzimuthGeometry> {
    AzimuthGeometry::new(&catalogue::CS3_THRUSTER_X, &catalogue::CS3_THRUSTER_Y)
}

/// Measurement variances of the simulated GNSS (0.02 m) and compass (0.5 deg).
fn sensor_variances() -> Vector3<f64> {
    Vector3::new(0.02f64.powi(2), 0.02f64.powi(2), 0.5f64.to_radians().powi(2))
}

/// The case study's fixed EKF tuning (the state-feedback-era filter of `tests/dp_closed_loop.rs`):
/// WF model 1.1 rad/s, 0.1, intensities (0.02, 0.02, 0.005), `q_b = (0.01, 0.01, 0.001)`,
/// `q_nu = (1e-4, 1e-4, 1e-5)`, R = the sensor variances, `P0 = 1e-2 I` (bias states 1).
pub fn ekf_spec() -> EkfSpec {
    EkfSpec::Tuned {
        omega0: Vector3::repeat(1.1),
        zeta: Vector3::repeat(0.1),
        sigma_w: Vector3::new(0.02, 0.02, 0.005),
        q_b: Vector3::new(0.01, 0.01, 0.001),
        q_nu: Vector3::new(1e-4, 1e-4, 1e-5),
        r: sensor_variances(),
        p0_pose: 1e-2,
        p0_bias: Vector3::repeat(1.0),
    }
}

/// The wave-filtering EKF tuned for `case` (Table 5.2).
///
/// WF model (eq 4.4) matched to the simulated sea of [`case_environment`]: `w_0` of Table 5.2,
/// `zeta = lambda = 0.1`, unit `q_w` and `sigma_w = std / sqrt(zeta w_0)` (the stationary std of
/// `K_w s / (s^2 + 2 zeta w_0 s + w_0^2)` with `K_w = 2 zeta w_0 sigma_w` is `sigma_w sqrt(zeta w_0)`),
/// std `0.1 H_s` (n, e) and `0.5 deg H_s / 0.1 m` (yaw). Bias: `q_b = 10 x` the intensity of the
/// simulated Gauss-Markov loads (margin for the current's heading-dependent damping load).
/// Velocity process noise (a force density entering through `M^-1`): `q_nu = (0.05 N)^2 s`
/// (surge, sway) and `(0.02 N m)^2 s` (yaw), covering the thruster lag and azimuth slewing the
/// filter's input `T(alpha) f` ignores. Sensor noise `R` = the simulated GNSS (0.02 m) and
/// compass (0.5 deg) variances.
pub fn ekf_spec_for_case(case: u8) -> Result<EkfSpec> {
    let (hs, w0, _, _) = case_sea_state(case)?;
    let zeta = 0.1;
    let std = Vector3::new(0.1 * hs, 0.1 * hs, 0.5f64.to_radians() * hs / 0.1);
    Ok(EkfSpec::Tuned {
        omega0: Vector3::repeat(w0),
        zeta: Vector3::repeat(zeta),
        sigma_w: std / (zeta * w0).sqrt(),
        q_b: Vector3::new(0.02f64.powi(2), 0.02f64.powi(2), 0.005f64.powi(2)) * 10.0,
        q_nu: Vector3::new(0.05f64.powi(2), 0.05f64.powi(2), 0.02f64.powi(2)),
        r: sensor_variances(),
        p0_pose: 1e-2,
        p0_bias: Vector3::repeat(1.0),
    })
}

/// The case study's DP law, `"dtvsc"` or `"pid"`: DTVSC with gains placed by [`crate::control::design_gains`]
/// for the sample time when `design` is given, else the fixed surface of the 0.5 s configuration
/// (lambda1 = -1.2, lambda2 = 0.35, lambda_u = 0.3, K_I = 0.02); sector `gamma = 1e-4`,
/// velocity-form integral, `K_p = 0.1 1/s` in `nu*`. PID by pole placement `w_n = 0.15 rad/s`,
/// `zeta = 1`, integral pole `0.1 w_n`.
pub fn law_spec(law: &str, design: Option<&DtvscDesign>) -> Result<LawSpec> {
    law_spec_tuned(law, design, 0.1, 0.15, false)
}

/// [`law_spec`] with the DTVSC position gain `k_p` (1/s), the PID natural frequency `pid_w_n`
/// (rad/s) and, with `pid_feedforward`, the PID's reference feed-forward.
pub fn law_spec_tuned(
    law: &str,
    design: Option<&DtvscDesign>,
    k_p: f64,
    pid_w_n: f64,
    pid_feedforward: bool,
) -> Result<LawSpec> {
    let dtvsc = |gains| LawSpec::Dtvsc { gains, gamma: Vector3::repeat(1e-4), k_p: Vector3::repeat(k_p) };
    match (law, design) {
        ("dtvsc", Some(d)) => Ok(dtvsc(DtvscGains::Designed {
            omega_v: Vector3::repeat(d.omega_v),
            surface_root: Vector3::repeat(d.surface_root),
            omega_i: Vector3::repeat(d.omega_i),
        })),
        ("dtvsc", None) => Ok(dtvsc(DtvscGains::Fixed {
            lambda1: Vector3::repeat(-1.2),
            lambda2: Vector3::repeat(0.35),
            lambda_u: Vector3::repeat(0.3),
            integral: IntegralMode::Velocity(Vector3::repeat(0.02)),
        })),
        ("pid", _) => {
            let gains = PidGainSpec::PolePlacement {
                w_n: Vector3::repeat(pid_w_n),
                zeta: Vector3::repeat(1.0),
                integral_ratio: 0.1,
                pi_where_damped: false,
            };
            Ok(if pid_feedforward {
                LawSpec::PidFeedforward { gains }
            } else {
                LawSpec::Pid { gains, form: PidForm::Ned }
            })
        }
        (other, _) => Err(MarineError::config("law", other, "\"dtvsc\" or \"pid\"")),
    }
}

/// An allocation by its name in [`crate::dpsystem::spec::ALLOCATIONS`] with the case study's
/// parameters: `"pinv"`, `"static"` (no low-pass), `"dynamic"` (LP 10 s, band-pass 0.63 rad/s,
/// DLS 0.1, thrusters' lower limit), `"qp"` (slew 1 rad/s, angle-change weight 0.1),
/// `"fixed_qp"` (no change weight) or `"reconfig"` (the bank c0..c6 with the fault campaign's
/// yaw scale [`crate::studies::fdi_campaign::RECONFIG_YAW_SCALE_M`]); QPs by the active set.
pub fn allocation_spec(allocation: &str) -> Result<AllocSpec> {
    allocation_spec_with(allocation, true)
}

/// [`allocation_spec`]; `thrust_min` selects whether the dynamic allocation respects the thrusters'
/// lower limits (off for reversible thrusters: the DLS thrusts of eq (4.76) are signed).
pub fn allocation_spec_with(allocation: &str, thrust_min: bool) -> Result<AllocSpec> {
    match allocation {
        "pinv" => Ok(AllocSpec::Pinv),
        "dynamic" => Ok(AllocSpec::Dynamic(DynamicSpec::chapter5(thrust_min))),
        "qp" => Ok(AllocSpec::Qp { rate_max: vec![1.0], w_change: 0.1, solver: QpSolver::ActiveSet }),
        "static" => Ok(AllocSpec::Static { lp_time_constant: None }),
        "fixed_qp" => Ok(AllocSpec::FixedQp { w_change: 0.0, solver: QpSolver::ActiveSet }),
        "reconfig" => Ok(AllocSpec::Reconfig { yaw_scale_m: super::fdi_campaign::RECONFIG_YAW_SCALE_M }),
        other => Err(MarineError::config("allocation", other, crate::dpsystem::spec::allocation_names(|_| true))),
    }
}

/// Reference filter of the case study: 0.05 rad/s, critically damped.
pub fn reference_spec() -> ReferenceSpec {
    ReferenceSpec::uniform(0.05)
}

impl Cs3Options {
    /// The DP system of these options, sampled at `control_dt`.
    pub fn system_spec(&self) -> Result<DpSystemSpec> {
        check_case(self.case)?;
        let law = law_spec_tuned(&self.law, self.dtvsc.as_ref(), self.k_p, self.pid_w_n, self.pid_feedforward)?;
        let mut allocation = allocation_spec_with(&self.allocation, !self.reversible)?;
        if let AllocSpec::Qp { solver, .. } = &mut allocation {
            *solver = self.qp_solver;
        }
        let estimator = match self.estimator.as_str() {
            "state" => EstimatorSpec::State,
            "ekf" => EstimatorSpec::Ekf(ekf_spec_for_case(self.case)?),
            other => return Err(MarineError::config("estimator", other, "\"state\" or \"ekf\"")),
        };
        Ok(DpSystemSpec {
            estimator,
            law,
            allocation,
            reference: Some(ReferenceSpec::uniform(self.reference_omega)),
            h: self.control_dt,
            log: DpLog::Full,
        })
    }
}

/// Runs one case of the Ch. 5 study; returns the engine's [`Trajectory`] (decimated to 0.1 s;
/// controller channels prefixed `ctrl_`, e.g. `ctrl_north_d`, `ctrl_s_u`).
pub fn run_case(opts: &Cs3Options) -> Result<Trajectory> {
    check_case(opts.case)?;
    check_control_dt(opts.control_dt)?;
    let v = Vessel3::cybership3()?;
    let bank = opts.bank()?;
    let ctrl = DpSystem::build(&opts.system_spec()?, &v, bank.specs())?;
    simulate(opts, bank, ctrl)
}

/// Runs case `case` of Table 5.1 with seed `seed` for `duration` s under the DP system `spec`
/// (sampled at `spec.h`, a multiple of [`SIM_DT`]), in the environment and with the thrusters of
/// [`Cs3Options::new`].
pub fn run_case_spec(case: u8, seed: u64, duration: f64, spec: &DpSystemSpec) -> Result<Trajectory> {
    let opts = Cs3Options { duration, control_dt: spec.h, ..Cs3Options::new(case, "dtvsc", seed) };
    check_case(case)?;
    check_control_dt(spec.h)?;
    let v = Vessel3::cybership3()?;
    let bank = opts.bank()?;
    let ctrl = DpSystem::build(spec, &v, bank.specs())?;
    simulate(&opts, bank, ctrl)
}

/// Runs one case with a caller-assembled DP system sampled at `opts.control_dt`;
/// `opts.law`, `opts.estimator`, `opts.allocation` and `opts.dtvsc` are ignored.
pub fn run_case_with(opts: &Cs3Options, system: DpSystem) -> Result<Trajectory> {
    check_case(opts.case)?;
    check_control_dt(opts.control_dt)?;
    simulate(opts, opts.bank()?, system)
}

fn check_control_dt(h: f64) -> Result<()> {
    let ratio = h / SIM_DT;
    if !(h.is_finite() && ratio >= 0.999 && (ratio - ratio.round()).abs() < 1e-9) {
        return Err(MarineError::config("control_dt", h, format!("a positive multiple of the {SIM_DT} s plant step")));
    }
    Ok(())
}

impl Cs3Options {
    /// The simulated thrusters: [`ThrusterBank::cybership3_reversible`] of `reversible`.
    pub fn bank(&self) -> Result<ThrusterBank> {
        ThrusterBank::cybership3_reversible(self.reversible)
    }

    /// The environment of these options ([`case_environment_towards`]).
    pub fn environment(&self) -> Result<BasicEnvironmentSpec> {
        check::finite("env_direction", self.env_direction)?;
        for (name, q) in ["bias_noise[0]", "bias_noise[1]", "bias_noise[2]"].iter().zip(self.bias_noise) {
            check::non_negative(name, q)?;
        }
        case_environment_towards(self.case, self.env_direction, self.bias_noise)
    }
}

fn simulate(opts: &Cs3Options, bank: ThrusterBank, ctrl: DpSystem) -> Result<Trajectory> {
    let v = Vessel3::cybership3()?;
    let sp = case_setpoints(opts.case)?;
    let cfg = SimConfig {
        dt: SIM_DT,
        control_dt: opts.control_dt,
        duration: opts.duration,
        decimate: 10,
        seed: opts.seed,
        eta0: Vector3::zeros(),
        nu0: Vector3::zeros(),
    };
    let env = BasicEnvironment::new(opts.environment()?, cfg.dt, opts.seed, 10)?;
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.02, 0.02]),
        compass: SensorSpec::white("compass", 10.0, &[0.5f64.to_radians()]),
        velocity: None,
    };
    Simulation::new(v, bank, sensors, Box::new(env), Box::new(ctrl), sp, cfg).run()
}

/// ISE per component (north m^2, east m^2, heading rad^2) of a case-study trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseIse {
    /// Against the smoothed reference `eta_d` of the reference filter (§8 #25 reading).
    pub smoothed: [f64; 3],
    /// Against the step set-point of Table 5.1.
    pub step: [f64; 3],
}

fn col(t: &Trajectory, name: &str) -> Result<Vec<f64>> {
    t.column(name).ok_or_else(|| MarineError::config("trajectory", name, "a DP case-study trajectory channel"))
}

/// ISE of thesis Ch. 5, `1/(t_f - t_0) int (eta_des - eta)^2 dt`, per component of the LF
/// position `(north, east, psi)`, against `ctrl_{north,east,psi}_d` and `{north,east,psi}_ref`.
pub fn case_ise(t: &Trajectory) -> Result<CaseIse> {
    let time = col(t, "t")?;
    let mut out = CaseIse { smoothed: [0.0; 3], step: [0.0; 3] };
    for (j, c) in ["north", "east", "psi"].iter().enumerate() {
        let x = col(t, c)?;
        for (target, suffix) in [(&mut out.smoothed, "_d"), (&mut out.step, "_ref")] {
            let name = if suffix == "_d" { format!("ctrl_{c}_d") } else { format!("{c}_ref") };
            let r = col(t, &name)?;
            let e: Vec<f64> = r.iter().zip(&x).map(|(a, b)| if j == 2 { ssa(a - b) } else { a - b }).collect();
            target[j] = ise(&time, &e)?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn setpoints_follow_table_5_1() {
        let sp = case_setpoints(3).unwrap();
        let e = sp.at(1500.0);
        assert!((e[0] - 6.0).abs() < 1e-12 && (e[1] - 7.0).abs() < 1e-12);
        assert!((e[2] - 49.398_705_354_995_535f64.to_radians()).abs() < 1e-12);
        assert!(case_setpoints(4).is_err());
    }

    #[test]
    fn wind_bias_scales_with_speed_squared() {
        let a = wind_bias(1.5, 0.3);
        let b = wind_bias(3.0, 0.3);
        assert!((b - 4.0 * a).norm() < 1e-12);
        // closed form of the surge component
        assert!((a[0] - 0.5 * 1.225 * 2.25 * 0.15 * 0.7 * 0.3f64.cos()).abs() < 1e-12);
    }
}
