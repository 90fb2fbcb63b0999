# Stubs of marine._core.rrd (crates/marine-py/src/rrd.rs): the discrete-time LTI controller.

from typing import Literal, final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

@final
class DiscreteMatrices:
    @property
    def A(self) -> _F64: ...  # noqa: N802
    @property
    def B(self) -> _F64: ...  # noqa: N802
    @property
    def C(self) -> _F64: ...  # noqa: N802
    @property
    def D(self) -> _F64: ...  # noqa: N802

@final
class DiscreteLti:
    def __new__(
        cls, A: _F64, B: _F64, C: _F64, D: _F64, ts: float, method: Literal["zoh", "tustin", "bilinear"] | None = None
    ) -> DiscreteLti: ...
    def step(self, y: float) -> float: ...
    def step_vec(self, y: _F64) -> _F64: ...
    def run(self, y: _F64) -> _F64: ...
    def reset(self) -> None: ...
    def set_state(self, x: _F64) -> None: ...
    @property
    def state(self) -> _F64: ...
    @property
    def ts(self) -> float: ...
    @property
    def dims(self) -> tuple[int, int, int]: ...
    def matrices(self) -> DiscreteMatrices: ...
