"""Scenario kind ``dp``: closed-loop dynamic positioning with the Rust engine (``marine run``).

Sections (unknown keys are errors; degrees only in keys ending ``_deg``)::

    kind = "dp"
    title = "..."
    [run]            duration, dt, control_dt, seed, decimate          (marine.config.RunSection)
    [vessel]         model = "supply" | "osv" | "cybership3"; eta0 = [N, E, psi_deg];
                     surge_blend = "exp" | "tanh" (osv only)
                     or hydro = "file.nc" | "wamit_stem" (path relative to the scenario file), length (m),
                     added_mass = "low_frequency" | "infinite", low_frequency (rad/s), damping = [X_u, Y_v, N_r],
                     mass/cog/radii_of_gyration (when the file has none), symmetry_tol
                     (surge/sway/yaw projection of the imported database, marine.hydro.vessel.horizontal_vessel;
                     needs [thrusters] layout = "custom")
    [thrusters]      layout = "default" | "custom"; azimuth_angles_deg (supply); [[thrusters.custom]]
    [[faults]]       thruster (0-based), kind = "loss" | "stall" | "effectiveness", t_start, t_end, value
    [sensors.gnss]   rate_hz, noise_std (m), bias (m), random_walk (m/sqrt(s)), dropouts = [[t0, t1], ...]
    [sensors.compass] rate_hz, noise_std_deg, bias_deg, random_walk_deg, dropouts
    [controller]     type = "pid"; omega_n (rad/s, 3), zeta; or kp/ki/kd; feedback; integral_limit
    [system]         estimator = "state" | "ekf"; law = "pid" | "dtvsc"; allocation = "pinv" |
                     "fixed_qp" | "static" | "dynamic" | "qp"; qp_solver (marine.config.SystemSection,
                     the model of kind dp_study too; absent: the [controller] PID alone, see below)
    [[setpoints]]    t_start, north, east, heading_deg
    [current]        speed, direction_deg (flowing towards)               (marine.config.CurrentSection)
    [wind]           speed, direction_deg (coming from), coefficients = "blendermann", gust_spectrum = "none"
                     (marine.config.WindSection; mean wind load of eqs 2.26-2.27, model of helper "weather")
    [bias]           mean = [N, N, N m] in n; noise (per sqrt(s)); time_constant (s, 0 = Wiener)
    [wave_motion]    w0 (rad/s), damping, sigma_north (m), sigma_east (m), sigma_yaw_deg
    [output]         parquet, csv, plots (bool), csv_decimate; animation (bool, default false: trajectory.gif,
                     marine.animation.animate), animation_frames (1 .. 2000, default 200)

The built-in environment stands for wind, drift and current as eq (4.3)-(4.4) describe them
(bias + second-order wave-frequency motion superposed on the output, Fig 2.1).

``[system]`` assembles the DP system with the core's ``DpSystem::build`` (through
:class:`marine.dp.DpLoop`), sampled every ``run.control_dt`` on the set-point itself:

* ``estimator`` (default ``"state"``): the true LF state, or the 15-state wave-filtering EKF with
  the full-scale rules scaled with the vessel's inertia, its WF model the file's
  ``[wave_motion]`` (``w0``, ``damping``, stationary std ``sigma sqrt(damping w0)``) and its
  measurement variances the ``[sensors]`` noise (which must then be > 0);
* ``law`` (default ``"pid"``): the ``[controller]`` PID (its gains and integral limit), or the
  DTVSC with gains placed for ``run.control_dt`` by the vessel-hull rule of the full-scale study
  (``studies::dp_fullscale::law_spec``; ``[controller]`` keys are then errors);
* ``allocation`` (default ``"pinv"``): ``static``, ``dynamic`` and ``qp`` allocate steerable
  azimuths only, ``fixed_qp`` fixed-direction thrusters only (``DpSystemSpec::check``).

``[system]`` with ``law = "pid"``, ``estimator = "state"``, ``allocation = "pinv"`` is the
``[controller]`` run, bit for bit. ``setting``, ``control_dt`` and ``[system.dtvsc]`` belong to
kind ``dp_study`` and are errors here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from marine import _core
from marine.animation import MAX_FRAMES
from marine.config import (
    MAX_DIMENSION,
    MAX_LIST,
    MAX_OMEGA,
    MAX_POSITION,
    MAX_STEPS,
    MAX_THRUSTERS,
    MIN_DIMENSION,
    ConfigModel,
    CurrentSection,
    HydroCog,
    HydroMass,
    HydroRadii,
    RunSection,
    SymmetryTol,
    SystemSection,
    WindSection,
    check_wind_areas,
    given,
    pair,
    refuse_unused,
    validate,
)
from marine.dp import DpLoop
from marine.errors import ConfigError, NumericalError
from marine.metrics import declare, pick
from marine.results import RunOutput, RunResult, save_figure
from marine.sim import BasicEnvironment, Pid, SensorSpec, SimResult, simulate
from marine.vessels import Thrusters, Vessel3, thrusters_for

if TYPE_CHECKING:
    from marine.hydro.fdi import FdiThruster, FdiVesselSection

__all__ = [
    "METRICS",
    "SWEEP_METRICS",
    "DpScenario",
    "build",
    "check",
    "metric_window_start",
    "run",
    "run_batch",
    "validate_scenario",
]


class VesselSection(ConfigModel):
    """``[vessel]``: built-in model or imported database, and initial pose."""

    model: Literal["supply", "osv", "cybership3"] = "supply"
    surge_blend: Literal["exp", "tanh"] | None = Field(
        None, description="osv surge-damping blend: 'exp' exp(-5 u^2) (default) or 'tanh' 1 - tanh(u/2)"
    )
    hydro: str | None = Field(
        None,
        min_length=1,
        max_length=4096,
        description="Capytaine .nc file or WAMIT stem, relative to the scenario file (replaces model)",
    )
    length: float | None = Field(None, ge=MIN_DIMENSION, le=MAX_DIMENSION, description="hull length, m (with hydro)")
    added_mass: Literal["low_frequency", "infinite"] = Field(
        "low_frequency", description="A(low_frequency) or A(inf) in the 3-DOF mass matrix (with hydro)"
    )
    low_frequency: float | None = Field(
        None, gt=0, le=100, description="rad/s of A and B (default: the lowest frequency of the data)"
    )
    damping: list[Annotated[float, Field(ge=0, le=1e12)]] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        min_length=3,
        max_length=3,
        description="user linear damping added to B(low_frequency): [X_u N s/m, Y_v N s/m, N_r N m s/rad]",
    )
    mass: HydroMass = None
    cog: HydroCog = None
    radii_of_gyration: HydroRadii = None
    symmetry_tol: SymmetryTol = 5e-2
    eta0: list[Annotated[float, Field(ge=-MAX_POSITION, le=MAX_POSITION)]] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3, description="[N m, E m, psi]"
    )
    eta0_heading_deg: bool = Field(True, description="eta0[2] is in degrees")
    wind_ship_type: str = Field("offshore_supply_vessel", description="Blendermann (1994) ship type")
    wind_areas: list[float] | None = Field(
        None, min_length=5, max_length=5, description="[A_F m^2, A_L m^2, L_oa m, s_H m, s_L m]; default per model"
    )

    @model_validator(mode="after")
    def _areas(self) -> VesselSection:
        check_wind_areas(self.wind_areas)
        if self.surge_blend is not None and (self.model != "osv" or self.hydro is not None):
            raise ValueError(f"surge_blend only with model = 'osv' (got model {self.model!r}, hydro {self.hydro!r})")
        if self.hydro is None:
            extra = [k for k in ("length", "low_frequency", "mass", "cog", "radii_of_gyration") if getattr(self, k)]
            if extra:
                raise ValueError(f"{', '.join(extra)} only with hydro = 'file' (an imported vessel)")
            # options of an imported database, meaningless for a built-in model: given, not ignored
            refuse_unused(
                self,
                ("added_mass", "damping", "symmetry_tol"),
                "with hydro = 'file' (an imported vessel)",
            )
        elif self.length is None:
            raise ValueError("length (m) of the hull with hydro = 'file'")
        else:
            refuse_unused(self, ("model",), "without hydro (the imported vessel replaces the built-in)")
        return self


class ThrusterEntry(ConfigModel):
    """One ``[[thrusters.custom]]`` entry."""

    name: str
    kind: Literal["main", "tunnel", "azimuth"]
    x: float = Field(description="l_x from CO, m (forward)")
    y: float = Field(description="l_y from CO, m (starboard)")
    f_min: float = Field(description="lowest thrust, N")
    f_max: float = Field(description="highest thrust, N")
    time_constant: float = Field(1.0, ge=0, description="first-order thrust time constant, s")
    alpha_deg: float = Field(0.0, ge=-360, le=360, description="fixed or initial angle, deg")
    alpha_min_deg: float = Field(-180.0, ge=-360, le=360)
    alpha_max_deg: float = Field(180.0, ge=-360, le=360)
    rate_max_deg_s: float = Field(0.0, ge=0, description="azimuth rate limit, deg/s (0 = fixed)")

    @model_validator(mode="after")
    def _sector(self) -> ThrusterEntry:
        # checked here in the file's degrees (the core would name its radians fields)
        if self.kind != "azimuth":
            refuse_unused(
                self,
                ("alpha_min_deg", "alpha_max_deg"),
                f"for kind = 'azimuth' (a {self.kind} thruster is fixed)",
            )
            return self
        lo, hi = self.alpha_min_deg, self.alpha_max_deg
        if not lo <= hi:
            raise ValueError(f"alpha_min_deg <= alpha_max_deg (got {lo} and {hi})")
        if not lo <= self.alpha_deg <= hi:
            raise ValueError(f"alpha_deg within [alpha_min_deg, alpha_max_deg] = [{lo}, {hi}] (got {self.alpha_deg})")
        return self


class ThrustersSection(ConfigModel):
    """``[thrusters]``: the vessel's default layout or a custom list."""

    layout: Literal["default", "custom"] = "default"
    azimuth_angles_deg: list[float] = Field(default_factory=lambda: [45.0, -45.0], min_length=2, max_length=2)
    custom: list[ThrusterEntry] = Field(default_factory=list, max_length=MAX_THRUSTERS)

    @model_validator(mode="after")
    def _custom(self) -> ThrustersSection:
        if self.layout == "custom" and not self.custom:
            raise ValueError("at least one [[thrusters.custom]] entry for layout = 'custom'")
        return self


