//! Third-order reference model and velocity reference for DP (thesis §8 #16: not given in the
//! thesis; Fossen (2021) Sec 12.1 style).

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::{MarineError, Result, check};
use crate::math::{rot_z, ssa, zoh};

/// Velocity reference with position feedback:
/// `nu* = R(psi)^T (eta_d_dot + K_p (eta_d - eta))`, heading error wrapped with `ssa`
/// (eq 4.25 extended, §8 #16). `k_p` in 1/s per DOF (N, E, psi).
pub fn velocity_reference(
    eta: &Vector3<f64>,
    eta_d: &Vector3<f64>,
    eta_d_dot: &Vector3<f64>,
    k_p: &Vector3<f64>,
) -> Vector3<f64> {
    let mut e = eta_d - eta;
    e[2] = ssa(e[2]);
    rot_z(eta[2]).transpose() * (eta_d_dot + k_p.component_mul(&e))
}

/// Third-order reference filter per DOF:
/// `eta_d''' + (2 zeta + 1) w eta_d'' + (2 zeta + 1) w^2 eta_d' + w^3 eta_d = w^3 r`
/// (critically damped low-pass cascaded with a first-order stage; unit DC gain).
///
/// Discretised exactly by ZOH of `r` (Van Loan) at construction. Optional velocity saturation
/// `|eta_d_dot_i| <= v_max_i`: applied after each step (the state is clamped; documented as a
/// rate limiter, so the output is no longer exactly the linear filter while saturated). The heading
/// target is unwrapped relative to the filter state (`r_psi <- eta_d_psi + ssa(r_psi - eta_d_psi)`), so
/// the filter turns the short way; `eta_d_psi` itself is continuous (not wrapped).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFilter {
    ad: [Matrix3<f64>; 3],
    bd: [Vector3<f64>; 3],
    x: [Vector3<f64>; 3],
    v_max: Option<Vector3<f64>>,
}

impl ReferenceFilter {
    /// Bandwidths `omega` (rad/s, > 0), damping `zeta` (> 0), sample time `h` (s), optional
    /// velocity limits `v_max` (> 0; m/s, m/s, rad/s), initial position `eta0`.
    pub fn new(
        omega: &Vector3<f64>,
        zeta: &Vector3<f64>,
        h: f64,
        v_max: Option<Vector3<f64>>,
        eta0: &Vector3<f64>,
    ) -> Result<Self> {
        check::positive("reference.h", h)?;
        check::all_finite("reference.eta0", eta0.as_slice())?;
        if let Some(v) = v_max {
            for i in 0..3 {
                check::positive(&format!("reference.v_max[{i}]"), v[i])?;
            }
        }
        let mut ad = [Matrix3::zeros(); 3];
        let mut bd = [Vector3::zeros(); 3];
        for i in 0..3 {
            let w = check::positive(&format!("reference.omega[{i}]"), omega[i])?;
            let z = check::positive(&format!("reference.zeta[{i}]"), zeta[i])?;
            let a = DMatrix::from_row_slice(
                3,
                3,
                &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -w * w * w, -(2.0 * z + 1.0) * w * w, -(2.0 * z + 1.0) * w],
            );
            let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, w * w * w]);
            let (a_d, b_d) = zoh(&a, &b, h)?;
            ad[i] = Matrix3::from_fn(|r, c| a_d[(r, c)]);
            bd[i] = Vector3::new(b_d[(0, 0)], b_d[(1, 0)], b_d[(2, 0)]);
        }
        let x = [Vector3::new(eta0[0], 0.0, 0.0), Vector3::new(eta0[1], 0.0, 0.0), Vector3::new(eta0[2], 0.0, 0.0)];
        Ok(Self { ad, bd, x, v_max })
    }

    /// [`ReferenceFilter::step`] through the set-points `rs`: `(eta_d, eta_d_dot, eta_d_ddot)`,
    /// each row-major `rs.len() x 3`; stops at the first error.
    pub fn run(&mut self, rs: &[Vector3<f64>]) -> Result<[Vec<f64>; 3]> {
        let mut out = [(); 3].map(|()| Vec::with_capacity(3 * rs.len()));
        for r in rs {
            let (a, b, c) = self.step(r)?;
            out[0].extend_from_slice(a.as_slice());
            out[1].extend_from_slice(b.as_slice());
            out[2].extend_from_slice(c.as_slice());
        }
        Ok(out)
    }

    /// Advances one sample towards the set-point `r` (m, m, rad); returns
    /// `(eta_d, eta_d_dot, eta_d_ddot)`.
    pub fn step(&mut self, r: &Vector3<f64>) -> Result<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
        check::all_finite("reference.r", r.as_slice())?;
        let mut target = *r;
        target[2] = self.x[2][0] + ssa(r[2] - self.x[2][0]);
        for i in 0..3 {
            self.x[i] = self.ad[i] * self.x[i] + self.bd[i] * target[i];
            if let Some(v) = self.v_max {
                self.x[i][1] = self.x[i][1].clamp(-v[i], v[i]);
            }
        }
        if self.x.iter().any(|x| x.iter().any(|v| !v.is_finite())) {
            return Err(MarineError::numerical("reference.step", "non-finite reference state"));
        }
        Ok(self.output())
    }

    /// Current `(eta_d, eta_d_dot, eta_d_ddot)`.
    pub fn output(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (
            Vector3::new(self.x[0][0], self.x[1][0], self.x[2][0]),
            Vector3::new(self.x[0][1], self.x[1][1], self.x[2][1]),
            Vector3::new(self.x[0][2], self.x[1][2], self.x[2][2]),
        )
    }

    /// Resets the filter at rest at `eta0`.
    pub fn reset(&mut self, eta0: &Vector3<f64>) {
        for i in 0..3 {
            self.x[i] = Vector3::new(eta0[i], 0.0, 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn run_is_the_steps_row_by_row() {
        // property: the batch run equals stepping a fresh filter; a non-finite set-point is an error
        let make = || ReferenceFilter::new(&Vector3::repeat(0.2), &Vector3::repeat(1.0), 0.1, None, &Vector3::zeros());
        let rs: Vec<Vector3<f64>> = (0..50).map(|k| Vector3::new(f64::from(k), 1.0, 0.1)).collect();
        let [a, b, c] = make().unwrap().run(&rs).unwrap();
        let mut one = make().unwrap();
        for (k, r) in rs.iter().enumerate() {
            let (x, v, w) = one.step(r).unwrap();
            assert_eq!(
                (&a[3 * k..3 * k + 3], &b[3 * k..3 * k + 3], &c[3 * k..3 * k + 3]),
                (x.as_slice(), v.as_slice(), w.as_slice())
            );
        }
        assert!(make().unwrap().run(&[Vector3::new(f64::NAN, 0.0, 0.0)]).is_err());
    }

    #[test]
    fn unit_dc_gain() {
        let mut rf =
            ReferenceFilter::new(&Vector3::repeat(0.2), &Vector3::repeat(1.0), 0.1, None, &Vector3::zeros()).unwrap();
        let r = Vector3::new(10.0, 10.0, 0.3);
        for _ in 0..3000 {
            rf.step(&r).unwrap();
        }
        let (e, v, _) = rf.output();
        assert_relative_eq!(e, r, epsilon = 1e-9);
        assert!(v.amax() < 1e-9);
    }
}
