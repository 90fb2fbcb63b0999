//! Residual generators of Sec 4.5.2: parity space (eqs 4.55-4.58) and Luenberger observer
//! (eqs 4.59-4.61), for the linear low-speed model `M nu_dot + D nu = T_bar (u + f)` (eq 4.55, y = nu).
//!
//! Both are exact discrete-time realisations at the sample time `h` for thrust commands held
//! constant over each sample interval (zero-order hold, the way a digital DP controller applies
//! them). With `Phi = exp(A h)`, `W = int_0^h exp(A s) ds` (Van Loan, [`crate::math::zoh`]),
//! `A = -M^-1 D`, the sampled plant is exactly `y_{k+1} = Phi y_k + W M^-1 T_bar (u_k + f_k)`.

use nalgebra::{DMatrix, Matrix3, SMatrix, Vector3};

use super::config::{N_THR, TBar, Thrust};
use crate::error::{MarineError, Result, check};

/// Sampled model matrices `(Phi, W)` of `nu_dot = -M^-1 D nu + M^-1 tau` at step `h`.
#[allow(non_snake_case)]
fn sampled_model(M: &Matrix3<f64>, D: &Matrix3<f64>, h: f64) -> Result<(Matrix3<f64>, Matrix3<f64>, Matrix3<f64>)> {
    check::all_finite("fdi.M", M.as_slice())?;
    check::all_finite("fdi.D", D.as_slice())?;
    check::positive("fdi.h", h)?;
    let m_inv = M.try_inverse().ok_or_else(|| {
        MarineError::config("fdi.M", format!("det(M) = {:e}", M.determinant()), "an invertible 3x3 mass matrix")
    })?;
    let a = -m_inv * D;
    let (phi, w) = crate::math::zoh(&DMatrix::from_column_slice(3, 3, a.as_slice()), &DMatrix::identity(3, 3), h)?;
    Ok((Matrix3::from_column_slice(phi.as_slice()), Matrix3::from_column_slice(w.as_slice()), m_inv))
}

fn check_sample(nu_meas: &Vector3<f64>, u_cmd: &Thrust) -> Result<()> {
    check::all_finite("fdi.nu_meas", nu_meas.as_slice())?;
    check::all_finite("fdi.u_cmd", u_cmd.as_slice())
}

/// Parity-space residual `r_psa = ((M s + D) y - T_bar u) / (s + a)` (eqs 4.56-4.58, Q = M),
/// force units (N, N, N m), realised without differentiation and exactly at the samples.
///
/// Continuous realisation (spec §5): `z_dot = -a z + (a M - D) y + T_bar u`, `r = M y - z`, so that
/// `r_dot = -a r + T_bar f` and `r = T_bar f / (s + a)` independently of the initial state.
/// Discrete realisation used here (exact for ZOH thrust and faults constant over a sample):
///
/// ```text
/// eps_k = M W^-1 (y_k - Phi y_{k-1}) - T_bar u_{k-1}          (= T_bar f_{k-1} exactly)
/// r_k   = e^{-a h} r_{k-1} + ((1 - e^{-a h}) / a) eps_k,       r_0 = 0
/// ```
///
/// so `r_k` equals the continuous `T_bar f / (s + a)` at `t_k` for piecewise-constant f, and the
/// dependency pattern is exactly the zero pattern of `T_bar` (Table 4.3). The equivalent state form
/// `z_k = K y_k - r_k`, `K = ((1 - e^{-ah})/a) M W^-1`, tends to the continuous one as h -> 0.
#[derive(Debug, Clone)]
pub struct ParityResidual {
    a: f64,
    decay: f64,
    k_y: Matrix3<f64>,
    k_phi: Matrix3<f64>,
    beta_t: TBar,
    r: Vector3<f64>,
    y_prev: Vector3<f64>,
    u_prev: Thrust,
    started: bool,
}

