"""Static DP capability: vessel/thruster/environment description, load tables, polar computation.

The vessel file (TOML) looks like::

    kind = "capability"
    title = "Supply vessel, six thrusters"

    [vessel]
    length = 76.2          # L_oa, m
    beam = 18.8            # m
    draft = 6.0            # m
    frontal_wind_area = 180.0   # A_F, m^2
    lateral_wind_area = 650.0   # A_L, m^2

    [[thrusters]]
    name = "bow tunnel"
    kind = "tunnel"        # tunnel (90 deg), main (0 deg), fixed (alpha_deg), azimuth
    x = 30.0
    y = 0.0
    f_max = 100e3          # N
    # f_min = -100e3       # default: -f_max (tunnel), -0.6 f_max (main, astern); azimuths have none
    # forbidden_deg = [[-20.0, 20.0]]      # azimuth forbidden sectors (alpha, deg)
    # reduced = [[160.0, 200.0, 0.5]]      # azimuth reduced-thrust sectors (deg, deg, factor)

    [environment]
    relation = "beaufort_wmo"   # stand-in, see below; or "table" with [environment.table]
    dynamic_allowance = 0.0
    current_offset_deg = 0.0

    [analysis]
    direction_step_deg = 10.0
    failure_groups = [[0, 1]]   # e.g. a switchboard taking two thrusters (indices)

Load models (``[loads]``; every coefficient source stated; each replaceable by a table
``[loads.wind]`` etc. with ``angles_deg``, ``x``, ``y``, ``n`` per unit intensity):

* **wind** ``wind_model``: the project's wind-load models of :mod:`marine.environment`
  (``marine_core::wind``), evaluated for a ship at rest with the angle of attack
  ``gamma = -b`` (``b`` the direction the wind comes from relative to the bow, clockwise):
  ``tau = q [C_X(gamma) A_F, C_Y(gamma) A_L, C_N(gamma) A_L L_oa]``, ``q = rho_a V^2 / 2``,
  ``rho_a = 1.225 kg/m^3``.

  - ``"blendermann"`` (default): Blendermann (1994) coefficients of ship type
    ``blendermann_type`` (default ``offshore_supply_vessel``) as tabulated in Fossen (2021)
    Table 10.x, with ``[vessel] lateral_centroid_height`` (``s_H``, default ``A_L/(2 L_oa)``:
    the centroid of a rectangle of the mean height) and ``lateral_centroid_x`` (``s_L``,
    default 0);
  - ``"isherwood"``: Isherwood (1972) regression for merchant ships (Fossen 2021 Sec 10.1.1),
    needing ``[loads.isherwood]`` ``superstructure_area`` (A_SS, m^2), ``perimeter`` (S, m),
    ``centroid_from_bow`` (C, m), ``masts`` (M);
  - ``"fossen_simplified"`` (the earlier stand-in, kept for quick studies): Fossen (2021) Sec
    10.1 simplified coefficients ``X = -q A_F c_x cos b``, ``Y = -q A_L c_y sin b``,
    ``N = -q A_L L c_n sin 2b`` with ``c_x = 0.7``, ``c_y = 0.8``, ``c_n = 0.1`` (mid-range of
    Fossen's intervals for a homogeneous superstructure).
* **current** ``current_model``: ``"vessel"`` = the project's hull model
  (``marine_core::vessel::Vessel3`` of ``[vessel] name``: supply, osv or cybership3), load
  ``-(C(nu_r) nu_r + D nu_r + d_NL(nu_r))`` with ``nu_r = V_c [cos b, sin b, 0]`` (linear in
  ``V_c`` for the supply vessel's linear damping; includes the Munk moment and the cross-flow drag
  for the osv) - the same model the time-domain runs integrate; ``"cross_flow"`` = stand-in
  ``X = -q_c B T c_xc cos b |cos b|``, ``Y = -q_c L T c_yc sin b |sin b|``,
  ``N = -q_c L^2 T c_nc sin 2b``, ``q_c = rho V_c^2 / 2`` (``c_xc = 0.1``, ``c_yc = 0.9``,
  ``c_nc = 0.05``); ``"auto"`` (default) = ``"vessel"`` for a built-in vessel name, else
  ``"cross_flow"``.
* **mean wave drift** (reflection bound; no drift QTFs of the bundled hulls are available): the
  frequency-independent drift coefficient ``D(chi) = -(R^2/2) [B cos b|cos b|, L sin b|sin b|, 0]``
  per unit wave amplitude squared (``chi = b + pi`` the encounter angle of
  ``marine_core::waves``), ``R^2 = drift_reflection = 0.5``. The project's mean-drift model
  ``F = rho g sum_k D(w_k, chi) A_k^2`` (``marine_core::waves::mean_drift``) gives, for a
  frequency-independent ``D`` and ``sum_k A_k^2 = 2 m0 = Hs^2/8``, the static load
  ``rho g Hs^2/16 R^2 [...]`` used here; the time-domain runs use the same table through the
  project's slowly-varying (Newman) drift.

Environment relation ``beaufort_wmo`` (a clearly named **stand-in**, not DNV-ST-0111 Table 2-1,
whose values could not be verified here): level = Beaufort number 0-12, wind speed
``V = 0.836 B^(3/2)`` m/s (WMO empirical Beaufort formula, 10 m height), Hs = the WMO "probable
wave height" of each Beaufort class (0, 0.1, 0.2, 0.6, 1, 2, 3, 4, 5.5, 7, 9, 11.5, 14 m),
current 0.75 m/s at every level, and (time domain only) the peak period of a fully developed
Pierson-Moskowitz sea of that Hs, ``Tp = (2 pi / 0.877) sqrt(Hs / (0.21 g))`` (PM:
``Hs = 0.21 U^2/g``, ``w_p = 0.877 g/U``; Fossen 2021 Sec 10.2), at least 1 s. Wind, waves and
current come from the same direction unless ``current_offset_deg`` says otherwise.

Time-domain analysis (``[time_domain]``, :func:`marine.capability.timedomain.run_time_domain`):
see :mod:`marine.capability.timedomain`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import Field, field_validator, model_validator

from marine import _core, checks
from marine.config import (
    MAX_AREA,
    MAX_CURRENT_SPEED,
    MAX_DIMENSION,
    MAX_LIST,
    MAX_SEEDS,
    MAX_STEPS,
    MAX_THRUSTERS,
    MAX_WIND_SPEED,
    MIN_AREA,
    MIN_DIMENSION,
    SEED_MAX,
    ConfigModel,
    HydroCog,
    HydroMass,
    HydroRadii,
    SymmetryTol,
    check_steps,
    load_toml,
    pair,
    refuse_unused,
    triple,
    validate,
)
from marine.errors import ConfigError
from marine.results import Result

if TYPE_CHECKING:
    from pathlib import Path

    import pandas as pd

__all__ = [
    "BEAUFORT_WMO",
    "BUILTIN_VESSELS",
    "CapabilityResult",
    "CapabilityScenario",
    "as_scenario",
    "build_problem",
    "current_vessel",
    "drift_coefficients",
    "imported_data",
    "imported_drift",
    "load_tables",
    "loads_note",
    "pm_peak_period",
    "relation_of",
    "run_capability",
    "wind_model",
]

F64 = npt.NDArray[np.float64]
RHO_AIR = _core.RHO_AIR
RHO_WATER = _core.RHO_WATER
G = _core.G

#: Beaufort 0-12: (level, wind speed m/s, Hs m, current m/s) - stand-in relation (see module doc)
BEAUFORT_WMO: tuple[list[float], list[float], list[float], list[float]] = (
    [float(b) for b in range(13)],
    [0.836 * b**1.5 for b in range(13)],
    [0.0, 0.1, 0.2, 0.6, 1.0, 2.0, 3.0, 4.0, 5.5, 7.0, 9.0, 11.5, 14.0],
    [0.75] * 13,
)

BUILTIN_VESSELS = ("supply", "osv", "cybership3")


def pm_peak_period(hs: float) -> float:
    """Peak period (s) of a fully developed Pierson-Moskowitz sea of significant height ``hs`` (m).

    ``Hs = 0.21 U^2 / g`` and ``w_p = 0.877 g / U`` give ``Tp = (2 pi/0.877) sqrt(Hs/(0.21 g))``;
    floored at 1 s (the period is irrelevant for a calm sea but must be positive).
    """
    hs = checks.number("hs", hs, 0.0, MAX_HS, unit="m")
    return max(1.0, 2.0 * math.pi / 0.877 * math.sqrt(hs / (0.21 * G)))


#: Most failure groups (each is one more polar).
MAX_FAILURE_GROUPS = 256
#: Most gust or wave components of a time-domain run.
MAX_COMPONENTS = 10_000
#: Largest significant wave height of an environment table, m (the highest measured are ~30 m).
MAX_HS = 100.0
#: Finest direction step, deg (3600 directions).
MIN_DIRECTION_STEP_DEG = 0.1
#: Finest bisection tolerance on the level (the bisection ends after ~log2(range / tolerance) steps).
MIN_TOLERANCE = 1e-9


class VesselSection(ConfigModel):
    """``[vessel]``: main dimensions and wind areas."""

    name: str = "vessel"
    length: float = Field(ge=MIN_DIMENSION, le=MAX_DIMENSION, description="length overall, m")
    beam: float = Field(ge=MIN_DIMENSION, le=MAX_DIMENSION, description="beam, m")
    draft: float = Field(ge=MIN_DIMENSION, le=MAX_DIMENSION, description="draft, m")
    frontal_wind_area: float = Field(ge=MIN_AREA, le=MAX_AREA, description="A_F, m^2")
    lateral_wind_area: float = Field(ge=MIN_AREA, le=MAX_AREA, description="A_L, m^2")
    lateral_centroid_height: float | None = Field(
        None,
        ge=0,
        le=MAX_DIMENSION,
        description="s_H: height of the centroid of A_L above the waterline, m (default A_L / (2 L))",
    )
    lateral_centroid_x: float = Field(
        0.0, ge=-MAX_DIMENSION, le=MAX_DIMENSION, description="s_L: centroid of A_L forward of the main section, m"
    )
    hydro: str | None = Field(
        None,
        min_length=1,
        max_length=4096,
        description="imported vessel: Capytaine .nc file or WAMIT stem, relative to the scenario file "
        "(gives the mean wave drift; docs/decisions/hydro.md, 'Capability of an imported vessel')",
    )
    mass: HydroMass = None
    cog: HydroCog = None
    radii_of_gyration: HydroRadii = None
    symmetry_tol: SymmetryTol = 5e-2

    @model_validator(mode="after")
    def _centroid(self) -> VesselSection:
        if self.hydro is None:
            extra = [k for k in ("mass", "cog", "radii_of_gyration") if getattr(self, k) is not None]
            if extra:
                raise ValueError(f"{', '.join(extra)} only with hydro = 'file' (an imported vessel)")
            # a database's option: given, not ignored
            refuse_unused(self, ("symmetry_tol",), "with hydro = 'file' (an imported vessel)")
        if not -self.length <= self.lateral_centroid_x <= self.length:
            raise ValueError(
                f"lateral_centroid_x within [-length, length] = [{-self.length:g}, {self.length:g}] m "
                f"(got {self.lateral_centroid_x:g})"
            )
        return self


class ThrusterSection(ConfigModel):
    """``[[thrusters]]``: one thruster."""

    name: str
    kind: Literal["azimuth", "tunnel", "main", "fixed"]
    x: float
    y: float
    f_max: float = Field(gt=0, description="maximum thrust, N")
    f_min: float | None = Field(None, description="minimum (most negative) thrust, N; fixed-direction only")
    alpha_deg: float | None = Field(None, description="direction of positive thrust (fixed only), deg")
    forbidden_deg: list[pair] = Field(default_factory=list, max_length=MAX_LIST)
    reduced: list[triple] = Field(default_factory=list, max_length=MAX_LIST)
    time_constant: float = Field(3.0, ge=0, description="first-order thrust time constant (time domain), s")
    rate_deg_s: float = Field(10.0, gt=0, description="azimuth slew rate (time domain), deg/s")

    @model_validator(mode="after")
    def _kind(self) -> ThrusterSection:
        if self.kind != "azimuth" and (self.forbidden_deg or self.reduced):
            raise ValueError(
                f"forbidden_deg/reduced only for azimuth thrusters (thruster {self.name!r} is {self.kind})"
            )
        if self.kind == "fixed" and self.alpha_deg is None:
            raise ValueError(f"alpha_deg for a fixed thruster ({self.name!r})")
        if self.kind == "azimuth" and (self.f_min is not None or self.alpha_deg is not None):
            raise ValueError(f"no f_min/alpha_deg for an azimuth thruster ({self.name!r})")
        if self.f_min is not None and self.f_min >= self.f_max:
            raise ValueError(f"f_min < f_max for {self.name!r} (got f_min = {self.f_min}, f_max = {self.f_max})")
        for _start, _end, fac in self.reduced:
            if not 0.0 <= fac <= 1.0:
                raise ValueError(f"reduced-sector factor in [0, 1] for {self.name!r} (got {fac})")
        return self

    def resolved(self) -> tuple[str, float, float, float]:
        """(core kind, f_min, f_max, alpha rad)."""
        if self.kind == "azimuth":
            return "azimuth", 0.0, self.f_max, 0.0
        alpha = {"tunnel": 90.0, "main": 0.0}.get(self.kind, self.alpha_deg or 0.0)
        if self.alpha_deg is not None:
            alpha = self.alpha_deg
        default_min = -self.f_max if self.kind in ("tunnel", "fixed") else -0.6 * self.f_max
        return "fixed", self.f_min if self.f_min is not None else default_min, self.f_max, math.radians(alpha)


class TableSection(ConfigModel):
    """A load table per unit intensity: angles (deg, from, relative to the bow) and X, Y, N."""

    angles_deg: list[float] = Field(min_length=1, max_length=MAX_LIST)
    x: list[float] = Field(max_length=MAX_LIST)
    y: list[float] = Field(max_length=MAX_LIST)
    n: list[float] = Field(max_length=MAX_LIST)

    @model_validator(mode="after")
    def _lengths(self) -> TableSection:
        for k in ("x", "y", "n"):
            if len(getattr(self, k)) != len(self.angles_deg):
                raise ValueError(f"{k} of the same length as angles_deg ({len(self.angles_deg)})")
        return self


class IsherwoodSection(ConfigModel):
    """``[loads.isherwood]``: the hull data Isherwood's regression needs beyond ``[vessel]``."""

    superstructure_area: float = Field(ge=0, description="A_SS, lateral area of the superstructure, m^2")
    perimeter: float = Field(ge=0, description="S, perimeter of the lateral projection (no waterline, masts), m")
    centroid_from_bow: float = Field(ge=0, description="C, distance from the bow to the centroid of A_L, m")
    masts: float = Field(0.0, ge=0, description="M, number of distinct groups of masts or king posts")


