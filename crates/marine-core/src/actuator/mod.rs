//! DP thrusters: fixed main propellers, tunnel thrusters and azimuth thrusters with first-order
//! thrust dynamics, asymmetric thrust limits, azimuth angle and rate limits, the configuration
//! matrix T(alpha) (thesis eqs 4.5-4.6, 4.65-4.68, 5.1) and additive faults (eq 4.8).
//!
//! Thrust of thruster i acts at `(l_x,i, l_y,i)` (m, body frame, from the origin CO) in the
//! direction `alpha_i` (rad, from the x axis towards starboard), so column i of T(alpha) is
//! `[cos a_i; sin a_i; l_x,i sin a_i - l_y,i cos a_i]` and `tau = T(alpha) f`.
//!
//! Faults follow eq (4.8), `tau = T (u + f)`: the produced thrust is `u_i + f_i` with
//! `f_i = -u_i` (complete loss), `f_i = c - u_i` (stall at a fixed thrust c, or at the thrust
//! held when the fault starts), `f_i = (k - 1) u_i` (loss of effectiveness, factor k in [0, 1]).

use nalgebra::{DMatrix, Vector3};
use std::sync::Arc;

use crate::error::{MarineError, Result, check};
use crate::math::ssa;

/// Type of thruster.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrusterKind {
    /// Fixed main propeller (thrust along `alpha0`, normally 0).
    MainPropeller,
    /// Tunnel thruster (thrust along `alpha0`, normally +pi/2: starboard).
    Tunnel,
    /// Azimuth thruster: the angle follows its command within angle and rate limits.
    Azimuth,
}

impl ThrusterKind {
    /// Parses `"main"`, `"tunnel"` or `"azimuth"`.
    pub fn parse(field: &str, s: &str) -> Result<Self> {
        match s {
            "main" | "main_propeller" => Ok(Self::MainPropeller),
            "tunnel" => Ok(Self::Tunnel),
            "azimuth" => Ok(Self::Azimuth),
            other => Err(MarineError::config(field, other, "one of 'main', 'tunnel', 'azimuth'")),
        }
    }
}

/// Static description of one thruster.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterSpec {
    /// Name (for channel names).
    pub name: String,
    /// Kind.
    pub kind: ThrusterKind,
    /// Longitudinal position from CO, m (forward positive).
    pub l_x: f64,
    /// Lateral position from CO, m (starboard positive).
    pub l_y: f64,
    /// Lowest thrust (reverse), N; `f_min <= 0 <= f_max` is not required but `f_min < f_max`.
    pub f_min: f64,
    /// Highest thrust, N.
    pub f_max: f64,
    /// Time constant of the first-order thrust response, s (0 = instantaneous).
    pub time_constant: f64,
    /// Fixed angle (main, tunnel) or initial angle (azimuth), rad.
    pub alpha0: f64,
    /// Azimuth angle limits, rad (`alpha_max - alpha_min >= 2 pi` means unlimited rotation).
    pub alpha_min: f64,
    /// Upper azimuth limit, rad.
    pub alpha_max: f64,
    /// Azimuth rate limit, rad/s (0 = azimuth held at `alpha0`).
    pub alpha_rate_max: f64,
    /// Forbidden azimuth sectors `(start, end)` (rad, counter-clockwise from `start` to `end`),
    /// e.g. to keep the jet off a neighbour or the hull. Read by the static capability analysis
    /// (its projection of this description adds the complement of `[alpha_min, alpha_max]`);
    /// the plant and the allocators do not apply them. Empty for most thrusters.
    pub forbidden: Vec<(f64, f64)>,
    /// Reduced-thrust azimuth sectors `(start, end, factor)` (rad, rad, -): the maximum thrust is
    /// `factor * f_max` there (thruster-thruster or thruster-hull interaction). Read by the static
    /// capability analysis only, like `forbidden`.
    pub reduced: Vec<(f64, f64, f64)>,
}

impl ThrusterSpec {
    /// Time constant of a thruster given without one: instantaneous thrust, s.
    pub const DEFAULT_TIME_CONSTANT: f64 = 0.0;
    /// Lower azimuth limit of a thruster given without one, rad (with [`Self::DEFAULT_ALPHA_MAX`]
    /// the full circle: unlimited rotation).
    pub const DEFAULT_ALPHA_MIN: f64 = -std::f64::consts::PI;
    /// Upper azimuth limit of a thruster given without one, rad.
    pub const DEFAULT_ALPHA_MAX: f64 = std::f64::consts::PI;
    /// Azimuth rate limit of a thruster given without one: 0 rad/s, the angle held at `alpha0`.
    pub const DEFAULT_ALPHA_RATE_MAX: f64 = 0.0;

