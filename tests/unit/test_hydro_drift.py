"""Mean and Newman slowly-varying wave drift of the 6-DOF vessel from the drift coefficients of the
database (issue 18). Independent values: the mean drift of a seeded sea against the spectral integral
``2 int S(w) D(w) dw`` (trapezoid on a fine grid), the long-run time mean of Newman's slowly-varying
drift against the same integral, and a single-component (infinitely narrow-band) sea, for which
Newman's approximation is exactly the mean drift ``a^2 D``. The database is the bundled barge with
its first-order excitation zeroed (the loads are then the drift alone) and frequency-dependent drift
coefficients of both signs."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from marine import _core
from marine.hydro import read_capytaine

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
HS, TP = 2.0, 8.0
BAND = (0.3, 2.0)


def _drift(w: np.ndarray) -> np.ndarray:
    """D(w) per m^2 (6 DOFs): surge grows with w, sway negative, yaw changes sign at 1 rad/s."""
    return np.stack([800.0 * w**2, -2500.0 * w, 0 * w, 0 * w, 0 * w, 4000.0 * (w - 1.0)], axis=-1)


@pytest.fixture(scope="module")
def vessel() -> _core.hydro.CumminsVessel:
    src = read_capytaine(BARGE, symmetry_tol=0.2)
    w = np.asarray(src.omega)
    nh = len(src.heading)
    drift = np.repeat(_drift(w)[:, None, :], nh, axis=1)
    zero = np.zeros((len(w), nh, 6))
    data = _core.hydro.HydroData(
        src.omega, src.heading, src.added_mass, src.damping, src.added_mass_inf, src.hydrostatic,
        src.m_rb, zero, zero, drift=drift, rho=src.rho, g=src.g, reference_point=src.reference_point,
        symmetry_tol=0.2,
    )  # fmt: skip
    return _core.hydro.CumminsVessel(data, _core.hydro.FluidMemory(data, tol=0.05, coupling_threshold=1.0))


def _integral() -> np.ndarray:
    spec = _core.waves.Spectrum.jonswap(HS, TP)
    wg = np.linspace(*BAND, 20001)
    s = np.asarray(spec(wg))
    return np.array([2.0 * np.trapezoid(s * _drift(wg)[:, d], wg) for d in range(6)])


def _field(n: int, seed: int) -> _core.waves.WaveField:
    return _core.waves.WaveField(_core.waves.Spectrum.jonswap(HS, TP), n_components=n, omega_min=BAND[0],
                                 omega_max=BAND[1], beta=math.pi, seed=seed)  # fmt: skip


def test_mean_drift_is_the_spectral_integral(vessel: _core.hydro.CumminsVessel) -> None:
    want = _integral()
    f = vessel.wave_loads(_field(400, 5), np.array([0.0, 123.4]))
    assert np.all(f[0] == f[1])  # constant
    # 400 random-in-band components: the sum of a_k^2 D(w_k) is the integral to ~1 % (Riemann sum)
    for d in (0, 1, 5):
        assert f[0, d] == pytest.approx(want[d], rel=0.02, abs=0.02 * np.abs(want).max()), d


def test_newman_drift_time_mean_is_the_spectral_integral(vessel: _core.hydro.CumminsVessel) -> None:
    want = _integral()
    field = _field(200, 11)
    t = np.arange(0.0, 20000.0, 0.5)
    slow = vessel.wave_loads(field, t, slow_drift=True)
    mean = vessel.wave_loads(field, t[:1])[0]
    assert np.std(slow[:, 0]) > 0.1 * abs(mean[0])  # it does vary slowly
    for d in (0, 1):  # one sign of D over the band: the O(N) form keeps every pair
        assert np.mean(slow[:, d]) == pytest.approx(mean[d], rel=0.03)
        assert np.mean(slow[:, d]) == pytest.approx(want[d], rel=0.04)


def test_newman_drift_of_a_single_component_is_the_mean_drift(vessel: _core.hydro.CumminsVessel) -> None:
    field = _field(1, 2)
    t = np.linspace(0.0, 3000.0, 7)
    slow = vessel.wave_loads(field, t, slow_drift=True)
    a2 = float(field.amplitude[0]) ** 2
    # the database holds D at its frequencies, interpolated linearly in between
    w_data = np.asarray(read_capytaine(BARGE, symmetry_tol=0.2).omega)
    d_data = _drift(w_data)
    want = a2 * np.array([np.interp(float(field.omega[0]), w_data, d_data[:, d]) for d in range(6)])
    np.testing.assert_allclose(slow, np.broadcast_to(want, slow.shape), rtol=1e-12, atol=1e-12 * np.abs(want).max())
    np.testing.assert_allclose(vessel.wave_loads(field, t[:1])[0], want, rtol=1e-12, atol=1e-9)
