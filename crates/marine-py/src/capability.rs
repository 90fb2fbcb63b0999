//! Bindings of `marine_core::capability` (static DP capability, consequence check, time-domain
//! capability).

use marine_core::capability::timedomain::Feedback;
use marine_core::capability::timedomain::{Footprint, Gust, SeedStatistic, TdConfig, TdEnvironmentSpec, TimeDomain};
use marine_core::capability::{
    Capability, EnvRelation, EnvironmentModel, LoadTable, static_thrusters, thruster_by_kind,
};
use marine_core::vessel::Vessel3;
use marine_core::waves::RaoTable;
use marine_core::wind::WindModel;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{arg, rows_to_py2};
use crate::errors::{IntoPyResult, config_err};

type Table = Option<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)>;
type Arr1 = Py<PyArray1<f64>>;
type Arr2 = Py<PyArray2<f64>>;

crate::convert::py_record! {
    /// Static balance at one direction and level (a frozen result of
    /// :meth:`CapabilityProblem.balance`).
    ///
    /// Attributes
    /// ----------
    /// scale : float
    ///     Largest attainable scale s of the load (-; 1 = exactly the load, >= 1: it is held).
    /// thrust : numpy.ndarray, shape (n_active, 2)
    ///     Force (t_x, t_y) of each active thruster in the body plane, N.
    CapabilityBalance = "CapabilityBalance" in "marine._core.capability" { scale: f64, thrust: Arr2 }
}

crate::convert::py_record! {
    /// Static capability polar (a frozen result of :meth:`CapabilityProblem.polar`).
    ///
    /// Attributes
    /// ----------
    /// level : numpy.ndarray, shape (n_dir,)
    ///     Limiting environment level per direction (capped at the top of the relation).
    /// limited : list of bool
    ///     Per direction, the level is limited by the thrusters (False: the top is held).
    /// utilisation : numpy.ndarray, shape (n_dir, n_thrusters)
    ///     Thrust over its maximum, ``|t_i| / f_max`` (-), of each thruster at the limit.
    CapabilityPolar = "CapabilityPolar" in "marine._core.capability" { level: Arr1, limited: Vec<bool>, utilisation: Arr2 }
}

crate::convert::py_record! {
    /// Consequence margins along a load history (a frozen result of
    /// :meth:`CapabilityProblem.consequence_series`).
    ///
    /// Attributes
    /// ----------
    /// margin : numpy.ndarray, shape (n,)
    ///     Smallest balance scale over the failure groups per sample (-; < 1: not held).
    /// worst_group : list of int
    ///     Index (into the groups) of the group giving that minimum, per sample.
    ConsequenceSeries = "ConsequenceSeries" in "marine._core.capability" { margin: Arr1, worst_group: Vec<usize> }
}

/// Static DP capability problem: thrusters + environmental load model.
#[pyclass(frozen, module = "marine._core.capability")]
pub struct CapabilityProblem {
    inner: Capability,
}

fn table(field: &str, t: Table) -> PyResult<Option<LoadTable>> {
    t.map(|(a, x, y, n)| LoadTable::new(field, a, x, y, n)).transpose().py()
}

