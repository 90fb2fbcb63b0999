"""Thesis Sec 4.5 / issue 7: closed-loop fault campaign of the fault-tolerant DP system.

The 76.2 m supply vessel with the six thrusters of Table 4.1 keeps station in a moderate sea
(Hs 2.5 m WF motion on the measurements, wind + wave-drift bias, 0.5 m/s current) under
DTVSC + EKF; the FDI chain (parity and Luenberger residuals, CUSUM, directional and Table 4.4
isolation) watches it and the bank c0..c6 (eq 4.63) takes over after isolation. For every
thruster: complete loss and stall at -25 %, -10 % and +35 % of its rating, injected at a seeded
random time in [200, 350] s of a 600 s run, simulated with and without reconfiguration; plus
fault-free runs for the false-alarm rate. The time-history figure redraws one campaign case
(thruster 2 stalled at +35 % of its rating, the first seed of that case). Everything per step runs
in Rust (``marine.fdi.campaign``).

The thesis' Table 4.4 logic is scored on the chain's own full isolation window (60 samples after
the first alarm) in the run with c0 kept, in both readings of its Leu1/Leu2 rows
(docs/decisions/fdi.md, ambiguity §8 #21); the false-alarm rate is reported beside the design
value with its cause measured on the fault-free residuals (autocorrelation, ARL at lowered
thresholds).

The campaign is the bundled scenario ``fdi_campaign`` (kind ``fdi_campaign``,
:mod:`marine.fdi_runner`): every number of the report comes from that file.

Environment variables: ``MARINE_FDI_SEEDS`` (seeds per fault case instead of the file's
``faults.n_seeds``, with ``max(seeds, 2)`` fault-free runs; 1 gives a quick report),
``MARINE_THREADS`` (rayon threads, default 2).
"""

from __future__ import annotations

import os
import time
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import pandas as pd

from marine import fdi, fdi_runner
from marine.config import load_toml, resolve_scenario
from marine.reproduce.report import Report

if TYPE_CHECKING:
    import numpy.typing as npt

SECTION = "fdi"
TITLE = "Fault-tolerant DP: closed-loop FDI and reconfiguration campaign (Sec 4.5, Tables 4.3-4.4, Figs 4.4-4.6)"

#: Stated bound (DESIGN.md §4 fdicamp) for correctly isolated single failures, m.
POSITION_BOUND_M = 10.0

#: The bundled scenario of the campaign.
SCENARIO = "fdi_campaign"


def campaign_spec() -> dict[str, Any]:
    """The campaign of the report: the bundled scenario's spec (``MARINE_FDI_SEEDS``, when set,
    replaces its seeds per case and fault-free runs)."""
    sc = fdi_runner.validate_scenario(load_toml(resolve_scenario(SCENARIO)))
    spec = fdi_runner.campaign_spec(sc)
    env = os.environ.get("MARINE_FDI_SEEDS")
    if env is not None:
        seeds = max(1, int(env))
        spec.update(n_seeds=seeds, n_fault_free=max(seeds, 2))
    return spec


#: Design false-alarm rate of the campaign's CUSUMs (1/h), the bundled scenario's.
DESIGN_FA_PER_H = float(campaign_spec()["false_alarms_per_hour"])

#: Issue 17 §4 target: share of single faults on thrusters 1-4 isolated by the Table 4.4 logic.
TABLE_4_4_TARGET = 0.95

#: Thruster (zero-based) and stall fraction of the case drawn in the time-history figure.
FIGURE_CASE = (1, 0.35)

#: Bartlett lag windows (samples) at which the long-run sigma of the residuals is evaluated.
LONG_RUN_LAGS = (0, 2, 10, 40, 120)

#: Fractions of the designed threshold at which the actual false-alarm ARL is counted.
THRESHOLD_FRACTIONS = (0.2, 0.3, 0.4, 0.5)

ALARM_NAMES = ("PSA1", "PSA2", "PSA3", "Leu1", "Leu2")

#: Thruster channel names of the campaign trajectories (thesis numbering 1-6).
THRUSTER_NAMES = ("port_main", "starboard_main", "bow_tunnel", "aft_tunnel", "bow_azimuth", "aft_azimuth")

#: Seconds before the onset over which the pre-fault thrust and residual means are taken.
PRE_FAULT_S = 30.0


def failure_category(bits: int) -> str:
    """Why a decided Table 4.4 alarm vector (bits ``PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2``) is not
    its thruster's column: ``no PSA group`` (the parity alarms form no Table 4.3 pattern), ``both Leu``,
    ``no Leu`` or ``partner`` (one Leu row, the pair partner's)."""
    psa, leu = bits & 7, (bits >> 3) & 3
    if psa not in (1, 2, 4):
        return "no PSA group"
    return {3: "both Leu", 0: "no Leu"}.get(leu, "partner")


