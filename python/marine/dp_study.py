"""The thesis DP configurations as scenario files: scenario kind ``dp_study`` (``marine run`` / ``marine sweep``).

One file names a thesis DP experiment and the DP system that runs it; the simulation is the core's
``studies::dp_cs3`` (thesis Ch. 5, CyberShip 3, Tables 5.1-5.2) or ``studies::dp_fullscale``
(supply vessel / OSV in a moderate sea), the DP system is assembled by ``DpSystem::build`` from
the ``[system]`` choices. Sections (unknown keys are errors)::

    kind = "dp_study"
    title = "..."
    [study]   vessel = "cybership3" | "supply" | "osv"; case (1-3, Table 5.1; CyberShip 3);
              seed; duration (s); t_metrics (start of the metrics window, s);
              slow_loads (CyberShip 3: the slowly varying Gauss-Markov loads on, default true)
    [system]  :class:`marine.config.SystemSection` (the same model as kind ``dp``; a key left out
              takes the study's choice: CyberShip 3 ekf, dtvsc, dynamic, 0.1 s):
              setting = "extension" | "thesis" (CyberShip 3: the preset the other keys override;
              "thesis" is ``Cs3Options::thesis``, docs/decisions/dp.md#dpthesis);
              estimator = "ekf" | "state"; law = "dtvsc" | "pid";
              allocation = "dynamic" | "pinv" | "qp" (CyberShip 3); control_dt (s);
              qp_solver = "active_set" | "clarabel" (allocation = "qp" only; default "active_set":
              the dense active-set solver with Clarabel as its checked fallback)
    [system.dtvsc]  gains = "designed" | "fixed"; omega_v (rad/s), surface_root, omega_i (1/s^2)
    [sea]     full-scale vessels: hs (m), wind_speed (m/s), current_speed (m/s), free_azimuths

The full-scale study has one DP system (EKF, pseudo-inverse over the vessel's thrusters, 0.2 s):
another choice there is a :class:`~marine.errors.ConfigError` naming the field.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import pyarrow as pa
import pyarrow.parquet as pq
from pydantic import Field, model_validator

from marine import _core
from marine.config import ConfigModel, SystemSection, given, refuse_unused, validate
from marine.metrics import declare
from marine.results import RunOutput, RunResult

__all__ = ["METRICS", "DpStudyScenario", "check", "run", "run_batch", "simulate", "validate_scenario"]

_F64 = npt.NDArray[np.float64]

#: Metrics of one run over ``[t_metrics, duration]`` (errors set-point - LF pose, heading wrapped),
#: for ``marine run`` and ``marine sweep`` alike (:func:`_metrics`).
METRICS = declare(
    ("ise_north", "m^2", "ISE of the north error, 1/(tf - t0) int e^2 dt (thesis Ch. 5)"),
    ("final_error_north", "m", "north error at the last row"),
    ("ise_east", "m^2", "ISE of the east error"),
    ("final_error_east", "m", "east error at the last row"),
    ("ise_psi", "rad^2", "ISE of the heading error"),
    ("final_error_psi", "rad", "heading error at the last row"),
    ("max_excursion", "m", "largest horizontal distance to the set-point"),
)


class StudySection(ConfigModel):
    vessel: Literal["cybership3", "supply", "osv"] = "cybership3"
    case: int = Field(default=1, ge=1, le=3)
    seed: int = Field(default=1, ge=0, lt=2**63)
    duration: float = Field(default=2000.0, gt=0.0, le=1e6)
    t_metrics: float = Field(default=0.0, ge=0.0)
    slow_loads: bool = True


class SeaSection(ConfigModel):
    hs: float = Field(default=2.0, ge=0.0, le=30.0)
    wind_speed: float = Field(default=10.0, ge=0.0, le=100.0)
    current_speed: float = Field(default=0.5, ge=0.0, le=10.0)
    free_azimuths: bool = False


#: The allocations of the CyberShip 3 study (``studies::dp_cs3::allocation_spec``).
CS3_ALLOCATIONS = ("dynamic", "pinv", "qp")


class DpStudyScenario(ConfigModel):
    kind: Literal["dp_study"]
    title: str = ""
    study: StudySection = StudySection()
    system: SystemSection = SystemSection()
    sea: SeaSection | None = None

    @model_validator(mode="after")
    def _combination(self) -> DpStudyScenario:
        st, sy = self.study, self.system
        if st.t_metrics >= st.duration:
            raise ValueError(f"study.t_metrics: expected a time < duration = {st.duration} s, got {st.t_metrics}")
        if st.vessel == "cybership3":
            if self.sea is not None:
                raise ValueError(
                    "sea: the CyberShip 3 cases (study.vessel = 'cybership3') take their sea from Table 5.2 "
                    "(remove [sea])"
                )
            if sy.allocation not in (None, *CS3_ALLOCATIONS):
                raise ValueError(
                    f"system.allocation: the CyberShip 3 study allocates with one of {CS3_ALLOCATIONS}, "
                    f"got {sy.allocation!r}"
                )
            return self
        # None: the full-scale study's own choice
        fixed = {"estimator": "ekf", "allocation": "pinv", "control_dt": 0.2}
        for k, v in fixed.items():
            if getattr(sy, k) not in (None, v):
                raise ValueError(
                    f"system.{k}: the full-scale study ({st.vessel}) runs {k} = {v!r} only, got {getattr(sy, k)!r}"
                )
        if sy.setting != "extension":
            raise ValueError(f"system.setting: the full-scale study ({st.vessel}) has no {sy.setting!r} setting")
        if not st.slow_loads:
            raise ValueError(f"study.slow_loads: the full-scale study ({st.vessel}) keeps its slowly varying loads")
        if given(sy, "dtvsc"):
            raise ValueError(
                "system.dtvsc: the full-scale DTVSC gains follow the vessel's hull (remove [system.dtvsc])"
            )
        # options of the other studies: given, not ignored
        refuse_unused(st, ("case",), f"with vessel = 'cybership3' (the Ch. 5 cases; got {st.vessel!r})", "study.")
        if st.vessel != "osv" and self.sea is not None:
            refuse_unused(
                self.sea,
                ("free_azimuths",),
                f"with vessel = 'osv' (the {st.vessel} azimuths are fixed; got {st.vessel!r})",
                "sea.",
            )
        return self


def validate_scenario(data: dict[str, Any]) -> DpStudyScenario:
    """The validated scenario (a :class:`~marine.errors.ConfigError` naming the field otherwise)."""
    return validate(DpStudyScenario, data)


def simulate(sc: DpStudyScenario, seed: int | None = None) -> dict[str, _F64]:
    """The trajectory of the scenario's run (channels of the core engine, controller's prefixed ``ctrl_``)."""
    st, sy = sc.study, sc.system
    sd = st.seed if seed is None else seed
    if st.vessel == "cybership3":
        d = sy.dtvsc
        # a key left out (None) takes the setting's value (Cs3Options::new: ekf, dynamic, 0.1 s)
        names, data = _core.studies.run_cs3_case(
            st.case,
            sy.law or "dtvsc",
            sd,
            estimator=sy.estimator,
            allocation=sy.allocation,
            duration=st.duration,
            control_dt=sy.control_dt,
            gains=d.gains,
            omega_v=d.omega_v,
            surface_root=d.surface_root,
            omega_i=d.omega_i,
            setting=sy.setting,
            slow_loads=st.slow_loads,
            qp_solver=sy.qp_solver,
        )
    else:
        sea = sc.sea or SeaSection()
        names, data = _core.studies.run_fullscale_case(
            st.vessel,
            sy.law or "dtvsc",
            sd,
            duration=st.duration,
            hs=sea.hs,
            wind_speed=sea.wind_speed,
            current_speed=sea.current_speed,
            free_azimuths=sea.free_azimuths,
        )
    return {n: data[:, j] for j, n in enumerate(names)}


def _metrics(tr: dict[str, _F64], t_metrics: float) -> dict[str, float]:
    sel = tr["t"] >= t_metrics
    t = tr["t"][sel]
    out: dict[str, float] = {}
    errs = {}
    for c in ("north", "east", "psi"):
        e = tr[f"{c}_ref"][sel] - tr[c][sel]
        if c == "psi":
            e = np.angle(np.exp(1j * e))
        errs[c] = e
        out[f"ise_{c}"] = _core.sim.ise(t, e)
        out[f"final_error_{c}"] = float(e[-1])
    out["max_excursion"] = float(np.max(np.hypot(errs["north"], errs["east"])))
    return out


def check(sc: DpStudyScenario, seed: int | None, source: str) -> None:
    """``marine validate``: nothing beyond the validation of the file's sections and of the
    combination of its DP system choices (done by the model)."""


def run(sc: DpStudyScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """``marine run`` for a ``dp_study`` file: the trajectory table and the metrics."""
    tr = simulate(sc, seed)
    m = _metrics(tr, sc.study.t_metrics)
    out.mkdir(parents=True, exist_ok=True)
    p = out / "timeseries.parquet"
    sd = sc.study.seed if seed is None else seed
    pq.write_table(pa.table(tr).replace_schema_metadata({"seed": str(sd), "source": source}), p)
    md = out / "summary.md"
    sy = sc.system
    lines = [
        f"# {sc.title or 'DP study'}",
        "",
        f"{sc.study.vessel}, case {sc.study.case}, seed {sd}, {sc.study.duration:g} s: estimator "
        f"{sy.estimator or 'default'}, law {sy.law or 'dtvsc'}, allocation {sy.allocation or 'default'}, control "
        f"{'default' if sy.control_dt is None else f'{sy.control_dt:g} s'}. Errors set-point - LF pose "
        f"after {sc.study.t_metrics:g} s (heading in rad).",
        "",
        "| metric | value |",
        "|---|---|",
        *(f"| {k} | {v:.6g} |" for k, v in m.items()),
        "",
    ]
    md.write_text("\n".join(lines), encoding="utf-8")
    return RunResult(out, [p, md], m)


def run_batch(
    scenarios: Sequence[DpStudyScenario], seeds: Sequence[int], record: Sequence[bool], threads: int, decimate: int
) -> list[RunOutput]:
    """``marine sweep``: one core run per scenario with its seed; ``threads`` is unused (each run
    is one core call)."""
    outs = []
    for sc, seed, rec in zip(scenarios, seeds, record, strict=True):
        tr = simulate(sc, seed)
        series = {k: v[::decimate] for k, v in tr.items()} if rec else None
        outs.append(RunOutput(_metrics(tr, sc.study.t_metrics), series))
    return outs
