//! Active-fin force model (thesis eq 3.52) and fin machinery (Sec 3.2.8, §8 #10).

use nalgebra::Vector3;

use super::rudder::lag_rate_step;
use crate::error::{MarineError, Result, check};

/// Fin pair geometry and lift curve (eq 3.52).
///
/// `tau_fins = [sin(alpha_tilt); 2 R_fins; FCG sin(alpha_tilt)] N_fins` (sway N, roll N m, yaw
/// N m), `N_fins` the normal force of one fin (N, the control input of Sec 3.2.3). The signs of
/// (3.52) are lost in the PDF (§2.4 `[AMBIG]`); they are taken as printed (all `+`), i.e. a
/// positive `N_fins` is the fin-pair action that produces a positive (starboard-down) roll moment.
/// `FCG` is read as the signed x of the fin centre of pressure relative to the model origin
/// (`x_fins`; same reasoning as for the rudder arms, see `RudderGeometry`).
///
/// The thesis and MSS give no fin geometry; the defaults are `[ASSUMED]`: roll arm 4.0 m (fins at
/// the bilge of the 8.6 m beam hull), `x_fins = x_G = -3.38 m` (at the CG), tilt 0, area
/// 1.5 m^2 and lift slope 0.054/deg (the MSS rudder foil), stall 28.8 deg (Sec 3.2.8). With these,
/// the stall force at 7 m/s is 5.8e4 N, matching the ~6e4 N peaks of Fig 3.12.
///
/// Lift `N_fins ~= L_fins = 0.5 rho U^2 A_f (dC_L/d alpha) alpha`, linear up to the stall angle
/// (Sec 3.2.7: the fin angle is recovered from `N_fins` through the lift curve; drag neglected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinGeometry {
    /// Roll arm R_fins (distance of the fin CP from the roll axis), m.
    pub r_fins: f64,
    /// x of the fin CP in the body frame (FCG w.r.t. the model origin), m.
    pub x_fins: f64,
    /// Tilt angle alpha_tilt, rad.
    pub tilt: f64,
    /// Area of one fin, m^2.
    pub area: f64,
    /// Lift slope dC_L/d alpha, 1/rad.
    pub dcl_dalpha: f64,
    /// Stall angle, rad (28.8 deg).
    pub stall_angle: f64,
}

impl Default for FinGeometry {
    /// The `[ASSUMED]` defaults listed in the type documentation.
    fn default() -> Self {
        Self {
            r_fins: 4.0,
            x_fins: -3.38,
            tilt: 0.0,
            area: 1.5,
            dcl_dalpha: 0.054_f64.to_degrees(),
            stall_angle: 28.8_f64.to_radians(),
        }
    }
}

impl FinGeometry {
    /// Validated constructor: `r_fins > 0`, `|tilt| <= pi/2`, `area, dcl_dalpha > 0`,
    /// `0 < stall_angle < pi/2`.
    pub fn new(r_fins: f64, x_fins: f64, tilt: f64, area: f64, dcl_dalpha: f64, stall_angle: f64) -> Result<Self> {
        let g = Self { r_fins, x_fins, tilt, area, dcl_dalpha, stall_angle };
        g.validate()?;
        Ok(g)
    }

    /// Checks the invariants of [`FinGeometry::new`].
    pub fn validate(&self) -> Result<()> {
        check::positive("fins.r_fins", self.r_fins)?;
        check::finite("fins.x_fins", self.x_fins)?;
        check::in_range("fins.tilt", self.tilt, -std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2)?;
        check::positive("fins.area", self.area)?;
        check::positive("fins.dcl_dalpha", self.dcl_dalpha)?;
        if !(self.stall_angle > 0.0 && self.stall_angle < std::f64::consts::FRAC_PI_2) {
            return Err(MarineError::config("fins.stall_angle", self.stall_angle, "a value in (0, pi/2) rad"));
        }
        Ok(())
    }

    /// Direction column `[sin(tilt); 2 R_fins; x_fins sin(tilt)]` (per N of `N_fins`).
    #[inline]
    pub fn column(&self) -> Vector3<f64> {
        let s = self.tilt.sin();
        Vector3::new(s, 2.0 * self.r_fins, self.x_fins * s)
    }

