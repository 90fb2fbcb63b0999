//! Constrained allocation for thrusters with fixed force directions (tunnel thrusters, main
//! propellers, fixed-angle azimuths), solved by Clarabel: `tau = T_bar u` (eq 4.6).
//!
//! Each thruster i produces the generalised force `T_bar[:, i] u_i` (N, N, N m per N of thrust
//! u_i, e.g. the supply vessel's `T_bar` of eq 4.6). Constraints per step k:
//!
//! * box limits `lo_i <= u_i <= hi_i` (N, asymmetric allowed: astern thrust of a propeller);
//! * optional rate limits `|u_i(k) - u_i(k-1)| <= r_i h` (N/s times the sample time);
//! * optional equality pairs `u_a = u_b` (eq 4.7: `u1 = u2, u3 = u4, u5 = u6` for the supply
//!   vessel, the nominal law c0 of eq 4.63).
//!
//! Pairs are eliminated exactly, not imposed as constraints: the thrusters are grouped by the
//! transitive closure of the pairs, each group shares one unknown `v_g` (`u = P v`, P of eq 4.7),
//! so paired thrusts are bitwise equal. A group's box is the intersection of its members' boxes and
//! rate windows. With `n_g` groups and the normalised unknowns `y_g = v_g / c_g`
//! (`c_g = max |limit|` over the group), the problem per step is
//!
//! ```text
//! min  1/2 sum_i w_i (u_i / c_i)^2 + 1/2 w_c sum_i ((u_i - u_i,prev) / c_i)^2 + rho e + 1/2 w_s |z|^2
//! s.t. G y + z = tau_s                                  (zero cone: eq 4.6 with slack)
//!      |z| <= e                                         (second-order cone of dimension 4)
//!      lo_g(k) / c_g <= y_g <= hi_g(k) / c_g            (2 n_g non-negative rows)
//! ```
//!
//! `tau_s = tau / sigma`, `sigma_j = sum_i c_i |T_bar[j, i]|` (the DOF's capacity; floored at
//! `1e-6 max_j sigma_j`), `G = diag(1/sigma) T_bar P diag(c_g)`. The slack is handled as in
//! [`super::QpAllocator`]: `rho |z|` is an exact penalty (`z = 0` whenever `tau` is attainable
//! and `rho` exceeds the multiplier norm), and both slack terms grow with `|z|`, so an unattainable
//! demand gives the sigma-weighted least-squares fit over the attainable set.
//!
//! Solver: by default the dual active-set method of `alloc::active_set` (each group a scalar block,
//! its projection a clamp to the step's box), warm-started from the previous multiplier, with
//! Clarabel as the checked fallback ([`FixedQpAllocator::fallback_use`]); [`QpSolver::Clarabel`]
//! selects Clarabel only. Clarabel warm re-solve: one `DefaultSolver` is kept; each step updates `q`
//! (change penalty) and `b` (demand, box and rate windows) in place; `P` and `A` never change. The first
//! step's previous thrust is the projection of 0 on the boxes (or [`FixedQpAllocator::reset`]).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::active_set::{self, BlockSum, DualFailure};
use super::{
    QP_MAX_ITER, QP_RHO_SLACK, QP_TOL, QP_TOL_GAP, QP_W_SLACK, QpSolver, check_qp_weights, clarabel_settings,
    slack_columns, solver_err,
};
use crate::error::{MarineError, Result, check};

/// Settings of [`FixedQpAllocator`]. Thrusts in N, rates in N/s.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedQpConfig {
    /// Thruster configuration matrix `T_bar` (3 x n, eq 4.6): column i is the generalised force
    /// (N, N, N m) of 1 N of thrust of thruster i.
    pub t_bar: DMatrix<f64>,
    /// Lower thrust limits lo_i (N, finite, < hi_i).
    pub u_min: Vec<f64>,
    /// Upper thrust limits hi_i (N, finite).
    pub u_max: Vec<f64>,
    /// Thrust rate limits (N/s, > 0; `f64::INFINITY` = none).
    pub rate_max: Vec<f64>,
    /// Equality pairs `u_a = u_b` (zero-based thruster indices, eq 4.7).
    pub pairs: Vec<[usize; 2]>,
    /// Thrust weights w_i (> 0) on the normalised thrust `u_i / c_i`.
    pub w_thrust: Vec<f64>,
    /// Weight w_c (>= 0) on the change of normalised thrust between steps.
    pub w_change: f64,
    /// Weight rho (> 0) of the 2-norm of the normalised slack (exact penalty).
    pub rho_slack: f64,
    /// Quadratic weight w_s (> 0) on the normalised slack.
    pub w_slack: f64,
    /// Sample time h (s, > 0).
    pub h: f64,
    /// Solver (default [`QpSolver::ActiveSet`], Clarabel as its checked fallback).
    pub solver: QpSolver,
    /// Iteration limit of each solver (active-set Newton iterations; Clarabel interior-point
    /// iterations), >= 1.
    pub max_iter: u32,
    /// Clarabel feasibility tolerance (> 0).
    pub tol: f64,
    /// Clarabel duality-gap tolerance (> 0).
    pub tol_gap: f64,
}

