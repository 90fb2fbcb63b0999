"""Spectra, moments, WMO codes and encounter frequency against independent numpy/scipy formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate
from scipy.special import gamma as gamma_fn

import marine
from marine import waves
from marine.config import WaveSection, validate

G = 9.81


def mpm_ref(w: np.ndarray, hs: float, t1: float) -> np.ndarray:
    a = 172.75 * hs**2 / t1**4
    b = 691.0 / t1**4
    return a / w**5 * np.exp(-b / w**4)


def jonswap_ref(w: np.ndarray, hs: float, tp: float, gam: float, alpha: float) -> np.ndarray:
    wp = 2 * np.pi / tp
    sig = np.where(w <= wp, 0.07, 0.09)
    r = np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
    return alpha * 5 / 16 * hs**2 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4) * gam**r


def quad_moment(f, n: int) -> float:  # type: ignore[no-untyped-def]
    v, _ = integrate.quad(lambda w: w**n * f(np.array([w]))[0], 1e-3, np.inf, limit=500, epsabs=0, epsrel=1e-12)
    return float(v)


@pytest.mark.parametrize(("hs", "t1"), [(2.5, 8.0), (1.0, 7.5), (1.0, 10.0), (0.3, 6.0), (2.5, 7.5), (4.0, 6.0)])
def test_mpm_density_moments_periods(hs: float, t1: float) -> None:
    s = waves.spectrum("mpm", hs=hs, t1=t1)
    w = np.linspace(0.05, 3.0, 301)
    np.testing.assert_allclose(s.density(w), mpm_ref(w, hs, t1), rtol=1e-12, atol=1e-30)
    assert s.moment(0) == pytest.approx(hs**2 / 16, rel=1e-14)
    for n in range(4):
        assert s.moment(n) == pytest.approx(quad_moment(lambda x: mpm_ref(x, hs, t1), n), rel=1e-7)
    # spec §1.3 closed forms
    assert s.zero_crossing_period() == pytest.approx(0.92050 * t1, rel=1e-5)
    # Tp = 2 pi/(4B/5)^(1/4) = 1.295799 T1 (the spec's rounded "1.29582" is 1.6e-5 high; its table values agree)
    assert s.peak_period() == pytest.approx(2 * np.pi / (4 * 691 / 5) ** 0.25 * t1, rel=1e-13)
    assert s.peak_period() == pytest.approx(1.29582 * t1, rel=2e-5)
    assert s.mean_period() == pytest.approx(2 * np.pi / (691**0.25 * gamma_fn(0.75)) * t1, rel=1e-13)
    assert s.hm0() == pytest.approx(hs, rel=1e-14)


# spec §1.3 reference table: (Hs, T1, A, B, w_p, S(w_p), slope peak w, S_slope(peak), Tz, Tp)
TABLE = [
    (2.5, 8.0, 0.263596, 0.168701, 0.60611, 0.92323, 0.90635, 2.3536e-3, 7.3640, 10.3664),
    (1.0, 7.5, 0.0545975, 0.218390, 0.64652, 0.138485, 0.96677, 4.5702e-4, 6.9037, 9.7185),
    (1.0, 10.0, 0.017275, 0.0691, 0.48489, 0.184646, 0.72508, 1.9281e-4, 9.2050, 12.9580),
    (0.3, 6.0, 0.0119965, 0.533179, 0.80815, 0.00997088, 1.20846, 8.0336e-5, 5.5230, 7.7748),
    (2.5, 7.5, 0.341235, 0.218390, 0.64652, 0.865528, 0.96677, 2.8564e-3, 6.9037, 9.7185),
]


@pytest.mark.parametrize("row", TABLE)
def test_reference_table(row: tuple[float, ...]) -> None:
    hs, t1, a, b, wp, swp, wsl, ssl, tz, tp = row
    s = waves.spectrum("mpm", hs=hs, t1=t1)
    coef = s.mpm_coefficients()
    assert coef is not None
    assert coef.a == pytest.approx(a, rel=2e-5)
    assert coef.b == pytest.approx(b, rel=2e-5)
    assert s.peak_frequency() == pytest.approx(wp, rel=2e-5)
    assert s.density(np.array([wp]))[0] == pytest.approx(swp, rel=2e-5)
    assert s.slope_peak_frequency() == pytest.approx(wsl, rel=2e-5)
    assert s.slope_density(np.array([wsl]))[0] == pytest.approx(ssl, rel=1e-4)
    assert s.zero_crossing_period() == pytest.approx(tz, rel=2e-5)
    assert s.peak_period() == pytest.approx(tp, rel=2e-5)


def test_period_conventions_are_exact_conversions() -> None:
    base = waves.spectrum("mpm", hs=3.0, t1=9.0)
    for kw in ({"tz": base.zero_crossing_period()}, {"tp": base.peak_period()}, {"w0": base.peak_frequency()}):
        other = waves.spectrum("mpm", hs=3.0, **kw)
        oc, bc = other.mpm_coefficients(), base.mpm_coefficients()
        assert oc is not None and bc is not None
        np.testing.assert_allclose((oc.a, oc.b), (bc.a, bc.b), rtol=1e-12, atol=1e-30)
    # modal form A = 5/16 Hs^2 w0^4, B = 5/4 w0^4 (Ch. 5 Table 5.2: w0 = 1.1109 -> T1 = 4.365 s)
    s = waves.spectrum("mpm", hs=0.1, w0=1.1109)
    sc = s.mpm_coefficients()
    assert sc is not None
    np.testing.assert_allclose((sc.a, sc.b), (5 / 16 * 0.01 * 1.1109**4, 1.25 * 1.1109**4), rtol=1e-14)
    assert 4.848886 / 1.1109 == pytest.approx(4.365, abs=1e-3)


def test_slope_variance_needs_cutoff() -> None:
    s = waves.spectrum("mpm", hs=2.5, t1=8.0)
    for wmax, ref in [(2.0, 2.729e-3), (3.0, 3.834e-3), (5.0, 5.232e-3)]:
        num, _ = integrate.quad(lambda w: w**4 / G**2 * mpm_ref(np.array([w]), 2.5, 8.0)[0], 1e-3, wmax, epsrel=1e-12)
        assert s.slope_variance(wmax) == pytest.approx(num, rel=1e-8)
        assert s.slope_variance(wmax) == pytest.approx(ref, rel=5e-4)
    with pytest.raises(marine.ConfigError, match="omega_max"):
        s.slope_variance(math.inf)
    with pytest.raises(marine.ConfigError, match="moment_band"):
        s.moment(4)


@pytest.mark.parametrize("gam", [1.0, 1.5, 2.0, 3.3, 4.0, 5.0, 6.0, 7.0])
def test_jonswap_normalisation(gam: float) -> None:
    hs, tp = 3.0, 10.0
    dnv = waves.spectrum("jonswap", hs=hs, tp=tp, gamma=gam, normalisation="dnv")
    w = np.linspace(0.1, 3.0, 200)
    np.testing.assert_allclose(
        dnv.density(w), jonswap_ref(w, hs, tp, gam, 1 - 0.287 * np.log(gam)), rtol=1e-12, atol=1e-30
    )
    assert dnv.hm0() == pytest.approx(hs, rel=0.01)
    raw_m0 = quad_moment(lambda x: jonswap_ref(x, hs, tp, gam, 1.0), 0)
    exact = waves.spectrum("jonswap", hs=hs, tp=tp, gamma=gam, normalisation="exact")
    assert exact.hm0() == pytest.approx(hs, rel=1e-6)
    assert exact.jonswap_alpha() == pytest.approx(hs**2 / 16 / raw_m0, rel=1e-8)
    assert exact.peak_period() == pytest.approx(tp, rel=1e-14)


def test_pierson_moskowitz_wind_form() -> None:
    u = 12.0
    s = waves.spectrum("pm", wind_speed=u)
    a, b = 8.1e-3 * G**2, 0.74 * (G / u) ** 4
    w = np.linspace(0.2, 2.0, 50)
    np.testing.assert_allclose(s.density(w), a / w**5 * np.exp(-b / w**4), rtol=1e-12, atol=1e-30)
    assert s.hm0() == pytest.approx(4 * math.sqrt(a / (4 * b)), rel=1e-13)
    # from a peak period instead: PM peak w_p = (0.8 * 0.74)^(1/4) g/U
    s2 = waves.spectrum("pm", tp=2 * np.pi / ((0.8 * 0.74) ** 0.25 * G / u))
    assert s2.hm0() == pytest.approx(s.hm0(), rel=1e-12)


def test_torsethaugen_formulas() -> None:
    hs, tp = 4.0, 8.0  # wind dominated: Tpf = 6.6 * 4^(1/3) = 10.48 s
    s = waves.spectrum("torsethaugen", hs=hs, tp=tp)
    tpf = 6.6 * hs ** (1 / 3)
    eps = (tpf - tp) / (tpf - 2 * math.sqrt(hs))
    rw = 0.3 * math.exp(-((eps / 0.5) ** 2)) + 0.7
    h1 = rw * hs
    parts = s.torsethaugen_parts()
    assert parts is not None
    assert parts[0].hs == pytest.approx(h1, rel=1e-13)
    assert parts[0].gamma == pytest.approx(35 * (2 * math.pi * h1 / (G * tp**2)) ** (6 / 7), rel=1e-13)
    assert parts[1].tp == pytest.approx(tpf + 2.0, rel=1e-13)

    def part(w: np.ndarray, h: float, t: float, g: float) -> np.ndarray:
        f = w * t / (2 * np.pi)
        sig = np.where(f <= 1, 0.07, 0.09)
        ag = (1 + 1.1 * np.log(g) ** 1.19) / g
        return (
            h**2
            * t
            / 16
            * 3.26
            * ag
            * f**-4
            * np.exp(-(f**-4))
            * g ** np.exp(-((f - 1) ** 2) / (2 * sig**2))
            / (2 * np.pi)
        )

    w = np.linspace(0.2, 2.5, 300)
    ref = sum(part(w, p.hs, p.tp, p.gamma) for p in parts)
    np.testing.assert_allclose(s.density(w), ref, rtol=1e-12, atol=1e-30)
    assert s.hm0() == pytest.approx(hs, rel=0.03)
    # swell dominated branch
    sw = waves.spectrum("torsethaugen", hs=2.0, tp=14.0)
    assert sw.hm0() == pytest.approx(2.0, rel=0.03)


def _t96_reference(w: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """Torsethaugen (1996), SINTEF STF22 A96204, written out independently with scipy's Gamma."""
    tf, n = 6.6 * hs ** (1 / 3), 0.5 * math.sqrt(hs) + 3.2

    def g0(nn: float, mm: float) -> float:
        b = (nn - 1) / mm
        return float(mm * (nn / mm) ** b / gamma_fn(b))

    def a_gamma(nn: float, mm: float, g: float) -> float:
        f1 = 4.1 * (nn - 2 * mm**0.28 + 5.3) ** (-1.45 * mm**0.1 + 0.96)
        f2 = (2.2 * mm**-3.3 + 0.57) * nn ** (-0.58 * mm**0.37 + 0.53) - 1.04 * mm**-1.9 + 0.94
        return (1 + f1 * math.log(g) ** f2) / g

    def part(h: float, t: float, g: float, nn: float, mm: float) -> np.ndarray:
        f = w * t / (2 * np.pi)
        sig = np.where(f <= 1, 0.07, 0.09)
        shape = f**-nn * np.exp(-(nn / mm) * f**-mm) * g ** np.exp(-((f - 1) ** 2) / (2 * sig**2))
        return h**2 * t / 16 * g0(nn, mm) * a_gamma(nn, mm, g) * shape / (2 * np.pi)

    kg = 35 * (1 + 3.5 * math.exp(-hs))
    if tp <= tf:
        eps = min(max((tf - tp) / (tf - 2 * math.sqrt(hs)), 0.0), 1.0)
        rw = 0.3 * math.exp(-((eps / 0.5) ** 2)) + 0.7
        hw = rw * hs
        gw = max(kg * (2 * math.pi * hw / (G * tp**2)) ** 0.857, 1.0)
        return part(hw, tp, gw, n, 4.0) + part(math.sqrt(1 - rw**2) * hs, tf + 2.0, 1.0, n, 4.0)
    eps = min(max((tp - tf) / (25 - tf), 0.0), 1.0)
    rs = 0.4 * math.exp(-((eps / 0.3) ** 2)) + 0.6
    hw = math.sqrt(1 - rs**2) * hs
    mw = 4 * (1 - 0.7 * math.exp(-hs / 3))
    tpw = (g0(n, mw) * hw**2 / (16 * 0.08 * (1 - math.exp(-hs / 3)) * 0.4**n)) ** (1 / (n - 1))
    gs = max(kg * (2 * math.pi * hs / (G * tf**2)) ** 0.857 * (1 + 6 * eps), 1.0)
    return part(rs * hs, tp, gs, n, 4.0) + part(hw, tpw, 1.0, n, mw)


