"""PID DP baseline: pole placement (closed-loop eigenvalues), control law formula, bias rejection."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from marine import dp

M = np.array([[25.8, 0.0, 0.0], [0.0, 33.8, 1.0], [0.0, 1.0, 2.76]])
D = np.array([[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]])


def rot(psi: float) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def test_pole_placement_closed_loop_eigenvalues() -> None:
    wn = np.array([0.1, 0.12, 0.15])
    zeta = np.array([0.8, 0.9, 1.0])
    ratio = 0.1
    g = dp.pid_pole_placement(M, D, wn, zeta, ratio)
    kp, kd, ki = g.kp, g.kd, g.ki
    # linearised closed loop at psi = 0: z' = e, e' = nu, M nu' = -D nu - Kp e - Kd nu - Ki z
    mi = np.linalg.inv(M)
    a = np.block(
        [
            [np.zeros((3, 3)), np.eye(3), np.zeros((3, 3))],
            [np.zeros((3, 3)), np.zeros((3, 3)), np.eye(3)],
            [-mi @ ki, -mi @ kp, -mi @ (D + kd)],
        ]
    )
    got = np.sort_complex(np.linalg.eigvals(a))
    want = []
    for w, z in zip(wn, zeta, strict=True):
        want += list(np.roots(np.polymul([1.0, 2 * z * w, w**2], [1.0, ratio * w])))
    np.testing.assert_allclose(got, np.sort_complex(np.array(want)), atol=1e-6)


@given(st.lists(st.floats(-3, 3), min_size=15, max_size=15))
def test_pid_law_formula(v: list[float]) -> None:
    a = np.array(v)
    eta, nu, eta_d, eta_d_dot, w = a[:3], a[3:6], a[6:9], a[9:12], a[12:15]
    g = dp.pid_pole_placement(M, D, 0.1, 0.9, 0.1)
    kp, kd, ki = g.kp, g.kd, g.ki
    pid = dp.Pid(kp, ki, kd, h=0.1, form="ned")
    e = eta - eta_d
    e[2] = np.angle(np.exp(1j * e[2]))
    r = rot(eta[2])
    tau1 = pid.step(eta, nu, eta_d, eta_d_dot, w)
    np.testing.assert_allclose(tau1, -(kp @ r.T @ e + kd @ r.T @ (r @ nu - eta_d_dot)) - w, atol=1e-10)
    tau2 = pid.step(eta, nu, eta_d, eta_d_dot)
    np.testing.assert_allclose(
        tau2, -(kp @ r.T @ e + kd @ r.T @ (r @ nu - eta_d_dot) + ki @ r.T @ (0.1 * e)), atol=1e-10
    )


def test_pid_rejects_constant_bias() -> None:
    h = 0.1
    pid = dp.Pid.pole_placement(M, D, 0.3, 1.0, h=h, integral_ratio=0.2)
    b_ned = np.array([2.0, -1.0, 0.05])
    eta_d = np.array([2.0, 1.0, 0.3])
    x = np.zeros(6)

    def f(x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        r = rot(x[2])
        return np.r_[r @ x[3:], np.linalg.solve(M, tau + r.T @ b_ned - D @ x[3:])]

    for _ in range(6000):
        tau = pid.step(x[:3], x[3:], eta_d)
        k1 = f(x, tau)
        k2 = f(x + h / 2 * k1, tau)
        k3 = f(x + h / 2 * k2, tau)
        k4 = f(x + h * k3, tau)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(x[:3], eta_d, atol=1e-6)
