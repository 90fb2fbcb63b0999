# Stubs of marine._core.studies (crates/marine-py/src/studies/): the thesis experiments.

from collections.abc import Sequence
from typing import Any, Literal, final

import numpy as np
import numpy.typing as npt

from marine._core.rrd import DiscreteLti
from marine._core.vessel import Thrusters, Vessel3

_F64 = npt.NDArray[np.float64]

# ---- fin/rudder (studies/fin_rudder.rs, fin_rudder_batch.rs)
@final
class FinRudderSpec:
    def __new__(
        cls,
        *,
        speed: float,
        seas: Sequence[tuple[float, float]],
        chis: Sequence[float],
        h: float,
        duration: float,
        t_on: float,
        t_step: float,
        psi_ref: float,
        heading_reference: tuple[float, float, float, float] | None,
        record_every: int,
        rudder_max_angle: float,
        rudder_max_rate: float,
        rudder_time_constant: float,
        fin_limits: Literal["angle", "force"],
        fin_max_angle: float,
        fin_max_rate: float,
        fin_max_force: float,
        fin_max_force_rate: float,
        fin_time_constant: float,
        rao_w0: float,
        roll_w_max: float,
        disturbance: Literal["filter", "rao"],
        filter_lambda: float,
        yaw_rate_ratio: float,
        rao_n: int,
        rao_w_min: float,
        rao_w_max: float,
        smc_lambda: tuple[float, float],
        smc_epsilon: tuple[float, float],
        smc_bandwidth: tuple[float, float],
        smc_eta: tuple[float, float],
        smc_rho_f: float,
        smc_d_f: tuple[float, float],
        smc_delta_g: float,
        w_sigma_factor: float,
        nominal_delta_f: float,
        nominal_delta_g: tuple[float, float],
        pid: tuple[float, float, float],
        fin_pd: tuple[float, float],
    ) -> FinRudderSpec: ...

@final
class FinRudderMetrics:
    @property
    def rsr_phi(self) -> float: ...
    @property
    def rsr_p(self) -> float: ...
    @property
    def rms_phi(self) -> float: ...
    @property
    def rms_phi_open(self) -> float: ...
    @property
    def rms_p(self) -> float: ...
    @property
    def rms_p_open(self) -> float: ...
    @property
    def max_rudder_angle(self) -> float: ...
    @property
    def max_rudder_rate(self) -> float: ...
    @property
    def max_fin_force(self) -> float: ...
    @property
    def max_fin_force_rate(self) -> float: ...
    @property
    def target_rms_phi(self) -> float: ...
    @property
    def omega_e(self) -> float: ...

@final
class FinRudderRun:
    @property
    def metrics(self) -> FinRudderMetrics: ...
    @property
    def series(self) -> FinRudderSeries | None: ...

@final
class FinRudderSeries:
    @property
    def t(self) -> _F64: ...
    @property
    def x(self) -> _F64: ...
    @property
    def psi_d(self) -> _F64: ...
    @property
    def u(self) -> _F64: ...
    @property
    def u_cmd(self) -> _F64: ...
    @property
    def w(self) -> _F64: ...
    @property
    def s(self) -> _F64: ...
    @property
    def k(self) -> _F64: ...
    @property
    def eps(self) -> _F64: ...
    @property
    def eta(self) -> _F64: ...
    @property
    def rms_phi(self) -> float: ...
    @property
    def rms_p(self) -> float: ...
    @property
    def peak_u(self) -> list[float]: ...
    @property
    def peak_rate(self) -> list[float]: ...
    @property
    def limits(self) -> list[list[float]] | None: ...

@final
class RollDampAnalysis:
    @property
    def relative_degree(self) -> list[int]: ...
    @property
    def decoupling(self) -> list[list[float]]: ...
    @property
    def det(self) -> float: ...
    @property
    def rcond(self) -> float: ...
    @property
    def geometry_det(self) -> float: ...
    @property
    def cos_phi(self) -> float: ...
    @property
    def eta_row(self) -> list[float]: ...
    @property
    def eta_row_generic(self) -> list[float]: ...
    @property
    def lg_eta(self) -> float: ...
    @property
    def zd_a(self) -> float: ...
    @property
    def zd_b(self) -> float: ...
    @property
    def zd_residual_rms(self) -> float: ...
    @property
    def zd_q_max(self) -> float: ...
    @property
    def zd_eta(self) -> _F64: ...
    @property
    def zd_q(self) -> _F64: ...
    @property
    def minimum_phase(self) -> bool: ...
    @property
    def g(self) -> list[list[float]]: ...

