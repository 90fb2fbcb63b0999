//! Bindings of `marine_core::studies::fdi_campaign` (in `marine._core.studies`): the closed-loop
//! thruster-fault campaign (design, the campaign, one run, the spec check and defaults).

use marine_core::fdi::{self};
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::to_py1_nan;
use crate::errors::{IntoPyResult, config_err};

use crate::fdi::cusum_from;
use marine_core::studies::fdi_campaign::{self as camp, CampaignLaw, CampaignSpec, EkfTuning, FaultCase, SeaState};

/// Keys accepted by the campaign spec dict (all optional; defaults of `CampaignSpec::default`).
const CAMPAIGN_KEYS: [&str; 25] = [
    "duration",
    "dt",
    "control_dt",
    "t_arm",
    "t_fault_min",
    "t_fault_max",
    "thrusters",
    "stall_fractions",
    "n_seeds",
    "n_fault_free",
    "master_seed",
    "false_alarms_per_hour",
    "change_sigmas",
    "parity_pole",
    "window",
    "confirm",
    "law",
    "n_calibration",
    "velocity_noise",
    "k_p",
    "pid_w_n",
    "track_time",
    "leu_reading",
    "sea",
    "ekf",
];

/// Keys of the spec's `sea` table (`SeaState`): scalars, then triples.
const SEA_KEYS: ([&str; 5], [&str; 3]) = (
    ["w0", "wf_damping", "bias_time_constant", "current_speed", "current_direction"],
    ["wf_std", "bias_mean", "bias_std"],
);

/// Keys of the spec's `ekf` table (`EkfTuning`): scalars, then triples.
const EKF_KEYS: ([&str; 4], [&str; 3]) =
    (["wf_damping", "r_pos", "r_heading", "p0_pose"], ["q_b", "q_nu", "p0_bias_std"]);

/// Fills the scalars and triples of a sub-table `campaign.<name>` (unknown keys are errors).
fn table<const S: usize, const T: usize>(
    d: &Bound<'_, PyDict>,
    name: &str,
    keys: ([&str; S], [&str; T]),
    scalars: [&mut f64; S],
    triples: [&mut [f64; 3]; T],
) -> PyResult<()> {
    let Some(v) = d.get_item(name)? else { return Ok(()) };
    let t = v.cast::<PyDict>().map_err(|_| config_err(&format!("campaign.{name}"), &v, "a table (dict)"))?;
    for k in t.keys() {
        let ks: String = k.extract()?;
        if !keys.0.contains(&ks.as_str()) && !keys.1.contains(&ks.as_str()) {
            let all: Vec<&str> = keys.0.iter().chain(&keys.1).copied().collect();
            return Err(config_err(&format!("campaign.{name}.{ks}"), "unknown key", &format!("one of {all:?}")));
        }
    }
    for (k, x) in keys.0.iter().zip(scalars) {
        if let Some(v) = t.get_item(k)? {
            *x = v.extract().map_err(|_| config_err(&format!("campaign.{name}.{k}"), &v, "a float"))?;
        }
    }
    for (k, x) in keys.1.iter().zip(triples) {
        if let Some(v) = t.get_item(k)? {
            *x = v.extract().map_err(|_| config_err(&format!("campaign.{name}.{k}"), &v, "a list of 3 floats"))?;
        }
    }
    Ok(())
}

fn sea_table(d: &Bound<'_, PyDict>, s: &mut SeaState) -> PyResult<()> {
    let SeaState { w0, wf_damping, wf_std, bias_mean, bias_std, bias_time_constant, current_speed, current_direction } =
        s;
    table(
        d,
        "sea",
        SEA_KEYS,
        [w0, wf_damping, bias_time_constant, current_speed, current_direction],
        [wf_std, bias_mean, bias_std],
    )
}

fn ekf_table(d: &Bound<'_, PyDict>, e: &mut EkfTuning) -> PyResult<()> {
    let EkfTuning { wf_damping, q_b, q_nu, r_pos, r_heading, p0_pose, p0_bias_std } = e;
    table(d, "ekf", EKF_KEYS, [wf_damping, r_pos, r_heading, p0_pose], [q_b, q_nu, p0_bias_std])
}

fn sea_dict<'py>(py: Python<'py>, s: &SeaState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let [a, b, c, e, f] = SEA_KEYS.0;
    for (k, v) in
        [(a, s.w0), (b, s.wf_damping), (c, s.bias_time_constant), (e, s.current_speed), (f, s.current_direction)]
    {
        d.set_item(k, v)?;
    }
    for (k, v) in SEA_KEYS.1.iter().zip([s.wf_std, s.bias_mean, s.bias_std]) {
        d.set_item(k, v.to_vec())?;
    }
    Ok(d)
}

