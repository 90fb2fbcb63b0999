//! Bindings of `marine_core::studies::{fin_rudder, fin_rudder_case}` (in `marine._core.studies`): the
//! analysis of the naval vessel's affine model and the fin/rudder case study (set-ups, one recorded
//! run, the study over seeds). The batch is `fin_rudder_batch.rs`.
//!
//! A study configuration crosses the boundary once, as a [`PyFinRudderSpec`] built field by field
//! by `marine.rolldamp.StudyConfig.spec` (SI units, radians); the binding holds no defaults.

use marine_core::naval::ReducedModel;
use marine_core::naval::{FinLimits, RudderMachinery};
use marine_core::rolldamp::smc::SmcParams;
use marine_core::studies::fin_rudder::{DisturbanceKind, NavalStudy, StudyConfig, analyse};
use marine_core::studies::fin_rudder_case::{CaseRun, HeadingReferenceSpec, Servo, Timeline};
use nalgebra::Vector5;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{arg, rows_to_py2, to_py1};
use crate::errors::IntoPyResult;

/// The fin/rudder case-study configuration (``marine_core::studies::fin_rudder::StudyConfig``), SI
/// units and radians, every field given: :class:`marine.rolldamp.StudyConfig` holds the defaults
/// and builds it (:meth:`~marine.rolldamp.StudyConfig.spec`); the fields are documented there.
/// A wrong type or length is a ``ConfigError`` naming the field, and the whole configuration is
/// validated here (``StudyConfig::validate``).
#[pyclass(name = "FinRudderSpec", module = "marine._core.studies", frozen)]
pub struct PyFinRudderSpec {
    pub(crate) inner: StudyConfig,
}

#[pymethods]
impl PyFinRudderSpec {
    #[new]
    #[pyo3(signature = (*, speed, seas, chis, h, duration, t_on, t_step, psi_ref, heading_reference, record_every,
                        rudder_max_angle, rudder_max_rate, rudder_time_constant, fin_limits, fin_max_angle,
                        fin_max_rate, fin_max_force, fin_max_force_rate, fin_time_constant, rao_w0, roll_w_max,
                        disturbance, filter_lambda, yaw_rate_ratio, rao_n, rao_w_min, rao_w_max, smc_lambda,
                        smc_epsilon, smc_bandwidth, smc_eta, smc_rho_f, smc_d_f, smc_delta_g, w_sigma_factor,
                        nominal_delta_f, nominal_delta_g, pid, fin_pd))]
    fn new(
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::seas)] seas: Vec<(f64, f64)>,
        #[pyo3(from_py_with = arg::chis)] chis: Vec<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::duration)] duration: f64,
        #[pyo3(from_py_with = arg::t_on)] t_on: f64,
        #[pyo3(from_py_with = arg::t_step)] t_step: f64,
        #[pyo3(from_py_with = arg::psi_ref)] psi_ref: f64,
        #[pyo3(from_py_with = arg::heading_reference)] heading_reference: Option<[f64; 4]>,
        #[pyo3(from_py_with = arg::record_every)] record_every: usize,
        #[pyo3(from_py_with = arg::rudder_max_angle)] rudder_max_angle: f64,
        #[pyo3(from_py_with = arg::rudder_max_rate)] rudder_max_rate: f64,
        #[pyo3(from_py_with = arg::rudder_time_constant)] rudder_time_constant: f64,
        #[pyo3(from_py_with = arg::fin_limits)] fin_limits: String,
        #[pyo3(from_py_with = arg::fin_max_angle)] fin_max_angle: f64,
        #[pyo3(from_py_with = arg::fin_max_rate)] fin_max_rate: f64,
        #[pyo3(from_py_with = arg::fin_max_force)] fin_max_force: f64,
        #[pyo3(from_py_with = arg::fin_max_force_rate)] fin_max_force_rate: f64,
        #[pyo3(from_py_with = arg::fin_time_constant)] fin_time_constant: f64,
        #[pyo3(from_py_with = arg::rao_w0)] rao_w0: f64,
        #[pyo3(from_py_with = arg::roll_w_max)] roll_w_max: f64,
        #[pyo3(from_py_with = arg::disturbance)] disturbance: String,
        #[pyo3(from_py_with = arg::filter_lambda)] filter_lambda: f64,
        #[pyo3(from_py_with = arg::yaw_rate_ratio)] yaw_rate_ratio: f64,
        #[pyo3(from_py_with = arg::rao_n)] rao_n: usize,
        #[pyo3(from_py_with = arg::rao_w_min)] rao_w_min: f64,
        #[pyo3(from_py_with = arg::rao_w_max)] rao_w_max: f64,
        #[pyo3(from_py_with = arg::smc_lambda)] smc_lambda: [f64; 2],
        #[pyo3(from_py_with = arg::smc_epsilon)] smc_epsilon: [f64; 2],
        #[pyo3(from_py_with = arg::smc_bandwidth)] smc_bandwidth: [f64; 2],
        #[pyo3(from_py_with = arg::smc_eta)] smc_eta: [f64; 2],
        #[pyo3(from_py_with = arg::smc_rho_f)] smc_rho_f: f64,
        #[pyo3(from_py_with = arg::smc_d_f)] smc_d_f: [f64; 2],
        #[pyo3(from_py_with = arg::smc_delta_g)] smc_delta_g: f64,
        #[pyo3(from_py_with = arg::w_sigma_factor)] w_sigma_factor: f64,
        #[pyo3(from_py_with = arg::nominal_delta_f)] nominal_delta_f: f64,
        #[pyo3(from_py_with = arg::nominal_delta_g)] nominal_delta_g: [f64; 2],
        #[pyo3(from_py_with = arg::pid)] pid: (f64, f64, f64),
        #[pyo3(from_py_with = arg::fin_pd)] fin_pd: (f64, f64),
    ) -> PyResult<Self> {
        let limits = [
            ("angle", FinLimits::Angle { max_angle: fin_max_angle, max_rate: fin_max_rate }),
            ("force", FinLimits::Force { max_force: fin_max_force, max_force_rate: fin_max_force_rate }),
        ];
        let fin_limits = marine_core::error::check::one_of("fin_limits", &fin_limits, &limits).py()?;
        let disturbance =
            DisturbanceKind::parse(&disturbance, filter_lambda, yaw_rate_ratio, rao_n, rao_w_min, rao_w_max).py()?;
        let heading_reference =
            heading_reference.map(|[w, zeta, r_max, a_max]| HeadingReferenceSpec { w, zeta, r_max, a_max });
        let inner = StudyConfig {
            speed,
            seas,
            chis,
            timeline: Timeline { h, duration, t_on, t_step, psi_ref, heading_reference, record_every },
            rudder: RudderMachinery::new(rudder_max_angle, rudder_max_rate, rudder_time_constant).py()?,
            fin_limits,
            fin_time_constant,
            rao_w0,
            roll_w_max,
            disturbance,
            smc: SmcParams {
                lambda: smc_lambda,
                epsilon: smc_epsilon,
                bandwidth: smc_bandwidth,
                eta: smc_eta,
                rho_f: smc_rho_f,
                d_f: smc_d_f,
                delta_g: smc_delta_g,
                w_bound: [0.0; 2], // set per case from w_sigma_factor
            },
            w_sigma_factor,
            nominal_delta_f,
            nominal_delta_g,
            pid,
            fin_pd,
        };
        inner.validate().py()?;
        Ok(Self { inner })
    }
}

