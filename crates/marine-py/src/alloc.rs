//! Bindings of `marine_core::alloc`: configuration matrix, DLS, static / dynamic / QP allocators,
//! fixed-direction QP allocator. These classes are the public `marine.dp` allocators.

use marine_core::alloc::{
    AllocHistory, AllocOutput, AzimuthGeometry, DynamicAllocator as CoreDynamic, DynamicConfig,
    FixedQpAllocator as CoreFixedQp, FixedQpConfig, FixedQpOutput, QpAllocator as CoreQp, QpConfig, QpSolver,
    StaticAllocator as CoreStatic, dls_pinv_apply,
};
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{
    Fast3, Out2, arg, dmat, pymethods_with_getters, rows_to_py2, svec, to_py1, to_py1_raw, to_py2, vec_finite,
};
use crate::errors::{IntoPyResult, config_err};

/// Demands from which an allocation run goes through `parallel::detach_interruptible` (1-5 us each:
/// 10-50 ms).
const ALLOC_LONG: usize = 10_000;

/// One allocation step (a frozen result).
///
/// Attributes
/// ----------
/// alpha : numpy.ndarray, shape (n,)
///     Azimuth angles, rad.
/// f : numpy.ndarray, shape (n,)
///     Thrusts, N.
/// tau_achieved : numpy.ndarray, shape (3,)
///     T(alpha) f, (N, N, N m).
/// slack : numpy.ndarray, shape (3,)
///     Demand - tau_achieved, (N, N, N m): saturation is reported, never silent.
/// saturated : numpy.ndarray of bool, shape (n,)
///     Thrusters at their limit.
/// scale : float
///     Uniform scale factor applied by saturation (1 = none).
#[pyclass(module = "marine._core.alloc", frozen, get_all)]
struct AllocResult {
    alpha: Py<PyArray1<f64>>,
    f: Py<PyArray1<f64>>,
    tau_achieved: Py<PyArray1<f64>>,
    slack: Py<PyArray1<f64>>,
    saturated: Py<PyArray1<bool>>,
    scale: f64,
}

/// Histories of a batch allocation (a frozen result): one row per demand.
///
/// Attributes
/// ----------
/// alpha, f : numpy.ndarray, shape (steps, n)
///     Azimuth angles (rad) and thrusts (N).
/// tau_achieved, slack : numpy.ndarray, shape (steps, 3)
///     Achieved force and unmet part, (N, N, N m).
/// saturated : numpy.ndarray of bool, shape (steps, n)
///     Thrusters at their limit.
#[pyclass(module = "marine._core.alloc", frozen, get_all)]
struct AllocRun {
    alpha: Py<PyArray2<f64>>,
    f: Py<PyArray2<f64>>,
    tau_achieved: Py<PyArray2<f64>>,
    slack: Py<PyArray2<f64>>,
    saturated: Py<PyArray2<bool>>,
}

crate::convert::py_record! {
    /// The last QP solve (a frozen result of ``last_solve()``).
    ///
    /// Attributes
    /// ----------
    /// status : str
    ///     Solver status (Clarabel's name, e.g. ``"Solved"``).
    /// iterations : int
    ///     Iterations of that solve.
    SolveStatus = "SolveStatus" in "marine._core.alloc" { status: String, iterations: u32 }
}

crate::convert::py_record! {
    /// Use of the backup solver (a frozen result of :meth:`QpAllocator.fallback_use`).
    ///
    /// Attributes
    /// ----------
    /// last_step : bool
    ///     The last step needed the backup solver.
    /// steps : int
    ///     Number of steps that needed it since construction.
    FallbackUse = "FallbackUse" in "marine._core.alloc" { last_step: bool, steps: u64 }
}

fn geometry(lx: &PyReadonlyArray1<'_, f64>, ly: &PyReadonlyArray1<'_, f64>) -> PyResult<AzimuthGeometry> {
    AzimuthGeometry::new(&vec_finite("lx", lx)?, &vec_finite("ly", ly)?).py()
}

