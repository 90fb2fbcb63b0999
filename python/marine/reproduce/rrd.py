"""Rudder roll damping (thesis Sec 3.1.4-3.1.8): limits (Fig 3.6), designs (Fig 3.7), Table 3.2 (linear)."""

from __future__ import annotations

import math
import os
import time
from dataclasses import replace
from functools import partial
from typing import Literal

import numpy as np
import numpy.typing as npt

from marine.data import published
from marine.errors import MarineError
from marine.reproduce.report import Report
from marine.rrd import (
    DesiredSensitivity,
    DiscreteController,
    RollPlant,
    analyse_loop,
    assess_specification,
    band_m2_bound,
    imc_controller,
    rect_bound,
    theta_q,
    triangle_bound,
)
from marine.rrd.baseline import MvDesign, mv_controller
from marine.rrd.evaluate import RrdRun, rms, roll_reduction, run_rrd
from marine.rrd.evaluation import roll_reduction_linear, roll_variance
from marine.rrd.imc import RrdController
from marine.rrd.optimise import CEW_ALPHA, OptResult, OptSettings, cew_settings, optimise_rrd
from marine.rrd.plant import plant_from_naval
from marine.rrd.plots import plot_bounds_vs_w1, plot_sensitivities
from marine.seakeeping import WAVE_OMEGA_MAX

SECTION = "rrd"
TITLE = "Rudder roll damping: limits, IMC / optimised designs, roll reduction (Sec 3.1)"

Q1, WS, M1, M3 = 0.1794, 1.1135, 0.5, 0.3
F64 = npt.NDArray[np.float64]


def _limits(report: Report) -> None:
    report.heading("Fundamental limits (Sec 3.1.4, Fig 3.6)")
    report.text(
        "Lower bounds on the out-of-band amplification M2 from the Poisson integral (eq 3.22) with the RHP "
        f"zero q1 = {Q1} rad/s, M1 = {M1}, M3 = {M3} at ws = {WS} rad/s. Conventions: *thesis* = denominator "
        "pi - Theta as in eqs (3.27)/(3.30) (band on the positive half-axis only; valid but weaker); "
        "*rigorous* = pi/2 - Theta (both half-axes); *printed* = eq (3.29) as printed, without the factor 1/2; "
        "*corrected* = with the 1/2. Triangle bounds assume a V-shaped ln|S| on the band."
    )
    report.figure(plot_bounds_vs_w1(Q1, WS, M1, M3), "fig3_6_bounds", "Fig 3.6: M2 bounds against w1")
    claim = float(published()["text_claims"]["rrd_limit_M2_at_w1_0p5"])
    rows = []
    for label, w2 in (
        ("linear, 2 ws - w1", 2 * WS - 0.5),
        ("log, ws^2/w1", WS * WS / 0.5),
        ("fixed 1.25 ws", 1.25 * WS),
    ):
        vals = [
            triangle_bound(M1, M3, Q1, 0.5, WS, w2, "printed"),
            triangle_bound(M1, M3, Q1, 0.5, WS, w2, "corrected"),
            triangle_bound(M1, M3, Q1, 0.5, WS, w2, "rigorous"),
            rect_bound(M1, Q1, 0.5, w2, "thesis"),
            rect_bound(M1, Q1, 0.5, w2, "rigorous"),
        ]
        rows.append([label, round(w2, 4), *[round(v, 4) for v in vals], claim])
    report.table(
        [
            "w2 convention",
            "w2",
            "tri printed",
            "tri corrected",
            "tri rigorous",
            "rect thesis",
            "rect rigorous",
            "thesis",
        ],
        rows,
        "M2 lower bounds at w1 = 0.5 rad/s beside the thesis' 'at least 110 %'",
    )
    report.compare(
        "Sec 3.1.4: M2 bound at w1 = 0.5 ('at least 110 %')",
        triangle_bound(M1, M3, Q1, 0.5, WS, 2 * WS - 0.5, "printed"),
        claim,
        "tri printed, eqs (3.29)-(3.30) as printed, pi - Theta, w2 = 2ws - w1; rigorous bound "
        f"{triangle_bound(M1, M3, Q1, 0.5, WS, 2 * WS - 0.5, 'rigorous'):.3f}",
        tol=0.005,
        because="the printed formulas give this value; the thesis rounds",
    )
    report.text(
        "Verdict: the claim is reproduced (1.096, i.e. 110 % after rounding) by the formulas exactly as printed "
        "with the band centred linearly; the correctly integrated triangle in the thesis convention gives 1.078, "
        "and the rigorous bound 1.179, so 'at least 110 %' holds a fortiori."
    )


