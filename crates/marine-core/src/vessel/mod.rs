//! Three-degree-of-freedom (surge, sway, yaw) dynamic-positioning vessel models.
//!
//! One concrete type, [`Vessel3`], serves every DP vessel so that controllers, estimators and the
//! simulation engine of other modules take any of them:
//!
//! * [`Vessel3::supply`]: linear low-frequency model of a supply vessel (Fossen, Sagatun and
//!   Sorensen 1996; MSS `supply.m`, L = 76.2 m), thesis eq (4.1)-(4.2).
//! * [`Vessel3::osv`]: nonlinear offshore supply vessel (Fossen 2021 eqs 6.111-6.116, MSS `osv.m`)
//!   reduced to surge-sway-yaw: Coriolis-centripetal terms, blended linear/quadratic surge damping,
//!   linear sway/yaw damping and Hoerner cross-flow drag.
//! * [`Vessel3::cybership3`]: CyberShip II data (MSS `initCS2.m`) Froude-scaled to CyberShip 3
//!   (see [`froude_scale`]).
//! * [`Vessel3::linear`]: any user `M`, `D`.
//!
//! Dynamics in the body frame with the relative velocity `nu_r = nu - nu_c`,
//! `nu_c = [R(psi)^T v_c^n; 0]` (thesis eq 2.2, 2.28-2.29, irrotational constant current):
//!
//! ```text
//! eta_dot = R(psi) nu                                              (4.2)
//! M nu_r_dot + C(nu_r) nu_r + D nu_r + d_NL(nu_r) = tau            (4.1 / 2.2)
//! ```
//!
//! With a current constant in `n`, `nu_c_dot = [r v_c; -r u_c; 0]` (body components rotate with
//! the hull), so the integrated state `x = [eta; nu]` obeys
//! `nu_dot = M^-1 (tau - C nu_r - D nu_r - d_NL) + nu_c_dot`. For the linear models `C = 0`,
//! `d_NL = 0`, and with no current this is exactly eq (4.1).

use nalgebra::{Matrix3, Vector2, Vector3, Vector6};

use crate::error::{MarineError, Result, check};
use crate::math::rot_z;

pub mod catalogue;

/// Supply vessel data (MSS `supply.m`), see `python/marine/data/vessels/supply_parameters.json`.
pub mod data {
    /// Supply vessel length used in the bis normalisation, m.
    pub const SUPPLY_L: f64 = 76.2;
    /// Supply vessel mass, kg.
    pub const SUPPLY_MASS: f64 = 6.0e6;
    /// Supply vessel nondimensional inertia M'' (bis system).
    pub const SUPPLY_MBIS: [[f64; 3]; 3] = [[1.1274, 0.0, 0.0], [0.0, 1.8902, -0.0744], [0.0, -0.0744, 0.1278]];
    /// Supply vessel nondimensional linear damping D'' (bis system, not symmetric).
    pub const SUPPLY_DBIS: [[f64; 3]; 3] = [[0.0358, 0.0, 0.0], [0.0, 0.1183, -0.0124], [0.0, -0.0041, 0.0308]];

    /// OSV length, beam, draft (m), water density (kg/m^3).
    pub const OSV_L: f64 = 83.0;
    /// OSV beam, m.
    pub const OSV_B: f64 = 18.0;
    /// OSV draft, m.
    pub const OSV_T: f64 = 5.0;
    /// OSV rigid-body mass matrix, surge-sway-yaw rows/columns {1, 2, 6} of MSS `MRB`.
    pub const OSV_MRB3: [[f64; 3]; 3] =
        [[4976887.5, 0.0, 0.0], [0.0, 4976887.5, -22395993.75], [0.0, -22395993.75, 2243643096.09375]];
    /// OSV added mass, rows/columns {1, 2, 6} of MSS `MA`.
    pub const OSV_MA3: [[f64; 3]; 3] =
        [[600000.0, 0.0, 0.0], [0.0, 2000000.0, -9100000.0], [0.0, -9100000.0, 1241600000.0]];
    /// OSV linear sway damping D(2,2) = (m - Yvdot)/T2, T2 = 100 s (kg/s).
    pub const OSV_D22: f64 = 69768.875;
    /// OSV linear yaw damping D(6,6) = (Iz - Nrdot)/T6, T6 = 1 s (kg m^2/s).
    pub const OSV_D66: f64 = 3485243096.09375;
    /// OSV linear surge damping coefficient Xu of `forceSurgeDamping` (kg/s, negative).
    pub const OSV_XU: f64 = -55362.002362844476;
    /// OSV quadratic surge damping coefficient Xuu of `forceSurgeDamping` (kg/m, negative).
    pub const OSV_XUU: f64 = -18131.219429920726;
    /// Hoerner 2-D cross-flow drag coefficient for B/(2T) of the OSV.
    pub const OSV_CD_2D: f64 = 0.6664114740942029;

