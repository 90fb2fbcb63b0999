//! Bindings of `marine_core::rrd` (submodule `marine._core.rrd`): the discrete-time LTI roll-damping controller.

use marine_core::rrd::{DiscreteLti as CoreLti, Discretisation};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{Floats, arg, dmat, pymethods_with_getters, rows_to_py2, to_py1, to_py2_raw};
use crate::errors::{IntoPyResult, config_err};

/// The discrete matrices of a :class:`DiscreteLti` (a frozen result of
/// :meth:`DiscreteLti.matrices`): ``x[k+1] = A x[k] + B y[k]``, ``u[k] = C x[k] + D y[k]``.
///
/// Attributes
/// ----------
/// A : numpy.ndarray, shape (n_states, n_states)
///     Discrete state matrix Ad (dimensionless: state per state over one sample).
/// B : numpy.ndarray, shape (n_states, n_in)
///     Discrete input matrix Bd (state per unit input).
/// C : numpy.ndarray, shape (n_out, n_states)
///     Output matrix Cd (output per state).
/// D : numpy.ndarray, shape (n_out, n_in)
///     Feedthrough Dd (output per unit input).
#[pyclass(module = "marine._core.rrd", frozen, get_all)]
pub struct DiscreteMatrices {
    A: Py<PyArray2<f64>>,
    B: Py<PyArray2<f64>>,
    C: Py<PyArray2<f64>>,
    D: Py<PyArray2<f64>>,
}

#[pymethods]
impl DiscreteMatrices {
    fn __repr__(&self, py: Python<'_>) -> String {
        let (a, b, c) = (self.A.bind(py).shape(), self.B.bind(py).shape(), self.C.bind(py).shape());
        format!("DiscreteMatrices(n_states={}, n_in={}, n_out={})", a[0], b[1], c[0])
    }
}

/// Discrete-time LTI system x[k+1] = Ad x + Bd y, u = Cd x + Dd y (discretised from continuous A, B, C, D;
/// `method` "zoh", "tustin" or "bilinear", None is the core's `Discretisation::default()`, ZOH).
#[pyclass(module = "marine._core.rrd")]
pub struct DiscreteLti {
    pub(crate) inner: CoreLti,
}

pymethods_with_getters! {
impl DiscreteLti {
    calls {
        /// Sampling time, s.
        ts: f64,
        /// (n_states, n_in, n_out).
        dims: (usize, usize, usize),
    }
    arrays {
        /// Current state.
        state,
    }
    #[new]
    #[pyo3(signature = (A, B, C, D, ts, method = None))]
    fn new(
        #[pyo3(from_py_with = arg::A)] A: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::B)] B: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::C)] C: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::ts)] ts: f64,
        method: Option<&str>,
    ) -> PyResult<Self> {
        let m = method.map_or(Ok(Discretisation::default()), Discretisation::parse).py()?;
        let inner =
            CoreLti::from_continuous(&dmat("A", &A)?, &dmat("B", &B)?, &dmat("C", &C)?, &dmat("D", &D)?, ts, m).py()?;
        Ok(Self { inner })
    }

    /// SISO sample: u = step(y).
    fn step(&mut self, #[pyo3(from_py_with = arg::y)] y: f64) -> PyResult<f64> {
        self.inner.step_siso(y).py()
    }

    /// MIMO sample: u = step_vec(y), y of length n_in.
    fn step_vec<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::y)] y: Floats,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut u = vec![0.0; self.inner.dims().2];
        self.inner.step_into(&y, &mut u).py()?;
        to_py1(py, u)
    }

    /// Runs over a (n_steps, n_in) input sequence from the current state; returns (n_steps, n_out).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::y)] y: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let shape = y.shape();
        let (_, n_in, n_out) = self.inner.dims();
        if shape[1] != n_in {
            return Err(config_err("y", format!("shape ({}, {})", shape[0], shape[1]), &format!("shape (n, {n_in})")));
        }
        let n_steps = shape[0];
        let flat: Vec<f64> = y.as_array().iter().copied().collect();
        marine_core::error::check::all_finite("y", &flat).py()?;
        let inner = &mut self.inner;
        let out = py.detach(move || -> marine_core::Result<Vec<f64>> {
            let mut out = vec![0.0; n_steps * n_out];
            for (yk, uk) in flat.chunks_exact(n_in).zip(out.chunks_exact_mut(n_out)) {
                inner.step_into(yk, uk)?;
            }
            Ok(out)
        });
        rows_to_py2(py, n_steps, n_out, out.py()?)
    }

    /// Resets the state to zero.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Sets the state vector.
    fn set_state(&mut self, #[pyo3(from_py_with = arg::x)] x: Floats) -> PyResult<()> {
        self.inner.set_state(&x).py()
    }

    /// The :class:`DiscreteMatrices` (Ad, Bd, Cd, Dd).
    fn matrices(&self, py: Python<'_>) -> DiscreteMatrices {
        let (a, b, c, d) = self.inner.matrices();
        DiscreteMatrices {
            A: to_py2_raw(py, a).unbind(),
            B: to_py2_raw(py, b).unbind(),
            C: to_py2_raw(py, c).unbind(),
            D: to_py2_raw(py, d).unbind(),
        }
    }
}
}

crate::convert::register! {
    DiscreteLti, DiscreteMatrices
}
