//! Bindings of `marine_core::studies::fin_rudder_batch` (in `marine._core.studies`): a batch of
//! independent fin/rudder runs and their metrics.

use pyo3::prelude::*;

use crate::convert::arg;
use crate::errors::{IntoPyResult, config_err};

use super::fin_rudder::{PyFinRudderSeries, PyFinRudderSpec, series};

crate::convert::f64_record! {
    /// Metrics of one fin/rudder run over ``[t_on, duration]`` (``BatchMetrics``): ``rsr_phi``,
    /// ``rsr_p`` (%, eq 3.86), ``rms_phi``, ``rms_phi_open`` (rad), ``rms_p``, ``rms_p_open``
    /// (rad/s), ``max_rudder_angle`` (rad), ``max_rudder_rate`` (rad/s), ``max_fin_force`` (N),
    /// ``max_fin_force_rate`` (N/s), ``target_rms_phi`` (rad), ``omega_e`` (rad/s).
    PyFinRudderMetrics = "FinRudderMetrics" in "marine._core.studies" from marine_core::studies::fin_rudder_batch::BatchMetrics {
        rsr_phi, rsr_p, rms_phi, rms_phi_open, rms_p, rms_p_open, max_rudder_angle, max_rudder_rate,
        max_fin_force, max_fin_force_rate, target_rms_phi, omega_e,
    }
}

/// One run of :func:`fin_rudder_batch`: its ``metrics`` and, if recorded, its ``series`` (a
/// :class:`FinRudderSeries`; None otherwise).
#[pyclass(name = "FinRudderRun", module = "marine._core.studies", frozen, get_all)]
pub struct PyFinRudderRun {
    metrics: Py<PyFinRudderMetrics>,
    series: Option<Py<PyFinRudderSeries>>,
}

/// A batch of independent runs (`marine_core::studies::fin_rudder_batch`): one spec per run (one
/// sea state, one angle; `record_every` > 0 records the controlled run), controller and seed per
/// run, on `threads` threads (GIL released). Returns one `FinRudderRun` per run, in order.
#[pyfunction]
fn fin_rudder_batch<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg::specs)] specs: Vec<PyRef<'py, PyFinRudderSpec>>,
    #[pyo3(from_py_with = arg::laws)] laws: Vec<usize>,
    #[pyo3(from_py_with = arg::seeds)] seeds: Vec<u64>,
    #[pyo3(from_py_with = arg::threads)] threads: usize,
) -> PyResult<Vec<PyFinRudderRun>> {
    use marine_core::studies::fin_rudder_batch::{BatchRun, run_batch};
    if laws.len() != specs.len() || seeds.len() != specs.len() {
        return Err(config_err(
            "laws/seeds",
            format!("{} laws, {} seeds", laws.len(), seeds.len()),
            &format!("one per spec ({})", specs.len()),
        ));
    }
    let runs: Vec<BatchRun> = specs
        .iter()
        .zip(laws.iter().zip(&seeds))
        .map(|(c, (&law, &seed))| BatchRun { config: c.inner.clone(), law, seed })
        .collect();
    let outs = crate::parallel::detach_interruptible(py, || run_batch(&runs, threads))?.py()?;
    outs.into_iter()
        .map(|o| {
            let series = o.series.map(|r| series(py, r, None).and_then(|s| Py::new(py, s))).transpose()?;
            Ok(PyFinRudderRun { metrics: Py::new(py, PyFinRudderMetrics::from(&o.metrics))?, series })
        })
        .collect()
}

crate::convert::register! {
    fn fin_rudder_batch, PyFinRudderMetrics, PyFinRudderRun
}
