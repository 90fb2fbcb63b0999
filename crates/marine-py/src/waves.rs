//! Bindings of `marine_core::waves` (submodule `marine._core.waves`): spectra, WMO codes, encounter
//! frequency, wave synthesis, RAO loads and the sea-state relations of `waves::seastate` (below). No
//! physics here: conversion, validation of shapes, GIL release.

use marine_core::waves::{
    self, Discretisation, JonswapNormalisation, Outside, RaoInterpolation, RaoTable, Spectrum, Spreading,
    SynthesisOptions, TorsethaugenModel, WaveField,
};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{
    Floats, Out1, arg, finite_f64, or_default, pymethods_with_getters, rows_to_py2, to_py1, to_py1_nan, to_py1_raw,
    vec_finite,
};
use crate::errors::{IntoPyResult, config_err};

fn map1<'py>(
    py: Python<'py>,
    a: &PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    to_py1(py, vec_finite("omega", a)?.into_iter().map(f).collect())
}

/// The coefficients of the MPM / PM form ``S = A w^-5 exp(-B w^-4)``, eq (2.7) (a frozen result).
///
/// Attributes
/// ----------
/// a : float
///     A, m^2 s^-4.
/// b : float
///     B, s^-4.
#[pyclass(name = "MpmCoefficients", module = "marine._core.waves", frozen, get_all)]
struct PyMpmCoefficients {
    a: f64,
    b: f64,
}

#[pymethods]
impl PyMpmCoefficients {
    fn __repr__(&self) -> String {
        format!("MpmCoefficients(a={:?}, b={:?})", self.a, self.b)
    }
}

/// The interpolated RAO of every DOF at one (omega, chi) (a frozen result of ``RaoTable.interpolate``).
///
/// Attributes
/// ----------
/// amplitude : numpy.ndarray, shape (n_dof,)
///     |F| per DOF, in the table's unit (per unit wave amplitude; per amplitude squared for drift).
/// phase : numpy.ndarray, shape (n_dof,)
///     arg F per DOF, rad.
#[pyclass(name = "RaoValue", module = "marine._core.waves", frozen, get_all)]
struct PyRaoValue {
    amplitude: Py<PyArray1<f64>>,
    phase: Py<PyArray1<f64>>,
}

#[pymethods]
impl PyRaoValue {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!("RaoValue(n_dof={})", self.amplitude.bind(py).len())
    }
}

crate::convert::f64_record! {
    /// One part of a Torsethaugen spectrum (a frozen result of ``Spectrum.torsethaugen_parts``).
    ///
    /// Attributes
    /// ----------
    /// hs : float
    ///     Significant wave height of the part, m.
    /// tp : float
    ///     Its peak period, s.
    /// gamma : float
    ///     Its peak enhancement, dimensionless.
    /// n : float
    ///     High-frequency exponent N, dimensionless.
    /// m : float
    ///     Spectral-width exponent M, dimensionless.
    /// g0 : float
    ///     Shape normalisation G0, dimensionless.
    /// a_gamma : float
    ///     Peak-enhancement normalisation A_gamma actually applied, dimensionless.
    PyTorsethaugenPart = "TorsethaugenPart" in "marine._core.waves" from waves::spectrum::TorsethaugenPart {
        hs, tp, gamma, n, m, g0, a_gamma,
    }
}

/// A validated one-sided wave spectrum S(omega), m^2 s, of the frequency omega, rad/s.
///
/// Build one with ``marine.waves.spectrum(kind, hs, tp=...)`` or the static constructors
/// ``Spectrum.mpm``, ``Spectrum.jonswap``, ``Spectrum.pierson_moskowitz``,
/// ``Spectrum.torsethaugen``. The spectrum is callable: ``spec(omega)`` is ``spec.density(omega)``
/// for a float or an array of any shape.
///
/// Attributes
/// ----------
/// kind : str
///     ``"mpm"``, ``"pm"``, ``"jonswap"`` or ``"torsethaugen"``.
/// hs : float
///     Significant wave height, m.
///
/// Examples
/// --------
/// >>> from marine import waves
/// >>> s = waves.spectrum("jonswap", 3.0, tp=9.0)
/// >>> round(s.hs, 6), s(0.7) > 0
/// (3.0, True)
#[pyclass(frozen, from_py_object, name = "Spectrum", module = "marine._core.waves")]
#[derive(Clone)]
pub struct PySpectrum {
    pub inner: Spectrum,
}

