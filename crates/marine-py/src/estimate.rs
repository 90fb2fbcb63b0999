//! Bindings of `marine_core::estimate`: the wave-filtering multi-rate EKF and its helpers, and
//! (`estimate::{wave_filter, heading_ekf, wave_freq_observer}`) the heading wave filters and
//! observers, each with `step` and a batch `run`.

use marine_core::estimate::{self, Ekf as CoreEkf, EkfConfig, GainForm, LinearisePoint, UpdateReport as CoreReport};
use marine_core::estimate::{
    FirstOrder, HeadingEkf as CoreHeadingEkf, HeadingEkfConfig, Notch, WaveFilter as CoreWaveFilter,
    WaveFreqObserver as CoreObserver, WaveFreqObserverConfig, wave_filter::Response,
};
use nalgebra::{DMatrix, DVector, Matrix3};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{
    Floats, Out1, arg, dmat, or_default, pymethods_with_getters, rows_to_py2, svec, to_py1, to_py1_raw, to_py2,
    to_py2_raw, vec_finite,
};
use crate::errors::{IntoPyResult, config_err};

/// What one measurement update did (a frozen result).
///
/// Attributes
/// ----------
/// used : tuple of 3 bool
///     Rows used (north, east, heading).
/// gated : tuple of 2 bool
///     Groups rejected by the chi-square gate (position, heading).
/// nis : float
///     Normalised innovation squared of the rows used, -.
/// dof : int
///     Number of rows used.
/// innovation : numpy.ndarray, shape (3,)
///     m, m, rad (heading wrapped), zero for unused rows.
#[pyclass(module = "marine._core.estimate", frozen, get_all)]
struct UpdateReport {
    used: (bool, bool, bool),
    gated: (bool, bool),
    nis: f64,
    dof: usize,
    innovation: Py<PyArray1<f64>>,
}

/// Histories of :meth:`Ekf.run` (a frozen result).
///
/// Attributes
/// ----------
/// x : numpy.ndarray, shape (T, N)
///     State estimates.
/// p : numpy.ndarray, shape (T, N, N), or None
///     Covariances (with ``return_p``).
/// nis : numpy.ndarray, shape (T,)
///     Normalised innovation squared per step, -.
/// gated : numpy.ndarray of bool, shape (T, 2)
///     Gate rejections (position, heading) per step.
#[pyclass(module = "marine._core.estimate", frozen, get_all)]
struct EkfRun {
    x: Py<PyArray2<f64>>,
    p: Option<Py<PyArray3<f64>>>,
    nis: Py<PyArray1<f64>>,
    gated: Py<PyArray2<bool>>,
}

fn report(py: Python<'_>, r: &CoreReport) -> PyResult<UpdateReport> {
    crate::convert::finite_f64(r.nis)?;
    let ([u0, u1, u2], [g0, g1]) = (r.used, r.gated);
    Ok(UpdateReport {
        used: (u0, u1, u2),
        gated: (g0, g1),
        nis: r.nis,
        dof: r.dof,
        innovation: to_py1(py, r.innovation.as_slice().to_vec())?.unbind(),
    })
}

