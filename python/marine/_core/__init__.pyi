# Hand-written stubs of the Rust extension marine._core, checked by `python -m mypy.stubtest marine._core`.
# One stub file per submodule (`marine._core.<name>` = crates/marine-py/src/<name>.rs, the binding of
# `marine_core::<name>`); this file holds the top-level constants and the domains not yet split.

from collections.abc import Sequence
from typing import Any, Literal, final

import numpy as np
import numpy.typing as npt

from marine._core import current as current
from marine._core import disturbance as disturbance
from marine._core import fdi as fdi
from marine._core import integrate as integrate
from marine._core import kinematics as kinematics
from marine._core import math as math
from marine._core import naval as naval
from marine._core import parallel as parallel
from marine._core import quaternion as quaternion
from marine._core import rolldamp as rolldamp
from marine._core import rrd as rrd
from marine._core import seakeeping as seakeeping
from marine._core import studies as studies
from marine._core import waves as waves
from marine._core import wind as wind
from marine._core.waves import WaveField
from marine._core.wind import WindLoadModel

_F64 = npt.NDArray[np.float64]
_B = npt.NDArray[np.bool_]
_Gain3 = float | Sequence[float] | Sequence[Sequence[float]] | _F64

__version__: str
G: float
RHO_WATER: float
RHO_AIR: float

# ---- vessel (vessel.rs) ------------------------------------------------------------------
@final
class Vessel3:
    def __new__(cls, name: str, length: float, M: _F64, D: _F64) -> Vessel3: ...
    @staticmethod
    def builtin(name: str, surge_blend: str | None = None) -> Vessel3: ...
    @property
    def surge_blend(self) -> str | None: ...
    @property
    def name(self) -> str: ...
    @property
    def length(self) -> float: ...
    @property
    def M(self) -> _F64: ...  # noqa: N802
    @property
    def D(self) -> _F64: ...  # noqa: N802
    @property
    def nonlinear(self) -> bool: ...
    def linearised_damping(self) -> _F64: ...
    def state_dot(self, x: _F64, tau: _F64, v_c_n: _F64 | None = None) -> _F64: ...
    def rk4_step(self, x: _F64, tau: _F64, h: float, v_c_n: _F64 | None = None) -> _F64: ...
    def hydro_forces(self, nu_r: _F64) -> _F64: ...

@final
class VesselBatch:
    def __new__(cls, vessel: Vessel3, n: int) -> VesselBatch: ...
    @property
    def n(self) -> int: ...
    def step(self, x: _F64, tau: _F64, h: float, v_c_n: _F64 | None = None) -> None: ...

@final
class Thruster:
    def __new__(
        cls,
        name: str,
        kind: str,
        l_x: float,
        l_y: float,
        f_min: float,
        f_max: float,
        time_constant: float = 0.0,
        alpha0: float | None = None,
        alpha_min: float = ...,
        alpha_max: float = ...,
        alpha_rate_max: float = 0.0,
    ) -> Thruster: ...
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def l_x(self) -> float: ...
    @property
    def l_y(self) -> float: ...
    @property
    def f_min(self) -> float: ...
    @property
    def f_max(self) -> float: ...
    @property
    def time_constant(self) -> float: ...
    @property
    def alpha0(self) -> float: ...
    @property
    def alpha_min(self) -> float: ...
    @property
    def alpha_max(self) -> float: ...
    @property
    def alpha_rate_max(self) -> float: ...

