//! Batch of independent closed-loop DP simulations for Monte Carlo sweeps (scenario kind `dp`).
//!
//! Every job is a complete [`Simulation`] with its DP system ([`DpSystemSpec`], the built-in
//! body-frame PID of [`DpSystemSpec::station_keeping`] for the scenario kind `dp`) and its own
//! seed; a job is reduced to [`DpRunMetrics`] (the trajectory is dropped unless the job asks to
//! keep it), so the memory of a batch is bounded by the threads in flight, not by the sweep.
//! The jobs run on an explicit rayon `ThreadPool` and results are collected in job order; each
//! job is a pure function of its inputs, so the output is bit-identical for any thread count.

use rayon::prelude::*;

use crate::actuator::ThrusterBank;
use crate::dpsystem::{DpSystem, DpSystemSpec};
use crate::error::{MarineError, Result, check};
use crate::math::ssa;
use crate::metrics::{ise, max_excursion, rms};
use crate::sim::{
    BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation, Trajectory,
};
use crate::vessel::Vessel3;

/// Stream of the built-in environment's random draws (the sensors use streams 1-3).
pub const ENVIRONMENT_STREAM: u64 = 10;

/// One DP run of a batch.
#[derive(Debug, Clone)]
pub struct DpJob {
    /// Vessel model.
    pub vessel: Vessel3,
    /// Thruster bank, faults included.
    pub thrusters: ThrusterBank,
    /// Sensors.
    pub sensors: SensorSuiteSpec,
    /// Built-in environment (current, bias, wave-frequency motion, wind).
    pub environment: BasicEnvironmentSpec,
    /// The DP system (its sample time is `config.control_dt`).
    pub system: DpSystemSpec,
    /// Set-points.
    pub setpoints: Setpoints,
    /// Time grid, seed, initial state.
    pub config: SimConfig,
    /// Start of the metric window, s (the transient before it is ignored).
    pub t0: f64,
    /// Keep the recorded trajectory in the output.
    pub record: bool,
}

impl DpJob {
    /// Metric window start of a job given without one: the start of the run, s.
    pub const WHOLE_RUN: f64 = 0.0;
}

/// Summary metrics of one DP run over the window `[t0, duration]` (SI, rad).
///
/// Errors are `eta_ref - eta` of the low-frequency pose (heading wrapped to `(-pi, pi]`); ISE is
/// `1/(t_f - t_0) int e^2 dt` (trapezoidal, thesis Ch. 5) on the recorded rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DpRunMetrics {
    /// ISE of north, m^2.
    pub ise_north: f64,
    /// ISE of east, m^2.
    pub ise_east: f64,
    /// ISE of heading, rad^2.
    pub ise_psi: f64,
    /// RMS north error, m.
    pub rms_north: f64,
    /// RMS east error, m.
    pub rms_east: f64,
    /// RMS heading error, rad.
    pub rms_psi: f64,
    /// Largest horizontal distance to the set-point, m.
    pub max_excursion: f64,
    /// Largest |heading error|, rad.
    pub max_heading_error: f64,
    /// RMS over thrusters and rows of the delivered thrust, N.
    pub rms_thrust: f64,
    /// Largest |delivered thrust| / rating over thrusters and rows (1 = at a limit).
    pub max_thrust_ratio: f64,
}

/// Names of the fields of [`DpRunMetrics`], in order.
pub const DP_METRIC_NAMES: [&str; 10] = [
    "ise_north",
    "ise_east",
    "ise_psi",
    "rms_north",
    "rms_east",
    "rms_psi",
    "max_excursion",
    "max_heading_error",
    "rms_thrust",
    "max_thrust_ratio",
];

impl DpRunMetrics {
    /// The metrics as an array in the order of [`DP_METRIC_NAMES`].
    pub fn to_array(&self) -> [f64; 10] {
        [
            self.ise_north,
            self.ise_east,
            self.ise_psi,
            self.rms_north,
            self.rms_east,
            self.rms_psi,
            self.max_excursion,
            self.max_heading_error,
            self.rms_thrust,
            self.max_thrust_ratio,
        ]
    }
}

/// Output of one job.
#[derive(Debug, Clone)]
pub struct DpBatchOutput {
    /// Metrics over the window.
    pub metrics: DpRunMetrics,
    /// The recorded trajectory if the job asked for it.
    pub trajectory: Option<Trajectory>,
}

