//! Bindings of `marine_core::estimate::{wave_filter, heading_ekf, wave_freq_observer}`: heading
//! wave filters and observers, each with `step` and a batch `run`.

use marine_core::estimate::{
    FirstOrder, HeadingEkf as CoreHeadingEkf, HeadingEkfConfig, Notch, WaveFilter as CoreWaveFilter,
    WaveFreqObserver as CoreObserver, WaveFreqObserverConfig, wave_filter::Response,
};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{rows_to_py2, to_py1, to_py1_raw, to_py2_raw, vec_finite};
use crate::errors::{IntoPyResult, config_err};

fn responses<'py>(py: Python<'py>, w: &[f64], f: impl Fn(f64) -> Response) -> Bound<'py, PyArray1<Complex64>> {
    let v: Vec<Complex64> = w
        .iter()
        .map(|&x| {
            let (re, im) = f(x);
            Complex64::new(re, im)
        })
        .collect();
    v.into_pyarray(py)
}

fn check_h(h: f64) -> PyResult<f64> {
    if h.is_finite() && h > 0.0 { Ok(h) } else { Err(config_err("h", h, "a finite step > 0 (s)")) }
}

/// Highest |w| (rad/s) of a frequency response: far above any filter here, below where `w^4` of a
/// second-order section's numerator and denominator overflow (NaN = inf / inf).
const MAX_RESPONSE_W: f64 = 1e6;

/// The frequencies of a continuous response at `s = j w`: finite, `|w| <= MAX_RESPONSE_W`.
fn continuous_grid(w: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    let w = vec_finite("w", w)?;
    if let Some((i, &wi)) = w.iter().enumerate().find(|&(_, &wi)| wi.abs() > MAX_RESPONSE_W) {
        return Err(config_err(&format!("w[{i}]"), wi, &format!("a frequency |w| <= {MAX_RESPONSE_W:e} rad/s")));
    }
    Ok(w)
}

/// The frequencies of a discrete response at `z = exp(j w h)`: finite, and each `w h` finite (the
/// angle of `z`; 1e300 rad/s at h = 1e300 s has none).
fn discrete_grid(w: &PyReadonlyArray1<'_, f64>, h: f64) -> PyResult<(Vec<f64>, f64)> {
    let h = check_h(h)?;
    let w = vec_finite("w", w)?;
    if let Some((i, &wi)) = w.iter().enumerate().find(|&(_, &wi)| !(wi * h).is_finite()) {
        return Err(config_err(&format!("w[{i}] * h"), wi * h, "a finite angle w h (rad) of z = exp(j w h)"));
    }
    Ok((w, h))
}

/// First-order low-pass 1/(1 + T s) or high-pass T s/(1 + T s), exact ZOH discrete form.
#[pyclass(module = "marine._core")]
struct FirstOrderFilter {
    inner: FirstOrder,
}

#[pymethods]
impl FirstOrderFilter {
    #[new]
    #[pyo3(signature = (t, h, kind = "low", x0 = 0.0))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::t)] t: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        kind: &str,
        #[pyo3(from_py_with = crate::convert::arg::x0)] x0: f64,
    ) -> PyResult<Self> {
        let inner = match kind {
            "low" => FirstOrder::low_pass(t, h, x0),
            "high" => FirstOrder::high_pass(t, h, x0),
            other => return Err(config_err("kind", other, "'low' or 'high'")),
        }
        .py()?;
        Ok(Self { inner })
    }

    /// Output for input u, then one step.
    fn step(&mut self, #[pyo3(from_py_with = crate::convert::arg::u)] u: f64) -> PyResult<f64> {
        if !u.is_finite() {
            return Err(config_err("u", u, "a finite number"));
        }
        Ok(self.inner.step(u))
    }

    /// Filters a series (one sample per step).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = vec_finite("u", &u)?;
        to_py1(py, u.iter().map(|&x| self.inner.step(x)).collect())
    }

    /// Continuous response h(j w) at w (rad/s).
    fn response<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        Ok(responses(py, &continuous_grid(&w)?, |x| self.inner.response(x)))
    }

    /// Discrete response at z = exp(j w h).
    fn response_discrete<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let (w, h) = discrete_grid(&w, h)?;
        Ok(responses(py, &w, |x| self.inner.response_discrete(x, h)))
    }

    /// (A_d, B_d) of the low-pass state.
    fn discrete(&self) -> (f64, f64) {
        self.inner.discrete()
    }
}

/// Notch (s^2 + 2 zeta w_n s + w_n^2)/(s + w_n)^2, exact ZOH discrete form.
#[pyclass(module = "marine._core")]
struct NotchFilter {
    inner: Notch,
}

