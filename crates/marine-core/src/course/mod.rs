//! Course keeping and manoeuvring of the naval vessel and of Nomoto models (issue 20): yaw
//! plants, the Nomoto approximation of the naval vessel, zig-zag tests and the closed-loop
//! autopilot run in a seaway ([`autopilot_run`], [`autopilot_batch`]).
//!
//! Layering: this is a system-level module; it uses `naval` (physics), `control` and
//! `estimate` (blocks), never the other way round.

mod run;

pub use run::{
    AUTOPILOT_CHANNELS, AutopilotConfig, AutopilotMetrics, AutopilotRun, ControllerKind, FilterKind, PlantKind,
    autopilot_batch, autopilot_run,
};

use nalgebra::{Matrix4, Vector4};

use crate::control::Nomoto;
use crate::error::{MarineError, Result, check};
use crate::naval::{NavalVessel, ReducedModel, RudderMachinery, Vector8};
use crate::seakeeping::RaoMoment;

/// A plant steered by a rudder angle: heading and yaw rate, stepped with the angle held.
pub trait YawPlant {
    /// Heading psi (rad, continuous).
    fn psi(&self) -> f64;
    /// Yaw rate r (rad/s).
    fn r(&self) -> f64;
    /// Roll angle phi (rad; 0 for plants without roll).
    fn phi(&self) -> f64 {
        0.0
    }
    /// Advances one step of `h` with rudder angle `delta` (rad) held.
    fn step(&mut self, delta: f64, h: f64) -> Result<()>;
}

/// A first-order Nomoto plant, stepped exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NomotoPlant {
    /// The model.
    pub model: Nomoto,
    /// Heading, rad.
    pub psi: f64,
    /// Yaw rate, rad/s.
    pub r: f64,
}

impl YawPlant for NomotoPlant {
    fn psi(&self) -> f64 {
        self.psi
    }
    fn r(&self) -> f64 {
        self.r
    }
    fn step(&mut self, delta: f64, h: f64) -> Result<()> {
        (self.psi, self.r) = self.model.step(self.psi, self.r, delta, h);
        Ok(())
    }
}

/// The nonlinear 4-DOF naval vessel at cruise speed (constant thrust `X_p = -X_{u|u|} U^2`, as
/// in [`crate::naval::seaway`]), optionally with the seaway roll moment, stepped by RK4.
#[derive(Debug, Clone)]
pub struct NavalPlant {
    vessel: NavalVessel,
    x: Vector8,
    x_p: f64,
    roll_wave: Option<RaoMoment>,
    steps: usize,
}

impl NavalPlant {
    /// Vessel at speed `speed` (m/s, > 0) heading north at rest in yaw, no waves.
    pub fn new(vessel: NavalVessel, speed: f64) -> Result<Self> {
        check::positive("speed", speed)?;
        let x_p = -vessel.params().x_uau * speed * speed;
        let mut x = Vector8::zeros();
        x[0] = speed;
        Ok(Self { vessel, x, x_p, roll_wave: None, steps: 0 })
    }

    /// Adds the seaway roll moment (advanced one step per [`YawPlant::step`]).
    pub fn with_roll_wave(mut self, wave: RaoMoment) -> Self {
        self.roll_wave = Some(wave);
        self
    }

    /// State `[u, v, p, r, phi, psi, n, e]`.
    pub fn state(&self) -> Vector8 {
        self.x
    }
}

impl YawPlant for NavalPlant {
    fn psi(&self) -> f64 {
        self.x[5]
    }
    fn r(&self) -> f64 {
        self.x[3]
    }
    fn phi(&self) -> f64 {
        self.x[4]
    }
    fn step(&mut self, delta: f64, h: f64) -> Result<()> {
        let k_wave = self.roll_wave.as_mut().map_or(0.0, RaoMoment::next_value);
        let tau = Vector4::new(self.x_p, 0.0, k_wave, 0.0);
        let v = &self.vessel;
        let mut f = |_t: f64, xx: &Vector8| {
            let t = tau + v.control_forces(xx[0], delta, 0.0);
            v.state_derivative8(xx, &t)
        };
        self.x = crate::integrate::rk4_step(&mut f, 0.0, &self.x, h);
        self.steps += 1;
        if !self.x.iter().all(|v| v.is_finite()) {
            return Err(MarineError::numerical(
                "course.naval_plant",
                format!("non-finite state at step {}: {:?}", self.steps, self.x.as_slice()),
            ));
        }
        Ok(())
    }
}

