//! Bindings of `marine_core::fdi` (submodule `marine._core.fdi`): residual generators, CUSUM, isolation, reconfiguration (thesis Sec 4.5).

use marine_core::fdi::{self, FaultKind, ThrusterFault};
use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{Floats, Out1, arg, dmat, rows_to_py2, smat, svec, to_py1, to_py1_raw, to_py2_raw, vec_finite};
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

type Arr1 = Py<PyArray1<f64>>;
type Arr2 = Py<PyArray2<f64>>;
type Bools1 = Py<PyArray1<bool>>;
type Bools2 = Py<PyArray2<bool>>;
type Ints1 = Py<PyArray1<i64>>;

crate::convert::py_record! {
    /// Six-thruster configuration of Table 4.1 (a frozen result).
    ///
    /// Attributes
    /// ----------
    /// t_bar : numpy.ndarray, shape (3, 6)
    ///     Thruster configuration matrix of eq (4.6): rows X (N), Y (N), N (N m) per N of thrust.
    /// u_min, u_max : numpy.ndarray, shape (6,)
    ///     Thrust limits (N).
    /// x, y : numpy.ndarray, shape (6,)
    ///     Thruster positions (m, body frame: x forward of amidships, y starboard).
    /// alpha : numpy.ndarray, shape (6,)
    ///     Thrust directions (rad, from x towards starboard).
    ThrusterConfig = "ThrusterConfig" in "marine._core.fdi" {
        t_bar: Arr2, u_min: Arr1, u_max: Arr1, x: Arr1, y: Arr1, alpha: Arr1,
    }
}

/// Supply-vessel thruster layout of Table 4.1 with the chosen arms and azimuth angles.
///
/// Main propellers at (-33, -/+5) m, bow tunnel at x = 32 m, aft tunnel at x = -30 m, bow
/// azimuth at x = 24 m (alpha5 = +45 deg), aft azimuth at x = -26 m (alpha6 = -45 deg); the
/// thesis does not give them (spec §8 #19-20). Its zero pattern is Table 4.3.
///
/// Returns
/// -------
/// ThrusterConfig
///     ``t_bar`` (3, 6), ``u_min``, ``u_max`` (N), ``x``, ``y`` (m), ``alpha`` (rad).
#[pyfunction]
fn supply_six_thrusters(py: Python<'_>) -> ThrusterConfig {
    let c = fdi::supply_six_thrusters();
    ThrusterConfig {
        t_bar: to_py2_raw(py, &c.t_bar).unbind(),
        u_min: to_py1_raw(py, c.u_min.to_vec()).unbind(),
        u_max: to_py1_raw(py, c.u_max.to_vec()).unbind(),
        x: to_py1_raw(py, fdi::config::SUPPLY_X.to_vec()).unbind(),
        y: to_py1_raw(py, fdi::config::SUPPLY_Y.to_vec()).unbind(),
        alpha: to_py1_raw(py, fdi::config::SUPPLY_ALPHA_DEG.map(f64::to_radians).to_vec()).unbind(),
    }
}

/// Parity-space residual generator (eqs 4.55-4.58), exact at the samples.
#[pyclass(module = "marine._core.fdi")]
struct ParityResidual {
    inner: fdi::ParityResidual,
}

#[pymethods]
impl ParityResidual {
    #[new]
    #[pyo3(signature = (M, D, t_bar, a, h))]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: Matrix3<f64>,
        #[pyo3(from_py_with = arg::D)] D: Matrix3<f64>,
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::a)] a: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: fdi::ParityResidual::new(&M, &D, &tbar(&t_bar)?, a, h).py()? })
    }

    /// One sample: r_k (N, N, N m) from nu_k (3,) and the held command u_k (6,).
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg::nu)] nu: Vector3<f64>,
        #[pyo3(from_py_with = arg::u)] u: Vector6<f64>,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.step(&nu, &u).py()?))
    }

    /// Runs over (n, 3) measurements and (n, 6) commands: returns (n, 3) residuals.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray2<'py, f64>,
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
#[pyclass(module = "marine._core.fdi")]
struct LuenbergerResidual {
    inner: fdi::LuenbergerResidual,
}

