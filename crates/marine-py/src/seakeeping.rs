//! Bindings of `marine_core::seakeeping`: linear roll, roll RAO, spectrum, time series and ODE (thesis Ch. 3)
//! and Table 3.1.

use marine_core::error::MarineError;
use marine_core::seakeeping::{self, LinearRoll, RollHull, RollModel, RollWaveResponse};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::convert::{arg, pymethods_with_getters, rows_to_py2, to_py1, vec_finite};
use crate::errors::{IntoPyResult, config_err};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;
type Arr2<'py> = Bound<'py, PyArray2<f64>>;

/// Roll damping ratio at speed u (m/s), linear interpolation in Table 3.1.
#[pyfunction]
fn roll_zeta_from_speed(#[pyo3(from_py_with = arg::u)] u: f64) -> PyResult<f64> {
    seakeeping::zeta_from_speed(u).py()
}

/// Linear roll model ``a phi'' + b phi' + c phi = f`` (eq 3.6) (a frozen value).
///
/// ``LinearRoll(a, b, c)`` from the coefficients (``a``, ``c`` > 0, ``b`` >= 0) or
/// ``LinearRoll.from_hull(gm_t, boa, volume, zeta, rho)`` from hull data (eqs 3.8-3.10).
///
/// Attributes
/// ----------
/// a : float
///     Inertia including added inertia, kg m^2.
/// b : float
///     Linear damping, N m s/rad.
/// c : float
///     Restoring rho g Vol GM_t, N m/rad.
/// w0 : float
///     Natural frequency sqrt(c / a), rad/s (eq 3.8).
/// zeta : float
///     Damping ratio b / (2 sqrt(c a)) (eq 3.8).
/// gain : float
///     Static gain K = 1 / c, rad/(N m) (eq 3.8).
#[pyclass(name = "LinearRoll", module = "marine._core.seakeeping", frozen, eq)]
#[derive(PartialEq)]
struct PyLinearRoll {
    inner: LinearRoll,
}

pymethods_with_getters! {
impl PyLinearRoll {
    fields {
        a: f64,
        b: f64,
        c: f64,
    }
    calls {
        w0: f64,
        zeta: f64,
        gain: f64,
    }
    #[new]
    fn new(
        #[pyo3(from_py_with = arg::a)] a: f64,
        #[pyo3(from_py_with = arg::b)] b: f64,
        #[pyo3(from_py_with = arg::c)] c: f64,
    ) -> PyResult<Self> {
        let l = LinearRoll::new(a, b, c).py()?;
        if ![l.w0(), l.zeta(), l.gain()].iter().all(|x| x.is_finite()) {
            let got = format!("a = {a:e}, b = {b:e}, c = {c:e}");
            return Err(config_err("roll", got, "coefficients whose w0, zeta and gain 1/c are finite"));
        }
        Ok(Self { inner: l })
    }

    /// Coefficients from hull data (eqs 3.8-3.10): transverse metacentric height gm_t (m), beam
    /// overall boa (m), displaced volume (m^3), damping ratio zeta, water density rho (kg/m^3;
    /// None: 1025).
    #[staticmethod]
    #[pyo3(signature = (gm_t, boa, volume, zeta, rho = None))]
    fn from_hull(
        #[pyo3(from_py_with = arg::gm_t)] gm_t: f64,
        #[pyo3(from_py_with = arg::boa)] boa: f64,
        #[pyo3(from_py_with = arg::volume)] volume: f64,
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = arg::rho)] rho: Option<f64>,
    ) -> PyResult<Self> {
        let rho = rho.unwrap_or(marine_core::RHO_WATER);
        let l = LinearRoll::from_hull(&RollHull { gm_t, boa, volume, rho }, zeta).py()?;
        crate::convert::finite(Ok((l.a, l.b, l.c, l.w0(), l.zeta(), l.gain())))?;
        Ok(Self { inner: l })
    }

    fn __repr__(&self) -> String {
        let l = &self.inner;
        format!("LinearRoll(a={:?}, b={:?}, c={:?})", l.a, l.b, l.c)
    }
}
}

/// Roll RAO per unit wave slope (eq 3.16) at wave frequencies omega (rad/s): complex array.
#[pyfunction]
fn roll_rao<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::w0)] w0: f64,
    #[pyo3(from_py_with = arg::zeta)] zeta: f64,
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

