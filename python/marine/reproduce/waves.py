"""Reproduction of thesis Ch. 2 (Sec 2.3): wave spectra, synthesis, encounter frequency, Table 2.2.

Figures: 2.5 (MPM spectra for Hs in {2.5, 4} m x T1 in {6, 8, 10} s), 2.6 (components and a
200 s realisation, Hs 2.5 m, T1 8 s), 2.9 (encounter vs wave frequency, singular point marked),
and Table 2.2 (WMO sea-state codes, with a check of the thesis' "sea state 3 / 5" labels, §8 #9).
The thesis prints no numbers for these figures; the reference values are the spec's independent
recomputations (spec §1.3-1.7) and the sea states named in ``sea_states.toml``.
"""

from __future__ import annotations

import math

import numpy as np

from marine import waves
from marine.data import published, thesis_scenario
from marine.reproduce.report import Report
from marine.seakeeping import KNOT

SECTION = "waves"
TITLE = "Ch. 2: wave spectra, synthesis, encounter frequency (Sec 2.3, Table 2.2)"

# spec §1.3 reference table: (id, Hs, T1) -> (A, B, w_p, S(w_p), slope peak w, S_slope(peak), Tz, Tp, code)
SPEC_TABLE = {
    "fig2_6": (2.5, 8.0, 0.263596, 0.168701, 0.60611, 0.92323, 0.90635, 2.3536e-3, 7.3640, 10.3664, 5),
    "fig3_4_slight": (1.0, 7.5, 0.0545975, 0.218390, 0.64652, 0.138485, 0.96677, 4.5702e-4, 6.9037, 9.7185, 3),
    "fig3_3b": (1.0, 10.0, 0.017275, 0.0691, 0.48489, 0.184646, 0.72508, 1.9281e-4, 9.2050, 12.9580, 3),
    "frd_sea_state_3": (0.3, 6.0, 0.0119965, 0.533179, 0.80815, 0.00997088, 1.20846, 8.0336e-5, 5.5230, 7.7748, 2),
    "frd_sea_state_5": (2.5, 7.5, 0.341235, 0.218390, 0.64652, 0.865528, 0.96677, 2.8564e-3, 6.9037, 9.7185, 5),
}


def _fig_2_5(report: Report) -> None:
    from matplotlib.figure import Figure

    grid = next(n for n in thesis_scenario("sea_states")["named"] if n["id"] == "fig2_5_grid")
    w = np.linspace(0.05, 3.0, 700)
    fig = Figure(figsize=(11, 4.5))
    ax, ax_s = fig.subplots(1, 2)
    for hs in grid["significant_wave_heights_m"]:
        for t1 in grid["mean_periods_T1_s"]:
            s = waves.spectrum("mpm", hs=hs, t1=t1)
            ax.plot(w, s.density(w), label=f"Hs = {hs} m, T1 = {t1} s")
            ax_s.plot(w, s.slope_density(w), label=f"Hs = {hs} m, T1 = {t1} s")
            report.compare(f"Fig 2.5 m0 (Hs {hs}, T1 {t1})", s.moment(0), hs**2 / 16, "eq 2.7: m0 = Hs^2/16", "m^2")
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("S(omega) [m^2 s]")
    ax.set_title("wave elevation (eq 2.7)")
    ax_s.set_xlabel("omega [rad/s]")
    ax_s.set_ylabel("S_slope(omega) = omega^4/g^2 S [rad^2 s]")
    ax_s.set_title("wave slope (eq 2.8)")
    for a in (ax, ax_s):
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.tight_layout()
    report.figure(fig, "fig2_5_mpm_spectra", "Fig 2.5: ITTC/MPM wave (eq 2.7) and wave slope (eq 2.8) spectra")


