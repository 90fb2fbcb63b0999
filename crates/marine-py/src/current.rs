//! Bindings of `marine_core::current`: body-frame and relative current, the slowly varying current.

use marine_core::current::{self, SlowCurrent};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::convert::{arg, rows_to_py2, to_py1};
use crate::errors::IntoPyResult;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;

/// Body-frame current (u_c, v_c) (m/s), eq (2.28); beta_c = direction the current flows towards (rad).
#[pyfunction]
fn current_body(
    #[pyo3(from_py_with = arg::v_c)] v_c: f64,
    #[pyo3(from_py_with = arg::beta_c)] beta_c: f64,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
) -> (f64, f64) {
    current::current_body(v_c, beta_c, psi)
}

/// Velocity relative to the water, eq (2.29) (a frozen result).
///
/// Attributes
/// ----------
/// nu_r : numpy.ndarray, shape (3,)
///     [u - u_c, v - v_c, r], (m/s, m/s, rad/s).
/// speed : float
///     Speed through the water U_cr = hypot(u_r, v_r), m/s.
/// beta_r : float
///     Drift angle atan2(v_r, u_r), rad.
#[pyclass(name = "RelativeVelocity", module = "marine._core.current", frozen, get_all)]
struct PyRelativeVelocity {
    nu_r: Py<PyArray1<f64>>,
    speed: f64,
    beta_r: f64,
}

#[pymethods]
impl PyRelativeVelocity {
    fn __repr__(&self, py: Python<'_>) -> String {
        let nu: Vec<f64> = self.nu_r.bind(py).to_vec().unwrap_or_default();
        format!("RelativeVelocity(nu_r={nu:?}, speed={:?}, beta_r={:?})", self.speed, self.beta_r)
    }
}

/// Relative velocity (eq 2.29) of body velocities nu = [u, v, r] (m/s, m/s, rad/s) at heading psi
/// (rad) in a current v_c (m/s) flowing towards beta_c (rad).
#[pyfunction]
fn relative_velocity<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::nu)] nu: Vector3<f64>,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::v_c)] v_c: f64,
    #[pyo3(from_py_with = arg::beta_c)] beta_c: f64,
) -> PyResult<PyRelativeVelocity> {
    let r = current::relative_velocity(&nu, psi, v_c, beta_c).py()?;
    Ok(PyRelativeVelocity { nu_r: to_py1(py, r.nu_r.as_slice().to_vec())?.unbind(), speed: r.speed, beta_r: r.beta_r })
}

/// Slowly varying current: (n, 2) rows (V_c m/s, beta_c rad) after each step h (s).
#[pyfunction]
#[pyo3(signature = (speed, speed_sigma, direction, direction_sigma, time_constant, h, n, seed))]
fn slow_current<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::speed)] speed: f64,
    #[pyo3(from_py_with = arg::speed_sigma)] speed_sigma: f64,
    #[pyo3(from_py_with = arg::direction)] direction: f64,
    #[pyo3(from_py_with = arg::direction_sigma)] direction_sigma: f64,
    #[pyo3(from_py_with = arg::time_constant)] time_constant: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut c = SlowCurrent::new(speed, speed_sigma, direction, direction_sigma, time_constant, seed).py()?;
    let rows = py.detach(move || c.simulate(h, n)).py()?;
    let flat: Vec<f64> = rows.iter().flat_map(|&(a, b)| [a, b]).collect();
    rows_to_py2(py, n, 2, flat)
}

crate::convert::register! {
    fn current_body, PyRelativeVelocity, fn relative_velocity, fn slow_current
}
