//! Bindings of `marine_core::{sim, sensor, metrics}`: the closed-loop engine (`simulate`), the
//! built-in PID controller and environment, sensor specs, a Python-callable controller adapter
//! and the metrics.

use std::sync::{Arc, Mutex};

use marine_core::batch::{DP_METRIC_NAMES, DpJob, run_dp_batch};
use marine_core::control::PidGains;
use marine_core::dpsystem::{DpSystem, DpSystemSpec, EstimatorSpec, LowPass, PidGainSpec};
use marine_core::error::MarineError;
use marine_core::metrics;
use marine_core::sensor::SensorSpec;
use marine_core::sim::{
    BasicEnvironment, BasicEnvironmentSpec, Commands, Controller, Measurements, SensorSuiteSpec, Setpoints, SimConfig,
    Simulation, WfDof, WindLoad,
};
use marine_core::vessel::catalogue::SUPPLY_WIND_HULL;
use marine_core::wind::{Blendermann, ShipType, WindModel, flow_direction_from_met};
use nalgebra::Vector3;
use numpy::{PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{rows_to_py2, svec, to_py1, vec_finite};
use crate::errors::{IntoPyResult, config_err};
use crate::vessel::{PyThrusters, PyVessel3};

fn vec3(name: &str, v: Option<Vec<f64>>, default: f64) -> PyResult<Vector3<f64>> {
    match v {
        None => Ok(Vector3::repeat(default)),
        Some(v) if v.len() == 3 => Ok(Vector3::new(v[0], v[1], v[2])),
        Some(v) => Err(config_err(name, format!("length {}", v.len()), "length 3 (surge/north, sway/east, yaw)")),
    }
}

/// Built-in body-frame PID station-keeping controller with pseudo-inverse allocation.
#[pyclass(module = "marine._core", name = "PidController", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyPid {
    gains: PidGains,
    integral_limit: Vector3<f64>,
    estimator: EstimatorSpec,
}

/// `"state"` (true LF state) or `"measured"` (low-pass of time constant `filter_time_constant`).
fn feedback_spec(name: &str, filter_time_constant: f64) -> PyResult<EstimatorSpec> {
    match name {
        "state" => Ok(EstimatorSpec::State),
        "measured" => Ok(EstimatorSpec::LowPass { time_constant: filter_time_constant }),
        other => Err(config_err("controller.feedback", other, "'state' or 'measured'")),
    }
}

impl PyPid {
    /// The built-in station keeping of these gains sampled at `control_dt` (s).
    fn system(&self, control_dt: f64) -> DpSystemSpec {
        DpSystemSpec::station_keeping(
            PidGainSpec::Gains(self.gains),
            self.integral_limit,
            self.estimator.clone(),
            control_dt,
        )
    }
}

