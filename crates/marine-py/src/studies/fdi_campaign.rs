//! Bindings of `marine_core::studies::fdi_campaign` (in `marine._core.studies`): the closed-loop
//! thruster-fault campaign (design, the campaign, one run, the stall value).
//!
//! The configuration crosses the boundary as frozen classes built field by field: `CampaignSpec`
//! (with `SeaState` and `EkfTuning`) and the CUSUM design `FdiDesign` (`fdi::FdiChainConfig`);
//! every constructor argument left None is the core's `Default`, and the constructor runs the
//! core's `validate`. Results come back as a `CampaignTable` of numpy columns and a
//! `CampaignOutcome`; only a run's trajectory stays a dict of columns.

use marine_core::fdi::{CusumParams, FdiChainConfig, LeuReading};
use marine_core::studies::fdi_campaign::{
    self as camp, CampaignLaw, CampaignSpec, EkfTuning, FaultCase, RunOutcome, SeaState,
};
use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{arg, named_in, or_default, to_py1_nan};
use crate::errors::IntoPyResult;

named_in!(campaign = "campaign": duration, dt, control_dt, t_arm, t_fault_min, t_fault_max, thrusters,
    stall_fractions, n_seeds, n_fault_free, master_seed, false_alarms_per_hour, change_sigmas, parity_pole, window,
    confirm, law, n_calibration, velocity_noise, k_p, pid_w_n, track_time, leu_reading, sea, ekf);
named_in!(sea = "campaign.sea": w0, wf_damping, wf_std, bias_mean, bias_std, bias_time_constant, current_speed,
    current_direction);
named_in!(ekf = "campaign.ekf": wf_damping, q_b, q_nu, r_pos, r_heading, p0_pose, p0_bias_std);
named_in!(design = "design": a, lam, h, psa, leu, window, yaw_scale_m, max_sine, leu_reading);
named_in!(fault = "fault": thruster, stall, fraction);

fn tri(v: [f64; 3]) -> (f64, f64, f64) {
    (v[0], v[1], v[2])
}

/// `[mu0, sigma, nu, h]` of a CUSUM.
type Row4 = (f64, f64, f64, f64);

fn cusum_row(p: &CusumParams) -> Row4 {
    (p.mu0, p.sigma, p.nu, p.h)
}

fn cusum_of([mu0, sigma, nu, h]: [f64; 4]) -> CusumParams {
    CusumParams { mu0, sigma, nu, h }
}

/// The `#[pymethods]` of a frozen config class wrapping its core struct in `inner`: the items
/// given (the constructor), one getter per `field: Type = expr` (the core struct is `$s`) and a
/// `__repr__` of the getters.
macro_rules! config_methods {
    ($py:ident $name:literal, |$s:ident| { $($f:ident: $t:ty = $e:expr),* $(,)? } $($items:tt)*) => {
        #[pymethods]
        impl $py {
            $($items)*
            $(
                #[getter]
                fn $f(&self) -> $t {
                    let $s = &self.inner;
                    $e
                }
            )*
            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                let fields: Vec<String> = vec![
                    $(format!("{}={}", stringify!($f), self.$f().into_pyobject(py)?.repr()?)),*
                ];
                Ok(format!("{}({})", $name, fields.join(", ")))
            }
        }
    };
}

/// Environment of a fault campaign (``studies::fdi_campaign::SeaState``; the scenario's ``[sea]``).
///
/// Keyword-only; an argument left None takes the core's ``SeaState::default()`` (the moderate sea
/// of the campaign, ``SeaState::moderate``). The fields are read-only attributes of the same names.
///
/// Parameters
/// ----------
/// w0 : float, optional
///     Dominating wave frequency of the WF motion of eq (4.4), rad/s (> 0).
/// wf_damping : float, optional
///     Relative damping of the WF motion (> 0).
/// wf_std : (3,) floats, optional
///     Stationary std of the WF motion added to the measured pose, m, m, rad (>= 0).
/// bias_mean : (3,) floats, optional
///     Mean NED bias b0 of eq (4.3) (wind + mean wave drift), N, N, N m.
/// bias_std : (3,) floats, optional
///     Stationary std of the Gauss-Markov bias variation, N, N, N m (>= 0).
/// bias_time_constant : float, optional
///     Time constant of the bias variation, s (> 0).
/// current_speed : float, optional
///     Current speed, m/s (>= 0).
/// current_direction : float, optional
///     Direction the current flows towards, rad (NED).
///
/// Raises
/// ------
/// marine.ConfigError
///     Naming ``campaign.sea.<field>``, the value and what was expected.
#[pyclass(module = "marine._core.studies", name = "SeaState", frozen, eq)]
#[derive(PartialEq)]
pub struct PySeaState {
    inner: SeaState,
}

