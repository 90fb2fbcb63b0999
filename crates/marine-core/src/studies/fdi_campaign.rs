//! Closed-loop fault campaign for fault-tolerant DP (thesis Sec 4.5, Fig 4.4-4.6; issue 7 item 5):
//! the 76.2 m supply vessel ([`Vessel3::supply`]) with the six thrusters of Table 4.1 keeps station
//! in a moderate sea under DTVSC (or PID) + wave-filtering EKF; the FDI chain (parity and
//! Luenberger residuals, CUSUM, isolation) watches the loop and the reconfiguration bank c0..c6
//! (eq 4.63) takes over the allocation after an isolated thruster fault.
//!
//! One run ([`simulate_run`]) is the engine [`Simulation`] with the DP system of [`system_spec`]
//! ([`DpSystem::build`]: EKF, law, the reconfiguration bank as its allocation) supervised by the
//! FDI chain ([`FdiSupervisor`], a [`Supervisor`] of the DP system); a campaign
//! ([`run_campaign`]) is every thruster x {loss, stall at each level} x seeds, plus fault-free runs,
//! each fault run simulated with and without reconfiguration, in parallel on an explicit rayon
//! pool. Run `i` uses the seed [`run_seed`]`(master, i)` (SplitMix64 finaliser of
//! `master + (i + 1) 0x9E3779B97F4A7C15`, the rule of every batch), so a run depends only on
//! `(spec, i)` and the table is bit-identical for any number of threads.
//!
//! Choices (the thesis gives no campaign; DESIGN.md §4 "fdicamp"):
//! * **Moderate sea** ([`SeaState::moderate`]): Hs = 2.5 m, w0 = 0.8 rad/s; WF motion of eq (4.4)
//!   on the position/heading measurements with stationary std 0.25 m (0.1 Hs) and 0.5 deg,
//!   lambda = 0.1; mean wind (10 m/s from 30 deg off the starboard bow) + mean wave drift lumped
//!   into the NED bias mean `b0 = (-60 kN, -50 kN, -1.0 MN m)` (eq 4.3), Gauss-Markov variation
//!   std (5 kN, 5 kN, 50 kN m), 300 s; current 0.5 m/s flowing towards south (from ahead). The
//!   required thrust (~(100 kN, 50 kN, 1 MN m)) loads every thruster by >= 24 kN under c0, so a
//!   loss is a detectable fault, and every c_i of the bank meets it with every stall level within
//!   80 % of the ratings (tested). Stall levels -25 %, -10 %, +35 % of the rating: larger ones
//!   (-50 % on a tunnel, +50 % on a main propeller) exceed the layout's capability under the
//!   remaining pair constraints.
//! * **Loop**: plant 0.1 s, control/FDI 0.5 s; DTVSC `lambda1 = -1.6, lambda2 = 0.64,
//!   lambda_u = 0.1`, bias integral mode, `K_p = 0.03 1/s` (stable at full scale only with such a
//!   slow position gain: the equivalent control is a one-sample velocity dead-beat that ignores the
//!   3-5 s thrust lags; `K_p = 0.06` drifts off); PID by pole placement (0.06 rad/s) as an option.
//!   Saturated fallback of the bank weighted with L = [`RECONFIG_YAW_SCALE_M`] (heading kept).
//! * **FDI measurement**: y = nu measured by a velocity sensor (DVL / GNSS-Doppler, LF velocity +
//!   white noise (0.005 m/s, 0.005 m/s, 0.01 deg/s) at the control rate), as eq (4.55) assumes.
//!   The thrust u fed to the residuals is the command passed through the **nominal actuator
//!   model** (a fault-free copy of the thruster bank: first-order lag, limits), averaged over the
//!   control interval (the plant holds thrust per plant step), so healthy thrusters give no residual.
//! * **Environment compensation**: the parity residual also sees the environment load
//!   (`eps = T_bar f + tau_env`). A slow estimate `tau_env_hat` (`+= (h/T) eps_k`, T = 10 s before
//!   arming, [`LoopTuning::track_time`] = 60 s after) is removed by feeding the chain `u + P (T_bar P)^-1 tau_env_hat`; it is
//!   frozen from the first alarm on.
//! * **Arming**: the CUSUMs are held at 0 until `t_arm` (transients); faults are injected at a
//!   uniform random time in `[t_fault_min, t_fault_max]` (ChaCha8, stream 77 of the run seed).
//! * **CUSUM design** ([`design_fdi`]): mu0, sigma of each residual from fault-free calibration runs
//!   (seeds [`run_seed`]`(master ^ 0xCA1B, j)`, disjoint from the campaign's), change
//!   `nu = change_sigmas sigma`, thresholds from Siegmund's ARL so that the three two-sided parity
//!   CUSUMs together give `false_alarms_per_hour` (each: ARL0 = 3 / rate). The residual samples
//!   are correlated at short lags (the parity filter of the sampled velocity noise), so the ARL is
//!   evaluated with the short-horizon long-run standard deviation ([`long_run_std`], Bartlett
//!   window of [`LONG_RUN_LAGS`] = 2 samples; [`threshold_long_run`]). Measured (16 fault-free runs,
//!   2 h, design 20/h, master seeds 7-10): 41, 41, 44, 44 alarms for 40 expected; with the
//!   marginal sigma ~1.7 x the design; a 40-lag window (slow environment residue the short-memory
//!   CUSUM does not integrate) over-corrects (0-38 alarms).
//! * **Isolation** by the directional isolator (all six thrusters) on the running mean of
//!   `r_psa - mu0` since the first alarm: decided when it returns the same unique thruster on
//!   [`CampaignSpec::confirm`] = 10 consecutive samples, else by the chain at the end of the window
//!   (60 samples). The Table 4.4 decision is scored on the chain's own full window (taken when
//!   it ends) in the run with c0 kept, in both Leu readings ([`LeuReading`], spec `leu_reading`). The fixed value of the failed
//!   thruster for c_i is estimated from the first alarm on and refined until the window ends: `v_hat = mean(u_i) + (c_i^T S^2 eps_mean)/|S c_i|^2`, `S = diag(1, 1, 1/10 m)`;
//!   `|v_hat| < 10 %` of the thruster's rating -> loss (fixed to 0), else stall at `v_hat`.
//! * **False alarms**: an alarm whose first sample precedes the fault onset is counted as a false
//!   alarm and the chain is reset (no reconfiguration): the campaign measures false alarms without
//!   letting them change the experiment.

use nalgebra::{SMatrix, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::actuator::{Fault, FaultKind, ThrusterBank};
use crate::control::IntegralMode;
use crate::dpsystem::{
    AllocSpec, DpLog, DpSystem, DpSystemSpec, DtvscGains, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec, Supervision,
    Supervisor,
};
use crate::error::{MarineError, Result, check};
use crate::fdi::config::{N_THR, SUPPLY_U_MAX, SUPPLY_U_MIN, TBar, Thrust, ThrusterConfig};
use crate::fdi::cusum::{estimate_noise, threshold_for_arl};
use crate::fdi::isolation::{CusumParams, DirectionalIsolator, FdiChain, FdiChainConfig, LeuReading};
use crate::fdi::reconfig::{FaultKind as LawFault, ThrusterFault};
use crate::math::ssa;
use crate::sensor::SensorSpec;
use crate::sim::{
    BasicEnvironment, BasicEnvironmentSpec, Commands, Measurements, SensorSuiteSpec, Setpoints, SimConfig, Simulation,
    Trajectory, WfDof,
};
use crate::vessel::Vessel3;

/// The seed of run `index` of the campaign (the project's one seed rule, [`crate::parallel::run_seed`]).
pub use crate::parallel::run_seed;

/// DP law of the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CampaignLaw {
    /// DTVSC (Theorem 1) with position feedback into the velocity reference.
    Dtvsc,
    /// PID by pole placement (baseline).
    Pid,
}

impl CampaignLaw {
    /// Parses `"dtvsc"` or `"pid"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "dtvsc" => Ok(Self::Dtvsc),
            "pid" => Ok(Self::Pid),
            other => Err(MarineError::config("campaign.law", other, "\"dtvsc\" or \"pid\"")),
        }
    }
    /// The name accepted by [`CampaignLaw::parse`].
    pub fn name(self) -> &'static str {
        match self {
            Self::Dtvsc => "dtvsc",
            Self::Pid => "pid",
        }
    }
}

