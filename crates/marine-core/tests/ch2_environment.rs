//! Thesis Ch. 2 (the ocean environment) through the public API: the ITTC / modified
//! Pierson-Moskowitz spectrum (eq 2.7) and its slope spectrum (eq 2.8) for the thesis' sea states,
//! the WMO codes of Table 2.2, a seeded sum-of-sinusoids realisation (eqs 2.9-2.15) and the
//! encounter frequency (eqs 2.17-2.22).
//!
//! Reference values: THESIS_SPEC.md §1.3, an independent recomputation of eq 2.7 at each sea state
//! the thesis uses (printed to 5-6 significant digits, so the tolerance is half a unit of the last
//! printed digit), and closed forms.

use marine_core::waves::synthesis::{Discretisation, SynthesisOptions, WaveField};
use marine_core::waves::wmo::sea_state_code;
use marine_core::waves::{Spectrum, encounter_frequency, encounter_jacobian, singular_frequency, wave_frequencies};

/// (case, Hs m, T1 s) -> (A, B, w_p, S(w_p), slope peak w, S_slope(peak), Tz, Tp, WMO code).
type Row = (&'static str, f64, f64, [f64; 8], u8);

/// THESIS_SPEC.md §1.3, "Reference values".
const SPEC_1_3: [Row; 5] = [
    ("Fig 2.6", 2.5, 8.0, [0.263596, 0.168701, 0.60611, 0.92323, 0.90635, 2.3536e-3, 7.3640, 10.3664], 5),
    ("Figs 3.3a/3.4", 1.0, 7.5, [0.0545975, 0.218390, 0.64652, 0.138485, 0.96677, 4.5702e-4, 6.9037, 9.7185], 3),
    ("Fig 3.3b", 1.0, 10.0, [0.017275, 0.0691, 0.48489, 0.184646, 0.72508, 1.9281e-4, 9.2050, 12.9580], 3),
    ("FRD sea state 3", 0.3, 6.0, [0.0119965, 0.533179, 0.80815, 0.00997088, 1.20846, 8.0336e-5, 5.5230, 7.7748], 2),
    ("FRD sea state 5", 2.5, 7.5, [0.341235, 0.218390, 0.64652, 0.865528, 0.96677, 2.8564e-3, 6.9037, 9.7185], 5),
];

/// Half a unit in the last of `digits` significant digits of `x`, relative (the printed rounding).
fn printed(x: f64, digits: i32) -> f64 {
    0.5 * 10f64.powi(x.abs().log10().floor() as i32 - digits + 1) / x.abs()
}

fn close(what: &str, got: f64, want: f64, rel: f64) {
    assert!((got - want).abs() <= rel * want.abs(), "{what}: {got} vs {want} (rel tol {rel:e})");
}

#[test]
fn mpm_spectrum_of_every_thesis_sea_state_matches_the_spec_table() {
    for (case, hs, t1, r, code) in SPEC_1_3 {
        let s = Spectrum::mpm_t1(hs, t1).unwrap();
        let (a, b) = s.mpm_coefficients().unwrap();
        // the table prints 6 significant digits for A, B, S, and 5 for frequencies and periods
        close(&format!("{case} A"), a, r[0], printed(r[0], 5));
        close(&format!("{case} B"), b, r[1], printed(r[1], 5));
        close(&format!("{case} w_p"), s.peak_frequency(), r[2], printed(r[2], 5));
        close(&format!("{case} S(w_p)"), s.density(s.peak_frequency()), r[3], printed(r[3], 5));
        close(&format!("{case} slope peak"), s.slope_peak_frequency(), r[4], printed(r[4], 5));
        close(&format!("{case} S_slope(peak)"), s.slope_density(s.slope_peak_frequency()), r[5], printed(r[5], 5));
        close(&format!("{case} Tz"), s.zero_crossing_period().unwrap(), r[6], printed(r[6], 5));
        close(&format!("{case} Tp"), s.peak_period(), r[7], printed(r[7], 5));
        // m0 = Hs^2/16 exactly for eq 2.7 (2764 = 16 x 172.75); the quadrature is good to ~1e-8
        close(&format!("{case} m0"), s.moment(0).unwrap(), hs * hs / 16.0, 1e-7);
        // Table 2.2, lower-inclusive intervals (§8 #9: the thesis' "sea state 3" at 0.3 m is code 2)
        assert_eq!(sea_state_code(hs).unwrap().code, code, "{case}");
    }
}

#[test]
fn a_seeded_realisation_has_the_variance_of_its_components_and_of_the_spectrum() {
    // eq 2.14: the elevation of N components has variance sum a_k^2 / 2; with 400 random-in-band
    // frequencies on [0.2, 3] rad/s that variance is the band's m0 up to the band sampling
    let s = Spectrum::mpm_t1(2.5, 8.0).unwrap();
    let o = SynthesisOptions {
        n_components: 400,
        omega_min: 0.2,
        omega_max: 3.0,
        discretisation: Discretisation::RandomInBand,
        beta: 0.0,
        spreading: None,
        seed: 7,
    };
    let f = WaveField::new(&s, &o).unwrap();
    let comp: f64 = f.amplitude().iter().map(|a| 0.5 * a * a).sum();
    close("variance", f.variance(), comp, 1e-12);
    let band = s.moment_band(0, 0.2, 3.0).unwrap();
    // random-in-band sampling of a smooth spectrum: a few per cent at N = 400
    close("variance vs band m0", comp, band, 0.05);
    // the time average over one long record approaches that variance (ergodic for distinct frequencies)
    let (dt, n) = (0.5, 40_000);
    let mean_sq = (0..n).map(|k| f.elevation(0.0, 0.0, f64::from(k) * dt).powi(2)).sum::<f64>() / f64::from(n);
    close("time-average variance", mean_sq, comp, 0.03);
    // same seed, same field; another seed, another field
    assert_eq!(WaveField::new(&s, &o).unwrap(), f);
    assert_ne!(WaveField::new(&s, &SynthesisOptions { seed: 8, ..o }).unwrap(), f);
}

#[test]
fn encounter_frequency_follows_eqs_2_19_to_2_21() {
    let g = marine_core::G;
    let u = 15.0 * 1852.0 / 3600.0; // 15 kn, Ch. 3
    // head seas (chi = pi): w_e = w + w^2 U / g, never singular
    for w in [0.3, 0.7, 1.2] {
        close("head seas", encounter_frequency(w, u, std::f64::consts::PI), w + w * w * u / g, 1e-15);
    }
    assert!(singular_frequency(u, std::f64::consts::PI).is_none());
    // following seas: d w_e / d w = 0 at w* = g / (2 U), where w_e peaks at g / (4 U) (Fig 2.9)
    let ws = singular_frequency(u, 0.0).unwrap();
    close("w*", ws, g / (2.0 * u), 1e-15);
    assert!(encounter_jacobian(ws, u, 0.0).abs() < 1e-14);
    close("w_e(w*)", encounter_frequency(ws, u, 0.0), g / (4.0 * u), 1e-14);
    // below the peak, one encounter frequency comes from up to three wave frequencies (Fig 2.9)
    let we = 0.5 * g / (4.0 * u);
    let ws3 = wave_frequencies(we, u, 0.0).unwrap();
    assert_eq!(ws3.len(), 3, "{ws3:?}");
    for w in ws3 {
        close("inverse", encounter_frequency(w, u, 0.0).abs(), we, 1e-12);
    }
}