#[pymethods]
impl CapabilityProblem {
    #[new]
    #[pyo3(signature = (names, kinds, x, y, f_min, f_max, alpha, forbidden, reduced, relation, wind=None, drift=None, current=None, current_offset=None, dynamic_allowance=None, current_vessel=None, drift_levels=None))]
    fn new(
        names: Vec<String>,
        kinds: Vec<String>,
        #[pyo3(from_py_with = arg::x)] x: Vec<f64>,
        #[pyo3(from_py_with = arg::y)] y: Vec<f64>,
        #[pyo3(from_py_with = arg::f_min)] f_min: Vec<f64>,
        #[pyo3(from_py_with = arg::f_max)] f_max: Vec<f64>,
        #[pyo3(from_py_with = arg::alpha)] alpha: Vec<f64>,
        #[pyo3(from_py_with = arg::forbidden)] forbidden: Vec<Vec<(f64, f64)>>,
        #[pyo3(from_py_with = arg::reduced)] reduced: Vec<Vec<(f64, f64, f64)>>,
        relation: (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>),
        wind: Table,
        drift: Table,
        current: Table,
        #[pyo3(from_py_with = arg::current_offset)] current_offset: Option<f64>,
        #[pyo3(from_py_with = arg::dynamic_allowance)] dynamic_allowance: Option<f64>,
        current_vessel: Option<String>,
        drift_levels: Option<Vec<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)>>,
    ) -> PyResult<Self> {
        let th = static_thrusters(&names, &kinds, &x, &y, &f_min, &f_max, &alpha, &forbidden, &reduced).py()?;
        let env = EnvironmentModel {
            wind: table("wind", wind)?,
            drift: table("drift", drift)?,
            drift_levels: drift_levels
                .map(|ts| {
                    ts.into_iter()
                        .enumerate()
                        .map(|(k, (a, x, y, n))| LoadTable::new(&format!("drift_levels[{k}]"), a, x, y, n).py())
                        .collect::<PyResult<Vec<_>>>()
                })
                .transpose()?,
            current: table("current", current)?,
            current_hull: current_vessel.map(|n| Vessel3::by_name(&n)).transpose().py()?,
            current_offset: current_offset.unwrap_or(0.0),
            relation: EnvRelation::new(relation.0, relation.1, relation.2, relation.3).py()?,
            dynamic_allowance: dynamic_allowance.unwrap_or(0.0),
        };
        Ok(Self { inner: Capability::new(&th, env).py()? })
    }

    /// Environmental load (X, Y, N) at relative direction beta (rad, from) and level.
    fn tau_env<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::beta)] beta: f64,
        #[pyo3(from_py_with = arg::level)] level: f64,
    ) -> Bound<'py, PyArray1<f64>> {
        let t = self.inner.environment().tau(beta, level);
        PyArray1::from_vec(py, vec![t[0], t[1], t[2]])
    }

    /// Largest attainable scale of the load at (beta, level) with `failed` thrusters removed and
    /// the thrust vectors: a :class:`CapabilityBalance`; `failed` None: none.
    #[pyo3(signature = (beta, level, failed=None))]
    fn balance<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::beta)] beta: f64,
        #[pyo3(from_py_with = arg::level)] level: f64,
        #[pyo3(from_py_with = arg::failed)] failed: Option<Vec<usize>>,
    ) -> PyResult<CapabilityBalance> {
        let failed = failed.unwrap_or_default();
        let b = py.detach(|| self.inner.balance(beta, level, &failed)).py()?;
        let n = b.thrust.len();
        let flat: Vec<f64> = b.thrust.iter().flat_map(|(a, c)| [*a, *c]).collect();
        Ok(CapabilityBalance { scale: b.s, thrust: rows_to_py2(py, n, 2, flat)?.unbind() })
    }

    /// Limiting level per direction: a :class:`CapabilityPolar`, on a pool of `threads` rayon threads (None: 1; results independent of the thread count);
    /// `failed` None: none; `tol` the level tolerance (None: `Capability::POLAR_TOL`, 1e-4).
    #[pyo3(signature = (directions, failed=None, tol=None, threads=None))]
    fn polar<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::directions)] directions: Vec<f64>,
        #[pyo3(from_py_with = arg::failed)] failed: Option<Vec<usize>>,
        #[pyo3(from_py_with = arg::tol)] tol: Option<f64>,
        #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    ) -> PyResult<CapabilityPolar> {
        let (failed, tol) = (failed.unwrap_or_default(), tol.unwrap_or(Capability::POLAR_TOL));
        let pool = pool(threads.unwrap_or(1))?;
        let p =
            crate::parallel::detach_interruptible(py, || pool.install(|| self.inner.polar(&directions, &failed, tol)))?
                .py()?;
        let nt = self.inner.thrusters().len();
        let flat: Vec<f64> = p.utilisation.iter().flatten().copied().collect();
        Ok(CapabilityPolar {
            level: PyArray1::from_vec(py, p.level).unbind(),
            limited: p.limited,
            utilisation: rows_to_py2(py, directions.len(), nt, flat)?.unbind(),
        })
    }

    /// Consequence check: balance scale s after each failure group at (beta, level).
    fn consequence(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::beta)] beta: f64,
        #[pyo3(from_py_with = arg::level)] level: f64,
        #[pyo3(from_py_with = arg::groups)] groups: Vec<Vec<usize>>,
    ) -> PyResult<Vec<f64>> {
        py.detach(|| self.inner.consequence(beta, level, &groups)).py()
    }

    /// Consequence check along a load history `tau` (n, 3) (body frame, N, N, N m): per sample the
    /// smallest balance scale over the failure `groups` and the index of that group: a
    /// :class:`ConsequenceSeries`.
    fn consequence_series<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::tau)] tau: numpy::PyReadonlyArray2<'py, f64>,
        #[pyo3(from_py_with = arg::groups)] groups: Vec<Vec<usize>>,
        #[pyo3(from_py_with = arg::threads)] threads: usize,
    ) -> PyResult<ConsequenceSeries> {
        let a = tau.as_array();
        if a.ncols() != 3 {
            return Err(config_err("tau", format!("{} columns", a.ncols()), "3 columns (X, Y, N)"));
        }
        let rows: Vec<Vector3<f64>> = a.rows().into_iter().map(|r| Vector3::new(r[0], r[1], r[2])).collect();
        let pool = pool(threads)?;
        let c = crate::parallel::detach_interruptible(py, || {
            pool.install(|| self.inner.consequence_series(&rows, &groups))
        })?
        .py()?;
        Ok(ConsequenceSeries { margin: PyArray1::from_vec(py, c.margin).unbind(), worst_group: c.worst_group })
    }

    /// Number of thrusters.
    #[getter]
    fn n_thrusters(&self) -> usize {
        self.inner.thrusters().len()
    }
}

