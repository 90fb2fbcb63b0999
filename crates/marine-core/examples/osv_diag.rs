//! Diagnostics of the full-scale DP runs of `studies::dp_fullscale` (DESIGN.md §4 "osvfs"):
//! station-keeping error, yaw-moment demand, azimuth angle vs demanded angle, demanded vs
//! delivered generalised force, saturation, EKF errors against the truth, and the static
//! capability margin. `cargo run --release -p marine-core --example osv_diag -- osv dtvsc 1`.
use marine_core::actuator::{ThrusterBank, ThrusterSpec};
use marine_core::alloc::PinvAllocator;
use marine_core::capability::{CapThruster, max_scale};
use marine_core::math::{rot_z, ssa};
use marine_core::studies::dp_fullscale::{FullScaleOptions, OSV_AZIMUTH_FIXED, run, station_keeping_error};
use marine_core::vessel::Vessel3;
use nalgebra::{Vector2, Vector3};

/// `println!` through a locked stdout handle (the crate denies `clippy::print_stdout`).
macro_rules! say {
    ($($a:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($a)*).expect("stdout");
    }};
}

fn rms(x: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for v in x {
        s += v * v;
        n += 1.0;
    }
    (s / n).sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let vessel = args.get(1).map_or("osv", String::as_str);
    let law = args.get(2).map_or("dtvsc", String::as_str);
    let seed: u64 = args.get(3).map_or(1, |s| s.parse().unwrap());
    let full = args.get(4).is_some();
    let dump = args.get(4).is_some_and(|a| a == "dump");
    let opts = FullScaleOptions::new(vessel, law, seed);
    let t = run(&opts).unwrap();
    let (d, p, rms_d) = station_keeping_error(&t, 300.0).unwrap();
    say!(
        "{vessel} {law} seed {seed}: max {d:.2} m, {:.2} deg, rms {rms_d:.2} m (exact {d:.4} m {:.4} deg)",
        p.to_degrees(),
        p.to_degrees()
    );
    if dump {
        say!("{:?}", t.names);
        for k in 0..t.rows {
            let row: Vec<String> = t.names.iter().map(|n| format!("{:.6e}", t.column(n).unwrap()[k])).collect();
            say!("{}", row.join(" "));
        }
        return;
    }
    if !full || vessel != "osv" {
        return;
    }
    let c = |n: &str| t.column(n).unwrap_or_else(|| panic!("{n}"));
    let time = c("t");
    let late: Vec<usize> = (0..time.len()).filter(|&k| time[k] >= 300.0).collect();
    let v = Vessel3::osv().unwrap();
    let bank = ThrusterBank::osv().unwrap();
    let names: Vec<String> = bank.specs().iter().map(|s| s.name.clone()).collect();
    // 1. yaw-moment demand vs the mean environmental yaw moment
    let beta = 45f64.to_radians();
    let [a_f, a_l] = marine_core::vessel::catalogue::OSV_WIND_AREAS;
    let b = marine_core::wind::mean_wind_bias(marine_core::RHO_AIR, opts.wind_speed, beta, a_f, a_l, v.length());
    let v_c = Vector2::new(opts.current_speed * beta.cos(), opts.current_speed * beta.sin());
    let load0 = b - v.hydro_forces(&(-Vessel3::nu_current(0.0, &v_c)));
    let tcn = c("ctrl_tau_c_n");
    let dtcn = rms(late.iter().skip(1).map(|&k| tcn[k] - tcn[k - 1]));
    say!(
        "  mean env load at rest (wind + current) [{:.1} kN, {:.1} kN, {:.2} MN m]; tau_c_n rms {:.2} MN m, 1-s increments rms {:.2} MN m",
        load0[0] / 1e3,
        load0[1] / 1e3,
        load0[2] / 1e6,
        rms(late.iter().map(|&k| tcn[k])) / 1e6,
        dtcn / 1e6
    );
    // 2. demanded vs delivered generalised force
    for (dm, dl, u) in [("ctrl_tau_c_x", "tau_x", 1e3), ("ctrl_tau_c_y", "tau_y", 1e3), ("ctrl_tau_c_n", "tau_n", 1e6)]
    {
        let (a, bb) = (c(dm), c(dl));
        say!(
            "  {dl}: demand rms {:.1}, delivered-demand rms {:.1}, max {:.1} ({})",
            rms(late.iter().map(|&k| a[k])) / u,
            rms(late.iter().map(|&k| bb[k] - a[k])) / u,
            late.iter().map(|&k| (bb[k] - a[k]).abs()).fold(0.0, f64::max) / u,
            if u > 1e5 { "MN m" } else { "kN" }
        );
    }
    // 3. saturation flags and azimuth angle vs the pseudo-inverse's angle demand
    let mut pinv = PinvAllocator::new(bank.specs()).unwrap();
    let (mut f, mut al) = (vec![0.0; 4], vec![0.0; 4]);
    let (mut err, mut flips) = (vec![Vec::new(); 4], [0usize; 4]);
    let mut sat = [0usize; 4];
    for &k in &late {
        for (i, s) in bank.specs().iter().enumerate() {
            let fc = c(&format!("f_cmd_{}", s.name))[k];
            if fc >= s.f_max * (1.0 - 1e-9) || fc <= s.f_min * (1.0 - 1e-9) {
                sat[i] += 1;
            }
        }
        let tau = Vector3::new(c("ctrl_tau_c_x")[k], c("ctrl_tau_c_y")[k], c("ctrl_tau_c_n")[k]);
        pinv.allocate(&tau, &mut f, &mut al);
        for i in 2..4 {
            let e = ssa(al[i] - c(&format!("alpha_{}", names[i]))[k]).abs();
            if e > std::f64::consts::FRAC_PI_2 {
                flips[i] += 1;
            }
            err[i].push(e);
        }
    }
    say!("  samples at a thrust limit (of {}): {:?}", late.len(), sat);
    for i in 2..4 {
        let a = c(&format!("alpha_{}", names[i]));
        let moved = late.iter().map(|&k| ssa(a[k] - a[late[0]]).abs()).fold(0.0, f64::max);
        if moved < 1e-9 {
            say!("  {}: held at {:.1} deg (fixed-angle operation)", names[i], a[late[0]].to_degrees());
        } else {
            say!(
                "  {}: |alpha_pinv - alpha| rms {:.1} deg, max {:.1} deg, > 90 deg in {:.1} % of samples",
                names[i],
                rms(err[i].iter().copied()).to_degrees(),
                err[i].iter().copied().fold(0.0, f64::max).to_degrees(),
                100.0 * flips[i] as f64 / late.len() as f64
            );
        }
    }
    // 4. EKF LF errors and bias vs the true slowly varying load (NED): b_true = R (tau_env - hydro(nu_r) + D nu)
    let d_lin = v.linearised_damping();
    for (h, tr, u) in
        [("ctrl_north_hat", "north", 1.0), ("ctrl_east_hat", "east", 1.0), ("ctrl_psi_hat", "psi", 57.29577951308232)]
    {
        let (a, bb) = (c(h), c(tr));
        say!("  EKF {tr} error rms {:.3}", rms(late.iter().map(|&k| (a[k] - bb[k]) * u)));
    }
    for (h, tr, u) in [("ctrl_u_hat", "u", 1e3), ("ctrl_v_hat", "v", 1e3), ("ctrl_r_hat", "r", 1e3)] {
        let (a, bb) = (c(h), c(tr));
        say!(
            "  EKF {tr} error rms {:.3} e-3 (truth rms {:.3} e-3)",
            rms(late.iter().map(|&k| (a[k] - bb[k]) * u)),
            rms(late.iter().map(|&k| bb[k] * u))
        );
    }
    let mut be = [Vec::new(), Vec::new(), Vec::new()];
    let mut bt = [Vec::new(), Vec::new(), Vec::new()];
    for &k in &late {
        let psi = c("psi")[k];
        let nu = Vector3::new(c("u")[k], c("v")[k], c("r")[k]);
        let nu_r = nu - Vessel3::nu_current(psi, &v_c);
        let tau_env = Vector3::new(c("tau_env_x")[k], c("tau_env_y")[k], c("tau_env_n")[k]);
        let truth = rot_z(psi) * (tau_env - v.hydro_forces(&nu_r) + d_lin * nu);
        let bh = Vector3::new(c("ctrl_b_x")[k], c("ctrl_b_y")[k], c("ctrl_b_n")[k]);
        for j in 0..3 {
            be[j].push(bh[j] - truth[j]);
            bt[j].push(truth[j]);
        }
    }
    for j in 0..3 {
        let u = if j == 2 { 1e6 } else { 1e3 };
        let mean = bt[j].iter().sum::<f64>() / bt[j].len() as f64;
        say!(
            "  bias[{j}]: truth mean {:.2}, truth std {:.2}, b_hat - truth rms {:.2} ({})",
            mean / u,
            rms(bt[j].iter().map(|x| x - mean)) / u,
            rms(be[j].iter().copied()) / u,
            if j == 2 { "MN m" } else { "kN" }
        );
    }
    // 5. static capability: largest scale of the mean load the bank can hold
    let caps: Vec<CapThruster> = bank.specs().iter().map(CapThruster::of).collect();
    let refs: Vec<&CapThruster> = caps.iter().collect();
    let bal = max_scale(&refs, &load0, &Vector3::zeros()).unwrap();
    // the same with the stern azimuths held at OSV_AZIMUTH_FIXED (reversible thrust)
    let mut fixed = caps.clone();
    for (t, (s, a)) in fixed[2..].iter_mut().zip(bank.specs()[2..].iter().zip(OSV_AZIMUTH_FIXED)) {
        *t = CapThruster::of(&ThrusterSpec { alpha0: a, alpha_min: a, alpha_max: a, alpha_rate_max: 0.0, ..s.clone() });
    }
    let refs: Vec<&CapThruster> = fixed.iter().collect();
    let bal_fixed = max_scale(&refs, &load0, &Vector3::zeros()).unwrap();
    say!(
        "  static capability: the bank holds {:.1} x the mean load ({:.1} x with the azimuths fixed)",
        bal.s,
        bal_fixed.s
    );
}
