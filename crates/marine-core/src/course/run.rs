//! Closed-loop heading autopilot in a seaway: reference model -> autopilot (PID or integral
//! SMC) -> rudder machinery -> vessel, with the compass heading wave-filtered (none, notch +
//! low-pass, adaptive notch + low-pass, or the 5-state heading EKF).
//!
//! Wave-frequency heading (model choice): the naval vessel's equations carry no yaw wave load
//! (thesis Sec 3.2.8), so the first-order wave-induced yaw motion is added to the measurement,
//! `psi_w(t) = c_yaw sin(chi) * (wave slope at the encounter frequencies)`, from the same
//! sum-of-sinusoids sea (MPM spectrum, seeded phases) that gives the roll moment
//! ([`RaoMoment`] with scale `c_yaw`, rad of yaw per rad of slope, `yaw_rao` in the
//! configuration). The compass reads `y = psi + psi_w + v` (`v` white, seeded), the rate gyro
//! `r + psi_w'`. This is the wave-filtering problem of Fossen 2021 Ch. 13: the autopilot must
//! not answer the oscillatory `psi_w`. The roll moment acts on the dynamics (`roll_waves`).
//! The encounter angle `chi` is held constant during the run.
//!
//! Metrics over `t >= t_metrics`: RMS of the heading error `ssa(psi - psi_d)`, of the rudder
//! angle and of the rudder rate `(delta_k - delta_{k-1})/h`, the peak rudder angle, the RMS of
//! the estimate error `psi_hat - psi`; for the first course change, the overshoot beyond the
//! new heading (rad, >= 0).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use super::{NavalPlant, NomotoPlant, YawPlant, nomoto_from_naval};
use crate::control::{
    HeadingReference, HeadingSetpoint, HeadingSmc, HeadingSmcGains, Nomoto, PidHeading, PidHeadingGains,
};
use crate::error::{MarineError, Result, check};
use crate::estimate::{HeadingEkf, HeadingEkfConfig, WaveFilter, WaveFreqObserver, WaveFreqObserverConfig};
use crate::math::ssa;
use crate::naval::{NavalVessel, RudderMachinery};
use crate::seakeeping::RaoMoment;
use crate::waves::encounter_frequency;

/// The steered vessel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlantKind {
    /// The MSS naval vessel (4-DOF nonlinear) at `speed`.
    Naval,
    /// A first-order Nomoto plant `T r' + r = K delta`.
    Nomoto {
        /// K, 1/s.
        k: f64,
        /// T, s.
        t: f64,
    },
}

impl PlantKind {
    /// By name: "naval" or "nomoto" (with `K` 1/s and `T` s).
    pub fn parse(name: &str, k: f64, t: f64) -> Result<Self> {
        check::one_of("plant", name, &[("naval", Self::Naval), ("nomoto", Self::Nomoto { k, t })])
    }
}

/// The heading controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerKind {
    /// PID with reference feed-forward, exact pole placement.
    Pid {
        /// Closed-loop natural frequency, rad/s.
        w_n: f64,
        /// Damping ratio.
        zeta: f64,
        /// Integral pole as a fraction of w_n.
        integral_ratio: f64,
    },
    /// Integral sliding mode.
    Smc(HeadingSmcGains),
}

impl ControllerKind {
    /// By name: "pid" (natural frequency `w_n` rad/s, damping `zeta`, `integral_ratio`) or "smc"
    /// (the gains `smc`).
    pub fn parse(name: &str, w_n: f64, zeta: f64, integral_ratio: f64, smc: HeadingSmcGains) -> Result<Self> {
        check::one_of("controller", name, &[("pid", Self::Pid { w_n, zeta, integral_ratio }), ("smc", Self::Smc(smc))])
    }
}

