"""Kind ``dp``: closed-loop dynamic positioning with the built-in PID (:mod:`marine.dp_runner`)."""

from marine import dp_runner
from marine.kinds.base import Kind

KIND = Kind(
    name="dp",
    scenario=dp_runner.DpScenario,
    run=dp_runner.run,
    check=dp_runner.check,
    metrics=dp_runner.METRICS,
    run_batch=dp_runner.run_batch,
)
