//! Explicit rayon thread pools for batches of independent runs, and the seed of each run.
//!
//! Every batch in the crate (sweeps, studies, campaigns) runs its jobs on a pool built here and
//! collects the results in job order, so its output does not depend on the thread count. Where a
//! batch derives the seed of run `i` from a root seed `r`, it is [`run_seed`]`(r, i)`, the one
//! seed rule of the project: the FDI campaign and the time-domain capability call it here,
//! `marine.sweep` through `marine._core.run_seed`.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::error::{MarineError, Result};

/// Set by [`request_interrupt`], read by [`check_interrupt`].
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Asks every long call of the process to stop: from now on [`check_interrupt`] fails, so each
/// batch stops before its next job and each long run at its next check (every
/// [`INTERRUPT_CHECK_STEPS`] steps), returning [`MarineError::Interrupted`]. The Python binding
/// calls it on Ctrl-C and [`clear_interrupt`] once the call has returned. The flag is one per
/// process, like Ctrl-C itself: calls running at the same time in other threads stop too.
pub fn request_interrupt() {
    INTERRUPT.store(true, Ordering::Relaxed);
}

/// Withdraws [`request_interrupt`].
pub fn clear_interrupt() {
    INTERRUPT.store(false, Ordering::Relaxed);
}

/// Jobs finished and jobs announced by the batches since [`progress_reset`], for a progress display.
static PROGRESS_DONE: AtomicUsize = AtomicUsize::new(0);
static PROGRESS_TOTAL: AtomicUsize = AtomicUsize::new(0);

/// Zeroes the counts of [`progress`] (the Python binding does it at the start of each long call).
pub fn progress_reset() {
    PROGRESS_DONE.store(0, Ordering::Relaxed);
    PROGRESS_TOTAL.store(0, Ordering::Relaxed);
}

/// A batch announces its `jobs` before it starts them.
pub fn progress_expect(jobs: usize) {
    PROGRESS_TOTAL.fetch_add(jobs, Ordering::Relaxed);
}

/// `(jobs finished, jobs announced)` since [`progress_reset`], over every batch of the process
/// (like the interrupt request, one count per process: what a display of the one long call shows).
pub fn progress() -> (usize, usize) {
    (PROGRESS_DONE.load(Ordering::Relaxed), PROGRESS_TOTAL.load(Ordering::Relaxed))
}

/// One job of a batch, started: `Err(Interrupted)` naming `what` once an interrupt is requested
/// ([`check_interrupt`]), else a guard that counts the job as finished in [`progress`] when it
/// is dropped (at the end of the job, whatever it returns).
pub fn job(what: &str) -> Result<JobGuard> {
    check_interrupt(what)?;
    Ok(JobGuard(()))
}

/// Counts its job as finished when dropped ([`job`]).
#[must_use = "the job counts as finished when the guard is dropped"]
pub struct JobGuard(());

impl Drop for JobGuard {
    fn drop(&mut self) {
        PROGRESS_DONE.fetch_add(1, Ordering::Relaxed);
    }
}

/// Steps of a long run between two [`check_interrupt`] calls (a few milliseconds of any run here).
pub const INTERRUPT_CHECK_STEPS: u64 = 4096;

/// [`check_interrupt`] at every [`INTERRUPT_CHECK_STEPS`]-th `step` of a run, `Ok` at the others
/// (a mask and a branch per step).
#[inline]
pub fn check_interrupt_at(step: u64, what: &str) -> Result<()> {
    if step.is_multiple_of(INTERRUPT_CHECK_STEPS) { check_interrupt(what) } else { Ok(()) }
}

/// Units of work (component evaluations, quadrature panels) between two interrupt checks of an
/// [`InterruptCheck`]: well under a millisecond of any loop here.
pub const INTERRUPT_CHECK_WORK: usize = 1 << 18;

/// A countdown to the next [`check_interrupt`] of a loop whose iterations cost `per_step` units
/// of work each (one check per [`INTERRUPT_CHECK_WORK`] units, at least one per iteration): a
/// decrement and a branch per iteration, no division. The first [`InterruptCheck::tick`] checks.
#[derive(Debug, Clone, Copy)]
pub struct InterruptCheck {
    every: u64,
    left: u64,
}

impl InterruptCheck {
    /// For iterations of `per_step` units of work each.
    pub fn per_work(per_step: usize) -> Self {
        Self { every: (INTERRUPT_CHECK_WORK / per_step.max(1)).max(1) as u64, left: 0 }
    }

    /// Counts one iteration; checks at every `every`-th (the first included).
    #[inline]
    pub fn tick(&mut self, what: &str) -> Result<()> {
        if self.left == 0 {
            self.left = self.every - 1;
            check_interrupt(what)
        } else {
            self.left -= 1;
            Ok(())
        }
    }
}

/// `Err(Interrupted)` naming `what` once [`request_interrupt`] has been called, else `Ok`: one
/// relaxed atomic load, cheap enough for every job of a batch and every
/// [`INTERRUPT_CHECK_STEPS`] steps of a run.
#[inline]
pub fn check_interrupt(what: &str) -> Result<()> {
    if INTERRUPT.load(Ordering::Relaxed) { Err(MarineError::Interrupted { what: what.to_string() }) } else { Ok(()) }
}

/// A pool of exactly `threads` worker threads (`threads >= 1`, else a `Config` error naming
/// `threads`).
pub fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    if threads == 0 || threads > crate::caps::MAX_THREADS {
        return Err(MarineError::config(
            "threads",
            threads,
            format!("an integer in [1, {}]", crate::caps::MAX_THREADS),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| MarineError::config("threads", threads, format!("a buildable thread pool ({e})")))
}

/// Seed of run `index` of a batch with root seed `root`: the SplitMix64 finaliser of
/// `root + (index + 1) * 0x9E3779B97F4A7C15` (wrapping), i.e. output `index` of Vigna's SplitMix64
/// generator started at state `root`. A run's seed depends only on `(root, index)`, so any run
/// can be re-run alone.
pub fn run_seed(root: u64, index: u64) -> u64 {
    let mut z = root.wrapping_add(index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    #[test]
    fn run_seed_matches_the_splitmix64_reference_values() {
        // SplitMix64 with state 0 (Vigna's reference): first outputs 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4
        assert_eq!(super::run_seed(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(super::run_seed(0, 1), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn pool_has_the_asked_threads_and_zero_is_an_error() {
        assert_eq!(super::pool(3).unwrap().current_num_threads(), 3);
        assert!(super::pool(0).is_err());
    }
}
