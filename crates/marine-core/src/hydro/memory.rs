//! Fluid memory: the radiation kernel `K(jw) = B(w) + jw (A(w) - A(inf))` (Ogilvie 1964), the
//! Fourier transform of the retardation function `k(t) = (2/pi) int_0^inf B(w) cos(w t) dw`,
//! fitted per DOF pair to a rational transfer function and realised as a state space
//! (Perez & Fossen 2008, frequency-domain identification).
//!
//! Fit of one pair (scalar data `K_k` at `w_k`):
//! * normalisation `s~ = s / w_s` (`w_s` the geometric mean of the band) and `K~ = K / max|K|`;
//! * model `P(s~)/Q(s~)`, `Q` monic of order `n`, `P` of degree `n - 1` with `P(0) = 0`
//!   (`K(0) = 0` and relative degree 1, the structure of a radiation kernel);
//! * Sanathanan-Koerner iteration: linear least squares of `P - K~ Q` weighted by `1/|Q_prev|`,
//!   at most `max_iterations`, stopped when the relative coefficient change is below 1e-10;
//! * stability forced: roots of `Q` with a positive real part are reflected into the left half
//!   plane, then `P` is refitted with `Q` fixed;
//! * order: the smallest `n` in `2..=max_order` whose error `max_k |K^(jw_k) - K_k| / max_k |K_k|`
//!   is <= `tol`; otherwise a `NumericalError` with the best error;
//! * passivity, enforced on the numerator with the poles fixed (`Re K^(jw)` is linear in the
//!   numerator, so its least squares becomes a QP): a diagonal `K_ii` gets `Re K^_ii >= 0` on a
//!   grid of 400 points from `w_min/10` to `10 w_max` and on both asymptotes (the leading terms
//!   `L w^2` at `w -> 0` and `H / w^2` at `w -> inf` of `Re K^`, linear in the numerator); the
//!   diagonals are fitted first, then each coupling `K_ij` gets
//!   `|Re K^_ij| <= sqrt(Re K^_ii Re K^_jj / (n_i n_j))` on the grid and on both asymptotes
//!   (`n_i` the number of couplings of DOF `i`, margin 1e-3): each 2x2 block
//!   `[[K_ii/n_i, K_ij], [K_ij, K_jj/n_j]]` is then positive semidefinite, and so is their sum,
//!   the symmetric part of `Re K^(jw)`;
//! * check of the whole kernel: that symmetric part must be positive semidefinite on the grid
//!   (smallest DOF-scaled eigenvalue >= -1e-6).
//!
//! Pairs whose data never exceed `coupling_threshold * sqrt(max|K_ii| max|K_jj|)` are dropped
//! (no coupling); `K_ij` and `K_ji` share one fit of their mean (the kernel is symmetric).
//! Realisation: controllable canonical form `x' = A x + b nu_j`, `mu_i += c^T x` (and
//! `mu_j += c^T x` for `i != j`), with `A = w_s A~`, `b = w_s b~`, `c = max|K| c~`.

use nalgebra::{Complex, DMatrix, DVector, Matrix6};

use super::data::{DOF_NAMES, HydroData};
use crate::error::{MarineError, Result, check};

/// Options of [`FluidMemory::fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Highest order tried per pair (2..=20, default 10).
    pub max_order: usize,
    /// Accepted error relative to max |K| over the band (default 0.01).
    pub tol: f64,
    /// Sanathanan-Koerner iteration cap (1..=500, default 50).
    pub max_iterations: usize,
    /// Couplings smaller than this fraction of the diagonal scale are dropped (default 1e-3).
    pub coupling_threshold: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self { max_order: 10, tol: 0.01, max_iterations: 50, coupling_threshold: 1e-3 }
    }
}

/// One fitted DOF pair.
#[derive(Debug, Clone, PartialEq)]
pub struct PairFit {
    /// Influenced DOF.
    pub i: usize,
    /// Radiating DOF.
    pub j: usize,
    /// Model order.
    pub order: usize,
    /// State matrix (companion form, physical time), `order x order`.
    pub a: DMatrix<f64>,
    /// Input vector.
    pub b: DVector<f64>,
    /// Output vector.
    pub c: DVector<f64>,
    /// Error of the fit relative to max |K| over the band.
    pub rel_error: f64,
    /// SK iterations used at the accepted order.
    pub iterations: usize,
}

impl PairFit {
    /// `K^(jw) = c^T (jw I - A)^{-1} b`.
    pub fn response(&self, w: f64) -> Complex<f64> {
        let n = self.order;
        let m = DMatrix::from_fn(n, n, |r, k| Complex::new(-self.a[(r, k)], if r == k { w } else { 0.0 }));
        let rhs = DVector::from_fn(n, |r, _| Complex::from(self.b[r]));
        match m.lu().solve(&rhs) {
            Some(x) => (0..n).map(|r| x[r] * self.c[r]).sum(),
            None => Complex::new(f64::NAN, f64::NAN),
        }
    }

    /// Impulse response `c^T e^{A t} b` (the fitted retardation function), t >= 0.
    pub fn impulse(&self, t: f64) -> Result<f64> {
        let e = crate::math::expm("fluid_memory.impulse", &(&self.a * t))?;
        Ok(self.c.dot(&(e * &self.b)))
    }

    /// Eigenvalues of `A` (the poles).
    pub fn poles(&self) -> Vec<Complex<f64>> {
        self.a.clone().complex_eigenvalues().iter().copied().collect()
    }
}

/// The fitted fluid-memory model of a database.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidMemory {
    pairs: Vec<PairFit>,
    n_states: usize,
    min_passivity_eigenvalue: f64,
}

/// Direct cosine transform of sampled damping, `k(t) = (2/pi) int B(w) cos(w t) dw` over the
/// sampled band (trapezoidal rule, B taken as 0 outside the band).
pub fn retardation_from_damping(omega: &[f64], b: &[f64], t: f64) -> f64 {
    let mut s = 0.0;
    for k in 1..omega.len() {
        let h = omega[k] - omega[k - 1];
        s += 0.5 * h * (b[k] * (omega[k] * t).cos() + b[k - 1] * (omega[k - 1] * t).cos());
    }
    2.0 / std::f64::consts::PI * s
}

fn poly_eval(coef: &[f64], s: Complex<f64>) -> Complex<f64> {
    coef.iter().rev().fold(Complex::from(0.0), |acc, &c| acc * s + c)
}

/// Monic polynomial (ascending coefficients, leading 1 included) from its roots.
fn poly_from_roots(roots: &[Complex<f64>]) -> Vec<f64> {
    let mut p = vec![Complex::from(1.0)];
    for r in roots {
        let mut q = vec![Complex::from(0.0); p.len() + 1];
        for (k, &c) in p.iter().enumerate() {
            q[k + 1] += c;
            q[k] -= c * r;
        }
        p = q;
    }
    p.iter().map(|c| c.re).collect()
}

#[derive(Clone)]
struct Scalar {
    num: Vec<f64>, // ascending, length n, num[0] = 0
    den: Vec<f64>, // ascending, length n + 1, monic
    iterations: usize,
}

