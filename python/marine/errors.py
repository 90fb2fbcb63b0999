"""Exception hierarchy of marine.

Every error raised by marine derives from :class:`MarineError`. The Rust core maps its three
error families onto the subclasses below (see ``crates/marine-py/src/errors.rs``). This module
must not import ``marine._core``: the extension imports it.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Iterator
from contextlib import contextmanager
from os import PathLike

__all__ = [
    "ConfigError",
    "FileError",
    "MarineError",
    "NumericalError",
    "SolverError",
    "describe_os_error",
    "file_errors",
]


class MarineError(Exception):
    """Base class of every marine error."""


class ConfigError(MarineError, ValueError):
    """Invalid input: the message names the field, the value and what was expected."""


class NumericalError(MarineError, ArithmeticError):
    """Numerical failure (non-positive-definite covariance, singular matrix, non-finite state)."""


class SolverError(MarineError, RuntimeError):
    """An iterative solver (QP, optimiser, root finder) did not converge."""


class FileError(MarineError, OSError):
    """A file or folder could not be read or written (a missing folder, permissions, a full disk):
    the message names the path, the fault and what to do. An :class:`OSError` too, so code that
    catches ``OSError`` around a write still does."""


_ADVICE = {
    errno.ENOSPC: "free some disk space, or write to another disk",
    errno.EDQUOT: "free some space within your quota, or write to another disk",
    errno.EACCES: "choose a folder you can write to, or fix its permissions",
    errno.EPERM: "choose a folder you can write to, or fix its permissions",
    errno.EROFS: "the file system is read-only: write to a writable one",
    errno.EEXIST: "a file is in the way: remove it or choose another path",
    errno.ENOTDIR: "a part of the path is a file, not a folder: choose another path",
    errno.EISDIR: "a folder is where a file is needed: choose another path",
    errno.ENOENT: "check that the path exists",
    errno.ENAMETOOLONG: "choose a shorter path",
    errno.EMFILE: "too many open files: raise the limit (ulimit -n) or close other programs",
}


def describe_os_error(err: OSError) -> str:
    """One line naming the path, the fault and what to do, for any :class:`OSError`.

    Examples
    --------
    >>> import errno
    >>> describe_os_error(FileNotFoundError(errno.ENOENT, "No such file or directory", "/no/a.csv"))
    "'/no/a.csv': No such file or directory (ENOENT): check that the path exists"
    """
    what = err.strerror or str(err) or type(err).__name__
    names = [str(n) for n in (err.filename, err.filename2) if n is not None]
    where = " -> ".join(repr(n) for n in names) if names else "(no path)"
    code = errno.errorcode.get(err.errno or -1)
    advice = _ADVICE.get(err.errno or -1, "check the path and try again")
    return f"{where}: {what}{f' ({code})' if code else ''}: {advice}"


@contextmanager
def file_errors(path: str | PathLike[str] | None = None) -> Iterator[None]:
    """Turns an :class:`OSError` raised inside the block into a :class:`FileError`
    (:func:`describe_os_error`, naming ``path`` when the error itself names none, as pyarrow's do;
    the original error is its ``__cause__``, its ``errno`` is kept).

    Examples
    --------
    >>> from pathlib import Path
    >>> with file_errors():
    ...     Path("/no/a.csv").write_text("x")
    Traceback (most recent call last):
    ...
    marine.errors.FileError: '/no/a.csv': No such file or directory (ENOENT): check that the path exists
    """
    try:
        yield
    except FileError:
        raise
    except OSError as err:
        if err.filename is None and path is not None:
            err.filename = os.fspath(path)
        e = FileError(describe_os_error(err))
        e.errno = err.errno  # no strerror: str(e) stays the one line
        raise e from err
