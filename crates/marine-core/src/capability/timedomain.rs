//! Time-domain DP capability (DNV-ST-0111 Level-3 style): closed-loop simulations with the
//! built-in PID DP controller and a binary search on the environment level per direction.
//!
//! For each direction `beta` the environment comes from (relative to the bow, 0 = from ahead,
//! pi/2 = from starboard; the vessel holds heading 0 so this is also the NED direction) and a
//! level `L` of the environment relation (wind speed `V_w`, `H_s`, current `V_c`, peak period
//! `T_p`), one run per seed simulates, with the [`crate::sim`] engine (RK4 plant step `dt`):
//!
//! * the vessel model ([`Vessel3`], current through `nu_r`, eq 2.29) and its thrusters
//!   ([`ThrusterBank`]: first-order thrust response, saturation, azimuth rate limits);
//! * the built-in station keeping of [`DpSystemSpec::station_keeping`] (body-frame PID, gains
//!   [`crate::control::PidGains::from_bandwidth`] with `omega_n`, `zeta`;
//!   weighted pseudo-inverse allocation with saturation afterwards) fed by the default sensor
//!   suite (GNSS 1 Hz, 0.5 m noise; compass), with state or low-passed measured feedback;
//! * wind: the coefficient model ([`WindModel`], Isherwood or Blendermann) with the relative
//!   wind of eq (2.26), mean speed `V_w(L)` plus gusts synthesised from a Harris or NORSOK
//!   spectrum ([`GustingWind`], evaluated at the mid-point of each plant step and held);
//! * waves: a JONSWAP sea `(H_s(L), T_p(L), gamma)` from the same direction, synthesised with
//!   [`WaveField`]; the slowly-varying drift by Newman's approximation
//!   ([`slowly_varying_drift_series`], heading frozen at the set-point, sampled every plant
//!   step, linear in between) from a drift-coefficient table; the wave-frequency motion by the
//!   second-order model of eq (4.4) ([`BasicEnvironment`]) with `w0 = 2 pi / T_p` and a stationary
//!   standard deviation `H_s * wf_std_per_hs` (surge part times `|cos beta|`, sway and yaw parts
//!   times `|sin beta|`), added to the measurements only;
//! * current `V_c(L)` flowing towards `beta + current_offset + pi`.
//!
//! Loads and current are ramped in linearly over `ramp` seconds (`r(t) = min(1, t / ramp)`
//! multiplies wind and drift loads and the current velocity) so that the PID integrator can
//! build up; the footprint is taken over `t >= transient`. Footprint of one run: maximum and
//! 95 % (empirical, linear interpolation) of the radius `sqrt(N^2 + E^2)` of the low-frequency
//! position, maximum `|psi|`. The level passes when the **seed statistic** (the maximum over
//! seeds, or a quantile with linear interpolation) of the per-seed maximum radius and maximum
//! heading deviation is within the limits.
//!
//! Every seed is used at every level (common random numbers), so the criterion varies smoothly
//! with the level; it is still random, so the bisection finds *a* boundary of the sampled
//! criterion, which is monotone only approximately. Runs are independent pure functions of
//! `(beta, level, seed)`; directions and seeds run in parallel with rayon and results are
//! collected in order, so the output is bit-identical for any thread count.

use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;

use super::EnvRelation;
use crate::actuator::{ThrusterBank, ThrusterSpec};
use crate::control::PidForm;
use crate::dpsystem::{
    AllocSpec, DpLog, DpSystem, DpSystemSpec, EkfSpec, EstimatorSpec, LawSpec, PidGainSpec, ReferenceSpec,
};
use crate::error::{MarineError, Result, check};
use crate::math::ssa;
use crate::sim::{
    BasicEnvironment, BasicEnvironmentSpec, Environment, SensorSuiteSpec, Setpoints, SimConfig, Simulation, WfDof,
    WindLoad,
};
use crate::vessel::Vessel3;
use crate::waves::{
    Discretisation, JonswapNormalisation, Outside, RaoTable, Spectrum, SynthesisOptions, WaveField,
    slowly_varying_drift_series,
};
use crate::wind::{GustSpectrum, GustingWind, WindModel};

/// Gust model of the time-domain wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gust {
    /// Constant mean wind.
    None,
    /// Harris spectrum with surface drag coefficient `kappa` and length scale `length` (m).
    Harris {
        /// Surface drag coefficient.
        kappa: f64,
        /// Length scale, m.
        length: f64,
    },
    /// NORSOK / Frøya spectrum at height `z` (m).
    Norsok {
        /// Height above the sea, m.
        z: f64,
    },
}

