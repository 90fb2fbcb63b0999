"""Course keeping and navigation (issue 20): quaternions, wave filters, heading EKF, frequency
observer, heading autopilots and zig-zag tests, checked against analytic results."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from marine import ConfigError, _core
from marine.autopilot import PidHeading, pid_heading_gains, zigzag
from marine.filters import FirstOrderFilter, HeadingEkf, NotchFilter, WaveFilter, WaveFreqObserver
from marine.quaternion import euler2q, hmtrx, q2euler, quat_integrate, quatprod, rot2q, rquat, tquat, vex

angles = st.tuples(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))


@settings(max_examples=60, deadline=None)
@given(angles)
def test_quaternion_round_trips_and_matches_rzyx(a: tuple[float, float, float]) -> None:
    q = euler2q(*a)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
    r = rquat(q)
    np.testing.assert_allclose(r, _core.math.rzyx(*a), atol=1e-14)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(q2euler(q), a, atol=1e-9)
    np.testing.assert_allclose(rot2q(r), q, atol=1e-13)
    # T(q)^T T(q) = I/4 (Fossen 2021 eq. 2.80)
    t = tquat(q)
    np.testing.assert_allclose(t.T @ t, np.eye(3) / 4, atol=1e-15)


def test_quaternion_integration_is_the_axis_angle_rotation() -> None:
    q0 = euler2q(0.2, -0.1, 0.5)
    w = np.array([0.1, 0.2, -0.3])
    out = quat_integrate(q0, np.tile(w, (500, 1)), 0.02)
    a = 0.5 * np.linalg.norm(w) * 10.0
    expect = quatprod(q0, np.concatenate([[math.cos(a)], math.sin(a) * w / np.linalg.norm(w)]))
    np.testing.assert_allclose(out[-1], expect, atol=1e-13)
    assert out.shape == (501, 4)
    with pytest.raises(ConfigError, match="q0"):
        quat_integrate(np.array([2.0, 0, 0, 0]), np.zeros((2, 3)), 0.1)


def test_hmtrx_and_vex() -> None:
    r = np.array([1.0, -2.0, 0.5])
    s = _core.math.smtrx(r)
    np.testing.assert_array_equal(vex(s), r)
    h = hmtrx(r)
    v, w = np.array([0.3, 0.1, -0.2]), np.array([0.01, 0.02, -0.05])
    np.testing.assert_allclose(h @ np.concatenate([v, w]), np.concatenate([v + np.cross(w, r), w]), atol=1e-15)


def test_filter_responses_match_the_transfer_functions() -> None:
    w = np.array([0.05, 0.3, 0.8, 2.0])
    t = 3.0
    lp = FirstOrderFilter(t, 0.1)
    hp = FirstOrderFilter(t, 0.1, kind="high")
    np.testing.assert_allclose(lp.response(w), 1 / (1 + 1j * w * t), rtol=1e-14)
    np.testing.assert_allclose(hp.response(w), 1j * w * t / (1 + 1j * w * t), rtol=1e-14)
    n = NotchFilter(0.8, 0.05, 0.1)
    s = 1j * w
    np.testing.assert_allclose(n.response(w), (s**2 + 2 * 0.05 * 0.8 * s + 0.64) / (s + 0.8) ** 2, rtol=1e-13)
    assert abs(n.response(np.array([0.8]))[0]) == pytest.approx(0.05, rel=1e-13)
    wf = WaveFilter([0.8], 0.05, 0.1, t_lp=t)
    np.testing.assert_allclose(wf.response(w), n.response(w) * lp.response(w), rtol=1e-13)


def test_exact_discretisation_equals_scipy_expm() -> None:
    wn, h = 0.9, 0.25
    n = NotchFilter(wn, 0.1, h)
    ad, bd = n.discrete()
    a = np.array([[0.0, 1.0], [-(wn**2), -2 * wn]])
    big = scipy.linalg.expm(np.block([[a, np.array([[0.0], [1.0]])], [np.zeros((1, 3))]]) * h)
    np.testing.assert_allclose(ad, big[:2, :2], atol=1e-14)
    np.testing.assert_allclose(bd, big[:2, 2], atol=1e-14)
    # discrete response = steady state of the stepped filter (least squares on a sinusoid)
    w = 0.5
    k = np.arange(int(400 / (w * h)))
    u = np.cos(w * h * k)
    y = WaveFilter([wn], 0.1, h, t_lp=2.0).run(u)[len(k) // 2 :]
    basis = np.column_stack([np.cos(w * h * k), np.sin(w * h * k)])[len(k) // 2 :]
    coef = np.linalg.lstsq(basis, y, rcond=None)[0]
    hd = WaveFilter([wn], 0.1, h, t_lp=2.0).response_discrete(np.array([w]), h)[0]
    assert coef[0] == pytest.approx(hd.real, abs=1e-9)
    assert -coef[1] == pytest.approx(hd.imag, abs=1e-9)


def test_heading_ekf_transition_is_expm_and_run_equals_steps() -> None:
    k, t, w0, h = -0.08, 25.0, 0.7, 0.1
    ekf = HeadingEkf(k, t, w0, h)
    a = np.zeros((5, 5))
    a[0, 1] = 1.0
    a[1, 0], a[1, 1] = -(w0**2), -2 * 0.1 * w0
    a[2, 3] = 1.0
    a[3, 3], a[3, 4] = -1 / t, -k / t
    np.testing.assert_allclose(ekf.transition(), scipy.linalg.expm(a * h), atol=1e-13)
    rng = np.random.default_rng(1)
    delta = 0.01 * rng.standard_normal(40)
    y = 0.01 * rng.standard_normal(10)
    batch = HeadingEkf(k, t, w0, h).run(delta, y, every=4)
    one = HeadingEkf(k, t, w0, h)
    rows = [one.step(delta[i], y[i // 4] if i % 4 == 0 else None) for i in range(40)]
    np.testing.assert_array_equal(batch, np.array(rows))
    with pytest.raises(ConfigError, match="heading_ekf.y"):
        HeadingEkf(k, t, w0, h).run(delta, y[:5], every=4)


def test_frequency_observer_finds_the_sinusoid() -> None:
    h = 0.05
    tt = np.arange(int(600 / h)) * h
    obs = WaveFreqObserver(h, w0=1.5)
    est = obs.run(0.3 + 0.01 * np.sin(0.65 * tt))
    assert est[-1] == pytest.approx(0.65, rel=2e-3)


def test_pid_gains_place_the_nomoto_closed_loop_poles() -> None:
    k, t, wn, z = -0.08, 25.0, 0.1, 0.8
    g = pid_heading_gains(k, t, wn, zeta=z, integral_ratio=0.1)
    kp, kd, ki = g.kp, g.kd, g.ki
    roots = np.sort_complex(np.roots([t, 1 + k * kd, k * kp, k * ki]))
    want = np.sort_complex(np.roots(np.polymul([1, 2 * z * wn, wn**2], [1, wn / 10])))
    np.testing.assert_allclose(roots, want, rtol=1e-9)
    pg = PidHeading(k, t, wn, 0.1, zeta=z).gains
    assert (pg.kp, pg.kd, pg.ki) == pytest.approx((kp, kd, ki), rel=1e-15)


def test_nomoto_zigzag_first_overshoot_is_analytic() -> None:
    k, t = 0.12, 18.0
    d, s = math.radians(10), math.radians(10)
    z = zigzag(
        5.0, 10.0, 10.0, h=1e-3, duration=300.0, nomoto=(k, t), max_rate_deg=1e8, time_constant=0.0, decimate=100
    )
    t1 = z["reversal_times"][0]
    r1 = k * d * (1 - math.exp(-t1 / t))
    ts = t * math.log((r1 + k * d) / (k * d))
    assert z["overshoots"][0] == pytest.approx(t * r1 - k * d * ts, abs=5e-5)
    # the heading at the reversal is the switch angle (reached within one step)
    psi1 = k * d * (t1 - t * (1 - math.exp(-t1 / t)))
    assert psi1 == pytest.approx(s, abs=k * d * 2e-3)


def test_naval_zigzag_reports_overshoots_and_period() -> None:
    z = zigzag(7.0, 10.0, 10.0, h=0.05, duration=400.0, decimate=10)
    assert len(z["overshoots"]) >= 2 and all(o > 0 for o in z["overshoots"])
    assert z["period"] is not None and z["period"] > z["initial_turning_time"] > 0
    # first turn to starboard: the heading grows first
    d = np.asarray(z["data"])
    assert d[np.searchsorted(d[:, 0], z["initial_turning_time"]), 1] > 0


def test_bad_inputs_raise_config_errors_naming_the_field() -> None:
    with pytest.raises(ConfigError, match="notch.zeta"):
        NotchFilter(0.8, 1.5, 0.1)
    with pytest.raises(ConfigError, match="kind"):
        FirstOrderFilter(1.0, 0.1, kind="band")
    with pytest.raises(ConfigError, match="wave_freq_observer.w0"):
        WaveFreqObserver(0.1, w0=10.0)
    with pytest.raises(ConfigError, match="nomoto.k"):
        PidHeading(0.0, 10.0, 0.1, 0.1)
    with pytest.raises(ConfigError, match="spec"):
        _core.course.autopilot_run({"bogus": 1.0}, 0)  # a dict is not the typed spec


def test_fully_developed_sea_matches_the_pm_spectrum_moment() -> None:
    from marine.seastate import hs_fully_developed, peak_frequency_fully_developed, wind_speed_fully_developed

    g, u = 9.81, 15.0
    w = np.linspace(0.05, 20.0, 400_001)
    s = 8.1e-3 * g**2 * w**-5 * np.exp(-0.74 * (g / (u * w)) ** 4)
    hs = 4 * math.sqrt(float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(w))))
    assert hs_fully_developed(u) == pytest.approx(hs, rel=1e-6)
    assert wind_speed_fully_developed(hs) == pytest.approx(u, rel=1e-6)
    assert peak_frequency_fully_developed(u) == pytest.approx(w[np.argmax(s)], abs=1e-4)


def test_jonswap_fetch_is_the_hasselmann_spectrum() -> None:
    from marine.seastate import jonswap_fetch

    g, u, f = 9.81, 12.0, 50e3
    w = np.array([0.6, 0.9, 1.2, 2.0])
    out = jonswap_fetch(u, f, omega=w)
    alpha = 0.076 * (u**2 / (f * g)) ** 0.22
    wp = 22 * (g**2 / (u * f)) ** (1 / 3)
    sig = np.where(w <= wp, 0.07, 0.09)
    r = np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
    expect = alpha * g**2 * w**-5 * np.exp(-1.25 * (wp / w) ** 4) * 3.3**r
    np.testing.assert_allclose(out.s_omega, expect, rtol=1e-12)
    assert out.alpha == pytest.approx(alpha, rel=1e-15) and out.wp == pytest.approx(wp, rel=1e-15)


def test_a_discrete_response_without_a_finite_angle_is_refused_by_name() -> None:
    # z = exp(j w h) has no angle when w h overflows (the API fuzz's w = 1e300 rad/s at h = 1e300 s);
    # each filter refuses it, naming the entry, instead of returning NaN
    w = np.array([1e300, 1.0])
    for f in (WaveFilter([0.8], 0.05, 0.1, t_lp=2.0), NotchFilter(0.8, 0.05, 0.1), FirstOrderFilter(2.0, 0.1)):
        with pytest.raises(ConfigError, match=r"w\[0\] \* h"):
            f.response_discrete(w, 1e300)
        assert np.all(np.isfinite(f.response_discrete(w[1:], 1e300)))


def test_a_continuous_response_beyond_the_frequency_cap_is_refused_by_name() -> None:
    # H(j w) of a second-order section is inf / inf = NaN once w^4 overflows; |w| is capped at
    # 1e6 rad/s (far above any filter here) and the cap's edge still gives a finite response
    for f in (WaveFilter([0.8], 0.05, 0.1, t_lp=2.0), NotchFilter(0.8, 0.05, 0.1), FirstOrderFilter(2.0, 0.1)):
        with pytest.raises(ConfigError, match=r"w\[1\]"):
            f.response(np.array([1.0, 1e300]))
        assert np.all(np.isfinite(f.response(np.array([-1e6, 1e6]))))
