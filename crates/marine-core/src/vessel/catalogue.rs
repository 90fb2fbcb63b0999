//! The built-in DP vessels' thrusters and wind areas, one home per vessel (the hulls are
//! [`Vessel3::supply`](super::Vessel3::supply), [`Vessel3::osv`](super::Vessel3::osv) and
//! [`Vessel3::cybership3`](super::Vessel3::cybership3); the naval vessel of Ch. 3 is in
//! [`crate::naval`]).
//!
//! * **Supply vessel** (thesis Sec 4.2.3, Table 4.1; 76.2 m hull of MSS `supply.m`): 1 port and
//!   2 starboard main propeller (angle 0), 3 bow and 4 aft tunnel (90 deg), 5 bow and 6 aft
//!   azimuth at fixed angles. The thesis gives neither arms nor azimuth angles nor limits (§8
//!   #19-20): [`SUPPLY_X`], [`SUPPLY_Y`], [`SUPPLY_ALPHA_DEG`], [`SUPPLY_U_MIN`],
//!   [`SUPPLY_U_MAX`] and [`SUPPLY_TIME_CONSTANT`] are a documented choice, with the pairs of
//!   eq (4.7) ([`SUPPLY_PAIRS`]). The simulated bank ([`ThrusterBank::supply_table_4_1`]) is
//!   built from them; the FDI model of Ch. 4 is its projection (`fdi::ThrusterConfig::of`).
//! * **CyberShip 3** (thesis Ch. 5, `dp_cybership3.toml`): three azimuths at
//!   ([`CS3_THRUSTER_X`], [`CS3_THRUSTER_Y`]) with [`CS3_F_MAX`].
//! * **OSV** (MSS `osv.m`): two bow tunnels and two stern azimuths ([`ThrusterBank::osv`]).
//!
//! Wind areas `[A_F, A_L]` (m^2) of the mean wind bias of the DP studies
//! ([`crate::wind::mean_wind_bias`]): [`SUPPLY_WIND_AREAS`], [`OSV_WIND_AREAS`],
//! [`CS3_WIND_AREAS`] (with the CS3 wind length [`CS3_WIND_LENGTH`]).

use crate::actuator::{ThrusterBank, ThrusterKind, ThrusterSpec};
use crate::error::{Result, check};

/// Number of thrusters of the supply vessel (Table 4.1).
pub const SUPPLY_N_THRUSTERS: usize = 6;
/// Chosen x positions (m, forward of amidships) of thrusters 1..6 on the 76.2 m hull.
pub const SUPPLY_X: [f64; SUPPLY_N_THRUSTERS] = [-33.0, -33.0, 32.0, -30.0, 24.0, -26.0];
/// Chosen y positions (m, starboard positive): main propellers at -/+5 m, the rest on the centre line.
pub const SUPPLY_Y: [f64; SUPPLY_N_THRUSTERS] = [-5.0, 5.0, 0.0, 0.0, 0.0, 0.0];
/// Thruster angles (deg): Table 4.1 (0, 0, 90, 90) and the chosen fixed azimuth angles
/// alpha5 = +45 deg, alpha6 = -45 deg.
pub const SUPPLY_ALPHA_DEG: [f64; SUPPLY_N_THRUSTERS] = [0.0, 0.0, 90.0, 90.0, 45.0, -45.0];
/// Chosen lower thrust limits (N): main -250 kN (astern), tunnels -150 kN, azimuths -200 kN.
pub const SUPPLY_U_MIN: [f64; SUPPLY_N_THRUSTERS] = [-250e3, -250e3, -150e3, -150e3, -200e3, -200e3];
/// Chosen upper thrust limits (N): main 400 kN, tunnels 150 kN, azimuths 200 kN.
pub const SUPPLY_U_MAX: [f64; SUPPLY_N_THRUSTERS] = [400e3, 400e3, 150e3, 150e3, 200e3, 200e3];
/// Chosen first-order thrust time constants (s) of the simulated thrusters
/// ([`ThrusterBank::supply_table_4_1`]): main 5 s, tunnels 3 s, azimuths 4 s.
pub const SUPPLY_TIME_CONSTANT: [f64; SUPPLY_N_THRUSTERS] = [5.0, 5.0, 3.0, 3.0, 4.0, 4.0];
/// The symmetric thruster pairs of eq (4.7), zero-based: (1, 2) mains, (3, 4) tunnels, (5, 6)
/// azimuths; the FDI model and the fixed-direction allocator tie each pair to one thrust.
pub const SUPPLY_PAIRS: [[usize; 2]; 3] = [[0, 1], [2, 3], [4, 5]];
/// Thruster names (channel names of the simulated bank), Table 4.1 order.
pub const SUPPLY_NAMES: [&str; SUPPLY_N_THRUSTERS] =
    ["port_main", "starboard_main", "bow_tunnel", "aft_tunnel", "bow_azimuth", "aft_azimuth"];
