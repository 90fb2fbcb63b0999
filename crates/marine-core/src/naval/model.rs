//! Nonlinear 4-DOF surge-sway-roll-yaw model of the naval vessel (§2.4, eqs 3.44-3.49; MSS
//! `navalvessel.m`).
//!
//! State `x = [u, v, p, r, phi, psi]` (m/s, m/s, rad/s, rad/s, rad, rad), optionally extended
//! with the NED position `[n, e]` (m). Input `tau = [X, Y, K, N]` (N, N, N m, N m) about the
//! body origin (PMM reference point), plus rudder angle and fin force through
//! [`NavalVessel::control_forces`].
//!
//! ```text
//! M nu_dot = tau_hyd(nu, phi) + tau_C(nu) + tau,     nu = [u v p r]
//! phi_dot = p,   psi_dot = r cos(phi)          (eq 3.57; theta = q = 0)
//! n_dot = u cos(psi) - v cos(phi) sin(psi),  e_dot = u sin(psi) + v cos(phi) cos(psi)
//! M = [[m - Xudot, 0, 0, 0], [0, m - Yvdot, -(m zG + Ypdot), m xG - Yrdot],
//!      [0, -(m zG + Kvdot), Ixx - Kpdot, -Krdot], [0, m xG - Nvdot, -Npdot, Izz - Nrdot]]
//! tau_C = [m (v r + xG r^2 - zG p r), -m u r, m zG u r, -m xG u r]     (= -C_RB(nu) nu)
//! ```
//!
//! `tau_hyd` holds every term of eqs (3.46)-(3.48) (see [`NavalVessel::hydrodynamic_forces`]),
//! the surge terms `X_{u|u|} u|u| + X_{vr} v r` of MSS, and the roll restoring
//! `K_{phi^3} phi^3 - rho g Vol GZ(phi)`. MSS integrates `psi_dot = r`; here `r cos(phi)` as in the
//! thesis' reduced model (identical to first order).

use nalgebra::{Matrix4, SVector, Vector4, Vector6};

use super::fins::FinGeometry;
use super::params::NavalParams;
use super::rudder::RudderGeometry;
use crate::error::{MarineError, Result, check};

/// State with position: `[u, v, p, r, phi, psi, n, e]`.
pub type Vector8 = SVector<f64, 8>;

/// The nonlinear 4-DOF naval-vessel model (validated parameters, factorised mass matrix).
#[derive(Debug, Clone)]
pub struct NavalVessel {
    p: NavalParams,
    m: Matrix4<f64>,
    m_inv: Matrix4<f64>,
    rudder: RudderGeometry,
    fins: FinGeometry,
}

impl NavalVessel {
    /// Builds the model; validates the parameters and that `M` is invertible.
    pub fn new(params: NavalParams, rudder: RudderGeometry, fins: FinGeometry) -> Result<Self> {
        params.validate()?;
        rudder.validate()?;
        fins.validate()?;
        let m = mass_matrix_4(&params);
        let m_inv = m.try_inverse().ok_or_else(|| {
            MarineError::numerical("naval.mass_matrix", format!("M is singular, det = {}", m.determinant()))
        })?;
        Ok(Self { p: params, m, m_inv, rudder, fins })
    }

    /// The MSS vessel with the default rudder and fin geometry.
    pub fn mss() -> Self {
        // the default parameters are valid by construction (checked by a test)
        let p = NavalParams::default();
        let m = mass_matrix_4(&p);
        let m_inv = m.try_inverse().unwrap_or_else(Matrix4::zeros);
        Self { p, m, m_inv, rudder: RudderGeometry::default(), fins: FinGeometry::default() }
    }

    /// Parameters.
    pub fn params(&self) -> &NavalParams {
        &self.p
    }

    /// Rudder geometry.
    pub fn rudder(&self) -> &RudderGeometry {
        &self.rudder
    }

    /// Fin geometry.
    pub fn fins(&self) -> &FinGeometry {
        &self.fins
    }

    /// Total inertia `M = M_RB - M_A` over `[u, v, p, r]` (eq 3.49; not symmetric for these data:
    /// `Kvdot != Ypdot`, `Nvdot != Yrdot`).
    pub fn mass_matrix(&self) -> Matrix4<f64> {
        self.m
    }

