"""Sweep execution: batches of runs, locally (Rust + rayon) or on Dask, one Parquet file per batch.

* Work is shipped as **batches of run indices**, never per-run tasks. A batch is computed by its
  kind's ``run_batch`` (Rust, GIL released, rayon over the batch's runs) and written as one
  Parquet file ``batches/batch-NNNNNN.parquet``, atomically (temporary file + ``os.replace``),
  with the scenario, sweep hash, root seed and package version in the schema metadata.
* ``resume=True`` skips batches whose file exists (after checking that the manifest's sweep hash
  equals this sweep's), so a crash or a killed worker loses no finished batch.
* On Dask, a task that dies with its worker is re-run by the scheduler on another worker; tasks
  return the Arrow table and the client writes it, so workers need no shared file system.
* Rows are ordered by run index inside a batch and every metric is a pure function of
  ``(scenario, root_seed, run index)``: the same sweep gives identical Parquet contents whatever
  the number of workers or the executor.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pyarrow as pa

from marine import kinds
from marine.config import load_toml, resolve_scenario, sweep_run_validation, validate
from marine.errors import ConfigError
from marine.results import Result, RunOutput
from marine.sweep.distributed import DaskExecutor
from marine.sweep.spec import (
    MAX_BATCH_SIZE,
    MAX_WORKERS,
    RunSpec,
    SweepSection,
    apply_overrides,
    expand,
    parse_sweep,
    resolve_file_keys,
    sweep_hash,
)
from marine.sweep.store import (
    SweepIOError,
    SweepLock,
    io_errors,
    load_results,
    read_table_or_none,
    remove_temporaries,
    stored_digest,
    write_json,
    write_table,
)
from marine.sweep.summary import summarise as summarise_folder

#: Batch-table metadata key: JSON ``{run: content digest}`` of the batch's kept time series.
TIMESERIES_KEY = b"marine.timeseries_sha256"

#: s a Dask sweep waits with no worker at the scheduler before it fails (``no_worker_timeout``)
NO_WORKER_TIMEOUT_S = 120.0

__all__ = ["RunOutput", "SweepResult", "batch_table", "load_results", "run_sweep"]


def _validator(kind: str) -> Callable[[dict[str, Any]], object]:
    """The validation of a sweepable kind's scenario (a ConfigError for a kind without sweeps)."""
    return kinds.get_sweepable(kind).validate


def _version() -> str:
    from marine import __version__

    return __version__


def batch_table(
    scenario: dict[str, Any], runs: list[RunSpec], outputs: list[RunOutput], meta: dict[str, str]
) -> pa.Table:
    """One batch as an Arrow table: run, seed, parameters (``param.<path>``), metrics."""
    cols: dict[str, Any] = {
        "run": pa.array([r.index for r in runs], type=pa.int64()),
        "seed": pa.array([r.seed for r in runs], type=pa.uint64()),  # u64 seeds
    }
    for key in runs[0].params if runs else []:
        cols[f"param.{key}"] = [r.params[key] for r in runs]
    names = list(outputs[0].metrics) if outputs else []
    for o in outputs:
        if list(o.metrics) != names:
            raise ConfigError(
                f"run_batch: expected the same metric names in every run, got {list(o.metrics)} vs {names}"
            )
    for n in names:
        cols[n] = pa.array([float(o.metrics[n]) for o in outputs], type=pa.float64())
    table = pa.table(cols)
    return table.replace_schema_metadata({k.encode(): v.encode() for k, v in meta.items()})


def _compute_batch(
    scenario: dict[str, Any],
    sweep_data: dict[str, Any],
    root_seed: int,
    indices: list[int],
    threads: int,
    meta: dict[str, str],
) -> tuple[pa.Table, dict[int, dict[str, Any]]]:
    """Compute one batch (runs in a worker process or locally). Pure function of its arguments."""
    kind = kinds.get_sweepable(str(scenario["kind"]))
    assert kind.run_batch is not None
    sweep = validate(SweepSection, sweep_data, prefix="sweep")
    runs = expand(sweep, root_seed, indices)
    keep = set(sweep.keep_timeseries) & set(indices)
    base = {k: v for k, v in scenario.items() if k != "sweep"}  # the kind's model has no [sweep]
    with sweep_run_validation():  # options a run leaves unused: judged over the whole sweep (_validate_runs)
        scenarios = [kind.validate(apply_overrides(base, r.params, create=True)) for r in runs]
    outputs = kind.run_batch(
        scenarios, [r.seed for r in runs], [r.index in keep for r in runs], threads, sweep.timeseries_decimate
    )
    if len(outputs) != len(runs):
        raise ConfigError(f"run_batch: expected {len(runs)} outputs, got {len(outputs)}")
    ts = {r.index: o.timeseries for r, o in zip(runs, outputs, strict=True) if o.timeseries is not None}
    return batch_table(scenario, runs, outputs, meta), ts


