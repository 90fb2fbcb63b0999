//! Bindings of `marine_core::rolldamp`: analysis of the naval vessel's affine model, the
//! fin/rudder case study (one recorded run, the batch), RAO roll targets.
//!
//! Study configurations cross the boundary as a flat `dict` (SI units, radians; see
//! `marine.rolldamp.StudyConfig`); unknown keys are a `ConfigError`.

use marine_core::naval::ReducedModel;
use marine_core::naval::{FinLimits, RudderMachinery};
use marine_core::rolldamp::disturbance::roll_spectral_rms;
use marine_core::rolldamp::zero_dynamics::simulate_zero_output;
use marine_core::studies::fin_rudder::{DisturbanceKind, NavalStudy, StudyConfig, analyse};
use marine_core::studies::fin_rudder_case::{CaseRun, HeadingReferenceSpec};
use nalgebra::Vector5;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{rows_to_py2, svec, to_py1};
use crate::errors::{IntoPyResult, config_err};

const KEYS: &[&str] = &[
    "speed",
    "seas",
    "chis",
    "h",
    "duration",
    "t_on",
    "t_step",
    "psi_ref",
    "heading_reference",
    "record_every",
    "rudder_max_angle",
    "rudder_max_rate",
    "rudder_time_constant",
    "fin_limits",
    "fin_max_angle",
    "fin_max_rate",
    "fin_max_force",
    "fin_max_force_rate",
    "fin_time_constant",
    "rao_w0",
    "roll_w_max",
    "disturbance",
    "filter_lambda",
    "yaw_rate_ratio",
    "rao_n",
    "rao_w_min",
    "rao_w_max",
    "smc_lambda",
    "smc_bandwidth",
    "smc_epsilon",
    "smc_eta",
    "smc_rho_f",
    "smc_d_f",
    "smc_delta_g",
    "w_sigma_factor",
    "nominal_delta_f",
    "nominal_delta_g",
    "pid",
    "fin_pd",
];

fn get_f(d: &Bound<'_, PyDict>, k: &str, default: f64) -> PyResult<f64> {
    match d.get_item(k)? {
        Some(v) => v.extract::<f64>().map_err(|_| config_err(k, v, "a float")),
        None => Ok(default),
    }
}

fn get_arr<const N: usize>(d: &Bound<'_, PyDict>, k: &str, default: [f64; N]) -> PyResult<[f64; N]> {
    match d.get_item(k)? {
        Some(v) => {
            let xs: Vec<f64> = v.extract().map_err(|_| config_err(k, &v, &format!("a list of {N} floats")))?;
            xs.try_into().map_err(|xs: Vec<f64>| config_err(k, format!("length {}", xs.len()), &format!("length {N}")))
        }
        None => Ok(default),
    }
}

fn get_s(d: &Bound<'_, PyDict>, k: &str, default: &str) -> PyResult<String> {
    match d.get_item(k)? {
        Some(v) => v.extract::<String>().map_err(|_| config_err(k, v, "a string")),
        None => Ok(default.to_owned()),
    }
}

