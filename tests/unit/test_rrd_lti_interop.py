"""The roll-damping design takes and gives python-control and scipy LTI objects (issue 19 §3.6)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal as sig

import marine
from marine.rrd import (
    DesiredSensitivity,
    DiscreteController,
    RollPlant,
    RrdController,
    TransferFunction,
    imc_controller,
)
from marine.rrd.tf import as_transfer_function, closed_loop_poles

W = np.logspace(-2, 1, 50)
WS = 1.1135
SDES = DesiredSensitivity.from_spec(0.5, 0.3, WS, 0.75 * WS, 1.25 * WS)


def _plant() -> RollPlant:
    return RollPlant.naval_15kn()


def _close(a: TransferFunction, b: TransferFunction) -> None:
    # same frequency response: the coefficient scaling of a conversion may differ, the system may not
    np.testing.assert_allclose(a.freqresp(W), b.freqresp(W), rtol=1e-9, atol=1e-14)


def test_scipy_forms_convert_to_the_same_system() -> None:
    g = _plant()
    ref = TransferFunction(g.num, g.den)
    _close(as_transfer_function(sig.TransferFunction(g.num, g.den)), ref)
    _close(as_transfer_function(sig.lti(*ref.ss())), ref)  # StateSpace
    _close(as_transfer_function(sig.TransferFunction(g.num, g.den).to_zpk()), ref)
    _close(as_transfer_function((g.num, g.den)), ref)
    _close(as_transfer_function(g.to_scipy()), ref)


def test_design_accepts_scipy_plant_and_controller() -> None:
    g = _plant()
    ctrl = imc_controller(g, SDES)
    # the closed loop is the same whichever type carries the plant and the controller
    p_ref = np.sort_complex(ctrl.closed_loop_poles(g))
    p_sc = np.sort_complex(ctrl.closed_loop_poles(g.to_scipy()))
    np.testing.assert_allclose(p_sc, p_ref, rtol=1e-9)
    np.testing.assert_allclose(ctrl.sensitivity(g.to_scipy(), W), ctrl.sensitivity(g, W), rtol=1e-12)
    again = RrdController(ctrl.to_scipy(), "again")
    _close(again.c_phi, ctrl.c_phi)
    np.testing.assert_allclose(np.sort_complex(closed_loop_poles(ctrl.to_scipy(), g.to_scipy())), p_ref, rtol=1e-9)


def test_discrete_controller_from_a_scipy_system() -> None:
    # a first-order lag 1/(s + 1) sampled by ZOH: y[k+1] = e^-h y[k] + (1 - e^-h) u[k]
    h = 0.1
    d = DiscreteController.from_transfer_function(sig.TransferFunction([1.0], [1.0, 1.0]), h)
    out = [d.step(1.0) for _ in range(30)]
    expected = 1.0 - np.exp(-h * np.arange(30))
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)


def test_other_objects_and_mimo_are_config_errors() -> None:
    with pytest.raises(marine.ConfigError, match="system"):
        as_transfer_function("1/(s+1)")
    mimo = sig.lti(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(marine.ConfigError, match="SISO"):
        as_transfer_function(mimo)


def test_python_control_round_trip() -> None:
    control = pytest.importorskip("control")
    g = _plant()
    ctrl = imc_controller(g, SDES)
    tf_c = g.to_control()
    assert isinstance(tf_c, control.TransferFunction)
    _close(as_transfer_function(tf_c), TransferFunction(g.num, g.den))
    ss_c = control.ss(tf_c)
    _close(as_transfer_function(ss_c), TransferFunction(g.num, g.den))
    # python-control's own closed loop agrees with the design's poles
    loop = control.feedback(tf_c, ctrl.to_control())
    np.testing.assert_allclose(
        np.sort_complex(control.poles(loop)), np.sort_complex(ctrl.closed_loop_poles(g)), rtol=1e-6
    )
    assert ctrl.is_stable(ss_c) == ctrl.is_stable(g)
    with pytest.raises(marine.ConfigError, match="continuous"):
        as_transfer_function(control.tf([1.0], [1.0, 0.5], 0.1))
