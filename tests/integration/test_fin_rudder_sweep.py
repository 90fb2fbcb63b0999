"""Scenario kind ``fin_rudder``: sweep determinism, single-run replay, validation errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from marine import ConfigError, rolldamp
from marine.config import load_toml
from marine.runners import resolve_scenario, run_scenario
from marine.sweep import load_results, run_sweep
from marine.sweep.spec import expand, parse_sweep, run_seed

SHORT = """
kind = "fin_rudder"
title = "short fin/rudder sweep"

[run]
duration = 30.0
dt = 0.02
t_on = 10.0
seed = 3

[sea]
hs = 2.5
t1 = 7.5
encounter_deg = 45.0

[controller]
type = "mimo_smc"

[heading]
step_time = 20.0

[sweep]
n_runs = 8
root_seed = 11
batch_size = 3
keep_timeseries = [1]
timeseries_decimate = 5

[sweep.vary]
"sea.encounter_deg" = { dist = "grid", values = [45.0, 135.0] }
"controller.type" = { dist = "list", values = ["mimo_smc", "fin_pd", "open"] }
"sea.hs" = { dist = "uniform", low = 0.5, high = 3.0 }
"""


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    p = tmp_path / "fr.toml"
    p.write_text(SHORT)
    return p


def test_one_and_two_workers_give_identical_parquet_and_run_replays(scenario: Path, tmp_path: Path) -> None:
    run_sweep(scenario, tmp_path / "w1", workers=1, summarise=False)
    run_sweep(scenario, tmp_path / "w2", workers=2, batch_size=8, summarise=False)
    a, b = load_results(tmp_path / "w1"), load_results(tmp_path / "w2")
    assert a.num_rows == 8
    assert a.equals(b)  # bit-identical columns, whatever workers / batching
    for i in (2, 5):
        run_sweep(scenario, tmp_path / f"only{i}", only=[i])
        row = pq.read_table(tmp_path / f"only{i}" / "only.parquet")
        assert row.equals(a.slice(i, 1))
    # seeds are the engine's SplitMix64 seeds, grid is run i mod 2
    assert a.column("seed").to_pylist() == [run_seed(11, i) for i in range(8)]
    assert a.column("param.sea.encounter_deg").to_pylist() == [45.0, 135.0] * 4
    # the open-loop runs have no reduction (controlled run = reference run)
    ctl = a.column("param.controller.type").to_pylist()
    rsr = a.column("rsr_phi").to_numpy()
    for c, r in zip(ctl, rsr, strict=True):
        if c == "open":
            assert r == 0.0
    ts = pq.read_table(tmp_path / "w1" / "timeseries" / "run-000001.parquet")
    assert np.allclose(np.diff(ts.column("t").to_numpy()), 5 * 0.02, rtol=0, atol=1e-12)


def test_sweep_row_equals_the_direct_study_run(scenario: Path, tmp_path: Path) -> None:
    """Row i equals rolldamp.run_case of the same configuration (the non-sweep path)."""
    run_sweep(scenario, tmp_path / "o", only=[3], summarise=False)
    row = pq.read_table(tmp_path / "o" / "only.parquet").to_pylist()[0]
    data = load_toml(scenario)
    sweep, root = parse_sweep(data)
    spec = expand(sweep, root, [3])[0]
    cfg = rolldamp.StudyConfig(
        seas=((spec.params["sea.hs"], 7.5),),
        chis=(math.radians(spec.params["sea.encounter_deg"]),),
        h=0.02,
        duration=30.0,
        t_on=10.0,
        t_step=20.0,
        record_every=0,
    )
    law = rolldamp.LAWS.index(spec.params["controller.type"])
    c = rolldamp.run_case(cfg, 0, law, spec.seed)
    u = rolldamp.run_case(cfg, 0, 3, spec.seed)
    assert row["rms_phi"] == c["rms_phi"]
    assert row["rms_phi_open"] == u["rms_phi"]
    assert row["rsr_phi"] == pytest.approx(100.0 * (1.0 - c["rms_phi"] / u["rms_phi"]), rel=1e-15, abs=1e-12)
    assert row["max_rudder_angle"] == c["peak_u"][0]
    assert row["max_fin_force"] == c["peak_u"][1]


def test_marine_run_writes_series_and_summary(scenario: Path, tmp_path: Path) -> None:
    res = run_scenario(str(scenario), tmp_path / "run")
    ts = pq.read_table(tmp_path / "run" / "fin_rudder_timeseries.parquet")
    # 30 s at dt = 0.02, every 10th step recorded: 150 samples, t = 0, 0.2, ...
    assert ts.num_rows == 150
    phi = ts.column("phi").to_numpy()
    win = ts.column("t").to_numpy() >= 10.0
    # the recorded rms of roll over the window approximates the full-rate metric
    assert float(np.sqrt(np.mean(phi[win] ** 2))) == pytest.approx(res.summary["rms_phi"], rel=0.1)
    assert res.summary["rsr_phi"] > 0.0


@pytest.mark.parametrize(
    ("section", "key", "value", "field"),
    [
        ("sea", "hs", "-1.0", "sea.hs"),
        ("sea", "encounter_deg", "200.0", "sea.encounter_deg"),
        ("controller", "type", '"lqr"', "controller.type"),
        ("sea", "height", "1.0", "sea.height"),
        ("run", "t_on", "50.0", "run"),
    ],
)
def test_bad_definitions_name_the_field(tmp_path: Path, section: str, key: str, value: str, field: str) -> None:
    text = SHORT.replace(f"[{section}]\n", f"[{section}]\n{key} = {value}\n", 1)
    if key in {"hs", "encounter_deg", "type", "t_on"}:
        # replace the existing key instead of duplicating it
        lines = [ln for ln in SHORT.split("\n")]
        out, in_sec = [], False
        for ln in lines:
            if ln.startswith("["):
                in_sec = ln == f"[{section}]"
            if in_sec and ln.startswith(f"{key} ="):
                ln = f"{key} = {value}"
            out.append(ln)
        text = "\n".join(out)
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        run_scenario(str(p), tmp_path / "o")


@pytest.mark.parametrize("speed", ["1e-300", "0.5", "15.5"])
def test_speed_outside_the_model_range_is_refused(tmp_path: Path, speed: str) -> None:
    # below 1 m/s the U^2 rudder/fin lift leaves the designs without authority (finite, meaningless)
    p = tmp_path / "slow.toml"
    p.write_text(SHORT.replace("[sea]\n", f"[vessel]\nspeed = {speed}\n\n[sea]\n", 1))
    with pytest.raises(ConfigError, match=r"vessel\.speed"):
        run_scenario(str(p), tmp_path / "o")


@pytest.mark.parametrize(("hs", "encounter_deg"), [("2.5", "0.0"), ("2.5", "1e-300"), ("5e-324", "90.0")])
def test_a_sea_without_roll_excitation_is_refused(tmp_path: Path, hs: str, encounter_deg: str) -> None:
    # the roll RAO ~ sin(chi) vanishes in following seas, and the RMS roll target ~ hs |sin chi|
    # underflows beside them: no wave filter to tune, no roll reduction to measure (was the core's
    # "target_phi: expected a finite number > 0", a name the scenario does not have)
    p = tmp_path / "calm.toml"
    p.write_text(
        SHORT.replace("hs = 2.5\n", f"hs = {hs}\n").replace("encounter_deg = 45.0", f"encounter_deg = {encounter_deg}")
    )
    with pytest.raises(ConfigError, match=r"sea: expected hs and encounter_deg at which the sea excites roll .* 0 rad"):
        run_scenario(str(p), tmp_path / "o")
    # a sweep refuses such a drawn value before it writes anything
    p.write_text(
        SHORT.replace("values = [45.0, 135.0]", f"values = [45.0, {encounter_deg}]").replace(
            "hs = 2.5\n", f"hs = {hs}\n"
        )
    )
    if hs == "2.5":
        with pytest.raises(ConfigError, match=r"sweep run 1 .*sea: expected hs and encounter_deg"):
            run_sweep(p, tmp_path / "sw")
        assert not (tmp_path / "sw" / "batches").exists()
    # the next angles up are excited, as is the head sea (sin(pi) = 1.2e-16 in floating point)
    for ok in ("1e-100", "180.0"):
        p.write_text(SHORT.replace("encounter_deg = 45.0", f"encounter_deg = {ok}"))
        assert run_scenario(str(p), tmp_path / f"ok{ok}").summary["target_rms_phi"] > 0.0


def test_sweep_of_an_unknown_key_is_a_config_error(tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text(SHORT.replace('"sea.hs" = {', '"sea.wave_height" = {'))
    with pytest.raises(ConfigError, match=r"sea\.wave_height"):
        run_sweep(p, tmp_path / "o")


def test_bundled_sweep_scenario_validates() -> None:
    data = load_toml(resolve_scenario("fin_rudder_sweep"))
    from marine.fin_rudder import validate_scenario

    sweep, root = parse_sweep(data, validator=validate_scenario)
    assert sweep.n_runs == 96 and sweep.grid_size == 12 and root == 2013
