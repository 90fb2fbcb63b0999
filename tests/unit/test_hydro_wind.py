"""Wind on the 6-DOF Cummins vessel (issue 18): the project's wind-load models on surge, sway, roll
and yaw. Independent check: from rest the first step's velocity change is ``h M^-1 tau_wind``
(``M = M_RB + A(inf)``; memory, damping and restoring act only at higher order in ``h``), with
``tau_wind`` the existing 3-DOF wind model's ``WindLoadModel.loads_on_ship`` at the same heading."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from marine import _core
from marine.errors import ConfigError
from marine.hydro import read_capytaine

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))


@pytest.fixture(scope="module")
def barge() -> tuple[_core.hydro.HydroData, _core.hydro.FluidMemory, _core.wind.WindLoadModel]:
    d = read_capytaine(BARGE, symmetry_tol=0.2)
    fm = _core.hydro.FluidMemory(d, tol=0.05, coupling_threshold=1.0)
    wm = _core.wind.WindLoadModel.blendermann(
        _core.wind.blendermann_params("offshore_supply_vessel"), 24.0, 60.0, 20.0, 1.5, 2.0
    )
    return d, fm, wm


@pytest.mark.parametrize(("psi", "beta"), [(0.0, math.pi / 2), (0.4, 2.0), (-1.1, -2.9)])
def test_wind_load_is_the_3dof_wind_model_on_the_horizontal_dofs(
    barge: tuple[_core.hydro.HydroData, _core.hydro.FluidMemory, _core.wind.WindLoadModel], psi: float, beta: float
) -> None:
    d, fm, wm = barge
    speed, h = 15.0, 1e-4
    v = _core.hydro.CumminsVessel(d, fm, wind=wm, wind_speed=speed, wind_direction=beta)
    eta0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, psi])
    nu1 = v.simulate(eta0, np.zeros(6), h, 1).nu[1]
    m = np.asarray(d.m_rb) + 0.5 * (np.asarray(d.added_mass_inf) + np.asarray(d.added_mass_inf).T)
    tau = m @ nu1 / h
    x, y, k, n = wm.loads_on_ship(_core.RHO_AIR, 0.0, 0.0, psi, speed, beta)
    want = np.array([x, y, 0.0, k, 0.0, n])
    scale = np.abs(want).max()
    assert scale > 1e3
    np.testing.assert_allclose(tau, want, rtol=1e-3, atol=1e-3 * scale)
    # no wind: no motion from rest
    still = _core.hydro.CumminsVessel(d, fm, wind=wm, wind_speed=0.0, wind_direction=beta)
    assert np.all(still.simulate(eta0, np.zeros(6), h, 1).nu[1] == 0.0)


def test_bad_wind_names_the_field(
    barge: tuple[_core.hydro.HydroData, _core.hydro.FluidMemory, _core.wind.WindLoadModel],
) -> None:
    d, fm, wm = barge
    with pytest.raises(ConfigError, match=r"wind\.speed"):
        _core.hydro.CumminsVessel(d, fm, wind=wm, wind_speed=-1.0)
    with pytest.raises(ConfigError, match=r"wind\.rho_a"):
        _core.hydro.CumminsVessel(d, fm, wind=wm, wind_speed=5.0, rho_a=0.0)
    with pytest.raises(ConfigError, match=r"wind[._]direction"):
        _core.hydro.CumminsVessel(d, fm, wind=wm, wind_speed=5.0, wind_direction=math.nan)
