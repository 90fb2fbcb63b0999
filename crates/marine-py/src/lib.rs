//! Python bindings of marine-core, built by maturin into `marine._core`.
//!
//! This crate holds no physics: argument conversion, GIL release (`py.detach`), result
//! conversion and exception mapping only. Each domain registers its functions and classes in
//! its own file (`register`), so that this file lists the domains once.

// pyo3 signatures take arrays by value and return PyResult by convention.
#![allow(clippy::needless_pass_by_value, clippy::unnecessary_wraps)]
// Arguments and fields keep their Python (thesis) names: `M`, `D`, `A`, `Qc`.
#![allow(non_snake_case)]

use pyo3::prelude::*;

/// The extension's allocator (docs/decisions/performance.md, "Allocator").
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod convert;
mod errors;

mod alloc;
mod capability;
mod control;
mod course;
mod current;
mod disturbance;
mod dpsystem;
mod estimate;
mod fdi;
mod hydro;
mod integrate;
mod kinematics;
mod math;
mod naval;
mod parallel;
mod quaternion;
mod rolldamp;
mod rrd;
mod seakeeping;
mod sim;
mod studies;
mod vessel;
mod waves;
mod wind;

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
    // rust-numpy loads NumPy's C API and its borrow-checking capsule on first use, running Python
    // code, and panics if that fails: a Ctrl-C pending when the first array of the process was made
    // (after a long run) became a PanicException. Load both here, at import.
    drop(numpy::PyArrayMethods::readonly(&numpy::PyArray1::<f64>::zeros(m.py(), [0], false)));
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // physical constants: one home, the core
    m.add("G", marine_core::G)?;
    m.add("RHO_WATER", marine_core::RHO_WATER)?;
    m.add("RHO_AIR", marine_core::RHO_AIR)?;
    add_submodule(m, "math", math::register)?;
    add_submodule(m, "kinematics", kinematics::register)?;
    add_submodule(m, "integrate", integrate::register)?;
    add_submodule(m, "parallel", parallel::register)?;
    add_submodule(m, "waves", waves::register)?;
    add_submodule(m, "wind", wind::register)?;
    add_submodule(m, "current", current::register)?;
    add_submodule(m, "disturbance", disturbance::register)?;
    add_submodule(m, "seakeeping", seakeeping::register)?;
    add_submodule(m, "vessel", vessel::register)?;
    add_submodule(m, "sim", sim::register)?;
    add_submodule(m, "dpsystem", dpsystem::register)?;
    add_submodule(m, "naval", naval::register)?;
    add_submodule(m, "rolldamp", rolldamp::register)?;
    add_submodule(m, "rrd", rrd::register)?;
    add_submodule(m, "estimate", estimate::register)?;
    add_submodule(m, "control", control::register)?;
    add_submodule(m, "alloc", alloc::register)?;
    add_submodule(m, "fdi", fdi::register)?;
    add_submodule(m, "capability", capability::register)?;
    // course keeping and navigation (issue 20)
    add_submodule(m, "quaternion", quaternion::register)?;
    add_submodule(m, "course", course::register)?;
    // BEM import and the 6-DOF Cummins vessel (issue 18)
    add_submodule(m, "hydro", hydro::register)?;
    // the thesis experiments (marine_core::studies)
    add_submodule(m, "studies", studies::register)?;
    Ok(())
}
