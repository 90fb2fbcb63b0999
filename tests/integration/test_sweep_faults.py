"""Sweep reliability (issue 14): degenerate metrics, incomplete batches, file-system faults,
validation before any write, caps, the writer lock, killed processes and Dask workers.

The reference for every recovery is an uninterrupted sweep of the same scenario: after the
fault and ``resume=True``, every batch and time-series Parquet file must equal the reference
file **byte for byte** (every run is a pure function of scenario, root seed and run index, and
pyarrow writes the same bytes for the same table).
"""

from __future__ import annotations

import errno
import json
import os
import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import marine
from marine.sweep import load_results, run_sweep
from marine.sweep.spec import MAX_BATCH_SIZE, MAX_GRID_POINTS, MAX_RUNS, MAX_WORKERS
from marine.sweep.store import SweepIOError, SweepLockedError
from marine.sweep.summary import histogram_bins, summarise

# 6 runs of 40 s in 3 batches of 2; runs 1 and 4 keep their time series (in batches 0 and 2)
TINY = (Path(__file__).resolve().parents[1] / "data" / "tiny_dp_sweep.toml").read_text()


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.toml"
    p.write_text(TINY)
    return p


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An uninterrupted sweep of TINY (written from a scenario file with the same text)."""
    d = tmp_path_factory.mktemp("ref")
    (d / "tiny.toml").write_text(TINY)
    run_sweep(d / "tiny.toml", d / "out", summarise=False)
    return d / "out"


def artefacts(out: Path) -> dict[str, bytes]:
    """Every batch and time-series file of a sweep folder, by relative path."""
    files = sorted([*(out / "batches").glob("*.parquet"), *(out / "timeseries").glob("*.parquet")])
    return {str(f.relative_to(out)): f.read_bytes() for f in files}


def assert_same_as_reference(out: Path, reference: Path) -> None:
    got, want = artefacts(out), artefacts(reference)
    assert sorted(got) == sorted(want)
    assert sorted(got) == [f"batches/batch-{b:06d}.parquet" for b in range(3)] + [
        "timeseries/run-000001.parquet",
        "timeseries/run-000004.parquet",
    ]
    for name in want:
        assert got[name] == want[name], name  # byte for byte
    assert load_results(out).column("run").to_pylist() == list(range(6))  # every run exactly once
    assert not list(out.rglob("*.tmp-*")) and not (out / ".lock").exists()


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", "from marine.cli import main; main()", *args],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


# --- B1: degenerate metric columns ---------------------------------------------------------------


def test_histogram_bins_of_degenerate_columns() -> None:
    # spread of 4e-16 on 0.69: a bin of 50 is narrower than one ulp, so no 50 distinct bin edges
    # exist (np.histogram of numpy 2.4 raises "Too many bins"; numpy 2.0 returns one anyway)
    x = 0.69 + np.array([0.0, 4e-16, 2e-16, 0.0])
    assert np.ptp(x) / 50 < np.spacing(x.max())
    nb, (lo, hi) = histogram_bins(x, 50)  # type: ignore[misc]
    assert nb == 1 and lo < x.min() and hi > x.max()
    assert histogram_bins(np.array([0.0, 0.0]), 5) == (1, (-1.0, 1.0))
    assert histogram_bins(np.array([np.nan, np.inf]), 5) is None
    assert histogram_bins(np.array([1.0, 2.0, np.nan]), 5) == (5, (1.0, 2.0))


def _fake_sweep(out: Path, cols: dict[str, np.ndarray]) -> None:
    (out / "batches").mkdir(parents=True)
    n = len(next(iter(cols.values())))
    t = pa.table({"run": np.arange(n), "seed": np.arange(n, dtype=np.uint64), **cols})
    pq.write_table(t, out / "batches" / "batch-000000.parquet")


def test_summary_of_constant_and_all_nan_metrics(tmp_path: Path) -> None:
    n = 40
    rng = np.random.default_rng(3)
    _fake_sweep(
        tmp_path,
        {
            "param.x": rng.uniform(0, 1, n),
            "ok": rng.normal(size=n),
            "constant_4e16": 0.69 + 4e-16 * (np.arange(n) % 2),
            "zero": np.zeros(n),
            "all_nan": np.full(n, np.nan),
            "half_nan": np.where(np.arange(n) % 2, np.nan, np.arange(n, dtype=float)),
        },
    )
    files = summarise(tmp_path)
    assert {f.name for f in files} >= {"summary.csv", "summary.md", "histograms.png", "sensitivity.csv"}
    s = pd.read_csv(tmp_path / "summary.csv").set_index("metric")
    assert s.loc["all_nan", "n"] == 0 and np.isnan(s.loc["all_nan", "mean"])
    assert s.loc["constant_4e16", "n"] == n and s.loc["constant_4e16", "std"] < 1e-15
    assert s.loc["half_nan", "n"] == n // 2 and s.loc["half_nan", "max"] == n - 2
    sens = pd.read_csv(tmp_path / "sensitivity.csv", index_col=0)
    assert np.isnan(sens.loc["param.x", "all_nan"]) and np.isnan(sens.loc["param.x", "zero"])
    # the half-NaN metric is the run index on the finite runs: rank correlation computed there
    x = pq.read_table(tmp_path / "batches" / "batch-000000.parquet").column("param.x").to_numpy()
    finite = np.arange(0, n, 2)
    want = pd.Series(x[finite]).rank().corr(pd.Series(finite.astype(float)).rank())
    assert sens.loc["param.x", "half_nan"] == pytest.approx(want, rel=1e-12)


@pytest.mark.slow
def test_fin_rudder_sweep_with_a_constant_metric_is_summarised(tmp_path: Path) -> None:
    """The README command's failure, on a short sweep of the same scenario (96 runs of 30 s)."""
    from marine.runners import resolve_scenario

    text = resolve_scenario("fin_rudder_sweep").read_text()
    text = text.replace("duration = 1000.0", "duration = 30.0").replace("t_on = 300.0", "t_on = 10.0")
    text = text.replace("step_time = 600.0", "step_time = 20.0")
    # the bare heading step (no reference model) saturates the rudder rate in every run
    text = text.replace("[heading]", "[heading]\nreference_model = false")
    p = tmp_path / "fr.toml"
    p.write_text(text)
    r = cli("sweep", str(p), "--out", str(tmp_path / "sw"), "--workers", "2")
    assert r.returncode == 0, r.stderr
    # the rudder rate saturates at its limit in every run: equal to rounding, numpy cannot bin it
    rate = load_results(tmp_path / "sw").column("max_rudder_rate").to_numpy()
    assert 0 < np.ptp(rate) < 1e-15 * np.max(rate)
    assert np.ptp(rate) / 9 < np.spacing(np.max(rate))  # narrower than one ulp: the 9 bins of 96 runs
    s = pd.read_csv(tmp_path / "sw" / "summary.csv").set_index("metric")
    assert s.loc["max_rudder_rate", "n"] == 96 and s.loc["max_rudder_rate", "median"] == pytest.approx(np.pi / 9)
    assert (tmp_path / "sw" / "histograms.png").exists()
    sens = pd.read_csv(tmp_path / "sw" / "sensitivity.csv", index_col=0)
    assert sens["max_rudder_rate"].isna().all()  # no rank correlation with rounding noise


