"""Every module of the package imports on its own, first, in a fresh interpreter state: no import
cycle is hidden by the order in which other modules happen to be imported (issue 16).

One subprocess preloads the third-party libraries (a cycle inside marine does not depend on them),
then forks one child per module; the child imports that module with no ``marine`` module loaded
and exits 0, or prints the traceback and exits 1.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = r"""
import importlib, os, sys, traceback
import numpy, pandas, pyarrow, pyarrow.parquet, pydantic, matplotlib  # noqa: F401  (shared, preloaded)
assert not any(m == "marine" or m.startswith("marine.") for m in sys.modules)
failed = []
for name in sys.argv[1:]:
    pid = os.fork()
    if pid == 0:
        try:
            importlib.import_module(name)
        except BaseException:
            traceback.print_exc()
            os._exit(1)
        os._exit(0)
    _, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        failed.append(name)
print("FAILED", " ".join(failed))
"""


def _modules() -> list[str]:
    spec = importlib.util.find_spec("marine")
    assert spec is not None and spec.submodule_search_locations
    root = Path(next(iter(spec.submodule_search_locations)))
    names = []
    for p in sorted(root.rglob("*.py")):
        parts = list(p.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__main__":  # runs the CLI
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        names.append(".".join(parts))
    return names


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_every_module_imports_first_on_its_own() -> None:
    names = _modules()
    assert {"marine", "marine.sweep.engine", "marine.sweep.distributed", "marine.sweep.summary"} <= set(names)
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, *names],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert proc.returncode == 0, proc.stderr
    failed = proc.stdout.strip().splitlines()[-1].split()[1:]
    assert not failed, f"modules that do not import on their own: {failed}\n{proc.stderr}"