pymethods_with_getters! {
impl PySpectrum {
    calls {
        /// Formula name.
        kind: &'static str,
        /// Hs parameter given to the constructor, m.
        hs: f64,
    }
    /// ITTC / Modified Pierson-Moskowitz (eq 2.7) from Hs and exactly one of t1, tz, tp, w0.
    #[staticmethod]
    #[pyo3(signature = (hs, *, t1 = None, tz = None, tp = None, w0 = None))]
    fn mpm(
        #[pyo3(from_py_with = arg::hs)] hs: f64,
        #[pyo3(from_py_with = arg::t1)] t1: Option<f64>,
        #[pyo3(from_py_with = arg::tz)] tz: Option<f64>,
        #[pyo3(from_py_with = arg::tp)] tp: Option<f64>,
        #[pyo3(from_py_with = arg::w0)] w0: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Self { inner: Spectrum::mpm(hs, t1, tz, tp, w0).py()? })
    }

    /// ITTC / MPM from the coefficients A [m^2 s^-4] and B [s^-4] of eq (2.7).
    #[staticmethod]
    #[pyo3(name = "mpm_ab")]
    fn mpm_ab(#[pyo3(from_py_with = arg::A)] A: f64, #[pyo3(from_py_with = arg::B)] B: f64) -> PyResult<Self> {
        Ok(Self { inner: Spectrum::mpm_ab(A, B).py()? })
    }

    /// Pierson-Moskowitz fully developed sea for the wind speed at 19.5 m (m/s).
    #[staticmethod]
    fn pierson_moskowitz(#[pyo3(from_py_with = arg::wind_speed)] wind_speed: f64) -> PyResult<Self> {
        Ok(Self { inner: Spectrum::pierson_moskowitz(wind_speed).py()? })
    }

    /// JONSWAP; normalisation in {"none", "dnv", "exact"}. None is the core's value:
    /// `Spectrum::JONSWAP_GAMMA` (3.3), `JONSWAP_SIGMA_A` (0.07), `JONSWAP_SIGMA_B` (0.09),
    /// `JonswapNormalisation::default()` (DNV).
    #[staticmethod]
    #[pyo3(signature = (hs, tp, gamma = None, sigma_a = None, sigma_b = None, normalisation = None))]
    fn jonswap(
        #[pyo3(from_py_with = arg::hs)] hs: f64,
        #[pyo3(from_py_with = arg::tp)] tp: f64,
        #[pyo3(from_py_with = arg::gamma)] gamma: Option<f64>,
        #[pyo3(from_py_with = arg::sigma_a)] sigma_a: Option<f64>,
        #[pyo3(from_py_with = arg::sigma_b)] sigma_b: Option<f64>,
        normalisation: Option<&str>,
    ) -> PyResult<Self> {
        let gamma = gamma.unwrap_or(Spectrum::JONSWAP_GAMMA);
        let (sigma_a, sigma_b) =
            (sigma_a.unwrap_or(Spectrum::JONSWAP_SIGMA_A), sigma_b.unwrap_or(Spectrum::JONSWAP_SIGMA_B));
        let n = JonswapNormalisation::parse(normalisation).py()?;
        Ok(Self { inner: Spectrum::jonswap(hs, tp, gamma, sigma_a, sigma_b, n).py()? })
    }

    /// Torsethaugen double-peaked spectrum: model "2004" (Torsethaugen & Haver 2004 simplified,
    /// DNV-RP-C205 3.5.7; default) or "1996" (Torsethaugen 1996, SINTEF STF22 A96204, full model).
    #[staticmethod]
    #[pyo3(signature = (hs, tp, model = None))]
    fn torsethaugen(
        #[pyo3(from_py_with = arg::hs)] hs: f64,
        #[pyo3(from_py_with = arg::tp)] tp: f64,
        #[pyo3(from_py_with = arg::model)] model: Option<String>,
    ) -> PyResult<Self> {
        let m = model.as_deref().map_or(Ok(TorsethaugenModel::default()), TorsethaugenModel::parse).py()?;
        Ok(Self { inner: Spectrum::torsethaugen_with(hs, tp, m).py()? })
    }

    /// (A, B) of eq (2.7) for mpm / pm, else None.
    fn mpm_coefficients(&self) -> Option<PyMpmCoefficients> {
        self.inner.mpm_coefficients().map(|(a, b)| PyMpmCoefficients { a, b })
    }

    /// JONSWAP normalisation factor alpha (None for other spectra).
    fn jonswap_alpha(&self) -> Option<f64> {
        match &self.inner {
            Spectrum::Jonswap(j) => Some(j.alpha()),
            _ => None,
        }
    }

    /// Torsethaugen model "2004" or "1996" (None for other spectra).
    fn torsethaugen_model(&self) -> Option<&'static str> {
        match &self.inner {
            Spectrum::Torsethaugen { model: TorsethaugenModel::Simplified2004, .. } => Some("2004"),
            Spectrum::Torsethaugen { model: TorsethaugenModel::Full1996, .. } => Some("1996"),
            _ => None,
        }
    }

    /// The two Torsethaugen parts, primary peak first, with their exponents and normalisations
    /// ``n``, ``m``, ``g0``, ``a_gamma`` (None for other spectra).
    fn torsethaugen_parts(&self) -> Option<Vec<PyTorsethaugenPart>> {
        match &self.inner {
            Spectrum::Torsethaugen { parts, .. } => Some(parts.iter().map(PyTorsethaugenPart::from).collect()),
            _ => None,
        }
    }

    /// S(omega), m^2 s: the spectrum is callable, ``spec(omega)`` is ``spec.density(omega)``.
    ///
    /// ``omega`` is a float (returns a float) or an array of frequencies, rad/s (returns an
    /// array of the same shape).
    fn __call__<'py>(&self, py: Python<'py>, omega: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if omega.is_instance_of::<pyo3::types::PyFloat>() || omega.is_instance_of::<pyo3::types::PyInt>() {
            let w = <f64 as crate::convert::Arg<'py>>::extract_arg("omega", omega)?;
            return Ok(crate::convert::finite_f64(self.inner.density(w))?.into_pyobject(py)?.into_any());
        }
        let np = py.import("numpy")?;
        let a = np.call_method1("asarray", (omega, "float64"))?;
        let shape = a.getattr("shape")?;
        let flat = np.call_method1("ascontiguousarray", (a.call_method1("reshape", (-1,))?,))?;
        let flat: PyReadonlyArray1<'py, f64> = arg::omega(&flat)?;
        map1(py, &flat, |w| self.inner.density(w))?.call_method1("reshape", (shape,))
    }

    /// S(omega), m^2 s.
    fn density<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map1(py, &omega, |w| self.inner.density(w))
    }

    /// Slope spectrum omega^4/g^2 S(omega), rad^2 s (eq 2.8).
    fn slope_density<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map1(py, &omega, |w| self.inner.slope_density(w))
    }

    /// Spectral moment m_n, n in 0..=3.
    fn moment(&self, #[pyo3(from_py_with = arg::n)] n: u32) -> PyResult<f64> {
        self.inner.moment(n).py()
    }

    /// Band moment of order n over [lo, hi].
    fn moment_band(
        &self,
        #[pyo3(from_py_with = arg::n)] n: i32,
        #[pyo3(from_py_with = arg::lo)] lo: f64,
        #[pyo3(from_py_with = arg::hi)] hi: f64,
    ) -> PyResult<f64> {
        self.inner.moment_band(n, lo, hi).py()
    }

    /// 4 sqrt(m0), m.
    fn hm0(&self) -> PyResult<f64> {
        self.inner.hm0().py()
    }

    /// 2 pi m0/m1, s.
    fn mean_period(&self) -> PyResult<f64> {
        self.inner.mean_period().py()
    }

    /// 2 pi sqrt(m0/m2), s.
    fn zero_crossing_period(&self) -> PyResult<f64> {
        self.inner.zero_crossing_period().py()
    }

    /// Peak frequency, rad/s.
    fn peak_frequency(&self) -> f64 {
        self.inner.peak_frequency()
    }

    /// Peak period, s.
    fn peak_period(&self) -> f64 {
        self.inner.peak_period()
    }

    /// Peak frequency of the slope spectrum, rad/s.
    fn slope_peak_frequency(&self) -> f64 {
        self.inner.slope_peak_frequency()
    }

    /// Autocorrelation of the elevation, ``R(lag) = int_0^inf S(omega) cos(omega lag) d omega``
    /// (eq 2.6, the Wiener-Khinchin pair of the one-sided spectrum: ``R(0) = m0``, even, ``|R| <= m0``).
    ///
    /// Parameters
    /// ----------
    /// lag : array_like of float
    ///     Time lags, s (finite; ``|lag|`` at most about ``2e5 pi / W`` for the cut-off ``W`` of
    ///     the integral, some 1e4 s for a sea of Tp ~ 10 s).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     ``R`` at each lag, m^2, within ``1e-7 m0`` (the dropped tail and the quadrature).
    ///
    /// Examples
    /// --------
    /// >>> from marine import waves
    /// >>> s = waves.spectrum("mpm", 2.0, tp=8.0)
    /// >>> r = s.autocorrelation([0.0, 4.0])
    /// >>> abs(r[0] - 2.0**2 / 16) < 1e-7, bool(abs(r[1]) < r[0])
    /// (True, True)
    fn autocorrelation(&self, py: Python<'_>, #[pyo3(from_py_with = arg::lag)] lag: Floats) -> PyResult<Out1> {
        let spec = &self.inner;
        // each lag is at least a few milliseconds of quadrature
        crate::parallel::detach_if(py, lag.len() >= 16, || spec.autocorrelation(&lag))?.py().map(Out1)
    }

    /// Slope variance up to omega_max, rad^2.
    fn slope_variance(&self, #[pyo3(from_py_with = arg::omega_max)] omega_max: f64) -> PyResult<f64> {
        self.inner.slope_variance(omega_max).py()
    }

    fn __repr__(&self) -> String {
        format!("Spectrum.{}(hs={}, tp={:.6})", self.inner.kind(), self.inner.hs(), self.inner.peak_period())
    }
}
}

