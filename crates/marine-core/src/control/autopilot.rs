//! Heading autopilot blocks on the Nomoto model (Fossen 2021 Ch. 15-16; Nomoto 1957):
//! the first-order Nomoto model, a third-order heading reference model with rate and
//! acceleration limits, and a PID heading autopilot with reference feed-forward.
//!
//! Nomoto: `T r' + r = K delta` (K in 1/s, signed: negative when a positive rudder angle turns
//! the ship to port, as for the naval vessel of [`crate::naval`]); the gains below divide by `K`,
//! so either sign works.
//!
//! Reference model (Fossen 2021 Sec 12.1.1, eq. 12.11 with the saturations of Fig. 12.4):
//! `psi_d''' + (2 zeta + 1) w psi_d'' + (2 zeta + 1) w^2 psi_d' + w^3 psi_d = w^3 psi_ref`,
//! `|r_d| <= r_max`, `|a_d| <= a_max`.
//!
//! PID (Fossen 2021 Sec 15.3 "PID heading autopilot with reference feed-forward"):
//! `delta_c = (T a_d + r_d)/K - K_p psi~ - K_d r~ - K_i int psi~`, `psi~ = ssa(psi - psi_d)`,
//! `r~ = r - r_d`. On the Nomoto model the error obeys
//! `T psi~''' + (1 + K K_d) psi~'' + K K_p psi~' + K K_i psi~ = 0`; [`PidHeadingGains::pole_placement`]
//! puts its roots exactly at `(s^2 + 2 zeta w_n s + w_n^2)(s + w_n/10)` (Fossen's rule of thumb
//! `K_p = T w_n^2/K`, `K_d = (2 zeta w_n T - 1)/K`, `K_i = w_n K_p/10` is its approximation).

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::{MarineError, Result, check};
use crate::math::{ssa, zoh};

/// First-order Nomoto model `T r' + r = K delta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nomoto {
    /// Gain K (1/s; non-zero, signed).
    pub k: f64,
    /// Time constant T (s, > 0).
    pub t: f64,
}

impl Nomoto {
    /// Validated constructor.
    pub fn new(k: f64, t: f64) -> Result<Self> {
        check::finite("nomoto.k", k)?;
        if k == 0.0 {
            return Err(MarineError::config("nomoto.k", k, "a non-zero gain (1/s)"));
        }
        check::positive("nomoto.t", t)?;
        Ok(Self { k, t })
    }

    /// Exact step of `(psi, r)` over `h` with `delta` held: `r+ = e^{-h/T} r + K (1 - e^{-h/T}) delta`,
    /// `psi+ = psi + T (1 - e^{-h/T}) r + K (h - T (1 - e^{-h/T})) delta`.
    #[inline]
    pub fn step(&self, psi: f64, r: f64, delta: f64, h: f64) -> (f64, f64) {
        let g = -self.t * (-h / self.t).exp_m1(); // T (1 - e^{-h/T})
        let e = (-h / self.t).exp();
        (psi + g * r + self.k * (h - g) * delta, e * r + self.k * (1.0 - e) * delta)
    }
}

/// Third-order heading reference model with rate and acceleration limits (module docs).
///
/// Discretisation: exact ZOH of the linear model when the stepped state stays within the
/// limits; otherwise the step is redone by semi-implicit Euler with the saturations in the
/// signal path (`a+ = sat(a + h jerk)`, `r+ = sat(r + h a+)`, `psi+ = psi + h r+`), so the limits
/// hold exactly at every step. The target is unwrapped relative to `psi_d`, so the reference
/// turns the short way; `psi_d` itself is continuous.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingReference {
    w: f64,
    zeta: f64,
    r_max: f64,
    a_max: f64,
    h: f64,
    ad: Matrix3<f64>,
    bd: Vector3<f64>,
    x: Vector3<f64>,
}

