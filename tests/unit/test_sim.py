"""Closed-loop engine: determinism, steady states, sensors, WF statistics, memory, I/O."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import marine
from marine.sim import BasicEnvironment, Pid, SensorSpec, simulate
from marine.vessels import supply, thrusters_for


def _pid_run(seed: int, **kw: Any) -> marine.sim.SimResult:
    v = supply()
    env = BasicEnvironment(
        current_speed=0.3,
        current_direction=1.0,
        bias_mean=[5e4, -3e4, 1e6],
        bias_noise=[300.0, 300.0, 3e3],
        wf_sigma=[1.0, 1.0, 0.02],
    )
    ctrl = Pid.from_bandwidth(v, [0.08, 0.08, 0.08], 0.9)
    return simulate(v, thrusters_for("supply"), ctrl, env, dt=0.1, control_dt=0.5, duration=600.0, seed=seed, **kw)


def test_same_seed_bit_identical_and_seed_matters() -> None:
    a, b, c = _pid_run(5), _pid_run(5), _pid_run(6)
    np.testing.assert_array_equal(a.data, b.data)
    assert a.names == b.names
    assert not np.array_equal(a["north_m"], c["north_m"])


def test_pid_station_keeping_integral_action_removes_bias() -> None:
    r = _pid_run(1, eta0=np.array([5.0, -5.0, 0.1]))
    late = r.t > 450
    assert np.max(np.hypot(r["north"][late], r["east"][late])) < 0.5
    assert np.max(np.abs(r["psi"][late])) < np.deg2rad(0.5)
    # at rest, M nu_r_dot + D nu_r = tau + tau_env with nu_r = -nu_c: tau = -R^T b - D nu_c
    tau_env = np.stack([r["tau_env_x"], r["tau_env_y"], r["tau_env_n"]])[:, late].mean(axis=1)
    tau = np.stack([r["tau_x"], r["tau_y"], r["tau_n"]])[:, late].mean(axis=1)
    psi = r["psi"][late].mean()
    vc = 0.3 * np.array([np.cos(1.0), np.sin(1.0)])
    nu_c = np.array([np.cos(psi) * vc[0] + np.sin(psi) * vc[1], -np.sin(psi) * vc[0] + np.cos(psi) * vc[1], 0.0])
    np.testing.assert_allclose(tau, -tau_env - supply().D @ nu_c, rtol=0.03, atol=2e3)


def _constant(f: np.ndarray, a: np.ndarray):  # noqa: ANN202
    def ctrl(meas: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        return f, a

    return ctrl


def test_constant_thrust_steady_state_is_d_inverse_tau() -> None:
    v = supply()
    th = thrusters_for("supply")
    f = np.array([1e5, 1e5, 3e4, -2e4, 0.0, 0.0])
    a = th.alpha
    r = simulate(v, th, _constant(f, a), dt=0.5, control_dt=0.5, duration=4000.0, decimate=10)
    tau = th.configuration_matrix() @ f
    nu_ss = np.linalg.solve(v.D, tau)
    np.testing.assert_allclose([r["u"][-1], r["v"][-1], r["r"][-1]], nu_ss, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose([r["tau_x"][-1], r["tau_y"][-1], r["tau_n"][-1]], tau, rtol=1e-12)


def test_zero_input_stays_at_rest() -> None:
    v = supply()
    th = thrusters_for("supply")
    r = simulate(
        v, th, _constant(np.zeros(6), th.alpha), dt=0.1, control_dt=0.1, duration=100.0, eta0=np.array([1.0, 2.0, 0.3])
    )
    for k, x0 in zip(("north", "east", "psi", "u", "v", "r"), (1.0, 2.0, 0.3, 0, 0, 0), strict=True):
        np.testing.assert_array_equal(r[k], x0)


def test_current_carries_a_passive_vessel() -> None:
    # zero thrust in a current: nu_r -> 0, the hull drifts at the current velocity in n
    v = supply()
    th = thrusters_for("supply")
    env = BasicEnvironment(current_speed=0.5, current_direction=np.deg2rad(30.0))
    r = simulate(v, th, _constant(np.zeros(6), th.alpha), env, dt=0.5, control_dt=0.5, duration=3000.0, decimate=10)
    vn = np.gradient(r["north"], r.t)[-5]
    ve = np.gradient(r["east"], r.t)[-5]
    np.testing.assert_allclose([vn, ve], 0.5 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)]), rtol=1e-4)


def test_sensor_rates_and_dropouts() -> None:
    v = supply()
    th = thrusters_for("supply")
    gnss = SensorSpec("gnss", 2.0, [0.5, 0.5], dropouts=[(10.0, 20.0)])
    compass = SensorSpec("compass", 10.0, [0.01])
    r = simulate(
        v, th, _constant(np.zeros(6), th.alpha), dt=0.05, control_dt=0.1, duration=30.0, gnss=gnss, compass=compass
    )
    n_m = r["north_m"]
    changes = np.flatnonzero(np.diff(n_m) != 0) + 1
    tc = r.t[changes]
    np.testing.assert_allclose(tc * 2.0, np.round(tc * 2.0), atol=1e-9)  # only at 0.5 s multiples
    assert not np.any((tc >= 10.0) & (tc < 20.0))  # frozen during the dropout
    assert np.any(tc >= 20.0)
    psi_changes = np.flatnonzero(np.diff(r["psi_m"]) != 0) + 1
    assert len(psi_changes) > 250  # compass at 10 Hz over 30 s
    # GNSS noise std: samples outside the dropout (vessel at rest at the origin)
    samples = n_m[np.unique(np.concatenate([[0], changes]))]
    assert np.std(samples) == pytest.approx(0.5, rel=0.3)


def test_wave_frequency_motion_variance() -> None:
    # eq (4.4) with unit white noise: stationary var(eta_WF) = lambda w0 sigma^2
    w0, lam, sig = 0.8, 0.1, 2.0
    v = supply()
    th = thrusters_for("supply")
    env = BasicEnvironment(wf_w0=[w0] * 3, wf_lambda=[lam] * 3, wf_sigma=[sig, sig, 0.0])
    r = simulate(v, th, _constant(np.zeros(6), th.alpha), env, dt=0.2, control_dt=0.2, duration=40000.0, seed=9)
    x = np.concatenate([r["wf_north"][500:], r["wf_east"][500:]])
    # correlation time ~ 1/(lam w0) = 12.5 s: about 2 * 40000/25 independent samples -> rel sd ~ 0.025
    assert np.var(x) == pytest.approx(lam * w0 * sig**2, rel=0.1)
    np.testing.assert_array_equal(r["wf_psi"], 0.0)


@pytest.mark.parametrize("dt", [0.1, 1.0])
def test_wave_frequency_motion_variance_beyond_van_loan(dt: float) -> None:
    # 2 lambda w0 dt = 100 and 1000, far beyond WF_VAN_LOAN_MAX = 20: Van Loan's Q_d had a negative
    # diagonal at 0.1 s and was not finite at 1 s (docs/decisions/vessels.md); the stationary form
    # gives the same law, var(eta_WF) = lambda w0 sigma^2. Slow mode 1/(w0 (lambda - sqrt(lambda^2 - 1)))
    # = 0.1 s: at 0.1 s, 40,000 samples ~20,000 independent -> rel sd ~0.01; at 1 s independent.
    w0, lam, sig = 100.0, 5.0, 0.5
    env = BasicEnvironment(wf_w0=w0, wf_lambda=lam, wf_sigma=[sig, 0.0, 0.0])
    th = thrusters_for("supply")
    r = simulate(supply(), th, _constant(np.zeros(6), th.alpha), env, dt=dt, control_dt=dt, duration=40000 * dt, seed=3)
    assert np.var(r["wf_north"][10:]) == pytest.approx(lam * w0 * sig**2, rel=0.06)


def test_python_controller_matches_rust_pid_structure_and_errors_propagate() -> None:
    v = supply()
    th = thrusters_for("supply")
    calls: list[float] = []

    def ctrl(meas: dict[str, Any]) -> tuple[list[float], list[float]]:
        calls.append(meas["t"])
        return [0.0] * 6, list(meas["alpha"])

    simulate(v, th, ctrl, dt=0.1, control_dt=0.5, duration=10.0)
    np.testing.assert_allclose(calls, 0.5 * np.arange(20))

    def bad(meas: dict[str, Any]) -> tuple[list[float], list[float]]:
        raise ZeroDivisionError("boom")

    with pytest.raises(ZeroDivisionError, match="boom"):
        simulate(v, th, bad, dt=0.1, control_dt=0.5, duration=10.0)

    def short(meas: dict[str, Any]) -> tuple[list[float], list[float]]:
        return [0.0], [0.0]

    with pytest.raises(marine.ConfigError, match="controller return value"):
        simulate(v, th, short, dt=0.1, control_dt=0.5, duration=10.0)

    def nan(meas: dict[str, Any]) -> tuple[list[float], list[float]]:
        return [float("nan")] * 6, [0.0] * 6

    with pytest.raises(marine.NumericalError, match="non-finite command"):
        simulate(v, th, nan, dt=0.1, control_dt=0.5, duration=10.0)


def test_grid_errors() -> None:
    v = supply()
    th = thrusters_for("supply")
    ctrl = Pid.from_bandwidth(v, [0.08, 0.08, 0.08])
    with pytest.raises(marine.ConfigError, match="run.control_dt"):
        simulate(v, th, ctrl, dt=0.1, control_dt=0.25, duration=10.0)
    with pytest.raises(marine.ConfigError, match=r"setpoints\[0\]\.t_start"):
        simulate(
            v,
            th,
            ctrl,
            np.zeros(0) if False else None,
            np.array([[5.0, 0, 0, 0]]),
            dt=0.1,
            control_dt=0.5,
            duration=10.0,
        )
    with pytest.raises(marine.ConfigError, match="gnss.rate_hz"):
        simulate(v, th, ctrl, dt=0.1, control_dt=0.5, duration=10.0, gnss=SensorSpec("gnss", 3.0, [1.0, 1.0]))


def test_memory_bound_2000s_at_100hz() -> None:
    v = supply()
    th = thrusters_for("supply")
    r = simulate(v, th, Pid.from_bandwidth(v, [0.08] * 3), dt=0.01, control_dt=0.1, duration=2000.0)
    assert r.data.shape == (200001, len(r.names))
    per_30 = r.data.nbytes / len(r.names) * 30
    assert per_30 < 100e6
    assert r["north"].base is not None  # channel access is a view, not a copy


def test_parquet_and_csv_roundtrip(tmp_path: Any) -> None:
    import pyarrow.parquet as pq

    r = _pid_run(2)
    p = r.to_parquet(tmp_path / "x.parquet", decimate=5)
    tab = pq.read_table(p)
    np.testing.assert_array_equal(tab.column("north").to_numpy(), r["north"][::5])
    c = r.to_csv(tmp_path / "x.csv", decimate=50)
    arr = np.loadtxt(c, delimiter=",", skiprows=1)
    np.testing.assert_allclose(arr[:, r.names.index("east")], r["east"][::50], rtol=1e-9, atol=1e-12)
    df = r.to_pandas()
    assert list(df.columns) == list(r.names)


def test_writers_refuse_bad_decimation_and_unwritable_paths(tmp_path: Any) -> None:
    r = _pid_run(2)
    for write in (r.to_csv, r.to_parquet):
        for bad in (0, -1, True, 1.5):
            with pytest.raises(marine.ConfigError, match=r"^decimate: expected an integer in \[1, "):
                write(tmp_path / "x.out", decimate=bad)  # type: ignore[arg-type]
        assert not (tmp_path / "x.out").exists()
        for path, code in ((tmp_path / "no_folder" / "x.out", "ENOENT"), (tmp_path, "EISDIR")):
            with pytest.raises(marine.FileError, match=rf"^'{path}'.*\({code}\): ") as err:
                write(path)
            assert isinstance(err.value, OSError) and isinstance(err.value.__cause__, OSError)
    with pytest.raises(marine.ConfigError, match=r"^columns\[1\]: expected one of the result's columns \['t', "):
        r.plot(columns=["north", "no_such_channel"])


def test_a_user_built_result_has_one_column_per_distinct_name() -> None:
    ok = marine.sim.SimResult(("t", "north"), np.zeros((3, 2)))
    assert ok["north"].shape == (3,)
    for names, data, field in (
        (("t",), np.zeros((3, 2)), "data"),
        (("t", "north"), np.zeros(2), "data"),
        (("t", "north"), [[0.0, 1.0]], "data"),
        (("t", "t"), np.zeros((3, 2)), "names"),
        (["t", "north"], np.zeros((3, 2)), "names"),
    ):
        with pytest.raises(marine.ConfigError, match=rf"^{field}: expected "):
            marine.sim.SimResult(names, data)  # type: ignore[arg-type]


@pytest.mark.parametrize(("name", "omega", "vc", "tol"), [("cybership3", 0.3, 0.05, 0.02), ("osv", 0.08, 0.4, 0.2)])
def test_azimuth_vessels_reach_setpoint(name: str, omega: float, vc: float, tol: float) -> None:
    from marine.vessels import Vessel3

    v = Vessel3.builtin(name)
    th = thrusters_for(name)
    ctrl = Pid.from_bandwidth(v, [omega] * 3, 0.9)
    env = BasicEnvironment(current_speed=vc, current_direction=0.5)
    sp = np.array([[0.0, 0.0, 0.0, 0.0], [100.0, 2.0, 1.0, np.deg2rad(20.0)]])
    r = simulate(v, th, ctrl, env, sp, dt=0.05, control_dt=0.1, duration=800.0, eta0=np.array([1.0, -1.0, 0.2]))
    assert np.hypot(r["north"][-1] - 2.0, r["east"][-1] - 1.0) < tol
    assert abs(r["psi"][-1] - np.deg2rad(20.0)) < np.deg2rad(1.0)
    specs = th.specs()
    for i, n in enumerate(th.names):
        f = r[f"f_{n}"]
        assert np.all(f >= specs["f_min"][i]) and np.all(f <= specs["f_max"][i])


def test_multi_rate_flags_and_velocity_sensor() -> None:
    # controller at 10 Hz, GNSS at 2 Hz, compass at 10 Hz, velocity sensor at 5 Hz (eq 4.19 Delta_k)
    v = supply()
    th = thrusters_for("supply")
    seen: list[tuple[bool, bool, bool, np.ndarray, np.ndarray]] = []

    def ctrl(meas: dict[str, Any]) -> tuple[list[float], list[float]]:
        seen.append((meas["eta_new"][0], meas["eta_new"][2], meas["nu_new"][0], meas["nu_m"].copy(), meas["nu"].copy()))
        return [1e5, 1e5, 0.0, 0.0, 0.0, 0.0], list(meas["alpha"])

    simulate(
        v,
        th,
        ctrl,
        dt=0.05,
        control_dt=0.1,
        duration=20.0,
        gnss=SensorSpec("gnss", 2.0, [0.1, 0.1]),
        compass=SensorSpec("compass", 10.0, [0.001]),
        velocity=SensorSpec("velocity", 5.0, [0.0, 0.0, 0.0]),
    )
    gnss_new = np.array([s[0] for s in seen])
    compass_new = np.array([s[1] for s in seen])
    vel_new = np.array([s[2] for s in seen])
    k = np.arange(len(seen))
    np.testing.assert_array_equal(gnss_new, k % 5 == 0)
    assert compass_new.all()
    np.testing.assert_array_equal(vel_new, k % 2 == 0)
    # noiseless velocity sensor sampled at the control instant equals the true velocity
    for s in seen:
        if s[2]:
            np.testing.assert_array_equal(s[3], s[4])


def test_wind_load_enters_tau_env_at_rest() -> None:
    # at rest with zero heading the wind load is 0.5 rho_a V^2 [C_X A_F, C_Y A_L, C_N A_L L]:
    # a head wind (from north, psi = 0) pushes the ship astern (tau_env_x < 0), no sway force
    v = supply()
    th = thrusters_for("supply")
    env = BasicEnvironment(wind_speed=10.0, wind_direction_from=0.0, wind_areas=[300.0, 900.0, 76.2, 7.0, 5.0])
    r = simulate(v, th, _constant(np.zeros(6), th.alpha), env, dt=0.1, control_dt=0.1, duration=1.0)
    assert r["tau_env_x"][0] < 0
    assert abs(r["tau_env_y"][0]) < 1e-9 * abs(r["tau_env_x"][0])
    with pytest.raises(marine.ConfigError, match="wind.areas"):
        BasicEnvironment(wind_speed=10.0, wind_areas=[300.0, 900.0, 76.2])


def test_wind_on_a_built_in_hull_needs_no_areas() -> None:
    # issue 19 section 3 item 3: each built-in hull brings its own wind geometry
    # (vessel::catalogue::wind_hull); before, BasicEnvironment(wind_speed > 0) without areas was a ConfigError
    from marine import _core

    th = thrusters_for("supply")
    ctrl = _constant(np.zeros(6), th.alpha)
    own = BasicEnvironment(wind_speed=10.0, wind_direction_from=0.5)
    given = BasicEnvironment(wind_speed=10.0, wind_direction_from=0.5, wind_areas=[300.0, 900.0, 76.2, 7.0, 5.0])
    a = simulate(supply(), th, ctrl, own, dt=0.1, control_dt=0.1, duration=5.0)
    b = simulate(supply(), th, ctrl, given, dt=0.1, control_dt=0.1, duration=5.0)
    assert np.array_equal(a.data, b.data)
    assert a["tau_env_x"][0] != 0.0
    # a vessel that is not built in has no areas to bring
    custom = _core.vessel.Vessel3("barge", 50.0, supply().M, supply().D)
    with pytest.raises(marine.ConfigError, match="wind.areas"):
        simulate(custom, th, ctrl, own, dt=0.1, control_dt=0.1, duration=1.0)


def test_measured_feedback_pid_filters_wave_motion() -> None:
    # feedback on low-passed GNSS/compass (with WF motion): holds the set-point within the WF amplitude
    v = supply()
    env = BasicEnvironment(current_speed=0.2, wf_sigma=[1.5, 1.5, 0.02])
    ctrl = Pid.from_bandwidth(v, [0.04, 0.04, 0.04], 1.0, feedback="measured", filter_time_constant=4.0)
    r = simulate(
        v, thrusters_for("supply"), ctrl, env, dt=0.1, control_dt=0.5, duration=1500.0, eta0=np.array([4.0, 3.0, 0.1])
    )
    late = r.t > 1000
    wf_std = np.std(r["wf_north"][late])
    assert wf_std > 0.2
    assert np.sqrt(np.mean(r["north"][late] ** 2 + r["east"][late] ** 2)) < 1.0
