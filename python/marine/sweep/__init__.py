"""Monte Carlo sweeps: seeded, batched, resumable, local (Rust + rayon) or on Dask.

See :mod:`marine.sweep.spec` for the ``[sweep]`` table and :func:`run_sweep` for execution.
"""

from __future__ import annotations

from marine.sweep.engine import RunOutput, SweepResult, load_results, run_sweep
from marine.sweep.spec import RunSpec, SweepSection, apply_overrides, expand, parse_sweep, run_seed
from marine.sweep.store import SweepIOError, SweepLockedError

__all__ = [
    "RunOutput",
    "RunSpec",
    "SweepIOError",
    "SweepLockedError",
    "SweepResult",
    "SweepSection",
    "apply_overrides",
    "expand",
    "load_results",
    "parse_sweep",
    "run_seed",
    "run_sweep",
]