/// Environment of the campaign (file section `[sea]` of the kind `fdi_campaign`; the defaults,
/// [`SeaState::moderate`], are the moderate sea of the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaState {
    /// Dominating wave frequency w0 (rad/s) of the WF motion of eq (4.4).
    pub w0: f64,
    /// Relative damping lambda of the WF motion of eq (4.4).
    pub wf_damping: f64,
    /// Stationary std of the WF motion (m, m, rad) added to the measurements (eq 4.4).
    pub wf_std: [f64; 3],
    /// Mean NED bias b0 (N, N, N m): wind + mean wave drift (eq 4.3).
    pub bias_mean: [f64; 3],
    /// Stationary std of the Gauss-Markov bias variation (N, N, N m).
    pub bias_std: [f64; 3],
    /// Time constant of the bias variation (s).
    pub bias_time_constant: f64,
    /// Current speed (m/s).
    pub current_speed: f64,
    /// Direction the current flows towards (rad, NED).
    pub current_direction: f64,
}

impl Default for SeaState {
    /// [`SeaState::moderate`].
    fn default() -> Self {
        Self::moderate()
    }
}

impl SeaState {
    /// The documented moderate sea (module documentation; Hs = 2.5 m, of which the WF std is
    /// 0.1 Hs).
    pub fn moderate() -> Self {
        Self {
            w0: 0.8,
            wf_damping: 0.1,
            wf_std: [0.25, 0.25, 0.5f64.to_radians()],
            bias_mean: [-60e3, -50e3, -1.0e6],
            bias_std: [5e3, 5e3, 50e3],
            bias_time_constant: 300.0,
            current_speed: 0.5,
            current_direction: std::f64::consts::PI,
        }
    }

    /// Checks every field (errors name `campaign.sea.<field>`, the value and what was expected).
    pub fn validate(&self) -> Result<()> {
        let f = |k: &str| format!("campaign.sea.{k}");
        check::positive(&f("w0"), self.w0)?;
        check::positive(&f("wf_damping"), self.wf_damping)?;
        check::positive(&f("bias_time_constant"), self.bias_time_constant)?;
        check::non_negative(&f("current_speed"), self.current_speed)?;
        check::finite(&f("current_direction"), self.current_direction)?;
        for i in 0..3 {
            check::non_negative(&f(&format!("wf_std[{i}]")), self.wf_std[i])?;
            check::finite(&f(&format!("bias_mean[{i}]")), self.bias_mean[i])?;
            check::non_negative(&f(&format!("bias_std[{i}]")), self.bias_std[i])?;
        }
        Ok(())
    }

    fn environment(&self) -> Result<BasicEnvironmentSpec> {
        self.validate()?;
        let k = (self.wf_damping * self.w0).sqrt();
        let wf = [0, 1, 2].map(|i| WfDof { w0: self.w0, lambda: self.wf_damping, sigma: self.wf_std[i] / k });
        let q = Vector3::from_fn(|i, _| self.bias_std[i] * (2.0 / self.bias_time_constant).sqrt());
        Ok(BasicEnvironmentSpec {
            current_speed: self.current_speed,
            current_direction: self.current_direction,
            bias_mean: Vector3::from_column_slice(&self.bias_mean),
            bias_noise: q,
            bias_time_constant: Vector3::repeat(self.bias_time_constant),
            wf,
            wind: None,
        })
    }
}

/// Tuning of the campaign's wave-filtering EKF (file section `[ekf]`; [`ekf_spec`]). Its WF
/// model takes the sea's `w0` and WF std ([`SeaState`]) with its own damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EkfTuning {
    /// Relative damping zeta of the EKF's WF model.
    pub wf_damping: f64,
    /// Bias spectral densities q_b (N^2/s, N^2/s, N^2 m^2/s).
    pub q_b: [f64; 3],
    /// Velocity process-noise densities q_nu (N^2/s, N^2/s, N^2 m^2/s).
    pub q_nu: [f64; 3],
    /// Position measurement std (m) (GNSS noise of the simulation is 0.5 m).
    pub r_pos: f64,
    /// Heading measurement std (rad) (compass noise of the simulation is 0.1 deg).
    pub r_heading: f64,
    /// Initial variance of the pose, velocity and WF states.
    pub p0_pose: f64,
    /// Initial std of the bias states (N, N, N m).
    pub p0_bias_std: [f64; 3],
}

impl Default for EkfTuning {
    fn default() -> Self {
        Self {
            wf_damping: 0.1,
            q_b: [1e4f64.powi(2), 1e4f64.powi(2), 2.5e5f64.powi(2)],
            q_nu: [1e3f64.powi(2), 1e3f64.powi(2), 1e5f64.powi(2)],
            r_pos: 0.5,
            r_heading: 0.1f64.to_radians(),
            p0_pose: 1e-2,
            p0_bias_std: [2e5, 2e5, 2e6],
        }
    }
}

impl EkfTuning {
    /// Checks every field (errors name `campaign.ekf.<field>`, the value and what was expected).
    pub fn validate(&self) -> Result<()> {
        let f = |k: &str| format!("campaign.ekf.{k}");
        check::positive(&f("wf_damping"), self.wf_damping)?;
        check::positive(&f("r_pos"), self.r_pos)?;
        check::positive(&f("r_heading"), self.r_heading)?;
        check::positive(&f("p0_pose"), self.p0_pose)?;
        for i in 0..3 {
            check::non_negative(&f(&format!("q_b[{i}]")), self.q_b[i])?;
            check::non_negative(&f(&format!("q_nu[{i}]")), self.q_nu[i])?;
            check::positive(&f(&format!("p0_bias_std[{i}]")), self.p0_bias_std[i])?;
        }
        Ok(())
    }
}

/// Loop tuning of the campaign (DP law, environment tracker of the FDI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopTuning {
    /// Position feedback gain K_p of the DTVSC velocity reference (1/s).
    pub k_p: f64,
    /// DTVSC surface coefficients lambda1, lambda2 (per sample) and reaching gain lambda_u.
    pub lambda: [f64; 3],
    /// PID pole-placement natural frequency (rad/s).
    pub pid_w_n: f64,
    /// Time constant (s) of the FDI environment-load tracker after arming.
    pub track_time: f64,
}

impl Default for LoopTuning {
    fn default() -> Self {
        Self { k_p: 0.03, lambda: [-1.6, 0.64, 0.1], pid_w_n: 0.06, track_time: 60.0 }
    }
}

/// Configuration of a fault campaign (defaults: [`CampaignSpec::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSpec {
    /// Run duration (s).
    pub duration: f64,
    /// Plant (RK4) step (s).
    pub dt: f64,
    /// Control / FDI sample time (s), an integer multiple of `dt`.
    pub control_dt: f64,
    /// The CUSUMs are armed from this time (s).
    pub t_arm: f64,
    /// Earliest fault onset (s), >= `t_arm`.
    pub t_fault_min: f64,
    /// Latest fault onset (s), < `duration`.
    pub t_fault_max: f64,
    /// Faulty thrusters (zero-based 0..5).
    pub thrusters: Vec<usize>,
    /// Stall levels as fractions of the rating in the stall direction (`f > 0`: `f u_max`,
    /// `f < 0`: `|f| u_min`), each in [-1, 1].
    pub stall_fractions: Vec<f64>,
    /// Seeds per fault case.
    pub n_seeds: usize,
    /// Number of fault-free runs.
    pub n_fault_free: usize,
    /// Master seed.
    pub master_seed: u64,
    /// Design false-alarm rate of the detector (1/h).
    pub false_alarms_per_hour: f64,
    /// Expected change nu of each CUSUM in residual standard deviations.
    pub change_sigmas: f64,
    /// Parity filter pole a (rad/s).
    pub parity_pole: f64,
    /// Longest isolation window (samples after the first alarm): the chain's Table 4.4 /
    /// directional decision at the end of it is used if no earlier decision was confirmed.
    pub window: usize,
    /// Early decision: the directional isolator (all six columns) must return the same unique
    /// thruster on this many consecutive samples after the first alarm (>= 1).
    pub confirm: usize,
    /// DP law.
    pub law: CampaignLaw,
    /// Environment.
    pub sea: SeaState,
    /// EKF tuning.
    pub ekf: EkfTuning,
    /// White-noise std of the velocity measurement (m/s, m/s, rad/s).
    pub velocity_noise: [f64; 3],
    /// Number of fault-free calibration runs of the CUSUM design.
    pub n_calibration: usize,
    /// Loop tuning.
    pub tuning: LoopTuning,
    /// Reading of Table 4.4's Leu1 / Leu2 rows for `table_isolated` (both readings are reported).
    pub leu_reading: LeuReading,
}