/// Environment of the time-domain analysis (intensities from the relation).
#[derive(Debug, Clone)]
pub struct TdEnvironmentSpec {
    /// Wind coefficient model (None: no wind).
    pub wind: Option<WindModel>,
    /// Air density, kg/m^3.
    pub rho_a: f64,
    /// Gusts.
    pub gust: Gust,
    /// Number of gust components.
    pub gust_components: usize,
    /// Gust frequency band `(omega_min, omega_max)`, rad/s.
    pub gust_band: (f64, f64),
    /// Drift-coefficient table (3 DOF surge, sway, yaw; heading = encounter angle chi), per unit
    /// amplitude squared, multiplied by `drift_scale` (None: no wave drift).
    pub drift: Option<RaoTable>,
    /// Scale of the drift table (`rho g` for a normalised table), -.
    pub drift_scale: f64,
    /// Number of wave components.
    pub wave_components: usize,
    /// Wave frequency band `(omega_min, omega_max)`, rad/s.
    pub wave_band: (f64, f64),
    /// JONSWAP peak enhancement `gamma` (1 = Pierson-Moskowitz shape).
    pub jonswap_gamma: f64,
    /// Stationary std of the WF motion per metre of `H_s` (m/m, m/m, rad/m).
    pub wf_std_per_hs: Vector3<f64>,
    /// Relative damping `lambda` of the WF model.
    pub wf_lambda: f64,
    /// Whether the current acts (through the vessel model, or the cross flow below).
    pub current: bool,
    /// Quadratic cross-flow current load `[k_x, k_y, k_n]` on the relative velocity
    /// `nu_r = nu - R(psi)^T v_c`: `X = -k_x u_r |u_r|`, `Y = -k_y v_r |v_r|`, `N = -k_n u_r v_r`
    /// (`k_x = rho B T c_xc / 2`, `k_y = rho L T c_yc / 2`, `k_n = rho L^2 T c_nc`: the static
    /// analysis's cross flow, `N = -q_c L^2 T c_nc sin 2b`). With it the hull model sees no
    /// current (its `D` acts on the velocity over ground): an imported vessel's projection
    /// (issue 18), whose linear `D nu_r` is no drag law. `None`: the current through the hull.
    pub cross_flow: Option<Vector3<f64>>,
    /// Direction of the current relative to wind and waves, rad.
    pub current_offset: f64,
    /// Level -> wind speed, Hs, current speed.
    pub relation: EnvRelation,
    /// Peak period per level of the relation, s (> 0).
    pub tp: Vec<f64>,
    /// Ramp time of loads and current, s.
    pub ramp: f64,
}

/// Which statistic over seeds decides whether a level passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeedStatistic {
    /// The worst (largest) excursion over the seeds.
    Worst,
    /// The `q` quantile (linear interpolation between order statistics), `0 < q <= 1`.
    Quantile(f64),
}

/// Run and acceptance settings.
#[derive(Debug, Clone, PartialEq)]
pub struct TdConfig {
    /// Plant step, s.
    pub dt: f64,
    /// Controller sample time, s (multiple of `dt`).
    pub control_dt: f64,
    /// Simulated time per run, s.
    pub duration: f64,
    /// Footprint taken over `t >= transient`, s.
    pub transient: f64,
    /// Keep every n-th plant step of the trajectory for the footprint.
    pub decimate: usize,
    /// Limit of the position excursion radius, m.
    pub radius_limit: f64,
    /// Limit of the heading deviation, rad.
    pub heading_limit: f64,
    /// Seeds of the runs (one run per seed and level).
    pub seeds: Vec<u64>,
    /// Statistic over seeds.
    pub statistic: SeedStatistic,
    /// PID natural frequencies per DOF, rad/s.
    pub omega_n: Vector3<f64>,
    /// PID relative damping.
    pub zeta: f64,
    /// Controller feedback.
    pub feedback: Feedback,
    /// Low-pass time constant of measured feedback, s.
    pub filter_time_constant: f64,
    /// Feed the PID with the wave-filtering EKF's estimate instead of `feedback` (the loop is then
    /// `dpsystem::DpSystem`: EKF of [`crate::dpsystem::ekf_for_vessel`] tuned to the
    /// run's WF motion and sensors, MIMO PID by pole placement with `omega_n`, `zeta`, integral
    /// ratio 0.1, pseudo-inverse allocation).
    pub ekf: bool,
}

impl TdConfig {
    /// The engine settings of one run with `seed`: this grid, starting at rest at the origin.
    fn sim_config(&self, seed: u64) -> SimConfig {
        SimConfig {
            dt: self.dt,
            control_dt: self.control_dt,
            duration: self.duration,
            decimate: self.decimate,
            seed,
            eta0: Vector3::zeros(),
            nu0: Vector3::zeros(),
        }
    }
}

impl Gust {
    /// By name: "none", "harris" (parameters `kappa`, `length` m) or "norsok" (height `z` m, the
    /// first parameter).
    pub fn parse(name: &str, a: f64, b: f64) -> Result<Self> {
        let choices =
            [("none", Self::None), ("harris", Self::Harris { kappa: a, length: b }), ("norsok", Self::Norsok { z: a })];
        check::one_of("time_domain.gust", name, &choices)
    }
}

