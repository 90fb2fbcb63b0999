//! DP loop: the supply vessel (MSS `supply.m`, Table 4.1 six-thruster layout) holding station with
//! the built-in body-frame PID (closed-loop poles from the bandwidths 0.05, 0.05, 0.06 rad/s and
//! zeta 0.9) and the weighted pseudo-inverse allocation, in the closed-loop engine (RK4 plant at
//! 0.1 s, GNSS 1 Hz 0.5 m and compass 10 Hz 0.1 deg white noise, seed 1), for a set-point step of
//! 5 m north, 3 m east and 10 deg at t = 10 s; 600 s. The Python twin prints the same numbers.
//!
//! Run: `cargo run -p marine-core --example dp_loop`. Python twin: `examples/python/dp_loop.py`.

use marine_core::actuator::ThrusterBank;
use marine_core::control::PidGains;
use marine_core::dpsystem::{DpSystem, DpSystemSpec, EstimatorSpec, PidGainSpec};
use marine_core::sensor::SensorSpec;
use marine_core::sim::{BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;
use std::io::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    let (dt, duration, seed) = (0.1, 600.0, 1);
    let vessel = Vessel3::supply()?;
    let bank = ThrusterBank::supply_table_4_1(45f64.to_radians(), -45f64.to_radians())?;
    let gains = PidGains::from_bandwidth_per_dof(
        vessel.M(),
        &vessel.linearised_damping(),
        &Vector3::new(0.05, 0.05, 0.06),
        &Vector3::repeat(0.9),
    );
    let spec = DpSystemSpec::station_keeping(
        PidGainSpec::Gains(gains),
        Vector3::repeat(f64::INFINITY),
        EstimatorSpec::State,
        dt,
    );
    let controller = DpSystem::build(&spec, &vessel, bank.specs())?;
    let sensors = SensorSuiteSpec {
        gnss: SensorSpec::white("gnss", 1.0, &[0.5, 0.5]),
        compass: SensorSpec::white("compass", 10.0, &[0.1f64.to_radians()]),
        velocity: None,
    };
    let environment = BasicEnvironment::new(BasicEnvironmentSpec::default(), dt, seed, 10)?;
    let target = Vector3::new(5.0, 3.0, 10f64.to_radians());
    let setpoints = Setpoints::new(vec![0.0, 10.0], vec![Vector3::zeros(), target])?;
    let config =
        SimConfig { dt, control_dt: dt, duration, decimate: 1, seed, eta0: Vector3::zeros(), nu0: Vector3::zeros() };
    let sim = Simulation::new(vessel, bank, sensors, Box::new(environment), Box::new(controller), setpoints, config);
    let tr = sim.run()?;
    let col = |name: &str| tr.column(name).ok_or_else(|| format!("no channel {name}"));
    let (north, east, psi) = (col("north")?, col("east")?, col("psi")?);
    let last = tr.rows - 1;
    let overshoot = north.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x)) - target[0];
    writeln!(so, "rows {} (t = 0 .. {duration:.1} s at {dt:.1} s)", tr.rows)?;
    writeln!(
        so,
        "final pose: north {:.4} m, east {:.4} m, psi {:.4} deg (set-point 5, 3, 10)",
        north[last],
        east[last],
        psi[last].to_degrees()
    )?;
    writeln!(so, "north overshoot {overshoot:.4} m")?;
    Ok(())
}
