"""Linear-model estimate of the roll reduction RR(phi) of a roll-damping loop (Sec 3.1.8, Table 3.2).

Open-loop wave-induced roll from the seakeeping model of Sec 3.1.2 (spec §1.3, §1.7, §2.2), computed
on the wave-frequency grid (no encounter-spectrum singularity)::

    S(w)        = A/w^5 exp(-B/w^4),  A = 172.75 Hs^2/T1^4,  B = 691/T1^4        (eq 2.7, MPM)
    S_slope(w)  = w^4/g^2 S(w)                                                (eq 2.8)
    w_e         = w - w^2 U cos(chi)/g                                         (eq 2.19)
    R_phi       = sin(chi) w0^2 / (w0^2 - w_e^2 + j 2 zeta w0 w_e)             (eq 3.16)
    var_ol      = int |R_phi|^2 S_slope dw,   var_cl = int |S(j|w_e|)|^2 |R_phi|^2 S_slope dw
    RR          = 100 (1 - sqrt(var_cl/var_ol))   %

This treats the wave roll as an output disturbance of the LINEAR loop (phi = S phi_wave): it is the
linear estimate, not the thesis' nonlinear time-domain evaluation (Fig 3.8), which needs the
nonlinear vessel model. |S(-jw)| = |S(jw)| is used for the negative encounter frequencies. The
spectrum, the encounter frequency and the RAO are those of :mod:`marine.waves` and
:mod:`marine.seakeeping` (the core's).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from marine.seakeeping import KNOT, WAVE_OMEGA_MAX, roll_rao
from marine.waves import encounter_frequency, spectrum

F64 = npt.NDArray[np.float64]

__all__ = ["roll_reduction_linear", "roll_variance"]


def roll_variance(
    chi: float,
    s_of_w: Callable[[F64], npt.NDArray[np.complex128]] | None = None,
    hs: float = 1.0,
    t1: float = 7.5,
    speed: float = 15 * KNOT,
    w0: float = 0.95718,
    zeta: float = 0.122,
    w_grid: F64 | None = None,
) -> float:
    """Roll variance, rad^2, open loop (``s_of_w = None``) or through |S(j|w_e|)|^2.

    Defaults: Table 3.2 setting (Hs = 1 m, T1 = 7.5 s [ASSUMED, §8 #30], U = 15 kn, zeta = 0.122 of
    Table 3.1 at 15 kn) and the seakeeping roll frequency w0 = 0.95718 rad/s that reproduces Fig 3.4
    (§8 #5). Wave-frequency grid default: 20000 points on [0.05, ``WAVE_OMEGA_MAX``] rad/s (the
    cut-off shared with the time-domain runs, :data:`marine.seakeeping.WAVE_OMEGA_MAX`).
    """
    w = np.linspace(0.05, WAVE_OMEGA_MAX, 20000) if w_grid is None else np.ascontiguousarray(w_grid, dtype=np.float64)
    r = roll_rao(w, chi, speed, w0, zeta)
    we = encounter_frequency(w, speed, chi)
    dens = np.abs(r) ** 2 * spectrum("mpm", hs, t1=t1).slope_density(w)
    if s_of_w is not None:
        dens = dens * np.abs(s_of_w(np.abs(we))) ** 2
    return float(np.trapezoid(dens, w))


def roll_reduction_linear(chi: float, s_of_w: Callable[[F64], npt.NDArray[np.complex128]], **kw: float) -> float:
    """RR(phi) = 100 (1 - rms_cl/rms_ol), %, linear estimate (see the module docstring)."""
    return 100.0 * (1.0 - math.sqrt(roll_variance(chi, s_of_w, **kw) / roll_variance(chi, None, **kw)))  # type: ignore[arg-type]
