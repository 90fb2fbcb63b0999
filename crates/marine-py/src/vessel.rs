//! Bindings of `marine_core::{vessel, actuator}`: `Vessel3`, `Thrusters`, `configuration_matrix`.

use marine_core::actuator::{
    Fault, FaultKind, ThrusterBank, ThrusterKind, ThrusterSpec, configuration_matrix as core_tmat,
};
use marine_core::vessel::{SurgeBlend, Vessel3, froude_scale as core_froude};
use nalgebra::{Matrix3, Vector2, Vector3, Vector6};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{
    FastVec, arg, pymethods_with_getters, rows_to_py2, smat, svec, to_py1, to_py1_raw, to_py2, to_py2_raw, vec_finite,
};
use crate::errors::{IntoPyResult, config_err};

/// A validated 3-DOF DP vessel model (surge, sway, yaw).
///
/// ``M nu_r_dot + C(nu_r) nu_r + D nu_r + d_NL(nu_r) = tau`` with the state
/// ``x = [N, E, psi, u, v, r]`` (m, m, rad, m/s, m/s, rad/s).
///
/// Constructor arguments
/// ---------------------
/// name : str
///     Label.
/// length : float
///     Length between perpendiculars, m.
/// M : numpy.ndarray, shape (3, 3)
///     Mass and added mass, kg, kg m, kg m^2 (symmetric positive definite).
/// D : numpy.ndarray, shape (3, 3)
///     Linear damping, kg/s, kg m/s, kg m^2/s.
///
/// Use ``Vessel3.builtin("supply" | "osv" | "cybership3")`` for the built-in hulls.
///
/// Examples
/// --------
/// >>> import numpy as np
/// >>> from marine.vessels import Vessel3
/// >>> v = Vessel3("box", 50.0, np.diag([1e6, 1.5e6, 2e8]), np.diag([1e4, 2e4, 1e7]))
/// >>> v.length
/// 50.0
#[pyclass(module = "marine._core.vessel", name = "Vessel3", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyVessel3 {
    pub inner: Vessel3,
}

#[pymethods]
impl PyVessel3 {
    /// A linear model M nu_r_dot + D nu_r = tau (eq 4.1) with user matrices.
    #[new]
    #[pyo3(signature = (name, length, M, D))]
    fn new(
        name: &str,
        #[pyo3(from_py_with = arg::length)] length: f64,
        #[pyo3(from_py_with = arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<Self> {
        let m: Matrix3<f64> = smat(&format!("{name}.M"), &M)?;
        let d: Matrix3<f64> = smat(&format!("{name}.D"), &D)?;
        Ok(Self { inner: Vessel3::linear(name, length, m, d).py()? })
    }

    /// A built-in model: "supply", "osv" or "cybership3". ``surge_blend`` (osv only): "exp"
    /// (sigma = exp(-5 u^2), default) or "tanh" (sigma = 1 - tanh(u/2)).
    #[staticmethod]
    #[pyo3(signature = (name, surge_blend = None))]
    fn builtin(name: &str, #[pyo3(from_py_with = arg::surge_blend)] surge_blend: Option<String>) -> PyResult<Self> {
        match surge_blend {
            None => Ok(Self { inner: Vessel3::by_name(name).py()? }),
            Some(b) if name == "osv" => {
                let blend = SurgeBlend::parse("vessel.surge_blend", &b).py()?;
                Ok(Self { inner: Vessel3::osv_with(blend).py()? })
            }
            Some(b) => Err(config_err(
                "vessel.surge_blend",
                b,
                &format!("no surge_blend for vessel {name:?} (only the 'osv' has a blended surge damping)"),
            )),
        }
    }

