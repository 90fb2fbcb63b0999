# Stubs of marine._core.rolldamp (crates/marine-py/src/rolldamp.rs): zero-output simulation, RAO roll targets.

from typing import final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def zero_output_sim(speed: float, x0: _F64, h: float, n: int, pole: float) -> _F64: ...

@final
class RollRms:
    @property
    def roll(self) -> float: ...
    @property
    def roll_rate(self) -> float: ...

def roll_spectral_rms(
    hs: float, t1: float, chi: float, speed: float, w0: float, zeta: float, w_max: float, n: int
) -> RollRms: ...
