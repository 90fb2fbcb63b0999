"""The fault campaign of thesis Sec 4.5 as a scenario file: kind ``fdi_campaign`` (``marine run`` /
``marine sweep`` / ``marine reproduce fdi``).

One file states the campaign the core's ``studies::fdi_campaign`` runs (``CampaignSpec``): the
vessel, the fault list (thrusters, stall levels, onset window, seeds), the FDI tuning and whether
the reported excursions are those with reconfiguration or with c0 kept. Every faulty case is
simulated both ways (the comparison is the campaign's point); ``[fdi] reconfigure`` picks which
excursion the metrics report. A key left out takes the core's ``CampaignSpec::default`` (the
defaults live there, once). Sections (unknown keys are errors)::

    kind = "fdi_campaign"
    title = "..."
    [vessel]    model = "supply" (the six fixed-direction thrusters of Table 4.1, the FDI's layout),
                or hydro = "file.nc" | "wamit_stem" with length and [[vessel.thrusters]] (six fixed):
                an imported vessel (marine.hydro.fdi, issue 18; then [sea] and [ekf] are required)
    [run]       duration, dt, control_dt (s), seed (master seed of the per-run seeds)
    [faults]    thrusters (zero-based 0..5), stall_fractions (of the rating, each in [-1, 1]; a
                complete loss is always one case), t_fault_min, t_fault_max (s), n_seeds (per
                case), n_fault_free
    [fdi]       t_arm (s), false_alarms_per_hour (1/h), change_sigmas, parity_pole (rad/s), window,
                confirm (samples), n_calibration, leu_reading = "normalised" | "sign",
                velocity_noise (m/s, m/s, rad/s), reconfigure (bool, default true)
    [system]    marine.config.SystemSection: law = "dtvsc" | "pid" (the campaign's estimator is
                the EKF and its allocation the reconfiguration bank, allocation = "reconfig")
    [tuning]    k_p (1/s), pid_w_n (rad/s), track_time (s)
    [sea]       w0 (rad/s), wf_damping, wf_std (m, m, rad): the WF motion of eq (4.4) on the
                measurements; bias_mean (N, N, N m), bias_std (N, N, N m), bias_time_constant (s):
                the NED bias of eq (4.3); current_speed (m/s), current_direction (rad, towards)
    [ekf]       wf_damping, q_b, q_nu (N^2/s, N^2/s, N^2 m^2/s), r_pos (m), r_heading (rad),
                p0_pose, p0_bias_std (N, N, N m): the wave-filtering EKF (its WF model takes the
                sea's w0 and wf_std)

The ``[sea]`` and ``[ekf]`` defaults are the core's (``SeaState::default``, the moderate sea, and
``EkfTuning::default``, read once at import from ``_core.studies.SeaState()`` and ``EkfTuning()``),
so the models below show the values a file that leaves a key out runs with. The file becomes the
core's typed ``CampaignSpec`` field by field (:func:`core_spec`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import pandas as pd
from pydantic import Field, model_validator

from marine import fdi
from marine._core.studies import CampaignSpec, EkfTuning, SeaState
from marine.config import MAX_SEEDS, SEED_MAX, ConfigModel, SystemSection, Triple, given, validate
from marine.hydro.fdi import FdiVesselSection as VesselSection
from marine.hydro.fdi import fdi_plant
from marine.metrics import declare
from marine.results import RunOutput, RunResult

__all__ = [
    "METRICS",
    "FdiCampaignScenario",
    "campaign_spec",
    "check",
    "core_spec",
    "run",
    "run_batch",
    "validate_scenario",
]

#: Thrusters of the campaign's vessel (Table 4.1).
N_THRUSTERS = 6


#: Three noise stds (a TOML array becomes a tuple).
_Stds = Triple[Annotated[float, Field(gt=0, le=10)]]

#: Metrics of one campaign, for ``marine run`` and ``marine sweep`` alike (:func:`metrics`).
METRICS = declare(
    ("detection_rate", "1", "share of the faulty runs detected after the onset (n/a: no faulty run)"),
    ("isolation_rate_1_4", "1", "share of the faults on thrusters 1-4 isolated correctly (n/a: none faulty)"),
    ("isolation_rate_5_6", "1", "share of the faults on the azimuths 5-6 isolated correctly (n/a: none faulty)"),
    ("median_detection_delay", "s", "median detection delay of the detected faulty runs (n/a: none detected)"),
    ("max_excursion", "m", "largest position excursion after the fault ([fdi] reconfigure: with, else c0 kept)"),
    ("false_alarms_per_hour", "1/h", "alarms before the onset (or in fault-free runs) per armed hour"),
)


class RunSection(ConfigModel):
    """``[run]``: time grid and master seed of every run."""

    duration: float | None = Field(None, gt=0, le=1e5, description="run duration, s")
    dt: float | None = Field(None, gt=0, le=10, description="plant step, s")
    control_dt: float | None = Field(None, gt=0, le=10, description="control / FDI sample, s (multiple of dt)")
    seed: int | None = Field(None, ge=0, le=SEED_MAX, description="master seed of the per-run seeds")


class FaultsSection(ConfigModel):
    """``[faults]``: the fault list of the campaign."""

    thrusters: list[Annotated[int, Field(ge=0, lt=N_THRUSTERS)]] | None = Field(
        None, max_length=N_THRUSTERS, description="faulty thrusters, zero-based"
    )
    stall_fractions: list[Annotated[float, Field(ge=-1.0, le=1.0)]] | None = Field(
        None, max_length=16, description="stall levels as fractions of the rating (beside the complete loss)"
    )
    t_fault_min: float | None = Field(None, ge=0, description="earliest onset, s")
    t_fault_max: float | None = Field(None, ge=0, description="latest onset, s")
    n_seeds: int | None = Field(None, ge=1, le=MAX_SEEDS, description="seeds per fault case")
    n_fault_free: int | None = Field(None, ge=0, le=MAX_SEEDS, description="fault-free runs")


class FdiSection(ConfigModel):
    """``[fdi]``: detector and isolator tuning, and which excursion is reported."""

    t_arm: float | None = Field(None, ge=0, description="the CUSUMs are armed from this time, s")
    false_alarms_per_hour: float | None = Field(None, gt=0, le=3600, description="design false-alarm rate, 1/h")
    change_sigmas: float | None = Field(None, gt=0, le=100, description="CUSUM change in residual stds")
    parity_pole: float | None = Field(None, gt=0, le=100, description="parity filter pole, rad/s")
    window: int | None = Field(None, ge=0, le=100_000, description="isolation window, samples")
    confirm: int | None = Field(None, ge=1, le=100_000, description="confirming samples of an early decision")
    n_calibration: int | None = Field(None, ge=1, le=MAX_SEEDS, description="fault-free calibration runs")
    leu_reading: Literal["normalised", "sign"] | None = Field(None, description="reading of Table 4.4's Leu rows")
    velocity_noise: _Stds | None = Field(None, description="velocity measurement noise std, m/s, m/s, rad/s")
    reconfigure: bool = Field(True, description="metrics from the runs with reconfiguration (false: c0 kept)")


class TuningSection(ConfigModel):
    """``[tuning]``: the campaign loop's gains."""

    k_p: float | None = Field(None, gt=0, le=10, description="DTVSC position gain of nu*, 1/s")
    pid_w_n: float | None = Field(None, gt=0, le=10, description="PID natural frequency, rad/s")
    track_time: float | None = Field(None, gt=0, le=1e4, description="set-point tracking time, s")


