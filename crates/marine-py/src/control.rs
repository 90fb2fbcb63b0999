//! Bindings of `marine_core::control`: DTVSC, reference filter, velocity reference, PID.

use marine_core::control::{
    self, Dtvsc as CoreDtvsc, DtvscConfig, IntegralMode, Pid as CorePid, PidConfig, PidForm, PidGains,
    ReferenceFilter as CoreRef,
};
use marine_core::dpsystem::{EstimatorSpec, LowPass};
use nalgebra::{Matrix3, Vector3};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{Fast3, Gain3, PerDof, arg, smat, svec, to_py1, to_py2, to_py2_raw};
use crate::errors::{IntoPyResult, config_err};
use crate::vessel::PyVessel3;

fn v3<'py>(py: Python<'py>, v: &Vector3<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    to_py1(py, v.as_slice().to_vec())
}

/// One DTVSC step (a frozen result).
///
/// Attributes
/// ----------
/// tau : numpy.ndarray, shape (3,)
///     Force demand G_0^-1 (tau_bar + tau_i), (N, N, N m).
/// tau_bar : numpy.ndarray, shape (3,)
///     tau_eq + tau_n, velocity increment per sample (m/s, m/s, rad/s).
/// tau_n : numpy.ndarray, shape (3,)
///     Discontinuous / time-delay term (4.31), velocity-increment units.
/// tau_i : numpy.ndarray, shape (3,)
///     Integral term (4.53), velocity-increment units.
/// s : numpy.ndarray, shape (3,)
///     Sliding variable (4.26), m/s, m/s, rad/s.
/// nu_tilde : numpy.ndarray, shape (3,)
///     nu - nu*, m/s, m/s, rad/s.
/// outside : tuple of 3 bool
///     DOFs with abs(s) > gamma.
#[pyclass(module = "marine._core.control", frozen, get_all)]
struct DtvscStep {
    tau: Py<PyArray1<f64>>,
    tau_bar: Py<PyArray1<f64>>,
    tau_n: Py<PyArray1<f64>>,
    tau_i: Py<PyArray1<f64>>,
    s: Py<PyArray1<f64>>,
    nu_tilde: Py<PyArray1<f64>>,
    outside: (bool, bool, bool),
}

/// ZOH control model of eqs (4.21)-(4.23): (F, G_0).
#[pyfunction]
fn dtvsc_control_model<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::M)] M: Matrix3<f64>,
    #[pyo3(from_py_with = arg::D)] D: Matrix3<f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let (f, g0) = control::control_model(&M, &D, h).py()?;
    Ok((to_py2(py, &f)?, to_py2(py, &g0)?))
}

crate::convert::py_record! {
    /// DTVSC gains for a sample time (a frozen result of :func:`dtvsc_design_gains`).
    ///
    /// Attributes
    /// ----------
    /// lambda1, lambda2 : numpy.ndarray, shape (3,)
    ///     Sliding-surface coefficients per DOF (-): ``lambda1 = -2 z``, ``lambda2 = z^2`` for the
    ///     surface roots z.
    /// lambda_u : numpy.ndarray, shape (3,)
    ///     Velocity-error pole per DOF (-): ``exp(-omega_v h)``.
    /// k_i : numpy.ndarray, shape (3,)
    ///     Integral gain per DOF (-, per sample): ``omega_i h``.
    DtvscGains = "DtvscGains" in "marine._core.control" { lambda1: Arr1, lambda2: Arr1, lambda_u: Arr1, k_i: Arr1 }
}

/// DTVSC gains from continuous-time targets for the sample time h: a :class:`DtvscGains` with
/// `lambda_u = exp(-omega_v h)`, surface roots `z` (`lambda1 = -2 z`, `lambda2 = z^2`),
/// `k_i = omega_i h` (`marine_core::control::design_gains`).
#[pyfunction]
fn dtvsc_design_gains<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::omega_v)] omega_v: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::surface_root)] surface_root: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::omega_i)] omega_i: PyReadonlyArray1<'py, f64>,
) -> PyResult<DtvscGains> {
    let (a, b, c) = (svec("omega_v", &omega_v)?, svec("surface_root", &surface_root)?, svec("omega_i", &omega_i)?);
    let (l1, l2, lu, ki) = control::design_gains(h, &a, &b, &c).py()?;
    Ok(DtvscGains {
        lambda1: v3(py, &l1)?.unbind(),
        lambda2: v3(py, &l2)?.unbind(),
        lambda_u: v3(py, &lu)?.unbind(),
        k_i: v3(py, &ki)?.unbind(),
    })
}