/// Signals the built-in PID uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feedback {
    /// True low-frequency eta and nu.
    State,
    /// Measured eta through a first-order low-pass of time constant `filter_time_constant`
    /// ([`EstimatorSpec::LowPass`]).
    Measured,
}

impl Feedback {
    /// By name, with whether the EKF closes the loop: "state", "measured" or "ekf" (the state
    /// feedback of the EKF estimate).
    pub fn parse(name: &str) -> Result<(Self, bool)> {
        let choices =
            [("state", (Self::State, false)), ("measured", (Self::Measured, false)), ("ekf", (Self::State, true))];
        check::one_of("time_domain.feedback", name, &choices)
    }
}

/// Footprint of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    /// Largest radius of the low-frequency position from the set-point, m.
    pub max_radius: f64,
    /// 95 % quantile of the radius, m.
    pub radius95: f64,
    /// Largest `|psi - psi_d|`, rad.
    pub max_heading: f64,
    /// North positions over the footprint window (empty unless requested), m.
    pub north: Vec<f64>,
    /// East positions over the footprint window (empty unless requested), m.
    pub east: Vec<f64>,
}

/// Result of the search for one direction.
#[derive(Debug, Clone, PartialEq)]
pub struct TdLimit {
    /// Largest level found to pass (the bottom of the relation if even that fails).
    pub level: f64,
    /// Whether the level is limited (false: the top of the relation passes).
    pub limited: bool,
    /// Seed statistic of the maximum radius at `level`, m.
    pub radius: f64,
    /// Seed statistic of the maximum heading deviation at `level`, rad.
    pub heading: f64,
    /// Number of levels simulated (each with every seed).
    pub evaluations: usize,
}

/// Largest `l` in `[lo, hi]` with `pass(l)`, by bisection to `tol`, for a criterion that is
/// monotone (passes below some level, fails above it).
///
/// Returns `(hi, false)` if `pass(hi)`; `(lo, true)` if `!pass(lo)`; otherwise `(l, true)` with
/// `pass(l)` true and `pass(l')` false for some `l' <= l + tol`. Evaluates `pass` at most
/// `2 + ceil(log2((hi - lo) / tol))` times.
pub fn bisect_level(lo: f64, hi: f64, tol: f64, mut pass: impl FnMut(f64) -> Result<bool>) -> Result<(f64, bool)> {
    check::finite("level.lo", lo)?;
    check::finite("level.hi", hi)?;
    check::positive("tolerance", tol)?;
    if hi < lo {
        return Err(MarineError::config("level.hi", hi, format!(">= lo = {lo}")));
    }
    check_tolerance("tolerance", tol, lo, hi)?;
    if pass(hi)? {
        return Ok((hi, false));
    }
    if !pass(lo)? {
        return Ok((lo, true));
    }
    let (mut a, mut b) = (lo, hi);
    let mut iterations = 0;
    while b - a > tol {
        iterations += 1;
        if iterations > crate::caps::MAX_BISECTIONS {
            return Err(MarineError::solver(
                "bisection",
                "max iterations",
                crate::caps::MAX_BISECTIONS,
                format!("level bracket [{a}, {b}] still wider than tolerance = {tol}"),
            ));
        }
        let m = 0.5 * (a + b);
        if pass(m)? {
            a = m;
        } else {
            b = m;
        }
    }
    Ok((a, true))
}

/// A bisection tolerance on `[lo, hi]` must be at least 1e-12 of the bracket's magnitude: a
/// smaller one is below the floating-point resolution of the level and could never be met.
pub fn check_tolerance(field: &str, tol: f64, lo: f64, hi: f64) -> Result<()> {
    let floor = 1e-12 * lo.abs().max(hi.abs()).max(hi - lo);
    if tol >= floor {
        Ok(())
    } else {
        Err(MarineError::config(
            field,
            tol,
            format!("a tolerance >= {floor:e} (1e-12 of the level range [{lo}, {hi}])"),
        ))
    }
}

/// Empirical quantile with linear interpolation between order statistics (numpy's default
/// "linear" method): `x_(h)` at `h = (n - 1) q`.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let i = h.floor() as usize;
    if i + 1 >= n {
        return v[n - 1];
    }
    v[i] + (h - i as f64) * (v[i + 1] - v[i])
}

/// SplitMix64 of `z` (the project's seed rule, [`crate::parallel::run_seed`]`(z, 0)`), used to
/// derive independent seeds of the stochastic inputs of a run.
fn mix(z: u64) -> u64 {
    crate::parallel::run_seed(z, 0)
}

/// The environment of one run (see the module documentation).
struct TdEnvironment {
    basic: BasicEnvironment,
    wind: Option<WindLoad>,
    gust: Option<GustingWind>,
    mean_wind: f64,
    drift: Vec<Vector3<f64>>,
    dt: f64,
    v_c: Vector2<f64>,
    cross_flow: Option<Vector3<f64>>,
    ramp: f64,
    names: Vec<String>,
}