    /// Angle of a thruster of `kind` given without one, rad: pi/2 for a tunnel thruster (thrust
    /// to starboard), 0 otherwise.
    pub fn default_alpha0(kind: ThrusterKind) -> f64 {
        if kind == ThrusterKind::Tunnel { std::f64::consts::FRAC_PI_2 } else { 0.0 }
    }

    /// A thruster with no azimuth freedom.
    pub fn fixed(
        name: &str,
        kind: ThrusterKind,
        l_x: f64,
        l_y: f64,
        alpha: f64,
        f_min: f64,
        f_max: f64,
        time_constant: f64,
    ) -> Self {
        Self {
            name: name.to_owned(),
            kind,
            l_x,
            l_y,
            f_min,
            f_max,
            time_constant,
            alpha0: alpha,
            alpha_min: alpha,
            alpha_max: alpha,
            alpha_rate_max: 0.0,
            forbidden: Vec::new(),
            reduced: Vec::new(),
        }
    }

    /// An azimuth thruster with unlimited rotation at `alpha_rate_max` (rad/s).
    pub fn azimuth(
        name: &str,
        l_x: f64,
        l_y: f64,
        f_min: f64,
        f_max: f64,
        time_constant: f64,
        alpha_rate_max: f64,
    ) -> Self {
        use std::f64::consts::PI;
        Self {
            name: name.to_owned(),
            kind: ThrusterKind::Azimuth,
            l_x,
            l_y,
            f_min,
            f_max,
            time_constant,
            alpha0: 0.0,
            alpha_min: -PI,
            alpha_max: PI,
            alpha_rate_max,
            forbidden: Vec::new(),
            reduced: Vec::new(),
        }
    }

    /// Whether the azimuth angle may move (azimuth with a positive rate limit).
    pub fn steerable(&self) -> bool {
        self.kind == ThrusterKind::Azimuth && self.alpha_rate_max > 0.0
    }

    /// Whether the azimuth may point in more than one direction (an azimuth with
    /// `alpha_max > alpha_min`; the rate limit does not matter for a static analysis).
    pub fn free_direction(&self) -> bool {
        self.kind == ThrusterKind::Azimuth && self.alpha_max > self.alpha_min
    }

    /// Whether the azimuth range covers a full turn (`alpha_max - alpha_min >= 2 pi`).
    pub fn unlimited_rotation(&self) -> bool {
        self.alpha_max - self.alpha_min >= std::f64::consts::TAU
    }