type Arr1 = Py<PyArray1<f64>>;
type Arr2 = Py<PyArray2<f64>>;

/// Discrete-time variable-structure controller (Theorem 1, eqs 4.26-4.34) with integral action.
///
/// Parameters
/// ----------
/// M, D : array_like, shape (3, 3)
///     Nominal mass (kg, kg m, kg m^2) and damping matrices.
/// h : float
///     Sample time, s.
/// lambda1, lambda2 : float or sequence of 3 floats
///     Surface coefficients per DOF, -; Jury: abs(lambda2) < 1, abs(lambda1) < 1 + lambda2.
/// lambda_u : float or sequence of 3 floats
///     Reaching gains, abs(lambda_u) < 1.
/// gamma : float or sequence of 3 floats
///     Sector half-widths (m/s, m/s, rad/s), >= 0.
/// integral : {"none", "velocity", "bias"}, optional
///     None: "none"; "velocity" needs ``k_i`` (1/s); "bias": tau_I = -G_0 R^T b_hat.
/// k_i : float or sequence of 3 floats, optional
///     Integral gains for "velocity", 1/s.
///
/// Raises
/// ------
/// ConfigError
///     If the surface is not stable (eq 4.27) or abs(lambda_u) >= 1.
#[pyclass(module = "marine._core.control")]
struct Dtvsc {
    inner: CoreDtvsc,
}

#[pymethods]
impl Dtvsc {
    #[new]
    #[pyo3(signature = (M, D, h, lambda1, lambda2, lambda_u, gamma, integral = None, k_i = None))]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::lambda1)] lambda1: PerDof<3>,
        #[pyo3(from_py_with = arg::lambda2)] lambda2: PerDof<3>,
        #[pyo3(from_py_with = arg::lambda_u)] lambda_u: PerDof<3>,
        #[pyo3(from_py_with = arg::gamma)] gamma: PerDof<3>,
        #[pyo3(from_py_with = arg::integral)] integral: Option<String>,
        #[pyo3(from_py_with = arg::k_i)] k_i: Option<PerDof<3>>,
    ) -> PyResult<Self> {
        let integral = IntegralMode::parse(integral.as_deref(), k_i.map(|k| k.vector())).py()?;
        let cfg = DtvscConfig {
            m: smat("M", &M)?,
            d: smat("D", &D)?,
            h,
            lambda1: lambda1.vector(),
            lambda2: lambda2.vector(),
            lambda_u: lambda_u.vector(),
            gamma: gamma.vector(),
            integral,
        };
        Ok(Self { inner: CoreDtvsc::new(cfg).py()? })
    }

    /// One step with velocity nu, reference nu* (m/s, m/s, rad/s), heading psi (rad; None: 0)
    /// and NED bias estimate b_hat (None: 0): a :class:`DtvscStep`.
    #[pyo3(signature = (nu, nu_star, psi = None, b_hat = None))]
    fn step(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::nu)] nu: Fast3,
        #[pyo3(from_py_with = arg::nu_star)] nu_star: Fast3,
        #[pyo3(from_py_with = arg::psi)] psi: Option<f64>,
        #[pyo3(from_py_with = arg::b_hat)] b_hat: Option<Fast3>,
    ) -> PyResult<DtvscStep> {
        let b = b_hat.map_or_else(Vector3::zeros, |b| Vector3::from(b.0));
        let o = self.inner.step(&Vector3::from(nu.0), &Vector3::from(nu_star.0), psi.unwrap_or(0.0), &b).py()?;
        let [o0, o1, o2] = o.outside;
        Ok(DtvscStep {
            tau: v3(py, &o.tau)?.unbind(),
            tau_bar: v3(py, &o.tau_bar)?.unbind(),
            tau_n: v3(py, &o.tau_n)?.unbind(),
            tau_i: v3(py, &o.tau_i)?.unbind(),
            s: v3(py, &o.s)?.unbind(),
            nu_tilde: v3(py, &o.nu_tilde)?.unbind(),
            outside: (o0, o1, o2),
        })
    }

    /// F = expm(-M^-1 D h).
    #[getter]
    fn f<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.f())
    }

    /// G_0 = int_0^h expm(-M^-1 D s) ds M^-1.
    #[getter]
    fn g0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.g0())
    }

    /// Forgets the error history, tau_n and tau_I.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// Third-order reference model per DOF:
