//! Open-loop run of the nonlinear 4-DOF naval vessel in irregular beam-to-quartering seas
//! (thesis Sec 3.2.8 set-up: "sea state 5", Hs 2.5 m, T1 7.5 s).
//!
//! The wave load is the Froude-Krylov roll moment per unit wave slope of eqs (3.12)-(3.16),
//! `K_wave(t) = rho g Vol GM_t sin(chi) sum_i sqrt(2 S_slope(w_i) dw) cos(w_e,i t + eps_i)`
//! ([`RaoMoment`]: MPM spectrum, `n` components on a uniform grid, seeded phases, encounter
//! frequencies of eq 2.19 at the constant encounter angle `chi`), entered as the roll component of
//! `tau = [X_p, 0, K_wave, 0]` of the 4-DOF model and held over each RK4 step (zero-order hold,
//! sampled at the step start). The thesis gives no sway or yaw wave loads: none are applied.
//!
//! Propulsion: a constant surge thrust `X_p = -X_{u|u|} U |U|` that makes `u = U` the calm-water
//! equilibrium (choice: the thesis' runs are at constant speed; here surge is free and slows
//! slightly through the `X_{vr} v r` coupling). Rudder angle and fin force are held constant.
//! State `[u, v, p, r, phi, psi, n, e]`, start `[U, 0, 0, 0, 0, 0, 0, 0]`.

use super::model::{NavalVessel, Vector8, check_state};
use crate::error::{MarineError, Result, check};
use crate::seakeeping::RaoMoment;

/// Configuration of an open-loop seaway run.
#[derive(Debug, Clone, PartialEq)]
pub struct SeawayConfig {
    /// Forward speed U (m/s); sets the propeller thrust and the encounter frequencies.
    pub speed: f64,
    /// Significant wave height, m.
    pub hs: f64,
    /// Mean wave period T1, s.
    pub t1: f64,
    /// Encounter angle chi (rad; 0 following, pi/2 beam, pi head seas).
    pub chi: f64,
    /// Number of wave components.
    pub n_components: usize,
    /// Lowest wave frequency of the grid, rad/s.
    pub w_min: f64,
    /// Highest wave frequency of the grid, rad/s.
    pub w_max: f64,
    /// Seed of the random phases.
    pub seed: u64,
    /// RK4 step, s.
    pub h: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Keep every n-th step (>= 1).
    pub decimate: usize,
    /// Constant rudder angle, rad.
    pub rudder: f64,
    /// Constant fin normal force, N.
    pub fin_force: f64,
}

impl SeawayConfig {
    /// The thesis' sea state 5 case: U = 7 m/s, Hs 2.5 m, T1 7.5 s, chi = 45 deg... given `chi`,
    /// 200 components on `[0.2, 3.0]` rad/s, 100 Hz, 1000 s, no decimation, rudder and fins at 0.
    pub fn sea_state_5(chi: f64, seed: u64) -> Self {
        Self {
            speed: 7.0,
            hs: 2.5,
            t1: 7.5,
            chi,
            n_components: 200,
            w_min: 0.2,
            w_max: 3.0,
            seed,
            h: 0.01,
            duration: 1000.0,
            decimate: 1,
            rudder: 0.0,
            fin_force: 0.0,
        }
    }

    fn validate(&self) -> Result<usize> {
        check::positive("speed", self.speed)?;
        check::finite("chi", self.chi)?;
        check::positive("h", self.h)?;
        check::finite("rudder", self.rudder)?;
        check::finite("fin_force", self.fin_force)?;
        if self.decimate == 0 {
            return Err(MarineError::config("decimate", 0, "an integer >= 1"));
        }
        crate::caps::steps_of("duration", self.duration, self.h, 1e9)
    }
}

/// Channels of [`SeawayRun::data`], in order.
pub const SEAWAY_CHANNELS: [&str; 10] = ["t", "u", "v", "p", "r", "phi", "psi", "n", "e", "k_wave"];

/// Output of [`open_loop_run`].
#[derive(Debug, Clone, PartialEq)]
pub struct SeawayRun {
    /// Row-major `rows x 10` buffer of [`SEAWAY_CHANNELS`] (SI, rad; `k_wave` in N m).
    pub data: Vec<f64>,
    /// Number of rows.
    pub rows: usize,
    /// RMS roll angle over all steps (full rate), rad.
    pub rms_phi: f64,
    /// RMS roll rate over all steps, rad/s.
    pub rms_p: f64,
    /// Standard deviation of the wave moment `sqrt(sum a_i^2 / 2)`, N m.
    pub k_wave_std: f64,
}

