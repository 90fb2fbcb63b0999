//! Bindings of `marine_core::{sim, sensor, metrics}`: the closed-loop engine (`simulate`), the
//! built-in PID controller and environment, sensor specs, a Python-callable controller adapter
//! and the metrics.

use std::sync::{Arc, Mutex};

use marine_core::batch::{DP_METRIC_NAMES, DpJob, run_dp_batch};
use marine_core::dpsystem::{DpSystem, DpSystemSpec, LawSpec, PidGainSpec};
use marine_core::error::MarineError;
use marine_core::metrics;
use marine_core::sensor::SensorSpec;
use marine_core::sim::{
    BasicEnvironment, BasicEnvironmentSpec, Commands, Controller, Environment, ExternalLoad, Measurements,
    SensorSuiteSpec, Setpoints, SimConfig, Simulation, WfDof, WindLoad, WithExternalLoad,
};
use marine_core::vessel::catalogue::SUPPLY_WIND_HULL;
use marine_core::wind::{Blendermann, ShipType, WindModel, flow_direction_from_met};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::buffer::PyBuffer;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::control::Pid;
use crate::convert::{PerDof, arg, columns_to_py2, rows_to_py2, svec, vec_finite};
use crate::dpsystem::PyDpLoop;
use crate::errors::{IntoPyResult, config_err};
use crate::vessel::{PyThrusters, PyVessel3};

fn vec3(v: Option<PerDof<3>>, default: Vector3<f64>) -> Vector3<f64> {
    v.map_or(default, |v| v.vector())
}

/// The built-in station keeping of `pid` (its law and feedback, pseudo-inverse allocation)
/// sampled at `control_dt` (s); the PID's own `h`, when set, must equal `control_dt`.
pub(crate) fn pid_system(pid: &Pid, control_dt: f64) -> PyResult<DpSystemSpec> {
    if let Some(h) = pid.h
        && (h - control_dt).abs() > 1e-12 * control_dt.abs()
    {
        return Err(config_err(
            "controller.h",
            h,
            &format!("None or control_dt = {control_dt} s (the controller runs every control_dt)"),
        ));
    }
    let mut spec = DpSystemSpec::station_keeping(
        PidGainSpec::Gains(pid.gains),
        Vector3::repeat(f64::INFINITY),
        pid.estimator.clone(),
        control_dt,
    );
    spec.law = LawSpec::Pid { gains: PidGainSpec::Gains(pid.gains), form: pid.form };
    Ok(spec)
}

/// The DP system of a `simulate` / `DpJob` controller sampled at `control_dt` (s): a
/// `marine.dp.Pid` (the built-in station keeping) or a `marine.dp.DpLoop` (its spec, built for
/// the run's vessel and thrusters); `None` for anything else.
fn system_of(controller: &Bound<'_, PyAny>, control_dt: f64, n_thrusters: usize) -> PyResult<Option<DpSystemSpec>> {
    if let Ok(pid) = controller.cast::<Pid>() {
        return pid_system(&pid.borrow(), control_dt).map(Some);
    }
    let Ok(dp) = controller.cast::<PyDpLoop>() else { return Ok(None) };
    let dp = dp.borrow();
    let spec = dp.spec();
    if (spec.h - control_dt).abs() > 1e-12 * control_dt.abs() {
        return Err(config_err(
            "controller.control_dt",
            spec.h,
            &format!("control_dt = {control_dt} s (the DP loop runs every control_dt)"),
        ));
    }
    if dp.n_thrusters() != n_thrusters {
        return Err(config_err(
            "controller.n_thrusters",
            dp.n_thrusters(),
            &format!("the run's {n_thrusters} thrusters (build the DpLoop with the run's bank)"),
        ));
    }
    Ok(Some(spec.clone()))
}

