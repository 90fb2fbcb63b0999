//! Bindings of `marine_core::fdi`: residual generators, CUSUM, isolation, reconfiguration (thesis Sec 4.5).

use marine_core::fdi::{self, FaultKind, ThrusterFault};
use nalgebra::{DMatrix, Matrix3, Vector3};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{dmat, rows_to_py2, smat, svec, to_py1, to_py1_nan, to_py1_raw, to_py2_raw, vec_finite};
use crate::errors::{IntoPyResult, config_err};
use marine_core::error::check;

type Py2<'py> = Bound<'py, PyArray2<f64>>;

fn tbar(a: &PyReadonlyArray2<'_, f64>) -> PyResult<fdi::TBar> {
    smat::<3, 6>("t_bar", a)
}

fn arr6(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<[f64; 6]> {
    let v: nalgebra::SVector<f64, 6> = svec(name, a)?;
    Ok([v[0], v[1], v[2], v[3], v[4], v[5]])
}

/// Checks a (n, c) array and returns its rows as a contiguous row-major Vec.
fn rows(name: &str, a: &PyReadonlyArray2<'_, f64>, c: usize) -> PyResult<(usize, Vec<f64>)> {
    let s = a.shape();
    if s[1] != c {
        return Err(config_err(name, format!("shape ({}, {})", s[0], s[1]), &format!("shape (n, {c})")));
    }
    let arr = a.as_array();
    let v: Vec<f64> = arr.iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(config_err(&format!("{name}[{}, {}]", i / c, i % c), v[i], "a finite number"));
    }
    Ok((s[0], v))
}

/// `step` over (n, 3) measurements `nu` and (n, 6) commands `u`, GIL released: its n outputs.
fn run_rows<'py, T: Send>(
    py: Python<'py>,
    nu: &PyReadonlyArray2<'py, f64>,
    u: &PyReadonlyArray2<'py, f64>,
    mut step: impl FnMut(&Vector3<f64>, &fdi::Thrust) -> marine_core::Result<T> + Send,
) -> PyResult<Vec<T>> {
    let (n, y) = rows("nu", nu, 3)?;
    let (n_u, uu) = rows("u", u, 6)?;
    if n != n_u {
        return Err(config_err("u", format!("{n_u} rows"), &format!("{n} rows to match nu")));
    }
    py.detach(move || {
        (0..n)
            .map(|k| {
                step(
                    &Vector3::from_column_slice(&y[3 * k..3 * k + 3]),
                    &fdi::Thrust::from_column_slice(&uu[6 * k..6 * k + 6]),
                )
            })
            .collect::<marine_core::Result<Vec<T>>>()
    })
    .py()
}

/// A residual generator's `step` over the rows of `nu` and `u`: the (n, 3) residuals.
fn run_residual<'py>(
    py: Python<'py>,
    nu: &PyReadonlyArray2<'py, f64>,
    u: &PyReadonlyArray2<'py, f64>,
    step: impl FnMut(&Vector3<f64>, &fdi::Thrust) -> marine_core::Result<Vector3<f64>> + Send,
) -> PyResult<Py2<'py>> {
    let r = run_rows(py, nu, u, step)?;
    rows_to_py2(py, r.len(), 3, r.iter().flat_map(|x| x.iter().copied()).collect())
}

/// Six-thruster supply configuration of Table 4.1: returns (t_bar (3, 6), u_min (6,), u_max (6,)) in N.
#[pyfunction]
fn supply_six_thrusters<'py>(py: Python<'py>) -> (Py2<'py>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    let c = fdi::supply_six_thrusters();
    (to_py2_raw(py, &c.t_bar), to_py1_raw(py, c.u_min.to_vec()), to_py1_raw(py, c.u_max.to_vec()))
}

/// Thruster geometry chosen for the supply vessel: (x (6,), y (6,), alpha (6,)) in m, m, rad.
#[pyfunction]
fn supply_thruster_geometry<'py>(
    py: Python<'py>,
) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    (
        to_py1_raw(py, fdi::config::SUPPLY_X.to_vec()),
        to_py1_raw(py, fdi::config::SUPPLY_Y.to_vec()),
        to_py1_raw(py, fdi::config::SUPPLY_ALPHA_DEG.map(f64::to_radians).to_vec()),
    )
}

