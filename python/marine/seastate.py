"""Sea-state helpers (Rust core): fetch-limited JONSWAP and the fully developed sea.

* :func:`jonswap_fetch` - Hasselmann et al. (1973): ``alpha = 0.076 (U10^2/(F g))^0.22``,
  ``w_p = 22 (g^2/(U10 F))^(1/3)``, ``gamma = 3.3``; returns ``alpha``, ``wp`` (rad/s), the spectral
  ``hs`` (m) and, given ``omega``, ``s_omega`` (m^2 s), as a frozen :class:`FetchSea`.
* :func:`hs_fully_developed`, :func:`wind_speed_fully_developed`,
  :func:`peak_frequency_fully_developed` - Pierson-Moskowitz (1964) with the exact constants
  ``Hs = 0.2092 U19.5^2/g`` (published 0.21) and ``w_p = 0.877 g/U19.5`` (published 0.88).
"""

from __future__ import annotations

from marine._core.waves import (
    FetchSea,
    hs_fully_developed,
    jonswap_fetch,
    peak_frequency_fully_developed,
    wind_speed_fully_developed,
)

__all__ = [
    "FetchSea",
    "hs_fully_developed",
    "jonswap_fetch",
    "peak_frequency_fully_developed",
    "wind_speed_fully_developed",
]
