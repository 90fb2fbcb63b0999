"""Thesis Sec 3.2.8: fin + rudder MIMO variable-structure roll damping and course keeping.

Reproduces Tables 3.3/3.4 (RSR of roll and roll rate, mean and spread over seeds, beside the
thesis' single numbers), Fig 3.11 (roll and yaw), Fig 3.12 (rudder and fin effort, with the
text's 5 deg / 6e4 N claims) and Fig 3.13 (internal coordinate eta(t)), plus the analysis of
Sec 3.2.4-3.2.6 (relative degree, decoupling matrix, zero dynamics).

Environment variables: ``MARINE_FINRUDDER_SEEDS`` (number of seeds, default 10),
``MARINE_THREADS`` (rayon threads, default 2).
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from marine import rolldamp as rd
from marine.data import published
from marine.fdi import default_threads
from marine.reproduce.report import Report

SECTION = "finrudder"
TITLE = "Fin + rudder MIMO sliding-mode roll damping (Sec 3.2, Tables 3.3-3.4, Figs 3.11-3.13)"

_LAW_LABEL = {0: "MIMO SMC (eq 3.85)", 1: "rudder PID", 2: "fin PD"}


def _n_seeds() -> int:
    return max(2, int(os.environ.get("MARINE_FINRUDDER_SEEDS", "10")))


def _analysis(report: Report) -> dict[str, Any]:
    a = rd.analyse(7.0)
    report.heading("Analysis of the affine model (Sec 3.2.4-3.2.6)")
    A = np.array(a["decoupling"])
    w = a["eta_row"]
    report.text(
        f"Relative degree {{{a['relative_degree'][0]}, {a['relative_degree'][1]}}} (eq 3.59, numerical Lie "
        f"derivatives). Decoupling matrix at x = 0 (eq 3.60): A = [[{A[0, 0]:.4e}, {A[0, 1]:.4e}], "
        f"[{A[1, 0]:.4e}, {A[1, 1]:.4e}]] (rudder rad, fin N), det A = {a['det']:.4e} = "
        f"(a11 a22 - a12 a21) cos(phi) (eqs 3.61-3.62): non-singular. Internal coordinate (eqs 3.71-3.73): "
        f"eta = {w[0]:.5f} v + {w[1]:.5f} p + r, max |L_gj eta| = {a['lg_eta']:.1e}. Zero dynamics computed "
        f"from the model on xi = 0 (eq 3.78) fit q(0, eta) = -a|eta|eta - b eta with a = {a['zd_a']:.5f}, "
        f"b = {a['zd_b']:.5f} 1/s (fit residual {a['zd_residual_rms']:.1e}): the thesis' form, a > 0, b > 0, "
        f"so the fin+rudder system is **{'minimum phase' if a['minimum_phase'] else 'NOT minimum phase'}** "
        "at U = 7 m/s with the MSS hull and the assumed rudder/fin geometry (naval module)."
    )
    report.compare("relative degree r1", a["relative_degree"][0], 2, "eq 3.59")
    report.compare("relative degree r2", a["relative_degree"][1], 2, "eq 3.59")
    return a


def _table(report: Report, rows: dict[str, Any], cases: list[int], tab: dict[str, Any], name: str, seeds: int) -> None:
    keys = [("rsr_phi", "RSR_roll", "phi"), ("rsr_p", "RSR_roll_rate", "p")]
    header = ["row", *(f"chi = {c:.0f} deg" for c in tab["encounter_angle_deg"])]
    out = []
    s_phi = rd.summarise(rows, "rsr_phi")
    for key, tkey, sym in keys:
        s = rd.summarise(rows, key)
        out.append([f"RSR({sym}) thesis", *tab[tkey]])
        for law in (0, 1, 2):
            out.append(
                [f"RSR({sym}) {_LAW_LABEL[law]}", *(f"{s[(c, law)][0]:.1f} ± {s[(c, law)][1]:.1f}" for c in cases)]
            )
        for c, th, ang in zip(cases, tab[tkey], tab["encounter_angle_deg"], strict=True):
            m, sd = s[(c, 0)]
            report.compare(
                f"{name} RSR({sym}) chi={ang:.0f}",
                m,
                th,
                f"MIMO, mean ± std {m:.1f} ± {sd:.1f} over {seeds} seeds",
                "%",
                tol=3.0,
                because=f"{m:.1f} vs {th:.2f} % (seed spread ± {sd:.1f}): the gains k, boundary layers and the "
                "filtered-noise disturbance are not given in the thesis (assumed values above)"
                + (
                    f"; the thesis' RSR(p) is {th - tab['RSR_roll'][cases.index(c)]:+.1f} points from its RSR(phi), "
                    f"ours {m - s_phi[(c, 0)][0]:+.1f}: the residual roll of our loop is not shifted to higher "
                    "frequency as the thesis' is"
                    if sym == "p"
                    else ""
                ),
            )
    report.table(header, out, caption=f"{name}: RSR [%] = 100 (1 - S_c/S_u), mean ± std over {seeds} seeds")


def _reference_text(cfg: rd.StudyConfig) -> str:
    """How the desired heading is made from the set-point step (``StudyConfig.heading_reference``)."""
    if cfg.heading_reference is None:
        return "desired heading = the bare set-point step (heading_reference = None)"
    w, zeta, r_max, a_max = cfg.heading_reference
    return (
        f"desired heading from the third-order heading reference model (w = {w:g} rad/s, zeta = {zeta:g}, "
        f"|r_d| <= {math.degrees(r_max):g} deg/s, |a_d| <= {math.degrees(a_max):g} deg/s^2: the course autopilot's "
        "default, `heading_reference`; the thesis names no reference filter, the bare step is the option "
        "heading_reference = None)"
    )


def _rudder_windows(r: dict[str, Any], c: rd.StudyConfig) -> dict[str, float]:
    """Rudder |delta| (deg) of a recorded run: peak at switch-on (10 s), in the 100 s after the heading
    step, elsewhere after switch-on, 99th percentile after switch-on, RMS after switch-on."""
    t = r["t"]
    u = np.degrees(np.abs(r["u"][:, 0]))
    on = t >= c.t_on
    start = on & (t < c.t_on + 10.0)
    step = (t >= c.t_step) & (t < c.t_step + 100.0)
    rest = on & ~start & ~step
    return {
        "start": float(np.max(u[start])),
        "step": float(np.max(u[step])),
        "rest": float(np.max(u[rest])),
        "p99": float(np.percentile(u[on & ~start], 99.0)),
        "rms": float(np.sqrt(np.mean(u[on] ** 2))),
    }


def run(report: Report) -> None:
    """Analysis, Tables 3.3/3.4, Figs 3.11-3.13."""
    import matplotlib.pyplot as plt

    pub = published()
    seeds = list(range(1, _n_seeds() + 1))
    cfg = rd.from_scenario()
    report.text(
        "Set-up (Sec 3.2.8, `fin_rudder_roll_damping.toml`): U = 7 m/s, 1000 s at 100 Hz (RK4), controller on at "
        "300 s, heading set-point 0 -> 10 deg at 600 s, "
        + _reference_text(cfg)
        + "; rudder 40 deg, 20 deg/s; fins limited by the printed force "
        "limits 1e7 N, 1.5e5 N/s (the Fig 3.12 caption says the fins never reach them, so that is what the thesis "
        "ran; spec section 8 #10). The angle-based reading (stall 28.8 deg, 23 deg/s through the lift curve: "
        "5.8e4 N, 4.6e4 N/s at 7 m/s) is run below as an option. Disturbance: unit white noise through "
        "K s/(s^2 + 2 lambda w_e s + w_e^2), lambda = 0.1, w_e = encounter frequency of the MPM peak, exact "
        "discretisation; K tuned so "
        "that the linearised open-loop roll RMS equals the RAO-model roll RMS (eq 3.1 with the RAO of eq 3.16, "
        "w0 = 0.957 rad/s, zeta from Table 3.1) and the yaw-rate RMS equals 0.1 |sin 2chi| times the RAO roll-rate "
        "RMS (no yaw RAO in the thesis: assumed). RSR window: controlled 300..1000 s vs an uncontrolled run with the "
        "same seed over the same window. The nominal model used by the controller has 5 % drift and ±10 % "
        "input-gain errors; gains k from the sufficient condition documented in `marine_core::rolldamp::smc`."
    )
    a = _analysis(report)

    setups = rd.setups(cfg)
    report.table(
        ["Hs m", "T1 s", "chi deg", "w_e rad/s", "RAO roll RMS deg", "K1", "K2", "std w_H1 deg", "std w_H2 N"],
        [
            [
                s["hs"],
                s["t1"],
                round(math.degrees(s["chi"])),
                s["omega_e"],
                math.degrees(s["target_phi"]),
                s["gains"][0],
                s["gains"][1],
                math.degrees(s["w_std"][0]),
                s["w_std"][1],
            ]
            for s in setups
        ],
        caption="Per-case disturbance set-up",
    )
    report.compare(
        "SS5 chi=135 encounter frequency",
        setups[5]["omega_e"],
        pub["text_claims"]["fig3_11_encounter_frequency_rad_s"],
        "w_e at the MPM peak",
        "rad/s",
    )

    rows = rd.run_study(cfg, seeds, threads=default_threads())
    report.heading("Tables 3.3 and 3.4")
    _table(report, rows, [0, 1, 2], pub["table_3_3"], "Table 3.3 (SS3)", len(seeds))
    _table(report, rows, [3, 4, 5], pub["table_3_4"], "Table 3.4 (SS5)", len(seeds))
    uncontrolled = rd.summarise(rows, "rms_phi_u")
    report.text(
        "Uncontrolled roll RMS over 300..1000 s (deg, MIMO rows): "
        + ", ".join(f"case {c}: {math.degrees(uncontrolled[(c, 0)][0]):.2f}" for c in range(6))
    )

    fseeds = seeds[: max(2, len(seeds) // 2)]
    frows = rd.run_study(rd.from_scenario(fin_limits="angle"), fseeds, threads=default_threads())
    fs = rd.summarise(frows, "rsr_phi")
    report.table(
        ["law", *(f"case {c}" for c in range(6))],
        [[_LAW_LABEL[law], *(f"{fs[(c, law)][0]:.1f} ± {fs[(c, law)][1]:.1f}" for c in range(6))] for law in (0, 1, 2)],
        caption=f"Option fin_limits = 'angle': RSR(phi) [%] with the stall-angle limits 28.8 deg, 23 deg/s (5.8e4 N, "
        f"4.6e4 N/s at 7 m/s; {len(fseeds)} seeds; cases 0-2 SS3, 3-5 SS5 at 45/90/135 deg). The fins saturate in "
        "sea state 5, so the RSR drops there",
    )

    # Fig 3.11: SS5, 135 deg
    r = rd.run_case(cfg, 5, 0, seeds[0])
    ro = rd.run_case(cfg, 5, 3, seeds[0])
    t = r["t"]
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(t, np.degrees(ro["x"][:, 3]), lw=0.6, label="uncontrolled")
    ax[0].plot(t, np.degrees(r["x"][:, 3]), lw=0.8, label="MIMO SMC")
    ax[0].set_ylabel("roll phi [deg]")
    ax[0].legend(loc="upper right")
    ax[1].plot(t, np.degrees(r["x"][:, 4]), lw=0.8, label="yaw psi")
    ax[1].plot(t, np.degrees(r["psi_d"]), "k--", lw=0.8, label="reference")
    ax[1].set_ylabel("yaw [deg]")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(loc="lower right")
    report.figure(
        fig, "fig3_11_roll_yaw", "Fig 3.11: roll and yaw, sea state 5, chi = 135 deg (controller on at 300 s)"
    )

    # Fig 3.12: SS5, 45 deg effort
    r12 = rd.run_case(cfg, 3, 0, seeds[0])
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(r12["t"], np.degrees(r12["u"][:, 0]), lw=0.7)
    for y in (-5.0, 5.0):
        ax[0].axhline(y, color="k", ls="--", lw=0.6)
    ax[0].set_ylabel("rudder [deg]")
    ax[1].plot(r12["t"], r12["u"][:, 1], lw=0.7)
    ax[1].set_ylabel("fin force N_fins [N]")
    ax[1].set_xlabel("t [s]")
    report.figure(
        fig,
        "fig3_12_effort",
        "Fig 3.12: rudder angle and fin force, sea state 5, chi = 45 deg (dashed: the caption's 5 deg)",
    )
    tc = pub["text_claims"]
    lim = np.asarray(r12["limits"], dtype=np.float64)
    fin_n = np.abs(r12["u"][:, 1])
    tune = _rudder_tuning(report, cfg, seeds[0])
    w = tune["default"]
    bare, calm = tune["bare step"], tune["no yaw disturbance"]
    report.text(
        f"Fig 3.12 run (seed {seeds[0]}): rudder peak {w['start']:.2f} deg in the first 10 s after switch-on, "
        f"{w['step']:.2f} deg in the 100 s after the heading set-point step (bare step: {bare['step']:.2f} deg), "
        f"{w['rest']:.2f} deg elsewhere; 99th percentile {w['p99']:.2f} deg, RMS {w['rms']:.2f} deg over "
        f"{cfg.t_on:g}..{cfg.duration:g} s. Fin force peak {r12['peak_u'][1]:.4g} N, i.e. "
        f"{100 * r12['peak_u'][1] / lim[1, 0]:.2g} % of the limit {lim[1, 0]:.3g} N "
        f"({100 * float(np.mean(fin_n >= 0.999 * lim[1, 0])):.2g} % of the samples at the limit): the fins are "
        "not saturated, and the rudder (limit 40 deg) is not either. The reference model removes the step's "
        f"share of the rudder ({bare['step']:.1f} -> {w['step']:.1f} deg); what stays above 5 deg is wave-driven: "
        f"without the assumed yaw disturbance the rudder still peaks at {calm['rest']:.2f} deg outside the step "
        f"window (99th percentile {calm['p99']:.2f} deg), the rudder's share of the roll damping under the "
        "decoupling matrix of eq 3.60."
    )
    report.compare(
        "Fig 3.12 rudder peak",
        math.degrees(r12["peak_u"][0]),
        tc["fig3_12_rudder_peak_deg"],
        "max |delta| over 0..1000 s, heading reference model on the step",
        "deg",
        tol=0.0,
        relative=False,
        claim="at_most",
        because=f"the reference model cuts the step's peak from {bare['step']:.1f} to {w['step']:.1f} deg (the turn "
        f"on top of the wave response); the rest is wave-driven: {w['start']:.1f} deg at switch-on, {w['rest']:.1f} "
        f"deg elsewhere, 99th percentile {w['p99']:.1f} deg, and with the assumed yaw disturbance (0.1 |sin 2 chi| x "
        f"roll-rate RMS; the thesis has no yaw RAO) set to 0 still "
        f"{max(calm['start'], calm['step'], calm['rest']):.1f} deg (99th percentile {calm['p99']:.1f} deg): the "
        "rudder's share of the roll damping; the thesis gives neither the gains nor its yaw disturbance",
    )
    report.compare(
        "Fig 3.12 fin force peak",
        r12["peak_u"][1],
        tc["fig3_12_fin_force_peak_N"],
        f"max |N_fins|, fin limit {lim[1, 0]:.3g} N",
        "N",
        tol=0.0,
        relative=False,
        claim="at_most",
        because="the wave roll moment of the assumed disturbance scaling (RAO roll RMS target) needs more fin force",
    )
    report.compare(
        "Fig 3.12 rudder peak after the step",
        w["rest_after"],
        tc["fig3_12_rudder_peak_deg"],
        f"max |delta| over {cfg.t_step + 100:g}..{cfg.duration:g} s",
        "deg",
        tol=0.0,
        relative=False,
        claim="at_most",
        because=f"wave-driven: {calm['rest_after']:.2f} deg without the assumed yaw disturbance (0.1 |sin 2 chi| x "
        f"roll-rate RMS, largest at 45 deg), {w['rest_after']:.2f} deg with it",
    )

    # Fig 3.13: eta(t) and q(eta)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(r["t"], r["eta"], lw=0.7)
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("eta = alpha v + beta p + r")
    ax[0].set_title("internal coordinate, SS5, 135 deg")
    ax[1].plot(a["zd_eta"], a["zd_q"], "o", ms=3, label="q(0, eta) from the model")
    e = np.asarray(a["zd_eta"])
    ax[1].plot(e, -a["zd_a"] * np.abs(e) * e - a["zd_b"] * e, "-", label="-a|eta|eta - b eta")
    ax[1].set_xlabel("eta")
    ax[1].set_ylabel("eta_dot")
    ax[1].legend()
    report.figure(fig, "fig3_13_zero_dynamics", "Fig 3.13: internal dynamics eta(t) and the zero dynamics q(0, eta)")


def _rudder_tuning(report: Report, cfg: rd.StudyConfig, seed: int) -> dict[str, dict[str, float]]:
    """Rudder of the Fig 3.12 run against the heading reference and the (unstated) yaw-channel tuning."""
    from dataclasses import replace

    rows = []
    out: dict[str, dict[str, float]] = {}
    variants: list[tuple[str, str, rd.StudyConfig]] = [
        ("default", "default (reference model, lambda2 0.1, epsilon2 0.01)", cfg),
        ("bare step", "bare step (heading_reference = None)", replace(cfg, heading_reference=None)),
        ("no yaw disturbance", "reference, yaw disturbance 0", replace(cfg, yaw_rate_ratio=0.0)),
        (
            "half yaw disturbance",
            "reference, yaw disturbance x 0.5",
            replace(cfg, yaw_rate_ratio=0.5 * cfg.yaw_rate_ratio),
        ),
        ("lambda2 0.05", "reference, lambda2 0.05", replace(cfg, smc_lambda=(cfg.smc_lambda[0], 0.05))),
        ("epsilon2 0.05", "reference, epsilon2 0.05", replace(cfg, smc_epsilon=(cfg.smc_epsilon[0], 0.05))),
    ]
    for key, label, c in variants:
        r = rd.run_case(c, 3, 0, seed)
        t = r["t"]
        w = _rudder_windows(r, c)
        w["rest_after"] = float(np.max(np.degrees(np.abs(r["u"][t >= c.t_step + 100.0, 0]))))
        psi_err = np.degrees(np.abs(r["x"][:, 4] - c.psi_ref))
        settle = t[(t >= c.t_step) & (psi_err > 1.0)]
        w["settle"] = float(settle[-1] - c.t_step) if settle.size else 0.0
        out[key] = w
        rows.append(
            [
                label,
                round(w["start"], 2),
                round(w["step"], 2),
                round(w["rest"], 2),
                round(w["p99"], 2),
                round(w["rms"], 2),
                round(w["settle"], 1),
                round(math.degrees(r["rms_phi"]), 3),
                f"{r['peak_u'][1]:.3g}",
            ]
        )
    report.table(
        [
            "heading reference / yaw channel",
            "rudder peak at switch-on (10 s) [deg]",
            "peak in the 100 s after the step [deg]",
            "peak elsewhere [deg]",
            "99th percentile [deg]",
            "RMS [deg]",
            "heading within 1 deg of 10 deg after [s]",
            "roll RMS [deg]",
            "fin peak [N]",
        ],
        rows,
        caption="Fig 3.12 run (sea state 5, 45 deg): the rudder against the heading reference and the yaw-channel "
        "settings the thesis does not give. A bare 10-deg step puts lambda2 x 10 deg into the yaw surface "
        "s2 = r cos(phi) + lambda2 psi_tilde at once; the reference model spreads it over about a minute. "
        "The rest of the rudder activity is the wave response (yaw disturbance and the rudder's share of roll)",
    )
    return out
