//! Conversions between numpy arrays and nalgebra / Vec types, with shape checks that raise
//! `marine.ConfigError` naming the argument.
#![allow(dead_code)] // shared helpers: not every domain uses every one

use nalgebra::{DMatrix, SMatrix, SVector};
use numpy::ndarray::{Array2, ShapeBuilder};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::config_err;

/// Copies a 1-D array into a `Vec<f64>`, rejecting non-finite entries.
pub fn vec_finite(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(config_err(&format!("{name}[{i}]"), v[i], "a finite number"));
    }
    Ok(v)
}

/// Copies a 1-D array of length `N` into an `SVector`.
pub fn svec<const N: usize>(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<SVector<f64, N>> {
    let v = vec_finite(name, a)?;
    if v.len() != N {
        return Err(config_err(name, format!("shape ({},)", v.len()), &format!("shape ({N},)")));
    }
    Ok(SVector::<f64, N>::from_column_slice(&v))
}

/// Copies an `R x C` array into an `SMatrix`.
pub fn smat<const R: usize, const C: usize>(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<SMatrix<f64, R, C>> {
    let shape = a.shape();
    if shape != [R, C] {
        return Err(config_err(name, format!("shape ({}, {})", shape[0], shape[1]), &format!("shape ({R}, {C})")));
    }
    let m = dmat(name, a)?;
    Ok(SMatrix::<f64, R, C>::from_fn(|i, j| m[(i, j)]))
}

/// Copies a 2-D array into a `DMatrix`, rejecting non-finite entries.
pub fn dmat(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<DMatrix<f64>> {
    let arr = a.as_array();
    let (r, c) = arr.dim();
    let m = DMatrix::from_fn(r, c, |i, j| arr[[i, j]]);
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        let (i, j) = (k % r.max(1), k / r.max(1));
        return Err(config_err(&format!("{name}[{i}, {j}]"), m[(i, j)], "a finite number"));
    }
    Ok(m)
}

/// Every returned float is finite, or the call raises `marine.NumericalError` with the first
/// offending entry: the one central check on results (a NaN or inf never leaves the binding
/// silently). Outputs where NaN documents "no value" use [`to_py1_nan`].
pub fn finite_result(values: impl IntoIterator<Item = f64>) -> PyResult<()> {
    if let Some((i, x)) = values.into_iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(crate::errors::to_py_err(marine_core::MarineError::numerical(
            "result",
            format!("entry {i} of the returned values is {x} (inputs outside the model's finite range?)"),
        )));
    }
    Ok(())
}

/// A returned scalar: finite, or `marine.NumericalError`.
pub fn finite_f64(x: f64) -> PyResult<f64> {
    finite_result([x])?;
    Ok(x)
}

/// Returned scalars and tuples of scalars whose floats must all be finite.
pub trait FiniteOut: Sized {
    /// The floats of the value.
    fn floats(&self) -> Vec<f64>;
}

impl FiniteOut for f64 {
    fn floats(&self) -> Vec<f64> {
        vec![*self]
    }
}

macro_rules! finite_tuple {
    ($($n:ident),*) => {
        impl FiniteOut for ($(finite_tuple!(@f $n),)*) {
            #[allow(non_snake_case)]
            fn floats(&self) -> Vec<f64> {
                let ($($n,)*) = *self;
                vec![$($n),*]
            }
        }
    };
    (@f $n:ident) => { f64 };
}
finite_tuple!(a, b);
finite_tuple!(a, b, c);
finite_tuple!(a, b, c, d);
finite_tuple!(a, b, c, d, e);
finite_tuple!(a, b, c, d, e, f);

/// A core result whose floats must be finite: `marine.NumericalError` otherwise.
pub fn finite<T: FiniteOut>(r: marine_core::Result<T>) -> PyResult<T> {
    let v = r.map_err(crate::errors::to_py_err)?;
    finite_result(v.floats())?;
    Ok(v)
}

/// A nalgebra matrix into a new 2-D numpy array (finite entries only).
pub fn to_py2<'py, R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (r, c) = m.shape();
    let a = Array2::from_shape_fn((r, c), |(i, j)| m[(i, j)]);
    finite_result(a.iter().copied())?;
    Ok(a.into_pyarray(py))
}

