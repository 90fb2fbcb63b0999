//! Bindings of `marine_core::naval`: the naval vessel (4-DOF and reduced affine model), rudder and
//! fin force models and machinery, linearisation.

use std::collections::HashMap;

use marine_core::naval as nv;
use nalgebra::{Complex, Vector2, Vector4, Vector5, Vector6};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{
    Floats, Out1, Out2, arg, or_default, pymethods_with_getters, rows_to_py2, series_or_zeros, table_or_zeros, to_py1,
    to_py1_raw, to_py2, to_py2_raw,
};
use crate::errors::{IntoPyResult, config_err};

/// The MSS parameters with `params` (MSS name -> value) set and the `restoring` model ("linear"
/// (None), "wall_sided" or "table" with `gz_phi` rad, `gz` m).
fn build_params(
    params: Option<HashMap<String, f64>>,
    restoring: Option<&str>,
    gz_phi: Option<Floats>,
    gz: Option<Floats>,
) -> PyResult<nv::NavalParams> {
    let mut p = nv::NavalParams::default();
    if let Some(map) = params {
        let mut keys: Vec<&String> = map.keys().collect();
        keys.sort();
        for k in keys {
            p.set(k, map[k]).py()?;
        }
    }
    p.restoring = nv::Restoring::parse(restoring, gz_phi.map(|a| a.0), gz.map(|a| a.0)).py()?;
    p.validate().py()?;
    Ok(p)
}

/// The naval-vessel model parameters (a frozen result of :meth:`NavalVessel.params`,
/// :meth:`ReducedModel.params` and :func:`default_params`), by MSS name, SI units; the names
/// accepted by ``params=`` of :class:`NavalVessel` and :class:`ReducedModel`.
///
/// Attributes
/// ----------
/// rho_water : float
///     Water density [const.rho_water], kg/m^3 (MSS uses 1014, not 1025).
/// g : float
///     Gravity [const.g], m/s^2.
/// m : float
///     Mass [h.m] = disp * rho_water, kg.
/// Ixx : float
///     Roll moment of inertia about the body x axis [h.Ixx], kg m^2.
/// Izz : float
///     Yaw moment of inertia [h.Izz], kg m^2.
/// xG : float
///     x of the CG in the body frame [h.xG], m.
/// zG : float
///     z of the CG in the body frame [h.zG] (negative: above the waterline origin), m.
/// disp : float
///     Volume displacement [h.disp], m^3.
/// gm : float
///     Transverse metacentric height GM_t [h.gm], m.
/// bm : float
///     Metacentric radius BM = KM - KB [h.bm], m (used only by the wall-sided GZ curve).
/// Xudot : float
///     X_{udot} [h.Xudot], kg.
/// Xuau : float
///     X_{u|u|} [h.Xuau], kg/m.
/// Xvr : float
///     X_{vr} [h.Xvr] = 0.33 m, kg.
/// Yvdot : float
///     Y_{vdot} [h.Yvdot], kg.
/// Ypdot : float
///     Y_{pdot} [h.Ypdot], kg m.
/// Yrdot : float
///     Y_{rdot} [h.Yrdot], kg m.
/// Yauv : float
///     Y_{|u|v} [h.Yauv], kg/m.
/// Yur : float
///     Y_{ur} [h.Yur], kg.
/// Yvav : float
///     Y_{v|v|} [h.Yvav], kg/m.
/// Yrar : float
///     Y_{r|r|} [h.Yrar], kg m (0 in MSS; kept so every term of §2.4 has a coefficient).
/// Yvar : float
///     Y_{v|r|} [h.Yvar], kg.
/// Yrav : float
///     Y_{r|v|} [h.Yrav], kg.
/// Ybauv : float
///     Y_{phi|uv|} [h.Ybauv], kg/m.
/// Ybaur : float
///     Y_{phi|ur|} [h.Ybaur], kg.
/// Ybuu : float
///     Y_{phi uu} [h.Ybuu], kg/m.
/// Kvdot : float
///     K_{vdot} [h.Kvdot], kg m.
/// Kpdot : float
///     K_{pdot} [h.Kpdot], kg m^2.
/// Krdot : float
///     K_{rdot} [h.Krdot], kg m^2.
/// Kauv : float
///     K_{|u|v} [h.Kauv], kg.
/// Kur : float
///     K_{ur} [h.Kur], kg m.
/// Kvav : float
///     K_{v|v|} [h.Kvav], kg.
/// Krar : float
///     K_{r|r|} [h.Krar], kg m^2 (0 in MSS).
/// Kvar : float
///     K_{v|r|} [h.Kvar], kg m.
/// Krav : float
///     K_{r|v|} [h.Krav], kg m.
/// Kbauv : float
///     K_{phi|uv|} [h.Kbauv], kg.
/// Kbaur : float
///     K_{phi|ur|} [h.Kbaur], kg m.
/// Kbuu : float
///     K_{phi uu} [h.Kbuu], kg.
/// Kaup : float
///     K_{|u|p} [h.Kaup], kg m.
/// Kpap : float
///     K_{p|p|} [h.Kpap], kg m^2.
/// Kp : float
///     K_p [h.Kp], kg m^2/s.
/// Kbbb : float
///     K_{phi^3} [h.Kbbb] = -0.325 m g, N m.
/// Nvdot : float
///     N_{vdot} [h.Nvdot], kg m.
/// Npdot : float
///     N_{pdot} [h.Npdot], kg m^2.
/// Nrdot : float
///     N_{rdot} [h.Nrdot], kg m^2.
/// Nauv : float
///     N_{|u|v} [h.Nauv], kg.
/// Naur : float
///     N_{|u|r} [h.Naur], kg m.
/// Nvav : float
///     N_{v|v|} [h.Nvav], kg (0 in MSS).
/// Nrar : float
///     N_{r|r|} [h.Nrar], kg m^2.
/// Nvar : float
///     N_{v|r|} [h.Nvar], kg m (0 in MSS).
/// Nrav : float
///     N_{r|v|} [h.Nrav], kg m.
/// Nbauv : float
///     N_{phi|uv|} [h.Nbauv], kg. Multiplies ``phi |u v|`` as named and as in §2.4 (MSS codes
///     ``phi |u phi|``; see ``Nbauv_mss_form``).
/// Nbuar : float
///     N_{phi u|r|} [h.Nbuar], kg m.
/// Nbuau : float
///     N_{phi u|u|} [h.Nbuau], kg.
/// Np : float
///     N_p (§2.4 lists it; not in MSS, default 0), kg m^2/s.
/// Npap : float
///     N_{|p|p} (§2.4; not in MSS, default 0), kg m^2.
/// Naup : float
///     N_{|u|p} (§2.4; not in MSS, default 0), kg m.
/// Nbauv_mss_form : float
///     1.0 = evaluate the N_{phi|uv|} term as MSS codes it, ``phi |u phi|``; 0.0 (default) = as
///     named and printed in §2.4, ``phi |u v|``.
#[pyclass(name = "NavalParams", module = "marine._core.naval", frozen)]
pub struct PyNavalParams {
    inner: nv::NavalParams,
}

