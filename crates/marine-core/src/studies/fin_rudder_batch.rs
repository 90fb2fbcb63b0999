//! Batch of independent fin/rudder runs for Monte Carlo sweeps (scenario kind `fin_rudder`).
//!
//! Each run has its own [`StudyConfig`] (one sea state, one encounter angle), controller and
//! disturbance seed. A run is the controlled simulation plus the uncontrolled reference with the
//! same seed (same disturbance realisation, eq 3.86); for the open-loop controller the reference
//! is the run itself (RSR = 0). The simulations of the batch are jobs on an explicit rayon
//! `ThreadPool`; every job is a pure function of its run and results are collected in run order,
//! so the output is bit-identical for any thread count.

use rayon::prelude::*;

use super::fin_rudder::{NavalStudy, StudyConfig};
use super::fin_rudder_case::{CaseRun, rsr};
use crate::error::{MarineError, Result};

/// Controller index of the open-loop run in [`NavalStudy::run`].
pub const OPEN_LAW: usize = 3;

/// One run of a batch.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchRun {
    /// Configuration with exactly one sea state and one encounter angle; its
    /// `timeline.record_every` sets the decimation of the recorded controlled run (0 = none).
    pub config: StudyConfig,
    /// Controller (0 MIMO sliding mode, 1 rudder PID, 2 fin PD, 3 open loop).
    pub law: usize,
    /// Disturbance seed.
    pub seed: u64,
}

/// Metrics of one run (SI, rad); RMS over `[t_on, duration]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchMetrics {
    /// RSR of roll (eq 3.86), %.
    pub rsr_phi: f64,
    /// RSR of roll rate, %.
    pub rsr_p: f64,
    /// Controlled roll RMS, rad.
    pub rms_phi: f64,
    /// Uncontrolled roll RMS (same seed), rad.
    pub rms_phi_open: f64,
    /// Controlled roll-rate RMS, rad/s.
    pub rms_p: f64,
    /// Uncontrolled roll-rate RMS, rad/s.
    pub rms_p_open: f64,
    /// Peak |rudder angle|, rad.
    pub max_rudder_angle: f64,
    /// Peak |rudder rate|, rad/s.
    pub max_rudder_rate: f64,
    /// Peak |fin force| `N_fins`, N.
    pub max_fin_force: f64,
    /// Peak |fin force rate|, N/s.
    pub max_fin_force_rate: f64,
    /// RAO-model roll RMS the disturbance is tuned to, rad.
    pub target_rms_phi: f64,
    /// Encounter frequency of the spectral peak, rad/s.
    pub omega_e: f64,
}

/// Output of one run: metrics and, if recording was asked, the controlled run's channels.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOutput {
    /// Metrics.
    pub metrics: BatchMetrics,
    /// Recorded controlled run (`None` if `record_every == 0`).
    pub series: Option<CaseRun>,
}

fn check_run(i: usize, r: &BatchRun) -> Result<()> {
    if r.config.seas.len() != 1 || r.config.chis.len() != 1 {
        return Err(MarineError::config(
            format!("runs[{i}].config"),
            format!("{} seas x {} angles", r.config.seas.len(), r.config.chis.len()),
            "exactly one sea state and one encounter angle",
        ));
    }
    if r.law > OPEN_LAW {
        return Err(MarineError::config(format!("runs[{i}].law"), r.law, "0..=3"));
    }
    Ok(())
}

