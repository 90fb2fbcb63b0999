"""Dynamic positioning blocks (thesis Ch. 4-5): wave-filtering EKF, DTVSC, PID, thrust allocation.

Each block is usable alone and vessel-independent: M, D, thruster positions and limits are
parameters. Per-step work runs in Rust; batch ``run`` methods avoid Python loops.

:class:`DpLoop` steps the whole assembled loop (reference -> estimator -> law -> allocation, built
by the core's ``DpSystem::build`` as ``simulate`` and the ``dp_study`` kind build theirs) one
control sample per call, with reused output arrays; :class:`DpLoopBatch` steps N copies held in
numpy arrays per call.

Example
-------
>>> import numpy as np
>>> from marine.dp import StaticAllocator
>>> alloc = StaticAllocator(lx=[-0.789, -0.789, 0.636], ly=[-0.11, 0.11, 0.0], f_max=[21.9, 21.9, 10.0], h=0.1)
>>> r = alloc.step([5.0, 2.0, 1.0])
>>> np.round(np.degrees(r.alpha), 3).tolist()
[3.36, 3.926, 47.028]
"""

from __future__ import annotations

from marine._core.dpsystem import DpLoop, DpLoopBatch
from marine.dp.alloc import (
    AllocResult,
    AllocRun,
    DynamicAllocator,
    FixedQpAllocator,
    FixedQpResult,
    FixedQpRun,
    QpAllocator,
    StaticAllocator,
    a_matrix,
    dls,
    t_matrix,
)
from marine.dp.control import (
    Dtvsc,
    DtvscStep,
    Pid,
    PidGains,
    ReferenceFilter,
    ReferenceState,
    control_model,
    pid_pole_placement,
    velocity_reference,
)
from marine.dp.ekf import Ekf, EkfRun, UpdateReport, chi2_quantile, discretise, q_d_thesis_series

__all__ = [
    "AllocResult",
    "AllocRun",
    "DpLoop",
    "DpLoopBatch",
    "Dtvsc",
    "DtvscStep",
    "DynamicAllocator",
    "Ekf",
    "EkfRun",
    "FixedQpAllocator",
    "FixedQpResult",
    "FixedQpRun",
    "Pid",
    "PidGains",
    "QpAllocator",
    "ReferenceFilter",
    "ReferenceState",
    "StaticAllocator",
    "UpdateReport",
    "a_matrix",
    "chi2_quantile",
    "control_model",
    "discretise",
    "dls",
    "pid_pole_placement",
    "q_d_thesis_series",
    "t_matrix",
    "velocity_reference",
]
