"""Fundamental limitations of rudder roll damping (thesis Sec 3.1.4, eqs 3.21-3.30; spec §3.1-3.4).

A stable loop around a plant with a real right-half-plane zero ``q`` obeys the Poisson integral
(eq 3.22, Freudenberg & Looze)::

    int_0^inf ln|S(jw)| W(q, w) dw = 0,      W(q, w) = q / (q^2 + w^2),   int_0^inf W dw = pi/2

so attenuation |S| <= M1 < 1 on a band [w1, w2] must be paid for by amplification M2 > 1
elsewhere. The kernel mass of a band is ``Theta_q(wa, wb) = atan(wb/q) - atan(wa/q)`` (eq 3.24).

Conventions (every bound carries its label):

* ``"thesis"`` (rectangles, eq 3.27) and ``"printed"`` / ``"corrected"`` (triangle, eq 3.30) use the
  denominator ``pi - Theta`` of the thesis: the band is counted on the positive half-axis only
  while the kernel mass is that of the whole axis. Valid but weaker.
* ``"rigorous"`` uses ``pi/2 - Theta`` (both half-axes): the tight bound implied by (3.22).
* ``"printed"`` = eq (3.29) exactly as printed but with the band integrals over [w1, ws] and
  [ws, w2]; it lacks the factor 1/2 on the logarithmic terms (§8 #11). ``"corrected"`` has the
  1/2 (the exact integral of the V profile). ``"literal"`` also reads the printed
  ``Theta(ws, w1)``, ``Theta(w2, ws)`` literally (negated), which gives "bounds" below 1 (a typo
  demonstration, 0.974 at w1 = 0.5; with the 1/2 it would be 0.958).

The triangle bounds assume ln|S| is linear in w from ln M1 at w1 to ln M3 at ws and back to
ln M1 at w2 (a shape assumption). The rectangle bounds need only |S| <= M1 on the band.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from marine import checks
from marine.errors import ConfigError, NumericalError

F64 = npt.NDArray[np.float64]

__all__ = [
    "RECT_CONVENTIONS",
    "TRI_VARIANTS",
    "LimitAssessment",
    "assess_specification",
    "band_m2_bound",
    "poisson_kernel",
    "rect_bound",
    "theta_q",
    "triangle_bound",
    "triangle_coefficients",
]

RectConvention = Literal["thesis", "rigorous"]
TriVariant = Literal["printed", "corrected", "rigorous", "literal"]
RECT_CONVENTIONS: tuple[RectConvention, ...] = ("thesis", "rigorous")
TRI_VARIANTS: tuple[TriVariant, ...] = ("printed", "corrected", "rigorous", "literal")
#: Range of the frequencies (RHP zero, band edges, notch), rad/s: roll damping works near 1 rad/s;
#: beyond it the kernel and the bounds under- or overflow.
MIN_FREQUENCY = 1e-6
MAX_FREQUENCY = 1e3


def poisson_kernel(q: float, w: npt.ArrayLike) -> F64:
    """Poisson kernel W(q, w) = q / (q^2 + w^2) of eq (3.22), 1/(rad/s)."""
    _check_q(q)
    wa = checks.array("w", w, lo=-MAX_FREQUENCY, hi=MAX_FREQUENCY)
    return np.asarray(q / (q * q + wa * wa), dtype=np.float64)


def theta_q(q: float, wa: float, wb: float) -> float:
    """Kernel mass Theta_q(wa, wb) = atan(wb/q) - atan(wa/q) of eq (3.24), rad (wb may be inf)."""
    _check_q(q)
    wa = checks.number("wa", wa, -MAX_FREQUENCY, MAX_FREQUENCY, unit="rad/s")
    if not (wb == math.inf or -MAX_FREQUENCY <= wb <= MAX_FREQUENCY):
        raise ConfigError(f"wb: expected a frequency in [{-MAX_FREQUENCY:g}, {MAX_FREQUENCY:g}] rad/s or inf, got {wb}")
    return math.atan(wb / q) - math.atan(wa / q)


def _check_q(q: float) -> None:
    if not (math.isfinite(q) and MIN_FREQUENCY <= q <= MAX_FREQUENCY):
        raise ConfigError(f"q: expected an RHP zero in [{MIN_FREQUENCY:g}, {MAX_FREQUENCY:g}] rad/s, got {q}")


def _check_band(w1: float, w2: float) -> None:
    if not (math.isfinite(w1) and math.isfinite(w2) and 0 <= w1 < w2 <= MAX_FREQUENCY):
        raise ConfigError(f"band: expected 0 <= w1 < w2 <= {MAX_FREQUENCY:g} rad/s, got w1 = {w1}, w2 = {w2}")


def _check_m(name: str, m: float, upper: float = 1.0) -> None:
    if not (math.isfinite(m) and 0 < m < upper):
        raise ConfigError(f"{name}: expected 0 < {name} < {upper}, got {m}")


def _exp_bound(context: str, log_bound: float) -> float:
    """``exp(log_bound)``, a NumericalError when the bound is beyond floating point (a band or
    notch so deep that no finite out-of-band peak satisfies the Poisson integral)."""
    if not log_bound < math.log(sys.float_info.max):
        raise NumericalError(
            f"{context}: the bound exp({log_bound:.6g}) overflows: the specification admits no finite out-of-band peak"
        )
    return math.exp(log_bound)


def rect_bound(M1: float, q: float, w1: float, w2: float, convention: RectConvention = "thesis") -> float:
    """Lower bound on M2 = sup |S| outside [w1, w2] from |S| <= M1 inside (three rectangles).

    ``"thesis"`` (eq 3.27): ``M2 >= M1^(-Theta / (pi - Theta))``;
    ``"rigorous"``: ``M2 >= M1^(-Theta / (pi/2 - Theta))`` with ``Theta = Theta_q(w1, w2)``.
    """
    _check_q(q)
    _check_band(w1, w2)
    _check_m("M1", M1)
    th = theta_q(q, w1, w2)
    if convention in RECT_CONVENTIONS:
        e = -th / ((math.pi if convention == "thesis" else math.pi / 2) - th)
        _exp_bound("rect_bound", e * math.log(M1))  # refuses a bound beyond floating point
        return float(M1**e)
    raise ConfigError(f"convention: expected one of {RECT_CONVENTIONS}, got {convention!r}")


def triangle_coefficients(
    q: float, w1: float, ws: float, w2: float, variant: TriVariant = "corrected"
) -> tuple[float, float]:
    """Coefficients (d1, d2) with int_w1^w2 ln|S_tri| W dw = d1 ln M1 + d2 ln M3 (eqs 3.28-3.29).

    ``"corrected"`` / ``"rigorous"``: exact integral of the V profile (d1 + d2 = Theta(w1, w2));
    ``"printed"``: without the factor 1/2 on the log terms; ``"literal"``: also with the printed
    signs of the Theta terms. See the module docstring.
    """
    _check_q(q)
    _check_band(w1, w2)
    if not (w1 < ws < w2):
        raise ConfigError(f"ws: expected w1 < ws < w2, got w1 = {w1}, ws = {ws}, w2 = {w2}")
    half = 1.0 if variant in ("printed", "literal") else 0.5
    if variant not in TRI_VARIANTS:
        raise ConfigError(f"variant: expected one of {TRI_VARIANTS}, got {variant!r}")
    L1 = math.log((ws * ws + q * q) / (w1 * w1 + q * q))
    L2 = math.log((w2 * w2 + q * q) / (ws * ws + q * q))
    T1 = theta_q(q, w1, ws)
    T2 = theta_q(q, ws, w2)
    if variant == "literal":
        T1, T2 = -T1, -T2
    hq = half * q
    d1 = (ws * T1 - hq * L1) / (ws - w1) + (hq * L2 - ws * T2) / (w2 - ws)
    d2 = (hq * L1 - w1 * T1) / (ws - w1) + (w2 * T2 - hq * L2) / (w2 - ws)
    return d1, d2


def triangle_bound(
    M1: float, M3: float, q: float, w1: float, ws: float, w2: float, variant: TriVariant = "printed"
) -> float:
    """Lower bound on M2 from the V-shaped ("triangle") ln|S| on [w1, w2] (eq 3.30).

    ``"printed"``/``"corrected"``/``"literal"``: ``M2 >= exp(-(d1 ln M1 + d2 ln M3)/(pi - Theta))``;
    ``"rigorous"``: ``M2 >= exp(-(d1 ln M1 + d2 ln M3)/(pi/2 - Theta))``, Theta = Theta_q(w1, w2).
    """
    _check_m("M1", M1)
    _check_m("M3", M3, upper=M1 + 1e-300)
    d1, d2 = triangle_coefficients(q, w1, ws, w2, variant)
    th = theta_q(q, w1, w2)
    integral = d1 * math.log(M1) + d2 * math.log(M3)
    denom = math.pi / 2 - th if variant == "rigorous" else math.pi - th
    return _exp_bound("triangle_bound", -integral / denom)


def band_m2_bound(q: float, w: npt.ArrayLike, mag: npt.ArrayLike, w1: float, w2: float) -> float:
    """Rigorous lower bound on sup_{w outside [w1, w2]} |S| of a design with magnitude ``mag``.

    From (3.22) on the half-axis: ``(pi/2 - Theta) ln M2 >= -int_w1^w2 ln|S| W dw``, the band integral
    evaluated by the trapezoid rule on the samples of ``w`` inside [w1, w2] (rad/s). A stable design
    whose out-of-band peak is below this value contradicts the Poisson integral.
    """
    _check_q(q)
    _check_band(w1, w2)
    wa = checks.array("w", w, ndim=1, lo=0.0, hi=MAX_FREQUENCY)
    ma = checks.array("mag", mag, ndim=1, size=wa.size, lo=0.0, hi=1e300, lo_open=True)
    inside = (wa >= w1) & (wa <= w2)
    if inside.sum() < 2:
        raise ConfigError(f"w: expected at least 2 samples inside [{w1}, {w2}], got {int(inside.sum())}")
    f = np.log(ma[inside]) * poisson_kernel(q, wa[inside])
    integral = float(np.trapezoid(f, wa[inside]))
    th = theta_q(q, float(wa[inside][0]), float(wa[inside][-1]))
    return _exp_bound("band_m2_bound", -integral / (math.pi / 2 - th))


@dataclass(frozen=True)
class LimitAssessment:
    """Answer to "can a linear controller meet M1 on [w1, w2] and M3 at ws, and at what M2?".

    ``m2_min`` holds the lower bounds on the out-of-band peak by convention; ``m2_required`` is
    the rigorous one valid for any design (rectangles, rigorous); ``m2_required_v_shape`` the
    rigorous one for a V-shaped ln|S|. ``feasible`` is None when no M2 was given, else whether
    the given M2 is not below ``m2_required`` (a necessary condition only).
    """

    M1: float
    M3: float
    q: float
    w1: float
    ws: float
    w2: float
    m2_min: dict[str, float]
    m2_required: float
    m2_required_v_shape: float
    M2: float | None
    feasible: bool | None

    def summary(self) -> str:
        """One line of text."""
        s = (
            f"|S| <= {self.M1} on [{self.w1:.4g}, {self.w2:.4g}] rad/s with min {self.M3} at {self.ws:.4g} "
            f"(q = {self.q}): any stable linear loop has sup|S| outside >= {self.m2_required:.4f} "
            f"(>= {self.m2_required_v_shape:.4f} for a V-shaped ln|S|)"
        )
        if self.M2 is not None:
            s += f"; M2 = {self.M2}: {'not excluded' if self.feasible else 'IMPOSSIBLE'}"
        return s


def assess_specification(
    M1: float, M3: float, q: float, w1: float, w2: float, ws: float | None = None, M2: float | None = None
) -> LimitAssessment:
    """Check a roll-damping specification against the Poisson-integral limits.

    Parameters
    ----------
    M1 : in-band peak of |S|, - (0 < M1 < 1)
    M3 : notch depth at ``ws``, - (0 < M3 <= M1)
    q : RHP zero of the rudder-to-roll response, rad/s
    w1, w2 : damping band, rad/s
    ws : notch frequency, rad/s (default: band centre (w1 + w2)/2)
    M2 : out-of-band amplification one is willing to accept, - (optional)
    """
    ws_ = 0.5 * (w1 + w2) if ws is None else ws
    m2 = {f"rect {c}": rect_bound(M1, q, w1, w2, c) for c in RECT_CONVENTIONS}
    for v in ("printed", "corrected", "rigorous"):
        m2[f"tri {v}"] = triangle_bound(M1, M3, q, w1, ws_, w2, v)
    req = m2["rect rigorous"]
    if M2 is not None and not (math.isfinite(M2) and M2 > 0):
        raise ConfigError(f"M2: expected a finite number > 0, got {M2}")
    return LimitAssessment(
        M1, M3, q, w1, ws_, w2, m2, req, m2["tri rigorous"], M2, None if M2 is None else bool(M2 >= req)
    )
