"""Thrust allocation (thesis Sec 4.6, Ch. 5) checked against numpy re-implementations and closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import cont2discrete

import marine
from marine import dp

LX = np.array([-0.789, -0.789, 0.636])
LY = np.array([-0.11, 0.11, 0.0])
FMAX = np.array([21.9, 21.9, 10.0])


def np_t(alpha: np.ndarray) -> np.ndarray:
    """Eq (5.1): column i = [cos a; sin a; lx sin a - ly cos a]."""
    c, s = np.cos(alpha), np.sin(alpha)
    return np.vstack([c, s, LX * s - LY * c])


def np_a() -> np.ndarray:
    a = np.zeros((3, 6))
    a[0, 0::2] = 1.0
    a[1, 1::2] = 1.0
    a[2, 0::2] = -LY
    a[2, 1::2] = LX
    return a


def np_dls(t: np.ndarray, tau: np.ndarray, lam: float) -> np.ndarray:
    return t.T @ np.linalg.solve(t @ t.T + lam**2 * np.eye(3), tau)


@given(st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3))
def test_t_equals_a_b_and_eq_5_1(alpha: list[float]) -> None:
    a = np.array(alpha)
    b = np.zeros((6, 3))
    b[0::2, :] = np.diag(np.cos(a))
    b[1::2, :] = np.diag(np.sin(a))
    np.testing.assert_allclose(dp.t_matrix(LX, LY, a), np_t(a), atol=1e-15)
    np.testing.assert_allclose(dp.a_matrix(LX, LY) @ b, np_t(a), atol=1e-15)
    np.testing.assert_allclose(dp.a_matrix(LX, LY), np_a(), atol=0)


def test_static_reference_values_of_the_spec() -> None:
    alloc = dp.StaticAllocator(LX, LY, FMAX, 0.1)
    r = alloc.step([5.0, 2.0, 1.0])
    np.testing.assert_allclose(np.degrees(r.alpha), [3.360, 3.926, 47.028], atol=5e-4)
    np.testing.assert_allclose(r.f, [1.7997, 1.5403, 2.4451], atol=5e-5)
    np.testing.assert_allclose(np_t(r.alpha) @ r.f, [5.0, 2.0, 1.0], atol=1e-12)
    assert not r.saturated.any() and r.scale == 1.0


@given(st.lists(st.floats(-8.0, 8.0), min_size=3, max_size=3))
def test_static_is_min_norm_extended_thrust(tau: list[float]) -> None:
    t = np.linalg.pinv(np_a()) @ np.array(tau)
    alloc = dp.StaticAllocator(LX, LY, FMAX * 100, 0.1)
    r = alloc.step(tau)
    np.testing.assert_allclose(r.f, np.hypot(t[0::2], t[1::2]), atol=1e-12)
    np.testing.assert_allclose(np_t(r.alpha) @ r.f, tau, atol=1e-9)


def test_saturation_scales_uniformly_and_reports() -> None:
    tau = np.array([80.0, 10.0, 3.0])
    t = np.linalg.pinv(np_a()) @ tau
    f_raw = np.hypot(t[0::2], t[1::2])
    c = np.min(FMAX / f_raw)
    r = dp.StaticAllocator(LX, LY, FMAX, 0.1).step(tau)
    assert c < 1.0
    np.testing.assert_allclose(r.scale, c, rtol=1e-14)
    np.testing.assert_array_equal(r.saturated, f_raw > FMAX)
    assert np.all(r.f <= FMAX * (1 + 1e-15))
    np.testing.assert_allclose(r.tau_achieved, c * tau, rtol=1e-12)
    np.testing.assert_allclose(r.slack, (1 - c) * tau, rtol=1e-10)


def test_low_pass_filter_step_response_is_first_order() -> None:
    h, tc = 0.1, 10.0
    alloc = dp.StaticAllocator(LX, LY, FMAX, h, lp_time_constant=[tc, tc, tc])
    tau = np.array([5.0, 2.0, 1.0])
    run = alloc.run(np.tile(tau, (200, 1)))
    k = np.arange(1, 201)[:, None]
    np.testing.assert_allclose(run.tau_achieved, (1 - np.exp(-k * h / tc)) * tau, atol=1e-12)


def test_dls_reference_values_of_the_spec() -> None:
    t = np_t(np.radians([0.0, 0.0, 90.0]))
    tau = np.array([5.0, 2.0, 1.0])
    for lam, want in [(0.0, [1.2636, 3.7364, 2.0]), (0.1, [1.7407, 3.2344, 1.9374]), (1.0, [1.6993, 1.6340, 1.0944])]:
        np.testing.assert_allclose(dp.dls(t, tau, lam), want, atol=5e-5)


@given(
    st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3),
    st.lists(st.floats(-10, 10), min_size=3, max_size=3),
    st.floats(0.01, 2.0),
)
def test_dls_matches_formula(alpha: list[float], tau: list[float], lam: float) -> None:
    t = np_t(np.array(alpha))
    np.testing.assert_allclose(dp.dls(t, tau, lam), np_dls(t, np.array(tau), lam), rtol=1e-9, atol=1e-9)


def test_dls_continuous_through_singular_configuration() -> None:
    # alpha = [0, 0, theta]: all parallel (rank 2) at theta = 0
    thetas = np.linspace(-0.01, 0.01, 2001)
    tau = np.array([5.0, 2.0, 1.0])
    f = np.array([dp.dls(np_t(np.array([0.0, 0.0, th])), tau, 0.1) for th in thetas])
    slope = np.abs(np.diff(f, axis=0)).max() / (thetas[1] - thetas[0])
    # Lipschitz in theta with a constant of order |tau| / lambda^2 (= 548 here): no jump at theta = 0
    assert slope < np.linalg.norm(tau) / 0.1**2
    np.testing.assert_allclose(f[1000], np_dls(np_t(np.zeros(3)), tau, 0.1), atol=1e-12)
    with pytest.raises(marine.NumericalError):
        dp.dls(np_t(np.zeros(3)), tau, 0.0)
    # without damping the solution blows up approaching the singularity
    f0 = dp.dls(np_t(np.array([0.0, 0.0, 1e-4])), tau, 0.0)
    assert np.abs(f0).max() > 1e3


def test_dynamic_allocation_matches_published_equations() -> None:
    h = 0.1
    wn, zeta = 0.63, 1.0
    alloc = dp.DynamicAllocator(LX, LY, FMAX * 10, h, dls_lambda=0.1, jacobian_lambda=0.1)
    np.testing.assert_allclose(alloc.hp_gains, 2 * zeta * wn, rtol=1e-15)
    k_gain = 2 * zeta * wn
    ad, bd, _, _, _ = cont2discrete(
        (np.array([[0, 1], [-(wn**2), -2 * zeta * wn]]), np.array([[0], [1]]), np.eye(2), np.zeros((2, 1))), h, "zoh"
    )
    a_lp = np.exp(-h / 10.0)
    rng = np.random.default_rng(7)
    taus = rng.normal(0, 3, (60, 3))
    z = np.zeros((3, 2))
    tau_bar = np.zeros(3)
    alpha_prev = np.zeros(3)
    for tau in taus:
        r = alloc.step(tau)
        tau_bar = a_lp * tau_bar + (1 - a_lp) * tau
        t = np.linalg.pinv(np_a()) @ tau_bar
        f_bar = np.hypot(t[0::2], t[1::2])
        alpha_bar = np.where(f_bar > 0, np.arctan2(t[1::2], t[0::2]), alpha_prev)
        alpha_prev = alpha_bar
        dtau = np.zeros(3)
        for i in range(3):
            z[i] = ad @ z[i] + bd[:, 0] * tau[i]
            dtau[i] = k_gain * z[i, 1]
        c, s = np.cos(alpha_bar), np.sin(alpha_bar)
        jac = np.hstack([np.vstack([-s * f_bar, c * f_bar, (LX * c + LY * s) * f_bar]), np_t(alpha_bar)])
        dx = np_dls(jac, dtau, 0.1)
        alpha_c = np.angle(np.exp(1j * (alpha_bar + dx[:3])))
        f_c = np_dls(np_t(alpha_c), tau, 0.1)
        np.testing.assert_allclose(r.alpha, alpha_c, atol=1e-10)
        np.testing.assert_allclose(r.f, f_c, atol=1e-9)
        np.testing.assert_allclose(r.tau_achieved, np_t(r.alpha) @ r.f, atol=1e-12)


def qp(**kw: object) -> dp.QpAllocator:
    return dp.QpAllocator(LX, LY, FMAX, 0.1, **kw)  # type: ignore[arg-type]


@settings(max_examples=40)
@given(st.lists(st.floats(-5.0, 5.0), min_size=2, max_size=2), st.floats(-1.5, 1.5))
def test_qp_meets_feasible_demand(xy: list[float], n: float) -> None:
    tau = np.array([xy[0], xy[1], n])
    r = qp().allocate(tau)
    np.testing.assert_allclose(np_t(r.alpha) @ r.f, tau, atol=1e-9)
    assert np.all(r.f <= FMAX)


def test_qp_infeasible_gives_least_squares_slack() -> None:
    # the most surge force: all three forward, zero yaw moment (symmetric aft pair, bow on centre line)
    r = qp().allocate([100.0, 0.0, 0.0])
    np.testing.assert_allclose(r.tau_achieved, [FMAX.sum(), 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(r.slack, [100.0 - FMAX.sum(), 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(r.f, FMAX, rtol=1e-7)
    assert r.saturated.all()


@settings(max_examples=15)
@given(st.integers(0, 2**31 - 1))
def test_qp_rate_limits_and_thrust_limits_never_violated(seed: int) -> None:
    rate = np.array([0.3, 0.3, 0.5])
    alloc = qp(rate_max=rate, w_change=0.1)
    rng = np.random.default_rng(seed)
    taus = rng.normal(0, 1, (80, 3)) * np.array([20.0, 15.0, 5.0])
    run = alloc.run(taus)
    alpha = np.vstack([np.zeros(3), run.alpha])
    d = np.angle(np.exp(1j * np.diff(alpha, axis=0)))
    assert np.all(np.abs(d) <= rate * 0.1 + 1e-12)
    assert np.all(run.f <= FMAX + 1e-12)
    np.testing.assert_allclose(run.tau_achieved + run.slack, taus, atol=1e-9)


@settings(max_examples=15)
@given(st.integers(0, 2**31 - 1))
def test_qp_forbidden_sectors_never_entered(seed: int) -> None:
    lo, hi = np.pi / 2 - 0.4, np.pi / 2 + 0.4  # bow thruster may not point to starboard
    fb = [[(2.8, -2.8)], [], [(lo, hi)]]  # thruster 1: no thrust backwards (arc through pi)
    alloc = qp(forbidden=fb, rate_max=np.array([1.0, 1.0, 1.0]))
    rng = np.random.default_rng(seed)
    run = alloc.run(rng.normal(0, 1, (80, 3)) * np.array([10.0, 10.0, 3.0]))
    a3 = run.alpha[:, 2]
    assert not np.any((a3 > lo + 1e-9) & (a3 < hi - 1e-9))
    a1 = run.alpha[:, 0]
    assert not np.any(np.abs(a1) > 2.8 + 1e-9)


def test_qp_feasible_demand_is_the_weighted_minimum_norm_allocation() -> None:
    # no circle active: the QP optimum is t = F^2 A^T (A F^2 A^T)^-1 tau (weights 1 / f_max^2)
    f2 = np.diag(np.repeat(FMAX**2, 2))
    a = np_a()
    for tau in ([5.0, 2.0, 1.0], [-3.0, 4.0, -2.0]):
        r = qp().allocate(tau)
        t = (f2 @ a.T @ np.linalg.solve(a @ f2 @ a.T, np.asarray(tau))).reshape(3, 2)
        np.testing.assert_allclose(r.f, np.hypot(t[:, 0], t[:, 1]), atol=1e-8)
        np.testing.assert_allclose(np.angle(np.exp(1j * (r.alpha - np.arctan2(t[:, 1], t[:, 0])))), 0.0, atol=1e-8)


# supply vessel, Table 4.1 layout (fdi::config): positions (m), angles (rad), limits (N)
SUP_X = np.array([-33.0, -33.0, 32.0, -30.0, 24.0, -26.0])
SUP_Y = np.array([-5.0, 5.0, 0.0, 0.0, 0.0, 0.0])
SUP_A = np.radians([0.0, 0.0, 90.0, 90.0, 45.0, -45.0])
SUP_LO = np.array([-250e3, -250e3, -150e3, -150e3, -200e3, -200e3])
SUP_HI = np.array([400e3, 400e3, 150e3, 150e3, 200e3, 200e3])
SUP_T = np.vstack([np.cos(SUP_A), np.sin(SUP_A), SUP_X * np.sin(SUP_A) - SUP_Y * np.cos(SUP_A)])  # eq (4.6)


def test_fixed_qp_matches_scipy_and_the_pair_solve() -> None:
    from scipy.optimize import minimize

    c = np.maximum(np.abs(SUP_LO), np.abs(SUP_HI))
    for tau in (np.array([9e5, 1e5, 2e6]), np.array([3e5, 2.5e5, -4e6])):
        r = dp.FixedQpAllocator(SUP_T, SUP_LO, SUP_HI, 0.1).allocate(tau)
        # same objective (normalised thrust, unit weights), T u = tau, box; SLSQP
        ref = minimize(
            lambda v: 0.5 * float(v @ v),
            np.zeros(6),
            jac=lambda v: v,
            constraints=[
                {
                    "type": "eq",
                    "fun": lambda v, tau=tau: (SUP_T @ (v * c) - tau) / 1e5,
                    "jac": lambda v: SUP_T * c / 1e5,
                }
            ],
            bounds=list(zip(SUP_LO / c, SUP_HI / c, strict=True)),
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 500},
        )
        assert ref.success
        np.testing.assert_allclose(r.u, ref.x * c, atol=1e-6 * c.max())
        sigma = np.abs(SUP_T) @ c  # per-DOF capacity
        assert np.all(np.abs(SUP_T @ r.u - tau) <= 1e-9 * sigma), SUP_T @ r.u - tau
        assert np.all(r.u >= SUP_LO) and np.all(r.u <= SUP_HI)
    # the first demand saturates both main propellers (upper limit), a box-active case
    assert dp.FixedQpAllocator(SUP_T, SUP_LO, SUP_HI, 0.1).allocate([9e5, 1e5, 2e6]).at_limit[:2].all()
    # pairs (eq 4.7): the unique solution of (T_bar P) v = tau
    pairs = [(0, 1), (2, 3), (4, 5)]
    p = np.zeros((6, 3))
    for k, (i, j) in enumerate(pairs):
        p[i, k] = p[j, k] = 1.0
    tau = np.array([2e5, 5e4, 1e6])
    alloc = dp.FixedQpAllocator(SUP_T, SUP_LO, SUP_HI, 0.1, pairs=pairs)
    assert alloc.n_groups == 3
    np.testing.assert_allclose(alloc.allocate(tau).u, p @ np.linalg.solve(SUP_T @ p, tau), atol=1e-9 * c.max())
    with pytest.raises(marine.ConfigError, match="u_min"):
        dp.FixedQpAllocator(SUP_T, SUP_HI, SUP_LO, 0.1)


def test_qp_errors() -> None:
    with pytest.raises(marine.ConfigError, match="alpha0"):
        qp(forbidden=[[], [], [(-0.5, 0.5)]])
    with pytest.raises(marine.ConfigError, match="f_max"):
        dp.QpAllocator(LX, LY, [1.0, -1.0, 1.0], 0.1)
    with pytest.raises(marine.SolverError, match="MaxIterations"):
        qp(max_iter=1, solver="clarabel").allocate([5.0, 2.0, 1.0])
    with pytest.raises(marine.ConfigError, match="alloc.qp.solver"):
        qp(solver="simplex")
    with pytest.raises(marine.ConfigError, match="tol_gap"):
        qp(tol_gap=0.0)
    # a solve within the iteration limit needs no backup solver
    q = qp()
    q.allocate([5.0, 2.0, 1.0])
    fb = q.fallback_use()
    assert (fb.last_step, fb.steps) == (False, 0)
    with pytest.raises(marine.ConfigError):
        dp.StaticAllocator(LX, LY[:2], FMAX, 0.1)


@pytest.mark.parametrize("kind", ["static", "dynamic", "qp", "fixed_qp"])
def test_every_allocator_run_names_a_bad_tau_table(kind: str) -> None:
    """The four allocators' `run` share one `tau` reader: shape (steps, 3), finite entries."""
    alloc = {
        "static": lambda: dp.StaticAllocator(LX, LY, FMAX, 0.1),
        "dynamic": lambda: dp.DynamicAllocator(LX, LY, FMAX, 0.1),
        "qp": lambda: dp.QpAllocator(LX, LY, FMAX, 0.1),
        "fixed_qp": lambda: dp.FixedQpAllocator(SUP_T, SUP_LO, SUP_HI, 0.1),
    }[kind]()
    with pytest.raises(marine.ConfigError, match=r"^tau: expected shape \(steps, 3\), got shape \(4, 2\)"):
        alloc.run(np.zeros((4, 2)))
    with pytest.raises(marine.ConfigError, match=r"^tau\[1, 2\]: expected a finite number, got inf"):
        alloc.run(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, np.inf]]))
    # a valid table gives one allocation per row; zero demand is met by zero force
    achieved = alloc.run(np.zeros((5, 3))).tau_achieved
    assert achieved.shape == (5, 3)
    np.testing.assert_allclose(achieved, 0.0, atol=1e-9)