/// Least squares of the linearised problem. `den_fixed`: refit only the numerator.
fn sk_solve(w: &[f64], k: &[Complex<f64>], n: usize, weight: &[f64], den_fixed: Option<&[f64]>) -> Option<Scalar> {
    let nw = w.len();
    let np = n - 1; // p_1..p_{n-1}
    let nq = if den_fixed.is_some() { 0 } else { n }; // q_0..q_{n-1}
    let mut m = DMatrix::<f64>::zeros(2 * nw, np + nq);
    let mut rhs = DVector::<f64>::zeros(2 * nw);
    for r in 0..nw {
        let s = Complex::new(0.0, w[r]);
        let wt = weight[r];
        for p in 0..np {
            let v = s.powi((p + 1) as i32) * wt;
            m[(2 * r, p)] = v.re;
            m[(2 * r + 1, p)] = v.im;
        }
        let target = if let Some(den) = den_fixed {
            k[r] * poly_eval(den, s) * wt
        } else {
            for q in 0..n {
                let v = -k[r] * s.powi(q as i32) * wt;
                m[(2 * r, np + q)] = v.re;
                m[(2 * r + 1, np + q)] = v.im;
            }
            k[r] * s.powi(n as i32) * wt
        };
        rhs[2 * r] = target.re;
        rhs[2 * r + 1] = target.im;
    }
    // column scaling for conditioning
    let scale: Vec<f64> = (0..m.ncols()).map(|c| m.column(c).norm().max(1e-300)).collect();
    for (c, s) in scale.iter().enumerate() {
        m.column_mut(c).scale_mut(1.0 / s);
    }
    let x = m.svd(true, true).solve(&rhs, 1e-13).ok()?;
    let mut num = vec![0.0; n];
    for p in 0..np {
        num[p + 1] = x[p] / scale[p];
    }
    let den = if let Some(d) = den_fixed {
        d.to_vec()
    } else {
        let mut d: Vec<f64> = (0..n).map(|q| x[np + q] / scale[np + q]).collect();
        d.push(1.0);
        d
    };
    if num.iter().chain(den.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    Some(Scalar { num, den, iterations: 0 })
}

fn companion_roots(den: &[f64]) -> Vec<Complex<f64>> {
    let n = den.len() - 1;
    let a = DMatrix::from_fn(n, n, |r, c| {
        if r + 1 == c {
            1.0
        } else if r == n - 1 {
            -den[c]
        } else {
            0.0
        }
    });
    a.complex_eigenvalues().iter().copied().collect()
}

/// Passivity constraints of one scalar fit, in the pair's normalised units (frequency `w / w_s`,
/// kernel `K / max|K|`); the poles are fixed when they apply, so every constraint is linear in
/// the numerator.
enum Bound<'a> {
    /// No constraint (a coupling fitted jointly with its diagonals afterwards).
    Free,
    /// A diagonal pair: `Re K^ >= 0` on the grid and on both asymptotes
    /// ([`low_row`], [`high_row`]).
    Diagonal,
    /// A coupling of scale `ks` between the fitted diagonals `a` (scale `ka`) and `b` (`kb`),
    /// their DOFs having `split = n_i n_j` couplings between them:
    /// `|Re K^_ij| <= sqrt(Re K^_ii Re K^_jj / split)` on the grid and both asymptotes.
    Coupling { a: &'a Scalar, ka: f64, b: &'a Scalar, kb: f64, ks: f64, split: f64 },
}

impl Bound<'_> {
    /// `sqrt(x y / split) / ks` less the margin (x, y physical, clipped at 0).
    fn geo(&self, x: f64, y: f64) -> f64 {
        match self {
            Bound::Free | Bound::Diagonal => 0.0,
            Bound::Coupling { ks, split, .. } => {
                (x.max(0.0) * y.max(0.0) / split).sqrt() / ks * (1.0 - COUPLING_MARGIN)
            }
        }
    }
    /// The bound on `|Re K~_ij|` at the normalised frequency `g` (0 for a diagonal).
    fn radius(&self, g: f64) -> f64 {
        match self {
            Bound::Free | Bound::Diagonal => 0.0,
            Bound::Coupling { a, ka, b, kb, .. } => self.geo(ka * real_part(a, g), kb * real_part(b, g)),
        }
    }
    /// The bounds on the coupling's low- and high-frequency asymptote coefficients.
    fn asymptotes(&self) -> (f64, f64) {
        match self {
            Bound::Free | Bound::Diagonal => (0.0, 0.0),
            Bound::Coupling { a, ka, b, kb, .. } => {
                let low = |p: &Scalar| dot(&low_row(&p.den), &p.num);
                let high = |p: &Scalar| dot(&high_row(&p.den), &p.num);
                (self.geo(ka * low(a), kb * low(b)), self.geo(ka * high(a), kb * high(b)))
            }
        }
    }
    /// Points where `sc` breaks the bound: on `dense`, and at the refined local minima of the
    /// margin between its points.
    fn violations(&self, sc: &Scalar, dense: &[f64]) -> Vec<f64> {
        match self {
            Bound::Free => Vec::new(),
            Bound::Diagonal => breaches(|g| real_part(sc, g), dense),
            Bound::Coupling { .. } => breaches(|g| self.radius(g) - real_part(sc, g).abs(), dense),
        }
    }
}

/// Points where `margin < -1e-12`: the points of `dense`, and the local minima of `margin`
/// between them (golden-section search on each bracket of a sampled local minimum below 1e-2).
fn breaches(margin: impl Fn(f64) -> f64, dense: &[f64]) -> Vec<f64> {
    let m: Vec<f64> = dense.iter().map(|&g| margin(g)).collect();
    let mut out: Vec<f64> = dense.iter().zip(&m).filter(|(_, v)| **v < -1e-12).map(|(g, _)| *g).collect();
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for k in 1..dense.len().saturating_sub(1) {
        if !(m[k] <= m[k - 1] && m[k] <= m[k + 1] && m[k] < 1e-2) {
            continue;
        }
        let (mut a, mut b) = (dense[k - 1].ln(), dense[k + 1].ln());
        let f = |x: f64| margin(x.exp());
        let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
        let (mut fc, mut fd) = (f(c), f(d));
        for _ in 0..40 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - phi * (b - a);
                fc = f(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + phi * (b - a);
                fd = f(d);
            }
        }
        let x = 0.5 * (a + b);
        if f(x) < -1e-12 {
            out.push(x.exp());
        }
    }
    out
}

/// Cutting-plane rounds of the passivity QP: the constraint grid grows by the points of the
/// dense check grid where the previous solution breaks the bound.
const MAX_PASSIVITY_ROUNDS: usize = 8;

#[allow(clippy::too_many_arguments)]
fn fit_scalar(
    w: &[f64],
    k: &[Complex<f64>],
    n: usize,
    max_iter: usize,
    bound: &Bound<'_>,
    grid: &[f64],
    dense: &[f64],
) -> Option<Scalar> {
    let mut weight = vec![1.0; w.len()];
    let mut prev: Option<Vec<f64>> = None;
    let mut best: Option<Scalar> = None;
    let mut used = 0;
    for it in 0..max_iter {
        used = it + 1;
        let sol = sk_solve(w, k, n, &weight, None)?;
        for (r, &wr) in w.iter().enumerate() {
            let q = poly_eval(&sol.den, Complex::new(0.0, wr)).norm();
            weight[r] = 1.0 / q.max(1e-300);
        }
        let change = prev.as_ref().map_or(f64::INFINITY, |p| {
            let d: f64 = p.iter().zip(&sol.den).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
            d / sol.den.iter().map(|v| v * v).sum::<f64>().sqrt()
        });
        prev = Some(sol.den.clone());
        best = Some(sol);
        if change < 1e-10 {
            break;
        }
    }
    let sol = best?;
    // force stability: reflect right-half-plane roots
    let roots: Vec<Complex<f64>> = companion_roots(&sol.den)
        .into_iter()
        .map(|r| if r.re >= 0.0 { Complex::new(-r.re.abs().max(1e-6), r.im) } else { r })
        .collect();
    let den = poly_from_roots(&roots);
    for (r, &wr) in w.iter().enumerate() {
        weight[r] = 1.0 / poly_eval(&den, Complex::new(0.0, wr)).norm().max(1e-300);
    }
    let first = sk_solve(w, k, n, &weight, Some(&den))?;
    let iterations = used;
    let mut points = grid.to_vec();
    let mut out = Scalar { iterations, ..first.clone() };
    for _ in 0..MAX_PASSIVITY_ROUNDS {
        let rows = constraint_rows(&den, bound, &points);
        out = constrained_numerator(w, k, n, &weight, &den, &rows, Scalar { iterations, ..first.clone() })?;
        let bad = bound.violations(&out, dense);
        if bad.is_empty() {
            break;
        }
        points.extend(bad);
    }
    Some(out)
}

/// `Re P(jw)/Q(jw)` of a normalised scalar fit.
fn real_part(sc: &Scalar, w: f64) -> f64 {
    let s = Complex::new(0.0, w);
    (poly_eval(&sc.num, s) / poly_eval(&sc.den, s)).re
}