/// Encounter frequency w - w^2 U cos(chi)/g (eq 2.19), rad/s.
#[pyfunction]
fn encounter_frequency<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    map1(py, &omega, |w| waves::encounter_frequency(w, u, chi))
}

/// d w_e/d w = 1 - 2 w U cos(chi)/g (eq 2.21).
#[pyfunction]
fn encounter_jacobian<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    map1(py, &omega, |w| waves::encounter_jacobian(w, u, chi))
}

/// w* = g/(2 U cos chi) or None.
#[pyfunction]
fn singular_frequency(#[pyo3(from_py_with = arg::u)] u: f64, #[pyo3(from_py_with = arg::chi)] chi: f64) -> Option<f64> {
    // a frequency beyond f64 (u -> 0) is no singular frequency at all
    waves::singular_frequency(u, chi).filter(|w| w.is_finite())
}

/// g/(4 U cos chi) or None.
#[pyfunction]
fn max_encounter_frequency(
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
) -> Option<f64> {
    waves::max_encounter_frequency(u, chi).filter(|w| w.is_finite())
}

/// All wave frequencies with |w_e| = |omega_e|, ascending.
#[pyfunction]
fn wave_frequencies<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega_e)] omega_e: f64,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    to_py1(py, waves::wave_frequencies(omega_e, u, chi).py()?)
}

/// Encounter spectrum mapped pairwise from a wave-frequency grid, eq (2.22) (a frozen result).
///
/// Attributes
/// ----------
/// omega : numpy.ndarray, shape (n,)
///     Wave frequencies, rad/s.
/// omega_e : numpy.ndarray, shape (n,)
///     Signed encounter frequencies, rad/s.
/// density : numpy.ndarray, shape (n,)
///     S(omega) / |1 - 2 omega U cos(chi) / g|, m^2 s; NaN at the points flagged ``singular``
///     (eq 2.22 is unbounded there).
/// singular : numpy.ndarray of bool, shape (n,)
///     Points whose |Jacobian| is below the floor (density unusable there).
/// singular_frequency : float or None
///     w* = g / (2 U cos chi), rad/s, or None when U cos chi <= 0.
#[pyclass(name = "EncounterSpectrum", module = "marine._core.waves", frozen, get_all)]
struct PyEncounterSpectrum {
    omega: Py<PyArray1<f64>>,
    omega_e: Py<PyArray1<f64>>,
    density: Py<PyArray1<f64>>,
    singular: Py<PyArray1<bool>>,
    singular_frequency: Option<f64>,
}

#[pymethods]
impl PyEncounterSpectrum {
    fn __repr__(&self, py: Python<'_>) -> String {
        let ws = self.singular_frequency.map_or("None".to_owned(), |w| format!("{w:?}"));
        format!("EncounterSpectrum(n={}, singular_frequency={ws})", self.omega.bind(py).len())
    }
}