/// First-order Nomoto approximation of the naval vessel at speed `speed` (m/s), from the
/// linearised reduced model (`[v, p, r, phi]`, rudder input) at rest:
/// `K = G(0) = -c A^-1 b` and `T = -G'(0)/G(0) = -(c A^-2 b)/(c A^-1 b)` (the sum of the pole
/// time constants minus those of the zeros, Nomoto's equivalent time constant `T1 + T2 - T3`).
pub fn nomoto_from_naval(vessel: &NavalVessel, speed: f64) -> Result<Nomoto> {
    check::positive("speed", speed)?;
    let red = ReducedModel::new(vessel.params().clone(), speed, *vessel.rudder(), *vessel.fins())?;
    let j = red.jacobian_f(&nalgebra::Vector5::zeros());
    let a = Matrix4::from_fn(|i, k| j[(i, k)]);
    let g = red.g();
    let b = Vector4::new(g[(0, 0)], g[(1, 0)], g[(2, 0)], g[(3, 0)]);
    let ai = a.try_inverse().ok_or_else(|| {
        MarineError::numerical("nomoto_from_naval", format!("linearised A is singular, det = {}", a.determinant()))
    })?;
    let x1 = ai * b;
    let x2 = ai * x1;
    let (c1, c2) = (x1[2], x2[2]);
    Nomoto::new(-c1, -c2 / c1)
}

/// Zig-zag test set-up (ITTC 7.5-04-02-01, IMO MSC.137(76)): rudder `delta` (rad) and heading
/// switch angle `psi_switch` (rad), e.g. 10/10 or 20/20 deg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZigZagConfig {
    /// Rudder angle of the test, rad (> 0).
    pub delta: f64,
    /// Heading change that triggers each rudder reversal, rad (> 0).
    pub psi_switch: f64,
    /// Step, s.
    pub h: f64,
    /// Duration, s.
    pub duration: f64,
    /// Keep every n-th step in the series (>= 1).
    pub decimate: usize,
}

/// Channels of [`ZigZag::data`].
pub const ZIGZAG_CHANNELS: [&str; 6] = ["t", "psi", "r", "delta", "delta_cmd", "phi"];

/// Result of [`zigzag`].
#[derive(Debug, Clone, PartialEq)]
pub struct ZigZag {
    /// Row-major series of [`ZIGZAG_CHANNELS`].
    pub data: Vec<f64>,
    /// Rows.
    pub rows: usize,
    /// Times of the rudder reversals (execute commands), s.
    pub reversal_times: Vec<f64>,
    /// Overshoot angles, rad: after reversal `i`, how far the heading change passed
    /// `+-psi_switch` before turning back (first, second, ...).
    pub overshoots: Vec<f64>,
    /// Time from the first rudder execution to the first reversal (initial turning time), s.
    pub initial_turning_time: Option<f64>,
    /// Period: time between the 1st and 3rd reversals (one full oscillation), s.
    pub period: Option<f64>,
}

/// Runs a zig-zag test on `plant` with rudder `machinery`. The first turn is to starboard
/// (heading increasing): the rudder command is `turn_sign * delta` with `turn_sign = sign(K)` of
/// the plant's Nomoto gain, reversed when the heading change from the start reaches
/// `+psi_switch`, then `-psi_switch`, and so on.
pub fn zigzag<P: YawPlant>(
    plant: &mut P,
    machinery: &RudderMachinery,
    turn_sign: f64,
    cfg: &ZigZagConfig,
) -> Result<ZigZag> {
    check::positive("zigzag.delta", cfg.delta)?;
    check::positive("zigzag.psi_switch", cfg.psi_switch)?;
    check::positive("zigzag.h", cfg.h)?;
    if !(turn_sign == 1.0 || turn_sign == -1.0) {
        return Err(MarineError::config("zigzag.turn_sign", turn_sign, "+1 or -1"));
    }
    if cfg.decimate == 0 {
        return Err(MarineError::config("zigzag.decimate", 0, "an integer >= 1"));
    }
    let n = crate::caps::steps_of("zigzag.duration", cfg.duration, cfg.h, 1e8)?;
    let psi0 = plant.psi();
    let mut dir = 1.0_f64;
    let mut delta = 0.0;
    let mut data = Vec::with_capacity((n / cfg.decimate + 1) * ZIGZAG_CHANNELS.len());
    let mut reversal_times = Vec::new();
    let mut overshoots = Vec::new();
    let mut extreme: Option<f64> = None; // running extreme of |psi change| after the last reversal
    for k in 0..=n {
        let t = k as f64 * cfg.h;
        let dpsi = plant.psi() - psi0;
        // overshoot bookkeeping: after a reversal the heading still moves in the old direction
        if let Some(ext) = extreme.as_mut() {
            let past = -dir * dpsi; // positive while beyond the switch side just left
            if past > *ext {
                *ext = past;
            } else if plant.r() * dir > 0.0 {
                overshoots.push(*ext - cfg.psi_switch);
                extreme = None;
            }
        }
        if dir * dpsi >= cfg.psi_switch {
            dir = -dir;
            reversal_times.push(t);
            if let Some(ext) = extreme.take() {
                overshoots.push(ext - cfg.psi_switch);
            }
            extreme = Some(-dir * dpsi);
        }
        let cmd = turn_sign * dir * cfg.delta;
        if k % cfg.decimate == 0 {
            data.extend_from_slice(&[t, plant.psi(), plant.r(), delta, cmd, plant.phi()]);
        }
        if k == n {
            break;
        }
        delta = machinery.step(delta, cmd, cfg.h);
        plant.step(delta, cfg.h)?;
    }
    let period = (reversal_times.len() >= 3).then(|| reversal_times[2] - reversal_times[0]);
    Ok(ZigZag {
        rows: data.len() / ZIGZAG_CHANNELS.len(),
        data,
        initial_turning_time: reversal_times.first().copied(),
        reversal_times,
        overshoots,
        period,
    })
}

