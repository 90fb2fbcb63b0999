"""Timing of one multi-start OPT-RRD design (issue: rudder roll damping), one core.

``marine.rrd.optimise.optimise_rrd`` with the default settings (64 Sobol starts, SLSQP, 400-point
grid) on the 15 kn naval-vessel plant, for alpha = 1 (OPT-RRD) and ``cew_settings()``
(OPT-RRD-CEW: alpha = CEW_ALPHA, lead-lag box, CEW_STARTS starts). Medians of ``--repeats`` runs;
the baseline in the same process is a single-start design, so the ratio shows the cost per start.

Usage::

    python benches/python/rrd_optimise.py [--repeats 3]

Target: one multi-start design (>= 50 starts) in under 30 s on one core. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core: numpy/scipy BLAS single-threaded
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from marine.rrd.optimise import OptSettings, cew_settings, optimise_rrd  # noqa: E402
from marine.rrd.plant import RollPlant  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    plant = RollPlant.naval_15kn()
    st = OptSettings()
    print("| design | starts | median | per start | target |")
    print("|---|---|---|---|---|")
    for name, s in (("OPT-RRD", st), ("OPT-RRD-CEW", cew_settings(st))):
        one = replace(s, n_starts=1)
        t_all, t_one = [], []
        for _ in range(a.repeats):
            t = time.perf_counter()
            optimise_rrd(plant, s)
            t_all.append(time.perf_counter() - t)
            t = time.perf_counter()
            optimise_rrd(plant, one)
            t_one.append(time.perf_counter() - t)
        m, m1 = statistics.median(t_all), statistics.median(t_one)
        print(
            f"| {name} | {s.n_starts} | {m:.2f} s | {m / s.n_starts * 1e3:.0f} ms "
            f"(single start {m1 * 1e3:.0f} ms) | < 30 s |"
        )


if __name__ == "__main__":
    main()