impl Default for CampaignSpec {
    fn default() -> Self {
        Self {
            duration: 600.0,
            dt: 0.1,
            control_dt: 0.5,
            t_arm: 150.0,
            t_fault_min: 200.0,
            t_fault_max: 350.0,
            thrusters: (0..N_THR).collect(),
            stall_fractions: vec![-0.25, -0.1, 0.35],
            n_seeds: 20,
            n_fault_free: 20,
            master_seed: 20130121,
            false_alarms_per_hour: 0.1,
            change_sigmas: 4.0,
            parity_pole: 0.2,
            window: 60,
            confirm: 10,
            law: CampaignLaw::Dtvsc,
            sea: SeaState::moderate(),
            ekf: EkfTuning::default(),
            velocity_noise: [0.005, 0.005, 0.01f64.to_radians()],
            n_calibration: 8,
            tuning: LoopTuning::default(),
            leu_reading: LeuReading::Normalised,
        }
    }
}

impl CampaignSpec {
    /// Validates every field (errors name the field, value and expectation).
    pub fn validate(&self) -> Result<()> {
        check::positive("campaign.duration", self.duration)?;
        check::positive("campaign.dt", self.dt)?;
        check::positive("campaign.control_dt", self.control_dt)?;
        crate::caps::steps("campaign.duration", self.duration / self.dt)?;
        let runs = (self.thrusters.len() * (1 + self.stall_fractions.len())).saturating_mul(self.n_seeds);
        crate::caps::at_most(
            "campaign.n_seeds x cases",
            runs.saturating_add(self.n_fault_free),
            crate::caps::MAX_RUNS,
        )?;
        crate::caps::at_most("campaign.n_calibration", self.n_calibration, crate::caps::MAX_RUNS)?;
        crate::caps::at_most("campaign.window", self.window, crate::caps::MAX_STEPS as usize)?;
        let r = self.control_dt / self.dt;
        if (r - r.round()).abs() > 1e-9 * r || r.round() < 1.0 {
            return Err(MarineError::config(
                "campaign.control_dt",
                self.control_dt,
                format!("an integer multiple of dt = {}", self.dt),
            ));
        }
        check::in_range("campaign.t_arm", self.t_arm, 0.0, self.duration)?;
        check::in_range("campaign.t_fault_min", self.t_fault_min, self.t_arm, self.duration)?;
        check::in_range("campaign.t_fault_max", self.t_fault_max, self.t_fault_min, self.duration)?;
        for (k, &i) in self.thrusters.iter().enumerate() {
            if i >= N_THR {
                return Err(MarineError::config(format!("campaign.thrusters[{k}]"), i, "a thruster index 0..5"));
            }
        }
        for (k, &f) in self.stall_fractions.iter().enumerate() {
            check::in_range(&format!("campaign.stall_fractions[{k}]"), f, -1.0, 1.0)?;
        }
        check::positive("campaign.false_alarms_per_hour", self.false_alarms_per_hour)?;
        check::positive("campaign.change_sigmas", self.change_sigmas)?;
        check::positive("campaign.parity_pole", self.parity_pole)?;
        for i in 0..3 {
            check::positive(&format!("campaign.velocity_noise[{i}]"), self.velocity_noise[i])?;
        }
        if self.confirm == 0 {
            return Err(MarineError::config("campaign.confirm", 0, "at least 1 sample"));
        }
        if self.n_calibration == 0 {
            return Err(MarineError::config("campaign.n_calibration", 0, "at least 1 calibration run"));
        }
        self.sea.validate()?;
        self.ekf.validate()
    }

    /// Control samples per plant step ratio.
    fn ratio(&self) -> usize {
        (self.control_dt / self.dt).round() as usize
    }
}

/// One fault case: `thruster = None` is a fault-free run; `stall = None` a complete loss.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultCase {
    /// Faulty thruster (zero-based) or None.
    pub thruster: Option<usize>,
    /// Stall thrust (N) or None (loss).
    pub stall: Option<f64>,
}