    /// CyberShip II length overall, m (1:70 model).
    pub const CS2_LOA: f64 = 1.255;
    /// CyberShip II mass matrix (MSS `initCS2.m`).
    pub const CS2_M: [[f64; 3]; 3] = [[25.8, 0.0, 0.0], [0.0, 33.8, 1.0115], [0.0, 1.0115, 2.76]];
    /// CyberShip II linear damping (MSS `initCS2.m`).
    pub const CS2_D: [[f64; 3]; 3] = [[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]];
    /// Assumed CyberShip 3 length, m (no public value was found; see DESIGN.md §4 "vessels").
    pub const CS3_L: f64 = 2.27;
}

/// Hydrodynamic terms beyond `M nu_r_dot + D nu_r`.
#[derive(Debug, Clone, PartialEq)]
pub enum Hydro {
    /// Linear model: `M nu_r_dot + D nu_r = tau` (eq 4.1).
    Linear,
    /// Nonlinear OSV terms (Fossen 2021 eqs 6.111-6.116, MSS `osv.m`, 3-DOF reduction).
    Osv(Box<OsvTerms>),
}

/// Blending `sigma(u_r)` of the OSV surge damping `X = sigma Xu u_r + (1 - sigma) Xuu |u_r| u_r`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SurgeBlend {
    /// `sigma = exp(-alpha u_r^2)`, `alpha = 5 s^2/m^2`: MSS `forceSurgeDamping.m` before the
    /// 2024 revision (its header still documents this form). Default: symmetric in `u_r`, so the
    /// damping is dissipative (`X u_r <= 0`) at every speed, ahead and astern.
    #[default]
    Exp,
    /// `sigma = 1 - tanh(u_r/u_cross)`, `u_cross = 2 m/s`: the blend of the current MSS
    /// `forceSurgeDamping.m` (and its PythonVehicleSimulator port), Fossen's OSV model.
    /// Not symmetric: for `u_r < 0`, `sigma > 1` and the quadratic part changes sign (it pushes);
    /// with the OSV's `Xu`, `Xuu` the total stays dissipative astern down to `u_r` of about
    /// -6.1 m/s and feeds energy in beyond (`X u_r > 0`; tested).
    Tanh,
}

impl SurgeBlend {
    /// Parse `"exp"` / `"tanh"` (error names `field`).
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "exp" => Ok(Self::Exp),
            "tanh" => Ok(Self::Tanh),
            other => Err(MarineError::config(field, other, "'exp' (exp(-5 u^2), default) or 'tanh' (1 - tanh(u/2))")),
        }
    }

    /// The name accepted by [`SurgeBlend::parse`].
    pub fn name(self) -> &'static str {
        match self {
            Self::Exp => "exp",
            Self::Tanh => "tanh",
        }
    }
}

/// Nonlinear terms of the 3-DOF OSV model.
#[derive(Debug, Clone, PartialEq)]
pub struct OsvTerms {
    /// Rigid-body mass (surge, sway, yaw), used in C_RB(nu_r).
    pub m_rb: Matrix3<f64>,
    /// Added mass, used in C_A(nu_r) (Munk moment).
    pub m_a: Matrix3<f64>,
    /// Linear surge damping Xu (< 0), kg/s.
    pub x_u: f64,
    /// Quadratic surge damping Xuu (< 0), kg/m.
    pub x_uu: f64,
    /// Blending function of the linear and quadratic surge damping.
    pub surge_blend: SurgeBlend,
    /// Blending exponent alpha of sigma = exp(-alpha u_r^2) (MSS: 5), s^2/m^2 ([`SurgeBlend::Exp`]).
    pub blend_alpha: f64,
    /// Crossover speed u_cross of sigma = 1 - tanh(u_r/u_cross) (MSS: 2 m/s), m/s ([`SurgeBlend::Tanh`]).
    pub blend_u_cross: f64,
    /// Length for the cross-flow strips, m.
    pub length: f64,
    /// Draft, m.
    pub draft: f64,
    /// Hoerner 2-D drag coefficient, -.
    pub cd_2d: f64,
    /// Water density, kg/m^3.
    pub rho: f64,
    /// Number of strips (MSS `crossFlowDrag`: 20; n + 1 stations from -L/2 to L/2).
    pub n_strips: usize,
}

impl OsvTerms {
    /// Blending function `sigma(u_r)` of [`OsvTerms::surge_blend`], -.
    #[inline]
    pub fn blend(&self, u_r: f64) -> f64 {
        match self.surge_blend {
            SurgeBlend::Exp => (-self.blend_alpha * u_r * u_r).exp(),
            SurgeBlend::Tanh => 1.0 - (u_r / self.blend_u_cross).tanh(),
        }
    }

    /// Surge damping force `X = sigma Xu u_r + (1 - sigma) Xuu |u_r| u_r` (N; acts on the
    /// right-hand side, opposing `u_r` where dissipative).
    #[inline]
    pub fn surge_damping(&self, u: f64) -> f64 {
        let sigma = self.blend(u);
        sigma * self.x_u * u + (1.0 - sigma) * self.x_uu * u.abs() * u
    }
}

