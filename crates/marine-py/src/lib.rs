//! Python bindings of marine-core, built by maturin into `marine._core`.
//!
//! This crate holds no physics: argument conversion, GIL release (`py.detach`), result
//! conversion and exception mapping only. Each domain registers its functions and classes in
//! its own file (`register`), so that this file lists the domains once.

// pyo3 signatures take arrays by value and return PyResult by convention.
#![allow(clippy::needless_pass_by_value, clippy::unnecessary_wraps)]

use pyo3::prelude::*;

mod convert;
mod errors;

mod alloc;
mod capability;
mod control;
mod course;
mod dpsystem;
mod environment;
mod estimate;
mod fdi;
mod hydro;
mod mathfns;
mod naval;
mod quaternion;
mod rolldamp;
mod rrd;
mod seastate;
mod sim;
mod studies;
mod vessel;
mod wave_filter;
mod weather;

/// Registers `register`'s functions and classes as the submodule `marine._core.<name>`, named
/// after the core module it binds (`marine._core.alloc` binds `marine_core::alloc`). A pyo3
/// submodule is only an attribute, so it also goes into `sys.modules`: `import
/// marine._core.alloc` and `from marine._core.alloc import QpAllocator` then work. Its classes
/// declare `module = "marine._core.<name>"`.
fn add_submodule(
    parent: &Bound<'_, PyModule>,
    name: &str,
    register: fn(&Bound<'_, PyModule>) -> PyResult<()>,
) -> PyResult<()> {
    let py = parent.py();
    let full = format!("marine._core.{name}");
    let sub = PyModule::new(py, &full)?;
    register(&sub)?;
    parent.add(name, &sub)?;
    py.import("sys")?.getattr("modules")?.set_item(&full, &sub)?;
    Ok(())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // physical constants and Table 3.1: one home, the core
    m.add("G", marine_core::G)?;
    m.add("RHO_WATER", marine_core::RHO_WATER)?;
    m.add("RHO_AIR", marine_core::RHO_AIR)?;
    m.add("KNOT", marine_core::seakeeping::KNOT)?;
    m.add("TABLE_3_1_SPEED_KN", marine_core::seakeeping::TABLE_3_1_SPEED_KN.to_vec())?;
    m.add("TABLE_3_1_ZETA", marine_core::seakeeping::TABLE_3_1_ZETA.to_vec())?;
    mathfns::register(m)?;
    environment::register(m)?;
    weather::register(m)?;
    add_submodule(m, "vessel", vessel::register)?;
    add_submodule(m, "sim", sim::register)?;
    dpsystem::register(m)?;
    naval::register(m)?;
    rolldamp::register(m)?;
    rrd::register(m)?;
    estimate::register(m)?;
    control::register(m)?;
    alloc::register(m)?;
    fdi::register(m)?;
    capability::register(m)?;
    // course keeping and navigation (issue 20)
    add_submodule(m, "quaternion", quaternion::register)?;
    wave_filter::register(m)?;
    course::register(m)?;
    seastate::register(m)?;
    // BEM import and the 6-DOF Cummins vessel (issue 18)
    hydro::register(m)?;
    // the thesis experiments (marine_core::studies)
    add_submodule(m, "studies", studies::register)?;
    Ok(())
}
