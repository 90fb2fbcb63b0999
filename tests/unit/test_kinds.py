"""The one registry of scenario kinds (``marine.kinds``): one metric implementation per kind.

Each bundled sweepable kind runs, on a short horizon, through ``marine run`` (with the seed a
sweep gives its run 0) and through a one-point ``marine sweep``: both must report the kind's
declared metrics with the same names and the same values, bit for bit.
"""

from __future__ import annotations

import ast
import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest

from marine import _core, dp_runner
from marine.kinds import KINDS, SWEEP_KINDS
from marine.runners import bundled_scenarios, run_scenario
from marine.sweep import run_sweep

PKG = Path(__file__).resolve().parents[2] / "python" / "marine"

_MASK = (1 << 64) - 1


def splitmix64_output(state: int, n: int) -> int:
    """Output ``n`` (0-based) of Vigna's SplitMix64 generator started at ``state``, written from
    its definition: the state advances by the golden gamma, then the finaliser mixes it."""
    for _ in range(n + 1):
        state = (state + 0x9E3779B97F4A7C15) & _MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return z ^ (z >> 31)


def _load(name: str) -> dict[str, Any]:
    with bundled_scenarios()[name].open("rb") as f:
        return tomllib.load(f)


def _short(name: str) -> dict[str, Any]:
    """A bundled scenario of each sweepable kind, on a short horizon, without its [sweep]."""
    d = copy.deepcopy(_load(name))
    d.pop("sweep", None)
    kind = d["kind"]
    if kind == "dp":
        d["run"].update(duration=120.0)
        d["output"] = {"parquet": True, "csv": False, "plots": False}
    elif kind == "dp_study":
        d["study"].update(duration=30.0)
    elif kind == "fin_rudder":
        d["run"].update(duration=40.0, dt=0.01, t_on=10.0, decimate=10)
        d["heading"]["step_time"] = 20.0
    elif kind == "autopilot":
        d["run"].update(duration=120.0, t_metrics=60.0)
        d["zigzag"].update(tests_deg=[[10.0, 10.0]], duration=60.0)
    elif kind == "fdi_campaign":
        # one loss of a main propeller and one of an azimuth (both isolation shares defined), one
        # fault-free run, two calibration runs; 400 s with the onset in [200, 250] s
        d["run"].update(duration=400.0)
        d["faults"].update(thrusters=[0, 4], stall_fractions=[], t_fault_max=250.0, n_seeds=1, n_fault_free=1)
        d["fdi"].update(n_calibration=2)
    elif kind == "hydro":
        d["run"].update(duration=20.0)
        d["wave"].update(n_components=30)
        # the bundled database by its absolute path (the scenario file moves to tmp)
        d["vessel"]["hydro"] = str(PKG / "data" / "hydro" / "box_barge.nc")
    return d