/// Parity-space residual generator (eqs 4.55-4.58), exact at the samples.
#[pyclass(module = "marine._core")]
struct ParityResidual {
    inner: fdi::ParityResidual,
}

#[pymethods]
impl ParityResidual {
    #[new]
    #[pyo3(signature = (M, D, t_bar, a, h))]
    #[allow(non_snake_case)]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::a)] a: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    ) -> PyResult<Self> {
        let m: Matrix3<f64> = smat("M", &M)?;
        let d: Matrix3<f64> = smat("D", &D)?;
        Ok(Self { inner: fdi::ParityResidual::new(&m, &d, &tbar(&t_bar)?, a, h).py()? })
    }

    /// One sample: r_k (N, N, N m) from nu_k (3,) and the held command u_k (6,).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let r = self.inner.step(&svec("nu", &nu)?, &svec("u", &u)?).py()?;
        to_py1(py, r.as_slice().to_vec())
    }

    /// Runs over (n, 3) measurements and (n, 6) commands: returns (n, 3) residuals.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Py2<'py>> {
        let inner = &mut self.inner;
        run_residual(py, &nu, &u, |y, u| inner.step(y, u))
    }

    /// Forgets the state (the next sample re-initialises r = 0).
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// Luenberger-observer residual generator (eqs 4.59-4.61), exact at the samples.
#[pyclass(module = "marine._core")]
struct LuenbergerResidual {
    inner: fdi::LuenbergerResidual,
}

#[pymethods]
impl LuenbergerResidual {
    #[new]
    #[pyo3(signature = (M, D, t_bar, lam, h))]
    #[allow(non_snake_case)]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::lam)] lam: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
    ) -> PyResult<Self> {
        let m: Matrix3<f64> = smat("M", &M)?;
        let d: Matrix3<f64> = smat("D", &D)?;
        let l: Vector3<f64> = svec("lam", &lam)?;
        Ok(Self { inner: fdi::LuenbergerResidual::new(&m, &d, &tbar(&t_bar)?, &[l[0], l[1], l[2]], h).py()? })
    }

    /// One sample: r_k = nu_k - nu_hat_k (units of nu).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let r = self.inner.step(&svec("nu", &nu)?, &svec("u", &u)?).py()?;
        to_py1(py, r.as_slice().to_vec())
    }

    /// Runs over (n, 3) measurements and (n, 6) commands: returns (n, 3) residuals.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Py2<'py>> {
        let inner = &mut self.inner;
        run_residual(py, &nu, &u, |y, u| inner.step(y, u))
    }

    /// Forgets the state (the next sample re-initialises nu_hat = nu).
    fn reset(&mut self) {
        self.inner.reset();
    }
}

fn direction(s: &str) -> PyResult<fdi::Direction> {
    match s {
        "up" => Ok(fdi::Direction::Up),
        "down" => Ok(fdi::Direction::Down),
        "both" => Ok(fdi::Direction::Both),
        other => Err(config_err("direction", other, "'up', 'down' or 'both'")),
    }
}

/// CUSUM of eq (4.62) (standard Page form), reset after alarm.
#[pyclass(module = "marine._core")]
struct Cusum {
    inner: fdi::Cusum,
}

#[pymethods]
impl Cusum {
    #[new]
    #[pyo3(signature = (mu0, sigma, nu, h, direction = "both"))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::mu0)] mu0: f64,
        #[pyo3(from_py_with = crate::convert::arg::sigma)] sigma: f64,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: f64,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        direction: &str,
    ) -> PyResult<Self> {
        Ok(Self { inner: fdi::Cusum::new(mu0, sigma, nu, h, self::direction(direction)?).py()? })
    }

    /// One sample: (g_pos, g_neg, alarm_up, alarm_down), g before reset.
    fn step(&mut self, #[pyo3(from_py_with = crate::convert::arg::r)] r: f64) -> PyResult<(f64, f64, bool, bool)> {
        let s = self.inner.step(r).py()?;
        Ok((s.g_pos, s.g_neg, s.alarm_up, s.alarm_down))
    }

    /// Runs over r (n,): returns (g_pos, g_neg, alarm_up, alarm_down) arrays of length n.
    #[allow(clippy::type_complexity)]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::r)] r: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let r = vec_finite("r", &r)?;
        let inner = &mut self.inner;
        let (gp, gn, au, ad) = py.detach(move || {
            let n = r.len();
            let (mut gp, mut gn, mut au, mut ad) =
                (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
            for &x in &r {
                let s = inner.step(x).expect("finite input checked");
                gp.push(s.g_pos);
                gn.push(s.g_neg);
                au.push(s.alarm_up);
                ad.push(s.alarm_down);
            }
            (gp, gn, au, ad)
        });
        Ok((to_py1(py, gp)?, to_py1(py, gn)?, au.into_pyarray(py), ad.into_pyarray(py)))
    }

    /// Average run length at residual mean mu (Siegmund), samples.
    fn arl(&self, #[pyo3(from_py_with = crate::convert::arg::mu)] mu: f64) -> PyResult<f64> {
        crate::convert::finite_f64(self.inner.arl(mu))
    }

    /// Resets g+ and g- to 0.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Current (post-reset) (g_pos, g_neg).
    fn state(&self) -> (f64, f64) {
        self.inner.state()
    }
}

