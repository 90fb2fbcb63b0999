//! Bindings of `marine_core::studies::rrd_eval` (in `marine._core.studies`): the time-domain RRD
//! run on the nonlinear naval vessel.

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::to_py1;
use crate::errors::IntoPyResult;
use crate::rrd::DiscreteLti;

type Series<'py> = Bound<'py, PyArray1<f64>>;

/// Time-domain RRD run on the nonlinear naval vessel (marine_core::studies::rrd_eval::simulate):
/// returns (t, phi, phi_wave, delta, delta_rate, psi); autopilot only when controller is None;
/// feedback = "rate" (roll rate) or "angle" (roll angle) fed to the controller.
#[pyfunction]
#[pyo3(signature = (
    chi, seed, controller = None, speed = 15.0 * 1852.0 / 3600.0, hs = 1.0, t1 = 7.5, w0 = 0.95718,
    zeta = 0.122, n_components = 400, omega_min = 0.2, omega_max = 3.0, duration = 600.0, h = 0.02,
    ts = 0.1, autopilot_kp = 1.0, autopilot_kd = 10.0, max_angle = 40f64.to_radians(),
    max_rate = 20f64.to_radians(), time_constant = 0.1, feedback = "rate"
))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn rrd_evaluate<'py>(
    py: Python<'py>,
    chi: f64,
    seed: u64,
    controller: Option<PyRefMut<'py, DiscreteLti>>,
    speed: f64,
    hs: f64,
    t1: f64,
    w0: f64,
    zeta: f64,
    n_components: usize,
    omega_min: f64,
    omega_max: f64,
    duration: f64,
    h: f64,
    ts: f64,
    autopilot_kp: f64,
    autopilot_kd: f64,
    max_angle: f64,
    max_rate: f64,
    time_constant: f64,
    feedback: &str,
) -> PyResult<(Series<'py>, Series<'py>, Series<'py>, Series<'py>, Series<'py>, Series<'py>)> {
    use marine_core::studies::rrd_eval::{RrdEvalConfig, simulate};
    let machinery = marine_core::naval::RudderMachinery::new(max_angle, max_rate, time_constant).py()?;
    let cfg = RrdEvalConfig {
        speed,
        hs,
        t1,
        chi,
        w0,
        zeta,
        n_components,
        omega_range: (omega_min, omega_max),
        duration,
        h,
        ts,
        autopilot_kp,
        autopilot_kd,
        machinery,
        feedback: marine_core::studies::rrd_eval::Feedback::parse(feedback).py()?,
        seed,
    };
    let vessel = marine_core::naval::NavalVessel::mss();
    let mut controller = controller;
    let mut lti = controller.as_mut().map(|c| c.inner.clone());
    let r = py.detach(|| simulate(&vessel, &cfg, lti.as_mut())).py()?;
    if let (Some(c), Some(l)) = (controller.as_mut(), lti) {
        c.inner = l;
    }
    Ok((
        to_py1(py, r.t)?,
        to_py1(py, r.phi)?,
        to_py1(py, r.phi_wave)?,
        to_py1(py, r.delta)?,
        to_py1(py, r.delta_rate)?,
        to_py1(py, r.psi)?,
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rrd_evaluate, m)?)?;
    Ok(())
}
