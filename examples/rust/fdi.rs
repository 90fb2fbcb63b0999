//! FDI: the chain of Fig 4.4 on the supply vessel (Table 4.1 six-thruster layout) for a stalled
//! thruster. The vessel is at rest with all thrusters at zero; at t = 10 s thruster 5 (the bow
//! azimuth, index 4) is commanded 20 kN but stays at zero, an additive fault f = -20 kN (eq 4.8).
//! The parity residual (eqs 4.56-4.58, pole a = 0.5 rad/s, h = 0.1 s) is then exactly
//! `T_bar[:, 4] f (1 - exp(-a (t - 10))) / a`; a two-sided CUSUM per DOF (eq 4.62, threshold for a
//! mean time of 1e4 samples between false alarms) raises the alarms and the directional test
//! names the thruster. The Python twin prints the same numbers.
//!
//! Run: `cargo run -p marine-core --example fdi`. Python twin: `examples/python/fdi.py`.

use marine_core::fdi::{
    Cusum, Direction, DirectionalIsolator, ParityResidual, Thrust, psa_alarms, supply_six_thrusters, threshold_for_arl,
};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;
use std::io::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    let (h, a, n, k_fault, thruster, f) = (0.1, 0.5, 600, 100, 4, -2.0e4);
    let vessel = Vessel3::supply()?;
    let t_bar = supply_six_thrusters().t_bar;
    let mut parity = ParityResidual::new(vessel.M(), vessel.D(), &t_bar, a, h)?;
    let sigma = [500.0, 500.0, 1.0e4]; // N, N, N m: the residual noise the detectors are designed for
    let mut cusums = Vec::new();
    for s in sigma {
        let nu = 4.0 * s;
        cusums.push(Cusum::new(0.0, s, nu, threshold_for_arl(2.0e4, s, nu)?, Direction::Both)?);
    }
    let mut first_alarm: [Option<usize>; 3] = [None; 3];
    let mut r = Vector3::zeros();
    for k in 0..n {
        let mut u_cmd = Thrust::zeros();
        if k >= k_fault {
            u_cmd[thruster] = -f; // commanded; the stalled thruster delivers 0, so nu stays 0
        }
        r = parity.step(&Vector3::zeros(), &u_cmd)?;
        for (j, c) in cusums.iter_mut().enumerate() {
            if c.step(r[j])?.alarm() && first_alarm[j].is_none() {
                first_alarm[j] = Some(k);
            }
        }
    }
    let t_end = (n - 1) as f64 * h;
    let gain = (1.0 - (-a * (t_end - k_fault as f64 * h)).exp()) / a;
    let expected = t_bar.column(thruster) * f * gain;
    writeln!(so, "residual at t = {t_end:.1} s: [{:.2}, {:.2}, {:.1}] N, N, N m", r[0], r[1], r[2])?;
    writeln!(so, "T_bar[:, 4] f (1 - exp(-a t)) / a: [{:.2}, {:.2}, {:.1}]", expected[0], expected[1], expected[2])?;
    for (j, k) in first_alarm.iter().enumerate() {
        match k {
            Some(k) => writeln!(so, "CUSUM {j}: first alarm at t = {:.1} s", *k as f64 * h)?,
            None => writeln!(so, "CUSUM {j}: no alarm")?,
        }
    }
    let raw = first_alarm.map(|k| k.is_some());
    writeln!(so, "PSA alarms (Table 4.4 rows PSA1-3): {:?}", psa_alarms(raw))?;
    let isolated = DirectionalIsolator::new(&t_bar, 10.0, 0.25)?.isolate(&r, 0b11_1111);
    let isolated = isolated.map_or_else(|| "None".to_string(), |i| i.to_string());
    writeln!(so, "directional isolation: thruster index {isolated} (faulted: {thruster})")?;
    Ok(())
}
