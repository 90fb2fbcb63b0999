"""Closed-loop behaviour of the fin/rudder MIMO sliding-mode law (thesis Sec 3.2.7-3.2.8)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import marine
from marine import rolldamp as rd

# the bare set-point step (no heading reference model) drives the yaw surface out of its boundary
# layer at 600 s, which the reaching test below needs; the default reference model is tested at the end
CFG = rd.StudyConfig(record_every=1, heading_reference=None)


@pytest.fixture(scope="module")
def runs() -> dict[int, dict[str, Any]]:
    return {c: rd.run_case(CFG, c, 0, 11) for c in range(len(CFG.cases))}


def _saturated(r: dict[str, Any]) -> Any:
    lim = np.asarray(r["limits"])
    rate = np.vstack([np.zeros((1, 2)), np.diff(r["u"], axis=0) / CFG.h])
    return (np.abs(r["u_cmd"]) >= lim[:, 0]).any(axis=1) | (np.abs(rate) >= 0.999 * lim[:, 1]).any(axis=1)


def test_surfaces_decrease_outside_the_boundary_layer(runs: dict[int, dict[str, Any]]) -> None:
    checked = 0
    for r in runs.values():
        t, s, eps = r["t"], r["s"], r["eps"]
        on = t >= CFG.t_on + 1.0
        free = ~_saturated(r)
        for i in range(2):
            out = np.abs(s[:, i]) > 1.5 * eps[:, i]
            sel = on[:-1] & out[:-1] & free[:-1] & free[1:]
            d = np.abs(s[1:, i]) - np.abs(s[:-1, i])
            assert np.all(d[sel] < 0), f"|s{i}| grew at t = {t[:-1][sel][d[sel] >= 0]}"
            checked += int(sel.sum())
    assert checked > 50


def test_boundary_layer_follows_the_bandwidth_rule(runs: dict[int, dict[str, Any]]) -> None:
    for r in runs.values():
        on = r["t"] >= CFG.t_on
        want = np.maximum(CFG.smc_epsilon[0], r["k"][on, 0] / CFG.smc_bandwidth[0])
        np.testing.assert_allclose(r["eps"][on, 0], want, rtol=1e-15, atol=0)
        assert np.all(r["eps"][on, 1] == CFG.smc_epsilon[1])


def test_surfaces_are_recomputed_from_the_states(runs: dict[int, dict[str, Any]]) -> None:
    r = runs[1]
    x, on = r["x"], r["t"] >= CFG.t_on
    psi_t = x[:, 4] - r["psi_d"]
    l1, l2 = CFG.smc_lambda
    np.testing.assert_allclose(r["s"][on, 0], x[on, 1] + l1 * x[on, 3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r["s"][on, 1], x[on, 2] * np.cos(x[on, 3]) + l2 * psi_t[on], rtol=0, atol=1e-15)


def test_yaw_follows_the_step(runs: dict[int, dict[str, Any]]) -> None:
    for c, r in runs.items():
        t, psi = r["t"], r["x"][:, 4]
        late = t > CFG.t_step + 200.0
        err = psi[late] - CFG.psi_ref
        assert abs(err.mean()) < math.radians(0.2), f"case {c}: mean heading error {math.degrees(err.mean())} deg"
        before = (t > CFG.t_on + 100) & (t < CFG.t_step)
        assert abs(psi[before].mean()) < math.radians(0.2)


def test_actuator_limits_are_never_exceeded(runs: dict[int, dict[str, Any]]) -> None:
    for r in runs.values():
        lim = np.asarray(r["limits"])
        u = r["u"]
        assert np.all(np.abs(u) <= lim[:, 0] * (1 + 1e-12))
        rate = np.abs(np.diff(u, axis=0)) / CFG.h
        assert np.all(rate <= lim[:, 1] * (1 + 1e-9))
        assert r["peak_u"][0] <= math.radians(40.0) * (1 + 1e-12)
        assert r["peak_rate"][0] <= math.radians(20.0) * (1 + 1e-9)


def test_force_limited_fins_respect_the_printed_limits() -> None:
    cfg = rd.StudyConfig(fin_limits="force", duration=400.0, t_step=350.0)
    r = rd.run_case(cfg, 4, 0, 3)
    assert r["limits"][1] == [1.0e7, 1.5e5]
    assert r["peak_rate"][1] <= 1.5e5 * (1 + 1e-9)


def test_mimo_beats_both_baselines_in_every_case() -> None:
    rows = rd.run_study(rd.StudyConfig(), [5], threads=2)
    for c in range(6):
        sel = rows["case"] == c
        rsr = dict(zip(rows["law"][sel], rows["rsr_phi"][sel], strict=True))
        rsr_p = dict(zip(rows["law"][sel], rows["rsr_p"][sel], strict=True))
        assert rsr[0] > max(rsr[1], rsr[2]), f"case {c}: {rsr}"
        assert rsr_p[0] > max(rsr_p[1], rsr_p[2]), f"case {c}: {rsr_p}"
        assert rsr[0] > 50.0
    # RSR recomputed from the RMS columns (eq 3.86)
    np.testing.assert_allclose(rows["rsr_phi"], 100 * (1 - rows["rms_phi_c"] / rows["rms_phi_u"]), rtol=1e-12)


def test_study_is_bit_identical_for_any_thread_count_and_rerun() -> None:
    cfg = rd.StudyConfig(duration=350.0, seas=((2.5, 7.5),), chis=(math.radians(90.0),))
    a = rd.run_study(cfg, [1, 2, 3], threads=1)
    b = rd.run_study(cfg, [1, 2, 3], threads=2)
    c = rd.run_study(cfg, [1, 2, 3], threads=2)
    for k in a:
        assert np.array_equal(a[k], b[k]) and np.array_equal(b[k], c[k]), k
    # different seeds give different realisations
    assert len(np.unique(a["rms_phi_u"])) == 3


def test_uncontrolled_roll_matches_the_rao_target_on_average() -> None:
    # the filter gains are tuned on the linearised model so that open-loop roll RMS = RAO target
    cfg = rd.StudyConfig(seas=((2.5, 7.5),), chis=(math.radians(135.0),), duration=3000.0, t_on=0.0, t_step=1e9)
    target = rd.setups(cfg)[0]["target_phi"]
    rms = [rd.run_case(cfg, 0, 3, s)["rms_phi"] for s in (1, 2, 3, 4)]
    assert np.mean(rms) == pytest.approx(target, rel=0.1)


def test_rao_moment_disturbance_option() -> None:
    # RAO roll moment in the fin channel: its std matches the set-up, and the MIMO law damps it
    cfg = rd.StudyConfig(disturbance="rao", seas=((2.5, 7.5),), chis=(math.radians(135.0),), duration=1500.0)
    su = rd.setups(cfg)[0]
    assert su["gains"] == [0.0, 0.0] and su["w_std"][0] == 0.0
    ro = rd.run_case(cfg, 0, 3, 4)
    w = ro["w"][:, 1]
    assert np.all(ro["w"][:, 0] == 0.0)
    assert np.std(w) == pytest.approx(su["w_std"][1], rel=0.1)
    rc = rd.run_case(cfg, 0, 0, 4)
    np.testing.assert_array_equal(rc["w"], ro["w"])  # same realisation for the same seed
    assert rc["rms_phi"] < 0.8 * ro["rms_phi"]  # ~35 % RSR: the broadband RAO moment saturates the fins


def test_heading_reference_is_the_triple_pole_step_response() -> None:
    # zeta = 1 makes eq 12.11 (s + w)^3 psi_d = w^3 psi_ref: below its limits the desired heading after the
    # set-point step is psi_ref (1 - e^{-w tau} (1 + w tau + (w tau)^2 / 2)) (exact ZOH of a held step)
    cfg = rd.StudyConfig(seas=((0.3, 6.0),), chis=(math.radians(90.0),), duration=450.0, t_step=350.0, record_every=1)
    w, zeta, r_max, a_max = cfg.heading_reference or (0.0, 0.0, 0.0, 0.0)
    assert zeta == 1.0
    r = rd.run_case(cfg, 0, 0, 2)
    t, psi_d = r["t"], r["psi_d"]
    first = int(np.argmax(t >= cfg.t_step - 1e-9))
    tau = np.maximum(t - t[first], 0.0)
    want = cfg.psi_ref * (1.0 - np.exp(-w * tau) * (1.0 + w * tau + 0.5 * (w * tau) ** 2))
    np.testing.assert_allclose(psi_d, want, rtol=0, atol=1e-12)
    # the 10-deg step stays inside the rate and acceleration limits (so the linear response is exact)
    rate = np.diff(psi_d) / cfg.h
    assert np.max(np.abs(rate)) < r_max and np.max(np.abs(np.diff(rate) / cfg.h)) < a_max


def test_heading_reference_limits_hold_and_none_gives_the_bare_step() -> None:
    base = {"seas": ((0.3, 6.0),), "chis": (math.radians(90.0),), "duration": 420.0, "t_step": 350.0}
    r_max, a_max = math.radians(0.1), math.radians(0.01)
    r = rd.run_case(rd.StudyConfig(**base, record_every=1, heading_reference=(0.1, 1.0, r_max, a_max)), 0, 0, 2)
    rate = np.diff(r["psi_d"]) / 0.01
    assert np.max(rate) <= r_max * (1 + 1e-12)
    assert np.max(rate) > 0.99 * r_max  # the limit is reached, so it is the limit that holds the rate
    # from rest, the acceleration limit needs at least r_max / a_max = 10 s to reach that rate
    t_fast = r["t"][1:][rate > 0.99 * r_max][0]
    assert t_fast - 350.0 >= 0.99 * r_max / a_max
    s = rd.run_case(rd.StudyConfig(**base, record_every=1, heading_reference=None), 0, 0, 2)
    np.testing.assert_array_equal(s["psi_d"], np.where(s["t"] >= 350.0, math.radians(10.0), 0.0))
    with pytest.raises(marine.ConfigError, match="heading_reference"):
        rd.run_case(rd.StudyConfig(heading_reference=(0.1, 1.0)), 0, 0, 1)
    # the reference model's field under the StudyConfig field that holds it
    with pytest.raises(marine.ConfigError, match=r"^heading_reference: reference\.r_max: expected .*got -1"):
        rd.run_case(rd.StudyConfig(heading_reference=(0.1, 1.0, -1.0, 0.1)), 0, 0, 1)


def test_fig_3_12_run_keeps_the_fins_within_the_thesis_bound() -> None:
    # Fig 3.12 (sea state 5, 45 deg): fin force within 6e4 N and far from the 1e7 N limit; the heading
    # reference model keeps the rudder far from its 40-deg limit at the set-point step (bare step: ~25 deg)
    cfg = rd.from_scenario()
    r = rd.run_case(cfg, 3, 0, 1)
    assert r["peak_u"][1] <= 6.0e4
    assert r["peak_u"][1] <= 0.01 * r["limits"][1][0]
    t = r["t"]
    step = (t >= cfg.t_step) & (t < cfg.t_step + 100.0)
    rudder = np.degrees(np.abs(r["u"][:, 0]))
    bare = rd.run_case(rd.from_scenario(heading_reference=None), 3, 0, 1)
    assert np.max(rudder[step]) < 0.5 * np.max(np.degrees(np.abs(bare["u"][step, 0])))
    assert math.degrees(r["peak_u"][0]) < 0.25 * 40.0