    /// Surge-damping blend of the osv ("exp" or "tanh"); None for linear vessels.
    #[getter]
    fn surge_blend(&self) -> Option<&'static str> {
        match self.inner.hydro() {
            marine_core::vessel::Hydro::Osv(o) => Some(o.surge_blend.name()),
            marine_core::vessel::Hydro::Linear => None,
        }
    }

    /// Model name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_owned()
    }

    /// Reference length, m.
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// Mass matrix M (3, 3).
    #[getter]
    fn M<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.M())
    }

    /// Linear damping D (3, 3).
    #[getter]
    fn D<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.D())
    }

    /// Damping linearised at rest (3, 3).
    fn linearised_damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.linearised_damping())
    }

    /// Whether the model has nonlinear terms (OSV).
    #[getter]
    fn nonlinear(&self) -> bool {
        !matches!(self.inner.hydro(), marine_core::vessel::Hydro::Linear)
    }

    /// State derivative of x = [N, E, psi, u, v, r] under tau (body) and NED current v_c_n.
    #[pyo3(signature = (x, tau, v_c_n = None))]
    fn state_dot<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::x)] x: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::tau)] tau: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::v_c_n)] v_c_n: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x: Vector6<f64> = svec("x", &x)?;
        let tau: Vector3<f64> = svec("tau", &tau)?;
        let vc: Vector2<f64> = match v_c_n {
            Some(v) => svec("v_c_n", &v)?,
            None => Vector2::zeros(),
        };
        to_py1(py, self.inner.state_dot(&x, &tau, &vc).as_slice().to_vec())
    }

    /// One classical RK4 step of length h (s) of `state_dot` with tau (body, N, N, N m) and the NED
    /// current v_c_n (m/s) held: returns the new x = [N, E, psi, u, v, r] (Rust
    /// `Vessel3::rk4_step`, one libm sin_cos per step).
    #[pyo3(signature = (x, tau, h, v_c_n = None))]
    fn rk4_step<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::x)] x: FastVec<6>,
        #[pyo3(from_py_with = arg::tau)] tau: FastVec<3>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::v_c_n)] v_c_n: Option<FastVec<2>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if h.is_nan() || h <= 0.0 {
            return Err(config_err("h", h, "a step > 0 s"));
        }
        let x = Vector6::from(x.0);
        let tau = Vector3::from(tau.0);
        let vc: Vector2<f64> = v_c_n.map_or_else(Vector2::zeros, |v| Vector2::from(v.0));
        let y = self.inner.rk4_step(&x, &tau, &vc, h);
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(numerical_err("Vessel3.rk4_step", &format!("state entry {i} is {} after the step", y[i])));
        }
        Ok(PyArray1::from_slice(py, y.as_slice()))
    }

    /// Hydrodynamic load C(nu_r) nu_r + D nu_r + d_NL(nu_r) (N, N, N m).
    fn hydro_forces<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::nu_r)] nu_r: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let nu_r: Vector3<f64> = svec("nu_r", &nu_r)?;
        to_py1(py, self.inner.hydro_forces(&nu_r).as_slice().to_vec())
    }

    fn __repr__(&self) -> String {
        format!("Vessel3(name={:?}, length={})", self.inner.name(), self.inner.length())
    }
}

fn numerical_err(context: &str, detail: &str) -> PyErr {
    crate::errors::to_py_err(marine_core::MarineError::numerical(context, detail))
}

/// Batch stepping of N copies of one vessel model whose states live in a numpy array: one
/// `step` call advances every row of `x` (N, 6) in place by one RK4 step of `Vessel3::rk4_step`
/// with its own tau (N, 3) and optional current v_c_n (N, 2). Work buffer preallocated at
/// construction; the GIL is released while stepping.
#[pyclass(module = "marine._core.vessel", name = "VesselBatch", frozen)]
pub struct PyVesselBatch {
    vessel: Vessel3,
    n: usize,
    buf: std::sync::Mutex<Vec<f64>>,
}