impl TdEnvironment {
    fn ramp_at(&self, t: f64) -> f64 {
        if self.ramp > 0.0 { (t / self.ramp).clamp(0.0, 1.0) } else { 1.0 }
    }

    fn drift_at(&self, t: f64) -> Vector3<f64> {
        if self.drift.is_empty() {
            return Vector3::zeros();
        }
        let x = (t / self.dt).max(0.0);
        let i = (x.floor() as usize).min(self.drift.len() - 1);
        let j = (i + 1).min(self.drift.len() - 1);
        let w = (x - i as f64).clamp(0.0, 1.0);
        self.drift[i] + (self.drift[j] - self.drift[i]) * w
    }
}

impl Environment for TdEnvironment {
    fn advance(&mut self, t: f64, dt: f64) -> Result<()> {
        self.basic.advance(t, dt)?;
        if let (Some(w), Some(g)) = (self.wind.as_mut(), self.gust.as_ref()) {
            w.speed = g.speed(t + 0.5 * dt).max(0.0);
        } else if let Some(w) = self.wind.as_mut() {
            w.speed = self.mean_wind;
        }
        Ok(())
    }

    fn tau_env(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>) -> Vector3<f64> {
        let mut tau = self.drift_at(t);
        if let Some(w) = &self.wind {
            tau += w.tau(nu[0], nu[1], eta[2]);
        }
        let mut tau = tau * self.ramp_at(t);
        if let Some(k) = &self.cross_flow {
            // the current (ramped in) relative to the hull: nu_r = nu - R(psi)^T v_c
            let v = self.v_c * self.ramp_at(t);
            let (s, c) = eta[2].sin_cos();
            let u_r = nu[0] - (c * v[0] + s * v[1]);
            let v_r = nu[1] - (-s * v[0] + c * v[1]);
            tau += Vector3::new(-k[0] * u_r * u_r.abs(), -k[1] * v_r * v_r.abs(), -k[2] * u_r * v_r);
        }
        tau
    }

    fn current_n(&self, t: f64) -> Vector2<f64> {
        if self.cross_flow.is_some() { Vector2::zeros() } else { self.v_c * self.ramp_at(t) }
    }

    fn motion_wf(&self, t: f64) -> Vector3<f64> {
        self.basic.motion_wf(t)
    }

    fn log_names(&self) -> &[String] {
        &self.names
    }

    fn log(&self, out: &mut [f64]) {
        out[0] = self.wind.as_ref().map_or(0.0, |w| w.speed);
    }
}

/// A time-domain capability problem: vessel, thrusters, environment, run settings.
#[derive(Debug, Clone)]
pub struct TimeDomain {
    vessel: Vessel3,
    thrusters: Vec<ThrusterSpec>,
    env: TdEnvironmentSpec,
    config: TdConfig,
}

impl TimeDomain {
    /// Validates every part (a bad value is a `Config` error naming its field).
    pub fn new(
        vessel: Vessel3,
        thrusters: Vec<ThrusterSpec>,
        env: TdEnvironmentSpec,
        config: TdConfig,
    ) -> Result<Self> {
        ThrusterBank::new(thrusters.clone())?;
        let c = &config;
        check::positive("time_domain.dt", c.dt)?;
        check::positive("time_domain.duration", c.duration)?;
        check::non_negative("time_domain.transient", c.transient)?;
        if c.transient >= c.duration {
            return Err(MarineError::config(
                "time_domain.transient",
                c.transient,
                format!("a time < duration = {} s", c.duration),
            ));
        }
        if c.decimate == 0 {
            return Err(MarineError::config("time_domain.decimate", 0, "an integer >= 1"));
        }
        check::positive("time_domain.radius_limit", c.radius_limit)?;
        check::positive("time_domain.heading_limit", c.heading_limit)?;
        if c.seeds.is_empty() {
            return Err(MarineError::config("time_domain.seeds", "an empty list", "at least one seed"));
        }
        if let SeedStatistic::Quantile(q) = c.statistic
            && !(q > 0.0 && q <= 1.0)
        {
            return Err(MarineError::config("time_domain.quantile", q, "a quantile in (0, 1]"));
        }
        for i in 0..3 {
            check::positive(&format!("time_domain.omega_n[{i}]"), c.omega_n[i])?;
            check::non_negative(&format!("time_domain.wf_std_per_hs[{i}]"), env.wf_std_per_hs[i])?;
        }
        check::positive("time_domain.zeta", c.zeta)?;
        check::positive("time_domain.filter_time_constant", c.filter_time_constant)?;
        check::positive("time_domain.rho_a", env.rho_a)?;
        check::positive("time_domain.wf_lambda", env.wf_lambda)?;
        check::non_negative("time_domain.ramp", env.ramp)?;
        check::finite("environment.current_offset", env.current_offset)?;
        check::positive("time_domain.drift_scale", env.drift_scale)?;
        check::in_range("time_domain.jonswap_gamma", env.jonswap_gamma, 1.0, 20.0)?;
        check::len("relation.tp", env.tp.len(), env.relation.levels().len())?;
        for (i, &tp) in env.tp.iter().enumerate() {
            check::positive(&format!("relation.tp[{i}]"), tp)?;
        }
        if env.wave_components == 0 || env.gust_components == 0 {
            return Err(MarineError::config(
                "time_domain.components",
                format!("waves {}, gusts {}", env.wave_components, env.gust_components),
                "at least one component each",
            ));
        }
        for (name, (lo, hi)) in [("wave_band", env.wave_band), ("gust_band", env.gust_band)] {
            check::positive(&format!("time_domain.{name}[0]"), lo)?;
            if !(hi > lo && hi.is_finite()) {
                return Err(MarineError::config(format!("time_domain.{name}[1]"), hi, format!("a frequency > {lo}")));
            }
        }
        if let Some(d) = &env.drift
            && d.n_dof() != 3
        {
            return Err(MarineError::config("time_domain.drift", d.n_dof(), "a 3-DOF (surge, sway, yaw) table"));
        }
        // controller and grid
        DpSystem::build(&Self::station_keeping(c), &vessel, &thrusters)?;
        c.sim_config(0).grid()?;
        Ok(Self { vessel, thrusters, env, config })
    }