#: The core's defaults of ``[sea]`` and ``[ekf]`` (stated once, in ``studies::fdi_campaign``).
_SEA, _EKF = SeaState(), EkfTuning()


_WfStds = Triple[Annotated[float, Field(ge=0, le=10)]]
_Forces = Triple[Annotated[float, Field(ge=-1e9, le=1e9)]]
_ForceStds = Triple[Annotated[float, Field(ge=0, le=1e9)]]
_PositiveForceStds = Triple[Annotated[float, Field(gt=0, le=1e9)]]
_Densities = Triple[Annotated[float, Field(ge=0, le=1e16)]]


class SeaSection(ConfigModel):
    """``[sea]``: the campaign's environment (WF motion, NED bias, current)."""

    w0: float = Field(_SEA.w0, gt=0, le=10, description="WF peak frequency of eq (4.4), rad/s")
    wf_damping: float = Field(_SEA.wf_damping, gt=0, le=1, description="WF relative damping")
    wf_std: _WfStds = Field(_SEA.wf_std, description="stationary WF std, m, m, rad")
    bias_mean: _Forces = Field(_SEA.bias_mean, description="mean NED bias b0, N, N, N m")
    bias_std: _ForceStds = Field(_SEA.bias_std, description="std of the bias variation, N, N, N m")
    bias_time_constant: float = Field(
        _SEA.bias_time_constant, gt=0, le=1e6, description="bias variation time constant, s"
    )
    current_speed: float = Field(_SEA.current_speed, ge=0, le=5, description="current speed, m/s")
    current_direction: float = Field(
        _SEA.current_direction, ge=-2 * math.pi, le=2 * math.pi, description="current towards, rad"
    )


