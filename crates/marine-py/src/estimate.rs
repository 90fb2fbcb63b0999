//! Bindings of `marine_core::estimate`: the wave-filtering multi-rate EKF and its helpers.

use marine_core::estimate::{self, Ekf as CoreEkf, EkfConfig, GainForm, LinearisePoint, UpdateReport as CoreReport};
use nalgebra::{DMatrix, DVector, Matrix3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::arg;
use crate::convert::{dmat, rows_to_py2, smat, svec, to_py1, to_py1_raw, to_py2, to_py2_raw, vec_finite};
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
#[pyclass(module = "marine._core", frozen, get_all)]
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
#[pyclass(module = "marine._core", frozen, get_all)]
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
#[pyclass(module = "marine._core")]
struct Ekf {
    inner: CoreEkf,
}

#[pymethods]
impl Ekf {
    #[new]
    #[pyo3(signature = (M, D, t_bar, omega0, zeta, sigma_w, q_w, q_b, q_nu, r, h, x0, p0, estimate_d = None, q_d = None, gain_form = None, gate_probability = None, linearise_at = None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = arg::M)] M: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::D)] D: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::t_bar)] t_bar: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::omega0)] omega0: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::zeta)] zeta: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::sigma_w)] sigma_w: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_w)] q_w: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_b)] q_b: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::q_nu)] q_nu: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::r)] r: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::x0)] x0: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::p0)] p0: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::estimate_d)] estimate_d: Option<bool>,
        #[pyo3(from_py_with = arg::q_d)] q_d: Option<PyReadonlyArray1<'_, f64>>,
        #[pyo3(from_py_with = arg::gain_form)] gain_form: Option<String>,
        #[pyo3(from_py_with = arg::gate_probability)] gate_probability: Option<f64>,
        #[pyo3(from_py_with = arg::linearise_at)] linearise_at: Option<String>,
    ) -> PyResult<Self> {
        let estimate_d = estimate_d.unwrap_or(false);
        let gain_form = match gain_form.as_deref().unwrap_or("exact") {
            "exact" => GainForm::Exact,
            "delta" => GainForm::Delta,
            other => return Err(config_err("gain_form", other, "'exact' or 'delta'")),
        };
        let linearise_at = match linearise_at.as_deref().unwrap_or("prior") {
            "prior" => LinearisePoint::Prior,
            "posterior" => LinearisePoint::Posterior,
            other => return Err(config_err("linearise_at", other, "'prior' or 'posterior'")),
        };
        let m: Matrix3<f64> = smat("M", &M)?;
        let d: Matrix3<f64> = smat("D", &D)?;
        let cfg = EkfConfig {
            m,
            d,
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
        let x0 = DVector::from_vec(vec_finite("x0", &x0)?);
        let p0 = dmat("p0", &p0)?;
        Ok(Self { inner: CoreEkf::new(cfg, &x0, &p0).py()? })
    }

    /// State dimension N = 15 + n_d.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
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
        #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::z)] z: [f64; 3],
        #[pyo3(from_py_with = arg::available)] available: [bool; 3],
    ) -> PyResult<UpdateReport> {
        let u = vec_finite("u", &u)?;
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
        #[pyo3(from_py_with = arg::u)] u: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::z)] z: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::available)] available: PyReadonlyArray2<'_, bool>,
        #[pyo3(from_py_with = arg::return_p)] return_p: Option<bool>,
    ) -> PyResult<EkfRun> {
        let u = dmat("u", &u)?;
        let (za, aa) = (z.as_array(), available.as_array());
        if za.ncols() != 3 || aa.ncols() != 3 {
            return Err(config_err("z/available", format!("{:?}/{:?}", za.shape(), aa.shape()), "3 columns"));
        }
        let zs: Vec<[f64; 3]> = za.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let av: Vec<[bool; 3]> = aa.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let inner = &mut self.inner;
        let h = py.detach(|| inner.run(&u, &zs, &av, return_p.unwrap_or(false))).py()?;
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

    /// State estimate, shape (N,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.inner.x().as_slice().to_vec())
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
        #[pyo3(from_py_with = arg::x0)] x0: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::p0)] p0: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let x0 = DVector::from_vec(vec_finite("x0", &x0)?);
        self.inner.reset(&x0, &dmat("p0", &p0)?).py()
    }
}

/// Exact ZOH pair (A_d, Q_d) by power series (falls back on Van Loan if ||A h||_1 > 1).
#[pyfunction]
#[allow(non_snake_case)]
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
#[allow(non_snake_case)]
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Ekf>()?;
    m.add_class::<UpdateReport>()?;
    m.add_class::<EkfRun>()?;
    m.add_function(wrap_pyfunction!(ekf_discretise, m)?)?;
    m.add_function(wrap_pyfunction!(q_d_thesis_series, m)?)?;
    m.add_function(wrap_pyfunction!(chi2_quantile, m)?)?;
    Ok(())
}
