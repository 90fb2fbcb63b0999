//! Thrust allocation for azimuth thrusters (thesis Sec 4.6, eqs 4.64-4.76; Ch. 5 eqs 5.1-5.3).
//!
//! Blocks, each usable alone:
//!
//! * [`AzimuthGeometry`]: the configuration matrix `T(alpha) = A B(alpha)` (eqs 4.65-4.68, 5.1-5.3).
//! * [`dls_pinv_apply`]: damped-least-squares inverse `T^T (T T^T + lambda^2 I)^-1 tau` (eq 4.76).
//! * [`StaticAllocator`]: low-pass demand filter (eq 4.70) + extended-thrust allocation
//!   `t = A^+ tau`, `alpha_i = atan2(t_y,i, t_x,i)`, `f_i = |t_i|` (eqs 4.69, 4.71).
//! * [`DynamicAllocator`]: static part + band-pass demand (eq 4.74) mapped through the Jacobian
//!   (eqs 4.72-4.73) and DLS superposition (eqs 4.75-4.76).
//! * [`QpAllocator`]: constrained convex allocation solved by Clarabel (thrust circles, azimuth
//!   rates, forbidden sectors, slack).
//! * [`FixedQpAllocator`]: constrained allocation for fixed-direction thrusters `tau = T_bar u`
//!   (eq 4.6): box and rate limits, equality pairs (eq 4.7), slack; Clarabel.
//! * [`PinvAllocator`]: weighted pseudo-inverse over any thruster bank (fixed-direction thrusters
//!   and azimuths), thrusts saturated afterwards.
//! * [`saturate_uniform`]: the saturation rule used by the static/dynamic allocators.
//!
//! Saturation is never silent: every allocator returns an [`AllocOutput`] with the achieved
//! generalised force `T(alpha) f`, the unmet part (slack), per-thruster saturation flags and the
//! scale factor applied.

mod active_set;
mod fixed_qp;
mod pinv;
mod qp;

pub use fixed_qp::{FixedQpAllocator, FixedQpConfig, FixedQpHistory, FixedQpOutput};
pub use pinv::PinvAllocator;
pub use qp::{QpAllocator, QpConfig};

use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector2, Vector3};

use crate::actuator::ThrusterSpec;
use crate::error::{MarineError, Result, check};
use crate::math::ssa;

/// Solver of the allocation QPs ([`QpAllocator`], [`FixedQpAllocator`]).
///
/// `ActiveSet` (default): the small dense dual Newton / active-set method of `alloc::active_set`
/// (exact thrust circles, warm-started from the previous step's multiplier and active set), with
/// Clarabel as the checked fallback when it does not converge within `max_iter` iterations or its
/// KKT check fails (counted by `fallback_use`). `Clarabel`: the interior-point solver only (its
/// own fallback settings for stalls, as before). Same answers to 1e-8 in normalised thrust
/// (`docs/decisions/alloc.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpSolver {
    /// Dual active-set (semismooth Newton) solver, Clarabel as fallback.
    #[default]
    ActiveSet,
    /// Clarabel (interior point) only.
    Clarabel,
}

impl QpSolver {
    /// The solver named `name` (`"active_set"` or `"clarabel"`); otherwise a one-line `Config`
    /// error naming `field`.
    pub fn parse(field: &str, name: &str) -> crate::error::Result<Self> {
        match name {
            "active_set" => Ok(Self::ActiveSet),
            "clarabel" => Ok(Self::Clarabel),
            other => {
                Err(crate::error::MarineError::config(field, format!("{other:?}"), "\"active_set\" or \"clarabel\""))
            }
        }
    }

    /// The name [`QpSolver::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::ActiveSet => "active_set",
            Self::Clarabel => "clarabel",
        }
    }
}

/// Clarabel settings shared by the allocation QPs ([`QpAllocator`], [`FixedQpAllocator`]), after
/// checking `tol`, `tol_gap` (> 0) and `max_iter` (>= 1) under the field prefix `prefix`
/// (`alloc.qp`, `alloc.fixed_qp`): feasibility tolerance `tol`, absolute and relative gap
/// tolerance `tol_gap`, no presolve, the sparsity pattern kept (in-place data updates), no
/// iterative refinement (the ~30-row regularised LDL is solved to ~1e-15 without it; refinement
/// cost ~30 % of a solve in callgrind for no change of the result), step fraction 0.995 (-0.8
/// iterations per warm solve against 0.99 on the `qp_warm` benches).
fn clarabel_settings(
    prefix: &str,
    max_iter: u32,
    tol: f64,
    tol_gap: f64,
) -> Result<clarabel::solver::DefaultSettings<f64>> {
    check::positive(&format!("{prefix}.tol"), tol)?;
    check::positive(&format!("{prefix}.tol_gap"), tol_gap)?;
    if max_iter == 0 {
        return Err(MarineError::config(format!("{prefix}.max_iter"), 0, ">= 1"));
    }
    clarabel::solver::DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(max_iter)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .tol_feas(tol)
        .tol_gap_abs(tol_gap)
        .tol_gap_rel(tol_gap)
        .iterative_refinement_enable(false)
        .max_step_fraction(0.995)
        .build()
        .map_err(|e| MarineError::config(format!("{prefix}.settings"), e, "valid Clarabel settings"))
}

