//! The campaign's specification: the law, the sea state, the EKF and loop tuning, the fault cases.

use nalgebra::Vector3;

use crate::error::{MarineError, Result, check};
use crate::fdi::config::{N_THR, SUPPLY_U_MAX, SUPPLY_U_MIN};
use crate::fdi::isolation::LeuReading;
use crate::sim::{BasicEnvironmentSpec, WfDof};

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

    pub(super) fn environment(&self) -> Result<BasicEnvironmentSpec> {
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

/// Tuning of the campaign's wave-filtering EKF (file section `[ekf]`; [`ekf_spec`](super::ekf_spec)). Its WF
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
        // t_arm <= t_fault_min <= t_fault_max <= duration; each error names the bounds it was held to
        let ordered = |field: &str, x: f64, lo_name: &str, lo: f64| {
            if x.is_finite() && x >= lo && x <= self.duration {
                Ok(())
            } else {
                Err(MarineError::config(
                    field,
                    x,
                    format!("a time in [{lo_name} = {lo}, duration = {}] s", self.duration),
                ))
            }
        };
        ordered("campaign.t_arm", self.t_arm, "0", 0.0)?;
        ordered("campaign.t_fault_min", self.t_fault_min, "t_arm", self.t_arm)?;
        ordered("campaign.t_fault_max", self.t_fault_max, "t_fault_min", self.t_fault_min)?;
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
    pub(super) fn ratio(&self) -> usize {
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
