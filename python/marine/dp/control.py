"""DP controllers: DTVSC of Theorem 1 (thesis Sec 4.4), reference filter, PID baseline.

Velocities in m/s and rad/s, forces in N and N m, angles in rad. ``tau_bar`` of the DTVSC is a
velocity increment per sample; the controllers return the force demand for allocation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from marine import _core
from marine.config import per_dof

F64 = npt.NDArray[np.float64]

__all__ = [
    "Dtvsc",
    "DtvscStep",
    "Pid",
    "ReferenceFilter",
    "control_model",
    "pid_pole_placement",
    "velocity_reference",
]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def control_model(M: npt.ArrayLike, D: npt.ArrayLike, h: float) -> tuple[F64, F64]:  # noqa: N803
    """ZOH control model (eqs 4.21-4.23): F = expm(-M^-1 D h), G_0 = int_0^h expm(-M^-1 D s) ds M^-1."""
    return _core.dtvsc_control_model(_arr(M), _arr(D), float(h))


@dataclass(frozen=True)
class DtvscStep:
    """One DTVSC step.

    Attributes
    ----------
    tau : force demand G_0^-1 (tau_bar + tau_i), (N, N, N m)
    tau_bar : tau_eq + tau_n, velocity increment per sample
    tau_n : discontinuous / time-delay term (4.31)
    tau_i : integral term (4.53), velocity-increment units
    s : sliding variable (4.26)
    nu_tilde : nu - nu*
    outside : DOFs with |s| > gamma
    """

    tau: F64
    tau_bar: F64
    tau_n: F64
    tau_i: F64
    s: F64
    nu_tilde: F64
    outside: tuple[bool, bool, bool]


class Dtvsc:
    """Discrete-time variable-structure controller (Theorem 1, eqs 4.26-4.34) with integral action.

    Parameters
    ----------
    M, D : nominal mass and damping matrices, shape (3, 3)
    h : sample time, s
    lambda1, lambda2 : surface coefficients per DOF; Jury: |lambda2| < 1, |lambda1| < 1 + lambda2
    lambda_u : reaching gains, |lambda_u| < 1
    gamma : sector half-widths (m/s, m/s, rad/s), >= 0
    integral : "none", "velocity" (needs ``k_i``, 1/s) or "bias" (tau_I = -G_0 R^T b_hat)
    k_i : integral gains for "velocity"

    Raises
    ------
    ConfigError
        if the surface is not stable (eq 4.27) or |lambda_u| >= 1.
    """

    def __init__(
        self,
        M: npt.ArrayLike,  # noqa: N803
        D: npt.ArrayLike,  # noqa: N803
        h: float,
        lambda1: npt.ArrayLike,
        lambda2: npt.ArrayLike,
        lambda_u: npt.ArrayLike,
        gamma: npt.ArrayLike,
        integral: Literal["none", "velocity", "bias"] = "none",
        k_i: npt.ArrayLike | None = None,
    ) -> None:
        self._c = _core.Dtvsc(
            _arr(M),
            _arr(D),
            float(h),
            per_dof("lambda1", lambda1),
            per_dof("lambda2", lambda2),
            per_dof("lambda_u", lambda_u),
            per_dof("gamma", gamma),
            integral,
            None if k_i is None else per_dof("k_i", k_i),
        )

    def step(
        self, nu: npt.ArrayLike, nu_star: npt.ArrayLike, psi: float = 0.0, b_hat: npt.ArrayLike | None = None
    ) -> DtvscStep:
        """One step with velocity nu, reference nu*, heading psi (rad), NED bias estimate b_hat."""
        t = self._c.step(_arr(nu), _arr(nu_star), float(psi), None if b_hat is None else _arr(b_hat))
        o = t[6]
        return DtvscStep(t[0], t[1], t[2], t[3], t[4], t[5], (bool(o[0]), bool(o[1]), bool(o[2])))

    @property
    def f(self) -> F64:
        """F = expm(-M^-1 D h)."""
        return self._c.f

    @property
    def g0(self) -> F64:
        """G_0 = int_0^h expm(-M^-1 D s) ds M^-1."""
        return self._c.g0

    def reset(self) -> None:
        """Forget the error history, tau_n and tau_I."""
        self._c.reset()


class ReferenceFilter:
    """Third-order reference model: eta_d''' + (2 zeta+1) w eta_d'' + (2 zeta+1) w^2 eta_d' + w^3 eta_d = w^3 r.

    Parameters
    ----------
    omega : bandwidths per DOF, rad/s
    zeta : damping per DOF
    h : sample time, s
    eta0 : initial position (m, m, rad)
    v_max : optional velocity limits (m/s, m/s, rad/s)
    """

    def __init__(
        self,
        omega: npt.ArrayLike,
        zeta: npt.ArrayLike,
        h: float,
        eta0: npt.ArrayLike = (0.0, 0.0, 0.0),
        v_max: npt.ArrayLike | None = None,
    ) -> None:
        self._c = _core.ReferenceFilter(
            per_dof("omega", omega),
            per_dof("zeta", zeta),
            float(h),
            _arr(eta0),
            None if v_max is None else per_dof("v_max", v_max),
        )

    def step(self, r: npt.ArrayLike) -> tuple[F64, F64, F64]:
        """Advance towards set-point r: returns (eta_d, eta_d_dot, eta_d_ddot)."""
        return self._c.step(_arr(r))

    def run(self, r: npt.ArrayLike) -> tuple[F64, F64, F64]:
        """Filter a set-point record r (T, 3): returns three (T, 3) arrays."""
        return self._c.run(_arr(np.atleast_2d(r)))

    def reset(self, eta0: npt.ArrayLike) -> None:
        """Restart at rest at eta0."""
        self._c.reset(_arr(eta0))


def velocity_reference(eta: npt.ArrayLike, eta_d: npt.ArrayLike, eta_d_dot: npt.ArrayLike, k_p: npt.ArrayLike) -> F64:
    """nu* = R(psi)^T (eta_d_dot + K_p (eta_d - eta)) with the heading error wrapped (k_p in 1/s)."""
    return _core.velocity_reference(_arr(eta), _arr(eta_d), _arr(eta_d_dot), per_dof("k_p", k_p))


def pid_pole_placement(
    M: npt.ArrayLike,  # noqa: N803
    D: npt.ArrayLike,  # noqa: N803
    w_n: npt.ArrayLike,
    zeta: npt.ArrayLike,
    integral_ratio: float = 0.1,
) -> tuple[F64, F64, F64]:
    """PID gains (Kp, Kd, Ki) placing per-DOF poles at (s^2 + 2 zeta w_n s + w_n^2)(s + integral_ratio w_n)."""
    return _core.pid_pole_placement(_arr(M), _arr(D), per_dof("w_n", w_n), per_dof("zeta", zeta), float(integral_ratio))


#: The one PID of marine (body-frame station keeping or the thesis' NED MIMO law), a block to step
#: and the controller of :func:`marine.sim.simulate`; see ``help(marine.dp.Pid)``.
Pid = _core.Pid
