//! Wind: relative wind (eq 2.26), wind loads (eq 2.27) with the Isherwood (1972) and
//! Blendermann (1994) coefficient models, and gust spectra (Harris, NORSOK/Frøya) with a
//! seeded sum-of-sinusoids synthesis of a gusting wind speed.
//!
//! # Direction conventions
//!
//! * `beta_w` (this module) is the direction the wind **flows towards**, in the NED frame,
//!   measured clockwise from north (Fossen 2021 Sec 10.1). Scenario files give the direction the
//!   wind **comes from** (`direction_deg`, DESIGN.md §3): use [`flow_direction_from_met`]
//!   (`beta_w = direction_from + pi`).
//! * The angle of attack is `gamma_rw = -atan2(v_rw, u_rw)` (Fossen 2021 eq. 10.11): 0 = wind
//!   from ahead, +pi/2 = wind on the port beam (pushes the ship to starboard, `C_Y > 0`),
//!   -pi/2 = wind on the starboard beam, +-pi = wind from astern.
//!
//! # Loads
//!
//! `tau_wind = 0.5 rho_a V_rw^2 [C_X A_F; C_Y A_L; C_K A_L H_m; C_N A_L L_oa]` with
//! `H_m = A_L / L_oa` the mean height of the lateral area (the roll row is Blendermann's; the
//! thesis, eq 2.27, writes only surge, sway and yaw).

use std::f64::consts::PI;

use nalgebra::{Vector3, Vector4};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{MarineError, Result, check};

/// Wind direction "flows towards" (rad) from the meteorological "comes from" direction (rad).
///
/// `beta_w = direction_from + pi`, wrapped to `[-pi, pi)`.
#[must_use]
pub fn flow_direction_from_met(direction_from: f64) -> f64 {
    crate::math::ssa(direction_from + PI)
}

/// Relative wind seen by the vessel (eq 2.26, body frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeWind {
    /// Surge component of the ship's velocity relative to the air, `u - u_w` (m/s).
    pub u_rw: f64,
    /// Sway component `v - v_w` (m/s).
    pub v_rw: f64,
    /// Relative wind speed `V_rw = sqrt(u_rw^2 + v_rw^2)` (m/s).
    pub speed: f64,
    /// Angle of attack `gamma_rw = -atan2(v_rw, u_rw)` (rad, in `(-pi, pi]`).
    pub gamma: f64,
}

/// Relative wind of eq (2.26): `u_rw = u - V_w cos(beta_w - psi)`, `v_rw = v - V_w sin(beta_w - psi)`.
///
/// `u`, `v` body velocities (m/s), `psi` heading (rad), `v_w` wind speed (m/s, >= 0),
/// `beta_w` direction the wind flows towards (rad, NED). The angle of attack follows Fossen
/// (2021) eq. 10.11 (thesis: "beta_rw = beta_w - psi", §1.9 of the specification).
pub fn relative_wind(u: f64, v: f64, psi: f64, v_w: f64, beta_w: f64) -> Result<RelativeWind> {
    check::finite("wind.u", u)?;
    check::finite("wind.v", v)?;
    check::finite("wind.psi", psi)?;
    check::non_negative("wind.speed", v_w)?;
    check::finite("wind.beta_w", beta_w)?;
    let (s, c) = (beta_w - psi).sin_cos();
    let u_rw = u - v_w * c;
    let v_rw = v - v_w * s;
    Ok(RelativeWind { u_rw, v_rw, speed: u_rw.hypot(v_rw), gamma: -v_rw.atan2(u_rw) })
}

/// Non-dimensional wind coefficients at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindCoefficients {
    /// Surge coefficient `C_X` (on `A_F`).
    pub c_x: f64,
    /// Sway coefficient `C_Y` (on `A_L`).
    pub c_y: f64,
    /// Roll coefficient `C_K` (on `A_L H_m`); zero for Isherwood (no roll regression).
    pub c_k: f64,
    /// Yaw coefficient `C_N` (on `A_L L_oa`).
    pub c_n: f64,
}

/// Maps `gamma` to `(|gamma|, sign)` with `|gamma|` in `[0, pi]` (coefficients are tabulated on
/// `[0, pi]`; `C_X` is even, `C_Y`, `C_K`, `C_N` odd in `gamma`).
fn fold(gamma: f64) -> (f64, f64) {
    let g = crate::math::ssa(gamma);
    // ssa maps +pi to -pi: |g| = pi either way, and the odd coefficients vanish there.
    (g.abs(), if g < 0.0 { -1.0 } else { 1.0 })
}

// ------------------------------------------------------------------------------ Isherwood