class LoadsSection(ConfigModel):
    """``[loads]``: load models (see the module documentation), or tables that replace them."""

    wind_model: Literal["blendermann", "isherwood", "fossen_simplified"] = "blendermann"
    blendermann_type: str = Field(
        "offshore_supply_vessel",
        description="ship type of Blendermann's table (marine.environment.blendermann_ship_types)",
    )
    isherwood: IsherwoodSection | None = None
    current_model: Literal["auto", "vessel", "cross_flow"] = "auto"
    wind_cx: float = 0.7
    wind_cy: float = 0.8
    wind_cn: float = 0.1
    current_cx: float = 0.1
    current_cy: float = 0.9
    current_cn: float = 0.05
    drift_reflection: float = Field(0.5, ge=0, le=1)
    drift_gamma: float = Field(
        1.0,
        ge=1,
        le=20,
        description="JONSWAP peak enhancement of the sea of each level for the drift of an imported vessel "
        "(1 = Pierson-Moskowitz, matching the relation's default Tp)",
    )
    wind: TableSection | None = None
    current: TableSection | None = None
    drift: TableSection | None = None

    @field_validator("blendermann_type")
    @classmethod
    def _ship_type(cls, v: str) -> str:
        # named here, as the file's key (the core would name its own blendermann.ship_type)
        types = _core.wind.blendermann_ship_types()
        if v not in types:
            raise ValueError(f"one of {types}")
        return v


