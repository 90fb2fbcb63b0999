"""Hydrodynamic databases from BEM codes (issue 18): readers into :class:`marine._core.hydro.HydroData`.

Every reader converts the source into the project's conventions (docs/decisions/hydro.md):

* body axes x forward, y starboard, z down (Fossen/SNAME); DOF order surge, sway, heave, roll,
  pitch, yaw; sources with z up and y to port (Capytaine, WAMIT) are mirrored with
  ``S = diag(1, -1, -1, 1, -1, -1)``: matrices ``S A S``, vectors ``S F``;
* time factor ``Re(X exp(+i w t))``: Capytaine's ``exp(-i w t)`` phasors are conjugated, WAMIT's
  are already ``exp(+i w t)``;
* headings: the direction the waves come *from*, relative to the bow, clockwise from above,
  ``theta = (pi - beta) mod 2 pi`` for a source angle ``beta`` of propagation *towards*,
  counter-clockwise from +x with z up;
* SI, dimensional, per metre of wave amplitude (drift per m^2); moments about the source's
  reference point (Capytaine's rotation centre, WAMIT's body origin), whose position is kept.
"""

from marine.hydro.capytaine import read_capytaine
from marine.hydro.core import SIGN, from_source_heading, make_hydro_data
from marine.hydro.wamit import read_wamit, write_wamit

__all__ = ["SIGN", "from_source_heading", "make_hydro_data", "read_capytaine", "read_wamit", "write_wamit"]
