//! Time-domain rudder-roll-damping evaluation on the nonlinear naval vessel (thesis Sec 3.1.8,
//! Table 3.2, Fig 3.8).
//!
//! Set-up (choices where the thesis is silent are marked `[ASSUMED]`):
//! * Vessel: [`NavalVessel`] (4-DOF, MSS data) at `U` (15 kn), surge held by a constant thrust
//!   `X = -X_hyd(U)` that balances the calm-water resistance at `U` `[ASSUMED]`.
//! * Waves: roll by **motion superposition** (thesis Fig 2.1): the wave-induced roll of the 1-DOF
//!   seakeeping model, eq (3.19) with the RAO per unit slope of eq (3.16),
//!   `phi_w(t) = sum_i |R(w_e,i)| k_i a_i cos(w_e,i t + arg R_i + eps_i)`, `k_i = omega_i^2/g`,
//!   `a_i = sqrt(2 S_MPM(omega_i) d omega)`, is added to the roll of the vessel's response to the
//!   rudder: `phi = phi_ship + phi_w`, `p = p_ship + phi_w'`. Hence the open-loop roll equals the
//!   seakeeping model's (same RMS, Fig 3.4), and the rudder acts on the nonlinear 4-DOF dynamics
//!   (rudder saturation, cross-coupling, nonlinear damping). The wave does not disturb sway/yaw.
//!   Components: `n` frequencies, one uniformly drawn in each of `n` equal bins of
//!   `[omega_min, omega_max]` (avoids the periodicity of a regular grid), phases `U[0, 2 pi)`, both
//!   from `ChaCha8Rng::seed_from_u64(seed)`.
//! * Controller: a [`DiscreteLti`] fed the measured total roll rate `p` (rad/s; or the roll
//!   angle, [`Feedback::Angle`], for designs without a rate form such as the LQG) each `ts`
//!   (zero-order hold on its output): rudder command `delta_rrd`.
//! * Heading autopilot [ASSUMED, the thesis uses one without giving it]: PD on the heading
//!   `delta_ap = k_p (psi - psi_ref) + k_d r` (positive rudder gives a negative yaw moment on this
//!   vessel, `x_r < 0`), sampled with the RRD controller; the rudder command is
//!   `delta_c = delta_ap + delta_rrd`.
//! * Rudder: [`RudderMachinery`] (40 deg, 20 deg/s, lag 0.1 s by default; the thesis gives no limits
//!   for the RRD case, those of Sec 3.2.8 are used `[ASSUMED]`), stepped with the vessel (RK4, step
//!   `h`) so the limits hold at every integration step.
//!
//! Roll reduction (Sec 3.1.8): `RR = 100 (1 - rms(phi_cl) / rms(phi_ol))`, the open loop being the
//! same seed with the autopilot only.

use nalgebra::{Vector4, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::G;
use crate::error::{MarineError, Result, check};
use crate::naval::{NavalVessel, RudderMachinery};
use crate::rrd::DiscreteLti;
use crate::seakeeping::{encounter_frequency, roll_rao};
use crate::waves::Spectrum;

/// Measurement fed to the RRD controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feedback {
    /// Total roll rate `p_ship + phi_w'` (rad/s): the IMC / Opt-RRD designs (`C_phi(s)/s`).
    Rate,
    /// Total roll angle `phi_ship + phi_w` (rad): designs without a rate form (LQG).
    Angle,
}

impl Feedback {
    /// Parses `"rate"` or `"angle"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "rate" => Ok(Self::Rate),
            "angle" => Ok(Self::Angle),
            other => Err(MarineError::config("rrd_eval.feedback", other, "'rate' or 'angle'")),
        }
    }
}

