"""Analysis of the fin/rudder affine model and the RAO roll target (thesis Sec 3.2.4-3.2.8)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import marine
from marine import rolldamp as rd

G = 9.81


def test_relative_degree_and_decoupling_matrix_eq_3_60() -> None:
    a = rd.analyse(7.0)
    assert a["relative_degree"] == [2, 2]
    g = np.array(a["g"])
    # eq 3.60 at phi = 0: A = [g1_2, g2_2; g1_3, g2_3] (rows p and r of g = M^-1 T_cs)
    np.testing.assert_allclose(np.array(a["decoupling"]), g[1:3, :], rtol=1e-10, atol=0)
    assert a["det"] == pytest.approx(np.linalg.det(g[1:3, :]), rel=1e-9)
    assert abs(a["geometry_det"]) > 0  # eq 3.61
    assert np.all(g[3:, :] == 0.0)  # eq 3.69: kinematic rows carry no input


def test_decoupling_matrix_scales_with_cos_phi_eq_3_62() -> None:
    phi = 0.4
    a = rd.analyse(7.0, np.array([0.1, 0.0, 0.0, phi, 0.0]))
    g = np.array(a["g"])
    want = np.array([g[1], g[2] * math.cos(phi)])
    np.testing.assert_allclose(np.array(a["decoupling"]), want, rtol=1e-9, atol=0)
    assert a["cos_phi"] == pytest.approx(math.cos(phi), abs=1e-15)


def test_internal_coordinate_eqs_3_71_3_73_and_null_space() -> None:
    a = rd.analyse(7.0)
    g = np.array(a["g"])
    (g11, g21), (g12, g22), (g13, g23) = g[0], g[1], g[2]  # gj_i = entry i of column j
    den = g11 * g22 - g12 * g21
    alpha = (g12 * g23 - g13 * g22) / den
    beta = (g13 * g21 - g11 * g23) / den
    np.testing.assert_allclose(a["eta_row"], [alpha, beta, 1.0, 0.0, 0.0], rtol=1e-12, atol=0)
    w = np.array(a["eta_row"])
    lg = w @ g
    scale = np.abs(w) @ np.abs(g)
    assert np.all(np.abs(lg) <= 4 * np.finfo(float).eps * scale)
    assert a["lg_eta"] <= 4 * np.finfo(float).eps * scale.max()


def test_zero_dynamics_form_and_minimum_phase() -> None:
    a = rd.analyse(7.0, eta_max=2.0, n=41)
    eta, q = np.asarray(a["zd_eta"]), np.asarray(a["zd_q"])
    # independent least-squares fit of q = -a|eta|eta - b eta
    A = np.column_stack([-np.abs(eta) * eta, -eta])
    coef, *_ = np.linalg.lstsq(A, q, rcond=None)
    assert coef[0] == pytest.approx(a["zd_a"], rel=1e-9)
    assert coef[1] == pytest.approx(a["zd_b"], rel=1e-9)
    assert np.max(np.abs(A @ coef - q)) < 1e-10 * np.max(np.abs(q))
    assert a["zd_a"] > 0 and a["zd_b"] > 0 and a["minimum_phase"]
    assert np.all(q[eta != 0] * eta[eta != 0] < 0)


def test_zero_dynamics_match_simulation_held_on_zero_output() -> None:
    a = rd.analyse(7.0)
    w = np.array(a["eta_row"])
    v0 = 1.5
    h, n = 0.05, 600
    xs = rd.zero_output_simulation(7.0, np.array([v0, 0, 0, 0, 0.0]), h, n)
    assert np.max(np.abs(xs[:, 3:])) < 1e-10  # y = [phi, psi_tilde] held at 0
    eta_full = xs @ w
    za, zb = a["zd_a"], a["zd_b"]
    sol = solve_ivp(
        lambda _t, e: -za * np.abs(e) * e - zb * e,
        (0, h * n),
        [w[0] * v0],
        t_eval=h * np.arange(n + 1),
        rtol=1e-11,
        atol=1e-13,
    )
    np.testing.assert_allclose(eta_full, sol.y[0], rtol=0, atol=1e-8)


def _rao_rms_numpy(
    hs: float, t1: float, chi: float, u: float, w0: float, zeta: float, w_max: float = 5.0
) -> tuple[float, float]:
    w = np.linspace(1e-9, w_max, 20001)
    S = 172.75 * hs**2 / t1**4 / w**5 * np.exp(-691.0 / t1**4 / w**4)
    we = w - w**2 * u * np.cos(chi) / G
    R = np.sin(chi) * w0**2 / (w0**2 - we**2 + 2j * zeta * w0 * we)
    ss = w**4 / G**2 * S
    return math.sqrt(np.trapezoid(np.abs(R) ** 2 * ss, w)), math.sqrt(np.trapezoid(np.abs(R) ** 2 * ss * we**2, w))


@pytest.mark.parametrize("chi_deg", [45.0, 90.0, 135.0])
def test_rao_roll_rms_matches_numpy_and_spec(chi_deg: float) -> None:
    u = 15 * 1852 / 3600
    chi = math.radians(chi_deg)
    rms = rd.roll_spectral_rms(1.0, 7.5, chi, u, 0.9571779259247462, 0.122, w_max=5.0)  # the spec's cut-off
    ours = (rms.roll, rms.roll_rate)
    ref = _rao_rms_numpy(1.0, 7.5, chi, u, 0.9571779259247462, 0.122)
    assert ours == pytest.approx(ref, rel=1e-9)
    spec = {45.0: 1.574, 90.0: 2.736, 135.0: 1.179}[chi_deg]  # THESIS_SPEC section 2.2
    assert math.degrees(ours[0]) == pytest.approx(spec, abs=6e-4)


def test_setups_match_encounter_frequency_and_roll_target() -> None:
    cfg = rd.StudyConfig()
    for s, (hs, t1, chi) in zip(rd.setups(cfg), cfg.cases, strict=True):
        wp = 4.848886 / t1
        assert s["omega_e"] == pytest.approx(abs(wp - wp**2 * cfg.speed * math.cos(chi) / G), rel=1e-12)
        zeta = 0.117 + (0.122 - 0.117) * (cfg.speed * 3600 / 1852 - 10) / 5  # Table 3.1 interpolation
        phi, _ = _rao_rms_numpy(hs, t1, chi, cfg.speed, cfg.rao_w0, zeta, cfg.roll_w_max)
        assert s["target_phi"] == pytest.approx(phi, rel=1e-9)
        # filter std = K / sqrt(4 lambda w_e)
        k = np.asarray(s["gains"])
        np.testing.assert_allclose(s["w_std"], k / math.sqrt(4 * cfg.filter_lambda * s["omega_e"]), rtol=1e-12)
    # Fig 3.11 caption: sea state 5, 135 deg -> 0.86 rad/s
    assert rd.setups(cfg)[5]["omega_e"] == pytest.approx(0.86, abs=0.005)


def test_bad_configuration_is_a_config_error() -> None:
    with pytest.raises(marine.ConfigError, match="smc_lambda"):
        rd.run_case(rd.StudyConfig(smc_lambda=(1.0,)), 0, 0, 1)
    with pytest.raises(marine.ConfigError, match="smc.lambda"):
        rd.run_case(rd.StudyConfig(smc_lambda=(-1.0, 0.1)), 0, 0, 1)
    with pytest.raises(TypeError, match="bogus"):  # the spec has typed fields: no unknown key gets through
        rd.StudyConfig(bogus=1.0)
    with pytest.raises(marine.ConfigError, match="fin_limits"):
        rd.setups(rd.StudyConfig(fin_limits="magic"))
    with pytest.raises(marine.ConfigError, match="case"):
        rd.run_case(rd.StudyConfig(), 6, 0, 1)
    with pytest.raises(marine.ConfigError, match="seeds"):
        rd.run_study(rd.StudyConfig(), [])


def test_scenario_file_maps_onto_the_default_configuration() -> None:
    cfg = rd.from_scenario()
    d = rd.StudyConfig()
    assert cfg.seas == d.seas and cfg.speed == d.speed
    np.testing.assert_allclose(cfg.chis, d.chis, rtol=1e-15)
    assert cfg.rudder_max_angle == pytest.approx(math.radians(40.0))
    assert cfg.fin_max_force_rate == 1.5e5
