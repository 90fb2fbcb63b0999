# Stubs of marine._core.control (crates/marine-py/src/control.rs): DTVSC, reference filter, velocity reference, PID.

from collections.abc import Sequence
from typing import Literal, final

import numpy as np
import numpy.typing as npt

from marine._core.vessel import Vessel3

_F64 = npt.NDArray[np.float64]
_Gain3 = float | Sequence[float] | Sequence[Sequence[float]] | _F64

def dtvsc_control_model(M: _F64, D: _F64, h: float) -> tuple[_F64, _F64]: ...
def velocity_reference(eta: _F64, eta_d: _F64, eta_d_dot: _F64, k_p: _F64) -> _F64: ...
def pid_pole_placement(M: _F64, D: _F64, w_n: _F64, zeta: _F64, integral_ratio: float) -> PidGains: ...
def dtvsc_design_gains(h: float, omega_v: _F64, surface_root: _F64, omega_i: _F64) -> DtvscGains: ...

@final
class PidGains:
    @property
    def kp(self) -> _F64: ...
    @property
    def ki(self) -> _F64: ...
    @property
    def kd(self) -> _F64: ...

@final
class DtvscGains:
    @property
    def lambda1(self) -> _F64: ...
    @property
    def lambda2(self) -> _F64: ...
    @property
    def lambda_u(self) -> _F64: ...
    @property
    def k_i(self) -> _F64: ...

@final
class ReferenceState:
    @property
    def eta_d(self) -> _F64: ...
    @property
    def eta_d_dot(self) -> _F64: ...
    @property
    def eta_d_ddot(self) -> _F64: ...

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
    def step(self, r: _F64) -> ReferenceState: ...
    def run(self, r: _F64) -> ReferenceState: ...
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