/// Coefficients over `p_1..p_{n-1}` of `Re P(jw)/Q(jw)` (linear in the numerator).
fn re_row(den: &[f64], w: f64) -> Vec<f64> {
    let n = den.len() - 1;
    let s = Complex::new(0.0, w);
    let q = poly_eval(den, s);
    (1..n).map(|p| (s.powi(p as i32) / q).re).collect()
}

/// Low-frequency asymptote: `Re P(jw)/Q(jw) = L w^2 + O(w^4)` with
/// `L = (p_1 q_1 - p_2 q_0) / q_0^2` (`P(0) = 0`); the coefficients of `L` over `p_1..p_{n-1}`.
fn low_row(den: &[f64]) -> Vec<f64> {
    let n = den.len() - 1;
    let mut row = vec![0.0; n - 1];
    row[0] = den[1] / (den[0] * den[0]);
    if n > 2 {
        row[1] = -1.0 / den[0];
    }
    row
}

/// High-frequency asymptote: `Re P(jw)/Q(jw) = H / w^2 + O(w^-4)` with
/// `H = p_{n-1} q_{n-1} - p_{n-2}` (`Q` monic, relative degree 1); its coefficients.
fn high_row(den: &[f64]) -> Vec<f64> {
    let n = den.len() - 1;
    let mut row = vec![0.0; n - 1];
    row[n - 2] = den[n - 1];
    if n > 2 {
        row[n - 3] = -1.0;
    }
    row
}

fn dot(a: &[f64], num: &[f64]) -> f64 {
    a.iter().zip(&num[1..]).map(|(x, y)| x * y).sum()
}

/// The rows `a . p <= b` of `bound` for the poles `den` on the normalised frequencies `grid`.
fn constraint_rows(den: &[f64], bound: &Bound<'_>, grid: &[f64]) -> Vec<(Vec<f64>, f64)> {
    let neg = |v: Vec<f64>| v.into_iter().map(|x| -x).collect::<Vec<f64>>();
    let mut rows = Vec::new();
    match bound {
        Bound::Free => {}
        Bound::Diagonal => {
            for &g in grid {
                rows.push((neg(re_row(den, g)), 0.0));
            }
            rows.push((neg(low_row(den)), 0.0));
            rows.push((neg(high_row(den)), 0.0));
        }
        Bound::Coupling { .. } => {
            for &g in grid {
                let row = re_row(den, g);
                let rg = bound.radius(g);
                rows.push((neg(row.clone()), rg));
                rows.push((row, rg));
            }
            let (r_low, r_high) = bound.asymptotes();
            for (row, b) in [(low_row(den), r_low), (high_row(den), r_high)] {
                rows.push((neg(row.clone()), b));
                rows.push((row, b));
            }
        }
    }
    rows
}

/// Passivity enforced on the numerator with the poles fixed: the weighted least squares of the
/// numerator becomes a small QP with the linear constraints `rows` (Clarabel, at most 200
/// iterations); `first` itself when it already satisfies them, `None` if the QP is not solved.
fn constrained_numerator(
    w: &[f64],
    k: &[Complex<f64>],
    n: usize,
    weight: &[f64],
    den: &[f64],
    rows: &[(Vec<f64>, f64)],
    first: Scalar,
) -> Option<Scalar> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
    if rows.iter().all(|(a, b)| dot(a, &first.num) <= *b) {
        return Some(first);
    }
    let np = n - 1;
    let mut m = DMatrix::<f64>::zeros(2 * w.len(), np);
    let mut rhs = DVector::<f64>::zeros(2 * w.len());
    for (r, &wr) in w.iter().enumerate() {
        let s = Complex::new(0.0, wr);
        for p in 0..np {
            let v = s.powi((p + 1) as i32) * weight[r];
            m[(2 * r, p)] = v.re;
            m[(2 * r + 1, p)] = v.im;
        }
        let t = k[r] * poly_eval(den, s) * weight[r];
        rhs[2 * r] = t.re;
        rhs[2 * r + 1] = t.im;
    }
    let scale: Vec<f64> = (0..np).map(|c| m.column(c).norm().max(1e-300)).collect();
    for (c, sv) in scale.iter().enumerate() {
        m.column_mut(c).scale_mut(1.0 / sv);
    }
    let pm = m.transpose() * &m;
    let q: Vec<f64> = (-(m.transpose() * &rhs)).iter().copied().collect();
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for c in 0..np {
        for r in 0..=c {
            rowval.push(r);
            nzval.push(pm[(r, c)]);
        }
        colptr.push(rowval.len());
    }
    let p_csc = CscMatrix::new(np, np, colptr, rowval, nzval);
    // A x + s = b, s >= 0: A x <= b, x the scaled numerator
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for c in 0..np {
        for (r, (a, _)) in rows.iter().enumerate() {
            rowval.push(r);
            nzval.push(a[c] / scale[c]);
        }
        colptr.push(rowval.len());
    }
    let a_csc = CscMatrix::new(rows.len(), np, colptr, rowval, nzval);
    let b: Vec<f64> = rows.iter().map(|(_, b)| *b).collect();
    let cones = [SupportedConeT::NonnegativeConeT(rows.len())];
    let settings = DefaultSettingsBuilder::default().verbose(false).max_iter(200).build().ok()?;
    let mut solver = DefaultSolver::new(&p_csc, &q, &a_csc, &b, &cones, settings).ok()?;
    solver.solve();
    if !matches!(solver.solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return None;
    }
    let mut num = vec![0.0; n];
    for p in 0..np {
        num[p + 1] = solver.solution.x[p] / scale[p];
    }
    Some(Scalar { num, den: den.to_vec(), iterations: first.iterations })
}

/// The weighted, column-scaled least squares `M x ~ rhs` of a numerator with the poles `den`
/// fixed (the rows of [`constrained_numerator`]); returns `(M, rhs, column scales)`.
fn numerator_lsq(w: &[f64], k: &[Complex<f64>], den: &[f64]) -> (DMatrix<f64>, DVector<f64>, Vec<f64>) {
    let np = den.len() - 2;
    let mut m = DMatrix::<f64>::zeros(2 * w.len(), np);
    let mut rhs = DVector::<f64>::zeros(2 * w.len());
    for (r, &wr) in w.iter().enumerate() {
        let s = Complex::new(0.0, wr);
        let q = poly_eval(den, s);
        let wt = 1.0 / q.norm().max(1e-300);
        for p in 0..np {
            let v = s.powi((p + 1) as i32) * wt;
            m[(2 * r, p)] = v.re;
            m[(2 * r + 1, p)] = v.im;
        }
        let t = k[r] * q * wt;
        rhs[2 * r] = t.re;
        rhs[2 * r + 1] = t.im;
    }
    let scale: Vec<f64> = (0..np).map(|c| m.column(c).norm().max(1e-300)).collect();
    for (c, sv) in scale.iter().enumerate() {
        m.column_mut(c).scale_mut(1.0 / sv);
    }
    (m, rhs, scale)
}

