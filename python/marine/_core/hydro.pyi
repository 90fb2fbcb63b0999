# Stubs of marine._core.hydro (crates/marine-py/src/hydro.rs): BEM databases and the 6-DOF Cummins vessel.

from typing import final

import numpy as np
import numpy.typing as npt

from marine._core.waves import WaveField
from marine._core.wind import WindLoadModel

_F64 = npt.NDArray[np.float64]

@final
class HydroData:
    def __new__(
        cls,
        omega: _F64,
        heading: _F64,
        added_mass: _F64,
        damping: _F64,
        added_mass_inf: _F64,
        hydrostatic: _F64,
        m_rb: _F64,
        excitation_re: _F64,
        excitation_im: _F64,
        drift: _F64 | None = None,
        rho: float | None = None,
        g: float | None = None,
        depth: float | None = None,
        reference_point: tuple[float, float, float] | None = None,
        symmetry_tol: float | None = None,
        negative_damping_tol: float | None = None,
    ) -> HydroData: ...
    @property
    def dof_names(self) -> list[str]: ...
    @property
    def omega(self) -> _F64: ...
    @property
    def heading(self) -> _F64: ...
    @property
    def added_mass(self) -> _F64: ...
    @property
    def damping(self) -> _F64: ...
    @property
    def added_mass_inf(self) -> _F64: ...
    @property
    def hydrostatic(self) -> _F64: ...
    @property
    def m_rb(self) -> _F64: ...
    @property
    def excitation(self) -> tuple[_F64, _F64]: ...
    @property
    def drift(self) -> _F64 | None: ...
    @property
    def rho(self) -> float: ...
    @property
    def g(self) -> float: ...
    @property
    def depth(self) -> float: ...
    @property
    def reference_point(self) -> tuple[float, float, float]: ...
    def motion_rao(self, d_lin: _F64 | None = None) -> tuple[_F64, _F64]: ...
    def natural_frequency(self, dof: int) -> float | None: ...

def rigid_body_mass_matrix(mass: float, r_g: _F64, inertia_cg: _F64) -> _F64: ...

@final
class PairFit:
    @property
    def i(self) -> int: ...
    @property
    def j(self) -> int: ...
    @property
    def order(self) -> int: ...
    @property
    def rel_error(self) -> float: ...

@final
class FluidMemory:
    def __new__(
        cls,
        data: HydroData,
        max_order: int | None = None,
        tol: float | None = None,
        max_iterations: int | None = None,
        coupling_threshold: float | None = None,
    ) -> FluidMemory: ...
    @property
    def pairs(self) -> list[PairFit]: ...
    @property
    def n_states(self) -> int: ...
    @property
    def max_pole_real_part(self) -> float: ...
    @property
    def min_passivity_eigenvalue(self) -> float: ...
    def kernel(self, omega: _F64) -> tuple[_F64, _F64]: ...
    def retardation(self, t: _F64) -> _F64: ...

@final
class CumminsRun:
    @property
    def t(self) -> _F64: ...
    @property
    def eta(self) -> _F64: ...
    @property
    def nu(self) -> _F64: ...

@final
class CumminsVessel:
    def __new__(
        cls,
        data: HydroData,
        memory: FluidMemory,
        d_lin: _F64 | None = None,
        d_quad: _F64 | None = None,
        kinematics: str | None = None,
        coriolis: bool | None = None,
        current: tuple[float, float, float] | None = None,
        wind: WindLoadModel | None = None,
        wind_speed: float | None = None,
        wind_direction: float | None = None,
        rho_a: float | None = None,
        stiffness: _F64 | None = None,
    ) -> CumminsVessel: ...
    @property
    def n_memory_states(self) -> int: ...
    def simulate(
        self,
        eta0: _F64,
        nu0: _F64,
        h: float,
        n_steps: int,
        decimate: int | None = None,
        field: WaveField | None = None,
        x0: float | None = None,
        y0: float | None = None,
        psi0: float | None = None,
        tau: _F64 | None = None,
        outside: str | None = None,
        slow_drift: bool | None = None,
        first_order: bool | None = None,
        drift: bool | None = None,
    ) -> CumminsRun: ...
    def wave_loads(
        self,
        field: WaveField,
        t: _F64,
        x0: float | None = None,
        y0: float | None = None,
        psi0: float | None = None,
        slow_drift: bool | None = None,
        outside: str | None = None,
        part: str | None = None,
    ) -> _F64: ...
    def wave_motions(
        self,
        field: WaveField,
        t: _F64,
        x0: float | None = None,
        y0: float | None = None,
        psi0: float | None = None,
        outside: str | None = None,
    ) -> _F64: ...