impl FaultCase {
    /// Validates the case against the supply layout limits.
    pub fn validate(&self) -> Result<()> {
        match (self.thruster, self.stall) {
            (None, Some(_)) => Err(MarineError::config("fault.stall", "a stall value", "no stall without a thruster")),
            (Some(i), _) if i >= N_THR => Err(MarineError::config("fault.thruster", i, "a thruster index 0..5")),
            (Some(i), Some(v)) => {
                check::in_range("fault.stall", v, SUPPLY_U_MIN[i], SUPPLY_U_MAX[i])?;
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// Stall thrust (N) of `thruster` at `fraction` of its rating (see [`CampaignSpec::stall_fractions`]).
pub fn stall_value(thruster: usize, fraction: f64) -> f64 {
    if fraction >= 0.0 { fraction * SUPPLY_U_MAX[thruster] } else { -fraction * SUPPLY_U_MIN[thruster] }
}

/// [`stall_value`] with its arguments checked: `thruster` in 0..5 (`fault.thruster`), `fraction`
/// in [-1, 1] (`fault.fraction`).
pub fn checked_stall_value(thruster: usize, fraction: f64) -> Result<f64> {
    if thruster >= N_THR {
        return Err(MarineError::config("fault.thruster", thruster, "a thruster index 0..5"));
    }
    check::in_range("fault.fraction", fraction, -1.0, 1.0)?;
    Ok(stall_value(thruster, fraction))
}

/// Per-run outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    /// Fault onset (s), NaN for fault-free runs.
    pub t_fault: f64,
    /// A fault was detected at or after the onset.
    pub detected: bool,
    /// First alarm time minus onset (s), NaN if not detected.
    pub detection_delay: f64,
    /// Thruster isolated by the directional isolator (-1: none / ambiguous / not detected).
    pub isolated: i64,
    /// Thruster isolated by the Table 4.4 logic in the design's Leu reading at the end of the
    /// chain's own window (-1: none).
    pub table_isolated: i64,
    /// Table 4.4 decision in each Leu reading `[sign, normalised]` (-1: none).
    pub table_isolated_by_reading: [i64; 2],
    /// Alarm vector of that decision as bits `PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2`, in
    /// each reading `[sign, normalised]` (-1: no decision).
    pub table_alm: [i64; 2],
    /// False alarms (alarms starting before the onset; every alarm of a fault-free run).
    pub false_alarms: u32,
    /// Estimated fixed thrust of the isolated thruster (N), NaN if none.
    pub stall_estimate: f64,
    /// The allocation was switched to c_i.
    pub reconfigured: bool,
    /// Max horizontal distance from the set-point over `[t_arm, onset)` (m).
    pub max_pos_before: f64,
    /// Max horizontal distance after the onset (fault-free: after `t_arm`) (m).
    pub max_pos: f64,
    /// Max |heading error| after the onset (fault-free: after `t_arm`) (rad).
    pub max_psi: f64,
}

/// Flat campaign table (one entry per run, in run order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CampaignTable {
    /// Run index.
    pub run: Vec<u64>,
    /// Run seed ([`run_seed`]).
    pub seed: Vec<u64>,
    /// Faulty thruster (zero-based), -1 = fault-free.
    pub thruster: Vec<i64>,
    /// 0 = none, 1 = loss, 2 = stall.
    pub kind: Vec<u8>,
    /// Stall thrust (N), NaN for loss / fault-free.
    pub stall_value: Vec<f64>,
    /// Fault onset (s), NaN for fault-free.
    pub t_fault: Vec<f64>,
    /// Detected after the onset.
    pub detected: Vec<bool>,
    /// Detection delay (s), NaN if not detected.
    pub detection_delay: Vec<f64>,
    /// Directional isolation (-1 none).
    pub isolated: Vec<i64>,
    /// Table 4.4 isolation in the design's Leu reading (-1 none), scored on the chain's own full
    /// window in the run with c0 kept (no isolator's decision changes the loop before it).
    pub table_isolated: Vec<i64>,
    /// Table 4.4 isolation with the sign reading of Leu1 / Leu2 (same run and window).
    pub table_isolated_sign: Vec<i64>,
    /// Table 4.4 isolation with the normalised reading (same run and window).
    pub table_isolated_normalised: Vec<i64>,
    /// Alarm vector of the sign-reading decision (bits, [`RunOutcome::table_alm`]).
    pub table_alm_sign: Vec<i64>,
    /// Alarm vector of the normalised-reading decision (bits).
    pub table_alm_normalised: Vec<i64>,
    /// False alarms.
    pub false_alarms: Vec<u32>,
    /// Estimated fixed thrust of the isolated thruster (N).
    pub stall_estimate: Vec<f64>,
    /// Max distance before the onset (m).
    pub max_pos_before: Vec<f64>,
    /// With reconfiguration: max distance after the onset (m).
    pub max_pos_reconf: Vec<f64>,
    /// With reconfiguration: max |heading error| after the onset (rad).
    pub max_psi_reconf: Vec<f64>,
    /// Without reconfiguration (c0 kept): max distance after the onset (m).
    pub max_pos_noreconf: Vec<f64>,
    /// Without reconfiguration: max |heading error| after the onset (rad).
    pub max_psi_noreconf: Vec<f64>,
    /// False-alarm exposure (s): armed time before the onset, `t_fault - t_arm` (fault-free:
    /// `duration - t_arm`).
    pub monitored: Vec<f64>,
}

/// Result of [`run_campaign`]: the table and the FDI design used.
#[derive(Debug, Clone)]
pub struct CampaignResult {
    /// One row per run.
    pub table: CampaignTable,
    /// Chain configuration (CUSUM design from the calibration runs).
    pub design: FdiChainConfig,
}

/// Pair-spreading map `P (T_bar P)^-1` (6 x 3): `T_bar Q = I`.
fn pair_inverse(cfg: &ThrusterConfig) -> Result<SMatrix<f64, N_THR, 3>> {
    let inv = cfg
        .t_pair()
        .try_inverse()
        .ok_or_else(|| MarineError::numerical("campaign.pair_inverse", "T_bar P is singular"))?;
    Ok(ThrusterConfig::pair_matrix() * inv)
}

/// Yaw scale L (m) of the saturated fallback `min |S (G w - b)|`, `S = diag(1, 1, 1/L)`, of the
/// reconfiguration bank in the campaign: a moment error counts as a force error at a 10 m arm,
/// so heading is kept preferentially when the thrusters saturate (with L = 76.2 m the heading
/// was given up first and drifted by 30 deg after a main-propeller stall at 200 kN).
pub const RECONFIG_YAW_SCALE_M: f64 = 10.0;

/// Log channels of [`FdiSupervisor`] (after the DP system's `tau_cmd_x/y/n`). The CUSUM statistics `g_*` are the values **before** the
/// reset that follows an alarm, so an alarm sample shows the crossing of the threshold; `y_u`,
/// `y_v`, `y_r` are the measured velocity the chain read (its input `y = nu_m`, m/s, m/s, rad/s).
pub const FTC_LOG: [&str; 27] = [
    "r_psa_x",
    "r_psa_y",
    "r_psa_n",
    "r_lue_r",
    "g_pos_x",
    "g_neg_x",
    "g_pos_y",
    "g_neg_y",
    "g_pos_n",
    "g_neg_n",
    "g_leu_up",
    "g_leu_down",
    "detected",
    "t_detect",
    "isolated",
    "table_isolated",
    "table_isolated_sign",
    "table_isolated_normalised",
    "table_alm_sign",
    "table_alm_normalised",
    "false_alarms",
    "reconfigured",
    "stall_estimate",
    "armed",
    "y_u",
    "y_v",
    "y_r",
];

/// The FDI chain of Ch. 4 as the [`Supervisor`] of the fault-tolerant DP system (EKF ->
/// DTVSC/PID -> [`AllocSpec::Reconfig`], assembled by [`DpSystem::build`]): it watches the
/// measured velocity and the commanded thrust through the nominal actuator model, detects and
/// isolates a thruster fault, and hands it to the reconfigurable allocation (module documentation).
pub struct FdiSupervisor {
    chain: FdiChain,
    iso: DirectionalIsolator,
    confirm: usize,
    window: usize,
    streak: (Option<usize>, usize),
    mu0: Vector3<f64>,
    model: ThrusterBank,
    t_bar: TBar,
    q_pair: SMatrix<f64, N_THR, 3>,
    n_sub: usize,
    dt: f64,
    h: f64,
    t_arm: f64,
    t_fault: f64,
    track_time: f64,
    reconfigure: bool,
    tau_env_hat: Vector3<f64>,
    r_prev: Vector3<f64>,
    decay: f64,
    beta: f64,
    armed: bool,
    alarm_open: bool,
    t_first: f64,
    eps_sum: Vector3<f64>,
    r_sum: Vector3<f64>,
    u_sum: Thrust,
    n_sum: usize,
    detected: bool,
    t_detect: f64,
    isolated: i64,
    table_isolated: i64,
    table_by_reading: [i64; 2],
    table_alm: [i64; 2],
    table_done: bool,
    false_alarms: u32,
    stall_estimate: f64,
    active: Option<ThrusterFault>,
    u_min: [f64; N_THR],
    u_max: [f64; N_THR],
    names: Vec<String>,
    log: [f64; 27],
}

/// The vessel and thruster bank of a campaign run: the supply vessel with the six thrusters of
/// Table 4.1 ([`Plant::supply`], the campaign's), or any [`Vessel3`] with six fixed-direction
/// thrusters in the pairs of eq (4.7) (issue 18: the surge/sway/yaw projection of an imported
/// hydrodynamic database with its own layout). The FDI residuals, the isolator, the nominal
/// actuator model and the reconfiguration bank all take `M`, `D` and `T_bar` from it.
#[derive(Debug, Clone)]
pub struct Plant {
    vessel: Vessel3,
    bank: ThrusterBank,
    cfg: ThrusterConfig,
}

impl Plant {
    /// `vessel` with the fault-free `bank` (six fixed-direction thrusters, `T_bar P` invertible:
    /// [`ThrusterConfig::of`]).
    pub fn new(vessel: Vessel3, bank: ThrusterBank) -> Result<Self> {
        let cfg = ThrusterConfig::of(bank.specs())?;
        Ok(Self { vessel, bank, cfg })
    }

    /// The campaign's supply vessel and Table 4.1 bank (azimuths at +-45 deg).
    pub fn supply() -> Result<Self> {
        Self::new(Vessel3::supply()?, ThrusterBank::supply_table_4_1(45f64.to_radians(), -45f64.to_radians())?)
    }

    /// Stall thrust (N) of `thruster` at `fraction` of its rating (see [`CampaignSpec::stall_fractions`]).
    pub fn stall_value(&self, thruster: usize, fraction: f64) -> f64 {
        let c = &self.cfg;
        if fraction >= 0.0 { fraction * c.u_max[thruster] } else { -fraction * c.u_min[thruster] }
    }

    /// Checks `case` against this plant: a thruster index 0..5 (`fault.thruster`), a stall only
    /// with a thruster and within its limits (`fault.stall`).
    pub fn check_case(&self, case: &FaultCase) -> Result<()> {
        match (case.thruster, case.stall) {
            (None, Some(_)) => Err(MarineError::config("fault.stall", "a stall value", "no stall without a thruster")),
            (Some(i), _) if i >= N_THR => Err(MarineError::config("fault.thruster", i, "a thruster index 0..5")),
            (Some(i), Some(v)) => check::in_range("fault.stall", v, self.cfg.u_min[i], self.cfg.u_max[i]).map(|_| ()),
            _ => Ok(()),
        }
    }
}

/// The campaign's EKF: WF model of the sea (`w0`, WF std) with the damping of [`EkfTuning`],
/// its process noise, measurement variances and diagonal `P0` (the bias states from their std).
pub fn ekf_spec(sea: &SeaState, ekf: &EkfTuning) -> EkfSpec {
    let zeta = ekf.wf_damping;
    let var = |s: f64| s * s;
    EkfSpec::Tuned {
        omega0: Vector3::repeat(sea.w0),
        zeta: Vector3::repeat(zeta),
        sigma_w: Vector3::from_fn(|i, _| sea.wf_std[i].max(1e-6) / (zeta * sea.w0).sqrt()),
        q_b: Vector3::from_column_slice(&ekf.q_b),
        q_nu: Vector3::from_column_slice(&ekf.q_nu),
        r: Vector3::new(ekf.r_pos.powi(2), ekf.r_pos.powi(2), ekf.r_heading.powi(2)),
        p0_pose: ekf.p0_pose,
        p0_bias: Vector3::from_fn(|i, _| var(ekf.p0_bias_std[i])),
    }
}

/// The campaign's law: DTVSC with the fixed surface of [`LoopTuning::lambda`], bias integral
/// mode, sector `1e-4` and `K_p` of the tuning; or the NED PID by pole placement (`w_n` of the
/// tuning, `zeta = 1`, integral pole `0.1 w_n`) with the EKF bias as feed-forward.
pub fn law_spec(law: CampaignLaw, tu: &LoopTuning) -> LawSpec {
    match law {
        CampaignLaw::Dtvsc => LawSpec::Dtvsc {
            gains: DtvscGains::Fixed {
                lambda1: Vector3::repeat(tu.lambda[0]),
                lambda2: Vector3::repeat(tu.lambda[1]),
                lambda_u: Vector3::repeat(tu.lambda[2]),
                integral: IntegralMode::Bias,
            },
            gamma: Vector3::repeat(1e-4),
            k_p: Vector3::repeat(tu.k_p),
        },
        CampaignLaw::Pid => LawSpec::PidBiasFeedforward {
            gains: PidGainSpec::PolePlacement {
                w_n: Vector3::repeat(tu.pid_w_n),
                zeta: Vector3::repeat(1.0),
                integral_ratio: 0.1,
                pi_where_damped: false,
            },
        },
    }
}

/// The campaign's DP system: the EKF of [`ekf_spec`], the law of [`law_spec`] and the
/// reconfiguration bank ([`AllocSpec::Reconfig`], yaw scale [`RECONFIG_YAW_SCALE_M`]) at the
/// control step, logging the force demand (the supervisor's channels follow).
pub fn system_spec(spec: &CampaignSpec) -> DpSystemSpec {
    DpSystemSpec {
        estimator: EstimatorSpec::Ekf(ekf_spec(&spec.sea, &spec.ekf)),
        law: law_spec(spec.law, &spec.tuning),
        allocation: AllocSpec::Reconfig { yaw_scale_m: RECONFIG_YAW_SCALE_M },
        reference: None,
        h: spec.control_dt,
        log: DpLog::Demand,
    }
}

impl FdiSupervisor {
    /// Builds the supervisor for `spec`, chain configuration `fdi`, fault onset `t_fault`
    /// (`f64::INFINITY` for a fault-free run; used only to classify alarms as false) and
    /// `reconfigure` (hand the isolated fault to the allocation, else keep c0).
    pub fn new(spec: &CampaignSpec, fdi: &FdiChainConfig, t_fault: f64, reconfigure: bool) -> Result<Self> {
        Self::on(&Plant::supply()?, spec, fdi, t_fault, reconfigure)
    }

    /// [`FdiSupervisor::new`] for the vessel and thrusters of `plant`.
    pub fn on(
        plant: &Plant,
        spec: &CampaignSpec,
        fdi: &FdiChainConfig,
        t_fault: f64,
        reconfigure: bool,
    ) -> Result<Self> {
        let (v, cfg) = (&plant.vessel, &plant.cfg);
        let h = spec.control_dt;
        let chain = FdiChain::new(v.M(), &v.linearised_damping(), &cfg.t_bar, fdi)?;
        let a = chain.parity_pole();
        let decay = (-a * h).exp();
        let beta = -(-a * h).exp_m1() / a;
        Ok(Self {
            chain,
            iso: DirectionalIsolator::new(&cfg.t_bar, fdi.yaw_scale_m, fdi.max_sine)?,
            confirm: spec.confirm,
            window: spec.window,
            streak: (None, 0),
            mu0: Vector3::new(fdi.psa[0].mu0, fdi.psa[1].mu0, fdi.psa[2].mu0),
            model: plant.bank.clone(),
            t_bar: cfg.t_bar,
            q_pair: pair_inverse(cfg)?,
            n_sub: spec.ratio(),
            dt: spec.dt,
            h,
            t_arm: spec.t_arm,
            t_fault,
            track_time: spec.tuning.track_time,
            reconfigure,
            tau_env_hat: Vector3::zeros(),
            r_prev: Vector3::zeros(),
            decay,
            beta,
            armed: false,
            alarm_open: false,
            t_first: f64::NAN,
            eps_sum: Vector3::zeros(),
            r_sum: Vector3::zeros(),
            u_sum: Thrust::zeros(),
            n_sum: 0,
            detected: false,
            t_detect: f64::NAN,
            isolated: -1,
            table_isolated: -1,
            table_by_reading: [-1; 2],
            table_alm: [-1; 2],
            table_done: false,
            false_alarms: 0,
            stall_estimate: f64::NAN,
            active: None,
            u_min: cfg.u_min,
            u_max: cfg.u_max,
            names: FTC_LOG.iter().map(|s| (*s).to_owned()).collect(),
            log: [0.0; 27],
        })
    }

    /// Sets c_i with the current estimate of the fixed thrust of thruster i (loss below 10 % of
    /// the rating).
    fn set_fault(&mut self, i: usize) {
        let v = self.estimate_fixed_value(i);
        self.stall_estimate = v;
        let rating = self.u_max[i].max(-self.u_min[i]);
        let kind = if v.abs() < 0.1 * rating { LawFault::Loss } else { LawFault::Stall(v) };
        self.active = Some(ThrusterFault { index: i, kind });
    }

    fn estimate_fixed_value(&self, i: usize) -> f64 {
        let n = self.n_sum.max(1) as f64;
        let eps = self.eps_sum / n;
        let s = Vector3::new(1.0, 1.0, 0.1);
        let c = self.t_bar.column(i).component_mul(&s);
        let f = c.dot(&eps.component_mul(&s)) / c.norm_squared();
        (self.u_sum[i] / n + f).clamp(self.u_min[i], self.u_max[i])
    }
}

impl Supervisor for FdiSupervisor {
    fn observe(&mut self, t: f64, meas: &Measurements, cmd: &Commands) -> Result<Supervision> {
        // steps 1-3 (estimate, law, allocation with c0 or the c_i decided at the previous sample)
        // are the DP system's; the supervisor starts from the commands
        // 4. nominal actuator model: thrust held over each plant step of the coming interval
        let mut u_mean = Thrust::zeros();
        for j in 0..self.n_sub {
            for i in 0..N_THR {
                u_mean[i] += self.model.thrust()[i];
            }
            self.model.step(t + j as f64 * self.dt, self.dt, &cmd.thrust, &cmd.alpha)?;
        }
        u_mean /= self.n_sub as f64;
        let tau_applied = self.t_bar * u_mean;
        // 5. FDI on measured nu and modelled thrust with the environment compensation
        let u_aug = u_mean + self.q_pair * self.tau_env_hat;
        let out = self.chain.step(&meas.nu_m, &u_aug)?;
        let eps = (out.r_psa - self.r_prev * self.decay) / self.beta;
        self.r_prev = out.r_psa;
        if !self.armed && t >= self.t_arm {
            self.armed = true;
            self.chain.reset_decision();
        }
        if !self.armed {
            self.tau_env_hat += eps * (self.h / 10.0);
            self.chain.reset_decision();
        } else if self.detected {
            // refine the fixed-value estimate of the isolated thruster over the rest of the window
            if let Some(f) = self.active
                && self.n_sum < self.window
            {
                self.eps_sum += eps;
                self.u_sum += u_mean;
                self.n_sum += 1;
                self.set_fault(f.index);
            }
        } else {
            if out.detected && !self.alarm_open {
                self.alarm_open = true;
                self.t_first = t;
                self.eps_sum = Vector3::zeros();
                self.r_sum = Vector3::zeros();
                self.u_sum = Thrust::zeros();
                self.n_sum = 0;
                self.streak = (None, 0);
            }
            if self.alarm_open {
                self.eps_sum += eps;
                self.r_sum += out.r_psa - self.mu0;
                self.u_sum += u_mean;
                self.n_sum += 1;
                match self.iso.isolate(&(self.r_sum / self.n_sum as f64), 0b11_1111) {
                    Some(c) if self.streak.0 == Some(c) => self.streak.1 += 1,
                    Some(c) => self.streak = (Some(c), 1),
                    None => self.streak = (None, 0),
                }
                let early = self.streak.1 >= self.confirm;
                if early || out.decided {
                    if self.t_first < self.t_fault {
                        self.false_alarms += 1;
                        self.chain.reset_decision();
                        self.alarm_open = false;
                    } else {
                        let fault = self.streak.0.or(out.fault);
                        self.detected = true;
                        self.t_detect = self.t_first;
                        self.isolated = fault.map_or(-1, |i| i as i64);
                        if let Some(i) = fault {
                            self.set_fault(i);
                        }
                    }
                }
            } else {
                self.tau_env_hat += eps * (self.h / self.track_time);
            }
        }
        // the thesis' Table 4.4 logic is scored on the chain's own full window (not at the early
        // directional decision, when the Leu CUSUM may not have alarmed yet)
        if self.detected && !self.table_done && out.decided {
            self.table_done = true;
            self.table_isolated = index_or_none(out.table_fault);
            self.table_by_reading = out.table_fault_by_reading.map(index_or_none);
            let bits = |a: &[bool; 5]| a.iter().enumerate().map(|(j, &b)| i64::from(b) << j).sum::<i64>();
            self.table_alm = out.alm_by_reading.map(|a| bits(&a));
        }
        // 6. log (CUSUM statistics before reset)
        let l = &mut self.log;
        l[0..3].copy_from_slice(out.r_psa.as_slice());
        l[3] = out.r_lue[2];
        for j in 0..3 {
            l[4 + 2 * j] = out.g_psa[j][0];
            l[5 + 2 * j] = out.g_psa[j][1];
        }
        l[10] = out.g_leu[0];
        l[11] = out.g_leu[1];
        l[12] = f64::from(u8::from(self.detected));
        l[13] = self.t_detect;
        l[14] = self.isolated as f64;
        l[15] = self.table_isolated as f64;
        l[16] = self.table_by_reading[0] as f64;
        l[17] = self.table_by_reading[1] as f64;
        l[18] = self.table_alm[0] as f64;
        l[19] = self.table_alm[1] as f64;
        l[20] = f64::from(self.false_alarms);
        l[21] = f64::from(u8::from(self.reconfigure && self.active.is_some()));
        l[22] = self.stall_estimate;
        l[23] = f64::from(u8::from(self.armed));
        l[24..27].copy_from_slice(meas.nu_m.as_slice());
        Ok(Supervision { fault: if self.reconfigure { self.active } else { None }, tau_applied: Some(tau_applied) })
    }

    fn log_names(&self) -> &[String] {
        &self.names
    }

    fn log(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.log);
    }
}

/// Zero-based index as i64, -1 for None (the campaign's "no decision").
fn index_or_none(x: Option<usize>) -> i64 {
    x.map_or(-1, |i| i as i64)
}

/// Fault onset of the run with `seed`: uniform in `[t_fault_min, t_fault_max]`, ChaCha8 stream 77,
/// rounded to the plant step.
pub fn fault_time(spec: &CampaignSpec, seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(77);
    let u: f64 = rng.random();
    let t = spec.t_fault_min + u * (spec.t_fault_max - spec.t_fault_min);
    (t / spec.dt).round() * spec.dt
}

/// Simulates one run; returns the trajectory (one row per control sample; controller channels
/// prefixed `ctrl_`, see [`FTC_LOG`]) and its outcome.
pub fn simulate_run(
    spec: &CampaignSpec,
    fdi: &FdiChainConfig,
    case: &FaultCase,
    seed: u64,
    reconfigure: bool,
) -> Result<(Trajectory, RunOutcome)> {
    spec.validate()?;
    case.validate()?;
    simulate_run_on(&Plant::supply()?, spec, fdi, case, seed, reconfigure)
}

/// [`simulate_run`] on the vessel and thrusters of `plant` (`case.stall` within its limits).
pub fn simulate_run_on(
    plant: &Plant,
    spec: &CampaignSpec,
    fdi: &FdiChainConfig,
    case: &FaultCase,
    seed: u64,
    reconfigure: bool,
) -> Result<(Trajectory, RunOutcome)> {
    spec.validate()?;
    plant.check_case(case)?;
    let t_fault = if case.thruster.is_some() { fault_time(spec, seed) } else { f64::INFINITY };
    let v = plant.vessel.clone();
    let mut bank = plant.bank.clone();
    if let Some(i) = case.thruster {
        let kind = case.stall.map_or(FaultKind::Loss, FaultKind::StallAt);
        bank.add_fault(Fault { thruster: i, kind, t_start: t_fault, t_end: f64::INFINITY })?;
    }
    let mut ctrl = DpSystem::build(&system_spec(spec), &v, bank.specs())?;
    ctrl.set_supervisor(Box::new(FdiSupervisor::on(plant, spec, fdi, t_fault, reconfigure)?));
    let env = BasicEnvironment::new(spec.sea.environment()?, spec.dt, seed, 10)?;
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.5, 0.5]),
        compass: SensorSpec::white("compass", 1.0 / spec.control_dt, &[0.1f64.to_radians()]),
        velocity: Some(SensorSpec::white("velocity", 1.0 / spec.control_dt, &spec.velocity_noise)),
    };
    let cfg = SimConfig {
        dt: spec.dt,
        control_dt: spec.control_dt,
        duration: spec.duration,
        decimate: spec.ratio(),
        seed,
        eta0: Vector3::zeros(),
        nu0: Vector3::zeros(),
    };
    let traj =
        Simulation::new(v, bank, sensors, Box::new(env), Box::new(ctrl), Setpoints::constant(Vector3::zeros()), cfg)
            .run()?;
    let outcome = outcome_of(&traj, spec, t_fault)?;
    Ok((traj, outcome))
}

