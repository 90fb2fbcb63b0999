"""Scenario kind ``dp`` as a sweep: determinism, single-run replay against the direct simulation
(metrics recomputed here with numpy), validation errors naming the field."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from marine import ConfigError, dp_runner
from marine.config import load_toml
from marine.sweep import load_results, run_sweep
from marine.sweep.spec import apply_overrides, expand, parse_sweep, run_seed

SHORT = """
kind = "dp"
title = "short dp sweep"

[run]
duration = 300.0
dt = 0.1
control_dt = 0.5
seed = 3
decimate = 2

[vessel]
model = "supply"
eta0 = [3.0, -2.0, 4.0]

[current]
speed = 0.3
direction_deg = 30.0

[wind]
speed = 10.0
direction_deg = 200.0
coefficients = "blendermann"

[bias]
noise = [500.0, 500.0, 5000.0]

[wave_motion]
sigma_north = 0.8
sigma_east = 0.8
sigma_yaw_deg = 0.5

[output]
plots = false

[sweep]
n_runs = 6
root_seed = 21
batch_size = 4
keep_timeseries = [2]
timeseries_decimate = 3

[sweep.vary]
"wind.direction_deg" = { dist = "grid", values = [0.0, 90.0, 200.0] }
"wind.speed" = { dist = "uniform", low = 4.0, high = 16.0 }
"""


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    p = tmp_path / "dp.toml"
    p.write_text(SHORT)
    return p


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * a))


def _trapz_mean_square(t: np.ndarray, e: np.ndarray) -> float:
    return float(np.sum(0.5 * (e[1:] ** 2 + e[:-1] ** 2) * np.diff(t)) / (t[-1] - t[0]))


def test_one_and_two_workers_identical_and_rows_replay(scenario: Path, tmp_path: Path) -> None:
    run_sweep(scenario, tmp_path / "w1", workers=1, summarise=False)
    run_sweep(scenario, tmp_path / "w2", workers=2, batch_size=6, summarise=False)
    a, b = load_results(tmp_path / "w1"), load_results(tmp_path / "w2")
    assert a.num_rows == 6
    assert a.equals(b)  # bitwise, whatever workers and batching
    assert a.column("seed").to_pylist() == [run_seed(21, i) for i in range(6)]
    run_sweep(scenario, tmp_path / "only4", only=[4])
    assert pq.read_table(tmp_path / "only4" / "only.parquet").equals(a.slice(4, 1))
    ts = pq.read_table(tmp_path / "w1" / "timeseries" / "run-000002.parquet")
    # recorded every 2nd step, returned every 3rd row: 0.6 s apart
    assert np.allclose(np.diff(ts.column("t").to_numpy()), 0.6, rtol=0, atol=1e-9)


def test_row_equals_metrics_of_the_direct_simulation(scenario: Path, tmp_path: Path) -> None:
    """Row i = numpy metrics of ``dp_runner.build`` (the ``marine run`` path) with run i's values."""
    run_sweep(scenario, tmp_path / "o", only=[1], summarise=False)
    row = pq.read_table(tmp_path / "o" / "only.parquet").to_pylist()[0]
    data = load_toml(scenario)
    sweep, root = parse_sweep(data)
    spec = expand(sweep, root, [1])[0]
    base = {k: v for k, v in data.items() if k != "sweep"}
    sc = dp_runner.validate_scenario(apply_overrides(base, spec.params, create=True))
    res = dp_runner.build(sc, spec.seed)
    t = res.t
    sel = t >= dp_runner.metric_window_start(sc)
    en = (res["north_ref"] - res["north"])[sel]
    ee = (res["east_ref"] - res["east"])[sel]
    ep = _wrap(res["psi_ref"] - res["psi"])[sel]
    ts = t[sel]
    tol = {"rel": 1e-12, "abs": 1e-15}
    assert row["ise_north"] == pytest.approx(_trapz_mean_square(ts, en), **tol)
    assert row["ise_east"] == pytest.approx(_trapz_mean_square(ts, ee), **tol)
    assert row["ise_psi"] == pytest.approx(_trapz_mean_square(ts, ep), **tol)
    assert row["rms_north"] == pytest.approx(float(np.sqrt(np.mean(en**2))), **tol)
    assert row["rms_psi"] == pytest.approx(float(np.sqrt(np.mean(ep**2))), **tol)
    assert row["max_excursion"] == pytest.approx(float(np.max(np.hypot(en, ee))), **tol)
    assert row["max_heading_error"] == pytest.approx(float(np.max(np.abs(ep))), **tol)
    f = np.stack([res[n][sel] for n in res.names if n.startswith("f_") and not n.startswith("f_cmd_")])
    assert row["rms_thrust"] == pytest.approx(float(np.sqrt(np.mean(f**2))), **tol)
    assert 0.0 < row["max_thrust_ratio"] <= 1.0 + 1e-12  # delivered thrust never beyond its rating


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (
            (
                '"wind.speed" = { dist = "uniform", low = 4.0, high = 16.0 }',
                '"wind.sped" = { dist = "list", values = [1.0] }',
            ),
            "wind.sped",
        ),
        (("low = 4.0, high = 16.0", "low = 16.0, high = 4.0"), "low < high"),
        (("n_runs = 6", "n_runs = 0"), "sweep.n_runs"),
        (
            (
                '"wind.speed" = { dist = "uniform", low = 4.0, high = 16.0 }',
                '"run.dt" = { dist = "list", values = [-0.1] }',
            ),
            "run.dt",
        ),
    ],
)
def test_bad_definitions_name_the_field(tmp_path: Path, edit: tuple[str, str], field: str) -> None:
    p = tmp_path / "bad.toml"
    p.write_text(SHORT.replace(*edit))
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        run_sweep(p, tmp_path / "out", workers=1, summarise=False)


