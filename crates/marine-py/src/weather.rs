//! Bindings of `marine_core::{wind, current, disturbance, seakeeping}`.

use marine_core::current::{self, SlowCurrent};
use marine_core::disturbance::{BiasModel, WaveFrequencyModel, WfParams};
use marine_core::error::MarineError;
use marine_core::seakeeping::{self, LinearRoll, RollHull, RollModel, RollWaveResponse};
use marine_core::wind::{
    self, Blendermann, BlendermannParams, GustSpectrum, GustingWind, Isherwood, ShipType, WindModel,
};
use nalgebra::Vector3;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{rows_to_py2, svec, to_py1, vec_finite};
use crate::errors::{IntoPyResult, config_err};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;
type Arr2<'py> = Bound<'py, PyArray2<f64>>;

// ------------------------------------------------------------------------------ wind

/// Relative wind (eq 2.26): returns (u_rw, v_rw, V_rw, gamma_rw); beta_w = direction the wind flows towards (rad).
#[pyfunction]
fn relative_wind(
    #[pyo3(from_py_with = crate::convert::arg::u)] u: f64,
    #[pyo3(from_py_with = crate::convert::arg::v)] v: f64,
    #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
    #[pyo3(from_py_with = crate::convert::arg::v_w)] v_w: f64,
    #[pyo3(from_py_with = crate::convert::arg::beta_w)] beta_w: f64,
) -> PyResult<(f64, f64, f64, f64)> {
    let r = wind::relative_wind(u, v, psi, v_w, beta_w).py()?;
    Ok((r.u_rw, r.v_rw, r.speed, r.gamma))
}

/// Wind direction "flows towards" (rad) from the meteorological "comes from" direction (rad).
#[pyfunction]
fn wind_flow_direction_from_met(
    #[pyo3(from_py_with = crate::convert::arg::direction_from)] direction_from: f64,
) -> f64 {
    wind::flow_direction_from_met(direction_from)
}

/// Names of the Blendermann (1994) ship types.
#[pyfunction]
fn blendermann_ship_types() -> Vec<&'static str> {
    ShipType::ALL.iter().map(|t| t.name()).collect()
}

/// Published Blendermann parameters (CD_t, CD_l_AF(0), CD_l_AF(pi), delta, kappa) of a ship type.
#[pyfunction]
fn blendermann_params(ship_type: &str) -> PyResult<(f64, f64, f64, f64, f64)> {
    let p = ShipType::from_name(ship_type).py()?.params();
    Ok((p.cd_t, p.cd_l_af_bow, p.cd_l_af_stern, p.delta, p.kappa))
}

/// Wind load model (Isherwood 1972 or Blendermann 1994) with the ship's areas.
#[pyclass(frozen, module = "marine._core")]
pub(crate) struct WindLoadModel {
    pub(crate) inner: WindModel,
}

#[pymethods]
impl WindLoadModel {
    /// Isherwood (1972) model from ship data (m, m^2).
    #[staticmethod]
    fn isherwood(
        #[pyo3(from_py_with = crate::convert::arg::l_oa)] l_oa: f64,
        #[pyo3(from_py_with = crate::convert::arg::b)] b: f64,
        #[pyo3(from_py_with = crate::convert::arg::a_l)] a_l: f64,
        #[pyo3(from_py_with = crate::convert::arg::a_f)] a_f: f64,
        #[pyo3(from_py_with = crate::convert::arg::a_ss)] a_ss: f64,
        #[pyo3(from_py_with = crate::convert::arg::s)] s: f64,
        #[pyo3(from_py_with = crate::convert::arg::c)] c: f64,
        #[pyo3(from_py_with = crate::convert::arg::m)] m: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: WindModel::Isherwood(Isherwood::new(l_oa, b, a_l, a_f, a_ss, s, c, m).py()?) })
    }

    /// Blendermann (1994) model: params = (CD_t, CD_l_AF(0), CD_l_AF(pi), delta, kappa).
    #[staticmethod]
    fn blendermann(
        #[pyo3(from_py_with = crate::convert::arg::params)] params: [f64; 5],
        #[pyo3(from_py_with = crate::convert::arg::a_f)] a_f: f64,
        #[pyo3(from_py_with = crate::convert::arg::a_l)] a_l: f64,
        #[pyo3(from_py_with = crate::convert::arg::l_oa)] l_oa: f64,
        #[pyo3(from_py_with = crate::convert::arg::s_h)] s_h: f64,
        #[pyo3(from_py_with = crate::convert::arg::s_l)] s_l: f64,
    ) -> PyResult<Self> {
        let p = BlendermannParams {
            cd_t: params[0],
            cd_l_af_bow: params[1],
            cd_l_af_stern: params[2],
            delta: params[3],
            kappa: params[4],
        };
        Ok(Self { inner: WindModel::Blendermann(Blendermann::new(p, a_f, a_l, l_oa, s_h, s_l).py()?) })
    }