def failure_evidence(df: pd.DataFrame, design: dict[str, Any], only_failed: bool = False) -> pd.DataFrame:
    """Measured evidence for the runs on thrusters 1-4 (``isolated``: whether Table 4.4, normalised
    reading, isolates the run; ``only_failed``: the others only), from the same run with c0 kept: the
    faulty thruster's actual thrust before the onset (mean over :data:`PRE_FAULT_S`), the fault's effect
    ``v - u`` in the chain's window (``v`` = 0 for a loss, the stall thrust otherwise; ``u`` the
    command): its mean and the share of the window in which it has the other sign, and the change of
    each residual's mean from before the onset to the window, in units of its designed sigma (the
    CUSUMs are designed for a change of nu / sigma)."""
    f14 = df[df["thruster"].between(0, 3)]
    if only_failed:
        f14 = f14[f14["table_isolated_normalised"] != f14["thruster"]]
    h = float(design["h"])
    rows = []
    for _, row in f14.iterrows():
        thr = int(row["thruster"])
        stall = None if row["kind"] == "loss" else float(row["stall_value"])
        tr, out = fdi.campaign_run(
            int(row["seed"]), thruster=thr, stall=stall, reconfigure=False, spec=campaign_spec(), design=design
        )
        t = tr["t"].to_numpy()
        t_alarm = float(out.t_fault) + float(out.detection_delay)
        pre = (t >= float(out.t_fault) - PRE_FAULT_S) & (t < float(out.t_fault))
        win = (t >= t_alarm) & (t < t_alarm + int(design["window"]) * h)
        name = THRUSTER_NAMES[thr]
        effect = (0.0 if stall is None else stall) - tr[f"f_cmd_{name}"].to_numpy()[win]
        shift = {}
        for j, c in enumerate(("x", "y", "n")):
            r = tr[f"ctrl_r_psa_{c}"].to_numpy()
            shift[f"shift_r{j + 1}"] = (float(np.mean(r[win])) - float(np.mean(r[pre]))) / float(design["psa"][j][1])
        r = tr["ctrl_r_lue_r"].to_numpy()
        shift["shift_leu"] = (float(np.mean(r[win])) - float(np.mean(r[pre]))) / float(design["leu"][1])
        rows.append(
            {
                "thruster": thr,
                "kind": row["kind"],
                "stall_value": row["stall_value"],
                "category": failure_category(int(row["table_alm_normalised"])),
                "f_pre": float(np.mean(tr[f"f_{name}"].to_numpy()[pre])),
                "isolated": bool(row["table_isolated_normalised"] == row["thruster"]),
                "effect_mean": float(np.mean(effect)),
                "effect_other_sign": float(np.mean(np.sign(effect) == -np.sign(np.mean(effect)))),
                **shift,
            }
        )
    return pd.DataFrame(rows)


def _class_label(kind: str, stall: float) -> str:
    return "loss" if kind == "loss" else f"stall {stall / 1e3:+.1f} kN"


def alarm_text(bits: int) -> str:
    """The alarm vector coded as ``PSA1 + 2 PSA2 + 4 PSA3 + 8 Leu1 + 16 Leu2`` as text."""
    if bits < 0:
        return "no decision"
    on = [n for j, n in enumerate(ALARM_NAMES) if bits >> j & 1]
    return "+".join(on) if on else "none"


def table_4_4_failures(df: pd.DataFrame) -> dict[str, int]:
    """Runs on thrusters 1-4 not isolated by Table 4.4 (normalised reading), by decided alarm vector:
    no PSA group (the parity alarms do not form a Table 4.3 pattern in the window), both Leu rows,
    no Leu row, partner (a single Leu row of the other thruster)."""
    f14 = df[df["thruster"].between(0, 3)]
    bad = f14[f14["table_isolated_normalised"] != f14["thruster"]]
    cats = [failure_category(int(b)) for b in bad["table_alm_normalised"]]
    return {
        "runs": len(f14),
        "failed": len(bad),
        **{c.replace(" ", "_").lower(): cats.count(c) for c in ("no PSA group", "both Leu", "no Leu", "partner")},
        "main_losses": int(np.count_nonzero((bad["thruster"] <= 1) & (bad["kind"] == "loss"))),
        "tunnels": int(np.count_nonzero(bad["thruster"].between(2, 3))),
    }


def table_4_4_rates(df: pd.DataFrame) -> dict[str, float]:
    """Share of faults on thrusters 1-4 isolated by Table 4.4 in each Leu reading, and on 5-6."""
    f14 = df[df["thruster"].between(0, 3)]
    f56 = df[df["thruster"].between(4, 5)]
    return {
        "normalised": float((f14["table_isolated_normalised"] == f14["thruster"]).mean()),
        "sign": float((f14["table_isolated_sign"] == f14["thruster"]).mean()),
        "azimuths": float((f56["table_isolated_normalised"] == f56["thruster"]).mean()),
    }


def long_run_sigma(x: npt.NDArray[np.float64], lags: int) -> float:
    """Bartlett long-run standard deviation of the records ``x`` (runs, samples), already centred."""
    n = x.shape[1]
    g = [float(np.mean(x[:, k:] * x[:, : n - k])) for k in range(lags + 1)]
    v = g[0] + 2.0 * sum((1.0 - k / (lags + 1.0)) * g[k] for k in range(1, lags + 1))
    return float(np.sqrt(max(v, 0.0)))


