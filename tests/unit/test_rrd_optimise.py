"""OPT-RRD / OPT-RRD-CEW (Sec 3.1.7, eqs 3.36-3.41): constraints on an independent fine grid, stability,
limits, comparison with the nominal IMC and the effort of the CEW design."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from marine import SolverError
from marine.rrd import DesiredSensitivity, RollPlant, analyse_loop, band_m2_bound, imc_controller
from marine.rrd.optimise import CEW_ALPHA, FEASIBILITY_TOL, OptResult, OptSettings, cew_settings, optimise_rrd

PLANT = RollPlant.naval_15kn()
ST = OptSettings(n_starts=50)


@pytest.fixture(scope="module")
def opt() -> OptResult:
    return optimise_rrd(PLANT, ST)


@pytest.fixture(scope="module")
def cew() -> OptResult:
    return optimise_rrd(PLANT, cew_settings(ST))


def _effort_norm2(res: OptResult) -> float:
    # ||C S||^2 = (1/pi) int |C S|^2 dw over the settings' range, from the controller's own polynomials
    w = np.geomspace(*ST.w_range, 20001)
    c = res.controller.freqresp(w)
    s = 1 / (1 + c * PLANT.freqresp(w))
    return float(np.trapezoid(np.abs(c * s) ** 2, w) / math.pi)


@pytest.mark.parametrize("which", ["opt", "cew"])
def test_optimum_meets_the_constraints_on_a_fine_grid(which: str, request: pytest.FixtureRequest) -> None:
    res: OptResult = request.getfixturevalue(which)
    a = analyse_loop(res.controller, PLANT, ST.band, ST.ws, n=40000)
    # c5 (all poles, plant included), to the optimiser's own feasibility tolerance: the optimum sits on
    # this constraint, and its poles (np.roots, LAPACK) move by ~1e-9 between BLAS kernels
    # (OPENBLAS_CORETYPE=Prescott: -0.03 + 1.04e-9)
    assert a.stable and a.max_pole_real <= -ST.sigma_min + FEASIBILITY_TOL
    # c1: the notch depth M3 for Opt-RRD; for CEW relaxed to M1, the depth is traded in the cost (issue 17)
    assert a.s_at_ws <= (ST.M3 if which == "opt" else ST.M1) + 1e-6
    assert res.settings.alpha == (1.0 if which == "opt" else CEW_ALPHA)
    assert abs(a.w_min_s - ST.ws) <= ST.eps  # c2
    assert a.max_s_band <= ST.M1 + 1e-4  # c3 (sampled on 61 points in the optimiser)
    assert a.max_s_outside <= ST.M2 + 1e-3  # c4
    lo, hi = np.array(res.settings.lower), np.array(res.settings.upper)
    assert np.all(res.x >= lo - 1e-12) and np.all(res.x <= hi + 1e-12)


def test_optimum_damps_better_than_the_nominal_imc(opt: OptResult) -> None:
    sdes = DesiredSensitivity.from_spec(ST.M1, ST.M3, ST.ws, *ST.band)
    nom = analyse_loop(imc_controller(PLANT, sdes), PLANT, ST.band, ST.ws)
    a = analyse_loop(opt.controller, PLANT, ST.band, ST.ws)
    assert a.max_s_band < nom.max_s_band - 0.05
    assert a.s_at_ws < nom.s_at_ws
    w = np.linspace(*ST.band, 501)
    mean_opt = np.mean(np.abs(opt.controller.sensitivity(PLANT, w)))
    mean_nom = np.mean(np.abs(imc_controller(PLANT, sdes).sensitivity(PLANT, w)))
    assert mean_opt < mean_nom
    # and the cost J of eq (3.40) is lower
    wg = np.geomspace(*ST.w_range, 20001)
    e_opt = np.trapezoid(np.abs(sdes.freqresp(wg) - opt.controller.sensitivity(PLANT, wg)) ** 2, wg)
    e_nom = np.trapezoid(np.abs(sdes.freqresp(wg) - imc_controller(PLANT, sdes).sensitivity(PLANT, wg)) ** 2, wg)
    assert e_opt < e_nom


def test_cew_design_uses_less_effort(opt: OptResult, cew: OptResult) -> None:
    assert _effort_norm2(cew) < _effort_norm2(opt)


def test_effort_weight_changes_the_design() -> None:
    # issue 17: every alpha gave the same x; now alpha trades effort against the notch (fewer starts: fast)
    st = cew_settings(replace(ST, n_starts=8))
    res = {a: optimise_rrd(PLANT, replace(st, alpha=a)) for a in (0.9, 0.1)}
    assert not np.allclose(res[0.9].x, res[0.1].x, rtol=1e-2)
    notch = {a: analyse_loop(r.controller, PLANT, ST.band, ST.ws).s_at_ws for a, r in res.items()}
    # shallower notch ... by more than 1000x the optimiser's tolerances (ftol 1e-10, feasibility 1e-6):
    # 0.0046 with OpenBLAS's Prescott kernels, whose SLSQP path ends at another local optimum
    assert notch[0.1] > notch[0.9] + 1000 * FEASIBILITY_TOL
    assert _effort_norm2(res[0.1]) < _effort_norm2(res[0.9])  # ... for less effort


@pytest.mark.parametrize("which", ["opt", "cew"])
def test_optimum_respects_the_poisson_limit(which: str, request: pytest.FixtureRequest) -> None:
    res: OptResult = request.getfixturevalue(which)
    a = analyse_loop(res.controller, PLANT, ST.band, ST.ws)
    w = np.linspace(*ST.band, 2001)
    assert a.max_s_outside >= band_m2_bound(PLANT.q1, w, np.abs(res.controller.sensitivity(PLANT, w)), *ST.band)


def test_multistart_record(opt: OptResult) -> None:
    assert len(opt.starts) == 50
    rows = opt.convergence_table()
    assert sum(n for _, _, n in rows) == 50
    assert rows[0][1] == pytest.approx(opt.cost, rel=1e-12)
    # the best group collects several starts (the optimum is not a lucky single start)
    assert rows[0][2] >= 5
    np.testing.assert_allclose(opt.s_mag, np.abs(opt.controller.sensitivity(PLANT, opt.w)), rtol=1e-9)


def test_rerun_is_bit_identical(opt: OptResult) -> None:
    again = optimise_rrd(PLANT, replace(ST, n_starts=8))
    first = optimise_rrd(PLANT, replace(ST, n_starts=8))
    assert np.array_equal(again.x, first.x)


def test_infeasible_specification_raises() -> None:
    # M2 below the rigorous Poisson limit of the band (1.040): no design can exist
    with pytest.raises(SolverError, match="feasible"):
        optimise_rrd(PLANT, replace(ST, M2=1.02, n_starts=3, maxiter=60))


@pytest.mark.parametrize("which", ["opt", "cew"])
def test_poisson_identity_on_the_optimised_loops(which: str, request: pytest.FixtureRequest) -> None:
    from scipy.integrate import quad

    res: OptResult = request.getfixturevalue(which)
    q = PLANT.q1

    def f(t: float) -> float:
        return float(np.log(np.abs(res.controller.sensitivity(PLANT, [q * math.tan(t)])[0])))

    pts = [math.atan(v / q) for v in (0.11, ST.band[0], ST.ws, ST.band[1])]
    val, _ = quad(f, 0.0, math.pi / 2, points=pts, limit=500, epsabs=1e-13, epsrel=1e-13)
    assert abs(val) < 1e-9