/// Frontal and lateral wind areas `[A_F, A_L]` of the supply vessel, m^2.
pub const SUPPLY_WIND_AREAS: [f64; 2] = [300.0, 900.0];

/// CyberShip 3 thruster x positions (m): two aft azimuths and the fore azimuth. Ch. 5 prints
/// `Lx1 = Lx2 = 0.789 m`, `Lx3 = 0.636 m` without signs; the aft pair is ASSUMED at -0.789 m.
pub const CS3_THRUSTER_X: [f64; 3] = [-0.789, -0.789, 0.636];
/// CyberShip 3 thruster y positions (m, starboard positive).
pub const CS3_THRUSTER_Y: [f64; 3] = [-0.11, 0.11, 0.0];
/// CyberShip 3 maximum thrusts (N), Ch. 5.
pub const CS3_F_MAX: [f64; 3] = [21.9, 21.9, 10.0];
/// Whether the thesis' CyberShip 3 thrusters are reversible: yes (signed `f = B^T t` of eq (4.71) with
/// the `arctan` angle of eq (4.69); Fig 5.4(c)-(d) shows thrusts of both signs).
pub const CS3_REVERSIBLE_THESIS: bool = true;
/// Frontal and lateral wind areas `[A_F, A_L]` of CyberShip 3 (model scale), m^2.
pub const CS3_WIND_AREAS: [f64; 2] = [0.15, 0.6];
/// Length of the CyberShip 3 wind yaw moment, m.
pub const CS3_WIND_LENGTH: f64 = 2.275;

/// Frontal and lateral wind areas `[A_F, A_L]` of the OSV, m^2.
pub const OSV_WIND_AREAS: [f64; 2] = [400.0, 1200.0];

/// Above-water geometry of the supply vessel for the Blendermann wind model of the engine
/// (`[A_F m^2, A_L m^2, L_oa m, s_H m, s_L m]`; assumed, kind `dp`).
pub const SUPPLY_WIND_HULL: [f64; 5] = [300.0, 900.0, 76.2, 7.0, 5.0];
/// Above-water geometry of the OSV for the Blendermann wind model (assumed). Its areas are not the
/// 400 / 1200 m^2 of the full-scale study's mean bias ([`OSV_WIND_AREAS`]): two assumptions, kept
/// apart so that neither study's numbers move.
pub const OSV_WIND_HULL: [f64; 5] = [350.0, 1000.0, 83.0, 7.0, 5.0];
/// Above-water geometry of CyberShip 3 (model scale) for the Blendermann wind model (assumed; the
/// Ch. 5 case study's mean bias uses [`CS3_WIND_AREAS`] and [`CS3_WIND_LENGTH`]).
pub const CS3_WIND_HULL: [f64; 5] = [0.1, 0.35, 2.27, 0.12, 0.05];

/// The Blendermann wind geometry `[A_F, A_L, L_oa, s_H, s_L]` of a built-in hull by its
/// [`Vessel3::name`](super::Vessel3::name) (`None` for another vessel).
pub fn wind_hull(vessel: &str) -> Option<[f64; 5]> {
    match vessel {
        "supply" => Some(SUPPLY_WIND_HULL),
        "osv" => Some(OSV_WIND_HULL),
        "cybership3" => Some(CS3_WIND_HULL),
        _ => None,
    }
}

impl ThrusterBank {
    /// The supply vessel's bank of Table 4.1 with the azimuths at their chosen angles
    /// [`SUPPLY_ALPHA_DEG`] (+45 deg, -45 deg): the FDI model's layout (one home for the studies
    /// and the bindings that run it).
    pub fn supply() -> Result<Self> {
        Self::supply_table_4_1(SUPPLY_ALPHA_DEG[4].to_radians(), SUPPLY_ALPHA_DEG[5].to_radians())
    }

