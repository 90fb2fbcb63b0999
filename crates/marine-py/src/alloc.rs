//! Bindings of `marine_core::alloc`: configuration matrix, DLS, static / dynamic / QP allocators,
//! fixed-direction QP allocator.

use marine_core::alloc::{
    AllocOutput, AzimuthGeometry, DynamicAllocator as CoreDynamic, DynamicConfig, FixedQpAllocator as CoreFixedQp,
    FixedQpConfig, FixedQpOutput, QpAllocator as CoreQp, QpConfig, QpSolver, StaticAllocator as CoreStatic,
    dls_pinv_apply,
};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{dmat, rows_to_py2, svec, to_py1, to_py1_raw, to_py2, vec_finite};
use crate::errors::{IntoPyResult, config_err};

type StepOut<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Vec<bool>,
    f64,
);
type RunOut<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, numpy::PyArray2<bool>>,
);

fn geometry(lx: &PyReadonlyArray1<'_, f64>, ly: &PyReadonlyArray1<'_, f64>) -> PyResult<AzimuthGeometry> {
    AzimuthGeometry::new(&vec_finite("lx", lx)?, &vec_finite("ly", ly)?).py()
}

fn out_to_py<'py>(py: Python<'py>, o: &AllocOutput) -> PyResult<StepOut<'py>> {
    Ok((
        to_py1(py, o.alpha.as_slice().to_vec())?,
        to_py1(py, o.f.as_slice().to_vec())?,
        to_py1(py, o.tau_achieved.as_slice().to_vec())?,
        to_py1(py, o.slack.as_slice().to_vec())?,
        o.saturated.clone(),
        o.scale,
    ))
}

/// Buffers for a batch run.
struct RunBuf {
    n: usize,
    alpha: Vec<f64>,
    f: Vec<f64>,
    tau: Vec<f64>,
    slack: Vec<f64>,
    sat: Vec<bool>,
}

impl RunBuf {
    fn new(steps: usize, n: usize) -> Self {
        Self {
            n,
            alpha: Vec::with_capacity(steps * n),
            f: Vec::with_capacity(steps * n),
            tau: Vec::with_capacity(steps * 3),
            slack: Vec::with_capacity(steps * 3),
            sat: Vec::with_capacity(steps * n),
        }
    }
    fn push(&mut self, o: &AllocOutput) {
        self.alpha.extend_from_slice(o.alpha.as_slice());
        self.f.extend_from_slice(o.f.as_slice());
        self.tau.extend_from_slice(o.tau_achieved.as_slice());
        self.slack.extend_from_slice(o.slack.as_slice());
        self.sat.extend_from_slice(&o.saturated);
    }
    fn into_py(self, py: Python<'_>, steps: usize) -> PyResult<RunOut<'_>> {
        let sat = numpy::ndarray::Array2::from_shape_vec((steps, self.n), self.sat)
            .map_err(|e| config_err("saturated", e, "a consistent shape"))?;
        Ok((
            rows_to_py2(py, steps, self.n, self.alpha)?,
            rows_to_py2(py, steps, self.n, self.f)?,
            rows_to_py2(py, steps, 3, self.tau)?,
            rows_to_py2(py, steps, 3, self.slack)?,
            numpy::IntoPyArray::into_pyarray(sat, py),
        ))
    }
}

fn taus(tau: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Vector3<f64>>> {
    let m = dmat("tau", tau)?;
    if m.ncols() != 3 {
        return Err(config_err("tau", format!("shape {:?}", tau.shape()), "shape (steps, 3)"));
    }
    Ok((0..m.nrows()).map(|k| Vector3::new(m[(k, 0)], m[(k, 1)], m[(k, 2)])).collect())
}

/// Configuration matrix T(alpha) (3 x n) of eq (5.1) for azimuths at (lx, ly) (m), alpha (rad).
#[pyfunction]
fn alloc_t_matrix<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::lx)] lx: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::ly)] ly: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::alpha)] alpha: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let g = geometry(&lx, &ly)?;
    to_py2(py, &g.t_matrix(&vec_finite("alpha", &alpha)?).py()?)
}

