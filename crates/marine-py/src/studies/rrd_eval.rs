//! Bindings of `marine_core::studies::rrd_eval` (in `marine._core.studies`): the time-domain RRD
//! run on the nonlinear naval vessel.

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{arg, or_default, to_py1};
use crate::errors::IntoPyResult;
use crate::rrd::DiscreteLti;

crate::convert::series_record! {
    /// One time-domain RRD run (a frozen result of :func:`rrd_evaluate`), sampled every integration
    /// step.
    ///
    /// Attributes
    /// ----------
    /// t : numpy.ndarray, shape (n,)
    ///     Time, s.
    /// phi : numpy.ndarray, shape (n,)
    ///     Total roll angle, rad.
    /// phi_wave : numpy.ndarray, shape (n,)
    ///     Wave-induced roll alone, rad.
    /// delta : numpy.ndarray, shape (n,)
    ///     Rudder angle, rad.
    /// delta_rate : numpy.ndarray, shape (n,)
    ///     Rudder rate, rad/s.
    /// psi : numpy.ndarray, shape (n,)
    ///     Heading, rad.
    RrdRun = "RrdRun" in "marine._core.studies", rows t {
        t: Py<PyArray1<f64>>,
        phi: Py<PyArray1<f64>>,
        phi_wave: Py<PyArray1<f64>>,
        delta: Py<PyArray1<f64>>,
        delta_rate: Py<PyArray1<f64>>,
        psi: Py<PyArray1<f64>>,
    }
}

/// Time-domain RRD run on the nonlinear naval vessel (marine_core::studies::rrd_eval::simulate):
/// returns an :class:`RrdRun` (t, phi, phi_wave, delta, delta_rate, psi); autopilot only when controller is None;
/// feedback = "rate" (roll rate) or "angle" (roll angle) fed to the controller. Every setting
/// given as None is the core's `RrdEvalConfig::default()` value (15 kn, Hs 1 m, T1 7.5 s,
/// w0 0.95718 rad/s, zeta 0.122, 400 components on [0.2, 3.0] rad/s, 600 s, h 0.02 s, ts 0.1 s,
/// autopilot k_p 1, k_d 10 s, `RudderMachinery::default()`: 40 deg, 20 deg/s, 0.1 s; roll rate).
#[pyfunction]
#[pyo3(signature = (
    chi, seed, controller = None, speed = None, hs = None, t1 = None, w0 = None, zeta = None,
    n_components = None, omega_min = None, omega_max = None, duration = None, h = None, ts = None,
    autopilot_kp = None, autopilot_kd = None, max_angle = None, max_rate = None, time_constant = None,
    feedback = None
))]
fn rrd_evaluate<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
    controller: Option<PyRefMut<'py, DiscreteLti>>,
    speed: Option<f64>,
    hs: Option<f64>,
    t1: Option<f64>,
    w0: Option<f64>,
    zeta: Option<f64>,
    #[pyo3(from_py_with = arg::n_components)] n_components: Option<usize>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    duration: Option<f64>,
    h: Option<f64>,
    ts: Option<f64>,
    autopilot_kp: Option<f64>,
    autopilot_kd: Option<f64>,
    max_angle: Option<f64>,
    max_rate: Option<f64>,
    time_constant: Option<f64>,
    feedback: Option<&str>,
) -> PyResult<RrdRun> {
    use marine_core::studies::rrd_eval::{Feedback, RrdEvalConfig, simulate};
    let d = RrdEvalConfig::default();
    let dm = d.machinery;
    let machinery = marine_core::naval::RudderMachinery::new(
        max_angle.unwrap_or(dm.max_angle),
        max_rate.unwrap_or(dm.max_rate),
        time_constant.unwrap_or(dm.time_constant),
    )
    .py()?;
    let cfg = or_default!(RrdEvalConfig from d {
        speed, hs, t1, w0, zeta, n_components, duration, h, ts, autopilot_kp, autopilot_kd;
        chi,
        omega_range: (omega_min.unwrap_or(d.omega_range.0), omega_max.unwrap_or(d.omega_range.1)),
        machinery,
        feedback: feedback.map_or(Ok(d.feedback), Feedback::parse).py()?,
        seed,
    });
    let vessel = marine_core::naval::NavalVessel::mss();
    let mut controller = controller;
    let mut lti = controller.as_mut().map(|c| c.inner.clone());
    let r = crate::parallel::detach_interruptible(py, || simulate(&vessel, &cfg, lti.as_mut()))?.py()?;
    if let (Some(c), Some(l)) = (controller.as_mut(), lti) {
        c.inner = l;
    }
    Ok(RrdRun {
        t: to_py1(py, r.t)?.unbind(),
        phi: to_py1(py, r.phi)?.unbind(),
        phi_wave: to_py1(py, r.phi_wave)?.unbind(),
        delta: to_py1(py, r.delta)?.unbind(),
        delta_rate: to_py1(py, r.delta_rate)?.unbind(),
        psi: to_py1(py, r.psi)?.unbind(),
    })
}

crate::convert::register! {
    RrdRun, fn rrd_evaluate
}
