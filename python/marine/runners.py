"""``marine run`` and ``marine validate`` of a scenario file, and the output folder of a run.

A scenario file's top-level ``kind`` selects its :class:`marine.kinds.Kind`; the kind validates the
file into its model (:meth:`~marine.kinds.Kind.validate`), then ``run(scenario, out, seed, source)``
writes its results (Parquet/CSV tables, PNG plots, a Markdown summary) into ``out``, and
``check(scenario, seed, source)`` builds every model object (the Rust constructors check their own
invariants) without simulating.

Results are written into a temporary sibling folder of ``out`` and renamed to ``out`` when the run
has finished (:func:`staged_output`): a refused or failed run leaves nothing behind, a killed run
leaves only a hidden ``.NAME.*.partial`` sibling and never a half-written ``out``. An existing
non-empty ``out`` is refused unless ``force``; then it is replaced only after the new results are
complete.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from marine import kinds
from marine.config import bundled_scenarios, load_toml, resolve_scenario
from marine.errors import ConfigError
from marine.kinds import KINDS, Kind
from marine.results import RunResult

__all__ = [
    "KINDS",
    "RunResult",
    "bundled_scenarios",
    "check_scenario",
    "resolve_scenario",
    "run_scenario",
    "staged_output",
]


def _load(name_or_path: str) -> tuple[Path, Kind[Any], dict[str, Any]]:
    """The file, its kind and its contents (without ``[sweep]``)."""
    path = resolve_scenario(name_or_path)
    data = load_toml(path)
    data.pop("sweep", None)  # a [sweep] table is for `marine sweep`; one run ignores it
    return path, kinds.get(data.get("kind"), path), data


def check_scenario(name_or_path: str, seed: int | None = None) -> str:
    """Validate a scenario file and build its models without simulating; returns its kind."""
    path, kind, data = _load(name_or_path)
    kind.check(kind.validate(data, str(path)), seed, str(path))
    return kind.name


def run_scenario(
    name_or_path: str, out: str | os.PathLike[str], seed: int | None = None, force: bool = False
) -> RunResult:
    """Load, validate and run a scenario file; results go into ``out`` (see :func:`staged_output`:
    ``out`` is checked before the file's sections are)."""
    path, kind, data = _load(name_or_path)
    out = Path(out)
    with staged_output(out, force) as tmp:
        res = kind.run(kind.validate(data, str(path)), tmp, seed, str(path))
    return RunResult(out=out, files=[out / f.relative_to(tmp) for f in res.files], summary=res.summary)


# --------------------------------------------------------------------------- output folder


def _refuse_out(out: Path, force: bool) -> None:
    if out.is_symlink() and not out.exists():
        raise ConfigError(
            f"--out {str(out)!r}: expected a folder, got a broken symbolic link: remove it or choose another --out"
        )
    if out.exists() and not out.is_dir():
        raise ConfigError(
            f"--out {str(out)!r}: expected a folder, got an existing file: remove it or choose another --out"
        )
    if out.is_dir() and not force and any(out.iterdir()):
        raise ConfigError(
            f"--out {str(out)!r}: expected a new or empty folder, got a non-empty one: "
            "pass --force to replace it, or choose another --out"
        )


@contextmanager
def staged_output(out: Path, force: bool = False) -> Iterator[Path]:
    """A fresh temporary sibling folder of ``out``, renamed to ``out`` when the block succeeds.

    ``out`` is checked first (an existing file, or a non-empty folder without ``force``, is a
    :class:`ConfigError`) so that nothing is created for a refused run. On any exception
    (including KeyboardInterrupt) the temporary folder and the parents created for it are removed
    and ``out`` is left as it was. With ``force`` an existing ``out`` is moved aside, the new folder
    renamed into place, and the old one deleted (two renames: ``out`` is never half-written).
    """
    out = Path(os.path.abspath(out))
    _refuse_out(out, force)
    missing = []
    p = out.parent
    while not p.exists():
        missing.append(p)
        p = p.parent
    created: list[Path] = []
    tmp: Path | None = None
    try:
        try:
            for d in reversed(missing):
                d.mkdir()
                created.append(d)
            tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent))
        except OSError as err:  # name the folder asked for, not the temporary sibling
            err.filename = str(out)
            raise
        yield tmp
        _refuse_out(out, force)  # again: something may have appeared while running
        if out.is_dir():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".old", dir=out.parent))
            os.rename(out, old / "previous")  # same file system: atomic
            os.rename(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, out)
        tmp = None
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
            for d in reversed(created):
                try:
                    d.rmdir()
                except OSError:
                    break