config_methods!(PySeaState "SeaState", |s| {
    w0: f64 = s.w0,
    wf_damping: f64 = s.wf_damping,
    wf_std: (f64, f64, f64) = tri(s.wf_std),
    bias_mean: (f64, f64, f64) = tri(s.bias_mean),
    bias_std: (f64, f64, f64) = tri(s.bias_std),
    bias_time_constant: f64 = s.bias_time_constant,
    current_speed: f64 = s.current_speed,
    current_direction: f64 = s.current_direction,
}
    #[new]
    #[pyo3(signature = (*, w0 = None, wf_damping = None, wf_std = None, bias_mean = None, bias_std = None,
                        bias_time_constant = None, current_speed = None, current_direction = None))]
    fn new(
        #[pyo3(from_py_with = sea::w0)] w0: Option<f64>,
        #[pyo3(from_py_with = sea::wf_damping)] wf_damping: Option<f64>,
        #[pyo3(from_py_with = sea::wf_std)] wf_std: Option<[f64; 3]>,
        #[pyo3(from_py_with = sea::bias_mean)] bias_mean: Option<[f64; 3]>,
        #[pyo3(from_py_with = sea::bias_std)] bias_std: Option<[f64; 3]>,
        #[pyo3(from_py_with = sea::bias_time_constant)] bias_time_constant: Option<f64>,
        #[pyo3(from_py_with = sea::current_speed)] current_speed: Option<f64>,
        #[pyo3(from_py_with = sea::current_direction)] current_direction: Option<f64>,
    ) -> PyResult<Self> {
        let d = SeaState::default();
        let inner = or_default!(SeaState from d {
            w0, wf_damping, wf_std, bias_mean, bias_std, bias_time_constant, current_speed, current_direction
        });
        inner.validate().py()?;
        Ok(Self { inner })
    }
);

/// Tuning of a fault campaign's wave-filtering EKF (``studies::fdi_campaign::EkfTuning``; the
/// scenario's ``[ekf]``). Its WF model takes the sea's ``w0`` and ``wf_std`` with its own damping.
///
/// Keyword-only; an argument left None takes the core's ``EkfTuning::default()``. The fields are
/// read-only attributes of the same names.
///
/// Parameters
/// ----------
/// wf_damping : float, optional
///     Relative damping of the EKF's WF model (> 0).
/// q_b : (3,) floats, optional
///     Bias spectral densities, N^2/s, N^2/s, N^2 m^2/s (>= 0).
/// q_nu : (3,) floats, optional
///     Velocity process-noise densities, N^2/s, N^2/s, N^2 m^2/s (>= 0).
/// r_pos : float, optional
///     Position measurement std, m (> 0).
/// r_heading : float, optional
///     Heading measurement std, rad (> 0).
/// p0_pose : float, optional
///     Initial variance of the pose, velocity and WF states, SI units squared (> 0).
/// p0_bias_std : (3,) floats, optional
///     Initial std of the bias states, N, N, N m (> 0).
///
/// Raises
/// ------
/// marine.ConfigError
///     Naming ``campaign.ekf.<field>``, the value and what was expected.
#[pyclass(module = "marine._core.studies", name = "EkfTuning", frozen, eq)]
#[derive(PartialEq)]
pub struct PyEkfTuning {
    inner: EkfTuning,
}

config_methods!(PyEkfTuning "EkfTuning", |s| {
    wf_damping: f64 = s.wf_damping,
    q_b: (f64, f64, f64) = tri(s.q_b),
    q_nu: (f64, f64, f64) = tri(s.q_nu),
    r_pos: f64 = s.r_pos,
    r_heading: f64 = s.r_heading,
    p0_pose: f64 = s.p0_pose,
    p0_bias_std: (f64, f64, f64) = tri(s.p0_bias_std),
}
    #[new]
    #[pyo3(signature = (*, wf_damping = None, q_b = None, q_nu = None, r_pos = None, r_heading = None,
                        p0_pose = None, p0_bias_std = None))]
    fn new(
        #[pyo3(from_py_with = ekf::wf_damping)] wf_damping: Option<f64>,
        #[pyo3(from_py_with = ekf::q_b)] q_b: Option<[f64; 3]>,
        #[pyo3(from_py_with = ekf::q_nu)] q_nu: Option<[f64; 3]>,
        #[pyo3(from_py_with = ekf::r_pos)] r_pos: Option<f64>,
        #[pyo3(from_py_with = ekf::r_heading)] r_heading: Option<f64>,
        #[pyo3(from_py_with = ekf::p0_pose)] p0_pose: Option<f64>,
        #[pyo3(from_py_with = ekf::p0_bias_std)] p0_bias_std: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let d = EkfTuning::default();
        let inner = or_default!(EkfTuning from d { wf_damping, q_b, q_nu, r_pos, r_heading, p0_pose, p0_bias_std });
        inner.validate().py()?;
        Ok(Self { inner })
    }
);

