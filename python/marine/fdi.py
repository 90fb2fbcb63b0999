"""Fault diagnosis, isolation and reconfiguration for DP (thesis Sec 4.5; Rust core).

Chain of Fig 4.4: residual generators (:class:`ParityResidual`, eqs 4.55-4.58;
:class:`LuenbergerResidual`, eqs 4.59-4.61) -> :class:`Cusum` change detection (eq 4.62,
standard Page form) -> isolation (Table 4.4 via :func:`isolate_table`, and the directional test
:func:`isolate_directional` that also separates the two azimuth thrusters) -> reconfiguration
bank c0..c6 (:class:`Reconfigurator`, eq 4.63). :class:`FdiChain` runs residuals, CUSUMs and
isolation per sample in Rust.

Closed-loop fault campaign (issue 7 item 5): :func:`campaign` runs, in Rust and in parallel,
the 76.2 m supply vessel keeping station in a moderate sea under DTVSC + EKF with the FDI chain
and the reconfiguration bank, for every thruster x {loss, stall levels} x seeds plus fault-free
runs, with and without reconfiguration, and returns one DataFrame row per run;
:func:`campaign_run` returns the time history of one run; :func:`campaign_summary` aggregates per
thruster and fault kind. Choices (sea state, measurement, CUSUM design): rustdoc of
``marine_core::studies::fdi_campaign`` and DESIGN.md §4 "fdicamp".

Units: nu in m/s, m/s, rad/s; thrust u in N; parity residuals in N, N, N m; Luenberger residuals
in units of nu; sample time h in s; poles in rad/s. Thruster indices are zero-based (thesis
thruster i is index i - 1). Faults are additive (eq 4.8): ``tau = T_bar (u + f)``.
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np
import numpy.typing as npt

from marine import _core
from marine._core.fdi import (
    Cusum,
    CusumRun,
    CusumStep,
    FdiChain,
    FdiRun,
    LuenbergerResidual,
    ParityResidual,
    ReconfigAllocation,
    Reconfigurator,
    StructuralReport,
    ThrusterConfig,
    cusum_arl,
    cusum_threshold_for_arl,
    estimate_noise,
    psa_alarms,
    siegmund_arl,
    structural_analysis,
    supply_six_thrusters,
)
from marine._core.studies import CampaignOutcome, CampaignSpec, CampaignTable, EkfTuning, FdiDesign, SeaState
from marine.errors import ConfigError

if TYPE_CHECKING:
    import pandas as pd

F64 = npt.NDArray[np.float64]

__all__ = [
    "DESIGN_KEYS",
    "KIND_NAMES",
    "OUTCOME_FIELDS",
    "TABLE_COLUMNS",
    "CampaignOutcome",
    "CampaignSpec",
    "EkfTuning",
    "FdiDesign",
    "SeaState",
    "Cusum",
    "CusumRun",
    "CusumStep",
    "FdiChain",
    "FdiRun",
    "LuenbergerResidual",
    "ParityResidual",
    "ReconfigAllocation",
    "Reconfigurator",
    "StructuralReport",
    "ThrusterConfig",
    "campaign",
    "campaign_design",
    "campaign_run",
    "campaign_seed",
    "campaign_spec",
    "campaign_summary",
    "check_campaign",
    "cusum_arl",
    "cusum_threshold_for_arl",
    "default_threads",
    "design_cusum",
    "design_dict",
    "design_fdi_chain",
    "design_of",
    "estimate_noise",
    "isolate_directional",
    "isolate_table",
    "psa_alarms",
    "siegmund_arl",
    "spec_dict",
    "stall_value",
    "structural_analysis",
    "supply_mass_damping",
    "supply_six_thrusters",
    "table_4_4",
]


def supply_mass_damping() -> tuple[F64, F64]:
    """Mass M and linear damping D (3 x 3, SI) of the MSS supply vessel: the core's ``Vessel3.builtin("supply")``."""
    v = _core.vessel.Vessel3.builtin("supply")
    return v.M, v.D


