//! Unit quaternions for 6-DOF attitude (Fossen 2021 Sec 2.2.2) and the rigid-body helpers
//! `Hmtrx`, `vex` (MSS names).
//!
//! Convention (Fossen 2021 eq. 2.57): `q = [eta, eps1, eps2, eps3]`, **scalar first**, a unit
//! quaternion rotating body to NED, `R(q) = I + 2 eta S(eps) + 2 S(eps)^2` (eq. 2.72), with the
//! zyx Euler angles mapped so that `R(euler2q(phi, theta, psi)) = Rzyx(phi, theta, psi)`
//! ([`crate::math::rzyx`]). `q` and `-q` are the same attitude; the functions that produce a
//! quaternion from angles or a matrix return the one with `eta >= 0`.
//!
//! Kinematics `q_dot = T(q) omega` (eq. 2.78, `omega` = body angular velocity `[p, q, r]`) with
//! Fossen's normalisation feedback `+ gamma/2 (1 - q^T q) q` (eq. 2.89) in [`q_dot`]; the step
//! [`quat_step`] is the exact solution for `omega` constant over the step,
//! `q+ = (cos(|w| h/2) I + sin(|w| h/2)/|w| Omega(w)) q` (a rotation, norm-preserving), followed
//! by a renormalisation that removes round-off drift.

use nalgebra::{Matrix3, Matrix4, Matrix4x3, Matrix6, Vector3, Vector4};

use crate::error::{MarineError, Result};
use crate::math::smtrx;

/// A quaternion `[eta, eps1, eps2, eps3]` (scalar first).
pub type Quaternion = Vector4<f64>;

/// Tolerance on `|1 - |q||` for a quaternion to count as unit length.
pub const UNIT_TOL: f64 = 1e-6;

/// The normalisation feedback gain of [`q_dot`] when none is given (the binding's `None`): no
/// feedback.
pub const GAMMA: f64 = 0.0;

/// `q` must be finite with `| |q| - 1 | <= UNIT_TOL`; returns it unchanged.
pub fn check_unit(field: &str, q: &Quaternion) -> Result<Quaternion> {
    let n = q.norm();
    if !n.is_finite() || (n - 1.0).abs() > UNIT_TOL {
        return Err(MarineError::config(
            field,
            format!("{:?} (norm {n})", q.as_slice()),
            "a unit quaternion (|q| = 1)",
        ));
    }
    Ok(*q)
}

/// Unit quaternion from zyx Euler angles (rad): `q = q_z(psi) * q_y(theta) * q_x(phi)`, `eta >= 0`.
#[must_use]
pub fn euler2q(phi: f64, theta: f64, psi: f64) -> Quaternion {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    let q = Quaternion::new(
        cp * ct * cs + sp * st * ss,
        sp * ct * cs - cp * st * ss,
        cp * st * cs + sp * ct * ss,
        cp * ct * ss - sp * st * cs,
    );
    canonical(q)
}

/// zyx Euler angles `(phi, theta, psi)` (rad) of a unit quaternion, from `R(q)`:
/// `phi = atan2(R32, R33)`, `theta = -asin(R31)`, `psi = atan2(R21, R11)` (Fossen 2021 eq. 2.79).
/// At `theta = +-90 deg` only `psi - phi` (or `psi + phi`) is defined; `R31` is limited to
/// `[-1, 1]` against round-off only.
pub fn q2euler(q: &Quaternion) -> Result<(f64, f64, f64)> {
    let r = rquat(&check_unit("q2euler.q", q)?);
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    let theta = -(r[(2, 0)].clamp(-1.0, 1.0)).asin();
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    Ok((phi, theta, psi))
}

/// Rotation matrix `R(q) = I + 2 eta S(eps) + 2 S(eps)^2` (Fossen 2021 eq. 2.72, MSS `Rquat`).
#[must_use]
pub fn rquat(q: &Quaternion) -> Matrix3<f64> {
    let eps = Vector3::new(q[1], q[2], q[3]);
    let s = smtrx(&eps);
    Matrix3::identity() + s * (2.0 * q[0]) + s * s * 2.0
}

