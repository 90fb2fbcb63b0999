//! Bindings of `marine_core::hydro`: the hydrodynamic database, the fluid-memory fit and the
//! 6-DOF Cummins vessel.

use marine_core::error::check;
use marine_core::hydro::cummins::natural_frequency;
use marine_core::hydro::{
    CumminsOptions, CumminsVessel, CumminsWind, FitOptions, FluidMemory, HydroData, HydroInput, Kinematics,
    MassProperties, Tolerances, WaveLoads,
};
use marine_core::waves::Outside;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::convert::{
    Floats, arg, finite_result, pymethods_with_getters, rows_to_py2, smat, svec, to_py1, to_py2, vec_finite,
};
use crate::errors::{IntoPyResult, config_err};
use crate::waves::PyWaveField;

fn flat(name: &str, a: &[f64]) -> PyResult<Vec<f64>> {
    if let Some(i) = a.iter().position(|x| !x.is_finite()) {
        return Err(config_err(&format!("{name}[flat {i}]"), a[i], "a finite number"));
    }
    Ok(a.to_vec())
}

fn arr3(name: &str, a: &PyReadonlyArray3<'_, f64>, last: [usize; 2]) -> PyResult<Vec<f64>> {
    let s = a.shape();
    if s[1] != last[0] || s[2] != last[1] {
        return Err(config_err(name, format!("shape {s:?}"), &format!("shape (n_omega, {}, {})", last[0], last[1])));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    flat(name, &v)
}

fn mat6_vec(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<f64>> {
    let m: Matrix6<f64> = smat(name, a)?;
    Ok(m.transpose().iter().copied().collect())
}

fn out3<'py>(
    py: Python<'py>,
    mats: impl Iterator<Item = Matrix6<f64>>,
    n: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let mut v = Vec::with_capacity(n * 36);
    for m in mats {
        v.extend(m.transpose().iter());
    }
    finite_result(v.iter().copied())?;
    Ok(Array3::from_shape_vec((n, 6, 6), v).expect("n x 6 x 6").into_pyarray(py))
}

/// A validated hydrodynamic database (SI, body axes x fwd / y stbd / z down, DOF order surge..yaw,
/// time factor e^{+i w t}, headings "from" relative to the bow, clockwise). ``None`` arguments:
/// ``rho`` ``RHO_WATER`` (1025 kg/m^3), ``g`` ``G`` (9.81 m/s^2), ``depth`` inf (deep water),
/// ``reference_point`` the origin, ``symmetry_tol`` and ``negative_damping_tol``
/// ``Tolerances::default()`` (5e-2, 1e-6).
#[pyclass(frozen, name = "HydroData", module = "marine._core.hydro")]
pub struct PyHydroData {
    pub inner: HydroData,
}

pymethods_with_getters! {
impl PyHydroData {
    calls { rho: f64, g: f64, depth: f64 }
    #[new]
    #[pyo3(signature = (omega, heading, added_mass, damping, added_mass_inf, hydrostatic, m_rb, excitation_re, excitation_im, drift = None, rho = None, g = None, depth = None, reference_point = None, symmetry_tol = None, negative_damping_tol = None))]
    fn new(
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::heading)] heading: PyReadonlyArray1<'_, f64>,
        #[pyo3(from_py_with = arg::added_mass)] added_mass: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::damping)] damping: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::added_mass_inf)] added_mass_inf: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::hydrostatic)] hydrostatic: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::m_rb)] m_rb: PyReadonlyArray2<'_, f64>,
        #[pyo3(from_py_with = arg::excitation_re)] excitation_re: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::excitation_im)] excitation_im: PyReadonlyArray3<'_, f64>,
        #[pyo3(from_py_with = arg::drift)] drift: Option<PyReadonlyArray3<'_, f64>>,
        #[pyo3(from_py_with = arg::rho)] rho: Option<f64>,
        #[pyo3(from_py_with = arg::g)] g: Option<f64>,
        #[pyo3(from_py_with = arg::depth)] depth: Option<f64>,
        #[pyo3(from_py_with = arg::reference_point)] reference_point: Option<(f64, f64, f64)>,
        #[pyo3(from_py_with = arg::symmetry_tol)] symmetry_tol: Option<f64>,
        #[pyo3(from_py_with = arg::negative_damping_tol)] negative_damping_tol: Option<f64>,
    ) -> PyResult<Self> {
        let rho = rho.unwrap_or(marine_core::RHO_WATER);
        let g = g.unwrap_or(marine_core::G);
        let depth = depth.unwrap_or(f64::INFINITY);
        let reference_point = reference_point.unwrap_or((0.0, 0.0, 0.0));
        let symmetry_tol = symmetry_tol.unwrap_or(Tolerances::default().symmetry);
        let negative_damping_tol = negative_damping_tol.unwrap_or(Tolerances::default().negative_damping);
        let nh = heading.len();
        let input = HydroInput {
            omega: vec_finite("omega", &omega)?,
            heading: vec_finite("heading", &heading)?,
            added_mass: arr3("added_mass", &added_mass, [6, 6])?,
            damping: arr3("damping", &damping, [6, 6])?,
            added_mass_inf: mat6_vec("added_mass_inf", &added_mass_inf)?,
            hydrostatic: mat6_vec("hydrostatic", &hydrostatic)?,
            m_rb: mat6_vec("m_rb", &m_rb)?,
            excitation_re: arr3("excitation_re", &excitation_re, [nh, 6])?,
            excitation_im: arr3("excitation_im", &excitation_im, [nh, 6])?,
            drift: match drift {
                Some(d) => arr3("drift", &d, [nh, 6])?,
                None => Vec::new(),
            },
            rho,
            g,
            depth,
            reference_point: [reference_point.0, reference_point.1, reference_point.2],
        };
        let tol = Tolerances { symmetry: symmetry_tol, negative_damping: negative_damping_tol };
        Ok(Self { inner: HydroData::new(&input, &tol).py()? })
    }

    /// DOF names in order.
    #[getter]
    #[allow(clippy::unused_self)]
    fn dof_names(&self) -> Vec<&'static str> {
        marine_core::hydro::DOF_NAMES.to_vec()
    }
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        to_py1(py, self.inner.omega().to_vec())
    }
    #[getter]
    fn heading<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        to_py1(py, self.inner.heading().to_vec())
    }
    #[getter]
    fn added_mass<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        out3(py, self.inner.added_mass().iter().copied(), self.inner.omega().len())
    }
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        out3(py, self.inner.damping().iter().copied(), self.inner.omega().len())
    }
    #[getter]
    fn added_mass_inf<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, self.inner.added_mass_inf())
    }
    #[getter]
    fn hydrostatic<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, self.inner.hydrostatic())
    }
    #[getter]
    fn m_rb<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_py2(py, self.inner.m_rb())
    }
    /// (real, imaginary) parts of the excitation, each (n_omega, n_heading, 6).
    #[getter]
    fn excitation<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>)> {
        let (nw, nh) = (self.inner.omega().len(), self.inner.heading().len());
        let re = Array3::from_shape_fn((nw, nh, 6), |(i, j, d)| self.inner.excitation(i, j)[d].re);
        let im = Array3::from_shape_fn((nw, nh, 6), |(i, j, d)| self.inner.excitation(i, j)[d].im);
        finite_result(re.iter().chain(im.iter()).copied())?;
        Ok((re.into_pyarray(py), im.into_pyarray(py)))
    }
    /// Mean drift (n_omega, n_heading, 6), or None.
    #[getter]
    fn drift<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray3<f64>>>> {
        if !self.inner.has_drift() {
            return Ok(None);
        }
        let (nw, nh) = (self.inner.omega().len(), self.inner.heading().len());
        let a = Array3::from_shape_fn((nw, nh, 6), |(i, j, d)| self.inner.drift(i, j).map_or(0.0, |v| v[d]));
        finite_result(a.iter().copied())?;
        Ok(Some(a.into_pyarray(py)))
    }
    #[getter]
    fn reference_point(&self) -> (f64, f64, f64) {
        let r = self.inner.reference_point();
        (r[0], r[1], r[2])
    }

    /// Frequency-domain motion RAO per m amplitude, (real, imag) each (n_omega, n_heading, 6),
    /// with extra linear damping `d_lin` (6x6, default 0).
    #[pyo3(signature = (d_lin = None))]
    #[allow(clippy::large_types_passed_by_value)] // a pyo3 argument is taken by value
    fn motion_rao<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::d_lin)] d_lin: Option<Matrix6<f64>>,
    ) -> PyResult<(Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>)> {
        let d = d_lin.unwrap_or_else(Matrix6::zeros);
        let (nw, nh) = (self.inner.omega().len(), self.inner.heading().len());
        let mut re = Array3::zeros((nw, nh, 6));
        let mut im = Array3::zeros((nw, nh, 6));
        for i in 0..nw {
            for j in 0..nh {
                let x = self.inner.motion_rao(i, j, &d).py()?;
                for k in 0..6 {
                    re[(i, j, k)] = x[k].re;
                    im[(i, j, k)] = x[k].im;
                }
            }
        }
        finite_result(re.iter().chain(im.iter()).copied())?;
        Ok((re.into_pyarray(py), im.into_pyarray(py)))
    }

    /// Undamped natural frequency of DOF `dof` (0..6), rad/s, by the fixed point
    /// w = sqrt(C/(M_RB + A(w))); None without restoring or outside the grid.
    fn natural_frequency(&self, #[pyo3(from_py_with = arg::dof)] dof: usize) -> PyResult<Option<f64>> {
        if dof >= 6 {
            return Err(config_err("dof", dof, "a DOF index in 0..6"));
        }
        Ok(natural_frequency(&self.inner, dof))
    }
}
}