/// Defaults shared by [`QpConfig::new`] and [`FixedQpConfig::new`] (one home): the slack's exact
/// penalty `rho` and quadratic weight `w_s`, each solver's iteration limit, Clarabel's
/// feasibility and duality-gap tolerances.
const QP_RHO_SLACK: f64 = 1e3;
const QP_W_SLACK: f64 = 1e4;
const QP_MAX_ITER: u32 = 50;
const QP_TOL: f64 = 1e-10;
const QP_TOL_GAP: f64 = 1e-8;

/// Checks the cost weights and the sample time shared by the allocation QPs: `w_change >= 0`,
/// `rho_slack`, `w_slack`, `h > 0` (fields under `prefix`).
fn check_qp_weights(prefix: &str, w_change: f64, rho_slack: f64, w_slack: f64, h: f64) -> Result<()> {
    check::non_negative(&format!("{prefix}.w_change"), w_change)?;
    check::positive(&format!("{prefix}.rho_slack"), rho_slack)?;
    check::positive(&format!("{prefix}.w_slack"), w_slack)?;
    check::positive(&format!("{prefix}.h"), h)?;
    Ok(())
}

/// The constraint columns (CSC) of the QP slack `z` (3) and its bound `e` shared by the QP
/// allocators: `z_j` in equality row `j` (+1) and in cone row `r_slk + 1 + j` (-1), `e` in cone
/// row `r_slk` (-1), so that `(e, z)` lies in the second-order cone.
fn slack_columns(r_slk: usize, colptr: &mut Vec<usize>, rows: &mut Vec<usize>, vals: &mut Vec<f64>) {
    for j in 0..3 {
        rows.extend_from_slice(&[j, r_slk + 1 + j]);
        vals.extend_from_slice(&[1.0, -1.0]);
        colptr.push(rows.len());
    }
    rows.push(r_slk);
    vals.push(-1.0);
    colptr.push(rows.len());
}

/// A Clarabel failure as [`MarineError::Solver`] with its status and iteration count.
fn solver_err(status: clarabel::solver::SolverStatus, iterations: u32, detail: impl Into<String>) -> MarineError {
    MarineError::solver("clarabel", format!("{status:?}"), iterations, detail)
}

/// Positions of `n` azimuth thrusters in the body frame (m): `lx` forward, `ly` starboard.
///
/// Column i of `T(alpha)` is `[cos a_i; sin a_i; l_x,i sin a_i - l_y,i cos a_i]` (eq 5.1),
/// factorised as `T = A B(alpha)` with `A` (3 x 2n) of eq (5.2) and `B = blockdiag([cos a_i; sin a_i])`
/// (eq 5.3). Units: forces N, moment N m, angles rad.
#[derive(Debug, Clone, PartialEq)]
pub struct AzimuthGeometry {
    lx: Vec<f64>,
    ly: Vec<f64>,
}

impl AzimuthGeometry {
    /// Builds the geometry; `lx`, `ly` (m) must be finite, of equal non-zero length.
    pub fn new(lx: &[f64], ly: &[f64]) -> Result<Self> {
        crate::caps::at_most("alloc.lx", lx.len(), crate::caps::MAX_THRUSTERS)?;
        if lx.is_empty() {
            return Err(MarineError::config("alloc.lx", "length 0", "at least one thruster"));
        }
        check::len("alloc.ly", ly.len(), lx.len())?;
        check::all_finite("alloc.lx", lx)?;
        check::all_finite("alloc.ly", ly)?;
        Ok(Self { lx: lx.to_vec(), ly: ly.to_vec() })
    }

    /// The allocation projection of thruster descriptions (the plant's [`ThrusterSpec`]s):
    /// their positions `(l_x, l_y)`; the angles are the allocator's unknowns.
    pub fn of(thrusters: &[ThrusterSpec]) -> Result<Self> {
        let lx: Vec<f64> = thrusters.iter().map(|s| s.l_x).collect();
        let ly: Vec<f64> = thrusters.iter().map(|s| s.l_y).collect();
        Self::new(&lx, &ly)
    }

    /// Number of thrusters n.
    pub fn n(&self) -> usize {
        self.lx.len()
    }

    /// Longitudinal positions l_x (m).
    pub fn lx(&self) -> &[f64] {
        &self.lx
    }

    /// Lateral positions l_y (m).
    pub fn ly(&self) -> &[f64] {
        &self.ly
    }

    /// Extended-thrust matrix A (3 x 2n) of eq (4.67)/(5.2): `tau = A t`.
    pub fn a_matrix(&self) -> DMatrix<f64> {
        let n = self.n();
        let mut a = DMatrix::zeros(3, 2 * n);
        for i in 0..n {
            a[(0, 2 * i)] = 1.0;
            a[(1, 2 * i + 1)] = 1.0;
            a[(2, 2 * i)] = -self.ly[i];
            a[(2, 2 * i + 1)] = self.lx[i];
        }
        a
    }

    /// B(alpha) (2n x n) of eq (4.68)/(5.3): `t = B(alpha) f`.
    pub fn b_matrix(&self, alpha: &[f64]) -> Result<DMatrix<f64>> {
        check::len("alloc.alpha", alpha.len(), self.n())?;
        let n = self.n();
        let mut b = DMatrix::zeros(2 * n, n);
        for (i, a) in alpha.iter().enumerate() {
            let (s, c) = a.sin_cos();
            b[(2 * i, i)] = c;
            b[(2 * i + 1, i)] = s;
        }
        Ok(b)
    }

    /// T(alpha) (3 x n) of eq (5.1), `tau = T(alpha) f`.
    pub fn t_matrix(&self, alpha: &[f64]) -> Result<DMatrix<f64>> {
        check::len("alloc.alpha", alpha.len(), self.n())?;
        let mut t = DMatrix::zeros(3, self.n());
        self.t_matrix_into(alpha, &mut t);
        Ok(t)
    }