class FaultEntry(ConfigModel):
    """``[[faults]]``: additive thruster fault of eq (4.8)."""

    thruster: int = Field(ge=0, lt=MAX_THRUSTERS, description="0-based thruster index")
    kind: Literal["loss", "stall", "effectiveness"]
    t_start: float = Field(ge=0, description="onset, s")
    t_end: float | None = Field(None, gt=0, description="end, s (None = permanent)")
    value: float | None = Field(None, description="stall thrust N (None = as is) or effectiveness factor")


class GnssSection(ConfigModel):
    """``[sensors.gnss]``."""

    rate_hz: float = Field(1.0, gt=0)
    noise_std: float = Field(0.5, ge=0, description="m")
    bias: list[float] = Field(default_factory=lambda: [0.0, 0.0], min_length=2, max_length=2)
    random_walk: float = Field(0.0, ge=0, description="m/sqrt(s)")
    dropouts: list[pair] = Field(default_factory=list, max_length=MAX_LIST)


class CompassSection(ConfigModel):
    """``[sensors.compass]``."""

    rate_hz: float = Field(10.0, gt=0)
    noise_std_deg: float = Field(0.1, ge=0)
    bias_deg: float = 0.0
    random_walk_deg: float = Field(0.0, ge=0, description="deg/sqrt(s)")
    dropouts: list[pair] = Field(default_factory=list, max_length=MAX_LIST)


