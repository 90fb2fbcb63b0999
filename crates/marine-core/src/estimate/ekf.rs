//! Wave-filtering EKF of thesis Sec 4.3 on the DP model (4.9)-(4.11).
//!
//! State `x = [xi (6); eta_LF (3); b (3); d (n_d); nu_LF (3)]`, size `N = 15 + n_d`:
//!
//! ```text
//! xi_dot     = A_w xi + E_w w_w,          A_w = [0, I; -Omega^2, -2 Z Omega], E_w = [0; diag(K_w)]   (4.4)
//! eta_LF_dot = R(psi) nu                                                                             (4.2)
//! b_dot      = w_b,   d_dot = w_d                                                                    (4.3), (4.8)
//! M nu_dot   = -D nu + R(psi)^T b + T_bar (u + d) + w_nu                                             (4.9)
//! eta_m      = C_w xi + eta_LF + v,   C_w = [0, I3]                                                  (4.11)
//! ```
//!
//! d enters once, inside f(x) (§8 #12); `n_d` is 0 (no input-disturbance states) or `n_u` (one per
//! input column of `T_bar`). With `n_d = n_u` and a fixed heading, `R^T b` and `T_bar d` are not
//! separately observable (only their sum is); the filter then relies on the prior/process noise to
//! split them. `K_w = 2 zeta w0 sigma_w` per DOF.
//!
//! Prediction: the LF part of `x_dot = f(x) + B u` (u held over the sample) is integrated with one
//! RK4 step of size `h` (§8 #14); the WF part exactly by `exp(A_w h)`. Covariance:
//! `P(k+1|k) = A_D P A_D^T + Q_D` with `A_c = df/dx` (eq 4.12; includes `dR/dpsi nu` and
//! `M^-1 dR^T/dpsi b`) evaluated at the prediction `x(k+1|k)` by default ([`LinearisePoint`]),
//! `A_D = exp(A_c h)` and `Q_D = int_0^h exp(A_c s) E Q E^T exp(A_c^T s) ds` (eqs 4.14, 4.17 with
//! `E Q E^T`, §8 #13). A_c is block diagonal (WF, LF): the WF block is discretised once by Van Loan
//! ([`crate::math::van_loan_q`]); the LF block every step by [`super::discretise_series`] (the exact
//! series, no `A_c^-1`), falling back on Van Loan if `||A_LF h||_1 > 1`.
//!
//! Update: Joseph form `P = (I - K H) P (I - K H)^T + K R K^T`, symmetrised, then checked positive
//! definite by Cholesky ([`MarineError::Numerical`] with the pivot and the smallest eigenvalue).
//! Multi-rate (eq 4.19, §8 #15): the measurement rows flagged available are used; [`GainForm::Exact`]
//! uses only those rows of H and R (the optimal gain), [`GainForm::Delta`] the thesis' form
//! `K = P H^T (H P H^T + R)^-1 Delta`. No row available: prediction only (dead reckoning). Heading
//! innovation wrapped with `ssa`. Optional chi-square gating per sensor group (position N-E: 2 dof;
//! heading: 1 dof): a group whose normalised innovation squared exceeds the quantile is rejected.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector3};

use super::{chi2_quantile, discretise_series};
use crate::error::{MarineError, Result, check};
use crate::math::{rot_z, rot_z_dpsi, ssa, van_loan_q};

/// Where the Jacobian of eq (4.12) is evaluated for the covariance prediction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearisePoint {
    /// At the predicted state x(k+1|k) (eq 4.12 as written).
    Prior,
    /// At the filtered state x(k|k) (textbook EKF).
    Posterior,
}

/// Gain of the multi-rate update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainForm {
    /// Use only the available rows of H and R (optimal).
    Exact,
    /// Thesis eq (4.19): `K = P H^T (H P H^T + R)^-1 Delta_k` (suboptimal for partial sets).
    Delta,
}

impl LinearisePoint {
    /// By name: "prior" (None) or "posterior".
    pub fn parse(name: Option<&str>) -> Result<Self> {
        check::one_of(
            "linearise_at",
            name.unwrap_or("prior"),
            &[("prior", Self::Prior), ("posterior", Self::Posterior)],
        )
    }
}

impl GainForm {
    /// By name: "exact" (None) or "delta".
    pub fn parse(name: Option<&str>) -> Result<Self> {
        check::one_of("gain_form", name.unwrap_or("exact"), &[("exact", Self::Exact), ("delta", Self::Delta)])
    }
}

/// Configuration of [`Ekf`]. SI units; body frame for nu, NED for eta and b.
#[derive(Debug, Clone, PartialEq)]
pub struct EkfConfig {
    /// Mass matrix M incl. added mass (3x3, kg, kg m^2), invertible.
    pub m: Matrix3<f64>,
    /// Linear damping D (3x3).
    pub d: Matrix3<f64>,
    /// Input matrix T_bar (3 x n_u): `tau = T_bar u` (use I3 for u = tau).
    pub t_bar: DMatrix<f64>,
    /// Estimate the input disturbances d (n_d = n_u); false: n_d = 0.
    pub estimate_d: bool,
    /// Wave peak frequencies w0 (rad/s, > 0) per DOF (surge, sway, yaw).
    pub omega0: Vector3<f64>,
    /// Wave model relative damping (> 0) per DOF.
    pub zeta: Vector3<f64>,
    /// Wave intensities sigma_w (> 0) per DOF: K_w = 2 zeta w0 sigma_w.
    pub sigma_w: Vector3<f64>,
    /// Spectral densities of w_w (>= 0).
    pub q_w: Vector3<f64>,
    /// Spectral densities of w_b (>= 0), N^2 s^-1 (N m for yaw).
    pub q_b: Vector3<f64>,
    /// Spectral densities of w_d (>= 0), n_u entries if `estimate_d`, else empty.
    pub q_d: Vec<f64>,
    /// Spectral densities of w_nu (>= 0).
    pub q_nu: Vector3<f64>,
    /// Measurement noise variances (> 0): north m^2, east m^2, heading rad^2.
    pub r: Vector3<f64>,
    /// Sample time (s, > 0).
    pub h: f64,
    /// Multi-rate gain form.
    pub gain_form: GainForm,
    /// Gating probability in (0, 1), e.g. 0.9999; `None`: no gating.
    pub gate_probability: Option<f64>,
    /// Linearisation point of the covariance prediction.
    pub linearise_at: LinearisePoint,
}

