//! Bindings of `marine_core::math`: angles, rotations, skew matrices and ZOH discretisation.

use marine_core::math;
use nalgebra::Vector3;
use numpy::{PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{Out1, Out2, arg, dmat, to_py2};
use crate::errors::IntoPyResult;

/// Smallest signed angle of every entry, wrapped to [-pi, pi) (rad).
#[pyfunction]
fn ssa<'py>(#[pyo3(from_py_with = arg::angle)] angle: PyReadonlyArray1<'py, f64>) -> PyResult<Out1> {
    let v: Vec<f64> = angle.as_array().iter().map(|&a| math::ssa(a)).collect();
    Ok(Out1(v))
}

/// Rotation matrix R_b^n (zyx Euler angles, rad).
#[pyfunction]
fn rzyx(
    #[pyo3(from_py_with = arg::phi)] phi: f64,
    #[pyo3(from_py_with = arg::theta)] theta: f64,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
) -> PyResult<Out2> {
    Ok(Out2::from(&math::rzyx(phi, theta, psi)))
}

/// Attitude transformation T(Theta) (zyx Euler angles, rad).
#[pyfunction]
fn tzyx<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::phi)] phi: f64,
    #[pyo3(from_py_with = arg::theta)] theta: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &math::tzyx(phi, theta).py()?)
}

/// Skew-symmetric matrix S(a), S(a) b = a x b.
#[pyfunction]
fn smtrx(#[pyo3(from_py_with = arg::a)] a: Vector3<f64>) -> PyResult<Out2> {
    Ok(Out2::from(&math::smtrx(&a)))
}

/// 3-DOF rotation R(psi) of eq (4.2).
#[pyfunction]
fn rot_z(#[pyo3(from_py_with = arg::psi)] psi: f64) -> PyResult<Out2> {
    Ok(Out2::from(&math::rot_z(psi)))
}

/// Zero-order-hold discretisation (Van Loan): returns (A_d, B_d).
#[pyfunction]
fn zoh<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::B)] B: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let (ad, bd) = math::zoh(&dmat("A", &A)?, &dmat("B", &B)?, h).py()?;
    Ok((to_py2(py, &ad)?, to_py2(py, &bd)?))
}

crate::convert::register! {
    fn ssa, fn rzyx, fn tzyx, fn smtrx, fn rot_z, fn zoh
}