/// Configuration of a fault campaign (``studies::fdi_campaign::CampaignSpec``), built field by
/// field by :func:`marine.fdi.campaign_spec` (from a spec dict) and
/// :func:`marine.fdi_runner.core_spec` (from a scenario file).
///
/// Keyword-only; an argument left None takes the core's ``CampaignSpec::default()``, so
/// ``CampaignSpec()`` is the default campaign and its attributes (read-only, the same names) show
/// the default values. The whole spec is validated here (``CampaignSpec::validate``).
///
/// Parameters
/// ----------
/// duration, dt, control_dt : float, optional
///     Run duration, plant (RK4) step and control / FDI sample time, s (``control_dt`` an integer
///     multiple of ``dt``).
/// t_arm, t_fault_min, t_fault_max : float, optional
///     The CUSUMs are armed from ``t_arm``; fault onsets are uniform in
///     ``[t_fault_min, t_fault_max]``, s (``t_arm <= t_fault_min <= t_fault_max <= duration``).
/// thrusters : list of int, optional
///     Faulty thrusters, zero-based 0..5.
/// stall_fractions : list of float, optional
///     Stall levels as fractions of the rating, each in [-1, 1] (``f > 0``: ``f u_max``,
///     ``f < 0``: ``|f| u_min``); a complete loss is always a case too.
/// n_seeds, n_fault_free : int, optional
///     Seeds per fault case; fault-free runs.
/// master_seed : int, optional
///     Master seed: run ``i`` gets ``run_seed(master_seed, i)``.
/// false_alarms_per_hour : float, optional
///     Design false-alarm rate of the detector, 1/h.
/// change_sigmas : float, optional
///     Expected change of each CUSUM in residual standard deviations.
/// parity_pole : float, optional
///     Parity filter pole a, rad/s.
/// window, confirm : int, optional
///     Longest isolation window and confirming samples of an early decision (>= 1), samples.
/// law : {"dtvsc", "pid"}, optional
///     DP law.
/// n_calibration : int, optional
///     Fault-free calibration runs of the CUSUM design (>= 1).
/// velocity_noise : (3,) floats, optional
///     White-noise std of the velocity measurement, m/s, m/s, rad/s.
/// k_p : float, optional
///     DTVSC position feedback gain of the velocity reference, 1/s.
/// pid_w_n : float, optional
///     PID pole-placement natural frequency, rad/s.
/// track_time : float, optional
///     Time constant of the FDI environment-load tracker after arming, s.
/// leu_reading : {"normalised", "sign"}, optional
///     Reading of Table 4.4's Leu1 / Leu2 rows for ``table_isolated`` (docs/decisions/fdi.md).
/// sea : SeaState, optional
///     Environment.
/// ekf : EkfTuning, optional
///     EKF tuning.
///
/// Raises
/// ------
/// marine.ConfigError
///     Naming ``campaign.<field>``, the value and what was expected.
#[pyclass(module = "marine._core.studies", name = "CampaignSpec", frozen, eq)]
#[derive(PartialEq)]
pub struct PyCampaignSpec {
    pub(crate) inner: CampaignSpec,
}