impl FixedQpConfig {
    /// Defaults for `T_bar` (3 x n) and limits: no rate limits, no pairs, `w_i = 1`, `w_c = 0`,
    /// `rho = 1e3`, `w_s = 1e4`, the active-set solver with Clarabel fallback, `max_iter = 50`,
    /// `tol = 1e-10`, `tol_gap = 1e-8`.
    pub fn new(t_bar: DMatrix<f64>, u_min: &[f64], u_max: &[f64], h: f64) -> Self {
        let n = t_bar.ncols();
        Self {
            t_bar,
            u_min: u_min.to_vec(),
            u_max: u_max.to_vec(),
            rate_max: vec![f64::INFINITY; n],
            pairs: Vec::new(),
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

/// Result of one [`FixedQpAllocator::allocate`] step (overwritten at each step).
#[derive(Debug, Clone, PartialEq)]
pub struct FixedQpOutput {
    /// Thrusts u (N), within the box and rate limits, paired entries equal.
    pub u: DVector<f64>,
    /// Achieved generalised force `T_bar u` (N, N, N m).
    pub tau_achieved: Vector3<f64>,
    /// Unmet demand `tau - T_bar u` (N, N, N m).
    pub slack: Vector3<f64>,
    /// Thrusters at a box limit (within `1e-7 c_i`).
    pub at_limit: Vec<bool>,
}

/// Histories of [`FixedQpAllocator::run`], row-major: `u` and `at_limit` are `steps x n`,
/// `tau_achieved` and `slack` are `steps x 3`.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedQpHistory {
    /// Number of demands.
    pub steps: usize,
    /// Number of thrusters.
    pub n: usize,
    /// Thrusts (N).
    pub u: Vec<f64>,
    /// Achieved generalised forces (N, N, N m).
    pub tau_achieved: Vec<f64>,
    /// Unmet demands (N, N, N m).
    pub slack: Vec<f64>,
    /// Thrusters at a box limit.
    pub at_limit: Vec<bool>,
}

/// Fixed-direction QP allocator (module docs give the problem).
pub struct FixedQpAllocator {
    cfg: FixedQpConfig,
    solver: DefaultSolver<f64>,
    /// Group of each thruster.
    group: Vec<usize>,
    /// Scale c_g of each group (N).
    cg: Vec<f64>,
    /// Scale c_i of each thruster (N).
    ci: Vec<f64>,
    /// Box of each group (N).
    glo: Vec<f64>,
    ghi: Vec<f64>,
    /// Box of each group at the current step (N).
    slo: Vec<f64>,
    shi: Vec<f64>,
    sigma: Vector3<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    u_prev: Vec<f64>,
    out: FixedQpOutput,
    /// Diagonal of P on y (the group weights W_g).
    pdiag: Vec<f64>,
    /// Columns of G, one per group.
    gcols: Vec<[f64; 3]>,
    /// Solution of the step: normalised group thrusts y_g.
    xs: Vec<f64>,
    /// Multiplier of the equality rows (active-set sign, warm start).
    y_dual: Vector3<f64>,
    last_iterations: u32,
    last_status: SolverStatus,
    last_fallback: bool,
    fallbacks: u64,
}

impl std::fmt::Debug for FixedQpAllocator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FixedQpAllocator").field("cfg", &self.cfg).finish_non_exhaustive()
    }
}

fn find(parent: &mut [usize], i: usize) -> usize {
    let mut r = i;
    while parent[r] != r {
        r = parent[r];
    }
    let mut k = i;
    while parent[k] != r {
        let next = parent[k];
        parent[k] = r;
        k = next;
    }
    r
}

