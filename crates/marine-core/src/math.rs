//! Small mathematical utilities in Fossen's (MSS) vocabulary: rotation matrices, the
//! skew-symmetric matrix, angle wrapping, saturation and zero-order-hold discretisation.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::{MarineError, Result};

/// Smallest signed angle: wraps `angle` (rad) to `[-pi, pi)` (MSS `ssa`). Angles already in
/// `[-pi, pi)` are returned unchanged (no rounding from the shift by pi).
#[inline]
pub fn ssa(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if (-PI..PI).contains(&angle) {
        return angle;
    }
    let a = (angle + PI).rem_euclid(TAU) - PI;
    // rem_euclid can return TAU itself for tiny negative inputs after rounding
    if a >= PI { a - TAU } else { a }
}

/// Saturation of `x` to `[-limit, limit]` (MSS `sat`), `limit >= 0`.
///
/// Equal to `x.clamp(-limit, limit)` for a valid limit, but never panics: a NaN `x` stays NaN
/// (so the finite-result checks downstream see it) and an invalid limit (negative or NaN) gives
/// a value the caller's validation rejects instead of an abort.
#[inline]
pub fn sat(x: f64, limit: f64) -> f64 {
    clamp(x, -limit, limit)
}

/// `x` limited to `[lo, hi]`: equal to `f64::clamp` when `lo <= hi`, but without its panic for
/// inverted or NaN bounds (then `x` is compared with `hi` first). A NaN `x` stays NaN.
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x > hi {
        hi
    } else if x < lo {
        lo
    } else {
        x
    }
}

/// Rotation about z, the 3-DOF kinematic matrix R(psi) of eq (4.2):
/// `[cos psi, -sin psi, 0; sin psi, cos psi, 0; 0, 0, 1]` (body to NED, N-E-psi).
#[inline]
pub fn rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    rot_z_sc(s, c)
}

/// [`rot_z`] from `s = sin psi`, `c = cos psi` (a caller that already has them).
#[inline]
pub fn rot_z_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Derivative dR(psi)/dpsi of [`rot_z`].
#[inline]
pub fn rot_z_dpsi(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// Euler-angle rotation matrix R_b^n in SO(3), zyx convention (MSS `Rzyx`, Fossen 2021 eq. 2.18).
pub fn rzyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let (spsi, cpsi) = psi.sin_cos();
    rzyx_sc(sphi, cphi, sth, cth, spsi, cpsi)
}

/// [`rzyx`] and [`tzyx`] from one evaluation of the sines and cosines (bit-identical to the two
/// calls; the error of `tzyx` at theta = +-90 deg).
pub fn rzyx_tzyx(phi: f64, theta: f64, psi: f64) -> Result<(Matrix3<f64>, Matrix3<f64>)> {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let (spsi, cpsi) = psi.sin_cos();
    Ok((rzyx_sc(sphi, cphi, sth, cth, spsi, cpsi), tzyx_sc(sphi, cphi, sth, cth, theta)?))
}