/// Siegmund's ARL of a CUSUM with N(drift, 1) increments and normalised threshold h_norm.
#[pyfunction]
fn siegmund_arl(
    #[pyo3(from_py_with = crate::convert::arg::drift)] drift: f64,
    #[pyo3(from_py_with = crate::convert::arg::h_norm)] h_norm: f64,
) -> PyResult<f64> {
    check::finite("drift", drift).py()?;
    check::non_negative("h_norm", h_norm).py()?;
    crate::convert::finite_f64(fdi::siegmund_arl(drift, h_norm))
}

/// ARL (samples) of the one-sided upward CUSUM (4.62) after a mean shift `shift`.
#[pyfunction]
fn cusum_arl(
    #[pyo3(from_py_with = crate::convert::arg::shift)] shift: f64,
    #[pyo3(from_py_with = crate::convert::arg::sigma)] sigma: f64,
    #[pyo3(from_py_with = crate::convert::arg::nu)] nu: f64,
    #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
) -> PyResult<f64> {
    check::finite("shift", shift).py()?;
    check::positive("sigma", sigma).py()?;
    check::positive("nu", nu).py()?;
    check::non_negative("h", h).py()?;
    crate::convert::finite_f64(fdi::arl_one_sided(shift, sigma, nu, h))
}

/// Threshold h giving the one-sided in-control ARL0 (samples) by Siegmund's approximation.
#[pyfunction]
fn cusum_threshold_for_arl(
    #[pyo3(from_py_with = crate::convert::arg::arl0)] arl0: f64,
    #[pyo3(from_py_with = crate::convert::arg::sigma)] sigma: f64,
    #[pyo3(from_py_with = crate::convert::arg::nu)] nu: f64,
) -> PyResult<f64> {
    fdi::threshold_for_arl(arl0, sigma, nu).py()
}

/// (mu0, sigma) of fault-free samples (mean, unbiased standard deviation).
#[pyfunction]
fn estimate_noise(
    #[pyo3(from_py_with = crate::convert::arg::samples)] samples: PyReadonlyArray1<'_, f64>,
) -> PyResult<(f64, f64)> {
    crate::convert::finite(fdi::estimate_noise(&vec_finite("samples", &samples)?))
}

/// PSA alarms [PSA1, PSA2, PSA3] of Table 4.4 from the raw parity alarms [a1, a2, a3].
#[pyfunction]
fn psa_alarms(#[pyo3(from_py_with = crate::convert::arg::a)] a: [bool; 3]) -> [bool; 3] {
    fdi::psa_alarms(a)
}

