//! Reduced sway-roll-yaw model at constant surge speed U in affine form (§2.4, eqs 3.44-3.57).
//!
//! ```text
//! x = [v, p, r, phi, psi_tilde],  u = [delta_rud (rad), N_fins (N)],  y = h(x) = [phi, psi_tilde]
//! M x_dot + C(x) x = T_hyd(x) + T_cs u                                              (3.54)
//! M = [M_RB - M_A, 0; 0, I2]                                                         (3.55)
//! C(x) x = [m U r; -m zG U r; m xG U r; -p; -r cos(phi)]                             (3.44, 3.55)
//! T_hyd = [Y; K; N; 0; 0] at u = U (eqs 3.46-3.48, incl. restoring)
//! T_cs = [tau_rud_bar [1; -z_r; x_r], [sin a; 2 R_f; x_f sin a]; 0 0; 0 0]          (3.51-3.52)
//! x_dot = f(x) + g (u + w_H),  f = M^-1 (T_hyd(x) - C(x) x),  g = M^-1 T_cs            (3.56)
//! ```
//!
//! `g` is constant (5x2) at fixed U. The Jacobian of `f` is analytic
//! ([`ReducedModel::jacobian_f`]); at points where a `|.|` argument vanishes the subgradient
//! `sgn(0) = 0` is used (e.g. `d(phi |U v|)/dv = phi |U| sgn(v)`).

use nalgebra::{Matrix2x5, Matrix3, Matrix5, Matrix5x2, Vector2, Vector3, Vector5};

use super::fins::FinGeometry;
use super::model::{hydro, hydro_sc, mass_matrix_4, simulate_checked};
use super::params::NavalParams;
use super::rudder::RudderGeometry;
use crate::error::{MarineError, Result, check};

/// Reduced affine model at constant speed.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    p: NavalParams,
    speed: f64,
    m3: Matrix3<f64>,
    m3_inv: Matrix3<f64>,
    rudder: RudderGeometry,
    fins: FinGeometry,
    t_cs: Matrix5x2<f64>,
    g: Matrix5x2<f64>,
}