/// Isherwood (1972) regression coefficients per 10 deg of relative wind angle (0..180 deg),
/// as tabulated in Fossen (2021) Table 10.x (Isherwood 1972, Table 1). Columns
/// `A0..A6` (`C_X`), `B0..B6` (`C_Y`), `C0..C5` (`C_N`). Transcribed from the published table
/// as reproduced by Fossen; not verified against the 1972 paper itself.
#[allow(clippy::approx_constant)] // 3.14 is a published coefficient, not pi
const ISHERWOOD_A: [[f64; 7]; 19] = [
    [2.152, -5.00, 0.243, -0.164, 0.0, 0.0, 0.0],
    [1.714, -3.33, 0.145, -0.121, 0.0, 0.0, 0.0],
    [1.818, -3.97, 0.211, -0.143, 0.0, 0.0, 0.033],
    [1.965, -4.81, 0.243, -0.154, 0.0, 0.0, 0.041],
    [2.333, -5.99, 0.247, -0.190, 0.0, 0.0, 0.042],
    [1.726, -6.54, 0.189, -0.173, 0.348, 0.0, 0.048],
    [0.913, -4.68, 0.0, -0.104, 0.482, 0.0, 0.052],
    [0.457, -2.88, 0.0, -0.068, 0.346, 0.0, 0.043],
    [0.341, -0.91, 0.0, -0.031, 0.0, 0.0, 0.032],
    [0.355, 0.0, 0.0, 0.0, -0.247, 0.0, 0.018],
    [0.601, 0.0, 0.0, 0.0, -0.372, 0.0, -0.020],
    [0.651, 1.29, 0.0, 0.0, -0.582, 0.0, -0.031],
    [0.564, 2.54, 0.0, 0.0, -0.748, 0.0, -0.024],
    [-0.142, 3.58, 0.0, 0.047, -0.700, 0.0, -0.028],
    [-0.677, 3.64, 0.0, 0.069, -0.529, 0.0, -0.032],
    [-0.723, 3.14, 0.0, 0.064, -0.475, 0.0, -0.032],
    [-2.148, 2.56, 0.0, 0.081, 0.0, 1.27, -0.027],
    [-2.707, 3.97, -0.175, 0.126, 0.0, 1.81, 0.0],
    [-2.529, 3.76, -0.174, 0.128, 0.0, 1.55, 0.0],
];

/// Isherwood `B0..B6` (sway), rows 0, 10, ..., 180 deg.
const ISHERWOOD_B: [[f64; 7]; 19] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.096, 0.22, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.176, 0.71, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.225, 1.38, 0.0, 0.023, 0.0, -0.29, 0.0],
    [0.329, 1.82, 0.0, 0.043, 0.0, -0.59, 0.0],
    [1.164, 1.26, 0.121, 0.0, -0.242, -0.95, 0.0],
    [1.163, 0.96, 0.101, 0.0, -0.177, -0.88, 0.0],
    [0.916, 0.53, 0.069, 0.0, 0.0, -0.65, 0.0],
    [0.844, 0.55, 0.082, 0.0, 0.0, -0.54, 0.0],
    [0.889, 0.0, 0.138, 0.0, 0.0, -0.66, 0.0],
    [0.799, 0.0, 0.155, 0.0, 0.0, -0.55, 0.0],
    [0.797, 0.0, 0.151, 0.0, 0.0, -0.55, 0.0],
    [0.996, 0.0, 0.184, 0.0, -0.212, -0.66, 0.34],
    [1.014, 0.0, 0.191, 0.0, -0.280, -0.69, 0.44],
    [0.784, 0.0, 0.166, 0.0, -0.209, -0.53, 0.38],
    [0.536, 0.0, 0.176, -0.029, -0.163, 0.0, 0.27],
    [0.251, 0.0, 0.106, -0.022, 0.0, 0.0, 0.0],
    [0.125, 0.0, 0.046, -0.012, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];

/// Isherwood `C0..C5` (yaw), rows 0, 10, ..., 180 deg.
const ISHERWOOD_C: [[f64; 6]; 19] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0596, 0.061, 0.0, 0.0, 0.0, -0.074],
    [0.1106, 0.204, 0.0, 0.0, 0.0, -0.170],
    [0.2258, 0.245, 0.0, 0.0, 0.0, -0.380],
    [0.2017, 0.457, 0.0, 0.0067, 0.0, -0.472],
    [0.1759, 0.573, 0.0, 0.0118, 0.0, -0.523],
    [0.1925, 0.480, 0.0, 0.0115, 0.0, -0.546],
    [0.2133, 0.315, 0.0, 0.0081, 0.0, -0.526],
    [0.1827, 0.254, 0.0, 0.0053, 0.0, -0.443],
    [0.2627, 0.0, 0.0, 0.0, 0.0, -0.508],
    [0.2102, 0.0, -0.0195, 0.0, 0.0335, -0.492],
    [0.1567, 0.0, -0.0258, 0.0, 0.0497, -0.457],
    [0.0801, 0.0, -0.0311, 0.0, 0.0740, -0.396],
    [-0.0189, 0.0, -0.0488, 0.0101, 0.1128, -0.420],
    [0.0256, 0.0, -0.0422, 0.0100, 0.0889, -0.463],
    [0.0552, 0.0, -0.0381, 0.0109, 0.0689, -0.476],
    [0.0881, 0.0, -0.0306, 0.0091, 0.0366, -0.415],
    [0.0851, 0.0, -0.0122, 0.0025, 0.0, -0.220],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];

