"""Wind, ocean current and DP environment models (thesis eqs 2.26-2.29, 4.3-4.4).

Thin, typed wrappers over the Rust core (``marine._core``). SI units and radians.

Direction conventions (DESIGN.md §3):

* wind: scenario files give the direction the wind comes **from**; the core works with the
  direction it flows **towards**, ``beta_w = direction_from + pi``
  (:func:`wind_flow_direction_from_met`). The angle of attack is
  ``gamma_rw = -atan2(v_rw, u_rw)`` (Fossen 2021): 0 = head wind, +pi/2 = wind on the port beam.
* current: ``beta_c`` is the direction the current flows **towards** (as in the scenario files).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import _core, checks
from marine.config import MAX_OMEGA

F64 = npt.NDArray[np.float64]

__all__ = [
    "BlendermannParams",
    "GustingWind",
    "RelativeVelocity",
    "RelativeWind",
    "WindLoadModel",
    "bias_gauss_markov",
    "bias_wiener",
    "blendermann_params",
    "blendermann_ship_types",
    "current_body",
    "gust_spectrum",
    "gusting_wind",
    "relative_velocity",
    "relative_wind",
    "slow_current",
    "wave_frequency_motion",
    "wf_stationary_variance",
    "wind_flow_direction_from_met",
]

WindLoadModel = _core.wind.WindLoadModel
#: What :func:`relative_wind` returns (eq 2.26): ``u_rw``, ``v_rw``, ``speed`` (m/s), ``gamma`` (rad).
RelativeWind = _core.wind.RelativeWind
#: What :func:`blendermann_params` returns: ``cd_t``, ``cd_l_af_bow``, ``cd_l_af_stern``, ``delta``, ``kappa``.
BlendermannParams = _core.wind.BlendermannParams
#: What :func:`gusting_wind` returns: ``speed`` (m/s) and the gust ``variance`` ((m/s)^2).
GustingWind = _core.wind.GustingWind
#: What :func:`relative_velocity` returns (eq 2.29): ``nu_r``, ``speed`` (m/s), ``beta_r`` (rad).
RelativeVelocity = _core.current.RelativeVelocity


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(np.atleast_1d(np.asarray(x, dtype=np.float64)))


def relative_wind(u: float, v: float, psi: float, v_w: float, beta_w: float) -> RelativeWind:
    """Relative wind (eq 2.26).

    Parameters
    ----------
    u, v : body-frame ship velocities, m/s
    psi : heading, rad
    v_w : wind speed, m/s (>= 0)
    beta_w : direction the wind flows towards, rad (NED, clockwise from north)

    Returns
    -------
    RelativeWind
        ``u_rw``, ``v_rw`` (ship velocity relative to the air, body frame), ``speed`` V_rw (m/s)
        and the angle of attack ``gamma`` = -atan2(v_rw, u_rw) (rad).
    """
    return _core.wind.relative_wind(float(u), float(v), float(psi), float(v_w), float(beta_w))


def wind_flow_direction_from_met(direction_from: float) -> float:
    """Direction the wind flows towards (rad) from the direction it comes from (rad)."""
    return _core.wind.flow_direction_from_met(float(direction_from))


def blendermann_ship_types() -> list[str]:
    """Names of the ship types of Blendermann (1994)."""
    return _core.wind.blendermann_ship_types()


def blendermann_params(ship_type: str) -> BlendermannParams:
    """Published Blendermann (1994) coefficients of a ship type.

    Parameters
    ----------
    ship_type : one of :func:`blendermann_ship_types`

    Returns
    -------
    BlendermannParams
        ``cd_t``, ``cd_l_af_bow`` (CD_l_AF(0)), ``cd_l_af_stern`` (CD_l_AF(pi)), ``delta``,
        ``kappa``; ``WindLoadModel.blendermann`` takes it (or the five floats in that order).
    """
    return _core.wind.blendermann_params(ship_type)


def gust_spectrum(
    kind: str, omega: npt.ArrayLike, u10: float, kappa: float = 0.0026, length: float = 1800.0, z: float = 10.0
) -> F64:
    """Wind gust spectrum S(omega), (m/s)^2 s/rad, one-sided.

    Parameters
    ----------
    kind : ``"harris"`` (Harris 1971) or ``"norsok"`` (NORSOK N-003 / Frøya)
    omega : angular frequencies, rad/s
    u10 : mean wind speed 10 m above the sea, m/s
    kappa : surface drag coefficient (Harris)
    length : length scale, m (Harris)
    z : height above the sea, m (NORSOK)
    """
    return _core.wind.gust_spectrum(kind, _arr(omega), float(u10), float(kappa), float(length), float(z))


def gusting_wind(
    kind: str,
    u10: float,
    t: npt.ArrayLike,
    omega_min: float,
    omega_max: float,
    n: int,
    seed: int,
    kappa: float = 0.0026,
    length: float = 1800.0,
    z: float = 10.0,
) -> GustingWind:
    """Gusting wind speed (mean + gust) at times ``t`` (s), by seeded sums of sinusoids.

    Parameters
    ----------
    kind : ``"harris"`` or ``"norsok"`` (see :func:`gust_spectrum`)
    u10 : mean wind speed 10 m above the sea, m/s
    t : times, s
    omega_min, omega_max : frequency band of the components, rad/s
    n : number of components
    seed : random seed
    kappa, length, z : spectrum parameters (see :func:`gust_spectrum`)

    Returns
    -------
    GustingWind
        ``speed`` (m/s) at ``t`` and the ``variance`` of the synthesised gust, sum a_i^2 / 2, (m/s)^2.
    """
    return _core.wind.gusting_wind(
        kind, float(u10), _arr(t), float(omega_min), float(omega_max), int(n), int(seed), kappa, length, z
    )


def current_body(v_c: float, beta_c: float, psi: float) -> tuple[float, float]:
    """Body-frame current (u_c, v_c), m/s (eq 2.28); ``beta_c`` flows-towards direction, rad."""
    return _core.current.current_body(float(v_c), float(beta_c), float(psi))


def relative_velocity(nu: npt.ArrayLike, psi: float, v_c: float, beta_c: float) -> RelativeVelocity:
    """Velocity relative to the water (eq 2.29).

    Parameters
    ----------
    nu : body velocities [u, v, r], m/s, m/s, rad/s
    psi : heading, rad
    v_c : current speed, m/s
    beta_c : direction the current flows towards, rad

    Returns
    -------
    RelativeVelocity
        ``nu_r`` = [u - u_c, v - v_c, r], ``speed`` U_cr (m/s), ``beta_r`` = atan2(v_r, u_r) (rad).
    """
    return _core.current.relative_velocity(_arr(nu), float(psi), float(v_c), float(beta_c))


def slow_current(
    speed: float,
    speed_sigma: float,
    direction: float,
    direction_sigma: float,
    time_constant: float,
    h: float,
    n: int,
    seed: int,
) -> F64:
    """Slowly varying current (first-order Gauss-Markov speed and direction, bounded).

    Returns an ``(n, 2)`` array of (speed m/s, flows-towards direction rad) after each step ``h`` (s).
    Bounds: speed in [0, speed + 4 speed_sigma], direction within +-4 direction_sigma.
    """
    return _core.current.slow_current(
        float(speed),
        float(speed_sigma),
        float(direction),
        float(direction_sigma),
        float(time_constant),
        float(h),
        int(n),
        int(seed),
    )


def bias_wiener(q_b: npt.ArrayLike, b0: npt.ArrayLike, h: float, n: int, seed: int) -> F64:
    """Wiener bias b_dot = w_b (eq 4.3), intensities ``q_b``; ``(n, 3)`` values after each step."""
    return _core.disturbance.bias_wiener(_arr(q_b), _arr(b0), float(h), int(n), int(seed))


def bias_gauss_markov(q_b: npt.ArrayLike, t_b: npt.ArrayLike, b0: npt.ArrayLike, h: float, n: int, seed: int) -> F64:
    """First-order Gauss-Markov bias b_dot = -b / T + w_b; ``(n, 3)`` values after each step."""
    return _core.disturbance.bias_gauss_markov(_arr(q_b), _arr(t_b), _arr(b0), float(h), int(n), int(seed))


def wave_frequency_motion(
    w0: npt.ArrayLike,
    lam: npt.ArrayLike,
    sigma_w: npt.ArrayLike,
    h: float,
    n: int,
    seed: int,
    stationary: bool = True,
) -> F64:
    """Second-order wave-frequency motion of eq (4.4) for surge, sway and yaw.

    Parameters
    ----------
    w0 : dominating wave frequencies, rad/s, shape (3,)
    lam : relative damping lambda, shape (3,)
    sigma_w : intensities, m, m, rad, shape (3,); ``K_w = 2 lambda w0 sigma_w``, unit white noise
    h : step, s (exact discretisation)
    n : number of steps
    seed : random seed
    stationary : start from the stationary distribution (else from zero)

    Returns
    -------
    ``(n, 3)`` array of eta_WF after each step.
    """
    return _core.disturbance.wave_frequency_motion(
        _arr(w0), _arr(lam), _arr(sigma_w), float(h), int(n), int(seed), stationary
    )


def wf_stationary_variance(w0: float, lam: float, sigma_w: float) -> float:
    """Stationary variance of eta_WF of eq (4.4) with unit white noise: ``lambda w0 sigma_w^2``."""
    w0 = checks.number("w0", w0, 0.0, MAX_OMEGA, lo_open=True, unit="rad/s")
    lam = checks.number("lam", lam, 0.0, 1.0, lo_open=True)
    sigma_w = checks.number("sigma_w", sigma_w, 0.0, 1e100)
    return float(lam * w0 * sigma_w**2)
