//! Thesis Ch. 3 (roll motion of the naval vessel in a seaway) through the public API: the sea
//! state of Figs 3.3a/3.4 (MPM, Hs = 1 m, T1 = 7.5 s, eq 2.7), the linear roll model at 15 kn
//! (w0 = 0.957 rad/s, spec §8 #5; zeta from Table 3.1), the roll RAO per unit wave slope (eq 3.16)
//! seen at the encounter frequency (eq 2.19), the roll spectrum (eq 3.18) and a time-domain
//! realisation of the same sea (eq 3.19).
//!
//! References: Fig 3.4's roll RMS values (1.4475 / 2.7346 / 1.1721 deg at 45 / 90 / 135 deg),
//! the RHP zero of the rudder-to-roll response quoted in Sec 3.1.4 (q1 = 0.1794 rad/s, reached
//! with the rudder depth z_r = 2.97 m, §8 #10), and the variance of a sum of sinusoids (eq 2.14).

use marine_core::naval::{FinGeometry, NavalParams, ReducedModel, RudderGeometry, rudder_to_roll};
use marine_core::seakeeping::{KNOT, RollWaveResponse, roll_spectrum, zeta_from_speed};
use marine_core::waves::Spectrum;

const U: f64 = 15.0 * KNOT;
const W0: f64 = 0.957;
/// The wave-frequency band of the roll analyses, rad/s (the cut-off is `marine.seakeeping.WAVE_OMEGA_MAX`).
const BAND: (f64, f64, usize) = (0.05, 2.5, 1000);

fn grid() -> Vec<f64> {
    let (lo, hi, n) = BAND;
    (0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64).collect()
}

/// Roll variance `int |R|^2 S_slope dw` (trapezoid on the band), rad^2.
fn spectral_variance(chi: f64) -> f64 {
    let w = grid();
    let s = Spectrum::mpm_t1(1.0, 7.5).unwrap();
    let s_elev: Vec<f64> = w.iter().map(|&x| s.density(x)).collect();
    let (_, s_phi, _) = roll_spectrum(&w, &s_elev, chi, U, W0, zeta_from_speed(U).unwrap()).unwrap();
    let dw = w[1] - w[0];
    dw * (s_phi.iter().sum::<f64>() - 0.5 * (s_phi[0] + s_phi[s_phi.len() - 1]))
}

#[test]
fn roll_rms_of_the_fig_3_4_sea_is_the_thesis_value() {
    // The thesis' numbers come from 200 s records; the expected (spectral) RMS is within 0.6 %
    // of them at every angle (1.4414 / 2.7335 / 1.1791 deg), which a 2 % tolerance states.
    for (chi_deg, thesis) in [(45.0f64, 1.4475), (90.0, 2.7346), (135.0, 1.1721)] {
        let rms = spectral_variance(chi_deg.to_radians()).sqrt().to_degrees();
        assert!((rms - thesis).abs() <= 0.02 * thesis, "chi {chi_deg}: {rms} deg vs {thesis} deg");
    }
    // beam seas roll most, as in Fig 3.3a
    assert!(spectral_variance(90f64.to_radians()) > spectral_variance(45f64.to_radians()));
}

#[test]
fn a_time_domain_realisation_over_one_period_has_the_discrete_spectral_variance() {
    // eq 3.19 with N components w_k = k dw of amplitude sqrt(2 S dw): in beam seas (w_e = w) the
    // record repeats after T = 2 pi / dw, and the mean of phi^2 over n equal steps of one period
    // is exactly (a trigonometric polynomial of degree 2N < n) the sum of the component variances
    // |R_k|^2 alpha_k^2 / 2 = dw sum |R_k|^2 S_slope(w_k) of eq 3.18: equal to rounding.
    let (n_comp, w_max) = (1000usize, 2.5);
    let dw = w_max / n_comp as f64;
    let w: Vec<f64> = (1..=n_comp).map(|k| k as f64 * dw).collect();
    let s = Spectrum::mpm_t1(1.0, 7.5).unwrap();
    let s_elev: Vec<f64> = w.iter().map(|&x| s.density(x)).collect();
    let amp: Vec<f64> = s_elev.iter().map(|&d| (2.0 * d * dw).sqrt()).collect();
    // deterministic, well-spread phases (golden-ratio sequence): no random source needed
    let eps: Vec<f64> =
        (0..n_comp).map(|k| std::f64::consts::TAU * ((k as f64 * 0.618_033_988_749_895) % 1.0)).collect();
    let (chi, zeta) = (90f64.to_radians(), zeta_from_speed(U).unwrap());
    let (_, s_phi, _) = roll_spectrum(&w, &s_elev, chi, U, W0, zeta).unwrap();
    let var_s = dw * s_phi.iter().sum::<f64>();
    let mut roll = RollWaveResponse::new(&w, &amp, &eps, W0, zeta, chi, U).unwrap();
    let n = 10_000;
    let h = std::f64::consts::TAU / dw / n as f64;
    let phi = roll.time_series(h, &vec![chi; n], &vec![U; n]).unwrap();
    let var_t = phi.iter().map(|p| p * p).sum::<f64>() / n as f64;
    assert!((var_t - var_s).abs() <= 1e-9 * var_s, "time {var_t:e} vs spectral {var_s:e}");
    // and the band's discrete variance is the Fig 3.4 beam-sea value (2 % as above)
    assert!((var_s.sqrt().to_degrees() - 2.7346).abs() <= 0.02 * 2.7346, "{}", var_s.sqrt().to_degrees());
}

#[test]
fn rudder_to_roll_has_the_thesis_rhp_zero_at_15_kn() {
    // Sec 3.1.4: q1 = 0.1794 rad/s; with the MSS naval vessel this needs z_r = 2.97 m (§8 #10),
    // printed to 3 digits, so q1 is reproduced to the 2e-4 that rounding of z_r allows
    let rud = RudderGeometry { z_r: 2.97, ..RudderGeometry::default() };
    let m = ReducedModel::new(NavalParams::default(), U, rud, FinGeometry::default()).unwrap();
    let q1 = rudder_to_roll(&m).unwrap().rhp_zero().unwrap();
    assert!((q1 - 0.1794).abs() < 2e-4, "q1 = {q1}");
}
