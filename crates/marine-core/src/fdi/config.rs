//! Six-thruster configuration of the supply vessel (thesis Sec 4.2.3, Table 4.1, eqs 4.5-4.7).
//!
//! Thrusters (Table 4.1): 1 port main propeller, 2 starboard main propeller (angle 0), 3 bow
//! tunnel, 4 aft tunnel (90 deg), 5 bow azimuth, 6 aft azimuth (fixed angles alpha5, alpha6).
//! Column i of the thruster configuration matrix `T_bar` (eq 4.6) is the generalised force
//! `[X, Y, N]` (N, N, N m) of a unit thrust u_i = 1 N of thruster i at body position
//! `(x_i, y_i)` (x forward, y starboard, m, origin amidships on the centre line) pointing at
//! angle `alpha_i` (rad, from the x axis towards starboard):
//!
//! ```text
//! T_bar[:, i] = [cos alpha_i, sin alpha_i, x_i sin alpha_i - y_i cos alpha_i]   (N = x F_y - y F_x)
//! ```
//!
//! The thesis gives neither arms nor azimuth angles (§8 #19-20); the layout is the documented
//! choice of the vessel catalogue, [`crate::vessel::catalogue`] ([`SUPPLY_X`], [`SUPPLY_Y`],
//! [`SUPPLY_ALPHA_DEG`], [`SUPPLY_U_MIN`], [`SUPPLY_U_MAX`], re-exported here), which the
//! simulated thruster bank [`crate::actuator::ThrusterBank::supply_table_4_1`] reads too, so the
//! FDI model and the plant use the same arms and limits.
//! Thrust u_i is in newtons (the thesis' "torque (input)" is taken as the thrust demand, K = I).

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::actuator::{ThrusterBank, ThrusterSpec, config_column};
use crate::error::{MarineError, Result, check};
pub use crate::vessel::catalogue::{
    SUPPLY_ALPHA_DEG, SUPPLY_N_THRUSTERS, SUPPLY_NAMES, SUPPLY_TIME_CONSTANT, SUPPLY_U_MAX, SUPPLY_U_MIN, SUPPLY_X,
    SUPPLY_Y,
};

/// Number of thrusters of the supply-vessel configuration.
pub const N_THR: usize = SUPPLY_N_THRUSTERS;
/// Thruster configuration matrix `T_bar` (3 x 6) of eq (4.6): `tau = T_bar u`.
pub type TBar = SMatrix<f64, 3, N_THR>;
/// Thrust vector u (6), N.
pub type Thrust = SMatrix<f64, N_THR, 1>;
/// The symmetric pairs of eq (4.7), zero-based: (1, 2), (3, 4), (5, 6) (the supply vessel's,
/// [`crate::vessel::catalogue::SUPPLY_PAIRS`]).
pub const PAIRS: [[usize; 2]; 3] = crate::vessel::catalogue::SUPPLY_PAIRS;

/// A six-thruster configuration: `T_bar` (eq 4.6) and thrust limits, with the pairs of eq (4.7).
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterConfig {
    /// Thruster configuration matrix (3 x 6): rows X (N), Y (N), N (N m) per newton of thrust.
    pub t_bar: TBar,
    /// Lower thrust limits (N).
    pub u_min: [f64; N_THR],
    /// Upper thrust limits (N).
    pub u_max: [f64; N_THR],
}

impl ThrusterConfig {
    /// The FDI projection of six thruster descriptions (the plant's [`ThrusterSpec`]s): column
    /// i of `T_bar` is `config_column(alpha0_i, l_x,i, l_y,i) = [cos a_i, sin a_i, x_i sin a_i -
    /// y_i cos a_i]` (eq 4.6, N = x F_y - y F_x) and the limits are `[f_min_i, f_max_i]`. The
    /// directions must be fixed (eq 4.6 is a constant matrix): an azimuth free to turn is refused.
    pub fn of(specs: &[ThrusterSpec]) -> Result<Self> {
        check::len("thrusters", specs.len(), N_THR)?;
        for (i, s) in specs.iter().enumerate() {
            s.validate(&format!("thrusters[{i}]"))?;
            if s.free_direction() {
                return Err(MarineError::config(
                    format!("thrusters[{i}].alpha_max"),
                    s.alpha_max,
                    format!("alpha_min = {} (a fixed direction: T_bar of eq 4.6 is constant)", s.alpha_min),
                ));
            }
        }
        let mut t_bar = TBar::zeros();
        for (i, s) in specs.iter().enumerate() {
            t_bar.set_column(i, &config_column(s.alpha0, s.l_x, s.l_y));
        }
        Self::new(t_bar, &std::array::from_fn(|i| specs[i].f_min), &std::array::from_fn(|i| specs[i].f_max))
    }

    /// Wraps a given `T_bar` (3 x 6) and limits; checks finiteness, `u_min < u_max`, and that the
    /// pair-constrained matrix `T_bar P` of eq (4.7) is invertible (else nominal allocation c0 fails).
    pub fn new(t_bar: TBar, u_min: &[f64; N_THR], u_max: &[f64; N_THR]) -> Result<Self> {
        check::all_finite("thrusters.t_bar", t_bar.as_slice())?;
        check::all_finite("thrusters.u_min", u_min)?;
        check::all_finite("thrusters.u_max", u_max)?;
        for i in 0..N_THR {
            if u_min[i] >= u_max[i] {
                return Err(MarineError::config(
                    format!("thrusters.u_max[{i}]"),
                    u_max[i],
                    format!("a value > u_min[{i}] = {}", u_min[i]),
                ));
            }
        }
        let cfg = Self { t_bar, u_min: *u_min, u_max: *u_max };
        let tp = cfg.t_pair();
        let det = tp.determinant();
        let scale = tp.column(0).norm() * tp.column(1).norm() * tp.column(2).norm();
        if det.is_nan() || det.abs() <= 1e-9 * scale {
            return Err(MarineError::config(
                "thrusters.t_bar",
                format!("det(T_bar P) = {det:e}"),
                "an invertible pair-constrained matrix T_bar P (eq 4.7)",
            ));
        }
        Ok(cfg)
    }

