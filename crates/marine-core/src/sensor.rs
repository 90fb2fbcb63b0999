//! Position, heading and velocity sensors for DP simulation: each runs at its own rate, adds a
//! constant bias, an optional random-walk bias and white Gaussian noise, and drops out over
//! given time windows. Each sensor draws from its own seeded `ChaCha8Rng` stream, so adding or
//! re-configuring one sensor does not change the noise of another.
//!
//! Measurement model of channel j sampled at `t_k` (period `h = 1/rate`):
//! `y_j(t_k) = x_j(t_k) + b_j + w_j(k) + v_j(k)`, `v_j ~ N(0, sigma_j^2)`,
//! `w_j(k) = w_j(k-1) + q_j sqrt(h) N(0, 1)` (random walk, `q_j` in unit/sqrt(s)), `w_j(0) = 0`:
//! `Var w_j(k) = q_j^2 k h`, `q_j^2 t` at the sample at `t = k h`.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::{MarineError, Result, check};

/// Configuration of one sensor (all channels share rate and dropouts).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// Name, for error messages (`gnss`, `compass`, `velocity`).
    pub name: String,
    /// Sampling rate, Hz (the period must be an integer multiple of the plant step).
    pub rate_hz: f64,
    /// White-noise standard deviation per channel (m, rad, m/s, ...).
    pub noise_std: Vec<f64>,
    /// Constant bias per channel.
    pub bias: Vec<f64>,
    /// Random-walk intensity per channel, unit/sqrt(s) (0 = none).
    pub random_walk: Vec<f64>,
    /// Windows `[t_start, t_end)` (s) without measurements.
    pub dropouts: Vec<(f64, f64)>,
}

impl SensorSpec {
    /// A sensor of `n` channels with white noise only.
    pub fn white(name: &str, rate_hz: f64, noise_std: &[f64]) -> Self {
        let n = noise_std.len();
        Self {
            name: name.to_owned(),
            rate_hz,
            noise_std: noise_std.to_vec(),
            bias: vec![0.0; n],
            random_walk: vec![0.0; n],
            dropouts: Vec::new(),
        }
    }

    /// Validates the fields against `n_channels` channels.
    pub fn validate(&self, n_channels: usize) -> Result<()> {
        // field names are formatted only for a failing check (this runs once per simulation)
        let p = &self.name;
        let at = |field: &str| format!("{p}.{field}");
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0) {
            check::positive(&at("rate_hz"), self.rate_hz)?;
        }
        for (field, len) in
            [("noise_std", self.noise_std.len()), ("bias", self.bias.len()), ("random_walk", self.random_walk.len())]
        {
            if len != n_channels {
                check::len(&at(field), len, n_channels)?;
            }
        }
        for i in 0..n_channels {
            let (w, b, r) = (self.noise_std[i], self.bias[i], self.random_walk[i]);
            if !(w.is_finite() && w >= 0.0) {
                check::non_negative(&format!("{p}.noise_std[{i}]"), w)?;
            }
            if !b.is_finite() {
                check::finite(&format!("{p}.bias[{i}]"), b)?;
            }
            if !(r.is_finite() && r >= 0.0) {
                check::non_negative(&format!("{p}.random_walk[{i}]"), r)?;
            }
        }
        for (i, &(a, b)) in self.dropouts.iter().enumerate() {
            if !a.is_finite() {
                check::finite(&format!("{p}.dropouts[{i}][0]"), a)?;
            }
            if b.is_nan() || b <= a {
                return Err(MarineError::config(format!("{p}.dropouts[{i}][1]"), b, format!("> start = {a}")));
            }
        }
        Ok(())
    }
}

/// A running sensor: its configuration, sample period in plant steps, random state and output.
#[derive(Debug, Clone)]
pub struct Sensor {
    spec: SensorSpec,
    period_steps: u64,
    period: f64,
    rng: ChaCha8Rng,
    walk: Vec<f64>,
    last: Vec<f64>,
    has_value: bool,
}