config_methods!(PyCampaignSpec "CampaignSpec", |s| {
    duration: f64 = s.duration,
    dt: f64 = s.dt,
    control_dt: f64 = s.control_dt,
    t_arm: f64 = s.t_arm,
    t_fault_min: f64 = s.t_fault_min,
    t_fault_max: f64 = s.t_fault_max,
    thrusters: Vec<usize> = s.thrusters.clone(),
    stall_fractions: Vec<f64> = s.stall_fractions.clone(),
    n_seeds: usize = s.n_seeds,
    n_fault_free: usize = s.n_fault_free,
    master_seed: u64 = s.master_seed,
    false_alarms_per_hour: f64 = s.false_alarms_per_hour,
    change_sigmas: f64 = s.change_sigmas,
    parity_pole: f64 = s.parity_pole,
    window: usize = s.window,
    confirm: usize = s.confirm,
    law: &'static str = s.law.name(),
    n_calibration: usize = s.n_calibration,
    velocity_noise: (f64, f64, f64) = tri(s.velocity_noise),
    k_p: f64 = s.tuning.k_p,
    pid_w_n: f64 = s.tuning.pid_w_n,
    track_time: f64 = s.tuning.track_time,
    leu_reading: &'static str = s.leu_reading.name(),
    sea: PySeaState = PySeaState { inner: s.sea },
    ekf: PyEkfTuning = PyEkfTuning { inner: s.ekf },
}
    #[new]
    #[pyo3(signature = (*, duration = None, dt = None, control_dt = None, t_arm = None, t_fault_min = None,
                        t_fault_max = None, thrusters = None, stall_fractions = None, n_seeds = None,
                        n_fault_free = None, master_seed = None, false_alarms_per_hour = None, change_sigmas = None,
                        parity_pole = None, window = None, confirm = None, law = None, n_calibration = None,
                        velocity_noise = None, k_p = None, pid_w_n = None, track_time = None, leu_reading = None,
                        sea = None, ekf = None))]
    fn new(
        #[pyo3(from_py_with = campaign::duration)] duration: Option<f64>,
        #[pyo3(from_py_with = campaign::dt)] dt: Option<f64>,
        #[pyo3(from_py_with = campaign::control_dt)] control_dt: Option<f64>,
        #[pyo3(from_py_with = campaign::t_arm)] t_arm: Option<f64>,
        #[pyo3(from_py_with = campaign::t_fault_min)] t_fault_min: Option<f64>,
        #[pyo3(from_py_with = campaign::t_fault_max)] t_fault_max: Option<f64>,
        #[pyo3(from_py_with = campaign::thrusters)] thrusters: Option<Vec<usize>>,
        #[pyo3(from_py_with = campaign::stall_fractions)] stall_fractions: Option<Vec<f64>>,
        #[pyo3(from_py_with = campaign::n_seeds)] n_seeds: Option<usize>,
        #[pyo3(from_py_with = campaign::n_fault_free)] n_fault_free: Option<usize>,
        #[pyo3(from_py_with = campaign::master_seed)] master_seed: Option<u64>,
        #[pyo3(from_py_with = campaign::false_alarms_per_hour)] false_alarms_per_hour: Option<f64>,
        #[pyo3(from_py_with = campaign::change_sigmas)] change_sigmas: Option<f64>,
        #[pyo3(from_py_with = campaign::parity_pole)] parity_pole: Option<f64>,
        #[pyo3(from_py_with = campaign::window)] window: Option<usize>,
        #[pyo3(from_py_with = campaign::confirm)] confirm: Option<usize>,
        #[pyo3(from_py_with = campaign::law)] law: Option<String>,
        #[pyo3(from_py_with = campaign::n_calibration)] n_calibration: Option<usize>,
        #[pyo3(from_py_with = campaign::velocity_noise)] velocity_noise: Option<[f64; 3]>,
        #[pyo3(from_py_with = campaign::k_p)] k_p: Option<f64>,
        #[pyo3(from_py_with = campaign::pid_w_n)] pid_w_n: Option<f64>,
        #[pyo3(from_py_with = campaign::track_time)] track_time: Option<f64>,
        #[pyo3(from_py_with = campaign::leu_reading)] leu_reading: Option<String>,
        #[pyo3(from_py_with = campaign::sea)] sea: Option<PyRef<'_, PySeaState>>,
        #[pyo3(from_py_with = campaign::ekf)] ekf: Option<PyRef<'_, PyEkfTuning>>,
    ) -> PyResult<Self> {
        let mut s = CampaignSpec::default();
        s.duration = duration.unwrap_or(s.duration);
        s.dt = dt.unwrap_or(s.dt);
        s.control_dt = control_dt.unwrap_or(s.control_dt);
        s.t_arm = t_arm.unwrap_or(s.t_arm);
        s.t_fault_min = t_fault_min.unwrap_or(s.t_fault_min);
        s.t_fault_max = t_fault_max.unwrap_or(s.t_fault_max);
        s.thrusters = thrusters.unwrap_or(s.thrusters);
        s.stall_fractions = stall_fractions.unwrap_or(s.stall_fractions);
        s.n_seeds = n_seeds.unwrap_or(s.n_seeds);
        s.n_fault_free = n_fault_free.unwrap_or(s.n_fault_free);
        s.master_seed = master_seed.unwrap_or(s.master_seed);
        s.false_alarms_per_hour = false_alarms_per_hour.unwrap_or(s.false_alarms_per_hour);
        s.change_sigmas = change_sigmas.unwrap_or(s.change_sigmas);
        s.parity_pole = parity_pole.unwrap_or(s.parity_pole);
        s.window = window.unwrap_or(s.window);
        s.confirm = confirm.unwrap_or(s.confirm);
        s.law = law.map_or(Ok(s.law), |v| CampaignLaw::parse(&v)).py()?;
        s.n_calibration = n_calibration.unwrap_or(s.n_calibration);
        s.velocity_noise = velocity_noise.unwrap_or(s.velocity_noise);
        s.tuning.k_p = k_p.unwrap_or(s.tuning.k_p);
        s.tuning.pid_w_n = pid_w_n.unwrap_or(s.tuning.pid_w_n);
        s.tuning.track_time = track_time.unwrap_or(s.tuning.track_time);
        s.leu_reading = leu_reading.map_or(Ok(s.leu_reading), |v| LeuReading::parse(&v)).py()?;
        s.sea = sea.map_or(s.sea, |v| v.inner);
        s.ekf = ekf.map_or(s.ekf, |v| v.inner);
        s.validate().py()?;
        Ok(Self { inner: s })
    }
);