/// Rigid-body mass matrix at the reference point from mass (kg), CG `r_g` (m, body) and the
/// inertia tensor about the CG (kg m^2).
#[pyfunction]
fn rigid_body_mass_matrix<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::mass)] mass: f64,
    #[pyo3(from_py_with = arg::r_g)] r_g: PyReadonlyArray1<'py, f64>,
    #[pyo3(from_py_with = arg::inertia_cg)] inertia_cg: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let r: Vector3<f64> = svec("r_g", &r_g)?;
    let i: Matrix3<f64> = smat("inertia_cg", &inertia_cg)?;
    to_py2(py, &MassProperties { mass, r_g: r, inertia_cg: i }.m_rb().py()?)
}

/// One fitted DOF pair of a :class:`FluidMemory` (a frozen result of :attr:`FluidMemory.pairs`).
///
/// Attributes
/// ----------
/// i : int
///     Influenced DOF (0..6).
/// j : int
///     Radiating DOF (0..6).
/// order : int
///     Order of the fitted state-space model (number of states).
/// rel_error : float
///     Error of the fit relative to max ``|K|`` over the band (dimensionless).
#[pyclass(module = "marine._core.hydro", frozen, get_all)]
pub struct PairFit {
    i: usize,
    j: usize,
    order: usize,
    rel_error: f64,
}