impl HeadingReference {
    /// Bandwidth `w` (rad/s), damping `zeta` (> 0), limits `r_max` (rad/s), `a_max` (rad/s^2),
    /// step `h` (s), start at rest at `psi0` (rad).
    pub fn new(w: f64, zeta: f64, r_max: f64, a_max: f64, h: f64, psi0: f64) -> Result<Self> {
        check::positive("reference.w", w)?;
        check::positive("reference.zeta", zeta)?;
        check::positive("reference.r_max", r_max)?;
        check::positive("reference.a_max", a_max)?;
        check::positive("reference.h", h)?;
        check::finite("reference.psi0", psi0)?;
        let c = 2.0 * zeta + 1.0;
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -w * w * w, -c * w * w, -c * w]);
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, w * w * w]);
        let (ad, bd) = zoh(&a, &b, h)?;
        Ok(Self {
            w,
            zeta,
            r_max,
            a_max,
            h,
            ad: Matrix3::from_fn(|i, j| ad[(i, j)]),
            bd: Vector3::new(bd[(0, 0)], bd[(1, 0)], bd[(2, 0)]),
            x: Vector3::new(psi0, 0.0, 0.0),
        })
    }

    /// Current `[psi_d, r_d, a_d]`.
    pub fn state(&self) -> Vector3<f64> {
        self.x
    }

    /// Resets to rest at `psi`.
    pub fn reset(&mut self, psi: f64) {
        self.x = Vector3::new(psi, 0.0, 0.0);
    }

    /// Output `[psi_d, r_d, a_d]` now, then advances one step towards `psi_ref` (rad).
    #[inline]
    pub fn step(&mut self, psi_ref: f64) -> Vector3<f64> {
        let out = self.x;
        let target = self.x[0] + ssa(psi_ref - self.x[0]);
        let next = self.ad * self.x + self.bd * target;
        if next[1].abs() <= self.r_max && next[2].abs() <= self.a_max {
            self.x = next;
        } else {
            let (w, c, h) = (self.w, 2.0 * self.zeta + 1.0, self.h);
            let jerk = w * w * w * (target - self.x[0]) - c * w * w * self.x[1] - c * w * self.x[2];
            let a = (self.x[2] + h * jerk).clamp(-self.a_max, self.a_max);
            let r = (self.x[1] + h * a).clamp(-self.r_max, self.r_max);
            self.x = Vector3::new(self.x[0] + h * r, r, a);
        }
        out
    }
}

/// PID heading gains (rad of rudder per rad, per rad/s, per rad s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidHeadingGains {
    /// Proportional K_p.
    pub kp: f64,
    /// Derivative K_d (s).
    pub kd: f64,
    /// Integral K_i (1/s).
    pub ki: f64,
}

impl PidHeadingGains {
    /// Exact pole placement on the Nomoto model (module docs): closed-loop poles at
    /// `-zeta w_n +- j w_n sqrt(1 - zeta^2)` and `-integral_ratio w_n`:
    /// `K_d = (T (2 zeta w_n + p) - 1)/K`, `K_p = T (w_n^2 + 2 zeta w_n p)/K`, `K_i = T w_n^2 p / K`.
    pub fn pole_placement(nomoto: &Nomoto, w_n: f64, zeta: f64, integral_ratio: f64) -> Result<Self> {
        check::positive("pid.w_n", w_n)?;
        check::positive("pid.zeta", zeta)?;
        check::non_negative("pid.integral_ratio", integral_ratio)?;
        let (k, t) = (nomoto.k, nomoto.t);
        let p = integral_ratio * w_n;
        let g = Self {
            kd: (t * (2.0 * zeta * w_n + p) - 1.0) / k,
            kp: t * (w_n * w_n + 2.0 * zeta * w_n * p) / k,
            ki: t * w_n * w_n * p / k,
        };
        if !(g.kp.is_finite() && g.kd.is_finite() && g.ki.is_finite()) {
            return Err(MarineError::numerical(
                "pid.pole_placement",
                format!(
                    "gains overflow (kp {:e}, kd {:e}, ki {:e}) for K = {k:e}, T = {t:e}, w_n = {w_n:e}",
                    g.kp, g.kd, g.ki
                ),
            ));
        }
        Ok(g)
    }

    /// Coefficients `[T, 1 + K K_d, K K_p, K K_i]` of the closed-loop error polynomial on `nomoto`.
    pub fn closed_loop_polynomial(&self, nomoto: &Nomoto) -> [f64; 4] {
        let k = nomoto.k;
        [nomoto.t, 1.0 + k * self.kd, k * self.kp, k * self.ki]
    }
}

/// Reference signals for one controller step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingSetpoint {
    /// Desired heading psi_d (rad).
    pub psi_d: f64,
    /// Desired yaw rate r_d (rad/s).
    pub r_d: f64,
    /// Desired yaw acceleration a_d (rad/s^2).
    pub a_d: f64,
}

impl From<Vector3<f64>> for HeadingSetpoint {
    fn from(x: Vector3<f64>) -> Self {
        Self { psi_d: x[0], r_d: x[1], a_d: x[2] }
    }
}

