//! Bindings of `marine_core::rolldamp` (submodule `marine._core.rolldamp`): the zero-output
//! simulation of the naval vessel's affine model and the RAO roll targets. The fin/rudder case
//! study is `studies/fin_rudder.rs`.

use marine_core::naval::ReducedModel;
use marine_core::rolldamp::disturbance::roll_spectral_rms;
use marine_core::rolldamp::zero_dynamics::simulate_zero_output;
use nalgebra::Vector5;
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{arg, rows_to_py2};
use crate::errors::{IntoPyResult, config_err};

/// Simulates the vessel held on `y = 0` by the zeroing input of the normal form (eq 3.78),
/// from the state with `xi = 0` and thesis internal coordinate `eta0`; returns `(n + 1, 5)` states.
#[pyfunction(name = "zero_output_sim")]
fn rolldamp_zero_output_sim<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::speed)] speed: f64,
    #[pyo3(from_py_with = arg::x0)] x0: Vector5<f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::pole)] pole: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if !(h.is_finite() && h > 0.0) {
        return Err(config_err("h", h, "a finite step > 0"));
    }
    let model = ReducedModel::mss(speed).py()?;
    let xs = py.detach(|| simulate_zero_output(&model, &[2, 2], &x0, h, n, pole)).py()?;
    let data: Vec<f64> = xs.iter().flat_map(|x| x.iter().copied().collect::<Vec<_>>()).collect();
    rows_to_py2(py, xs.len(), 5, data)
}

/// Spectral RMS of the roll of the RAO model, eqs (3.1, 3.16) (a frozen result).
///
/// Attributes
/// ----------
/// roll : float
///     RMS roll angle, rad.
/// roll_rate : float
///     RMS roll rate, rad/s.
#[pyclass(name = "RollRms", module = "marine._core.rolldamp", frozen, get_all)]
struct PyRollRms {
    roll: f64,
    roll_rate: f64,
}

#[pymethods]
impl PyRollRms {
    fn __repr__(&self) -> String {
        format!("RollRms(roll={:?}, roll_rate={:?})", self.roll, self.roll_rate)
    }
}

/// Spectral RMS of roll (rad) and roll rate (rad/s) of the RAO model (eqs 3.1, 3.16).
#[pyfunction(name = "roll_spectral_rms")]
fn rolldamp_roll_spectral_rms(
    #[pyo3(from_py_with = arg::hs)] hs: f64,
    #[pyo3(from_py_with = arg::t1)] t1: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
    #[pyo3(from_py_with = arg::speed)] speed: f64,
    #[pyo3(from_py_with = arg::w0)] w0: f64,
    #[pyo3(from_py_with = arg::zeta)] zeta: f64,
    #[pyo3(from_py_with = arg::w_max)] w_max: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
) -> PyResult<PyRollRms> {
    let (roll, roll_rate) = crate::convert::finite(roll_spectral_rms(hs, t1, chi, speed, w0, zeta, w_max, n))?;
    Ok(PyRollRms { roll, roll_rate })
}

crate::convert::register! {
    fn rolldamp_zero_output_sim, PyRollRms, fn rolldamp_roll_spectral_rms
}
