"""Kind ``capability``: static (and optionally time-domain) DP capability (:mod:`marine.capability.sweep`)."""

from marine.capability import sweep
from marine.capability.model import CapabilityScenario
from marine.kinds.base import Kind

KIND = Kind(
    name="capability",
    scenario=CapabilityScenario,
    run=sweep.run,
    check=sweep.check,
    metrics=sweep.METRICS,
    run_batch=sweep.run_batch,
)