class SensorsSection(ConfigModel):
    """``[sensors]``."""

    gnss: GnssSection = Field(default_factory=lambda: GnssSection())
    compass: CompassSection = Field(default_factory=lambda: CompassSection())


class ControllerSection(ConfigModel):
    """``[controller]``: the built-in body-frame PID (pole placement or explicit gains)."""

    type: Literal["pid"] = "pid"
    omega_n: list[float] | None = Field(None, min_length=3, max_length=3, description="rad/s per DOF")
    zeta: float = Field(0.9, gt=0)
    kp: list[float] | None = Field(None, min_length=3, max_length=3)
    ki: list[float] | None = Field(None, min_length=3, max_length=3)
    kd: list[float] | None = Field(None, min_length=3, max_length=3)
    integral_limit: list[float] | None = Field(None, min_length=3, max_length=3)
    feedback: Literal["state", "measured"] = "state"
    filter_time_constant: float = Field(10.0, gt=0, description="s, for feedback = 'measured'")

    @model_validator(mode="after")
    def _gains(self) -> ControllerSection:
        explicit = [self.kp is not None, self.ki is not None, self.kd is not None]
        if any(explicit) and not all(explicit):
            raise ValueError("all of kp, ki, kd when one is given")
        if all(explicit) and self.omega_n is not None:
            raise ValueError("either omega_n (pole placement) or kp/ki/kd, not both")
        # options that the chosen form does not use: given, not ignored
        if all(explicit):
            refuse_unused(self, ("zeta",), "with pole placement (omega_n), not with kp/ki/kd")
        if self.feedback != "measured":
            refuse_unused(self, ("filter_time_constant",), f"with feedback = 'measured' (got {self.feedback!r})")
        return self


