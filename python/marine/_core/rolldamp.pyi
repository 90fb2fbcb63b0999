# Stubs of marine._core.rolldamp (crates/marine-py/src/rolldamp.rs): zero-output simulation, RAO roll targets.

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def zero_output_sim(speed: float, x0: _F64, h: float, n: int, pole: float) -> _F64: ...
def roll_spectral_rms(
    hs: float, t1: float, chi: float, speed: float, w0: float, zeta: float, w_max: float, n: int
) -> tuple[float, float]: ...