#[pymethods]
impl PyVesselBatch {
    #[new]
    fn new(vessel: &PyVessel3, #[pyo3(from_py_with = arg::n)] n: usize) -> PyResult<Self> {
        let n = marine_core::caps::count("n", n, marine_core::caps::MAX_ELEMENTS / 6).py()?;
        Ok(Self { vessel: vessel.inner.clone(), n, buf: std::sync::Mutex::new(vec![0.0; 6 * n]) })
    }

    /// Number of vessels N.
    #[getter]
    fn n(&self) -> usize {
        self.n
    }

    /// Advances every row of x (N, 6), C-contiguous float64, in place by one step of h (s).
    /// Inputs are checked before anything is written; if any new state is non-finite, x is left
    /// unchanged and a NumericalError names the first such vessel.
    #[pyo3(signature = (x, tau, h, v_c_n = None))]
    fn step(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = arg::tau)] tau: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::v_c_n)] v_c_n: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<()> {
        if h.is_nan() || h <= 0.0 {
            return Err(config_err("h", h, "a step > 0 s"));
        }
        let n = self.n;
        let shape_err = |name: &str, got: &[usize], cols: usize| {
            config_err(name, format!("shape {got:?}"), &format!("shape ({n}, {cols}), C-contiguous float64"))
        };
        let xa = x.cast::<PyArray2<f64>>().map_err(|_| config_err("x", "not a 2-D float64 array", "a (N, 6) array"))?;
        let mut xw = xa.try_readwrite().map_err(|e| config_err("x", e, "a writeable array not borrowed elsewhere"))?;
        if xw.shape() != [n, 6] {
            return Err(shape_err("x", xw.shape(), 6));
        }
        if tau.shape() != [n, 3] {
            return Err(shape_err("tau", tau.shape(), 3));
        }
        let xs = xw.as_slice_mut().map_err(|_| shape_err("x", &[n, 6], 6))?;
        let ts = tau.as_slice().map_err(|_| shape_err("tau", &[n, 3], 3))?;
        let vs = match &v_c_n {
            Some(v) if v.shape() != [n, 2] => return Err(shape_err("v_c_n", v.shape(), 2)),
            Some(v) => Some(v.as_slice().map_err(|_| shape_err("v_c_n", &[n, 2], 2))?),
            None => None,
        };
        for (name, vals, w) in [("x", &*xs, 6), ("tau", ts, 3)].into_iter().chain(vs.map(|v| ("v_c_n", v, 2))) {
            // branch-free pass (vectorises), the indexed search only to name the first bad entry
            if vals.chunks(64).all(|c| c.iter().fold(true, |ok, v| ok & v.is_finite())) {
                continue;
            }
            if let Some(k) = vals.iter().position(|v| !v.is_finite()) {
                return Err(config_err(&format!("{name}[{}, {}]", k / w, k % w), vals[k], "a finite number"));
            }
        }
        let mut guard = self.buf.lock().map_err(|_| numerical_err("VesselBatch.step", "work buffer poisoned"))?;
        let buf: &mut [f64] = &mut guard;
        let vessel = &self.vessel;
        let bad = py.detach(|| {
            let mut bad = None;
            for i in 0..n {
                let xi = Vector6::from_column_slice(&xs[6 * i..6 * i + 6]);
                let ti = Vector3::from_column_slice(&ts[3 * i..3 * i + 3]);
                let vi = vs.map_or_else(Vector2::zeros, |v| Vector2::new(v[2 * i], v[2 * i + 1]));
                let y = vessel.rk4_step(&xi, &ti, &vi, h);
                if bad.is_none() && y.iter().any(|v| !v.is_finite()) {
                    bad = Some(i);
                }
                buf[6 * i..6 * i + 6].copy_from_slice(y.as_slice());
            }
            if bad.is_none() {
                xs.copy_from_slice(buf);
            }
            bad
        });
        match bad {
            None => Ok(()),
            Some(i) => Err(numerical_err(
                "VesselBatch.step",
                &format!(
                    "vessel {i}: non-finite state after the step ({:?}); x left unchanged",
                    &buf[6 * i..6 * i + 6]
                ),
            )),
        }
    }
}

