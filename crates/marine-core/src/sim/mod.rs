//! Closed-loop, multi-rate DP simulation engine.
//!
//! Per plant step `k` (time `t_k = k dt`), in this order:
//!
//! 1. sensors due at `k` sample the output `eta_LF(t_k) + eta_WF(t_k)` (motion superposition,
//!    Fig 2.1) and, if configured, the body velocity;
//! 2. every `control_dt / dt` steps the [`Controller`] is called with the latest
//!    [`Measurements`] and writes [`Commands`] (thrust per thruster, azimuth angles), held
//!    constant (zero-order hold) until its next sample;
//! 3. a row of the [`Trajectory`] is recorded every `decimate` steps;
//! 4. the [`Environment`] advances its stochastic states over `[t_k, t_k + dt]`;
//! 5. the plant `x = [eta; nu]` is integrated by one RK4 step with the thruster load
//!    `tau_thr = T(alpha) (u + f)` held over the step and `tau_env(t, eta, nu)`, current
//!    `v_c^n(t)` evaluated at every RK4 stage;
//! 6. the thrusters move over the step towards the held commands (first-order thrust,
//!    azimuth rate limits) and faults are applied.
//!
//! Everything runs in Rust; one run is a pure function of its inputs and seed (bit-identical
//! reruns). Memory is one preallocated `f64` buffer of `rows x channels`.

pub mod environment;
pub mod external;

use nalgebra::{Vector2, Vector3, Vector6};

use crate::actuator::{ThrusterBank, ThrusterSpec};
use crate::error::{MarineError, Result, check};
use crate::sensor::{Sensor, SensorSpec};
use crate::vessel::Vessel3;
use crate::vessel::rotate_sin_cos;

pub use environment::{BasicEnvironment, BasicEnvironmentSpec, WfDof, WindLoad};
pub use external::{ExternalLoad, WithExternalLoad};

/// What a controller sees at a control sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurements {
    /// Time, s.
    pub t: f64,
    /// Latest measured `[N, E, psi]` (m, m, rad): GNSS north/east and compass heading, each
    /// including WF motion, bias and noise; held between sensor samples.
    pub eta_m: Vector3<f64>,
    /// Which of `eta_m`'s components were refreshed since the previous control sample
    /// (`Delta_k` of eq 4.19).
    pub eta_new: [bool; 3],
    /// Latest measured body velocity `[u, v, r]` (zeros if no velocity sensor).
    pub nu_m: Vector3<f64>,
    /// Which of `nu_m`'s components were refreshed since the previous control sample.
    pub nu_new: [bool; 3],
    /// True low-frequency position/heading (state feedback as in thesis Ch. 5).
    pub eta: Vector3<f64>,
    /// True body velocity (state feedback).
    pub nu: Vector3<f64>,
    /// Set-point `[N_d, E_d, psi_d]` active at `t`.
    pub eta_ref: Vector3<f64>,
    /// Delivered thrust per thruster (N).
    pub thrust: Vec<f64>,
    /// Azimuth angle per thruster (rad).
    pub alpha: Vec<f64>,
}

/// What a controller writes: thrust demand (N) and azimuth angle demand (rad) per thruster.
#[derive(Debug, Clone, PartialEq)]
pub struct Commands {
    /// Thrust demand per thruster, N (saturated by the thrusters).
    pub thrust: Vec<f64>,
    /// Azimuth demand per thruster, rad (ignored for fixed-direction thrusters).
    pub alpha: Vec<f64>,
}

/// A discrete-time DP controller (with its own estimator and allocation if any), called once
/// per control sample `k` at time `t = k control_dt`.
pub trait Controller: Send {
    /// Computes the commands from the measurements. Errors abort the run.
    fn step(&mut self, k: u64, t: f64, meas: &Measurements, cmd: &mut Commands) -> Result<()>;
    /// [`Controller::step`] as the engine calls it, with what the engine guarantees: `meas.eta`,
    /// `meas.nu` and `meas.eta_ref` are finite (the plant state is checked after every step, the
    /// set-points before the loop) and `psi_sin_cos == meas.eta[2].sin_cos()` (the plant step's).
    /// A controller may skip its own checks of those inputs and the `sin_cos`; the result must be
    /// that of `step`. The default calls `step`.
    fn step_in_engine(
        &mut self,
        k: u64,
        t: f64,
        meas: &Measurements,
        psi_sin_cos: (f64, f64),
        cmd: &mut Commands,
    ) -> Result<()> {
        let _ = psi_sin_cos;
        self.step(k, t, meas, cmd)
    }
    /// Names of the extra channels the controller logs (fixed for a run).
    fn log_names(&self) -> &[String];
    /// Writes the current values of the log channels into `out` (`out.len() == log_names().len()`).
    fn log(&self, out: &mut [f64]);
}