@final
class Thrusters:
    def __new__(cls, thrusters: Sequence[Thruster]) -> Thrusters: ...
    @staticmethod
    def from_lists(
        names: list[str],
        kinds: list[str],
        l_x: list[float],
        l_y: list[float],
        f_min: list[float],
        f_max: list[float],
        time_constant: list[float],
        alpha0: list[float],
        alpha_min: list[float],
        alpha_max: list[float],
        alpha_rate_max: list[float],
    ) -> Thrusters: ...
    @property
    def thrusters(self) -> list[Thruster]: ...
    @staticmethod
    def supply_table_4_1(alpha5: float, alpha6: float) -> Thrusters: ...
    @staticmethod
    def cybership3() -> Thrusters: ...
    @staticmethod
    def osv() -> Thrusters: ...
    def __len__(self) -> int: ...
    @property
    def names(self) -> list[str]: ...
    def specs(self) -> dict[str, list[Any]]: ...
    def add_fault(
        self, thruster: int, kind: str, t_start: float, t_end: float = ..., value: float | None = None
    ) -> None: ...
    def step(self, t: float, dt: float, f_cmd: _F64, alpha_cmd: _F64) -> None: ...
    def run_commands(self, t0: float, dt: float, f_cmd: _F64, alpha_cmd: _F64) -> tuple[_F64, _F64, _F64]: ...
    @property
    def thrust(self) -> _F64: ...
    @property
    def thrust_delivered(self) -> _F64: ...
    @property
    def alpha(self) -> _F64: ...
    def tau(self) -> _F64: ...
    def configuration_matrix(self) -> _F64: ...

def configuration_matrix(alpha: _F64, l_x: _F64, l_y: _F64) -> _F64: ...
def froude_scale(mat: _F64, lam: float, is_damping: bool) -> _F64: ...

# ---- sim (sim.rs) ------------------------------------------------------------------------
@final
class BasicEnvironment:
    def __new__(
        cls,
        current_speed: float = 0.0,
        current_direction: float = 0.0,
        bias_mean: float | Sequence[float] | None = None,
        bias_noise: float | Sequence[float] | None = None,
        bias_time_constant: float | Sequence[float] | None = None,
        wf_w0: float | Sequence[float] | None = None,
        wf_lambda: float | Sequence[float] | None = None,
        wf_sigma: float | Sequence[float] | None = None,
        wind_speed: float = 0.0,
        wind_direction_from: float = 0.0,
        wind_ship_type: str = "offshore_supply_vessel",
        wind_areas: list[float] | None = None,
    ) -> BasicEnvironment: ...

@final
class SensorSpec:
    def __new__(
        cls,
        name: str,
        rate_hz: float,
        noise_std: list[float],
        bias: list[float] | None = None,
        random_walk: list[float] | None = None,
        dropouts: list[tuple[float, float]] | None = None,
    ) -> SensorSpec: ...

def simulate(
    vessel: Vessel3,
    thrusters: Thrusters,
    controller: Any,
    environment: BasicEnvironment | None = None,
    setpoints: _F64 | None = None,
    *,
    dt: float,
    control_dt: float,
    duration: float,
    decimate: int = 1,
    seed: int = 0,
    eta0: _F64 | None = None,
    nu0: _F64 | None = None,
    gnss: SensorSpec | None = None,
    compass: SensorSpec | None = None,
    velocity: SensorSpec | None = None,
    channels: list[str] | None = None,
    tau_ext: _F64 | None = None,
    tau_ext_t: _F64 | None = None,
) -> tuple[tuple[str, ...], _F64]: ...

@final
class DpJob:
    def __new__(
        cls,
        vessel: Vessel3,
        thrusters: Thrusters,
        controller: Pid | DpLoop,
        environment: BasicEnvironment,
        setpoints: _F64,
        *,
        dt: float,
        control_dt: float,
        duration: float,
        decimate: int = 1,
        seed: int = 0,
        eta0: _F64 | None = None,
        nu0: _F64 | None = None,
        gnss: SensorSpec | None = None,
        compass: SensorSpec | None = None,
        velocity: SensorSpec | None = None,
        t0: float = 0.0,
        record: bool = False,
    ) -> DpJob: ...

def simulate_dp_batch(jobs: list[DpJob], threads: int) -> list[dict[str, Any]]: ...

DP_METRIC_NAMES: list[str]

def ise(t: _F64, e: _F64) -> float: ...
def rms(x: _F64) -> float: ...
def roll_reduction(controlled: _F64, uncontrolled: _F64) -> float: ...
def max_excursion(north: _F64, east: _F64, north_ref: _F64, east_ref: _F64) -> float: ...