fn pool(threads: usize) -> PyResult<rayon::ThreadPool> {
    marine_core::parallel::pool(threads).py()
}

/// One thruster for the time domain: (name, kind, x, y, alpha, f_min, f_max, time constant, rate).
type TdThruster = (String, String, f64, f64, f64, f64, f64, f64, f64);
crate::convert::py_record! {
    /// One seed's footprint (a frozen result of :meth:`TimeDomainProblem.footprints`).
    ///
    /// Attributes
    /// ----------
    /// max_radius : float
    ///     Largest radius of the low-frequency position from the set-point, m.
    /// radius95 : float
    ///     95 % quantile of that radius, m.
    /// max_heading : float
    ///     Largest heading deviation ``|psi - psi_d|``, rad.
    /// north, east : numpy.ndarray
    ///     Positions over the footprint window, m (empty unless kept).
    PyFootprint = "Footprint" in "marine._core.capability" {
        max_radius: f64, radius95: f64, max_heading: f64, north: Arr1, east: Arr1,
    }
}

fn footprint(py: Python<'_>, f: Footprint) -> PyFootprint {
    PyFootprint {
        max_radius: f.max_radius,
        radius95: f.radius95,
        max_heading: f.max_heading,
        north: PyArray1::from_vec(py, f.north).unbind(),
        east: PyArray1::from_vec(py, f.east).unbind(),
    }
}

crate::convert::py_record! {
    /// Time-domain limit for one direction (a frozen result of :meth:`TimeDomainProblem.limit`).
    ///
    /// Attributes
    /// ----------
    /// level : float
    ///     Largest level found to pass (the bottom of the relation if even that fails).
    /// limited : bool
    ///     The level is limited (False: the top of the relation passes).
    /// radius : float
    ///     Seed statistic of the maximum radius at ``level``, m.
    /// heading : float
    ///     Seed statistic of the maximum heading deviation at ``level``, rad.
    /// evaluations : int
    ///     Number of levels simulated (each with every seed).
    PyTdLimit = "TdLimit" in "marine._core.capability" {
        level: f64, limited: bool, radius: f64, heading: f64, evaluations: usize,
    }
}