/// Linear interpolation of row `table[.][k]` at `deg` in `[0, 180]`.
fn interp_row<const N: usize>(table: &[[f64; N]; 19], deg: f64) -> [f64; N] {
    let x = (deg / 10.0).clamp(0.0, 18.0);
    let i = (x.floor() as usize).min(17);
    let t = x - i as f64;
    let mut out = [0.0; N];
    for k in 0..N {
        out[k] = table[i][k] + t * (table[i + 1][k] - table[i][k]);
    }
    out
}

/// Isherwood (1972) wind coefficients for merchant ships (regression on 10 deg rows,
/// linear interpolation in between; Fossen 2021 Sec 10.1.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Isherwood {
    l_oa: f64,
    b: f64,
    a_l: f64,
    a_f: f64,
    a_ss: f64,
    s: f64,
    c: f64,
    m: f64,
}

impl Isherwood {
    /// Ship data: length overall `l_oa` (m), beam `b` (m), lateral projected area `a_l` (m^2),
    /// frontal (transverse) projected area `a_f` (m^2), lateral area of the superstructure
    /// `a_ss` (m^2), perimeter `s` of the lateral projection excluding waterline and slender
    /// bodies (m), distance `c` from the bow to the centroid of `a_l` (m), number `m` of
    /// distinct groups of masts or king posts.
    pub fn new(l_oa: f64, b: f64, a_l: f64, a_f: f64, a_ss: f64, s: f64, c: f64, m: f64) -> Result<Self> {
        Ok(Self {
            l_oa: check::positive("isherwood.l_oa", l_oa)?,
            b: check::positive("isherwood.b", b)?,
            a_l: check::positive("isherwood.a_l", a_l)?,
            a_f: check::positive("isherwood.a_f", a_f)?,
            a_ss: check::non_negative("isherwood.a_ss", a_ss)?,
            s: check::non_negative("isherwood.s", s)?,
            c: check::in_range("isherwood.c", c, 0.0, l_oa)?,
            m: check::non_negative("isherwood.m", m)?,
        })
    }

    /// Coefficients at angle of attack `gamma` (rad):
    /// `C_X = -(A0 + A1 2A_L/L^2 + A2 2A_F/B^2 + A3 L/B + A4 S/L + A5 C/L + A6 M)`,
    /// `C_Y = B0 + B1 2A_L/L^2 + B2 2A_F/B^2 + B3 L/B + B4 S/L + B5 C/L + B6 A_SS/A_L`,
    /// `C_N = C0 + C1 2A_L/L^2 + C2 2A_F/B^2 + C3 L/B + C4 S/L + C5 C/L`;
    /// `C_Y`, `C_N` odd, `C_X` even in `gamma`. The sign of `C_X` follows Fossen (2021)
    /// (head wind gives a negative surge force).
    pub fn coefficients(&self, gamma: f64) -> WindCoefficients {
        let (g, sign) = fold(gamma);
        let deg = g.to_degrees();
        let l2 = self.l_oa * self.l_oa;
        let x = [
            1.0,
            2.0 * self.a_l / l2,
            2.0 * self.a_f / (self.b * self.b),
            self.l_oa / self.b,
            self.s / self.l_oa,
            self.c / self.l_oa,
        ];
        let a = interp_row(&ISHERWOOD_A, deg);
        let bb = interp_row(&ISHERWOOD_B, deg);
        let cc = interp_row(&ISHERWOOD_C, deg);
        let dot6 = |k: &[f64]| (0..6).map(|i| k[i] * x[i]).sum::<f64>();
        let c_x = -(dot6(&a) + a[6] * self.m);
        let c_y = dot6(&bb) + bb[6] * self.a_ss / self.a_l;
        let c_n = dot6(&cc);
        WindCoefficients { c_x, c_y: sign * c_y, c_k: 0.0, c_n: sign * c_n }
    }
}

// ---------------------------------------------------------------------------- Blendermann

/// Blendermann (1994) parameters of one ship type (Fossen 2021 Table 10.x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendermannParams {
    /// Transverse drag coefficient `CD_t`.
    pub cd_t: f64,
    /// Longitudinal drag coefficient on the frontal area, head wind, `CD_l_AF(0)`.
    pub cd_l_af_bow: f64,
    /// Longitudinal drag coefficient on the frontal area, wind from astern, `CD_l_AF(pi)`.
    pub cd_l_af_stern: f64,
    /// Cross-force parameter `delta`.
    pub delta: f64,
    /// Rolling-moment factor `kappa`.
    pub kappa: f64,
}

