"""Rust discrete LTI controller against scipy.signal.cont2discrete + dlsim."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import cont2discrete, dlsim

from marine import ConfigError, NumericalError
from marine.rrd import DesiredSensitivity, DiscreteController, RollPlant, imc_controller

PLANT = RollPlant.naval_15kn()
WS = 1.1135
SDES = DesiredSensitivity.from_spec(0.5, 0.3, WS, 0.75 * WS, 1.25 * WS)


def _random_system(seed: int, n: int = 4) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) - 3 * np.eye(n)
    return A, rng.normal(size=(n, 2)), rng.normal(size=(1, n)), rng.normal(size=(1, 2))


@pytest.mark.parametrize("method", ["zoh", "tustin"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_matrices_and_response_match_scipy(method: str, seed: int) -> None:
    A, B, C, D = _random_system(seed)
    ts = 0.1
    ref = cont2discrete((A, B, C, D), ts, method="zoh" if method == "zoh" else "bilinear")
    ctrl = DiscreteController(A, B, C, D, ts, method)  # type: ignore[arg-type]
    m = ctrl.matrices()
    for got, want in zip((m.A, m.B, m.C, m.D), ref[:4], strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12)
    rng = np.random.default_rng(seed + 10)
    u = rng.normal(size=(300, 2))
    _, y_ref, _ = dlsim((*ref[:4], ts), u)
    np.testing.assert_allclose(ctrl.run(u), y_ref, rtol=1e-9, atol=1e-11)


def test_imc_rate_controller_sample_by_sample() -> None:
    c = imc_controller(PLANT, SDES, [0.8, 0.15, 1.5, 2.0])
    ts = 0.05
    d = DiscreteController.from_controller(c, ts, "tustin", feedback="rate")
    A, B, Cm, Dm = c.c_phidot.ss()
    ref = cont2discrete((A, B, -Cm, -Dm), ts, method="bilinear")
    p = np.sin(0.9 * np.arange(400) * ts)
    _, u_ref, _ = dlsim((*ref[:4], ts), p)
    u = np.array([d.step(v) for v in p])
    np.testing.assert_allclose(u, u_ref[:, 0], rtol=1e-9, atol=1e-12)
    # steady state of a sinusoid: amplitude |C_phidot(j w_d)| (Tustin maps w to its prewarped w_d)
    w = 0.9
    wd = 2 / ts * np.tan(w * ts / 2)
    tail = u[-100:]
    assert np.max(np.abs(tail)) == pytest.approx(abs(c.c_phidot.freqresp([wd])[0]), rel=0.02)
    d.reset()
    assert np.all(d.state == 0)


def test_bad_input_raises() -> None:
    A, B, C, D = _random_system(1)
    with pytest.raises(ConfigError, match="ts"):
        DiscreteController(A, B, C, D, 0.0)
    with pytest.raises(ConfigError, match="method"):
        DiscreteController(A, B, C, D, 0.1, "euler")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="D"):
        DiscreteController(A, B, C, np.zeros((2, 2)), 0.1)
    ctrl = DiscreteController(A, B, C, D, 0.1)
    with pytest.raises(ConfigError):
        ctrl.step(1.0)  # 2 inputs: not SISO
    siso = DiscreteController([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.1)
    with pytest.raises(ConfigError, match="finite"):
        siso.step(float("nan"))
    with pytest.raises(NumericalError, match="singular"):
        DiscreteController([[20.0]], [[1.0]], [[1.0]], [[0.0]], 0.1, "tustin")