fn column(t: &Trajectory, name: &str) -> Result<Vec<f64>> {
    t.column(name).ok_or_else(|| MarineError::numerical("sim.dp_metrics", format!("no channel {name:?}")))
}

/// Metrics of a recorded DP run over `[t0, end]`. `ratings[i]` is the largest |thrust| of
/// thruster `i` (N), used for `max_thrust_ratio`. Errors if fewer than two rows are in the window.
pub fn dp_metrics(traj: &Trajectory, t0: f64, ratings: &[f64]) -> Result<DpRunMetrics> {
    check::finite("t0", t0)?;
    let t = column(traj, "t")?;
    let first = t.partition_point(|&s| s < t0);
    if t.len() - first < 2 {
        return Err(MarineError::config(
            "t0",
            t0,
            format!("a window start leaving at least 2 recorded rows (last row at {} s)", t.last().unwrap_or(&0.0)),
        ));
    }
    let win = |name: &str| -> Result<Vec<f64>> { Ok(column(traj, name)?[first..].to_vec()) };
    let ts = &t[first..];
    let (n, e, psi) = (win("north")?, win("east")?, win("psi")?);
    let (n_r, e_r, psi_r) = (win("north_ref")?, win("east_ref")?, win("psi_ref")?);
    let en: Vec<f64> = n_r.iter().zip(&n).map(|(a, b)| a - b).collect();
    let ee: Vec<f64> = e_r.iter().zip(&e).map(|(a, b)| a - b).collect();
    let ep: Vec<f64> = psi_r.iter().zip(&psi).map(|(a, b)| ssa(a - b)).collect();
    let (mut sq, mut count, mut ratio) = (0.0, 0usize, 0.0_f64);
    let mut names = traj.names.iter().filter(|c| c.starts_with("f_") && !c.starts_with("f_cmd_"));
    for (i, &rating) in ratings.iter().enumerate() {
        let name = names
            .next()
            .ok_or_else(|| MarineError::numerical("sim.dp_metrics", format!("no thrust channel for thruster {i}")))?;
        for f in win(name)? {
            sq += f * f;
            count += 1;
            if rating > 0.0 {
                ratio = ratio.max(f.abs() / rating);
            }
        }
    }
    Ok(DpRunMetrics {
        ise_north: ise(ts, &en)?,
        ise_east: ise(ts, &ee)?,
        ise_psi: ise(ts, &ep)?,
        rms_north: rms(&en)?,
        rms_east: rms(&ee)?,
        rms_psi: rms(&ep)?,
        max_excursion: max_excursion(&n, &e, &n_r, &e_r)?,
        max_heading_error: ep.iter().fold(0.0, |m: f64, v| m.max(v.abs())),
        rms_thrust: if count > 0 { (sq / count as f64).sqrt() } else { 0.0 },
        max_thrust_ratio: ratio,
    })
}

/// Runs one job: builds the environment and the PID, simulates, reduces.
pub fn run_dp_job(job: &DpJob) -> Result<DpBatchOutput> {
    job.config.grid()?;
    let env = BasicEnvironment::new(job.environment.clone(), job.config.dt, job.config.seed, ENVIRONMENT_STREAM)?;
    let ctrl = DpSystem::build(&job.system, &job.vessel, job.thrusters.specs())?;
    let ratings: Vec<f64> = job.thrusters.specs().iter().map(|s| s.f_min.abs().max(s.f_max.abs())).collect();
    let sim = Simulation::new(
        job.vessel.clone(),
        job.thrusters.clone(),
        job.sensors.clone(),
        Box::new(env),
        Box::new(ctrl),
        job.setpoints.clone(),
        job.config.clone(),
    );
    let traj = sim.run()?;
    let metrics = dp_metrics(&traj, job.t0, &ratings)?;
    Ok(DpBatchOutput { metrics, trajectory: job.record.then_some(traj) })
}