/// Joint passive refit of a 2x2 block `[[K_ii, K_ij], [K_ij, K_jj]]` whose DOFs have no other
/// coupling: the three numerators (each pair's poles fixed) minimise the sum of the three
/// normalised least squares subject to `[[Re K_ii / k_i, Re K_ij / sqrt(k_i k_j)], [., Re K_jj / k_j]]`
/// positive semidefinite (the diagonals less the margin) on the grid and on both asymptotes: one
/// second-order cone `||(2 c, a - b)|| <= a + b` per point (Clarabel, at most 200 iterations),
/// cutting planes from the dense grid. `fits[q]`: (normalised data, scale `max|K|`, unconstrained fit)
/// of `ii`, `jj`, `ij`. `None` if the cone program is not solved.
fn joint_block(
    w: &[f64],
    fits: [(&[Complex<f64>], f64, &Scalar); 3],
    grid: &[f64],
    dense: &[f64],
) -> Option<[Scalar; 3]> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
    let lsq: Vec<_> = fits.iter().map(|(k, _, sc)| numerator_lsq(w, k, &sc.den)).collect();
    let np: Vec<usize> = fits.iter().map(|(_, _, sc)| sc.den.len() - 2).collect();
    let off = [0, np[0], np[0] + np[1]];
    let nx = np.iter().sum::<usize>();
    let (ki, kj, kij) = (fits[0].1, fits[1].1, fits[2].1);
    // normalised entries of the PSD test: a = Re K~_ii, b = Re K~_jj, c = Re K~_ij kij / sqrt(ki kj)
    let cfac = kij / (ki * kj).sqrt();
    let keep = 1.0 - COUPLING_MARGIN;
    let block = |nums: [&[f64]; 3], g: f64| -> (f64, f64, f64) {
        let r = |q: usize| dot(&re_row(&fits[q].2.den, g), nums[q]);
        (r(0) * keep, r(1) * keep, r(2) * cfac)
    };
    let min_eig = |(a, b, c): (f64, f64, f64)| 0.5 * (a + b) - (0.25 * (a - b) * (a - b) + c * c).sqrt();
    let first = [&fits[0].2.num[..], &fits[1].2.num[..], &fits[2].2.num[..]];
    let ok = |nums: [&[f64]; 3], pts: &[f64]| breaches(|g| min_eig(block(nums, g)), pts).is_empty();
    let asym_ok = |nums: [&[f64]; 3]| {
        [low_row as fn(&[f64]) -> Vec<f64>, high_row].iter().all(|f| {
            let v = |q: usize| dot(&f(&fits[q].2.den), nums[q]);
            min_eig((v(0) * keep, v(1) * keep, v(2) * cfac)) >= -1e-12
        })
    };
    if ok(first, dense) && asym_ok(first) {
        return Some([fits[0].2.clone(), fits[1].2.clone(), fits[2].2.clone()]);
    }
    // objective: sum of the three least squares
    let mut pm = DMatrix::<f64>::zeros(nx, nx);
    let mut qv = vec![0.0; nx];
    for q in 0..3 {
        let (m, rhs, _) = &lsq[q];
        let mtm = m.transpose() * m;
        let mtr = m.transpose() * rhs;
        for r in 0..np[q] {
            qv[off[q] + r] = -mtr[r];
            for c in 0..np[q] {
                pm[(off[q] + r, off[q] + c)] = mtm[(r, c)];
            }
        }
    }
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for c in 0..nx {
        for r in 0..=c {
            if pm[(r, c)] != 0.0 || r == c {
                rowval.push(r);
                nzval.push(pm[(r, c)]);
            }
        }
        colptr.push(rowval.len());
    }
    let p_csc = CscMatrix::new(nx, nx, colptr, rowval, nzval);
    // one cone row triple per point: coefficient rows over x for (a, b, c)
    let triple = |rows: [Vec<f64>; 3]| -> [Vec<f64>; 3] {
        let mut out = [vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]];
        let f = [keep, keep, cfac];
        for q in 0..3 {
            for p in 0..np[q] {
                out[q][off[q] + p] = rows[q][p] * f[q] / lsq[q].2[p];
            }
        }
        out
    };
    let mut points = grid.to_vec();
    let mut best: Option<[Scalar; 3]> = None;
    for _ in 0..MAX_PASSIVITY_ROUNDS {
        let mut cones_rows: Vec<[Vec<f64>; 3]> = points
            .iter()
            .map(|&g| triple([re_row(&fits[0].2.den, g), re_row(&fits[1].2.den, g), re_row(&fits[2].2.den, g)]))
            .collect();
        for f in [low_row as fn(&[f64]) -> Vec<f64>, high_row] {
            cones_rows.push(triple([f(&fits[0].2.den), f(&fits[1].2.den), f(&fits[2].2.den)]));
        }
        // s = -A x in the cone (t, u1, u2) = (a + b, 2 c, a - b)
        let n_rows = 3 * cones_rows.len();
        let mut a_dense = DMatrix::<f64>::zeros(n_rows, nx);
        for (k, [ra, rb, rc]) in cones_rows.iter().enumerate() {
            for x in 0..nx {
                a_dense[(3 * k, x)] = -(ra[x] + rb[x]);
                a_dense[(3 * k + 1, x)] = -2.0 * rc[x];
                a_dense[(3 * k + 2, x)] = -(ra[x] - rb[x]);
            }
        }
        let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
        for c in 0..nx {
            for r in 0..n_rows {
                if a_dense[(r, c)] != 0.0 {
                    rowval.push(r);
                    nzval.push(a_dense[(r, c)]);
                }
            }
            colptr.push(rowval.len());
        }
        let a_csc = CscMatrix::new(n_rows, nx, colptr, rowval, nzval);
        let b = vec![0.0; n_rows];
        let cones: Vec<SupportedConeT<f64>> =
            (0..cones_rows.len()).map(|_| SupportedConeT::SecondOrderConeT(3)).collect();
        let settings = DefaultSettingsBuilder::default().verbose(false).max_iter(200).build().ok()?;
        let mut solver = DefaultSolver::new(&p_csc, &qv, &a_csc, &b, &cones, settings).ok()?;
        solver.solve();
        if !matches!(solver.solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return best;
        }
        let out: [Scalar; 3] = std::array::from_fn(|q| {
            let mut num = vec![0.0; np[q] + 1];
            for p in 0..np[q] {
                num[p + 1] = solver.solution.x[off[q] + p] / lsq[q].2[p];
            }
            Scalar { num, den: fits[q].2.den.clone(), iterations: fits[q].2.iterations }
        });
        let nums = [&out[0].num[..], &out[1].num[..], &out[2].num[..]];
        let bad = breaches(|g| min_eig(block(nums, g)), dense);
        best = Some(out);
        if bad.is_empty() {
            break;
        }
        points.extend(bad);
    }
    best
}

/// Frequency grid of the passivity constraints and check: 400 points, log-spaced on
/// `[w_lo / 10, 10 w_hi]`.
fn passivity_grid(w_lo: f64, w_hi: f64) -> Vec<f64> {
    let (a, b) = ((w_lo / 10.0).ln(), (w_hi * 10.0).ln());
    (0..400).map(|i| (a + (b - a) * f64::from(i) / 399.0).exp()).collect()
}

/// Check grid of passivity (and the cutting planes of the QP): 4000 points, log-spaced on
/// `[w_lo / 10, 10 w_hi]` (0.1 % spacing).
fn dense_grid(w_lo: f64, w_hi: f64) -> Vec<f64> {
    let (a, b) = ((w_lo / 10.0).ln(), (w_hi * 10.0).ln());
    (0..4000).map(|i| (a + (b - a) * f64::from(i) / 3999.0).exp()).collect()
}

/// Fraction of `tol` a diagonal with couplings aims for (the smallest order reaching it, else
/// the most accurate order within `tol`): the joint refit of its block starts from its poles.
const COUPLED_DIAGONAL_TOL: f64 = 0.2;

/// Relative margin of a coupling's passivity bound (the 2x2 block's determinant stays
/// `>= 2e-3 K_ii K_jj / (n_i n_j)` where the bound is active).
const COUPLING_MARGIN: f64 = 1e-3;

/// The accepted fit of one pair (the smallest order within `tol`, else the most accurate).
struct PairResult {
    fit: PairFit,
    scalar: Scalar,
    ks: f64,
}