/// Environmental loads and motions acting on the plant.
///
/// `advance` is the only method that may change state (stochastic processes step once per
/// plant step, before the step is integrated); the others are evaluated at each RK4 stage.
pub trait Environment: Send {
    /// Advances internal states over `[t, t + dt]`.
    fn advance(&mut self, t: f64, dt: f64) -> Result<()>;
    /// Slowly varying load on the hull, body frame (N, N, N m): wind, second-order wave drift,
    /// bias `R(psi)^T b` (eq 4.3), or first-order wave loads if waves are modelled as loads.
    fn tau_env(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>) -> Vector3<f64>;
    /// [`Environment::tau_env`] with `s = sin(psi)`, `c = cos(psi)` of `psi = eta[2]` given (the
    /// engine's RK4 shares them with the kinematics); the default ignores them.
    fn tau_env_sc(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        let _ = (s, c);
        self.tau_env(t, eta, nu)
    }
    /// [`Environment::tau_env`] with `s = sin(psi)`, `c = cos(psi)` of `psi = eta[2]` given, equal to
    /// it bit for bit (the engine's recorded load shares the plant step's `sin_cos`); the default
    /// ignores them.
    fn tau_env_exact_sc(&self, t: f64, eta: &Vector3<f64>, nu: &Vector3<f64>, s: f64, c: f64) -> Vector3<f64> {
        let _ = (s, c);
        self.tau_env(t, eta, nu)
    }
    /// Current velocity in `n`, `[V_N, V_E]` (m/s); enters through `nu_r` (eq 2.29).
    fn current_n(&self, t: f64) -> Vector2<f64>;
    /// True if [`Environment::tau_env_sc`] and [`Environment::current_n`] are zero (entries
    /// `+-0.0`) at every time: the plant step then evaluates neither (adding a zero load to the
    /// thrust, which is never `-0.0`, changes no bit). The default says no.
    fn loads_zero(&self) -> bool {
        false
    }
    /// Wave-frequency motion `[N, E, psi]` (m, m, rad) added to the output (Fig 2.1, eq 4.9).
    fn motion_wf(&self, t: f64) -> Vector3<f64>;
    /// Names of logged channels.
    fn log_names(&self) -> &[String];
    /// Values of logged channels.
    fn log(&self, out: &mut [f64]);
}

/// Piecewise-constant set-points: `(t_start, [N_d, E_d, psi_d])`, `t_start` strictly
/// increasing, first at or before 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Setpoints {
    times: Vec<f64>,
    values: Vec<Vector3<f64>>,
}

impl Setpoints {
    /// Validated set-point table.
    pub fn new(times: Vec<f64>, values: Vec<Vector3<f64>>) -> Result<Self> {
        check::len("setpoints.values", values.len(), times.len())?;
        if times.is_empty() {
            return Err(MarineError::config("setpoints", "an empty table", "at least one set-point"));
        }
        check::increasing("setpoints.t_start", &times)?;
        if times[0] > 0.0 {
            return Err(MarineError::config("setpoints[0].t_start", times[0], "<= 0 (a set-point from the start)"));
        }
        let sp = Self { times, values };
        sp.check_finite()?;
        Ok(sp)
    }

    /// Every value finite (one pass, no allocation; the field name is only formatted for the
    /// first bad entry).
    fn check_finite(&self) -> Result<()> {
        if let Some((i, j)) =
            self.values.iter().enumerate().find_map(|(i, v)| v.iter().position(|x| !x.is_finite()).map(|j| (i, j)))
        {
            return Err(MarineError::config(format!("setpoints[{i}][{j}]"), self.values[i][j], "a finite number"));
        }
        Ok(())
    }

    /// A single set-point for the whole run.
    pub fn constant(eta_ref: Vector3<f64>) -> Self {
        Self { times: vec![0.0], values: vec![eta_ref] }
    }

    /// Set-point active at `t`.
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let i = self.times.partition_point(|&s| s <= t);
        self.values[i.saturating_sub(1)]
    }

    /// [`Setpoints::at`] for non-decreasing `t` from call to call: `i` (start at 0) is the row
    /// found by the previous call and only moves forward (same value as `at(t)`).
    #[inline]
    fn at_from(&self, i: &mut usize, t: f64) -> Vector3<f64> {
        while *i + 1 < self.times.len() && self.times[*i + 1] <= t {
            *i += 1;
        }
        self.values[*i]
    }
}

/// Sensor configuration of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSuiteSpec {
    /// GNSS: channels `[N, E]`.
    pub gnss: SensorSpec,
    /// Compass: channel `[psi]`.
    pub compass: SensorSpec,
    /// Optional velocity sensor (IMU/DVL-derived): channels `[u, v, r]`.
    pub velocity: Option<SensorSpec>,
}

impl Default for SensorSuiteSpec {
    fn default() -> Self {
        Self {
            gnss: SensorSpec::white("gnss", 1.0, &[0.5, 0.5]),
            compass: SensorSpec::white("compass", 10.0, &[0.1_f64.to_radians()]),
            velocity: None,
        }
    }
}

/// Time grid, output and seed of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Plant (RK4) step, s.
    pub dt: f64,
    /// Controller sample time, s (integer multiple of `dt`).
    pub control_dt: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Keep every n-th plant step in the output (>= 1).
    pub decimate: usize,
    /// Root seed: sensors use streams 1-3, the built-in environment stream 10.
    pub seed: u64,
    /// Initial `[N, E, psi]`.
    pub eta0: Vector3<f64>,
    /// Initial `[u, v, r]`.
    pub nu0: Vector3<f64>,
}

impl SimConfig {
    /// Decimation of a run given without one: every plant step recorded.
    pub const EVERY_STEP: usize = 1;
    /// Root seed of a run given without one.
    pub const DEFAULT_SEED: u64 = 0;

    /// Validates the grid; returns `(n_steps, control_ratio)`.
    pub fn grid(&self) -> Result<(u64, u64)> {
        check::positive("run.dt", self.dt)?;
        check::positive("run.control_dt", self.control_dt)?;
        check::positive("run.duration", self.duration)?;
        check::all_finite("eta0", self.eta0.as_slice())?;
        check::all_finite("nu0", self.nu0.as_slice())?;
        if self.decimate == 0 {
            return Err(MarineError::config("run.decimate", 0, "an integer >= 1"));
        }
        let ratio = self.control_dt / self.dt;
        let r = ratio.round();
        if r < 1.0 || (ratio - r).abs() > 1e-9 * ratio.max(1.0) {
            return Err(MarineError::config(
                "run.control_dt",
                self.control_dt,
                format!("an integer multiple of dt = {}", self.dt),
            ));
        }
        let n = (self.duration / self.dt).round();
        let max = crate::caps::MAX_STEPS as f64;
        if !(1.0..=max).contains(&n) {
            return Err(MarineError::config(
                "run.duration",
                self.duration,
                format!("between dt and {max:e} dt (dt = {}; caps::MAX_STEPS)", self.dt),
            ));
        }
        Ok((n as u64, r as u64))
    }
}