    /// `tau_fins = column * N_fins` (eq 3.52).
    #[inline]
    pub fn tau(&self, n_fins: f64) -> Vector3<f64> {
        self.column() * n_fins
    }

    /// Lift per unit angle `0.5 rho U |U| A_f dC_L/d alpha`, N/rad.
    #[inline]
    pub fn lift_gain(&self, rho: f64, speed: f64) -> f64 {
        0.5 * rho * speed * speed.abs() * self.area * self.dcl_dalpha
    }

    /// Fin lift (= `N_fins`) at angle `alpha` (rad) and speed `speed` (m/s); an angle beyond the
    /// stall angle is a `Config` error (the linear lift curve does not hold there).
    pub fn lift(&self, rho: f64, speed: f64, alpha: f64) -> Result<f64> {
        if !(alpha.is_finite() && alpha.abs() <= self.stall_angle) {
            return Err(MarineError::config(
                "fins.alpha",
                alpha,
                format!("|alpha| <= stall angle {}", self.stall_angle),
            ));
        }
        Ok(self.lift_gain(rho, speed) * alpha)
    }

    /// Fin angle (rad) that produces `n_fins` (N) at `speed` (inverse lift curve); a force that
    /// needs more than the stall angle, or a zero speed with non-zero force, is a `Config` error.
    pub fn angle_for_force(&self, rho: f64, speed: f64, n_fins: f64) -> Result<f64> {
        let k = self.lift_gain(rho, speed);
        let fmax = k.abs() * self.stall_angle;
        if !(n_fins.is_finite() && n_fins.abs() <= fmax) {
            return Err(MarineError::config(
                "fins.n_fins",
                n_fins,
                format!("|N_fins| <= lift at stall = {fmax} N at U = {speed} m/s"),
            ));
        }
        Ok(if n_fins == 0.0 { 0.0 } else { n_fins / k })
    }
}

/// How the fin machinery limits are expressed (Sec 3.2.8; the two printed forms are mutually
/// inconsistent, §8 #10, so both are available).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FinLimits {
    /// Angle-based: `|alpha| <= max_angle` (28.8 deg, stall) and `|alpha_dot| <= max_rate`
    /// (23 deg/s); the force limits follow through the lift curve at the current speed.
    Angle {
        /// rad
        max_angle: f64,
        /// rad/s
        max_rate: f64,
    },
    /// Force-based, as printed: `|N_fins| <= max_force` (1e7 N), `|N_fins_dot| <= max_force_rate`
    /// (1.5e5 N/s).
    Force {
        /// N
        max_force: f64,
        /// N/s
        max_force_rate: f64,
    },
}

impl FinLimits {
    /// Default angle-rate limit of [`FinLimits::Angle`], 23 deg/s (Sec 3.2.8), rad/s.
    pub const DEFAULT_MAX_RATE: f64 = 23.0 * (std::f64::consts::PI / 180.0);

    /// The limits of kind `limits`, "angle" (None) or "force", from the values of that kind
    /// (None: `stall_angle` and [`Self::DEFAULT_MAX_RATE`] for "angle", the printed
    /// [`FinMachinery::THESIS_FORCE_LIMITS`] for "force"); a value of the other kind is an error.
    pub fn parse(
        limits: Option<&str>,
        max_angle: Option<f64>,
        max_rate: Option<f64>,
        max_force: Option<f64>,
        max_force_rate: Option<f64>,
        stall_angle: f64,
    ) -> Result<Self> {
        match limits.unwrap_or("angle") {
            "angle" => {
                if max_force.is_some() || max_force_rate.is_some() {
                    return Err(MarineError::config("max_force", "given", "None with limits = 'angle'"));
                }
                Ok(Self::Angle {
                    max_angle: max_angle.unwrap_or(stall_angle),
                    max_rate: max_rate.unwrap_or(Self::DEFAULT_MAX_RATE),
                })
            }
            "force" => {
                if max_angle.is_some() || max_rate.is_some() {
                    return Err(MarineError::config("max_angle", "given", "None with limits = 'force'"));
                }
                let Self::Force { max_force: f, max_force_rate: r } = FinMachinery::THESIS_FORCE_LIMITS else {
                    unreachable!("THESIS_FORCE_LIMITS is force-based")
                };
                Ok(Self::Force { max_force: max_force.unwrap_or(f), max_force_rate: max_force_rate.unwrap_or(r) })
            }
            other => Err(MarineError::config("limits", other, "'angle' or 'force'")),
        }
    }

