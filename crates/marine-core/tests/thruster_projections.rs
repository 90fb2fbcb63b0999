//! One thruster description, three projections: the plant's `ThrusterSpec` seen by the
//! allocation (`AzimuthGeometry::of`), the FDI model (`ThrusterConfig::of`) and the static
//! capability analysis (`CapThruster::of`). Each projection must say the same thing about the
//! thruster as the plant's own configuration matrix `T(alpha)` (eqs 4.5-4.6, 5.1). These checks
//! cross layers (blocks and analyses against physics), so they live here and not in a module's
//! test section (a lower layer's tests do not import a higher layer).

use marine_core::actuator::ThrusterBank;
use marine_core::alloc::AzimuthGeometry;
use marine_core::alloc::{FixedQpAllocator, FixedQpConfig};
use marine_core::capability::{CapThruster, ForceSet};
use marine_core::fdi::reconfig::Reconfigurator;
use marine_core::fdi::{PAIRS, ThrusterConfig, supply_six_thrusters};
use marine_core::vessel::catalogue::SUPPLY_ALPHA_DEG;
use nalgebra::{DMatrix, Vector3};

fn supply_bank() -> ThrusterBank {
    ThrusterBank::supply_table_4_1(SUPPLY_ALPHA_DEG[4].to_radians(), SUPPLY_ALPHA_DEG[5].to_radians()).unwrap()
}

#[test]
fn fdi_model_is_the_plant_configuration_matrix() {
    // Table 4.1 once: the FDI T_bar and limits are those of the simulated bank, bit for bit
    let bank = supply_bank();
    let c = supply_six_thrusters();
    let t = bank.configuration_matrix();
    for r in 0..3 {
        for i in 0..6 {
            assert_eq!(c.t_bar[(r, i)].to_bits(), t[(r, i)].to_bits(), "({r}, {i})");
        }
    }
    for (i, s) in bank.specs().iter().enumerate() {
        assert_eq!((c.u_min[i], c.u_max[i]), (s.f_min, s.f_max), "thruster {i}");
    }
    // a free azimuth has no constant T_bar column: the FDI projection refuses it
    let cs3 = ThrusterBank::cybership3().unwrap();
    let mut specs = bank.specs().to_vec();
    specs[5] = cs3.specs()[0].clone();
    assert!(ThrusterConfig::of(&specs).is_err());
}

#[test]
fn capability_segments_are_the_configuration_columns() {
    // a fixed thruster's attainable set is f * (T_1i, T_2i), f in [f_min, f_max]
    let bank = supply_bank();
    let t = bank.configuration_matrix();
    for (i, s) in bank.specs().iter().enumerate() {
        let cap = CapThruster::of(s);
        let ForceSet::Fixed { f_min, f_max, .. } = *cap.set() else { panic!("thruster {i} is fixed") };
        assert_eq!((f_min, f_max), (s.f_min, s.f_max));
        assert_eq!(cap.position(), (s.l_x, s.l_y));
        for f in [f_min, 0.5 * (f_min + f_max), f_max] {
            assert!(cap.attainable(f * t[(0, i)], f * t[(1, i)], 1e-9 * f_max), "thruster {i}, f = {f}");
        }
        let over = 1.01 * f_max;
        assert!(!cap.attainable(over * t[(0, i)], over * t[(1, i)], 1e-9 * f_max), "thruster {i}");
    }
    // a free azimuth is a disc of radius f_max
    for s in ThrusterBank::cybership3().unwrap().specs() {
        let cap = CapThruster::of(s);
        assert!(matches!(cap.set(), ForceSet::Azimuth { f_max, .. } if *f_max == s.f_max));
        for a in [0.0, 2.0, 4.0] {
            let (sn, cs) = f64::sin_cos(a);
            assert!(cap.attainable(s.f_max * cs, s.f_max * sn, 1e-12));
        }
    }
}

#[test]
fn allocation_geometry_rebuilds_the_plant_matrix_at_any_angle() {
    // T(alpha) = A B(alpha) (eqs 5.1-5.3) with A from the allocation projection
    let mut bank = ThrusterBank::cybership3().unwrap();
    let g = AzimuthGeometry::of(bank.specs()).unwrap();
    let alpha = [0.4, -2.1, 3.0];
    let f: Vec<f64> = vec![0.0; 3];
    bank.set_state(&f, &alpha).unwrap();
    let t = g.t_matrix(&alpha).unwrap();
    let ab = g.a_matrix() * g.b_matrix(&alpha).unwrap();
    let plant = bank.configuration_matrix();
    for r in 0..3 {
        for i in 0..3 {
            assert!((t[(r, i)] - plant[(r, i)]).abs() <= 1e-15 * (1.0 + plant[(r, i)].abs()), "({r}, {i})");
            assert!((ab[(r, i)] - plant[(r, i)]).abs() <= 1e-15 * (1.0 + plant[(r, i)].abs()), "({r}, {i})");
        }
    }
}

#[test]
fn fixed_qp_with_pairs_equals_the_reconfigurator_nominal_law() {
    // the allocator of alloc/ and the FDI nominal allocation c0 (eq 4.7, fdi::reconfig) solve the
    // same pair-constrained problem on the same projection: same thrusts where the demand is met
    let c = supply_six_thrusters();
    let t = DMatrix::from_fn(3, 6, |r, i| c.t_bar[(r, i)]);
    let mut cfg = FixedQpConfig::new(t, &c.u_min, &c.u_max, 0.1);
    cfg.pairs = PAIRS.to_vec();
    let mut a = FixedQpAllocator::new(cfg).unwrap();
    let law = Reconfigurator::new(c.clone(), 10.0).unwrap();
    for tau in [Vector3::new(2e5, 5e4, 1e6), Vector3::new(-1e5, 1e5, -3e6), Vector3::new(3e5, -8e4, 2e6)] {
        let out = a.allocate(&tau).unwrap().clone();
        let c0 = law.allocate(&tau, None).unwrap();
        assert!(c0.exact);
        for i in 0..6 {
            assert!((out.u[i] - c0.u[i]).abs() <= 1e-9 * c.u_max[i], "thruster {i}: {} vs {}", out.u[i], c0.u[i]);
        }
    }
}