/// Built-in environment: constant current, eq (4.3) bias, eq (4.4) WF motion, optional wind.
///
/// Constructor arguments
/// ---------------------
/// Every argument None takes the calm value of ``BasicEnvironmentSpec::default()`` (no current,
/// no bias, WF off with w0 = 0.8 rad/s, lambda = 0.1, no wind).
///
/// current_speed : float, optional
///     m/s (None: 0).
/// current_direction : float, optional
///     Direction the current flows towards, rad (NED, clockwise from north; None: 0).
/// bias_mean, bias_noise, bias_time_constant : float or sequence of 3 floats, optional
///     Slowly varying bias of eq (4.3) in NED: mean (N, N, N m), noise intensity (per sqrt(s)),
///     time constant (s; ``inf`` = Wiener process, also for None).
/// wf_w0, wf_lambda, wf_sigma : float or sequence of 3 floats, optional
///     Wave-frequency motion of eq (4.4) per DOF: peak frequency (rad/s), relative damping (-),
///     standard deviation (m, m, rad; None: 0, the DOF off).
/// wind_speed : float, optional
///     Mean wind speed, m/s (0 or None = no wind).
/// wind_direction_from : float, optional
///     Direction the wind comes from, rad (None: 0,
///     ``BasicEnvironmentSpec::DEFAULT_WIND_DIRECTION_FROM``).
/// wind_ship_type : str, optional
///     Blendermann ship type (None: "offshore_supply_vessel",
///     ``BasicEnvironmentSpec::DEFAULT_WIND_SHIP_TYPE``).
/// wind_areas : sequence of 5 floats, optional
///     A_F (m^2), A_L (m^2), L_oa (m), s_H (m), s_L (m); needed when ``wind_speed > 0``.
///
/// Examples
/// --------
/// >>> from marine.sim import BasicEnvironment
/// >>> env = BasicEnvironment(current_speed=0.5, wf_sigma=0.2)
#[pyclass(module = "marine._core.sim", name = "BasicEnvironment", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyEnvironment {
    spec: BasicEnvironmentSpec,
    /// Wind asked for without areas: (ship type, speed m/s, direction from rad), resolved with the
    /// built-in hull's geometry when the vessel is known (`spec_for`).
    hull_wind: Option<(String, f64, f64)>,
}

fn wind_load(ship_type: &str, speed: f64, direction_from: f64, a: &[f64]) -> PyResult<WindLoad> {
    if a.len() != 5 {
        return Err(config_err("wind.areas", format!("length {}", a.len()), "length 5: A_F, A_L, L_oa, s_H, s_L"));
    }
    let p = ShipType::from_name(ship_type).py()?.params();
    let model = WindModel::Blendermann(Blendermann::new(p, a[0], a[1], a[2], a[3], a[4]).py()?);
    if !direction_from.is_finite() {
        return Err(config_err("wind.direction", direction_from, "a finite angle in rad"));
    }
    Ok(WindLoad { model, speed, beta_w: flow_direction_from_met(direction_from), rho_a: marine_core::RHO_AIR })
}

impl PyEnvironment {
    /// The environment for `vessel`: wind without areas takes the built-in hull's
    /// (`vessel::catalogue::wind_hull`).
    fn spec_for(&self, vessel: &marine_core::vessel::Vessel3) -> PyResult<BasicEnvironmentSpec> {
        let mut spec = self.spec.clone();
        if let Some((ship, speed, dir)) = &self.hull_wind {
            let a = marine_core::vessel::catalogue::wind_hull(vessel.name()).ok_or_else(|| {
                config_err(
                    "wind.areas",
                    "None",
                    &format!(
                        "[A_F m^2, A_L m^2, L_oa m, s_H m, s_L m] for the vessel {:?} (built-in areas only for supply, osv, cybership3)",
                        vessel.name()
                    ),
                )
            })?;
            spec.wind = Some(wind_load(ship, *speed, *dir, &a)?);
        }
        Ok(spec)
    }
}

