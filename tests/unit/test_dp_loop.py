"""marine.dp.DpLoop / DpLoopBatch: the whole DP loop stepped from Python (issue 21).

The reference is a closed-loop run of the Rust engine (``simulate``, the ``dp_study`` kind's
``run_cs3_case``): its logged measurements fed to a DpLoop built from the same options give the
run's logged commands bit for bit (the engine, its sensors and its recording are not involved
in the DpLoop path, only the shared ``DpSystem::build``).
"""

from __future__ import annotations

import numpy as np
import pytest

import marine
from marine import _core
from marine.dp import DpLoop, DpLoopBatch, Pid
from marine.sim import BasicEnvironment, simulate
from marine.vessels import Thrusters, Vessel3


def _cols(names: list[str], data: np.ndarray, prefix: str) -> np.ndarray:
    return data[:, [j for j, n in enumerate(names) if n.startswith(prefix)]]


@pytest.mark.parametrize("feedback", ["state", "measured"])
def test_stepping_the_logged_measurements_of_simulate_reproduces_its_commands(feedback: str) -> None:
    v = Vessel3.builtin("supply")
    bank = Thrusters.supply_table_4_1(0.5, -0.5)
    pid = Pid.from_bandwidth(v, 0.08, zeta=0.9, feedback=feedback, filter_time_constant=5.0)
    env = BasicEnvironment(current_speed=0.4, current_direction=1.0, bias_noise=[2e3, 2e3, 1e5], wf_sigma=0.2)
    sp = np.array([[0.0, 0.0, 0.0, 0.0], [20.0, 3.0, -2.0, 0.1]])
    r = simulate(v, bank, pid, env, sp, dt=0.1, control_dt=0.5, duration=60.0, seed=4)
    dp = DpLoop(v, bank, control_dt=0.5, law=pid)
    assert dp.estimator == feedback
    names, d = list(r.names), r.data
    rows = np.arange(0, d.shape[0] - 1, 5)  # control samples (k multiple of 5, k < n_steps)
    f_cmd, tau_log = _cols(names, d, "f_cmd_"), _cols(names, d, "ctrl_tau_cmd_")
    got_f, got_tau = [], []
    for i in rows:
        ref = d[i, [names.index(c) for c in ("north_ref", "east_ref", "psi_ref")]]
        eta = d[i, [names.index(c) for c in ("north", "east", "psi")]]
        nu = d[i, [names.index(c) for c in ("u", "v", "r")]]
        eta_m = d[i, [names.index(c) for c in ("north_m", "east_m", "psi_m")]]
        tau, thrust, _ = dp.step(ref, eta=eta, nu=nu, eta_m=eta_m)
        got_f.append(thrust.copy())
        got_tau.append(tau.copy())
    assert np.array_equal(np.array(got_f), f_cmd[rows]), "thrust commands differ from the run's"
    assert np.array_equal(np.array(got_tau), tau_log[rows]), "force demand differs from the run's"
    assert np.ptp(f_cmd[rows]) > 1e3  # the commands do move over the run


@pytest.mark.parametrize(
    ("law", "kw"),
    [
        ("dtvsc", {}),  # extension: EKF + designed DTVSC + dynamic allocation at 0.1 s
        ("pid", {"setting": "thesis"}),  # state feedback, reversible thrusters, PID with feed-forward
        ("pid", {"allocation": "qp"}),  # EKF + PID + QP allocation (active set)
    ],
)
def test_stepping_the_logged_measurements_of_a_dp_study_run_reproduces_its_commands(law: str, kw: dict) -> None:
    names, d = _core.studies.run_cs3_case(1, law, 3, duration=40.0, **kw)
    dp = DpLoop.cs3_case(1, law, **kw)
    assert dp.control_dt == pytest.approx(0.1)
    col = {n: j for j, n in enumerate(names)}
    f_cmd = _cols(names, d, "f_cmd_")
    tau_log = d[:, [col["ctrl_tau_c_x"], col["ctrl_tau_c_y"], col["ctrl_tau_c_n"]]]

    # rows every 0.1 s = every control sample; sensors of the case study (no dropouts): GNSS at
    # 1 Hz (fresh at every 10th sample), compass at 10 Hz (fresh at every sample)
    def pick(j: int, *c: str) -> np.ndarray:
        return d[j, [col[x] for x in c]]

    for j in range(d.shape[0] - 1):
        tau, thrust, _ = dp.step(
            pick(j, "north_ref", "east_ref", "psi_ref"),
            eta=pick(j, "north", "east", "psi"),
            nu=pick(j, "u", "v", "r"),
            eta_m=pick(j, "north_m", "east_m", "psi_m"),
            eta_new=[j % 10 == 0, j % 10 == 0, True],
        )
        assert np.array_equal(thrust, f_cmd[j]), f"sample {j}: thrust {thrust} vs {f_cmd[j]}"
        assert np.array_equal(tau, tau_log[j]), f"sample {j}: tau {tau} vs {tau_log[j]}"
    assert np.ptp(f_cmd[:-1]) > 0.1  # N (ratings 10-22 N): the commands do move