#[inline]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl ReducedModel {
    /// Builds the model at surge speed `speed` (m/s, >= 0).
    pub fn new(params: NavalParams, speed: f64, rudder: RudderGeometry, fins: FinGeometry) -> Result<Self> {
        params.validate()?;
        rudder.validate()?;
        fins.validate()?;
        check::non_negative("speed", speed)?;
        let m4 = mass_matrix_4(&params);
        let m3: Matrix3<f64> = m4.fixed_view::<3, 3>(1, 1).into_owned();
        let m3_inv = m3.try_inverse().ok_or_else(|| {
            MarineError::numerical(
                "naval.reduced.mass_matrix",
                format!("M_RB - M_A is singular, det = {}", m3.determinant()),
            )
        })?;
        let kr = rudder.lift_gain(params.rho, speed);
        let cr = rudder.column() * kr;
        let cf = fins.column();
        let mut t_cs = Matrix5x2::zeros();
        for i in 0..3 {
            t_cs[(i, 0)] = cr[i];
            t_cs[(i, 1)] = cf[i];
        }
        let mut g = Matrix5x2::zeros();
        let g3 = m3_inv * t_cs.fixed_view::<3, 2>(0, 0);
        g.fixed_view_mut::<3, 2>(0, 0).copy_from(&g3);
        Ok(Self { p: params, speed, m3, m3_inv, rudder, fins, t_cs, g })
    }

    /// The MSS vessel at `speed` with default rudder and fin geometry.
    pub fn mss(speed: f64) -> Result<Self> {
        Self::new(NavalParams::default(), speed, RudderGeometry::default(), FinGeometry::default())
    }

    /// Surge speed U, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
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

    /// `M = blockdiag(M_RB - M_A, I2)` (eq 3.55).
    pub fn mass_matrix(&self) -> Matrix5<f64> {
        let mut m = Matrix5::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.m3);
        m
    }

    /// `C(x)` (eq 3.55): `[C_RB, 0; -E(x), 0]`, `C_RB = [0 0 mU; 0 0 -m zG U; 0 0 m xG U]`,
    /// `E = [0 1 0; 0 0 cos(phi)]`.
    pub fn coriolis_matrix(&self, x: &Vector5<f64>) -> Matrix5<f64> {
        let (m, u) = (self.p.m, self.speed);
        let mut c = Matrix5::zeros();
        c[(0, 2)] = m * u;
        c[(1, 2)] = -m * self.p.z_g * u;
        c[(2, 2)] = m * self.p.x_g * u;
        c[(3, 1)] = -1.0;
        c[(4, 2)] = -x[3].cos();
        c
    }

    /// `T_hyd(x) = [Y; K; N; 0; 0]` at `u = U` (eqs 3.46-3.48, restoring included).
    #[inline]
    pub fn t_hyd(&self, x: &Vector5<f64>) -> Vector5<f64> {
        let t = hydro(&self.p, self.speed, x[0], x[1], x[2], x[3]);
        Vector5::new(t[1], t[2], t[3], 0.0, 0.0)
    }

    /// `T_cs` (5x2): rudder column (per rad) and fin column (per N).
    pub fn t_cs(&self) -> Matrix5x2<f64> {
        self.t_cs
    }

    /// Drift `f(x) = M^-1 (T_hyd(x) - C(x) x)` (eq 3.56).
    #[inline]
    pub fn f(&self, x: &Vector5<f64>) -> Vector5<f64> {
        let (v, p, r, phi) = (x[0], x[1], x[2], x[3]);
        let (m, u) = (self.p.m, self.speed);
        let (sphi, cphi) = phi.sin_cos();
        let t = hydro_sc(&self.p, u, v, p, r, phi, sphi, cphi);
        let rhs = Vector3::new(t[1] - m * u * r, t[2] + m * self.p.z_g * u * r, t[3] - m * self.p.x_g * u * r);
        let a = self.m3_inv * rhs;
        Vector5::new(a[0], a[1], a[2], p, r * cphi)
    }

    /// Input matrix `g = M^-1 T_cs` (5x2, constant; rows 4, 5 zero).
    pub fn g(&self) -> Matrix5x2<f64> {
        self.g
    }

    /// Output `h(x) = [phi, psi_tilde]`.
    pub fn h(&self, x: &Vector5<f64>) -> Vector2<f64> {
        Vector2::new(x[3], x[4])
    }

    /// Output matrix `dh/dx`.
    pub fn output_matrix(&self) -> Matrix2x5<f64> {
        let mut c = Matrix2x5::zeros();
        c[(0, 3)] = 1.0;
        c[(1, 4)] = 1.0;
        c
    }

    /// `x_dot = f(x) + g (u + w_H)`.
    #[inline]
    pub fn derivative(&self, x: &Vector5<f64>, u: &Vector2<f64>, w_h: &Vector2<f64>) -> Vector5<f64> {
        self.f(x) + self.g * (u + w_h)
    }

    /// One RK4 step of `h` with `u + w_H` held constant.
    #[inline]
    pub fn rk4_step(&self, x: &Vector5<f64>, u: &Vector2<f64>, w_h: &Vector2<f64>, h: f64) -> Vector5<f64> {
        let uw = u + w_h;
        crate::integrate::rk4_step(&mut |_t, x: &Vector5<f64>| self.f(x) + self.g * uw, 0.0, x, h)
    }

    /// Analytic Jacobian `df/dx` (5x5) at `x` (subgradient 0 where a `|.|` argument is 0).
    #[allow(non_snake_case)]
    pub fn jacobian_f(&self, x: &Vector5<f64>) -> Matrix5<f64> {
        let c = &self.p;
        let (v, p, r, phi) = (x[0], x[1], x[2], x[3]);
        let u = self.speed;
        let au = u.abs();
        let (av, ap, ar) = (v.abs(), p.abs(), r.abs());
        let (sv, sr) = (sgn(v), sgn(r));
        let (auv, aur) = ((u * v).abs(), (u * r).abs());
        // rows Y, K, N; columns v, p, r, phi
        let mut dT = nalgebra::Matrix3x4::<f64>::zeros();
        // Y
        dT[(0, 0)] = c.y_auv * au + 2.0 * c.y_vav * av + c.y_var * ar + c.y_rav * r * sv + c.y_bauv * phi * au * sv;
        dT[(0, 2)] = c.y_ur * u + 2.0 * c.y_rar * ar + c.y_var * v * sr + c.y_rav * av + c.y_baur * phi * au * sr;
        dT[(0, 3)] = c.y_bauv * auv + c.y_baur * aur + c.y_buu * u * u;
        // K
        dT[(1, 0)] = c.k_auv * au + 2.0 * c.k_vav * av + c.k_var * ar + c.k_rav * r * sv + c.k_bauv * phi * au * sv;
        dT[(1, 1)] = c.k_aup * au + 2.0 * c.k_pap * ap + c.k_p;
        dT[(1, 2)] = c.k_ur * u + 2.0 * c.k_rar * ar + c.k_var * v * sr + c.k_rav * av + c.k_baur * phi * au * sr;
        dT[(1, 3)] = c.k_bauv * auv + c.k_baur * aur + c.k_buu * u * u + 3.0 * c.k_bbb * phi * phi
            - c.rho * c.g * c.disp * c.restoring.dgz(c.gm, c.bm, phi);
        // N
        let (dn_dv_b, dn_dphi_b) = if c.nbauv_mss_form == 0.0 {
            (c.n_bauv * phi * au * sv, c.n_bauv * auv)
        } else {
            (0.0, 2.0 * c.n_bauv * au * phi.abs())
        };
        dT[(2, 0)] = c.n_auv * au + 2.0 * c.n_vav * av + c.n_var * ar + c.n_rav * r * sv + dn_dv_b;
        dT[(2, 1)] = c.n_p + 2.0 * c.n_pap * ap + c.n_aup * au;
        dT[(2, 2)] = c.n_aur * au + 2.0 * c.n_rar * ar + c.n_var * v * sr + c.n_rav * av + c.n_buar * phi * u * sr;
        dT[(2, 3)] = dn_dphi_b + c.n_buar * u * ar + c.n_buau * u * au;
        // Coriolis on the right-hand side: -[m U r; -m zG U r; m xG U r]
        dT[(0, 2)] -= c.m * u;
        dT[(1, 2)] += c.m * c.z_g * u;
        dT[(2, 2)] -= c.m * c.x_g * u;
        let top = self.m3_inv * dT;
        let mut J = Matrix5::zeros();
        J.fixed_view_mut::<3, 4>(0, 0).copy_from(&top);
        J[(3, 1)] = 1.0;
        J[(4, 2)] = phi.cos();
        J[(4, 3)] = -r * phi.sin();
        J
    }

    /// Linearisation `(A, B, C, D)` at `x0` with `u = 0`: `A = df/dx(x0)`, `B = g`,
    /// `C = dh/dx`, `D = 0`.
    #[allow(non_snake_case)]
    pub fn linearise(
        &self,
        x0: &Vector5<f64>,
    ) -> (Matrix5<f64>, Matrix5x2<f64>, Matrix2x5<f64>, nalgebra::Matrix2<f64>) {
        (self.jacobian_f(x0), self.g, self.output_matrix(), nalgebra::Matrix2::zeros())
    }

    /// Simulates `n_steps` RK4 steps of `h` from `x0`; `input(k)` returns `(u, w_H)` held over
    /// step `k`. Returns `n_steps + 1` states; a non-finite state is a `Numerical` error.
    pub fn simulate<F>(&self, x0: &Vector5<f64>, h: f64, n_steps: usize, mut input: F) -> Result<Vec<Vector5<f64>>>
    where
        F: FnMut(usize, &Vector5<f64>) -> (Vector2<f64>, Vector2<f64>),
    {
        simulate_checked("naval.reduced.simulate", x0, h, n_steps, |k, x| {
            let (u, w) = input(k, x);
            self.rk4_step(x, &u, &w, h)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_central_differences() {
        let m = ReducedModel::mss(7.0).unwrap();
        let x = Vector5::new(0.3, -0.05, 0.02, 0.1, 0.2);
        let j = m.jacobian_f(&x);
        for k in 0..5 {
            let mut e = Vector5::zeros();
            e[k] = 1e-6;
            let d = (m.f(&(x + e)) - m.f(&(x - e))) / 2e-6;
            for i in 0..5 {
                assert!((j[(i, k)] - d[i]).abs() <= 1e-6 * (1.0 + d[i].abs()), "J[{i},{k}] {} vs {}", j[(i, k)], d[i]);
            }
        }
    }

    #[test]
    fn f_agrees_with_4dof_model() {
        let m = ReducedModel::mss(7.0).unwrap();
        let v = super::super::model::NavalVessel::mss();
        let x = Vector5::new(0.3, -0.05, 0.02, 0.1, 0.2);
        let fx = m.f(&x);
        // 4-DOF with u = U held (surge row discarded; M is block-diagonal in surge)
        let d =
            v.state_derivative(&nalgebra::Vector6::new(7.0, x[0], x[1], x[2], x[3], x[4]), &nalgebra::Vector4::zeros());
        for i in 0..5 {
            assert!((fx[i] - d[i + 1]).abs() < 1e-12 * (1.0 + d[i + 1].abs()), "{i}");
        }
    }
}