/// Ship types of Blendermann (1994) as listed in Fossen (2021) Table 10.x.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum ShipType {
    CarCarrier,
    CargoVesselLoaded,
    CargoVesselContainerOnDeck,
    ContainerShipLoaded,
    Destroyer,
    DivingSupportVessel,
    DrillingVessel,
    Ferry,
    FishingVessel,
    LngTanker,
    OffshoreSupplyVessel,
    PassengerLiner,
    ResearchVessel,
    SpeedBoat,
    TankerLoaded,
    TankerInBallast,
    Tender,
}

impl ShipType {
    /// All types, in the order of the published table.
    pub const ALL: [ShipType; 17] = [
        Self::CarCarrier,
        Self::CargoVesselLoaded,
        Self::CargoVesselContainerOnDeck,
        Self::ContainerShipLoaded,
        Self::Destroyer,
        Self::DivingSupportVessel,
        Self::DrillingVessel,
        Self::Ferry,
        Self::FishingVessel,
        Self::LngTanker,
        Self::OffshoreSupplyVessel,
        Self::PassengerLiner,
        Self::ResearchVessel,
        Self::SpeedBoat,
        Self::TankerLoaded,
        Self::TankerInBallast,
        Self::Tender,
    ];

    /// Snake-case name (`offshore_supply_vessel`), as used in configuration files.
    pub fn name(self) -> &'static str {
        match self {
            Self::CarCarrier => "car_carrier",
            Self::CargoVesselLoaded => "cargo_vessel_loaded",
            Self::CargoVesselContainerOnDeck => "cargo_vessel_container_on_deck",
            Self::ContainerShipLoaded => "container_ship_loaded",
            Self::Destroyer => "destroyer",
            Self::DivingSupportVessel => "diving_support_vessel",
            Self::DrillingVessel => "drilling_vessel",
            Self::Ferry => "ferry",
            Self::FishingVessel => "fishing_vessel",
            Self::LngTanker => "lng_tanker",
            Self::OffshoreSupplyVessel => "offshore_supply_vessel",
            Self::PassengerLiner => "passenger_liner",
            Self::ResearchVessel => "research_vessel",
            Self::SpeedBoat => "speed_boat",
            Self::TankerLoaded => "tanker_loaded",
            Self::TankerInBallast => "tanker_in_ballast",
            Self::Tender => "tender",
        }
    }

    /// Type from its [`name`](Self::name).
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL.iter().copied().find(|t| t.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|t| t.name()).collect();
            MarineError::config("blendermann.ship_type", name, format!("one of {names:?}"))
        })
    }

    /// Published parameters (`CD_t`, `CD_l_AF(0)`, `CD_l_AF(pi)`, `delta`, `kappa`).
    ///
    /// The drilling vessel's `CD_l_AF` are given as ranges (0.70-1.00, 0.75-1.10) in the table;
    /// the mid-range values are used.
    pub fn params(self) -> BlendermannParams {
        let (cd_t, bow, stern, delta, kappa) = match self {
            Self::CarCarrier => (0.95, 0.55, 0.60, 0.80, 1.2),
            Self::CargoVesselLoaded => (0.85, 0.65, 0.55, 0.40, 1.7),
            Self::CargoVesselContainerOnDeck => (0.85, 0.55, 0.50, 0.40, 1.4),
            Self::ContainerShipLoaded => (0.90, 0.55, 0.55, 0.40, 1.4),
            Self::Destroyer => (0.85, 0.60, 0.65, 0.65, 1.1),
            Self::DivingSupportVessel => (0.90, 0.60, 0.80, 0.55, 1.7),
            Self::DrillingVessel => (1.00, 0.85, 0.925, 0.10, 1.7),
            Self::Ferry => (0.90, 0.45, 0.50, 0.80, 1.1),
            Self::FishingVessel => (0.95, 0.70, 0.70, 0.40, 1.1),
            Self::LngTanker => (0.70, 0.60, 0.65, 0.50, 1.1),
            Self::OffshoreSupplyVessel => (0.90, 0.55, 0.80, 0.55, 1.2),
            Self::PassengerLiner => (0.90, 0.40, 0.40, 0.80, 1.2),
            Self::ResearchVessel => (0.85, 0.55, 0.65, 0.60, 1.4),
            Self::SpeedBoat => (0.90, 0.55, 0.60, 0.60, 1.1),
            Self::TankerLoaded => (0.70, 0.90, 0.55, 0.40, 3.1),
            Self::TankerInBallast => (0.70, 0.75, 0.55, 0.40, 2.2),
            Self::Tender => (0.85, 0.55, 0.55, 0.65, 1.1),
        };
        BlendermannParams { cd_t, cd_l_af_bow: bow, cd_l_af_stern: stern, delta, kappa }
    }
}

