//! Small dense solver for the allocation QPs: semismooth Newton on the three-dimensional dual
//! (a dual active-set method), exact for thrust circles.
//!
//! Both allocation QPs ([`super::QpAllocator`], [`super::FixedQpAllocator`]) have the form
//!
//! ```text
//! min_{x, z}  sum_b phi_b(x_b) + psi(z)      s.t.  G x + z = tau_s   (3 rows)
//! phi_b(x_b) = W_b/2 |x_b|^2 - c_b . x_b + indicator(x_b in C_b),   psi(z) = rho |z| + w_s/2 |z|^2
//! ```
//!
//! with separable blocks `x_b` (a 2-vector in the thrust circle intersected with the step's sector
//! for an azimuth; a scalar in its box for a fixed-direction group) and `W_b > 0`. The objective is
//! strongly convex, so the dual
//!
//! ```text
//! D(y) = y . tau_s - sum_b phi_b*(G_b^T y) - psi*(y),     grad D(y) = tau_s - G x(y) - z(y)
//! ```
//!
//! is concave and continuously differentiable in the multiplier `y` (R^3), with
//! `x_b(y) = Proj_{C_b}((c_b + G_b^T y) / W_b)` and `z(y) = y (|y| - rho)_+ / (w_s |y|)` in closed
//! form. `grad D` is piecewise smooth; its generalised Jacobian is
//! `-(sum_b G_b J_b G_b^T / W_b + J_z)` with `J_b` the Jacobian of the projection on the piece
//! `x_b(y)` lies on (the block's active set: interior, on the circle, on a sector edge, at a corner,
//! at the apex; inside or at a box limit). On the circle the piece is smooth (`x = p / |p|`,
//! `J = (I - x x^T) / |p|`), so the circles are handled exactly, not as polygons.
//!
//! Iteration: Newton steps `(H + eps I) dy = grad D` (3 x 3 Cholesky, `eps` a 1e-15 relative
//! regularisation for pieces where the Jacobian is singular), the step length capped at
//! `10 (rho + |y|)`, Armijo backtracking on `D` (at most 40 halvings; a step that halves the
//! residual is also taken when `D` falls by no more than its rounding error); it stops when
//! `|grad D|_inf <= 1e-12 max(1, |tau_s|_inf)`. Every iterate is primal-feasible for the blocks and
//! minimises the Lagrangian exactly, so the stopping residual is the only KKT violation (`x(y)` is
//! the exact optimum of the problem with `tau_s` moved by that residual). Warm start: the caller
//! passes the previous step's multiplier, which carries the previous active set; a warm solve
//! typically takes 1-3 Newton steps. On the iteration cap or a failed line search the caller gets
//! [`DualFailure`] and falls back to Clarabel.

use nalgebra::{Matrix3, Vector3};

/// Sum over the blocks at one multiplier `y`, returned by the block evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockSum {
    /// `sum_b phi_b*(G_b^T y)`.
    pub conj: f64,
    /// `sum_b G_b x_b(y)`.
    pub gx: Vector3<f64>,
    /// `sum_b G_b J_b G_b^T / W_b` (symmetric positive semi-definite).
    pub h: Matrix3<f64>,
}

impl BlockSum {
    pub fn zero() -> Self {
        Self { conj: 0.0, gx: Vector3::zeros(), h: Matrix3::zeros() }
    }
}

/// Why the dual Newton iteration stopped without converging.
#[derive(Debug, Clone)]
pub(crate) struct DualFailure {
    pub status: &'static str,
    pub iterations: u32,
    pub residual: f64,
}

impl std::fmt::Display for DualFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "active-set (dual Newton) {} after {} iterations, |tau_s - G x - z|_inf = {:e}",
            self.status, self.iterations, self.residual
        )
    }
}

/// Converged dual solution.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DualSolution {
    /// Multiplier of the equality rows (sign: `W x - c = G^T y` for an interior block).
    pub y: Vector3<f64>,
    /// Newton iterations taken.
    pub iterations: u32,
    /// Normalised slack `z(y)`.
    pub z: Vector3<f64>,
    /// Dual value `D(y)`.
    pub dual: f64,
}