/// Settings of one time-domain run (SI units, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct RrdEvalConfig {
    /// Forward speed `U` (m/s); default 15 kn.
    pub speed: f64,
    /// Significant wave height (m); default 1 m (slight sea, Fig 3.4).
    pub hs: f64,
    /// Mean wave period `T1` (s); default 7.5 s.
    pub t1: f64,
    /// Encounter angle `chi` (rad; 0 following, pi/2 beam, pi head seas).
    pub chi: f64,
    /// Seakeeping roll natural frequency `w0` (rad/s) of the wave-roll model; default 0.95718
    /// (hull-data estimate of Sec 3.1.2).
    pub w0: f64,
    /// Seakeeping roll damping ratio; default 0.122 (Table 3.1, 15 kn).
    pub zeta: f64,
    /// Number of wave components; default 400.
    pub n_components: usize,
    /// Wave-frequency range of the components (rad/s); default `[0.2, 3.0]`.
    pub omega_range: (f64, f64),
    /// Simulated duration (s); default 600 s.
    pub duration: f64,
    /// Integration step `h` (s); default 0.02 s. `ts` must be an integer multiple of it.
    pub h: f64,
    /// Controller sampling time (s); default 0.1 s.
    pub ts: f64,
    /// Autopilot proportional gain `k_p` (rad/rad); default 1.0.
    pub autopilot_kp: f64,
    /// Autopilot derivative gain `k_d` (s); default 10.0.
    pub autopilot_kd: f64,
    /// Rudder machinery (angle, rate limits, lag).
    pub machinery: RudderMachinery,
    /// Measurement fed to the controller (default roll rate).
    pub feedback: Feedback,
    /// Seed of the wave frequencies and phases.
    pub seed: u64,
}

impl Default for RrdEvalConfig {
    fn default() -> Self {
        Self {
            speed: 15.0 * 1852.0 / 3600.0,
            hs: 1.0,
            t1: 7.5,
            chi: std::f64::consts::FRAC_PI_2,
            w0: 0.95718,
            zeta: 0.122,
            n_components: 400,
            omega_range: (0.2, 3.0),
            duration: 600.0,
            h: 0.02,
            ts: 0.1,
            autopilot_kp: 1.0,
            autopilot_kd: 10.0,
            machinery: RudderMachinery::default(),
            feedback: Feedback::Rate,
            seed: 0,
        }
    }
}

impl RrdEvalConfig {
    fn validate(&self) -> Result<usize> {
        check::positive("rrd_eval.speed", self.speed)?;
        check::positive("rrd_eval.hs", self.hs)?;
        check::positive("rrd_eval.t1", self.t1)?;
        check::finite("rrd_eval.chi", self.chi)?;
        check::positive("rrd_eval.w0", self.w0)?;
        check::in_range("rrd_eval.zeta", self.zeta, 0.0, 1.0)?;
        crate::caps::count("rrd_eval.n_components", self.n_components, crate::caps::MAX_COMPONENTS)?;
        check::positive("rrd_eval.omega_range[0]", self.omega_range.0)?;
        if !(self.omega_range.1.is_finite() && self.omega_range.1 > self.omega_range.0) {
            return Err(MarineError::config(
                "rrd_eval.omega_range[1]",
                self.omega_range.1,
                format!("finite and > omega_range[0] = {}", self.omega_range.0),
            ));
        }
        check::positive("rrd_eval.duration", self.duration)?;
        check::positive("rrd_eval.h", self.h)?;
        check::positive("rrd_eval.ts", self.ts)?;
        let ratio = self.ts / self.h;
        let sub = ratio.round();
        if sub < 1.0 || (ratio - sub).abs() > 1e-9 * ratio {
            return Err(MarineError::config("rrd_eval.ts", self.ts, format!("an integer multiple of h = {}", self.h)));
        }
        check::finite("rrd_eval.autopilot_kp", self.autopilot_kp)?;
        check::finite("rrd_eval.autopilot_kd", self.autopilot_kd)?;
        RudderMachinery::new(self.machinery.max_angle, self.machinery.max_rate, self.machinery.time_constant)?;
        if self.duration / self.h > 1e8 {
            return Err(MarineError::config("rrd_eval.duration", self.duration, "duration / h <= 1e8"));
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(sub as usize)
    }
}

/// Wave-induced roll of eq (3.19) at constant heading and speed, with its time derivative.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveRoll {
    /// Roll amplitudes `|R_i| k_i a_i` (rad).
    amp: Vec<f64>,
    /// Encounter frequencies `w_e,i` (rad/s, signed).
    we: Vec<f64>,
    /// Phases `arg R_i + eps_i` (rad).
    phase: Vec<f64>,
}