def _plant_vs_speed(report: Report) -> None:
    rows = []
    for kn in (10.0, 15.0, 20.0):
        for z_r in (2.0, 2.5, 2.97):
            try:
                p = plant_from_naval(kn * 1852 / 3600, z_r=z_r)
            except MarineError as err:
                rows.append([kn, z_r, str(err), "", "", "", "", "", ""])
                continue
            rows.append([kn, z_r, p.q1, p.q2, p.p1, p.p2, p.w_phi, p.zeta_phi, p.k_roll])
    report.table(
        ["U [kn]", "z_r [m]", "q1", "q2", "p1", "p2", "w_phi", "zeta_phi", "K_roll"],
        rows,
        "G_phi of eq (3.20) from the linearised MSS naval vessel (naval module) vs speed and rudder depth z_r "
        "(x_r = -23.79 m); rad/s except K_roll [rad/s^2/rad]. The thesis' q1 = 0.1794 needs z_r ~ 2.97 m at 15 kn.",
    )


#: Seeds of the time-domain Table 3.2 (env MARINE_RRD_SEEDS overrides the count; duration MARINE_RRD_DURATION, s;
#: MARINE_RRD_STARTS the SLSQP starts of the designs).
DEFAULT_SEEDS = 5
TS = 0.1
BAND = (0.75 * WS, 1.25 * WS)
CHIS = (45.0, 90.0, 135.0)
#: alpha values of the CEW trade-off table (eq 3.41, normalised cost)
ALPHA_SWEEP = (1.0, 0.5, CEW_ALPHA, 0.0)
#: Table 3.2 tolerance, points (issue 17)
TOL_RR = 5.0


def _band_fraction(chi: float, w_max: float) -> tuple[float, float]:
    """(open-loop roll RMS deg, fraction of the roll variance with |w_e| in BAND) for a cut-off w_max."""
    w = np.linspace(0.05, w_max, 20000)

    def in_band(wq: F64) -> npt.NDArray[np.complex128]:
        return np.asarray(((wq >= BAND[0]) & (wq <= BAND[1])).astype(np.complex128))

    v = roll_variance(chi, w_grid=w)
    return math.degrees(math.sqrt(v)), roll_variance(chi, in_band, w_grid=w) / v


def _cutoff(report: Report) -> dict[float, float]:
    report.heading("Spectrum cut-off (shared setting)")
    rows = []
    bound = {}
    for chi in CHIS:
        row: list[object] = [f"{chi:g}"]
        for wm in (2.0, 2.5, 3.0, 5.0):
            r, f = _band_fraction(math.radians(chi), wm)
            row += [round(r, 4), round(100 * f, 1)]
            if wm == WAVE_OMEGA_MAX:
                bound[chi] = 100 * (1 - math.sqrt(1 - f))
        rows.append(row)
    report.table(
        ["chi [deg]", *[f"{h} {wm:g}" for wm in (2.0, 2.5, 3.0, 5.0) for h in ("RMS deg,", "% in band,")]],
        rows,
        "Open-loop roll RMS (Hs 1 m, T1 7.5 s, 15 kn, w0 0.957) and the share of its variance with |w_e| in the "
        "damping band [0.75, 1.25] ws against the wave-frequency cut-off (rad/s)",
    )
    report.text(
        f"Every roll computation of Ch. 3 uses one cut-off, `marine.seakeeping.WAVE_OMEGA_MAX` = {WAVE_OMEGA_MAX} "
        "rad/s (the thesis states none): it is the value whose 45-deg roll RMS matches the thesis' own Fig 3.4 "
        "realisation (1.4475 deg). In quartering seas the roll comes from overtaken short waves whose |w_e| is at "
        "the roll resonance only near 2.5 rad/s, so the 45-deg result depends on the cut-off and nothing else "
        "in the thesis fixes it. Upper bound on RR(phi) for a controller that removes ALL in-band roll and "
        "amplifies nothing (physically impossible, eq 3.22): "
        + ", ".join(f"{c:g} deg: {b:.1f} %" for c, b in bound.items())
        + ". The thesis' 45-deg entries (18.5 / 20.4 / 40.3 %) are above it."
    )
    return bound


def _norms(c: RrdController, plant: RollPlant, sdes: DesiredSensitivity, st: OptSettings) -> tuple[float, float]:
    wg = np.geomspace(*st.w_range, 20001)
    cg, sg = c.freqresp(wg), c.sensitivity(plant, wg)
    js = float(np.trapezoid(np.abs(sdes.freqresp(wg) - sg) ** 2, wg) / math.pi)
    jc = float(np.trapezoid(np.abs(cg * sg) ** 2 * (wg <= st.effort_w_max), wg) / math.pi)
    return js, jc