@pytest.mark.parametrize(("hs", "tp"), [(4.0, 7.0), (4.0, 15.0), (1.0, 3.0), (9.0, 20.0), (0.5, 12.0)])
def test_torsethaugen_1996_against_the_published_formulas(hs: float, tp: float) -> None:
    s = waves.spectrum("torsethaugen", hs=hs, tp=tp, torsethaugen_model="1996")
    assert s.torsethaugen_model() == "1996"
    w = np.linspace(0.05, 4.0, 400)
    np.testing.assert_allclose(s.density(w), _t96_reference(w, hs, tp), rtol=1e-11, atol=1e-300)
    # m0 = Hs^2/16 within the fit of A_gamma (documented: Hm0 within 2.3 %)
    assert s.hm0() == pytest.approx(hs, rel=0.023)
    parts = s.torsethaugen_parts()
    assert parts is not None and parts[0].tp == tp  # the primary peak is the given Tp


def test_torsethaugen_model_choice_and_errors() -> None:
    old = waves.spectrum("torsethaugen", hs=3.0, tp=9.0)
    assert old.torsethaugen_model() == "2004"
    assert waves.spectrum("jonswap", hs=3.0, tp=9.0).torsethaugen_model() is None
    shapes = waves.spectrum("torsethaugen", hs=3.0, tp=9.0, torsethaugen_model="1996").torsethaugen_parts()
    assert shapes is not None and shapes[0].n == pytest.approx(0.5 * math.sqrt(3.0) + 3.2, rel=1e-15)
    with pytest.raises(marine.ConfigError, match=r"wave\.torsethaugen_model.*1997"):
        waves.spectrum("torsethaugen", hs=3.0, tp=9.0, torsethaugen_model="1997")  # type: ignore[arg-type]
    with pytest.raises(marine.ConfigError, match=r"wave\.tp"):
        waves.spectrum("torsethaugen", hs=3.0, tp=26.0, torsethaugen_model="1996")
    with pytest.raises(marine.ConfigError, match=r"wave\.hs"):
        waves.spectrum("torsethaugen", hs=-1.0, tp=9.0, torsethaugen_model="1996")
    # scenario files: [wave] torsethaugen_model, only with spectrum = "torsethaugen"
    sec = validate(WaveSection, {"spectrum": "torsethaugen", "hs": 3.0, "tp": 9.0, "torsethaugen_model": "1996"})
    spec = waves.spectrum_from_config(sec)
    assert spec is not None and spec.torsethaugen_model() == "1996"
    sec = validate(WaveSection, {"spectrum": "torsethaugen", "hs": 3.0, "tp": 9.0})
    spec = waves.spectrum_from_config(sec)
    assert spec is not None and spec.torsethaugen_model() == "2004"
    assert np.array_equal(spec.density(np.linspace(0.1, 3, 50)), old.density(np.linspace(0.1, 3, 50)))
    with pytest.raises(marine.ConfigError, match="torsethaugen_model"):
        validate(WaveSection, {"spectrum": "jonswap", "hs": 3.0, "tp": 9.0, "torsethaugen_model": "1996"})


