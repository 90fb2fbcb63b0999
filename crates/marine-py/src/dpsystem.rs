//! Bindings of `marine_core::dpsystem`: a whole DP loop (reference -> estimator -> law ->
//! allocation) stepped from Python, one system (`DpLoop`) or N systems held in numpy arrays
//! (`DpLoopBatch`). Both are built by the core's one builder `DpSystem::build`; the per-step
//! path reuses one `Measurements`, one `Commands` and the output arrays made at construction.

use marine_core::actuator::{ThrusterBank, ThrusterSpec};
use marine_core::alloc::QpSolver;
use marine_core::dpsystem::{AllocSpec, DpLog, DpSystem, DpSystemSpec, EkfSpec, EstimatorSpec, LawSpec, ReferenceSpec};
use marine_core::error::{MarineError, Result as CoreResult};
use marine_core::fdi::FdiChainConfig;
use marine_core::sim::{Commands, Controller, Measurements};
use marine_core::studies::fdi_campaign::CampaignSpec;
use marine_core::studies::{dp_cs3, dp_fullscale, fdi_campaign};
use marine_core::vessel::Vessel3;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::control::Pid;
use crate::convert::{Fast3, arg};
use crate::errors::{IntoPyResult, config_err};
use crate::studies::dp_cs3::{Cs3Args, cs3_options};
use crate::studies::fdi_campaign::{PyCampaignSpec, PyFdiDesign};
use crate::vessel::{PyThrusters, PyVessel3};

/// What a system reads from the measurements (by its estimator).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Feed {
    /// True LF pose and velocity (`eta`, `nu`).
    State,
    /// Measured pose (`eta_m`) through the low-pass.
    Measured,
    /// Measured pose and freshness flags (`eta_m`, `eta_new`) into the EKF.
    Ekf,
}

impl Feed {
    fn of(spec: &DpSystemSpec) -> Self {
        match spec.estimator {
            EstimatorSpec::State => Self::State,
            EstimatorSpec::LowPass { .. } => Self::Measured,
            EstimatorSpec::Ekf(_) => Self::Ekf,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::State => "'state'",
            Self::Measured => "'measured'",
            Self::Ekf => "'ekf'",
        }
    }
}

/// The FDI supervisor of a fault-campaign loop (`studies::fdi_campaign::FdiSupervisor`): its
/// campaign, CUSUM design, fault onset (s; classifies alarms as false) and reconfiguration switch.
#[derive(Clone)]
struct FdiRecipe {
    campaign: CampaignSpec,
    design: FdiChainConfig,
    t_fault: f64,
    reconfigure: bool,
}

/// The recipe of a loop: spec, design vessel and the thrusters the allocation sees, and the
/// optional FDI supervisor.
#[derive(Clone)]
struct Recipe {
    spec: DpSystemSpec,
    vessel: Vessel3,
    thrusters: Vec<ThrusterSpec>,
    fdi: Option<FdiRecipe>,
}

impl Recipe {
    /// The system; `t_fault` replaces the FDI supervisor's fault onset (a batch's per-system one).
    fn build(&self, t_fault: Option<f64>) -> CoreResult<DpSystem> {
        let mut sys = DpSystem::build(&self.spec, &self.vessel, &self.thrusters)?;
        if let Some(f) = &self.fdi {
            let onset = t_fault.unwrap_or(f.t_fault);
            let sup = fdi_campaign::FdiSupervisor::new(&f.campaign, &f.design, onset, f.reconfigure)?;
            sys.set_supervisor(Box::new(sup));
        }
        Ok(sys)
    }
}

/// One system with its reused measurement and command buffers.
struct Slot {
    sys: DpSystem,
    meas: Measurements,
    cmd: Commands,
}

impl Slot {
    fn new(r: &Recipe, t_fault: Option<f64>) -> CoreResult<Self> {
        let n = r.thrusters.len();
        let alpha0: Vec<f64> = r.thrusters.iter().map(|s| s.alpha0).collect();
        Ok(Self {
            sys: r.build(t_fault)?,
            meas: Measurements {
                t: 0.0,
                eta_m: Vector3::zeros(),
                eta_new: [false; 3],
                nu_m: Vector3::zeros(),
                nu_new: [false; 3],
                eta: Vector3::zeros(),
                nu: Vector3::zeros(),
                eta_ref: Vector3::zeros(),
                thrust: vec![0.0; n],
                alpha: alpha0.clone(),
            },
            cmd: Commands { thrust: vec![0.0; n], alpha: alpha0 },
        })
    }