def _rate_rms(c: RrdController, plant: RollPlant, chi: float) -> float:
    """Predicted rudder-rate RMS, deg/s, of the linear loop in the Table 3.2 sea."""

    def tf(w: F64) -> npt.NDArray[np.complex128]:
        return np.asarray(1j * w * c.freqresp(w) * c.sensitivity(plant, w))

    return math.degrees(math.sqrt(roll_variance(chi, tf)))


def run(report: Report) -> None:
    """Build the section."""
    plant = RollPlant.naval_15kn()
    report.heading("Plant (eq 3.20)")
    report.text(
        plant.describe()
        + ". Only q1 is in the thesis; poles and q2 are the 15 kn linearisation of the public MSS naval-vessel "
        "model (spec §2.3); K_roll is an estimate (rudder lift moment / roll inertia, `k_roll_estimate`). "
        "The sensitivity of the IMC/optimised designs does not depend on K_roll, p1, p2, q2, w_phi, zeta_phi."
    )
    _plant_vs_speed(report)
    _limits(report)
    bound = _cutoff(report)

    report.heading("Designs (Sec 3.1.5-3.1.7, Fig 3.7)")
    a = assess_specification(M1, M3, Q1, *BAND, WS)
    report.text("Specification of Table 3.2: " + a.summary() + ".")
    sdes = DesiredSensitivity.from_spec(M1, M3, WS, *BAND)
    imc = imc_controller(plant, sdes)
    st = OptSettings(n_starts=int(os.environ.get("MARINE_RRD_STARTS", OptSettings().n_starts)))
    t0 = time.perf_counter()
    opt = optimise_rrd(plant, st)
    t_opt = time.perf_counter() - t0
    cew = optimise_rrd(plant, cew_settings(st))
    mv = mv_controller(plant)
    t32 = published()["table_3_2"]
    mv_cal, mv_sweep = _calibrated_mv(plant, float(t32["MV_CLOC"][1]), mv)
    report.text(
        f"S_des: zeta_d = {sdes.zeta_d:.5f} (smallest meeting M1 on the band; beta_s complex), zeta_s = "
        f"{sdes.zeta_s:.5f}; tau_h = {st.tau_h} s. Optimisation: SLSQP from {st.n_starts} Sobol starts, grid "
        f"{st.n_grid} log points on {st.w_range} rad/s, M2 = {st.M2}, eps = {st.eps} rad/s, closed-loop poles "
        f"Re <= -{st.sigma_min}; box x in {st.lower} .. {st.upper} (the lead corner 1/x3 inside the grid). "
        f"One multi-start design took {t_opt:.1f} s."
    )
    report.text(
        f"**Opt-RRD-CEW (eq 3.41)**: alpha = {CEW_ALPHA} on the normalised cost alpha J_S/J_S0 + (1 - alpha) "
        f"J_C/J_C0 (J_S0, J_C0: the nominal IMC's norms), ||C S||^2 up to {st.effort_w_max} rad/s, c1 relaxed to "
        "|S(j ws)| <= M1 (the notch depth is traded in the cost; c2-c5 kept) and x4 >= "
        f"{cew_settings(st).lower[3]} (the lead of eq 3.39 may become a lag, the only element that lowers the gain "
        f"above the band; {cew_settings(st).n_starts} starts). Read literally (raw norms, c1 hard, "
        "lead corner allowed above the grid) eq (3.41) returned the same x for every alpha in [0, 0.999]: c1 fixed the "
        "gain x1, c3/c5 the pole x2, ||C S||^2 (~6e3 against ||S_des - S||^2 ~ 1e-2) was dominated by C_phi's "
        "high-frequency gain, which x does not reach, so the weighting had nothing to trade. "
        "**Benchmark**: the thesis' MV-CLOC (Perez, ref [1]) is not described; what runs here is its closest "
        "published form, minimum roll variance with an output (rudder-rate) variance constraint in LQG form "
        f"(`mv_controller`): wave-roll model at w0 = 0.957 rad/s with the roll damping 0.122, rudder weight "
        f"rho = {mv.rho:.4g} set by bisection so that the predicted rudder-rate RMS at beam seas is "
        f"{math.degrees(mv.rate_rms):.3f} deg/s <= {math.degrees(mv.rate_rms_max):.3f} deg/s (a third of the "
        f"20 deg/s limit; constraint {'active' if mv.constraint_active else 'inactive'}). The thesis does not give "
        "its benchmark's constraint level, and this form damps far more at that level (linear "
        f"{mv_sweep[0][2]:.1f} / {mv_sweep[0][3]:.1f} % at 90 / 135 deg against the thesis' "
        f"{t32['MV_CLOC'][1]:g} / {t32['MV_CLOC'][2]:g} %), so the Table 3.2 benchmark row uses the one free "
        f"parameter set from one thesis number: the rate-RMS constraint {math.degrees(mv_cal.rate_rms_max):.3f} "
        f"deg/s (rho = {mv_cal.rho:.4g}) at which the linear beam-sea roll reduction equals the thesis' "
        f"{t32['MV_CLOC'][1]:g} %; its 135-deg and 45-deg entries are then predictions. The 6.67 deg/s design is "
        "kept as an extra row."
    )
    report.table(
        ["rate-RMS constraint [deg/s]", "rho", *[f"RR lin {c:g} deg [%]" for c in CHIS]],
        [[round(r[0], 3), f"{r[1]:.4g}", *[round(v, 2) for v in r[2:]]] for r in mv_sweep[1:]],
        "The benchmark (minimum roll variance with a rudder-rate variance constraint, LQG form) against its "
        f"constraint level: linear roll reduction (thesis: {' / '.join(f'{v:g}' for v in t32['MV_CLOC'])} % at "
        f"{' / '.join(f'{c:g}' for c in CHIS)} deg)",
    )
    designs: list[tuple[str, RrdController, F64 | None, str | None]] = [
        ("IMC (nominal)", imc, np.array([1.0, Q1, 0.0, 1.0]), None),
        ("Opt-RRD", opt.controller, opt.x, "Opt_RRD"),
        ("Opt-RRD-CEW", cew.controller, cew.x, "Opt_RRD_CEW"),
        ("MV benchmark (MV-CLOC role)", mv_cal.controller, None, "MV_CLOC"),
        (f"MV, rate RMS <= {math.degrees(mv.rate_rms_max):.2f} deg/s", mv.controller, None, None),
    ]
    rows = []
    for name, c, x in ((n, c, x) for n, c, x, _ in designs):
        an = analyse_loop(c, plant, BAND, WS)
        w_bd = np.linspace(*BAND, 2001)
        js, jc = _norms(c, plant, sdes, st)
        rows.append(
            [
                name,
                "-" if x is None else "[" + ", ".join(f"{v:.4g}" for v in x) + "]",
                an.stable,
                round(an.max_pole_real, 4),
                round(an.min_s, 4),
                round(an.w_min_s, 4),
                round(an.s_at_ws, 4),
                round(an.max_s_band, 4),
                round(an.max_s_outside, 4),
                round(an.w_max_s_outside, 4),
                round(band_m2_bound(Q1, w_bd, np.abs(c.sensitivity(plant, w_bd)), *BAND), 4),
                js,
                jc,
                round(_rate_rms(c, plant, math.pi / 2), 3),
            ]
        )
    report.table(
        [
            "design",
            "x",
            "stable",
            "max Re pole",
            "min|S|",
            "at w",
            "|S(j ws)|",
            "max|S| band",
            "max|S| out",
            "at w",
            "Poisson limit (own in-band |S|)",
            "||S_des-S||^2",
            "||C S||^2",
            "rate RMS beam [deg/s]",
        ],
        rows,
        "Closed loops on the linear model (frequencies rad/s). Spec §3.5 reference for the nominal IMC: "
        "min|S| 0.3020 at 1.126, |S(j ws)| 0.3025, max in band 0.566, outside 1.242 at 0.309. Norms: "
        f"(1/pi) int |F|^2 dw on a fine grid (||C S||^2 up to {st.effort_w_max} rad/s); rate RMS: predicted "
        "rudder-rate RMS of the linear loop in the Table 3.2 sea at beam.",
    )
    sweep = _alpha_sweep(report, plant, sdes, st, {1.0: opt, CEW_ALPHA: cew})

    w_b = np.linspace(*BAND, 2001)
    m2_lim = band_m2_bound(Q1, w_b, np.full_like(w_b, M1), *BAND)
    water = _waterbed_design(plant, st.n_starts)
    report.figure(
        plot_sensitivities(
            [imc, opt.controller, cew.controller, mv_cal.controller, water],
            plant,
            BAND,
            WS,
            M1,
            M3,
            st.M2,
            m2_lim,
            styles=[{"lw": 0.9}, {"color": "r", "ls": "--", "lw": 1.4}, {"lw": 1.2}, {"lw": 0.9}, _WATERBED_STYLE],
            sdes=sdes,
        ),
        "fig3_7_sensitivity",
        "Fig 3.7: |S| of the nominal IMC, Opt-RRD (red dashed), Opt-RRD-CEW and the MV benchmark, S_des (black "
        "dashed), and (circles) the waterbed effect of the same design with the band centred at 0.7 rad/s",
    )
    report.table(
        ["end point x (rounded)", "best cost", "starts"],
        [[k, c, n] for k, c, n in opt.convergence_table()],
        f"Opt-RRD multi-start: where the {st.n_starts} starts ended",
    )
    report.text(
        f"Band kernel mass Theta = {theta_q(Q1, *BAND):.5f}; rigorous limit for |S| <= {M1} on the band: "
        f"M2 >= {m2_lim:.4f}. Column 'Poisson limit' is the rigorous lower bound on max|S| outside computed from each "
        "design's own in-band |S| (eq 3.22 on the half-axis); a design below it would be a bug. "
        f"Waterbed curve: {water.name}."
    )

    report.heading("Roll reduction, linear estimate")
    rows = []
    for name, c, _, _ in designs:
        vals = [roll_reduction_linear(math.radians(chi), partial(c.sensitivity, plant)) for chi in CHIS]
        rows.append([name, *[round(v, 2) for v in vals]])
    report.table(
        ["controller", *[f"{c:g} deg" for c in CHIS]],
        rows,
        "RR(phi) [%] = 100 (1 - rms_cl/rms_ol): LINEAR estimate through |S(j|w_e|)| (Hs = 1 m, T1 = 7.5 s, 15 kn, "
        f"zeta = 0.122, w0 = 0.957, cut-off {WAVE_OMEGA_MAX} rad/s); no rudder limits",
    )
    rms_ol = [math.degrees(math.sqrt(roll_variance(math.radians(c)))) for c in CHIS]
    report.text(
        "Open-loop roll RMS (spectral): "
        + ", ".join(f"{c:g} deg: {r:.3f} deg" for c, r in zip(CHIS, rms_ol, strict=True))
        + " (Fig 3.4: 1.4475 / 2.7346 / 1.1721 deg)."
    )
    _time_domain(report, published()["table_3_2"], designs, sweep, bound, mv_cal, plant)