def test_wmo_codes() -> None:
    assert [r.code for r in waves.wmo_table()] == list(range(10))
    cases = {0.0: 0, 0.05: 1, 0.1: 2, 0.3: 2, 0.5: 3, 1.0: 3, 1.25: 4, 2.4: 4, 2.5: 5, 3.99: 5, 4.0: 6, 9.0: 8, 14.0: 9}
    for hs, code in cases.items():
        assert waves.sea_state_code(hs).code == code, hs
    assert waves.sea_state_code(2.5).description == "Rough"
    with pytest.raises(marine.ConfigError, match="hs"):
        waves.sea_state_code(-1.0)


@given(st.floats(0.01, 30.0))
def test_wmo_interval_property(hs: float) -> None:
    r = waves.sea_state_code(hs)
    assert r.hs_min <= hs < r.hs_max


def test_encounter_frequency_and_singular_point() -> None:
    u = 15 * 1852 / 3600
    chi = math.radians(45)
    assert waves.singular_frequency(u, chi) == pytest.approx(0.89893, abs=5e-6)
    assert waves.max_encounter_frequency(u, chi) == pytest.approx(0.44946, abs=5e-6)
    w = np.linspace(0.1, 2.0, 40)
    np.testing.assert_allclose(waves.encounter_frequency(w, u, chi), w - w**2 * u * np.cos(chi) / G, rtol=1e-14)
    # Fig 3.11 check (spec §1.7)
    assert waves.encounter_frequency(np.array([0.64652]), 7.0, math.radians(135))[0] == pytest.approx(0.85742, abs=1e-5)
    assert waves.singular_frequency(u, math.radians(135)) is None