/// Recorded channels of a run: row-major `rows x names.len()` buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Channel names.
    pub names: Vec<String>,
    /// Row-major data.
    pub data: Vec<f64>,
    /// Number of rows.
    pub rows: usize,
}

impl Trajectory {
    /// Column `name`, copied (None if absent).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        let c = self.names.len();
        Some((0..self.rows).map(|r| self.data[r * c + j]).collect())
    }
}

/// Recorded channels of a run, columnar: channel `j` is `data[j * rows..(j + 1) * rows]`
/// (what [`Simulation::run_columns`] returns; one allocation of `channels x rows`).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Channel names (the selected ones, in the order asked for).
    pub names: Vec<String>,
    /// Channel-major data.
    pub data: Vec<f64>,
    /// Number of rows (recorded steps).
    pub rows: usize,
}

impl Recording {
    /// Column `name` as a slice (None if absent).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(&self.data[j * self.rows..(j + 1) * self.rows])
    }
}

/// Rows staged before they are copied to the channel-major buffer (see [`Sink::Cols`]).
const STAGE_ROWS: usize = 64;

/// Where the engine writes a recorded row.
enum Sink {
    /// Row-major, all channels ([`Trajectory`]).
    Rows(Vec<f64>),
    /// Channel-major, `cols` channels of `rows` rows in the reserved (not yet initialised)
    /// capacity of `data`: channel `jj` is the full row's entry `sel[jj]` (`None`: `jj` itself).
    /// Rows are first staged in `stage` (`block` rows of `cols`, row-major, `staged` rows; with
    /// all channels the engine writes each row straight into its stage slot, [`Sink::slot`]) and
    /// copied out in runs of `block` contiguous values per channel: writing each row straight
    /// into the `cols` channels is one store per channel into `cols` streams far apart, which the
    /// memory system handles badly (the 600 s case with 46 channels spent ~9 ms of 25 there). `r`
    /// rows are in `data`; `data.len()` stays 0 until all are ([`Sink::into_columns`]).
    Cols {
        data: Vec<f64>,
        sel: Option<Vec<usize>>,
        cols: usize,
        rows: usize,
        r: usize,
        stage: Vec<f64>,
        /// Rows per stage: `STAGE_ROWS`, or `rows` if fewer (a short run zeroes no large stage).
        block: usize,
        staged: usize,
    },
}

impl Sink {
    /// A channel-major sink of `cols` channels and `rows` rows into the reserved `data`.
    fn cols(data: Vec<f64>, sel: Option<Vec<usize>>, cols: usize, rows: usize) -> Self {
        let block = STAGE_ROWS.min(rows).max(1);
        Self::Cols { data, sel, cols, rows, r: 0, stage: vec![0.0; cols * block], block, staged: 0 }
    }

    /// Whether the next row has room (the engine pushes exactly `rows` rows and full stages are
    /// flushed, so always).
    #[inline]
    fn room(r: usize, staged: usize, rows: usize, block: usize) -> bool {
        r + staged < rows && staged < block
    }

    /// Where the engine writes the next full row (all channels, in order): the stage's next slot
    /// when it records every channel in order, else `row` (the engine's scratch row, selected
    /// from by [`Sink::push`]).
    #[inline]
    fn slot<'a>(&'a mut self, row: &'a mut [f64]) -> &'a mut [f64] {
        match self {
            Self::Cols { sel: None, cols, rows, r, stage, block, staged, .. }
                if Self::room(*r, *staged, *rows, *block) && row.len() == *cols =>
            {
                &mut stage[*staged * *cols..(*staged + 1) * *cols]
            }
            _ => row,
        }
    }

    /// Records the row just written into [`Sink::slot`] (`row`: the scratch row given to it).
    #[inline]
    fn push(&mut self, row: &[f64]) {
        match self {
            Self::Rows(d) => d.extend_from_slice(row),
            Self::Cols { sel, cols, rows, r, stage, block, staged, .. } => {
                let (b, cols) = (*staged, *cols);
                if !Self::room(*r, b, *rows, *block) {
                    return; // unreachable: the engine pushes exactly `rows` rows and flushes full stages
                }
                match sel {
                    None if row.len() == cols => {} // written in place by `slot`
                    None => stage[b * cols..(b + 1) * cols].copy_from_slice(&row[..cols]),
                    Some(sel) => {
                        for (d, &j) in stage[b * cols..(b + 1) * cols].iter_mut().zip(sel.iter()) {
                            *d = row[j];
                        }
                    }
                }
                *staged = b + 1;
                if *staged == *block {
                    self.flush();
                }
            }
        }
    }

    /// Copies the staged rows to the end of each channel's written rows.
    fn flush(&mut self) {
        if let Self::Cols { data, cols, rows, r, stage, staged, .. } = self {
            let (rows, r0, nb, cols) = (*rows, *r, *staged, *cols);
            // every cell (jj, r0 + i), jj < cols, i < nb, written once: no zeroing of the buffer beforehand
            let spare = data.spare_capacity_mut();
            let staged_rows = &stage[..nb * cols];
            // four channels per pass over the staged rows: one row slice and one bounds check per
            // four values (a pass per channel spent ~5 instructions per value on the iteration)
            let mut jj = 0;
            while jj + 4 <= cols {
                let (c0, rest) = spare[jj * rows..(jj + 4) * rows].split_at_mut(rows);
                let (c1, rest) = rest.split_at_mut(rows);
                let (c2, c3) = rest.split_at_mut(rows);
                let dst = c0[r0..r0 + nb]
                    .iter_mut()
                    .zip(&mut c1[r0..r0 + nb])
                    .zip(&mut c2[r0..r0 + nb])
                    .zip(&mut c3[r0..r0 + nb]);
                for ((((d0, d1), d2), d3), src) in dst.zip(staged_rows.chunks_exact(cols)) {
                    let s = &src[jj..jj + 4];
                    d0.write(s[0]);
                    d1.write(s[1]);
                    d2.write(s[2]);
                    d3.write(s[3]);
                }
                jj += 4;
            }
            for jj in jj..cols {
                let dst = &mut spare[jj * rows + r0..jj * rows + r0 + nb];
                for (d, src) in dst.iter_mut().zip(staged_rows.chunks_exact(cols)) {
                    d.write(src[jj]);
                }
            }
            *r = r0 + nb;
            *staged = 0;
        }
    }

