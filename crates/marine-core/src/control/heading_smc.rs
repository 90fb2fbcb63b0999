//! Integral sliding-mode heading autopilot on the Nomoto model (Fossen 2021 Sec 16.3.? / MSS
//! `integralSMCheading`; Slotine & Li 1991 Sec 7.1 for the integral surface and boundary layer).
//!
//! ```text
//! s       = r~ + 2 lambda psi~ + lambda^2 int psi~            psi~ = ssa(psi - psi_d), r~ = r - r_d
//! delta_c = ( T (a_d - 2 lambda r~ - lambda^2 psi~) + r - T (k_d s + k_sigma sat(s / phi)) ) / K
//! ```
//!
//! On `T r' + r = K delta` this gives `s' = -k_d s - k_sigma sat(s/phi)` exactly: `s` reaches the
//! boundary layer `|s| <= phi` in finite time and decays there with rate `k_d + k_sigma/phi`;
//! on `s = 0` the heading error obeys `(d/dt + lambda)^2 int psi~ = 0` (double pole at `-lambda`).
//! Inside the layer the closed loop is linear with poles `{-lambda, -lambda, -(k_d + k_sigma/phi)}`.
//!
//! Convention chosen: the gains `k_d` (1/s) and `k_sigma` (1/s^2) act on the surface dynamics,
//! independent of the Nomoto gain; MSS puts its `K_d`, `K_sigma` directly on the rudder angle
//! (`K_d^MSS = T k_d / K`, `K_sigma^MSS = T k_sigma / K`) and feeds forward `r_d / K` where this
//! form uses the measured `r / K` (exact cancellation of the Nomoto damping; the two coincide on
//! the surface `r = r_d`). The switching function is the saturation (linear boundary layer);
//! MSS uses `tanh(s/phi)`, which differs only inside the layer.

use crate::control::autopilot::{HeadingSetpoint, Nomoto, run_batch};
use crate::error::{Result, check};
use crate::math::ssa;

/// Gains of [`HeadingSmc`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSmcGains {
    /// Surface bandwidth lambda (rad/s, > 0).
    pub lambda: f64,
    /// Linear surface gain k_d (1/s, >= 0).
    pub k_d: f64,
    /// Switching gain k_sigma (1/s^2, >= 0).
    pub k_sigma: f64,
    /// Boundary-layer width phi (rad/s, > 0).
    pub phi: f64,
}

/// Integral sliding-mode heading controller (module docs), with the rudder command limited to
/// `max_angle` and conditional integration while limited.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingSmc {
    nomoto: Nomoto,
    gains: HeadingSmcGains,
    max_angle: f64,
    h: f64,
    z: f64,
    s: f64,
}

impl HeadingSmc {
    /// Controller for `nomoto`, command limit `max_angle` (rad), step `h` (s).
    pub fn new(nomoto: Nomoto, gains: HeadingSmcGains, max_angle: f64, h: f64) -> Result<Self> {
        check::positive("smc.lambda", gains.lambda)?;
        check::non_negative("smc.k_d", gains.k_d)?;
        check::non_negative("smc.k_sigma", gains.k_sigma)?;
        check::positive("smc.phi", gains.phi)?;
        check::positive("smc.max_angle", max_angle)?;
        check::positive("smc.h", h)?;
        Ok(Self { nomoto, gains, max_angle, h, z: 0.0, s: 0.0 })
    }

    /// The sliding variable `s` of the last step (rad/s).
    pub fn surface(&self) -> f64 {
        self.s
    }

    /// Integral state (rad s).
    pub fn integral(&self) -> f64 {
        self.z
    }

    /// Closed-loop poles inside the boundary layer: `(-lambda, -lambda, -(k_d + k_sigma/phi))`.
    pub fn boundary_layer_poles(&self) -> [f64; 3] {
        let g = &self.gains;
        [-g.lambda, -g.lambda, -(g.k_d + g.k_sigma / g.phi)]
    }

    /// Rudder command (rad) for heading `psi` and yaw rate `r`.
    #[inline]
    pub fn step(&mut self, psi: f64, r: f64, sp: &HeadingSetpoint) -> f64 {
        let g = &self.gains;
        let n = &self.nomoto;
        let e = ssa(psi - sp.psi_d);
        let er = r - sp.r_d;
        let l = g.lambda;
        let s = er + 2.0 * l * e + l * l * self.z;
        self.s = s;
        let sw = (s / g.phi).clamp(-1.0, 1.0);
        let u = (n.t * (sp.a_d - 2.0 * l * er - l * l * e) + r - n.t * (g.k_d * s + g.k_sigma * sw)) / n.k;
        if u.abs() <= self.max_angle {
            self.z += self.h * e;
        }
        u.clamp(-self.max_angle, self.max_angle)
    }