#[allow(clippy::too_many_arguments)]
fn fit_pair(
    i: usize,
    j: usize,
    kd: &[Complex<f64>],
    ks: f64,
    w: &[f64],
    wn: &[f64],
    w_s: f64,
    grid: &[f64],
    grid_n: &[f64],
    dense_n: &[f64],
    opts: &FitOptions,
    target: f64,
    bound: &Bound<'_>,
) -> Result<PairResult> {
    let kn: Vec<Complex<f64>> = kd.iter().map(|c| c / ks).collect();
    let mut best: Option<PairResult> = None;
    for n in 2..=opts.max_order {
        let Some(sc) = fit_scalar(wn, &kn, n, opts.max_iterations, bound, grid_n, dense_n) else { continue };
        let fit = realise(i, j, &sc, w_s, ks);
        let err = kd.iter().zip(w).map(|(kk, &wr)| (fit.response(wr) - kk).norm()).fold(0.0, f64::max) / ks;
        if !err.is_finite() {
            continue;
        }
        let passive = i != j || grid.iter().all(|&g| fit.response(g).re >= -1e-9 * ks);
        let fit = PairFit { rel_error: err, ..fit };
        let better = best.as_ref().is_none_or(|b| err < b.fit.rel_error);
        if passive && better {
            best = Some(PairResult { fit, scalar: sc, ks });
            if err <= target {
                break;
            }
        }
    }
    match best {
        Some(b) if b.fit.rel_error <= opts.tol => Ok(b),
        Some(b) => Err(MarineError::numerical(
            format!("fluid_memory.fit[{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
            format!(
                "best passive fit has error {:.4} of max|K| = {ks:e} at order {} (tol {}, max_order {}){}",
                b.fit.rel_error,
                b.fit.order,
                opts.tol,
                opts.max_order,
                if i == j {
                    ""
                } else {
                    " (a coupling bounded by its diagonals: |Re K_ij| <= sqrt(Re K_ii Re K_jj / (n_i n_j)))"
                }
            ),
        )),
        None => Err(MarineError::numerical(
            format!("fluid_memory.fit[{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
            format!("no stable passive fit up to order {}", opts.max_order),
        )),
    }
}

impl FluidMemory {
    /// Fits every significant DOF pair of `data` (see the module doc): the diagonals first, then
    /// each coupling within the passivity bound of its two fitted diagonals.
    pub fn fit(data: &HydroData, opts: &FitOptions) -> Result<Self> {
        if !(2..=20).contains(&opts.max_order) {
            return Err(MarineError::config("fit.max_order", opts.max_order, "an order in 2..=20"));
        }
        if !(1..=500).contains(&opts.max_iterations) {
            return Err(MarineError::config("fit.max_iterations", opts.max_iterations, "1..=500"));
        }
        check::in_range("fit.tol", opts.tol, 1e-12, 1.0)?;
        check::in_range("fit.coupling_threshold", opts.coupling_threshold, 0.0, 1.0)?;
        let w = data.omega();
        if w.len() < 4 {
            return Err(MarineError::config("omega", format!("{} frequencies", w.len()), "at least 4 to fit K(jw)"));
        }
        let a_inf = data.added_mass_inf();
        let kdata = |i: usize, j: usize| -> Vec<Complex<f64>> {
            w.iter()
                .enumerate()
                .map(|(r, &wr)| {
                    let b = 0.5 * (data.damping()[r][(i, j)] + data.damping()[r][(j, i)]);
                    let a = 0.5 * (data.added_mass()[r][(i, j)] + data.added_mass()[r][(j, i)]) - a_inf[(i, j)];
                    Complex::new(b, wr * a)
                })
                .collect()
        };
        let kmax: Vec<f64> = (0..6).map(|d| kdata(d, d).iter().map(|c| c.norm()).fold(0.0, f64::max)).collect();
        let w_s = (w[0] * w[w.len() - 1]).sqrt();
        let wn: Vec<f64> = w.iter().map(|x| x / w_s).collect();
        let grid = passivity_grid(w[0], w[w.len() - 1]);
        let grid_n: Vec<f64> = grid.iter().map(|g| g / w_s).collect();
        let dense = dense_grid(w[0], w[w.len() - 1]);
        let dense_n: Vec<f64> = dense.iter().map(|g| g / w_s).collect();
        // the couplings kept, and how many each DOF has (its diagonal is shared among them)
        let mut couplings = Vec::new();
        let mut n_couplings = [0usize; 6];
        for i in 0..6 {
            for j in i + 1..6 {
                let ks = kdata(i, j).iter().map(|c| c.norm()).fold(0.0, f64::max);
                if ks > 0.0 && ks > opts.coupling_threshold * (kmax[i] * kmax[j]).sqrt() {
                    couplings.push((i, j, ks));
                    n_couplings[i] += 1;
                    n_couplings[j] += 1;
                }
            }
        }
        let mut diag: Vec<Option<PairResult>> = Vec::with_capacity(6);
        for d in 0..6 {
            if kmax[d] == 0.0 {
                diag.push(None);
                continue;
            }
            // a coupled diagonal is refitted jointly with its coupling: start from a closer fit
            let target = if n_couplings[d] > 0 { opts.tol * COUPLED_DIAGONAL_TOL } else { opts.tol };
            let (kd, gs) = (kdata(d, d), (&grid_n[..], &dense_n[..]));
            diag.push(Some(fit_pair(
                d,
                d,
                &kd,
                kmax[d],
                w,
                &wn,
                w_s,
                &grid,
                gs.0,
                gs.1,
                opts,
                target,
                &Bound::Diagonal,
            )?));
        }
        let mut pairs: Vec<PairFit> = Vec::new();
        let mut scalars: Vec<(usize, usize, Scalar, f64)> = Vec::new();
        let error = |f: &PairFit, kd: &[Complex<f64>], ks: f64| {
            kd.iter().zip(w).map(|(kk, &wr)| (f.response(wr) - kk).norm()).fold(0.0, f64::max) / ks
        };
        for &(i, j, ks) in &couplings {
            let (Some(a), Some(b)) = (&diag[i], &diag[j]) else {
                return Err(MarineError::numerical(
                    format!("fluid_memory.fit[{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
                    "a coupling of a DOF without radiation damping (not passive)",
                ));
            };
            let kd = kdata(i, j);
            if n_couplings[i] > 1 || n_couplings[j] > 1 {
                // 2x2 block [[K_ii / n_i, K_ij], [K_ij, K_jj / n_j]] positive semidefinite with the
                // diagonals fixed: the blocks sum to the symmetric part of Re K
                let split = (n_couplings[i] * n_couplings[j]) as f64;
                let bound = Bound::Coupling { a: &a.scalar, ka: a.ks, b: &b.scalar, kb: b.ks, ks, split };
                let r = fit_pair(i, j, &kd, ks, w, &wn, w_s, &grid, &grid_n, &dense_n, opts, opts.tol, &bound)?;
                scalars.push((i, j, r.scalar, r.ks));
                pairs.push(r.fit);
                continue;
            }
            // the only coupling of both DOFs: the block refitted jointly (a cone program)
            let (kdi, kdj) = (kdata(i, i), kdata(j, j));
            let norm = |kd: &[Complex<f64>], s: f64| kd.iter().map(|c| c / s).collect::<Vec<_>>();
            let (kni, knj, kn) = (norm(&kdi, kmax[i]), norm(&kdj, kmax[j]), norm(&kd, ks));
            let mut best: Option<(f64, [PairResult; 3])> = None;
            for n in 2..=opts.max_order {
                let Some(sc) = fit_scalar(&wn, &kn, n, opts.max_iterations, &Bound::Free, &grid_n, &dense_n) else {
                    continue;
                };
                let fits = [(&kni[..], kmax[i], &a.scalar), (&knj[..], kmax[j], &b.scalar), (&kn[..], ks, &sc)];
                let Some([si, sj, sij]) = joint_block(&wn, fits, &grid_n, &dense_n) else { continue };
                let mk = |p: usize, q: usize, sc: Scalar, kd: &[Complex<f64>], k: f64| {
                    let f = realise(p, q, &sc, w_s, k);
                    let e = error(&f, kd, k);
                    PairResult { fit: PairFit { rel_error: e, ..f }, scalar: sc, ks: k }
                };
                let r = [mk(i, i, si, &kdi, kmax[i]), mk(j, j, sj, &kdj, kmax[j]), mk(i, j, sij, &kd, ks)];
                let worst = r.iter().map(|p| p.fit.rel_error).fold(0.0, f64::max);
                if !worst.is_finite() {
                    continue;
                }
                let done = worst <= opts.tol;
                if best.as_ref().is_none_or(|(e, _)| worst < *e) {
                    best = Some((worst, r));
                }
                if done {
                    break;
                }
            }
            match best {
                Some((e, [ri, rj, rij])) if e <= opts.tol => {
                    diag[i] = Some(ri);
                    diag[j] = Some(rj);
                    scalars.push((i, j, rij.scalar, rij.ks));
                    pairs.push(rij.fit);
                }
                Some((e, r)) => {
                    return Err(MarineError::numerical(
                        format!("fluid_memory.fit[{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
                        format!(
                            "best passive joint fit of the block ({0}, {0}), ({1}, {1}), ({0}, {1}) has error {e:.4} of max|K| \
                             (errors {2:.4}, {3:.4}, {4:.4}; tol {5}, max_order {6}; the block is bounded by \
                             Re K_ij^2 <= Re K_ii Re K_jj)",
                            DOF_NAMES[i],
                            DOF_NAMES[j],
                            r[0].fit.rel_error,
                            r[1].fit.rel_error,
                            r[2].fit.rel_error,
                            opts.tol,
                            opts.max_order
                        ),
                    ));
                }
                None => {
                    return Err(MarineError::numerical(
                        format!("fluid_memory.fit[{}][{}]", DOF_NAMES[i], DOF_NAMES[j]),
                        format!("no stable passive joint fit up to order {}", opts.max_order),
                    ));
                }
            }
        }
        for p in diag.into_iter().flatten() {
            scalars.push((p.fit.i, p.fit.i, p.scalar, p.ks));
            pairs.push(p.fit);
        }
        pairs.sort_by_key(|p| (p.i, p.j));
        let n_states = pairs.iter().map(|p| if p.i == p.j { p.order } else { 2 * p.order }).sum();
        let mut fm = Self { pairs, n_states, min_passivity_eigenvalue: 0.0 };
        // the check from the polynomials (cheap): eigenvalues on the 400-point grid, a Cholesky
        // test on the 4000 points (eigenvalues only where it fails)
        let dmax = kmax.iter().copied().fold(0.0, f64::max);
        let dsc: Vec<f64> = kmax.iter().map(|k| 1.0 / k.max(1e-300 * dmax).max(1e-300).sqrt()).collect();
        let scaled = |g: f64| {
            let mut m = Matrix6::<f64>::zeros();
            for (i, j, sc, ks) in &scalars {
                let v = ks * real_part(sc, g / w_s) * dsc[*i] * dsc[*j];
                m[(*i, *j)] = v;
                m[(*j, *i)] = v;
            }
            m
        };
        let mut worst = grid.iter().map(|&g| scaled(g).symmetric_eigenvalues().min()).fold(f64::INFINITY, f64::min);
        for &g in &dense {
            let m = scaled(g);
            if (m + Matrix6::identity() * 1e-6).cholesky().is_none() {
                worst = worst.min(m.symmetric_eigenvalues().min());
            }
        }
        if worst < -1e-6 {
            return Err(MarineError::numerical(
                "fluid_memory.passivity",
                format!(
                    "symmetric part of Re K(jw) has eigenvalue {worst:e} (scaled) on [w_min/10, 10 w_max] ({} points)",
                    dense.len()
                ),
            ));
        }
        fm.min_passivity_eigenvalue = worst;
        Ok(fm)
    }

    /// Smallest eigenvalue of the symmetric part of `Re K^(jw)` over `grid`, the DOFs scaled by
    /// `1 / sqrt(kscale)` so that mixed units do not hide a negative eigenvalue.
    pub fn passivity_eigenvalue(&self, grid: &[f64], kscale: &[f64]) -> f64 {
        let dmax = kscale.iter().copied().fold(0.0, f64::max);
        let d = Matrix6::from_diagonal(&nalgebra::Vector6::from_fn(|k, _| {
            1.0 / kscale.get(k).copied().unwrap_or(1.0).max(1e-300 * dmax).max(1e-300).sqrt()
        }));
        let mut worst = f64::INFINITY;
        for &g in grid {
            let re = self.kernel(g).map(|c| c.re);
            let sym = (re + re.transpose()) * 0.5;
            worst = worst.min((d * sym * d).symmetric_eigenvalues().min());
        }
        worst
    }

    /// The fitted pairs.
    pub fn pairs(&self) -> &[PairFit] {
        &self.pairs
    }
    /// Total number of states of the realisation (an off-diagonal pair has two copies: one
    /// driven by `nu_j` into `mu_i`, one by `nu_i` into `mu_j`).
    pub fn n_states(&self) -> usize {
        self.n_states
    }
    /// Smallest (DOF-scaled) eigenvalue of the symmetric part of Re K^ on the check grid.
    pub fn min_passivity_eigenvalue(&self) -> f64 {
        self.min_passivity_eigenvalue
    }

    /// The fitted kernel matrix `K^(jw)`.
    pub fn kernel(&self, w: f64) -> Matrix6<Complex<f64>> {
        let mut k = Matrix6::from_element(Complex::from(0.0));
        for p in &self.pairs {
            let v = p.response(w);
            k[(p.i, p.j)] = v;
            k[(p.j, p.i)] = v;
        }
        k
    }

    /// The fitted retardation function matrix `k^(t)`.
    pub fn retardation(&self, t: f64) -> Result<Matrix6<f64>> {
        let mut k = Matrix6::zeros();
        for p in &self.pairs {
            let v = p.impulse(t)?;
            k[(p.i, p.j)] = v;
            k[(p.j, p.i)] = v;
        }
        Ok(k)
    }

    /// Largest real part of all poles (< 0: stable).
    pub fn max_pole_real_part(&self) -> f64 {
        self.pairs.iter().flat_map(PairFit::poles).map(|p| p.re).fold(f64::NEG_INFINITY, f64::max)
    }
}

fn realise(i: usize, j: usize, sc: &Scalar, w_s: f64, ks: f64) -> PairFit {
    let n = sc.den.len() - 1;
    let a = DMatrix::from_fn(n, n, |r, c| {
        let v = if r + 1 == c {
            1.0
        } else if r == n - 1 {
            -sc.den[c]
        } else {
            0.0
        };
        v * w_s
    });
    let mut b = DVector::zeros(n);
    b[n - 1] = w_s;
    let c = DVector::from_fn(n, |r, _| sc.num[r] * ks);
    PairFit { i, j, order: n, a, b, c, rel_error: f64::NAN, iterations: sc.iterations }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::hydro::data::{HydroInput, Tolerances};
    use nalgebra::{Matrix3, Vector3, Vector6};

    /// One second-order passive term `c s / (s^2 + 2 z w0 s + w0^2)`.
    #[derive(Clone, Copy)]
    pub(crate) struct Term {
        pub c: f64,
        pub z: f64,
        pub w0: f64,
    }

    impl Term {
        fn k(&self, w: f64) -> Complex<f64> {
            let s = Complex::new(0.0, w);
            s * self.c / (s * s + s * (2.0 * self.z * self.w0) + self.w0 * self.w0)
        }
        /// Impulse response of c s/(s^2 + 2 z w0 s + w0^2) (underdamped, z < 1).
        fn impulse(&self, t: f64) -> f64 {
            let wd = self.w0 * (1.0 - self.z * self.z).sqrt();
            let a = self.z * self.w0;
            self.c * (-a * t).exp() * ((wd * t).cos() - a / wd * (wd * t).sin())
        }
    }

    /// A synthetic, Kramers-Kronig consistent database: K(s) = sum_m v_m v_m^T k_m(s) + diag
    /// terms; A(w) = A(inf) + Im K / w, B(w) = Re K. Couplings: sway-roll, surge-pitch.
    pub(crate) struct Synthetic {
        pub diag: [[Term; 2]; 6],
        pub coupled: Vec<(Vector6<f64>, Term)>,
    }

    pub(crate) fn synthetic(coupled: bool) -> Synthetic {
        let t = |c: f64, z: f64, w0: f64| Term { c, z, w0 };
        let diag = [
            [t(4.0e4, 0.7, 0.8), t(1.0e4, 0.5, 2.0)],
            [t(1.2e5, 0.6, 0.9), t(3.0e4, 0.5, 2.2)],
            [t(3.0e6, 0.6, 1.1), t(5.0e5, 0.4, 2.5)],
            [t(2.0e6, 0.6, 1.2), t(6.0e5, 0.5, 2.6)],
            [t(1.5e9, 0.6, 1.0), t(3.0e8, 0.5, 2.4)],
            [t(3.0e7, 0.6, 0.9), t(8.0e6, 0.5, 2.3)],
        ];
        let coupled = if coupled {
            vec![
                (Vector6::new(0.0, 60.0, 0.0, -300.0, 0.0, 0.0), t(10.0, 0.6, 1.0)),
                (Vector6::new(40.0, 0.0, 0.0, 0.0, 800.0, 0.0), t(5.0, 0.7, 1.3)),
            ]
        } else {
            Vec::new()
        };
        Synthetic { diag, coupled }
    }

    impl Synthetic {
        pub(crate) fn k(&self, w: f64) -> Matrix6<Complex<f64>> {
            let mut k = Matrix6::from_element(Complex::from(0.0));
            for d in 0..6 {
                k[(d, d)] = self.diag[d][0].k(w) + self.diag[d][1].k(w);
            }
            for (v, term) in &self.coupled {
                let kv = term.k(w);
                for r in 0..6 {
                    for c in 0..6 {
                        k[(r, c)] += kv * (v[r] * v[c]);
                    }
                }
            }
            k
        }
        pub(crate) fn impulse(&self, i: usize, j: usize, t: f64) -> f64 {
            let mut s = 0.0;
            if i == j {
                s += self.diag[i][0].impulse(t) + self.diag[i][1].impulse(t);
            }
            for (v, term) in &self.coupled {
                s += v[i] * v[j] * term.impulse(t);
            }
            s
        }
    }

    /// A 60 m x 20 m x 8 m-draught barge-like body with the synthetic kernel; excitation smooth
    /// and made up (any smooth complex function serves the comparisons).
    pub(crate) fn synthetic_input(coupled: bool, omega: &[f64]) -> HydroInput {
        let syn = synthetic(coupled);
        let heading: Vec<f64> = (0..12).map(|k| f64::from(k) * std::f64::consts::PI / 6.0).collect();
        let a_inf = Matrix6::from_diagonal(&Vector6::new(1.0e6, 6.0e6, 8.0e6, 5.0e7, 1.5e9, 1.2e9))
            + if coupled {
                let mut m = Matrix6::zeros();
                m[(1, 3)] = 2.0e6;
                m[(3, 1)] = 2.0e6;
                m[(0, 4)] = -3.0e6;
                m[(4, 0)] = -3.0e6;
                m
            } else {
                Matrix6::zeros()
            };
        let mass = 9.0e6;
        let mp = MassProperties_for(mass, if coupled { -1.0 } else { 0.0 });
        let m_rb = mp.m_rb().unwrap();
        let mut c = Matrix6::zeros();
        c[(2, 2)] = 1025.0 * 9.81 * 1200.0;
        c[(3, 3)] = mass * 9.81 * 2.0;
        c[(4, 4)] = mass * 9.81 * 60.0;
        let mut added = Vec::new();
        let mut damping = Vec::new();
        let mut ex_re = Vec::new();
        let mut ex_im = Vec::new();
        let mut drift = Vec::new();
        for &w in omega {
            let k = syn.k(w);
            let a = a_inf + k.map(|z| z.im) / w;
            let b = k.map(|z| z.re);
            added.extend(a.transpose().iter());
            damping.extend(b.transpose().iter());
            let kw = w * w / 9.81;
            for &h in &heading {
                let (ch, sh) = (h.cos(), h.sin());
                let att = (-kw * 4.0).exp();
                let f = [
                    Complex::from_polar(2.0e5 * ch * att * w, 0.4),
                    Complex::from_polar(6.0e5 * sh * att * w, -0.3),
                    Complex::from_polar(1.2e7 * att * (1.0 + 0.2 * ch), -0.2 * w),
                    Complex::from_polar(4.0e6 * sh * att, 0.5),
                    Complex::from_polar(2.0e8 * ch * att * w, 1.2),
                    Complex::from_polar(5.0e7 * (2.0 * h).sin() * att * w, -0.8),
                ];
                for z in f {
                    ex_re.push(z.re);
                    ex_im.push(z.im);
                }
                let d = 1.0e3 * (-kw).exp();
                drift.extend([d * ch, d * sh, 0.0, 0.0, 0.0, 10.0 * d * (2.0 * h).sin()]);
            }
        }
        HydroInput {
            omega: omega.to_vec(),
            heading,
            added_mass: added,
            damping,
            added_mass_inf: a_inf.transpose().iter().copied().collect(),
            hydrostatic: c.transpose().iter().copied().collect(),
            m_rb: m_rb.transpose().iter().copied().collect(),
            excitation_re: ex_re,
            excitation_im: ex_im,
            drift,
            rho: 1025.0,
            g: 9.81,
            depth: f64::INFINITY,
            reference_point: [0.0; 3],
        }
    }

    #[allow(non_snake_case)]
    pub(crate) fn MassProperties_for(mass: f64, z_g: f64) -> crate::hydro::data::MassProperties {
        crate::hydro::data::MassProperties {
            mass,
            r_g: Vector3::new(0.0, 0.0, z_g),
            inertia_cg: Matrix3::from_diagonal(&Vector3::new(
                mass * 7.0f64.powi(2),
                mass * 15.0f64.powi(2),
                mass * 16.0f64.powi(2),
            )),
        }
    }

    pub(crate) fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64).collect()
    }

    #[test]
    fn fit_is_within_5_percent_stable_and_passive() {
        let w = grid(0.05, 4.0, 80);
        let data = HydroData::new(&synthetic_input(true, &w), &Tolerances::default()).unwrap();
        let fm = FluidMemory::fit(&data, &FitOptions::default()).unwrap();
        // 6 diagonals + sway-roll + surge-pitch
        assert_eq!(fm.pairs().len(), 8, "{:?}", fm.pairs().iter().map(|p| (p.i, p.j)).collect::<Vec<_>>());
        let syn = synthetic(true);
        for p in fm.pairs() {
            let kmax = w.iter().map(|&x| syn.k(x)[(p.i, p.j)].norm()).fold(0.0, f64::max);
            for &x in &w {
                let e = (p.response(x) - syn.k(x)[(p.i, p.j)]).norm() / kmax;
                assert!(e < 0.05, "pair ({}, {}) at w = {x}: error {e}", p.i, p.j);
            }
        }
        assert!(fm.max_pole_real_part() < 0.0, "{}", fm.max_pole_real_part());
        assert!(fm.min_passivity_eigenvalue() >= -1e-6);
    }

    #[test]
    fn retardation_from_fit_matches_the_cosine_transform_of_b() {
        // fine, wide grid so the truncated cosine transform converges (B ~ 1/w at high w)
        let w = grid(0.01, 40.0, 4000);
        let data = HydroData::new(&synthetic_input(false, &w), &Tolerances::default()).unwrap();
        let fm = FluidMemory::fit(&data, &FitOptions::default()).unwrap();
        let syn = synthetic(false);
        for d in [2usize, 3] {
            let b: Vec<f64> = data.damping().iter().map(|m| m[(d, d)]).collect();
            let k0 = syn.impulse(d, d, 0.0);
            for t in [0.5, 1.0, 2.0, 4.0, 8.0] {
                let direct = retardation_from_damping(&w, &b, t);
                let fitted = fm.retardation(t).unwrap()[(d, d)];
                // independent reference: the analytic impulse response of the kernel
                let exact = syn.impulse(d, d, t);
                assert!((fitted - exact).abs() < 0.01 * k0, "dof {d} t {t}: fit {fitted} exact {exact}");
                assert!((direct - fitted).abs() < 0.02 * k0, "dof {d} t {t}: direct {direct} fit {fitted}");
            }
        }
    }

    /// Heave of the bundled Capytaine box barge (20 x 8 x 2 m, 0.1..2 rad/s): K(jw) is still
    /// large at the end of the band, so unconstrained fits of order > 2 go active (Re K < 0)
    /// beyond it; the numerator constraint must give a passive fit within 5 %.
    #[test]
    fn truncated_bem_heave_kernel_fits_passively() {
        let re = [
            1.332e3, 1.017e4, 3.164e4, 6.676e4, 1.123e5, 1.624e5, 2.109e5, 2.529e5, 2.857e5, 3.080e5, 3.199e5, 3.216e5,
            3.131e5, 2.945e5, 2.676e5, 2.363e5, 2.047e5, 1.751e5, 1.484e5, 1.245e5,
        ];
        let im = [
            3.234e4, 6.859e4, 1.051e5, 1.353e5, 1.530e5, 1.552e5, 1.418e5, 1.154e5, 7.949e4, 3.764e4, -7.159e3,
            -5.272e4, -9.723e4, -1.377e5, -1.709e5, -1.943e5, -2.090e5, -2.172e5, -2.210e5, -2.220e5,
        ];
        let w: Vec<f64> = (1..=20).map(|k| 0.1 * f64::from(k)).collect();
        let mut input = synthetic_input(false, &w);
        let a_inf = 5.541e5;
        input.added_mass_inf[2 * 6 + 2] = a_inf;
        for (r, &wr) in w.iter().enumerate() {
            input.added_mass[r * 36 + 14] = a_inf + im[r] / wr;
            input.damping[r * 36 + 14] = re[r];
        }
        let data = HydroData::new(&input, &Tolerances::default()).unwrap();
        let fm = FluidMemory::fit(&data, &FitOptions { tol: 0.05, ..FitOptions::default() }).unwrap();
        let p = fm.pairs().iter().find(|p| p.i == 2 && p.j == 2).unwrap();
        assert!(p.rel_error <= 0.05, "{}", p.rel_error);
        assert!(fm.max_pole_real_part() < 0.0);
        for g in passivity_grid(0.1, 2.0) {
            assert!(p.response(g).re >= -1e-9 * 3.3e5, "Re K({g}) = {}", p.response(g).re);
        }
    }

    /// A database whose sway-roll block is exactly at the edge of passivity: `K_11`, `K_33` and
    /// `K_13` all come from one rank-one term `v v^T k(s)` (det Re K = 0 at every frequency),
    /// with the coupling data scaled by `excess` (> 1: the data themselves are not passive).
    fn edge_input(excess: f64, omega: &[f64]) -> HydroInput {
        let mut input = synthetic_input(false, omega);
        let t = Term { c: 10.0, z: 0.6, w0: 1.0 };
        let v = [0.0, 60.0, 0.0, -300.0, 0.0, 0.0];
        let a_inf = 2.0e6;
        input.added_mass_inf[6 + 3] = a_inf;
        input.added_mass_inf[3 * 6 + 1] = a_inf;
        for (r, &w) in omega.iter().enumerate() {
            let kt = t.k(w);
            for &(i, j) in &[(1usize, 1usize), (3, 3), (1, 3), (3, 1)] {
                let scale = if i == j { 1.0 } else { excess };
                let kk = kt * (v[i] * v[j] * scale);
                let a = if i == j { input.added_mass_inf[i * 6 + i] } else { a_inf };
                input.damping[r * 36 + i * 6 + j] = kk.re;
                input.added_mass[r * 36 + i * 6 + j] = a + kk.im / w;
            }
        }
        input
    }

    fn dense_grid(lo: f64, hi: f64) -> Vec<f64> {
        let (a, b) = (lo.ln(), hi.ln());
        (0..20000).map(|i| (a + (b - a) * f64::from(i) / 19999.0).exp()).collect()
    }

    fn kscale(data: &HydroData) -> Vec<f64> {
        let w = data.omega();
        (0..6)
            .map(|d| {
                w.iter()
                    .enumerate()
                    .map(|(r, &x)| {
                        Complex::new(
                            data.damping()[r][(d, d)],
                            x * (data.added_mass()[r][(d, d)] - data.added_mass_inf()[(d, d)]),
                        )
                        .norm()
                    })
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// The analytic positive-real example at the edge of passivity: the coupled fit stays within
    /// 5 % of the data and passive on a dense grid three decades beyond the band on both sides
    /// (20000 points, the constraint grid has 400 on one decade beyond).
    #[test]
    fn coupled_fit_at_the_edge_of_passivity_is_passive_beyond_the_band() {
        let w = grid(0.05, 4.0, 80);
        for excess in [1.0, 1.03] {
            let data = HydroData::new(&edge_input(excess, &w), &Tolerances::default()).unwrap();
            let fm = FluidMemory::fit(&data, &FitOptions { tol: 0.05, ..FitOptions::default() }).unwrap();
            let p = fm.pairs().iter().find(|p| (p.i, p.j) == (1, 3)).expect("the sway-roll coupling is fitted");
            // the data's own coupling, the mean of ij and ji
            let kmax = w
                .iter()
                .enumerate()
                .map(|(r, &x)| {
                    Complex::new(data.damping()[r][(1, 3)], x * (data.added_mass()[r][(1, 3)] - 2.0e6)).norm()
                })
                .fold(0.0, f64::max);
            for (r, &x) in w.iter().enumerate() {
                let k = Complex::new(data.damping()[r][(1, 3)], x * (data.added_mass()[r][(1, 3)] - 2.0e6));
                let e = (p.response(x) - k).norm() / kmax;
                // excess 3 %: the passive coupling is at most the diagonals' geometric mean, 3 % below the data
                assert!(e < 0.05, "excess {excess}, w = {x}: error {e}");
            }
            assert!(fm.max_pole_real_part() < 0.0);
            let dense = dense_grid(0.05e-3, 4.0e3);
            let ev = fm.passivity_eigenvalue(&dense, &kscale(&data));
            assert!(ev >= -1e-9, "excess {excess}: smallest scaled eigenvalue {ev:e} on the dense grid");
        }
    }

    /// Coupling data far outside the passive set (30 % above the diagonals' geometric mean): no
    /// passive fit within the tolerance, and the error names the coupling and the bound.
    #[test]
    fn strongly_non_passive_coupling_data_are_refused() {
        let w = grid(0.05, 4.0, 80);
        let data =
            HydroData::new(&edge_input(1.3, &w), &Tolerances { symmetry: 0.5, ..Tolerances::default() }).unwrap();
        let e = FluidMemory::fit(&data, &FitOptions { tol: 0.05, ..FitOptions::default() }).unwrap_err().to_string();
        assert!(e.contains("fluid_memory.fit[sway][roll]") && e.contains("Re K_ij^2 <= Re K_ii Re K_jj"), "{e}");
    }

    /// The coupled synthetic kernel (sway-roll, surge-pitch): the fitted coupling retardation
    /// functions equal the analytic impulse responses and the cosine transform of `B_ij`.
    #[test]
    fn coupled_retardation_matches_the_cosine_transform_of_b() {
        let w = grid(0.01, 40.0, 4000);
        let data = HydroData::new(&synthetic_input(true, &w), &Tolerances::default()).unwrap();
        let fm = FluidMemory::fit(&data, &FitOptions::default()).unwrap();
        let syn = synthetic(true);
        for (i, j) in [(1usize, 3usize), (0, 4)] {
            let b: Vec<f64> = data.damping().iter().map(|m| 0.5 * (m[(i, j)] + m[(j, i)])).collect();
            let k0 = syn.impulse(i, j, 0.0).abs();
            for t in [0.5, 1.0, 2.0, 4.0, 8.0] {
                let direct = retardation_from_damping(&w, &b, t);
                let fitted = fm.retardation(t).unwrap()[(i, j)];
                let exact = syn.impulse(i, j, t);
                assert!((fitted - exact).abs() < 0.01 * k0, "({i}, {j}) t {t}: fit {fitted} exact {exact}");
                assert!((direct - fitted).abs() < 0.02 * k0, "({i}, {j}) t {t}: direct {direct} fit {fitted}");
            }
        }
        let dense = dense_grid(0.01e-3, 40.0e3);
        assert!(fm.passivity_eigenvalue(&dense, &kscale(&data)) >= -1e-9);
    }

    #[test]
    fn fit_options_are_checked() {
        let w = grid(0.05, 4.0, 20);
        let data = HydroData::new(&synthetic_input(false, &w), &Tolerances::default()).unwrap();
        let e = FluidMemory::fit(&data, &FitOptions { max_order: 40, ..FitOptions::default() }).unwrap_err();
        assert!(e.to_string().contains("fit.max_order"));
        // an order cap below the kernel's order cannot meet a tight tolerance: error with numbers
        let e = FluidMemory::fit(&data, &FitOptions { max_order: 2, tol: 1e-6, ..FitOptions::default() }).unwrap_err();
        assert!(e.to_string().contains("best passive fit has error"), "{e}");
    }
}
