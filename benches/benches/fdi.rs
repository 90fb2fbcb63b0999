//! Per-sample cost of the FDI chain (parity + Luenberger residuals, 4 two-sided CUSUMs,
//! isolation) and of one reconfiguration law. Target: chain step <= 2 us.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use marine_core::fdi::{self, CusumParams, FaultKind, FdiChain, FdiChainConfig, Reconfigurator, Thrust, ThrusterFault};
use nalgebra::{Matrix3, Vector3};

#[allow(non_snake_case)]
fn supply_md() -> (Matrix3<f64>, Matrix3<f64>) {
    let M = Matrix3::new(6764400.0, 0.0, 0.0, 0.0, 11341200.0, -34015680.0, 0.0, -34015680.0, 4452378192.0);
    let D = Matrix3::new(77071.05, 0.0, 0.0, 0.0, 254678.9, -2034159.1, 0.0, -672584.9, 385007267.6);
    (M, D)
}

fn bench_fdi(c: &mut Criterion) {
    let (m, d) = supply_md();
    let cfg = fdi::supply_six_thrusters();
    let p = CusumParams { mu0: 0.0, sigma: 1e3, nu: 2e4, h: 10.0 };
    let chain_cfg = FdiChainConfig {
        a: 0.5,
        lambda: [0.2, 0.2, 0.2],
        h: 0.1,
        psa: [p, p, CusumParams { sigma: 2e4, nu: 2e5, ..p }],
        leu: CusumParams { mu0: 0.0, sigma: 2e-6, nu: 5e-5, h: 10.0 },
        window: 50,
        yaw_scale_m: 10.0,
        max_sine: 0.25,
        leu_reading: fdi::LeuReading::Normalised,
    };
    let mut chain = FdiChain::new(&m, &d, &cfg.t_bar, &chain_cfg).unwrap();
    let u = Thrust::from_element(5e4);
    let mut k = 0.0_f64;
    c.bench_function("fdi_chain_step", |b| {
        b.iter(|| {
            k += 1.0;
            let nu = Vector3::new(0.1 + 1e-6 * k.sin(), -0.05, 1e-3);
            black_box(chain.step(black_box(&nu), black_box(&u)).unwrap())
        });
    });
    let rec = Reconfigurator::new(cfg, 76.2).unwrap();
    let tau = Vector3::new(1e5, -5e4, 2e6);
    let fault = Some(ThrusterFault { index: 4, kind: FaultKind::Loss });
    c.bench_function("fdi_reconfig_allocate_exact", |b| {
        b.iter(|| black_box(rec.allocate(black_box(&tau), fault).unwrap()));
    });
    let big = Vector3::new(2e6, 1e6, 5e7);
    c.bench_function("fdi_reconfig_allocate_saturated", |b| {
        b.iter(|| black_box(rec.allocate(black_box(&big), fault).unwrap()));
    });
}

criterion_group!(benches, bench_fdi);
criterion_main!(benches);
