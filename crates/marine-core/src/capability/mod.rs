//! Static DP capability analysis (DNV-ST-0111 Level-1 style) and the DP-class-2 consequence check.
//!
//! For each environment direction the analysis finds the largest environment level (e.g. a
//! Beaufort number) whose mean load the thrusters can balance:
//!
//! ```text
//! tau_env(beta, L) = V_w(L)^2 W(beta) + H_s(L)^2 W_d(beta) + V_c(L)^2 W_c(beta + beta_c),
//! capable at L  <=>  max { s : sum_i T_i t_i + s (1 + a) tau_env = 0, t_i attainable } >= 1
//! ```
//!
//! where `W`, `W_d`, `W_c` are load coefficient tables per unit intensity (wind per (m/s)^2 from a
//! wind-coefficient model, wave drift per m^2 of Hs, current per (m/s)^2), `beta` the direction
//! the environment comes **from** relative to the bow (0 = from ahead, pi/2 = from starboard),
//! `beta_c` the current offset, `a` the dynamic allowance, and the environment relation gives
//! `V_w`, `H_s`, `V_c` as functions of the level. The balance is a second-order-cone program
//! (Clarabel), exact for forbidden and reduced-thrust azimuth sectors (see [`thrusters`]).
//! The limiting level is found by bisection (the balance is monotone in the level whenever the
//! intensities are non-decreasing in the level, which [`EnvRelation::new`] enforces).

pub mod consequence;
pub mod solve;
pub mod thrusters;
pub mod timedomain;

use nalgebra::Vector3;
use rayon::prelude::*;

pub use solve::{Balance, S_CAP, max_scale};
pub use thrusters::{CapThruster, ForceSet, Piece};

use crate::actuator::{ThrusterKind, ThrusterSpec};
use crate::error::{MarineError, Result, check};
use crate::vessel::Vessel3;

/// Generalised load per unit intensity as a function of the relative direction, tabulated on
/// increasing angles covering one period (linear interpolation with wrap-around at 2 pi).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadTable {
    angles: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    n: Vec<f64>,
}

impl LoadTable {
    /// Builds a table; `angles` (rad) strictly increasing with `angles[last] - angles[0] < 2 pi`.
    pub fn new(field: &str, angles: Vec<f64>, x: Vec<f64>, y: Vec<f64>, n: Vec<f64>) -> Result<Self> {
        if angles.is_empty() {
            return Err(MarineError::config(format!("{field}.angles"), "an empty array", "at least one angle"));
        }
        check::increasing(&format!("{field}.angles"), &angles)?;
        let span = angles[angles.len() - 1] - angles[0];
        if span >= std::f64::consts::TAU {
            return Err(MarineError::config(format!("{field}.angles"), format!("span {span} rad"), "a span < 2 pi"));
        }
        for (name, v) in [("x", &x), ("y", &y), ("n", &n)] {
            check::len(&format!("{field}.{name}"), v.len(), angles.len())?;
            check::all_finite(&format!("{field}.{name}"), v)?;
        }
        Ok(Self { angles, x, y, n })
    }

    /// Load per unit intensity at relative direction `beta` (rad).
    pub fn at(&self, beta: f64) -> Vector3<f64> {
        let tau = std::f64::consts::TAU;
        let n = self.angles.len();
        if n == 1 {
            return Vector3::new(self.x[0], self.y[0], self.n[0]);
        }
        let a0 = self.angles[0];
        let b = a0 + (beta - a0).rem_euclid(tau);
        // segment k: [angles[k], angles[k+1]], last segment wraps to angles[0] + 2 pi
        let k = match self.angles.partition_point(|&a| a <= b) {
            0 => 0,
            p => p - 1,
        };
        let (lo, hi, k2) =
            if k + 1 < n { (self.angles[k], self.angles[k + 1], k + 1) } else { (self.angles[k], a0 + tau, 0) };
        let w = if hi > lo { (b - lo) / (hi - lo) } else { 0.0 };
        Vector3::new(
            self.x[k] + w * (self.x[k2] - self.x[k]),
            self.y[k] + w * (self.y[k2] - self.y[k]),
            self.n[k] + w * (self.n[k2] - self.n[k]),
        )
    }
}

