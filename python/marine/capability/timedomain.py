"""Time-domain (DNV-ST-0111 Level-3 style) DP capability.

For each environment direction (every ``[time_domain] direction_step_deg``, the direction the
wind, waves and current come from relative to the bow) a binary search on the level of the
environment relation finds the largest level at which closed-loop simulations keep the
low-frequency position within ``radius_limit`` and the heading within ``heading_limit_deg``
over ``t >= transient`` (statistic over ``seeds``: the worst run, or a quantile). Everything per
time step runs in Rust (``marine_core::capability::timedomain``, one ``sim`` engine run per
seed and level; seeds run in parallel, bit-identical for any thread count); this module builds
the problem from the vessel file and orchestrates the directions (for a progress bar).

Models (see the Rust module documentation for the equations): the vessel's own hull model
(``[vessel] name`` must be a built-in hull: supply, osv, cybership3; current enters through the
relative velocity) or the surge/sway/yaw projection of ``[vessel] hydro`` (whose current load is the
static analysis's quadratic cross flow on the relative velocity, :func:`_cross_flow`), thrusters
with ``time_constant`` and ``rate_deg_s`` (first-order thrust, saturation, slew limits), the
built-in PID DP controller with pseudo-inverse allocation (which does not know the attainable sets
exactly, so it can only do as well as the static optimum or worse), the same wind model as the
static analysis plus Harris/NORSOK gusts, a JONSWAP sea with the Newman slowly-varying drift of the
same drift coefficients as the static analysis, and the eq (4.4) wave-frequency motion in the
measurements.

Choices: the vessel holds heading 0 at the origin; loads and current ramp in over ``ramp``
seconds; every seed is used at every level (common random numbers) so the bisection sees a
criterion that is smooth in the level; forbidden and reduced-thrust sectors are not modelled by
the pseudo-inverse allocation, so a vessel file with any is rejected for the time domain.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from marine import _core
from marine.capability.model import (
    BUILTIN_VESSELS,
    RHO_AIR,
    RHO_WATER,
    CapabilityScenario,
    G,
    _file_of,
    as_scenario,
    build_problem,
    drift_coefficients,
    imported_data,
    relation_of,
    wind_model,
)
from marine.errors import ConfigError
from marine.results import Result

if TYPE_CHECKING:
    from pathlib import Path

    import pandas as pd

__all__ = ["TimeDomainResult", "build_time_domain", "footprint_positions", "run_time_domain"]

F64 = npt.NDArray[np.float64]


def _check(sc: CapabilityScenario) -> None:
    # an imported vessel (hydro) is its projection, its current load the static cross flow (_cross_flow)
    if sc.vessel.hydro is None and sc.vessel.name not in BUILTIN_VESSELS:
        raise ConfigError(
            f"vessel.name: expected one of {list(BUILTIN_VESSELS)} for the time-domain analysis (the hull "
            f"model is simulated), got {sc.vessel.name!r}"
        )
    for i, t in enumerate(sc.thrusters):
        if t.forbidden_deg or t.reduced:
            raise ConfigError(
                f"thrusters[{i}].forbidden_deg: the time-domain analysis (pseudo-inverse allocation) does not "
                f"model forbidden or reduced sectors (thruster {t.name!r} has some)"
            )
    ld = sc.loads
    for name in ("wind", "current", "drift"):
        if getattr(ld, name) is not None:
            raise ConfigError(
                f"loads.{name}: a table of mean loads cannot drive the time-domain runs; remove it "
                f"(the time domain uses the wind model, the hull model and the drift coefficients)"
            )
    if sc.environment.include_wind and ld.wind_model == "fossen_simplified":
        raise ConfigError(
            "loads.wind_model: expected 'blendermann' or 'isherwood' for the time-domain analysis "
            "(got 'fossen_simplified')"
        )
    if sc.environment.include_current and ld.current_model == "cross_flow" and sc.vessel.hydro is None:
        raise ConfigError(
            "loads.current_model: expected 'vessel' or 'auto' for the time-domain analysis (the current acts "
            "through the hull model), got 'cross_flow'"
        )
    td = sc.time_domain
    if td.transient >= td.duration:
        raise ConfigError(f"time_domain.transient: expected a time < duration = {td.duration} s, got {td.transient}")


def _thrusters(sc: CapabilityScenario) -> list[tuple[str, str, float, float, float, float, float, float, float]]:
    out: list[tuple[str, str, float, float, float, float, float, float, float]] = []
    for t in sc.thrusters:
        _, f_min, f_max, alpha = t.resolved()
        out.append((t.name, str(t.kind), t.x, t.y, alpha, f_min, f_max, t.time_constant, math.radians(t.rate_deg_s)))
    return out


def _drift_table(sc: CapabilityScenario) -> tuple[list[float], list[float], list[float]]:
    """Frequency-independent drift coefficients on an encounter-angle grid (chi = from + pi)."""
    chi = np.radians(np.arange(0.0, 360.0, 5.0))
    d = drift_coefficients(sc, chi - np.pi)  # (n_heading, 3)
    omega = [0.05, 5.0]
    coeff = np.stack([d, d])  # [omega][heading][dof]
    return omega, chi.tolist(), coeff.ravel().tolist()


def _imported(
    sc: CapabilityScenario, source: str | None
) -> tuple[_core.vessel.Vessel3, tuple[list[float], list[float], list[float]] | None]:
    """The surge/sway/yaw projection of ``[vessel] hydro`` (:func:`marine.hydro.vessel.horizontal_vessel`,
    ``A(w_low)``, ``B(w_low)``) and its drift table: the database's ``D(w, theta)`` (surge, sway, yaw,
    dimensional per m^2, so ``drift_scale = 1``) on the encounter angle ``chi = theta + pi``."""
    from marine.hydro.vessel import HORIZONTAL, horizontal_vessel

    data = imported_data(sc, source)
    vessel = horizontal_vessel(data, name=sc.vessel.name, length=sc.vessel.length)
    if data.drift is None or not sc.environment.include_drift:
        return vessel, None
    d = np.asarray(data.drift)[:, :, list(HORIZONTAL)]  # (n_omega, n_heading, 3)
    chi = np.mod(np.asarray(data.heading) + np.pi, 2.0 * np.pi)
    order = np.argsort(chi, kind="stable")
    return vessel, (np.asarray(data.omega).tolist(), chi[order].tolist(), d[:, order, :].ravel().tolist())


def _cross_flow(sc: CapabilityScenario) -> tuple[float, float, float] | None:
    """``(k_x, k_y, k_n)`` of the static analysis's quadratic cross flow for an imported vessel
    (``X = -k_x u_r |u_r|``, ``Y = -k_y v_r |v_r|``, ``N = -k_n u_r v_r`` on the relative velocity,
    ``k_x = rho B T c_xc / 2``, ``k_y = rho L T c_yc / 2``, ``k_n = rho L^2 T c_nc``: at rest in a
    current from ``b`` exactly ``marine.capability.model.load_tables``' ``-q_c B T c_xc cos b |cos b|``,
    ``-q_c L T c_yc sin b |sin b|``, ``-q_c L^2 T c_nc sin 2b``); None for a built-in hull (its
    own model) or without current."""
    if sc.vessel.hydro is None or not sc.environment.include_current:
        return None
    v, ld = sc.vessel, sc.loads
    return (
        0.5 * RHO_WATER * v.beam * v.draft * ld.current_cx,
        0.5 * RHO_WATER * v.length * v.draft * ld.current_cy,
        RHO_WATER * v.length**2 * v.draft * ld.current_cn,
    )


def build_time_domain(
    sc: CapabilityScenario, seeds: list[int] | None = None, source: str | None = None
) -> _core.capability.TimeDomainProblem:
    """The Rust time-domain problem of a validated scenario (``seeds`` overrides the file's;
    ``source``: the scenario file, against whose folder a relative ``[vessel] hydro`` is resolved).
    An imported vessel is simulated as its surge/sway/yaw projection (docs/decisions/hydro.md,
    "Time-domain capability of an imported vessel")."""
    _check(sc)
    vessel: str | _core.vessel.Vessel3 = sc.vessel.name
    drift = _drift_table(sc) if sc.environment.include_drift else None
    drift_scale = RHO_WATER * G
    if sc.vessel.hydro is not None:
        vessel, drift = _imported(sc, source)
        drift_scale = 1.0
    td, env = sc.time_domain, sc.environment
    level, vw, hs, vc, tp = relation_of(sc)
    wm = wind_model(sc) if env.include_wind else None
    gust: tuple[str, float, float] = (
        ("harris", 0.0026, 1800.0)
        if td.gust == "harris"
        else ("norsok", 10.0, 0.0)
        if td.gust == "norsok"
        else ("none", 0.0, 0.0)
    )
    return _core.capability.TimeDomainProblem(
        vessel,
        _thrusters(sc),
        (level, vw, hs, vc),
        tp,
        wind=wm,
        rho_a=RHO_AIR,
        gust=gust,
        gust_components=td.gust_components,
        gust_band=td.gust_band,
        drift=drift,
        drift_scale=drift_scale,
        wave_components=td.wave_components,
        wave_band=td.wave_band,
        jonswap_gamma=td.jonswap_gamma,
        wf_std_per_hs=td.wf_std_per_hs,
        wf_lambda=td.wf_lambda,
        current=env.include_current,
        current_offset=math.radians(env.current_offset_deg),
        cross_flow=_cross_flow(sc),
        ramp=td.ramp,
        dt=td.dt,
        control_dt=td.control_dt,
        duration=td.duration,
        transient=td.transient,
        decimate=td.decimate,
        radius_limit=td.radius_limit,
        heading_limit=math.radians(td.heading_limit_deg),
        seeds=list(seeds if seeds is not None else td.seeds),
        quantile=td.quantile if td.statistic == "quantile" else None,
        omega_n=td.omega_n,
        zeta=td.zeta,
        feedback=td.feedback,
        filter_time_constant=td.filter_time_constant,
    )


@dataclass(repr=False)
class TimeDomainResult(Result):
    """Time-domain limits per direction, with the static (Level-1 style) limits for comparison.

    Attributes
    ----------
    directions_deg : directions the environment comes from, deg (0 = ahead, 90 = starboard)
    level : largest level held in the time domain
    limited : False where the top of the relation is held
    radius : seed statistic of the maximum excursion radius at ``level``, m
    heading_deg : seed statistic of the maximum heading deviation at ``level``, deg
    evaluations : number of levels simulated per direction (each with every seed)
    static : static intact limit at the same directions (same loads, same relation)
    seeds : the seeds used
    footprints : direction (deg) -> per-seed (north, east) positions at the limiting level

    ``to_pandas()`` gives one row per direction, ``plot()`` both polars.

    Examples
    --------
    >>> from marine.capability import run_time_domain
    >>> res = run_time_domain("capability_supply", direction_step_deg=180.0, seeds=[1])  # doctest: +SKIP
    >>> res.to_pandas()[["direction_deg", "time_domain", "static"]]  # doctest: +SKIP
    """

    directions_deg: F64
    level: F64
    limited: list[bool]
    radius: F64
    heading_deg: F64
    evaluations: list[int]
    static: F64
    seeds: list[int]
    footprints: dict[float, list[tuple[F64, F64]]] = field(default_factory=dict)

    @property
    def ratio(self) -> F64:
        """Time-domain over static limit per direction (nan where the static limit is 0)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            out: F64 = np.where(self.static > 0, self.level / self.static, np.nan)
        return out

    def to_pandas(self) -> pd.DataFrame:
        """One row per direction: time-domain and static limits, ratio, footprint statistics."""
        from marine.capability.report import time_domain_table

        return time_domain_table(self)

    def summary(self) -> dict[str, Any]:
        """Directions, seeds, lowest time-domain and static limits."""
        return {
            "directions": len(self.directions_deg),
            "seeds": len(self.seeds),
            "level_min": float(np.min(self.level)),
            "static_min": float(np.min(self.static)),
        }

    def plot(self, ax: Any = None, title: str = "DP capability, time domain", **kwargs: Any) -> Any:
        """Static and time-domain polars on one polar plot; returns the polar axes (``ax`` ignored)."""
        from marine.capability.report import time_domain_polar_figure

        return time_domain_polar_figure(self, title).axes[0]


