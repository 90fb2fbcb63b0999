//! Closed-loop case study of Sec 3.2.8 (Tables 3.3-3.4, Figs 3.11-3.13): one run
//! ([`run_case`]) and the seeds x cases x controllers batch ([`run_study`]).
//!
//! Time line (scenario `fin_rudder_roll_damping.toml`): fixed-step RK4 with step `h`; the wave
//! disturbance `w_H` and the actuator positions are held constant over each step (zero-order hold);
//! the controller is evaluated once per step on the measured state (no sensor noise), is off
//! (commands zero, actuators driven back to zero) for `t < t_on`, and the heading set-point steps
//! from 0 to `psi_ref` at `t_step`. The desired heading `psi_d` is either that step itself
//! (`heading_reference = None`) or the step passed through the third-order heading reference
//! model with rate and acceleration limits of [`crate::control::autopilot::HeadingReference`]
//! (Fossen 2021 eq. 12.11, [`HeadingReferenceSpec`]). The plant state keeps the heading `psi` in
//! `x[4]`; controllers receive `x[4] = psi_tilde = ssa(psi - psi_d)`.
//!
//! Metric (eq 3.86): `RSR = 100 (1 - S_c / S_u)`, `S` = RMS of roll (and of roll rate) over
//! `[t_on, t_end]`, controlled run vs an uncontrolled run with the **same seed** (same disturbance
//! realisation) over the same window [ASSUMED: the thesis does not state the window].
//!
//! The batch runs every (case, seed, controller) job on an explicit rayon `ThreadPool`; each job
//! is a pure function of its inputs and results are collected in job order, so the output is
//! bit-identical for any thread count.

use nalgebra::{SVector, Vector2};
use rayon::prelude::*;

use crate::control::autopilot::HeadingReference;
use crate::error::{MarineError, Result, check};
use crate::math::ssa;
use crate::rolldamp::affine::AffineSystem;
use crate::rolldamp::baseline::{FinPd, RudderPid};
use crate::rolldamp::disturbance::Disturbance;
use crate::rolldamp::smc::{MimoSmc, SmcOutput};

/// Actuator servo: advances the actual actuator value towards a command over one step.
pub trait Servo {
    /// New actuator value after a step `h` (s) from `z` towards `cmd`.
    fn step(&self, z: f64, cmd: f64, h: f64) -> f64;
    /// `(max value, max rate)` of the actuator.
    fn limits(&self) -> (f64, f64);
}

/// Rate- and magnitude-limited servo without lag: `z+ = clamp(z + clamp(cmd - z, +-rate h), +-max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLimitedServo {
    /// Magnitude limit (rad or N).
    pub max: f64,
    /// Rate limit (per s).
    pub rate: f64,
}

impl RateLimitedServo {
    /// Validated constructor.
    pub fn new(max: f64, rate: f64) -> Result<Self> {
        check::positive("servo.max", max)?;
        check::positive("servo.rate", rate)?;
        Ok(Self { max, rate })
    }
}

impl Servo for RateLimitedServo {
    #[inline]
    fn step(&self, z: f64, cmd: f64, h: f64) -> f64 {
        let c = cmd.clamp(-self.max, self.max);
        (z + (c - z).clamp(-self.rate * h, self.rate * h)).clamp(-self.max, self.max)
    }
    fn limits(&self) -> (f64, f64) {
        (self.max, self.rate)
    }
}

/// Third-order heading reference model on the heading set-point (bandwidth, damping, limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingReferenceSpec {
    /// Bandwidth `w`, rad/s (> 0).
    pub w: f64,
    /// Relative damping `zeta` (> 0).
    pub zeta: f64,
    /// Yaw-rate limit `r_max`, rad/s (> 0).
    pub r_max: f64,
    /// Yaw-acceleration limit `a_max`, rad/s^2 (> 0).
    pub a_max: f64,
}

impl HeadingReferenceSpec {
    /// The reading used for the thesis' Fig 3.12 run (docs/decisions/rolldamp.md): the course
    /// autopilot's default reference model (`course::run`), `w = 0.1` rad/s, `zeta = 1`,
    /// `r_max = 1.5 deg/s`, `a_max = 0.5 deg/s^2` (the 10-deg step stays in its linear range:
    /// peak rate 0.27 deg/s, peak acceleration 0.023 deg/s^2).
    pub fn thesis() -> Self {
        Self { w: 0.1, zeta: 1.0, r_max: 1.5f64.to_radians(), a_max: 0.5f64.to_radians() }
    }

    /// The reference model at rest at `psi0`, stepped every `h` s.
    pub fn build(&self, h: f64, psi0: f64) -> Result<HeadingReference> {
        HeadingReference::new(self.w, self.zeta, self.r_max, self.a_max, h, psi0)
    }
}