def table_4_4() -> npt.NDArray[np.bool_]:
    """Table 4.4 as a (5, 6) bool array: rows PSA1, PSA2, PSA3, Leu1, Leu2; columns f1..f6."""
    return _core.fdi.table_4_4()


def isolate_table(alm: npt.ArrayLike) -> int | None:
    """Exact-match isolation with Table 4.4: zero-based fault index, or None (f5/f6, no match)."""
    a = [bool(x) for x in np.asarray(alm).reshape(-1)]
    return _core.fdi.isolate_table(a)


def isolate_directional(
    t_bar: npt.ArrayLike,
    r: npt.ArrayLike,
    candidates: list[int] | None = None,
    yaw_scale_m: float = 10.0,
    max_sine: float = 0.25,
) -> int | None:
    """Directional isolation of a single thruster fault from the parity residual ``r`` (N, N, N m).

    The residual of a fault on thruster i points along ``t_bar[:, i]`` (yaw row divided by
    ``yaw_scale_m``, m); the candidate with angle sine <= ``max_sine`` is returned when unique.
    """
    return _core.fdi.isolate_directional(
        np.ascontiguousarray(t_bar, dtype=np.float64),
        np.ascontiguousarray(r, dtype=np.float64),
        candidates,
        float(yaw_scale_m),
        float(max_sine),
    )


def design_cusum(
    fault_free: npt.ArrayLike,
    nu: float,
    arl0: float,
    direction: Literal["up", "down", "both"] = "both",
) -> Cusum:
    """CUSUM (eq 4.62) with mu0, sigma estimated from fault-free residual samples and h chosen for
    a mean time between false alarms of ``arl0`` samples (Siegmund's approximation).

    For ``direction="both"`` each side gets ARL0 ``2 * arl0`` so that the two-sided rate
    ``1/ARL0 = 1/ARL+ + 1/ARL-`` matches ``arl0``. ``nu`` is the expected change (residual units).
    """
    mu0, sigma = estimate_noise(np.ascontiguousarray(fault_free, dtype=np.float64).reshape(-1))
    side_arl = 2.0 * arl0 if direction == "both" else arl0
    h = cusum_threshold_for_arl(float(side_arl), sigma, float(nu))
    return Cusum(mu0, sigma, float(nu), h, direction)


