//! Fixed-work driver for instruction counts of the 6-DOF Cummins vessel (issue 18):
//! `cargo run --release -p marine-benches --example hydro_icount -- <case> <steps>` with case
//! `step` (RK4 steps with fluid memory, no waves) or `run` (steps of 0.05 s under 100 wave
//! components, as the `1000s_20Hz_100_components` bench); run under `valgrind --tool=callgrind`
//! with steps = 0 and N and difference the totals. Prints a checksum of the final state (equal
//! checksums before and after a change: the same results).

use marine_benches::hydro::{cummins_vessel, wave_loads};
use nalgebra::Vector6;

#[allow(clippy::print_stdout)] // a command-line driver: its output is the report
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let case = args.get(1).map_or("step", String::as_str);
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let (data, v) = cummins_vessel();
    let (eta, nu) = match case {
        "step" => {
            let mut x = v.initial_state(&Vector6::new(0.0, 0.0, 0.1, 0.02, 0.01, 0.0), &Vector6::zeros()).unwrap();
            let mut work = v.work();
            let tau = Vector6::zeros();
            for _ in 0..steps {
                v.step(&mut x, 0.05, [&tau, &tau, &tau], &mut work).unwrap();
            }
            v.unpack(&x).unwrap()
        }
        "run" => {
            let loads = wave_loads(&data);
            let tr = v
                .simulate(&Vector6::zeros(), &Vector6::zeros(), Some(&loads), &Vector6::zeros(), 0.05, steps.max(1), 1)
                .unwrap();
            (tr.eta[tr.eta.len() - 1], tr.nu[tr.nu.len() - 1])
        }
        other => panic!("case: expected 'step' or 'run', got {other:?}"),
    };
    println!("{case} {steps} {} states; eta = {:?}; nu = {:?}", v.n_memory_states(), eta.as_slice(), nu.as_slice());
}