fn result(py: Python<'_>, o: &AllocOutput) -> PyResult<AllocResult> {
    Ok(AllocResult {
        alpha: to_py1(py, o.alpha.as_slice().to_vec())?.unbind(),
        f: to_py1(py, o.f.as_slice().to_vec())?.unbind(),
        tau_achieved: to_py1(py, o.tau_achieved.as_slice().to_vec())?.unbind(),
        slack: to_py1(py, o.slack.as_slice().to_vec())?.unbind(),
        saturated: o.saturated.clone().into_pyarray(py).unbind(),
        scale: o.scale,
    })
}

/// A (steps, n) bool history as a numpy array.
fn bools2(py: Python<'_>, steps: usize, n: usize, v: Vec<bool>) -> PyResult<Py<PyArray2<bool>>> {
    let a = numpy::ndarray::Array2::from_shape_vec((steps, n), v)
        .map_err(|e| config_err("saturated", e, "a consistent shape"))?;
    Ok(a.into_pyarray(py).unbind())
}

/// A `tau` argument of shape (steps, 3): the demands (N, N, N m), one per row; a non-finite
/// entry or another shape is a `ConfigError` naming it.
struct Taus(Vec<Vector3<f64>>);

impl<'py> crate::convert::Arg<'py> for Taus {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let m = dmat(name, &PyReadonlyArray2::<f64>::extract_arg(name, ob)?)?;
        if m.ncols() != 3 {
            return Err(config_err(name, format!("shape ({}, {})", m.nrows(), m.ncols()), "shape (steps, 3)"));
        }
        Ok(Self((0..m.nrows()).map(|k| Vector3::new(m[(k, 0)], m[(k, 1)], m[(k, 2)])).collect()))
    }
}

/// The histories of a batch allocation as numpy arrays.
fn history(py: Python<'_>, h: AllocHistory) -> PyResult<AllocRun> {
    let (k, n) = (h.steps, h.n);
    Ok(AllocRun {
        alpha: rows_to_py2(py, k, n, h.alpha)?.unbind(),
        f: rows_to_py2(py, k, n, h.f)?.unbind(),
        tau_achieved: rows_to_py2(py, k, 3, h.tau_achieved)?.unbind(),
        slack: rows_to_py2(py, k, 3, h.slack)?.unbind(),
        saturated: bools2(py, k, n, h.saturated)?,
    })
}

/// Configuration matrix T(alpha), shape (3, n), eq (5.1).
///
/// Parameters
/// ----------
/// lx, ly : array_like, shape (n,)
///     Thruster positions, m (x forward, y starboard).
/// alpha : array_like, shape (n,)
///     Azimuth angles, rad.
#[pyfunction]
fn t_matrix<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::lx)] lx: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::ly)] ly: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::alpha)] alpha: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let g = geometry(&lx, &ly)?;
    to_py2(py, &g.t_matrix(&vec_finite("alpha", &alpha)?).py()?)
}

/// Extended-thrust matrix A, shape (3, 2n), eq (5.2): tau = A t (lx, ly in m).
#[pyfunction]
fn a_matrix<'py>(
    #[pyo3(from_py_with = arg::lx)] lx: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::ly)] ly: PyReadonlyArray1<'py, f64>,
) -> PyResult<Out2> {
    Ok(Out2::from(&geometry(&lx, &ly)?.a_matrix()))
}

/// Damped-least-squares thrusts f = T^T (T T^T + lam^2 I)^-1 tau, eq (4.76).
///
/// Parameters
/// ----------
/// T : array_like, shape (3, n)
///     Configuration matrix.
/// tau : array_like, shape (3,)
///     Demand, (N, N, N m).
/// lam : float
///     Damping (>= 0); 0 gives the pseudo-inverse (NumericalError if T is rank deficient).
#[pyfunction]
fn dls<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::T)] T: nalgebra::DMatrix<f64>,
    #[pyo3(from_py_with = arg::tau)] tau: Vector3<f64>,
    #[pyo3(from_py_with = arg::lam)] lam: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let mut f = vec![0.0; T.ncols()];
    dls_pinv_apply(&T, &tau, lam, &mut f).py()?;
    to_py1(py, f)
}

