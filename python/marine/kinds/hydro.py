"""Kind ``hydro``: an imported vessel in 6 DOF (Cummins, fluid memory) in a seeded sea (:mod:`marine.hydro.runner`)."""

from marine.hydro import runner
from marine.kinds.base import Kind

KIND = Kind(
    name="hydro",
    scenario=runner.HydroScenario,
    run=runner.run,
    check=runner.check,
    metrics=runner.METRICS,
    run_batch=runner.run_batch,
)