/// Extended-thrust matrix A (3 x 2n) of eq (5.2).
#[pyfunction]
fn alloc_a_matrix<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::lx)] lx: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::ly)] ly: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &geometry(&lx, &ly)?.a_matrix())
}

/// Damped-least-squares thrusts f = T^T (T T^T + lambda^2 I)^-1 tau (eq 4.76).
#[pyfunction]
#[allow(non_snake_case)]
fn alloc_dls<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::T)] T: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::lam)] lam: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let t = dmat("T", &T)?;
    let tau: Vector3<f64> = svec("tau", &tau)?;
    let mut f = vec![0.0; t.ncols()];
    dls_pinv_apply(&t, &tau, lam, &mut f).py()?;
    to_py1(py, f)
}

/// Static allocation (eqs 4.69-4.71) with the optional eq (4.70) low-pass demand filter.
#[pyclass(module = "marine._core")]
struct StaticAllocator {
    inner: CoreStatic,
}

#[pymethods]
impl StaticAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, lp_time_constant = None))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::lp_time_constant)] lp_time_constant: Option<
            PyReadonlyArray1<'_, f64>,
        >,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let tc: Option<Vector3<f64>> = lp_time_constant.map(|a| svec("lp_time_constant", &a)).transpose()?;
        Ok(Self { inner: CoreStatic::new(g, &vec_finite("f_max", &f_max)?, tc.as_ref(), h).py()? })
    }

    /// One step: returns (alpha, f, tau_achieved, slack, saturated, scale).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<StepOut<'py>> {
        let tau: Vector3<f64> = svec("tau", &tau)?;
        let o = self.inner.step(&tau).py()?;
        out_to_py(py, o)
    }

    /// Steps through the rows of `tau` (steps, 3): returns (alpha, f, tau_achieved, slack, saturated) histories.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<RunOut<'py>> {
        let ts = taus(&tau)?;
        let n = self.inner.geometry().n();
        let inner = &mut self.inner;
        let buf = py
            .detach(|| {
                let mut b = RunBuf::new(ts.len(), n);
                for t in &ts {
                    b.push(inner.step(t)?);
                }
                Ok::<_, marine_core::MarineError>(b)
            })
            .py()?;
        buf.into_py(py, ts.len())
    }

    /// Sets the low-pass filter state (N, N, N m); ConfigError if the filter is disabled.
    fn reset_filter(
        &mut self,
        #[pyo3(from_py_with = crate::convert::arg::state)] state: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let s: Vector3<f64> = svec("state", &state)?;
        match self.inner.low_pass_mut() {
            Some(lp) => {
                lp.reset(&s);
                Ok(())
            }
            None => Err(config_err("lp_time_constant", "None", "a low-pass filter to reset")),
        }
    }
}

/// Dynamic allocation (eqs 4.72-4.76): LP static part + HP part through the Jacobian + DLS.
#[pyclass(module = "marine._core")]
struct DynamicAllocator {
    inner: CoreDynamic,
    n: usize,
}