def predicted_rate_per_h(design: dict[str, Any], sigma_lr: list[float], h_scale: float = 1.0) -> float:
    """False alarms per hour of the three two-sided parity CUSUMs from Siegmund's ARL with the
    residuals' long-run sigmas (diffusion approximation of ``fdi_campaign::threshold_long_run``)."""
    rate = 0.0
    for j in range(3):
        _, sigma, nu, h = design["psa"][j]
        s = sigma_lr[j]
        arl_one = fdi.siegmund_arl(-nu / (2 * s), h_scale * h * sigma**2 / (nu * s))
        rate += 2.0 / arl_one * 3600.0 / design["h"]
    return rate


def _summary_table(report: Report, s: pd.DataFrame) -> None:
    header = [
        "thruster",
        "fault",
        "runs",
        "detected",
        "delay median [s]",
        "delay max [s]",
        "isolated (dir.)",
        "isolated (Table 4.4)",
        "false alarms [1/h]",
        "max pos. reconf [m]",
        "max pos. c0 kept [m]",
        "max heading reconf [deg]",
    ]
    rows = []
    for _, r in s.iterrows():
        rows.append(
            [
                int(r["thruster"]) if r["thruster"] > 0 else "none",
                r["fault"],
                int(r["runs"]),
                "-" if np.isnan(r["detection_rate"]) else f"{r['detection_rate']:.2f}",
                "-" if np.isnan(r["delay_median_s"]) else f"{r['delay_median_s']:.1f}",
                "-" if np.isnan(r["delay_max_s"]) else f"{r['delay_max_s']:.1f}",
                "-" if np.isnan(r["isolation_rate"]) else f"{r['isolation_rate']:.2f}",
                "-" if np.isnan(r["table_4_4_rate"]) else f"{r['table_4_4_rate']:.2f}",
                f"{r['false_alarms_per_h']:.2f}",
                f"{r['max_pos_reconf_m']:.2f}",
                f"{r['max_pos_noreconf_m']:.2f}",
                f"{r['max_psi_reconf_deg']:.1f}",
            ]
        )
    report.table(header, rows, caption="Campaign per thruster (thesis numbering) and fault")


def figure_case(df: pd.DataFrame) -> pd.Series:
    """The campaign row drawn in the time-history figure: the first seed of :data:`FIGURE_CASE`."""
    thr, frac = FIGURE_CASE
    stall = fdi.stall_value(thr, frac)
    rows = df[(df["thruster"] == thr) & (df["kind"] == "stall") & np.isclose(df["stall_value"], stall)]
    return rows.iloc[0]


def figure_run(df: pd.DataFrame, design: dict[str, Any]) -> tuple[pd.DataFrame, fdi.CampaignOutcome, pd.Series]:
    """Time history (with reconfiguration) of the figure's campaign case, its outcome and its row."""
    row = figure_case(df)
    tr, out = fdi.campaign_run(
        int(row["seed"]),
        thruster=int(row["thruster"]),
        stall=float(row["stall_value"]),
        spec=campaign_spec(),
        design=design,
    )
    return tr, out, row