crate::convert::py_record! {
    /// Environment intensities at a level (a frozen result of
    /// :meth:`TimeDomainProblem.intensities`).
    ///
    /// Attributes
    /// ----------
    /// wind_speed : float
    ///     Mean wind speed V_w, m/s.
    /// hs : float
    ///     Significant wave height H_s, m.
    /// current_speed : float
    ///     Current speed V_c, m/s.
    /// tp : float
    ///     Peak wave period T_p, s.
    TdIntensities = "TdIntensities" in "marine._core.capability" { wind_speed: f64, hs: f64, current_speed: f64, tp: f64 }
}

/// Time-domain (DNV Level-3 style) capability: closed-loop runs, footprints, binary search.
#[pyclass(frozen, module = "marine._core.capability")]
pub struct TimeDomainProblem {
    inner: TimeDomain,
}

#[pymethods]
impl TimeDomainProblem {
    #[new]
    #[pyo3(signature = (vessel, thrusters, relation, tp, *, wind, rho_a, gust, gust_components, gust_band, drift, drift_scale, wave_components, wave_band, jonswap_gamma, wf_std_per_hs, wf_lambda, current, current_offset, cross_flow, ramp, dt, control_dt, duration, transient, decimate, radius_limit, heading_limit, seeds, quantile, omega_n, zeta, feedback, filter_time_constant))]
    fn new(
        vessel: &Bound<'_, PyAny>,
        thrusters: Vec<TdThruster>,
        relation: (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>),
        #[pyo3(from_py_with = arg::tp)] tp: Vec<f64>,
        wind: Option<(String, Vec<f64>)>,
        #[pyo3(from_py_with = arg::rho_a)] rho_a: f64,
        gust: (String, f64, f64),
        #[pyo3(from_py_with = arg::gust_components)] gust_components: usize,
        gust_band: (f64, f64),
        drift: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
        #[pyo3(from_py_with = arg::drift_scale)] drift_scale: f64,
        #[pyo3(from_py_with = arg::wave_components)] wave_components: usize,
        wave_band: (f64, f64),
        #[pyo3(from_py_with = arg::jonswap_gamma)] jonswap_gamma: f64,
        wf_std_per_hs: (f64, f64, f64),
        #[pyo3(from_py_with = arg::wf_lambda)] wf_lambda: f64,
        current: bool,
        #[pyo3(from_py_with = arg::current_offset)] current_offset: f64,
        cross_flow: Option<(f64, f64, f64)>,
        #[pyo3(from_py_with = arg::ramp)] ramp: f64,
        #[pyo3(from_py_with = arg::dt)] dt: f64,
        #[pyo3(from_py_with = arg::control_dt)] control_dt: f64,
        #[pyo3(from_py_with = arg::duration)] duration: f64,
        #[pyo3(from_py_with = arg::transient)] transient: f64,
        #[pyo3(from_py_with = arg::decimate)] decimate: usize,
        #[pyo3(from_py_with = arg::radius_limit)] radius_limit: f64,
        #[pyo3(from_py_with = arg::heading_limit)] heading_limit: f64,
        #[pyo3(from_py_with = arg::seeds)] seeds: Vec<u64>,
        #[pyo3(from_py_with = arg::quantile)] quantile: Option<f64>,
        omega_n: (f64, f64, f64),
        #[pyo3(from_py_with = arg::zeta)] zeta: f64,
        feedback: String,
        #[pyo3(from_py_with = arg::filter_time_constant)] filter_time_constant: f64,
    ) -> PyResult<Self> {
        // a built-in hull by name, or a Vessel3 (the projection of an imported database)
        let v = match vessel.extract::<String>() {
            Ok(name) => Vessel3::by_name(&name).py()?,
            Err(_) => match vessel.cast::<crate::vessel::PyVessel3>() {
                Ok(v) => v.get().inner.clone(),
                Err(_) => return Err(config_err("vessel", vessel.repr()?, "a built-in hull name or a Vessel3")),
            },
        };
        let specs = (thrusters.iter().enumerate())
            .map(|(i, (name, kind, x, y, alpha, f_min, f_max, tc, rate))| {
                thruster_by_kind(i, name, kind, *x, *y, *alpha, *f_min, *f_max, *tc, *rate)
            })
            .collect::<marine_core::Result<Vec<_>>>()
            .py()?;
        let wind = wind.map(|(k, p)| WindModel::from_params(&k, &p)).transpose().py()?;
        let gust = Gust::parse(&gust.0, gust.1, gust.2).py()?;
        let drift = drift.map(|(w, h, c)| RaoTable::drift(&w, &h, 3, &c)).transpose().py()?;
        let (feedback, ekf) = Feedback::parse(&feedback).py()?;
        let env = TdEnvironmentSpec {
            wind,
            rho_a,
            gust,
            gust_components,
            gust_band,
            drift,
            drift_scale,
            wave_components,
            wave_band,
            jonswap_gamma,
            wf_std_per_hs: Vector3::new(wf_std_per_hs.0, wf_std_per_hs.1, wf_std_per_hs.2),
            wf_lambda,
            current,
            cross_flow: match cross_flow {
                Some((kx, ky, kn)) => {
                    for (name, k) in [("x", kx), ("y", ky), ("n", kn)] {
                        if !k.is_finite() {
                            return Err(config_err(&format!("time_domain.cross_flow.k_{name}"), k, "a finite number"));
                        }
                    }
                    Some(Vector3::new(kx, ky, kn))
                }
                None => None,
            },
            current_offset,
            relation: EnvRelation::new(relation.0, relation.1, relation.2, relation.3).py()?,
            tp,
            ramp,
        };
        let config = TdConfig {
            dt,
            control_dt,
            duration,
            transient,
            decimate,
            radius_limit,
            heading_limit,
            seeds,
            statistic: quantile.map_or(SeedStatistic::Worst, SeedStatistic::Quantile),
            omega_n: Vector3::new(omega_n.0, omega_n.1, omega_n.2),
            zeta,
            feedback,
            filter_time_constant,
            ekf,
        };
        Ok(Self { inner: TimeDomain::new(v, specs, env, config).py()? })
    }