class SetpointEntry(ConfigModel):
    """``[[setpoints]]``."""

    t_start: float = Field(ge=0)
    north: float = Field(0.0, ge=-MAX_POSITION, le=MAX_POSITION, description="m")
    east: float = Field(0.0, ge=-MAX_POSITION, le=MAX_POSITION, description="m")
    heading_deg: float = Field(0.0, ge=-360, le=360)


class BiasSection(ConfigModel):
    """``[bias]``: slowly varying load in n (eq 4.3)."""

    mean: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3)
    noise: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3)
    time_constant: float = Field(0.0, ge=0, description="Gauss-Markov time constant, s (0 = Wiener)")

    @model_validator(mode="after")
    def _noise(self) -> BiasSection:
        if any(x < 0 for x in self.noise):
            raise ValueError(f"noise intensities >= 0 (got {self.noise})")
        return self


#: Largest relative damping of the wave-frequency motion model (eq 4.4): 0.05-0.2 in practice;
#: with ``w0 <= MAX_OMEGA`` its discretisation stays finite.
MAX_WF_DAMPING = 100.0
#: Largest wave-frequency yaw intensity, deg.
MAX_WF_SIGMA_YAW_DEG = 360.0


class WaveMotionSection(ConfigModel):
    """``[wave_motion]``: eq (4.4) per DOF; stationary std = sigma sqrt(damping w0)."""

    w0: float = Field(0.8, gt=0, le=MAX_OMEGA, description="rad/s")
    damping: float = Field(0.1, gt=0, le=MAX_WF_DAMPING)
    sigma_north: float = Field(0.0, ge=0, le=MAX_POSITION, description="m")
    sigma_east: float = Field(0.0, ge=0, le=MAX_POSITION, description="m")
    sigma_yaw_deg: float = Field(0.0, ge=0, le=MAX_WF_SIGMA_YAW_DEG)


class OutputSection(ConfigModel):
    """``[output]``."""

    parquet: bool = True
    csv: bool = True
    plots: bool = True
    csv_decimate: int = Field(10, ge=1, le=MAX_STEPS)
    animation: bool = Field(
        False, description="write trajectory.gif: hull, thrust arrows, track and set-point (marine.animation)"
    )
    animation_frames: int = Field(
        200, ge=1, le=MAX_FRAMES, description="frames of trajectory.gif, spread evenly over the recorded rows"
    )


class DpScenario(ConfigModel):
    """A whole ``kind = "dp"`` scenario file."""

    kind: Literal["dp"]
    title: str = "DP simulation"
    run: RunSection
    vessel: VesselSection = Field(default_factory=lambda: VesselSection())
    thrusters: ThrustersSection = Field(default_factory=lambda: ThrustersSection())
    faults: list[FaultEntry] = Field(default_factory=list, max_length=MAX_LIST)
    sensors: SensorsSection = Field(default_factory=lambda: SensorsSection())
    controller: ControllerSection = Field(default_factory=lambda: ControllerSection())
    system: SystemSection | None = None
    setpoints: list[SetpointEntry] = Field(default_factory=lambda: [SetpointEntry(t_start=0.0)], max_length=MAX_LIST)
    current: CurrentSection = Field(default_factory=lambda: CurrentSection())
    wind: WindSection = Field(default_factory=lambda: WindSection())
    bias: BiasSection = Field(default_factory=lambda: BiasSection())
    wave_motion: WaveMotionSection = Field(default_factory=lambda: WaveMotionSection())
    output: OutputSection = Field(default_factory=lambda: OutputSection())

    @model_validator(mode="after")
    def _imported(self) -> DpScenario:
        if self.vessel.hydro is not None:
            if self.thrusters.layout != "custom":
                raise ValueError("thrusters.layout = 'custom' (with [[thrusters.custom]]) for an imported vessel.hydro")
            if self.wind.speed > 0 and self.vessel.wind_areas is None:
                raise ValueError("vessel.wind_areas for wind.speed > 0 with an imported vessel.hydro")
        if self.system is not None:
            self._system_fits()
        return self

    def _system_fits(self) -> None:
        """What kind ``dp`` runs of the shared ``[system]`` model (module docs)."""
        sy, c = self.system, self.controller
        assert sy is not None
        for k, why in (
            ("setting", "the thesis preset is the CyberShip 3 study's (kind dp_study)"),
            ("control_dt", "kind 'dp' samples the DP system every run.control_dt"),
            ("dtvsc", "the DTVSC gains of kind 'dp' follow the vessel's hull"),
        ):
            if given(sy, k):
                raise ValueError(f"system.{k}: {why} (remove system.{k})")
        if given(c, "feedback") or given(c, "filter_time_constant"):
            raise ValueError(
                "controller.feedback: with [system] the estimator is system.estimator ('state' or 'ekf'; "
                "remove controller.feedback and controller.filter_time_constant)"
            )
        if sy.law == "dtvsc":
            gains = sorted(k for k in c.model_fields_set - {"type"} if given(c, k))
            if gains:
                raise ValueError(
                    f"controller.{gains[0]}: the [controller] PID gains apply to system.law = 'pid', got 'dtvsc'"
                )
        if sy.estimator == "ekf":
            g, cp = self.sensors.gnss, self.sensors.compass
            for name, v in (("gnss.noise_std", g.noise_std), ("compass.noise_std_deg", cp.noise_std_deg)):
                if v <= 0:
                    raise ValueError(
                        f"sensors.{name}: system.estimator = 'ekf' weighs the measurements by the sensor "
                        f"variances, expected a noise > 0, got {v}"
                    )

    @field_validator("setpoints")
    @classmethod
    def _setpoints(cls, v: list[SetpointEntry]) -> list[SetpointEntry]:
        ts = [s.t_start for s in v]
        if not ts or ts[0] != 0.0 or any(b <= a for a, b in zip(ts, ts[1:], strict=False)):
            raise ValueError(f"t_start strictly increasing from 0 (got {ts})")
        return v