/// PID heading autopilot with reference feed-forward and conditional-integration anti-windup.
///
/// The command is limited to `max_angle` (the rudder machinery limit, e.g.
/// [`crate::naval::RudderMachinery::max_angle`]); while the unlimited command exceeds it the
/// integrator holds (conditional integration). The integral is forward Euler, `z+ = z + h psi~`.
#[derive(Debug, Clone, PartialEq)]
pub struct PidHeading {
    nomoto: Nomoto,
    gains: PidHeadingGains,
    max_angle: f64,
    h: f64,
    z: f64,
}

impl PidHeading {
    /// Controller for `nomoto` with `gains`, command limit `max_angle` (rad, > 0), step `h` (s).
    pub fn new(nomoto: Nomoto, gains: PidHeadingGains, max_angle: f64, h: f64) -> Result<Self> {
        check::finite("pid.kp", gains.kp)?;
        check::finite("pid.kd", gains.kd)?;
        check::finite("pid.ki", gains.ki)?;
        check::positive("pid.max_angle", max_angle)?;
        check::positive("pid.h", h)?;
        Ok(Self { nomoto, gains, max_angle, h, z: 0.0 })
    }

    /// Gains.
    pub fn gains(&self) -> PidHeadingGains {
        self.gains
    }

    /// Integral state `int psi~ dt` (rad s).
    pub fn integral(&self) -> f64 {
        self.z
    }

    /// Rudder command (rad) for heading `psi`, yaw rate `r` (measured or estimated) and set-point.
    #[inline]
    pub fn step(&mut self, psi: f64, r: f64, sp: &HeadingSetpoint) -> f64 {
        let e = ssa(psi - sp.psi_d);
        let er = r - sp.r_d;
        let g = &self.gains;
        let n = &self.nomoto;
        let u = (n.t * sp.a_d + sp.r_d) / n.k - g.kp * e - g.kd * er - g.ki * self.z;
        if u.abs() <= self.max_angle {
            self.z += self.h * e;
        }
        u.clamp(-self.max_angle, self.max_angle)
    }

    /// Batch form: commands for series of `psi`, `r` and set-points (`psi_d`, `r_d`, `a_d`), all
    /// of one length.
    pub fn run(&mut self, psi: &[f64], r: &[f64], psi_d: &[f64], r_d: &[f64], a_d: &[f64]) -> Result<Vec<f64>> {
        run_batch(psi, r, psi_d, r_d, a_d, |psi, r, sp| self.step(psi, r, sp))
    }
}