/// Wave-filtering multi-rate EKF for DP (thesis Sec 4.3, eqs 4.9-4.19).
///
/// State ``x = [xi (6); eta_LF (3); b (3); d (n_d); nu_LF (3)]`` (N = 15 + n_d); SI units,
/// angles rad; eta and b in NED, nu in body. :meth:`run` processes a whole record in Rust.
///
/// Parameters
/// ----------
/// M : array_like, shape (3, 3)
///     Mass matrix incl. added mass, kg and kg m^2.
/// D : array_like, shape (3, 3)
///     Linear damping, kg/s, kg m/s, kg m^2/s.
/// t_bar : array_like, shape (3, n_u)
///     Input matrix: tau = t_bar u (identity for u = tau).
/// omega0 : array_like, shape (3,)
///     Wave peak frequencies per DOF, rad/s.
/// zeta : array_like, shape (3,)
///     Wave model damping per DOF, -.
/// sigma_w : array_like, shape (3,)
///     Wave intensities per DOF (K_w = 2 zeta omega0 sigma_w).
/// q_w, q_b, q_nu : array_like, shape (3,)
///     Process noise spectral densities (wave, bias, velocity).
/// r : array_like, shape (3,)
///     Measurement variances (m^2, m^2, rad^2).
/// h : float
///     Sample time, s.
/// x0 : array_like, shape (N,)
///     Initial state.
/// p0 : array_like, shape (N, N)
///     Initial covariance, symmetric positive definite.
/// estimate_d : bool, optional
///     Include the input disturbances d (n_d = n_u); None: False.
/// q_d : array_like, shape (n_u,), optional
///     Spectral densities of d, required with ``estimate_d``.
/// gain_form : {"exact", "delta"}, optional
///     "exact" (None: available rows of H, R) or "delta" (thesis eq 4.19).
/// gate_probability : float, optional
///     Chi-square gate probability (e.g. 0.9999); None disables gating.
/// linearise_at : {"prior", "posterior"}, optional
///     "prior" (None: eq 4.12, at x(k+1|k)) or "posterior" (at x(k|k)).
///
/// Raises
/// ------
/// ConfigError
///     On bad shapes or values; NumericalError if p0 is not positive definite.
#[pyclass(module = "marine._core.estimate")]
struct Ekf {
    inner: CoreEkf,
}

