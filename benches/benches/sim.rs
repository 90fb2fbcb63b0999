//! Benchmarks of the engine's fast paths (issue 21): the 600 s supply DP case of the issue
//! (dt = control_dt = 0.02 s, 30,000 steps, built-in PID with pseudo-inverse allocation, calm
//! water, default sensors) row-major with all channels, columnar with all channels and columnar
//! with 4 channels; the fixed cost of a one-step run; 1000 supply vessels stepped by RK4 (the
//! loop of the Python `VesselBatch.step`). Python-side ratios: `benches/python/test_bench_sim.py`.

use criterion::{Criterion, criterion_group, criterion_main};
use marine_benches::sim::supply_dp;
use marine_core::sim::{BasicEnvironmentSpec, Simulation};
use marine_core::vessel::Vessel3;
use nalgebra::{Vector2, Vector3, Vector6};
use std::hint::black_box;

fn issue_case(duration: f64) -> Simulation {
    supply_dp(duration, BasicEnvironmentSpec::default(), 1, 0, Vector3::zeros())
}

fn engine(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_supply_dp_600s_dt0.02");
    g.sample_size(30);
    g.bench_function("run_rows_all_channels", |b| b.iter(|| black_box(issue_case(600.0).run().unwrap().rows)));
    g.bench_function("run_columns_all_channels", |b| {
        b.iter(|| black_box(issue_case(600.0).run_columns(None).unwrap().rows));
    });
    let four: Vec<String> = ["t", "north", "east", "psi"].iter().map(|s| (*s).to_owned()).collect();
    g.bench_function("run_columns_4_channels", |b| {
        b.iter(|| black_box(issue_case(600.0).run_columns(Some(&four)).unwrap().rows));
    });
    g.finish();
    c.bench_function("sim_fixed_cost_one_step_run", |b| {
        b.iter(|| black_box(issue_case(0.02).run_columns(None).unwrap().rows));
    });
}

fn batch_rk4(c: &mut Criterion) {
    let v = Vessel3::supply().unwrap();
    let n = 1000;
    let mut x: Vec<Vector6<f64>> =
        (0..n).map(|i| Vector6::new(0.0, 0.0, 0.001 * f64::from(i), 1.0, 0.1, 0.01)).collect();
    let tau: Vec<Vector3<f64>> = (0..n).map(|i| Vector3::new(1e5, -2e4 + f64::from(i), 3e6)).collect();
    let vc = Vector2::zeros();
    c.bench_function("rk4_step_supply_x1000", |b| {
        b.iter(|| {
            for (xi, ti) in x.iter_mut().zip(&tau) {
                *xi = v.rk4_step(xi, ti, &vc, black_box(0.02));
            }
        });
    });
}

criterion_group!(benches, engine, batch_rk4);
criterion_main!(benches);