def imported_vessel(v: VesselSection | FdiVesselSection, source: str | Path | None) -> Vessel3:
    """The 3-DOF projection of ``[vessel] hydro`` (marine.hydro.vessel.horizontal_vessel) of kind
    ``dp`` and of the fault campaign."""
    from marine.hydro.vessel import horizontal_vessel, hydro_path, load_hydro, mass_matrix

    assert v.hydro is not None and v.length is not None
    data = load_hydro(
        hydro_path(v.hydro, source),
        m_rb=mass_matrix(v.mass, v.cog, v.radii_of_gyration),
        symmetry_tol=v.symmetry_tol,
    )
    return horizontal_vessel(
        data,
        name=Path(v.hydro).stem,
        length=v.length,
        added_mass=v.added_mass,
        omega_low=v.low_frequency,
        d_user=np.diag(v.damping),
    )


def _thrusters(sc: DpScenario) -> Thrusters:
    th = sc.thrusters
    if th.layout == "default":
        bank = thrusters_for(sc.vessel.model, np.deg2rad(th.azimuth_angles_deg))
    else:
        bank = custom_thrusters(th.custom)
    for f in sc.faults:  # the core names the entry: faults[k].<field>
        bank.add_fault(f.thruster, f.kind, f.t_start, math.inf if f.t_end is None else f.t_end, f.value)
    return bank


def custom_thrusters(rows: Sequence[ThrusterEntry | FdiThruster]) -> Thrusters:
    """The bank of ``[[thrusters.custom]]`` (kind ``dp``) or ``[[vessel.thrusters]]`` (the fault
    campaign's, fixed-direction) rows: each at ``alpha_deg``, an azimuth row of kind ``dp`` within
    [alpha_min_deg, alpha_max_deg] at rate_max_deg_s."""

    def limits(e: ThrusterEntry | FdiThruster) -> tuple[float, float, float]:
        if not isinstance(e, ThrusterEntry):
            return e.alpha_deg, e.alpha_deg, 0.0
        if e.kind == "azimuth":
            return e.alpha_min_deg, e.alpha_max_deg, e.rate_max_deg_s
        return e.alpha_deg, e.alpha_deg, e.rate_max_deg_s

    lo, hi, rate = zip(*(limits(e) for e in rows), strict=True)
    return Thrusters.from_lists(
        [e.name for e in rows],
        [e.kind for e in rows],
        [e.x for e in rows],
        [e.y for e in rows],
        [e.f_min for e in rows],
        [e.f_max for e in rows],
        [e.time_constant for e in rows],
        [math.radians(e.alpha_deg) for e in rows],
        [math.radians(a) for a in lo],
        [math.radians(a) for a in hi],
        [math.radians(a) for a in rate],
    )