/// Builds a core `StudyConfig` from the flat dict (defaults = `StudyConfig::thesis()`).
fn study_config(d: &Bound<'_, PyDict>) -> PyResult<StudyConfig> {
    for k in d.keys() {
        let ks: String = k.extract()?;
        if !KEYS.contains(&ks.as_str()) {
            return Err(config_err(&ks, "unknown key", &format!("one of {KEYS:?}")));
        }
    }
    let mut c = StudyConfig::thesis();
    c.speed = get_f(d, "speed", c.speed)?;
    if let Some(v) = d.get_item("seas")? {
        let s: Vec<Vec<f64>> = v.extract().map_err(|_| config_err("seas", &v, "a list of [hs, t1] pairs"))?;
        c.seas = s
            .iter()
            .enumerate()
            .map(|(i, p)| match p.as_slice() {
                [hs, t1] => Ok((*hs, *t1)),
                _ => Err(config_err(&format!("seas[{i}]"), format!("{p:?}"), "a pair [hs, t1]")),
            })
            .collect::<PyResult<_>>()?;
    }
    if let Some(v) = d.get_item("chis")? {
        c.chis = v.extract().map_err(|_| config_err("chis", &v, "a list of angles in rad"))?;
    }
    let tl = &mut c.timeline;
    tl.h = get_f(d, "h", tl.h)?;
    tl.duration = get_f(d, "duration", tl.duration)?;
    tl.t_on = get_f(d, "t_on", tl.t_on)?;
    tl.t_step = get_f(d, "t_step", tl.t_step)?;
    tl.psi_ref = get_f(d, "psi_ref", tl.psi_ref)?;
    if let Some(v) = d.get_item("heading_reference")? {
        tl.heading_reference = if v.is_none() {
            None
        } else {
            let xs: Vec<f64> = v.extract().map_err(|_| {
                config_err("heading_reference", &v, "None or [w rad/s, zeta, r_max rad/s, a_max rad/s^2]")
            })?;
            match xs.as_slice() {
                [w, zeta, r_max, a_max] => {
                    Some(HeadingReferenceSpec { w: *w, zeta: *zeta, r_max: *r_max, a_max: *a_max })
                }
                _ => {
                    return Err(config_err(
                        "heading_reference",
                        format!("length {}", xs.len()),
                        "None or 4 floats [w rad/s, zeta, r_max rad/s, a_max rad/s^2]",
                    ));
                }
            }
        };
    }
    if let Some(v) = d.get_item("record_every")? {
        tl.record_every = v.extract().map_err(|_| config_err("record_every", &v, "an int >= 0"))?;
    }
    let r = c.rudder;
    c.rudder = RudderMachinery::new(
        get_f(d, "rudder_max_angle", r.max_angle)?,
        get_f(d, "rudder_max_rate", r.max_rate)?,
        get_f(d, "rudder_time_constant", r.time_constant)?,
    )
    .py()?;
    c.fin_limits = match get_s(d, "fin_limits", "angle")?.as_str() {
        "angle" => FinLimits::Angle {
            max_angle: get_f(d, "fin_max_angle", 28.8f64.to_radians())?,
            max_rate: get_f(d, "fin_max_rate", 23f64.to_radians())?,
        },
        "force" => FinLimits::Force {
            max_force: get_f(d, "fin_max_force", 1.0e7)?,
            max_force_rate: get_f(d, "fin_max_force_rate", 1.5e5)?,
        },
        other => return Err(config_err("fin_limits", other, "'angle' or 'force'")),
    };
    c.fin_time_constant = get_f(d, "fin_time_constant", c.fin_time_constant)?;
    c.rao_w0 = get_f(d, "rao_w0", c.rao_w0)?;
    c.roll_w_max = get_f(d, "roll_w_max", c.roll_w_max)?;
    c.disturbance = match get_s(d, "disturbance", "filter")?.as_str() {
        "filter" => DisturbanceKind::Filter {
            lambda: get_f(d, "filter_lambda", 0.1)?,
            yaw_rate_ratio: get_f(d, "yaw_rate_ratio", 0.1)?,
        },
        "rao" => {
            let n = match d.get_item("rao_n")? {
                Some(v) => v.extract().map_err(|_| config_err("rao_n", &v, "an int >= 2"))?,
                None => 200,
            };
            DisturbanceKind::Rao { n, w_min: get_f(d, "rao_w_min", 0.2)?, w_max: get_f(d, "rao_w_max", 3.0)? }
        }
        other => return Err(config_err("disturbance", other, "'filter' or 'rao'")),
    };
    let s = &mut c.smc;
    s.lambda = get_arr(d, "smc_lambda", s.lambda)?;
    s.epsilon = get_arr(d, "smc_epsilon", s.epsilon)?;
    s.bandwidth = get_arr(d, "smc_bandwidth", s.bandwidth)?;
    s.eta = get_arr(d, "smc_eta", s.eta)?;
    s.rho_f = get_f(d, "smc_rho_f", s.rho_f)?;
    s.d_f = get_arr(d, "smc_d_f", s.d_f)?;
    s.delta_g = get_f(d, "smc_delta_g", s.delta_g)?;
    c.w_sigma_factor = get_f(d, "w_sigma_factor", c.w_sigma_factor)?;
    c.nominal_delta_f = get_f(d, "nominal_delta_f", c.nominal_delta_f)?;
    c.nominal_delta_g = get_arr(d, "nominal_delta_g", c.nominal_delta_g)?;
    let p = get_arr(d, "pid", [c.pid.0, c.pid.1, c.pid.2])?;
    c.pid = (p[0], p[1], p[2]);
    let f = get_arr(d, "fin_pd", [c.fin_pd.0, c.fin_pd.1])?;
    c.fin_pd = (f[0], f[1]);
    c.validate().py()?;
    Ok(c)
}

