//! CUSUM change detection (thesis eq 4.62 in the standard Page / Basseville-Nikiforov form, §8 #24),
//! and its design by Siegmund's approximation of the average run length.
//!
//! Upward decision function for a residual r_k with fault-free mean mu0, standard deviation sigma
//! and expected mean change nu > 0:
//!
//! ```text
//! g+_k = max(0, g+_{k-1} + (nu / sigma^2) (r_k - mu0 - nu/2)),    g+_0 = 0, alarm when g+_k > h
//! g-_k = max(0, g-_{k-1} - (nu / sigma^2) (r_k - mu0 + nu/2)),    (downward change of size nu)
//! ```
//!
//! (the thesis prints the factor nu/sigma^2 outside the max, a typo). After an alarm the decision
//! function that fired is reset to 0, so the next sample starts from 0 (renewal: the mean time
//! between false alarms equals the in-control average run length ARL0). The value reported for
//! the alarm sample is the value **before** reset. Reference sequence of spec §5
//! (mu0 = 0, sigma = 0.5, nu = 1, h = 3): g = [0, 0, 0, 4.0, 2.8, 4.4, 2.4, 5.6], alarms at k = 3, 5, 7.

use crate::error::{MarineError, Result, check};

/// Which changes a [`Cusum`] watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// Upward change of the mean (g+ only).
    Up,
    /// Downward change (g- only).
    Down,
    /// Both (two-sided: g+ and g-), the default.
    #[default]
    Both,
}

impl Direction {
    /// By name: "up", "down" or "both" (None).
    pub fn parse(name: Option<&str>) -> Result<Self> {
        check::one_of(
            "direction",
            name.unwrap_or("both"),
            &[("up", Self::Up), ("down", Self::Down), ("both", Self::Both)],
        )
    }
}

/// Output of one CUSUM sample: decision functions before reset and the alarms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CusumStep {
    /// g+_k before reset (0 when the upward side is off).
    pub g_pos: f64,
    /// g-_k before reset (0 when the downward side is off).
    pub g_neg: f64,
    /// g+_k > h.
    pub alarm_up: bool,
    /// g-_k > h.
    pub alarm_down: bool,
}

impl CusumStep {
    /// Either alarm.
    pub fn alarm(&self) -> bool {
        self.alarm_up || self.alarm_down
    }
}

/// Page's CUSUM (eq 4.62, standard form) with reset after alarm.
#[derive(Debug, Clone, PartialEq)]
pub struct Cusum {
    mu0: f64,
    sigma: f64,
    nu: f64,
    h: f64,
    c: f64,
    direction: Direction,
    g_pos: f64,
    g_neg: f64,
}

impl Cusum {
    /// CUSUM for fault-free mean `mu0`, standard deviation `sigma` > 0, expected change `nu` > 0
    /// (units of the residual) and threshold `h` > 0 (dimensionless log-likelihood units).
    pub fn new(mu0: f64, sigma: f64, nu: f64, h: f64, direction: Direction) -> Result<Self> {
        check::finite("cusum.mu0", mu0)?;
        check::positive("cusum.sigma", sigma)?;
        check::positive("cusum.nu", nu)?;
        check::positive("cusum.h", h)?;
        Ok(Self { mu0, sigma, nu, h, c: nu / (sigma * sigma), direction, g_pos: 0.0, g_neg: 0.0 })
    }

    /// One sample r_k: updates g+ / g-, reports them (before reset) and the alarms; resets a side
    /// that alarmed. A non-finite r_k is a [`MarineError::Config`].
    pub fn step(&mut self, r: f64) -> Result<CusumStep> {
        check::finite("cusum.r", r)?;
        let mut out = CusumStep::default();
        if self.direction != Direction::Down {
            let g = (self.g_pos + self.c * (r - self.mu0 - 0.5 * self.nu)).max(0.0);
            out.g_pos = g;
            out.alarm_up = g > self.h;
            self.g_pos = if out.alarm_up { 0.0 } else { g };
        }
        if self.direction != Direction::Up {
            let g = (self.g_neg - self.c * (r - self.mu0 + 0.5 * self.nu)).max(0.0);
            out.g_neg = g;
            out.alarm_down = g > self.h;
            self.g_neg = if out.alarm_down { 0.0 } else { g };
        }
        Ok(out)
    }

    /// Resets both decision functions to 0.
    pub fn reset(&mut self) {
        self.g_pos = 0.0;
        self.g_neg = 0.0;
    }

    /// Current (post-reset) decision functions `(g+, g-)`.
    pub fn state(&self) -> (f64, f64) {
        (self.g_pos, self.g_neg)
    }

    /// Threshold h.
    pub fn threshold(&self) -> f64 {
        self.h
    }