    /// Footprints of every seed at (beta, level): a list of :class:`Footprint` (positions kept
    /// if `keep`, None: False), on `threads` rayon threads (None: 1).
    #[pyo3(signature = (beta, level, keep=None, threads=None))]
    fn footprints<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::beta)] beta: f64,
        #[pyo3(from_py_with = arg::level)] level: f64,
        #[pyo3(from_py_with = arg::keep)] keep: Option<bool>,
        #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    ) -> PyResult<Vec<PyFootprint>> {
        let keep = keep.unwrap_or(false);
        let pool = pool(threads.unwrap_or(1))?;
        let f =
            crate::parallel::detach_interruptible(py, || pool.install(|| self.inner.footprints(beta, level, keep)))?
                .py()?;
        Ok(f.into_iter().map(|x| footprint(py, x)).collect())
    }

    /// Limiting level for one direction: a :class:`TdLimit`.
    fn limit(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg::beta)] beta: f64,
        #[pyo3(from_py_with = arg::tol)] tol: f64,
        #[pyo3(from_py_with = arg::threads)] threads: usize,
    ) -> PyResult<PyTdLimit> {
        let pool = pool(threads)?;
        let l = crate::parallel::detach_interruptible(py, || pool.install(|| self.inner.limit(beta, tol)))?.py()?;
        Ok(PyTdLimit {
            level: l.level,
            limited: l.limited,
            radius: l.radius,
            heading: l.heading,
            evaluations: l.evaluations,
        })
    }

    /// Wind speed, Hs, current speed and Tp at a level: a :class:`TdIntensities`.
    fn intensities(&self, #[pyo3(from_py_with = arg::level)] level: f64) -> TdIntensities {
        let (wind_speed, hs, current_speed, tp) = self.inner.intensities(level);
        TdIntensities { wind_speed, hs, current_speed, tp }
    }
}

crate::convert::register! {
    CapabilityProblem, TimeDomainProblem, CapabilityBalance, CapabilityPolar, ConsequenceSeries, PyFootprint,
    PyTdLimit, TdIntensities
}