    fn station_keeping(c: &TdConfig) -> DpSystemSpec {
        let estimator = match c.feedback {
            Feedback::State => EstimatorSpec::State,
            Feedback::Measured => EstimatorSpec::LowPass { time_constant: c.filter_time_constant },
        };
        let gains = PidGainSpec::Bandwidth { omega_n: c.omega_n, zeta: c.zeta };
        DpSystemSpec::station_keeping(gains, Vector3::repeat(f64::INFINITY), estimator, c.control_dt)
    }

    /// The run settings.
    pub fn config(&self) -> &TdConfig {
        &self.config
    }

    /// `(V_w, H_s, V_c, T_p)` at level `l`.
    pub fn intensities(&self, l: f64) -> (f64, f64, f64, f64) {
        let (vw, hs, vc) = self.env.relation.at(l);
        // lengths were checked in `new`
        let tp = self.env.relation.interpolate("relation.tp", &self.env.tp, l).unwrap_or(self.env.tp[0]);
        (vw, hs, vc, tp)
    }

    fn environment(&self, beta: f64, level: f64, seed: u64) -> Result<TdEnvironment> {
        let e = &self.env;
        let c = &self.config;
        let (vw, hs, vc, tp) = self.intensities(level);
        let w0 = std::f64::consts::TAU / tp;
        let (sb, cb) = beta.sin_cos();
        let scales = [cb.abs(), sb.abs(), sb.abs()];
        let mut wf = [WfDof { w0, lambda: e.wf_lambda, sigma: 0.0 }; 3];
        for i in 0..3 {
            let std = e.wf_std_per_hs[i] * hs * scales[i];
            wf[i].sigma = std / (e.wf_lambda * w0).sqrt();
        }
        let basic =
            BasicEnvironment::new(BasicEnvironmentSpec { wf, ..BasicEnvironmentSpec::default() }, c.dt, seed, 10)?;
        let beta_w = beta + std::f64::consts::PI; // wind flows towards (heading 0: NED = relative)
        let wind = e.wind.as_ref().map(|m| WindLoad { model: m.clone(), speed: vw, beta_w, rho_a: e.rho_a });
        let gust = match (e.gust, &wind) {
            (_, None) | (Gust::None, _) => None,
            _ if vw <= 0.0 => None,
            (Gust::Harris { kappa, length }, Some(_)) => Some(GustingWind::new(
                &GustSpectrum::Harris { u10: vw, kappa, length },
                e.gust_band.0,
                e.gust_band.1,
                e.gust_components,
                mix(seed ^ 0x6057_6057),
            )?),
            (Gust::Norsok { z }, Some(_)) => Some(GustingWind::new(
                &GustSpectrum::Norsok { u10: vw, z },
                e.gust_band.0,
                e.gust_band.1,
                e.gust_components,
                mix(seed ^ 0x6057_6057),
            )?),
        };
        let (n_steps, _) = c.sim_config(seed).grid()?;
        let drift = match &e.drift {
            Some(table) if hs > 0.0 => {
                let spec = Spectrum::jonswap(hs, tp, e.jonswap_gamma, 0.07, 0.09, JonswapNormalisation::Dnv)?;
                let opts = SynthesisOptions {
                    n_components: e.wave_components,
                    omega_min: e.wave_band.0,
                    omega_max: e.wave_band.1,
                    discretisation: Discretisation::RandomInBand,
                    beta: beta_w,
                    spreading: None,
                    seed: mix(seed ^ 0x0057_A7E5),
                };
                let field = WaveField::new(&spec, &opts)?;
                let n = usize::try_from(n_steps).unwrap_or(usize::MAX).saturating_add(2);
                let s = slowly_varying_drift_series(
                    table,
                    &field,
                    0.0,
                    e.drift_scale,
                    (0.0, 0.0),
                    (0.0, 0.0),
                    0.0,
                    c.dt,
                    n,
                    Outside::Zero,
                )?;
                s.chunks_exact(3).map(|r| Vector3::new(r[0], r[1], r[2])).collect()
            }
            _ => Vec::new(),
        };
        let v_c = if e.current {
            let (s, co) = (beta + e.current_offset + std::f64::consts::PI).sin_cos();
            Vector2::new(co, s) * vc
        } else {
            Vector2::zeros()
        };
        Ok(TdEnvironment {
            basic,
            wind,
            gust,
            mean_wind: vw,
            drift,
            dt: c.dt,
            v_c,
            cross_flow: e.cross_flow,
            ramp: e.ramp,
            names: vec!["wind_speed".to_owned()],
        })
    }

