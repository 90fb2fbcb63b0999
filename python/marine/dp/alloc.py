"""Thrust allocation for azimuth thrusters (thesis Sec 4.6, eqs 4.64-4.76; Ch. 5 eqs 5.1-5.3).

The allocators are the Rust classes of ``marine._core.alloc`` (``help(QpAllocator)`` gives their
parameters). Forces in N, moments in N m, angles in rad, lengths in m. Every allocator returns an
:class:`AllocResult` holding the achieved generalised force and the unmet part (slack):
saturation is reported, never silent.
"""

from __future__ import annotations

from marine._core.alloc import (
    AllocResult,
    AllocRun,
    DynamicAllocator,
    FallbackUse,
    FixedQpAllocator,
    FixedQpResult,
    FixedQpRun,
    QpAllocator,
    SolveStatus,
    StaticAllocator,
    a_matrix,
    dls,
    t_matrix,
)

__all__ = [
    "AllocResult",
    "AllocRun",
    "DynamicAllocator",
    "FallbackUse",
    "FixedQpAllocator",
    "FixedQpResult",
    "FixedQpRun",
    "QpAllocator",
    "SolveStatus",
    "StaticAllocator",
    "a_matrix",
    "dls",
    "t_matrix",
]