    /// One control sample `k` at `t` (default `k h`); `pose` is `eta` (state feedback) or
    /// `eta_m`; `nu_m` the measured velocity (a supervisor's input).
    fn step(
        &mut self,
        k: u64,
        h: f64,
        t: Option<f64>,
        eta_ref: [f64; 3],
        pose: [f64; 3],
        nu: [f64; 3],
        nu_m: [f64; 3],
        eta_new: [bool; 3],
    ) -> CoreResult<()> {
        let m = &mut self.meas;
        m.t = t.unwrap_or(k as f64 * h);
        m.eta_ref = Vector3::from(eta_ref);
        m.eta = Vector3::from(pose);
        m.eta_m = m.eta;
        m.nu = Vector3::from(nu);
        m.nu_m = Vector3::from(nu_m);
        m.eta_new = eta_new;
        self.sys.step(k, m.t, m, &mut self.cmd)?;
        let tau = self.sys.demand();
        if let Some(x) = tau.iter().chain(&self.cmd.thrust).chain(&self.cmd.alpha).find(|x| !x.is_finite()) {
            return Err(MarineError::numerical(
                "DpLoop.step",
                format!(
                    "non-finite command ({x}) at sample {k}: tau {:?}, thrust {:?}",
                    tau.as_slice(),
                    self.cmd.thrust
                ),
            ));
        }
        Ok(())
    }
}

fn builtin_bank(name: &str) -> PyResult<ThrusterBank> {
    match name {
        "supply" => ThrusterBank::supply().py(),
        "osv" => ThrusterBank::osv().py(),
        "cybership3" | "cs3" => ThrusterBank::cybership3().py(),
        other => Err(config_err("vessel", other, "one of 'supply', 'osv', 'cybership3' or a Vessel3")),
    }
}

/// The EKF's WF model and measurement variances given as `ekf_wave = (w0, lambda, wf_std)` and
/// `ekf_r` (the full-scale rules of `ekf_for_vessel` with them), else those of the sea `hs`.
struct EkfTuning {
    hs: f64,
    wave: Option<(f64, f64, [f64; 3])>,
    r: Option<[f64; 3]>,
}

impl EkfTuning {
    fn spec(&self) -> PyResult<EkfSpec> {
        let hs = self.hs;
        if !(hs.is_finite() && hs >= 0.0) {
            return Err(config_err("hs", hs, "a significant wave height >= 0 m"));
        }
        let base = dp_fullscale::ekf_spec(hs);
        let EkfSpec::Scaled { mut w0, mut lambda, mut wf_std, mut r } = base else { return Ok(base) };
        if let Some((w, l, std)) = self.wave {
            if !(w.is_finite() && w > 0.0) {
                return Err(config_err("ekf_wave[0]", w, "a WF natural frequency w0 > 0 rad/s"));
            }
            if !(l.is_finite() && l > 0.0) {
                return Err(config_err("ekf_wave[1]", l, "a WF relative damping lambda > 0"));
            }
            if let Some(i) = std.iter().position(|s| !(s.is_finite() && *s >= 0.0)) {
                return Err(config_err(&format!("ekf_wave[2][{i}]"), std[i], "a stationary WF std >= 0 (m, m, rad)"));
            }
            (w0, lambda, wf_std) = (w, l, Vector3::from(std));
        }
        if let Some(v) = self.r {
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(config_err(&format!("ekf_r[{i}]"), v[i], "a measurement variance > 0 (m^2, m^2, rad^2)"));
            }
            r = Vector3::from(v);
        }
        Ok(EkfSpec::Scaled { w0, lambda, wf_std, r })
    }
}

fn estimator_spec(name: &str, filter_time_constant: f64, ekf: &EkfTuning) -> PyResult<EstimatorSpec> {
    match name {
        "state" => Ok(EstimatorSpec::State),
        "measured" => {
            marine_core::dpsystem::LowPass::new(filter_time_constant, 1.0).py()?;
            Ok(EstimatorSpec::LowPass { time_constant: filter_time_constant })
        }
        "ekf" => Ok(EstimatorSpec::Ekf(ekf.spec()?)),
        other => Err(config_err("estimator", other, "'state', 'measured' or 'ekf'")),
    }
}

fn allocation_spec(name: &str, solver: QpSolver) -> PyResult<AllocSpec> {
    let mut a = dp_cs3::allocation_spec(name).py()?;
    if let AllocSpec::Qp { solver: s, .. } | AllocSpec::FixedQp { solver: s, .. } = &mut a {
        *s = solver;
    }
    Ok(a)
}

