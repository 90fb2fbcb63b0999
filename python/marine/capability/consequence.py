"""Consequence analysis on a simulation's logged loads (DP class 2 "would we still hold position
after the worst single failure?"), as a per-time alarm column.

The environmental load logged by the simulation engine (channels ``tau_env_x``, ``tau_env_y``,
``tau_env_n``: body frame, N, N, N m; wind, drift, bias) is smoothed by a centred moving average
over ``window`` seconds (the mean load the thrusters must hold, not the gusts or the wave-frequency
part), sampled every ``stride`` rows, and for each sample and each failure group the exact
balance scale ``s`` of the remaining thrusters is computed in Rust
(:meth:`marine._core.capability.CapabilityProblem.consequence_series`; dynamic allowance applied). The
margin is ``min_g s_g``; the alarm is ``margin < 1``, held between samples (zero-order hold).
Default failure groups: every single thruster plus the file's ``[analysis] failure_groups``.
Only the logged environmental load is used: the current load, which the engine applies through
the hull's relative velocity rather than as ``tau_env``, is not part of it (add it to the table
beforehand if the run has a current).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd

from marine.capability.model import CapabilityScenario, build_problem
from marine.config import validate
from marine.errors import ConfigError

__all__ = ["consequence_alarm"]

F64 = npt.NDArray[np.float64]
COLUMNS = ("tau_env_x", "tau_env_y", "tau_env_n")


def _moving_average(x: F64, n: int) -> F64:
    if n <= 1:
        return x
    k = np.ones(n) / n
    pad = n // 2
    xp = np.pad(x, (pad, n - 1 - pad), mode="edge")
    out: F64 = np.convolve(xp, k, mode="valid")
    return out


def consequence_alarm(
    vessel: dict[str, Any] | CapabilityScenario,
    trajectory: pd.DataFrame | Mapping[str, npt.ArrayLike],
    groups: list[list[int]] | None = None,
    window: float = 60.0,
    stride: int = 1,
    threads: int = 1,
) -> pd.DataFrame:
    """Per-time consequence margin and alarm for a logged trajectory.

    Parameters
    ----------
    vessel : capability vessel file (dict) or validated scenario: thrusters and dynamic allowance
    trajectory : table with ``t`` (s) and ``tau_env_x``, ``tau_env_y``, ``tau_env_n`` (N, N, N m)
    groups : failure groups (thruster indices); default every single thruster + file groups
    window : moving-average window of the load, s (0 = no smoothing)
    stride : evaluate every ``stride``-th row (held in between)
    threads : rayon threads

    Returns
    -------
    DataFrame with ``t``, ``margin`` (smallest balance scale over the groups), ``worst_group``
    (index into the groups), ``alarm`` (``margin < 1``).
    """
    sc = vessel if isinstance(vessel, CapabilityScenario) else validate(CapabilityScenario, vessel)
    cols = {}
    for c in ("t", *COLUMNS):
        if c not in trajectory:
            raise ConfigError(f"trajectory.{c}: expected a column {c!r} (the engine's logged channels)")
        cols[c] = np.asarray(trajectory[c], dtype=np.float64)
    t = cols["t"]
    if t.size == 0:
        raise ConfigError("trajectory.t: expected at least one row, got an empty table")
    if window < 0 or not np.isfinite(window):
        raise ConfigError(f"window: expected a time >= 0 s, got {window}")
    if stride < 1:
        raise ConfigError(f"stride: expected an integer >= 1, got {stride}")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise ConfigError("trajectory.t: expected strictly increasing times")
    n_thr = len(sc.thrusters)
    if groups is None:
        groups = [[i] for i in range(n_thr)] + [list(g) for g in sc.analysis.failure_groups]
    for g in groups:
        bad = [i for i in g if not 0 <= i < n_thr]
        if bad:
            raise ConfigError(f"groups: expected thruster indices in [0, {n_thr}), got {g}")
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    n_avg = max(1, round(window / dt)) if window > 0 else 1
    tau = np.column_stack([_moving_average(cols[c], n_avg) for c in COLUMNS])
    idx = np.arange(0, t.size, stride)
    series = build_problem(sc).consequence_series(np.ascontiguousarray(tau[idx]), groups, threads)
    hold = np.searchsorted(idx, np.arange(t.size), side="right") - 1
    margin = np.asarray(series.margin)[hold]
    worst = np.asarray(series.worst_group, dtype=np.int64)[hold]
    return pd.DataFrame({"t": t, "margin": margin, "worst_group": worst, "alarm": margin < 1.0})
