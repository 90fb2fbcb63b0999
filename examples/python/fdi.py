"""FDI: the chain of Fig 4.4 on the supply vessel (Table 4.1 six-thruster layout) for a stalled
thruster. The vessel is at rest with all thrusters at zero; at t = 10 s thruster 5 (the bow
azimuth, index 4) is commanded 20 kN but stays at zero, an additive fault f = -20 kN (eq 4.8).
The parity residual (eqs 4.56-4.58, pole a = 0.5 rad/s, h = 0.1 s) is then exactly
``T_bar[:, 4] f (1 - exp(-a (t - 10))) / a``; a two-sided CUSUM per DOF (eq 4.62, threshold for a
mean time of 1e4 samples between false alarms) raises the alarms and the directional test names
the thruster. The Rust twin prints the same numbers.

Run: ``python examples/python/fdi.py``. Rust twin: ``examples/rust/fdi.rs``.
"""

from __future__ import annotations

import numpy as np

from marine import fdi


def main() -> None:
    h, a, n, k_fault, thruster, f = 0.1, 0.5, 600, 100, 4, -2.0e4
    m, d = fdi.supply_mass_damping()
    t_bar = fdi.supply_six_thrusters().t_bar
    u_cmd = np.zeros((n, 6))
    u_cmd[k_fault:, thruster] = -f  # commanded; the stalled thruster delivers 0, so nu stays 0
    r = fdi.ParityResidual(m, d, t_bar, a, h).run(np.zeros((n, 3)), u_cmd)
    first_alarm: list[int | None] = []
    for j, sigma in enumerate([500.0, 500.0, 1.0e4]):  # N, N, N m: the noise the detectors are designed for
        nu = 4.0 * sigma
        cusum = fdi.Cusum(0.0, sigma, nu, fdi.cusum_threshold_for_arl(2.0e4, sigma, nu), "both")
        run = cusum.run(np.ascontiguousarray(r[:, j]))
        up, down = run.alarm_up, run.alarm_down
        hits = np.flatnonzero(up | down)
        first_alarm.append(int(hits[0]) if hits.size else None)
    t_end = (n - 1) * h
    expected = t_bar[:, thruster] * f * (1.0 - np.exp(-a * (t_end - k_fault * h))) / a
    print(f"residual at t = {t_end:.1f} s: [{r[-1, 0]:.2f}, {r[-1, 1]:.2f}, {r[-1, 2]:.1f}] N, N, N m")
    print(f"T_bar[:, 4] f (1 - exp(-a t)) / a: [{expected[0]:.2f}, {expected[1]:.2f}, {expected[2]:.1f}]")
    for j, k in enumerate(first_alarm):
        print(f"CUSUM {j}: first alarm at t = {k * h:.1f} s" if k is not None else f"CUSUM {j}: no alarm")
    print("PSA alarms (Table 4.4 rows PSA1-3):", fdi.psa_alarms([k is not None for k in first_alarm]))
    isolated = fdi.isolate_directional(t_bar, r[-1])
    print(f"directional isolation: thruster index {isolated} (faulted: {thruster})")
    np.testing.assert_allclose(r[-1], expected, rtol=1e-9)
    assert isolated == thruster


if __name__ == "__main__":
    main()