/// Pairwise encounter spectrum of the density ``s_omega`` (m^2 s) on the wave frequencies
/// ``omega`` (rad/s); ``jacobian_floor`` None is the core's ``encounter::JACOBIAN_FLOOR`` (1e-6).
#[pyfunction]
#[pyo3(signature = (omega, s_omega, u, chi, jacobian_floor = None))]
fn encounter_spectrum<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::s_omega)] s_omega: Floats,
    #[pyo3(from_py_with = arg::u)] u: f64,
    #[pyo3(from_py_with = arg::chi)] chi: f64,
    #[pyo3(from_py_with = arg::jacobian_floor)] jacobian_floor: Option<f64>,
) -> PyResult<PyEncounterSpectrum> {
    let w = vec_finite("omega", &omega)?;
    let floor = jacobian_floor.unwrap_or(waves::encounter::JACOBIAN_FLOOR);
    let e = waves::encounter_spectrum(&w, &s_omega, u, chi, floor).py()?;
    Ok(PyEncounterSpectrum {
        omega: to_py1(py, e.omega)?.unbind(),
        omega_e: to_py1(py, e.omega_e)?.unbind(),
        density: to_py1_nan(py, e.density).unbind(),
        singular: e.singular.into_pyarray(py).unbind(),
        singular_frequency: e.singular_frequency.filter(|w| w.is_finite()),
    })
}

/// A row of Table 2.2 (WMO sea-state codes) (a frozen result; ``marine.waves.SeaState``).
///
/// Attributes
/// ----------
/// code : int
///     WMO sea-state code, 0..9.
/// description : str
///     Its name ("Calm (glassy)" ... "Phenomenal").
/// hs_min : float
///     Lower bound of the significant wave height, m (inclusive).
/// hs_max : float
///     Upper bound, m (exclusive; inf for code 9).
#[pyclass(name = "WmoSeaState", module = "marine._core.waves", frozen, eq, get_all)]
#[derive(PartialEq)]
struct PyWmoSeaState {
    code: u8,
    description: &'static str,
    hs_min: f64,
    hs_max: f64,
}

impl From<&waves::SeaStateCode> for PyWmoSeaState {
    fn from(c: &waves::SeaStateCode) -> Self {
        Self { code: c.code, description: c.description, hs_min: c.hs_min, hs_max: c.hs_max }
    }
}

#[pymethods]
impl PyWmoSeaState {
    fn __repr__(&self) -> String {
        format!(
            "SeaState(code={}, description='{}', hs_min={:?}, hs_max={:?})",
            self.code, self.description, self.hs_min, self.hs_max
        )
    }
}

/// WMO sea-state code of hs (m), Table 2.2, lower-inclusive intervals.
#[pyfunction]
fn sea_state_code(#[pyo3(from_py_with = arg::hs)] hs: f64) -> PyResult<PyWmoSeaState> {
    Ok(PyWmoSeaState::from(&waves::sea_state_code(hs).py()?))
}

/// Table 2.2 rows, codes 0..9.
#[pyfunction]
fn wmo_sea_states() -> Vec<PyWmoSeaState> {
    waves::WMO_SEA_STATES.iter().map(PyWmoSeaState::from).collect()
}

// ------------------------------------------------------------------------------- synthesis

/// A seeded realisation of an irregular sea (sum of sinusoids, eqs 2.10-2.15).
///
/// Constructor arguments
/// ---------------------
/// spectrum : Spectrum
///     The wave spectrum S(omega), m^2 s.
/// n_components : int
///     Number of frequencies N (times ``n_directions`` components in all).
/// omega_min, omega_max : float
///     Frequency band, rad/s.
/// discretisation : {"uniform", "random_in_band", "equal_energy"}
///     How the band is split (uniform repeats after 2 pi / d omega).
/// beta : float
///     Mean propagation direction (towards), rad.
/// spreading_s : float, optional
///     cos-2s directional spreading exponent; None = long-crested.
/// n_directions : int
///     Directions of the spreading.
/// seed : int
///     Seed of every random draw (0 .. 2^64 - 1): same seed, bit-identical field.
///
/// Examples
/// --------
/// >>> from marine import waves
/// >>> f = waves.WaveField(waves.spectrum("jonswap", 2.0, tp=8.0), n_components=100, seed=1)
/// >>> len(f)
/// 100
#[pyclass(frozen, name = "WaveField", module = "marine._core.waves")]
pub struct PyWaveField {
    pub inner: WaveField,
}

crate::convert::series_record! {
    /// The sea at points ``(x_j, y_j, t_j)`` (a frozen result of ``WaveField.sample``).
    ///
    /// Attributes
    /// ----------
    /// elevation : numpy.ndarray, shape (n,)
    ///     Surface elevation, m.
    /// slope_x, slope_y : numpy.ndarray, shape (n,)
    ///     Slopes d eta / dx, d eta / dy (NED north, east), rad; empty when sampled with
    ///     ``with_slope=False``.
    PyWaveSample = "WaveSample" in "marine._core.waves", rows elevation {
        elevation: Py<PyArray1<f64>>,
        slope_x: Py<PyArray1<f64>>,
        slope_y: Py<PyArray1<f64>>,
    }
}

