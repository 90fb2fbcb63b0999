"""Closed-loop fault campaign (issue 7 item 5): detection, isolation, reconfiguration, false alarms.

The campaign runs in Rust; every check here compares with something independent: the injected
fault (thruster, stall value, onset window), the documented layout constants, a numpy CUSUM
(eq 4.62) on the logged residuals, Poisson bounds on the false-alarm count of the design, the
sweep module's SplitMix64 seed rule.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import pytest
from scipy import stats

import marine
from marine import fdi
from marine.sweep.spec import run_seed
from marine.vessels import thrusters_for

#: Stated bound (DESIGN.md §4 fdicamp): with reconfiguration the horizontal position excursion
#: after any single thruster failure stays below this in every campaign run (DTVSC + EKF,
#: moderate sea; fault-free runs stay below ~3 m).
POSITION_BOUND_M = 10.0

SPEC: dict[str, Any] = {"n_seeds": 3, "n_fault_free": 3, "master_seed": 20130121}


@pytest.fixture(scope="module")
def campaign() -> tuple[pd.DataFrame, dict[str, Any]]:
    return fdi.campaign(SPEC, threads=2)


def test_supply_bank_uses_the_documented_layout() -> None:
    # DESIGN.md §4 fdi / rustdoc of fdi::config: x = -33, -33, 32, -30, 24, -26 m; y = -5, 5, 0, 0, 0, 0 m;
    # main [-250, 400] kN, tunnels +-150 kN, azimuths +-200 kN
    s = thrusters_for("supply").specs()
    np.testing.assert_array_equal(s["l_x"], [-33.0, -33.0, 32.0, -30.0, 24.0, -26.0])
    np.testing.assert_array_equal(s["l_y"], [-5.0, 5.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(s["f_min"], [-250e3, -250e3, -150e3, -150e3, -200e3, -200e3])
    np.testing.assert_array_equal(s["f_max"], [400e3, 400e3, 150e3, 150e3, 200e3, 200e3])
    cfg = fdi.supply_six_thrusters()
    np.testing.assert_allclose(thrusters_for("supply").configuration_matrix(), cfg.t_bar, atol=1e-12)


def test_every_single_failure_is_detected_after_its_onset(campaign: tuple[pd.DataFrame, dict[str, Any]]) -> None:
    df, _ = campaign
    faulty = df[df["thruster"] >= 0]
    assert len(faulty) == 6 * 4 * SPEC["n_seeds"]
    assert faulty["detected"].all(), faulty[~faulty["detected"]]
    assert (faulty["detection_delay"] >= 0).all()
    assert (faulty["detection_delay"] < 60.0).all()
    # onsets uniform in the default window [200, 350] s, on the 0.1 s plant grid
    assert faulty["t_fault"].between(200.0, 350.0).all()
    np.testing.assert_allclose(faulty["t_fault"] * 10, np.round(faulty["t_fault"] * 10), atol=1e-6)


def test_thrusters_1_to_4_are_isolated_in_95_percent(campaign: tuple[pd.DataFrame, dict[str, Any]]) -> None:
    df, _ = campaign
    sub = df[df["thruster"].between(0, 3)]
    assert (sub["isolated"] == sub["thruster"]).mean() >= 0.95
    # the azimuths too (beyond the thesis: directional isolation separates 5 and 6)
    az = df[df["thruster"].between(4, 5)]
    assert (az["isolated"] == az["thruster"]).mean() >= 0.9


def test_stall_value_estimate_matches_the_injected_fault(campaign: tuple[pd.DataFrame, dict[str, Any]]) -> None:
    df, _ = campaign
    ok = df[(df["thruster"] >= 0) & df["isolated_correct"]]
    rating = np.array([400e3, 400e3, 150e3, 150e3, 200e3, 200e3])[ok["thruster"]]
    truth = ok["stall_value"].fillna(0.0).to_numpy()
    err = np.abs(ok["stall_estimate"].to_numpy() - truth)
    assert (err <= 0.1 * rating).all(), ok.assign(err=err)[err > 0.1 * rating]


def test_reconfiguration_keeps_the_position_within_the_bound(campaign: tuple[pd.DataFrame, dict[str, Any]]) -> None:
    df, _ = campaign
    faulty = df[df["thruster"] >= 0]
    assert faulty["max_pos_reconf"].max() <= POSITION_BOUND_M, faulty.nlargest(3, "max_pos_reconf")
    free = df[df["thruster"] < 0]
    assert free["max_pos_reconf"].max() <= 3.5
    # fault-free runs are not reconfigured: both excursions are the same run
    np.testing.assert_array_equal(free["max_pos_reconf"], free["max_pos_noreconf"])
    # on average reconfiguration reduces the excursion of a stall (c0 keeps fighting the pair constraint)
    stall = faulty[faulty["kind"] == "stall"]
    assert stall["max_pos_reconf"].mean() < stall["max_pos_noreconf"].mean()


def test_campaign_is_bit_identical_for_1_and_2_threads() -> None:
    spec = {"thrusters": [0, 5], "stall_fractions": [0.5], "n_seeds": 2, "n_fault_free": 1, "n_calibration": 2}
    a, da = fdi.campaign(spec, threads=1)
    b, db = fdi.campaign(spec, threads=2)
    assert da == db
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    # seeds follow the sweep rule (independent Python implementation of SplitMix64)
    assert list(a["seed"]) == [run_seed(20130121, i) for i in range(len(a))]
    assert fdi.campaign_seed(5, 3) == run_seed(5, 3)


def test_detection_time_matches_a_numpy_cusum_on_the_logged_residuals() -> None:
    design = fdi.campaign_design({"n_calibration": 2})
    tr, out = fdi.campaign_run(11, thruster=1, stall=fdi.stall_value(1, 0.5), design=design, spec={"n_calibration": 2})
    assert out.detected and out.false_alarms == 0
    t = tr["t"].to_numpy()
    r = tr[["ctrl_r_psa_x", "ctrl_r_psa_y", "ctrl_r_psa_n"]].to_numpy()
    first = math.inf
    for j in range(3):
        mu0, sigma, nu, h = design["psa"][j]
        c = nu / sigma**2
        gp = gn = 0.0
        for k in np.nonzero(t > 150.0)[0]:  # CUSUMs armed after t_arm = 150 s
            gp = max(0.0, gp + c * (r[k, j] - mu0 - nu / 2))
            gn = max(0.0, gn - c * (r[k, j] - mu0 + nu / 2))
            if gp > h or gn > h:
                first = min(first, t[k])
                break
    assert first == pytest.approx(out.t_fault + out.detection_delay, abs=1e-9)
    # the residual is quiet before the onset: |r - mu0| < 6 sigma
    pre = (t > 150.0) & (t < out.t_fault)
    for j in range(3):
        mu0, sigma = design["psa"][j][:2]
        assert np.abs(r[pre, j] - mu0).max() < 6 * sigma


def test_false_alarm_rate_matches_the_cusum_design() -> None:
    # design rate 20/h, 16 fault-free runs of 450 s armed = 2 h: Poisson(40); two-sided 99.8 % bounds
    rate = 20.0
    df, _ = fdi.campaign(
        {"thrusters": [], "n_fault_free": 16, "false_alarms_per_hour": rate, "master_seed": 9}, threads=2
    )
    hours = df["monitored"].sum() / 3600.0
    assert hours == pytest.approx(2.0)
    lam = rate * hours
    lo, hi = stats.poisson.ppf(0.001, lam), stats.poisson.ppf(0.999, lam)
    n = int(df["false_alarms"].sum())
    assert lo <= n <= hi, (n, lam)


def test_summary_aggregates_per_thruster_and_fault(campaign: tuple[pd.DataFrame, dict[str, Any]]) -> None:
    df, _ = campaign
    s = fdi.campaign_summary(df)
    assert len(s) == 6 * 4 + 1
    row = s[(s["thruster"] == 3) & (s["fault"] == "loss")].iloc[0]
    g = df[(df["thruster"] == 2) & (df["kind"] == "loss")]
    assert row["runs"] == SPEC["n_seeds"]
    assert row["delay_max_s"] == pytest.approx(g["detection_delay"].max())
    assert row["max_pos_reconf_m"] == pytest.approx(g["max_pos_reconf"].max())


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"spec": {"thrusters": [7]}}, "campaign.thrusters[0]"),
        ({"spec": {"thrusters": [-1]}}, "campaign.thrusters[0]"),
        ({"spec": {"duration": -5.0}}, "campaign.duration"),
        ({"spec": {"stall_fractions": [1.5]}}, "campaign.stall_fractions[0]"),
        ({"spec": {"bogus": 1}}, "campaign.bogus"),
        ({"spec": {"law": "lqr"}}, "campaign.law"),
    ],
)
def test_bad_campaign_specs_raise_config_error(kwargs: dict[str, Any], field: str) -> None:
    with pytest.raises(marine.ConfigError, match=field.replace("[", r"\[").replace("]", r"\]")):
        fdi.campaign(kwargs["spec"], threads=1)


def test_bad_runs_raise_config_error() -> None:
    with pytest.raises(marine.ConfigError, match="fault.thruster"):
        fdi.campaign_run(1, thruster=6)
    with pytest.raises(marine.ConfigError, match="fault.stall"):
        fdi.campaign_run(1, thruster=2, stall=2e5)  # tunnel rated +-150 kN
    with pytest.raises(marine.ConfigError, match="fault.stall"):
        fdi.campaign_run(1, stall=1e4)  # stall without a thruster
    with pytest.raises(marine.ConfigError, match="campaign.duration"):
        fdi.campaign_run(1, spec={"duration": -1.0})
    with pytest.raises(marine.ConfigError, match="fault.fraction"):
        fdi.stall_value(0, 2.0)
    assert fdi.stall_value(0, -0.25) == pytest.approx(-62.5e3)
    assert fdi.stall_value(2, 0.5) == pytest.approx(75e3)


# ---- issue 17 §4: Table 4.4 in the closed loop, the figure's CUSUM -----------------------------

#: Campaign of thrusters 1-4 only (the thesis' claim), two seeds per fault class.
SPEC_14: dict[str, Any] = {"thrusters": [0, 1, 2, 3], "n_seeds": 2, "n_fault_free": 1, "master_seed": 20130121}


@pytest.fixture(scope="module")
def campaign_14() -> tuple[pd.DataFrame, dict[str, Any]]:
    return fdi.campaign(SPEC_14, threads=2)


def test_table_4_4_in_the_closed_loop_against_the_thesis_claim(
    campaign_14: tuple[pd.DataFrame, dict[str, Any]],
) -> None:
    """Thesis Sec 4.5.4 claims faults on thrusters 1-4 are isolated by Table 4.4 (issue 17 §4 target
    >= 95 %), scored here on the chain's own full window (c0 kept). Measured with 20 seeds
    (`marine reproduce fdi`): normalised Leu reading 84.4 %, sign reading 42.5 %. The claim holds for
    the faults that keep their sign and load the yaw residual (main-propeller stalls at -25 % and
    +35 % of the rating: 100 % here, 95-100 % per class with 20 seeds); it fails for main-propeller losses
    (about 31 kN lost, 5 m arm: the yaw change is ~1 sigma of r_psa,3 against the CUSUM's 4-sigma
    design change) and for tunnel faults whose sign changes with the chattering DTVSC command
    (both Leu rows latched). Tolerances: the reduced campaign (2 seeds, 32 runs) must stay within
    10 points of the 20-seed rate and keep the 30-point gain over the sign reading."""
    df, design = campaign_14
    assert design["leu_reading"] == "normalised"
    f = df[df["thruster"] >= 0]
    assert len(f) == 4 * 4 * SPEC_14["n_seeds"]
    rate = (f["table_isolated_normalised"] == f["thruster"]).mean()
    sign = (f["table_isolated_sign"] == f["thruster"]).mean()
    assert rate >= 0.844 - 0.10, f[f["table_isolated_normalised"] != f["thruster"]]
    assert rate - sign >= 0.30
    np.testing.assert_array_equal(f["table_isolated"], f["table_isolated_normalised"])
    mains = f[(f["thruster"] <= 1) & (f["kind"] == "stall") & (f["stall_value"].abs() > 50e3)]
    assert len(mains) == 2 * 2 * SPEC_14["n_seeds"]
    assert (mains["table_isolated_normalised"] == mains["thruster"]).all(), mains


def test_sign_reading_points_at_the_partner_for_faults_of_the_other_sign(
    campaign_14: tuple[pd.DataFrame, dict[str, Any]],
) -> None:
    """Leu1/Leu2 as up/down alarms (sign reading) make a sign test: Table 4.4 then holds for
    f1, f2 < 0 and f3, f4 > 0 (derived from the layout and the table, test_fdi.py) and gives the
    pair partner otherwise. In the moderate sea every thruster pushes positively under c0 (mains
    ~31 kN, tunnels ~25 kN to starboard: required thrust (100 kN, 50 kN, 1 MN m), module doc), so a
    loss or a negative stall has f < 0 and the +35 % stall (140 kN mains, 52.5 kN tunnels) f > 0."""
    df, _ = campaign_14
    f = df[df["thruster"] >= 0]
    ok = f[f["table_isolated_normalised"] == f["thruster"]]
    positive = (ok["kind"] == "stall") & (ok["stall_value"] > 0)
    reference = np.where(ok["thruster"] < 2, ~positive, positive)
    expected = np.where(reference, ok["thruster"], ok["thruster"] ^ 1)
    np.testing.assert_array_equal(ok["table_isolated_sign"], expected)
    # the alarm vectors of the two readings differ exactly by the exchange of Leu1 and Leu2
    swap = ok["table_alm_sign"] != ok["table_alm_normalised"]
    np.testing.assert_array_equal(swap, ~reference)
    s, n = ok["table_alm_sign"].to_numpy(), ok["table_alm_normalised"].to_numpy()
    np.testing.assert_array_equal((s & 7), (n & 7))
    np.testing.assert_array_equal(
        np.where(~reference, ((s >> 3) & 1) << 1 | ((s >> 4) & 1), (s >> 3) & 3), (n >> 3) & 3
    )


def test_figure_case_is_a_campaign_case_and_its_cusum_crosses_the_threshold_at_the_alarm(
    campaign_14: tuple[pd.DataFrame, dict[str, Any]],
) -> None:
    """Issue 17 §5: the FDI figure draws a campaign case and logs the CUSUM before reset, so the
    statistic crosses h at the first alarm and nowhere between arming and the alarm."""
    from marine.reproduce import fdi as rep

    df, design = campaign_14
    tr, out, row = rep.figure_run(df, design)
    thr, frac = rep.FIGURE_CASE
    assert int(row["thruster"]) == thr and row["stall_value"] == pytest.approx(fdi.stall_value(thr, frac))
    # the same run as the campaign row
    assert out.t_fault == row["t_fault"]
    assert out.detection_delay == pytest.approx(row["detection_delay"], abs=1e-12)
    assert out.isolated == row["isolated"] == thr
    t = tr["t"].to_numpy()
    g = np.column_stack(
        [np.maximum(tr[f"ctrl_g_pos_{c}"], tr[f"ctrl_g_neg_{c}"]) / design["psa"][j][3] for j, c in enumerate("xyn")]
    ).max(axis=1)
    t_alarm = out.t_fault + out.detection_delay
    k = int(np.argmin(np.abs(t - t_alarm)))
    assert abs(t[k] - t_alarm) < 1e-9
    assert g[k] > 1.0
    assert (g[(t > 150.0) & (t < t_alarm - 1e-9)] <= 1.0).all()


def test_long_run_sigma_of_an_ar1_sequence() -> None:
    """Bartlett long-run sigma of the report (false-alarm cause): white -> sigma; AR(1)
    x_k = phi x_{k-1} + e_k (unit innovations) -> long-run variance 1/(1 - phi)^2 = 25 at phi = 0.8
    (Bartlett bias at L = 200 about -2 %, sampling sd about 2 % with 8 x 1e5 samples)."""
    from scipy.signal import lfilter

    from marine.reproduce.fdi import long_run_sigma

    rng = np.random.default_rng(3)
    e = rng.standard_normal((8, 100_000))
    assert long_run_sigma(e, 0) == pytest.approx(1.0, rel=0.01)
    phi = 0.8
    x = lfilter([1.0], [1.0, -phi], e, axis=1)[:, 1000:]
    assert long_run_sigma(x, 200) ** 2 == pytest.approx(1.0 / (1 - phi) ** 2, rel=0.08)
    # the marginal variance is only 1/(1 - phi^2): a white-noise design under-states it 9-fold
    assert long_run_sigma(x, 0) ** 2 == pytest.approx(1.0 / (1 - phi**2), rel=0.03)