/// A validated 3-DOF DP vessel model: `M nu_r_dot + C(nu_r) nu_r + D nu_r + d_NL(nu_r) = tau`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vessel3 {
    name: String,
    length: f64,
    m: Matrix3<f64>,
    m_inv: Matrix3<f64>,
    d: Matrix3<f64>,
    hydro: Hydro,
    /// `M^-1` and `D` without their surge-sway and surge-yaw entries when those are exactly zero
    /// (every built-in hull: surge decouples) and the model is linear (see [`SurgeBlock`]).
    block: Option<SurgeBlock>,
}

/// The nonzero entries of `M^-1` and `D` of a linear model whose surge row and column are zero
/// off the diagonal: `[m00, m11, m12, m21, m22]`, `[d00, d11, d12, d21, d22]`. The acceleration
/// `M^-1 (tau - D nu_r)` from these skips only products with an exact zero, so it equals the
/// dense product bit for bit except for the sign of an exactly zero result (`0 * x` terms
/// dropped): 16 of 30 multiplications and additions per evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SurgeBlock {
    m: [f64; 5],
    d: [f64; 5],
}

impl SurgeBlock {
    fn of(m_inv: &Matrix3<f64>, d: &Matrix3<f64>, hydro: &Hydro) -> Option<Self> {
        let off = |a: &Matrix3<f64>| a[(0, 1)] == 0.0 && a[(0, 2)] == 0.0 && a[(1, 0)] == 0.0 && a[(2, 0)] == 0.0;
        let entries = |a: &Matrix3<f64>| [a[(0, 0)], a[(1, 1)], a[(1, 2)], a[(2, 1)], a[(2, 2)]];
        (matches!(hydro, Hydro::Linear) && off(m_inv) && off(d)).then(|| Self { m: entries(m_inv), d: entries(d) })
    }

    /// `M^-1 (tau - D nu_r)`.
    #[inline(always)]
    fn accel(&self, nu_r: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        let ([m00, m11, m12, m21, m22], [d00, d11, d12, d21, d22]) = (self.m, self.d);
        let w0 = tau[0] - d00 * nu_r[0];
        let w1 = tau[1] - (d11 * nu_r[1] + d12 * nu_r[2]);
        let w2 = tau[2] - (d21 * nu_r[1] + d22 * nu_r[2]);
        Vector3::new(m00 * w0, m11 * w1 + m12 * w2, m21 * w1 + m22 * w2)
    }
}

fn mat(a: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| a[i][j])
}

/// Symmetric part of a 3x3 matrix.
fn sym(m: &Matrix3<f64>) -> Matrix3<f64> {
    (m + m.transpose()) * 0.5
}

fn check_matrix(field: &str, m: &Matrix3<f64>) -> Result<()> {
    check::all_finite(field, m.as_slice())
}

/// `m` must be symmetric (relative tolerance `1e-9` of its largest entry) and positive definite.
fn check_spd(field: &str, m: &Matrix3<f64>) -> Result<()> {
    check_matrix(field, m)?;
    let scale = m.amax().max(f64::MIN_POSITIVE);
    for i in 0..3 {
        for j in (i + 1)..3 {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-9 * scale {
                return Err(MarineError::config(
                    format!("{field}[{i}, {j}]"),
                    format!("{} (transposed entry {})", m[(i, j)], m[(j, i)]),
                    "a symmetric matrix",
                ));
            }
        }
    }
    if m.cholesky().is_none() {
        let ev = sym(m).symmetric_eigenvalues();
        return Err(MarineError::config(field, format!("eigenvalues {ev:?}"), "a positive definite matrix"));
    }
    Ok(())
}

/// `d` must be dissipative: its symmetric part positive semi-definite.
fn check_dissipative(field: &str, d: &Matrix3<f64>) -> Result<()> {
    check_matrix(field, d)?;
    let ev = sym(d).symmetric_eigenvalues();
    let scale = d.amax().max(f64::MIN_POSITIVE);
    if ev.iter().any(|&e| e < -1e-12 * scale) {
        return Err(MarineError::config(
            field,
            format!("symmetric-part eigenvalues {ev:?}"),
            "a dissipative matrix (D + D^T positive semi-definite)",
        ));
    }
    Ok(())
}

/// Coriolis-centripetal matrix of a 3-DOF mass matrix (MSS `m2c`, 3-DOF branch; Fossen 2021
/// eq 6.43 reduced): with `M` symmetrised, `C = [0 0 c13; 0 0 c23; -c13 -c23 0]`,
/// `c13 = -(M22 v + M23 r)`, `c23 = M11 u`.
#[allow(non_snake_case)]
pub fn m2c_3dof(M: &Matrix3<f64>, nu: &Vector3<f64>) -> Matrix3<f64> {
    let m = sym(M);
    let c13 = -(m[(1, 1)] * nu[1] + m[(1, 2)] * nu[2]);
    let c23 = m[(0, 0)] * nu[0];
    Matrix3::new(0.0, 0.0, c13, 0.0, 0.0, c23, -c13, -c23, 0.0)
}