    /// Validates every field; `field` is the prefix (`thrusters[2]`).
    pub fn validate(&self, field: &str) -> Result<()> {
        // the field name is formatted only when a check fails (a bank is validated on every
        // build and copy: ten names per thruster were ~35k instructions of a one-step simulate)
        let named = |name: &str, x: f64, check: fn(&str, f64) -> Result<f64>| -> Result<f64> {
            check("", x).or_else(|_| check(&format!("{field}.{name}"), x))
        };
        named("l_x", self.l_x, check::finite)?;
        named("l_y", self.l_y, check::finite)?;
        named("f_min", self.f_min, check::finite)?;
        named("f_max", self.f_max, check::finite)?;
        if self.f_max <= self.f_min {
            return Err(MarineError::config(format!("{field}.f_max"), self.f_max, format!("> f_min = {}", self.f_min)));
        }
        named("time_constant", self.time_constant, check::non_negative)?;
        named("alpha0", self.alpha0, check::finite)?;
        named("alpha_rate_max", self.alpha_rate_max, check::non_negative)?;
        named("alpha_min", self.alpha_min, check::finite)?;
        named("alpha_max", self.alpha_max, check::finite)?;
        if self.alpha_max < self.alpha_min {
            return Err(MarineError::config(
                format!("{field}.alpha_max"),
                self.alpha_max,
                format!(">= alpha_min = {}", self.alpha_min),
            ));
        }
        if !self.unlimited_rotation() && !(self.alpha_min..=self.alpha_max).contains(&self.alpha0) {
            return Err(MarineError::config(
                format!("{field}.alpha0"),
                self.alpha0,
                format!("within [alpha_min, alpha_max] = [{}, {}]", self.alpha_min, self.alpha_max),
            ));
        }
        for (k, (a, e)) in self.forbidden.iter().enumerate() {
            check::finite(&format!("{field}.forbidden[{k}].start"), *a)?;
            check::finite(&format!("{field}.forbidden[{k}].end"), *e)?;
            let w = (e - a).rem_euclid(std::f64::consts::TAU);
            if w <= 0.0 || w >= std::f64::consts::TAU - 1e-9 {
                return Err(MarineError::config(
                    format!("{field}.forbidden[{k}]"),
                    format!("({a}, {e})"),
                    "a sector of positive width smaller than 2 pi",
                ));
            }
        }
        for (k, (a, e, fac)) in self.reduced.iter().enumerate() {
            check::finite(&format!("{field}.reduced[{k}].start"), *a)?;
            check::finite(&format!("{field}.reduced[{k}].end"), *e)?;
            check::in_range(&format!("{field}.reduced[{k}].factor"), *fac, 0.0, 1.0)?;
        }
        let has_sectors = !self.forbidden.is_empty() || !self.reduced.is_empty();
        if has_sectors && !self.free_direction() {
            return Err(MarineError::config(
                format!("{field}.forbidden"),
                format!("{} forbidden and {} reduced sectors", self.forbidden.len(), self.reduced.len()),
                "no sectors on a thruster with a fixed direction",
            ));
        }
        if self.kind != ThrusterKind::Azimuth && self.alpha_rate_max > 0.0 {
            return Err(MarineError::config(
                format!("{field}.alpha_rate_max"),
                self.alpha_rate_max,
                "0 for main propellers and tunnel thrusters (fixed direction)",
            ));
        }
        Ok(())
    }
}

/// Kind of thruster fault (eq 4.8, additive form `tau = T (u + f)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// Complete loss: produced thrust 0 (`f_i = -u_i`).
    Loss,
    /// Stall at a fixed thrust `c` (N, within the thrust limits): `f_i = c - u_i`.
    StallAt(f64),
    /// Stall "as is": thrust frozen at the value it had when the fault started.
    StuckAsIs,
    /// Loss of effectiveness: produced thrust `k u_i`, `k` in [0, 1].
    Effectiveness(f64),
}

/// A fault of one thruster over `[t_start, t_end)` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// Index of the faulty thruster (0-based).
    pub thruster: usize,
    /// Kind of fault.
    pub kind: FaultKind,
    /// Onset time, s.
    pub t_start: f64,
    /// End time, s (`f64::INFINITY` = permanent).
    pub t_end: f64,
}

impl Fault {
    /// End time of a fault given without one: permanent, s.
    pub const PERMANENT: f64 = f64::INFINITY;
}

/// Column i of the configuration matrix: `[cos a; sin a; l_x sin a - l_y cos a]` (eq 5.1).
#[inline]
pub fn config_column(alpha: f64, l_x: f64, l_y: f64) -> Vector3<f64> {
    let (s, c) = alpha.sin_cos();
    Vector3::new(c, s, l_x * s - l_y * c)
}

/// Configuration matrix T(alpha) (3 x n) of eqs (4.5)-(4.6), (5.1): column i is
/// `[cos a_i; sin a_i; l_x,i sin a_i - l_y,i cos a_i]`.
pub fn configuration_matrix(alpha: &[f64], l_x: &[f64], l_y: &[f64]) -> Result<DMatrix<f64>> {
    let n = alpha.len();
    check::len("l_x", l_x.len(), n)?;
    check::len("l_y", l_y.len(), n)?;
    check::all_finite("alpha", alpha)?;
    check::all_finite("l_x", l_x)?;
    check::all_finite("l_y", l_y)?;
    let mut t = DMatrix::zeros(3, n);
    for i in 0..n {
        t.set_column(i, &config_column(alpha[i], l_x[i], l_y[i]));
    }
    Ok(t)
}

