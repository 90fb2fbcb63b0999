//! The static balance problem: the largest scale `s` of an environmental load `tau_env` that the
//! thrusters can balance, `sum_i T_i t_i + s tau_env + tau_fixed = 0`, as a second-order-cone
//! program solved with Clarabel (one per combination of convex pieces; see [`super::thrusters`]).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use nalgebra::Vector3;

use super::thrusters::{CapThruster, ForceSet, Piece};
use crate::error::{MarineError, Result};

/// Upper bound on the scale `s` (a load that needs no thrust has capability "unbounded", reported
/// as this value).
pub const S_CAP: f64 = 1.0e6;

/// Optimal balance found for one load.
#[derive(Debug, Clone, PartialEq)]
pub struct Balance {
    /// Largest attainable scale of the load (1 = exactly the load; >= 1 means it can be held).
    pub s: f64,
    /// Force of each active thruster in the body plane `(t_x, t_y)`, N, in the order given.
    pub thrust: Vec<(f64, f64)>,
    /// Clarabel iterations summed over the piece combinations.
    pub iterations: u32,
}

/// Solves `max s` such that the active thrusters balance `s tau_env + tau_fixed`.
///
/// `active` are the thrusters available; `tau_fixed` is a constant generalised force already
/// acting (e.g. a thruster stalled at a fixed thrust), N, N, N m.
pub fn max_scale(active: &[&CapThruster], tau_env: &Vector3<f64>, tau_fixed: &Vector3<f64>) -> Result<Balance> {
    // An upper bound on s keeps the cone program bounded and well scaled:
    // s |tau|_1 <= sum_i |T_i t_i|_1 + |tau_fixed|_1 <= sum_i f_i (2 + |x_i| + |y_i|) + |tau_fixed|_1.
    let capacity: f64 =
        active.iter().map(|t| rating(t) * (2.0 + t.x.abs() + t.y.abs())).sum::<f64>() + tau_fixed.abs().sum();
    let tau_1 = tau_env.abs().sum();
    if tau_1 <= 1e-12 * capacity.max(1.0) {
        // no load to balance: capability unbounded if the fixed part can be balanced at all
        let zero = Vector3::zeros();
        let base = if tau_fixed.abs().sum() > 0.0 { max_scale(active, tau_fixed, &zero)?.s >= 1.0 } else { true };
        return Ok(Balance {
            s: if base { S_CAP } else { 0.0 },
            thrust: vec![(0.0, 0.0); active.len()],
            iterations: 0,
        });
    }
    let s_bound = (capacity / tau_1).min(S_CAP);
    let pieces: Vec<Vec<Piece>> = active.iter().map(|t| t.pieces()).collect();
    // enumerate combinations of pieces (fixed thrusters contribute one "piece")
    let counts: Vec<usize> = pieces.iter().map(|p| p.len().max(1)).collect();
    let total: usize = counts.iter().product();
    if total > 4096 {
        return Err(MarineError::config(
            "capability.thrusters",
            format!("{total} combinations of convex pieces"),
            "at most 4096 (fewer forbidden/reduced sectors)",
        ));
    }
    let mut best: Option<Balance> = None;
    let mut iterations = 0;
    let mut choice = vec![0usize; active.len()];
    for combo in 0..total {
        let mut c = combo;
        for (k, n) in counts.iter().enumerate() {
            choice[k] = c % n;
            c /= n;
        }
        match solve_one(active, &pieces, &choice, tau_env, tau_fixed, s_bound)? {
            Outcome::Solved(b) => {
                iterations += b.iterations;
                if best.as_ref().is_none_or(|x| b.s > x.s) {
                    best = Some(b);
                }
            }
            Outcome::Infeasible(it) => iterations += it,
        }
    }
    match best {
        Some(mut b) => {
            b.iterations = iterations;
            Ok(b)
        }
        // every piece combination infeasible: even s = 0 cannot be balanced (tau_fixed too large)
        None => Ok(Balance { s: 0.0, thrust: vec![(0.0, 0.0); active.len()], iterations }),
    }
}

fn rating(t: &CapThruster) -> f64 {
    match t.set {
        ForceSet::Azimuth { f_max, .. } => f_max,
        ForceSet::Fixed { f_min, f_max, .. } => f_max.max(-f_min),
    }
}

enum Outcome {
    Solved(Balance),
    Infeasible(u32),
}