#[pymethods]
impl PyEnvironment {
    /// current_speed (m/s), current_direction (rad, flowing towards), bias_mean (N, N, N m in n),
    /// bias_noise (per sqrt(s)), bias_time_constant (s, inf = Wiener), WF per DOF: wf_w0 (rad/s),
    /// wf_lambda (-), wf_sigma (m, m, rad). Every per-DOF argument is one float (all DOFs) or 3.
    #[new]
    #[pyo3(signature = (current_speed = None, current_direction = None, bias_mean = None, bias_noise = None,
                        bias_time_constant = None, wf_w0 = None, wf_lambda = None, wf_sigma = None,
                        wind_speed = None, wind_direction_from = None, wind_ship_type = None, wind_areas = None))]
    fn new(
        #[pyo3(from_py_with = arg::current_speed)] current_speed: Option<f64>,
        #[pyo3(from_py_with = arg::current_direction)] current_direction: Option<f64>,
        #[pyo3(from_py_with = arg::bias_mean)] bias_mean: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::bias_noise)] bias_noise: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::bias_time_constant)] bias_time_constant: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::wf_w0)] wf_w0: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::wf_lambda)] wf_lambda: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::wf_sigma)] wf_sigma: Option<PerDof<3>>,
        #[pyo3(from_py_with = arg::wind_speed)] wind_speed: Option<f64>,
        #[pyo3(from_py_with = arg::wind_direction_from)] wind_direction_from: Option<f64>,
        wind_ship_type: Option<&str>,
        #[pyo3(from_py_with = arg::wind_areas)] wind_areas: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let calm = BasicEnvironmentSpec::default();
        let wind_speed = wind_speed.unwrap_or(0.0);
        let wind_direction_from = wind_direction_from.unwrap_or(BasicEnvironmentSpec::DEFAULT_WIND_DIRECTION_FROM);
        let wind_ship_type = wind_ship_type.unwrap_or(BasicEnvironmentSpec::DEFAULT_WIND_SHIP_TYPE.name());
        let (wind, hull_wind) = if wind_speed > 0.0 {
            if let Some(a) = wind_areas {
                (Some(wind_load(wind_ship_type, wind_speed, wind_direction_from, &a)?), None)
            } else {
                // checked now with a built-in hull's geometry; the vessel's own at run time
                wind_load(wind_ship_type, wind_speed, wind_direction_from, &SUPPLY_WIND_HULL)?;
                (None, Some((wind_ship_type.to_owned(), wind_speed, wind_direction_from)))
            }
        } else if wind_speed == 0.0 {
            (None, None)
        } else {
            return Err(config_err("wind.speed", wind_speed, "a speed >= 0 m/s"));
        };
        let w0 = vec3(wf_w0, Vector3::from_fn(|i, _| calm.wf[i].w0));
        let lam = vec3(wf_lambda, Vector3::from_fn(|i, _| calm.wf[i].lambda));
        let sig = vec3(wf_sigma, Vector3::from_fn(|i, _| calm.wf[i].sigma));
        let spec = BasicEnvironmentSpec {
            current_speed: current_speed.unwrap_or(calm.current_speed),
            current_direction: current_direction.unwrap_or(calm.current_direction),
            bias_mean: vec3(bias_mean, calm.bias_mean),
            bias_noise: vec3(bias_noise, calm.bias_noise),
            bias_time_constant: vec3(bias_time_constant, calm.bias_time_constant),
            wf: [0, 1, 2].map(|i| WfDof { w0: w0[i], lambda: lam[i], sigma: sig[i] }),
            wind,
        };
        // validate the fields now; the discretisation waits for the run's step
        spec.validate().py()?;
        Ok(Self { spec, hull_wind })
    }
}

/// A sensor: rate (Hz), white noise std, bias, random walk per channel, dropout windows.
#[pyclass(module = "marine._core.sim", name = "SensorSpec", frozen, from_py_object)]
#[derive(Clone)]
pub struct PySensorSpec {
    spec: SensorSpec,
}

#[pymethods]
impl PySensorSpec {
    #[new]
    #[pyo3(signature = (name, rate_hz, noise_std, bias = None, random_walk = None, dropouts = None))]
    fn new(
        name: &str,
        #[pyo3(from_py_with = arg::rate_hz)] rate_hz: f64,
        #[pyo3(from_py_with = arg::noise_std)] noise_std: Vec<f64>,
        #[pyo3(from_py_with = arg::bias)] bias: Option<Vec<f64>>,
        #[pyo3(from_py_with = arg::random_walk)] random_walk: Option<Vec<f64>>,
        #[pyo3(from_py_with = arg::dropouts)] dropouts: Option<Vec<(f64, f64)>>,
    ) -> PyResult<Self> {
        let n = noise_std.len();
        let spec = SensorSpec {
            name: name.to_owned(),
            rate_hz,
            noise_std,
            bias: bias.unwrap_or_else(|| vec![0.0; n]),
            random_walk: random_walk.unwrap_or_else(|| vec![0.0; n]),
            dropouts: dropouts.unwrap_or_default(),
        };
        spec.validate(n).py()?;
        Ok(Self { spec })
    }
}

/// Adapter: a Python callable `f(meas: dict) -> (thrust, alpha)` called once per control sample
/// (the run holds the GIL). The dict and its arrays are built once per run and refreshed in place
/// before every call: all float arrays are views of one float64 buffer, the two flag arrays views
/// of one bool buffer, both written through buffer exports held for the run (no array borrow, two
/// scalar objects per call, no new arrays; the returned arrays are read element by element). The
/// views are only valid during the call: the next call overwrites them (copy what you keep).
struct PyCallableController {
    func: Py<PyAny>,
    n: usize,
    err: Arc<Mutex<Option<PyErr>>>,
    names: Vec<String>,
    /// The dict and the buffer exports of its float and bool arrays, made at the first call.
    views: Option<Views>,
}

/// The controller dict, the buffer-protocol exports of the float64 and bool arrays its entries
/// view (held for the run: each call writes through them, no borrow of the arrays), and the
/// staging row of the floats.
struct Views {
    dict: Py<PyDict>,
    floats: PyBuffer<f64>,
    /// Bytes (0 / 1) under the numpy bool view the flag entries slice.
    flags: PyBuffer<u8>,
    row: Vec<f64>,
}