fn ekf_dict<'py>(py: Python<'py>, e: &EkfTuning) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in EKF_KEYS.0.iter().zip([e.wf_damping, e.r_pos, e.r_heading, e.p0_pose]) {
        d.set_item(k, v)?;
    }
    for (k, v) in EKF_KEYS.1.iter().zip([e.q_b, e.q_nu, e.p0_bias_std]) {
        d.set_item(k, v.to_vec())?;
    }
    Ok(d)
}

/// The core's defaults of the campaign's sea state and EKF tuning (`SeaState::moderate`,
/// `EkfTuning::default`): `{"sea": {...}, "ekf": {...}}`, the keys of the spec's `sea` and `ekf`
/// tables (SI: rad/s, m, rad, N, N m, s).
#[pyfunction]
fn fdi_campaign_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let s = CampaignSpec::default();
    let d = PyDict::new(py);
    d.set_item("sea", sea_dict(py, &s.sea)?)?;
    d.set_item("ekf", ekf_dict(py, &s.ekf)?)?;
    Ok(d)
}

fn item<'py, T: for<'a> FromPyObject<'a, 'py>>(d: &Bound<'py, PyDict>, k: &str, what: &str) -> PyResult<Option<T>> {
    match d.get_item(k)? {
        Some(v) => v.extract::<T>().map(Some).map_err(|_| config_err(&format!("campaign.{k}"), &v, what)),
        None => Ok(None),
    }
}

fn count(d: &Bound<'_, PyDict>, k: &str, default: usize) -> PyResult<usize> {
    match item::<i64>(d, k, "an integer")? {
        Some(v) if v < 0 => Err(config_err(&format!("campaign.{k}"), v, "an integer >= 0")),
        Some(v) => Ok(v as usize),
        None => Ok(default),
    }
}

/// Builds a validated `CampaignSpec` from a flat dict (unknown keys are errors).
pub(crate) fn campaign_spec(d: Option<&Bound<'_, PyDict>>) -> PyResult<CampaignSpec> {
    let mut s = CampaignSpec::default();
    let Some(d) = d else { return Ok(s) };
    for k in d.keys() {
        let ks: String = k.extract()?;
        if !CAMPAIGN_KEYS.contains(&ks.as_str()) {
            return Err(config_err(&format!("campaign.{ks}"), "unknown key", &format!("one of {CAMPAIGN_KEYS:?}")));
        }
    }
    let f = |k: &str, x: &mut f64| -> PyResult<()> {
        if let Some(v) = item::<f64>(d, k, "a float")? {
            *x = v;
        }
        Ok(())
    };
    f("duration", &mut s.duration)?;
    f("dt", &mut s.dt)?;
    f("control_dt", &mut s.control_dt)?;
    f("t_arm", &mut s.t_arm)?;
    f("t_fault_min", &mut s.t_fault_min)?;
    f("t_fault_max", &mut s.t_fault_max)?;
    f("false_alarms_per_hour", &mut s.false_alarms_per_hour)?;
    f("change_sigmas", &mut s.change_sigmas)?;
    f("parity_pole", &mut s.parity_pole)?;
    f("k_p", &mut s.tuning.k_p)?;
    f("pid_w_n", &mut s.tuning.pid_w_n)?;
    f("track_time", &mut s.tuning.track_time)?;
    if let Some(v) = item::<Vec<i64>>(d, "thrusters", "a list of thruster indices")? {
        s.thrusters = Vec::with_capacity(v.len());
        for (k, i) in v.into_iter().enumerate() {
            if !(0..6).contains(&i) {
                return Err(config_err(&format!("campaign.thrusters[{k}]"), i, "a thruster index 0..5"));
            }
            s.thrusters.push(i as usize);
        }
    }
    if let Some(v) = item::<Vec<f64>>(d, "stall_fractions", "a list of floats")? {
        s.stall_fractions = v;
    }
    if let Some(v) = item::<Vec<f64>>(d, "velocity_noise", "a list of 3 floats")? {
        s.velocity_noise = v
            .try_into()
            .map_err(|v: Vec<f64>| config_err("campaign.velocity_noise", format!("length {}", v.len()), "length 3"))?;
    }
    s.n_seeds = count(d, "n_seeds", s.n_seeds)?;
    s.n_fault_free = count(d, "n_fault_free", s.n_fault_free)?;
    s.window = count(d, "window", s.window)?;
    s.confirm = count(d, "confirm", s.confirm)?;
    s.n_calibration = count(d, "n_calibration", s.n_calibration)?;
    if let Some(v) = item::<u64>(d, "master_seed", "an integer in [0, 2^64)")? {
        s.master_seed = v;
    }
    if let Some(v) = item::<String>(d, "leu_reading", "\"sign\" or \"normalised\"")? {
        s.leu_reading = fdi::LeuReading::parse(&v).py()?;
    }
    if let Some(v) = item::<String>(d, "law", "\"dtvsc\" or \"pid\"")? {
        s.law = CampaignLaw::parse(&v).py()?;
    }
    sea_table(d, &mut s.sea)?;
    ekf_table(d, &mut s.ekf)?;
    s.validate().py()?;
    Ok(s)
}