class RelationTable(ConfigModel):
    """``[environment.table]``: level, wind speed, Hs, current speed (non-decreasing)."""

    level: list[float] = Field(min_length=1, max_length=MAX_LIST)
    wind_speed: list[Annotated[float, Field(ge=0, le=MAX_WIND_SPEED)]] = Field(max_length=MAX_LIST, description="m/s")
    hs: list[Annotated[float, Field(ge=0, le=MAX_HS)]] = Field(max_length=MAX_LIST, description="m")
    current_speed: list[Annotated[float, Field(ge=0, le=MAX_CURRENT_SPEED)]] = Field(
        max_length=MAX_LIST, description="m/s"
    )
    tp: list[Annotated[float, Field(gt=0, le=100.0)]] | None = Field(
        None, max_length=MAX_LIST, description="peak period per level, s (default: PM of the Hs)"
    )


class EnvironmentSection(ConfigModel):
    """``[environment]``: environment relation and margins."""

    relation: Literal["beaufort_wmo", "table"] = "beaufort_wmo"
    table: RelationTable | None = None
    dynamic_allowance: float = Field(0.0, ge=0, description="thrusters must balance (1 + a) x the mean load")
    current_offset_deg: float = Field(0.0, ge=-360, le=360)
    include_wind: bool = True
    include_current: bool = True
    include_drift: bool = True

    @model_validator(mode="after")
    def _table(self) -> EnvironmentSection:
        if (self.relation == "table") != (self.table is not None):
            raise ValueError("a [environment.table] exactly when relation = 'table'")
        return self