/// The getters of [`PyNavalParams`] (Python name = MSS name) and its `__repr__`.
macro_rules! naval_params_getters {
    ($($field:ident = $name:literal),+ $(,)?) => {
        #[pymethods]
        impl PyNavalParams {
            $(
                #[getter]
                #[pyo3(name = $name)]
                fn $field(&self) -> f64 {
                    self.inner.$field
                }
            )+
            fn __repr__(&self) -> String {
                let fields: Vec<String> = vec![$(format!("{}={:?}", $name, self.inner.$field)),+];
                format!("NavalParams({})", fields.join(", "))
            }
        }
    };
}

naval_params_getters! {
    rho = "rho_water", g = "g", m = "m", ixx = "Ixx", izz = "Izz", x_g = "xG", z_g = "zG", disp = "disp", gm = "gm",
    bm = "bm",
    x_udot = "Xudot", x_uau = "Xuau", x_vr = "Xvr",
    y_vdot = "Yvdot", y_pdot = "Ypdot", y_rdot = "Yrdot", y_auv = "Yauv", y_ur = "Yur", y_vav = "Yvav", y_rar = "Yrar",
    y_var = "Yvar", y_rav = "Yrav", y_bauv = "Ybauv", y_baur = "Ybaur", y_buu = "Ybuu",
    k_vdot = "Kvdot", k_pdot = "Kpdot", k_rdot = "Krdot", k_auv = "Kauv", k_ur = "Kur", k_vav = "Kvav", k_rar = "Krar",
    k_var = "Kvar", k_rav = "Krav", k_bauv = "Kbauv", k_baur = "Kbaur", k_buu = "Kbuu", k_aup = "Kaup", k_pap = "Kpap",
    k_p = "Kp", k_bbb = "Kbbb",
    n_vdot = "Nvdot", n_pdot = "Npdot", n_rdot = "Nrdot", n_auv = "Nauv", n_aur = "Naur", n_vav = "Nvav",
    n_rar = "Nrar", n_var = "Nvar", n_rav = "Nrav", n_bauv = "Nbauv", n_buar = "Nbuar", n_buau = "Nbuau", n_p = "Np",
    n_pap = "Npap", n_aup = "Naup", nbauv_mss_form = "Nbauv_mss_form",
}

