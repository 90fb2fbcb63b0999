"""Scenario kind ``fin_rudder``: one fin/rudder roll-damping run (``marine run``) and sweep batches.

Sections (unknown keys are errors; degrees only in keys ending ``_deg``)::

    kind = "fin_rudder"
    title = "..."
    [run]         duration (s), dt (s), t_on (controller start, s), seed, decimate (recorded samples)
    [vessel]      speed (U, m/s; the MSS naval vessel's reduced model, thesis Sec 3.2)
    [sea]         hs (m), t1 (mean period, s), encounter_deg (0 = following seas, 180 head seas)
    [controller]  type = "mimo_smc" | "rudder_pid" | "fin_pd" | "open"
    [heading]     step_time (s), step_deg (heading reference step)
    [actuators]   fin_limits = "force" (default: the printed 1e7 N, 1.5e5 N/s) | "angle"
                  (stall angle and rate through the lift curve; specification section 8 item 10)

Everything else takes the thesis set-up of :class:`marine.rolldamp.StudyConfig`. A run is the
controlled simulation plus an uncontrolled one with the same disturbance seed; the metrics are
the RSR of roll and roll rate (eq 3.86) over ``[t_on, duration]``, the RMS values and the actuator
peaks. A sweep batch executes all its runs in Rust (rayon, GIL released): results are
bit-identical for any thread count, and run ``i`` depends only on its parameters and seed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import pyarrow as pa
import pyarrow.parquet as pq
from pydantic import Field, ValidationInfo, field_validator, model_validator

from marine import _core
from marine.config import MAX_STEPS, SEED_MAX, ConfigModel, check_steps, validate
from marine.metrics import declare, pick
from marine.results import RunOutput, RunResult
from marine.rolldamp import LAWS, THESIS_HEADING_REFERENCE, StudyConfig

__all__ = ["METRICS", "FinRudderScenario", "check", "run", "run_batch", "validate_scenario"]


class RunTimes(ConfigModel):
    """``[run]``: time line and seed."""

    duration: float = Field(1000.0, gt=0, description="simulated time, s")
    dt: float = Field(0.01, gt=0, le=0.1, description="RK4 step, s")
    t_on: float = Field(300.0, ge=0, description="controller start, s")
    seed: int = Field(0, ge=0, le=SEED_MAX, description="disturbance seed")
    decimate: int = Field(10, ge=1, le=MAX_STEPS, description="record every n-th step (marine run)")

    @model_validator(mode="after")
    def _window(self) -> RunTimes:
        if not self.t_on < self.duration:
            raise ValueError(f"t_on < duration (t_on = {self.t_on}, duration = {self.duration})")
        check_steps(self.duration, self.dt, self.decimate, "")
        return self


class VesselSection(ConfigModel):
    """``[vessel]``: cruise speed of the naval vessel.

    The reduced model is the MSS naval vessel linearised at cruise speed; its rudder and fin lift
    grow with U^2, so below 1 m/s the surfaces keep under 2 % of their 7 m/s authority and the
    controller designs (which divide by that authority) stop meaning anything. Hence 1-15 m/s.
    """

    speed: float = Field(7.0, ge=1.0, le=15.0, description="U, m/s (1 to 15)")


class SeaSection(ConfigModel):
    """``[sea]``: sea state and encounter angle."""

    hs: float = Field(2.5, gt=0, le=15.0, description="significant wave height, m")
    t1: float = Field(7.5, gt=0, le=30.0, description="mean wave period T1, s")
    encounter_deg: float = Field(45.0, ge=0, le=180.0, description="0 following, 90 beam, 180 head seas")


class ControllerSection(ConfigModel):
    """``[controller]``: which law acts."""

    type: Literal["mimo_smc", "rudder_pid", "fin_pd", "open"] = "mimo_smc"


class HeadingSection(ConfigModel):
    """``[heading]``: heading reference step."""

    step_time: float = Field(600.0, ge=0, description="s")
    step_deg: float = Field(10.0, ge=-90.0, le=90.0, description="deg")
    reference_model: bool = Field(
        True,
        description="smooth the step through the course autopilot's third-order reference model "
        "(marine.rolldamp.THESIS_HEADING_REFERENCE); false: the bare step",
    )


class ActuatorSection(ConfigModel):
    """``[actuators]``: fin limit model."""

    fin_limits: Literal["angle", "force"] = "force"


class FinRudderScenario(ConfigModel):
    """A ``fin_rudder`` scenario file."""

    kind: Literal["fin_rudder"]
    title: str = ""
    run: RunTimes = Field(default_factory=RunTimes)
    vessel: VesselSection = Field(default_factory=VesselSection)
    sea: SeaSection = Field(default_factory=SeaSection)
    controller: ControllerSection = Field(default_factory=ControllerSection)
    heading: HeadingSection = Field(default_factory=HeadingSection)
    actuators: ActuatorSection = Field(default_factory=ActuatorSection)

    @field_validator("sea")
    @classmethod
    def _roll_excited(cls, sea: SeaSection, info: ValidationInfo) -> SeaSection:
        # the roll RAO is proportional to sin(chi): in following seas (and, its square
        # underflowing, beside them) there is no roll disturbance to tune the wave filter to
        # and no roll reduction to measure (the core refuses such a case too, naming chis[i])
        vessel = info.data.get("vessel")
        chi = math.radians(sea.encounter_deg)
        if vessel is None or sea.hs * abs(math.sin(chi)) > 1e-100:  # the RMS roll is ~ hs |sin chi|
            return sea  # (an invalid [vessel] is reported on its own)
        cfg = StudyConfig()
        zeta = _core.seakeeping.roll_zeta_from_speed(vessel.speed)
        rms = _core.rolldamp.roll_spectral_rms(
            sea.hs, sea.t1, chi, vessel.speed, cfg.rao_w0, zeta, cfg.roll_w_max, 20001
        )
        if not rms.roll * rms.roll > 0.0:
            raise ValueError(
                f"hs and encounter_deg at which the sea excites roll (hs = {sea.hs:g} m at encounter_deg = "
                f"{sea.encounter_deg:g} give an RMS roll target of {rms.roll:.3g} rad: the roll RAO is proportional "
                "to sin(chi), zero in following seas)"
            )
        return sea


def validate_scenario(data: dict[str, Any]) -> FinRudderScenario:
    """Validate a ``fin_rudder`` scenario dict (raises :class:`marine.ConfigError` naming the key)."""
    return validate(FinRudderScenario, data)


def study_config(sc: FinRudderScenario, record_every: int) -> _core.studies.FinRudderSpec:
    """The core's spec of one run (one sea state, one angle): the scenario's values over the
    thesis set-up of :class:`~marine.rolldamp.StudyConfig`."""
    cfg = StudyConfig(
        speed=sc.vessel.speed,
        seas=((sc.sea.hs, sc.sea.t1),),
        chis=(math.radians(sc.sea.encounter_deg),),
        h=sc.run.dt,
        duration=sc.run.duration,
        t_on=sc.run.t_on,
        t_step=sc.heading.step_time,
        psi_ref=math.radians(sc.heading.step_deg),
        record_every=record_every,
        fin_limits=sc.actuators.fin_limits,
        heading_reference=THESIS_HEADING_REFERENCE if sc.heading.reference_model else None,
    )
    return cfg.spec()


#: Metrics of one run over ``[t_on, duration]`` (``marine_core::studies::fin_rudder_batch::BatchMetrics``),
#: for ``marine run`` and ``marine sweep`` alike.
METRICS = declare(
    ("rsr_phi", "%", "roll reduction RSR of roll (eq 3.86)"),
    ("rsr_p", "%", "RSR of roll rate"),
    ("rms_phi", "rad", "controlled roll RMS"),
    ("rms_phi_open", "rad", "uncontrolled roll RMS (same seed)"),
    ("rms_p", "rad/s", "controlled roll-rate RMS"),
    ("rms_p_open", "rad/s", "uncontrolled roll-rate RMS"),
    ("max_rudder_angle", "rad", "peak |rudder angle|"),
    ("max_rudder_rate", "rad/s", "peak |rudder rate|"),
    ("max_fin_force", "N", "peak |fin force| N_fins"),
    ("max_fin_force_rate", "N/s", "peak |fin force rate|"),
    ("target_rms_phi", "rad", "RAO-model roll RMS the disturbance is tuned to"),
    ("omega_e", "rad/s", "encounter frequency of the spectral peak"),
)


def _series(s: _core.studies.FinRudderSeries) -> dict[str, Any]:
    x, u, uc, w = s.x, s.u, s.u_cmd, s.w
    return {
        "t": s.t,
        "v": x[:, 0],
        "p": x[:, 1],
        "r": x[:, 2],
        "phi": x[:, 3],
        "psi": x[:, 4],
        "psi_d": s.psi_d,
        "delta_rud": u[:, 0],
        "n_fins": u[:, 1],
        "delta_rud_cmd": uc[:, 0],
        "n_fins_cmd": uc[:, 1],
        "w_rud": w[:, 0],
        "w_fins": w[:, 1],
    }


def run_batch(
    scenarios: Sequence[FinRudderScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """Metrics of every run of a batch, computed in one Rust call on ``threads`` threads.

    Parameters
    ----------
    scenarios : one validated scenario per run (the sweep's values applied)
    seeds : disturbance seed of each run (the scenario's ``run.seed`` is ignored in a sweep)
    record : per run, whether its controlled run is recorded (every ``decimate``-th step)
    threads : rayon threads
    decimate : decimation of the recorded time series
    """
    cfgs = [study_config(sc, decimate if rec else 0) for sc, rec in zip(scenarios, record, strict=True)]
    laws = [LAWS.index(sc.controller.type) for sc in scenarios]
    outs = _core.studies.fin_rudder_batch(cfgs, laws, list(seeds), threads)
    return [RunOutput(pick(o.metrics, METRICS), None if o.series is None else _series(o.series)) for o in outs]


def check(sc: FinRudderScenario, seed: int | None, source: str) -> None:
    """``marine validate``: build the run's configuration of a validated scenario, without simulating."""
    study_config(sc, sc.run.decimate)


def run(sc: FinRudderScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run`` for a ``fin_rudder`` file: recorded run (Parquet) and a Markdown summary."""
    sd = sc.run.seed if seed is None else seed
    o = _core.studies.fin_rudder_batch([study_config(sc, sc.run.decimate)], [LAWS.index(sc.controller.type)], [sd], 2)[
        0
    ]
    assert o.series is not None  # recorded: decimate >= 1
    ts = out / "fin_rudder_timeseries.parquet"
    pq.write_table(pa.table(_series(o.series)), ts)
    summary = pick(o.metrics, METRICS)
    md = out / "summary.md"
    lines = [
        f"# {sc.title or Path(source).stem}",
        "",
        f"controller `{sc.controller.type}`, U = {sc.vessel.speed} m/s, Hs = {sc.sea.hs} m, "
        f"T1 = {sc.sea.t1} s, encounter {sc.sea.encounter_deg} deg, seed {sd}",
        "",
        "| metric | value |",
        "|---|---|",
        *[f"| {k} | {v:.6g} |" for k, v in summary.items()],
        "",
    ]
    md.write_text("\n".join(lines), encoding="utf-8")
    return RunResult(out, [ts, md], summary)
