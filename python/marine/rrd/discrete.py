"""Discrete-time roll-damping controller evaluated per sample in Rust (``marine._core.rrd.DiscreteLti``).

A continuous controller ``delta = -C(s) y`` (y = roll angle, or roll rate for the rate form of
eq 3.35) is realised in state space, discretised at ``ts`` by zero-order hold or Tustin, and
stepped once per sample: ``u = ctrl.step(y)`` returns the rudder command (rad), sign included.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from marine import _core, checks
from marine._core.rrd import DiscreteMatrices
from marine.errors import ConfigError
from marine.rrd.imc import RrdController
from marine.rrd.tf import LtiLike, as_transfer_function

F64 = npt.NDArray[np.float64]

__all__ = ["DiscreteController", "DiscreteMatrices"]

Method = Literal["zoh", "tustin"]


def _arr2(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=np.float64)))


class DiscreteController:
    """A sampled LTI controller: ``x[k+1] = Ad x + Bd y``, ``u = Cd x + Dd y``.

    Parameters
    ----------
    A, B, C, D : continuous-time state-space matrices (C(s) = C (sI - A)^-1 B + D)
    ts : sampling time, s
    method : ``"zoh"`` or ``"tustin"``

    Examples
    --------
    >>> from marine.rrd import DiscreteController
    >>> lag = DiscreteController([[-1.0]], [[1.0]], [[1.0]], [[0.0]], ts=0.1)   # 1/(s + 1)
    >>> round(lag.step(1.0), 12), round(lag.step(1.0), 12)
    (0.0, 0.095162581964)
    """

    def __init__(
        self, A: npt.ArrayLike, B: npt.ArrayLike, C: npt.ArrayLike, D: npt.ArrayLike, ts: float, method: Method = "zoh"
    ) -> None:
        self._lti = _core.rrd.DiscreteLti(_arr2(A), _arr2(B), _arr2(C), _arr2(D), float(ts), method)

    @classmethod
    def from_transfer_function(
        cls, tf: LtiLike, ts: float, method: Method = "zoh", gain: float = 1.0
    ) -> DiscreteController:
        """Controllable-canonical realisation of ``gain * tf`` (must be proper).

        ``tf`` is a :class:`marine.rrd.TransferFunction`, a python-control ``TransferFunction`` /
        ``StateSpace``, a scipy ``lti`` or a ``(num, den)`` pair (:func:`marine.rrd.tf.as_transfer_function`).
        """
        A, B, C, D = as_transfer_function(tf).ss()
        gain = checks.number("gain", gain, -1e12, 1e12)
        return cls(A, B, gain * C, gain * D, ts, method)

    @classmethod
    def from_controller(
        cls, ctrl: RrdController, ts: float, method: Method = "zoh", feedback: Literal["angle", "rate"] = "rate"
    ) -> DiscreteController:
        """Rudder command ``u = -C_phi(s) phi`` (``feedback="angle"``) or ``-C_phidot(s) p`` (``"rate"``)."""
        if feedback not in ("angle", "rate"):
            raise ConfigError(f"feedback: expected 'angle' or 'rate', got {feedback!r}")
        tf = ctrl.c_phi if feedback == "angle" else ctrl.c_phidot
        return cls.from_transfer_function(tf, ts, method, gain=-1.0)

    def step(self, y: float) -> float:
        """One sample of a SISO controller: measurement y -> command u."""
        return self._lti.step(float(y))

    def run(self, y: npt.ArrayLike) -> F64:
        """Run over a sequence (n,) or (n, n_in) from the current state; returns (n,) or (n, n_out)."""
        ya = checks.array("y", y)
        if ya.ndim not in (1, 2) or ya.shape[0] == 0:
            raise ConfigError(f"y: expected a sequence (n,) or (n, n_in) with n >= 1, got shape {ya.shape}")
        out = self._lti.run(np.ascontiguousarray(ya.reshape(ya.shape[0], -1)))
        return out[:, 0] if ya.ndim == 1 and out.shape[1] == 1 else out

    def reset(self) -> None:
        """State to zero."""
        self._lti.reset()

    @property
    def state(self) -> F64:
        """Current controller state."""
        return self._lti.state

    @property
    def ts(self) -> float:
        """Sampling time, s."""
        return self._lti.ts

    def matrices(self) -> DiscreteMatrices:
        """Discrete matrices of the controller.

        Returns
        -------
        DiscreteMatrices
            Frozen result with ``A``, ``B``, ``C``, ``D``: the discrete (Ad, Bd, Cd, Dd),
            ``x[k+1] = A x[k] + B y[k]``, ``u[k] = C x[k] + D y[k]``.
        """
        return self._lti.matrices()
