# Stubs of marine._core.wind (crates/marine-py/src/wind.rs): relative wind, wind loads, gusts.

from typing import final

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]

@final
class RelativeWind:
    @property
    def u_rw(self) -> float: ...
    @property
    def v_rw(self) -> float: ...
    @property
    def speed(self) -> float: ...
    @property
    def gamma(self) -> float: ...

def relative_wind(u: float, v: float, psi: float, v_w: float, beta_w: float) -> RelativeWind: ...
def flow_direction_from_met(direction_from: float) -> float: ...
def blendermann_ship_types() -> list[str]: ...

@final
class BlendermannParams:
    @property
    def cd_t(self) -> float: ...
    @property
    def cd_l_af_bow(self) -> float: ...
    @property
    def cd_l_af_stern(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def kappa(self) -> float: ...

def blendermann_params(ship_type: str) -> BlendermannParams: ...

@final
class WindLoadModel:
    @staticmethod
    def isherwood(
        l_oa: float, b: float, a_l: float, a_f: float, a_ss: float, s: float, c: float, m: float
    ) -> WindLoadModel: ...
    @staticmethod
    def blendermann(
        params: tuple[float, float, float, float, float] | BlendermannParams,
        a_f: float,
        a_l: float,
        l_oa: float,
        s_h: float,
        s_l: float,
    ) -> WindLoadModel: ...
    def coefficients(self, gamma: _F64) -> _F64: ...
    def loads(self, rho_a: float, speed: _F64, gamma: _F64) -> _F64: ...
    def loads_on_ship(self, rho_a: float, u: float, v: float, psi: float, v_w: float, beta_w: float) -> _F64: ...

def gust_spectrum(kind: str, omega: _F64, u10: float, kappa: float, length: float, z: float) -> _F64: ...

@final
class GustingWind:
    @property
    def speed(self) -> _F64: ...
    @property
    def variance(self) -> float: ...

def gusting_wind(
    kind: str,
    u10: float,
    t: _F64,
    omega_min: float,
    omega_max: float,
    n: int,
    seed: int,
    kappa: float,
    length: float,
    z: float,
) -> GustingWind: ...