def _controller(sc: DpScenario, vessel: Vessel3) -> Pid:
    c = sc.controller
    if c.kp is not None and c.ki is not None and c.kd is not None:
        return Pid(
            c.kp,
            c.ki,
            c.kd,
            integral_limit=c.integral_limit,
            feedback=c.feedback,
            filter_time_constant=c.filter_time_constant,
        )
    omega = c.omega_n if c.omega_n is not None else [0.08, 0.08, 0.08]
    return Pid.from_bandwidth(vessel, omega, c.zeta, feedback=c.feedback, filter_time_constant=c.filter_time_constant)


def _system(sc: DpScenario, vessel: Vessel3, bank: Thrusters) -> DpLoop:
    """The ``[system]`` DP loop (module docs), built by the core's ``DpSystem::build``."""
    sy = sc.system
    assert sy is not None
    est = sy.estimator or "state"
    kw: dict[str, Any] = {}
    if est == "ekf":
        wm, g, cp = sc.wave_motion, sc.sensors.gnss, sc.sensors.compass
        k = math.sqrt(wm.damping * wm.w0)  # stationary std of eq (4.4) per unit intensity
        kw["ekf_wave"] = (
            wm.w0,
            wm.damping,
            [k * wm.sigma_north, k * wm.sigma_east, k * math.radians(wm.sigma_yaw_deg)],
        )
        kw["ekf_r"] = [g.noise_std**2, g.noise_std**2, math.radians(cp.noise_std_deg) ** 2]
    allocation = sy.allocation or "pinv"
    law: Pid | str = _controller(sc, vessel) if (sy.law or "pid") == "pid" else "dtvsc"
    try:
        return DpLoop(
            vessel,
            bank,
            control_dt=sc.run.control_dt,
            law=law,
            estimator=est,
            allocation=allocation,
            qp_solver=sy.qp_solver,
            **kw,
        )
    except ConfigError as e:  # the core's DpSystemSpec::check names dp.allocation
        field = "system.allocation" if str(e).startswith("dp.allocation") else "system"
        raise ConfigError(f"{field}: {e}") from None


def _parts(sc: DpScenario, seed: int, source: str | None = None) -> tuple[tuple[Any, ...], dict[str, Any]]:
    """Positional and keyword arguments of :func:`marine.sim.simulate` for ``sc`` and ``seed``
    (``source``: the scenario file, against which ``[vessel] hydro`` is resolved)."""
    vessel = (
        Vessel3.builtin(sc.vessel.model, sc.vessel.surge_blend)
        if sc.vessel.hydro is None
        else imported_vessel(sc.vessel, source)
    )
    bank = _thrusters(sc)
    ctrl: Pid | DpLoop = _controller(sc, vessel) if sc.system is None else _system(sc, vessel, bank)
    wm = sc.wave_motion
    b = sc.bias
    w = sc.wind
    if w.speed > 0 and w.coefficients != "blendermann":
        raise ConfigError(
            f"wind.coefficients: expected 'blendermann' (the only model wired into kind 'dp'), got {w.coefficients!r}"
        )
    if w.speed > 0 and w.gust_spectrum != "none":
        raise ConfigError(
            f"wind.gust_spectrum: expected 'none' (gusts not wired into kind 'dp'), got {w.gust_spectrum!r}"
        )
    env = BasicEnvironment(
        current_speed=sc.current.speed,
        current_direction=math.radians(sc.current.direction_deg),
        bias_mean=b.mean,
        bias_noise=b.noise,
        bias_time_constant=[b.time_constant if b.time_constant > 0 else math.inf] * 3,
        wf_w0=[wm.w0] * 3,
        wf_lambda=[wm.damping] * 3,
        wf_sigma=[wm.sigma_north, wm.sigma_east, math.radians(wm.sigma_yaw_deg)],
        wind_speed=w.speed,
        wind_direction_from=math.radians(w.direction_deg),
        wind_ship_type=sc.vessel.wind_ship_type,
        wind_areas=sc.vessel.wind_areas,
    )
    g, cp = sc.sensors.gnss, sc.sensors.compass
    gnss = SensorSpec("gnss", g.rate_hz, [g.noise_std] * 2, g.bias, [g.random_walk] * 2, g.dropouts)
    compass = SensorSpec(
        "compass",
        cp.rate_hz,
        [math.radians(cp.noise_std_deg)],
        [math.radians(cp.bias_deg)],
        [math.radians(cp.random_walk_deg)],
        cp.dropouts,
    )
    sp = np.array([[s.t_start, s.north, s.east, math.radians(s.heading_deg)] for s in sc.setpoints])
    eta0 = np.array(sc.vessel.eta0, dtype=np.float64)
    if sc.vessel.eta0_heading_deg:
        eta0[2] = math.radians(eta0[2])
    r = sc.run
    kwargs: dict[str, Any] = {
        "dt": r.dt,
        "control_dt": r.control_dt,
        "duration": r.duration,
        "decimate": r.decimate,
        "seed": seed,
        "eta0": eta0,
        "gnss": gnss,
        "compass": compass,
    }
    return (vessel, bank, ctrl, env, sp), kwargs