#[pymethods]
impl PyPid {
    /// Gains per DOF (surge, sway, yaw): kp (N/m, N m/rad), ki, kd; integral_limit (N, N m);
    /// feedback "state" (true LF state) or "measured" (low-passed measurements).
    #[new]
    #[pyo3(signature = (kp, ki, kd, integral_limit = None, feedback = "state", filter_time_constant = 10.0))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::kp)] kp: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::ki)] ki: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::kd)] kd: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::integral_limit)] integral_limit: Option<Vec<f64>>,
        feedback: &str,
        #[pyo3(from_py_with = crate::convert::arg::filter_time_constant)] filter_time_constant: f64,
    ) -> PyResult<Self> {
        let estimator = feedback_spec(feedback, filter_time_constant)?;
        let gains = PidGains::diagonal(
            &vec3("controller.kp", Some(kp), 0.0)?,
            &vec3("controller.kd", Some(kd), 0.0)?,
            &vec3("controller.ki", Some(ki), 0.0)?,
        );
        let integral_limit = vec3("controller.integral_limit", integral_limit, f64::INFINITY)?;
        gains.check_body(&integral_limit).py()?;
        LowPass::new(filter_time_constant, 1.0).py()?;
        Ok(Self { gains, integral_limit, estimator })
    }

    /// Gains by pole placement per DOF (natural frequency omega_n rad/s, damping zeta).
    #[staticmethod]
    #[pyo3(signature = (vessel, omega_n, zeta = 0.9, feedback = "state", filter_time_constant = 10.0))]
    fn from_bandwidth(
        vessel: &PyVessel3,
        #[pyo3(from_py_with = crate::convert::arg::omega_n)] omega_n: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
        feedback: &str,
        #[pyo3(from_py_with = crate::convert::arg::filter_time_constant)] filter_time_constant: f64,
    ) -> PyResult<Self> {
        let w = vec3("controller.omega_n", Some(omega_n), 0.0)?;
        for i in 0..3 {
            if !(w[i].is_finite() && w[i] > 0.0) {
                return Err(config_err(&format!("controller.omega_n[{i}]"), w[i], "a frequency > 0 rad/s"));
            }
        }
        if !(zeta.is_finite() && zeta > 0.0) {
            return Err(config_err("controller.zeta", zeta, "a damping ratio > 0"));
        }
        let estimator = feedback_spec(feedback, filter_time_constant)?;
        let gains = PidGains::from_bandwidth(vessel.inner.M(), &vessel.inner.linearised_damping(), &w, zeta);
        let integral_limit = Vector3::repeat(f64::INFINITY);
        gains.check_body(&integral_limit).py()?;
        LowPass::new(filter_time_constant, 1.0).py()?;
        Ok(Self { gains, integral_limit, estimator })
    }

    /// Proportional gains.
    #[getter]
    fn kp(&self) -> Vec<f64> {
        self.gains.kp.diagonal().as_slice().to_vec()
    }

    /// Integral gains.
    #[getter]
    fn ki(&self) -> Vec<f64> {
        self.gains.ki.diagonal().as_slice().to_vec()
    }

    /// Derivative gains.
    #[getter]
    fn kd(&self) -> Vec<f64> {
        self.gains.kd.diagonal().as_slice().to_vec()
    }
}

/// Built-in environment: constant current, eq (4.3) bias, eq (4.4) WF motion.
#[pyclass(module = "marine._core", name = "BasicEnvironment", frozen, from_py_object)]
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
    /// wf_lambda (-), wf_sigma (m, m, rad).
    #[new]
    #[pyo3(signature = (current_speed = 0.0, current_direction = 0.0, bias_mean = None, bias_noise = None,
                        bias_time_constant = None, wf_w0 = None, wf_lambda = None, wf_sigma = None,
                        wind_speed = 0.0, wind_direction_from = 0.0, wind_ship_type = "offshore_supply_vessel",
                        wind_areas = None))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::current_speed)] current_speed: f64,
        #[pyo3(from_py_with = crate::convert::arg::current_direction)] current_direction: f64,
        #[pyo3(from_py_with = crate::convert::arg::bias_mean)] bias_mean: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::bias_noise)] bias_noise: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::bias_time_constant)] bias_time_constant: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::wf_w0)] wf_w0: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::wf_lambda)] wf_lambda: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::wf_sigma)] wf_sigma: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::wind_speed)] wind_speed: f64,
        #[pyo3(from_py_with = crate::convert::arg::wind_direction_from)] wind_direction_from: f64,
        wind_ship_type: &str,
        #[pyo3(from_py_with = crate::convert::arg::wind_areas)] wind_areas: Option<Vec<f64>>,
    ) -> PyResult<Self> {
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
        let w0 = vec3("wf.w0", wf_w0, 0.8)?;
        let lam = vec3("wf.lambda", wf_lambda, 0.1)?;
        let sig = vec3("wf.sigma", wf_sigma, 0.0)?;
        let spec = BasicEnvironmentSpec {
            current_speed,
            current_direction,
            bias_mean: vec3("bias.mean", bias_mean, 0.0)?,
            bias_noise: vec3("bias.noise", bias_noise, 0.0)?,
            bias_time_constant: vec3("bias.time_constant", bias_time_constant, f64::INFINITY)?,
            wf: [0, 1, 2].map(|i| WfDof { w0: w0[i], lambda: lam[i], sigma: sig[i] }),
            wind,
        };
        // validate now (step 1 s, any seed)
        BasicEnvironment::new(spec.clone(), 1.0, 0, 0).py()?;
        Ok(Self { spec, hull_wind })
    }
}