/// Float-buffer layout of the controller dict: name, offset, length (`n` = thrusters).
fn view_layout(n: usize) -> [(&'static str, usize, usize); 7] {
    [
        ("eta_m", 0, 3),
        ("nu_m", 3, 3),
        ("eta", 6, 3),
        ("nu", 9, 3),
        ("eta_ref", 12, 3),
        ("thrust", 15, n),
        ("alpha", 15 + n, n),
    ]
}

impl PyCallableController {
    fn make_views(&self, py: Python<'_>) -> PyResult<Views> {
        let fbuf = PyArray1::<f64>::zeros(py, 15 + 2 * self.n, false);
        // the flags: a bool view of a uint8 buffer (the buffer protocol has no bool element type)
        let bbuf = PyArray1::<u8>::zeros(py, 6, false);
        let bview = bbuf.call_method1("view", (numpy::dtype::<bool>(py),))?;
        let d = PyDict::new(py);
        for (name, off, len) in view_layout(self.n) {
            d.set_item(name, fbuf.get_item(pyo3::types::PySlice::new(py, off as isize, (off + len) as isize, 1))?)?;
        }
        d.set_item("eta_new", bview.get_item(pyo3::types::PySlice::new(py, 0, 3, 1))?)?;
        d.set_item("nu_new", bview.get_item(pyo3::types::PySlice::new(py, 3, 6, 1))?)?;
        Ok(Views {
            dict: d.unbind(),
            floats: PyBuffer::get(fbuf.as_any())?,
            flags: PyBuffer::get(bbuf.as_any())?,
            row: vec![0.0; 15 + 2 * self.n],
        })
    }

    fn call(&mut self, k: u64, t: f64, meas: &Measurements, cmd: &mut Commands) -> PyResult<()> {
        Python::attach(|py| {
            if self.views.is_none() {
                self.views = Some(self.make_views(py)?);
            }
            let Some(v) = self.views.as_mut() else { unreachable!("views were just made") };
            let n = self.n;
            let buf = &mut v.row;
            for (src, off) in [(&meas.eta_m, 0), (&meas.nu_m, 3), (&meas.eta, 6), (&meas.nu, 9), (&meas.eta_ref, 12)] {
                buf[off..off + 3].copy_from_slice(src.as_slice());
            }
            buf[15..15 + n].copy_from_slice(&meas.thrust);
            buf[15 + n..15 + 2 * n].copy_from_slice(&meas.alpha);
            v.floats.copy_from_slice(py, buf)?;
            let (e, u) = (meas.eta_new, meas.nu_new);
            let fl = [e[0], e[1], e[2], u[0], u[1], u[2]].map(u8::from);
            v.flags.copy_from_slice(py, &fl)?;
            let d = v.dict.bind(py);
            d.set_item("k", k)?;
            d.set_item("t", t)?;
            let out = self.func.bind(py).call1((d,))?;
            let bad = || {
                config_err(
                    "controller return value",
                    "an object that is not (thrust, alpha)",
                    "a tuple of two sequences of floats",
                )
            };
            let (fo, ao): (Bound<'_, PyAny>, Bound<'_, PyAny>) = out.extract().map_err(|_| bad())?;
            let nf = read_floats(&fo, &mut cmd.thrust).map_err(|_| bad())?;
            let na = read_floats(&ao, &mut cmd.alpha).map_err(|_| bad())?;
            if nf != n || na != n {
                return Err(config_err(
                    "controller return value",
                    format!("lengths {nf} and {na}"),
                    &format!("{n} thrusts and {n} angles"),
                ));
            }
            Ok(())
        })
    }
}

/// Copies a float64 array (fast path) or any sequence of floats into `out` if the lengths match;
/// returns the length found (`out` untouched on a mismatch).
fn read_floats(ob: &Bound<'_, PyAny>, out: &mut [f64]) -> PyResult<usize> {
    if let Ok(a) = ob.cast::<PyArray1<f64>>() {
        // element reads: no entry in the borrow registry (an array borrow costs more than the copy)
        let len = a.len();
        if len == out.len() {
            for (i, o) in out.iter_mut().enumerate() {
                *o = a
                    .get_owned([i])
                    .ok_or_else(|| config_err("controller return value", "an unreadable entry", "a readable array"))?;
            }
        }
        return Ok(len);
    }
    let v: Vec<f64> = ob.extract()?;
    if v.len() == out.len() {
        out.copy_from_slice(&v);
    }
    Ok(v.len())
}

impl Controller for PyCallableController {
    fn step(&mut self, k: u64, t: f64, meas: &Measurements, cmd: &mut Commands) -> marine_core::Result<()> {
        match self.call(k, t, meas, cmd) {
            Ok(()) => Ok(()),
            Err(e) => {
                let msg = e.to_string();
                if let Ok(mut slot) = self.err.lock() {
                    *slot = Some(e);
                }
                Err(MarineError::numerical("python controller", msg))
            }
        }
    }

    fn log_names(&self) -> &[String] {
        &self.names
    }

    fn log(&self, _out: &mut [f64]) {}
}

/// Validated set-points, time grid and sensors of one run (shared by `simulate` and `DpJob`).
/// No set-points: hold the origin. No GNSS/compass spec: the defaults (GNSS 1 Hz 0.5 m, compass
/// 10 Hz 0.1 deg), each at most 1/dt.
fn run_parts(
    setpoints: Option<&PyReadonlyArray2<'_, f64>>,
    dt: f64,
    control_dt: f64,
    duration: f64,
    decimate: Option<usize>,
    seed: Option<u64>,
    eta0: Option<PyReadonlyArray1<'_, f64>>,
    nu0: Option<PyReadonlyArray1<'_, f64>>,
    gnss: Option<PySensorSpec>,
    compass: Option<PySensorSpec>,
    velocity: Option<PySensorSpec>,
) -> PyResult<(Setpoints, SimConfig, SensorSuiteSpec)> {
    let setpoints = match setpoints {
        None => Setpoints::constant(Vector3::zeros()),
        Some(setpoints) => {
            let sp = setpoints.as_array();
            if setpoints.shape().len() != 2 || setpoints.shape()[1] != 4 {
                return Err(config_err(
                    "setpoints",
                    format!("shape {:?}", setpoints.shape()),
                    "shape (k, 4): t_start, north, east, psi",
                ));
            }
            let times: Vec<f64> = (0..sp.nrows()).map(|r| sp[[r, 0]]).collect();
            let values: Vec<Vector3<f64>> =
                (0..sp.nrows()).map(|r| Vector3::new(sp[[r, 1]], sp[[r, 2]], sp[[r, 3]])).collect();
            Setpoints::new(times, values).py()?
        }
    };
    let config = SimConfig {
        dt,
        control_dt,
        duration,
        decimate: decimate.unwrap_or(SimConfig::EVERY_STEP),
        seed: seed.unwrap_or(SimConfig::DEFAULT_SEED),
        eta0: match eta0 {
            Some(a) => svec("eta0", &a)?,
            None => Vector3::zeros(),
        },
        nu0: match nu0 {
            Some(a) => svec("nu0", &a)?,
            None => Vector3::zeros(),
        },
    };
    config.grid().py()?;
    // default sensors never sample faster than the plant step
    let sensors = SensorSuiteSpec {
        gnss: gnss.map_or_else(|| SensorSpec::white("gnss", 1.0_f64.min(1.0 / dt), &[0.5, 0.5]), |g| g.spec),
        compass: compass
            .map_or_else(|| SensorSpec::white("compass", 10.0_f64.min(1.0 / dt), &[0.1_f64.to_radians()]), |c| c.spec),
        velocity: velocity.map(|v| v.spec),
    };
    Ok((setpoints, config, sensors))
}

/// Plant steps up to which `simulate` runs with the GIL held (a Python controller: always).
const HOLD_GIL_STEPS: f64 = 64.0;

/// Runs a closed-loop DP simulation; returns (channel names, data (rows, channels)), columnar
/// (Fortran order: `data[:, j]`, channel `names[j]`, is contiguous). `channels` selects and orders the recorded channels (default
/// all); `tau_ext` (rows, 3) is an external body-frame load, on the plant grid (`duration/dt + 1`
/// rows) or at the times `tau_ext_t`, interpolated linearly and added to `tau_env`. `decimate`
/// None: every step (`SimConfig::EVERY_STEP`); `seed` None: 0 (`SimConfig::DEFAULT_SEED`).
#[pyfunction]
#[pyo3(signature = (vessel, thrusters, controller, environment = None, setpoints = None, dt = None, control_dt = None,
                    duration = None, decimate = None, seed = None, *, eta0 = None, nu0 = None, gnss = None, compass = None, velocity = None,
                    channels = None, tau_ext = None, tau_ext_t = None))]
