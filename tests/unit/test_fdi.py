"""Fault diagnosis chain of thesis Sec 4.5: thruster configuration (Table 4.1/4.3), residual
generators (eqs 4.55-4.61), isolation (Table 4.4 and the directional azimuth isolation) and the
reconfiguration bank (eq 4.63). The plant is simulated here in numpy (exact ZOH via scipy expm),
independently of the Rust code; expected values come from closed forms and the thesis tables."""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.optimize import lsq_linear

import marine
from marine import fdi

M, D = fdi.supply_mass_damping()
CFG = fdi.supply_six_thrusters()
T = CFG.t_bar
H = 0.1  # sample time, s


def thesis_tables() -> dict[str, dict[str, list[int]]]:
    text = resources.files("marine.data").joinpath("thesis/supply_vessel_fdi.toml").read_text()
    return tomllib.loads(text)


TABLE_4_3 = np.array([thesis_tables()["dependency_matrix_table_4_3"][k] for k in ("r_psa1", "r_psa2", "r_psa3")], bool)
_T44 = thesis_tables()["isolation_logic_table_4_4"]
TABLE_4_4 = np.array([_T44[k] for k in ("alm_PSA1", "alm_PSA2", "alm_PSA3", "alm_Leu1", "alm_Leu2")], bool)