#[pymethods]
impl LuenbergerResidual {
    #[new]
    #[pyo3(signature = (M, D, t_bar, lam, h))]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: Matrix3<f64>,
        #[pyo3(from_py_with = arg::D)] D: Matrix3<f64>,
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::lam)] lam: Vector3<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
    ) -> PyResult<Self> {
        Ok(Self { inner: fdi::LuenbergerResidual::new(&M, &D, &tbar(&t_bar)?, &[lam[0], lam[1], lam[2]], h).py()? })
    }

    /// One sample: r_k = nu_k - nu_hat_k (units of nu).
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg::nu)] nu: Vector3<f64>,
        #[pyo3(from_py_with = arg::u)] u: Vector6<f64>,
    ) -> PyResult<Out1> {
        Ok(Out1::from(&self.inner.step(&nu, &u).py()?))
    }

    /// Runs over (n, 3) measurements and (n, 6) commands: returns (n, 3) residuals.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Py2<'py>> {
        let inner = &mut self.inner;
        run_residual(py, &nu, &u, |y, u| inner.step(y, u))
    }

    /// Forgets the state (the next sample re-initialises nu_hat = nu).
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// The directional isolator's `(yaw_scale_m, max_sine)`, None = the core's constants.
fn directional(yaw_scale_m: Option<f64>, max_sine: Option<f64>) -> (f64, f64) {
    (
        yaw_scale_m.unwrap_or(fdi::DirectionalIsolator::YAW_SCALE_M),
        max_sine.unwrap_or(fdi::DirectionalIsolator::MAX_SINE),
    )
}

crate::convert::py_record! {
    /// One CUSUM sample (a frozen result of :meth:`Cusum.step`).
    ///
    /// Attributes
    /// ----------
    /// g_pos, g_neg : float
    ///     Upward and downward decision functions g+_k, g-_k before the reset after an alarm
    ///     (dimensionless log-likelihood units, those of the threshold ``h``; 0 when that side
    ///     is off).
    /// alarm_up, alarm_down : bool
    ///     g+_k > h, g-_k > h.
    CusumStep = "CusumStep" in "marine._core.fdi" { g_pos: f64, g_neg: f64, alarm_up: bool, alarm_down: bool }
}

crate::convert::py_record! {
    /// A CUSUM run over n samples (a frozen result of :meth:`Cusum.run`).
    ///
    /// Attributes
    /// ----------
    /// g_pos, g_neg : numpy.ndarray, shape (n,)
    ///     Decision functions g+_k, g-_k per sample before the reset after an alarm
    ///     (dimensionless, as ``h``).
    /// alarm_up, alarm_down : numpy.ndarray of bool, shape (n,)
    ///     g+_k > h, g-_k > h per sample.
    CusumRun = "CusumRun" in "marine._core.fdi" { g_pos: Arr1, g_neg: Arr1, alarm_up: Bools1, alarm_down: Bools1 }
}

/// CUSUM of eq (4.62) (standard Page form), reset after alarm. `direction`: "up", "down" or
/// "both"; None is the core's `Direction::default()` (both).
#[pyclass(module = "marine._core.fdi")]
struct Cusum {
    inner: fdi::Cusum,
}

#[pymethods]
impl Cusum {
    #[new]
    #[pyo3(signature = (mu0, sigma, nu, h, direction = None))]
    fn new(
        #[pyo3(from_py_with = arg::mu0)] mu0: f64,
        #[pyo3(from_py_with = arg::sigma)] sigma: f64,
        #[pyo3(from_py_with = arg::nu)] nu: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        direction: Option<&str>,
    ) -> PyResult<Self> {
        Ok(Self { inner: fdi::Cusum::new(mu0, sigma, nu, h, fdi::Direction::parse(direction).py()?).py()? })
    }

    /// One sample: a :class:`CusumStep` (g before reset).
    fn step(&mut self, #[pyo3(from_py_with = arg::r)] r: f64) -> PyResult<CusumStep> {
        let s = self.inner.step(r).py()?;
        Ok(CusumStep { g_pos: s.g_pos, g_neg: s.g_neg, alarm_up: s.alarm_up, alarm_down: s.alarm_down })
    }

