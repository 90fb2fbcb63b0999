//! Caps on every size a caller controls, checked before anything is allocated.
//!
//! A count from a file or an argument (time steps, samples, wave components x directions,
//! thrusters, runs, seeds, threads) is checked against its cap here, and the buffers that
//! follow user sizes are reserved fallibly ([`zeros`], [`reserve`]): an impossible request is a
//! [`MarineError::Config`] naming the field and the size, never an allocation abort.
//! The caps are listed in README.md ("Caps in the core").

use crate::error::{MarineError, Result};

/// Time steps of one simulated run (`duration / dt`, `n_steps`, `n`).
pub const MAX_STEPS: u64 = 100_000_000;
/// `f64` elements of one buffer or returned array (2^26 = 512 MiB).
pub const MAX_ELEMENTS: usize = 1 << 26;
/// Wave components (frequencies x directions) of one wave field or gust spectrum.
pub const MAX_COMPONENTS: usize = 1_000_000;
/// Thrusters of one vessel or allocation problem.
pub const MAX_THRUSTERS: usize = 64;
/// Runs (cases, seeds, jobs) of one batch.
pub const MAX_RUNS: usize = 1_000_000;
/// Worker threads of one batch.
pub const MAX_THREADS: usize = 256;
/// Highest wave frequency (rad/s) of a synthesised wave field: periods down to 0.063 s, far below
/// any gravity-wave model here; above it the wave number `w^2 / g` of a component overflows.
pub const MAX_WAVE_FREQUENCY: f64 = 100.0;
/// Iterations of any bisection / bracketing loop.
pub const MAX_BISECTIONS: u32 = 200;

/// `n` must be in `1..=max`.
pub fn count(field: &str, n: usize, max: usize) -> Result<usize> {
    if (1..=max).contains(&n) { Ok(n) } else { Err(MarineError::config(field, n, format!("an integer in [1, {max}]"))) }
}

/// `n` must be in `0..=max`.
pub fn at_most(field: &str, n: usize, max: usize) -> Result<usize> {
    if n <= max { Ok(n) } else { Err(MarineError::config(field, n, format!("an integer <= {max}"))) }
}

/// Steps of a run from a float ratio (`duration / dt`): finite, in `[1, MAX_STEPS]`.
pub fn steps(field: &str, ratio: f64) -> Result<usize> {
    let n = ratio.round();
    if n.is_finite() && (1.0..=MAX_STEPS as f64).contains(&n) {
        Ok(n as usize)
    } else {
        Err(MarineError::config(field, ratio, format!("a step count in [1, {MAX_STEPS}] (duration / dt)")))
    }
}

/// Steps `round(duration / h)` of a fixed-step run: `duration` finite, the count in `[1, max]`
/// (the error names `field`, the duration and the bound in steps of `h`).
pub fn steps_of(field: &str, duration: f64, h: f64, max: f64) -> Result<usize> {
    let n = (duration / h).round();
    if duration.is_finite() && (1.0..=max).contains(&n) {
        Ok(n as usize)
    } else {
        Err(MarineError::config(field, duration, format!("between h and {max:e} h (h = {h})")))
    }
}

/// Elements of a `rows x cols` buffer: checked product, at most [`MAX_ELEMENTS`].
pub fn elements(field: &str, rows: usize, cols: usize) -> Result<usize> {
    match rows.checked_mul(cols) {
        Some(n) if n <= MAX_ELEMENTS => Ok(n),
        _ => Err(MarineError::config(
            field,
            format!("{rows} x {cols} values"),
            format!("at most {MAX_ELEMENTS} values in one array"),
        )),
    }
}

/// An empty `Vec` with room for exactly `n` items, reserved fallibly.
pub fn reserve<T>(field: &str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|e| {
        MarineError::config(
            field,
            format!("{n} items of {} bytes", std::mem::size_of::<T>()),
            format!("an allocatable size ({e})"),
        )
    })?;
    Ok(v)
}

/// `n` zeros, reserved fallibly.
pub fn zeros(field: &str, n: usize) -> Result<Vec<f64>> {
    let mut v = reserve(field, n)?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Every value must be finite: the check applied to the outputs of long-running entry points.
pub fn finite_output(context: &str, xs: &[f64]) -> Result<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(MarineError::numerical(context, format!("non-finite output {} at index {i}", xs[i]))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_of_rounds_the_duration_and_refuses_counts_outside_one_to_max() {
        // 10 s at 0.1 s is 100 steps (10 / 0.1 = 99.999... rounds to 100); 0.25 s at 0.1 s rounds to 3
        assert_eq!(steps_of("duration", 10.0, 0.1, 1e6).unwrap(), 100);
        assert_eq!(steps_of("duration", 0.25, 0.1, 1e6).unwrap(), 3);
        assert_eq!(steps_of("duration", 1e6, 1.0, 1e6).unwrap(), 1_000_000);
        // below one step, above the bound, non-finite duration or step: errors naming the field
        for (d, h) in
            [(0.04, 0.1), (1e6 + 1.0, 1.0), (f64::INFINITY, 0.1), (f64::NAN, 0.1), (1.0, f64::NAN), (1.0, 0.0)]
        {
            let e = steps_of("run.duration", d, h, 1e6).unwrap_err().to_string();
            assert!(e.starts_with("run.duration: expected between h and 1e6 h"), "{e}");
        }
    }

    #[test]
    fn impossible_sizes_are_config_errors_not_aborts() {
        // 2^61 f64 = 16 EiB: the reservation fails and says so
        let e = reserve::<f64>("n", 1 << 61).unwrap_err();
        assert!(e.to_string().starts_with("n: expected an allocatable size"), "{e}");
        assert!(elements("out", usize::MAX, 2).is_err());
        assert!(elements("out", 1 << 13, 1 << 13).is_ok());
        assert!(elements("out", (1 << 13) + 1, 1 << 13).is_err());
    }

    #[test]
    fn step_counts_are_bounded_and_finite() {
        assert_eq!(steps("duration", 10.4).unwrap(), 10);
        assert!(steps("duration", f64::NAN).is_err());
        assert!(steps("duration", 1e300).is_err());
        assert!(steps("duration", 0.2).is_err());
        assert!(count("n", 0, 5).is_err());
        assert!(count("n", 6, 5).is_err());
        assert!(finite_output("run", &[1.0, f64::NAN]).unwrap_err().to_string().contains("index 1"));
    }
}
