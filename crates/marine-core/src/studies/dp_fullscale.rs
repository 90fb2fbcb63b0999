//! The Ch. 5 DP loop (EKF + DTVSC or PID + allocation) on the full-scale supply vessel and the
//! OSV in a moderate sea (issue 6, item 5): station keeping at the origin.
//!
//! Choices (none of these are in the thesis; DESIGN.md §4 "dpcase2" and "osvfs"):
//! * **Sea** ("moderate", WMO sea state 4 upper half): `H_s = 2 m`, WF peak `w_0 = 0.8 rad/s`
//!   (`T_p ~ 7.9 s`), eq (4.4) WF motion with `lambda = 0.1` and stationary std `0.05 H_s`
//!   (north, east) and `0.1 deg H_s / 1 m` (yaw). Wind 10 m/s and current 0.5 m/s, both towards
//!   45 deg; the mean wind load from the coefficient model of [`crate::wind::mean_wind_bias`] with
//!   the vessel's areas (`A_F`, `A_L` of `vessel::catalogue::wind_hull` for the supply: 300, 900 m^2;
//!   OSV: 400, 1200 m^2) and length; Gauss-Markov slowly varying loads of 2 % of the mean load
//!   per sqrt(s), 300 s.
//! * **Loop**: plant step 0.05 s, control and EKF at 0.2 s; GNSS 1 Hz (0.3 m), compass 10 Hz
//!   (0.2 deg); reference filter `w = 0.02 rad/s`; weighted pseudo-inverse allocation over the
//!   vessel's own thruster bank (fixed tunnels and mains; the supply's azimuths at +-45 deg; the
//!   OSV's stern azimuths in fixed-angle operation at +-45 deg, [`OSV_AZIMUTH_FIXED`]).
//! * **Laws**: DTVSC gains by [`crate::control::design_gains`] with the reaching bandwidth
//!   `omega_v,i = max(0.1 rad/s, D_ii / M_ii)` (0.1 rad/s is below the 2-5 s thruster lags; a DOF
//!   whose hull is faster, the OSV's yaw with `D_66 / M_66 = 1 1/s`, keeps its own damping instead
//!   of having 90 % of it cancelled), surface roots 0, `omega_i = 1e-3 1/s^2`, `K_p = 0.03 1/s`;
//!   PID by pole placement `w_n = 0.05 rad/s`, `zeta = 1`, integral pole `0.3 w_n`, except that a
//!   DOF whose damping dominates (`D_ii / M_ii >= 2.3 w_n`: OSV yaw) gets the PI law of
//!   `D_ii nu_i = tau_i` with a double pole at `-w_n` and `K_d = 0`.
//! * **EKF**: WF model matched to the simulated sea; `q_b = (1e-3 M_ii)^2`, `q_nu = (1e-2 M_ii)^2`
//!   (force densities covering the thruster lags), yaw entries with `sqrt(M_33 M_22)` in place of
//!   `M_ii` (a moment at the lever `sqrt(M_33 / M_22)`); R = the sensor variances.
//! * Results (seeds 1-5, 1200 s, max after 300 s; `marine run dp_supply_fullscale` /
//!   `dp_osv_fullscale` with `--seed`, `[system] law` and `[study] duration` set): supply DTVSC 0.52-0.68 m /
//!   0.26-0.37 deg, PID 0.35-0.62 m / 0.21-0.29 deg; OSV DTVSC 0.63-1.13 m / 0.16-0.31 deg, PID
//!   0.47-0.99 m / 0.06-0.10 deg. Before (free azimuths, damping-cancelling yaw gains, yaw
//!   `q_nu = (1e-2 M_33)^2`, PID integral pole `0.1 w_n`) the OSV drifted 6-23 m / 6-12 deg: the
//!   EKF's yaw-rate estimate was 20x noisier than the true yaw rate, the yaw gains fed it back with
//!   `+0.9 D_66 = 3.1e9 N m s` (yaw-moment demand 11-12 MN m rms against a 0.13 MN m mean load),
//!   and the pseudo-inverse turned the stern azimuths after that demand at 0.2 rad/s (angle error
//!   73-81 deg rms, > 90 deg a quarter of the time), delivering the thrust the wrong way.