@dataclass(repr=False)
class SweepResult(Result):
    """Where a sweep wrote its results, and what it did.

    ``to_pandas()`` reads every batch table (one row per run: index, seed, parameters, metrics);
    ``plot()`` draws each metric against the run index.
    """

    out: Path
    n_runs: int
    n_batches: int
    batches_run: int
    batches_skipped: int
    seconds: float
    files: list[Path] = field(default_factory=list)
    #: batches found incomplete or unreadable on ``resume`` (discarded and recomputed)
    batches_repaired: list[int] = field(default_factory=list)

    def to_pandas(self) -> Any:
        """One row per run, sorted by run index (reads ``batches/*.parquet``)."""
        return load_results(self.out).to_pandas()

    def summary(self) -> dict[str, Any]:
        """Runs, batches run and skipped, wall time (s), the output folder."""
        return {
            "out": str(self.out),
            "n_runs": self.n_runs,
            "batches_run": self.batches_run,
            "batches_skipped": self.batches_skipped,
            "seconds": self.seconds,
        }


def _batches(n_runs: int, batch_size: int) -> list[list[int]]:
    return [list(range(s, min(s + batch_size, n_runs))) for s in range(0, n_runs, batch_size)]


def _batch_path(out: Path, b: int) -> Path:
    return out / "batches" / f"batch-{b:06d}.parquet"


def _ts_path(out: Path, i: int) -> Path:
    return out / "timeseries" / f"run-{i:06d}.parquet"


def _batch_state(out: Path, b: int, runs: list[int], keep: set[int], h: str) -> str:
    """``"done"`` if every artefact of batch ``b`` (its table and the time series of its kept runs)
    is present, readable and matches the content digest written with it (each series also the
    digest its batch table recorded for that run), ``"missing"`` if none was written, ``"broken"``
    otherwise.

    A readable table of another sweep or batching is an error, not a repair.
    """
    path = _batch_path(out, b)
    table = read_table_or_none(path)
    if table is None:
        return "broken" if path.exists() else "missing"
    got = (table.schema.metadata or {}).get(b"marine.sweep_hash", b"").decode(errors="replace")
    held = table.column("run").to_pylist() if "run" in table.column_names else None
    if got != h or held != runs:
        what = f"runs {held[:3]}..." if held is not None else "no 'run' column"
        raise SweepIOError(
            f"{path}: holds {what} of sweep {got[:12] or '?'}, "
            f"expected runs {runs[:3]}... of sweep {h[:12]}; use a new --out for a different sweep"
        )
    meta = table.schema.metadata or {}
    try:  # the digests of the batch's kept time series, recorded when it was written
        record = json.loads(meta[TIMESERIES_KEY].decode()) if TIMESERIES_KEY in meta else None
    except ValueError:
        return "broken"
    if record is not None and not isinstance(record, dict):
        return "broken"
    for i in sorted(keep & set(runs)):
        series = read_table_or_none(_ts_path(out, i))
        if series is None or (record is not None and record.get(str(i)) != stored_digest(series)):
            return "broken"  # missing, unreadable, damaged, or another run's series
    return "done"


def _read_manifest(path: Path) -> dict[str, Any] | None:
    if not path.exists():
        return None
    with io_errors(path, "read the manifest"):
        raw = path.read_bytes()
    try:
        old = json.loads(raw.decode("utf-8"))  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        if not isinstance(old, dict):
            raise ValueError("not a JSON object")
    except ValueError as err:
        raise SweepIOError(
            f"{path}: unreadable manifest ({err}); delete it and rerun with --resume "
            "(each batch is checked against the sweep on its own), or use a new --out"
        ) from None
    return old


