"""``[system]`` in scenario kind ``dp``: the shared DP-system model (marine.config.SystemSection) of
kinds dp and dp_study, built by the core's ``DpSystem::build`` (issue 15).

The reference for the equivalence is the ``[controller]`` run of the same file (the built-in PID
alone); the station-keeping bounds come from the case itself (its sensors and initial offset);
the invalid combinations are the core's ``DpSystemSpec::check`` and the kind's own rules, each a
one-line :class:`marine.ConfigError` naming the field.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest

import marine
from marine import dp_runner, dp_study
from marine.config import SystemSection, load_toml, resolve_scenario
from marine.runners import check_scenario


def _file(name: str, duration: float) -> dict[str, Any]:
    d = copy.deepcopy(load_toml(resolve_scenario(name)))
    d.pop("sweep", None)
    d["run"]["duration"] = duration
    d["output"] = {"parquet": False, "csv": False, "plots": False}
    return d


def _run(data: dict[str, Any], source: str | None = None) -> tuple[dict[str, float], Any]:
    sc = dp_runner.validate_scenario(data)
    m, res = dp_runner._simulate_jobs([sc], [sc.run.seed], [True], 1, source)[0]
    assert res is not None
    return m, res


def test_one_system_model_for_both_kinds() -> None:
    # one home: the same class validates [system] of kind dp and of kind dp_study
    assert dp_runner.DpScenario.model_fields["system"].annotation == SystemSection | None
    assert dp_study.DpStudyScenario.model_fields["system"].annotation is SystemSection


def test_system_equivalent_to_controller_is_the_same_run_bit_for_bit() -> None:
    base = _file("dp_supply_station_keeping", 700.0)  # past the set-point change at 600 s
    ref_m, ref = _run(base)
    d = copy.deepcopy(base)
    d["controller"].pop("feedback")  # the estimator is [system]'s
    d["system"] = {"estimator": "state", "law": "pid", "allocation": "pinv"}
    m, got = _run(d)
    assert list(got.names) == list(ref.names)
    assert np.array_equal(got.data, ref.data), "the [system] run differs from the [controller] run"
    assert m == ref_m
    # the keys left out are the same choices (the kind's defaults)
    d["system"] = {}
    _, got = _run(d)
    assert np.array_equal(got.data, ref.data)
    # and through marine.sim.simulate (dp_runner.build) too
    sc_ref, sc = dp_runner.validate_scenario(base), dp_runner.validate_scenario(d)
    assert np.array_equal(dp_runner.build(sc, 5).data, dp_runner.build(sc_ref, 5).data)


def _holds_station(res: Any, t_from: float, bound: float) -> float:
    t = res["t"]
    sel = t >= t_from
    e = np.hypot(res["north"][sel] - res["north_ref"][sel], res["east"][sel] - res["east_ref"][sel])
    assert np.all(np.isfinite(e))
    assert float(np.max(e)) <= bound, f"max excursion {np.max(e):.3f} m > {bound:.3f} m after {t_from} s"
    return float(np.max(e))


@pytest.mark.parametrize(
    ("law", "allocation", "eta0"),
    [
        ("dtvsc", "qp", [-3.0, 2.0, -5.0]),
        ("pid", "qp", [-3.0, 2.0, -5.0]),
        ("dtvsc", "qp", [3.0, -2.0, 5.0]),
        ("pid", "qp", [3.0, -2.0, 5.0]),
        ("dtvsc", "dynamic", [-3.0, 2.0, -5.0]),
        ("dtvsc", "pinv", [-3.0, 2.0, -5.0]),
    ],
)
def test_dtvsc_and_qp_on_the_barge_hold_station(law: str, allocation: str, eta0: list[float]) -> None:
    """The imported barge (four azimuths) starts sqrt(3^2 + 2^2) = 3.6 m off its set-point with
    state feedback and no wave motion on the state. Station kept: from 600 s (18 position time
    constants 1/K_p of the DTVSC's nu*, 1/0.03 s = 33 s, and 48 of the PID's 0.08 rad/s) the LF
    position stays within 10 % of the initial offset (a first-order decay of 18 time constants
    leaves e^-18 of it; the bound leaves room for the current's load).

    Two starts: south-west of the set-point (the first demand is ahead, where the non-reversible
    azimuths point at 0 deg) and the file's own start north-east of it, whose first demand is
    astern of every azimuth: the QP's exact optimum there is zero thrust, and only its idle-thruster
    rule (turn towards the demand at the rate limit, docs/decisions/dp.md) gets the azimuths round."""
    d = _file("dp_barge_station_keeping", 900.0)
    d["vessel"]["eta0"] = eta0
    if law == "dtvsc":
        for k in ("omega_n", "zeta", "feedback"):
            d["controller"].pop(k, None)
    else:
        d["controller"].pop("feedback", None)
    d["system"] = {"law": law, "allocation": allocation}
    m, res = _run(d, str(resolve_scenario("dp_barge_station_keeping")))
    offset = math.hypot(3.0, 2.0)
    _holds_station(res, 600.0, 0.1 * offset)
    assert m["max_thrust_ratio"] <= 1.0 + 1e-9  # the allocation respects the ratings


def test_ekf_in_kind_dp_is_tuned_from_the_file_and_holds_station() -> None:
    """Supply vessel, EKF on the GNSS/compass with the file's WF motion (1.5 m, 1.5 deg intensity:
    stationary std 1.5 sqrt(0.1 * 0.8) = 0.42 m). Held from 400 s within 4 stationary WF stds
    plus 4 GNSS stds (0.3 m): what the filter may pass on of the two noises it is told about."""
    d = _file("dp_supply_station_keeping", 590.0)  # before the set-point change at 600 s
    d["controller"].pop("feedback")
    d["system"] = {"estimator": "ekf"}
    _, res = _run(d)
    k = math.sqrt(0.1 * 0.8)
    bound = 4.0 * 1.5 * k + 4.0 * 0.3
    _holds_station(res, 400.0, bound)


def test_fixed_qp_and_reconfig_run_on_the_supply_thrusters() -> None:
    # fixed-direction thrusters only: the fixed-direction QP and the reconfiguration bank's c0
    d = _file("dp_supply_station_keeping", 590.0)
    d["controller"].pop("feedback")
    for allocation in ("fixed_qp", "reconfig"):
        d["system"] = {"allocation": allocation, "law": "dtvsc"}
        for k in ("omega_n", "zeta"):
            d["controller"].pop(k, None)
        m, res = _run(d)
        _holds_station(res, 400.0, 0.5 * math.hypot(6.0, -4.0))
        assert m["max_thrust_ratio"] <= 1.0 + 1e-9, allocation


BAD = [
    # the core's DpSystemSpec::check, on the file's thrusters
    ("dp_barge_station_keeping", {"allocation": "fixed_qp"}, "system.allocation", "fixed_qp"),
    ("dp_barge_station_keeping", {"allocation": "reconfig"}, "system.allocation", "reconfig"),
    ("dp_supply_station_keeping", {"allocation": "qp"}, "system.allocation", "fixed-direction"),
    ("dp_supply_station_keeping", {"allocation": "dynamic"}, "system.allocation", "fixed-direction"),
    # the kind's own rules
    ("dp_supply_station_keeping", {"control_dt": 0.2}, "system.control_dt", "run.control_dt"),
    ("dp_supply_station_keeping", {"setting": "thesis"}, "system.setting", "dp_study"),
    ("dp_supply_station_keeping", {"dtvsc": {"omega_v": 2.0}}, "system.dtvsc", "hull"),
    ("dp_supply_station_keeping", {"allocation": "pinv", "qp_solver": "clarabel"}, "system.qp_solver", "'qp'"),
    ("dp_supply_station_keeping", {"estimator": "kalman"}, "system.estimator", "'ekf'"),
    ("dp_supply_station_keeping", {"allocation": "lp"}, "system.allocation", "'pinv'"),
]


@pytest.mark.parametrize(("name", "system", "field", "word"), BAD)
def test_an_invalid_combination_is_a_one_line_config_error(
    name: str, system: dict[str, Any], field: str, word: str
) -> None:
    d = _file(name, 10.0)
    d["controller"].pop("feedback", None)
    d["system"] = system
    with pytest.raises(marine.ConfigError) as e:
        dp_runner.check(dp_runner.validate_scenario(d), None, str(resolve_scenario(name)))
    msg = str(e.value)
    assert field in msg and word in msg and "\n" not in msg.strip(), msg


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"controller": {"feedback": "measured"}}, "controller.feedback"),
        ({"controller": {"omega_n": [0.1, 0.1, 0.1]}, "system": {"law": "dtvsc"}}, "controller.omega_n"),
        ({"sensors": {"gnss": {"noise_std": 0.0}}, "system": {"estimator": "ekf"}}, "sensors.gnss.noise_std"),
        ({"sensors": {"compass": {"noise_std_deg": 0.0}}, "system": {"estimator": "ekf"}}, "compass.noise_std_deg"),
    ],
)
def test_controller_and_sensor_keys_that_contradict_system_are_named(change: dict[str, Any], field: str) -> None:
    d = {"kind": "dp", "run": {"duration": 10.0, "dt": 0.1, "control_dt": 0.5}, "system": {}}
    for k, v in change.items():
        d.setdefault(k, {}).update(v)
    with pytest.raises(marine.ConfigError) as e:
        dp_runner.validate_scenario(d)
    msg = str(e.value)
    assert field in msg and "\n" not in msg.strip(), msg


def test_marine_validate_refuses_an_allocation_the_thrusters_cannot_take(tmp_path: Any) -> None:
    p = tmp_path / "bad.toml"
    p.write_text(
        'kind = "dp"\n[run]\nduration = 10.0\ndt = 0.1\ncontrol_dt = 0.5\n[system]\nlaw = "dtvsc"\nallocation = "qp"\n'
    )
    msg = r"^system\.allocation: dp\.allocation: expected .* got qp with the fixed"
    with pytest.raises(marine.ConfigError, match=msg):
        check_scenario(str(p))


def test_every_allocation_name_is_offered_by_the_core_and_a_misfit_names_those_that_fit() -> None:
    """The file's allocation names (``config.AllocationName``) are the core's list: an unknown name
    is refused with all of them, and a misfit (an azimuth allocation on the supply's fixed
    thrusters; ``reconfig`` on CyberShip 3's azimuths) offers exactly those that take the
    thrusters (pinv on any; fixed_qp and reconfig fixed directions; static, dynamic, qp azimuths)."""
    import typing

    from marine.config import AllocationName
    from marine.dp import DpLoop

    names = typing.get_args(AllocationName)
    with pytest.raises(marine.ConfigError) as e:
        DpLoop("supply", control_dt=0.5, law="pid", allocation="nope")
    msg = str(e.value)
    assert msg.startswith("allocation:") and all(f'"{n}"' in msg for n in names), msg
    assert msg.count('"') == 2 * len(names), msg  # no name the file does not know
    fixed, steerable = {"pinv", "fixed_qp", "reconfig"}, {"pinv", "static", "dynamic", "qp"}
    for vessel, alloc, fits in (("supply", "qp", fixed), ("cybership3", "reconfig", steerable)):
        with pytest.raises(marine.ConfigError) as e:
            DpLoop(vessel, control_dt=0.5, law="pid", allocation=alloc)
        offer = str(e.value).split("expected ")[1].split(" (")[0]
        assert {n for n in names if f'"{n}"' in offer} == fits, str(e.value)