class EkfSection(ConfigModel):
    """``[ekf]``: the campaign's wave-filtering EKF (WF model: the sea's ``w0`` and ``wf_std``)."""

    wf_damping: float = Field(_EKF.wf_damping, gt=0, le=1, description="EKF WF relative damping")
    q_b: _Densities = Field(_EKF.q_b, description="bias spectral densities, N^2/s, N^2/s, N^2 m^2/s")
    q_nu: _Densities = Field(_EKF.q_nu, description="velocity process noise, N^2/s, N^2/s, N^2 m^2/s")
    r_pos: float = Field(_EKF.r_pos, gt=0, le=100, description="position measurement std, m")
    r_heading: float = Field(_EKF.r_heading, gt=0, le=1, description="heading measurement std, rad")
    p0_pose: float = Field(_EKF.p0_pose, gt=0, le=1e6, description="initial pose/velocity/WF variance")
    p0_bias_std: _PositiveForceStds = Field(_EKF.p0_bias_std, description="initial bias std, N, N, N m")


class FdiCampaignScenario(ConfigModel):
    """A whole ``kind = "fdi_campaign"`` scenario file."""

    kind: Literal["fdi_campaign"]
    title: str = "Fault campaign"
    vessel: VesselSection = Field(default_factory=lambda: VesselSection())
    run: RunSection = Field(default_factory=lambda: RunSection())
    faults: FaultsSection = Field(default_factory=lambda: FaultsSection())
    fdi: FdiSection = Field(default_factory=lambda: FdiSection())
    system: SystemSection = Field(default_factory=lambda: SystemSection())
    tuning: TuningSection = Field(default_factory=lambda: TuningSection())
    sea: SeaSection = Field(default_factory=lambda: SeaSection())
    ekf: EkfSection = Field(default_factory=lambda: EkfSection())

    @model_validator(mode="after")
    def _system(self) -> FdiCampaignScenario:
        sy = self.system
        for k, v in (("estimator", "ekf"), ("allocation", "reconfig")):
            if getattr(sy, k) not in (None, v):
                raise ValueError(f"system.{k}: the fault campaign runs {k} = {v!r} only, got {getattr(sy, k)!r}")
        for k in ("setting", "control_dt", "dtvsc", "qp_solver"):
            if given(sy, k):
                raise ValueError(f"system.{k}: not a choice of the fault campaign (control_dt is run.control_dt)")
        if self.vessel.hydro is not None:
            for k in ("sea", "ekf"):
                if k not in self.model_fields_set:
                    raise ValueError(
                        f"{k}: an imported vessel (vessel.hydro) states its own [{k}] (the defaults are the "
                        "76.2 m supply vessel's)"
                    )
        return self


def validate_scenario(data: dict[str, Any]) -> FdiCampaignScenario:
    """The validated scenario (a :class:`~marine.errors.ConfigError` naming the field otherwise)."""
    return validate(FdiCampaignScenario, data)


def core_spec(sc: FdiCampaignScenario, seed: int | None = None) -> CampaignSpec:
    """The core's :class:`~marine.fdi.CampaignSpec` of the file, field by field (a key the file
    leaves out is None: the core's default; the core checks the combination, e.g.
    ``t_arm <= t_fault_min <= t_fault_max <= duration``); ``seed`` replaces ``run.seed``."""
    r, f, d, t = sc.run, sc.faults, sc.fdi, sc.tuning
    return CampaignSpec(
        duration=r.duration,
        dt=r.dt,
        control_dt=r.control_dt,
        master_seed=r.seed if seed is None else seed,
        thrusters=f.thrusters,
        stall_fractions=f.stall_fractions,
        t_fault_min=f.t_fault_min,
        t_fault_max=f.t_fault_max,
        n_seeds=f.n_seeds,
        n_fault_free=f.n_fault_free,
        t_arm=d.t_arm,
        false_alarms_per_hour=d.false_alarms_per_hour,
        change_sigmas=d.change_sigmas,
        parity_pole=d.parity_pole,
        window=d.window,
        confirm=d.confirm,
        n_calibration=d.n_calibration,
        leu_reading=d.leu_reading,
        velocity_noise=d.velocity_noise,
        law=sc.system.law,
        k_p=t.k_p,
        pid_w_n=t.pid_w_n,
        track_time=t.track_time,
        sea=SeaState(**sc.sea.model_dump()),
        ekf=EkfTuning(**sc.ekf.model_dump()),
    )