    /// Writes T(alpha) into a preallocated 3 x n matrix (no allocation; sizes are the caller's).
    pub(crate) fn t_matrix_into(&self, alpha: &[f64], t: &mut DMatrix<f64>) {
        for (i, a) in alpha.iter().enumerate() {
            let (s, c) = a.sin_cos();
            t[(0, i)] = c;
            t[(1, i)] = s;
            t[(2, i)] = self.lx[i] * s - self.ly[i] * c;
        }
    }

    /// Generalised force `T(alpha) f` (N, N, N m) without allocating.
    pub fn tau_of(&self, alpha: &[f64], f: &[f64]) -> Vector3<f64> {
        let mut tau = Vector3::zeros();
        for i in 0..self.n().min(alpha.len()).min(f.len()) {
            let (s, c) = alpha[i].sin_cos();
            tau[0] += c * f[i];
            tau[1] += s * f[i];
            tau[2] += (self.lx[i] * s - self.ly[i] * c) * f[i];
        }
        tau
    }

    /// Jacobian `d(T(alpha) f)/d alpha` (3 x n) of eq (4.73): column i is
    /// `f_i [-sin a_i; cos a_i; l_x,i cos a_i + l_y,i sin a_i]`.
    pub(crate) fn dtf_dalpha_into(&self, alpha: &[f64], f: &[f64], j: &mut DMatrix<f64>) {
        for i in 0..self.n() {
            let (s, c) = alpha[i].sin_cos();
            j[(0, i)] = -s * f[i];
            j[(1, i)] = c * f[i];
            j[(2, i)] = (self.lx[i] * c + self.ly[i] * s) * f[i];
        }
    }

    /// Minimum-norm right inverse `A^+ = A^T (A A^T)^-1` (2n x 3) of eq (4.71).
    ///
    /// `A A^T` is singular only if all thrusters sit at one point (no yaw authority from the extended
    /// thrusts): then [`MarineError::Config`].
    pub fn a_pinv(&self) -> Result<DMatrix<f64>> {
        let a = self.a_matrix();
        let aat = &a * a.transpose();
        let aat3 = Matrix3::from_fn(|i, j| aat[(i, j)]);
        let inv = aat3.try_inverse().filter(|m| m.iter().all(|x| x.is_finite())).ok_or_else(|| {
            MarineError::config(
                "alloc.geometry",
                format!("det(A A^T) = {:e}", aat3.determinant()),
                "thrusters not all at one point",
            )
        })?;
        let inv_d = DMatrix::from_fn(3, 3, |i, j| inv[(i, j)]);
        Ok(a.transpose() * inv_d)
    }
}

/// Damped-least-squares solution `f = T^T (T T^T + lambda^2 I)^-1 tau` (eq 4.76), 3 x n `T`.
///
/// Continuous in `T` for `lambda > 0`, also through singular configurations (rank T < 3);
/// `lambda = 0` gives the minimum-norm pseudo-inverse and fails with [`MarineError::Numerical`]
/// (with the pivot) when `T T^T` is singular. `out` must have n entries. No allocation.
#[allow(non_snake_case)]
pub fn dls_pinv_apply(T: &DMatrix<f64>, tau: &Vector3<f64>, lambda: f64, out: &mut [f64]) -> Result<()> {
    if T.nrows() != 3 || T.ncols() != out.len() {
        return Err(MarineError::config(
            "alloc.dls.T",
            format!("{}x{}", T.nrows(), T.ncols()),
            format!("3x{}", out.len()),
        ));
    }
    check::non_negative("alloc.dls.lambda", lambda)?;
    let mut g = Matrix3::<f64>::zeros();
    for i in 0..3 {
        for j in i..3 {
            let mut acc = 0.0;
            for k in 0..T.ncols() {
                acc += T[(i, k)] * T[(j, k)];
            }
            g[(i, j)] = acc;
            g[(j, i)] = acc;
        }
    }
    let l2 = lambda * lambda;
    for i in 0..3 {
        g[(i, i)] += l2;
    }
    let scale = g.diagonal().max().max(1.0);
    let chol = g.cholesky().ok_or_else(|| {
        MarineError::numerical(
            "alloc.dls",
            format!("T T^T + lambda^2 I is not positive definite (lambda = {lambda}, det = {:e})", g.determinant()),
        )
    })?;
    let pivot = chol.l_dirty().diagonal().min();
    if pivot * pivot < 1e-13 * scale {
        return Err(MarineError::numerical(
            "alloc.dls",
            format!(
                "T T^T + lambda^2 I is singular: Cholesky pivot^2 {:e} vs scale {scale:e} (lambda = {lambda})",
                pivot * pivot
            ),
        ));
    }
    let y = chol.solve(tau);
    for (k, o) in out.iter_mut().enumerate() {
        *o = T[(0, k)] * y[0] + T[(1, k)] * y[1] + T[(2, k)] * y[2];
    }
    Ok(())
}

