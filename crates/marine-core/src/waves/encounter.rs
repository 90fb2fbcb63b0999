//! Encounter frequency and encounter spectrum for a vessel moving through waves (thesis Sec 2.3.2,
//! eqs 2.17-2.22).
//!
//! Angles: `chi` is the encounter angle of Fig 2.8, rad: 0 = following seas (waves travel in
//! the ship's direction), pi/2 = beam, pi = head seas; `chi = beta - psi` with `beta` the wave
//! propagation direction and `psi` the heading. `u` is the forward speed, m/s.
//!
//! Eq (2.19) is used with `/g` (eq 2.16 prints `/(2g)`: typo, §8 #1).

use crate::G;
use crate::error::{Result, check};

/// Encounter frequency `w_e = w - w^2 U cos(chi)/g`, rad/s (eq 2.19), signed: negative for
/// `w > g/(U cos chi)` in following seas, where the ship overtakes the (slower) waves.
#[inline]
pub fn encounter_frequency(omega: f64, u: f64, chi: f64) -> f64 {
    omega - omega * omega * u * chi.cos() / G
}

/// Jacobian `d w_e / d w = 1 - 2 w U cos(chi)/g` (eq 2.21).
#[inline]
pub fn encounter_jacobian(omega: f64, u: f64, chi: f64) -> f64 {
    1.0 - 2.0 * omega * u * chi.cos() / G
}

/// Wave frequency `w* = g/(2 U cos chi)` where the Jacobian vanishes (only for `U cos chi > 0`,
/// following / quartering seas), rad/s; `None` otherwise.
pub fn singular_frequency(u: f64, chi: f64) -> Option<f64> {
    let uc = u * chi.cos();
    (uc > 0.0 && uc.is_finite()).then(|| G / (2.0 * uc))
}

/// Largest encounter frequency `w_e(w*) = g/(4 U cos chi)` reached at the singular point, rad/s;
/// `None` when `U cos chi <= 0` (then `w_e` grows without bound).
pub fn max_encounter_frequency(u: f64, chi: f64) -> Option<f64> {
    singular_frequency(u, chi).map(|ws| 0.5 * ws)
}

/// Every wave frequency `w > 0` with `|w_e(w)| = |omega_e|` (eq 2.19 inverted), sorted
/// ascending. Up to three roots for following seas (Fig 2.9), one for head/beam seas.
pub fn wave_frequencies(omega_e: f64, u: f64, chi: f64) -> Result<Vec<f64>> {
    check::finite("omega_e", omega_e)?;
    check::finite("u", u)?;
    check::finite("chi", chi)?;
    let we = omega_e.abs();
    let a = u * chi.cos() / G;
    let mut roots = Vec::with_capacity(4);
    // |U cos chi| < 1e-13 m/s (e.g. cos(pi/2) = 6e-17 in floating point): treat as beam seas
    if a.abs() < 1e-14 {
        if we > 0.0 {
            roots.push(we);
        }
        return Ok(roots);
    }
    // a w^2 - w + c = 0 for c = +we (w_e = we) and c = -we (w_e = -we)
    for c in [we, -we] {
        let disc = 1.0 - 4.0 * a * c;
        if disc < 0.0 {
            continue;
        }
        let sq = disc.sqrt();
        // numerically stable pair: q = (1 + sq)/2, roots q/a and c/q
        let q = 0.5 * (1.0 + sq);
        for w in [q / a, c / q] {
            if w > 0.0 && w.is_finite() && !roots.iter().any(|&r: &f64| (r - w).abs() <= 1e-12 * w) {
                roots.push(w);
            }
        }
    }
    roots.sort_by(f64::total_cmp);
    Ok(roots)
}

/// An encounter spectrum mapped pairwise from a wave-frequency grid (eq 2.22).
#[derive(Debug, Clone, PartialEq)]
pub struct EncounterSpectrum {
    /// Wave frequencies of the grid, rad/s.
    pub omega: Vec<f64>,
    /// Signed encounter frequencies `w_e(omega_i)`, rad/s.
    pub omega_e: Vec<f64>,
    /// `S_e = S(omega_i)/|1 - 2 omega_i U cos chi/g|`, m^2 s; `+inf` where the Jacobian is
    /// exactly zero (see `singular`).
    pub density: Vec<f64>,
    /// `true` where `|jacobian| < jacobian_floor` (the density there is not usable).
    pub singular: Vec<bool>,
    /// `w* = g/(2 U cos chi)` when it exists, rad/s.
    pub singular_frequency: Option<f64>,
}

/// The `jacobian_floor` of [`encounter_spectrum`] when none is given.
pub const JACOBIAN_FLOOR: f64 = 1e-6;