impl ParityResidual {
    /// Builds the generator for mass `M` (kg, kg m, kg m^2), damping `D`, configuration `T_bar`,
    /// filter pole `a` > 0 (rad/s) and sample time `h` > 0 (s).
    #[allow(non_snake_case)]
    pub fn new(M: &Matrix3<f64>, D: &Matrix3<f64>, t_bar: &TBar, a: f64, h: f64) -> Result<Self> {
        check::positive("parity.a", a)?;
        check::all_finite("parity.t_bar", t_bar.as_slice())?;
        let (phi, w, _) = sampled_model(M, D, h)?;
        let w_inv = w.try_inverse().ok_or_else(|| {
            MarineError::numerical("parity.new", format!("W = int exp(A s) ds is singular (det {:e})", w.determinant()))
        })?;
        let decay = (-a * h).exp();
        let beta = -(-a * h).exp_m1() / a;
        let k_y = M * w_inv * beta;
        Ok(Self {
            a,
            decay,
            k_y,
            k_phi: k_y * phi,
            beta_t: t_bar * beta,
            r: Vector3::zeros(),
            y_prev: Vector3::zeros(),
            u_prev: Thrust::zeros(),
            started: false,
        })
    }

    /// One sample: measured `nu_meas` = y_k (m/s, m/s, rad/s) and the thrust command `u_cmd` (N)
    /// held over `[t_k, t_{k+1})`; returns r_k (N, N, N m). The first call initialises (r_0 = 0).
    pub fn step(&mut self, nu_meas: &Vector3<f64>, u_cmd: &Thrust) -> Result<Vector3<f64>> {
        check_sample(nu_meas, u_cmd)?;
        if self.started {
            self.r = self.r * self.decay + self.k_y * nu_meas - self.k_phi * self.y_prev - self.beta_t * self.u_prev;
        } else {
            self.r = Vector3::zeros();
            self.started = true;
        }
        self.y_prev = *nu_meas;
        self.u_prev = *u_cmd;
        Ok(self.r)
    }

    /// Last residual r_k.
    pub fn residual(&self) -> Vector3<f64> {
        self.r
    }

    /// Filter pole a (rad/s).
    pub fn pole(&self) -> f64 {
        self.a
    }

    /// Forgets the state: the next `step` re-initialises.
    pub fn reset(&mut self) {
        self.started = false;
        self.r = Vector3::zeros();
    }
}

/// Luenberger-observer residual `r_Lue = y - nu_hat` (eqs 4.59-4.61), units of nu.
///
/// Continuous observer (eq 4.59): `nu_hat_dot = (A - G_L) nu_hat + B u + G_L y`, `A = -M^-1 D`,
/// `B = M^-1 T_bar`, with the placement `G_L = A + diag(lambda)` so that `A - G_L = -diag(lambda)`
/// (full-state measurement C = I makes any placement a diagonal choice); then
/// `r_dot = -diag(lambda) r + M^-1 T_bar f`. Discrete realisation (exact ZOH image):
///
/// ```text
/// r_k = y_k - nu_hat_k
/// nu_hat_{k+1} = Phi nu_hat_k + W M^-1 T_bar u_k + L r_k,     L = Phi - diag(exp(-lambda h))
/// ```
///
/// giving `r_{k+1} = diag(exp(-lambda h)) r_k + W M^-1 T_bar f_k` (eigenvalues of `Phi - L` are
/// `exp(-lambda_i h)`, the images of the continuous poles). `nu_hat_0 = y_0`. This is the discrete
/// observer of the sampled plant: its steady fault response `(I - e^{-lambda h})^-1 W M^-1 T_bar f`
/// differs from the continuous `diag(lambda)^-1 M^-1 T_bar f` by O(h) (about 1-2 % at h = 0.1 s).
#[derive(Debug, Clone)]
pub struct LuenbergerResidual {
    phi: Matrix3<f64>,
    gamma: SMatrix<f64, 3, N_THR>,
    l: Matrix3<f64>,
    nu_hat: Vector3<f64>,
    r: Vector3<f64>,
    started: bool,
}

