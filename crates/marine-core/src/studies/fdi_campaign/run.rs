//! One run, the CUSUM design from fault-free calibration runs, and the campaign in parallel.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::outcome::{CampaignResult, CampaignTable, RunOutcome};
use super::spec::{CampaignSpec, FaultCase, stall_value};
use super::supervisor::{FdiSupervisor, Plant, system_spec};
use crate::actuator::{Fault, FaultKind};
use crate::dpsystem::DpSystem;
use crate::error::{MarineError, Result, check};
use crate::fdi::cusum::{estimate_noise, threshold_for_arl};
use crate::fdi::isolation::{CusumParams, FdiChainConfig};
use crate::math::ssa;
use crate::parallel::run_seed;
use crate::sensor::SensorSpec;
use crate::sim::{BasicEnvironment, SensorSuiteSpec, Setpoints, SimConfig, Simulation, Trajectory};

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
/// prefixed `ctrl_`, see [`FTC_LOG`](super::FTC_LOG)) and its outcome.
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
    crate::parallel::progress_expect(spec.n_calibration);
    let runs: Vec<Result<Trajectory>> = pool.install(|| {
        (0..spec.n_calibration as u64)
            .into_par_iter()
            .map(|j| {
                let _job = crate::parallel::job("FDI calibration")?;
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
    crate::parallel::progress_expect(jobs.len());
    let results: Vec<Result<RunOutcome>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(i, rec)| {
                let _job = crate::parallel::job("FDI campaign")?;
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