pymethods_with_getters! {
impl Ekf {
    calls {
        /// State dimension N = 15 + n_d.
        n: usize,
    }
    arrays {
        /// State estimate, shape (N,).
        x,
    }
    #[new]
    #[pyo3(signature = (M, D, t_bar, omega0, zeta, sigma_w, q_w, q_b, q_nu, r, h, x0, p0, estimate_d = None, q_d = None, gain_form = None, gate_probability = None, linearise_at = None))]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: Matrix3<f64>,
        #[pyo3(from_py_with = arg::D)] D: Matrix3<f64>,
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::omega0)] omega0: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::zeta)] zeta: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::sigma_w)] sigma_w: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_w)] q_w: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_b)] q_b: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_nu)] q_nu: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::r)] r: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::x0)] x0: DVector<f64>,
        #[pyo3(from_py_with = arg::p0)] p0: DMatrix<f64>,
        #[pyo3(from_py_with = arg::estimate_d)] estimate_d: Option<bool>,
        #[pyo3(from_py_with = arg::q_d)] q_d: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::gain_form)] gain_form: Option<String>,
        #[pyo3(from_py_with = arg::gate_probability)] gate_probability: Option<f64>,
        #[pyo3(from_py_with = arg::linearise_at)] linearise_at: Option<String>,
    ) -> PyResult<Self> {
        let estimate_d = estimate_d.unwrap_or(false);
        let gain_form = GainForm::parse(gain_form.as_deref()).py()?;
        let linearise_at = LinearisePoint::parse(linearise_at.as_deref()).py()?;
        let cfg = EkfConfig {
            m: M,
            d: D,
            t_bar: dmat("t_bar", &t_bar)?,
            estimate_d,
            omega0: svec("omega0", &omega0)?,
            zeta: svec("zeta", &zeta)?,
            sigma_w: svec("sigma_w", &sigma_w)?,
            q_w: svec("q_w", &q_w)?,
            q_b: svec("q_b", &q_b)?,
            q_d: q_d.map(|a| vec_finite("q_d", &a)).transpose()?.unwrap_or_default(),
            q_nu: svec("q_nu", &q_nu)?,
            r: svec("r", &r)?,
            h,
            gain_form,
            gate_probability,
            linearise_at,
        };
        Ok(Self { inner: CoreEkf::new(cfg, &x0, &p0).py()? })
    }

    /// Time update with the input u (n_u,), held over the sample.
    fn predict(&mut self, #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.predict(&vec_finite("u", &u)?).py()
    }

    /// Measurement update with z = (north m, east m, heading rad) and availability flags (3):
    /// an :class:`UpdateReport`.
    fn update(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::z)] z: [f64; 3],
        #[pyo3(from_py_with = arg::available)] available: [bool; 3],
    ) -> PyResult<UpdateReport> {
        let r = self.inner.update(&z, &available).py()?;
        report(py, &r)
    }

    /// predict(u) then update(z, available): an :class:`UpdateReport`.
    fn step(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::u)] u: Floats,
        #[pyo3(from_py_with = arg::z)] z: [f64; 3],
        #[pyo3(from_py_with = arg::available)] available: [bool; 3],
    ) -> PyResult<UpdateReport> {
        let r = self.inner.step(&u, &z, &available).py()?;
        report(py, &r)
    }

    /// Filters a record: predict + update over the rows of u (T, n_u), z (T, 3) (NaN allowed where
    /// absent) and available (T, 3) bool; the covariances too with ``return_p`` (None: False).
    /// An :class:`EkfRun`.
    #[pyo3(signature = (u, z, available, return_p = None))]
    fn run(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::u)] u: DMatrix<f64>,
        #[pyo3(from_py_with = arg::z)] z: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::available)] available: PyReadonlyArray2<'_, bool>,
        #[pyo3(from_py_with = arg::return_p)] return_p: Option<bool>,
    ) -> PyResult<EkfRun> {
        let (za, aa) = (z.as_array(), available.as_array());
        if za.ncols() != 3 || aa.ncols() != 3 {
            return Err(config_err("z/available", format!("{:?}/{:?}", za.shape(), aa.shape()), "3 columns"));
        }
        let zs: Vec<[f64; 3]> = za.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let av: Vec<[bool; 3]> = aa.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let inner = &mut self.inner;
        // ~10 us per step: the interruptible path from 1000 steps
        let h = crate::parallel::detach_if(py, zs.len() >= 1000, || inner.run(&u, &zs, &av, return_p.unwrap_or(false)))?
            .py()?;
        let (k, n) = (h.steps, h.n);
        let p = h.p.map(|p| numpy::ndarray::Array3::from_shape_vec((k, n, n), p).map(|a| a.into_pyarray(py).unbind()));
        let g = numpy::ndarray::Array2::from_shape_vec((k, 2), h.gated);
        let shape = |e| config_err("P/gated", e, "a consistent shape");
        Ok(EkfRun {
            x: rows_to_py2(py, k, n, h.x)?.unbind(),
            p: p.transpose().map_err(shape)?,
            nis: to_py1(py, h.nis)?.unbind(),
            gated: g.map_err(shape)?.into_pyarray(py).unbind(),
        })
    }

    /// Covariance, shape (N, N).
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.p())
    }

    /// Kalman gain of the last update, shape (N, 3).
    #[getter]
    fn gain<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.gain())
    }

    /// Discrete transition of the last prediction, shape (N, N).
    #[getter]
    fn a_d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, self.inner.a_d())
    }

    /// Replaces the input matrix (3, n_u), e.g. T(alpha) for new azimuth angles.
    fn set_t_bar(&mut self, #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        self.inner.set_t_bar(&dmat("t_bar", &t_bar)?).py()
    }

    /// Sets the state (N,) and covariance (N, N).
    fn reset(
        &mut self,
        #[pyo3(from_py_with = arg::x0)] x0: DVector<f64>,
        #[pyo3(from_py_with = arg::p0)] p0: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        self.inner.reset(&x0, &dmat("p0", &p0)?).py()
    }
}
}