#[inline]
fn rzyx_sc(sphi: f64, cphi: f64, sth: f64, cth: f64, spsi: f64, cpsi: f64) -> Matrix3<f64> {
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

/// Euler-angle attitude transformation T(Theta), zyx convention (MSS `Tzyx`, Fossen 2021 eq. 2.29).
///
/// Singular at theta = +-90 deg: returns [`MarineError::Numerical`] when |cos theta| < 1e-9.
pub fn tzyx(phi: f64, theta: f64) -> Result<Matrix3<f64>> {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    tzyx_sc(sphi, cphi, sth, cth, theta)
}

#[inline]
fn tzyx_sc(sphi: f64, cphi: f64, sth: f64, cth: f64, theta: f64) -> Result<Matrix3<f64>> {
    if cth.abs() < 1e-9 {
        return Err(MarineError::numerical(
            "tzyx",
            format!("cos(theta) = {cth:e}: T(Theta) is singular at theta = {theta} rad"),
        ));
    }
    Ok(Matrix3::new(1.0, sphi * sth / cth, cphi * sth / cth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth))
}

/// Skew-symmetric matrix S(a) with S(a) b = a x b (MSS `Smtrx`).
#[inline]
pub fn smtrx(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Largest 1-norm of a matrix handed to the exponential (about 500 squarings at most; the
/// Van Loan blocks carry covariances of 1e10 and more, so the cap is on overflow, not on size).
/// The scaling and squaring of a non-finite matrix never ends: those are rejected outright.
pub const EXPM_MAX_NORM: f64 = 1e150;

/// Matrix exponential (nalgebra's scaling and squaring) of a finite matrix with 1-norm at most
/// [`EXPM_MAX_NORM`]; otherwise a `Numerical` error with the offending number.
pub fn expm(context: &str, a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    if let Some(k) = a.iter().position(|x| !x.is_finite()) {
        let r = a.nrows().max(1);
        return Err(MarineError::numerical(
            context,
            format!("matrix exponential of a non-finite matrix (entry ({}, {}) = {})", k % r, k / r, a[k]),
        ));
    }
    let norm1 = a.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    if norm1 > EXPM_MAX_NORM {
        return Err(MarineError::numerical(
            context,
            format!(
                "matrix exponential argument has 1-norm {norm1:e} > {EXPM_MAX_NORM:e} (step or dynamics too large)"
            ),
        ));
    }
    Ok(a.exp())
}

/// Zero-order-hold discretisation by Van Loan's block exponential.
///
/// Returns `(A_d, B_d)` with `A_d = exp(A h)`, `B_d = int_0^h exp(A s) ds B`, computed from
/// `exp([[A, B], [0, 0]] h) = [[A_d, B_d], [0, I]]`. Valid for singular `A` (no `A^-1`).
#[allow(non_snake_case)]
pub fn zoh(A: &DMatrix<f64>, B: &DMatrix<f64>, h: f64) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = A.nrows();
    if A.ncols() != n {
        return Err(MarineError::config("zoh.A", format!("{}x{}", A.nrows(), A.ncols()), "a square matrix"));
    }
    if B.nrows() != n {
        return Err(MarineError::config("zoh.B", format!("{}x{}", B.nrows(), B.ncols()), format!("{n} rows")));
    }
    crate::error::check::positive("zoh.h", h)?;
    let m = B.ncols();
    let mut big = DMatrix::<f64>::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(A * h));
    big.view_mut((0, n), (n, m)).copy_from(&(B * h));
    let e = expm("zoh", &big)?;
    if e.iter().any(|x| !x.is_finite()) {
        return Err(MarineError::numerical(
            "zoh",
            format!("exp of the {}x{} Van Loan block is not finite (h = {h})", n + m, n + m),
        ));
    }
    Ok((e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, m)).into_owned()))
}