def build(sc: DpScenario, seed: int, source: str | None = None) -> SimResult:
    """Runs a validated scenario with ``seed``; returns the channels."""
    args, kwargs = _parts(sc, seed, source)
    return simulate(*args, **kwargs)


def metric_window_start(sc: DpScenario) -> float:
    """Start of the metric window, s: ``min(duration / 2, 200 s)`` (the initial transient is ignored)."""
    return min(sc.run.duration / 2.0, 200.0)


def validate_scenario(data: dict[str, Any]) -> DpScenario:
    """Validates a ``dp`` scenario dict (without ``[sweep]``); errors name the key path."""
    return validate(DpScenario, data)


#: Metrics of one run over ``[min(duration / 2, 200 s), duration]``, for ``marine run`` and
#: ``marine sweep`` alike: ``marine_core::batch::DpRunMetrics`` (order of ``_core.sim.DP_METRIC_NAMES``).
METRICS = declare(
    ("ise_north", "m^2", "ISE of the north error, 1/(tf - t0) int e^2 dt (thesis Ch. 5)"),
    ("ise_east", "m^2", "ISE of the east error"),
    ("ise_psi", "rad^2", "ISE of the heading error (wrapped to (-pi, pi])"),
    ("rms_north", "m", "RMS north error"),
    ("rms_east", "m", "RMS east error"),
    ("rms_psi", "rad", "RMS heading error"),
    ("max_excursion", "m", "largest horizontal distance to the set-point"),
    ("max_heading_error", "rad", "largest |heading error|"),
    ("rms_thrust", "N", "RMS delivered thrust over thrusters and rows"),
    ("max_thrust_ratio", "1", "largest |delivered thrust| / rating (1 = at a limit)"),
)

#: Names of :data:`METRICS` (``marine_core::batch::DP_METRIC_NAMES``).
SWEEP_METRICS: tuple[str, ...] = tuple(_core.sim.DP_METRIC_NAMES)


def _simulate_jobs(
    scenarios: Sequence[DpScenario],
    seeds: Sequence[int],
    record: Sequence[bool],
    threads: int,
    source: str | None = None,
) -> list[tuple[dict[str, float], SimResult | None]]:
    """One core DP job per scenario, simulated and reduced to :data:`METRICS` in Rust (GIL
    released); per job its metrics and, if ``record``, its trajectory.

    The core answers one frozen ``DpJobRun`` per job (``metrics`` with one attribute per metric,
    ``names`` and ``data`` of a recorded trajectory or None).
    """
    parts = [_parts(sc, seed, source) for sc, seed in zip(scenarios, seeds, strict=True)]
    return _run_jobs(scenarios, parts, record, threads)


def _run_jobs(
    scenarios: Sequence[DpScenario],
    parts: Sequence[tuple[tuple[Any, ...], dict[str, Any]]],
    record: Sequence[bool],
    threads: int,
) -> list[tuple[dict[str, float], SimResult | None]]:
    """:func:`_simulate_jobs` of the :func:`_parts` already built."""
    jobs = [
        _core.sim.DpJob(*args, **kwargs, t0=metric_window_start(sc), record=rec)
        for sc, (args, kwargs), rec in zip(scenarios, parts, record, strict=True)
    ]
    return [
        (pick(o.metrics, METRICS), None if o.names is None else SimResult(tuple(o.names), np.asarray(o.data)))
        for o in _core.sim.simulate_dp_batch(jobs, threads)
    ]


