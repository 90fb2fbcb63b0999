"""Linear rudder-to-roll model G_phi(s) of thesis eq (3.20) (Sec 3.1.3, spec §2.3).

    G_phi(s) = K_roll (q1 - s)(q2 + s) / ((p1 + s)(p2 + s)(s^2 + 2 zeta_phi w_phi s + w_phi^2))

``q1 > 0`` is the non-minimum-phase (right-half-plane) zero of the rudder-to-roll response.
Input: rudder angle delta (rad); output: roll angle phi (rad). Frequencies in rad/s.

Default plant (:meth:`RollPlant.naval_15kn`): the thesis gives only q1 = 0.1794 rad/s. The other
numbers are the poles and LHP zero obtained by linearising the public MSS naval-vessel model at
15 kn (spec §2.3): poles -0.4252, -0.0401, -0.1071 +/- 1.1384j, q2 = 0.336 rad/s. K_roll is not
given anywhere; :func:`k_roll_estimate` documents the value used (rudder lift moment about the roll
axis over the roll inertia, the high-frequency asymptote G ~ -K_roll / s^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from marine import checks
from marine.errors import ConfigError
from marine.seakeeping import KNOT

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

__all__ = ["RollPlant", "k_roll_estimate", "plant_from_naval"]

#: Poles of the naval-vessel linearisation at 15 kn (spec §2.3), rad/s.
NAVAL_15KN_POLES = (-0.4252, -0.0401, complex(-0.1071, 1.1384), complex(-0.1071, -1.1384))
#: LHP zero q2 of the same linearisation, rad/s (spec §2.3, "q2 ~= 0.336").
NAVAL_15KN_Q2 = 0.336
#: RHP zero q1, rad/s (thesis Sec 3.1.4).
THESIS_Q1 = 0.1794


def k_roll_estimate(
    speed: float = 15.0 * KNOT,
    rho: float = 1014.0,
    rudder_area: float = 1.5,
    dcl_per_deg: float = 0.054,
    z_r: float = 2.97,
    roll_inertia: float = 2.3763e6 + 7.74e5,
) -> float:
    """High-frequency rudder-to-roll gain K_roll, rad/s^2 per rad of rudder.

    ``K_roll = (rho/2) U^2 A_r dC_L/d(delta) z_r / (I_xx - K_pdot)``: the roll moment of the rudder
    lift about the roll axis divided by the roll inertia, which is the asymptote
    ``G_phi(s) -> -K_roll / s^2`` of eq (3.20) for |s| >> all poles and zeros. Defaults: MSS
    naval vessel (rho = 1014 kg/m^3, A_r = 1.5 m^2, dC_L/d(delta) = 0.054 /deg, I_xx = 2.3763e6,
    K_pdot = -7.74e5 kg m^2), U = 15 kn, and the lever arm z_r = 2.97 m that reproduces
    q1 = 0.1794 rad/s (spec §2.3, §8 #6). An ESTIMATE (sway/yaw coupling ignored): the thesis gives
    no K_roll. Only the control-effort cost (eq 3.41) and the LQG benchmark depend on it; the
    sensitivity of the IMC/optimised designs does not (spec §3.5).
    """
    # ranges of a ship (beyond them the product overflows or underflows)
    speed = checks.number("k_roll_estimate.speed", speed, 0.0, 100.0, lo_open=True, unit="m/s")
    rho = checks.number("k_roll_estimate.rho", rho, 0.0, 1e4, lo_open=True, unit="kg/m^3")
    rudder_area = checks.number("k_roll_estimate.rudder_area", rudder_area, 1e-6, 1e4, unit="m^2")
    dcl_per_deg = checks.number("k_roll_estimate.dcl_per_deg", dcl_per_deg, 0.0, 10.0, lo_open=True, unit="1/deg")
    z_r = checks.number("k_roll_estimate.z_r", z_r, 1e-6, 1e4, unit="m")
    roll_inertia = checks.number("k_roll_estimate.roll_inertia", roll_inertia, 1e-6, 1e15, unit="kg m^2")
    lift_per_rad = 0.5 * rho * speed**2 * rudder_area * dcl_per_deg * 180.0 / math.pi
    return lift_per_rad * z_r / roll_inertia


def _check_pos(name: str, v: float) -> float:
    if not (math.isfinite(v) and v > 0):
        raise ConfigError(f"RollPlant.{name}: expected a finite number > 0, got {v}")
    return float(v)


@dataclass(frozen=True)
class RollPlant:
    """Rudder-to-roll transfer function of eq (3.20), all parameters in rad/s except ``k_roll``.

    Parameters
    ----------
    k_roll : gain K_roll, rad/s^2 per rad (non-zero; G ~ -k_roll/s^2 at high frequency)
    q1 : right-half-plane zero, rad/s (> 0)
    q2 : left-half-plane zero at -q2, rad/s (> 0)
    p1, p2 : real poles at -p1, -p2, rad/s (> 0)
    w_phi : natural frequency of the roll mode, rad/s (> 0)
    zeta_phi : relative damping of the roll mode, - (0 < zeta_phi < 1)

    Examples
    --------
    >>> from marine.rrd import RollPlant
    >>> g = RollPlant.naval_15kn()
    >>> bool(g.q1 > 0), g.to_scipy().den.size
    (True, 5)
    """

    k_roll: float
    q1: float
    q2: float
    p1: float
    p2: float
    w_phi: float
    zeta_phi: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.k_roll) and self.k_roll != 0):
            raise ConfigError(f"RollPlant.k_roll: expected a finite non-zero number, got {self.k_roll}")
        for name in ("q1", "q2", "p1", "p2", "w_phi"):
            _check_pos(name, getattr(self, name))
        if not (math.isfinite(self.zeta_phi) and 0 < self.zeta_phi < 1):
            raise ConfigError(f"RollPlant.zeta_phi: expected 0 < zeta_phi < 1, got {self.zeta_phi}")

    @classmethod
    def naval_15kn(cls, q1: float = THESIS_Q1, k_roll: float | None = None) -> RollPlant:
        """Default documented plant: naval vessel at 15 kn (spec §2.3) with the thesis' q1."""
        p = NAVAL_15KN_POLES[2]
        assert isinstance(p, complex)
        w = abs(p)
        return cls(
            k_roll=k_roll_estimate() if k_roll is None else k_roll,
            q1=q1,
            q2=NAVAL_15KN_Q2,
            p1=-float(np.real(NAVAL_15KN_POLES[0])),
            p2=-float(np.real(NAVAL_15KN_POLES[1])),
            w_phi=w,
            zeta_phi=-p.real / w,
        )

    @classmethod
    def from_poles_zeros(cls, k_roll: float, q1: float, q2: float, poles: npt.ArrayLike) -> RollPlant:
        """Build from two real stable poles and one stable complex pair (any order), rad/s."""
        pz = np.asarray(poles, dtype=np.complex128).reshape(-1)
        if pz.size != 4:
            raise ConfigError(f"RollPlant.poles: expected 4 poles, got {pz.size}")
        real = sorted((p for p in pz if abs(p.imag) < 1e-12), key=lambda p: p.real)
        cplx = [p for p in pz if abs(p.imag) >= 1e-12]
        if len(real) != 2 or len(cplx) != 2 or any(p.real >= 0 for p in pz):
            raise ConfigError(f"RollPlant.poles: expected two real and one complex pair, all stable, got {pz}")
        w = float(abs(cplx[0]))
        return cls(k_roll, q1, q2, -real[0].real, -real[1].real, w, -cplx[0].real / w)

    # -- polynomial form (numpy convention: highest power first) --------------------------------
    @property
    def num(self) -> F64:
        """Numerator coefficients K (q1 - s)(q2 + s)."""
        return np.asarray(self.k_roll * np.polymul([-1.0, self.q1], [1.0, self.q2]), dtype=np.float64)

    @property
    def den(self) -> F64:
        """Denominator coefficients (s + p1)(s + p2)(s^2 + 2 zeta w s + w^2)."""
        quad = [1.0, 2 * self.zeta_phi * self.w_phi, self.w_phi**2]
        return np.asarray(np.polymul(np.polymul([1.0, self.p1], [1.0, self.p2]), quad), dtype=np.float64)

    def poles(self) -> C128:
        """The four poles, rad/s."""
        r = np.sqrt(1 - self.zeta_phi**2) * self.w_phi
        sig = -self.zeta_phi * self.w_phi
        return np.array([-self.p1, -self.p2, complex(sig, r), complex(sig, -r)], dtype=np.complex128)

    def zeros(self) -> F64:
        """The two zeros [q1, -q2], rad/s."""
        return np.array([self.q1, -self.q2])

    @property
    def dc_gain(self) -> float:
        """G_phi(0) = K q1 q2 / (p1 p2 w^2), rad roll per rad rudder."""
        return self.k_roll * self.q1 * self.q2 / (self.p1 * self.p2 * self.w_phi**2)

    def freqresp(self, w: npt.ArrayLike) -> C128:
        """G_phi(j w) for frequencies ``w`` (rad/s)."""
        s = 1j * checks.array("w", w)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            h = np.asarray(np.polyval(self.num, s) / np.polyval(self.den, s), dtype=np.complex128)
        return checks.finite_result("RollPlant.freqresp", h)

    def to_control(self) -> Any:
        """G_phi as a python-control ``TransferFunction`` (needs the optional ``control`` package)."""
        from marine.rrd.tf import TransferFunction

        return TransferFunction(self.num, self.den).to_control()

    def to_scipy(self) -> Any:
        """G_phi as a ``scipy.signal.TransferFunction``."""
        from marine.rrd.tf import TransferFunction

        return TransferFunction(self.num, self.den).to_scipy()

    def ss(self) -> tuple[F64, F64, F64, F64]:
        """Controllable-canonical state-space (A, B, C, D) of G_phi (scipy.signal.tf2ss)."""
        from scipy.signal import tf2ss

        A, B, C, D = tf2ss(self.num, self.den)
        return (np.asarray(A, float), np.asarray(B, float), np.asarray(C, float), np.asarray(D, float))

    def describe(self) -> str:
        """One-paragraph report of poles, zeros and gains."""
        ps = ", ".join(f"{p.real:.4f}{p.imag:+.4f}j" if p.imag else f"{p.real:.4f}" for p in self.poles())
        return (
            f"G_phi: K_roll = {self.k_roll:.4g} rad/s^2/rad, zeros {self.q1:.4f} (RHP), {-self.q2:.4f}; "
            f"poles {ps}; roll mode w = {self.w_phi:.4f} rad/s, zeta = {self.zeta_phi:.4f}; "
            f"DC gain {self.dc_gain:.4g} rad/rad"
        )


def plant_from_naval(speed: float, z_r: float = 2.97, x_r: float = -23.79) -> RollPlant:
    """G_phi of eq (3.20) from the linearised MSS naval vessel (``marine.naval.rudder_roll_tf``).

    Parameters
    ----------
    speed : surge speed of the linearisation, m/s
    z_r : rudder centre-of-pressure depth below the model origin, m (2.97 m gives q1 = 0.1794 at 15 kn)
    x_r : rudder centre-of-pressure x in the body frame, m

    The reduced model's rudder-to-roll transfer function ``gain prod(s - z)/prod(s - p)`` must have
    one RHP zero q1, one LHP zero -q2, two real poles and one complex pair; then
    ``K_roll = -gain``.
    """
    from marine import naval
    from marine.errors import NumericalError

    tf = naval.rudder_roll_tf(float(speed), z_r=float(z_r), x_r=float(x_r))
    zeros = np.asarray(tf.zeros, dtype=np.complex128)
    poles = np.asarray(tf.poles, dtype=np.complex128)
    if zeros.size != 2 or poles.size != 4 or np.any(np.abs(zeros.imag) > 1e-9):
        raise NumericalError(
            f"plant_from_naval: linearisation at U = {speed} m/s, z_r = {z_r} m has zeros {zeros} and poles "
            f"{poles}; eq (3.20) needs 2 real zeros and 4 poles"
        )
    zr = np.sort(zeros.real)
    if not (zr[0] < 0 < zr[1]):
        raise NumericalError(
            f"plant_from_naval: zeros {zr} are not one RHP and one LHP zero (U = {speed}, z_r = {z_r})"
        )
    return RollPlant.from_poles_zeros(-float(tf.gain), float(zr[1]), float(-zr[0]), poles)