    /// The EKF-based loop of [`TdConfig::ekf`] for a run whose environment is `env`.
    fn ekf_spec(&self, env: &TdEnvironment) -> DpSystemSpec {
        let c = &self.config;
        let wf = env.basic.spec().wf;
        let wf_std = Vector3::from_fn(|i, _| wf[i].sigma * (wf[i].lambda * wf[i].w0).sqrt());
        let sensors = SensorSuiteSpec::default();
        let r = Vector3::new(
            sensors.gnss.noise_std[0].powi(2),
            sensors.gnss.noise_std[1].powi(2),
            sensors.compass.noise_std[0].powi(2),
        );
        DpSystemSpec {
            estimator: EstimatorSpec::Ekf(EkfSpec::Scaled { w0: wf[0].w0, lambda: wf[0].lambda, wf_std, r }),
            law: LawSpec::Pid {
                gains: PidGainSpec::PolePlacement {
                    w_n: c.omega_n,
                    zeta: Vector3::repeat(c.zeta),
                    integral_ratio: 0.1,
                    pi_where_damped: false,
                },
                form: PidForm::Ned,
            },
            allocation: AllocSpec::Pinv,
            reference: Some(ReferenceSpec::uniform(0.02)),
            h: c.control_dt,
            log: DpLog::Full,
        }
    }

    /// Simulates one run at direction `beta` (rad, from, relative to the bow), level `level`
    /// and `seed`; `keep` keeps the footprint positions.
    pub fn run(&self, beta: f64, level: f64, seed: u64, keep: bool) -> Result<Footprint> {
        check::finite("direction", beta)?;
        check::finite("level", level)?;
        let c = &self.config;
        let env = self.environment(beta, level, seed)?;
        let spec = if c.ekf { self.ekf_spec(&env) } else { Self::station_keeping(c) };
        let ctrl = Box::new(DpSystem::build(&spec, &self.vessel, &self.thrusters)?);
        let cfg = c.sim_config(seed);
        let sim = Simulation::new(
            self.vessel.clone(),
            ThrusterBank::new(self.thrusters.clone())?,
            SensorSuiteSpec::default(),
            Box::new(env),
            ctrl,
            Setpoints::constant(Vector3::zeros()),
            cfg,
        );
        let tr = sim.run()?;
        let nc = tr.names.len();
        let mut radius = Vec::with_capacity(tr.rows);
        let mut max_heading = 0.0_f64;
        let (mut north, mut east) = (Vec::new(), Vec::new());
        for r in 0..tr.rows {
            let row = &tr.data[r * nc..(r + 1) * nc];
            // BASE_CHANNELS: t, north, east, psi
            if row[0] + 1e-9 < c.transient {
                continue;
            }
            radius.push(row[1].hypot(row[2]));
            max_heading = max_heading.max(ssa(row[3]).abs());
            if keep {
                north.push(row[1]);
                east.push(row[2]);
            }
        }
        let max_radius = radius.iter().copied().fold(0.0, f64::max);
        Ok(Footprint { max_radius, radius95: quantile(&radius, 0.95), max_heading, north, east })
    }

    /// Runs every seed at `(beta, level)`, in parallel (in seed order).
    pub fn footprints(&self, beta: f64, level: f64, keep: bool) -> Result<Vec<Footprint>> {
        crate::parallel::progress_expect(self.config.seeds.len());
        self.config
            .seeds
            .par_iter()
            .map(|&s| {
                let _job = crate::parallel::job("time-domain capability")?;
                self.run(beta, level, s, keep)
            })
            .collect()
    }

    /// Seed statistic of the per-seed maximum radius and maximum heading deviation.
    pub fn statistic(&self, fps: &[Footprint]) -> (f64, f64) {
        let r: Vec<f64> = fps.iter().map(|f| f.max_radius).collect();
        let h: Vec<f64> = fps.iter().map(|f| f.max_heading).collect();
        match self.config.statistic {
            SeedStatistic::Worst => (quantile(&r, 1.0), quantile(&h, 1.0)),
            SeedStatistic::Quantile(q) => (quantile(&r, q), quantile(&h, q)),
        }
    }