    /// The kind name: "angle" or "force".
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Angle { .. } => "angle",
            Self::Force { .. } => "force",
        }
    }
}

/// Fin servo: first-order lag with angle/rate (or force/force-rate) saturation, acting on the
/// normal force `N_fins` (the model input).
///
/// The state is always the actual fin force `N_fins` (N). With [`FinLimits::Angle`] the command
/// and the state are mapped to angles through the lift curve at the given speed, the angle is
/// advanced by the exact lag step with rate limit (as the rudder servo), and mapped back; so at
/// any speed `|N| <= k(U) max_angle`, `|dN/dt| <= k(U) max_rate` with `k(U) = 0.5 rho U^2 A_f dC_L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinMachinery {
    /// Limits.
    pub limits: FinLimits,
    /// Lag time constant, s (not given; default 0.1 s `[ASSUMED]`); 0 = pure rate-limited servo.
    pub time_constant: f64,
    /// Geometry (lift curve) used by the angle-based limits.
    pub geometry: FinGeometry,
    /// Water density, kg/m^3.
    pub rho: f64,
}

impl Default for FinMachinery {
    /// Angle-based limits 28.8 deg, 23 deg/s, T = 0.1 s, default geometry, rho = 1014.
    fn default() -> Self {
        Self {
            limits: FinLimits::Angle { max_angle: 28.8_f64.to_radians(), max_rate: 23f64.to_radians() },
            time_constant: 0.1,
            geometry: FinGeometry::default(),
            rho: 1014.0,
        }
    }
}

impl FinMachinery {
    /// Printed force-based limits of Sec 3.2.8: 1e7 N, 1.5e5 N/s.
    pub const THESIS_FORCE_LIMITS: FinLimits = FinLimits::Force { max_force: 1.0e7, max_force_rate: 1.5e5 };

    /// Validated constructor. Angle limits must not exceed the stall angle of `geometry`.
    pub fn new(limits: FinLimits, time_constant: f64, geometry: FinGeometry, rho: f64) -> Result<Self> {
        geometry.validate()?;
        check::positive("fin_machinery.rho", rho)?;
        check::non_negative("fin_machinery.time_constant", time_constant)?;
        match limits {
            FinLimits::Angle { max_angle, max_rate } => {
                check::positive("fin_machinery.max_rate", max_rate)?;
                if !(max_angle > 0.0 && max_angle <= geometry.stall_angle) {
                    return Err(MarineError::config(
                        "fin_machinery.max_angle",
                        max_angle,
                        format!("a value in (0, stall_angle = {}] rad", geometry.stall_angle),
                    ));
                }
            }
            FinLimits::Force { max_force, max_force_rate } => {
                check::positive("fin_machinery.max_force", max_force)?;
                check::positive("fin_machinery.max_force_rate", max_force_rate)?;
            }
        }
        Ok(Self { limits, time_constant, geometry, rho })
    }

    /// Force limit and force-rate limit (N, N/s) at inflow speed `speed` (m/s).
    pub fn force_limits(&self, speed: f64) -> (f64, f64) {
        match self.limits {
            FinLimits::Angle { max_angle, max_rate } => {
                let k = self.geometry.lift_gain(self.rho, speed).abs();
                (k * max_angle, k * max_rate)
            }
            FinLimits::Force { max_force, max_force_rate } => (max_force, max_force_rate),
        }
    }

    /// One step of length `h` (s): from actual force `n` towards command `cmd` (N) at `speed`.
    /// Returns the new force (N). If `|n|` already respects the force limit, so does the result,
    /// and the change is at most `force_rate_limit * h`.
    #[inline]
    pub fn step(&self, n: f64, cmd: f64, speed: f64, h: f64) -> f64 {
        let (fmax, fdot) = self.force_limits(speed);
        if fmax == 0.0 {
            return 0.0; // no flow: an angle-based fin produces no force
        }
        lag_rate_step(n, cmd, fmax, fdot, self.time_constant, h)
    }

