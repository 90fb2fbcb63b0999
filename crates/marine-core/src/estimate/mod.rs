//! State estimation for dynamic positioning (thesis Sec 4.3, eqs 4.9-4.19).
//!
//! * [`Ekf`]: the wave-filtering extended Kalman filter on the model (4.9)-(4.11), with
//!   multi-rate measurement updates (eq 4.19), chi-square gating and dead reckoning.
//! * [`discretise_series`]: ZOH transition and process-noise integral by their power series
//!   (the exact Van Loan integrals, summed to machine precision), used in the EKF hot loop.
//! * [`q_d_thesis_series`]: the three-term approximation of eq (4.17), for comparison.
//! * [`chi2_quantile`]: chi-square quantiles for 1-3 degrees of freedom (gating thresholds).
//!
//! Heading (course keeping, issue 20): [`wave_filter`] (low-pass, high-pass, notch, cascaded wave
//! filter), [`HeadingEkf`] (5-state heading observer), [`WaveFreqObserver`] (online peak
//! encounter frequency).

mod ekf;
pub mod heading_ekf;
pub mod wave_filter;
pub mod wave_freq_observer;

pub use ekf::{Ekf, EkfConfig, EkfHistory, GainForm, LinearisePoint, UpdateReport};
pub use heading_ekf::{HeadingEkf, HeadingEkfConfig, HeadingEstimate};
pub use wave_filter::{FirstOrder, Notch, WaveFilter};
pub use wave_freq_observer::{WaveFreqObserver, WaveFreqObserverConfig};

use nalgebra::DMatrix;

use crate::error::{MarineError, Result, check};