/// Configuration matrix T(alpha) (3, n): columns [cos a; sin a; l_x sin a - l_y cos a].
#[pyfunction]
fn configuration_matrix<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::alpha)] alpha: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::l_x)] l_x: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::l_y)] l_y: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let t = core_tmat(&vec_finite("alpha", &alpha)?, &vec_finite("l_x", &l_x)?, &vec_finite("l_y", &l_y)?).py()?;
    to_py2(py, &t)
}

/// Froude scaling of a 3x3 mass (is_damping=False) or damping matrix by length ratio lam.
#[pyfunction]
fn froude_scale<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::mat)] mat: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::lam)] lam: f64,
    is_damping: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m: Matrix3<f64> = smat("mat", &mat)?;
    if !(lam.is_finite() && lam > 0.0) {
        return Err(config_err("lam", lam, "a finite length ratio > 0"));
    }
    to_py2(py, &core_froude(&m, lam, is_damping))
}

fn kind_name(k: ThrusterKind) -> &'static str {
    match k {
        ThrusterKind::MainPropeller => "main",
        ThrusterKind::Tunnel => "tunnel",
        ThrusterKind::Azimuth => "azimuth",
    }
}

/// One thruster of a :class:`Thrusters` bank (SI units, radians).
///
/// Constructor arguments
/// ---------------------
/// name : str
///     Name (used in channel names).
/// kind : {"main", "tunnel", "azimuth"}
///     Fixed main propeller, tunnel thruster, or azimuth thruster (angle follows its command).
/// l_x, l_y : float
///     Position from the origin, m (forward, starboard).
/// f_min, f_max : float
///     Thrust limits, N (``f_min < f_max``; ``f_min < 0`` for reverse thrust).
/// time_constant : float, optional
///     First-order thrust response, s; None: 0 = instantaneous (``ThrusterSpec::DEFAULT_TIME_CONSTANT``).
/// alpha0 : float, optional
///     Fixed angle (main, tunnel) or initial angle (azimuth), rad; None: pi/2 for a tunnel
///     thruster (thrust to starboard), 0 otherwise (``ThrusterSpec::default_alpha0``).
/// alpha_min, alpha_max : float, optional
///     Azimuth angle limits, rad (a range of 2 pi or more: unlimited rotation); None: -pi and pi
///     (``ThrusterSpec::DEFAULT_ALPHA_MIN`` / ``DEFAULT_ALPHA_MAX``).
/// alpha_rate_max : float, optional
///     Azimuth rate limit, rad/s (0 = angle held at ``alpha0``); None: 0
///     (``ThrusterSpec::DEFAULT_ALPHA_RATE_MAX``).
///
/// Examples
/// --------
/// >>> from marine.vessels import Thruster, Thrusters
/// >>> bank = Thrusters([Thruster("bow", "tunnel", 30.0, 0.0, -1e5, 1e5),
/// ...                   Thruster("main", "main", -30.0, 0.0, -2e5, 4e5, time_constant=4.0)])
/// >>> len(bank), bank.names[1]
/// (2, 'main')
#[pyclass(module = "marine._core.vessel", name = "Thruster", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyThruster {
    pub inner: ThrusterSpec,
}

impl<'py> crate::convert::Arg<'py> for PyThruster {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        ob.extract::<PyThruster>().map_err(|_| {
            let ty = ob.get_type().name().map_or_else(|_| "?".into(), |s| s.to_string());
            config_err(name, format!("a {ty}"), "a marine.vessels.Thruster")
        })
    }
}

