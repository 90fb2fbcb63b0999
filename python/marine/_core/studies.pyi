# Stubs of marine._core.studies (crates/marine-py/src/studies/): the thesis experiments.

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

def run_cs3_case(
    case: int,
    law: str,
    seed: int,
    estimator: str | None = None,
    allocation: str | None = None,
    duration: float | None = None,
    control_dt: float | None = None,
    gains: str | None = None,
    omega_v: float | None = None,
    surface_root: float | None = None,
    omega_i: float | None = None,
    setting: str | None = None,
    slow_loads: bool | None = None,
    qp_solver: str | None = None,
) -> tuple[list[str], _F64]: ...
def run_fullscale_case(
    vessel: str,
    law: str,
    seed: int,
    duration: float | None = None,
    hs: float | None = None,
    wind_speed: float | None = None,
    current_speed: float | None = None,
    free_azimuths: bool | None = None,
) -> tuple[list[str], _F64]: ...
