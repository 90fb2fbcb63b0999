//! Bindings of `marine_core::control::{autopilot, heading_smc}` (heading autopilots, each with
//! `step` and a batch `run`) and `marine_core::course` (Nomoto fit, zig-zag, closed-loop runs).

use marine_core::control::{
    HeadingReference as CoreReference, HeadingSetpoint, HeadingSmc as CoreSmc, HeadingSmcGains, Nomoto,
    PidHeading as CorePid, PidHeadingGains,
};
use marine_core::course::{
    self, AUTOPILOT_CHANNELS, AutopilotConfig, AutopilotRun, ControllerKind, FilterKind, NomotoPlant, PlantKind,
    ZIGZAG_CHANNELS, ZigZagConfig,
};
use marine_core::naval::{NavalVessel, RudderMachinery};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{Floats, Out1, arg, pymethods_with_getters, rows_to_py2};
use crate::errors::{IntoPyResult, config_err};

crate::convert::f64_record! {
    /// A first-order Nomoto model ``T r' + r = K delta`` (a frozen result).
    ///
    /// Attributes
    /// ----------
    /// k : float
    ///     Gain K, 1/s.
    /// t : float
    ///     Time constant T, s.
    PyNomoto = "Nomoto" in "marine._core.course" from Nomoto { k, t }
}

crate::convert::f64_record! {
    /// PID heading autopilot gains (a frozen result of the pole placement on a Nomoto model).
    ///
    /// Attributes
    /// ----------
    /// kp : float
    ///     Proportional gain K_p, rad/rad.
    /// kd : float
    ///     Derivative gain K_d, s.
    /// ki : float
    ///     Integral gain K_i, 1/s.
    PyPidHeadingGains = "PidHeadingGains" in "marine._core.course" from PidHeadingGains { kp, kd, ki }
}

/// Nomoto (K 1/s, T s) of the MSS naval vessel at speed (m/s), from the linearised model.
#[pyfunction]
fn nomoto_from_naval(#[pyo3(from_py_with = arg::speed)] speed: f64) -> PyResult<PyNomoto> {
    Ok(PyNomoto::from(&course::nomoto_from_naval(&NavalVessel::mss(), speed).py()?))
}

/// PID heading gains (kp, kd, ki) by exact pole placement on the Nomoto model (k 1/s, t s):
/// poles at w_n (rad/s) with damping zeta (None: 1) and the integral pole at integral_ratio w_n
/// (None: 0.1).
#[pyfunction]
#[pyo3(signature = (k, t, w_n, zeta = None, integral_ratio = None))]
fn pid_heading_gains(
    #[pyo3(from_py_with = arg::k)] k: f64,
    #[pyo3(from_py_with = arg::t)] t: f64,
    #[pyo3(from_py_with = arg::w_n)] w_n: f64,
    #[pyo3(from_py_with = arg::zeta)] zeta: Option<f64>,
    #[pyo3(from_py_with = arg::integral_ratio)] integral_ratio: Option<f64>,
) -> PyResult<PyPidHeadingGains> {
    let (zeta, ratio) = (zeta.unwrap_or(PID_ZETA), integral_ratio.unwrap_or(PID_INTEGRAL_RATIO));
    Ok(PyPidHeadingGains::from(&PidHeadingGains::pole_placement(&Nomoto::new(k, t).py()?, w_n, zeta, ratio).py()?))
}

/// Damping ratio and integral pole ratio of the PID heading pole placement when none is given.
const PID_ZETA: f64 = 1.0;
const PID_INTEGRAL_RATIO: f64 = 0.1;
/// Rudder limit of the autopilots when none is given: 40 deg, rad.
const MAX_RUDDER: f64 = 0.698_131_700_797_731_8;

/// Third-order heading reference model with rate and acceleration limits: bandwidth w (rad/s),
/// damping zeta, rate limit r_max (rad/s), acceleration limit a_max (rad/s^2), sample time h (s),
/// initial heading psi0 (rad; None: 0).
#[pyclass(module = "marine._core.course")]
struct HeadingReference {
    inner: CoreReference,
}