/// Runs the batch on a pool of `threads` threads; outputs in run order.
pub fn run_batch(runs: &[BatchRun], threads: usize) -> Result<Vec<BatchOutput>> {
    for (i, r) in runs.iter().enumerate() {
        check_run(i, r)?;
    }
    let pool = crate::parallel::pool(threads)?;
    pool.install(|| {
        let studies: Vec<NavalStudy> =
            runs.par_iter().map(|r| NavalStudy::new(r.config.clone())).collect::<Result<_>>()?;
        // jobs: (run, true = controlled / recorded, false = uncontrolled reference)
        let jobs: Vec<(usize, bool)> = runs
            .iter()
            .enumerate()
            .flat_map(|(i, r)| {
                let mut v = vec![(i, true)];
                if r.law != OPEN_LAW {
                    v.push((i, false));
                }
                v
            })
            .collect();
        crate::parallel::progress_expect(jobs.len());
        let sims: Vec<Result<CaseRun>> = jobs
            .par_iter()
            .map(|&(i, controlled)| {
                let _job = crate::parallel::job("fin/rudder batch")?;
                if controlled {
                    studies[i].run(0, runs[i].law, runs[i].seed)
                } else {
                    let mut st = studies[i].clone();
                    st.config.timeline.record_every = 0;
                    st.run(0, OPEN_LAW, runs[i].seed)
                }
            })
            .collect();
        let mut sims = sims.into_iter();
        let mut out = Vec::with_capacity(runs.len());
        for (i, r) in runs.iter().enumerate() {
            let c = sims.next().ok_or_else(|| MarineError::numerical("rolldamp.run_batch", "missing run"))??;
            let (phi_u, p_u) = if r.law == OPEN_LAW {
                (c.rms_phi, c.rms_p)
            } else {
                let u = sims.next().ok_or_else(|| MarineError::numerical("rolldamp.run_batch", "missing run"))??;
                (u.rms_phi, u.rms_p)
            };
            let s = &studies[i].setups[0];
            let metrics = BatchMetrics {
                rsr_phi: rsr(c.rms_phi, phi_u),
                rsr_p: rsr(c.rms_p, p_u),
                rms_phi: c.rms_phi,
                rms_phi_open: phi_u,
                rms_p: c.rms_p,
                rms_p_open: p_u,
                max_rudder_angle: c.peak_u[0],
                max_rudder_rate: c.peak_rate[0],
                max_fin_force: c.peak_u[1],
                max_fin_force_rate: c.peak_rate[1],
                target_rms_phi: s.target_phi,
                omega_e: s.omega_e,
            };
            let series = (r.config.timeline.record_every > 0).then_some(c);
            out.push(BatchOutput { metrics, series });
        }
        Ok(out)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn short(hs: f64, chi_deg: f64, law: usize, seed: u64) -> BatchRun {
        let mut c = StudyConfig::thesis();
        c.seas = vec![(hs, 7.5)];
        c.chis = vec![chi_deg.to_radians()];
        c.timeline.duration = 40.0;
        c.timeline.t_on = 10.0;
        c.timeline.t_step = 25.0;
        c.timeline.record_every = 0;
        BatchRun { config: c, law, seed }
    }

    #[test]
    fn batch_equals_single_runs_and_is_thread_count_independent() {
        let runs = vec![short(2.5, 45.0, 0, 1), short(0.3, 90.0, 3, 2), short(2.5, 135.0, 2, 3)];
        let a = run_batch(&runs, 1).unwrap();
        let b = run_batch(&runs, 2).unwrap();
        assert_eq!(a, b);
        // independent: the same runs done one by one through NavalStudy::run
        for (r, o) in runs.iter().zip(&a) {
            let st = NavalStudy::new(r.config.clone()).unwrap();
            let c = st.run(0, r.law, r.seed).unwrap();
            let u = st.run(0, OPEN_LAW, r.seed).unwrap();
            assert_eq!(o.metrics.rms_phi.to_bits(), c.rms_phi.to_bits());
            assert_eq!(o.metrics.rsr_phi.to_bits(), (100.0 * (1.0 - c.rms_phi / u.rms_phi)).to_bits());
        }
        assert_eq!(a[1].metrics.rsr_phi, 0.0);
    }

    #[test]
    fn bad_runs_are_config_errors() {
        let mut r = short(2.5, 45.0, 0, 1);
        r.config.chis.push(0.1);
        assert!(matches!(run_batch(&[r], 1), Err(MarineError::Config { .. })));
        assert!(matches!(run_batch(&[short(2.5, 45.0, 4, 1)], 1), Err(MarineError::Config { .. })));
        assert!(matches!(run_batch(&[], 0), Err(MarineError::Config { .. })));
    }
}
