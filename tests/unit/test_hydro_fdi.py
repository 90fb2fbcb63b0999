"""The thruster FDI and reconfiguration on an imported vessel (issue 18): kind ``fdi_campaign``
with ``[vessel] hydro`` (bundled ``fdi_barge_campaign``), the campaign's DP system and FDI
supervisor on the barge's surge/sway/yaw projection with its own six thrusters.

Independent values:

* the detection delay bound from the FDI tuning: a complete loss of thruster ``i`` delivering
  ``u_i`` changes the parity residual ``r = T_bar f / (s + a)`` by ``delta = -T_bar[:, i] u_i / a``
  (DC gain ``1/a`` of the parity filter); the residual is within 10 % of that after
  ``t_90 = ln(10) / a`` plus ``3 T_i`` of the thruster lag, and from then on a CUSUM of channel
  ``j`` (``g += (nu / sigma^2) (|r - mu0| - nu / 2)``) crosses its threshold ``h`` after at most
  ``n_j = h sigma^2 / (nu (0.9 |delta_j| - nu / 2))`` samples without noise; the bound allows twice
  that (noise) on the fastest channel whose ``0.9 |delta_j| > nu``;
* isolation: the faulty thruster's own index (the injected fault);
* no alarm in the fault-free run of the same seed (design rate 0.1/h over 450 armed seconds).
"""

from __future__ import annotations

import math
import tomllib
from typing import Any

import numpy as np
import pytest

from marine import fdi
from marine.errors import ConfigError
from marine.fdi_runner import campaign_spec, validate_scenario
from marine.hydro.fdi import fdi_plant
from marine.runners import resolve_scenario

SCENARIO = resolve_scenario("fdi_barge_campaign")
T_FAULT = 300.0
SEED = 5
#: station kept after reconfiguration: the largest excursion after the fault stays below
#: 2 m (a tenth of the hull length; the fault-free excursion is set by the 0.5 m GNSS noise
#: through the EKF and the 0.1 m WF motion)
STATION_M = 2.0


def _scenario() -> Any:
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    return validate_scenario(d)


@pytest.fixture(scope="module")
def setup() -> tuple[Any, Any, dict[str, Any], dict[str, Any]]:
    sc = _scenario()
    plant = fdi_plant(sc.vessel, str(SCENARIO))
    assert plant is not None
    spec = campaign_spec(sc)
    spec.update(t_fault_min=T_FAULT, t_fault_max=T_FAULT)
    design = fdi.campaign_design(spec, threads=2, plant=plant)
    return sc, plant, spec, design


def _delay_bound(design: dict[str, Any], t_bar: np.ndarray, i: int, u_i: float, lag: float, h: float) -> float:
    a = design["a"]
    delta = -t_bar[:, i] * u_i / a
    best = math.inf
    for j in range(3):
        _mu0, sigma, nu, thr = design["psa"][j]
        drift = 0.9 * abs(delta[j]) - 0.5 * nu
        if 0.9 * abs(delta[j]) > nu:
            best = min(best, 2.0 * math.ceil(thr * sigma**2 / (nu * drift)) * h)
    return math.log(10.0) / a + 3.0 * lag + best


@pytest.mark.parametrize("thruster", [0, 1, 2, 3, 4, 5])
def test_a_thruster_loss_on_the_barge_is_detected_isolated_and_reconfigured(
    setup: tuple[Any, Any, dict[str, Any], dict[str, Any]], thruster: int
) -> None:
    sc, plant, spec, design = setup
    df, out = fdi.campaign_run(SEED, thruster, spec=spec, design=design, plant=plant)
    th = sc.vessel.thrusters
    t_bar = np.array(
        [
            [math.cos(math.radians(t.alpha_deg)) for t in th],
            [math.sin(math.radians(t.alpha_deg)) for t in th],
            [t.x * math.sin(math.radians(t.alpha_deg)) - t.y * math.cos(math.radians(t.alpha_deg)) for t in th],
        ]
    )
    t = df["t"].to_numpy()
    u_i = float(df[f"f_{th[thruster].name}"].to_numpy()[np.searchsorted(t, T_FAULT) - 1])
    assert abs(u_i) > 2e3, f"thruster {thruster} nearly idle before the fault ({u_i} N): not a test of detection"
    bound = _delay_bound(design, t_bar, thruster, u_i, th[thruster].time_constant, spec["control_dt"])
    assert out.t_fault == pytest.approx(T_FAULT)
    assert out.detected, out
    assert out.false_alarms == 0, out
    assert out.isolated == thruster, out
    assert 0.0 <= out.detection_delay <= bound, (out.detection_delay, bound)
    assert out.reconfigured
    assert out.max_pos <= STATION_M, out


def test_the_fault_free_barge_run_of_the_same_seed_raises_no_alarm(
    setup: tuple[Any, Any, dict[str, Any], dict[str, Any]],
) -> None:
    _sc, plant, spec, design = setup
    _df, out = fdi.campaign_run(SEED, None, spec=spec, design=design, plant=plant)
    assert not out.detected and out.false_alarms == 0 and out.isolated == -1, out
    assert out.max_pos <= STATION_M


def test_an_imported_fdi_vessel_needs_six_thrusters_and_its_sea() -> None:
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"]["thrusters"] = d["vessel"]["thrusters"][:5]
    with pytest.raises(ConfigError, match="six"):
        validate_scenario(d)
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    del d["sea"]
    with pytest.raises(ConfigError, match="own \\[sea\\]"):
        validate_scenario(d)
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"]["thrusters"][4]["alpha_deg"] = 0.0  # both azimuths along x: T_bar P singular
    d["vessel"]["thrusters"][5]["alpha_deg"] = 0.0
    with pytest.raises(ConfigError, match="T_bar P"):
        fdi_plant(validate_scenario(d).vessel, str(SCENARIO))


def test_options_of_an_imported_fdi_vessel_are_refused_without_one() -> None:
    # the supply vessel of Table 4.1 has no database: its options are errors, not ignored
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["vessel"] = {"symmetry_tol": 0.2, "damping": [1.0, 2.0, 3.0]}
    with pytest.raises(ConfigError, match=r"vessel: expected damping, symmetry_tol only with hydro = 'file'"):
        validate_scenario(d)


def test_marine_run_of_the_bundled_barge_campaign_detects_and_isolates_every_loss(tmp_path: Any) -> None:
    # every injected loss (six thrusters x two seeds, random onsets in [250, 350] s) is detected
    # and isolated to the injected thruster, reconfiguration keeps station within STATION_M
    from marine.runners import run_scenario

    res = run_scenario("fdi_barge_campaign", tmp_path / "out")
    m = res.summary
    assert m["detection_rate"] == 1.0
    assert m["isolation_rate_1_4"] == 1.0 and m["isolation_rate_5_6"] == 1.0
    assert m["max_excursion"] <= STATION_M
    import pandas as pd

    df = pd.read_parquet(tmp_path / "out" / "campaign.parquet")
    faulty = df[df["thruster"] >= 0]
    assert sorted(set(faulty["thruster"])) == [0, 1, 2, 3, 4, 5]
    assert bool((faulty["isolated"] == faulty["thruster"]).all())