fn c64_to_py<'py>(py: Python<'py>, v: &[Complex<f64>]) -> Bound<'py, PyArray1<numpy::Complex64>> {
    v.iter().map(|c| numpy::Complex64::new(c.re, c.im)).collect::<Vec<_>>().into_pyarray(py)
}

/// Rudder lift and lever arms (eq 3.51), centre of pressure in model-origin body coordinates.
#[pyclass(name = "RudderGeometry", module = "marine._core.naval", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyRudderGeometry {
    pub inner: nv::RudderGeometry,
}

pymethods_with_getters! {
impl PyRudderGeometry {
    fields { area: f64, dcl_dalpha: f64, x_r: f64, z_r: f64 }
    #[new]
    #[pyo3(signature = (area = None, dcl_dalpha = None, x_r = None, z_r = None))]
    fn new(
        #[pyo3(from_py_with = arg::area)] area: Option<f64>,
        #[pyo3(from_py_with = arg::dcl_dalpha)] dcl_dalpha: Option<f64>,
        #[pyo3(from_py_with = arg::x_r)] x_r: Option<f64>,
        #[pyo3(from_py_with = arg::z_r)] z_r: Option<f64>,
    ) -> PyResult<Self> {
        let d = nv::RudderGeometry::default();
        Ok(Self { inner: or_default!(nv::RudderGeometry::new from d (area, dcl_dalpha, x_r, z_r)).py()? })
    }
    /// Lift per rad, 0.5 rho U|U| A dCL/dalpha (N/rad).
    fn lift_gain(
        &self,
        #[pyo3(from_py_with = arg::rho)] rho: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
    ) -> PyResult<f64> {
        crate::convert::finite_f64(self.inner.lift_gain(rho, speed))
    }
    /// [1, -z_r, x_r].
    fn column<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.column().as_slice().to_vec())
    }
    /// tau_rud = [Y, K, N] for rudder angle delta (rad).
    fn tau(
        &self,
        #[pyo3(from_py_with = arg::rho)] rho: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::delta)] delta: f64,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.tau(rho, speed, delta)))
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}
}

/// Fin-pair geometry and lift curve (eq 3.52).
#[pyclass(name = "FinGeometry", module = "marine._core.naval", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyFinGeometry {
    pub inner: nv::FinGeometry,
}

pymethods_with_getters! {
impl PyFinGeometry {
    fields { r_fins: f64, x_fins: f64, tilt: f64, area: f64, dcl_dalpha: f64, stall_angle: f64 }
    #[new]
    #[pyo3(signature = (r_fins = None, x_fins = None, tilt = None, area = None, dcl_dalpha = None, stall_angle = None))]
    fn new(
        #[pyo3(from_py_with = arg::r_fins)] r_fins: Option<f64>,
        #[pyo3(from_py_with = arg::x_fins)] x_fins: Option<f64>,
        #[pyo3(from_py_with = arg::tilt)] tilt: Option<f64>,
        #[pyo3(from_py_with = arg::area)] area: Option<f64>,
        #[pyo3(from_py_with = arg::dcl_dalpha)] dcl_dalpha: Option<f64>,
        #[pyo3(from_py_with = arg::stall_angle)] stall_angle: Option<f64>,
    ) -> PyResult<Self> {
        let d = nv::FinGeometry::default();
        let g = or_default!(nv::FinGeometry::new from d (r_fins, x_fins, tilt, area, dcl_dalpha, stall_angle));
        Ok(Self { inner: g.py()? })
    }
    /// [sin(tilt), 2 r_fins, x_fins sin(tilt)].
    fn column<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.column().as_slice().to_vec())
    }
    fn lift_gain(
        &self,
        #[pyo3(from_py_with = arg::rho)] rho: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
    ) -> PyResult<f64> {
        crate::convert::finite_f64(self.inner.lift_gain(rho, speed))
    }
    fn lift(
        &self,
        #[pyo3(from_py_with = arg::rho)] rho: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::alpha)] alpha: f64,
    ) -> PyResult<f64> {
        crate::convert::finite(self.inner.lift(rho, speed, alpha))
    }
    fn angle_for_force(
        &self,
        #[pyo3(from_py_with = arg::rho)] rho: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::n_fins)] n_fins: f64,
    ) -> PyResult<f64> {
        self.inner.angle_for_force(rho, speed, n_fins).py()
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}
}

