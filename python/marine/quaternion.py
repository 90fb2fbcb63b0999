"""Unit quaternions for 6-DOF attitude and the rigid-body helpers ``hmtrx``, ``vex`` (Rust core).

Convention (Fossen 2021 eq. 2.57): ``q = [eta, eps1, eps2, eps3]``, scalar first, rotating body to
NED; ``rquat(euler2q(phi, theta, psi)) == rzyx(phi, theta, psi)``; functions that build a
quaternion return the one with ``eta >= 0``. ``quat_step`` is the exact step for a body rate held
over the step, then normalised; ``q_dot`` includes Fossen's normalisation feedback ``gamma``.
"""

from __future__ import annotations

from marine._core.quaternion import (
    euler2q,
    hmtrx,
    q2euler,
    q_dot,
    quat_integrate,
    quat_step,
    quatconj,
    quatprod,
    rot2q,
    rquat,
    tquat,
    vex,
)

__all__ = [
    "euler2q",
    "hmtrx",
    "q2euler",
    "q_dot",
    "quat_integrate",
    "quat_step",
    "quatconj",
    "quatprod",
    "rot2q",
    "rquat",
    "tquat",
    "vex",
]
