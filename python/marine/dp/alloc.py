"""Thrust allocation for azimuth thrusters (thesis Sec 4.6, eqs 4.64-4.76; Ch. 5 eqs 5.1-5.3).

Typed wrappers over ``marine._core``. Forces in N, moments in N m, angles in rad, lengths in m.
Every allocator returns an :class:`AllocResult` holding the achieved generalised force and the
unmet part (slack): saturation is reported, never silent.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from marine import _core

F64 = npt.NDArray[np.float64]

__all__ = [
    "AllocResult",
    "AllocRun",
    "DynamicAllocator",
    "FixedQpAllocator",
    "FixedQpResult",
    "FixedQpRun",
    "QpAllocator",
    "StaticAllocator",
    "a_matrix",
    "dls",
    "t_matrix",
]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


@dataclass(frozen=True)
class AllocResult:
    """One allocation step.

    Attributes
    ----------
    alpha : azimuth angles, rad, shape (n,)
    f : thrusts, N, shape (n,)
    tau_achieved : T(alpha) f, (N, N, N m)
    slack : demand - tau_achieved, (N, N, N m)
    saturated : thrusters at their limit, shape (n,)
    scale : uniform scale factor applied by saturation (1 = none)
    """

    alpha: F64
    f: F64
    tau_achieved: F64
    slack: F64
    saturated: npt.NDArray[np.bool_]
    scale: float


@dataclass(frozen=True)
class AllocRun:
    """Histories of a batch allocation: arrays of shape (steps, n) or (steps, 3)."""

    alpha: F64
    f: F64
    tau_achieved: F64
    slack: F64
    saturated: npt.NDArray[np.bool_]


def _result(t: tuple[F64, F64, F64, F64, list[bool], float]) -> AllocResult:
    return AllocResult(t[0], t[1], t[2], t[3], np.asarray(t[4], dtype=np.bool_), float(t[5]))


def _run(t: tuple[F64, F64, F64, F64, npt.NDArray[np.bool_]]) -> AllocRun:
    return AllocRun(*t)


def t_matrix(lx: npt.ArrayLike, ly: npt.ArrayLike, alpha: npt.ArrayLike) -> F64:
    """Configuration matrix T(alpha), shape (3, n), eq (5.1).

    Parameters
    ----------
    lx, ly : thruster positions, m (x forward, y starboard), shape (n,)
    alpha : azimuth angles, rad, shape (n,)
    """
    return _core.alloc_t_matrix(_arr(lx), _arr(ly), _arr(alpha))


def a_matrix(lx: npt.ArrayLike, ly: npt.ArrayLike) -> F64:
    """Extended-thrust matrix A, shape (3, 2n), eq (5.2): tau = A t."""
    return _core.alloc_a_matrix(_arr(lx), _arr(ly))


def dls(T: npt.ArrayLike, tau: npt.ArrayLike, lam: float) -> F64:  # noqa: N803
    """Damped-least-squares thrusts f = T^T (T T^T + lam^2 I)^-1 tau, eq (4.76).

    Parameters
    ----------
    T : configuration matrix, shape (3, n)
    tau : demand, (N, N, N m)
    lam : damping (>= 0); 0 gives the pseudo-inverse (NumericalError if T is rank deficient)
    """
    return _core.alloc_dls(_arr(np.atleast_2d(T)), _arr(tau), float(lam))


class StaticAllocator:
    """Static allocation (eqs 4.69-4.71) with the eq (4.70) low-pass demand filter.

    t = A^+ tau_bar (minimum norm), alpha_i = atan2(t_y,i, t_x,i), f_i = |t_i|, then uniform
    scaling if a thrust exceeds its limit.

    Parameters
    ----------
    lx, ly : thruster positions, m, shape (n,)
    f_max : thrust limits, N, shape (n,)
    h : sample time, s
    lp_time_constant : low-pass time constants T_i, s, shape (3,) (Ch. 5: 10 s); None disables
    """

    def __init__(
        self,
        lx: npt.ArrayLike,
        ly: npt.ArrayLike,
        f_max: npt.ArrayLike,
        h: float,
        lp_time_constant: npt.ArrayLike | None = None,
    ) -> None:
        tc = None if lp_time_constant is None else _arr(lp_time_constant)
        self._c = _core.StaticAllocator(_arr(lx), _arr(ly), _arr(f_max), float(h), tc)

    def step(self, tau: npt.ArrayLike) -> AllocResult:
        """Allocate one demand tau (N, N, N m)."""
        return _result(self._c.step(_arr(tau)))

    def run(self, tau: npt.ArrayLike) -> AllocRun:
        """Allocate each row of tau, shape (steps, 3)."""
        return _run(self._c.run(_arr(np.atleast_2d(tau))))

    def reset_filter(self, state: npt.ArrayLike) -> None:
        """Set the low-pass filter state (N, N, N m)."""
        self._c.reset_filter(_arr(state))


class DynamicAllocator:
    """Dynamic allocation (eqs 4.72-4.76): LP static part + band-pass part via the Jacobian + DLS.

    Parameters
    ----------
    lx, ly : thruster positions, m, shape (n,)
    f_max : thrust limits, N, shape (n,)
    h : sample time, s
    lp_time_constant : LP time constants, s (Ch. 5: 10)
    hp_omega_n : band-pass natural frequencies, rad/s (Ch. 5: 0.63)
    hp_zeta : band-pass damping (Ch. 5: 1)
    hp_gain : band-pass gains K_i; None = 2 zeta w_n (unit gain at w_n)
    dls_lambda : DLS damping of eq (4.76)
    jacobian_lambda : DLS damping of the Jacobian inverse (> 0)
    """

    def __init__(
        self,
        lx: npt.ArrayLike,
        ly: npt.ArrayLike,
        f_max: npt.ArrayLike,
        h: float,
        lp_time_constant: npt.ArrayLike = (10.0, 10.0, 10.0),
        hp_omega_n: npt.ArrayLike = (0.63, 0.63, 0.63),
        hp_zeta: npt.ArrayLike = (1.0, 1.0, 1.0),
        hp_gain: npt.ArrayLike | None = None,
        dls_lambda: float = 0.1,
        jacobian_lambda: float = 0.1,
    ) -> None:
        k = None if hp_gain is None else _arr(hp_gain)
        self._c = _core.DynamicAllocator(
            _arr(lx),
            _arr(ly),
            _arr(f_max),
            float(h),
            _arr(lp_time_constant),
            _arr(hp_omega_n),
            _arr(hp_zeta),
            k,
            float(dls_lambda),
            float(jacobian_lambda),
        )

    def step(self, tau: npt.ArrayLike) -> AllocResult:
        """Allocate one demand tau (N, N, N m)."""
        return _result(self._c.step(_arr(tau)))

    def run(self, tau: npt.ArrayLike) -> AllocRun:
        """Allocate each row of tau, shape (steps, 3)."""
        return _run(self._c.run(_arr(np.atleast_2d(tau))))

    def static_part(self) -> tuple[F64, F64]:
        """(alpha_bar, f_bar) of the last step's LP part (rad, N)."""
        return self._c.static_part()

    @property
    def hp_gains(self) -> F64:
        """Band-pass gains K_i in use."""
        return self._c.hp_gains()