/// Rudder servo (first-order lag, angle and rate saturation).
#[pyclass(name = "RudderMachinery", module = "marine._core.naval", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyRudderMachinery {
    pub inner: nv::RudderMachinery,
}

pymethods_with_getters! {
impl PyRudderMachinery {
    fields { max_angle: f64, max_rate: f64, time_constant: f64 }
    #[new]
    #[pyo3(signature = (max_angle = None, max_rate = None, time_constant = None))]
    fn new(
        #[pyo3(from_py_with = arg::max_angle)] max_angle: Option<f64>,
        #[pyo3(from_py_with = arg::max_rate)] max_rate: Option<f64>,
        #[pyo3(from_py_with = arg::time_constant)] time_constant: Option<f64>,
    ) -> PyResult<Self> {
        let d = nv::RudderMachinery::default();
        Ok(Self { inner: or_default!(nv::RudderMachinery::new from d (max_angle, max_rate, time_constant)).py()? })
    }
    fn step(
        &self,
        #[pyo3(from_py_with = arg::delta)] delta: f64,
        #[pyo3(from_py_with = arg::cmd)] cmd: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
    ) -> PyResult<f64> {
        // the step clamps by max_rate * h: h <= 0 would invert the bounds
        marine_core::error::check::positive("h", h).py()?;
        crate::convert::finite_f64(self.inner.step(delta, cmd, h))
    }
    fn rate(&self, #[pyo3(from_py_with = arg::delta)] delta: f64, #[pyo3(from_py_with = arg::cmd)] cmd: f64) -> f64 {
        self.inner.rate(delta, cmd)
    }
    /// Angles (rad) for the commands cmd (rad) at step h (s) from delta0 (rad; None: 0).
    #[pyo3(signature = (cmd, h, delta0 = None))]
    fn response<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::cmd)] cmd: Floats,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::delta0)] delta0: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = self.inner;
        let out = py.detach(move || m.response(delta0.unwrap_or(0.0), &cmd, h)).py()?;
        to_py1(py, out)
    }
}
}

/// Fin servo acting on the fin normal force N_fins, with angle- or force-based limits.
#[pyclass(name = "FinMachinery", module = "marine._core.naval", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyFinMachinery {
    pub inner: nv::FinMachinery,
}

pymethods_with_getters! {
impl PyFinMachinery {
    fields { time_constant: f64, rho: f64 }
    #[new]
    #[pyo3(signature = (limits = None, max_angle = None, max_rate = None, max_force = None, max_force_rate = None, time_constant = None, geometry = None, rho = None))]
    fn new(
        #[pyo3(from_py_with = arg::limits)] limits: Option<String>,
        #[pyo3(from_py_with = arg::max_angle)] max_angle: Option<f64>,
        #[pyo3(from_py_with = arg::max_rate)] max_rate: Option<f64>,
        #[pyo3(from_py_with = arg::max_force)] max_force: Option<f64>,
        #[pyo3(from_py_with = arg::max_force_rate)] max_force_rate: Option<f64>,
        #[pyo3(from_py_with = arg::time_constant)] time_constant: Option<f64>,
        geometry: Option<PyFinGeometry>,
        #[pyo3(from_py_with = arg::rho)] rho: Option<f64>,
    ) -> PyResult<Self> {
        let d = nv::FinMachinery::default();
        let geo = geometry.map_or(d.geometry, |g| g.inner);
        // default angle: the stall angle of the fin (28.8 deg for the default geometry)
        let lim =
            nv::FinLimits::parse(limits.as_deref(), max_angle, max_rate, max_force, max_force_rate, geo.stall_angle)
                .py()?;
        let m = nv::FinMachinery::new(lim, time_constant.unwrap_or(d.time_constant), geo, rho.unwrap_or(d.rho)).py()?;
        Ok(Self { inner: m })
    }
    #[getter]
    fn limits(&self) -> &'static str {
        self.inner.limits.kind()
    }
    #[getter]
    fn geometry(&self) -> PyFinGeometry {
        PyFinGeometry { inner: self.inner.geometry }
    }
    /// (force limit N, force-rate limit N/s) at speed (m/s).
    fn force_limits(&self, #[pyo3(from_py_with = arg::speed)] speed: f64) -> PyResult<(f64, f64)> {
        let (lo, hi) = self.inner.force_limits(speed);
        Ok((crate::convert::finite_f64(lo)?, crate::convert::finite_f64(hi)?))
    }
    fn step(
        &self,
        #[pyo3(from_py_with = arg::n)] n: f64,
        #[pyo3(from_py_with = arg::cmd)] cmd: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
    ) -> PyResult<f64> {
        marine_core::error::check::positive("h", h).py()?;
        crate::convert::finite_f64(self.inner.step(n, cmd, speed, h))
    }
    /// Fin forces (N) for the commands cmd (N) at speed (m/s), step h (s), from n0 (N; None: 0).
    #[pyo3(signature = (cmd, speed, h, n0 = None))]
    fn response<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::cmd)] cmd: Floats,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::n0)] n0: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = self.inner;
        let out = py.detach(move || m.response(n0.unwrap_or(0.0), &cmd, speed, h)).py()?;
        to_py1(py, out)
    }
    fn angle(
        &self,
        #[pyo3(from_py_with = arg::n)] n: f64,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
    ) -> PyResult<f64> {
        self.inner.angle(n, speed).py()
    }
}
}

