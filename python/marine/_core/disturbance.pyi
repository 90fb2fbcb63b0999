# Stubs of marine._core.disturbance (crates/marine-py/src/disturbance.rs): bias and wave-frequency motion.

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def bias_wiener(q_b: _F64, b0: _F64, h: float, n: int, seed: int) -> _F64: ...
def bias_gauss_markov(q_b: _F64, t_b: _F64, b0: _F64, h: float, n: int, seed: int) -> _F64: ...
def wave_frequency_motion(
    w0: _F64, lam: _F64, sigma_w: _F64, h: float, n: int, seed: int, stationary: bool
) -> _F64: ...