/// Time line of one run (s, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timeline {
    /// Step, s.
    pub h: f64,
    /// Duration, s.
    pub duration: f64,
    /// Controller start, s.
    pub t_on: f64,
    /// Heading-reference step time, s.
    pub t_step: f64,
    /// Heading reference after the step, rad.
    pub psi_ref: f64,
    /// Heading reference model on the set-point step (`None`: `psi_d` is the step itself).
    pub heading_reference: Option<HeadingReferenceSpec>,
    /// Record every `record_every`-th step (0 = record nothing).
    pub record_every: usize,
}

impl Timeline {
    /// The thesis' time line: 1000 s at 100 Hz, controller on at 300 s, 10 deg step at 600 s
    /// through the heading reference model [`HeadingReferenceSpec::thesis`].
    pub fn thesis(record_every: usize) -> Self {
        Self {
            h: 0.01,
            duration: 1000.0,
            t_on: 300.0,
            t_step: 600.0,
            psi_ref: 10f64.to_radians(),
            heading_reference: Some(HeadingReferenceSpec::thesis()),
            record_every,
        }
    }

    /// Validates the fields.
    pub fn validate(&self) -> Result<()> {
        check::positive("timeline.h", self.h)?;
        check::positive("timeline.duration", self.duration)?;
        check::in_range("timeline.t_on", self.t_on, 0.0, self.duration)?;
        check::non_negative("timeline.t_step", self.t_step)?;
        check::finite("timeline.psi_ref", self.psi_ref)?;
        if let Some(r) = &self.heading_reference {
            // the reference model's own field names (`reference.w`), under the field that holds it
            r.build(self.h, 0.0).map_err(|e| e.context("heading_reference"))?;
        }
        if self.duration / self.h > 1e9 {
            return Err(MarineError::config("timeline.h", self.h, "a step giving at most 1e9 steps"));
        }
        Ok(())
    }

    fn n_steps(&self) -> usize {
        (self.duration / self.h).round() as usize
    }
}

/// Controller of a run.
#[derive(Debug, Clone)]
pub enum Law<N> {
    /// Actuators held at zero (uncontrolled reference run).
    Open,
    /// MIMO sliding mode (eq 3.85).
    Mimo(MimoSmc<N>),
    /// Rudder-only PID heading autopilot.
    RudderPid(RudderPid),
    /// Fins-only PD roll damper.
    FinPd(FinPd),
}

impl<N> Law<N> {
    /// Short name used in tables (`open`, `mimo_smc`, `rudder_pid`, `fin_pd`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Open => "open",
            Self::Mimo(_) => "mimo_smc",
            Self::RudderPid(_) => "rudder_pid",
            Self::FinPd(_) => "fin_pd",
        }
    }
}

/// Recorded channels of one run (every `record_every`-th step) and summary statistics.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseRun {
    /// Time, s.
    pub t: Vec<f64>,
    /// States `[v, p, r, phi, psi]` (m/s, rad/s, rad/s, rad, rad), row per sample.
    pub x: Vec<[f64; 5]>,
    /// Heading reference, rad.
    pub psi_d: Vec<f64>,
    /// Actual actuator values `[delta_rud (rad), N_fins (N)]`.
    pub u: Vec<[f64; 2]>,
    /// Commanded actuator values before saturation.
    pub u_cmd: Vec<[f64; 2]>,
    /// Disturbance `w_H`.
    pub w: Vec<[f64; 2]>,
    /// Sliding variables (MIMO law only; zero otherwise), rad/s.
    pub s: Vec<[f64; 2]>,
    /// Switching gains (MIMO law only), rad/s^2.
    pub k: Vec<[f64; 2]>,
    /// Boundary-layer widths used (MIMO law only), rad/s.
    pub eps: Vec<[f64; 2]>,
    /// Internal coordinate `eta = w_eta . x` (with `psi_tilde`), if a row was given.
    pub eta: Vec<f64>,
    /// RMS of roll over `[t_on, t_end]`, rad.
    pub rms_phi: f64,
    /// RMS of roll rate over `[t_on, t_end]`, rad/s.
    pub rms_p: f64,
    /// Peak |actuator| `[rad, N]` over the run.
    pub peak_u: [f64; 2],
    /// Peak |actuator rate| `[rad/s, N/s]` over the run.
    pub peak_rate: [f64; 2],
}