pymethods_with_getters! {
impl PyWaveField {
    arrays {
        /// Component frequencies, rad/s.
        omega,
        /// Component amplitudes, m.
        amplitude,
        /// Wave numbers, rad/m.
        wave_number,
        /// Propagation directions, rad.
        direction,
        /// Phases, rad.
        phase,
    }
    /// Synthesise `spectrum`; discretisation in {"uniform", "random_in_band", "equal_energy"}. None
    /// is the core's `SynthesisOptions::default()` (200 random-in-band components on [0.1, 3.0]
    /// rad/s, beta 0, long-crested, seed 0); `n_directions` None is 1.
    #[new]
    #[pyo3(signature = (spectrum, n_components = None, omega_min = None, omega_max = None,
        discretisation = None, beta = None, spreading_s = None, n_directions = None, seed = None))]
    fn new(
        py: Python<'_>,
        spectrum: &PySpectrum,
        #[pyo3(from_py_with = arg::n_components)] n_components: Option<usize>,
        #[pyo3(from_py_with = arg::omega_min)] omega_min: Option<f64>,
        #[pyo3(from_py_with = arg::omega_max)] omega_max: Option<f64>,
        discretisation: Option<&str>,
        #[pyo3(from_py_with = arg::beta)] beta: Option<f64>,
        #[pyo3(from_py_with = arg::spreading_s)] spreading_s: Option<f64>,
        #[pyo3(from_py_with = arg::n_directions)] n_directions: Option<usize>,
        #[pyo3(from_py_with = arg::seed)] seed: Option<u64>,
    ) -> PyResult<Self> {
        let d = SynthesisOptions::default();
        let discretisation = discretisation.map_or(Ok(d.discretisation), Discretisation::parse).py()?;
        let spreading = Spreading::optional(spreading_s, n_directions).py()?;
        let o = or_default!(SynthesisOptions from d {
            n_components, omega_min, omega_max, beta, seed; discretisation, spreading
        });
        let spec = spectrum.inner.clone();
        let inner = py.detach(move || WaveField::new(&spec, &o)).py()?;
        Ok(Self { inner })
    }

    /// A field from explicit components (rad/s, m, rad, rad).
    #[staticmethod]
    fn from_components(
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::amplitude)] amplitude: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::beta)] beta: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::phase)] phase: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Self> {
        let inner = WaveField::from_components(
            &vec_finite("omega", &omega)?,
            &vec_finite("amplitude", &amplitude)?,
            &vec_finite("beta", &beta)?,
            &vec_finite("phase", &phase)?,
        )
        .py()?;
        Ok(Self { inner })
    }

    /// sum zeta_i^2/2, m^2.
    fn variance(&self) -> f64 {
        self.inner.variance()
    }
    /// Autocorrelation of this field's elevation at a fixed point, ``sum_i zeta_i^2/2 cos(omega_i lag)``.
    ///
    /// The ensemble autocorrelation over the random phases (and the time average of one long
    /// record when the frequencies are distinct): the discrete form of
    /// ``Spectrum.autocorrelation`` (eq 2.6). A uniform grid repeats it after
    /// ``repetition_period()``.
    ///
    /// Parameters
    /// ----------
    /// lag : array_like of float
    ///     Time lags, s (finite).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     ``R`` at each lag, m^2; ``R(0)`` is ``variance()``.
    fn autocorrelation(&self, py: Python<'_>, #[pyo3(from_py_with = arg::lag)] lag: Floats) -> PyResult<Out1> {
        let f = &self.inner;
        let work = lag.len() as f64 * f.len() as f64;
        crate::parallel::detach_work(py, work, || f.autocorrelation(&lag))?
            .py()
            .map(Out1)
    }
    /// 2 pi/dw for a uniform grid, else None.
    fn repetition_period(&self) -> Option<f64> {
        self.inner.repetition_period()
    }
    /// ConfigError if `duration` exceeds the repetition period.
    fn check_duration(&self, #[pyo3(from_py_with = arg::duration)] duration: f64) -> PyResult<()> {
        self.inner.check_duration(duration).py()
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Elevation and slopes (d/dx, d/dy) at points (x_j, y_j, t_j); `with_slope` None is True.
    #[pyo3(signature = (x, y, t, with_slope = None))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::x)] x: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::y)] y: PyReadonlyArray1<'py, f64>,
        #[pyo3(from_py_with = arg::t)] t: PyReadonlyArray1<'py, f64>,
        with_slope: Option<bool>,
    ) -> PyResult<PyWaveSample> {
        let with_slope = with_slope.unwrap_or(true);
        let (x, y, t) = (vec_finite("x", &x)?, vec_finite("y", &y)?, vec_finite("t", &t)?);
        let f = &self.inner;
        let work = x.len() as f64 * f.len() as f64;
        let s = crate::parallel::detach_work(py, work, || f.sample(&x, &y, &t, with_slope))?.py()?;
        Ok(PyWaveSample {
            elevation: to_py1(py, s.elevation)?.unbind(),
            slope_x: to_py1(py, s.slope_x)?.unbind(),
            slope_y: to_py1(py, s.slope_y)?.unbind(),
        })
    }

    /// Time series at ``t0 + m dt``, ``m < n``, at a point moving with constant velocity.
    ///
    /// Parameters
    /// ----------
    /// dt : float
    ///     Sample interval, s (> 0).
    /// n : int
    ///     Number of samples.
    /// x0, y0 : float or None
    ///     Start of the point, m (NED north, east); None is 0.
    /// vx, vy : float or None
    ///     Velocity of the point, m/s (NED); None is 0.
    /// t0 : float or None
    ///     Time of the first sample, s; None is 0.
    /// with_slope : bool or None
    ///     Also the slopes d eta / dx, d eta / dy (rad); otherwise (and for None) they are ``None``.
    /// recurrence : bool or None
    ///     Rotation recurrence (fast; also for None) instead of direct sin/cos per sample.
    ///
    /// Returns
    /// -------
    /// WaveSeries
    ///     ``t`` (s), ``elevation`` (m), ``slope_x`` / ``slope_y`` (rad or None), ``to_pandas()``,
    ///     ``plot()``.
    ///
    /// Examples
    /// --------
    /// >>> from marine import waves
    /// >>> s = waves.wave_field(waves.spectrum("jonswap", 2.0, tp=8.0), seed=1).time_series(0.5, 4)
    /// >>> len(s), s.slope_x is None
    /// (4, True)
    #[pyo3(signature = (dt, n, x0 = None, y0 = None, vx = None, vy = None, t0 = None, with_slope = None, recurrence = None))]
    fn time_series(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::dt)] dt: f64,
        #[pyo3(from_py_with = arg::n)] n: usize,
        #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
        #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
        #[pyo3(from_py_with = arg::vx)] vx: Option<f64>,
        #[pyo3(from_py_with = arg::vy)] vy: Option<f64>,
        #[pyo3(from_py_with = arg::t0)] t0: Option<f64>,
        with_slope: Option<bool>,
        recurrence: Option<bool>,
    ) -> PyResult<PyWaveSeries> {
        let ((x0, y0), (vx, vy), t0) = track(x0, y0, vx, vy, t0);
        let (with_slope, recurrence) = (with_slope.unwrap_or(false), recurrence.unwrap_or(true));
        let f = &self.inner;
        let work = n as f64 * f.len() as f64;
        let s = crate::parallel::detach_work(py, work, || {
            f.time_series((x0, y0), (vx, vy), t0, dt, n, with_slope, recurrence)
        })?
        .py()?;
        crate::convert::finite_result(s.elevation.iter().chain(&s.slope_x).chain(&s.slope_y).copied())?;
        let (slope_x, slope_y) = if with_slope { (Some(s.slope_x), Some(s.slope_y)) } else { (None, None) };
        Ok(PyWaveSeries { t0, dt, elevation: s.elevation, slope_x, slope_y })
    }
}
}