    /// `M^{-1}`.
    pub fn mass_matrix_inverse(&self) -> Matrix4<f64> {
        self.m_inv
    }

    /// Hydrodynamic + restoring forces without acceleration terms, `[X, Y, K, N]` (eqs 3.46-3.48):
    ///
    /// ```text
    /// X = Xuau u|u| + Xvr v r
    /// Y = Yauv |u|v + Yur u r + Yvav v|v| + Yrar r|r| + Yvar v|r| + Yrav r|v|
    ///     + Ybauv phi|uv| + Ybaur phi|ur| + Ybuu phi u^2
    /// K = Kauv |u|v + Kur u r + Kvav v|v| + Krar r|r| + Kvar v|r| + Krav r|v|
    ///     + Kbauv phi|uv| + Kbaur phi|ur| + Kbuu phi u^2 + Kaup |u|p + Kpap p|p| + Kp p
    ///     + Kbbb phi^3 - rho g Vol GZ(phi)
    /// N = Nauv |u|v + Naur |u|r + Nvav v|v| + Nrar r|r| + Nvar v|r| + Nrav r|v|
    ///     + Nbauv phi|uv| + Nbuar phi u|r| + Nbuau phi u|u| + Np p + Npap |p|p + Naup |u|p
    /// ```
    #[inline]
    pub fn hydrodynamic_forces(&self, nu: &Vector4<f64>, phi: f64) -> Vector4<f64> {
        hydro(&self.p, nu[0], nu[1], nu[2], nu[3], phi)
    }

    /// Rigid-body Coriolis/centripetal forces on the right-hand side, `-C_RB(nu) nu =
    /// [m (v r + xG r^2 - zG p r), -m u r, m zG u r, -m xG u r]` (§2.4 signs).
    #[inline]
    pub fn coriolis_forces(&self, nu: &Vector4<f64>) -> Vector4<f64> {
        coriolis(&self.p, nu[0], nu[1], nu[2], nu[3])
    }

    /// Rudder + fin forces `[0, Y, K, N]` for rudder angle `delta` (rad) at surge speed `u`
    /// (lift `0.5 rho u|u| A dC_L delta`) and fin normal force `n_fins` (N), eqs (3.51)-(3.52).
    #[inline]
    pub fn control_forces(&self, u: f64, delta: f64, n_fins: f64) -> Vector4<f64> {
        let t = self.rudder.tau(self.p.rho, u, delta) + self.fins.tau(n_fins);
        Vector4::new(0.0, t[0], t[1], t[2])
    }

    /// State derivative `x_dot` for `x = [u, v, p, r, phi, psi]` and external force `tau`.
    #[inline]
    pub fn state_derivative(&self, x: &Vector6<f64>, tau: &Vector4<f64>) -> Vector6<f64> {
        let (s, c) = x[4].sin_cos();
        self.state_derivative_sc(x[0], x[1], x[2], x[3], x[4], s, c, tau)
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn state_derivative_sc(
        &self,
        u: f64,
        v: f64,
        p: f64,
        r: f64,
        phi: f64,
        sin_phi: f64,
        cos_phi: f64,
        tau: &Vector4<f64>,
    ) -> Vector6<f64> {
        let rhs = hydro_sc(&self.p, u, v, p, r, phi, sin_phi, cos_phi) + coriolis(&self.p, u, v, p, r) + tau;
        let nu_dot = self.m_inv * rhs;
        Vector6::new(nu_dot[0], nu_dot[1], nu_dot[2], nu_dot[3], p, r * cos_phi)
    }

    /// State derivative with position, `x = [u, v, p, r, phi, psi, n, e]`.
    #[inline]
    pub fn state_derivative8(&self, x: &Vector8, tau: &Vector4<f64>) -> Vector8 {
        let (sphi, cphi) = x[4].sin_cos();
        let d = self.state_derivative_sc(x[0], x[1], x[2], x[3], x[4], sphi, cphi, tau);
        let (sp, cp) = x[5].sin_cos();
        let mut out = Vector8::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&d);
        out[6] = x[0] * cp - x[1] * cphi * sp;
        out[7] = x[0] * sp + x[1] * cphi * cp;
        out
    }