class AnalysisSection(ConfigModel):
    """``[analysis]``: directions and failure groups."""

    direction_step_deg: float = Field(10.0, ge=MIN_DIRECTION_STEP_DEG, le=90)
    failure_groups: list[Annotated[list[int], Field(max_length=MAX_THRUSTERS)]] = Field(
        default_factory=list, max_length=MAX_FAILURE_GROUPS
    )
    tolerance: float = Field(1e-3, ge=MIN_TOLERANCE, description="bisection tolerance on the level")


class TimeDomainSection(ConfigModel):
    """``[time_domain]``: closed-loop runs of the Level-3 style analysis (defaults: a short run)."""

    radius_limit: float = Field(5.0, gt=0, description="limit of the position excursion radius, m")
    heading_limit_deg: float = Field(3.0, gt=0, description="limit of the heading deviation, deg")
    duration: float = Field(1200.0, gt=0, description="simulated time per run, s")
    transient: float = Field(600.0, ge=0, description="footprint over t >= transient, s")
    ramp: float = Field(200.0, ge=0, description="loads and current ramped in over this time, s")
    dt: float = Field(0.1, gt=0, description="plant step, s")
    control_dt: float = Field(0.1, gt=0, description="controller sample time, s")
    decimate: int = Field(10, ge=1, le=MAX_STEPS)
    seeds: list[Annotated[int, Field(ge=0, le=SEED_MAX)]] = Field(
        default_factory=lambda: [1, 2], min_length=1, max_length=MAX_SEEDS
    )
    statistic: Literal["worst", "quantile"] = "worst"
    quantile: float = Field(0.9, gt=0, le=1)
    direction_step_deg: float = Field(45.0, ge=MIN_DIRECTION_STEP_DEG, le=180)
    tolerance: float = Field(0.25, ge=MIN_TOLERANCE, description="bisection tolerance on the level")
    omega_n: triple = (0.06, 0.06, 0.08)
    zeta: float = Field(0.9, gt=0)
    feedback: Literal["state", "measured", "ekf"] = Field(
        "state", description="controller input: true LF state, low-passed measurements, or the wave-filtering EKF"
    )
    filter_time_constant: float = Field(10.0, gt=0)
    gust: Literal["harris", "norsok", "none"] = "harris"
    gust_components: int = Field(64, ge=1, le=MAX_COMPONENTS)
    gust_band: pair = (0.005, 0.6)
    wave_components: int = Field(64, ge=1, le=MAX_COMPONENTS)
    wave_band: pair = (0.2, 2.5)
    jonswap_gamma: float = Field(3.3, ge=1, le=20)
    wf_std_per_hs: triple = (0.1, 0.1, 0.002)
    wf_lambda: float = Field(0.1, gt=0)
    in_sweep: bool = Field(False, description="add the time-domain limits to the metrics (marine run and marine sweep)")

    @model_validator(mode="after")
    def _grid(self) -> TimeDomainSection:
        check_steps(self.duration, self.dt, self.decimate, "")
        return self


