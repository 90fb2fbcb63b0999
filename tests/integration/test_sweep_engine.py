"""Sweep engine: determinism across workers and executors, single-run reproduction, resume, worker loss."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import marine
from marine.sweep import load_results, run_sweep

SCENARIO = """
kind = "capability"
title = "sweep test vessel"

[vessel]
length = 50.0
beam = 12.0
draft = 4.0
frontal_wind_area = 100.0
lateral_wind_area = 400.0

[[thrusters]]
name = "bow"
kind = "tunnel"
x = 20.0
y = 0.0
f_max = 8e4

[[thrusters]]
name = "aft p"
kind = "azimuth"
x = -22.0
y = -4.0
f_max = 1.5e5

[[thrusters]]
name = "aft s"
kind = "azimuth"
x = -22.0
y = 4.0
f_max = 1.5e5

[analysis]
direction_step_deg = 45.0
tolerance = 1e-3

[sweep]
n_runs = 12
root_seed = 11
batch_size = 3

[sweep.vary]
"thrusters.0.f_max" = { dist = "grid", values = [5e4, 1e5] }
"thrusters.1.f_max" = { dist = "uniform", low = 1e5, high = 2e5 }
"environment.dynamic_allowance" = { dist = "loguniform", low = 0.01, high = 0.3 }
"""


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    p = tmp_path / "cap_sweep.toml"
    p.write_text(SCENARIO)
    return p


def table(out: Path) -> pa.Table:
    return load_results(out).replace_schema_metadata(None)


def test_same_results_with_one_or_two_workers_and_single_run_replay(scenario: Path, tmp_path: Path) -> None:
    r1 = run_sweep(scenario, tmp_path / "w1", workers=1)
    r2 = run_sweep(str(scenario), str(tmp_path / "w2"), workers=2, batch_size=5)  # str paths as well
    assert r1.n_runs == 12 and r1.n_batches == 4 and r2.n_batches == 3
    assert r2.out == tmp_path / "w2" and (tmp_path / "w2" / "summary.md").exists()
    t1, t2 = table(tmp_path / "w1"), load_results(str(tmp_path / "w2")).replace_schema_metadata(None)
    assert t1.num_rows == 12 and t1.equals(t2)  # bitwise equal metrics, independent of batching/threads
    assert t1.column("run").to_pylist() == list(range(12))
    # re-running one run alone reproduces its row
    run_sweep(scenario, tmp_path / "only", only=[7])
    alone = pq.read_table(tmp_path / "only" / "only.parquet").replace_schema_metadata(None)
    assert alone.equals(t1.slice(7, 1))
    # metadata records the scenario, seed and version
    meta = pq.read_schema(next((tmp_path / "w1" / "batches").glob("*.parquet"))).metadata
    assert meta[b"marine.root_seed"] == b"11" and meta[b"marine.version"] == marine.__version__.encode()
    assert b"[sweep]" in meta[b"marine.scenario"]
    for f in ("summary.csv", "summary.md", "histograms.png", "scatter.png", "sensitivity.png"):
        assert (tmp_path / "w1" / f).exists(), f


def test_crash_then_resume_loses_no_finished_batch(scenario: Path, tmp_path: Path) -> None:
    out = tmp_path / "crash"

    def crash_after_two_batches(done: int, total: int) -> None:
        if done >= 6:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(scenario, out, progress=crash_after_two_batches)
    assert len(list((out / "batches").glob("batch-*.parquet"))) == 2
    with pytest.raises(marine.ConfigError, match="--resume"):
        run_sweep(scenario, out)
    res = run_sweep(scenario, out, resume=True)
    assert res.batches_skipped == 2 and res.batches_run == 2
    ref = tmp_path / "ref"
    run_sweep(scenario, ref)
    assert table(out).equals(table(ref))


def test_resume_refuses_a_different_sweep(scenario: Path, tmp_path: Path) -> None:
    out = tmp_path / "a"
    run_sweep(scenario, out, summarise=False)
    scenario.write_text(SCENARIO.replace("root_seed = 11", "root_seed = 12"))
    with pytest.raises(marine.ConfigError, match="hash differs"):
        run_sweep(scenario, out, resume=True)


def test_resume_refuses_a_foreign_table_in_the_batches_folder(scenario: Path, tmp_path: Path) -> None:
    # a Parquet file of another tool where a batch belongs (no sweep hash, no 'run' column) is
    # named, not a KeyError
    out = tmp_path / "a"
    run_sweep(scenario, out, summarise=False)
    batch = sorted((out / "batches").glob("batch-*.parquet"))[0]
    pq.write_table(pa.table({"x": [1.0, 2.0]}), batch)
    with pytest.raises(marine.MarineError, match=rf"{batch.name}: holds no 'run' column of sweep \?"):
        run_sweep(scenario, out, resume=True)


def test_batches_this_sweep_does_not_write_are_named(scenario: Path, tmp_path: Path) -> None:
    # a stray batch file beyond the sweep's 4 batches: resume refuses it before writing anything,
    # and load_results names a table of other columns (was pyarrow's ArrowInvalid) and refuses a
    # run held twice (was a table of 15 rows for 12 runs)
    out = tmp_path / "a"
    run_sweep(scenario, out, summarise=False)
    batches = sorted((out / "batches").glob("batch-*.parquet"))
    stray = out / "batches" / "batch-000007.parquet"
    stray.write_bytes(batches[1].read_bytes())
    before = {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()}
    with pytest.raises(
        marine.MarineError, match=r"holds \['batch-000007.parquet'\] \(1 files\), which this sweep of 4"
    ):
        run_sweep(scenario, out, resume=True)
    assert {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()} == before
    with pytest.raises(marine.MarineError, match="the batches hold a run index twice"):
        load_results(out)
    pq.write_table(pa.table({"run": [99], "y": ["a"]}), stray)
    with pytest.raises(
        marine.MarineError, match=r"batch-000007.parquet: a batch of sweep \? with columns \['run', 'y'\]"
    ):
        load_results(out)
    stray.unlink()
    assert table(out).num_rows == 12


def test_bad_cli_arguments(scenario: Path, tmp_path: Path) -> None:
    with pytest.raises(marine.ConfigError, match="--workers"):
        run_sweep(scenario, tmp_path / "x", workers=0)
    with pytest.raises(marine.ConfigError, match="--batch-size"):
        run_sweep(scenario, tmp_path / "x", batch_size=0)


@pytest.mark.slow
def test_dask_gives_the_local_results(scenario: Path, tmp_path: Path) -> None:
    run_sweep(scenario, tmp_path / "local", workers=1, summarise=False)
    run_sweep(scenario, tmp_path / "dask", workers=2, use_dask=True, summarise=False)
    assert table(tmp_path / "dask").equals(table(tmp_path / "local"))


@pytest.mark.slow
def test_killed_dask_worker_loses_no_run(scenario: Path, tmp_path: Path) -> None:
    import dask
    from distributed import Client, LocalCluster
    from distributed.diagnostics.plugin import WorkerPlugin

    class KillOnFirstTask(WorkerPlugin):
        """Worker plugin: the first worker (of all workers and restarts) to start executing a batch
        kills itself with SIGKILL. The once-only guard is a marker file created with O_EXCL, so the
        kill happens exactly once and always while a task runs (no timing involved)."""

        name = "marine-kill-on-first-task"

        def __init__(self, marker: str) -> None:
            self.marker = marker

        def setup(self, worker: object) -> None:
            pass

        def teardown(self, worker: object) -> None:
            pass

        def transition(self, key: object, start: str, finish: str, **kwargs: object) -> None:
            if finish != "executing" or not str(key).startswith("marine-batch-"):
                return
            try:
                fd = os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                return
            os.write(fd, f"{os.getpid()} {key}".encode())
            os.close(fd)
            os.kill(os.getpid(), signal.SIGKILL)  # the nanny restarts the worker; the task is rescheduled

    scenario.write_text(SCENARIO.replace("n_runs = 12", "n_runs = 24").replace("batch_size = 3", "batch_size = 2"))
    marker = tmp_path / "killed"
    # generous caps for a loaded machine: the kill is an event, not a deadline
    with dask.config.set({"distributed.comm.timeouts.connect": "300s", "distributed.comm.timeouts.tcp": "300s"}):
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                client.register_plugin(KillOnFirstTask(str(marker)))
                pids_before = set(client.run(os.getpid).values())
                res = run_sweep(scenario, tmp_path / "kill", scheduler=cluster.scheduler_address, summarise=False)
    pid, key = marker.read_text().split()
    assert int(pid) in pids_before, "the test did not kill a worker while it ran a batch"
    t = table(tmp_path / "kill")
    assert res.n_runs == 24 and t.column("run").to_pylist() == list(range(24))  # every run exactly once
    run_sweep(scenario, tmp_path / "ref", summarise=False)
    assert t.equals(table(tmp_path / "ref"))