use nalgebra::Vector3;

use crate::actuator::{ThrusterBank, ThrusterSpec};
use crate::control::PidForm;
use crate::dpsystem::{
    AllocSpec, DpLog, DpSystem, DpSystemSpec, DtvscGains, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec, ReferenceSpec,
};
use crate::error::{MarineError, Result};
use crate::sensor::SensorSpec;
use crate::sim::{
    BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation, Trajectory, WfDof,
};
use crate::vessel::{Vessel3, catalogue};
use crate::wind::mean_wind_bias;

/// Plant step, s.
pub const SIM_DT: f64 = 0.05;
/// Control and EKF sample time, s.
pub const CONTROL_DT: f64 = 0.2;

/// Options of one full-scale run.
#[derive(Debug, Clone, PartialEq)]
pub struct FullScaleOptions {
    /// `"supply"` or `"osv"`.
    pub vessel: String,
    /// `"dtvsc"` or `"pid"`.
    pub law: String,
    /// Seed of the environment and sensor noise.
    pub seed: u64,
    /// Duration, s.
    pub duration: f64,
    /// Significant wave height, m (sets the WF motion, module docs).
    pub hs: f64,
    /// Wind speed, m/s.
    pub wind_speed: f64,
    /// Current speed, m/s.
    pub current_speed: f64,
    /// OSV only: let the allocation turn the stern azimuths (0.2 rad/s slew, angles demanded by the
    /// pseudo-inverse) instead of the fixed-angle operation [`OSV_AZIMUTH_FIXED`] (default `false`).
    /// The supply vessel's azimuths are fixed by its layout (Table 4.1) either way.
    pub free_azimuths: bool,
}

impl FullScaleOptions {
    /// Moderate sea of the module documentation, 1200 s.
    pub fn new(vessel: &str, law: &str, seed: u64) -> Self {
        Self {
            vessel: vessel.to_owned(),
            law: law.to_owned(),
            seed,
            duration: 1200.0,
            hs: 2.0,
            wind_speed: 10.0,
            current_speed: 0.5,
            free_azimuths: false,
        }
    }
}

/// Azimuth angles of the OSV's stern azimuths in fixed-angle operation, rad: starboard unit
/// (`l_y = +7 m`) at +45 deg, port unit at -45 deg (DESIGN.md §4 "osvfs").
pub const OSV_AZIMUTH_FIXED: [f64; 2] = [std::f64::consts::FRAC_PI_4, -std::f64::consts::FRAC_PI_4];

/// The vessel, the engine's thruster bank, the thruster list the allocation sees, and the wind
/// areas `A_F`, `A_L` (m^2).
///
/// OSV: the stern azimuths run at the fixed angles [`OSV_AZIMUTH_FIXED`] (the engine's bank keeps
/// their 0.2 rad/s slew, starting at those angles; the allocation sees them as fixed-direction
/// thrusters with reversible thrust, `K |n| n`, +-420 / +-655 kN). The pseudo-inverse over freely
/// rotating azimuths demands `alpha = atan2(t_y, t_x)` with `f = |t|`, so a sign change of the
/// demand is a 180 deg turn (15.7 s at 0.2 rad/s) while full thrust is delivered in the old
/// direction.
fn vessel_and_bank(name: &str, free_azimuths: bool) -> Result<(Vessel3, ThrusterBank, Vec<ThrusterSpec>, f64, f64)> {
    match name {
        "supply" => {
            let bank = ThrusterBank::supply()?;
            let specs = bank.specs().to_vec();
            let [a_f, a_l] = catalogue::SUPPLY_WIND_AREAS;
            Ok((Vessel3::supply()?, bank, specs, a_f, a_l))
        }
        "osv" if free_azimuths => {
            let bank = ThrusterBank::osv()?;
            let specs = bank.specs().to_vec();
            let [a_f, a_l] = catalogue::OSV_WIND_AREAS;
            Ok((Vessel3::osv()?, bank, specs, a_f, a_l))
        }
        "osv" => {
            let mut specs = ThrusterBank::osv()?.specs().to_vec();
            for (s, a) in specs[2..].iter_mut().zip(OSV_AZIMUTH_FIXED) {
                s.alpha0 = a;
            }
            let bank = ThrusterBank::new(specs.clone())?;
            for s in &mut specs[2..] {
                (s.alpha_rate_max, s.alpha_min, s.alpha_max) = (0.0, s.alpha0, s.alpha0);
            }
            let [a_f, a_l] = catalogue::OSV_WIND_AREAS;
            Ok((Vessel3::osv()?, bank, specs, a_f, a_l))
        }
        other => Err(MarineError::config("vessel", other, "\"supply\" or \"osv\"")),
    }
}