    /// Whether the footprints at `(beta, level)` stay within the limits; with the statistics.
    pub fn passes(&self, beta: f64, level: f64) -> Result<(bool, f64, f64)> {
        let fps = self.footprints(beta, level, false)?;
        let (r, h) = self.statistic(&fps);
        Ok((r <= self.config.radius_limit && h <= self.config.heading_limit, r, h))
    }

    /// Limiting level for one direction (bisection to `tol` in level over the relation's range).
    pub fn limit(&self, beta: f64, tol: f64) -> Result<TdLimit> {
        let (lo, hi) = self.env.relation.range();
        let mut evaluations = 0;
        let mut at: Vec<(f64, f64, f64)> = Vec::new();
        let (level, limited) = bisect_level(lo, hi, tol, |l| {
            evaluations += 1;
            let (ok, r, h) = self.passes(beta, l)?;
            at.push((l, r, h));
            Ok(ok)
        })?;
        let (_, radius, heading) =
            at.iter().rev().find(|x| x.0 == level).copied().unwrap_or((level, f64::NAN, f64::NAN));
        Ok(TdLimit { level, limited, radius, heading, evaluations })
    }

    /// Limits for every direction (rad), directions in parallel (results in the given order).
    pub fn polar(&self, directions: &[f64], tol: f64) -> Result<Vec<TdLimit>> {
        check::all_finite("directions", directions)?;
        directions.par_iter().map(|&b| self.limit(b, tol)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::{Blendermann, ShipType};
    use approx::assert_relative_eq;

    #[test]
    fn bisection_finds_the_threshold_of_a_monotone_criterion() {
        // pass(l) <=> l <= sqrt(2): the result is within tol below the threshold
        let thr = std::f64::consts::SQRT_2;
        let mut n = 0;
        let (l, limited) = bisect_level(0.0, 12.0, 1e-6, |l| {
            n += 1;
            Ok(l <= thr)
        })
        .unwrap();
        assert!(limited);
        assert!(l <= thr && thr - l <= 1e-6, "{l}");
        // at most 2 + ceil(log2(12 / 1e-6)) evaluations
        assert!(n <= 2 + (12.0_f64 / 1e-6).log2().ceil() as usize, "{n}");
        assert_eq!(bisect_level(0.0, 12.0, 0.1, |_| Ok(true)).unwrap(), (12.0, false));
        assert_eq!(bisect_level(0.0, 12.0, 0.1, |_| Ok(false)).unwrap(), (0.0, true));
    }

    #[test]
    fn quantile_matches_linear_interpolation() {
        let v = [4.0, 1.0, 3.0, 2.0];
        // numpy.quantile([1,2,3,4], 0.95) = 3 + 0.85 * 1
        assert_relative_eq!(quantile(&v, 0.95), 3.85, epsilon = 1e-12);
        assert_relative_eq!(quantile(&v, 1.0), 4.0);
        assert_relative_eq!(quantile(&v, 0.0), 1.0);
    }

    fn supply(seeds: Vec<u64>) -> TimeDomain {
        let v = Vessel3::supply().unwrap();
        let th = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap().specs().to_vec();
        let wind = WindModel::Blendermann(
            Blendermann::new(ShipType::OffshoreSupplyVessel.params(), 300.0, 800.0, 76.2, 7.0, 0.0).unwrap(),
        );
        let level: Vec<f64> = (0..13).map(f64::from).collect();
        let vw: Vec<f64> = level.iter().map(|b| 0.836 * b.powf(1.5)).collect();
        let hs = vec![0.0, 0.1, 0.2, 0.6, 1.0, 2.0, 3.0, 4.0, 5.5, 7.0, 9.0, 11.5, 14.0];
        let tp: Vec<f64> = hs.iter().map(|h: &f64| (4.94 * h.sqrt()).max(2.0)).collect();
        let env = TdEnvironmentSpec {
            wind: Some(wind),
            rho_a: 1.225,
            gust: Gust::Harris { kappa: 0.0026, length: 1800.0 },
            gust_components: 32,
            gust_band: (0.005, 0.5),
            drift: None,
            drift_scale: crate::RHO_WATER * crate::G,
            wave_components: 32,
            wave_band: (0.2, 2.5),
            jonswap_gamma: 3.3,
            wf_std_per_hs: Vector3::new(0.1, 0.1, 0.002),
            wf_lambda: 0.1,
            current: true,
            cross_flow: None,
            current_offset: 0.0,
            relation: EnvRelation::new(
                level,
                vw,
                hs,
                std::iter::once(0.0).chain(std::iter::repeat_n(0.5, 12)).collect(),
            )
            .unwrap(),
            tp,
            ramp: 100.0,
        };
        let cfg = TdConfig {
            dt: 0.1,
            control_dt: 0.1,
            duration: 400.0,
            transient: 200.0,
            decimate: 10,
            radius_limit: 5.0,
            heading_limit: 3f64.to_radians(),
            seeds,
            statistic: SeedStatistic::Worst,
            omega_n: Vector3::new(0.06, 0.06, 0.08),
            zeta: 0.9,
            feedback: Feedback::State,
            filter_time_constant: 10.0,
            ekf: false,
        };
        TimeDomain::new(v, th, env, cfg).unwrap()
    }

    #[test]
    fn runs_are_reproducible_and_thread_count_independent() {
        let td = supply(vec![1, 2]);
        let a = td.footprints(0.5, 5.0, true).unwrap();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let b = pool.install(|| td.footprints(0.5, 5.0, true)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a[0].north, a[1].north);
        // calm sea: the vessel stays at the set-point to within the GNSS-free state feedback
        let calm = td.run(0.0, 0.0, 3, false).unwrap();
        assert!(calm.max_radius < 1e-6, "{}", calm.max_radius);
    }

    #[test]
    fn ekf_loop_holds_station_and_filters_the_wave_motion() {
        // same runs with the EKF estimate fed back: the vessel holds station (bounded footprint, of
        // the order of the state-feedback one) although the GNSS sees the WF motion and noise
        let state = supply(vec![4]);
        let mut with_ekf = supply(vec![4]);
        with_ekf.config.ekf = true;
        let a = state.run(0.5, 5.0, 4, false).unwrap();
        let b = with_ekf.run(0.5, 5.0, 4, false).unwrap();
        assert!(b.max_radius.is_finite() && b.max_radius > 0.0);
        assert!(b.max_radius < 3.0 * a.max_radius + 1.0, "ekf {} m vs state {} m", b.max_radius, a.max_radius);
        assert!(b.max_heading < 3.0 * a.max_heading + 0.02, "ekf {} vs state {} rad", b.max_heading, a.max_heading);
        // reruns are bit-identical
        assert_eq!(b, with_ekf.run(0.5, 5.0, 4, false).unwrap());
    }

    #[test]
    fn drift_series_averages_to_the_static_mean_drift() {
        // reflection-bound coefficients D(chi) (per unit amplitude^2), chi = from + pi
        let (b_beam, l) = (18.8, 76.2);
        let chi: Vec<f64> = (0..72).map(|k| f64::from(k) * std::f64::consts::PI / 36.0).collect();
        let mut coeff = Vec::new();
        for _ in 0..2 {
            for &c in &chi {
                let b = c - std::f64::consts::PI;
                coeff.extend([-0.25 * b_beam * b.cos() * b.cos().abs(), -0.25 * l * b.sin() * b.sin().abs(), 0.0]);
            }
        }
        let mut td = supply(vec![1]);
        td.env.drift = Some(RaoTable::drift(&[0.05, 5.0], &chi, 3, &coeff).unwrap());
        td.env.wave_components = 128;
        td.config.duration = 3600.0;
        let (beta, level) = (0.6, 7.0);
        let env = td.environment(beta, level, 1).unwrap();
        let n = env.drift.len() as f64;
        let mean: Vector3<f64> = env.drift.iter().sum::<Vector3<f64>>() / n;
        // static: rho g Hs^2/16 R^2 [-B cos b|cos b|, -L sin b|sin b|, 0] with R^2 = 0.5, Hs = 4 m
        let k = 1025.0 * 9.81 * 16.0 / 16.0 * 0.5;
        let (s, c) = beta.sin_cos();
        let expected = Vector3::new(-k * b_beam * c * c.abs(), -k * l * s * s.abs(), 0.0);
        // the synthesised field holds the band (0.2-2.5 rad/s) of the JONSWAP variance, and the
        // time mean of Newman's |sum c_k e^{i phi_k}|^2 over one hour differs from sum c_k^2 by the
        // beating terms: 10 % covers both
        assert_relative_eq!(mean[0], expected[0], max_relative = 0.1);
        assert_relative_eq!(mean[1], expected[1], max_relative = 0.1);
        assert!(mean[2].abs() < 1e-9 * expected[1].abs());
    }

    #[test]
    fn bad_config_names_the_field() {
        let td = supply(vec![1]);
        let mut cfg = td.config.clone();
        cfg.transient = 1e4;
        let e = TimeDomain::new(td.vessel.clone(), td.thrusters.clone(), td.env.clone(), cfg).unwrap_err();
        assert!(e.to_string().starts_with("time_domain.transient"), "{e}");
        let mut cfg = td.config.clone();
        cfg.statistic = SeedStatistic::Quantile(1.5);
        let e = TimeDomain::new(td.vessel.clone(), td.thrusters.clone(), td.env.clone(), cfg).unwrap_err();
        assert!(e.to_string().starts_with("time_domain.quantile"), "{e}");
    }
}