#[pymethods]
impl DynamicAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, lp_time_constant, hp_omega_n, hp_zeta, hp_gain = None, dls_lambda = 0.1, jacobian_lambda = 0.1))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::lp_time_constant)] lp_time_constant: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::hp_omega_n)] hp_omega_n: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::hp_zeta)] hp_zeta: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::hp_gain)] hp_gain: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::dls_lambda)] dls_lambda: f64,
        #[pyo3(from_py_with = crate::convert::arg::jacobian_lambda)] jacobian_lambda: f64,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let n = g.n();
        let cfg = DynamicConfig {
            lp_time_constant: svec("lp_time_constant", &lp_time_constant)?,
            hp_omega_n: svec("hp_omega_n", &hp_omega_n)?,
            hp_zeta: svec("hp_zeta", &hp_zeta)?,
            hp_gain: hp_gain.map(|a| svec("hp_gain", &a)).transpose()?,
            dls_lambda,
            jacobian_lambda,
            h,
        };
        Ok(Self { inner: CoreDynamic::new(g, &vec_finite("f_max", &f_max)?, &cfg).py()?, n })
    }

    /// One step: returns (alpha, f, tau_achieved, slack, saturated, scale).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<StepOut<'py>> {
        let tau: Vector3<f64> = svec("tau", &tau)?;
        let o = self.inner.step(&tau).py()?;
        out_to_py(py, o)
    }

    /// Static part (alpha_bar, f_bar) of the last step, before superposition.
    fn static_part<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let o = self.inner.static_part();
        (to_py1_raw(py, o.alpha.as_slice().to_vec()), to_py1_raw(py, o.f.as_slice().to_vec()))
    }

    /// Band-pass gains K_i in use.
    fn hp_gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.hp_gains().as_slice().to_vec())
    }

    /// Steps through the rows of `tau` (steps, 3): returns (alpha, f, tau_achieved, slack, saturated) histories.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<RunOut<'py>> {
        let ts = taus(&tau)?;
        let n = self.n;
        let inner = &mut self.inner;
        let buf = py
            .detach(|| {
                let mut b = RunBuf::new(ts.len(), n);
                for t in &ts {
                    b.push(inner.step(t)?);
                }
                Ok::<_, marine_core::MarineError>(b)
            })
            .py()?;
        buf.into_py(py, ts.len())
    }
}

/// QP solver by name: "active_set" (Clarabel as fallback) or "clarabel".
fn qp_solver(name: &str) -> PyResult<QpSolver> {
    QpSolver::parse("alloc.qp.solver", name).py()
}

/// Constrained QP allocation (active set, Clarabel fallback): thrust circles, azimuth rates, forbidden sectors, slack.
#[pyclass(module = "marine._core")]
struct QpAllocator {
    inner: CoreQp,
    n: usize,
}

#[pymethods]
impl QpAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, rate_max = None, forbidden = None, alpha0 = None, w_thrust = None, w_change = 0.0, rho_slack = 1e3, w_slack = 1e4, max_iter = 50, tol = 1e-10, tol_gap = 1e-8, solver = None))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::rate_max)] rate_max: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::forbidden)] forbidden: Option<Vec<Vec<(f64, f64)>>>,
        #[pyo3(from_py_with = crate::convert::arg::alpha0)] alpha0: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::w_thrust)] w_thrust: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::w_change)] w_change: f64,
        #[pyo3(from_py_with = crate::convert::arg::rho_slack)] rho_slack: f64,
        #[pyo3(from_py_with = crate::convert::arg::w_slack)] w_slack: f64,
        #[pyo3(from_py_with = crate::convert::arg::max_iter)] max_iter: u32,
        #[pyo3(from_py_with = crate::convert::arg::tol)] tol: f64,
        #[pyo3(from_py_with = crate::convert::arg::tol_gap)] tol_gap: f64,
        #[pyo3(from_py_with = crate::convert::arg::solver)] solver: Option<String>,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let n = g.n();
        let mut cfg = QpConfig::new(&vec_finite("f_max", &f_max)?, h);
        if let Some(r) = rate_max {
            // inf allowed: copy without the finiteness check
            cfg.rate_max = r.as_array().iter().copied().collect();
        }
        if let Some(fb) = forbidden {
            cfg.forbidden = fb;
        }
        if let Some(a) = alpha0 {
            cfg.alpha0 = vec_finite("alpha0", &a)?;
        }
        if let Some(w) = w_thrust {
            cfg.w_thrust = vec_finite("w_thrust", &w)?;
        }
        cfg.w_change = w_change;
        cfg.rho_slack = rho_slack;
        cfg.w_slack = w_slack;
        cfg.max_iter = max_iter;
        cfg.tol = tol;
        cfg.tol_gap = tol_gap;
        cfg.solver = qp_solver(solver.as_deref().unwrap_or("active_set"))?;
        Ok(Self { inner: CoreQp::new(g, cfg).py()?, n })
    }

    /// Allocates `tau` (N, N, N m): returns (alpha, f, tau_achieved, slack, saturated, scale).
    fn allocate<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<StepOut<'py>> {
        let tau: Vector3<f64> = svec("tau", &tau)?;
        let inner = &mut self.inner;
        py.detach(|| inner.allocate(&tau).map(|_| ())).py()?;
        out_to_py(py, self.inner_out())
    }

    /// Allocates each row of `tau` (steps, 3): returns (alpha, f, tau_achieved, slack, saturated) histories.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<RunOut<'py>> {
        let ts = taus(&tau)?;
        let n = self.n;
        let inner = &mut self.inner;
        let buf = py
            .detach(|| {
                let mut b = RunBuf::new(ts.len(), n);
                for t in &ts {
                    b.push(inner.allocate(t)?);
                }
                Ok::<_, marine_core::MarineError>(b)
            })
            .py()?;
        buf.into_py(py, ts.len())
    }

    /// Admissible azimuth interval (lo, hi) (rad, unwrapped around the previous angle) of thruster i at the last step.
    fn last_sector(&self, #[pyo3(from_py_with = crate::convert::arg::i)] i: usize) -> PyResult<(f64, f64)> {
        self.inner.last_sector(i).ok_or_else(|| config_err("i", i, &format!("a thruster index < {}", self.n)))
    }

    /// (status, iterations) of the last Clarabel solve.
    fn last_solve(&self) -> (String, u32) {
        self.inner.last_solve()
    }

    /// (whether the last step needed the backup solver, number of steps that did so).
    fn fallback_use(&self) -> (bool, u64) {
        self.inner.fallback_use()
    }

    /// Current azimuth angles (rad).
    fn alpha<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.alpha().to_vec())
    }

    /// Sets the azimuth angles (rad) and forgets the previous thrust.
    fn reset(
        &mut self,
        #[pyo3(from_py_with = crate::convert::arg::alpha)] alpha: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        self.inner.reset(&vec_finite("alpha", &alpha)?).py()
    }
}