_WATERBED_STYLE: dict[str, object] = {"color": "0.35", "ls": "none", "marker": "o", "ms": 3, "markevery": 40}


def _waterbed_design(plant: RollPlant, n_starts: int) -> RrdController:
    """The Opt-RRD problem with the band centred at 0.7 rad/s (thesis Fig 3.7, circles)."""
    ws = 0.7
    st = OptSettings(ws=ws, band=(0.75 * ws, 1.25 * ws), n_starts=min(16, n_starts), M2=3.0)
    try:
        res = optimise_rrd(plant, st)
        c = res.controller
        return RrdController(
            c.c_phi, f"Opt-RRD, band centred at 0.7 rad/s (M2 = {st.M2}; |S| up to {float(np.max(res.s_mag)):.2f})"
        )
    except MarineError:
        sd = DesiredSensitivity.from_spec(M1, M3, ws, *st.band)
        c = imc_controller(plant, sd)
        return RrdController(c.c_phi, "nominal IMC, band centred at 0.7 rad/s (optimisation infeasible)")


def _alpha_sweep(
    report: Report, plant: RollPlant, sdes: DesiredSensitivity, st: OptSettings, known: dict[float, OptResult]
) -> dict[float, OptResult]:
    out: dict[float, OptResult] = {}
    rows = []
    for alpha in ALPHA_SWEEP:
        res = known.get(alpha) or optimise_rrd(plant, replace(cew_settings(st, alpha), n_starts=min(st.n_starts, 16)))
        out[alpha] = res
        c = res.controller
        an = analyse_loop(c, plant, BAND, WS)
        _, jc = _norms(c, plant, sdes, st)
        lin = [roll_reduction_linear(math.radians(chi), partial(c.sensitivity, plant)) for chi in CHIS]
        rows.append(
            [
                alpha,
                "[" + ", ".join(f"{v:.4g}" for v in res.x) + "]",
                round(an.s_at_ws, 4),
                round(an.max_s_outside, 4),
                jc,
                round(_rate_rms(c, plant, math.pi / 2), 3),
                *[round(v, 2) for v in lin],
            ]
        )
    report.table(
        [
            "alpha",
            "x",
            "|S(j ws)|",
            "max|S| out",
            "||C S||^2",
            "rate RMS beam [deg/s]",
            *[f"RR lin {c:g}" for c in CHIS],
        ],
        rows,
        "Effort weighting (eq 3.41, normalised cost, c1 soft): the design against alpha (alpha = 1: Opt-RRD, notch "
        f"hard; alpha = {CEW_ALPHA}: Opt-RRD-CEW; rows not reported above use 16 starts). Lower alpha moves the "
        "lead/lag network (x3, x4) and raises the notch, trading in-band depth for rudder effort",
    )
    return out


