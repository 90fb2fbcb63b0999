"""The fault campaign's typed boundary (issue 16): ``CampaignSpec`` / ``SeaState`` / ``EkfTuning`` /
``FdiDesign`` built field by field, their defaults, their errors and the dict round trips.

References: the bundled scenario file (its literals are the campaign of ``marine reproduce fdi``,
written out independently of the core's ``Default`` impls) and the values given to a constructor.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import pytest

import marine
from marine import fdi, fdi_runner
from marine.config import load_toml, resolve_scenario
from marine.fdi import CampaignSpec, EkfTuning, FdiDesign, SeaState


def _bundled() -> dict[str, Any]:
    return copy.deepcopy(load_toml(resolve_scenario("fdi_campaign")))


def test_the_typed_spec_s_defaults_are_the_scenario_file_s() -> None:
    # the bundled file states every key with its literal value; a file stating none leaves each
    # field to the core's default: both give the spec of no arguments
    bundled = fdi_runner.core_spec(fdi_runner.validate_scenario(_bundled()))
    empty = fdi_runner.core_spec(fdi_runner.validate_scenario({"kind": "fdi_campaign"}))
    assert bundled == CampaignSpec()
    assert empty == CampaignSpec()
    d = _bundled()
    spec = CampaignSpec()
    for key, field in (("duration", "duration"), ("dt", "dt"), ("control_dt", "control_dt"), ("seed", "master_seed")):
        assert getattr(spec, field) == d["run"][key]
    for key in ("thrusters", "stall_fractions", "t_fault_min", "t_fault_max", "n_seeds", "n_fault_free"):
        assert getattr(spec, key) == d["faults"][key]
    for key in ("t_arm", "false_alarms_per_hour", "change_sigmas", "parity_pole", "window", "confirm"):
        assert getattr(spec, key) == d["fdi"][key]
    assert (spec.n_calibration, spec.leu_reading) == (d["fdi"]["n_calibration"], d["fdi"]["leu_reading"])
    assert list(spec.velocity_noise) == d["fdi"]["velocity_noise"]
    assert spec.law == d["system"]["law"]
    assert (spec.k_p, spec.pid_w_n, spec.track_time) == tuple(d["tuning"][k] for k in ("k_p", "pid_w_n", "track_time"))
    for section, obj in (("sea", spec.sea), ("ekf", spec.ekf)):
        for key, value in d[section].items():
            got = getattr(obj, key)
            assert (list(got) if isinstance(got, tuple) else got) == value, (section, key)
    # a key stated in the file reaches its field
    d["run"]["duration"] = 400.0
    d["sea"]["w0"] = 0.7
    changed = fdi_runner.core_spec(fdi_runner.validate_scenario(d), seed=5)
    assert (changed.duration, changed.sea.w0, changed.master_seed) == (400.0, 0.7, 5)
    assert changed != spec


@pytest.mark.parametrize(
    ("make", "field", "value"),
    [
        (lambda: CampaignSpec(dt=-0.1), "campaign.dt", "-0.1"),
        (lambda: CampaignSpec(duration=math.nan), "campaign.duration", "NaN"),
        (lambda: CampaignSpec(n_seeds=-1), "campaign.n_seeds", "-1"),
        (lambda: CampaignSpec(n_seeds=2.5), "campaign.n_seeds", "2.5"),
        (lambda: CampaignSpec(control_dt=0.25), "campaign.control_dt", "0.25"),
        (lambda: CampaignSpec(thrusters=[0, 6]), "campaign.thrusters[1]", "6"),
        (lambda: CampaignSpec(velocity_noise=[0.1, 0.1]), "campaign.velocity_noise", "[0.1, 0.1]"),
        (lambda: CampaignSpec(law="lqr"), "campaign.law", "lqr"),
        (lambda: CampaignSpec(sea={"w0": 1.0}), "campaign.sea", "{'w0': 1.0}"),
        (lambda: SeaState(wf_std=[0.25, 0.25]), "campaign.sea.wf_std", "[0.25, 0.25]"),
        (lambda: SeaState(bias_time_constant=0.0), "campaign.sea.bias_time_constant", "0"),
        (lambda: EkfTuning(r_pos=-0.5), "campaign.ekf.r_pos", "-0.5"),
        (lambda: EkfTuning(q_b=[1e8, math.inf, 1e10]), "campaign.ekf.q_b[1]", "inf"),
        (lambda: FdiDesign(max_sine=2.0), "design.max_sine", "2"),
        (lambda: FdiDesign(leu=[0.0, -1.0, 1.0, 1.0]), "design.leu.sigma", "-1"),
        (lambda: FdiDesign(psa=[[0.0, 1.0, 1.0, 1.0]] * 2), "design.psa", "(length 2)"),
        (lambda: FdiDesign(window=-3), "design.window", "-3"),
        (lambda: FdiDesign(leu_reading="up"), "leu_reading", "up"),
    ],
)
def test_a_constructor_error_names_the_field_and_the_value(make: Any, field: str, value: str) -> None:
    with pytest.raises(marine.ConfigError) as e:
        make()
    msg = str(e.value)
    assert field + ":" in msg.split(" expected")[0] and "expected" in msg and value in msg, msg


def test_a_given_value_is_kept_and_the_rest_are_the_defaults() -> None:
    s = CampaignSpec(duration=400.0, thrusters=[1, 4], sea=SeaState(w0=0.7), law="pid")
    d = CampaignSpec()
    assert (s.duration, s.thrusters, s.sea.w0, s.law) == (400.0, [1, 4], 0.7, "pid")
    assert (s.dt, s.sea.wf_std, s.ekf) == (d.dt, d.sea.wf_std, d.ekf)
    des = FdiDesign(psa=[[1.0, 2.0, 3.0, 4.0]] * 3, window=7)
    assert des.psa == ((1.0, 2.0, 3.0, 4.0),) * 3 and des.window == 7 and des.leu == FdiDesign().leu


def test_the_dict_forms_round_trip() -> None:
    s = CampaignSpec(duration=400.0, stall_fractions=[0.5], sea=SeaState(bias_mean=[1.0, 2.0, 3.0]))
    d = fdi.spec_dict(s)
    assert d["sea"]["bias_mean"] == [1.0, 2.0, 3.0] and d["duration"] == 400.0
    assert fdi.campaign_spec(d) == s
    des = FdiDesign(a=0.3, lam=[0.1, 0.2, 0.3], leu_reading="sign")
    dd = fdi.design_dict(des)
    assert dd["lambda"] == [0.1, 0.2, 0.3] and dd["leu_reading"] == "sign"
    assert fdi.design_of(dd) == des


def test_a_spec_or_design_dict_with_a_wrong_key_names_it() -> None:
    with pytest.raises(marine.ConfigError, match=r"^campaign\.bogus: expected one of \['duration'"):
        fdi.campaign_spec({"bogus": 1})
    with pytest.raises(marine.ConfigError, match=r"^campaign\.ekf\.r: expected one of \['wf_damping'"):
        fdi.campaign_spec({"ekf": {"r": 1}})
    d = fdi.design_dict(FdiDesign())
    del d["h"]
    with pytest.raises(marine.ConfigError, match=r"^design\.h: expected a key"):
        fdi.design_of(d)
    with pytest.raises(marine.ConfigError, match=r"^design\.lam: expected one of"):
        fdi.design_of({**fdi.design_dict(FdiDesign()), "lam": [0.2] * 3})


def test_the_table_columns_and_outcome_fields_are_the_result_classes_fields() -> None:
    # one declaration (the binding's struct) gives the attributes and the column order
    import inspect

    from marine._core.studies import CampaignOutcome, CampaignTable

    for cls, names in ((CampaignTable, fdi.TABLE_COLUMNS), (CampaignOutcome, fdi.OUTCOME_FIELDS)):
        attrs = {
            n for n, v in inspect.getmembers(cls) if inspect.isgetsetdescriptor(v) or inspect.ismemberdescriptor(v)
        }
        assert set(names) == attrs and len(names) == len(attrs)
    assert fdi.TABLE_COLUMNS[:3] == ("run", "seed", "thruster")
