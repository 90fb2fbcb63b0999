"""Kind ``fin_rudder``: one fin/rudder roll-damping run of the naval vessel (:mod:`marine.fin_rudder`)."""

from marine import fin_rudder
from marine.kinds.base import Kind

KIND = Kind(
    name="fin_rudder",
    scenario=fin_rudder.FinRudderScenario,
    run=fin_rudder.run,
    check=fin_rudder.check,
    metrics=fin_rudder.METRICS,
    run_batch=fin_rudder.run_batch,
)
