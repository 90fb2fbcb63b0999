"""CUSUM of eq (4.62) (standard Page form) and its Siegmund design, checked against independent
numpy re-implementations, the hand-computed reference sequence of the specification and
seeded Monte-Carlo simulation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import marine
from marine import fdi


def page_cusum_up(r: np.ndarray, mu0: float, sigma: float, nu: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Reference implementation of eq (4.62) written from the formula: values before reset, reset after alarm."""
    c = nu / sigma**2
    g_prev = 0.0
    g = np.zeros(len(r))
    alarm = np.zeros(len(r), dtype=bool)
    for k, rk in enumerate(r):
        g[k] = max(0.0, g_prev + c * (rk - mu0 - nu / 2))
        alarm[k] = g[k] > h
        g_prev = 0.0 if alarm[k] else g[k]
    return g, alarm


def siegmund(drift: float, h_norm: float) -> float:
    """Siegmund's ARL approximation (Basseville & Nikiforov 1993, eq 5.2.44)."""
    b = h_norm + 1.166
    x = drift * b
    if abs(x) < 1e-3:  # Taylor series of the formula (the closed form cancels catastrophically here)
        return b * b * (1 - 2 * x / 3 + x * x / 3 - 2 * x**3 / 15)
    return (np.exp(-2 * drift * b) + 2 * drift * b - 1) / (2 * drift**2)


def test_reference_sequence_of_the_specification() -> None:
    # spec §5: mu0 = 0, sigma = 0.5, nu = 1, h = 3
    r = np.array([0, 0.2, -0.1, 1.5, 1.2, 0.9, 1.1, 1.3])
    run = fdi.Cusum(0.0, 0.5, 1.0, 3.0, "up").run(r)
    g, up, down = run.g_pos, run.alarm_up, run.alarm_down
    np.testing.assert_allclose(g, [0, 0, 0, 4.0, 2.8, 4.4, 2.4, 5.6], atol=1e-12)
    assert np.flatnonzero(up).tolist() == [3, 5, 7]
    assert not down.any()


@settings(deadline=None, max_examples=50)
@given(
    st.integers(0, 2**32 - 1),
    st.floats(-1.0, 1.0),
    st.floats(0.1, 3.0),
    st.floats(0.1, 3.0),
    st.floats(0.5, 10.0),
)
def test_two_sided_matches_numpy_page_form(seed: int, mu0: float, sigma: float, nu: float, h: float) -> None:
    rng = np.random.default_rng(seed)
    r = mu0 + sigma * rng.standard_normal(300) + np.where(np.arange(300) > 150, nu, 0.0)
    run = fdi.Cusum(mu0, sigma, nu, h, "both").run(r)
    gp, gn, up, down = run.g_pos, run.g_neg, run.alarm_up, run.alarm_down
    g_ref, a_ref = page_cusum_up(r, mu0, sigma, nu, h)
    np.testing.assert_allclose(gp, g_ref, rtol=1e-12, atol=1e-12)
    assert (up == a_ref).all()
    # downward side = upward side of the mirrored residual about mu0
    gn_ref, an_ref = page_cusum_up(2 * mu0 - r, mu0, sigma, nu, h)
    np.testing.assert_allclose(gn, gn_ref, rtol=1e-12, atol=1e-12)
    assert (down == an_ref).all()


@given(st.floats(-2.0, 2.0), st.floats(0.0, 20.0))
def test_siegmund_formula(drift: float, h_norm: float) -> None:
    assert fdi.siegmund_arl(drift, h_norm) == pytest.approx(siegmund(drift, h_norm), rel=1e-6)


@pytest.mark.parametrize(("arl0", "sigma", "nu"), [(500.0, 0.5, 1.0), (2000.0, 2.0, 2.0)])
def test_false_alarm_rate_matches_the_design(arl0: float, sigma: float, nu: float) -> None:
    h = fdi.cusum_threshold_for_arl(arl0, sigma, nu)
    # design check with the independent formula
    delta = nu / sigma
    assert siegmund(-delta / 2, h / delta) == pytest.approx(arl0, rel=1e-9)
    n = 400_000
    rng = np.random.default_rng(20261213)
    up = fdi.Cusum(0.0, sigma, nu, h, "up").run(sigma * rng.standard_normal(n)).alarm_up
    count = int(up.sum())
    expected = n / arl0
    # alarms of a renewal process ~ Poisson(n / ARL0): 4 sd, plus 6 % for Siegmund's approximation error
    assert abs(count - expected) < 4 * np.sqrt(expected) + 0.06 * expected, (count, expected)


def test_two_sided_design_halves_the_one_sided_arl() -> None:
    rng = np.random.default_rng(7)
    # 2e5 fault-free samples: mu0, sigma estimated to ~0.2 % of sigma, i.e. ~2 % on the ARL
    c = fdi.design_cusum(0.3 + 0.5 * rng.standard_normal(200_000), nu=1.0, arl0=300.0, direction="both")
    n = 300_000
    run = c.run(0.3 + 0.5 * rng.standard_normal(n))
    up, down = run.alarm_up, run.alarm_down
    count = int(up.sum() + down.sum())
    expected = n / 300.0
    assert abs(count - expected) < 4 * np.sqrt(expected) + 0.08 * expected, (count, expected)


@pytest.mark.parametrize("shift", [1.0, 0.6])
def test_detection_delay_matches_siegmund(shift: float) -> None:
    sigma, nu = 0.5, 1.0
    h = fdi.cusum_threshold_for_arl(1000.0, sigma, nu)
    rng = np.random.default_rng(99)
    c = fdi.Cusum(0.0, sigma, nu, h, "up")
    # with reset-after-alarm, a permanent shift gives i.i.d. run lengths: mean inter-alarm time = delay
    n = 200_000
    up = c.run(shift + sigma * rng.standard_normal(n)).alarm_up
    delay_sim = n / up.sum()
    delta = nu / sigma
    delay_th = siegmund(shift / sigma - delta / 2, h / delta)
    assert delay_sim == pytest.approx(delay_th, rel=0.08)
    assert delay_sim == pytest.approx(fdi.cusum_arl(shift, sigma, nu, h), rel=0.08)


def test_noise_estimate_and_bad_input() -> None:
    x = np.array([1.0, 4.0, 2.0, 7.0])
    mu0, sigma = fdi.estimate_noise(x)
    assert mu0 == pytest.approx(x.mean()) and sigma == pytest.approx(x.std(ddof=1))
    with pytest.raises(marine.ConfigError, match="cusum.sigma"):
        fdi.Cusum(0.0, -1.0, 1.0, 1.0)
    with pytest.raises(marine.ConfigError, match="direction"):
        fdi.Cusum(0.0, 1.0, 1.0, 1.0, "sideways")  # type: ignore[arg-type]
    with pytest.raises(marine.ConfigError, match="arl0"):
        fdi.cusum_threshold_for_arl(1.0, 1.0, 1.0)
    with pytest.raises(marine.ConfigError):
        fdi.Cusum(0.0, 1.0, 1.0, 1.0).run(np.array([0.0, np.nan]))