#[pymethods]
impl HeadingReference {
    #[new]
    #[pyo3(signature = (w, zeta, r_max, a_max, h, psi0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::w)] w: f64,
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = arg::r_max)] r_max: f64,
        #[pyo3(from_py_with = arg::a_max)] a_max: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::psi0)] psi0: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Self { inner: CoreReference::new(w, zeta, r_max, a_max, h, psi0.unwrap_or(0.0)).py()? })
    }

    /// [psi_d, r_d, a_d] now, then one step towards psi_ref (rad).
    fn step(&mut self, #[pyo3(from_py_with = arg::psi_ref)] psi_ref: f64) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.step(psi_ref)))
    }

    /// Batch: (n, 3) of [psi_d, r_d, a_d] for the targets psi_ref (n,).
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::psi_ref)] psi_ref: Floats,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut out = Vec::with_capacity(3 * psi_ref.len());
        for &x in &psi_ref {
            out.extend_from_slice(self.inner.step(x).as_slice());
        }
        rows_to_py2(py, psi_ref.len(), 3, out)
    }
}

/// The set-point of finite scalars (the `arg` extractors refuse non-finite ones); None rates 0.
fn setpoint(psi_d: f64, r_d: Option<f64>, a_d: Option<f64>) -> HeadingSetpoint {
    HeadingSetpoint { psi_d, r_d: r_d.unwrap_or(0.0), a_d: a_d.unwrap_or(0.0) }
}

/// PID heading autopilot with reference feed-forward, gains by pole placement on the Nomoto
/// model (k 1/s, t s) at w_n (rad/s) with damping zeta (None: 1) and integral pole ratio
/// (None: 0.1); sample time h (s); rudder limit max_angle (rad; None: 40 deg).
#[pyclass(module = "marine._core.course")]
struct PidHeading {
    inner: CorePid,
}

#[pymethods]
impl PidHeading {
    #[new]
    #[pyo3(signature = (k, t, w_n, h, zeta = None, integral_ratio = None, max_angle = None))]
    fn new(
        #[pyo3(from_py_with = arg::k)] k: f64,
        #[pyo3(from_py_with = arg::t)] t: f64,
        #[pyo3(from_py_with = arg::w_n)] w_n: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::zeta)] zeta: Option<f64>,
        #[pyo3(from_py_with = arg::integral_ratio)] integral_ratio: Option<f64>,
        #[pyo3(from_py_with = arg::max_angle)] max_angle: Option<f64>,
    ) -> PyResult<Self> {
        let n = Nomoto::new(k, t).py()?;
        let (zeta, ratio) = (zeta.unwrap_or(PID_ZETA), integral_ratio.unwrap_or(PID_INTEGRAL_RATIO));
        let g = PidHeadingGains::pole_placement(&n, w_n, zeta, ratio).py()?;
        Ok(Self { inner: CorePid::new(n, g, max_angle.unwrap_or(MAX_RUDDER), h).py()? })
    }

    /// Rudder command (rad) for heading psi (rad), rate r (rad/s) and the reference psi_d (rad),
    /// r_d (rad/s; None: 0), a_d (rad/s^2; None: 0).
    #[pyo3(signature = (psi, r, psi_d, r_d = None, a_d = None))]
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg::psi)] psi: f64,
        #[pyo3(from_py_with = arg::r)] r: f64,
        #[pyo3(from_py_with = arg::psi_d)] psi_d: f64,
        #[pyo3(from_py_with = arg::r_d)] r_d: Option<f64>,
        #[pyo3(from_py_with = arg::a_d)] a_d: Option<f64>,
    ) -> PyResult<f64> {
        Ok(self.inner.step(psi, r, &setpoint(psi_d, r_d, a_d)))
    }

    /// Batch of commands over equal-length series.
    fn run(
        &mut self,
        #[pyo3(from_py_with = arg::psi)] psi: Floats,
        #[pyo3(from_py_with = arg::r)] r: Floats,
        #[pyo3(from_py_with = arg::psi_d)] psi_d: Floats,
        #[pyo3(from_py_with = arg::r_d)] r_d: Floats,
        #[pyo3(from_py_with = arg::a_d)] a_d: Floats,
    ) -> PyResult<Out1> {
        Ok(Out1(self.inner.run(&psi, &r, &psi_d, &r_d, &a_d).py()?))
    }

    /// The gains (kp rad/rad, kd s, ki 1/s).
    #[getter]
    fn gains(&self) -> PyPidHeadingGains {
        PyPidHeadingGains::from(&self.inner.gains())
    }
}

