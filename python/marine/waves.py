"""Ocean waves (thesis Ch. 2, Sec 2.3): spectra, WMO sea-state codes, encounter frequency.

Thin typed wrappers over the Rust core (``marine._core``). Units: SI, angular frequencies in
rad/s, spectra one-sided in m^2 s, angles in rad (names ending ``_deg`` in degrees).

Conventions
-----------
* ``chi`` is the encounter angle of Fig 2.8: 0 = following seas, pi/2 = beam, pi = head seas;
  ``chi = beta - psi`` with ``beta`` the direction the waves travel towards.
* Scenario files give ``direction_deg`` = direction the waves come **from**; the propagation
  direction is ``beta = radians(direction_deg) + pi``.

Examples
--------
>>> from marine import waves
>>> s = waves.spectrum("mpm", hs=2.5, t1=8.0)
>>> round(s.moment(0), 6)
0.390625
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt

from marine import _core, checks
from marine.config import WaveSection
from marine.errors import ConfigError

__all__ = [
    "RHO_WATER",
    "G",
    "MpmCoefficients",
    "RaoTable",
    "RaoValue",
    "WaveField",
    "WaveSample",
    "WaveSeries",
    "drift_table",
    "first_order_derivative",
    "first_order_response",
    "mean_drift",
    "rao_table",
    "slowly_varying_drift",
    "wave_field",
    "wave_field_from_config",
    "EncounterSpectrum",
    "SeaState",
    "Spectrum",
    "TorsethaugenPart",
    "encounter_frequency",
    "encounter_jacobian",
    "encounter_spectrum",
    "max_encounter_frequency",
    "propagation_direction",
    "sea_state_code",
    "singular_frequency",
    "spectrum",
    "spectrum_from_config",
    "wave_frequencies",
    "wmo_table",
]

F64 = npt.NDArray[np.float64]
#: Gravity used by the core, m/s^2.
G = _core.G
#: Sea-water density used by default for normalised RAO tables, kg/m^3.
RHO_WATER = _core.RHO_WATER
#: The Rust spectrum class (validated; build it with :func:`spectrum`).
Spectrum = _core.waves.Spectrum
#: The Rust wave-field class (seeded sum of sinusoids; build it with :func:`wave_field`).
WaveField = _core.waves.WaveField
#: What ``WaveField.time_series`` returns: ``t``, ``elevation``, ``slope_x``/``slope_y`` (or None).
WaveSeries = _core.waves.WaveSeries
#: The Rust RAO / drift table class (build it with :func:`rao_table` / :func:`drift_table`).
RaoTable = _core.waves.RaoTable
#: A row of Table 2.2 (WMO sea-state codes): ``code``, ``description``, Hs interval
#: ``[hs_min, hs_max)`` in m (the Rust class ``WmoSeaState``).
SeaState = _core.waves.WmoSeaState
#: What :func:`encounter_spectrum` returns (eq 2.22): ``omega``, ``omega_e`` (rad/s), ``density``
#: (m^2 s, NaN where ``singular``), ``singular`` mask, ``singular_frequency`` (rad/s or None).
EncounterSpectrum = _core.waves.EncounterSpectrum
#: What ``WaveField.sample`` returns: ``elevation`` (m), ``slope_x`` / ``slope_y`` (rad).
WaveSample = _core.waves.WaveSample
#: What ``Spectrum.mpm_coefficients()`` returns: ``a`` (m^2 s^-4), ``b`` (s^-4) of eq (2.7).
MpmCoefficients = _core.waves.MpmCoefficients
#: What ``RaoTable.interpolate`` returns: ``amplitude`` and ``phase`` (rad) per DOF.
RaoValue = _core.waves.RaoValue
#: One part of a Torsethaugen spectrum (``Spectrum.torsethaugen_parts()``): ``hs`` (m), ``tp`` (s),
#: ``gamma`` and the shape constants ``n``, ``m``, ``g0``, ``a_gamma``.
TorsethaugenPart = _core.waves.TorsethaugenPart

SpectrumKind = Literal["mpm", "pm", "jonswap", "torsethaugen"]
#: Torsethaugen parameterisation: ``"2004"`` (simplified, DNV-RP-C205; default) or ``"1996"`` (full).
TorsethaugenModel = Literal["2004", "1996"]
#: RAO interpolation convention (``"amplitude_phase"`` is the default).
RaoInterpolation = Literal["amplitude_phase", "real_imaginary"]
Normalisation = Literal["none", "dnv", "exact"]


def _arr(x: npt.ArrayLike) -> F64:
    return np.ascontiguousarray(x, dtype=np.float64)


def _map(f: object, omega: npt.ArrayLike, *args: float) -> F64:
    a = _arr(omega)
    out: F64 = f(a.reshape(-1), *args)  # type: ignore[operator]
    return out.reshape(a.shape)


def spectrum(
    kind: SpectrumKind,
    hs: float = 0.0,
    *,
    t1: float | None = None,
    tz: float | None = None,
    tp: float | None = None,
    w0: float | None = None,
    wind_speed: float | None = None,
    gamma: float = 3.3,
    sigma_a: float = 0.07,
    sigma_b: float = 0.09,
    normalisation: Normalisation = "dnv",
    torsethaugen_model: TorsethaugenModel = "2004",
) -> Spectrum:
    """Build a validated wave spectrum.

    Parameters
    ----------
    kind
        ``"mpm"`` (ITTC / Modified Pierson-Moskowitz, eq 2.7), ``"pm"`` (Pierson-Moskowitz,
        fully developed, from ``wind_speed`` at 19.5 m or one period), ``"jonswap"``,
        ``"torsethaugen"`` (double peaked, see ``torsethaugen_model``).
    hs
        Significant wave height, m (for ``"pm"`` implied by the wind speed: leave 0).
    t1, tz, tp, w0
        Exactly one period convention for ``"mpm"``: mean period T1 (eq 2.7 as printed), zero
        crossing Tz, peak Tp (s) or modal frequency w0 (rad/s). JONSWAP and Torsethaugen use ``tp``.
    wind_speed
        Wind speed at 19.5 m for ``"pm"``, m/s.
    gamma, sigma_a, sigma_b
        JONSWAP peak enhancement and widths below / above the peak.
    normalisation
        JONSWAP: ``"none"``, ``"dnv"`` (1 - 0.287 ln gamma) or ``"exact"`` (Hm0 = Hs).
    torsethaugen_model
        ``"2004"`` (Torsethaugen & Haver 2004 simplified model, DNV-RP-C205 3.5.7; default) or
        ``"1996"`` (Torsethaugen 1996 full model, SINTEF STF22 A96204).

    Returns
    -------
    Spectrum
        The Rust object; ``density(omega)`` gives S in m^2 s.

    Raises
    ------
    ConfigError
        On a bad value or combination, naming the field.
    """
    periods = {k: v for k, v in (("t1", t1), ("tz", tz), ("tp", tp), ("w0", w0)) if v is not None}
    for k, v in periods.items():
        if not math.isfinite(v) or v <= 0:
            raise ConfigError(f"wave.{k}: expected a finite number > 0, got {v!r}")
    if kind == "mpm":
        if len(periods) != 1:
            raise ConfigError(f"wave: expected exactly one of t1, tz, tp, w0 for spectrum 'mpm', got {sorted(periods)}")
        return _core.waves.Spectrum.mpm(float(hs), **{k: float(v) for k, v in periods.items()})
    if kind == "pm":
        if hs:
            raise ConfigError(f"wave.hs: expected 0 for spectrum 'pm' (Hs is implied by the wind speed), got {hs!r}")
        if wind_speed is not None:
            if periods:
                raise ConfigError(
                    f"wave: expected wind_speed or one period for spectrum 'pm', got both ({sorted(periods)})"
                )
            return _core.waves.Spectrum.pierson_moskowitz(float(wind_speed))
        if len(periods) != 1:
            raise ConfigError(
                f"wave: expected wind_speed or exactly one of t1, tz, tp, w0 for 'pm', got {sorted(periods)}"
            )
        # B of the MPM form from the period (unit Hs: B does not depend on Hs), then U from B = 0.74 (g/U)^4
        b = _core.waves.Spectrum.mpm(1.0, **{k: float(v) for k, v in periods.items()}).mpm_coefficients()
        assert b is not None
        return _core.waves.Spectrum.pierson_moskowitz(G * (0.74 / b.b) ** 0.25)
    if kind == "jonswap":
        if tp is None or len(periods) != 1:
            raise ConfigError(f"wave: expected only tp for spectrum 'jonswap', got {sorted(periods)}")
        return _core.waves.Spectrum.jonswap(
            float(hs), float(tp), float(gamma), float(sigma_a), float(sigma_b), normalisation
        )
    if kind == "torsethaugen":
        if tp is None or len(periods) != 1:
            raise ConfigError(f"wave: expected only tp for spectrum 'torsethaugen', got {sorted(periods)}")
        return _core.waves.Spectrum.torsethaugen(float(hs), float(tp), torsethaugen_model)
    raise ConfigError(f"wave.spectrum: expected one of 'mpm', 'pm', 'jonswap', 'torsethaugen', got {kind!r}")


def spectrum_from_config(wave: WaveSection) -> Spectrum | None:
    """The spectrum of a validated ``[wave]`` section (``None`` for ``spectrum = "none"``)."""
    if wave.spectrum == "none":
        return None
    norm: Normalisation = wave.normalisation or ("dnv" if wave.dnv_normalisation else "none")
    return spectrum(
        wave.spectrum,
        0.0 if wave.spectrum == "pm" else wave.hs,
        t1=wave.t1,
        tz=wave.tz,
        tp=wave.tp,
        w0=wave.w0,
        wind_speed=wave.wind_speed,
        gamma=wave.gamma,
        sigma_a=wave.sigma_a,
        sigma_b=wave.sigma_b,
        normalisation=norm,
        torsethaugen_model=wave.torsethaugen_model or "2004",
    )


def propagation_direction(direction_from_deg: float) -> float:
    """Propagation direction ``beta`` (rad, towards) from the scenario ``direction_deg`` (from)."""
    deg = checks.number("direction_from_deg", direction_from_deg, -360.0, 360.0)  # as [wave] direction_deg
    return math.remainder(math.radians(deg) + math.pi, 2 * math.pi)


# --------------------------------------------------------------------------- encounter


def encounter_frequency(omega: npt.ArrayLike, u: float, chi: float) -> F64:
    """Encounter frequency ``w_e = w - w^2 U cos(chi)/g`` (eq 2.19), rad/s, signed.

    Parameters
    ----------
    omega
        Wave frequencies, rad/s (any shape).
    u
        Forward speed, m/s.
    chi
        Encounter angle, rad (0 following seas, pi head seas).
    """
    return _map(_core.waves.encounter_frequency, omega, float(u), float(chi))


def encounter_jacobian(omega: npt.ArrayLike, u: float, chi: float) -> F64:
    """``d w_e/d w = 1 - 2 w U cos(chi)/g`` (eq 2.21), dimensionless."""
    return _map(_core.waves.encounter_jacobian, omega, float(u), float(chi))


def singular_frequency(u: float, chi: float) -> float | None:
    """Wave frequency ``w* = g/(2 U cos chi)`` where ``d w_e/d w = 0`` (rad/s), or None if ``U cos chi <= 0``."""
    return _core.waves.singular_frequency(float(u), float(chi))


def max_encounter_frequency(u: float, chi: float) -> float | None:
    """Largest encounter frequency ``g/(4 U cos chi)`` (rad/s), or None if unbounded."""
    return _core.waves.max_encounter_frequency(float(u), float(chi))


def wave_frequencies(omega_e: float, u: float, chi: float) -> F64:
    """All wave frequencies (rad/s, ascending) with ``|w_e(w)| = |omega_e|``: up to three (Fig 2.9)."""
    return _core.waves.wave_frequencies(float(omega_e), float(u), float(chi))


def encounter_spectrum(
    spec: Spectrum, omega: npt.ArrayLike, u: float, chi: float, jacobian_floor: float = 1e-6
) -> EncounterSpectrum:
    """Map ``spec`` sampled on the wave-frequency grid ``omega`` to encounter frequencies (eq 2.22).

    Parameters
    ----------
    spec
        The wave spectrum.
    omega
        Wave frequencies, rad/s (flattened).
    u
        Forward speed, m/s.
    chi
        Encounter angle, rad (0 following seas, pi head seas).
    jacobian_floor
        Points with ``|d w_e / d w|`` below it are flagged ``singular``.

    Returns
    -------
    EncounterSpectrum
        ``omega``, ``omega_e`` (rad/s), ``density`` (m^2 s), ``singular`` mask and
        ``singular_frequency`` (rad/s or None).
    """
    w = _arr(omega).reshape(-1)
    return _core.waves.encounter_spectrum(w, spec.density(w), float(u), float(chi), float(jacobian_floor))


# --------------------------------------------------------------------------- WMO codes


def sea_state_code(hs: float) -> SeaState:
    """WMO sea-state code of a significant wave height ``hs`` (m), lower-inclusive intervals (§8 #9).

    Parameters
    ----------
    hs
        Significant wave height, m (>= 0).

    Returns
    -------
    SeaState
        The row of Table 2.2: ``code``, ``description``, ``[hs_min, hs_max)`` in m.
    """
    return _core.waves.sea_state_code(float(hs))


def wmo_table() -> list[SeaState]:
    """Table 2.2, codes 0..9.

    Returns
    -------
    list of SeaState
        The ten rows, in code order.
    """
    return _core.waves.wmo_sea_states()


# --------------------------------------------------------------------------- synthesis

Discretisation = Literal["uniform", "random_in_band", "equal_energy"]


def wave_field(
    spec: Spectrum,
    *,
    n_components: int = 200,
    omega_min: float = 0.1,
    omega_max: float = 3.0,
    discretisation: Discretisation = "random_in_band",
    beta: float = 0.0,
    spreading_s: float | None = None,
    n_directions: int = 1,
    seed: int = 0,
) -> WaveField:
    """Seeded sum-of-sinusoids realisation of ``spec`` (eqs 2.10-2.15).

    Parameters
    ----------
    spec
        The spectrum.
    n_components
        Number of frequencies N (times ``n_directions`` components in total).
    omega_min, omega_max
        Frequency band, rad/s.
    discretisation
        ``"uniform"`` (end points included, repeats after 2 pi/dw), ``"random_in_band"``
        (default: one random frequency per band) or ``"equal_energy"``.
    beta
        Mean propagation direction (towards), rad.
    spreading_s, n_directions
        cos-2s directional spreading; ``None`` / 1 = long-crested.
    seed
        Seed of every random draw (ChaCha8): same seed, bit-identical field.
    """
    if not 0 <= int(seed) < 2**64:
        raise ConfigError(f"run.seed: expected an integer in [0, 2^64), got {seed!r}")
    return _core.waves.WaveField(
        spec,
        int(n_components),
        float(omega_min),
        float(omega_max),
        discretisation,
        float(beta),
        None if spreading_s is None else float(spreading_s),
        int(n_directions),
        int(seed),
    )


def wave_field_from_config(wave: WaveSection, seed: int) -> WaveField | None:
    """The wave field of a validated ``[wave]`` section (``None`` for ``spectrum = "none"``)."""
    spec = spectrum_from_config(wave)
    if spec is None:
        return None
    sp = wave.spreading
    return wave_field(
        spec,
        n_components=wave.n_components,
        omega_min=wave.omega_min,
        omega_max=wave.omega_max,
        discretisation=wave.discretisation,
        beta=propagation_direction(wave.direction_deg),
        spreading_s=None if sp is None else sp.s,
        n_directions=1 if sp is None else sp.n_directions,
        seed=seed,
    )


# --------------------------------------------------------------------------- RAO loads


def _table_arrays(
    omega: npt.ArrayLike, heading: npt.ArrayLike, values: dict[str, npt.ArrayLike]
) -> tuple[F64, F64, dict[str, npt.NDArray[np.float64]]]:
    w = _arr(omega)
    h = _arr(heading)
    if w.ndim != 1 or h.ndim != 1:
        raise ConfigError(f"rao.omega / rao.heading: expected 1-D arrays, got shapes {w.shape} and {h.shape}")
    out = {}
    for name, v in values.items():
        a = _arr(v)
        if a.ndim == 2:
            a = a[:, :, None]
        if a.ndim != 3 or a.shape[:2] != (w.size, h.size):
            raise ConfigError(
                f"rao.{name}: expected shape ({w.size}, {h.size}, n_dof) (n_omega, n_heading, n_dof), got {a.shape}"
            )
        out[name] = a
    return w, h, out


def rao_table(
    omega: npt.ArrayLike,
    heading: npt.ArrayLike,
    amplitude: npt.ArrayLike,
    phase: npt.ArrayLike,
    *,
    interpolation: RaoInterpolation = "amplitude_phase",
) -> RaoTable:
    """A first-order force or motion RAO table.

    Parameters
    ----------
    omega
        Frequencies, rad/s, strictly increasing.
    heading
        Encounter angles chi, rad, strictly increasing in [0, 2 pi) (0 following, pi head seas);
        interpolation wraps around at 2 pi.
    amplitude, phase
        Arrays of shape (n_omega, n_heading, n_dof) (or (n_omega, n_heading) for one DOF):
        |F| (per unit amplitude; normalised by rho g for loads as in eq 2.16) and arg F, rad.
    interpolation
        Between nodes (linear in frequency and, periodically, in heading): ``"amplitude_phase"``
        (default; amplitude and phase, the phase along the shortest arc) or ``"real_imaginary"``
        (real and imaginary parts). Both give the node values at the nodes.
    """
    w, h, a = _table_arrays(omega, heading, {"amplitude": amplitude, "phase": phase})
    if a["amplitude"].shape != a["phase"].shape:
        raise ConfigError(f"rao.phase: expected shape {a['amplitude'].shape}, got {a['phase'].shape}")
    return _core.waves.RaoTable(w, h, a["amplitude"], a["phase"], interpolation)


def drift_table(omega: npt.ArrayLike, heading: npt.ArrayLike, coefficient: npt.ArrayLike) -> RaoTable:
    """A signed mean-drift coefficient table D (per unit amplitude squared), shape (n_omega, n_heading, n_dof)."""
    w, h, a = _table_arrays(omega, heading, {"coefficient": coefficient})
    return _core.waves.RaoTable.drift(w, h, a["coefficient"])


def _scale(normalised: bool, rho: float, g: float) -> float:
    if normalised and not (math.isfinite(rho) and rho > 0):
        raise ConfigError(f"rho: expected a finite density > 0 kg/m^3, got {rho!r}")
    return rho * g if normalised else 1.0


def first_order_response(
    table: RaoTable,
    field: WaveField,
    psi: float,
    dt: float,
    n: int,
    *,
    start: tuple[float, float] = (0.0, 0.0),
    velocity: tuple[float, float] = (0.0, 0.0),
    t0: float = 0.0,
    normalised: bool = True,
    rho: float = RHO_WATER,
    outside: Literal["error", "zero"] = "error",
) -> F64:
    """First-order wave loads (or motions) at ``t0 + m dt``, shape (n, n_dof) (eq 2.16, first term).

    ``tau_j = scale sum_k |F_j(w_k, chi_k)| A_k cos(phi_k(t) + arg F_j)`` with ``chi_k = beta_k - psi``
    and ``phi_k`` the wave phase at the reference point moving at ``velocity`` (m/s, NED), so each
    component is seen at its encounter frequency (eq 2.19). ``scale = rho g`` for normalised
    load tables (``normalised=True``, thesis), 1 for dimensional tables or motion RAOs.
    """
    return _core.waves.first_order_series(
        table,
        field,
        float(psi),
        _scale(normalised, rho, G),
        float(dt),
        int(n),
        float(start[0]),
        float(start[1]),
        float(velocity[0]),
        float(velocity[1]),
        float(t0),
        outside,
    )


def first_order_derivative(
    table: RaoTable,
    field: WaveField,
    psi: float,
    dt: float,
    n: int,
    *,
    order: Literal[0, 1, 2] = 1,
    start: tuple[float, float] = (0.0, 0.0),
    velocity: tuple[float, float] = (0.0, 0.0),
    t0: float = 0.0,
    normalised: bool = False,
    rho: float = RHO_WATER,
    outside: Literal["error", "zero"] = "error",
) -> F64:
    """Wave-frequency velocities (``order=1``) or accelerations (``order=2``) from motion RAOs, shape (n, n_dof).

    The exact time derivatives of :func:`first_order_response`: each component
    ``Re(c e^{i phi_k(t)})`` becomes ``Re(i w_e c e^{i phi_k})`` (velocity) and
    ``Re(-w_e^2 c e^{i phi_k})`` (acceleration), ``w_e`` the encounter frequency of the point
    moving at ``velocity``. ``order=0`` gives the positions (exact ``sin``/``cos`` per sample).
    Motion RAOs are dimensional, so ``normalised`` defaults to False (scale 1).
    """
    return _core.waves.first_order_derivative_series(
        table,
        field,
        float(psi),
        _scale(normalised, rho, G),
        float(dt),
        int(n),
        order,
        float(start[0]),
        float(start[1]),
        float(velocity[0]),
        float(velocity[1]),
        float(t0),
        outside,
    )


def mean_drift(
    table: RaoTable,
    field: WaveField,
    psi: float,
    *,
    normalised: bool = True,
    rho: float = RHO_WATER,
    outside: Literal["error", "zero"] = "error",
) -> F64:
    """Mean wave drift per DOF, ``scale sum_k D(w_k, chi_k) A_k^2`` (eq 2.16 second term read as a mean, §8 #2)."""
    return _core.waves.mean_drift(table, field, float(psi), _scale(normalised, rho, G), outside)


def slowly_varying_drift(
    table: RaoTable,
    field: WaveField,
    psi: float,
    dt: float,
    n: int,
    *,
    start: tuple[float, float] = (0.0, 0.0),
    velocity: tuple[float, float] = (0.0, 0.0),
    t0: float = 0.0,
    normalised: bool = True,
    rho: float = RHO_WATER,
    outside: Literal["error", "zero"] = "error",
) -> F64:
    """Slowly-varying drift by Newman's approximation, shape (n, n_dof); its mean is :func:`mean_drift`."""
    return _core.waves.slowly_varying_drift_series(
        table,
        field,
        float(psi),
        _scale(normalised, rho, G),
        float(dt),
        int(n),
        float(start[0]),
        float(start[1]),
        float(velocity[0]),
        float(velocity[1]),
        float(t0),
        outside,
    )
