//! Discrete-time LTI controllers for rudder roll damping (thesis Sec 3.1.5-3.1.8).
//!
//! The controllers are designed in Python (IMC, OPT-RRD, LQG; `marine.rrd`) as continuous-time
//! state-space models `x_c' = A x_c + B y`, `u = C x_c + D y` (y = measured roll angle or rate,
//! rad or rad/s; u = rudder command, rad). [`DiscreteLti`] discretises one at the sampling time
//! `ts` (zero-order hold or Tustin) and evaluates it once per sample without allocating, for the
//! closed-loop nonlinear simulation.

use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut};

use crate::error::{MarineError, Result, check};

/// Continuous-to-discrete mapping of [`DiscreteLti::from_continuous`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretisation {
    /// Zero-order hold on the input (the default): `A_d = exp(A ts)`, `B_d = int_0^ts exp(A s) ds B`, `C_d = C`, `D_d = D`.
    #[default]
    Zoh,
    /// Tustin (bilinear, `s = 2/ts (z - 1)/(z + 1)`), in the state-space form of
    /// `scipy.signal.cont2discrete(method = "bilinear")`: with `M = I - A ts/2`,
    /// `A_d = M^-1 (I + A ts/2)`, `B_d = M^-1 B ts`, `C_d = C M^-1`, `D_d = D + C B_d / 2`.
    Tustin,
}

impl Discretisation {
    /// Parses `"zoh"` or `"tustin"` (also `"bilinear"`).
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "zoh" => Ok(Self::Zoh),
            "tustin" | "bilinear" => Ok(Self::Tustin),
            other => Err(MarineError::config("method", other, "'zoh' or 'tustin'")),
        }
    }
}

/// A discrete-time LTI system `x[k+1] = A_d x[k] + B_d y[k]`, `u[k] = C_d x[k] + D_d y[k]`.
///
/// Sizes: `n` states, `n_in` inputs (measurements y), `n_out` outputs (commands u). The state
/// starts at zero. [`DiscreteLti::step_into`] and [`DiscreteLti::step_siso`] allocate nothing.
#[derive(Debug, Clone)]
#[allow(non_snake_case)]
pub struct DiscreteLti {
    ad: DMatrix<f64>,
    bd: DMatrix<f64>,
    cd: DMatrix<f64>,
    dd: DMatrix<f64>,
    ts: f64,
    x: DVector<f64>,
    x_next: DVector<f64>,
}

fn check_finite(field: &str, m: &DMatrix<f64>) -> Result<()> {
    if let Some(k) = m.iter().position(|v| !v.is_finite()) {
        let r = m.nrows().max(1);
        return Err(MarineError::config(format!("{field}[{}, {}]", k % r, k / r), m[k], "a finite number"));
    }
    Ok(())
}

#[allow(non_snake_case)]
fn check_shapes(A: &DMatrix<f64>, B: &DMatrix<f64>, C: &DMatrix<f64>, D: &DMatrix<f64>) -> Result<()> {
    let n = A.nrows();
    if A.ncols() != n {
        return Err(MarineError::config("A", format!("{}x{}", A.nrows(), A.ncols()), "a square matrix"));
    }
    let (n_in, n_out) = (B.ncols(), C.nrows());
    if B.nrows() != n || n_in == 0 {
        return Err(MarineError::config("B", format!("{}x{}", B.nrows(), B.ncols()), format!("{n} rows, >= 1 column")));
    }
    if C.ncols() != n || n_out == 0 {
        return Err(MarineError::config("C", format!("{}x{}", C.nrows(), C.ncols()), format!(">= 1 row, {n} columns")));
    }
    if D.shape() != (n_out, n_in) {
        return Err(MarineError::config("D", format!("{}x{}", D.nrows(), D.ncols()), format!("{n_out}x{n_in}")));
    }
    for (name, m) in [("A", A), ("B", B), ("C", C), ("D", D)] {
        check_finite(name, m)?;
    }
    Ok(())
}

impl DiscreteLti {
    /// Wraps given discrete matrices (sampling time `ts`, s) after checking shapes and finiteness.
    #[allow(non_snake_case)]
    pub fn new(Ad: DMatrix<f64>, Bd: DMatrix<f64>, Cd: DMatrix<f64>, Dd: DMatrix<f64>, ts: f64) -> Result<Self> {
        check_shapes(&Ad, &Bd, &Cd, &Dd)?;
        check::positive("ts", ts)?;
        let n = Ad.nrows();
        Ok(Self { ad: Ad, bd: Bd, cd: Cd, dd: Dd, ts, x: DVector::zeros(n), x_next: DVector::zeros(n) })
    }

