"""DP capability analysis (DNV-ST-0111 Level-1 style static, Level-3 style time domain) and
consequence checks.

See :mod:`marine.capability.model` for the vessel file, the load stand-ins and the environment
relation; :func:`run_capability` computes the polars; :func:`write_capability_report` writes
the polar plots, a table (CSV/Parquet) and a Markdown report; :func:`run_time_domain` and
:func:`write_time_domain_report` the time-domain limits (:mod:`marine.capability.timedomain`);
:func:`consequence_alarm` the consequence check on a simulation's logged loads.
"""

from __future__ import annotations

from marine.capability.consequence import consequence_alarm
from marine.capability.model import (
    BEAUFORT_WMO,
    CapabilityResult,
    CapabilityScenario,
    ThrusterSection,
    VesselSection,
    as_scenario,
    build_problem,
    load_tables,
    run_capability,
)
from marine.capability.report import write_capability_report, write_time_domain_report
from marine.capability.timedomain import TimeDomainResult, build_time_domain, run_time_domain

__all__ = [
    "BEAUFORT_WMO",
    "CapabilityResult",
    "CapabilityScenario",
    "ThrusterSection",
    "TimeDomainResult",
    "VesselSection",
    "as_scenario",
    "build_problem",
    "build_time_domain",
    "consequence_alarm",
    "load_tables",
    "run_capability",
    "run_time_domain",
    "write_capability_report",
    "write_time_domain_report",
]