/// Simulates the open-loop run of [`SeawayConfig`] (module docs). A non-finite state is a
/// `Numerical` error naming the step.
pub fn open_loop_run(vessel: &NavalVessel, cfg: &SeawayConfig) -> Result<SeawayRun> {
    let n_steps = cfg.validate()?;
    let p = vessel.params();
    let mut wave = RaoMoment::new(
        cfg.hs,
        cfg.t1,
        cfg.chi,
        cfg.speed,
        p.roll_stiffness(),
        cfg.w_min,
        cfg.w_max,
        cfg.n_components,
        cfg.h,
        cfg.seed,
    )?;
    let x_p = -p.x_uau * cfg.speed * cfg.speed;
    let rows = n_steps / cfg.decimate + 1;
    let mut data = Vec::with_capacity(rows * SEAWAY_CHANNELS.len());
    let mut x = Vector8::zeros();
    x[0] = cfg.speed;
    let (mut s_phi, mut s_p) = (0.0, 0.0);
    let h = cfg.h;
    for k in 0..=n_steps {
        let k_wave = wave.next_value();
        if k % cfg.decimate == 0 {
            data.push(h * k as f64);
            data.extend_from_slice(x.as_slice());
            data.push(k_wave);
        }
        if k == n_steps {
            break;
        }
        s_phi += x[4] * x[4];
        s_p += x[2] * x[2];
        let tau = nalgebra::Vector4::new(x_p, 0.0, k_wave, 0.0);
        x = vessel.rk4_step8(&x, &tau, cfg.rudder, cfg.fin_force, h);
        check_state("naval.open_loop_run", k, h, &x)?;
    }
    let n = n_steps as f64;
    Ok(SeawayRun {
        rows: data.len() / SEAWAY_CHANNELS.len(),
        data,
        rms_phi: (s_phi / n).sqrt(),
        rms_p: (s_p / n).sqrt(),
        k_wave_std: wave.std(),
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

    use super::*;
    use crate::naval::{ReducedModel, siso_tf4};
    use crate::waves::Spectrum;
    use crate::waves::encounter::encounter_frequency;

    #[test]
    fn calm_water_is_an_equilibrium_at_the_set_speed() {
        let v = NavalVessel::mss();
        let mut c = SeawayConfig::sea_state_5(1.0, 1);
        c.hs = 1e-12;
        c.duration = 50.0;
        let r = open_loop_run(&v, &c).unwrap();
        let last = &r.data[(r.rows - 1) * 10..];
        assert!((last[1] - 7.0).abs() < 1e-9, "u = {}", last[1]);
        assert!(last[5].abs() < 1e-9 && last[2].abs() < 1e-9);
        // the vessel moved U t north
        assert!((last[7] - 7.0 * 50.0).abs() < 1e-6);
    }

    #[test]
    fn small_waves_give_the_roll_rms_of_the_linearised_model() {
        // linear regime: roll RMS = sqrt(sum a_i^2/2 |G(j w_e,i)|^2), G = roll moment -> phi of the
        // reduced model (v, p, r, phi) linearised at rest, at the same speed
        let v = NavalVessel::mss();
        let chi = 1.2;
        let mut c = SeawayConfig::sea_state_5(chi, 5);
        c.hs = 0.05;
        c.duration = 3000.0;
        c.h = 0.02;
        c.decimate = 50;
        let r = open_loop_run(&v, &c).unwrap();
        let red = ReducedModel::mss(7.0).unwrap();
        let j = red.jacobian_f(&nalgebra::Vector5::zeros());
        let a = Matrix4::from_fn(|i, k| j[(i, k)]);
        let m = v.mass_matrix();
        let m3 = Matrix3::from_fn(|i, k| m[(i + 1, k + 1)]);
        let b3 = m3.try_inverse().unwrap() * Vector3::new(0.0, 1.0, 0.0);
        let g = siso_tf4(&a, &Vector4::new(b3[0], b3[1], b3[2], 0.0), &Vector4::new(0.0, 0.0, 0.0, 1.0)).unwrap();
        let p = v.params();
        let dw = (c.w_max - c.w_min) / 199.0;
        let spectrum = Spectrum::mpm_t1(c.hs, c.t1).unwrap();
        let mut var = 0.0;
        for i in 0..200 {
            let w = c.w_min + dw * f64::from(i);
            let ss = spectrum.slope_density(w);
            let amp = p.roll_stiffness() * chi.sin() * (2.0 * ss * dw).sqrt();
            var += amp * amp / 2.0 * g.eval(encounter_frequency(w, c.speed, chi)).norm_sqr();
        }
        let rel = (r.rms_phi - var.sqrt()).abs() / var.sqrt();
        assert!(rel < 0.03, "simulated {} vs linear {} rad (rel {rel})", r.rms_phi, var.sqrt());
    }

    #[test]
    fn reruns_are_bit_identical_and_bad_input_is_named() {
        let v = NavalVessel::mss();
        let mut c = SeawayConfig::sea_state_5(0.8, 9);
        c.duration = 20.0;
        assert_eq!(open_loop_run(&v, &c).unwrap(), open_loop_run(&v, &c).unwrap());
        c.decimate = 0;
        assert!(matches!(open_loop_run(&v, &c), Err(MarineError::Config { field, .. }) if field == "decimate"));
        c.decimate = 1;
        c.duration = f64::NAN;
        assert!(matches!(open_loop_run(&v, &c), Err(MarineError::Config { field, .. }) if field == "duration"));
    }
}