/// Static allocation (eqs 4.69-4.71) with the eq (4.70) low-pass demand filter.
///
/// t = A^+ tau_bar (minimum norm), alpha_i = atan2(t_y,i, t_x,i), f_i = |t_i|, then uniform
/// scaling if a thrust exceeds its limit.
///
/// Parameters
/// ----------
/// lx, ly : array_like, shape (n,)
///     Thruster positions, m.
/// f_max : array_like, shape (n,)
///     Thrust limits, N.
/// h : float
///     Sample time, s.
/// lp_time_constant : array_like, shape (3,), optional
///     Low-pass time constants T_i, s (Ch. 5: 10 s); None disables the filter.
#[pyclass(module = "marine._core.alloc")]
struct StaticAllocator {
    inner: CoreStatic,
}

#[pymethods]
impl StaticAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, lp_time_constant = None))]
    fn new(
        #[pyo3(from_py_with = arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::lp_time_constant)] lp_time_constant: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let tc: Option<Vector3<f64>> = lp_time_constant.map(|a| svec("lp_time_constant", &a)).transpose()?;
        Ok(Self { inner: CoreStatic::new(g, &vec_finite("f_max", &f_max)?, tc.as_ref(), h).py()? })
    }

    /// Allocates one demand tau (N, N, N m): an :class:`AllocResult`.
    fn step(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Fast3) -> PyResult<AllocResult> {
        result(py, self.inner.step(&Vector3::from(tau.0)).py()?)
    }

    /// Allocates each row of tau, shape (steps, 3) (one demand of shape (3,) is one row): an :class:`AllocRun`.
    fn run(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Taus) -> PyResult<AllocRun> {
        let (ts, inner) = (tau.0, &mut self.inner);
        history(py, crate::parallel::detach_if(py, ts.len() >= ALLOC_LONG, || inner.run(&ts))?.py()?)
    }

    /// Sets the low-pass filter state (N, N, N m); ConfigError if the filter is disabled.
    fn reset_filter(&mut self, #[pyo3(from_py_with = arg::state)] state: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let s: Vector3<f64> = svec("state", &state)?;
        let lp = self.inner.low_pass_mut();
        lp.map(|lp| lp.reset(&s)).ok_or_else(|| config_err("lp_time_constant", "None", "a low-pass filter to reset"))
    }
}

/// Dynamic allocation (eqs 4.72-4.76): LP static part + band-pass part via the Jacobian + DLS.
///
/// Parameters
/// ----------
/// lx, ly : array_like, shape (n,)
///     Thruster positions, m.
/// f_max : array_like, shape (n,)
///     Thrust limits, N.
/// h : float
///     Sample time, s.
/// lp_time_constant : array_like, shape (3,), optional
///     LP time constants, s (None: Ch. 5, 10 s).
/// hp_omega_n : array_like, shape (3,), optional
///     Band-pass natural frequencies, rad/s (None: Ch. 5, 0.63).
/// hp_zeta : array_like, shape (3,), optional
///     Band-pass damping, - (None: Ch. 5, 1).
/// hp_gain : array_like, shape (3,), optional
///     Band-pass gains K_i; None = 2 zeta w_n (unit gain at w_n).
/// dls_lambda : float, optional
///     DLS damping of eq (4.76), - (None: 0.1).
/// jacobian_lambda : float, optional
///     DLS damping of the Jacobian inverse (> 0; None: 0.1).
#[pyclass(module = "marine._core.alloc")]
struct DynamicAllocator {
    inner: CoreDynamic,
}