def test_an_option_left_unused_by_a_varied_choice_is_accepted_in_the_runs(tmp_path: Path) -> None:
    # the file is checked strictly (filter_time_constant with feedback = "state" is refused), but a
    # sweep that varies the feedback runs the file's filter_time_constant in its "measured" runs and
    # leaves it unused in its "state" runs, which therefore equal the same runs without it
    base = SHORT.replace("[output]", '[controller]\nfeedback = "measured"\nfilter_time_constant = 5.0\n\n[output]')
    swept = base.replace(
        '"wind.speed" = { dist = "uniform", low = 4.0, high = 16.0 }',
        '"controller.feedback" = { dist = "grid", values = ["state", "measured"] }',
    )
    p = tmp_path / "fb.toml"
    p.write_text(swept)
    run_sweep(p, tmp_path / "o", workers=1, summarise=False)
    rows = load_results(tmp_path / "o").to_pandas().sort_values("run")
    assert set(rows["param.controller.feedback"]) == {"state", "measured"}
    # the "state" runs equal the same runs of a file without the option (and with feedback = "state")
    plain = swept.replace('feedback = "measured"\nfilter_time_constant = 5.0\n', "")
    (tmp_path / "plain.toml").write_text(plain)
    run_sweep(tmp_path / "plain.toml", tmp_path / "p", workers=1, summarise=False)
    ref = load_results(tmp_path / "p").to_pandas().sort_values("run")
    state = rows["param.controller.feedback"].to_numpy() == "state"
    assert state.any() and (~state).any()
    metrics = [c for c in rows.columns if c.startswith(("rms_", "max_", "ise_"))]
    assert metrics
    for m in metrics:
        np.testing.assert_array_equal(rows[m].to_numpy()[state], ref[m].to_numpy()[state], err_msg=m)
    # and the "measured" runs use it (5 s instead of the default 10 s)
    assert not np.array_equal(rows["rms_north"].to_numpy()[~state], ref["rms_north"].to_numpy()[~state])
    # the file alone, with feedback = "state", is refused
    strict = base.replace('feedback = "measured"', 'feedback = "state"')
    (tmp_path / "strict.toml").write_text(strict)
    with pytest.raises(ConfigError, match=r"filter_time_constant only with feedback = 'measured'"):
        run_sweep(tmp_path / "strict.toml", tmp_path / "s", workers=1, summarise=False)