class QpAllocator:
    """Constrained allocation QP: thrust circles, azimuth rates, forbidden sectors, slack.

    Parameters
    ----------
    lx, ly : thruster positions, m, shape (n,)
    f_max : thrust limits, N, shape (n,)
    h : sample time, s
    rate_max : azimuth rate limits, rad/s, shape (n,) (inf = none); None: no limits
    forbidden : per thruster a list of (start, end) sectors, rad, swept counter-clockwise
    alpha0 : initial angles, rad (outside forbidden sectors)
    w_thrust : weights on the normalised thrust, shape (n,)
    w_change : weight on the change of normalised extended thrust
    rho_slack, w_slack : 2-norm (exact penalty) and quadratic weights on the normalised slack
    max_iter, tol, tol_gap : iteration limit (of each solver), Clarabel feasibility and gap tolerances
    solver : "active_set" (default: dense dual active-set method, Clarabel as checked fallback)
        or "clarabel" (interior point only)

    Raises
    ------
    SolverError
        from :meth:`allocate` when no solver converges (status and iterations in the message).
    """

    def __init__(
        self,
        lx: npt.ArrayLike,
        ly: npt.ArrayLike,
        f_max: npt.ArrayLike,
        h: float,
        rate_max: npt.ArrayLike | None = None,
        forbidden: Sequence[Sequence[tuple[float, float]]] | None = None,
        alpha0: npt.ArrayLike | None = None,
        w_thrust: npt.ArrayLike | None = None,
        w_change: float = 0.0,
        rho_slack: float = 1e3,
        w_slack: float = 1e4,
        max_iter: int = 50,
        tol: float = 1e-10,
        tol_gap: float = 1e-8,
        solver: str = "active_set",
    ) -> None:
        fb = None if forbidden is None else [[(float(a), float(b)) for a, b in s] for s in forbidden]
        self._c = _core.QpAllocator(
            _arr(lx),
            _arr(ly),
            _arr(f_max),
            float(h),
            None if rate_max is None else _arr(rate_max),
            fb,
            None if alpha0 is None else _arr(alpha0),
            None if w_thrust is None else _arr(w_thrust),
            float(w_change),
            float(rho_slack),
            float(w_slack),
            int(max_iter),
            float(tol),
            float(tol_gap),
            str(solver),
        )

    def allocate(self, tau: npt.ArrayLike) -> AllocResult:
        """Allocate one demand tau (N, N, N m)."""
        return _result(self._c.allocate(_arr(tau)))

    def run(self, tau: npt.ArrayLike) -> AllocRun:
        """Allocate each row of tau, shape (steps, 3)."""
        return _run(self._c.run(_arr(np.atleast_2d(tau))))

    def last_sector(self, i: int) -> tuple[float, float]:
        """Admissible interval (lo, hi) of thruster i at the last step, rad (unwrapped)."""
        return self._c.last_sector(int(i))

    def last_solve(self) -> tuple[str, int]:
        """(Clarabel status, iterations) of the last solve."""
        return self._c.last_solve()

    def fallback_use(self) -> tuple[bool, int]:
        """(whether the last step needed the backup solver, number of steps that did so)."""
        return self._c.fallback_use()

    @property
    def alpha(self) -> F64:
        """Current azimuth angles, rad."""
        return self._c.alpha()

    def reset(self, alpha: npt.ArrayLike) -> None:
        """Set the azimuth angles (rad) and forget the previous thrust."""
        self._c.reset(_arr(alpha))