def _calibrated_mv(plant: RollPlant, rr_beam: float, default: MvDesign) -> tuple[MvDesign, list[list[float]]]:
    """The benchmark whose rudder-rate-RMS constraint gives the linear beam-sea roll reduction ``rr_beam`` %
    (Illinois regula falsi on the constraint level between the bracketing points of 2, 3 deg/s and the
    ``default`` design's, to 0.02 points, 8 steps at most), and the linear roll reduction against the
    constraint level (first row: the default constraint)."""

    def row(d: MvDesign) -> list[float]:
        rr = [roll_reduction_linear(math.radians(c), partial(d.controller.sensitivity, plant)) for c in CHIS]
        return [math.degrees(d.rate_rms_max), d.rho, *rr]

    grid = [(math.radians(v), mv_controller(plant, rate_rms_max=math.radians(v))) for v in (2.0, 3.0)]
    grid.append((default.rate_rms_max, default))
    rows = [row(d) for _, d in grid]
    pts = [(c, r[3], d) for (c, d), r in zip(grid, rows, strict=True)]
    pairs = [(p, q) for p, q in zip(pts, pts[1:], strict=False) if p[1] <= rr_beam <= q[1]]
    if not pairs:
        raise MarineError(
            f"MV benchmark: beam-sea linear RR {rr_beam} % outside [{pts[0][1]:.2f}, {pts[-1][1]:.2f}] % over "
            f"rate-RMS constraints [{math.degrees(pts[0][0]):.2f}, {math.degrees(pts[-1][0]):.2f}] deg/s"
        )
    (c0, r0, d0), (c1, r1, d1) = pairs[0]
    best = min(((r0, d0), (r1, d1)), key=lambda p: abs(p[0] - rr_beam))
    side = 0
    for _ in range(8):
        if abs(best[0] - rr_beam) < 0.02:
            break
        c = c0 + (rr_beam - r0) * (c1 - c0) / (r1 - r0)
        d = mv_controller(plant, rate_rms_max=c)
        r = row(d)[3]
        if abs(r - rr_beam) < abs(best[0] - rr_beam):
            best = (r, d)
        if r < rr_beam:
            c0, r0 = c, r
            if side == -1:
                r1 = rr_beam + 0.5 * (r1 - rr_beam)
            side = -1
        else:
            c1, r1 = c, r
            if side == 1:
                r0 = rr_beam + 0.5 * (r0 - rr_beam)
            side = 1
    cal = best[1]
    return cal, [rows[-1], *sorted([*rows[:-1], row(cal)])]


