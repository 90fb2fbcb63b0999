//! Adaptive wave-frequency observer: online estimate of the peak encounter frequency from the
//! heading (or any wave-dominated) signal, to tune a notch filter or the heading EKF's `w0`.
//!
//! Method (a gradient frequency estimator on a filtered regression, in the family of Hsu,
//! Ortega & Damm 1999 and Aranovskiy et al. 2007, used for wave encounter frequency by Belleter,
//! Galeazzi & Fossen 2015): the signal `y` passes through the band-pass
//! `F(s) = lambda^2 s / (s + lambda)^3` (realised as `z' = A z + B y` with `A` the companion
//! matrix of `(s + lambda)^3`), giving `y_f = lambda^2 z_2` and, from the state, its first and
//! second derivatives `y_f' = lambda^2 z_3`, `y_f'' = lambda^2 (y - lambda^3 z_1 - 3 lambda^2 z_2 -
//! 3 lambda z_3)`. `F` removes any constant (the mean heading) and for `y = y0 + A sin(w t + p)`
//! the filtered signal satisfies `y_f'' = -theta y_f`, `theta = w^2`, once the filter transient
//! has decayed. The estimate follows the normalised gradient law
//!
//! ```text
//! theta_hat' = -gamma y_f (y_f'' + theta_hat y_f) / (mu + y_f^2 + y_f'^2 / theta_hat)
//! ```
//!
//! whose averaged error dynamics are `e' = -(gamma/2) e` for a single sinusoid whatever its
//! amplitude (the normaliser is the squared amplitude of `y_f`). `theta_hat` is kept in
//! `[w_min^2, w_max^2]` by projection (a design bound of the estimator, reported by
//! [`WaveFreqObserver::at_bound`]). The estimate is `w_hat = sqrt(theta_hat)`.
//!
//! Discretisation: the filter is advanced by its exact ZOH transition (input held over the
//! step); `theta_hat` by forward Euler at the step start (its dynamics are slow, `gamma h << 1`);
//! see [`WaveFreqObserver::filtered`] for the centred input of `y_f''`.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::{MarineError, Result, check};

/// Configuration of [`WaveFreqObserver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveFreqObserverConfig {
    /// Filter bandwidth lambda (rad/s, > 0); the band-pass peaks at `lambda / sqrt(2)`.
    pub lambda: f64,
    /// Adaptation gain gamma (1/s, > 0; convergence time constant about `2/gamma`).
    pub gamma: f64,
    /// Normaliser floor mu (signal units^2, > 0).
    pub mu: f64,
    /// Lower bound of the frequency estimate (rad/s, > 0).
    pub w_min: f64,
    /// Upper bound of the frequency estimate (rad/s, > w_min).
    pub w_max: f64,
    /// Initial estimate (rad/s, in `[w_min, w_max]`).
    pub w0: f64,
    /// Step h (s, > 0, `gamma h <= 0.5`).
    pub h: f64,
}

impl Default for WaveFreqObserverConfig {
    /// lambda 1 rad/s, gamma 0.05 1/s, mu 1e-12, bounds [0.2, 3] rad/s, start at 1 rad/s, 10 Hz.
    fn default() -> Self {
        Self { lambda: 1.0, gamma: 0.05, mu: 1e-12, w_min: 0.2, w_max: 3.0, w0: 1.0, h: 0.1 }
    }
}

/// The adaptive wave-frequency observer (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WaveFreqObserver {
    cfg: WaveFreqObserverConfig,
    ad: Matrix3<f64>,
    bd: Vector3<f64>,
    z: Vector3<f64>,
    theta: f64,
    at_bound: bool,
    y_prev: Option<f64>,
}

