//! Built-in DP environment (used until the wave/wind/current models of `waves`, `wind`,
//! `current`, `disturbance` are wired in behind [`Environment`]):
//!
//! * constant irrotational current `v_c^n = V_c [cos beta_c, sin beta_c]` (eq 2.28, direction
//!   the current flows towards);
//! * slowly varying bias in `n` (eq 4.3) around a mean `b0` (wind-like mean load):
//!   `b = b0 + x_b`, `x_b_dot = -x_b / T_b + w_b` (Gauss-Markov; `T_b = inf` gives the Wiener
//!   process of eq 4.3), `w_b ~ N(0, diag(q_b^2))`; load on the hull `tau_env = R(psi)^T b`;
//! * wave-frequency motion per DOF (eq 4.4), `xi_dot = [0 1; -w0^2 -2 lambda w0] xi + [0; K_w] w`,
//!   `eta_WF = xi_2`, `K_w = 2 lambda w0 sigma`, `w` unit white noise, added to the output by
//!   motion superposition (Fig 2.1). Its stationary variance is `lambda w0 sigma^2`.
//!
//! Both noise-driven processes are discretised exactly over the plant step (Van Loan) and
//! advanced once per step from their own seeded `ChaCha8Rng` streams.
//!
//! Optionally a mean wind load (eqs 2.26-2.27) from [`crate::wind::WindModel`] (helper
//! "weather": Isherwood / Blendermann coefficients) is added to `tau_env`, evaluated with the
//! relative wind of the current state at every RK4 stage (no gusts yet).

use nalgebra::{DMatrix, Matrix2, Matrix3, Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::Environment;
use crate::error::{MarineError, Result, check};
use crate::math::van_loan_q;
use crate::wind::WindModel;

/// Mean wind acting on the hull: coefficient model with the ship's areas, speed, direction.
#[derive(Debug, Clone, PartialEq)]
pub struct WindLoad {
    /// Coefficient model (Isherwood or Blendermann) with the ship's reference areas.
    pub model: WindModel,
    /// Mean wind speed, m/s.
    pub speed: f64,
    /// Direction the wind flows towards (`beta_w`), rad, NED (scenario `direction_deg` is
    /// where it comes from: `beta_w = from + pi`).
    pub beta_w: f64,
    /// Air density, kg/m^3.
    pub rho_a: f64,
}

impl WindLoad {
    /// Surge, sway, yaw wind load (N, N, N m) on a ship with body velocity `u`, `v` and heading
    /// `psi`: relative wind of eq (2.26), loads of eq (2.27) (roll dropped).
    #[inline]
    pub fn tau(&self, u: f64, v: f64, psi: f64) -> Vector3<f64> {
        let (s, c) = (self.beta_w - psi).sin_cos();
        self.tau_rel(u, v, s, c)
    }

    /// [`WindLoad::tau`] with `s = sin(beta_w - psi)` and `c = cos(beta_w - psi)` given.
    #[inline]
    pub fn tau_rel(&self, u: f64, v: f64, s: f64, c: f64) -> Vector3<f64> {
        let u_rw = u - self.speed * c;
        let v_rw = v - self.speed * s;
        let l = self.model.loads_unchecked(self.rho_a, u_rw.hypot(v_rw), -v_rw.atan2(u_rw));
        Vector3::new(l[0], l[1], l[3])
    }
}

/// Parameters of the second-order WF motion model of one DOF (eq 4.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WfDof {
    /// Dominating wave frequency w0, rad/s.
    pub w0: f64,
    /// Relative damping lambda, -.
    pub lambda: f64,
    /// Intensity sigma (m or rad; stationary std of eta_WF is `sigma sqrt(lambda w0)`).
    pub sigma: f64,
}