def design_fdi_chain(
    M: npt.ArrayLike,  # noqa: N803
    D: npt.ArrayLike,  # noqa: N803
    t_bar: npt.ArrayLike,
    nu_fault_free: npt.ArrayLike,
    u_fault_free: npt.ArrayLike,
    *,
    h: float,
    f_min: float,
    a: float = 0.5,
    lam: npt.ArrayLike = (0.2, 0.2, 0.2),
    arl0: float = 1e7,
    window: int = 50,
    skip: int = 100,
    nu_cap_sigma: float = 6.0,
    yaw_scale_m: float = 10.0,
    max_sine: float = 0.25,
    leu_reading: Literal["normalised", "sign"] = "normalised",
) -> FdiChain:
    """Builds an :class:`FdiChain` whose CUSUMs are designed from a fault-free record.

    Parameters
    ----------
    M, D, t_bar : arrays (3, 3), (3, 3), (3, 6)
        Model of eq (4.55) (SI) and thruster configuration (N, N, N m per N).
    nu_fault_free, u_fault_free : arrays (n, 3), (n, 6)
        Fault-free measured velocities (m/s, m/s, rad/s) and commands (N) at sample time ``h`` (s).
    f_min : float
        Smallest thruster fault to detect (N). Expected change per parity residual j:
        ``nu_j = 0.5 min_i |T_bar[j, i]| f_min / a`` over the thrusters it sees; for the Luenberger
        yaw residual ``0.5 min_i |(M^-1 T_bar)[2, i]| f_min / lam[2]``; each capped at
        ``nu_cap_sigma`` standard deviations (a CUSUM with nu >> sigma is a one-sample test).
    a, lam : float, (3,) array
        Parity pole and Luenberger poles (rad/s).
    arl0 : float
        In-control ARL per CUSUM side (samples), thresholds by Siegmund's approximation.
    window, skip : int
        Isolation window (samples after the first alarm) and initial samples ignored when
        estimating mu0, sigma (filter start-up).
    leu_reading : "normalised" or "sign"
        Reading of Table 4.4's Leu1/Leu2 rows (docs/decisions/fdi.md): "sign" = up/down alarm of
        the yaw Luenberger residual as printed; "normalised" = the same relative to the direction
        of the PSA group's force alarm, so the table holds for faults of either sign.
    """
    m = np.ascontiguousarray(M, dtype=np.float64)
    d = np.ascontiguousarray(D, dtype=np.float64)
    t = np.ascontiguousarray(t_bar, dtype=np.float64)
    lam_a = np.ascontiguousarray(lam, dtype=np.float64)
    y = np.ascontiguousarray(nu_fault_free, dtype=np.float64)
    u = np.ascontiguousarray(u_fault_free, dtype=np.float64)
    r = ParityResidual(m, d, t, a, h).run(y, u)[skip:]
    rl = LuenbergerResidual(m, d, t, lam_a, h).run(y, u)[skip:, 2]
    steady = np.abs(t) * f_min / a
    rows = []
    for j in range(3):
        seen = steady[j][steady[j] > 1e-9 * steady.max()]
        mu0, sigma = estimate_noise(np.ascontiguousarray(r[:, j]))
        nu_j = min(0.5 * float(seen.min()), nu_cap_sigma * sigma)
        rows.append([mu0, sigma, nu_j, cusum_threshold_for_arl(arl0, sigma, nu_j)])
    yaw = np.abs(np.linalg.solve(m, t))[2] * f_min / lam_a[2]
    mu0, sigma = estimate_noise(np.ascontiguousarray(rl))
    nu_l = min(0.5 * float(yaw[yaw > 1e-9 * yaw.max()].min()), nu_cap_sigma * sigma)
    leu = np.array([mu0, sigma, nu_l, cusum_threshold_for_arl(arl0, sigma, nu_l)])
    return FdiChain(m, d, t, a, lam_a, h, np.array(rows), leu, window, yaw_scale_m, max_sine, leu_reading)


# ---- closed-loop fault campaign ---------------------------------------------------------------

#: Fault kind codes of the campaign table.
KIND_NAMES = {0: "none", 1: "loss", 2: "stall"}


def _threads(threads: int | None) -> int:
    if threads is not None:
        return int(threads)
    return max(1, int(os.environ.get("MARINE_THREADS", "2")))


def default_threads() -> int:
    """Rayon threads of a campaign (and of the reproduce sections): ``MARINE_THREADS`` or 2."""
    return _threads(None)


#: Columns of the campaign table, in order: the fields of ``_core.studies.CampaignTable``
#: (its ``FIELDS``, declared once in the binding).
TABLE_COLUMNS: tuple[str, ...] = tuple(CampaignTable.FIELDS)

#: Fields of a run's outcome (:func:`campaign_run`), a :class:`CampaignOutcome` (its ``FIELDS``).
OUTCOME_FIELDS: tuple[str, ...] = tuple(CampaignOutcome.FIELDS)

#: Keys of a design dict (:func:`campaign_design`) and the :class:`FdiDesign` argument of each.
DESIGN_KEYS = {
    "a": "a",
    "lambda": "lam",
    "h": "h",
    "psa": "psa",
    "leu": "leu",
    "window": "window",
    "yaw_scale_m": "yaw_scale_m",
    "max_sine": "max_sine",
    "leu_reading": "leu_reading",
}


def _fields(cls: type) -> tuple[str, ...]:
    """Keyword arguments of a campaign config class (its fields, in order)."""
    return tuple(inspect.signature(cls).parameters)