impl FixedQpAllocator {
    /// Builds the problem and the solver; validates every field of `cfg` (named
    /// [`MarineError::Config`] errors: sizes, non-finite values, `lo >= hi`, empty pair boxes).
    #[allow(non_snake_case)]
    pub fn new(cfg: FixedQpConfig) -> Result<Self> {
        let n = cfg.t_bar.ncols();
        if cfg.t_bar.nrows() != 3 || n == 0 {
            return Err(MarineError::config(
                "alloc.fixed_qp.t_bar",
                format!("{}x{}", cfg.t_bar.nrows(), n),
                "3 x n with n >= 1",
            ));
        }
        check::all_finite("alloc.fixed_qp.t_bar", cfg.t_bar.as_slice())?;
        check::len("alloc.fixed_qp.u_min", cfg.u_min.len(), n)?;
        check::len("alloc.fixed_qp.u_max", cfg.u_max.len(), n)?;
        check::len("alloc.fixed_qp.rate_max", cfg.rate_max.len(), n)?;
        check::len("alloc.fixed_qp.w_thrust", cfg.w_thrust.len(), n)?;
        check::all_finite("alloc.fixed_qp.u_min", &cfg.u_min)?;
        check::all_finite("alloc.fixed_qp.u_max", &cfg.u_max)?;
        for i in 0..n {
            if cfg.u_min[i] >= cfg.u_max[i] {
                return Err(MarineError::config(
                    format!("alloc.fixed_qp.u_min[{i}]"),
                    cfg.u_min[i],
                    format!("a value < u_max[{i}] = {}", cfg.u_max[i]),
                ));
            }
            check::positive(&format!("alloc.fixed_qp.w_thrust[{i}]"), cfg.w_thrust[i])?;
            let r = cfg.rate_max[i];
            if r.is_nan() || r <= 0.0 {
                return Err(MarineError::config(format!("alloc.fixed_qp.rate_max[{i}]"), r, "> 0 (N/s) or inf"));
            }
        }
        check_qp_weights("alloc.fixed_qp", cfg.w_change, cfg.rho_slack, cfg.w_slack, cfg.h)?;
        let settings = clarabel_settings("alloc.fixed_qp", cfg.max_iter, cfg.tol, cfg.tol_gap)?;

        // groups: transitive closure of the pairs
        let mut parent: Vec<usize> = (0..n).collect();
        for (k, &[a, b]) in cfg.pairs.iter().enumerate() {
            if a >= n || b >= n || a == b {
                return Err(MarineError::config(
                    format!("alloc.fixed_qp.pairs[{k}]"),
                    format!("[{a}, {b}]"),
                    format!("two different thruster indices < {n}"),
                ));
            }
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            parent[ra.max(rb)] = ra.min(rb);
        }
        let mut root_to_group = vec![usize::MAX; n];
        let mut group = vec![0; n];
        let mut ng = 0;
        for i in 0..n {
            let r = find(&mut parent, i);
            if root_to_group[r] == usize::MAX {
                root_to_group[r] = ng;
                ng += 1;
            }
            group[i] = root_to_group[r];
        }
        let ci: Vec<f64> = (0..n).map(|i| cfg.u_min[i].abs().max(cfg.u_max[i].abs())).collect();
        let mut cg = vec![0.0_f64; ng];
        let mut glo = vec![f64::NEG_INFINITY; ng];
        let mut ghi = vec![f64::INFINITY; ng];
        for i in 0..n {
            let gi = group[i];
            cg[gi] = cg[gi].max(ci[i]);
            glo[gi] = glo[gi].max(cfg.u_min[i]);
            ghi[gi] = ghi[gi].min(cfg.u_max[i]);
        }
        for gi in 0..ng {
            if glo[gi] >= ghi[gi] {
                let members: Vec<usize> = (0..n).filter(|&i| group[i] == gi).collect();
                return Err(MarineError::config(
                    "alloc.fixed_qp.pairs",
                    format!("thrusters {members:?} with common box [{}, {}]", glo[gi], ghi[gi]),
                    "paired thrusters whose limits overlap in an interval",
                ));
            }
        }

        let mut sigma = Vector3::zeros();
        for j in 0..3 {
            sigma[j] = (0..n).map(|i| ci[i] * cfg.t_bar[(j, i)].abs()).sum::<f64>();
        }
        let smax = sigma.max();
        if smax.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(MarineError::config("alloc.fixed_qp.t_bar", "all zero", "at least one non-zero column"));
        }
        sigma.iter_mut().for_each(|s| *s = s.max(1e-6 * smax));

        // G = diag(1/sigma) T_bar P diag(c_g)
        let mut g = DMatrix::zeros(3, ng);
        for i in 0..n {
            for j in 0..3 {
                g[(j, group[i])] += cfg.t_bar[(j, i)] * cg[group[i]] / sigma[j];
            }
        }

        let nx = ng + 4;
        // variables: y (ng), z (3), e; rows: 0..3 equality G y + z = tau_s, 3..3+ng lower box
        // (y - lo / c_g >= 0 -> -y + s = -lo / c_g), 3+ng..3+2ng upper box (hi / c_g - y >= 0),
        // then the slack cone (e, z)
        let r_slk = 3 + 2 * ng;
        let m = r_slk + 4;

