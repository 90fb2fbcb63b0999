//! Benchmarks of the DP blocks: EKF predict+update, DTVSC step, DLS allocation, warm QP allocations
//! (azimuths; fixed-direction supply thrusters with pairs),
//! and the full 2000 s CyberShip 3 case.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use marine_core::actuator::ThrusterBank;
use marine_core::alloc::{
    AzimuthGeometry, FixedQpAllocator, FixedQpConfig, QpAllocator, QpConfig, QpSolver, dls_pinv_apply,
};
use marine_core::control::{Dtvsc, DtvscConfig, IntegralMode, ReferenceFilter};
use marine_core::dpsystem::{DpSystem, Estimator};
use marine_core::estimate::{Ekf, EkfConfig, GainForm, LinearisePoint};
use marine_core::fdi::config::{PAIRS, supply_six_thrusters};
use marine_core::studies::dp_cs3::{
    Cs3Options, DtvscDesign, allocation_spec, ekf_spec_for_case, law_spec, run_case, run_case_with,
};
use marine_core::vessel::Vessel3;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

fn m() -> Matrix3<f64> {
    Matrix3::new(25.8, 0.0, 0.0, 0.0, 33.8, 1.0, 0.0, 1.0, 2.76)
}

fn d() -> Matrix3<f64> {
    Matrix3::new(2.0, 0.0, 0.0, 0.0, 7.0, 0.1, 0.0, 0.1, 0.5)
}

fn ekf(estimate_d: bool) -> Ekf {
    let nd = if estimate_d { 3 } else { 0 };
    let cfg = EkfConfig {
        m: m(),
        d: d(),
        t_bar: DMatrix::identity(3, 3),
        estimate_d,
        omega0: Vector3::repeat(0.8),
        zeta: Vector3::repeat(0.1),
        sigma_w: Vector3::new(0.3, 0.3, 0.02),
        q_w: Vector3::repeat(1.0),
        q_b: Vector3::repeat(0.01),
        q_d: vec![0.01; nd],
        q_nu: Vector3::repeat(0.1),
        r: Vector3::new(0.01, 0.01, 1e-4),
        h: 0.1,
        gain_form: GainForm::Exact,
        gate_probability: Some(0.9999),
        linearise_at: LinearisePoint::Prior,
    };
    let n = 15 + nd;
    Ekf::new(cfg, &DVector::zeros(n), &DMatrix::identity(n, n)).unwrap()
}

/// The 21-state filter of the issue: supply vessel, one input-disturbance state per thruster of the
/// six-thruster layout of Table 4.1 (`d` entering through `T_bar`, eq 4.9).
fn ekf_supply_n21() -> Ekf {
    let v = Vessel3::supply().unwrap();
    let t_bar = marine_core::fdi::config::supply_six_thrusters().t_bar;
    let m = *v.M();
    let cfg = EkfConfig {
        m,
        d: v.linearised_damping(),
        t_bar: DMatrix::from_fn(3, 6, |i, j| t_bar[(i, j)]),
        estimate_d: true,
        omega0: Vector3::repeat(0.8),
        zeta: Vector3::repeat(0.1),
        sigma_w: Vector3::new(1.0, 1.0, 0.02),
        q_w: Vector3::repeat(1.0),
        q_b: Vector3::new((1e-3 * m[(0, 0)]).powi(2), (1e-3 * m[(1, 1)]).powi(2), (1e-3 * m[(2, 2)]).powi(2)),
        q_d: vec![1e6; 6],
        q_nu: Vector3::new((1e-2 * m[(0, 0)]).powi(2), (1e-2 * m[(1, 1)]).powi(2), (1e-2 * m[(2, 2)]).powi(2)),
        r: Vector3::new(1.0, 1.0, 1e-4),
        h: 0.2,
        gain_form: GainForm::Exact,
        gate_probability: Some(0.9999),
        linearise_at: LinearisePoint::Prior,
    };
    let mut p0 = DMatrix::identity(21, 21);
    for i in 9..12 {
        p0[(i, i)] = 1e10;
    }
    for i in 12..18 {
        p0[(i, i)] = 1e8;
    }
    Ekf::new(cfg, &DVector::zeros(21), &p0).unwrap()
}