/// Relative degree, decoupling matrix, internal coordinate and zero dynamics of the naval
/// vessel's reduced model at speed `speed` (m/s) and state `x0`.
#[pyfunction]
#[pyo3(signature = (speed, x0, eta_max = 2.0, n = 41))]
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
#[pyo3(signature = (speed, x0, h, n, pole = 1.0))]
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
fn rolldamp_setups<'py>(py: Python<'py>, config: &Bound<'py, PyDict>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let cfg = study_config(config)?;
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
    config: &Bound<'py, PyDict>,
    #[pyo3(from_py_with = crate::convert::arg::case)] case: usize,
    #[pyo3(from_py_with = crate::convert::arg::law)] law: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    use marine_core::studies::fin_rudder_case::Servo;
    let cfg = study_config(config)?;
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
#[pyo3(signature = (config, seeds, threads = 1))]
fn rolldamp_study<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyDict>,
    #[pyo3(from_py_with = crate::convert::arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = study_config(config)?;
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

/// A batch of independent runs (`marine_core::studies::fin_rudder_batch`): one flat config dict (one sea
/// state, one angle; `record_every` > 0 records the controlled run), controller and seed per run,
/// on `threads` threads (GIL released). Returns one dict per run: metrics, and `series` if recorded.
#[pyfunction]
#[pyo3(signature = (configs, laws, seeds, threads = 1))]
fn rolldamp_batch<'py>(
    py: Python<'py>,
    configs: Vec<Bound<'py, PyDict>>,
    #[pyo3(from_py_with = crate::convert::arg::laws)] laws: Vec<usize>,
    #[pyo3(from_py_with = crate::convert::arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    use marine_core::studies::fin_rudder_batch::{BatchRun, run_batch};
    if laws.len() != configs.len() || seeds.len() != configs.len() {
        return Err(config_err(
            "laws/seeds",
            format!("{} laws, {} seeds", laws.len(), seeds.len()),
            &format!("one per config ({})", configs.len()),
        ));
    }
    let runs = configs
        .iter()
        .zip(laws.iter().zip(&seeds))
        .map(|(c, (&law, &seed))| Ok(BatchRun { config: study_config(c)?, law, seed }))
        .collect::<PyResult<Vec<_>>>()?;
    let outs = py.detach(|| run_batch(&runs, threads)).py()?;
    outs.into_iter()
        .map(|o| {
            let m = &o.metrics;
            let d = PyDict::new(py);
            d.set_item("rsr_phi", m.rsr_phi)?;
            d.set_item("rsr_p", m.rsr_p)?;
            d.set_item("rms_phi", m.rms_phi)?;
            d.set_item("rms_phi_open", m.rms_phi_open)?;
            d.set_item("rms_p", m.rms_p)?;
            d.set_item("rms_p_open", m.rms_p_open)?;
            d.set_item("max_rudder_angle", m.max_rudder_angle)?;
            d.set_item("max_rudder_rate", m.max_rudder_rate)?;
            d.set_item("max_fin_force", m.max_fin_force)?;
            d.set_item("max_fin_force_rate", m.max_fin_force_rate)?;
            d.set_item("target_rms_phi", m.target_rms_phi)?;
            d.set_item("omega_e", m.omega_e)?;
            if let Some(r) = o.series {
                d.set_item("series", run_to_dict(py, r)?)?;
            }
            Ok(d)
        })
        .collect()
}

/// Spectral RMS of roll (rad) and roll rate (rad/s) of the RAO model (eqs 3.1, 3.16).
#[pyfunction]
#[pyo3(signature = (hs, t1, chi, speed, w0, zeta, w_max = 5.0, n = 20001))]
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
    Ok(())
}