impl Sensor {
    /// A sensor sampled every `period_steps` plant steps of `dt` (s); `1/rate_hz` must be an
    /// integer multiple of `dt` (relative tolerance 1e-9). Noise from `ChaCha8Rng` seeded with
    /// `seed` on stream `stream`.
    pub fn new(spec: SensorSpec, n_channels: usize, dt: f64, seed: u64, stream: u64) -> Result<Self> {
        spec.validate(n_channels)?;
        check::positive("dt", dt)?;
        let period = 1.0 / spec.rate_hz;
        let ratio = period / dt;
        let steps = ratio.round();
        if steps < 1.0 || (ratio - steps).abs() > 1e-9 * ratio.max(1.0) {
            return Err(MarineError::config(
                format!("{}.rate_hz", spec.name),
                spec.rate_hz,
                format!("a rate whose period 1/rate is an integer multiple of the plant step dt = {dt} s"),
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Ok(Self {
            spec,
            period_steps: steps as u64,
            period: steps * dt,
            rng,
            walk: vec![0.0; n_channels],
            last: vec![0.0; n_channels],
            has_value: false,
        })
    }

    /// The configuration.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// Plant steps between two sampling instants (>= 1).
    pub fn period_steps(&self) -> u64 {
        self.period_steps
    }

    /// Whether plant step `k` is a sampling instant.
    #[inline]
    pub fn due(&self, k: u64) -> bool {
        k.is_multiple_of(self.period_steps)
    }

    /// Whether `t` lies in a dropout window.
    pub fn in_dropout(&self, t: f64) -> bool {
        self.spec.dropouts.iter().any(|&(a, b)| t >= a && t < b)
    }

    /// Samples the true values `x` at plant step `k`, time `t`, if due and not in a dropout.
    /// Returns `true` when a new measurement was produced. Draws happen at every due instant
    /// (also during dropouts), so a dropout does not shift the noise sequence that follows.
    #[inline]
    pub fn sample(&mut self, k: u64, t: f64, x: &[f64]) -> bool {
        // the test inline, the draws out of line: most plant steps are not sampling instants
        if !self.due(k) {
            return false;
        }
        self.sample_due(t, x)
    }

    fn sample_due(&mut self, t: f64, x: &[f64]) -> bool {
        let sq = self.period.sqrt();
        let dropout = self.in_dropout(t);
        for j in 0..self.last.len() {
            let zw: f64 = self.rng.sample(StandardNormal);
            let zv: f64 = self.rng.sample(StandardNormal);
            if !dropout {
                self.last[j] = x[j] + self.spec.bias[j] + self.walk[j] + self.spec.noise_std[j] * zv;
            }
            // w(k + 1) = w(k) + q sqrt(h) N(0, 1) after the sample at t_k uses w(k): w(0) = 0
            self.walk[j] += self.spec.random_walk[j] * sq * zw;
        }
        if !dropout {
            self.has_value = true;
        }
        !dropout
    }

    /// Last measurement (zeros before the first one).
    pub fn last(&self) -> &[f64] {
        &self.last
    }

    /// Whether at least one measurement has been produced.
    pub fn has_value(&self) -> bool {
        self.has_value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_must_divide_the_plant_step() {
        let s = SensorSpec::white("gnss", 3.0, &[1.0, 1.0]);
        let e = Sensor::new(s, 2, 0.1, 1, 1).unwrap_err();
        assert!(e.to_string().starts_with("gnss.rate_hz"), "{e}");
        assert!(Sensor::new(SensorSpec::white("gnss", 1.0, &[1.0]), 2, 0.1, 1, 1).is_err());
    }

    /// `sensors` sensors of one channel (noise `sigma`, bias `b`, random walk `q`, 10 Hz on a
    /// 0.1 s step), seeds 0.., each sampled `k_max` times at x = 0: the measurements per sample.
    fn measured(sensors: u64, k_max: u64, sigma: f64, b: f64, q: f64) -> Vec<Vec<f64>> {
        let spec = SensorSpec { bias: vec![b], random_walk: vec![q], ..SensorSpec::white("s", 10.0, &[sigma]) };
        (0..sensors)
            .map(|seed| {
                let mut s = Sensor::new(spec.clone(), 1, 0.1, seed, 1).unwrap();
                (0..k_max)
                    .map(|k| {
                        assert!(s.sample(k, k as f64 * 0.1, &[0.0]));
                        s.last()[0]
                    })
                    .collect()
            })
            .collect()
    }

    fn mean_var(xs: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
        let n = xs.clone().count() as f64;
        let m = xs.clone().sum::<f64>() / n;
        (m, xs.map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0))
    }

    #[test]
    fn bias_and_random_walk_follow_the_measurement_model() {
        // no white noise: y(t_k) = b + w(k), w(0) = 0, Var w(k) = q^2 k h (independent increments)
        let (m_sensors, b, q, h) = (4000, 1.5, 0.3, 0.1);
        let runs = measured(m_sensors, 101, 0.0, b, q);
        assert!(runs.iter().all(|r| r[0] == b), "the first sample carries the bias only: w(0) = 0");
        let n = m_sensors as f64;
        for k in [25_usize, 50, 100] {
            let (mean, var) = mean_var(runs.iter().map(|r| r[k]));
            let v = q * q * k as f64 * h;
            // standard errors: of the mean sqrt(v / n), of the sample variance v sqrt(2 / n)
            assert!((mean - b).abs() < 5.0 * (v / n).sqrt(), "k = {k}: mean {mean} vs {b}");
            assert!((var - v).abs() < 5.0 * v * (2.0 / n).sqrt(), "k = {k}: variance {var} vs {v}");
        }
        // increments over disjoint windows are uncorrelated: covariance of w(50) and w(100) - w(50)
        let cov = runs.iter().map(|r| (r[50] - b) * (r[100] - r[50])).sum::<f64>() / n;
        let v50 = q * q * 50.0 * h;
        assert!(cov.abs() < 5.0 * v50 / n.sqrt(), "covariance {cov}");
    }

    #[test]
    fn white_noise_adds_to_the_bias_without_a_walk() {
        let (m_sensors, sigma, b) = (20, 0.5, -2.0);
        let runs = measured(m_sensors, 1000, sigma, b, 0.0);
        let (mean, var) = mean_var(runs.iter().flatten().copied());
        let n = (m_sensors * 1000) as f64;
        assert!((mean - b).abs() < 5.0 * sigma / n.sqrt(), "mean {mean}");
        assert!((var - sigma * sigma).abs() < 5.0 * sigma * sigma * (2.0 / n).sqrt(), "variance {var}");
    }

    #[test]
    fn a_dropout_holds_the_last_value_and_leaves_the_sequence_after_it() {
        let spec = SensorSpec { random_walk: vec![0.2], ..SensorSpec::white("gnss", 10.0, &[0.5]) };
        let gappy = SensorSpec { dropouts: vec![(1.0, 2.0)], ..spec.clone() };
        let mut a = Sensor::new(gappy, 1, 0.1, 3, 1).unwrap();
        let mut b = Sensor::new(spec, 1, 0.1, 3, 1).unwrap();
        let mut held = f64::NAN;
        for k in 0..40_u64 {
            let t = k as f64 * 0.1;
            let new_a = a.sample(k, t, &[0.0]);
            assert!(b.sample(k, t, &[0.0]));
            if (1.0..2.0).contains(&t) {
                assert!(!new_a && a.last()[0] == held, "t = {t}: the value before the dropout is held");
            } else {
                assert!(new_a && a.last()[0] == b.last()[0], "t = {t}: the same draws as without the dropout");
                held = a.last()[0];
            }
        }
    }

    #[test]
    fn noise_variance_and_streams() {
        let spec = SensorSpec::white("c", 10.0, &[0.5]);
        let mut a = Sensor::new(spec.clone(), 1, 0.1, 7, 1).unwrap();
        let mut b = Sensor::new(spec, 1, 0.1, 7, 2).unwrap();
        let n = 20000;
        let (mut s2, mut same) = (0.0, 0);
        for k in 0..n {
            a.sample(k, 0.0, &[0.0]);
            b.sample(k, 0.0, &[0.0]);
            s2 += a.last()[0] * a.last()[0];
            if a.last()[0] == b.last()[0] {
                same += 1;
            }
        }
        let var = s2 / n as f64;
        // sample variance of 20000 N(0, 0.25) draws: sd of the estimate 0.25 sqrt(2/n) = 0.0025
        assert!((var - 0.25).abs() < 5.0 * 0.0025, "{var}");
        assert_eq!(same, 0);
    }
}