#[pymethods]
impl DynamicAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, lp_time_constant = None, hp_omega_n = None, hp_zeta = None, hp_gain = None, dls_lambda = None, jacobian_lambda = None))]
    fn new(
        #[pyo3(from_py_with = arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::lp_time_constant)] lp_time_constant: Option<[f64; 3]>,
        #[pyo3(from_py_with = arg::hp_omega_n)] hp_omega_n: Option<[f64; 3]>,
        #[pyo3(from_py_with = arg::hp_zeta)] hp_zeta: Option<[f64; 3]>,
        #[pyo3(from_py_with = arg::hp_gain)] hp_gain: Option<[f64; 3]>,
        #[pyo3(from_py_with = arg::dls_lambda)] dls_lambda: Option<f64>,
        #[pyo3(from_py_with = arg::jacobian_lambda)] jacobian_lambda: Option<f64>,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let d = DynamicConfig::chapter5();
        let cfg = DynamicConfig {
            lp_time_constant: lp_time_constant.map_or(d.lp_time_constant, Vector3::from),
            hp_omega_n: hp_omega_n.map_or(d.hp_omega_n, Vector3::from),
            hp_zeta: hp_zeta.map_or(d.hp_zeta, Vector3::from),
            hp_gain: hp_gain.map(Vector3::from),
            dls_lambda: dls_lambda.unwrap_or(d.dls_lambda),
            jacobian_lambda: jacobian_lambda.unwrap_or(d.jacobian_lambda),
        };
        Ok(Self { inner: CoreDynamic::new(g, &vec_finite("f_max", &f_max)?, &cfg, h).py()? })
    }

    /// Allocates one demand tau (N, N, N m): an :class:`AllocResult`.
    fn step(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Fast3) -> PyResult<AllocResult> {
        result(py, self.inner.step(&Vector3::from(tau.0)).py()?)
    }

    /// The last step's static (LP) part before superposition: an :class:`AllocResult` whose
    /// ``alpha`` (rad) and ``f`` (N) are alpha_bar and f_bar.
    fn static_part(&self, py: Python<'_>) -> PyResult<AllocResult> {
        result(py, self.inner.static_part())
    }

    /// Band-pass gains K_i in use.
    #[getter]
    fn hp_gains<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.hp_gains().as_slice().to_vec())
    }

    /// Allocates each row of tau, shape (steps, 3): an :class:`AllocRun`.
    fn run(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Taus) -> PyResult<AllocRun> {
        let (ts, inner) = (tau.0, &mut self.inner);
        history(py, crate::parallel::detach_if(py, ts.len() >= ALLOC_LONG, || inner.run(&ts))?.py()?)
    }
}

/// Constrained allocation QP: thrust circles, azimuth rates, forbidden sectors, slack.
///
/// Parameters
/// ----------
/// lx, ly : array_like, shape (n,)
///     Thruster positions, m.
/// f_max : array_like, shape (n,)
///     Thrust limits, N.
/// h : float
///     Sample time, s.
/// rate_max : array_like, shape (n,), optional
///     Azimuth rate limits, rad/s (inf = none); None: no limits.
/// forbidden : list of lists of (float, float), optional
///     Per thruster the forbidden (start, end) sectors, rad, swept counter-clockwise.
/// alpha0 : array_like, shape (n,), optional
///     Initial angles, rad (outside forbidden sectors; None: 0).
/// w_thrust : array_like, shape (n,), optional
///     Weights on the normalised thrust, - (None: 1).
/// w_change : float, optional
///     Weight on the change of normalised extended thrust, - (None: 0).
/// rho_slack, w_slack : float, optional
///     2-norm (exact penalty) and quadratic weights on the normalised slack, - (None: 1e3, 1e4).
/// max_iter : int, optional
///     Iteration limit of each solver (None: 50).
/// tol, tol_gap : float, optional
///     Clarabel feasibility and gap tolerances, - (None: 1e-10, 1e-8).
/// solver : {"active_set", "clarabel"}, optional
///     "active_set" (None: dense dual active-set method, Clarabel as checked fallback) or
///     "clarabel" (interior point only).
///
/// Raises
/// ------
/// SolverError
///     From :meth:`allocate` when no solver converges (status and iterations in the message).
#[pyclass(module = "marine._core.alloc")]
struct QpAllocator {
    inner: CoreQp,
    n: usize,
}