/// A vector into a new 1-D numpy array (finite entries only).
pub fn to_py1<'py>(py: Python<'py>, v: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    finite_result(v.iter().copied())?;
    Ok(v.into_pyarray(py))
}

/// Getters of stored, validated state: no check (the state was checked when it was set).
pub fn to_py1_raw<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// Getters of stored, validated state: a nalgebra matrix, no check.
pub fn to_py2_raw<'py, R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>> {
    let (r, c) = m.shape();
    Array2::from_shape_fn((r, c), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A vector into a new 1-D numpy array in which NaN marks "no value" (documented per use).
pub fn to_py1_nan<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// Log rows, row-major `(rows, cols)`, in which NaN marks a channel with no value yet (the FDI
/// supervisor's `stall_estimate` before a stall is estimated, `t_first` before an alarm);
/// infinities are refused.
pub fn log_to_py2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if !data.chunks(64).all(|c| c.iter().fold(true, |ok, x| ok & !x.is_infinite())) {
        finite_result(data.iter().copied().filter(|x| !x.is_nan()))?;
    }
    Array2::from_shape_vec((rows, cols), data)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| crate::errors::config_err("array", e, "a consistent shape"))
}

/// Row-major `(rows, cols)` buffer into a 2-D numpy array (buffer moved, no copy; finite only:
/// a NaN or an infinity is a `NumericalError`). Also every logged trajectory: a channel without a
/// value, such as `nis` without an EKF, is not logged.
pub fn rows_to_py2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    finite_table(py, (rows, cols), data)
}

/// A channel-major buffer (`cols` runs of `rows` values) as a `(rows, cols)` Fortran-order array
/// (buffer moved, no copy: each column contiguous), finite only as [`rows_to_py2`].
pub fn columns_to_py2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    finite_table(py, (rows, cols).f(), data)
}

fn finite_table<'py, S: Into<numpy::ndarray::StrideShape<numpy::ndarray::Ix2>>>(
    py: Python<'py>,
    shape: S,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // branch-free pass first (vectorises; the simulation tables are millions of values), the
    // indexed search only to name the first bad entry
    if !data.chunks(64).all(|c| c.iter().fold(true, |ok, x| ok & x.is_finite())) {
        finite_result(data.iter().copied())?;
    }
    Array2::from_shape_vec(shape, data)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| crate::errors::config_err("array", e, "a consistent shape"))
}

/// Named argument extraction: every `#[pyfunction]`/`#[pymethods]` argument that is a number
/// array, an integer or a list is annotated `#[pyo3(from_py_with = crate::convert::arg::NAME)]`,
/// so a wrong dimension, dtype, length, sign or an integer beyond the target type becomes a
/// `marine.ConfigError` that names the argument, the value received and what was expected,
/// instead of pyo3's `TypeError` / `OverflowError` / `ValueError`. One mechanism for the whole
/// binding: the [`Arg`] trait says how each Rust type is taken from Python, `arg::*` fixes the name.
pub trait Arg<'py>: Sized {
    /// Extracts `ob` as `Self`; errors are `ConfigError`s naming `name`.
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self>;
}

/// Short description of a received Python object for error messages.
fn describe(ob: &Bound<'_, PyAny>) -> String {
    if let Ok(a) = ob.cast::<numpy::PyUntypedArray>() {
        let dtype = a.dtype().str().map_or_else(|_| "?".into(), |s| s.to_string());
        return format!("a {}-D array of {dtype} with shape {:?}", a.ndim(), a.shape());
    }
    let ty = ob.get_type().name().map_or_else(|_| "?".into(), |s| s.to_string());
    // str() of a huge int can itself fail (CPython's digit limit): fall back to the type name
    match ob.str() {
        Ok(s) => {
            let s = s.to_string();
            if s.chars().count() > 48 { format!("{ty} {}...", s.chars().take(40).collect::<String>()) } else { s }
        }
        Err(_) => ty,
    }
}