pymethods_with_getters! {
impl PyThruster {
    fields {
        /// Longitudinal position, m (forward).
        l_x: f64,
        /// Lateral position, m (starboard).
        l_y: f64,
        /// Lowest thrust, N.
        f_min: f64,
        /// Highest thrust, N.
        f_max: f64,
        /// Thrust time constant, s.
        time_constant: f64,
        /// Fixed or initial angle, rad.
        alpha0: f64,
        /// Lower azimuth limit, rad.
        alpha_min: f64,
        /// Upper azimuth limit, rad.
        alpha_max: f64,
        /// Azimuth rate limit, rad/s.
        alpha_rate_max: f64,
    }
    #[new]
    #[pyo3(signature = (name, kind, l_x, l_y, f_min, f_max, time_constant = None, alpha0 = None,
                        alpha_min = None, alpha_max = None, alpha_rate_max = None))]
    fn new(
        name: String,
        kind: &str,
        #[pyo3(from_py_with = arg::l_x)] l_x: f64,
        #[pyo3(from_py_with = arg::l_y)] l_y: f64,
        #[pyo3(from_py_with = arg::f_min)] f_min: f64,
        #[pyo3(from_py_with = arg::f_max)] f_max: f64,
        #[pyo3(from_py_with = arg::time_constant)] time_constant: Option<f64>,
        #[pyo3(from_py_with = arg::alpha0)] alpha0: Option<f64>,
        #[pyo3(from_py_with = arg::alpha_min)] alpha_min: Option<f64>,
        #[pyo3(from_py_with = arg::alpha_max)] alpha_max: Option<f64>,
        #[pyo3(from_py_with = arg::alpha_rate_max)] alpha_rate_max: Option<f64>,
    ) -> PyResult<Self> {
        let kind = ThrusterKind::parse(&format!("thruster {name:?}.kind"), kind).py()?;
        let alpha0 = alpha0.unwrap_or_else(|| ThrusterSpec::default_alpha0(kind));
        let time_constant = time_constant.unwrap_or(ThrusterSpec::DEFAULT_TIME_CONSTANT);
        let alpha_min = alpha_min.unwrap_or(ThrusterSpec::DEFAULT_ALPHA_MIN);
        let alpha_max = alpha_max.unwrap_or(ThrusterSpec::DEFAULT_ALPHA_MAX);
        let alpha_rate_max = alpha_rate_max.unwrap_or(ThrusterSpec::DEFAULT_ALPHA_RATE_MAX);
        let spec = ThrusterSpec {
            name,
            kind,
            l_x,
            l_y,
            f_min,
            f_max,
            time_constant,
            alpha0,
            alpha_min,
            alpha_max,
            alpha_rate_max,
            forbidden: Vec::new(),
            reduced: Vec::new(),
        };
        // the bank checks every invariant of one thruster
        ThrusterBank::new(vec![spec.clone()]).py()?;
        Ok(Self { inner: spec })
    }

    /// Name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }
    /// "main", "tunnel" or "azimuth".
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.inner.kind)
    }
    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Thruster({:?}, {:?}, l_x={}, l_y={}, f_min={}, f_max={}, time_constant={}, alpha0={}, \
             alpha_min={}, alpha_max={}, alpha_rate_max={})",
            s.name,
            kind_name(s.kind),
            s.l_x,
            s.l_y,
            s.f_min,
            s.f_max,
            s.time_constant,
            s.alpha0,
            s.alpha_min,
            s.alpha_max,
            s.alpha_rate_max
        )
    }
}
}

/// A bank of thrusters with first-order thrust dynamics, limits, azimuth rates and faults.
///
/// Constructor arguments
/// ---------------------
/// thrusters : sequence of Thruster
///     One record per thruster (1 .. 64), in allocation order.
///
/// See also ``Thrusters.supply_table_4_1``, ``Thrusters.cybership3``, ``Thrusters.osv`` (the
/// built-in layouts) and ``Thrusters.from_lists`` (one list per field). Forces in N, angles in
/// rad, positions in m.
///
/// Examples
/// --------
/// >>> from marine.vessels import Thruster, Thrusters
/// >>> bank = Thrusters([Thruster("bow", "tunnel", 30.0, 0.0, -1e5, 1e5)])
/// >>> round(bank.thrusters[0].alpha0, 6)   # a tunnel thruster pushes to starboard
/// 1.570796
#[pyclass(module = "marine._core.vessel", name = "Thrusters", from_py_object)]
#[derive(Clone)]
pub struct PyThrusters {
    pub inner: ThrusterBank,
}

