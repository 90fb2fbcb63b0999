"""Performance metrics (Rust core: ``marine_core::metrics``).

* ISE (thesis Ch. 5): ``1/(t_f - t_0) int e(t)^2 dt`` (trapezoidal rule);
* RMS; roll reduction RR = RSR (eq 3.86) ``100 (1 - rms(controlled)/rms(uncontrolled))`` %;
* maximum horizontal excursion from the set-point.

:class:`Metric` declares a number a scenario kind reports per run (name, unit, meaning); each kind
declares its tuple once, next to the code that computes it, and ``marine run`` and ``marine sweep``
both report it (:mod:`marine.kinds`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from marine import _core

__all__ = ["Metric", "declare", "dp_metrics", "ise", "max_excursion", "pick", "rms", "roll_reduction", "rsr"]

_F = npt.NDArray[np.float64]


def _a(x: npt.ArrayLike) -> _F:
    return np.ascontiguousarray(x, dtype=np.float64)


@dataclass(frozen=True)
class Metric:
    """One number a scenario kind reports per run: name, SI unit (``"1"`` for a ratio or a count,
    ``"%"``; ``"deg"`` only for names ending ``_deg``) and what it is."""

    name: str
    unit: str
    description: str
    #: reported only when the scenario asks for it (e.g. capability's time-domain limits)
    optional: bool = False


def declare(*rows: tuple[str, str, str] | tuple[str, str, str, bool]) -> tuple[Metric, ...]:
    """Metric declarations from ``(name, unit, description[, optional])`` rows."""
    return tuple(Metric(*r) for r in rows)


def pick(values: Mapping[str, Any] | object, declared: tuple[Metric, ...]) -> dict[str, float]:
    """The declared metrics, in declaration order and as floats, from a mapping that holds them or
    an object with one attribute per metric (a frozen result class of ``marine._core``); an
    optional metric absent from ``values`` is left out.

    Examples
    --------
    >>> from marine.metrics import declare, pick
    >>> pick({"b": 2, "a": 1}, declare(("a", "m", "first"), ("b", "m", "second")))
    {'a': 1.0, 'b': 2.0}
    """
    if isinstance(values, Mapping):
        return {m.name: float(values[m.name]) for m in declared if not (m.optional and m.name not in values)}
    return {
        m.name: float(getattr(values, m.name)) for m in declared if not (m.optional and not hasattr(values, m.name))
    }


def ise(t: npt.ArrayLike, e: npt.ArrayLike) -> float:
    """Integral of squared error per unit time, ``1/(t_f - t_0) int e^2 dt``.

    Parameters
    ----------
    t : sample times, s, strictly increasing, shape (n,)
    e : error samples (any unit), shape (n,)

    Returns
    -------
    float
        ISE in unit^2 (constant e = 0.1 gives 0.01; a unit sine over whole periods 0.5).
    """
    return _core.sim.ise(_a(t), _a(e))


def rms(x: npt.ArrayLike) -> float:
    """Root mean square ``sqrt(mean(x^2))`` of the samples."""
    return _core.sim.rms(_a(x))


def roll_reduction(controlled: npt.ArrayLike, uncontrolled: npt.ArrayLike) -> float:
    """RR = ``100 (1 - rms(controlled) / rms(uncontrolled))``, percent (Sec 3.1.8)."""
    return _core.sim.roll_reduction(_a(controlled), _a(uncontrolled))


def rsr(controlled: npt.ArrayLike, uncontrolled: npt.ArrayLike) -> float:
    """RSR = ``100 (1 - S_c / S_u)`` with S the RMS roll (eq 3.86), percent; equals RR."""
    return _core.sim.roll_reduction(_a(controlled), _a(uncontrolled))


def max_excursion(
    north: npt.ArrayLike, east: npt.ArrayLike, north_ref: npt.ArrayLike, east_ref: npt.ArrayLike
) -> float:
    """Largest horizontal distance to the reference, m."""
    return _core.sim.max_excursion(_a(north), _a(east), _a(north_ref), _a(east_ref))


def dp_metrics(channels: dict[str, _F], t0: float = 0.0) -> dict[str, float]:
    """DP metrics of a simulation result from ``t0`` (s) on (a helper for a :class:`~marine.sim.SimResult`;
    ``marine run`` and ``marine sweep`` report the core's ``DP_METRIC_NAMES`` of the run instead,
    :data:`marine.dp_runner.METRICS`).

    Parameters
    ----------
    channels : mapping with ``t``, ``north``, ``east``, ``psi`` and ``*_ref`` arrays (SI, rad)
    t0 : start of the evaluation window, s

    Returns
    -------
    dict
        ``ise_north`` (m^2), ``ise_east`` (m^2), ``ise_psi`` (rad^2, error wrapped to [-pi, pi)),
        ``rms_north``, ``rms_east`` (m), ``rms_psi_deg``, ``max_excursion`` (m).
    """
    t = channels["t"]
    sel = t >= t0
    en = channels["north_ref"][sel] - channels["north"][sel]
    ee = channels["east_ref"][sel] - channels["east"][sel]
    ep = np.angle(np.exp(1j * (channels["psi_ref"][sel] - channels["psi"][sel])))
    ts = t[sel]
    return {
        "ise_north": ise(ts, en),
        "ise_east": ise(ts, ee),
        "ise_psi": ise(ts, ep),
        "rms_north": rms(en),
        "rms_east": rms(ee),
        "rms_psi_deg": float(np.rad2deg(rms(ep))),
        "max_excursion": max_excursion(
            channels["north"][sel], channels["east"][sel], channels["north_ref"][sel], channels["east_ref"][sel]
        ),
    }
