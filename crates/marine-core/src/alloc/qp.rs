//! Constrained thrust allocation as a second-order-cone QP solved by Clarabel.
//!
//! Variables `[x_1 .. x_n (2 each); z (3); e]`: the normalised extended thrusts `x_i = t_i / f_max,i`,
//! `t_i = f_i [cos a_i; sin a_i]` (eq 4.66), the slack `z` on the normalised generalised force
//! `tau_s = tau / sigma` and an epigraph variable `e` of its norm (`G = diag(1/sigma) A diag(f_max)`,
//! eq 4.67). Problem per step:
//!
//! ```text
//! min  1/2 sum_i w_i |x_i|^2 + 1/2 w_c sum_i |x_i - x_i,prev|^2 + rho e + 1/2 w_s |z|^2
//! s.t. G x + z = tau_s                                  (zero cone: eq 4.67 with slack)
//!      |z| <= e                                         (second-order cone, dimension 4)
//!      |x_i| <= 1                                       (second-order cone: thrust circle)
//!      x_i in the convex sector S_i(k)                 (two half-planes: azimuth rate, forbidden sectors)
//! ```
//!
//! `sigma_j` normalises the generalised force (sum of f_max for forces, sum of f_max |l_i| for the
//! moment). The 2-norm slack term `rho |z|` is an exact penalty: for `rho` above the norm of the
//! multiplier of the equality, `z = 0` whenever `tau` is attainable; when it is not, both slack
//! terms are increasing functions of `|z|`, so the result is the (sigma-weighted) least-squares fit
//! of `tau` over the attainable set, up to the small thrust-cost terms.
//!
//! Sector S_i(k): the admissible azimuths reachable in one step, `[a_prev - r h, a_prev + r h]` minus
//! the forbidden sectors, restricted to the connected interval containing `a_prev` and, when that
//! interval spans more than pi, to the half-plane of span pi inside it closest to being centred on
//! `a_prev` (convexification, conservative). No rate limit and no forbidden sector: the two rows are
//! kept as `0 <= 1`.
//!
//! Formulation choices (the "qpfast" subsection of DESIGN.md §4): the normalisation makes every
//! coefficient O(1) (the 6-azimuth bench needs 8-9 instead of ~19 interior-point iterations); the
//! single slack cone replaces the L1 split `s_plus - s_minus` (KKT `7n + 11` instead of `7n + 15`
//! rows); the slack becomes isotropic (2-norm) instead of L1. Eliminating `z` would save 6 more rows
//! but puts the constant `w_s |tau_s|^2 / 2` into the objective, and Clarabel's relative-gap test
//! then stops before the thrusts are optimal.
//!
//! Warm re-solve: one `DefaultSolver` is built at construction and kept; each step updates `q`
//! (change penalty), `b` (tau, inactive sector rows) and the values of `A` (sector
//! rows) in place with a fixed sparsity pattern (`update_q`, `update_b`, `update_A`), so the KKT
//! symbolic factorisation and all solver workspaces are reused. Clarabel (interior point) restarts
//! its iterates from its own initial point.
//!
//! Robustness: about one warm solve in 1e4 on CyberShip 3 demands stalls (zero residuals, duality
//! gap stuck at a few %; also with the earlier formulation); the step is then re-solved by a
//! second, pre-built solver with other settings (no equilibration, step fraction 0.99, iterative
//! refinement), see [`QpAllocator::fallback_use`].
//!
//! Idle thrusters: a thruster is idle when its solved thrust is exactly zero, or below
//! `1e-9 f_max` and below `1e-6` times the largest thrust of the step (interior-point residue), or
//! when `v_i = c_i + G_i^T y` (its minimiser of the Lagrangian without limits, times `W_i`; `y`
//! the multiplier of the equality) lies in the polar cone of its step's sector, where the exact
//! optimal thrust is zero (the demand it could help with is more than pi/2 beyond both edges of
//! its reachable arc). An idle thruster has no defined direction; it turns, within its admissible
//! interval of the step, towards `v_i` (the descent direction of the objective at `t_i = 0`; the
//! long way round when the short way crosses a forbidden sector), so that a thruster whose useful
//! direction lies outside its rate-limited sector is not locked out. With the angle held (or
//! taken from `atan2(0, 0)`), an unused thruster never turns and the demand stays unmet: CyberShip
//! 3 with sway demand and thrusters starting at 0 rad, and a demand behind every thruster (then
//! every thrust is exactly 0). The rule depends on the solution only through `y` and the
//! zero/non-zero thrust pattern, so both solvers turn idle thrusters alike (Clarabel's residue
//! thrusts in the polar cone carry no direction).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DVector, Matrix3, Vector3};
use std::f64::consts::PI;

use super::active_set::{self, BlockSum, DualFailure};
use super::{
    AllocOutput, AzimuthGeometry, QP_MAX_ITER, QP_RHO_SLACK, QP_TOL, QP_TOL_GAP, QP_W_SLACK, QpSolver,
    check_qp_weights, clarabel_settings, slack_columns, solver_err,
};
use crate::error::{MarineError, Result, check};
use crate::math::ssa;

/// Settings of [`QpAllocator`]. Angles in rad, rates in rad/s, thrusts in N.
#[derive(Debug, Clone, PartialEq)]
pub struct QpConfig {
    /// Thrust limits f_max,i (N, > 0).
    pub f_max: Vec<f64>,
    /// Azimuth rate limits (rad/s, > 0; `f64::INFINITY` = none).
    pub rate_max: Vec<f64>,
    /// Forbidden sectors per thruster: `(start, end)` (rad), the open arc swept counter-clockwise
    /// in angle from `start` to `end` (width `(end - start) mod 2 pi`, in (0, 2 pi)).
    pub forbidden: Vec<Vec<(f64, f64)>>,
    /// Initial azimuth angles (rad); must lie outside the forbidden sectors.
    pub alpha0: Vec<f64>,
    /// Thrust weights w_i (> 0) on the normalised thrust.
    pub w_thrust: Vec<f64>,
    /// Weight w_c (>= 0) on the change of normalised extended thrust between steps.
    pub w_change: f64,
    /// Weight rho (> 0) of the 2-norm of the normalised slack (exact penalty).
    pub rho_slack: f64,
    /// Quadratic slack weight w_s (> 0), on the normalised slack.
    pub w_slack: f64,
    /// Sample time h (s, > 0).
    pub h: f64,
    /// Solver (default [`QpSolver::ActiveSet`], Clarabel as its checked fallback).
    pub solver: QpSolver,
    /// Iteration limit of each solver (active-set Newton iterations; Clarabel interior-point
    /// iterations), >= 1.
    pub max_iter: u32,
    /// Clarabel feasibility tolerance (primal and dual residuals, relative).
    pub tol: f64,
    /// Clarabel duality-gap tolerance (absolute and relative).
    pub tol_gap: f64,
}

impl QpConfig {
    /// Defaults for `n` thrusters with limits `f_max`: no rate limits, no forbidden sectors,
    /// `w_i = 1`, `w_c = 0`, `rho = 1e3`, `w_s = 1e4`, the active-set solver with Clarabel fallback,
    /// `max_iter = 50`, `tol = 1e-10`, `tol_gap = 1e-8`.
    pub fn new(f_max: &[f64], h: f64) -> Self {
        let n = f_max.len();
        Self {
            f_max: f_max.to_vec(),
            rate_max: vec![f64::INFINITY; n],
            forbidden: vec![Vec::new(); n],
            alpha0: vec![0.0; n],
            w_thrust: vec![1.0; n],
            w_change: 0.0,
            rho_slack: QP_RHO_SLACK,
            w_slack: QP_W_SLACK,
            h,
            solver: QpSolver::ActiveSet,
            max_iter: QP_MAX_ITER,
            tol: QP_TOL,
            tol_gap: QP_TOL_GAP,
        }
    }
}