/// The batch form of a heading law's `step` (the autopilot's and the SMC's `run`): the series
/// checked for equal length and finite values, then one `step` per sample in order.
pub(crate) fn run_batch(
    psi: &[f64],
    r: &[f64],
    psi_d: &[f64],
    r_d: &[f64],
    a_d: &[f64],
    mut step: impl FnMut(f64, f64, &HeadingSetpoint) -> f64,
) -> Result<Vec<f64>> {
    let n = psi.len();
    for (name, s) in [("psi", psi), ("r", r), ("psi_d", psi_d), ("r_d", r_d), ("a_d", a_d)] {
        check::len(name, s.len(), n)?;
        check::all_finite(name, s)?;
    }
    Ok((0..n).map(|k| step(psi[k], r[k], &HeadingSetpoint { psi_d: psi_d[k], r_d: r_d[k], a_d: a_d[k] })).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Complex;

    /// Eigenvalues of a 3x3 real matrix as continuous poles `ln(z)/h`, sorted by real part.
    fn poles_of(m: &Matrix3<f64>, h: f64) -> Vec<Complex<f64>> {
        let mut p: Vec<Complex<f64>> = m.complex_eigenvalues().iter().map(|z| z.ln() / h).collect();
        p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        p
    }

    #[test]
    fn pid_places_the_closed_loop_poles() {
        let n = Nomoto::new(-0.08, 25.0).unwrap();
        let (w, z) = (0.1, 0.8);
        let g = PidHeadingGains::pole_placement(&n, w, z, 0.1).unwrap();
        let c = g.closed_loop_polynomial(&n);
        // monic polynomial equals (s^2 + 2 z w s + w^2)(s + w/10)
        let p = w / 10.0;
        assert_relative_eq!(c[1] / c[0], 2.0 * z * w + p, epsilon = 1e-15);
        assert_relative_eq!(c[2] / c[0], w * w + 2.0 * z * w * p, epsilon = 1e-15);
        assert_relative_eq!(c[3] / c[0], w * w * p, epsilon = 1e-15);
        // the discrete closed loop (exact Nomoto step + controller step) has poles exp(s_i h):
        // Jacobian of the map (psi, r, z) -> next, by linearity exact from unit perturbations
        let h = 1e-3;
        let step = |x: Vector3<f64>| {
            let mut c = PidHeading::new(n, g, 10.0, h).unwrap();
            c.z = x[2];
            let d = c.step(x[0], x[1], &HeadingSetpoint::default());
            let (psi, r) = n.step(x[0], x[1], d, h);
            Vector3::new(psi, r, c.z)
        };
        let m = Matrix3::from_columns(&[
            step(Vector3::new(1e-3, 0.0, 0.0)) * 1e3,
            step(Vector3::new(0.0, 1e-3, 0.0)) * 1e3,
            step(Vector3::new(0.0, 0.0, 1e-3)) * 1e3,
        ]);
        let got = poles_of(&m, h);
        let wd = w * (1.0 - z * z).sqrt();
        let mut want = vec![Complex::new(-z * w, -wd), Complex::new(-z * w, wd), Complex::new(-p, 0.0)];
        want.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        for (a, b) in got.iter().zip(&want) {
            // discretisation error of the Euler integral and the sampled law: O(h)
            assert!((a - b).norm() < 1e-3 * w, "{a} vs {b}");
        }
    }

    #[test]
    fn nomoto_step_is_exact() {
        let n = Nomoto::new(0.1, 20.0).unwrap();
        let (mut psi, mut r) = (0.0, 0.0);
        for _ in 0..300 {
            (psi, r) = n.step(psi, r, 0.05, 0.1);
        }
        let t: f64 = 30.0;
        assert_relative_eq!(r, 0.1 * 0.05 * (1.0 - (-t / 20.0).exp()), epsilon = 1e-15);
        assert_relative_eq!(psi, 0.1 * 0.05 * (t - 20.0 * (1.0 - (-t / 20.0).exp())), epsilon = 1e-14);
    }

    #[test]
    fn reference_step_matches_the_linear_response_and_respects_limits() {
        // unsaturated: exact ZOH equals exp(A t) of the continuous model at every sample
        let (w, z, h) = (0.2, 1.0, 0.1);
        let mut rf = HeadingReference::new(w, z, 1.0, 1.0, h, 0.0).unwrap();
        let c = 2.0 * z + 1.0;
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0,
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                0.0,
                -w * w * w,
                -c * w * w,
                -c * w,
                w * w * w * 0.1,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        for k in 0..400 {
            let x = rf.step(0.1);
            let e = (&a * (h * f64::from(k))).exp();
            // augmented state [psi_d, r_d, a_d, 1] from [0, 0, 0, 1]
            assert_relative_eq!(x[0], e[(0, 3)], epsilon = 1e-14);
            assert_relative_eq!(x[1], e[(1, 3)], epsilon = 1e-14);
        }
        // saturated: large step, limits hold exactly, the target is reached without overshoot
        let (r_max, a_max) = (1f64.to_radians(), 0.5f64.to_radians());
        let mut rf = HeadingReference::new(0.3, 1.0, r_max, a_max, h, 0.0).unwrap();
        let target = 90f64.to_radians();
        let mut max_psi: f64 = 0.0;
        for _ in 0..3000 {
            let x = rf.step(target);
            assert!(x[1].abs() <= r_max && x[2].abs() <= a_max);
            max_psi = max_psi.max(x[0]);
        }
        assert_relative_eq!(rf.state()[0], target, epsilon = 1e-6);
        assert!(max_psi <= target * (1.0 + 1e-3), "overshoot {}", max_psi - target);
        // turns the short way
        let mut rf = HeadingReference::new(0.3, 1.0, r_max, a_max, h, 3.0).unwrap();
        for _ in 0..4000 {
            rf.step(-3.0);
        }
        assert_relative_eq!(rf.state()[0], 2.0 * std::f64::consts::PI - 3.0, epsilon = 1e-6);
    }

    #[test]
    fn anti_windup_holds_the_integral_while_saturated() {
        let n = Nomoto::new(0.1, 20.0).unwrap();
        let g = PidHeadingGains::pole_placement(&n, 0.1, 1.0, 0.1).unwrap();
        let mut c = PidHeading::new(n, g, 0.1, 0.1).unwrap();
        let sp = HeadingSetpoint { psi_d: 1.0, ..Default::default() };
        for _ in 0..100 {
            assert_relative_eq!(c.step(0.0, 0.0, &sp).abs(), 0.1);
        }
        assert_eq!(c.integral(), 0.0);
        assert!(PidHeading::new(n, g, 0.0, 0.1).is_err());
        assert!(Nomoto::new(0.0, 1.0).is_err());
        assert!(c.run(&[0.0], &[0.0, 1.0], &[0.0], &[0.0], &[0.0]).is_err());
    }
}