def _history_figure(report: Report, df: pd.DataFrame, design: dict[str, Any]) -> None:
    import matplotlib.pyplot as plt

    with_r, out, row = figure_run(df, design)
    without, _ = fdi.campaign_run(
        int(row["seed"]),
        thruster=int(row["thruster"]),
        stall=float(row["stall_value"]),
        reconfigure=False,
        spec=campaign_spec(),
        design=design,
    )
    t = with_r["t"].to_numpy()
    t_alarm = out.t_fault + out.detection_delay
    fig, ax = plt.subplots(4, 1, figsize=(10, 11), sharex=True)
    for c, lab, sc in (("x", "r_psa,1 [kN s]", 1e-3), ("y", "r_psa,2 [kN s]", 1e-3), ("n", "r_psa,3 [MN m s]", 1e-6)):
        ax[0].plot(t, with_r[f"ctrl_r_psa_{c}"] * sc, label=lab, lw=0.8)
    ax[0].set_ylabel("parity residual")
    ax[0].legend(fontsize=8)
    peak = 1.0
    # the CUSUMs are held at 0 before arming (reset every sample): not drawn there
    armed = np.where(with_r["ctrl_armed"].to_numpy() > 0.5, 1.0, np.nan)
    for j, c in enumerate(("x", "y", "n")):
        h = design["psa"][j][3]
        g = armed * np.maximum(with_r[f"ctrl_g_pos_{c}"].to_numpy(), with_r[f"ctrl_g_neg_{c}"].to_numpy()) / h
        peak = max(peak, float(np.nanmax(g[(t >= t_alarm - 30) & (t <= t_alarm + 30)])))
        ax[1].plot(t, g, label=f"max(g+, g-) r_psa,{j + 1} / h (before reset)")
    g_leu = armed * np.maximum(with_r["ctrl_g_leu_up"].to_numpy(), with_r["ctrl_g_leu_down"].to_numpy())
    g_leu /= design["leu"][3]
    ax[1].plot(t, g_leu, "k:", lw=0.8, label="max(g+, g-) r_Lue,3 / h")
    ax[1].axhline(1.0, color="k", ls="--", label="threshold")
    ax[1].axvline(t_alarm, color="m", lw=0.8, label=f"first alarm {t_alarm:.1f} s")
    ax[1].set_ylabel("CUSUM / threshold")
    ax[1].set_ylim(0, 1.15 * peak)
    ax[1].legend(fontsize=7, loc="upper left")
    for tr, lab in ((with_r, "with reconfiguration"), (without, "c0 kept")):
        ax[2].plot(t, np.hypot(tr["north"], tr["east"]), label=lab)
        ax[3].plot(t, np.degrees(tr["psi"]), label=lab)
    ax[2].set_ylabel("distance from set-point [m]")
    ax[3].set_ylabel("heading [deg]")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.axvline(out.t_fault, color="r", lw=0.8)
        a.grid(True)
    ax[2].legend()
    thr, frac = FIGURE_CASE
    report.figure(
        fig,
        "fdi_time_history",
        f"Campaign case: thruster {thr + 1} (starboard main propeller) stalled at +{100 * frac:.0f} % of its rating "
        f"({row['stall_value'] / 1e3:.0f} kN) at t = {out.t_fault:.1f} s "
        f"(run {int(row['run'])}, seed {int(row['seed'])}): "
        f"residuals, CUSUM statistics before reset / threshold (the crossing at the first alarm is drawn), excursion "
        f"with and without reconfiguration; detected after {out.detection_delay:.1f} s, isolated thruster "
        f"{out.isolated + 1} (campaign row: delay {row['detection_delay']:.1f} s, "
        f"isolated {int(row['isolated']) + 1})",
    )


def _boxplot(report: Report, df: pd.DataFrame) -> None:
    import matplotlib.pyplot as plt

    faulty = df[df["thruster"] >= 0]
    fig, ax = plt.subplots(figsize=(10, 4.5))
    data, pos, colors = [], [], []
    for i in range(6):
        g = faulty[faulty["thruster"] == i]
        data += [g["max_pos_reconf"].to_numpy(), g["max_pos_noreconf"].to_numpy()]
        pos += [3 * i + 1, 3 * i + 2]
        colors += ["tab:blue", "tab:orange"]
    bp = ax.boxplot(data, positions=pos, widths=0.8, patch_artist=True)
    for patch, c in zip(bp["boxes"], colors, strict=True):
        patch.set_facecolor(c)
    ax.set_xticks([3 * i + 1.5 for i in range(6)], [f"thruster {i + 1}" for i in range(6)])
    ax.axhline(POSITION_BOUND_M, color="k", ls="--", lw=0.8)
    ax.set_ylabel("max distance after the fault [m]")
    ax.grid(True, axis="y")
    ax.legend([bp["boxes"][0], bp["boxes"][1]], ["with reconfiguration", "c0 kept"])
    report.figure(
        fig, "fdi_excursion_boxplot", "Max position excursion after the fault per thruster (all faults, seeds)"
    )


def _law_row(name: str, df: pd.DataFrame) -> list[Any]:
    faulty = df[df["thruster"] >= 0]
    free = df[df["thruster"] < 0]
    fa = float(df["false_alarms"].sum()) / (float(df["monitored"].sum()) / 3600.0)
    return [
        name,
        f"{100 * faulty['detected'].mean():.1f} %",
        f"{100 * faulty['isolated_correct'].mean():.1f} %",
        f"{faulty['detection_delay'].median():.1f}",
        f"{faulty['max_pos_reconf'].max():.2f}",
        f"{faulty['max_pos_noreconf'].max():.2f}",
        f"{np.degrees(faulty['max_psi_reconf'].max()):.1f}",
        f"{free['max_pos_reconf'].max():.2f}",
        f"{fa:.2f}",
    ]


def _law_comparison(report: Report, df: pd.DataFrame, spec: dict[str, Any]) -> None:
    pid, _ = fdi.campaign({**spec, "law": "pid"})
    report.heading("DTVSC vs PID (same faults, seeds and FDI)")
    report.table(
        [
            "law",
            "detected",
            "isolated",
            "delay median [s]",
            "max pos. reconf [m]",
            "max pos. c0 kept [m]",
            "max heading reconf [deg]",
            "fault-free max pos. [m]",
            "false alarms [1/h]",
        ],
        [_law_row("DTVSC (default)", df), _law_row("PID (w_n 0.06 rad/s)", pid)],
        caption="The DTVSC needs a slow position gain (K_p = 0.03 1/s) at full scale; see DESIGN.md §4 fdicamp",
    )