fn bench_ekf(c: &mut Criterion) {
    let mut f21 = ekf_supply_n21();
    let mut k21 = 0_u32;
    c.bench_function("ekf_predict_update_n21_supply", |b| {
        b.iter(|| {
            k21 = k21.wrapping_add(1);
            let z = [0.3 * f64::from(k21 % 7), -0.2, 0.001];
            black_box(f21.step(&[1e4, 1e4, -5e3, 5e3, 2e3, 1e3], &z, &[true, true, k21.is_multiple_of(2)]).unwrap());
        });
    });
    for (name, est_d) in [("ekf_predict_update_n15", false), ("ekf_predict_update_n18", true)] {
        let mut f = ekf(est_d);
        let mut k = 0_u32;
        c.bench_function(name, |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let z = [0.01 * f64::from(k % 7), -0.01, 0.001];
                black_box(f.step(&[1.0, 0.5, 0.1], &z, &[true, true, true]).unwrap());
            });
        });
    }
}

fn bench_dtvsc(c: &mut Criterion) {
    let cfg = DtvscConfig {
        m: m(),
        d: d(),
        h: 0.1,
        lambda1: Vector3::repeat(-0.5),
        lambda2: Vector3::repeat(0.06),
        lambda_u: Vector3::repeat(0.5),
        gamma: Vector3::repeat(1e-3),
        integral: IntegralMode::Velocity(Vector3::repeat(0.1)),
    };
    let mut ctl = Dtvsc::new(cfg).unwrap();
    let nu_star = Vector3::new(0.1, 0.0, 0.0);
    let mut nu = Vector3::new(0.3, -0.1, 0.01);
    c.bench_function("dtvsc_step", |b| {
        b.iter(|| {
            let o = ctl.step(black_box(&nu), &nu_star, 0.2, &Vector3::zeros()).unwrap();
            nu += o.tau * 1e-6;
            black_box(o.tau)
        });
    });
}

fn bench_alloc(c: &mut Criterion) {
    let g = AzimuthGeometry::new(
        &marine_core::vessel::catalogue::CS3_THRUSTER_X,
        &marine_core::vessel::catalogue::CS3_THRUSTER_Y,
    )
    .unwrap();
    let t = g.t_matrix(&[0.1, -0.2, 1.2]).unwrap();
    let tau = Vector3::new(5.0, 2.0, 1.0);
    let mut f = [0.0; 3];
    c.bench_function("dls_3_azimuths", |b| b.iter(|| dls_pinv_apply(black_box(&t), &tau, 0.1, &mut f).unwrap()));

    // warm QP allocations, each with the active-set solver (default) and with Clarabel only, in
    // the same run (issue 21 targets: <= 15 us for 3 azimuths, <= 25 us for 6)
    for (suffix, solver) in [("", QpSolver::ActiveSet), ("_clarabel", QpSolver::Clarabel)] {
        let mut cfg = QpConfig::new(&[21.9, 21.9, 10.0], 0.1);
        cfg.rate_max = vec![0.5; 3];
        cfg.w_change = 0.1;
        cfg.solver = solver;
        let mut qp = QpAllocator::new(g.clone(), cfg).unwrap();
        let mut k = 0_u32;
        c.bench_function(&format!("qp_warm_3_azimuths{suffix}"), |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let s = f64::from(k % 100) * 0.01;
                black_box(qp.allocate(&Vector3::new(5.0 + s, 2.0 - s, 1.0)).unwrap());
            });
        });

        let mut qp6 = qp6_allocator(solver);
        c.bench_function(&format!("qp_warm_6_azimuths{suffix}"), |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let s = f64::from(k % 100) * 1e3;
                black_box(qp6.allocate(&Vector3::new(2e5 + s, 1e5 - s, 1e6)).unwrap());
            });
        });

        // supply vessel, six fixed-direction thrusters (fdi::config, Table 4.1) with the pairs of
        // eq 4.7, thrust rate limits and a change penalty: issue 6 target <= 50 us
        let sc = supply_six_thrusters();
        let mut fcfg = FixedQpConfig::new(DMatrix::from_fn(3, 6, |r, i| sc.t_bar[(r, i)]), &sc.u_min, &sc.u_max, 0.1);
        fcfg.pairs = PAIRS.to_vec();
        fcfg.rate_max = vec![2e5; 6];
        fcfg.w_change = 0.1;
        fcfg.solver = solver;
        let mut fqp = FixedQpAllocator::new(fcfg).unwrap();
        c.bench_function(&format!("qp_warm_6_thrusters_supply{suffix}"), |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let s = f64::from(k % 100) * 1e3;
                black_box(fqp.allocate(&Vector3::new(2e5 + s, 5e4 - 0.5 * s, 1e6 + 10.0 * s)).unwrap());
            });
        });
    }
}

