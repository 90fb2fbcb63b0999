"""1-DOF roll seakeeping model of the thesis, Sec 3.1.2 (eqs 3.1-3.19).

Thin, typed wrappers over the Rust core. SI units and radians; encounter angle ``chi`` as in
Fig 2.8 (0 = following, pi/2 = beam, pi = head seas); forward speed ``u`` in m/s.

Conventions (see also DESIGN.md §4 "weather"):

* hull-data approximations (eqs 3.8-3.10): ``k_roll = 0.35 B_OA``, ``I_add = 0.3 I``, so
  ``w0 = sqrt(g GM_t / (1.3 (0.35 B_OA)^2))``; with the public MSS naval-vessel data
  (GM_t 1.1 m, B_OA 8.6 m) ``w0 = 0.95718 rad/s`` (spec §8 #5: the RRD design of Sec 3.1.4
  uses 1.1135 rad/s for the same ship);
* damping ``zeta`` from Table 3.1 by linear interpolation in speed (0-25 kn, no extrapolation);
* RAO per unit wave **slope** (eq 3.16), so the roll spectrum and time series use the slope
  spectrum ``S_slope = omega^4 / g^2 S`` (spec §8 #4);
* components are given on the wave-frequency grid and mapped pairwise to
  ``w_e = omega - omega^2 U cos(chi) / g``; negative ``w_e`` are kept with their sign.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import _core, checks
from marine.config import MAX_OMEGA
from marine.errors import ConfigError

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

__all__ = [
    "G",
    "KNOT",
    "TABLE_3_1_SPEED_KN",
    "TABLE_3_1_ZETA",
    "WAVE_OMEGA_MAX",
    "LinearRoll",
    "RollSpectrum",
    "components_from_spectrum",
    "encounter_frequency",
    "roll_ode",
    "roll_rao",
    "roll_rms",
    "roll_spectrum",
    "roll_time_series",
    "zeta_from_speed",
]

G = _core.G
KNOT = _core.seakeeping.KNOT
TABLE_3_1_SPEED_KN = tuple(_core.seakeeping.TABLE_3_1_SPEED_KN)
TABLE_3_1_ZETA = tuple(_core.seakeeping.TABLE_3_1_ZETA)

#: Upper wave-frequency cut-off of the wave-slope spectrum, rad/s, in every roll computation of
#: Ch. 3: the seakeeping spectra and realisations (Figs 3.3/3.4), the RRD linear estimate and
#: time-domain runs (Table 3.2, Fig 3.8) and the fin/rudder disturbance scaling (Tables 3.3/3.4).
#: [ASSUMED] The thesis states none; the slope spectrum decays only as 1/omega (its variance
#: diverges, spec section 1.4), and in quartering seas (chi = 45 deg at 15 kn) waves near 2.5 rad/s
#: are overtaken with |omega_e| at the roll resonance (|omega_e| = w0 = 0.957 rad/s at omega = 2.49
#: rad/s), so the 45-deg roll depends on it: spectral RMS (Hs 1 m, T1 7.5 s, 15 kn, w0 0.957) 1.080 /
#: 1.441 / 1.572 / 1.574 deg with 2 / 2.5 / 3 / 5 rad/s, of which 0 / 21.5 / 33 / 33 % of the
#: variance has |omega_e| in the RRD damping band [0.75, 1.25] x 1.1135 rad/s. 2.5 rad/s matches the
#: thesis' own 45-deg realisation (Fig 3.4: 1.4475 deg); beam and bow seas change by < 0.1 %
#: between 2.5 and 5 rad/s (2.734 / 1.179 deg).
WAVE_OMEGA_MAX = 2.5
#: Largest spectral density of an elevation spectrum, m^2 s/rad (a 100 m sea peaks below 1e5).
MAX_DENSITY = 1e10

#: Linear roll model ``a phi'' + b phi' + c phi = f`` (eq 3.6): ``LinearRoll(a, b, c)`` or
#: ``LinearRoll.from_hull(gm_t, boa, volume, zeta, rho)`` (eqs 3.8-3.10; ``rho`` 1025 kg/m^3 by
#: default, the MSS file's 1014 does not change w0); ``a`` (kg m^2), ``b`` (N m s/rad), ``c``
#: (N m/rad), ``w0`` (rad/s), ``zeta``, ``gain`` (rad/(N m)).
LinearRoll = _core.seakeeping.LinearRoll
#: What :func:`roll_spectrum` returns: ``omega_e`` (rad/s), ``s_phi_wave``, ``s_phi_enc`` (rad^2 s/rad).
RollSpectrum = _core.seakeeping.RollSpectrum


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(np.atleast_1d(np.asarray(x, dtype=np.float64)))


def zeta_from_speed(u: float) -> float:
    """Roll damping ratio at forward speed ``u`` (m/s), Table 3.1 with linear interpolation."""
    return _core.seakeeping.roll_zeta_from_speed(float(u))


def encounter_frequency(omega: npt.ArrayLike, u: float, chi: float) -> F64:
    """Encounter frequency ``w_e = omega - omega^2 U cos(chi) / g`` (eq 2.19), rad/s, signed.

    The :func:`marine.waves.encounter_frequency` of the waves module.
    """
    from marine import waves

    return waves.encounter_frequency(omega, u, chi)


def roll_rao(omega: npt.ArrayLike, chi: float, u: float, w0: float, zeta: float) -> C128:
    """Roll RAO per unit wave slope (eq 3.16) at wave frequencies ``omega`` (rad/s), complex."""
    return _core.seakeeping.roll_rao(_arr(omega), float(chi), float(u), float(w0), float(zeta))


def roll_spectrum(
    omega: npt.ArrayLike, s_elev: npt.ArrayLike, chi: float, u: float, w0: float, zeta: float
) -> RollSpectrum:
    """Roll spectrum (eq 3.1) on the wave-frequency grid.

    Parameters
    ----------
    omega : wave frequencies, rad/s
    s_elev : elevation spectrum S(omega), m^2 s/rad
    chi : encounter angle, rad (0 = following seas)
    u : forward speed, m/s
    w0 : natural roll frequency, rad/s
    zeta : roll damping ratio

    Returns
    -------
    RollSpectrum
        ``omega_e``: encounter frequencies, rad/s (signed); ``s_phi_wave``: |R|^2 S_slope per unit
        wave frequency, rad^2 s/rad (integrates to the variance); ``s_phi_enc``: the same per unit
        encounter frequency, ``s_phi_wave / |dw_e/domega|``.
    """
    return _core.seakeeping.roll_spectrum(_arr(omega), _arr(s_elev), float(chi), float(u), float(w0), float(zeta))


def roll_rms(omega: npt.ArrayLike, s_elev: npt.ArrayLike, chi: float, u: float, w0: float, zeta: float) -> float:
    """Spectral roll RMS, rad: ``sqrt(int |R|^2 S_slope d omega)`` by the trapezoidal rule on ``omega``."""
    w = checks.array("omega", omega, ndim=1, min_size=2, lo=0.0, hi=MAX_OMEGA)
    if np.any(np.diff(w) <= 0):
        raise ConfigError(f"omega: expected increasing frequencies, got {w.tolist()!r:.200}")
    s = checks.array("s_elev", s_elev, ndim=1, size=w.size, lo=0.0, hi=MAX_DENSITY)
    s_phi = roll_spectrum(w, s, chi, u, w0, zeta).s_phi_wave
    return float(np.sqrt(np.trapezoid(s_phi, w)))


def components_from_spectrum(omega: npt.ArrayLike, s_elev: npt.ArrayLike, seed: int) -> tuple[F64, F64]:
    """Elevation amplitudes ``sqrt(2 S(omega_i) d omega_i)`` and uniform random phases (seeded).

    ``d omega_i`` are the widths of the cells around each ``omega_i`` (midpoint rule: half
    distances to the neighbours). Returns ``(amp m, eps rad)``.
    """
    w = checks.array("omega", omega, ndim=1, min_size=2, lo=0.0, hi=MAX_OMEGA, lo_open=True)
    s = checks.array("s_elev", s_elev, ndim=1, size=w.size, lo=0.0, hi=MAX_DENSITY)
    seed = checks.integer("seed", seed)
    if np.any(np.diff(w) <= 0):
        raise ConfigError(f"omega: expected increasing frequencies, got {w.tolist()!r:.200}")
    edges = np.concatenate([[w[0] - (w[1] - w[0]) / 2], (w[1:] + w[:-1]) / 2, [w[-1] + (w[-1] - w[-2]) / 2]])
    dw = np.diff(edges)
    rng = np.random.default_rng(seed)
    eps = rng.uniform(0.0, 2.0 * np.pi, size=w.size)
    return np.sqrt(2.0 * s * dw), eps


def roll_time_series(
    omega: npt.ArrayLike,
    amp: npt.ArrayLike,
    eps: npt.ArrayLike,
    w0: float,
    zeta: float,
    h: float,
    n: int,
    chi: npt.ArrayLike,
    u: npt.ArrayLike,
) -> F64:
    """Roll angle (rad) at ``t_k = k h``, ``k = 0..n-1``, by eq (3.19).

    ``omega``, ``amp``, ``eps``: wave components (rad/s, elevation amplitude m, phase rad).
    ``chi`` and ``u`` per sample (length ``n``) or constant (length 1); the encounter phase
    ``int w_e(chi(t), U(t)) dt`` is integrated online (trapezoidal rule).
    """
    return _core.seakeeping.roll_time_series(
        _arr(omega), _arr(amp), _arr(eps), float(w0), float(zeta), float(h), int(n), _arr(chi), _arr(u)
    )


def roll_ode(
    model: LinearRoll,
    h: float,
    n: int,
    phi0: float = 0.0,
    p0: float = 0.0,
    k_p_abs: float = 0.0,
    k_phi3: float = 0.0,
    omega: npt.ArrayLike | None = None,
    amp: npt.ArrayLike | None = None,
    eps: npt.ArrayLike | None = None,
    chi: npt.ArrayLike | None = None,
    u: npt.ArrayLike | None = None,
) -> F64:
    """Integrates the roll ODE (eqs 3.2-3.6) with RK4; returns ``(n, 2)`` rows ``[phi, p]`` at ``t_k = k h``.

    Forcing ``f = c sin(chi) sum_i k_i amp_i cos(theta_i + eps_i)`` (eq 3.14, the Froude-Krylov
    moment with the exponential dropped); no components = free motion. ``k_p_abs`` (N m s^2)
    and ``k_phi3`` (N m) are the nonlinear damping and restoring terms of eqs (3.3)-(3.4).
    """

    def opt(x: npt.ArrayLike | None) -> F64 | None:
        return None if x is None else _arr(x)

    return _core.seakeeping.roll_ode(
        model.a,
        model.b,
        model.c,
        float(h),
        int(n),
        float(phi0),
        float(p0),
        float(k_p_abs),
        float(k_phi3),
        opt(omega),
        opt(amp),
        opt(eps),
        opt(chi),
        opt(u),
    )