type Out1<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);
type Out2<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// A whole DP loop stepped from Python: reference filter (optional) -> estimator (state
/// feedback, low-passed measurements or the wave-filtering EKF) -> law (PID or DTVSC) ->
/// thrust allocation (pinv, static, dynamic, qp or fixed_qp), assembled by the core's
/// ``DpSystem::build`` exactly as ``simulate`` and the ``dp_study`` kind assemble theirs.
///
/// ``step`` returns ``(tau, thrust, alpha)``: the force demand (body, N, N, N m) and the thrust
/// (N) and azimuth (rad) command per thruster. The three arrays are made once and overwritten
/// by every step (copy what you keep).
///
/// Constructor arguments
/// ---------------------
/// vessel : str or Vessel3
///     A built-in name ("supply", "osv", "cybership3": its own thruster bank by default) or a
///     design model (then ``thrusters`` is needed).
/// thrusters : Thrusters, optional
///     The thrusters the allocation sees.
/// control_dt : float
///     Control (and EKF) sample time, s (> 0).
/// law : str or Pid
///     "pid" or "dtvsc" (the vessel-scaled rules of the full-scale study) or a ``Pid`` (its gains
///     and form, and its feedback as the default estimator).
/// estimator : {"state", "measured", "ekf"}, optional
///     True LF state, low-passed measurements (``filter_time_constant``, s; None:
///     ``LowPass::DEFAULT_TIME_CONSTANT``, 10 s) or the 15-state wave-filtering EKF (full-scale
///     tuning for the sea of significant height ``hs``, m; None: ``FullScaleOptions::new``'s 2 m).
/// allocation : {"pinv", "static", "dynamic", "qp", "fixed_qp", "reconfig"}, optional
///     Thrust allocation (None: "pinv"); "qp" solved by ``qp_solver`` ("active_set", None, or
///     "clarabel"); "reconfig" the bank c0..c6 of eq (4.63) over six fixed-direction thrusters (c0
///     without a supervisor).
/// reference_omega : float, optional
///     Natural frequency of a critically damped reference filter, rad/s (None: the set-point).
/// ekf_wave : (float, float, sequence of 3 floats), optional
///     The EKF's WF model ``(w0 rad/s, lambda, stationary WF std [m, m, rad])`` instead of that
///     of ``hs`` (the full-scale rules scaled with the vessel's inertia keep the rest).
/// ekf_r : sequence of 3 floats, optional
///     The EKF's measurement variances (m^2, m^2, rad^2) instead of the full-scale sensors'.
///
/// Examples
/// --------
/// >>> from marine.dp import DpLoop
/// >>> dp = DpLoop("supply", control_dt=0.5, law="pid")
/// >>> tau, thrust, alpha = dp.step([0.0, 0.0, 0.0], eta=[1.0, 0.0, 0.0], nu=[0.0, 0.0, 0.0])
/// >>> bool(tau[0] < 0.0), thrust.shape
/// (True, (6,))
#[pyclass(module = "marine._core.dpsystem", name = "DpLoop")]
pub struct PyDpLoop {
    recipe: Recipe,
    feed: Feed,
    slot: Slot,
    k: u64,
    /// One float64 buffer `[tau (3), thrust (n), alpha (n)]` (one borrow per step) and the three
    /// views of it that `step` returns.
    buf: Py<PyArray1<f64>>,
    out: (Py<PyArray1<f64>>, Py<PyArray1<f64>>, Py<PyArray1<f64>>),
}

impl PyDpLoop {
    /// The loop's DP-system spec (what `simulate` and `DpJob` build for their own vessel and bank).
    pub(crate) fn spec(&self) -> &DpSystemSpec {
        &self.recipe.spec
    }

    fn from_recipe(py: Python<'_>, recipe: Recipe) -> PyResult<Self> {
        let slot = Slot::new(&recipe, None).py()?;
        let n = recipe.thrusters.len();
        let buf = PyArray1::<f64>::zeros(py, 3 + 2 * n, false);
        let view = |a: usize, b: usize| -> PyResult<Py<PyArray1<f64>>> {
            let v = buf.get_item(pyo3::types::PySlice::new(py, a as isize, b as isize, 1))?;
            Ok(v.cast_into::<PyArray1<f64>>()?.unbind())
        };
        let out = (view(0, 3)?, view(3, 3 + n)?, view(3 + n, 3 + 2 * n)?);
        let me = Self { feed: Feed::of(&recipe.spec), recipe, slot, k: 0, buf: buf.unbind(), out };
        me.write_out(py, &[0.0; 3])?;
        Ok(me)
    }

    /// Copies `tau` and the slot's commands into the output buffer (one borrow).
    fn write_out(&self, py: Python<'_>, tau: &[f64]) -> PyResult<()> {
        let n = self.slot.cmd.thrust.len();
        let b = self.buf.bind(py);
        let mut w = b.try_readwrite().map_err(|e| config_err("DpLoop output", e, "output arrays not held borrowed"))?;
        let s = w.as_slice_mut().map_err(|e| config_err("DpLoop output", e, "a contiguous output buffer"))?;
        s[..3].copy_from_slice(tau);
        s[3..3 + n].copy_from_slice(&self.slot.cmd.thrust);
        s[3 + n..].copy_from_slice(&self.slot.cmd.alpha);
        Ok(())
    }
}