/// A set of thrusters with their dynamic state (thrust and azimuth angle) and faults.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterBank {
    /// Shared by clones (a bank's specs never change; a simulation's copy of a bank then
    /// allocates only its state).
    specs: Arc<[ThrusterSpec]>,
    /// Thrust produced by the healthy dynamics (the `u` of eq 4.8), N.
    f: Vec<f64>,
    /// Thrust actually delivered (`u + f_fault`), N.
    f_eff: Vec<f64>,
    alpha: Vec<f64>,
    faults: Vec<Fault>,
    latched: Vec<Option<f64>>,
    /// Columns `config_column(alpha_i, l_x,i, l_y,i)`, recomputed when `alpha_i` changes.
    cols: Vec<Vector3<f64>>,
    /// Step `dt` of the cached lag coefficients (NaN: none yet).
    lag_dt: f64,
    /// `1 - exp(-dt / T_i)` for `lag_dt` (first-order thrust response).
    lag_a: Vec<f64>,
    /// What [`ThrusterBank::step`] reads of each spec, packed (the specs do not change).
    lanes: Vec<Lane>,
    /// Whether any thruster is steerable (else the step moves no angle).
    any_steerable: bool,
}

/// The fields of a [`ThrusterSpec`] the thruster step reads, with `steerable()` and
/// `unlimited_rotation()` evaluated once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lane {
    f_min: f64,
    f_max: f64,
    time_constant: f64,
    steerable: bool,
    unlimited: bool,
    alpha_min: f64,
    alpha_max: f64,
    alpha_rate_max: f64,
    l_x: f64,
    l_y: f64,
}

impl Lane {
    fn of(s: &ThrusterSpec) -> Self {
        Self {
            f_min: s.f_min,
            f_max: s.f_max,
            time_constant: s.time_constant,
            steerable: s.steerable(),
            unlimited: s.unlimited_rotation(),
            alpha_min: s.alpha_min,
            alpha_max: s.alpha_max,
            alpha_rate_max: s.alpha_rate_max,
            l_x: s.l_x,
            l_y: s.l_y,
        }
    }
}

impl ThrusterBank {
    /// A bank from validated specs; thrust starts at 0 and angles at `alpha0`.
    pub fn new(specs: Vec<ThrusterSpec>) -> Result<Self> {
        crate::caps::at_most("thrusters", specs.len(), crate::caps::MAX_THRUSTERS)?;
        if specs.is_empty() {
            return Err(MarineError::config("thrusters", "an empty list", "at least one thruster"));
        }
        for (i, s) in specs.iter().enumerate() {
            s.validate(&format!("thrusters[{i}]"))?;
        }
        let n = specs.len();
        let alpha: Vec<f64> = specs.iter().map(|s| s.alpha0).collect();
        let cols = specs.iter().zip(&alpha).map(|(s, &a)| config_column(a, s.l_x, s.l_y)).collect();
        Ok(Self {
            f: vec![0.0; n],
            f_eff: vec![0.0; n],
            alpha,
            faults: Vec::new(),
            latched: Vec::new(),
            cols,
            lag_dt: f64::NAN,
            lag_a: vec![0.0; n],
            lanes: specs.iter().map(Lane::of).collect(),
            any_steerable: specs.iter().any(ThrusterSpec::steerable),
            specs: specs.into(),
        })
    }

    // The built-in layouts (`supply_table_4_1`, `cybership3`, `osv`) are in the vessel catalogue,
    // `crate::vessel::catalogue`.

    /// Number of thrusters.
    pub fn len(&self) -> usize {
        self.specs.len()
    }