/// The wave filter / observer between the compass and the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FilterKind {
    /// Raw compass and gyro.
    None,
    /// Notch at the peak encounter frequency of the yaw motion + first-order low-pass, on both
    /// heading and rate; `adaptive` retunes the notch every step to the wave-frequency
    /// observer's estimate.
    NotchLowPass {
        /// Notch depth (0..1).
        zeta: f64,
        /// Low-pass time constant, s.
        t_lp: f64,
        /// Whether the notch follows the online frequency estimate.
        adaptive: bool,
    },
    /// The 5-state heading EKF (compass only).
    Ekf {
        /// Wave-model damping lambda.
        lambda: f64,
        /// Process noise of r and b, `[q_r, q_b]`.
        q: [f64; 2],
    },
}

impl FilterKind {
    /// By name: "none", "notch" or "adaptive_notch" (depth `notch_zeta`, low-pass `t_lp` s) or
    /// "ekf" (`ekf_lambda`, process noise `q`).
    pub fn parse(name: &str, notch_zeta: f64, t_lp: f64, ekf_lambda: f64, q: [f64; 2]) -> Result<Self> {
        let notch = |adaptive| Self::NotchLowPass { zeta: notch_zeta, t_lp, adaptive };
        let choices = [
            ("none", Self::None),
            ("notch", notch(false)),
            ("adaptive_notch", notch(true)),
            ("ekf", Self::Ekf { lambda: ekf_lambda, q }),
        ];
        check::one_of("filter", name, &choices)
    }
}

/// Configuration of [`autopilot_run`].
#[derive(Debug, Clone, PartialEq)]
pub struct AutopilotConfig {
    /// Vessel.
    pub plant: PlantKind,
    /// Forward speed, m/s (naval plant speed; encounter frequencies).
    pub speed: f64,
    /// Controller.
    pub controller: ControllerKind,
    /// Wave filter.
    pub filter: FilterKind,
    /// Reference model bandwidth (rad/s), damping, rate limit (rad/s), acceleration limit (rad/s^2).
    pub reference: [f64; 4],
    /// Course changes `(time s, new heading rad)`, time-ordered; heading 0 before the first.
    pub changes: Vec<(f64, f64)>,
    /// Significant wave height, m (0 = calm water).
    pub hs: f64,
    /// Mean wave period T1, s.
    pub t1: f64,
    /// Encounter angle chi, rad (0 following, pi/2 beam, pi head seas).
    pub chi: f64,
    /// Yaw per unit wave slope, rad/rad.
    pub yaw_rao: f64,
    /// Wave components on `[w_min, w_max]`.
    pub n_components: usize,
    /// Frequency band of the sea, rad/s.
    pub w_band: [f64; 2],
    /// Whether the seaway roll moment acts on the naval vessel.
    pub roll_waves: bool,
    /// Compass noise standard deviation, rad.
    pub compass_sigma: f64,
    /// Compass sample every n-th step (multi-rate, >= 1).
    pub compass_every: usize,
    /// Rudder machinery.
    pub machinery: RudderMachinery,
    /// Step, s.
    pub h: f64,
    /// Duration, s.
    pub duration: f64,
    /// Start of the metrics window, s.
    pub t_metrics: f64,
    /// Record every n-th step (0 = no series).
    pub decimate: usize,
}

impl Default for AutopilotConfig {
    /// Naval vessel at 7 m/s, PID (w_n 0.1 rad/s, zeta 1), EKF, a 30 deg course change at 300 s,
    /// Hs 2.5 m, T1 7.5 s, chi 135 deg, yaw RAO 0.3, compass 0.2 deg at 10 Hz, 1200 s at 0.05 s.
    fn default() -> Self {
        Self {
            plant: PlantKind::Naval,
            speed: 7.0,
            controller: ControllerKind::Pid { w_n: 0.1, zeta: 1.0, integral_ratio: 0.1 },
            filter: FilterKind::Ekf { lambda: 0.1, q: [1e-8, 1e-9] },
            reference: [0.1, 1.0, 1.5f64.to_radians(), 0.5f64.to_radians()],
            changes: vec![(300.0, 30f64.to_radians())],
            hs: 2.5,
            t1: 7.5,
            chi: 135f64.to_radians(),
            yaw_rao: 0.3,
            n_components: 200,
            w_band: [0.2, 3.0],
            roll_waves: true,
            compass_sigma: 0.2f64.to_radians(),
            compass_every: 2,
            machinery: RudderMachinery::default(),
            h: 0.05,
            duration: 1200.0,
            t_metrics: 600.0,
            decimate: 10,
        }
    }
}