impl WaveFreqObserver {
    /// Validates and discretises the filter (exact ZOH by Van Loan).
    pub fn new(cfg: WaveFreqObserverConfig) -> Result<Self> {
        let l = check::positive("wave_freq_observer.lambda", cfg.lambda)?;
        check::positive("wave_freq_observer.gamma", cfg.gamma)?;
        check::positive("wave_freq_observer.mu", cfg.mu)?;
        check::positive("wave_freq_observer.w_min", cfg.w_min)?;
        check::positive("wave_freq_observer.h", cfg.h)?;
        // the observer adapts theta = w^2 in [w_min^2, w_max^2]: w_max^2 must be finite too
        if !(cfg.w_max > cfg.w_min && (cfg.w_max * cfg.w_max).is_finite()) {
            return Err(MarineError::config(
                "wave_freq_observer.w_max",
                cfg.w_max,
                format!("> w_min = {} with a finite w_max^2", cfg.w_min),
            ));
        }
        check::in_range("wave_freq_observer.w0", cfg.w0, cfg.w_min, cfg.w_max)?;
        if cfg.gamma * cfg.h > 0.5 {
            return Err(MarineError::config(
                "wave_freq_observer.gamma",
                cfg.gamma,
                format!("gamma h <= 0.5 (h = {})", cfg.h),
            ));
        }
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -l * l * l, -3.0 * l * l, -3.0 * l]);
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
        let (ad, bd) = crate::math::zoh(&a, &b, cfg.h)?;
        Ok(Self {
            cfg,
            ad: Matrix3::from_fn(|i, j| ad[(i, j)]),
            bd: Vector3::new(bd[(0, 0)], bd[(1, 0)], bd[(2, 0)]),
            z: Vector3::zeros(),
            theta: cfg.w0 * cfg.w0,
            at_bound: false,
            y_prev: None,
        })
    }

    /// Current frequency estimate `w_hat` (rad/s).
    pub fn omega(&self) -> f64 {
        self.theta.sqrt()
    }

    /// Whether the last update was held at `w_min` or `w_max`.
    pub fn at_bound(&self) -> bool {
        self.at_bound
    }

    /// Filtered signal `(y_f, y_f', y_f'')` for the current state and input `y`. The input in
    /// `y_f''` is the mean of the samples held before and after now, `(y_prev + y)/2`: the ZOH
    /// state follows the staircase input, which lags the sampled signal by `h/2`, and the
    /// centred value keeps the regression `y_f'' = -w^2 y_f` consistent to `O(h^2)`.
    pub fn filtered(&self, y: f64) -> (f64, f64, f64) {
        let l = self.cfg.lambda;
        let l2 = l * l;
        let z = &self.z;
        let u = 0.5 * (self.y_prev.unwrap_or(y) + y);
        (l2 * z[1], l2 * z[2], l2 * (u - l2 * l * z[0] - 3.0 * l2 * z[1] - 3.0 * l * z[2]))
    }

    /// Takes the sample `y`, updates the estimate and returns `w_hat` (rad/s).
    #[inline]
    pub fn step(&mut self, y: f64) -> Result<f64> {
        check::finite("wave_freq_observer.y", y)?;
        let c = &self.cfg;
        let (yf, yd, ydd) = self.filtered(y);
        let norm = c.mu + yf * yf + yd * yd / self.theta;
        let th = self.theta - c.h * c.gamma * yf * (ydd + self.theta * yf) / norm;
        let (lo, hi) = (c.w_min * c.w_min, c.w_max * c.w_max);
        self.at_bound = !(th > lo && th < hi);
        self.theta = th.clamp(lo, hi);
        self.z = self.ad * self.z + self.bd * y;
        self.y_prev = Some(y);
        Ok(self.omega())
    }

    /// Runs the observer over a series; returns `w_hat` after each sample.
    pub fn run(&mut self, y: &[f64]) -> Result<Vec<f64>> {
        check::all_finite("wave_freq_observer.y", y)?;
        y.iter().map(|&v| self.step(v)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn track(w: f64, h: f64, offset: f64, amp: f64) -> f64 {
        let cfg = WaveFreqObserverConfig { h, ..Default::default() };
        let mut o = WaveFreqObserver::new(cfg).unwrap();
        let n = (600.0 / h) as usize;
        let y: Vec<f64> = (0..n).map(|k| offset + amp * (w * h * k as f64 + 0.3).sin()).collect();
        *o.run(&y).unwrap().last().unwrap()
    }

    #[test]
    fn converges_to_the_frequency_of_a_sinusoid() {
        // w_hat -> w whatever the offset (mean heading) and the amplitude; the residual is the
        // O(h^2) error of the held-input regression
        for &w in &[0.4, 0.6, 0.9, 1.4] {
            for &(off, amp) in &[(0.0, 0.02), (1.2, 0.005), (-0.5, 0.5)] {
                let est = track(w, 0.05, off, amp);
                assert_relative_eq!(est, w, max_relative = 2e-3);
            }
        }
        // halving h reduces the residual
        let e1 = (track(0.9, 0.1, 0.0, 0.02) - 0.9).abs();
        let e2 = (track(0.9, 0.05, 0.0, 0.02) - 0.9).abs();
        assert!(e2 < e1, "{e2} vs {e1}");
    }

    #[test]
    fn band_pass_response_and_bounds() {
        // |F(jw)| = lambda^2 w / (lambda^2 + w^2)^{3/2}: steady amplitude of y_f for a sinusoid
        let cfg = WaveFreqObserverConfig { h: 0.01, ..Default::default() };
        let mut o = WaveFreqObserver::new(cfg).unwrap();
        let w = 0.7;
        let mut peak: f64 = 0.0;
        for k in 0..20_000 {
            let y = (w * 0.01 * f64::from(k)).sin();
            if k > 10_000 {
                peak = peak.max(o.filtered(y).0.abs());
            }
            o.step(y).unwrap();
        }
        assert_relative_eq!(peak, w / (1.0 + w * w).powf(1.5), max_relative = 1e-2);
        let bad = WaveFreqObserverConfig { w0: 5.0, ..Default::default() };
        assert!(WaveFreqObserver::new(bad).is_err());
        // finite bounds whose square overflows would make the estimate infinite (found by the API fuzz)
        let huge = WaveFreqObserverConfig { w_max: 1e300, w0: 1e300, ..Default::default() };
        let e = WaveFreqObserver::new(huge).unwrap_err().to_string();
        assert!(e.starts_with("wave_freq_observer.w_max:") && e.contains("finite w_max^2"), "{e}");
        let big = WaveFreqObserverConfig { w_max: 1e150, w0: 1e150, ..Default::default() };
        assert_eq!(WaveFreqObserver::new(big).unwrap().omega(), 1e150);
        let mut o = WaveFreqObserver::new(WaveFreqObserverConfig::default()).unwrap();
        assert!(o.step(f64::NAN).is_err());
    }
}
