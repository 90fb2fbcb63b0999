//! Closed-loop DP on CyberShip 3: reference filter + EKF + DTVSC / PID + allocation in the engine.

use marine_core::actuator::ThrusterBank;
use marine_core::dpsystem::{DpLog, DpSystem, DpSystemSpec, EstimatorSpec};
use marine_core::sensor::SensorSpec;
use marine_core::sim::{
    BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation, Trajectory, WfDof,
};
use marine_core::studies::dp_cs3::{CONTROL_DT as H, allocation_spec, ekf_spec, law_spec, reference_spec};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;

// The CS3 EKF, laws and allocations are those of the Ch. 5 case study (`studies::dp_cs3`).

fn run(law: &str, estimator: &str, alloc: &str, seed: u64) -> Trajectory {
    let v = Vessel3::cybership3().unwrap();
    let bank = ThrusterBank::cybership3().unwrap();
    let spec = DpSystemSpec {
        estimator: if estimator == "ekf" { EstimatorSpec::Ekf(ekf_spec()) } else { EstimatorSpec::State },
        law: law_spec(law, None).unwrap(),
        allocation: allocation_spec(alloc).unwrap(),
        reference: Some(reference_spec()),
        h: H,
        log: DpLog::Full,
    };
    let ctrl = DpSystem::build(&spec, &v, bank.specs()).unwrap();
    let env_spec = BasicEnvironmentSpec {
        current_speed: 0.05,
        current_direction: 0.8,
        bias_mean: Vector3::new(0.3, 0.2, 0.02),
        wf: [
            WfDof { w0: 1.1, lambda: 0.1, sigma: 0.01 },
            WfDof { w0: 1.1, lambda: 0.1, sigma: 0.01 },
            WfDof { w0: 1.1, lambda: 0.1, sigma: 0.002 },
        ],
        ..BasicEnvironmentSpec::default()
    };
    let cfg = SimConfig {
        dt: 0.01,
        control_dt: H,
        duration: 500.0,
        decimate: 10,
        seed,
        eta0: Vector3::zeros(),
        nu0: Vector3::zeros(),
    };
    let env = BasicEnvironment::new(env_spec, cfg.dt, seed, 10).unwrap();
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.02, 0.02]),
        compass: SensorSpec::white("compass", 10.0, &[0.5f64.to_radians()]),
        velocity: None,
    };
    let sp =
        Setpoints::new(vec![0.0, 50.0], vec![Vector3::zeros(), Vector3::new(3.0, 2.0, 20f64.to_radians())]).unwrap();
    let sim = Simulation::new(v, bank, sensors, Box::new(env), Box::new(ctrl), sp, cfg);
    sim.run().unwrap()
}

fn final_error(t: &Trajectory) -> Vector3<f64> {
    let last = |c: &str| *t.column(c).unwrap().last().unwrap();
    Vector3::new(last("north") - 3.0, last("east") - 2.0, last("psi") - 20f64.to_radians())
}

// DTVSC sampled at 0.5 s with surface roots 0.5 and 0.7 (lambda1 = -1.2, lambda2 = 0.35): at
// 0.1 s this fixed surface is a high-gain (M / h) loop that the 21.9 N thrusters cannot follow.
// The EKF + dynamic-allocation loop at 0.1 s with gains placed for h is `tests/dp_cs3.rs`.
#[test]
fn dtvsc_with_state_feedback_reaches_the_set_point() {
    let t = run("dtvsc", "state", "pinv", 1);
    let e = final_error(&t);
    assert!(e[0].abs() < 0.1 && e[1].abs() < 0.1 && e[2].abs() < 2f64.to_radians(), "final error {e:?}");
}

#[test]
fn pid_with_state_feedback_reaches_the_set_point() {
    let t = run("pid", "state", "pinv", 1);
    let e = final_error(&t);
    assert!(e[0].abs() < 0.1 && e[1].abs() < 0.1 && e[2].abs() < 2f64.to_radians(), "final error {e:?}");
}

#[test]
fn closed_loop_is_bit_reproducible() {
    let a = run("dtvsc", "ekf", "dynamic", 7);
    let b = run("dtvsc", "ekf", "dynamic", 7);
    // bit-identical reruns even for a configuration that is not yet tuned
    assert_eq!(a.data, b.data);
}