    /// Average run length of this detector when the residual mean is `mu` (Siegmund's approximation,
    /// [`siegmund_arl`]); for `Both`, `1 / ARL = 1 / ARL+ + 1 / ARL-`.
    pub fn arl(&self, mu: f64) -> f64 {
        let up = arl_one_sided(mu - self.mu0, self.sigma, self.nu, self.h);
        let down = arl_one_sided(self.mu0 - mu, self.sigma, self.nu, self.h);
        match self.direction {
            Direction::Up => up,
            Direction::Down => down,
            Direction::Both => 1.0 / (1.0 / up + 1.0 / down),
        }
    }
}

/// Siegmund's approximation of the average run length of `g_k = max(0, g_{k-1} + x_k)`, alarm at
/// `g > b - 1.166`, for i.i.d. x_k ~ N(drift, 1) (Siegmund 1985; Basseville & Nikiforov 1993, eq 5.2.44):
///
/// ```text
/// ARL = (exp(-2 drift b) + 2 drift b - 1) / (2 drift^2),   b = h_norm + 1.166;   ARL = b^2 at drift = 0
/// ```
///
/// `h_norm` >= 0 is the threshold in units of the increment's standard deviation.
pub fn siegmund_arl(drift: f64, h_norm: f64) -> f64 {
    let b = h_norm + 1.166;
    let x = drift * b;
    if x.abs() < 1e-4 {
        // series of (e^{-2x} + 2x - 1) / (2 x^2) * b^2
        b * b * (1.0 - 2.0 * x / 3.0 + x * x / 3.0)
    } else {
        ((-2.0 * x).exp() + 2.0 * x - 1.0) / (2.0 * drift * drift)
    }
}

/// ARL of the one-sided upward CUSUM of eq (4.62) when the residual mean has shifted by `shift`
/// from mu0 (residual units): the increment `(nu/sigma^2)(r - mu0 - nu/2)` divided by its standard
/// deviation `delta = nu/sigma` is N(shift/sigma - delta/2, 1) and the threshold is `h/delta`.
pub fn arl_one_sided(shift: f64, sigma: f64, nu: f64, h: f64) -> f64 {
    let delta = nu / sigma;
    siegmund_arl(shift / sigma - 0.5 * delta, h / delta)
}

