# Stubs of marine._core.current (crates/marine-py/src/current.rs): ocean current.

from typing import final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def current_body(v_c: float, beta_c: float, psi: float) -> tuple[float, float]: ...

@final
class RelativeVelocity:
    @property
    def nu_r(self) -> _F64: ...
    @property
    def speed(self) -> float: ...
    @property
    def beta_r(self) -> float: ...

def relative_velocity(nu: _F64, psi: float, v_c: float, beta_c: float) -> RelativeVelocity: ...
def slow_current(
    speed: float,
    speed_sigma: float,
    direction: float,
    direction_sigma: float,
    time_constant: float,
    h: float,
    n: int,
    seed: int,
) -> _F64: ...
