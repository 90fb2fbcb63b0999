//! Adaptive Gauss-Kronrod (7-15) quadrature used for spectral moments and band energies.
//!
//! Global adaptive strategy (QUADPACK `qag` style): the interval with the largest error
//! estimate `|K15 - G7|` is bisected until the summed estimate is below
//! `max(abs_tol, rel_tol |I|)`. For the smooth spectra of this module the estimate is
//! pessimistic: the true error is typically many orders below it (K15 is exact for
//! polynomials of degree 29 on every sub-interval).

use crate::error::{MarineError, Result};

/// Kronrod abscissae on [-1, 1] (non-negative half, descending; QUADPACK `qk15`).
const XGK: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.0,
];
/// Kronrod weights.
const WGK: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];
/// Gauss (7-point) weights at XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

/// One 15-point Kronrod / 7-point Gauss pair on `[a, b]`: returns (K15, |K15 - G7|).
fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let x = h * XGK[j];
        let s = f(c - x) + f(c + x);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Integral of `f` over `[a, b]` (finite, `a <= b`) to `max(abs_tol, rel_tol |I|)`.
///
/// Returns `MarineError::Numerical` if the tolerance is not met within `max_intervals`
/// sub-intervals or if `f` returns a non-finite value.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, abs_tol: f64, rel_tol: f64) -> Result<f64> {
    const MAX_INTERVALS: usize = 2000;
    if !(a.is_finite() && b.is_finite()) || b < a {
        return Err(MarineError::config("integration interval", format!("[{a}, {b}]"), "finite a <= b"));
    }
    if a == b {
        return Ok(0.0);
    }
    let (i0, e0) = gk15(&f, a, b);
    let mut parts: Vec<(f64, f64, f64, f64)> = vec![(a, b, i0, e0)];
    loop {
        let total: f64 = parts.iter().map(|p| p.2).sum();
        let err: f64 = parts.iter().map(|p| p.3).sum();
        if !total.is_finite() || !err.is_finite() {
            return Err(MarineError::numerical("quadrature", format!("non-finite integrand on [{a:.6e}, {b:.6e}]")));
        }
        if err <= abs_tol.max(rel_tol * total.abs()) {
            return Ok(total);
        }
        if parts.len() >= MAX_INTERVALS {
            return Err(MarineError::numerical(
                "quadrature",
                format!(
                    "no convergence on [{a}, {b}]: estimate {total}, error bound {err} after {MAX_INTERVALS} intervals"
                ),
            ));
        }
        let (worst, _) = parts
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (i, p)| if p.3 > acc.1 { (i, p.3) } else { acc });
        let (lo, hi, _, _) = parts.swap_remove(worst);
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            // interval can no longer be split in floating point: accept it as is
            let (v, _) = gk15(&f, lo, hi);
            parts.push((lo, hi, v, 0.0));
            continue;
        }
        let (v1, e1) = gk15(&f, lo, mid);
        let (v2, e2) = gk15(&f, mid, hi);
        parts.push((lo, mid, v1, e1));
        parts.push((mid, hi, v2, e2));
    }
}

/// Integral of `f` over `[a, inf)`, `a > 0`, by the substitution `w = 1/t` on the tail;
/// `f` must decay faster than `1/w` (true for `w^n S(w)`, `n < 4`).
pub fn integrate_to_inf(f: impl Fn(f64) -> f64, a: f64, abs_tol: f64, rel_tol: f64) -> Result<f64> {
    if !(a.is_finite() && a > 0.0) {
        return Err(MarineError::config("integration lower bound", a, "a finite number > 0"));
    }
    integrate(
        |t: f64| {
            if t <= 0.0 { 0.0 } else { f(1.0 / t) / (t * t) }
        },
        0.0,
        1.0 / a,
        abs_tol,
        rel_tol,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_polynomial_and_exponential() {
        // int_0^2 x^5 dx = 64/6
        let v = integrate(|x| x.powi(5), 0.0, 2.0, 0.0, 1e-14).unwrap();
        assert!((v - 64.0 / 6.0).abs() < 1e-12);
        // int_0^inf e^-x dx = 1 (tail by substitution)
        let v = integrate(|x: f64| (-x).exp(), 0.0, 1.0, 0.0, 1e-14).unwrap()
            + integrate_to_inf(|x: f64| (-x).exp(), 1.0, 0.0, 1e-14).unwrap();
        assert!((v - 1.0).abs() < 1e-12, "{v}");
        // int_1^inf x^-2 dx = 1
        let v = integrate_to_inf(|x| 1.0 / (x * x), 1.0, 0.0, 1e-14).unwrap();
        assert!((v - 1.0).abs() < 1e-13);
    }

    #[test]
    fn peaked_integrand() {
        // narrow Gaussian: int = sqrt(2 pi) sigma
        let s = 1e-3;
        let v = integrate(|x: f64| (-0.5 * ((x - 0.3) / s).powi(2)).exp(), 0.0, 1.0, 0.0, 1e-13).unwrap();
        assert!((v / ((2.0 * std::f64::consts::PI).sqrt() * s) - 1.0).abs() < 1e-11, "{v}");
    }

    #[test]
    fn bad_interval_and_nan() {
        assert!(integrate(|x| x, 1.0, 0.0, 0.0, 1e-12).is_err());
        assert!(integrate(|_| f64::NAN, 0.0, 1.0, 0.0, 1e-12).is_err());
    }
}
