# Stubs of marine._core.sim (crates/marine-py/src/sim.rs): the closed-loop engine, the built-in
# environment, sensor specs, DP batch jobs and the metrics (marine_core::{sim, sensor, batch, metrics}).

from collections.abc import Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

from marine._core.control import Pid
from marine._core.dpsystem import DpLoop
from marine._core.vessel import Thrusters, Vessel3

_F64 = npt.NDArray[np.float64]

@final
class BasicEnvironment:
    def __new__(
        cls,
        current_speed: float | None = None,
        current_direction: float | None = None,
        bias_mean: float | Sequence[float] | None = None,
        bias_noise: float | Sequence[float] | None = None,
        bias_time_constant: float | Sequence[float] | None = None,
        wf_w0: float | Sequence[float] | None = None,
        wf_lambda: float | Sequence[float] | None = None,
        wf_sigma: float | Sequence[float] | None = None,
        wind_speed: float | None = None,
        wind_direction_from: float | None = None,
        wind_ship_type: str | None = None,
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
    dt: float | None = None,
    control_dt: float | None = None,
    duration: float | None = None,
    decimate: int | None = None,
    seed: int | None = None,
    *,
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
        decimate: int | None = None,
        seed: int | None = None,
        eta0: _F64 | None = None,
        nu0: _F64 | None = None,
        gnss: SensorSpec | None = None,
        compass: SensorSpec | None = None,
        velocity: SensorSpec | None = None,
        t0: float | None = None,
        record: bool | None = None,
    ) -> DpJob: ...

@final
class DpRunMetrics:
    @property
    def ise_north(self) -> float: ...
    @property
    def ise_east(self) -> float: ...
    @property
    def ise_psi(self) -> float: ...
    @property
    def rms_north(self) -> float: ...
    @property
    def rms_east(self) -> float: ...
    @property
    def rms_psi(self) -> float: ...
    @property
    def max_excursion(self) -> float: ...
    @property
    def max_heading_error(self) -> float: ...
    @property
    def rms_thrust(self) -> float: ...
    @property
    def max_thrust_ratio(self) -> float: ...

@final
class DpJobRun:
    @property
    def metrics(self) -> DpRunMetrics: ...
    @property
    def names(self) -> list[str] | None: ...
    @property
    def data(self) -> _F64 | None: ...

def simulate_dp_batch(jobs: list[DpJob], threads: int) -> list[DpJobRun]: ...

DP_METRIC_NAMES: list[str]

def ise(t: _F64, e: _F64) -> float: ...
def rms(x: _F64) -> float: ...
def roll_reduction(controlled: _F64, uncontrolled: _F64) -> float: ...
def max_excursion(north: _F64, east: _F64, north_ref: _F64, east_ref: _F64) -> float: ...
