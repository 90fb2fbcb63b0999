"""End-to-end: the ``autopilot`` scenario kind (``marine run`` and ``marine sweep``)."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from marine import ConfigError, autopilot
from marine.kinds import KINDS, SWEEP_KINDS
from marine.runners import bundled_scenarios, run_scenario
from marine.sweep.engine import load_results, run_sweep

SHORT = """
kind = "autopilot"
title = "short"
[run]
duration = 500.0
dt = 0.05
t_metrics = 250.0
seed = 3
decimate = 10
[course]
changes_deg = [[50.0, 20.0]]
[zigzag]
tests_deg = [[10.0, 10.0]]
duration = 250.0
[sweep]
n_runs = 4
root_seed = 5
batch_size = 2
keep_timeseries = [1]
timeseries_decimate = 20
[sweep.vary]
"filter.type" = { dist = "list", values = ["none", "ekf"] }
"""


def test_kind_is_registered_and_bundled() -> None:
    assert KINDS["autopilot"].run is autopilot.run
    assert SWEEP_KINDS["autopilot"].run_batch is autopilot.run_batch
    assert "autopilot_naval_course_keeping" in bundled_scenarios()


def test_run_writes_tables_plots_and_zigzag(tmp_path: Path) -> None:
    p = tmp_path / "a.toml"
    p.write_text(SHORT)
    res = run_scenario(str(p), tmp_path / "out")
    names = {f.name for f in res.files}
    assert {
        "autopilot_timeseries.parquet",
        "zigzag.parquet",
        "autopilot_heading.png",
        "zigzag.png",
        "summary.md",
    } <= names
    ts = pq.read_table(tmp_path / "out" / "autopilot_timeseries.parquet")
    assert ts.num_rows == 500.0 / 0.05 / 10 + 1
    # the course change is executed: heading near 20 deg at the end
    assert abs(math.degrees(ts.column("psi").to_numpy()[-1]) - 20.0) < 1.0
    s = res.summary
    assert s["zigzag_10/10_overshoot1_deg"] > 0 and s["zigzag_10/10_period"] > 0
    md = (tmp_path / "out" / "summary.md").read_text()
    assert "| ekf |" in md and "| none |" in md and "Zig-zag" in md


def test_sweep_runs_in_rust_and_is_worker_independent(tmp_path: Path) -> None:
    p = tmp_path / "a.toml"
    p.write_text(SHORT)
    run_sweep(p, tmp_path / "w1", workers=1, summarise=False)
    run_sweep(p, tmp_path / "w2", workers=2, batch_size=4, summarise=False)
    a, b = load_results(tmp_path / "w1"), load_results(tmp_path / "w2")
    assert a.num_rows == 4 and a.equals(b)
    filt = a.column("param.filter.type").to_pylist()
    rate = a.column("rms_rudder_rate").to_numpy()
    # the EKF removes most of the wave-frequency rudder activity
    for f, r in zip(filt, rate, strict=True):
        if f == "ekf":
            assert r < 0.5 * max(rate)


def test_bad_key_is_a_config_error(tmp_path: Path) -> None:
    p = tmp_path / "a.toml"
    p.write_text(SHORT.replace("seed = 3", "seed = 3\nbogus = 1"))
    with pytest.raises(ConfigError, match="bogus"):
        run_scenario(str(p), tmp_path / "out")


@pytest.mark.parametrize(
    ("section", "needle"),
    [
        ("[vessel]\nnomoto_k = 0.2", "vessel: expected nomoto_k only with model = 'nomoto' (got 'naval')"),
        ("[controller]\nk_sigma = 0.01", "controller: expected k_sigma only with type = 'smc' (got 'pid')"),
        ('[controller]\ntype = "smc"\nw_n = 0.2', "controller: expected w_n only with type = 'pid' (got 'smc')"),
    ],
)
def test_options_of_the_plant_or_controller_not_chosen_are_refused(tmp_path: Path, section: str, needle: str) -> None:
    # the naval vessel's Nomoto model is identified from its hull, and one controller runs: the
    # other's gains would be ignored (the wave filters' options all act: marine run compares them)
    p = tmp_path / "a.toml"
    p.write_text(SHORT.replace("[course]", section + "\n[course]"))
    with pytest.raises(ConfigError) as err:
        run_scenario(str(p), tmp_path / "out")
    assert needle in str(err.value)
    assert not (tmp_path / "out").exists()
