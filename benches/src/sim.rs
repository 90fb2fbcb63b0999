//! The engine case of the simulation benchmarks and drivers (issue 21): the supply DP loop.

use marine_core::actuator::ThrusterBank;
use marine_core::control::PidGains;
use marine_core::dpsystem::{DpSystem, DpSystemSpec, EstimatorSpec, PidGainSpec};
use marine_core::sensor::SensorSpec;
use marine_core::sim::{BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;

/// The supply vessel held at the origin for `duration` s (dt = control_dt = 0.02 s), built-in PID
/// (bandwidths 0.05, 0.05, 0.06 rad/s, zeta 0.9) with pseudo-inverse allocation over the thrusters
/// of Table 4.1, state feedback, default GNSS (1 Hz, 0.5 m) and compass (10 Hz, 0.1 deg), the
/// environment `env` (seed `seed`), recording every `decimate`-th step, starting at `eta0` at rest.
pub fn supply_dp(
    duration: f64,
    env: BasicEnvironmentSpec,
    decimate: usize,
    seed: u64,
    eta0: Vector3<f64>,
) -> Simulation {
    let dt = 0.02;
    let v = Vessel3::supply().unwrap();
    let th = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
    let gains = PidGains::from_bandwidth(v.M(), &v.linearised_damping(), &Vector3::new(0.05, 0.05, 0.06), 0.9);
    let spec = DpSystemSpec::station_keeping(
        PidGainSpec::Gains(gains),
        Vector3::repeat(f64::INFINITY),
        EstimatorSpec::State,
        dt,
    );
    let ctrl = DpSystem::build(&spec, &v, th.specs()).unwrap();
    let env = BasicEnvironment::new(env, dt, seed, 10).unwrap();
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.5, 0.5]),
        compass: SensorSpec::white("compass", 10.0, &[0.1_f64.to_radians()]),
        velocity: None,
    };
    let cfg = SimConfig { dt, control_dt: dt, duration, decimate, seed, eta0, nu0: Vector3::zeros() };
    Simulation::new(v, th, sensors, Box::new(env), Box::new(ctrl), Setpoints::constant(Vector3::zeros()), cfg)
}