fn outcome_of(traj: &Trajectory, spec: &CampaignSpec, t_fault: f64) -> Result<RunOutcome> {
    let col = |name: &str| {
        traj.column(name).ok_or_else(|| MarineError::numerical("campaign.outcome", format!("missing channel {name}")))
    };
    let (t, n, e, psi) = (col("t")?, col("north")?, col("east")?, col("psi")?);
    let last = |name: &str| -> Result<f64> { Ok(*col(&format!("ctrl_{name}"))?.last().unwrap_or(&f64::NAN)) };
    let t_after = if t_fault.is_finite() { t_fault } else { spec.t_arm };
    let (mut before, mut pos, mut hdg) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..t.len() {
        let d = n[k].hypot(e[k]);
        if t[k] >= spec.t_arm && t[k] < t_after {
            before = before.max(d);
        }
        if t[k] >= t_after {
            pos = pos.max(d);
            hdg = hdg.max(ssa(psi[k]).abs());
        }
    }
    let detected = last("detected")? > 0.5;
    let t_detect = last("t_detect")?;
    Ok(RunOutcome {
        t_fault: if t_fault.is_finite() { t_fault } else { f64::NAN },
        detected,
        detection_delay: if detected { t_detect - t_fault } else { f64::NAN },
        isolated: last("isolated")? as i64,
        table_isolated: last("table_isolated")? as i64,
        table_isolated_by_reading: [last("table_isolated_sign")? as i64, last("table_isolated_normalised")? as i64],
        table_alm: [last("table_alm_sign")? as i64, last("table_alm_normalised")? as i64],
        false_alarms: last("false_alarms")? as u32,
        stall_estimate: last("stall_estimate")?,
        reconfigured: last("reconfigured")? > 0.5,
        max_pos_before: before,
        max_pos: pos,
        max_psi: hdg,
    })
}