def _measurements(rng: np.random.Generator, n: int, steps: int) -> np.ndarray:
    return np.cumsum(rng.normal(0.0, 0.05, (steps, n, 3)), axis=0)


@pytest.mark.parametrize("estimator", ["ekf", "state"])
def test_batch_equals_single_loops_for_any_thread_count(estimator: str) -> None:
    n, steps = 5, 30
    proto = DpLoop.cs3_case(2, "dtvsc", estimator=estimator)
    rng = np.random.default_rng(7)
    z, nu = _measurements(rng, n, steps), _measurements(rng, n, steps)
    ref = np.zeros((n, 3))
    ref[:, 0] = np.arange(n)
    singles = [DpLoop.cs3_case(2, "dtvsc", estimator=estimator) for _ in range(n)]
    want = np.zeros((steps, n, 3 + 2 * proto.n_thrusters))
    for k in range(steps):
        flags = np.array([[k % 3 == 0, k % 3 == 0, True]] * n)
        for i, s in enumerate(singles):
            out = s.step(ref[i], eta=z[k, i], nu=nu[k, i], eta_m=z[k, i], eta_new=flags[i].tolist())
            want[k, i] = np.concatenate(out)
    for threads in (1, 2, 3):
        b = DpLoopBatch(proto, n, threads=threads)
        for k in range(steps):
            flags = np.array([[k % 3 == 0, k % 3 == 0, True]] * n)
            out = b.step(ref, eta=z[k], nu=nu[k], eta_m=z[k], eta_new=flags)
            assert np.array_equal(np.concatenate(out, axis=1), want[k]), f"threads {threads}, step {k}"
    assert np.ptp(want[:, :, 0]) > 0.0


def test_reset_returns_to_the_constructed_state_and_outputs_are_reused() -> None:
    dp = DpLoop("cybership3", control_dt=0.1, law="pid", estimator="ekf", hs=0.05, allocation="qp")
    fresh = DpLoop("cybership3", control_dt=0.1, law="pid", estimator="ekf", hs=0.05, allocation="qp")
    z = np.array([0.3, -0.2, 0.05])
    first = [np.concatenate(dp.step([0.0, 0.0, 0.0], eta_m=z * k)) for k in range(20)]
    out = dp.step([0.0, 0.0, 0.0], eta_m=z)
    assert out[0] is dp.step([0.0, 0.0, 0.0], eta_m=z)[0]  # the same array, overwritten
    dp.reset()
    assert dp.samples == 0
    again = [np.concatenate(dp.step([0.0, 0.0, 0.0], eta_m=z * k)) for k in range(20)]
    ref = [np.concatenate(fresh.step([0.0, 0.0, 0.0], eta_m=z * k)) for k in range(20)]
    assert np.array_equal(np.array(first), np.array(again))
    assert np.array_equal(np.array(first), np.array(ref))