/// Blendermann (1994) wind coefficients (Fossen 2021 eqs. 10.15-10.18).
#[derive(Debug, Clone, PartialEq)]
pub struct Blendermann {
    params: BlendermannParams,
    a_f: f64,
    a_l: f64,
    l_oa: f64,
    s_h: f64,
    s_l: f64,
}

impl Blendermann {
    /// Ship data: frontal area `a_f` and lateral area `a_l` (m^2), length overall `l_oa` (m),
    /// height of the centroid of `a_l` above the waterline `s_h` (m), longitudinal position of
    /// the centroid of `a_l` forward of the main section `s_l` (m).
    pub fn new(params: BlendermannParams, a_f: f64, a_l: f64, l_oa: f64, s_h: f64, s_l: f64) -> Result<Self> {
        check::positive("blendermann.cd_t", params.cd_t)?;
        check::positive("blendermann.cd_l_af_bow", params.cd_l_af_bow)?;
        check::positive("blendermann.cd_l_af_stern", params.cd_l_af_stern)?;
        check::in_range("blendermann.delta", params.delta, 0.0, 1.0)?;
        check::non_negative("blendermann.kappa", params.kappa)?;
        let l_oa = check::positive("blendermann.l_oa", l_oa)?;
        Ok(Self {
            params,
            a_f: check::positive("blendermann.a_f", a_f)?,
            a_l: check::positive("blendermann.a_l", a_l)?,
            l_oa,
            s_h: check::non_negative("blendermann.s_h", s_h)?,
            s_l: check::in_range("blendermann.s_l", s_l, -l_oa, l_oa)?,
        })
    }

    /// Coefficients at angle of attack `gamma` (rad):
    /// `C_X = -CD_l_AF(gamma) cos(gamma) / den`, `C_Y = CD_t sin(gamma) / den`,
    /// `den = 1 - 0.5 delta (1 - CD_l/CD_t) sin^2(2 gamma)`, `CD_l = CD_l_AF A_F / A_L`,
    /// `C_K = kappa (s_H / H_m) C_Y`, `C_N = (s_L/L_oa - 0.18 (|gamma| - pi/2)) C_Y`.
    /// `CD_l_AF` is the bow value for `|gamma| <= pi/2`, the stern value otherwise. The yaw
    /// formula is printed for `gamma` in `[0, pi]`; `|gamma|` makes `C_N` odd (our choice).
    pub fn coefficients(&self, gamma: f64) -> WindCoefficients {
        let p = &self.params;
        let (g, sign) = fold(gamma);
        let cd_l_af = if g <= PI / 2.0 { p.cd_l_af_bow } else { p.cd_l_af_stern };
        let cd_l = cd_l_af * self.a_f / self.a_l;
        let s2 = (2.0 * g).sin();
        let den = 1.0 - 0.5 * p.delta * (1.0 - cd_l / p.cd_t) * s2 * s2;
        let c_x = -cd_l_af * g.cos() / den;
        let c_y = p.cd_t * g.sin() / den;
        let h_m = self.a_l / self.l_oa;
        let c_k = p.kappa * (self.s_h / h_m) * c_y;
        let c_n = (self.s_l / self.l_oa - 0.18 * (g - PI / 2.0)) * c_y;
        WindCoefficients { c_x, c_y: sign * c_y, c_k: sign * c_k, c_n: sign * c_n }
    }
}

/// Wind coefficient model with the ship's reference areas.
#[derive(Debug, Clone, PartialEq)]
pub enum WindModel {
    /// Isherwood (1972).
    Isherwood(Isherwood),
    /// Blendermann (1994).
    Blendermann(Blendermann),
}