@dataclass(frozen=True)
class FixedQpResult:
    """One fixed-direction allocation step.

    Attributes
    ----------
    u : thrusts, N, shape (n,)
    tau_achieved : T_bar u, (N, N, N m)
    slack : demand - tau_achieved, (N, N, N m)
    at_limit : thrusters at a box limit, shape (n,)
    """

    u: F64
    tau_achieved: F64
    slack: F64
    at_limit: npt.NDArray[np.bool_]


@dataclass(frozen=True)
class FixedQpRun:
    """Histories of a batch fixed-direction allocation: arrays of shape (steps, n) or (steps, 3)."""

    u: F64
    tau_achieved: F64
    slack: F64
    at_limit: npt.NDArray[np.bool_]


class FixedQpAllocator:
    """Constrained allocation QP (Clarabel) for fixed-direction thrusters, tau = T_bar u (eq 4.6).

    Minimises the weighted normalised thrust, its change, and the 2-norm plus quadratic slack on the
    normalised generalised force, subject to box limits, optional thrust rate limits and optional
    equality pairs u_a = u_b (eq 4.7, eliminated exactly).

    Parameters
    ----------
    t_bar : thruster configuration matrix, shape (3, n): column i is the force (N, N, N m) per N of thrust i
    u_min, u_max : thrust limits, N, shape (n,), u_min < u_max (asymmetric allowed)
    h : sample time, s
    rate_max : thrust rate limits, N/s, shape (n,) (inf = none); None: no limits
    pairs : index pairs (a, b), zero-based, with u_a = u_b; e.g. [(0, 1), (2, 3), (4, 5)] (eq 4.7)
    w_thrust : weights on the normalised thrust u_i / max(|u_min,i|, |u_max,i|), shape (n,)
    w_change : weight on the change of normalised thrust between steps
    rho_slack, w_slack : 2-norm (exact penalty) and quadratic weights on the normalised slack
    max_iter, tol, tol_gap : iteration limit (of each solver), Clarabel feasibility and gap tolerances
    solver : "active_set" (default: dense dual active-set method, Clarabel as checked fallback)
        or "clarabel" (Clarabel only), as for :class:`QpAllocator`

    Raises
    ------
    ConfigError
        on inconsistent sizes, non-finite values, u_min >= u_max, bad pairs, an unknown solver.
    SolverError
        from :meth:`allocate` when Clarabel does not converge (status and iterations in the message).
    """

    def __init__(
        self,
        t_bar: npt.ArrayLike,
        u_min: npt.ArrayLike,
        u_max: npt.ArrayLike,
        h: float,
        rate_max: npt.ArrayLike | None = None,
        pairs: Sequence[tuple[int, int]] | None = None,
        w_thrust: npt.ArrayLike | None = None,
        w_change: float = 0.0,
        rho_slack: float = 1e3,
        w_slack: float = 1e4,
        max_iter: int = 50,
        tol: float = 1e-10,
        tol_gap: float = 1e-8,
        solver: str = "active_set",
    ) -> None:
        self._c = _core.FixedQpAllocator(
            _arr(np.atleast_2d(t_bar)),
            _arr(u_min),
            _arr(u_max),
            float(h),
            None if rate_max is None else _arr(rate_max),
            None if pairs is None else [(int(a), int(b)) for a, b in pairs],
            None if w_thrust is None else _arr(w_thrust),
            float(w_change),
            float(rho_slack),
            float(w_slack),
            int(max_iter),
            float(tol),
            float(tol_gap),
            str(solver),
        )

    def allocate(self, tau: npt.ArrayLike) -> FixedQpResult:
        """Allocate one demand tau (N, N, N m)."""
        u, ta, sl, lim = self._c.allocate(_arr(tau))
        return FixedQpResult(u, ta, sl, np.asarray(lim, dtype=np.bool_))

    def run(self, tau: npt.ArrayLike) -> FixedQpRun:
        """Allocate each row of tau, shape (steps, 3)."""
        return FixedQpRun(*self._c.run(_arr(np.atleast_2d(tau))))

    def last_solve(self) -> tuple[str, int]:
        """(Clarabel status, iterations) of the last solve."""
        return self._c.last_solve()

    @property
    def n_groups(self) -> int:
        """Number of independent unknowns after the pair elimination."""
        return self._c.n_groups()

    @property
    def slack_scale(self) -> F64:
        """Generalised-force normalisation sigma (N, N, N m)."""
        return self._c.slack_scale()

    @property
    def u(self) -> F64:
        """Previous-step thrusts, N."""
        return self._c.u()

    def reset(self, u: npt.ArrayLike) -> None:
        """Set the previous thrusts (N; within limits, equal within pairs)."""
        self._c.reset(_arr(u))
