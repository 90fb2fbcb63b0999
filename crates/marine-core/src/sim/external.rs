//! A user-given external load `tau_ext(t)` (body frame, N, N, N m) added to an environment's
//! `tau_env`: a table of samples interpolated linearly in time at every RK4 stage.
//!
//! The samples are given either on the plant grid (`t_k = k dt`, `k = 0..=n_steps`, one row per
//! step) or with their own strictly increasing time vector covering `[0, duration]`. Between
//! samples the load is the linear interpolant; that is exact for a load that is linear in time
//! over each interval, which the tests use as the reference. It is logged in the engine's
//! `tau_env_*` channels (they are the total environmental load on the hull).

use nalgebra::{Vector2, Vector3};

use super::Environment;
use crate::error::{MarineError, Result, check};

/// A sampled external load table, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoad {
    /// Sample times (s), strictly increasing; `None` = the plant grid `k dt`.
    times: Option<Vec<f64>>,
    /// Grid step (s) when `times` is `None`.
    dt: f64,
    values: Vec<Vector3<f64>>,
}

impl ExternalLoad {
    /// Samples on the plant grid: `values[k]` is the load at `t = k dt`; exactly
    /// `n_steps + 1` rows (`n_steps = duration / dt`).
    pub fn on_grid(values: Vec<Vector3<f64>>, dt: f64, n_steps: u64) -> Result<Self> {
        check::positive("dt", dt)?;
        let want = n_steps as usize + 1;
        if values.len() != want {
            return Err(MarineError::config(
                "tau_ext",
                format!("{} rows", values.len()),
                format!("{want} rows: one per plant step t = k dt, k = 0..={n_steps} (or give tau_ext_t)"),
            ));
        }
        check_values(&values)?;
        Ok(Self { times: None, dt, values })
    }

    /// Samples at their own times `times` (s, strictly increasing, `times[0] <= 0` and
    /// `times[last] >= duration`).
    pub fn with_times(times: Vec<f64>, values: Vec<Vector3<f64>>, duration: f64) -> Result<Self> {
        if times.len() != values.len() {
            return Err(MarineError::config(
                "tau_ext_t",
                format!("length {}", times.len()),
                format!("length {} (one time per row of tau_ext)", values.len()),
            ));
        }
        if times.len() < 2 {
            return Err(MarineError::config("tau_ext_t", format!("length {}", times.len()), "at least 2 samples"));
        }
        check::increasing("tau_ext_t", &times)?;
        if times[0] > 0.0 {
            return Err(MarineError::config("tau_ext_t[0]", times[0], "<= 0 s (the table covers the start)"));
        }
        let last = times[times.len() - 1];
        if last < duration {
            return Err(MarineError::config(
                format!("tau_ext_t[{}]", times.len() - 1),
                last,
                format!(">= duration = {duration} s (the table covers the whole run)"),
            ));
        }
        check_values(&values)?;
        Ok(Self { times: Some(times), dt: 0.0, values })
    }

    /// The load at `t` (linear interpolation, clamped to the table ends).
    #[inline]
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let n = self.values.len();
        let (i, w) = match &self.times {
            None => {
                let s = (t / self.dt).max(0.0);
                let i = (s.floor() as usize).min(n - 1);
                (i, s - i as f64)
            }
            Some(ts) => {
                let j = ts.partition_point(|&x| x <= t);
                if j == 0 {
                    (0, 0.0)
                } else if j >= n {
                    (n - 1, 0.0)
                } else {
                    (j - 1, (t - ts[j - 1]) / (ts[j] - ts[j - 1]))
                }
            }
        };
        if i + 1 >= n || w <= 0.0 { self.values[i] } else { self.values[i] + (self.values[i + 1] - self.values[i]) * w }
    }
}

fn check_values(values: &[Vector3<f64>]) -> Result<()> {
    if let Some((i, j)) =
        values.iter().enumerate().find_map(|(i, v)| v.iter().position(|x| !x.is_finite()).map(|j| (i, j)))
    {
        return Err(MarineError::config(format!("tau_ext[{i}, {j}]"), values[i][j], "a finite load (N, N, N m)"));
    }
    Ok(())
}