    /// Six-thruster supply-vessel layout of thesis Table 4.1 (76.2 m hull): port/starboard main
    /// propellers, bow/aft tunnel thrusters and bow/aft azimuth thrusters held at fixed angles
    /// `alpha5`, `alpha6` (rad). Lever arms, limits and time constants are the documented choice
    /// of this module ([`SUPPLY_X`], [`SUPPLY_Y`], [`SUPPLY_U_MIN`], [`SUPPLY_U_MAX`],
    /// [`SUPPLY_TIME_CONSTANT`]): mains at (-33, -/+5) m, [-250, 400] kN, T = 5 s; bow/aft tunnels at
    /// x = +32 / -30 m, +-150 kN, T = 3 s; bow/aft azimuths on the centre line at x = +24 / -26 m,
    /// +-200 kN, T = 4 s. With `alpha5 = +45 deg`, `alpha6 = -45 deg` the configuration matrix
    /// is the FDI model's `T_bar` (tests/thruster_projections.rs).
    pub fn supply_table_4_1(alpha5: f64, alpha6: f64) -> Result<Self> {
        check::finite("alpha5", alpha5)?;
        check::finite("alpha6", alpha6)?;
        let kinds = [
            ThrusterKind::MainPropeller,
            ThrusterKind::MainPropeller,
            ThrusterKind::Tunnel,
            ThrusterKind::Tunnel,
            ThrusterKind::Azimuth,
            ThrusterKind::Azimuth,
        ];
        let specs = (0..SUPPLY_N_THRUSTERS)
            .map(|i| {
                let a = match i {
                    4 => alpha5,
                    5 => alpha6,
                    _ => SUPPLY_ALPHA_DEG[i].to_radians(),
                };
                ThrusterSpec::fixed(
                    SUPPLY_NAMES[i],
                    kinds[i],
                    SUPPLY_X[i],
                    SUPPLY_Y[i],
                    a,
                    SUPPLY_U_MIN[i],
                    SUPPLY_U_MAX[i],
                    SUPPLY_TIME_CONSTANT[i],
                )
            })
            .collect();
        Self::new(specs)
    }

    /// CyberShip 3 thrusters (thesis Ch. 5, `dp_cybership3.toml`): three azimuths at
    /// ([`CS3_THRUSTER_X`], [`CS3_THRUSTER_Y`]) with [`CS3_F_MAX`]. The thesis gives no
    /// reverse thrust, time constants or slew rates: assumed `f_min = 0` (azimuths rotate
    /// instead of reversing), thrust time constant 0.2 s and slew rate 1 rad/s (DESIGN.md §4).
    pub fn cybership3() -> Result<Self> {
        Self::cybership3_reversible(false)
    }

    /// CyberShip 3 thrusters as [`ThrusterBank::cybership3`], reversible (`f_min = -f_max`) when
    /// `reversible`. Thesis Ch. 5 reads reversible ([`CS3_REVERSIBLE_THESIS`]): eq (4.69) gives the
    /// angle by `arctan(t_y / t_x)` (not atan2) and eq (4.71) the thrust by `f = B^T t`, signed, and
    /// Fig 5.4(c)-(d) plots thrusts between -2 and 2 N.
    pub fn cybership3_reversible(reversible: bool) -> Result<Self> {
        let (x, y, f) = (CS3_THRUSTER_X, CS3_THRUSTER_Y, CS3_F_MAX);
        let f_min = |i: usize| if reversible { -f[i] } else { 0.0 };
        Self::new(vec![
            ThrusterSpec::azimuth("aft_port", x[0], y[0], f_min(0), f[0], 0.2, 1.0),
            ThrusterSpec::azimuth("aft_starboard", x[1], y[1], f_min(1), f[1], 0.2, 1.0),
            ThrusterSpec::azimuth("fore", x[2], y[2], f_min(2), f[2], 0.2, 1.0),
        ])
    }

    /// OSV thrusters (MSS `osv.m`): two bow tunnels (x = 37, 35 m) and two stern azimuths at
    /// (-41.5, +-7) m, `K_max` = 300, 300, 420, 655 kN. Reverse thrust equals forward thrust
    /// (`K |n| n`); time constants and slew rate assumed (see DESIGN.md).
    pub fn osv() -> Result<Self> {
        use std::f64::consts::FRAC_PI_2;
        Self::new(vec![
            ThrusterSpec::fixed("bow_tunnel_1", ThrusterKind::Tunnel, 37.0, 0.0, FRAC_PI_2, -300e3, 300e3, 2.0),
            ThrusterSpec::fixed("bow_tunnel_2", ThrusterKind::Tunnel, 35.0, 0.0, FRAC_PI_2, -300e3, 300e3, 2.0),
            ThrusterSpec::azimuth("stern_azimuth_1", -41.5, 7.0, -420e3, 420e3, 3.0, 0.2),
            ThrusterSpec::azimuth("stern_azimuth_2", -41.5, -7.0, -655e3, 655e3, 3.0, 0.2),
        ])
    }
}
