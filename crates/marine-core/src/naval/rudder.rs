//! Rudder force model (thesis eq 3.51) and rudder machinery (Sec 3.1.3, 3.2.8).

use nalgebra::Vector3;

use crate::error::{MarineError, Result, check};
use crate::math;

/// Rudder lift and its lever arms (eq 3.51).
///
/// `tau_rud = [1; -R_rud; -LCG] L_rud` (sway N, roll N m, yaw N m) with
/// `L_rud = 0.5 rho U^2 A_r (dC_L/d alpha) delta` (effective angle of attack = mechanical angle
/// `delta`, rad; linear lift, the MSS stall angle of 23 deg is not applied: the thesis limits the
/// rudder to 40 deg with this linear map).
///
/// Lever arms: the thesis measures `R_rud`, `LCG` from the CG, but the equations of motion of the
/// naval vessel are written about the PMM body origin (the CG is at `(x_G, 0, z_G)`), so a force
/// must be referred to that origin. Here the centre of pressure is given by its body-frame
/// coordinates `x_r` (m, negative aft) and `z_r` (m, positive down) **relative to the model
/// origin**, so `R_rud = z_r`, `LCG = -x_r`. Defaults `x_r = -23.79 m` (rudder stock = aft
/// perpendicular: `x_G - h.LCG = -3.38 - 20.41`) and `z_r = 2.97 m`, the depth that reproduces
/// the thesis' RHP zero q1 = 0.1794 rad/s at 15 kn (§2.3, §8 #6). A positive `delta` gives a
/// positive (starboard) sway force, a negative roll moment and a negative (port-turning) yaw
/// moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderGeometry {
    /// Rudder area A_r [rudder.A], m^2.
    pub area: f64,
    /// Lift slope dC_L/d alpha, 1/rad (MSS rudder.dCL = 0.054 per deg).
    pub dcl_dalpha: f64,
    /// x of the centre of pressure in the body frame (model origin), m.
    pub x_r: f64,
    /// z of the centre of pressure in the body frame (model origin, positive down), m.
    pub z_r: f64,
}

impl Default for RudderGeometry {
    /// MSS rudder data (A = 1.5 m^2, dCL = 0.054/deg) and the lever arms described above.
    fn default() -> Self {
        Self { area: 1.5, dcl_dalpha: 0.054_f64.to_degrees(), x_r: -23.79, z_r: 2.97 }
    }
}

impl RudderGeometry {
    /// Validated constructor (`area > 0`, `dcl_dalpha > 0`, arms finite).
    pub fn new(area: f64, dcl_dalpha: f64, x_r: f64, z_r: f64) -> Result<Self> {
        let g = Self { area, dcl_dalpha, x_r, z_r };
        g.validate()?;
        Ok(g)
    }

    /// Checks the invariants of [`RudderGeometry::new`].
    pub fn validate(&self) -> Result<()> {
        check::positive("rudder.area", self.area)?;
        check::positive("rudder.dcl_dalpha", self.dcl_dalpha)?;
        check::finite("rudder.x_r", self.x_r)?;
        check::finite("rudder.z_r", self.z_r)?;
        Ok(())
    }

    /// Lift per unit angle `tau_rud_bar = 0.5 rho U^2 A_r dC_L/d alpha`, N/rad, at inflow speed
    /// `speed` (m/s; `U |U|` so that the sign follows the flow).
    #[inline]
    pub fn lift_gain(&self, rho: f64, speed: f64) -> f64 {
        0.5 * rho * speed * speed.abs() * self.area * self.dcl_dalpha
    }

    /// Lift `L_rud = tau_rud_bar delta`, N (eq 3.51), `delta` in rad.
    #[inline]
    pub fn lift(&self, rho: f64, speed: f64, delta: f64) -> f64 {
        self.lift_gain(rho, speed) * delta
    }

    /// Direction column `[1; -R_rud; -LCG] = [1; -z_r; x_r]` (sway, roll, yaw per N of lift).
    #[inline]
    pub fn column(&self) -> Vector3<f64> {
        Vector3::new(1.0, -self.z_r, self.x_r)
    }

    /// `tau_rud = column * L_rud`, [Y N, K N m, N N m].
    #[inline]
    pub fn tau(&self, rho: f64, speed: f64, delta: f64) -> Vector3<f64> {
        self.column() * self.lift(rho, speed, delta)
    }
}

/// Rudder servo: first-order lag with angle and rate saturation (Sec 3.1.3; limits of Sec 3.2.8).
///
/// Continuous model `delta_dot = sat_rate((sat_angle(delta_c) - delta) / T)`. The discrete step
/// [`RudderMachinery::step`] moves `delta` towards the saturated command by the exact lag
/// increment `(1 - exp(-h/T))` and then limits the move to `rate_max h`: it never overshoots, so
/// from `|delta| <= angle_max` the angle and rate limits hold exactly at every step (`T = 0`:
/// pure rate-limited servo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderMachinery {
    /// Angle limit, rad (thesis: 40 deg).
    pub max_angle: f64,
    /// Rate limit, rad/s (thesis: 20 deg/s).
    pub max_rate: f64,
    /// Lag time constant T_r, s (not given; default 0.1 s, five times faster than the dominant
    /// roll mode as Sec 3.1.3 requires).
    pub time_constant: f64,
}