/// One recorded fin/rudder run (a frozen result), at ``1 / (h record_every)`` Hz: ``t`` (s), ``x``
/// (n, 5) [v m/s, p rad/s, r rad/s, phi rad, psi rad], ``psi_d`` (rad), ``u`` / ``u_cmd`` (n, 2)
/// [rudder rad, fin force N], ``w`` (n, 2) disturbance, ``s`` / ``k`` / ``eps`` (n, 2) sliding
/// variables, gains and boundary layers (MIMO), ``eta`` internal coordinate, ``rms_phi`` (rad),
/// ``rms_p`` (rad/s), ``peak_u`` and ``peak_rate`` [rudder, fins], and ``limits`` [[rudder max
/// rad, rate rad/s], [fin max N, rate N/s]] (:func:`fin_rudder_run`; None in a batch).
#[pyclass(name = "FinRudderSeries", module = "marine._core.studies", frozen, get_all)]
pub struct PyFinRudderSeries {
    t: Py<PyArray1<f64>>,
    x: Py<PyArray2<f64>>,
    psi_d: Py<PyArray1<f64>>,
    u: Py<PyArray2<f64>>,
    u_cmd: Py<PyArray2<f64>>,
    w: Py<PyArray2<f64>>,
    s: Py<PyArray2<f64>>,
    k: Py<PyArray2<f64>>,
    eps: Py<PyArray2<f64>>,
    eta: Py<PyArray1<f64>>,
    rms_phi: f64,
    rms_p: f64,
    peak_u: [f64; 2],
    peak_rate: [f64; 2],
    limits: Option<[[f64; 2]; 2]>,
}

