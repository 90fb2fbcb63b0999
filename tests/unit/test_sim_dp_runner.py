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
        # options the run would not use are refused, not ignored
        (("vessel", "symmetry_tol"), 0.2, r"vessel: expected symmetry_tol only with hydro = 'file'"),
        (("vessel", "added_mass"), "infinite", r"vessel: expected added_mass only with hydro = 'file'"),
        (("controller", "filter_time_constant"), 4.0, r"filter_time_constant only with feedback = 'measured'"),
        (("wind", "n_gust_components"), 50, r"wind: expected n_gust_components only with a gust_spectrum"),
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


def test_a_built_in_model_beside_an_imported_hull_is_refused(tmp_path: Path) -> None:
    p = bundled_scenarios()["dp_barge_station_keeping"]
    with p.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"]["hydro"] = str((p.parent / d["vessel"]["hydro"]).resolve())
    d["vessel"]["model"] = "osv"
    with pytest.raises(
        marine.ConfigError,
        match=r"vessel: expected model only without hydro \(the imported vessel replaces the built-in\)",
    ):
        run(d, tmp_path, None, "test.toml")


def test_zeta_is_refused_with_explicit_gains(tmp_path: Path) -> None:
    d = copy.deepcopy(_base())
    d["controller"] = {"kp": [1e5, 1e5, 1e7], "ki": [1e2, 1e2, 1e4], "kd": [1e6, 1e6, 1e8], "zeta": 0.7}
    with pytest.raises(marine.ConfigError, match=r"controller: expected zeta only with pole placement"):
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
    # CS3 geometry of thesis Ch. 5 (dp_cybership3.toml) as a custom layout
    data = _cs3_custom()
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


def _samples(tab: Any, rate_hz: float) -> Any:
    """The rows of a sensor's sampling instants (t a multiple of 1 / rate_hz)."""
    k = tab["t"].to_numpy() * rate_hz
    return tab[np.abs(k - np.round(k)) < 1e-6]


def test_sensor_bias_and_random_walk_reach_the_measurements(tmp_path: Path) -> None:
    # [sensors] without white noise and without wave motion: at a sampling instant t_k the
    # measurement minus the truth is bias + w(k), w(0) = 0, increments N(0, q^2 h) (q in unit/sqrt(s),
    # h = 1 / rate_hz); the compass' degrees are radians in the run
    import pyarrow.parquet as pq

    d = copy.deepcopy(_base())
    d.pop("wave_motion")
    d["run"]["duration"] = 400.0
    d["output"] = {"plots": False, "csv": False}
    q_gnss, q_compass_deg = 0.05, 0.5
    d["sensors"] = {
        "gnss": {"rate_hz": 1.0, "noise_std": 0.0, "bias": [1.0, -2.0], "random_walk": q_gnss},
        "compass": {"rate_hz": 10.0, "noise_std_deg": 0.0, "bias_deg": 2.0, "random_walk_deg": q_compass_deg},
    }
    run(d, tmp_path / "o", None, "s.toml")
    tab = pq.read_table(tmp_path / "o" / "timeseries.parquet").to_pandas()
    for col, rate, bias, q in (
        ("north", 1.0, 1.0, q_gnss),
        ("east", 1.0, -2.0, q_gnss),
        ("psi", 10.0, np.radians(2.0), np.radians(q_compass_deg)),
    ):
        s = _samples(tab, rate)
        err = (s[f"{col}_m"] - s[col]).to_numpy()
        assert err[0] == pytest.approx(bias, abs=1e-12), col  # w(0) = 0: the bias alone
        steps = np.diff(err)
        n, sd = steps.size, q * np.sqrt(1.0 / rate)
        assert n == 400 * rate
        # the sample standard deviation of n normal steps: relative standard error 1 / sqrt(2 n)
        assert np.std(steps, ddof=1) == pytest.approx(sd, rel=5.0 / np.sqrt(2 * n)), col
        assert abs(steps.mean()) < 5.0 * sd / np.sqrt(n), col
    # without the walk the error is the bias at every instant
    d["sensors"]["gnss"]["random_walk"] = 0.0
    run(d, tmp_path / "flat", None, "s.toml")
    flat = _samples(pq.read_table(tmp_path / "flat" / "timeseries.parquet").to_pandas(), 1.0)
    np.testing.assert_allclose(flat["north_m"] - flat["north"], 1.0, atol=1e-9)


def _cs3_custom() -> dict[str, Any]:
    def azimuth(name: str, x: float, y: float, f_max: float) -> dict[str, Any]:
        return {"name": name, "kind": "azimuth", "x": x, "y": y, "f_min": 0.0, "f_max": f_max,
                "time_constant": 0.2, "rate_max_deg_s": 60.0}  # fmt: skip

    return {
        "kind": "dp",
        "run": {"duration": 300.0, "dt": 0.05, "control_dt": 0.1, "seed": 1},
        "vessel": {"model": "cybership3", "eta0": [0.5, -0.5, 10.0]},
        "thrusters": {
            "layout": "custom",
            "custom": [
                azimuth("t1", -0.789, -0.11, 21.9),
                azimuth("t2", -0.789, 0.11, 21.9),
                azimuth("t3", 0.636, 0.0, 10.0),
            ],
        },  # fmt: skip
        "controller": {"omega_n": [0.3, 0.3, 0.3]},
        "current": {"speed": 0.05, "direction_deg": 45.0},
        "output": {"plots": False, "csv": False},
    }


def test_custom_azimuth_sector_holds_the_angle(tmp_path: Path) -> None:
    # the bow azimuth of the CS3 layout turns through +-178 deg when free; in a sector of
    # [-30, 30] deg (radians in the run) it stays inside it and the vessel still keeps station
    import pyarrow.parquet as pq

    def alpha_deg(data: dict[str, Any], out: Path) -> Any:
        run(data, out, None, "cs3.toml")
        tab = pq.read_table(out / "timeseries.parquet")
        return np.degrees(tab.column("alpha_t3").to_numpy()), tab.column("north").to_numpy()

    free, _ = alpha_deg(_cs3_custom(), tmp_path / "free")
    assert free.max() > 90.0 and free.min() < -90.0
    d = _cs3_custom()
    d["thrusters"]["custom"][2].update(alpha_min_deg=-30.0, alpha_max_deg=30.0)
    held, north = alpha_deg(d, tmp_path / "held")
    assert held.min() >= -30.0 - 1e-9 and held.max() <= 30.0 + 1e-9
    assert held.max() > 29.0 or held.min() < -29.0  # the sector binds
    assert np.abs(north).max() < 1.0


@pytest.mark.parametrize(
    ("entry", "needle"),
    [
        ({"alpha_min_deg": 30.0, "alpha_max_deg": -30.0}, "alpha_min_deg <= alpha_max_deg (got 30.0 and -30.0)"),
        ({"alpha_min_deg": -30.0, "alpha_max_deg": 30.0, "alpha_deg": 90.0}, "alpha_deg within"),
        ({"kind": "tunnel", "alpha_deg": 90.0, "alpha_max_deg": 100.0}, "alpha_max_deg only for kind = 'azimuth'"),
    ],
)
def test_a_bad_azimuth_sector_names_the_degrees_field(tmp_path: Path, entry: dict[str, Any], needle: str) -> None:
    d = _cs3_custom()
    d["thrusters"]["custom"][2].update(entry)
    with pytest.raises(marine.ConfigError, match=r"thrusters\.custom\[2\]") as err:
        run(d, tmp_path, None, "cs3.toml")
    assert needle in str(err.value)
