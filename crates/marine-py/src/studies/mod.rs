//! Bindings of `marine_core::studies`, the thesis experiments (submodule `marine._core.studies`):
//! one file per core study file (`studies/dp_cs3.rs` binds `marine_core::studies::dp_cs3`).

use pyo3::prelude::*;

pub(crate) mod dp_cs3;
mod dp_fullscale;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    dp_cs3::register(m)?;
    dp_fullscale::register(m)?;
    Ok(())
}