def footprint_positions(
    prob: _core.capability.TimeDomainProblem, beta: float, level: float, threads: int = 1
) -> list[tuple[F64, F64]]:
    """Per-seed (north, east) low-frequency positions (m) over the footprint window."""
    return [(f.north, f.east) for f in prob.footprints(beta, level, keep=True, threads=threads)]


def run_time_domain(
    data: CapabilityScenario | dict[str, Any] | str | Path,
    source: str | None = None,
    threads: int = 2,
    direction_step_deg: float | None = None,
    seeds: list[int] | None = None,
    progress: Callable[[int, int], None] | None = None,
    footprint_directions_deg: list[float] | None = None,
) -> TimeDomainResult:
    """Validate a capability file and compute the time-domain limits (one direction at a time,
    ``progress(done, total)`` after each); footprints kept for ``footprint_directions_deg``
    (default: the direction with the lowest time-domain limit).

    ``data`` is a validated :class:`CapabilityScenario`, a dict shaped like the file, a TOML file
    or a bundled scenario name (as for :func:`marine.capability.run_capability`).
    """
    sc = as_scenario(data, source)
    td = sc.time_domain
    step = direction_step_deg if direction_step_deg is not None else td.direction_step_deg
    if not 0.0 < step <= 180.0:
        raise ConfigError(f"time_domain.direction_step_deg: expected a step in (0, 180] deg, got {step}")
    src = source if source is not None else _file_of(data)
    prob = build_time_domain(sc, seeds, src)
    dirs_deg = np.arange(0.0, 360.0 - 1e-9, step)
    rows = []
    for k, d in enumerate(dirs_deg):
        rows.append(prob.limit(math.radians(float(d)), td.tolerance, threads))
        if progress is not None:
            progress(k + 1, len(dirs_deg))
    static = build_problem(sc, src).polar(np.radians(dirs_deg).tolist(), [], sc.analysis.tolerance, threads).level
    res = TimeDomainResult(
        directions_deg=dirs_deg,
        level=np.array([r.level for r in rows]),
        limited=[r.limited for r in rows],
        radius=np.array([r.radius for r in rows]),
        heading_deg=np.degrees([r.heading for r in rows]),
        evaluations=[r.evaluations for r in rows],
        static=np.asarray(static, dtype=np.float64),
        seeds=list(seeds if seeds is not None else td.seeds),
    )
    keep = footprint_directions_deg
    if keep is None:
        keep = [float(dirs_deg[int(np.argmin(res.level))])]
    for d in keep:
        k = int(np.argmin(np.abs(dirs_deg - d)))
        res.footprints[float(dirs_deg[k])] = footprint_positions(
            prob, math.radians(float(dirs_deg[k])), float(res.level[k]), threads
        )
    return res