/// Channels of [`AutopilotRun::data`].
pub const AUTOPILOT_CHANNELS: [&str; 12] =
    ["t", "psi", "psi_d", "psi_meas", "psi_hat", "r", "r_hat", "delta", "delta_cmd", "phi", "psi_w", "omega_hat"];

/// Metrics of one [`autopilot_run`] over `t >= t_metrics`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotMetrics {
    /// RMS heading error `ssa(psi - psi_d)`, rad.
    pub rms_heading_error: f64,
    /// RMS rudder angle, rad.
    pub rms_rudder: f64,
    /// RMS rudder rate `(delta_k - delta_{k-1}) / h`, rad/s.
    pub rms_rudder_rate: f64,
    /// Peak |rudder angle|, rad.
    pub max_rudder: f64,
    /// RMS error of the filtered heading against the low-frequency heading, rad.
    pub rms_estimate_error: f64,
    /// Standard deviation of the wave-frequency yaw, rad.
    pub std_psi_w: f64,
    /// Overshoot beyond the new heading of the first course change (>= 0; 0 without one), rad.
    pub course_change_overshoot: f64,
    /// Peak encounter frequency of the yaw motion, rad/s.
    pub omega_e_peak: f64,
    /// Final online estimate of the encounter frequency, rad/s.
    pub omega_hat_final: f64,
    /// Nomoto gain K the controller and the filter were designed on, 1/s.
    pub nomoto_k: f64,
    /// Nomoto time constant T, s.
    pub nomoto_t: f64,
}

/// Result of [`autopilot_run`].
#[derive(Debug, Clone, PartialEq)]
pub struct AutopilotRun {
    /// Row-major series of [`AUTOPILOT_CHANNELS`] (empty when `decimate = 0`).
    pub data: Vec<f64>,
    /// Rows of `data`.
    pub rows: usize,
    /// Metrics over `t >= t_metrics`.
    pub metrics: AutopilotMetrics,
    /// Nomoto model the controller and EKF were designed on.
    pub nomoto: Nomoto,
    /// Peak encounter frequency of the yaw motion, rad/s.
    pub omega_e_peak: f64,
}

enum Ctrl {
    Pid(PidHeading),
    Smc(HeadingSmc),
}

impl Ctrl {
    fn step(&mut self, psi: f64, r: f64, sp: &HeadingSetpoint) -> f64 {
        match self {
            Self::Pid(c) => c.step(psi, r, sp),
            Self::Smc(c) => c.step(psi, r, sp),
        }
    }
}

enum Est {
    Raw,
    Notch { psi: Box<WaveFilter>, r: Box<WaveFilter>, adaptive: bool },
    Ekf(Box<HeadingEkf>),
}

impl AutopilotConfig {
    fn validate(&self) -> Result<usize> {
        check::positive("speed", self.speed)?;
        check::positive("h", self.h)?;
        check::non_negative("hs", self.hs)?;
        check::positive("t1", self.t1)?;
        check::finite("chi", self.chi)?;
        check::non_negative("yaw_rao", self.yaw_rao)?;
        check::non_negative("compass_sigma", self.compass_sigma)?;
        check::non_negative("t_metrics", self.t_metrics)?;
        if self.compass_every == 0 {
            return Err(MarineError::config("compass_every", 0, "an integer >= 1"));
        }
        if self.n_components < 2 || self.n_components > 100_000 {
            return Err(MarineError::config("n_components", self.n_components, "2 to 100000 components"));
        }
        let n = crate::caps::steps_of("duration", self.duration, self.h, 1e8)?;
        if self.t_metrics >= self.duration {
            return Err(MarineError::config("t_metrics", self.t_metrics, format!("< duration = {}", self.duration)));
        }
        for (i, (t, p)) in self.changes.iter().enumerate() {
            check::non_negative(&format!("changes[{i}].t"), *t)?;
            check::finite(&format!("changes[{i}].psi"), *p)?;
            if i > 0 && *t < self.changes[i - 1].0 {
                return Err(MarineError::config(format!("changes[{i}].t"), t, "time-ordered course changes"));
            }
        }
        Ok(n)
    }
}