/// Maps `s_omega = S(omega_i)` (any spectrum sampled on `omega`) onto encounter frequencies
/// pairwise, as Sec 3.1.2 recommends (compute on the wave-frequency grid, map the frequencies).
/// Points with `|d w_e/d w| < jacobian_floor` are flagged in `singular`.
pub fn encounter_spectrum(
    omega: &[f64],
    s_omega: &[f64],
    u: f64,
    chi: f64,
    jacobian_floor: f64,
) -> Result<EncounterSpectrum> {
    check::all_finite("omega", omega)?;
    check::len("s_omega", s_omega.len(), omega.len())?;
    check::all_finite("s_omega", s_omega)?;
    check::finite("u", u)?;
    check::finite("chi", chi)?;
    check::non_negative("jacobian_floor", jacobian_floor)?;
    let mut omega_e = Vec::with_capacity(omega.len());
    let mut density = Vec::with_capacity(omega.len());
    let mut singular = Vec::with_capacity(omega.len());
    for (&w, &s) in omega.iter().zip(s_omega) {
        let j = encounter_jacobian(w, u, chi).abs();
        omega_e.push(encounter_frequency(w, u, chi));
        density.push(if j == 0.0 { f64::INFINITY } else { s / j });
        singular.push(j < jacobian_floor || j == 0.0);
    }
    Ok(EncounterSpectrum {
        omega: omega.to_vec(),
        omega_e,
        density,
        singular,
        singular_frequency: singular_frequency(u, chi),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::Spectrum;

    const KN: f64 = 1852.0 / 3600.0;

    #[test]
    fn singular_point_15kn_45deg() {
        let u = 15.0 * KN;
        let chi = 45f64.to_radians();
        // w* = g/(2 U cos chi), independent arithmetic
        assert!((singular_frequency(u, chi).unwrap() - 0.89893).abs() < 5e-6);
        assert!((max_encounter_frequency(u, chi).unwrap() - 0.44946).abs() < 5e-6);
        let ws = singular_frequency(u, chi).unwrap();
        assert!(encounter_jacobian(ws, u, chi).abs() < 1e-15);
        assert!((encounter_frequency(ws, u, chi) - 0.5 * ws).abs() < 1e-15);
        assert!(singular_frequency(u, 120f64.to_radians()).is_none());
    }

    #[test]
    fn fig3_11_check() {
        // spec §1.7: w_p(T1 = 7.5) = 0.64652, U = 7, chi = 135 deg -> 0.85742
        let we = encounter_frequency(0.64652, 7.0, 135f64.to_radians());
        assert!((we - 0.85742).abs() < 1e-5, "{we}");
    }

    #[test]
    fn inverse_is_multivalued_and_consistent() {
        let (u, chi) = (10.0, 0.3);
        let ws = singular_frequency(u, chi).unwrap();
        let we = 0.3 * ws;
        let roots = wave_frequencies(we, u, chi).unwrap();
        assert_eq!(roots.len(), 3, "{roots:?}");
        for w in &roots {
            assert!((encounter_frequency(*w, u, chi).abs() - we).abs() < 1e-12);
        }
        // above the maximum only the overtaking branch (w_e < 0) remains
        let roots = wave_frequencies(0.6 * ws, u, chi).unwrap();
        assert_eq!(roots.len(), 1);
        // head seas: a single root, beam seas: identity
        assert_eq!(wave_frequencies(0.8, 7.0, 3.0).unwrap().len(), 1);
        assert_eq!(wave_frequencies(0.8, 7.0, std::f64::consts::FRAC_PI_2).unwrap(), vec![0.8]);
    }

    #[test]
    fn energy_is_conserved_by_the_pairwise_map() {
        // change of variables: int S_e dw_e = int S dw over a band below w*
        let s = Spectrum::mpm_t1(2.0, 8.0).unwrap();
        let (u, chi) = (6.0, 0.5);
        let ws = singular_frequency(u, chi).unwrap();
        let n = 20001;
        let omega: Vec<f64> = (0..n).map(|i| 0.2 + (0.95 * ws - 0.2) * f64::from(i) / f64::from(n - 1)).collect();
        let so = s.densities(&omega);
        let e = encounter_spectrum(&omega, &so, u, chi, 1e-9).unwrap();
        let trap = |x: &[f64], y: &[f64]| -> f64 {
            x.windows(2).zip(y.windows(2)).map(|(a, b)| 0.5 * (b[0] + b[1]) * (a[1] - a[0])).sum()
        };
        let m_e = trap(&e.omega_e, &e.density);
        let m_w = trap(&omega, &so);
        assert!((m_e / m_w - 1.0).abs() < 1e-6, "{m_e} {m_w}");
        assert!(e.singular.iter().all(|s| !s));
    }
}
