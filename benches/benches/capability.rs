//! Benchmark: 36-direction static capability polar with every single thruster failure
//! (target <= 2 s on one core), for an osv-like layout (2 tunnels + 2 azimuths).

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use marine_core::actuator::{ThrusterBank, ThrusterKind, ThrusterSpec};
use marine_core::capability::timedomain::Feedback;
use marine_core::capability::timedomain::{Gust, SeedStatistic, TdConfig, TdEnvironmentSpec, TimeDomain};
use marine_core::capability::{Capability, EnvRelation, EnvironmentModel, LoadTable};
use marine_core::vessel::Vessel3;
use marine_core::waves::RaoTable;
use marine_core::wind::{Blendermann, ShipType, WindModel};
use nalgebra::Vector3;

fn problem() -> Capability {
    let tunnel = |name: &str, x: f64| ThrusterSpec::fixed(name, ThrusterKind::Tunnel, x, 0.0, PI / 2.0, -3e5, 3e5, 0.0);
    let az = |name: &str, y: f64, f: f64| ThrusterSpec::azimuth(name, -41.5, y, 0.0, f, 0.0, 0.0);
    let angles: Vec<f64> = (0..72).map(|k| f64::from(k) * PI / 36.0).collect();
    let table = |cx: f64, cy: f64, cn: f64| {
        LoadTable::new(
            "t",
            angles.clone(),
            angles.iter().map(|a| -cx * a.cos()).collect(),
            angles.iter().map(|a| -cy * a.sin()).collect(),
            angles.iter().map(|a| -cn * (2.0 * a).sin()).collect(),
        )
        .unwrap()
    };
    let level: Vec<f64> = (0..13).map(f64::from).collect();
    let wind: Vec<f64> = level.iter().map(|b| 0.836 * b.powf(1.5)).collect();
    let hs = vec![0.0, 0.1, 0.2, 0.6, 1.0, 2.0, 3.0, 4.0, 5.5, 7.0, 9.0, 11.5, 14.0];
    let env = EnvironmentModel {
        wind: Some(table(93.0, 367.0, 3800.0)),
        drift: Some(table(5.6e3, 2.6e4, 0.0)),
        drift_levels: None,
        current: Some(table(4.6e3, 1.9e5, 8.7e5)),
        current_hull: None,
        current_offset: 0.0,
        relation: EnvRelation::new(level, wind, hs, vec![0.75; 13]).unwrap(),
        dynamic_allowance: 0.0,
    };
    Capability::new(&[tunnel("t1", 37.0), tunnel("t2", 35.0), az("a1", 7.0, 4.2e5), az("a2", -7.0, 6.55e5)], env)
        .unwrap()
}

fn polar_with_failures(c: &mut Criterion) {
    let cap = problem();
    let dirs: Vec<f64> = (0..36).map(|k| f64::from(k) * PI / 18.0).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut g = c.benchmark_group("capability");
    g.sample_size(10);
    g.bench_function("polar_36_dirs_intact_plus_4_single_failures_1_thread", |b| {
        b.iter(|| {
            pool.install(|| {
                for failed in [vec![], vec![0], vec![1], vec![2], vec![3]] {
                    black_box(cap.polar(&dirs, &failed, 1e-3).unwrap());
                }
            });
        });
    });
    g.finish();
}

/// Supply vessel time-domain problem with the bundled-file defaults (1200 s runs, dt 0.1 s, PID +
/// pseudo-inverse, Blendermann wind with Harris gusts (64), JONSWAP drift (64 components), WF motion).
fn time_domain() -> TimeDomain {
    let v = Vessel3::supply().unwrap();
    let th = ThrusterBank::supply_table_4_1(0.785, -0.785).unwrap().specs().to_vec();
    let wind = WindModel::Blendermann(
        Blendermann::new(ShipType::OffshoreSupplyVessel.params(), 300.0, 800.0, 76.2, 5.25, 0.0).unwrap(),
    );
    let level: Vec<f64> = (0..13).map(f64::from).collect();
    let vw: Vec<f64> = level.iter().map(|b| 0.836 * b.powf(1.5)).collect();
    let hs = vec![0.0, 0.1, 0.2, 0.6, 1.0, 2.0, 3.0, 4.0, 5.5, 7.0, 9.0, 11.5, 14.0];
    let tp: Vec<f64> = hs.iter().map(|h: &f64| (4.99 * h.sqrt()).max(1.0)).collect();
    let chi: Vec<f64> = (0..72).map(|k| f64::from(k) * PI / 36.0).collect();
    let mut coeff = Vec::new();
    for _ in 0..2 {
        for &c in &chi {
            let b = c - PI;
            coeff.extend([-0.25 * 18.8 * b.cos() * b.cos().abs(), -0.25 * 76.2 * b.sin() * b.sin().abs(), 0.0]);
        }
    }
    let env = TdEnvironmentSpec {
        wind: Some(wind),
        rho_a: 1.225,
        gust: Gust::Harris { kappa: 0.0026, length: 1800.0 },
        gust_components: 64,
        gust_band: (0.005, 0.6),
        drift: Some(RaoTable::drift(&[0.05, 5.0], &chi, 3, &coeff).unwrap()),
        drift_scale: 1025.0 * 9.81,
        wave_components: 64,
        wave_band: (0.2, 2.5),
        jonswap_gamma: 3.3,
        wf_std_per_hs: Vector3::new(0.1, 0.1, 0.002),
        wf_lambda: 0.1,
        current: true,
        cross_flow: None,
        current_offset: 0.0,
        relation: EnvRelation::new(level, vw, hs, vec![0.75; 13]).unwrap(),
        tp,
        ramp: 200.0,
    };
    let cfg = TdConfig {
        dt: 0.1,
        control_dt: 0.1,
        duration: 1200.0,
        transient: 600.0,
        decimate: 10,
        radius_limit: 5.0,
        heading_limit: 3f64.to_radians(),
        seeds: vec![1, 2],
        statistic: SeedStatistic::Worst,
        omega_n: Vector3::new(0.06, 0.06, 0.08),
        zeta: 0.9,
        feedback: Feedback::State,
        filter_time_constant: 10.0,
        ekf: false,
    };
    TimeDomain::new(v, th, env, cfg).unwrap()
}

fn time_domain_run(c: &mut Criterion) {
    let td = time_domain();
    let mut g = c.benchmark_group("capability_timedomain");
    g.sample_size(10);
    g.bench_function("one_closed_loop_run_1200s_dt0.1_supply", |b| {
        b.iter(|| black_box(td.run(PI / 2.0, 6.0, 1, false).unwrap()));
    });
    g.finish();
}

criterion_group!(benches, polar_with_failures, time_domain_run);
criterion_main!(benches);
