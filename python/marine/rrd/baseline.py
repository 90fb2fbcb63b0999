"""LQG rudder-roll-damping benchmark, in the role of the thesis' MV-CLOC (Sec 3.1.8).

The thesis compares with Perez's MV-CLOC ("minimum variance, cheap limiting optimal control",
ref [1]) without describing it. What is implemented here instead (documented, not the thesis'):
a continuous-time LQG controller designed on the linear model (3.20) augmented with a
second-order wave-induced roll model at the output (Fossen's linear wave model)::

    plant:        x_p' = A_p x_p + B_p delta,           phi_s = C_p x_p         (rudder -> roll, eq 3.20)
    wave roll:    x_w' = A_w x_w + E_w w,               phi_w = C_w x_w
                  A_w = [[0, 1], [-w0^2, -2 lam w0]],  E_w = [0, 1]^T,  C_w = [0, 2 lam w0 K_w]
    measurement:  y = phi = phi_s + phi_w + v
    cost:         J = E[ phi^2 + rho delta^2 ]   (minimum roll variance with a rudder penalty)

w and v are white with intensities W = 1 and V; a fictitious white rudder-input disturbance of
intensity W_u enters the Kalman design only (process noise W_u B B^T: robustness at low
frequency, the usual loop-transfer-recovery device; without it |S| peaks at 2-4 below 0.2 rad/s).
K_w = 1/sqrt(lam w0) normalises the wave roll
variance to 1 rad^2 (so V and rho are relative to the disturbance). The LQR gain solves the CARE
with Q = C^T C, R = rho; the Kalman gain the dual CARE. The controller is
``delta = -K_r x_hat``, ``x_hat' = (A - B K_r - K_f C) x_hat + K_f y``, i.e.
``C(s) = K_r (sI - A + B K_r + K_f C)^-1 K_f`` in the convention ``delta = -C(s) phi``.

Defaults [ASSUMED]: w0 = ws = 1.1135 rad/s (the design frequency of Table 3.2), lam = 0.1,
rho = 0.01 ("cheap": the rudder weight is small against roll), V = 0.01 rad^2 s, W_u = 10; with
them the notch depth is ~0.30 at ws (the thesis' M3), max |S| 0.75 on the Table 3.2 band and 1.52
outside (0.28 rad/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt
from scipy.linalg import block_diag, solve_continuous_are
from scipy.signal import ss2tf

from marine import checks
from marine.errors import ConfigError, NumericalError
from marine.rrd.imc import RrdController
from marine.rrd.limits import MAX_FREQUENCY, MIN_FREQUENCY
from marine.rrd.plant import RollPlant
from marine.rrd.tf import TransferFunction

F64 = npt.NDArray[np.float64]

__all__ = ["MV_RATE_RMS_MAX", "LqgDesign", "MvDesign", "lqg_controller", "mv_controller"]


@dataclass(frozen=True)
class LqgDesign:
    """An LQG design: gains, the controller state space and its transfer function."""

    controller: RrdController
    K_r: F64
    K_f: F64
    A: F64
    B: F64
    C: F64
    Ac: F64
    Bc: F64
    Cc: F64
    closed_loop_eigs: npt.NDArray[np.complex128]

    @property
    def stable(self) -> bool:
        """All closed-loop eigenvalues (plant + wave model + estimator) in the open LHP."""
        return bool(np.all(self.closed_loop_eigs.real < 0))

    def controller_ss(self) -> tuple[F64, F64, F64, F64]:
        """(A_c, B_c, C_c, D_c) of ``delta = C_c x_c`` with input phi (sign included: delta = -C(s) phi)."""
        return self.Ac, self.Bc, -self.Cc, np.zeros((1, 1))


#: Range of the LQG weights and noise intensities (rho, V, W_u): beyond it the Riccati equations
#: lose every digit.
WEIGHT_RANGE = (1e-12, 1e12)


def lqg_controller(
    plant: RollPlant,
    w0: float = 1.1135,
    lam: float = 0.1,
    rho: float = 0.01,
    V: float = 0.01,
    W_u: float = 10.0,
) -> LqgDesign:
    """Design the LQG roll-damping benchmark (see the module docstring for the model and the cost).

    Parameters
    ----------
    plant : rudder-to-roll model
    w0 : peak frequency of the wave-roll model, rad/s
    lam : damping of the wave-roll model, -
    rho : rudder weight in E[phi^2 + rho delta^2], rad^2/rad^2
    V : measurement-noise intensity, rad^2 s
    W_u : fictitious rudder-input noise intensity in the Kalman design, rad^2 s
    """
    # ranges of a roll-damping design (beyond them the Riccati data under- or overflow)
    w0 = checks.number("lqg_controller.w0", w0, MIN_FREQUENCY, MAX_FREQUENCY, unit="rad/s")
    lam = checks.number("lqg_controller.lam", lam, 1e-6, 10.0)
    for name, v in (("rho", rho), ("V", V), ("W_u", W_u)):
        checks.number(f"lqg_controller.{name}", v, WEIGHT_RANGE[0], WEIGHT_RANGE[1])
    Ap, Bp, Cp, _ = plant.ss()
    Kw = 1.0 / math.sqrt(lam * w0)
    Aw = np.array([[0.0, 1.0], [-(w0**2), -2 * lam * w0]])
    Ew = np.array([[0.0], [1.0]])
    Cw = np.array([[0.0, 2 * lam * w0 * Kw]])
    n_p = Ap.shape[0]
    A = block_diag(Ap, Aw)
    B = np.vstack([Bp, np.zeros((2, 1))])
    E = np.vstack([np.zeros((n_p, 1)), Ew])
    C = np.hstack([Cp, Cw])
    try:
        P = solve_continuous_are(A, B, C.T @ C, np.array([[rho]]))
        Pf = solve_continuous_are(A.T, C.T, E @ E.T + W_u * (B @ B.T), np.array([[V]]))
    except (np.linalg.LinAlgError, ValueError) as err:
        raise NumericalError(f"lqg_controller: Riccati equation failed ({err}) for rho = {rho}, V = {V}") from err
    K_r = (B.T @ P) / rho
    K_f = (Pf @ C.T) / V
    Ac = A - B @ K_r - K_f @ C
    Bc = K_f
    Cc = K_r
    num, den = ss2tf(Ac, Bc, Cc, np.zeros((1, 1)))
    tf = TransferFunction(np.asarray(num[0], dtype=np.float64), np.asarray(den, dtype=np.float64))
    # closed loop of the real plant (no wave model) with the controller: delta = -Cc xc, xc' = Ac xc + Bc Cp xp
    top = np.hstack([Ap, -Bp @ Cc])
    bot = np.hstack([Bc @ Cp, Ac])
    eigs = np.linalg.eigvals(np.vstack([top, bot]))
    return LqgDesign(RrdController(tf, "LQG (MV-CLOC role)"), K_r, K_f, A, B, C, Ac, Bc, Cc, eigs)


#: [ASSUMED] Rudder-rate RMS allowed by the output-variance constraint of the MV benchmark, rad/s: a third
#: of the 20 deg/s rate limit, so that the Gaussian rate exceeds the limit 0.27 % of the time.
MV_RATE_RMS_MAX = math.radians(20.0) / 3.0


@dataclass(frozen=True)
class MvDesign:
    """Minimum-variance benchmark: the LQG design, its rudder weight and the constraint it meets."""

    lqg: LqgDesign
    rho: float
    rate_rms: float
    rate_rms_max: float
    roll_rms_ol: float
    roll_rms_cl: float
    constraint_active: bool

    @property
    def controller(self) -> RrdController:
        """The controller (``delta = -C_phi(s) phi``)."""
        return self.lqg.controller


def mv_controller(
    plant: RollPlant,
    rate_rms_max: float = MV_RATE_RMS_MAX,
    chi: float = math.pi / 2,
    w0: float = 0.95718,
    lam: float = 0.122,
    V: float = 1e-4,
    W_u: float = 10.0,
    rho_range: tuple[float, float] = (1e-6, 1e4),
) -> MvDesign:
    """Minimum roll variance subject to a rudder-rate variance (output) constraint, LQG form.

    The benchmark of Table 3.2 is Perez's MV-CLOC, which the thesis cites without describing. The
    closest published form implemented here: the LQG of :func:`lqg_controller` (minimum of
    E[phi^2 + rho delta^2]) with the wave-roll model at the seakeeping roll frequency
    (``w0`` = 0.957 rad/s, damping ``lam`` = the roll damping ratio 0.122 of Table 3.1, so the
    model is the roll response itself), a near-cheap estimator (``V`` small) and the rudder
    weight rho set, by bisection on log rho, to the smallest value whose predicted rudder-rate
    RMS in the design sea (Hs 1 m, T1 7.5 s, 15 kn, ``chi`` beam) is at most ``rate_rms_max``:
    the Lagrange-multiplier form of "min E[phi^2] s.t. E[delta_dot^2] <= sigma^2" (variance-
    constrained LQG, the rudder-roll practice of van Amerongen et al.). If the cheapest weight
    in ``rho_range`` already meets the constraint, it is inactive and the design is the
    minimum-variance limit.

    Raises
    ------
    ConfigError : bad arguments. NumericalError : no stable design in ``rho_range``.
    """
    from marine.rrd.evaluation import roll_variance

    if not (math.isfinite(rate_rms_max) and rate_rms_max > 0):
        raise ConfigError(f"mv_controller.rate_rms_max: expected a finite number > 0 (rad/s), got {rate_rms_max}")
    if not (WEIGHT_RANGE[0] <= rho_range[0] < rho_range[1] <= WEIGHT_RANGE[1]):
        raise ConfigError(
            f"mv_controller.rho_range: expected {WEIGHT_RANGE[0]:g} <= low < high <= {WEIGHT_RANGE[1]:g}, "
            f"got {rho_range}"
        )
    lo, hi = (math.log(v) for v in rho_range)

    def design(log_rho: float) -> tuple[LqgDesign, float]:
        d = lqg_controller(plant, w0=w0, lam=lam, rho=math.exp(log_rho), V=V, W_u=W_u)
        c = d.controller

        def rate_tf(w: F64) -> npt.NDArray[np.complex128]:
            return np.asarray(1j * w * c.freqresp(w) * c.sensitivity(plant, w))

        return d, math.sqrt(roll_variance(chi, rate_tf))

    d_lo, r_lo = design(lo)
    if d_lo.stable and r_lo <= rate_rms_max:
        best, best_rate, active = d_lo, r_lo, False
    else:
        d_hi, r_hi = design(hi)
        if not (d_hi.stable and r_hi <= rate_rms_max):
            raise NumericalError(
                f"mv_controller: rudder-rate RMS {r_hi:.4g} rad/s > {rate_rms_max:.4g} even at rho = {rho_range[1]:g}"
            )
        best, best_rate, active = d_hi, r_hi, True
        for _ in range(60):  # bisection on log rho: 60 halvings of a <= 25-wide interval
            mid = 0.5 * (lo + hi)
            d_mid, r_mid = design(mid)
            if d_mid.stable and r_mid <= rate_rms_max:
                hi, best, best_rate = mid, d_mid, r_mid
            else:
                lo = mid
            if hi - lo < 1e-6:
                break
    c = best.controller
    rho = float(math.exp(hi)) if active else rho_range[0]
    var_ol = roll_variance(chi)
    var_cl = roll_variance(chi, lambda w: c.sensitivity(plant, w))
    named = RrdController(c.c_phi, "MV benchmark (MV-CLOC role)")
    best = replace(best, controller=named)
    return MvDesign(best, rho, best_rate, rate_rms_max, math.sqrt(var_ol), math.sqrt(var_cl), active)