/// Configuration of [`BasicEnvironment`].
#[derive(Debug, Clone, PartialEq)]
pub struct BasicEnvironmentSpec {
    /// Current speed, m/s.
    pub current_speed: f64,
    /// Direction the current flows towards, rad (from north, clockwise).
    pub current_direction: f64,
    /// Mean bias b0 in `n` (N, N, N m).
    pub bias_mean: Vector3<f64>,
    /// Bias random-walk intensity q_b per DOF (N/sqrt(s), N/sqrt(s), N m/sqrt(s)).
    pub bias_noise: Vector3<f64>,
    /// Bias Gauss-Markov time constant per DOF, s (`f64::INFINITY` = Wiener process, eq 4.3).
    pub bias_time_constant: Vector3<f64>,
    /// WF motion per DOF (surge/north, sway/east, yaw); `sigma = 0` disables a DOF.
    pub wf: [WfDof; 3],
    /// Optional mean wind load.
    pub wind: Option<WindLoad>,
}

impl BasicEnvironmentSpec {
    /// Direction a wind given without one comes from, rad (from north).
    pub const DEFAULT_WIND_DIRECTION_FROM: f64 = 0.0;
    /// Blendermann ship type of a wind given without one.
    pub const DEFAULT_WIND_SHIP_TYPE: crate::wind::ShipType = crate::wind::ShipType::OffshoreSupplyVessel;
}

impl Default for BasicEnvironmentSpec {
    fn default() -> Self {
        let calm = WfDof { w0: 0.8, lambda: 0.1, sigma: 0.0 };
        Self {
            current_speed: 0.0,
            current_direction: 0.0,
            bias_mean: Vector3::zeros(),
            bias_noise: Vector3::zeros(),
            bias_time_constant: Vector3::repeat(f64::INFINITY),
            wf: [calm; 3],
            wind: None,
        }
    }
}

/// Constant current + eq (4.3) bias + eq (4.4) WF motion; see the module documentation.
#[derive(Debug, Clone)]
pub struct BasicEnvironment {
    spec: BasicEnvironmentSpec,
    v_c: Vector2<f64>,
    rng: ChaCha8Rng,
    dt: f64,
    // bias
    x_b: Vector3<f64>,
    b_phi: Vector3<f64>,
    b_std: Vector3<f64>,
    // WF
    xi: [Vector2<f64>; 3],
    wf_ad: [Matrix2<f64>; 3],
    wf_l: [Matrix2<f64>; 3],
    names: Vec<String>,
    /// `(sin, cos)` of the wind direction `beta_w` (0, 1 without wind).
    wind_sc: (f64, f64),
    /// Whether any noise source is on (bias noise or a WF DOF with `sigma > 0`): a calm
    /// environment draws nothing per step (its states stay exactly at zero).
    noisy: bool,
    /// Per WF DOF: `sigma > 0` (an off DOF keeps `xi = 0` exactly and is not propagated).
    wf_on: [bool; 3],
}

/// Largest `2 lambda w0 dt` of a WF DOF discretised by Van Loan's block exponential; beyond it
/// [`wf_discretise`] takes the stationary form.
pub const WF_VAN_LOAN_MAX: f64 = 20.0;

/// `(A_d, Q_d)` of one WF DOF (eq 4.4) over the step `dt` (s). Van Loan's block exponential
/// ([`van_loan_q`]) while `2 lambda w0 dt <= WF_VAN_LOAN_MAX`: every run here (`2 lambda w0 dt`
/// ~1e-2). Beyond, the block's `exp(-A dt)` grows as `exp(2 lambda w0 dt)` and `Q_d` loses that
/// many digits to cancellation (at `w0 = 100` rad/s, `lambda = 5`, `dt = 0.1` s it came out
/// with a negative diagonal), so `Q_d = P - A_d P A_d^T` is used, exact for this stable system,
/// with its stationary covariance `P = diag(K_w^2 / (4 lambda w0^3), K_w^2 / (4 lambda w0))`
/// (`K_w = 2 lambda w0 sigma`) and `A_d = exp(A dt)`, which decays.
pub fn wf_discretise(w: &WfDof, dt: f64) -> Result<(Matrix2<f64>, Matrix2<f64>)> {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w.w0 * w.w0, -2.0 * w.lambda * w.w0]);
    let kw = 2.0 * w.lambda * w.w0 * w.sigma;
    if 2.0 * w.lambda * w.w0 * dt <= WF_VAN_LOAN_MAX {
        let qc = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, kw * kw]);
        let (ad, qd) = van_loan_q(&a, &qc, dt)?;
        return Ok((Matrix2::from_fn(|r, c| ad[(r, c)]), Matrix2::from_fn(|r, c| qd[(r, c)])));
    }
    let ad = crate::math::expm("wf discretisation", &(a * dt))?;
    let ad = Matrix2::from_fn(|r, c| ad[(r, c)]);
    let p2 = kw * kw / (4.0 * w.lambda * w.w0);
    let p = Matrix2::new(p2 / (w.w0 * w.w0), 0.0, 0.0, p2);
    let qd = p - ad * p * ad.transpose();
    let qd = (qd + qd.transpose()) * 0.5;
    if qd.iter().any(|x| !x.is_finite()) {
        return Err(MarineError::numerical("wf discretisation", format!("Q_d not finite: {qd:?}")));
    }
    Ok((ad, qd))
}