class CapabilityScenario(ConfigModel):
    """A capability vessel file."""

    kind: Literal["capability"] = "capability"
    title: str = ""
    vessel: VesselSection
    thrusters: list[ThrusterSection] = Field(min_length=1, max_length=MAX_THRUSTERS)
    environment: EnvironmentSection = EnvironmentSection()
    loads: LoadsSection = LoadsSection()
    analysis: AnalysisSection = AnalysisSection()
    time_domain: TimeDomainSection = Field(default_factory=lambda: TimeDomainSection())

    @model_validator(mode="after")
    def _groups(self) -> CapabilityScenario:
        ih = self.loads.isherwood
        if ih is not None and ih.centroid_from_bow > self.vessel.length:
            raise ValueError(
                f"loads.isherwood.centroid_from_bow <= vessel.length = {self.vessel.length:g} m "
                f"(got {ih.centroid_from_bow:g})"
            )
        if self.vessel.hydro is not None:
            _check_imported(self)
        _check_unused_loads(self)
        n = len(self.thrusters)
        for g in self.analysis.failure_groups:
            bad = [i for i in g if not 0 <= i < n]
            if bad:
                raise ValueError(f"failure group indices in [0, {n}) (got {g})")
        return self


def _check_unused_loads(sc: CapabilityScenario) -> None:
    """Load coefficients that the chosen models would not use are refused, not ignored: the wind
    coefficients belong to ``wind_model = 'fossen_simplified'``, the current ones to the quadratic
    cross flow, the reflection to the drift bound of a hull without a database (each unless a
    table replaces that load)."""
    ld = sc.loads

    def refuse(keys: tuple[str, ...], why: str) -> None:
        refuse_unused(ld, keys, why, prefix="loads.")

    if ld.wind is not None:
        refuse(("wind_cx", "wind_cy", "wind_cn"), "without a [loads.wind] table (the table replaces them)")
    elif ld.wind_model != "fossen_simplified":
        refuse(("wind_cx", "wind_cy", "wind_cn"), f"with wind_model = 'fossen_simplified' (got {ld.wind_model!r})")
    if ld.current is not None:
        refuse(CURRENT_COEFFICIENTS, "without a [loads.current] table (the table replaces them)")
    elif sc.vessel.hydro is None and current_vessel(sc) is not None:
        refuse(
            CURRENT_COEFFICIENTS,
            f"with the quadratic cross flow (the {sc.vessel.name} hull's own model gives the current load; "
            "current_model = 'cross_flow' to use them)",
        )
    if ld.drift is not None:
        refuse(("drift_reflection",), "without a [loads.drift] table (the table replaces it)")
    elif sc.vessel.hydro is not None:
        refuse(("drift_reflection",), "for a hull without a database (the imported vessel's drift comes from it)")


#: Quadratic current-drag coefficients an imported vessel must state (no default for a BEM hull).
CURRENT_COEFFICIENTS = ("current_cx", "current_cy", "current_cn")


def _check_imported(sc: CapabilityScenario) -> None:
    """An imported vessel (``[vessel] hydro``): the current load is the quadratic cross-flow model
    with the user's coefficients (or a table), never the built-in hull models."""
    ld = sc.loads
    if ld.current_model == "vessel":
        raise ValueError(
            "loads.current_model = 'cross_flow' (or 'auto') for an imported vessel.hydro, got 'vessel': the "
            "potential-flow database carries no viscous current drag (give current_cx, current_cy, current_cn "
            "or a [loads.current] table)"
        )
    if ld.current is None and sc.environment.include_current:
        missing = [k for k in CURRENT_COEFFICIENTS if k not in ld.model_fields_set]
        if missing:
            raise ValueError(
                f"loads.{missing[0]}: expected the quadratic current-drag coefficients "
                f"{', '.join(CURRENT_COEFFICIENTS)} stated for an imported vessel.hydro (the database has no "
                "viscous current drag; the stand-in defaults are for ship hulls), or a [loads.current] table"
            )


_ANG = np.radians(np.arange(0.0, 360.0, 5.0))


def _table(t: TableSection) -> tuple[list[float], list[float], list[float], list[float]]:
    order = np.argsort(np.mod(np.radians(t.angles_deg), 2 * np.pi))
    a = np.mod(np.radians(t.angles_deg), 2 * np.pi)[order]
    return (
        a.tolist(),
        np.asarray(t.x)[order].tolist(),
        np.asarray(t.y)[order].tolist(),
        np.asarray(t.n)[order].tolist(),
    )


def wind_model(sc: CapabilityScenario) -> tuple[str, list[float]] | None:
    """``(kind, parameters)`` of the project wind model selected by ``[loads] wind_model``.

    ``("blendermann", [CD_t, CD_l_AF(0), CD_l_AF(pi), delta, kappa, A_F, A_L, L_oa, s_H, s_L])`` or
    ``("isherwood", [L_oa, B, A_L, A_F, A_SS, S, C, M])``; None for the simplified stand-in.
    """
    v, ld = sc.vessel, sc.loads
    if ld.wind_model == "blendermann":
        bp = _core.wind.blendermann_params(ld.blendermann_type)
        params = [bp.cd_t, bp.cd_l_af_bow, bp.cd_l_af_stern, bp.delta, bp.kappa]
        s_h = v.lateral_centroid_height
        if s_h is None:
            s_h = 0.5 * v.lateral_wind_area / v.length
            if s_h > MAX_DIMENSION:  # the bound of a given s_H holds for the default too
                raise ConfigError(
                    f"vessel.lateral_centroid_height: its default 0.5 * vessel.lateral_wind_area / vessel.length = "
                    f"0.5 * {v.lateral_wind_area:g} / {v.length:g} m = {s_h:g} m is above {MAX_DIMENSION:g} m; "
                    "expected a lateral wind area and length of one vessel, or vessel.lateral_centroid_height given"
                )
        return "blendermann", [
            *params,
            v.frontal_wind_area,
            v.lateral_wind_area,
            v.length,
            s_h,
            v.lateral_centroid_x,
        ]
    if ld.wind_model == "isherwood":
        ih = ld.isherwood
        if ih is None:
            raise ConfigError(
                "loads.isherwood: expected a [loads.isherwood] section (superstructure_area, perimeter, "
                "centroid_from_bow, masts) when loads.wind_model = 'isherwood'"
            )
        return "isherwood", [
            v.length,
            v.beam,
            v.lateral_wind_area,
            v.frontal_wind_area,
            ih.superstructure_area,
            ih.perimeter,
            ih.centroid_from_bow,
            ih.masts,
        ]
    return None


