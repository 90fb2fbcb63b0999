"""Kind ``waves``: synthesise a sea state and check it against its spectrum (:mod:`marine.waves_runner`)."""

from marine import waves_runner
from marine.kinds.base import Kind

KIND = Kind(
    name="waves",
    scenario=waves_runner.WavesScenario,
    run=waves_runner.run,
    check=waves_runner.check,
    metrics=waves_runner.METRICS,
)