def campaign_spec(sc: FdiCampaignScenario, seed: int | None = None) -> dict[str, Any]:
    """The ``spec`` dict of :func:`marine.fdi.campaign` for the file: every field of
    :func:`core_spec` (:func:`marine.fdi.spec_dict`); ``seed`` replaces ``run.seed``."""
    return fdi.spec_dict(core_spec(sc, seed))


def metrics(df: pd.DataFrame, reconfigure: bool) -> dict[str, float]:
    """:data:`METRICS` of a campaign table (:func:`marine.fdi.campaign`)."""
    faulty = df[df["thruster"] >= 0]
    det = faulty[faulty["detected"]]
    hours = float(df["monitored"].sum()) / 3600.0

    def share(sel: pd.DataFrame) -> float:
        return float(sel["isolated_correct"].mean()) if len(sel) else float("nan")

    return {
        "detection_rate": float(faulty["detected"].mean()) if len(faulty) else float("nan"),
        "isolation_rate_1_4": share(faulty[faulty["thruster"] <= 3]),
        "isolation_rate_5_6": share(faulty[faulty["thruster"] >= 4]),
        "median_detection_delay": float(det["detection_delay"].median()) if len(det) else float("nan"),
        "max_excursion": float(faulty["max_pos_reconf" if reconfigure else "max_pos_noreconf"].max())
        if len(faulty)
        else float("nan"),
        "false_alarms_per_hour": float(df["false_alarms"].sum()) / hours if hours > 0 else float("nan"),
    }


def check(sc: FdiCampaignScenario, seed: int | None, source: str) -> None:
    """``marine validate``: the core validates the campaign spec (no run)."""
    core_spec(sc, seed)
    fdi_plant(sc.vessel, source)


def _cell(v: float) -> str:
    """A metric for the summary table: NaN (a share or median over no runs) is written n/a."""
    return "n/a (no such runs)" if math.isnan(v) else f"{v:.6g}"


def run(sc: FdiCampaignScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run``: the campaign table (Parquet), the CUSUM design and the metrics."""
    df, design = fdi.campaign(core_spec(sc, seed), plant=fdi_plant(sc.vessel, source))
    m = metrics(df, sc.fdi.reconfigure)
    out.mkdir(parents=True, exist_ok=True)
    p = out / "campaign.parquet"
    df.to_parquet(p)
    md = out / "summary.md"
    lines = [
        f"# {sc.title}",
        "",
        f"Scenario `{source}`, vessel `{sc.vessel.hydro or sc.vessel.model}`: {len(df)} runs "
        f"({int((df['thruster'] >= 0).sum())} faulty, "
        f"{int((df['thruster'] < 0).sum())} fault-free), law {sc.system.law or 'dtvsc'}, metrics "
        f"{'with' if sc.fdi.reconfigure else 'without'} reconfiguration. CUSUM threshold h = "
        + ", ".join(f"{row[3]:.4g}" for row in design["psa"])
        + " (PSA1-3).",
        "",
        "| metric | value | unit |",
        "|---|---|---|",
        *(f"| {d.name} | {_cell(m[d.name])} | {d.unit} |" for d in METRICS),
        "",
    ]
    md.write_text("\n".join(lines), encoding="utf-8")
    return RunResult(out, [p, md], m)


def run_batch(
    scenarios: Sequence[FdiCampaignScenario],
    seeds: Sequence[int],
    record: Sequence[bool],
    threads: int,
    decimate: int,
) -> list[RunOutput]:
    """``marine sweep``: one campaign per scenario (its master seed the sweep's), on ``threads``
    threads; a recorded run returns its campaign table as the series."""
    outs = []
    for sc, seed, rec in zip(scenarios, seeds, record, strict=True):
        plant = fdi_plant(sc.vessel, None)  # the sweep resolved [vessel] hydro already
        df, _ = fdi.campaign(core_spec(sc, seed), threads=threads, plant=plant)
        series = {str(c): np.asarray(df[c], dtype=np.float64)[::decimate] for c in df if df[c].dtype != object}
        outs.append(RunOutput(metrics(df, sc.fdi.reconfigure), series if rec else None))
    return outs