def current_vessel(sc: CapabilityScenario) -> str | None:
    """Name of the built-in hull model whose hydrodynamics give the current load, or None."""
    model = sc.loads.current_model
    if sc.vessel.hydro is not None:
        return None  # an imported vessel: cross-flow coefficients or a table (_check_imported)
    if model == "auto":
        return sc.vessel.name if sc.vessel.name in BUILTIN_VESSELS else None
    if model == "vessel":
        if sc.vessel.name not in BUILTIN_VESSELS:
            raise ConfigError(
                f"vessel.name: expected one of {list(BUILTIN_VESSELS)} for loads.current_model = 'vessel' "
                f"(got {sc.vessel.name!r}); use current_model = 'cross_flow' for other hulls"
            )
        return sc.vessel.name
    return None


def drift_coefficients(sc: CapabilityScenario, angles: F64) -> F64:
    """Reflection-bound drift coefficients ``D`` (n, 3) per unit amplitude^2 (m, m, m^2... per m of
    the normalised table: multiply by ``rho g``) at directions ``angles`` the waves come from."""
    v = sc.vessel
    r2 = sc.loads.drift_reflection
    c, s = np.cos(angles), np.sin(angles)
    return np.column_stack([-0.5 * r2 * v.beam * c * np.abs(c), -0.5 * r2 * v.length * s * np.abs(s), 0.0 * c])


def load_tables(sc: CapabilityScenario) -> dict[str, tuple[list[float], list[float], list[float], list[float]] | None]:
    """Wind (per (m/s)^2), drift (per m^2 of Hs^2), current (per (m/s)^2) load tables.

    The current entry is None when the hull model gives the current load (see :func:`current_vessel`).
    """
    v, ld, env = sc.vessel, sc.loads, sc.environment
    b = _ANG
    c, s, s2 = np.cos(b), np.sin(b), np.sin(2 * b)
    out: dict[str, tuple[list[float], list[float], list[float], list[float]] | None] = {}
    wm = wind_model(sc)
    if ld.wind is not None:
        out["wind"] = _table(ld.wind)
    elif wm is not None:
        kind, p = wm
        model = (
            _core.wind.WindLoadModel.blendermann((p[0], p[1], p[2], p[3], p[4]), *p[5:])
            if kind == "blendermann"
            else _core.wind.WindLoadModel.isherwood(*p)
        )
        # ship at rest: relative wind = true wind, angle of attack gamma = -b (marine.environment)
        f = model.loads(RHO_AIR, np.ones_like(b), np.ascontiguousarray(-b))
        out["wind"] = (b.tolist(), f[:, 0].tolist(), f[:, 1].tolist(), f[:, 3].tolist())
    else:
        q = 0.5 * RHO_AIR
        out["wind"] = (
            b.tolist(),
            (-q * v.frontal_wind_area * ld.wind_cx * c).tolist(),
            (-q * v.lateral_wind_area * ld.wind_cy * s).tolist(),
            (-q * v.lateral_wind_area * v.length * ld.wind_cn * s2).tolist(),
        )
    if ld.current is not None:
        out["current"] = _table(ld.current)
    elif current_vessel(sc) is not None:
        out["current"] = None
    else:
        q = 0.5 * RHO_WATER
        out["current"] = (
            b.tolist(),
            (-q * v.beam * v.draft * ld.current_cx * c * np.abs(c)).tolist(),
            (-q * v.length * v.draft * ld.current_cy * s * np.abs(s)).tolist(),
            (-q * v.length**2 * v.draft * ld.current_cn * s2).tolist(),
        )
    if ld.drift is not None:
        out["drift"] = _table(ld.drift)
    elif v.hydro is not None:
        out["drift"] = None  # from the database, per level (imported_drift)
    else:
        # F = rho g D sum A_k^2 with sum A_k^2 = Hs^2 / 8 (see the module documentation)
        d = drift_coefficients(sc, b) * (RHO_WATER * G / 8.0)
        out["drift"] = (b.tolist(), d[:, 0].tolist(), d[:, 1].tolist(), d[:, 2].tolist())
    for key, flag in (("wind", env.include_wind), ("current", env.include_current), ("drift", env.include_drift)):
        if not flag:
            out[key] = None
    return out