macro_rules! int_arg {
    ($($t:ty),*) => {$(
        impl<'py> Arg<'py> for $t {
            fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
                ob.extract::<$t>().map_err(|_| {
                    config_err(name, describe(ob), &format!("an integer in [{}, {}]", <$t>::MIN, <$t>::MAX))
                })
            }
        }
    )*};
}
int_arg!(u8, u16, u32, u64, usize, i32, i64);

/// Arguments whose float entries may be infinite: a documented "no limit" (`t_end = inf`: the
/// fault never ends; `integral_limit = inf`: no anti-windup clamp; `bias_time_constant = inf`:
/// a Wiener bias; `depth = inf`: deep water). Every other float argument must be finite.
const INF_OK: &[&str] = &["t_end", "integral_limit", "bias_time_constant", "depth"];
/// Arguments whose float entries may be NaN: a documented "absent" (`z`: a missing measurement).
const NAN_OK: &[&str] = &["z"];

impl<'py> Arg<'py> for f64 {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let x = ob.extract::<f64>().map_err(|_| config_err(name, describe(ob), "a float"))?;
        let base = name.split('[').next().unwrap_or(name);
        if x.is_finite() || (x.is_nan() && NAN_OK.contains(&base)) || (x.is_infinite() && INF_OK.contains(&base)) {
            Ok(x)
        } else {
            Err(config_err(name, x, "a finite number"))
        }
    }
}

impl<'py> Arg<'py> for bool {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        ob.extract::<bool>().map_err(|_| config_err(name, describe(ob), "a bool"))
    }
}

impl<'py> Arg<'py> for String {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        ob.extract::<String>().map_err(|_| config_err(name, describe(ob), "a str"))
    }
}

impl<'py, T: Arg<'py>> Arg<'py> for Option<T> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        if ob.is_none() { Ok(None) } else { T::extract_arg(name, ob).map(Some) }
    }
}

/// A sequence (list, tuple, 1-D array), not a str; each item extracted as `name[i]`.
fn items<'py>(name: &str, ob: &Bound<'py, PyAny>, what: &str) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if ob.is_instance_of::<pyo3::types::PyString>() || ob.is_instance_of::<pyo3::types::PyDict>() {
        return Err(config_err(name, describe(ob), what));
    }
    let it = ob.try_iter().map_err(|_| config_err(name, describe(ob), what))?;
    it.collect::<PyResult<Vec<_>>>().map_err(|_| config_err(name, describe(ob), what))
}

impl<'py, T: Arg<'py>> Arg<'py> for Vec<T> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        items(name, ob, "a sequence")?
            .iter()
            .enumerate()
            .map(|(i, x)| T::extract_arg(&format!("{name}[{i}]"), x))
            .collect()
    }
}

impl<'py, T: Arg<'py>, const N: usize> Arg<'py> for [T; N] {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let what = format!("a sequence of length {N}");
        let xs = items(name, ob, &what)?;
        if xs.len() != N {
            return Err(config_err(name, format!("{} (length {})", describe(ob), xs.len()), &what));
        }
        let v: Vec<T> =
            xs.iter().enumerate().map(|(i, x)| T::extract_arg(&format!("{name}[{i}]"), x)).collect::<PyResult<_>>()?;
        v.try_into().map_err(|_| config_err(name, "a sequence", &what))
    }
}

impl<'py, A: Arg<'py>, B: Arg<'py>> Arg<'py> for (A, B) {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let xs = items(name, ob, "a pair")?;
        if xs.len() != 2 {
            return Err(config_err(name, format!("length {}", xs.len()), "a pair"));
        }
        Ok((A::extract_arg(&format!("{name}[0]"), &xs[0])?, B::extract_arg(&format!("{name}[1]"), &xs[1])?))
    }
}

impl<'py, A: Arg<'py>, B: Arg<'py>, C: Arg<'py>> Arg<'py> for (A, B, C) {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let xs = items(name, ob, "a triple")?;
        if xs.len() != 3 {
            return Err(config_err(name, format!("length {}", xs.len()), "a triple"));
        }
        Ok((
            A::extract_arg(&format!("{name}[0]"), &xs[0])?,
            B::extract_arg(&format!("{name}[1]"), &xs[1])?,
            C::extract_arg(&format!("{name}[2]"), &xs[2])?,
        ))
    }
}

