"""DTVSC (thesis Sec 4.4, Theorem 1) on ZOH models simulated in numpy; reference filter vs scipy."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.signal import step as ct_step

import marine
from marine import dp

M = np.array([[25.8, 0.0, 0.0], [0.0, 33.8, 1.0], [0.0, 1.0, 2.76]])
D = np.array([[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]])
H = 0.1


def zoh_np(m: np.ndarray, d: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    big = np.zeros((6, 6))
    mi = np.linalg.inv(m)
    big[:3, :3] = -mi @ d * h
    big[:3, 3:] = mi * h
    e = expm(big)
    return e[:3, :3], e[:3, 3:]


def ctl(**kw: object) -> dp.Dtvsc:
    args: dict[str, object] = dict(M=M, D=D, h=H, lambda1=-0.5, lambda2=0.06, lambda_u=0.5, gamma=1e-3)
    args.update(kw)
    return dp.Dtvsc(**args)  # type: ignore[arg-type]


def test_control_model_matches_scipy() -> None:
    f, g0 = dp.control_model(M, D, H)
    f_x, g_x = zoh_np(M, D, H)
    np.testing.assert_allclose(f, f_x, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(g0, g_x, rtol=1e-13, atol=1e-16)


@given(st.floats(-2.5, 2.5), st.floats(-1.5, 1.5))
def test_jury_check_equals_root_location(l1: float, l2: float) -> None:
    rho = np.abs(np.roots([1.0, l1, l2])).max()
    if abs(rho - 1.0) < 1e-6:
        return
    if rho < 1.0:
        ctl(lambda1=l1, lambda2=l2)
    else:
        with pytest.raises(marine.ConfigError, match="lambda"):
            ctl(lambda1=l1, lambda2=l2)


def test_jury_examples_and_lambda_u() -> None:
    ctl(lambda1=0.0, lambda2=0.0)  # deadbeat surface
    ctl(lambda1=-1.0, lambda2=0.25)  # double root 0.5
    with pytest.raises(marine.ConfigError, match=r"lambda1\[0\]"):
        ctl(lambda1=1.5, lambda2=0.4)  # |l1| = 1.5 >= 1.4
    with pytest.raises(marine.ConfigError, match=r"lambda2\[0\]"):
        ctl(lambda1=0.0, lambda2=1.0)
    with pytest.raises(marine.ConfigError, match="lambda_u"):
        ctl(lambda_u=1.0)


def test_dsmec_outside_the_sector_on_a_recorded_run() -> None:
    # true plant: F from a 20 % different damping (DeltaF), nominal G_0, constant input disturbance
    f_hat, g0 = zoh_np(M, D, H)
    f_true, _ = zoh_np(M, 1.2 * D, H)
    b = np.array([3.0, -2.0, 0.4])  # N, N, N m (body)
    steps = 600
    t = np.arange(steps + 1) * H
    nu_star = np.c_[0.2 * np.sin(0.05 * t), 0.1 * np.cos(0.05 * t), 0.01 * np.sin(0.1 * t)]
    nu_max = 0.6
    delta = np.abs(np.diff(nu_star, axis=0)).max(axis=0)
    gamma = np.abs(f_true - f_hat) @ np.full(3, nu_max) + np.abs(g0 @ b) + delta
    c = ctl(gamma=gamma, lambda_u=0.6)
    nu = np.array([0.5, -0.3, 0.05])
    s_hist, tau_n_hist, outside = [], [], []
    for k in range(steps):
        o = c.step(nu, nu_star[k])
        s_hist.append(o.s)
        tau_n_hist.append(o.tau_n)
        outside.append(o.outside)
        nu = f_true @ nu + g0 @ (o.tau + b)
        assert np.abs(nu).max() < nu_max
    s = np.array(s_hist)
    tau_n = np.array(tau_n_hist)
    out = np.array(outside)
    # the theorem's hypothesis |h(k)| < gamma holds on this run (h = s(k+1) - tau_n(k), eq 4.40)
    assert np.all(np.abs(s[1:] - tau_n[:-1]) < gamma)
    # DSMEC (4.28) wherever |s(k)| > gamma
    assert out[:-1].sum() > 5
    assert np.all(np.abs(s[1:][out[:-1]]) < np.abs(s[:-1][out[:-1]]))
    np.testing.assert_array_equal(out, np.abs(s) > gamma)


@pytest.mark.parametrize("mode", ["velocity", "bias"])
def test_integral_action_gives_zero_steady_state_error(mode: str) -> None:
    f, g0 = zoh_np(M, D, H)
    b_ned = np.array([4.0, -3.0, 0.5])
    psi = 0.4
    c, s = np.cos(psi), np.sin(psi)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    if mode == "velocity":
        cc = ctl(integral="velocity", k_i=0.5, gamma=0.5)
    else:
        cc = ctl(integral="bias", gamma=0.5)
    nu_star = np.array([0.1, 0.05, 0.0])
    nu = np.zeros(3)
    for _ in range(3000):
        o = cc.step(nu, nu_star, psi=psi, b_hat=b_ned)
        nu = f @ nu + g0 @ (o.tau + rot.T @ b_ned)
    np.testing.assert_allclose(nu, nu_star, atol=1e-9)
    if mode == "bias":
        np.testing.assert_allclose(o.tau_i, -g0 @ rot.T @ b_ned, rtol=1e-12)


def test_nominal_equivalent_control_is_deadbeat_on_the_surface() -> None:
    # nominal plant, no disturbance, constant nu*: s(k+1) = tau_n(k) exactly (eq 4.40 with h = 0)
    f, g0 = zoh_np(M, D, H)
    c = ctl(gamma=0.0, lambda_u=0.3)
    nu = np.array([0.4, -0.2, 0.03])
    nu_star = np.array([0.1, 0.0, 0.0])
    prev = None
    for _ in range(30):
        o = c.step(nu, nu_star)
        if prev is not None:
            np.testing.assert_allclose(o.s, prev, atol=1e-13)
        prev = o.tau_n
        nu = f @ nu + g0 @ o.tau


def test_reference_filter_is_the_third_order_model() -> None:
    w, z = 0.2, 0.9
    rf = dp.ReferenceFilter(w, z, H)
    r = np.array([10.0, 5.0, 0.3])
    ref = rf.run(np.tile(r, (500, 1)))
    eta_d, v_d = ref.eta_d, ref.eta_d_dot
    t = np.arange(0, 501) * H
    _, y = ct_step(([w**3], [1.0, (2 * z + 1) * w, (2 * z + 1) * w**2, w**3]), T=t)
    _, yd = ct_step(([w**3, 0.0], [1.0, (2 * z + 1) * w, (2 * z + 1) * w**2, w**3]), T=t)
    y, yd = y[1:], yd[1:]
    for j in range(3):
        np.testing.assert_allclose(eta_d[:, j], r[j] * y, atol=1e-9 * abs(r[j]) + 1e-12)
        np.testing.assert_allclose(v_d[:, j], r[j] * yd, atol=1e-9 * abs(r[j]) + 1e-12)
    rf2 = dp.ReferenceFilter(w, z, H, v_max=0.05)
    v2 = rf2.run(np.tile(r, (500, 1))).eta_d_dot
    assert np.abs(v2).max() <= 0.05 + 1e-15


def test_reference_filter_turns_the_short_way() -> None:
    rf = dp.ReferenceFilter(0.5, 1.0, H, eta0=(0.0, 0.0, np.pi - 0.1))
    eta_d = rf.run(np.tile([0.0, 0.0, -np.pi + 0.1], (400, 1))).eta_d
    assert eta_d[-1, 2] == pytest.approx(np.pi + 0.1, abs=1e-6)


@given(st.lists(st.floats(-5, 5), min_size=12, max_size=12))
def test_velocity_reference_formula(v: list[float]) -> None:
    a = np.array(v)
    eta, eta_d, eta_d_dot, kp = a[:3], a[3:6], a[6:9], np.abs(a[9:12])
    e = eta_d - eta
    e[2] = np.angle(np.exp(1j * e[2]))
    c, s = np.cos(eta[2]), np.sin(eta[2])
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    np.testing.assert_allclose(
        dp.velocity_reference(eta, eta_d, eta_d_dot, kp), rot.T @ (eta_d_dot + kp * e), atol=1e-12
    )


@pytest.mark.parametrize(("h", "w_v", "z"), [(0.1, 1.0, 0.0), (0.1, 0.5, 0.3), (0.5, 1.0, 0.2)])
def test_design_gains_place_the_closed_loop_poles(h: float, w_v: float, z: float) -> None:
    """Nominal 1-DOF loop of eqs (4.23), (4.26), (4.29)-(4.31a) written in numpy (surge of M, D,
    nu* = 0, gamma = 0): its eigenvalues are {exp(-w_v h), z, z} (design_gains' claim)."""
    from marine import _core

    g = _core.control.dtvsc_design_gains(h, np.full(3, w_v), np.full(3, z), np.full(3, 0.02))
    l1, l2, lu, ki = g.lambda1, g.lambda2, g.lambda_u, g.k_i
    assert ki[0] == pytest.approx(0.02 * h, rel=1e-15)
    m, d = M[0, 0], D[0, 0]
    f = np.exp(-d / m * h)
    # state [nu(k), e(k-1), e(k-2)]; tau_bar = -f nu - l1 e - l2 e1 + lu (e + l1 e1 + l2 e2)
    k = np.array([-f - l1[0] + lu[0], -l2[0] + lu[0] * l1[0], lu[0] * l2[0]])
    a = np.zeros((3, 3))
    a[0] = np.array([f, 0.0, 0.0]) + k
    a[1, 0] = 1.0
    a[2, 1] = 1.0
    ev = np.sort_complex(np.linalg.eigvals(a))
    want = np.sort_complex(np.array([np.exp(-w_v * h), z, z], dtype=complex))
    # a double root is found to ~sqrt(machine eps)
    np.testing.assert_allclose(ev, want, atol=1e-7)
    with pytest.raises(marine.ConfigError, match="surface_root"):
        _core.control.dtvsc_design_gains(h, np.full(3, w_v), np.full(3, 1.0), np.zeros(3))