/// Table 4.4 (5 x 6 bool): rows PSA1, PSA2, PSA3, Leu1, Leu2; columns f1..f6.
#[pyfunction]
fn table_4_4(py: Python<'_>) -> Bound<'_, PyArray2<bool>> {
    Array2::from_shape_fn((5, 6), |(r, j)| fdi::TABLE_4_4[r][j]).into_pyarray(py)
}

/// Table 4.4 exact-match isolation: zero-based fault index or None (no or several matches).
#[pyfunction]
fn isolate_table(#[pyo3(from_py_with = crate::convert::arg::alm)] alm: [bool; 5]) -> Option<usize> {
    fdi::TableIsolator::default().isolate(&alm)
}

/// Directional isolation: zero-based index among `candidates` (indices) or None.
#[pyfunction]
#[pyo3(signature = (t_bar, r, candidates = None, yaw_scale_m = 10.0, max_sine = 0.25))]
fn isolate_directional(
    #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::r)] r: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = crate::convert::arg::candidates)] candidates: Option<Vec<usize>>,
    #[pyo3(from_py_with = crate::convert::arg::yaw_scale_m)] yaw_scale_m: f64,
    #[pyo3(from_py_with = crate::convert::arg::max_sine)] max_sine: f64,
) -> PyResult<Option<usize>> {
    let iso = fdi::DirectionalIsolator::new(&tbar(&t_bar)?, yaw_scale_m, max_sine).py()?;
    let mask = match candidates {
        None => 0b11_1111,
        Some(c) => {
            let mut m = 0u8;
            for i in c {
                if i >= 6 {
                    return Err(config_err("candidates", i, "thruster indices 0..5"));
                }
                m |= 1 << i;
            }
            m
        }
    };
    Ok(iso.isolate(&svec("r", &r)?, mask))
}

/// Detectability / isolability of a signature matrix (residuals x faults).
#[pyfunction]
#[pyo3(signature = (signature, rel_tol = 1e-9, sin_tol = 1e-6))]
fn structural_analysis<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::signature)] signature: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = crate::convert::arg::rel_tol)] rel_tol: f64,
    #[pyo3(from_py_with = crate::convert::arg::sin_tol)] sin_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let s: DMatrix<f64> = dmat("signature", &signature)?;
    let rep = fdi::analyse(&s, rel_tol, sin_tol);
    let d = PyDict::new(py);
    let (r, c) = rep.dependency.shape();
    d.set_item("dependency", Array2::from_shape_fn((r, c), |(i, j)| rep.dependency[(i, j)]).into_pyarray(py))?;
    d.set_item("detectable", Array1::from(rep.detectable).into_pyarray(py))?;
    d.set_item("classes", rep.classes)?;
    d.set_item("collinear", rep.collinear)?;
    Ok(d)
}

/// Residuals -> CUSUM -> latched alarms -> isolation (Fig 4.4).
#[pyclass(module = "marine._core")]
struct FdiChain {
    inner: fdi::FdiChain,
}