/// Exact ZOH pair (A_d, Q_d) by power series (falls back on Van Loan if ||A h||_1 > 1).
#[pyfunction]
fn ekf_discretise<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::Qc)] Qc: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let a = dmat("A", &A)?;
    let q = dmat("Qc", &Qc)?;
    let n = a.nrows();
    if a.shape() != (n, n) || q.shape() != (n, n) {
        return Err(config_err("A/Qc", format!("{:?}/{:?}", a.shape(), q.shape()), "square matrices of one size"));
    }
    let mut ad = DMatrix::zeros(n, n);
    let mut qd = DMatrix::zeros(n, n);
    let mut w = [DMatrix::zeros(n, n), DMatrix::zeros(n, n), DMatrix::zeros(n, n)];
    if !estimate::discretise_series(&a, &q, h, &mut ad, &mut qd, &mut w).py()? {
        let (a2, q2) = marine_core::math::van_loan_q(&a, &q, h).py()?;
        ad = a2;
        qd = q2;
    }
    Ok((to_py2(py, &ad)?, to_py2(py, &qd)?))
}

/// The thesis' three-term approximation (4.17) of Q_d.
#[pyfunction]
fn q_d_thesis_series<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::A)] A: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::Q)] Q: PyReadonlyArray2<'py, f64>,
    #[pyo3(from_py_with = arg::h)] h: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    to_py2(py, &estimate::q_d_thesis_series(&dmat("A", &A)?, &dmat("Q", &Q)?, h).py()?)
}

/// Chi-square quantile for 1-3 degrees of freedom.
#[pyfunction]
fn chi2_quantile(#[pyo3(from_py_with = arg::p)] p: f64, #[pyo3(from_py_with = arg::dof)] dof: usize) -> PyResult<f64> {
    estimate::chi2_quantile(p, dof).py()
}

// ---- heading wave filters and observers (estimate::{wave_filter, heading_ekf, wave_freq_observer})

fn responses<'py>(py: Python<'py>, w: &[f64], f: impl Fn(f64) -> Response) -> Bound<'py, PyArray1<Complex64>> {
    let v: Vec<Complex64> = w
        .iter()
        .map(|&x| {
            let (re, im) = f(x);
            Complex64::new(re, im)
        })
        .collect();
    v.into_pyarray(py)
}

fn check_h(h: f64) -> PyResult<f64> {
    if h.is_finite() && h > 0.0 { Ok(h) } else { Err(config_err("h", h, "a finite step > 0 (s)")) }
}

/// Highest |w| (rad/s) of a frequency response: far above any filter here, below where `w^4` of a
/// second-order section's numerator and denominator overflow (NaN = inf / inf).
const MAX_RESPONSE_W: f64 = 1e6;

/// The frequencies of a continuous response at `s = j w`: finite, `|w| <= MAX_RESPONSE_W`.
fn continuous_grid(w: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    let w = vec_finite("w", w)?;
    if let Some((i, &wi)) = w.iter().enumerate().find(|&(_, &wi)| wi.abs() > MAX_RESPONSE_W) {
        return Err(config_err(&format!("w[{i}]"), wi, &format!("a frequency |w| <= {MAX_RESPONSE_W:e} rad/s")));
    }
    Ok(w)
}

/// The frequencies of a discrete response at `z = exp(j w h)`: finite, and each `w h` finite (the
/// angle of `z`; 1e300 rad/s at h = 1e300 s has none).
fn discrete_grid(w: &PyReadonlyArray1<'_, f64>, h: f64) -> PyResult<(Vec<f64>, f64)> {
    let h = check_h(h)?;
    let w = vec_finite("w", w)?;
    if let Some((i, &wi)) = w.iter().enumerate().find(|&(_, &wi)| !(wi * h).is_finite()) {
        return Err(config_err(&format!("w[{i}] * h"), wi * h, "a finite angle w h (rad) of z = exp(j w h)"));
    }
    Ok((w, h))
}