def _fig_2_6(report: Report) -> None:
    from matplotlib.figure import Figure

    s = waves.spectrum("mpm", hs=2.5, t1=8.0)
    f = waves.wave_field(s, n_components=50, omega_min=0.2, omega_max=2.0, discretisation="uniform", seed=2013)
    rec = f.time_series(0.05, 4001, with_slope=True)
    e, slope = rec.elevation, rec.slope_x
    t = 0.05 * np.arange(4001)
    k_amp = f.omega**2 / waves.G * f.amplitude  # slope amplitude k_i zeta_i (deep water), rad
    fig = Figure(figsize=(8, 6))
    a1, a2 = fig.subplots(2, 1)
    a1.stem(f.omega, f.amplitude, basefmt=" ", label="wave height zeta_i [m]")
    m2 = a1.stem(
        f.omega + 0.008, k_amp, linefmt="C1-", markerfmt="C1s", basefmt=" ", label="wave slope k_i zeta_i [rad]"
    )
    m2.markerline.set_markersize(4)
    a1.set_xlabel("omega [rad/s]")
    a1.set_ylabel("zeta_i [m], k_i zeta_i [rad]")
    a1.set_title("components zeta_i = sqrt(2 S(w_i) dw) (eq 2.12), 50 uniform on [0.2, 2] rad/s")
    a1.legend(fontsize=8)
    a2.plot(t, e, lw=0.8, label="wave height zeta(t) [m]")
    a2.plot(t, slope, lw=0.8, label="wave slope [rad]")
    a2.set_xlabel("t [s]")
    a2.set_ylabel("zeta(t) [m], slope [rad]")
    a2.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    report.figure(
        fig, "fig2_6_synthesis", "Fig 2.6: MPM Hs 2.5 m, T1 8 s: height and slope components and a 200 s realisation"
    )
    report.compare("Fig 2.6 sum zeta_i^2/2", f.variance(), 0.386675, "spec §1.5, 50 uniform comps", "m^2")
    report.compare("Fig 2.6 in-band m0 [0.2, 2]", s.moment_band(0, 0.2, 2.0), 0.386528, "spec §1.5", "m^2")
    report.compare("Fig 2.6 largest amplitude", float(f.amplitude.max()), 0.2604, "spec §1.5", "m")
    rep = f.repetition_period()
    report.text(
        f"The uniform grid (dw = {1.8 / 49:.5f} rad/s) repeats after 2 pi/dw = {rep:.1f} s (§8 #3); "
        "the 200 s record is shorter."
    )
    for sid, (hs, t1, a, b, wp, swp, wsl, ssl, tz, tp, _code) in SPEC_TABLE.items():
        sp = waves.spectrum("mpm", hs=hs, t1=t1)
        coef = sp.mpm_coefficients()
        assert coef is not None
        conv = f"spec §1.3 ({sid})"
        report.compare(f"A (Hs {hs}, T1 {t1})", coef.a, a, conv, "m^2 s^-4")
        report.compare(f"B (Hs {hs}, T1 {t1})", coef.b, b, conv, "s^-4")
        report.compare(f"w_p (Hs {hs}, T1 {t1})", sp.peak_frequency(), wp, conv, "rad/s")
        report.compare(f"S(w_p) (Hs {hs}, T1 {t1})", float(sp.density(np.array([wp]))[0]), swp, conv, "m^2 s")
        report.compare(f"slope peak w (T1 {t1})", sp.slope_peak_frequency(), wsl, conv, "rad/s")
        report.compare(
            f"S_slope(peak) (Hs {hs}, T1 {t1})", float(sp.slope_density(np.array([wsl]))[0]), ssl, conv, "rad^2 s"
        )
        report.compare(f"Tz (T1 {t1})", sp.zero_crossing_period(), tz, conv, "s")
        report.compare(f"Tp (T1 {t1})", sp.peak_period(), tp, conv, "s")


