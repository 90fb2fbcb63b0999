//! The FDI chain as a supervisor of the DP system, the reconfiguration bank, the plant and the DP-system spec of a run.

use nalgebra::{SMatrix, Vector3};

use super::spec::{CampaignLaw, CampaignSpec, EkfTuning, FaultCase, LoopTuning, SeaState};
use crate::actuator::ThrusterBank;
use crate::control::IntegralMode;
use crate::dpsystem::{
    AllocSpec, DpLog, DpSystemSpec, DtvscGains, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec, Supervision, Supervisor,
};
use crate::error::{MarineError, Result, check};
use crate::fdi::config::{N_THR, TBar, Thrust, ThrusterConfig};
use crate::fdi::isolation::{DirectionalIsolator, FdiChain, FdiChainConfig};
use crate::fdi::reconfig::{FaultKind as LawFault, ThrusterFault};
use crate::sim::{Commands, Measurements};
use crate::vessel::Vessel3;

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
/// DTVSC/PID -> [`AllocSpec::Reconfig`], assembled by [`DpSystem::build`](crate::dpsystem::DpSystem::build)): it watches the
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
    pub(super) vessel: Vessel3,
    pub(super) bank: ThrusterBank,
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
