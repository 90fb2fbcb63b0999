"""The osv surge-damping blend options (issue 20): exp(-5 u^2) (default) and 1 - tanh(u/2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import marine
from marine.data import vessel_parameters
from marine.vessels import Vessel3, osv


def surge_x(u: float, sigma: float, xu: float, xuu: float) -> float:
    return sigma * xu * u + (1.0 - sigma) * xuu * abs(u) * u


@pytest.mark.parametrize("u", [-4.0, -0.5, 0.0, 0.2, 0.8, 3.0])
def test_both_blends_follow_their_formula(u: float) -> None:
    # pure surge: C(nu) nu = 0, no cross flow and D(1,1) = 0
    derived = vessel_parameters("osv")["run_time_derived"]  # MSS forceSurgeDamping for the osv
    xu, xuu = derived["Xu_linear_surge_damping"], derived["Xuu_quadratic_surge_damping"]
    for blend, sigma in (("exp", math.exp(-5.0 * u * u)), ("tanh", 1.0 - math.tanh(u / 2.0))):
        v = osv(blend)  # type: ignore[arg-type]
        assert v.surge_blend == blend
        lhs = v.hydro_forces(np.array([u, 0.0, 0.0]))  # C nu + D nu + d_NL = -[X, 0, 0]
        assert -lhs[0] == pytest.approx(surge_x(u, sigma, xu, xuu), rel=1e-12, abs=1e-6)
        assert lhs[1] == 0.0 and lhs[2] == 0.0


def test_default_is_exp_and_unchanged() -> None:
    x = np.array([1.0, 2.0, 0.3, 1.5, -0.4, 0.02])
    tau = np.array([1e5, -2e4, 3e6])
    vc = np.array([0.3, -0.2])
    ref = Vessel3.builtin("osv").state_dot(x, tau, vc)
    assert Vessel3.builtin("osv").surge_blend == "exp"
    np.testing.assert_array_equal(osv().state_dot(x, tau, vc), ref)
    np.testing.assert_array_equal(Vessel3.builtin("osv", "exp").state_dot(x, tau, vc), ref)
    assert not np.array_equal(Vessel3.builtin("osv", "tanh").state_dot(x, tau, vc), ref)
    assert Vessel3.builtin("supply").surge_blend is None


def test_bad_blend_is_a_config_error() -> None:
    with pytest.raises(marine.ConfigError, match=r"vessel\.surge_blend.*cosh"):
        Vessel3.builtin("osv", "cosh")
    with pytest.raises(marine.ConfigError, match=r"vessel\.surge_blend"):
        Vessel3.builtin("supply", "tanh")
