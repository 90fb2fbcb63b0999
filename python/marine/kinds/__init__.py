"""The one registry of scenario kinds.

A scenario file's top-level ``kind`` names one :class:`Kind`: its pydantic model (which holds
every default, once), ``run`` (``marine run``), ``check`` (``marine validate``), ``run_batch``
(``marine sweep``; None for a kind without sweeps) and the :class:`~marine.metrics.Metric` tuple
that both ``run`` and ``run_batch`` report, with the same names, units and values for the same
scenario and seed. Every function of a kind takes the validated model, never the file's dict:
:meth:`Kind.validate` is the one place a dict becomes a model.

The kinds are plain imports: each ``marine.kinds.<name>`` module imports its runner module and
builds its ``KIND``; no runner module imports this package (``marine.results`` holds the types
they share with the sweep engine).
"""

from __future__ import annotations

from typing import Any

from marine.errors import ConfigError
from marine.kinds import autopilot, capability, dp, dp_study, fdi_campaign, fin_rudder, hydro, waves
from marine.kinds.base import Kind
from marine.metrics import Metric

__all__ = ["KINDS", "SWEEP_KINDS", "Kind", "Metric", "get", "get_sweepable"]

#: name -> kind, every scenario kind of ``marine run`` / ``marine validate``
KINDS: dict[str, Kind[Any]] = {
    k.name: k
    for k in (
        waves.KIND,
        capability.KIND,
        dp.KIND,
        dp_study.KIND,
        fdi_campaign.KIND,
        fin_rudder.KIND,
        autopilot.KIND,
        hydro.KIND,
    )
}

#: the kinds with ``run_batch`` (``marine sweep``)
SWEEP_KINDS: dict[str, Kind[Any]] = {n: k for n, k in KINDS.items() if k.run_batch is not None}


def get(kind: object, path: object) -> Kind[Any]:
    """The kind named by a file's ``kind`` value (``path``: the file, for the message)."""
    if not isinstance(kind, str) or kind not in KINDS:
        raise ConfigError(f"kind: expected one of {sorted(KINDS)}, got {kind!r} (in {path})")
    return KINDS[kind]


def get_sweepable(kind: object) -> Kind[Any]:
    """The kind named ``kind`` if it supports sweeps."""
    if not isinstance(kind, str) or kind not in SWEEP_KINDS:
        raise ConfigError(f"kind: expected a kind that supports sweeps {sorted(SWEEP_KINDS)}, got {kind!r}")
    return SWEEP_KINDS[kind]