/// Overwrites the QP settings shared by both QP allocators where given (None keeps the core default).
macro_rules! qp_common {
    ($cfg:ident, $prefix:literal, $rate_max:ident, $w_thrust:ident, $w_change:ident, $rho_slack:ident,
     $w_slack:ident, $max_iter:ident, $tol:ident, $tol_gap:ident, $solver:ident) => {
        if let Some(r) = $rate_max {
            // inf allowed: copy without the finiteness check
            $cfg.rate_max = r.as_array().iter().copied().collect();
        }
        if let Some(w) = $w_thrust {
            $cfg.w_thrust = vec_finite("w_thrust", &w)?;
        }
        $cfg.w_change = $w_change.unwrap_or($cfg.w_change);
        $cfg.rho_slack = $rho_slack.unwrap_or($cfg.rho_slack);
        $cfg.w_slack = $w_slack.unwrap_or($cfg.w_slack);
        $cfg.max_iter = $max_iter.unwrap_or($cfg.max_iter);
        $cfg.tol = $tol.unwrap_or($cfg.tol);
        $cfg.tol_gap = $tol_gap.unwrap_or($cfg.tol_gap);
        if let Some(s) = $solver {
            $cfg.solver = QpSolver::parse(concat!($prefix, ".solver"), &s).py()?;
        }
    };
}

#[pymethods]
impl QpAllocator {
    #[new]
    #[pyo3(signature = (lx, ly, f_max, h, rate_max = None, forbidden = None, alpha0 = None, w_thrust = None, w_change = None, rho_slack = None, w_slack = None, max_iter = None, tol = None, tol_gap = None, solver = None))]
    fn new(
        #[pyo3(from_py_with = arg::lx)] lx: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::ly)] ly: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::f_max)] f_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::rate_max)] rate_max: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::forbidden)] forbidden: Option<Vec<Vec<(f64, f64)>>>,
        #[pyo3(from_py_with = arg::alpha0)] alpha0: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::w_thrust)] w_thrust: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::w_change)] w_change: Option<f64>,
        #[pyo3(from_py_with = arg::rho_slack)] rho_slack: Option<f64>,
        #[pyo3(from_py_with = arg::w_slack)] w_slack: Option<f64>,
        #[pyo3(from_py_with = arg::max_iter)] max_iter: Option<u32>,
        #[pyo3(from_py_with = arg::tol)] tol: Option<f64>,
        #[pyo3(from_py_with = arg::tol_gap)] tol_gap: Option<f64>,
        #[pyo3(from_py_with = arg::solver)] solver: Option<String>,
    ) -> PyResult<Self> {
        let g = geometry(&lx, &ly)?;
        let n = g.n();
        let mut cfg = QpConfig::new(&vec_finite("f_max", &f_max)?, h);
        if let Some(fb) = forbidden {
            cfg.forbidden = fb;
        }
        if let Some(a) = alpha0 {
            cfg.alpha0 = vec_finite("alpha0", &a)?;
        }
        qp_common!(cfg, "alloc.qp", rate_max, w_thrust, w_change, rho_slack, w_slack, max_iter, tol, tol_gap, solver);
        Ok(Self { inner: CoreQp::new(g, cfg).py()?, n })
    }

    /// Allocates one demand tau (N, N, N m): an :class:`AllocResult`.
    fn allocate(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Fast3) -> PyResult<AllocResult> {
        let inner = &mut self.inner;
        py.detach(|| inner.allocate(&Vector3::from(tau.0)).map(|_| ())).py()?;
        result(py, self.inner.output())
    }

    /// Allocates each row of tau, shape (steps, 3): an :class:`AllocRun`.
    fn run(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Taus) -> PyResult<AllocRun> {
        let (ts, inner) = (tau.0, &mut self.inner);
        history(py, crate::parallel::detach_if(py, ts.len() >= ALLOC_LONG, || inner.run(&ts))?.py()?)
    }

    /// Admissible interval (lo, hi) of thruster i at the last step, rad (unwrapped around the previous angle).
    fn last_sector(&self, #[pyo3(from_py_with = arg::i)] i: usize) -> PyResult<(f64, f64)> {
        self.inner.last_sector(i).ok_or_else(|| config_err("i", i, &format!("a thruster index < {}", self.n)))
    }

    /// Clarabel status and iterations of the last solve: a :class:`SolveStatus`.
    fn last_solve(&self) -> SolveStatus {
        let (status, iterations) = self.inner.last_solve();
        SolveStatus { status, iterations }
    }

    /// Whether the last step needed the backup solver and how many steps did so: a
    /// :class:`FallbackUse`.
    fn fallback_use(&self) -> FallbackUse {
        let (last_step, steps) = self.inner.fallback_use();
        FallbackUse { last_step, steps }
    }

