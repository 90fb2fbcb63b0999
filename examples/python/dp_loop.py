"""DP loop: the supply vessel (MSS ``supply.m``, Table 4.1 six-thruster layout) holding station
with the built-in body-frame PID (closed-loop poles from the bandwidths 0.05, 0.05, 0.06 rad/s and
zeta 0.9) and the weighted pseudo-inverse allocation, in the closed-loop engine (RK4 plant at
0.1 s, GNSS 1 Hz 0.5 m and compass 10 Hz 0.1 deg white noise, seed 1), for a set-point step of
5 m north, 3 m east and 10 deg at t = 10 s; 600 s. The Rust twin prints the same numbers.

Run: ``python examples/python/dp_loop.py``. Rust twin: ``examples/rust/dp_loop.rs``.
"""

from __future__ import annotations

import math

import numpy as np

from marine.sim import Pid, SensorSpec, simulate
from marine.vessels import supply, thrusters_for


def main() -> None:
    vessel = supply()
    pid = Pid.from_bandwidth(vessel, [0.05, 0.05, 0.06], 0.9)
    setpoints = [[0.0, 0.0, 0.0, 0.0], [10.0, 5.0, 3.0, math.radians(10.0)]]  # t_start s, N m, E m, psi rad
    r = simulate(
        vessel,
        thrusters_for("supply"),
        pid,
        setpoints=setpoints,
        dt=0.1,
        control_dt=0.1,
        duration=600.0,
        seed=1,
        gnss=SensorSpec("gnss", 1.0, [0.5, 0.5]),
        compass=SensorSpec("compass", 10.0, [math.radians(0.1)]),
    )
    north, east, psi = r["north"], r["east"], r["psi"]
    print(f"rows {len(north)} (t = 0 .. 600.0 s at 0.1 s)")
    print(
        f"final pose: north {north[-1]:.4f} m, east {east[-1]:.4f} m, psi {math.degrees(psi[-1]):.4f} deg "
        "(set-point 5, 3, 10)"
    )
    print(f"north overshoot {np.max(north) - 5.0:.4f} m")
    assert abs(north[-1] - 5.0) < 0.1 and abs(east[-1] - 3.0) < 0.1, "the PID reaches the set-point"


if __name__ == "__main__":
    main()
