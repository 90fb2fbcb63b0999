//! Fixed-work driver of the engine loop for callgrind instruction counts and a bit-pattern
//! fingerprint of its results (issue 21; numbers in docs/decisions/performance.md).
//!
//! `cargo run --release -p marine-benches --example sim_icount -- CASE N`, run twice under
//! `valgrind --tool=callgrind` with different N; instructions per run = the difference / the
//! difference of N. Cases: `case600` (the 600 s supply DP case of the issue: dt = control_dt =
//! 0.02 s, PID + pseudo-inverse, calm, all channels; per step = per run / 30,000), `fixed` (a
//! one-step run of the same case: the engine's fixed cost), `rk4` (10,000 `Vessel3::rk4_step`
//! calls of the supply vessel with a current: per step = per run / 10,000).
//!
//! `... --example sim_icount -- bits`: FNV-1a hash of the `f64` bit patterns of every recorded
//! value of the 600 s case and of variants with a bias load and noise, WF motion, a current and
//! decimation 3 (compare before/after a change meant to leave the arithmetic alone).

use marine_benches::sim::supply_dp;
use marine_core::sim::{BasicEnvironmentSpec, Simulation, WfDof};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;
use std::hint::black_box;

fn case(duration: f64, env: BasicEnvironmentSpec, decimate: usize, seed: u64) -> Simulation {
    supply_dp(duration, env, decimate, seed, Vector3::new(2.0, -1.0, 0.1))
}

#[allow(clippy::print_stdout)] // a command-line driver: its output is the report
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("bits", String::as_str);
    if what == "bits" {
        let noisy = BasicEnvironmentSpec {
            current_speed: 0.3,
            current_direction: 1.0,
            bias_mean: Vector3::new(5e4, -3e4, 1e5),
            bias_noise: Vector3::new(100.0, 100.0, 1000.0),
            wf: [WfDof { w0: 0.8, lambda: 0.1, sigma: 0.5 }; 3],
            ..BasicEnvironmentSpec::default()
        };
        for (name, env, dec) in
            [("calm", BasicEnvironmentSpec::default(), 1), ("noisy", noisy.clone(), 1), ("noisy_dec3", noisy, 3)]
        {
            let rec = case(600.0, env, dec, 7).run_columns(None).unwrap();
            let mut h = 0xcbf2_9ce4_8422_2325_u64;
            for v in &rec.data {
                for b in v.to_bits().to_le_bytes() {
                    h ^= u64::from(b);
                    h = h.wrapping_mul(0x0100_0000_01b3);
                }
            }
            println!("{name}: {} rows x {} channels, fnv1a {h:016x}", rec.rows, rec.names.len());
        }
        return;
    }
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    if what == "rk4" || what == "rk4_current" {
        let v = Vessel3::supply().unwrap();
        let mut x = nalgebra::Vector6::new(1.0, -2.0, 0.3, 0.5, -0.1, 0.01);
        let tau = Vector3::new(1e5, -2e4, 3e6);
        let vc = if what == "rk4" { nalgebra::Vector2::zeros() } else { nalgebra::Vector2::new(0.2, -0.1) };
        for _ in 0..n * 10_000 {
            x = v.rk4_step(black_box(&x), black_box(&tau), black_box(&vc), 0.1);
        }
        black_box(x);
        return;
    }
    let duration = match what {
        "case600" => 600.0,
        "fixed" => 0.02,
        other => panic!("unknown case {other:?} (case600, fixed, rk4, rk4_current, bits)"),
    };
    for _ in 0..n {
        black_box(case(duration, BasicEnvironmentSpec::default(), 1, 0).run_columns(None).unwrap().rows);
    }
}