fn simulate<'py>(
    py: Python<'py>,
    vessel: &PyVessel3,
    thrusters: &PyThrusters,
    controller: &Bound<'py, PyAny>,
    environment: Option<&PyEnvironment>,
    #[pyo3(from_py_with = arg::setpoints)] setpoints: Option<PyReadonlyArray2<'py, f64>>,
    #[pyo3(from_py_with = arg::dt)] dt: Option<f64>,
    #[pyo3(from_py_with = arg::control_dt)] control_dt: Option<f64>,
    #[pyo3(from_py_with = arg::duration)] duration: Option<f64>,
    #[pyo3(from_py_with = arg::decimate)] decimate: Option<usize>,
    #[pyo3(from_py_with = arg::seed)] seed: Option<u64>,
    #[pyo3(from_py_with = arg::eta0)] eta0: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = arg::nu0)] nu0: Option<PyReadonlyArray1<'py, f64>>,
    gnss: Option<PySensorSpec>,
    compass: Option<PySensorSpec>,
    velocity: Option<PySensorSpec>,
    #[pyo3(from_py_with = arg::channels)] channels: Option<Vec<String>>,
    #[pyo3(from_py_with = arg::tau_ext)] tau_ext: Option<PyReadonlyArray2<'py, f64>>,
    #[pyo3(from_py_with = arg::tau_ext_t)] tau_ext_t: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyArray2<f64>>)> {
    // required, but positional-or-keyword (the Python wrapper passes them by position: a keyword
    // costs pyo3 a name match), so they follow the optional environment and set-points
    let required = |name: &str, v: Option<f64>| v.ok_or_else(|| config_err(name, "None", "a number (required)"));
    let (dt, control_dt, duration) =
        (required("dt", dt)?, required("control_dt", control_dt)?, required("duration", duration)?);
    let (setpoints, config, sensors) =
        run_parts(setpoints.as_ref(), dt, control_dt, duration, decimate, seed, eta0, nu0, gnss, compass, velocity)?;
    let spec = match environment {
        Some(e) => e.spec_for(&vessel.inner)?,
        None => BasicEnvironmentSpec::default(),
    };
    let basic = BasicEnvironment::new(spec, dt, config.seed, 10).py()?;
    let env: Box<dyn Environment> = match (tau_ext, tau_ext_t) {
        (None, None) => Box::new(basic),
        (None, Some(_)) => return Err(config_err("tau_ext_t", "an array", "None unless tau_ext is given")),
        (Some(tau), times) => {
            let (n_steps, _) = config.grid().py()?;
            let shape = tau.shape();
            if shape[1] != 3 {
                return Err(config_err(
                    "tau_ext",
                    format!("shape {shape:?}"),
                    "shape (rows, 3): body-frame X (N), Y (N), N (N m)",
                ));
            }
            let rows = marine_core::caps::at_most("tau_ext", shape[0], marine_core::caps::MAX_ELEMENTS / 3).py()?;
            let a = tau.as_array();
            let values: Vec<Vector3<f64>> = (0..rows).map(|r| Vector3::new(a[[r, 0]], a[[r, 1]], a[[r, 2]])).collect();
            let load = match times {
                None => ExternalLoad::on_grid(values, dt, n_steps).py()?,
                Some(t) => ExternalLoad::with_times(t.as_array().to_vec(), values, duration).py()?,
            };
            Box::new(WithExternalLoad::new(Box::new(basic), load))
        }
    };
    let bank = thrusters.inner.clone();
    let err_slot = Arc::new(Mutex::new(None));
    let mut py_ctrl = false;
    let ctrl: Box<dyn Controller> = if let Some(spec) = system_of(controller, control_dt, bank.len())? {
        Box::new(DpSystem::build(&spec, &vessel.inner, bank.specs()).py()?)
    } else if controller.is_callable() {
        py_ctrl = true;
        Box::new(PyCallableController {
            func: controller.clone().unbind(),
            n: bank.len(),
            err: err_slot.clone(),
            names: Vec::new(),
            views: None,
        })
    } else {
        return Err(config_err(
            "controller",
            "a non-callable object",
            "a marine.dp.Pid, a marine.dp.DpLoop or a callable f(meas) -> (thrust, alpha)",
        ));
    };
    // a short run (at most `HOLD_GIL_STEPS` plant steps, microseconds) keeps the GIL: releasing
    // and retaking it costs more than the run (the fixed cost of a one-step call)
    let hold_gil = py_ctrl || duration <= HOLD_GIL_STEPS * dt;
    let sim = Simulation::new(vessel.inner.clone(), bank, sensors, env, ctrl, setpoints, config);
    let fail = |e: MarineError| match err_slot.lock().ok().and_then(|mut s| s.take()) {
        Some(pe) => pe,
        None => crate::errors::to_py_err(e),
    };
    // a Python controller runs with the GIL held throughout (it takes it at every control sample:
    // releasing it in between cost more than the rest of the hook); otherwise the run releases it
    if let Some(channels) = channels {
        let rec = if hold_gil {
            sim.run_columns(Some(&channels))
        } else {
            crate::parallel::detach_run(py, duration / dt, move || sim.run_columns(Some(&channels)))?
        }
        .map_err(fail)?;
        let cols = rec.names.len();
        return Ok((PyTuple::new(py, rec.names)?, columns_to_py2(py, rec.rows, cols, rec.data)?));
    }
    let names = channel_names_tuple(py, &sim)?;
    let (data, rows) = if hold_gil {
        sim.run_all_columns()
    } else {
        crate::parallel::detach_run(py, duration / dt, move || sim.run_all_columns())?
    }
    .map_err(fail)?;
    let cols = names.len();
    Ok((names, columns_to_py2(py, rows, cols, data)?))
}