/// Six azimuths (supply-vessel scale) with rate limits and a change penalty.
fn qp6_allocator(solver: QpSolver) -> QpAllocator {
    let g6 = AzimuthGeometry::new(&[-30.0, -30.0, -10.0, 10.0, 30.0, 30.0], &[-8.0, 8.0, 0.0, 0.0, -3.0, 3.0]).unwrap();
    let mut cfg6 = QpConfig::new(&[2e5; 6], 0.1);
    cfg6.rate_max = vec![0.2; 6];
    cfg6.w_change = 0.1;
    cfg6.solver = solver;
    QpAllocator::new(g6, cfg6).unwrap()
}

/// One full DP control cycle (issue 21 target <= 40 us): the 21-state supply EKF (predict with
/// the LF discretisation of the step, update), the DTVSC law on the estimate, and the QP
/// allocation over six azimuths (active set).
fn bench_dp_cycle(c: &mut Criterion) {
    let v = Vessel3::supply().unwrap();
    let mut ekf = ekf_supply_n21();
    let cfg = DtvscConfig {
        m: *v.M(),
        d: v.linearised_damping(),
        h: 0.2,
        lambda1: Vector3::repeat(-0.5),
        lambda2: Vector3::repeat(0.06),
        lambda_u: Vector3::repeat(0.5),
        gamma: Vector3::repeat(1e-3),
        integral: IntegralMode::Velocity(Vector3::repeat(0.1)),
    };
    let mut ctl = Dtvsc::new(cfg).unwrap();
    let mut qp6 = qp6_allocator(QpSolver::ActiveSet);
    let mut u = [0.0; 6];
    let mut k = 0_u32;
    let nu_star = Vector3::new(0.1, 0.0, 0.0);
    c.bench_function("dp_cycle_ekf21_dtvsc_qp6", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let z = [0.3 * f64::from(k % 7), -0.2, 0.001];
            black_box(ekf.step(&u, &z, &[true, true, true]).unwrap());
            // the law's input depends on the estimate (LF position, scaled down so that the law stays
            // in its linear regime on this synthetic measurement sequence)
            let eta = ekf.eta_lf();
            let nu = eta.map(|e| e.clamp(-0.5, 0.5)) * 1e-3 + Vector3::new(0.3, -0.1, 0.01) * 1e-3 * f64::from(k % 5);
            let tau = ctl.step(&nu, &nu_star, 0.2, &Vector3::zeros()).unwrap().tau;
            let out = qp6.allocate(&tau).unwrap();
            for (ui, fi) in u.iter_mut().zip(out.f.iter()) {
                *ui = *fi * 1e-3;
            }
            black_box(out.f[0])
        });
    });
}

/// Full thesis Ch. 5 case (2000 s, plant 100 Hz, control and EKF 10 Hz, dynamic allocation):
/// issue 6 target <= 0.2 s.
fn bench_case(c: &mut Criterion) {
    let mut g = c.benchmark_group("cs3_case");
    g.sample_size(10);
    for law in ["dtvsc", "pid"] {
        let opts = Cs3Options::new(1, law, 1);
        g.bench_function(format!("cs3_case1_2000s_ekf_dynamic_{law}"), |b| {
            b.iter(|| black_box(run_case(&opts).unwrap()));
        });
    }
    // same case with the EKF's opt-in reuse of the LF discretisation (tolerance 1e-3)
    let opts = Cs3Options::new(1, "dtvsc", 1);
    g.bench_function("cs3_case1_2000s_ekf_dynamic_dtvsc_redisc1e-3", |b| {
        b.iter(|| {
            let v = Vessel3::cybership3().unwrap();
            let h = opts.control_dt;
            let mut ekf = ekf_spec_for_case(1).unwrap().build(&v, h).unwrap();
            ekf.set_rediscretise_tolerance(1e-3).unwrap();
            let law = law_spec("dtvsc", Some(&DtvscDesign::default())).unwrap().build(&v, h).unwrap();
            let bank = ThrusterBank::cybership3().unwrap();
            let alloc = allocation_spec("dynamic").unwrap().build(bank.specs(), h).unwrap();
            let reference =
                ReferenceFilter::new(&Vector3::repeat(0.05), &Vector3::repeat(1.0), h, None, &Vector3::zeros())
                    .unwrap();
            let sys = DpSystem::new(law, alloc, Estimator::Ekf(Box::new(ekf)), Some(reference), 3).unwrap();
            black_box(run_case_with(&opts, sys).unwrap());
        });
    });
    g.finish();
}

criterion_group!(benches, bench_ekf, bench_dtvsc, bench_alloc, bench_dp_cycle, bench_case);
criterion_main!(benches);