/// An open-loop seaway run (a frozen result): ``channels`` names, ``data`` (rows x channels;
/// SI, rad, ``k_wave`` in N m), ``rms_phi`` (rad), ``rms_p`` (rad/s), ``k_wave_std`` (N m).
#[pyclass(name = "NavalSeawayRun", module = "marine._core.naval", frozen, get_all)]
pub struct PySeawayRun {
    channels: Vec<&'static str>,
    data: Py<PyArray2<f64>>,
    rms_phi: f64,
    rms_p: f64,
    k_wave_std: f64,
}

/// Nonlinear 4-DOF naval vessel, x = [u, v, p, r, phi, psi] (+ [n, e]).
#[pyclass(name = "NavalVessel", module = "marine._core.naval", frozen)]
pub struct PyNavalVessel {
    inner: nv::NavalVessel,
}

#[pymethods]
impl PyNavalVessel {
    /// Open-loop run in irregular seas (roll wave moment of eqs 3.12-3.16, constant surge thrust)
    /// at speed (m/s) in an MPM sea (hs m, t1 s, encounter angle chi rad) of n_components seeded
    /// components on [w_min, w_max] (rad/s), step h (s), duration (s), every decimate-th step kept,
    /// constant rudder (rad) and fin_force (N): a :class:`NavalSeawayRun`.
    #[pyo3(signature = (*, speed, hs, t1, chi, n_components, w_min, w_max, seed, h, duration, decimate, rudder,
                        fin_force))]
    fn open_loop_run<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        #[pyo3(from_py_with = arg::hs)] hs: f64,
        #[pyo3(from_py_with = arg::t1)] t1: f64,
        #[pyo3(from_py_with = arg::chi)] chi: f64,
        #[pyo3(from_py_with = arg::n_components)] n_components: usize,
        #[pyo3(from_py_with = arg::w_min)] w_min: f64,
        #[pyo3(from_py_with = arg::w_max)] w_max: f64,
        #[pyo3(from_py_with = arg::seed)] seed: u64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::duration)] duration: f64,
        #[pyo3(from_py_with = arg::decimate)] decimate: usize,
        #[pyo3(from_py_with = arg::rudder)] rudder: f64,
        #[pyo3(from_py_with = arg::fin_force)] fin_force: f64,
    ) -> PyResult<PySeawayRun> {
        let cfg = nv::SeawayConfig {
            speed,
            hs,
            t1,
            chi,
            n_components,
            w_min,
            w_max,
            seed,
            h,
            duration,
            decimate,
            rudder,
            fin_force,
        };
        let model = &self.inner;
        let run = crate::parallel::detach_interruptible(py, || nv::open_loop_run(model, &cfg))?.py()?;
        Ok(PySeawayRun {
            channels: nv::SEAWAY_CHANNELS.to_vec(),
            data: rows_to_py2(py, run.rows, nv::SEAWAY_CHANNELS.len(), run.data)?.unbind(),
            rms_phi: run.rms_phi,
            rms_p: run.rms_p,
            k_wave_std: run.k_wave_std,
        })
    }
    #[new]
    #[pyo3(signature = (params = None, rudder = None, fins = None, restoring = None, gz_phi = None, gz = None))]
    fn new(
        params: Option<HashMap<String, f64>>,
        rudder: Option<PyRudderGeometry>,
        fins: Option<PyFinGeometry>,
        #[pyo3(from_py_with = arg::restoring)] restoring: Option<String>,
        #[pyo3(from_py_with = arg::gz_phi)] gz_phi: Option<Floats>,
        #[pyo3(from_py_with = arg::gz)] gz: Option<Floats>,
    ) -> PyResult<Self> {
        let p = build_params(params, restoring.as_deref(), gz_phi, gz)?;
        let inner = nv::NavalVessel::new(
            p,
            rudder.map_or_else(nv::RudderGeometry::default, |r| r.inner),
            fins.map_or_else(nv::FinGeometry::default, |f| f.inner),
        )
        .py()?;
        Ok(Self { inner })
    }
    /// The :class:`NavalParams` (values by MSS name).
    fn params(&self) -> PyNavalParams {
        PyNavalParams { inner: self.inner.params().clone() }
    }
    #[getter]
    fn rudder(&self) -> PyRudderGeometry {
        PyRudderGeometry { inner: *self.inner.rudder() }
    }
    #[getter]
    fn fins(&self) -> PyFinGeometry {
        PyFinGeometry { inner: *self.inner.fins() }
    }
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.mass_matrix())
    }
    fn hydrodynamic_forces(
        &self,
        #[pyo3(from_py_with = arg::nu)] nu: Vector4<f64>,
        #[pyo3(from_py_with = arg::phi)] phi: f64,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.hydrodynamic_forces(&nu, phi)))
    }
    fn coriolis_forces(&self, #[pyo3(from_py_with = arg::nu)] nu: Vector4<f64>) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.coriolis_forces(&nu)))
    }
    fn control_forces(
        &self,
        #[pyo3(from_py_with = arg::u)] u: f64,
        #[pyo3(from_py_with = arg::delta)] delta: f64,
        #[pyo3(from_py_with = arg::n_fins)] n_fins: f64,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.control_forces(u, delta, n_fins)))
    }
    /// x_dot for x of length 6 ([u v p r phi psi]) or 8 (+ [n e]).
    fn state_derivative(
        &self,
        #[pyo3(from_py_with = arg::x)] x: Floats,
        #[pyo3(from_py_with = arg::tau)] tau: Vector4<f64>,
    ) -> PyResult<Out1> {
        match x.len() {
            6 => Ok(Out1::from(&self.inner.state_derivative(&Vector6::from_column_slice(&x), &tau))),
            8 => Ok(Out1::from(&self.inner.state_derivative8(&nv::Vector8::from_column_slice(&x), &tau))),
            n => Err(config_err("x", format!("shape ({n},)"), "shape (6,) or (8,)")),
        }
    }
    fn rk4_step(
        &self,
        #[pyo3(from_py_with = arg::x)] x: Vector6<f64>,
        #[pyo3(from_py_with = arg::tau)] tau: Vector4<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.rk4_step(&x, &tau, h)))
    }
    /// RK4 simulation from x0 = [u v p r phi psi n e]; tau (n_steps, 4), delta and n_fins
    /// (n_steps,) held over each step (None = zero). Returns (n_steps + 1, 8).
    #[pyo3(signature = (x0, h, n_steps, tau = None, delta = None, n_fins = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::x0)] x0: nv::Vector8,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::n_steps)] n_steps: usize,
        #[pyo3(from_py_with = arg::tau)] tau: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::delta)] delta: Option<PyReadonlyArray1<'py, f64>>,
        #[pyo3(from_py_with = arg::n_fins)] n_fins: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        // the core's caps, before the input buffers below are allocated
        marine_core::caps::count("n_steps", n_steps, marine_core::caps::MAX_STEPS as usize).py()?;
        marine_core::caps::elements("n_steps", n_steps.saturating_add(1), 8).py()?;
        let tau_v = table_or_zeros("tau", tau, n_steps, 4)?;
        let d = series_or_zeros("delta", delta, n_steps)?;
        let nf = series_or_zeros("n_fins", n_fins, n_steps)?;
        let model = &self.inner;
        let out = crate::parallel::detach_run(py, n_steps as f64, || {
            model.simulate(&x0, h, n_steps, |k| {
                (Vector4::new(tau_v[4 * k], tau_v[4 * k + 1], tau_v[4 * k + 2], tau_v[4 * k + 3]), d[k], nf[k])
            })
        })?
        .py()?;
        let flat: Vec<f64> = out.iter().flat_map(|x| x.iter().copied()).collect();
        rows_to_py2(py, n_steps + 1, 8, flat)
    }
}