    /// The channel-major buffer once every row is written (`None` otherwise).
    fn into_columns(mut self) -> Option<(Vec<f64>, usize)> {
        self.flush();
        match self {
            Self::Cols { mut data, cols, rows, r, .. } => {
                let n = cols.checked_mul(rows)?;
                if r != rows || data.capacity() < n {
                    return None;
                }
                // SAFETY: `flush` wrote cells `jj * rows + i` for every `jj < cols` and every row
                // `i < r` (by index, checked against the capacity; each flush covers all `cols`
                // channels of the rows it adds to `r`), and `r == rows`, so the first
                // `cols * rows <= capacity` elements are initialised; `f64` has no invalid bit
                // patterns and no drop.
                #[allow(unsafe_code)]
                unsafe {
                    data.set_len(n);
                }
                Some((data, rows))
            }
            Self::Rows(_) => None,
        }
    }
}

/// A configured closed-loop simulation.
pub struct Simulation {
    vessel: Vessel3,
    thrusters: ThrusterBank,
    sensors: SensorSuiteSpec,
    environment: Box<dyn Environment>,
    controller: Box<dyn Controller>,
    setpoints: Setpoints,
    config: SimConfig,
}

/// Names of the fixed channels, in order (per-thruster channels follow, then environment and
/// controller logs).
pub const BASE_CHANNELS: [&str; 22] = [
    "t",
    "north",
    "east",
    "psi",
    "u",
    "v",
    "r",
    "north_m",
    "east_m",
    "psi_m",
    "north_ref",
    "east_ref",
    "psi_ref",
    "wf_north",
    "wf_east",
    "wf_psi",
    "tau_x",
    "tau_y",
    "tau_n",
    "tau_env_x",
    "tau_env_y",
    "tau_env_n",
];

impl Simulation {
    /// Assembles a simulation (validated when run).
    pub fn new(
        vessel: Vessel3,
        thrusters: ThrusterBank,
        sensors: SensorSuiteSpec,
        environment: Box<dyn Environment>,
        controller: Box<dyn Controller>,
        setpoints: Setpoints,
        config: SimConfig,
    ) -> Self {
        Self { vessel, thrusters, sensors, environment, controller, setpoints, config }
    }