/// An environment plus an [`ExternalLoad`] on the hull.
pub struct WithExternalLoad {
    inner: Box<dyn Environment>,
    load: ExternalLoad,
}

impl WithExternalLoad {
    /// `inner`'s loads and motions, plus `load` in `tau_env`.
    pub fn new(inner: Box<dyn Environment>, load: ExternalLoad) -> Self {
        Self { inner, load }
    }
}

impl Environment for WithExternalLoad {
    fn advance(&mut self, t: f64, dt: f64) -> Result<()> {
        self.inner.advance(t, dt)
    }

    fn tau_env(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>) -> Vector3<f64> {
        self.inner.tau_env(t, eta, nu) + self.load.at(t)
    }

    fn tau_env_sc(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        self.inner.tau_env_sc(t, eta, nu, s, c) + self.load.at(t)
    }

    fn tau_env_exact_sc(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        self.inner.tau_env_exact_sc(t, eta, nu, s, c) + self.load.at(t)
    }

    fn current_n(&self, t: f64) -> Vector2<f64> {
        self.inner.current_n(t)
    }

    fn motion_wf(&self, t: f64) -> Vector3<f64> {
        self.inner.motion_wf(t)
    }

    fn log_names(&self) -> &[String] {
        self.inner.log_names()
    }

    fn log(&self, out: &mut [f64]) {
        self.inner.log(out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_for_a_piecewise_linear_load() {
        // tau(t) = a + b t sampled on a grid and at irregular times: the interpolant equals it
        let a = Vector3::new(1e4, -2e4, 3e5);
        let b = Vector3::new(-50.0, 20.0, 1e3);
        let f = |t: f64| a + b * t;
        let dt = 0.1;
        let g = ExternalLoad::on_grid((0..=100).map(|k| f(f64::from(k) * dt)).collect(), dt, 100).unwrap();
        let ts = vec![-1.0, 0.3, 2.0, 7.5, 12.0];
        let h = ExternalLoad::with_times(ts.clone(), ts.iter().map(|&t| f(t)).collect(), 10.0).unwrap();
        for k in 0..400 {
            let t = 0.025 * f64::from(k);
            for (v, name) in [(g.at(t), "grid"), (h.at(t), "times")] {
                let e = f(t);
                assert!((v - e).amax() <= 1e-9 * e.amax(), "{name} t {t}: {v} vs {e}");
            }
        }
    }

    #[test]
    fn bad_tables_are_config_errors_naming_the_field() {
        let z = Vector3::zeros();
        let e = ExternalLoad::on_grid(vec![z; 5], 0.1, 10).unwrap_err().to_string();
        assert!(e.contains("tau_ext") && e.contains("11 rows"), "{e}");
        let e = ExternalLoad::with_times(vec![0.0, 5.0], vec![z; 2], 10.0).unwrap_err().to_string();
        assert!(e.starts_with("tau_ext_t[1]"), "{e}");
        let e = ExternalLoad::with_times(vec![0.0, 0.0, 12.0], vec![z; 3], 10.0).unwrap_err().to_string();
        assert!(e.starts_with("tau_ext_t[1]"), "{e}");
        let e = ExternalLoad::with_times(vec![0.5, 12.0], vec![z; 2], 10.0).unwrap_err().to_string();
        assert!(e.starts_with("tau_ext_t[0]"), "{e}");
        let e = ExternalLoad::with_times(vec![0.0, 12.0], vec![z; 3], 10.0).unwrap_err().to_string();
        assert!(e.starts_with("tau_ext_t"), "{e}");
        let e = ExternalLoad::on_grid(vec![z, Vector3::new(0.0, f64::NAN, 0.0)], 1.0, 1).unwrap_err().to_string();
        assert!(e.starts_with("tau_ext[1, 1]"), "{e}");
    }
}