/// The lightly damped pole pair of a transfer function (a frozen result of
/// :meth:`SisoTf.oscillatory_mode`).
///
/// Attributes
/// ----------
/// wn : float
///     Natural frequency ``|p|``, rad/s.
/// zeta : float
///     Damping ratio ``-Re(p) / |p|``, dimensionless.
#[pyclass(module = "marine._core.naval", frozen, get_all)]
pub struct OscillatoryMode {
    wn: f64,
    zeta: f64,
}

#[pymethods]
impl OscillatoryMode {
    fn __repr__(&self) -> String {
        format!("OscillatoryMode(wn={:?}, zeta={:?})", self.wn, self.zeta)
    }
}

/// Linearisation of the reduced model (a frozen result of :meth:`ReducedModel.linearise`):
/// ``dx/dt = A x + B u``, ``y = C x + D u`` with x = [v, p, r, phi, psi_tilde], u = [rudder angle
/// (rad), fin force (N)], y = [phi, psi_tilde].
///
/// Attributes
/// ----------
/// A : numpy.ndarray, shape (5, 5)
///     State matrix ``df/dx`` at x0 (each entry in its row's derivative units per its column's
///     state units, SI).
/// B : numpy.ndarray, shape (5, 2)
///     Input matrix ``g``, state derivative per unit input.
/// C : numpy.ndarray, shape (2, 5)
///     Output matrix ``dh/dx`` (rad/rad, 0/1 selections).
/// D : numpy.ndarray, shape (2, 2)
///     Feedthrough (zero).
#[pyclass(module = "marine._core.naval", frozen, get_all)]
pub struct ReducedStateSpace {
    A: Py<PyArray2<f64>>,
    B: Py<PyArray2<f64>>,
    C: Py<PyArray2<f64>>,
    D: Py<PyArray2<f64>>,
}

