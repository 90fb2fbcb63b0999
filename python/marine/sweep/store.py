"""The file-system side of a sweep folder: atomic writes, the writer lock, one-line errors.

* Every file is written to ``<name>.tmp-<pid>`` in the same folder, flushed to disk
  (``fsync``) and renamed over its final name, so a reader sees either no file or a whole one.
* ``<out>/.lock`` is created with ``O_CREAT | O_EXCL`` and holds the writer's pid and host; a
  second sweep into the same folder is refused while that process lives. A lock whose process
  is gone (same host, ``kill(pid, 0)`` fails with ``ESRCH``) is stale and is taken over; the
  take-over itself is guarded by ``.lock.break`` (also ``O_EXCL``) so two sweeps finding the
  same stale lock cannot both win.
* Every ``OSError`` (disk full, permissions, a file where a folder should be) becomes a
  :class:`SweepIOError` whose one-line message names the path and what to do.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import socket
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from marine.errors import ConfigError, FileError

__all__ = [
    "SweepIOError",
    "SweepLock",
    "SweepLockedError",
    "content_digest",
    "io_errors",
    "read_table_or_none",
    "remove_temporaries",
    "stored_digest",
    "write_atomic",
    "write_table",
]


class SweepIOError(FileError):
    """A sweep could not read or write a file of its result folder; the message says what to do."""


class SweepLockedError(SweepIOError):
    """Another live sweep holds the result folder's lock."""


def _advice(err: OSError) -> str:
    if err.errno == errno.ENOSPC:
        return "free space on that file system (or choose another --out), then rerun with --resume"
    if err.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return "make the folder writable (or choose another --out), then rerun with --resume"
    return "fix the cause, then rerun with --resume"


@contextmanager
def io_errors(path: Path, action: str) -> Iterator[None]:
    """Turn an ``OSError`` raised inside the block into a one-line :class:`SweepIOError`."""
    try:
        yield
    except SweepIOError:
        raise
    except OSError as err:
        why = err.strerror or str(err)
        raise SweepIOError(f"{path}: could not {action} ({why}); {_advice(err)}") from err


def write_atomic(path: Path, write: Callable[[Path], object]) -> None:
    """Write ``path`` via ``write(tmp)`` + fsync + rename; an error removes the temporary file."""
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    try:
        with io_errors(path, "write"):
            write(tmp)
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_json(path: Path, data: dict[str, Any]) -> None:
    """Atomically write ``data`` as indented JSON."""
    write_atomic(path, lambda p: p.write_text(json.dumps(data, indent=2), encoding="utf-8"))


def remove_temporaries(folder: Path) -> None:
    """Remove ``*.tmp-<pid>`` files left by a killed writer (call with the lock held)."""
    if folder.is_dir():
        for f in folder.glob("*.tmp-*"):
            with io_errors(f, "remove a stale temporary file"):
                f.unlink(missing_ok=True)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, owned by another user
        return True
    return True


