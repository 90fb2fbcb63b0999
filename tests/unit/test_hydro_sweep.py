"""Sweeps of kind ``hydro`` (issue 18): ``marine sweep`` on the bundled ``hydro_barge_sweep``.

Properties checked: the table is bit-identical for one and two workers and any batching (a run
depends only on its scenario and seed); a resumed sweep recomputes a lost batch to the same
bytes; a row equals ``marine run`` of the same values and seed; the metric columns are the kind's
declared metrics (names with units), and the motion statistics of a row are those of its kept
time series (numpy on the recorded samples).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from marine.hydro import runner
from marine.kinds import KINDS
from marine.runners import resolve_scenario
from marine.sweep.engine import load_results, run_sweep
from marine.sweep.spec import apply_overrides, expand, parse_sweep

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))


@pytest.fixture(scope="module")
def scenario(tmp_path_factory: pytest.TempPathFactory) -> Path:
    text = resolve_scenario("hydro_barge_sweep").read_text(encoding="utf-8")
    for a, b in (
        ('hydro = "../data/hydro/box_barge.nc"', f'hydro = "{BARGE.as_posix()}"'),
        ("duration = 300.0", "duration = 40.0"),
        ("n_runs = 8", "n_runs = 4"),
        ("batch_size = 4", "batch_size = 2"),
        ("n_components = 100", "n_components = 40"),
    ):
        assert a in text, a
        text = text.replace(a, b)
    p = tmp_path_factory.mktemp("hydro_sweep") / "sweep.toml"
    p.write_text(text, encoding="utf-8")
    return p


@pytest.fixture(scope="module")
def reference(scenario: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("hydro_sweep_w1") / "w1"
    run_sweep(scenario, out, workers=1, summarise=False)
    return out


def test_kind_hydro_sweeps_with_declared_metrics() -> None:
    kind = KINDS["hydro"]
    assert kind.run_batch is not None
    assert all(m.unit for m in kind.metrics)


def test_one_and_two_workers_are_bit_identical(scenario: Path, reference: Path, tmp_path: Path) -> None:
    run_sweep(scenario, tmp_path / "w2", workers=2, batch_size=1, summarise=False)
    a, b = load_results(reference), load_results(tmp_path / "w2")
    assert a.num_rows == 4
    assert a.equals(b)
    names = [m.name for m in runner.METRICS]
    assert [c for c in a.column_names if c in names] == names


def test_a_resumed_sweep_recomputes_a_lost_batch_to_the_same_table(
    scenario: Path, reference: Path, tmp_path: Path
) -> None:
    import shutil

    out = tmp_path / "r"
    shutil.copytree(reference, out)
    batches = sorted((out / "batches").glob("*.parquet"))
    assert len(batches) == 2
    batches[1].unlink()
    run_sweep(scenario, out, resume=True, summarise=False)
    assert load_results(out).equals(load_results(reference))


def test_a_row_is_the_run_of_the_same_values_and_its_series(scenario: Path, reference: Path, tmp_path: Path) -> None:
    from marine.config import load_toml

    table = load_results(reference).to_pylist()
    data = load_toml(scenario)
    sweep, root = parse_sweep(data)
    spec = expand(sweep, root, [0])[0]
    base = {k: v for k, v in data.items() if k != "sweep"}
    sc = runner.validate_scenario(apply_overrides(base, spec.params, create=True))
    res = runner.run(sc, tmp_path / "run0", spec.seed, str(scenario))
    row = table[0]
    names = [m.name for m in runner.METRICS]
    assert list(res.summary) == names  # long-crested with drift: the optional ones too
    for n in names:
        assert row[n] == res.summary[n], n
    # the kept series (every 2nd output row): its statistics bracket the row's full-rate ones
    ts = pq.read_table(reference / "timeseries" / "run-000000.parquet")
    full = pq.read_table(tmp_path / "run0" / "timeseries.parquet")
    np.testing.assert_array_equal(ts.column("z").to_numpy(), full.column("z").to_numpy()[::2])
    z = full.column("z").to_numpy()
    assert row["std_heave"] == pytest.approx(float(np.std(z)), rel=1e-12)


def test_a_bundled_database_by_name_resolves_from_any_scenario_folder(tmp_path: Path) -> None:
    # `hydro = "box_barge"` names the bundled database; a sweep (which joins relative paths to the
    # scenario's folder) and `marine run` must keep that name, while a file of that name beside the
    # scenario wins over the bundled one
    from marine.hydro.vessel import hydro_path, load_hydro
    from marine.sweep.spec import resolve_file_keys

    scenario = tmp_path / "s.toml"
    got = resolve_file_keys({"vessel": {"hydro": "box_barge"}}, scenario)["vessel"]["hydro"]
    assert got == "box_barge"
    tol = 0.2  # the barge's B couplings are asymmetric by up to 15 % (as in its bundled scenarios)
    assert np.array_equal(
        np.asarray(load_hydro(got, symmetry_tol=tol).omega), np.asarray(load_hydro(BARGE, symmetry_tol=tol).omega)
    )
    local = tmp_path / "box_barge.nc"
    local.write_bytes(BARGE.read_bytes())
    assert hydro_path("box_barge.nc", scenario) == local
    assert resolve_file_keys({"vessel": {"hydro": "rel/x.nc"}}, scenario)["vessel"]["hydro"] == str(
        tmp_path / "rel" / "x.nc"
    )
