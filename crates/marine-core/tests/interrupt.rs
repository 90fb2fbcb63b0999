//! `parallel::request_interrupt` stops a batch, a long run and the wave-synthesis loops with
//! `MarineError::Interrupted`, and
//! once withdrawn changes nothing: the same jobs give the same bits as before.
//!
//! The interrupt flag is one per process, so this file holds one test (cargo runs each
//! integration-test file as its own process, and the tests of one file on parallel threads).

use marine_core::actuator::ThrusterBank;
use marine_core::batch::{DpJob, run_dp_batch};
use marine_core::control::PidGains;
use marine_core::dpsystem::{DpSystemSpec, EstimatorSpec, PidGainSpec};
use marine_core::error::ErrorKind;
use marine_core::parallel::{
    INTERRUPT_CHECK_STEPS, INTERRUPT_CHECK_WORK, InterruptCheck, check_interrupt_at, clear_interrupt, request_interrupt,
};
use marine_core::sim::{BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, WfDof};
use marine_core::vessel::Vessel3;
use marine_core::waves::{JonswapNormalisation, Spectrum, SynthesisOptions, WaveField};
use nalgebra::Vector3;

fn job(seed: u64, duration: f64) -> DpJob {
    let vessel = Vessel3::supply().unwrap();
    let thrusters = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
    let gains = PidGains::from_bandwidth(vessel.M(), vessel.D(), &Vector3::repeat(0.08), 0.9);
    DpJob {
        vessel,
        thrusters,
        sensors: SensorSuiteSpec::default(),
        environment: BasicEnvironmentSpec {
            bias_noise: Vector3::new(500.0, 500.0, 5000.0),
            wf: [WfDof { w0: 0.8, lambda: 0.1, sigma: 1.0 }; 3],
            ..BasicEnvironmentSpec::default()
        },
        system: DpSystemSpec::station_keeping(
            PidGainSpec::Gains(gains),
            Vector3::repeat(f64::INFINITY),
            EstimatorSpec::State,
            0.5,
        ),
        setpoints: Setpoints::constant(Vector3::new(5.0, 0.0, 0.0)),
        config: SimConfig {
            dt: 0.1,
            control_dt: 0.5,
            duration,
            decimate: 1,
            seed,
            eta0: Vector3::new(2.0, -1.0, 0.05),
            nu0: Vector3::zeros(),
        },
        t0: 0.0,
        record: true,
    }
}

fn bits(out: &[marine_core::batch::DpBatchOutput]) -> Vec<u64> {
    out.iter()
        .flat_map(|o| {
            let t = o.trajectory.as_ref().expect("recorded");
            o.metrics.to_array().into_iter().chain(t.data.iter().copied()).map(f64::to_bits).collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn an_interrupt_stops_batches_and_runs_and_once_withdrawn_changes_nothing() {
    let jobs: Vec<DpJob> = (1..=3).map(|s| job(s, 120.0)).collect();
    let before = bits(&run_dp_batch(&jobs, 2).unwrap());

    // the check fires only at multiples of INTERRUPT_CHECK_STEPS, and only while requested
    assert!(check_interrupt_at(1, "x").is_ok() && check_interrupt_at(INTERRUPT_CHECK_STEPS, "x").is_ok());
    request_interrupt();
    assert!(check_interrupt_at(INTERRUPT_CHECK_STEPS + 1, "x").is_ok());
    let e = check_interrupt_at(2 * INTERRUPT_CHECK_STEPS, "a run").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Interrupted);

    // a batch stops before its jobs, a run (here one alone, 10 x the check interval long) at its first check
    let e = run_dp_batch(&jobs, 2).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Interrupted, "{e}");
    assert!(e.to_string().starts_with("interrupted: "), "{e}");
    let long = job(7, 10.0 * INTERRUPT_CHECK_STEPS as f64 * 0.1);
    let e = marine_core::batch::run_dp_job(&long).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Interrupted, "{e}");
    assert!(e.to_string().contains("simulation"), "{e}");

    // loops of work-proportional checks: the first iteration checks, then every `every`-th
    let mut c = InterruptCheck::per_work(INTERRUPT_CHECK_WORK / 4);
    let pattern: Vec<bool> = (0..9).map(|_| c.tick("x").is_err()).collect();
    assert_eq!(pattern, [true, false, false, false, true, false, false, false, true]);
    // a wave record and an autocorrelation stop too
    let spec = Spectrum::jonswap(3.0, 9.0, 3.3, 0.07, 0.09, JonswapNormalisation::default()).unwrap();
    let field = WaveField::new(&spec, &SynthesisOptions::default()).unwrap();
    let e = field.time_series((0.0, 0.0), (0.0, 0.0), 0.0, 0.1, 100, false, true).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Interrupted, "{e}");
    let e = spec.autocorrelation(&[0.0, 1.0]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Interrupted, "{e}");

    // withdrawn: the same jobs, the same bits
    clear_interrupt();
    assert_eq!(bits(&run_dp_batch(&jobs, 1).unwrap()), before);
    assert!(field.time_series((0.0, 0.0), (0.0, 0.0), 0.0, 0.1, 100, false, true).is_ok());
    assert!(spec.autocorrelation(&[0.0, 1.0]).is_ok());
}