/// Constrained QP allocator (module docs give the problem). Allocation-free in `allocate` apart
/// from Clarabel's internal work.
pub struct QpAllocator {
    geom: AzimuthGeometry,
    cfg: QpConfig,
    solver: DefaultSolver<f64>,
    sigma: Vector3<f64>,
    a_nz: Vec<f64>,
    /// nzval positions of the sector rows: per thruster `[tx_row1, tx_row2, ty_row1, ty_row2]`.
    sector_idx: Vec<[usize; 4]>,
    /// Scaled equality matrix G per thruster: `[G(0, tx), G(2, tx), G(1, ty), G(2, ty)]`.
    g_eq: Vec<[f64; 4]>,
    q: Vec<f64>,
    b: Vec<f64>,
    alpha_prev: Vec<f64>,
    t_prev: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    lo_abs: Vec<f64>,
    hi_abs: Vec<f64>,
    out: AllocOutput,
    /// Sector directions of the step per thruster: `[cos lo, sin lo, cos hi, sin hi]` (absolute angles).
    dirs: Vec<[f64; 4]>,
    /// Whether thruster i has sector rows this step.
    cons: Vec<bool>,
    /// Solution of the step: normalised extended thrusts x (2n).
    xs: Vec<f64>,
    /// Multiplier of the equality rows in Clarabel's sign (`W x - c = -G^T y_eq` for a free thruster).
    y_eq: Vector3<f64>,
    last_iterations: u32,
    last_status: SolverStatus,
    last_active_set: bool,
    /// Second solver (other settings) used when the primary does not converge.
    fallback: DefaultSolver<f64>,
    last_fallback: bool,
    fallbacks: u64,
}

impl std::fmt::Debug for QpAllocator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QpAllocator").field("geom", &self.geom).field("cfg", &self.cfg).finish_non_exhaustive()
    }
}

