"""Wind (eqs 2.26-2.27): relative wind, Isherwood and Blendermann coefficients, gust spectra."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import marine
from marine import environment as env

# Isherwood (1972) Table 1 rows as printed in Fossen (2021) Ch. 10, transcribed here separately
# from the Rust table (a transcription check): angle -> (A0..A6), (B0..B6), (C0..C5).
ISHERWOOD_ROWS = {
    0: ([2.152, -5.00, 0.243, -0.164, 0, 0, 0], [0] * 7, [0] * 6),
    30: (
        [1.965, -4.81, 0.243, -0.154, 0, 0, 0.041],
        [0.225, 1.38, 0, 0.023, 0, -0.29, 0],
        [0.2258, 0.245, 0, 0, 0, -0.380],
    ),
    90: ([0.355, 0, 0, 0, -0.247, 0, 0.018], [0.889, 0, 0.138, 0, 0, -0.66, 0], [0.2627, 0, 0, 0, 0, -0.508]),
    130: (
        [-0.142, 3.58, 0, 0.047, -0.700, 0, -0.028],
        [1.014, 0, 0.191, 0, -0.280, -0.69, 0.44],
        [-0.0189, 0, -0.0488, 0.0101, 0.1128, -0.420],
    ),
    170: (
        [-2.707, 3.97, -0.175, 0.126, 0, 1.81, 0],
        [0.125, 0, 0.046, -0.012, 0, 0, 0],
        [0.0851, 0, -0.0122, 0.0025, 0, -0.220],
    ),
}
# a test ship (offshore supply vessel-like numbers)
SHIP = {"l_oa": 76.2, "b": 18.8, "a_l": 553.5, "a_f": 160.7, "a_ss": 120.0, "s": 210.0, "c": 40.0, "m": 1.0}


def isherwood() -> marine._core.wind.WindLoadModel:
    return env.WindLoadModel.isherwood(*SHIP.values())


def test_isherwood_reproduces_the_published_regression_at_tabulated_angles() -> None:
    s = SHIP
    x = np.array(
        [
            1,
            2 * s["a_l"] / s["l_oa"] ** 2,
            2 * s["a_f"] / s["b"] ** 2,
            s["l_oa"] / s["b"],
            s["s"] / s["l_oa"],
            s["c"] / s["l_oa"],
        ]
    )
    m = isherwood()
    for deg, (a, b, c) in ISHERWOOD_ROWS.items():
        cx = -(np.dot(a[:6], x) + a[6] * s["m"])
        cy = np.dot(b[:6], x) + b[6] * s["a_ss"] / s["a_l"]
        cn = np.dot(c, x)
        got = m.coefficients(np.array([np.radians(deg)]))[0]
        np.testing.assert_allclose(got, [cx, cy, 0.0, cn], rtol=1e-12, atol=1e-12)


def test_isherwood_interpolates_linearly_between_rows() -> None:
    m = isherwood()
    c = m.coefficients(np.radians([40.0, 45.0, 50.0]))
    np.testing.assert_allclose(c[1], 0.5 * (c[0] + c[2]), rtol=1e-12, atol=1e-14)


def test_isherwood_head_wind_is_resistance() -> None:
    # head wind pushes the ship aft, stern wind forward (sign convention of Fossen 2021)
    c = isherwood().coefficients(np.array([0.0, np.pi]))
    assert c[0, 0] < 0 < c[1, 0]


@pytest.mark.parametrize(
    ("name", "row"),
    [
        ("car_carrier", (0.95, 0.55, 0.60, 0.80, 1.2)),
        ("container_ship_loaded", (0.90, 0.55, 0.55, 0.40, 1.4)),
        ("offshore_supply_vessel", (0.90, 0.55, 0.80, 0.55, 1.2)),
        ("tanker_loaded", (0.70, 0.90, 0.55, 0.40, 3.1)),
    ],
)
def test_blendermann_table_entries(name: str, row: tuple[float, ...]) -> None:
    # Blendermann (1994) as tabulated in Fossen (2021) Table 10.x
    p = env.blendermann_params(name)
    assert (p.cd_t, p.cd_l_af_bow, p.cd_l_af_stern, p.delta, p.kappa) == pytest.approx(row, abs=1e-15)


def test_blendermann_unknown_type_is_config_error() -> None:
    with pytest.raises(marine.ConfigError, match="ship_type"):
        env.blendermann_params("submarine")


def blendermann_numpy(
    gamma: np.ndarray, p: tuple[float, ...], a_f: float, a_l: float, l_oa: float, s_h: float, s_l: float
) -> np.ndarray:
    cd_t, bow, stern, delta, kappa = p
    g = np.abs(gamma)
    cd_af = np.where(g <= np.pi / 2, bow, stern)
    cd_l = cd_af * a_f / a_l
    den = 1 - 0.5 * delta * (1 - cd_l / cd_t) * np.sin(2 * g) ** 2
    cx = -cd_af * np.cos(g) / den
    cy = cd_t * np.sin(g) / den
    ck = kappa * s_h / (a_l / l_oa) * cy
    cn = (s_l / l_oa - 0.18 * (g - np.pi / 2)) * cy
    sgn = np.sign(gamma)
    return np.column_stack([cx, sgn * cy, sgn * ck, sgn * cn])


def test_blendermann_matches_the_formulas() -> None:
    p = env.blendermann_params("offshore_supply_vessel")
    args = (160.7, 553.5, 76.2, 7.0, 3.0)
    m = env.WindLoadModel.blendermann(p, *args)
    gam = np.radians(np.linspace(-179.0, 179.0, 73))
    row = (p.cd_t, p.cd_l_af_bow, p.cd_l_af_stern, p.delta, p.kappa)
    np.testing.assert_allclose(m.coefficients(gam), blendermann_numpy(gam, row, *args), rtol=1e-12, atol=1e-14)
    # the five floats in the documented order build the same model as the record
    np.testing.assert_array_equal(env.WindLoadModel.blendermann(row, *args).coefficients(gam), m.coefficients(gam))
    c = m.coefficients(np.array([0.0, np.pi / 2, np.pi]))
    assert c[0, 0] == pytest.approx(-p.cd_l_af_bow, abs=1e-15)  # C_X(0) = -CD_l_AF(0)
    assert c[1, 1] == pytest.approx(p.cd_t, abs=1e-15)  # C_Y(pi/2) = CD_t
    assert c[2, 0] == pytest.approx(p.cd_l_af_stern, abs=1e-15)  # C_X(pi) = CD_l_AF(pi)


@settings(deadline=None, max_examples=50)
@given(st.floats(-3.1, 3.1))
def test_coefficient_symmetry(gamma: float) -> None:
    p = env.blendermann_params("ferry")
    for m in (isherwood(), env.WindLoadModel.blendermann(p, 100.0, 400.0, 60.0, 5.0, -2.0)):
        c = m.coefficients(np.array([gamma, -gamma]))
        assert c[0, 0] == pytest.approx(c[1, 0], abs=1e-13)
        np.testing.assert_allclose(c[0, 1:], -c[1, 1:], atol=1e-13)


@settings(deadline=None, max_examples=50)
@given(st.floats(0.0, 40.0), st.floats(-3.1, 3.1), st.floats(0.1, 5.0))
def test_loads_are_dynamic_pressure_times_coefficients(speed: float, gamma: float, k: float) -> None:
    m = isherwood()
    rho = 1.225
    tau = m.loads(rho, np.array([speed, k * speed]), np.array([gamma, gamma]))
    c = m.coefficients(np.array([gamma]))[0]
    q = 0.5 * rho * speed**2
    a_l, a_f, l_oa = SHIP["a_l"], SHIP["a_f"], SHIP["l_oa"]
    expect = q * np.array([c[0] * a_f, c[1] * a_l, c[2] * a_l * a_l / l_oa, c[3] * a_l * l_oa])
    np.testing.assert_allclose(tau[0], expect, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(tau[1], k**2 * tau[0], rtol=1e-12, atol=1e-9)  # V^2 scaling


def test_zero_wind_on_ship_at_rest_gives_zero_load() -> None:
    m = isherwood()
    np.testing.assert_array_equal(m.loads_on_ship(1.225, 0.0, 0.0, 0.3, 0.0, 1.0), np.zeros(4))


@settings(deadline=None, max_examples=50)
@given(st.floats(-5, 5), st.floats(-2, 2), st.floats(-4, 4), st.floats(0, 30), st.floats(-4, 4))
def test_relative_wind_eq_2_26(u: float, v: float, psi: float, vw: float, beta: float) -> None:
    r = env.relative_wind(u, v, psi, vw, beta)
    u_rw = u - vw * np.cos(beta - psi)
    v_rw = v - vw * np.sin(beta - psi)
    assert r.u_rw == pytest.approx(u_rw, abs=1e-12)
    assert r.v_rw == pytest.approx(v_rw, abs=1e-12)
    assert r.speed == pytest.approx(np.hypot(u_rw, v_rw), abs=1e-12)
    assert r.gamma == pytest.approx(-np.arctan2(v_rw, u_rw), abs=1e-12)


def test_met_direction_conversion() -> None:
    # ship at rest heading north; wind coming FROM the north -> head wind (gamma = 0), from the
    # west -> wind on the port beam (gamma = +pi/2), pushing the ship to starboard (C_Y > 0)
    beta = env.wind_flow_direction_from_met(0.0)
    r = env.relative_wind(0.0, 0.0, 0.0, 10.0, beta)
    assert abs(r.gamma) == pytest.approx(0.0, abs=1e-12)
    r = env.relative_wind(0.0, 0.0, 0.0, 10.0, env.wind_flow_direction_from_met(-np.pi / 2))
    assert r.gamma == pytest.approx(np.pi / 2, abs=1e-12)
    tau = isherwood().loads_on_ship(1.225, 0.0, 0.0, 0.0, 10.0, env.wind_flow_direction_from_met(-np.pi / 2))
    assert tau[1] > 0


def harris(f: np.ndarray, u10: float, kappa: float = 0.0026, length: float = 1800.0) -> np.ndarray:
    x = length * f / u10
    return 4 * kappa * length * u10 / (2 + x**2) ** (5 / 6)


def norsok(f: np.ndarray, u10: float, z: float) -> np.ndarray:
    n = 0.468
    x = 172 * f * (z / 10) ** (2 / 3) * (u10 / 10) ** -0.75
    return 320 * (u10 / 10) ** 2 * (z / 10) ** 0.45 / (1 + x**n) ** (5 / (3 * n))


def test_gust_spectra_match_the_published_formulas() -> None:
    w = np.linspace(0.001, 3.0, 50)
    f = w / (2 * np.pi)
    np.testing.assert_allclose(env.gust_spectrum("harris", w, 12.0), harris(f, 12.0) / (2 * np.pi), rtol=1e-12)
    np.testing.assert_allclose(
        env.gust_spectrum("norsok", w, 12.0, z=20.0), norsok(f, 12.0, 20.0) / (2 * np.pi), rtol=1e-12
    )
    with pytest.raises(marine.ConfigError, match="gust.spectrum"):
        env.gust_spectrum("kaimal", w, 12.0)


@pytest.mark.parametrize("kind", ["harris", "norsok"])
def test_gust_synthesis_variance_matches_spectrum_integral(kind: str) -> None:
    u10, wmin, wmax = 10.0, 0.01, 2.0
    integral, _ = quad(lambda w: float(env.gust_spectrum(kind, np.array([w]), u10)[0]), wmin, wmax, limit=200)
    t = np.arange(0.0, 100_000.0, 0.5)
    gust = env.gusting_wind(kind, u10, t, wmin, wmax, 500, seed=11)
    v, var = gust.speed, gust.variance
    # sum of a_i^2/2 with one random frequency per bin: a Riemann sum of the integral
    assert var == pytest.approx(integral, rel=0.01)
    # time-averaged variance of a long record (cross terms decay as 1/(d omega T))
    assert np.var(v) == pytest.approx(var, rel=0.03)
    assert np.mean(v) == pytest.approx(u10, abs=0.05 * np.sqrt(var))
    v2 = env.gusting_wind(kind, u10, t[:100], wmin, wmax, 500, seed=11).speed
    np.testing.assert_array_equal(v2, v[:100])
