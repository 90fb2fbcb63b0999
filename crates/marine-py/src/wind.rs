//! Bindings of `marine_core::wind`: relative wind, wind loads (Isherwood, Blendermann), gust spectra.

use marine_core::wind::{
    self, Blendermann, BlendermannParams, GustSpectrum, GustingWind, Isherwood, ShipType, WindModel,
};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{Floats, arg, rows_to_py2, to_py1, vec_finite};
use crate::errors::{IntoPyResult, config_err};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;
type Arr2<'py> = Bound<'py, PyArray2<f64>>;

crate::convert::f64_record! {
    /// Relative wind of eq (2.26) (a frozen result; ``marine.environment.RelativeWind``).
    ///
    /// Attributes
    /// ----------
    /// u_rw, v_rw : float
    ///     Ship velocity relative to the air, body frame, m/s.
    /// speed : float
    ///     Relative wind speed V_rw, m/s.
    /// gamma : float
    ///     Angle of attack gamma_rw = -atan2(v_rw, u_rw), rad (0 = head wind).
    PyRelativeWind = "RelativeWind" in "marine._core.wind" from wind::RelativeWind { u_rw, v_rw, speed, gamma }
}

/// Relative wind (eq 2.26) of a ship (u, v m/s body frame; psi rad) in wind v_w (m/s) flowing
/// towards beta_w (rad).
#[pyfunction]
fn relative_wind(
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::v)] v: f64,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::v_w)] v_w: f64,
    #[pyo3(from_py_with = arg::beta_w)] beta_w: f64,
) -> PyResult<PyRelativeWind> {
    Ok(PyRelativeWind::from(&wind::relative_wind(u, v, psi, v_w, beta_w).py()?))
}

/// Wind direction "flows towards" (rad) from the meteorological "comes from" direction (rad).
#[pyfunction(name = "flow_direction_from_met")]
fn wind_flow_direction_from_met(#[pyo3(from_py_with = arg::direction_from)] direction_from: f64) -> f64 {
    wind::flow_direction_from_met(direction_from)
}

/// Names of the Blendermann (1994) ship types.
#[pyfunction]
fn blendermann_ship_types() -> Vec<&'static str> {
    ShipType::ALL.iter().map(|t| t.name()).collect()
}

crate::convert::f64_record! {
    /// The published Blendermann (1994) coefficients of a ship type (a frozen result).
    ///
    /// Attributes
    /// ----------
    /// cd_t : float
    ///     Transverse drag coefficient CD_t, dimensionless.
    /// cd_l_af_bow : float
    ///     Longitudinal drag coefficient CD_l_AF(0) (wind from ahead), dimensionless.
    /// cd_l_af_stern : float
    ///     Longitudinal drag coefficient CD_l_AF(pi) (wind from astern), dimensionless.
    /// delta : float
    ///     Cross-force parameter delta, dimensionless.
    /// kappa : float
    ///     Rolling-moment factor kappa, dimensionless.
    PyBlendermannParams = "BlendermannParams" in "marine._core.wind" from BlendermannParams {
        cd_t, cd_l_af_bow, cd_l_af_stern, delta, kappa,
    }
}

/// ``WindLoadModel.blendermann``'s ``params``: a ``BlendermannParams`` or the five floats
/// (CD_t, CD_l_AF(0), CD_l_AF(pi), delta, kappa).
impl<'py> crate::convert::Arg<'py> for BlendermannParams {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        if let Ok(p) = ob.cast::<PyBlendermannParams>() {
            let p = p.get();
            return Ok(Self {
                cd_t: p.cd_t,
                cd_l_af_bow: p.cd_l_af_bow,
                cd_l_af_stern: p.cd_l_af_stern,
                delta: p.delta,
                kappa: p.kappa,
            });
        }
        let [cd_t, cd_l_af_bow, cd_l_af_stern, delta, kappa] = <[f64; 5]>::extract_arg(name, ob)?;
        Ok(Self { cd_t, cd_l_af_bow, cd_l_af_stern, delta, kappa })
    }
}

