"""The :class:`Kind` record of a scenario kind (its metrics are :class:`marine.metrics.Metric` rows).

This module imports nothing of the kinds themselves: the kind modules (``marine.kinds.dp``, ...)
import it and their runner modules (``marine.dp_runner``, ...); no runner module imports
``marine.kinds``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Generic, TypeVar

from marine.config import ConfigModel, validate
from marine.metrics import Metric
from marine.results import RunOutput, RunResult

__all__ = ["BatchFn", "CheckFn", "Kind", "RunFn"]

S = TypeVar("S", bound=ConfigModel)

#: ``run(scenario, out, seed, source) -> RunResult``: ``marine run`` of a validated scenario
#: (``seed`` None: the file's own seed), results written into ``out``.
RunFn = Callable[[S, Path, int | None, str], RunResult]
#: ``check(scenario, seed, source)``: ``marine validate`` (build every model object, no simulation).
CheckFn = Callable[[S, int | None, str], None]
#: ``run_batch(scenarios, seeds, record, threads, decimate) -> [RunOutput]``: one output per
#: validated scenario, in order, each with the kind's metrics; ``record[i]`` asks for run ``i``'s
#: time series (every ``decimate``-th recorded row).
BatchFn = Callable[[Sequence[S], Sequence[int], Sequence[bool], int, int], list[RunOutput]]


@dataclass(frozen=True)
class Kind(Generic[S]):
    """A scenario kind: its model, ``marine run``, ``marine validate``, ``marine sweep`` and metrics.

    ``marine run`` reports :attr:`metrics` (in this order; optional ones when the scenario asks),
    then any run-only numbers (:attr:`run_extras`); a sweep table has exactly :attr:`metrics` as its
    metric columns, computed by the same function on the same inputs.
    """

    name: str
    #: the pydantic model of a whole scenario file (its JSON schema drives the scenario fuzz)
    scenario: type[S]
    run: RunFn[S]
    check: CheckFn[S]
    metrics: tuple[Metric, ...]
    #: None: the kind has no sweeps
    run_batch: BatchFn[S] | None = None
    #: what ``marine run`` reports after the metrics (not in a sweep table)
    run_extras: str = ""

    def validate(self, data: dict[str, Any], source: str | None = None) -> S:
        """The validated scenario; a :class:`~marine.errors.ConfigError` naming every bad key,
        after ``invalid scenario SOURCE:`` when the file ``source`` is given."""
        return validate(self.scenario, data, source=source)

    def schema(self) -> dict[str, Any]:
        """The JSON schema of :attr:`scenario` (what the scenario fuzz mutates)."""
        return self.scenario.model_json_schema()

    @property
    def metric_names(self) -> tuple[str, ...]:
        """Names of :attr:`metrics`, in order."""
        return tuple(m.name for m in self.metrics)
