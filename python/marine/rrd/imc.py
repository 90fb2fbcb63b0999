"""IMC rudder-roll-damping design (thesis Sec 3.1.5-3.1.6, eqs 3.31-3.35, 3.38-3.39; spec §3.5).

Desired sensitivity (eq 3.32) in quadratic form, valid for any zeta_d > zeta_s > 0 (the factored
form with real beta_s only covers zeta_d >= 1, §8 #7)::

    S_des(s) = (s^2 + 2 zeta_s ws s + ws^2) / (s^2 + 2 zeta_d ws s + ws^2),   |S_des(j ws)| = zeta_s/zeta_d

IMC controller (eq 3.34) with the all-pass ``(s - q1)/(s + q1)`` (§8 #8) and a high-frequency pole,
and its tuned version (eq 3.39)::

    C_phi(s) = (S_des^-1 - 1) G^-1 (s - q1)/(s + q1) / (1 + tau_h s)
    C_x(s)   = C_phi(s) x1 (1 + s/q1)/(1 + s/x2) (1 + x3 s)/(1 + (x3/x4) s)

Feedback convention: rudder ``delta = -C_phi(s) phi`` (negative feedback), ``S = 1/(1 + C G)``.
Roll-rate form (eq 3.35): ``delta = -C_phidot(s) p`` with ``C_phidot = C_phi / s`` (strictly proper).
With the plant of eq (3.20), the RHP-zero factor cancels analytically::

    C_x(s) = -2 (zeta_d - zeta_s) ws x1 s den_G(s) (1 + x3 s)
             / ( K q1 (s + q2)(s^2 + 2 zeta_s ws s + ws^2)(1 + tau_h s)(1 + s/x2)(1 + x3 s/x4) )

and the loop gain ``L = C_x G`` depends only on (q1, S_des, tau_h, x) (spec §3.5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize_scalar

from marine import checks
from marine.errors import ConfigError
from marine.rrd.limits import MAX_FREQUENCY, MIN_FREQUENCY
from marine.rrd.plant import RollPlant
from marine.rrd.tf import LtiLike, TransferFunction, as_transfer_function, closed_loop_poles

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

__all__ = [
    "TAU_H_DEFAULT",
    "DesiredSensitivity",
    "LoopAnalysis",
    "RrdController",
    "analyse_loop",
    "imc_controller",
    "loop_gain",
    "min_zeta_d",
]

#: Default high-frequency pole of eq (3.34), s. [ASSUMED] (not given in the thesis): 20 rad/s, well
#: above the damping band and the rudder machinery bandwidth, small effect on |S| below 3 rad/s.
TAU_H_DEFAULT = 0.05

AllPass = Literal["printed", "dc_preserving"]


def min_zeta_d(M1: float, M3: float, ws: float, w1: float, w2: float) -> float:
    """Smallest zeta_d for which S_des of eq (3.32) with zeta_s = M3 zeta_d meets |S_des| <= M1 on [w1, w2].

    ``|S_des|^2 = (x^2 + 4 M3^2 zeta_d^2)/(x^2 + 4 zeta_d^2)``, ``x = w/ws - ws/w``, so the condition is
    ``zeta_d >= max|x|/2 sqrt((1 - M1^2)/(M1^2 - M3^2))`` with max |x| at a band edge.
    """
    if not (0 < M3 < M1 < 1):
        raise ConfigError(f"M1, M3: expected 0 < M3 < M1 < 1, got M1 = {M1}, M3 = {M3}")
    if not (MIN_FREQUENCY <= w1 < ws < w2 <= MAX_FREQUENCY):
        raise ConfigError(
            f"band: expected {MIN_FREQUENCY:g} <= w1 < ws < w2 <= {MAX_FREQUENCY:g} rad/s, "
            f"got w1 = {w1}, ws = {ws}, w2 = {w2}"
        )
    xmax = max(abs(w1 / ws - ws / w1), abs(w2 / ws - ws / w2))
    return 0.5 * xmax * math.sqrt((1 - M1 * M1) / (M1 * M1 - M3 * M3))


@dataclass(frozen=True)
class DesiredSensitivity:
    """S_des of eq (3.32): notch at ``ws`` (rad/s) of depth zeta_s/zeta_d, unit gain at 0 and inf."""

    ws: float
    zeta_s: float
    zeta_d: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.ws) and self.ws > 0):
            raise ConfigError(f"DesiredSensitivity.ws: expected a finite number > 0, got {self.ws}")
        if not (0 < self.zeta_s < self.zeta_d and math.isfinite(self.zeta_d)):
            raise ConfigError(
                f"DesiredSensitivity.zeta_s, zeta_d: expected 0 < zeta_s < zeta_d, got {self.zeta_s}, {self.zeta_d}"
            )

    @classmethod
    def from_spec(cls, M1: float, M3: float, ws: float, w1: float, w2: float) -> DesiredSensitivity:
        """Least-damped S_des meeting the spec: zeta_d = :func:`min_zeta_d`, zeta_s = M3 zeta_d."""
        zd = min_zeta_d(M1, M3, ws, w1, w2)
        return cls(ws, M3 * zd, zd)

    @property
    def beta_s(self) -> complex:
        """beta_s of the factored form: root of beta + 1/beta = 2 zeta_d (complex when zeta_d < 1)."""
        zd = self.zeta_d
        return complex(zd + np.sqrt(complex(zd * zd - 1)))

    @property
    def tf(self) -> TransferFunction:
        """S_des as a transfer function."""
        ws = self.ws
        return TransferFunction(
            np.array([1.0, 2 * self.zeta_s * ws, ws * ws]), np.array([1.0, 2 * self.zeta_d * ws, ws * ws])
        )

    def freqresp(self, w: npt.ArrayLike) -> C128:
        """S_des(j w)."""
        return self.tf.freqresp(w)

    def inv_minus_one(self, s: npt.ArrayLike) -> C128:
        """S_des^-1(s) - 1 = 2 (zeta_d - zeta_s) ws s / (s^2 + 2 zeta_s ws s + ws^2)."""
        sa = checks.complex_array("s", s)
        ws = self.ws
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            h = np.asarray(2 * (self.zeta_d - self.zeta_s) * ws * sa / (sa * sa + 2 * self.zeta_s * ws * sa + ws * ws))
        return checks.finite_result("DesiredSensitivity.inv_minus_one", h)


#: Largest entry of a design vector x (gain, frequency, time constant, ratio).
X_MAX = 1e6


def _check_x(x: npt.ArrayLike) -> F64:
    xa = np.asarray(x, dtype=np.float64).reshape(-1)
    if xa.size != 4 or not np.all(np.isfinite(xa)):
        raise ConfigError(f"x: expected 4 finite numbers [x1, x2, x3, x4], got {xa}")
    if not (0 < xa[0] <= X_MAX and 0 < xa[1] <= X_MAX and 0 <= xa[2] <= X_MAX and 0 < xa[3] <= X_MAX):
        raise ConfigError(f"x: expected 0 < x1, x2, x4 <= {X_MAX:g} and 0 <= x3 <= {X_MAX:g}, got {xa}")
    return xa


def loop_gain(
    w: npt.ArrayLike, x: npt.ArrayLike, q1: float, sdes: DesiredSensitivity, tau_h: float = TAU_H_DEFAULT
) -> C128:
    """L(j w) = C_x G of eq (3.39): (S_des^-1 - 1) x1 (s/q1 - 1)/(1 + s/x2) (1 + x3 s)/(1 + x3 s/x4)/(1 + tau_h s)."""
    xa = _check_x(x)
    s = 1j * checks.array("w", w)
    q1 = checks.number("q1", q1, MIN_FREQUENCY, MAX_FREQUENCY, unit="rad/s")
    tau_h = checks.number("tau_h", tau_h, 0.0, 1e3, unit="s")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        lead = (1 + xa[2] * s) / (1 + xa[2] / xa[3] * s)
        h = np.asarray(sdes.inv_minus_one(s) * xa[0] * (s / q1 - 1) / (1 + s / xa[1]) * lead / (1 + tau_h * s))
    return checks.finite_result("loop_gain", h)


@dataclass(frozen=True)
class RrdController:
    """A roll-damping controller: ``delta = -C_phi(s) phi = -C_phidot(s) p`` (rad rudder).

    Parameters
    ----------
    c_phi : TransferFunction or any SISO system
        C_phi(s), rad rudder per rad roll; a python-control or scipy system is converted by
        :func:`marine.rrd.tf.as_transfer_function`.
    name : str
        Label in reports.

    Examples
    --------
    >>> import scipy.signal as sig
    >>> from marine.rrd import RrdController
    >>> c = RrdController(sig.TransferFunction([2.0, 0.0], [1.0, 1.0]))
    >>> c.to_scipy().num.tolist()
    [2.0, 0.0]
    """

    c_phi: TransferFunction
    name: str = "controller"

    def __post_init__(self) -> None:
        object.__setattr__(self, "c_phi", as_transfer_function(self.c_phi))

    def to_control(self, feedback: Literal["angle", "rate"] = "angle") -> Any:
        """C_phi (``"angle"``) or C_phidot (``"rate"``) as a python-control ``TransferFunction``."""
        return (self.c_phi if feedback == "angle" else self.c_phidot).to_control()

    def to_scipy(self, feedback: Literal["angle", "rate"] = "angle") -> Any:
        """C_phi (``"angle"``) or C_phidot (``"rate"``) as a ``scipy.signal.TransferFunction``."""
        return (self.c_phi if feedback == "angle" else self.c_phidot).to_scipy()

    @property
    def c_phidot(self) -> TransferFunction:
        """Roll-rate form C_phi/s (eq 3.35); requires C_phi(0) = 0 (a factor s in the numerator)."""
        num = self.c_phi.num
        if abs(num[-1]) > 1e-12 * max(1.0, float(np.max(np.abs(num)))):
            raise ConfigError(f"{self.name}: C_phi(0) = {num[-1]} != 0, no roll-rate form C_phi/s")
        return TransferFunction(num[:-1], self.c_phi.den)

    def freqresp(self, w: npt.ArrayLike) -> C128:
        """C_phi(j w), rad rudder per rad roll."""
        return self.c_phi.freqresp(w)

    def sensitivity(self, plant: RollPlant | LtiLike, w: npt.ArrayLike) -> C128:
        """S(j w) = 1/(1 + C_phi G); ``plant`` a :class:`RollPlant` or any SISO system."""
        g = plant.freqresp(w) if isinstance(plant, RollPlant) else as_transfer_function(plant).freqresp(w)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            h = np.asarray(1.0 / (1.0 + self.freqresp(w) * g))
        return checks.finite_result("RrdController.sensitivity", h)

    def closed_loop_poles(self, plant: RollPlant | LtiLike) -> C128:
        """Closed-loop poles from Dc Dg + Nc Ng (no cancellation); ``plant`` any SISO system."""
        return closed_loop_poles(self.c_phi, as_transfer_function(plant))

    def is_stable(self, plant: RollPlant | LtiLike, margin: float = 0.0) -> bool:
        """All closed-loop poles with real part < -margin."""
        return bool(np.all(self.closed_loop_poles(plant).real < -margin))


def imc_controller(
    plant: RollPlant,
    sdes: DesiredSensitivity,
    x: npt.ArrayLike | None = None,
    tau_h: float = TAU_H_DEFAULT,
    allpass: AllPass = "printed",
) -> RrdController:
    """IMC controller of eq (3.34) (``x = None`` -> nominal [1, q1, 0, 1]) or tuned C_x of eq (3.39).

    ``allpass="printed"`` uses (s - q1)/(s + q1) of eq (3.34); ``"dc_preserving"`` the alternative
    (q1 - s)/(q1 + s) suggested by the text, which flips the sign of the loop and destabilises it
    (§8 #8; kept to demonstrate that).
    """
    if not (math.isfinite(tau_h) and tau_h > 0):
        raise ConfigError(f"tau_h: expected a finite number > 0 (s), got {tau_h}")
    xa = _check_x([1.0, plant.q1, 0.0, 1.0] if x is None else x)
    x1, x2, x3, x4 = (float(v) for v in xa)
    ws, zs, zd = sdes.ws, sdes.zeta_s, sdes.zeta_d
    sign = -1.0 if allpass == "printed" else 1.0
    if allpass not in ("printed", "dc_preserving"):
        raise ConfigError(f"allpass: expected 'printed' or 'dc_preserving', got {allpass!r}")
    num = sign * 2 * (zd - zs) * ws * x1 * np.polymul(np.polymul([1.0, 0.0], plant.den), [x3, 1.0])
    den = (
        plant.k_roll
        * plant.q1
        * np.polymul(
            np.polymul(np.polymul([1.0, plant.q2], [1.0, 2 * zs * ws, ws * ws]), [tau_h, 1.0]),
            np.polymul([1.0 / x2, 1.0], [x3 / x4, 1.0]),
        )
    )
    name = "IMC" if x is None else f"C_x(x = [{x1:.4g}, {x2:.4g}, {x3:.4g}, {x4:.4g}])"
    return RrdController(TransferFunction(num, den), name)


@dataclass(frozen=True)
class LoopAnalysis:
    """Key numbers of a roll-damping loop (frequencies in rad/s)."""

    stable: bool
    max_pole_real: float
    min_s: float
    w_min_s: float
    s_at_ws: float
    max_s_band: float
    max_s_outside: float
    w_max_s_outside: float


def _refine(f: object, a: float, b: float, maximise: bool) -> tuple[float, float]:
    fn = f  # callable w -> |S|
    sign = -1.0 if maximise else 1.0
    r = minimize_scalar(lambda w: sign * float(fn(w)), bounds=(a, b), method="bounded", options={"xatol": 1e-7})  # type: ignore[operator]
    return float(r.x), float(sign * r.fun)


def analyse_loop(
    controller: RrdController,
    plant: RollPlant,
    band: tuple[float, float],
    ws: float,
    w_range: tuple[float, float] = (1e-3, 1e2),
    n: int = 20000,
) -> LoopAnalysis:
    """Stability and |S| extremes on a log grid of ``n`` points in ``w_range`` (refined locally)."""
    w1, w2 = band
    w = np.geomspace(w_range[0], w_range[1], n)

    def mag(wq: float | F64) -> F64:
        return np.abs(controller.sensitivity(plant, np.atleast_1d(wq)))

    m = mag(w)
    poles = controller.closed_loop_poles(plant)
    i = int(np.argmin(m))
    w_min, s_min = _refine(lambda v: mag(v)[0], w[max(i - 1, 0)], w[min(i + 1, n - 1)], False)
    inb = (w >= w1) & (w <= w2)
    grid_band = np.concatenate([[w1], w[inb], [w2]])
    max_band = float(np.max(mag(grid_band)))
    out = ~inb
    j = int(np.flatnonzero(out)[np.argmax(m[out])])
    lo, hi = w[max(j - 1, 0)], w[min(j + 1, n - 1)]
    if lo < w2 < hi or lo < w1 < hi:
        w_out, s_out = float(w[j]), float(m[j])
    else:
        w_out, s_out = _refine(lambda v: mag(v)[0], lo, hi, True)
    return LoopAnalysis(
        stable=bool(np.all(poles.real < 0)),
        max_pole_real=float(np.max(poles.real)),
        min_s=s_min,
        w_min_s=w_min,
        s_at_ws=float(mag(ws)[0]),
        max_s_band=max_band,
        max_s_outside=s_out,
        w_max_s_outside=w_out,
    )