/// Wave elevation (and, if asked for, slopes) sampled at ``t0 + m dt`` at one moving point.
///
/// Attributes
/// ----------
/// t : numpy.ndarray
///     Sample times, s.
/// elevation : numpy.ndarray
///     Surface elevation, m (positive up).
/// slope_x, slope_y : numpy.ndarray or None
///     Surface slopes d eta / dx (north), d eta / dy (east), rad; ``None`` unless
///     ``with_slope=True``.
/// dt, t0 : float
///     Sample interval and first time, s.
///
/// ``to_pandas()`` gives one row per sample; ``plot()`` draws the elevation against time.
///
/// Examples
/// --------
/// >>> from marine import waves
/// >>> rec = waves.wave_field(waves.spectrum("mpm", 2.0, t1=7.0), seed=2).time_series(0.5, 8, t0=1.0)
/// >>> rec.t.tolist()[:3], rec.slope_x is None
/// ([1.0, 1.5, 2.0], True)
#[pyclass(frozen, name = "WaveSeries", module = "marine._core.waves")]
pub struct PyWaveSeries {
    t0: f64,
    dt: f64,
    elevation: Vec<f64>,
    slope_x: Option<Vec<f64>>,
    slope_y: Option<Vec<f64>>,
}

impl PyWaveSeries {
    fn times(&self) -> Vec<f64> {
        (0..self.elevation.len()).map(|m| self.t0 + m as f64 * self.dt).collect()
    }

    fn hs_estimate(&self) -> f64 {
        let n = self.elevation.len().max(1) as f64;
        let mean = self.elevation.iter().sum::<f64>() / n;
        4.0 * (self.elevation.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / n).sqrt()
    }
}

#[pymethods]
impl PyWaveSeries {
    /// Sample times t0 + m dt, s.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.times())
    }

    /// Surface elevation, m.
    #[getter]
    fn elevation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1_raw(py, self.elevation.clone())
    }

    /// Slope d eta / dx (north), rad; None unless requested.
    #[getter]
    fn slope_x<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.slope_x.clone().map(|v| to_py1_raw(py, v))
    }

    /// Slope d eta / dy (east), rad; None unless requested.
    #[getter]
    fn slope_y<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.slope_y.clone().map(|v| to_py1_raw(py, v))
    }

    /// Sample interval, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of the first sample, s.
    #[getter]
    fn t0(&self) -> f64 {
        self.t0
    }

    fn __len__(&self) -> usize {
        self.elevation.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "WaveSeries(n={}, dt={} s, t0={} s, 4*std(elevation)={:.4} m, slopes={})",
            self.elevation.len(),
            self.dt,
            self.t0,
            self.hs_estimate(),
            self.slope_x.is_some()
        )
    }

    /// Few numbers describing the series: n, dt (s), 4 std(elevation) (m).
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("n", self.elevation.len())?;
        d.set_item("dt", self.dt)?;
        d.set_item("hs_estimate", self.hs_estimate())?;
        Ok(d)
    }

    /// One row per sample: ``t`` (s), ``elevation`` (m) and, if present, ``slope_x``, ``slope_y`` (rad).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("t", self.t(py))?;
        d.set_item("elevation", self.elevation(py))?;
        if let (Some(x), Some(y)) = (self.slope_x(py), self.slope_y(py)) {
            d.set_item("slope_x", x)?;
            d.set_item("slope_y", y)?;
        }
        py.import("pandas")?.getattr("DataFrame")?.call1((d,))
    }

    /// Elevation (and slopes) against time on ``ax`` (default: a new figure); returns the axes.
    #[pyo3(signature = (ax = None))]
    fn plot<'py>(&self, py: Python<'py>, ax: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let kw = pyo3::types::PyDict::new(py);
        kw.set_item("ax", ax)?;
        py.import("marine.results")?.getattr("plot_frame")?.call((self.to_pandas(py)?,), Some(&kw))
    }

    fn _repr_html_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("marine.results")?.getattr("frame_html")?.call1((
            "WaveSeries",
            self.summary(py)?,
            self.to_pandas(py)?,
        ))
    }
}

// ------------------------------------------------------------------------------- RAO

fn flat3(name: &str, a: &PyReadonlyArray3<'_, f64>, shape: Option<[usize; 3]>) -> PyResult<(Vec<f64>, [usize; 3])> {
    let s = a.shape();
    let got = [s[0], s[1], s[2]];
    if let Some(want) = shape
        && got != want
    {
        return Err(config_err(name, format!("shape {got:?}"), &format!("shape {want:?} (n_omega, n_heading, n_dof)")));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(config_err(&format!("{name}[flat {i}]"), v[i], "a finite number"));
    }
    Ok((v, got))
}

/// The grid `rao.omega`, `rao.heading` and a table `name` of shape (n_omega, n_heading, n_dof) on
/// it, checked and flattened: (omega, heading, table, shape).
type RaoGrid = (Vec<f64>, Vec<f64>, Vec<f64>, [usize; 3]);
fn rao_grid(
    omega: &PyReadonlyArray1<'_, f64>,
    heading: &PyReadonlyArray1<'_, f64>,
    name: &str,
    table: &PyReadonlyArray3<'_, f64>,
) -> PyResult<RaoGrid> {
    let w = vec_finite("rao.omega", omega)?;
    let h = vec_finite("rao.heading", heading)?;
    let (v, shape) = flat3(name, table, None)?;
    if shape[0] != w.len() || shape[1] != h.len() {
        let want = format!("shape ({}, {}, n_dof) (n_omega, n_heading, n_dof)", w.len(), h.len());
        return Err(config_err(name, format!("shape {shape:?}"), &want));
    }
    Ok((w, h, v, shape))
}