/// `T(q)` (4x3) of `q_dot = T(q) omega` (Fossen 2021 eq. 2.78, MSS `Tquat`):
/// `T = 1/2 [-eps^T; eta I + S(eps)]`.
#[must_use]
pub fn tquat(q: &Quaternion) -> Matrix4x3<f64> {
    let (eta, e1, e2, e3) = (q[0], q[1], q[2], q[3]);
    Matrix4x3::new(-e1, -e2, -e3, eta, -e3, e2, e3, eta, -e1, -e2, e1, eta) * 0.5
}

/// Unit quaternion of a rotation matrix (Shepperd's method: the largest of the four squared
/// components is taken from the trace, the rest from the off-diagonal sums), `eta >= 0`.
/// `r` must be a rotation (orthonormal within 1e-6, det +1).
pub fn rot2q(r: &Matrix3<f64>) -> Result<Quaternion> {
    let orth = (r.transpose() * r - Matrix3::identity()).amax();
    let det = r.determinant();
    if !orth.is_finite() || orth > 1e-6 || (det - 1.0).abs() > 1e-6 {
        return Err(MarineError::config(
            "rot2q.R",
            format!("|R^T R - I|_max = {orth:e}, det = {det}"),
            "a rotation matrix (orthonormal, det +1)",
        ));
    }
    let tr = r.trace();
    let d = [tr, r[(0, 0)], r[(1, 1)], r[(2, 2)]];
    let mut k = 0;
    for i in 1..4 {
        if d[i] > d[k] {
            k = i;
        }
    }
    let q = match k {
        0 => {
            let s = (1.0 + tr).sqrt() * 2.0; // 4 eta
            Quaternion::new(
                0.25 * s,
                (r[(2, 1)] - r[(1, 2)]) / s,
                (r[(0, 2)] - r[(2, 0)]) / s,
                (r[(1, 0)] - r[(0, 1)]) / s,
            )
        }
        1 => {
            let s = (1.0 + 2.0 * r[(0, 0)] - tr).sqrt() * 2.0; // 4 eps1
            Quaternion::new(
                (r[(2, 1)] - r[(1, 2)]) / s,
                0.25 * s,
                (r[(0, 1)] + r[(1, 0)]) / s,
                (r[(0, 2)] + r[(2, 0)]) / s,
            )
        }
        2 => {
            let s = (1.0 + 2.0 * r[(1, 1)] - tr).sqrt() * 2.0; // 4 eps2
            Quaternion::new(
                (r[(0, 2)] - r[(2, 0)]) / s,
                (r[(0, 1)] + r[(1, 0)]) / s,
                0.25 * s,
                (r[(1, 2)] + r[(2, 1)]) / s,
            )
        }
        _ => {
            let s = (1.0 + 2.0 * r[(2, 2)] - tr).sqrt() * 2.0; // 4 eps3
            Quaternion::new(
                (r[(1, 0)] - r[(0, 1)]) / s,
                (r[(0, 2)] + r[(2, 0)]) / s,
                (r[(1, 2)] + r[(2, 1)]) / s,
                0.25 * s,
            )
        }
    };
    Ok(canonical(q / q.norm()))
}

/// Hamilton product `a * b` (rotation `b` then `a`: `R(a*b) = R(a) R(b)`).
#[must_use]
pub fn quatprod(a: &Quaternion, b: &Quaternion) -> Quaternion {
    let (a0, a1, a2, a3) = (a[0], a[1], a[2], a[3]);
    let (b0, b1, b2, b3) = (b[0], b[1], b[2], b[3]);
    Quaternion::new(
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    )
}

/// Conjugate `[eta, -eps]` (the inverse of a unit quaternion).
#[must_use]
pub fn quatconj(q: &Quaternion) -> Quaternion {
    Quaternion::new(q[0], -q[1], -q[2], -q[3])
}

/// `q_dot = T(q) omega + gamma/2 (1 - q^T q) q` (Fossen 2021 eqs. 2.78, 2.89; `gamma >= 0`
/// drives `|q|` back to 1, `gamma = 0` gives the pure kinematics).
#[must_use]
pub fn q_dot(q: &Quaternion, omega: &Vector3<f64>, gamma: f64) -> Quaternion {
    tquat(q) * omega + q * (0.5 * gamma * (1.0 - q.norm_squared()))
}

