//! Benchmarks of the BEM-import vessel (issue 18).
//!
//! Targets: one 6-DOF RK4 step with fluid memory <= 2 us; 1000 s at 20 Hz with 100 wave
//! components x 6 DOF loads <= 50 ms; import (validation into `HydroData`) of a 50-frequency x
//! 36-heading database <= 1 s (the fluid-memory fit of that database is timed separately).

use criterion::{Criterion, criterion_group, criterion_main};
use marine_benches::hydro::{cummins_vessel, database, wave_loads};
use marine_core::hydro::{FitOptions, FluidMemory, HydroData, Tolerances};
use nalgebra::Vector6;
use std::hint::black_box;

fn step(c: &mut Criterion) {
    let (_, v) = cummins_vessel();
    let mut x = v.initial_state(&Vector6::new(0.0, 0.0, 0.1, 0.02, 0.01, 0.0), &Vector6::zeros()).unwrap();
    let mut work = v.work();
    let tau = Vector6::zeros();
    c.bench_function(&format!("hydro_step_6dof_memory_{}_states", v.n_memory_states()), |b| {
        b.iter(|| v.step(black_box(&mut x), 0.05, [&tau, &tau, &tau], &mut work).unwrap());
    });
}

fn run_1000s(c: &mut Criterion) {
    let (data, v) = cummins_vessel();
    let loads = wave_loads(&data);
    let mut g = c.benchmark_group("hydro_run");
    g.sample_size(10);
    g.bench_function("1000s_20Hz_100_components", |b| {
        b.iter(|| {
            v.simulate(&Vector6::zeros(), &Vector6::zeros(), Some(&loads), &Vector6::zeros(), 0.05, 20_000, 20).unwrap()
        });
    });
    g.finish();
}

fn import(c: &mut Criterion) {
    let inp = database(50, 36);
    let mut g = c.benchmark_group("hydro_import_50x36");
    g.sample_size(10);
    g.bench_function("validate", |b| b.iter(|| HydroData::new(black_box(&inp), &Tolerances::default()).unwrap()));
    let data = HydroData::new(&inp, &Tolerances::default()).unwrap();
    g.bench_function("fit_fluid_memory", |b| {
        b.iter(|| FluidMemory::fit(black_box(&data), &FitOptions::default()).unwrap());
    });
    g.finish();
}

criterion_group!(benches, step, run_1000s, import);
criterion_main!(benches);
