"""Allocation: the CyberShip 3 azimuth layout and the static minimum-norm allocation of
eqs (4.69)-(4.71) for a surge-sway-yaw demand; the achieved force beside the demand.

Run: ``python examples/python/allocation.py``. Rust twin: ``examples/rust/allocation.rs``.
"""

from __future__ import annotations

import numpy as np

from marine import dp


def main() -> None:
    alloc = dp.StaticAllocator([-0.789, -0.789, 0.636], [-0.11, 0.11, 0.0], [21.9, 21.9, 10.0], h=0.1)
    tau = np.array([5.0, 2.0, 0.5])  # N, N, N m
    out = alloc.step(tau)
    for i, (f, a) in enumerate(zip(out.f, out.alpha, strict=True)):
        print(f"thruster {i}: f = {f:7.3f} N, alpha = {np.degrees(a):7.2f} deg")
    print("demand  ", tau.tolist(), "N, N, N m")
    print("achieved", out.tau_achieved.tolist(), "N, N, N m")
    assert np.allclose(out.tau_achieved, tau, rtol=1e-9), "no thruster saturates: T(alpha) f = tau"


if __name__ == "__main__":
    main()