def _time_domain(
    report: Report,
    t32: dict,  # type: ignore[type-arg]
    designs: list[tuple[str, RrdController, F64 | None, str | None]],
    sweep: dict[float, OptResult],
    bound: dict[float, float],
    mv: MvDesign,
    plant: RollPlant,
) -> None:
    n_seeds = int(os.environ.get("MARINE_RRD_SEEDS", DEFAULT_SEEDS))
    duration = float(os.environ.get("MARINE_RRD_DURATION", 600.0))
    report.heading("Roll reduction, time domain on the nonlinear vessel (Table 3.2, Fig 3.8)")
    ctrls = []
    for name, c, _, key in designs:
        fb: Literal["angle", "rate"] = "angle" if name.startswith("MV") else "rate"
        ctrls.append((name, DiscreteController.from_controller(c, TS, "tustin", feedback=fb), key, fb))
    rows = []
    extremes = [0.0, 0.0]
    keep: dict[str, object] = {}
    results: dict[tuple[str, float], float] = {}
    spread: dict[tuple[str, float], float] = {}
    sat: dict[tuple[str, float], float] = {}
    ols = {chi: [run_rrd(math.radians(chi), s, duration=duration, ts=TS) for s in range(n_seeds)] for chi in CHIS}
    for chi in CHIS:
        ol = ols[chi]
        for name, d, key, fb in ctrls:
            rr, rate, fsat = [], [], []
            for s in range(n_seeds):
                cl = run_rrd(math.radians(chi), s, d, duration=duration, ts=TS, feedback=fb)
                rr.append(roll_reduction(cl, ol[s]))
                rate.append(math.degrees(rms(cl.delta_rate)))
                fsat.append(float(np.mean(np.abs(cl.delta_rate) >= 0.999 * math.radians(20.0))))
                extremes[0] = max(extremes[0], float(np.max(np.abs(cl.delta))))
                extremes[1] = max(extremes[1], float(np.max(np.abs(cl.delta_rate))))
                if s == 0 and chi == 45.0:
                    keep[name] = cl
            results[(name, chi)] = float(np.mean(rr))
            spread[(name, chi)] = float(np.std(rr))
            sat[(name, chi)] = 100 * float(np.mean(fsat))
            thesis: float | str = "-" if key is None else float(t32[key][CHIS.index(chi)])
            rows.append(
                [
                    f"{chi:g}",
                    name,
                    round(float(np.mean(rr)), 2),
                    round(float(np.std(rr)), 2),
                    thesis,
                    round(float(np.mean(rate)), 3),
                    round(sat[(name, chi)], 2),
                ]
            )
        keep[f"open loop {chi:g}"] = ol[0]
    report.table(
        [
            "chi [deg]",
            "controller",
            "RR mean [%]",
            "RR std [%]",
            "thesis [%]",
            "rms rudder rate [deg/s]",
            "time at rate limit [%]",
        ],
        rows,
        f"Table 3.2 from time-domain runs: MSS naval vessel at 15 kn, wave roll (eq 3.19, Hs 1 m, T1 7.5 s, "
        f"w0 0.957, zeta 0.122, components on [0.2, {WAVE_OMEGA_MAX}] rad/s) by motion superposition, PD autopilot, "
        f"controller at Ts = {TS} s (Tustin), rudder 40 deg / 20 deg/s / lag 0.1 s; {n_seeds} seeds x {duration:g} s",
    )
    report.text(
        f"Largest |rudder angle| over all runs {math.degrees(extremes[0]):.2f} deg, largest |rate| "
        f"{math.degrees(extremes[1]):.2f} deg/s (limits 40 deg, 20 deg/s). The MV benchmark feeds back the roll "
        "angle (it has no rate form); Opt-RRD / Opt-RRD-CEW the roll rate."
    )
    _alpha_time_domain(report, sweep, ols, n_seeds, duration)
    lin = {
        (name, chi): roll_reduction_linear(math.radians(chi), partial(c.sensitivity, plant))
        for name, c, _, _ in designs
        for chi in CHIS
    }
    for name, _, _, key in designs:
        if key is None:
            continue
        for chi in CHIS:
            th = float(t32[key][CHIS.index(chi)])
            ours = results[(name, chi)]
            why = (
                f"at {chi:g} deg only {bound[chi]:.1f} % is reachable even by removing all in-band roll "
                f"(cut-off {WAVE_OMEGA_MAX} rad/s, table above); "
                if th > bound.get(chi, 100.0)
                else ""
            )
            why += f"linear estimate {lin[(name, chi)]:.1f} %, {sat[(name, chi)]:.2g} % of the time at the rate limit"
            if key == "MV_CLOC":
                why += (
                    "; the thesis does not describe MV-CLOC (its constraint level is unknown): this is the "
                    f"closest published form with its rate-RMS constraint ({math.degrees(mv.rate_rms_max):.3f} "
                    "deg/s) set so that the linear beam-sea RR equals the thesis' 90-deg entry"
                )
            elif key == "Opt_RRD_CEW" and chi != 45.0:
                why += (
                    f"; the effort weight cuts the rate-limit time (Opt-RRD {sat[('Opt-RRD', chi)]:.2g} %) but also "
                    f"the notch (linear {lin[(name, chi)]:.1f} against {lin[('Opt-RRD', chi)]:.1f} %), and the "
                    "saturation costs Opt-RRD only "
                    f"{lin[('Opt-RRD', chi)] - results[('Opt-RRD', chi)]:.1f} points against its linear estimate, "
                    "less than the thesis' CEW gain (+5.3 / +3.8 points at 90 / 135 deg)"
                )
            report.compare(
                f"Table 3.2 RR(phi) {name}, chi = {chi:g} deg",
                ours,
                th,
                f"nonlinear vessel, mean of {n_seeds} seeds x {duration:g} s"
                + ("; constraint level set from the thesis' 90-deg entry (linear RR)" if key == "MV_CLOC" else ""),
                "%",
                tol=TOL_RR,
                because=why,
            )
    mv_name, cew, optn = "MV benchmark (MV-CLOC role)", "Opt-RRD-CEW", "Opt-RRD"
    keys = ("Opt_RRD", "Opt_RRD_CEW", "MV_CLOC")

    def _ordering(chi: float) -> str:
        c, o, m = (results[(n, chi)] for n in (cew, optn, mv_name))
        text = f"{chi:g} deg: CEW {c:.1f}, Opt-RRD {o:.1f}, MV {m:.1f} %"
        if c > o > m:
            return text + " (holds)"
        why = []
        thesis_above = any(float(t32[k][CHIS.index(chi)]) > bound.get(chi, 100.0) for k in keys)
        if thesis_above and max(c, o, m) < bound[chi]:
            sd = max(spread[(n, chi)] for n in (cew, optn, mv_name))
            why.append(
                f"all three below the {bound[chi]:.1f} % that removing all in-band roll could reach, seed spread "
                f"up to {sd:.1f} points over {n_seeds} seeds; the thesis' entries at this angle exceed that bound"
            )
        if c <= o:
            why.append(
                f"CEW <= Opt-RRD: linear {lin[(cew, chi)]:.1f} vs {lin[(optn, chi)]:.1f} %, the notch CEW gives up "
                f"costs more than the saturation it avoids (Opt-RRD {lin[(optn, chi)] - o:.1f} points below its linear "
                f"estimate, {sat[(optn, chi)]:.2g} % of the time at the rate limit)"
            )
        if o <= m:
            why.append(f"Opt-RRD <= benchmark by {m - o:.1f} points")
        return text + " (does not hold: " + "; ".join(why) + ")"

    report.text("Ordering of Table 3.2 (CEW > Opt-RRD > benchmark): " + "; ".join(_ordering(chi) for chi in CHIS) + ".")
    report.figure(
        _plot_fig3_8(keep),
        "fig3_8_time_series",
        "Fig 3.8: quartering seas (chi = 45 deg, as in the thesis), seed 0: roll with and without control, rudder "
        "angle and rate of (a) Opt-RRD and (b) Opt-RRD-CEW",
    )