/// A sensor: rate (Hz), white noise std, bias, random walk per channel, dropout windows.
#[pyclass(module = "marine._core", name = "SensorSpec", frozen, from_py_object)]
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
        #[pyo3(from_py_with = crate::convert::arg::rate_hz)] rate_hz: f64,
        #[pyo3(from_py_with = crate::convert::arg::noise_std)] noise_std: Vec<f64>,
        #[pyo3(from_py_with = crate::convert::arg::bias)] bias: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::random_walk)] random_walk: Option<Vec<f64>>,
        #[pyo3(from_py_with = crate::convert::arg::dropouts)] dropouts: Option<Vec<(f64, f64)>>,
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
/// (re-acquires the GIL; slower than a Rust controller).
struct PyCallableController {
    func: Py<PyAny>,
    n: usize,
    err: Arc<Mutex<Option<PyErr>>>,
    names: Vec<String>,
}

impl PyCallableController {
    fn call(&self, k: u64, t: f64, meas: &Measurements, cmd: &mut Commands) -> PyResult<()> {
        Python::attach(|py| {
            let d = PyDict::new(py);
            d.set_item("k", k)?;
            d.set_item("t", t)?;
            d.set_item("eta_m", to_py1(py, meas.eta_m.as_slice().to_vec())?)?;
            d.set_item("eta_new", meas.eta_new.to_vec())?;
            d.set_item("nu_m", to_py1(py, meas.nu_m.as_slice().to_vec())?)?;
            d.set_item("nu_new", meas.nu_new.to_vec())?;
            d.set_item("eta", to_py1(py, meas.eta.as_slice().to_vec())?)?;
            d.set_item("nu", to_py1(py, meas.nu.as_slice().to_vec())?)?;
            d.set_item("eta_ref", to_py1(py, meas.eta_ref.as_slice().to_vec())?)?;
            d.set_item("thrust", to_py1(py, meas.thrust.clone())?)?;
            d.set_item("alpha", to_py1(py, meas.alpha.clone())?)?;
            let out = self.func.bind(py).call1((d,))?;
            let (f, a): (Vec<f64>, Vec<f64>) = out.extract().map_err(|_| {
                config_err(
                    "controller return value",
                    "an object that is not (thrust, alpha)",
                    "a tuple of two sequences of floats",
                )
            })?;
            if f.len() != self.n || a.len() != self.n {
                return Err(config_err(
                    "controller return value",
                    format!("lengths {} and {}", f.len(), a.len()),
                    &format!("{} thrusts and {} angles", self.n, self.n),
                ));
            }
            cmd.thrust.copy_from_slice(&f);
            cmd.alpha.copy_from_slice(&a);
            Ok(())
        })
    }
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
#[allow(clippy::too_many_arguments)]
fn run_parts(
    setpoints: &PyReadonlyArray2<'_, f64>,
    dt: f64,
    control_dt: f64,
    duration: f64,
    decimate: usize,
    seed: u64,
    eta0: Option<PyReadonlyArray1<'_, f64>>,
    nu0: Option<PyReadonlyArray1<'_, f64>>,
    gnss: Option<PySensorSpec>,
    compass: Option<PySensorSpec>,
    velocity: Option<PySensorSpec>,
) -> PyResult<(Setpoints, SimConfig, SensorSuiteSpec)> {
    let sp = setpoints.as_array();
    if setpoints.shape().len() != 2 || setpoints.shape()[1] != 4 {
        return Err(config_err(
            "setpoints",
            format!("shape {:?}", setpoints.shape()),
            "shape (k, 4): t_start, north, east, psi",
        ));
    }
    let times: Vec<f64> = (0..sp.nrows()).map(|r| sp[[r, 0]]).collect();
    let values: Vec<Vector3<f64>> = (0..sp.nrows()).map(|r| Vector3::new(sp[[r, 1]], sp[[r, 2]], sp[[r, 3]])).collect();
    let setpoints = Setpoints::new(times, values).py()?;
    let config = SimConfig {
        dt,
        control_dt,
        duration,
        decimate,
        seed,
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
    let mut sensors = SensorSuiteSpec::default();
    if let Some(g) = gnss {
        sensors.gnss = g.spec;
    }
    if let Some(c) = compass {
        sensors.compass = c.spec;
    }
    sensors.velocity = velocity.map(|v| v.spec);
    Ok((setpoints, config, sensors))
}

/// Runs a closed-loop DP simulation; returns (channel names, data (rows, channels)).
#[pyfunction]
#[pyo3(signature = (vessel, thrusters, controller, environment, setpoints, *, dt, control_dt, duration,
                    decimate = 1, seed = 0, eta0 = None, nu0 = None, gnss = None, compass = None, velocity = None))]