impl BasicEnvironmentSpec {
    /// Checks every field (names as `bias.noise[1]`, `wf[0].w0`); what [`BasicEnvironment::new`]
    /// checks besides its step `dt`.
    pub fn validate(&self) -> Result<()> {
        check::non_negative("current.speed", self.current_speed)?;
        check::finite("current.direction", self.current_direction)?;
        check::all_finite("bias.mean", self.bias_mean.as_slice())?;
        for i in 0..3 {
            let q = self.bias_noise[i];
            if !(q.is_finite() && q >= 0.0) {
                // the field name is formatted only on failure (construction runs once per simulation)
                check::non_negative(&format!("bias.noise[{i}]"), q)?;
            }
            let tb = self.bias_time_constant[i];
            if tb.is_nan() || tb <= 0.0 {
                return Err(MarineError::config(
                    format!("bias.time_constant[{i}]"),
                    tb,
                    "a time constant > 0 s (inf = Wiener)",
                ));
            }
        }
        if let Some(w) = &self.wind {
            check::non_negative("wind.speed", w.speed)?;
            check::finite("wind.direction", w.beta_w)?;
            check::positive("wind.rho_a", w.rho_a)?;
        }
        for (i, w) in self.wf.iter().enumerate() {
            if !(w.w0.is_finite() && w.w0 > 0.0 && w.w0 <= crate::caps::MAX_WAVE_FREQUENCY) {
                check::positive(&format!("wf[{i}].w0"), w.w0)?;
                return Err(MarineError::config(
                    format!("wf[{i}].w0"),
                    w.w0,
                    format!("a frequency <= {} rad/s (caps::MAX_WAVE_FREQUENCY)", crate::caps::MAX_WAVE_FREQUENCY),
                ));
            }
            if !(w.lambda.is_finite() && w.lambda > 0.0) {
                check::positive(&format!("wf[{i}].lambda"), w.lambda)?;
            }
            if !(w.sigma.is_finite() && w.sigma >= 0.0) {
                check::non_negative(&format!("wf[{i}].sigma"), w.sigma)?;
            }
        }
        Ok(())
    }
}