/// Zig-zag of the MSS naval vessel at `speed` with its rudder machinery (turn to starboard
/// first; the sign of the rudder follows the Nomoto gain of [`nomoto_from_naval`]).
pub fn naval_zigzag(speed: f64, machinery: &RudderMachinery, cfg: &ZigZagConfig) -> Result<ZigZag> {
    let v = NavalVessel::mss();
    let nom = nomoto_from_naval(&v, speed)?;
    let mut plant = NavalPlant::new(v, speed)?;
    zigzag(&mut plant, machinery, nom.k.signum(), cfg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Heading change of a Nomoto plant from rest under constant rudder: time to reach `psi_s`
    /// (bisection on psi(t) = K d (t - T (1 - e^{-t/T}))).
    fn time_to(k: f64, t: f64, d: f64, psi_s: f64) -> f64 {
        let f = |x: f64| k * d * (x - t * (1.0 - (-x / t).exp())) - psi_s;
        let (mut lo, mut hi) = (0.0, 1e4);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if f(m) < 0.0 { lo = m } else { hi = m }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn nomoto_zigzag_overshoot_is_analytic() {
        // ideal rudder: after the reversal at r1, r = -K d + (r1 + K d) e^{-t/T}; the heading
        // turns back at t* = T ln((r1 + K d)/(K d)) after passing the switch by T r1 - K d t*
        let (k, t, d, ps) = (0.12, 18.0, 10f64.to_radians(), 10f64.to_radians());
        let mach = RudderMachinery::new(1.0, 1e6, 0.0).unwrap();
        let mut p = NomotoPlant { model: Nomoto::new(k, t).unwrap(), psi: 0.0, r: 0.0 };
        let cfg = ZigZagConfig { delta: d, psi_switch: ps, h: 1e-3, duration: 400.0, decimate: 100 };
        let z = zigzag(&mut p, &mach, 1.0, &cfg).unwrap();
        let t1 = time_to(k, t, d, ps);
        let r1 = k * d * (1.0 - (-t1 / t).exp());
        let ts = t * ((r1 + k * d) / (k * d)).ln();
        let over = t * r1 - k * d * ts;
        // reversal detected within one step of the crossing
        assert!((z.reversal_times[0] - t1).abs() <= 2e-3, "{} vs {t1}", z.reversal_times[0]);
        assert_relative_eq!(z.overshoots[0], over, epsilon = 5e-5);
        assert!(z.overshoots.len() >= 3 && z.period.unwrap() > 0.0);
    }

    #[test]
    fn naval_nomoto_gain_matches_the_nonlinear_turn() {
        let v = NavalVessel::mss();
        let speed = 7.0;
        let nom = nomoto_from_naval(&v, speed).unwrap();
        // the rudder doc: positive delta turns to port -> K < 0
        assert!(nom.k < 0.0 && nom.t > 0.0, "{nom:?}");
        let rel = |deg: f64| {
            let mut p = NavalPlant::new(v.clone(), speed).unwrap();
            let d = deg.to_radians();
            for _ in 0..(600.0 / 0.05) as usize {
                p.step(d, 0.05).unwrap();
            }
            (p.r() - nom.k * d) / (nom.k * d)
        };
        // the steady turn r = K delta (1 + O(delta)): the |v|, |r| terms of the model make the
        // relative error first order in the rudder angle, so it shrinks linearly to 0
        let (e2, e3) = (rel(0.2), rel(0.05));
        assert!(e3.abs() < 0.02, "relative error {e3} at 0.05 deg");
        assert!((e2 / e3 - 4.0).abs() < 1.0, "errors {e2} (0.2 deg), {e3} (0.05 deg) not first order");
    }

    #[test]
    fn bad_zigzag_input_is_named() {
        let mut p = NomotoPlant { model: Nomoto::new(0.1, 10.0).unwrap(), psi: 0.0, r: 0.0 };
        let mach = RudderMachinery::default();
        let cfg = ZigZagConfig { delta: 0.0, psi_switch: 0.1, h: 0.1, duration: 10.0, decimate: 1 };
        assert!(
            matches!(zigzag(&mut p, &mach, 1.0, &cfg), Err(MarineError::Config { field, .. }) if field == "zigzag.delta")
        );
    }
}
