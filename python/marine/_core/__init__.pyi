# Hand-written stubs of the Rust extension marine._core, checked by `python -m mypy.stubtest marine._core`.
# One stub file per submodule: `marine._core.<name>` (`<name>.pyi`) is crates/marine-py/src/<name>.rs, the
# binding of the core module `marine_core::<name>`. This file holds the top-level constants only.

from marine._core import alloc as alloc
from marine._core import capability as capability
from marine._core import control as control
from marine._core import course as course
from marine._core import current as current
from marine._core import disturbance as disturbance
from marine._core import dpsystem as dpsystem
from marine._core import estimate as estimate
from marine._core import fdi as fdi
from marine._core import hydro as hydro
from marine._core import integrate as integrate
from marine._core import kinematics as kinematics
from marine._core import math as math
from marine._core import naval as naval
from marine._core import parallel as parallel
from marine._core import quaternion as quaternion
from marine._core import rolldamp as rolldamp
from marine._core import rrd as rrd
from marine._core import seakeeping as seakeeping
from marine._core import sim as sim
from marine._core import studies as studies
from marine._core import vessel as vessel
from marine._core import waves as waves
from marine._core import wind as wind

__version__: str
G: float
RHO_WATER: float
RHO_AIR: float