/// Lags of the Bartlett-window long-run variance estimate (samples).
pub const LONG_RUN_LAGS: usize = 2;

/// Long-run standard deviation `sqrt(g_0 + 2 sum_{k=1..L} (1 - k/(L+1)) g_k)` (Bartlett window) of
/// the records `runs` around `mu0`, autocovariances `g_k` averaged over the records.
pub fn long_run_std(runs: &[Vec<f64>], mu0: f64, lags: usize) -> f64 {
    let mut g = vec![0.0; lags + 1];
    let mut n = vec![0usize; lags + 1];
    for x in runs {
        for k in 0..=lags.min(x.len().saturating_sub(1)) {
            for i in k..x.len() {
                g[k] += (x[i] - mu0) * (x[i - k] - mu0);
            }
            n[k] += x.len() - k;
        }
    }
    let gk = |k: usize| if n[k] > 0 { g[k] / n[k] as f64 } else { 0.0 };
    let mut v = gk(0);
    for k in 1..=lags {
        v += 2.0 * (1.0 - k as f64 / (lags as f64 + 1.0)) * gk(k);
    }
    v.max(0.0).sqrt()
}

/// Threshold h of the one-sided CUSUM of eq (4.62) with factor `nu / sigma^2` (sigma = marginal
/// std) whose ARL0 is `arl0` when the residual is correlated with long-run std `sigma_lr`:
/// the increments `(nu/sigma^2)(r - mu0 - nu/2)` then behave, by the diffusion approximation,
/// like i.i.d. increments of mean `-nu^2/(2 sigma^2)` and std `nu sigma_lr / sigma^2`, so Siegmund's
/// ARL is evaluated at drift `-nu/(2 sigma_lr)` and normalised threshold `h sigma^2 / (nu sigma_lr)`.
/// Equals [`threshold_for_arl`] when `sigma_lr = sigma`.
pub fn threshold_long_run(arl0: f64, sigma: f64, sigma_lr: f64, nu: f64) -> Result<f64> {
    check::positive("cusum.sigma", sigma)?;
    check::positive("cusum.sigma_lr", sigma_lr)?;
    check::positive("cusum.nu", nu)?;
    // same ARL as an i.i.d. CUSUM with noise sigma_lr and its own factor nu / sigma_lr^2:
    let h_iid = threshold_for_arl(arl0, sigma_lr, nu)?;
    Ok(h_iid * sigma_lr * sigma_lr / (sigma * sigma))
}