def _check_manifest(out: Path, manifest: dict[str, Any], resume: bool) -> None:
    path = out / "manifest.json"
    if not resume:
        if path.exists():
            old = _read_manifest(path) or {}
            raise ConfigError(
                f"--out: expected an empty folder or --resume, but {out} holds sweep {str(old.get('hash', '?'))[:12]}"
            )
        if any((out / "batches").glob("*.parquet")):
            raise ConfigError(
                f"--out: {out}/batches holds Parquet files but no manifest.json; use --resume or a new --out"
            )
        return
    prev = _read_manifest(path)
    if prev is None:
        return  # batches (if any) are checked one by one against the sweep hash
    for key in ("hash", "batch_size", "n_runs"):
        if prev.get(key) != manifest[key]:
            raise ConfigError(
                f"--resume: expected the same sweep in {out}, but {key} differs "
                f"({prev.get(key)!r} there, {manifest[key]!r} now)"
            )


def _check_args(workers: int, bs: int, n_runs: int, only: list[int] | None) -> None:
    if not 1 <= workers <= MAX_WORKERS:
        raise ConfigError(f"--workers: expected an integer in [1, {MAX_WORKERS}], got {workers}")
    if not 1 <= bs <= MAX_BATCH_SIZE:
        raise ConfigError(f"--batch-size: expected an integer in [1, {MAX_BATCH_SIZE}], got {bs}")
    if only is not None:
        if not only:
            raise ConfigError("--only: expected at least one run index")
        bad = [i for i in only if not 0 <= i < n_runs]
        if bad:
            raise ConfigError(f"--only: expected run indices in [0, {n_runs}), got {bad[:10]}")


def _validate_runs(data: dict[str, Any], sweep: SweepSection, root: int, indices: list[int]) -> None:
    """Expand every run and validate its scenario: an invalid drawn value fails before any write."""
    validator = _validator(str(data.get("kind")))
    base = {k: v for k, v in data.items() if k != "sweep"}
    # options of the file that a run's varied choice leaves unused (config.refuse_unused): an error
    # only when no run uses them, keyed by the text before the run's own "(got ...)"
    everywhere: dict[str, str] | None = None
    for r in expand(sweep, root, indices):
        try:
            with sweep_run_validation() as unused:
                validator(apply_overrides(base, r.params, create=True))
        except ConfigError as err:
            raise ConfigError(f"sweep run {r.index} (values {r.params}): {err}") from None
        mine = {m.split(" (got")[0]: m for m in unused}
        everywhere = mine if everywhere is None else {k: v for k, v in everywhere.items() if k in mine}
    if everywhere:
        raise ConfigError(f"sweep: expected {next(iter(everywhere.values()))}, in every run of the sweep")


def _prepare_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out: {out} is a file; expected a folder (new, or from an earlier sweep)")
    with io_errors(out, "create the result folder"):
        out.mkdir(parents=True, exist_ok=True)


def run_sweep(
    scenario: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    workers: int = 1,
    batch_size: int | None = None,
    scheduler: str | None = None,
    use_dask: bool = False,
    resume: bool = False,
    only: Iterable[int] | None = None,
    progress: Callable[[int, int], None] | None = None,
    summarise: bool = True,
    no_worker_timeout: float = NO_WORKER_TIMEOUT_S,
) -> SweepResult:
    """Run the sweep of a scenario file into ``out``.

    Everything that can be checked is checked before the first write: the ``[sweep]`` table and
    its caps, the arguments, the scenario of every run (all runs are expanded and validated), and
    the executor (Dask importable, scheduler reachable). ``out/.lock`` then keeps a second sweep
    out of the folder while this one writes.

    Parameters
    ----------
    scenario : path or bundled name of a scenario TOML with a ``[sweep]`` table
    out : result folder (``manifest.json``, ``batches/*.parquet``, ``timeseries/``, ``summary.*``, plots)
    workers : rayon threads (local) or Dask workers (embedded LocalCluster), 1 .. MAX_WORKERS
    batch_size : runs per batch (default: ``[sweep].batch_size``), 1 .. MAX_BATCH_SIZE
    scheduler : address of an existing Dask scheduler (``tcp://host:8786``); implies Dask
    use_dask : run on an embedded Dask ``LocalCluster`` with ``workers`` worker processes
    resume : keep the batches whose every artefact (table and kept time series) is present and
        readable; recompute the others (a truncated or partial batch is discarded)
    only : run only these run indices (no batches; results in ``only.parquet``)
    progress : callback ``(runs_done, runs_total)``
    no_worker_timeout : s; on Dask, fail if the scheduler has had no worker this long
    """
    t0 = time.perf_counter()
    out = Path(out)
    path = resolve_scenario(str(scenario))
    data = load_toml(path)
    sweep, root = parse_sweep(data, str(path), _validator(str(data.get("kind"))))
    bs = batch_size if batch_size is not None else sweep.batch_size
    idx = sorted(set(only)) if only is not None else None
    _check_args(workers, bs, sweep.n_runs, idx)
    _validate_runs(data, sweep, root, idx if idx is not None else list(range(sweep.n_runs)))
    h = sweep_hash(data)
    data = resolve_file_keys(data, path)  # after the hash: it must not depend on where the file lives
    meta = {
        "marine.version": _version(),
        "marine.sweep_hash": h,
        "marine.root_seed": str(root),
        "marine.scenario": path.read_text(encoding="utf-8"),
    }
    sweep_data = data["sweep"]
    dask = None
    if scheduler is not None or use_dask:
        dask = DaskExecutor(workers, scheduler)  # ConfigError / SweepIOError before anything is written
    try:
        _prepare_out(out)
        with SweepLock(out):
            return _run_locked(
                data,
                path,
                sweep,
                root,
                bs,
                h,
                meta,
                sweep_data,
                out,
                workers,
                dask,
                resume,
                idx,
                progress,
                summarise,
                no_worker_timeout,
                t0,
            )
    finally:
        if dask is not None:
            dask.close()