    /// Coefficients (n, 4): columns C_X, C_Y, C_K, C_N at angles of attack gamma (rad).
    fn coefficients<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::gamma)] gamma: PyReadonlyArray1<'py, f64>,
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
        #[pyo3(from_py_with = crate::convert::arg::rho_a)] rho_a: f64,
        #[pyo3(from_py_with = crate::convert::arg::speed)] speed: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::gamma)] gamma: PyReadonlyArray1<'py, f64>,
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
        #[pyo3(from_py_with = crate::convert::arg::rho_a)] rho_a: f64,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: f64,
        #[pyo3(from_py_with = crate::convert::arg::v)] v: f64,
        #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
        #[pyo3(from_py_with = crate::convert::arg::v_w)] v_w: f64,
        #[pyo3(from_py_with = crate::convert::arg::beta_w)] beta_w: f64,
    ) -> PyResult<Arr1<'py>> {
        let t = self.inner.loads_on_ship(rho_a, u, v, psi, v_w, beta_w).py()?;
        to_py1(py, t.as_slice().to_vec())
    }
}

fn gust_spectrum_of(kind: &str, u10: f64, kappa: f64, length: f64, z: f64) -> PyResult<GustSpectrum> {
    let s = match kind {
        "harris" => GustSpectrum::Harris { u10, kappa, length },
        "norsok" => GustSpectrum::Norsok { u10, z },
        other => return Err(config_err("gust.spectrum", other, "'harris' or 'norsok'")),
    };
    s.validate().py()?;
    Ok(s)
}

/// Gust spectrum S(omega) ((m/s)^2 s/rad) at omega (rad/s); kind 'harris' or 'norsok'.
#[pyfunction]
#[pyo3(signature = (kind, omega, u10, kappa = 0.0026, length = 1800.0, z = 10.0))]
fn gust_spectrum<'py>(
    py: Python<'py>,
    kind: &str,
    #[pyo3(from_py_with = crate::convert::arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::u10)] u10: f64,
    #[pyo3(from_py_with = crate::convert::arg::kappa)] kappa: f64,
    #[pyo3(from_py_with = crate::convert::arg::length)] length: f64,
    #[pyo3(from_py_with = crate::convert::arg::z)] z: f64,
) -> PyResult<Arr1<'py>> {
    let s = gust_spectrum_of(kind, u10, kappa, length, z)?;
    let w = vec_finite("omega", &omega)?;
    to_py1(py, w.iter().map(|&x| s.s_omega(x)).collect())
}

/// Gusting wind speed at times t (s): returns (speed (m/s), synthesised gust variance (m/s)^2).
#[pyfunction]
#[pyo3(signature = (kind, u10, t, omega_min, omega_max, n, seed, kappa = 0.0026, length = 1800.0, z = 10.0))]
fn gusting_wind<'py>(
    py: Python<'py>,
    kind: &str,
    #[pyo3(from_py_with = crate::convert::arg::u10)] u10: f64,
    #[pyo3(from_py_with = crate::convert::arg::t)] t: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::omega_min)] omega_min: f64,
    #[pyo3(from_py_with = crate::convert::arg::omega_max)] omega_max: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
    #[pyo3(from_py_with = crate::convert::arg::kappa)] kappa: f64,
    #[pyo3(from_py_with = crate::convert::arg::length)] length: f64,
    #[pyo3(from_py_with = crate::convert::arg::z)] z: f64,
) -> PyResult<(Arr1<'py>, f64)> {
    let s = gust_spectrum_of(kind, u10, kappa, length, z)?;
    let ts = vec_finite("t", &t)?;
    let g = GustingWind::new(&s, omega_min, omega_max, n, seed).py()?;
    let v = py.detach(|| ts.iter().map(|&x| g.speed(x)).collect::<Vec<f64>>());
    Ok((to_py1(py, v)?, g.variance()))
}

