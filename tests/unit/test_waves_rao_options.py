"""RAO options of issue 20: wave-frequency velocities/accelerations from motion RAOs, and the
real/imaginary interpolation convention beside amplitude/phase (default)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import marine
from marine import _core, waves
from marine.waves import G

OMEGA = np.array([0.4, 1.0, 2.2])


def single(omega: float, amp: float, beta: float, phase: float) -> waves.WaveField:
    return _core.waves.WaveField.from_components(
        np.array([omega]), np.array([amp]), np.array([beta]), np.array([phase])
    )


def motion_table(interpolation: waves.RaoInterpolation = "amplitude_phase") -> waves.RaoTable:
    heading = np.radians([0.0, 90.0, 180.0, 270.0])
    amp = np.linspace(0.2, 1.4, 3 * 4 * 2).reshape(3, 4, 2)
    ph = np.linspace(-2.5, 2.9, 3 * 4 * 2).reshape(3, 4, 2)
    return waves.rao_table(OMEGA, heading, amp, ph, interpolation=interpolation)


def test_velocity_of_one_component_is_i_we_times_the_amplitude() -> None:
    # one component seen from a moving point: x(t) = Re(c e^{i(w_e t + p0)}), v = Re(i w_e c ...)
    t = motion_table()
    f = single(0.9, 1.3, 2.0, 0.4)
    psi, vel, dt, n = 0.3, (2.0, -1.0), 0.05, 400
    x = waves.first_order_derivative(t, f, psi, dt, n, order=0, velocity=vel)
    v = waves.first_order_derivative(t, f, psi, dt, n, order=1, velocity=vel)
    a = waves.first_order_derivative(t, f, psi, dt, n, order=2, velocity=vel)
    k = 0.9**2 / G
    w_e = 0.9 - k * (vel[0] * math.cos(2.0) + vel[1] * math.sin(2.0))
    res = t.interpolate(0.9, 2.0 - psi)
    assert res is not None
    amp, ph = res.amplitude, res.phase
    tt = dt * np.arange(n)
    for d in range(2):
        c = 1.3 * amp[d] * np.exp(1j * (ph[d] + 0.4))
        z = np.exp(1j * w_e * tt)
        np.testing.assert_allclose(x[:, d], (c * z).real, rtol=0, atol=1e-13)
        np.testing.assert_allclose(v[:, d], (1j * w_e * c * z).real, rtol=0, atol=1e-13)
        # acceleration = -w_e^2 position for a single component
        np.testing.assert_allclose(a[:, d], -(w_e**2) * x[:, d], rtol=0, atol=1e-13)
    # order 0 equals the recurrence-based first_order_response (re-anchored phasors, < 1e-12)
    np.testing.assert_allclose(
        x, waves.first_order_response(t, f, psi, dt, n, velocity=vel, normalised=False), atol=1e-12
    )


def test_velocity_is_the_time_derivative_of_the_position_series() -> None:
    # many components: central differences of x (error (w dt)^2/6 relative, w <= 2.2 rad/s)
    t = motion_table()
    s = waves.spectrum("jonswap", 2.5, tp=8.0)
    f = waves.wave_field(s, n_components=30, omega_min=0.45, omega_max=2.1, seed=3, spreading_s=4.0, n_directions=3)
    psi, vel, dt, n = 0.2, (3.0, 0.5), 1e-3, 4001
    x = waves.first_order_derivative(t, f, psi, dt, n, order=0, velocity=vel)
    v = waves.first_order_derivative(t, f, psi, dt, n, order=1, velocity=vel)
    a = waves.first_order_derivative(t, f, psi, dt, n, order=2, velocity=vel)
    fd_v = (x[2:] - x[:-2]) / (2 * dt)
    fd_a = (v[2:] - v[:-2]) / (2 * dt)
    # central-difference truncation (w_e dt)^2/6 per component: |w_e| <= 2.1 + 2.1^2/g * 3.05 < 3.5
    # rad/s gives 2e-6 relative; 2e-5 of the peak leaves a factor 10 for the components' sum
    for got, ref in ((fd_v, v[1:-1]), (fd_a, a[1:-1])):
        assert np.abs(got - ref).max() < 2e-5 * np.abs(ref).max()
        assert np.abs(ref).max() > 0.1


def test_derivative_bad_order_is_a_config_error() -> None:
    t = motion_table()
    f = single(0.9, 1.0, 0.0, 0.0)
    with pytest.raises(marine.ConfigError, match="order"):
        _core.waves.first_order_derivative_series(t, f, 0.0, 1.0, 0.1, 10, 3)


def test_interpolations_agree_at_nodes_and_differ_between() -> None:
    ap, ri = motion_table("amplitude_phase"), motion_table("real_imaginary")
    assert (ap.interpolation, ri.interpolation) == ("amplitude_phase", "real_imaginary")
    for w in OMEGA:
        for h in np.radians([0.0, 90.0, 180.0, 270.0]):
            a0, a1 = ap.interpolate(float(w), float(h)), ri.interpolate(float(w), float(h))
            assert a0 is not None and a1 is not None
            np.testing.assert_array_equal(a0.amplitude, a1.amplitude)
            np.testing.assert_array_equal(a0.phase, a1.phase)
    b0, b1 = ap.interpolate(0.7, 0.4), ri.interpolate(0.7, 0.4)
    assert b0 is not None and b1 is not None
    assert np.abs(b0.amplitude - b1.amplitude).max() > 1e-3


def test_real_imaginary_is_exact_for_a_linear_complex_rao() -> None:
    h = lambda w: (0.3 + 1.1 * w) + 1j * (-2.0 + 1.7 * w)  # noqa: E731
    table = waves.rao_table(
        OMEGA, [0.0], np.abs(h(OMEGA))[:, None], np.angle(h(OMEGA))[:, None], interpolation="real_imaginary"
    )
    for w in np.linspace(0.4, 2.2, 37):
        res = table.interpolate(float(w), 0.0)
        assert res is not None
        assert res.amplitude[0] == pytest.approx(abs(h(w)), abs=1e-14)
        assert math.remainder(res.phase[0] - np.angle(h(w)), 2 * math.pi) == pytest.approx(0.0, abs=1e-13)


def test_amplitude_phase_is_exact_for_linear_amplitude_and_phase_across_pi() -> None:
    amp = 0.5 + 2.0 * OMEGA
    ph = np.angle(np.exp(1j * (2.5 + 1.5 * OMEGA)))  # wrapped: crosses +-pi between 0.4 and 1.0
    table = waves.rao_table(OMEGA, [0.0], amp[:, None], ph[:, None])
    for w in np.linspace(0.4, 2.2, 37):
        res = table.interpolate(float(w), 0.0)
        assert res is not None
        assert res.amplitude[0] == pytest.approx(0.5 + 2.0 * w, abs=1e-14)
        assert math.remainder(res.phase[0] - (2.5 + 1.5 * w), 2 * math.pi) == pytest.approx(0.0, abs=1e-14)


def test_bad_interpolation_names_the_field() -> None:
    with pytest.raises(marine.ConfigError, match=r"rao\.interpolation.*cubic"):
        waves.rao_table(OMEGA, [0.0], np.ones((3, 1)), np.zeros((3, 1)), interpolation="cubic")  # type: ignore[arg-type]