impl WindModel {
    /// The model named `kind` from its parameters `p` in declaration order: "isherwood" with the
    /// 8 of [`Isherwood::new`] or "blendermann" with the 5 of [`BlendermannParams`] then the 5
    /// of [`Blendermann::new`].
    pub fn from_params(kind: &str, p: &[f64]) -> Result<Self> {
        match (kind, p.len()) {
            ("isherwood", 8) => Ok(Self::Isherwood(Isherwood::new(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7])?)),
            ("blendermann", 10) => {
                let bp =
                    BlendermannParams { cd_t: p[0], cd_l_af_bow: p[1], cd_l_af_stern: p[2], delta: p[3], kappa: p[4] };
                Ok(Self::Blendermann(Blendermann::new(bp, p[5], p[6], p[7], p[8], p[9])?))
            }
            (k, n) => Err(MarineError::config(
                "loads.wind_model",
                format!("{k} with {n} parameters"),
                "'isherwood' with 8 or 'blendermann' with 10 parameters",
            )),
        }
    }

    /// Coefficients at angle of attack `gamma` (rad).
    pub fn coefficients(&self, gamma: f64) -> WindCoefficients {
        match self {
            Self::Isherwood(m) => m.coefficients(gamma),
            Self::Blendermann(m) => m.coefficients(gamma),
        }
    }

    /// `(A_F, A_L, L_oa)` in m^2, m^2, m.
    fn areas(&self) -> (f64, f64, f64) {
        match self {
            Self::Isherwood(m) => (m.a_f, m.a_l, m.l_oa),
            Self::Blendermann(m) => (m.a_f, m.a_l, m.l_oa),
        }
    }

    /// Wind loads of eq (2.27) in the body frame, `[X, Y, K, N]` (N, N, N m, N m):
    /// `0.5 rho_a V_rw^2 [C_X A_F; C_Y A_L; C_K A_L H_m; C_N A_L L_oa]`, `H_m = A_L / L_oa`.
    ///
    /// `rho_a` air density (kg/m^3), `speed` relative wind speed `V_rw` (m/s), `gamma`
    /// angle of attack (rad).
    pub fn loads(&self, rho_a: f64, speed: f64, gamma: f64) -> Result<Vector4<f64>> {
        check::positive("wind.rho_a", rho_a)?;
        check::non_negative("wind.relative_speed", speed)?;
        check::finite("wind.gamma", gamma)?;
        Ok(self.loads_unchecked(rho_a, speed, gamma))
    }

    /// [`loads`](Self::loads) without argument checks (for inner loops with validated inputs).
    #[inline]
    pub fn loads_unchecked(&self, rho_a: f64, speed: f64, gamma: f64) -> Vector4<f64> {
        let c = self.coefficients(gamma);
        let (a_f, a_l, l_oa) = self.areas();
        let q = 0.5 * rho_a * speed * speed;
        let h_m = a_l / l_oa;
        Vector4::new(q * c.c_x * a_f, q * c.c_y * a_l, q * c.c_k * a_l * h_m, q * c.c_n * a_l * l_oa)
    }

    /// Loads on a ship with body velocities `u`, `v` (m/s) and heading `psi` (rad) in a wind of
    /// speed `v_w` (m/s) flowing towards `beta_w` (rad): eqs (2.26)-(2.27).
    pub fn loads_on_ship(&self, rho_a: f64, u: f64, v: f64, psi: f64, v_w: f64, beta_w: f64) -> Result<Vector4<f64>> {
        let rw = relative_wind(u, v, psi, v_w, beta_w)?;
        self.loads(rho_a, rw.speed, rw.gamma)
    }
}

// ------------------------------------------------------------------------------ gusts

/// Wind gust (longitudinal turbulence) spectra, one-sided, in frequency `f` (Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GustSpectrum {
    /// Harris (1971): `S(f) = 4 kappa L U10 / (2 + (L f / U10)^2)^(5/6)` ((m/s)^2/Hz), with
    /// `U10` the mean speed at 10 m (m/s), `kappa` the surface drag coefficient (typ. 0.0026)
    /// and `L` the length scale (typ. 1800 m) (DNV-RP-C205 Sec 2.3.6; Fossen 2021 Sec 10.1.3).
    Harris {
        /// Mean speed 10 m above the sea (m/s).
        u10: f64,
        /// Surface drag coefficient.
        kappa: f64,
        /// Length scale (m).
        length: f64,
    },
    /// NORSOK N-003 / Frøya: `S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + x^n)^(5/(3n))`,
    /// `x = 172 f (z/10)^(2/3) (U0/10)^(-0.75)`, `n = 0.468` ((m/s)^2/Hz), `U0` the 1-hour
    /// mean speed at 10 m (m/s), `z` the height above the sea (m) (DNV-RP-C205 Sec 2.3.6).
    Norsok {
        /// One-hour mean speed 10 m above the sea (m/s).
        u10: f64,
        /// Height above the sea (m).
        z: f64,
    },
}

impl GustSpectrum {
    /// By name, validated: "harris" (`kappa`, `length` m) or "norsok" (height `z` m), at the mean
    /// speed `u10` (m/s).
    pub fn parse(name: &str, u10: f64, kappa: f64, length: f64, z: f64) -> Result<Self> {
        let choices = [("harris", Self::Harris { u10, kappa, length }), ("norsok", Self::Norsok { u10, z })];
        let s = check::one_of("gust.spectrum", name, &choices)?;
        s.validate()?;
        Ok(s)
    }
}

