"""Time-domain capability of the imported barge (its surge/sway/yaw projection in closed loop)
against the static capability of the same file.

Independent facts: a closed loop that holds a level holds its static balance in the mean, so the
time-domain limit cannot exceed the static limit (up to the bisection tolerances); in calm
conditions for the loop (a constant wind, no gusts, no waves, no drift) the steady state *is* the
static balance, so the limits agree within the two bisection tolerances plus the saturation margin
of the time-domain pseudo-inverse allocation (stated, measured in docs/decisions/hydro.md).
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from marine.capability import run_time_domain
from marine.capability.model import as_scenario
from marine.errors import ConfigError
from marine.runners import resolve_scenario

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
SCENARIO = resolve_scenario("capability_barge")
#: Allowance of the calm-limit case: the time domain's weighted pseudo-inverse saturates before
#: the static optimum (measured on the barge: see docs/decisions/hydro.md).
CALM_ALLOWANCE = 0.15


def _scenario() -> dict[str, Any]:
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"]["hydro"] = str(BARGE)
    d["environment"].update(include_current=False)
    for t in d["thrusters"]:  # 3 kN azimuths: the limits fall inside the relation (wind 0-30 m/s)
        t["f_max"] = 3.0e3
    d["time_domain"] = {
        "gust": "none",
        "duration": 900.0,
        "transient": 600.0,
        "ramp": 200.0,
        "dt": 0.1,
        "control_dt": 0.1,
        "seeds": [1],
        "tolerance": 0.05,
        "radius_limit": 5.0,
        "heading_limit_deg": 5.0,
        "wf_std_per_hs": [0.0, 0.0, 0.0],
    }
    d["analysis"]["tolerance"] = 0.01
    return d


def test_imported_vessel_with_current_is_refused() -> None:
    d = _scenario()
    d["environment"]["include_current"] = True
    with pytest.raises(ConfigError, match="environment.include_current"):
        run_time_domain(as_scenario(d), direction_step_deg=180.0)


def test_calm_time_domain_limit_is_the_static_limit_within_the_allowance() -> None:
    d = _scenario()
    res = run_time_domain(as_scenario(d), direction_step_deg=90.0, seeds=[1], footprint_directions_deg=[])
    tol = d["time_domain"]["tolerance"] + d["analysis"]["tolerance"]
    for k, deg in enumerate(res.directions_deg):
        td, st = float(res.level[k]), float(res.static[k])
        assert np.isfinite(td) and np.isfinite(st)
        # never above the static limit (a held level is balanced in the mean)
        assert td <= st + tol, (deg, td, st)
        # and, in calm conditions for the loop, equal within the allowance
        assert td >= st * (1.0 - CALM_ALLOWANCE) - tol, (deg, td, st)