/// eta_d^(3) + (2 zeta + 1) w eta_d^(2) + (2 zeta + 1) w^2 eta_d^(1) + w^3 eta_d = w^3 r.
///
/// Parameters
/// ----------
/// omega : float or sequence of 3 floats
///     Bandwidths per DOF, rad/s.
/// zeta : float or sequence of 3 floats
///     Damping per DOF, -.
/// h : float
///     Sample time, s.
/// eta0 : array_like, shape (3,), optional
///     Initial position (m, m, rad); None: 0.
/// v_max : float or sequence of 3 floats, optional
///     Velocity limits (m/s, m/s, rad/s); None: none.
#[pyclass(module = "marine._core.control")]
struct ReferenceFilter {
    inner: CoreRef,
}

#[pymethods]
impl ReferenceFilter {
    #[new]
    #[pyo3(signature = (omega, zeta, h, eta0 = None, v_max = None))]
    fn new(
        #[pyo3(from_py_with = arg::omega)] omega: PerDof<3>,
        #[pyo3(from_py_with = arg::zeta)] zeta: PerDof<3>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::eta0)] eta0: Option<Fast3>,
        #[pyo3(from_py_with = arg::v_max)] v_max: Option<PerDof<3>>,
    ) -> PyResult<Self> {
        let eta0 = eta0.map_or_else(Vector3::zeros, |e| Vector3::from(e.0));
        Ok(Self { inner: CoreRef::new(&omega.vector(), &zeta.vector(), h, v_max.map(|v| v.vector()), &eta0).py()? })
    }

    /// Advances towards the set-point r (m, m, rad): a :class:`ReferenceState` of (3,) arrays.
    fn step(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::r)] r: Fast3) -> PyResult<ReferenceState> {
        let (a, b, c) = self.inner.step(&Vector3::from(r.0)).py()?;
        Ok(ReferenceState {
            eta_d: v3(py, &a)?.into_any().unbind(),
            eta_d_dot: v3(py, &b)?.into_any().unbind(),
            eta_d_ddot: v3(py, &c)?.into_any().unbind(),
        })
    }

    /// Filters a set-point record r (T, 3): a :class:`ReferenceState` of (T, 3) arrays.
    fn run(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::r)] r: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<ReferenceState> {
        let rm = crate::convert::dmat("r", &r)?;
        if rm.ncols() != 3 {
            return Err(config_err("r", format!("{} columns", rm.ncols()), "3 columns"));
        }
        let rs: Vec<Vector3<f64>> = rm.row_iter().map(|x| Vector3::new(x[0], x[1], x[2])).collect();
        let [a, b, c] = self.inner.run(&rs).py()?;
        let k = rs.len();
        let rows = |v| crate::convert::rows_to_py2(py, k, 3, v).map(|a| a.into_any().unbind());
        Ok(ReferenceState { eta_d: rows(a)?, eta_d_dot: rows(b)?, eta_d_ddot: rows(c)? })
    }

    /// Restarts at rest at eta0 (m, m, rad).
    fn reset(&mut self, #[pyo3(from_py_with = arg::eta0)] eta0: Fast3) {
        self.inner.reset(&Vector3::from(eta0.0));
    }
}

crate::convert::py_record! {
    /// Desired motion from the reference filter (a frozen result of :meth:`ReferenceFilter.step`,
    /// arrays of shape (3,), and :meth:`ReferenceFilter.run`, shape (T, 3)).
    ///
    /// Attributes
    /// ----------
    /// eta_d : numpy.ndarray
    ///     Desired position and heading (m, m, rad).
    /// eta_d_dot : numpy.ndarray
    ///     Its rate (m/s, m/s, rad/s).
    /// eta_d_ddot : numpy.ndarray
    ///     Its acceleration (m/s^2, m/s^2, rad/s^2).
    #[allow(clippy::struct_field_names)] // the Python names eta_d, eta_d_dot, eta_d_ddot
    ReferenceState = "ReferenceState" in "marine._core.control" { eta_d: Py<PyAny>, eta_d_dot: Py<PyAny>, eta_d_ddot: Py<PyAny> }
}

