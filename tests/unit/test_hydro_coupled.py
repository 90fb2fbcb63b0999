"""The coupled fluid memory of the bundled Capytaine barge: stable and passive, checked against the
data and on a dense grid far beyond the band.

Independent facts: the data (``K = B + jw (A - A(inf))``, mean of ``ij`` and ``ji``), positive
semidefiniteness of the symmetric part of ``Re K^(jw)`` on 20000 points from ``w_min / 1000`` to
``1000 w_max`` (the fit's own constraints and check use 400 and 4000 points on ``w_min/10 .. 10 w_max``),
and the sign of every pole.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from marine import _core
from marine.errors import NumericalError
from marine.hydro import read_capytaine

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
#: The fit tolerance the barge's sway-roll block needs (docs/decisions/hydro.md: Capytaine's sway-roll
#: damping is asymmetric by 17 % and at the edge of passivity, |B_13| / sqrt(B_11 B_33) = 1.0013).
TOL = 0.07


@pytest.fixture(scope="module")
def fit() -> tuple[_core.hydro.HydroData, _core.hydro.FluidMemory]:
    d = read_capytaine(BARGE, symmetry_tol=0.2)
    return d, _core.hydro.FluidMemory(d, tol=TOL, coupling_threshold=1e-3)


def _data_kernel(d: _core.hydro.HydroData, i: int, j: int) -> np.ndarray:
    w = np.asarray(d.omega)
    a, b, ainf = np.asarray(d.added_mass), np.asarray(d.damping), np.asarray(d.added_mass_inf)
    bij = 0.5 * (b[:, i, j] + b[:, j, i])
    aij = 0.5 * (a[:, i, j] + a[:, j, i]) - ainf[i, j]
    return bij + 1j * w * aij


def test_couplings_are_fitted_within_tolerance_of_the_data(
    fit: tuple[_core.hydro.HydroData, _core.hydro.FluidMemory],
) -> None:
    d, fm = fit
    pairs = {(p.i, p.j): p.rel_error for p in fm.pairs}
    assert (0, 4) in pairs and (1, 3) in pairs
    w = np.asarray(d.omega)
    re, im = (np.asarray(x) for x in fm.kernel(w))
    for i, j in pairs:
        k = _data_kernel(d, i, j)
        err = np.abs(re[:, i, j] + 1j * im[:, i, j] - k).max() / np.abs(k).max()
        assert err <= TOL, (i, j, err)
        assert err == pytest.approx(pairs[(i, j)], rel=1e-9)


def test_the_issues_5_percent_fails_only_on_the_sway_roll_block() -> None:
    """At tol 0.05 the surge-pitch block fits; the sway-roll block stops at the data's bound (its
    damping couplings are 17 % asymmetric and at the edge of passivity): the error says so."""
    d = read_capytaine(BARGE, symmetry_tol=0.2)
    with pytest.raises(NumericalError, match=r"fluid_memory\.fit\[sway\]\[roll\]: best passive joint fit") as e:
        _core.hydro.FluidMemory(d, tol=0.05, coupling_threshold=1e-3)
    err = float(str(e.value).split("has error ")[1].split(" ")[0])
    assert 0.05 < err < 0.06


def test_coupled_kernel_is_stable_and_passive_far_beyond_the_band(
    fit: tuple[_core.hydro.HydroData, _core.hydro.FluidMemory],
) -> None:
    d, fm = fit
    assert fm.max_pole_real_part < 0.0
    w = np.asarray(d.omega)
    wg = np.geomspace(w[0] / 1000.0, w[-1] * 1000.0, 20000)
    re = np.asarray(fm.kernel(wg)[0])
    kmax = np.array([np.abs(_data_kernel(d, i, i)).max() for i in range(6)])
    s = np.diag(1.0 / np.sqrt(kmax))
    sym = 0.5 * (re + np.transpose(re, (0, 2, 1)))
    ev = np.linalg.eigvalsh(s @ sym @ s).min(axis=1)
    assert ev.min() >= -1e-9, (ev.min(), wg[np.argmin(ev)])
    # the couplings are in the kernel, at the size of the data's
    k13 = _data_kernel(d, 1, 3)
    assert np.abs(re[:, 1, 3]).max() == pytest.approx(np.abs(k13.real).max(), rel=TOL)