    /// Always false (a bank has at least one thruster).
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }

    /// The specs.
    pub fn specs(&self) -> &[ThrusterSpec] {
        &self.specs
    }

    /// Healthy thrust state `u` (N).
    pub fn thrust(&self) -> &[f64] {
        &self.f
    }

    /// Delivered thrust `u + f` (N).
    pub fn thrust_delivered(&self) -> &[f64] {
        &self.f_eff
    }

    /// Azimuth angles (rad).
    pub fn alpha(&self) -> &[f64] {
        &self.alpha
    }

    /// Sets the state directly (thrust within limits, angles within limits); for tests/restarts.
    pub fn set_state(&mut self, f: &[f64], alpha: &[f64]) -> Result<()> {
        check::len("f", f.len(), self.len())?;
        check::len("alpha", alpha.len(), self.len())?;
        for (i, s) in self.specs.iter().enumerate() {
            check::in_range(&format!("f[{i}]"), f[i], s.f_min, s.f_max)?;
            if s.unlimited_rotation() {
                check::finite(&format!("alpha[{i}]"), alpha[i])?;
            } else {
                check::in_range(&format!("alpha[{i}]"), alpha[i], s.alpha_min, s.alpha_max)?;
            }
        }
        self.f.copy_from_slice(f);
        self.alpha.copy_from_slice(alpha);
        for (i, s) in self.specs.iter().enumerate() {
            self.cols[i] = config_column(self.alpha[i], s.l_x, s.l_y);
        }
        self.f_eff.copy_from_slice(f);
        Ok(())
    }

    /// Adds a fault (validated: index, time window, stall value within limits, k in [0, 1]).
    pub fn add_fault(&mut self, fault: Fault) -> Result<()> {
        let k = self.faults.len();
        let field = format!("faults[{k}]");
        if fault.thruster >= self.len() {
            return Err(MarineError::config(
                format!("{field}.thruster"),
                fault.thruster,
                format!("an index in 0..{}", self.len()),
            ));
        }
        check::finite(&format!("{field}.t_start"), fault.t_start)?;
        if fault.t_end.is_nan() || fault.t_end <= fault.t_start {
            return Err(MarineError::config(
                format!("{field}.t_end"),
                fault.t_end,
                format!("> t_start = {}", fault.t_start),
            ));
        }
        let s = &self.specs[fault.thruster];
        match fault.kind {
            FaultKind::StallAt(c) => {
                check::in_range(&format!("{field}.value"), c, s.f_min, s.f_max)?;
            }
            FaultKind::Effectiveness(e) => {
                check::in_range(&format!("{field}.value"), e, 0.0, 1.0)?;
            }
            FaultKind::Loss | FaultKind::StuckAsIs => {}
        }
        self.faults.push(fault);
        self.latched.push(None);
        Ok(())
    }

    /// The faults.
    pub fn faults(&self) -> &[Fault] {
        &self.faults
    }

    /// Advances the thrusters over `dt` (s) from time `t` towards the commands (held constant):
    /// thrust `f += (1 - exp(-dt/T)) (sat(f_cmd) - f)` (exact first-order response to a step),
    /// azimuth angle towards `sat(alpha_cmd)` by at most `alpha_rate_max dt`; then applies the
    /// faults active at `t + dt`. Non-finite commands are a [`MarineError::Numerical`].
    pub fn step(&mut self, t: f64, dt: f64, f_cmd: &[f64], alpha_cmd: &[f64]) -> Result<()> {
        let n = self.len();
        if f_cmd.len() != n || alpha_cmd.len() != n {
            return Err(MarineError::config(
                "thruster commands",
                format!("lengths {} and {}", f_cmd.len(), alpha_cmd.len()),
                format!("length {n} (one per thruster)"),
            ));
        }
        // the commands are checked before any state changes, in one branch-free pass
        if !f_cmd.iter().zip(alpha_cmd).fold(true, |ok, (f, a)| ok & f.is_finite() & a.is_finite()) {
            let i = (0..n).find(|&i| !(f_cmd[i].is_finite() && alpha_cmd[i].is_finite())).unwrap_or(0);
            return Err(MarineError::numerical(
                "thrusters.step",
                format!("non-finite command for thruster {i} at t = {t}: f = {}, alpha = {}", f_cmd[i], alpha_cmd[i]),
            ));
        }
        if dt.to_bits() != self.lag_dt.to_bits() {
            for (a, s) in self.lag_a.iter_mut().zip(&self.lanes) {
                *a = if s.time_constant > 0.0 { -(-dt / s.time_constant).exp_m1() } else { 1.0 };
            }
            self.lag_dt = dt;
        }
        let no_faults = self.faults.is_empty();
        let thrust = self.lanes.iter().zip(&mut self.f).zip(&self.lag_a).zip(f_cmd).zip(&mut self.f_eff);
        for ((((s, f), &a), &fc), fe) in thrust {
            let target = fc.clamp(s.f_min, s.f_max);
            if s.time_constant > 0.0 {
                *f += a * (target - *f);
                // guard against rounding outside the box
                *f = f.clamp(s.f_min, s.f_max);
            } else {
                *f = target;
            }
            if no_faults {
                *fe = *f;
            }
        }
        if self.any_steerable {
            let azimuths = self.lanes.iter().zip(&mut self.alpha).zip(&mut self.cols).zip(alpha_cmd);
            for (((s, alpha), col), &ac) in azimuths.filter(|(((s, _), _), _)| s.steerable) {
                let alpha_old = *alpha;
                let max_step = s.alpha_rate_max * dt;
                if s.unlimited {
                    let delta = ssa(ac - *alpha).clamp(-max_step, max_step);
                    *alpha = ssa(*alpha + delta);
                } else {
                    let goal = ac.clamp(s.alpha_min, s.alpha_max);
                    let delta = (goal - *alpha).clamp(-max_step, max_step);
                    *alpha = (*alpha + delta).clamp(s.alpha_min, s.alpha_max);
                }
                if alpha.to_bits() != alpha_old.to_bits() {
                    *col = config_column(*alpha, s.l_x, s.l_y);
                }
            }
        }
        if !no_faults {
            self.apply_faults(t + dt);
        }
        Ok(())
    }

    fn apply_faults(&mut self, t: f64) {
        self.f_eff.copy_from_slice(&self.f);
        for (k, fault) in self.faults.iter().enumerate() {
            let i = fault.thruster;
            let active = t >= fault.t_start && t < fault.t_end;
            if !active {
                self.latched[k] = None;
                continue;
            }
            self.f_eff[i] = match fault.kind {
                FaultKind::Loss => 0.0,
                FaultKind::StallAt(c) => c,
                FaultKind::StuckAsIs => *self.latched[k].get_or_insert(self.f[i]),
                FaultKind::Effectiveness(e) => e * self.f[i],
            };
        }
    }

    /// Additive fault vector `f = delivered - u` of eq (4.8), N.
    pub fn fault_vector(&self, out: &mut [f64]) {
        for i in 0..self.len().min(out.len()) {
            out[i] = self.f_eff[i] - self.f[i];
        }
    }

    /// Generalised thrust `tau = T(alpha) (u + f)` (N, N, N m, body frame); allocation-free.
    pub fn tau(&self) -> Vector3<f64> {
        let mut tau = Vector3::zeros();
        for (col, f) in self.cols.iter().zip(&self.f_eff) {
            tau += col * *f;
        }
        tau
    }

    /// Current configuration matrix T(alpha).
    pub fn configuration_matrix(&self) -> DMatrix<f64> {
        let mut t = DMatrix::zeros(3, self.len());
        for (i, col) in self.cols.iter().enumerate() {
            t.set_column(i, col);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::DVector;

    #[test]
    fn factorisation_a_b_equals_t() {
        // eqs 4.65-4.68: T(alpha) = A B(alpha), A row 3 = [-l_y, l_x] per thruster
        let (a, lx, ly) = ([0.3, -1.2, 2.5], [-0.789, -0.789, 0.636], [-0.11, 0.11, 0.0]);
        let t = configuration_matrix(&a, &lx, &ly).unwrap();
        let mut am = DMatrix::zeros(3, 6);
        let mut bm = DMatrix::zeros(6, 3);
        for i in 0..3 {
            am[(0, 2 * i)] = 1.0;
            am[(1, 2 * i + 1)] = 1.0;
            am[(2, 2 * i)] = -ly[i];
            am[(2, 2 * i + 1)] = lx[i];
            bm[(2 * i, i)] = a[i].cos();
            bm[(2 * i + 1, i)] = a[i].sin();
        }
        assert_relative_eq!(am * bm, t, epsilon = 1e-15);
    }

    #[test]
    fn supply_bank_is_the_table_4_1_choice() {
        use crate::vessel::catalogue::{SUPPLY_U_MAX, SUPPLY_U_MIN, SUPPLY_X, SUPPLY_Y};
        let a = 45f64.to_radians();
        let b = ThrusterBank::supply_table_4_1(a, -a).unwrap();
        let t = b.configuration_matrix();
        for i in 0..6 {
            let s = &b.specs()[i];
            assert_eq!((s.l_x, s.l_y, s.f_min, s.f_max), (SUPPLY_X[i], SUPPLY_Y[i], SUPPLY_U_MIN[i], SUPPLY_U_MAX[i]));
        }
        // documented values (Table 4.1 choice): yaw arms 5, -5, 32, -30, 24 sin 45, 26 sin 45
        let s45 = std::f64::consts::FRAC_1_SQRT_2;
        let yaw = [5.0, -5.0, 32.0, -30.0, 24.0 * s45, 26.0 * s45];
        for i in 0..6 {
            assert!((t[(2, i)] - yaw[i]).abs() < 1e-12, "yaw arm {i}");
        }
        assert!(ThrusterBank::supply_table_4_1(f64::NAN, 0.0).is_err());
    }

    #[test]
    fn cached_columns_follow_the_slewing_angles() {
        // tau() and T(alpha) use columns cached when alpha changes: they must equal the
        // columns of eq (5.1) at the current angles while the azimuths slew, stop and change dt
        let mut b = ThrusterBank::cybership3().unwrap();
        let (lx, ly) = ([-0.789, -0.789, 0.636], [-0.11, 0.11, 0.0]);
        for k in 0..400 {
            let dt = if k < 200 { 0.01 } else { 0.02 };
            let cmd_a = if k < 150 { [2.5, -1.0, 0.7] } else { [0.3, 0.3, -2.9] };
            b.step(f64::from(k) * dt, dt, &[5.0, -3.0, 2.0], &cmd_a).unwrap();
            let t = configuration_matrix(b.alpha(), &lx, &ly).unwrap();
            let f = DVector::from_column_slice(b.thrust_delivered());
            assert_relative_eq!(b.configuration_matrix(), t, epsilon = 1e-15);
            assert_relative_eq!(b.tau(), Vector3::from_column_slice((t * f).as_slice()), epsilon = 1e-13);
        }
        // lag coefficient recomputed for the new dt: exact first-order response from the state
        let f0 = b.thrust()[0];
        b.step(8.0, 0.05, &[10.0, 0.0, 0.0], &[0.3, 0.3, -2.9]).unwrap();
        let a = 1.0 - (-0.05_f64 / 0.2).exp(); // CyberShip 3 thruster time constant 0.2 s
        assert_relative_eq!(b.thrust()[0], f0 + a * (10.0 - f0), epsilon = 1e-12);
    }

    #[test]
    fn first_order_response_matches_exponential() {
        let mut b = ThrusterBank::new(vec![ThrusterSpec::fixed(
            "m",
            ThrusterKind::MainPropeller,
            0.0,
            0.0,
            0.0,
            -1.0,
            2.0,
            0.5,
        )])
        .unwrap();
        for k in 0..100 {
            b.step(f64::from(k) * 0.01, 0.01, &[1.0], &[0.0]).unwrap();
        }
        assert_relative_eq!(b.thrust()[0], 1.0 - (-1.0_f64 / 0.5).exp(), epsilon = 1e-12);
    }

    #[test]
    fn loss_fault_zeroes_one_thruster_only() {
        let mut b = ThrusterBank::supply_table_4_1(0.5, -0.5).unwrap();
        b.add_fault(Fault { thruster: 2, kind: FaultKind::Loss, t_start: 1.0, t_end: f64::INFINITY }).unwrap();
        let cmd = [1e5; 6];
        let al = [0.0; 6];
        b.step(0.0, 0.5, &cmd, &al).unwrap();
        assert!(b.thrust_delivered()[2] > 0.0);
        b.step(0.5, 0.5, &cmd, &al).unwrap();
        assert_eq!(b.thrust_delivered()[2], 0.0);
        for i in [0, 1, 3, 4, 5] {
            assert_eq!(b.thrust_delivered()[i], b.thrust()[i]);
        }
        assert!(b.add_fault(Fault { thruster: 6, kind: FaultKind::Loss, t_start: 0.0, t_end: 1.0 }).is_err());
        assert!(b.add_fault(Fault { thruster: 0, kind: FaultKind::StallAt(1e9), t_start: 0.0, t_end: 1.0 }).is_err());
    }

    #[test]
    fn non_finite_command_is_numerical_error_and_moves_no_thruster() {
        let mut b = ThrusterBank::supply_table_4_1(0.5, -0.5).unwrap();
        b.step(0.0, 0.1, &[1e5; 6], &[0.0; 6]).unwrap();
        let before = b.clone();
        let mut cmd = [2e5; 6];
        cmd[3] = f64::NAN;
        let e = b.step(0.1, 0.1, &cmd, &[0.0; 6]).unwrap_err();
        assert!(matches!(e, MarineError::Numerical { .. }), "{e}");
        assert!(e.to_string().contains("thruster 3"), "{e}");
        let mut alpha = [0.0; 6];
        alpha[5] = f64::INFINITY;
        assert!(b.step(0.1, 0.1, &[2e5; 6], &alpha).unwrap_err().to_string().contains("thruster 5"));
        // thrusters 0-2 come before the bad command: none of them moved
        assert_eq!(b, before);
    }
}
