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

from marine.capability import run_time_domain
from marine.capability.model import as_scenario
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


def test_time_domain_limit_in_a_current_is_the_static_limit_within_the_allowance() -> None:
    # current alone (no wind): the time domain applies the static analysis's quadratic cross flow
    # on the relative velocity (docs/decisions/hydro.md), so the held level's mean balance is the
    # static one: never above it, and within the calm allowance of it, at beam and astern
    d = _scenario()
    d["environment"].update(include_current=True, include_wind=False)
    res = run_time_domain(as_scenario(d), direction_step_deg=90.0, seeds=[1], footprint_directions_deg=[])
    tol = d["time_domain"]["tolerance"] + d["analysis"]["tolerance"]
    seen = set()
    for k, deg in enumerate(res.directions_deg):
        td, st = float(res.level[k]), float(res.static[k])
        assert np.isfinite(td) and np.isfinite(st)
        assert td <= st + tol, (deg, td, st)
        if float(deg) in (90.0, 180.0):
            seen.add(float(deg))
            assert st < 10.0, (deg, st)  # a limit inside the relation: the current decides it
            assert td >= st * (1.0 - CALM_ALLOWANCE) - tol, (deg, td, st)
    assert seen == {90.0, 180.0}


def test_cross_flow_coefficients_are_the_static_current_table() -> None:
    # at rest in a current from b the time domain's load -k (V cos b |V cos b|, V sin b |V sin b|,
    # V^2 cos b sin b) equals the static table's entries at the same angle (marine.capability.model)
    from marine.capability.model import load_tables
    from marine.capability.timedomain import _cross_flow

    d = _scenario()
    d["environment"].update(include_current=True)
    sc = as_scenario(d)
    k = _cross_flow(sc)
    assert k is not None
    b, x, y, n = (np.asarray(c) for c in load_tables(sc)["current"])  # type: ignore[index]
    c, s = np.cos(b), np.sin(b)
    np.testing.assert_allclose(-k[0] * c * np.abs(c), x, rtol=1e-12, atol=1e-12 * np.max(np.abs(x)))
    np.testing.assert_allclose(-k[1] * s * np.abs(s), y, rtol=1e-12, atol=1e-12 * np.max(np.abs(y)))
    np.testing.assert_allclose(-k[2] * c * s, n, rtol=1e-12, atol=1e-12 * np.max(np.abs(n)))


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
