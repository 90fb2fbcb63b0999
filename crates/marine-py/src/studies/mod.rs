//! Bindings of `marine_core::studies`, the thesis experiments (submodule `marine._core.studies`):
//! one file per core study file (`studies/dp_cs3.rs` binds `marine_core::studies::dp_cs3`).

use pyo3::prelude::*;

pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