/// Histories of [`Ekf::run`].
#[derive(Debug, Clone, PartialEq)]
pub struct EkfHistory {
    /// Number of steps.
    pub steps: usize,
    /// State dimension N.
    pub n: usize,
    /// State estimates, row-major `steps x N`.
    pub x: Vec<f64>,
    /// Covariances, row-major `steps x N x N` (when kept).
    pub p: Option<Vec<f64>>,
    /// Normalised innovation squared per step.
    pub nis: Vec<f64>,
    /// Gate rejections (position, heading) per step, row-major `steps x 2`.
    pub gated: Vec<bool>,
}

/// What the last update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateReport {
    /// Rows used (north, east, heading).
    pub used: [bool; 3],
    /// Groups rejected by the gate: (position, heading).
    pub gated: [bool; 2],
    /// Normalised innovation squared of the rows used (0 if none).
    pub nis: f64,
    /// Number of rows used.
    pub dof: usize,
    /// Innovation (m, m, rad; heading wrapped), zero for absent rows.
    pub innovation: Vector3<f64>,
}

/// Wave-filtering, multi-rate EKF (module docs give the model and the recursion).
#[derive(Debug, Clone)]
pub struct Ekf {
    cfg: EkfConfig,
    n: usize,
    nd: usize,
    nu_idx: usize,
    m_inv: Matrix3<f64>,
    m_inv_d: Matrix3<f64>,
    m_inv_t: DMatrix<f64>,
    a_wd: DMatrix<f64>,
    a_w6: SMatrix<f64, 6, 6>,
    q_w6: SMatrix<f64, 6, 6>,
    q_wd: DMatrix<f64>,
    qc_l: DMatrix<f64>,
    a_l: DMatrix<f64>,
    a_ld: DMatrix<f64>,
    q_ld: DMatrix<f64>,
    work: [DMatrix<f64>; 3],
    a_d: DMatrix<f64>,
    a_dt: DMatrix<f64>,
    x: DVector<f64>,
    p: DMatrix<f64>,
    tmp: DMatrix<f64>,
    chol: DMatrix<f64>,
    pht: DMatrix<f64>,
    k: DMatrix<f64>,
    gate: [f64; 3],
    last: UpdateReport,
    series_fallbacks: u64,
    nz: Vec<(usize, usize, f64)>,
    redisc_tol: f64,
    have_disc: bool,
    a_l_used: DMatrix<f64>,
    reused: u64,
}

/// max |x_i| over a slice (four lanes, so that it vectorises; NaN entries are skipped as by
/// `f64::max`).
#[inline]
fn amax(x: &[f64]) -> f64 {
    let mut m = [0.0_f64; 4];
    let chunks = x.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for k in 0..4 {
            let a = c[k].abs();
            if a > m[k] {
                m[k] = a;
            }
        }
    }
    let mut r = m[0].max(m[1]).max(m[2].max(m[3]));
    for v in rest {
        r = r.max(v.abs());
    }
    r
}

/// In-place Cholesky of the symmetric `w` (upper form `w = U^T U`, U written into the upper
/// triangle: contiguous column dot products in the column-major storage); `Err((j, pivot))` at the
/// first non-positive pivot (the same pivots as the lower form `L = U^T`).
fn chol_in_place(w: &mut DMatrix<f64>) -> std::result::Result<(), (usize, f64)> {
    let n = w.nrows();
    let a = w.as_mut_slice();
    for j in 0..n {
        // columns 0..=j are final after step j; later columns are updated against column j
        let (done, rest) = a.split_at_mut((j + 1) * n);
        let cj = &mut done[j * n..];
        let d = cj[j] - dot(&cj[..j], &cj[..j]);
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err((j, d));
        }
        let l = d.sqrt();
        cj[j] = l;
        let inv_l = 1.0 / l;
        let uj = &cj[..j];
        for ci in rest.chunks_exact_mut(n) {
            ci[j] = (ci[j] - dot(uj, &ci[..j])) * inv_l;
        }
    }
    Ok(())
}