/// Peak frequency of the wave-slope spectrum of the MPM sea, `w = (4 B)^{1/4}`,
/// `B = 691 / T1^4` (maximum of `w^4 S(w) ~ w^-1 exp(-B w^-4)`), rad/s.
pub fn slope_peak_frequency(t1: f64) -> f64 {
    (4.0 * 691.0 / t1.powi(4)).powf(0.25)
}

/// Runs one closed-loop autopilot case with `seed` (wave phases and compass noise).
pub fn autopilot_run(cfg: &AutopilotConfig, seed: u64) -> Result<AutopilotRun> {
    let n = cfg.validate()?;
    let h = cfg.h;
    let m = &cfg.machinery;
    let (mut plant, nomoto): (Box<dyn YawPlant>, Nomoto) = match cfg.plant {
        PlantKind::Naval => {
            let v = NavalVessel::mss();
            let nom = nomoto_from_naval(&v, cfg.speed)?;
            let stiff = v.params().roll_stiffness();
            let mut p = NavalPlant::new(v, cfg.speed)?;
            if cfg.roll_waves && cfg.hs > 0.0 {
                let wave = RaoMoment::new(
                    cfg.hs,
                    cfg.t1,
                    cfg.chi,
                    cfg.speed,
                    stiff,
                    cfg.w_band[0],
                    cfg.w_band[1],
                    cfg.n_components,
                    h,
                    seed,
                )?;
                p = p.with_roll_wave(wave);
            }
            (Box::new(p), nom)
        }
        PlantKind::Nomoto { k, t } => {
            let nom = Nomoto::new(k, t)?;
            (Box::new(NomotoPlant { model: nom, psi: 0.0, r: 0.0 }), nom)
        }
    };
    let mut yaw_wave = if cfg.hs > 0.0 && cfg.yaw_rao > 0.0 {
        Some(RaoMoment::new(
            cfg.hs,
            cfg.t1,
            cfg.chi,
            cfg.speed,
            cfg.yaw_rao,
            cfg.w_band[0],
            cfg.w_band[1],
            cfg.n_components,
            h,
            seed,
        )?)
    } else {
        None
    };
    let sigma_w = yaw_wave.as_ref().map_or(0.0, RaoMoment::std);
    let w_e = encounter_frequency(slope_peak_frequency(cfg.t1), cfg.speed, cfg.chi).abs().max(0.05);
    let [rw, rz, r_max, a_max] = cfg.reference;
    let mut reference = HeadingReference::new(rw, rz, r_max, a_max, h, 0.0)?;
    let mut ctrl = match cfg.controller {
        ControllerKind::Pid { w_n, zeta, integral_ratio } => {
            let g = PidHeadingGains::pole_placement(&nomoto, w_n, zeta, integral_ratio)?;
            Ctrl::Pid(PidHeading::new(nomoto, g, m.max_angle, h)?)
        }
        ControllerKind::Smc(g) => Ctrl::Smc(HeadingSmc::new(nomoto, g, m.max_angle, h)?),
    };
    let mut est = match cfg.filter {
        FilterKind::None => Est::Raw,
        FilterKind::NotchLowPass { zeta, t_lp, adaptive } => Est::Notch {
            psi: Box::new(WaveFilter::new(&[w_e], zeta, Some(t_lp), h, 0.0)?),
            r: Box::new(WaveFilter::new(&[w_e], zeta, Some(t_lp), h, 0.0)?),
            adaptive,
        },
        FilterKind::Ekf { lambda, q } => {
            let e = HeadingEkfConfig {
                k: nomoto.k,
                t: nomoto.t,
                n3: 0.0,
                omega0: w_e,
                lambda,
                k_w: 1.0,
                // stationary variance K_w^2 q_w / (4 lambda w0) of the wave model = sigma_w^2
                q: [4.0 * lambda * w_e * sigma_w.max(1e-4).powi(2), q[0], q[1]],
                r: cfg.compass_sigma.max(1e-4).powi(2),
                h,
                psi0: 0.0,
                p0: [1e-3, 1e-3, 1e-3, 1e-5, 1e-4],
            };
            Est::Ekf(Box::new(HeadingEkf::new(e)?))
        }
    };
    let mut observer = WaveFreqObserver::new(WaveFreqObserverConfig {
        lambda: 1.0,
        gamma: 0.02,
        w_min: 0.2,
        w_max: 3.0,
        w0: w_e.clamp(0.2, 3.0),
        h,
        ..WaveFreqObserverConfig::default()
    })?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(11);

    let rows = n.checked_div(cfg.decimate).map_or(0, |q| q + 1);
    let mut data = Vec::with_capacity(rows * AUTOPILOT_CHANNELS.len());
    let (mut delta, mut delta_prev) = (0.0, 0.0);
    let (mut psi_w_prev, mut y_held) = (0.0, 0.0);
    let mut change = 0usize;
    let mut psi_cmd = 0.0;
    let (mut s_e, mut s_d, mut s_dr, mut s_est, mut d_max, mut cnt) = (0.0, 0.0, 0.0, 0.0, 0.0_f64, 0usize);
    let first_change = cfg.changes.first().copied();
    let mut overshoot = 0.0_f64;
    for k in 0..=n {
        crate::parallel::check_interrupt_at(k as u64, "autopilot run")?;
        let t = k as f64 * h;
        while change < cfg.changes.len() && cfg.changes[change].0 <= t {
            psi_cmd = cfg.changes[change].1;
            change += 1;
        }
        let psi_w = yaw_wave.as_mut().map_or(0.0, RaoMoment::next_value);
        let psi_w_dot = if k == 0 { 0.0 } else { (psi_w - psi_w_prev) / h };
        psi_w_prev = psi_w;
        let (psi, r) = (plant.psi(), plant.r());
        let meas = k % cfg.compass_every == 0;
        if meas {
            let v: f64 = rng.sample(StandardNormal);
            y_held = psi + psi_w + cfg.compass_sigma * v;
        }
        let gyro = r + psi_w_dot;
        let omega_hat = observer.step(y_held)?;
        let (psi_hat, r_hat) = match &mut est {
            Est::Raw => (y_held, gyro),
            Est::Notch { psi: fp, r: fr, adaptive } => {
                if *adaptive {
                    fp.set_notch_frequency(0, omega_hat)?;
                    fr.set_notch_frequency(0, omega_hat)?;
                }
                (fp.step(y_held), fr.step(gyro))
            }
            Est::Ekf(e) => {
                if meas {
                    e.correct(y_held).map_err(|er| er.context(&format!("t = {t} s")))?;
                }
                let x = e.state();
                (x[2], x[3])
            }
        };
        let sp: HeadingSetpoint = reference.step(psi_cmd).into();
        let delta_cmd = ctrl.step(psi_hat, r_hat, &sp);
        if cfg.decimate > 0 && k % cfg.decimate == 0 {
            data.extend_from_slice(&[
                t,
                psi,
                sp.psi_d,
                y_held,
                psi_hat,
                r,
                r_hat,
                delta,
                delta_cmd,
                plant.phi(),
                psi_w,
                omega_hat,
            ]);
        }
        if let Some((t0, target)) = first_change
            && t >= t0
        {
            // the heading command before the first change is 0
            let dir = target.signum();
            overshoot = overshoot.max(dir * ssa(psi - target));
        }
        if t >= cfg.t_metrics {
            let e = ssa(psi - sp.psi_d);
            s_e += e * e;
            s_d += delta * delta;
            s_dr += ((delta - delta_prev) / h).powi(2);
            s_est += ssa(psi_hat - psi).powi(2);
            d_max = d_max.max(delta.abs());
            cnt += 1;
        }
        if k == n {
            break;
        }
        delta_prev = delta;
        delta = m.step(delta, delta_cmd, h);
        if let Est::Ekf(e) = &mut est {
            e.predict(delta).map_err(|er| er.context(&format!("t = {t} s")))?;
        }
        plant.step(delta, h).map_err(|er| er.context(&format!("t = {t} s")))?;
    }
    let c = cnt.max(1) as f64;
    let metrics = AutopilotMetrics {
        rms_heading_error: (s_e / c).sqrt(),
        rms_rudder: (s_d / c).sqrt(),
        rms_rudder_rate: (s_dr / c).sqrt(),
        max_rudder: d_max,
        rms_estimate_error: (s_est / c).sqrt(),
        std_psi_w: sigma_w,
        course_change_overshoot: if first_change.is_some() { overshoot.max(0.0) } else { 0.0 },
        omega_e_peak: w_e,
        omega_hat_final: observer.omega(),
        nomoto_k: nomoto.k,
        nomoto_t: nomoto.t,
    };
    Ok(AutopilotRun { rows: data.len() / AUTOPILOT_CHANNELS.len(), data, metrics, nomoto, omega_e_peak: w_e })
}