/// Reads the pose, velocity and flags a system of `feed` needs (named errors for missing ones).
fn needed(
    feed: Feed,
    eta: Option<Fast3>,
    nu: Option<Fast3>,
    eta_m: Option<Fast3>,
    eta_new: Option<[bool; 3]>,
) -> PyResult<([f64; 3], [f64; 3], [bool; 3])> {
    let missing = |f: &str, what: &str| config_err(f, "None", &format!("{what} for estimator {}", feed.name()));
    match feed {
        Feed::State => {
            let e = eta.ok_or_else(|| missing("eta", "the true LF pose [N, E, psi] (m, m, rad)"))?;
            let n = nu.ok_or_else(|| missing("nu", "the true body velocity [u, v, r] (m/s, m/s, rad/s)"))?;
            Ok((e.0, n.0, [false; 3]))
        }
        Feed::Measured | Feed::Ekf => {
            let e = eta_m.ok_or_else(|| missing("eta_m", "the measured pose [N, E, psi] (m, m, rad)"))?;
            Ok((e.0, [0.0; 3], eta_new.unwrap_or([true; 3])))
        }
    }
}

#[pymethods]
impl PyDpLoop {
    #[new]
    #[pyo3(signature = (vessel, thrusters = None, *, control_dt, law = None, estimator = None, allocation = None,
                        reference_omega = None, qp_solver = None, filter_time_constant = None, hs = None,
                        ekf_wave = None, ekf_r = None))]
    fn new(
        py: Python<'_>,
        vessel: &Bound<'_, PyAny>,
        thrusters: Option<&PyThrusters>,
        #[pyo3(from_py_with = arg::control_dt)] control_dt: f64,
        law: Option<&Bound<'_, PyAny>>,
        estimator: Option<&str>,
        allocation: Option<&str>,
        #[pyo3(from_py_with = arg::reference_omega)] reference_omega: Option<f64>,
        qp_solver: Option<&str>,
        #[pyo3(from_py_with = arg::filter_time_constant)] filter_time_constant: Option<f64>,
        #[pyo3(from_py_with = arg::hs)] hs: Option<f64>,
        #[pyo3(from_py_with = arg::ekf_wave)] ekf_wave: Option<(f64, f64, [f64; 3])>,
        #[pyo3(from_py_with = arg::ekf_r)] ekf_r: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let (v, bank) = if let Ok(name) = vessel.extract::<String>() {
            let v = Vessel3::by_name(&name).map_err(|_| {
                config_err("vessel", format!("{name:?}"), "one of 'supply', 'osv', 'cybership3' or a Vessel3")
            })?;
            (
                v,
                match thrusters {
                    Some(t) => t.inner.clone(),
                    None => builtin_bank(&name)?,
                },
            )
        } else if let Ok(pv) = vessel.cast::<PyVessel3>() {
            let t = thrusters.ok_or_else(|| {
                config_err("thrusters", "None", "a Thrusters bank (needed with a Vessel3; built-in names have one)")
            })?;
            (pv.borrow().inner.clone(), t.inner.clone())
        } else {
            return Err(config_err(
                "vessel",
                "an object that is neither a str nor a Vessel3",
                "a built-in name or a Vessel3",
            ));
        };
        let solver = qp_solver.map_or(Ok(QpSolver::default()), |s| QpSolver::parse("qp_solver", s)).py()?;
        let filter_time_constant =
            filter_time_constant.unwrap_or(marine_core::dpsystem::LowPass::DEFAULT_TIME_CONSTANT);
        let hs = hs.unwrap_or_else(|| dp_fullscale::FullScaleOptions::new("supply", "pid", 0).hs);
        let (law, default_est) = match law {
            None => return Err(config_err("law", "None", "'pid', 'dtvsc' or a marine.dp.Pid")),
            Some(l) => {
                if let Ok(pid) = l.cast::<Pid>() {
                    let spec = crate::sim::pid_system(&pid.borrow(), control_dt)?;
                    (spec.law, Some(spec.estimator))
                } else if let Ok(name) = l.extract::<String>() {
                    (dp_fullscale::law_spec(&v, &name).py()?, None)
                } else {
                    return Err(config_err(
                        "law",
                        "an object that is neither a str nor a Pid",
                        "'pid', 'dtvsc' or a marine.dp.Pid",
                    ));
                }
            }
        };
        let est = match (estimator, default_est) {
            (Some(e), _) => estimator_spec(e, filter_time_constant, &EkfTuning { hs, wave: ekf_wave, r: ekf_r })?,
            (None, Some(e)) => e,
            (None, None) => EstimatorSpec::State,
        };
        let reference = match reference_omega {
            None => None,
            Some(w) if w.is_finite() && w > 0.0 => Some(ReferenceSpec::uniform(w)),
            Some(w) => return Err(config_err("reference_omega", w, "None or a natural frequency > 0 rad/s")),
        };
        let log = if matches!(law, LawSpec::Pid { form: marine_core::control::PidForm::Body { .. }, .. }) {
            DpLog::Demand
        } else {
            DpLog::Full
        };
        let spec = DpSystemSpec {
            estimator: est,
            law,
            allocation: allocation_spec(allocation.unwrap_or("pinv"), solver)?,
            reference,
            h: control_dt,
            log,
        };
        Self::from_recipe(py, Recipe { spec, vessel: v, thrusters: bank.specs().to_vec(), fdi: None })
    }

    /// The DP loop of a CyberShip 3 case-study run (``run_cs3_case``, scenario kind ``dp_study``),
    /// built from the same options: stepping it on that run's logged measurements reproduces the
    /// run's logged commands. Every ``None`` takes the value ``run_cs3_case`` takes (``Cs3Options``,
    /// ``DtvscDesign::default()``: gains "designed", omega_v 1 rad/s, surface_root 0, omega_i
    /// 0.01 rad/s; setting "extension"; qp_solver "active_set").
    #[staticmethod]
    #[pyo3(signature = (case, law, *, estimator = None, allocation = None, control_dt = None, gains = None,
                        omega_v = None, surface_root = None, omega_i = None, setting = None, qp_solver = None))]
    fn cs3_case(
        py: Python<'_>,
        #[pyo3(from_py_with = arg::case)] case: u8,
        law: &str,
        estimator: Option<&str>,
        allocation: Option<&str>,
        #[pyo3(from_py_with = arg::control_dt)] control_dt: Option<f64>,
        gains: Option<&str>,
        #[pyo3(from_py_with = arg::omega_v)] omega_v: Option<f64>,
        #[pyo3(from_py_with = arg::surface_root)] surface_root: Option<f64>,
        #[pyo3(from_py_with = arg::omega_i)] omega_i: Option<f64>,
        setting: Option<&str>,
        qp_solver: Option<&str>,
    ) -> PyResult<Self> {
        let a =
            Cs3Args { estimator, allocation, control_dt, gains, omega_v, surface_root, omega_i, setting, qp_solver };
        let opts = cs3_options(case, law, 0, &a)?;
        let spec = opts.system_spec().py()?;
        let bank = opts.bank().py()?;
        Self::from_recipe(
            py,
            Recipe { spec, vessel: Vessel3::cybership3().py()?, thrusters: bank.specs().to_vec(), fdi: None },
        )
    }

    /// The fault-tolerant DP loop of a fault-campaign run (``marine.fdi.campaign_run``, scenario
    /// kind ``fdi_campaign``): EKF -> DTVSC or PID -> the reconfiguration bank c0..c6 of eq (4.63)
    /// of the supply vessel's six thrusters, with the FDI chain of thesis Ch. 4 as its supervisor
    /// (``studies::fdi_campaign::FdiSupervisor``), built from the same ``spec`` (a
    /// ``studies.CampaignSpec``, e.g. ``marine.fdi.campaign_spec(d)`` of a spec dict; None:
    /// ``CampaignSpec::default()``) and CUSUM ``design`` (a ``studies.FdiDesign``, e.g.
    /// ``marine.fdi.design_of(d)`` of a design dict; None: designed here from the
    /// spec's calibration runs). ``t_fault`` (s) only classifies alarms as false
    /// (``inf``, None: a fault-free run); ``reconfigure = False`` keeps c0 (None: True). ``step`` then needs
    /// ``eta_m``, ``eta_new``, the measured velocity ``nu_m`` and the run's sample time ``t``:
    /// stepping it on a campaign run's logged measurements reproduces the run's commands, and
    /// ``log()`` holds the supervisor's channels after the force demand.
    #[staticmethod]
    #[pyo3(signature = (spec = None, design = None, *, t_fault = None, reconfigure = None))]
    fn fdi_campaign(
        py: Python<'_>,
        #[pyo3(from_py_with = arg::spec)] spec: Option<PyRef<'_, PyCampaignSpec>>,
        #[pyo3(from_py_with = arg::design)] design: Option<PyRef<'_, PyFdiDesign>>,
        #[pyo3(from_py_with = arg::t_fault)] t_fault: Option<f64>,
        reconfigure: Option<bool>,
    ) -> PyResult<Self> {
        let (t_fault, reconfigure) = (t_fault.unwrap_or(f64::INFINITY), reconfigure.unwrap_or(true));
        let campaign = crate::studies::fdi_campaign::spec_of(spec);
        if t_fault.is_nan() {
            return Err(config_err("t_fault", t_fault, "a fault onset in s (inf: a fault-free run)"));
        }
        let design = match design {
            Some(d) => d.inner.clone(),
            None => crate::parallel::detach_interruptible(py, || fdi_campaign::design_fdi(&campaign, 1))?.py()?,
        };
        let bank = ThrusterBank::supply().py()?;
        let recipe = Recipe {
            spec: fdi_campaign::system_spec(&campaign),
            vessel: Vessel3::supply().py()?,
            thrusters: bank.specs().to_vec(),
            fdi: Some(FdiRecipe { campaign, design, t_fault, reconfigure }),
        };
        Self::from_recipe(py, recipe)
    }

    /// One control sample: the set-point ``eta_ref`` [N, E, psi] (m, m, rad) and what the
    /// estimator reads: ``eta`` and ``nu`` (true LF pose and body velocity; estimator
    /// ``'state'``) or ``eta_m`` (measured pose; ``'measured'`` and ``'ekf'``) with ``eta_new``
    /// (which of its entries are fresh since the last sample; default all); ``nu_m`` (measured
    /// body velocity, m/s, m/s, rad/s; needed by an FDI supervisor) and ``t`` (the sample's time,
    /// s; default ``samples * control_dt``). Arguments the loop does not read are ignored.
    /// Returns the reused ``(tau, thrust, alpha)`` arrays.
    #[pyo3(signature = (eta_ref, eta = None, nu = None, eta_m = None, eta_new = None, nu_m = None, t = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::eta_ref)] eta_ref: Fast3,
        #[pyo3(from_py_with = arg::eta)] eta: Option<Fast3>,
        #[pyo3(from_py_with = arg::nu)] nu: Option<Fast3>,
        #[pyo3(from_py_with = arg::eta_m)] eta_m: Option<Fast3>,
        #[pyo3(from_py_with = arg::eta_new)] eta_new: Option<[bool; 3]>,
        #[pyo3(from_py_with = arg::nu_m)] nu_m: Option<Fast3>,
        #[pyo3(from_py_with = arg::t)] t: Option<f64>,
    ) -> PyResult<Out1<'py>> {
        let (pose, nu, flags) = needed(self.feed, eta, nu, eta_m, eta_new)?;
        let nu_m = match (&self.recipe.fdi, nu_m) {
            (_, Some(v)) => v.0,
            (Some(_), None) => {
                return Err(config_err(
                    "nu_m",
                    "None",
                    "the measured body velocity [u, v, r] (m/s, m/s, rad/s) for the FDI supervisor",
                ));
            }
            (None, None) => [0.0; 3],
        };
        if let Some(t) = t
            && !t.is_finite()
        {
            return Err(config_err("t", t, "a finite sample time in s"));
        }
        self.slot.step(self.k, self.recipe.spec.h, t, eta_ref.0, pose, nu, nu_m, flags).py()?;
        self.k += 1;
        self.write_out(py, self.slot.sys.demand().as_slice())?;
        Ok((self.out.0.bind(py).clone(), self.out.1.bind(py).clone(), self.out.2.bind(py).clone()))
    }

    /// Back to the state after construction (rebuilt from its spec: filters, integrators,
    /// allocator and sample counter).
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        self.slot = Slot::new(&self.recipe, None).py()?;
        self.k = 0;
        self.write_out(py, &[0.0; 3])
    }

    /// Control sample time, s.
    #[getter]
    fn control_dt(&self) -> f64 {
        self.recipe.spec.h
    }

    /// Number of thrusters.
    #[getter]
    pub(crate) fn n_thrusters(&self) -> usize {
        self.recipe.thrusters.len()
    }

    /// Control samples stepped since construction or the last reset.
    #[getter]
    fn samples(&self) -> u64 {
        self.k
    }

    /// What ``step`` reads: ``'state'`` (eta, nu), ``'measured'`` or ``'ekf'`` (eta_m, eta_new).
    #[getter]
    fn estimator(&self) -> &'static str {
        match self.feed {
            Feed::State => "state",
            Feed::Measured => "measured",
            Feed::Ekf => "ekf",
        }
    }

    /// Names of the system's log channels (``log()`` order).
    fn log_names(&self) -> Vec<String> {
        self.slot.sys.log_names().to_vec()
    }

    /// The system's log channels after the last step (NaN where a channel has no value yet: the
    /// FDI supervisor's ``stall_estimate`` before a stall is estimated).
    fn log<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut v = vec![0.0; self.slot.sys.log_names().len()];
        self.slot.sys.log(&mut v);
        crate::convert::to_py1_nan(py, v)
    }

    fn __repr__(&self) -> String {
        format!(
            "DpLoop(estimator={:?}, allocation={:?}, control_dt={}, thrusters={})",
            self.estimator(),
            self.recipe.spec.allocation.name(),
            self.recipe.spec.h,
            self.recipe.thrusters.len()
        )
    }
}