@given(st.floats(0.5, 15.0), st.floats(0.0, 1.4), st.floats(0.01, 0.99))
def test_inverse_encounter_map(u: float, chi: float, frac: float) -> None:
    ws = waves.singular_frequency(u, chi)
    assert ws is not None
    we = frac * 0.5 * ws
    roots = waves.wave_frequencies(we, u, chi)
    assert len(roots) == 3
    np.testing.assert_allclose(np.abs(roots - roots**2 * u * np.cos(chi) / G), we, rtol=1e-9, atol=1e-12)


def test_encounter_spectrum_pairwise() -> None:
    s = waves.spectrum("mpm", hs=2.0, t1=8.0)
    u, chi = 6.0, 0.5
    ws = waves.singular_frequency(u, chi)
    assert ws is not None
    w = np.array([0.3, 0.6, ws, 1.5])
    e = waves.encounter_spectrum(s, w, u, chi)
    k = [0, 1, 3]
    ref = mpm_ref(w[k], 2.0, 8.0) / np.abs(1 - 2 * w[k] * u * np.cos(chi) / G)
    assert e.singular.tolist() == [False, False, True, False]
    np.testing.assert_allclose(e.density[k], ref, rtol=1e-12)
    assert e.singular_frequency == pytest.approx(G / (2 * u * np.cos(chi)))