def _run_locked(
    data: dict[str, Any],
    path: Path,
    sweep: SweepSection,
    root: int,
    bs: int,
    h: str,
    meta: dict[str, str],
    sweep_data: dict[str, Any],
    out: Path,
    workers: int,
    dask: Any,
    resume: bool,
    idx: list[int] | None,
    progress: Callable[[int, int], None] | None,
    summarise: bool,
    no_worker_timeout: float,
    t0: float,
) -> SweepResult:
    remove_temporaries(out)
    if idx is not None:
        table, _ = _compute_batch(data, sweep_data, root, idx, workers, meta)
        f = out / "only.parquet"
        write_table(table, f)
        return SweepResult(out, len(idx), 1, 1, 0, time.perf_counter() - t0, [f])

    manifest = {
        "hash": h,
        "n_runs": sweep.n_runs,
        "batch_size": bs,
        "root_seed": root,
        "version": _version(),
        "scenario": str(path),
    }
    _check_manifest(out, manifest, resume)
    batches = _batches(sweep.n_runs, bs)
    own = {_batch_path(out, b).name for b in range(len(batches))}
    stray = sorted(f.name for f in (out / "batches").glob("batch-*.parquet") if f.name not in own)
    if stray:
        raise SweepIOError(
            f"{out}/batches: holds {stray[:3]} ({len(stray)} files), which this sweep of {len(batches)} "
            "batches does not write; remove them, or use a new --out"
        )
    for sub in ("batches", "timeseries"):
        with io_errors(out / sub, "create the folder"):
            (out / sub).mkdir(exist_ok=True)
        remove_temporaries(out / sub)
    write_json(out / "manifest.json", manifest)
    keep = set(sweep.keep_timeseries)
    pending, repaired = [], []
    for b, runs in enumerate(batches):
        state = _batch_state(out, b, runs, keep, h) if resume else "missing"
        if state == "broken":
            with io_errors(_batch_path(out, b), "remove an incomplete batch"):
                _batch_path(out, b).unlink(missing_ok=True)
            repaired.append(b)
        if state != "done":
            pending.append(b)
    done_runs = sweep.n_runs - sum(len(batches[b]) for b in pending)
    if progress:
        progress(done_runs, sweep.n_runs)
    files = []

    def finish(b: int, table: pa.Table, ts: dict[int, dict[str, Any]]) -> None:
        # time series first, the batch table last: a batch table on disk means a complete batch
        nonlocal done_runs
        digests = {str(i): write_table(pa.table(series), _ts_path(out, i)) for i, series in sorted(ts.items())}
        p = _batch_path(out, b)
        record = {TIMESERIES_KEY: json.dumps(digests, sort_keys=True).encode()}
        write_table(table.replace_schema_metadata({**(table.schema.metadata or {}), **record}), p)
        files.append(p)
        done_runs += len(batches[b])
        if progress:
            progress(done_runs, sweep.n_runs)

    if dask is None:
        for b in pending:
            table, ts = _compute_batch(data, sweep_data, root, batches[b], workers, meta)
            finish(b, table, ts)
    else:
        dask.run(_compute_batch, data, sweep_data, root, batches, pending, meta, finish, no_worker_timeout)

    result = SweepResult(
        out,
        sweep.n_runs,
        len(batches),
        len(pending),
        len(batches) - len(pending),
        time.perf_counter() - t0,
        files,
        repaired,
    )
    if summarise:
        result.files += summarise_folder(out)
    return result
