"""Static DP capability: analytic single-thruster case, symmetry, monotonicity, saturation."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import marine
from marine.capability import build_problem, run_capability, write_capability_report
from marine.capability.model import CapabilityScenario
from marine.config import load_toml, validate
from marine.runners import resolve_scenario

ANG = list(range(0, 360, 10))


def isotropic_wind(c: float) -> dict[str, Any]:
    # load of magnitude c V^2 pushing the vessel away from the wind, tabulated every 10 deg
    return {
        "angles_deg": [float(a) for a in ANG],
        "x": [-c * math.cos(math.radians(a)) for a in ANG],
        "y": [-c * math.sin(math.radians(a)) for a in ANG],
        "n": [0.0] * len(ANG),
    }


def scenario(thrusters: list[dict[str, Any]], wind: dict[str, Any] | None = None, **env: Any) -> dict[str, Any]:
    return {
        "kind": "capability",
        "vessel": {"length": 50.0, "beam": 12.0, "draft": 4.0, "frontal_wind_area": 100.0, "lateral_wind_area": 400.0},
        "thrusters": thrusters,
        "environment": env or {},
        "loads": {"wind": wind} if wind else {},
    }


def test_single_azimuth_matches_the_analytic_limit() -> None:
    # |tau| = c V^2 = F  =>  V* = sqrt(F / c); with the relation level = wind speed, level* = V*
    F, c = 2.0e5, 350.0
    data = scenario(
        [{"name": "az", "kind": "azimuth", "x": 0.0, "y": 0.0, "f_max": F}],
        isotropic_wind(c),
        relation="table",
        table={"level": [0.0, 60.0], "wind_speed": [0.0, 60.0], "hs": [0.0, 0.0], "current_speed": [0.0, 0.0]},
        include_current=False,
        include_drift=False,
    )
    data["analysis"] = {"direction_step_deg": 30.0, "tolerance": 1e-7}
    res = run_capability(data, failures=False)
    np.testing.assert_allclose(res.intact, math.sqrt(F / c), rtol=1e-6)


def test_limit_is_exactly_saturated() -> None:
    sc = validate(CapabilityScenario, load_toml(resolve_scenario("capability_osv")))
    prob = build_problem(sc)
    beta = math.radians(60.0)
    polar = prob.polar([beta], [], 1e-8)
    lev, limited = polar.level, polar.limited
    assert limited[0]
    at = prob.balance(beta, float(lev[0]))
    s_at, thrust = at.scale, at.thrust
    assert abs(s_at - 1.0) < 1e-5
    s_above = prob.balance(beta, float(lev[0]) + 1e-3).scale
    assert s_above < 1.0
    # at the limit the thrusts balance the load: sum T_i t_i = -tau_env
    tau = prob.tau_env(beta, float(lev[0]))
    xy = [(t.x, t.y) for t in sc.thrusters]
    total = np.zeros(3)
    for (x, y), (tx, ty) in zip(xy, thrust, strict=True):
        total += [tx, ty, x * ty - y * tx]
    np.testing.assert_allclose(total, -s_at * tau, rtol=1e-5, atol=1e-3 * np.abs(tau).max())


def symmetric_thrusters() -> list[dict[str, Any]]:
    return [
        {"name": "bow", "kind": "tunnel", "x": 20.0, "y": 0.0, "f_max": 8e4},
        {"name": "aft p", "kind": "azimuth", "x": -22.0, "y": -4.0, "f_max": 1.5e5},
        {"name": "aft s", "kind": "azimuth", "x": -22.0, "y": 4.0, "f_max": 1.5e5},
    ]


def test_symmetric_layout_gives_a_symmetric_polar() -> None:
    res = run_capability(scenario(symmetric_thrusters()), failures=True)
    lev = res.intact
    n = len(lev)
    for k in range(1, n // 2):
        assert abs(lev[k] - lev[n - k]) < 2e-3, (k, lev[k], lev[n - k])
    # the two mirrored aft failures mirror each other
    a, b = res.single["aft p"], res.single["aft s"]
    for k in range(1, n):
        assert abs(a[k] - b[n - k]) < 2e-3


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(5e4, 3e5), min_size=3, max_size=3), st.floats(-25.0, 25.0))
def test_removing_a_thruster_never_increases_capability(fmax: list[float], x_bow: float) -> None:
    th = symmetric_thrusters()
    for t, f in zip(th, fmax, strict=True):
        t["f_max"] = f
    th[0]["x"] = x_bow
    data = scenario(th)
    data["analysis"] = {"direction_step_deg": 30.0}
    res = run_capability(data, failures=True)
    for v in res.single.values():
        assert np.all(v <= res.intact + 2e-3)
    assert np.all(res.worst_single <= res.intact + 2e-3)


def test_forbidden_sector_reduces_capability_only_where_it_matters() -> None:
    th = symmetric_thrusters()
    free = run_capability(scenario(th), failures=False).intact
    th[1]["forbidden_deg"] = [[150.0, 210.0]]  # aft-port azimuth may not push forward
    th[2]["forbidden_deg"] = [[150.0, 210.0]]
    restricted = run_capability(scenario(th), failures=False).intact
    assert np.all(restricted <= free + 2e-3)
    assert np.any(restricted < free - 0.05)


def test_consequence_check_flags_the_critical_failures() -> None:
    sc = validate(CapabilityScenario, load_toml(resolve_scenario("capability_osv")))
    prob = build_problem(sc)
    beta = math.radians(90.0)
    lev_worst = min(float(prob.polar([beta], [i], 1e-6).level[0]) for i in range(4))
    groups = [[i] for i in range(4)]
    s_ok = prob.consequence(beta, lev_worst - 0.1, groups)
    assert min(s_ok) >= 1.0
    s_bad = prob.consequence(beta, lev_worst + 0.1, groups)
    assert min(s_bad) < 1.0


@pytest.mark.parametrize(
    ("patch", "needle"),
    [
        ({"kind": "jet"}, "thrusters[0].kind: expected one of"),
        ({"f_min": 1e6}, "f_min < f_max"),
        ({"forbidden_deg": [[0.0, 10.0]]}, "only for azimuth"),
        ({"f_max": -1.0}, "thrusters[0].f_max: expected a number > 0"),
    ],
)
def test_bad_thrusters_name_the_field(patch: dict[str, Any], needle: str) -> None:
    th = symmetric_thrusters()
    th[0].update(patch)
    with pytest.raises(marine.ConfigError) as exc:
        run_capability(scenario(th))
    assert needle in str(exc.value)


def test_bad_failure_group() -> None:
    data = scenario(symmetric_thrusters())
    data["analysis"] = {"failure_groups": [[0, 7]]}
    with pytest.raises(marine.ConfigError, match=r"failure group indices in \[0, 3\)"):
        run_capability(data)


def test_cli_writes_polar_table_and_report(tmp_path: Path) -> None:
    res = run_capability(load_toml(resolve_scenario("capability_osv")))
    files = write_capability_report(res, tmp_path, "osv")
    assert {f.name for f in files} == {"capability.csv", "capability.parquet", "capability_polar.png", "report.md"}
    assert (tmp_path / "capability_polar.png").stat().st_size > 10_000


def test_environment_table_speeds_and_heights_are_non_negative() -> None:
    # a negative Hs reached the default peak period's square root (scenario fuzz, seed 20261221)
    data = load_toml(resolve_scenario("capability_barge"))
    data["environment"]["table"]["hs"][0] = -1.0
    with pytest.raises(marine.ConfigError, match=r"environment\.table\.hs\[0\]: expected a number >= 0"):
        validate(CapabilityScenario, data)


def test_blendermann_type_is_named_as_the_file_key() -> None:
    # the core's own name (blendermann.ship_type) is not a key of the file (scenario fuzz, seed 20261224)
    data = load_toml(resolve_scenario("capability_cybership3"))
    data["loads"]["blendermann_type"] = "yacht"
    with pytest.raises(marine.ConfigError, match=r"^loads\.blendermann_type: expected one of \[.*'research_vessel'"):
        validate(CapabilityScenario, data)


@pytest.mark.parametrize(
    ("loads", "needle"),
    [
        ({"wind_cx": 0.9}, "loads.wind_cx only with wind_model = 'fossen_simplified' (got 'blendermann')"),
        ({"current_cy": 1.1}, "loads.current_cy only with the quadratic cross flow (the supply hull's own model"),
        ({"current_model": "cross_flow", "current_cy": 1.1}, None),
        ({"wind_model": "fossen_simplified", "wind_cn": 0.2}, None),
    ],
)
def test_load_coefficients_the_models_would_not_use_are_refused(loads: dict[str, Any], needle: str | None) -> None:
    # the bundled supply file: Blendermann wind, the supply hull's own current model
    data = load_toml(resolve_scenario("capability_supply"))
    data["loads"].update(loads)
    if needle is None:  # the models that use them: accepted
        validate(CapabilityScenario, data)
        return
    with pytest.raises(marine.ConfigError) as exc:
        validate(CapabilityScenario, data)
    assert needle in str(exc.value)


def test_load_coefficients_change_the_polar_of_the_models_that_use_them() -> None:
    # the other side of the refusals: where a coefficient is accepted, it acts (cross flow, simplified wind)
    base = load_toml(resolve_scenario("capability_supply"))
    base.pop("time_domain", None)
    base["loads"].update(current_model="cross_flow", wind_model="fossen_simplified")
    ref = run_capability(base, failures=False).intact
    for key in ("wind_cy", "current_cy"):
        d = load_toml(resolve_scenario("capability_supply"))
        d.pop("time_domain", None)
        d["loads"].update(current_model="cross_flow", wind_model="fossen_simplified", **{key: 2.0})
        stronger = run_capability(d, failures=False).intact
        assert np.all(stronger <= ref + 1e-9) and np.any(stronger < ref - 0.05), key
