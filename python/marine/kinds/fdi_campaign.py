"""Kind ``fdi_campaign``: the fault campaign of thesis Sec 4.5 as a file (:mod:`marine.fdi_runner`)."""

from marine import fdi_runner
from marine.kinds.base import Kind

KIND = Kind(
    name="fdi_campaign",
    scenario=fdi_runner.FdiCampaignScenario,
    run=fdi_runner.run,
    check=fdi_runner.check,
    metrics=fdi_runner.METRICS,
    run_batch=fdi_runner.run_batch,
)
