//! Waves: a JONSWAP sea state (Hs 3 m, Tp 9 s), a seeded 200-component realisation and a 10 min
//! elevation record at a fixed point; the record's variance is compared with the spectrum's m0.
//!
//! Run: `cargo run -p marine-core --example waves`. Python twin: `examples/python/waves.py`.

use marine_core::waves::synthesis::{Discretisation, SynthesisOptions, WaveField};
use marine_core::waves::{JonswapNormalisation, Spectrum};
use std::io::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut so = std::io::stdout().lock();
    let spec = Spectrum::jonswap(3.0, 9.0, 3.3, 0.07, 0.09, JonswapNormalisation::Dnv)?;
    let opts = SynthesisOptions {
        n_components: 200,
        omega_min: 0.2,
        omega_max: 3.0,
        discretisation: Discretisation::RandomInBand,
        beta: 0.0,
        spreading: None,
        seed: 1,
    };
    let field = WaveField::new(&spec, &opts)?;
    // 600 s at 2 Hz at the origin
    let rec = field.time_series((0.0, 0.0), (0.0, 0.0), 0.0, 0.5, 1200, false, true)?;
    let n = rec.elevation.len() as f64;
    let mean = rec.elevation.iter().sum::<f64>() / n;
    let var = rec.elevation.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n;
    let m0 = spec.moment(0)?;
    writeln!(so, "Hs = {:.3} m, Tp = {:.2} s", spec.hs(), spec.peak_period())?;
    writeln!(so, "m0 = {m0:.4} m^2, components {:.4} m^2, record {var:.4} m^2", field.variance())?;
    writeln!(so, "4 sqrt(record variance) = {:.3} m", 4.0 * var.sqrt())?;
    Ok(())
}