# ---- estimate (estimate.rs) --------------------------------------------------------------

@final
class UpdateReport:
    @property
    def used(self) -> tuple[bool, bool, bool]: ...
    @property
    def gated(self) -> tuple[bool, bool]: ...
    @property
    def nis(self) -> float: ...
    @property
    def dof(self) -> int: ...
    @property
    def innovation(self) -> _F64: ...

@final
class EkfRun:
    @property
    def x(self) -> _F64: ...
    @property
    def p(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def nis(self) -> _F64: ...
    @property
    def gated(self) -> _B: ...

@final
class Ekf:
    def __new__(
        cls,
        M: _F64,
        D: _F64,
        t_bar: _F64,
        omega0: _F64,
        zeta: _F64,
        sigma_w: _F64,
        q_w: _F64,
        q_b: _F64,
        q_nu: _F64,
        r: _F64,
        h: float,
        x0: _F64,
        p0: _F64,
        estimate_d: bool | None = None,
        q_d: _F64 | None = None,
        gain_form: Literal["exact", "delta"] | None = None,
        gate_probability: float | None = None,
        linearise_at: Literal["prior", "posterior"] | None = None,
    ) -> Ekf: ...
    @property
    def n(self) -> int: ...
    def predict(self, u: _F64) -> None: ...
    def update(self, z: tuple[float, float, float] | _F64, available: tuple[bool, bool, bool] | _B) -> UpdateReport: ...
    def step(
        self, u: _F64, z: tuple[float, float, float] | _F64, available: tuple[bool, bool, bool] | _B
    ) -> UpdateReport: ...
    def run(self, u: _F64, z: _F64, available: _B, return_p: bool | None = None) -> EkfRun: ...
    @property
    def x(self) -> _F64: ...
    @property
    def p(self) -> _F64: ...
    @property
    def gain(self) -> _F64: ...
    @property
    def a_d(self) -> _F64: ...
    def set_t_bar(self, t_bar: _F64) -> None: ...
    def reset(self, x0: _F64, p0: _F64) -> None: ...

def ekf_discretise(A: _F64, Qc: _F64, h: float) -> tuple[_F64, _F64]: ...
def q_d_thesis_series(A: _F64, Q: _F64, h: float) -> _F64: ...
def chi2_quantile(p: float, dof: int) -> float: ...

# ---- control (control.rs) ----------------------------------------------------------------
def dtvsc_control_model(M: _F64, D: _F64, h: float) -> tuple[_F64, _F64]: ...
def velocity_reference(eta: _F64, eta_d: _F64, eta_d_dot: _F64, k_p: _F64) -> _F64: ...
def pid_pole_placement(M: _F64, D: _F64, w_n: _F64, zeta: _F64, integral_ratio: float) -> tuple[_F64, _F64, _F64]: ...
def dtvsc_design_gains(h: float, omega_v: _F64, surface_root: _F64, omega_i: _F64) -> tuple[_F64, _F64, _F64, _F64]: ...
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

@final
class DtvscStep:
    @property
    def tau(self) -> _F64: ...
    @property
    def tau_bar(self) -> _F64: ...
    @property
    def tau_n(self) -> _F64: ...
    @property
    def tau_i(self) -> _F64: ...
    @property
    def s(self) -> _F64: ...
    @property
    def nu_tilde(self) -> _F64: ...
    @property
    def outside(self) -> tuple[bool, bool, bool]: ...

@final
class Dtvsc:
    def __new__(
        cls,
        M: _F64,
        D: _F64,
        h: float,
        lambda1: float | Sequence[float] | _F64,
        lambda2: float | Sequence[float] | _F64,
        lambda_u: float | Sequence[float] | _F64,
        gamma: float | Sequence[float] | _F64,
        integral: Literal["none", "velocity", "bias"] | None = None,
        k_i: float | Sequence[float] | _F64 | None = None,
    ) -> Dtvsc: ...
    def step(self, nu: _F64, nu_star: _F64, psi: float | None = None, b_hat: _F64 | None = None) -> DtvscStep: ...
    @property
    def f(self) -> _F64: ...
    @property
    def g0(self) -> _F64: ...
    def reset(self) -> None: ...

@final
class ReferenceFilter:
    def __new__(
        cls,
        omega: float | Sequence[float] | _F64,
        zeta: float | Sequence[float] | _F64,
        h: float,
        eta0: _F64 | None = None,
        v_max: float | Sequence[float] | _F64 | None = None,
    ) -> ReferenceFilter: ...
    def step(self, r: _F64) -> tuple[_F64, _F64, _F64]: ...
    def run(self, r: _F64) -> tuple[_F64, _F64, _F64]: ...
    def reset(self, eta0: _F64) -> None: ...

@final
class Pid:
    def __new__(
        cls,
        kp: _Gain3,
        ki: _Gain3,
        kd: _Gain3,
        *,
        h: float | None = None,
        form: str | None = None,
        integral_limit: float | Sequence[float] | None = None,
        feedback: str | None = None,
        filter_time_constant: float | None = None,
    ) -> Pid: ...
    @staticmethod
    def from_bandwidth(
        vessel: Vessel3,
        omega_n: float | Sequence[float],
        zeta: float | Sequence[float] | None = None,
        *,
        h: float | None = None,
        feedback: str | None = None,
        filter_time_constant: float | None = None,
    ) -> Pid: ...
    @staticmethod
    def pole_placement(
        M: _F64,
        D: _F64,
        w_n: float | Sequence[float],
        zeta: float | Sequence[float],
        *,
        h: float | None = None,
        integral_ratio: float | None = None,
        feedback: str | None = None,
        filter_time_constant: float | None = None,
    ) -> Pid: ...
    def step(
        self,
        eta: Sequence[float] | _F64,
        nu: Sequence[float] | _F64,
        eta_d: Sequence[float] | _F64,
        eta_d_dot: Sequence[float] | _F64 | None = None,
        tau_wind_hat: Sequence[float] | _F64 | None = None,
    ) -> _F64: ...
    @property
    def integral(self) -> _F64: ...
    def reset(self) -> None: ...
    @property
    def kp(self) -> _F64: ...
    @property
    def ki(self) -> _F64: ...
    @property
    def kd(self) -> _F64: ...
    @property
    def form(self) -> str: ...
    @property
    def h(self) -> float | None: ...

# ---- alloc (alloc.rs) --------------------------------------------------------------------
@final
class AllocResult:
    @property
    def alpha(self) -> _F64: ...
    @property
    def f(self) -> _F64: ...
    @property
    def tau_achieved(self) -> _F64: ...
    @property
    def slack(self) -> _F64: ...
    @property
    def saturated(self) -> _B: ...
    @property
    def scale(self) -> float: ...

@final
class AllocRun:
    @property
    def alpha(self) -> _F64: ...
    @property
    def f(self) -> _F64: ...
    @property
    def tau_achieved(self) -> _F64: ...
    @property
    def slack(self) -> _F64: ...
    @property
    def saturated(self) -> _B: ...

def alloc_t_matrix(lx: _F64, ly: _F64, alpha: _F64) -> _F64: ...
def alloc_a_matrix(lx: _F64, ly: _F64) -> _F64: ...
def alloc_dls(T: _F64, tau: _F64, lam: float) -> _F64: ...

@final
class StaticAllocator:
    def __new__(
        cls, lx: _F64, ly: _F64, f_max: _F64, h: float, lp_time_constant: _F64 | None = None
    ) -> StaticAllocator: ...
    def step(self, tau: _F64) -> AllocResult: ...
    def run(self, tau: _F64) -> AllocRun: ...
    def reset_filter(self, state: _F64) -> None: ...

@final
class DynamicAllocator:
    def __new__(
        cls,
        lx: _F64,
        ly: _F64,
        f_max: _F64,
        h: float,
        lp_time_constant: _F64 | None = None,
        hp_omega_n: _F64 | None = None,
        hp_zeta: _F64 | None = None,
        hp_gain: _F64 | None = None,
        dls_lambda: float | None = None,
        jacobian_lambda: float | None = None,
    ) -> DynamicAllocator: ...
    def step(self, tau: _F64) -> AllocResult: ...
    def run(self, tau: _F64) -> AllocRun: ...
    def static_part(self) -> tuple[_F64, _F64]: ...
    @property
    def hp_gains(self) -> _F64: ...

@final
class QpAllocator:
    def __new__(
        cls,
        lx: _F64,
        ly: _F64,
        f_max: _F64,
        h: float,
        rate_max: _F64 | None = None,
        forbidden: list[list[tuple[float, float]]] | None = None,
        alpha0: _F64 | None = None,
        w_thrust: _F64 | None = None,
        w_change: float | None = None,
        rho_slack: float | None = None,
        w_slack: float | None = None,
        max_iter: int | None = None,
        tol: float | None = None,
        tol_gap: float | None = None,
        solver: Literal["active_set", "clarabel"] | None = None,
    ) -> QpAllocator: ...
    def allocate(self, tau: _F64) -> AllocResult: ...
    def run(self, tau: _F64) -> AllocRun: ...
    def last_sector(self, i: int) -> tuple[float, float]: ...
    def last_solve(self) -> tuple[str, int]: ...
    def fallback_use(self) -> tuple[bool, int]: ...
    @property
    def alpha(self) -> _F64: ...
    def reset(self, alpha: _F64) -> None: ...

_DpOut = tuple[_F64, _F64, _F64]

@final
class DpLoop:
    def __new__(
        cls,
        vessel: str | Vessel3,
        thrusters: Thrusters | None = None,
        *,
        control_dt: float,
        law: str | Pid | None = None,
        estimator: str | None = None,
        allocation: str = "pinv",
        reference_omega: float | None = None,
        qp_solver: str = "active_set",
        filter_time_constant: float = 10.0,
        hs: float = 2.0,
        ekf_wave: tuple[float, float, Sequence[float]] | None = None,
        ekf_r: Sequence[float] | None = None,
    ) -> DpLoop: ...
    @staticmethod
    def cs3_case(
        case: int,
        law: str,
        *,
        estimator: str | None = None,
        allocation: str | None = None,
        control_dt: float | None = None,
        gains: str = "designed",
        omega_v: float = 1.0,
        surface_root: float = 0.0,
        omega_i: float = 0.01,
        setting: str = "extension",
        qp_solver: str = "active_set",
    ) -> DpLoop: ...
    @staticmethod
    def fdi_campaign(
        spec: dict[str, Any] | None = None,
        design: dict[str, Any] | None = None,
        *,
        t_fault: float = ...,
        reconfigure: bool = True,
    ) -> DpLoop: ...
    def step(
        self,
        eta_ref: _F64 | Sequence[float],
        eta: _F64 | Sequence[float] | None = None,
        nu: _F64 | Sequence[float] | None = None,
        eta_m: _F64 | Sequence[float] | None = None,
        eta_new: Sequence[bool] | None = None,
        nu_m: _F64 | Sequence[float] | None = None,
        t: float | None = None,
    ) -> _DpOut: ...
    def reset(self) -> None: ...
    @property
    def control_dt(self) -> float: ...
    @property
    def n_thrusters(self) -> int: ...
    @property
    def samples(self) -> int: ...
    @property
    def estimator(self) -> str: ...
    def log_names(self) -> list[str]: ...
    def log(self) -> _F64: ...

@final
class DpLoopBatch:
    def __new__(
        cls, dp_loop: DpLoop, n: int, *, threads: int = 1, t_fault: Sequence[float] | None = None
    ) -> DpLoopBatch: ...
    @property
    def n(self) -> int: ...
    def step(
        self,
        eta_ref: _F64,
        eta: _F64 | None = None,
        nu: _F64 | None = None,
        eta_m: _F64 | None = None,
        eta_new: npt.NDArray[np.bool_] | None = None,
        nu_m: _F64 | None = None,
        t: float | None = None,
    ) -> _DpOut: ...
    def reset(self) -> None: ...
    def log_names(self) -> list[str]: ...
    def log(self) -> _F64: ...

@final
class FixedQpResult:
    @property
    def u(self) -> _F64: ...
    @property
    def tau_achieved(self) -> _F64: ...
    @property
    def slack(self) -> _F64: ...
    @property
    def at_limit(self) -> _B: ...

@final
class FixedQpRun:
    @property
    def u(self) -> _F64: ...
    @property
    def tau_achieved(self) -> _F64: ...
    @property
    def slack(self) -> _F64: ...
    @property
    def at_limit(self) -> _B: ...

@final
class FixedQpAllocator:
    def __new__(
        cls,
        t_bar: _F64,
        u_min: _F64,
        u_max: _F64,
        h: float,
        rate_max: _F64 | None = None,
        pairs: list[tuple[int, int]] | None = None,
        w_thrust: _F64 | None = None,
        w_change: float | None = None,
        rho_slack: float | None = None,
        w_slack: float | None = None,
        max_iter: int | None = None,
        tol: float | None = None,
        tol_gap: float | None = None,
        solver: Literal["active_set", "clarabel"] | None = None,
    ) -> FixedQpAllocator: ...
    def allocate(self, tau: _F64) -> FixedQpResult: ...
    def run(self, tau: _F64) -> FixedQpRun: ...
    def last_solve(self) -> tuple[str, int]: ...
    @property
    def n_groups(self) -> int: ...
    @property
    def slack_scale(self) -> _F64: ...
    @property
    def u(self) -> _F64: ...
    def reset(self, u: _F64) -> None: ...

# ---- capability (capability.rs) ----------------------------------------------------------
_Table = tuple[list[float], list[float], list[float], list[float]] | None

@final
class CapabilityProblem:
    def __new__(
        cls,
        names: list[str],
        kinds: list[str],
        x: list[float],
        y: list[float],
        f_min: list[float],
        f_max: list[float],
        alpha: list[float],
        forbidden: list[list[tuple[float, float]]],
        reduced: list[list[tuple[float, float, float]]],
        relation: tuple[list[float], list[float], list[float], list[float]],
        wind: _Table = None,
        drift: _Table = None,
        current: _Table = None,
        current_offset: float | None = None,
        dynamic_allowance: float | None = None,
        current_vessel: str | None = None,
        drift_levels: list[tuple[list[float], list[float], list[float], list[float]]] | None = None,
    ) -> CapabilityProblem: ...
    def tau_env(self, beta: float, level: float) -> _F64: ...
    def balance(self, beta: float, level: float, failed: list[int] | None = None) -> tuple[float, _F64]: ...
    def polar(
        self,
        directions: list[float],
        failed: list[int] | None = None,
        tol: float | None = None,
        threads: int | None = None,
    ) -> tuple[_F64, list[bool], _F64]: ...
    def consequence(self, beta: float, level: float, groups: list[list[int]]) -> list[float]: ...
    def consequence_series(
        self, tau: npt.NDArray[np.float64], groups: list[list[int]], threads: int
    ) -> tuple[_F64, list[int]]: ...
    @property
    def n_thrusters(self) -> int: ...

@final
class TimeDomainProblem:
    def __new__(
        cls,
        vessel: str | Vessel3,
        thrusters: list[tuple[str, str, float, float, float, float, float, float, float]],
        relation: tuple[list[float], list[float], list[float], list[float]],
        tp: list[float],
        *,
        wind: tuple[str, list[float]] | None,
        rho_a: float,
        gust: tuple[str, float, float],
        gust_components: int,
        gust_band: tuple[float, float],
        drift: tuple[list[float], list[float], list[float]] | None,
        drift_scale: float,
        wave_components: int,
        wave_band: tuple[float, float],
        jonswap_gamma: float,
        wf_std_per_hs: tuple[float, float, float],
        wf_lambda: float,
        current: bool,
        current_offset: float,
        cross_flow: tuple[float, float, float] | None,
        ramp: float,
        dt: float,
        control_dt: float,
        duration: float,
        transient: float,
        decimate: int,
        radius_limit: float,
        heading_limit: float,
        seeds: list[int],
        quantile: float | None,
        omega_n: tuple[float, float, float],
        zeta: float,
        feedback: str,
        filter_time_constant: float,
    ) -> TimeDomainProblem: ...
    def footprints(
        self, beta: float, level: float, keep: bool | None = None, threads: int | None = None
    ) -> list[tuple[float, float, float, tuple[_F64, _F64]]]: ...
    def limit(self, beta: float, tol: float, threads: int) -> tuple[float, bool, float, float, int]: ...
    def intensities(self, level: float) -> tuple[float, float, float, float]: ...

# ---- course keeping and navigation, issue 20 (quaternion.rs, wave_filter.rs, course.rs) ------

_C128 = npt.NDArray[np.complex128]

@final
class FirstOrderFilter:
    def __new__(cls, t: float, h: float, kind: str = "low", x0: float = 0.0) -> FirstOrderFilter: ...
    def step(self, u: float) -> float: ...
    def run(self, u: _F64) -> _F64: ...
    def response(self, w: _F64) -> _C128: ...
    def response_discrete(self, w: _F64, h: float) -> _C128: ...
    def discrete(self) -> tuple[float, float]: ...

@final
class NotchFilter:
    def __new__(cls, w_n: float, zeta: float, h: float, u0: float = 0.0) -> NotchFilter: ...
    def step(self, u: float) -> float: ...
    def run(self, u: _F64) -> _F64: ...
    def response(self, w: _F64) -> _C128: ...
    def response_discrete(self, w: _F64, h: float) -> _C128: ...
    def discrete(self) -> tuple[_F64, _F64]: ...
    def set_frequency(self, w_n: float) -> None: ...
    @property
    def w_n(self) -> float: ...

@final
class WaveFilter:
    def __new__(
        cls, w_n: list[float], zeta: float, h: float, t_lp: float | None = None, u0: float = 0.0
    ) -> WaveFilter: ...
    def step(self, u: float) -> float: ...
    def run(self, u: _F64) -> _F64: ...
    def response(self, w: _F64) -> _C128: ...
    def response_discrete(self, w: _F64, h: float) -> _C128: ...
    def set_notch_frequency(self, i: int, w_n: float) -> None: ...

@final
class HeadingEkf:
    def __new__(
        cls,
        k: float,
        t: float,
        omega0: float,
        h: float,
        n3: float = 0.0,
        lam: float = 0.1,
        k_w: float = 1.0,
        q: tuple[float, float, float] = ...,
        r: float = 7.615435494667714e-5,
        psi0: float = 0.0,
        p0: tuple[float, float, float, float, float] = ...,
    ) -> HeadingEkf: ...
    def step(self, delta: float, y: float | None = None) -> _F64: ...
    def correct(self, y: float) -> float: ...
    def predict(self, delta: float) -> None: ...
    def run(self, delta: _F64, y: _F64, every: int = 1) -> _F64: ...
    @property
    def state(self) -> _F64: ...
    @property
    def covariance(self) -> _F64: ...
    @property
    def q_d(self) -> _F64: ...
    def transition(self, r: float = 0.0) -> _F64: ...

@final
class WaveFreqObserver:
    def __new__(
        cls,
        h: float,
        lam: float = 1.0,
        gamma: float = 0.05,
        mu: float = 1e-12,
        w_min: float = 0.2,
        w_max: float = 3.0,
        w0: float = 1.0,
    ) -> WaveFreqObserver: ...
    def step(self, y: float) -> float: ...
    def run(self, y: _F64) -> _F64: ...
    @property
    def omega(self) -> float: ...
    @property
    def at_bound(self) -> bool: ...

def nomoto_from_naval(speed: float) -> tuple[float, float]: ...
def pid_heading_gains(
    k: float, t: float, w_n: float, zeta: float | None = None, integral_ratio: float | None = None
) -> tuple[float, float, float]: ...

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
    def gains(self) -> tuple[float, float, float]: ...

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

# ---- hydro: BEM databases and the 6-DOF Cummins vessel (hydro.rs, issue 18) ---------------
@final
class FdiPlant:
    def __new__(cls, vessel: Vessel3, thrusters: Thrusters) -> FdiPlant: ...

@final
class HydroData:
    def __new__(
        cls,
        omega: _F64,
        heading: _F64,
        added_mass: _F64,
        damping: _F64,
        added_mass_inf: _F64,
        hydrostatic: _F64,
        m_rb: _F64,
        excitation_re: _F64,
        excitation_im: _F64,
        drift: _F64 | None = None,
        rho: float = 1025.0,
        g: float = 9.81,
        depth: float = ...,
        reference_point: tuple[float, float, float] = ...,
        symmetry_tol: float = 0.05,
        negative_damping_tol: float = 1e-06,
    ) -> HydroData: ...
    @property
    def dof_names(self) -> list[str]: ...
    @property
    def omega(self) -> _F64: ...
    @property
    def heading(self) -> _F64: ...
    @property
    def added_mass(self) -> _F64: ...
    @property
    def damping(self) -> _F64: ...
    @property
    def added_mass_inf(self) -> _F64: ...
    @property
    def hydrostatic(self) -> _F64: ...
    @property
    def m_rb(self) -> _F64: ...
    @property
    def excitation(self) -> tuple[_F64, _F64]: ...
    @property
    def drift(self) -> _F64 | None: ...
    @property
    def rho(self) -> float: ...
    @property
    def g(self) -> float: ...
    @property
    def depth(self) -> float: ...
    @property
    def reference_point(self) -> tuple[float, float, float]: ...
    def motion_rao(self, d_lin: _F64 | None = None) -> tuple[_F64, _F64]: ...
    def natural_frequency(self, dof: int) -> float | None: ...

def rigid_body_mass_matrix(mass: float, r_g: _F64, inertia_cg: _F64) -> _F64: ...

@final
class FluidMemory:
    def __new__(
        cls,
        data: HydroData,
        max_order: int = 10,
        tol: float = 0.01,
        max_iterations: int = 50,
        coupling_threshold: float = 0.001,
    ) -> FluidMemory: ...
    @property
    def pairs(self) -> list[tuple[int, int, int, float]]: ...
    @property
    def n_states(self) -> int: ...
    @property
    def max_pole_real_part(self) -> float: ...
    @property
    def min_passivity_eigenvalue(self) -> float: ...
    def kernel(self, omega: _F64) -> tuple[_F64, _F64]: ...
    def retardation(self, t: _F64) -> _F64: ...

@final
class CumminsVessel:
    def __new__(
        cls,
        data: HydroData,
        memory: FluidMemory,
        d_lin: _F64 | None = None,
        d_quad: _F64 | None = None,
        kinematics: str = ...,
        coriolis: bool = True,
        current: tuple[float, float, float] = ...,
        wind: WindLoadModel | None = None,
        wind_speed: float = 0.0,
        wind_direction: float = 0.0,
        rho_a: float = ...,
        stiffness: _F64 | None = None,
    ) -> CumminsVessel: ...
    @property
    def n_memory_states(self) -> int: ...
    def simulate(
        self,
        eta0: _F64,
        nu0: _F64,
        h: float,
        n_steps: int,
        decimate: int = 1,
        field: WaveField | None = None,
        x0: float = 0.0,
        y0: float = 0.0,
        psi0: float = 0.0,
        tau: _F64 | None = None,
        outside: str = ...,
        slow_drift: bool = False,
        first_order: bool = True,
        drift: bool = True,
    ) -> dict[str, Any]: ...
    def wave_loads(
        self,
        field: WaveField,
        t: _F64,
        x0: float = 0.0,
        y0: float = 0.0,
        psi0: float = 0.0,
        slow_drift: bool = False,
        outside: str = ...,
        part: str = ...,
    ) -> _F64: ...
    def wave_motions(
        self,
        field: WaveField,
        t: _F64,
        x0: float = 0.0,
        y0: float = 0.0,
        psi0: float = 0.0,
        outside: str = ...,
    ) -> _F64: ...
