//! Bindings of `marine_core::quaternion`: unit quaternions (scalar first) and `Hmtrx`, `vex`.

use marine_core::quaternion as q;
use nalgebra::{Matrix3, Vector3, Vector4};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{Out1, Out2, arg, rows_to_py2, svec, to_py1, to_py2};
use crate::errors::{IntoPyResult, config_err};

fn quat(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Vector4<f64>> {
    svec::<4>(name, a)
}

/// Unit quaternion [eta, eps1, eps2, eps3] of zyx Euler angles (rad), eta >= 0.
#[pyfunction]
fn euler2q(
    #[pyo3(from_py_with = arg::phi)] phi: f64,
    #[pyo3(from_py_with = arg::theta)] theta: f64,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
) -> PyResult<Out1> {
    Ok(Out1::from(&q::euler2q(phi, theta, psi)))
}

/// zyx Euler angles (phi, theta, psi) of a unit quaternion (rad).
#[pyfunction]
fn q2euler(#[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>) -> PyResult<(f64, f64, f64)> {
    q::q2euler(&quat("q", &quaternion)?).py()
}

/// Rotation matrix R(q) = I + 2 eta S(eps) + 2 S(eps)^2.
#[pyfunction]
fn rquat<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v = q::check_unit("q", &quat("q", &quaternion)?).py()?;
    to_py2(py, &q::rquat(&v))
}

/// T(q) (4x3) of q_dot = T(q) omega.
#[pyfunction]
fn tquat(#[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>) -> PyResult<Out2> {
    Ok(Out2::from(&q::tquat(&quat("q", &quaternion)?)))
}

/// Unit quaternion of a rotation matrix (Shepperd), eta >= 0.
#[pyfunction]
fn rot2q<'py>(py: Python<'py>, #[pyo3(from_py_with = arg::R)] R: Matrix3<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    to_py1(py, q::rot2q(&R).py()?.as_slice().to_vec())
}

/// Hamilton product a * b.
#[pyfunction]
fn quatprod(
    #[pyo3(from_py_with = arg::a)] a: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::b)] b: PyReadonlyArray1<'_, f64>,
) -> PyResult<Out1> {
    Ok(Out1::from(&q::quatprod(&quat("a", &a)?, &quat("b", &b)?)))
}

/// Conjugate [eta, -eps].
#[pyfunction]
fn quatconj(#[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>) -> PyResult<Out1> {
    Ok(Out1::from(&q::quatconj(&quat("q", &quaternion)?)))
}

/// q_dot = T(q) omega + gamma/2 (1 - q^T q) q; `gamma` None is the core's `quaternion::GAMMA` (0, no
/// normalisation feedback).
#[pyfunction]
#[pyo3(signature = (quaternion, omega, gamma = None))]
fn q_dot(
    #[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::gamma)] gamma: Option<f64>,
) -> PyResult<Out1> {
    let gamma = gamma.unwrap_or(q::GAMMA);
    if !(gamma.is_finite() && gamma >= 0.0) {
        return Err(config_err("gamma", gamma, "a finite number >= 0"));
    }
    let w: Vector3<f64> = svec("omega", &omega)?;
    Ok(Out1::from(&q::q_dot(&quat("q", &quaternion)?, &w, gamma)))
}

/// Exact step of the quaternion kinematics with omega constant over h, normalised.
#[pyfunction]
fn quat_step<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::quaternion)] quaternion: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let w: Vector3<f64> = svec("omega", &omega)?;
    to_py1(py, q::quat_step(&quat("q", &quaternion)?, &w, h).py()?.as_slice().to_vec())
}

/// Integrates q from q0 over the rows of omega (n, 3), one exact step of h each: (n + 1, 4).
#[pyfunction]
fn quat_integrate<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::q0)] q0: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray2<'_, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let shape = omega.shape();
    if shape[1] != 3 {
        return Err(config_err("omega", format!("shape ({}, {})", shape[0], shape[1]), "shape (n, 3)"));
    }
    if shape[0] > 100_000_000 {
        return Err(config_err("omega", format!("{} rows", shape[0]), "at most 1e8 rows"));
    }
    let w = omega.as_array();
    let ws: Vec<Vector3<f64>> = (0..shape[0]).map(|i| Vector3::new(w[[i, 0]], w[[i, 1]], w[[i, 2]])).collect();
    let mut x = q::check_unit("q0", &quat("q0", &q0)?).py()?;
    let n = ws.len();
    let out = py
        .detach(|| {
            let mut out = Vec::with_capacity((n + 1) * 4);
            out.extend_from_slice(x.as_slice());
            for (i, wi) in ws.iter().enumerate() {
                x = q::quat_step(&x, wi, h).map_err(|e| e.context(&format!("row {i}")))?;
                out.extend_from_slice(x.as_slice());
            }
            Ok::<_, marine_core::MarineError>(out)
        })
        .py()?;
    rows_to_py2(py, n + 1, 4, out)
}

/// H(r) = [I, S(r)^T; 0, I] (6x6).
#[pyfunction]
fn hmtrx(#[pyo3(from_py_with = arg::r)] r: Vector3<f64>) -> PyResult<Out2> {
    Ok(Out2::from(&q::hmtrx(&r)))
}

/// vex(S(a)) = a.
#[pyfunction]
fn vex(#[pyo3(from_py_with = arg::S)] S: Matrix3<f64>) -> PyResult<Out1> {
    Ok(Out1::from(&q::vex(&S)))
}

crate::convert::register! {
    fn euler2q, fn q2euler, fn rquat, fn tquat, fn rot2q, fn quatprod, fn quatconj, fn q_dot, fn quat_step,
    fn quat_integrate, fn hmtrx, fn vex
}