    /// Response to a command series (one per step of `h`) at constant `speed`, from `n0`;
    /// returns the force after each step.
    pub fn response(&self, n0: f64, cmd: &[f64], speed: f64, h: f64) -> Result<Vec<f64>> {
        check::positive("h", h)?;
        check::finite("speed", speed)?;
        check::all_finite("cmd", cmd)?;
        let (fmax, _) = self.force_limits(speed);
        if !(n0.is_finite() && n0.abs() <= fmax) {
            return Err(MarineError::config("n0", n0, format!("|n0| <= force limit {fmax} N")));
        }
        let mut n = n0;
        Ok(cmd
            .iter()
            .map(|&c| {
                n = self.step(n, c, speed, h);
                n
            })
            .collect())
    }

    /// Fin angle (rad) corresponding to force `n` at `speed` (inverse lift curve).
    pub fn angle(&self, n: f64, speed: f64) -> Result<f64> {
        self.geometry.angle_for_force(self.rho, speed, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fin_limits_parse_defaults_and_kinds() {
        // the default rate is 23 deg/s exactly as `to_radians` computes it
        assert_eq!(FinLimits::DEFAULT_MAX_RATE, 23f64.to_radians());
        let a = FinLimits::parse(None, None, None, None, None, 0.5).unwrap();
        assert_eq!(a, FinLimits::Angle { max_angle: 0.5, max_rate: 23f64.to_radians() });
        assert_eq!(
            FinLimits::parse(Some("force"), None, None, None, None, 0.5).unwrap(),
            FinMachinery::THESIS_FORCE_LIMITS
        );
        assert!(FinLimits::parse(Some("force"), Some(0.1), None, None, None, 0.5).is_err());
        assert!(FinLimits::parse(Some("angle"), None, None, Some(1.0), None, 0.5).is_err());
        assert!(FinLimits::parse(Some("torque"), None, None, None, None, 0.5).is_err());
        assert_eq!(a.kind(), "angle");
    }

    #[test]
    fn stall_force_at_7_m_s() {
        // 0.5 * 1014 * 49 * 1.5 * 0.054 * 28.8 (per-degree slope times degrees)
        let g = FinGeometry::default();
        let f = g.lift(1014.0, 7.0, g.stall_angle).unwrap();
        assert!((f - 0.5 * 1014.0 * 49.0 * 1.5 * 0.054 * 28.8).abs() < 1e-6);
        assert!(g.lift(1014.0, 7.0, 0.6).is_err());
        let a = g.angle_for_force(1014.0, 7.0, 0.5 * f).unwrap();
        assert!((a - 0.5 * g.stall_angle).abs() < 1e-14);
    }

    #[test]
    fn angle_limits_follow_lift_curve() {
        let m = FinMachinery::default();
        let (fmax, fdot) = m.force_limits(7.0);
        let k = 0.5 * 1014.0 * 49.0 * 1.5 * 0.054_f64.to_degrees();
        assert!((fmax - k * 28.8_f64.to_radians()).abs() < 1e-6);
        assert!((fdot - k * 23f64.to_radians()).abs() < 1e-6);
        let out = m.response(0.0, &[1e9; 100], 7.0, 0.1).unwrap();
        assert!(out.iter().all(|&n| n <= fmax * (1.0 + 1e-15)));
        assert!((out[99] - fmax).abs() < 1e-6 * fmax);
    }

    #[test]
    fn force_limits_as_printed() {
        let m = FinMachinery::new(FinMachinery::THESIS_FORCE_LIMITS, 0.0, FinGeometry::default(), 1014.0).unwrap();
        let out = m.response(0.0, &[2e7; 10], 7.0, 1.0).unwrap();
        assert!((out[0] - 1.5e5).abs() < 1e-9);
        assert!((out[9] - 1.5e6).abs() < 1e-6);
    }
}