/// Published Blendermann parameters (CD_t, CD_l_AF(0), CD_l_AF(pi), delta, kappa) of a ship type.
#[pyfunction]
fn blendermann_params(ship_type: &str) -> PyResult<PyBlendermannParams> {
    Ok(PyBlendermannParams::from(&ShipType::from_name(ship_type).py()?.params()))
}

/// Wind load model (Isherwood 1972 or Blendermann 1994) with the ship's areas.
#[pyclass(frozen, module = "marine._core.wind")]
pub(crate) struct WindLoadModel {
    pub(crate) inner: WindModel,
}

#[pymethods]
impl WindLoadModel {
    /// Isherwood (1972) model from ship data (m, m^2).
    #[staticmethod]
    fn isherwood(
        #[pyo3(from_py_with = arg::l_oa)] l_oa: f64,
        #[pyo3(from_py_with = arg::b)] b: f64,
        #[pyo3(from_py_with = arg::a_l)] a_l: f64,
        #[pyo3(from_py_with = arg::a_f)] a_f: f64,
        #[pyo3(from_py_with = arg::a_ss)] a_ss: f64,
        #[pyo3(from_py_with = arg::s)] s: f64,
        #[pyo3(from_py_with = arg::c)] c: f64,
        #[pyo3(from_py_with = arg::m)] m: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: WindModel::Isherwood(Isherwood::new(l_oa, b, a_l, a_f, a_ss, s, c, m).py()?) })
    }

    /// Blendermann (1994) model: params = ``BlendermannParams`` or (CD_t, CD_l_AF(0), CD_l_AF(pi),
    /// delta, kappa).
    #[staticmethod]
    fn blendermann(
        #[pyo3(from_py_with = arg::params)] params: BlendermannParams,
        #[pyo3(from_py_with = arg::a_f)] a_f: f64,
        #[pyo3(from_py_with = arg::a_l)] a_l: f64,
        #[pyo3(from_py_with = arg::l_oa)] l_oa: f64,
        #[pyo3(from_py_with = arg::s_h)] s_h: f64,
        #[pyo3(from_py_with = arg::s_l)] s_l: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: WindModel::Blendermann(Blendermann::new(params, a_f, a_l, l_oa, s_h, s_l).py()?) })
    }

    /// Coefficients (n, 4): columns C_X, C_Y, C_K, C_N at angles of attack gamma (rad).
    fn coefficients<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::gamma)] gamma: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Arr2<'py>> {
        let g = vec_finite("gamma", &gamma)?;
        let mut out = Vec::with_capacity(4 * g.len());
        for &x in &g {
            let c = self.inner.coefficients(x);
            out.extend_from_slice(&[c.c_x, c.c_y, c.c_k, c.c_n]);
        }
        rows_to_py2(py, g.len(), 4, out)
    }

    /// Loads (n, 4): X, Y, K, N (N, N m) for relative speeds V_rw (m/s) and angles gamma (rad).
    fn loads<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::rho_a)] rho_a: f64,
        #[pyo3(from_py_with = arg::speed)] speed: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::gamma)] gamma: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Arr2<'py>> {
        let v = vec_finite("speed", &speed)?;
        let g = vec_finite("gamma", &gamma)?;
        if v.len() != g.len() {
            return Err(config_err("gamma", format!("length {}", g.len()), &format!("length {} (as speed)", v.len())));
        }
        let mut out = Vec::with_capacity(4 * v.len());
        for (&s, &x) in v.iter().zip(&g) {
            out.extend_from_slice(self.inner.loads(rho_a, s, x).py()?.as_slice());
        }
        rows_to_py2(py, v.len(), 4, out)
    }

    /// Loads [X, Y, K, N] on a ship (u, v m/s; psi rad) in wind V_w (m/s) flowing towards beta_w (rad).
    fn loads_on_ship<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::rho_a)] rho_a: f64,
        #[pyo3(from_py_with = arg::u)] u: f64,
        #[pyo3(from_py_with = arg::v)] v: f64,
        #[pyo3(from_py_with = arg::psi)] psi: f64,
        #[pyo3(from_py_with = arg::v_w)] v_w: f64,
        #[pyo3(from_py_with = arg::beta_w)] beta_w: f64,
    ) -> PyResult<Arr1<'py>> {
        let t = self.inner.loads_on_ship(rho_a, u, v, psi, v_w, beta_w).py()?;
        to_py1(py, t.as_slice().to_vec())
    }
}

