//! Bindings of `marine_core::parallel`: the seed rule of a batch, and Ctrl-C and the progress
//! display of long calls.

use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Mutex, PoisonError};
use std::time::Duration;

use crate::convert::arg;
use marine_core::parallel;
use pyo3::prelude::*;

/// The progress callback of [`set_progress`] (None: no display).
static PROGRESS: Mutex<Option<Py<PyAny>>> = Mutex::new(None);

/// The callback of [`set_progress`], if any (nothing panics while the lock is held; a poisoned
/// lock still holds a valid slot).
fn progress_callback(py: Python<'_>) -> Option<Py<PyAny>> {
    PROGRESS.lock().unwrap_or_else(PoisonError::into_inner).as_ref().map(|cb| cb.clone_ref(py))
}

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
/// worker thread costs 30-100 us, so short calls keep `py.detach` ([`detach_run`]). Off the main
/// thread Python runs no signal handlers, and this only waits. If no thread can be started, `f`
/// runs here without the GIL, as with `py.detach`.
pub fn detach_interruptible<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    let callback = progress_callback(py);
    parallel::progress_reset();
    let mut shown = (0, 0);
    // the callback sees each new (jobs finished, jobs announced), once the batches announced some
    let mut report = |py: Python<'_>| -> PyResult<()> {
        let now = parallel::progress();
        match &callback {
            Some(cb) if now != shown && now.1 > 0 => {
                shown = now;
                cb.call1(py, now).map(drop)
            }
            _ => Ok(()),
        }
    };
    // `f` waits here until the worker takes it: if no worker starts, this thread still has it
    let slot = Mutex::new(Some(f));
    std::thread::scope(|s| {
        let (done_tx, mut done) = mpsc::channel::<()>();
        let slot = &slot;
        let spawned = std::thread::Builder::new().name("marine-call".into()).stack_size(WORKER_STACK).spawn_scoped(
            s,
            move || {
                let f = slot.lock().unwrap_or_else(PoisonError::into_inner).take();
                let out = f.map(|f| f());
                // the waiting thread may have stopped listening: nothing to report then
                let _ = done_tx.send(());
                out
            },
        );
        let Ok(worker) = spawned else {
            let f = slot.lock().unwrap_or_else(PoisonError::into_inner).take();
            return match f {
                Some(f) => Ok(py.detach(f)),
                None => unreachable!("a worker that did not start took nothing"),
            };
        };
        loop {
            // a panic in `f` drops the sender: `Disconnected`, and the join below re-raises it
            let (r, back) = py.detach(move || (done.recv_timeout(SIGNAL_POLL), done));
            done = back;
            if !matches!(r, Err(RecvTimeoutError::Timeout)) {
                break;
            }
            // a raising progress callback stops the call like Ctrl-C, with its exception
            if let Err(e) = py.check_signals().and_then(|()| report(py)) {
                parallel::request_interrupt();
                let joined = py.detach(|| worker.join());
                parallel::clear_interrupt();
                if let Err(panic) = joined {
                    std::panic::resume_unwind(panic);
                }
                return Err(e);
            }
        }
        let out = match worker.join() {
            Ok(Some(out)) => out,
            Ok(None) => unreachable!("the worker that started took `f`"),
            Err(panic) => std::panic::resume_unwind(panic),
        };
        report(py)?;
        Ok(out)
    })
}

/// Plant steps from which a single run goes through [`detach_interruptible`] (~30 ms of a DP
/// run): its worker thread costs ~30-100 us (the more, the busier the machine), so a shorter run
/// keeps `py.detach`; it ends before a Ctrl-C would matter.
pub const INTERRUPTIBLE_STEPS: f64 = 1e5;

/// [`detach_interruptible`] for a run of at least [`INTERRUPTIBLE_STEPS`] `steps`, else `py.detach`.
pub fn detach_run<T, F>(py: Python<'_>, steps: f64, f: F) -> PyResult<T>
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    detach_if(py, steps >= INTERRUPTIBLE_STEPS, f)
}

/// Component evaluations (samples x wave components x DOFs, lags x components) from which a
/// wave-synthesis call goes through [`detach_interruptible`]: 3-50 ms of the cheapest (phasor
/// recurrence, ~3 ns each) to the dearest (exact `sin_cos`, ~50 ns) loops.
pub const INTERRUPTIBLE_WORK: f64 = 1e7;

/// [`detach_interruptible`] for a wave-synthesis call of at least [`INTERRUPTIBLE_WORK`]
/// component evaluations `work`, else `py.detach`.
pub fn detach_work<T, F>(py: Python<'_>, work: f64, f: F) -> PyResult<T>
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    detach_if(py, work >= INTERRUPTIBLE_WORK, f)
}

/// [`detach_interruptible`] when `long`, else `py.detach`.
pub fn detach_if<T, F>(py: Python<'_>, long: bool, f: F) -> PyResult<T>
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    if long { detach_interruptible(py, f) } else { Ok(py.detach(f)) }
}

/// Sets (or with None clears) the progress display of long calls: ``callback(done, total)``
/// with the jobs finished and announced by the batches of the call in progress (FDI campaign
/// and calibration runs, DP and fin/rudder batches, studies, capability polars, autopilot
/// batches), called from the calling thread at most every 20 ms while the call runs and once at
/// its end, only when the counts changed. An exception it raises stops the call (like Ctrl-C)
/// and propagates. ``marine.progress.report`` is the context manager around it.
#[pyfunction]
#[pyo3(signature = (callback))]
fn set_progress(callback: Option<Bound<'_, PyAny>>) -> PyResult<()> {
    if let Some(cb) = &callback
        && !cb.is_callable()
    {
        return Err(crate::errors::config_err(
            "callback",
            "a non-callable object",
            "a callable f(done, total) or None",
        ));
    }
    *PROGRESS.lock().unwrap_or_else(PoisonError::into_inner) = callback.map(Bound::unbind);
    Ok(())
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
    fn run_seed, fn set_progress
}
