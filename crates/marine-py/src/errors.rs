//! Mapping of [`marine_core::MarineError`] onto the Python hierarchy in `marine.errors`.

use marine_core::error::{ErrorKind, MarineError};
use pyo3::PyErr;

pyo3::import_exception!(marine.errors, ConfigError);
pyo3::import_exception!(marine.errors, NumericalError);
pyo3::import_exception!(marine.errors, SolverError);

/// Converts a core error into the matching `marine` exception (orphan rule: a local helper).
pub fn to_py_err(e: MarineError) -> PyErr {
    let msg = e.to_string();
    match e.kind() {
        ErrorKind::Config => ConfigError::new_err(msg),
        ErrorKind::Numerical => NumericalError::new_err(msg),
        ErrorKind::Solver => SolverError::new_err(msg),
        ErrorKind::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(msg),
    }
}

/// A `marine.ConfigError` raised from the binding layer itself (argument shape checks).
pub fn config_err(field: &str, value: impl std::fmt::Display, expected: &str) -> PyErr {
    to_py_err(MarineError::config(field, value, expected))
}

/// Extension trait: `result.py()?` maps a core `Result` to `PyResult`.
pub trait IntoPyResult<T> {
    /// Maps the error with [`to_py_err`].
    fn py(self) -> pyo3::PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, MarineError> {
    fn py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py_err)
    }
}