/// Environment relation: wind speed, significant wave height and current speed as non-decreasing
/// piecewise-linear functions of a scalar level (e.g. the Beaufort number).
#[derive(Debug, Clone, PartialEq)]
pub struct EnvRelation {
    level: Vec<f64>,
    wind_speed: Vec<f64>,
    hs: Vec<f64>,
    current_speed: Vec<f64>,
}

impl EnvRelation {
    /// Builds the relation; every column non-negative and non-decreasing in the level.
    pub fn new(level: Vec<f64>, wind_speed: Vec<f64>, hs: Vec<f64>, current_speed: Vec<f64>) -> Result<Self> {
        check::increasing("relation.level", &level)?;
        for (name, v) in [("wind_speed", &wind_speed), ("hs", &hs), ("current_speed", &current_speed)] {
            check::len(&format!("relation.{name}"), v.len(), level.len())?;
            for (i, x) in v.iter().enumerate() {
                check::non_negative(&format!("relation.{name}[{i}]"), *x)?;
                if i > 0 && *x < v[i - 1] {
                    return Err(MarineError::config(
                        format!("relation.{name}[{i}]"),
                        x,
                        format!("a value >= the previous one ({}): the relation must be non-decreasing", v[i - 1]),
                    ));
                }
            }
        }
        Ok(Self { level, wind_speed, hs, current_speed })
    }

    /// Lowest and highest level of the table.
    pub fn range(&self) -> (f64, f64) {
        (self.level[0], self.level[self.level.len() - 1])
    }

    /// The levels of the table.
    pub fn levels(&self) -> &[f64] {
        &self.level
    }

    /// Piecewise-linear interpolation of a further column `v` (one value per level, e.g. the
    /// peak period) at level `l`, held constant outside the table.
    pub fn interpolate(&self, field: &str, v: &[f64], l: f64) -> Result<f64> {
        check::len(field, v.len(), self.level.len())?;
        Ok(self.interp(v, l))
    }

    /// Interpolation bracket of level `l`: `(k, k2, w)` with the value `(1 - w) v[k] + w v[k2]`
    /// (held constant outside the table; a NaN level is held at the bottom).
    fn bracket(&self, l: f64) -> (usize, usize, f64) {
        let n = self.level.len();
        if n == 1 || l.partial_cmp(&self.level[0]) != Some(std::cmp::Ordering::Greater) {
            return (0, 0, 0.0);
        }
        if l >= self.level[n - 1] {
            return (n - 1, n - 1, 0.0);
        }
        let k = self.level.partition_point(|&a| a <= l).saturating_sub(1);
        (k, k + 1, (l - self.level[k]) / (self.level[k + 1] - self.level[k]))
    }

    fn interp(&self, v: &[f64], l: f64) -> f64 {
        let n = self.level.len();
        // a NaN level (no bracket exists) is held at the bottom of the table like l <= lo
        if n == 1 || l.partial_cmp(&self.level[0]) != Some(std::cmp::Ordering::Greater) {
            return v[0];
        }
        if l >= self.level[n - 1] {
            return v[n - 1];
        }
        let k = self.level.partition_point(|&a| a <= l).saturating_sub(1);
        let w = (l - self.level[k]) / (self.level[k + 1] - self.level[k]);
        v[k] + w * (v[k + 1] - v[k])
    }

    /// `(wind speed m/s, Hs m, current speed m/s)` at level `l`.
    pub fn at(&self, l: f64) -> (f64, f64, f64) {
        (self.interp(&self.wind_speed, l), self.interp(&self.hs, l), self.interp(&self.current_speed, l))
    }
}

