# Stubs of marine._core.capability (crates/marine-py/src/capability.rs): DP capability, static and time-domain.

from typing import final

import numpy as np
import numpy.typing as npt

from marine._core.vessel import Vessel3

_F64 = npt.NDArray[np.float64]
_Table = tuple[list[float], list[float], list[float], list[float]] | None

@final
class CapabilityBalance:
    @property
    def scale(self) -> float: ...
    @property
    def thrust(self) -> _F64: ...

@final
class CapabilityPolar:
    @property
    def level(self) -> _F64: ...
    @property
    def limited(self) -> list[bool]: ...
    @property
    def utilisation(self) -> _F64: ...

@final
class ConsequenceSeries:
    @property
    def margin(self) -> _F64: ...
    @property
    def worst_group(self) -> list[int]: ...

@final
class Footprint:
    @property
    def max_radius(self) -> float: ...
    @property
    def radius95(self) -> float: ...
    @property
    def max_heading(self) -> float: ...
    @property
    def north(self) -> _F64: ...
    @property
    def east(self) -> _F64: ...

@final
class TdLimit:
    @property
    def level(self) -> float: ...
    @property
    def limited(self) -> bool: ...
    @property
    def radius(self) -> float: ...
    @property
    def heading(self) -> float: ...
    @property
    def evaluations(self) -> int: ...

@final
class TdIntensities:
    @property
    def wind_speed(self) -> float: ...
    @property
    def hs(self) -> float: ...
    @property
    def current_speed(self) -> float: ...
    @property
    def tp(self) -> float: ...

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
    def balance(self, beta: float, level: float, failed: list[int] | None = None) -> CapabilityBalance: ...
    def polar(
        self,
        directions: list[float],
        failed: list[int] | None = None,
        tol: float | None = None,
        threads: int | None = None,
    ) -> CapabilityPolar: ...
    def consequence(self, beta: float, level: float, groups: list[list[int]]) -> list[float]: ...
    def consequence_series(
        self, tau: npt.NDArray[np.float64], groups: list[list[int]], threads: int
    ) -> ConsequenceSeries: ...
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
    ) -> list[Footprint]: ...
    def limit(self, beta: float, tol: float, threads: int) -> TdLimit: ...
    def intensities(self, level: float) -> TdIntensities: ...