#[pymethods]
impl NotchFilter {
    #[new]
    #[pyo3(signature = (w_n, zeta, h, u0 = 0.0))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::w_n)] w_n: f64,
        #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::u0)] u0: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: Notch::new(w_n, zeta, h, u0).py()? })
    }

    /// Output for input u, then one step.
    fn step(&mut self, #[pyo3(from_py_with = crate::convert::arg::u)] u: f64) -> PyResult<f64> {
        if !u.is_finite() {
            return Err(config_err("u", u, "a finite number"));
        }
        Ok(self.inner.step(u))
    }

    /// Filters a series.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = vec_finite("u", &u)?;
        to_py1(py, u.iter().map(|&x| self.inner.step(x)).collect())
    }

    /// Continuous response.
    fn response<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        Ok(responses(py, &continuous_grid(&w)?, |x| self.inner.response(x)))
    }

    /// Discrete response at z = exp(j w h).
    fn response_discrete<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let (w, h) = discrete_grid(&w, h)?;
        Ok(responses(py, &w, |x| self.inner.response_discrete(x, h)))
    }

    /// (A_d (2x2), B_d (2,)).
    fn discrete<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>) {
        let (a, b) = self.inner.discrete();
        (to_py2_raw(py, &a), to_py1_raw(py, b.as_slice().to_vec()))
    }

    /// Retunes the notch frequency (rad/s), keeping the state.
    fn set_frequency(&mut self, #[pyo3(from_py_with = crate::convert::arg::w_n)] w_n: f64) -> PyResult<()> {
        self.inner.set_frequency(w_n).py()
    }

    /// Notch frequency, rad/s.
    #[getter]
    fn w_n(&self) -> f64 {
        self.inner.w_n()
    }
}

/// Cascaded wave filter: 1-3 notches then an optional first-order low-pass.
#[pyclass(module = "marine._core")]
struct WaveFilter {
    inner: CoreWaveFilter,
}

#[pymethods]
impl WaveFilter {
    #[new]
    #[pyo3(signature = (w_n, zeta, h, t_lp = None, u0 = 0.0))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::w_n)] w_n: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::t_lp)] t_lp: Option<f64>,
        #[pyo3(from_py_with = crate::convert::arg::u0)] u0: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: CoreWaveFilter::new(&w_n, zeta, t_lp, h, u0).py()? })
    }

    /// Output for input u, then one step.
    fn step(&mut self, #[pyo3(from_py_with = crate::convert::arg::u)] u: f64) -> PyResult<f64> {
        if !u.is_finite() {
            return Err(config_err("u", u, "a finite number"));
        }
        Ok(self.inner.step(u))
    }

    /// Filters a series.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = vec_finite("u", &u)?;
        to_py1(py, self.inner.run(&u).py()?)
    }

    /// Continuous response of the cascade.
    fn response<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        Ok(responses(py, &continuous_grid(&w)?, |x| self.inner.response(x)))
    }

    /// Discrete response at z = exp(j w h).
    fn response_discrete<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::w)] w: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let (w, h) = discrete_grid(&w, h)?;
        Ok(responses(py, &w, |x| self.inner.response_discrete(x, h)))
    }

    /// Retunes notch i (rad/s).
    fn set_notch_frequency(
        &mut self,
        #[pyo3(from_py_with = crate::convert::arg::i)] i: usize,
        #[pyo3(from_py_with = crate::convert::arg::w_n)] w_n: f64,
    ) -> PyResult<()> {
        self.inner.set_notch_frequency(i, w_n).py()
    }
}

/// Five-state heading EKF, state [xi_w, psi_w, psi, r, b].
#[pyclass(module = "marine._core")]
struct HeadingEkf {
    inner: CoreHeadingEkf,
}

