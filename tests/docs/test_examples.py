"""The paired examples: every ``examples/python/<feature>.py`` has its ``examples/rust/<feature>.rs``
twin registered as a cargo example, and runs (``make examples`` also runs the Rust ones)."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PY = sorted((ROOT / "examples" / "python").glob("*.py"))
RS = sorted((ROOT / "examples" / "rust").glob("*.rs"))


def test_examples_are_paired_and_registered() -> None:
    assert {p.stem for p in PY} == {p.stem for p in RS} >= {"waves", "allocation", "capability", "dp_loop", "fdi"}
    cargo = tomllib.loads((ROOT / "crates" / "marine-core" / "Cargo.toml").read_text(encoding="utf-8"))
    registered = {e["name"]: e["path"] for e in cargo.get("example", [])}
    for p in RS:
        assert registered.get(p.stem) == f"../../examples/rust/{p.name}", f"{p.name} is not a cargo example"
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert all(p.stem in makefile.split("EXAMPLES :=")[1].splitlines()[0] for p in PY)


@pytest.mark.parametrize("path", PY, ids=[p.stem for p in PY])
def test_python_example_runs(path: Path, tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run(
        [sys.executable, str(path)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip(), f"{path.name} printed nothing"