impl WaveRoll {
    /// Draws the components of `cfg` (MPM spectrum `Hs`, `T1`; RAO `w0`, `zeta`, `chi`, `U`).
    pub fn new(cfg: &RrdEvalConfig) -> Result<Self> {
        cfg.validate()?;
        let spec = Spectrum::mpm_t1(cfg.hs, cfg.t1)?;
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let n = cfg.n_components;
        #[allow(clippy::cast_precision_loss)]
        let dw = (cfg.omega_range.1 - cfg.omega_range.0) / n as f64;
        let (mut amp, mut we, mut phase) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let u01: f64 = rng.random();
            #[allow(clippy::cast_precision_loss)]
            let w = cfg.omega_range.0 + (i as f64 + u01) * dw;
            let eps: f64 = rng.random::<f64>() * std::f64::consts::TAU;
            let a = (2.0 * spec.density(w) * dw).sqrt();
            let r = roll_rao(w, cfg.chi, cfg.speed, cfg.w0, cfg.zeta);
            amp.push(r.norm() * w * w / G * a);
            we.push(encounter_frequency(w, cfg.speed, cfg.chi));
            phase.push(r.arg() + eps);
        }
        Ok(Self { amp, we, phase })
    }

    /// `(phi_w(t), phi_w'(t))` (rad, rad/s).
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let (mut phi, mut p) = (0.0, 0.0);
        for ((a, w), e) in self.amp.iter().zip(&self.we).zip(&self.phase) {
            let (s, c) = (w * t + e).sin_cos();
            phi += a * c;
            p -= a * w * s;
        }
        (phi, p)
    }

    /// Expected mean-square roll of this realisation, `sum_i amp_i^2 / 2` (rad^2).
    pub fn variance(&self) -> f64 {
        self.amp.iter().map(|a| 0.5 * a * a).sum()
    }
}

/// Time series of one run, sampled every integration step `h` (`n + 1` samples from `t = 0`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RrdEvalResult {
    /// Time (s).
    pub t: Vec<f64>,
    /// Total roll `phi_ship + phi_w` (rad).
    pub phi: Vec<f64>,
    /// Wave-induced roll `phi_w` alone (rad).
    pub phi_wave: Vec<f64>,
    /// Rudder angle (rad).
    pub delta: Vec<f64>,
    /// Rudder rate over the step ending at the sample (rad/s; 0 at `t = 0`).
    pub delta_rate: Vec<f64>,
    /// Heading (rad).
    pub psi: Vec<f64>,
}

/// Root mean square of `x` (0 for an empty slice).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    #[allow(clippy::cast_precision_loss)]
    let n = x.len() as f64;
    (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt()
}

/// Roll reduction `RR = 100 (1 - rms(phi_cl) / rms(phi_ol))` (%, Sec 3.1.8).
pub fn roll_reduction(phi_cl: &[f64], phi_ol: &[f64]) -> Result<f64> {
    let d = rms(phi_ol);
    if !(d > 0.0 && d.is_finite()) {
        return Err(MarineError::numerical("roll_reduction", format!("open-loop roll RMS = {d}")));
    }
    Ok(100.0 * (1.0 - rms(phi_cl) / d))
}