/// The campaign spec and plant: the supply vessel's, or `plant`'s vessel and thrusters
/// (`PyFdiPlant`, an imported vessel).
fn spec_and_plant(
    spec: Option<&Bound<'_, PyDict>>,
    plant: Option<PyRef<'_, PyFdiPlant>>,
) -> PyResult<(CampaignSpec, camp::Plant)> {
    let s = campaign_spec(spec)?;
    let p = match plant {
        Some(p) => p.plant.clone(),
        None => camp::Plant::supply().py()?,
    };
    Ok((s, p))
}

fn cusum_row(p: &fdi::CusumParams) -> Vec<f64> {
    vec![p.mu0, p.sigma, p.nu, p.h]
}

fn design_to_py<'py>(py: Python<'py>, c: &fdi::FdiChainConfig) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("a", c.a)?;
    d.set_item("lambda", c.lambda.to_vec())?;
    d.set_item("h", c.h)?;
    d.set_item("psa", c.psa.iter().map(cusum_row).collect::<Vec<_>>())?;
    d.set_item("leu", cusum_row(&c.leu))?;
    d.set_item("window", c.window)?;
    d.set_item("yaw_scale_m", c.yaw_scale_m)?;
    d.set_item("max_sine", c.max_sine)?;
    d.set_item("leu_reading", c.leu_reading.name())?;
    Ok(d)
}

pub(crate) fn design_from(d: &Bound<'_, PyDict>) -> PyResult<fdi::FdiChainConfig> {
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(k)?.ok_or_else(|| config_err(&format!("design.{k}"), "missing", "a key of fdi_campaign_design()"))
    };
    let ex = |k: &str| -> PyResult<f64> {
        let v = get(k)?;
        v.extract::<f64>().map_err(|_| config_err(&format!("design.{k}"), &v, "a float"))
    };
    let lam: Vec<f64> = get("lambda")?.extract().map_err(|_| config_err("design.lambda", "?", "3 floats"))?;
    let lam: [f64; 3] = lam.try_into().map_err(|_| config_err("design.lambda", "wrong length", "3 floats"))?;
    let psa: Vec<Vec<f64>> = get("psa")?.extract().map_err(|_| config_err("design.psa", "?", "3 x 4 floats"))?;
    if psa.len() != 3 {
        return Err(config_err("design.psa", format!("{} rows", psa.len()), "3 rows"));
    }
    let leu: Vec<f64> = get("leu")?.extract().map_err(|_| config_err("design.leu", "?", "4 floats"))?;
    let window: usize = get("window")?.extract().map_err(|_| config_err("design.window", "?", "an integer >= 0"))?;
    let reading: String = get("leu_reading")?
        .extract()
        .map_err(|_| config_err("design.leu_reading", "?", "\"sign\" or \"normalised\""))?;
    let leu_reading = fdi::LeuReading::parse(&reading)
        .map_err(|_| config_err("design.leu_reading", &reading, "\"sign\" or \"normalised\""))?;
    Ok(fdi::FdiChainConfig {
        a: ex("a")?,
        lambda: lam,
        h: ex("h")?,
        psa: [
            cusum_from("design.psa[0]", &psa[0])?,
            cusum_from("design.psa[1]", &psa[1])?,
            cusum_from("design.psa[2]", &psa[2])?,
        ],
        leu: cusum_from("design.leu", &leu)?,
        window,
        yaw_scale_m: ex("yaw_scale_m")?,
        max_sine: ex("max_sine")?,
        leu_reading,
    })
}

fn u64s<'py>(py: Python<'py>, v: &[u64]) -> Bound<'py, numpy::PyArray1<u64>> {
    Array1::from(v.to_vec()).into_pyarray(py)
}

fn i64s<'py>(py: Python<'py>, v: &[i64]) -> Bound<'py, numpy::PyArray1<i64>> {
    Array1::from(v.to_vec()).into_pyarray(py)
}

