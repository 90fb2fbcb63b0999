"""Capability loads from the project's environment models, recomputed here from the published
formulas (Blendermann 1994 / Isherwood 1972 as printed in Fossen 2021), the hull damping and the
reflection-bound drift; port/starboard symmetry."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest

import marine
from marine import _core
from marine.capability import build_problem, load_tables
from marine.capability.model import CapabilityScenario
from marine.config import MIN_DIMENSION, load_toml, validate
from marine.runners import resolve_scenario

RHO_A = 1.225
RHO_W = 1025.0
G = 9.81


def bundled(name: str) -> dict[str, Any]:
    return load_toml(resolve_scenario(name))


def table_at(tab: tuple[list[float], list[float], list[float], list[float]], deg: float) -> np.ndarray:
    k = int(np.argmin(np.abs(np.degrees(tab[0]) - deg)))
    assert abs(np.degrees(tab[0][k]) - deg) < 1e-9
    return np.array([tab[1][k], tab[2][k], tab[3][k]])


@pytest.mark.parametrize("deg", [0.0, 30.0, 90.0, 120.0, 180.0, 235.0])
def test_blendermann_wind_load_matches_the_published_formula(deg: float) -> None:
    # Fossen (2021) eqs 10.15-10.18, offshore supply vessel row: CD_t 0.90, CD_lAF(0) 0.55,
    # CD_lAF(pi) 0.80, delta 0.55, kappa 1.2; supply file: A_F 300, A_L 800, L 76.2, s_L 0
    sc = validate(CapabilityScenario, bundled("capability_supply"))
    a_f, a_l, loa = 300.0, 800.0, 76.2
    cd_t, bow, stern, delta = 0.90, 0.55, 0.80, 0.55
    b = math.radians(deg)
    gam = math.atan2(math.sin(-b), math.cos(-b))  # angle of attack = -(direction from), wrapped
    g = abs(gam)
    cd_laf = bow if g <= math.pi / 2 else stern
    cd_l = cd_laf * a_f / a_l
    den = 1.0 - 0.5 * delta * (1.0 - cd_l / cd_t) * math.sin(2 * g) ** 2
    cx = -cd_laf * math.cos(g) / den
    cy = cd_t * math.sin(g) / den
    cn = (0.0 / loa - 0.18 * (g - math.pi / 2)) * cy
    sgn = 1.0 if gam >= 0 else -1.0
    q = 0.5 * RHO_A
    expected = np.array([q * cx * a_f, q * sgn * cy * a_l, q * sgn * cn * a_l * loa])
    got = table_at(load_tables(sc)["wind"], deg)  # type: ignore[arg-type]
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-9)


# Isherwood (1972) rows as printed in Fossen (2021) Table 10.x (A0..A6, B0..B6, C0..C5)
ISHERWOOD_ROWS = {
    30.0: (
        [1.965, -4.81, 0.243, -0.154, 0.0, 0.0, 0.041],
        [0.225, 1.38, 0.0, 0.023, 0.0, -0.29, 0.0],
        [0.2258, 0.245, 0.0, 0.0, 0.0, -0.380],
    ),
    90.0: (
        [0.355, 0.0, 0.0, 0.0, -0.247, 0.0, 0.018],
        [0.889, 0.0, 0.138, 0.0, 0.0, -0.66, 0.0],
        [0.2627, 0.0, 0.0, 0.0, 0.0, -0.508],
    ),
}


@pytest.mark.parametrize(("deg", "side"), [(30.0, 1.0), (90.0, 1.0), (30.0, -1.0), (90.0, -1.0)])
def test_isherwood_wind_load_matches_the_published_regression(deg: float, side: float) -> None:
    data = bundled("capability_supply")
    ih = {"superstructure_area": 250.0, "perimeter": 160.0, "centroid_from_bow": 40.0, "masts": 2.0}
    data["loads"] = {"wind_model": "isherwood", "isherwood": ih}
    sc = validate(CapabilityScenario, data)
    loa, beam, a_l, a_f = 76.2, 18.8, 800.0, 300.0
    x = [1.0, 2 * a_l / loa**2, 2 * a_f / beam**2, loa / beam, ih["perimeter"] / loa, ih["centroid_from_bow"] / loa]
    a, bb, cc = ISHERWOOD_ROWS[deg]
    cx = -(sum(a[i] * x[i] for i in range(6)) + a[6] * ih["masts"])
    cy = sum(bb[i] * x[i] for i in range(6)) + bb[6] * ih["superstructure_area"] / a_l
    cn = sum(cc[i] * x[i] for i in range(6))
    # wind from starboard (side +1, direction +deg) has angle of attack -deg: C_Y, C_N odd
    sgn = -side
    q = 0.5 * RHO_A
    expected = np.array([q * cx * a_f, q * sgn * cy * a_l, q * sgn * cn * a_l * loa])
    got = table_at(load_tables(sc)["wind"], (side * deg) % 360.0)  # type: ignore[arg-type]
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-9)


def test_isherwood_without_hull_data_names_the_field() -> None:
    data = bundled("capability_supply")
    data["loads"] = {"wind_model": "isherwood"}
    with pytest.raises(marine.ConfigError, match=r"^loads\.isherwood"):
        build_problem(validate(CapabilityScenario, data))


def test_vessel_dimensions_below_a_centimetre_are_refused_naming_the_field() -> None:
    # a subnormal length made the default s_H = 0.5 A_L / L_oa overflow (60 / 5e-324); lengths,
    # beams and drafts below 1 cm and areas below 1 cm^2 describe no vessel
    data = bundled("capability_supply")
    data["loads"] = {"wind_model": "blendermann"}
    cases = [
        ("length", 5e-324, "0.01"),
        ("beam", 1e-3, "0.01"),
        ("draft", 0.0, "0.01"),
        ("lateral_wind_area", 1e-5, "0.0001"),
    ]
    for key, low, bound in cases:
        bad = copy.deepcopy(data)
        bad["vessel"][key] = low
        with pytest.raises(marine.ConfigError, match=rf"^vessel\.{key}: expected a number >= {bound}, got {low!r}$"):
            validate(CapabilityScenario, bad)
    data["vessel"].update(length=MIN_DIMENSION, lateral_centroid_height=5.0)  # the bound itself builds
    build_problem(validate(CapabilityScenario, data))


def test_blendermann_centroid_default_above_the_dimension_cap_names_the_fields() -> None:
    # the default s_H = 0.5 A_L / L_oa of a 1 cm hull with 1e6 m^2 of lateral area is 5e7 m, above
    # the cap a given s_H has; giving s_H builds the same vessel
    data = bundled("capability_supply")
    data["loads"] = {"wind_model": "blendermann"}
    data["vessel"].update(length=MIN_DIMENSION, lateral_wind_area=1e6)
    with pytest.raises(
        marine.ConfigError, match=r"^vessel\.lateral_centroid_height: its default .* = 5e\+07 m is above 10000 m"
    ):
        build_problem(validate(CapabilityScenario, data))
    data["vessel"]["lateral_centroid_height"] = 5.0
    build_problem(validate(CapabilityScenario, data))


def only(data: dict[str, Any], keep: str) -> dict[str, Any]:
    d = copy.deepcopy(data)
    env = d.setdefault("environment", {})
    for k in ("wind", "current", "drift"):
        env[f"include_{k}"] = k == keep
    return d


@pytest.mark.parametrize("deg", [0.0, 45.0, 90.0, 150.0])
def test_supply_current_load_is_the_hull_damping(deg: float) -> None:
    # linear hull: a hull at rest in a current from b feels -D V_c [cos b, sin b, 0]
    prob = build_problem(validate(CapabilityScenario, only(bundled("capability_supply"), "current")))
    d = np.asarray(_core.vessel.Vessel3.builtin("supply").D)
    b = math.radians(deg)
    level = 6.0  # beaufort_wmo: current 0.75 m/s at every level
    expected = -d @ np.array([0.75 * math.cos(b), 0.75 * math.sin(b), 0.0])
    np.testing.assert_allclose(prob.tau_env(b, level), expected, rtol=1e-12, atol=1e-6)


@pytest.mark.parametrize("deg", [0.0, 60.0, 90.0, 200.0])
def test_drift_is_the_reflection_bound(deg: float) -> None:
    # rho g Hs^2/16 R^2 [-B cos b|cos b|, -L sin b|sin b|, 0], R^2 = 0.5, Hs(Beaufort 7) = 4 m
    prob = build_problem(validate(CapabilityScenario, only(bundled("capability_supply"), "drift")))
    b = math.radians(deg)
    k = RHO_W * G * 4.0**2 / 16.0 * 0.5
    c, s = math.cos(b), math.sin(b)
    expected = np.array([-k * 18.8 * c * abs(c), -k * 76.2 * s * abs(s), 0.0])
    np.testing.assert_allclose(prob.tau_env(b, 7.0), expected, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("name", ["capability_supply", "capability_osv", "capability_cybership3"])
def test_total_load_is_port_starboard_symmetric(name: str) -> None:
    # X even, Y and N odd in the direction (hulls and wind models are port/starboard symmetric)
    prob = build_problem(validate(CapabilityScenario, bundled(name)))
    for deg in (10.0, 35.0, 90.0, 125.0, 170.0):
        p = prob.tau_env(math.radians(deg), 6.5)
        m = prob.tau_env(math.radians(-deg), 6.5)
        scale = np.abs(p).max()
        np.testing.assert_allclose([m[0], -m[1], -m[2]], p, rtol=1e-9, atol=1e-9 * scale)


def test_symmetric_supply_layout_gives_a_symmetric_polar() -> None:
    # the Table 4.1 layout is symmetric only with mirrored azimuth angles; make them tunnels
    data = bundled("capability_supply")
    for t in data["thrusters"]:
        if t["kind"] == "fixed":
            t.update(kind="tunnel", f_min=-150e3, f_max=150e3)
            del t["alpha_deg"]
    res = marine.capability.run_capability(data, failures=False)
    lev = res.intact
    n = len(lev)
    for k in range(1, n // 2):
        assert abs(lev[k] - lev[n - k]) < 2e-3, (k, lev[k], lev[n - k])
