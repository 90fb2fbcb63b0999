"""1-DOF roll seakeeping model (Sec 3.1.2, eqs 3.1-3.19) against closed forms and the spec's tables."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks

import marine
from marine import seakeeping as sk
from marine.data import published

G = 9.81
U15 = 15 * 1852 / 3600  # 15 kn in m/s
NAVAL = {"gm_t": 1.1, "boa": 8.6, "volume": 357.0}


def mpm(w: np.ndarray, hs: float, t1: float) -> np.ndarray:
    """ITTC / modified Pierson-Moskowitz spectrum, eq (2.7) with A = 172.75 Hs^2/T1^4."""
    return 172.75 * hs**2 / t1**4 / w**5 * np.exp(-691.0 / t1**4 / w**4)


def test_hull_data_eqs_3_8_to_3_10() -> None:
    zeta, rho = 0.122, 1025.0
    m = sk.LinearRoll.from_hull(**NAVAL, zeta=zeta, rho=rho)
    i = rho * NAVAL["volume"] * (0.35 * NAVAL["boa"]) ** 2
    a, c = 1.3 * i, rho * G * NAVAL["volume"] * NAVAL["gm_t"]
    assert m.a == pytest.approx(a, rel=1e-14)
    assert m.c == pytest.approx(c, rel=1e-14)
    assert m.b == pytest.approx(2 * zeta * np.sqrt(c * a), rel=1e-14)
    assert m.w0 == pytest.approx(0.95718, abs=5e-6)  # spec §2.2
    assert m.zeta == pytest.approx(zeta, rel=1e-14)
    assert m.gain == pytest.approx(2.5325e-7, rel=1e-4)
    # w0 does not depend on rho and Vol
    assert sk.LinearRoll.from_hull(1.1, 8.6, 100.0, zeta, 1014.0).w0 == pytest.approx(m.w0, rel=1e-14)


def test_table_3_1_damping() -> None:
    t = published()["table_3_1"]
    for kn, z in zip(t["speed_kn"], t["zeta"], strict=True):
        assert sk.zeta_from_speed(kn * sk.KNOT) == pytest.approx(z, abs=1e-12)
    assert sk.zeta_from_speed(7.0) == pytest.approx(0.1206, abs=1e-4)  # spec: 7 m/s -> 0.1206
    with pytest.raises(marine.ConfigError, match="roll.speed"):
        sk.zeta_from_speed(26 * sk.KNOT)


# spec §2.2 table: |R_phi| at w = 0.3 ... 2.0 (zeta 0.122, U = 15 kn)
W_TAB = np.array([0.3, 0.5, 0.7, 0.9, 1.0, 1.1135, 1.3, 1.5, 2.0])
R_TAB = {
    (0.9572, 45): [0.757, 0.820, 0.875, 0.897, 0.892, 0.872, 0.819, 0.756, 0.747],
    (0.9572, 90): [1.105, 1.355, 2.007, 3.890, 3.692, 2.207, 1.102, 0.664, 0.294],
    (0.9572, 135): [0.812, 1.224, 2.828, 0.674, 0.418, 0.273, 0.157, 0.097, 0.038],
    (1.1135, 45): [0.743, 0.787, 0.824, 0.839, 0.835, 0.822, 0.787, 0.743, 0.736],
    (1.1135, 90): [1.076, 1.241, 1.603, 2.507, 3.421, 4.098, 2.167, 1.138, 0.441],
    (1.1135, 135): [0.782, 1.032, 2.218, 1.271, 0.698, 0.423, 0.229, 0.138, 0.053],
}
WE_TAB = {
    45: [0.250, 0.361, 0.427, 0.449, 0.444, 0.424, 0.360, 0.249, -0.225],
    135: [0.350, 0.639, 0.973, 1.351, 1.556, 1.803, 2.240, 2.751, 4.225],
}


@pytest.mark.parametrize(("w0", "chi_deg"), list(R_TAB))
def test_rao_table_of_the_spec(w0: float, chi_deg: int) -> None:
    # the spec's "0.9572" rows are computed with w0 = 0.95718 (|R(1.0)| = 3.692 needs it)
    chi = np.radians(chi_deg)
    table = R_TAB[(w0, chi_deg)]
    w0 = 0.95718 if w0 == 0.9572 else w0
    r = sk.roll_rao(W_TAB, chi, U15, w0, 0.122)
    np.testing.assert_allclose(np.abs(r), table, atol=5e-4)  # 3-decimal rounding
    if chi_deg in WE_TAB:
        np.testing.assert_allclose(sk.encounter_frequency(W_TAB, U15, chi), WE_TAB[chi_deg], atol=5e-4)
    # eq (3.16) re-implemented
    we = W_TAB - W_TAB**2 * U15 * np.cos(chi) / G
    ref = np.sin(chi) * w0**2 / (w0**2 - we**2 + 2j * 0.122 * w0 * we)
    np.testing.assert_allclose(r, ref, rtol=1e-13)


@pytest.mark.parametrize("chi_deg", [90.0, 120.0, 135.0, 180.0])
def test_resonance_peak_is_sin_chi_over_two_zeta(chi_deg: float) -> None:
    # (in following seas at 15 kn, max w_e = g / (4 U cos chi) < w0: resonance is not reached)
    w0, zeta, chi = 1.1135, 0.122, np.radians(chi_deg)
    c = U15 * np.cos(chi) / G
    # wave frequency whose encounter frequency is w0: c w^2 - w + w0 = 0, root w -> w0 as c -> 0
    w = 2 * w0 / (1 + np.sqrt(1 - 4 * c * w0))
    assert w - c * w**2 == pytest.approx(w0, rel=1e-12)
    r = sk.roll_rao(np.array([w]), chi, U15, w0, zeta)
    assert abs(r[0]) == pytest.approx(np.sin(chi) / (2 * zeta), rel=1e-12)


@pytest.mark.parametrize(("chi_deg", "rms_deg"), [(45.0, 1.574), (90.0, 2.736), (135.0, 1.179)])
def test_spectral_roll_rms_of_the_spec(chi_deg: float, rms_deg: float) -> None:
    # Hs 1 m, T1 7.5 s, 15 kn, zeta 0.122, w0 0.95718 (spec §2.2). Quadrature: trapezoid on
    # 0.05..5 rad/s with 2000 points, converged to 1e-8 deg; tolerance = spec's 3-decimal rounding.
    w = np.linspace(0.05, 5.0, 2000)
    rms = sk.roll_rms(w, mpm(w, 1.0, 7.5), np.radians(chi_deg), U15, 0.95718, 0.122)
    assert np.degrees(rms) == pytest.approx(rms_deg, abs=5e-4)


def test_roll_spectrum_encounter_density_preserves_variance() -> None:
    # head seas: w_e is monotone in w, so int S_enc dw_e = int S_wave dw
    w = np.linspace(0.05, 3.0, 20000)
    spec = sk.roll_spectrum(w, mpm(w, 1.0, 10.0), np.radians(180.0), U15, 0.95718, 0.122)
    we, s_w, s_e = spec.omega_e, spec.s_phi_wave, spec.s_phi_enc
    assert np.all(np.diff(we) > 0)
    assert np.trapezoid(s_e, we) == pytest.approx(np.trapezoid(s_w, w), rel=1e-6)
    r2 = np.abs(sk.roll_rao(w, np.pi, U15, 0.95718, 0.122)) ** 2
    np.testing.assert_allclose(s_w, r2 * w**4 / G**2 * mpm(w, 1, 10))


def test_time_series_eq_3_19_and_its_variance() -> None:
    w = np.linspace(0.2, 3.0, 400)
    s = mpm(w, 1.0, 7.5)
    amp, eps = sk.components_from_spectrum(w, s, seed=1)
    chi, w0, zeta, h, n = np.radians(135.0), 0.95718, 0.122, 0.5, 60_000
    phi = sk.roll_time_series(w, amp, eps, w0, zeta, h, n, np.array([chi]), np.array([U15]))
    # direct evaluation of eq (3.19) at a few times
    r = sk.roll_rao(w, chi, U15, w0, zeta)
    we = w - w**2 * U15 * np.cos(chi) / G
    for k in (0, 17, 5000, n - 1):
        t = k * h
        ref = np.sum(np.abs(r) * (w**2 / G) * amp * np.cos(we * t + np.angle(r) + eps))
        assert phi[k] == pytest.approx(ref, abs=1e-9 * np.max(np.abs(phi)))  # phase kept mod 2 pi
    # the record's variance -> sum of squared amplitudes / 2 -> the spectral variance
    var_components = np.sum((np.abs(r) * w**2 / G * amp) ** 2) / 2
    assert var_components == pytest.approx(sk.roll_rms(w, s, chi, U15, w0, zeta) ** 2, rel=0.01)
    assert np.var(phi) == pytest.approx(var_components, rel=0.05)


def test_encounter_phase_is_integrated_for_a_turning_ship() -> None:
    # one component, chi ramps linearly: theta(T) = w T - w^2 U/g (sin chi1 - sin chi0)/rate
    w, w0, zeta, h, n = np.array([0.8]), 0.95718, 0.122, 0.01, 20_001
    t = h * np.arange(n)
    chi0, rate = np.radians(30.0), np.radians(0.5)
    chi = chi0 + rate * t
    phi = sk.roll_time_series(w, np.array([1.0]), np.array([0.3]), w0, zeta, h, n, chi, np.array([U15]))
    theta = w[0] * t[-1] - w[0] ** 2 * U15 / G * (np.sin(chi[-1]) - np.sin(chi0)) / rate
    r = sk.roll_rao(w, chi[-1], U15, w0, zeta)[0]
    ref = abs(r) * w[0] ** 2 / G * np.cos(theta + np.angle(r) + 0.3)
    assert phi[-1] == pytest.approx(ref, abs=1e-7)


def decay_fit(phi: np.ndarray, h: float) -> tuple[float, float]:
    """Damped frequency from zero up-crossings and zeta from the log decrement of peaks."""
    s = np.sign(phi)
    idx = np.where((s[:-1] < 0) & (s[1:] >= 0))[0]
    tc = (idx - phi[idx] / (phi[idx + 1] - phi[idx])) * h  # linear interpolation
    wd = 2 * np.pi / np.mean(np.diff(tc))
    pk, _ = find_peaks(phi)
    delta = np.mean(np.log(phi[pk[:-1]] / phi[pk[1:]]))
    return wd, delta / np.sqrt(4 * np.pi**2 + delta**2)


def test_free_decay_gives_w0_and_zeta_of_eqs_3_8_to_3_10() -> None:
    m = sk.LinearRoll.from_hull(**NAVAL, zeta=0.122)
    h = 0.005
    x = sk.roll_ode(m, h, 12_000, phi0=0.1)
    wd, zeta = decay_fit(x[:, 0], h)
    assert wd == pytest.approx(m.w0 * np.sqrt(1 - m.zeta**2), rel=1e-4)
    assert zeta == pytest.approx(m.zeta, rel=2e-3)  # peak sampling at h = 5 ms
    # exact solution at a few times (RK4 error O(h^4))
    wn, z = m.w0, m.zeta
    wdd = wn * np.sqrt(1 - z**2)
    t = h * np.arange(12_000)
    ref = 0.1 * np.exp(-z * wn * t) * (np.cos(wdd * t) + z * wn / wdd * np.sin(wdd * t))
    np.testing.assert_allclose(x[:, 0], ref, atol=1e-10)


def test_forced_steady_state_matches_the_rao() -> None:
    m = sk.LinearRoll.from_hull(**NAVAL, zeta=0.122)
    w, a, chi = np.array([0.9]), np.array([0.5]), np.radians(90.0)
    h, n = 0.01, 30_000
    x = sk.roll_ode(m, h, n, omega=w, amp=a, eps=np.zeros(1), chi=np.array([chi]), u=np.array([0.0]))
    tail = x[-2000:, 0]  # after 280 s: transient exp(-zeta w0 t) ~ 6e-15
    r = sk.roll_rao(w, chi, 0.0, m.w0, m.zeta)[0]
    assert 0.5 * (tail.max() - tail.min()) == pytest.approx(abs(r) * w[0] ** 2 / G * a[0], rel=1e-3)


def test_nonlinear_terms() -> None:
    m = sk.LinearRoll.from_hull(**NAVAL, zeta=0.122)
    undamped = sk.LinearRoll(m.a, 0.0, m.c)
    h, n, phi0, k3 = 0.002, 20_000, 0.4, 3.0 * m.c
    x = sk.roll_ode(undamped, h, n, phi0=phi0, k_phi3=k3)
    phi, p = x[:, 0], x[:, 1]

    def potential(f: np.ndarray | float) -> np.ndarray | float:
        return 0.5 * m.c * f**2 + 0.25 * k3 * f**4

    # energy of the undamped Duffing oscillator is conserved (RK4, h = 2 ms)
    energy = 0.5 * m.a * p**2 + potential(phi)
    np.testing.assert_allclose(energy, energy[0], rtol=1e-9)
    # period from the energy integral T = 4 int_0^A dphi / sqrt(2 (E - V) / a)
    from scipy.integrate import quad

    e0 = float(potential(phi0))
    period, _ = quad(lambda f: 4.0 / np.sqrt(2.0 * (e0 - potential(f)) / m.a), 0.0, phi0, limit=200)
    wd, _ = decay_fit(phi, h)
    assert 2 * np.pi / wd == pytest.approx(period, rel=1e-4)
    # quadratic damping K_p|p| alone: energy decreases monotonically
    xq = sk.roll_ode(undamped, h, 5000, phi0=phi0, k_p_abs=m.b)
    eq = 0.5 * m.a * xq[:, 1] ** 2 + 0.5 * m.c * xq[:, 0] ** 2
    assert np.all(np.diff(eq) <= 1e-9 * eq[0])
    assert eq[-1] < 0.9 * eq[0]


def test_bad_roll_input() -> None:
    with pytest.raises(marine.ConfigError, match="roll.gm_t"):
        sk.LinearRoll.from_hull(-1.0, 8.6, 357.0, 0.1)
    # c > 0 but 1/c overflows: refused by name instead of an infinite gain
    with pytest.raises(marine.ConfigError, match="roll: expected coefficients"):
        sk.LinearRoll(1.0, 0.0, 5e-324)
    with pytest.raises(marine.ConfigError, match="omega"):
        sk.roll_time_series([0.5, -0.1], [1, 1], [0, 0], 1.0, 0.1, 0.1, 10, [1.0], [0.0])
    with pytest.raises(marine.ConfigError, match="chi"):
        sk.roll_time_series([0.5], [1], [0], 1.0, 0.1, 0.1, 10, [1.0, 2.0], [0.0])
