"""Kind ``autopilot``: course keeping with wave filtering, and zig-zag tests (:mod:`marine.autopilot`)."""

from marine import autopilot
from marine.kinds.base import Kind

KIND = Kind(
    name="autopilot",
    scenario=autopilot.AutopilotScenario,
    run=autopilot.run,
    check=autopilot.check,
    metrics=autopilot.METRICS,
    run_batch=autopilot.run_batch,
    run_extras="zig-zag tests of the naval vessel: zigzag_<test>_overshoot1_deg, _overshoot2_deg (deg), _period (s)",
)