/// Hoerner cross-flow drag in sway and yaw by strip theory (MSS `crossFlowDrag`, Fossen 2021
/// eq 6.114): sums `-0.5 rho T Cd |v_r + x r| (v_r + x r) dx` (and `x` times it for yaw) over the
/// `n + 1` stations `x = -L/2 + i L/n`. Returns `[0, Y, N]` (N, N m).
pub fn cross_flow_drag(
    length: f64,
    draft: f64,
    cd_2d: f64,
    rho: f64,
    n_strips: usize,
    nu_r: &Vector3<f64>,
) -> Vector3<f64> {
    let dx = length / n_strips as f64;
    let (v, r) = (nu_r[1], nu_r[2]);
    let (mut y, mut n) = (0.0, 0.0);
    for i in 0..=n_strips {
        let x = -0.5 * length + dx * i as f64;
        let w = v + x * r;
        let ucf = w.abs() * w;
        y -= 0.5 * rho * draft * cd_2d * ucf * dx;
        n -= 0.5 * rho * draft * cd_2d * x * ucf * dx;
    }
    Vector3::new(0.0, y, n)
}

/// Froude scaling of a 3-DOF (surge, sway, yaw) mass or damping matrix by the length ratio
/// `lambda = L_target / L_source` at equal water density.
///
/// Lengths scale with `lambda`, masses with `lambda^3`, times with `sqrt(lambda)`. An entry of
/// `M` in kg m^k (k = number of yaw indices among i, j) scales with `lambda^(3 + k)`; an entry of
/// `D` in kg m^k / s with `lambda^(3 + k - 1/2)`. Forces scale with `lambda^3`, moments with
/// `lambda^4`, velocities with `sqrt(lambda)`, yaw rates with `lambda^-1/2`.
pub fn froude_scale(mat: &Matrix3<f64>, lambda: f64, is_damping: bool) -> Matrix3<f64> {
    let k = [0.0, 0.0, 1.0];
    let base = if is_damping { 2.5 } else { 3.0 };
    Matrix3::from_fn(|i, j| mat[(i, j)] * lambda.powf(base + k[i] + k[j]))
}

impl Vessel3 {
    /// A linear DP vessel `M nu_r_dot + D nu_r = tau` (eq 4.1). `M` must be symmetric positive
    /// definite, `D` dissipative (`D + D^T` positive semi-definite), `length > 0` (m).
    #[allow(non_snake_case)]
    pub fn linear(name: &str, length: f64, M: Matrix3<f64>, D: Matrix3<f64>) -> Result<Self> {
        Self::build(name, length, M, D, Hydro::Linear)
    }

    #[allow(non_snake_case)]
    fn build(name: &str, length: f64, M: Matrix3<f64>, D: Matrix3<f64>, hydro: Hydro) -> Result<Self> {
        check::positive(&format!("{name}.length"), length)?;
        check_spd(&format!("{name}.M"), &M)?;
        check_dissipative(&format!("{name}.D"), &D)?;
        let m_inv =
            M.try_inverse().ok_or_else(|| MarineError::numerical(format!("{name}.M"), "singular mass matrix"))?;
        let block = SurgeBlock::of(&m_inv, &D, &hydro);
        Ok(Self { name: name.to_owned(), length, m: M, m_inv, d: D, hydro, block })
    }