/// N copies of one :class:`DpLoop` stepped together, their measurements and commands in numpy
/// arrays (the Monte Carlo and reinforcement-learning use case). Each system is the loop's own
/// (built fresh by ``DpSystem::build``); one ``step`` advances all N by one control sample with
/// the GIL released, on ``threads`` threads (None: 1). The systems are independent, so the result is
/// bit-identical whatever the thread count and equals N single loops stepped alike.
///
/// A loop with the FDI supervisor (``DpLoop.fdi_campaign``) gives N fault-tolerant loops, each
/// with its own supervisor: ``t_fault`` (N onsets, s; default the loop's) classifies each
/// system's alarms, ``step`` then needs ``nu_m`` and ``log()`` holds every system's channels.
#[pyclass(module = "marine._core.dpsystem", name = "DpLoopBatch")]
pub struct PyDpLoopBatch {
    recipe: Recipe,
    /// Per-system fault onsets of the FDI supervisors (None: the recipe's).
    t_fault: Option<Vec<f64>>,
    feed: Feed,
    slots: Vec<Slot>,
    k: u64,
    pool: Option<rayon::ThreadPool>,
    out: (Py<PyArray2<f64>>, Py<PyArray2<f64>>, Py<PyArray2<f64>>),
}

fn rows<'a>(name: &str, a: &'a PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<&'a [f64]> {
    let bad = || config_err(name, format!("shape {:?}", a.shape()), &format!("shape ({n}, 3), C-contiguous float64"));
    if a.shape() != [n, 3] {
        return Err(bad());
    }
    let s = a.as_slice().map_err(|_| bad())?;
    if let Some(k) = s.iter().position(|v| !v.is_finite()) {
        return Err(config_err(&format!("{name}[{}, {}]", k / 3, k % 3), s[k], "a finite number"));
    }
    Ok(s)
}