#[pymethods]
impl PairFit {
    fn __repr__(&self) -> String {
        format!("PairFit(i={}, j={}, order={}, rel_error={:?})", self.i, self.j, self.order, self.rel_error)
    }
}

/// The fluid-memory model fitted to a database; ``None`` arguments take ``FitOptions::default()``
/// (max_order 10, tol 0.01, max_iterations 50, coupling_threshold 1e-3).
#[pyclass(frozen, name = "FluidMemory", module = "marine._core.hydro")]
pub struct PyFluidMemory {
    pub inner: FluidMemory,
}

pymethods_with_getters! {
impl PyFluidMemory {
    calls { n_states: usize, max_pole_real_part: f64, min_passivity_eigenvalue: f64 }
    #[new]
    #[pyo3(signature = (data, max_order = None, tol = None, max_iterations = None, coupling_threshold = None))]
    fn new(
        py: Python<'_>,
        data: &PyHydroData,
        #[pyo3(from_py_with = arg::max_order)] max_order: Option<usize>,
        #[pyo3(from_py_with = arg::tol)] tol: Option<f64>,
        #[pyo3(from_py_with = arg::max_iterations)] max_iterations: Option<usize>,
        #[pyo3(from_py_with = arg::coupling_threshold)] coupling_threshold: Option<f64>,
    ) -> PyResult<Self> {
        let max_order = max_order.unwrap_or(FitOptions::default().max_order);
        let tol = tol.unwrap_or(FitOptions::default().tol);
        let max_iterations = max_iterations.unwrap_or(FitOptions::default().max_iterations);
        let coupling_threshold = coupling_threshold.unwrap_or(FitOptions::default().coupling_threshold);
        let o = FitOptions { max_order, tol, max_iterations, coupling_threshold };
        let d = data.inner.clone();
        Ok(Self { inner: py.detach(move || FluidMemory::fit(&d, &o)).py()? })
    }

    /// A :class:`PairFit` (i, j, order, relative error) per fitted pair.
    #[getter]
    fn pairs(&self) -> Vec<PairFit> {
        self.inner.pairs().iter().map(|p| PairFit { i: p.i, j: p.j, order: p.order, rel_error: p.rel_error }).collect()
    }

    /// Fitted kernel K(jw) at `omega`: (real, imag), each (n, 6, 6).
    fn kernel<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::omega)] omega: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>)> {
        let w = vec_finite("omega", &omega)?;
        marine_core::caps::at_most("omega", w.len(), marine_core::caps::MAX_ELEMENTS / 36).py()?;
        let ks: Vec<_> = w.iter().map(|&x| self.inner.kernel(x)).collect();
        let re = out3(py, ks.iter().map(|k| k.map(|c| c.re)), w.len())?;
        let im = out3(py, ks.iter().map(|k| k.map(|c| c.im)), w.len())?;
        Ok((re, im))
    }

    /// Fitted retardation function k(t) at times `t` (s): (n, 6, 6).
    fn retardation<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::t)] t: Floats,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        marine_core::caps::at_most("t", t.len(), marine_core::caps::MAX_ELEMENTS / 36).py()?;
        let ks = t.iter().map(|&x| self.inner.retardation(x)).collect::<marine_core::Result<Vec<_>>>().py()?;
        out3(py, ks.into_iter(), t.len())
    }
}
}