/// Saturation by uniform scaling: if some `|f_i| > f_max_i`, every thrust is multiplied by
/// `c = min_i f_max_i / |f_i|` (so the achieved `T(alpha) c f` keeps the direction of the
/// demanded generalised force, scaled by `c`). Sets `flags[i]` for the thrusters at their limit
/// (`|f_i| >= f_max_i` before scaling) and returns `c` (1 when nothing saturates).
pub fn saturate_uniform(f: &mut [f64], f_max: &[f64], flags: &mut [bool]) -> f64 {
    let mut c = 1.0_f64;
    for i in 0..f.len() {
        let over = f[i].abs() > f_max[i];
        flags[i] = over;
        if over {
            c = c.min(f_max[i] / f[i].abs());
        }
    }
    if c < 1.0 {
        for x in f.iter_mut() {
            *x *= c;
        }
    }
    c
}

/// Result of one allocation step (preallocated, overwritten at each step).
#[derive(Debug, Clone, PartialEq)]
pub struct AllocOutput {
    /// Azimuth angles alpha (rad), one per thruster.
    pub alpha: DVector<f64>,
    /// Thrusts f (N), one per thruster.
    pub f: DVector<f64>,
    /// Achieved generalised force `T(alpha) f` (N, N, N m).
    pub tau_achieved: Vector3<f64>,
    /// Unmet demand `tau_demand - tau_achieved` (N, N, N m).
    pub slack: Vector3<f64>,
    /// Thrusters at their thrust limit.
    pub saturated: Vec<bool>,
    /// Uniform scale factor applied by [`saturate_uniform`] (1 = none; QP: always 1).
    pub scale: f64,
}

/// Histories of a batch allocation (`run` of the azimuth allocators), row-major: `alpha`, `f`
/// and `saturated` are `steps x n`, `tau_achieved` and `slack` are `steps x 3`.
#[derive(Debug, Clone, PartialEq)]
pub struct AllocHistory {
    /// Number of demands.
    pub steps: usize,
    /// Number of thrusters.
    pub n: usize,
    /// Azimuth angles (rad).
    pub alpha: Vec<f64>,
    /// Thrusts (N).
    pub f: Vec<f64>,
    /// Achieved generalised forces (N, N, N m).
    pub tau_achieved: Vec<f64>,
    /// Unmet demands (N, N, N m).
    pub slack: Vec<f64>,
    /// Thrusters at their limit.
    pub saturated: Vec<bool>,
}

impl AllocHistory {
    /// Steps `alloc` through `taus` with `step`, one output row per demand; stops at the first error.
    fn record<A>(
        alloc: &mut A,
        n: usize,
        taus: &[Vector3<f64>],
        step: for<'a> fn(&'a mut A, &Vector3<f64>) -> Result<&'a AllocOutput>,
    ) -> Result<Self> {
        let k = taus.len();
        let mut h = Self {
            steps: k,
            n,
            alpha: Vec::with_capacity(k * n),
            f: Vec::with_capacity(k * n),
            tau_achieved: Vec::with_capacity(k * 3),
            slack: Vec::with_capacity(k * 3),
            saturated: Vec::with_capacity(k * n),
        };
        // a step is microseconds (a QP): a check every 64 demands
        let mut check = crate::parallel::InterruptCheck::per_work(crate::parallel::INTERRUPT_CHECK_WORK / 64);
        for t in taus {
            check.tick("allocation run")?;
            let o = step(alloc, t)?;
            h.alpha.extend_from_slice(o.alpha.as_slice());
            h.f.extend_from_slice(o.f.as_slice());
            h.tau_achieved.extend_from_slice(o.tau_achieved.as_slice());
            h.slack.extend_from_slice(o.slack.as_slice());
            h.saturated.extend_from_slice(&o.saturated);
        }
        Ok(h)
    }
}

impl AllocOutput {
    fn zeros(n: usize) -> Self {
        Self {
            alpha: DVector::zeros(n),
            f: DVector::zeros(n),
            tau_achieved: Vector3::zeros(),
            slack: Vector3::zeros(),
            saturated: vec![false; n],
            scale: 1.0,
        }
    }
}

fn check_limits(field: &str, f_max: &[f64], n: usize) -> Result<()> {
    check::len(field, f_max.len(), n)?;
    for (i, &x) in f_max.iter().enumerate() {
        check::positive(&format!("{field}[{i}]"), x)?;
    }
    Ok(())
}

/// First-order low-pass demand filter `T_i tau_bar_dot + tau_bar = tau_c` (eq 4.70, §8 #27),
/// discretised exactly under ZOH: `tau_bar(k) = a tau_bar(k-1) + (1 - a) tau_c(k)`, `a = exp(-h/T_i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LowPass3 {
    a: Vector3<f64>,
    state: Vector3<f64>,
}

impl LowPass3 {
    /// Time constants `t_const` (s, > 0; T_i = 10 s in Ch. 5) and sample time `h` (s).
    pub fn new(t_const: &Vector3<f64>, h: f64) -> Result<Self> {
        check::positive("alloc.h", h)?;
        for i in 0..3 {
            check::positive(&format!("alloc.lp_time_constant[{i}]"), t_const[i])?;
        }
        Ok(Self { a: t_const.map(|t| (-h / t).exp()), state: Vector3::zeros() })
    }

    /// Filters one sample of the demand (N, N, N m) and returns the filtered demand.
    pub fn step(&mut self, tau_c: &Vector3<f64>) -> Vector3<f64> {
        for i in 0..3 {
            self.state[i] = self.a[i] * self.state[i] + (1.0 - self.a[i]) * tau_c[i];
        }
        self.state
    }

    /// Sets the filter state (e.g. to the first demand, to start without a transient).
    pub fn reset(&mut self, state: &Vector3<f64>) {
        self.state = *state;
    }

    /// Current filtered demand.
    pub fn state(&self) -> Vector3<f64> {
        self.state
    }
}

