//! Your own vessel from hydrodynamic data: a frequency-domain database for a 100 m x 20 m x 5 m box
//! barge (added mass A(w) and radiation damping B(w) of a heave kernel
//! K(s) = c s / (s^2 + 2 zeta w_r s + w_r^2), Kramers-Kronig consistent by construction; restoring;
//! rigid-body mass) checked into a `HydroData`, its fluid memory fitted, a 6-DOF Cummins vessel
//! built, and a free heave decay from 0.5 m: the period of the decay beside the undamped natural
//! period 2 pi / w_n with w_n = sqrt(C33 / (m + A33(w_n))). (Reading Capytaine or WAMIT files is
//! the Python side's: `marine.hydro`.)
//!
//! Run: `cargo run -p marine-core --example hydro`. Python twin: `examples/python/hydro.py`.

use marine_core::hydro::cummins::natural_frequency;
use marine_core::hydro::{
    CumminsOptions, CumminsVessel, FitOptions, FluidMemory, HydroData, HydroInput, MassProperties, Tolerances,
};
use nalgebra::{Complex, Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::TAU;
use std::io::Write as _;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;
/// Length, beam, draught of the barge, m.
const L: f64 = 100.0;
const B: f64 = 20.0;
const T: f64 = 5.0;
/// Heave radiation kernel: gain N s/m, natural frequency rad/s, damping ratio.
const C_KERNEL: f64 = 4.0e6;
const W_R: f64 = 1.0;
const ZETA_R: f64 = 0.6;

fn database() -> Result<HydroData, Box<dyn std::error::Error>> {
    let mass = RHO * L * B * T; // kg, floating at draught T
    let n = 80;
    let omega: Vec<f64> = (0..n).map(|k| 0.05 + 3.95 * f64::from(k) / f64::from(n - 1)).collect();
    let a_inf = Matrix6::from_diagonal(&Vector6::new(
        0.05 * mass,
        0.3 * mass,
        0.8 * mass,
        0.1 * mass * B * B / 12.0,
        0.05 * mass * L * L / 12.0,
        0.05 * mass,
    ));
    let mut c = Matrix6::zeros();
    c[(2, 2)] = RHO * G * L * B; // N/m
    c[(3, 3)] = mass * G * 2.0; // N m/rad, GM_T = 2 m
    c[(4, 4)] = mass * G * 150.0; // N m/rad, GM_L = 150 m
    let inertia = Vector3::new(mass * (0.35 * B).powi(2), mass * (0.25 * L).powi(2), mass * (0.26 * L).powi(2));
    let mp = MassProperties { mass, r_g: Vector3::zeros(), inertia_cg: Matrix3::from_diagonal(&inertia) };
    let mut inp = HydroInput {
        omega: omega.clone(),
        heading: vec![0.0], // waves from ahead
        added_mass_inf: a_inf.iter().copied().collect(),
        hydrostatic: c.iter().copied().collect(),
        m_rb: mp.m_rb()?.iter().copied().collect(),
        rho: RHO,
        g: G,
        depth: f64::INFINITY,
        ..HydroInput::default()
    };
    for &w in &omega {
        let s = Complex::new(0.0, w);
        let k = s * C_KERNEL / (s * s + s * (2.0 * ZETA_R * W_R) + W_R * W_R); // K(i w)
        let mut a = a_inf;
        let mut b = Matrix6::zeros();
        a[(2, 2)] += k.im / w; // A(w) = A_inf + Im K(i w) / w
        b[(2, 2)] = k.re; // B(w) = Re K(i w)
        inp.added_mass.extend(a.iter());
        inp.damping.extend(b.iter());
        // no wave excitation in a free decay
        inp.excitation_re.extend([0.0; 6]);
        inp.excitation_im.extend([0.0; 6]);
    }
    Ok(HydroData::new(&inp, &Tolerances::default())?)
}

/// Mean period between the upward zero crossings of z(t), linearly interpolated, s.
fn heave_period(t: &[f64], z: &[f64]) -> f64 {
    let tc: Vec<f64> = (0..z.len() - 1)
        .filter(|&i| z[i] < 0.0 && z[i + 1] >= 0.0)
        .map(|i| t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i]))
        .collect();
    (tc[tc.len() - 1] - tc[0]) / (tc.len() - 1) as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    let data = database()?;
    let memory = FluidMemory::fit(&data, &FitOptions::default())?;
    let vessel = CumminsVessel::new(&data, &memory, &CumminsOptions::default())?;
    let w_n = natural_frequency(&data, 2).ok_or("no heave restoring")?;
    let eta0 = Vector6::new(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
    let run = vessel.simulate(&eta0, &Vector6::zeros(), None, &Vector6::zeros(), 0.05, 2400, 1)?; // 120 s
    let z: Vec<f64> = run.eta.iter().map(|e| e[2]).collect();
    let late = run.t.iter().zip(&z).filter(|(t, _)| **t >= 60.0).map(|(_, z)| z.abs()).fold(0.0, f64::max);
    writeln!(
        so,
        "fluid memory: {} states, largest pole real part {:.3} 1/s",
        memory.n_states(),
        memory.max_pole_real_part()
    )?;
    writeln!(so, "heave: natural period {:.3} s, decay period {:.3} s", TAU / w_n, heave_period(&run.t, &z))?;
    writeln!(so, "heave amplitude after 60 s: {late:.4} m (from 0.5 m)")?;
    Ok(())
}