/// The `#[pymethods]` of a linear filter class (`inner` with `step`, `response` and
/// `response_discrete`): `step`, `response`, `response_discrete`, then the class's own methods.
macro_rules! filter_methods {
    ($t:ident { $($own:tt)* }) => {
        #[pymethods]
        impl $t {
            /// Output for input u, then one step.
            fn step(&mut self, #[pyo3(from_py_with = arg::u)] u: f64) -> PyResult<f64> {
                Ok(self.inner.step(u))
            }

            /// Continuous response h(j w) at w (rad/s).
            fn response<'py>(
                &self,
                py: Python<'py>,
                #[pyo3(from_py_with = arg::w)] w: PyReadonlyArray1<'py, f64>,
            ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
                Ok(responses(py, &continuous_grid(&w)?, |x| self.inner.response(x)))
            }

            /// Discrete response at z = exp(j w h).
            fn response_discrete<'py>(
                &self,
                py: Python<'py>,
                #[pyo3(from_py_with = arg::w)] w: PyReadonlyArray1<'py, f64>,
                #[pyo3(from_py_with = arg::h)] h: f64,
            ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
                let (w, h) = discrete_grid(&w, h)?;
                Ok(responses(py, &w, |x| self.inner.response_discrete(x, h)))
            }

            $($own)*
        }
    };
}

/// First-order low-pass 1/(1 + T s) or high-pass T s/(1 + T s), exact ZOH discrete form:
/// time constant ``t`` (s), step ``h`` (s), ``kind`` "low" (None) or "high", initial state ``x0``
/// (None: 0, at rest).
#[pyclass(module = "marine._core.estimate")]
struct FirstOrderFilter {
    inner: FirstOrder,
}

filter_methods! {
FirstOrderFilter {
    #[new]
    #[pyo3(signature = (t, h, kind = None, x0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::t)] t: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        kind: Option<&str>,
        #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
    ) -> PyResult<Self> {
        let x0 = x0.unwrap_or(0.0);
        let inner = match kind.unwrap_or("low") {
            "low" => FirstOrder::low_pass(t, h, x0),
            "high" => FirstOrder::high_pass(t, h, x0),
            other => return Err(config_err("kind", other, "'low' or 'high'")),
        }
        .py()?;
        Ok(Self { inner })
    }

    /// Filters a series (one sample per step).
    fn run(&mut self, #[pyo3(from_py_with = arg::u)] u: Floats) -> PyResult<Out1> {
        Ok(Out1(u.iter().map(|&x| self.inner.step(x)).collect()))
    }

    /// (A_d, B_d) of the low-pass state.
    fn discrete(&self) -> (f64, f64) {
        self.inner.discrete()
    }
}
}

/// Notch (s^2 + 2 zeta w_n s + w_n^2)/(s + w_n)^2, exact ZOH discrete form: ``w_n`` rad/s,
/// ``zeta``, step ``h`` (s), initial input ``u0`` (None: 0, at rest).
#[pyclass(module = "marine._core.estimate")]
struct NotchFilter {
    inner: Notch,
}

filter_methods! {
NotchFilter {
    #[new]
    #[pyo3(signature = (w_n, zeta, h, u0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::w_n)] w_n: f64,
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::u0)] u0: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Self { inner: Notch::new(w_n, zeta, h, u0.unwrap_or(0.0)).py()? })
    }

    /// Filters a series.
    fn run(&mut self, #[pyo3(from_py_with = arg::u)] u: Floats) -> PyResult<Out1> {
        Ok(Out1(u.iter().map(|&x| self.inner.step(x)).collect()))
    }

    /// (A_d (2x2), B_d (2,)).
    fn discrete<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>) {
        let (a, b) = self.inner.discrete();
        (to_py2_raw(py, &a), to_py1_raw(py, b.as_slice().to_vec()))
    }

    /// Retunes the notch frequency (rad/s), keeping the state.
    fn set_frequency(&mut self, #[pyo3(from_py_with = arg::w_n)] w_n: f64) -> PyResult<()> {
        self.inner.set_frequency(w_n).py()
    }

    /// Notch frequency, rad/s.
    #[getter]
    fn w_n(&self) -> f64 {
        self.inner.w_n()
    }
}
}