def _table_4_4_section(report: Report, df: pd.DataFrame, design: dict[str, Any]) -> dict[str, Any]:
    """Table 4.4 per fault class in both Leu readings, and what the failures look like."""
    faulty = df[df["thruster"] >= 0]
    rows = []
    for key, g in faulty.groupby(["thruster", "kind", faulty["stall_value"].fillna(0.0)], sort=True):
        thr, kind, stall = cast("tuple[int, str, float]", key)
        wrong = g[g["table_isolated_normalised"] != g["thruster"]]
        counts = wrong.groupby(["table_alm_normalised", "table_isolated_normalised"]).size()
        parts = []
        for k2, n in counts.items():
            b, t = cast("tuple[int, int]", k2)
            parts.append(f"{n}x {alarm_text(int(b))} -> {'none' if int(t) < 0 else f'thruster {int(t) + 1}'}")
        why = ", ".join(parts)
        rows.append(
            [
                int(thr) + 1,
                _class_label(kind, stall),
                len(g),
                f"{100 * (g['table_isolated_normalised'] == g['thruster']).mean():.0f} %",
                f"{100 * (g['table_isolated_sign'] == g['thruster']).mean():.0f} %",
                f"{100 * (g['table_isolated_sign'] == (g['thruster'] ^ 1)).mean():.0f} %",
                f"{100 * (g['isolated'] == g['thruster']).mean():.0f} %",
                why or "-",
            ]
        )
    report.heading("Table 4.4 in the closed loop")
    report.text(
        "Each isolator is scored on its own window: the directional isolator at its confirmed decision "
        "(10 consecutive samples, it drives the reconfiguration), the Table 4.4 logic at the end of the "
        "chain's 60-sample (30 s) window in the run with c0 kept, so that no decision changes the loop "
        "before the table's alarms are complete. *Sign* reads Leu1/Leu2 as the up/down alarm of the yaw "
        "Luenberger residual as printed; *normalised* reads them relative to the direction of the PSA "
        "group's force alarm, so that a fault of either sign gives its thruster's column "
        "(docs/decisions/fdi.md). The last column lists the decided alarm vectors of the runs the "
        "normalised reading does not isolate."
    )
    report.table(
        [
            "thruster",
            "fault",
            "runs",
            "Table 4.4 (normalised)",
            "Table 4.4 (sign)",
            "sign reading -> partner",
            "directional",
            "not isolated by Table 4.4 (normalised): alarm vector -> decision",
        ],
        rows,
        caption="Isolation per fault class (thesis numbering)",
    )
    fails = table_4_4_failures(faulty)
    ev = failure_evidence(faulty, design)
    nu_sigma = [float(design["psa"][j][2] / design["psa"][j][1]) for j in range(3)]
    nu_leu = float(design["leu"][2] / design["leu"][1])
    ev_rows = []
    summary = []

    def med(g: pd.DataFrame, k: str, scale: float = 1.0) -> str:
        return "-" if g.empty else f"{float(np.median(np.abs(g[k]))) / scale:.2f}"

    for key, g in ev.groupby(["thruster", "kind", ev["stall_value"].fillna(0.0)], sort=True):
        thr, kind, stall = cast("tuple[int, str, float]", key)
        bad, ok = g[~g["isolated"]], g[g["isolated"]]
        if bad.empty:
            continue
        cat_text = ", ".join(f"{n} {c}" for c, n in bad["category"].value_counts().items())
        pair = {
            k: f"{med(bad, k, sc)} / {med(ok, k, sc)}"
            for k, sc in (
                ("f_pre", 1e3),
                ("shift_r1", 1.0),
                ("shift_r3", 1.0),
                ("shift_leu", 1.0),
                ("effect_mean", 1e3),
                ("effect_other_sign", 0.01),
            )
        }
        ev_rows.append([int(thr) + 1, _class_label(kind, stall), f"{len(bad)} of {len(g)}", cat_text, *pair.values()])
        summary.append(
            f"thruster {int(thr) + 1} {_class_label(kind, stall)}: {len(bad)} of {len(g)} ({cat_text}; failed / "
            f"isolated runs: shift of r_psa,1 {pair['shift_r1']}, r_psa,3 {pair['shift_r3']}, r_Lue "
            f"{pair['shift_leu']} sigma against the designed {nu_sigma[2]:.1f} / {nu_leu:.1f}; |v - u| "
            f"{pair['effect_mean']} kN, of the other sign {pair['effect_other_sign']} % of the window)"
        )
    if ev_rows:
        report.table(
            [
                "thruster",
                "fault",
                "not isolated",
                "why (decided alarm vector)",
                "|thrust| before onset [kN]",
                "|shift r_psa,1| / sigma",
                "|shift r_psa,3| / sigma",
                "|shift r_Lue| / sigma",
                "|mean v - u| in the window [kN]",
                "v - u of the other sign [% of the window]",
            ],
            ev_rows,
            caption="Measured evidence per fault class with runs that Table 4.4 (normalised) does not isolate, from "
            "the same runs with c0 kept; each cell: median over the failed / the isolated runs of the class. Shift "
            f"= mean in the chain's window minus mean over the {PRE_FAULT_S:g} s before the onset, in units of the "
            f"designed sigma; the CUSUMs are designed for a change of nu = "
            f"{', '.join(f'{v:.1f}' for v in nu_sigma)} sigma (r_psa,1-3) and {nu_leu:.1f} sigma (r_Lue). v - u is "
            "the fault's effect on the thrust (v = 0 for a loss, the stall thrust otherwise; u the command)",
        )
    report.text(
        f"Of {fails['runs']} faults on thrusters 1-4, {fails['failed']} are not isolated by Table 4.4 (normalised): "
        f"{fails['no_psa_group']} without a Table 4.3 parity pattern in the window, {fails['both_leu']} with both "
        f"Leu rows, {fails['no_leu']} without a Leu row, {fails['partner']} pointing at the partner; "
        f"{fails['main_losses']} of them are main-propeller losses and {fails['tunnels']} tunnel faults. By class "
        "(medians, failed / isolated runs, table above): "
        + ("; ".join(summary) if summary else "none")
        + ". Reading: a main-propeller loss moves r_psa,1 but r_psa,3 by well under the designed change, so a1 "
        "alarms without a3 and the PSA1 pattern (a1 & a3) is incomplete in the 30 s window; in the tunnel "
        "classes the DTVSC command chatters, so the fault's effect v - u spends part of the window with the "
        "other sign, more in the failed runs than in the isolated ones, and with a smaller mean, so the yaw "
        "CUSUM alarms both ways (both Leu rows) or the wrong way (partner). The directional isolator (running "
        "mean of the residual direction) isolates these runs."
    )
    rates_out: dict[str, Any] = dict(table_4_4_rates(faulty)) | {f"fail_{k}": float(v) for k, v in fails.items()}
    rates_out["summary"] = "; ".join(summary)
    f14 = faulty[faulty["thruster"].between(0, 3)]
    partner = f14[f14["table_isolated_sign"] == (f14["thruster"] ^ 1)]
    sign_parts = []
    for key, g in partner.groupby(["thruster", "kind", partner["stall_value"].fillna(0.0)], sort=True):
        thr, kind, stall = cast("tuple[int, str, float]", key)
        sign_parts.append(f"thruster {int(thr) + 1} {_class_label(kind, stall)} {len(g)}")
    rates_out["sign_partner"] = len(partner)
    rates_out["sign_summary"] = ", ".join(sign_parts) if sign_parts else "none"
    return rates_out


