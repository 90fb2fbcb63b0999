//! Error type of marine-core.
//!
//! Three families, mapped one-to-one onto the Python hierarchy of `marine.errors`:
//!
//! * [`MarineError::Config`]: an input violates its contract (bad value, wrong shape). The
//!   message names the field, the value received and what was expected.
//! * [`MarineError::Numerical`]: a numerical failure (non-positive-definite covariance,
//!   singular matrix, non-finite state). Carries the numbers that show it.
//! * [`MarineError::Solver`]: an iterative solver (QP, root finder) did not converge.
//!
//! Modules may keep richer local enums and convert them with `From` into one of these
//! families; what reaches Python is always one of the three, or [`MarineError::Interrupted`]
//! (Python's `KeyboardInterrupt`) when a long call was stopped by Ctrl-C.

use std::fmt;

/// Result alias used across marine-core.
pub type Result<T> = std::result::Result<T, MarineError>;

/// The error type of marine-core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MarineError {
    /// Invalid input: `field` got `value`, but `expected` holds.
    #[error("{field}: expected {expected}, got {value}")]
    Config {
        /// Dotted name of the offending parameter (`wave.hs`, `thrusters[2].f_max`).
        field: String,
        /// The received value, formatted.
        value: String,
        /// What the value must satisfy.
        expected: String,
    },
    /// Numerical failure, with the numbers that show it.
    #[error("numerical failure in {context}: {detail}")]
    Numerical {
        /// Where it happened (`ekf.update`, `dtvsc.zoh`).
        context: String,
        /// The numbers (eigenvalue, pivot, condition estimate).
        detail: String,
    },
    /// An iterative solver did not reach a solution.
    #[error("{solver} ended with status {status} after {iterations} iterations: {detail}")]
    Solver {
        /// Solver name (`clarabel`, `bisection`).
        solver: String,
        /// Final status reported by the solver.
        status: String,
        /// Iterations used.
        iterations: u32,
        /// Residuals or other numbers.
        detail: String,
    },
    /// A long call stopped before its end because an interrupt was requested
    /// ([`crate::parallel::request_interrupt`]; the Python binding requests one on Ctrl-C).
    #[error("interrupted: {what}")]
    Interrupted {
        /// What was stopped, and where (`fdi campaign: run 12`).
        what: String,
    },
}

impl MarineError {
    /// A configuration error: `field` got `value`, expected `expected`.
    pub fn config(field: impl Into<String>, value: impl fmt::Display, expected: impl Into<String>) -> Self {
        Self::Config { field: field.into(), value: compact_number(value.to_string()), expected: expected.into() }
    }

    /// A numerical error in `context` with `detail`.
    pub fn numerical(context: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::Numerical { context: context.into(), detail: compact_number(detail.into()) }
    }

    /// A solver error.
    pub fn solver(
        solver: impl Into<String>,
        status: impl Into<String>,
        iterations: u32,
        detail: impl Into<String>,
    ) -> Self {
        Self::Solver { solver: solver.into(), status: status.into(), iterations, detail: detail.into() }
    }

    /// The same error with `prefix` put in front of its field (config), context (numerical) or
    /// detail (solver), e.g. to say which run of a batch failed.
    #[must_use]
    pub fn context(self, prefix: &str) -> Self {
        match self {
            Self::Config { field, value, expected } => {
                Self::Config { field: format!("{prefix}: {field}"), value, expected }
            }
            Self::Numerical { context, detail } => Self::Numerical { context: format!("{prefix}: {context}"), detail },
            Self::Solver { solver, status, iterations, detail } => {
                Self::Solver { solver, status, iterations, detail: format!("{prefix}: {detail}") }
            }
            Self::Interrupted { what } => Self::Interrupted { what: format!("{prefix}: {what}") },
        }
    }

    /// Family of the error, for mapping to exception classes.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Config { .. } => ErrorKind::Config,
            Self::Numerical { .. } => ErrorKind::Numerical,
            Self::Solver { .. } => ErrorKind::Solver,
            Self::Interrupted { .. } => ErrorKind::Interrupted,
        }
    }
}