/// N systems of `recipe`, system i's FDI onset `t_fault[i]` when given.
fn build_slots(recipe: &Recipe, t_fault: Option<&[f64]>, n: usize) -> CoreResult<Vec<Slot>> {
    (0..n).map(|i| Slot::new(recipe, t_fault.map(|t| t[i]))).collect()
}

impl PyDpLoopBatch {
    fn fill_outputs(&self, py: Python<'_>) -> PyResult<()> {
        let nt = self.recipe.thrusters.len();
        let (t, f, a) = (self.out.0.bind(py), self.out.1.bind(py), self.out.2.bind(py));
        let mut tw = t.try_readwrite().map_err(|e| config_err("DpLoopBatch output", e, "arrays not held borrowed"))?;
        let mut fw = f.try_readwrite().map_err(|e| config_err("DpLoopBatch output", e, "arrays not held borrowed"))?;
        let mut aw = a.try_readwrite().map_err(|e| config_err("DpLoopBatch output", e, "arrays not held borrowed"))?;
        let ts = tw.as_slice_mut().map_err(|e| config_err("DpLoopBatch output", e, "contiguous arrays"))?;
        let fs = fw.as_slice_mut().map_err(|e| config_err("DpLoopBatch output", e, "contiguous arrays"))?;
        let as_ = aw.as_slice_mut().map_err(|e| config_err("DpLoopBatch output", e, "contiguous arrays"))?;
        for (i, s) in self.slots.iter().enumerate() {
            let d = if self.k == 0 { Vector3::zeros() } else { s.sys.demand() };
            ts[3 * i..3 * i + 3].copy_from_slice(d.as_slice());
            fs[nt * i..nt * (i + 1)].copy_from_slice(&s.cmd.thrust);
            as_[nt * i..nt * (i + 1)].copy_from_slice(&s.cmd.alpha);
        }
        Ok(())
    }
}