/// The channel names of the last `simulate` call with all channels: what they were made of
/// (`Simulation::channel_name_parts`: thruster names, environment and controller log names; the
/// base channels are fixed) and the Python tuple handed out (immutable, so shared between results).
struct NamesCache {
    thrusters: Vec<String>,
    env: Vec<String>,
    ctrl: Vec<String>,
    tuple: Py<PyTuple>,
}
static CHANNEL_NAMES: Mutex<Option<NamesCache>> = Mutex::new(None);

/// `sim`'s channel names as a tuple of str: the tuple of the previous call when the names are the
/// same (the few strings they are made of compared, without allocating: a repeated run of one
/// configuration builds no strings), else a new one (then kept for the next call).
fn channel_names_tuple<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyTuple>> {
    let mut cache =
        CHANNEL_NAMES.lock().map_err(|_| config_err("simulate", "a poisoned lock", "an unpoisoned lock"))?;
    let (specs, env, ctrl) = sim.channel_name_parts();
    if let Some(c) = cache.as_ref() {
        let same = c.thrusters.len() == specs.len()
            && c.thrusters.iter().zip(specs).all(|(a, s)| *a == s.name)
            && c.env.as_slice() == env
            && c.ctrl.as_slice() == ctrl;
        if same {
            return Ok(c.tuple.bind(py).clone());
        }
    }
    let names = sim.channel_names();
    let tuple = PyTuple::new(py, &names)?;
    *cache = Some(NamesCache {
        thrusters: specs.iter().map(|s| s.name.clone()).collect(),
        env: env.to_vec(),
        ctrl: ctrl.to_vec(),
        tuple: tuple.clone().unbind(),
    });
    Ok(tuple)
}