/// Plain dot product of two equal-length slices (four accumulators, auto-vectorised).
#[inline]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, xr) = x.split_at(x.len() - x.len() % 4);
    let (yc, yr) = y.split_at(xc.len());
    for (a, b) in xc.chunks_exact(4).zip(yc.chunks_exact(4)) {
        for k in 0..4 {
            acc[k] += a[k] * b[k];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (a, b) in xr.iter().zip(yr) {
        s += a * b;
    }
    s
}

fn not_pd(context: &str, p: &DMatrix<f64>, j: usize, pivot: f64) -> MarineError {
    let eig = p.clone().symmetric_eigen().eigenvalues;
    let (imin, lmin) =
        eig.iter().enumerate().fold((0, f64::INFINITY), |acc, (i, &v)| if v < acc.1 { (i, v) } else { acc });
    MarineError::numerical(
        context,
        format!(
            "covariance not positive definite: Cholesky pivot {j} = {pivot:e}; smallest eigenvalue {lmin:e} (index {imin})"
        ),
    )
}

impl Ekf {
    /// Builds the filter from `cfg`, initial state `x0` (N) and covariance `p0` (N x N, symmetric
    /// positive definite; else [`MarineError::Numerical`]).
    pub fn new(cfg: EkfConfig, x0: &DVector<f64>, p0: &DMatrix<f64>) -> Result<Self> {
        check::positive("ekf.h", cfg.h)?;
        check::all_finite("ekf.m", cfg.m.as_slice())?;
        check::all_finite("ekf.d", cfg.d.as_slice())?;
        if cfg.t_bar.nrows() != 3 || cfg.t_bar.ncols() == 0 {
            return Err(MarineError::config(
                "ekf.t_bar",
                format!("{}x{}", cfg.t_bar.nrows(), cfg.t_bar.ncols()),
                "3 x n_u with n_u >= 1",
            ));
        }
        check::all_finite("ekf.t_bar", cfg.t_bar.as_slice())?;
        let m_inv = cfg.m.try_inverse().filter(|m| m.iter().all(|x| x.is_finite())).ok_or_else(|| {
            MarineError::config("ekf.m", format!("det = {:e}", cfg.m.determinant()), "an invertible mass matrix")
        })?;
        let nu_in = cfg.t_bar.ncols();
        let nd = if cfg.estimate_d { nu_in } else { 0 };
        check::len("ekf.q_d", cfg.q_d.len(), nd)?;
        for i in 0..3 {
            check::positive(&format!("ekf.omega0[{i}]"), cfg.omega0[i])?;
            check::positive(&format!("ekf.zeta[{i}]"), cfg.zeta[i])?;
            check::positive(&format!("ekf.sigma_w[{i}]"), cfg.sigma_w[i])?;
            check::non_negative(&format!("ekf.q_w[{i}]"), cfg.q_w[i])?;
            check::non_negative(&format!("ekf.q_b[{i}]"), cfg.q_b[i])?;
            check::non_negative(&format!("ekf.q_nu[{i}]"), cfg.q_nu[i])?;
            check::positive(&format!("ekf.r[{i}]"), cfg.r[i])?;
        }
        for (i, &q) in cfg.q_d.iter().enumerate() {
            check::non_negative(&format!("ekf.q_d[{i}]"), q)?;
        }
        let gate = match cfg.gate_probability {
            Some(p) => [chi2_quantile(p, 1)?, chi2_quantile(p, 2)?, chi2_quantile(p, 3)?],
            None => [f64::INFINITY; 3],
        };
        let n = 15 + nd;
        let nl = 9 + nd;
        if n > 64 {
            return Err(MarineError::config(
                "ekf.t_bar",
                format!("{nu_in} columns with estimate_d"),
                "at most 49 columns when estimating d (N <= 64)",
            ));
        }
        if x0.len() != n {
            return Err(MarineError::config(
                "ekf.x0",
                format!("length {}", x0.len()),
                format!("length {n} (15 + n_d)"),
            ));
        }
        check::all_finite("ekf.x0", x0.as_slice())?;
        if p0.shape() != (n, n) {
            return Err(MarineError::config("ekf.p0", format!("{:?}", p0.shape()), format!("({n}, {n})")));
        }
        check::all_finite("ekf.p0", p0.as_slice())?;
        let asym = (p0 - p0.transpose()).amax();
        if asym > 1e-12 * p0.amax().max(1e-300) {
            return Err(MarineError::config("ekf.p0", format!("asymmetry {asym:e}"), "a symmetric matrix"));
        }
        let mut chol = p0.clone();
        chol_in_place(&mut chol).map_err(|(j, piv)| not_pd("ekf.p0", p0, j, piv))?;

        // WF block (constant): exact Van Loan once
        let mut a_w = DMatrix::zeros(6, 6);
        let mut q_w = DMatrix::zeros(6, 6);
        for j in 0..3 {
            let w0 = cfg.omega0[j];
            a_w[(j, 3 + j)] = 1.0;
            a_w[(3 + j, j)] = -w0 * w0;
            a_w[(3 + j, 3 + j)] = -2.0 * cfg.zeta[j] * w0;
            let kw = 2.0 * cfg.zeta[j] * w0 * cfg.sigma_w[j];
            q_w[(3 + j, 3 + j)] = kw * kw * cfg.q_w[j];
        }
        let (a_wd, q_wd) = van_loan_q(&a_w, &q_w, cfg.h)?;

        // LF continuous noise E Q E^T: [eta (0); b (Q_b); d (Q_d); nu (M^-1 Q_nu M^-T)]
        let mut qc_l = DMatrix::zeros(nl, nl);
        for j in 0..3 {
            qc_l[(3 + j, 3 + j)] = cfg.q_b[j];
        }
        for (j, &q) in cfg.q_d.iter().enumerate() {
            qc_l[(6 + j, 6 + j)] = q;
        }
        let qnu = m_inv * Matrix3::from_diagonal(&cfg.q_nu) * m_inv.transpose();
        for i in 0..3 {
            for j in 0..3 {
                qc_l[(6 + nd + i, 6 + nd + j)] = qnu[(i, j)];
            }
        }
        let m_inv_t = DMatrix::from_fn(3, 3, |i, j| m_inv[(i, j)]) * &cfg.t_bar;
        let mut ekf = Self {
            m_inv_d: m_inv * cfg.d,
            m_inv,
            m_inv_t,
            n,
            nd,
            nu_idx: 12 + nd,
            a_w6: SMatrix::<f64, 6, 6>::from_fn(|i, j| a_wd[(i, j)]),
            q_w6: SMatrix::<f64, 6, 6>::from_fn(|i, j| q_wd[(i, j)]),
            a_wd,
            q_wd,
            qc_l,
            a_l: DMatrix::zeros(nl, nl),
            a_ld: DMatrix::zeros(nl, nl),
            q_ld: DMatrix::zeros(nl, nl),
            work: [DMatrix::zeros(nl, nl), DMatrix::zeros(nl, nl), DMatrix::zeros(nl, nl)],
            a_d: DMatrix::zeros(n, n),
            a_dt: DMatrix::zeros(n, n),
            x: x0.clone(),
            p: p0.clone(),
            tmp: DMatrix::zeros(n, n),
            chol,
            pht: DMatrix::zeros(n, 3),
            k: DMatrix::zeros(n, 3),
            gate,
            last: UpdateReport { used: [false; 3], gated: [false; 2], nis: 0.0, dof: 0, innovation: Vector3::zeros() },
            series_fallbacks: 0,
            nz: Vec::with_capacity(nl * nl),
            redisc_tol: 0.0,
            have_disc: false,
            a_l_used: DMatrix::zeros(nl, nl),
            reused: 0,
            cfg,
        };
        ekf.x[8] = ssa(ekf.x[8]);
        // constant blocks of A_D
        for i in 0..6 {
            for j in 0..6 {
                ekf.a_d[(i, j)] = ekf.a_wd[(i, j)];
            }
        }
        Ok(ekf)
    }

    /// State dimension N = 15 + n_d.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of input-disturbance states n_d.
    pub fn n_d(&self) -> usize {
        self.nd
    }

    /// Number of inputs n_u (columns of T_bar).
    pub fn n_u(&self) -> usize {
        self.cfg.t_bar.ncols()
    }

    /// LF continuous dynamics f_LF(x) + B u for the LF sub-state `[eta; b; d; nu]` (length 9 + n_d).
    fn f_lf(&self, xl: &[f64], u: &[f64], out: &mut [f64]) {
        let nd = self.nd;
        let psi = xl[2];
        let nu = Vector3::new(xl[6 + nd], xl[7 + nd], xl[8 + nd]);
        let b = Vector3::new(xl[3], xl[4], xl[5]);
        let r = rot_z(psi);
        let eta_dot = r * nu;
        let mut acc = self.m_inv * (r.transpose() * b) - self.m_inv_d * nu;
        for j in 0..self.m_inv_t.ncols() {
            let mut v = u[j];
            if nd > 0 {
                v += xl[6 + j];
            }
            for i in 0..3 {
                acc[i] += self.m_inv_t[(i, j)] * v;
            }
        }
        out[..3].copy_from_slice(eta_dot.as_slice());
        for o in &mut out[3..6 + nd] {
            *o = 0.0;
        }
        out[6 + nd..9 + nd].copy_from_slice(acc.as_slice());
    }

    /// Fills the LF Jacobian `a_l` at state `x` (eq 4.12).
    fn jacobian_lf(&mut self, xs: &[f64]) {
        let nd = self.nd;
        let psi = xs[8];
        let nu = Vector3::new(xs[12 + nd], xs[13 + nd], xs[14 + nd]);
        let b = Vector3::new(xs[9], xs[10], xs[11]);
        let r = rot_z(psi);
        let dr = rot_z_dpsi(psi);
        let dpsi_eta = dr * nu;
        let dpsi_nu = self.m_inv * (dr.transpose() * b);
        let db = self.m_inv * r.transpose();
        self.a_l.fill(0.0);
        let inu = 6 + nd;
        for i in 0..3 {
            self.a_l[(i, 2)] = dpsi_eta[i];
            self.a_l[(inu + i, 2)] = dpsi_nu[i];
            for j in 0..3 {
                self.a_l[(i, inu + j)] = r[(i, j)];
                self.a_l[(inu + i, 3 + j)] = db[(i, j)];
                self.a_l[(inu + i, inu + j)] = -self.m_inv_d[(i, j)];
            }
            for j in 0..nd {
                self.a_l[(inu + i, 6 + j)] = self.m_inv_t[(i, j)];
            }
        }
    }

    /// Time update with the input `u` (n_u entries, held over the sample): `x(k+1|k)`, `P(k+1|k)`.
    pub fn predict(&mut self, u: &[f64]) -> Result<()> {
        self.predict_impl(u, true)
    }

    /// [`Self::predict`]; `check_pd = false` leaves out the Cholesky check of `P(k+1|k)` (symmetrised
    /// all the same) for [`Self::step`], which checks the covariance after its update.
    fn predict_impl(&mut self, u: &[f64], check_pd: bool) -> Result<()> {
        check::len("ekf.u", u.len(), self.n_u())?;
        check::all_finite("ekf.u", u)?;
        let nl = 9 + self.nd;
        if self.cfg.linearise_at == LinearisePoint::Posterior {
            let xs: [f64; 64] = self.x_buf();
            self.jacobian_lf(&xs[..self.n]);
        }
        // WF: exact
        let mut xi = [0.0; 6];
        for i in 0..6 {
            xi[i] = (0..6).map(|j| self.a_wd[(i, j)] * self.x[j]).sum();
        }
        // LF: one RK4 step
        let mut xl = [0.0; 64];
        xl[..nl].copy_from_slice(&self.x.as_slice()[6..6 + nl]);
        let h = self.cfg.h;
        let (mut k1, mut k2, mut k3, mut k4, mut tmp) = ([0.0; 64], [0.0; 64], [0.0; 64], [0.0; 64], [0.0; 64]);
        self.f_lf(&xl[..nl], u, &mut k1[..nl]);
        for i in 0..nl {
            tmp[i] = xl[i] + 0.5 * h * k1[i];
        }
        self.f_lf(&tmp[..nl], u, &mut k2[..nl]);
        for i in 0..nl {
            tmp[i] = xl[i] + 0.5 * h * k2[i];
        }
        self.f_lf(&tmp[..nl], u, &mut k3[..nl]);
        for i in 0..nl {
            tmp[i] = xl[i] + h * k3[i];
        }
        self.f_lf(&tmp[..nl], u, &mut k4[..nl]);
        for i in 0..nl {
            xl[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.x.as_mut_slice()[..6].copy_from_slice(&xi);
        self.x.as_mut_slice()[6..6 + nl].copy_from_slice(&xl[..nl]);
        self.x[8] = ssa(self.x[8]);
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(MarineError::numerical("ekf.predict", "non-finite predicted state"));
        }
        if self.cfg.linearise_at == LinearisePoint::Prior {
            let xs: [f64; 64] = self.x_buf();
            self.jacobian_lf(&xs[..self.n]);
        }
        // opt-in reuse of the last (A_LF,d, Q_LF,d) while h max|A_LF - A_LF,used| <= tolerance
        let reuse = self.redisc_tol > 0.0
            && self.have_disc
            && self.a_l.iter().zip(self.a_l_used.iter()).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())) * h
                <= self.redisc_tol;
        if reuse {
            self.reused += 1;
            let fixed = match nl {
                9 => self.predict_cov_fixed::<9>(h, true),
                12 => self.predict_cov_fixed::<12>(h, true),
                15 => self.predict_cov_fixed::<15>(h, true),
                _ => false,
            };
            if !fixed {
                self.propagate_with_stored();
            }
        } else {
            // LF discretisation and P <- A_D P A_D^T + Q_D (A_D = blockdiag(A_WF, A_LF))
            let fixed = match nl {
                9 => self.predict_cov_fixed::<9>(h, false),
                12 => self.predict_cov_fixed::<12>(h, false),
                15 => self.predict_cov_fixed::<15>(h, false),
                _ => false,
            };
            if !fixed {
                self.predict_cov_dynamic(h)?;
            }
            if self.redisc_tol > 0.0 {
                self.a_l_used.copy_from(&self.a_l);
                self.have_disc = true;
            }
        }
        self.symmetrise();
        if check_pd { self.check_pd("ekf.predict") } else { Ok(()) }
    }

    /// `P <- A_D P A_D^T + Q_D` with the stored `A_D` (WF block constant, LF block of the last
    /// discretisation) and `Q_D` (dense products: the reused discretisation and the dense path).
    fn propagate_with_stored(&mut self) {
        let nl = 9 + self.nd;
        self.a_d.transpose_to(&mut self.a_dt);
        self.a_d.mul_to(&self.p, &mut self.tmp);
        self.tmp.mul_to(&self.a_dt, &mut self.p);
        for i in 0..6 {
            for j in 0..6 {
                self.p[(i, j)] += self.q_wd[(i, j)];
            }
        }
        for i in 0..nl {
            for j in 0..nl {
                self.p[(6 + i, 6 + j)] += self.q_ld[(i, j)];
            }
        }
    }

    /// Dense path of the covariance prediction (any n_d; Van Loan fallback when the series does not apply).
    fn predict_cov_dynamic(&mut self, h: f64) -> Result<()> {
        let nl = 9 + self.nd;
        if !discretise_series(&self.a_l, &self.qc_l, h, &mut self.a_ld, &mut self.q_ld, &mut self.work)? {
            let (ad, qd) = van_loan_q(&self.a_l, &self.qc_l, h)?;
            self.a_ld.copy_from(&ad);
            self.q_ld.copy_from(&qd);
            self.series_fallbacks += 1;
        }
        for i in 0..nl {
            for j in 0..nl {
                self.a_d[(6 + i, 6 + j)] = self.a_ld[(i, j)];
            }
        }
        self.propagate_with_stored();
        Ok(())
    }

    /// Fixed-size path (n_d = 0, 3, 6): the LF series of [`discretise_series`] and the block
    /// product `[A_w P_ww A_w^T, A_w P_wl A_l^T; ., A_l P_ll A_l^T] + Q_D` on stack matrices
    /// (same sums in the same order up to floating-point association). Returns `false` (nothing
    /// changed) when `||A_LF h||_1 > 1`, so that the dense path applies the Van Loan fallback.
    fn predict_cov_fixed<const L: usize>(&mut self, h: f64, reuse: bool) -> bool {
        let (ad, qd) = if reuse {
            (
                SMatrix::<f64, L, L>::from_fn(|i, j| self.a_ld[(i, j)]),
                SMatrix::<f64, L, L>::from_fn(|i, j| self.q_ld[(i, j)]),
            )
        } else {
            match self.series_fixed::<L>(h) {
                Some(x) => x,
                None => return false,
            }
        };
        self.propagate_fixed(&ad, &qd);
        true
    }

    /// The LF series of [`discretise_series`] on stack matrices; `None` if `||A_LF h||_1 > 1`.
    fn series_fixed<const L: usize>(&mut self, h: f64) -> Option<(SMatrix<f64, L, L>, SMatrix<f64, L, L>)> {
        let a = SMatrix::<f64, L, L>::from_fn(|i, j| self.a_l[(i, j)]);
        let norm1 = (0..L).map(|j| a.column(j).iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max) * h;
        if !(norm1.is_finite() && norm1 <= 1.0) {
            return None;
        }
        // A_LF is sparse (zero bias rows; R, M^-1 R^T, M^-1 D blocks and the psi column): right
        // products as column updates over its nonzeros a_kj (row k, column j).
        let nz = &mut self.nz;
        nz.clear();
        for j in 0..L {
            for k in 0..L {
                let v = a[(k, j)];
                if v != 0.0 {
                    nz.push((k, j, v));
                }
            }
        }
        let nz = &self.nz;
        // X A: column j gets a_kj X[:, k];  X A^T: column k gets a_kj X[:, j]
        let right_mul = |x: &SMatrix<f64, L, L>, c: f64, transposed: bool| {
            let mut out = SMatrix::<f64, L, L>::zeros();
            for &(k, j, v) in nz {
                let (to, from) = if transposed { (k, j) } else { (j, k) };
                out.column_mut(to).axpy(v * c, &x.column(from), 1.0);
            }
            out
        };
        let mut term = SMatrix::<f64, L, L>::identity();
        let mut ad = term;
        let mut y = SMatrix::<f64, L, L>::from_fn(|i, j| self.qc_l[(i, j)] * h);
        let mut qd = y;
        // running sums of max|term| and max|y| bound max|ad| and max|qd| from above
        let (mut bound_ad, mut bound_qd) = (1.0, amax(y.as_slice()));
        for k in 1..=30_u32 {
            term = right_mul(&term, h / f64::from(k), false);
            ad += term;
            // y symmetric: A y = (y A^T)^T, so L(y) = y A^T + (y A^T)^T
            let w = right_mul(&y, h / (f64::from(k) + 1.0), true);
            y = w + w.transpose();
            qd += y;
            // the stopping rule of `discretise_series`; the exact maxima of ad and qd are only
            // needed once the terms are below 1e-17 of their upper bounds (same decision)
            let (t_max, y_max) = (amax(term.as_slice()), amax(y.as_slice()));
            bound_ad += t_max;
            bound_qd += y_max;
            if t_max <= 1e-17 * bound_ad
                && y_max <= 1e-17 * bound_qd.max(f64::MIN_POSITIVE)
                && t_max <= 1e-17 * amax(ad.as_slice())
                && y_max <= 1e-17 * amax(qd.as_slice()).max(f64::MIN_POSITIVE)
            {
                break;
            }
        }
        Some((ad, qd))
    }

    /// `P <- blockdiag(A_w, ad) P blockdiag(A_w, ad)^T + blockdiag(Q_w, qd)` by blocks; stores
    /// `ad`, `qd` as the LF discretisation in use.
    fn propagate_fixed<const L: usize>(&mut self, ad: &SMatrix<f64, L, L>, qd: &SMatrix<f64, L, L>) {
        let aw = &self.a_w6;
        let pww: SMatrix<f64, 6, 6> = self.p.fixed_view::<6, 6>(0, 0).into_owned();
        let pwl: SMatrix<f64, 6, L> = self.p.fixed_view::<6, L>(0, 6).into_owned();
        let pll: SMatrix<f64, L, L> = self.p.fixed_view::<L, L>(6, 6).into_owned();
        let pww = aw * pww * aw.transpose() + self.q_w6;
        let pwl = aw * pwl * ad.transpose();
        let pll = ad * pll * ad.transpose() + qd;
        self.p.fixed_view_mut::<6, 6>(0, 0).copy_from(&pww);
        self.p.fixed_view_mut::<6, L>(0, 6).copy_from(&pwl);
        self.p.fixed_view_mut::<L, 6>(6, 0).copy_from(&pwl.transpose());
        self.p.fixed_view_mut::<L, L>(6, 6).copy_from(&pll);
        self.a_ld.copy_from(ad);
        self.q_ld.copy_from(qd);
        self.a_d.fixed_view_mut::<L, L>(6, 6).copy_from(ad);
    }

    fn x_buf(&self) -> [f64; 64] {
        let mut b = [0.0; 64];
        b[..self.n].copy_from_slice(self.x.as_slice());
        b
    }

    fn symmetrise(&mut self) {
        let n = self.n;
        let p = self.p.as_mut_slice();
        for j in 0..n {
            for i in j + 1..n {
                let v = 0.5 * (p[j * n + i] + p[i * n + j]);
                p[j * n + i] = v;
                p[i * n + j] = v;
            }
        }
    }

    /// Cholesky of the (symmetric) P: [`MarineError::Numerical`] with the pivot and the smallest
    /// eigenvalue if it is not positive definite.
    fn check_pd(&mut self, context: &str) -> Result<()> {
        self.chol.copy_from(&self.p);
        chol_in_place(&mut self.chol).map_err(|(j, piv)| not_pd(context, &self.p, j, piv))
    }

    /// Measurement update with `z = [north (m), east (m), heading (rad)]` and the availability
    /// flags `available` (Delta_k of eq 4.19). Entries of `z` flagged absent are ignored (may be NaN).
    pub fn update(&mut self, z: &[f64; 3], available: &[bool; 3]) -> Result<UpdateReport> {
        for i in 0..3 {
            if available[i] && !z[i].is_finite() {
                return Err(MarineError::config(
                    format!("ekf.z[{i}]"),
                    z[i],
                    "a finite measurement (flagged available)",
                ));
            }
        }
        let n = self.n;
        // innovation and H P H^T + R (full 3x3)
        let mut y = Vector3::zeros();
        for j in 0..3 {
            y[j] = z[j] - (self.x[3 + j] + self.x[6 + j]);
        }
        y[2] = ssa(y[2]);
        for j in 0..3 {
            for i in 0..n {
                self.pht[(i, j)] = self.p[(i, 3 + j)] + self.p[(i, 6 + j)];
            }
        }
        let mut s = Matrix3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                s[(i, j)] = self.pht[(3 + i, j)] + self.pht[(6 + i, j)];
            }
            s[(i, i)] += self.cfg.r[i];
        }
        let mut used = *available;
        let mut gated = [false; 2];
        // gating per sensor group on the marginal innovation covariance
        if self.cfg.gate_probability.is_some() {
            if used[0] || used[1] {
                let idx: &[usize] = match (used[0], used[1]) {
                    (true, true) => &[0, 1],
                    (true, false) => &[0],
                    _ => &[1],
                };
                if nis_subset(&s, &y, idx) > self.gate[idx.len() - 1] {
                    gated[0] = true;
                    used[0] = false;
                    used[1] = false;
                }
            }
            if used[2] && y[2] * y[2] / s[(2, 2)] > self.gate[0] {
                gated[1] = true;
                used[2] = false;
            }
        }
        let dof = used.iter().filter(|&&u| u).count();
        let mut yu = y;
        for j in 0..3 {
            if !used[j] {
                yu[j] = 0.0;
            }
        }
        self.last = UpdateReport { used, gated, nis: 0.0, dof, innovation: yu };
        if dof == 0 {
            return Ok(self.last);
        }
        // S_a^-1 padded with identity on the unused rows (exact) or full S^-1 (Delta form)
        let mut s_a = s;
        for j in 0..3 {
            if !used[j] {
                for k in 0..3 {
                    s_a[(j, k)] = 0.0;
                    s_a[(k, j)] = 0.0;
                }
                s_a[(j, j)] = 1.0;
            }
        }
        let s_a_inv = s_a.try_inverse().ok_or_else(|| {
            MarineError::numerical(
                "ekf.update",
                format!("singular innovation covariance, det = {:e}", s_a.determinant()),
            )
        })?;
        self.last.nis = yu.dot(&(s_a_inv * yu));
        let gain_core = match self.cfg.gain_form {
            GainForm::Exact => s_a_inv,
            GainForm::Delta => s.try_inverse().ok_or_else(|| {
                MarineError::numerical(
                    "ekf.update",
                    format!("singular innovation covariance, det = {:e}", s.determinant()),
                )
            })?,
        };
        // K = P H^T S^-1 Delta  (columns of unused rows zero)
        for i in 0..n {
            for j in 0..3 {
                self.k[(i, j)] = if used[j] { (0..3).map(|l| self.pht[(i, l)] * gain_core[(l, j)]).sum() } else { 0.0 };
            }
        }
        // x += K y
        for i in 0..n {
            self.x[i] += (0..3).map(|j| self.k[(i, j)] * yu[j]).sum::<f64>();
        }
        self.x[8] = ssa(self.x[8]);
        // Joseph: P - K (P H^T)^T - (P H^T) K^T + K S K^T   (S = H P H^T + R, full), on the lower
        // triangle (column-major, contiguous in i) and mirrored: the result is symmetric by construction
        let mut ks = [[0.0; 64]; 3];
        {
            let kc = self.k.as_slice();
            for (l, ksl) in ks.iter_mut().enumerate() {
                for (i, v) in ksl[..n].iter_mut().enumerate() {
                    *v = (0..3).map(|m| kc[m * n + i] * s[(m, l)]).sum();
                }
            }
        }
        let kc = self.k.as_slice();
        let (k0, k1, k2) = (&kc[..n], &kc[n..2 * n], &kc[2 * n..3 * n]);
        let hc = self.pht.as_slice();
        let (h0, h1, h2) = (&hc[..n], &hc[n..2 * n], &hc[2 * n..3 * n]);
        let (s0, s1, s2) = (&ks[0][..n], &ks[1][..n], &ks[2][..n]);
        let p = self.p.as_mut_slice();
        for j in 0..n {
            let (kj, hj) = ([k0[j], k1[j], k2[j]], [h0[j], h1[j], h2[j]]);
            for i in j..n {
                let v = p[j * n + i]
                    + (-k0[i] * hj[0] - h0[i] * kj[0] + s0[i] * kj[0])
                    + (-k1[i] * hj[1] - h1[i] * kj[1] + s1[i] * kj[1])
                    + (-k2[i] * hj[2] - h2[i] * kj[2] + s2[i] * kj[2]);
                p[j * n + i] = v;
                p[i * n + j] = v;
            }
        }
        self.check_pd("ekf.update")?;
        Ok(self.last)
    }

    /// One full step: `predict(u)` then `update(z, available)`. The covariance is checked positive
    /// definite once per step: after the update (Joseph form, eq 4.18), or after the prediction when
    /// no row is used. `P(k+1|k) = A_D P A_D^T + Q_D` is positive definite whenever `P(k|k)` is
    /// (`A_D = exp(A_c h)` is invertible, `Q_D >= 0`), so a loss of definiteness in either half
    /// is reported at the same step (with the context `ekf.update` if it comes from the prediction).
    pub fn step(&mut self, u: &[f64], z: &[f64; 3], available: &[bool; 3]) -> Result<UpdateReport> {
        self.predict_impl(u, false)?;
        let r = self.update(z, available)?;
        if r.dof == 0 {
            self.check_pd("ekf.predict")?;
        }
        Ok(r)
    }

    /// [`Ekf::step`] over a record: the rows of `u` (`steps x n_u`), `z` and `available` (one per
    /// step; entries of `z` whose row is unavailable may be NaN). `keep_p` keeps the covariance of
    /// every step. Stops at the first error.
    pub fn run(
        &mut self,
        u: &DMatrix<f64>,
        z: &[[f64; 3]],
        available: &[[bool; 3]],
        keep_p: bool,
    ) -> Result<EkfHistory> {
        let (steps, n) = (u.nrows(), self.n());
        if u.ncols() != self.n_u() {
            return Err(MarineError::config(
                "u",
                format!("{} columns", u.ncols()),
                format!("{} columns (n_u)", self.n_u()),
            ));
        }
        if z.len() != steps || available.len() != steps {
            let got = format!("{} / {} rows", z.len(), available.len());
            return Err(MarineError::config("z/available", got, format!("{steps} rows (one per row of u)")));
        }
        let mut h = EkfHistory {
            steps,
            n,
            x: Vec::with_capacity(steps * n),
            p: if keep_p { Some(Vec::with_capacity(steps * n * n)) } else { None },
            nis: Vec::with_capacity(steps),
            gated: Vec::with_capacity(steps * 2),
        };
        let mut uk = vec![0.0; u.ncols()];
        // a step is ~10 us (prediction, update, discretisation): a check every 16 steps
        let mut check = crate::parallel::InterruptCheck::per_work(crate::parallel::INTERRUPT_CHECK_WORK / 16);
        for k in 0..steps {
            check.tick("EKF run")?;
            for (j, x) in uk.iter_mut().enumerate() {
                *x = u[(k, j)];
            }
            let r = self.step(&uk, &z[k], &available[k])?;
            h.x.extend_from_slice(self.x.as_slice());
            if let Some(ps) = h.p.as_mut() {
                ps.extend((0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|ij| self.p[ij]));
            }
            h.nis.push(r.nis);
            h.gated.extend_from_slice(&r.gated);
        }
        Ok(h)
    }

    /// Reuse of the LF discretisation (eqs 4.14, 4.17): with `tol = 0` (the default) `A_D` and
    /// `Q_D` are recomputed at every prediction (exact). With `tol > 0` the last ones are reused
    /// while `h max_ij |A_LF(x) - A_LF,used|_ij <= tol` (the Jacobian of eq 4.12 at the current
    /// linearisation point against the one of the last discretisation; the first-order change of
    /// `A_D = exp(A h)` is `h dA`); reused steps are counted by [`Self::reused_discretisations`].
    /// Errors: `tol` negative or not finite.
    pub fn set_rediscretise_tolerance(&mut self, tol: f64) -> Result<()> {
        check::non_negative("ekf.rediscretise_tolerance", tol)?;
        self.redisc_tol = tol;
        self.have_disc = false;
        Ok(())
    }

    /// Predictions that reused the previous LF discretisation ([`Self::set_rediscretise_tolerance`]).
    pub fn reused_discretisations(&self) -> u64 {
        self.reused
    }

    /// State estimate x (N).
    pub fn x(&self) -> &DVector<f64> {
        &self.x
    }

    /// Covariance P (N x N).
    pub fn p(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// Gain of the last update (N x 3; zero columns for unused rows).
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// Last update report.
    pub fn last_update(&self) -> UpdateReport {
        self.last
    }

    /// Discrete transition A_D of the last prediction (N x N).
    pub fn a_d(&self) -> &DMatrix<f64> {
        &self.a_d
    }

    /// LF estimate eta_LF (m, m, rad).
    pub fn eta_lf(&self) -> Vector3<f64> {
        Vector3::new(self.x[6], self.x[7], self.x[8])
    }

    /// WF estimate eta_WF = C_w xi (m, m, rad).
    pub fn eta_wf(&self) -> Vector3<f64> {
        Vector3::new(self.x[3], self.x[4], self.x[5])
    }

    /// LF velocity estimate nu_LF (m/s, m/s, rad/s).
    pub fn nu_lf(&self) -> Vector3<f64> {
        Vector3::new(self.x[self.nu_idx], self.x[self.nu_idx + 1], self.x[self.nu_idx + 2])
    }

    /// Bias estimate b (NED, N, N, N m).
    pub fn bias(&self) -> Vector3<f64> {
        Vector3::new(self.x[9], self.x[10], self.x[11])
    }

    /// Input-disturbance estimate d (n_d).
    pub fn disturbance(&self) -> &[f64] {
        &self.x.as_slice()[12..12 + self.nd]
    }

    /// Replaces T_bar (e.g. new azimuth angles T(alpha)); same shape as configured. No allocation.
    pub fn set_t_bar(&mut self, t_bar: &DMatrix<f64>) -> Result<()> {
        if t_bar.shape() != self.cfg.t_bar.shape() {
            return Err(MarineError::config(
                "ekf.t_bar",
                format!("{:?}", t_bar.shape()),
                format!("{:?}", self.cfg.t_bar.shape()),
            ));
        }
        check::all_finite("ekf.t_bar", t_bar.as_slice())?;
        self.cfg.t_bar.copy_from(t_bar);
        for j in 0..t_bar.ncols() {
            for i in 0..3 {
                self.m_inv_t[(i, j)] = (0..3).map(|l| self.m_inv[(i, l)] * t_bar[(l, j)]).sum();
            }
        }
        Ok(())
    }

    /// Sets the state and covariance (validated as in [`Ekf::new`]).
    pub fn reset(&mut self, x0: &DVector<f64>, p0: &DMatrix<f64>) -> Result<()> {
        let fresh = Self::new(self.cfg.clone(), x0, p0)?;
        self.x.copy_from(&fresh.x);
        self.p.copy_from(&fresh.p);
        Ok(())
    }

    /// Number of predictions that fell back on the Van Loan exponential (||A_LF h||_1 > 1).
    pub fn series_fallbacks(&self) -> u64 {
        self.series_fallbacks
    }

    /// Configuration in use.
    pub fn config(&self) -> &EkfConfig {
        &self.cfg
    }
}