    /// Current azimuth angles, rad.
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.alpha().to_vec())
    }

    /// Sets the azimuth angles (rad) and forgets the previous thrust.
    fn reset(&mut self, #[pyo3(from_py_with = arg::alpha)] alpha: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.reset(&vec_finite("alpha", &alpha)?).py()
    }
}

/// One fixed-direction allocation step (a frozen result).
///
/// Attributes
/// ----------
/// u : numpy.ndarray, shape (n,)
///     Thrusts, N.
/// tau_achieved : numpy.ndarray, shape (3,)
///     T_bar u, (N, N, N m).
/// slack : numpy.ndarray, shape (3,)
///     Demand - tau_achieved, (N, N, N m).
/// at_limit : numpy.ndarray of bool, shape (n,)
///     Thrusters at a box limit.
#[pyclass(module = "marine._core.alloc", frozen, get_all)]
struct FixedQpResult {
    u: Py<PyArray1<f64>>,
    tau_achieved: Py<PyArray1<f64>>,
    slack: Py<PyArray1<f64>>,
    at_limit: Py<PyArray1<bool>>,
}

/// Histories of a batch fixed-direction allocation (a frozen result): u and at_limit of shape
/// (steps, n) (N; bool), tau_achieved and slack of shape (steps, 3) (N, N, N m).
#[pyclass(module = "marine._core.alloc", frozen, get_all)]
struct FixedQpRun {
    u: Py<PyArray2<f64>>,
    tau_achieved: Py<PyArray2<f64>>,
    slack: Py<PyArray2<f64>>,
    at_limit: Py<PyArray2<bool>>,
}

fn fixed_result(py: Python<'_>, o: &FixedQpOutput) -> PyResult<FixedQpResult> {
    Ok(FixedQpResult {
        u: to_py1(py, o.u.as_slice().to_vec())?.unbind(),
        tau_achieved: to_py1(py, o.tau_achieved.as_slice().to_vec())?.unbind(),
        slack: to_py1(py, o.slack.as_slice().to_vec())?.unbind(),
        at_limit: o.at_limit.clone().into_pyarray(py).unbind(),
    })
}

/// Constrained allocation QP for fixed-direction thrusters, tau = T_bar u (eq 4.6).
///
/// Minimises the weighted normalised thrust, its change, and the 2-norm plus quadratic slack on
/// the normalised generalised force, subject to box limits, optional thrust rate limits and
/// optional equality pairs u_a = u_b (eq 4.7, eliminated exactly).
///
/// Parameters
/// ----------
/// t_bar : array_like, shape (3, n)
///     Thruster configuration matrix: column i is the force (N, N, N m) per N of thrust i.
/// u_min, u_max : array_like, shape (n,)
///     Thrust limits, N, u_min < u_max (asymmetric allowed).
/// h : float
///     Sample time, s.
/// rate_max : array_like, shape (n,), optional
///     Thrust rate limits, N/s (inf = none); None: no limits.
/// pairs : list of (int, int), optional
///     Index pairs (a, b), zero-based, with u_a = u_b; e.g. [(0, 1), (2, 3), (4, 5)] (eq 4.7).
/// w_thrust : array_like, shape (n,), optional
///     Weights on the normalised thrust u_i / max(|u_min,i|, |u_max,i|), - (None: 1).
/// w_change : float, optional
///     Weight on the change of normalised thrust between steps, - (None: 0).
/// rho_slack, w_slack : float, optional
///     2-norm (exact penalty) and quadratic weights on the normalised slack, - (None: 1e3, 1e4).
/// max_iter : int, optional
///     Iteration limit of each solver (None: 50).
/// tol, tol_gap : float, optional
///     Clarabel feasibility and gap tolerances, - (None: 1e-10, 1e-8).
/// solver : {"active_set", "clarabel"}, optional
///     As for :class:`QpAllocator` (None: "active_set").
///
/// Raises
/// ------
/// ConfigError
///     On inconsistent sizes, non-finite values, u_min >= u_max, bad pairs, an unknown solver.
/// SolverError
///     From :meth:`allocate` when Clarabel does not converge (status and iterations in the message).
#[pyclass(module = "marine._core.alloc")]
struct FixedQpAllocator {
    inner: CoreFixedQp,
}

