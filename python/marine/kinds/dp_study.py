"""Kind ``dp_study``: the thesis DP configurations (CyberShip 3, full scale) as files (:mod:`marine.dp_study`)."""

from marine import dp_study
from marine.kinds.base import Kind

KIND = Kind(
    name="dp_study",
    scenario=dp_study.DpStudyScenario,
    run=dp_study.run,
    check=dp_study.check,
    metrics=dp_study.METRICS,
    run_batch=dp_study.run_batch,
)