crate::convert::series_record! {
    /// Roll spectrum of eq (3.1) on a wave-frequency grid (a frozen result).
    ///
    /// Attributes
    /// ----------
    /// omega_e : numpy.ndarray, shape (n,)
    ///     Signed encounter frequencies, rad/s.
    /// s_phi_wave : numpy.ndarray, shape (n,)
    ///     |R|^2 S_slope per unit wave frequency, rad^2 s/rad (integrates over omega to the variance).
    /// s_phi_enc : numpy.ndarray, shape (n,)
    ///     The same per unit encounter frequency, ``s_phi_wave / |d omega_e / d omega|``, rad^2 s/rad.
    PyRollSpectrum = "RollSpectrum" in "marine._core.seakeeping", rows omega_e {
        omega_e: Py<PyArray1<f64>>,
        s_phi_wave: Py<PyArray1<f64>>,
        s_phi_enc: Py<PyArray1<f64>>,
    }
}

/// Roll spectrum (eq 3.1) of the elevation spectrum s_elev (m^2 s) on the wave frequencies omega
/// (rad/s) at encounter angle chi (rad) and speed u (m/s), roll w0 (rad/s) and zeta.
#[pyfunction]
fn roll_spectrum<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::s_elev)] s_elev: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::w0)] w0: f64,
    #[pyo3(from_py_with = arg::zeta)] zeta: f64,
) -> PyResult<PyRollSpectrum> {
    let (we, sw, se) =
        seakeeping::roll_spectrum(&vec_finite("omega", &omega)?, &vec_finite("s_elev", &s_elev)?, chi, u, w0, zeta)
            .py()?;
    Ok(PyRollSpectrum {
        omega_e: to_py1(py, we)?.unbind(),
        s_phi_wave: to_py1(py, sw)?.unbind(),
        s_phi_enc: to_py1(py, se)?.unbind(),
    })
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
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::amp)] amp: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::eps)] eps: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::w0)] w0: f64,
    #[pyo3(from_py_with = arg::zeta)] zeta: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::chi)] chi: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr1<'py>> {
    let chi = samples("chi", &chi, n)?;
    let u = samples("u", &u, n)?;
    if n == 0 {
        return Err(config_err("n", n, "at least 1 sample"));
    }
    let omega = vec_finite("omega", &omega)?;
    let omega_len = omega.len();
    let mut r =
        RollWaveResponse::new(&omega, &vec_finite("amp", &amp)?, &vec_finite("eps", &eps)?, w0, zeta, chi[0], u[0])
            .py()?;
    let out =
        crate::parallel::detach_work(py, chi.len() as f64 * omega_len as f64, move || r.time_series(h, &chi, &u))?
            .py()?;
    to_py1(py, out)
}

/// Integrates the (nonlinear) roll ODE with RK4 forced by the wave slope of the given components
/// (f = c * sin(chi) * slope): returns (n, 2) rows [phi, p], t_k = k h.
#[pyfunction]
#[pyo3(signature = (a, b, c, h, n, phi0, p0, k_p_abs, k_phi3, omega = None, amp = None, eps = None, chi = None, u = None))]
fn roll_ode<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::a)] a: f64,
    #[pyo3(from_py_with = arg::b)] b: f64,
    #[pyo3(from_py_with = arg::c)] c: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::phi0)] phi0: f64,
    #[pyo3(from_py_with = arg::p0)] p0: f64,
    #[pyo3(from_py_with = arg::k_p_abs)] k_p_abs: f64,
    #[pyo3(from_py_with = arg::k_phi3)] k_phi3: f64,
    #[pyo3(from_py_with = arg::omega)] omega: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = arg::amp)] amp: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = arg::eps)] eps: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = arg::chi)] chi: Option<PyReadonlyArray1<'py, f64>>,
    #[pyo3(from_py_with = arg::u)] u: Option<PyReadonlyArray1<'py, f64>>,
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
    let out = crate::parallel::detach_work(py, 4.0 * chi.len() as f64 * omega.len() as f64, move || {
        seakeeping::simulate_roll_ode(&model, &mut waves, [phi0, p0], h, &chi, &u)
    })?
    .py()?;
    rows_to_py2(py, n, 2, out)
}

crate::convert::register! {
    "KNOT" = seakeeping::KNOT, "TABLE_3_1_SPEED_KN" = seakeeping::TABLE_3_1_SPEED_KN.to_vec(),
    "TABLE_3_1_ZETA" = seakeeping::TABLE_3_1_ZETA.to_vec(), fn roll_zeta_from_speed, PyLinearRoll, PyRollSpectrum,
    fn roll_rao, fn roll_spectrum, fn roll_time_series, fn roll_ode
}