impl<'py, T: pyo3::PyClass> Arg<'py> for PyRef<'py, T> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        ob.extract()
            .map_err(|_| config_err(name, describe(ob), &format!("a marine._core.{}", <T as pyo3::PyClass>::NAME)))
    }
}

impl<'py, T: numpy::Element, D: numpy::ndarray::Dimension> Arg<'py> for numpy::PyReadonlyArray<'py, T, D> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let expected = || {
            let nd = D::NDIM.map_or_else(|| "N".to_string(), |n| n.to_string());
            let dtype = numpy::dtype::<T>(ob.py()).str().map_or_else(|_| "?".into(), |s| s.to_string());
            format!("a {nd}-D numpy array of {dtype}")
        };
        if let Ok(a) = ob.cast::<numpy::PyArray<T, D>>() {
            return numpy::PyArrayMethods::try_readonly(a).map_err(|e| config_err(name, e, &expected()));
        }
        // any other array-like (list, tuple, an array of another real dtype) is converted as
        // numpy.asarray(ob, dtype) does; a 1-D one given for a 2-D argument is one row
        // (numpy.atleast_2d), as a single demand given to a batch `run`
        let np = ob.py().import("numpy")?;
        let converted = np
            .call_method1("asarray", (ob, numpy::dtype::<T>(ob.py())))
            .and_then(|a| if D::NDIM == Some(2) { np.call_method1("atleast_2d", (a,)) } else { Ok(a) })
            .map_err(|_| config_err(name, describe(ob), &expected()))?;
        match converted.cast::<numpy::PyArray<T, D>>() {
            Ok(a) => numpy::PyArrayMethods::try_readonly(a).map_err(|e| config_err(name, e, &expected())),
            Err(_) => Err(config_err(name, describe(ob), &expected())),
        }
    }
}

/// A value per degree of freedom given as one scalar (the same for every DOF) or as a sequence of
/// exactly `N` values: the one rule for per-DOF arguments (gains, bandwidths, damping ratios) of
/// the whole binding. Anything else is a `ConfigError` naming the argument, what was received and
/// "a float or a sequence of N floats".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerDof<const N: usize>(pub [f64; N]);

impl<const N: usize> PerDof<N> {
    /// The values as an nalgebra vector.
    pub fn vector(&self) -> SVector<f64, N> {
        SVector::<f64, N>::from_column_slice(&self.0)
    }
}

impl<'py, const N: usize> Arg<'py> for PerDof<N> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let what = format!("a float or a sequence of {N} floats (one per DOF)");
        let is_scalar = ob.is_instance_of::<pyo3::types::PyFloat>()
            || ob.is_instance_of::<pyo3::types::PyInt>()
            || ob.cast::<numpy::PyUntypedArray>().is_ok_and(|a| a.ndim() == 0);
        if is_scalar && !ob.is_instance_of::<pyo3::types::PyBool>() {
            return f64::extract_arg(name, ob).map(|x| Self([x; N]));
        }
        let xs = items(name, ob, &what)?;
        if xs.len() != N {
            return Err(config_err(name, format!("length {}", xs.len()), &what));
        }
        let mut out = [0.0; N];
        for (i, x) in xs.iter().enumerate() {
            out[i] = f64::extract_arg(&format!("{name}[{i}]"), x)?;
        }
        Ok(Self(out))
    }
}

/// A finite `N`-vector from a 1-D float64 array, read element by element without a borrow of
/// the array (`get_owned`: no borrow-registry entry, no intermediate `Vec`; the per-step fast
/// path), or from any sequence of `N` floats; a wrong length or a non-finite entry is a
/// `ConfigError` naming the argument (and the entry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastVec<const N: usize>(pub [f64; N]);

/// [`FastVec`] of a 3-DOF quantity.
pub type Fast3 = FastVec<3>;