    /// One RK4 step of length `h` with `tau` held constant (zero-order hold).
    #[inline]
    pub fn rk4_step(&self, x: &Vector6<f64>, tau: &Vector4<f64>, h: f64) -> Vector6<f64> {
        crate::integrate::rk4_step(&mut |_t, x: &Vector6<f64>| self.state_derivative(x, tau), 0.0, x, h)
    }

    /// Simulates `n_steps` RK4 steps of `h` from `x0 = [u, v, p, r, phi, psi, n, e]`.
    /// `tau(k)`, `delta(k)`, `n_fins(k)` give the external force, rudder angle (rad) and fin
    /// force (N) held over step `k`; the control forces use the current surge speed. Returns
    /// `n_steps + 1` states. A non-finite state is a `Numerical` error naming the step.
    pub fn simulate<F>(&self, x0: &Vector8, h: f64, n_steps: usize, mut inputs: F) -> Result<Vec<Vector8>>
    where
        F: FnMut(usize) -> (Vector4<f64>, f64, f64),
    {
        simulate_checked("naval.simulate", x0, h, n_steps, |k, x| {
            let (tau, delta, n_fins) = inputs(k);
            self.rk4_step8(x, &tau, delta, n_fins, h)
        })
    }

    /// One RK4 step of `h` of [`NavalVessel::state_derivative8`] under the external force `tau`
    /// plus the rudder (`delta`, rad) and fin (`n_fins`, N) forces at the current surge speed.
    #[inline]
    pub(crate) fn rk4_step8(&self, x: &Vector8, tau: &Vector4<f64>, delta: f64, n_fins: f64, h: f64) -> Vector8 {
        let mut f = |_t: f64, x: &Vector8| {
            let t = tau + self.control_forces(x[0], delta, n_fins);
            self.state_derivative8(x, &t)
        };
        crate::integrate::rk4_step(&mut f, 0.0, x, h)
    }
}

/// `n_steps` steps `x <- step(k, x)` of `h` (s, > 0) from the finite `x0`, all states returned
/// (`n_steps + 1`, caps on the count); a non-finite state is a `Numerical` error at `site`.
pub(crate) fn simulate_checked<const N: usize>(
    site: &str,
    x0: &SVector<f64, N>,
    h: f64,
    n_steps: usize,
    mut step: impl FnMut(usize, &SVector<f64, N>) -> SVector<f64, N>,
) -> Result<Vec<SVector<f64, N>>> {
    check::positive("h", h)?;
    check::all_finite("x0", x0.as_slice())?;
    crate::caps::count("n_steps", n_steps, crate::caps::MAX_STEPS as usize)?;
    crate::caps::elements("n_steps", n_steps.saturating_add(1), 8)?;
    let mut out = crate::caps::reserve("n_steps", n_steps + 1)?;
    let mut x = *x0;
    out.push(x);
    for k in 0..n_steps {
        crate::parallel::check_interrupt_at(k as u64, site)?;
        x = step(k, &x);
        check_state(site, k, h, &x)?;
        out.push(x);
    }
    Ok(out)
}

/// A `Numerical` error at `site` naming step `k + 1` of `h` (s) if the state `x` is not finite.
pub(crate) fn check_state<const N: usize>(site: &str, k: usize, h: f64, x: &SVector<f64, N>) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    Err(MarineError::numerical(
        site,
        format!("non-finite state at step {} (t = {} s): {:?}", k + 1, (k + 1) as f64 * h, x.as_slice()),
    ))
}

/// `M = M_RB - M_A` over `[u, v, p, r]`.
pub(crate) fn mass_matrix_4(p: &NavalParams) -> Matrix4<f64> {
    let (m, xg, zg) = (p.m, p.x_g, p.z_g);
    Matrix4::new(
        m - p.x_udot,
        0.0,
        0.0,
        0.0,
        0.0,
        m - p.y_vdot,
        -(m * zg + p.y_pdot),
        m * xg - p.y_rdot,
        0.0,
        -(m * zg + p.k_vdot),
        p.ixx - p.k_pdot,
        -p.k_rdot,
        0.0,
        m * xg - p.n_vdot,
        -p.n_pdot,
        p.izz - p.n_rdot,
    )
}