# --- B2, B10: incomplete batches and file-system faults -----------------------------------------


def test_resume_rewrites_deleted_timeseries(scenario: Path, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    for f in (out / "timeseries").glob("*"):
        f.unlink()
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_repaired == [0, 2] and res.batches_skipped == 1
    assert_same_as_reference(out, reference)


def test_resume_recomputes_a_truncated_last_batch(scenario: Path, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    last = out / "batches" / "batch-000002.parquet"
    last.write_bytes(last.read_bytes()[:100])
    with pytest.raises(SweepIOError, match=r"batch-000002\.parquet.*--resume"):
        load_results(out)
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_repaired == [2] and res.batches_run == 1
    assert_same_as_reference(out, reference)


def _silent_flip(path: Path, column: str) -> None:
    """Flip the lowest mantissa bit of a stored value of ``column`` such that Parquet still reads
    the file, and reads a different number (a damage Parquet itself does not see)."""
    raw = path.read_bytes()
    want = pq.read_table(path).column(column).to_pylist()
    for v in want:
        start = 0
        while (at := raw.find(struct.pack("<d", v), start)) >= 0:
            start = at + 1
            damaged = bytearray(raw)
            damaged[at] ^= 1
            path.write_bytes(damaged)
            try:
                if pq.read_table(path).column(column).to_pylist() != want:
                    return
            except (OSError, pa.ArrowException):
                pass
    raise AssertionError(f"no silent flip of {column} found in {path}")


def test_resume_recomputes_a_batch_whose_numbers_were_damaged(scenario: Path, tmp_path: Path, reference: Path) -> None:
    # a flipped bit in a data page reads back as another number (Parquet has no check by default):
    # the content digest written with the table finds it, so the batch is recomputed, not kept
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    metric = next(
        c for c in pq.read_table(out / "batches" / "batch-000001.parquet").column_names if c.startswith("max")
    )
    _silent_flip(out / "batches" / "batch-000001.parquet", metric)
    with pytest.raises(SweepIOError, match=r"batch-000001\.parquet: unreadable batch \(truncated or damaged\)"):
        load_results(out)
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_repaired == [1] and res.batches_run == 1
    assert_same_as_reference(out, reference)


def test_resume_recomputes_batches_whose_time_series_were_swapped(
    scenario: Path, tmp_path: Path, reference: Path
) -> None:
    # each series is a whole, self-consistent table, but of the other run: the digests its batch
    # table recorded say so; a damaged number in one is found by its own digest
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    a, b = out / "timeseries" / "run-000001.parquet", out / "timeseries" / "run-000004.parquet"
    raw_a, raw_b = a.read_bytes(), b.read_bytes()
    a.write_bytes(raw_b)
    b.write_bytes(raw_a)
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_repaired == [0, 2] and res.batches_run == 2
    assert_same_as_reference(out, reference)
    _silent_flip(b, "north")
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_repaired == [2] and res.batches_run == 1
    assert_same_as_reference(out, reference)


def test_manifest_of_non_utf8_bytes_is_a_one_line_error(scenario: Path, tmp_path: Path) -> None:
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    (out / "manifest.json").write_bytes(b'{"hash": "\x8a\xff"}')
    with pytest.raises(SweepIOError, match=r"manifest.json: unreadable manifest \('utf-8' codec can't decode"):
        run_sweep(scenario, out, resume=True, summarise=False)


def test_truncated_manifest_is_a_one_line_error(scenario: Path, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "sw"
    run_sweep(scenario, out, summarise=False)
    m = out / "manifest.json"
    m.write_text(m.read_text()[:20])
    r = cli("sweep", str(scenario), "--out", str(out), "--resume")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    msg = " ".join(r.stderr.split())
    assert "manifest.json" in msg and "unreadable manifest" in msg and "--resume" in msg
    m.unlink()  # what the message says to do: batches are then checked one by one
    res = run_sweep(scenario, out, resume=True, summarise=False)
    assert res.batches_run == 0 and json.loads(m.read_text())["n_runs"] == 6
    assert_same_as_reference(out, reference)


def test_out_naming_a_file_is_a_one_line_error(scenario: Path, tmp_path: Path) -> None:
    f = tmp_path / "results"
    f.write_text("not a folder")
    with pytest.raises(marine.ConfigError, match="is a file"):
        run_sweep(scenario, f)
    r = cli("sweep", str(scenario), "--out", str(f))
    assert r.returncode == 2 and "Traceback" not in r.stderr and str(f) in " ".join(r.stderr.split())


def test_disk_full_is_a_one_line_error_and_resume_completes(
    scenario: Path, tmp_path: Path, reference: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """ENOSPC simulated in-process on the 4th file write (the real device is in the slow test)."""
    import marine.sweep.store as store

    calls = []
    real = pq.write_table

    def full(table: pa.Table, where: object, **kw: object) -> None:
        calls.append(where)
        if len(calls) == 4:
            real(table, where, **kw)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(table, where, **kw)

    monkeypatch.setattr(store.pq, "write_table", full)
    out = tmp_path / "sw"
    with pytest.raises(SweepIOError, match="No space left on device.*free space.*--resume") as exc:
        run_sweep(scenario, out, summarise=False)
    assert str(out) in str(exc.value) and "\n" not in str(exc.value)
    assert not list(out.rglob("*.tmp-*"))  # the partial file is removed
    monkeypatch.setattr(store.pq, "write_table", real)
    run_sweep(scenario, out, resume=True, summarise=False)
    assert_same_as_reference(out, reference)


# --- B12: nothing is written before the sweep is known to run ------------------------------------


def test_invalid_drawn_value_writes_nothing_and_corrected_rerun_runs(scenario: Path, tmp_path: Path) -> None:
    # run 3 draws a negative wind speed (the grid is valid, the draw is not)
    bad = TINY.replace(
        '"wind.speed" = { dist = "uniform", low = 4.0, high = 12.0 }',
        '"wind.speed" = { dist = "list", values = [5.0, -1.0] }',
    )
    scenario.write_text(bad)
    out = tmp_path / "sw"
    with pytest.raises(marine.ConfigError, match=r"sweep run \d+ .*wind\.speed"):
        run_sweep(scenario, out, summarise=False)
    assert not out.exists()
    scenario.write_text(TINY)
    assert run_sweep(scenario, out, summarise=False).batches_run == 3


def test_missing_dask_writes_nothing(scenario: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    out = tmp_path / "sw"
    with pytest.raises(marine.ConfigError, match="dask"):
        run_sweep(scenario, out, use_dask=True, workers=2)
    assert not out.exists()


def test_unreachable_scheduler_writes_nothing(scenario: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import marine.sweep.distributed as dist

    monkeypatch.setattr(dist, "CONNECT_TIMEOUT_S", 2.0)
    out = tmp_path / "sw"
    with pytest.raises(SweepIOError, match=r"--scheduler tcp://127\.0\.0\.1:9.*could not connect"):
        run_sweep(scenario, out, scheduler="tcp://127.0.0.1:9")  # port 9 (discard): nothing listens
    assert not out.exists()


# --- caps -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("edit", "kwargs", "match"),
    [
        (("n_runs = 6", f"n_runs = {MAX_RUNS + 1}"), {}, "sweep.n_runs"),
        (("batch_size = 2", f"batch_size = {MAX_BATCH_SIZE + 1}"), {}, "sweep.batch_size"),
        (("values = [0.0, 180.0]", f"low = 0.0, high = 1.0, n = {10**12}"), {}, "sweep.vary"),
        (("values = [0.0, 180.0]", f"low = 0.0, high = 1.0, n = {MAX_GRID_POINTS}"), {}, "grid of at most"),
        (("keep_timeseries = [1, 4]", f"keep_timeseries = {list(range(1001))}"), {}, "keep_timeseries"),
        (("timeseries_decimate = 2", "timeseries_decimate = 10000000"), {}, "timeseries_decimate"),
        (("", ""), {"workers": MAX_WORKERS + 1}, "--workers"),
        (("", ""), {"batch_size": MAX_BATCH_SIZE + 1}, "--batch-size"),
        (("", ""), {"only": [6]}, "--only"),
    ],
)
def test_caps_are_checked_before_anything_is_written(
    tmp_path: Path, edit: tuple[str, str], kwargs: dict[str, object], match: str
) -> None:
    p = tmp_path / "s.toml"
    p.write_text(TINY.replace(*edit) if edit[0] else TINY)
    out = tmp_path / "sw"
    with pytest.raises(marine.ConfigError, match=match.replace(".", r"\.")):
        run_sweep(p, out, **kwargs)  # type: ignore[arg-type]
    assert not out.exists()


# --- B13: one writer per folder -------------------------------------------------------------------


def test_live_lock_refuses_a_second_sweep_and_a_stale_one_is_taken_over(scenario: Path, tmp_path: Path) -> None:
    import socket

    out = tmp_path / "sw"
    out.mkdir()
    lock = out / ".lock"
    holder = subprocess.Popen([sys.executable, "-c", "import sys; sys.stdin.read()"], stdin=subprocess.PIPE)
    try:
        lock.write_text(json.dumps({"pid": holder.pid, "host": socket.gethostname()}))
        with pytest.raises(SweepLockedError, match=rf"pid {holder.pid}.*delete .*\.lock"):
            run_sweep(scenario, out, summarise=False)
        assert not (out / "manifest.json").exists() and lock.exists()
    finally:
        assert holder.stdin is not None
        holder.stdin.close()
        holder.wait(timeout=60)
    # the holder is gone (and reaped): its lock is stale
    res = run_sweep(scenario, out, summarise=False)
    assert res.batches_run == 3 and not lock.exists()


def test_two_concurrent_sweeps_one_folder(scenario: Path, tmp_path: Path, reference: Path) -> None:
    """Two processes start together (released by one pipe); exactly one writes, the other is refused."""
    out = tmp_path / "sw"
    script = textwrap.dedent(
        f"""
        import sys
        from pathlib import Path
        from marine.sweep import run_sweep
        from marine.sweep.store import SweepLockedError
        sys.stdin.read()  # start signal
        try:
            run_sweep(Path({str(scenario)!r}), Path({str(out)!r}), summarise=False)
        except SweepLockedError as err:
            print("LOCKED", err)
            sys.exit(3)
        """
    )
    procs = [
        subprocess.Popen([sys.executable, "-c", script], stdin=subprocess.PIPE, stdout=subprocess.DEVNULL)
        for _ in range(2)
    ]
    for p in procs:
        assert p.stdin is not None
        p.stdin.close()
    codes = sorted(p.wait(timeout=600) for p in procs)
    # the second either met the lock (3) or, if the first had finished, the existing manifest
    # (ConfigError, 1): never both writing
    assert codes[0] == 0 and codes[1] in (1, 3), codes
    assert_same_as_reference(out, reference)


# --- C: fault injection (slow) --------------------------------------------------------------------

# The child sweeps TINY with the file writer wrapped: at write number K (1 = manifest, then per
# batch its kept time series and then its table: ts1, b0, b1, ts4, b2) it SIGKILLs itself
# before the write, after the temporary file is half written, or after the rename.
KILLER = """
import os, signal, sys
from pathlib import Path
import marine.sweep.engine as engine
import marine.sweep.store as store
from marine.sweep import run_sweep

k, phase = int(sys.argv[3]), sys.argv[4]
real = store.write_atomic
n = [0]

def wrapped(path, write):
    n[0] += 1
    if n[0] == k and phase == "before":
        os.kill(os.getpid(), signal.SIGKILL)
    def partial(tmp):
        write(tmp)
        if n[0] == k and phase == "mid":
            tmp.write_bytes(tmp.read_bytes()[: max(1, tmp.stat().st_size // 2)])
            os.kill(os.getpid(), signal.SIGKILL)
    real(path, partial)
    if n[0] == k and phase == "after":
        os.kill(os.getpid(), signal.SIGKILL)

engine.write_atomic = store.write_atomic = wrapped  # the engine's files and the manifest
run_sweep(Path(sys.argv[1]), Path(sys.argv[2]), summarise=False)
"""

N_WRITES = 6  # manifest + ts1 + b0 + b1 + ts4 + b2


def _kill_points() -> list[tuple[int, str]]:
    rng = np.random.default_rng(1414)
    every = [(k, ph) for k in range(1, N_WRITES + 1) for ph in ("before", "mid", "after")]
    picked = {every[i] for i in rng.choice(len(every), size=5, replace=False)}
    # always include the point between batch 0's time series and its table
    return sorted(picked | {(2, "after")})


@pytest.mark.slow
@pytest.mark.parametrize(("k", "phase"), _kill_points())
def test_sigkill_then_resume_gives_the_uninterrupted_sweep(
    scenario: Path, tmp_path: Path, reference: Path, k: int, phase: str
) -> None:
    out = tmp_path / "sw"
    r = subprocess.run(
        [sys.executable, "-c", KILLER, str(scenario), str(out), str(k), phase],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert r.returncode == -9, r.stderr  # it did die at the chosen point
    assert (out / ".lock").exists()  # the dead writer's lock is left behind (stale)
    run_sweep(scenario, out, resume=True, summarise=False)
    assert_same_as_reference(out, reference)


def _mount_tmpfs(where: Path, size: str) -> bool:
    where.mkdir()
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)], capture_output=True, check=False
    )
    return r.returncode == 0


@pytest.mark.slow
def test_real_disk_full_then_resume_elsewhere(scenario: Path, tmp_path: Path, reference: Path) -> None:
    """A 64 kB tmpfs fills up during the sweep (needs root; otherwise ENOSPC is simulated in a
    subprocess by a writer that raises it on the 4th write)."""
    dev = tmp_path / "small"
    mounted = _mount_tmpfs(dev, "64k")
    try:
        out = dev / "sw"
        if mounted:
            # scenario text plus metadata make each file ~10 kB: 64 kB holds only part of the sweep
            r = cli("sweep", str(scenario), "--out", str(out))
        else:
            script = textwrap.dedent(
                """
                import errno, os, sys
                import marine.sweep.engine as engine
                from marine.cli import main
                real, n = engine.pq.write_table, [0]
                def full(t, where, **kw):
                    n[0] += 1
                    if n[0] >= 4:
                        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                    real(t, where, **kw)
                engine.pq.write_table = full
                sys.argv = ["marine", *sys.argv[1:]]
                main()
                """
            )
            r = subprocess.run(
                [sys.executable, "-c", script, "sweep", str(scenario), "--out", str(out)],
                capture_output=True,
                text=True,
                timeout=600,
                check=False,
            )
        msg = " ".join(r.stderr.split())
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        assert "No space left on device" in msg and "--resume" in msg and str(out) in msg
        assert not list(out.rglob("*.tmp-*")) and not (out / ".lock").exists()
        # what the message says: free space (here: move the folder to a bigger disk), --resume
        big = tmp_path / "moved"
        subprocess.run(["cp", "-a", str(out), str(big)], check=True)
    finally:
        if mounted:
            subprocess.run(["umount", str(dev)], check=True)
    run_sweep(scenario, big, resume=True, summarise=False)
    assert_same_as_reference(big, reference)


def _start_workers(address: str, n: int) -> list[subprocess.Popen[bytes]]:
    """Worker processes without a nanny: a killed one stays dead."""
    cmd = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--no-nanny", "--nthreads", "1"]
    return [subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(n)]


@pytest.mark.slow
def test_all_dask_workers_killed_is_an_error_and_resume_completes(
    scenario: Path, tmp_path: Path, reference: Path
) -> None:
    from distributed import Client, LocalCluster

    out = tmp_path / "sw"
    with LocalCluster(n_workers=0, processes=True, dashboard_address=None) as cluster:
        addr = cluster.scheduler_address
        with Client(addr) as client:
            workers = _start_workers(addr, 2)
            try:
                client.wait_for_workers(2, timeout=300)
                killed: list[int] = []

                def kill_all(done: int, total: int) -> None:
                    if done >= 2 and not killed:  # the first batch is on disk
                        for w in workers:
                            w.kill()
                            w.wait(timeout=60)
                            killed.append(w.pid)

                # no worker can come back, so the sweep must fail (the timeout only bounds how
                # long it keeps looking; nothing is asserted about time)
                with pytest.raises(SweepIOError, match="no worker left.*--resume"):
                    run_sweep(scenario, out, scheduler=addr, progress=kill_all, summarise=False, no_worker_timeout=3.0)
                assert len(killed) == 2
                assert list((out / "batches").glob("batch-*.parquet")) and not (out / ".lock").exists()
            finally:
                for w in workers:
                    w.kill()
                    w.wait(timeout=60)
            workers = _start_workers(addr, 2)
            try:
                client.wait_for_workers(1, timeout=300)
                res = run_sweep(scenario, out, scheduler=addr, resume=True, summarise=False)
            finally:
                for w in workers:
                    w.kill()
                    w.wait(timeout=60)
    assert res.batches_skipped >= 1 and res.batches_run >= 1
    assert_same_as_reference(out, reference)