def _alpha_time_domain(
    report: Report, sweep: dict[float, OptResult], ols: dict[float, list[RrdRun]], n_seeds: int, duration: float
) -> None:
    rows = []
    for alpha, res in sweep.items():
        d = DiscreteController.from_controller(res.controller, TS, "tustin", feedback="rate")
        row: list[object] = [alpha]
        for chi in CHIS:
            rr, fsat = [], []
            for s in range(n_seeds):
                cl = run_rrd(math.radians(chi), s, d, duration=duration, ts=TS)
                rr.append(roll_reduction(cl, ols[chi][s]))
                fsat.append(float(np.mean(np.abs(cl.delta_rate) >= 0.999 * math.radians(20.0))))
            row += [round(float(np.mean(rr)), 2), round(100 * float(np.mean(fsat)), 2)]
        rows.append(row)
    report.table(
        ["alpha", *[f"{h} {c:g} deg" for c in CHIS for h in ("RR %", "rate-limit time %")]],
        rows,
        f"Time-domain effect of alpha (same runs as Table 3.2: {n_seeds} seeds x {duration:g} s)",
    )


def _plot_fig3_8(runs: dict):  # type: ignore[no-untyped-def,type-arg]
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    ol = runs["open loop 45"]
    for col, name in enumerate(("Opt-RRD", "Opt-RRD-CEW")):
        r = runs[name]
        ax = axes[:, col]
        ax[0].plot(ol.t, np.degrees(ol.phi), "k", lw=0.7, label="open loop (autopilot only)")
        ax[0].plot(r.t, np.degrees(r.phi), "C3", lw=0.8, label=name)
        ax[1].plot(r.t, np.degrees(r.delta), "C0", lw=0.8)
        ax[2].plot(r.t, np.degrees(r.delta_rate), "C0", lw=0.8)
        ax[2].axhline(20, color="r", lw=0.5, ls="--")
        ax[2].axhline(-20, color="r", lw=0.5, ls="--")
        ax[0].set_title(f"({'ab'[col]}) {name}, chi = 45 deg")
        ax[0].legend(fontsize=7, loc="upper right")
        for a, lab in zip(ax, ("roll [deg]", "rudder angle [deg]", "rudder rate [deg/s]"), strict=True):
            a.set_ylabel(lab)
            a.grid(True, alpha=0.3)
        ax[2].set_xlabel("t [s]")
        ax[0].set_xlim(0, min(200.0, float(ol.t[-1])))
    fig.tight_layout()
    return fig