#[pymethods]
impl PyDpLoopBatch {
    #[new]
    #[pyo3(signature = (dp_loop, n, *, threads = None, t_fault = None))]
    fn new(
        py: Python<'_>,
        dp_loop: PyRef<'_, PyDpLoop>,
        #[pyo3(from_py_with = arg::n)] n: usize,
        #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
        #[pyo3(from_py_with = arg::t_fault)] t_fault: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let n = marine_core::caps::count("n", n, 100_000).py()?;
        let threads = threads.unwrap_or(1);
        let pool = if threads == 1 { None } else { Some(marine_core::parallel::pool(threads).py()?) };
        let recipe = dp_loop.recipe.clone();
        if let Some(tf) = &t_fault {
            if recipe.fdi.is_none() {
                return Err(config_err("t_fault", "onsets", "None for a loop without an FDI supervisor"));
            }
            if tf.len() != n {
                return Err(config_err(
                    "t_fault",
                    format!("{} onsets", tf.len()),
                    &format!("{n} onsets (one a system)"),
                ));
            }
            if let Some(i) = tf.iter().position(|t| t.is_nan()) {
                return Err(config_err(&format!("t_fault[{i}]"), tf[i], "a fault onset in s (inf: a fault-free run)"));
            }
        }
        let nt = recipe.thrusters.len();
        marine_core::caps::elements("n", n, nt.max(3)).py()?;
        let slots = build_slots(&recipe, t_fault.as_deref(), n).py()?;
        let out = (
            PyArray2::<f64>::zeros(py, [n, 3], false).unbind(),
            PyArray2::<f64>::zeros(py, [n, nt], false).unbind(),
            PyArray2::<f64>::zeros(py, [n, nt], false).unbind(),
        );
        let b = Self { feed: dp_loop.feed, recipe, t_fault, slots, k: 0, pool, out };
        b.fill_outputs(py)?;
        Ok(b)
    }

    /// Number of systems N.
    #[getter]
    fn n(&self) -> usize {
        self.slots.len()
    }

