"""DP vessel models and thrusters (Rust core: ``marine_core::{vessel, actuator}``).

Three built-in 3-DOF (surge, sway, yaw) models share one type, :class:`Vessel3`:

* ``supply``: linear supply-vessel model (Fossen, Sagatun & Sorensen 1996; MSS ``supply.m``,
  L = 76.2 m), thesis eqs (4.1)-(4.2);
* ``osv``: nonlinear offshore supply vessel (MSS ``osv.m``, Fossen 2021 eqs 6.111-6.116) reduced
  to surge-sway-yaw (Coriolis, blended surge damping, Hoerner cross-flow drag);
* ``cybership3``: CyberShip II data Froude-scaled to an assumed CyberShip 3 length of 2.27 m.

All models obey ``M nu_r_dot + C(nu_r) nu_r + D nu_r + d_NL(nu_r) = tau`` with
``nu_r = nu - [R(psi)^T v_c; 0]``; state ``x = [N, E, psi, u, v, r]`` (m, m, rad, m/s, m/s, rad/s).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from marine._core.vessel import Thruster, Thrusters, ThrustersRun, Vessel3, configuration_matrix, froude_scale

__all__ = [
    "Thruster",
    "Thrusters",
    "ThrustersRun",
    "Vessel3",
    "configuration_matrix",
    "cybership3",
    "froude_scale",
    "osv",
    "supply",
    "thrusters_for",
]


def supply() -> Vessel3:
    """Linear supply-vessel DP model (L = 76.2 m, 6000 t); M symmetrised from MSS ``supply.m``."""
    return Vessel3.builtin("supply")


def osv(surge_blend: Literal["exp", "tanh"] = "exp") -> Vessel3:
    """Nonlinear offshore supply vessel (L = 83 m) reduced to 3 DOF (MSS ``osv.m``).

    ``surge_blend`` chooses sigma of the surge damping ``X = sigma Xu u + (1 - sigma) Xuu |u| u``:
    ``"exp"`` (``exp(-5 u^2)``, default) or ``"tanh"`` (``1 - tanh(u/2)``, current MSS
    ``forceSurgeDamping``); see ``docs/decisions/vessels.md``.
    """
    return Vessel3.builtin("osv", surge_blend)


def cybership3() -> Vessel3:
    """CyberShip 3 from Froude-scaled CyberShip II data (lambda = 2.27 / 1.255)."""
    return Vessel3.builtin("cybership3")


def thrusters_for(vessel: str, azimuth_angles: npt.ArrayLike | None = None) -> Thrusters:
    """The default thruster layout of a built-in vessel.

    Parameters
    ----------
    vessel : ``"supply"`` (Table 4.1 six-thruster layout), ``"osv"`` or ``"cybership3"``
    azimuth_angles : fixed angles of the supply vessel's two azimuths, rad (default +-45 deg)
    """
    if vessel == "supply":
        a = np.deg2rad([45.0, -45.0]) if azimuth_angles is None else np.asarray(azimuth_angles, dtype=np.float64)
        return Thrusters.supply_table_4_1(float(a[0]), float(a[1]))
    if vessel == "osv":
        return Thrusters.osv()
    if vessel in ("cybership3", "cs3"):
        return Thrusters.cybership3()
    from marine.errors import ConfigError

    raise ConfigError(f"vessel: expected one of ['supply', 'osv', 'cybership3'], got {vessel!r}")