def relation_of(sc: CapabilityScenario) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
    """``(level, wind speed, Hs, current speed, Tp)`` of the scenario's environment relation."""
    if sc.environment.table is not None:
        t = sc.environment.table
        n = len(t.level)
        for name in ("wind_speed", "hs", "current_speed"):
            if len(getattr(t, name)) != n:
                raise ConfigError(
                    f"environment.table.{name}: expected {n} values (one per level), got {len(getattr(t, name))}"
                )
        tp = t.tp if t.tp is not None else [pm_peak_period(h) for h in t.hs]
        if len(tp) != n:
            raise ConfigError(f"environment.table.tp: expected {n} values (one per level), got {len(tp)}")
        return list(t.level), list(t.wind_speed), list(t.hs), list(t.current_speed), list(tp)
    lev, vw, hs, vc = BEAUFORT_WMO
    return lev, vw, hs, vc, [pm_peak_period(h) for h in hs]


def imported_data(sc: CapabilityScenario, source: str | None = None) -> _core.hydro.HydroData:
    """The database of ``[vessel] hydro`` (relative paths against the folder of ``source``, the
    scenario file)."""
    from marine.hydro.vessel import hydro_path, load_hydro, mass_matrix

    v = sc.vessel
    if v.hydro is None:
        raise ConfigError("vessel.hydro: expected an imported vessel (a Capytaine .nc file or WAMIT stem), got none")
    return load_hydro(
        hydro_path(v.hydro, source),
        m_rb=mass_matrix(v.mass, v.cog, v.radii_of_gyration),
        symmetry_tol=v.symmetry_tol,
    )


def imported_drift(
    sc: CapabilityScenario, data: _core.hydro.HydroData
) -> list[tuple[list[float], list[float], list[float], list[float]]] | None:
    """Mean wave drift (X, Y, N) of an imported vessel at every level of the relation, per heading
    of the database: ``2 int S(w) D(w, beta) dw`` (:func:`marine.hydro.vessel.mean_drift_load`) for
    a JONSWAP sea (``loads.drift_gamma``) of the level's Hs and Tp; None when the database has no
    drift coefficients (the drift is then zero, stated in the report)."""
    from marine.hydro.vessel import HORIZONTAL, mean_drift_load

    if data.drift is None:
        return None
    _, _, hs, _, tp = relation_of(sc)
    angles = np.asarray(data.heading).tolist()
    out = []
    for h, t in zip(hs, tp, strict=True):
        f = mean_drift_load(data, h, t, sc.loads.drift_gamma)[:, list(HORIZONTAL)]
        out.append((angles, f[:, 0].tolist(), f[:, 1].tolist(), f[:, 2].tolist()))
    return out


def loads_note(sc: CapabilityScenario, source: str | None = None) -> str:
    """The load models of an imported vessel, for the report ("" for a built-in hull)."""
    v, ld = sc.vessel, sc.loads
    if v.hydro is None:
        return ""
    if not sc.environment.include_drift:
        drift = "excluded (environment.include_drift = false)"
    elif ld.drift is not None:
        drift = "from the [loads.drift] table"
    elif imported_data(sc, source).drift is None:
        drift = "**zero**: the database has no mean-drift coefficients"
    else:
        drift = f"2 int S(w) D(w, beta) dw of the database, JONSWAP gamma = {ld.drift_gamma:g} at each level's Hs, Tp"
    current = (
        "from the [loads.current] table"
        if ld.current is not None
        else f"quadratic cross flow, c_xc = {ld.current_cx:g}, c_yc = {ld.current_cy:g}, c_nc = {ld.current_cn:g}"
    )
    return (
        f"Imported vessel `{v.hydro}` (docs/decisions/hydro.md, 'Capability of an imported vessel'): "
        f"mean wave drift {drift}; current load {current}; wind load `{ld.wind_model}`. "
        "Thruster positions are relative to the database's reference point."
    )


def build_problem(sc: CapabilityScenario, source: str | None = None) -> _core.capability.CapabilityProblem:
    """The Rust capability problem of a validated scenario (``source``: the scenario file, against
    whose folder a relative ``[vessel] hydro`` is resolved)."""
    res = [t.resolved() for t in sc.thrusters]
    rel = relation_of(sc)[:4]
    tables = load_tables(sc)
    drift_levels = (
        imported_drift(sc, imported_data(sc, source))
        if sc.vessel.hydro is not None and sc.loads.drift is None and sc.environment.include_drift
        else None
    )
    hull = current_vessel(sc) if sc.environment.include_current and sc.loads.current is None else None
    return _core.capability.CapabilityProblem(
        [t.name for t in sc.thrusters],
        [r[0] for r in res],
        [t.x for t in sc.thrusters],
        [t.y for t in sc.thrusters],
        [r[1] for r in res],
        [r[2] for r in res],
        [r[3] for r in res],
        [[(math.radians(a), math.radians(b)) for a, b in t.forbidden_deg] for t in sc.thrusters],
        [[(math.radians(a), math.radians(b), f) for a, b, f in t.reduced] for t in sc.thrusters],
        (rel[0], rel[1], rel[2], rel[3]),
        wind=tables["wind"],
        drift=tables["drift"],
        current=tables["current"],
        current_offset=math.radians(sc.environment.current_offset_deg),
        dynamic_allowance=sc.environment.dynamic_allowance,
        current_vessel=hull,
        drift_levels=drift_levels,
    )