/// RAO (or drift-coefficient) table over frequency x heading x DOF.
#[pyclass(frozen, name = "RaoTable", module = "marine._core.waves")]
pub struct PyRaoTable {
    pub inner: RaoTable,
}

pymethods_with_getters! {
impl PyRaoTable {
    calls {
        /// Number of DOF.
        n_dof: usize,
    }
    /// Complex RAO: amplitude and phase arrays of shape (n_omega, n_heading, n_dof);
    /// ``interpolation`` "amplitude_phase" or "real_imaginary"; None is the core's
    /// ``RaoInterpolation::default()`` (amplitude and phase).
    #[new]
    #[pyo3(signature = (omega, heading, amplitude, phase, interpolation = None))]
    fn new(
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::heading)] heading: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::amplitude)] amplitude: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::phase)] phase: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::interpolation)] interpolation: Option<String>,
    ) -> PyResult<Self> {
        let mode = match interpolation {
            None => RaoInterpolation::default(),
            Some(i) => RaoInterpolation::parse("rao.interpolation", &i).py()?,
        };
        let (w, h, a, shape) = rao_grid(&omega, &heading, "rao.amplitude", &amplitude)?;
        let (p, _) = flat3("rao.phase", &phase, Some(shape))?;
        Ok(Self { inner: RaoTable::new(&w, &h, shape[2], &a, &p).py()?.with_interpolation(mode) })
    }

    /// Signed drift coefficients of shape (n_omega, n_heading, n_dof).
    #[staticmethod]
    fn drift(
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::heading)] heading: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::coefficient)] coefficient: PyReadonlyArray3<'_, f64>,
    ) -> PyResult<Self> {
        let (w, h, c, shape) = rao_grid(&omega, &heading, "rao.coefficient", &coefficient)?;
        Ok(Self { inner: RaoTable::drift(&w, &h, shape[2], &c).py()? })
    }

    /// Interpolation convention: "amplitude_phase" or "real_imaginary".
    #[getter]
    fn interpolation(&self) -> &'static str {
        self.inner.interpolation().name()
    }

    /// Interpolated (amplitude, phase) per DOF, or None outside the frequency range.
    fn interpolate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::omega)] omega: f64,
        #[pyo3(from_py_with = arg::chi)] chi: f64,
    ) -> PyResult<Option<PyRaoValue>> {
        self.inner
            .interpolate(omega, chi)
            .map(|(a, p)| Ok(PyRaoValue { amplitude: to_py1(py, a)?.unbind(), phase: to_py1(py, p)?.unbind() }))
            .transpose()
    }
}
}

/// The point's start (m), velocity (m/s) and first time (s) of a series; None is 0 (the origin,
/// at rest, t = 0).
fn track(
    x0: Option<f64>,
    y0: Option<f64>,
    vx: Option<f64>,
    vy: Option<f64>,
    t0: Option<f64>,
) -> ((f64, f64), (f64, f64), f64) {
    let z = |v: Option<f64>| v.unwrap_or(0.0);
    ((z(x0), z(y0)), (z(vx), z(vy)), z(t0))
}

/// First-order loads / motions (eq 2.16 first term): array (n, n_dof).
#[pyfunction]
#[pyo3(signature = (table, field, psi, scale, dt, n, x0 = None, y0 = None, vx = None, vy = None, t0 = None,
    outside = None, recurrence = None))]
fn first_order_series<'py>(
    py: Python<'py>,
    table: &PyRaoTable,
    field: &PyWaveField,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::scale)] scale: f64,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
    #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
    #[pyo3(from_py_with = arg::vx)] vx: Option<f64>,
    #[pyo3(from_py_with = arg::vy)] vy: Option<f64>,
    #[pyo3(from_py_with = arg::t0)] t0: Option<f64>,
    outside: Option<&str>,
    recurrence: Option<bool>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let ((x0, y0), (vx, vy), t0) = track(x0, y0, vx, vy, t0);
    let recurrence = recurrence.unwrap_or(true);
    let o = Outside::parse(outside).py()?;
    let (r, f) = (&table.inner, &field.inner);
    let out = crate::parallel::detach_work(py, n as f64 * r.n_dof() as f64 * f.len() as f64, || {
        waves::first_order_series(r, f, psi, scale, (x0, y0), (vx, vy), t0, dt, n, o, recurrence)
    })?
    .py()?;
    rows_to_py2(py, n, r.n_dof(), out)
}

/// Wave-frequency velocities (order 1) or accelerations (order 2) from motion RAOs (order 0:
/// positions, exact sin/cos per sample): array (n, n_dof).
#[pyfunction]
#[pyo3(signature = (table, field, psi, scale, dt, n, order, x0 = None, y0 = None, vx = None, vy = None, t0 = None,
    outside = None))]
fn first_order_derivative_series<'py>(
    py: Python<'py>,
    table: &PyRaoTable,
    field: &PyWaveField,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::scale)] scale: f64,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::order)] order: u32,
    #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
    #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
    #[pyo3(from_py_with = arg::vx)] vx: Option<f64>,
    #[pyo3(from_py_with = arg::vy)] vy: Option<f64>,
    #[pyo3(from_py_with = arg::t0)] t0: Option<f64>,
    #[pyo3(from_py_with = arg::outside)] outside: Option<String>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let ((x0, y0), (vx, vy), t0) = track(x0, y0, vx, vy, t0);
    let o = Outside::parse(outside.as_deref()).py()?;
    let (r, f) = (&table.inner, &field.inner);
    let out = crate::parallel::detach_work(py, n as f64 * r.n_dof() as f64 * f.len() as f64, || {
        waves::first_order_derivative_series(r, f, psi, scale, (x0, y0), (vx, vy), t0, dt, n, o, order)
    })?
    .py()?;
    rows_to_py2(py, n, r.n_dof(), out)
}