/// Exact step of `q_dot = T(q) omega` over `h` (s) with `omega` (rad/s, body) constant, then
/// normalised: `q+ = (cos(a) I + sin(a)/|w| Omega(w)) q`, `a = |w| h / 2`,
/// `Omega(w) = [0, -w^T; w, -S(w)]`.
pub fn quat_step(q: &Quaternion, omega: &Vector3<f64>, h: f64) -> Result<Quaternion> {
    let q = check_unit("quat_step.q", q)?;
    crate::error::check::all_finite("quat_step.omega", omega.as_slice())?;
    crate::error::check::positive("quat_step.h", h)?;
    let w = omega.norm();
    let a = 0.5 * w * h;
    // sin(a)/|w| -> h/2 as |w| -> 0 (series below 1e-8 avoids 0/0)
    let s_over_w = if a < 1e-8 { 0.5 * h * (1.0 - a * a / 6.0) } else { a.sin() / w };
    let (p, qq, r) = (omega[0], omega[1], omega[2]);
    #[rustfmt::skip]
    let big_omega = Matrix4::new(
        0.0, -p, -qq, -r,
        p, 0.0, r, -qq,
        qq, -r, 0.0, p,
        r, qq, -p, 0.0,
    );
    let next = q * a.cos() + big_omega * q * s_over_w;
    Ok(next / next.norm())
}

/// Skew-symmetric matrix -> vector: `vex(S(a)) = a` (MSS `vex`). Uses the antisymmetric part
/// `(S - S^T)/2`, so a nearly skew input is projected rather than rejected.
#[must_use]
pub fn vex(s: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(0.5 * (s[(2, 1)] - s[(1, 2)]), 0.5 * (s[(0, 2)] - s[(2, 0)]), 0.5 * (s[(1, 0)] - s[(0, 1)]))
}

/// System transformation matrix `H(r) = [I, S(r)^T; 0, I]` (MSS `Hmtrx`, Fossen 2021 eq. 7.8):
/// `H(r) [v; w] = [v + w x r; w]` moves a generalised velocity from the origin to the point `r`
/// (m, body), and `M_O = H(r)^T M_CG H(r)` moves a rigid-body inertia from the CG at `r` to O.
#[must_use]
pub fn hmtrx(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3).copy_from(&smtrx(r).transpose());
    h
}

