//! Bindings of `marine_core::kinematics`: the 6-DOF transformation J(eta).

use marine_core::kinematics;
use nalgebra::Vector6;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{arg, svec, to_py2};
use crate::errors::IntoPyResult;

/// 6-DOF J(eta) = blockdiag(R_zyx, T_zyx).
#[pyfunction]
fn j_6dof<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::eta)] eta: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let eta: Vector6<f64> = svec("eta", &eta)?;
    to_py2(py, &kinematics::j_6dof(&eta).py()?)
}

crate::convert::register! {
    fn j_6dof
}