/// Cascaded wave filter: 1-3 notches (``w_n`` rad/s, ``zeta``) then an optional first-order
/// low-pass (``t_lp`` s; None: none), step ``h`` (s), initial input ``u0`` (None: 0, at rest).
#[pyclass(module = "marine._core.estimate")]
struct WaveFilter {
    inner: CoreWaveFilter,
}

filter_methods! {
WaveFilter {
    #[new]
    #[pyo3(signature = (w_n, zeta, h, t_lp = None, u0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::w_n)] w_n: Vec<f64>,
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::t_lp)] t_lp: Option<f64>,
        #[pyo3(from_py_with = arg::u0)] u0: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Self { inner: CoreWaveFilter::new(&w_n, zeta, t_lp, h, u0.unwrap_or(0.0)).py()? })
    }

    /// Filters a series.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::u)] u: Floats,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        to_py1(py, self.inner.run(&u).py()?)
    }

    /// Retunes notch i (rad/s).
    fn set_notch_frequency(
        &mut self,
        #[pyo3(from_py_with = arg::i)] i: usize,
        #[pyo3(from_py_with = arg::w_n)] w_n: f64,
    ) -> PyResult<()> {
        self.inner.set_notch_frequency(i, w_n).py()
    }
}
}

/// Five-state heading EKF, state [xi_w, psi_w, psi, r, b]: Nomoto ``k`` (1/s), ``t`` (s) and ``n3``,
/// WF model ``omega0`` (rad/s), ``lam``, ``k_w``, process noise ``q`` (3), compass variance ``r``
/// (rad^2), step ``h`` (s), initial heading ``psi0`` (rad) and covariance diagonal ``p0`` (5).
/// ``None`` takes ``HeadingEkfConfig::default()``'s value: n3 0, lam 0.1, k_w 1, q (1e-4, 1e-8,
/// 1e-9), r (0.5 deg)^2, psi0 0, p0 (1e-3, 1e-3, 1e-2, 1e-4, 1e-3).
#[pyclass(module = "marine._core.estimate")]
struct HeadingEkf {
    inner: CoreHeadingEkf,
}

#[pymethods]
impl HeadingEkf {
    #[new]
    #[pyo3(signature = (k, t, omega0, h, n3 = None, lam = None, k_w = None, q = None, r = None, psi0 = None, p0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::k)] k: f64,
        #[pyo3(from_py_with = arg::t)] t: f64,
        #[pyo3(from_py_with = arg::omega0)] omega0: f64,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::n3)] n3: Option<f64>,
        #[pyo3(from_py_with = arg::lam)] lam: Option<f64>,
        #[pyo3(from_py_with = arg::k_w)] k_w: Option<f64>,
        #[pyo3(from_py_with = arg::q)] q: Option<(f64, f64, f64)>,
        #[pyo3(from_py_with = arg::r)] r: Option<f64>,
        #[pyo3(from_py_with = arg::psi0)] psi0: Option<f64>,
        #[pyo3(from_py_with = arg::p0)] p0: Option<[f64; 5]>,
    ) -> PyResult<Self> {
        let d = HeadingEkfConfig::default();
        let cfg = or_default!(HeadingEkfConfig from d { n3, k_w, r, psi0, p0;
            k, t, omega0, h, lambda: lam.unwrap_or(d.lambda), q: q.map_or(d.q, |q| [q.0, q.1, q.2])
        });
        Ok(Self { inner: CoreHeadingEkf::new(cfg).py()? })
    }

    /// Correction with y (if given), returns the posterior [xi_w, psi_w, psi, r, b], then predicts with delta.
    #[pyo3(signature = (delta, y = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::delta)] delta: f64,
        #[pyo3(from_py_with = arg::y)] y: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        to_py1(py, self.inner.step(delta, y).py()?.x_hat.as_slice().to_vec())
    }

    /// Compass correction; returns the innovation (rad).
    fn correct(&mut self, #[pyo3(from_py_with = arg::y)] y: f64) -> PyResult<f64> {
        self.inner.correct(y).py()
    }

    /// Prediction over one step with delta held.
    fn predict(&mut self, #[pyo3(from_py_with = arg::delta)] delta: f64) -> PyResult<()> {
        self.inner.predict(delta).py()
    }

    /// Batch: delta (n,), compass y at every `every`-th step (None: every step): (n, 5) posterior
    /// estimates.
    #[pyo3(signature = (delta, y, every = None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::delta)] delta: Floats,
        #[pyo3(from_py_with = arg::y)] y: Floats,
        #[pyo3(from_py_with = arg::every)] every: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let every = every.unwrap_or(1);
        let inner = &mut self.inner;
        let out = py.detach(|| inner.run(&delta, &y, every)).py()?;
        rows_to_py2(py, delta.len(), 5, out)
    }

    /// Current state estimate.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.state().as_slice().to_vec())
    }

    /// Current covariance (5x5).
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.covariance())
    }

    /// Discrete process-noise covariance Q_d.
    #[getter]
    fn q_d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.q_d())
    }

    /// Transition matrix exp(A h) linearised at yaw rate r (rad/s; None: 0).
    #[pyo3(signature = (r = None))]
    fn transition<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::r)] r: Option<f64>,
    ) -> Bound<'py, PyArray2<f64>> {
        to_py2_raw(py, &self.inner.transition(r.unwrap_or(0.0)))
    }
}