/// One run of a DP batch with the built-in PID (a `Pid`) or any DP system (a `DpLoop`, its
/// spec built for this run's vessel and thrusters): the arguments of `simulate` plus the metric
/// window start `t0` (s; None: 0, the whole run, `DpJob::WHOLE_RUN`) and whether to keep the
/// trajectory (`record`; None: no). `decimate` and `seed` None as in `simulate`.
#[pyclass(module = "marine._core.sim", name = "DpJob", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyDpJob {
    job: DpJob,
}

#[pymethods]
impl PyDpJob {
    #[new]
    #[pyo3(signature = (vessel, thrusters, controller, environment, setpoints, *, dt, control_dt, duration,
                        decimate = None, seed = None, eta0 = None, nu0 = None, gnss = None, compass = None,
                        velocity = None, t0 = None, record = None))]
    fn new(
        vessel: &PyVessel3,
        thrusters: &PyThrusters,
        controller: &Bound<'_, PyAny>,
        environment: &PyEnvironment,
        #[pyo3(from_py_with = arg::setpoints)] setpoints: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::dt)] dt: f64,
        #[pyo3(from_py_with = arg::control_dt)] control_dt: f64,
        #[pyo3(from_py_with = arg::duration)] duration: f64,
        #[pyo3(from_py_with = arg::decimate)] decimate: Option<usize>,
        #[pyo3(from_py_with = arg::seed)] seed: Option<u64>,
        #[pyo3(from_py_with = arg::eta0)] eta0: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::nu0)] nu0: Option<PyReadonlyArray1<'_, f64>>,
        gnss: Option<PySensorSpec>,
        compass: Option<PySensorSpec>,
        velocity: Option<PySensorSpec>,
        #[pyo3(from_py_with = arg::t0)] t0: Option<f64>,
        record: Option<bool>,
    ) -> PyResult<Self> {
        let t0 = t0.unwrap_or(DpJob::WHOLE_RUN);
        let record = record.unwrap_or(false);
        let (setpoints, config, sensors) =
            run_parts(Some(&setpoints), dt, control_dt, duration, decimate, seed, eta0, nu0, gnss, compass, velocity)?;
        if !(t0.is_finite() && t0 >= 0.0 && t0 < duration) {
            return Err(config_err("t0", t0, &format!("a window start in [0, duration = {duration}) s")));
        }
        let system = system_of(controller, control_dt, thrusters.inner.len())?.ok_or_else(|| {
            config_err(
                "controller",
                "an object that is neither a Pid nor a DpLoop",
                "a marine.dp.Pid or a marine.dp.DpLoop",
            )
        })?;
        let job = DpJob {
            vessel: vessel.inner.clone(),
            thrusters: thrusters.inner.clone(),
            sensors,
            environment: environment.spec_for(&vessel.inner)?,
            system,
            setpoints,
            config,
            t0,
            record,
        };
        Ok(Self { job })
    }
}

