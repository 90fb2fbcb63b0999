//! Thesis Ch. 5 case study on CyberShip 3 (Tables 5.1-5.3): set-point reached, ISE metric.
//! Default configuration: EKF in the loop, dynamic LP+HP+DLS allocation, control at 0.1 s.

use marine_core::sim::Trajectory;
use marine_core::studies::dp_cs3::{CaseIse, Cs3Options, case_ise, case_setpoints, run_case};

fn last(t: &Trajectory, c: &str) -> f64 {
    *t.column(c).unwrap().last().unwrap()
}

#[allow(clippy::print_stdout)] // the DTVSC vs PID ISE comparison is reported with --nocapture
fn reaches_final_setpoint(opts: &Cs3Options) -> CaseIse {
    let (case, law) = (opts.case, opts.law.as_str());
    let t = run_case(opts).unwrap();
    let sp = case_setpoints(case).unwrap().at(1e9);
    let e = [last(&t, "north") - sp[0], last(&t, "east") - sp[1], last(&t, "psi") - sp[2]];
    assert!(e[0].abs() < 0.1 && e[1].abs() < 0.1 && e[2].abs() < 2f64.to_radians(), "case {case} {law}: {e:?}");
    let ise = case_ise(&t).unwrap();
    println!("case {case} {law}: ISE vs eta_d {:?}, vs step {:?}", ise.smoothed, ise.step);
    ise
}

#[test]
fn every_case_reaches_its_final_setpoint_with_both_laws() {
    for case in 1..=3 {
        let d = reaches_final_setpoint(&Cs3Options::new(case, "dtvsc", 1));
        let p = reaches_final_setpoint(&Cs3Options::new(case, "pid", 1));
        for j in 0..3 {
            // the smoothed-reference ISE is the small one: the step set-point error includes the
            // reference-filter lag after every step
            if j < 2 {
                assert!(d.smoothed[j] < d.step[j] && p.smoothed[j] < p.step[j], "case {case} dof {j}");
            }
            // thesis Table 5.3: DTVSC has the lower ISE in every entry
            assert!(d.smoothed[j] < p.smoothed[j], "case {case} dof {j}: DTVSC {d:?} vs PID {p:?}");
        }
    }
}

#[test]
fn state_feedback_configuration_still_reaches_the_setpoint() {
    reaches_final_setpoint(&Cs3Options::state_feedback(1, "dtvsc", 1));
}

#[test]
fn fixed_surface_at_the_short_sample_diverges() {
    // the 0.5 s surface (roots 0.5, 0.7, lambda_u = 0.3) at h = 0.1 s: force gain ~M/h on the
    // velocity error, the thrusters saturate and the loop leaves the reference (DESIGN.md §4
    // dpcase2); the designed gains at the same h stay within 0.1 m (test above)
    let mut o = Cs3Options::new(1, "dtvsc", 1);
    o.dtvsc = None;
    o.duration = 1200.0;
    let t = run_case(&o).unwrap();
    let n = t.column("north").unwrap();
    let worst = n.iter().zip(t.column("ctrl_north_d").unwrap()).fold(0f64, |a, (x, r)| a.max((x - r).abs()));
    assert!(worst > 1.0, "max |north - north_d| = {worst}");
}