/// The environmental load model of the capability analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentModel {
    /// Wind load per (m/s)^2 of wind speed.
    pub wind: Option<LoadTable>,
    /// Mean wave drift load per m^2 of Hs^2.
    pub drift: Option<LoadTable>,
    /// Mean wave drift load at each level of the relation, N, N, N m (not per unit intensity: e.g.
    /// `2 int S(w) D(w, beta) dw` of that level's sea spectrum and a database's drift coefficients
    /// `D`), piecewise linear in the level between the relation's levels and held outside them.
    /// One table per level of `relation`; added to `drift` if both are given.
    pub drift_levels: Option<Vec<LoadTable>>,
    /// Current load per (m/s)^2 of current speed (stand-in or user table).
    pub current: Option<LoadTable>,
    /// Current load from the vessel's own hydrodynamic model ([`Vessel3::hydro_forces`]): a hull
    /// at rest in a current of speed `V_c` coming from `b` (relative to the bow) has
    /// `nu_r = V_c [cos b, sin b, 0]` and feels `-hydro_forces(nu_r)` (linear damping, and for the
    /// osv also the Munk moment `C_A(nu_r) nu_r`, the blended surge and the cross-flow drag).
    /// Added to `current` if both are given.
    pub current_hull: Option<Vessel3>,
    /// Direction of the current relative to wind and waves, rad (0 = collinear).
    pub current_offset: f64,
    /// Level to intensities.
    pub relation: EnvRelation,
    /// Dynamic allowance `a`: the thrusters must balance `(1 + a) tau_env`.
    pub dynamic_allowance: f64,
}

impl EnvironmentModel {
    /// Mean environmental load at relative direction `beta` (from) and level `l`, N, N, N m.
    pub fn tau(&self, beta: f64, l: f64) -> Vector3<f64> {
        let (vw, hs, vc) = self.relation.at(l);
        let mut t = Vector3::zeros();
        if let Some(w) = &self.wind {
            t += w.at(beta) * (vw * vw);
        }
        if let Some(d) = &self.drift {
            t += d.at(beta) * (hs * hs);
        }
        if let Some(d) = &self.drift_levels {
            let (k, k2, w) = self.relation.bracket(l);
            t += d[k].at(beta) * (1.0 - w) + d[k2].at(beta) * w;
        }
        if let Some(c) = &self.current {
            t += c.at(beta + self.current_offset) * (vc * vc);
        }
        if let Some(v) = &self.current_hull {
            let (s, c) = (beta + self.current_offset).sin_cos();
            t -= v.hydro_forces(&Vector3::new(vc * c, vc * s, 0.0));
        }
        t * (1.0 + self.dynamic_allowance)
    }
}

/// Capability of one thruster configuration over the directions.
#[derive(Debug, Clone, PartialEq)]
pub struct CapabilityPolar {
    /// Directions the environment comes from, relative to the bow, rad.
    pub directions: Vec<f64>,
    /// Limiting level per direction (capped at the top of the relation).
    pub level: Vec<f64>,
    /// Whether the level is limited by the thrusters (false: the top of the relation is held).
    pub limited: Vec<bool>,
    /// Thrust utilisation |t_i| / f_max of each thruster at the limiting level, per direction.
    pub utilisation: Vec<Vec<f64>>,
}