impl BasicEnvironment {
    /// Builds the environment for plant step `dt` (s), noise from `seed` on stream `stream`
    /// (the spec checked by [`BasicEnvironmentSpec::validate`]).
    pub fn new(spec: BasicEnvironmentSpec, dt: f64, seed: u64, stream: u64) -> Result<Self> {
        check::positive("dt", dt)?;
        spec.validate()?;
        let mut b_phi = Vector3::zeros();
        let mut b_std = Vector3::zeros();
        for i in 0..3 {
            let (q, tb) = (spec.bias_noise[i], spec.bias_time_constant[i]);
            if tb.is_infinite() {
                b_phi[i] = 1.0;
                b_std[i] = q * dt.sqrt();
            } else {
                b_phi[i] = (-dt / tb).exp();
                b_std[i] = q * (0.5 * tb * -(-2.0 * dt / tb).exp_m1()).sqrt();
            }
        }
        let mut wf_ad = [Matrix2::zeros(); 3];
        let mut wf_l = [Matrix2::zeros(); 3];
        for (i, w) in spec.wf.iter().enumerate() {
            if w.sigma == 0.0 {
                // off: xi stays 0 (it starts at 0 and has no input), so no discretisation
                continue;
            }
            let named = || {
                format!(
                    "environment.wf[{i}] (w0 = {} rad/s, lambda = {}, sigma = {}, dt = {dt} s)",
                    w.w0, w.lambda, w.sigma
                )
            };
            let (ad, q2) = wf_discretise(w, dt).map_err(|e| e.context(&named()))?;
            wf_ad[i] = ad;
            wf_l[i] = q2.cholesky().map(|c| c.l()).ok_or_else(|| {
                MarineError::numerical(named(), format!("discrete WF covariance not positive definite: {q2:?}"))
            })?;
        }
        let wf_on = [0, 1, 2].map(|i| spec.wf[i].sigma > 0.0);
        let noisy = b_std.iter().any(|&s| s != 0.0) || wf_on.iter().any(|&on| on);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        let (s, c) = spec.current_direction.sin_cos();
        let v_c = Vector2::new(c, s) * spec.current_speed;
        let names = ["bias_north", "bias_east", "bias_yaw"].iter().map(|s| (*s).to_owned()).collect();
        Ok(Self {
            v_c,
            rng,
            dt,
            x_b: Vector3::zeros(),
            b_phi,
            b_std,
            xi: [Vector2::zeros(); 3],
            wf_ad,
            wf_l,
            names,
            wind_sc: spec.wind.as_ref().map_or((0.0, 1.0), |w| w.beta_w.sin_cos()),
            noisy,
            wf_on,
            spec,
        })
    }

    /// The configuration.
    pub fn spec(&self) -> &BasicEnvironmentSpec {
        &self.spec
    }

    /// Current bias b in `n` (N, N, N m).
    pub fn bias(&self) -> Vector3<f64> {
        self.spec.bias_mean + self.x_b
    }
}

impl Environment for BasicEnvironment {
    fn advance(&mut self, _t: f64, dt: f64) -> Result<()> {
        if (dt - self.dt).abs() > 1e-12 * self.dt {
            return Err(MarineError::config("environment.dt", dt, format!("the step {} s it was built for", self.dt)));
        }
        if !self.noisy {
            // calm: x_b and xi are exactly 0 and stay so (no input); nothing to draw
            return Ok(());
        }
        // the draw sequence is fixed (3 bias + 6 WF per step) whatever is switched off, so the
        // realisation of one source does not depend on whether another is on
        for i in 0..3 {
            let z: f64 = self.rng.sample(StandardNormal);
            self.x_b[i] = self.b_phi[i] * self.x_b[i] + self.b_std[i] * z;
        }
        for i in 0..3 {
            let z = Vector2::new(self.rng.sample(StandardNormal), self.rng.sample(StandardNormal));
            if self.wf_on[i] {
                self.xi[i] = self.wf_ad[i] * self.xi[i] + self.wf_l[i] * z;
            }
        }
        Ok(())
    }

    fn tau_env(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = eta[2].sin_cos();
        self.tau_env_exact_sc(t, eta, nu, s, c)
    }

    /// `R(psi)^T b` with `R` built from the given `sin`/`cos` exactly as `math::rot_z` builds it
    /// from `psi.sin_cos()` (same products, so the same bits as `tau_env`).
    fn tau_env_exact_sc(&self, _t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let b = r.transpose() * self.bias();
        match &self.spec.wind {
            Some(w) => b + w.tau(nu[0], nu[1], eta[2]),
            None => b,
        }
    }

    /// `sin(beta_w - psi)`, `cos(beta_w - psi)` from the stored `sin`/`cos` of `beta_w` and the
    /// given ones of `psi` (angle-difference formulas): no trigonometric call per stage.
    fn tau_env_sc(&self, _t: f64, _eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        let bn = self.bias();
        let b = Vector3::new(c * bn[0] + s * bn[1], -s * bn[0] + c * bn[1], bn[2]);
        match &self.spec.wind {
            Some(w) => {
                let (sb, cb) = self.wind_sc;
                b + w.tau_rel(nu[0], nu[1], sb * c - cb * s, cb * c + sb * s)
            }
            None => b,
        }
    }

