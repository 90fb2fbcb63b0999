//! Bindings of `marine_core::rolldamp`: analysis of the naval vessel's affine model, the
//! fin/rudder case study (one recorded run, the batch), RAO roll targets.
//!
//! A study configuration crosses the boundary once, as a [`PyFinRudderSpec`] built field by field
//! by `marine.rolldamp.StudyConfig.spec` (SI units, radians); the binding holds no defaults.

use marine_core::naval::ReducedModel;
use marine_core::naval::{FinLimits, RudderMachinery};
use marine_core::rolldamp::disturbance::roll_spectral_rms;
use marine_core::rolldamp::smc::SmcParams;
use marine_core::rolldamp::zero_dynamics::simulate_zero_output;
use marine_core::studies::fin_rudder::{DisturbanceKind, NavalStudy, StudyConfig, analyse};
use marine_core::studies::fin_rudder_case::{CaseRun, HeadingReferenceSpec, Timeline};
use nalgebra::Vector5;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{arg, rows_to_py2, svec, to_py1};
use crate::errors::{IntoPyResult, config_err};

/// The fin/rudder case-study configuration (``marine_core::studies::fin_rudder::StudyConfig``), SI
/// units and radians, every field given: :class:`marine.rolldamp.StudyConfig` holds the defaults
/// and builds it (:meth:`~marine.rolldamp.StudyConfig.spec`); the fields are documented there.
/// A wrong type or length is a ``ConfigError`` naming the field, and the whole configuration is
/// validated here (``StudyConfig::validate``).
#[pyclass(name = "FinRudderSpec", module = "marine._core", frozen)]
pub struct PyFinRudderSpec {
    inner: StudyConfig,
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
    #[allow(clippy::too_many_arguments)]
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
        let fin_limits = match fin_limits.as_str() {
            "angle" => FinLimits::Angle { max_angle: fin_max_angle, max_rate: fin_max_rate },
            "force" => FinLimits::Force { max_force: fin_max_force, max_force_rate: fin_max_force_rate },
            other => return Err(config_err("fin_limits", other, "'angle' or 'force'")),
        };
        let disturbance = match disturbance.as_str() {
            "filter" => DisturbanceKind::Filter { lambda: filter_lambda, yaw_rate_ratio },
            "rao" => DisturbanceKind::Rao { n: rao_n, w_min: rao_w_min, w_max: rao_w_max },
            other => return Err(config_err("disturbance", other, "'filter' or 'rao'")),
        };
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

crate::convert::f64_record! {
    /// Metrics of one fin/rudder run over ``[t_on, duration]`` (``BatchMetrics``): ``rsr_phi``,
    /// ``rsr_p`` (%, eq 3.86), ``rms_phi``, ``rms_phi_open`` (rad), ``rms_p``, ``rms_p_open``
    /// (rad/s), ``max_rudder_angle`` (rad), ``max_rudder_rate`` (rad/s), ``max_fin_force`` (N),
    /// ``max_fin_force_rate`` (N/s), ``target_rms_phi`` (rad), ``omega_e`` (rad/s).
    PyFinRudderMetrics = "FinRudderMetrics" from marine_core::studies::fin_rudder_batch::BatchMetrics {
        rsr_phi, rsr_p, rms_phi, rms_phi_open, rms_p, rms_p_open, max_rudder_angle, max_rudder_rate,
        max_fin_force, max_fin_force_rate, target_rms_phi, omega_e,
    }
}

/// One run of :func:`rolldamp_batch`: its ``metrics`` and, if recorded, its ``series`` (the
/// channels of :func:`rolldamp_run`, a dict of arrays; None otherwise).
#[pyclass(name = "FinRudderRun", module = "marine._core", frozen, get_all)]
pub struct PyFinRudderRun {
    metrics: Py<PyFinRudderMetrics>,
    series: Option<Py<PyDict>>,
}

/// Relative degree, decoupling matrix, internal coordinate and zero dynamics of the naval
/// vessel's reduced model at speed `speed` (m/s) and state `x0`.
#[pyfunction]
fn rolldamp_analyse<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::speed)] speed: f64,
    #[pyo3(from_py_with = crate::convert::arg::x0)] x0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::eta_max)] eta_max: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let x0: Vector5<f64> = svec("x0", &x0)?;
    let model = ReducedModel::mss(speed).py()?;
    let a = py.detach(|| analyse(&model, &x0, eta_max, n)).py()?;
    let d = PyDict::new(py);
    d.set_item("relative_degree", a.relative_degree.to_vec())?;
    d.set_item("decoupling", a.decoupling.iter().map(|r| r.to_vec()).collect::<Vec<_>>())?;
    d.set_item("det", a.det)?;
    d.set_item("rcond", a.rcond)?;
    d.set_item("geometry_det", a.geometry_det)?;
    d.set_item("cos_phi", a.cos_phi)?;
    d.set_item("eta_row", a.eta_row.to_vec())?;
    d.set_item("eta_row_generic", a.eta_row_generic.to_vec())?;
    d.set_item("lg_eta", a.lg_eta)?;
    let z = &a.zero_dynamics;
    d.set_item("zd_a", z.a)?;
    d.set_item("zd_b", z.b)?;
    d.set_item("zd_residual_rms", z.residual_rms)?;
    d.set_item("zd_q_max", z.q_max)?;
    d.set_item("zd_eta", to_py1(py, z.eta.clone())?)?;
    d.set_item("zd_q", to_py1(py, z.q.clone())?)?;
    d.set_item("minimum_phase", z.minimum_phase)?;
    let g = model.g();
    d.set_item("g", (0..5).map(|i| vec![g[(i, 0)], g[(i, 1)]]).collect::<Vec<_>>())?;
    Ok(d)
}

