"""Heading wave filters and observers (per-step work in Rust, each with ``step`` and batch ``run``).

* :class:`FirstOrderFilter` - low-pass ``1/(1 + T s)`` or high-pass ``T s/(1 + T s)``;
* :class:`NotchFilter` - ``(s^2 + 2 zeta w_n s + w_n^2)/(s + w_n)^2`` (depth ``zeta`` at ``w_n``);
* :class:`WaveFilter` - 1 to 3 cascaded notches followed by a low-pass;
* :class:`HeadingEkf` - 5-state heading observer ``[xi_w, psi_w, psi, r, b]`` (Nomoto yaw model
  with rudder bias and a second-order wave-frequency model; multi-rate compass);
* :class:`WaveFreqObserver` - online estimate of the peak encounter frequency.

Every filter has its continuous response ``response(w)`` and the response of its exact
zero-order-hold discrete form ``response_discrete(w, h)``. Conventions: ``docs/decisions/navigation.md``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from marine import checks
from marine._core.estimate import FirstOrderFilter, HeadingEkf, NotchFilter, WaveFilter, WaveFreqObserver

__all__ = [
    "FirstOrderFilter",
    "HeadingEkf",
    "NotchFilter",
    "WaveFilter",
    "WaveFreqObserver",
    "magnitude_db",
]


def magnitude_db(response: npt.NDArray[np.complex128]) -> npt.NDArray[np.float64]:
    """``20 log10 |h|`` of a frequency response (dB); every ``|h|`` finite and > 0 (a zero of the
    response has no decibel value)."""
    h = checks.complex_array("response", response, nonzero=True)
    with np.errstate(over="ignore"):
        mag = checks.finite_result("magnitude_db |response|", np.abs(h))
    return np.asarray(20.0 * np.log10(mag), dtype=np.float64)