def _checked(name: str, d: object, accepted: Sequence[str]) -> dict[str, Any]:
    """``d`` as a dict of ``accepted`` keys; a :class:`marine.ConfigError` names ``name.<key>``."""
    if not isinstance(d, Mapping):
        raise ConfigError(f"{name}: expected a table (dict), got {d!r}")
    for k in d:
        if k not in accepted:
            raise ConfigError(f"{name}.{k}: expected one of {list(accepted)}, got unknown key")
    return dict(d)


def campaign_spec(spec: Mapping[str, Any] | CampaignSpec | None = None) -> CampaignSpec:
    """The typed spec (:class:`CampaignSpec`) of a spec dict.

    Parameters
    ----------
    spec : dict, CampaignSpec or None
        The keys of :func:`campaign` (SI units); a key left out or None takes the core's default
        (``CampaignSpec::default``), ``sea`` and ``ekf`` are dicts of the :class:`SeaState` and
        :class:`EkfTuning` fields (or those objects). A :class:`CampaignSpec` is returned as it
        is; None is ``CampaignSpec()``.

    Returns
    -------
    CampaignSpec
        Validated by the core.

    Raises
    ------
    marine.ConfigError
        An unknown key (naming ``campaign.<key>``, ``campaign.sea.<key>`` or ``campaign.ekf.<key>``
        and the accepted keys) or a bad value (naming the field, the value and what was expected).
    """
    if spec is None:
        return CampaignSpec()
    if isinstance(spec, CampaignSpec):
        return spec
    kw = _checked("campaign", spec, _fields(CampaignSpec))
    for key, cls in (("sea", SeaState), ("ekf", EkfTuning)):
        if isinstance(kw.get(key), Mapping):
            kw[key] = cls(**_checked(f"campaign.{key}", kw[key], _fields(cls)))
    return CampaignSpec(**kw)