fn simulate<'py>(
    py: Python<'py>,
    vessel: &PyVessel3,
    thrusters: &PyThrusters,
    controller: &Bound<'py, PyAny>,
    environment: &PyEnvironment,
    #[pyo3(from_py_with = crate::convert::arg::setpoints)] setpoints: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::dt)] dt: f64,
    #[pyo3(from_py_with = crate::convert::arg::control_dt)] control_dt: f64,
    #[pyo3(from_py_with = crate::convert::arg::duration)] duration: f64,
    #[pyo3(from_py_with = crate::convert::arg::decimate)] decimate: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
    #[pyo3(from_py_with = crate::convert::arg::eta0)] eta0: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = crate::convert::arg::nu0)] nu0: Option<PyReadonlyArray1<'py, f64>>,
    gnss: Option<PySensorSpec>,
    compass: Option<PySensorSpec>,
    velocity: Option<PySensorSpec>,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let (setpoints, config, sensors) =
        run_parts(&setpoints, dt, control_dt, duration, decimate, seed, eta0, nu0, gnss, compass, velocity)?;
    let env = BasicEnvironment::new(environment.spec_for(&vessel.inner)?, dt, seed, 10).py()?;
    let bank = thrusters.inner.clone();
    let err_slot = Arc::new(Mutex::new(None));
    let ctrl: Box<dyn Controller> = if let Ok(pid) = controller.cast::<PyPid>() {
        Box::new(DpSystem::build(&pid.get().system(control_dt), &vessel.inner, bank.specs()).py()?)
    } else if controller.is_callable() {
        Box::new(PyCallableController {
            func: controller.clone().unbind(),
            n: bank.len(),
            err: err_slot.clone(),
            names: Vec::new(),
        })
    } else {
        return Err(config_err(
            "controller",
            "a non-callable object",
            "a PidController or a callable f(meas) -> (thrust, alpha)",
        ));
    };
    let sim = Simulation::new(vessel.inner.clone(), bank, sensors, Box::new(env), ctrl, setpoints, config);
    let result = py.detach(move || sim.run());
    let traj = match result {
        Ok(t) => t,
        Err(e) => {
            if let Some(pe) = err_slot.lock().ok().and_then(|mut s| s.take()) {
                return Err(pe);
            }
            return Err(crate::errors::to_py_err(e));
        }
    };
    let cols = traj.names.len();
    Ok((traj.names, rows_to_py2(py, traj.rows, cols, traj.data)?))
}

/// One run of a DP batch with the built-in PID: the arguments of `simulate` plus the metric
/// window start `t0` (s) and whether to keep the trajectory (`record`).
#[pyclass(module = "marine._core", name = "DpJob", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyDpJob {
    job: DpJob,
}

#[pymethods]
impl PyDpJob {
    #[new]
    #[pyo3(signature = (vessel, thrusters, controller, environment, setpoints, *, dt, control_dt, duration,
                        decimate = 1, seed = 0, eta0 = None, nu0 = None, gnss = None, compass = None,
                        velocity = None, t0 = 0.0, record = false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        vessel: &PyVessel3,
        thrusters: &PyThrusters,
        controller: &PyPid,
        environment: &PyEnvironment,
        #[pyo3(from_py_with = crate::convert::arg::setpoints)] setpoints: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::dt)] dt: f64,
        #[pyo3(from_py_with = crate::convert::arg::control_dt)] control_dt: f64,
        #[pyo3(from_py_with = crate::convert::arg::duration)] duration: f64,
        #[pyo3(from_py_with = crate::convert::arg::decimate)] decimate: usize,
        #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
        #[pyo3(from_py_with = crate::convert::arg::eta0)] eta0: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = crate::convert::arg::nu0)] nu0: Option<PyReadonlyArray1<'_, f64>>,
        gnss: Option<PySensorSpec>,
        compass: Option<PySensorSpec>,
        velocity: Option<PySensorSpec>,
        #[pyo3(from_py_with = crate::convert::arg::t0)] t0: f64,
        record: bool,
    ) -> PyResult<Self> {
        let (setpoints, config, sensors) =
            run_parts(&setpoints, dt, control_dt, duration, decimate, seed, eta0, nu0, gnss, compass, velocity)?;
        if !(t0.is_finite() && t0 >= 0.0 && t0 < duration) {
            return Err(config_err("t0", t0, &format!("a window start in [0, duration = {duration}) s")));
        }
        let job = DpJob {
            vessel: vessel.inner.clone(),
            thrusters: thrusters.inner.clone(),
            sensors,
            environment: environment.spec_for(&vessel.inner)?,
            system: controller.system(control_dt),
            setpoints,
            config,
            t0,
            record,
        };
        Ok(Self { job })
    }
}