impl GustSpectrum {
    /// Validates the parameters.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Self::Harris { u10, kappa, length } => {
                check::positive("gust.u10", u10)?;
                check::positive("gust.kappa", kappa)?;
                check::positive("gust.length", length)?;
            }
            Self::Norsok { u10, z } => {
                check::positive("gust.u10", u10)?;
                check::positive("gust.z", z)?;
            }
        }
        Ok(())
    }

    /// One-sided spectral density at frequency `f` (Hz), (m/s)^2/Hz.
    pub fn s_f(&self, f: f64) -> f64 {
        let f = f.abs();
        match *self {
            Self::Harris { u10, kappa, length } => {
                let x = length * f / u10;
                4.0 * kappa * length * u10 / (2.0 + x * x).powf(5.0 / 6.0)
            }
            Self::Norsok { u10, z } => {
                const N: f64 = 0.468;
                let x = 172.0 * f * (z / 10.0).powf(2.0 / 3.0) * (u10 / 10.0).powf(-0.75);
                320.0 * (u10 / 10.0).powi(2) * (z / 10.0).powf(0.45) / (1.0 + x.powf(N)).powf(5.0 / (3.0 * N))
            }
        }
    }

    /// One-sided spectral density at angular frequency `omega` (rad/s),
    /// `S(omega) = S(f = omega / 2 pi) / (2 pi)`, (m/s)^2 s/rad.
    pub fn s_omega(&self, omega: f64) -> f64 {
        self.s_f(omega / (2.0 * PI)) / (2.0 * PI)
    }

    /// Mean wind speed of the spectrum (m/s).
    pub fn mean_speed(&self) -> f64 {
        match *self {
            Self::Harris { u10, .. } | Self::Norsok { u10, .. } => u10,
        }
    }
}

/// Gusting wind speed `V_w(t) = U_mean + sum_i a_i cos(omega_i t + eps_i)`, synthesised from a
/// [`GustSpectrum`] by sums of sinusoids: `n` frequencies, one drawn uniformly in each of `n`
/// equal bins of `[omega_min, omega_max]` (random frequencies avoid the `2 pi / d_omega`
/// repetition period), `a_i = sqrt(2 S(omega_i) d_omega)`, `eps_i` uniform on `[0, 2 pi)`.
/// The time-averaged variance is `sum_i a_i^2 / 2 ~= int S(omega) d_omega` over the band.
#[derive(Debug, Clone, PartialEq)]
pub struct GustingWind {
    mean: f64,
    omega: Vec<f64>,
    amp: Vec<f64>,
    eps: Vec<f64>,
}

impl GustingWind {
    /// Synthesis with `n >= 1` components on `[omega_min, omega_max]` (rad/s), seeded.
    pub fn new(spectrum: &GustSpectrum, omega_min: f64, omega_max: f64, n: usize, seed: u64) -> Result<Self> {
        use rand::RngExt;
        spectrum.validate()?;
        crate::caps::count("gust.n", n, crate::caps::MAX_COMPONENTS)?;
        check::non_negative("gust.omega_min", omega_min)?;
        check::finite("gust.omega_max", omega_max)?;
        if omega_max <= omega_min {
            return Err(MarineError::config("gust.omega_max", omega_max, format!("> omega_min = {omega_min}")));
        }
        if n == 0 {
            return Err(MarineError::config("gust.n", n, "at least 1 component"));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(0x6057);
        let dw = (omega_max - omega_min) / n as f64;
        let mut omega = Vec::with_capacity(n);
        let mut amp = Vec::with_capacity(n);
        let mut eps = Vec::with_capacity(n);
        for i in 0..n {
            let u: f64 = rng.random();
            let w = omega_min + (i as f64 + u) * dw;
            omega.push(w);
            amp.push((2.0 * spectrum.s_omega(w) * dw).sqrt());
            eps.push(2.0 * PI * rng.random::<f64>());
        }
        Ok(Self { mean: spectrum.mean_speed(), omega, amp, eps })
    }

    /// Wind speed at time `t` (s), m/s.
    pub fn speed(&self, t: f64) -> f64 {
        self.mean + self.gust(t)
    }

    /// Gust component (speed minus mean) at time `t` (s), m/s.
    pub fn gust(&self, t: f64) -> f64 {
        self.omega.iter().zip(&self.amp).zip(&self.eps).map(|((w, a), e)| a * (w * t + e).cos()).sum()
    }

    /// Variance of the synthesised gust, `sum_i a_i^2 / 2` ((m/s)^2).
    pub fn variance(&self) -> f64 {
        self.amp.iter().map(|a| 0.5 * a * a).sum()
    }

    /// Frequencies (rad/s), amplitudes (m/s) and phases (rad) of the components.
    pub fn components(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.omega, &self.amp, &self.eps)
    }
}

/// Force coefficients `[C_X, C_Y, C_N]` of the constant-coefficient mean wind bias
/// ([`mean_wind_bias`]; the DP case studies' choice: Table 5.2 gives only the wind speed).
pub const MEAN_BIAS_COEFFICIENTS: [f64; 3] = [0.7, 0.8, 0.05];