impl Default for RudderMachinery {
    /// 40 deg, 20 deg/s (Sec 3.2.8), T_r = 0.1 s `[ASSUMED]`.
    fn default() -> Self {
        Self { max_angle: 40f64.to_radians(), max_rate: 20f64.to_radians(), time_constant: 0.1 }
    }
}

impl RudderMachinery {
    /// Validated constructor: limits > 0, `time_constant >= 0`.
    pub fn new(max_angle: f64, max_rate: f64, time_constant: f64) -> Result<Self> {
        check::positive("rudder_machinery.max_angle", max_angle)?;
        check::positive("rudder_machinery.max_rate", max_rate)?;
        check::non_negative("rudder_machinery.time_constant", time_constant)?;
        Ok(Self { max_angle, max_rate, time_constant })
    }

    /// Continuous-time rate `delta_dot` (rad/s) at angle `delta` for command `cmd` (rad).
    #[inline]
    pub fn rate(&self, delta: f64, cmd: f64) -> f64 {
        let target = math::sat(cmd, self.max_angle);
        if self.time_constant > 0.0 {
            math::sat((target - delta) / self.time_constant, self.max_rate)
        } else {
            // infinitely fast lag: the rate limit alone (bang-bang towards the target)
            if target == delta { 0.0 } else { (target - delta).signum() * self.max_rate }
        }
    }

    /// One step of length `h` (s) from `delta` towards `cmd`; returns the new angle (rad).
    #[inline]
    pub fn step(&self, delta: f64, cmd: f64, h: f64) -> f64 {
        lag_rate_step(delta, cmd, self.max_angle, self.max_rate, self.time_constant, h)
    }

    /// Response to a command series (one value per step of `h`), starting at `delta0`; returns
    /// the angle after each step (same length as `cmd`).
    pub fn response(&self, delta0: f64, cmd: &[f64], h: f64) -> Result<Vec<f64>> {
        Self::new(self.max_angle, self.max_rate, self.time_constant)?;
        check::positive("h", h)?;
        check::all_finite("cmd", cmd)?;
        if !(delta0.is_finite() && delta0.abs() <= self.max_angle) {
            return Err(MarineError::config("delta0", delta0, format!("|delta0| <= max_angle = {}", self.max_angle)));
        }
        let mut d = delta0;
        Ok(cmd
            .iter()
            .map(|&c| {
                d = self.step(d, c, h);
                d
            })
            .collect())
    }
}

/// Exact first-order-lag increment towards the clamped target, limited to `rate h`.
#[inline]
pub(crate) fn lag_rate_step(z: f64, cmd: f64, max: f64, rate: f64, tau: f64, h: f64) -> f64 {
    // `math::clamp`, not `f64::clamp`: the limits come from public fields, and an inverted or
    // NaN limit must not abort the interpreter (the validated entry points reject it).
    let target = math::sat(cmd, max);
    let frac = if tau > 0.0 { -(-h / tau).exp_m1() } else { 1.0 };
    let max_move = rate * h;
    let mv = math::sat((target - z) * frac, max_move);
    z + mv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn machinery_never_exceeds_limits() {
        let m = RudderMachinery::default();
        let cmd: Vec<f64> =
            (0..2000).map(|k| 2.0 * (0.01 * f64::from(k)).sin() + if k % 7 == 0 { 5.0 } else { 0.0 }).collect();
        let out = m.response(0.0, &cmd, 0.05).unwrap();
        let mut prev = 0.0;
        for &d in &out {
            assert!(d.abs() <= m.max_angle * (1.0 + 1e-15));
            assert!((d - prev).abs() <= m.max_rate * 0.05 * (1.0 + 1e-12));
            prev = d;
        }
    }

    #[test]
    fn lag_step_is_exact_below_rate_limit() {
        let m = RudderMachinery::new(1.0, 100.0, 0.5).unwrap();
        let d = m.step(0.0, 0.1, 0.2);
        assert!((d - 0.1 * (1.0 - (-0.4f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn invalid_public_fields_give_an_error_not_a_panic() {
        // the fields are public, so a caller can build machinery that `new` would refuse
        let m = RudderMachinery { max_angle: -0.1, max_rate: f64::NAN, time_constant: 0.1 };
        let d = m.step(0.0, 0.3, 0.05);
        let r = m.rate(0.0, 0.3);
        assert!(d.is_finite() || d.is_nan());
        assert!(r.is_finite() || r.is_nan());
        let err = m.response(0.0, &[0.3], 0.05).unwrap_err();
        assert!(err.to_string().contains("rudder_machinery.max_angle"), "{err}");
        // a NaN command stays NaN (seen by the finite checks) instead of being clipped to a limit
        assert!(RudderMachinery::default().step(0.0, f64::NAN, 0.05).is_nan());
    }

    #[test]
    fn bad_input_is_config_error() {
        assert!(RudderMachinery::new(-1.0, 1.0, 0.1).is_err());
        assert!(RudderGeometry::new(0.0, 1.0, 0.0, 0.0).is_err());
        assert!(RudderMachinery::default().response(1.0, &[0.0], 0.1).is_err());
    }
}