/// Thrusters of a static capability problem given column-wise (one entry per thruster): kind
/// "azimuth" (`f_max` N, with `forbidden` sectors and `reduced` zones) or "fixed" (at angle
/// `alpha` rad, `f_min`..`f_max` N); every column as long as `names`.
#[allow(clippy::too_many_arguments)]
pub fn static_thrusters(
    names: &[String],
    kinds: &[String],
    x: &[f64],
    y: &[f64],
    f_min: &[f64],
    f_max: &[f64],
    alpha: &[f64],
    forbidden: &[Vec<(f64, f64)>],
    reduced: &[Vec<(f64, f64, f64)>],
) -> Result<Vec<ThrusterSpec>> {
    let n = names.len();
    for (field, len) in [
        ("kinds", kinds.len()),
        ("x", x.len()),
        ("y", y.len()),
        ("f_min", f_min.len()),
        ("f_max", f_max.len()),
        ("alpha", alpha.len()),
        ("forbidden", forbidden.len()),
        ("reduced", reduced.len()),
    ] {
        if len != n {
            return Err(MarineError::config(
                format!("thrusters.{field}"),
                format!("length {len}"),
                format!("length {n}"),
            ));
        }
    }
    (0..n)
        .map(|i| match kinds[i].as_str() {
            "azimuth" => Ok(ThrusterSpec {
                forbidden: forbidden[i].clone(),
                reduced: reduced[i].clone(),
                ..ThrusterSpec::azimuth(&names[i], x[i], y[i], 0.0, f_max[i], 0.0, 0.0)
            }),
            "fixed" => {
                Ok(ThrusterSpec::fixed(&names[i], ThrusterKind::Azimuth, x[i], y[i], alpha[i], f_min[i], f_max[i], 0.0))
            }
            other => Err(MarineError::config(format!("thrusters[{i}].kind"), other, "'azimuth' or 'fixed'")),
        })
        .collect()
}

/// Thruster `i` of a time-domain problem by kind: "main", "tunnel", "fixed" (at angle `alpha`
/// rad, `f_min`..`f_max` N, time constant `tc` s) or "azimuth" (`f_max` N, `tc` s, turn `rate`
/// rad/s).
#[allow(clippy::too_many_arguments)]
pub fn thruster_by_kind(
    i: usize,
    name: &str,
    kind: &str,
    x: f64,
    y: f64,
    alpha: f64,
    f_min: f64,
    f_max: f64,
    tc: f64,
    rate: f64,
) -> Result<ThrusterSpec> {
    let fixed = |k| ThrusterSpec::fixed(name, k, x, y, alpha, f_min, f_max, tc);
    match kind {
        "main" => Ok(fixed(ThrusterKind::MainPropeller)),
        "tunnel" => Ok(fixed(ThrusterKind::Tunnel)),
        "fixed" => Ok(fixed(ThrusterKind::Azimuth)),
        "azimuth" => Ok(ThrusterSpec::azimuth(name, x, y, 0.0, f_max, tc, rate)),
        other => {
            Err(MarineError::config(format!("thrusters[{i}].kind"), other, "'main', 'tunnel', 'fixed' or 'azimuth'"))
        }
    }
}

/// A static capability problem: thrusters plus environment model.
#[derive(Debug, Clone)]
pub struct Capability {
    thrusters: Vec<CapThruster>,
    env: EnvironmentModel,
}

impl Capability {
    /// Validates the thruster descriptions and the environment; the analysis reads each
    /// thruster through its capability projection [`CapThruster::of`].
    pub fn new(thrusters: &[ThrusterSpec], env: EnvironmentModel) -> Result<Self> {
        crate::caps::at_most("thrusters", thrusters.len(), crate::caps::MAX_THRUSTERS)?;
        if thrusters.is_empty() {
            return Err(MarineError::config("thrusters", "an empty list", "at least one thruster"));
        }
        for (i, t) in thrusters.iter().enumerate() {
            t.validate(&format!("thrusters[{i}]"))?;
        }
        let thrusters: Vec<CapThruster> = thrusters.iter().map(CapThruster::of).collect();
        check::non_negative("dynamic_allowance", env.dynamic_allowance)?;
        check::finite("current_offset", env.current_offset)?;
        if let Some(d) = &env.drift_levels {
            check::len("drift_levels", d.len(), env.relation.levels().len())?;
        }
        Ok(Self { thrusters, env })
    }

    /// The thrusters.
    pub fn thrusters(&self) -> &[CapThruster] {
        &self.thrusters
    }