/// Runs DP jobs on `threads` threads with the GIL released; one dict per job (in order) with the
/// metrics of `DP_METRIC_NAMES` and, for `record = True` jobs, `names` and `data` (rows, channels).
#[pyfunction]
fn simulate_dp_batch<'py>(
    py: Python<'py>,
    jobs: Vec<PyDpJob>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let jobs: Vec<DpJob> = jobs.into_iter().map(|j| j.job).collect();
    let outs = py.detach(move || run_dp_batch(&jobs, threads)).py()?;
    let mut res = Vec::with_capacity(outs.len());
    for o in outs {
        let d = PyDict::new(py);
        for (k, v) in DP_METRIC_NAMES.iter().zip(o.metrics.to_array()) {
            d.set_item(*k, v)?;
        }
        if let Some(t) = o.trajectory {
            let cols = t.names.len();
            d.set_item("names", t.names)?;
            d.set_item("data", rows_to_py2(py, t.rows, cols, t.data)?)?;
        }
        res.push(d);
    }
    Ok(res)
}

/// ISE = 1/(t_f - t_0) int e^2 dt (trapezoidal; thesis Ch. 5).
#[pyfunction]
fn ise(
    #[pyo3(from_py_with = crate::convert::arg::t)] t: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::e)] e: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    crate::convert::finite(metrics::ise(&vec_finite("t", &t)?, &vec_finite("e", &e)?))
}

/// Root mean square.
#[pyfunction]
fn rms(#[pyo3(from_py_with = crate::convert::arg::x)] x: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
    crate::convert::finite(metrics::rms(&vec_finite("x", &x)?))
}

/// 100 (1 - rms(controlled)/rms(uncontrolled)) in percent (RR, RSR eq 3.86).
#[pyfunction]
fn roll_reduction(
    #[pyo3(from_py_with = crate::convert::arg::controlled)] controlled: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::uncontrolled)] uncontrolled: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    crate::convert::finite(metrics::roll_reduction(
        &vec_finite("controlled", &controlled)?,
        &vec_finite("uncontrolled", &uncontrolled)?,
    ))
}

/// max_k of the horizontal distance to the reference, m.
#[pyfunction]
fn max_excursion(
    #[pyo3(from_py_with = crate::convert::arg::north)] north: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::east)] east: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::north_ref)] north_ref: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::east_ref)] east_ref: PyReadonlyArray1<'_, f64>,
) -> PyResult<f64> {
    metrics::max_excursion(
        &vec_finite("north", &north)?,
        &vec_finite("east", &east)?,
        &vec_finite("north_ref", &north_ref)?,
        &vec_finite("east_ref", &east_ref)?,
    )
    .py()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPid>()?;
    m.add_class::<PyEnvironment>()?;
    m.add_class::<PySensorSpec>()?;
    m.add_class::<PyDpJob>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_dp_batch, m)?)?;
    m.add("DP_METRIC_NAMES", DP_METRIC_NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(ise, m)?)?;
    m.add_function(wrap_pyfunction!(rms, m)?)?;
    m.add_function(wrap_pyfunction!(roll_reduction, m)?)?;
    m.add_function(wrap_pyfunction!(max_excursion, m)?)?;
    Ok(())
}