    /// Supply vessel of Fossen, Sagatun and Sorensen (1996), MSS `supply.m` (L = 76.2 m, 6000 t).
    ///
    /// `M = m Tinv^2 (T M'' Tinv)`, `D = m Tinv^2 (sqrt(g/L) T D'' Tinv)` with `T = diag(1, 1, 1/L)`,
    /// `Tinv = diag(1, 1, L)` (MSS `supply.m`, bis system). The MSS M is
    /// asymmetric by floating-point rounding only (`M23 = -34015680`, `M32 = -34015679.99999999`);
    /// it is symmetrised here as `(M + M^T)/2`. D is not symmetric and is kept as published.
    pub fn supply() -> Result<Self> {
        let (l, m) = (data::SUPPLY_L, data::SUPPLY_MASS);
        let t = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / l));
        let tinv = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, l));
        let tinv2 = tinv * tinv;
        let mm = tinv2 * (t * mat(&data::SUPPLY_MBIS) * tinv) * m;
        let dd = tinv2 * (t * mat(&data::SUPPLY_DBIS) * tinv) * (m * (crate::G / l).sqrt());
        Self::linear("supply", l, sym(&mm), dd)
    }

    /// Offshore supply vessel (MSS `osv.m`, L = 83 m), reduced to surge-sway-yaw.
    ///
    /// Kept from the 6-DOF model: `M = M_RB + M_A` rows/columns {1, 2, 6};
    /// `C(nu_r) = C_RB(nu_r) + C_A(nu_r)` from [`m2c_3dof`]; linear sway and yaw damping from the
    /// time constants T2 = 100 s, T6 = 1 s (surge D(1,1) = 0 as `osv.m` sets it at run time);
    /// surge damping `X = sigma Xu u_r + (1 - sigma) Xuu |u_r| u_r`, `sigma = exp(-5 u_r^2)`
    /// (MSS `forceSurgeDamping`); Hoerner cross-flow drag in sway and yaw ([`cross_flow_drag`]).
    /// Dropped: heave, roll, pitch and their restoring (G), and the roll-sway-yaw couplings of M.
    /// The blend is [`SurgeBlend::Exp`]; [`Vessel3::osv_with`] chooses it.
    pub fn osv() -> Result<Self> {
        Self::osv_with(SurgeBlend::Exp)
    }

    /// [`Vessel3::osv`] with the surge-damping blend `surge_blend`.
    pub fn osv_with(surge_blend: SurgeBlend) -> Result<Self> {
        let m_rb = mat(&data::OSV_MRB3);
        let m_a = mat(&data::OSV_MA3);
        let d = Matrix3::from_diagonal(&Vector3::new(0.0, data::OSV_D22, data::OSV_D66));
        let terms = OsvTerms {
            m_rb,
            m_a,
            x_u: data::OSV_XU,
            x_uu: data::OSV_XUU,
            surge_blend,
            blend_alpha: 5.0,
            blend_u_cross: 2.0,
            length: data::OSV_L,
            draft: data::OSV_T,
            cd_2d: data::OSV_CD_2D,
            rho: crate::RHO_WATER,
            n_strips: 20,
        };
        Self::build("osv", data::OSV_L, m_rb + m_a, d, Hydro::Osv(Box::new(terms)))
    }

    /// CyberShip 3 (1:30 model): CyberShip II (1:70, L = 1.255 m; MSS `initCS2.m`) Froude-scaled
    /// by `lambda = 2.27 / 1.255` ([`froude_scale`]). The CS3 length 2.27 m is an assumption
    /// (no public hydrodynamic data of CS3; see DESIGN.md §4 "vessels").
    pub fn cybership3() -> Result<Self> {
        let lambda = data::CS3_L / data::CS2_LOA;
        let m = froude_scale(&mat(&data::CS2_M), lambda, false);
        let d = froude_scale(&mat(&data::CS2_D), lambda, true);
        Self::linear("cybership3", data::CS3_L, m, d)
    }

    /// A built-in model by name: `"supply"`, `"osv"` or `"cybership3"`.
    pub fn by_name(name: &str) -> Result<Self> {
        match name {
            "supply" => Self::supply(),
            "osv" => Self::osv(),
            "cybership3" | "cs3" => Self::cybership3(),
            other => Err(MarineError::config("vessel.model", other, "one of 'supply', 'osv', 'cybership3'")),
        }
    }

    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Reference length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Mass matrix M = M_RB + M_A (kg, kg m, kg m^2), symmetric positive definite.
    #[allow(non_snake_case)]
    pub fn M(&self) -> &Matrix3<f64> {
        &self.m
    }

    /// Inverse of M.
    pub fn m_inv(&self) -> &Matrix3<f64> {
        &self.m_inv
    }

    /// Linear damping matrix D (kg/s, kg m/s, kg m^2/s). For the OSV this is the linear part
    /// only (D(1,1) = 0); [`Vessel3::linearised_damping`] adds the surge slope at rest.
    #[allow(non_snake_case)]
    pub fn D(&self) -> &Matrix3<f64> {
        &self.d
    }

    /// Nonlinear terms, if any.
    pub fn hydro(&self) -> &Hydro {
        &self.hydro
    }

    /// Damping linearised at rest (for model-based controllers/estimators): D, plus `-Xu` in
    /// surge for the OSV (d X / d u_r at u_r = 0 is `Xu`; the cross-flow drag has zero slope).
    pub fn linearised_damping(&self) -> Matrix3<f64> {
        let mut d = self.d;
        if let Hydro::Osv(o) = &self.hydro {
            d[(0, 0)] -= o.x_u;
        }
        d
    }

    /// Hydrodynamic forces on the left-hand side, `C(nu_r) nu_r + D nu_r + d_NL(nu_r)` (N, N, N m).
    #[inline]
    pub fn hydro_forces(&self, nu_r: &Vector3<f64>) -> Vector3<f64> {
        // the linear model inline (four calls per RK4 step), the nonlinear terms out of line
        let lin = self.d * nu_r;
        match &self.hydro {
            Hydro::Linear => lin,
            Hydro::Osv(o) => osv_hydro_forces(o, nu_r, &lin),
        }
    }

    /// Body-frame current `nu_c = [R(psi)^T v_c^n; 0]` from the NED current `v_c_n` (m/s).
    pub fn nu_current(psi: f64, v_c_n: &Vector2<f64>) -> Vector3<f64> {
        rot_z(psi).transpose() * Vector3::new(v_c_n[0], v_c_n[1], 0.0)
    }

    /// Acceleration `nu_dot` (m/s^2, rad/s^2) for body velocity `nu`, body-frame current `nu_c`
    /// (from [`Vessel3::nu_current`]) and load `tau` (N, N, N m, body frame):
    /// `M^-1 (tau - C nu_r - D nu_r - d_NL) + [r v_c; -r u_c; 0]`.
    #[inline(always)]
    pub fn nu_dot(&self, nu: &Vector3<f64>, nu_c: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        let nu_r = nu - nu_c;
        let nu_c_dot = Vector3::new(nu[2] * nu_c[1], -nu[2] * nu_c[0], 0.0);
        self.accel(&nu_r, tau) + nu_c_dot
    }

    /// `M^-1 (tau - C nu_r - D nu_r - d_NL)`: the surge-decoupled linear model by [`SurgeBlock`].
    #[inline(always)]
    fn accel(&self, nu_r: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        match &self.block {
            Some(b) => b.accel(nu_r, tau),
            None => self.m_inv * (tau - self.hydro_forces(nu_r)),
        }
    }

    /// State derivative of `x = [N, E, psi, u, v, r]` (eqs 4.1-4.2) under `tau` (body frame)
    /// and NED current `v_c_n = [V_N, V_E]` (m/s).
    #[inline]
    pub fn state_dot(&self, x: &Vector6<f64>, tau: &Vector3<f64>, v_c_n: &Vector2<f64>) -> Vector6<f64> {
        // one sin_cos for both R(psi) nu and R(psi)^T v_c (hot path of the engine)
        let (s, c) = x[2].sin_cos();
        self.state_dot_sc(x, s, c, tau, v_c_n)
    }

    /// One classical RK4 step of [`Vessel3::state_dot`] of length `h` (s) with `tau` and `v_c_n`
    /// held. Same stages as [`crate::integrate::rk4_step`]; `sin`/`cos` of the stage headings come
    /// from those of `psi` by the angle-addition formulas with a Taylor series of the small heading
    /// increment (`|d| <= 1e-2` rad: truncation below 1e-18; larger increments use libm), so one
    /// `sin_cos` is evaluated per step instead of four. Agrees with the generic step to rounding.
    #[inline]
    pub fn rk4_step(&self, x: &Vector6<f64>, tau: &Vector3<f64>, v_c_n: &Vector2<f64>, h: f64) -> Vector6<f64> {
        let (s1, c1) = x[2].sin_cos();
        let k1 = self.state_dot_sc(x, s1, c1, tau, v_c_n);
        let x2 = x + k1 * (0.5 * h);
        let (s2, c2) = rotate_sin_cos(s1, c1, x[2], x2[2]);
        let k2 = self.state_dot_sc(&x2, s2, c2, tau, v_c_n);
        let x3 = x + k2 * (0.5 * h);
        let (s3, c3) = rotate_sin_cos(s1, c1, x[2], x3[2]);
        let k3 = self.state_dot_sc(&x3, s3, c3, tau, v_c_n);
        let x4 = x + k3 * h;
        let (s4, c4) = rotate_sin_cos(s1, c1, x[2], x4[2]);
        let k4 = self.state_dot_sc(&x4, s4, c4, tau, v_c_n);
        x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
    }

    /// [`Vessel3::state_dot`] with `sin(psi)`, `cos(psi)` given.
    #[inline(always)]
    pub(crate) fn state_dot_sc(
        &self,
        x: &Vector6<f64>,
        s: f64,
        c: f64,
        tau: &Vector3<f64>,
        v_c_n: &Vector2<f64>,
    ) -> Vector6<f64> {
        let (u, v, r) = (x[3], x[4], x[5]);
        let nu = Vector3::new(u, v, r);
        // no current: nu_r = nu and no current term (the general form adds only exact zeros:
        // the same numbers except the sign of an exactly zero velocity given as -0.0)
        let nu_dot = if v_c_n[0] == 0.0 && v_c_n[1] == 0.0 {
            self.accel(&nu, tau)
        } else {
            let nu_c = Vector3::new(c * v_c_n[0] + s * v_c_n[1], -s * v_c_n[0] + c * v_c_n[1], 0.0);
            self.nu_dot(&nu, &nu_c, tau)
        };
        Vector6::new(c * u - s * v, s * u + c * v, r, nu_dot[0], nu_dot[1], nu_dot[2])
    }
}