    /// Runs over r (n,): a :class:`CusumRun` of arrays of length n.
    fn run(&mut self, py: Python<'_>, #[pyo3(from_py_with = arg::r)] r: Floats) -> PyResult<CusumRun> {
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
        Ok(CusumRun {
            g_pos: to_py1(py, gp)?.unbind(),
            g_neg: to_py1(py, gn)?.unbind(),
            alarm_up: au.into_pyarray(py).unbind(),
            alarm_down: ad.into_pyarray(py).unbind(),
        })
    }

    /// Average run length at residual mean mu (Siegmund), samples.
    fn arl(&self, #[pyo3(from_py_with = arg::mu)] mu: f64) -> PyResult<f64> {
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
    #[pyo3(from_py_with = arg::drift)] drift: f64,
    #[pyo3(from_py_with = arg::h_norm)] h_norm: f64,
) -> PyResult<f64> {
    check::finite("drift", drift).py()?;
    check::non_negative("h_norm", h_norm).py()?;
    crate::convert::finite_f64(fdi::siegmund_arl(drift, h_norm))
}

/// ARL (samples) of the one-sided upward CUSUM (4.62) after a mean shift `shift`.
#[pyfunction]
fn cusum_arl(
    #[pyo3(from_py_with = arg::shift)] shift: f64,
    #[pyo3(from_py_with = arg::sigma)] sigma: f64,
    #[pyo3(from_py_with = arg::nu)] nu: f64,
    #[pyo3(from_py_with = arg::h)] h: f64,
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
    #[pyo3(from_py_with = arg::arl0)] arl0: f64,
    #[pyo3(from_py_with = arg::sigma)] sigma: f64,
    #[pyo3(from_py_with = arg::nu)] nu: f64,
) -> PyResult<f64> {
    fdi::threshold_for_arl(arl0, sigma, nu).py()
}

/// (mu0, sigma) of fault-free samples (mean, unbiased standard deviation).
#[pyfunction]
fn estimate_noise(#[pyo3(from_py_with = arg::samples)] samples: PyReadonlyArray1<'_, f64>) -> PyResult<(f64, f64)> {
    crate::convert::finite(fdi::estimate_noise(&vec_finite("samples", &samples)?))
}

/// PSA alarms [PSA1, PSA2, PSA3] of Table 4.4 from the raw parity alarms [a1, a2, a3].
#[pyfunction]
fn psa_alarms(#[pyo3(from_py_with = arg::a)] a: [bool; 3]) -> [bool; 3] {
    fdi::psa_alarms(a)
}

/// Table 4.4 (5 x 6 bool): rows PSA1, PSA2, PSA3, Leu1, Leu2; columns f1..f6.
#[pyfunction]
fn table_4_4(py: Python<'_>) -> Bound<'_, PyArray2<bool>> {
    Array2::from_shape_fn((5, 6), |(r, j)| fdi::TABLE_4_4[r][j]).into_pyarray(py)
}

/// Table 4.4 exact-match isolation: zero-based fault index or None (no or several matches).
#[pyfunction]
fn isolate_table(#[pyo3(from_py_with = arg::alm)] alm: [bool; 5]) -> Option<usize> {
    fdi::TableIsolator::default().isolate(&alm)
}

/// Directional isolation: zero-based index among `candidates` (indices) or None. `yaw_scale_m` (m)
/// and `max_sine` None are the core's `DirectionalIsolator::YAW_SCALE_M` (10 m) and `MAX_SINE` (0.25).
#[pyfunction]
#[pyo3(signature = (t_bar, r, candidates = None, yaw_scale_m = None, max_sine = None))]
fn isolate_directional(
    #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
    #[pyo3(from_py_with = arg::r)] r: PyReadonlyArray1<'_, f64>,
    #[pyo3(from_py_with = arg::candidates)] candidates: Option<Vec<usize>>,
    #[pyo3(from_py_with = arg::yaw_scale_m)] yaw_scale_m: Option<f64>,
    #[pyo3(from_py_with = arg::max_sine)] max_sine: Option<f64>,
) -> PyResult<Option<usize>> {
    let (yaw, sine) = directional(yaw_scale_m, max_sine);
    let iso = fdi::DirectionalIsolator::new(&tbar(&t_bar)?, yaw, sine).py()?;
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

crate::convert::py_record! {
    /// Structural analysis of a signature matrix (a frozen result of :func:`structural_analysis`).
    ///
    /// Attributes
    /// ----------
    /// dependency : numpy.ndarray of bool, shape (residuals, faults)
    ///     Boolean dependency matrix (nonzero entries of the signature).
    /// detectable : numpy.ndarray of bool, shape (faults,)
    ///     Faults with a nonzero column.
    /// classes : list of list of int
    ///     Classes of faults with identical Boolean signatures (each sorted, zero-based): a class
    ///     with more than one member is not structurally isolable.
    /// collinear : list of tuple of int
    ///     Pairs (i, j), i < j, whose numeric columns are collinear within ``sin_tol`` (not
    ///     directionally isolable).
    StructuralReport = "StructuralReport" in "marine._core.fdi" {
        dependency: Bools2, detectable: Bools1, classes: Vec<Vec<usize>>, collinear: Vec<(usize, usize)>,
    }
}

/// Detectability / isolability of a signature matrix (residuals x faults): a
/// :class:`StructuralReport`. `rel_tol` and `sin_tol` None are the core's
/// `fdi::structural::REL_TOL` (1e-9) and `SIN_TOL` (1e-6).
#[pyfunction]
#[pyo3(signature = (signature, rel_tol = None, sin_tol = None))]
fn structural_analysis(
    py: Python<'_>,
    #[pyo3(from_py_with = arg::signature)] signature: PyReadonlyArray2<'_, f64>,
    #[pyo3(from_py_with = arg::rel_tol)] rel_tol: Option<f64>,
    #[pyo3(from_py_with = arg::sin_tol)] sin_tol: Option<f64>,
) -> PyResult<StructuralReport> {
    let s: DMatrix<f64> = dmat("signature", &signature)?;
    let rep =
        fdi::analyse(&s, rel_tol.unwrap_or(fdi::structural::REL_TOL), sin_tol.unwrap_or(fdi::structural::SIN_TOL));
    let (r, c) = rep.dependency.shape();
    Ok(StructuralReport {
        dependency: Array2::from_shape_fn((r, c), |(i, j)| rep.dependency[(i, j)]).into_pyarray(py).unbind(),
        detectable: Array1::from(rep.detectable).into_pyarray(py).unbind(),
        classes: rep.classes,
        collinear: rep.collinear,
    })
}

crate::convert::py_record! {
    /// Per-sample outputs of an FDI chain run over n samples (a frozen result of
    /// :meth:`FdiChain.run`).
    ///
    /// Attributes
    /// ----------
    /// r_psa : numpy.ndarray, shape (n, 3)
    ///     Parity residual (N, N, N m).
    /// r_lue : numpy.ndarray, shape (n, 3)
    ///     Luenberger residual (m/s, m/s, rad/s).
    /// raw : numpy.ndarray of bool, shape (n, 3)
    ///     Raw CUSUM alarms on r_psa_1..3 at each sample.
    /// leu_raw : numpy.ndarray of bool, shape (n, 2)
    ///     Raw Leu1 (up), Leu2 (down) alarms at each sample.
    /// alm : numpy.ndarray of bool, shape (n, 5)
    ///     Latched alarm vector [PSA1, PSA2, PSA3, Leu1, Leu2] (Table 4.4 order), Leu rows in the
    ///     chain's Leu reading.
    /// detected, decided : numpy.ndarray of bool, shape (n,)
    ///     A fault detected (some alarm since the last reset); the isolation decision taken.
    /// table_fault : numpy.ndarray of int64, shape (n,)
    ///     Table 4.4 decision in the chain's Leu reading (zero-based thruster, -1 = none).
    /// table_fault_sign, table_fault_normalised : numpy.ndarray of int64, shape (n,)
    ///     Table 4.4 decision in each reading (-1 = none).
    /// g_psa : numpy.ndarray, shape (n, 6)
    ///     [g+, g-] of r_psa_1..3 before reset (dimensionless, as the thresholds).
    /// g_leu : numpy.ndarray, shape (n, 2)
    ///     [g+, g-] of r_Lue,3 before reset (dimensionless).
    /// fault : numpy.ndarray of int64, shape (n,)
    ///     Directional isolator's decision (zero-based thruster, -1 = none).
    FdiRun = "FdiRun" in "marine._core.fdi" {
        r_psa: Arr2, r_lue: Arr2, raw: Bools2, leu_raw: Bools2, alm: Bools2, detected: Bools1, decided: Bools1,
        table_fault: Ints1, table_fault_sign: Ints1, table_fault_normalised: Ints1, g_psa: Arr2, g_leu: Arr2,
        fault: Ints1,
    }
}

/// Residuals -> CUSUM -> latched alarms -> isolation (Fig 4.4). `yaw_scale_m` (m) and `max_sine`
/// None are the core's `DirectionalIsolator::YAW_SCALE_M` (10 m) and `MAX_SINE` (0.25).
#[pyclass(module = "marine._core.fdi")]
struct FdiChain {
    inner: fdi::FdiChain,
}

#[pymethods]
impl FdiChain {
    #[new]
    #[pyo3(signature = (M, D, t_bar, a, lam, h, psa, leu, window, yaw_scale_m = None, max_sine = None, leu_reading = None))]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: Matrix3<f64>,
        #[pyo3(from_py_with = arg::D)] D: Matrix3<f64>,
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::a)] a: f64,
        #[pyo3(from_py_with = arg::lam)] lam: Vector3<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::psa)] psa: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::leu)] leu: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::window)] window: usize,
        #[pyo3(from_py_with = arg::yaw_scale_m)] yaw_scale_m: Option<f64>,
        #[pyo3(from_py_with = arg::max_sine)] max_sine: Option<f64>,
        #[pyo3(from_py_with = arg::leu_reading)] leu_reading: Option<String>,
    ) -> PyResult<Self> {
        let p: nalgebra::SMatrix<f64, 3, 4> = smat("psa", &psa)?;
        let (yaw_scale_m, max_sine) = directional(yaw_scale_m, max_sine);
        let rowp = |i: usize| cusum_from(&format!("psa[{i}]"), &[p[(i, 0)], p[(i, 1)], p[(i, 2)], p[(i, 3)]]);
        let cfg = fdi::FdiChainConfig {
            a,
            lambda: [lam[0], lam[1], lam[2]],
            h,
            psa: [rowp(0)?, rowp(1)?, rowp(2)?],
            leu: cusum_from("leu", &vec_finite("leu", &leu)?)?,
            window,
            yaw_scale_m,
            max_sine,
            leu_reading: leu_reading.as_deref().map_or(Ok(fdi::LeuReading::Normalised), fdi::LeuReading::parse).py()?,
        };
        Ok(Self { inner: fdi::FdiChain::new(&M, &D, &tbar(&t_bar)?, &cfg).py()? })
    }

