//! Bindings of `marine_core::parallel`: the seed rule of a batch, and Ctrl-C for long calls.

use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use crate::convert::arg;
use marine_core::parallel;
use pyo3::prelude::*;

/// How often a long call looks at Python's signals while it waits.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Stack of the worker thread of [`detach_interruptible`]: that of a main thread (8 MiB).
const WORKER_STACK: usize = 8 << 20;

/// Runs `f` without the GIL on a worker thread while this thread waits and, every
/// [`SIGNAL_POLL`], takes the GIL to run Python's signal handlers. When one raises (Ctrl-C:
/// `KeyboardInterrupt`), the core is asked to stop ([`parallel::request_interrupt`]: batches
/// stop before their next job, runs within `INTERRUPT_CHECK_STEPS` steps), this thread waits
/// for `f` to return, withdraws the request and raises the handler's exception; `f`'s result
/// is dropped. Without it a Ctrl-C waited for the whole call and then surfaced wherever Python
/// code ran next. For calls that can run long (batches, campaigns, studies, long runs): the
/// worker thread costs ~20-50 us, so short calls keep `py.detach`. Off the main thread Python
/// runs no signal handlers, and this only waits.
pub fn detach_interruptible<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    std::thread::scope(|s| {
        let (done_tx, mut done) = mpsc::channel::<()>();
        let worker = std::thread::Builder::new()
            .name("marine-call".into())
            .stack_size(WORKER_STACK)
            .spawn_scoped(s, move || {
                let out = f();
                // the waiting thread may have stopped listening: nothing to report then
                let _ = done_tx.send(());
                out
            })
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("could not start a worker thread: {e}")))?;
        loop {
            // a panic in `f` drops the sender: `Disconnected`, and the join below re-raises it
            let (r, back) = py.detach(move || (done.recv_timeout(SIGNAL_POLL), done));
            done = back;
            if !matches!(r, Err(RecvTimeoutError::Timeout)) {
                break;
            }
            if let Err(e) = py.check_signals() {
                parallel::request_interrupt();
                let joined = py.detach(|| worker.join());
                parallel::clear_interrupt();
                if let Err(panic) = joined {
                    std::panic::resume_unwind(panic);
                }
                return Err(e);
            }
        }
        worker.join().map_err(|panic| std::panic::resume_unwind(panic))
    })
}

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