/// CUSUM design of a fault campaign's FDI chain (``fdi::FdiChainConfig``): what
/// :func:`fdi_campaign_design` returns and :func:`fdi_campaign` / :func:`fdi_campaign_run` take.
///
/// Keyword-only; an argument left None takes the core's ``FdiChainConfig::default()`` (the chain
/// before its design: the campaign's poles, sample time and window, the directional isolator's
/// ``YAW_SCALE_M`` and ``MAX_SINE``, and CUSUMs that never alarm, ``CusumParams::SILENT``). The
/// fields are read-only attributes of the same names; the design is validated here
/// (``FdiChainConfig::validate``).
///
/// Parameters
/// ----------
/// a : float, optional
///     Parity filter pole, rad/s (> 0).
/// lam : (3,) floats, optional
///     Luenberger poles, rad/s (> 0).
/// h : float, optional
///     Sample time, s (> 0).
/// psa : (3, 4) floats, optional
///     ``[mu0, sigma, nu, h]`` of the two-sided CUSUMs on r_psa_1..3 (mu0, sigma, nu in N, N,
///     N m; the threshold h dimensionless; sigma, nu, h > 0).
/// leu : (4,) floats, optional
///     ``[mu0, sigma, nu, h]`` of the CUSUM on the yaw Luenberger residual (rad/s).
/// window : int, optional
///     Samples after the first alarm during which alarms are collected before isolating.
/// yaw_scale_m : float, optional
///     Yaw moment-to-force scale of the directional isolator, m (> 0).
/// max_sine : float, optional
///     Largest sine between a residual and a fault direction accepted as a match, in [0, 1].
/// leu_reading : {"normalised", "sign"}, optional
///     Reading of Table 4.4's Leu1 / Leu2 rows.
///
/// Raises
/// ------
/// marine.ConfigError
///     Naming ``design.<field>``, the value and what was expected.
#[pyclass(module = "marine._core.studies", name = "FdiDesign", frozen, eq)]
#[derive(PartialEq)]
pub struct PyFdiDesign {
    pub(crate) inner: FdiChainConfig,
}

config_methods!(PyFdiDesign "FdiDesign", |s| {
    a: f64 = s.a,
    lam: (f64, f64, f64) = tri(s.lambda),
    h: f64 = s.h,
    psa: (Row4, Row4, Row4) = (cusum_row(&s.psa[0]), cusum_row(&s.psa[1]), cusum_row(&s.psa[2])),
    leu: Row4 = cusum_row(&s.leu),
    window: usize = s.window,
    yaw_scale_m: f64 = s.yaw_scale_m,
    max_sine: f64 = s.max_sine,
    leu_reading: &'static str = s.leu_reading.name(),
}
    #[new]
    #[pyo3(signature = (*, a = None, lam = None, h = None, psa = None, leu = None, window = None, yaw_scale_m = None,
                        max_sine = None, leu_reading = None))]
    fn new(
        #[pyo3(from_py_with = design::a)] a: Option<f64>,
        #[pyo3(from_py_with = design::lam)] lam: Option<[f64; 3]>,
        #[pyo3(from_py_with = design::h)] h: Option<f64>,
        #[pyo3(from_py_with = design::psa)] psa: Option<[[f64; 4]; 3]>,
        #[pyo3(from_py_with = design::leu)] leu: Option<[f64; 4]>,
        #[pyo3(from_py_with = design::window)] window: Option<usize>,
        #[pyo3(from_py_with = design::yaw_scale_m)] yaw_scale_m: Option<f64>,
        #[pyo3(from_py_with = design::max_sine)] max_sine: Option<f64>,
        #[pyo3(from_py_with = design::leu_reading)] leu_reading: Option<String>,
    ) -> PyResult<Self> {
        let d = FdiChainConfig::default();
        let inner = or_default!(FdiChainConfig from d { a, h, window, yaw_scale_m, max_sine;
            lambda: lam.unwrap_or(d.lambda),
            psa: psa.map_or(d.psa, |p| p.map(cusum_of)),
            leu: leu.map_or(d.leu, cusum_of),
            leu_reading: leu_reading.map_or(Ok(d.leu_reading), |v| LeuReading::parse(&v)).py()?,
        });
        inner.validate().py()?;
        Ok(Self { inner })
    }
);

