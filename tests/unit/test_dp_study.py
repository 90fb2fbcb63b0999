"""Scenario kind ``dp_study``: the thesis DP configurations as files (issue 15 step 5)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from marine import _core
from marine.config import load_toml
from marine.dp_study import simulate, validate_scenario
from marine.errors import ConfigError
from marine.runners import check_scenario, resolve_scenario, run_scenario


def test_marine_run_of_the_bundled_cs3_scenario_is_the_old_run_cs3_case_bit_for_bit(tmp_path: Path) -> None:
    # the file states case 2, DTVSC, seed 3, 2000 s with the default (issue 6) DP system
    res = run_scenario("dp_cs3", tmp_path / "out")
    got = pq.read_table(res.out / "timeseries.parquet").to_pydict()
    names, data = _core.studies.run_cs3_case(2, "dtvsc", 3)
    assert list(got) == names
    for j, n in enumerate(names):
        col = np.asarray(got[n], dtype=np.float64)
        assert np.array_equal(col, data[:, j], equal_nan=True), n
    # the final pose of docs/decisions/architecture.md (after the rho_air fix)
    last = {n: float(got[n][-1]) for n in ("north", "east", "psi")}
    assert last == {"north": 10.014973505422597, "east": 9.98813084641897, "psi": 0.34332260672334786}


def test_the_thesis_scenario_is_the_thesis_preset_and_its_unset_keys_follow_it() -> None:
    # dp_cs3_thesis states case 3, DTVSC, seed 1 with the preset's own estimator/allocation/step
    data = load_toml(resolve_scenario("dp_cs3_thesis"))
    data["study"]["duration"] = 60.0
    tr = simulate(validate_scenario(data))
    names, ref = _core.studies.run_cs3_case(3, "dtvsc", 1, duration=60.0, setting="thesis")
    assert np.array_equal(np.column_stack([tr[n] for n in names]), ref, equal_nan=True)
    # a file that sets only the setting gets the preset (state feedback), not the kind's "ekf" default
    bare = {"kind": "dp_study", "study": {"case": 3, "seed": 1, "duration": 60.0}, "system": {"setting": "thesis"}}
    tr2 = simulate(validate_scenario(bare))
    assert np.array_equal(np.column_stack([tr2[n] for n in names]), ref, equal_nan=True)
    # the state feedback shows in the log: the controller's estimate is the true LF pose
    # (every row but the last, which the engine writes after the last control sample)
    assert np.array_equal(tr["ctrl_north_hat"][:-1], tr["north"][:-1])
    # reversible thrusters (eq 4.71 f = B^T t): the start-up already commands reverse thrust
    assert min(tr["f_aft_port"].min(), tr["f_aft_starboard"].min(), tr["f_fore"].min()) < 0.0
    with pytest.raises(ConfigError, match="setting"):
        _core.studies.run_cs3_case(3, "dtvsc", 1, duration=10.0, setting="paper")


def test_the_system_is_switchable_in_the_file() -> None:
    data = load_toml(resolve_scenario("dp_cs3"))
    d = copy.deepcopy(data)
    d["study"]["duration"] = 50.0
    d["system"].update(estimator="state", allocation="pinv", control_dt=0.5, law="pid")
    tr = simulate(validate_scenario(d))
    names, ref = _core.studies.run_cs3_case(
        2, "pid", 3, estimator="state", allocation="pinv", duration=50.0, control_dt=0.5
    )
    assert np.array_equal(np.column_stack([tr[n] for n in names]), ref, equal_nan=True)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"study": {"vessel": "supply"}, "system": {"allocation": "dynamic", "control_dt": 0.2}}, "system.allocation"),
        ({"study": {"vessel": "osv"}, "system": {"allocation": "pinv", "control_dt": 0.1}}, "system.control_dt"),
        ({"system": {"estimator": "kalman"}}, "system.estimator"),
        ({"study": {"case": 4}}, "study.case"),
    ],
)
def test_an_invalid_combination_is_a_one_line_config_error(change: dict[str, dict[str, object]], field: str) -> None:
    data = load_toml(resolve_scenario("dp_cs3"))
    if "vessel" in change.get("study", {}):
        del data["system"]
    for k, v in change.items():
        data.setdefault(k, {}).update(v)
    with pytest.raises(ConfigError) as e:
        validate_scenario(data)
    msg = str(e.value)
    assert field in msg and "\n" not in msg.strip(), msg


def test_marine_validate_checks_the_combination(tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text('kind = "dp_study"\n[study]\nvessel = "supply"\n[system]\nallocation = "qp"\ncontrol_dt = 0.2\n')
    with pytest.raises(ConfigError, match="system.allocation"):
        check_scenario(str(p))
    for name in ("dp_cs3", "dp_supply_fullscale", "dp_osv_fullscale"):
        assert check_scenario(name) == "dp_study"


def test_marine_sweep_runs_the_cs3_file_with_switched_laws(tmp_path: Path) -> None:
    from marine.sweep.engine import load_results, run_sweep

    p = tmp_path / "cs3_sweep.toml"
    p.write_text(
        resolve_scenario("dp_cs3").read_text().replace("duration = 2000.0", "duration = 60.0")
        + "\n[sweep]\nn_runs = 2\nroot_seed = 5\nbatch_size = 2\n\n[sweep.vary]\n"
        + '"system.law" = { dist = "grid", values = ["dtvsc", "pid"] }\n'
    )
    res = run_sweep(p, tmp_path / "sweep", summarise=False)
    assert res.n_runs == 2
    table = load_results(res.out)
    assert table.num_rows == 2 and {"ise_north", "max_excursion"} <= set(table.column_names)
    # each run is the file with its law switched: the core's own run of that law and seed
    for row in table.to_pylist():
        names, data = _core.studies.run_cs3_case(2, row["param.system.law"], row["seed"], duration=60.0)
        last = data[-1]
        assert row["final_error_north"] == last[names.index("north_ref")] - last[names.index("north")]


@pytest.mark.parametrize(
    ("name", "change", "needle"),
    [
        ("dp_supply_fullscale", {"study": {"case": 2}}, "<root>: expected study.case only with vessel = 'cybership3'"),
        (
            "dp_supply_fullscale",
            {"sea": {"free_azimuths": True}},
            "<root>: expected sea.free_azimuths only with vessel = 'osv'",
        ),
        ("dp_osv_fullscale", {"sea": {"free_azimuths": True}}, None),
    ],
)
def test_options_of_the_other_studies_are_refused(
    name: str, change: dict[str, dict[str, object]], needle: str | None
) -> None:
    # the Ch. 5 case numbers belong to the CyberShip 3 study, the rotating azimuths to the osv's
    # (the supply vessel's are fixed, Table 4.1): elsewhere they would be ignored
    data = load_toml(resolve_scenario(name))
    for k, v in change.items():
        data.setdefault(k, {}).update(v)
    if needle is None:
        assert validate_scenario(data).sea is not None
        return
    with pytest.raises(ConfigError) as e:
        validate_scenario(data)
    assert needle in str(e.value)
