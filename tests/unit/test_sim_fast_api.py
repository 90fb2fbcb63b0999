"""Single-step and batch stepping, channel selection, the reused controller views, the external
load ``tau_ext`` and the public batch API (issue 21; issue 19 section 3 items 5 and 8)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import marine
from marine.sim import BasicEnvironment, Pid, Vessel3, VesselBatch, simulate, simulate_batch
from marine.vessels import supply, thrusters_for


def _numpy_rk4(v: Vessel3, x: np.ndarray, tau: np.ndarray, h: float, vc: np.ndarray) -> np.ndarray:
    k1 = v.state_dot(x, tau, vc)
    k2 = v.state_dot(x + 0.5 * h * k1, tau, vc)
    k3 = v.state_dot(x + 0.5 * h * k2, tau, vc)
    k4 = v.state_dot(x + h * k3, tau, vc)
    out: np.ndarray = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return out


@pytest.mark.parametrize("name", ["supply", "osv", "cybership3"])
def test_rk4_step_is_the_classical_rk4_of_state_dot(name: str) -> None:
    v = Vessel3.builtin(name)
    rng = np.random.default_rng(3)
    scale = 1e5 if name != "cybership3" else 1.0
    for _ in range(20):
        x = np.concatenate([rng.normal(0, 5, 2), rng.uniform(-4, 4, 1), rng.normal(0, 0.5, 2), rng.normal(0, 0.02, 1)])
        tau = rng.normal(0, scale, 3)
        vc = rng.normal(0, 0.3, 2)
        got = v.rk4_step(x, tau, 0.1, vc)
        ref = _numpy_rk4(v, x, tau, 0.1, vc)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_rk4_step_is_fourth_order() -> None:
    # global error of 1/h steps over 1 s against a 1e-3 s reference falls 2^4 per halving of h
    v = supply()
    x0 = np.array([0.0, 0.0, 0.2, 2.0, 0.5, 0.05])
    tau = np.array([3e5, -2e5, 4e6])

    def integrate(h: float) -> np.ndarray:
        x = x0.copy()
        for _ in range(round(20.0 / h)):
            x = v.rk4_step(x, tau, h)
        return x

    ref = integrate(0.01)
    e1 = np.abs(integrate(1.0) - ref).max()
    e2 = np.abs(integrate(0.5) - ref).max()
    assert 13.0 < e1 / e2 < 19.0, e1 / e2


def test_rk4_step_errors_name_the_argument() -> None:
    v = supply()
    with pytest.raises(marine.ConfigError, match=r"^x"):
        v.rk4_step(np.zeros(5), np.zeros(3), 0.1)
    with pytest.raises(marine.ConfigError, match=r"tau\[1\]"):
        v.rk4_step(np.zeros(6), np.array([0.0, np.nan, 0.0]), 0.1)
    with pytest.raises(marine.ConfigError, match="h"):
        v.rk4_step(np.zeros(6), np.zeros(3), -0.1)


def test_vessel_batch_equals_single_steps_and_checks_inputs() -> None:
    v = supply()
    rng = np.random.default_rng(1)
    n = 7
    x = np.ascontiguousarray(
        np.column_stack([rng.normal(0, 5, (n, 2)), rng.uniform(-3, 3, n), rng.normal(0, 0.3, (n, 3))])
    )
    tau = rng.normal(0, 1e5, (n, 3))
    vc = rng.normal(0, 0.3, (n, 2))
    b = VesselBatch(v, n)
    assert b.n == n
    want = np.array([v.rk4_step(x[i], tau[i], 0.2, vc[i]) for i in range(n)])
    b.step(x, tau, 0.2, vc)
    np.testing.assert_array_equal(x, want)
    with pytest.raises(marine.ConfigError, match=r"tau"):
        b.step(x, tau[:3], 0.2)
    with pytest.raises(marine.ConfigError, match=r"x"):
        b.step(np.zeros((n, 6), dtype=np.float32), tau, 0.2)
    bad = tau.copy()
    bad[4, 2] = np.inf
    with pytest.raises(marine.ConfigError, match=r"tau\[4, 2\]"):
        b.step(x, bad, 0.2)
    x[2, 3] = 1e307  # damping load overflows within the step
    before = x.copy()
    with pytest.raises(marine.NumericalError, match="vessel 2"):
        b.step(x, tau, 0.2)
    np.testing.assert_array_equal(x, before)  # nothing written on failure
    with pytest.raises(marine.ConfigError, match="n"):
        VesselBatch(v, 0)


def _pid_case(**kw: Any) -> marine.sim.SimResult:
    v = supply()
    env = BasicEnvironment(current_speed=0.3, bias_mean=[5e4, -3e4, 1e6], bias_noise=[300.0, 300.0, 3e3])
    ctrl = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    return simulate(v, thrusters_for("supply"), ctrl, env, dt=0.1, control_dt=0.5, duration=200.0, seed=2, **kw)


def test_channel_selection_equals_the_full_run() -> None:
    full = _pid_case()
    sel = _pid_case(channels=["east", "t", "tau_env_n"])
    assert sel.names == ("east", "t", "tau_env_n")
    assert sel.data.shape == (full.data.shape[0], 3)
    for k in sel.names:
        np.testing.assert_array_equal(sel[k], full[k])
    with pytest.raises(marine.ConfigError, match=r"channels\[1\]"):
        _pid_case(channels=["t", "no_such_channel"])


def test_channel_names_follow_each_run_whatever_ran_before() -> None:
    # the binding reuses the previous all-channel run's name tuple when the names are the same:
    # runs of other banks in between must not leak their thruster names, and a repeated
    # configuration gets the names (and the record width) of its first run
    def run(vessel: str) -> tuple[Any, list[str]]:
        v, th = Vessel3.builtin(vessel), thrusters_for(vessel)
        r = simulate(v, th, Pid.from_bandwidth(v, 0.05, 0.9), dt=0.1, control_dt=0.1, duration=0.2)
        return r, th.names

    first: dict[str, tuple[str, ...]] = {}
    for vessel in ["supply", "cybership3", "osv", "supply", "cybership3"]:
        r, thr = run(vessel)
        assert [k[len("f_cmd_") :] for k in r.names if k.startswith("f_cmd_")] == thr
        assert [k[len("alpha_") :] for k in r.names if k.startswith("alpha_")] == thr
        assert r.data.shape == (3, len(r.names))
        assert first.setdefault(vessel, r.names) == r.names


def test_controller_views_are_reused_and_current() -> None:
    v = supply()
    th = thrusters_for("supply")
    seen: list[tuple[int, int, float, float]] = []

    def ctrl(meas: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        seen.append((id(meas), id(meas["eta"]), float(meas["t"]), float(meas["eta"][0])))
        return np.full(6, 1e4), meas["alpha"]

    r = simulate(v, th, ctrl, dt=0.1, control_dt=0.5, duration=50.0, eta0=[1.0, 0.0, 0.0])
    assert len({s[0] for s in seen}) == 1 and len({s[1] for s in seen}) == 1  # one dict, one array
    # what the controller saw at t equals the recorded true state at t
    t = r.t
    for _, _, ts, north in seen:
        j = int(np.argmin(np.abs(t - ts)))
        assert abs(t[j] - ts) < 1e-9
        assert north == r["north"][j]


def test_constant_external_load_gives_the_linear_steady_state() -> None:
    # zero thrust, calm water: D nu = tau_ext at steady state (the supply model is linear)
    v = supply()
    th = thrusters_for("supply")
    tau = np.array([2e4, -1e4, 0.0])
    dt, duration = 0.2, 3000.0
    rows = round(duration / dt) + 1

    def zero(meas: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(6), meas["alpha"]

    r = simulate(v, th, zero, dt=dt, control_dt=dt, duration=duration, decimate=50, tau_ext=np.tile(tau, (rows, 1)))
    nu_ss = np.linalg.solve(v.D, tau)
    np.testing.assert_allclose([r["u"][-1], r["v"][-1], r["r"][-1]], nu_ss, rtol=1e-6, atol=1e-9)
    np.testing.assert_array_equal(r["tau_env_x"], tau[0])


def test_external_load_on_the_grid_equals_the_same_load_at_its_own_times() -> None:
    # a load linear in time: grid samples and two end samples describe the same function
    v = supply()
    ctrl = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    dt, duration = 0.1, 100.0
    t = np.arange(round(duration / dt) + 1) * dt
    f = np.column_stack([1e3 * t, -5e2 * t, 2e3 * t])
    kw: dict[str, Any] = {"dt": dt, "control_dt": 0.5, "duration": duration, "seed": 4}
    a = simulate(v, thrusters_for("supply"), ctrl, tau_ext=f, **kw)
    b = simulate(
        v,
        thrusters_for("supply"),
        ctrl,
        tau_ext=np.array([[0.0, 0.0, 0.0], [1e3 * 200.0, -5e2 * 200.0, 2e3 * 200.0]]),
        tau_ext_t=[0.0, 200.0],
        **kw,
    )
    np.testing.assert_allclose(a["tau_env_x"], 1e3 * a.t, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(a.data, b.data, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"tau_ext": np.zeros((5, 3))}, r"tau_ext.*1001 rows"),
        ({"tau_ext": np.zeros((1001, 2))}, r"tau_ext.*shape"),
        ({"tau_ext_t": [0.0, 100.0]}, r"tau_ext_t"),
        ({"tau_ext": np.zeros((2, 3)), "tau_ext_t": [0.0, 50.0]}, r"tau_ext_t\[1\].*duration"),
        ({"tau_ext": np.zeros((3, 3)), "tau_ext_t": [0.0, 0.0, 200.0]}, r"tau_ext_t\[1\]"),
        ({"tau_ext": np.array([[0.0, 0.0, 0.0], [0.0, np.nan, 0.0]]), "tau_ext_t": [0.0, 200.0]}, r"tau_ext"),
    ],
)
def test_bad_external_loads_are_config_errors(kw: dict[str, Any], match: str) -> None:
    v = supply()
    ctrl = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    with pytest.raises(marine.ConfigError, match=match):
        simulate(v, thrusters_for("supply"), ctrl, dt=0.1, control_dt=0.5, duration=100.0, **kw)


def test_batch_metrics_equal_single_runs_and_any_thread_count() -> None:
    v = supply()
    th = thrusters_for("supply")
    pid = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    env = BasicEnvironment(bias_noise=[500.0, 500.0, 5e3], wf_sigma=[0.5, 0.5, 0.01])
    kw: dict[str, Any] = {"dt": 0.1, "control_dt": 0.5, "duration": 300.0}
    eta0 = np.array([[2.0, -1.0, 0.05], [0.0, 1.0, 0.0], [1.0, 1.0, -0.1]])
    a = simulate_batch(v, th, pid, env, seeds=[5, 6, 7], eta0=eta0, record=[True, False, False], **kw)
    b = simulate_batch(v, th, pid, env, seeds=np.array([5, 6, 7]), eta0=eta0, threads=2, **kw)
    np.testing.assert_array_equal(a.values, b.values)
    assert a.values.shape == (3, len(a.names))
    assert a.trajectories[0] is not None and a.trajectories[1] is None
    # metrics recomputed in numpy from the single run (window from min(duration/2, 200) = 150 s)
    for i, seed in enumerate((5, 6, 7)):
        r = simulate(v, th, pid, env, seed=seed, eta0=eta0[i], **kw)
        w = r.t >= 150.0
        e_n = r["north_ref"][w] - r["north"][w]
        np.testing.assert_allclose(a["rms_north"][i], np.sqrt(np.mean(e_n**2)), rtol=1e-12)
        exc = np.hypot(e_n, r["east_ref"][w] - r["east"][w]).max()
        np.testing.assert_allclose(a["max_excursion"][i], exc, rtol=1e-12)
        if i == 0:
            tr = a.trajectories[0]
            assert tr is not None
            np.testing.assert_array_equal(tr["north"], r["north"])
    df = a.to_pandas()
    assert list(df["seed"]) == [5, 6, 7]


def test_batch_rejects_bad_inputs() -> None:
    v = supply()
    pid = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    kw: dict[str, Any] = {"dt": 0.1, "control_dt": 0.5, "duration": 50.0}
    with pytest.raises(marine.ConfigError, match="seeds"):
        simulate_batch(v, thrusters_for("supply"), pid, seeds=[-1], **kw)
    with pytest.raises(marine.ConfigError, match="seeds"):
        simulate_batch(v, thrusters_for("supply"), pid, seeds=[0.5], **kw)
    with pytest.raises(marine.ConfigError, match="eta0"):
        simulate_batch(v, thrusters_for("supply"), pid, seeds=[1, 2], eta0=np.zeros((3, 3)), **kw)
    with pytest.raises(marine.ConfigError, match="vessel"):
        simulate_batch([v, v, v], thrusters_for("supply"), pid, seeds=[1, 2], **kw)


def test_simulate_table_is_columnar_and_the_binding_names_a_missing_grid_argument() -> None:
    # each channel is one contiguous column of the (rows, channels) table, and a view of it
    v = supply()
    th = thrusters_for("supply")
    pid = Pid.from_bandwidth(v, 0.05, 0.9)
    r = simulate(v, th, pid, dt=0.1, control_dt=0.1, duration=2.0)
    assert r.data.shape == (21, len(r.names)) and r.data.flags.f_contiguous
    north = r["north"]
    assert north.flags.c_contiguous and np.shares_memory(north, r.data)
    # the binding takes dt, control_dt and duration by position or keyword; None is "not given"
    for i, name in enumerate(("dt", "control_dt", "duration")):
        grid: list[float | None] = [0.1, 0.1, 2.0]
        grid[i] = None
        with pytest.raises(marine.ConfigError, match=rf"^{name}: .*required"):
            marine._core.sim.simulate(v, th, pid, None, None, *grid)