#[allow(non_snake_case)]
fn solve_one(
    active: &[&CapThruster],
    pieces: &[Vec<Piece>],
    choice: &[usize],
    tau: &Vector3<f64>,
    tau_fixed: &Vector3<f64>,
    s_bound: f64,
) -> Result<Outcome> {
    // Scaling (Clarabel is sensitive to badly scaled data): forces in units of the largest
    // rating f_ref, lengths in units of the largest lever arm l_ref; s is scale-free.
    let f_ref = active.iter().map(|t| rating(t)).fold(0.0_f64, f64::max).max(1e-12);
    let l_ref = active.iter().map(|t| t.x.abs().max(t.y.abs())).fold(1e-3_f64, f64::max);
    let tau = Vector3::new(tau[0] / f_ref, tau[1] / f_ref, tau[2] / (f_ref * l_ref));
    let tau_fixed = Vector3::new(tau_fixed[0] / f_ref, tau_fixed[1] / f_ref, tau_fixed[2] / (f_ref * l_ref));
    // variable layout
    let mut col = Vec::with_capacity(active.len());
    let mut n = 0;
    for t in active {
        col.push(n);
        n += match t.set {
            ForceSet::Azimuth { .. } => 2,
            ForceSet::Fixed { .. } => 1,
        };
    }
    let s_col = n;
    n += 1;
    let (mut I, mut J, mut V) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut push = |i: usize, j: usize, v: f64| {
        if v != 0.0 {
            I.push(i);
            J.push(j);
            V.push(v);
        }
    };
    // rows 0..3: equality  sum T_i t_i + s tau = -tau_fixed   (A x + z = b with z = 0)
    for (k, t) in active.iter().enumerate() {
        let j = col[k];
        match t.set {
            ForceSet::Azimuth { .. } => {
                push(0, j, 1.0);
                push(1, j + 1, 1.0);
                push(2, j, -t.y / l_ref);
                push(2, j + 1, t.x / l_ref);
            }
            ForceSet::Fixed { alpha, .. } => {
                let (sa, ca) = alpha.sin_cos();
                push(0, j, ca);
                push(1, j, sa);
                push(2, j, (t.x * sa - t.y * ca) / l_ref);
            }
        }
    }
    for r in 0..3 {
        push(r, s_col, tau[r]);
    }
    b.extend([-tau_fixed[0], -tau_fixed[1], -tau_fixed[2]]);
    let mut row = 3;
    // nonnegative rows: A x <= b
    let mut n_nonneg = 0;
    push(row, s_col, -1.0); // -s <= 0
    b.push(0.0);
    row += 1;
    push(row, s_col, 1.0); // s <= s_bound
    b.push(s_bound);
    row += 1;
    n_nonneg += 2;
    for (k, t) in active.iter().enumerate() {
        let j = col[k];
        match t.set {
            ForceSet::Fixed { f_min, f_max, .. } => {
                push(row, j, 1.0);
                b.push(f_max / f_ref);
                push(row + 1, j, -1.0);
                b.push(-f_min / f_ref);
                row += 2;
                n_nonneg += 2;
            }
            ForceSet::Azimuth { .. } => {
                let p = pieces[k][choice[k]];
                if p.width < std::f64::consts::TAU - 1e-12 {
                    // angle(t) >= a: left normal of a, (-sin a, cos a) . t >= 0
                    let (s0, c0) = p.a.sin_cos();
                    push(row, j, s0);
                    push(row, j + 1, -c0);
                    b.push(0.0);
                    // angle(t) <= a + w: right normal of the end ray, (sin e, -cos e) . t >= 0
                    let (s1, c1) = (p.a + p.width).sin_cos();
                    push(row + 1, j, -s1);
                    push(row + 1, j + 1, c1);
                    b.push(0.0);
                    row += 2;
                    n_nonneg += 2;
                }
            }
        }
    }
    // second-order cones: (r; tx; ty) with b - A x = (r, tx, ty)
    let mut n_soc = 0;
    for (k, t) in active.iter().enumerate() {
        if let ForceSet::Azimuth { .. } = t.set {
            let j = col[k];
            let p = pieces[k][choice[k]];
            b.push(p.radius / f_ref);
            push(row + 1, j, -1.0);
            b.push(0.0);
            push(row + 2, j + 1, -1.0);
            b.push(0.0);
            row += 3;
            n_soc += 1;
        }
    }
    let m = row;
    let A = CscMatrix::new_from_triplets(m, n, I, J, V);
    let P = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    q[s_col] = -1.0;
    let mut cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(3), NonnegativeConeT(n_nonneg)];
    cones.extend(std::iter::repeat_n(SecondOrderConeT(3), n_soc));
    // Tight tolerances first; if Clarabel stalls (degenerate optimum at s = 0, say), retry once
    // with looser tolerances before reporting a solver error.
    let run = |tol: f64| -> Result<DefaultSolver<f64>> {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .build()
            .map_err(|e| MarineError::solver("clarabel", "settings", 0, e.to_string()))?;
        let mut sv = DefaultSolver::new(&P, &q, &A, &b, &cones, settings)
            .map_err(|e| MarineError::solver("clarabel", "setup", 0, e.to_string()))?;
        sv.solve();
        Ok(sv)
    };
    let stalled = |sv: &DefaultSolver<f64>| {
        matches!(
            sv.solution.status,
            SolverStatus::InsufficientProgress | SolverStatus::MaxIterations | SolverStatus::NumericalError
        )
    };
    let mut solver = run(1e-10)?;
    if stalled(&solver) {
        solver = run(1e-8)?;
    }
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let thrust = active
                .iter()
                .enumerate()
                .map(|(k, t)| match t.set {
                    ForceSet::Azimuth { .. } => (sol.x[col[k]] * f_ref, sol.x[col[k] + 1] * f_ref),
                    ForceSet::Fixed { alpha, .. } => {
                        let (sa, ca) = alpha.sin_cos();
                        (sol.x[col[k]] * ca * f_ref, sol.x[col[k]] * sa * f_ref)
                    }
                })
                .collect();
            Ok(Outcome::Solved(Balance { s: sol.x[s_col].max(0.0), thrust, iterations: sol.iterations }))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Outcome::Infeasible(sol.iterations))
        }
        other => Err(MarineError::solver(
            "clarabel",
            format!("{other:?}"),
            sol.iterations,
            format!("capability SOCP with {n} variables, primal residual {:e}", sol.r_prim),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn azimuth(x: f64, y: f64, f_max: f64) -> CapThruster {
        CapThruster { name: "a".into(), x, y, set: ForceSet::Azimuth { f_max, forbidden: vec![], reduced: vec![] } }
    }

    #[test]
    fn one_azimuth_at_the_origin_balances_up_to_its_rating() {
        let t = azimuth(0.0, 0.0, 100.0);
        let tau = Vector3::new(30.0, 40.0, 0.0); // |tau| = 50 -> s = 2
        let b = max_scale(&[&t], &tau, &Vector3::zeros()).unwrap();
        assert_relative_eq!(b.s, 2.0, epsilon = 1e-7);
        assert_relative_eq!(b.thrust[0].0, -60.0, epsilon = 1e-5);
        assert_relative_eq!(b.thrust[0].1, -80.0, epsilon = 1e-5);
    }

    #[test]
    fn a_pure_moment_needs_two_thrusters() {
        // two azimuths at x = +-10: moment N = 10 (ty1 - ty2) <= 10 * 2 f_max
        let (a, b) = (azimuth(10.0, 0.0, 5.0), azimuth(-10.0, 0.0, 5.0));
        let tau = Vector3::new(0.0, 0.0, 50.0);
        let r = max_scale(&[&a, &b], &tau, &Vector3::zeros()).unwrap();
        assert_relative_eq!(r.s, 2.0, epsilon = 1e-7);
        let one = max_scale(&[&a], &tau, &Vector3::zeros()).unwrap();
        assert_relative_eq!(one.s, 0.0, epsilon = 1e-7); // one thruster at x=10 cannot give a pure moment
    }

    #[test]
    fn fixed_thrusters_respect_their_bounds() {
        let main = CapThruster {
            name: "m".into(),
            x: -5.0,
            y: 0.0,
            set: ForceSet::Fixed { alpha: 0.0, f_min: -20.0, f_max: 100.0 },
        };
        // load pushes the vessel forward (+x): thruster must pull back, limited to 20 N
        let r = max_scale(&[&main], &Vector3::new(10.0, 0.0, 0.0), &Vector3::zeros()).unwrap();
        assert_relative_eq!(r.s, 2.0, epsilon = 1e-7);
        let r = max_scale(&[&main], &Vector3::new(-10.0, 0.0, 0.0), &Vector3::zeros()).unwrap();
        assert_relative_eq!(r.s, 10.0, epsilon = 1e-6);
    }

    #[test]
    fn forbidden_sector_is_never_used() {
        let t = CapThruster {
            name: "a".into(),
            x: 0.0,
            y: 0.0,
            set: ForceSet::Azimuth { f_max: 10.0, forbidden: vec![(-0.5, 0.5)], reduced: vec![] },
        };
        // the load needs thrust straight ahead (alpha = 0), which is forbidden: only the sector edges help,
        // but an edge thrust also has a sway component that cannot be cancelled -> s = 0
        let r = max_scale(&[&t], &Vector3::new(-1.0, 0.0, 0.0), &Vector3::zeros()).unwrap();
        assert!(r.s.abs() < 1e-7, "{r:?}");
        // astern is free
        let r = max_scale(&[&t], &Vector3::new(1.0, 0.0, 0.0), &Vector3::zeros()).unwrap();
        assert_relative_eq!(r.s, 10.0, epsilon = 1e-6);
    }
}