/// [`Vessel3::hydro_forces`] of the OSV model: `C(nu_r) nu_r + lin - X(u) - cross flow`, `lin = D nu_r`.
#[inline(never)]
fn osv_hydro_forces(o: &OsvTerms, nu_r: &Vector3<f64>, lin: &Vector3<f64>) -> Vector3<f64> {
    let c = m2c_3dof(&o.m_rb, nu_r) + m2c_3dof(&o.m_a, nu_r);
    let u = nu_r[0];
    let x = o.surge_damping(u);
    let cf = cross_flow_drag(o.length, o.draft, o.cd_2d, o.rho, o.n_strips, nu_r);
    c * nu_r + lin - Vector3::new(x, 0.0, 0.0) - cf
}

/// `(sin, cos)` of `psi1` from those of `psi0` (`s0`, `c0`): angle addition with a Taylor series of
/// `d = psi1 - psi0` up to `d^7` / `d^6` when `|d| <= 1e-2` (truncation error below `1e-18`),
/// otherwise `psi1.sin_cos()`.
#[inline]
pub(crate) fn rotate_sin_cos(s0: f64, c0: f64, psi0: f64, psi1: f64) -> (f64, f64) {
    let d = psi1 - psi0;
    if d.abs() <= 1e-2 {
        let d2 = d * d;
        let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
        (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
    } else {
        psi1.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn osv_terms(v: &Vessel3) -> &OsvTerms {
        match v.hydro() {
            Hydro::Osv(o) => o,
            Hydro::Linear => unreachable!(),
        }
    }

    #[test]
    fn osv_surge_blends_follow_their_formulas() {
        let (xu, xuu) = (data::OSV_XU, data::OSV_XUU);
        let exp = Vessel3::osv_with(SurgeBlend::Exp).unwrap();
        let tanh = Vessel3::osv_with(SurgeBlend::Tanh).unwrap();
        // default unchanged: osv() is the exp(-5 u^2) model
        assert_eq!(Vessel3::osv().unwrap(), exp);
        assert_eq!(SurgeBlend::default(), SurgeBlend::Exp);
        for u in [-3.0, -0.7, -0.1, 0.0, 0.05, 0.3, 1.0, 2.5, 6.0] {
            let f = |sigma: f64| sigma * xu * u + (1.0 - sigma) * xuu * f64::abs(u) * u;
            let want_exp = f(f64::exp(-5.0 * u * u));
            let want_tanh = f(1.0 - f64::tanh(u / 2.0));
            // pure surge: C(nu) nu = 0 and no cross flow, so the hydrodynamic force is -X
            let nu = Vector3::new(u, 0.0, 0.0);
            assert_relative_eq!(-exp.hydro_forces(&nu)[0], want_exp, max_relative = 1e-13, epsilon = 1e-9);
            assert_relative_eq!(-tanh.hydro_forces(&nu)[0], want_tanh, max_relative = 1e-13, epsilon = 1e-9);
            assert_eq!(exp.hydro_forces(&nu)[1], 0.0);
        }
        // both blends are 1 at rest: the same linearised damping
        assert_eq!(exp.linearised_damping(), tanh.linearised_damping());
        assert_eq!(osv_terms(&tanh).blend(0.0), 1.0);
        assert_eq!(SurgeBlend::parse("vessel.surge_blend", "tanh").unwrap(), SurgeBlend::Tanh);
        assert!(SurgeBlend::parse("vessel.surge_blend", "cosh").unwrap_err().to_string().contains("cosh"));
    }

    #[test]
    fn osv_surge_blend_dissipation() {
        // exp form: X u <= 0 at every speed; tanh form: dissipative ahead and down to about
        // -6.1 m/s astern, energy-feeding beyond (the published form's asymmetry)
        let exp = Vessel3::osv_with(SurgeBlend::Exp).unwrap();
        let tanh = Vessel3::osv_with(SurgeBlend::Tanh).unwrap();
        for k in -100..=100 {
            let u = 0.1 * f64::from(k);
            assert!(osv_terms(&exp).surge_damping(u) * u <= 0.0, "exp u {u}");
        }
        for u in [-6.0, -3.0, -1.0, 0.5, 3.0, 10.0] {
            assert!(osv_terms(&tanh).surge_damping(u) * u < 0.0, "tanh u {u}");
        }
        for u in [-6.2, -8.0, -10.0] {
            assert!(osv_terms(&tanh).surge_damping(u) * u > 0.0, "tanh u {u}");
        }
    }

    #[test]
    fn fast_rk4_step_equals_the_generic_step_to_rounding() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for v in [Vessel3::supply().unwrap(), Vessel3::osv().unwrap(), Vessel3::cybership3().unwrap()] {
            for k in 0..500 {
                // slow and fast yaw rates: the Taylor branch and the libm branch
                let r_scale = if k % 2 == 0 { 0.02 } else { 2.0 };
                let x = Vector6::new(
                    rng.random_range(-50.0..50.0),
                    rng.random_range(-50.0..50.0),
                    rng.random_range(-7.0..7.0),
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-r_scale..r_scale),
                );
                let scale = v.M()[(0, 0)];
                let tau = Vector3::new(
                    rng.random_range(-0.1..0.1) * scale,
                    rng.random_range(-0.1..0.1) * scale,
                    rng.random_range(-0.1..0.1) * v.M()[(2, 2)],
                );
                let vc = Vector2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let h = 0.1;
                let fast = v.rk4_step(&x, &tau, &vc, h);
                let slow =
                    crate::integrate::rk4_step(&mut |_t, y: &Vector6<f64>| v.state_dot(y, &tau, &vc), 0.0, &x, h);
                for i in 0..6 {
                    let tol = 1e-13 * (1.0 + slow[i].abs());
                    assert!((fast[i] - slow[i]).abs() <= tol, "{} state {i}: {} vs {}", v.name(), fast[i], slow[i]);
                }
            }
        }
    }

    #[test]
    fn surge_block_and_zero_current_equal_the_dense_model_bit_for_bit() {
        // the sparse M^-1 (tau - D nu) of a surge-decoupled hull and the current-free state
        // derivative drop only products with an exact zero: the dense formula's bits (nonzero
        // velocities and loads)
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for v in [Vessel3::supply().unwrap(), Vessel3::cybership3().unwrap()] {
            assert!(v.block.is_some(), "{}", v.name());
            for _ in 0..500 {
                let x = Vector6::<f64>::from_fn(|i, _| rng.random_range(-2.0..2.0) * if i == 2 { 3.0 } else { 1.0 });
                let tau = Vector3::from_fn(|i, _| rng.random_range(-0.1..0.1) * v.M()[(i, i)]);
                let (s, c) = x[2].sin_cos();
                let nu = Vector3::new(x[3], x[4], x[5]);
                let dense = v.m_inv * (tau - v.d * nu);
                let want = [c * x[3] - s * x[4], s * x[3] + c * x[4], x[5], dense[0], dense[1], dense[2]];
                let got = v.state_dot(&x, &tau, &Vector2::zeros());
                for i in 0..6 {
                    assert_eq!(got[i].to_bits(), want[i].to_bits(), "{} entry {i}", v.name());
                }
            }
        }
        // a hull with surge coupling, and the nonlinear OSV, keep the dense product
        let mut m = Vessel3::supply().unwrap().M().clone_owned();
        m[(0, 1)] = 1e3;
        m[(1, 0)] = 1e3;
        assert!(Vessel3::linear("coupled", 76.2, m, *Vessel3::supply().unwrap().D()).unwrap().block.is_none());
        assert!(Vessel3::osv().unwrap().block.is_none());
    }

    #[test]
    fn supply_matches_mss_derived_matrices() {
        let v = Vessel3::supply().unwrap();
        // values printed by MSS supply() (data file "derived_matrices")
        assert_relative_eq!(v.M()[(0, 0)], 6764400.0, max_relative = 1e-12);
        assert_relative_eq!(v.M()[(1, 2)], -34015680.0, max_relative = 1e-12);
        assert_relative_eq!(v.M()[(2, 2)], 4452378192.0, max_relative = 1e-12);
        assert_relative_eq!(v.D()[(0, 0)], 77071.05342208936, max_relative = 1e-12);
        assert_relative_eq!(v.D()[(2, 1)], -672584.8745846135, max_relative = 1e-12);
        assert_relative_eq!(v.D()[(2, 2)], 385007267.6231962, max_relative = 1e-12);
        assert_eq!(v.M()[(1, 2)], v.M()[(2, 1)]);
    }

    #[test]
    fn froude_scaling_preserves_nondimensional_time_constants() {
        // surge time constant M11/D11 scales with sqrt(lambda)
        let l = 2.0;
        let m = froude_scale(&mat(&data::CS2_M), l, false);
        let d = froude_scale(&mat(&data::CS2_D), l, true);
        assert_relative_eq!(m[(0, 0)] / d[(0, 0)], 25.8 / 2.0 * l.sqrt(), max_relative = 1e-12);
        assert_relative_eq!(m[(2, 2)] / d[(2, 2)], 2.76 / 0.5 * l.sqrt(), max_relative = 1e-12);
    }

    #[test]
    fn asymmetric_or_indefinite_mass_is_config_error() {
        let mut m = Matrix3::identity();
        m[(0, 1)] = 0.5;
        let e = Vessel3::linear("x", 1.0, m, Matrix3::identity()).unwrap_err();
        assert!(e.to_string().starts_with("x.M[0, 1]"), "{e}");
        let e = Vessel3::linear("x", 1.0, -Matrix3::identity(), Matrix3::identity()).unwrap_err();
        assert!(e.to_string().contains("positive definite"), "{e}");
        let e = Vessel3::linear("x", 1.0, Matrix3::identity(), -Matrix3::identity()).unwrap_err();
        assert!(e.to_string().contains("dissipative"), "{e}");
        let mut d = Matrix3::identity();
        d[(2, 2)] = f64::NAN;
        assert!(Vessel3::linear("x", 1.0, Matrix3::identity(), d).is_err());
        assert!(Vessel3::by_name("tanker").is_err());
    }

    #[test]
    fn vessel_drifts_with_current_at_rest_in_water() {
        // nu = nu_c and tau = 0: relative velocity zero, the hull is carried by the current;
        // nu_dot equals the rotation of the body-frame current (zero when r = 0).
        for v in [Vessel3::supply().unwrap(), Vessel3::osv().unwrap(), Vessel3::cybership3().unwrap()] {
            let vc = Vector2::new(0.3, -0.2);
            let psi = 0.7;
            let nu_c = Vessel3::nu_current(psi, &vc);
            let x = Vector6::new(0.0, 0.0, psi, nu_c[0], nu_c[1], 0.0);
            let xd = v.state_dot(&x, &Vector3::zeros(), &vc);
            assert_relative_eq!(xd[0], vc[0], epsilon = 1e-12);
            assert_relative_eq!(xd[1], vc[1], epsilon = 1e-12);
            assert_relative_eq!(Vector3::new(xd[3], xd[4], xd[5]), Vector3::zeros(), epsilon = 1e-12);
        }
    }
}