/// Numbers that `Display` wrote out digit by digit (`1e300` as 301 digits, `1e-300` as 300
/// zeros), alone or within a text (`"1e-300 vs transpose 2e-300"`, a `Vec` of them), in
/// scientific notation instead; all other text unchanged. A number is a run of digits, signs,
/// points and exponent letters longer than 24 characters that parses as a finite `f64`.
fn compact_number(text: String) -> String {
    const LONG: usize = 24;
    if text.len() <= LONG {
        return text;
    }
    let numeric = |c: char| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E');
    let mut out = String::with_capacity(text.len().min(256));
    let mut rest = text.as_str();
    while let Some(start) = rest.find(numeric) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let end = tail.find(|c: char| !numeric(c)).unwrap_or(tail.len());
        let token = &tail[..end];
        match token.parse::<f64>() {
            Ok(x) if token.len() > LONG && x.is_finite() => {
                // writing into a String cannot fail
                let _ = fmt::Write::write_fmt(&mut out, format_args!("{x:e}"));
            }
            _ => out.push_str(token),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Error family (one Python exception class each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// `marine.ConfigError`
    Config,
    /// `marine.NumericalError`
    Numerical,
    /// `marine.SolverError`
    Solver,
    /// Python's `KeyboardInterrupt`
    Interrupted,
}

/// Validation helpers: each returns a [`MarineError::Config`] naming the field.
pub mod check {
    use super::{MarineError, Result};

    /// `name` must be one of the names of `choices`: its value, or a config error on `field`
    /// listing the names (`'a', 'b' or 'c'`). The one parser of the string-named options.
    pub fn one_of<T: Copy>(field: &str, name: &str, choices: &[(&str, T)]) -> Result<T> {
        if let Some(&(_, v)) = choices.iter().find(|(n, _)| *n == name) {
            return Ok(v);
        }
        let names: Vec<String> = choices.iter().map(|(n, _)| format!("'{n}'")).collect();
        let expected = match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.concat(),
        };
        Err(MarineError::config(field, name, expected))
    }

    /// `x` must be finite.
    pub fn finite(field: &str, x: f64) -> Result<f64> {
        if x.is_finite() { Ok(x) } else { Err(MarineError::config(field, x, "a finite number")) }
    }

    /// `x` must be finite and > 0.
    pub fn positive(field: &str, x: f64) -> Result<f64> {
        if x.is_finite() && x > 0.0 { Ok(x) } else { Err(MarineError::config(field, x, "a finite number > 0")) }
    }

    /// `x` must be finite and >= 0.
    pub fn non_negative(field: &str, x: f64) -> Result<f64> {
        if x.is_finite() && x >= 0.0 { Ok(x) } else { Err(MarineError::config(field, x, "a finite number >= 0")) }
    }

    /// `x` must lie in the closed interval `[lo, hi]`.
    pub fn in_range(field: &str, x: f64, lo: f64, hi: f64) -> Result<f64> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(x)
        } else {
            Err(MarineError::config(field, x, format!("a finite number in [{lo}, {hi}]")))
        }
    }

    /// Every entry of `xs` must be finite.
    #[inline]
    pub fn all_finite(field: &str, xs: &[f64]) -> Result<()> {
        // inlined test, out-of-line error: the per-step input checks of the controllers cost
        // ~40 instructions per call as a call returning the error enum (15 calls per PID step)
        if xs.iter().all(|x| x.is_finite()) { Ok(()) } else { not_all_finite(field, xs) }
    }

    #[cold]
    #[inline(never)]
    fn not_all_finite(field: &str, xs: &[f64]) -> Result<()> {
        match xs.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => Err(MarineError::config(format!("{field}[{i}]"), xs[i], "a finite number")),
        }
    }

    /// `xs` must have length `n`.
    pub fn len(field: &str, got: usize, n: usize) -> Result<()> {
        if got == n { Ok(()) } else { Err(MarineError::config(field, format!("length {got}"), format!("length {n}"))) }
    }

    /// `xs` must be strictly increasing.
    pub fn increasing(field: &str, xs: &[f64]) -> Result<()> {
        all_finite(field, xs)?;
        match xs.windows(2).position(|w| w[1] <= w[0]) {
            None => Ok(()),
            Some(i) => Err(MarineError::config(
                format!("{field}[{}]", i + 1),
                xs[i + 1],
                format!("strictly increasing values (previous entry {})", xs[i]),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_of_names_the_choices() {
        let c = [("a", 1), ("b", 2), ("c", 3)];
        assert_eq!(check::one_of("f", "b", &c).unwrap(), 2);
        let e = check::one_of("f", "d", &c).unwrap_err().to_string();
        assert!(e.contains("'a', 'b' or 'c'") && e.contains('d') && e.contains('f'), "{e}");
        let e2 = check::one_of("f", "x", &c[..2]).unwrap_err().to_string();
        assert!(e2.contains("'a' or 'b'"), "{e2}");
    }

    #[test]
    fn config_message_names_field_value_expectation() {
        let e = check::positive("wave.hs", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "wave.hs: expected a finite number > 0, got -1");
        assert_eq!(e.kind(), ErrorKind::Config);
    }

    #[test]
    fn nan_is_rejected() {
        assert!(check::finite("x", f64::NAN).is_err());
        assert!(check::non_negative("x", f64::INFINITY).is_err());
        assert!(check::in_range("x", 0.5, 0.0, 1.0).is_ok());
    }

    #[test]
    fn huge_and_tiny_values_are_written_compactly() {
        let e = check::in_range("wave.hs", 1e300, 0.0, 30.0).unwrap_err();
        assert!(e.to_string().ends_with("got 1e300"), "{e}");
        let e = check::positive("dt", -1e-300).unwrap_err();
        assert!(e.to_string().ends_with("got -1e-300"), "{e}");
        // ordinary numbers and non-numeric values keep their Display form
        assert!(check::positive("x", -2.5).unwrap_err().to_string().ends_with("got -2.5"));
        let long_text = "a value that is not a number but is long";
        assert!(MarineError::config("f", long_text, "x").to_string().ends_with(long_text));
        // numbers inside a text, and a numerical error's detail
        let pair = format!("{} vs transpose {}", 1e-300_f64, -2.5e-301_f64);
        assert_eq!(compact_number(pair), "1e-300 vs transpose -2.5e-301");
        let list = format!("{:?}", [1e300_f64, 0.5, 3e-299]);
        assert_eq!(compact_number(list.clone()), list, "Debug already writes extremes compactly");
        let e = MarineError::numerical("run", format!("state {} at t = 1.5 s", 7e250_f64));
        assert!(e.to_string().ends_with("state 7e250 at t = 1.5 s"), "{e}");
        // a long run of digits that is no number stays as it is
        assert_eq!(compact_number("1-2-3-4-5-6-7-8-9-10-11-12-13".into()), "1-2-3-4-5-6-7-8-9-10-11-12-13");
        // the parsed value is the same number: no information is lost
        assert_eq!(
            compact_number((1.234_567_890_123_456_7e200_f64).to_string()).parse::<f64>().unwrap(),
            1.234_567_890_123_456_7e200
        );
    }

    #[test]
    fn increasing_names_the_index() {
        let e = check::increasing("omega", &[0.1, 0.2, 0.2]).unwrap_err();
        assert!(e.to_string().starts_with("omega[2]:"), "{e}");
    }
}