        // P (diagonal): sum_i in g (w_i + w_c) (c_g / c_i)^2 on y, w_s on z, nothing on e
        let mut pdiag = vec![0.0; ng];
        for i in 0..n {
            let r = cg[group[i]] / ci[i];
            pdiag[group[i]] += (cfg.w_thrust[i] + cfg.w_change) * r * r;
        }
        let pdiag_y = pdiag.clone();
        pdiag.extend_from_slice(&[cfg.w_slack; 3]);
        let mut p_colptr = vec![0usize];
        let mut p_row = Vec::new();
        for c in 0..nx {
            if c < ng + 3 {
                p_row.push(c);
            }
            p_colptr.push(p_row.len());
        }
        let P = CscMatrix::new(nx, nx, p_colptr, p_row, pdiag);

        let mut colptr = vec![0usize];
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        for c in 0..ng {
            for j in 0..3 {
                rows.push(j);
                vals.push(g[(j, c)]);
            }
            rows.extend_from_slice(&[3 + c, 3 + ng + c]);
            vals.extend_from_slice(&[-1.0, 1.0]);
            colptr.push(rows.len());
        }
        slack_columns(r_slk, &mut colptr, &mut rows, &mut vals);
        let A = CscMatrix::new(m, nx, colptr, rows, vals);

        let mut q = vec![0.0; nx];
        q[ng + 3] = cfg.rho_slack;
        let b = vec![0.0; m];
        let cones = [
            SupportedConeT::ZeroConeT(3),
            SupportedConeT::NonnegativeConeT(2 * ng),
            SupportedConeT::SecondOrderConeT(4),
        ];

        let solver = DefaultSolver::new(&P, &q, &A, &b, &cones, settings)
            .map_err(|e| solver_err(SolverStatus::Unsolved, 0, format!("setup failed: {e}")))?;