/// The analysis of the reduced model (a frozen result): ``relative_degree``, ``decoupling``
/// (eq 3.60), ``det``, ``rcond``, ``geometry_det`` (eq 3.61), ``cos_phi`` (eq 3.62), ``eta_row`` =
/// [alpha, beta, gamma, 0, 0] (eqs 3.71-3.73), ``eta_row_generic``, ``lg_eta`` (max abs L_gj eta),
/// the zero-dynamics fit q = -a abs(eta) eta - b eta (``zd_a``, ``zd_b``, ``zd_residual_rms``,
/// ``zd_q_max``, on the grid ``zd_eta`` with values ``zd_q``), ``minimum_phase`` and the input
/// matrix ``g`` (5 x 2).
#[pyclass(name = "RollDampAnalysis", module = "marine._core.studies", frozen, get_all)]
pub struct PyAnalysis {
    relative_degree: [usize; 2],
    decoupling: [[f64; 2]; 2],
    det: f64,
    rcond: f64,
    geometry_det: f64,
    cos_phi: f64,
    eta_row: [f64; 5],
    eta_row_generic: [f64; 5],
    lg_eta: f64,
    zd_a: f64,
    zd_b: f64,
    zd_residual_rms: f64,
    zd_q_max: f64,
    zd_eta: Py<PyArray1<f64>>,
    zd_q: Py<PyArray1<f64>>,
    minimum_phase: bool,
    g: [[f64; 2]; 5],
}

/// The set-up of one case of a study (a frozen result): the sea ``hs`` (m), ``t1`` (s), ``chi``
/// (rad), the RAO roll targets ``target_phi`` (rad) and ``target_p`` (rad/s), the encounter
/// frequency ``omega_e`` (rad/s), the disturbance filter ``gains`` and the std ``w_std`` of w_H.
#[pyclass(name = "FinRudderSetup", module = "marine._core.studies", frozen, get_all)]
pub struct PySetup {
    hs: f64,
    t1: f64,
    chi: f64,
    target_phi: f64,
    target_p: f64,
    omega_e: f64,
    gains: [f64; 2],
    w_std: [f64; 2],
}

/// The rows of a study (a frozen result), one entry per (case, seed, controller) in that order:
/// ``case``, ``seed``, ``law``, ``rms_phi_c`` / ``rms_phi_u`` (rad, controlled / uncontrolled),
/// ``rms_p_c`` / ``rms_p_u`` (rad/s), ``rsr_phi``, ``rsr_p`` (%), ``peak_rudder`` (rad),
/// ``peak_fin`` (N), ``peak_rudder_rate`` (rad/s), ``peak_fin_rate`` (N/s).
#[pyclass(name = "FinRudderStudy", module = "marine._core.studies", frozen, get_all)]
pub struct PyStudy {
    case: Vec<usize>,
    seed: Vec<u64>,
    law: Vec<usize>,
    rms_phi_c: Py<PyArray1<f64>>,
    rms_phi_u: Py<PyArray1<f64>>,
    rms_p_c: Py<PyArray1<f64>>,
    rms_p_u: Py<PyArray1<f64>>,
    rsr_phi: Py<PyArray1<f64>>,
    rsr_p: Py<PyArray1<f64>>,
    peak_rudder: Py<PyArray1<f64>>,
    peak_fin: Py<PyArray1<f64>>,
    peak_rudder_rate: Py<PyArray1<f64>>,
    peak_fin_rate: Py<PyArray1<f64>>,
}

/// Relative degree, decoupling matrix, internal coordinate and zero dynamics of the naval
/// vessel's reduced model at speed `speed` (m/s) and state `x0`: a :class:`RollDampAnalysis`.
#[pyfunction]
fn fin_rudder_analyse(
    py: Python<'_>,
    #[pyo3(from_py_with = arg::speed)] speed: f64,
    #[pyo3(from_py_with = arg::x0)] x0: Vector5<f64>,
    #[pyo3(from_py_with = arg::eta_max)] eta_max: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
) -> PyResult<PyAnalysis> {
    let model = ReducedModel::mss(speed).py()?;
    let a = py.detach(|| analyse(&model, &x0, eta_max, n)).py()?;
    let (z, g) = (a.zero_dynamics, model.g());
    Ok(PyAnalysis {
        relative_degree: a.relative_degree,
        decoupling: a.decoupling,
        det: a.det,
        rcond: a.rcond,
        geometry_det: a.geometry_det,
        cos_phi: a.cos_phi,
        eta_row: a.eta_row,
        eta_row_generic: a.eta_row_generic,
        lg_eta: a.lg_eta,
        zd_a: z.a,
        zd_b: z.b,
        zd_residual_rms: z.residual_rms,
        zd_q_max: z.q_max,
        zd_eta: to_py1(py, z.eta)?.unbind(),
        zd_q: to_py1(py, z.q)?.unbind(),
        minimum_phase: z.minimum_phase,
        g: std::array::from_fn(|i| [g[(i, 0)], g[(i, 1)]]),
    })
}