fn bools<'py>(py: Python<'py>, v: &[bool]) -> Bound<'py, numpy::PyArray1<bool>> {
    Array1::from(v.to_vec()).into_pyarray(py)
}

/// CUSUM design of the campaign from fault-free calibration runs (`spec` None: the core's
/// `CampaignSpec::default()`; `threads` rayon threads): dict with keys a, lambda, h,
/// psa (3 x [mu0, sigma, nu, h]), leu ([mu0, sigma, nu, h]), window, yaw_scale_m, max_sine.
#[pyfunction]
#[pyo3(signature = (spec, threads, plant = None))]
fn fdi_campaign_design<'py>(
    py: Python<'py>,
    spec: Option<&Bound<'py, PyDict>>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
    plant: Option<PyRef<'py, PyFdiPlant>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let c = py.detach(|| camp::design_fdi_on(&p, &s, threads)).py()?;
    design_to_py(py, &c)
}

/// Full fault campaign (Rust, rayon over `threads` threads, GIL released; `spec` None: the core's
/// `CampaignSpec::default()`): returns (table columns dict, design dict).
#[pyfunction]
#[pyo3(signature = (spec, threads, design = None, plant = None))]
fn fdi_campaign<'py>(
    py: Python<'py>,
    spec: Option<&Bound<'py, PyDict>>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
    design: Option<&Bound<'py, PyDict>>,
    plant: Option<PyRef<'py, PyFdiPlant>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let given = design.map(design_from).transpose()?;
    // campaign table: NaN marks "not applicable" (no fault in the run, not detected, not estimated)
    let (t, c) = py
        .detach(|| -> marine_core::error::Result<_> {
            let c = match given {
                Some(c) => c,
                None => camp::design_fdi_on(&p, &s, threads)?,
            };
            Ok((camp::run_campaign_on(&p, &s, &c, threads)?, c))
        })
        .py()?;
    let d = PyDict::new(py);
    d.set_item("run", u64s(py, &t.run))?;
    d.set_item("seed", u64s(py, &t.seed))?;
    d.set_item("thruster", i64s(py, &t.thruster))?;
    d.set_item("kind", i64s(py, &t.kind.iter().map(|&k| i64::from(k)).collect::<Vec<_>>()))?;
    d.set_item("stall_value", to_py1_nan(py, t.stall_value))?;
    d.set_item("t_fault", to_py1_nan(py, t.t_fault))?;
    d.set_item("detected", bools(py, &t.detected))?;
    d.set_item("detection_delay", to_py1_nan(py, t.detection_delay))?;
    d.set_item("isolated", i64s(py, &t.isolated))?;
    d.set_item("table_isolated", i64s(py, &t.table_isolated))?;
    d.set_item("table_isolated_sign", i64s(py, &t.table_isolated_sign))?;
    d.set_item("table_isolated_normalised", i64s(py, &t.table_isolated_normalised))?;
    d.set_item("table_alm_sign", i64s(py, &t.table_alm_sign))?;
    d.set_item("table_alm_normalised", i64s(py, &t.table_alm_normalised))?;
    d.set_item("false_alarms", i64s(py, &t.false_alarms.iter().map(|&k| i64::from(k)).collect::<Vec<_>>()))?;
    d.set_item("stall_estimate", to_py1_nan(py, t.stall_estimate))?;
    d.set_item("max_pos_before", to_py1_nan(py, t.max_pos_before))?;
    d.set_item("max_pos_reconf", to_py1_nan(py, t.max_pos_reconf))?;
    d.set_item("max_psi_reconf", to_py1_nan(py, t.max_psi_reconf))?;
    d.set_item("max_pos_noreconf", to_py1_nan(py, t.max_pos_noreconf))?;
    d.set_item("max_psi_noreconf", to_py1_nan(py, t.max_psi_noreconf))?;
    d.set_item("monitored", to_py1_nan(py, t.monitored))?;
    Ok((d, design_to_py(py, &c)?))
}