@dataclass(repr=False)
class CapabilityResult(Result):
    """Capability polars: intact, every single failure, failure groups, worst-case envelope.

    Attributes
    ----------
    directions_deg : numpy.ndarray
        Directions the environment comes from, deg (0 = ahead, 90 = starboard).
    intact : numpy.ndarray
        Highest environment level held with every thruster, per direction (Beaufort number for
        the default relation).
    single : dict of str to numpy.ndarray
        Thruster name -> the level held with that thruster failed.
    groups : dict of str to numpy.ndarray
        ``"a+b"`` -> the level held with the failure group failed.
    utilisation : numpy.ndarray or None
        Per direction and thruster, thrust used over its maximum at the intact limit, -.

    Examples
    --------
    >>> from marine.capability import run_capability
    >>> res = run_capability("capability_osv", failures=False)
    >>> df = res.to_pandas()           # one row per direction
    >>> ax = res.plot()                # the polar plot
    """

    directions_deg: F64
    intact: F64
    single: dict[str, F64] = field(default_factory=dict)
    groups: dict[str, F64] = field(default_factory=dict)
    utilisation: F64 | None = None

    @property
    def worst_single(self) -> F64:
        """Per direction, the lowest capability over every single thruster failure."""
        if not self.single:
            return self.intact
        out: F64 = np.min(np.vstack(list(self.single.values())), axis=0)
        return out

    def to_pandas(self) -> pd.DataFrame:
        """One row per direction: ``direction_deg``, ``intact``, ``fail:NAME``, ``group:A+B``,
        ``worst_single``."""
        from marine.capability.report import result_table

        return result_table(self)

    def summary(self) -> dict[str, Any]:
        """Directions, lowest intact and worst-single-failure levels, number of failure cases."""
        return {
            "directions": len(self.directions_deg),
            "intact_min": float(np.min(self.intact)),
            "worst_single_min": float(np.min(self.worst_single)),
            "failures": len(self.single) + len(self.groups),
        }

    def plot(self, ax: Any = None, title: str = "DP capability", **kwargs: Any) -> Any:
        """The polar capability plot (level held versus direction); returns the polar axes.

        ``ax`` is ignored (the plot needs polar axes of its own).
        """
        from marine.capability.report import polar_figure

        return polar_figure(self, title).axes[0]


def as_scenario(
    scenario: CapabilityScenario | dict[str, Any] | str | Path, source: str | None = None
) -> CapabilityScenario:
    """A validated :class:`CapabilityScenario` from a model (returned as is), a dict shaped like the
    file, a TOML file or the name of a bundled scenario (``"capability_osv"``)."""
    if isinstance(scenario, CapabilityScenario):
        return scenario
    if isinstance(scenario, dict):
        return validate(CapabilityScenario, scenario, source=source)
    if isinstance(scenario, str) or hasattr(scenario, "__fspath__"):
        data = load_toml(scenario)
        data.pop("sweep", None)
        _check_kind(data)
        return validate(CapabilityScenario, data, source=source or str(scenario))
    raise ConfigError(
        "scenario: expected a CapabilityScenario, a dict, a TOML path or a bundled scenario name, "
        f"got {type(scenario).__name__}"
    )


def run_capability(
    scenario: CapabilityScenario | dict[str, Any] | str | Path,
    failures: bool = True,
    source: str | None = None,
    threads: int = 1,
) -> CapabilityResult:
    """Compute the static capability polars of a vessel (on ``threads`` rayon threads).

    Parameters
    ----------
    scenario : CapabilityScenario, dict, str or path
        A validated model (build one with ``CapabilityScenario(vessel=..., thrusters=[...])``, no
        file needed), a dict shaped like the file, a TOML file or a bundled scenario name.
    failures : bool
        Also compute every single-thruster failure and the failure groups.
    source : str, optional
        File name used in error messages.
    threads : int
        Worker threads (1 .. 256).

    Returns
    -------
    CapabilityResult
        ``.to_pandas()``, ``.plot()``; ``intact`` and ``worst_single`` per direction.

    Examples
    --------
    >>> from marine.capability import run_capability
    >>> res = run_capability("capability_osv", failures=False)
    >>> bool(res.intact.min() > 0)
    True
    """
    sc = as_scenario(scenario, source)
    prob = build_problem(sc, source if source is not None else _file_of(scenario))
    step = sc.analysis.direction_step_deg
    dirs_deg = np.arange(0.0, 360.0 - 1e-9, step)
    dirs = np.radians(dirs_deg).tolist()
    tol = sc.analysis.tolerance
    intact = prob.polar(dirs, [], tol, threads)
    lev, util = intact.level, intact.utilisation
    res = CapabilityResult(dirs_deg, lev, utilisation=util)
    if failures:
        for i, t in enumerate(sc.thrusters):
            res.single[t.name] = prob.polar(dirs, [i], tol, threads).level
        for g in sc.analysis.failure_groups:
            res.groups["+".join(sc.thrusters[i].name for i in g)] = prob.polar(dirs, list(g), tol, threads).level
    return res


def _file_of(scenario: object) -> str | None:
    """The scenario file of a TOML path argument (a bundled name resolves to its file), else None."""
    if isinstance(scenario, str) or hasattr(scenario, "__fspath__"):
        from marine.config import resolve_scenario

        return str(resolve_scenario(str(scenario)))
    return None


def _check_kind(data: dict[str, Any]) -> None:
    if data.get("kind", "capability") != "capability":
        raise ConfigError(f"kind: expected 'capability' in a capability vessel file, got {data.get('kind')!r}")