const W0: f64 = 0.8;
const LAMBDA: f64 = 0.1;

fn wf_std(hs: f64) -> Vector3<f64> {
    Vector3::new(0.05 * hs, 0.05 * hs, 0.1f64.to_radians() * hs)
}

/// The full-scale EKF tuning ([`EkfSpec::Scaled`]) for the sea of significant height `hs` (m).
pub fn ekf_spec(hs: f64) -> EkfSpec {
    let r = Vector3::new(0.3f64.powi(2), 0.3f64.powi(2), 0.2f64.to_radians().powi(2));
    EkfSpec::Scaled { w0: W0, lambda: LAMBDA, wf_std: wf_std(hs), r }
}

/// DTVSC velocity-loop bandwidth target, rad/s (below the 2-5 s thruster lags).
const OMEGA_V: f64 = 0.1;
/// PID natural frequency, rad/s.
const PID_W_N: f64 = 0.05;
/// PID integral pole as a fraction of `w_n` (0.3: a 67 s integral time constant, so that the
/// start-up offset has decayed by the 300 s start of the error statistics; 0.1, Fossen's rule of
/// thumb, leaves a 200 s pole and the OSV still 1.5 m off at 300 s).
const PID_INTEGRAL_RATIO: f64 = 0.3;

/// Open-loop bandwidth `D_ii / M_ii` (1/s) of each DOF of the linearised hull.
fn hull_bandwidth(v: &Vessel3) -> Vector3<f64> {
    let (m, d) = (v.M(), v.linearised_damping());
    Vector3::from_fn(|i, _| d[(i, i)] / m[(i, i)])
}

/// DTVSC reaching bandwidth per DOF: `max(OMEGA_V, D_ii / M_ii)`. A target below the hull's own
/// bandwidth makes the law cancel the hull damping (`lambda_u > F_ii`: positive velocity feedback
/// `~ (1 - omega_v M_ii / D_ii) D_ii`, which for the OSV's yaw, `D_66 / M_66 = 1 1/s`, is
/// `0.9 D_66 = 3.1e9 N m s` on the EKF's yaw-rate estimate).
fn dtvsc_bandwidth(v: &Vessel3) -> Vector3<f64> {
    hull_bandwidth(v).map(|b| b.max(OMEGA_V))
}

