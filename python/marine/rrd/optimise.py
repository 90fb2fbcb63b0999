"""Optimised rudder-roll-damping controllers OPT-RRD and OPT-RRD-CEW (thesis Sec 3.1.7, eqs 3.36-3.41).

The tuned controller C_x of eq (3.39) has four parameters x = [x1, x2, x3, x4] (gain factor,
controller pole replacing q1, lead time constant, lead ratio). Its loop gain depends on x, q1,
S_des and tau_h only (:func:`marine.rrd.imc.loop_gain`), so everything below is evaluated in
closed form on a frequency grid with analytic gradients.

Problem (eqs 3.36-3.37, 3.40-3.41), all sup-norm constraints sampled on the grid (smooth
pointwise form, one inequality per frequency; the 4 decision variables keep SLSQP's QP small)::

    min_x  J(x) = alpha ||S_des - S_x||^2 / J_S0 + (1 - alpha) ||C_x S_x||^2 / J_C0   (alpha = 1: OPT-RRD)
    c1: |S_x(j ws)| <= M3   (OPT-RRD; OPT-RRD-CEW: <= M1, notch depth traded in the cost)
    c2: |S_x(j w)| >= |S_x(j ws)|  for w in [0.5 ws, 2 ws] \\ [ws - eps, ws + eps]  (min near ws)
    c3: |S_x(j w)| <= M1 on [w1, w2]
    c4: |S_x(j w)| <= M2 outside [w1, w2]
    c5: closed-loop poles: max Re <= -sigma_min (stability with a margin)

J_S0, J_C0: the two norms of the nominal IMC design (``cost_scale``); ||C S||^2 integrated up to
``effort_w_max``. Why the CEW problem differs from a literal reading of eq (3.41) (where every
alpha in [0, 0.999] gave the same design): with c1 hard, c1 fixes the loop gain x1 and c3/c5 the
pole x2, and the raw effort norm (~6e3) swamps the shaping term (~1e-2) and is dominated by the
high-frequency gain of C_phi, which x does not reach; the effort weighting then has nothing to
trade (docs/decisions/rrd.md has the numbers).

Norms: ``||F||^2 = (1/pi) int_{w_lo}^{w_hi} |F(jw)|^2 dw`` (the H2 norm restricted to the grid range),
trapezoid rule on a log-spaced grid. Settings the thesis does not give are in
:class:`OptSettings` with their documented defaults. Multi-start from a scrambled Sobol set.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize
from scipy.stats import qmc

from marine import checks
from marine.errors import ConfigError, SolverError
from marine.rrd.imc import TAU_H_DEFAULT, DesiredSensitivity, RrdController, _check_x, imc_controller
from marine.rrd.plant import RollPlant

F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]

__all__ = [
    "CEW_ALPHA",
    "CEW_LOWER_X4",
    "CEW_STARTS",
    "OptResult",
    "OptSettings",
    "StartOutcome",
    "cew_settings",
    "optimise_rrd",
]

#: [ASSUMED] control-effort weight alpha of eq (3.41) used for OPT-RRD-CEW, on the normalised cost
#: (``OptSettings.cost_scale = "nominal"``): 10 % on the shaping term, 90 % on the effort term.
CEW_ALPHA = 0.1


@dataclass(frozen=True)
class OptSettings:
    """Settings of the OPT-RRD problem. Defaults marked [ASSUMED] are not given in the thesis.

    Parameters
    ----------
    M1, M3 : in-band peak and notch depth, - (Sec 3.1.8: 0.5, 0.3)
    ws : notch frequency, rad/s (Sec 3.1.8: 1.1135)
    band : damping band [w1, w2], rad/s (Sec 3.1.8: [0.75 ws, 1.25 ws])
    M2 : [ASSUMED] out-of-band peak allowed by c4, - (1.2: below the nominal IMC's 1.242 and above
        the rigorous limit 1.040 of this band)
    eps : [ASSUMED] half-width of the window of c2 around ws, rad/s (0.05)
    tau_h : [ASSUMED] high-frequency pole of eq (3.34), s (0.05)
    alpha : weight of eq (3.41); 1.0 = OPT-RRD (eq 3.40). [ASSUMED] ``CEW_ALPHA`` = 0.1 for
        OPT-RRD-CEW on the normalised cost (``cost_scale``); the constraints c2-c5 keep the band
        specification, so the effort term moves the lead/lag network and the notch depth
    w_range, n_grid : [ASSUMED] log grid of the norms and of c4, rad/s ((0.01, 10), 400 points)
    n_band : points on the band (c3), linear spacing (61)
    n_con : [ASSUMED] log grid of c2 and c4 over ``w_range`` (150 points)
    ks_rho : sharpness of the smooth maximum that aggregates each sampled sup-constraint (2000 in
        units of 1/|S|^2: conservative by at most ln(n)/rho ~ 0.003 in |S|^2)
    sigma_min : [ASSUMED] stability margin of c5, 1/s (0.03: closed-loop time constants <= 33 s,
        about the slowest plant pole 0.0401; without it x2 -> 0 and x1 -> inf along a ridge)
    lower, upper : [ASSUMED] box on x ([0.05, 0.005, 0.1, 1] .. [20, 2, 20, 20]); x4 >= 1 keeps the lead
        network of Sec 3.1.7, x3 >= 1/w_range[1] keeps its zero corner 1/x3 inside the frequency grid
        (with x3 -> 0 the lead leaves the grid and x4 has no effect on anything the cost or constraints
        see). :func:`cew_settings` lowers x4 to ``CEW_LOWER_X4`` (a lead-lag network)
    cost_scale : ``"nominal"`` (default): each term of eq (3.41) divided by its value for the nominal
        IMC design x = [1, q1, 0, 1], so that alpha weighs comparable numbers; ``"raw"``: eq (3.41)
        literally (||C S||^2 ~ 6e3 against ||S_des - S||^2 ~ 1e-2: any alpha < 1 - 1e-5 is then
        effort-dominated). ``"nominal"`` is eq (3.41) with alpha_raw = (alpha/J_S0) /
        (alpha/J_S0 + (1 - alpha)/J_C0), i.e. a re-parametrisation of alpha, not a new cost
    effort_w_max : upper end of the ||C S||^2 integral, rad/s ([ASSUMED] 3.0: the encounter frequencies
        of the wave roll, which the rudder has to answer; above them |C S| is the high-frequency
        gain of C_phi up to 1/tau_h, which no x changes and which only adds a constant)
    notch : ``"soft"`` (default): with alpha < 1, c1 becomes |S(j ws)| <= M1 and the notch depth is left
        to the cost, so effort can trade against it (Sec 3.1.7: the CEW weighting exists to avoid
        rudder saturation); ``"hard"``: c1 as printed for every alpha. With alpha = 1 c1 is always
        |S(j ws)| <= M3
    n_starts : number of Sobol starting points (64)
    seed : seed of the scrambled Sobol set
    maxiter, ftol : SLSQP options
    """

    M1: float = 0.5
    M3: float = 0.3
    ws: float = 1.1135
    band: tuple[float, float] = (0.75 * 1.1135, 1.25 * 1.1135)
    M2: float = 1.2
    eps: float = 0.05
    tau_h: float = TAU_H_DEFAULT
    alpha: float = 1.0
    w_range: tuple[float, float] = (0.01, 10.0)
    n_grid: int = 400
    n_band: int = 61
    n_con: int = 150
    ks_rho: float = 2000.0
    sigma_min: float = 0.03
    lower: tuple[float, float, float, float] = (0.05, 0.005, 0.1, 1.0)
    upper: tuple[float, float, float, float] = (20.0, 2.0, 20.0, 20.0)
    cost_scale: Literal["nominal", "raw"] = "nominal"
    effort_w_max: float = 3.0
    notch: Literal["soft", "hard"] = "soft"
    effort: Literal["angle", "rate"] = "angle"
    n_starts: int = 64
    seed: int = 20130121
    maxiter: int = 200
    ftol: float = 1e-10

    def __post_init__(self) -> None:
        if not (0 < self.M3 < self.M1 < 1 < self.M2 and math.isfinite(self.M2)):
            raise ConfigError(f"M1, M2, M3: expected 0 < M3 < M1 < 1 < M2, got {self.M1}, {self.M2}, {self.M3}")
        w1, w2 = self.band
        if not (0 < w1 < self.ws < w2 and math.isfinite(w2)):
            raise ConfigError(f"band: expected 0 < w1 < ws < w2, got {self.band}, ws = {self.ws}")
        if not (0 <= self.alpha <= 1):
            raise ConfigError(f"alpha: expected 0 <= alpha <= 1, got {self.alpha}")
        if not (0 < self.eps < min(self.ws - w1, w2 - self.ws)):
            raise ConfigError(f"eps: expected 0 < eps < distance from ws to the band edges, got {self.eps}")
        if not (0 < self.w_range[0] < w1 and self.w_range[1] > w2):
            raise ConfigError(f"w_range: expected to contain the band {self.band}, got {self.w_range}")
        if self.n_grid < 50 or self.n_band < 5 or self.n_starts < 1:
            raise ConfigError(
                f"n_grid, n_band, n_starts: expected >= 50, >= 5, >= 1, "
                f"got {self.n_grid}, {self.n_band}, {self.n_starts}"
            )
        if self.cost_scale not in ("nominal", "raw") or self.notch not in ("soft", "hard"):
            raise ConfigError(
                f"cost_scale, notch: expected 'nominal'|'raw' and 'soft'|'hard', got {self.cost_scale!r}, "
                f"{self.notch!r}"
            )
        if not (self.w_range[0] < self.effort_w_max <= self.w_range[1]):
            raise ConfigError(
                f"effort_w_max: expected in ({self.w_range[0]}, {self.w_range[1]}], got {self.effort_w_max}"
            )
        checks.number("tau_h", self.tau_h, 0.0, 1e3, unit="s")
        checks.number("ks_rho", self.ks_rho, 0.0, 1e6, lo_open=True)
        checks.number("sigma_min", self.sigma_min, 0.0, 1.0, lo_open=True)
        checks.number("ftol", self.ftol, 0.0, 1.0, lo_open=True)
        if not all(lo <= hi for lo, hi in zip(self.lower, self.upper, strict=True)) or self.lower[1] <= 0:
            raise ConfigError(f"lower, upper: expected lower <= upper and x2 > 0, got {self.lower}, {self.upper}")


#: [ASSUMED] Lower bound on x4 of OPT-RRD-CEW: x4 < 1 turns the lead of eq (3.39) into a lag, the only
#: element of C_x that can lower the controller's gain above the band; with x4 >= 1 the effort weight
#: has nothing to trade (every alpha gives |S(j ws)| 0.278-0.280 and the same RR within 0.3 points).
CEW_LOWER_X4 = 0.1
#: SLSQP starts of the CEW design (the lead-lag box converges more slowly: ~100 iterations per start).
CEW_STARTS = 24


def cew_settings(base: OptSettings | None = None, alpha: float = CEW_ALPHA) -> OptSettings:
    """Settings of OPT-RRD-CEW: ``base`` with ``alpha``, x4 >= ``CEW_LOWER_X4`` and at most ``CEW_STARTS`` starts."""
    b = base or OptSettings()
    return replace(b, alpha=alpha, lower=(*b.lower[:3], CEW_LOWER_X4), n_starts=min(b.n_starts, CEW_STARTS))


@dataclass(frozen=True)
class StartOutcome:
    """Result of one local SLSQP run."""

    x0: F64
    x: F64
    cost: float
    success: bool
    feasible: bool
    iterations: int
    message: str


@dataclass(frozen=True)
class OptResult:
    """Best design of a multi-start optimisation and the record of every start."""

    x: F64
    cost: float
    controller: RrdController
    settings: OptSettings
    sdes: DesiredSensitivity
    w: F64
    s_mag: F64
    starts: list[StartOutcome] = field(repr=False)

    def convergence_table(self, rel_tol: float = 1e-3) -> list[tuple[str, float, int]]:
        """Feasible end points grouped by final cost (within ``rel_tol``): (best x of group, cost, starts).

        Grouping by cost, not by x: with x4 = 1 the lead is the identity and x3 is arbitrary, so
        equivalent designs differ in x.
        """
        good = sorted((o for o in self.starts if o.feasible), key=lambda o: o.cost)
        rows: list[tuple[str, float, int]] = []
        ref = math.nan
        for o in good:
            if rows and abs(o.cost - ref) <= rel_tol * abs(ref):
                k, c, n = rows[-1]
                rows[-1] = (k, c, n + 1)
                continue
            ref = o.cost
            rows.append(("[" + ", ".join(f"{v:.4g}" for v in o.x) + "]", o.cost, 1))
        n_inf = len(self.starts) - len(good)
        if n_inf:
            rows.append(("infeasible / failed", math.nan, n_inf))
        return rows


#: Largest violation of a constraint (c1-c5, in their own units) with which a start's design is
#: accepted as feasible.
FEASIBILITY_TOL = 1e-6


class _Problem:
    """Grid quantities and analytic derivatives of cost and constraints."""

    def __init__(self, plant: RollPlant, sdes: DesiredSensitivity, st: OptSettings) -> None:
        self.st, self.q1, self.sdes = st, plant.q1, sdes
        w1, w2 = st.band
        self.w = np.geomspace(st.w_range[0], st.w_range[1], st.n_grid)
        wt = np.zeros_like(self.w)
        dw = np.diff(self.w)
        wt[:-1] += 0.5 * dw
        wt[1:] += 0.5 * dw
        self.wt = wt / math.pi
        self.wb = np.linspace(w1, w2, st.n_band)
        wc = np.geomspace(st.w_range[0], st.w_range[1], st.n_con)
        near = (wc >= 0.5 * st.ws) & (wc <= 2 * st.ws) & (np.abs(wc - st.ws) > st.eps)
        wb_out = self.wb[np.abs(self.wb - st.ws) > st.eps]
        self.w_c2 = np.concatenate([wc[near], wb_out])
        self.w_c4 = wc[(wc < w1) | (wc > w2)]
        # all frequencies whose S is needed, evaluated in one vector
        self.w_all = np.concatenate([self.w, [st.ws], self.w_c2, self.wb, self.w_c4])
        n = [self.w.size, 1, self.w_c2.size, self.wb.size, self.w_c4.size]
        self.idx = np.cumsum([0, *n])
        s = 1j * self.w_all
        self.s = s
        self.A = sdes.inv_minus_one(s)
        self.sdes_grid = sdes.freqresp(self.w)
        self.g_grid = plant.freqresp(self.w)
        self.wt_c = self.wt * (self.w <= st.effort_w_max)
        if st.effort == "rate":
            self.wt_c = self.wt_c * self.w**2
        self.cew = st.alpha < 1.0
        self.notch_bound = st.M1 if (self.cew and st.notch == "soft") else st.M3
        self._cache_x: F64 | None = None
        self.scale_s, self.scale_c = 1.0, 1.0
        if self.cew and st.cost_scale == "nominal":
            js0, _, jc0, _ = self.cost_terms(np.array([1.0, self.q1, 0.0, 1.0]))
            self.scale_s, self.scale_c = 1.0 / js0, 1.0 / jc0

    def _eval(self, x: F64) -> None:
        if self._cache_x is not None and np.array_equal(x, self._cache_x):
            return
        x1, x2, x3, x4 = x
        s = self.s
        f2 = (s / self.q1 - 1) / (1 + s / x2)
        lead = (1 + x3 * s) / (1 + x3 / x4 * s)
        L = self.A * x1 * f2 * lead / (1 + self.st.tau_h * s)
        dL = np.empty((4, s.size), dtype=np.complex128)
        dL[0] = L / x1
        dL[1] = L * (s / x2**2) / (1 + s / x2)
        dL[2] = L * (s / (1 + x3 * s) - (s / x4) / (1 + x3 * s / x4))
        dL[3] = L * (x3 * s / x4**2) / (1 + x3 * s / x4)
        S = 1 / (1 + L)
        self.L, self.S, self.dS = L, S, -(S * S) * dL
        self.mag2 = np.abs(S) ** 2
        self.dmag2 = 2 * np.real(np.conj(S) * self.dS)
        self._cache_x = x.copy()

    def _part(self, k: int) -> slice:
        return slice(self.idx[k], self.idx[k + 1])

    def cost_terms(self, x: F64) -> tuple[float, F64, float, F64]:
        """(J_S, dJ_S, J_CS, dJ_CS) on the grid."""
        self._eval(x)
        p = self._part(0)
        e = self.S[p] - self.sdes_grid
        js = float(np.sum(self.wt * np.abs(e) ** 2))
        djs = 2 * np.real(np.conj(e) * self.dS[:, p]) @ self.wt
        if not self.cew:
            return js, djs, 0.0, np.zeros(4)
        L, S = self.L[p], self.S[p]
        cs = L * S / self.g_grid
        dcs = (self.dS[:, p] / (-(S * S))) * (S * S) / self.g_grid  # dL S^2 / G
        jc = float(np.sum(self.wt_c * np.abs(cs) ** 2))
        djc = 2 * np.real(np.conj(cs) * dcs) @ self.wt_c
        return js, djs, jc, djc

    def cost(self, x: F64) -> tuple[float, F64]:
        a = self.st.alpha
        js, djs, jc, djc = self.cost_terms(x)
        ws, wc = a * self.scale_s, (1 - a) * self.scale_c
        return ws * js + wc * jc, ws * djs + wc * djc

    def _groups(self) -> list[tuple[F64, F64, float]]:
        """(values g_k, gradients dg_k (4, n), bound b) of each constraint group g_k <= b."""
        m, d = self.mag2, self.dmag2
        st = self.st
        p1, p2, p3, p4 = (self._part(k) for k in (1, 2, 3, 4))
        return [
            (m[p1], d[:, p1], self.notch_bound**2),
            (m[p1] - m[p2], d[:, p1] - d[:, p2], 0.0),
            (m[p3], d[:, p3], st.M1**2),
            (m[p4], d[:, p4], st.M2**2),
        ]

    def ineq(self, x: F64) -> F64:
        """Smooth maxima (Kreisselmeier-Steinhauser, rho = ``ks_rho``) of each group: b - KS(g) >= 0."""
        self._eval(x)
        rho = self.st.ks_rho
        out = []
        for g, _, b in self._groups():
            gm = float(np.max(g))
            out.append(b - (gm + math.log(float(np.sum(np.exp(rho * (g - gm))))) / rho))
        return np.array(out)

    def ineq_jac(self, x: F64) -> F64:
        self._eval(x)
        rho = self.st.ks_rho
        rows = []
        for g, dg, _ in self._groups():
            e = np.exp(rho * (g - np.max(g)))
            rows.append(-(dg @ (e / np.sum(e))))
        return np.array(rows)

    def char_poly(self, x: F64) -> F64:
        """DL + NL of L = NL/DL (cancelled plant factors excluded: they are the stable plant poles and -q2)."""
        x1, x2, x3, x4 = x
        sd, st = self.sdes, self.st
        cv = np.convolve
        k = 2 * (sd.zeta_d - sd.zeta_s) * sd.ws * x1
        nl = k * cv(np.array([1 / self.q1, -1.0, 0.0]), np.array([x3, 1.0]))
        dl = cv(
            cv(np.array([1.0, 2 * sd.zeta_s * sd.ws, sd.ws**2]), np.array([1 / x2, 1.0])),
            cv(np.array([x3 / x4, 1.0]), np.array([st.tau_h, 1.0])),
        )
        p: F64 = dl.copy()
        p[dl.size - nl.size :] += nl
        nz = np.flatnonzero(np.abs(p) > 0)
        return p[nz[0] :]

    def stability(self, x: F64) -> F64:
        r = np.roots(self.char_poly(x))
        return np.array([-float(np.max(r.real)) - self.st.sigma_min])

    def stability_jac(self, x: F64) -> F64:
        f0 = self.stability(x)[0]
        jac = np.zeros((1, 4))
        for i in range(4):
            h = 1e-7 * max(1.0, abs(x[i]))
            xp = x.copy()
            xp[i] += h
            jac[0, i] = (self.stability(xp)[0] - f0) / h
        return jac

    def feasible(self, x: F64, tol: float = FEASIBILITY_TOL) -> bool:
        return bool(np.all(self.ineq(x) >= -tol) and self.stability(x)[0] >= -tol)


def _starts(st: OptSettings) -> F64:
    """First ``n_starts`` of 2^m scrambled Sobol points in the box; x1, x2, x4 log-uniform, x3 uniform."""
    m = max(0, math.ceil(math.log2(st.n_starts)))
    u = qmc.Sobol(d=4, scramble=True, seed=st.seed).random_base2(m)[: st.n_starts]
    lo, hi = np.array(st.lower), np.array(st.upper)
    x = lo + u * (hi - lo)
    for i in (0, 1, 3):
        lo_i = max(lo[i], 1e-3)
        x[:, i] = np.exp(np.log(lo_i) + u[:, i] * (np.log(hi[i]) - np.log(lo_i)))
    return np.asarray(x, dtype=np.float64)


def optimise_rrd(
    plant: RollPlant, settings: OptSettings | None = None, starts: npt.ArrayLike | None = None
) -> OptResult:
    """Multi-start SLSQP solution of the OPT-RRD (alpha = 1) or OPT-RRD-CEW (alpha < 1) problem.

    Parameters
    ----------
    plant : rudder-to-roll model (only q1 enters |S|; the CEW cost uses the whole G)
    settings : :class:`OptSettings` (defaults documented there)
    starts : optional (n, 4) starting points; default: ``settings.n_starts`` Sobol points

    Raises
    ------
    SolverError : no start reached a feasible, stable design
    """
    st = settings or OptSettings()
    sdes = DesiredSensitivity.from_spec(st.M1, st.M3, st.ws, *st.band)
    prob = _Problem(plant, sdes, st)
    x0s = _starts(st) if starts is None else np.atleast_2d(np.asarray(starts, dtype=np.float64))
    bounds = list(zip(st.lower, st.upper, strict=True))
    cons = [
        {"type": "ineq", "fun": prob.ineq, "jac": prob.ineq_jac},
        {"type": "ineq", "fun": prob.stability, "jac": prob.stability_jac},
    ]
    outcomes: list[StartOutcome] = []
    for x0 in x0s:
        r = minimize(
            prob.cost,
            x0,
            jac=True,
            method="SLSQP",
            bounds=bounds,
            constraints=cons,
            options={"maxiter": st.maxiter, "ftol": st.ftol},
        )
        x = np.clip(np.asarray(r.x, dtype=np.float64), st.lower, st.upper)
        ok = bool(np.all(np.isfinite(x))) and prob.feasible(x)
        outcomes.append(
            StartOutcome(
                x0, x, float(prob.cost(x)[0]) if ok else math.nan, bool(r.success), ok, int(r.nit), str(r.message)
            )
        )
    good = [o for o in outcomes if o.feasible]
    if not good:
        raise SolverError(f"optimise_rrd: none of {len(outcomes)} SLSQP starts reached a feasible stable design")
    best = min(good, key=lambda o: o.cost)
    ctrl = imc_controller(plant, sdes, best.x, tau_h=st.tau_h)
    kind = "Opt-RRD" if st.alpha == 1.0 else f"Opt-RRD-CEW (alpha = {st.alpha:g})"
    ctrl = replace(ctrl, name=kind)
    prob._eval(best.x)
    return OptResult(best.x, best.cost, ctrl, st, sdes, prob.w.copy(), np.sqrt(prob.mag2[prob._part(0)]), outcomes)


def cost_terms(plant: RollPlant, x: npt.ArrayLike, settings: OptSettings | None = None) -> tuple[float, float]:
    """(||S_des - S_x||^2, ||C_x S_x||^2) of a design ``x`` on the settings' grid."""
    st = replace(settings or OptSettings(), alpha=0.5)
    sdes = DesiredSensitivity.from_spec(st.M1, st.M3, st.ws, *st.band)
    js, _, jc, _ = _Problem(plant, sdes, st).cost_terms(_check_x(x))
    return js, jc


__all__ += ["cost_terms"]
