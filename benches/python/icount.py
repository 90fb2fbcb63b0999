"""Fixed-work driver for load-independent instruction counts of the Python stepping APIs (issue 21).

Run each case twice under callgrind with different call counts and difference the totals::

    valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.%p .venv/bin/python benches/python/icount.py CASE 0
    valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.%p .venv/bin/python benches/python/icount.py CASE 2000

(instructions per call = (Ir(2000) - Ir(0)) / 2000, read from the ``summary:`` line of each file).
The set-up (imports, construction, one warm-up call) is the same in both runs.
Set ``OPENBLAS_NUM_THREADS=1`` (and ``PYTHONHASHSEED=0``): OpenBLAS's idle worker threads otherwise
add millions of instructions that differ from run to run.

Cases: ``zeros3`` (``np.zeros(3)``, for scale), ``rk4`` (``Vessel3.rk4_step``), ``dploop_state``
(supply PID + pinv, state feedback), ``dploop_ekf`` (CyberShip 3 EKF + DTVSC + dynamic allocation),
``dploop_batch1000`` (1000 supply PID loops per call, state feedback), ``simulate1`` (a one-step
``simulate``, the per-call fixed cost). ``hook_steps`` / ``pid_steps``: one ``simulate`` of N + 1
steps (dt = control_dt = 0.02 s) with a trivial Python controller / the built-in PID, so the
difference of two N gives the per-step cost, and that of the two cases the hook's cost per call.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from marine.dp import DpLoop, DpLoopBatch, Pid
from marine.sim import simulate
from marine.vessels import supply, thrusters_for


def _trivial(meas: dict[str, Any]) -> tuple[Any, Any]:
    return meas["thrust"], meas["alpha"]


def main(case: str, n: int) -> None:
    v = supply()
    th = thrusters_for("supply")
    x = np.array([1.0, -2.0, 0.3, 0.5, -0.1, 0.01])
    tau = np.array([1e5, -2e4, 3e6])
    z3 = np.array([0.2, -0.1, 0.01])
    ref = np.zeros(3)
    if case == "zeros3":
        f = lambda: np.zeros(3)  # noqa: E731
    elif case == "rk4":
        f = lambda: v.rk4_step(x, tau, 0.1)  # noqa: E731
    elif case == "dploop_state":
        dp = DpLoop(v, th, control_dt=0.1, law=Pid.from_bandwidth(v, 0.05, 0.9))
        f = lambda: dp.step(ref, eta=z3, nu=z3)  # noqa: E731
    elif case == "dploop_ekf":
        dp = DpLoop.cs3_case(1, "dtvsc")
        f = lambda: dp.step(ref, eta_m=z3)  # noqa: E731
    elif case == "dploop_batch1000":
        b = DpLoopBatch(DpLoop(v, th, control_dt=0.1, law=Pid.from_bandwidth(v, 0.05, 0.9)), 1000)
        zz, rr = np.tile(z3, (1000, 1)), np.zeros((1000, 3))
        f = lambda: b.step(rr, eta=zz, nu=zz)  # noqa: E731
    elif case == "simulate1":
        pid = Pid.from_bandwidth(v, 0.05, 0.9)
        f = lambda: simulate(v, th, pid, dt=0.1, control_dt=0.1, duration=0.1)  # noqa: E731
    elif case in ("hook_steps", "pid_steps"):
        ctrl = _trivial if case == "hook_steps" else Pid.from_bandwidth(v, 0.05, 0.9)
        simulate(v, th, ctrl, dt=0.02, control_dt=0.02, duration=0.02)  # warm-up
        simulate(v, th, ctrl, dt=0.02, control_dt=0.02, duration=0.02 * (n + 1))
        return
    else:
        raise SystemExit(f"unknown case {case!r}")
    f()
    for _ in range(n):
        f()


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