@final
class FinRudderSetup:
    @property
    def hs(self) -> float: ...
    @property
    def t1(self) -> float: ...
    @property
    def chi(self) -> float: ...
    @property
    def target_phi(self) -> float: ...
    @property
    def target_p(self) -> float: ...
    @property
    def omega_e(self) -> float: ...
    @property
    def gains(self) -> list[float]: ...
    @property
    def w_std(self) -> list[float]: ...

@final
class FinRudderStudy:
    @property
    def case(self) -> list[int]: ...
    @property
    def seed(self) -> list[int]: ...
    @property
    def law(self) -> list[int]: ...
    @property
    def rms_phi_c(self) -> _F64: ...
    @property
    def rms_phi_u(self) -> _F64: ...
    @property
    def rms_p_c(self) -> _F64: ...
    @property
    def rms_p_u(self) -> _F64: ...
    @property
    def rsr_phi(self) -> _F64: ...
    @property
    def rsr_p(self) -> _F64: ...
    @property
    def peak_rudder(self) -> _F64: ...
    @property
    def peak_fin(self) -> _F64: ...
    @property
    def peak_rudder_rate(self) -> _F64: ...
    @property
    def peak_fin_rate(self) -> _F64: ...

def fin_rudder_analyse(speed: float, x0: _F64, eta_max: float, n: int) -> RollDampAnalysis: ...
def fin_rudder_setups(spec: FinRudderSpec) -> list[FinRudderSetup]: ...
def fin_rudder_run(spec: FinRudderSpec, case: int, law: int, seed: int) -> FinRudderSeries: ...
def fin_rudder_study(spec: FinRudderSpec, seeds: list[int], threads: int) -> FinRudderStudy: ...
def fin_rudder_batch(
    specs: list[FinRudderSpec], laws: list[int], seeds: list[int], threads: int
) -> list[FinRudderRun]: ...

# ---- RRD evaluation (studies/rrd_eval.rs)
def rrd_evaluate(
    chi: float,
    seed: int,
    controller: DiscreteLti | None = None,
    speed: float | None = None,
    hs: float | None = None,
    t1: float | None = None,
    w0: float | None = None,
    zeta: float | None = None,
    n_components: int | None = None,
    omega_min: float | None = None,
    omega_max: float | None = None,
    duration: float | None = None,
    h: float | None = None,
    ts: float | None = None,
    autopilot_kp: float | None = None,
    autopilot_kd: float | None = None,
    max_angle: float | None = None,
    max_rate: float | None = None,
    time_constant: float | None = None,
    feedback: Literal["rate", "angle"] | None = None,
) -> tuple[_F64, _F64, _F64, _F64, _F64, _F64]: ...

# ---- fault campaign (studies/fdi_campaign.rs)
@final
class FdiPlant:
    def __new__(cls, vessel: Vessel3, thrusters: Thrusters) -> FdiPlant: ...

def fdi_campaign_design(spec: dict[str, Any] | None, threads: int, plant: FdiPlant | None = None) -> dict[str, Any]: ...
def fdi_campaign(
    spec: dict[str, Any] | None,
    threads: int,
    design: dict[str, Any] | None = None,
    plant: FdiPlant | None = None,
) -> tuple[dict[str, npt.NDArray[Any]], dict[str, Any]]: ...
def fdi_campaign_run(
    seed: int,
    thruster: int | None,
    stall: float | None,
    reconfigure: bool,
    spec: dict[str, Any] | None,
    design: dict[str, Any] | None = None,
    plant: FdiPlant | None = None,
) -> tuple[dict[str, _F64], dict[str, Any]]: ...
def fdi_stall_value(thruster: int, fraction: float) -> float: ...
def fdi_campaign_check(spec: dict[str, Any] | None = None) -> None: ...
def fdi_campaign_defaults() -> dict[str, dict[str, Any]]: ...

# ---- DP case studies (studies/dp_cs3.rs, dp_fullscale.rs)
def run_cs3_case(
    case: int,
    law: str,
    seed: int,
    estimator: str | None = None,
    allocation: str | None = None,
    duration: float | None = None,
    control_dt: float | None = None,
    gains: str | None = None,
    omega_v: float | None = None,
    surface_root: float | None = None,
    omega_i: float | None = None,
    setting: str | None = None,
    slow_loads: bool | None = None,
    qp_solver: str | None = None,
) -> tuple[list[str], _F64]: ...
def run_fullscale_case(
    vessel: str,
    law: str,
    seed: int,
    duration: float | None = None,
    hs: float | None = None,
    wind_speed: float | None = None,
    current_speed: float | None = None,
    free_azimuths: bool | None = None,
) -> tuple[list[str], _F64]: ...