@pytest.mark.parametrize(
    ("wave", "field"),
    [
        ({"hs": -1.0, "t1": 8.0}, "wave.hs"),
        ({"hs": 1.0, "t1": 0.0}, "wave.t1"),
        ({"hs": float("nan"), "t1": 8.0}, "wave.hs"),
        ({"spectrum": "bretschneider", "hs": 1.0, "t1": 8.0}, "wave.spectrum"),
        ({"hs": 1.0, "t1": 8.0, "tp": 9.0}, "wave"),
        ({"spectrum": "jonswap", "hs": 1.0, "tp": 8.0, "gamma": 0.5}, "wave.gamma"),
    ],
)
def test_config_errors_name_the_field(wave: dict[str, object], field: str) -> None:
    with pytest.raises(marine.ConfigError, match=field):
        sec = validate(WaveSection, wave, prefix="wave")
        waves.spectrum_from_config(sec)


def test_direct_constructor_errors() -> None:
    with pytest.raises(marine.ConfigError, match=r"wave\.hs"):
        waves.spectrum("mpm", hs=-1.0, t1=8.0)
    with pytest.raises(marine.ConfigError, match=r"wave\.tp"):
        waves.spectrum("jonswap", hs=1.0, tp=float("nan"))
    with pytest.raises(marine.ConfigError, match=r"wave\.spectrum"):
        waves.spectrum("foo", hs=1.0, tp=8.0)  # type: ignore[arg-type]