crate::convert::series_record! {
    /// A 6-DOF Cummins run (a frozen result of :meth:`CumminsVessel.simulate`), one row per kept
    /// step.
    ///
    /// Attributes
    /// ----------
    /// t : numpy.ndarray, shape (n,)
    ///     Time, s.
    /// eta : numpy.ndarray, shape (n, 6)
    ///     Position and Euler angles (x, y, z m; phi, theta, psi rad), earth frame.
    /// nu : numpy.ndarray, shape (n, 6)
    ///     Body velocities (u, v, w m/s; p, q, r rad/s).
    CumminsRun = "CumminsRun" in "marine._core.hydro", rows t {
        t: Py<PyArray1<f64>>,
        eta: Py<PyArray2<f64>>,
        nu: Py<PyArray2<f64>>,
    }
}

fn rows<'py>(py: Python<'py>, v: &[Vector6<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_fn((v.len(), 6), |(i, j)| v[i][j]);
    finite_result(a.iter().copied())?;
    Ok(a.into_pyarray(py))
}

/// The 6-DOF Cummins vessel of a database and its fitted fluid memory. ``None`` arguments take
/// ``CumminsOptions::default()`` (no extra damping or stiffness, kinematics "euler", coriolis on,
/// no current), ``wind_speed`` 0 m/s and ``wind_direction`` 0 rad, ``rho_a`` ``RHO_AIR``.
#[pyclass(frozen, name = "CumminsVessel", module = "marine._core.hydro")]
pub struct PyCumminsVessel {
    inner: CumminsVessel,
    data: HydroData,
}