/// Simulates one run on `vessel`: autopilot only when `rrd` is `None`, autopilot + RRD
/// controller otherwise (its state is reset first; its `ts` must equal `cfg.ts`).
pub fn simulate(vessel: &NavalVessel, cfg: &RrdEvalConfig, rrd: Option<&mut DiscreteLti>) -> Result<RrdEvalResult> {
    let sub = cfg.validate()?;
    let waves = WaveRoll::new(cfg)?;
    let mut rrd = rrd;
    if let Some(c) = rrd.as_deref_mut() {
        let (_, n_in, n_out) = c.dims();
        if (n_in, n_out) != (1, 1) {
            return Err(MarineError::config("rrd_eval.controller", format!("{n_in} inputs, {n_out} outputs"), "SISO"));
        }
        if (c.ts() - cfg.ts).abs() > 1e-12 * cfg.ts {
            return Err(MarineError::config("rrd_eval.controller.ts", c.ts(), format!("= rrd_eval.ts = {}", cfg.ts)));
        }
        c.reset();
    }
    let u0 = cfg.speed;
    let x_thrust = -vessel.hydrodynamic_forces(&Vector4::new(u0, 0.0, 0.0, 0.0), 0.0)[0];
    let tau_ext = Vector4::new(x_thrust, 0.0, 0.0, 0.0);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = (cfg.duration / cfg.h).round() as usize;
    crate::caps::elements("rrd_eval.duration", n.saturating_add(1), 6)?;
    let mut out = RrdEvalResult {
        t: Vec::with_capacity(n + 1),
        phi: Vec::with_capacity(n + 1),
        phi_wave: Vec::with_capacity(n + 1),
        delta: Vec::with_capacity(n + 1),
        delta_rate: Vec::with_capacity(n + 1),
        psi: Vec::with_capacity(n + 1),
    };
    let mut x = Vector6::new(u0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut delta, mut cmd) = (0.0_f64, 0.0_f64);
    let push = |out: &mut RrdEvalResult, t: f64, x: &Vector6<f64>, pw: f64, d: f64, rate: f64| {
        out.t.push(t);
        out.phi.push(x[4] + pw);
        out.phi_wave.push(pw);
        out.delta.push(d);
        out.delta_rate.push(rate);
        out.psi.push(x[5]);
    };
    let (pw0, _) = waves.eval(0.0);
    push(&mut out, 0.0, &x, pw0, delta, 0.0);
    for k in 0..n {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * cfg.h;
        if k % sub == 0 {
            let (pw, pw_dot) = waves.eval(t);
            let y = match cfg.feedback {
                Feedback::Rate => x[2] + pw_dot,
                Feedback::Angle => x[4] + pw,
            };
            let ap = cfg.autopilot_kp * x[5] + cfg.autopilot_kd * x[3];
            let rr = match rrd.as_deref_mut() {
                Some(c) => c.step_siso(y)?,
                None => 0.0,
            };
            cmd = ap + rr;
            if !cmd.is_finite() {
                return Err(MarineError::numerical("rrd_eval", format!("rudder command {cmd} at t = {t} s")));
            }
        }
        let d_new = cfg.machinery.step(delta, cmd, cfg.h);
        let rate = (d_new - delta) / cfg.h;
        // rudder angle held at its mean over the step (exact for the linear ramp of the servo)
        let tau = tau_ext + vessel.control_forces(x[0], 0.5 * (delta + d_new), 0.0);
        x = vessel.rk4_step(&x, &tau, cfg.h);
        delta = d_new;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(MarineError::numerical("rrd_eval", format!("non-finite vessel state at t = {} s", t + cfg.h)));
        }
        #[allow(clippy::cast_precision_loss)]
        let t1 = (k + 1) as f64 * cfg.h;
        let (pw, _) = waves.eval(t1);
        push(&mut out, t1, &x, pw, delta, rate);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn cfg(chi_deg: f64, seed: u64) -> RrdEvalConfig {
        RrdEvalConfig { chi: chi_deg.to_radians(), seed, ..RrdEvalConfig::default() }
    }

    /// Spectral roll variance `int |R|^2 omega^4/g^2 S(omega) d omega` of eqs (3.1), (3.16),
    /// (2.7), written here independently (MPM `A = 172.75 Hs^2/T1^4`, `B = 691/T1^4`), Simpson.
    fn spectral_variance(c: &RrdEvalConfig) -> f64 {
        let (a, b) = (172.75 * c.hs * c.hs / c.t1.powi(4), 691.0 / c.t1.powi(4));
        let f = |w: f64| {
            let we = w - w * w * c.speed * c.chi.cos() / 9.81;
            let num = (c.chi.sin() * c.w0 * c.w0).powi(2);
            let den = (c.w0 * c.w0 - we * we).powi(2) + (2.0 * c.zeta * c.w0 * we).powi(2);
            num / den * w.powi(4) / (9.81 * 9.81) * a / w.powi(5) * (-b / w.powi(4)).exp()
        };
        let (lo, hi, m) = (c.omega_range.0, c.omega_range.1, 20000);
        let hstep = (hi - lo) / f64::from(m);
        let mut s = f(lo) + f(hi);
        for i in 1..m {
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(lo + f64::from(i) * hstep);
        }
        s * hstep / 3.0
    }

    /// Static rate feedback `delta = k p` as a DiscreteLti (1 dummy state). A positive rudder
    /// angle gives a negative roll moment (`K = -z_r Y`, `z_r > 0`), so `k > 0` damps roll.
    fn rate_gain(k: f64, ts: f64) -> DiscreteLti {
        let z = DMatrix::zeros(1, 1);
        DiscreteLti::new(z.clone(), z.clone(), z, DMatrix::from_element(1, 1, k), ts).unwrap()
    }

    #[test]
    fn open_loop_roll_rms_matches_the_spectral_value() {
        for chi in [45.0, 90.0, 135.0] {
            let mut ms = 0.0;
            let seeds = 6u32;
            for seed in 0..seeds {
                let c = RrdEvalConfig { duration: 1800.0, h: 0.1, ..cfg(chi, u64::from(seed)) };
                let r = simulate(&NavalVessel::mss(), &c, None).unwrap();
                // the ship's own roll from the autopilot rudder is tiny: total ~ wave roll
                let own = rms(&r.phi.iter().zip(&r.phi_wave).map(|(a, b)| a - b).collect::<Vec<_>>());
                assert!(own < 1e-9, "chi {chi}: own roll {own}");
                ms += rms(&r.phi).powi(2) / f64::from(seeds);
            }
            let spec = spectral_variance(&cfg(chi, 0));
            let rel = (ms.sqrt() / spec.sqrt() - 1.0).abs();
            assert!(rel < 0.06, "chi {chi}: rms {} vs spectral {} (rel {rel})", ms.sqrt(), spec.sqrt());
        }
    }

    #[test]
    fn realisation_variance_is_the_discretised_spectral_integral() {
        for chi in [45.0, 90.0, 135.0] {
            let c = cfg(chi, 3);
            let v = WaveRoll::new(&c).unwrap().variance();
            let s = spectral_variance(&c);
            assert!((v / s - 1.0).abs() < 0.03, "chi {chi}: {v} vs {s}");
        }
    }

    #[test]
    fn a_component_count_beyond_the_cap_is_refused_before_allocating() {
        // 2^63 components overflowed the capacity of the component vectors (a panic)
        for n in [0, crate::caps::MAX_COMPONENTS + 1, 1 << 63] {
            let c = RrdEvalConfig { n_components: n, ..cfg(90.0, 1) };
            let e = WaveRoll::new(&c).unwrap_err();
            assert!(e.to_string().starts_with("rrd_eval.n_components: expected an integer in [1, 1000000]"), "{e}");
        }
    }

    #[test]
    fn rudder_limits_hold_with_an_aggressive_controller() {
        let c = RrdEvalConfig { duration: 200.0, ..cfg(90.0, 1) };
        let mut k = rate_gain(20.0, c.ts);
        let r = simulate(&NavalVessel::mss(), &c, Some(&mut k)).unwrap();
        let (amax, rmax) = (c.machinery.max_angle, c.machinery.max_rate);
        let dmax = r.delta.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let ratemax = r.delta_rate.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(dmax <= amax * (1.0 + 1e-12), "{dmax} > {amax}");
        assert!(ratemax <= rmax * (1.0 + 1e-9), "{ratemax} > {rmax}");
        // the gain is large enough to reach the rate limit (the test exercises the saturation)
        assert!(ratemax > 0.99 * rmax, "rate limit not reached: {ratemax}");
    }

    #[test]
    fn rate_feedback_damps_roll_and_runs_are_deterministic() {
        let c = RrdEvalConfig { duration: 400.0, ..cfg(90.0, 2) };
        let v = NavalVessel::mss();
        let ol = simulate(&v, &c, None).unwrap();
        let mut k = rate_gain(1.0, c.ts);
        let cl = simulate(&v, &c, Some(&mut k)).unwrap();
        let cl2 = simulate(&v, &c, Some(&mut k)).unwrap();
        assert_eq!(cl, cl2);
        let rr = roll_reduction(&cl.phi, &ol.phi).unwrap();
        assert!(rr > 5.0, "RR = {rr}");
        // heading held by the autopilot
        let psi_max = cl.psi.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(psi_max < 5f64.to_radians(), "psi {psi_max}");
    }

    #[test]
    fn bad_configuration_is_a_config_error() {
        let c = RrdEvalConfig { ts: 0.05, h: 0.02, ..RrdEvalConfig::default() };
        assert!(matches!(simulate(&NavalVessel::mss(), &c, None), Err(MarineError::Config { .. })));
        let c = RrdEvalConfig { hs: -1.0, ..RrdEvalConfig::default() };
        assert!(matches!(simulate(&NavalVessel::mss(), &c, None), Err(MarineError::Config { .. })));
        let mut k = rate_gain(1.0, 0.2);
        let c = RrdEvalConfig::default();
        assert!(matches!(simulate(&NavalVessel::mss(), &c, Some(&mut k)), Err(MarineError::Config { .. })));
    }
}