impl LuenbergerResidual {
    /// Builds the observer with continuous poles `-lambda_i` (lambda_i > 0, rad/s) at sample time h (s).
    #[allow(non_snake_case)]
    pub fn new(M: &Matrix3<f64>, D: &Matrix3<f64>, t_bar: &TBar, lambda: &[f64; 3], h: f64) -> Result<Self> {
        for (i, &l) in lambda.iter().enumerate() {
            check::positive(&format!("luenberger.lambda[{i}]"), l)?;
        }
        check::all_finite("luenberger.t_bar", t_bar.as_slice())?;
        let (phi, w, m_inv) = sampled_model(M, D, h)?;
        let target = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| (-lambda[i] * h).exp()));
        Ok(Self {
            phi,
            gamma: w * m_inv * t_bar,
            l: phi - target,
            nu_hat: Vector3::zeros(),
            r: Vector3::zeros(),
            started: false,
        })
    }

    /// Continuous observer gain `G_L = A + diag(lambda)` of eq (4.59) (1/s), for reference.
    #[allow(non_snake_case)]
    pub fn continuous_gain(M: &Matrix3<f64>, D: &Matrix3<f64>, lambda: &[f64; 3]) -> Result<Matrix3<f64>> {
        let m_inv =
            M.try_inverse().ok_or_else(|| MarineError::config("fdi.M", "singular", "an invertible mass matrix"))?;
        Ok(-m_inv * D + Matrix3::from_diagonal(&Vector3::new(lambda[0], lambda[1], lambda[2])))
    }

    /// Steady residual per newton of constant fault (3 x 6):
    /// `(I - diag(exp(-lambda h)))^-1 W M^-1 T_bar`, from `r_{k+1} = diag(exp(-lambda h)) r_k + W M^-1 T_bar f`.
    pub fn steady_gain(&self) -> SMatrix<f64, 3, N_THR> {
        let decay = self.phi - self.l;
        let mut g = self.gamma;
        for r in 0..3 {
            let s = 1.0 - decay[(r, r)];
            for i in 0..N_THR {
                g[(r, i)] /= s;
            }
        }
        g
    }

    /// One sample: returns r_k = y_k - nu_hat_k and advances nu_hat with the command u_k (N).
    pub fn step(&mut self, nu_meas: &Vector3<f64>, u_cmd: &Thrust) -> Result<Vector3<f64>> {
        check_sample(nu_meas, u_cmd)?;
        if !self.started {
            self.nu_hat = *nu_meas;
            self.started = true;
        }
        self.r = nu_meas - self.nu_hat;
        self.nu_hat = self.phi * self.nu_hat + self.gamma * u_cmd + self.l * self.r;
        Ok(self.r)
    }

    /// Last residual (units of nu).
    pub fn residual(&self) -> Vector3<f64> {
        self.r
    }

    /// Forgets the state: the next `step` re-initialises with nu_hat = y.
    pub fn reset(&mut self) {
        self.started = false;
        self.r = Vector3::zeros();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::config::supply_six_thrusters;

    #[allow(non_snake_case)]
    pub(crate) fn supply_md() -> (Matrix3<f64>, Matrix3<f64>) {
        let M = Matrix3::new(6764400.0, 0.0, 0.0, 0.0, 11341200.0, -34015680.0, 0.0, -34015679.99999999, 4452378192.0);
        let D = Matrix3::new(
            77071.05342208936,
            0.0,
            0.0,
            0.0,
            254678.92792830087,
            -2034159.13289005,
            0.0,
            -672584.8745846135,
            385007267.6231962,
        );
        (M, D)
    }

    /// Independent plant: explicit RK4 with 200 sub-steps per sample (not the ZOH matrices).
    #[allow(non_snake_case)]
    fn plant_step(M: &Matrix3<f64>, D: &Matrix3<f64>, nu: &Vector3<f64>, tau: &Vector3<f64>, h: f64) -> Vector3<f64> {
        let mi = M.try_inverse().unwrap();
        let f = |x: &Vector3<f64>| mi * (tau - D * x);
        let n = 200;
        let dt = h / f64::from(n);
        let mut x = *nu;
        for _ in 0..n {
            let k1 = f(&x);
            let k2 = f(&(x + k1 * (dt / 2.0)));
            let k3 = f(&(x + k2 * (dt / 2.0)));
            let k4 = f(&(x + k3 * dt));
            x += (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        }
        x
    }

    #[test]
    #[allow(non_snake_case)]
    fn parity_residual_is_tbar_f_over_s_plus_a() {
        let (M, D) = supply_md();
        let cfg = supply_six_thrusters();
        let (a, h) = (0.5, 0.1);
        let mut pr = ParityResidual::new(&M, &D, &cfg.t_bar, a, h).unwrap();
        let mut nu = Vector3::new(0.3, -0.1, 0.002);
        let mut f = Thrust::zeros();
        let k_f = 50;
        for k in 0..150 {
            let u = Thrust::from_fn(|i, _| 5e4 * ((0.05 * f64::from(k) + i as f64).sin()));
            if k == k_f {
                f[4] = -3e4;
            }
            let r = pr.step(&nu, &u).unwrap();
            // closed form: r(t) = T_bar f (1 - exp(-a (t - t_f))) / a for t >= t_f
            let t = f64::from(k - k_f) * h;
            let expect = if k > k_f { cfg.t_bar * f * ((1.0 - (-a * t).exp()) / a) } else { Vector3::zeros() };
            let scale = (cfg.t_bar * Thrust::from_element(3e4)).norm() / a;
            assert!((r - expect).norm() < 1e-7 * scale, "k {k}: {r} vs {expect}");
            nu = plant_step(&M, &D, &nu, &(cfg.t_bar * (u + f)), h);
        }
    }

    #[test]
    #[allow(non_snake_case)]
    fn luenberger_residual_decays_with_the_placed_poles() {
        let (M, D) = supply_md();
        let cfg = supply_six_thrusters();
        let lam = [0.2, 0.3, 0.4];
        let h = 0.1;
        let mut lo = LuenbergerResidual::new(&M, &D, &cfg.t_bar, &lam, h).unwrap();
        let nu0 = Vector3::new(0.3, -0.1, 0.002);
        let u = Thrust::from_element(1e4);
        // start the observer with an error e0: then r_k = exp(-lambda k h) e0 exactly
        lo.step(&nu0, &u).unwrap();
        let mut nu = plant_step(&M, &D, &nu0, &(cfg.t_bar * u), h);
        let e0 = Vector3::new(0.01, -0.02, 0.001);
        lo.nu_hat -= e0;
        for k in 1..60 {
            let r = lo.step(&nu, &u).unwrap();
            let expect = Vector3::from_fn(|i, _| e0[i] * (-lam[i] * f64::from(k - 1) * h).exp());
            assert!((r - expect).norm() < 1e-9, "k {k}: {r} vs {expect}");
            nu = plant_step(&M, &D, &nu, &(cfg.t_bar * u), h);
        }
        // continuous gain places A - G_L = -diag(lambda)
        let g = LuenbergerResidual::continuous_gain(&M, &D, &lam).unwrap();
        let a = -M.try_inverse().unwrap() * D;
        assert!((a - g + Matrix3::from_diagonal(&Vector3::new(0.2, 0.3, 0.4))).norm() < 1e-15);
    }

    #[test]
    #[allow(non_snake_case)]
    fn bad_inputs_are_config_errors() {
        let (M, D) = supply_md();
        let t = supply_six_thrusters().t_bar;
        assert!(ParityResidual::new(&M, &D, &t, -1.0, 0.1).is_err());
        assert!(ParityResidual::new(&Matrix3::zeros(), &D, &t, 1.0, 0.1).is_err());
        assert!(LuenbergerResidual::new(&M, &D, &t, &[0.1, 0.0, 0.1], 0.1).is_err());
        let mut p = ParityResidual::new(&M, &D, &t, 1.0, 0.1).unwrap();
        let e = p.step(&Vector3::new(f64::NAN, 0.0, 0.0), &Thrust::zeros()).unwrap_err();
        assert!(e.to_string().contains("nu_meas[0]"), "{e}");
    }
}