/// Simulates the vessel held on `y = 0` by the zeroing input of the normal form (eq 3.78),
/// from the state with `xi = 0` and thesis internal coordinate `eta0`; returns `(n + 1, 5)` states.
#[pyfunction]
fn rolldamp_zero_output_sim<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::speed)] speed: f64,
    #[pyo3(from_py_with = crate::convert::arg::x0)] x0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::pole)] pole: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let x0: Vector5<f64> = svec("x0", &x0)?;
    if !(h.is_finite() && h > 0.0) {
        return Err(config_err("h", h, "a finite step > 0"));
    }
    let model = ReducedModel::mss(speed).py()?;
    let xs = py.detach(|| simulate_zero_output(&model, &[2, 2], &x0, h, n, pole)).py()?;
    let data: Vec<f64> = xs.iter().flat_map(|x| x.iter().copied().collect::<Vec<_>>()).collect();
    rows_to_py2(py, xs.len(), 5, data)
}

/// Per-case set-up of a study: RAO targets, filter frequency, gains, disturbance std.
#[pyfunction]
fn rolldamp_setups<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let cfg = spec.inner.clone();
    let st = py.detach(|| NavalStudy::new(cfg)).py()?;
    st.setups
        .iter()
        .map(|s| {
            let d = PyDict::new(py);
            d.set_item("hs", s.sea.0)?;
            d.set_item("t1", s.sea.1)?;
            d.set_item("chi", s.sea.2)?;
            d.set_item("target_phi", s.target_phi)?;
            d.set_item("target_p", s.target_p)?;
            d.set_item("omega_e", s.omega_e)?;
            d.set_item("gains", s.gains.to_vec())?;
            d.set_item("w_std", s.w_std.to_vec())?;
            Ok(d)
        })
        .collect()
}

fn run_to_dict<'py>(py: Python<'py>, r: CaseRun) -> PyResult<Bound<'py, PyDict>> {
    let n = r.t.len();
    let d = PyDict::new(py);
    d.set_item("t", to_py1(py, r.t)?)?;
    d.set_item("x", rows_to_py2(py, n, 5, r.x.into_iter().flatten().collect())?)?;
    d.set_item("psi_d", to_py1(py, r.psi_d)?)?;
    d.set_item("u", rows_to_py2(py, n, 2, r.u.into_iter().flatten().collect())?)?;
    d.set_item("u_cmd", rows_to_py2(py, n, 2, r.u_cmd.into_iter().flatten().collect())?)?;
    d.set_item("w", rows_to_py2(py, n, 2, r.w.into_iter().flatten().collect())?)?;
    d.set_item("s", rows_to_py2(py, n, 2, r.s.into_iter().flatten().collect())?)?;
    d.set_item("k", rows_to_py2(py, n, 2, r.k.into_iter().flatten().collect())?)?;
    d.set_item("eps", rows_to_py2(py, n, 2, r.eps.into_iter().flatten().collect())?)?;
    d.set_item("eta", to_py1(py, r.eta)?)?;
    d.set_item("rms_phi", r.rms_phi)?;
    d.set_item("rms_p", r.rms_p)?;
    d.set_item("peak_u", r.peak_u.to_vec())?;
    d.set_item("peak_rate", r.peak_rate.to_vec())?;
    Ok(d)
}

/// One recorded run: case index `case`, controller `law` (0 MIMO, 1 rudder PID, 2 fin PD,
/// 3 open loop), disturbance `seed`. Also returns the servo limits `[rudder, fins]`.
#[pyfunction]
fn rolldamp_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
    #[pyo3(from_py_with = crate::convert::arg::case)] case: usize,
    #[pyo3(from_py_with = crate::convert::arg::law)] law: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    use marine_core::studies::fin_rudder_case::Servo;
    let cfg = spec.inner.clone();
    let (run, lim) = py
        .detach(|| -> marine_core::Result<_> {
            let st = NavalStudy::new(cfg)?;
            let lim = [st.rudder.limits(), st.fins.limits()];
            Ok((st.run(case, law, seed)?, lim))
        })
        .py()?;
    let d = run_to_dict(py, run)?;
    d.set_item("limits", vec![vec![lim[0].0, lim[0].1], vec![lim[1].0, lim[1].1]])?;
    Ok(d)
}