/// ZOH discretisation by power series: `A_d = exp(A h)` and `Q_d = int_0^h exp(A s) Qc exp(A^T s) ds`.
///
/// Uses `exp(A h) = sum (A h)^k / k!` and `Q_d = sum_k h^(k+1)/(k+1)! L^k(Qc)` with the Lyapunov
/// operator `L(X) = A X + X A^T` (both exact series of the Van Loan integrals; no `A^-1`, valid for
/// singular A). Summed until the terms fall below `1e-17` of the sums. Requires `||A h||_1 <= 1`
/// (then at most 30 terms); otherwise returns `Ok(false)` so that the caller can fall back on
/// [`crate::math::van_loan_q`]. Writes into preallocated `ad`, `qd`; `w1..w3` are n x n workspaces.
#[allow(non_snake_case)]
pub fn discretise_series(
    A: &DMatrix<f64>,
    Qc: &DMatrix<f64>,
    h: f64,
    ad: &mut DMatrix<f64>,
    qd: &mut DMatrix<f64>,
    work: &mut [DMatrix<f64>; 3],
) -> Result<bool> {
    let n = A.nrows();
    if A.ncols() != n || Qc.shape() != (n, n) || ad.shape() != (n, n) || qd.shape() != (n, n) {
        return Err(MarineError::config(
            "discretise_series",
            format!("A {:?}, Qc {:?}", A.shape(), Qc.shape()),
            "square matrices of one size",
        ));
    }
    check::positive("discretise_series.h", h)?;
    let norm1 = (0..n).map(|j| A.column(j).iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max) * h;
    if !norm1.is_finite() {
        return Err(MarineError::numerical("discretise_series", format!("||A h||_1 = {norm1}")));
    }
    if norm1 > 1.0 {
        return Ok(false);
    }
    let [term, y, z] = work;
    term.fill_with_identity();
    ad.fill_with_identity();
    y.copy_from(Qc);
    *y *= h;
    qd.copy_from(y);
    for k in 1..=30_u32 {
        // term <- term * A h / k
        z.gemm(h / f64::from(k), term, A, 0.0);
        std::mem::swap(term, z);
        *ad += &*term;
        // y <- (A y + (A y)^T) h / (k + 1)
        z.gemm(1.0, A, y, 0.0);
        let c = h / (f64::from(k) + 1.0);
        for i in 0..n {
            for j in 0..n {
                y[(i, j)] = (z[(i, j)] + z[(j, i)]) * c;
            }
        }
        *qd += &*y;
        let t_max = term.amax();
        let y_max = y.amax();
        if t_max <= 1e-17 * ad.amax() && y_max <= 1e-17 * qd.amax().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    Ok(true)
}

/// The thesis' approximation (4.17): `Q_d ~= Q h + (A Q + Q A^T) h^2/2 + A Q A^T h^3/3`.
#[allow(non_snake_case)]
pub fn q_d_thesis_series(A: &DMatrix<f64>, Q: &DMatrix<f64>, h: f64) -> Result<DMatrix<f64>> {
    let n = A.nrows();
    if A.ncols() != n || Q.shape() != (n, n) {
        return Err(MarineError::config(
            "q_d_thesis_series",
            format!("A {:?}, Q {:?}", A.shape(), Q.shape()),
            "square matrices of one size",
        ));
    }
    check::positive("q_d_thesis_series.h", h)?;
    let aq = A * Q;
    Ok(Q * h + (&aq + aq.transpose()) * (h * h / 2.0) + &aq * A.transpose() * (h * h * h / 3.0))
}

/// Error function (series below 2.5, continued fraction of erfc above), absolute error < 1e-14.
fn erf(x: f64) -> f64 {
    let ax = x.abs();
    let v = if ax < 2.5 {
        let mut term = ax;
        let mut sum = ax;
        let x2 = ax * ax;
        for n in 1..200_u32 {
            term *= -x2 / f64::from(n);
            let t = term / f64::from(2 * n + 1);
            sum += t;
            if t.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        sum * 2.0 / std::f64::consts::PI.sqrt()
    } else {
        // erfc(x) = exp(-x^2)/sqrt(pi) * 1/(x + 1/2/(x + 1/(x + 3/2/(x + ...)))) (Lentz)
        let tiny = 1e-300;
        let mut f = ax;
        let mut c = ax;
        let mut d = 0.0;
        for k in 1..300_u32 {
            let a = f64::from(k) / 2.0;
            d = ax + a * d;
            d = if d.abs() < tiny { tiny } else { d };
            c = ax + a / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            let delta = c * d;
            f *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        1.0 - (-ax * ax).exp() / std::f64::consts::PI.sqrt() / f
    };
    if x < 0.0 { -v } else { v }
}

/// Chi-square CDF for `dof` in 1..=3 (closed forms).
fn chi2_cdf(x: f64, dof: usize) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    match dof {
        1 => erf((x / 2.0).sqrt()),
        2 => 1.0 - (-x / 2.0).exp(),
        _ => erf((x / 2.0).sqrt()) - (2.0 * x / std::f64::consts::PI).sqrt() * (-x / 2.0).exp(),
    }
}

/// Chi-square quantile: the `x` with `P(chi2_dof <= x) = p`, `dof` in 1..=3, `p` in (0, 1).
pub fn chi2_quantile(p: f64, dof: usize) -> Result<f64> {
    if !(1..=3).contains(&dof) {
        return Err(MarineError::config("chi2_quantile.dof", dof, "1, 2 or 3"));
    }
    if !(p > 0.0 && p < 1.0) {
        return Err(MarineError::config("chi2_quantile.p", p, "a probability in (0, 1)"));
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while chi2_cdf(hi, dof) < p {
        hi *= 2.0;
        if hi > 1e4 {
            return Err(MarineError::config("chi2_quantile.p", p, "a probability < 1 - 1e-12"));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chi2_cdf(mid, dof) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn chi2_closed_forms() {
        // dof 2: quantile = -2 ln(1 - p)
        assert_relative_eq!(chi2_quantile(0.99, 2).unwrap(), -2.0 * (0.01_f64).ln(), epsilon = 1e-10);
        // dof 1: 0.95 -> 1.959963984540054^2
        assert_relative_eq!(chi2_quantile(0.95, 1).unwrap(), 1.959963984540054_f64.powi(2), epsilon = 1e-9);
        assert!(chi2_quantile(1.0, 1).is_err());
    }

    #[test]
    fn series_matches_van_loan() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -0.8, -0.3, 0.2, 0.0, 0.0, 0.0]);
        let q = DMatrix::from_row_slice(3, 3, &[0.1, 0.0, 0.0, 0.0, 2.0, 0.3, 0.0, 0.3, 1.0]);
        let (ad_x, qd_x) = crate::math::van_loan_q(&a, &q, 0.1).unwrap();
        let mut ad = DMatrix::zeros(3, 3);
        let mut qd = DMatrix::zeros(3, 3);
        let mut w = [DMatrix::zeros(3, 3), DMatrix::zeros(3, 3), DMatrix::zeros(3, 3)];
        assert!(discretise_series(&a, &q, 0.1, &mut ad, &mut qd, &mut w).unwrap());
        assert_relative_eq!(ad, ad_x, epsilon = 1e-14);
        assert_relative_eq!(qd, qd_x, epsilon = 1e-14);
    }
}