def _holder(path: Path) -> dict[str, Any] | None:
    """The lock's record, or None if the file vanished; an unreadable record counts as unknown."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    try:
        rec = json.loads(text)
        return rec if isinstance(rec, dict) else {}
    except json.JSONDecodeError:
        return {}


def _stale(rec: dict[str, Any]) -> bool:
    """A record is stale if it names a pid on this host that no longer runs."""
    pid = rec.get("pid")
    return isinstance(pid, int) and rec.get("host") == socket.gethostname() and not _pid_alive(pid)


class SweepLock:
    """Exclusive writer lock ``<out>/.lock`` (see the module docstring). Use as a context manager."""

    def __init__(self, out: Path) -> None:
        self.path = out / ".lock"
        self._break = out / ".lock.break"
        self.held = False

    def _create(self, path: Path) -> bool:
        rec = json.dumps({"pid": os.getpid(), "host": socket.gethostname()})
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            return False
        try:
            os.write(fd, rec.encode())
        finally:
            os.close(fd)
        return True

    def _locked(self, rec: dict[str, Any]) -> SweepLockedError:
        who = f"pid {rec.get('pid', '?')} on {rec.get('host', '?')}"
        return SweepLockedError(
            f"{self.path}: another sweep ({who}) is writing this folder; wait for it to finish, "
            f"or, if no sweep runs there, delete {self.path} and rerun"
        )

    def acquire(self) -> None:
        """Take the lock, taking over a stale one; :class:`SweepLockedError` if a live sweep holds it."""
        with io_errors(self.path, "create the lock file"):
            for _ in range(3):  # create; or break one stale lock and create again
                if self._create(self.path):
                    self.held = True
                    return
                rec = _holder(self.path)
                if rec is None:
                    continue  # released meanwhile
                if not _stale(rec):
                    raise self._locked(rec)
                if not self._create(self._break):
                    brk = _holder(self._break)
                    if brk is not None and _stale(brk):  # a breaker died mid-way: clear its guard
                        self._break.unlink(missing_ok=True)
                        continue
                    raise self._locked(rec)
                try:
                    again = _holder(self.path)
                    if again is not None and _stale(again):
                        self.path.unlink(missing_ok=True)
                finally:
                    self._break.unlink(missing_ok=True)
            raise self._locked(_holder(self.path) or {})

    def release(self) -> None:
        """Remove the lock if this process holds it."""
        if self.held:
            self.path.unlink(missing_ok=True)
            self.held = False

    def __enter__(self) -> SweepLock:
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


#: Schema-metadata key of the SHA-256 of a table's content (:func:`content_digest`).
DIGEST_KEY = b"marine.content_sha256"


def content_digest(table: pa.Table) -> str:
    """SHA-256 (hex) of a table's columns: names, types and values, as one Arrow IPC stream of
    the table without its schema metadata and with its chunks combined (so the same for the
    table written and the table read back from Parquet)."""
    t = table.replace_schema_metadata(None).combine_chunks()
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, t.schema) as writer:
        for batch in t.to_batches():
            writer.write_batch(batch)
    return hashlib.sha256(sink.getvalue()).hexdigest()


def write_table(table: pa.Table, path: Path) -> str:
    """Write ``table`` to ``path`` as Parquet (atomically, :func:`write_atomic`), with its
    :func:`content_digest` under :data:`DIGEST_KEY` in the schema metadata; returns the digest."""
    digest = content_digest(table)
    meta = dict(table.schema.metadata or {})
    meta[DIGEST_KEY] = digest.encode()
    write_atomic(path, lambda tmp: pq.write_table(table.replace_schema_metadata(meta), tmp))
    return digest


def stored_digest(table: pa.Table) -> str:
    """The digest a table read by :func:`read_table_or_none` carries (checked against its content
    there), or its :func:`content_digest` if it carries none."""
    got = (table.schema.metadata or {}).get(DIGEST_KEY)
    return got.decode(errors="replace") if got is not None else content_digest(table)


def read_table_or_none(path: Path) -> pa.Table | None:
    """The table in ``path``, or None if it is missing, truncated, otherwise unreadable, or damaged:
    its content no longer matches the digest written with it (a file without a digest, from an
    older marine, is taken as it reads)."""
    if not path.is_file():
        return None
    try:
        table = pq.read_table(path)
        want = (table.schema.metadata or {}).get(DIGEST_KEY)
        if want is not None and want != content_digest(table).encode():
            return None
    except (OSError, pa.ArrowException):
        return None
    return table


def load_results(out: str | os.PathLike[str]) -> pa.Table:
    """All batches of a sweep folder as one table sorted by run index."""
    out = Path(out)
    files = sorted((out / "batches").glob("batch-*.parquet"))
    if not files:
        raise ConfigError(f"sweep folder: expected batches/*.parquet in {out}, found none")
    tables: list[pa.Table] = []
    first_hash = b""
    for f in files:
        t = read_table_or_none(f)
        if t is None:
            raise SweepIOError(
                f"{f}: unreadable batch (truncated or damaged); rerun the sweep with --resume to recompute it"
            )
        got = (t.schema.metadata or {}).get(b"marine.sweep_hash", b"")
        if not tables:
            first_hash = got
        elif got != first_hash or not t.schema.equals(tables[0].schema, check_metadata=False):
            raise SweepIOError(
                f"{f}: a batch of sweep {got.decode(errors='replace')[:12] or '?'} with columns "
                f"{t.column_names[:4]}..., expected sweep {first_hash.decode(errors='replace')[:12] or '?'} "
                f"with columns {tables[0].column_names[:4]}... as in {files[0].name}; "
                "remove the files that are not of this sweep"
            )
        tables.append(t)
    table = pa.concat_tables(tables).sort_by("run")
    runs = table.column("run").to_pylist() if "run" in table.column_names else None
    if runs is None or len(set(runs)) != len(runs):
        what = "no 'run' column" if runs is None else "a run index twice"
        raise SweepIOError(f"{out}/batches: the batches hold {what}; remove the files that are not of this sweep")
    return table