    fn current_n(&self, _t: f64) -> Vector2<f64> {
        self.v_c
    }

    fn loads_zero(&self) -> bool {
        // no bias (mean 0, no noise: x_b stays 0), no wind, no current
        self.spec.bias_mean == Vector3::zeros()
            && self.b_std.iter().all(|&s| s == 0.0)
            && self.spec.wind.is_none()
            && self.v_c[0] == 0.0
            && self.v_c[1] == 0.0
    }

    fn motion_wf(&self, _t: f64) -> Vector3<f64> {
        Vector3::new(self.xi[0][1], self.xi[1][1], self.xi[2][1])
    }

    fn log_names(&self) -> &[String] {
        &self.names
    }

    fn log(&self, out: &mut [f64]) {
        let b = self.bias();
        out[..3].copy_from_slice(b.as_slice());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rot_z;
    use crate::wind::{Blendermann, ShipType};
    use approx::assert_relative_eq;

    #[test]
    fn wf_discretisation_is_one_map_on_both_sides_of_the_van_loan_limit() {
        // 2 lambda w0 dt just above WF_VAN_LOAN_MAX: Van Loan still holds ~8 digits there, and the
        // stationary form must give the same (A_d, Q_d)
        let w = WfDof { w0: 100.0, lambda: 5.0, sigma: 1.3 };
        let dt = 1.01 * WF_VAN_LOAN_MAX / (2.0 * w.lambda * w.w0);
        let (ad_s, qd_s) = wf_discretise(&w, dt).unwrap();
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w.w0 * w.w0, -2.0 * w.lambda * w.w0]);
        let kw = 2.0 * w.lambda * w.w0 * w.sigma;
        let (ad_v, qd_v) = van_loan_q(&a, &DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, kw * kw]), dt).unwrap();
        for r in 0..2 {
            for c in 0..2 {
                assert!((ad_s[(r, c)] - ad_v[(r, c)]).abs() <= 1e-9 * ad_v.amax(), "A_d ({r}, {c})");
                assert!((qd_s[(r, c)] - qd_v[(r, c)]).abs() <= 1e-6 * qd_v.amax(), "Q_d ({r}, {c})");
            }
        }
        // far beyond (Van Loan: Q_d with a negative diagonal at dt = 0.1 s, not finite at 1 s): the
        // environment builds, and Q_d is the integral int_0^dt exp(A s) Qc exp(A^T s) ds, here by
        // composite Simpson with panels of 2.5e-5 s (0.025 of the fast mode's 1 / 990 s; error ~1e-9)
        let a2 = Matrix2::new(0.0, 1.0, -w.w0 * w.w0, -2.0 * w.lambda * w.w0);
        let qc = Matrix2::new(0.0, 0.0, 0.0, kw * kw);
        for dt in [0.1, 1.0] {
            let mut spec = BasicEnvironmentSpec::default();
            spec.wf[1] = w;
            assert!(BasicEnvironment::new(spec, dt, 1, 10).is_ok(), "dt = {dt}");
            let (_, qd) = wf_discretise(&w, dt).unwrap();
            let n = (40_000.0 * dt).round() as usize;
            let h = dt / n as f64;
            let mut q = Matrix2::zeros();
            for k in 0..=n {
                let e = (a2 * (k as f64 * h)).exp();
                let wk = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                q += e * qc * e.transpose() * (wk * h / 3.0);
            }
            for r in 0..2 {
                for c in 0..2 {
                    assert!((qd[(r, c)] - q[(r, c)]).abs() <= 1e-7 * q.amax(), "dt = {dt}: {qd:?} vs {q:?}");
                }
            }
        }
        // fields are checked before any discretisation, and name the DOF
        let mut spec = BasicEnvironmentSpec::default();
        spec.wf[2] = WfDof { w0: 7025.0, lambda: 0.1, sigma: 1.0 };
        let e = spec.validate().unwrap_err().to_string();
        assert!(e.contains("wf[2].w0") && e.contains("100 rad/s"), "{e}");
    }

    #[test]
    fn wind_load_equals_weather_model_on_ship() {
        let model = WindModel::Blendermann(
            Blendermann::new(ShipType::OffshoreSupplyVessel.params(), 300.0, 900.0, 76.2, 7.0, 5.0).unwrap(),
        );
        let w = WindLoad { model: model.clone(), speed: 12.0, beta_w: 2.0, rho_a: 1.225 };
        let spec = BasicEnvironmentSpec { bias_mean: Vector3::new(1e4, 2e4, 3e5), wind: Some(w), ..Default::default() };
        let env = BasicEnvironment::new(spec, 0.1, 1, 10).unwrap();
        let eta = Vector3::new(1.0, 2.0, 0.4);
        let nu = Vector3::new(0.3, -0.2, 0.01);
        let l = model.loads_on_ship(1.225, nu[0], nu[1], eta[2], 12.0, 2.0).unwrap();
        let expected = rot_z(eta[2]).transpose() * Vector3::new(1e4, 2e4, 3e5) + Vector3::new(l[0], l[1], l[3]);
        assert_relative_eq!(env.tau_env(0.0, &eta, &nu), expected, max_relative = 1e-14);
    }

    #[test]
    fn calm_environment_draws_nothing_and_off_dofs_stay_at_zero() {
        // calm: advancing leaves the random stream where it was (the next draw is the first one)
        let mut calm = BasicEnvironment::new(BasicEnvironmentSpec::default(), 0.1, 4, 10).unwrap();
        let mut fresh = calm.rng.clone();
        for _ in 0..10 {
            calm.advance(0.0, 0.1).unwrap();
        }
        let (a, b): (f64, f64) = (calm.rng.sample(StandardNormal), fresh.sample(StandardNormal));
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(calm.motion_wf(0.0), Vector3::zeros());
        // one WF DOF on: the other two stay exactly 0, the draws are consumed (9 per step)
        let spec = BasicEnvironmentSpec {
            wf: [
                WfDof { w0: 0.8, lambda: 0.1, sigma: 0.0 },
                WfDof { w0: 0.8, lambda: 0.1, sigma: 1.0 },
                WfDof { w0: 0.8, lambda: 0.1, sigma: 0.0 },
            ],
            ..Default::default()
        };
        let mut env = BasicEnvironment::new(spec, 0.1, 4, 10).unwrap();
        let mut rng = env.rng.clone();
        for _ in 0..10 {
            env.advance(0.0, 0.1).unwrap();
        }
        let wf = env.motion_wf(0.0);
        assert!(wf[0] == 0.0 && wf[2] == 0.0 && wf[1] != 0.0, "{wf}");
        for _ in 0..90 {
            let _: f64 = rng.sample(StandardNormal);
        }
        let (a, b): (f64, f64) = (env.rng.sample(StandardNormal), rng.sample(StandardNormal));
        assert_eq!(a.to_bits(), b.to_bits());
    }

    #[test]
    fn shared_sin_cos_gives_the_same_load() {
        // tau_env_sc (angle-difference formulas from sin/cos of psi) equals tau_env at any heading
        let model = WindModel::Blendermann(
            Blendermann::new(ShipType::OffshoreSupplyVessel.params(), 300.0, 900.0, 76.2, 7.0, 5.0).unwrap(),
        );
        let w = WindLoad { model, speed: 15.0, beta_w: -2.3, rho_a: 1.225 };
        let spec =
            BasicEnvironmentSpec { bias_mean: Vector3::new(-4e4, 2e4, 3e5), wind: Some(w), ..Default::default() };
        let env = BasicEnvironment::new(spec, 0.1, 1, 10).unwrap();
        for k in 0..64 {
            let psi = -7.0 + 0.23 * f64::from(k);
            let eta = Vector3::new(1.0, 2.0, psi);
            let nu = Vector3::new(0.3 - 0.01 * f64::from(k), -0.2, 0.01);
            let (s, c) = psi.sin_cos();
            let a = env.tau_env(0.0, &eta, &nu);
            let b = env.tau_env_sc(0.0, &eta, &nu, s, c);
            assert_relative_eq!(a, b, epsilon = 1e-9 * a.amax(), max_relative = 1e-12);
        }
    }
}
