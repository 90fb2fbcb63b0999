"""Capytaine as a real dependency: mesh and solve a box barge, import it, check it against
hydrostatics and long-wave limits, and read Capytaine's own WAMIT export back."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from marine._core.hydro import CumminsVessel, FluidMemory
from marine.hydro import read_capytaine, read_wamit
from marine.hydro.barge import BEAM, DRAUGHT, LENGTH, RHO, mass_properties

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def barge(tmp_path_factory: pytest.TempPathFactory) -> tuple[object, Path]:
    pytest.importorskip("capytaine")
    import capytaine as cpt

    from marine.hydro.barge import box_barge_dataset

    omega = np.concatenate([np.linspace(0.1, 2.0, 12), [np.inf]])
    ds = box_barge_dataset(omega, [0.0, 45.0, 90.0, 180.0, 270.0], resolution=(16, 6, 3))
    out = tmp_path_factory.mktemp("barge")
    cpt.export_dataset(str(out / "barge.nc"), ds)
    from capytaine.io.wamit import export_to_wamit

    export_to_wamit(ds, str(out / "barge"), exports=("1", "3", "hst"))
    return ds, out


# Capytaine's surge-pitch damping on these coarse meshes is asymmetric by up to ~15 % of the pair
# scale below 2 rad/s (more above): the import tolerance is raised for it, and the fluid memory
# fits the symmetric mean (docs/decisions/hydro.md).
SYM_TOL = 0.2


def test_capytaine_import_matches_hydrostatics_and_long_waves(barge: tuple[object, Path]) -> None:
    _, out = barge
    d = read_capytaine(out / "barge.nc", symmetry_tol=SYM_TOL)
    g = d.g
    # waterplane stiffness rho g L B, and the body's mass (given explicitly)
    assert d.hydrostatic[2, 2] == pytest.approx(RHO * g * LENGTH * BEAM, rel=1e-6)
    m, _, _ = mass_properties()
    assert d.m_rb[0, 0] == pytest.approx(m)
    re, im = d.excitation
    # long waves: heave force -> -C33 (z down: the body is lifted), in phase with the crest
    i_head = int(np.argmin(np.abs(d.heading - 0.0)))
    f3 = complex(re[0, i_head, 2], im[0, i_head, 2])
    assert f3.real / d.hydrostatic[2, 2] == pytest.approx(-1.0, abs=0.03)
    assert abs(f3.imag) < 0.03 * d.hydrostatic[2, 2]
    # head seas: no sway, roll, yaw (symmetry)
    assert np.max(np.abs(re[:, i_head, [1, 3, 5]])) < 1e-6 * np.max(np.abs(re[:, i_head, 2]))
    # heave RAO tends to -1 (z down) at low frequency
    rr, ri = d.motion_rao()
    assert rr[0, i_head, 2] == pytest.approx(-1.0, abs=0.03)
    # fluid memory of real BEM data (band-limited: the passivity QP keeps Re K >= 0 beyond it).
    # Diagonal kernels only: with the surge-pitch / sway-roll couplings of this coarse mesh the
    # coupled kernel fails the matrix passivity check (eigenvalue -2.5e-2, a known open item).
    fm = FluidMemory(d, tol=0.05, coupling_threshold=1.0)
    assert [(p.i, p.j) for p in fm.pairs] == [(k, k) for k in range(6)]
    assert fm.max_pole_real_part < 0.0
    assert fm.min_passivity_eigenvalue >= -1e-6
    CumminsVessel(d, fm)


def test_capytaine_wamit_export_reads_back_to_the_same_model(barge: tuple[object, Path]) -> None:
    _, out = barge
    a = read_capytaine(out / "barge.nc", symmetry_tol=SYM_TOL)
    b = read_wamit(out / "barge", m_rb=a.m_rb, rho=a.rho, g=a.g, ij_order="capytaine", symmetry_tol=SYM_TOL)
    # Capytaine writes 7 significant digits (%12.6e): that is the agreement the files allow
    for name in ("omega", "heading", "added_mass", "damping", "added_mass_inf", "hydrostatic"):
        x, y = getattr(a, name), getattr(b, name)
        scale = np.max(np.abs(x))
        np.testing.assert_allclose(y, x, rtol=2e-6, atol=2e-6 * scale, err_msg=name)
    (xr, xi), (yr, yi) = a.excitation, b.excitation
    scale = np.max(np.hypot(xr, xi))
    np.testing.assert_allclose(yr, xr, atol=2e-6 * scale)
    np.testing.assert_allclose(yi, xi, atol=2e-6 * scale)


def _printed(ds: Any) -> Any:
    """The dataset with every value Capytaine 3.0's ``export_to_wamit`` writes replaced by the
    number its file holds, dimensional again as the WAMIT reader makes it (ULEN = 1): the
    formatter of ``capytaine.io.wamit`` (``%12.6e`` for PER and the coefficients, ``%12.6f`` for
    BETA in degrees), its normalisations (``A / rho``, ``B / (w rho)``, ``conj(F) / (rho g)``,
    ``C / (rho g)``) and the reader's ``2 pi / PER``, ``x rho``, ``(re + i im) rho g``."""
    e = lambda x: float(f"{x:12.6e}")  # noqa: E731
    p = ds.copy(deep=True)
    rho, g = float(ds["rho"].values), float(ds["g"].values)
    w = np.asarray(ds["omega"].values, dtype=np.float64)
    per = np.asarray(ds["period"].values, dtype=np.float64)
    fin = np.isfinite(w) & (w > 0)
    wp = w.copy()
    wp[fin] = [2.0 * np.pi / e(t) for t in per[fin]]
    am = p["added_mass"].transpose("omega", "influenced_dof", "radiating_dof")
    bd = p["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof")
    a_v, b_v = am.values.copy(), bd.values.copy()
    for k in range(len(w)):
        for i in range(6):
            for j in range(6):
                a_v[k, i, j] = e(a_v[k, i, j] / (rho * 1.0)) * rho * 1.0
                if fin[k]:
                    b_v[k, i, j] = e(b_v[k, i, j] / (w[k] * (rho * 1.0))) * rho * 1.0 * wp[k]
    p["added_mass"] = am.copy(data=a_v)
    p["radiation_damping"] = bd.copy(data=b_v)
    ex = p["excitation_force"].transpose("omega", "wave_direction", "influenced_dof")
    x_v = ex.values.copy()
    for idx in np.ndindex(x_v.shape):
        if fin[idx[0]]:
            fc = np.conj(x_v[idx] / (rho * g * 1.0 * 1.0))
            x_v[idx] = np.conj((e(fc.real) + 1j * e(fc.imag)) * rho * g * 1.0)
    p["excitation_force"] = ex.copy(data=x_v)
    c = p["hydrostatic_stiffness"]
    c_v = c.values.copy()
    for idx in np.ndindex(c_v.shape):
        c_v[idx] = e(c_v[idx] / (rho * g * 1.0)) * rho * g * 1.0
    p["hydrostatic_stiffness"] = c.copy(data=c_v)
    beta = np.asarray(ds["wave_direction"].values, dtype=np.float64)
    beta_p = np.radians([round(float(f"{np.degrees(b):12.6f}"), 9) for b in beta])
    return p.assign_coords(omega=wp, wave_direction=beta_p)


