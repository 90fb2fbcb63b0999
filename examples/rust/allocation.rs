//! Allocation: the CyberShip 3 azimuth layout (thesis Ch. 5, §8 #23) and the static
//! minimum-norm allocation of eqs (4.69)-(4.71) for a surge-sway-yaw demand; the achieved force
//! T(alpha) f is printed beside the demand (equal when no thruster saturates).
//!
//! Run: `cargo run -p marine-core --example allocation`. Python twin: `examples/python/allocation.py`.

use marine_core::alloc::{AzimuthGeometry, StaticAllocator};
use nalgebra::Vector3;
use std::io::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    let geom = AzimuthGeometry::new(&[-0.789, -0.789, 0.636], &[-0.11, 0.11, 0.0])?;
    let mut alloc = StaticAllocator::new(geom, &[21.9, 21.9, 10.0], None, 0.1)?;
    let tau = Vector3::new(5.0, 2.0, 0.5); // N, N, N m
    let out = alloc.step(&tau)?;
    for i in 0..out.f.len() {
        writeln!(so, "thruster {i}: f = {:7.3} N, alpha = {:7.2} deg", out.f[i], out.alpha[i].to_degrees())?;
    }
    writeln!(so, "demand   {:?} N, N, N m", tau.as_slice())?;
    writeln!(so, "achieved {:?} N, N, N m", out.tau_achieved.as_slice())?;
    Ok(())
}