/// nu* = R(psi)^T (eta_d_dot + K_p (eta_d - eta)), heading error wrapped.
#[pyfunction]
fn velocity_reference<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::eta)] eta: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::eta_d)] eta_d: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::eta_d_dot)] eta_d_dot: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::k_p)] k_p: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = control::velocity_reference(
        &svec("eta", &eta)?,
        &svec("eta_d", &eta_d)?,
        &svec("eta_d_dot", &eta_d_dot)?,
        &svec("k_p", &k_p)?,
    );
    v3(py, &v)
}

crate::convert::py_record! {
    /// PID gain matrices (a frozen result of :func:`pid_pole_placement`).
    ///
    /// Attributes
    /// ----------
    /// kp : numpy.ndarray, shape (3, 3)
    ///     Proportional gain (N/m, N/m, N m/rad).
    /// ki : numpy.ndarray, shape (3, 3)
    ///     Integral gain (N/(m s), N/(m s), N m/(rad s)).
    /// kd : numpy.ndarray, shape (3, 3)
    ///     Derivative gain (N s/m, N s/m, N m s/rad).
    PidGainsOut = "PidGains" in "marine._core.control" { kp: Arr2, ki: Arr2, kd: Arr2 }
}

/// Pole-placement PID gains (a :class:`PidGains`) for M, D, w_n, zeta and integral pole ratio.
#[pyfunction]
fn pid_pole_placement<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::M)] M: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::w_n)] w_n: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::zeta)] zeta: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::integral_ratio)] integral_ratio: f64,
) -> PyResult<PidGainsOut> {
    let g = PidGains::pole_placement(
        &smat("M", &M)?,
        &smat("D", &D)?,
        &svec("w_n", &w_n)?,
        &svec("zeta", &zeta)?,
        integral_ratio,
    )
    .py()?;
    Ok(PidGainsOut {
        kp: to_py2(py, &g.kp)?.unbind(),
        ki: to_py2(py, &g.ki)?.unbind(),
        kd: to_py2(py, &g.kd)?.unbind(),
    })
}

/// `"body"` (station keeping with anti-windup) or `"ned"` (the thesis' nonlinear MIMO PID).
fn pid_form(form: &str, integral_limit: Option<PerDof<3>>) -> PyResult<PidForm> {
    match (form, integral_limit) {
        ("body", lim) => {
            Ok(PidForm::Body { integral_limit: lim.map_or(Vector3::repeat(f64::INFINITY), |l| l.vector()) })
        }
        ("ned", None) => Ok(PidForm::Ned),
        ("ned", Some(_)) => Err(config_err(
            "integral_limit",
            "a limit with form = 'ned'",
            "None: the NED form has no anti-windup clamp (use form = 'body')",
        )),
        (other, _) => Err(config_err("form", other, "'body' or 'ned'")),
    }
}

/// `"state"` (true LF state; None) or `"measured"` (low-pass of time constant
/// `filter_time_constant`, s; None: 10 s).
fn feedback_spec(name: Option<String>, filter_time_constant: Option<f64>) -> PyResult<EstimatorSpec> {
    let filter_time_constant = filter_time_constant.unwrap_or(LowPass::DEFAULT_TIME_CONSTANT);
    LowPass::new(filter_time_constant, 1.0).py()?;
    match name.as_deref().unwrap_or("state") {
        "state" => Ok(EstimatorSpec::State),
        "measured" => Ok(EstimatorSpec::LowPass { time_constant: filter_time_constant }),
        other => Err(config_err("feedback", other, "'state' or 'measured'")),
    }
}