pymethods_with_getters! {
impl FixedQpAllocator {
    calls {
        /// Number of independent unknowns after the pair elimination.
        n_groups: usize,
    }
    arrays {
        /// Generalised-force normalisation sigma (N, N, N m).
        slack_scale,
        /// Previous-step thrusts, N.
        u,
    }
    #[new]
    #[pyo3(signature = (t_bar, u_min, u_max, h, rate_max = None, pairs = None, w_thrust = None, w_change = None, rho_slack = None, w_slack = None, max_iter = None, tol = None, tol_gap = None, solver = None))]
    fn new(
        #[pyo3(from_py_with = arg::t_bar)] t_bar: nalgebra::DMatrix<f64>,
        #[pyo3(from_py_with = arg::u_min)] u_min: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::u_max)] u_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::rate_max)] rate_max: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::pairs)] pairs: Option<Vec<(usize, usize)>>,
        #[pyo3(from_py_with = arg::w_thrust)] w_thrust: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::w_change)] w_change: Option<f64>,
        #[pyo3(from_py_with = arg::rho_slack)] rho_slack: Option<f64>,
        #[pyo3(from_py_with = arg::w_slack)] w_slack: Option<f64>,
        #[pyo3(from_py_with = arg::max_iter)] max_iter: Option<u32>,
        #[pyo3(from_py_with = arg::tol)] tol: Option<f64>,
        #[pyo3(from_py_with = arg::tol_gap)] tol_gap: Option<f64>,
        #[pyo3(from_py_with = arg::solver)] solver: Option<String>,
    ) -> PyResult<Self> {
        // limits: finiteness checked by the core (named fields)
        let lo: Vec<f64> = u_min.as_array().iter().copied().collect();
        let hi: Vec<f64> = u_max.as_array().iter().copied().collect();
        let mut cfg = FixedQpConfig::new(t_bar, &lo, &hi, h);
        if let Some(p) = pairs {
            cfg.pairs = p.into_iter().map(|(a, b)| [a, b]).collect();
        }
        qp_common!(
            cfg,
            "alloc.fixed_qp",
            rate_max,
            w_thrust,
            w_change,
            rho_slack,
            w_slack,
            max_iter,
            tol,
            tol_gap,
            solver
        );
        Ok(Self { inner: CoreFixedQp::new(cfg).py()? })
    }

    /// Allocates one demand tau (N, N, N m): a :class:`FixedQpResult`.
    fn allocate(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Fast3) -> PyResult<FixedQpResult> {
        let inner = &mut self.inner;
        py.detach(|| inner.allocate(&Vector3::from(tau.0)).map(|_| ())).py()?;
        fixed_result(py, self.inner.output())
    }

    /// Allocates each row of tau, shape (steps, 3): a :class:`FixedQpRun`.
    fn run(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::tau)] tau: Taus) -> PyResult<FixedQpRun> {
        let (ts, inner) = (tau.0, &mut self.inner);
        let h = crate::parallel::detach_if(py, ts.len() >= ALLOC_LONG, || inner.run(&ts))?.py()?;
        let (k, n) = (h.steps, h.n);
        Ok(FixedQpRun {
            u: rows_to_py2(py, k, n, h.u)?.unbind(),
            tau_achieved: rows_to_py2(py, k, 3, h.tau_achieved)?.unbind(),
            slack: rows_to_py2(py, k, 3, h.slack)?.unbind(),
            at_limit: bools2(py, k, n, h.at_limit)?,
        })
    }

    /// Clarabel status and iterations of the last solve: a :class:`SolveStatus`.
    fn last_solve(&self) -> SolveStatus {
        let (status, iterations) = self.inner.last_solve();
        SolveStatus { status, iterations }
    }

    /// Sets the previous thrusts (N; within limits, equal within pairs).
    fn reset(&mut self, #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.reset(&vec_finite("u", &u)?).py()
    }
}
}

crate::convert::register! {
    fn t_matrix, fn a_matrix, fn dls, StaticAllocator, DynamicAllocator, QpAllocator, FixedQpAllocator, AllocResult,
    AllocRun, FixedQpResult, FixedQpRun, SolveStatus, FallbackUse
}
