"""Python-side speed of the engine and the stepping APIs, each beside a baseline in the same run
(issue 21). The numbers and ratios are recorded in docs/decisions/performance.md.

Run (not part of the test suite)::

    .venv/bin/python -m pytest benches/python/test_bench_sim.py -m benchmark --benchmark-enable \\
        -p no:cacheprovider --benchmark-columns=median,iqr,rounds

Groups (compare the medians within a group):

* ``rk4``: ``Vessel3.rk4_step`` against a classical RK4 of the same (linear) supply model on Python
  floats;
* ``batch``: ``VesselBatch.step`` on 1000 supply vessels against the same RK4 vectorised in numpy;
* ``closed_loop``: the supply DP case of the issue (600 s at dt = control_dt = 0.02 s, built-in
  PID with pseudo-inverse allocation, calm, 30,000 steps) through ``marine.sim.simulate``, against a
  numpy loop of the same case (body-frame PID on the true state, pseudo-inverse allocation,
  first-order thrusters, RK4; timed over 3,000 steps, so its median is x10 for 30,000);
* ``fixed``: a one-step ``simulate`` (the per-call fixed cost);
* ``dploop``: ``DpLoop.step`` (supply, body PID, pinv, state feedback) against the same sample
  composed from the Python blocks (``Pid.step`` and a numpy pseudo-inverse); ``dploop_batch``:
  ``DpLoopBatch.step`` of 1000 such loops against 1000 ``DpLoop.step`` calls;
* ``hook``: the same run with a trivial Python controller at every step, 3,000 steps (the hook
  cost per call is (this - the PID run of 3,000 steps) / 3,000).

Nothing is asserted about time; the baselines are checked to compute the same thing.

Calls shorter than about 10 us (``rk4``, ``fixed``, ``dploop``) are timed as a Python loop of
:data:`CALLS` direct calls per round, as a user's loop makes them: the median of such a round in
us is the time per call in ns (``fixed``: per 100 calls, so us per call x 100). Left to itself,
pytest-benchmark times them one call per round through ``target(*args, **kwargs)``: each sample then
carries two timer reads and the argument-tuple call path (pyo3's slower tuple-and-dict entry
instead of the vectorcall a direct call takes), about 0.15-0.2 us, as much as a ``rk4_step``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from marine.sim import Pid, VesselBatch, simulate
from marine.vessels import supply, thrusters_for

pytestmark = pytest.mark.benchmark

V = supply()
TH = thrusters_for("supply")
PID = Pid.from_bandwidth(V, [0.05, 0.05, 0.06], 0.9)
MINV = np.linalg.inv(V.M)
D = V.D
X0 = np.array([1.0, -2.0, 0.3, 0.5, -0.1, 0.01])
TAU = np.array([1e5, -2e4, 3e6])


_M_LIST, _D_LIST = MINV.tolist(), D.tolist()


def _float_rk4(x: list[float], tau: list[float], h: float) -> list[float]:
    m, d = _M_LIST, _D_LIST

    def f(s: list[float]) -> list[float]:
        c, sn = math.cos(s[2]), math.sin(s[2])
        u, v, r = s[3], s[4], s[5]
        g = [tau[i] - (d[i][0] * u + d[i][1] * v + d[i][2] * r) for i in range(3)]
        a = [m[i][0] * g[0] + m[i][1] * g[1] + m[i][2] * g[2] for i in range(3)]
        return [c * u - sn * v, sn * u + c * v, r, a[0], a[1], a[2]]

    k1 = f(x)
    k2 = f([x[i] + 0.5 * h * k1[i] for i in range(6)])
    k3 = f([x[i] + 0.5 * h * k2[i] for i in range(6)])
    k4 = f([x[i] + h * k3[i] for i in range(6)])
    return [x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) for i in range(6)]


#: Direct calls per round of the short benchmarks.
CALLS = 1000


def _rk4_calls(n: int) -> None:
    step, x, tau = V.rk4_step, X0, TAU
    for _ in range(n):
        step(x, tau, 0.02)


def _float_rk4_calls(n: int) -> None:
    x, tau = X0.tolist(), TAU.tolist()
    for _ in range(n):
        _float_rk4(x, tau, 0.02)


@pytest.mark.benchmark(group="rk4")
def test_rk4_step_rust_1000_calls(benchmark: Any) -> None:
    y = V.rk4_step(X0, TAU, 0.02)
    np.testing.assert_allclose(y, _float_rk4(X0.tolist(), TAU.tolist(), 0.02), rtol=1e-12, atol=1e-12)
    benchmark.pedantic(_rk4_calls, args=(CALLS,), rounds=100, warmup_rounds=2)


@pytest.mark.benchmark(group="rk4")
def test_rk4_step_python_floats_1000_calls(benchmark: Any) -> None:
    benchmark.pedantic(_float_rk4_calls, args=(CALLS,), rounds=20, warmup_rounds=1)


N = 1000


def _numpy_rk4_batch(x: np.ndarray, tau: np.ndarray, h: float) -> np.ndarray:
    def f(s: np.ndarray) -> np.ndarray:
        c, sn = np.cos(s[:, 2]), np.sin(s[:, 2])
        u, v = s[:, 3], s[:, 4]
        acc = (tau - s[:, 3:] @ D.T) @ MINV.T
        return np.column_stack([c * u - sn * v, sn * u + c * v, s[:, 5], acc])

    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    k4 = f(x + h * k3)
    out: np.ndarray = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return out


def _batch_inputs() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    x = np.ascontiguousarray(np.tile(X0, (N, 1)) + rng.normal(0, 0.1, (N, 6)))
    tau = np.ascontiguousarray(np.tile(TAU, (N, 1)) * rng.uniform(0.5, 1.5, (N, 3)))
    return x, tau


@pytest.mark.benchmark(group="batch")
def test_batch_step_1000_rust(benchmark: Any) -> None:
    x, tau = _batch_inputs()
    ref = _numpy_rk4_batch(x.copy(), tau, 0.02)
    b = VesselBatch(V, N)
    y = x.copy()
    b.step(y, tau, 0.02)
    np.testing.assert_allclose(y, ref, rtol=1e-11, atol=1e-11)
    benchmark(b.step, x, tau, 0.02)


@pytest.mark.benchmark(group="batch")
def test_batch_step_1000_numpy(benchmark: Any) -> None:
    x, tau = _batch_inputs()
    benchmark(_numpy_rk4_batch, x, tau, 0.02)


def _issue_case(duration: float = 600.0, controller: Any = PID) -> Any:
    return simulate(V, TH, controller, dt=0.02, control_dt=0.02, duration=duration)


@pytest.mark.benchmark(group="closed_loop")
def test_closed_loop_600s_rust(benchmark: Any) -> None:
    benchmark.pedantic(_issue_case, rounds=15, warmup_rounds=1)


@pytest.mark.benchmark(group="closed_loop")
def test_closed_loop_600s_rust_4_channels(benchmark: Any) -> None:
    benchmark.pedantic(
        lambda: simulate(V, TH, PID, dt=0.02, control_dt=0.02, duration=600.0, channels=["t", "north", "east", "psi"]),
        rounds=15,
        warmup_rounds=1,
    )


def _numpy_closed_loop(n_steps: int) -> np.ndarray:
    h = 0.02
    t_mat = TH.configuration_matrix()
    pinv = np.linalg.pinv(t_mat)
    kp, ki, kd = np.array(PID.kp), np.array(PID.ki), np.array(PID.kd)
    tc = np.array([5.0, 5.0, 3.0, 3.0, 4.0, 4.0])
    x = np.zeros(6)
    x[:3] = [2.0, -1.0, 0.05]
    integ = np.zeros(3)
    f = np.zeros(6)
    for _ in range(n_steps):
        c, s = math.cos(x[2]), math.sin(x[2])
        rt = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        e = rt @ (-x[:3])
        integ += e * h
        tau_c = kp @ e + ki @ integ - kd @ x[3:]  # Pid.kp/ki/kd are (3, 3) gain matrices
        f_cmd = pinv @ tau_c
        tau = t_mat @ f
        x = _numpy_rk4_batch(x[None, :], tau[None, :], h)[0]
        f += (f_cmd - f) * (h / tc)
    return x


@pytest.mark.benchmark(group="closed_loop")
def test_closed_loop_numpy_3000_steps(benchmark: Any) -> None:
    benchmark.pedantic(_numpy_closed_loop, args=(3000,), rounds=3, warmup_rounds=0)


def _one_step_calls(n: int) -> None:
    for _ in range(n):
        simulate(V, TH, PID, dt=0.02, control_dt=0.02, duration=0.02)


@pytest.mark.benchmark(group="fixed")
def test_simulate_one_step_100_calls(benchmark: Any) -> None:
    benchmark.pedantic(_one_step_calls, args=(100,), rounds=100, warmup_rounds=2)


def _trivial(meas: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    return meas["thrust"], meas["alpha"]


@pytest.mark.benchmark(group="hook")
def test_hook_3000_steps(benchmark: Any) -> None:
    benchmark.pedantic(_issue_case, args=(60.0, _trivial), rounds=15, warmup_rounds=1)


@pytest.mark.benchmark(group="hook")
def test_pid_3000_steps(benchmark: Any) -> None:
    benchmark.pedantic(_issue_case, args=(60.0,), rounds=15, warmup_rounds=1)


# ---- dploop: one control sample of the whole DP loop (supply, body PID, pinv, state feedback)
DP_ETA, DP_NU, DP_REF = np.array([1.0, -2.0, 0.05]), np.array([0.1, -0.05, 0.001]), np.zeros(3)


def _dp_loop() -> Any:
    from marine.dp import DpLoop

    return DpLoop(V, TH, control_dt=0.1, law=Pid.from_bandwidth(V, [0.05, 0.05, 0.06], 0.9))


@pytest.mark.benchmark(group="dploop")
def test_dploop_step_rust_1000_calls(benchmark: Any) -> None:
    dp = _dp_loop()

    def run() -> None:
        for _ in range(CALLS):
            dp.step(DP_REF, eta=DP_ETA, nu=DP_NU)

    benchmark.pedantic(run, rounds=100, warmup_rounds=2)


@pytest.mark.benchmark(group="dploop")
def test_dploop_step_python_blocks_1000_calls(benchmark: Any) -> None:
    """The sample composed in Python: Pid.step, then unweighted pseudo-inverse thrusts in numpy (the
    same work as the loop's weighted pseudo-inverse, not the same numbers)."""
    pid = Pid.from_bandwidth(V, [0.05, 0.05, 0.06], 0.9, h=0.1)
    pinv = np.linalg.pinv(TH.configuration_matrix())

    def run() -> None:
        for _ in range(CALLS):
            pinv @ pid.step(eta=DP_ETA, nu=DP_NU, eta_d=DP_REF)

    benchmark.pedantic(run, rounds=20, warmup_rounds=1)


@pytest.mark.benchmark(group="dploop_batch")
def test_dploop_batch_1000_rust(benchmark: Any) -> None:
    from marine.dp import DpLoopBatch

    b = DpLoopBatch(_dp_loop(), N)
    eta, nu, ref = np.tile(DP_ETA, (N, 1)), np.tile(DP_NU, (N, 1)), np.zeros((N, 3))
    benchmark(lambda: b.step(ref, eta=eta, nu=nu))


@pytest.mark.benchmark(group="dploop_batch")
def test_dploop_1000_single_steps(benchmark: Any) -> None:
    loops = [_dp_loop() for _ in range(N)]
    benchmark(lambda: [dp.step(DP_REF, eta=DP_ETA, nu=DP_NU) for dp in loops])