/// The one PID of marine: a controller block you can step, and the controller of
/// :func:`marine.sim.simulate` (the law of the built-in station keeping, with pseudo-inverse
/// allocation).
///
/// Two forms of the law (``form``):
///
/// * ``"body"`` (default): body-frame station keeping with anti-windup,
///   ``tau = -(Kp R^T e + Ki int R^T e dt + Kd nu)``; diagonal gains;
///   ``|Ki_ii int e_i| <= integral_limit_i``.
/// * ``"ned"``: the thesis' nonlinear MIMO PID,
///   ``tau = -(Kp R^T e + Kd R^T e_dot + Ki R^T int e) - tau_wind_hat`` with the integral kept in NED
///   and ``e_dot = R nu - eta_d_dot``; full gain matrices; no anti-windup.
///
/// ``e = eta - eta_d`` (NED, heading wrapped). Forward-Euler integral with sample time ``h``.
///
/// Constructor arguments
/// ---------------------
/// kp, ki, kd : float, sequence of 3 floats or (3, 3) matrix
///     Proportional (N/m, N/m, N m/rad), integral (N/(m s), N/(m s), N m/(rad s)) and derivative
///     (N s/m, N s/m, N m s/rad) gains, body frame: one value for every DOF, one per DOF (a
///     diagonal matrix) or a full matrix (``form = "ned"`` only).
/// h : float, optional
///     Sample time of the integral, s (> 0). Needed by :meth:`step`; in ``simulate`` the
///     controller runs at ``control_dt`` (``h``, when given, must equal it).
/// form : {"body", "ned"}, optional
///     The law, see above (None: "body").
/// integral_limit : float or sequence of 3 floats, optional
///     Anti-windup bound of the integral force per DOF, N, N, N m (``form = "body"``; default
///     ``inf``: none).
/// feedback : {"state", "measured"}, optional
///     What ``simulate`` feeds the law: the true low-frequency state (None), or the measurements
///     low-passed with ``filter_time_constant``.
/// filter_time_constant : float, optional
///     s (> 0; None: 10 s).
///
/// Raises
/// ------
/// ConfigError
///     A negative or non-finite gain, a shape that is not a scalar, 3 values or 3 x 3, a
///     non-diagonal gain with ``form = "body"``, an unknown form or feedback.
///
/// Examples
/// --------
/// >>> import numpy as np
/// >>> from marine.dp import Pid
/// >>> pid = Pid(kp=1e5, ki=1e3, kd=[1e6, 1e6, 1e8], h=0.1)
/// >>> np.diag(pid.kp).tolist()
/// [100000.0, 100000.0, 100000.0]
/// >>> # 1 m north of the set point: -(kp e + ki h e) = -(1e5 + 1e3 * 0.1) N in surge
/// >>> float(pid.step(eta=[1.0, 0.0, 0.0], nu=[0.0, 0.0, 0.0], eta_d=[0.0, 0.0, 0.0])[0])
/// -100100.0
#[pyclass(module = "marine._core.control")]
pub struct Pid {
    pub(crate) gains: PidGains,
    pub(crate) form: PidForm,
    pub(crate) estimator: EstimatorSpec,
    pub(crate) h: Option<f64>,
    stepper: Option<CorePid>,
}

impl Pid {
    fn build(gains: PidGains, form: PidForm, estimator: EstimatorSpec, h: Option<f64>) -> PyResult<Self> {
        // the core checks the gains (finite; diagonal and non-negative with the body form); h = 1
        // stands in when the PID is only a controller specification for `simulate`
        let core = CorePid::new(PidConfig { gains, h: h.unwrap_or(1.0), form }).py()?;
        Ok(Self { gains, form, estimator, h, stepper: h.map(|_| core) })
    }
}