/// A frozen result class of `marine._core.studies` whose field names, in declaration order, are
/// also its class attribute `FIELDS` (the campaign table's column order, read by `marine.fdi`).
macro_rules! columns {
    ($(#[$doc:meta])* $py:ident = $name:literal { $($f:ident: $t:ty),* $(,)? }) => {
        $(#[$doc])*
        #[pyclass(module = "marine._core.studies", name = $name, frozen, get_all)]
        pub struct $py {
            $($f: $t,)*
        }

        #[pymethods]
        impl $py {
            /// The field names in declaration order.
            #[classattr]
            const FIELDS: &'static [&'static str] = &[$(stringify!($f)),*];
        }
    };
}

columns! {
    /// The columns of a fault campaign (a frozen result; ``studies::fdi_campaign::CampaignTable``),
    /// one entry per run in run order (NaN: not applicable). ``run``, ``seed`` (uint64); ``thruster``
    /// (-1: fault-free), ``kind`` (0 none, 1 loss, 2 stall; int64); ``stall_value`` (N), ``t_fault``
    /// (s); ``detected`` (bool); ``detection_delay`` (s); ``isolated``, ``table_isolated``,
    /// ``table_isolated_sign``, ``table_isolated_normalised`` (thruster or -1), ``table_alm_sign``,
    /// ``table_alm_normalised`` (alarm bits PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2), ``false_alarms``
    /// (int64); ``stall_estimate`` (N); ``max_pos_before``, ``max_pos_reconf``, ``max_pos_noreconf``
    /// (m); ``max_psi_reconf``, ``max_psi_noreconf`` (rad); ``monitored`` (false-alarm exposure, s).
    PyCampaignTable = "CampaignTable" {
        run: Py<PyArray1<u64>>,
        seed: Py<PyArray1<u64>>,
        thruster: Py<PyArray1<i64>>,
        kind: Py<PyArray1<i64>>,
        stall_value: Py<PyArray1<f64>>,
        t_fault: Py<PyArray1<f64>>,
        detected: Py<PyArray1<bool>>,
        detection_delay: Py<PyArray1<f64>>,
        isolated: Py<PyArray1<i64>>,
        table_isolated: Py<PyArray1<i64>>,
        table_isolated_sign: Py<PyArray1<i64>>,
        table_isolated_normalised: Py<PyArray1<i64>>,
        table_alm_sign: Py<PyArray1<i64>>,
        table_alm_normalised: Py<PyArray1<i64>>,
        false_alarms: Py<PyArray1<i64>>,
        stall_estimate: Py<PyArray1<f64>>,
        max_pos_before: Py<PyArray1<f64>>,
        max_pos_reconf: Py<PyArray1<f64>>,
        max_psi_reconf: Py<PyArray1<f64>>,
        max_pos_noreconf: Py<PyArray1<f64>>,
        max_psi_noreconf: Py<PyArray1<f64>>,
        monitored: Py<PyArray1<f64>>,
    }
}

fn col<T: numpy::Element + Clone>(py: Python<'_>, v: &[T]) -> Py<PyArray1<T>> {
    Array1::from(v.to_vec()).into_pyarray(py).unbind()
}

fn col_i64<T: Copy + Into<i64>>(py: Python<'_>, v: &[T]) -> Py<PyArray1<i64>> {
    col(py, &v.iter().map(|&k| k.into()).collect::<Vec<i64>>())
}

impl PyCampaignTable {
    fn new(py: Python<'_>, t: camp::CampaignTable) -> Self {
        let f = |v: Vec<f64>| to_py1_nan(py, v).unbind();
        Self {
            run: col(py, &t.run),
            seed: col(py, &t.seed),
            thruster: col(py, &t.thruster),
            kind: col_i64(py, &t.kind),
            stall_value: f(t.stall_value),
            t_fault: f(t.t_fault),
            detected: col(py, &t.detected),
            detection_delay: f(t.detection_delay),
            isolated: col(py, &t.isolated),
            table_isolated: col(py, &t.table_isolated),
            table_isolated_sign: col(py, &t.table_isolated_sign),
            table_isolated_normalised: col(py, &t.table_isolated_normalised),
            table_alm_sign: col(py, &t.table_alm_sign),
            table_alm_normalised: col(py, &t.table_alm_normalised),
            false_alarms: col_i64(py, &t.false_alarms),
            stall_estimate: f(t.stall_estimate),
            max_pos_before: f(t.max_pos_before),
            max_pos_reconf: f(t.max_pos_reconf),
            max_psi_reconf: f(t.max_psi_reconf),
            max_pos_noreconf: f(t.max_pos_noreconf),
            max_psi_noreconf: f(t.max_psi_noreconf),
            monitored: f(t.monitored),
        }
    }
}

columns! {
    /// The outcome of one campaign run (a frozen result; ``studies::fdi_campaign::RunOutcome``):
    /// ``t_fault`` (s, NaN fault-free), ``detected``, ``detection_delay`` (s, NaN if not detected),
    /// ``isolated`` (directional isolator, -1: none), ``table_isolated`` (Table 4.4 in the design's
    /// Leu reading), ``table_isolated_sign``, ``table_isolated_normalised``, ``table_alm_sign``,
    /// ``table_alm_normalised`` (alarm bits, -1: no decision), ``false_alarms``, ``stall_estimate``
    /// (N, NaN if none), ``reconfigured``, ``max_pos_before`` (m, before the onset), ``max_pos`` (m),
    /// ``max_psi`` (rad; after the onset, fault-free: after arming).
    PyCampaignOutcome = "CampaignOutcome" {
        t_fault: f64,
        detected: bool,
        detection_delay: f64,
        isolated: i64,
        table_isolated: i64,
        table_isolated_sign: i64,
        table_isolated_normalised: i64,
        table_alm_sign: i64,
        table_alm_normalised: i64,
        false_alarms: u32,
        stall_estimate: f64,
        reconfigured: bool,
        max_pos_before: f64,
        max_pos: f64,
        max_psi: f64,
    }
}

impl From<&RunOutcome> for PyCampaignOutcome {
    fn from(o: &RunOutcome) -> Self {
        Self {
            t_fault: o.t_fault,
            detected: o.detected,
            detection_delay: o.detection_delay,
            isolated: o.isolated,
            table_isolated: o.table_isolated,
            table_isolated_sign: o.table_isolated_by_reading[0],
            table_isolated_normalised: o.table_isolated_by_reading[1],
            table_alm_sign: o.table_alm[0],
            table_alm_normalised: o.table_alm[1],
            false_alarms: o.false_alarms,
            stall_estimate: o.stall_estimate,
            reconfigured: o.reconfigured,
            max_pos_before: o.max_pos_before,
            max_pos: o.max_pos,
            max_psi: o.max_psi,
        }
    }
}

/// The spec (None: `CampaignSpec::default()`).
pub(crate) fn spec_of(spec: Option<PyRef<'_, PyCampaignSpec>>) -> CampaignSpec {
    spec.map_or_else(CampaignSpec::default, |s| s.inner.clone())
}

/// The campaign spec and plant: the supply vessel's, or `plant`'s vessel and thrusters
/// (`PyFdiPlant`, an imported vessel).
fn spec_and_plant(
    spec: Option<PyRef<'_, PyCampaignSpec>>,
    plant: Option<PyRef<'_, PyFdiPlant>>,
) -> PyResult<(CampaignSpec, camp::Plant)> {
    let p = match plant {
        Some(p) => p.plant.clone(),
        None => camp::Plant::supply().py()?,
    };
    Ok((spec_of(spec), p))
}

/// CUSUM design of the campaign from fault-free calibration runs (``spec`` None: the core's
/// ``CampaignSpec::default()``; ``threads`` rayon threads, GIL released; ``plant`` None: the
/// supply vessel): an :class:`FdiDesign`.
#[pyfunction]
#[pyo3(signature = (spec, threads, plant = None))]
fn fdi_campaign_design(
    py: Python<'_>,
    #[pyo3(from_py_with = arg::spec)] spec: Option<PyRef<'_, PyCampaignSpec>>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
    #[pyo3(from_py_with = arg::plant)] plant: Option<PyRef<'_, PyFdiPlant>>,
) -> PyResult<PyFdiDesign> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let inner = crate::parallel::detach_interruptible(py, || camp::design_fdi_on(&p, &s, threads))?.py()?;
    Ok(PyFdiDesign { inner })
}