/// Placeholder chain configuration (thresholds so high that no alarm fires) for calibration.
fn calibration_config(spec: &CampaignSpec) -> FdiChainConfig {
    FdiChainConfig {
        a: spec.parity_pole,
        h: spec.control_dt,
        window: spec.window,
        leu_reading: spec.leu_reading,
        ..FdiChainConfig::default()
    }
}

/// CUSUM design from `spec.n_calibration` fault-free calibration runs (module documentation):
/// mu0 and sigma of r_psa_1..3 and r_Lue,3 after arming, `nu = change_sigmas sigma`, thresholds from
/// Siegmund's ARL for the design false-alarm rate.
pub fn design_fdi(spec: &CampaignSpec, threads: usize) -> Result<FdiChainConfig> {
    design_fdi_on(&Plant::supply()?, spec, threads)
}

/// [`design_fdi`] from calibration runs of `plant`.
pub fn design_fdi_on(plant: &Plant, spec: &CampaignSpec, threads: usize) -> Result<FdiChainConfig> {
    spec.validate()?;
    let pool = crate::parallel::pool(threads)?;
    let base = calibration_config(spec);
    let case = FaultCase { thruster: None, stall: None };
    let runs: Vec<Result<Trajectory>> = pool.install(|| {
        (0..spec.n_calibration as u64)
            .into_par_iter()
            .map(|j| {
                simulate_run_on(plant, spec, &base, &case, run_seed(spec.master_seed ^ 0xCA1B, j), false).map(|r| r.0)
            })
            .collect()
    });
    // samples per residual and run (runs kept apart for the autocovariances)
    let mut samples: [Vec<Vec<f64>>; 4] = Default::default();
    for r in runs {
        let traj = r?;
        let t = traj.column("t").unwrap_or_default();
        for (j, name) in ["ctrl_r_psa_x", "ctrl_r_psa_y", "ctrl_r_psa_n", "ctrl_r_lue_r"].iter().enumerate() {
            let c = traj.column(name).unwrap_or_default();
            samples[j].push(c.iter().zip(&t).filter(|(_, tk)| **tk > spec.t_arm).map(|(x, _)| *x).collect());
        }
    }
    // two-sided ARL0 per parity CUSUM (samples): 3 detectors share the design rate
    let arl_two = 3.0 / spec.false_alarms_per_hour * 3600.0 / spec.control_dt;
    let mut params = [CusumParams { mu0: 0.0, sigma: 1.0, nu: 1.0, h: 1.0 }; 4];
    for j in 0..4 {
        let all: Vec<f64> = samples[j].concat();
        let (mu0, sigma) = estimate_noise(&all)?;
        let sigma_lr = long_run_std(&samples[j], mu0, LONG_RUN_LAGS).max(1e-3 * sigma);
        let nu = spec.change_sigmas * sigma;
        let h = threshold_long_run(2.0 * arl_two, sigma, sigma_lr, nu)?;
        params[j] = CusumParams { mu0, sigma, nu, h };
    }
    // directional isolation on noise-normalised residuals: yaw scale = sigma_N / sqrt(sigma_X sigma_Y)
    let yaw_scale_m = params[2].sigma / (params[0].sigma * params[1].sigma).sqrt();
    Ok(FdiChainConfig { psa: [params[0], params[1], params[2]], leu: params[3], yaw_scale_m, ..base })
}

/// The run list of a campaign: for each thruster, loss then each stall level, `n_seeds` runs each;
/// then `n_fault_free` fault-free runs. Returns `(case, kind code)` per run.
pub fn campaign_cases(spec: &CampaignSpec) -> Vec<(FaultCase, u8)> {
    campaign_cases_with(spec, stall_value)
}

fn campaign_cases_with(spec: &CampaignSpec, stall: impl Fn(usize, f64) -> f64) -> Vec<(FaultCase, u8)> {
    let mut out = Vec::new();
    for &i in &spec.thrusters {
        for _ in 0..spec.n_seeds {
            out.push((FaultCase { thruster: Some(i), stall: None }, 1));
        }
        for &f in &spec.stall_fractions {
            for _ in 0..spec.n_seeds {
                out.push((FaultCase { thruster: Some(i), stall: Some(stall(i, f)) }, 2));
            }
        }
    }
    for _ in 0..spec.n_fault_free {
        out.push((FaultCase { thruster: None, stall: None }, 0));
    }
    out
}

/// Runs the whole campaign on `threads` threads (design by [`design_fdi`] first); bit-identical
/// for any `threads`.
pub fn run_campaign(spec: &CampaignSpec, threads: usize) -> Result<CampaignResult> {
    let design = design_fdi(spec, threads)?;
    let table = run_campaign_with(spec, &design, threads)?;
    Ok(CampaignResult { table, design })
}

/// Runs the campaign with a given chain configuration.
pub fn run_campaign_with(spec: &CampaignSpec, design: &FdiChainConfig, threads: usize) -> Result<CampaignTable> {
    run_campaign_on(&Plant::supply()?, spec, design, threads)
}