    /// Pair map P (6 x 3) of eq (4.7): `u = P v` gives `u1 = u2 = v1, u3 = u4 = v2, u5 = u6 = v3`.
    pub fn pair_matrix() -> SMatrix<f64, N_THR, 3> {
        SMatrix::<f64, N_THR, 3>::from_fn(|i, p| if PAIRS[p].contains(&i) { 1.0 } else { 0.0 })
    }

    /// Pair-constrained configuration `T_bar P` (3 x 3): `tau = T_bar P v` under eq (4.7).
    pub fn t_pair(&self) -> Matrix3<f64> {
        self.t_bar * Self::pair_matrix()
    }

    /// Column i of `T_bar` (the force direction of thruster i), zero-based.
    pub fn column(&self, i: usize) -> Vector3<f64> {
        self.t_bar.column(i).into_owned()
    }

    /// Zero pattern of `T_bar`: entry (r, i) is true when `|T_bar[r, i]| > rel_tol * max_r |T_bar[r, i]|`.
    ///
    /// With the parity residual `r = T_bar f / (s + a)` this is the dependency matrix of Table 4.3.
    pub fn dependency_pattern(&self, rel_tol: f64) -> [[bool; N_THR]; 3] {
        let mut out = [[false; N_THR]; 3];
        for i in 0..N_THR {
            let cmax = self.t_bar.column(i).amax();
            for r in 0..3 {
                out[r][i] = self.t_bar[(r, i)].abs() > rel_tol * cmax;
            }
        }
        out
    }
}

/// The supply-vessel six-thruster configuration of Table 4.1 with the chosen geometry
/// ([`SUPPLY_X`], [`SUPPLY_Y`], [`SUPPLY_ALPHA_DEG`]) and limits ([`SUPPLY_U_MIN`], [`SUPPLY_U_MAX`]).
///
/// Resulting `T_bar` (eq 4.6), rows X, Y, N:
/// `[1, 1, 0, 0, c, c; 0, 0, 1, 1, s, -s; 5, -5, 32, -30, 24 s, 26 s]`, `c = s = 1/sqrt(2)`.
pub fn supply_six_thrusters() -> ThrusterConfig {
    ThrusterBank::supply()
        .and_then(|bank| ThrusterConfig::of(bank.specs()))
        .expect("the built-in supply configuration is valid")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::isolation::TABLE_4_3;

    #[test]
    fn zero_pattern_reproduces_table_4_3() {
        assert_eq!(supply_six_thrusters().dependency_pattern(1e-12), TABLE_4_3);
    }

    #[test]
    fn columns_follow_the_moment_rule() {
        let c = supply_six_thrusters();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        // port main at y = -5 m pushing forward turns the bow to starboard: N = -y F_x = +5
        assert!((c.t_bar[(2, 0)] - 5.0).abs() < 1e-12);
        assert!((c.t_bar[(2, 1)] + 5.0).abs() < 1e-12);
        assert!((c.t_bar[(2, 2)] - 32.0).abs() < 1e-12);
        assert!((c.t_bar[(2, 3)] + 30.0).abs() < 1e-12);
        assert!((c.t_bar[(2, 4)] - 24.0 * s).abs() < 1e-12);
        assert!((c.t_bar[(2, 5)] - 26.0 * s).abs() < 1e-12);
        assert!((c.t_bar[(1, 5)] + s).abs() < 1e-15);
    }

    #[test]
    fn pair_matrix_enforces_eq_4_7() {
        let c = supply_six_thrusters();
        let v = Vector3::new(1.0, 2.0, 3.0);
        let u = ThrusterConfig::pair_matrix() * v;
        assert_eq!(u.as_slice(), &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        assert!((c.t_bar * u - c.t_pair() * v).norm() < 1e-12);
    }

    #[test]
    fn bad_limits_and_singular_pairs_are_rejected() {
        let mut lo = SUPPLY_U_MIN;
        lo[3] = 1e6;
        let e = ThrusterConfig::new(supply_six_thrusters().t_bar, &lo, &SUPPLY_U_MAX).unwrap_err();
        assert!(e.to_string().contains("u_max[3]"), "{e}");
        // the projection wants six thrusters of fixed direction
        let bank = ThrusterBank::supply_table_4_1(0.7, -0.7).unwrap();
        let e = ThrusterConfig::of(&bank.specs()[..5]).unwrap_err();
        assert!(e.to_string().starts_with("thrusters:"), "{e}");
        let mut specs = bank.specs().to_vec();
        specs[4] = ThrusterSpec::azimuth("az", 24.0, 0.0, -2e5, 2e5, 4.0, 0.1);
        let e = ThrusterConfig::of(&specs).unwrap_err();
        assert!(e.to_string().starts_with("thrusters[4].alpha_max"), "{e}");
        let e = ThrusterConfig::new(TBar::zeros(), &SUPPLY_U_MIN, &SUPPLY_U_MAX).unwrap_err();
        assert!(e.to_string().contains("T_bar P"), "{e}");
    }
}
