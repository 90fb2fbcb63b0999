//! Bindings of `marine_core::studies::dp_cs3`: the thesis Ch. 5 CyberShip 3 DP case study.

use marine_core::alloc::QpSolver;
use marine_core::studies::dp_cs3;
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::errors::{IntoPyResult, config_err};

/// The optional arguments of the CyberShip 3 case study shared by `run_cs3_case` and
/// `DpLoop.cs3_case`: `None` takes the setting's value.
pub(crate) struct Cs3Args<'a> {
    pub estimator: Option<&'a str>,
    pub allocation: Option<&'a str>,
    pub control_dt: Option<f64>,
    pub gains: Option<&'a str>,
    pub omega_v: Option<f64>,
    pub surface_root: Option<f64>,
    pub omega_i: Option<f64>,
    pub setting: Option<&'a str>,
    pub qp_solver: Option<&'a str>,
}

/// The case-study options of `run_cs3_case` and `DpLoop.cs3_case` (one reading of the arguments
/// for both).
pub(crate) fn cs3_options(case: u8, law: &str, seed: u64, a: &Cs3Args<'_>) -> PyResult<dp_cs3::Cs3Options> {
    use dp_cs3::{Cs3Options, DtvscDesign};
    let d = DtvscDesign::default();
    let dtvsc = match a.gains.unwrap_or("designed") {
        "designed" => Some(DtvscDesign {
            omega_v: a.omega_v.unwrap_or(d.omega_v),
            surface_root: a.surface_root.unwrap_or(d.surface_root),
            omega_i: a.omega_i.unwrap_or(d.omega_i),
        }),
        "fixed" => None,
        other => return Err(config_err("gains", other, "\"designed\" or \"fixed\"")),
    };
    let mut opts = match a.setting.unwrap_or("extension") {
        "extension" => Cs3Options::new(case, law, seed),
        "thesis" => Cs3Options::thesis(case, law, seed),
        other => return Err(config_err("setting", other, "\"extension\" or \"thesis\"")),
    };
    if let Some(e) = a.estimator {
        e.clone_into(&mut opts.estimator);
    }
    if let Some(s) = a.allocation {
        s.clone_into(&mut opts.allocation);
    }
    if let Some(h) = a.control_dt {
        opts.control_dt = h;
    }
    opts.dtvsc = dtvsc;
    opts.qp_solver = a.qp_solver.map_or(Ok(QpSolver::default()), |s| QpSolver::parse("qp_solver", s)).py()?;
    Ok(opts)
}

/// Runs one case (1-3) of the thesis Ch. 5 CyberShip 3 DP study (2000 s); returns (channel
/// names, data (rows, channels)) sampled at 0.1 s. `setting = "extension"` (None): EKF,
/// dynamic allocation with f >= 0, control at 0.1 s, designed DTVSC gains, wind and current
/// towards 45 deg; `gains = "fixed"` uses the 0.5 s surface (roots 0.5, 0.7). `setting =
/// "thesis"`: the thesis' setting (`Cs3Options::thesis`: state feedback, reversible thrusters,
/// environment along north, PID with reference feed-forward). Every `None` argument takes the
/// core's value (`Cs3Options`, `DtvscDesign::default()`: gains "designed", omega_v 1 rad/s,
/// surface_root 0, omega_i 0.01 rad/s, duration 2000 s); `slow_loads = false` switches the
/// slowly varying (Gauss-Markov) loads off; `qp_solver` ("active_set" or "clarabel") solves the
/// `allocation = "qp"` problem.
#[pyfunction]
#[pyo3(signature = (
    case, law, seed, estimator = None, allocation = None, duration = None, control_dt = None,
    gains = None, omega_v = None, surface_root = None, omega_i = None, setting = None,
    slow_loads = None, qp_solver = None
))]
fn run_cs3_case<'py>(
    py: Python<'py>,
    case: u8,
    law: &str,
    seed: u64,
    estimator: Option<&str>,
    allocation: Option<&str>,
    duration: Option<f64>,
    control_dt: Option<f64>,
    gains: Option<&str>,
    omega_v: Option<f64>,
    surface_root: Option<f64>,
    omega_i: Option<f64>,
    setting: Option<&str>,
    slow_loads: Option<bool>,
    qp_solver: Option<&str>,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let a = Cs3Args { estimator, allocation, control_dt, gains, omega_v, surface_root, omega_i, setting, qp_solver };
    let mut opts = cs3_options(case, law, seed, &a)?;
    if let Some(t) = duration {
        opts.duration = t;
    }
    if slow_loads == Some(false) {
        opts.bias_noise = [0.0; 3];
    }
    let traj = crate::parallel::detach_interruptible(py, || dp_cs3::run_case(&opts))?.py()?;
    let cols = traj.names.len();
    Ok((traj.names, crate::convert::rows_to_py2(py, traj.rows, cols, traj.data)?))
}

crate::convert::register! {
    fn run_cs3_case
}