/// Van Loan's discretisation of a continuous process-noise covariance.
///
/// For `x_dot = A x + w`, `E[w w^T] = Qc delta`, returns `(A_d, Q_d)` with
/// `Q_d = int_0^h exp(A s) Qc exp(A^T s) ds` from `exp([[-A, Qc], [0, A^T]] h)` (Van Loan 1978).
#[allow(non_snake_case)]
pub fn van_loan_q(A: &DMatrix<f64>, Qc: &DMatrix<f64>, h: f64) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = A.nrows();
    if A.ncols() != n || Qc.nrows() != n || Qc.ncols() != n {
        return Err(MarineError::config(
            "van_loan_q",
            format!("A {}x{}, Qc {}x{}", A.nrows(), A.ncols(), Qc.nrows(), Qc.ncols()),
            "square A and Qc of equal size",
        ));
    }
    crate::error::check::positive("van_loan_q.h", h)?;
    let mut big = DMatrix::<f64>::zeros(2 * n, 2 * n);
    big.view_mut((0, 0), (n, n)).copy_from(&(-A * h));
    big.view_mut((0, n), (n, n)).copy_from(&(Qc * h));
    big.view_mut((n, n), (n, n)).copy_from(&(A.transpose() * h));
    let e = expm("van_loan_q", &big)?;
    let ad_t = e.view((n, n), (n, n)).into_owned(); // = exp(A^T h)
    let ad = ad_t.transpose();
    let qd = &ad * e.view((0, n), (n, n));
    let qd = (&qd + qd.transpose()) * 0.5;
    if qd.iter().any(|x| !x.is_finite()) {
        return Err(MarineError::numerical("van_loan_q", format!("Q_d not finite (h = {h})")));
    }
    Ok((ad, qd))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn expm_of_non_finite_or_huge_matrices_is_an_error_not_a_hang() {
        // issue 14: the scaling and squaring of a non-finite matrix never returned
        let mut a = DMatrix::<f64>::zeros(2, 2);
        a[(1, 0)] = f64::INFINITY;
        let e = expm("ekf", &a).unwrap_err();
        assert!(e.to_string().contains("entry (1, 0) = inf"), "{e}");
        a[(1, 0)] = 1e300;
        assert!(expm("ekf", &a).unwrap_err().to_string().contains("1-norm 1e300"));
        assert!(zoh(&DMatrix::from_element(1, 1, 1e300), &DMatrix::from_element(1, 1, 1.0), 1.0).is_err());
        // a large finite matrix still has its exact exponential: exp(-1e5) underflows to 0
        let e = expm("t", &DMatrix::from_element(1, 1, -1e5)).unwrap();
        assert_eq!(e[(0, 0)], 0.0);
    }

    #[test]
    fn ssa_range_and_identity() {
        for k in -50..=50 {
            let a = f64::from(k) * 0.37;
            let w = ssa(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
            assert_relative_eq!(
                (a - w).rem_euclid(2.0 * PI).min(2.0 * PI - (a - w).rem_euclid(2.0 * PI)),
                0.0,
                epsilon = 1e-9
            );
        }
        assert_eq!(ssa(PI), -PI);
    }

    #[test]
    fn rzyx_orthonormal_and_matches_rot_z() {
        let r = rzyx(0.3, -0.2, 1.1);
        assert_relative_eq!(r * r.transpose(), Matrix3::identity(), epsilon = 1e-14);
        assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
        assert_relative_eq!(rzyx(0.0, 0.0, 0.7), rot_z(0.7), epsilon = 1e-15);
    }

    #[test]
    fn smtrx_is_cross_product() {
        let a = Vector3::new(1.0, -2.0, 0.5);
        let b = Vector3::new(0.3, 0.1, -4.0);
        assert_relative_eq!(smtrx(&a) * b, a.cross(&b), epsilon = 1e-15);
    }

    #[test]
    fn tzyx_singular_is_error() {
        assert!(tzyx(0.1, PI / 2.0).is_err());
        assert!(tzyx(0.1, 0.3).is_ok());
    }

    #[test]
    fn zoh_of_integrator_chain_is_exact() {
        // double integrator: A = [0 1; 0 0], B = [0; 1] -> A_d = [1 h; 0 1], B_d = [h^2/2; h]
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let h = 0.1;
        let (ad, bd) = zoh(&a, &b, h).unwrap();
        assert_relative_eq!(ad, DMatrix::from_row_slice(2, 2, &[1.0, h, 0.0, 1.0]), epsilon = 1e-15);
        assert_relative_eq!(bd, DMatrix::from_row_slice(2, 1, &[h * h / 2.0, h]), epsilon = 1e-15);
    }

    #[test]
    fn van_loan_q_scalar_matches_closed_form() {
        // x_dot = -a x + w: Q_d = q (1 - exp(-2 a h)) / (2 a)
        let (a, q, h) = (0.7, 2.0, 0.3);
        let (ad, qd) = van_loan_q(&DMatrix::from_element(1, 1, -a), &DMatrix::from_element(1, 1, q), h).unwrap();
        assert_relative_eq!(ad[(0, 0)], (-a * h).exp(), epsilon = 1e-14);
        assert_relative_eq!(qd[(0, 0)], q * (1.0 - (-2.0 * a * h).exp()) / (2.0 * a), epsilon = 1e-14);
    }
}