/// The whole study (every case x seed x controller) on `threads` threads. Returns a dict of
/// equal-length arrays (one entry per row, ordered case, seed, controller).
#[pyfunction]
fn rolldamp_study<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyFinRudderSpec>,
    #[pyo3(from_py_with = crate::convert::arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = spec.inner.clone();
    let rows = py
        .detach(|| -> marine_core::Result<_> {
            let st = NavalStudy::new(cfg)?;
            st.run_all(&seeds, threads)
        })
        .py()?;
    let d = PyDict::new(py);
    let col =
        |f: &dyn Fn(&marine_core::studies::fin_rudder_case::StudyRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    d.set_item("case", rows.iter().map(|r| r.case).collect::<Vec<_>>())?;
    d.set_item("seed", rows.iter().map(|r| r.seed).collect::<Vec<_>>())?;
    d.set_item("law", rows.iter().map(|r| r.law).collect::<Vec<_>>())?;
    d.set_item("rms_phi_c", to_py1(py, col(&|r| r.rms_phi_c))?)?;
    d.set_item("rms_phi_u", to_py1(py, col(&|r| r.rms_phi_u))?)?;
    d.set_item("rms_p_c", to_py1(py, col(&|r| r.rms_p_c))?)?;
    d.set_item("rms_p_u", to_py1(py, col(&|r| r.rms_p_u))?)?;
    d.set_item("rsr_phi", to_py1(py, col(&|r| r.rsr_phi))?)?;
    d.set_item("rsr_p", to_py1(py, col(&|r| r.rsr_p))?)?;
    d.set_item("peak_rudder", to_py1(py, col(&|r| r.peak_u[0]))?)?;
    d.set_item("peak_fin", to_py1(py, col(&|r| r.peak_u[1]))?)?;
    d.set_item("peak_rudder_rate", to_py1(py, col(&|r| r.peak_rate[0]))?)?;
    d.set_item("peak_fin_rate", to_py1(py, col(&|r| r.peak_rate[1]))?)?;
    Ok(d)
}

/// A batch of independent runs (`marine_core::studies::fin_rudder_batch`): one spec per run (one
/// sea state, one angle; `record_every` > 0 records the controlled run), controller and seed per
/// run, on `threads` threads (GIL released). Returns one `FinRudderRun` per run, in order.
#[pyfunction]
fn rolldamp_batch<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::specs)] specs: Vec<PyRef<'py, PyFinRudderSpec>>,
    #[pyo3(from_py_with = crate::convert::arg::laws)] laws: Vec<usize>,
    #[pyo3(from_py_with = crate::convert::arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
) -> PyResult<Vec<PyFinRudderRun>> {
    use marine_core::studies::fin_rudder_batch::{BatchRun, run_batch};
    if laws.len() != specs.len() || seeds.len() != specs.len() {
        return Err(config_err(
            "laws/seeds",
            format!("{} laws, {} seeds", laws.len(), seeds.len()),
            &format!("one per spec ({})", specs.len()),
        ));
    }
    let runs: Vec<BatchRun> = specs
        .iter()
        .zip(laws.iter().zip(&seeds))
        .map(|(c, (&law, &seed))| BatchRun { config: c.inner.clone(), law, seed })
        .collect();
    let outs = py.detach(|| run_batch(&runs, threads)).py()?;
    outs.into_iter()
        .map(|o| {
            let series = o.series.map(|r| run_to_dict(py, r).map(Bound::unbind)).transpose()?;
            Ok(PyFinRudderRun { metrics: Py::new(py, PyFinRudderMetrics::from(&o.metrics))?, series })
        })
        .collect()
}

/// Spectral RMS of roll (rad) and roll rate (rad/s) of the RAO model (eqs 3.1, 3.16).
#[pyfunction]
fn rolldamp_roll_spectral_rms(
    #[pyo3(from_py_with = crate::convert::arg::hs)] hs: f64,
    #[pyo3(from_py_with = crate::convert::arg::t1)] t1: f64,
    #[pyo3(from_py_with = crate::convert::arg::chi)] chi: f64,
    #[pyo3(from_py_with = crate::convert::arg::speed)] speed: f64,
    #[pyo3(from_py_with = crate::convert::arg::w0)] w0: f64,
    #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
    #[pyo3(from_py_with = crate::convert::arg::w_max)] w_max: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
) -> PyResult<(f64, f64)> {
    crate::convert::finite(roll_spectral_rms(hs, t1, chi, speed, w0, zeta, w_max, n))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rolldamp_analyse, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_zero_output_sim, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_setups, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_run, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_study, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_batch, m)?)?;
    m.add_function(wrap_pyfunction!(rolldamp_roll_spectral_rms, m)?)?;
    m.add_class::<PyFinRudderSpec>()?;
    m.add_class::<PyFinRudderMetrics>()?;
    m.add_class::<PyFinRudderRun>()?;
    Ok(())
}