#[test]
fn case_ise_matches_an_independent_trapezoid() {
    // synthetic trajectory: t = 0..10 s, north = 0, north_d = 0.1 t; closed form
    // 1/10 int_0^10 (0.1 t)^2 dt = 0.01 * 1000/3 / 10 = 1/3 (trapezoid error 0.01^2 * h^2 ... exact
    // value on the 0.5 s grid: 1/3 + 0.01 * 0.25 / 6 = 0.333750)
    let names: Vec<String> =
        ["t", "north", "east", "psi", "ctrl_north_d", "ctrl_east_d", "ctrl_psi_d", "north_ref", "east_ref", "psi_ref"]
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
    let mut data = Vec::new();
    let rows = 21;
    for k in 0..21u32 {
        let t = 0.5 * f64::from(k);
        // psi error of 2 pi + 0.1 must wrap to 0.1
        data.extend_from_slice(&[t, 0.0, 1.0, 0.0, 0.1 * t, 1.0, 2.0 * std::f64::consts::PI + 0.1, 0.0, 1.0, 0.0]);
    }
    let ise = case_ise(&Trajectory { names, data, rows }).unwrap();
    assert!((ise.smoothed[0] - (1.0 / 3.0 + 0.01 * 0.25 / 6.0)).abs() < 1e-12, "{:?}", ise.smoothed);
    assert!(ise.smoothed[1].abs() < 1e-15);
    assert!((ise.smoothed[2] - 0.01).abs() < 1e-12);
    assert!(ise.step[0].abs() < 1e-15 && ise.step[1].abs() < 1e-15 && ise.step[2].abs() < 1e-15);
}

#[test]
fn bad_case_is_a_config_error() {
    assert!(run_case(&Cs3Options::new(4, "pid", 1)).is_err());
    let mut o = Cs3Options::new(1, "pid", 1);
    o.allocation = "magic".into();
    assert!(run_case(&o).is_err());
}

/// Thesis Table 5.3 (published_results.toml `table_5_3`): (n, e, psi) per case, DTVSC then PID.
const TABLE_5_3_DTVSC: [[f64; 3]; 3] =
    [[0.0023, 7.47e-6, 1.51e-5], [0.0073, 2.1e-5, 3.64e-5], [0.0057, 5.2e-6, 1.51e-5]];
const TABLE_5_3_PID: [[f64; 3]; 3] = [[0.03, 7.99e-6, 1.61e-5], [0.07, 2.13e-5, 3.98e-5], [0.024, 5.88e-6, 1.62e-5]];

#[test]
#[allow(clippy::print_stdout)] // the 18 ratios are reported with --nocapture
fn thesis_setting_against_table_5_3() {
    // the headline of `marine reproduce dp` (Cs3Options::thesis, seed 1): DTVSC < PID in all 9 pairs,
    // n >> e, and the entries docs/decisions/dp.md#dpthesis lists as reached within a factor 2
    // (n: both laws except case 3 DTVSC; psi: DTVSC cases 2 and 3); e and the PID's psi are
    // 5-72x above the thesis there (the north load coupled through the heading, reported with numbers)
    let within = |case: usize, law: &str, j: usize| match (law, j) {
        ("pid", 0) => true,
        ("dtvsc", 0) => case != 3,
        ("dtvsc", 2) => case != 1,
        _ => false,
    };
    for case in 1..=3usize {
        let mut ise = Vec::new();
        for (law, table) in [("dtvsc", TABLE_5_3_DTVSC), ("pid", TABLE_5_3_PID)] {
            let o = Cs3Options::thesis(u8::try_from(case).unwrap(), law, 1);
            let t = run_case(&o).unwrap();
            let i = case_ise(&t).unwrap().smoothed;
            for j in 0..3 {
                let ratio = i[j] / table[case - 1][j];
                println!("case {case} {law} dof {j}: ISE {:.3e}, marine/thesis {ratio:.2}", i[j]);
                if within(case, law, j) {
                    assert!(
                        (0.5..=2.0).contains(&ratio),
                        "case {case} {law} dof {j}: {} vs {}",
                        i[j],
                        table[case - 1][j]
                    );
                }
            }
            // n >> e (thesis: 300-4100x; here >= 30x for seed 1)
            assert!(i[0] > 30.0 * i[1], "case {case} {law}: n {} vs e {}", i[0], i[1]);
            if case == 3 {
                // reversible thrusters: the signed thrusts of Fig 5.4(c)-(d)
                let f = t.column("f_aft_port").unwrap();
                assert!(f.iter().any(|&x| x < -0.05), "no negative thrust on the aft port azimuth");
            }
            ise.push(i);
        }
        for j in 0..3 {
            assert!(ise[0][j] < ise[1][j], "case {case} dof {j}: DTVSC {:?} vs PID {:?}", ise[0], ise[1]);
        }
    }
}
