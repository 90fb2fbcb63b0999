"""Waves: a JONSWAP sea state (Hs 3 m, Tp 9 s), a seeded 200-component realisation and a 10 min
elevation record at a fixed point; the record's variance beside the spectrum's m0.

Run: ``python examples/python/waves.py``. Rust twin: ``examples/rust/waves.rs``.
"""

from __future__ import annotations

import numpy as np

from marine import waves


def main() -> None:
    spec = waves.spectrum("jonswap", 3.0, tp=9.0)
    field = waves.wave_field(spec, n_components=200, omega_min=0.2, omega_max=3.0, seed=1)
    rec = field.time_series(0.5, 1200)  # 600 s at 2 Hz at the origin
    var = float(np.var(rec.elevation))
    print(f"Hs = {spec.hs:.3f} m, spectrum S(1 rad/s) = {spec(1.0):.4f} m^2 s")
    print(f"m0 = {spec.moment(0):.4f} m^2, components {field.variance():.4f} m^2, record {var:.4f} m^2")
    print(f"4 sqrt(record variance) = {4 * np.sqrt(var):.3f} m")


if __name__ == "__main__":
    main()
