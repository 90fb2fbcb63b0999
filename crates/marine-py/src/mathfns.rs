//! Bindings of `marine_core::{math, kinematics, integrate, parallel}`.

use marine_core::caps;
use marine_core::{kinematics, math, parallel};
use nalgebra::{DVector, Vector3, Vector6};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{dmat, rows_to_py2, svec, to_py1, to_py2, vec_finite};
use crate::errors::{IntoPyResult, config_err};

/// Seed of run `index` of a batch with root seed `root_seed` (both in [0, 2**64)): the SplitMix64
/// finaliser of `root_seed + (index + 1) * 0x9E3779B97F4A7C15` (wrapping), the one seed rule of
/// `marine.sweep` and the FDI campaign.
#[pyfunction]
fn run_seed(
    #[pyo3(from_py_with = crate::convert::arg::root_seed)] root_seed: u64,
    #[pyo3(from_py_with = crate::convert::arg::index)] index: u64,
) -> u64 {
    parallel::run_seed(root_seed, index)
}

/// Smallest signed angle of every entry, wrapped to [-pi, pi) (rad).
#[pyfunction]
fn ssa<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::angle)] angle: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v: Vec<f64> = angle.as_array().iter().map(|&a| math::ssa(a)).collect();
    to_py1(py, v)
}

/// Rotation matrix R_b^n (zyx Euler angles, rad).
#[pyfunction]
fn rzyx<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::phi)] phi: f64,
    #[pyo3(from_py_with = crate::convert::arg::theta)] theta: f64,
    #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &math::rzyx(phi, theta, psi))
}

/// Attitude transformation T(Theta) (zyx Euler angles, rad).
#[pyfunction]
fn tzyx<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::phi)] phi: f64,
    #[pyo3(from_py_with = crate::convert::arg::theta)] theta: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &math::tzyx(phi, theta).py()?)
}

/// Skew-symmetric matrix S(a), S(a) b = a x b.
#[pyfunction]
fn smtrx<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::a)] a: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a: Vector3<f64> = svec("a", &a)?;
    to_py2(py, &math::smtrx(&a))
}

/// 3-DOF rotation R(psi) of eq (4.2).
#[pyfunction]
fn rot_z<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &math::rot_z(psi))
}

/// 6-DOF J(eta) = blockdiag(R_zyx, T_zyx).
#[pyfunction]
fn j_6dof<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::eta)] eta: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let eta: Vector6<f64> = svec("eta", &eta)?;
    to_py2(py, &kinematics::j_6dof(&eta).py()?)
}

/// Zero-order-hold discretisation (Van Loan): returns (A_d, B_d).
#[pyfunction]
#[allow(non_snake_case)]
fn zoh<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::B)] B: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let (ad, bd) = math::zoh(&dmat("A", &A)?, &dmat("B", &B)?, h).py()?;
    Ok((to_py2(py, &ad)?, to_py2(py, &bd)?))
}

/// Integrates the linear system x_dot = A x with fixed step h: returns (n_steps + 1, n) states.
#[pyfunction]
#[pyo3(signature = (A, x0, h, n_steps, method = "rk4"))]
#[allow(non_snake_case)]
fn integrate_linear<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::x0)] x0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n_steps)] n_steps: usize,
    method: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = dmat("A", &A)?;
    let x0 = DVector::from_vec(vec_finite("x0", &x0)?);
    let n = x0.len();
    if a.shape() != (n, n) {
        return Err(config_err("A", format!("shape {:?}", a.shape()), &format!("shape ({n}, {n}) to match x0")));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(config_err("h", h, "a finite step > 0"));
    }
    let rk4 = match method {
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_seed, m)?)?;
    m.add_function(wrap_pyfunction!(ssa, m)?)?;
    m.add_function(wrap_pyfunction!(rzyx, m)?)?;
    m.add_function(wrap_pyfunction!(tzyx, m)?)?;
    m.add_function(wrap_pyfunction!(smtrx, m)?)?;
    m.add_function(wrap_pyfunction!(rot_z, m)?)?;
    m.add_function(wrap_pyfunction!(j_6dof, m)?)?;
    m.add_function(wrap_pyfunction!(zoh, m)?)?;
    m.add_function(wrap_pyfunction!(integrate_linear, m)?)?;
    Ok(())
}