    /// Runs over (n, 3) measurements and (n, 6) commands: an :class:`FdiRun` of per-sample arrays.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::nu)] nu: PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<FdiRun> {
        let inner = &mut self.inner;
        let o = run_rows(py, &nu, &u, |y, u| inner.step(y, u))?;
        let n = o.len();
        let idx = |f: &dyn Fn(&fdi::FdiOutput) -> Option<usize>| -> Ints1 {
            Array1::from_iter(o.iter().map(|x| f(x).map_or(-1, |i| i as i64))).into_pyarray(py).unbind()
        };
        let g: Vec<f64> = o.iter().flat_map(|x| x.g_psa.iter().flatten().copied()).collect();
        Ok(FdiRun {
            r_psa: Array2::from_shape_fn((n, 3), |(k, j)| o[k].r_psa[j]).into_pyarray(py).unbind(),
            r_lue: Array2::from_shape_fn((n, 3), |(k, j)| o[k].r_lue[j]).into_pyarray(py).unbind(),
            raw: Array2::from_shape_fn((n, 3), |(k, j)| o[k].raw[j]).into_pyarray(py).unbind(),
            leu_raw: Array2::from_shape_fn((n, 2), |(k, j)| o[k].leu_raw[j]).into_pyarray(py).unbind(),
            alm: Array2::from_shape_fn((n, 5), |(k, j)| o[k].alm[j]).into_pyarray(py).unbind(),
            detected: Array1::from_iter(o.iter().map(|x| x.detected)).into_pyarray(py).unbind(),
            decided: Array1::from_iter(o.iter().map(|x| x.decided)).into_pyarray(py).unbind(),
            table_fault: idx(&|x| x.table_fault),
            table_fault_sign: idx(&|x| x.table_fault_by_reading[0]),
            table_fault_normalised: idx(&|x| x.table_fault_by_reading[1]),
            g_psa: rows_to_py2(py, n, 6, g)?.unbind(),
            g_leu: rows_to_py2(py, n, 2, o.iter().flat_map(|x| x.g_leu).collect())?.unbind(),
            fault: idx(&|x| x.fault),
        })
    }

    /// Clears alarms, decision and CUSUM states.
    fn reset_decision(&mut self) {
        self.inner.reset_decision();
    }
}

