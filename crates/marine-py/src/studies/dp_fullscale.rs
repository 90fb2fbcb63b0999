//! Bindings of `marine_core::studies::dp_fullscale`: full-scale station keeping (supply vessel, OSV).

use marine_core::studies::dp_fullscale::{FullScaleOptions, run};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{arg, or_default};
use crate::errors::IntoPyResult;

/// Full-scale station keeping (supply vessel or OSV) in a moderate sea with the Ch. 5 DP loop
/// (`marine_core::studies::dp_fullscale`); returns (channel names, data) sampled at 1 s. `None`
/// arguments take `FullScaleOptions::new`'s values (1200 s, Hs 2 m, wind 10 m/s, current 0.5 m/s,
/// fixed azimuths).
#[pyfunction]
#[pyo3(signature = (vessel, law, seed, duration = None, hs = None, wind_speed = None, current_speed = None, free_azimuths = None))]
fn run_fullscale_case<'py>(
    py: Python<'py>,
    vessel: &str,
    law: &str,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
    #[pyo3(from_py_with = arg::duration)] duration: Option<f64>,
    #[pyo3(from_py_with = arg::hs)] hs: Option<f64>,
    #[pyo3(from_py_with = arg::wind_speed)] wind_speed: Option<f64>,
    #[pyo3(from_py_with = arg::current_speed)] current_speed: Option<f64>,
    free_azimuths: Option<bool>,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let d = FullScaleOptions::new(vessel, law, seed);
    let opts = or_default!(FullScaleOptions from d { duration, hs, wind_speed, current_speed, free_azimuths, ..d });
    let traj = crate::parallel::detach_interruptible(py, || run(&opts))?.py()?;
    let cols = traj.names.len();
    Ok((traj.names, crate::convert::rows_to_py2(py, traj.rows, cols, traj.data)?))
}

crate::convert::register! {
    fn run_fullscale_case
}
