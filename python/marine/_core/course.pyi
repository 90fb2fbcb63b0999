# Stubs of marine._core.course (crates/marine-py/src/course.rs): heading autopilots, zig-zag, course keeping.

from collections.abc import Sequence
from typing import Literal, final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

@final
class Nomoto:
    @property
    def k(self) -> float: ...
    @property
    def t(self) -> float: ...

@final
class PidHeadingGains:
    @property
    def kp(self) -> float: ...
    @property
    def kd(self) -> float: ...
    @property
    def ki(self) -> float: ...

def nomoto_from_naval(speed: float) -> Nomoto: ...
def pid_heading_gains(
    k: float, t: float, w_n: float, zeta: float | None = None, integral_ratio: float | None = None
) -> PidHeadingGains: ...

@final
class HeadingReference:
    def __new__(
        cls, w: float, zeta: float, r_max: float, a_max: float, h: float, psi0: float | None = None
    ) -> HeadingReference: ...
    def step(self, psi_ref: float) -> _F64: ...
    def run(self, psi_ref: _F64) -> _F64: ...

@final
class PidHeading:
    def __new__(
        cls,
        k: float,
        t: float,
        w_n: float,
        h: float,
        zeta: float | None = None,
        integral_ratio: float | None = None,
        max_angle: float | None = None,
    ) -> PidHeading: ...
    def step(self, psi: float, r: float, psi_d: float, r_d: float | None = None, a_d: float | None = None) -> float: ...
    def run(self, psi: _F64, r: _F64, psi_d: _F64, r_d: _F64, a_d: _F64) -> _F64: ...
    @property
    def gains(self) -> PidHeadingGains: ...

@final
class HeadingSmc:
    def __new__(
        cls,
        k: float,
        t: float,
        lam: float,
        k_d: float,
        k_sigma: float,
        phi: float,
        h: float,
        max_angle: float | None = None,
    ) -> HeadingSmc: ...
    def step(self, psi: float, r: float, psi_d: float, r_d: float | None = None, a_d: float | None = None) -> float: ...
    def run(self, psi: _F64, r: _F64, psi_d: _F64, r_d: _F64, a_d: _F64) -> _F64: ...
    @property
    def surface(self) -> float: ...
    def boundary_layer_poles(self) -> tuple[float, float, float]: ...

def zigzag(
    speed: float,
    delta: float,
    psi_switch: float,
    *,
    h: float,
    duration: float,
    decimate: int,
    nomoto: tuple[float, float] | None,
    max_angle: float,
    max_rate: float,
    time_constant: float,
) -> ZigZag: ...

@final
class ZigZag:
    @property
    def channels(self) -> list[str]: ...
    @property
    def data(self) -> _F64: ...
    @property
    def reversal_times(self) -> list[float]: ...
    @property
    def overshoots(self) -> list[float]: ...
    @property
    def initial_turning_time(self) -> float | None: ...
    @property
    def period(self) -> float | None: ...

@final
class AutopilotSpec:
    def __new__(
        cls,
        *,
        plant: Literal["naval", "nomoto"],
        nomoto_k: float,
        nomoto_t: float,
        speed: float,
        controller: Literal["pid", "smc"],
        w_n: float,
        zeta: float,
        integral_ratio: float,
        smc_lambda: float,
        smc_k_d: float,
        smc_k_sigma: float,
        smc_phi: float,
        filter: Literal["none", "notch", "adaptive_notch", "ekf"],
        notch_zeta: float,
        t_lp: float,
        ekf_lambda: float,
        ekf_q_r: float,
        ekf_q_b: float,
        ref_w: float,
        ref_zeta: float,
        r_max: float,
        a_max: float,
        changes: Sequence[tuple[float, float]],
        hs: float,
        t1: float,
        chi: float,
        yaw_rao: float,
        n_components: int,
        w_min: float,
        w_max: float,
        roll_waves: bool,
        compass_sigma: float,
        compass_every: int,
        max_angle: float,
        max_rate: float,
        time_constant: float,
        h: float,
        duration: float,
        t_metrics: float,
        decimate: int,
    ) -> AutopilotSpec: ...

@final
class AutopilotMetrics:
    @property
    def rms_heading_error(self) -> float: ...
    @property
    def rms_rudder(self) -> float: ...
    @property
    def rms_rudder_rate(self) -> float: ...
    @property
    def max_rudder(self) -> float: ...
    @property
    def rms_estimate_error(self) -> float: ...
    @property
    def std_psi_w(self) -> float: ...
    @property
    def course_change_overshoot(self) -> float: ...
    @property
    def omega_e_peak(self) -> float: ...
    @property
    def omega_hat_final(self) -> float: ...
    @property
    def nomoto_k(self) -> float: ...
    @property
    def nomoto_t(self) -> float: ...

@final
class AutopilotRun:
    @property
    def metrics(self) -> AutopilotMetrics: ...
    @property
    def channels(self) -> list[str]: ...
    @property
    def series(self) -> _F64: ...

def autopilot_run(spec: AutopilotSpec, seed: int) -> AutopilotRun: ...
def autopilot_batch(specs: list[AutopilotSpec], seeds: list[int], threads: int) -> list[AutopilotRun]: ...
