# Stubs of marine._core.dpsystem (crates/marine-py/src/dpsystem.rs): a whole DP loop stepped from Python.

from collections.abc import Sequence
from typing import final

import numpy as np
import numpy.typing as npt

from marine._core.control import Pid
from marine._core.studies import CampaignSpec, FdiDesign
from marine._core.vessel import Thrusters, Vessel3

_F64 = npt.NDArray[np.float64]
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
        allocation: str | None = None,
        reference_omega: float | None = None,
        qp_solver: str | None = None,
        filter_time_constant: float | None = None,
        hs: float | None = None,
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
        gains: str | None = None,
        omega_v: float | None = None,
        surface_root: float | None = None,
        omega_i: float | None = None,
        setting: str | None = None,
        qp_solver: str | None = None,
    ) -> DpLoop: ...
    @staticmethod
    def fdi_campaign(
        spec: CampaignSpec | None = None,
        design: FdiDesign | None = None,
        *,
        t_fault: float | None = None,
        reconfigure: bool | None = None,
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
        cls, dp_loop: DpLoop, n: int, *, threads: int | None = None, t_fault: Sequence[float] | None = None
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