/// One campaign run: returns (trajectory columns dict, outcome dict). `thruster = None` is a
/// fault-free run; `stall = None` a complete loss; `reconfigure` switches to the fault's law on
/// isolation; `spec = None` is `CampaignSpec::default()`; `design = None` designs the CUSUMs first.
#[pyfunction]
#[pyo3(signature = (seed, thruster, stall, reconfigure, spec, design = None, plant = None))]
#[allow(clippy::too_many_arguments)]
fn fdi_campaign_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
    #[pyo3(from_py_with = crate::convert::arg::thruster)] thruster: Option<i64>,
    #[pyo3(from_py_with = crate::convert::arg::stall)] stall: Option<f64>,
    reconfigure: bool,
    spec: Option<&Bound<'py, PyDict>>,
    design: Option<&Bound<'py, PyDict>>,
    plant: Option<PyRef<'py, PyFdiPlant>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let imported = plant.is_some();
    let (s, p) = spec_and_plant(spec, plant)?;
    let thruster = match thruster {
        Some(i) if !(0..6).contains(&i) => return Err(config_err("fault.thruster", i, "a thruster index 0..5")),
        Some(i) => Some(i as usize),
        None => None,
    };
    let case = FaultCase { thruster, stall };
    if !imported {
        case.validate().py()?; // the plant's own limits are checked by simulate_run_on
    }
    let given = design.map(design_from).transpose()?;
    let (traj, o) = py
        .detach(|| -> marine_core::error::Result<_> {
            let c = match given {
                Some(c) => c,
                None => camp::design_fdi_on(&p, &s, 1)?,
            };
            camp::simulate_run_on(&p, &s, &c, &case, seed, reconfigure)
        })
        .py()?;
    let cols = PyDict::new(py);
    let n = traj.names.len();
    for (j, name) in traj.names.iter().enumerate() {
        let c: Vec<f64> = (0..traj.rows).map(|r| traj.data[r * n + j]).collect();
        cols.set_item(name, to_py1_nan(py, c))?;
    }
    let d = PyDict::new(py);
    d.set_item("t_fault", o.t_fault)?;
    d.set_item("detected", o.detected)?;
    d.set_item("detection_delay", o.detection_delay)?;
    d.set_item("isolated", o.isolated)?;
    d.set_item("table_isolated", o.table_isolated)?;
    d.set_item("table_isolated_sign", o.table_isolated_by_reading[0])?;
    d.set_item("table_isolated_normalised", o.table_isolated_by_reading[1])?;
    d.set_item("table_alm_sign", o.table_alm[0])?;
    d.set_item("table_alm_normalised", o.table_alm[1])?;
    d.set_item("false_alarms", o.false_alarms)?;
    d.set_item("stall_estimate", o.stall_estimate)?;
    d.set_item("reconfigured", o.reconfigured)?;
    d.set_item("max_pos_before", o.max_pos_before)?;
    d.set_item("max_pos", o.max_pos)?;
    d.set_item("max_psi", o.max_psi)?;
    Ok((cols, d))
}

/// Validates a campaign spec dict (the checks of `fdi_campaign`, nothing run).
#[pyfunction]
#[pyo3(signature = (spec = None))]
fn fdi_campaign_check(spec: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    campaign_spec(spec).map(|_| ())
}

/// Stall thrust (N) of thruster `i` at `fraction` of its rating.
#[pyfunction]
fn fdi_stall_value(
    #[pyo3(from_py_with = crate::convert::arg::thruster)] thruster: i64,
    #[pyo3(from_py_with = crate::convert::arg::fraction)] fraction: f64,
) -> PyResult<f64> {
    if !(0..6).contains(&thruster) {
        return Err(config_err("fault.thruster", thruster, "a thruster index 0..5"));
    }
    if !(-1.0..=1.0).contains(&fraction) {
        return Err(config_err("fault.fraction", fraction, "a fraction in [-1, 1]"));
    }
    Ok(camp::stall_value(thruster as usize, fraction))
}

/// The vessel and six fixed-direction thrusters of a fault campaign on a vessel other than the
/// supply vessel (``studies::fdi_campaign::Plant``; the ``plant`` argument of ``fdi_campaign``,
/// ``fdi_campaign_design`` and ``fdi_campaign_run``). The campaign's sea and EKF tuning are the
/// spec's ``sea`` and ``ekf`` (the scenario's ``[sea]`` and ``[ekf]``).
#[pyclass(module = "marine._core.studies", name = "FdiPlant", frozen)]
pub struct PyFdiPlant {
    pub(crate) plant: camp::Plant,
}

#[pymethods]
impl PyFdiPlant {
    #[new]
    fn new(
        vessel: PyRef<'_, crate::vessel::PyVessel3>,
        thrusters: PyRef<'_, crate::vessel::PyThrusters>,
    ) -> PyResult<Self> {
        Ok(Self { plant: camp::Plant::new(vessel.inner.clone(), thrusters.inner.clone()).py()? })
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFdiPlant>()?;
    m.add_function(wrap_pyfunction!(fdi_campaign_design, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_run, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_stall_value, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_check, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_defaults, m)?)?;
    Ok(())
}
