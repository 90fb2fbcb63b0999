# Stubs of marine._core.capability (crates/marine-py/src/capability.rs): DP capability, static and time-domain.

from typing import final

import numpy as np
import numpy.typing as npt

from marine._core.vessel import Vessel3

_F64 = npt.NDArray[np.float64]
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
