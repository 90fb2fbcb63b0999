"""Thesis Ch. 5: dynamic positioning of CyberShip 3, DTVSC vs PID in three cases.

Reproduces Table 5.3 (ISE per component, mean and spread over seeds, beside the thesis
numbers), Figs 5.2/5.3 (n-e path and heading), Fig 5.4 (case 3: azimuth angles and thrusts of
both laws) and Fig 4.3 (DTVSC sliding surfaces).

Headline: the thesis' setting (bundled scenario ``dp_cs3_thesis``, ``Cs3Options::thesis``; every
choice with its numbers in docs/decisions/dp.md#dpthesis): state feedback, dynamic LP+HP+DLS
allocation over reversible thrusters, control at 0.1 s with the designed DTVSC, wind, current and
slowly varying loads along north, PID by pole placement at 0.15 rad/s with reference feed-forward.
Extension column: the EKF in the loop (bundled scenario ``dp_cs3``: wave-filtering EKF tuned per
case, dynamic allocation with f >= 0, environment towards 45 deg; DESIGN.md §4 "dpcase2").

ISE convention (spec §8 #25): ``ISE_j = 1/(t_f - t_0) int (eta_d,j - eta_j)^2 dt`` against the
smoothed reference ``eta_d`` of the reference filter (the only reading under which the
thesis' e-values are possible); the ISE against the step set-point is reported too. Heading in rad^2.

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


def _run_thesis(case: int, law: str, seed: int, **study: Any) -> dict[str, _F64]:
    """One run of the bundled scenario ``dp_cs3_thesis`` (the thesis' setting) with case, law, seed and
    the ``[study]`` keys ``study`` switched."""
    data = load_toml(resolve_scenario("dp_cs3_thesis"))
    data["study"].update(case=case, seed=seed, **study)
    data["system"].update(law=law)
    return dp_study.simulate(dp_study.validate_scenario(data))


def _run(case: int, law: str, seed: int, state_feedback: bool = False, allocation: str = "dynamic") -> dict[str, _F64]:
    """One run of the bundled scenario ``dp_cs3`` (EKF in the loop) with case, law, seed and system switched."""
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


def _table(report: Report, ise: dict[tuple[int, str], NDArray[np.float64]], caption: str) -> None:
    pub: dict[str, Any] = published()["table_5_3"]
    header = ["case", "law", "ISE n [m^2]", "ISE e [m^2]", "ISE psi [rad^2]", "thesis n", "thesis e", "thesis psi"]
    rows = []
    for case in (1, 2, 3):
        for law in _LAWS:
            a = ise[(case, law)]
            lab = "DTVSC" if law == "dtvsc" else "PID"
            th = [pub[f"{k}_{lab}"][case - 1] for k in ("n", "e", "psi")]
            rows.append([str(case), lab, *(f"{a[:, j].mean():.3g} ± {a[:, j].std():.2g}" for j in range(3)), *th])
    report.table(header, rows, caption=caption)


_FACTOR = 2.0  # Table 5.3 target: every entry within a factor 2 of the thesis


def _collect(
    runner: Any, seeds: list[int]
) -> tuple[dict[tuple[int, str], _F64], dict[tuple[int, str], _F64], dict[tuple[int, str], dict[str, _F64]]]:
    """ISE (smoothed, step) per (case, law) over ``seeds`` and the first seed's trajectories."""
    smoothed: dict[tuple[int, str], _F64] = {}
    step: dict[tuple[int, str], _F64] = {}
    keep: dict[tuple[int, str], dict[str, _F64]] = {}
    for case in (1, 2, 3):
        for law in _LAWS:
            s_rows, t_rows = [], []
            for seed in seeds:
                tr = runner(case, law, seed)
                s_rows.append(_errors(tr, "_d"))
                t_rows.append(_errors(tr, "_ref"))
                if seed == seeds[0]:
                    keep[(case, law)] = tr
            smoothed[(case, law)] = np.array(s_rows)
            step[(case, law)] = np.array(t_rows)
    return smoothed, step, keep


def _agreement(report: Report, ise: dict[tuple[int, str], _F64], quiet: dict[tuple[int, str], list[float]]) -> None:
    """The 18 Table 5.3 entries of the thesis setting, factor-2 verdicts with the reason where they miss."""
    pub: dict[str, Any] = published()["table_5_3"]
    for case in (1, 2, 3):
        for law in _LAWS:
            lab = "DTVSC" if law == "dtvsc" else "PID"
            for j, k in enumerate(("n", "e", "psi")):
                ours = float(ise[(case, law)][:, j].mean())
                th = float(pub[f"{k}_{lab}"][case - 1])
                q = quiet[(case, law)][j]
                if k == "n":
                    why = (
                        f"marine/thesis = {ours / th:.2f}; n comes from the slowly varying north load, whose "
                        f"intensity (0.08 N/sqrt(s) per m/s of wind) is calibrated on case 1 DTVSC n only and "
                        f"scaled with V_w; without it n = {q:.2e}"
                    )
                elif q / th > _FACTOR:
                    why = (
                        f"marine/thesis = {ours / th:.2f}; already {q / th:.2f} x the thesis without the slowly "
                        f"varying load ({k} = {q:.2e}: the lag of either law behind the 0.05 rad/s reference during "
                        f"the moves, as large with pseudo-inverse allocation, and the start from parallel "
                        f"azimuths); the north load, coupled into {k} "
                        f"through the heading (psi_d 20-49 deg) and the sway-yaw coupling of M and D, adds the rest"
                    )
                else:
                    why = (
                        f"marine/thesis = {ours / th:.2f}; without the slowly varying north load {k} = {q:.2e} "
                        f"({q / th:.2f} x thesis): the excess is that load coupled into {k} through the heading "
                        f"(psi_d 20-49 deg) and the sway-yaw coupling of M and D"
                    )
                report.compare(
                    f"Table 5.3 case {case} {lab} ISE {k}",
                    ours,
                    th,
                    "thesis setting, vs eta_d, mean over seeds; factor 2 = +100 % / -50 %",
                    "rad^2" if k == "psi" else "m^2",
                    tol=_FACTOR - 1.0 if ours >= th else 1.0 - 1.0 / _FACTOR,
                    relative=True,
                    because=why,
                )


def run(report: Report) -> None:
    """Table 5.3 and Figs 4.3, 5.2-5.4."""
    import matplotlib.pyplot as plt

    seeds = list(range(1, _n_seeds() + 1))
    report.text(
        "Headline: the thesis' setting (scenario `dp_cs3_thesis`; choices and numbers in "
        "docs/decisions/dp.md#dpthesis). State feedback (Ch. 5: 'Here we assume state feedback'), dynamic "
        "LP+HP+DLS allocation with the Ch. 5 constants (T = 10 s, w_n = 0.63 rad/s, zeta = 1) over reversible "
        "thrusters (eq 4.69 arctan, eq 4.71 f = B^T t, Fig 5.4 signed thrust), control at 0.1 s (plant 100 Hz), "
        "DTVSC gains placed for h = 0.1 s (omega_v = 1 rad/s, surface roots 0, omega_i = 0.01 1/s^2, "
        "K_p = 0.1 1/s), reference filter 0.05 rad/s; wind and current (Table 5.2 speeds) and the slowly varying "
        "drift load along north, so that they load n and not e (Ch. 5: the quartering sea 'affects the index "
        "for the n direction, which is therefore considerably bigger compared to e'); slowly varying north load "
        "0.08 N/sqrt(s) per m/s of wind (300 s Gauss-Markov), calibrated on case 1 DTVSC n; PID by pole "
        "placement w_n = 0.15 rad/s, zeta = 1, integral pole 0.1 w_n, with the reference feed-forward "
        "M nu_d_dot + D nu_d (the thesis gives no PID gains; 'similar to [73]'). ISE per component against the "
        "smoothed reference eta_d (spec §8 #25), heading in rad^2; 2000 s per run."
    )
    smoothed, step, keep = _collect(_run_thesis, seeds)
    # the thesis setting without the slowly varying loads (the set-point moves and mean loads only)
    quiet = {
        (case, law): _errors(_run_thesis(case, law, seeds[0], slow_loads=False), "_d")
        for case in (1, 2, 3)
        for law in _LAWS
    }
    report.heading("Table 5.3: ISE in the thesis' setting")
    _table(report, smoothed, f"Table 5.3, thesis setting (smoothed reference): mean ± std over {len(seeds)} seeds")
    _table(report, step, f"Thesis setting against the step set-point: mean ± std over {len(seeds)} seeds")
    _agreement(report, smoothed, quiet)
    better = [
        f"case {c} {k}"
        for c in (1, 2, 3)
        for j, k in enumerate(_COMP)
        if smoothed[(c, "dtvsc")][:, j].mean() < smoothed[(c, "pid")][:, j].mean()
    ]
    report.text(f"DTVSC has the lower smoothed-reference ISE in {len(better)} of 9 entries: {', '.join(better)}.")
    ratio = [
        float(smoothed[(c, law)][:, 0].mean() / smoothed[(c, law)][:, 1].mean()) for c in (1, 2, 3) for law in _LAWS
    ]
    pub = published()["table_5_3"]
    th_ratio = [pub[f"n_{lab}"][c] / pub[f"e_{lab}"][c] for c in range(3) for lab in ("DTVSC", "PID")]
    report.text(
        f"n over e (case 1 DTVSC, PID, ..., case 3 PID): marine {', '.join(f'{r:.0f}' for r in ratio)}; "
        f"thesis {', '.join(f'{r:.0f}' for r in th_ratio)}."
    )
    report.table(
        ["case", "law", "ISE n [m^2]", "ISE e [m^2]", "ISE psi [rad^2]"],
        [[str(c), law.upper(), *(f"{x:.3g}" for x in quiet[(c, law)])] for c in (1, 2, 3) for law in _LAWS],
        caption=f"Thesis setting without the slowly varying loads (moves and mean loads only), seed {seeds[0]}",
    )

    report.heading("Extension: the EKF in the loop")
    report.text(
        "Beyond the thesis (which assumes state feedback): the wave-filtering EKF in the loop (WF model of "
        "Table 5.2), dynamic LP+HP+DLS allocation with f >= 0, control and EKF at 0.1 s, DTVSC as above, "
        "PID by pole placement at 0.15 rad/s without feed-forward, wind and current towards 45 deg, slowly "
        "varying loads (0.02, 0.02, 0.005) (DESIGN.md §4 dpcase, dpcase2; scenario `dp_cs3`)."
    )
    ext_s, ext_t, _ = _collect(_run, seeds)
    _table(report, ext_s, f"Extension (EKF in the loop), smoothed reference: mean ± std over {len(seeds)} seeds")
    _table(report, ext_t, f"Extension (EKF in the loop), step set-point: mean ± std over {len(seeds)} seeds")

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
        report.figure(fig, name, f"Fig 5.{2 if case == 1 else 3}: case {case} path (n-e) and heading (thesis setting)")
        plt.close(fig)

    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for k, law in enumerate(_LAWS):
        tr = keep[(3, law)]
        thr = [n for n in tr if n.startswith("f_") and not n.startswith("f_cmd_")]
        for n in thr:
            ax[0, k].plot(tr["t"], np.degrees(tr["alpha_" + n[2:]]), label=n[2:])
            ax[1, k].plot(tr["t"], tr[n], label=n[2:])
        ax[0, k].set_ylabel(f"azimuth {law.upper()} [deg]")
        ax[1, k].set_ylabel(f"thrust f {law.upper()} [N]")
        ax[1, k].set_xlabel("t [s]")
    for a in ax.flat:
        a.legend()
        a.grid(True)
    report.figure(
        fig,
        "fig5_4_thrusters",
        "Fig 5.4: case 3 (thesis setting), azimuth angles (a: DTVSC, b: PID) and signed thrusts (c: DTVSC, d: PID)",
    )
    plt.close(fig)

    tr = keep[(1, "dtvsc")]
    fig, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for a, c in zip(ax, ("s_u", "s_v", "s_r"), strict=True):
        a.plot(tr["t"], tr[f"ctrl_{c}"])
        a.set_ylabel(c)
        a.grid(True)
    ax[2].set_xlabel("t [s]")
    report.figure(
        fig, "fig4_3_sliding_surfaces", "Fig 4.3: DTVSC sliding surfaces s_u, s_v, s_r, case 1 (thesis setting)"
    )
    plt.close(fig)