pymethods_with_getters! {
impl PyCumminsVessel {
    calls { n_memory_states: usize }
    /// `kinematics` in {"euler", "quaternion"}; `current` NED (m/s).
    #[new]
    #[pyo3(signature = (data, memory, d_lin = None, d_quad = None, kinematics = None, coriolis = None, current = None, wind = None, wind_speed = None, wind_direction = None, rho_a = None, stiffness = None))]
    fn new(
        data: &PyHydroData,
        memory: &PyFluidMemory,
        #[pyo3(from_py_with = arg::d_lin)] d_lin: Option<PyReadonlyArray2<'_, f64>>,
        #[pyo3(from_py_with = arg::d_quad)] d_quad: Option<PyReadonlyArray2<'_, f64>>,
        #[pyo3(from_py_with = arg::kinematics)] kinematics: Option<String>,
        #[pyo3(from_py_with = arg::coriolis)] coriolis: Option<bool>,
        #[pyo3(from_py_with = arg::current)] current: Option<(f64, f64, f64)>,
        wind: Option<PyRef<'_, crate::wind::WindLoadModel>>,
        #[pyo3(from_py_with = arg::wind_speed)] wind_speed: Option<f64>,
        #[pyo3(from_py_with = arg::wind_direction)] wind_direction: Option<f64>,
        #[pyo3(from_py_with = arg::rho_a)] rho_a: Option<f64>,
        #[pyo3(from_py_with = arg::stiffness)] stiffness: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let coriolis = coriolis.unwrap_or(CumminsOptions::default().coriolis);
        let current = current.unwrap_or((0.0, 0.0, 0.0));
        let wind_speed = wind_speed.unwrap_or(0.0);
        let wind_direction = wind_direction.unwrap_or(0.0);
        let rho_a = rho_a.unwrap_or(marine_core::RHO_AIR);
        let kinematics = Kinematics::parse(kinematics.as_deref()).py()?;
        let m6 = |name: &str, a: Option<PyReadonlyArray2<'_, f64>>| -> PyResult<Matrix6<f64>> {
            a.map_or(Ok(Matrix6::zeros()), |a| smat(name, &a))
        };
        let opts = CumminsOptions {
            d_lin: m6("d_lin", d_lin)?,
            d_quad: m6("d_quad", d_quad)?,
            kinematics,
            coriolis,
            current: Vector3::new(current.0, current.1, current.2),
            wind: wind.map(|w| CumminsWind {
                model: w.inner.clone(),
                rho_a,
                speed: wind_speed,
                direction: wind_direction,
            }),
            stiffness: m6("stiffness", stiffness)?,
        };
        let inner = CumminsVessel::new(&data.inner, &memory.inner, &opts).py()?;
        Ok(Self { inner, data: data.inner.clone() })
    }

    /// Simulates `n_steps` of `h` s (RK4) from `eta0`, `nu0` under the wave `field` (optional;
    /// first-order loads and mean drift at the mean position `(x0, y0)` and heading `psi0`) plus
    /// the constant body load `tau`; `outside` in {"error", "zero"} for components outside the
    /// database; `first_order = False` leaves out the first-order loads (the low-frequency model
    /// of motion-RAO superposition), `drift = False` the second-order ones. Returns a
    /// :class:`CumminsRun` (t, eta (n, 6), nu (n, 6)) every `decimate` steps. `None`: decimate 1, x0 = y0 = psi0 = 0,
    /// no field or tau, outside "error", slow_drift off, first_order and drift on.
    #[pyo3(signature = (eta0, nu0, h, n_steps, decimate = None, field = None, x0 = None, y0 = None, psi0 = None, tau = None, outside = None, slow_drift = None, first_order = None, drift = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg::eta0)] eta0: Vector6<f64>,
        #[pyo3(from_py_with = arg::nu0)] nu0: Vector6<f64>,
        #[pyo3(from_py_with = arg::h)] h: f64,
        #[pyo3(from_py_with = arg::n_steps)] n_steps: usize,
        #[pyo3(from_py_with = arg::decimate)] decimate: Option<usize>,
        field: Option<&PyWaveField>,
        #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
        #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
        #[pyo3(from_py_with = arg::psi0)] psi0: Option<f64>,
        #[pyo3(from_py_with = arg::tau)] tau: Option<Vector6<f64>>,
        #[pyo3(from_py_with = arg::outside)] outside: Option<String>,
        #[pyo3(from_py_with = arg::slow_drift)] slow_drift: Option<bool>,
        #[pyo3(from_py_with = arg::first_order)] first_order: Option<bool>,
        #[pyo3(from_py_with = arg::drift)] drift: Option<bool>,
    ) -> PyResult<CumminsRun> {
        let decimate = decimate.unwrap_or(1);
        let x0 = x0.unwrap_or(0.0);
        let y0 = y0.unwrap_or(0.0);
        let psi0 = psi0.unwrap_or(0.0);
        let outside = Outside::parse(outside.as_deref()).py()?;
        let slow_drift = slow_drift.unwrap_or(false);
        let first_order = first_order.unwrap_or(true);
        let drift = drift.unwrap_or(true);
        let tau = tau.unwrap_or_else(Vector6::zeros);
        let loads = match field {
            Some(f) => {
                let mut l =
                    WaveLoads::new(&self.data, &f.inner, x0, y0, psi0, outside).py()?.with_slow_drift(slow_drift);
                if !first_order {
                    l = l.without_first_order();
                }
                if !drift {
                    l = l.without_drift();
                }
                Some(l)
            }
            None => None,
        };
        let v = &self.inner;
        let traj = crate::parallel::detach_run(py, n_steps as f64, || v.simulate(&eta0, &nu0, loads.as_ref(), &tau, h, n_steps, decimate))?.py()?;
        Ok(CumminsRun {
            t: to_py1(py, traj.t)?.unbind(),
            eta: rows(py, &traj.eta)?.unbind(),
            nu: rows(py, &traj.nu)?.unbind(),
        })
    }

    /// Wave loads (n, 6) of `field` at times `t` (s): first order plus the mean drift, or plus
    /// Newman's slowly-varying drift (`slow_drift`), at the mean position `(x0, y0)` and heading
    /// `psi0`; `outside` as in `simulate`; `part` in {"total", "first", "second"} (first order only,
    /// second order only). `None`: x0 = y0 = psi0 = 0, slow_drift off, outside "error", part
    /// "total".
    #[pyo3(signature = (field, t, x0 = None, y0 = None, psi0 = None, slow_drift = None, outside = None, part = None))]
    fn wave_loads<'py>(
        &self,
        py: Python<'py>,
        field: &PyWaveField,
        #[pyo3(from_py_with = arg::t)] t: Floats,
        #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
        #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
        #[pyo3(from_py_with = arg::psi0)] psi0: Option<f64>,
        #[pyo3(from_py_with = arg::slow_drift)] slow_drift: Option<bool>,
        #[pyo3(from_py_with = arg::outside)] outside: Option<String>,
        #[pyo3(from_py_with = arg::part)] part: Option<String>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x0 = x0.unwrap_or(0.0);
        let y0 = y0.unwrap_or(0.0);
        let psi0 = psi0.unwrap_or(0.0);
        let slow_drift = slow_drift.unwrap_or(false);
        let outside = Outside::parse(outside.as_deref()).py()?;
        let parts = [("total", (true, true)), ("first", (true, false)), ("second", (false, true))];
        let (first, second) = check::one_of("part", part.as_deref().unwrap_or("total"), &parts).py()?;
        marine_core::caps::at_most("t", t.len(), marine_core::caps::MAX_ELEMENTS / 6).py()?;
        let loads = WaveLoads::new(&self.data, &field.inner, x0, y0, psi0, outside).py()?.with_slow_drift(slow_drift);
        per_time(py, &t, |s| {
            let mut f = Vector6::zeros();
            if first {
                f += loads.first_order(s);
            }
            if second {
                f += loads.second_order(s);
            }
            f
        })
    }

    /// First-order wave-frequency motions (n, 6) `[x, y, z, phi, theta, psi]` of `field` at times
    /// `t` (s) by motion-RAO superposition: the RAO solved from the data at each component
    /// frequency with this vessel's `d_lin` and `stiffness` (docs/decisions/hydro.md). `None`:
    /// x0 = y0 = psi0 = 0, outside "error".
    #[pyo3(signature = (field, t, x0 = None, y0 = None, psi0 = None, outside = None))]
    fn wave_motions<'py>(
        &self,
        py: Python<'py>,
        field: &PyWaveField,
        #[pyo3(from_py_with = arg::t)] t: Floats,
        #[pyo3(from_py_with = arg::x0)] x0: Option<f64>,
        #[pyo3(from_py_with = arg::y0)] y0: Option<f64>,
        #[pyo3(from_py_with = arg::psi0)] psi0: Option<f64>,
        #[pyo3(from_py_with = arg::outside)] outside: Option<String>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x0 = x0.unwrap_or(0.0);
        let y0 = y0.unwrap_or(0.0);
        let psi0 = psi0.unwrap_or(0.0);
        let outside = Outside::parse(outside.as_deref()).py()?;
        marine_core::caps::at_most("t", t.len(), marine_core::caps::MAX_ELEMENTS / 6).py()?;
        let o = self.inner.options();
        let m = WaveLoads::motions(&self.data, &field.inner, x0, y0, psi0, outside, &o.d_lin, &o.stiffness).py()?;
        per_time(py, &t, |s| m.first_order(s))
    }
}
}

/// The six-DOF values `f(t_k)` at the times `t` as an (n, 6) array (GIL released; finite
/// entries only, as [`rows_to_py2`]).
fn per_time<'py>(
    py: Python<'py>,
    t: &[f64],
    f: impl Fn(f64) -> Vector6<f64> + Sync,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = py.detach(|| t.iter().flat_map(|&s| <[f64; 6]>::from(f(s))).collect());
    rows_to_py2(py, t.len(), 6, flat)
}

crate::convert::register! {
    PyHydroData, PyFluidMemory, PyCumminsVessel, CumminsRun, PairFit, fn rigid_body_mass_matrix
}
