"""DP controllers: DTVSC of Theorem 1 (thesis Sec 4.4), reference filter, PID baseline.

Velocities in m/s and rad/s, forces in N and N m, angles in rad. ``tau_bar`` of the DTVSC is a
velocity increment per sample; the controllers return the force demand for allocation.
:class:`Dtvsc`, :class:`ReferenceFilter` and :class:`Pid` are the Rust classes of ``marine._core.control``
(``help(Dtvsc)`` gives their parameters).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import _core
from marine._core.control import Dtvsc, DtvscStep, PidGains, ReferenceFilter, ReferenceState
from marine.config import per_dof

F64 = npt.NDArray[np.float64]

__all__ = [
    "Dtvsc",
    "DtvscStep",
    "Pid",
    "PidGains",
    "ReferenceFilter",
    "ReferenceState",
    "control_model",
    "pid_pole_placement",
    "velocity_reference",
]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def control_model(M: npt.ArrayLike, D: npt.ArrayLike, h: float) -> tuple[F64, F64]:  # noqa: N803
    """ZOH control model (eqs 4.21-4.23): F = expm(-M^-1 D h), G_0 = int_0^h expm(-M^-1 D s) ds M^-1."""
    return _core.control.dtvsc_control_model(_arr(M), _arr(D), float(h))


def velocity_reference(eta: npt.ArrayLike, eta_d: npt.ArrayLike, eta_d_dot: npt.ArrayLike, k_p: npt.ArrayLike) -> F64:
    """nu* = R(psi)^T (eta_d_dot + K_p (eta_d - eta)) with the heading error wrapped (k_p in 1/s)."""
    return _core.control.velocity_reference(_arr(eta), _arr(eta_d), _arr(eta_d_dot), per_dof("k_p", k_p))


def pid_pole_placement(
    M: npt.ArrayLike,  # noqa: N803
    D: npt.ArrayLike,  # noqa: N803
    w_n: npt.ArrayLike,
    zeta: npt.ArrayLike,
    integral_ratio: float = 0.1,
) -> PidGains:
    """PID gains placing per-DOF poles at (s^2 + 2 zeta w_n s + w_n^2)(s + integral_ratio w_n).

    Parameters
    ----------
    M, D : array_like, shape (3, 3)
        Mass (kg, kg m, kg m^2) and linear damping matrices (SI).
    w_n, zeta : float or array_like, shape (3,)
        Natural frequency (rad/s) and damping ratio (-) per DOF.
    integral_ratio : float
        Integral pole over ``w_n`` (-).

    Returns
    -------
    PidGains
        ``kp``, ``ki``, ``kd`` (3, 3): N/m, N/(m s), N s/m (N m/rad, ... in yaw).
    """
    return _core.control.pid_pole_placement(
        _arr(M), _arr(D), per_dof("w_n", w_n), per_dof("zeta", zeta), float(integral_ratio)
    )


#: The one PID of marine (body-frame station keeping or the thesis' NED MIMO law), a block to step
#: and the controller of :func:`marine.sim.simulate`; see ``help(marine.dp.Pid)``.
Pid = _core.control.Pid