def _toml(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return "{" + ", ".join(f'"{k}" = {_toml(x)}' for k, x in v.items()) + "}"


def _write(data: dict[str, Any], path: Path) -> Path:
    # every table inline: one key per line at the top level is valid TOML for any nesting
    path.write_text("\n".join(f'"{k}" = {_toml(v)}' for k, v in data.items()) + "\n", encoding="utf-8")
    return path


BASES = {
    "dp": "dp_supply_station_keeping",
    "dp_study": "dp_cs3",
    "fin_rudder": "fin_rudder_sweep",
    "capability": "capability_osv",
    "autopilot": "autopilot_naval_course_keeping",
    "fdi_campaign": "fdi_campaign",
    "hydro": "hydro_barge_sweep",
}


def test_every_kind_is_registered_once_with_its_parts() -> None:
    assert set(KINDS) == {
        "dp",
        "dp_study",
        "waves",
        "fin_rudder",
        "capability",
        "autopilot",
        "fdi_campaign",
        "hydro",
    }
    assert set(SWEEP_KINDS) == set(BASES) == set(KINDS) - {"waves"}
    for name, k in KINDS.items():
        assert k.name == name
        assert k.scenario.model_fields["kind"].annotation.__args__ == (name,)  # type: ignore[union-attr]
        names = k.metric_names
        assert len(set(names)) == len(names) > 0
        for m in k.metrics:
            # degrees only at the edges, in names ending _deg (STYLE); every metric has a unit
            assert (m.unit == "deg") == m.name.endswith("_deg"), m
            assert m.unit and m.description


def test_dp_metrics_are_the_core_ones() -> None:
    assert KINDS["dp"].metric_names == tuple(_core.sim.DP_METRIC_NAMES) == dp_runner.SWEEP_METRICS


def test_no_registry_loads_modules_by_string() -> None:
    # the kind registry is plain imports; runner modules do not import the registry back
    for rel in ("runners.py", "sweep/engine.py", "kinds/__init__.py"):
        tree = ast.parse((PKG / rel).read_text(encoding="utf-8"))
        imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert "importlib" not in imported, rel
    runners = (
        "dp_runner.py",
        "dp_study.py",
        "waves_runner.py",
        "fin_rudder.py",
        "autopilot.py",
        "capability/sweep.py",
        "fdi_runner.py",
        "hydro/runner.py",
    )
    for rel in runners:
        tree = ast.parse((PKG / rel).read_text(encoding="utf-8"))
        mods = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        mods |= {f"{n.module}.{a.name}" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}
        assert not {m for m in mods if m.startswith(("marine.kinds", "marine.runners", "marine.sweep"))}, rel


def _root_with_small_seed() -> tuple[int, int]:
    """A root seed whose run 0 seed fits every kind's [run].seed range (< 2**63)."""
    for root in range(1, 64):
        s = splitmix64_output(root, 0)
        if s < 2**63:
            return root, s
    raise AssertionError("no root seed in 1..63 gives a run-0 seed below 2**63")


@pytest.mark.parametrize("kind", sorted(BASES))
def test_run_and_one_point_sweep_report_the_same_metrics(kind: str, tmp_path: Path) -> None:
    k = SWEEP_KINDS[kind]
    root, seed = _root_with_small_seed()
    data = _short(BASES[kind])
    data["sweep"] = {"n_runs": 1, "root_seed": root, "batch_size": 1}
    path = _write(data, tmp_path / f"{kind}.toml")

    run = run_scenario(str(path), tmp_path / "run", seed=seed)
    sweep = run_sweep(path, tmp_path / "sweep", workers=1, summarise=False)
    table = pq.read_table(sweep.files[0])

    declared = [m for m in k.metrics if not m.optional or m.name in run.summary]
    names = [m.name for m in declared]
    # marine run: the metrics first, in declaration order, then only run-only numbers
    assert list(run.summary)[: len(names)] == names
    extras = list(run.summary)[len(names) :]
    assert not extras or k.run_extras, extras
    assert not set(extras) & set(k.metric_names)
    # marine sweep: run index, seed (the core's rule), then exactly the same metrics
    assert table.column_names == ["run", "seed", *names]
    assert table.column("seed").to_pylist() == [seed]
    row = {n: table.column(n).to_pylist()[0] for n in names}
    for n in names:
        a, b = run.summary[n], row[n]
        assert math.isfinite(a) and a.hex() == b.hex(), (n, a, b)


def test_waves_run_reports_its_declared_metrics(tmp_path: Path) -> None:
    d = _load("sea_state_rough")
    d["run"].update(duration=120.0, dt=0.5, control_dt=0.5)
    d["wave"].update(n_components=32, repetition="ignore")
    d["wave"].pop("spreading", None)
    run = run_scenario(str(_write(d, tmp_path / "w.toml")), tmp_path / "out")
    k = KINDS["waves"]
    present = [m.name for m in k.metrics if not m.optional or m.name in run.summary]
    assert sorted(run.summary) == sorted(present)
    assert "tz_record" in run.summary  # 120 s of a 1800 s sea has up-crossings


def test_sweep_of_a_kind_without_sweeps_names_the_sweepable_ones(tmp_path: Path) -> None:
    d = _load("sea_state_rough")
    d["sweep"] = {"n_runs": 1}
    from marine import ConfigError

    with pytest.raises(ConfigError) as exc:
        run_sweep(_write(d, tmp_path / "w.toml"), tmp_path / "out")
    assert str(exc.value) == f"kind: expected a kind that supports sweeps {sorted(SWEEP_KINDS)}, got 'waves'"


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_validation_error_names_the_scenario_file(kind: str, tmp_path: Path) -> None:
    """``marine validate`` / ``marine run`` of any kind: the message starts with the file, then the key."""
    from marine import ConfigError
    from marine.runners import check_scenario

    path = _write({"kind": kind, "not_a_section": 1}, tmp_path / f"{kind}_bad.toml")
    with pytest.raises(ConfigError) as exc:
        check_scenario(str(path))
    lines = str(exc.value).splitlines()
    assert lines[0] == f"invalid scenario {path}:"
    assert any(line.startswith("not_a_section:") for line in lines[1:])


@pytest.mark.parametrize("exclude_none", [True, False])
def test_every_bundled_scenario_survives_a_model_dump_round_trip(exclude_none: bool) -> None:
    # validation is idempotent: a validated model written out (defaults included) validates back to
    # an equal model; a check that counted keys the file gives refused the defaults written out
    # (system.qp_solver of the dp_study and fault-campaign files)
    from marine.config import load_toml

    for name, path in sorted(bundled_scenarios().items()):
        data = load_toml(path)
        data.pop("sweep", None)
        kind = KINDS[data["kind"]]
        model = kind.validate(data, str(path))
        again = kind.validate(model.model_dump(exclude_none=exclude_none), str(path))
        assert again == model, name