/// [`run_campaign_with`] on the vessel and thrusters of `plant` (stall levels of its ratings).
pub fn run_campaign_on(
    plant: &Plant,
    spec: &CampaignSpec,
    design: &FdiChainConfig,
    threads: usize,
) -> Result<CampaignTable> {
    spec.validate()?;
    let cases = campaign_cases_with(spec, |i, f| plant.stall_value(i, f));
    // jobs: (run index, reconfigure)
    let jobs: Vec<(usize, bool)> = cases
        .iter()
        .enumerate()
        .flat_map(|(i, (c, _))| if c.thruster.is_some() { vec![(i, true), (i, false)] } else { vec![(i, true)] })
        .collect();
    let pool = crate::parallel::pool(threads)?;
    let results: Vec<Result<RunOutcome>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(i, rec)| {
                simulate_run_on(plant, spec, design, &cases[i].0, run_seed(spec.master_seed, i as u64), rec)
                    .map(|r| r.1)
            })
            .collect()
    });
    let mut with = vec![None; cases.len()];
    let mut without = vec![None; cases.len()];
    for (&(i, rec), r) in jobs.iter().zip(results) {
        let o = r?;
        if rec {
            with[i] = Some(o);
        } else {
            without[i] = Some(o);
        }
    }
    let mut t = CampaignTable::default();
    for (i, (case, kind)) in cases.iter().enumerate() {
        let w = with[i].ok_or_else(|| MarineError::numerical("campaign", format!("run {i} missing")))?;
        let wo = without[i].unwrap_or(w);
        t.run.push(i as u64);
        t.seed.push(run_seed(spec.master_seed, i as u64));
        t.thruster.push(case.thruster.map_or(-1, |x| x as i64));
        t.kind.push(*kind);
        t.stall_value.push(case.stall.unwrap_or(f64::NAN));
        t.t_fault.push(w.t_fault);
        t.detected.push(w.detected);
        t.detection_delay.push(w.detection_delay);
        t.isolated.push(w.isolated);
        // Table 4.4 on its own full window: the c0-kept run (the reconfigured run switches to c_i
        // at the early directional decision, which removes the fault signal from the residuals)
        t.table_isolated.push(wo.table_isolated);
        t.table_isolated_sign.push(wo.table_isolated_by_reading[0]);
        t.table_isolated_normalised.push(wo.table_isolated_by_reading[1]);
        t.table_alm_sign.push(wo.table_alm[0]);
        t.table_alm_normalised.push(wo.table_alm[1]);
        t.false_alarms.push(w.false_alarms);
        t.stall_estimate.push(w.stall_estimate);
        t.max_pos_before.push(w.max_pos_before);
        t.max_pos_reconf.push(w.max_pos);
        t.max_psi_reconf.push(w.max_psi);
        t.max_pos_noreconf.push(wo.max_pos);
        t.max_psi_noreconf.push(wo.max_psi);
        t.monitored.push(if case.thruster.is_some() { w.t_fault - spec.t_arm } else { spec.duration - spec.t_arm });
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::Reconfigurator;
    use crate::fdi::config::supply_six_thrusters;

    #[test]
    fn every_law_of_the_bank_meets_the_moderate_sea_within_limits() {
        // required thrust = -(mean bias + current drag D v_c) at psi = 0 (body = NED)
        let v = Vessel3::supply().unwrap();
        let sea = SeaState::moderate();
        let vc = Vector3::new(
            sea.current_speed * sea.current_direction.cos(),
            sea.current_speed * sea.current_direction.sin(),
            0.0,
        );
        let tau = -(Vector3::from_column_slice(&sea.bias_mean) + v.linearised_damping() * vc);
        let cfg = supply_six_thrusters();
        let r = Reconfigurator::new(cfg.clone(), 76.2).unwrap();
        let a0 = r.allocate(&tau, None).unwrap();
        assert!(a0.exact);
        for i in 0..N_THR {
            assert!(a0.u[i].abs() >= 24e3, "thruster {i} lightly loaded: {}", a0.u[i]);
        }
        let spec = CampaignSpec::default();
        for i in 0..N_THR {
            let mut kinds = vec![LawFault::Loss];
            kinds.extend(spec.stall_fractions.iter().map(|&f| LawFault::Stall(stall_value(i, f))));
            for kind in kinds {
                let a = r.allocate(&tau, Some(ThrusterFault { index: i, kind })).unwrap();
                assert!(a.exact, "c_{} {kind:?} saturates: {:?}", i + 1, a.u);
                // margin: 20 % of each rating left for the dynamics
                for j in (0..N_THR).filter(|&j| j != i) {
                    assert!(
                        a.u[j] <= 0.8 * SUPPLY_U_MAX[j] && a.u[j] >= 0.8 * SUPPLY_U_MIN[j],
                        "c_{} {kind:?}: u{j} = {}",
                        i + 1,
                        a.u[j]
                    );
                }
            }
        }
    }

    #[test]
    fn bad_specs_name_the_field() {
        let s = CampaignSpec { thrusters: vec![0, 6], ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.thrusters[1]"));
        let s = CampaignSpec { duration: -1.0, ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.duration"));
        let s = CampaignSpec { stall_fractions: vec![1.5], ..Default::default() };
        assert!(s.validate().unwrap_err().to_string().contains("campaign.stall_fractions[0]"));
        let c = FaultCase { thruster: Some(2), stall: Some(2e5) };
        assert!(c.validate().unwrap_err().to_string().contains("fault.stall"));
        assert!(FaultCase { thruster: Some(9), stall: None }.validate().is_err());
    }

    #[test]
    fn bad_sea_and_ekf_values_name_the_field_the_value_and_the_expectation() {
        let mut s = CampaignSpec::default();
        s.sea.w0 = -0.8;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with("campaign.sea.w0: expected") && e.contains("-0.8"), "{e}");
        let mut s = CampaignSpec::default();
        s.sea.bias_std[2] = f64::NAN;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.sea.bias_std[2]"));
        let mut s = CampaignSpec::default();
        s.ekf.r_pos = 0.0;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.ekf.r_pos"));
        let mut s = CampaignSpec::default();
        s.ekf.p0_bias_std[0] = -1.0;
        assert!(s.validate().unwrap_err().to_string().starts_with("campaign.ekf.p0_bias_std[0]"));
    }

    #[test]
    fn fault_times_are_seeded_and_in_the_window() {
        let spec = CampaignSpec::default();
        for i in 0..50 {
            let t = fault_time(&spec, run_seed(1, i));
            assert!((spec.t_fault_min..=spec.t_fault_max).contains(&t), "{t}");
            assert!(((t / spec.dt) - (t / spec.dt).round()).abs() < 1e-9);
            assert_eq!(t, fault_time(&spec, run_seed(1, i)));
        }
        assert_ne!(fault_time(&spec, 1), fault_time(&spec, 2));
    }

    #[test]
    fn checked_stall_values_refuse_a_bad_thruster_or_fraction() {
        // Table 4.1: main propellers [-250, 400] kN, tunnels +-150 kN
        assert_eq!(checked_stall_value(0, -0.25).unwrap(), -62.5e3);
        assert_eq!(checked_stall_value(2, 0.5).unwrap(), 75e3);
        assert!(checked_stall_value(6, 0.5).unwrap_err().to_string().starts_with("fault.thruster:"));
        assert!(checked_stall_value(0, 1.5).unwrap_err().to_string().starts_with("fault.fraction:"));
        assert!(checked_stall_value(0, f64::NAN).unwrap_err().to_string().starts_with("fault.fraction:"));
    }

    #[test]
    fn long_run_std_of_white_noise_is_its_std_and_the_threshold_reduces_to_siegmund() {
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let x: Vec<f64> = (0..200_000)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                2.0 * z
            })
            .collect();
        let s = long_run_std(std::slice::from_ref(&x), 0.0, LONG_RUN_LAGS);
        assert!((s / 2.0 - 1.0).abs() < 0.01, "{s}");
        // MA(1) x_k = e_k - e_{k-1}: g0 = 2, g1 = -1 -> Bartlett(L=2): 2 + 2 (2/3)(-1) = 2/3
        let d: Vec<f64> = x.windows(2).map(|w| (w[1] - w[0]) / 2.0).collect();
        let s = long_run_std(&[d], 0.0, 2);
        assert!((s * s / (2.0 / 3.0) - 1.0).abs() < 0.02, "{}", s * s);
        let h0 = threshold_for_arl(5e3, 0.7, 2.8).unwrap();
        assert!((threshold_long_run(5e3, 0.7, 0.7, 2.8).unwrap() - h0).abs() < 1e-12 * h0);
        // a smaller long-run sigma needs a lower threshold for the same ARL0
        assert!(threshold_long_run(5e3, 0.7, 0.5, 2.8).unwrap() < h0);
    }

    #[test]
    fn reduced_campaign_detects_isolates_and_is_thread_invariant() {
        let spec = CampaignSpec {
            thrusters: vec![1, 4],
            stall_fractions: vec![0.35],
            n_seeds: 1,
            n_fault_free: 1,
            n_calibration: 2,
            ..CampaignSpec::default()
        };
        let a = run_campaign(&spec, 1).unwrap();
        let b = run_campaign(&spec, 2).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(a.table.run, b.table.run);
        assert_eq!(bits(&a.table.max_pos_reconf), bits(&b.table.max_pos_reconf));
        assert_eq!(bits(&a.table.max_pos_noreconf), bits(&b.table.max_pos_noreconf));
        assert_eq!(bits(&a.table.detection_delay), bits(&b.table.detection_delay));
        assert_eq!(a.table.isolated, b.table.isolated);
        let t = &a.table;
        assert_eq!(t.run.len(), 2 * 2 + 1);
        for k in 0..t.run.len() {
            if t.thruster[k] >= 0 {
                assert!(t.detected[k], "run {k}");
                assert_eq!(t.isolated[k], t.thruster[k], "run {k}");
                assert!(t.detection_delay[k] >= 0.0 && t.detection_delay[k] < 60.0);
                assert!(t.max_pos_reconf[k] < 10.0, "run {k}: {}", t.max_pos_reconf[k]);
            } else {
                assert!(!t.detected[k]);
                assert!(t.t_fault[k].is_nan());
            }
        }
    }
}