/// Runs one case: plant `plant`, controller `law`, servos, disturbance, time line. `w_eta`
/// (optional) is the internal-coordinate row recorded as `eta`.
pub fn run_case<S, N, R, F>(
    plant: &S,
    law: &Law<N>,
    rudder: &R,
    fins: &F,
    mut dist: Disturbance,
    tl: &Timeline,
    w_eta: Option<&SVector<f64, 5>>,
) -> Result<CaseRun>
where
    S: AffineSystem<5, 2>,
    N: AffineSystem<5, 2> + Clone,
    R: Servo,
    F: Servo,
{
    tl.validate()?;
    let mut law = law.clone();
    if let Law::RudderPid(p) = &mut law {
        p.reset();
    }
    let n = tl.n_steps();
    let h = tl.h;
    let cap = n.checked_div(tl.record_every).map_or(0, |c| c + 1);
    let mut run = CaseRun {
        t: Vec::with_capacity(cap),
        x: Vec::with_capacity(cap),
        psi_d: Vec::with_capacity(cap),
        u: Vec::with_capacity(cap),
        u_cmd: Vec::with_capacity(cap),
        w: Vec::with_capacity(cap),
        s: Vec::with_capacity(cap),
        k: Vec::with_capacity(cap),
        eps: Vec::with_capacity(cap),
        eta: Vec::with_capacity(cap),
        ..CaseRun::default()
    };
    let mut x = SVector::<f64, 5>::zeros();
    let mut act = Vector2::<f64>::zeros();
    let mut reference = tl.heading_reference.map(|r| r.build(h, 0.0)).transpose()?;
    let (mut s_phi, mut s_p, mut n_win) = (0.0, 0.0, 0usize);
    for k in 0..n {
        crate::parallel::check_interrupt_at(k as u64, "roll-damping run")?;
        let t = h * k as f64;
        let w = dist.next_value();
        let set_point = if t >= tl.t_step { tl.psi_ref } else { 0.0 };
        let psi_d = match &mut reference {
            Some(r) => r.step(set_point)[0],
            None => set_point,
        };
        let mut xc = x;
        xc[4] = ssa(x[4] - psi_d);
        let on = t >= tl.t_on;
        let mut smc_out =
            SmcOutput { u: Vector2::zeros(), s: Vector2::zeros(), k: Vector2::zeros(), eps: Vector2::zeros() };
        let cmd = if on {
            match &mut law {
                Law::Open => Vector2::zeros(),
                Law::Mimo(c) => {
                    smc_out = c.control(&xc)?;
                    smc_out.u
                }
                Law::RudderPid(p) => Vector2::new(p.control(&xc, h), 0.0),
                Law::FinPd(p) => p.control(&xc),
            }
        } else {
            Vector2::zeros()
        };
        if !cmd.iter().all(|c| c.is_finite()) {
            return Err(MarineError::numerical(
                "rolldamp.run_case",
                format!("non-finite command {cmd:?} at t = {t} s, x = {:?}", x.as_slice()),
            ));
        }
        let prev = act;
        act = Vector2::new(rudder.step(act[0], cmd[0], h), fins.step(act[1], cmd[1], h));
        for j in 0..2 {
            run.peak_u[j] = run.peak_u[j].max(act[j].abs());
            run.peak_rate[j] = run.peak_rate[j].max((act[j] - prev[j]).abs() / h);
        }
        if tl.record_every > 0 && k % tl.record_every == 0 {
            run.t.push(t);
            run.x.push([x[0], x[1], x[2], x[3], x[4]]);
            run.psi_d.push(psi_d);
            run.u.push([act[0], act[1]]);
            run.u_cmd.push([cmd[0], cmd[1]]);
            run.w.push([w[0], w[1]]);
            run.s.push([smc_out.s[0], smc_out.s[1]]);
            run.k.push([smc_out.k[0], smc_out.k[1]]);
            run.eps.push([smc_out.eps[0], smc_out.eps[1]]);
            if let Some(we) = w_eta {
                run.eta.push(we.dot(&xc));
            }
        }
        if on {
            s_phi += x[3] * x[3];
            s_p += x[1] * x[1];
            n_win += 1;
        }
        let f = |xx: &SVector<f64, 5>| plant.x_dot(xx, &act, &w);
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (0.5 * h)));
        let k3 = f(&(x + k2 * (0.5 * h)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(MarineError::numerical(
                "rolldamp.run_case",
                format!("state diverged at t = {t} s: {:?}", x.as_slice()),
            ));
        }
    }
    let nw = n_win.max(1) as f64;
    run.rms_phi = (s_phi / nw).sqrt();
    run.rms_p = (s_p / nw).sqrt();
    Ok(run)
}

