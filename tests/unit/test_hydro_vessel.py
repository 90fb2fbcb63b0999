"""The Python surface of the 6-DOF Cummins vessel on a synthetic, Kramers-Kronig consistent database."""

from __future__ import annotations

import numpy as np
import pytest

from marine._core.hydro import CumminsVessel, FluidMemory, rigid_body_mass_matrix
from marine._core.waves import WaveField
from marine.errors import ConfigError
from marine.hydro import make_hydro_data

MASS = 9.0e6
# per DOF: c s / (s^2 + 2 z w0 s + w0^2), a passive kernel with K(0) = 0
TERMS = [(4e4, 0.7, 0.8), (1.2e5, 0.6, 0.9), (3e6, 0.6, 1.1), (2e6, 0.6, 1.2), (1.5e9, 0.6, 1.0), (3e7, 0.6, 0.9)]
A_INF = np.array([1e6, 6e6, 8e6, 5e7, 1.5e9, 1.2e9])


def _kernel(w: np.ndarray) -> np.ndarray:
    s = 1j * w[:, None]
    c, z, w0 = (np.array(x) for x in zip(*TERMS, strict=True))
    out: np.ndarray = c * s / (s**2 + 2 * z * w0 * s + w0**2)
    return out


def _data() -> object:
    w = np.linspace(0.02, 4.0, 200)
    k = _kernel(w)
    a = np.zeros((w.size, 6, 6))
    b = np.zeros((w.size, 6, 6))
    idx = np.arange(6)
    a[:, idx, idx] = A_INF + k.imag / w[:, None]
    b[:, idx, idx] = k.real
    heading = np.radians(np.arange(0.0, 360.0, 45.0))
    ex = np.ones((w.size, heading.size, 6), dtype=complex) * 1e5
    c = np.zeros((6, 6))
    c[2, 2] = 1025 * 9.81 * 1200
    c[3, 3] = MASS * 9.81 * 2
    c[4, 4] = MASS * 9.81 * 60
    m_rb = rigid_body_mass_matrix(MASS, np.zeros(3), np.diag([MASS * 49.0, MASS * 225.0, MASS * 256.0]))
    return make_hydro_data(
        omega=w,
        heading=heading,
        added_mass=a,
        damping=b,
        added_mass_inf=np.diag(A_INF),
        hydrostatic=c,
        m_rb=m_rb,
        excitation=ex,
        drift=None,
        rho=1025.0,
        g=9.81,
        depth=float("inf"),
        reference_point=(0.0, 0.0, 0.0),
    )


def test_fit_matches_the_analytic_kernel_and_is_passive() -> None:
    d = _data()
    fm = FluidMemory(d)  # type: ignore[arg-type]
    w = np.linspace(0.05, 3.9, 50)
    re, im = fm.kernel(w)
    k = _kernel(w)
    for i in range(6):
        err = np.max(np.abs(re[:, i, i] + 1j * im[:, i, i] - k[:, i])) / np.max(np.abs(k[:, i]))
        assert err < 0.05, (i, err)
    assert fm.max_pole_real_part < 0 and fm.min_passivity_eigenvalue >= -1e-6


def test_free_decay_heave_period_from_python() -> None:
    d = _data()
    v = CumminsVessel(d, FluidMemory(d), kinematics="quaternion")  # type: ignore[arg-type]
    wn = d.natural_frequency(2)  # type: ignore[attr-defined]
    assert wn is not None
    tn = 2 * np.pi / wn
    h = tn / 200
    out = v.simulate(np.array([0, 0, 0.1, 0, 0, 0.0]), np.zeros(6), h, int(6 * tn / h))
    z = out.eta[:, 2]
    t = out.t
    up = [t[k - 1] - z[k - 1] * (t[k] - t[k - 1]) / (z[k] - z[k - 1]) for k in range(1, z.size) if z[k - 1] < 0 <= z[k]]
    tp = (up[-1] - up[0]) / (len(up) - 1)
    assert tp == pytest.approx(tn, rel=0.01)


def test_bad_arguments_name_the_field() -> None:
    d = _data()
    fm = FluidMemory(d)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="kinematics"):
        CumminsVessel(d, fm, kinematics="rodrigues")  # type: ignore[arg-type]
    v = CumminsVessel(d, fm)  # type: ignore[arg-type]
    field = WaveField.from_components(np.array([9.0]), np.array([1.0]), np.array([0.0]), np.array([0.0]))
    with pytest.raises(ConfigError, match=r"wave.omega\[0\]"):
        v.simulate(np.zeros(6), np.zeros(6), 0.1, 10, field=field)
    with pytest.raises(ConfigError, match="n_steps"):
        v.simulate(np.zeros(6), np.zeros(6), 0.1, 0)