/// Full fault campaign (Rust, rayon over ``threads`` threads, GIL released; ``spec`` None: the
/// core's ``CampaignSpec::default()``; ``design`` None: designed from the spec first; ``plant``
/// None: the supply vessel): returns ``(CampaignTable, FdiDesign)``.
#[pyfunction]
#[pyo3(signature = (spec, threads, design = None, plant = None))]
fn fdi_campaign(
    py: Python<'_>,
    #[pyo3(from_py_with = arg::spec)] spec: Option<PyRef<'_, PyCampaignSpec>>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
    #[pyo3(from_py_with = arg::design)] design: Option<PyRef<'_, PyFdiDesign>>,
    #[pyo3(from_py_with = arg::plant)] plant: Option<PyRef<'_, PyFdiPlant>>,
) -> PyResult<(PyCampaignTable, PyFdiDesign)> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let given = design.map(|d| d.inner.clone());
    let (t, c) = crate::parallel::detach_interruptible(py, || -> marine_core::error::Result<_> {
        let c = match given {
            Some(c) => c,
            None => camp::design_fdi_on(&p, &s, threads)?,
        };
        Ok((camp::run_campaign_on(&p, &s, &c, threads)?, c))
    })?
    .py()?;
    Ok((PyCampaignTable::new(py, t), PyFdiDesign { inner: c }))
}