// ------------------------------------------------------------------------------ current

/// Body-frame current (u_c, v_c) (m/s), eq (2.28); beta_c = direction the current flows towards (rad).
#[pyfunction]
fn current_body(
    #[pyo3(from_py_with = crate::convert::arg::v_c)] v_c: f64,
    #[pyo3(from_py_with = crate::convert::arg::beta_c)] beta_c: f64,
    #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
) -> (f64, f64) {
    current::current_body(v_c, beta_c, psi)
}

/// Relative velocity (eq 2.29): returns (nu_r = [u_r, v_r, r], U_cr, beta_r).
#[pyfunction]
fn relative_velocity<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::psi)] psi: f64,
    #[pyo3(from_py_with = crate::convert::arg::v_c)] v_c: f64,
    #[pyo3(from_py_with = crate::convert::arg::beta_c)] beta_c: f64,
) -> PyResult<(Arr1<'py>, f64, f64)> {
    let nu: Vector3<f64> = svec("nu", &nu)?;
    let r = current::relative_velocity(&nu, psi, v_c, beta_c).py()?;
    Ok((to_py1(py, r.nu_r.as_slice().to_vec())?, r.speed, r.beta_r))
}

/// Slowly varying current: (n, 2) rows (V_c m/s, beta_c rad) after each step h (s).
#[pyfunction]
#[pyo3(signature = (speed, speed_sigma, direction, direction_sigma, time_constant, h, n, seed))]
fn slow_current<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::speed)] speed: f64,
    #[pyo3(from_py_with = crate::convert::arg::speed_sigma)] speed_sigma: f64,
    #[pyo3(from_py_with = crate::convert::arg::direction)] direction: f64,
    #[pyo3(from_py_with = crate::convert::arg::direction_sigma)] direction_sigma: f64,
    #[pyo3(from_py_with = crate::convert::arg::time_constant)] time_constant: f64,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut c = SlowCurrent::new(speed, speed_sigma, direction, direction_sigma, time_constant, seed).py()?;
    let rows = py.detach(move || c.simulate(h, n)).py()?;
    let flat: Vec<f64> = rows.iter().flat_map(|&(a, b)| [a, b]).collect();
    rows_to_py2(py, n, 2, flat)
}

// ------------------------------------------------------------------------------ disturbance

/// Wiener bias (eq 4.3): (n, 3) bias after each step h (s); q_b intensities, b0 initial value.
#[pyfunction]
fn bias_wiener<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::q_b)] q_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::b0)] b0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut m = BiasModel::wiener(svec("q_b", &q_b)?, svec("b0", &b0)?, seed).py()?;
    let out = py.detach(move || m.simulate(h, n)).py()?;
    rows_to_py2(py, n, 3, out)
}

/// First-order Gauss-Markov bias b_dot = -b/T + w_b: (n, 3) after each step h (s).
#[pyfunction]
fn bias_gauss_markov<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::q_b)] q_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::t_b)] t_b: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::b0)] b0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
) -> PyResult<Arr2<'py>> {
    let mut m = BiasModel::gauss_markov(svec("q_b", &q_b)?, svec("t_b", &t_b)?, svec("b0", &b0)?, seed).py()?;
    let out = py.detach(move || m.simulate(h, n)).py()?;
    rows_to_py2(py, n, 3, out)
}

/// Second-order WF motion (eq 4.4) for surge, sway, yaw: (n, 3) eta_WF after each step h (s).
#[pyfunction]
#[pyo3(signature = (w0, lam, sigma_w, h, n, seed, stationary = true))]
fn wave_frequency_motion<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::w0)] w0: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::lam)] lam: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::sigma_w)] sigma_w: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
    stationary: bool,
) -> PyResult<Arr2<'py>> {
    let w0: Vector3<f64> = svec("w0", &w0)?;
    let lam: Vector3<f64> = svec("lam", &lam)?;
    let sw: Vector3<f64> = svec("sigma_w", &sigma_w)?;
    let p = |j: usize| WfParams { w0: w0[j], lambda: lam[j], sigma_w: sw[j] };
    let mut m = WaveFrequencyModel::new([p(0), p(1), p(2)], h, seed, stationary).py()?;
    let out = py.detach(move || m.simulate(n)).py()?;
    rows_to_py2(py, n, 3, out)
}

// ------------------------------------------------------------------------------ seakeeping

