//! Bindings of `marine_core::studies`, the thesis experiments (submodule `marine._core.studies`):
//! one file per core study file (`studies/dp_cs3.rs` binds `marine_core::studies::dp_cs3`).

use pyo3::prelude::*;

pub(crate) mod dp_cs3;
mod dp_fullscale;
pub(crate) mod fdi_campaign;
mod fin_rudder;
mod fin_rudder_batch;
mod rrd_eval;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    dp_cs3::register(m)?;
    dp_fullscale::register(m)?;
    fdi_campaign::register(m)?;
    fin_rudder::register(m)?;
    fin_rudder_batch::register(m)?;
    rrd_eval::register(m)?;
    Ok(())
}