fn canonical(q: Quaternion) -> Quaternion {
    if q[0] < 0.0 { -q } else { q }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rzyx;
    use approx::assert_relative_eq;

    fn angles() -> Vec<(f64, f64, f64)> {
        let mut v = Vec::new();
        for i in 0..7 {
            for j in 0..7 {
                for k in 0..7 {
                    let phi = -3.0 + 6.0 * f64::from(i) / 6.0;
                    let theta = -1.5 + 3.0 * f64::from(j) / 6.0;
                    let psi = -3.1 + 6.2 * f64::from(k) / 6.0;
                    v.push((phi, theta, psi));
                }
            }
        }
        v
    }

    #[test]
    fn rquat_of_euler2q_is_rzyx_and_round_trips() {
        for (phi, theta, psi) in angles() {
            let q = euler2q(phi, theta, psi);
            assert_relative_eq!(q.norm(), 1.0, epsilon = 1e-15);
            assert!(q[0] >= 0.0);
            let r = rquat(&q);
            assert_relative_eq!(r, rzyx(phi, theta, psi), epsilon = 1e-14);
            assert_relative_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-14);
            assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
            let (a, b, c) = q2euler(&q).unwrap();
            assert_relative_eq!(a, phi, epsilon = 1e-10);
            assert_relative_eq!(b, theta, epsilon = 1e-10);
            assert_relative_eq!(c, psi, epsilon = 1e-10);
            assert_relative_eq!(rot2q(&r).unwrap(), q, epsilon = 1e-14);
        }
    }

    #[test]
    fn product_composes_rotations_and_conjugate_inverts() {
        let a = euler2q(0.3, -0.2, 1.1);
        let b = euler2q(-1.0, 0.7, -2.5);
        assert_relative_eq!(rquat(&quatprod(&a, &b)), rquat(&a) * rquat(&b), epsilon = 1e-14);
        assert_relative_eq!(quatprod(&a, &quatconj(&a)), Quaternion::new(1.0, 0.0, 0.0, 0.0), epsilon = 1e-15);
    }

    #[test]
    fn tquat_is_the_derivative_of_the_rotation() {
        // R_dot = R S(w) for q_dot = T(q) w: finite-difference check of R(q + h T w)
        let q = euler2q(0.4, 0.3, -0.9);
        let w = Vector3::new(0.05, -0.2, 0.3);
        let h = 1e-6;
        let rd = (rquat(&(q + tquat(&q) * w * h)) - rquat(&(q - tquat(&q) * w * h))) / (2.0 * h);
        assert_relative_eq!(rd, rquat(&q) * smtrx(&w), epsilon = 1e-8);
        // T^T T = I/4 and T^T q = 0 (Fossen 2021 eq. 2.80)
        let t = tquat(&q);
        assert_relative_eq!(t.transpose() * t, Matrix3::identity() * 0.25, epsilon = 1e-15);
        assert_relative_eq!(t.transpose() * q, Vector3::zeros(), epsilon = 1e-16);
    }

    #[test]
    fn exact_step_matches_axis_angle_and_rk4() {
        // constant rate about a fixed axis: q(t) = q0 * [cos(|w|t/2), sin(|w|t/2) w/|w|]
        let q0 = euler2q(0.1, 0.2, 0.3);
        let w = Vector3::new(0.3, -0.4, 1.2);
        let h = 0.1;
        let mut q = q0;
        for _ in 0..100 {
            q = quat_step(&q, &w, h).unwrap();
        }
        let a = 0.5 * w.norm() * 10.0;
        let axis = w / w.norm() * a.sin();
        let expect = quatprod(&q0, &Quaternion::new(a.cos(), axis[0], axis[1], axis[2]));
        assert_relative_eq!(q, expect, epsilon = 1e-13);
        // RK4 of the ODE with normalisation feedback converges to it at fourth order
        let rk4 = |hh: f64| {
            let mut x = q0;
            for _ in 0..(10.0 / hh).round() as usize {
                x = crate::integrate::rk4_step(&mut |_t, y: &Quaternion| q_dot(y, &w, 10.0), 0.0, &x, hh);
            }
            (x - expect).norm()
        };
        let (e1, e2) = (rk4(0.02), rk4(0.01));
        assert!(e2 < 1e-8 && e1 / e2 > 12.0, "errors {e1:e}, {e2:e}");
    }

    #[test]
    fn normalisation_feedback_restores_unit_norm() {
        let mut x = Quaternion::new(1.2, 0.0, 0.0, 0.0);
        for _ in 0..2000 {
            x = crate::integrate::rk4_step(&mut |_t, y: &Quaternion| q_dot(y, &Vector3::zeros(), 2.0), 0.0, &x, 0.01);
        }
        assert_relative_eq!(x.norm(), 1.0, epsilon = 1e-12);
    }

    #[test]
    fn vex_and_hmtrx_identities() {
        let r = Vector3::new(1.0, -2.0, 0.5);
        assert_eq!(vex(&smtrx(&r)), r);
        let h = hmtrx(&r);
        let v = Vector3::new(0.3, 0.1, -0.2);
        let w = Vector3::new(0.01, 0.02, -0.05);
        let x = h * nalgebra::Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]);
        let lin = v + w.cross(&r);
        assert_relative_eq!(Vector3::new(x[0], x[1], x[2]), lin, epsilon = 1e-15);
        assert_relative_eq!(h * hmtrx(&-r), Matrix6::identity(), epsilon = 1e-15);
    }

    #[test]
    fn bad_input_is_config_error() {
        assert!(q2euler(&Quaternion::new(2.0, 0.0, 0.0, 0.0)).is_err());
        assert!(quat_step(&Quaternion::new(1.0, 0.0, 0.0, 0.0), &Vector3::new(f64::NAN, 0.0, 0.0), 0.1).is_err());
        assert!(rot2q(&(Matrix3::identity() * 2.0)).is_err());
    }
}
