"""Heading autopilots, zig-zag tests and the ``autopilot`` scenario kind (``marine run`` / ``marine sweep``).

The per-step work runs in Rust (``marine._core``): :class:`PidHeading`, :class:`HeadingSmc`,
:class:`HeadingReference` (each with ``step`` and a batch ``run``), :func:`zigzag`, and the
closed-loop course-keeping run in a seaway (:func:`_core.course.autopilot_run`). This module configures,
reports and plots. Conventions and numbers: ``docs/decisions/navigation.md``.

Scenario sections (unknown keys are errors; degrees only in keys ending ``_deg``)::

    kind = "autopilot"
    title = "..."
    [run]         duration (s), dt (s), t_metrics (start of the metrics window, s), seed, decimate
    [vessel]      model = "naval" | "nomoto", speed (m/s), nomoto_k (1/s), nomoto_t (s)
    [sea]         hs (m), t1 (s), encounter_deg (0 following, 180 head), yaw_rao (rad/rad),
                  n_components, roll_waves
    [compass]     sigma_deg (noise std, deg), every (sample every n-th step)
    [controller]  type = "pid" | "smc"; pid: w_n, zeta, integral_ratio; smc: lam, k_d, k_sigma, phi
    [filter]      type = "none" | "notch" | "adaptive_notch" | "ekf"; notch_zeta, t_lp, ekf_lambda, q_r, q_b
    [reference]   w (rad/s), zeta, r_max_deg (deg/s), a_max_deg (deg/s^2)
    [course]      changes_deg = [[time s, heading deg], ...]
    [rudder]      max_angle_deg, max_rate_deg (deg/s), time_constant (s)
    [zigzag]      tests_deg = [[rudder deg, switch deg], ...] (naval vessel, same speed), duration, dt

``marine run`` writes the recorded run, a filter comparison (same seed, every filter), the
zig-zag results and plots; a sweep batch runs all its cases in one Rust call (rayon, GIL released).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import pyarrow as pa
import pyarrow.parquet as pq
from pydantic import Field, model_validator

from marine import _core
from marine._core.course import (
    HeadingReference,
    HeadingSmc,
    Nomoto,
    PidHeading,
    PidHeadingGains,
    nomoto_from_naval,
    pid_heading_gains,
)
from marine.config import ConfigModel, pair, refuse_unused, validate
from marine.metrics import declare, pick
from marine.results import Result, RunOutput, RunResult, save_figure

__all__ = [
    "FILTERS",
    "METRICS",
    "AutopilotScenario",
    "HeadingReference",
    "HeadingSmc",
    "Nomoto",
    "PidHeading",
    "PidHeadingGains",
    "ZigZagResult",
    "core_config",
    "nomoto_from_naval",
    "pid_heading_gains",
    "run",
    "run_batch",
    "validate_scenario",
    "zigzag",
]

#: a wave filter between the compass and the autopilot
FilterType = Literal["none", "notch", "adaptive_notch", "ekf"]
FILTERS: tuple[FilterType, ...] = ("none", "notch", "adaptive_notch", "ekf")

#: frequency band of the seaway's wave components ``(w_min, w_max)``, rad/s
WAVE_BAND = (0.2, 3.0)

#: metrics of one run over ``t >= t_metrics``, for ``marine run`` and ``marine sweep`` alike
#: (``marine_core::course::run::AutopilotRun::metrics``)
METRICS = declare(
    ("rms_heading_error", "rad", "RMS heading error psi_d - psi"),
    ("rms_rudder", "rad", "RMS rudder angle"),
    ("rms_rudder_rate", "rad/s", "RMS rudder rate"),
    ("max_rudder", "rad", "peak |rudder angle|"),
    ("rms_estimate_error", "rad", "RMS error of the filtered heading against the low-frequency heading"),
    ("std_psi_w", "rad", "standard deviation of the wave-frequency yaw"),
    ("course_change_overshoot", "rad", "overshoot of the course change"),
    ("omega_e_peak", "rad/s", "peak encounter frequency of the yaw motion"),
    ("omega_hat_final", "rad/s", "final online estimate of the encounter frequency"),
    ("nomoto_k", "1/s", "Nomoto gain K the controller and the filter were designed on"),
    ("nomoto_t", "s", "Nomoto time constant T"),
)


class RunTimes(ConfigModel):
    """``[run]``: time line and seed."""

    duration: float = Field(1200.0, gt=0, description="simulated time, s")
    dt: float = Field(0.05, gt=0, le=0.2, description="step, s")
    t_metrics: float = Field(600.0, ge=0, description="start of the metrics window, s")
    seed: int = Field(0, ge=0, lt=2**64, description="wave phases and compass noise")
    decimate: int = Field(10, ge=1, description="record every n-th step (marine run)")

    @model_validator(mode="after")
    def _window(self) -> RunTimes:
        if not self.t_metrics < self.duration:
            raise ValueError(f"t_metrics < duration (t_metrics = {self.t_metrics}, duration = {self.duration})")
        if self.duration / self.dt > 1e7:
            raise ValueError(f"duration / dt <= 1e7 steps (got {self.duration / self.dt:.3g})")
        return self


class VesselSection(ConfigModel):
    """``[vessel]``: the MSS naval vessel or a Nomoto plant."""

    model: Literal["naval", "nomoto"] = "naval"
    speed: float = Field(7.0, gt=0, le=15.0, description="U, m/s")
    nomoto_k: float = Field(0.1, description="Nomoto K, 1/s (model = 'nomoto'; non-zero)")
    nomoto_t: float = Field(20.0, gt=0, le=1000.0, description="Nomoto T, s")

    @model_validator(mode="after")
    def _plant(self) -> VesselSection:
        if self.model != "nomoto":  # the naval vessel's Nomoto model is identified from its hull
            refuse_unused(self, ("nomoto_k", "nomoto_t"), f"with model = 'nomoto' (got {self.model!r})")
        return self


class SeaSection(ConfigModel):
    """``[sea]``: sea state, encounter angle and the wave-frequency yaw model."""

    hs: float = Field(2.5, ge=0, le=15.0, description="significant wave height, m (0 = calm)")
    t1: float = Field(7.5, gt=0, le=30.0, description="mean wave period T1, s")
    encounter_deg: float = Field(135.0, ge=0, le=180.0, description="0 following, 90 beam, 180 head seas")
    yaw_rao: float = Field(0.3, ge=0, le=5.0, description="wave-frequency yaw per unit wave slope, rad/rad")
    n_components: int = Field(200, ge=2, le=5000, description="wave components")
    roll_waves: bool = Field(True, description="apply the seaway roll moment to the naval vessel")


class CompassSection(ConfigModel):
    """``[compass]``: noise and rate."""

    sigma_deg: float = Field(0.2, ge=0, le=10.0, description="noise std, deg")
    every: int = Field(2, ge=1, le=1000, description="one sample every n steps")


class ControllerSection(ConfigModel):
    """``[controller]``: PID (pole placement) or integral SMC."""

    type: Literal["pid", "smc"] = "pid"
    w_n: float = Field(0.1, gt=0, le=5.0, description="PID closed-loop natural frequency, rad/s")
    zeta: float = Field(1.0, gt=0, le=5.0, description="PID damping ratio")
    integral_ratio: float = Field(0.1, ge=0, le=1.0, description="integral pole / w_n")
    lam: float = Field(0.1, gt=0, le=5.0, description="SMC surface bandwidth, rad/s")
    k_d: float = Field(0.1, ge=0, le=10.0, description="SMC linear gain, 1/s")
    k_sigma: float = Field(0.001, ge=0, le=10.0, description="SMC switching gain, 1/s^2")
    phi: float = Field(0.01, gt=0, le=10.0, description="SMC boundary layer, rad/s")

    @model_validator(mode="after")
    def _gains(self) -> ControllerSection:
        # the gains of the type not chosen (the wave filters' options all act: marine run compares them)
        if self.type == "pid":
            refuse_unused(self, ("lam", "k_d", "k_sigma", "phi"), "with type = 'smc' (got 'pid')")
        else:
            refuse_unused(self, ("w_n", "zeta", "integral_ratio"), "with type = 'pid' (got 'smc')")
        return self


class FilterSection(ConfigModel):
    """``[filter]``: wave filter between the compass and the autopilot."""

    type: FilterType = "ekf"
    notch_zeta: float = Field(0.1, ge=0, lt=1.0, description="notch depth")
    t_lp: float = Field(2.0, gt=0, le=100.0, description="low-pass time constant, s")
    ekf_lambda: float = Field(0.1, gt=0, le=1.0, description="EKF wave-model damping")
    q_r: float = Field(1e-8, ge=0, description="EKF process noise of r")
    q_b: float = Field(1e-9, ge=0, description="EKF process noise of the rudder bias")


class ReferenceSection(ConfigModel):
    """``[reference]``: third-order heading reference model."""

    w: float = Field(0.1, gt=0, le=5.0, description="bandwidth, rad/s")
    zeta: float = Field(1.0, gt=0, le=5.0, description="damping")
    r_max_deg: float = Field(1.5, gt=0, le=30.0, description="yaw-rate limit, deg/s")
    a_max_deg: float = Field(0.5, gt=0, le=30.0, description="yaw-acceleration limit, deg/s^2")


class CourseSection(ConfigModel):
    """``[course]``: course changes (time s, new heading deg), time-ordered; heading 0 before."""

    changes_deg: list[pair] = Field(default_factory=lambda: [(300.0, 30.0)], max_length=1000)

    @model_validator(mode="after")
    def _ordered(self) -> CourseSection:
        ts = [t for t, _ in self.changes_deg]
        if any(t < 0 for t in ts) or ts != sorted(ts):
            raise ValueError(f"time-ordered changes with times >= 0 (got times {ts})")
        return self


class RudderSection(ConfigModel):
    """``[rudder]``: machinery limits (thesis Sec 3.2.8 defaults)."""

    max_angle_deg: float = Field(40.0, gt=0, le=60.0, description="angle limit, deg")
    max_rate_deg: float = Field(20.0, gt=0, le=100.0, description="rate limit, deg/s")
    time_constant: float = Field(0.1, ge=0, le=10.0, description="servo lag, s")


class ZigZagSection(ConfigModel):
    """``[zigzag]``: zig-zag tests of the naval vessel at the scenario speed."""

    tests_deg: list[pair] = Field(default_factory=lambda: [(10.0, 10.0), (20.0, 20.0)], max_length=10)
    duration: float = Field(400.0, gt=0, le=10000.0, description="s")
    dt: float = Field(0.05, gt=0, le=0.2, description="s")

    @model_validator(mode="after")
    def _positive(self) -> ZigZagSection:
        for d, p in self.tests_deg:
            if not (0 < d <= 40 and 0 < p <= 90):
                raise ValueError(f"rudder in (0, 40] and switch angle in (0, 90] deg (got {d}/{p})")
        return self


class AutopilotScenario(ConfigModel):
    """An ``autopilot`` scenario file."""

    kind: Literal["autopilot"]
    title: str = ""
    run: RunTimes = Field(default_factory=RunTimes)
    vessel: VesselSection = Field(default_factory=VesselSection)
    sea: SeaSection = Field(default_factory=SeaSection)
    compass: CompassSection = Field(default_factory=CompassSection)
    controller: ControllerSection = Field(default_factory=ControllerSection)
    filter: FilterSection = Field(default_factory=FilterSection)
    reference: ReferenceSection = Field(default_factory=ReferenceSection)
    course: CourseSection = Field(default_factory=CourseSection)
    rudder: RudderSection = Field(default_factory=RudderSection)
    zigzag: ZigZagSection = Field(default_factory=ZigZagSection)

    @model_validator(mode="after")
    def _nomoto(self) -> AutopilotScenario:
        if self.vessel.model == "nomoto" and self.vessel.nomoto_k == 0.0:
            raise ValueError("vessel.nomoto_k: a non-zero Nomoto gain (got 0)")
        return self


def validate_scenario(data: dict[str, Any]) -> AutopilotScenario:
    """Validate an ``autopilot`` scenario dict (raises :class:`marine.ConfigError` naming the key)."""
    return validate(AutopilotScenario, data)


def core_config(
    sc: AutopilotScenario, decimate: int, filter_type: FilterType | None = None
) -> _core.course.AutopilotSpec:
    """The core's spec (SI/rad) of one run of a validated scenario, built field by field.

    Parameters
    ----------
    sc : the scenario
    decimate : keep every n-th step of the series (0: no series)
    filter_type : another wave filter than the scenario's (the filter comparison of ``marine run``)

    Examples
    --------
    >>> from marine import _core
    >>> from marine.autopilot import core_config, validate_scenario
    >>> sc = validate_scenario({"kind": "autopilot", "run": {"duration": 60.0, "t_metrics": 30.0}})
    >>> run = _core.course.autopilot_run(core_config(sc, 0, "none"), seed=1)
    >>> run.channels[:3], run.metrics.nomoto_t > 0.0
    (['t', 'psi', 'psi_d'], True)
    """
    c, f, r = sc.controller, sc.filter, sc.reference
    return _core.course.AutopilotSpec(
        plant=sc.vessel.model,
        nomoto_k=sc.vessel.nomoto_k,
        nomoto_t=sc.vessel.nomoto_t,
        speed=sc.vessel.speed,
        controller=c.type,
        w_n=c.w_n,
        zeta=c.zeta,
        integral_ratio=c.integral_ratio,
        smc_lambda=c.lam,
        smc_k_d=c.k_d,
        smc_k_sigma=c.k_sigma,
        smc_phi=c.phi,
        filter=filter_type or f.type,
        notch_zeta=f.notch_zeta,
        t_lp=f.t_lp,
        ekf_lambda=f.ekf_lambda,
        ekf_q_r=f.q_r,
        ekf_q_b=f.q_b,
        ref_w=r.w,
        ref_zeta=r.zeta,
        r_max=math.radians(r.r_max_deg),
        a_max=math.radians(r.a_max_deg),
        changes=[(t, math.radians(p)) for t, p in sc.course.changes_deg],
        hs=sc.sea.hs,
        t1=sc.sea.t1,
        chi=math.radians(sc.sea.encounter_deg),
        yaw_rao=sc.sea.yaw_rao,
        n_components=sc.sea.n_components,
        w_min=WAVE_BAND[0],
        w_max=WAVE_BAND[1],
        roll_waves=sc.sea.roll_waves,
        compass_sigma=math.radians(sc.compass.sigma_deg),
        compass_every=sc.compass.every,
        max_angle=math.radians(sc.rudder.max_angle_deg),
        max_rate=math.radians(sc.rudder.max_rate_deg),
        time_constant=sc.rudder.time_constant,
        h=sc.run.dt,
        duration=sc.run.duration,
        t_metrics=sc.run.t_metrics,
        decimate=decimate,
    )


def _series(o: _core.course.AutopilotRun) -> dict[str, Any]:
    return {name: o.series[:, i] for i, name in enumerate(o.channels)}


def run_batch(
    scenarios: Sequence[AutopilotScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """Metrics of every run of a batch, computed in one Rust call on ``threads`` threads.

    Parameters
    ----------
    scenarios : one validated scenario per run (the sweep's values applied)
    seeds : seed of the waves and the compass noise of each run (the scenario's ``run.seed`` is
        ignored in a sweep)
    record : per run, whether its time series are returned (every ``decimate``-th step)
    threads : rayon threads
    decimate : decimation of the kept time series
    """
    cfgs = [core_config(sc, decimate if rec else 0) for sc, rec in zip(scenarios, record, strict=True)]
    outs = _core.course.autopilot_batch(cfgs, list(seeds), threads)
    return [
        RunOutput(pick(o.metrics, METRICS), _series(o) if rec else None) for rec, o in zip(record, outs, strict=True)
    ]


class ZigZagResult(Result, dict[str, Any]):
    """A zig-zag result: ``channels``, ``data`` (rows x channels), ``reversal_times`` (s),
    ``overshoots`` (rad), ``initial_turning_time`` (s), ``period`` (s).

    ``to_pandas()`` gives one row per logged step, ``plot()`` heading and rudder angle against time.
    """

    def to_pandas(self) -> Any:
        """One row per logged step, one column per channel (SI units, rad)."""
        import pandas as pd

        return pd.DataFrame(np.asarray(self["data"]), columns=list(self["channels"]))

    def summary(self) -> dict[str, Any]:
        """First overshoot (rad), period (s) and the number of rudder reversals."""
        ov = list(self.get("overshoots", []))
        return {
            "first_overshoot": float(ov[0]) if ov else float("nan"),
            "period": self.get("period"),
            "reversals": len(list(self.get("reversal_times", []))),
        }

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Heading ``psi`` and rudder ``delta`` (where logged) against ``t``; returns the axes."""
        from marine.results import plot_frame

        df = self.to_pandas()
        cols = [c for c in df.columns if c in ("psi", "delta", "delta_c")]
        return plot_frame(df, x="t" if "t" in df.columns else None, columns=cols or None, ax=ax)


def zigzag(
    speed: float,
    delta_deg: float,
    psi_switch_deg: float,
    h: float = 0.05,
    duration: float = 400.0,
    nomoto: tuple[float, float] | None = None,
    max_angle_deg: float = 40.0,
    max_rate_deg: float = 20.0,
    time_constant: float = 0.1,
    decimate: int = 1,
) -> ZigZagResult:
    """Zig-zag test (e.g. 10/10, 20/20) of the naval vessel at ``speed`` (or of a Nomoto plant).

    Parameters
    ----------
    speed : forward speed, m/s
    delta_deg : rudder angle of the test, deg
    psi_switch_deg : heading change that triggers each rudder reversal, deg
    h : step, s
    duration : s
    nomoto : ``(K 1/s, T s)`` to test a Nomoto plant instead of the naval vessel
    max_angle_deg, max_rate_deg, time_constant : rudder machinery (deg, deg/s, s)
    decimate : keep every n-th step

    Returns
    -------
    ZigZagResult
        overshoot angles in rad (first, second, ...), reversal times and period in s.

    Examples
    --------
    >>> from marine.autopilot import zigzag
    >>> z = zigzag(7.0, 10.0, 10.0, duration=200.0)
    >>> z.summary()["reversals"] >= 2, bool(z["overshoots"][0] > 0.0)
    (True, True)
    """
    out = _core.course.zigzag(
        speed,
        math.radians(delta_deg),
        math.radians(psi_switch_deg),
        h=h,
        duration=duration,
        decimate=decimate,
        nomoto=nomoto,
        max_angle=math.radians(max_angle_deg),
        max_rate=math.radians(max_rate_deg),
        time_constant=time_constant,
    )
    return ZigZagResult({k: getattr(out, k) for k in _ZIGZAG_FIELDS})


_ZIGZAG_FIELDS = ("channels", "data", "reversal_times", "overshoots", "initial_turning_time", "period")


def _plots(title: str, ts: dict[str, npt.NDArray[np.float64]], zz: dict[str, ZigZagResult], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    fig, axs = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    t = ts["t"]
    axs[0].plot(t, np.degrees(ts["psi_meas"]), lw=0.5, color="0.7", label="compass")
    axs[0].plot(t, np.degrees(ts["psi_hat"]), lw=0.8, label="estimate")
    axs[0].plot(t, np.degrees(ts["psi"]), lw=1.0, label="true")
    axs[0].plot(t, np.degrees(ts["psi_d"]), "k--", lw=0.8, label="reference")
    axs[0].set_ylabel("heading, deg")
    axs[0].legend(fontsize=8, ncol=4)
    axs[1].plot(t, np.degrees(ts["delta"]), lw=0.8)
    axs[1].set_ylabel("rudder, deg")
    axs[2].plot(t, np.degrees(ts["phi"]), lw=0.8)
    axs[2].set_ylabel("roll, deg")
    axs[2].set_xlabel("t, s")
    axs[0].set_title(title)
    files.append(save_figure(fig, out / "autopilot_heading.png"))
    if zz:
        fig, axs = plt.subplots(len(zz), 1, figsize=(9, 3.2 * len(zz)), squeeze=False)
        for ax, (name, z) in zip(axs[:, 0], zz.items(), strict=True):
            d = np.asarray(z["data"])
            ax.plot(d[:, 0], np.degrees(d[:, 1] - d[0, 1]), label="heading change")
            ax.plot(d[:, 0], np.degrees(d[:, 3]), label="rudder")
            ax.set_ylabel("deg")
            ax.set_title(f"zig-zag {name}")
            ax.legend(fontsize=8)
        axs[-1, 0].set_xlabel("t, s")
        files.append(save_figure(fig, out / "zigzag.png"))
    return files


def check(sc: AutopilotScenario, seed: int | None, source: str) -> None:
    """``marine validate``: build the core configuration of a validated scenario, without simulating."""
    core_config(sc, sc.run.decimate)


def run(sc: AutopilotScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run`` for an ``autopilot`` file: recorded run, filter comparison, zig-zags, plots.

    The summary is :data:`METRICS` (as in a sweep) followed by the zig-zag numbers of the naval
    vessel (``zigzag_<test>_overshoot1_deg``, ``..._overshoot2_deg``, ``..._period``)."""
    sd = sc.run.seed if seed is None else seed
    main = _core.course.autopilot_run(core_config(sc, sc.run.decimate), sd)
    ts = _series(main)
    files: list[Path] = []
    p = out / "autopilot_timeseries.parquet"
    pq.write_table(pa.table(ts), p)
    files.append(p)
    # every filter with the same seed (the sea and the noise are identical)
    comp = _core.course.autopilot_batch([core_config(sc, 0, f) for f in FILTERS], [sd] * len(FILTERS), 2)
    zz: dict[str, ZigZagResult] = {}
    if sc.vessel.model == "naval":
        for d, s in sc.zigzag.tests_deg:
            zz[f"{d:g}/{s:g}"] = zigzag(
                sc.vessel.speed,
                d,
                s,
                h=sc.zigzag.dt,
                duration=sc.zigzag.duration,
                max_angle_deg=sc.rudder.max_angle_deg,
                max_rate_deg=sc.rudder.max_rate_deg,
                time_constant=sc.rudder.time_constant,
                decimate=max(1, round(0.5 / sc.zigzag.dt)),
            )
    summary = pick(main.metrics, METRICS)
    for name, z in zz.items():
        ov = list(z["overshoots"]) + [math.nan, math.nan]
        summary[f"zigzag_{name}_overshoot1_deg"] = math.degrees(ov[0])
        summary[f"zigzag_{name}_overshoot2_deg"] = math.degrees(ov[1])
        summary[f"zigzag_{name}_period"] = math.nan if z["period"] is None else float(z["period"])
    if zz:
        rows = []
        for name, z in zz.items():
            rows.append({"test": name, **{c: np.asarray(z["data"])[:, i] for i, c in enumerate(z["channels"])}})
        p = out / "zigzag.parquet"
        pq.write_table(
            pa.table(
                {
                    "test": np.concatenate([[r["test"]] * len(r["t"]) for r in rows]),
                    **{c: np.concatenate([r[c] for r in rows]) for c in next(iter(zz.values()))["channels"]},
                }
            ),
            p,
        )
        files.append(p)
    files += _plots(sc.title or Path(source).stem, ts, zz, out)
    deg = math.degrees
    lines = [
        f"# {sc.title or Path(source).stem}",
        "",
        f"vessel `{sc.vessel.model}` at {sc.vessel.speed} m/s (Nomoto K = {summary['nomoto_k']:.4g} 1/s, "
        f"T = {summary['nomoto_t']:.4g} s), controller `{sc.controller.type}`, filter `{sc.filter.type}`, "
        f"Hs = {sc.sea.hs} m, T1 = {sc.sea.t1} s, encounter {sc.sea.encounter_deg} deg, seed {sd}",
        "",
        f"Metrics over t >= {sc.run.t_metrics} s (angles in deg):",
        "",
        "| filter | heading error RMS | rudder RMS | rudder rate RMS (deg/s) | max rudder | estimate error RMS |",
        "|---|---|---|---|---|---|",
    ]
    for f, o in zip(FILTERS, comp, strict=True):
        m = o.metrics
        lines.append(
            f"| {f} | {deg(m.rms_heading_error):.3f} | {deg(m.rms_rudder):.3f} | "
            f"{deg(m.rms_rudder_rate):.3f} | {deg(m.max_rudder):.2f} | {deg(m.rms_estimate_error):.3f} |"
        )
    lines += [
        "",
        f"Course-change overshoot: {deg(summary['course_change_overshoot']):.2f} deg; wave-frequency yaw std "
        f"{deg(summary['std_psi_w']):.2f} deg; peak encounter frequency {summary['omega_e_peak']:.3f} rad/s, "
        f"online estimate {summary['omega_hat_final']:.3f} rad/s.",
        "",
    ]
    if zz:
        lines += [
            "Zig-zag tests (naval vessel):",
            "",
            "| test | 1st overshoot (deg) | 2nd overshoot (deg) | initial turning time (s) | period (s) |",
            "|---|---|---|---|---|",
        ]
        for name, z in zz.items():
            ov = list(z["overshoots"]) + [math.nan, math.nan]
            itt = z["initial_turning_time"]
            per = z["period"]
            lines.append(
                f"| {name} | {deg(ov[0]):.2f} | {deg(ov[1]):.2f} | "
                f"{math.nan if itt is None else itt:.1f} | {math.nan if per is None else per:.1f} |"
            )
        lines.append("")
    md = out / "summary.md"
    md.write_text("\n".join(lines), encoding="utf-8")
    files.append(md)
    return RunResult(out, files, summary)