/// Band-pass demand filter of eq (4.74), `delta_tau_i(s) = K_i s / (s^2 + 2 zeta_i w_n,i s + w_n,i^2) tau_c,i(s)`
/// (usual factor 2 restored, §8 #28), ZOH-discretised exactly (Van Loan) per DOF.
///
/// Realisation: `z1_dot = z2`, `z2_dot = -w_n^2 z1 - 2 zeta w_n z2 + tau_c`, `delta_tau = K z2`.
/// The output is taken after the state update, `delta_tau(k) = K z2(k+1)`, so the demand of step k
/// acts without an extra sample of delay.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPass3 {
    ad: [Matrix2<f64>; 3],
    bd: [Vector2<f64>; 3],
    k: Vector3<f64>,
    z: [Vector2<f64>; 3],
}

impl BandPass3 {
    /// `w_n` (rad/s, > 0), `zeta` (> 0), gains `k` (finite; `None` selects `K_i = 2 zeta_i w_n,i`,
    /// unit gain at the centre frequency), sample time `h` (s).
    pub fn new(w_n: &Vector3<f64>, zeta: &Vector3<f64>, k: Option<&Vector3<f64>>, h: f64) -> Result<Self> {
        check::positive("alloc.h", h)?;
        let mut ad = [Matrix2::zeros(); 3];
        let mut bd = [Vector2::zeros(); 3];
        let mut kk = Vector3::zeros();
        for i in 0..3 {
            let w = check::positive(&format!("alloc.hp_omega_n[{i}]"), w_n[i])?;
            let z = check::positive(&format!("alloc.hp_zeta[{i}]"), zeta[i])?;
            let ac = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * z * w]);
            let bc = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
            let (a_d, b_d) = crate::math::zoh(&ac, &bc, h)?;
            ad[i] = Matrix2::new(a_d[(0, 0)], a_d[(0, 1)], a_d[(1, 0)], a_d[(1, 1)]);
            bd[i] = Vector2::new(b_d[(0, 0)], b_d[(1, 0)]);
            kk[i] = match k {
                Some(k) => check::finite(&format!("alloc.hp_gain[{i}]"), k[i])?,
                None => 2.0 * z * w,
            };
        }
        Ok(Self { ad, bd, k: kk, z: [Vector2::zeros(); 3] })
    }

    /// Filters one sample and returns `delta_tau` (same units as the input).
    pub fn step(&mut self, tau_c: &Vector3<f64>) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for i in 0..3 {
            self.z[i] = self.ad[i] * self.z[i] + self.bd[i] * tau_c[i];
            out[i] = self.k[i] * self.z[i][1];
        }
        out
    }

    /// Gains K_i in use.
    pub fn gains(&self) -> Vector3<f64> {
        self.k
    }

    /// Zeroes the filter states.
    pub fn reset(&mut self) {
        self.z = [Vector2::zeros(); 3];
    }
}

/// Static allocation (eqs 4.69-4.71) with the low-pass demand filter (eq 4.70) and uniform saturation.
///
/// Per step: `tau_bar = LP(tau_c)`, `t = A^+ tau_bar` (minimum norm), `alpha_i = atan2(t_y,i, t_x,i)`,
/// `f_i = |t_i|` (= `B(alpha)^T t`, B has orthonormal columns), then [`saturate_uniform`]. A
/// thruster with `|t_i| = 0` keeps its previous angle. The demand for `slack` is the filtered `tau_bar`.
#[derive(Debug, Clone)]
pub struct StaticAllocator {
    geom: AzimuthGeometry,
    a_pinv: DMatrix<f64>,
    f_max: Vec<f64>,
    lp: Option<LowPass3>,
    t: DVector<f64>,
    out: AllocOutput,
}

impl StaticAllocator {
    /// `f_max` (N, > 0, one per thruster); `lp_time_constant` (s) and `h` (s) enable the eq (4.70)
    /// filter (`None`: allocate the raw demand).
    pub fn new(geom: AzimuthGeometry, f_max: &[f64], lp_time_constant: Option<&Vector3<f64>>, h: f64) -> Result<Self> {
        let n = geom.n();
        check_limits("alloc.f_max", f_max, n)?;
        let lp = match lp_time_constant {
            Some(tc) => Some(LowPass3::new(tc, h)?),
            None => None,
        };
        Ok(Self {
            a_pinv: geom.a_pinv()?,
            geom,
            f_max: f_max.to_vec(),
            lp,
            t: DVector::zeros(2 * n),
            out: AllocOutput::zeros(n),
        })
    }

    /// Geometry in use.
    pub fn geometry(&self) -> &AzimuthGeometry {
        &self.geom
    }

    /// The low-pass filter, if enabled.
    pub fn low_pass_mut(&mut self) -> Option<&mut LowPass3> {
        self.lp.as_mut()
    }

    /// [`StaticAllocator::step`] through the demands `taus`: the histories.
    pub fn run(&mut self, taus: &[Vector3<f64>]) -> Result<AllocHistory> {
        let n = self.geom.n();
        AllocHistory::record(self, n, taus, Self::step)
    }

    /// One allocation step for the demand `tau_c` (N, N, N m).
    pub fn step(&mut self, tau_c: &Vector3<f64>) -> Result<&AllocOutput> {
        check::all_finite("alloc.tau", tau_c.as_slice())?;
        let tau_bar = match self.lp.as_mut() {
            Some(lp) => lp.step(tau_c),
            None => *tau_c,
        };
        self.allocate_unfiltered(&tau_bar);
        Ok(&self.out)
    }