/// `y_I^T S_II^-1 y_I` for the index subset I (1 or 2 entries).
fn nis_subset(s: &Matrix3<f64>, y: &Vector3<f64>, idx: &[usize]) -> f64 {
    if idx.len() == 1 {
        let i = idx[0];
        y[i] * y[i] / s[(i, i)]
    } else {
        let (a, b) = (idx[0], idx[1]);
        let (s11, s12, s22) = (s[(a, a)], s[(a, b)], s[(b, b)]);
        let det = s11 * s22 - s12 * s12;
        (s22 * y[a] * y[a] - 2.0 * s12 * y[a] * y[b] + s11 * y[b] * y[b]) / det
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> EkfConfig {
        EkfConfig {
            m: Matrix3::new(25.8, 0.0, 0.0, 0.0, 33.8, 1.0, 0.0, 1.0, 2.76),
            d: Matrix3::new(2.0, 0.0, 0.0, 0.0, 7.0, 0.1, 0.0, 0.1, 0.5),
            t_bar: DMatrix::identity(3, 3),
            estimate_d: false,
            omega0: Vector3::repeat(0.8),
            zeta: Vector3::repeat(0.1),
            sigma_w: Vector3::new(0.3, 0.3, 0.02),
            q_w: Vector3::repeat(1.0),
            q_b: Vector3::repeat(0.01),
            q_d: vec![],
            q_nu: Vector3::repeat(0.1),
            r: Vector3::new(0.01, 0.01, 1e-4),
            h: 0.1,
            gain_form: GainForm::Exact,
            gate_probability: None,
            linearise_at: LinearisePoint::Prior,
        }
    }

    #[test]
    fn non_pd_p0_is_numerical_error() {
        let mut p0 = DMatrix::identity(15, 15);
        p0[(4, 4)] = -1.0;
        let e = Ekf::new(cfg(), &DVector::zeros(15), &p0).unwrap_err();
        assert_eq!(e.kind(), crate::error::ErrorKind::Numerical);
        assert!(e.to_string().contains("pivot 4"), "{e}");
    }

    #[test]
    fn rediscretise_tolerance_reuses_and_stays_close() {
        // slowly turning vessel: with tol = 0 nothing is reused; with tol = 1e-3 most predictions
        // reuse the discretisation and P stays within 1e-3 (relative) of the exact filter
        let run = |tol: f64| {
            let mut ekf = Ekf::new(cfg(), &DVector::zeros(15), &DMatrix::identity(15, 15)).unwrap();
            ekf.set_rediscretise_tolerance(tol).unwrap();
            for k in 0..300_u32 {
                let psi = 0.002 * f64::from(k);
                ekf.step(&[1.0, 0.2, 0.05], &[0.01 * f64::from(k % 5), 0.0, psi], &[k % 10 == 0, k % 10 == 0, true])
                    .unwrap();
            }
            ekf
        };
        let exact = run(0.0);
        let approx = run(1e-3);
        assert_eq!(exact.reused_discretisations(), 0);
        assert!(approx.reused_discretisations() > 100, "{}", approx.reused_discretisations());
        let rel = (exact.p() - approx.p()).amax() / exact.p().amax();
        assert!(rel < 1e-3, "relative P difference {rel}");
        let mut e = Ekf::new(cfg(), &DVector::zeros(15), &DMatrix::identity(15, 15)).unwrap();
        assert!(e.set_rediscretise_tolerance(-1.0).is_err());
        assert!(e.set_rediscretise_tolerance(f64::NAN).is_err());
    }

    #[test]
    fn dead_reckoning_grows_covariance() {
        let mut ekf = Ekf::new(cfg(), &DVector::zeros(15), &DMatrix::identity(15, 15)).unwrap();
        for _ in 0..50 {
            ekf.step(&[0.0; 3], &[0.0; 3], &[true; 3]).unwrap();
        }
        let tr0 = ekf.p().trace();
        for _ in 0..50 {
            ekf.step(&[0.0; 3], &[f64::NAN; 3], &[false; 3]).unwrap();
        }
        assert!(ekf.p().trace() > tr0);
        assert!(ekf.x().iter().all(|v| v.is_finite()));
    }
}
