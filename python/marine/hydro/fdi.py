"""The fault campaign (kind ``fdi_campaign``) on an imported vessel (issue 18).

``[vessel] hydro = "file.nc"`` (or a WAMIT stem) replaces the campaign's supply vessel by the
surge/sway/yaw projection of the database (:func:`marine.hydro.vessel.horizontal_vessel`, the DP
vessel of kind ``dp``), with its own six fixed-direction thrusters ``[[vessel.thrusters]]`` in the
pairs (1, 2), (3, 4), (5, 6) of eq (4.7); its loads and EKF tuning are the campaign's ``[sea]``
and ``[ekf]`` (required with ``hydro``: their defaults are the 76.2 m supply vessel's). The DP
system (EKF -> law -> reconfiguration bank c0..c6), the FDI supervisor and the CUSUM design from
calibration runs are the campaign's (``studies::fdi_campaign::Plant``), nothing is copied. Sections::

    [vessel]            hydro, length (m), added_mass, low_frequency (rad/s), damping = [X_u, Y_v, N_r],
                        mass/cog/radii_of_gyration (when the file has none), symmetry_tol
    [[vessel.thrusters]] six: name, kind = "main" | "tunnel" | "azimuth" (fixed), x, y (m from the
                        database's reference point), alpha_deg (fixed direction), f_min, f_max (N),
                        time_constant (s)
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from marine import _core
from marine.config import (
    MAX_DIMENSION,
    MIN_DIMENSION,
    ConfigModel,
    HydroCog,
    HydroMass,
    HydroRadii,
    SymmetryTol,
    refuse_unused,
)

__all__ = ["FdiThruster", "FdiVesselSection", "fdi_plant"]


class FdiThruster(ConfigModel):
    """One ``[[vessel.thrusters]]`` entry: a fixed-direction thruster (eq 4.6 is a constant matrix)."""

    name: str = Field(min_length=1, max_length=64)
    kind: Literal["main", "tunnel", "azimuth"]
    x: float = Field(ge=-1e4, le=1e4, description="l_x from the reference point, m (forward)")
    y: float = Field(ge=-1e4, le=1e4, description="l_y from the reference point, m (starboard)")
    alpha_deg: float = Field(0.0, ge=-360, le=360, description="fixed thrust direction, deg")
    f_min: float = Field(ge=-1e9, le=1e9, description="lowest thrust, N")
    f_max: float = Field(ge=-1e9, le=1e9, description="highest thrust, N")
    time_constant: float = Field(1.0, ge=0, le=1e3, description="first-order thrust time constant, s")


class FdiVesselSection(ConfigModel):
    """``[vessel]`` of kind ``fdi_campaign``: the supply vessel, or an imported database."""

    model: Literal["supply"] = Field("supply", description="the supply vessel with the six thrusters of Table 4.1")
    hydro: str | None = Field(
        None, min_length=1, max_length=4096, description="Capytaine .nc or WAMIT stem (replaces model)"
    )
    length: float | None = Field(None, ge=MIN_DIMENSION, le=MAX_DIMENSION, description="hull length, m (with hydro)")
    added_mass: Literal["low_frequency", "infinite"] = "low_frequency"
    low_frequency: float | None = Field(None, gt=0, le=100, description="rad/s of A and B")
    damping: list[Annotated[float, Field(ge=0, le=1e12)]] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3, description="[X_u, Y_v, N_r]"
    )
    mass: HydroMass = None
    cog: HydroCog = None
    radii_of_gyration: HydroRadii = None
    symmetry_tol: SymmetryTol = 5e-2
    thrusters: list[FdiThruster] = Field(default_factory=list, max_length=6)

    @model_validator(mode="after")
    def _imported(self) -> FdiVesselSection:
        if self.hydro is None:
            given = [k for k in ("length", "mass", "cog", "radii_of_gyration") if getattr(self, k) is not None]
            if self.thrusters:
                given.append("thrusters")
            if given:
                raise ValueError(f"{', '.join(given)} only with hydro = 'file' (an imported vessel)")
            # options of an imported database, meaningless for the supply vessel: given, not ignored
            refuse_unused(
                self,
                ("added_mass", "low_frequency", "damping", "symmetry_tol"),
                "with hydro = 'file' (an imported vessel)",
            )
            return self
        if self.length is None:
            raise ValueError("length (m) of the hull with hydro = 'file'")
        if len(self.thrusters) != 6:
            raise ValueError(
                f"thrusters: expected six [[vessel.thrusters]] (the pairs of eq 4.7), got {len(self.thrusters)}"
            )
        return self


def fdi_plant(v: FdiVesselSection, source: str | Path | None) -> _core.studies.FdiPlant | None:
    """The campaign plant of ``v`` (None: the supply vessel): the database's surge/sway/yaw
    projection and the six thrusters; ``hydro`` resolved against the scenario file."""
    if v.hydro is None:
        return None
    from marine.dp_runner import custom_thrusters, imported_vessel

    vessel = imported_vessel(v, source)
    bank = custom_thrusters(v.thrusters)
    return _core.studies.FdiPlant(vessel, bank)