def _false_alarm_section(report: Report, df: pd.DataFrame, design: dict[str, Any]) -> tuple[float, float]:
    """Measured false-alarm rate beside the design and its cause, measured on fault-free residuals."""
    hours = float(df["monitored"].sum()) / 3600.0
    n_fa = int(df["false_alarms"].sum())
    fa_rate = n_fa / hours
    from scipy import stats

    lo = stats.chi2.ppf(0.025, 2 * n_fa) / 2 / hours if n_fa > 0 else 0.0
    hi = stats.chi2.ppf(0.975, 2 * n_fa + 2) / 2 / hours
    free = df[df["thruster"] < 0]
    spec = campaign_spec()
    t_arm = float(spec["t_arm"])
    recs: list[npt.NDArray[np.float64]] = []
    for seed in free["seed"]:
        tr, _ = fdi.campaign_run(int(seed), spec=spec, design=design)
        keep = tr["t"].to_numpy() > t_arm
        recs.append(tr.loc[keep, ["ctrl_r_psa_x", "ctrl_r_psa_y", "ctrl_r_psa_n"]].to_numpy())
    n = min(len(r) for r in recs)
    x = np.stack([r[:n] for r in recs])  # runs, samples, 3
    mu = np.array([design["psa"][j][0] for j in range(3)])
    xc = x - mu
    h_s = float(design["h"])
    rec_h = x.shape[0] * n * h_s / 3600.0
    # autocorrelation of each residual (average over runs)
    acf_lags = (1, 2, 5, 10, 20, 40, 80)
    acf_rows = []
    for j, name in enumerate(("r_psa,1", "r_psa,2", "r_psa,3")):
        g0 = float(np.mean(xc[:, :, j] ** 2))
        acf = [float(np.mean(xc[:, k:, j] * xc[:, : n - k, j])) / g0 for k in acf_lags]
        acf_rows.append([name, *[f"{a:.2f}" for a in acf]])
    report.heading("False alarms: design vs measured, and why")
    report.text(
        f"Design {DESIGN_FA_PER_H:g} false alarms per hour (three two-sided parity CUSUMs; Siegmund's ARL with the "
        f"2-lag Bartlett long-run sigma of 8 calibration runs). Measured: {n_fa} false alarms in {hours:.1f} h "
        f"armed = {fa_rate:.2f} /h (Poisson 95 % interval {lo:.2f}-{hi:.2f} /h). The cause is measured on the "
        f"residual records of the {x.shape[0]} fault-free campaign runs ({rec_h:.1f} h after arming)."
    )
    report.table(
        ["residual", *[f"lag {k} ({k * h_s:g} s)" for k in acf_lags]],
        acf_rows,
        caption="Autocorrelation of the fault-free parity residuals: far from white beyond the 2 lags the design uses",
    )
    pred = []
    for lags in LONG_RUN_LAGS:
        s_lr = [long_run_sigma(xc[:, :, j], lags) for j in range(3)]
        pred.append(
            [
                f"{lags}" + (" (design)" if lags == 2 else " (white)" if lags == 0 else ""),
                *[f"{s_lr[j] / design['psa'][j][1]:.2f}" for j in range(3)],
                f"{predicted_rate_per_h(design, s_lr):.3g}",
            ]
        )
    report.table(
        ["Bartlett lags", "sigma_lr / sigma r1", "r2", "r3", "predicted false alarms [1/h] at the designed h"],
        pred,
        caption="Long-run sigma of the actual residuals and Siegmund's prediction with it",
    )
    # empirical ARL at lowered thresholds (Rust CUSUM over the records, reset after each alarm)
    emp = []
    ratios = []
    for frac in THRESHOLD_FRACTIONS:
        count = 0
        for j in range(3):
            m0, sigma, nu, h = design["psa"][j]
            for r in x[:, :, j]:
                c = fdi.Cusum(m0, sigma, nu, frac * h, "both")
                run = c.run(np.ascontiguousarray(r))
                up, down = run.alarm_up, run.alarm_down
                count += int(np.count_nonzero(up | down))
        s2 = [long_run_sigma(xc[:, :, j], 2) for j in range(3)]
        s40 = [long_run_sigma(xc[:, :, j], 40) for j in range(3)]
        ratios.append(count / rec_h / predicted_rate_per_h(design, s2, frac))
        emp.append(
            [
                f"{frac:.2f} h",
                f"{count / rec_h:.3g}",
                f"{predicted_rate_per_h(design, s2, frac):.3g}",
                f"{predicted_rate_per_h(design, s40, frac):.3g}",
            ]
        )
    report.table(
        ["threshold", "counted on the records [1/h]", "Siegmund, 2-lag sigma (design model)", "Siegmund, 40-lag sigma"],
        emp,
        caption="False-alarm rate of the actual residuals at lowered thresholds beside the design model",
    )
    rho_max = max(abs(float(v)) for row in acf_rows for v in row[1:])
    s_design = [long_run_sigma(xc[:, :, j], 2) / design["psa"][j][1] for j in range(3)]
    s_long = [long_run_sigma(xc[:, :, j], 40) / design["psa"][j][1] for j in range(3)]
    report.text(
        f"Measured cause: the per-lag autocorrelation is small (|rho| <= {rho_max:.2f} at lags 1-80), so the "
        "short-lag (Gaussian, nearly white) model of the design fits the first seconds, but the long-run sigma "
        f"grows with the window (2 lags: {', '.join(f'{v:.2f}' for v in s_design)}; 40 lags: "
        f"{', '.join(f'{v:.2f}' for v in s_long)} x sigma for r_psa,1-3): a slow residue of the environment "
        "load that the tracker does not remove. Two effects follow, both measured here: (1) the design's "
        "2-lag sigma comes from 8 calibration runs; the same model with these records predicts "
        f"{predicted_rate_per_h(design, [long_run_sigma(xc[:, :, j], 2) for j in range(3)]):.2f} /h instead of "
        f"{DESIGN_FA_PER_H:g} /h (Siegmund's ARL is exponential in h / sigma_lr, so a few per cent of sigma give "
        "a factor of a few); (2) the counted rate relative to that model rises with the threshold ("
        + ", ".join(f"{r:.2f}" for r in ratios)
        + f" at {', '.join(f'{f:g}' for f in THRESHOLD_FRACTIONS)} h): the long alarm-free runs that a low "
        "rate needs are shortened by the slow residue, whose excursions the white-noise ARL does not contain, "
        f"so at the full threshold the measured {fa_rate:.2f} /h exceeds the model. Lowering "
        "`false_alarms_per_hour` trades delay for fewer alarms; a design on the long-lag sigma would "
        "over-correct (last column)."
    )
    return fa_rate, DESIGN_FA_PER_H