/// Mean drift per DOF: scale * sum D(w_k, chi_k) A_k^2.
#[pyfunction]
#[pyo3(signature = (table, field, psi, scale, outside = None))]
fn mean_drift<'py>(
    py: Python<'py>,
    table: &PyRaoTable,
    field: &PyWaveField,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::scale)] scale: f64,
    outside: Option<&str>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let o = Outside::parse(outside).py()?;
    to_py1(py, waves::mean_drift(&table.inner, &field.inner, psi, scale, o).py()?)
}

/// Slowly-varying drift (Newman's approximation): array (n, n_dof).
#[pyfunction]
#[pyo3(signature = (table, field, psi, scale, dt, n, x0 = None, y0 = None, vx = None, vy = None, t0 = None,
    outside = None))]
fn slowly_varying_drift_series<'py>(
    py: Python<'py>,
    table: &PyRaoTable,
    field: &PyWaveField,
    #[pyo3(from_py_with = arg::psi)] psi: f64,
    #[pyo3(from_py_with = arg::scale)] scale: f64,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::n)] n: usize,
    #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
    #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
    #[pyo3(from_py_with = arg::vx)] vx: Option<f64>,
    #[pyo3(from_py_with = arg::vy)] vy: Option<f64>,
    #[pyo3(from_py_with = arg::t0)] t0: Option<f64>,
    outside: Option<&str>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let ((x0, y0), (vx, vy), t0) = track(x0, y0, vx, vy, t0);
    let o = Outside::parse(outside).py()?;
    let (r, f) = (&table.inner, &field.inner);
    let out = crate::parallel::detach_work(py, n as f64 * r.n_dof() as f64 * f.len() as f64, || {
        waves::slowly_varying_drift_series(r, f, psi, scale, (x0, y0), (vx, vy), t0, dt, n, o)
    })?
    .py()?;
    rows_to_py2(py, n, r.n_dof(), out)
}

// ---- sea-state relations (marine_core::waves::seastate) ------------------------------------

/// Significant wave height (m) of the fully developed sea for wind speed at 19.5 m (m/s).
#[pyfunction]
fn hs_fully_developed(#[pyo3(from_py_with = arg::u19_5)] u19_5: f64) -> PyResult<f64> {
    finite_f64(waves::seastate::hs_fully_developed(u19_5).py()?)
}

/// Wind speed at 19.5 m (m/s) of the fully developed sea with significant height hs (m).
#[pyfunction]
fn wind_speed_fully_developed(#[pyo3(from_py_with = arg::hs)] hs: f64) -> PyResult<f64> {
    finite_f64(waves::seastate::wind_speed_fully_developed(hs).py()?)
}

/// Peak frequency (rad/s) of the fully developed sea.
#[pyfunction]
fn peak_frequency_fully_developed(#[pyo3(from_py_with = arg::u19_5)] u19_5: f64) -> PyResult<f64> {
    finite_f64(waves::seastate::peak_frequency_fully_developed(u19_5).py()?)
}

/// A fetch-limited JONSWAP sea, Hasselmann et al. (1973) (a frozen result of ``jonswap_fetch``).
///
/// Attributes
/// ----------
/// alpha : float
///     Phillips constant, ``0.076 (U10^2 / (F g))^0.22``, dimensionless.
/// wp : float
///     Peak frequency, ``22 (g^2 / (U10 F))^(1/3)``, rad/s.
/// hs : float
///     Significant wave height 4 sqrt(m0), m.
/// s_omega : numpy.ndarray or None
///     The spectrum S(omega) at the given frequencies, m^2 s (None when none were given).
#[pyclass(name = "FetchSea", module = "marine._core.waves", frozen, get_all)]
struct PyFetchSea {
    alpha: f64,
    wp: f64,
    hs: f64,
    s_omega: Option<Py<PyArray1<f64>>>,
}

#[pymethods]
impl PyFetchSea {
    fn __repr__(&self) -> String {
        format!("FetchSea(alpha={:?}, wp={:?}, hs={:?})", self.alpha, self.wp, self.hs)
    }
}

/// Fetch-limited JONSWAP for wind speed u10 (m/s at 10 m) and fetch (m), its density at omega
/// (rad/s) if given.
#[pyfunction]
#[pyo3(signature = (u10, fetch, omega = None))]
fn jonswap_fetch<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::u10)] u10: f64,
    #[pyo3(from_py_with = arg::fetch)] fetch: f64,
    #[pyo3(from_py_with = arg::omega)] omega: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<PyFetchSea> {
    let sea = waves::seastate::jonswap_fetch(u10, fetch).py()?;
    let (alpha, wp, hs) = (finite_f64(sea.alpha)?, finite_f64(sea.wp)?, finite_f64(sea.hs)?);
    let s_omega = match omega {
        Some(w) => Some(to_py1(py, sea.spectrum.densities(&vec_finite("omega", &w)?))?.unbind()),
        None => None,
    };
    Ok(PyFetchSea { alpha, wp, hs, s_omega })
}

crate::convert::register! {
    PySpectrum, PyWaveField, PyWaveSeries, PyRaoTable, PyEncounterSpectrum, PyWmoSeaState, PyWaveSample, PyFetchSea,
    PyMpmCoefficients, PyRaoValue, PyTorsethaugenPart, fn first_order_series, fn first_order_derivative_series,
    fn mean_drift, fn slowly_varying_drift_series, fn encounter_frequency, fn encounter_jacobian,
    fn singular_frequency, fn max_encounter_frequency, fn wave_frequencies, fn encounter_spectrum, fn sea_state_code,
    fn wmo_sea_states, fn hs_fully_developed, fn wind_speed_fully_developed, fn peak_frequency_fully_developed,
    fn jonswap_fetch
}