    /// Discretises the continuous system `(A, B, C, D)` at `ts` (s) with `method`.
    ///
    /// Errors: shapes/values ([`MarineError::Config`]); Tustin with `I - A ts/2` singular (an
    /// eigenvalue of A at `2/ts`) or a non-finite ZOH exponential ([`MarineError::Numerical`]).
    #[allow(non_snake_case)]
    pub fn from_continuous(
        A: &DMatrix<f64>,
        B: &DMatrix<f64>,
        C: &DMatrix<f64>,
        D: &DMatrix<f64>,
        ts: f64,
        method: Discretisation,
    ) -> Result<Self> {
        check_shapes(A, B, C, D)?;
        check::positive("ts", ts)?;
        let n = A.nrows();
        match method {
            Discretisation::Zoh => {
                let (ad, bd) = crate::math::zoh(A, B, ts)?;
                Self::new(ad, bd, C.clone(), D.clone(), ts)
            }
            Discretisation::Tustin => {
                let eye = DMatrix::<f64>::identity(n, n);
                let m = &eye - A * (0.5 * ts);
                let lu = m.clone().lu();
                let singular = || {
                    MarineError::numerical(
                        "DiscreteLti::from_continuous",
                        format!("I - A ts/2 is singular (ts = {ts}): A has an eigenvalue at 2/ts = {}", 2.0 / ts),
                    )
                };
                let ad = lu.solve(&(&eye + A * (0.5 * ts))).ok_or_else(singular)?;
                let bd = lu.solve(&(B * ts)).ok_or_else(singular)?;
                let cd_t = m.transpose().lu().solve(&C.transpose()).ok_or_else(singular)?;
                let cd = cd_t.transpose();
                let dd = D + (C * &bd) * 0.5;
                Self::new(ad, bd, cd, dd, ts)
            }
        }
    }

    /// One sample: writes `u[k] = C_d x[k] + D_d y[k]` into `u`, then advances `x`.
    ///
    /// `y` must have `n_in` finite entries and `u` room for `n_out`; otherwise a
    /// [`MarineError::Config`] and the state is unchanged. Allocation-free.
    pub fn step_into(&mut self, y: &[f64], u: &mut [f64]) -> Result<()> {
        let (n_in, n_out) = (self.bd.ncols(), self.cd.nrows());
        if y.len() != n_in {
            return Err(MarineError::config("y", format!("length {}", y.len()), format!("length {n_in}")));
        }
        if u.len() != n_out {
            return Err(MarineError::config("u", format!("length {}", u.len()), format!("length {n_out}")));
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(MarineError::config(format!("y[{i}]"), y[i], "a finite number"));
        }
        let yv = DVectorView::from_slice(y, n_in);
        let mut uv = DVectorViewMut::from_slice(u, n_out);
        uv.gemv(1.0, &self.cd, &self.x, 0.0);
        uv.gemv(1.0, &self.dd, &yv, 1.0);
        self.x_next.gemv(1.0, &self.ad, &self.x, 0.0);
        self.x_next.gemv(1.0, &self.bd, &yv, 1.0);
        std::mem::swap(&mut self.x, &mut self.x_next);
        Ok(())
    }

    /// SISO sample `u = step(y)`; errors if the system is not 1-input 1-output or `y` is not finite.
    pub fn step_siso(&mut self, y: f64) -> Result<f64> {
        let mut u = [0.0];
        self.step_into(&[y], &mut u)?;
        Ok(u[0])
    }

    /// Resets the state to zero.
    pub fn reset(&mut self) {
        self.x.fill(0.0);
    }

    /// Sets the state (length `n`).
    pub fn set_state(&mut self, x: &[f64]) -> Result<()> {
        if x.len() != self.x.len() || x.iter().any(|v| !v.is_finite()) {
            return Err(MarineError::config("x", format!("{x:?}"), format!("{} finite numbers", self.x.len())));
        }
        self.x.copy_from_slice(x);
        Ok(())
    }

    /// Current state `x[k]`.
    #[must_use]
    pub fn state(&self) -> &[f64] {
        self.x.as_slice()
    }

    /// Sampling time, s.
    #[must_use]
    pub fn ts(&self) -> f64 {
        self.ts
    }

    /// Discrete matrices `(A_d, B_d, C_d, D_d)`.
    #[must_use]
    pub fn matrices(&self) -> (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>) {
        (&self.ad, &self.bd, &self.cd, &self.dd)
    }

