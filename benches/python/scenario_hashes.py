"""Hashes of every bundled scenario's results, to show that a refactor moved no number.

Runs each bundled scenario (``marine scenarios``) with ``marine run`` into a temporary folder and
prints one line per table (``<scenario>/<file> (rows, cols) <hash>``: a SHA-256 of pandas' row
hashes and the column names, so a Parquet and its CSV give the same hash) and one line per metric
that ``marine run`` reports (``<scenario>: name = value``). Run it on two trees and ``diff`` the
outputs: identical files mean identical tables and metrics. Plots and ``summary.md`` are left out
(their bytes carry the install path and matplotlib's metadata).

Usage (the ``marine`` of the environment it runs in)::

    OPENBLAS_NUM_THREADS=1 python benches/python/scenario_hashes.py > before.txt
"""

from __future__ import annotations

import hashlib
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

import marine.scenarios

METRIC = re.compile(r"^  ([A-Za-z0-9_/]+) = (.*)$")


def table_hash(path: Path) -> tuple[tuple[int, int], str]:
    """Shape and hash of a Parquet or CSV table."""
    df = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    rows = pd.util.hash_pandas_object(df, index=True).to_numpy().tobytes()
    digest = hashlib.sha256(rows + ",".join(map(str, df.columns)).encode()).hexdigest()[:16]
    return (int(df.shape[0]), int(df.shape[1])), digest


def main() -> int:
    names = sorted(p.stem for p in Path(marine.scenarios.__file__).parent.glob("*.toml"))
    marine_cli = Path(sys.executable).with_name("marine")
    failed = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            out = Path(tmp) / name
            run = subprocess.run(
                [str(marine_cli), "run", name, "--out", str(out)],
                capture_output=True,
                text=True,
                env={**os.environ, "OPENBLAS_NUM_THREADS": "1"},
                check=False,
            )
            if run.returncode != 0:
                failed.append(name)
                continue
            for f in sorted(out.rglob("*")):
                if f.suffix in (".parquet", ".csv"):
                    shape, digest = table_hash(f)
                    print(f"{name}/{f.relative_to(out)} {shape} {digest}")
            for line in (run.stdout + run.stderr).splitlines():  # the summary goes to stderr
                m = METRIC.match(line)
                if m:
                    print(f"{name}: {m.group(1)} = {m.group(2)}")
    for name in failed:
        print(f"{name} FAILED", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
