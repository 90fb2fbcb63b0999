//! Capability: a static DP capability polar of a small vessel (a bow tunnel thruster and two
//! aft azimuths) against wind only, the loads per (m/s)^2 of wind given as a table over the
//! direction the wind comes from; 30 deg steps, intact and with the bow thruster failed.
//!
//! Run: `cargo run -p marine-core --example capability`. Python twin: `examples/python/capability.py`.

use marine_core::actuator::{ThrusterKind, ThrusterSpec};
use marine_core::capability::{Capability, EnvRelation, EnvironmentModel, LoadTable};
use std::io::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    // one thruster description (the same the simulation uses): name, position x/y (m),
    // thrust limits (N), time constant (s), azimuth rate (rad/s; none needed for a static analysis)
    let az = |name: &str, y: f64| ThrusterSpec::azimuth(name, -35.0, y, 0.0, 5e5, 0.0, 0.0);
    let bow = ThrusterSpec::fixed("bow", ThrusterKind::Tunnel, 35.0, 0.0, std::f64::consts::FRAC_PI_2, -2e5, 2e5, 0.0);
    // wind loads per (m/s)^2 from 0.5 rho_a A c(beta): X from ahead, Y and N on the beam
    let angles: Vec<f64> = (0..36).map(|k| f64::from(k) * 10f64.to_radians()).collect();
    let (a_f, a_l, l) = (300.0, 900.0, 80.0);
    let q = 0.5 * 1.225;
    let x = angles.iter().map(|b| -q * a_f * 0.7 * b.cos()).collect();
    let y = angles.iter().map(|b| -q * a_l * 0.8 * b.sin()).collect();
    let n = angles.iter().map(|b| -q * a_l * l * 0.1 * (2.0 * b).sin()).collect();
    let wind = LoadTable::new("wind", angles, x, y, n)?;
    // levels 0..12 with the wind speed of each (a Beaufort-like relation), no waves or current
    let levels: Vec<f64> = (0..13).map(f64::from).collect();
    let speed = levels.iter().map(|b| 0.836 * b.powf(1.5)).collect();
    let relation = EnvRelation::new(levels, speed, vec![0.0; 13], vec![0.0; 13])?;
    let env = EnvironmentModel {
        wind: Some(wind),
        drift: None,
        drift_levels: None,
        current: None,
        current_hull: None,
        current_offset: 0.0,
        relation,
        dynamic_allowance: 0.0,
    };
    let cap = Capability::new(&[bow, az("az_p", -6.0), az("az_s", 6.0)], env)?;
    let dirs: Vec<f64> = (0..12).map(|k| f64::from(k) * 30f64.to_radians()).collect();
    let intact = cap.polar(&dirs, &[], 1e-3)?;
    let no_bow = cap.polar(&dirs, &[0], 1e-3)?;
    writeln!(so, "from (deg)  intact  bow failed")?;
    for k in 0..dirs.len() {
        writeln!(so, "{:10.0}  {:6.2}  {:10.2}", dirs[k].to_degrees(), intact.level[k], no_bow.level[k])?;
    }
    Ok(())
}