    /// (states, inputs, outputs).
    #[must_use]
    pub fn dims(&self) -> (usize, usize, usize) {
        (self.ad.nrows(), self.bd.ncols(), self.cd.nrows())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn first_order() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        // 1/(s + 2): x' = -2 x + y, u = x
        (
            DMatrix::from_element(1, 1, -2.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        )
    }

    #[test]
    fn zoh_first_order_closed_form() {
        let (a, b, c, d) = first_order();
        let h = 0.1;
        let sys = DiscreteLti::from_continuous(&a, &b, &c, &d, h, Discretisation::Zoh).unwrap();
        let (ad, bd, _, _) = sys.matrices();
        assert_relative_eq!(ad[(0, 0)], (-2.0 * h).exp(), epsilon = 1e-14);
        assert_relative_eq!(bd[(0, 0)], (1.0 - (-2.0 * h).exp()) / 2.0, epsilon = 1e-14);
    }

    #[test]
    fn zoh_step_response_is_exact_at_the_samples() {
        let (a, b, c, d) = first_order();
        let h = 0.05;
        let mut sys = DiscreteLti::from_continuous(&a, &b, &c, &d, h, Discretisation::Zoh).unwrap();
        for k in 0..200 {
            let u = sys.step_siso(1.0).unwrap();
            let t = f64::from(k) * h;
            assert_relative_eq!(u, 0.5 * (1.0 - (-2.0 * t).exp()), epsilon = 1e-12);
        }
    }

    #[test]
    fn tustin_first_order_closed_form() {
        let (a, b, c, d) = first_order();
        let h = 0.1;
        let sys = DiscreteLti::from_continuous(&a, &b, &c, &d, h, Discretisation::Tustin).unwrap();
        let (ad, bd, cd, dd) = sys.matrices();
        let m = 1.0 + h; // 1 - a h/2 with a = -2
        assert_relative_eq!(ad[(0, 0)], (1.0 - h) / m, epsilon = 1e-15);
        assert_relative_eq!(bd[(0, 0)], h / m, epsilon = 1e-15);
        assert_relative_eq!(cd[(0, 0)], 1.0 / m, epsilon = 1e-15);
        assert_relative_eq!(dd[(0, 0)], 0.5 * h / m, epsilon = 1e-15);
        // DC gain preserved: (C_d (I - A_d)^-1 B_d + D_d) = 1/2
        let dc = cd[(0, 0)] * bd[(0, 0)] / (1.0 - ad[(0, 0)]) + dd[(0, 0)];
        assert_relative_eq!(dc, 0.5, epsilon = 1e-14);
    }

    #[test]
    fn step_into_mimo_matches_the_recursion() {
        let a = DMatrix::from_row_slice(2, 2, &[0.9, 0.1, -0.2, 0.8]);
        let b = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.5, 1.0]);
        let c = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
        let d = DMatrix::from_row_slice(1, 2, &[0.1, 0.2]);
        let mut sys = DiscreteLti::new(a.clone(), b.clone(), c.clone(), d.clone(), 0.1).unwrap();
        let mut x = DVector::<f64>::zeros(2);
        let mut u = [0.0];
        for k in 0..20 {
            let kf = f64::from(k);
            let y = [kf.sin(), (0.3 * kf).cos()];
            let yv = DVector::from_column_slice(&y);
            let u_ref = (&c * &x + &d * &yv)[0];
            x = &a * &x + &b * &yv;
            sys.step_into(&y, &mut u).unwrap();
            assert_relative_eq!(u[0], u_ref, epsilon = 1e-14);
        }
        assert_relative_eq!(sys.state()[0], x[0], epsilon = 1e-14);
        sys.reset();
        assert!(sys.state().iter().all(|v| *v == 0.0));
    }

    #[test]
    fn bad_input_is_a_config_error() {
        let (a, b, c, d) = first_order();
        assert!(matches!(
            DiscreteLti::from_continuous(&a, &b, &c, &d, 0.0, Discretisation::Zoh),
            Err(MarineError::Config { .. })
        ));
        let d_bad = DMatrix::zeros(2, 1);
        assert!(DiscreteLti::from_continuous(&a, &b, &c, &d_bad, 0.1, Discretisation::Zoh).is_err());
        let mut sys = DiscreteLti::from_continuous(&a, &b, &c, &d, 0.1, Discretisation::Zoh).unwrap();
        assert!(matches!(sys.step_siso(f64::NAN), Err(MarineError::Config { .. })));
        assert!(sys.step_into(&[1.0, 2.0], &mut [0.0]).is_err());
        assert!(Discretisation::parse("euler").is_err());
        assert_eq!(Discretisation::parse("bilinear").unwrap(), Discretisation::Tustin);
    }

    #[test]
    fn tustin_singular_is_numerical() {
        // eigenvalue of A at 2/ts
        let a = DMatrix::from_element(1, 1, 20.0);
        let (_, b, c, d) = first_order();
        let r = DiscreteLti::from_continuous(&a, &b, &c, &d, 0.1, Discretisation::Tustin);
        assert!(matches!(r, Err(MarineError::Numerical { .. })));
    }
}