impl<'py, const N: usize> Arg<'py> for FastVec<N> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let mut v = [0.0; N];
        if let Ok(a) = ob.cast::<numpy::PyArray1<f64>>() {
            let len = numpy::PyUntypedArrayMethods::len(a);
            if len != N {
                return Err(config_err(name, format!("shape ({len},)"), &format!("shape ({N},)")));
            }
            for (i, x) in v.iter_mut().enumerate() {
                *x = numpy::PyArrayMethods::get_owned(a, [i])
                    .ok_or_else(|| config_err(name, "an unreadable entry", "a readable array"))?;
            }
        } else {
            v = <[f64; N]>::extract_arg(name, ob)?;
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(config_err(&format!("{name}[{i}]"), v[i], "a finite number"));
        }
        Ok(Self(v))
    }
}

/// A 3-DOF gain given as one scalar (the same on every DOF), one value per DOF (a diagonal
/// matrix) or a full 3 x 3 matrix (nested sequences or a 2-D array): the one rule for PID gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gain3(pub nalgebra::Matrix3<f64>);

impl<'py> Arg<'py> for Gain3 {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        let what = "a float, a sequence of 3 floats (one per DOF) or a 3 x 3 matrix";
        let is_matrix = ob.cast::<numpy::PyUntypedArray>().is_ok_and(|a| a.ndim() == 2)
            || (!ob.is_instance_of::<pyo3::types::PyString>()
                && ob.get_item(0).is_ok_and(|r| {
                    !r.is_instance_of::<pyo3::types::PyString>()
                        && (r.cast::<numpy::PyUntypedArray>().is_ok_and(|a| a.ndim() == 1) || r.try_iter().is_ok())
                }));
        if !is_matrix {
            let d = PerDof::<3>::extract_arg(name, ob).map_err(|_| config_err(name, describe(ob), what))?;
            return Ok(Self(nalgebra::Matrix3::from_diagonal(&d.vector())));
        }
        let rows = items(name, ob, what)?;
        if rows.len() != 3 {
            return Err(config_err(name, format!("{} rows", rows.len()), what));
        }
        let mut m = nalgebra::Matrix3::zeros();
        for (i, r) in rows.iter().enumerate() {
            let row = <[f64; 3]>::extract_arg(&format!("{name}[{i}]"), r)?;
            for (j, x) in row.iter().enumerate() {
                m[(i, j)] = *x;
            }
        }
        Ok(Self(m))
    }
}

/// One extractor per argument name (the name is what the error reports).
pub mod arg {
    use super::Arg;
    use pyo3::prelude::*;

    macro_rules! named {
        ($($n:ident),* $(,)?) => {$(
            #[allow(non_snake_case, dead_code)]
            pub fn $n<'py, T: Arg<'py>>(ob: &Bound<'py, PyAny>) -> PyResult<T> {
                T::extract_arg(stringify!($n), ob)
            }
        )*};
    }
    include!("arg_names.rs");
}

/// Extractors like [`arg`]'s whose error names the argument `<prefix>.<name>` (the fields of a
/// config class: `named_in!(campaign = "campaign": duration, dt)` defines `campaign::duration`
/// reporting `campaign.duration`, and `campaign::dt`).
macro_rules! named_in {
    ($m:ident = $prefix:literal: $($n:ident),* $(,)?) => {
        mod $m {
            use pyo3::prelude::*;
            $(
                #[allow(dead_code)]
                pub fn $n<'py, T: $crate::convert::Arg<'py>>(ob: &Bound<'py, PyAny>) -> PyResult<T> {
                    T::extract_arg(concat!($prefix, ".", stringify!($n)), ob)
                }
            )*
        }
    };
}
pub(crate) use named_in;

