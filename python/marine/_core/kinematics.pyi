# Stubs of marine._core.kinematics (crates/marine-py/src/kinematics.rs): J(eta).

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def j_6dof(eta: _F64) -> _F64: ...