    /// Unsaturated extended-thrust solution for `tau` into `(alpha, f)` (no filter, no limits).
    pub(crate) fn extended(&mut self, tau: &Vector3<f64>) {
        self.t.gemv(1.0, &self.a_pinv, tau, 0.0);
        for i in 0..self.geom.n() {
            let (tx, ty) = (self.t[2 * i], self.t[2 * i + 1]);
            let mag = tx.hypot(ty);
            if mag > 0.0 {
                self.out.alpha[i] = ty.atan2(tx);
            }
            self.out.f[i] = mag;
        }
    }

    fn allocate_unfiltered(&mut self, tau: &Vector3<f64>) {
        self.extended(tau);
        self.out.scale = saturate_uniform(self.out.f.as_mut_slice(), &self.f_max, &mut self.out.saturated);
        self.out.tau_achieved = self.geom.tau_of(self.out.alpha.as_slice(), self.out.f.as_slice());
        self.out.slack = tau - self.out.tau_achieved;
    }

    /// Last output.
    pub fn output(&self) -> &AllocOutput {
        &self.out
    }
}

/// Dynamic allocation: static LP part plus the HP part through the Jacobian, superposed by DLS
/// (eqs 4.72-4.76).
///
/// Per step: `tau_bar = LP(tau_c)`; `(alpha_bar, f_bar)` from [`StaticAllocator`] on `tau_bar`
/// (unsaturated); `delta_tau = HP(tau_c)` (eq 4.74); `J = [d(T f)/d alpha, T]` at
/// `(alpha_bar, f_bar)` (eqs 4.72-4.73); `[delta_alpha; delta_f] = J^T (J J^T + lambda_J^2 I)^-1 delta_tau`;
/// `alpha_c = ssa(alpha_bar + delta_alpha)` (eq 4.75); `f_c = T_DLS^+(alpha_c) tau_c` (eq 4.76);
/// then [`saturate_uniform`]. `slack` is relative to the raw demand `tau_c`.
#[derive(Debug, Clone)]
pub struct DynamicAllocator {
    stat: StaticAllocator,
    hp: BandPass3,
    lambda: f64,
    lambda_j: f64,
    f_max: Vec<f64>,
    jac: DMatrix<f64>,
    jac_a: DMatrix<f64>,
    t_mat: DMatrix<f64>,
    dx: Vec<f64>,
    out: AllocOutput,
    f_min: Option<Vec<f64>>,
    fixed: Vec<bool>,
    t_red: DMatrix<f64>,
}

/// Settings of [`DynamicAllocator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicConfig {
    /// Time constants of the LP demand filter (s), eq (4.70); Ch. 5: 10 s.
    pub lp_time_constant: Vector3<f64>,
    /// Band-pass natural frequencies (rad/s), eq (4.74); Ch. 5: 0.63.
    pub hp_omega_n: Vector3<f64>,
    /// Band-pass damping ratios; Ch. 5: 1.
    pub hp_zeta: Vector3<f64>,
    /// Band-pass gains K_i (`None`: `2 zeta_i w_n,i`, unit gain at w_n; not given in the thesis).
    pub hp_gain: Option<Vector3<f64>>,
    /// DLS damping of eq (4.76) (not given in the thesis).
    pub dls_lambda: f64,
    /// DLS damping of the Jacobian inverse (needed when f_bar = 0 makes d(Tf)/d alpha vanish).
    pub jacobian_lambda: f64,
}

impl DynamicConfig {
    /// The thesis Ch. 5 settings: LP time constants 10 s, band-pass w_n = 0.63 rad/s and
    /// zeta = 1 per DOF, gains `2 zeta w_n`, DLS dampings 0.1.
    pub fn chapter5() -> Self {
        Self {
            lp_time_constant: Vector3::repeat(10.0),
            hp_omega_n: Vector3::repeat(0.63),
            hp_zeta: Vector3::repeat(1.0),
            hp_gain: None,
            dls_lambda: 0.1,
            jacobian_lambda: 0.1,
        }
    }
}

impl DynamicAllocator {
    /// Builds the allocator sampled at `h` (s); `f_max` (N) one per thruster.
    pub fn new(geom: AzimuthGeometry, f_max: &[f64], cfg: &DynamicConfig, h: f64) -> Result<Self> {
        let n = geom.n();
        check::non_negative("alloc.dls_lambda", cfg.dls_lambda)?;
        check::positive("alloc.jacobian_lambda", cfg.jacobian_lambda)?;
        let stat = StaticAllocator::new(geom, f_max, Some(&cfg.lp_time_constant), h)?;
        let hp = BandPass3::new(&cfg.hp_omega_n, &cfg.hp_zeta, cfg.hp_gain.as_ref(), h)?;
        Ok(Self {
            stat,
            hp,
            lambda: cfg.dls_lambda,
            lambda_j: cfg.jacobian_lambda,
            f_max: f_max.to_vec(),
            jac: DMatrix::zeros(3, 2 * n),
            jac_a: DMatrix::zeros(3, n),
            t_mat: DMatrix::zeros(3, n),
            dx: vec![0.0; 2 * n],
            out: AllocOutput::zeros(n),
            f_min: None,
            fixed: vec![false; n],
            t_red: DMatrix::zeros(3, n),
        })
    }

