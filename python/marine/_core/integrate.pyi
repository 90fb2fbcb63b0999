# Stubs of marine._core.integrate (crates/marine-py/src/integrate.rs): fixed-step integration.

from typing import Literal

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def linear(A: _F64, x0: _F64, h: float, n_steps: int, method: Literal["rk4", "euler"] | None = None) -> _F64: ...