/// One campaign run: returns ``(trajectory columns dict, CampaignOutcome)``. ``thruster`` None is
/// a fault-free run; ``stall`` None a complete loss (else the stall thrust, N); ``reconfigure``
/// switches to the fault's law on isolation; ``spec`` None is ``CampaignSpec::default()``;
/// ``design`` None designs the CUSUMs first; ``plant`` None is the supply vessel.
#[pyfunction]
#[pyo3(signature = (seed, thruster, stall, reconfigure, spec, design = None, plant = None))]
fn fdi_campaign_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
    #[pyo3(from_py_with = fault::thruster)] thruster: Option<usize>,
    #[pyo3(from_py_with = fault::stall)] stall: Option<f64>,
    reconfigure: bool,
    #[pyo3(from_py_with = arg::spec)] spec: Option<PyRef<'py, PyCampaignSpec>>,
    #[pyo3(from_py_with = arg::design)] design: Option<PyRef<'py, PyFdiDesign>>,
    #[pyo3(from_py_with = arg::plant)] plant: Option<PyRef<'py, PyFdiPlant>>,
) -> PyResult<(Bound<'py, PyDict>, PyCampaignOutcome)> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let case = FaultCase { thruster, stall };
    p.check_case(&case).py()?; // before a design's calibration runs
    let given = design.map(|d| d.inner.clone());
    let (traj, o) = crate::parallel::detach_interruptible(py, || -> marine_core::error::Result<_> {
        let c = match given {
            Some(c) => c,
            None => camp::design_fdi_on(&p, &s, 1)?,
        };
        camp::simulate_run_on(&p, &s, &c, &case, seed, reconfigure)
    })?
    .py()?;
    let cols = PyDict::new(py);
    let n = traj.names.len();
    for (j, name) in traj.names.iter().enumerate() {
        let c: Vec<f64> = (0..traj.rows).map(|r| traj.data[r * n + j]).collect();
        cols.set_item(name, to_py1_nan(py, c))?;
    }
    Ok((cols, PyCampaignOutcome::from(&o)))
}

/// Stall thrust (N) of thruster ``thruster`` (zero-based 0..5) at ``fraction`` (in [-1, 1]) of
/// its rating (``checked_stall_value``).
#[pyfunction]
fn fdi_stall_value(
    #[pyo3(from_py_with = fault::thruster)] thruster: usize,
    #[pyo3(from_py_with = fault::fraction)] fraction: f64,
) -> PyResult<f64> {
    camp::checked_stall_value(thruster, fraction).py()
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

crate::convert::register! {
    PyFdiPlant, PySeaState, PyEkfTuning, PyCampaignSpec, PyFdiDesign, PyCampaignTable, PyCampaignOutcome,
    fn fdi_campaign_design, fn fdi_campaign, fn fdi_campaign_run, fn fdi_stall_value
}