def _fig_2_9(report: Report) -> None:
    from matplotlib.figure import Figure

    w = np.linspace(0.0, 2.0, 800)
    fig = Figure(figsize=(7, 4.5))
    ax = fig.add_subplot()
    for speed_kn in (5.0, 10.0, 15.0, 20.0):
        for chi_deg in (0.0, 45.0, 90.0, 135.0, 180.0):
            if chi_deg not in (45.0, 135.0) and speed_kn != 15.0:
                continue
            u, chi = speed_kn * KNOT, math.radians(chi_deg)
            (line,) = ax.plot(
                w, waves.encounter_frequency(w, u, chi), lw=1, label=f"{speed_kn:g} kn, chi {chi_deg:g} deg"
            )
            ws = waves.singular_frequency(u, chi)
            if ws is not None and ws <= 2.0:
                ax.plot([ws], [0.5 * ws], "o", color=line.get_color())
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("wave frequency omega [rad/s]")
    ax.set_ylabel("encounter frequency omega_e [rad/s]")
    ax.set_ylim(-1.0, 3.5)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    report.figure(fig, "fig2_9_encounter", "Fig 2.9: encounter frequency (eq 2.19); dots: singular points w* (eq 2.22)")
    u, chi = 15 * KNOT, math.radians(45)
    report.compare(
        "w* (15 kn, chi 45 deg)", waves.singular_frequency(u, chi) or math.nan, 0.89893, "spec §1.7", "rad/s"
    )
    report.compare(
        "max w_e (15 kn, chi 45 deg)", waves.max_encounter_frequency(u, chi) or math.nan, 0.44946, "spec §1.7", "rad/s"
    )
    wp = waves.spectrum("mpm", hs=2.5, t1=7.5).peak_frequency()
    we = float(waves.encounter_frequency(np.array([wp]), 7.0, math.radians(135))[0])
    report.compare(
        "Fig 3.11 encounter frequency (SS5 peak, 7 m/s, 135 deg)",
        we,
        published()["text_claims"]["fig3_11_encounter_frequency_rad_s"],
        "eq 2.19 with /g (§8 #1), T = T1",
        "rad/s",
    )


def _table_2_2(report: Report) -> None:
    rows = [[r.code, r.description, r.hs_min, "> 14" if math.isinf(r.hs_max) else r.hs_max] for r in waves.wmo_table()]
    report.table(["code", "description", "Hs from [m]", "Hs to [m]"], rows, "Table 2.2 (lower-inclusive intervals)")
    checks = []
    for n in thesis_scenario("sea_states")["named"]:
        if "significant_wave_height_m" not in n:
            continue
        hs = n["significant_wave_height_m"]
        c = waves.sea_state_code(hs)
        label = {"frd_sea_state_3": 3, "frd_sea_state_5": 5, "fig3_4_slight": 3}.get(n["id"])
        checks.append([n["id"], hs, c.code, c.description, "-" if label is None else label])
        if label is not None:
            report.compare(
                f"WMO code of {n['id']} (Hs {hs} m)",
                c.code,
                label,
                "Table 2.2, [lo, hi)",
                "-",
                because=f"Table 2.2 puts Hs = {hs} m in code {c.code} ({c.description}); the thesis calls it sea state "
                f"{label} (spec section 8 #9)",
            )
    report.table(
        ["sea state", "Hs [m]", "code", "description", "thesis label"], checks, "Thesis sea states vs Table 2.2"
    )
    report.text(
        "§8 #9: the thesis' 'sea state 3' with Hs = 0.3 m is code 2 (smooth) by Table 2.2; 'sea state 5' with "
        "Hs = 2.5 m sits on the 4/5 boundary and is code 5 only with lower-inclusive intervals (the choice made here)."
    )


def run(report: Report) -> None:
    """Write Figs 2.5, 2.6, 2.9 and Table 2.2 with every number beside its reference."""
    report.text(__doc__ or "")
    report.heading("Fig 2.5: MPM spectra")
    _fig_2_5(report)
    report.heading("Fig 2.6: sum-of-sinusoids synthesis")
    _fig_2_6(report)
    report.heading("Fig 2.9: encounter frequency")
    _fig_2_9(report)
    report.heading("Table 2.2: WMO sea-state codes")
    _table_2_2(report)
