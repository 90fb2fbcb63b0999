"""Shared conversion helpers of the hydrodynamic readers."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine._core.hydro import HydroData
from marine.errors import ConfigError

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

#: Frame change z up / y port -> z down / y starboard, per DOF.
SIGN: F64 = np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
#: Cap on the number of frequencies and headings a reader accepts (checked before allocating).
MAX_FREQUENCIES = 4096
MAX_HEADINGS = 720


def from_source_heading(beta: F64) -> F64:
    """ "From" heading relative to the bow (y starboard) of a "towards" angle ``beta`` (z up, y port)."""
    theta: F64 = np.mod(np.pi - np.asarray(beta, dtype=np.float64), 2.0 * np.pi)
    # values within 1e-12 of 2 pi are 0 (the source listed 180 deg, for instance)
    theta[np.isclose(theta, 2.0 * np.pi, rtol=0.0, atol=1e-12)] = 0.0
    return theta


def check_sizes(source: str, n_omega: int, n_heading: int) -> None:
    """Caps on the database size, before anything is allocated."""
    if not 1 <= n_omega <= MAX_FREQUENCIES:
        raise ConfigError(f"{source}.omega: expected 1..={MAX_FREQUENCIES} frequencies, got {n_omega}")
    if not 1 <= n_heading <= MAX_HEADINGS:
        raise ConfigError(f"{source}.heading: expected 1..={MAX_HEADINGS} headings, got {n_heading}")


def make_hydro_data(
    *,
    omega: F64,
    heading: F64,
    added_mass: F64,
    damping: F64,
    added_mass_inf: F64,
    hydrostatic: F64,
    m_rb: F64,
    excitation: C128,
    drift: F64 | None,
    rho: float,
    g: float,
    depth: float,
    reference_point: tuple[float, float, float],
    symmetry_tol: float = 5e-2,
) -> HydroData:
    """Sorts headings into [0, 2 pi) ascending and builds the validated :class:`HydroData`.

    All inputs already in the project's axes and time convention; ``excitation`` complex
    ``(n_omega, n_heading, 6)``, matrices ``(n_omega, 6, 6)`` or ``(6, 6)``.
    """
    order = np.argsort(heading, kind="stable")
    heading = np.asarray(heading, dtype=np.float64)[order]
    excitation = np.asarray(excitation)[:, order, :]
    if drift is not None:
        drift = np.ascontiguousarray(np.asarray(drift, dtype=np.float64)[:, order, :])
    return HydroData(
        np.ascontiguousarray(omega, dtype=np.float64),
        np.ascontiguousarray(heading),
        np.ascontiguousarray(added_mass, dtype=np.float64),
        np.ascontiguousarray(damping, dtype=np.float64),
        np.ascontiguousarray(added_mass_inf, dtype=np.float64),
        np.ascontiguousarray(hydrostatic, dtype=np.float64),
        np.ascontiguousarray(m_rb, dtype=np.float64),
        np.ascontiguousarray(excitation.real, dtype=np.float64),
        np.ascontiguousarray(excitation.imag, dtype=np.float64),
        drift=drift,
        rho=float(rho),
        g=float(g),
        depth=float(depth),
        reference_point=reference_point,
        symmetry_tol=symmetry_tol,
    )