impl QpAllocator {
    /// Builds the problem and the solver; validates every field of `cfg`.
    #[allow(non_snake_case)]
    pub fn new(geom: AzimuthGeometry, cfg: QpConfig) -> Result<Self> {
        let n = geom.n();
        check::len("alloc.qp.f_max", cfg.f_max.len(), n)?;
        check::len("alloc.qp.rate_max", cfg.rate_max.len(), n)?;
        check::len("alloc.qp.forbidden", cfg.forbidden.len(), n)?;
        check::len("alloc.qp.alpha0", cfg.alpha0.len(), n)?;
        check::len("alloc.qp.w_thrust", cfg.w_thrust.len(), n)?;
        for i in 0..n {
            check::positive(&format!("alloc.qp.f_max[{i}]"), cfg.f_max[i])?;
            check::positive(&format!("alloc.qp.w_thrust[{i}]"), cfg.w_thrust[i])?;
            check::finite(&format!("alloc.qp.alpha0[{i}]"), cfg.alpha0[i])?;
            let r = cfg.rate_max[i];
            if r.is_nan() || r <= 0.0 {
                return Err(MarineError::config(format!("alloc.qp.rate_max[{i}]"), r, "> 0 (rad/s) or inf"));
            }
            for (k, &(s, e)) in cfg.forbidden[i].iter().enumerate() {
                let field = format!("alloc.qp.forbidden[{i}][{k}]");
                check::finite(&field, s)?;
                check::finite(&field, e)?;
                let w = (e - s).rem_euclid(2.0 * PI);
                if w <= 0.0 || w >= 2.0 * PI - 1e-9 {
                    return Err(MarineError::config(field, format!("({s}, {e})"), "a sector of width in (0, 2 pi)"));
                }
                let rel = (cfg.alpha0[i] - s).rem_euclid(2.0 * PI);
                if rel > 0.0 && rel < w {
                    return Err(MarineError::config(
                        format!("alloc.qp.alpha0[{i}]"),
                        cfg.alpha0[i],
                        format!("an angle outside the forbidden sector ({s}, {e})"),
                    ));
                }
            }
        }
        check_qp_weights("alloc.qp", cfg.w_change, cfg.rho_slack, cfg.w_slack, cfg.h)?;
        let settings = clarabel_settings("alloc.qp", cfg.max_iter, cfg.tol, cfg.tol_gap)?;

        let fsum: f64 = cfg.f_max.iter().sum();
        let msum: f64 = (0..n).map(|i| cfg.f_max[i] * geom.lx()[i].hypot(geom.ly()[i])).sum::<f64>().max(1e-6 * fsum);
        let sigma = Vector3::new(fsum, fsum, msum);

        // scaled equality matrix G (3 x 2n): G x = tau / sigma for x_i = t_i / f_max,i; per thruster
        // [G(0, tx), G(2, tx), G(1, ty), G(2, ty)]
        let g_eq: Vec<[f64; 4]> = (0..n)
            .map(|i| {
                let fm = cfg.f_max[i];
                [fm / sigma[0], -geom.ly()[i] * fm / sigma[2], fm / sigma[1], geom.lx()[i] * fm / sigma[2]]
            })
            .collect();
        // column c of G as (row, value) pairs
        let g_col = |c: usize| -> [(usize, f64); 2] {
            let g = g_eq[c / 2];
            if c.is_multiple_of(2) { [(0, g[0]), (2, g[1])] } else { [(1, g[2]), (2, g[3])] }
        };

        let nx = 2 * n + 4;
        // variables: x (2n), z (3), e; rows: 0..3 equality G x + z = tau_s, 3..3+2n sector
        // half-planes, then the slack cone (e, z) (4 rows), then 3 SOC rows per thruster
        let r_sec = 3;
        let r_slk = r_sec + 2 * n;
        let r_soc = r_slk + 4;
        let m = r_soc + 3 * n;

        // P (upper triangular, CSC): diag(w_i + w_c) on x, w_s on z, nothing on e
        let mut p_colptr = vec![0usize];
        let mut p_row = Vec::new();
        let mut p_val = Vec::new();
        for c in 0..nx {
            if c < 2 * n + 3 {
                p_row.push(c);
                p_val.push(if c < 2 * n { cfg.w_thrust[c / 2] + cfg.w_change } else { cfg.w_slack });
            }
            p_colptr.push(p_row.len());
        }
        let P = CscMatrix::new(nx, nx, p_colptr, p_row, p_val);

        // A (CSC)
        let mut colptr = vec![0usize];
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        let mut sector_idx = vec![[0usize; 4]; n];
        for c in 0..2 * n {
            let i = c / 2;
            // equality rows (G), sector rows (values set per step), thruster SOC row (-1)
            for (r, v) in g_col(c) {
                rows.push(r);
                vals.push(v);
            }
            sector_idx[i][2 * (c % 2)] = vals.len();
            sector_idx[i][2 * (c % 2) + 1] = vals.len() + 1;
            rows.extend_from_slice(&[r_sec + 2 * i, r_sec + 2 * i + 1]);
            vals.extend_from_slice(&[0.0, 0.0]);
            rows.push(r_soc + 3 * i + 1 + c % 2);
            vals.push(-1.0);
            colptr.push(rows.len());
        }
        slack_columns(r_slk, &mut colptr, &mut rows, &mut vals);
        let a_nz = vals.clone();
        let A = CscMatrix::new(m, nx, colptr, rows, vals);

        let mut q = vec![0.0; nx];
        q[2 * n + 3] = cfg.rho_slack;
        let mut b = vec![0.0; m];
        for i in 0..n {
            b[r_soc + 3 * i] = 1.0;
        }
        let mut cones = vec![
            SupportedConeT::ZeroConeT(3),
            SupportedConeT::NonnegativeConeT(2 * n),
            SupportedConeT::SecondOrderConeT(4),
        ];
        cones.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(3)));

        // fallback for the rare stalls of the primary (duality gap stuck at a few % with zero
        // residuals, ~1 in 1e4 warm solves on CyberShip 3 demands, also before the reformulation):
        // no equilibration, step fraction 0.99, iterative refinement on
        let mut fb_settings = settings.clone();
        fb_settings.equilibrate_enable = false;
        fb_settings.max_step_fraction = 0.99;
        fb_settings.iterative_refinement_enable = true;
        let solver = DefaultSolver::new(&P, &q, &A, &b, &cones, settings)
            .map_err(|e| solver_err(SolverStatus::Unsolved, 0, format!("setup failed: {e}")))?;
        let fallback = DefaultSolver::new(&P, &q, &A, &b, &cones, fb_settings)
            .map_err(|e| solver_err(SolverStatus::Unsolved, 0, format!("setup failed: {e}")))?;

        let alpha_prev: Vec<f64> = cfg.alpha0.iter().map(|&a| ssa(a)).collect();
        let mut out = AllocOutput::zeros(n);
        out.alpha.copy_from_slice(&alpha_prev);
        Ok(Self {
            geom,
            sigma,
            solver,
            a_nz,
            sector_idx,
            g_eq,
            q,
            b,
            alpha_prev,
            t_prev: vec![0.0; 2 * n],
            lo: vec![-PI; n],
            hi: vec![PI; n],
            lo_abs: vec![-PI; n],
            hi_abs: vec![PI; n],
            out,
            dirs: vec![[1.0, 0.0, 1.0, 0.0]; n],
            cons: vec![false; n],
            xs: vec![0.0; 2 * n],
            y_eq: Vector3::zeros(),
            cfg,
            last_iterations: 0,
            last_status: SolverStatus::Unsolved,
            last_active_set: false,
            fallback,
            last_fallback: false,
            fallbacks: 0,
        })
    }

    /// Admissible azimuth interval of thruster i for this step, relative to its previous angle:
    /// returns `(lo, hi, constrained)`.
    fn sector(&self, i: usize) -> (f64, f64, bool) {
        let d = (self.cfg.rate_max[i] * self.cfg.h).min(PI);
        let (mut lo, mut hi) = self.free_arc(i, d);
        let constrained = d < PI || !self.cfg.forbidden[i].is_empty();
        if !constrained {
            return (-PI, PI, false);
        }
        if hi - lo > PI {
            let c = 0.0_f64.clamp(lo + PI / 2.0, hi - PI / 2.0);
            lo = c - PI / 2.0;
            hi = c + PI / 2.0;
        }
        (lo, hi, constrained)
    }

    /// The admissible arc of thruster i within `[-d, d]` of its previous angle (relative, `lo <= 0
    /// <= hi`): `[-d, d]` minus the forbidden sectors, the connected part containing the previous
    /// angle. `d = 2 pi` gives the whole free arc (no rate limit).
    fn free_arc(&self, i: usize, d: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (-d, d);
        let ap = self.alpha_prev[i];
        for &(s, e) in &self.cfg.forbidden[i] {
            let w = (e - s).rem_euclid(2.0 * PI);
            let a = ssa(s - ap);
            // a = 0: a_prev on the sector's start, the sector lies ahead (counter-clockwise)
            if a >= 0.0 {
                hi = hi.min(a);
                lo = lo.max(a + w - 2.0 * PI);
            } else {
                // a < 0: the sector lies behind (its end <= 0 as a_prev is admissible)
                lo = lo.max((a + w).min(0.0));
                hi = hi.min(a + 2.0 * PI);
            }
        }
        (lo, hi)
    }

    /// The step's turn of an idle thruster i towards the absolute direction `target` (rad),
    /// relative to its previous angle and within the step's interval `[lo, hi]`: the short way
    /// round, or the long way when the short way crosses a forbidden sector and the long way
    /// reaches `target` (a target inside a forbidden sector: the short way, to the sector's edge).
    fn turn_towards(&self, i: usize, target: f64) -> f64 {
        let mut rel = ssa(target - self.alpha_prev[i]);
        if !self.cfg.forbidden[i].is_empty() {
            let (flo, fhi) = self.free_arc(i, 2.0 * PI);
            let other = if rel > 0.0 { rel - 2.0 * PI } else { rel + 2.0 * PI };
            if !(flo..=fhi).contains(&rel) && (flo..=fhi).contains(&other) {
                rel = other;
            }
        }
        rel.clamp(self.lo[i], self.hi[i])
    }

    /// Sets the step's sectors (`lo`, `hi`, their directions and flags) from the previous angles
    /// and returns the normalised demand `tau_s`.
    fn prepare(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        let n = self.geom.n();
        for i in 0..n {
            let (lo, hi, constrained) = self.sector(i);
            self.lo[i] = lo;
            self.hi[i] = hi;
            let (alo, ahi) = (self.alpha_prev[i] + lo, self.alpha_prev[i] + hi);
            self.lo_abs[i] = alo;
            self.hi_abs[i] = ahi;
            let (sl, cl) = alo.sin_cos();
            let (sh, ch) = ahi.sin_cos();
            self.dirs[i] = [cl, sl, ch, sh];
            self.cons[i] = constrained;
        }
        tau.component_div(&self.sigma)
    }

    /// Both solvers on this step's problem (state unchanged): the normalised extended thrusts x
    /// (2n) of the active-set method, or its failure, and of a reference Clarabel solve with the
    /// tolerances `tol` (feasibility and gap, 200 iterations) on a copy of the step's state.
    #[cfg(test)]
    #[allow(clippy::type_complexity)]
    fn solve_both(
        &mut self,
        tau: &Vector3<f64>,
        tol: f64,
    ) -> (std::result::Result<Vec<f64>, DualFailure>, Vec<f64>, SolverStatus, [f64; 2]) {
        let mut cfg = self.cfg.clone();
        cfg.tol = tol;
        cfg.tol_gap = tol;
        cfg.max_iter = 200;
        cfg.solver = QpSolver::Clarabel;
        let mut reference = QpAllocator::new(self.geom.clone(), cfg).unwrap();
        reference.alpha_prev.copy_from_slice(&self.alpha_prev);
        reference.t_prev.copy_from_slice(&self.t_prev);
        let tau_r = reference.prepare(tau);
        reference.solve_clarabel(tau, &tau_r, None).unwrap();
        let tau_s = self.prepare(tau);
        let y_keep = self.y_eq;
        let a = self.solve_active_set(&tau_s).map(|_| self.xs.clone());
        self.y_eq = y_keep;
        let f_ref = self.objective(&reference.xs, &tau_s);
        let f_as = a.as_ref().map_or(f64::NAN, |x| self.objective(x, &tau_s));
        (a, reference.xs, reference.last_status, [f_as, f_ref])
    }

    /// Primal objective of `x` for this step.
    #[cfg(test)]
    fn objective(&self, x: &[f64], tau_s: &Vector3<f64>) -> f64 {
        let (p, _, _, zf) = self.primal_blocks(x, tau_s);
        let nz = zf.norm();
        p + self.cfg.rho_slack * nz + 0.5 * self.cfg.w_slack * nz * nz
    }

    /// The thrusters' part of the primal objective at `x` (2n normalised extended thrusts) for
    /// this step, the largest circle violation `|x_i|^2 - 1`, the largest sector-row violation
    /// and the slack `tau_s - G x` that `x` leaves.
    fn primal_blocks(&self, x: &[f64], tau_s: &Vector3<f64>) -> (f64, f64, f64, Vector3<f64>) {
        let wc = self.cfg.w_change;
        let mut p = 0.0;
        let mut zf = *tau_s;
        let (mut circle, mut sector) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..self.geom.n() {
            let (px, py) = (x[2 * i], x[2 * i + 1]);
            let w = self.cfg.w_thrust[i] + wc;
            p += 0.5 * w * (px * px + py * py) - wc * (self.t_prev[2 * i] * px + self.t_prev[2 * i + 1] * py);
            let g = self.g_eq[i];
            zf[0] -= g[0] * px;
            zf[1] -= g[2] * py;
            zf[2] -= g[1] * px + g[3] * py;
            circle = circle.max(px * px + py * py - 1.0);
            if self.cons[i] {
                let [cl, sl, ch, sh] = self.dirs[i];
                sector = sector.max(-(cl * py - sl * px)).max(-(px * sh - py * ch));
            }
        }
        (p, circle, sector, zf)
    }

    /// [`QpAllocator::allocate`] through the demands `taus`: the histories.
    pub fn run(&mut self, taus: &[Vector3<f64>]) -> Result<super::AllocHistory> {
        let n = self.geom.n();
        super::AllocHistory::record(self, n, taus, Self::allocate)
    }

    /// Allocates `tau` (N, N, N m); returns the angles, thrusts, achieved force and slack.
    ///
    /// Post-processing: `alpha_i = atan2(t_y,i, t_x,i)` (for an idle thruster, see the module docs,
    /// the turn towards `v_i`, or the previous angle when `|v_i|` is ~0), then projected on the step's admissible interval and `f_i = |t_i|`
    /// capped at `f_max,i`; both projections only remove interior-point residue of order `tol`.
    /// `tau_achieved = T(alpha) f` and `slack = tau - tau_achieved` are computed from the returned
    /// `(alpha, f)`. Errors: [`MarineError::Solver`] if Clarabel does not return `Solved` or
    /// `AlmostSolved` (status and iterations in the error); the previous angles are kept.
    pub fn allocate(&mut self, tau: &Vector3<f64>) -> Result<&AllocOutput> {
        check::all_finite("alloc.qp.tau", tau.as_slice())?;
        let tau_s = self.prepare(tau);
        let n = self.geom.n();
        self.last_fallback = false;
        let mut failure = None;
        if self.cfg.solver == QpSolver::ActiveSet {
            match self.solve_active_set(&tau_s) {
                Ok(it) => {
                    self.last_active_set = true;
                    self.last_status = SolverStatus::Solved;
                    self.last_iterations = it;
                }
                Err(e) => failure = Some(e),
            }
        }
        if self.cfg.solver == QpSolver::Clarabel || failure.is_some() {
            self.last_active_set = false;
            self.solve_clarabel(tau, &tau_s, failure.as_ref())?;
            if failure.is_some() && !self.last_fallback {
                self.last_fallback = true;
                self.fallbacks += 1;
            }
        }
        let y = self.y_eq;
        // largest thrust of the solution: "idle" is relative to it, so that a tiny demand (all
        // thrusts tiny) is still allocated with exact directions
        let mag_max = (0..n).map(|i| self.cfg.f_max[i] * self.xs[2 * i].hypot(self.xs[2 * i + 1])).fold(0.0, f64::max);
        for i in 0..n {
            let fmax = self.cfg.f_max[i];
            let (xx, xy) = (self.xs[2 * i], self.xs[2 * i + 1]);
            let (tx, ty) = (fmax * xx, fmax * xy);
            let mag = tx.hypot(ty);
            // v = c_i + G_i^T y: the thruster's minimiser of the Lagrangian without its limits is
            // v / W_i, and its optimal thrust is the projection of that on the step's sector and
            // circle; -v is the gradient of the objective at t_i = 0
            let g = self.g_eq[i];
            let vx = self.cfg.w_change * self.t_prev[2 * i] - (g[0] * y[0] + g[1] * y[2]);
            let vy = self.cfg.w_change * self.t_prev[2 * i + 1] - (g[2] * y[1] + g[3] * y[2]);
            let nv = vx.hypot(vy);
            let wants = nv > 1e-6 * (self.cfg.w_thrust[i] + self.cfg.w_change);
            // v in the polar cone of the sector (more than pi/2 beyond both edges, margin 1e-9
            // rad): the exact optimal thrust is 0, whatever residue the solver returned
            let polar = self.cons[i] && wants && {
                let [cl, sl, ch, sh] = self.dirs[i];
                cl * vx + sl * vy < -1e-9 * nv && ch * vx + sh * vy < -1e-9 * nv
            };
            let idle = mag == 0.0 || (mag < 1e-9 * fmax && mag < 1e-6 * mag_max) || polar;
            let mut a = self.alpha_prev[i];
            if !idle {
                let rel = ssa(ty.atan2(tx) - self.alpha_prev[i]).clamp(self.lo[i], self.hi[i]);
                a = ssa(self.alpha_prev[i] + rel);
            } else if wants {
                // idle thruster: turn (within this step's interval) towards v, the direction in
                // which thrust would lower the objective, so that an unused thruster is not
                // locked out of a direction it cannot reach while idle
                a = ssa(self.alpha_prev[i] + self.turn_towards(i, vy.atan2(vx)));
            }
            self.out.alpha[i] = a;
            self.out.f[i] = mag.min(fmax);
            self.out.saturated[i] = mag >= fmax * (1.0 - 1e-6);
            self.t_prev[2 * i] = xx;
            self.t_prev[2 * i + 1] = xy;
            self.alpha_prev[i] = a;
        }
        self.out.scale = 1.0;
        self.out.tau_achieved = self.geom.tau_of(self.out.alpha.as_slice(), self.out.f.as_slice());
        self.out.slack = tau - self.out.tau_achieved;
        Ok(&self.out)
    }

    /// Solves the step's QP by the dual active-set method (module `active_set`), warm-started
    /// from the previous multiplier, and checks the result: thrust circles and sector rows hold to
    /// 1e-12, primal and dual objectives agree (duality gap within rounding and the stopping
    /// residual). Writes `xs` and `y_eq`; returns the Newton iterations.
    fn solve_active_set(&mut self, tau_s: &Vector3<f64>) -> std::result::Result<u32, DualFailure> {
        let n = self.geom.n();
        let wc = self.cfg.w_change;
        let (g_eq, dirs, cons, t_prev, w_thrust) =
            (&self.g_eq, &self.dirs, &self.cons, &self.t_prev, &self.cfg.w_thrust);
        let xs = &mut self.xs;
        let eval = |y: &Vector3<f64>| -> BlockSum {
            let mut s = BlockSum::zero();
            for i in 0..n {
                let g = g_eq[i];
                let w = w_thrust[i] + wc;
                let vx = wc * t_prev[2 * i] + g[0] * y[0] + g[1] * y[2];
                let vy = wc * t_prev[2 * i + 1] + g[2] * y[1] + g[3] * y[2];
                let (ux, uy) = (vx / w, vy / w);
                // projection on the sector cone: p and its Jacobian (None = identity)
                let (mut px, mut py) = (ux, uy);
                let mut jk: Option<[f64; 3]> = None;
                if cons[i] {
                    let [cl, sl, ch, sh] = dirs[i];
                    let inside = cl * uy - sl * ux >= 0.0 && ux * sh - uy * ch >= 0.0;
                    if !inside {
                        let a = cl * ux + sl * uy;
                        let b = ch * ux + sh * uy;
                        if a <= 0.0 && b <= 0.0 {
                            (px, py) = (0.0, 0.0);
                            jk = Some([0.0; 3]);
                        } else if a >= b {
                            (px, py) = (a * cl, a * sl);
                            jk = Some([cl * cl, cl * sl, sl * sl]);
                        } else {
                            (px, py) = (b * ch, b * sh);
                            jk = Some([ch * ch, ch * sh, sh * sh]);
                        }
                    }
                }
                // then on the unit circle (exact for a cone and a disk centred on its apex)
                let r = px.hypot(py);
                let m = if r > 1.0 {
                    px /= r;
                    py /= r;
                    match jk {
                        // on the arc: (I - x x^T) / r; at a corner (ray and arc): 0
                        None => [(1.0 - px * px) / (r * w), -px * py / (r * w), (1.0 - py * py) / (r * w)],
                        Some(_) => [0.0; 3],
                    }
                } else {
                    match jk {
                        None => [1.0 / w, 0.0, 1.0 / w],
                        Some(j) => [j[0] / w, j[1] / w, j[2] / w],
                    }
                };
                xs[2 * i] = px;
                xs[2 * i + 1] = py;
                s.conj += vx * px + vy * py - 0.5 * w * (px * px + py * py);
                s.gx[0] += g[0] * px;
                s.gx[1] += g[2] * py;
                s.gx[2] += g[1] * px + g[3] * py;
                let (g0, g1, g2, g3) = (g[0], g[1], g[2], g[3]);
                let h02 = g0 * (g1 * m[0] + g3 * m[1]);
                let h12 = g2 * (g1 * m[1] + g3 * m[2]);
                let h01 = g0 * g2 * m[1];
                s.h += Matrix3::new(
                    g0 * g0 * m[0],
                    h01,
                    h02,
                    h01,
                    g2 * g2 * m[2],
                    h12,
                    h02,
                    h12,
                    g1 * g1 * m[0] + 2.0 * g1 * g3 * m[1] + g3 * g3 * m[2],
                );
            }
            s
        };
        let y0 = -self.y_eq;
        let sol = active_set::solve(&y0, tau_s, self.cfg.rho_slack, self.cfg.w_slack, self.cfg.max_iter, eval)?;
        // KKT check of the returned point: primal feasibility of the blocks, and the duality gap
        let fail = |status| DualFailure { status, iterations: sol.iterations, residual: 0.0 };
        let (primal, circle, sector, zf) = self.primal_blocks(&self.xs, tau_s);
        if circle.is_nan() || circle > 1e-12 {
            return Err(fail("KktCheckFailed(thrust circle)"));
        }
        if sector.is_nan() || sector > 1e-12 {
            return Err(fail("KktCheckFailed(sector)"));
        }
        active_set::check_gap(&sol, primal, &zf, self.cfg.rho_slack, self.cfg.w_slack)?;
        self.y_eq = -sol.y;
        Ok(sol.iterations)
    }

    /// Solves the step's QP by Clarabel (the second Clarabel solver when the first does not
    /// converge); `prior` is the active-set failure that led here, if any (named in the error).
    /// Writes `xs` and `y_eq`.
    fn solve_clarabel(&mut self, tau: &Vector3<f64>, tau_s: &Vector3<f64>, prior: Option<&DualFailure>) -> Result<()> {
        let n = self.geom.n();
        for i in 0..n {
            let idx = self.sector_idx[i];
            if self.cons[i] {
                // cross(d_lo, t) = cos(lo) t_y - sin(lo) t_x >= 0 -> row: sin(lo) t_x - cos(lo) t_y + s = 0
                // cross(t, d_hi) = sin(hi) t_x - cos(hi) t_y >= 0 -> row: -sin(hi) t_x + cos(hi) t_y + s = 0
                let [cl, sl, ch, sh] = self.dirs[i];
                self.a_nz[idx[0]] = sl;
                self.a_nz[idx[1]] = -sh;
                self.a_nz[idx[2]] = -cl;
                self.a_nz[idx[3]] = ch;
                self.b[3 + 2 * i] = 0.0;
                self.b[3 + 2 * i + 1] = 0.0;
            } else {
                // inactive rows 0 <= 1: kept in the pattern, strictly interior (a zero row with
                // zero right-hand side would pin its slack at the cone boundary)
                for &k in &idx {
                    self.a_nz[k] = 0.0;
                }
                self.b[3 + 2 * i] = 1.0;
                self.b[3 + 2 * i + 1] = 1.0;
            }
        }
        for i in 0..2 * n {
            self.q[i] = -self.cfg.w_change * self.t_prev[i];
        }
        self.b[..3].copy_from_slice(tau_s.as_slice());
        let upd =
            |e: clarabel::solver::DataUpdateError| solver_err(SolverStatus::Unsolved, 0, format!("data update: {e}"));
        self.solver.update_A(&self.a_nz).map_err(upd)?;
        self.solver.update_q(&self.q).map_err(upd)?;
        self.solver.update_b(&self.b).map_err(upd)?;
        self.solver.solve();
        let solved = |st: SolverStatus| matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved);
        let primary = (self.solver.solution.status, self.solver.solution.iterations);
        if !solved(primary.0) {
            self.fallback.update_A(&self.a_nz).map_err(upd)?;
            self.fallback.update_q(&self.q).map_err(upd)?;
            self.fallback.update_b(&self.b).map_err(upd)?;
            self.fallback.solve();
            self.last_fallback = true;
            self.fallbacks += 1;
        }
        let sol = if self.last_fallback { &self.fallback.solution } else { &self.solver.solution };
        self.last_status = sol.status;
        self.last_iterations = sol.iterations;
        if !solved(sol.status) {
            let before = prior.map(|e| format!("; {e}")).unwrap_or_default();
            return Err(solver_err(
                sol.status,
                sol.iterations,
                format!(
                    "r_prim = {:e}, r_dual = {:e}, cost = {:e} (dual {:e}), tau = [{}, {}, {}]; primary solve {:?} after {}{before}",
                    sol.r_prim, sol.r_dual, sol.obj_val, sol.obj_val_dual, tau[0], tau[1], tau[2], primary.0, primary.1
                ),
            ));
        }
        self.xs.copy_from_slice(&sol.x[..2 * n]);
        self.y_eq = Vector3::new(sol.z[0], sol.z[1], sol.z[2]);
        Ok(())
    }

    /// Admissible azimuth interval of thruster `i` at the last step, `(lo, hi)` (rad, unwrapped: `lo <= hi`, around the previous angle).
    pub fn last_sector(&self, i: usize) -> Option<(f64, f64)> {
        (i < self.geom.n()).then(|| (self.lo_abs[i], self.hi_abs[i]))
    }

    /// Status and iteration count of the last Clarabel solve (of the fallback solver when it was used).
    pub fn last_solve(&self) -> (String, u32) {
        (format!("{:?}", self.last_status), self.last_iterations)
    }

    /// Whether the last step needed the fallback solver, and how many steps did so in total.
    pub fn fallback_use(&self) -> (bool, u64) {
        (self.last_fallback, self.fallbacks)
    }

    /// Slack normalisation `sigma` (N, N, N m).
    pub fn slack_scale(&self) -> Vector3<f64> {
        self.sigma
    }

    /// Current (previous-step) azimuth angles (rad).
    pub fn alpha(&self) -> &[f64] {
        &self.alpha_prev
    }

    /// Sets the angles (rad, outside forbidden sectors) and forgets the previous thrust.
    pub fn reset(&mut self, alpha: &[f64]) -> Result<()> {
        check::len("alloc.qp.alpha", alpha.len(), self.geom.n())?;
        check::all_finite("alloc.qp.alpha", alpha)?;
        for (i, &a) in alpha.iter().enumerate() {
            for &(s, e) in &self.cfg.forbidden[i] {
                let w = (e - s).rem_euclid(2.0 * PI);
                let rel = (a - s).rem_euclid(2.0 * PI);
                if rel > 0.0 && rel < w {
                    return Err(MarineError::config(
                        format!("alloc.qp.alpha[{i}]"),
                        a,
                        "outside the forbidden sectors",
                    ));
                }
            }
        }
        for (p, &a) in self.alpha_prev.iter_mut().zip(alpha) {
            *p = ssa(a);
        }
        self.out.alpha = DVector::from_column_slice(&self.alpha_prev);
        self.t_prev.iter_mut().for_each(|x| *x = 0.0);
        Ok(())
    }

    /// Output of the last successful allocation.
    pub fn output(&self) -> &AllocOutput {
        &self.out
    }

    /// Configuration in use.
    pub fn config(&self) -> &QpConfig {
        &self.cfg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cs3() -> AzimuthGeometry {
        AzimuthGeometry::new(&crate::vessel::catalogue::CS3_THRUSTER_X, &crate::vessel::catalogue::CS3_THRUSTER_Y)
            .unwrap()
    }

    /// Agreement of the two solvers, `|x_active_set - x_clarabel|_inf` over the 2n normalised
    /// extended thrusts (`t_i / f_max,i`, dimensionless), against a reference Clarabel solve at
    /// tolerances `REF_TOL`. The active-set answer stops at a residual of 1e-12 of the normalised
    /// equality and minimises the Lagrangian exactly; Clarabel's error limits the comparison. With
    /// the defaults of `QpConfig::new` (1e-10 / 1e-8) Clarabel's thrusts are up to ~1e-5 from the
    /// optimum when the slack or a sector is active (2.8e-6 on the rate-lock case, 2.3e-5 on the
    /// random sectors); at 1e-12 the lock case drops to 3.4e-8, at 1e-14 to 1.4e-9, converging on
    /// the active-set answer, but even at 1e-14 with status `Solved` Clarabel differs by up to
    /// 8.2e-8 on the random-sector steps, so 1e-8 (the issue's figure) is below the reference's
    /// own accuracy: AGREE = 2e-7. Where Clarabel reports only `AlmostSolved` (its reduced
    /// tolerances) its answer can be far off (2e-3 on step 432 of the random walk, with a larger
    /// objective): there only the objective test applies. On every step the active-set objective
    /// must not exceed Clarabel's by more than Clarabel's infeasibility can gain (its circle and
    /// equality residuals, ~1e-10, times the multipliers up to 1e4: measured up to 1.3e-8 relative;
    /// allowance 1e-7 relative).
    const AGREE: f64 = 2e-7;
    const REF_TOL: f64 = 1e-14;

    /// Both solvers on the allocator's current step; panics with the numbers when they differ.
    /// Returns the difference (0 where the reference is only `AlmostSolved`), or -1 where the
    /// active-set method did not converge (the allocator then uses Clarabel: callers bound how
    /// often that happens).
    fn agree(qp: &mut QpAllocator, tau: &Vector3<f64>, what: &str) -> f64 {
        let (a, c, status, [f_as, f_ref]) = qp.solve_both(tau, REF_TOL);
        let Ok(a) = a else {
            return -1.0;
        };
        // allowance: rho times the stopping residual 1e-12 of the slack, and Clarabel's gain from
        // its own infeasibility (see AGREE)
        let allow = 1e-12 * qp.cfg.rho_slack + 1e-7 * f_ref.abs();
        assert!(f_as <= f_ref + allow, "{what}: objective {f_as:e} above Clarabel's {f_ref:e}");
        if status != SolverStatus::Solved {
            return 0.0;
        }
        let d = a.iter().zip(&c).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(d <= AGREE, "{what}: |x_as - x_clarabel|_inf = {d:e}, tau = {tau:?}\n{a:?}\n{c:?}");
        d
    }

    #[test]
    fn feasible_demand_is_met() {
        let mut qp = QpAllocator::new(cs3(), QpConfig::new(&[21.9, 21.9, 10.0], 0.1)).unwrap();
        let tau = Vector3::new(5.0, 2.0, 1.0);
        agree(&mut qp, &tau, "feasible");
        let out = qp.allocate(&tau).unwrap();
        // independent: T(alpha) f from the closed form of eq (5.1)
        let t = cs3().t_matrix(out.alpha.as_slice()).unwrap();
        assert_relative_eq!(t * &out.f, DVector::from_column_slice(tau.as_slice()), epsilon = 1e-9);
    }

    #[test]
    fn idle_thrusters_turn_out_of_a_rate_limited_lock() {
        // all thrusters start at 0 rad with 0.05 rad/step; a sway + yaw demand is attainable only
        // after the aft pair and the bow thruster turned (they have no thrust in their initial sector)
        let mut cfg = QpConfig::new(&[21.9, 21.9, 10.0], 0.1);
        cfg.rate_max = vec![0.5; 3];
        cfg.w_change = 0.1;
        let mut qp = QpAllocator::new(cs3(), cfg).unwrap();
        let tau = Vector3::new(5.0, 4.0, 1.0);
        agree(&mut qp, &tau, "lock step 0");
        let first = qp.allocate(&tau).unwrap().slack.norm();
        assert!(first > 1.0, "the first step cannot meet the demand: slack {first}");
        for k in 0..200 {
            agree(&mut qp, &tau, &format!("lock step {}", k + 1));
            qp.allocate(&tau).unwrap();
        }
        let out = qp.output();
        let t = cs3().t_matrix(out.alpha.as_slice()).unwrap();
        let achieved = t * &out.f;
        for j in 0..3 {
            assert!((achieved[j] - tau[j]).abs() <= 1e-9 * 53.8, "dof {j}: {} vs {}", achieved[j], tau[j]);
        }
    }

    /// One azimuth at the origin (no moment), f_max 10 N, rate 0.5 rad/s at h = 0.1 s (0.05 rad per
    /// step), starting at 0 rad, forbidden sectors `forbidden`, `solver`; a constant demand of 6 N
    /// towards `theta`, stepped `steps` times. Returns the angles and thrusts of every step.
    fn single_thruster_run(
        solver: QpSolver,
        forbidden: Vec<(f64, f64)>,
        theta: f64,
        steps: usize,
    ) -> (Vec<f64>, Vec<f64>, Vector3<f64>) {
        let geom = AzimuthGeometry::new(&[0.0], &[0.0]).unwrap();
        let mut cfg = QpConfig::new(&[10.0], 0.1);
        cfg.rate_max = vec![0.5];
        cfg.forbidden = vec![forbidden];
        cfg.solver = solver;
        let mut qp = QpAllocator::new(geom, cfg).unwrap();
        let tau = Vector3::new(6.0 * theta.cos(), 6.0 * theta.sin(), 0.0);
        let (mut alpha, mut f) = (Vec::new(), Vec::new());
        for k in 0..steps {
            if solver == QpSolver::ActiveSet {
                agree(&mut qp, &tau, &format!("single thruster step {k}"));
            }
            let out = qp.allocate(&tau).unwrap();
            alpha.push(out.alpha[0]);
            f.push(out.f[0]);
        }
        (alpha, f, qp.output().tau_achieved)
    }

    #[test]
    fn an_idle_thruster_turns_at_its_rate_limit_towards_a_demand_behind_it() {
        // demand of 6 N towards 2.98 rad, thruster at 0 rad, 0.05 rad per step: the exact optimum
        // of each step is f = 0 while the demand is more than pi/2 beyond the reachable arc (the
        // deadlock of an angle held there), thrust along the arc's edge once it is within pi/2, and
        // the demand itself once it is inside the arc: alpha_k = min(0.05 k, 2.98), reached at
        // step ceil(2.98 / 0.05) = 60, with f = 6 N and no slack from then on
        let theta = 2.98;
        for solver in [QpSolver::ActiveSet, QpSolver::Clarabel] {
            let (alpha, f, achieved) = single_thruster_run(solver, vec![], theta, 62);
            // the active-set thrusts are exact; Clarabel's carry its interior-point residue,
            // within 1e-5 of f_max (the accuracy stated for its default tolerances)
            let (tol_a, tol_f) = if solver == QpSolver::ActiveSet { (1e-12, 0.0) } else { (1e-6, 1e-4) };
            for (k, (&a, &fk)) in alpha.iter().zip(&f).enumerate() {
                let step = (k + 1) as f64;
                let expect = (0.05 * step).min(theta);
                assert!((a - expect).abs() <= tol_a, "{solver:?} step {}: alpha {a} vs {expect}", k + 1);
                if theta - 0.05 * step > PI / 2.0 + 1e-9 {
                    assert!(fk <= tol_f, "{solver:?} step {}: f {fk} (demand behind the arc)", k + 1);
                } else if k + 1 < 60 {
                    assert!(fk > 1e-3 && fk < 6.0, "{solver:?} step {}: f {fk} (edge of the arc)", k + 1);
                }
            }
            assert_eq!(alpha.iter().position(|&a| (a - theta).abs() <= tol_a), Some(59), "{solver:?}");
            assert!((f[61] - 6.0).abs() <= 1e-9 * 6.0 + tol_f * 10.0, "{solver:?}: f {}", f[61]);
            let tau = Vector3::new(6.0 * theta.cos(), 6.0 * theta.sin(), 0.0);
            assert!((achieved - tau).amax() <= 1e-9 * 6.0 + tol_f * 10.0, "{solver:?}: {achieved:?}");
        }
    }

    #[test]
    fn an_idle_thruster_turns_the_long_way_round_a_forbidden_sector() {
        // as above with a forbidden sector (0.5, 1.0) on the short way from 0 to the demand at
        // 2 rad: the thruster turns the other way at its rate limit, alpha_k = -0.05 k (wrapped)
        // until it reaches 2 - 2 pi, at step ceil((2 pi - 2) / 0.05) = 86
        let theta = 2.0;
        let (alpha, f, achieved) = single_thruster_run(QpSolver::ActiveSet, vec![(0.5, 1.0)], theta, 88);
        for (k, &a) in alpha.iter().enumerate() {
            let expect = ssa((-0.05 * (k + 1) as f64).max(theta - 2.0 * PI));
            assert!(ssa(a - expect).abs() <= 1e-12, "step {}: alpha {a} vs {expect}", k + 1);
        }
        assert!(alpha[..84].iter().all(|&a| ssa(a - theta).abs() > 0.05), "reached early");
        assert!((alpha[85] - theta).abs() <= 1e-12 && (f[87] - 6.0).abs() <= 6e-9, "{} {}", alpha[85], f[87]);
        assert!((achieved - Vector3::new(6.0 * theta.cos(), 6.0 * theta.sin(), 0.0)).amax() <= 6e-9);
    }

    #[test]
    fn a_thruster_on_a_sector_start_does_not_step_into_it() {
        // thruster 0 starts on the start (2.8 rad) of the forbidden arc through pi; a demand
        // astern pulls it towards pi, which it must not enter
        let mut cfg = QpConfig::new(&[21.9, 21.9, 10.0], 0.1);
        cfg.forbidden = vec![vec![(2.8, -2.8)], vec![], vec![]];
        cfg.alpha0 = vec![2.8, 0.0, 0.0];
        cfg.rate_max = vec![1.0; 3];
        let mut qp = QpAllocator::new(cs3(), cfg).unwrap();
        for k in 0..20 {
            agree(&mut qp, &Vector3::new(-30.0, 0.5, 0.0), &format!("sector start step {k}"));
            let out = qp.allocate(&Vector3::new(-30.0, 0.5, 0.0)).unwrap();
            assert!(out.alpha[0].abs() <= 2.8 + 1e-12, "thruster 0 at {}", out.alpha[0]);
        }
    }

    #[test]
    fn a_long_random_walk_of_small_demands_never_fails() {
        // CyberShip 3 settings of the case study; the primary solver stalls about once in 1e4
        // steps on such demands (xorshift walk, seed fixed: at step 6132 on x86-64, where the
        // earlier formulation stalled as well), the fallback must take over
        let mut cfg = QpConfig::new(&[21.9, 21.9, 10.0], 0.1);
        cfg.rate_max = vec![1.0; 3];
        cfg.w_change = 0.1;
        let mut qp = QpAllocator::new(cs3(), cfg).unwrap();
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            f64::from(u32::try_from(state >> 32).unwrap()) / 4_294_967_296.0
        };
        let mut tau = Vector3::zeros();
        for k in 0..7000 {
            tau += Vector3::new(rnd() - 0.5, rnd() - 0.5, 0.3 * (rnd() - 0.5)) * 0.3;
            tau *= 0.99;
            agree(&mut qp, &tau, &format!("walk step {k}"));
            let out = qp.allocate(&tau).unwrap_or_else(|e| panic!("step {k}: {e}"));
            assert!(out.f.iter().zip([21.9, 21.9, 10.0]).all(|(f, m)| *f <= m));
        }
    }

    #[test]
    fn cybership3_case_with_qp_allocation_reaches_its_setpoint() {
        // thesis Ch. 5 case 1 (DTVSC, EKF, 2000 s) with allocation "qp", seed 2 (which ended in a
        // Clarabel MaxIterations error before the fallback): final errors as in tests/dp_cs3.rs
        use crate::studies::dp_cs3::{Cs3Options, case_setpoints, run_case};
        let mut o = Cs3Options::new(1, "dtvsc", 2);
        "qp".clone_into(&mut o.allocation);
        let t = run_case(&o).unwrap();
        let sp = case_setpoints(1).unwrap().at(1e9);
        let last = |c: &str| *t.column(c).unwrap().last().unwrap();
        // heading error wrapped (an angle: before idle thrusters with zero thrust turned towards
        // v, the active-set run of this seed's saturated transient turned the vessel through two
        // extra turns before it settled; now it ends 5.7e-4 rad from the set-point, unwrapped)
        let e = [last("north") - sp[0], last("east") - sp[1], ssa(last("psi") - sp[2])];
        assert!(e[0].abs() < 0.1 && e[1].abs() < 0.1 && e[2].abs() < 2f64.to_radians(), "{e:?}");
    }

    #[test]
    fn cybership3_state_feedback_case_holds_position_with_either_solver() {
        // thesis Ch. 5 case 1, DTVSC, state feedback, allocation "qp", seed 3, first 400 s: the
        // start-up demand points behind every thruster's reachable arc (thrusters parallel at
        // 0 rad), where each step's exact optimum is zero thrust. Before idle thrusters turned
        // towards v_i in that case, the active-set run had no thrust for 191 s and drifted 13 m
        // from the reference, while Clarabel's residue turned the thrusters (0.059 m). Reference:
        // the same loop with the unconstrained pseudo-inverse allocation (no rate limit in the
        // allocation, the plant's azimuth rates only): the QP may not hold position more than 25 %
        // worse than that (measured 1.0x); the two solvers differ by Clarabel's accuracy (~1e-5 of
        // the normalised thrusts at its defaults, docs/decisions/dp.md) fed through the loop:
        // within 5 mm (measured 1.3 mm over 2000 s)
        use crate::studies::dp_cs3::{Cs3Options, run_case};
        let run = |alloc: &str, solver: QpSolver| {
            let mut o = Cs3Options::new(1, "dtvsc", 3);
            "state".clone_into(&mut o.estimator);
            alloc.clone_into(&mut o.allocation);
            o.qp_solver = solver;
            o.duration = 400.0;
            let t = run_case(&o).unwrap();
            let col = |c: &str| t.column(c).unwrap();
            let (n, e, nd, ed) = (col("north"), col("east"), col("ctrl_north_d"), col("ctrl_east_d"));
            let err = (0..t.rows).map(|k| (n[k] - nd[k]).hypot(e[k] - ed[k])).fold(0.0, f64::max);
            (n, e, err)
        };
        let (.., reference) = run("pinv", QpSolver::ActiveSet);
        let (n_a, e_a, err_a) = run("qp", QpSolver::ActiveSet);
        let (n_c, e_c, err_c) = run("qp", QpSolver::Clarabel);
        for (what, err) in [("active set", err_a), ("clarabel", err_c)] {
            assert!(err <= 1.25 * reference, "{what}: max position error {err} m, pinv {reference} m");
        }
        let d = n_a.iter().zip(&n_c).chain(e_a.iter().zip(&e_c)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(d <= 5e-3, "solvers differ by {d} m");
    }

    #[test]
    fn saturated_surge_is_the_least_squares_fit() {
        // the attainable surge force is at most sum f_max (all thrusters forward, zero yaw moment:
        // the aft pair is symmetric, the bow thruster on the centre line); the projection of
        // (100, 0, 0) on the attainable set is that point (its normal cone is the +X axis)
        let mut qp = QpAllocator::new(cs3(), QpConfig::new(&[21.9, 21.9, 10.0], 0.1)).unwrap();
        agree(&mut qp, &Vector3::new(100.0, 0.0, 0.0), "saturated surge");
        let out = qp.allocate(&Vector3::new(100.0, 0.0, 0.0)).unwrap();
        assert_relative_eq!(out.tau_achieved, Vector3::new(53.8, 0.0, 0.0), epsilon = 1e-6);
        for (f, m) in out.f.iter().zip([21.9, 21.9, 10.0]) {
            assert!(*f <= m && *f >= m * (1.0 - 1e-7), "{f} vs {m}");
        }
    }

    #[test]
    fn limits_rates_and_forbidden_sectors_hold_under_random_demands() {
        use rand::RngExt;
        use rand::SeedableRng;
        let f_max = [21.9, 21.9, 10.0];
        let mut cfg = QpConfig::new(&f_max, 0.1);
        cfg.rate_max = vec![0.3, 0.3, 0.5];
        cfg.w_change = 0.1;
        let (lo, hi) = (PI / 2.0 - 0.4, PI / 2.0 + 0.4);
        cfg.forbidden = vec![vec![(2.8, -2.8)], vec![], vec![(lo, hi)]];
        let mut qp = QpAllocator::new(cs3(), cfg).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut prev = [0.0; 3];
        for k in 0..300 {
            let tau = Vector3::new(
                40.0 * (rng.random::<f64>() - 0.5),
                30.0 * (rng.random::<f64>() - 0.5),
                10.0 * (rng.random::<f64>() - 0.5),
            );
            agree(&mut qp, &tau, &format!("limits step {k}"));
            let out = qp.allocate(&tau).unwrap().clone();
            for i in 0..3 {
                assert!(out.f[i] <= f_max[i], "step {k} thruster {i}: f {}", out.f[i]);
                assert!(ssa(out.alpha[i] - prev[i]).abs() <= [0.03, 0.03, 0.05][i] + 1e-12, "step {k} rate {i}");
            }
            assert!(out.alpha[0].abs() <= 2.8 + 1e-12, "step {k}: thruster 0 at {}", out.alpha[0]);
            assert!(!(out.alpha[2] > lo + 1e-12 && out.alpha[2] < hi - 1e-12), "step {k}: bow at {}", out.alpha[2]);
            // exact accounting: achieved + slack = demand
            assert_relative_eq!(out.tau_achieved + out.slack, tau, epsilon = 1e-12);
            prev.copy_from_slice(out.alpha.as_slice());
        }
    }

    #[test]
    fn infeasible_demand_gives_slack() {
        let mut qp = QpAllocator::new(cs3(), QpConfig::new(&[21.9, 21.9, 10.0], 0.1)).unwrap();
        let tau = Vector3::new(100.0, 0.0, 0.0);
        agree(&mut qp, &tau, "infeasible");
        let out = qp.allocate(&tau).unwrap();
        assert!(out.slack[0] > 40.0);
        assert!(out.f.iter().zip([21.9, 21.9, 10.0]).all(|(f, m)| *f <= m));
    }

    #[test]
    fn rate_limit_respected() {
        let mut cfg = QpConfig::new(&[21.9, 21.9, 10.0], 0.1);
        cfg.rate_max = vec![0.5; 3];
        let mut qp = QpAllocator::new(cs3(), cfg).unwrap();
        let before = qp.alpha().to_vec();
        agree(&mut qp, &Vector3::new(0.0, 10.0, 0.0), "rate limit");
        let out = qp.allocate(&Vector3::new(0.0, 10.0, 0.0)).unwrap();
        for i in 0..3 {
            assert!(ssa(out.alpha[i] - before[i]).abs() <= 0.05 + 1e-12);
        }
    }

    #[test]
    fn active_set_equals_clarabel_on_random_problems() {
        // seeded random problems: 3 (CyberShip 3) or 6 azimuths, random rate limits (some none),
        // forbidden sectors, change penalties and demands up to 3x the capacity (unattainable),
        // stepped in closed loop by the active-set allocator; at every step both solvers solve the
        // same data (normalised thrusts compared in the inf-norm, AGREE above)
        use rand::RngExt;
        use rand::SeedableRng;
        let mut worst = 0.0_f64;
        let (mut steps, mut failed) = (0_u32, 0_u32);
        for seed in 0..40_u64 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1000 + seed);
            let six = seed % 2 == 1;
            let (geom, f_max) = if six {
                (
                    AzimuthGeometry::new(&[-30.0, -30.0, -10.0, 10.0, 30.0, 30.0], &[-8.0, 8.0, 0.0, 0.0, -3.0, 3.0])
                        .unwrap(),
                    vec![2e5, 2e5, 1.5e5, 1.5e5, 1e5, 1e5],
                )
            } else {
                (cs3(), vec![21.9, 21.9, 10.0])
            };
            let n = f_max.len();
            let mut cfg = QpConfig::new(&f_max, 0.1);
            cfg.rate_max = (0..n)
                .map(|_| if rng.random::<f64>() < 0.2 { f64::INFINITY } else { 0.1 + 2.0 * rng.random::<f64>() })
                .collect();
            cfg.w_change = [0.0, 0.1, 1.0][(seed % 3) as usize];
            cfg.w_thrust = (0..n).map(|_| 0.5 + rng.random::<f64>()).collect();
            // a forbidden sector (width 0.3-1.5 rad) on some thrusters, alpha0 outside it
            cfg.forbidden = (0..n)
                .map(|_| {
                    if rng.random::<f64>() < 0.5 {
                        let s = PI * (2.0 * rng.random::<f64>() - 1.0);
                        vec![(s, ssa(s + 0.3 + 1.2 * rng.random::<f64>()))]
                    } else {
                        vec![]
                    }
                })
                .collect();
            cfg.alpha0 = cfg.forbidden.iter().map(|f| f.first().map_or(0.0, |&(s, _)| ssa(s - 0.1))).collect();
            let mut qp = QpAllocator::new(geom, cfg).unwrap();
            let cap = qp.slack_scale();
            let mut tau = Vector3::zeros();
            for k in 0..150 {
                // random walk with occasional jumps; amplitude up to 3x capacity
                if rng.random::<f64>() < 0.05 {
                    tau = Vector3::from_fn(|j, _| cap[j] * 3.0 * (rng.random::<f64>() - 0.5) * [1.0, 1.0, 0.3][j]);
                } else {
                    tau += Vector3::from_fn(|j, _| cap[j] * 0.05 * (rng.random::<f64>() - 0.5) * [1.0, 1.0, 0.3][j]);
                }
                let d = agree(&mut qp, &tau, &format!("seed {seed} step {k}"));
                worst = worst.max(d);
                qp.allocate(&tau).unwrap();
                // the allocator falls back to Clarabel exactly when the comparison saw a failure
                assert_eq!(qp.fallback_use().0, d < 0.0, "seed {seed} step {k}");
                failed += u32::from(d < 0.0);
                steps += 1;
            }
        }
        eprintln!("active set vs Clarabel over {steps} steps: max |dx|_inf = {worst:e}, {failed} fallbacks");
        // measured: none of the 6000 steps (4 before the line search's rounding allowance was
        // taken from the size of the dual's terms: full Newton steps that solved the problem were
        // rejected and the iteration stalled at residuals of 1e-11 until its cap); the fallback
        // is for rare steps, not a second solver in regular use
        assert_eq!(failed, 0, "{failed} fallbacks in {steps} steps");
    }
}