    /// Channel names of the output of [`Simulation::run`].
    pub fn channel_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.n_channels());
        // prefix + name by concatenation (no formatting machinery; this runs once per simulation)
        self.visit_channel_names(|prefix, name| {
            let mut s = String::with_capacity(prefix.len() + name.len());
            s.push_str(prefix);
            s.push_str(name);
            names.push(s);
        });
        names
    }

    /// Calls `f(prefix, name)` for every channel of [`Simulation::channel_names`], in order (the
    /// channel's name is `prefix` followed by `name`), without allocating: a caller holding the
    /// names of an earlier run can check that they still apply.
    pub fn visit_channel_names(&self, mut f: impl FnMut(&str, &str)) {
        for n in BASE_CHANNELS {
            f("", n);
        }
        let specs = self.thrusters.specs();
        for prefix in ["f_", "f_cmd_", "alpha_"] {
            for s in specs {
                f(prefix, &s.name);
            }
        }
        for n in self.environment.log_names() {
            f("env_", n);
        }
        for n in self.controller.log_names() {
            f("ctrl_", n);
        }
    }

    /// What [`Simulation::channel_names`] is made of besides the fixed [`BASE_CHANNELS`]: the
    /// thrusters' specs (their names), the environment's and the controller's log names. Equal
    /// parts give equal channel names (a caller holding the names of an earlier run compares
    /// these few strings instead of every channel).
    pub fn channel_name_parts(&self) -> (&[ThrusterSpec], &[String], &[String]) {
        (self.thrusters.specs(), self.environment.log_names(), self.controller.log_names())
    }

    /// Number of channels of [`Simulation::channel_names`].
    pub fn n_channels(&self) -> usize {
        BASE_CHANNELS.len()
            + 3 * self.thrusters.len()
            + self.environment.log_names().len()
            + self.controller.log_names().len()
    }

    /// One classical RK4 step of the plant (eqs 4.1-4.2) with the environment's loads at each stage
    /// (same stages and weights as [`crate::integrate::rk4_step`]). `sin`/`cos` of the stage headings
    /// are shared by the kinematics and [`Environment::tau_env_sc`] and obtained from those of the
    /// step's first stage (`(s1, c1) = x[2].sin_cos()`, given: the recorded load shares them) by the
    /// angle-addition series of `Vessel3::rk4_step`: one libm `sin_cos` per step.
    /// `calm` ([`Environment::loads_zero`], fixed for the run): neither load nor current evaluated.
    #[inline]
    fn plant_rk4(
        &self,
        x: &Vector6<f64>,
        sc: (f64, f64),
        tau_thr: &Vector3<f64>,
        t: f64,
        dt: f64,
        calm: bool,
    ) -> Vector6<f64> {
        // one step body per case, so the stage function has no branch on `calm`
        if calm {
            self.plant_rk4_in::<true>(x, sc, tau_thr, t, dt)
        } else {
            self.plant_rk4_in::<false>(x, sc, tau_thr, t, dt)
        }
    }

    /// [`Simulation::plant_rk4`] with `calm` fixed.
    #[inline]
    fn plant_rk4_in<const CALM: bool>(
        &self,
        x: &Vector6<f64>,
        (s1, c1): (f64, f64),
        tau_thr: &Vector3<f64>,
        t: f64,
        dt: f64,
    ) -> Vector6<f64> {
        let env = &self.environment;
        let vessel = &self.vessel;
        let f = |ts: f64, xs: &Vector6<f64>, s: f64, c: f64| {
            if CALM {
                return vessel.state_dot_sc(xs, s, c, tau_thr, &Vector2::zeros());
            }
            let e = Vector3::new(xs[0], xs[1], xs[2]);
            let n = Vector3::new(xs[3], xs[4], xs[5]);
            let tau = tau_thr + env.tau_env_sc(ts, &e, &n, s, c);
            vessel.state_dot_sc(xs, s, c, &tau, &env.current_n(ts))
        };
        let k1 = f(t, x, s1, c1);
        let x2 = x + k1 * (0.5 * dt);
        let (s2, c2) = rotate_sin_cos(s1, c1, x[2], x2[2]);
        let k2 = f(t + 0.5 * dt, &x2, s2, c2);
        let x3 = x + k2 * (0.5 * dt);
        let (s3, c3) = rotate_sin_cos(s1, c1, x[2], x3[2]);
        let k3 = f(t + 0.5 * dt, &x3, s3, c3);
        let x4 = x + k3 * dt;
        let (s4, c4) = rotate_sin_cos(s1, c1, x[2], x4[2]);
        let k4 = f(t + dt, &x4, s4, c4);
        x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
    }

    /// Runs the simulation (consuming it: thrusters, environment and controller carry state, so
    /// a run is one use); see the module documentation for the order of operations. Every channel
    /// of [`Simulation::channel_names`], row-major.
    pub fn run(self) -> Result<Trajectory> {
        let (n_steps, _) = self.config.grid()?;
        let names = self.channel_names();
        let n_rows = (n_steps / self.config.decimate as u64 + 1) as usize;
        let data = crate::caps::reserve("run.duration", crate::caps::elements("run.duration", n_rows, names.len())?)?;
        let n_cols = names.len();
        match self.run_into(Sink::Rows(data))? {
            Sink::Rows(data) => Ok(Trajectory { names, rows: data.len() / n_cols, data }),
            Sink::Cols { .. } => unreachable!("run_into returns the sink it was given"),
        }
    }

    /// Runs the simulation recording only `channels` (names of [`Simulation::channel_names`], in
    /// the order given; `None` = all), columnar, in one allocation of `channels x rows`. The
    /// values are those of [`Simulation::run`] (same arithmetic; only the layout differs).
    pub fn run_columns(self, channels: Option<&[String]>) -> Result<Recording> {
        let all = self.channel_names();
        let Some(want) = channels else {
            let (data, rows) = self.run_all_columns()?;
            return Ok(Recording { names: all, data, rows });
        };
        if want.is_empty() {
            return Err(MarineError::config("channels", "an empty list", "at least one channel name"));
        }
        let mut sel = Vec::with_capacity(want.len());
        for (i, w) in want.iter().enumerate() {
            let j = all.iter().position(|n| n == w).ok_or_else(|| {
                MarineError::config(format!("channels[{i}]"), format!("{w:?}"), format!("one of {all:?}"))
            })?;
            if sel.contains(&j) {
                return Err(MarineError::config(format!("channels[{i}]"), format!("{w:?}"), "no repeats"));
            }
            sel.push(j);
        }
        let names: Vec<String> = sel.iter().map(|&j| all[j].clone()).collect();
        // all channels in order: no index table per recorded value
        let sel = if sel.len() == all.len() && sel.iter().enumerate().all(|(i, &j)| i == j) { None } else { Some(sel) };
        let (data, rows) = self.run_cols(sel)?;
        Ok(Recording { names, data, rows })
    }

    /// [`Simulation::run_columns`] of every channel, without the names (the caller knows them,
    /// e.g. through [`Simulation::visit_channel_names`] before the run): `(data, rows)`, channel `j`
    /// of [`Simulation::channel_names`] in `data[j * rows..(j + 1) * rows]`.
    pub fn run_all_columns(self) -> Result<(Vec<f64>, usize)> {
        self.run_cols(None)
    }

    fn run_cols(self, sel: Option<Vec<usize>>) -> Result<(Vec<f64>, usize)> {
        let (n_steps, _) = self.config.grid()?;
        let rows = (n_steps / self.config.decimate as u64 + 1) as usize;
        let cols = sel.as_ref().map_or_else(|| self.n_channels(), Vec::len);
        let data = crate::caps::reserve("run.duration", crate::caps::elements("run.duration", rows, cols)?)?;
        let sink = self.run_into(Sink::cols(data, sel, cols, rows))?;
        sink.into_columns().ok_or_else(|| MarineError::numerical("sim.run", "the recording is incomplete (engine bug)"))
    }

    /// The engine loop, writing each recorded row into `sink`.
    fn run_into(mut self, mut sink: Sink) -> Result<Sink> {
        let cfg = self.config.clone();
        let (n_steps, ratio) = cfg.grid()?;
        // the controller is told the set-points are finite (`Controller::step_in_engine`); a
        // table from `Setpoints::new` is checked already, a constant one is checked here
        self.setpoints.check_finite()?;
        let dt = cfg.dt;
        let nt = self.thrusters.len();
        // the run consumes the simulation: its sensor specs move into the sensors (no copies)
        let unused = || SensorSpec {
            name: String::new(),
            rate_hz: 1.0,
            noise_std: Vec::new(),
            bias: Vec::new(),
            random_walk: Vec::new(),
            dropouts: Vec::new(),
        };
        let mut gnss = Sensor::new(std::mem::replace(&mut self.sensors.gnss, unused()), 2, dt, cfg.seed, 1)?;
        let mut compass = Sensor::new(std::mem::replace(&mut self.sensors.compass, unused()), 1, dt, cfg.seed, 2)?;
        let mut velocity = match self.sensors.velocity.take() {
            Some(s) => Some(Sensor::new(s, 3, dt, cfg.seed, 3)?),
            None => None,
        };
        let n_env = self.environment.log_names().len();
        let n_ctrl = self.controller.log_names().len();
        let n_cols = 22 + 3 * nt + n_env + n_ctrl;
        let mut scratch = vec![0.0; n_cols];

        let mut x = Vector6::new(cfg.eta0[0], cfg.eta0[1], cfg.eta0[2], cfg.nu0[0], cfg.nu0[1], cfg.nu0[2]);
        let mut cmd = Commands { thrust: vec![0.0; nt], alpha: self.thrusters.alpha().to_vec() };
        let mut meas = Measurements {
            t: 0.0,
            eta_m: cfg.eta0,
            eta_new: [false; 3],
            nu_m: Vector3::zeros(),
            nu_new: [false; 3],
            eta: cfg.eta0,
            nu: cfg.nu0,
            eta_ref: self.setpoints.at(0.0),
            thrust: vec![0.0; nt],
            alpha: self.thrusters.alpha().to_vec(),
        };
        let mut k_ctrl = 0_u64;
        let mut i_ref = 0_usize; // set-point row active at t (t only grows: a cursor, no search)
        // steps until the next sensor sample / control sample / recorded row (k mod period == 0,
        // by countdown instead of a 64-bit division per test and step)
        let vel_period = velocity.as_ref().map_or(1, Sensor::period_steps);
        let (mut to_gnss, mut to_compass, mut to_vel, mut to_ctrl, mut to_rec) = (0_u64, 0_u64, 0_u64, 0_u64, 0_u64);
        let decimate = cfg.decimate as u64;
        // a calm environment's stage loads and current are not evaluated (constant over the run)
        let calm = self.environment.loads_zero();
        for k in 0..=n_steps {
            crate::parallel::check_interrupt_at(k, "simulation")?;
            let t = k as f64 * dt;
            // sin/cos of the heading at t_k: the recorded environment load and the RK4 step's first stage
            let sc = x[2].sin_cos();
            let eta = Vector3::new(x[0], x[1], x[2]);
            let nu = Vector3::new(x[3], x[4], x[5]);
            let wf = self.environment.motion_wf(t);
            let y = eta + wf;
            let due = |left: &mut u64, period: u64| {
                let now = *left == 0;
                *left = if now { period - 1 } else { *left - 1 };
                now
            };
            if due(&mut to_gnss, gnss.period_steps()) && gnss.sample(k, t, &[y[0], y[1]]) {
                meas.eta_m[0] = gnss.last()[0];
                meas.eta_m[1] = gnss.last()[1];
                meas.eta_new[0] = true;
                meas.eta_new[1] = true;
            }
            if due(&mut to_compass, compass.period_steps()) && compass.sample(k, t, &[y[2]]) {
                meas.eta_m[2] = compass.last()[0];
                meas.eta_new[2] = true;
            }
            if let Some(vs) = velocity.as_mut()
                && due(&mut to_vel, vel_period)
                && vs.sample(k, t, nu.as_slice())
            {
                meas.nu_m = Vector3::from_column_slice(vs.last());
                meas.nu_new = [true; 3];
            }
            let eta_ref = self.setpoints.at_from(&mut i_ref, t);
            if due(&mut to_ctrl, ratio) && k < n_steps {
                meas.t = t;
                meas.eta = eta;
                meas.nu = nu;
                meas.eta_ref = eta_ref;
                meas.thrust.copy_from_slice(self.thrusters.thrust_delivered());
                meas.alpha.copy_from_slice(self.thrusters.alpha());
                self.controller.step_in_engine(k_ctrl, t, &meas, sc, &mut cmd)?;
                k_ctrl += 1;
                meas.eta_new = [false; 3];
                meas.nu_new = [false; 3];
            }
            let tau_thr = self.thrusters.tau();
            if due(&mut to_rec, decimate) {
                let tau_env = self.environment.tau_env_exact_sc(t, &eta, &nu, sc.0, sc.1);
                let row = sink.slot(&mut scratch);
                let head = &mut row[..22];
                head[0] = t;
                head[1..7].copy_from_slice(x.as_slice());
                head[7..10].copy_from_slice(meas.eta_m.as_slice());
                head[10..13].copy_from_slice(eta_ref.as_slice());
                head[13..16].copy_from_slice(wf.as_slice());
                head[16..19].copy_from_slice(tau_thr.as_slice());
                head[19..22].copy_from_slice(tau_env.as_slice());
                let mut c = 22;
                row[c..c + nt].copy_from_slice(self.thrusters.thrust_delivered());
                c += nt;
                row[c..c + nt].copy_from_slice(&cmd.thrust);
                c += nt;
                row[c..c + nt].copy_from_slice(self.thrusters.alpha());
                c += nt;
                self.environment.log(&mut row[c..c + n_env]);
                c += n_env;
                self.controller.log(&mut row[c..c + n_ctrl]);
                sink.push(&scratch);
            }
            if k == n_steps {
                break;
            }
            self.environment.advance(t, dt)?;
            x = self.plant_rk4(&x, sc, &tau_thr, t, dt, calm);
            if x.iter().any(|v| !v.is_finite()) {
                return Err(MarineError::numerical(
                    "sim.run",
                    format!("non-finite state at t = {} s: {:?}", t + dt, x.as_slice()),
                ));
            }
            self.thrusters.step(t, dt, &cmd.thrust, &cmd.alpha)?;
        }
        Ok(sink)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ThrusterBank;

    fn supply_sim(seed: u64) -> Simulation {
        let v = Vessel3::supply().unwrap();
        let th = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let gains = crate::control::PidGains::from_bandwidth(v.M(), v.D(), &Vector3::new(0.05, 0.05, 0.06), 0.9);
        let spec = crate::dpsystem::DpSystemSpec::station_keeping(
            crate::dpsystem::PidGainSpec::Gains(gains),
            Vector3::repeat(f64::INFINITY),
            crate::dpsystem::EstimatorSpec::State,
            0.1,
        );
        let ctrl = crate::dpsystem::DpSystem::build(&spec, &v, th.specs()).unwrap();
        let spec = BasicEnvironmentSpec {
            current_speed: 0.3,
            current_direction: 1.0,
            bias_mean: Vector3::new(5e4, -3e4, 1e5),
            bias_noise: Vector3::new(100.0, 100.0, 1000.0),
            wf: [WfDof { w0: 0.8, lambda: 0.1, sigma: 0.5 }; 3],
            ..BasicEnvironmentSpec::default()
        };
        let env = BasicEnvironment::new(spec, 0.05, seed, 10).unwrap();
        let cfg = SimConfig {
            dt: 0.05,
            control_dt: 0.1,
            duration: 300.0,
            decimate: 2,
            seed,
            eta0: Vector3::new(5.0, -3.0, 0.1),
            nu0: Vector3::zeros(),
        };
        Simulation::new(
            v,
            th,
            SensorSuiteSpec::default(),
            Box::new(env),
            Box::new(ctrl),
            Setpoints::constant(Vector3::zeros()),
            cfg,
        )
    }

    #[test]
    fn station_keeping_converges_and_is_deterministic() {
        let a = supply_sim(3).run().unwrap();
        let b = supply_sim(3).run().unwrap();
        assert_eq!(a.data, b.data);
        let c = supply_sim(4).run().unwrap();
        assert_ne!(a.data, c.data);
        let n = a.column("north").unwrap();
        let e = a.column("east").unwrap();
        let last = n.len() - 1;
        assert!(n[last].hypot(e[last]) < 1.0, "final offset {} {}", n[last], e[last]);
        assert_eq!(a.rows, 3001);
    }

    #[test]
    fn plant_step_equals_the_generic_rk4() {
        // the engine's RK4 (shared sin/cos, angle-addition series) against integrate::rk4_step on
        // tau_env + state_dot, for slow and fast yaw rates (series and libm branches)
        let mut sim = supply_sim(5);
        for _ in 0..20 {
            sim.environment.advance(0.0, 0.05).unwrap();
        }
        let tau_thr = Vector3::new(2e5, -1e5, 3e6);
        for k in 0..200 {
            let r = if k % 2 == 0 { 0.004 } else { 0.9 };
            let x = Vector6::new(3.0, -2.0, -3.0 + 0.031 * f64::from(k), 0.4, -0.3, r * (f64::from(k % 5) - 2.0));
            let fast = sim.plant_rk4(&x, x[2].sin_cos(), &tau_thr, 1.0, 0.05, sim.environment.loads_zero());
            let env = &sim.environment;
            let mut f = |ts: f64, xs: &Vector6<f64>| {
                let e = Vector3::new(xs[0], xs[1], xs[2]);
                let n = Vector3::new(xs[3], xs[4], xs[5]);
                sim.vessel.state_dot(xs, &(tau_thr + env.tau_env(ts, &e, &n)), &env.current_n(ts))
            };
            let slow = crate::integrate::rk4_step(&mut f, 1.0, &x, 0.05);
            for i in 0..6 {
                assert!((fast[i] - slow[i]).abs() <= 1e-13 * (1.0 + slow[i].abs()), "k {k} i {i}: {fast} vs {slow}");
            }
        }
    }

    #[test]
    fn calm_plant_step_skips_only_zero_loads() {
        // a calm environment: the step without loads and current equals the step with them bit
        // for bit (they are +-0 and the thrust is never -0); any load source switches it off
        let mut sim = supply_sim(5);
        sim.environment = Box::new(BasicEnvironment::new(BasicEnvironmentSpec::default(), 0.05, 5, 10).unwrap());
        assert!(sim.environment.loads_zero());
        for k in 0..200 {
            let r = if k % 2 == 0 { 0.004 } else { 0.9 };
            let tau_thr = Vector3::new(2e5 * f64::from(k % 3), 0.0, -3e6 * f64::from(k % 2));
            let x = Vector6::new(3.0, -2.0, -3.0 + 0.031 * f64::from(k), 0.4, -0.3, r * (f64::from(k % 5) - 2.0));
            let calm = sim.plant_rk4(&x, x[2].sin_cos(), &tau_thr, 1.0, 0.05, true);
            let full = sim.plant_rk4(&x, x[2].sin_cos(), &tau_thr, 1.0, 0.05, false);
            for i in 0..6 {
                assert_eq!(calm[i].to_bits(), full[i].to_bits(), "k {k} i {i}: {calm} vs {full}");
            }
        }
        let on = [
            BasicEnvironmentSpec { current_speed: 0.1, ..BasicEnvironmentSpec::default() },
            BasicEnvironmentSpec { bias_mean: Vector3::new(0.0, 1.0, 0.0), ..BasicEnvironmentSpec::default() },
            BasicEnvironmentSpec { bias_noise: Vector3::new(0.0, 0.0, 1.0), ..BasicEnvironmentSpec::default() },
        ];
        for spec in on {
            assert!(!BasicEnvironment::new(spec.clone(), 0.05, 5, 10).unwrap().loads_zero(), "{spec:?}");
        }
    }

    #[test]
    fn columns_equal_the_row_major_run_bit_for_bit() {
        let full = supply_sim(8).run().unwrap();
        let all = supply_sim(8).run_columns(None).unwrap();
        assert_eq!(all.names, full.names);
        for name in &full.names {
            let a = full.column(name).unwrap();
            assert_eq!(
                a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                all.column(name).unwrap().iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "{name}"
            );
        }
        let want: Vec<String> = ["psi", "t", "f_cmd_bow_azimuth"].iter().map(|s| (*s).to_owned()).collect();
        let sel = supply_sim(8).run_columns(Some(&want)).unwrap();
        assert_eq!(sel.names, want);
        assert_eq!(sel.data.len(), 3 * full.rows);
        for name in &want {
            assert_eq!(sel.column(name).unwrap(), full.column(name).unwrap().as_slice(), "{name}");
        }
        // the flush moves channels four at a time: 4, 5 and 9 selected channels (groups and rest)
        let many = ["r", "t", "tau_y", "alpha_bow_azimuth", "east_m", "psi", "u", "wf_psi", "north"];
        for k in [4, 5, 9] {
            let want: Vec<String> = many[..k].iter().map(|s| (*s).to_owned()).collect();
            let sel = supply_sim(8).run_columns(Some(&want)).unwrap();
            for name in &want {
                assert_eq!(sel.column(name).unwrap(), full.column(name).unwrap().as_slice(), "{k} channels: {name}");
            }
        }
        let e = supply_sim(8).run_columns(Some(&["nope".to_owned()])).err().unwrap().to_string();
        assert!(e.starts_with("channels[0]") && e.contains("nope"), "{e}");
        let e = supply_sim(8).run_columns(Some(&["t".to_owned(), "t".to_owned()])).err().unwrap().to_string();
        assert!(e.starts_with("channels[1]"), "{e}");
    }

    #[test]
    fn staged_columns_equal_the_row_major_run_at_stage_boundaries() {
        // rows below, at and just above one stage (and a one-row stage) against the row-major
        // sink, which stages nothing
        for (duration, rows) in [(0.1, 2), (6.3, 64), (6.4, 65), (12.8, 129)] {
            let mut a = supply_sim(9);
            a.config.duration = duration;
            let full = a.run().unwrap();
            let mut b = supply_sim(9);
            b.config.duration = duration;
            let (data, r) = b.run_all_columns().unwrap();
            assert_eq!((full.rows, r), (rows, rows), "duration {duration}");
            for (j, name) in full.names.iter().enumerate() {
                let col: Vec<u64> = full.column(name).unwrap().iter().map(|v| v.to_bits()).collect();
                let got: Vec<u64> = data[j * r..(j + 1) * r].iter().map(|v| v.to_bits()).collect();
                assert_eq!(col, got, "{name}, {rows} rows");
            }
        }
    }

    #[test]
    fn constant_external_load_gives_the_linear_steady_state() {
        // zero thrust, calm, no current: M nu_dot + D nu = tau_ext, so nu -> D^-1 tau_ext (the supply
        // model is linear); the logged tau_env is tau_ext
        struct Zero(Vec<String>);
        impl Controller for Zero {
            fn step(&mut self, _: u64, _: f64, _: &Measurements, cmd: &mut Commands) -> Result<()> {
                cmd.thrust.iter_mut().for_each(|f| *f = 0.0);
                Ok(())
            }
            fn log_names(&self) -> &[String] {
                &self.0
            }
            fn log(&self, _: &mut [f64]) {}
        }
        let v = Vessel3::supply().unwrap();
        let th = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let tau = Vector3::new(2e4, -1e4, 0.0);
        let dt = 0.1;
        let n_steps = 40000;
        let load = ExternalLoad::on_grid(vec![tau; n_steps + 1], dt, n_steps as u64).unwrap();
        let env = BasicEnvironment::new(BasicEnvironmentSpec::default(), dt, 1, 10).unwrap();
        let cfg = SimConfig {
            dt,
            control_dt: dt,
            duration: dt * n_steps as f64,
            decimate: 500,
            seed: 1,
            eta0: Vector3::zeros(),
            nu0: Vector3::zeros(),
        };
        let sim = Simulation::new(
            v.clone(),
            th,
            SensorSuiteSpec::default(),
            Box::new(WithExternalLoad::new(Box::new(env), load)),
            Box::new(Zero(Vec::new())),
            Setpoints::constant(Vector3::zeros()),
            cfg,
        );
        let r = sim.run_columns(None).unwrap();
        let nu_ss = v.D().try_inverse().unwrap() * tau;
        let last = r.rows - 1;
        for (i, ch) in ["u", "v", "r"].iter().enumerate() {
            let x = r.column(ch).unwrap()[last];
            assert!((x - nu_ss[i]).abs() <= 1e-6 * nu_ss.amax(), "{ch}: {x} vs {}", nu_ss[i]);
        }
        for (i, ch) in ["tau_env_x", "tau_env_y", "tau_env_n"].iter().enumerate() {
            assert!(r.column(ch).unwrap().iter().all(|&x| x == tau[i]), "{ch}");
        }
    }

    #[test]
    fn bad_grid_is_config_error() {
        let mut s = supply_sim(1);
        s.config.control_dt = 0.075;
        assert!(s.run().unwrap_err().to_string().starts_with("run.control_dt"));
    }

    #[test]
    fn non_finite_constant_setpoint_is_config_error() {
        // the controller is told the set-points are finite, so a constant table is checked at the run
        let mut s = supply_sim(1);
        s.setpoints = Setpoints::constant(Vector3::new(0.0, f64::NAN, 0.0));
        let e = s.run().unwrap_err();
        assert!(matches!(e, MarineError::Config { .. }), "{e}");
        assert!(e.to_string().starts_with("setpoints[0][1]"), "{e}");
    }
}
