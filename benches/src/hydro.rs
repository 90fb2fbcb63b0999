//! Shared inputs of the benchmarks and instruction-count drivers: the synthetic hydrodynamic
//! database of the BEM-import vessel (issue 18), its Cummins vessel and the wave loads of the
//! `1000s_20Hz_100_components` case.

use marine_core::hydro::{
    CumminsOptions, CumminsVessel, FitOptions, FluidMemory, HydroData, HydroInput, MassProperties, Tolerances,
    WaveLoads,
};
use marine_core::waves::{Discretisation, JonswapNormalisation, Outside, Spectrum, SynthesisOptions, WaveField};
use nalgebra::{Complex, Matrix3, Matrix6, Vector3, Vector6};

/// The validated 80-frequency x 12-heading [`database`] and its Cummins vessel (default fit).
pub fn cummins_vessel() -> (HydroData, CumminsVessel) {
    let data = HydroData::new(&database(80, 12), &Tolerances::default()).unwrap();
    let fm = FluidMemory::fit(&data, &FitOptions::default()).unwrap();
    let v = CumminsVessel::new(&data, &fm, &CumminsOptions::default()).unwrap();
    (data, v)
}

/// First-order wave loads on `data` of 100 random-in-band components of a JONSWAP sea
/// (H_s = 3 m, T_p = 9 s, 0.2-2.5 rad/s, from 2.5 rad, seed 7), vessel at rest at the origin.
pub fn wave_loads(data: &HydroData) -> WaveLoads {
    let s = Spectrum::jonswap(3.0, 9.0, 3.3, 0.07, 0.09, JonswapNormalisation::Dnv).unwrap();
    let o = SynthesisOptions {
        n_components: 100,
        omega_min: 0.2,
        omega_max: 2.5,
        discretisation: Discretisation::RandomInBand,
        beta: 2.5,
        spreading: None,
        seed: 7,
    };
    let field = WaveField::new(&s, &o).unwrap();
    WaveLoads::new(data, &field, 0.0, 0.0, 0.0, Outside::Error).unwrap()
}

/// A Kramers-Kronig-consistent database: per DOF two terms c s / (s^2 + 2 z w0 s + w0^2).
pub fn database(n_omega: usize, n_heading: usize) -> HydroInput {
    let omega: Vec<f64> = (0..n_omega).map(|k| 0.05 + 3.95 * k as f64 / (n_omega - 1) as f64).collect();
    let heading: Vec<f64> = (0..n_heading).map(|k| std::f64::consts::TAU * k as f64 / n_heading as f64).collect();
    let terms = [[4e4, 1e4], [1.2e5, 3e4], [3e6, 5e5], [2e6, 6e5], [1.5e9, 3e8], [3e7, 8e6]];
    let k = |d: usize, w: f64| -> Complex<f64> {
        let s = Complex::new(0.0, w);
        let t1 = s * terms[d][0] / (s * s + s * 1.2 + 1.0);
        let t2 = s * terms[d][1] / (s * s + s * 2.0 + 5.0);
        t1 + t2
    };
    let a_inf = Vector6::new(1e6, 6e6, 8e6, 5e7, 1.5e9, 1.2e9);
    let mass = 9e6;
    let mp = MassProperties {
        mass,
        r_g: Vector3::zeros(),
        inertia_cg: Matrix3::from_diagonal(&Vector3::new(mass * 49.0, mass * 225.0, mass * 256.0)),
    };
    let mut c = Matrix6::zeros();
    c[(2, 2)] = 1025.0 * 9.81 * 1200.0;
    c[(3, 3)] = mass * 9.81 * 2.0;
    c[(4, 4)] = mass * 9.81 * 60.0;
    let mut inp = HydroInput {
        omega: omega.clone(),
        heading: heading.clone(),
        added_mass_inf: Matrix6::from_diagonal(&a_inf).iter().copied().collect(),
        hydrostatic: c.iter().copied().collect(),
        m_rb: mp.m_rb().unwrap().iter().copied().collect(),
        rho: 1025.0,
        g: 9.81,
        depth: f64::INFINITY,
        ..HydroInput::default()
    };
    for &w in &omega {
        let mut a = Matrix6::from_diagonal(&a_inf);
        let mut b = Matrix6::zeros();
        for d in 0..6 {
            a[(d, d)] += k(d, w).im / w;
            b[(d, d)] = k(d, w).re;
        }
        inp.added_mass.extend(a.iter());
        inp.damping.extend(b.iter());
        for &h in &heading {
            for d in 0..6 {
                let z = Complex::from_polar(1e6 * (-w * w / 9.81 * 4.0).exp(), h + f64::from(d as u8));
                inp.excitation_re.push(z.re);
                inp.excitation_im.push(z.im);
            }
        }
    }
    inp
}