/// Integral sliding-mode heading autopilot on the Nomoto model (k 1/s, t s): surface slope lam
/// (rad/s), gains k_d (1/s), k_sigma (1/s^2), boundary layer phi (rad/s), sample time h (s),
/// rudder limit max_angle (rad; None: 40 deg).
#[pyclass(module = "marine._core.course")]
struct HeadingSmc {
    inner: CoreSmc,
}

pymethods_with_getters! {
impl HeadingSmc {
    calls {
        /// Sliding variable of the last step (rad/s).
        surface: f64,
    }
    #[new]
    #[pyo3(signature = (k, t, lam, k_d, k_sigma, phi, h, max_angle = None))]
    fn new(
        #[pyo3(from_py_with = arg::k)] k: f64,
        #[pyo3(from_py_with = arg::t)] t: f64,
        #[pyo3(from_py_with = arg::lam)] lam: f64,
        #[pyo3(from_py_with = arg::k_d)] k_d: f64,
        #[pyo3(from_py_with = arg::k_sigma)] k_sigma: f64,
        #[pyo3(from_py_with = arg::phi)] phi: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::max_angle)] max_angle: Option<f64>,
    ) -> PyResult<Self> {
        let n = Nomoto::new(k, t).py()?;
        let g = HeadingSmcGains { lambda: lam, k_d, k_sigma, phi };
        Ok(Self { inner: CoreSmc::new(n, g, max_angle.unwrap_or(MAX_RUDDER), h).py()? })
    }

    /// Rudder command (rad) for heading psi (rad), rate r (rad/s) and the reference psi_d (rad),
    /// r_d (rad/s; None: 0), a_d (rad/s^2; None: 0).
    #[pyo3(signature = (psi, r, psi_d, r_d = None, a_d = None))]
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg::psi)] psi: f64,
        #[pyo3(from_py_with = arg::r)] r: f64,
        #[pyo3(from_py_with = arg::psi_d)] psi_d: f64,
        #[pyo3(from_py_with = arg::r_d)] r_d: Option<f64>,
        #[pyo3(from_py_with = arg::a_d)] a_d: Option<f64>,
    ) -> PyResult<f64> {
        Ok(self.inner.step(psi, r, &setpoint(psi_d, r_d, a_d)))
    }

    /// Batch of commands over equal-length series.
    fn run(
        &mut self,
        #[pyo3(from_py_with = arg::psi)] psi: Floats,
        #[pyo3(from_py_with = arg::r)] r: Floats,
        #[pyo3(from_py_with = arg::psi_d)] psi_d: Floats,
        #[pyo3(from_py_with = arg::r_d)] r_d: Floats,
        #[pyo3(from_py_with = arg::a_d)] a_d: Floats,
    ) -> PyResult<Out1> {
        Ok(Out1(self.inner.run(&psi, &r, &psi_d, &r_d, &a_d).py()?))
    }

    /// Closed-loop poles inside the boundary layer (1/s).
    fn boundary_layer_poles(&self) -> (f64, f64, f64) {
        let p = self.inner.boundary_layer_poles();
        (p[0], p[1], p[2])
    }
}
}

/// A zig-zag test (a frozen result): ``channels`` names, ``data`` (rows x channels),
/// ``reversal_times`` (s), ``overshoots`` (rad; first, second, ...), ``initial_turning_time``
/// (s, or None) and ``period`` (s, or None).
#[pyclass(name = "ZigZag", module = "marine._core.course", frozen, get_all)]
struct PyZigZag {
    channels: Vec<&'static str>,
    data: Py<PyArray2<f64>>,
    reversal_times: Vec<f64>,
    overshoots: Vec<f64>,
    initial_turning_time: Option<f64>,
    period: Option<f64>,
}