        let u_prev: Vec<f64> = (0..n).map(|i| 0.0_f64.clamp(glo[group[i]], ghi[group[i]])).collect();
        let out = FixedQpOutput {
            u: DVector::from_column_slice(&u_prev),
            tau_achieved: Vector3::zeros(),
            slack: Vector3::zeros(),
            at_limit: vec![false; n],
        };
        Ok(Self {
            cfg,
            solver,
            group,
            cg,
            ci,
            slo: glo.clone(),
            shi: ghi.clone(),
            glo,
            ghi,
            sigma,
            q,
            b,
            u_prev,
            out,
            pdiag: pdiag_y,
            gcols: (0..ng).map(|c| [g[(0, c)], g[(1, c)], g[(2, c)]]).collect(),
            xs: vec![0.0; ng],
            y_dual: Vector3::zeros(),
            last_iterations: 0,
            last_status: SolverStatus::Unsolved,
            last_fallback: false,
            fallbacks: 0,
        })
    }

    /// Number of groups (independent unknowns after the pair elimination).
    pub fn n_groups(&self) -> usize {
        self.cg.len()
    }

    /// [`FixedQpAllocator::allocate`] through the demands `taus`: the histories; stops at the
    /// first error.
    pub fn run(&mut self, taus: &[Vector3<f64>]) -> Result<FixedQpHistory> {
        let (k, n) = (taus.len(), self.cfg.t_bar.ncols());
        let mut h = FixedQpHistory {
            steps: k,
            n,
            u: Vec::with_capacity(k * n),
            tau_achieved: Vec::with_capacity(k * 3),
            slack: Vec::with_capacity(k * 3),
            at_limit: Vec::with_capacity(k * n),
        };
        let mut check = crate::parallel::InterruptCheck::per_work(crate::parallel::INTERRUPT_CHECK_WORK / 64);
        for t in taus {
            check.tick("allocation run")?;
            let o = self.allocate(t)?;
            h.u.extend_from_slice(o.u.as_slice());
            h.tau_achieved.extend_from_slice(o.tau_achieved.as_slice());
            h.slack.extend_from_slice(o.slack.as_slice());
            h.at_limit.extend_from_slice(&o.at_limit);
        }
        Ok(h)
    }

    /// Allocates `tau` (N, N, N m): returns the thrusts, the achieved force `T_bar u` and the slack.
    ///
    /// The step's box of group g is `[max(lo_g, max_i (u_i,prev - r_i h)), min(hi_g, min_i (u_i,prev + r_i h))]`
    /// (never empty: it contains the previous thrust). The solved thrust is clamped to that box
    /// (removes interior-point residue of order `tol`, never a visible change). Errors:
    /// [`MarineError::Config`] for a non-finite `tau`; [`MarineError::Solver`] (status,
    /// iterations, residuals, demand) when Clarabel returns neither `Solved` nor `AlmostSolved`; the
    /// previous thrusts are then kept.
    pub fn allocate(&mut self, tau: &Vector3<f64>) -> Result<&FixedQpOutput> {
        check::all_finite("alloc.fixed_qp.tau", tau.as_slice())?;
        let n = self.group.len();
        let ng = self.cg.len();
        let (lo, hi) = (&mut self.slo, &mut self.shi);
        lo.copy_from_slice(&self.glo);
        hi.copy_from_slice(&self.ghi);
        for i in 0..n {
            let gi = self.group[i];
            let d = self.cfg.rate_max[i] * self.cfg.h;
            lo[gi] = lo[gi].max(self.u_prev[i] - d);
            hi[gi] = hi[gi].min(self.u_prev[i] + d);
        }
        for gi in 0..ng {
            self.b[3 + gi] = -lo[gi] / self.cg[gi];
            self.b[3 + ng + gi] = hi[gi] / self.cg[gi];
        }
        for j in 0..3 {
            self.b[j] = tau[j] / self.sigma[j];
        }
        self.q[..ng].iter_mut().for_each(|x| *x = 0.0);
        if self.cfg.w_change > 0.0 {
            for i in 0..n {
                let gi = self.group[i];
                self.q[gi] -= self.cfg.w_change * self.cg[gi] * self.u_prev[i] / (self.ci[i] * self.ci[i]);
            }
        }
        let tau_s = Vector3::new(self.b[0], self.b[1], self.b[2]);
        self.last_fallback = false;
        let mut failure = None;
        if self.cfg.solver == QpSolver::ActiveSet {
            match self.solve_active_set(&tau_s) {
                Ok(it) => {
                    self.last_status = SolverStatus::Solved;
                    self.last_iterations = it;
                }
                Err(e) => failure = Some(e),
            }
        }
        if self.cfg.solver == QpSolver::Clarabel || failure.is_some() {
            self.solve_clarabel(tau, failure.as_ref())?;
            if failure.is_some() {
                self.last_fallback = true;
                self.fallbacks += 1;
            }
        }
        for i in 0..n {
            let gi = self.group[i];
            let u = (self.cg[gi] * self.xs[gi]).clamp(self.slo[gi], self.shi[gi]);
            self.out.u[i] = u;
            let tol = 1e-7 * self.ci[i];
            self.out.at_limit[i] = u <= self.cfg.u_min[i] + tol || u >= self.cfg.u_max[i] - tol;
            self.u_prev[i] = u;
        }
        let mut ta = Vector3::zeros();
        for i in 0..n {
            for j in 0..3 {
                ta[j] += self.cfg.t_bar[(j, i)] * self.out.u[i];
            }
        }
        self.out.tau_achieved = ta;
        self.out.slack = tau - self.out.tau_achieved;
        Ok(&self.out)
    }

    /// The step's QP by the dual active-set method (module `active_set`; each group a scalar
    /// block clamped to its box), warm-started from the previous multiplier, then checked (box
    /// and duality gap). Writes `xs`; returns the Newton iterations.
    fn solve_active_set(&mut self, tau_s: &Vector3<f64>) -> std::result::Result<u32, DualFailure> {
        let ng = self.cg.len();
        let (gcols, pdiag, q, b) = (&self.gcols, &self.pdiag, &self.q, &self.b);
        let xs = &mut self.xs;
        let eval = |y: &Vector3<f64>| -> BlockSum {
            let mut s = BlockSum::zero();
            for k in 0..ng {
                let g = gcols[k];
                let w = pdiag[k];
                let v = -q[k] + g[0] * y[0] + g[1] * y[1] + g[2] * y[2];
                let (lo, hi) = (-b[3 + k], b[3 + ng + k]);
                let u = v / w;
                let (x, j) = if u <= lo {
                    (lo, 0.0)
                } else if u >= hi {
                    (hi, 0.0)
                } else {
                    (u, 1.0 / w)
                };
                xs[k] = x;
                s.conj += v * x - 0.5 * w * x * x;
                for r in 0..3 {
                    s.gx[r] += g[r] * x;
                }
                if j > 0.0 {
                    s.h += Matrix3::from_fn(|r, c| g[r] * g[c] * j);
                }
            }
            s
        };
        let sol =
            active_set::solve(&self.y_dual, tau_s, self.cfg.rho_slack, self.cfg.w_slack, self.cfg.max_iter, eval)?;
        let fail = |status| DualFailure { status, iterations: sol.iterations, residual: 0.0 };
        let mut primal = 0.0;
        let mut zf = *tau_s;
        for k in 0..ng {
            let x = self.xs[k];
            if !(x >= -self.b[3 + k] && x <= self.b[3 + ng + k]) {
                return Err(fail("KktCheckFailed(box)"));
            }
            primal += 0.5 * self.pdiag[k] * x * x + self.q[k] * x;
            for r in 0..3 {
                zf[r] -= self.gcols[k][r] * x;
            }
        }
        active_set::check_gap(&sol, primal, &zf, self.cfg.rho_slack, self.cfg.w_slack)?;
        self.y_dual = sol.y;
        Ok(sol.iterations)
    }

    /// The step's QP by Clarabel (`q`, `b` set by the caller); `prior` is the active-set failure
    /// that led here, if any (named in the error). Writes `xs` and the warm-start multiplier.
    fn solve_clarabel(&mut self, tau: &Vector3<f64>, prior: Option<&DualFailure>) -> Result<()> {
        let upd =
            |e: clarabel::solver::DataUpdateError| solver_err(SolverStatus::Unsolved, 0, format!("data update: {e}"));
        self.solver.update_q(&self.q).map_err(upd)?;
        self.solver.update_b(&self.b).map_err(upd)?;
        self.solver.solve();
        let sol = &self.solver.solution;
        self.last_status = sol.status;
        self.last_iterations = sol.iterations;
        if !matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            let before = prior.map(|e| format!("; {e}")).unwrap_or_default();
            return Err(solver_err(
                sol.status,
                sol.iterations,
                format!(
                    "r_prim = {:e}, r_dual = {:e}, tau = [{}, {}, {}]{before}",
                    sol.r_prim, sol.r_dual, tau[0], tau[1], tau[2]
                ),
            ));
        }
        let ng = self.cg.len();
        self.xs.copy_from_slice(&sol.x[..ng]);
        self.y_dual = -Vector3::new(sol.z[0], sol.z[1], sol.z[2]);
        Ok(())
    }

    /// Whether the last step needed the Clarabel fallback of the active-set solver, and how many
    /// steps did so in total.
    pub fn fallback_use(&self) -> (bool, u64) {
        (self.last_fallback, self.fallbacks)
    }

    /// Status and iteration count of the last Clarabel solve.
    pub fn last_solve(&self) -> (String, u32) {
        (format!("{:?}", self.last_status), self.last_iterations)
    }

    /// Generalised-force normalisation `sigma` (N, N, N m).
    pub fn slack_scale(&self) -> Vector3<f64> {
        self.sigma
    }

    /// Previous-step thrusts (N).
    pub fn u(&self) -> &[f64] {
        &self.u_prev
    }

    /// Sets the previous thrusts (N): within the limits and equal within each pair group.
    pub fn reset(&mut self, u: &[f64]) -> Result<()> {
        let n = self.group.len();
        check::len("alloc.fixed_qp.u", u.len(), n)?;
        check::all_finite("alloc.fixed_qp.u", u)?;
        for i in 0..n {
            check::in_range(&format!("alloc.fixed_qp.u[{i}]"), u[i], self.cfg.u_min[i], self.cfg.u_max[i])?;
            if let Some(k) = (0..i).find(|&k| self.group[k] == self.group[i])
                && u[k].to_bits() != u[i].to_bits()
            {
                return Err(MarineError::config(
                    format!("alloc.fixed_qp.u[{i}]"),
                    u[i],
                    format!("equal to its paired u[{k}] = {}", u[k]),
                ));
            }
        }
        self.u_prev.copy_from_slice(u);
        self.out.u.copy_from_slice(u);
        Ok(())
    }

    /// Output of the last successful allocation.
    pub fn output(&self) -> &FixedQpOutput {
        &self.out
    }

    /// Configuration in use.
    pub fn config(&self) -> &FixedQpConfig {
        &self.cfg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ThrusterBank;
    use crate::vessel::catalogue::{SUPPLY_ALPHA_DEG, SUPPLY_PAIRS as PAIRS};
    use nalgebra::Matrix3;
    use rand::{RngExt, SeedableRng};

    /// The supply vessel of Table 4.1 (azimuths held at their catalogue angles): configuration
    /// matrix and thrust limits, as the FDI model of Ch. 4 sees it.
    struct Supply {
        t_bar: DMatrix<f64>,
        u_min: Vec<f64>,
        u_max: Vec<f64>,
    }

    fn supply() -> Supply {
        let bank =
            ThrusterBank::supply_table_4_1(SUPPLY_ALPHA_DEG[4].to_radians(), SUPPLY_ALPHA_DEG[5].to_radians()).unwrap();
        Supply {
            t_bar: bank.configuration_matrix(),
            u_min: bank.specs().iter().map(|s| s.f_min).collect(),
            u_max: bank.specs().iter().map(|s| s.f_max).collect(),
        }
    }

    fn supply_cfg(pairs: bool) -> FixedQpConfig {
        let c = supply();
        let mut cfg = FixedQpConfig::new(c.t_bar, &c.u_min, &c.u_max, 0.1);
        if pairs {
            cfg.pairs = PAIRS.to_vec();
        }
        cfg
    }

    fn t_bar() -> DMatrix<f64> {
        supply().t_bar
    }

    fn assert_meets(u: &DVector<f64>, tau: &Vector3<f64>, scale: &Vector3<f64>) {
        let got = t_bar() * u;
        for j in 0..3 {
            assert!((got[j] - tau[j]).abs() <= 1e-9 * scale[j], "dof {j}: T u = {} vs tau = {}", got[j], tau[j]);
        }
    }

    #[test]
    fn feasible_demand_is_met_without_pairs() {
        let mut a = FixedQpAllocator::new(supply_cfg(false)).unwrap();
        let tau = Vector3::new(2e5, 5e4, 1e6);
        let out = a.allocate(&tau).unwrap().clone();
        assert_meets(&out.u, &tau, &a.slack_scale());
        assert_eq!(a.n_groups(), 6);
    }

    #[test]
    fn pairs_equal_and_match_the_direct_c0_solve() {
        let mut a = FixedQpAllocator::new(supply_cfg(true)).unwrap();
        assert_eq!(a.n_groups(), 3);
        let c = supply();
        // independent: eq (4.7) u = P v with T_bar P v = tau, solved by LU (nalgebra)
        let tp = Matrix3::from_fn(|r, p| c.t_bar[(r, PAIRS[p][0])] + c.t_bar[(r, PAIRS[p][1])]);
        for tau in [Vector3::new(2e5, 5e4, 1e6), Vector3::new(-1e5, 1e5, -3e6), Vector3::new(3e5, -8e4, 2e6)] {
            let v = tp.lu().solve(&tau).unwrap();
            // inside the pair limits (intersection of both thrusters' boxes)
            for (p, pair) in PAIRS.iter().enumerate() {
                assert!(v[p] > c.u_min[pair[0]] && v[p] < c.u_max[pair[0]], "test demand must be attainable");
            }
            let out = a.allocate(&tau).unwrap().clone();
            for (p, pair) in PAIRS.iter().enumerate() {
                assert!((out.u[pair[0]] - out.u[pair[1]]).abs() <= 1e-9 * c.u_max[pair[0]]);
                assert!(
                    (out.u[pair[0]] - v[p]).abs() <= 1e-9 * c.u_max[pair[0]],
                    "pair {p}: {} vs {}",
                    out.u[pair[0]],
                    v[p]
                );
            }
            assert_meets(&out.u, &tau, &a.slack_scale());
        }
    }

    #[test]
    fn limits_and_rates_never_violated_under_random_demands() {
        let c = supply();
        for pairs in [false, true] {
            let mut cfg = supply_cfg(pairs);
            cfg.rate_max = vec![2e5, 2e5, 1e5, 1e5, 1.5e5, 1.5e5];
            cfg.w_change = 0.1;
            let rates = cfg.rate_max.clone();
            let mut a = FixedQpAllocator::new(cfg).unwrap();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let mut prev = [0.0; 6];
            let mut exact = 0;
            let mut tau = Vector3::zeros();
            for k in 0..300 {
                // a new random demand held for 30 steps (rate-limited thrusts can settle on it)
                if k % 30 == 0 {
                    tau = Vector3::new(
                        1.2e6 * (rng.random::<f64>() - 0.5),
                        6e5 * (rng.random::<f64>() - 0.5),
                        8e6 * (rng.random::<f64>() - 0.5),
                    );
                }
                let out = a.allocate(&tau).unwrap().clone();
                for i in 0..6 {
                    assert!(out.u[i] >= c.u_min[i] && out.u[i] <= c.u_max[i], "step {k} u[{i}] = {}", out.u[i]);
                    assert!((out.u[i] - prev[i]).abs() <= rates[i] * 0.1 * (1.0 + 1e-12), "step {k} rate {i}");
                    prev[i] = out.u[i];
                }
                if pairs {
                    for pair in PAIRS {
                        assert_eq!(out.u[pair[0]].to_bits(), out.u[pair[1]].to_bits());
                    }
                }
                assert!((out.tau_achieved + out.slack - tau).norm() <= 1e-9 * tau.norm());
                if out.slack.norm() < 1e-9 * tau.norm() {
                    exact += 1;
                }
            }
            assert!(exact > 0, "some random demands are met exactly");
        }
    }

    #[test]
    fn unattainable_demand_saturates_every_thruster_at_the_analytic_vertex() {
        // the sigma-weighted projection of p on the zonotope {T u : lo <= u <= hi} is the vertex
        // T u_max when S^2 (p - T u_max) = c has T_i . c > 0 for every column (normal cone of that
        // vertex); c = (1, 0.5, 1e-3) does for the supply T_bar, so p = T u_max + S^-2 c / k
        let mut a = FixedQpAllocator::new(supply_cfg(false)).unwrap();
        let c = supply();
        let s = a.slack_scale();
        let cdir = Vector3::new(1.0, 0.5, 1e-3);
        for i in 0..6 {
            assert!((0..3).map(|r| c.t_bar[(r, i)] * cdir[r]).sum::<f64>() > 0.0);
        }
        let u_max = DVector::from_column_slice(&c.u_max);
        let vertex = t_bar() * &u_max;
        let tau =
            vertex.clone() + Vector3::new(s[0] * s[0] * cdir[0], s[1] * s[1] * cdir[1], s[2] * s[2] * cdir[2]) * 1e-6;
        let out = a.allocate(&tau).unwrap().clone();
        for i in 0..6 {
            assert!((out.u[i] - c.u_max[i]).abs() <= 1e-7 * c.u_max[i], "u[{i}] = {} vs {}", out.u[i], c.u_max[i]);
            assert!(out.at_limit[i]);
        }
        for j in 0..3 {
            assert!((out.tau_achieved[j] - vertex[j]).abs() <= 1e-7 * s[j]);
        }
    }

    #[test]
    fn config_errors_are_named() {
        let e = |cfg: FixedQpConfig| FixedQpAllocator::new(cfg).unwrap_err().to_string();
        let mut cfg = supply_cfg(false);
        cfg.u_max.pop();
        assert!(e(cfg).contains("alloc.fixed_qp.u_max"));
        let mut cfg = supply_cfg(false);
        cfg.u_min[2] = 2e5;
        let msg = e(cfg);
        assert!(msg.contains("alloc.fixed_qp.u_min[2]") && msg.contains("200000"), "{msg}");
        let mut cfg = supply_cfg(false);
        cfg.t_bar[(1, 3)] = f64::NAN;
        assert!(e(cfg).contains("alloc.fixed_qp.t_bar"));
        let mut cfg = supply_cfg(false);
        cfg.u_min[0] = f64::INFINITY;
        assert!(e(cfg).contains("alloc.fixed_qp.u_min"));
        let mut cfg = supply_cfg(false);
        cfg.rate_max[1] = 0.0;
        assert!(e(cfg).contains("alloc.fixed_qp.rate_max[1]"));
        let mut cfg = supply_cfg(false);
        cfg.pairs = vec![[0, 6]];
        assert!(e(cfg).contains("alloc.fixed_qp.pairs[0]"));
        let mut cfg = supply_cfg(false);
        cfg.u_min[1] = 4.5e5;
        cfg.u_max[1] = 5e5;
        cfg.pairs = vec![[0, 1]];
        assert!(e(cfg).contains("alloc.fixed_qp.pairs"));
        let cfg = FixedQpConfig::new(DMatrix::zeros(2, 6), &[-1.0; 6], &[1.0; 6], 0.1);
        assert!(e(cfg).contains("3 x n"));
        let mut a = FixedQpAllocator::new(supply_cfg(false)).unwrap();
        assert!(a.allocate(&Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err().to_string().contains("alloc.fixed_qp.tau"));
        assert!(a.reset(&[0.0, 1.0, 0.0, 0.0, 0.0, 9e5]).unwrap_err().to_string().contains("u[5]"));
        let mut p = FixedQpAllocator::new(supply_cfg(true)).unwrap();
        assert!(p.reset(&[1.0, 2.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err().to_string().contains("paired"));
    }

    #[test]
    fn unsolved_status_is_a_solver_error_with_numbers() {
        // Clarabel's path (the active-set method converges in one Newton step on this demand)
        let mut cfg = supply_cfg(false);
        cfg.max_iter = 1;
        cfg.solver = QpSolver::Clarabel;
        let mut a = FixedQpAllocator::new(cfg).unwrap();
        let before = a.u().to_vec();
        let err = a.allocate(&Vector3::new(2e5, 5e4, 1e6)).unwrap_err();
        assert!(matches!(err, MarineError::Solver { .. }), "{err}");
        let msg = err.to_string();
        assert!(msg.contains("MaxIterations") && msg.contains("r_prim") && msg.contains("200000"), "{msg}");
        assert_eq!(a.u(), &before[..]);
    }
}