#[pymethods]
impl ReducedStateSpace {
    fn __repr__(&self, py: Python<'_>) -> String {
        let (a, b, c) = (self.A.bind(py).shape(), self.B.bind(py).shape(), self.C.bind(py).shape());
        format!("ReducedStateSpace(n_states={}, n_in={}, n_out={})", a[0], b[1], c[0])
    }
}

/// Transfer function G(s) = gain prod(s - z) / prod(s - p).
#[pyclass(name = "SisoTf", module = "marine._core.naval", frozen)]
pub struct PySisoTf {
    inner: nv::SisoTf,
}

pymethods_with_getters! {
impl PySisoTf {
    fields { gain: f64, dc_gain: f64 }
    #[getter]
    fn num<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.num.clone())
    }
    #[getter]
    fn den<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.den.clone())
    }
    #[getter]
    fn poles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<numpy::Complex64>> {
        c64_to_py(py, &self.inner.poles)
    }
    #[getter]
    fn zeros<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<numpy::Complex64>> {
        c64_to_py(py, &self.inner.zeros)
    }
    /// Largest positive real zero q1 (None if minimum phase).
    fn rhp_zero(&self) -> Option<f64> {
        self.inner.rhp_zero()
    }
    /// The :class:`OscillatoryMode` (w_n, zeta) of the complex pole pair with the largest
    /// imaginary part (None without one).
    fn oscillatory_mode(&self) -> Option<OscillatoryMode> {
        self.inner.oscillatory_mode().map(|(wn, zeta)| OscillatoryMode { wn, zeta })
    }
    /// G(j w).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::w)] w: f64,
    ) -> PyResult<Bound<'py, pyo3::types::PyComplex>> {
        let c = self.inner.eval(w);
        crate::convert::finite_result([c.re, c.im])?;
        Ok(pyo3::types::PyComplex::from_doubles(py, c.re, c.im))
    }
}
}

/// Reduced sway-roll-yaw affine model at constant speed, x = [v, p, r, phi, psi_tilde].
#[pyclass(name = "ReducedModel", module = "marine._core.naval", frozen)]
pub struct PyReducedModel {
    inner: nv::ReducedModel,
}