#[pymethods]
impl Pid {
    #[new]
    #[pyo3(signature = (kp, ki, kd, *, h = None, form = None, integral_limit = None, feedback = None,
                        filter_time_constant = None))]
    fn new(
        #[pyo3(from_py_with = arg::kp)] kp: Gain3,
        #[pyo3(from_py_with = arg::ki)] ki: Gain3,
        #[pyo3(from_py_with = arg::kd)] kd: Gain3,
        #[pyo3(from_py_with = arg::h)] h: Option<f64>,
        #[pyo3(from_py_with = arg::form)] form: Option<String>,
        #[pyo3(from_py_with = arg::integral_limit)] integral_limit: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::feedback)] feedback: Option<String>,
        #[pyo3(from_py_with = arg::filter_time_constant)] filter_time_constant: Option<f64>,
    ) -> PyResult<Self> {
        let form = pid_form(form.as_deref().unwrap_or("body"), integral_limit)?;
        let estimator = feedback_spec(feedback, filter_time_constant)?;
        Self::build(PidGains { kp: kp.0, kd: kd.0, ki: ki.0 }, form, estimator, h)
    }

    /// Body-form gains by pole placement per DOF on the diagonal of M and the linearised
    /// damping: kp = m w^2, kd = 2 zeta w m - d, ki = kp w / 10.
    ///
    /// Parameters
    /// ----------
    /// vessel : Vessel3
    ///     The model whose mass (diagonal of M) and linearised damping are used.
    /// omega_n : float or sequence of 3 floats
    ///     Closed-loop natural frequency per DOF (surge, sway, yaw), rad/s (> 0).
    /// zeta : float or sequence of 3 floats, optional
    ///     Relative damping per DOF, - (> 0; None: 0.9).
    /// h, feedback, filter_time_constant
    ///     As for :class:`Pid`.
    ///
    /// Examples
    /// --------
    /// >>> from marine.dp import Pid
    /// >>> from marine.vessels import Vessel3
    /// >>> Pid.from_bandwidth(Vessel3.builtin("supply"), 0.08, zeta=[0.9, 0.9, 1.0]).kp.shape
    /// (3, 3)
    #[staticmethod]
    #[pyo3(signature = (vessel, omega_n, zeta = None, *, h = None, feedback = None,
                        filter_time_constant = None))]
    fn from_bandwidth(
        vessel: &PyVessel3,
        #[pyo3(from_py_with = arg::omega_n)] omega_n: PerDof<3>,
        #[pyo3(from_py_with = arg::zeta)] zeta: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::h)] h: Option<f64>,
        #[pyo3(from_py_with = arg::feedback)] feedback: Option<String>,
        #[pyo3(from_py_with = arg::filter_time_constant)] filter_time_constant: Option<f64>,
    ) -> PyResult<Self> {
        let (w, z) = (omega_n.vector(), zeta.map_or(Vector3::repeat(0.9), |z| z.vector()));
        for i in 0..3 {
            if !(w[i].is_finite() && w[i] > 0.0) {
                return Err(config_err(&format!("omega_n[{i}]"), w[i], "a frequency > 0 rad/s"));
            }
            if !(z[i].is_finite() && z[i] > 0.0) {
                return Err(config_err(&format!("zeta[{i}]"), z[i], "a damping ratio > 0"));
            }
        }
        let estimator = feedback_spec(feedback, filter_time_constant)?;
        let gains = PidGains::from_bandwidth_per_dof(vessel.inner.M(), &vessel.inner.linearised_damping(), &w, &z);
        Self::build(gains, PidForm::Body { integral_limit: Vector3::repeat(f64::INFINITY) }, estimator, h)
    }

    /// NED-form gains placing the per-DOF closed-loop poles at
    /// (s^2 + 2 zeta w_n s + w_n^2)(s + integral_ratio w_n) for the model (M, D) (full matrices).
    ///
    /// Parameters
    /// ----------
    /// M, D : (3, 3) arrays
    ///     Mass (kg, kg m, kg m^2) and linear damping matrices.
    /// w_n : float or sequence of 3 floats
    ///     Natural frequencies, rad/s.
    /// zeta : float or sequence of 3 floats
    ///     Relative damping, -.
    /// h : float, optional
    ///     Sample time, s.
    /// integral_ratio : float, optional
    ///     Integral pole over w_n, - (None: 0.1).
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from marine.dp import Pid
    /// >>> Pid.pole_placement(np.eye(3), np.zeros((3, 3)), 0.3, 1.0, h=0.1).form
    /// 'ned'
    #[staticmethod]
    #[pyo3(signature = (M, D, w_n, zeta, *, h = None, integral_ratio = None, feedback = None,
                        filter_time_constant = None))]
    fn pole_placement(
        #[pyo3(from_py_with = arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::w_n)] w_n: PerDof<3>,
        #[pyo3(from_py_with = arg::zeta)] zeta: PerDof<3>,
        #[pyo3(from_py_with = arg::h)] h: Option<f64>,
        #[pyo3(from_py_with = arg::integral_ratio)] integral_ratio: Option<f64>,
        #[pyo3(from_py_with = arg::feedback)] feedback: Option<String>,
        #[pyo3(from_py_with = arg::filter_time_constant)] filter_time_constant: Option<f64>,
    ) -> PyResult<Self> {
        let (m, d) = (smat("M", &M)?, smat("D", &D)?);
        let gains =
            PidGains::pole_placement(&m, &d, &w_n.vector(), &zeta.vector(), integral_ratio.unwrap_or(0.1)).py()?;
        let estimator = feedback_spec(feedback, filter_time_constant)?;
        Self::build(gains, PidForm::Ned, estimator, h)
    }

    /// One step: the force demand tau (body frame, N, N, N m) for the position eta (m, m, rad),
    /// the velocity nu (m/s, m/s, rad/s), the set point eta_d and its rate eta_d_dot (default 0)
    /// and a wind-load estimate tau_wind_hat (body frame) to feed forward (default 0).
    #[pyo3(signature = (eta, nu, eta_d, eta_d_dot = None, tau_wind_hat = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::eta)] eta: [f64; 3],
        #[pyo3(from_py_with = arg::nu)] nu: [f64; 3],
        #[pyo3(from_py_with = arg::eta_d)] eta_d: [f64; 3],
        #[pyo3(from_py_with = arg::eta_d_dot)] eta_d_dot: Option<[f64; 3]>,
        #[pyo3(from_py_with = arg::tau_wind_hat)] tau_wind_hat: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let Some(core) = self.stepper.as_mut() else {
            return Err(config_err("h", "None", "a sample time > 0 s: build the Pid with h= to step it"));
        };
        let v = |a: [f64; 3]| Vector3::from(a);
        let tau = core
            .step(
                &v(eta),
                &v(nu),
                &v(eta_d),
                &eta_d_dot.map_or_else(Vector3::zeros, v),
                &tau_wind_hat.map_or_else(Vector3::zeros, v),
            )
            .py()?;
        v3(py, &tau)
    }

    /// Integrator state int e dt (NED for the ned form, body frame for the body form; m s, m s,
    /// rad s).
    #[getter]
    fn integral<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        v3(py, &self.stepper.as_ref().map_or_else(Vector3::zeros, CorePid::integral))
    }

    /// Zeroes the integrator.
    fn reset(&mut self) {
        if let Some(c) = self.stepper.as_mut() {
            c.reset();
        }
    }

    /// Proportional gain matrix (3, 3), body frame.
    #[getter]
    fn kp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, &self.gains.kp)
    }

    /// Integral gain matrix (3, 3).
    #[getter]
    fn ki<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, &self.gains.ki)
    }

    /// Derivative gain matrix (3, 3).
    #[getter]
    fn kd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, &self.gains.kd)
    }

    /// ``"body"`` or ``"ned"``.
    #[getter]
    fn form(&self) -> &'static str {
        match self.form {
            PidForm::Body { .. } => "body",
            PidForm::Ned => "ned",
        }
    }

    /// Sample time, s, or None.
    #[getter]
    fn h(&self) -> Option<f64> {
        self.h
    }

    fn __repr__(&self) -> String {
        let d = |m: &Matrix3<f64>| {
            if (0..3).all(|i| (0..3).all(|j| i == j || m[(i, j)] == 0.0)) {
                format!("{:?}", m.diagonal().as_slice())
            } else {
                format!("{:?}", m.transpose().as_slice().chunks(3).collect::<Vec<_>>())
            }
        };
        format!(
            "Pid(form={:?}, kp={}, ki={}, kd={}, h={:?})",
            self.form(),
            d(&self.gains.kp),
            d(&self.gains.ki),
            d(&self.gains.kd),
            self.h
        )
    }
}

crate::convert::register! {
    fn dtvsc_control_model, fn dtvsc_design_gains, fn velocity_reference, fn pid_pole_placement, Dtvsc, DtvscStep,
    DtvscGains, ReferenceState, PidGainsOut, ReferenceFilter, Pid
}