/// Zig-zag test (rudder delta, switch heading psi_switch, rad) of the naval vessel at speed, or
/// of a Nomoto plant (k, t) when both are given.
#[pyfunction]
#[pyo3(signature = (speed, delta, psi_switch, *, h, duration, decimate, nomoto, max_angle, max_rate, time_constant))]
fn zigzag(
    py: Python<'_>,
    #[pyo3(from_py_with = arg::speed)] speed: f64,
    #[pyo3(from_py_with = arg::delta)] delta: f64,
    #[pyo3(from_py_with = arg::psi_switch)] psi_switch: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::duration)] duration: f64,
    #[pyo3(from_py_with = arg::decimate)] decimate: usize,
    #[pyo3(from_py_with = arg::nomoto)] nomoto: Option<(f64, f64)>,
    #[pyo3(from_py_with = arg::max_angle)] max_angle: f64,
    #[pyo3(from_py_with = arg::max_rate)] max_rate: f64,
    #[pyo3(from_py_with = arg::time_constant)] time_constant: f64,
) -> PyResult<PyZigZag> {
    let mach = RudderMachinery::new(max_angle, max_rate, time_constant).py()?;
    let cfg = ZigZagConfig { delta, psi_switch, h, duration, decimate };
    let z = match nomoto {
        None => py.detach(|| course::naval_zigzag(speed, &mach, &cfg)).py()?,
        Some((k, t)) => {
            let model = Nomoto::new(k, t).py()?;
            let mut p = NomotoPlant { model, psi: 0.0, r: 0.0 };
            py.detach(|| course::zigzag(&mut p, &mach, k.signum(), &cfg)).py()?
        }
    };
    Ok(PyZigZag {
        channels: ZIGZAG_CHANNELS.to_vec(),
        data: rows_to_py2(py, z.rows, ZIGZAG_CHANNELS.len(), z.data)?.unbind(),
        reversal_times: z.reversal_times,
        overshoots: z.overshoots,
        initial_turning_time: z.initial_turning_time,
        period: z.period,
    })
}

/// The configuration of one closed-loop autopilot run (``marine_core::course::AutopilotConfig``),
/// SI units and radians, every field given: :func:`marine.autopilot.core_config` builds it from a
/// validated scenario (which holds the defaults). ``plant`` ``"naval"`` | ``"nomoto"`` (``nomoto_k``
/// 1/s, ``nomoto_t`` s); ``controller`` ``"pid"`` (``w_n`` rad/s, ``zeta``, ``integral_ratio``) |
/// ``"smc"`` (``smc_lambda`` rad/s, ``smc_k_d`` 1/s, ``smc_k_sigma`` 1/s^2, ``smc_phi`` rad/s);
/// ``filter`` ``"none"`` | ``"notch"`` | ``"adaptive_notch"`` (``notch_zeta``, ``t_lp`` s) | ``"ekf"``
/// (``ekf_lambda``, ``ekf_q_r``, ``ekf_q_b``); reference model ``ref_w`` rad/s, ``ref_zeta``,
/// ``r_max`` rad/s, ``a_max`` rad/s^2; ``changes`` [(time s, heading rad)]; sea ``hs`` m, ``t1`` s,
/// ``chi`` rad, ``yaw_rao`` rad/rad, ``n_components`` on [``w_min``, ``w_max``] rad/s,
/// ``roll_waves``; compass ``compass_sigma`` rad every ``compass_every`` steps; rudder
/// ``max_angle`` rad, ``max_rate`` rad/s, ``time_constant`` s; ``h``, ``duration``, ``t_metrics``
/// s; ``decimate`` (0: no series).
#[pyclass(name = "AutopilotSpec", module = "marine._core.course", frozen)]
struct PyAutopilotSpec {
    inner: AutopilotConfig,
}