pymethods_with_getters! {
impl PyReducedModel {
    calls { speed: f64 }
    #[new]
    #[pyo3(signature = (speed, params = None, rudder = None, fins = None, restoring = None, gz_phi = None, gz = None))]
    fn new(
        #[pyo3(from_py_with = arg::speed)] speed: f64,
        params: Option<HashMap<String, f64>>,
        rudder: Option<PyRudderGeometry>,
        fins: Option<PyFinGeometry>,
        #[pyo3(from_py_with = arg::restoring)] restoring: Option<String>,
        #[pyo3(from_py_with = arg::gz_phi)] gz_phi: Option<Floats>,
        #[pyo3(from_py_with = arg::gz)] gz: Option<Floats>,
    ) -> PyResult<Self> {
        let p = build_params(params, restoring.as_deref(), gz_phi, gz)?;
        let inner = nv::ReducedModel::new(
            p,
            speed,
            rudder.map_or_else(nv::RudderGeometry::default, |r| r.inner),
            fins.map_or_else(nv::FinGeometry::default, |f| f.inner),
        )
        .py()?;
        Ok(Self { inner })
    }
    #[getter]
    fn rudder(&self) -> PyRudderGeometry {
        PyRudderGeometry { inner: *self.inner.rudder() }
    }
    #[getter]
    fn fins(&self) -> PyFinGeometry {
        PyFinGeometry { inner: *self.inner.fins() }
    }
    /// The :class:`NavalParams` (values by MSS name).
    fn params(&self) -> PyNavalParams {
        PyNavalParams { inner: self.inner.params().clone() }
    }
    fn f(&self, #[pyo3(from_py_with = arg::x)] x: Vector5<f64>) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.f(&x)))
    }
    fn g<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.g())
    }
    fn h(&self, #[pyo3(from_py_with = arg::x)] x: Vector5<f64>) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.h(&x)))
    }
    fn jacobian_f(&self, #[pyo3(from_py_with = arg::x)] x: Vector5<f64>) -> PyResult<Out2> {
        Ok(Out2::from(&self.inner.jacobian_f(&x)))
    }
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.mass_matrix())
    }
    fn coriolis_matrix(&self, #[pyo3(from_py_with = arg::x)] x: Vector5<f64>) -> PyResult<Out2> {
        Ok(Out2::from(&self.inner.coriolis_matrix(&x)))
    }
    fn t_hyd(&self, #[pyo3(from_py_with = arg::x)] x: Vector5<f64>) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.t_hyd(&x)))
    }
    fn t_cs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.t_cs())
    }
    #[pyo3(signature = (x, u, w_h = None))]
    fn derivative(
        &self,
        #[pyo3(from_py_with = arg::x)] x: Vector5<f64>,
        #[pyo3(from_py_with = arg::u)] u: Vector2<f64>,
        #[pyo3(from_py_with = arg::w_h)] w_h: Option<Vector2<f64>>,
    ) -> PyResult<Out1> {
        let w = w_h.unwrap_or_else(Vector2::zeros);
        Ok(Out1::from(&self.inner.derivative(&x, &u, &w)))
    }
    /// The :class:`ReducedStateSpace` (A, B, C, D) at x0 (default 0).
    #[pyo3(signature = (x0 = None))]
    fn linearise(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::x0)] x0: Option<Vector5<f64>>,
    ) -> PyResult<ReducedStateSpace> {
        let x0 = x0.unwrap_or_else(Vector5::zeros);
        let (A, B, C, D) = self.inner.linearise(&x0);
        Ok(ReducedStateSpace {
            A: to_py2(py, &A)?.unbind(),
            B: to_py2(py, &B)?.unbind(),
            C: to_py2(py, &C)?.unbind(),
            D: to_py2(py, &D)?.unbind(),
        })
    }
    /// Input j (0 rudder angle, 1 fin force) -> roll transfer function at x = 0.
    fn input_to_roll(&self, #[pyo3(from_py_with = arg::input)] input: usize) -> PyResult<PySisoTf> {
        Ok(PySisoTf { inner: nv::input_to_roll(&self.inner, input).py()? })
    }
    /// RK4 simulation; u and w_h of shape (n_steps, 2) held over each step (None = zero).
    #[pyo3(signature = (x0, h, n_steps, u = None, w_h = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::x0)] x0: Vector5<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::n_steps)] n_steps: usize,
        #[pyo3(from_py_with = arg::u)] u: Option<PyReadonlyArray2<'py, f64>>,
        #[pyo3(from_py_with = arg::w_h)] w_h: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        // the core's caps, before the input buffers below are allocated
        marine_core::caps::count("n_steps", n_steps, marine_core::caps::MAX_STEPS as usize).py()?;
        marine_core::caps::elements("n_steps", n_steps.saturating_add(1), 8).py()?;
        let uv = table_or_zeros("u", u, n_steps, 2)?;
        let wv = table_or_zeros("w_h", w_h, n_steps, 2)?;
        let model = &self.inner;
        let out = crate::parallel::detach_run(py, n_steps as f64, || {
                model.simulate(&x0, h, n_steps, |k, _x| {
                    (Vector2::new(uv[2 * k], uv[2 * k + 1]), Vector2::new(wv[2 * k], wv[2 * k + 1]))
                })
            })?
            .py()?;
        let flat: Vec<f64> = out.iter().flat_map(|x| x.iter().copied()).collect();
        rows_to_py2(py, n_steps + 1, 5, flat)
    }
}
}

/// The MSS default :class:`NavalParams`.
#[pyfunction(name = "default_params")]
fn naval_default_params() -> PyNavalParams {
    PyNavalParams { inner: nv::NavalParams::default() }
}

crate::convert::register! {
    PyRudderGeometry, PySeawayRun, PyFinGeometry, PyRudderMachinery, PyFinMachinery, PyNavalVessel, PyReducedModel,
    PySisoTf, OscillatoryMode, PyNavalParams, ReducedStateSpace, fn naval_default_params
}