    /// One control sample of every system: row i of ``eta_ref`` (N, 3) and of ``eta``/``nu``
    /// (estimator ``'state'``) or ``eta_m`` with ``eta_new`` (N, 3) bool (``'measured'``,
    /// ``'ekf'``; default all fresh) is system i's measurement. Returns the reused arrays
    /// ``(tau (N, 3), thrust (N, n_thrusters), alpha (N, n_thrusters))``. Inputs are checked
    /// before any system steps; an error in a system names it (the batch should then be reset).
    /// ``nu_m`` (N, 3), the measured body velocity, is read by an FDI supervisor (needed then);
    /// ``t`` is the sample's time (s, every system's; default ``k * control_dt``).
    #[pyo3(signature = (eta_ref, eta = None, nu = None, eta_m = None, eta_new = None, nu_m = None, t = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::eta_ref)] eta_ref: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::eta)] eta: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::nu)] nu: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::eta_m)] eta_m: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::eta_new)] eta_new: Option<PyReadonlyArray2<'py, bool>>,
        #[pyo3(from_py_with = arg::nu_m)] nu_m: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::t)] t: Option<f64>,
    ) -> PyResult<Out2<'py>> {
        let n = self.slots.len();
        let feed = self.feed;
        let missing = |f: &str| config_err(f, "None", &format!("an ({n}, 3) array for estimator {}", feed.name()));
        let r = rows("eta_ref", &eta_ref, n)?;
        let (pose, vel) = match feed {
            Feed::State => (
                rows("eta", eta.as_ref().ok_or_else(|| missing("eta"))?, n)?,
                Some(rows("nu", nu.as_ref().ok_or_else(|| missing("nu"))?, n)?),
            ),
            Feed::Measured | Feed::Ekf => (rows("eta_m", eta_m.as_ref().ok_or_else(|| missing("eta_m"))?, n)?, None),
        };
        let flags: Option<&[bool]> = match (&eta_new, feed) {
            (Some(f), Feed::Measured | Feed::Ekf) => {
                let bad = || {
                    config_err(
                        "eta_new",
                        format!("shape {:?}", f.shape()),
                        &format!("shape ({n}, 3), C-contiguous bool"),
                    )
                };
                if f.shape() != [n, 3] {
                    return Err(bad());
                }
                Some(f.as_slice().map_err(|_| bad())?)
            }
            _ => None,
        };
        let vel_m = match (&self.recipe.fdi, &nu_m) {
            (Some(_), None) => {
                return Err(config_err(
                    "nu_m",
                    "None",
                    &format!("an ({n}, 3) array of measured body velocities for the FDI supervisors"),
                ));
            }
            (Some(_), Some(a)) => Some(rows("nu_m", a, n)?),
            (None, _) => None,
        };
        if let Some(t) = t
            && !t.is_finite()
        {
            return Err(config_err("t", t, "a finite sample time in s"));
        }
        let (k, h) = (self.k, self.recipe.spec.h);
        let one = |i: usize, s: &mut Slot| -> CoreResult<()> {
            let a3 = |x: &[f64]| [x[3 * i], x[3 * i + 1], x[3 * i + 2]];
            let fl = flags.map_or([true; 3], |f| [f[3 * i], f[3 * i + 1], f[3 * i + 2]]);
            s.step(k, h, t, a3(r), a3(pose), vel.map_or([0.0; 3], a3), vel_m.map_or([0.0; 3], a3), fl)
                .map_err(|e| e.context(&format!("system {i}")))
        };
        let slots = &mut self.slots;
        let pool = self.pool.as_ref();
        let res: CoreResult<()> = py.detach(|| match pool {
            None => slots.iter_mut().enumerate().try_for_each(|(i, s)| one(i, s)),
            Some(p) => p.install(|| {
                use rayon::prelude::*;
                // every system steps; the lowest failing index is reported
                let errs: Vec<Option<MarineError>> =
                    slots.par_iter_mut().enumerate().map(|(i, s)| one(i, s).err()).collect();
                errs.into_iter().flatten().next().map_or(Ok(()), Err)
            }),
        });
        self.k += 1;
        res.py()?;
        self.fill_outputs(py)?;
        Ok((self.out.0.bind(py).clone(), self.out.1.bind(py).clone(), self.out.2.bind(py).clone()))
    }

    /// Every system back to its state after construction.
    fn reset(&mut self, py: Python<'_>) -> PyResult<()> {
        self.slots = build_slots(&self.recipe, self.t_fault.as_deref(), self.slots.len()).py()?;
        self.k = 0;
        self.fill_outputs(py)
    }

    /// Names of the systems' log channels (the columns of ``log()``).
    fn log_names(&self) -> Vec<String> {
        self.slots.first().map(|s| s.sys.log_names().to_vec()).unwrap_or_default()
    }

    /// Every system's log channels after the last step, (N, channels) (NaN: no value yet, as in
    /// ``DpLoop.log``).
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = self.log_names().len();
        let mut v = vec![0.0; self.slots.len() * c];
        for (i, s) in self.slots.iter().enumerate() {
            s.sys.log(&mut v[i * c..(i + 1) * c]);
        }
        crate::convert::log_to_py2(py, self.slots.len(), c, v)
    }
}

crate::convert::register! {
    PyDpLoop, PyDpLoopBatch
}