/// One row of the study: a (case, seed, controller) job with its uncontrolled reference.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// Index of the case (disturbance set-up) in the input list.
    pub case: usize,
    /// Seed of the disturbance realisation.
    pub seed: u64,
    /// Index of the controller in the input list.
    pub law: usize,
    /// Controlled roll RMS, rad.
    pub rms_phi_c: f64,
    /// Uncontrolled roll RMS (same seed, same window), rad.
    pub rms_phi_u: f64,
    /// Controlled roll-rate RMS, rad/s.
    pub rms_p_c: f64,
    /// Uncontrolled roll-rate RMS, rad/s.
    pub rms_p_u: f64,
    /// RSR of roll (eq 3.86), %.
    pub rsr_phi: f64,
    /// RSR of roll rate, %.
    pub rsr_p: f64,
    /// Peak |actuator| `[rad, N]`.
    pub peak_u: [f64; 2],
    /// Peak |actuator rate| `[rad/s, N/s]`.
    pub peak_rate: [f64; 2],
}

/// RSR (eq 3.86), %: `100 (1 - S_c / S_u)`.
pub fn rsr(s_c: f64, s_u: f64) -> f64 {
    100.0 * (1.0 - s_c / s_u)
}

/// Runs every (case, seed, law) combination on a pool of `threads` threads. `laws[case]` lists
/// the controllers of each case; `make_dist(case, seed)` builds the disturbance of a case;
/// uncontrolled runs are done once per (case, seed).
/// Rows are ordered by case, then seed, then law.
pub fn run_study<S, N, R, F, D>(
    plant: &S,
    laws: &[Vec<Law<N>>],
    rudder: &R,
    fins: &F,
    n_cases: usize,
    seeds: &[u64],
    make_dist: D,
    tl: &Timeline,
    threads: usize,
) -> Result<Vec<StudyRow>>
where
    S: AffineSystem<5, 2> + Sync,
    N: AffineSystem<5, 2> + Clone + Send + Sync,
    R: Servo + Sync,
    F: Servo + Sync,
    D: Fn(usize, u64) -> Result<Disturbance> + Sync,
{
    if laws.len() != n_cases {
        return Err(MarineError::config("laws", format!("{} cases", laws.len()), format!("{n_cases} cases")));
    }
    let pool = crate::parallel::pool(threads)?;
    let mut tl = *tl;
    tl.record_every = 0;
    let open: Law<N> = Law::Open;
    // job list: (case, seed, Some(law) | None for the uncontrolled run)
    let mut jobs: Vec<(usize, u64, Option<usize>)> = Vec::new();
    for c in 0..n_cases {
        for &sd in seeds {
            jobs.push((c, sd, None));
            for l in 0..laws[c].len() {
                jobs.push((c, sd, Some(l)));
            }
        }
    }
    crate::parallel::progress_expect(jobs.len());
    let runs: Vec<Result<CaseRun>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(c, sd, l)| {
                let _job = crate::parallel::job("roll-damping study")?;
                let dist = make_dist(c, sd)?;
                let law = l.map_or(&open, |i| &laws[c][i]);
                run_case(plant, law, rudder, fins, dist, &tl, None)
            })
            .collect()
    });
    let mut rows = Vec::new();
    let mut unc: Option<CaseRun> = None;
    for (job, run) in jobs.iter().zip(runs) {
        let run = run?;
        match job.2 {
            None => unc = Some(run),
            Some(l) => {
                let u = unc
                    .as_ref()
                    .ok_or_else(|| MarineError::numerical("rolldamp.run_study", "missing uncontrolled run"))?;
                rows.push(StudyRow {
                    case: job.0,
                    seed: job.1,
                    law: l,
                    rms_phi_c: run.rms_phi,
                    rms_phi_u: u.rms_phi,
                    rms_p_c: run.rms_p,
                    rms_p_u: u.rms_p,
                    rsr_phi: rsr(run.rms_phi, u.rms_phi),
                    rsr_p: rsr(run.rms_p, u.rms_p),
                    peak_u: run.peak_u,
                    peak_rate: run.peak_rate,
                });
            }
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_respects_both_limits() {
        let s = RateLimitedServo::new(0.5, 0.2).unwrap();
        let mut z = 0.0;
        let mut zs = Vec::new();
        for k in 0..1000 {
            let prev = z;
            z = s.step(z, if k < 500 { 10.0 } else { -10.0 }, 0.01);
            assert!(z.abs() <= 0.5 && (z - prev).abs() <= 0.2 * 0.01 + 1e-15);
            zs.push(z);
        }
        assert_eq!(zs[300], 0.5); // 0.5 reached after 2.5 s
        assert!((zs[10] - 0.2 * 0.11).abs() < 1e-15);
    }

    #[test]
    fn rsr_definition() {
        assert_eq!(rsr(1.0, 4.0), 75.0);
    }
}