crate::convert::f64_record! {
    /// Metrics of one DP job over ``t >= t0`` (``marine_core::batch::DpRunMetrics``, names
    /// ``DP_METRIC_NAMES``): ``ise_north``, ``ise_east`` (m^2), ``ise_psi`` (rad^2), ``rms_north``,
    /// ``rms_east``, ``max_excursion`` (m), ``rms_psi``, ``max_heading_error`` (rad), ``rms_thrust``
    /// (N), ``max_thrust_ratio`` (-).
    PyDpRunMetrics = "DpRunMetrics" in "marine._core.sim" from marine_core::batch::DpRunMetrics {
        ise_north, ise_east, ise_psi, rms_north, rms_east, rms_psi, max_excursion, max_heading_error,
        rms_thrust, max_thrust_ratio,
    }
}

/// One DP job's answer: its ``metrics`` and, for a ``record = True`` job, the trajectory's channel
/// ``names`` and ``data`` (rows x channels); both None otherwise.
#[pyclass(name = "DpJobRun", module = "marine._core.sim", frozen, get_all)]
struct PyDpJobRun {
    metrics: Py<PyDpRunMetrics>,
    names: Option<Vec<String>>,
    data: Option<Py<PyArray2<f64>>>,
}

/// Runs DP jobs on `threads` threads with the GIL released; one `DpJobRun` per job, in order.
#[pyfunction]
fn simulate_dp_batch<'py>(
    py: Python<'py>,
    jobs: Vec<PyDpJob>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
) -> PyResult<Vec<PyDpJobRun>> {
    let jobs: Vec<DpJob> = jobs.into_iter().map(|j| j.job).collect();
    let outs = crate::parallel::detach_interruptible(py, move || run_dp_batch(&jobs, threads))?.py()?;
    outs.into_iter()
        .map(|o| {
            let (names, data) = match o.trajectory {
                Some(t) => {
                    let cols = t.names.len();
                    (Some(t.names), Some(rows_to_py2(py, t.rows, cols, t.data)?.unbind()))
                }
                None => (None, None),
            };
            Ok(PyDpJobRun { metrics: Py::new(py, PyDpRunMetrics::from(&o.metrics))?, names, data })
        })
        .collect()
}

/// ISE = 1/(t_f - t_0) int e^2 dt (trapezoidal; thesis Ch. 5).
#[pyfunction]
fn ise(
    #[pyo3(from_py_with = arg::t)] t: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::e)] e: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    crate::convert::finite(metrics::ise(&vec_finite("t", &t)?, &vec_finite("e", &e)?))
}

/// Root mean square.
#[pyfunction]
fn rms(#[pyo3(from_py_with = arg::x)] x: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
    crate::convert::finite(metrics::rms(&vec_finite("x", &x)?))
}

/// 100 (1 - rms(controlled)/rms(uncontrolled)) in percent (RR, RSR eq 3.86).
#[pyfunction]
fn roll_reduction(
    #[pyo3(from_py_with = arg::controlled)] controlled: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::uncontrolled)] uncontrolled: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    crate::convert::finite(metrics::roll_reduction(
        &vec_finite("controlled", &controlled)?,
        &vec_finite("uncontrolled", &uncontrolled)?,
    ))
}

/// max_k of the horizontal distance to the reference, m.
#[pyfunction]
fn max_excursion(
    #[pyo3(from_py_with = arg::north)] north: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::east)] east: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::north_ref)] north_ref: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::east_ref)] east_ref: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    metrics::max_excursion(
        &vec_finite("north", &north)?,
        &vec_finite("east", &east)?,
        &vec_finite("north_ref", &north_ref)?,
        &vec_finite("east_ref", &east_ref)?,
    )
    .py()
}

crate::convert::register! {
    PyEnvironment, PySensorSpec, PyDpJob, fn simulate, fn simulate_dp_batch, PyDpRunMetrics, PyDpJobRun,
    "DP_METRIC_NAMES" = DP_METRIC_NAMES.to_vec(), fn ise, fn rms, fn roll_reduction, fn max_excursion
}