#[pymethods]
impl PyAutopilotSpec {
    #[new]
    #[pyo3(signature = (*, plant, nomoto_k, nomoto_t, speed, controller, w_n, zeta, integral_ratio, smc_lambda,
                        smc_k_d, smc_k_sigma, smc_phi, filter, notch_zeta, t_lp, ekf_lambda, ekf_q_r, ekf_q_b, ref_w,
                        ref_zeta, r_max, a_max, changes, hs, t1, chi, yaw_rao, n_components, w_min, w_max,
                        roll_waves, compass_sigma, compass_every, max_angle, max_rate, time_constant, h, duration,
                        t_metrics, decimate))]
    fn new(
        #[pyo3(from_py_with = arg::plant)] plant: String,
        #[pyo3(from_py_with = arg::nomoto_k)] nomoto_k: f64,
        #[pyo3(from_py_with = arg::nomoto_t)] nomoto_t: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::controller)] controller: String,
        #[pyo3(from_py_with = arg::w_n)] w_n: f64,
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = arg::integral_ratio)] integral_ratio: f64,
        #[pyo3(from_py_with = arg::smc_lambda)] smc_lambda: f64,
        #[pyo3(from_py_with = arg::smc_k_d)] smc_k_d: f64,
        #[pyo3(from_py_with = arg::smc_k_sigma)] smc_k_sigma: f64,
        #[pyo3(from_py_with = arg::smc_phi)] smc_phi: f64,
        #[pyo3(from_py_with = arg::filter)] filter: String,
        #[pyo3(from_py_with = arg::notch_zeta)] notch_zeta: f64,
        #[pyo3(from_py_with = arg::t_lp)] t_lp: f64,
        #[pyo3(from_py_with = arg::ekf_lambda)] ekf_lambda: f64,
        #[pyo3(from_py_with = arg::ekf_q_r)] ekf_q_r: f64,
        #[pyo3(from_py_with = arg::ekf_q_b)] ekf_q_b: f64,
        #[pyo3(from_py_with = arg::ref_w)] ref_w: f64,
        #[pyo3(from_py_with = arg::ref_zeta)] ref_zeta: f64,
        #[pyo3(from_py_with = arg::r_max)] r_max: f64,
        #[pyo3(from_py_with = arg::a_max)] a_max: f64,
        #[pyo3(from_py_with = arg::changes)] changes: Vec<(f64, f64)>,
        #[pyo3(from_py_with = arg::hs)] hs: f64,
        #[pyo3(from_py_with = arg::t1)] t1: f64,
        #[pyo3(from_py_with = arg::chi)] chi: f64,
        #[pyo3(from_py_with = arg::yaw_rao)] yaw_rao: f64,
        #[pyo3(from_py_with = arg::n_components)] n_components: usize,
        #[pyo3(from_py_with = arg::w_min)] w_min: f64,
        #[pyo3(from_py_with = arg::w_max)] w_max: f64,
        #[pyo3(from_py_with = arg::roll_waves)] roll_waves: bool,
        #[pyo3(from_py_with = arg::compass_sigma)] compass_sigma: f64,
        #[pyo3(from_py_with = arg::compass_every)] compass_every: usize,
        #[pyo3(from_py_with = arg::max_angle)] max_angle: f64,
        #[pyo3(from_py_with = arg::max_rate)] max_rate: f64,
        #[pyo3(from_py_with = arg::time_constant)] time_constant: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::duration)] duration: f64,
        #[pyo3(from_py_with = arg::t_metrics)] t_metrics: f64,
        #[pyo3(from_py_with = arg::decimate)] decimate: usize,
    ) -> PyResult<Self> {
        let plant = PlantKind::parse(&plant, nomoto_k, nomoto_t).py()?;
        let smc = HeadingSmcGains { lambda: smc_lambda, k_d: smc_k_d, k_sigma: smc_k_sigma, phi: smc_phi };
        let controller = ControllerKind::parse(&controller, w_n, zeta, integral_ratio, smc).py()?;
        let filter = FilterKind::parse(&filter, notch_zeta, t_lp, ekf_lambda, [ekf_q_r, ekf_q_b]).py()?;
        let inner = AutopilotConfig {
            plant,
            speed,
            controller,
            filter,
            reference: [ref_w, ref_zeta, r_max, a_max],
            changes,
            hs,
            t1,
            chi,
            yaw_rao,
            n_components,
            w_band: [w_min, w_max],
            roll_waves,
            compass_sigma,
            compass_every,
            machinery: RudderMachinery::new(max_angle, max_rate, time_constant).py()?,
            h,
            duration,
            t_metrics,
            decimate,
        };
        Ok(Self { inner })
    }
}