struct Point {
    y: Vector3<f64>,
    d: f64,
    /// Magnitude of the terms that make up `d` (`|y| (|tau_s| + |G x|) + |conj| + psi`): `d`'s
    /// rounding error is a small multiple of `eps` times this, not of `|d|` (the terms cancel).
    d_scale: f64,
    grad: Vector3<f64>,
    hess: Matrix3<f64>,
    z: Vector3<f64>,
}

fn point<F: FnMut(&Vector3<f64>) -> BlockSum>(
    y: Vector3<f64>,
    tau_s: &Vector3<f64>,
    rho: f64,
    w_s: f64,
    eval: &mut F,
) -> Point {
    let s = eval(&y);
    let ny = y.norm();
    let (z, jz, psi) = if ny > rho {
        let ex = ny - rho;
        let u = y / ny;
        let jz = (Matrix3::identity() * (1.0 - rho / ny) + u * u.transpose() * (rho / ny)) / w_s;
        (y * (ex / (w_s * ny)), jz, ex * ex / (2.0 * w_s))
    } else {
        (Vector3::zeros(), Matrix3::zeros(), 0.0)
    };
    let d_scale = ny * (tau_s.norm() + s.gx.norm()) + s.conj.abs() + psi;
    Point { y, d: y.dot(tau_s) - s.conj - psi, d_scale, grad: tau_s - s.gx - z, hess: s.h + jz, z }
}

/// Maximises the dual from `y0`. `eval(y)` minimises the Lagrangian over the blocks (writing
/// `x(y)` into the caller's buffer) and returns the block sums; on success the last call was at the
/// returned `y`, so the caller's buffer holds `x(y)`.
pub(crate) fn solve<F: FnMut(&Vector3<f64>) -> BlockSum>(
    y0: &Vector3<f64>,
    tau_s: &Vector3<f64>,
    rho: f64,
    w_s: f64,
    max_iter: u32,
    mut eval: F,
) -> std::result::Result<DualSolution, DualFailure> {
    let tol = 1e-12 * tau_s.amax().max(1.0);
    let mut cur = point(*y0, tau_s, rho, w_s, &mut eval);
    for it in 0..=max_iter {
        let r = cur.grad.amax();
        if !(r.is_finite() && cur.d.is_finite()) {
            return Err(DualFailure { status: "NumericalError", iterations: it, residual: r });
        }
        if r <= tol {
            return Ok(DualSolution { y: cur.y, iterations: it, z: cur.z, dual: cur.d });
        }
        if it == max_iter {
            return Err(DualFailure { status: "MaxIterations", iterations: it, residual: r });
        }
        // regularisation for pieces with a singular Jacobian (all blocks at corners, slack off):
        // 1e-15 relative, raised 1e3-fold if rounding leaves the matrix indefinite
        let mut eps = 1e-15 * (cur.hess.trace() + 1.0 / w_s);
        let mut chol = None;
        for _ in 0..4 {
            let mut hh = cur.hess;
            for k in 0..3 {
                hh[(k, k)] += eps;
            }
            chol = hh.cholesky();
            if chol.is_some() {
                break;
            }
            eps *= 1e3;
        }
        let Some(ch) = chol else {
            return Err(DualFailure { status: "SingularNewtonMatrix", iterations: it, residual: r });
        };
        let mut dy = ch.solve(&cur.grad);
        let cap = 10.0 * (rho + cur.y.norm());
        let nd = dy.norm();
        if nd > cap {
            dy *= cap / nd;
        }
        let slope = cur.grad.dot(&dy);
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let trial = point(cur.y + dy * t, tau_s, rho, w_s, &mut eval);
            let armijo = trial.d >= cur.d + 1e-4 * t * slope;
            // near the solution D changes by less than its rounding error: accept a step that
            // halves the residual without decreasing D beyond that error (of the size of D's
            // terms, which cancel: bounding it by |D| rejected full Newton steps that solved the
            // problem, and the iteration then stalled on 1e-11 residuals until its cap)
            let flat =
                trial.d >= cur.d - 1e-14 * (1.0 + cur.d_scale.max(trial.d_scale)) && trial.grad.amax() <= 0.5 * r;
            if armijo || flat {
                cur = trial;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            // the caller's buffer holds a rejected trial: the failure makes it discard the step
            return Err(DualFailure { status: "LineSearchFailed", iterations: it + 1, residual: r });
        }
    }
    unreachable!("the loop returns at it == max_iter")
}