def run(report: Report) -> None:
    """Campaign table, Table 4.4 in the loop, false alarms, time history and excursion box plot."""
    spec = campaign_spec()
    seeds = int(spec["n_seeds"])
    t0 = time.perf_counter()
    df, design = fdi.campaign(spec)
    wall = time.perf_counter() - t0
    faulty = df[df["thruster"] >= 0]
    free = df[df["thruster"] < 0]
    law = "PID" if spec.get("law") == "pid" else "DTVSC (Theorem 1)"
    report.text(
        f"{len(df)} runs ({len(faulty)} faulty x 2 with/without reconfiguration, {len(free)} fault-free, "
        f"{seeds} seeds per fault) of {spec['duration']:g} s at a {spec['dt']:g} s plant step and "
        f"{spec['control_dt']:g} s control/FDI sample in {wall:.1f} s on {fdi.default_threads()} threads (scenario "
        f"`{SCENARIO}`). DP law {law} + EKF; FDI on the measured velocity and the thrust command passed "
        "through the nominal actuator model; CUSUM design from fault-free calibration runs "
        f"for {DESIGN_FA_PER_H:g} false alarms per hour (Siegmund, short-lag long-run sigma). "
        "Choices: docs/decisions/fdi.md and the rustdoc of `marine_core::studies::fdi_campaign`."
    )
    s = fdi.campaign_summary(df)
    report.heading("Detection, isolation and excursion per thruster and fault")
    _summary_table(report, s)
    det = float(faulty["detected"].mean())
    iso14 = float(faulty[faulty["thruster"] <= 3]["isolated_correct"].mean())
    iso56 = float(faulty[faulty["thruster"] >= 4]["isolated_correct"].mean())
    rates = _table_4_4_section(report, df, design)
    fa_rate, fa_design = _false_alarm_section(report, df, design)
    hours = float(df["monitored"].sum()) / 3600.0
    ok = faulty[faulty["isolated_correct"]]
    report.heading("Beside the thesis' claims")
    report.table(
        ["claim (thesis Sec 4.5)", "thesis", "marine (this campaign)"],
        [
            ["every single thruster failure detected", "yes (stated)", f"{100 * det:.1f} % of {len(faulty)} runs"],
            [
                "thrusters 1-4 isolable (Table 4.4)",
                "yes",
                f"Table 4.4 logic {100 * rates['normalised']:.1f} % (normalised Leu reading), "
                f"{100 * rates['sign']:.1f} % (sign reading); directional {100 * iso14:.1f} %",
            ],
            [
                "azimuths 5, 6 not isolable by Table 4.4",
                "no (identical columns)",
                f"Table 4.4 {100 * rates['azimuths']:.1f} %; directional {100 * iso56:.1f} %",
            ],
            [
                "DP class 2: no loss of position after a single failure",
                "yes (claimed, no numbers)",
                f"max {ok['max_pos_reconf'].max():.2f} m (correctly isolated runs), "
                f"{faulty['max_pos_reconf'].max():.2f} m (all); c0 kept: {faulty['max_pos_noreconf'].max():.2f} m",
            ],
            [
                "false alarms",
                "not given",
                f"{fa_rate:.2f} per hour over {hours:.1f} h armed beside the design {fa_design:.1f} /h (cause above)",
            ],
        ],
    )
    report.compare(
        "detection rate, all single thruster faults", 100 * det, 100.0, "every run, after the onset", "%", tol=1.0
    )
    report.compare(
        "Table 4.4: thrusters 1-4 isolated (normalised Leu reading)",
        100 * rates["normalised"],
        100.0,
        "chain's full window, c0 kept",
        "%",
        tol=100 * (1 - TABLE_4_4_TARGET),
        because=(
            f"{int(rates['fail_failed'])} of {int(rates['fail_runs'])} runs decide on an alarm vector outside "
            f"the table ({int(rates['fail_no_psa_group'])} no PSA group, {int(rates['fail_both_leu'])} both Leu rows, "
            f"{int(rates['fail_no_leu'])} no Leu row, {int(rates['fail_partner'])} partner); by class: "
            f"{rates['summary']} (measured in the Table 4.4 section)"
        ),
    )
    report.compare(
        "Table 4.4: thrusters 1-4 isolated (sign reading as printed)",
        100 * rates["sign"],
        100.0,
        "chain's full window, c0 kept",
        "%",
        tol=100 * (1 - TABLE_4_4_TARGET),
        because=(
            f"Leu1/Leu2 as up/down alarms are a sign test: Table 4.4 holds for f1, f2 < 0 and f3, f4 > 0 only; "
            f"{int(rates['sign_partner'])} of {int(rates['fail_runs'])} runs point at the pair partner, by class: "
            f"{rates['sign_summary']} (the tunnels push to starboard here, so a loss has f < 0, and the +35 % "
            "stalls have f > 0 on the mains)"
        ),
    )
    report.compare(
        "Table 4.4: azimuths 5, 6 isolated (thesis: not isolable)",
        100 * rates["azimuths"],
        0.0,
        "identical columns f5 = f6",
        "%",
        tol=0.0,
        claim="at_most",
    )
    report.compare("isolation rate thrusters 1-4 (directional, beyond the thesis)", iso14, None, "", "-")
    report.compare("isolation rate azimuths (directional, beyond the thesis)", iso56, None, "thesis: not isolable", "-")
    report.compare("median detection delay", float(faulty["detection_delay"].median()), None, "", "s")
    report.compare("max position excursion with reconfiguration", float(faulty["max_pos_reconf"].max()), None, "", "m")
    report.compare("max position excursion, c0 kept", float(faulty["max_pos_noreconf"].max()), None, "", "m")
    report.compare("false alarms per hour (design 0.1 /h)", fa_rate, None, "thesis gives none; cause above", "1/h")
    _law_comparison(report, df, spec)
    report.heading("Time history and excursions")
    _history_figure(report, df, design)
    _boxplot(report, df)
