"""Wave synthesis, RAO interpolation, loads and drift against independent numpy re-implementations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import marine
from marine import waves

G = 9.81


def _channels(rec: waves.WaveSeries) -> list[np.ndarray]:
    """Elevation and both slopes of a series recorded with ``with_slope=True``."""
    assert rec.slope_x is not None and rec.slope_y is not None
    return [rec.t, rec.elevation, rec.slope_x, rec.slope_y]


def mpm_ref(w: np.ndarray, hs: float, t1: float) -> np.ndarray:
    return 172.75 * hs**2 / t1**4 / w**5 * np.exp(-691.0 / t1**4 / w**4)


def test_uniform_reference_components() -> None:
    # spec §1.5: Hs 2.5, T1 8, 50 uniform components on [0.2, 2]: sum zeta^2/2 = 0.386675
    s = waves.spectrum("mpm", hs=2.5, t1=8.0)
    f = waves.wave_field(s, n_components=50, omega_min=0.2, omega_max=2.0, discretisation="uniform", seed=1)
    w = np.linspace(0.2, 2.0, 50)
    np.testing.assert_allclose(f.omega, w, rtol=1e-14)
    np.testing.assert_allclose(f.amplitude, np.sqrt(2 * mpm_ref(w, 2.5, 8.0) * np.gradient(w)), rtol=1e-12)
    assert f.variance() == pytest.approx(0.386675, abs=5e-7)
    assert float(np.max(f.amplitude)) == pytest.approx(0.2604, abs=5e-5)
    np.testing.assert_allclose(f.wave_number, w**2 / G, rtol=1e-14)
    assert f.phase.min() >= -np.pi and f.phase.max() < np.pi
    # repetition period 2 pi/dw: a record longer than that is an error
    rep = f.repetition_period()
    assert rep == pytest.approx(2 * np.pi / (1.8 / 49), rel=1e-12)
    f.check_duration(0.99 * rep)
    with pytest.raises(marine.ConfigError, match="run.duration"):
        f.check_duration(1.01 * rep)
    # envelope periodicity: |analytic signal| repeats; check the elevation variance over one period
    assert waves.wave_field(s, n_components=50, omega_min=0.2, omega_max=2.0, seed=1).repetition_period() is None


def test_long_record_variance_matches_m0() -> None:
    s = waves.spectrum("mpm", hs=2.5, t1=8.0)
    f = waves.wave_field(s, n_components=400, omega_min=0.2, omega_max=3.0, seed=42)
    inband = s.moment_band(0, 0.2, 3.0)
    assert f.variance() == pytest.approx(inband, rel=0.02)
    e = f.time_series(0.5, 400_000).elevation
    assert float(np.var(e)) == pytest.approx(s.moment(0), rel=0.03)


def test_equal_energy_bands() -> None:
    s = waves.spectrum("jonswap", hs=3.0, tp=9.0)
    f = waves.wave_field(s, n_components=60, omega_min=0.2, omega_max=2.5, discretisation="equal_energy", seed=3)
    np.testing.assert_allclose(0.5 * f.amplitude**2, s.moment_band(0, 0.2, 2.5) / 60, rtol=2e-3)
    assert f.variance() == pytest.approx(s.moment_band(0, 0.2, 2.5), rel=1e-9)


def test_seed_reproducibility() -> None:
    s = waves.spectrum("jonswap", hs=3.0, tp=9.0)
    a = waves.wave_field(s, seed=5).time_series(0.2, 2000, with_slope=True)
    b = waves.wave_field(s, seed=5).time_series(0.2, 2000, with_slope=True)
    c = waves.wave_field(s, seed=6).time_series(0.2, 2000, with_slope=True)
    for x, y in zip(_channels(a), _channels(b), strict=True):
        assert np.array_equal(x, y)
    assert not np.allclose(a.elevation, c.elevation)


def test_recurrence_matches_direct_and_numpy() -> None:
    s = waves.spectrum("mpm", hs=2.0, t1=7.0)
    f = waves.wave_field(s, n_components=200, seed=9, spreading_s=3.0, n_directions=5, beta=0.4)
    kw = {"x0": 50.0, "y0": -20.0, "vx": 4.0, "vy": 2.0, "t0": 10.0, "with_slope": True}
    rec = f.time_series(0.1, 20_000, recurrence=True, **kw)
    direct = f.time_series(0.1, 20_000, recurrence=False, **kw)
    for r, d in zip(_channels(rec), _channels(direct), strict=True):
        assert np.max(np.abs(r - d)) < 1e-12
    # independent numpy evaluation of eq (2.15) and the slope (2.5) on the moving track
    t = 10.0 + 0.1 * np.arange(0, 20_000, 997)
    x = 50.0 + 4.0 * (t - 10.0)
    y = -20.0 + 2.0 * (t - 10.0)
    ph = (
        f.omega[None, :] * t[:, None]
        - f.wave_number[None, :] * (x[:, None] * np.cos(f.direction) + y[:, None] * np.sin(f.direction))
        + f.phase[None, :]
    )
    zeta = (f.amplitude * np.cos(ph)).sum(axis=1)
    sx = (f.amplitude * f.wave_number * np.cos(f.direction) * np.sin(ph)).sum(axis=1)
    assert rec.slope_x is not None
    np.testing.assert_allclose(rec.elevation[::997], zeta, atol=1e-9)
    np.testing.assert_allclose(rec.slope_x[::997], sx, atol=1e-9)
    at = f.sample(x, y, t)
    e2, sx2 = at.elevation, at.slope_x
    np.testing.assert_allclose(e2, zeta, atol=1e-10)
    np.testing.assert_allclose(sx2, sx, atol=1e-10)


def test_spreading_weights() -> None:
    s = waves.spectrum("mpm", hs=2.0, t1=7.0)
    long = waves.wave_field(s, n_components=20, discretisation="uniform")
    short = waves.wave_field(s, n_components=20, discretisation="uniform", spreading_s=2.0, n_directions=7)
    assert len(short) == 140
    rel = -np.pi + (np.arange(7) + 0.5) * 2 * np.pi / 7
    wts = np.cos(rel / 2) ** 4
    wts /= wts.sum()
    np.testing.assert_allclose(short.amplitude.reshape(20, 7), long.amplitude[:, None] * np.sqrt(wts), rtol=1e-12)
    assert short.variance() == pytest.approx(long.variance(), rel=1e-13)


@settings(max_examples=25)
@given(st.integers(0, 2**64 - 1))
def test_phases_uniform_in_range(seed: int) -> None:
    s = waves.spectrum("mpm", hs=1.0, t1=6.0)
    f = waves.wave_field(s, n_components=50, seed=seed)
    assert np.all((f.phase >= -np.pi) & (f.phase < np.pi))
    d = (3.0 - 0.1) / 50
    band = np.floor((f.omega - 0.1) / d)
    np.testing.assert_array_equal(band, np.arange(50))


def test_synthesis_config_errors() -> None:
    s = waves.spectrum("mpm", hs=1.0, t1=6.0)
    with pytest.raises(marine.ConfigError, match="omega_max"):
        waves.wave_field(s, omega_min=2.0, omega_max=1.0)
    with pytest.raises(marine.ConfigError, match="discretisation"):
        waves.wave_field(s, discretisation="log")  # type: ignore[arg-type]
    with pytest.raises(marine.ConfigError, match="n_components"):
        waves.wave_field(s, n_components=0)
    with pytest.raises(marine.ConfigError, match="dt"):
        waves.wave_field(s).time_series(0.0, 10)


# --------------------------------------------------------------------------- RAO


def interp_ref(omega: np.ndarray, heading: np.ndarray, amp: np.ndarray, ph: np.ndarray, w: float, chi: float):  # type: ignore[no-untyped-def]
    """numpy reference: linear in omega, periodic linear in heading, phases along the shortest arc."""
    h = chi % (2 * np.pi)
    hh = np.append(heading, heading[0] + 2 * np.pi)
    j = int(np.searchsorted(hh, h, side="right") - 1)
    j = min(j, len(heading) - 1)
    th = (h - hh[j]) / (hh[j + 1] - hh[j])
    j1 = (j + 1) % len(heading)
    i = min(int(np.searchsorted(omega, w, side="right") - 1), len(omega) - 2)
    tw = (w - omega[i]) / (omega[i + 1] - omega[i])

    def wrap(a):  # type: ignore[no-untyped-def]
        return (a + np.pi) % (2 * np.pi) - np.pi

    def at(ii):  # type: ignore[no-untyped-def]
        a = amp[ii, j] + th * (amp[ii, j1] - amp[ii, j])
        p = ph[ii, j] + th * wrap(ph[ii, j1] - ph[ii, j])
        return a, p

    (a0, p0), (a1, p1) = at(i), at(i + 1)
    return a0 + tw * (a1 - a0), wrap(p0 + tw * wrap(p1 - p0))


def make_rao(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    omega = np.linspace(0.1, 3.0, 12)
    heading = np.radians(np.arange(0.0, 360.0, 30.0))
    amp = rng.uniform(0.0, 2.0, (12, 12, 3))
    ph = rng.uniform(-np.pi, np.pi, (12, 12, 3))
    return omega, heading, amp, ph


def test_rao_interpolation_wraps_around() -> None:
    rng = np.random.default_rng(0)
    omega, heading, amp, ph = make_rao(rng)
    t = waves.rao_table(omega, heading, amp, ph)
    assert t.n_dof == 3
    for w, chi_deg in [(0.55, 345.0), (1.2, -10.0), (2.9, 359.9), (0.1, 0.0), (1.7, 715.0), (3.0, 180.0)]:
        res = t.interpolate(w, math.radians(chi_deg))
        assert res is not None
        a, p = res.amplitude, res.phase
        for d in range(3):
            ra, rp = interp_ref(omega, heading, amp[:, :, d], ph[:, :, d], w, math.radians(chi_deg))
            assert a[d] == pytest.approx(ra, abs=1e-12)
            assert math.remainder(p[d] - rp, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert t.interpolate(3.5, 0.0) is None


def test_from_components_refuses_an_overflowing_wave_number() -> None:
    # omega = 1e300 rad/s is positive and finite but k = omega^2/g overflows (found by the API fuzz)
    ones = np.ones(2)
    with pytest.raises(marine.ConfigError, match=r"omega\[0\]: expected a frequency whose wave number"):
        waves.WaveField.from_components(np.array([1e300, 1.0]), 0.1 * ones, 0 * ones, 0 * ones)


def test_first_order_loads_vs_numpy() -> None:
    rng = np.random.default_rng(1)
    omega, heading, amp, ph = make_rao(rng)
    t = waves.rao_table(omega, heading, amp, ph)
    s = waves.spectrum("mpm", hs=2.0, w0=0.8)
    f = waves.wave_field(s, n_components=40, omega_min=0.2, omega_max=2.5, seed=4, spreading_s=2.0, n_directions=3)
    psi, u = 0.3, 3.0
    vel = (u * math.cos(psi), u * math.sin(psi))
    tau = waves.first_order_response(t, f, psi, 0.25, 800, velocity=vel, start=(5.0, 7.0))
    assert tau.shape == (800, 3)
    # reference: sum rho g |F| A cos(w_e t + phase0 + arg F), encounter frequency of eq (2.19)
    chi = f.direction - psi
    tt = 0.25 * np.arange(800)
    w_e = f.omega - f.omega**2 * u * np.cos(chi) / G
    np.testing.assert_allclose(
        w_e, f.omega - f.wave_number * (vel[0] * np.cos(f.direction) + vel[1] * np.sin(f.direction)), rtol=1e-12
    )
    ph0 = -f.wave_number * (5.0 * np.cos(f.direction) + 7.0 * np.sin(f.direction)) + f.phase
    ref = np.zeros((800, 3))
    for k in range(len(f)):
        a, p = interp_ref(omega, heading, amp[:, :, 0], ph[:, :, 0], f.omega[k], chi[k])
        ref[:, 0] += 1025 * G * a * f.amplitude[k] * np.cos(w_e[k] * tt + ph0[k] + p)
    np.testing.assert_allclose(tau[:, 0], ref[:, 0], rtol=1e-9, atol=1e-6)


def test_drift_mean_and_newman() -> None:
    omega = np.array([0.2, 1.0, 2.6])
    heading = np.radians([0.0, 180.0])
    coef = np.zeros((3, 2, 2))
    coef[:, :, 0] = [[0.1, 0.3], [0.5, 0.9], [0.2, 0.4]]
    coef[:, :, 1] = -0.2
    d = waves.drift_table(omega, heading, coef)
    s = waves.spectrum("mpm", hs=3.0, t1=8.0)
    f = waves.wave_field(s, n_components=30, omega_min=0.3, omega_max=2.5, seed=2, beta=math.pi)
    psi = 0.0  # chi = pi: head seas column
    mean = waves.mean_drift(d, f, psi)
    dk = np.interp(f.omega, omega, coef[:, 1, 0])
    assert mean[0] == pytest.approx(1025 * G * np.sum(dk * f.amplitude**2), rel=1e-12)
    assert mean[1] == pytest.approx(1025 * G * np.sum(-0.2 * f.amplitude**2), rel=1e-12)
    sv = waves.slowly_varying_drift(d, f, psi, 0.5, 50_000)
    # Newman: time mean -> mean drift (the difference-frequency terms average out)
    np.testing.assert_allclose(sv.mean(axis=0), mean, rtol=0.05)
    # double-sum form at a few times
    tt = np.array([0.0, 123.5])
    phs = f.omega[None, :] * tt[:, None] + f.phase[None, :]
    c = f.amplitude * np.sqrt(dk)
    ds = np.array([np.sum(np.outer(c, c) * np.cos(p[:, None] - p[None, :])) for p in phs]) * 1025 * G
    np.testing.assert_allclose(sv[[0, 247], 0], ds, rtol=1e-10)


def test_rao_shape_errors() -> None:
    omega = np.linspace(0.2, 2.0, 5)
    heading = np.radians([0.0, 90.0, 180.0])
    with pytest.raises(marine.ConfigError, match=r"rao\.amplitude"):
        waves.rao_table(omega, heading, np.ones((5, 2, 1)), np.zeros((5, 2, 1)))
    with pytest.raises(marine.ConfigError, match=r"rao\.phase"):
        waves.rao_table(omega, heading, np.ones((5, 3, 2)), np.zeros((5, 3, 1)))
    with pytest.raises(marine.ConfigError, match=r"rao\.heading"):
        waves.rao_table(omega, np.radians([0.0, 90.0, 400.0]), np.ones((5, 3)), np.zeros((5, 3)))
    with pytest.raises(marine.ConfigError, match=r"rao\.omega"):
        waves.rao_table(omega[::-1], heading, np.ones((5, 3)), np.zeros((5, 3)))
    with pytest.raises(marine.ConfigError, match=r"rao\.amplitude"):
        waves.rao_table(omega, heading, -np.ones((5, 3)), np.zeros((5, 3)))
    t = waves.rao_table(omega, heading, np.ones((5, 3)), np.zeros((5, 3)))
    f = waves.wave_field(waves.spectrum("mpm", hs=1.0, t1=6.0), omega_min=0.1, omega_max=3.0)
    with pytest.raises(marine.ConfigError, match="RAO table"):
        waves.first_order_response(t, f, 0.0, 0.1, 10)
    out = waves.first_order_response(t, f, 0.0, 0.1, 10, outside="zero")
    assert out.shape == (10, 1) and np.all(np.isfinite(out))


def test_field_autocorrelation_is_the_time_average_of_a_long_record() -> None:
    # one realisation: the time average of eta(t) eta(t + lag) over T tends to
    # sum a_i^2/2 cos(w_i lag) for distinct frequencies; the cross terms fall as 1/(T dw_ij):
    # with 300 random-in-band frequencies on [0.2, 2.5] rad/s (dw ~ 7.7e-3) and T = 40,000 s
    # they sum to 1.3e-3 - 2.6e-3 of m0 at the worst lag over seeds 0-7 (6e-3 allowed)
    spec = waves.spectrum("mpm", 2.0, tp=9.0)
    field = waves.wave_field(spec, n_components=300, omega_min=0.2, omega_max=2.5, seed=7)
    dt, n = 0.5, 80_000
    eta = field.time_series(dt, n).elevation
    lags = np.arange(0, 121, 4)
    sample = np.array([np.mean(eta[: n - k] * eta[k:]) for k in lags])
    r = field.autocorrelation(lags * dt)
    m0 = field.variance()
    assert r[0] == m0
    np.testing.assert_allclose(sample, r, rtol=0, atol=6e-3 * m0)
    # and the field's R follows the spectrum's within the discretisation of 300 random-in-band
    # frequencies (0.008 - 0.022 of m0 over seeds 0-7)
    np.testing.assert_allclose(r, spec.autocorrelation(lags * dt), rtol=0, atol=0.03 * spec.moment(0))


def test_field_autocorrelation_names_a_bad_lag() -> None:
    field = waves.wave_field(waves.spectrum("mpm", 2.0, tp=9.0), n_components=20, seed=1)
    with pytest.raises(marine.ConfigError, match=r"lag\[2\]"):
        field.autocorrelation(np.array([0.0, 1.0, math.nan]))
    with pytest.raises(marine.ConfigError, match="lag"):
        field.autocorrelation(np.zeros((2, 2)))