    /// The environment model.
    pub fn environment(&self) -> &EnvironmentModel {
        &self.env
    }

    fn active(&self, failed: &[usize]) -> Result<Vec<&CapThruster>> {
        if let Some(&bad) = failed.iter().find(|&&i| i >= self.thrusters.len()) {
            return Err(MarineError::config("failed", bad, format!("thruster indices < {}", self.thrusters.len())));
        }
        Ok(self.thrusters.iter().enumerate().filter(|(i, _)| !failed.contains(i)).map(|(_, t)| t).collect())
    }

    /// Largest scale of the load at `(beta, level)` with the `failed` thrusters removed.
    pub fn balance(&self, beta: f64, level: f64, failed: &[usize]) -> Result<Balance> {
        check::finite("beta", beta)?;
        check::finite("level", level)?;
        let active = self.active(failed)?;
        max_scale(&active, &self.env.tau(beta, level), &Vector3::zeros())
    }

    /// Limiting level for one direction (bisection to `tol` in level).
    pub fn limit(&self, beta: f64, failed: &[usize], tol: f64) -> Result<(f64, bool, Balance)> {
        check::positive("tol", tol)?;
        check::finite("beta", beta)?;
        let active = self.active(failed)?;
        let (lo0, hi0) = self.env.relation.range();
        crate::capability::timedomain::check_tolerance("tol", tol, lo0, hi0)?;
        // the balance returned: that of the last level that passed, or of the last evaluated when
        // none did (the lowest level fails)
        let (mut passed, mut failed_last) = (None, None);
        let (level, limited) = crate::capability::timedomain::bisect_level(lo0, hi0, tol, |l| {
            let b = max_scale(&active, &self.env.tau(beta, l), &Vector3::zeros())?;
            let pass = b.s >= 1.0;
            if pass {
                passed = Some(b);
            } else {
                failed_last = Some(b);
            }
            Ok(pass)
        })?;
        let best = passed
            .or(failed_last)
            .ok_or_else(|| MarineError::numerical("capability limit", "the bisection evaluated no level"))?;
        Ok((level, limited, best))
    }

    /// Level tolerance of [`Capability::polar`] when the caller names none.
    pub const POLAR_TOL: f64 = 1e-4;

    /// Capability polar for the `failed` thrusters removed, over `directions` (rad), in parallel
    /// (order and values independent of the thread count).
    pub fn polar(&self, directions: &[f64], failed: &[usize], tol: f64) -> Result<CapabilityPolar> {
        check::all_finite("directions", directions)?;
        let active_idx: Vec<usize> = (0..self.thrusters.len()).filter(|i| !failed.contains(i)).collect();
        crate::parallel::progress_expect(directions.len());
        let rows: Vec<Result<(f64, bool, Vec<f64>)>> = directions
            .par_iter()
            .map(|&beta| {
                let _job = crate::parallel::job("capability polar")?;
                let (l, limited, b) = self.limit(beta, failed, tol)?;
                let mut util = vec![0.0; self.thrusters.len()];
                for (k, &i) in active_idx.iter().enumerate() {
                    let (tx, ty) = b.thrust[k];
                    util[i] = tx.hypot(ty) / thrust_rating(&self.thrusters[i]);
                }
                Ok((l, limited, util))
            })
            .collect();
        let mut out =
            CapabilityPolar { directions: directions.to_vec(), level: vec![], limited: vec![], utilisation: vec![] };
        for r in rows {
            let (l, lim, u) = r?;
            out.level.push(l);
            out.limited.push(lim);
            out.utilisation.push(u);
        }
        Ok(out)
    }

    /// DP-class-2 consequence check: for the environment `(beta, level)`, the balance scale `s`
    /// after each failure group (s >= 1: position can still be held).
    pub fn consequence(&self, beta: f64, level: f64, groups: &[Vec<usize>]) -> Result<Vec<f64>> {
        groups.iter().map(|g| self.balance(beta, level, g).map(|b| b.s)).collect()
    }
}

