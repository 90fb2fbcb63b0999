"""Rotations, angle wrapping, zero-order hold and fixed-step integration (Rust core).

All angles in radians. Thin, typed wrappers over ``marine._core``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import _core

F64 = npt.NDArray[np.float64]

__all__ = ["integrate_linear", "j_6dof", "rot_z", "rzyx", "smtrx", "ssa", "tzyx", "zoh"]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def ssa(angle: npt.ArrayLike) -> F64:
    """Smallest signed angle: wrap ``angle`` (rad) to [-pi, pi)."""
    a = _arr(angle)
    return _core.math.ssa(a.reshape(-1)).reshape(a.shape)


def rzyx(phi: float, theta: float, psi: float) -> F64:
    """Euler-angle rotation matrix R_b^n (zyx convention), angles in rad."""
    return _core.math.rzyx(float(phi), float(theta), float(psi))


def tzyx(phi: float, theta: float) -> F64:
    """Euler-angle attitude transformation T(Theta); raises NumericalError at theta = +-pi/2."""
    return _core.math.tzyx(float(phi), float(theta))


def smtrx(a: npt.ArrayLike) -> F64:
    """Skew-symmetric matrix S(a) with S(a) b = a x b."""
    return _core.math.smtrx(_arr(a))


def rot_z(psi: float) -> F64:
    """3-DOF rotation R(psi) (thesis eq 4.2)."""
    return _core.math.rot_z(float(psi))


def j_6dof(eta: npt.ArrayLike) -> F64:
    """6-DOF kinematic transformation J(eta) = blockdiag(R_zyx, T_zyx)."""
    return _core.kinematics.j_6dof(_arr(eta))


def zoh(A: npt.ArrayLike, B: npt.ArrayLike, h: float) -> tuple[F64, F64]:
    """Zero-order-hold discretisation (Van Loan): returns (A_d, B_d); valid for singular A."""
    return _core.math.zoh(_arr(np.atleast_2d(A)), _arr(np.atleast_2d(B)), float(h))


def integrate_linear(A: npt.ArrayLike, x0: npt.ArrayLike, h: float, n_steps: int, method: str = "rk4") -> F64:
    """Integrate x_dot = A x with a fixed step ``h`` (s); returns an (n_steps + 1, n) array."""
    if method not in ("rk4", "euler"):
        from marine.errors import ConfigError

        raise ConfigError(f"method: expected 'rk4' or 'euler', got {method!r}")
    return _core.integrate.linear(_arr(np.atleast_2d(A)), _arr(x0), float(h), int(n_steps), method)  # type: ignore[arg-type]
