//! Bindings of `marine_core::disturbance`: bias models and wave-frequency motion (thesis eqs 4.3-4.4).

use marine_core::disturbance::{BiasModel, WaveFrequencyModel, WfParams};
use nalgebra::Vector3;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{arg, rows_to_py2, svec};
use crate::errors::IntoPyResult;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;

/// Wiener bias (eq 4.3): (n, 3) bias after each step h (s); q_b intensities, b0 initial value.
#[pyfunction]
fn bias_wiener<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::q_b)] q_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::b0)] b0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut m = BiasModel::wiener(svec("q_b", &q_b)?, svec("b0", &b0)?, seed).py()?;
    let out = py.detach(move || m.simulate(h, n)).py()?;
    rows_to_py2(py, n, 3, out)
}

/// First-order Gauss-Markov bias b_dot = -b/T + w_b: (n, 3) after each step h (s).
#[pyfunction]
fn bias_gauss_markov<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::q_b)] q_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::t_b)] t_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::b0)] b0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut m = BiasModel::gauss_markov(svec("q_b", &q_b)?, svec("t_b", &t_b)?, svec("b0", &b0)?, seed).py()?;
    let out = py.detach(move || m.simulate(h, n)).py()?;
    rows_to_py2(py, n, 3, out)
}

/// Second-order WF motion (eq 4.4) for surge, sway, yaw: (n, 3) eta_WF after each step h (s).
#[pyfunction]
#[pyo3(signature = (w0, lam, sigma_w, h, n, seed, stationary))]
fn wave_frequency_motion<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::w0)] w0: Vector3<f64>,
    #[pyo3(from_py_with = arg::lam)] lam: Vector3<f64>,
    #[pyo3(from_py_with = arg::sigma_w)] sigma_w: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
    stationary: bool,
) -> PyResult<Arr2<'py>> {
    let sw: Vector3<f64> = svec("sigma_w", &sigma_w)?;
    let p = |j: usize| WfParams { w0: w0[j], lambda: lam[j], sigma_w: sw[j] };
    let mut m = WaveFrequencyModel::new([p(0), p(1), p(2)], h, seed, stationary).py()?;
    let out = py.detach(move || m.simulate(n)).py()?;
    rows_to_py2(py, n, 3, out)
}

crate::convert::register! {
    fn bias_wiener, fn bias_gauss_markov, fn wave_frequency_motion
}