/// Runs `cfgs[i]` with `seeds[i]` on `threads` threads; results in input order (bit-identical
/// for any thread count: each run is a pure function of its configuration and seed).
pub fn autopilot_batch(cfgs: &[AutopilotConfig], seeds: &[u64], threads: usize) -> Result<Vec<AutopilotRun>> {
    check::len("seeds", seeds.len(), cfgs.len())?;
    let pool = crate::parallel::pool(threads)?;
    crate::parallel::progress_expect(cfgs.len());
    pool.install(|| {
        cfgs.par_iter()
            .zip(seeds.par_iter())
            .enumerate()
            .map(|(i, (c, &s))| {
                let _job = crate::parallel::job("autopilot batch")?;
                autopilot_run(c, s).map_err(|e| e.context(&format!("run {i}")))
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calm_water_course_change_settles_on_the_new_heading() {
        let cfg = AutopilotConfig { hs: 0.0, compass_sigma: 0.0, duration: 900.0, ..AutopilotConfig::default() };
        let r = autopilot_run(&cfg, 1).unwrap();
        let last = &r.data[(r.rows - 1) * 12..];
        assert!((last[1] - 30f64.to_radians()).abs() < 0.2f64.to_radians(), "psi {}", last[1].to_degrees());
        assert!(r.metrics.course_change_overshoot < 3f64.to_radians());
    }

    #[test]
    fn wave_filtering_reduces_rudder_activity() {
        let base = AutopilotConfig { duration: 900.0, t_metrics: 400.0, changes: vec![], ..Default::default() };
        let raw = autopilot_run(&AutopilotConfig { filter: FilterKind::None, ..base.clone() }, 3).unwrap();
        let ekf = autopilot_run(&base, 3).unwrap();
        let notch = autopilot_run(
            &AutopilotConfig {
                filter: FilterKind::NotchLowPass { zeta: 0.1, t_lp: 2.0, adaptive: false },
                ..base.clone()
            },
            3,
        )
        .unwrap();
        let rr = raw.metrics.rms_rudder_rate;
        assert!(ekf.metrics.rms_rudder_rate < 0.5 * rr, "{} vs {rr}", ekf.metrics.rms_rudder_rate);
        assert!(notch.metrics.rms_rudder_rate < rr);
        // batch = single runs, any thread count
        let b1 = autopilot_batch(&[base.clone(), base.clone()], &[3, 4], 1).unwrap();
        let b2 = autopilot_batch(&[base.clone(), base], &[3, 4], 2).unwrap();
        assert_eq!(b1, b2);
        assert_eq!(b1[0], ekf);
    }
}