/// Roll damping ratio at speed u (m/s), linear interpolation in Table 3.1.
#[pyfunction]
fn roll_zeta_from_speed(#[pyo3(from_py_with = crate::convert::arg::u)] u: f64) -> PyResult<f64> {
    seakeeping::zeta_from_speed(u).py()
}

/// Linear roll coefficients from hull data (eqs 3.8-3.10): returns (a, b, c, w0, zeta, K).
#[pyfunction]
#[pyo3(signature = (gm_t, boa, volume, zeta, rho = 1025.0))]
fn linear_roll_from_hull(
    #[pyo3(from_py_with = crate::convert::arg::gm_t)] gm_t: f64,
    #[pyo3(from_py_with = crate::convert::arg::boa)] boa: f64,
    #[pyo3(from_py_with = crate::convert::arg::volume)] volume: f64,
    #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
    #[pyo3(from_py_with = crate::convert::arg::rho)] rho: f64,
) -> PyResult<(f64, f64, f64, f64, f64, f64)> {
    let l = LinearRoll::from_hull(&RollHull { gm_t, boa, volume, rho }, zeta).py()?;
    crate::convert::finite(Ok((l.a, l.b, l.c, l.w0(), l.zeta(), l.gain())))
}

/// Roll RAO per unit wave slope (eq 3.16) at wave frequencies omega (rad/s): complex array.
#[pyfunction]
fn roll_rao<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::chi)] chi: f64,
    #[pyo3(from_py_with = crate::convert::arg::u)] u: f64,
    #[pyo3(from_py_with = crate::convert::arg::w0)] w0: f64,
    #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    // same argument checks as the spectrum
    let w = vec_finite("omega", &omega)?;
    let zeros = vec![0.0; w.len()];
    seakeeping::roll_spectrum(&w, &zeros, chi, u, w0, zeta).py()?;
    let mut out: Vec<Complex64> = Vec::with_capacity(w.len());
    for (i, &x) in w.iter().enumerate() {
        let r = seakeeping::roll_rao(x, chi, u, w0, zeta);
        if !(r.re.is_finite() && r.im.is_finite()) {
            let e = MarineError::numerical("roll_rao", format!("non-finite RAO {r} at omega[{i}] = {x:e} rad/s"));
            return Err(e).py();
        }
        out.push(Complex64::new(r.re, r.im));
    }
    Ok(out.into_pyarray(py))
}

/// Roll spectrum (eq 3.1) on the wave grid: returns (w_e, S_phi per wave freq, S_phi per encounter freq).
#[pyfunction]
fn roll_spectrum<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::s_elev)] s_elev: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::chi)] chi: f64,
    #[pyo3(from_py_with = crate::convert::arg::u)] u: f64,
    #[pyo3(from_py_with = crate::convert::arg::w0)] w0: f64,
    #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
) -> PyResult<(Arr1<'py>, Arr1<'py>, Arr1<'py>)> {
    let (we, sw, se) =
        seakeeping::roll_spectrum(&vec_finite("omega", &omega)?, &vec_finite("s_elev", &s_elev)?, chi, u, w0, zeta)
            .py()?;
    Ok((to_py1(py, we)?, to_py1(py, sw)?, to_py1(py, se)?))
}

fn samples(name: &str, a: &PyReadonlyArray1<'_, f64>, n: usize) -> PyResult<Vec<f64>> {
    marine_core::caps::elements("n", n, 2).py()?;
    let v = vec_finite(name, a)?;
    match v.len() {
        1 => Ok(vec![v[0]; n]),
        m if m == n => Ok(v),
        m => Err(config_err(name, format!("length {m}"), &format!("length 1 or {n}"))),
    }
}

/// Roll time series (eq 3.19) at t_k = k h, k = 0..n-1, by RAO superposition with the encounter
/// phase integrated online; chi, u per sample (length n) or constant (length 1).
#[pyfunction]
fn roll_time_series<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::amp)] amp: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::eps)] eps: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::w0)] w0: f64,
    #[pyo3(from_py_with = crate::convert::arg::zeta)] zeta: f64,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::chi)] chi: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let chi = samples("chi", &chi, n)?;
    let u = samples("u", &u, n)?;
    if n == 0 {
        return Err(config_err("n", n, "at least 1 sample"));
    }
    let mut r = RollWaveResponse::new(
        &vec_finite("omega", &omega)?,
        &vec_finite("amp", &amp)?,
        &vec_finite("eps", &eps)?,
        w0,
        zeta,
        chi[0],
        u[0],
    )
    .py()?;
    let out = py.detach(move || r.time_series(h, &chi, &u)).py()?;
    to_py1(py, out)
}

