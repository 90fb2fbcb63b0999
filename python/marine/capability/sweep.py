"""Capability as a scenario kind: one run (``marine run``) and a sweep batch (``marine sweep``).

A sweep varies any key of the capability file (thruster ratings ``thrusters.2.f_max``, positions,
``environment.dynamic_allowance``, load coefficients, ``time_domain.omega_n``, ...) and records,
per run, the minimum and mean capability level of the intact vessel and of its worst single
failure; with ``[time_domain] in_sweep = true`` also the time-domain limits (``td_min``,
``td_mean``, ``td_ratio_min``; the run's sweep seed replaces the first of ``[time_domain] seeds``
and the others follow it, so every sweep run draws its own gusts, waves and noise).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from marine.capability.model import CapabilityScenario, build_problem, loads_note, run_capability
from marine.capability.report import write_capability_report
from marine.capability.timedomain import run_time_domain
from marine.config import validate
from marine.runners import RunResult
from marine.sweep.engine import RunOutput
from marine.sweep.spec import RunSpec, apply_overrides

__all__ = ["check", "metrics", "run", "run_batch", "validate_scenario"]


def validate_scenario(data: dict[str, Any]) -> CapabilityScenario:
    """Validate a capability file (used by the sweep engine to check key paths early)."""
    return validate(CapabilityScenario, data)


def metrics(data: dict[str, Any], seed: int | None = None) -> dict[str, float]:
    """Summary numbers of one capability analysis (Beaufort levels)."""
    res = run_capability(data, failures=True, threads=1)
    worst = res.worst_single
    out = {
        "intact_min": float(np.min(res.intact)),
        "intact_mean": float(np.mean(res.intact)),
        "worst_single_min": float(np.min(worst)),
        "worst_single_mean": float(np.mean(worst)),
        "worst_single_direction_deg": float(res.directions_deg[int(np.argmin(worst))]),
    }
    sc = validate(CapabilityScenario, data)
    if sc.time_domain.in_sweep:
        n = len(sc.time_domain.seeds)
        seeds = None if seed is None else [(seed + k) % 2**64 for k in range(n)]
        td = run_time_domain(data, threads=1, seeds=seeds, footprint_directions_deg=[])
        out |= {
            "td_min": float(np.min(td.level)),
            "td_mean": float(np.mean(td.level)),
            "td_ratio_min": float(np.nanmin(td.ratio)),
        }
    return out


def run_batch(
    scenario: dict[str, Any], runs: list[RunSpec], threads: int, keep: set[int], decimate: int
) -> list[RunOutput]:
    """Capability of each run's scenario (threads share the runs; the Rust solver releases the GIL)."""

    def one(r: RunSpec) -> RunOutput:
        return RunOutput(metrics(apply_overrides(scenario, r.params, create=True), seed=r.seed))

    if threads <= 1:
        return [one(r) for r in runs]
    with ThreadPoolExecutor(max_workers=threads) as ex:
        return list(ex.map(one, runs))


def check(data: dict[str, Any], seed: int | None, source: str) -> None:
    """``marine validate``: validate the file and build the Rust capability problem, without solving."""
    build_problem(validate(CapabilityScenario, data, source=source), source)


def run(data: dict[str, Any], out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run`` for a capability file: polars with failures, table and report."""
    res = run_capability(data, failures=True, source=source, threads=2)
    note = loads_note(validate(CapabilityScenario, data, source=source), source)
    files = write_capability_report(res, out, str(data.get("title") or Path(source).stem), notes=note)
    return RunResult(
        out,
        files,
        {"intact_min_level": float(res.intact.min()), "worst_single_min_level": float(res.worst_single.min())},
    )