/// The duality-gap part of the KKT check of a converged point, for both allocators: `primal` is
/// the blocks' part of the primal objective at `x(y)` and `zf = tau_s - G x(y)` the slack that
/// `x(y)` leaves. With the slack terms of `zf` added, primal and dual objective must agree within
/// rounding (`1e-9` relative) plus what the stopping residual `zf - z(y)` can account for (its
/// size times `10 (|y| + rho)`, a bound on the slack terms' slope).
pub(crate) fn check_gap(
    sol: &DualSolution,
    primal: f64,
    zf: &Vector3<f64>,
    rho: f64,
    w_s: f64,
) -> std::result::Result<(), DualFailure> {
    let nz = zf.norm();
    let primal = primal + rho * nz + 0.5 * w_s * nz * nz;
    let gap = primal - sol.dual;
    let bound = 1e-9 * (1.0 + primal.abs() + sol.dual.abs()) + 10.0 * (sol.y.norm() + rho) * (zf - sol.z).amax();
    if gap.abs().partial_cmp(&bound) != Some(std::cmp::Ordering::Less) && gap.abs() != bound {
        return Err(DualFailure { status: "KktCheckFailed(duality gap)", iterations: sol.iterations, residual: 0.0 });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconstrained_blocks_give_the_linear_least_squares_solution() {
        // one 3-dim "block" per coordinate with x in R (no constraint), W = 1, c = 0, G = I:
        // min 1/2 |x|^2 + rho |z| + w_s/2 |z|^2, x + z = t. For |t| small enough that the exact
        // penalty holds (|y| = |x| <= rho), z = 0 and x = t; the dual multiplier is y = x.
        let t = Vector3::new(0.3, -0.2, 0.1);
        let mut x = Vector3::zeros();
        let sol = solve(&Vector3::zeros(), &t, 1e3, 1e4, 20, |y| {
            x = *y;
            BlockSum { conj: 0.5 * y.norm_squared(), gx: *y, h: Matrix3::identity() }
        })
        .unwrap();
        // within the stopping residual 1e-12 (x = t - residual here)
        assert!((x - t).amax() <= 1e-12, "{x:?}");
        assert_eq!(sol.z, Vector3::zeros());
        // rho small: the slack is active, the 2-norm stationarity x = y, z = y (|y| - rho)/(w_s |y|)
        let (rho, ws) = (0.1, 2.0);
        let sol = solve(&Vector3::zeros(), &t, rho, ws, 50, |y| {
            x = *y;
            BlockSum { conj: 0.5 * y.norm_squared(), gx: *y, h: Matrix3::identity() }
        })
        .unwrap();
        // closed form: y = x, z = t - x along t: |x| + (|x| - rho)/ws = |t|
        let nx = (t.norm() + rho / ws) / (1.0 + 1.0 / ws);
        assert!((x - t * (nx / t.norm())).amax() <= 1e-12, "{x:?}");
        assert!((sol.z + x - t).amax() <= 1e-12);
    }

    #[test]
    fn the_iteration_cap_is_an_error_with_numbers() {
        let t = Vector3::new(0.3, -0.2, 0.1);
        let e = solve(&Vector3::zeros(), &t, 1e3, 1e4, 0, |y| BlockSum {
            conj: 0.5 * y.norm_squared(),
            gx: *y,
            h: Matrix3::identity(),
        })
        .unwrap_err();
        assert_eq!(e.status, "MaxIterations");
        assert!((e.residual - 0.3).abs() < 1e-15, "{e}");
    }
}