/// The full-scale law for the vessel `v`, `"dtvsc"` or `"pid"`.
///
/// DTVSC: gains placed by [`crate::control::design_gains`] for [`CONTROL_DT`] with the reaching
/// bandwidth `max(OMEGA_V, D_ii / M_ii)`, surface roots 0, `omega_i = 1e-3 1/s^2`, sector `1e-5`,
/// `K_p = 0.03 1/s`. PID: pole placement (`w_n = PID_W_N`, `zeta = 1`, integral pole
/// `PID_INTEGRAL_RATIO w_n`) for the DOFs whose hull is slower than the target
/// (`D_ii / M_ii < 2 zeta w_n + p`); a DOF whose damping dominates (OSV yaw) gets the PI law of the
/// first-order model `D_ii nu_i = tau_i`, `K_p = 2 zeta w_n D_ii`, `K_i = w_n^2 D_ii`, `K_d = 0`,
/// decoupled from the other DOFs, instead of the pole placement's `K_d = M_ii (2 zeta w_n + p) - D_ii < 0`
/// (damping cancellation; [`PidGainSpec::PolePlacement`] with `pi_where_damped`).
pub fn law_spec(v: &Vessel3, law: &str) -> Result<LawSpec> {
    match law {
        "dtvsc" => Ok(LawSpec::Dtvsc {
            gains: DtvscGains::Designed {
                omega_v: dtvsc_bandwidth(v),
                surface_root: Vector3::zeros(),
                omega_i: Vector3::repeat(1e-3),
            },
            gamma: Vector3::repeat(1e-5),
            k_p: Vector3::repeat(0.03),
        }),
        "pid" => Ok(LawSpec::Pid {
            gains: PidGainSpec::PolePlacement {
                w_n: Vector3::repeat(PID_W_N),
                zeta: Vector3::repeat(1.0),
                integral_ratio: PID_INTEGRAL_RATIO,
                pi_where_damped: true,
            },
            form: PidForm::Ned,
        }),
        other => Err(MarineError::config("law", other, "\"dtvsc\" or \"pid\"")),
    }
}

/// Runs one full-scale station-keeping case (set-point: origin, heading 0); returns the engine's
/// trajectory (decimated to 1 s; controller channels prefixed `ctrl_`).
pub fn run(opts: &FullScaleOptions) -> Result<Trajectory> {
    for (f, x) in [("hs", opts.hs), ("wind_speed", opts.wind_speed), ("current_speed", opts.current_speed)] {
        if !(x.is_finite() && x >= 0.0) {
            return Err(MarineError::config(f, x, "a finite value >= 0"));
        }
    }
    let (v, bank, alloc_specs, a_f, a_l) = vessel_and_bank(&opts.vessel, opts.free_azimuths)?;
    let spec = DpSystemSpec {
        estimator: EstimatorSpec::Ekf(ekf_spec(opts.hs)),
        law: law_spec(&v, &opts.law)?,
        allocation: AllocSpec::Pinv,
        reference: Some(ReferenceSpec::uniform(0.02)),
        h: CONTROL_DT,
        log: DpLog::Full,
    };
    let ctrl = DpSystem::build(&spec, &v, &alloc_specs)?;
    let beta = 45f64.to_radians();
    let b = mean_wind_bias(crate::RHO_AIR, opts.wind_speed, beta, a_f, a_l, v.length());
    let k = (LAMBDA * W0).sqrt();
    let std = wf_std(opts.hs);
    let env_spec = BasicEnvironmentSpec {
        current_speed: opts.current_speed,
        current_direction: beta,
        bias_mean: b,
        bias_noise: b.abs() * 0.02 + Vector3::repeat(1e-9),
        bias_time_constant: Vector3::repeat(300.0),
        wf: [0, 1, 2].map(|i| WfDof { w0: W0, lambda: LAMBDA, sigma: std[i] / k }),
        ..BasicEnvironmentSpec::default()
    };
    let cfg = SimConfig {
        dt: SIM_DT,
        control_dt: CONTROL_DT,
        duration: opts.duration,
        decimate: 20,
        seed: opts.seed,
        eta0: Vector3::zeros(),
        nu0: Vector3::zeros(),
    };
    let env = BasicEnvironment::new(env_spec, cfg.dt, opts.seed, 10)?;
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.3, 0.3]),
        compass: SensorSpec::white("compass", 10.0, &[0.2f64.to_radians()]),
        velocity: None,
    };
    let sp = Setpoints::new(vec![0.0], vec![Vector3::zeros()])?;
    Simulation::new(v, bank, sensors, Box::new(env), Box::new(ctrl), sp, cfg).run()
}

