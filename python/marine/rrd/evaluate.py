"""Time-domain rudder-roll-damping evaluation on the nonlinear naval vessel (thesis Sec 3.1.8).

Per-step work is in Rust (``marine._core.studies.rrd_evaluate``, ``marine_core::studies::rrd_eval``): the MSS
4-DOF naval vessel at 15 kn, wave-induced roll of the seakeeping model (eq 3.19, RAO eq 3.16,
MPM spectrum) added to the vessel's roll by motion superposition (thesis Fig 2.1), a PD heading
autopilot, the RRD controller (:class:`~marine.rrd.discrete.DiscreteController`, roll-rate
feedback, sampled at ``ts``) and the rudder machinery (40 deg, 20 deg/s, lag 0.1 s).
RR(phi) = 100 (1 - rms(phi_cl) / rms(phi_ol)), open loop = same seed with the autopilot only.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt

from marine import _core, metrics
from marine._core.studies import RrdRun
from marine.metrics import rms
from marine.rrd.discrete import DiscreteController
from marine.seakeeping import KNOT, WAVE_OMEGA_MAX

F64 = npt.NDArray[np.float64]

__all__ = ["RrdRun", "roll_reduction", "run_rrd", "rms"]


def roll_reduction(run_cl: RrdRun, run_ol: RrdRun) -> float:
    """RR(phi) = 100 (1 - rms(phi_cl) / rms(phi_ol)), in percent (Sec 3.1.8): the
    :func:`marine.metrics.roll_reduction` of the two runs' roll."""
    return metrics.roll_reduction(run_cl.phi, run_ol.phi)


def run_rrd(
    chi: float,
    seed: int,
    controller: DiscreteController | None = None,
    *,
    duration: float = 600.0,
    h: float = 0.02,
    ts: float = 0.1,
    hs: float = 1.0,
    t1: float = 7.5,
    w0: float = 0.95718,
    zeta: float = 0.122,
    speed: float = 15.0 * KNOT,
    n_components: int = 400,
    omega_max: float = WAVE_OMEGA_MAX,
    autopilot_kp: float = 1.0,
    autopilot_kd: float = 10.0,
    max_angle: float = math.radians(40.0),
    max_rate: float = math.radians(20.0),
    time_constant: float = 0.1,
    feedback: Literal["rate", "angle"] = "rate",
) -> RrdRun:
    """Simulate one run.

    Parameters
    ----------
    chi : encounter angle, rad (0 following, pi/2 beam, pi head seas).
    seed : seed of the wave components (frequencies within bins and phases).
    controller : RRD controller (``DiscreteController.from_controller(c, ts, feedback="rate")``,
        its ``ts`` equal to ``ts``); ``None`` = autopilot only (open loop).
    duration, h, ts : simulated time, integration step, controller sampling time, s.
    hs, t1 : MPM significant wave height (m) and mean period (s).
    w0, zeta : seakeeping roll natural frequency (rad/s) and damping ratio of the wave-roll model.
    speed : forward speed, m/s. n_components : wave components on [0.2, ``omega_max``] rad/s.
    omega_max : upper wave-frequency cut-off, rad/s (default the shared
        :data:`marine.seakeeping.WAVE_OMEGA_MAX`).
    autopilot_kp, autopilot_kd : PD heading autopilot ``delta_ap = kp psi + kd r`` (rad/rad, s).
    max_angle, max_rate, time_constant : rudder machinery (rad, rad/s, s).
    feedback : measurement fed to the controller, total roll rate (``"rate"``, for
        ``from_controller(..., feedback="rate")``) or roll angle (``"angle"``).

    Returns
    -------
    RrdRun
        Frozen result with ``t`` (s), ``phi``, ``phi_wave``, ``delta`` (rad), ``delta_rate``
        (rad/s) and ``psi`` (rad), one sample per integration step.
    """
    lti = None if controller is None else controller._lti  # noqa: SLF001 - same package
    return _core.studies.rrd_evaluate(
        chi,
        seed,
        lti,
        speed=speed,
        hs=hs,
        t1=t1,
        w0=w0,
        zeta=zeta,
        n_components=n_components,
        omega_max=omega_max,
        duration=duration,
        h=h,
        ts=ts,
        autopilot_kp=autopilot_kp,
        autopilot_kd=autopilot_kd,
        max_angle=max_angle,
        max_rate=max_rate,
        time_constant=time_constant,
        feedback=feedback,
    )