/// Mean wind load as a constant NED bias (N, N, N m) of the DP case studies: wind speed `v_w`
/// (m/s) blowing towards `beta` (rad), air density `rho_a` (kg/m^3), frontal and lateral areas
/// `a_f`, `a_l` (m^2), length `l` (m):
/// `b = 1/2 rho_a V_w^2 [A_F C_X cos(beta); A_L C_Y sin(beta); A_L L C_N sin(2 beta)]` with the
/// constant [`MEAN_BIAS_COEFFICIENTS`] (a simplification of eq 2.27 that ignores the heading).
#[must_use]
pub fn mean_wind_bias(rho_a: f64, v_w: f64, beta: f64, a_f: f64, a_l: f64, l: f64) -> Vector3<f64> {
    let [c_x, c_y, c_n] = MEAN_BIAS_COEFFICIENTS;
    let q = 0.5 * rho_a * v_w * v_w;
    Vector3::new(q * a_f * c_x * beta.cos(), q * a_l * c_y * beta.sin(), q * a_l * l * c_n * (2.0 * beta).sin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn blend() -> Blendermann {
        Blendermann::new(ShipType::OffshoreSupplyVessel.params(), 160.7, 553.5, 76.2, 7.0, 3.0).unwrap()
    }

    #[test]
    fn relative_wind_head_and_beam() {
        // ship at 5 m/s heading north, no wind: head relative wind, gamma = 0
        let rw = relative_wind(5.0, 0.0, 0.0, 0.0, 0.0).unwrap();
        assert_relative_eq!(rw.speed, 5.0);
        assert_relative_eq!(rw.gamma, 0.0);
        // ship at rest heading north, wind from the east (flows west, beta = -pi/2):
        // wind on the starboard beam, gamma = -pi/2
        let rw = relative_wind(0.0, 0.0, 0.0, 10.0, flow_direction_from_met(PI / 2.0)).unwrap();
        assert_relative_eq!(rw.gamma, -PI / 2.0, epsilon = 1e-12);
        assert_relative_eq!(rw.speed, 10.0, epsilon = 1e-12);
    }

    #[test]
    fn blendermann_published_limits() {
        let b = blend();
        let p = ShipType::OffshoreSupplyVessel.params();
        assert_relative_eq!(b.coefficients(0.0).c_x, -p.cd_l_af_bow, epsilon = 1e-15);
        assert_relative_eq!(b.coefficients(PI).c_x, p.cd_l_af_stern, epsilon = 1e-15);
        assert_relative_eq!(b.coefficients(PI / 2.0).c_y, p.cd_t, epsilon = 1e-15);
        // beam wind on the starboard side pushes to port
        assert!(b.coefficients(-PI / 2.0).c_y < 0.0);
    }

    #[test]
    fn coefficients_symmetry() {
        let i = Isherwood::new(76.2, 18.8, 553.5, 160.7, 100.0, 200.0, 38.0, 1.0).unwrap();
        let models = [WindModel::Isherwood(i), WindModel::Blendermann(blend())];
        for m in &models {
            for k in 0..=36 {
                let g = f64::from(k) * 5.0_f64.to_radians();
                let (p, n) = (m.coefficients(g), m.coefficients(-g));
                assert_relative_eq!(p.c_x, n.c_x, epsilon = 1e-14);
                assert_relative_eq!(p.c_y, -n.c_y, epsilon = 1e-14);
                assert_relative_eq!(p.c_n, -n.c_n, epsilon = 1e-14);
                assert_relative_eq!(p.c_k, -n.c_k, epsilon = 1e-14);
            }
        }
    }

    #[test]
    fn loads_scale_with_speed_squared_and_vanish_at_zero() {
        let m = WindModel::Blendermann(blend());
        assert_eq!(m.loads(1.225, 0.0, 0.4).unwrap(), Vector4::zeros());
        let a = m.loads(1.225, 5.0, 0.4).unwrap();
        let b = m.loads(1.225, 10.0, 0.4).unwrap();
        assert_relative_eq!(b, a * 4.0, epsilon = 1e-9);
    }

    #[test]
    fn gust_variance_is_sum_of_squares() {
        let s = GustSpectrum::Harris { u10: 10.0, kappa: 0.0026, length: 1800.0 };
        let g = GustingWind::new(&s, 1e-3, 2.0, 400, 7).unwrap();
        let g2 = GustingWind::new(&s, 1e-3, 2.0, 400, 7).unwrap();
        assert_eq!(g, g2);
        let (_, amp, _) = g.components();
        let v: f64 = amp.iter().map(|a| a * a / 2.0).sum();
        assert_relative_eq!(g.variance(), v, epsilon = 1e-15);
        assert!(GustingWind::new(&s, 1.0, 0.5, 10, 1).is_err());
    }
}
