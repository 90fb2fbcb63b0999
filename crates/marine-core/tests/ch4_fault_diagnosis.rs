//! Thesis Ch. 4 (fault diagnosis of the supply vessel's thrusters) through the public API, from
//! the plant to the decision: the six thrusters of Table 4.1 (`ThrusterBank::supply_table_4_1`)
//! push the low-speed model of eq 4.1 (`Vessel3`, RK4); one thruster is lost at t = 100 s
//! (eq 4.8, `f_i = -u_i`); the parity-space residual of eqs 4.55-4.58 (`ParityResidual`) is fed
//! with the measured velocity and the commanded thrust, as the thesis assumes.
//!
//! Checked against independent truths: before the fault the residual vanishes (the generator is
//! exact for the sampled linear model, up to the plant's RK4 error); after it, the residual points
//! along the lost thruster's column of `T_bar` (eq 4.6), has the zero pattern of Table 4.3 (the
//! thesis' table, `fdi::TABLE_4_3`), and the directional isolator names the injected thruster.

use marine_core::actuator::{Fault, FaultKind, ThrusterBank, ThrusterSpec};
use marine_core::fdi::isolation::DirectionalIsolator;
use marine_core::fdi::residual::ParityResidual;
use marine_core::fdi::{TABLE_4_3, Thrust, ThrusterConfig};
use marine_core::vessel::Vessel3;
use marine_core::vessel::catalogue::SUPPLY_ALPHA_DEG;
use nalgebra::{Vector2, Vector3, Vector6};

/// Residuals at every FDI sample (0.5 s) of a 200 s run with thruster `lost` failing at 100 s.
fn run(lost: usize) -> (Vec<f64>, Vec<Vector3<f64>>, ThrusterConfig) {
    let supply = Vessel3::supply().unwrap();
    // the linear low-speed model of eq 4.1 (M, D of the MSS supply vessel) as the plant
    let plant = Vessel3::linear("supply", 76.2, *supply.M(), supply.linearised_damping()).unwrap();
    // Table 4.1 with instantaneous thrust, so the command is held exactly over each sample
    let a = [SUPPLY_ALPHA_DEG[4].to_radians(), SUPPLY_ALPHA_DEG[5].to_radians()];
    let specs: Vec<ThrusterSpec> = ThrusterBank::supply_table_4_1(a[0], a[1])
        .unwrap()
        .specs()
        .iter()
        .map(|s| ThrusterSpec { time_constant: 0.0, ..s.clone() })
        .collect();
    let mut bank = ThrusterBank::new(specs).unwrap();
    let cfg = ThrusterConfig::of(bank.specs()).unwrap();
    bank.add_fault(Fault { thruster: lost, kind: FaultKind::Loss, t_start: 100.0, t_end: f64::INFINITY }).unwrap();
    let (h, dt) = (0.5, 0.05);
    let mut parity = ParityResidual::new(supply.M(), &supply.linearised_damping(), &cfg.t_bar, 0.2, h).unwrap();
    let u_cmd = Thrust::from_fn(|i, _| command(&cfg, i));
    let alpha: Vec<f64> = bank.alpha().to_vec();
    let mut x = Vector6::zeros();
    let (mut t_out, mut r_out) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let t = f64::from(k) * h;
        let nu = Vector3::new(x[3], x[4], x[5]);
        r_out.push(parity.step(&nu, &u_cmd).unwrap());
        t_out.push(t);
        for j in 0..10 {
            bank.step(t + f64::from(j) * dt, dt, u_cmd.as_slice(), &alpha).unwrap();
            x = plant.rk4_step(&x, &bank.tau(), &Vector2::zeros(), dt);
        }
    }
    (t_out, r_out, cfg)
}

#[test]
fn a_lost_thruster_moves_the_parity_residual_along_its_column_with_table_4_3_pattern() {
    for lost in 0..6 {
        let (t, r, cfg) = run(lost);
        let after = r.last().unwrap().norm();
        // the loss of 20 % of a rating gives a residual of that order
        assert!(after > 1e3, "thruster {lost}: |r| = {after}");
        // before the fault: zero up to the RK4 error of the plant (not the residual's own model)
        let before = r.iter().zip(&t).filter(|(_, t)| **t < 100.0).map(|(r, _)| r.norm()).fold(0.0, f64::max);
        assert!(before < 1e-6 * after, "thruster {lost}: max |r| before the fault {before:e} vs {after:e}");
        // after the filter has settled (pole a = 0.2 rad/s, 100 s = 20 time constants), the
        // residual r = T_bar f / (s + a) of eq 4.58 is its DC value T_bar f / a, f = -u_lost
        let col = cfg.t_bar.column(lost) * (-command(&cfg, lost) / 0.2);
        let r_end = r.last().unwrap();
        assert!((r_end - col).norm() <= 1e-6 * col.norm(), "thruster {lost}: {r_end:?} vs {col:?}");
        for (row, pattern) in TABLE_4_3.iter().enumerate() {
            let moved = r_end[row].abs() > 1e-9 * r_end.norm();
            assert_eq!(moved, pattern[lost], "thruster {lost}, residual {row}: {}", r_end[row]);
        }
        let iso = DirectionalIsolator::new(&cfg.t_bar, 10.0, 0.05).unwrap();
        assert_eq!(iso.isolate(r_end, 0b11_1111), Some(lost), "thruster {lost}");
    }
}

/// The thrust command of thruster `i`: 20 % of its rating, alternating in sign (a lost thruster
/// gives the fault `f_i = -u_i`).
fn command(cfg: &ThrusterConfig, i: usize) -> f64 {
    0.2 * cfg.u_max[i] * if i.is_multiple_of(2) { 1.0 } else { -0.6 }
}