crate::convert::py_record! {
    /// One allocation of the reconfiguration bank (a frozen result of
    /// :meth:`Reconfigurator.allocate`).
    ///
    /// Attributes
    /// ----------
    /// u : numpy.ndarray, shape (6,)
    ///     Thrust of each thruster (N), within its limits.
    /// tau_achieved : numpy.ndarray, shape (3,)
    ///     Achieved generalised force ``T_bar u`` (N, N, N m).
    /// exact : bool
    ///     The demand was met exactly (no limit active).
    ReconfigAllocation = "ReconfigAllocation" in "marine._core.fdi" { u: Arr1, tau_achieved: Arr1, exact: bool }
}

/// Reconfiguration bank c0..c6 (Sec 4.5.5, eq 4.63). `yaw_scale_m` (m) None is the core's
/// `Reconfigurator::YAW_SCALE_M` (76.2 m).
#[pyclass(module = "marine._core.fdi", frozen)]
struct Reconfigurator {
    inner: fdi::Reconfigurator,
}

#[pymethods]
impl Reconfigurator {
    #[new]
    #[pyo3(signature = (t_bar, u_min, u_max, yaw_scale_m = None))]
    fn new(
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::u_min)] u_min: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::u_max)] u_max: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::yaw_scale_m)] yaw_scale_m: Option<f64>,
    ) -> PyResult<Self> {
        let cfg = fdi::ThrusterConfig::new(tbar(&t_bar)?, &arr6("u_min", &u_min)?, &arr6("u_max", &u_max)?).py()?;
        let yaw = yaw_scale_m.unwrap_or(fdi::Reconfigurator::YAW_SCALE_M);
        Ok(Self { inner: fdi::Reconfigurator::new(cfg, yaw).py()? })
    }

    /// Law c0 (fault=None) or c_{fault+1}: a :class:`ReconfigAllocation`. `stall` (N) fixes the
    /// faulty thruster at that thrust instead of 0.
    #[pyo3(signature = (tau, fault = None, stall = None))]
    fn allocate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::tau)] tau: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::fault)] fault: Option<usize>,
        #[pyo3(from_py_with = arg::stall)] stall: Option<f64>,
    ) -> PyResult<ReconfigAllocation> {
        let f = match (fault, stall) {
            (None, None) => None,
            (None, Some(_)) => return Err(config_err("stall", "given", "a fault index together with stall")),
            (Some(i), s) => Some(ThrusterFault { index: i, kind: s.map_or(FaultKind::Loss, FaultKind::Stall) }),
        };
        let a = self.inner.allocate(&svec("tau", &tau)?, f).py()?;
        Ok(ReconfigAllocation {
            u: to_py1(py, a.u.as_slice().to_vec())?.unbind(),
            tau_achieved: to_py1(py, a.tau.as_slice().to_vec())?.unbind(),
            exact: a.exact,
        })
    }
}

pub(crate) fn cusum_from(name: &str, v: &[f64]) -> PyResult<fdi::CusumParams> {
    if v.len() != 4 {
        return Err(config_err(name, format!("length {}", v.len()), "[mu0, sigma, nu, h]"));
    }
    Ok(fdi::CusumParams { mu0: v[0], sigma: v[1], nu: v[2], h: v[3] })
}

crate::convert::register! {
    fn supply_six_thrusters, fn siegmund_arl, fn cusum_arl, fn cusum_threshold_for_arl, fn estimate_noise,
    fn psa_alarms, fn table_4_4, fn isolate_table, fn isolate_directional, fn structural_analysis, ParityResidual,
    LuenbergerResidual, Cusum, FdiChain, Reconfigurator, ThrusterConfig, CusumStep, CusumRun, StructuralReport, FdiRun,
    ReconfigAllocation
}