def test_capytaine_wamit_export_is_the_netcdf_model_at_the_printed_digits(barge: tuple[object, Path]) -> None:
    # Capytaine 3.0 writes WAMIT files with fixed format specs (no precision option), so the 1e-9
    # of the issue holds between the WAMIT files and the NetCDF data rounded as the files print
    # them: the WAMIT reader (and its conventions: transposed I J, conjugation, mirror, heading)
    # adds no error of its own
    ds, out = barge
    a = read_capytaine(_printed(ds), symmetry_tol=SYM_TOL)
    b = read_wamit(out / "barge", m_rb=a.m_rb, rho=a.rho, g=a.g, ij_order="capytaine", symmetry_tol=SYM_TOL)
    for name in ("omega", "heading", "added_mass", "damping", "added_mass_inf", "hydrostatic"):
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        np.testing.assert_allclose(y, x, rtol=1e-9, atol=1e-9 * np.max(np.abs(x)), err_msg=name)
    (xr, xi), (yr, yi) = a.excitation, b.excitation
    scale = np.max(np.hypot(xr, xi))
    np.testing.assert_allclose(yr, xr, rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(yi, xi, rtol=1e-9, atol=1e-9 * scale)
    # and the printing is what separates the unrounded models: 7 significant digits, 5e-7 of an
    # entry (B: PER printed too, twice that)
    u = read_capytaine(out / "barge.nc", symmetry_tol=SYM_TOL)
    x, y = np.asarray(u.added_mass), np.asarray(b.added_mass)
    big = np.abs(x) > 1e-3 * np.max(np.abs(x))
    assert np.max(np.abs(y - x)[big] / np.abs(x)[big]) <= 5e-7


def test_bundled_box_barge_imports() -> None:
    from importlib import resources

    path = resources.files("marine.data") / "hydro" / "box_barge.nc"
    pytest.importorskip("xarray")
    d = read_capytaine(Path(str(path)), symmetry_tol=SYM_TOL)
    assert d.omega.size == 20 and d.heading.size == 12
    assert d.hydrostatic[2, 2] == pytest.approx(RHO * d.g * LENGTH * BEAM, rel=1e-6)
    w_heave = d.natural_frequency(2)
    assert w_heave is not None and 0.5 < w_heave < 3.0
    assert DRAUGHT > 0
