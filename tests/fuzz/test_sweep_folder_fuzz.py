"""Fuzz of a damaged sweep result folder: ``run_sweep(..., resume=True)`` over what is left.

Property: after one damage to a finished sweep folder, resuming it either raises a
``MarineError`` or completes with every batch and time-series table equal to the uninterrupted sweep's (names,
types and values, bit for bit: every run is a pure function of scenario, root seed and run index),
and ``load_results`` gives each run exactly once. A traceback of another type, a crash, a hang,
or a resumed folder whose files differ from the reference is a failure.

Damage (one per case, to one file of the folder, drawn by hypothesis): bits flipped, truncated,
16 bytes zeroed, emptied, replaced by another file of the folder, deleted, replaced by a folder;
a manifest key set to a value of another type; a foreign Parquet table, or a copy of a batch,
written under a batch index in or beyond the sweep's; the ``batches`` or ``timeseries`` folder
replaced by a file. Found here: a batch file beyond the sweep's batches made ``load_results``
raise pyarrow's ``ArrowInvalid`` (a foreign table) or return a run twice (a copied batch); a
flipped bit in a batch's data pages was read as a different number and kept (each table now
carries the SHA-256 of its content, ``marine.sweep.store.content_digest``; a file that no longer
matches it counts as damaged and is recomputed).

Each case runs in the isolated worker of :mod:`isolate`. Seeded: ``MARINE_FUZZ_SEED``;
``MARINE_FUZZ_SWEEP`` cases.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, event, given, note, seed, settings
from hypothesis import strategies as st

from marine.sweep import run_sweep

from .isolate import Isolated, describe

pytestmark = pytest.mark.slow

FUZZ_SEED = int(os.environ.get("MARINE_FUZZ_SEED", "20261216"))
N_CASES = int(os.environ.get("MARINE_FUZZ_SWEEP", "10"))

# the fault tests' sweep: 6 runs of 40 s in 3 batches of 2; runs 1 and 4 keep their time series
TINY = (Path(__file__).resolve().parents[1] / "data" / "tiny_dp_sweep.toml").read_text()

RESUME = """
from pathlib import Path

import pyarrow.parquet as pq

from marine.sweep import load_results, run_sweep
from marine.sweep.store import content_digest

out, ref = Path(out), Path(ref)
run_sweep(scenario, out, resume=True, summarise=False)


def artefacts(d):
    files = sorted([*(d / "batches").glob("*.parquet"), *(d / "timeseries").glob("*.parquet")])
    return {str(f.relative_to(d)): content_digest(pq.read_table(f)) for f in files}


got, want = artefacts(out), artefacts(ref)
if sorted(got) != sorted(want):
    raise AssertionError(f"resumed folder holds {sorted(got)}, the reference {sorted(want)}")
differ = [name for name in want if got[name] != want[name]]
if differ:
    raise AssertionError(f"resumed tables differ from the reference: {differ}")
runs = load_results(out).column("run").to_pylist()
if runs != list(range(6)):
    raise AssertionError(f"load_results gives runs {runs}")
result = None
"""

OPS = ["flip", "truncate", "zero", "empty", "swap", "delete", "folder", "manifest", "foreign", "copy", "subfile"]
ODD_VALUES = [None, 1.5, "x", [1], {"a": 1}, -1, 10**30, True, ""]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    d = tmp_path_factory.mktemp("ref")
    (d / "tiny.toml").write_text(TINY)
    run_sweep(d / "tiny.toml", d / "out", summarise=False)
    return d / "tiny.toml", d / "out"


def damage(out: Path, op: str, pick: int, k: int) -> str:
    """Apply one damage to the folder ``out``; returns what was done (for the failure message)."""
    files = sorted(f for f in out.rglob("*") if f.is_file())
    f = files[pick % len(files)]
    name = str(f.relative_to(out))
    raw = bytearray(f.read_bytes())
    if op == "flip" and raw:
        for j in range(1 + k % 8):
            raw[(k * 7919 + j * 104729) % len(raw)] ^= 1 << (j % 8)
        f.write_bytes(raw)
    elif op == "truncate":
        f.write_bytes(raw[: k % (len(raw) + 1)])
    elif op == "zero" and raw:
        i = k % len(raw)
        raw[i : i + 16] = bytes(len(raw[i : i + 16]))
        f.write_bytes(raw)
    elif op == "empty":
        f.write_bytes(b"")
    elif op == "swap":
        f.write_bytes(files[k % len(files)].read_bytes())
        name += f" <- {files[k % len(files)].relative_to(out)}"
    elif op == "delete":
        f.unlink()
    elif op == "folder":
        f.unlink()
        f.mkdir()
    elif op == "manifest":
        m = json.loads((out / "manifest.json").read_text())
        key = [*sorted(m), "extra"][k % (len(m) + 1)]
        m[key] = ODD_VALUES[k % len(ODD_VALUES)]
        (out / "manifest.json").write_text(json.dumps(m))
        name = f"manifest.json[{key!r}] = {m[key]!r}"
    elif op in ("foreign", "copy"):
        target = out / "batches" / f"batch-{k % 6:06d}.parquet"
        if op == "foreign":
            pq.write_table(pa.table({"run": [k % 7], "y": ["a"]}), target)
        else:
            target.write_bytes((out / "batches" / "batch-000000.parquet").read_bytes())
        name = str(target.relative_to(out))
    elif op == "subfile":
        sub = out / ("batches", "timeseries")[k % 2]
        shutil.rmtree(sub)
        sub.write_bytes(b"not a folder")
        name = str(sub.relative_to(out))
    return f"{op} {name} (k={k})"


@seed(FUZZ_SEED + 20)
@settings(
    max_examples=N_CASES,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(op=st.sampled_from(OPS), pick=st.integers(0, 1000), k=st.integers(0, 100_000))
def test_resume_a_damaged_folder(
    isolated: Isolated,
    tmp_path_factory: pytest.TempPathFactory,
    reference: tuple[Path, Path],
    op: str,
    pick: int,
    k: int,
) -> None:
    scenario, ref = reference
    out = tmp_path_factory.mktemp("d") / "out"
    shutil.copytree(ref, out)
    what = damage(out, op, pick, k)
    note(what)
    res = isolated.exec(RESUME, timeout=180.0, scenario=str(scenario), out=str(out), ref=str(ref))
    event(res.status if res.status != "raised" else f"raised {res.exc_type}")
    assert res.clean, describe(what, res)


def test_the_damage_reaches_every_kind_of_file(reference: tuple[Path, Path]) -> None:
    # the folder the cases damage holds a manifest, batches and kept time series
    _, ref = reference
    names: list[Any] = sorted(str(f.relative_to(ref)) for f in ref.rglob("*") if f.is_file())
    assert names == [
        "batches/batch-000000.parquet",
        "batches/batch-000001.parquet",
        "batches/batch-000002.parquet",
        "manifest.json",
        "timeseries/run-000001.parquet",
        "timeseries/run-000004.parquet",
    ]