#[pymethods]
impl FdiChain {
    #[new]
    #[pyo3(signature = (M, D, t_bar, a, lam, h, psa, leu, window, yaw_scale_m = 10.0, max_sine = 0.25, leu_reading = None))]
    #[allow(non_snake_case)]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::a)] a: f64,
        #[pyo3(from_py_with = crate::convert::arg::lam)] lam: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::h)] h: f64,
        #[pyo3(from_py_with = crate::convert::arg::psa)] psa: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::leu)] leu: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::window)] window: usize,
        #[pyo3(from_py_with = crate::convert::arg::yaw_scale_m)] yaw_scale_m: f64,
        #[pyo3(from_py_with = crate::convert::arg::max_sine)] max_sine: f64,
        #[pyo3(from_py_with = crate::convert::arg::leu_reading)] leu_reading: Option<String>,
    ) -> PyResult<Self> {
        let m: Matrix3<f64> = smat("M", &M)?;
        let d: Matrix3<f64> = smat("D", &D)?;
        let l: Vector3<f64> = svec("lam", &lam)?;
        let p: nalgebra::SMatrix<f64, 3, 4> = smat("psa", &psa)?;
        let rowp = |i: usize| cusum_from(&format!("psa[{i}]"), &[p[(i, 0)], p[(i, 1)], p[(i, 2)], p[(i, 3)]]);
        let cfg = fdi::FdiChainConfig {
            a,
            lambda: [l[0], l[1], l[2]],
            h,
            psa: [rowp(0)?, rowp(1)?, rowp(2)?],
            leu: cusum_from("leu", &vec_finite("leu", &leu)?)?,
            window,
            yaw_scale_m,
            max_sine,
            leu_reading: leu_reading.as_deref().map_or(Ok(fdi::LeuReading::Normalised), fdi::LeuReading::parse).py()?,
        };
        Ok(Self { inner: fdi::FdiChain::new(&m, &d, &tbar(&t_bar)?, &cfg).py()? })
    }

    /// Runs over (n, 3) measurements and (n, 6) commands. Returns a dict of per-sample arrays:
    /// r_psa (n, 3), r_lue (n, 3), raw (n, 3) bool, leu_raw (n, 2) bool, alm (n, 5) bool,
    /// detected (n,) bool, decided (n,) bool, table_fault (n,) int (-1 = none; the chain's Leu reading),
    /// table_fault_sign / table_fault_normalised (n,) int (each reading), fault (n,) int (-1 = none),
    /// g_psa (n, 6) = [g+, g-] of r_psa_1..3 and g_leu (n, 2) = [g+, g-] of r_Lue,3, before reset.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u)] u: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let inner = &mut self.inner;
        let o = run_rows(py, &nu, &u, |y, u| inner.step(y, u))?;
        let n = o.len();
        let idx = |x: Option<usize>| x.map_or(-1, |i| i as i64);
        let d = PyDict::new(py);
        d.set_item("r_psa", Array2::from_shape_fn((n, 3), |(k, j)| o[k].r_psa[j]).into_pyarray(py))?;
        d.set_item("r_lue", Array2::from_shape_fn((n, 3), |(k, j)| o[k].r_lue[j]).into_pyarray(py))?;
        d.set_item("raw", Array2::from_shape_fn((n, 3), |(k, j)| o[k].raw[j]).into_pyarray(py))?;
        d.set_item("leu_raw", Array2::from_shape_fn((n, 2), |(k, j)| o[k].leu_raw[j]).into_pyarray(py))?;
        d.set_item("alm", Array2::from_shape_fn((n, 5), |(k, j)| o[k].alm[j]).into_pyarray(py))?;
        d.set_item("detected", Array1::from_iter(o.iter().map(|x| x.detected)).into_pyarray(py))?;
        d.set_item("decided", Array1::from_iter(o.iter().map(|x| x.decided)).into_pyarray(py))?;
        d.set_item("table_fault", Array1::from_iter(o.iter().map(|x| idx(x.table_fault))).into_pyarray(py))?;
        for (r, key) in ["table_fault_sign", "table_fault_normalised"].iter().enumerate() {
            d.set_item(key, Array1::from_iter(o.iter().map(|x| idx(x.table_fault_by_reading[r]))).into_pyarray(py))?;
        }
        let g: Vec<f64> = o.iter().flat_map(|x| x.g_psa.iter().flatten().copied()).collect();
        d.set_item("g_psa", rows_to_py2(py, n, 6, g)?)?;
        d.set_item("g_leu", rows_to_py2(py, n, 2, o.iter().flat_map(|x| x.g_leu).collect())?)?;
        d.set_item("fault", Array1::from_iter(o.iter().map(|x| idx(x.fault))).into_pyarray(py))?;
        Ok(d)
    }

    /// Clears alarms, decision and CUSUM states.
    fn reset_decision(&mut self) {
        self.inner.reset_decision();
    }
}

/// Reconfiguration bank c0..c6 (Sec 4.5.5, eq 4.63).
#[pyclass(module = "marine._core", frozen)]
struct Reconfigurator {
    inner: fdi::Reconfigurator,
}

#[pymethods]
impl Reconfigurator {
    #[new]
    #[pyo3(signature = (t_bar, u_min, u_max, yaw_scale_m = 76.2))]
    fn new(
        #[pyo3(from_py_with = crate::convert::arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u_min)] u_min: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::u_max)] u_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = crate::convert::arg::yaw_scale_m)] yaw_scale_m: f64,
    ) -> PyResult<Self> {
        let cfg = fdi::ThrusterConfig::new(tbar(&t_bar)?, &arr6("u_min", &u_min)?, &arr6("u_max", &u_max)?).py()?;
        Ok(Self { inner: fdi::Reconfigurator::new(cfg, yaw_scale_m).py()? })
    }

    /// Law c0 (fault=None) or c_{fault+1}: returns (u (6,), tau_achieved (3,), exact). `stall`
    /// (N) fixes the faulty thruster at that thrust instead of 0.
    #[pyo3(signature = (tau, fault = None, stall = None))]
    fn allocate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::convert::arg::tau)] tau: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = crate::convert::arg::fault)] fault: Option<usize>,
        #[pyo3(from_py_with = crate::convert::arg::stall)] stall: Option<f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, bool)> {
        let f = match (fault, stall) {
            (None, None) => None,
            (None, Some(_)) => return Err(config_err("stall", "given", "a fault index together with stall")),
            (Some(i), s) => Some(ThrusterFault { index: i, kind: s.map_or(FaultKind::Loss, FaultKind::Stall) }),
        };
        let a = self.inner.allocate(&svec("tau", &tau)?, f).py()?;
        Ok((to_py1(py, a.u.as_slice().to_vec())?, to_py1(py, a.tau.as_slice().to_vec())?, a.exact))
    }
}

