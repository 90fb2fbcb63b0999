"""Ocean current (eqs 2.28-2.29) and the slowly varying Gauss-Markov current."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import marine
from marine import environment as env

floats = st.floats(-4.0, 4.0)


@settings(deadline=None, max_examples=60)
@given(st.floats(0.0, 3.0), floats, floats, floats, floats, floats)
def test_relative_velocity_eqs_2_28_2_29(vc: float, beta: float, psi: float, u: float, v: float, r: float) -> None:
    u_c, v_c = env.current_body(vc, beta, psi)
    assert u_c == pytest.approx(vc * np.cos(beta - psi), abs=1e-12)
    assert v_c == pytest.approx(vc * np.sin(beta - psi), abs=1e-12)
    rel = env.relative_velocity([u, v, r], psi, vc, beta)
    nu_r, speed, beta_r = rel.nu_r, rel.speed, rel.beta_r
    np.testing.assert_allclose(nu_r, [u - u_c, v - v_c, r], atol=1e-12)
    assert speed == pytest.approx(np.hypot(u - u_c, v - v_c), abs=1e-12)
    assert beta_r == pytest.approx(np.arctan2(v - v_c, u - u_c), abs=1e-12)
    # the current speed is frame-invariant
    assert np.hypot(u_c, v_c) == pytest.approx(vc, abs=1e-12)


def test_ship_drifting_with_the_current_has_zero_relative_velocity() -> None:
    # current 1 m/s flowing east; ship heading east at 1 m/s over ground
    speed = env.relative_velocity([1.0, 0.0, 0.0], np.pi / 2, 1.0, np.pi / 2).speed
    assert speed == pytest.approx(0.0, abs=1e-15)


def test_slow_current_statistics_bounds_and_seed() -> None:
    mean, sigma, t_c, h, n = 0.6, 0.1, 50.0, 1.0, 400_000
    x = env.slow_current(mean, sigma, 0.5, 0.05, t_c, h, n, seed=5)
    s, d = x[:, 0], x[:, 1]
    assert np.all((s >= 0.0) & (s <= mean + 4 * sigma))
    assert np.all(np.abs(d - 0.5) <= 4 * 0.05 + 1e-12)
    # first-order Gauss-Markov: stationary std sigma, lag-1 correlation exp(-h/T);
    # ~n h / (2 T) = 4000 effective samples -> std error of the std ~1.1 %
    assert np.std(s) == pytest.approx(sigma, rel=0.05)
    assert np.mean(s) == pytest.approx(mean, abs=0.1 * sigma)
    c = np.corrcoef(s[:-1], s[1:])[0, 1]
    assert c == pytest.approx(np.exp(-h / t_c), abs=0.005)
    np.testing.assert_array_equal(env.slow_current(mean, sigma, 0.5, 0.05, t_c, h, 100, seed=5), x[:100])
    assert not np.array_equal(env.slow_current(mean, sigma, 0.5, 0.05, t_c, h, 100, seed=6), x[:100])


def test_bad_current_input() -> None:
    with pytest.raises(marine.ConfigError, match="current.speed"):
        env.relative_velocity([1.0, 0.0, 0.0], 0.0, -1.0, 0.0)
    with pytest.raises(marine.ConfigError, match="time_constant"):
        env.slow_current(0.5, 0.1, 0.0, 0.1, 0.0, 1.0, 10, seed=1)