/// A frozen Python class with one `f64` attribute per field of a core result struct of `f64`s
/// (`get_all`: no hand-written getters) and `From<&Core>`; `repr` lists the fields.
/// `in "marine._core.<name>"` gives the class's submodule (default `marine._core`).
macro_rules! f64_record {
    ($(#[$doc:meta])* $py:ident = $name:literal from $core:ty { $($f:ident),* $(,)? }) => {
        $crate::convert::f64_record! { $(#[$doc])* $py = $name in "marine._core" from $core { $($f),* } }
    };
    ($(#[$doc:meta])* $py:ident = $name:literal in $module:literal from $core:ty { $($f:ident),* $(,)? }) => {
        $(#[$doc])*
        #[pyclass(name = $name, module = $module, frozen, get_all)]
        pub struct $py {
            $(pub $f: f64,)*
        }

        impl From<&$core> for $py {
            fn from(c: &$core) -> Self {
                Self { $($f: c.$f,)* }
            }
        }

        #[pymethods]
        impl $py {
            fn __repr__(&self) -> String {
                let fields: Vec<String> = vec![$(format!("{}={:?}", stringify!($f), self.$f)),*];
                format!("{}({})", $name, fields.join(", "))
            }
        }
    };
}
pub(crate) use f64_record;

/// A fixed-size nalgebra argument: for `C == 1` a 1-D array of length `R` (a vector, checked by
/// [`svec`]), otherwise an `R x C` 2-D array (checked by [`smat`]); the same conversion and the
/// same messages as extracting the array and calling those, in one place.
impl<'py, const R: usize, const C: usize> Arg<'py> for SMatrix<f64, R, C> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        if C == 1 {
            let v: SVector<f64, R> = svec(name, &PyReadonlyArray1::<f64>::extract_arg(name, ob)?)?;
            Ok(Self::from_column_slice(v.as_slice()))
        } else {
            smat(name, &PyReadonlyArray2::<f64>::extract_arg(name, ob)?)
        }
    }
}

/// A 2-D array argument as a `DMatrix` of finite entries ([`dmat`]).
impl<'py> Arg<'py> for DMatrix<f64> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        dmat(name, &PyReadonlyArray2::<f64>::extract_arg(name, ob)?)
    }
}

/// A 1-D array argument copied into a `Vec<f64>` of finite entries ([`vec_finite`]); derefs to
/// the `Vec`.
#[derive(Debug, Clone, PartialEq)]
pub struct Floats(pub Vec<f64>);

impl std::ops::Deref for Floats {
    type Target = Vec<f64>;
    fn deref(&self) -> &Vec<f64> {
        &self.0
    }
}

impl<'a> IntoIterator for &'a Floats {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<'py> Arg<'py> for Floats {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        vec_finite(name, &PyReadonlyArray1::<f64>::extract_arg(name, ob)?).map(Self)
    }
}

/// `#[pymethods] impl T { .. }` whose first items are getters generated one per line: under
/// `fields`, `name: Type` returns the `Copy` field `self.inner.name`; under `calls`, the value of
/// the accessor `self.inner.name()`; under `arrays`, `name` returns the float sequence
/// `self.inner.name()` (a slice or a nalgebra vector) as a new 1-D numpy array, unchecked as
/// [`to_py1_raw`] (stored, validated state). Each may carry its doc comment; each section is
/// optional, in this order. The block's own items follow unchanged. Replaces hand-written
/// four-line getters that only read `inner`.
macro_rules! pymethods_with_getters {
    (
        impl $ty:ty {
            fields { $($(#[$fm:meta])* $f:ident: $ft:ty),* $(,)? }
            calls { $($(#[$cm:meta])* $c:ident: $ct:ty),* $(,)? }
            arrays { $($(#[$am:meta])* $a:ident),* $(,)? }
            $($item:tt)*
        }
    ) => {
        #[pymethods]
        impl $ty {
            $($(#[$fm])* #[getter] fn $f(&self) -> $ft { self.inner.$f })*
            $($(#[$cm])* #[getter] fn $c(&self) -> $ct { self.inner.$c() })*
            $(
                $(#[$am])*
                #[getter]
                fn $a<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
                    $crate::convert::to_py1_raw(py, self.inner.$a().iter().copied().collect())
                }
            )*
            $($item)*
        }
    };
    // the missing sections, empty
    (impl $ty:ty { fields { $($fs:tt)* } calls { $($cs:tt)* } $($item:tt)* }) => {
        $crate::convert::pymethods_with_getters! { impl $ty { fields { $($fs)* } calls { $($cs)* } arrays {} $($item)* } }
    };
    (impl $ty:ty { fields { $($fs:tt)* } arrays { $($as:tt)* } $($item:tt)* }) => {
        $crate::convert::pymethods_with_getters! { impl $ty { fields { $($fs)* } calls {} arrays { $($as)* } $($item)* } }
    };
    (impl $ty:ty { fields { $($fs:tt)* } $($item:tt)* }) => {
        $crate::convert::pymethods_with_getters! { impl $ty { fields { $($fs)* } calls {} arrays {} $($item)* } }
    };
    (impl $ty:ty { calls { $($cs:tt)* } $($item:tt)* }) => {
        $crate::convert::pymethods_with_getters! { impl $ty { fields {} calls { $($cs)* } $($item)* } }
    };
    (impl $ty:ty { arrays { $($as:tt)* } $($item:tt)* }) => {
        $crate::convert::pymethods_with_getters! { impl $ty { fields {} calls {} arrays { $($as)* } $($item)* } }
    };
}
pub(crate) use pymethods_with_getters;

/// An optional input table of `rows x cols` (row-major, finite), zeros when None: a wrong shape
/// or a non-finite entry is a `ConfigError` naming `name` (and the entry).
pub fn table_or_zeros(
    name: &str,
    a: Option<PyReadonlyArray2<'_, f64>>,
    rows: usize,
    cols: usize,
) -> PyResult<Vec<f64>> {
    let Some(a) = a else { return Ok(vec![0.0; rows * cols]) };
    if a.shape() != [rows, cols] {
        return Err(config_err(name, format!("shape {:?}", a.shape()), &format!("shape ({rows}, {cols})")));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(config_err(&format!("{name}[{}, {}]", i / cols, i % cols), v[i], "a finite number"));
    }
    Ok(v)
}

/// An optional input series of `n` finite values, zeros when None ([`vec_finite`], then the
/// length).
pub fn series_or_zeros(name: &str, a: Option<PyReadonlyArray1<'_, f64>>, n: usize) -> PyResult<Vec<f64>> {
    let Some(a) = a else { return Ok(vec![0.0; n]) };
    let v = vec_finite(name, &a)?;
    if v.len() != n {
        return Err(config_err(name, format!("shape ({},)", v.len()), &format!("shape ({n},)")));
    }
    Ok(v)
}

/// A 1-D array argument as a `DVector` of finite entries ([`vec_finite`]).
impl<'py> Arg<'py> for nalgebra::DVector<f64> {
    fn extract_arg(name: &str, ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        Floats::extract_arg(name, ob).map(|v| Self::from_vec(v.0))
    }
}

/// A returned 1-D float array (a method returns `PyResult<Out1>`): numpy on the way out, finite
/// entries only (`marine.NumericalError` otherwise), exactly as [`to_py1`]; no `py` argument
/// to thread through.
pub struct Out1(pub Vec<f64>);

impl<R: nalgebra::Dim, S: nalgebra::RawStorage<f64, R>> From<&nalgebra::Matrix<f64, R, nalgebra::U1, S>> for Out1 {
    fn from(v: &nalgebra::Matrix<f64, R, nalgebra::U1, S>) -> Self {
        Self(v.iter().copied().collect())
    }
}

impl<'py> IntoPyObject<'py> for Out1 {
    type Target = PyArray1<f64>;
    type Output = Bound<'py, PyArray1<f64>>;
    type Error = PyErr;
    fn into_pyobject(self, py: Python<'py>) -> PyResult<Self::Output> {
        to_py1(py, self.0)
    }
}

/// A returned 2-D float array (`PyResult<Out2>`) of a nalgebra matrix: finite entries only,
/// exactly as [`to_py2`].
pub struct Out2(Array2<f64>);

impl<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>> From<&nalgebra::Matrix<f64, R, C, S>>
    for Out2
{
    fn from(m: &nalgebra::Matrix<f64, R, C, S>) -> Self {
        let (r, c) = m.shape();
        Self(Array2::from_shape_fn((r, c), |(i, j)| m[(i, j)]))
    }
}

impl<'py> IntoPyObject<'py> for Out2 {
    type Target = PyArray2<f64>;
    type Output = Bound<'py, PyArray2<f64>>;
    type Error = PyErr;
    fn into_pyobject(self, py: Python<'py>) -> PyResult<Self::Output> {
        finite_result(self.0.iter().copied())?;
        Ok(self.0.into_pyarray(py))
    }
}

/// A frozen Python result class of named fields of any Python-convertible type (`get_all`: no
/// hand-written getters; numpy arrays as `Py<PyArray..>`) whose `repr` lists each field's Python
/// repr: `py_record! { /// doc  Rust = "Name" in "marine._core.<sub>" { field: Type, .. } }`.
macro_rules! py_record {
    ($(#[$doc:meta])* $py:ident = $name:literal in $module:literal { $($f:ident: $t:ty),* $(,)? }) => {
        $(#[$doc])*
        #[pyclass(name = $name, module = $module, frozen, get_all)]
        pub struct $py {
            $(pub $f: $t,)*
        }

        #[pymethods]
        impl $py {
            fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
                let fields: Vec<String> = vec![$(format!("{}={}", stringify!($f), slf.getattr(stringify!($f))?.repr()?)),*];
                Ok(format!("{}({})", $name, fields.join(", ")))
            }
        }
    };
}
pub(crate) use py_record;

/// A frozen result class of equal-length series (numpy arrays, one row per sample) whose repr
/// gives the row count of `$rows` (`Name(n=...)`) instead of the arrays: the doc comment carries the
/// numpydoc "Attributes" section.
macro_rules! series_record {
    ($(#[$doc:meta])* $py:ident = $name:literal in $module:literal, rows $rows:ident { $($f:ident: $t:ty),* $(,)? }) => {
        $(#[$doc])*
        #[pyclass(name = $name, module = $module, frozen, get_all)]
        pub struct $py {
            $($f: $t,)*
        }

        #[pymethods]
        impl $py {
            fn __repr__(&self, py: Python<'_>) -> String {
                format!("{}(n={})", $name, numpy::PyUntypedArrayMethods::len(self.$rows.bind(py)))
            }
        }
    };
}
pub(crate) use series_record;

/// The `register` function of a binding file: adds, in the order written, each class (`Name`),
/// each `#[pyfunction]` (`fn name`) and each constant (`"NAME" = value`) to the submodule
/// `m`: `register! { QpAllocator, AllocResult, fn t_matrix, "KNOT" = seakeeping::KNOT }`.
macro_rules! register {
    (@add $m:ident;) => {};
    (@add $m:ident; fn $f:ident $(, $($rest:tt)*)?) => {
        $m.add_function(pyo3::wrap_pyfunction!($f, $m)?)?;
        $crate::convert::register!(@add $m; $($($rest)*)?);
    };
    (@add $m:ident; $k:literal = $v:expr $(, $($rest:tt)*)?) => {
        $m.add($k, $v)?;
        $crate::convert::register!(@add $m; $($($rest)*)?);
    };
    (@add $m:ident; $c:ident $(, $($rest:tt)*)?) => {
        $m.add_class::<$c>()?;
        $crate::convert::register!(@add $m; $($($rest)*)?);
    };
    ($($items:tt)*) => {
        pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
            $crate::convert::register!(@add m; $($items)*);
            Ok(())
        }
    };
}
pub(crate) use register;

/// A core value built from constructor arguments that are `Option`s named as its fields (None
/// takes the field of `d`, the core's default): `or_default!(Type from d { a, b; c: expr, h })`
/// is the literal `Type { a: a.unwrap_or(d.a), b: b.unwrap_or(d.b), c: expr, h }` (the fields
/// after `;` written out, shorthand allowed; `..d` may close it), and
/// `or_default!(Type::new from d (a, b))` the call `Type::new(a.unwrap_or(d.a), b.unwrap_or(d.b))`.
macro_rules! or_default {
    ($t:ident from $d:ident { $($f:ident),* , .. $base:ident }) => {
        $t { $($f: $f.unwrap_or($d.$f),)* ..$base }
    };
    ($t:ident from $d:ident { $($f:ident),* $(,)? $(; $($g:ident $(: $e:expr)?),* $(,)?)? }) => {
        $t { $($f: $f.unwrap_or($d.$f),)* $($($g $(: $e)?,)*)? }
    };
    ($($call:ident)::+ from $d:ident ($($f:ident),* $(,)?)) => {
        $($call)::+($($f.unwrap_or($d.$f)),*)
    };
}
pub(crate) use or_default;