    /// Batch form of [`HeadingSmc::step`] over equal-length series.
    pub fn run(&mut self, psi: &[f64], r: &[f64], psi_d: &[f64], r_d: &[f64], a_d: &[f64]) -> Result<Vec<f64>> {
        run_batch(psi, r, psi_d, r_d, a_d, |psi, r, sp| self.step(psi, r, sp))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn closed_loop_poles_inside_the_boundary_layer() {
        let n = Nomoto::new(-0.08, 25.0).unwrap();
        let g = HeadingSmcGains { lambda: 0.1, k_d: 0.05, k_sigma: 0.002, phi: 0.01 };
        let h = 1e-3;
        let step = |x: Vector3<f64>| {
            let mut c = HeadingSmc::new(n, g, 10.0, h).unwrap();
            c.z = x[2];
            let d = c.step(x[0], x[1], &HeadingSetpoint::default());
            let (psi, r) = n.step(x[0], x[1], d, h);
            Vector3::new(psi, r, c.z)
        };
        let eps = 1e-6; // |s| << phi: linear regime
        let m = Matrix3::from_columns(&[
            step(Vector3::new(eps, 0.0, 0.0)) / eps,
            step(Vector3::new(0.0, eps, 0.0)) / eps,
            step(Vector3::new(0.0, 0.0, eps)) / eps,
        ]);
        let mut got: Vec<f64> = m.complex_eigenvalues().iter().map(|z| z.ln().re / h).collect();
        got.sort_by(f64::total_cmp);
        let c = HeadingSmc::new(n, g, 10.0, h).unwrap();
        let mut want = c.boundary_layer_poles().to_vec();
        want.sort_by(f64::total_cmp);
        // the double pole splits by O(sqrt(h)) under discretisation; compare the sum and product
        assert_relative_eq!(got.iter().sum::<f64>(), want.iter().sum::<f64>(), max_relative = 2e-3);
        assert_relative_eq!(got.iter().product::<f64>(), want.iter().product::<f64>(), max_relative = 2e-3);
        assert_relative_eq!(got[0], want[0], max_relative = 2e-3);
    }

    #[test]
    fn surface_decays_at_the_designed_rate_outside_the_layer() {
        // s' = -k_d s - k_sigma sign(s) outside |s| <= phi: from s0 the layer is reached at
        // t = ln((k_d s0 + k_sigma)/(k_d phi + k_sigma)) / k_d
        let n = Nomoto::new(0.1, 20.0).unwrap();
        let g = HeadingSmcGains { lambda: 0.05, k_d: 0.2, k_sigma: 0.01, phi: 0.001 };
        let h = 1e-3;
        let mut c = HeadingSmc::new(n, g, 10.0, h).unwrap();
        let (mut psi, mut r) = (0.0, 0.05);
        let sp = HeadingSetpoint::default();
        let mut t_hit = None;
        let mut s0 = None;
        for k in 0..100_000 {
            let d = c.step(psi, r, &sp);
            s0.get_or_insert(c.surface());
            if t_hit.is_some() {
                // the boundary layer is invariant
                assert!(c.surface().abs() <= g.phi * (1.0 + 1e-9), "left the layer at step {k}");
            } else if c.surface().abs() <= g.phi {
                t_hit = Some(f64::from(k) * h);
            }
            (psi, r) = n.step(psi, r, d, h);
        }
        let s0: f64 = s0.unwrap();
        let expect = ((g.k_d * s0 + g.k_sigma) / (g.k_d * g.phi + g.k_sigma)).ln() / g.k_d;
        assert_relative_eq!(t_hit.unwrap(), expect, epsilon = 2.0 * h);
        assert!(psi.is_finite());
    }

    #[test]
    fn bad_gains_are_config_errors() {
        let n = Nomoto::new(0.1, 20.0).unwrap();
        let g = HeadingSmcGains { lambda: 0.0, k_d: 0.1, k_sigma: 0.1, phi: 0.1 };
        assert!(HeadingSmc::new(n, g, 0.5, 0.1).is_err());
    }
}