/// Station-keeping error after `t_from` (s): (max horizontal distance from the set-point, m;
/// max |heading error|, rad; RMS horizontal distance, m) of the true LF position.
pub fn station_keeping_error(t: &Trajectory, t_from: f64) -> Result<(f64, f64, f64)> {
    let col = |n: &str| t.column(n).ok_or_else(|| MarineError::config("trajectory", n, "a DP trajectory channel"));
    let (time, n, e, psi) = (col("t")?, col("north")?, col("east")?, col("psi")?);
    let (mut dmax, mut pmax, mut s2, mut cnt) = (0.0_f64, 0.0_f64, 0.0, 0.0);
    for k in 0..time.len() {
        if time[k] >= t_from {
            let d = n[k].hypot(e[k]);
            dmax = dmax.max(d);
            pmax = pmax.max(crate::math::ssa(psi[k]).abs());
            s2 += d * d;
            cnt += 1.0;
        }
    }
    if cnt == 0.0 {
        return Err(MarineError::config("t_from", t_from, "a time inside the trajectory"));
    }
    Ok((dmax, pmax, (s2 / cnt).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pid_gains(v: &Vessel3) -> crate::control::PidGains {
        let LawSpec::Pid { gains, .. } = law_spec(v, "pid").unwrap() else { unreachable!() };
        crate::dpsystem::spec::pid_gains(&gains, v).unwrap()
    }

    /// Yaw-moment demand per unit yaw-rate estimate (N m s) of a fresh DTVSC at rest.
    fn dtvsc_yaw_rate_gain(v: &Vessel3) -> f64 {
        let tau_n = |r: f64| {
            let law = law_spec(v, "dtvsc").unwrap().build(v, CONTROL_DT).unwrap();
            let crate::dpsystem::Law::Dtvsc { mut ctrl, .. } = law else { unreachable!() };
            ctrl.step(&Vector3::new(0.0, 0.0, r), &Vector3::zeros(), 0.0, &Vector3::zeros()).unwrap().tau[2]
        };
        (tau_n(1e-3) - tau_n(-1e-3)) / 2e-3
    }

    #[test]
    fn dtvsc_keeps_the_osv_yaw_damping_and_is_unchanged_for_the_supply() {
        let osv = Vessel3::osv().unwrap();
        let d66 = osv.linearised_damping()[(2, 2)];
        // reaching pole at the hull's own yaw pole: no velocity feedback left (the old design,
        // omega_v = 0.1 rad/s, fed back about +(1 - 0.1 M_66 / D_66) D_66 = +0.9 D_66)
        assert!(dtvsc_yaw_rate_gain(&osv).abs() < 0.05 * d66, "{}", dtvsc_yaw_rate_gain(&osv) / d66);
        let bw = dtvsc_bandwidth(&osv);
        assert!((bw[2] - 1.0).abs() < 1e-12 && bw[0] == OMEGA_V && bw[1] == OMEGA_V, "{bw:?}");
        assert_eq!(dtvsc_bandwidth(&Vessel3::supply().unwrap()), Vector3::repeat(OMEGA_V));
    }

    #[test]
    fn pid_yaw_of_the_osv_is_a_pi_on_the_damping_model() {
        let osv = Vessel3::osv().unwrap();
        let (m, d) = (osv.M()[(2, 2)], osv.linearised_damping()[(2, 2)]);
        let g = pid_gains(&osv);
        let (kp, ki) = (g.kp[(2, 2)], g.ki[(2, 2)]);
        assert_eq!(g.kd[(2, 2)], 0.0);
        for j in 0..2 {
            for k in [&g.kp, &g.kd, &g.ki] {
                assert_eq!((k[(2, j)], k[(j, 2)]), (0.0, 0.0));
            }
        }
        // D s^2 + K_p s + K_i has the double root -w_n ...
        assert!((kp / (2.0 * d) - PID_W_N).abs() < 1e-15);
        assert!((kp * kp - 4.0 * d * ki).abs() < 1e-12 * kp * kp);
        // ... and M s^3 + D s^2 + K_p s + K_i is Hurwitz (Routh: D K_p > M K_i)
        assert!(d * kp > m * ki);
        // surge and sway, and every supply DOF, keep the pole placement (positive K_d)
        let sup = pid_gains(&Vessel3::supply().unwrap());
        assert!(g.kd[(0, 0)] > 0.0 && g.kd[(1, 1)] > 0.0);
        assert!((0..3).all(|i| sup.kd[(i, i)] > 0.0));
    }
}