/// Integrates the (nonlinear) roll ODE with RK4 forced by the wave slope of the given components
/// (f = c * sin(chi) * slope): returns (n, 2) rows [phi, p], t_k = k h.
#[pyfunction]
#[pyo3(signature = (a, b, c, h, n, phi0 = 0.0, p0 = 0.0, k_p_abs = 0.0, k_phi3 = 0.0, omega = None, amp = None, eps = None, chi = None, u = None))]
fn roll_ode<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::a)] a: f64,
    #[pyo3(from_py_with = crate::convert::arg::b)] b: f64,
    #[pyo3(from_py_with = crate::convert::arg::c)] c: f64,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    #[pyo3(from_py_with = crate::convert::arg::n)] n: usize,
    #[pyo3(from_py_with = crate::convert::arg::phi0)] phi0: f64,
    #[pyo3(from_py_with = crate::convert::arg::p0)] p0: f64,
    #[pyo3(from_py_with = crate::convert::arg::k_p_abs)] k_p_abs: f64,
    #[pyo3(from_py_with = crate::convert::arg::k_phi3)] k_phi3: f64,
    #[pyo3(from_py_with = crate::convert::arg::omega)] omega: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = crate::convert::arg::amp)] amp: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = crate::convert::arg::eps)] eps: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = crate::convert::arg::chi)] chi: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = crate::convert::arg::u)] u: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Arr2<'py>> {
    if n == 0 {
        return Err(config_err("n", n, "at least 1 sample"));
    }
    marine_core::caps::elements("n", n, 2).py()?;
    let model = RollModel::new(LinearRoll::new(a, b, c).py()?, k_p_abs, k_phi3).py()?;
    let chi = match chi {
        Some(x) => samples("chi", &x, n)?,
        None => vec![std::f64::consts::FRAC_PI_2; n],
    };
    let u = match u {
        Some(x) => samples("u", &x, n)?,
        None => vec![0.0; n],
    };
    let get = |name: &str, x: Option<PyReadonlyArray1<'py, f64>>| -> PyResult<Vec<f64>> {
        x.map_or_else(|| Ok(Vec::new()), |x| vec_finite(name, &x))
    };
    let (omega, amp, eps) = (get("omega", omega)?, get("amp", amp)?, get("eps", eps)?);
    let l = model.linear;
    // w0/zeta of the response only matter for its RAO output, unused by the ODE (over-damped ok)
    let mut waves = RollWaveResponse::new(&omega, &amp, &eps, l.w0(), l.zeta().min(1.0), chi[0], u[0]).py()?;
    let out = py.detach(move || seakeeping::simulate_roll_ode(&model, &mut waves, [phi0, p0], h, &chi, &u)).py()?;
    rows_to_py2(py, n, 2, out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(relative_wind, m)?)?;
    m.add_function(wrap_pyfunction!(wind_flow_direction_from_met, m)?)?;
    m.add_function(wrap_pyfunction!(blendermann_ship_types, m)?)?;
    m.add_function(wrap_pyfunction!(blendermann_params, m)?)?;
    m.add_class::<WindLoadModel>()?;
    m.add_function(wrap_pyfunction!(gust_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(gusting_wind, m)?)?;
    m.add_function(wrap_pyfunction!(current_body, m)?)?;
    m.add_function(wrap_pyfunction!(relative_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(slow_current, m)?)?;
    m.add_function(wrap_pyfunction!(bias_wiener, m)?)?;
    m.add_function(wrap_pyfunction!(bias_gauss_markov, m)?)?;
    m.add_function(wrap_pyfunction!(wave_frequency_motion, m)?)?;
    m.add_function(wrap_pyfunction!(roll_zeta_from_speed, m)?)?;
    m.add_function(wrap_pyfunction!(linear_roll_from_hull, m)?)?;
    m.add_function(wrap_pyfunction!(roll_rao, m)?)?;
    m.add_function(wrap_pyfunction!(roll_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(roll_time_series, m)?)?;
    m.add_function(wrap_pyfunction!(roll_ode, m)?)?;
    Ok(())
}
