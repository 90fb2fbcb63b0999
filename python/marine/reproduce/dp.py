"""Thesis Ch. 5: dynamic positioning of CyberShip 3, DTVSC vs PID in three cases.

Reproduces Table 5.3 (ISE per component, mean and spread over seeds, beside the thesis
numbers), Figs 5.2/5.3 (n-e path and heading), Fig 5.4 (azimuth angles and thrusts) and
Fig 4.3 (DTVSC sliding surfaces). Configuration (issue 6): the wave-filtering EKF in the loop
(tuned per case from Table 5.2), dynamic LP+HP+DLS allocation with the thrusters' lower limit,
control and EKF at 0.1 s, DTVSC gains placed for that sample (``design_gains``: reaching pole
``exp(-omega_v h)``, omega_v = 1 rad/s, surface roots 0); see ``marine_core::studies::dp_cs3`` and
DESIGN.md §4 "dpcase2". A state-feedback line (true LF state, 0.5 s, fixed surface) is added
for comparison with the thesis' "state feedback".

ISE convention (spec §8 #25): ``ISE_j = 1/(t_f - t_0) int (eta_d,j - eta_j)^2 dt`` against the
smoothed reference ``eta_d`` of the reference filter (the only reading under which the
thesis' e-values are possible); the ISE against the step set-point is reported too. Heading in rad^2.

Every CyberShip 3 run is the bundled scenario ``dp_cs3`` (kind ``dp_study``) with the case, law,
seed and DP system switched; the full-scale runs are ``dp_supply_fullscale`` and ``dp_osv_fullscale``.

Environment variable: ``MARINE_DP_SEEDS`` (number of seeds, default 5).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from numpy.typing import NDArray

from marine import dp_study
from marine.config import load_toml
from marine.data import published
from marine.reproduce.report import Report
from marine.runners import resolve_scenario

SECTION = "dp"
TITLE = "Dynamic positioning of CyberShip 3: DTVSC vs PID (Ch. 5, Table 5.3, Figs 4.3, 5.2-5.4)"

_F64 = NDArray[np.float64]
_LAWS = ("dtvsc", "pid")
_COMP = ("north", "east", "psi")


def _n_seeds() -> int:
    return max(1, int(os.environ.get("MARINE_DP_SEEDS", "5")))


def _run(case: int, law: str, seed: int, state_feedback: bool = False, allocation: str = "dynamic") -> dict[str, _F64]:
    """One run of the bundled scenario ``dp_cs3`` with case, law, seed and system switched."""
    data = load_toml(resolve_scenario("dp_cs3"))
    data["study"].update(case=case, seed=seed)
    data["system"].update(law=law, allocation=allocation)
    if state_feedback:
        data["system"].update(estimator="state", allocation="pinv", control_dt=0.5)
        data["system"]["dtvsc"]["gains"] = "fixed"
    return dp_study.simulate(dp_study.validate_scenario(data))


def _ise(t: _F64, e: _F64) -> float:
    """Ch. 5 ISE, trapezoidal rule (independent of the Rust metric)."""
    return float(np.sum(0.5 * (e[1:] ** 2 + e[:-1] ** 2) * np.diff(t)) / (t[-1] - t[0]))


def _errors(tr: dict[str, _F64], suffix: str) -> list[float]:
    out = []
    for c in _COMP:
        ref = tr[f"ctrl_{c}_d"] if suffix == "_d" else tr[f"{c}_ref"]
        e = ref - tr[c]
        if c == "psi":
            e = np.angle(np.exp(1j * e))
        out.append(_ise(tr["t"], e))
    return out


def _table(report: Report, ise: dict[tuple[int, str], NDArray[np.float64]], kind: str, seeds: int) -> None:
    pub: dict[str, Any] = published()["table_5_3"]
    header = ["case", "law", "ISE n [m^2]", "ISE e [m^2]", "ISE psi [rad^2]", "thesis n", "thesis e", "thesis psi"]
    rows = []
    for case in (1, 2, 3):
        for law in _LAWS:
            a = ise[(case, law)]
            lab = "DTVSC" if law == "dtvsc" else "PID"
            th = [pub[f"{k}_{lab}"][case - 1] for k in ("n", "e", "psi")]
            rows.append([str(case), lab, *(f"{a[:, j].mean():.3g} ± {a[:, j].std():.2g}" for j in range(3)), *th])
            if kind == "smoothed":
                for j, k in enumerate(("n", "e", "psi")):
                    report.compare(f"case {case} {lab} ISE {k}", float(a[:, j].mean()), th[j], "vs eta_d")
    report.table(header, rows, caption=f"Table 5.3 ({kind} reference): mean ± std over {seeds} seeds")


def run(report: Report) -> None:
    """Table 5.3 and Figs 4.3, 5.2-5.4."""
    import matplotlib.pyplot as plt

    seeds = list(range(1, _n_seeds() + 1))
    report.text(
        "Configuration: EKF in the loop (WF model of Table 5.2), dynamic LP+HP+DLS allocation with "
        "f >= 0, control and EKF at 0.1 s (plant 100 Hz), DTVSC gains placed for h = 0.1 s "
        "(reaching pole exp(-omega_v h), omega_v = 1 rad/s, surface roots 0; the 0.5 s surface with "
        "roots 0.5, 0.7 diverges at 0.1 s, DESIGN.md §4 dpcase2), 2000 s per run. Wind as a constant "
        "NED bias from a coefficient model, current "
        "and WF motion per Table 5.2 (choices in DESIGN.md §4 dpcase). ISE per component against the "
        "smoothed reference eta_d of the reference filter (spec §8 #25) and, for comparison, against "
        "the step set-point of Table 5.1; heading in rad^2 (the thesis does not state its unit)."
    )
    smoothed: dict[tuple[int, str], NDArray[np.float64]] = {}
    step: dict[tuple[int, str], NDArray[np.float64]] = {}
    keep: dict[tuple[int, str], dict[str, _F64]] = {}
    for case in (1, 2, 3):
        for law in _LAWS:
            s_rows, t_rows = [], []
            for seed in seeds:
                tr = _run(case, law, seed)
                s_rows.append(_errors(tr, "_d"))
                t_rows.append(_errors(tr, "_ref"))
                if seed == seeds[0]:
                    keep[(case, law)] = tr
            smoothed[(case, law)] = np.array(s_rows)
            step[(case, law)] = np.array(t_rows)
    report.heading("Table 5.3: ISE")
    _table(report, smoothed, "smoothed", len(seeds))
    _table(report, step, "step", len(seeds))
    better = [
        f"case {c} {k}"
        for c in (1, 2, 3)
        for j, k in enumerate(_COMP)
        if smoothed[(c, "dtvsc")][:, j].mean() < smoothed[(c, "pid")][:, j].mean()
    ]
    report.text(f"DTVSC has the lower smoothed-reference ISE in {len(better)} of 9 entries: {', '.join(better)}.")

    rows = []
    for case in (1, 2, 3):
        for law in _LAWS:
            e = _errors(_run(case, law, seeds[0], state_feedback=True), "_d")
            rows.append([str(case), law.upper(), *(f"{x:.3g}" for x in e)])
    report.table(
        ["case", "law", "ISE n [m^2]", "ISE e [m^2]", "ISE psi [rad^2]"],
        rows,
        caption=f"State feedback (true LF state, pseudo-inverse, h = 0.5 s, fixed surface), seed {seeds[0]}",
    )

    # beyond the thesis: the allocation inside the same loop (DTVSC + EKF, 10 Hz)
    rows = []
    for case in (1, 3):
        for alloc in ("dynamic", "qp", "pinv"):
            ise = np.array([_errors(_run(case, "dtvsc", sd, allocation=alloc), "_d") for sd in seeds[:3]])
            rows.append([str(case), alloc, *(f"{x:.3g}" for x in ise.mean(axis=0))])
    report.table(
        ["case", "allocation", "ISE n [m^2]", "ISE e [m^2]", "ISE psi [rad^2]"],
        rows,
        caption=(
            f"Allocation in the loop (DTVSC + EKF at 0.1 s, smoothed reference, mean over {min(3, len(seeds))} "
            "seeds): dynamic LP+HP+DLS (thesis Sec 4.6), Clarabel QP with thrust circles and 1 rad/s "
            "azimuth rate, pseudo-inverse with saturation"
        ),
    )

    report.heading("Full scale: supply vessel and OSV, moderate sea")
    report.text(
        "The same loop (EKF + DTVSC / PID + pseudo-inverse allocation; the OSV's stern azimuths at fixed "
        "+-45 deg, DESIGN.md section 4 'osvfs') keeping station at the origin: "
        "H_s = 2 m, w_0 = 0.8 rad/s, wind 10 m/s, current 0.5 m/s, control 0.2 s, 1200 s "
        "(marine_core::studies::dp_fullscale). Errors of the true LF position after 300 s, seed "
        f"{seeds[0]}."
    )
    fs_rows = []
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for k, vessel in enumerate(("supply", "osv")):
        for law in _LAWS:
            sc = load_toml(resolve_scenario(f"dp_{vessel}_fullscale"))
            sc["study"]["seed"] = seeds[0]
            sc["system"]["law"] = law
            tr = dp_study.simulate(dp_study.validate_scenario(sc))
            late = tr["t"] >= 300.0
            dist = np.hypot(tr["north"][late], tr["east"][late])
            psi = np.degrees(np.abs(np.angle(np.exp(1j * tr["psi"][late]))))
            fs_rows.append(
                [vessel, law.upper(), f"{dist.max():.2f}", f"{np.sqrt(np.mean(dist**2)):.2f}", f"{psi.max():.2f}"]
            )
            ax[k].plot(tr["east"], tr["north"], label=law.upper())
        ax[k].set_title(vessel)
        ax[k].set_xlabel("east [m]")
        ax[k].set_ylabel("north [m]")
        ax[k].legend()
        ax[k].grid(True)
    report.table(["vessel", "law", "max dist [m]", "RMS dist [m]", "max |psi| [deg]"], fs_rows)
    report.figure(fig, "fullscale_station_keeping", "Full-scale station keeping: LF path (n-e)")
    plt.close(fig)

    for case, name in ((1, "fig5_2_case1"), (3, "fig5_3_case3")):
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
        for law in _LAWS:
            tr = keep[(case, law)]
            ax[0].plot(tr["east"], tr["north"], label=law.upper())
            ax[1].plot(tr["t"], np.degrees(tr["psi"]), label=law.upper())
        tr = keep[(case, "dtvsc")]
        ax[0].plot(tr["ctrl_east_d"], tr["ctrl_north_d"], "k--", label="eta_d")
        ax[1].plot(tr["t"], np.degrees(tr["ctrl_psi_d"]), "k--", label="psi_d")
        ax[0].set_xlabel("east [m]")
        ax[0].set_ylabel("north [m]")
        ax[1].set_xlabel("t [s]")
        ax[1].set_ylabel("heading [deg]")
        for a in ax:
            a.legend()
            a.grid(True)
        report.figure(fig, name, f"Fig 5.{2 if case == 1 else 3}: case {case} path (n-e) and heading")
        plt.close(fig)

    tr = keep[(1, "dtvsc")]
    thr = [n for n in tr if n.startswith("f_") and not n.startswith("f_cmd_")]
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for n in thr:
        ax[0].plot(tr["t"], np.degrees(tr["alpha_" + n[2:]]), label=n[2:])
        ax[1].plot(tr["t"], tr[n], label=n[2:])
    ax[0].set_ylabel("azimuth [deg]")
    ax[1].set_ylabel("thrust [N]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.legend()
        a.grid(True)
    report.figure(fig, "fig5_4_thrusters", "Fig 5.4: azimuth angles and thrusts, case 1, DTVSC")
    plt.close(fig)

    fig, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for a, c in zip(ax, ("s_u", "s_v", "s_r"), strict=True):
        a.plot(tr["t"], tr[f"ctrl_{c}"])
        a.set_ylabel(c)
        a.grid(True)
    ax[2].set_xlabel("t [s]")
    report.figure(fig, "fig4_3_sliding_surfaces", "Fig 4.3: DTVSC sliding surfaces s_u, s_v, s_r, case 1")
    plt.close(fig)