impl QpAllocator {
    fn inner_out(&self) -> &AllocOutput {
        self.inner.output()
    }
}

type FixedStep<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Vec<bool>);
type FixedRun<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, numpy::PyArray2<bool>>,
);

fn fixed_out_to_py<'py>(py: Python<'py>, o: &FixedQpOutput) -> PyResult<FixedStep<'py>> {
    Ok((
        to_py1(py, o.u.as_slice().to_vec())?,
        to_py1(py, o.tau_achieved.as_slice().to_vec())?,
        to_py1(py, o.slack.as_slice().to_vec())?,
        o.at_limit.clone(),
    ))
}

/// Constrained QP allocation for fixed-direction thrusters `tau = T_bar u` (eq 4.6): box and
/// rate limits, equality pairs (eq 4.7), slack; `solver` "active_set" (default, Clarabel as
/// fallback) or "clarabel".
#[pyclass(module = "marine._core")]
struct FixedQpAllocator {
    inner: CoreFixedQp,
    n: usize,
}

#[pymethods]
impl FixedQpAllocator {
    #[new]
    #[pyo3(signature = (t_bar, u_min, u_max, h, rate_max = None, pairs = None, w_thrust = None, w_change = 0.0, rho_slack = 1e3, w_slack = 1e4, max_iter = 50, tol = 1e-10, tol_gap = 1e-8, solver = None))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u_min)] u_min: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u_max)] u_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::rate_max)] rate_max: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::pairs)] pairs: Option<Vec<(usize, usize)>>,
        #[pyo3(from_py_with = crate::convert::arg::w_thrust)] w_thrust: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::w_change)] w_change: f64,
        #[pyo3(from_py_with = crate::convert::arg::rho_slack)] rho_slack: f64,
        #[pyo3(from_py_with = crate::convert::arg::w_slack)] w_slack: f64,
        #[pyo3(from_py_with = crate::convert::arg::max_iter)] max_iter: u32,
        #[pyo3(from_py_with = crate::convert::arg::tol)] tol: f64,
        #[pyo3(from_py_with = crate::convert::arg::tol_gap)] tol_gap: f64,
        #[pyo3(from_py_with = crate::convert::arg::solver)] solver: Option<String>,
    ) -> PyResult<Self> {
        let t = dmat("t_bar", &t_bar)?;
        let n = t.ncols();
        // limits: finiteness checked by the core (named fields)
        let lo: Vec<f64> = u_min.as_array().iter().copied().collect();
        let hi: Vec<f64> = u_max.as_array().iter().copied().collect();
        let mut cfg = FixedQpConfig::new(t, &lo, &hi, h);
        if let Some(r) = rate_max {
            // inf allowed: copy without the finiteness check
            cfg.rate_max = r.as_array().iter().copied().collect();
        }
        if let Some(p) = pairs {
            cfg.pairs = p.into_iter().map(|(a, b)| [a, b]).collect();
        }
        if let Some(w) = w_thrust {
            cfg.w_thrust = vec_finite("w_thrust", &w)?;
        }
        cfg.w_change = w_change;
        cfg.rho_slack = rho_slack;
        cfg.w_slack = w_slack;
        cfg.max_iter = max_iter;
        cfg.tol = tol;
        cfg.tol_gap = tol_gap;
        cfg.solver = QpSolver::parse("alloc.fixed_qp.solver", solver.as_deref().unwrap_or("active_set")).py()?;
        Ok(Self { inner: CoreFixedQp::new(cfg).py()?, n })
    }

    /// Allocates `tau` (N, N, N m): returns (u, tau_achieved, slack, at_limit).
    fn allocate<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<FixedStep<'py>> {
        let tau: Vector3<f64> = svec("tau", &tau)?;
        let inner = &mut self.inner;
        py.detach(|| inner.allocate(&tau).map(|_| ())).py()?;
        fixed_out_to_py(py, self.inner.output())
    }

    /// Allocates each row of `tau` (steps, 3): returns (u, tau_achieved, slack, at_limit) histories.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<FixedRun<'py>> {
        let ts = taus(&tau)?;
        let n = self.n;
        let steps = ts.len();
        let inner = &mut self.inner;
        let (u, ta, sl, lim) = py
            .detach(|| {
                let (mut u, mut ta, mut sl, mut lim) = (
                    Vec::with_capacity(steps * n),
                    Vec::with_capacity(steps * 3),
                    Vec::with_capacity(steps * 3),
                    Vec::with_capacity(steps * n),
                );
                for t in &ts {
                    let o = inner.allocate(t)?;
                    u.extend_from_slice(o.u.as_slice());
                    ta.extend_from_slice(o.tau_achieved.as_slice());
                    sl.extend_from_slice(o.slack.as_slice());
                    lim.extend_from_slice(&o.at_limit);
                }
                Ok::<_, marine_core::MarineError>((u, ta, sl, lim))
            })
            .py()?;
        let lim = numpy::ndarray::Array2::from_shape_vec((steps, n), lim)
            .map_err(|e| config_err("at_limit", e, "a consistent shape"))?;
        Ok((
            rows_to_py2(py, steps, n, u)?,
            rows_to_py2(py, steps, 3, ta)?,
            rows_to_py2(py, steps, 3, sl)?,
            numpy::IntoPyArray::into_pyarray(lim, py),
        ))
    }

    /// (status, iterations) of the last Clarabel solve.
    fn last_solve(&self) -> (String, u32) {
        self.inner.last_solve()
    }

    /// Number of independent unknowns after the pair elimination.
    fn n_groups(&self) -> usize {
        self.inner.n_groups()
    }

    /// Generalised-force normalisation sigma (N, N, N m).
    fn slack_scale<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.slack_scale().as_slice().to_vec())
    }

    /// Previous-step thrusts (N).
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.u().to_vec())
    }

    /// Sets the previous thrusts (N; within limits, equal within pairs).
    fn reset(&mut self, #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.reset(&vec_finite("u", &u)?).py()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(alloc_t_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(alloc_a_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(alloc_dls, m)?)?;
    m.add_class::<StaticAllocator>()?;
    m.add_class::<DynamicAllocator>()?;
    m.add_class::<QpAllocator>()?;
    m.add_class::<FixedQpAllocator>()?;
    Ok(())
}
