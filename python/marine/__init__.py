"""marine: simulation, control and fault diagnosis of marine surface vessels.

A Rust core (``marine._core``) does every per-step computation; this package configures,
orchestrates and plots. Units are SI and angles radians, except in names ending ``_deg``.

Submodules
----------
math         rotations, ``ssa``, zero-order hold, fixed-step integration
waves        wave spectra, encounter frequency, seeded wave synthesis, RAO loads and drift
environment  wind (Isherwood, Blendermann, gusts), current, DP bias and wave-frequency models
seakeeping   1-DOF roll model, roll RAO per unit wave slope, roll spectra and time series
vessels      DP vessels (supply, osv, CyberShip 3), thrusters and faults
sim          multi-rate closed-loop DP engine, sensors, Python-controller hook
metrics      ISE, RMS, RR/RSR, maximum excursion
naval        4-DOF naval vessel, reduced sway-roll-yaw model, rudder and fins, linearisation
rrd          rudder roll damping: bounds, IMC, optimisation, LQG benchmark, time-domain evaluation
rolldamp     fin/rudder roll damping: zero dynamics, MIMO sliding mode, case study
dp           EKF wave filter, DTVSC, PID, thrust allocation
fdi          residuals, CUSUM, isolation, reconfiguration (thruster faults)
capability   static DP capability polars, single failures, consequence check
sweep        seeded, batched, resumable Monte Carlo sweeps (local or Dask)
config       TOML scenario files validated with pydantic
reproduce    regenerate the thesis' figures and tables (``marine reproduce``)
progress     progress of long Rust calls (campaigns, batches, studies) for a bar; Ctrl-C stops them
"""

from __future__ import annotations

from marine._core import __version__
from marine.errors import ConfigError, FileError, MarineError, NumericalError, SolverError

__all__ = ["ConfigError", "FileError", "MarineError", "NumericalError", "SolverError", "__version__"]