/// Threshold h of a one-sided CUSUM (eq 4.62) whose in-control ARL0 (mean number of samples between
/// false alarms, with reset) equals `arl0`, from Siegmund's approximation (solved by bisection; ARL0
/// is increasing in h). For a two-sided detector pass `2 * ARL0_two_sided`.
pub fn threshold_for_arl(arl0: f64, sigma: f64, nu: f64) -> Result<f64> {
    check::positive("cusum.sigma", sigma)?;
    check::positive("cusum.nu", nu)?;
    check::finite("cusum.arl0", arl0)?;
    let f = |h: f64| arl_one_sided(0.0, sigma, nu, h);
    let lo_arl = f(0.0);
    if arl0 <= lo_arl || arl0 > 1e15 {
        return Err(MarineError::config(
            "cusum.arl0",
            arl0,
            format!("a target in ({lo_arl:.4}, 1e15] samples (Siegmund ARL0 at h = 0 for nu/sigma = {})", nu / sigma),
        ));
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while f(hi) < arl0 {
        hi *= 2.0;
        if !hi.is_finite() {
            return Err(MarineError::numerical(
                "cusum.arl0",
                format!("no threshold reaches ARL0 = {arl0} (nu/sigma = {})", nu / sigma),
            ));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < arl0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Mean `mu0` and unbiased standard deviation `sigma` of fault-free residual samples (for eq 4.62).
pub fn estimate_noise(samples: &[f64]) -> Result<(f64, f64)> {
    if samples.len() < 2 {
        return Err(MarineError::config("cusum.samples", format!("{} samples", samples.len()), "at least 2 samples"));
    }
    check::all_finite("cusum.samples", samples)?;
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    if var.is_nan() || var <= 0.0 {
        return Err(MarineError::numerical(
            "cusum.estimate_noise",
            format!("zero variance of {n} samples (mean {mean})"),
        ));
    }
    Ok((mean, var.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn reference_sequence_of_spec_section_5() {
        // hand computation: c = nu/sigma^2 = 4, g_k = max(0, g_{k-1} + 4 (r_k - 0.5)), reset after alarm
        let r = [0.0, 0.2, -0.1, 1.5, 1.2, 0.9, 1.1, 1.3];
        let g_ref = [0.0, 0.0, 0.0, 4.0, 2.8, 4.4, 2.4, 5.6];
        let mut c = Cusum::new(0.0, 0.5, 1.0, 3.0, Direction::Up).unwrap();
        let mut alarms = vec![];
        for (k, &rk) in r.iter().enumerate() {
            let s = c.step(rk).unwrap();
            assert!((s.g_pos - g_ref[k]).abs() < 1e-12, "k {k}: {}", s.g_pos);
            if s.alarm() {
                alarms.push(k);
            }
        }
        assert_eq!(alarms, vec![3, 5, 7]);
    }

    #[test]
    fn downward_side_mirrors_the_upward_side() {
        let mut up = Cusum::new(0.3, 0.5, 1.0, 3.0, Direction::Up).unwrap();
        let mut dn = Cusum::new(-0.3, 0.5, 1.0, 3.0, Direction::Down).unwrap();
        for r in [0.1, 2.0, 1.0, -0.4, 1.7, 0.9] {
            let a = up.step(r).unwrap();
            let b = dn.step(-r).unwrap();
            assert!((a.g_pos - b.g_neg).abs() < 1e-12 && a.alarm_up == b.alarm_down);
        }
    }

    #[test]
    fn siegmund_matches_published_arl_values() {
        // Exact one-sided ARLs of the tabular CUSUM k = 0.5, h = 4 and 5 (Montgomery, Introduction to
        // Statistical Quality Control, Table 9.3 two-sided ARL0 168 / 465 = half of 336 / 930;
        // 1-sigma shift 8.38 / 10.4). Siegmund is within 1 %.
        for (h_norm, arl0, arl1) in [(4.0, 336.0, 8.38), (5.0, 930.0, 10.4)] {
            assert!((siegmund_arl(-0.5, h_norm) / arl0 - 1.0).abs() < 0.01);
            assert!((siegmund_arl(0.5, h_norm) / arl1 - 1.0).abs() < 0.01);
        }
        // continuity at zero drift
        assert!((siegmund_arl(1e-9, 2.0) - 3.166f64.powi(2)).abs() < 1e-6);
        assert!((siegmund_arl(2e-4, 2.0) - siegmund_arl(0.5e-4, 2.0)).abs() < 1e-2);
    }

    #[test]
    fn threshold_inverts_the_arl() {
        for (arl0, sigma, nu) in [(1e3, 0.5, 1.0), (1e5, 2.0, 3.0), (50.0, 1.0, 0.5)] {
            let h = threshold_for_arl(arl0, sigma, nu).unwrap();
            assert!((arl_one_sided(0.0, sigma, nu, h) / arl0 - 1.0).abs() < 1e-9);
        }
        assert!(threshold_for_arl(1.0, 1.0, 1.0).is_err());
    }

    /// Simulated ARL0 and detection delay with a fixed seed vs Siegmund.
    #[test]
    fn simulated_run_lengths_match_siegmund() {
        let (sigma, nu) = (0.5, 1.0);
        let h = threshold_for_arl(200.0, sigma, nu).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(20261213);
        let mut c = Cusum::new(0.0, sigma, nu, h, Direction::Up).unwrap();
        let n = 400_000;
        let mut alarms = 0;
        for _ in 0..n {
            let x: f64 = StandardNormal.sample(&mut rng);
            if c.step(sigma * x).unwrap().alarm() {
                alarms += 1;
            }
        }
        let arl_sim = f64::from(n) / f64::from(alarms);
        // ~2000 alarms: Poisson sd ~2.2 %; Siegmund's approximation error a few %: allow 10 %
        assert!((arl_sim / 200.0 - 1.0).abs() < 0.10, "simulated ARL0 {arl_sim}");
        // detection delay for the design change nu
        let mut delays = 0usize;
        let runs = 4000;
        for _ in 0..runs {
            c.reset();
            let mut k = 0usize;
            loop {
                k += 1;
                let x: f64 = StandardNormal.sample(&mut rng);
                if c.step(nu + sigma * x).unwrap().alarm() {
                    break;
                }
            }
            delays += k;
        }
        let delay_sim = delays as f64 / f64::from(runs);
        let delay_th = c.arl(nu);
        assert!((delay_sim / delay_th - 1.0).abs() < 0.10, "delay {delay_sim} vs {delay_th}");
    }

    #[test]
    fn noise_estimate_and_validation() {
        let (m, s) = estimate_noise(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((m - 2.5).abs() < 1e-15 && (s - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!(estimate_noise(&[1.0]).is_err());
        assert!(estimate_noise(&[1.0, 1.0]).is_err());
        assert!(Cusum::new(0.0, 0.0, 1.0, 1.0, Direction::Up).is_err());
        let mut c = Cusum::new(0.0, 1.0, 1.0, 1.0, Direction::Both).unwrap();
        assert!(c.step(f64::INFINITY).is_err());
    }
}