#[inline]
pub(crate) fn coriolis(p: &NavalParams, u: f64, v: f64, pr: f64, r: f64) -> Vector4<f64> {
    let m = p.m;
    Vector4::new(m * (v * r + p.x_g * r * r - p.z_g * pr * r), -m * u * r, m * p.z_g * u * r, -m * p.x_g * u * r)
}

/// Sway, roll, yaw hydrodynamic + restoring terms (eqs 3.46-3.48) and the MSS surge terms.
#[inline]
pub(crate) fn hydro(c: &NavalParams, u: f64, v: f64, p: f64, r: f64, phi: f64) -> Vector4<f64> {
    let (s, co) = phi.sin_cos();
    hydro_sc(c, u, v, p, r, phi, s, co)
}

/// [`hydro`] with `sin(phi)`, `cos(phi)` precomputed.
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn hydro_sc(
    c: &NavalParams,
    u: f64,
    v: f64,
    p: f64,
    r: f64,
    phi: f64,
    sin_phi: f64,
    cos_phi: f64,
) -> Vector4<f64> {
    let (au, av, ap, ar) = (u.abs(), v.abs(), p.abs(), r.abs());
    // monomials shared by the sway, roll and yaw equations (computed once)
    let auv_ = au * v; // |u| v
    let ur = u * r;
    let vav = v * av;
    let rar = r * ar;
    let var = v * ar;
    let rav = r * av;
    let phi_auv = phi * (u * v).abs();
    let phi_aur = phi * (u * r).abs();
    let phi_uu = phi * (u * u);
    let aup = au * p;
    let pap = p * ap;
    let x = c.x_uau * (u * au) + c.x_vr * (v * r);
    let y = c.y_auv * auv_
        + c.y_ur * ur
        + c.y_vav * vav
        + c.y_rar * rar
        + c.y_var * var
        + c.y_rav * rav
        + c.y_bauv * phi_auv
        + c.y_baur * phi_aur
        + c.y_buu * phi_uu;
    let k = c.k_auv * auv_
        + c.k_ur * ur
        + c.k_vav * vav
        + c.k_rar * rar
        + c.k_var * var
        + c.k_rav * rav
        + c.k_bauv * phi_auv
        + c.k_baur * phi_aur
        + c.k_buu * phi_uu
        + c.k_aup * aup
        + c.k_pap * pap
        + c.k_p * p
        + c.k_bbb * (phi * phi * phi)
        - c.rho * c.g * c.disp * c.restoring.gz_sc(c.gm, c.bm, phi, sin_phi, cos_phi);
    let n_b = if c.nbauv_mss_form == 0.0 { phi_auv } else { phi * (u * phi).abs() };
    let phi_u = phi * u;
    let n = c.n_auv * auv_
        + c.n_aur * (au * r)
        + c.n_vav * vav
        + c.n_rar * rar
        + c.n_var * var
        + c.n_rav * rav
        + c.n_bauv * n_b
        + c.n_buar * (phi_u * ar)
        + c.n_buau * (phi_u * au)
        + c.n_p * p
        + c.n_pap * pap
        + c.n_aup * aup;
    Vector4::new(x, y, k, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_matrix_matches_mss_response() {
        // M_4x4 of the bundled JSON (obtained by MSS from the response to unit tau)
        let m = NavalVessel::mss().mass_matrix();
        let expected = [
            [379398.0, 0.0, 0.0, 0.0],
            [0.0, 754998.0, 679717.88, 176446.76],
            [0.0, 87717.88, 3150300.0, 0.0],
            [0.0, -1761553.24, 0.0, 86634000.0],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((m[(i, j)] - expected[i][j]).abs() < 1e-6, "M[{i},{j}]");
            }
        }
    }

    #[test]
    fn defaults_are_valid() {
        let v = NavalVessel::new(NavalParams::default(), RudderGeometry::default(), FinGeometry::default()).unwrap();
        assert_eq!(v.mass_matrix(), NavalVessel::mss().mass_matrix());
        assert!((v.params().roll_natural_frequency() - 1.113545520542965).abs() < 1e-12);
    }

    #[test]
    fn zero_state_is_equilibrium() {
        let v = NavalVessel::mss();
        let d = v.state_derivative(&Vector6::zeros(), &Vector4::zeros());
        assert_eq!(d, Vector6::zeros());
    }
}
