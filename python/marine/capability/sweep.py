"""Capability as a scenario kind: one run (``marine run``) and a sweep batch (``marine sweep``).

A sweep varies any key of the capability file (thruster ratings ``thrusters.2.f_max``, positions,
``environment.dynamic_allowance``, load coefficients, ``time_domain.omega_n``, ...) and records,
per run, the minimum and mean capability level of the intact vessel and of its worst single
failure; with ``[time_domain] in_sweep = true`` also the time-domain limits (``td_min``,
``td_mean``, ``td_ratio_min``; the run's sweep seed replaces the first of ``[time_domain] seeds``
and the others follow it, so every sweep run draws its own gusts, waves and noise).
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from marine.capability.model import CapabilityResult, CapabilityScenario, build_problem, loads_note, run_capability
from marine.capability.report import write_capability_report
from marine.capability.timedomain import run_time_domain
from marine.config import validate
from marine.metrics import declare, pick
from marine.results import RunOutput, RunResult

__all__ = ["METRICS", "check", "metrics", "run", "run_batch", "validate_scenario"]

#: Capability of one analysis (Beaufort levels), for ``marine run`` and ``marine sweep`` alike
#: (:func:`metrics`); the ``td_*`` ones with ``[time_domain] in_sweep = true``.
METRICS = declare(
    ("intact_min", "1", "lowest capability level of the intact vessel over the directions"),
    ("intact_mean", "1", "mean capability level of the intact vessel"),
    ("worst_single_min", "1", "lowest level of the worst single failure"),
    ("worst_single_mean", "1", "mean level of the worst single failure"),
    ("worst_single_direction_deg", "deg", "direction of worst_single_min"),
    ("td_min", "1", "lowest time-domain capability level", True),
    ("td_mean", "1", "mean time-domain capability level", True),
    ("td_ratio_min", "1", "lowest time-domain / static level ratio", True),
)


def validate_scenario(data: dict[str, Any]) -> CapabilityScenario:
    """Validate a capability file (used by the sweep engine to check key paths early)."""
    return validate(CapabilityScenario, data)


def _metrics_of(sc: CapabilityScenario, res: CapabilityResult, seed: int | None) -> dict[str, float]:
    worst = res.worst_single
    out = {
        "intact_min": float(np.min(res.intact)),
        "intact_mean": float(np.mean(res.intact)),
        "worst_single_min": float(np.min(worst)),
        "worst_single_mean": float(np.mean(worst)),
        "worst_single_direction_deg": float(res.directions_deg[int(np.argmin(worst))]),
    }
    if sc.time_domain.in_sweep:
        n = len(sc.time_domain.seeds)
        seeds = None if seed is None else [(seed + k) % 2**64 for k in range(n)]
        td = run_time_domain(sc, threads=1, seeds=seeds, footprint_directions_deg=[])
        out |= {
            "td_min": float(np.min(td.level)),
            "td_mean": float(np.mean(td.level)),
            "td_ratio_min": float(np.nanmin(td.ratio)),
        }
    return pick(out, METRICS)


def metrics(sc: CapabilityScenario, seed: int | None = None) -> dict[str, float]:
    """:data:`METRICS` of one capability analysis of a validated scenario (``seed``: the first
    time-domain seed, the others follow it; None: ``[time_domain] seeds``)."""
    return _metrics_of(sc, run_capability(sc, failures=True, threads=1), seed)


def run_batch(
    scenarios: Sequence[CapabilityScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """Capability of each run's scenario (threads share the runs; the Rust solver releases the GIL);
    no time series."""

    def one(job: tuple[CapabilityScenario, int]) -> RunOutput:
        return RunOutput(metrics(job[0], seed=job[1]))

    jobs = list(zip(scenarios, seeds, strict=True))
    if threads <= 1:
        return [one(j) for j in jobs]
    with ThreadPoolExecutor(max_workers=threads) as ex:
        return list(ex.map(one, jobs))


def check(sc: CapabilityScenario, seed: int | None, source: str) -> None:
    """``marine validate``: build the Rust capability problem of a validated scenario, without solving."""
    build_problem(sc, source)


def run(sc: CapabilityScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run`` for a capability file: polars with failures, table, report and :data:`METRICS`."""
    res = run_capability(sc, failures=True, source=source, threads=2)
    files = write_capability_report(res, out, sc.title or Path(source).stem, notes=loads_note(sc, source))
    return RunResult(out, files, _metrics_of(sc, res, seed))