def run_batch(
    scenarios: Sequence[DpScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """Metrics of every run of a ``dp`` sweep batch, simulated in one Rust call on ``threads`` threads.

    Parameters
    ----------
    scenarios : one validated scenario per run (the sweep's values applied)
    seeds : root seed of each run (the scenario's ``run.seed`` is ignored in a sweep)
    record : per run, whether its trajectory is returned (every ``decimate``-th recorded row)
    threads : rayon threads (the GIL is released)
    decimate : decimation of the returned time series (on top of ``run.decimate``)

    Returns
    -------
    list of RunOutput
        :data:`METRICS` over ``[min(duration/2, 200 s), duration]``.
    """
    res = []
    for m, traj in _simulate_jobs(scenarios, seeds, record, threads):
        ts = None
        if traj is not None:
            data = traj.data[::decimate]
            ts = {n: data[:, j] for j, n in enumerate(traj.names)}
        res.append(RunOutput(m, ts))
    return res


def _plots(res: SimResult, out: Path, title: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(res["east_m"], res["north_m"], ".", ms=1.5, color="0.7", label="measured (GNSS, incl. WF)")
    ax.plot(res["east"], res["north"], lw=1.2, label="low-frequency position")
    ax.plot(res["east_ref"], res["north_ref"], "k+", ms=12, mew=2, label="set-point")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{title}: trajectory (n-e)")
    files.append(save_figure(fig, out / "trajectory.png", 120))

    t = res.t
    fig, axs = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, key, unit, scale in zip(
        axs, ("north", "east", "psi"), ("m", "m", "deg"), (1.0, 1.0, 180.0 / math.pi), strict=True
    ):
        ax.plot(t, res[f"{key}_m"] * scale, color="0.75", lw=0.6, label="measured")
        ax.plot(t, res[key] * scale, lw=1.2, label="low-frequency")
        ax.plot(t, res[f"{key}_ref"] * scale, "k--", lw=1, label="set-point")
        ax.set_ylabel(f"{'heading' if key == 'psi' else key} [{unit}]")
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="best", fontsize=8)
    axs[-1].set_xlabel("t [s]")
    axs[0].set_title(f"{title}: position and heading")
    files.append(save_figure(fig, out / "heading.png", 120))

    fig, ax = plt.subplots(figsize=(9, 4))
    for n in res.names:
        if n.startswith("f_") and not n.startswith("f_cmd_"):
            ax.plot(t, res[n] / 1e3, lw=1, label=n[2:])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("delivered thrust [kN]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8, ncol=2)
    ax.set_title(f"{title}: thrusts")
    files.append(save_figure(fig, out / "thrusts.png", 120))
    return files


def check(sc: DpScenario, seed: int | None, source: str) -> None:
    """``marine validate``: build every model object (vessel, thrusters, controller, environment,
    sensors) of a validated scenario without simulating."""
    _parts(sc, sc.run.seed if seed is None else seed, source)


def run(sc: DpScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """Simulate a validated ``dp`` scenario, write tables, plots (``trajectory.gif`` with
    ``[output] animation = true``) and ``summary.md`` into ``out``.

    The run is the sweep's job (one core call: trajectory and :data:`METRICS`), so a sweep run
    with the same values and seed reports the same numbers.
    """
    s = sc.run.seed if seed is None else seed
    parts = _parts(sc, s, source)
    m, res = _run_jobs([sc], [parts], [True], 1)[0]
    assert res is not None  # recorded
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    if sc.output.parquet:
        files.append(res.to_parquet(out / "timeseries.parquet"))
    if sc.output.csv:
        files.append(res.to_csv(out / "timeseries.csv", decimate=sc.output.csv_decimate))
    if sc.output.plots:
        files.extend(_plots(res, out, sc.title))
    if sc.output.animation:
        from marine.animation import animate

        vessel, bank = parts[0][0], parts[0][1]
        p = out / "trajectory.gif"
        animate(res, bank, length=vessel.length, frames=sc.output.animation_frames, path=p, title=sc.title)
        files.append(p)
    t_settle = metric_window_start(sc)
    bad = [k for k, v in m.items() if not math.isfinite(v)]
    if bad:
        raise NumericalError(
            f"dp: non-finite metrics {', '.join(f'{k} = {m[k]}' for k in bad)} (the run left the float64 range)"
        )
    lines = [
        f"# {sc.title}",
        "",
        f"Scenario `{source}`, seed {s}, vessel `{sc.vessel.hydro or sc.vessel.model}`, "
        f"{sc.run.duration:g} s at dt = {sc.run.dt:g} s, "
        f"controller every {sc.run.control_dt:g} s.",
        "",
        f"Metrics from t = {t_settle:g} s (ISE = 1/(tf - t0) int e^2 dt, thesis Ch. 5):",
        "",
        "| metric | value | unit |",
        "|---|---|---|",
    ]
    lines += [f"| {d.name} | {m[d.name]:.6g} | {d.unit} |" for d in METRICS]
    lines += ["", "Files: " + ", ".join(f"`{f.name}`" for f in files), ""]
    p = out / "summary.md"
    p.write_text("\n".join(lines), encoding="utf-8")
    files.append(p)
    return RunResult(out=out, files=files, summary=m)