def sampled_plant(h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact ZOH of M nu_dot + D nu = T (u + f): returns Phi, Gamma = W M^-1 T and W."""
    A = -np.linalg.solve(M, D)  # noqa: N806
    big = np.zeros((6, 6))
    big[:3, :3] = A * h
    big[:3, 3:] = np.eye(3) * h
    e = expm(big)
    W = e[:3, 3:]  # noqa: N806
    return e[:3, :3], W @ np.linalg.solve(M, T), W


def simulate(u: np.ndarray, f: np.ndarray, nu0: np.ndarray, noise: np.ndarray, seed: int) -> np.ndarray:
    """nu_k, k = 0..n-1, with u_k + f_k held over [t_k, t_k+1), plus white measurement noise."""
    Phi, Gam, _ = sampled_plant(H)  # noqa: N806
    nu = np.zeros((len(u), 3))
    nu[0] = nu0
    for k in range(len(u) - 1):
        nu[k + 1] = Phi @ nu[k] + Gam @ (u[k] + f[k])
    return nu + np.random.default_rng(seed).standard_normal(nu.shape) * noise


def test_configuration_geometry_and_table_4_3() -> None:
    # eq (4.6) from the geometry, N = x F_y - y F_x
    t_ref = np.vstack([np.cos(CFG.alpha), np.sin(CFG.alpha), CFG.x * np.sin(CFG.alpha) - CFG.y * np.cos(CFG.alpha)])
    np.testing.assert_allclose(T, t_ref, atol=1e-14)
    np.testing.assert_allclose(np.degrees(CFG.alpha[:4]), [0, 0, 90, 90])  # Table 4.1
    assert (np.abs(T) > 1e-9).tolist() == TABLE_4_3.tolist()
    # eq (4.7): the pair-constrained 3x3 matrix is invertible
    P = np.kron(np.eye(3), np.ones((2, 1)))  # noqa: N806
    assert abs(np.linalg.det(T @ P)) > 1.0


def test_parity_residual_is_exact_zero_fault_free_and_tbar_f_over_s_plus_a() -> None:
    a, n, k_f, i = 0.4, 400, 120, 3
    t = np.arange(n) * H
    u = 6e4 * np.sin(0.07 * t[:, None] + np.arange(6)) + 2e4
    f = np.zeros((n, 6))
    f[k_f:, i] = -u[k_f:, i]  # loss of thruster 4 (eq 4.8, f_i = -u_i)
    nu = simulate(u, f, np.array([0.5, -0.2, 0.003]), np.zeros(3), 0)
    r = fdi.ParityResidual(M, D, T, a, H).run(nu, u)
    # closed form: r_k = sum_j exp(-a (k-1-j) h) (1 - exp(-a h))/a T f_j (ZOH faults), r = 0 before the fault
    r_ref = np.zeros((n, 3))
    beta = (1 - np.exp(-a * H)) / a
    for k in range(1, n):
        r_ref[k] = np.exp(-a * H) * r_ref[k - 1] + beta * T @ f[k - 1]
    scale = np.abs(T[:, i]).max() * 8e4 / a
    np.testing.assert_allclose(r, r_ref, atol=1e-8 * scale)
    assert np.abs(r[: k_f + 1]).max() < 1e-9 * scale  # fault-free: zero to rounding
    # dependency pattern of Table 4.3: r1 does not see the tunnel thruster
    assert np.abs(r[:, 0]).max() < 1e-9 * scale and np.abs(r[-1, 2]) > 0.1 * scale


def test_luenberger_residual_response() -> None:
    lam = np.array([0.2, 0.3, 0.5])
    n, k_f = 800, 80
    u = np.tile([5e4, 5e4, 2e4, 2e4, 3e4, 3e4], (n, 1))
    f = np.zeros((n, 6))
    f[k_f:, 0] = -5e4
    nu = simulate(u, f, np.zeros(3), np.zeros(3), 0)
    r = fdi.LuenbergerResidual(M, D, T, lam, H).run(nu, u)
    _, Gam, _ = sampled_plant(H)  # noqa: N806
    r_ref = np.zeros((n, 3))
    for k in range(1, n):  # r_{k+1} = diag(exp(-lam h)) r_k + Gamma f_k
        r_ref[k] = np.exp(-lam * H) * r_ref[k - 1] + Gam @ f[k - 1]
    np.testing.assert_allclose(r, r_ref, atol=1e-10 * np.abs(r_ref).max())
    # steady state vs the continuous residual diag(lam)^-1 M^-1 T f: equal up to the O(h) sampling effect
    np.testing.assert_allclose(r[-1], np.linalg.solve(M, T @ f[-1]) / lam, rtol=0.03)


def test_structural_analysis_of_tables_4_3_and_4_4() -> None:
    rep = fdi.structural_analysis(T)
    assert rep.classes == [[0, 1], [2, 3], [4, 5]]  # zero pattern separates only the pairs
    assert rep.collinear == []  # ... but no two columns are collinear: directional isolation works
    assert np.asarray(rep.detectable).all()
    rep4 = fdi.structural_analysis(TABLE_4_4.astype(float), 0.5)
    assert rep4.classes == [[0], [1], [2], [3], [4, 5]]  # f5, f6 not isolable by Table 4.4
    assert (fdi.table_4_4() == TABLE_4_4).all()


def test_psa_derivation_reproduces_table_4_4_rows() -> None:
    for j in range(6):
        assert fdi.psa_alarms(TABLE_4_3[:, j].tolist()) == TABLE_4_4[:3, j].tolist()
        expect = None if j >= 4 else j
        assert fdi.isolate_table(TABLE_4_4[:, j]) == expect


def chain_parameters(a: float, lam: np.ndarray, noise: np.ndarray, f_min: float) -> tuple[np.ndarray, np.ndarray]:
    """CUSUM parameters from a fault-free run and the smallest expected fault f_min (N)."""
    n = 4000
    u = np.tile([8e4, 8e4, 5e4, 5e4, 5e4, 5e4], (n, 1))
    nu = simulate(u, np.zeros((n, 6)), np.zeros(3), noise, 1)
    r = fdi.ParityResidual(M, D, T, a, H).run(nu, u)[100:]
    rl = fdi.LuenbergerResidual(M, D, T, lam, H).run(nu, u)[100:, 2]
    # expected mean changes: half the smallest steady residual of a fault of size f_min
    steady = np.abs(T) * f_min / a
    nu_psa = 0.5 * np.array([steady[j][steady[j] > 1e-9 * steady.max()].min() for j in range(3)])
    nu_leu = 0.5 * (np.abs(np.linalg.solve(M, T))[2] * f_min / lam[2]).min()
    # capped at 6 sigma (a CUSUM with nu >> sigma degenerates to a one-sample test and Siegmund's
    # ARL0 at h = 0 already exceeds any target); ARL0 = 1e7 samples per side
    rows = []
    for j in range(3):
        mu0, sigma = fdi.estimate_noise(r[:, j])
        nu_j = min(nu_psa[j], 6 * sigma)
        rows.append([mu0, sigma, nu_j, fdi.cusum_threshold_for_arl(1e7, sigma, nu_j)])
    mu0, sigma = fdi.estimate_noise(rl)
    nu_l = min(nu_leu, 6 * sigma)
    return np.array(rows), np.array([mu0, sigma, nu_l, fdi.cusum_threshold_for_arl(1e7, sigma, nu_l)])


@pytest.mark.parametrize("i", range(6))
@pytest.mark.parametrize("tunnel_sign", [1.0, -1.0])
def test_chain_isolates_every_thruster_loss(i: int, tunnel_sign: float) -> None:
    a, lam = 0.5, np.array([0.2, 0.2, 0.2])
    noise = np.array([2e-4, 2e-4, 2e-6])
    psa, leu = chain_parameters(a, lam, noise, 4e4)
    n, k_f = 900, 400
    t = np.arange(n) * H
    u0 = np.array([8e4, 8e4, 5e4 * tunnel_sign, 5e4 * tunnel_sign, 5e4, 5e4])
    u = u0 * (1 + 0.1 * np.sin(0.05 * t))[:, None]
    f = np.zeros((n, 6))
    f[k_f:, i] = -u[k_f:, i]
    nu = simulate(u, f, np.zeros(3), noise, 100 + i)
    # the sign reading of Leu1/Leu2 (as printed); the normalised reading is checked below
    out = fdi.FdiChain(M, D, T, a, lam, H, psa, leu, window=50, leu_reading="sign").run(nu, u)
    # normalised reading (default): Table 4.4 isolates thrusters 1-4 whatever the fault's sign
    norm = fdi.FdiChain(M, D, T, a, lam, H, psa, leu, window=50).run(nu, u)
    assert norm.table_fault[-1] == (i if i < 4 else -1)
    np.testing.assert_array_equal(norm.table_fault_sign, out.table_fault)
    assert not out.detected[:k_f].any(), "false alarm before the fault"
    assert out.detected[k_f + 20], "not detected within 2 s"
    # beyond the thesis: the directional test isolates all six, including the azimuths
    assert out.fault[-1] == i
    # expected Table 4.4 alarm vector: PSA rows from Table 4.3, Leu from the sign of the
    # Luenberger yaw residual (M^-1 T f)_3 computed here independently
    yaw = np.linalg.solve(M, T[:, i] * f[-1, i])[2]
    alm = fdi.psa_alarms(TABLE_4_3[:, i].tolist()) + [bool(yaw > 0), bool(yaw < 0)]
    assert out.alm[-1].tolist() == alm
    matches = [j for j in range(6) if TABLE_4_4[:, j].tolist() == alm]
    assert out.table_fault[-1] == (matches[0] if len(matches) == 1 else -1)


@pytest.mark.parametrize("i", range(6))
def test_chain_isolates_a_stall(i: int) -> None:
    """Stall (fail-as-is at a constant thrust, f_i = u_stall - u_i, eq 4.8): directional isolation."""
    a, lam = 0.5, np.array([0.2, 0.2, 0.2])
    noise = np.array([2e-4, 2e-4, 2e-6])
    psa, leu = chain_parameters(a, lam, noise, 4e4)
    n, k_f = 900, 400
    t = np.arange(n) * H
    u = np.array([8e4, 8e4, -5e4, -5e4, 5e4, 5e4]) * (1 + 0.3 * np.sin(0.05 * t))[:, None]
    f = np.zeros((n, 6))
    f[k_f:, i] = 1.6 * u[k_f, i] - u[k_f:, i]  # stuck at 160 % of the thrust at the fault instant
    nu = simulate(u, f, np.zeros(3), noise, 200 + i)
    out = fdi.FdiChain(M, D, T, a, lam, H, psa, leu, window=50).run(nu, u)
    assert not out.detected[:k_f].any()
    assert out.fault[-1] == i


def test_table_logic_depends_on_the_operating_sign() -> None:
    """Leu1/Leu2 as up/down alarms reproduce Table 4.4 for f1, f2, f5, f6 with positive thrust
    and for f3, f4 with the tunnels pushing to port (documented choice, §8 #21)."""
    for i, sign in [(0, 1), (1, 1), (2, -1), (3, -1), (4, 1), (5, 1)]:
        yaw = np.linalg.solve(M, T[:, i] * (-sign))[2]  # loss: f = -u
        assert [yaw > 0, yaw < 0] == TABLE_4_4[3:, i].tolist(), i


def test_directional_isolation_of_the_azimuths() -> None:
    for i in (4, 5):
        for size in (-3e4, 1e4):
            r = T[:, i] * size / 0.5 + np.array([50.0, -80.0, 300.0])  # small perturbation
            assert fdi.isolate_directional(T, r, [4, 5]) == i
    assert fdi.isolate_directional(T, np.zeros(3)) is None


def test_chain_quiet_without_faults() -> None:
    a, lam = 0.5, np.array([0.2, 0.2, 0.2])
    noise = np.array([2e-4, 2e-4, 2e-6])
    psa, leu = chain_parameters(a, lam, noise, 4e4)
    n = 3000
    u = np.tile([8e4, 8e4, 5e4, 5e4, 5e4, 5e4], (n, 1)) * (1 + 0.1 * np.sin(0.05 * np.arange(n) * H))[:, None]
    nu = simulate(u, np.zeros((n, 6)), np.zeros(3), noise, 77)
    out = fdi.FdiChain(M, D, T, a, lam, H, psa, leu, window=50).run(nu, u)
    assert not out.detected.any()
    assert (out.fault == -1).all()


RECONF = fdi.Reconfigurator(CFG.t_bar, CFG.u_min, CFG.u_max)
P = np.kron(np.eye(3), np.ones((2, 1)))
taus = st.tuples(st.floats(-3e5, 3e5), st.floats(-1.5e5, 1.5e5), st.floats(-4e6, 4e6)).map(np.array)


@settings(deadline=None, max_examples=100)
@given(taus)
def test_c0_reproduces_tau_with_equal_pairs(tau: np.ndarray) -> None:
    res = RECONF.allocate(tau)
    u, achieved, exact = res.u, res.tau_achieved, res.exact
    v = np.linalg.solve(T @ P, tau)  # eq (4.63) with the pair constraints, solved by numpy
    feasible = bool(np.all(P @ v >= CFG.u_min) and np.all(P @ v <= CFG.u_max))
    assert exact == feasible
    if feasible:
        np.testing.assert_allclose(u, P @ v, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(T @ u, tau, atol=1e-9 * np.abs(tau).max() + 1e-6)
    assert np.all(u >= CFG.u_min) and np.all(u <= CFG.u_max)
    np.testing.assert_allclose(achieved, T @ u, rtol=1e-12, atol=1e-6)


@settings(deadline=None, max_examples=60)
@given(taus, st.integers(0, 5), st.sampled_from([None, 3e4, -2e4]))
def test_ci_fixes_u_i_and_matches_bounded_least_squares(tau: np.ndarray, i: int, stall: float | None) -> None:
    res = RECONF.allocate(tau, i, stall)
    u, exact = res.u, res.exact
    fixed = 0.0 if stall is None else stall
    assert abs(u[i] - fixed) < 1e-9
    # reduced problem built here: partner of i free, other pairs equal
    partner = i ^ 1
    cols, lo, hi = [], [], []
    for p in range(3):
        pair = [2 * p, 2 * p + 1]
        if i in pair:
            cols.append(T[:, partner])
            lo.append(CFG.u_min[partner])
            hi.append(CFG.u_max[partner])
        else:
            cols.append(T[:, pair].sum(axis=1))
            lo.append(CFG.u_min[pair].max())
            hi.append(CFG.u_max[pair].min())
    G = np.column_stack(cols)  # noqa: N806
    b = tau - T[:, i] * fixed
    w = np.linalg.solve(G, b)
    if np.all(w >= lo) and np.all(w <= hi):
        assert exact
        np.testing.assert_allclose(T @ u, tau, atol=1e-9 * max(np.abs(tau).max(), 1.0))
    else:
        assert not exact
        S = np.diag([1.0, 1.0, 1 / 76.2])  # noqa: N806
        ref = lsq_linear(S @ G, S @ b, bounds=(lo, hi), method="bvls", tol=1e-12)
        cost = np.sum((S @ (T @ u - tau)) ** 2)
        assert cost <= 2 * ref.cost * (1 + 1e-6) + 1e-6 * np.sum((S @ b) ** 2)


def test_reconfigurator_rejects_bad_input() -> None:
    with pytest.raises(marine.ConfigError, match="stall"):
        RECONF.allocate(np.zeros(3), 0, 1e9)
    with pytest.raises(marine.ConfigError, match="index"):
        RECONF.allocate(np.zeros(3), 9)
    with pytest.raises(marine.ConfigError, match="tau"):
        RECONF.allocate(np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(marine.ConfigError, match="t_bar"):
        fdi.ParityResidual(M, D, np.zeros((3, 5)), 0.5, 0.1)


def test_designed_chain_isolates_the_bow_azimuth() -> None:
    noise = np.array([2e-4, 2e-4, 2e-6])
    n0 = 4000
    u_ff = np.tile([8e4, 8e4, 5e4, 5e4, 5e4, 5e4], (n0, 1))
    nu_ff = simulate(u_ff, np.zeros((n0, 6)), np.zeros(3), noise, 5)
    chain = fdi.design_fdi_chain(M, D, T, nu_ff, u_ff, h=H, f_min=4e4)
    n, k_f = 900, 400
    u = np.tile([8e4, 8e4, 5e4, 5e4, 5e4, 5e4], (n, 1))
    f = np.zeros((n, 6))
    f[k_f:, 4] = -u[k_f:, 4]
    out = chain.run(simulate(u, f, np.zeros(3), noise, 6), u)
    assert not out.detected[:k_f].any()
    assert out.fault[-1] == 4 and out.table_fault[-1] == -1
