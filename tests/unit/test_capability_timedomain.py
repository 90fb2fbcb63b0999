"""Time-domain (Level-3 style) capability: not above the static limits, footprints converge with
seeds, the search agrees with the criterion, reproducibility, bad input; consequence alarm."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

import marine
from marine.capability import (
    build_problem,
    build_time_domain,
    consequence_alarm,
    run_time_domain,
    write_time_domain_report,
)
from marine.capability.model import CapabilityScenario
from marine.config import load_toml, validate
from marine.runners import resolve_scenario

# short runs for the tests (2 shared cores): 400 s, footprint over the last 200 s
SHORT = {
    "duration": 400.0,
    "transient": 200.0,
    "ramp": 80.0,
    "dt": 0.1,
    "control_dt": 0.2,
    "decimate": 5,
    "tolerance": 0.5,
    "omega_n": [0.08, 0.08, 0.1],
    "gust_components": 32,
    "wave_components": 32,
    "direction_step_deg": 90.0,
}


def short_supply(**td: Any) -> dict[str, Any]:
    data = load_toml(resolve_scenario("capability_supply"))
    data["time_domain"].update(SHORT, **td)
    return data


@pytest.fixture(scope="module")
def td_result() -> marine.capability.TimeDomainResult:
    return run_time_domain(short_supply(seeds=[1, 2]), threads=2)


def test_time_domain_limits_are_not_above_the_static_ones(td_result: marine.capability.TimeDomainResult) -> None:
    # same loads, same relation: the closed loop can at best balance the mean load, so its limit
    # is below the static one up to the bisection tolerance (0.5 level) of the time-domain search
    res = td_result
    assert len(res.level) == 4
    assert np.all(res.level <= res.static + 0.5), (res.level, res.static)
    assert np.all(res.level > 0.0)  # something is held at every direction
    assert np.all(np.isfinite(res.ratio)) and np.all(res.ratio <= 1.0 + 0.5 / res.static)


def test_ekf_loop_limits_are_not_above_the_static_ones() -> None:
    # the Level-3 loop with the wave-filtering EKF (GNSS sees the WF motion and noise): still
    # bounded by the static limit, and at most the state-feedback limit plus the search tolerance
    # (estimation error can only cost capability) where both were computed with the same seed
    ekf = run_time_domain(short_supply(seeds=[1], feedback="ekf", direction_step_deg=180.0), threads=2)
    state = run_time_domain(short_supply(seeds=[1], direction_step_deg=180.0), threads=2)
    assert np.all(ekf.level > 0.0)
    assert np.all(ekf.level <= ekf.static + 0.5), (ekf.level, ekf.static)
    assert np.all(ekf.level <= state.level + 0.5), (ekf.level, state.level)


def test_search_result_agrees_with_the_criterion(td_result: marine.capability.TimeDomainResult) -> None:
    # at the returned level the worst seed is inside both limits; one tolerance above it is not
    sc = validate(CapabilityScenario, short_supply(seeds=[1, 2]))
    prob = build_time_domain(sc)
    lim_r, lim_h = sc.time_domain.radius_limit, math.radians(sc.time_domain.heading_limit_deg)
    for k, d in enumerate(td_result.directions_deg):
        if not td_result.limited[k]:
            continue
        beta, lev = math.radians(float(d)), float(td_result.level[k])
        at = prob.footprints(beta, lev, threads=2)
        assert max(f.max_radius for f in at) <= lim_r and max(f.max_heading for f in at) <= lim_h
        above = prob.footprints(beta, lev + 0.5, threads=2)
        assert max(f.max_radius for f in above) > lim_r or max(f.max_heading for f in above) > lim_h


def test_footprints_converge_as_seeds_are_added() -> None:
    # 75 % quantile of the per-seed maximum radius: 4 vs 8 seeds differ by < 15 % (seeds 1-8)
    prob = build_time_domain(validate(CapabilityScenario, short_supply(seeds=list(range(1, 9)))))
    for deg in (0.0, 90.0):
        fps = prob.footprints(math.radians(deg), 5.0, threads=2)
        r = np.array([f.max_radius for f in fps])
        q4, q8 = np.quantile(r[:4], 0.75), np.quantile(r, 0.75)
        assert abs(q8 - q4) < 0.15 * q8, (deg, r)
        # the 95 % radius of a run never exceeds its maximum
        assert all(f.radius95 <= f.max_radius + 1e-12 for f in fps)


def test_runs_are_bit_identical_for_any_thread_count() -> None:
    prob = build_time_domain(validate(CapabilityScenario, short_supply(seeds=[3, 4, 5])))
    a = prob.footprints(0.7, 6.0, keep=True, threads=1)
    b = prob.footprints(0.7, 6.0, keep=True, threads=2)
    for x, y in zip(a, b, strict=True):
        assert (x.max_radius, x.radius95, x.max_heading) == (y.max_radius, y.radius95, y.max_heading)
        np.testing.assert_array_equal(x.north, y.north)
        np.testing.assert_array_equal(x.east, y.east)


def test_report_has_both_polars_a_table_and_a_footprint(
    td_result: marine.capability.TimeDomainResult, tmp_path: Path
) -> None:
    files = write_time_domain_report(td_result, tmp_path, "supply", 5.0)
    names = {f.name for f in files}
    assert {"timedomain.csv", "timedomain.parquet", "capability_td_polar.png", "report_time_domain.md"} <= names
    assert any(n.startswith("footprint_") for n in names)
    df = pd.read_parquet(tmp_path / "timedomain.parquet")
    np.testing.assert_allclose(df["ratio"], df["time_domain"] / df["static"], rtol=1e-12)


@pytest.mark.parametrize(
    ("patch", "needle"),
    [
        ({"time_domain": {"transient": 500.0, "duration": 400.0}}, r"^time_domain\.transient"),
        ({"time_domain": {"quantile": 1.5}}, r"time_domain\.quantile"),
        ({"time_domain": {"radius_limit": -1.0}}, r"time_domain\.radius_limit"),
        ({"vessel": {"name": "tanker"}}, r"^vessel\.name"),
        ({"loads": {"wind_model": "fossen_simplified"}}, r"^loads\.wind_model"),
        ({"time_domain": {"control_dt": 0.15}}, r"run\.control_dt"),
    ],
)
def test_bad_time_domain_input_names_the_field(patch: dict[str, Any], needle: str) -> None:
    data = short_supply()
    for sec, vals in patch.items():
        data.setdefault(sec, {}).update(vals)
    with pytest.raises(marine.ConfigError, match=needle):
        build_time_domain(validate(CapabilityScenario, data))


def test_forbidden_sectors_are_rejected_for_the_time_domain() -> None:
    data = load_toml(resolve_scenario("capability_osv"))
    data["thrusters"][2]["forbidden_deg"] = [[150.0, 210.0]]
    with pytest.raises(marine.ConfigError, match=r"^thrusters\[2\]\.forbidden_deg"):
        build_time_domain(validate(CapabilityScenario, data))


# ------------------------------------------------------------------------------ consequence


def co_located(fa: float, fb: float) -> dict[str, Any]:
    th = [
        {"name": "a", "kind": "azimuth", "x": 0.0, "y": 0.0, "f_max": fa},
        {"name": "b", "kind": "azimuth", "x": 0.0, "y": 0.0, "f_max": fb},
    ]
    vessel = {"length": 50.0, "beam": 12.0, "draft": 4.0, "frontal_wind_area": 100.0, "lateral_wind_area": 400.0}
    return {"kind": "capability", "vessel": vessel, "thrusters": th}


def test_consequence_alarm_switches_on_when_the_load_exceeds_the_weaker_thruster() -> None:
    # two azimuths at the origin (300 kN, 500 kN): after the worst single failure (the 500 kN one)
    # the margin is 300 kN / |F|; the load grows linearly, |F| = 1 kN/s * t
    t = np.arange(0.0, 600.0, 1.0)
    mag = 1e3 * t
    traj = pd.DataFrame({"t": t, "tau_env_x": 0.6 * mag, "tau_env_y": -0.8 * mag, "tau_env_n": 0.0 * t})
    out = consequence_alarm(co_located(300e3, 500e3), traj, window=0.0, threads=2)
    on = t[1:] > 300.0
    assert np.array_equal(out["alarm"].to_numpy()[1:], on)
    np.testing.assert_allclose(out["margin"].to_numpy()[1:], 300e3 / mag[1:], rtol=1e-5)
    assert set(out["worst_group"].to_numpy()[1:]) == {1}


def test_consequence_alarm_ignores_a_gust_shorter_than_the_window() -> None:
    # mean load 250 kN (< 300 kN) with a 5 s gust to 400 kN: the 60 s moving average stays at
    # 250 + 150 * 5/60 = 262.5 kN, so no alarm; without smoothing the gust raises it for 5 s
    t = np.arange(0.0, 400.0, 1.0)
    mag = np.full_like(t, 250e3)
    mag[(t >= 200) & (t < 205)] = 400e3
    traj = {"t": t, "tau_env_x": mag, "tau_env_y": 0.0 * t, "tau_env_n": 0.0 * t}
    smooth = consequence_alarm(co_located(300e3, 500e3), traj, window=60.0)
    assert not smooth["alarm"].any()
    np.testing.assert_allclose(smooth["margin"].min(), 300e3 / 262.5e3, rtol=1e-5)
    raw = consequence_alarm(co_located(300e3, 500e3), traj, window=0.0, stride=1)
    assert int(raw["alarm"].sum()) == 5


def test_consequence_alarm_bad_input_names_the_field() -> None:
    with pytest.raises(marine.ConfigError, match=r"^trajectory\.tau_env_n"):
        consequence_alarm(co_located(1.0, 2.0), {"t": [0.0], "tau_env_x": [0.0], "tau_env_y": [0.0]})
    traj = {"t": [0.0, 1.0], "tau_env_x": [0.0, 1.0], "tau_env_y": [0.0, 0.0], "tau_env_n": [0.0, 0.0]}
    with pytest.raises(marine.ConfigError, match=r"^groups"):
        consequence_alarm(co_located(1.0, 2.0), traj, groups=[[5]])


def test_consequence_alarm_on_a_supply_trajectory_matches_the_static_consequence_check() -> None:
    # a constant logged load equal to the static load at (90 deg, level): the series margin
    # equals the static consequence check over the same groups
    sc = validate(CapabilityScenario, load_toml(resolve_scenario("capability_supply")))
    prob = build_problem(sc)
    beta, level = math.radians(90.0), 5.0
    tau = prob.tau_env(beta, level)
    t = np.arange(0.0, 20.0, 1.0)
    traj = {"t": t, "tau_env_x": np.full_like(t, tau[0]), "tau_env_y": np.full_like(t, tau[1])}
    traj["tau_env_n"] = np.full_like(t, tau[2])
    groups = [[i] for i in range(6)]
    out = consequence_alarm(sc, traj, groups=groups, window=10.0, stride=5)
    s = prob.consequence(beta, level, groups)
    np.testing.assert_allclose(out["margin"].to_numpy(), min(s), rtol=1e-6)
    assert (out["alarm"].to_numpy() == (min(s) < 1.0)).all()


def test_cli_time_domain_writes_both_polars_and_the_table(tmp_path: Path) -> None:
    import tomllib

    from typer.testing import CliRunner

    from marine.cli import app

    text = resolve_scenario("capability_supply").read_text()
    data = tomllib.loads(text)
    data["time_domain"].update(SHORT)
    lines = [text.split("[time_domain]")[0], "[time_domain]"]
    for k, v in data["time_domain"].items():
        lines.append(f"{k} = {v!r}".replace("'", '"'))
    path = tmp_path / "short.toml"
    path.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    args = ["capability", str(path), "--out", str(out), "--no-failures", "--time-domain", "--step-deg", "180"]
    res = CliRunner().invoke(app, [*args, "--seeds", "1"])
    assert res.exit_code == 0, res.output
    df = pd.read_csv(out / "timedomain.csv")
    assert list(df["direction_deg"]) == [0.0, 180.0]
    assert (df["time_domain"] <= df["static"] + 0.5).all()
    assert (out / "capability_td_polar.png").stat().st_size > 10_000


@pytest.mark.filterwarnings("ignore:Tight layout not applied")  # sweep summary plot with 8 metric columns
def test_time_domain_metrics_through_the_sweep_engine(tmp_path: Path) -> None:
    import tomllib

    from marine.sweep import load_results, run_sweep

    text = resolve_scenario("capability_supply").read_text().split("[time_domain]")[0]
    td = {**SHORT, "direction_step_deg": 180.0, "seeds": [1], "in_sweep": True}
    lines = [text, "[time_domain]"] + [f"{k} = {v!r}".replace("'", '"').replace("True", "true") for k, v in td.items()]
    lines += ["", "[sweep]", "n_runs = 2", "root_seed = 5", "batch_size = 1", "", "[sweep.vary]"]
    lines += ['"time_domain.radius_limit" = { dist = "grid", values = [3.0, 8.0] }']
    path = tmp_path / "td_sweep.toml"
    path.write_text("\n".join(lines) + "\n")
    assert tomllib.loads(path.read_text())["time_domain"]["in_sweep"] is True
    run_sweep(path, tmp_path / "a", workers=1)
    run_sweep(path, tmp_path / "b", workers=2)
    ta = load_results(tmp_path / "a").replace_schema_metadata(None)
    tb = load_results(tmp_path / "b").replace_schema_metadata(None)
    assert ta.equals(tb)
    df = ta.to_pandas()
    assert {"td_min", "td_mean", "td_ratio_min"} <= set(df.columns)
    # directions 0 and 180 deg, where the static limit is above 10: ratio <= (static + 0.5) / static
    assert (df["td_ratio_min"] <= 1.05).all() and (df["td_min"] > 0).all()
