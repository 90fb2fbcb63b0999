//! Benchmarks of the DP vessel models and the closed-loop engine: one RK4 step of the supply
//! vessel and of the OSV, and a full 600 s supply-vessel DP run (dt = 0.1 s, PID at 2 Hz).

use criterion::{Criterion, criterion_group, criterion_main};
use marine_core::actuator::ThrusterBank;
use marine_core::control::PidGains;
use marine_core::dpsystem::{DpSystem, DpSystemSpec, EstimatorSpec, PidGainSpec};
use marine_core::integrate::rk4_step;
use marine_core::sim::{
    BasicEnvironment, BasicEnvironmentSpec, SensorSuiteSpec, Setpoints, SimConfig, Simulation, WfDof,
};
use marine_core::vessel::Vessel3;
use nalgebra::{Vector2, Vector3, Vector6};
use std::hint::black_box;

fn rk4_vessels(c: &mut Criterion) {
    let x0 = Vector6::new(1.0, -2.0, 0.3, 0.5, -0.1, 0.01);
    let tau = Vector3::new(1e5, -2e4, 3e6);
    let vc = Vector2::new(0.2, 0.1);
    for v in [Vessel3::supply().unwrap(), Vessel3::osv().unwrap()] {
        let mut f = |_t: f64, x: &Vector6<f64>| v.state_dot(x, &tau, &vc);
        c.bench_function(&format!("rk4_step_{}", v.name()), |b| {
            b.iter(|| v.rk4_step(black_box(&x0), black_box(&tau), black_box(&vc), black_box(0.1)));
        });
        c.bench_function(&format!("rk4_step_generic_{}", v.name()), |b| {
            b.iter(|| rk4_step(&mut f, 0.0, black_box(&x0), black_box(0.1)));
        });
    }
}

fn dp_run(c: &mut Criterion) {
    let build = || {
        let v = Vessel3::supply().unwrap();
        let th = ThrusterBank::supply_table_4_1(0.785, -0.785).unwrap();
        let gains = PidGains::from_bandwidth(v.M(), v.D(), &Vector3::repeat(0.08), 0.9);
        let spec = DpSystemSpec::station_keeping(
            PidGainSpec::Gains(gains),
            Vector3::repeat(f64::INFINITY),
            EstimatorSpec::State,
            0.5,
        );
        let ctrl = DpSystem::build(&spec, &v, th.specs()).unwrap();
        let spec = BasicEnvironmentSpec {
            current_speed: 0.4,
            current_direction: 1.0,
            bias_mean: Vector3::new(8e4, -6e4, 1.5e6),
            bias_noise: Vector3::new(500.0, 500.0, 5e3),
            wf: [WfDof { w0: 0.8, lambda: 0.1, sigma: 1.5 }; 3],
            ..BasicEnvironmentSpec::default()
        };
        let env = BasicEnvironment::new(spec, 0.1, 1, 10).unwrap();
        let cfg = SimConfig {
            dt: 0.1,
            control_dt: 0.5,
            duration: 600.0,
            decimate: 1,
            seed: 1,
            eta0: Vector3::new(6.0, -4.0, 0.1),
            nu0: Vector3::zeros(),
        };
        Simulation::new(
            v,
            th,
            SensorSuiteSpec::default(),
            Box::new(env),
            Box::new(ctrl),
            Setpoints::constant(Vector3::zeros()),
            cfg,
        )
    };
    c.bench_function("dp_run_supply_600s_dt0.1", |b| {
        b.iter(|| black_box(build().run().unwrap().rows));
    });
}

criterion_group!(benches, rk4_vessels, dp_run);
criterion_main!(benches);