// ---- closed-loop fault campaign (studies::fdi_campaign) ------------------------------------------------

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
/// (`crate::hydro::PyFdiPlant`, an imported vessel).
fn spec_and_plant(
    spec: Option<&Bound<'_, PyDict>>,
    plant: Option<PyRef<'_, crate::hydro::PyFdiPlant>>,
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

fn cusum_from(name: &str, v: &[f64]) -> PyResult<fdi::CusumParams> {
    if v.len() != 4 {
        return Err(config_err(name, format!("length {}", v.len()), "[mu0, sigma, nu, h]"));
    }
    Ok(fdi::CusumParams { mu0: v[0], sigma: v[1], nu: v[2], h: v[3] })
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

/// CUSUM design of the campaign from fault-free calibration runs: dict with keys a, lambda, h,
/// psa (3 x [mu0, sigma, nu, h]), leu ([mu0, sigma, nu, h]), window, yaw_scale_m, max_sine.
#[pyfunction]
#[pyo3(signature = (spec = None, threads = 1, plant = None))]
fn fdi_campaign_design<'py>(
    py: Python<'py>,
    spec: Option<&Bound<'py, PyDict>>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
    plant: Option<PyRef<'py, crate::hydro::PyFdiPlant>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (s, p) = spec_and_plant(spec, plant)?;
    let c = py.detach(|| camp::design_fdi_on(&p, &s, threads)).py()?;
    design_to_py(py, &c)
}

/// Full fault campaign (Rust, rayon over runs, GIL released): returns (table columns dict, design dict).
#[pyfunction]
#[pyo3(signature = (spec = None, threads = 1, design = None, plant = None))]
fn fdi_campaign<'py>(
    py: Python<'py>,
    spec: Option<&Bound<'py, PyDict>>,
    #[pyo3(from_py_with = crate::convert::arg::threads)] threads: usize,
    design: Option<&Bound<'py, PyDict>>,
    plant: Option<PyRef<'py, crate::hydro::PyFdiPlant>>,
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
/// fault-free run; `stall = None` a complete loss; `design = None` designs the CUSUMs first.
#[pyfunction]
#[pyo3(signature = (seed, thruster = None, stall = None, reconfigure = true, spec = None, design = None, plant = None))]
#[allow(clippy::too_many_arguments)]
fn fdi_campaign_run<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::convert::arg::seed)] seed: u64,
    #[pyo3(from_py_with = crate::convert::arg::thruster)] thruster: Option<i64>,
    #[pyo3(from_py_with = crate::convert::arg::stall)] stall: Option<f64>,
    reconfigure: bool,
    spec: Option<&Bound<'py, PyDict>>,
    design: Option<&Bound<'py, PyDict>>,
    plant: Option<PyRef<'py, crate::hydro::PyFdiPlant>>,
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(supply_six_thrusters, m)?)?;
    m.add_function(wrap_pyfunction!(supply_thruster_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(siegmund_arl, m)?)?;
    m.add_function(wrap_pyfunction!(cusum_arl, m)?)?;
    m.add_function(wrap_pyfunction!(cusum_threshold_for_arl, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_noise, m)?)?;
    m.add_function(wrap_pyfunction!(psa_alarms, m)?)?;
    m.add_function(wrap_pyfunction!(table_4_4, m)?)?;
    m.add_function(wrap_pyfunction!(isolate_table, m)?)?;
    m.add_function(wrap_pyfunction!(isolate_directional, m)?)?;
    m.add_function(wrap_pyfunction!(structural_analysis, m)?)?;
    m.add_class::<ParityResidual>()?;
    m.add_class::<LuenbergerResidual>()?;
    m.add_class::<Cusum>()?;
    m.add_class::<FdiChain>()?;
    m.add_class::<Reconfigurator>()?;
    m.add_function(wrap_pyfunction!(fdi_campaign_design, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_run, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_stall_value, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_check, m)?)?;
    m.add_function(wrap_pyfunction!(fdi_campaign_defaults, m)?)?;
    Ok(())
}
