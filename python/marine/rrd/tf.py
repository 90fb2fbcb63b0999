"""A minimal SISO transfer function in polynomial form (numpy coefficient order, highest first).

python-control is not a dependency; everything needed by the roll-damping design (frequency
response on a grid, poles, zeros, products, state-space realisation, closed-loop polynomial)
is a few lines of numpy. The design functions accept any SISO linear system through
:func:`as_transfer_function`: this class, a python-control ``TransferFunction`` or
``StateSpace`` (when the optional ``control`` package is installed), a scipy ``lti`` object
(``scipy.signal.TransferFunction``, ``StateSpace``, ``ZerosPolesGain``) or a ``(num, den)``
pair; :meth:`TransferFunction.to_control` and :meth:`TransferFunction.to_scipy` give the result
back in those libraries' types.

Examples
--------
>>> import scipy.signal as sig
>>> from marine.rrd.tf import as_transfer_function
>>> g = as_transfer_function(sig.TransferFunction([1.0], [1.0, 2.0]))
>>> complex(g(0.0))
(0.5+0j)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from marine import checks
from marine.errors import ConfigError

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

__all__ = ["LtiLike", "TransferFunction", "as_transfer_function", "closed_loop_poles"]


def _trim(p: npt.ArrayLike) -> F64:
    a = np.atleast_1d(np.asarray(p, dtype=np.float64))
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise ConfigError(f"polynomial: expected a finite 1-D coefficient array, got {a}")
    nz = np.flatnonzero(a)
    return a[nz[0] :] if nz.size else np.zeros(1)


@dataclass(frozen=True)
class TransferFunction:
    """G(s) = num(s)/den(s), real coefficients, highest power first (continuous time, s in rad/s).

    Parameters
    ----------
    num, den : array_like
        Polynomial coefficients, highest power first (leading zeros are trimmed).

    Examples
    --------
    >>> from marine.rrd import TransferFunction
    >>> g = TransferFunction([1.0], [1.0, 1.0])
    >>> round(float(abs(g.freqresp([1.0])[0]) ** 2), 12)   # |1/(j + 1)|^2
    0.5
    """

    num: F64
    den: F64

    def __post_init__(self) -> None:
        object.__setattr__(self, "num", _trim(self.num))
        object.__setattr__(self, "den", _trim(self.den))
        if not np.any(self.den):
            raise ConfigError("TransferFunction.den: expected a non-zero polynomial, got 0")

    def __call__(self, s: npt.ArrayLike) -> C128:
        """Evaluate at complex ``s``."""
        sa = np.asarray(s, dtype=np.complex128)
        return np.asarray(np.polyval(self.num, sa) / np.polyval(self.den, sa), dtype=np.complex128)

    def freqresp(self, w: npt.ArrayLike) -> C128:
        """G(j w), ``w`` in rad/s."""
        s = 1j * checks.array("w", w)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            h = self(s)
        return checks.finite_result("freqresp", h)

    def __mul__(self, other: TransferFunction) -> TransferFunction:
        return TransferFunction(
            np.asarray(np.polymul(self.num, other.num), dtype=np.float64),
            np.asarray(np.polymul(self.den, other.den), dtype=np.float64),
        )

    def __neg__(self) -> TransferFunction:
        return TransferFunction(-self.num, self.den)

    def poles(self) -> C128:
        """Roots of the denominator, rad/s."""
        return np.asarray(np.roots(self.den), dtype=np.complex128)

    def zeros(self) -> C128:
        """Roots of the numerator, rad/s."""
        return np.asarray(np.roots(self.num), dtype=np.complex128)

    @property
    def relative_degree(self) -> int:
        """deg(den) - deg(num)."""
        return (self.den.size - 1) - (self.num.size - 1)

    def is_strictly_proper(self) -> bool:
        """True when deg(num) < deg(den)."""
        return self.relative_degree > 0

    def ss(self) -> tuple[F64, F64, F64, F64]:
        """A state-space realisation (A, B, C, D) (scipy.signal.tf2ss, controllable canonical form)."""
        from scipy.signal import tf2ss

        if self.relative_degree < 0:
            raise ConfigError(
                f"TransferFunction: expected a proper transfer function, relative degree {self.relative_degree}"
            )
        A, B, C, D = tf2ss(self.num, self.den)
        return (np.asarray(A, float), np.asarray(B, float), np.asarray(C, float), np.asarray(D, float))

    def to_scipy(self) -> Any:
        """The same system as a ``scipy.signal.TransferFunction``."""
        from scipy.signal import TransferFunction as ScipyTf

        return ScipyTf(self.num, self.den)

    def to_control(self) -> Any:
        """The same system as a python-control ``TransferFunction`` (needs the ``control`` package)."""
        control = _control()
        return control.tf(self.num.tolist(), self.den.tolist())

    def to_state_space(self) -> Any:
        """A python-control ``StateSpace`` realisation (needs the ``control`` package)."""
        control = _control()
        return control.ss(*self.ss())


def _control() -> Any:
    try:
        import control
    except ImportError:
        raise ConfigError(
            "python-control: expected the optional 'control' package (pip install control) for this conversion"
        ) from None
    return control


#: What the design functions accept as a SISO linear system.
LtiLike = Any


def as_transfer_function(sys: LtiLike) -> TransferFunction:
    """A :class:`TransferFunction` from any SISO continuous-time linear system.

    Accepted: a :class:`TransferFunction` (returned as is), an object with ``num`` and ``den``
    polynomials (:class:`marine.rrd.RollPlant`), a python-control ``TransferFunction`` or
    ``StateSpace``, a scipy ``lti`` (``TransferFunction``, ``StateSpace``, ``ZerosPolesGain``),
    or a ``(num, den)`` pair.

    Raises
    ------
    ConfigError
        A MIMO or discrete-time system, or an object that is none of the above.
    """
    if isinstance(sys, TransferFunction):
        return sys
    mod = type(sys).__module__ or ""
    if mod.startswith("control"):
        control = _control()
        dt = getattr(sys, "dt", 0)
        if dt not in (0, None):
            raise ConfigError(f"system: expected a continuous-time system (dt = 0), got dt = {dt}")
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ConfigError(f"system: expected a SISO system, got {sys.noutputs} outputs x {sys.ninputs} inputs")
        if isinstance(sys, control.StateSpace):
            return _from_state_space(sys.A, sys.B, sys.C, sys.D)
        return TransferFunction(
            np.asarray(sys.num[0][0], dtype=np.float64), np.asarray(sys.den[0][0], dtype=np.float64)
        )
    if mod.startswith("scipy.signal"):
        from scipy.signal import StateSpace, lti

        if not isinstance(sys, lti):
            raise ConfigError(f"system: expected a continuous-time scipy lti, got {type(sys).__name__}")
        if isinstance(sys, StateSpace):
            return _from_state_space(sys.A, sys.B, sys.C, sys.D)
        t = sys.to_tf()
        num = np.atleast_2d(np.asarray(t.num, dtype=np.float64))
        if num.shape[0] != 1:
            raise ConfigError(f"system: expected a SISO system, got {num.shape[0]} outputs")
        return TransferFunction(num[0], np.asarray(t.den, dtype=np.float64))
    if hasattr(sys, "num") and hasattr(sys, "den"):
        return TransferFunction(np.asarray(sys.num, dtype=np.float64), np.asarray(sys.den, dtype=np.float64))
    if isinstance(sys, tuple) and len(sys) == 2:
        return TransferFunction(np.asarray(sys[0], dtype=np.float64), np.asarray(sys[1], dtype=np.float64))
    raise ConfigError(
        "system: expected a marine TransferFunction, a python-control TransferFunction/StateSpace, a scipy lti "
        f"or a (num, den) pair, got {type(sys).__name__}"
    )


def _from_state_space(A: npt.ArrayLike, B: npt.ArrayLike, C: npt.ArrayLike, D: npt.ArrayLike) -> TransferFunction:  # noqa: N803
    """num/den of a SISO (A, B, C, D): den = det(sI - A), num = det(sI - A + B C) + (D - 1) den.

    Exact for SISO systems (matrix determinant lemma); coefficients below 1e-12 of the largest
    are rounding and are dropped from the top, so the relative degree comes out right.
    """
    a, b, c, d = (np.atleast_2d(np.asarray(x, dtype=np.float64)) for x in (A, B, C, D))
    if b.shape[1] != 1 or c.shape[0] != 1:
        raise ConfigError(f"system: expected a SISO system, got {c.shape[0]} outputs x {b.shape[1]} inputs")
    if a.size == 0:
        return TransferFunction(d[0], np.ones(1))
    den = np.poly(a)
    num = np.poly(a - b @ c) + (float(d[0, 0]) - 1.0) * den
    big = float(np.max(np.abs(num))) if num.size else 0.0
    lead = 0
    while lead < num.size - 1 and abs(num[lead]) <= 1e-12 * big:
        lead += 1
    return TransferFunction(np.asarray(num[lead:], dtype=np.float64), np.asarray(den, dtype=np.float64))


def closed_loop_poles(c: LtiLike, g: LtiLike) -> C128:
    """Poles of the negative-feedback loop u = -C y around y = G u: roots of Dc Dg + Nc Ng.

    No cancellation is performed, so cancelled plant poles/zeros appear among the roots
    (internal stability). ``c`` and ``g`` are any systems :func:`as_transfer_function` accepts.
    """
    c, g = as_transfer_function(c), as_transfer_function(g)
    a = np.polymul(c.den, g.den)
    b = np.polymul(c.num, g.num)
    n = max(a.size, b.size)
    p = np.pad(a, (n - a.size, 0)) + np.pad(b, (n - b.size, 0))
    return np.asarray(np.roots(_trim(p)), dtype=np.complex128)
