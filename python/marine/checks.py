"""Argument checks of the functions written in Python (the core checks its own arguments).

Each check returns the value converted (a float, a contiguous float64 array) or raises one
:class:`~marine.errors.ConfigError` that names the argument, the value and what was expected;
:func:`finite_result` raises a :class:`~marine.errors.NumericalError` naming the first
non-finite entry of a result. This module imports only numpy and :mod:`marine.errors`, so any
module may use it.
"""

from __future__ import annotations

import math
import operator
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from marine.errors import ConfigError, NumericalError

__all__ = ["array", "complex_array", "finite_result", "integer", "number"]

_F = npt.NDArray[np.float64]


def _bounds(lo: float, hi: float, lo_open: bool, hi_open: bool) -> str:
    if lo == -math.inf and hi == math.inf:
        return "a finite number"
    if hi == math.inf:
        return f"a finite number {'>' if lo_open else '>='} {lo:g}"
    if lo == -math.inf:
        return f"a finite number {'<' if hi_open else '<='} {hi:g}"
    return f"a finite number in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def _inside(x: float, lo: float, hi: float, lo_open: bool, hi_open: bool) -> bool:
    above = x > lo if lo_open else x >= lo
    below = x < hi if hi_open else x <= hi
    return math.isfinite(x) and above and below


def number(
    name: str,
    value: float,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a float, finite and within ``[lo, hi]`` (open ends with ``lo_open`` / ``hi_open``).

    Examples
    --------
    >>> from marine.checks import number
    >>> number("h", 0.1, 0.0, lo_open=True)
    0.1
    """
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected {_bounds(lo, hi, lo_open, hi_open)}, got {value!r}") from None
    if not _inside(x, lo, hi, lo_open, hi_open):
        what = _bounds(lo, hi, lo_open, hi_open) + (f" {unit}" if unit else "")
        raise ConfigError(f"{name}: expected {what}, got {value!r}")
    return x


def integer(name: str, value: int, lo: int = 0, hi: int = 2**64 - 1) -> int:
    """``value`` as an int in ``[lo, hi]`` (bools refused).

    Examples
    --------
    >>> from marine.checks import integer
    >>> integer("seed", 7)
    7
    """
    try:
        if isinstance(value, bool):
            raise TypeError
        n = operator.index(value)
    except TypeError:
        raise ConfigError(f"{name}: expected an integer in [{lo}, {hi}], got {value!r}") from None
    if not lo <= n <= hi:
        raise ConfigError(f"{name}: expected an integer in [{lo}, {hi}], got {n}")
    return n


def array(
    name: str,
    value: npt.ArrayLike,
    *,
    ndim: int | None = None,
    size: int | None = None,
    min_size: int = 0,
    lo: float = -math.inf,
    hi: float = math.inf,
    lo_open: bool = False,
) -> _F:
    """``value`` as a contiguous float64 array of ``ndim`` dimensions (1-D: ``size`` entries, at
    least ``min_size``), every entry finite and within ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``).

    Examples
    --------
    >>> from marine.checks import array
    >>> array("omega", [0.5, 1.0], ndim=1, lo=0.0, lo_open=True).tolist()
    [0.5, 1.0]
    """
    try:
        a = np.ascontiguousarray(np.asarray(value, dtype=np.float64))
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected an array of finite numbers, got {value!r:.80}") from None
    if ndim is not None and a.ndim != ndim:
        raise ConfigError(f"{name}: expected a {ndim}-D array, got shape {a.shape}")
    n = a.shape[0] if a.ndim else 1
    if size is not None and n != size:
        raise ConfigError(f"{name}: expected {size} entries, got shape {a.shape}")
    if n < min_size:
        raise ConfigError(f"{name}: expected at least {min_size} entries, got shape {a.shape}")
    ok = np.isfinite(a) & (a > lo if lo_open else a >= lo) & (a <= hi)
    if not np.all(ok):
        i = tuple(int(j) for j in np.argwhere(~ok)[0])
        where = f"{name}[{', '.join(map(str, i))}]" if i else name
        raise ConfigError(f"{where}: expected {_bounds(lo, hi, lo_open, False)}, got {a[i].item()!r}")
    return a


def complex_array(name: str, value: npt.ArrayLike, *, nonzero: bool = False) -> npt.NDArray[np.complex128]:
    """``value`` as a complex128 array, every entry finite (real and imaginary part) and, with
    ``nonzero``, not zero.

    Examples
    --------
    >>> from marine.checks import complex_array
    >>> complex_array("s", [0.5j, 1.0]).tolist()
    [0.5j, (1+0j)]
    """
    try:
        a = np.asarray(value, dtype=np.complex128)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected an array of finite complex numbers, got {value!r:.80}") from None
    ok = np.isfinite(a) & (a != 0) if nonzero else np.isfinite(a)
    if not np.all(ok):
        i = tuple(int(j) for j in np.argwhere(~ok)[0])
        where = f"{name}[{', '.join(map(str, i))}]" if i else name
        what = "finite non-zero complex numbers" if nonzero else "finite complex numbers"
        raise ConfigError(f"{where}: expected {what}, got {a[i].item()!r}")
    return a


_A = TypeVar("_A", bound="np.ndarray[Any, Any]")


def finite_result(context: str, value: _A) -> _A:
    """``value`` unchanged when every entry is finite; otherwise a NumericalError naming ``context``
    and the first non-finite entry (an overflow of finite arguments).

    Examples
    --------
    >>> import numpy as np
    >>> from marine.checks import finite_result
    >>> finite_result("rms", np.array([1.0])).tolist()
    [1.0]
    """
    a = np.asarray(value)
    if not np.all(np.isfinite(a)):
        i = tuple(int(j) for j in np.argwhere(~np.isfinite(a))[0])
        raise NumericalError(
            f"{context}: the result is not finite at {i or 'the scalar'} ({a[i].item()!r}); the arguments overflow it"
        )
    return value