/// Per-case set-up of a study: one :class:`FinRudderSetup` per case.
#[pyfunction]
fn fin_rudder_setups<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
) -> PyResult<Vec<PySetup>> {
    let cfg = spec.inner.clone();
    let st = py.detach(|| NavalStudy::new(cfg)).py()?;
    Ok(st
        .setups
        .iter()
        .map(|s| PySetup {
            hs: s.sea.0,
            t1: s.sea.1,
            chi: s.sea.2,
            target_phi: s.target_phi,
            target_p: s.target_p,
            omega_e: s.omega_e,
            gains: s.gains,
            w_std: s.w_std,
        })
        .collect())
}

pub(crate) fn series(py: Python<'_>, r: CaseRun, limits: Option<[[f64; 2]; 2]>) -> PyResult<PyFinRudderSeries> {
    let n = r.t.len();
    let cols2 = |v: Vec<[f64; 2]>| rows_to_py2(py, n, 2, v.into_iter().flatten().collect()).map(Bound::unbind);
    Ok(PyFinRudderSeries {
        t: to_py1(py, r.t)?.unbind(),
        x: rows_to_py2(py, n, 5, r.x.into_iter().flatten().collect())?.unbind(),
        psi_d: to_py1(py, r.psi_d)?.unbind(),
        u: cols2(r.u)?,
        u_cmd: cols2(r.u_cmd)?,
        w: cols2(r.w)?,
        s: cols2(r.s)?,
        k: cols2(r.k)?,
        eps: cols2(r.eps)?,
        eta: to_py1(py, r.eta)?.unbind(),
        rms_phi: r.rms_phi,
        rms_p: r.rms_p,
        peak_u: r.peak_u,
        peak_rate: r.peak_rate,
        limits,
    })
}

/// One recorded run: case index `case`, controller `law` (0 MIMO, 1 rudder PID, 2 fin PD,
/// 3 open loop), disturbance `seed`: a :class:`FinRudderSeries` with the servo limits.
#[pyfunction]
fn fin_rudder_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
    #[pyo3(from_py_with = arg::case)] case: usize,
    #[pyo3(from_py_with = arg::law)] law: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
) -> PyResult<PyFinRudderSeries> {
    let cfg = spec.inner.clone();
    let (run, lim) = crate::parallel::detach_interruptible(py, || -> marine_core::Result<_> {
        let st = NavalStudy::new(cfg)?;
        let (r, f) = (st.rudder.limits(), st.fins.limits());
        Ok((st.run(case, law, seed)?, [[r.0, r.1], [f.0, f.1]]))
    })?
    .py()?;
    series(py, run, Some(lim))
}

/// The whole study (every case x seed x controller) on `threads` threads: a
/// :class:`FinRudderStudy` of equal-length columns.
#[pyfunction]
fn fin_rudder_study<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
    #[pyo3(from_py_with = arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
) -> PyResult<PyStudy> {
    use marine_core::studies::fin_rudder_case::StudyRow;
    let cfg = spec.inner.clone();
    let rows = crate::parallel::detach_interruptible(py, || NavalStudy::new(cfg)?.run_all(&seeds, threads))?.py()?;
    let col = |f: &dyn Fn(&StudyRow) -> f64| to_py1(py, rows.iter().map(f).collect()).map(Bound::unbind);
    Ok(PyStudy {
        case: rows.iter().map(|r| r.case).collect(),
        seed: rows.iter().map(|r| r.seed).collect(),
        law: rows.iter().map(|r| r.law).collect(),
        rms_phi_c: col(&|r| r.rms_phi_c)?,
        rms_phi_u: col(&|r| r.rms_phi_u)?,
        rms_p_c: col(&|r| r.rms_p_c)?,
        rms_p_u: col(&|r| r.rms_p_u)?,
        rsr_phi: col(&|r| r.rsr_phi)?,
        rsr_p: col(&|r| r.rsr_p)?,
        peak_rudder: col(&|r| r.peak_u[0])?,
        peak_fin: col(&|r| r.peak_u[1])?,
        peak_rudder_rate: col(&|r| r.peak_rate[0])?,
        peak_fin_rate: col(&|r| r.peak_rate[1])?,
    })
}

crate::convert::register! {
    fn fin_rudder_analyse, fn fin_rudder_setups, fn fin_rudder_run, fn fin_rudder_study, PyFinRudderSpec,
    PyFinRudderSeries, PyAnalysis, PySetup, PyStudy
}