def test_bad_inputs_are_config_errors_naming_the_field() -> None:
    dp = DpLoop("supply", control_dt=0.5, law="pid")
    cases = [
        (lambda: dp.step([np.nan, 0.0, 0.0], eta=[0.0] * 3, nu=[0.0] * 3), r"eta_ref\[0\]"),
        (lambda: dp.step(np.zeros(4), eta=[0.0] * 3, nu=[0.0] * 3), "^eta_ref:"),
        (lambda: dp.step([0.0] * 3, nu=[0.0] * 3), "^eta:"),
        (lambda: dp.step([0.0] * 3, eta=[0.0, np.inf, 0.0], nu=[0.0] * 3), r"eta\[1\]"),
        (lambda: DpLoop("boat", control_dt=0.5, law="pid"), "^vessel:"),
        (lambda: DpLoop(Vessel3.builtin("supply"), control_dt=0.5, law="pid"), "^thrusters:"),
        (lambda: DpLoop("supply", control_dt=0.5, law="pid", qp_solver="simplex"), "^qp_solver:"),
        (lambda: DpLoop("supply", control_dt=0.5, law="pid", allocation="qp"), "^dp.allocation:"),
        (lambda: DpLoop("supply", control_dt=-1.0, law="pid"), "control_dt"),
        (lambda: DpLoop("supply", control_dt=0.5, law="lqr"), "^law:"),
        (lambda: DpLoop("supply", control_dt=0.5, law="pid", estimator="gps"), "^estimator:"),
        (lambda: DpLoop("supply", control_dt=0.5, law="pid", reference_omega=0.0), "^reference_omega:"),
        (lambda: DpLoopBatch(dp, 0), "^n:"),
        (lambda: DpLoopBatch(dp, 2, threads=0), "^threads:"),
    ]
    for call, field in cases:
        with pytest.raises(marine.ConfigError, match=field):
            call()
    b = DpLoopBatch(dp, 3)
    z = np.zeros((3, 3))
    with pytest.raises(marine.ConfigError, match="^eta_ref:"):
        b.step(np.zeros((2, 3)), eta=z, nu=z)
    with pytest.raises(marine.ConfigError, match=r"nu\[2, 1\]"):
        bad = z.copy()
        bad[2, 1] = np.nan
        b.step(z, eta=z, nu=bad)
    with pytest.raises(marine.ConfigError, match="^eta:"):
        b.step(z, nu=z)
    ekf = DpLoopBatch(DpLoop.cs3_case(1, "dtvsc"), 2)
    with pytest.raises(marine.ConfigError, match="^eta_new:"):
        ekf.step(np.zeros((2, 3)), eta_m=np.zeros((2, 3)), eta_new=np.ones((3, 3), dtype=bool))


def test_fixed_qp_allocator_solvers_agree() -> None:
    cfg = _core.fdi.supply_six_thrusters()
    t_bar, u_min, u_max = cfg.t_bar, cfg.u_min, cfg.u_max
    c = np.maximum(np.abs(u_min), np.abs(u_max))
    a = marine.dp.FixedQpAllocator(t_bar, u_min, u_max, 0.1, w_change=0.1)
    b = marine.dp.FixedQpAllocator(t_bar, u_min, u_max, 0.1, w_change=0.1, solver="clarabel")
    rng = np.random.default_rng(5)
    for tau in rng.normal(0.0, 1.0, (40, 3)) * np.array([3e5, 2e5, 4e6]):
        ua, ub = a.allocate(tau).u, b.allocate(tau).u
        # Clarabel at its default tolerances (1e-10 feasibility, 1e-8 gap) against the exact
        # active-set optimum: the accuracy of test_alloc's SLSQP comparison, 1e-6 of the largest rating
        np.testing.assert_allclose(ua, ub, rtol=0.0, atol=1e-6 * c.max())
    with pytest.raises(marine.ConfigError, match="^alloc.fixed_qp.solver:"):
        marine.dp.FixedQpAllocator(t_bar, u_min, u_max, 0.1, solver="simplex")


def test_dp_study_qp_solver_choice_gives_the_same_run() -> None:
    """``[system] qp_solver`` of the dp_study kind: the active-set and the Clarabel QP give the
    same closed loop (EKF + PID + QP, CyberShip 3 case 1, 100 s). Observed: pose within 1.9e-6 m,
    thrust commands within 6.3e-4 N (ratings 10-22 N); Clarabel at its default tolerances is
    itself only ~1e-5 (normalised) from the optimum when a sector or the slack is active
    (docs/decisions/dp.md), so the bounds are 1e-4 m and 1e-2 N."""
    from marine.dp_study import simulate as run_study
    from marine.dp_study import validate_scenario

    base = {"kind": "dp_study", "study": {"duration": 100.0, "seed": 3}, "system": {"law": "pid", "allocation": "qp"}}
    runs = {}
    for solver in ("active_set", "clarabel"):
        sc = validate_scenario({**base, "system": {**base["system"], "qp_solver": solver}})
        runs[solver] = run_study(sc)
    a, c = runs["active_set"], runs["clarabel"]
    for k in ("north", "east", "psi"):
        assert np.max(np.abs(a[k] - c[k])) <= 1e-4, k
    for k in [k for k in a if k.startswith("f_cmd_")]:
        assert np.max(np.abs(a[k] - c[k])) <= 1e-2, k
    assert max(np.ptp(a[k]) for k in a if k.startswith("f_cmd_")) > 0.5
    with pytest.raises(marine.ConfigError, match="system.qp_solver"):
        validate_scenario({**base, "system": {"allocation": "dynamic", "qp_solver": "clarabel"}})
    with pytest.raises(marine.ConfigError, match="qp_solver"):
        validate_scenario({**base, "system": {"allocation": "qp", "qp_solver": "simplex"}})
