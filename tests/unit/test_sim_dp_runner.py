"""The ``dp`` scenario kind: validation errors name the key; the bundled example runs."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import marine
from marine import dp_runner
from marine.kinds import KINDS
from marine.results import RunResult
from marine.runners import bundled_scenarios, run_scenario


def run(data: dict[str, Any], out: Path, seed: int | None, source: str) -> RunResult:
    """What `marine run` does with a ``dp`` file's contents: validate, then run the model."""
    kind = KINDS["dp"]
    return kind.run(kind.validate(data, source), out, seed, source)


def _base() -> dict[str, Any]:
    p = bundled_scenarios()["dp_supply_station_keeping"]
    with p.open("rb") as f:
        return tomllib.load(f)


def test_kind_registered() -> None:
    assert KINDS["dp"].run is dp_runner.run


@pytest.mark.parametrize(
    ("path", "value", "match"),
    [
        (("vessel", "model"), "tanker", r"vessel\.model: expected one of"),
        (("vessel", "colour"), "red", r"vessel\.colour: expected no such key"),
        (("run", "dt"), -0.1, r"run\.dt: expected a number > 0"),
        (("controller", "zeta"), 0.0, r"controller\.zeta: expected a number > 0"),
        (("sensors", "gnss", "noise_std"), -1.0, r"sensors\.gnss\.noise_std"),
        (("wave_motion", "w0"), "fast", r"wave_motion\.w0: expected a number"),
        (("wave_motion", "w0"), 7025.0, r"wave_motion\.w0: expected a number <= 100"),
        (("current", "speed"), -1.0, r"current\.speed"),
        (("current", "speed"), 1e3, r"current\.speed: expected a number <= 10"),
        (("wind", "speed"), 1e6, r"wind\.speed: expected a number <= 100"),
        (("bias", "mean"), [1.0, 2.0], r"bias\.mean: expected an array of at least 3"),
    ],
)
def test_bad_keys_raise_config_error_naming_the_key(
    path: tuple[str, ...], value: Any, match: str, tmp_path: Path
) -> None:
    d = copy.deepcopy(_base())
    node = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    with pytest.raises(marine.ConfigError, match=match):
        run(d, tmp_path, None, "test.toml")


def test_bad_fault_and_setpoints(tmp_path: Path) -> None:
    d = copy.deepcopy(_base())
    d["faults"] = [{"thruster": 9, "kind": "loss", "t_start": 10.0}]
    with pytest.raises(marine.ConfigError, match=r"faults\[0\].*thruster"):
        run(d, tmp_path, None, "test.toml")
    d = copy.deepcopy(_base())
    d["setpoints"] = [{"t_start": 5.0}]
    with pytest.raises(marine.ConfigError, match="setpoints"):
        run(d, tmp_path, None, "test.toml")


def test_bundled_example_runs_and_writes_outputs(tmp_path: Path) -> None:
    res = run_scenario("dp_supply_station_keeping", tmp_path)
    names = {f.name for f in res.files}
    assert {
        "timeseries.parquet",
        "timeseries.csv",
        "trajectory.png",
        "heading.png",
        "thrusts.png",
        "summary.md",
    } <= names
    # holds the second set-point (10, 5) m within a metre at the end
    import pyarrow.parquet as pq

    tab = pq.read_table(tmp_path / "timeseries.parquet")
    n, e = tab.column("north").to_numpy(), tab.column("east").to_numpy()
    assert np.hypot(n[-1] - 10.0, e[-1] - 5.0) < 1.0
    assert res.summary["max_excursion"] > 0
    # same seed -> same numbers
    res2 = run_scenario("dp_supply_station_keeping", tmp_path / "again")
    assert res2.summary == res.summary


def test_fault_scenario_changes_the_run(tmp_path: Path) -> None:
    d = copy.deepcopy(_base())
    d["run"]["duration"] = 200.0
    d["output"] = {"plots": False, "csv": False}
    a = run(copy.deepcopy(d), tmp_path / "a", None, "a.toml")
    d["faults"] = [{"thruster": 2, "kind": "loss", "t_start": 50.0}]
    b = run(d, tmp_path / "b", None, "b.toml")
    assert a.summary != b.summary


def test_wind_section(tmp_path: Path) -> None:
    d = copy.deepcopy(_base())
    d["wind"]["coefficients"] = "isherwood"
    with pytest.raises(marine.ConfigError, match=r"^wind\.coefficients"):
        run(d, tmp_path, None, "w.toml")
    d["wind"]["coefficients"] = "blendermann"
    d["wind"]["gust_spectrum"] = "harris"
    with pytest.raises(marine.ConfigError, match=r"^wind\.gust_spectrum"):
        run(d, tmp_path, None, "w.toml")
    d = copy.deepcopy(_base())
    d["vessel"]["wind_ship_type"] = "submarine"
    with pytest.raises(marine.ConfigError, match="blendermann.ship_type"):
        run(d, tmp_path, None, "w.toml")


def test_custom_thrusters_cybership3(tmp_path: Path) -> None:
    # CS3 geometry of thesis Ch. 5 (dp_cybership3.toml) as a custom layout, with a fault
    data = {
        "kind": "dp",
        "run": {"duration": 300.0, "dt": 0.05, "control_dt": 0.1, "seed": 1},
        "vessel": {"model": "cybership3", "eta0": [0.5, -0.5, 10.0]},
        "thrusters": {
            "layout": "custom",
            "custom": [
                {"name": "t1", "kind": "azimuth", "x": -0.789, "y": -0.11, "f_min": 0.0, "f_max": 21.9,
                 "time_constant": 0.2, "rate_max_deg_s": 60.0},
                {"name": "t2", "kind": "azimuth", "x": -0.789, "y": 0.11, "f_min": 0.0, "f_max": 21.9,
                 "time_constant": 0.2, "rate_max_deg_s": 60.0},
                {"name": "t3", "kind": "azimuth", "x": 0.636, "y": 0.0, "f_min": 0.0, "f_max": 10.0,
                 "time_constant": 0.2, "rate_max_deg_s": 60.0},
            ],
        },
        "controller": {"omega_n": [0.3, 0.3, 0.3]},
        "current": {"speed": 0.05, "direction_deg": 45.0},
        "output": {"plots": False, "csv": False},
    }  # fmt: skip
    res = run(data, tmp_path, None, "cs3.toml")
    assert res.summary["rms_north"] < 0.1
    import pyarrow.parquet as pq

    tab = pq.read_table(tmp_path / "timeseries.parquet")
    for n, fmax in (("t1", 21.9), ("t2", 21.9), ("t3", 10.0)):
        f = tab.column(f"f_{n}").to_numpy()
        assert f.min() >= 0.0 and f.max() <= fmax
    bad = copy.deepcopy(data)
    bad["thrusters"]["custom"][0]["f_max"] = -1.0
    with pytest.raises(marine.ConfigError, match=r"thrusters\[0\]\.f_max"):
        run(bad, tmp_path, None, "cs3.toml")
