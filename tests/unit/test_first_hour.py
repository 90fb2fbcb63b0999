"""First-hour friction (issue 19 section 3): each item a new user hit, checked here.

1. bundled scenario names resolve from Python as in the CLI, from any working directory;
2. per-DOF arguments take a scalar or one value per DOF, consistently, with a clear ConfigError;
4. one argument name per concept in the wave-load functions, a callable spectrum, a readable wave
   time series, thrusters as records with a readable repr.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import marine
from marine import waves
from marine.config import bundled_scenarios, load_toml, resolve_scenario
from marine.sim import BasicEnvironment, Pid, simulate
from marine.vessels import Thruster, Thrusters, Vessel3, supply

ROOT = Path(__file__).resolve().parents[2]


# ----------------------------------------------------------------- 1. bundled names from Python


@pytest.mark.parametrize("name", ["capability_osv", "capability_osv.toml"])
def test_load_toml_resolves_bundled_names_from_any_folder(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    data = load_toml(name)
    # the same file the CLI resolves
    assert resolve_scenario(name) == bundled_scenarios()["capability_osv"]
    assert data == load_toml(bundled_scenarios()["capability_osv"])
    assert data["kind"] == "capability"


def test_a_local_file_wins_over_a_bundled_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "capability_osv.toml").write_text('kind = "waves"\n', encoding="utf-8")
    assert load_toml("capability_osv.toml") == {"kind": "waves"}


def test_unknown_name_lists_the_bundled_ones(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(marine.ConfigError, match="expected an existing TOML file"):
        load_toml("no_such_scenario.toml")
    with pytest.raises(marine.ConfigError, match="capability_osv"):
        resolve_scenario("no_such_scenario")


def test_readme_python_example_runs_outside_the_source_tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    assert blocks, "README.md has a Python example"
    monkeypatch.chdir(tmp_path)
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})


# ----------------------------------------------------------------- 2. scalar or one value per DOF


def test_pid_scalar_gains_equal_repeated_gains() -> None:
    a = Pid(kp=2e5, ki=1e3, kd=3e6, integral_limit=5e4)
    b = Pid([2e5] * 3, [1e3] * 3, [3e6] * 3, integral_limit=[5e4] * 3)
    c = Pid(np.float64(2e5), (1e3, 1e3, 1e3), np.array([3e6, 3e6, 3e6]))
    d = Pid(np.diag([2e5] * 3), [[1e3, 0, 0], [0, 1e3, 0], [0, 0, 1e3]], 3e6)
    for p in (b, c, d):
        for got, want in ((p.kp, a.kp), (p.ki, a.ki), (p.kd, a.kd)):
            np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(a.kp, np.diag([2e5] * 3))


def test_from_bandwidth_scalar_or_per_dof_omega_and_zeta() -> None:
    v = supply()
    scalar = Pid.from_bandwidth(v, 0.08, 0.9)
    lists = Pid.from_bandwidth(v, [0.08] * 3, [0.9] * 3)
    for got, want in ((scalar.kp, lists.kp), (scalar.kd, lists.kd), (scalar.ki, lists.ki)):
        np.testing.assert_array_equal(got, want)
    # per-DOF zeta: kd_i = 2 zeta_i w m_ii - d_ii (pole placement on m s^2 + (d + kd) s + kp)
    zeta = [0.7, 0.9, 1.2]
    g = Pid.from_bandwidth(v, 0.08, zeta)
    m = np.diag(v.M)
    d = np.diag(v.linearised_damping())
    np.testing.assert_allclose(
        np.diag(g.kd), [max(2 * z * 0.08 * mi - di, 0.0) for z, mi, di in zip(zeta, m, d, strict=True)], rtol=1e-14
    )
    np.testing.assert_allclose(np.diag(g.kp), m * 0.08**2, rtol=1e-14)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: Pid([1.0, 2.0], 0.0, 0.0), "kp"),
        (lambda: Pid(1.0, "x", 0.0), "ki"),
        (lambda: Pid(1.0, 0.0, True), "kd"),
        (lambda: Pid.from_bandwidth(supply(), [0.1] * 4), "omega_n"),
        (lambda: Pid.from_bandwidth(supply(), 0.1, [0.9, 0.9]), "zeta"),
        (lambda: Pid.from_bandwidth(supply(), 0.1, -1.0), "zeta[0]"),
        (lambda: BasicEnvironment(wf_w0=[0.8, 0.8]), "wf_w0"),
    ],
)
def test_bad_per_dof_shapes_are_config_errors_naming_the_argument(call: object, field: str) -> None:
    with pytest.raises(marine.ConfigError, match=re.escape(field)):
        call()  # type: ignore[operator]


def test_environment_per_dof_scalars() -> None:
    # a scalar per-DOF argument is the same environment as three equal values: same run, same record
    v = Vessel3.builtin("supply")
    th = Thrusters.supply_table_4_1(0.0, 0.0)
    from marine.sim import simulate

    kw = {"dt": 0.1, "control_dt": 0.1, "duration": 20.0, "seed": 4}
    a = simulate(v, th, Pid.from_bandwidth(v, 0.08), BasicEnvironment(wf_sigma=0.5, bias_noise=1e3), **kw)
    b = simulate(v, th, Pid.from_bandwidth(v, 0.08), BasicEnvironment(wf_sigma=[0.5] * 3, bias_noise=[1e3] * 3), **kw)
    assert np.array_equal(a.data, b.data)


# ----------------------------------------------------------------- 4. one name per concept, readable objects


def test_wave_load_functions_share_the_table_argument() -> None:
    import inspect

    names = {
        f.__name__: next(iter(inspect.signature(f).parameters))
        for f in (waves.first_order_response, waves.mean_drift, waves.slowly_varying_drift)
    }
    assert set(names.values()) == {"table"}, names


def test_spectrum_is_callable() -> None:
    s = waves.spectrum("jonswap", 3.0, tp=9.0)
    w = np.linspace(0.2, 2.0, 7)
    np.testing.assert_array_equal(s(w), s.density(w))
    assert s(0.7) == s.density(np.array([0.7]))[0]
    grid = w.reshape(7, 1)
    assert s(grid).shape == (7, 1)
    # ITTC / MPM eq (2.7): S = A / w^5 exp(-B / w^4), A = 172.75 Hs^2 / T1^4, B = 691 / T1^4
    m = waves.spectrum("mpm", 2.0, t1=7.0)
    assert m(0.8) == pytest.approx(172.75 * 4 / 7**4 / 0.8**5 * math.exp(-691 / 7**4 / 0.8**4), rel=1e-12)
    with pytest.raises(marine.ConfigError, match="omega"):
        s(math.nan)


def test_time_series_is_a_readable_record() -> None:
    f = waves.wave_field(waves.spectrum("jonswap", 2.0, tp=8.0), n_components=50, seed=3)
    plain = f.time_series(0.5, 20, t0=10.0)
    assert plain.slope_x is None and plain.slope_y is None
    assert len(plain) == 20
    np.testing.assert_allclose(plain.t, 10.0 + 0.5 * np.arange(20), rtol=0, atol=1e-12)
    assert list(plain.to_pandas().columns) == ["t", "elevation"]
    slopes = f.time_series(0.5, 20, t0=10.0, with_slope=True)
    assert list(slopes.to_pandas().columns) == ["t", "elevation", "slope_x", "slope_y"]
    np.testing.assert_array_equal(slopes.elevation, plain.elevation)
    # the record equals the field sampled at the same points
    at = f.sample(np.zeros(20), np.zeros(20), plain.t)
    e, sx = at.elevation, at.slope_x
    np.testing.assert_allclose(plain.elevation, e, atol=1e-9)
    assert slopes.slope_x is not None
    np.testing.assert_allclose(slopes.slope_x, sx, atol=1e-9)
    assert repr(plain).startswith("WaveSeries(n=20, dt=0.5 s")


def test_thrusters_from_records() -> None:
    recs = [
        Thruster("bow", "tunnel", 30.0, 0.0, -1e5, 1e5, time_constant=1.0),
        Thruster("az", "azimuth", -30.0, 5.0, 0.0, 2e5, 2.0, alpha0=0.1, alpha_rate_max=0.2),
    ]
    bank = Thrusters(recs)
    assert bank.names == ["bow", "az"]
    assert bank.thrusters == recs
    assert recs[0].alpha0 == pytest.approx(math.pi / 2)  # tunnel default: thrust to starboard
    lists = Thrusters.from_lists(
        ["bow", "az"], ["tunnel", "azimuth"], [30.0, -30.0], [0.0, 5.0], [-1e5, 0.0], [1e5, 2e5], [1.0, 2.0],
        [math.pi / 2, 0.1], [-math.pi, -math.pi], [math.pi, math.pi], [0.0, 0.2],
    )  # fmt: skip
    assert lists.specs() == bank.specs()
    np.testing.assert_array_equal(lists.configuration_matrix(), bank.configuration_matrix())
    text = repr(bank)
    assert text.count("Thruster(") == 2 and "'bow'" not in text and '"bow", "tunnel"' in text
    # the repr of a record rebuilds it
    assert eval(repr(recs[1]), {"Thruster": Thruster}) == recs[1]


def test_thruster_errors_name_the_field() -> None:
    with pytest.raises(marine.ConfigError, match="kind"):
        Thruster("x", "jet", 0.0, 0.0, 0.0, 1.0)
    with pytest.raises(marine.ConfigError, match="f_m"):
        Thruster("x", "main", 0.0, 0.0, 1.0, 1.0)
    with pytest.raises(marine.ConfigError, match=r"thrusters\[1\]"):
        Thrusters([Thruster("x", "main", 0.0, 0.0, -1.0, 1.0), "main"])  # type: ignore[list-item]


def test_dp_blocks_take_the_same_per_dof_shapes() -> None:
    from marine.dp import Pid, ReferenceFilter, pid_pole_placement

    M, D = np.diag([6e6, 8e6, 4e9]), np.diag([5e4, 2e5, 6e7])  # noqa: N806
    ga, gb = pid_pole_placement(M, D, 0.1, 0.9), pid_pole_placement(M, D, [0.1] * 3, [0.9] * 3)
    for f in ("kp", "ki", "kd"):
        np.testing.assert_array_equal(getattr(ga, f), getattr(gb, f))
    # m s^3 + (d + Kd) s^2 + Kp s + Ki = m (s^2 + 2 zeta w s + w^2)(s + r w): Kp = m w^2 (1 + 2 zeta r)
    kp = np.diag(pid_pole_placement(M, D, 0.1, 0.9).kp)
    np.testing.assert_allclose(kp, np.diag(M) * 0.01 * (1 + 2 * 0.9 * 0.1), rtol=1e-12)
    z, e = np.zeros(3), np.array([1.0, -2.0, 0.1])
    scalar = Pid(1e4, 10.0, [2e5, 2e5, 2e5], h=0.1, form="ned").step(e, z, z)
    matrix = Pid(1e4 * np.eye(3), 10.0 * np.eye(3), 2e5 * np.eye(3), h=0.1, form="ned").step(e, z, z)
    np.testing.assert_array_equal(scalar, matrix)
    a = ReferenceFilter(0.1, 0.9, 0.1).run(np.ones((5, 3)))
    b = ReferenceFilter([0.1] * 3, [0.9] * 3, 0.1).run(np.ones((5, 3)))
    np.testing.assert_array_equal(a.eta_d, b.eta_d)
    for call, field in [
        (lambda: pid_pole_placement(M, D, [0.1, 0.1], 0.9), "w_n"),
        (lambda: Pid([1.0, 2.0], 1.0, 1.0, h=0.1), "kp"),
        (lambda: ReferenceFilter(0.1, [0.9] * 4, 0.1), "zeta"),
    ]:
        with pytest.raises(marine.ConfigError, match=field):
            call()


# ----------------------------------------------------------------- 4. one PID class


def test_one_pid_class_steps_and_drives_the_simulation() -> None:
    import marine.dp
    import marine.sim
    from marine import _core

    assert marine.sim.Pid is marine.dp.Pid is _core.control.Pid
    assert not hasattr(_core, "PidController")
    with pytest.warns(DeprecationWarning, match=r"marine\.dp\.Pid"):
        assert marine.sim.PidController is marine.dp.Pid  # type: ignore[attr-defined]
    # the Pid given to `simulate` is the law the engine runs: stepping the same object from Python
    # on the logged true state and set point gives the logged force demand, sample for sample
    v = Vessel3.builtin("supply")
    th = Thrusters.supply_table_4_1(0.0, 0.0)
    h = 0.1
    pid = marine.dp.Pid.from_bandwidth(v, 0.08, h=h)
    sp = np.array([[0.0, 5.0, -3.0, 0.2]])
    r = simulate(v, th, pid, BasicEnvironment(current_speed=0.3), sp, dt=h, control_dt=h, duration=60.0)
    state = np.column_stack([r[c] for c in ("north", "east", "psi", "u", "v", "r")])
    ref = np.column_stack([r[c] for c in ("north_ref", "east_ref", "psi_ref")])
    tau = np.column_stack([r[c] for c in ("ctrl_tau_cmd_x", "ctrl_tau_cmd_y", "ctrl_tau_cmd_n")])
    # row k logs the demand computed at t_k from the state at t_k; the last row (t = duration) is
    # recorded after the last control step. Same law, same arithmetic: identical numbers.
    got = np.array([pid.step(x[:3], x[3:], e) for x, e in zip(state[:-1], ref[:-1], strict=True)])
    np.testing.assert_array_equal(got, tau[:-1])
    assert np.abs(tau).max() > 1e4  # a real demand, not zeros on both sides


def test_pid_forms_and_sample_time_are_checked() -> None:
    v = Vessel3.builtin("supply")
    th = Thrusters.supply_table_4_1(0.0, 0.0)
    ned = Pid.pole_placement(v.M, v.linearised_damping(), 0.08, 0.9)
    assert ned.form == "ned" and ned.h is None
    sp = np.array([[0.0, 2.0, 1.0, 0.0]])
    r = simulate(v, th, ned, None, sp, dt=0.05, control_dt=0.1, duration=600.0)
    # no disturbance: the NED law's closed loop settles on the set point (poles at 0.08 rad/s)
    np.testing.assert_allclose([r["north"][-1], r["east"][-1]], [2.0, 1.0], atol=0.05)
    for call, field in [
        (lambda: simulate(v, th, Pid(1e5, 0.0, 1e6, h=0.2), None, sp, dt=0.05, control_dt=0.1, duration=1.0), "h"),
        (lambda: Pid(1e5, 0.0, 1e6, form="ned", integral_limit=1.0), "integral_limit"),
        (lambda: Pid(1e5, 0.0, 1e6, form="neds"), "form"),
        (lambda: Pid([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], 0.0, 0.0), "kp[0][1]"),
        (lambda: Pid(1e5, 0.0, 1e6).step([0.0] * 3, [0.0] * 3, [0.0] * 3), "h"),
    ]:
        with pytest.raises(marine.ConfigError, match=re.escape(field)):
            call()
    assert "form='body'" in repr(Pid(1.0, 2.0, 3.0)).replace('"', "'")