@given(st.floats(0.1, 15.0), st.floats(3.0, 20.0), st.floats(1.0, 7.0))
def test_scaling_properties(hs: float, tp: float, gam: float) -> None:
    # m0 ~ Hs^2 with the shape fixed: periods do not depend on Hs
    a = waves.spectrum("jonswap", hs=hs, tp=tp, gamma=gam, normalisation="none")
    b = waves.spectrum("jonswap", hs=1.0, tp=tp, gamma=gam, normalisation="none")
    assert a.moment(0) == pytest.approx(hs**2 * b.moment(0), rel=1e-9)
    assert a.zero_crossing_period() == pytest.approx(b.zero_crossing_period(), rel=1e-9)
    # MPM: B = 5/4 (2 pi/Tp)^4 and Tz = 2 pi (pi B)^(-1/4) give Tz/Tp = (4/(5 pi))^(1/4)
    m = waves.spectrum("mpm", hs=hs, tp=tp)
    assert m.zero_crossing_period() / tp == pytest.approx((4 / (5 * math.pi)) ** 0.25, rel=1e-12)


@pytest.mark.parametrize(
    "spec",
    [
        waves.spectrum("mpm", 3.0, t1=9.0),
        waves.spectrum("jonswap", 2.5, tp=10.0, gamma=3.3),
        waves.spectrum("torsethaugen", 4.0, tp=11.0),
    ],
    ids=["mpm", "jonswap", "torsethaugen"],
)
def test_autocorrelation_is_the_fourier_cosine_transform_eq_2_6(spec: waves.Spectrum) -> None:
    # R(lag) = int_0^inf S cos(w lag) dw by QUADPACK's Fourier-integral rule (QAWF), an
    # independent algorithm; R(0) = m0 by plain quadrature. marine's bound: 1e-7 m0
    m0 = quad_moment(spec, 0)
    lags = np.array([0.0, 0.5, 2.0, 5.0, 12.0, 30.0, 100.0])
    r = spec.autocorrelation(lags)
    ref = [m0] + [
        integrate.quad(lambda w: float(spec(float(w))), 1e-3, np.inf, weight="cos", wvar=lag, limlst=200)[0]
        for lag in lags[1:]
    ]
    # the reference starts at 1e-3 rad/s (S there is below 1e-300) and QAWF's own error is ~1e-10
    np.testing.assert_allclose(r, ref, rtol=0, atol=2e-7 * m0)
    assert r[0] == pytest.approx(spec.hm0() ** 2 / 16, rel=1e-7)
    # even, bounded by R(0), and the mirror image of a negative lag
    np.testing.assert_array_equal(spec.autocorrelation(-lags), r)
    assert np.all(np.abs(r) <= r[0])


def test_autocorrelation_names_a_bad_lag() -> None:
    spec = waves.spectrum("mpm", 2.0, tp=8.0)
    with pytest.raises(marine.ConfigError, match=r"lag\[1\]"):
        spec.autocorrelation([0.0, math.inf])
    with pytest.raises(marine.ConfigError, match=r"lag\[0\].*half periods"):
        spec.autocorrelation([1e9])
    with pytest.raises(marine.ConfigError, match="lag"):
        spec.autocorrelation(np.zeros((2, 2)))
