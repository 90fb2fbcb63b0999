//! Bindings of `marine_core::parallel`: the seed rule of a batch.

use crate::convert::arg;
use marine_core::parallel;
use pyo3::prelude::*;

/// Seed of run `index` of a batch with root seed `root_seed` (both in [0, 2**64)): the SplitMix64
/// finaliser of `root_seed + (index + 1) * 0x9E3779B97F4A7C15` (wrapping), the one seed rule of
/// `marine.sweep` and the FDI campaign.
#[pyfunction]
fn run_seed(
    #[pyo3(from_py_with = arg::root_seed)] root_seed: u64,
    #[pyo3(from_py_with = arg::index)] index: u64,
) -> u64 {
    parallel::run_seed(root_seed, index)
}

crate::convert::register! {
    fn run_seed
}