/// Gust spectrum S(omega) ((m/s)^2 s/rad) at omega (rad/s); kind 'harris' or 'norsok'.
#[pyfunction]
#[pyo3(signature = (kind, omega, u10, kappa, length, z))]
fn gust_spectrum<'py>(
    py: Python<'py>,
    kind: &str,
    #[pyo3(from_py_with = arg::omega)] omega: Floats,
    #[pyo3(from_py_with = arg::u10)] u10: f64,
    #[pyo3(from_py_with = arg::kappa)] kappa: f64,
    #[pyo3(from_py_with = arg::length)] length: f64,
    #[pyo3(from_py_with = arg::z)] z: f64,
) -> PyResult<Arr1<'py>> {
    let s = GustSpectrum::parse(kind, u10, kappa, length, z).py()?;
    to_py1(py, omega.iter().map(|&x| s.s_omega(x)).collect())
}

/// A synthesised gusting wind record (a frozen result of ``gusting_wind``).
///
/// Attributes
/// ----------
/// speed : numpy.ndarray, shape (n,)
///     Wind speed (mean + gust) at the times t, m/s.
/// variance : float
///     Variance of the synthesised gust, sum a_i^2 / 2, (m/s)^2.
#[pyclass(name = "GustingWind", module = "marine._core.wind", frozen, get_all)]
struct PyGustingWind {
    speed: Py<PyArray1<f64>>,
    variance: f64,
}

#[pymethods]
impl PyGustingWind {
    fn __repr__(&self, py: Python<'_>) -> String {
        use numpy::PyUntypedArrayMethods;
        format!("GustingWind(n={}, variance={:?})", self.speed.bind(py).len(), self.variance)
    }
}

/// Gusting wind speed (m/s) at times t (s) and the synthesised gust variance ((m/s)^2).
#[pyfunction]
#[pyo3(signature = (kind, u10, t, omega_min, omega_max, n, seed, kappa, length, z))]
fn gusting_wind<'py>(
    py: Python<'py>,
    kind: &str,
    #[pyo3(from_py_with = arg::u10)] u10: f64,
    #[pyo3(from_py_with = arg::t)] t: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::omega_min)] omega_min: f64,
    #[pyo3(from_py_with = arg::omega_max)] omega_max: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::seed)] seed: u64,
    #[pyo3(from_py_with = arg::kappa)] kappa: f64,
    #[pyo3(from_py_with = arg::length)] length: f64,
    #[pyo3(from_py_with = arg::z)] z: f64,
) -> PyResult<PyGustingWind> {
    let s = GustSpectrum::parse(kind, u10, kappa, length, z).py()?;
    let ts = vec_finite("t", &t)?;
    let g = GustingWind::new(&s, omega_min, omega_max, n, seed).py()?;
    let v = py.detach(|| ts.iter().map(|&x| g.speed(x)).collect::<Vec<f64>>());
    Ok(PyGustingWind { speed: to_py1(py, v)?.unbind(), variance: g.variance() })
}

crate::convert::register! {
    PyRelativeWind, fn relative_wind, fn wind_flow_direction_from_met, fn blendermann_ship_types, PyBlendermannParams,
    fn blendermann_params, WindLoadModel, fn gust_spectrum, PyGustingWind, fn gusting_wind
}