/// Runs the jobs on a pool of `threads` threads; outputs in job order. The first failing job's
/// error is returned with its index in the message.
pub fn run_dp_batch(jobs: &[DpJob], threads: usize) -> Result<Vec<DpBatchOutput>> {
    let pool = crate::parallel::pool(threads)?;
    crate::parallel::progress_expect(jobs.len());
    let results: Vec<Result<DpBatchOutput>> = pool.install(|| {
        jobs.par_iter()
            .map(|j| {
                let _job = crate::parallel::job("DP batch")?;
                run_dp_job(j)
            })
            .collect()
    });
    results.into_iter().enumerate().map(|(i, r)| r.map_err(|e| e.context(&format!("run {i} of the batch")))).collect()
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::sim::WfDof;

    fn job(seed: u64) -> DpJob {
        let vessel = Vessel3::supply().unwrap();
        let thrusters = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let gains = crate::control::PidGains::from_bandwidth(vessel.M(), vessel.D(), &Vector3::repeat(0.08), 0.9);
        let system = DpSystemSpec::station_keeping(
            crate::dpsystem::PidGainSpec::Gains(gains),
            Vector3::repeat(f64::INFINITY),
            crate::dpsystem::EstimatorSpec::State,
            0.5,
        );
        let environment = BasicEnvironmentSpec {
            bias_noise: Vector3::new(500.0, 500.0, 5000.0),
            wf: [WfDof { w0: 0.8, lambda: 0.1, sigma: 1.0 }; 3],
            ..BasicEnvironmentSpec::default()
        };
        DpJob {
            vessel,
            thrusters,
            sensors: SensorSuiteSpec::default(),
            environment,
            system,
            setpoints: Setpoints::new(vec![0.0, 100.0], vec![Vector3::zeros(), Vector3::new(5.0, 0.0, 0.0)]).unwrap(),
            config: SimConfig {
                dt: 0.1,
                control_dt: 0.5,
                duration: 300.0,
                decimate: 1,
                seed,
                eta0: Vector3::new(2.0, -1.0, 0.05),
                nu0: Vector3::zeros(),
            },
            t0: 50.0,
            record: seed == 1,
        }
    }

    #[test]
    fn batch_is_bit_identical_for_any_thread_count_and_equals_single_runs() {
        let jobs: Vec<DpJob> = (1..=4).map(job).collect();
        let a = run_dp_batch(&jobs, 1).unwrap();
        let b = run_dp_batch(&jobs, 3).unwrap();
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x.metrics.to_array().map(f64::to_bits), y.metrics.to_array().map(f64::to_bits), "run {i}");
            let alone = run_dp_job(&jobs[i]).unwrap();
            assert_eq!(alone.metrics, x.metrics);
        }
        assert!(a[0].trajectory.is_some() && a[1].trajectory.is_none());
        // different seeds give different realisations
        assert_ne!(a[0].metrics.ise_north, a[1].metrics.ise_north);
    }

    #[test]
    fn metrics_of_a_hand_made_trajectory() {
        // two thrusters; north error 0.1 m constant, east 0, heading error 0.2 rad; thrust 3 and 4 N
        let names: Vec<String> =
            ["t", "north", "east", "psi", "north_ref", "east_ref", "psi_ref", "f_a", "f_b", "f_cmd_a", "f_cmd_b"]
                .iter()
                .map(|s| (*s).to_owned())
                .collect();
        let mut data = Vec::new();
        for k in 0..11 {
            let t = f64::from(k);
            data.extend_from_slice(&[t, 0.9, 2.0, 0.1, 1.0, 2.0, 0.3, 3.0, -4.0, 9.0, 9.0]);
        }
        let traj = Trajectory { names, data, rows: 11 };
        let m = dp_metrics(&traj, 2.0, &[10.0, 5.0]).unwrap();
        assert!((m.ise_north - 0.01).abs() < 1e-15);
        assert!(m.ise_east.abs() < 1e-15);
        assert!((m.ise_psi - 0.04).abs() < 1e-15);
        assert!((m.max_excursion - 0.1).abs() < 1e-15);
        assert!((m.max_heading_error - 0.2).abs() < 1e-15);
        assert!((m.rms_thrust - 12.5_f64.sqrt()).abs() < 1e-15);
        assert!((m.max_thrust_ratio - 0.8).abs() < 1e-15);
        assert!(dp_metrics(&traj, 9.5, &[1.0, 1.0]).is_err());
        assert!(run_dp_batch(&[], 0).is_err());
    }
}