#[pymethods]
impl HeadingEkf {
    #[new]
    #[pyo3(signature = (k, t, omega0, h, n3 = 0.0, lam = 0.1, k_w = 1.0, q = (1e-4, 1e-8, 1e-9), r = 7.615435494667714e-5, psi0 = 0.0, p0 = [1e-3, 1e-3, 1e-2, 1e-4, 1e-3]))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::k)] k: f64,
        #[pyo3(from_py_with = crate::convert::arg::t)] t: f64,
        #[pyo3(from_py_with = crate::convert::arg::omega0)] omega0: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::n3)] n3: f64,
        #[pyo3(from_py_with = crate::convert::arg::lam)] lam: f64,
        #[pyo3(from_py_with = crate::convert::arg::k_w)] k_w: f64,
        #[pyo3(from_py_with = crate::convert::arg::q)] q: (f64, f64, f64),
        #[pyo3(from_py_with = crate::convert::arg::r)] r: f64,
        #[pyo3(from_py_with = crate::convert::arg::psi0)] psi0: f64,
        #[pyo3(from_py_with = crate::convert::arg::p0)] p0: [f64; 5],
    ) -> PyResult<Self> {
        let cfg = HeadingEkfConfig { k, t, n3, omega0, lambda: lam, k_w, q: [q.0, q.1, q.2], r, h, psi0, p0 };
        Ok(Self { inner: CoreHeadingEkf::new(cfg).py()? })
    }

    /// Correction with y (if given), returns the posterior [xi_w, psi_w, psi, r, b], then predicts with delta.
    #[pyo3(signature = (delta, y = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::delta)] delta: f64,
        #[pyo3(from_py_with = crate::convert::arg::y)] y: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        to_py1(py, self.inner.step(delta, y).py()?.x_hat.as_slice().to_vec())
    }

    /// Compass correction; returns the innovation (rad).
    fn correct(&mut self, #[pyo3(from_py_with = crate::convert::arg::y)] y: f64) -> PyResult<f64> {
        self.inner.correct(y).py()
    }

    /// Prediction over one step with delta held.
    fn predict(&mut self, #[pyo3(from_py_with = crate::convert::arg::delta)] delta: f64) -> PyResult<()> {
        self.inner.predict(delta).py()
    }

    /// Batch: delta (n,), compass y at every `every`-th step: (n, 5) posterior estimates.
    #[pyo3(signature = (delta, y, every = 1))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::delta)] delta: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::y)] y: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::every)] every: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = vec_finite("delta", &delta)?;
        let yy = vec_finite("y", &y)?;
        let inner = &mut self.inner;
        let out = py.detach(|| inner.run(&d, &yy, every)).py()?;
        rows_to_py2(py, d.len(), 5, out)
    }

    /// Current state estimate.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.state().as_slice().to_vec())
    }

    /// Current covariance (5x5).
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.covariance())
    }

    /// Discrete process-noise covariance Q_d.
    #[getter]
    fn q_d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.q_d())
    }

    /// Transition matrix exp(A h) linearised at yaw rate r.
    #[pyo3(signature = (r = 0.0))]
    fn transition<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::r)] r: f64,
    ) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.transition(r))
    }
}

/// Adaptive wave-frequency observer (online peak encounter frequency).
#[pyclass(module = "marine._core")]
struct WaveFreqObserver {
    inner: CoreObserver,
}

#[pymethods]
impl WaveFreqObserver {
    #[new]
    #[pyo3(signature = (h, lam = 1.0, gamma = 0.05, mu = 1e-12, w_min = 0.2, w_max = 3.0, w0 = 1.0))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::lam)] lam: f64,
        #[pyo3(from_py_with = crate::convert::arg::gamma)] gamma: f64,
        #[pyo3(from_py_with = crate::convert::arg::mu)] mu: f64,
        #[pyo3(from_py_with = crate::convert::arg::w_min)] w_min: f64,
        #[pyo3(from_py_with = crate::convert::arg::w_max)] w_max: f64,
        #[pyo3(from_py_with = crate::convert::arg::w0)] w0: f64,
    ) -> PyResult<Self> {
        let cfg = WaveFreqObserverConfig { lambda: lam, gamma, mu, w_min, w_max, w0, h };
        Ok(Self { inner: CoreObserver::new(cfg).py()? })
    }

    /// Takes a sample, returns the frequency estimate (rad/s).
    fn step(&mut self, #[pyo3(from_py_with = crate::convert::arg::y)] y: f64) -> PyResult<f64> {
        self.inner.step(y).py()
    }

    /// Batch: estimates after each sample.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::y)] y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = vec_finite("y", &y)?;
        let inner = &mut self.inner;
        to_py1(py, py.detach(|| inner.run(&y)).py()?)
    }

    /// Current estimate, rad/s.
    #[getter]
    fn omega(&self) -> f64 {
        self.inner.omega()
    }

    /// Whether the last update was held at a bound.
    #[getter]
    fn at_bound(&self) -> bool {
        self.inner.at_bound()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FirstOrderFilter>()?;
    m.add_class::<NotchFilter>()?;
    m.add_class::<WaveFilter>()?;
    m.add_class::<HeadingEkf>()?;
    m.add_class::<WaveFreqObserver>()?;
    Ok(())
}
