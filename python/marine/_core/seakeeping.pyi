# Stubs of marine._core.seakeeping (crates/marine-py/src/seakeeping.rs): roll seakeeping (thesis Ch. 3), Table 3.1.

from typing import final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

KNOT: float
TABLE_3_1_SPEED_KN: list[float]
TABLE_3_1_ZETA: list[float]

def roll_zeta_from_speed(u: float) -> float: ...

@final
class LinearRoll:
    def __new__(cls, a: float, b: float, c: float) -> LinearRoll: ...
    @staticmethod
    def from_hull(gm_t: float, boa: float, volume: float, zeta: float, rho: float | None = None) -> LinearRoll: ...
    @property
    def a(self) -> float: ...
    @property
    def b(self) -> float: ...
    @property
    def c(self) -> float: ...
    @property
    def w0(self) -> float: ...
    @property
    def zeta(self) -> float: ...
    @property
    def gain(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class RollSpectrum:
    @property
    def omega_e(self) -> _F64: ...
    @property
    def s_phi_wave(self) -> _F64: ...
    @property
    def s_phi_enc(self) -> _F64: ...

def roll_rao(omega: _F64, chi: float, u: float, w0: float, zeta: float) -> npt.NDArray[np.complex128]: ...
def roll_spectrum(omega: _F64, s_elev: _F64, chi: float, u: float, w0: float, zeta: float) -> RollSpectrum: ...
def roll_time_series(
    omega: _F64, amp: _F64, eps: _F64, w0: float, zeta: float, h: float, n: int, chi: _F64, u: _F64
) -> _F64: ...
def roll_ode(
    a: float,
    b: float,
    c: float,
    h: float,
    n: int,
    phi0: float,
    p0: float,
    k_p_abs: float,
    k_phi3: float,
    omega: _F64 | None = None,
    amp: _F64 | None = None,
    eps: _F64 | None = None,
    chi: _F64 | None = None,
    u: _F64 | None = None,
) -> _F64: ...