    /// Enforces lower thrust limits `f_min` (N, one per thruster, each `< f_max`) in eq (4.76):
    /// an active set on the DLS solution. While some `f_i < f_min,i`, those thrusters are fixed at
    /// `f_min,i` and the DLS is re-solved on the remaining columns for `tau_c - sum_fixed T_i f_min,i`
    /// (at most n passes). Default (never called): no lower limit, as eq (4.76) is written.
    /// Needed for non-reversible azimuths (e.g. the CS3 thrusters, `f_min = 0`), whose negative
    /// DLS thrusts the thrusters would clip to zero, turning the delivered force.
    pub fn set_thrust_min(&mut self, f_min: &[f64]) -> Result<()> {
        check::len("alloc.f_min", f_min.len(), self.f_max.len())?;
        for (i, (&lo, &hi)) in f_min.iter().zip(&self.f_max).enumerate() {
            check::finite(&format!("alloc.f_min[{i}]"), lo)?;
            if lo >= hi {
                return Err(MarineError::config(format!("alloc.f_min[{i}]"), lo, format!("< f_max = {hi}")));
            }
        }
        self.f_min = Some(f_min.to_vec());
        Ok(())
    }

    /// Band-pass gains K_i in use.
    pub fn hp_gains(&self) -> Vector3<f64> {
        self.hp.gains()
    }

    /// [`DynamicAllocator::step`] through the demands `taus`: the histories.
    pub fn run(&mut self, taus: &[Vector3<f64>]) -> Result<AllocHistory> {
        let n = self.stat.geom.n();
        AllocHistory::record(self, n, taus, Self::step)
    }