crate::convert::f64_record! {
    /// Metrics of one autopilot run over ``t >= t_metrics`` (``marine_core::course::AutopilotMetrics``):
    /// ``rms_heading_error``, ``rms_rudder``, ``max_rudder``, ``rms_estimate_error``, ``std_psi_w``,
    /// ``course_change_overshoot`` (rad), ``rms_rudder_rate``, ``omega_e_peak``, ``omega_hat_final``
    /// (rad/s), ``nomoto_k`` (1/s), ``nomoto_t`` (s).
    PyAutopilotMetrics = "AutopilotMetrics" in "marine._core.course" from marine_core::course::AutopilotMetrics {
        rms_heading_error, rms_rudder, rms_rudder_rate, max_rudder, rms_estimate_error, std_psi_w,
        course_change_overshoot, omega_e_peak, omega_hat_final, nomoto_k, nomoto_t,
    }
}

/// One autopilot run: its ``metrics``, the ``channels`` names and the ``series`` (rows x channels;
/// 0 rows when ``decimate`` = 0).
#[pyclass(name = "AutopilotRun", module = "marine._core.course", frozen, get_all)]
struct PyAutopilotRun {
    metrics: Py<PyAutopilotMetrics>,
    channels: Vec<&'static str>,
    series: Py<PyArray2<f64>>,
}

fn run_out(py: Python<'_>, r: AutopilotRun) -> PyResult<PyAutopilotRun> {
    Ok(PyAutopilotRun {
        metrics: Py::new(py, PyAutopilotMetrics::from(&r.metrics))?,
        channels: AUTOPILOT_CHANNELS.to_vec(),
        series: rows_to_py2(py, r.rows, AUTOPILOT_CHANNELS.len(), r.data)?.unbind(),
    })
}

/// One closed-loop autopilot run of `spec` with `seed`.
#[pyfunction]
fn autopilot_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::spec)] spec: PyRef<'py, PyAutopilotSpec>,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
) -> PyResult<PyAutopilotRun> {
    let cfg = spec.inner.clone();
    let r = crate::parallel::detach_interruptible(py, move || course::autopilot_run(&cfg, seed))?.py()?;
    run_out(py, r)
}

/// A batch of runs on `threads` threads (results in input order, thread-count independent).
#[pyfunction]
fn autopilot_batch<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::specs)] specs: Vec<PyRef<'py, PyAutopilotSpec>>,
    #[pyo3(from_py_with = arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
) -> PyResult<Vec<PyAutopilotRun>> {
    if specs.len() > 1_000_000 {
        return Err(config_err("specs", specs.len(), "at most 1e6 runs per batch"));
    }
    let cfgs: Vec<AutopilotConfig> = specs.iter().map(|s| s.inner.clone()).collect();
    let runs = crate::parallel::detach_interruptible(py, || course::autopilot_batch(&cfgs, &seeds, threads))?.py()?;
    runs.into_iter().map(|r| run_out(py, r)).collect()
}

crate::convert::register! {
    PyNomoto, PyPidHeadingGains, fn nomoto_from_naval, fn pid_heading_gains, fn zigzag, fn autopilot_run,
    fn autopilot_batch, HeadingReference, PidHeading, HeadingSmc, PyAutopilotSpec, PyAutopilotMetrics, PyAutopilotRun,
    PyZigZag
}