def _plain(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else v


def spec_dict(spec: CampaignSpec) -> dict[str, Any]:
    """The spec dict of every field of ``spec`` (the inverse of :func:`campaign_spec`).

    Parameters
    ----------
    spec : CampaignSpec
        A typed spec.

    Returns
    -------
    dict
        Every key of :func:`campaign` with the spec's value (SI units): triples as lists, ``sea``
        and ``ekf`` as dicts of their fields.
    """
    d = {k: _plain(getattr(spec, k)) for k in _fields(CampaignSpec)}
    for key in ("sea", "ekf"):
        sub = d[key]
        d[key] = {k: _plain(getattr(sub, k)) for k in _fields(type(sub))}
    return d


def design_of(design: Mapping[str, Any] | FdiDesign) -> FdiDesign:
    """The :class:`FdiDesign` of a design dict.

    Parameters
    ----------
    design : dict or FdiDesign
        Every key of :data:`DESIGN_KEYS` (as :func:`campaign_design` returns it; ``lambda`` is the
        design's ``lam``); an :class:`FdiDesign` is returned as it is.

    Returns
    -------
    FdiDesign
        Validated by the core.

    Raises
    ------
    marine.ConfigError
        A missing or unknown key (naming ``design.<key>``) or a bad value (naming the field).
    """
    if isinstance(design, FdiDesign):
        return design
    d = _checked("design", design, list(DESIGN_KEYS))
    for k in DESIGN_KEYS:
        if k not in d:
            raise ConfigError(f"design.{k}: expected a key of campaign_design(), got missing")
    return FdiDesign(**{arg: d[k] for k, arg in DESIGN_KEYS.items()})


def design_dict(design: FdiDesign) -> dict[str, Any]:
    """The design dict of ``design``.

    Parameters
    ----------
    design : FdiDesign
        A CUSUM design.

    Returns
    -------
    dict
        Keys :data:`DESIGN_KEYS` (``lambda`` rad/s, ``psa`` 3 x [mu0, sigma, nu, h], ``leu`` as
        lists; ``a`` rad/s, ``h`` s, ``window`` samples, ``yaw_scale_m`` m, ``max_sine``,
        ``leu_reading``), the form :func:`campaign_design` returns.
    """
    d = {k: getattr(design, arg) for k, arg in DESIGN_KEYS.items()}
    d["lambda"] = list(d["lambda"])
    d["psa"] = [list(row) for row in d["psa"]]
    d["leu"] = list(d["leu"])
    return d


def check_campaign(spec: Mapping[str, Any] | CampaignSpec | None = None) -> None:
    """Validates a campaign ``spec`` (keys of :func:`campaign`) without running it; a
    :class:`marine.ConfigError` names the field."""
    campaign_spec(spec)


def campaign_seed(master: int, index: int) -> int:
    """Seed of run ``index``: SplitMix64 finaliser of ``master + (index + 1) * 0x9E3779B97F4A7C15``
    (the one seed rule, ``marine_core::parallel::run_seed``)."""
    return _core.parallel.run_seed(int(master), int(index))


def stall_value(thruster: int, fraction: float) -> float:
    """Stall thrust (N) of thruster ``thruster`` (zero-based) at ``fraction`` of its rating
    (``f u_max`` for ``f >= 0``, ``|f| u_min`` for ``f < 0``)."""
    return _core.studies.fdi_stall_value(int(thruster), float(fraction))


def campaign_design(
    spec: Mapping[str, Any] | CampaignSpec | None = None,
    threads: int | None = None,
    plant: _core.studies.FdiPlant | None = None,
) -> dict[str, Any]:
    """CUSUM design of the campaign from its fault-free calibration runs (of ``plant``, default
    the supply vessel: see :func:`campaign`).

    Returns a dict (:func:`design_dict` of the core's :class:`FdiDesign`): ``a`` (parity pole,
    rad/s), ``lambda`` (Luenberger poles, rad/s), ``h`` (s), ``psa`` (3 x [mu0, sigma, nu, h] for
    r_psa in N, N, N m), ``leu`` ([mu0, sigma, nu, h] of the yaw Luenberger residual, rad/s),
    ``window``, ``yaw_scale_m`` (m), ``max_sine``, ``leu_reading``.
    """
    return design_dict(_core.studies.fdi_campaign_design(campaign_spec(spec), _threads(threads), plant))


def _design(design: Mapping[str, Any] | FdiDesign | None) -> FdiDesign | None:
    return None if design is None else design_of(design)


def campaign(
    spec: Mapping[str, Any] | CampaignSpec | None = None,
    threads: int | None = None,
    design: Mapping[str, Any] | FdiDesign | None = None,
    plant: _core.studies.FdiPlant | None = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Runs the fault campaign in Rust (rayon over runs; bit-identical for any ``threads``).

    Parameters
    ----------
    spec : dict or CampaignSpec, optional
        Overrides of the defaults (:func:`campaign_spec`; unknown keys raise
        :class:`marine.ConfigError`): ``duration``,
        ``dt``, ``control_dt``, ``t_arm``, ``t_fault_min``, ``t_fault_max`` (s); ``thrusters``
        (zero-based indices); ``stall_fractions`` (fractions of the rating, default
        [-0.25, -0.1, 0.35]); ``n_seeds`` (per fault case), ``n_fault_free``, ``master_seed``;
        ``false_alarms_per_hour`` (design, 1/h), ``change_sigmas``, ``parity_pole`` (rad/s),
        ``window``, ``confirm`` (samples), ``law`` ("dtvsc" or "pid"), ``n_calibration``,
        ``velocity_noise`` (m/s, m/s, rad/s), ``k_p`` (1/s), ``pid_w_n`` (rad/s), ``track_time`` (s);
        ``leu_reading`` ("normalised", default, or "sign": how Table 4.4's Leu1/Leu2 rows are read
        from the yaw Luenberger residual, docs/decisions/fdi.md); ``sea`` (a dict: ``w0`` rad/s,
        ``wf_damping``, ``wf_std`` m, m, rad, ``bias_mean`` and ``bias_std`` N, N, N m,
        ``bias_time_constant`` s, ``current_speed`` m/s, ``current_direction`` rad) and ``ekf`` (a
        dict: ``wf_damping``, ``q_b`` and ``q_nu`` N^2/s, N^2/s, N^2 m^2/s, ``r_pos`` m,
        ``r_heading`` rad, ``p0_pose``, ``p0_bias_std`` N, N, N m); a key left out takes the
        core's default (the attributes of ``CampaignSpec()``).
    threads : int, optional
        Rayon threads (default ``MARINE_THREADS`` or 2).
    design : dict or FdiDesign, optional
        CUSUM design from :func:`campaign_design` (default: designed from the spec).
    plant : marine._core.studies.FdiPlant, optional
        Another vessel with six fixed-direction thrusters in the pairs of eq (4.7) (default: the
        supply vessel of Table 4.1; the sea and EKF tuning are the spec's ``sea`` and ``ekf``), e.g.
        an imported hydrodynamic database (:func:`marine.hydro.fdi.fdi_plant`).

    Returns
    -------
    (DataFrame, dict)
        One row per run: ``run``, ``seed``, ``thruster`` (-1 = fault-free), ``kind``
        ("none"/"loss"/"stall"), ``stall_value`` (N), ``t_fault`` (s), ``detected``,
        ``detection_delay`` (s; NaN: not detected), ``isolated`` (directional isolator, index, -1 = none),
        ``table_isolated`` (Table 4.4 logic in the design's Leu reading, scored at the end of the
        chain's own window in the run with c0 kept), ``table_isolated_sign`` /
        ``table_isolated_normalised`` (each reading), ``table_alm_sign`` / ``table_alm_normalised``
        (the decided alarm vector as bits PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2),
        ``isolated_correct``, ``false_alarms``, ``stall_estimate`` (N), ``max_pos_before`` (m),
        ``max_pos_reconf``, ``max_psi_reconf`` (m, rad; with reconfiguration),
        ``max_pos_noreconf``, ``max_psi_noreconf`` (c0 kept), ``monitored`` (false-alarm exposure,
        s: armed time before the onset, or after arming for fault-free runs); and the design
        (:func:`campaign_design`'s dict).
    """
    import pandas as pd

    table, des = _core.studies.fdi_campaign(campaign_spec(spec), _threads(threads), _design(design), plant)
    df = pd.DataFrame({c: getattr(table, c) for c in TABLE_COLUMNS})
    df["kind"] = df["kind"].map(KIND_NAMES)
    df["isolated_correct"] = (df["thruster"] >= 0) & (df["isolated"] == df["thruster"])
    return df, design_dict(des)


def campaign_run(
    seed: int,
    thruster: int | None = None,
    stall: float | None = None,
    *,
    reconfigure: bool = True,
    spec: Mapping[str, Any] | CampaignSpec | None = None,
    design: Mapping[str, Any] | FdiDesign | None = None,
    plant: _core.studies.FdiPlant | None = None,
) -> tuple[pd.DataFrame, CampaignOutcome]:
    """One campaign run: time history (one row per control sample) and its outcome (on
    ``plant``, default the supply vessel: see :func:`campaign`).

    ``thruster=None`` is fault-free; ``stall=None`` a complete loss, else the stall thrust (N,
    within the thruster's limits). Columns: the engine's channels (``t``, ``north``, ``east``,
    ``psi``, thrusts ``f_*``, ...) and the controller's ``ctrl_r_psa_x/y/n``, ``ctrl_g_pos_*``,
    ``ctrl_g_neg_*``, ``ctrl_g_leu_up/down`` (CUSUM statistics **before** the reset that follows an
    alarm, so the alarm sample shows the threshold crossing), ``ctrl_detected``, ``ctrl_t_detect``,
    ``ctrl_isolated``, ...

    Parameters
    ----------
    seed : int
        Seed of the run (noise, sea, fault onset).
    thruster : int, optional
        Faulty thruster (zero-based); None: fault-free.
    stall : float, optional
        Stall thrust (N); None: a complete loss.
    reconfigure : bool
        Switch to the reconfiguration law on isolation (False: c0 kept).
    spec, design, plant
        As for :func:`campaign`.

    Returns
    -------
    (DataFrame, CampaignOutcome)
        The time history and the run's outcome (fields :data:`OUTCOME_FIELDS`: ``t_fault`` s,
        ``detected``, ``detection_delay`` s (NaN when nothing was detected after the onset),
        ``isolated`` (-1 = none), ..., ``max_pos`` m, ``max_psi`` rad).
    """
    import pandas as pd

    cols, out = _core.studies.fdi_campaign_run(
        int(seed), thruster, stall, reconfigure, campaign_spec(spec), _design(design), plant
    )
    return pd.DataFrame(cols), out


def campaign_summary(df: pd.DataFrame) -> pd.DataFrame:
    """Per thruster (1-based, thesis numbering) and fault (loss / stall value) of a campaign table:
    runs, detection rate, median and max detection delay (s), isolation rate, Table 4.4
    isolation rate (design's Leu reading; ``table_4_4_sign_rate`` / ``table_4_4_normalised_rate``
    for each reading), false alarms per hour (over the monitored time), max position excursion with
    and without reconfiguration (m), max heading excursion with reconfiguration (deg)."""
    import pandas as pd

    rows = []
    faulty = df[df["thruster"] >= 0]
    for key, g in faulty.groupby(["thruster", "kind", faulty["stall_value"].fillna(0.0)], sort=True):
        thr, kind, stall = cast("tuple[int, str, float]", key)
        hours = float(g["monitored"].sum()) / 3600.0
        rows.append(
            {
                "thruster": int(thr) + 1,
                "fault": "loss" if kind == "loss" else f"stall {stall / 1e3:.1f} kN",
                "runs": len(g),
                "detection_rate": float(g["detected"].mean()),
                "delay_median_s": float(g["detection_delay"].median()),
                "delay_max_s": float(g["detection_delay"].max()),
                "isolation_rate": float(g["isolated_correct"].mean()),
                "table_4_4_rate": float((g["table_isolated"] == g["thruster"]).mean()),
                "table_4_4_sign_rate": float((g["table_isolated_sign"] == g["thruster"]).mean()),
                "table_4_4_normalised_rate": float((g["table_isolated_normalised"] == g["thruster"]).mean()),
                "false_alarms_per_h": float(g["false_alarms"].sum()) / hours if hours > 0 else float("nan"),
                "max_pos_reconf_m": float(g["max_pos_reconf"].max()),
                "max_pos_noreconf_m": float(g["max_pos_noreconf"].max()),
                "max_psi_reconf_deg": float(np.degrees(g["max_psi_reconf"].max())),
            }
        )
    free = df[df["thruster"] < 0]
    if len(free):
        hours = float(free["monitored"].sum()) / 3600.0
        rows.append(
            {
                "thruster": 0,
                "fault": "none",
                "runs": len(free),
                "detection_rate": float("nan"),
                "delay_median_s": float("nan"),
                "delay_max_s": float("nan"),
                "isolation_rate": float("nan"),
                "table_4_4_rate": float("nan"),
                "table_4_4_sign_rate": float("nan"),
                "table_4_4_normalised_rate": float("nan"),
                "false_alarms_per_h": float(free["false_alarms"].sum()) / hours,
                "max_pos_reconf_m": float(free["max_pos_reconf"].max()),
                "max_pos_noreconf_m": float(free["max_pos_noreconf"].max()),
                "max_psi_reconf_deg": float(np.degrees(free["max_psi_reconf"].max())),
            }
        )
    return pd.DataFrame(rows)