fn list_len(field: &str, got: usize, n: usize) -> PyResult<()> {
    if got == n {
        Ok(())
    } else {
        Err(config_err(field, format!("length {got}"), &format!("length {n} (one per thruster)")))
    }
}

pymethods_with_getters! {
impl PyThrusters {
    arrays {
        /// Healthy thrust state u (N).
        thrust,
        /// Delivered thrust u + f (N).
        thrust_delivered,
        /// Azimuth angles (rad).
        alpha,
    }
    #[new]
    fn new(#[pyo3(from_py_with = arg::thrusters)] thrusters: Vec<PyThruster>) -> PyResult<Self> {
        if thrusters.len() > marine_core::caps::MAX_THRUSTERS {
            return Err(config_err(
                "thrusters",
                format!("{} thrusters", thrusters.len()),
                &format!("at most {}", marine_core::caps::MAX_THRUSTERS),
            ));
        }
        Ok(Self { inner: ThrusterBank::new(thrusters.into_iter().map(|t| t.inner).collect()).py()? })
    }

    /// Thrusters from one list per field (SI units, radians), in the order of :class:`Thruster`.
    #[staticmethod]
    #[pyo3(signature = (names, kinds, l_x, l_y, f_min, f_max, time_constant, alpha0, alpha_min, alpha_max, alpha_rate_max))]
    fn from_lists(
        names: Vec<String>,
        kinds: Vec<String>,
        #[pyo3(from_py_with = arg::l_x)] l_x: Vec<f64>,
        #[pyo3(from_py_with = arg::l_y)] l_y: Vec<f64>,
        #[pyo3(from_py_with = arg::f_min)] f_min: Vec<f64>,
        #[pyo3(from_py_with = arg::f_max)] f_max: Vec<f64>,
        #[pyo3(from_py_with = arg::time_constant)] time_constant: Vec<f64>,
        #[pyo3(from_py_with = arg::alpha0)] alpha0: Vec<f64>,
        #[pyo3(from_py_with = arg::alpha_min)] alpha_min: Vec<f64>,
        #[pyo3(from_py_with = arg::alpha_max)] alpha_max: Vec<f64>,
        #[pyo3(from_py_with = arg::alpha_rate_max)] alpha_rate_max: Vec<f64>,
    ) -> PyResult<Self> {
        let n = names.len();
        for (f, l) in [
            ("kinds", kinds.len()),
            ("l_x", l_x.len()),
            ("l_y", l_y.len()),
            ("f_min", f_min.len()),
            ("f_max", f_max.len()),
            ("time_constant", time_constant.len()),
            ("alpha0", alpha0.len()),
            ("alpha_min", alpha_min.len()),
            ("alpha_max", alpha_max.len()),
            ("alpha_rate_max", alpha_rate_max.len()),
        ] {
            list_len(f, l, n)?;
        }
        let mut specs = Vec::with_capacity(n);
        for i in 0..n {
            specs.push(ThrusterSpec {
                name: names[i].clone(),
                kind: ThrusterKind::parse(&format!("thrusters[{i}].kind"), &kinds[i]).py()?,
                l_x: l_x[i],
                l_y: l_y[i],
                f_min: f_min[i],
                f_max: f_max[i],
                time_constant: time_constant[i],
                alpha0: alpha0[i],
                alpha_min: alpha_min[i],
                alpha_max: alpha_max[i],
                alpha_rate_max: alpha_rate_max[i],
                forbidden: Vec::new(),
                reduced: Vec::new(),
            });
        }
        Ok(Self { inner: ThrusterBank::new(specs).py()? })
    }

    /// One :class:`Thruster` record per thruster.
    #[getter]
    fn thrusters(&self) -> Vec<PyThruster> {
        self.inner.specs().iter().map(|s| PyThruster { inner: s.clone() }).collect()
    }

    fn __repr__(&self) -> String {
        let rows: Vec<String> = self.thrusters().iter().map(|t| format!("    {},", t.__repr__())).collect();
        format!("Thrusters([\n{}\n])", rows.join("\n"))
    }

    /// Six-thruster supply-vessel layout of Table 4.1, azimuths fixed at alpha5, alpha6 (rad).
    #[staticmethod]
    fn supply_table_4_1(
        #[pyo3(from_py_with = arg::alpha5)] alpha5: f64,
        #[pyo3(from_py_with = arg::alpha6)] alpha6: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: ThrusterBank::supply_table_4_1(alpha5, alpha6).py()? })
    }

    /// CyberShip 3 azimuth thrusters (thesis Ch. 5).
    #[staticmethod]
    fn cybership3() -> PyResult<Self> {
        Ok(Self { inner: ThrusterBank::cybership3().py()? })
    }

    /// OSV thrusters (MSS osv.m).
    #[staticmethod]
    fn osv() -> PyResult<Self> {
        Ok(Self { inner: ThrusterBank::osv().py()? })
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Thruster names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.specs().iter().map(|s| s.name.clone()).collect()
    }

    /// Per-thruster static data as a dict of lists.
    fn specs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        let s = self.inner.specs();
        let kind = |k: ThrusterKind| match k {
            ThrusterKind::MainPropeller => "main",
            ThrusterKind::Tunnel => "tunnel",
            ThrusterKind::Azimuth => "azimuth",
        };
        d.set_item("name", s.iter().map(|x| x.name.clone()).collect::<Vec<_>>())?;
        d.set_item("kind", s.iter().map(|x| kind(x.kind)).collect::<Vec<_>>())?;
        for (key, f) in [
            ("l_x", (|x: &ThrusterSpec| x.l_x) as fn(&ThrusterSpec) -> f64),
            ("l_y", |x| x.l_y),
            ("f_min", |x| x.f_min),
            ("f_max", |x| x.f_max),
            ("time_constant", |x| x.time_constant),
            ("alpha0", |x| x.alpha0),
            ("alpha_min", |x| x.alpha_min),
            ("alpha_max", |x| x.alpha_max),
            ("alpha_rate_max", |x| x.alpha_rate_max),
        ] {
            d.set_item(key, s.iter().map(f).collect::<Vec<_>>())?;
        }
        Ok(d)
    }

    /// Adds a fault: kind "loss", "stall" (at `value` N, or as is when value is None) or
    /// "effectiveness" (factor `value` in [0, 1]), active over [t_start, t_end); t_end None:
    /// permanent (`Fault::PERMANENT` = inf).
    #[pyo3(signature = (thruster, kind, t_start, t_end = None, value = None))]
    fn add_fault(
        &mut self,
        #[pyo3(from_py_with = arg::thruster)] thruster: usize,
        kind: &str,
        #[pyo3(from_py_with = arg::t_start)] t_start: f64,
        #[pyo3(from_py_with = arg::t_end)] t_end: Option<f64>,
        #[pyo3(from_py_with = arg::value)] value: Option<f64>,
    ) -> PyResult<()> {
        let k = match (kind, value) {
            ("loss", _) => FaultKind::Loss,
            ("stall", Some(v)) => FaultKind::StallAt(v),
            ("stall", None) => FaultKind::StuckAsIs,
            ("effectiveness", Some(v)) => FaultKind::Effectiveness(v),
            ("effectiveness", None) => return Err(config_err("fault.value", "None", "a factor in [0, 1]")),
            (other, _) => return Err(config_err("fault.kind", other, "one of 'loss', 'stall', 'effectiveness'")),
        };
        let t_end = t_end.unwrap_or(Fault::PERMANENT);
        self.inner.add_fault(Fault { thruster, kind: k, t_start, t_end }).py()
    }

    /// Advances every thruster over dt towards the commands (one step).
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg::t)] t: f64,
        #[pyo3(from_py_with = arg::dt)] dt: f64,
        #[pyo3(from_py_with = arg::f_cmd)] f_cmd: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::alpha_cmd)] alpha_cmd: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(config_err("dt", dt, "a finite step > 0"));
        }
        let f: Vec<f64> = f_cmd.as_array().iter().copied().collect();
        let a: Vec<f64> = alpha_cmd.as_array().iter().copied().collect();
        self.inner.step(t, dt, &f, &a).py()
    }

    /// Applies command rows (n_steps, n) with step dt from t0: a :class:`ThrustersRun` of the
    /// state after every step.
    fn run_commands<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::t0)] t0: f64,
        #[pyo3(from_py_with = arg::dt)] dt: f64,
        #[pyo3(from_py_with = arg::f_cmd)] f_cmd: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::alpha_cmd)] alpha_cmd: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<ThrustersRun> {
        let n = self.inner.len();
        if f_cmd.shape()[1] != n || alpha_cmd.shape() != f_cmd.shape() {
            return Err(config_err(
                "f_cmd/alpha_cmd",
                format!("shapes {:?} and {:?}", f_cmd.shape(), alpha_cmd.shape()),
                &format!("equal shapes (n_steps, {n})"),
            ));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(config_err("dt", dt, "a finite step > 0"));
        }
        let steps = f_cmd.shape()[0];
        let fc = f_cmd.as_array().to_owned();
        let ac = alpha_cmd.as_array().to_owned();
        let bank = &mut self.inner;
        let (u, fe, al) = py
            .detach(|| -> Result<_, marine_core::MarineError> {
                let (mut u, mut fe, mut al) =
                    (Vec::with_capacity(steps * n), Vec::with_capacity(steps * n), Vec::with_capacity(steps * n));
                let (mut frow, mut arow) = (vec![0.0; n], vec![0.0; n]);
                for k in 0..steps {
                    for i in 0..n {
                        frow[i] = fc[[k, i]];
                        arow[i] = ac[[k, i]];
                    }
                    bank.step(t0 + dt * k as f64, dt, &frow, &arow)?;
                    u.extend_from_slice(bank.thrust());
                    fe.extend_from_slice(bank.thrust_delivered());
                    al.extend_from_slice(bank.alpha());
                }
                Ok((u, fe, al))
            })
            .py()?;
        Ok(ThrustersRun {
            thrust: rows_to_py2(py, steps, n, u)?.unbind(),
            thrust_delivered: rows_to_py2(py, steps, n, fe)?.unbind(),
            alpha: rows_to_py2(py, steps, n, al)?.unbind(),
        })
    }

    /// tau = T(alpha)(u + f) (N, N, N m).
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.tau().as_slice().to_vec())
    }

    /// Current configuration matrix T(alpha) (3, n).
    fn configuration_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.configuration_matrix())
    }
}
}

crate::convert::register! {
    PyVessel3, PyThruster, PyThrusters, ThrustersRun, PyVesselBatch, fn configuration_matrix, fn froude_scale
}

crate::convert::py_record! {
    /// States of a thruster bank after every step of :meth:`Thrusters.run_commands` (a frozen
    /// result).
    ///
    /// Attributes
    /// ----------
    /// thrust : numpy.ndarray, shape (n_steps, n)
    ///     Healthy thrust state u, N.
    /// thrust_delivered : numpy.ndarray, shape (n_steps, n)
    ///     Delivered thrust u + f (faults applied), N.
    /// alpha : numpy.ndarray, shape (n_steps, n)
    ///     Azimuth angles, rad.
    ThrustersRun = "ThrustersRun" in "marine._core.vessel" {
        thrust: Py<PyArray2<f64>>, thrust_delivered: Py<PyArray2<f64>>, alpha: Py<PyArray2<f64>>,
    }
}