fn thrust_rating(t: &CapThruster) -> f64 {
    match t.set {
        ForceSet::Azimuth { f_max, .. } => f_max,
        ForceSet::Fixed { f_min, f_max, .. } => f_max.max(-f_min),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn azimuth(name: &str, x: f64, y: f64, f_max: f64) -> ThrusterSpec {
        ThrusterSpec::azimuth(name, x, y, 0.0, f_max, 0.0, 0.0)
    }

    fn wind_only(cx: f64) -> EnvironmentModel {
        // wind from ahead pushes aft: load -cx V^2 in surge whatever the direction (isotropic test table)
        let angles: Vec<f64> = (0..36).map(|k| f64::from(k) * PI / 18.0).collect();
        let x: Vec<f64> = angles.iter().map(|a| -cx * a.cos()).collect();
        let y: Vec<f64> = angles.iter().map(|a| -cx * a.sin()).collect();
        let n = vec![0.0; 36];
        EnvironmentModel {
            wind: Some(LoadTable::new("wind", angles, x, y, n).unwrap()),
            drift: None,
            drift_levels: None,
            current: None,
            current_hull: None,
            current_offset: 0.0,
            relation: EnvRelation::new(vec![0.0, 100.0], vec![0.0, 100.0], vec![0.0, 0.0], vec![0.0, 0.0]).unwrap(),
            dynamic_allowance: 0.0,
        }
    }

    #[test]
    fn hand_computable_single_thruster_case() {
        // one azimuth at the origin, F = 1000 N; wind load |tau| = c V^2 with c = 2.5 -> V* = sqrt(F/c) = 20 m/s
        let cap = Capability::new(&[azimuth("a", 0.0, 0.0, 1000.0)], wind_only(2.5)).unwrap();
        let (l, limited, b) = cap.limit(PI / 18.0 * 5.0, &[], 1e-9).unwrap();
        assert!(limited);
        assert_relative_eq!(l, 20.0, epsilon = 1e-7);
        assert_relative_eq!(b.s, 1.0, epsilon = 1e-6); // exactly saturated at the limit
        let just_above = cap.balance(PI / 18.0 * 5.0, l + 1e-3, &[]).unwrap();
        assert!(just_above.s < 1.0);
    }

    #[test]
    fn hostile_levels_and_tolerances_are_errors_not_panics_or_hangs() {
        // issue 14: a NaN level indexed out of bounds; tol = 1e-300 never ended the bisection
        let cap = Capability::new(&[azimuth("a", 0.0, 0.0, 1000.0)], wind_only(2.5)).unwrap();
        assert_eq!(cap.env.relation.at(f64::NAN), cap.env.relation.at(0.0)); // the table's floor
        let e = cap.balance(0.3, f64::NAN, &[]).unwrap_err();
        assert!(e.to_string().starts_with("level:"), "{e}");
        let e = cap.limit(0.3, &[], 1e-300).unwrap_err();
        assert!(e.to_string().starts_with("tol: expected a tolerance >= 1e-10"), "{e}");
        assert!(cap.limit(f64::NAN, &[], 1e-3).is_err());
        // the smallest accepted tolerance converges in at most 2 + log2(range / tol) ~ 43 halvings
        let (l, _, _) = cap.limit(PI / 18.0 * 5.0, &[], 1e-10).unwrap();
        assert_relative_eq!(l, 20.0, epsilon = 1e-8);
    }

    #[test]
    fn symmetric_layout_gives_symmetric_capability() {
        let th =
            vec![azimuth("p", -10.0, -2.0, 500.0), azimuth("s", -10.0, 2.0, 500.0), azimuth("b", 12.0, 0.0, 300.0)];
        let mut env = wind_only(1.0);
        // add a yaw moment antisymmetric in the direction, as a real wind table has
        let angles: Vec<f64> = (0..36).map(|k| f64::from(k) * PI / 18.0).collect();
        let x: Vec<f64> = angles.iter().map(|a| -a.cos()).collect();
        let y: Vec<f64> = angles.iter().map(|a| -a.sin()).collect();
        let n: Vec<f64> = angles.iter().map(|a| -3.0 * (2.0 * a).sin()).collect();
        env.wind = Some(LoadTable::new("wind", angles, x, y, n).unwrap());
        let cap = Capability::new(&th, env).unwrap();
        let dirs: Vec<f64> = (0..36).map(|k| f64::from(k) * PI / 18.0).collect();
        let polar = cap.polar(&dirs, &[], 1e-6).unwrap();
        for k in 1..18 {
            assert_relative_eq!(polar.level[k], polar.level[36 - k], epsilon = 1e-4);
        }
    }

    #[test]
    fn removing_a_thruster_never_increases_capability() {
        let th =
            vec![azimuth("p", -10.0, -2.0, 500.0), azimuth("s", -10.0, 2.0, 500.0), azimuth("b", 12.0, 0.0, 300.0)];
        let cap = Capability::new(&th, wind_only(1.0)).unwrap();
        let dirs: Vec<f64> = (0..12).map(|k| f64::from(k) * PI / 6.0).collect();
        let full = cap.polar(&dirs, &[], 1e-6).unwrap();
        for f in 0..3 {
            let failed = cap.polar(&dirs, &[f], 1e-6).unwrap();
            for k in 0..dirs.len() {
                assert!(failed.level[k] <= full.level[k] + 1e-6, "failure {f} dir {k}");
            }
        }
    }

    #[test]
    fn drift_per_level_is_interpolated_in_the_level_and_sized_to_the_relation() {
        // levels 0, 10, 20 with drifts 0, 100 N and 400 N (from ahead, pushing aft): at level 15 the
        // load is the mean 250 N; one thruster of 200 N holds up to level 10 + 10 (200 - 100) / 300
        let mut env = wind_only(0.0);
        env.relation = EnvRelation::new(vec![0.0, 10.0, 20.0], vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]).unwrap();
        let iso = |f: f64| LoadTable::new("d", vec![0.0], vec![-f], vec![0.0], vec![0.0]).unwrap();
        env.drift_levels = Some(vec![iso(0.0), iso(100.0), iso(400.0)]);
        assert_relative_eq!(env.tau(0.3, 15.0)[0], -250.0, epsilon = 1e-12);
        assert_relative_eq!(env.tau(0.3, 25.0)[0], -400.0, epsilon = 1e-12);
        let cap = Capability::new(&[azimuth("a", 0.0, 0.0, 200.0)], env.clone()).unwrap();
        let (l, limited, _) = cap.limit(0.0, &[], 1e-9).unwrap();
        assert!(limited);
        assert_relative_eq!(l, 10.0 + 10.0 / 3.0, epsilon = 1e-7);
        env.drift_levels = Some(vec![iso(0.0)]);
        let e = Capability::new(&[azimuth("a", 0.0, 0.0, 200.0)], env).unwrap_err();
        assert!(e.to_string().starts_with("drift_levels"), "{e}");
    }

    #[test]
    fn load_table_wraps_around() {
        let t = LoadTable::new("w", vec![0.0, PI], vec![1.0, -1.0], vec![0.0, 2.0], vec![0.0, 0.0]).unwrap();
        assert_relative_eq!(t.at(1.5 * PI)[0], 0.0, epsilon = 1e-12);
        assert_relative_eq!(t.at(-0.5 * PI)[1], 1.0, epsilon = 1e-12);
        assert_relative_eq!(t.at(2.0 * PI)[0], 1.0, epsilon = 1e-12);
    }

    #[test]
    fn relation_must_be_non_decreasing() {
        let e = EnvRelation::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![2.0, 1.0], vec![0.0, 0.0]).unwrap_err();
        assert!(e.to_string().starts_with("relation.hs[1]"), "{e}");
    }
}
