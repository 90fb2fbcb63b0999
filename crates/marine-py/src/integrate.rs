//! Bindings of `marine_core::integrate`: fixed-step integration of a linear system.

use marine_core::caps;
use nalgebra::DVector;
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{arg, dmat, rows_to_py2};
use crate::errors::{IntoPyResult, config_err};

/// Integrates the linear system x_dot = A x with fixed step h: returns (n_steps + 1, n) states;
/// `method` "rk4" or "euler", None is RK4.
#[pyfunction(name = "linear")]
#[pyo3(signature = (A, x0, h, n_steps, method = None))]
fn integrate_linear<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::x0)] x0: DVector<f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n_steps)] n_steps: usize,
    method: Option<&str>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = dmat("A", &A)?;
    let n = x0.len();
    if a.shape() != (n, n) {
        return Err(config_err("A", format!("shape {:?}", a.shape()), &format!("shape ({n}, {n}) to match x0")));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(config_err("h", h, "a finite step > 0"));
    }
    let rk4 = match method.unwrap_or("rk4") {
        "rk4" => true,
        "euler" => false,
        other => return Err(config_err("method", other, "'rk4' or 'euler'")),
    };
    // an empty state holds no values, so the element cap alone would let 2^32 empty steps run
    caps::count("x0 (state dimension)", n, caps::MAX_ELEMENTS).py()?;
    caps::at_most("n_steps", n_steps, caps::MAX_STEPS as usize).py()?;
    let len = caps::elements("n_steps", n_steps.saturating_add(1), n).py()?;
    let mut data: Vec<f64> = caps::reserve("n_steps", len).py()?;
    let out = py.detach(move || {
        let mut x = x0;
        data.extend(x.iter());
        let f = |x: &DVector<f64>| -> DVector<f64> { &a * x };
        for _ in 0..n_steps {
            x = if rk4 {
                let k1 = f(&x);
                let k2 = f(&(&x + &k1 * (0.5 * h)));
                let k3 = f(&(&x + &k2 * (0.5 * h)));
                let k4 = f(&(&x + &k3 * h));
                &x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
            } else {
                &x + f(&x) * h
            };
            data.extend(x.iter());
        }
        data
    });
    rows_to_py2(py, n_steps + 1, n, out)
}

crate::convert::register! {
    fn integrate_linear
}