/// Adaptive wave-frequency observer (online peak encounter frequency): step ``h`` (s), ``lam``
/// (rad/s), adaptation gain ``gamma`` (1/s), ``mu``, bounds [``w_min``, ``w_max``] and start ``w0``
/// (rad/s). ``None`` takes ``WaveFreqObserverConfig::default()``'s value: lam 1, gamma 0.05,
/// mu 1e-12, bounds [0.2, 3], w0 1.
#[pyclass(module = "marine._core.estimate")]
struct WaveFreqObserver {
    inner: CoreObserver,
}

pymethods_with_getters! {
impl WaveFreqObserver {
    calls {
        /// Current estimate, rad/s.
        omega: f64,
        /// Whether the last update was held at a bound.
        at_bound: bool,
    }
    #[new]
    #[pyo3(signature = (h, lam = None, gamma = None, mu = None, w_min = None, w_max = None, w0 = None))]
    fn new(
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::lam)] lam: Option<f64>,
        #[pyo3(from_py_with = arg::gamma)] gamma: Option<f64>,
        #[pyo3(from_py_with = arg::mu)] mu: Option<f64>,
        #[pyo3(from_py_with = arg::w_min)] w_min: Option<f64>,
        #[pyo3(from_py_with = arg::w_max)] w_max: Option<f64>,
        #[pyo3(from_py_with = arg::w0)] w0: Option<f64>,
    ) -> PyResult<Self> {
        let d = WaveFreqObserverConfig::default();
        let cfg = or_default!(WaveFreqObserverConfig from d {
            gamma, mu, w_min, w_max, w0; lambda: lam.unwrap_or(d.lambda), h
        });
        Ok(Self { inner: CoreObserver::new(cfg).py()? })
    }

    /// Takes a sample, returns the frequency estimate (rad/s).
    fn step(&mut self, #[pyo3(from_py_with = arg::y)] y: f64) -> PyResult<f64> {
        self.inner.step(y).py()
    }

    /// Batch: estimates after each sample.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::y)] y: Floats,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let inner = &mut self.inner;
        to_py1(py, py.detach(|| inner.run(&y)).py()?)
    }
}
}

crate::convert::register! {
    Ekf, UpdateReport, EkfRun, fn ekf_discretise, fn q_d_thesis_series, fn chi2_quantile, FirstOrderFilter,
    NotchFilter, WaveFilter, HeadingEkf, WaveFreqObserver
}
