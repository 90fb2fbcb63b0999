"""Rudder roll damping (thesis Sec 3.1): linear rudder-to-roll model, fundamental limits,
IMC and optimised controller design, an LQG benchmark and a discrete-time controller (Rust).

Design and analysis are numpy/scipy (frequency responses on grids, polynomials); per-sample
controller evaluation is in Rust (:class:`marine.rrd.discrete.DiscreteController`).
"""

from __future__ import annotations

from marine.rrd.discrete import DiscreteController
from marine.rrd.imc import (
    TAU_H_DEFAULT,
    DesiredSensitivity,
    LoopAnalysis,
    RrdController,
    analyse_loop,
    imc_controller,
    loop_gain,
    min_zeta_d,
)
from marine.rrd.limits import (
    LimitAssessment,
    assess_specification,
    band_m2_bound,
    poisson_kernel,
    rect_bound,
    theta_q,
    triangle_bound,
    triangle_coefficients,
)
from marine.rrd.plant import RollPlant, k_roll_estimate
from marine.rrd.tf import TransferFunction, as_transfer_function, closed_loop_poles

__all__ = [
    "TAU_H_DEFAULT",
    "DesiredSensitivity",
    "DiscreteController",
    "LimitAssessment",
    "LoopAnalysis",
    "RollPlant",
    "RrdController",
    "TransferFunction",
    "analyse_loop",
    "as_transfer_function",
    "assess_specification",
    "band_m2_bound",
    "closed_loop_poles",
    "imc_controller",
    "k_roll_estimate",
    "loop_gain",
    "min_zeta_d",
    "poisson_kernel",
    "rect_bound",
    "theta_q",
    "triangle_bound",
    "triangle_coefficients",
]