    /// One allocation step for the demand `tau_c` (N, N, N m).
    pub fn step(&mut self, tau_c: &Vector3<f64>) -> Result<&AllocOutput> {
        check::all_finite("alloc.tau", tau_c.as_slice())?;
        let n = self.stat.geom.n();
        let tau_bar = match self.stat.lp.as_mut() {
            Some(lp) => lp.step(tau_c),
            None => *tau_c,
        };
        self.stat.extended(&tau_bar);
        let delta_tau = self.hp.step(tau_c);
        {
            let (alpha_bar, f_bar) = (self.stat.out.alpha.as_slice(), self.stat.out.f.as_slice());
            self.stat.geom.dtf_dalpha_into(alpha_bar, f_bar, &mut self.jac_a);
            self.stat.geom.t_matrix_into(alpha_bar, &mut self.t_mat);
        }
        self.jac.view_mut((0, 0), (3, n)).copy_from(&self.jac_a);
        self.jac.view_mut((0, n), (3, n)).copy_from(&self.t_mat);
        dls_pinv_apply(&self.jac, &delta_tau, self.lambda_j, &mut self.dx)?;
        for i in 0..n {
            self.out.alpha[i] = ssa(self.stat.out.alpha[i] + self.dx[i]);
        }
        self.stat.geom.t_matrix_into(self.out.alpha.as_slice(), &mut self.t_mat);
        dls_pinv_apply(&self.t_mat, tau_c, self.lambda, self.out.f.as_mut_slice())?;
        if let Some(f_min) = &self.f_min {
            self.fixed.iter_mut().for_each(|x| *x = false);
            for _ in 0..n {
                let mut changed = false;
                for i in 0..n {
                    if !self.fixed[i] && self.out.f[i] < f_min[i] {
                        self.fixed[i] = true;
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
                let mut rhs = *tau_c;
                self.t_red.copy_from(&self.t_mat);
                for i in 0..n {
                    if self.fixed[i] {
                        rhs -= self.t_mat.column(i) * f_min[i];
                        self.t_red.column_mut(i).fill(0.0);
                    }
                }
                dls_pinv_apply(&self.t_red, &rhs, self.lambda, self.out.f.as_mut_slice())?;
                for i in 0..n {
                    if self.fixed[i] {
                        self.out.f[i] = f_min[i];
                    }
                }
            }
        }
        self.out.scale = saturate_uniform(self.out.f.as_mut_slice(), &self.f_max, &mut self.out.saturated);
        self.out.tau_achieved = self.stat.geom.tau_of(self.out.alpha.as_slice(), self.out.f.as_slice());
        self.out.slack = tau_c - self.out.tau_achieved;
        Ok(&self.out)
    }

    /// The static (LP) part of the last step: `(alpha_bar, f_bar)` before superposition.
    pub fn static_part(&self) -> &AllocOutput {
        &self.stat.out
    }

    /// Last output.
    pub fn output(&self) -> &AllocOutput {
        &self.out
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

    #[test]
    fn t_equals_a_times_b() {
        let g = cs3();
        let alpha = [0.3, -1.2, 2.5];
        let t = g.t_matrix(&alpha).unwrap();
        let ab = g.a_matrix() * g.b_matrix(&alpha).unwrap();
        assert_relative_eq!(t, ab, epsilon = 1e-15);
    }

    #[test]
    fn static_reference_values() {
        let mut s = StaticAllocator::new(cs3(), &[21.9, 21.9, 10.0], None, 0.1).unwrap();
        let out = s.step(&Vector3::new(5.0, 2.0, 1.0)).unwrap();
        let deg: Vec<f64> = out.alpha.iter().map(|a| a.to_degrees()).collect();
        assert_relative_eq!(deg[0], 3.360, epsilon = 5e-4);
        assert_relative_eq!(deg[1], 3.926, epsilon = 5e-4);
        assert_relative_eq!(deg[2], 47.028, epsilon = 5e-4);
        assert_relative_eq!(out.f[0], 1.7997, epsilon = 5e-5);
        assert_relative_eq!(out.f[1], 1.5403, epsilon = 5e-5);
        assert_relative_eq!(out.f[2], 2.4451, epsilon = 5e-5);
        assert_relative_eq!(out.tau_achieved, Vector3::new(5.0, 2.0, 1.0), epsilon = 1e-12);
    }

    #[test]
    fn dls_reference_values() {
        let g = cs3();
        let t = g.t_matrix(&[0.0, 0.0, std::f64::consts::FRAC_PI_2]).unwrap();
        let tau = Vector3::new(5.0, 2.0, 1.0);
        let mut f = [0.0; 3];
        for (lam, want) in
            [(0.0, [1.2636, 3.7364, 2.0]), (0.1, [1.7407, 3.2344, 1.9374]), (1.0, [1.6993, 1.6340, 1.0944])]
        {
            dls_pinv_apply(&t, &tau, lam, &mut f).unwrap();
            for i in 0..3 {
                assert_relative_eq!(f[i], want[i], epsilon = 5e-5);
            }
        }
    }

    #[test]
    fn dls_singular_lambda_zero_is_error() {
        let g = cs3();
        let t = g.t_matrix(&[0.0, 0.0, 0.0]).unwrap(); // all parallel: rank 2
        let mut f = [0.0; 3];
        assert!(dls_pinv_apply(&t, &Vector3::new(1.0, 1.0, 0.0), 0.0, &mut f).is_err());
        assert!(dls_pinv_apply(&t, &Vector3::new(1.0, 1.0, 0.0), 0.1, &mut f).is_ok());
    }

    #[test]
    fn run_is_the_steps_row_by_row() {
        // property: a batch run equals stepping a fresh allocator through the same demands
        let taus: Vec<Vector3<f64>> =
            (0..20).map(|k| Vector3::new(5.0 * (0.3 * f64::from(k)).sin(), 2.0, 0.5)).collect();
        let cfg = DynamicConfig::chapter5();
        let f_max = [21.9, 21.9, 10.0];
        let h = DynamicAllocator::new(cs3(), &f_max, &cfg, 0.1).unwrap().run(&taus).unwrap();
        let mut one = DynamicAllocator::new(cs3(), &f_max, &cfg, 0.1).unwrap();
        assert_eq!((h.steps, h.n), (20, 3));
        for (k, t) in taus.iter().enumerate() {
            let o = one.step(t).unwrap();
            assert_eq!(&h.alpha[3 * k..3 * k + 3], o.alpha.as_slice());
            assert_eq!(&h.f[3 * k..3 * k + 3], o.f.as_slice());
            assert_eq!(&h.slack[3 * k..3 * k + 3], o.slack.as_slice());
            assert_eq!(&h.saturated[3 * k..3 * k + 3], o.saturated.as_slice());
        }
        let bad = [Vector3::new(1.0, f64::NAN, 0.0)];
        assert!(StaticAllocator::new(cs3(), &f_max, None, 0.1).unwrap().run(&bad).is_err());
    }

    #[test]
    fn dynamic_lower_limit_active_set() {
        // demand opposite to the (LP) angles: the plain DLS thrusts go negative; with f_min = 0
        // every thrust is >= 0 and the free thrusters are the DLS solution on the reduced matrix
        let cfg = DynamicConfig::chapter5();
        let f_max = [21.9, 21.9, 10.0];
        let mut plain = DynamicAllocator::new(cs3(), &f_max, &cfg, 0.1).unwrap();
        let mut lim = DynamicAllocator::new(cs3(), &f_max, &cfg, 0.1).unwrap();
        lim.set_thrust_min(&[0.0; 3]).unwrap();
        let ahead = Vector3::new(5.0, 0.0, 0.0);
        for _ in 0..300 {
            plain.step(&ahead).unwrap();
            lim.step(&ahead).unwrap();
        }
        let back = Vector3::new(-2.0, 0.5, 0.1);
        let p = plain.step(&back).unwrap().clone();
        let o = lim.step(&back).unwrap().clone();
        assert!(p.f.iter().any(|&f| f < -0.1), "plain DLS should go negative: {:?}", p.f);
        assert!(o.f.iter().all(|&f| f >= 0.0), "{:?}", o.f);
        assert_relative_eq!(o.alpha, p.alpha, epsilon = 1e-15);
        // independent reduced solve: free columns of T(alpha), f = T_r^T (T_r T_r^T + l^2 I)^-1 tau
        let t = cs3().t_matrix(o.alpha.as_slice()).unwrap();
        let free: Vec<usize> = (0..3).filter(|&i| o.f[i] > 0.0).collect();
        let tr = DMatrix::from_fn(3, 3, |r, c| if free.contains(&c) { t[(r, c)] } else { 0.0 });
        let y = (&tr * tr.transpose() + DMatrix::identity(3, 3) * 0.01)
            .lu()
            .solve(&DVector::from_column_slice(back.as_slice()))
            .unwrap();
        let want = tr.transpose() * y;
        for &i in &free {
            assert_relative_eq!(o.f[i], want[i], epsilon = 1e-12);
        }
        assert!(lim.set_thrust_min(&[0.0, 30.0, 0.0]).is_err());
        assert!(lim.set_thrust_min(&[0.0; 2]).is_err());
    }

    #[test]
    fn band_pass_default_gain_is_unit_at_centre() {
        let w = 0.63;
        let bp = BandPass3::new(&Vector3::repeat(w), &Vector3::repeat(1.0), None, 0.1).unwrap();
        assert_relative_eq!(bp.gains()[0], 2.0 * w, epsilon = 1e-15);
    }
}
