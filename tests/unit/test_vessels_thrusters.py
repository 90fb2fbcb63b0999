"""Thrusters: configuration matrix, first-order dynamics, limits (hypothesis), faults."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import marine
from marine.vessels import Thrusters, configuration_matrix, thrusters_for


def test_configuration_matrix_columns() -> None:
    a = np.array([0.0, np.pi / 2, 0.3])
    lx = np.array([-33.0, 32.0, 24.0])
    ly = np.array([-5.0, 0.0, 1.0])
    T = configuration_matrix(a, lx, ly)
    expected = np.vstack([np.cos(a), np.sin(a), lx * np.sin(a) - ly * np.cos(a)])
    np.testing.assert_allclose(T, expected, rtol=1e-15)
    # yaw moment of a point force: N = x F_y - y F_x
    f = np.array([1.0, 2.0, 3.0])
    fx, fy = np.cos(a) * f, np.sin(a) * f
    np.testing.assert_allclose((T @ f)[2], np.sum(lx * fy - ly * fx), rtol=1e-14)


def test_supply_layout_matches_table_4_1_structure() -> None:
    th = thrusters_for("supply", np.deg2rad([30.0, -60.0]))
    T = th.configuration_matrix()
    # eq (4.6): rows [1 1 0 0 cos a5 cos a6; 0 0 1 1 sin a5 sin a6; l1 .. l6 sin a]
    np.testing.assert_allclose(T[0, :4], [1, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(T[1, :4], [0, 0, 1, 1], atol=1e-15)
    np.testing.assert_allclose(
        T[:2, 4:], [[np.cos(np.pi / 6), np.cos(-np.pi / 3)], [0.5, np.sin(-np.pi / 3)]], atol=1e-15
    )
    assert len(th) == 6
    s = th.specs()
    assert s["kind"] == ["main", "main", "tunnel", "tunnel", "azimuth", "azimuth"]


def test_first_order_thrust_response() -> None:
    th = Thrusters.from_lists(["m"], ["main"], [0.0], [0.0], [-1e3], [2e3], [4.0], [0.0], [0.0], [0.0], [0.0])
    n, dt = 500, 0.02
    run = th.run_commands(0.0, dt, np.full((n, 1), 1e3), np.zeros((n, 1)))
    u, fe = run.thrust, run.thrust_delivered
    t = dt * np.arange(1, n + 1)
    np.testing.assert_allclose(u[:, 0], 1e3 * (1 - np.exp(-t / 4.0)), rtol=1e-12)
    np.testing.assert_array_equal(fe, u)


@given(
    f_cmd=arrays(np.float64, (60, 3), elements=st.floats(-100.0, 100.0)),
    a_cmd=arrays(np.float64, (60, 3), elements=st.floats(-10.0, 10.0)),
    tc=st.floats(0.0, 2.0),
    rate=st.floats(0.01, 2.0),
)
def test_limits_and_rates_never_exceeded(f_cmd: np.ndarray, a_cmd: np.ndarray, tc: float, rate: float) -> None:
    dt = 0.1
    th = Thrusters.from_lists(
        ["a", "b", "c"],
        ["azimuth", "azimuth", "tunnel"],
        [-1.0, -1.0, 1.0],
        [-0.1, 0.1, 0.0],
        [0.0, -5.0, -20.0],
        [21.9, 10.0, 30.0],
        [tc, tc, tc],
        [0.0, 0.5, np.pi / 2],
        [-np.pi, -1.0, np.pi / 2],
        [np.pi, 1.0, np.pi / 2],
        [rate, rate, 0.0],
    )
    run = th.run_commands(0.0, dt, f_cmd, a_cmd)
    u, fe, al = run.thrust, run.thrust_delivered, run.alpha
    lo, hi = np.array([0.0, -5.0, -20.0]), np.array([21.9, 10.0, 30.0])
    assert np.all(u >= lo) and np.all(u <= hi)
    assert np.all(fe >= lo) and np.all(fe <= hi)
    prev = np.vstack([[0.0, 0.5, np.pi / 2], al[:-1]])
    dalpha = np.angle(np.exp(1j * (al - prev)))
    assert np.all(np.abs(dalpha[:, :2]) <= rate * dt * (1 + 1e-12) + 1e-15)
    assert np.all(al[:, 1] >= -1.0) and np.all(al[:, 1] <= 1.0)
    np.testing.assert_array_equal(al[:, 2], np.pi / 2)


@given(
    target=st.integers(0, 5),
    kind=st.sampled_from(["loss", "stall", "stall_as_is", "effectiveness"]),
    value=st.floats(0.0, 1.0),
    t_start=st.floats(0.0, 5.0),
)
def test_fault_changes_exactly_the_target(target: int, kind: str, value: float, t_start: float) -> None:
    rng = np.random.default_rng(0)
    cmd = rng.uniform(-1e5, 2e5, (100, 6))
    ang = np.zeros((100, 6))
    healthy = thrusters_for("supply")
    faulty = thrusters_for("supply")
    if kind == "stall":
        faulty.add_fault(target, "stall", t_start, value=value * 1e5)
    elif kind == "stall_as_is":
        faulty.add_fault(target, "stall", t_start)
    elif kind == "effectiveness":
        faulty.add_fault(target, "effectiveness", t_start, value=value)
    else:
        faulty.add_fault(target, "loss", t_start)
    rh, rf = healthy.run_commands(0.0, 0.1, cmd, ang), faulty.run_commands(0.0, 0.1, cmd, ang)
    uh, fh, uf, ff = rh.thrust, rh.thrust_delivered, rf.thrust, rf.thrust_delivered
    np.testing.assert_array_equal(uh, uf)  # the fault is additive: u is unchanged (eq 4.8)
    others = [i for i in range(6) if i != target]
    np.testing.assert_array_equal(fh[:, others], ff[:, others])
    t = 0.1 * np.arange(1, 101)
    on = t >= t_start
    if kind == "loss":
        np.testing.assert_array_equal(ff[on, target], 0.0)
    elif kind == "stall":
        np.testing.assert_array_equal(ff[on, target], value * 1e5)
    elif kind == "stall_as_is" and on.any():
        k0 = int(np.argmax(on))
        np.testing.assert_array_equal(ff[on, target], uh[k0, target])
    elif kind == "effectiveness":
        np.testing.assert_array_equal(ff[on, target], value * uh[on, target])
    np.testing.assert_array_equal(ff[~on, target], fh[~on, target])


def test_bad_thrusters_raise_config_error() -> None:
    with pytest.raises(marine.ConfigError, match=r"thrusters\[0\]\.f_max"):
        Thrusters.from_lists(["m"], ["main"], [0.0], [0.0], [1.0], [1.0], [1.0], [0.0], [0.0], [0.0], [0.0])
    with pytest.raises(marine.ConfigError, match=r"thrusters\[0\]\.kind"):
        Thrusters.from_lists(["m"], ["jet"], [0.0], [0.0], [0.0], [1.0], [1.0], [0.0], [0.0], [0.0], [0.0])
    with pytest.raises(marine.ConfigError, match="l_y"):
        Thrusters.from_lists(["m"], ["main"], [0.0], [], [0.0], [1.0], [1.0], [0.0], [0.0], [0.0], [0.0])
    th = thrusters_for("cybership3")
    with pytest.raises(marine.ConfigError, match=r"faults\[0\]\.thruster"):
        th.add_fault(3, "loss", 0.0)
    with pytest.raises(marine.ConfigError, match=r"faults\[0\]\.value"):
        th.add_fault(0, "effectiveness", 0.0, value=1.5)
    with pytest.raises(marine.ConfigError, match="fault.kind"):
        th.add_fault(0, "explode", 0.0)
