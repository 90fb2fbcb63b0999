"""Sec 3.1.2: 1-DOF roll seakeeping model, roll RAO (Fig 3.2), roll spectra (Fig 3.3) and roll
realisations (Fig 3.4) of the naval vessel at 15 kn."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from marine import seakeeping as sk
from marine import waves
from marine.data import published, thesis_scenario
from marine.reproduce.report import Report

SECTION = "seakeeping"
TITLE = "Sec 3.1.2 - roll seakeeping model: RAO, roll spectra and realisations (Figs 3.2-3.4)"

CHI_DEG = (45.0, 90.0, 135.0)
U = 15.0 * sk.KNOT  # 15 kn, m/s
RHO = waves.RHO_WATER  # [ASSUMED] sea water (1025 kg/m^3); w0 does not depend on it
SEED = 20130101  # root seed of the realisations
DURATION = 200.0  # s, as Fig 3.4
H = 0.1  # s, output step of the realisations
# wave-frequency grid up to the shared cut-off, rad/s (repeats after 2 pi/dw ~ 2560 s)
OMEGA = np.linspace(0.05, sk.WAVE_OMEGA_MAX, 1000)
N_SEEDS = 40  # realisations used for the spread of the 200 s RMS

F64 = npt.NDArray[np.float64]


def _hull() -> tuple[sk.LinearRoll, dict[str, Any]]:
    d = thesis_scenario("naval_vessel_mss_data")["main_particulars"]
    zeta = sk.zeta_from_speed(U)
    model = sk.LinearRoll.from_hull(d["GMt_m"], d["BOA_m"], d["displacement_m3"], zeta, RHO)
    return model, d


def _realisations(model: sk.LinearRoll, s_elev: F64, chi: float, seeds: range) -> tuple[F64, list[float]]:
    n = int(round(DURATION / H)) + 1
    rms = []
    first = np.zeros(n)
    for k, seed in enumerate(seeds):
        amp, eps = sk.components_from_spectrum(OMEGA, s_elev, seed)
        phi = sk.roll_time_series(OMEGA, amp, eps, model.w0, model.zeta, H, n, np.array([chi]), np.array([U]))
        if k == 0:
            first = phi
        rms.append(float(np.sqrt(np.mean(phi**2))))
    return first, rms


def run(report: Report) -> None:
    """Regenerate Figs 3.2-3.4 and the Fig 3.4 RMS values."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    model, d = _hull()
    w0, zeta = model.w0, model.zeta
    report.text(
        f"""
Linear roll model of eqs (3.6)-(3.10) with the public MSS naval-vessel data (`navalvessel.m`:
GM_t = {d["GMt_m"]} m, B_OA = {d["BOA_m"]} m, Vol = {d["displacement_m3"]} m^3; the thesis' vessel
data section is missing, spec §2.2), k_roll = 0.35 B_OA, I_add = 0.3 I, rho = {RHO} kg/m^3 [assumed].
This gives **w0 = {w0:.5f} rad/s** and, at 15 kn, zeta = {zeta:.4f} (Table 3.1, linear
interpolation). The RRD design of Sec 3.1.4 uses w_s = 1.1135 rad/s for the same ship (the
manoeuvring-model roll frequency); Figs 3.2-3.4 are reproduced with w0 = 0.957 (spec §8 #5).

Conventions: RAO per unit wave **slope** (eq 3.16), so spectra and realisations use the slope
spectrum S_slope = w^4/g^2 S (spec §8 #4); MPM spectrum with A = 172.75 Hs^2/T1^4 (module
`marine.waves`); components on the wave-frequency grid {OMEGA[0]:.2f}-{OMEGA[-1]:.1f} rad/s
({OMEGA.size} points), mapped pairwise to w_e = w - w^2 U cos(chi)/g with the sign of w_e kept.
Encounter angle chi: 0 = following, 90 deg = beam, 180 deg = head seas (Fig 2.8).
"""
    )
    report.table(
        ["quantity", "value", "unit"],
        [
            ["a = 1.3 rho Vol (0.35 B)^2", model.a, "kg m^2"],
            ["b = 2 zeta sqrt(c a)", model.b, "N m s/rad"],
            ["c = rho g Vol GM_t", model.c, "N m/rad"],
            ["w0", w0, "rad/s"],
            ["zeta (15 kn)", zeta, "-"],
            ["K = 1/c", model.gain, "rad/(N m)"],
        ],
        caption="Linear roll coefficients (eqs 3.8-3.10)",
    )

    # ---------------------------------------------------------------- Fig 3.2
    w = np.linspace(0.05, 2.5, 800)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for chi_deg in CHI_DEG:
        r = sk.roll_rao(w, np.radians(chi_deg), U, w0, zeta)
        ax1.plot(w, np.degrees(np.abs(r)) ** 2, label=f"chi = {chi_deg:.0f} deg")
        ax2.plot(w, np.degrees(np.angle(r)))
    ax1.set_ylabel("|R_phi|^2 [(deg/rad)^2]")
    ax1.legend()
    ax2.set_ylabel("arg R_phi [deg]")
    ax2.set_xlabel("wave frequency w [rad/s]")
    report.figure(
        fig,
        "fig3_2_roll_rao",
        "Fig 3.2: roll RAO per unit wave slope (eq 3.16) at 15 kn; |R|^2 in (deg per rad of slope)^2 "
        "(the thesis' axis label says [deg/m]^2); resonance |R| = sin(chi)/(2 zeta) where w_e = w0",
    )
    peak = (np.degrees(1.0) / (2 * zeta)) ** 2
    report.text(f"Beam-sea resonance peak |R|^2 = (180/pi / (2 zeta))^2 = {peak:.4g} (deg/rad)^2.")

    # ---------------------------------------------------------------- Fig 3.3
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    rows = []
    for ax, t1, tag in zip(axes, (7.5, 10.0), ("a", "b"), strict=True):
        s_elev = waves.spectrum("mpm", 1.0, t1=t1).density(OMEGA)
        for chi_deg in CHI_DEG:
            chi = np.radians(chi_deg)
            spec = sk.roll_spectrum(OMEGA, s_elev, chi, U, w0, zeta)
            we, s_w = spec.omega_e, spec.s_phi_wave
            ax.plot(we, np.degrees(np.degrees(s_w)), label=f"chi = {chi_deg:.0f} deg")
            rows.append([f"({tag}) T1 = {t1} s", chi_deg, np.degrees(sk.roll_rms(OMEGA, s_elev, chi, U, w0, zeta))])
        ax.set_title(f"({tag}) Hs = 1 m, T1 = {t1} s")
        ax.set_xlabel("encounter frequency w_e [rad/s]")
        ax.set_ylabel("S_phi [deg^2 s/rad]")
        ax.set_xlim(-0.5, 3.0)
        ax.legend()
    report.figure(
        fig,
        "fig3_3_roll_spectra",
        "Fig 3.3: roll spectra |R|^2 S_slope (eq 3.1) at 15 kn, values per unit wave frequency "
        "plotted at the pairwise-mapped encounter frequency (negative w_e kept)",
    )
    report.table(
        ["case", "chi [deg]", "spectral roll RMS [deg]"], rows, caption="Spectral roll RMS (Fig 3.3 sea states)"
    )

    # ---------------------------------------------------------------- Fig 3.4
    thesis_rms = published()["text_claims"]["fig3_4_roll_rms_deg"]
    s_elev = waves.spectrum("mpm", 1.0, t1=7.5).density(OMEGA)
    t = np.arange(int(round(DURATION / H)) + 1) * H
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    table = []
    for ax, chi_deg, rms_thesis in zip(axes, CHI_DEG, thesis_rms, strict=True):
        chi = np.radians(chi_deg)
        phi, rms = _realisations(model, s_elev, chi, range(SEED, SEED + N_SEEDS))
        spectral = np.degrees(sk.roll_rms(OMEGA, s_elev, chi, U, w0, zeta))
        rms_deg = np.degrees(rms)
        ax.plot(t, np.degrees(phi))
        ax.set_ylabel("phi [deg]")
        ax.set_title(f"chi = {chi_deg:.0f} deg, RMS = {rms_deg[0]:.4f} deg (seed {SEED})")
        lo, hi = np.percentile(rms_deg, [5, 95])
        table.append([chi_deg, rms_thesis, rms_deg[0], spectral, lo, hi])
        inside = "contains" if lo <= rms_thesis <= hi else "does not contain"
        report.compare(
            f"Fig 3.4 roll RMS, chi = {chi_deg:.0f} deg (one 200 s realisation)",
            rms_deg[0],
            rms_thesis,
            convention=f"w0 = {w0:.4f}, zeta = {zeta:.4f}, seed {SEED}",
            unit="deg",
            because=f"a single 200 s record is random: the 5-95 % range of its RMS over {N_SEEDS} seeds is "
            f"{lo:.3f}-{hi:.3f} deg, which {inside} the thesis' single record (row below: the expected value)",
        )
        report.compare(
            f"roll RMS, chi = {chi_deg:.0f} deg (spectral, expected value)",
            spectral,
            rms_thesis,
            convention="sqrt(int |R|^2 S_slope dw) vs the thesis' single realisation",
            unit="deg",
        )
    axes[-1].set_xlabel("t [s]")
    report.figure(
        fig,
        "fig3_4_roll_realisations",
        "Fig 3.4: 200 s roll realisations (eq 3.19), Hs = 1 m, T1 = 7.5 s, 15 kn",
    )
    report.table(
        ["chi [deg]", "thesis RMS", "ours (1 realisation)", "spectral RMS", "5 % of 200 s RMS", "95 % of 200 s RMS"],
        table,
        caption=f"Roll RMS [deg]: the thesis' single 200 s realisations beside ours, the spectral value and the "
        f"5-95 % range of the 200 s RMS over {N_SEEDS} seeds",
    )
    report.text(
        "A 200 s record of a 0.3-0.45 rad/s narrow-band process has a sampling spread of several "
        "per cent; the thesis' values are single realisations, so agreement within that spread is "
        "what can be expected (the spectral values match the thesis within 0.7 % at all three angles with the "
        "2.5 rad/s cut-off)."
    )
