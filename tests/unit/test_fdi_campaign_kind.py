"""The fault campaign as a scenario file (kind ``fdi_campaign``) and its DP loop stepped from Python
(``DpLoop.fdi_campaign``: the FDI chain as the supervisor of the DP system), issue 15.

References: the core's own defaults (``CampaignSpec::default``: the bundled file must state
exactly the campaign that ``marine reproduce fdi`` ran from its literals) and a closed-loop
campaign run of the Rust engine (its logged measurements fed to the Python-stepped loop give its
logged commands bit for bit).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

import marine
from marine import fdi, fdi_runner
from marine.config import load_toml, resolve_scenario
from marine.dp import DpLoop
from marine.kinds import KINDS
from marine.reproduce import fdi as rfdi
from marine.runners import check_scenario, run_scenario


def _bundled() -> dict[str, Any]:
    return copy.deepcopy(load_toml(resolve_scenario("fdi_campaign")))


#: A small campaign: a main propeller lost and stalled at +35 %, an azimuth lost, one seed each.
SMALL = {"thrusters": [1, 4], "stall_fractions": [0.35], "n_seeds": 1, "n_fault_free": 1}


def test_the_kind_is_registered_and_the_bundled_file_validates() -> None:
    assert KINDS["fdi_campaign"].scenario is fdi_runner.FdiCampaignScenario
    assert check_scenario("fdi_campaign") == "fdi_campaign"


def test_the_bundled_file_is_the_campaign_of_the_core_defaults_bit_for_bit() -> None:
    # the same small campaign once from the file's values, once from the core's defaults
    d = _bundled()
    d["faults"].update(SMALL)
    d["fdi"]["n_calibration"] = 2
    from_file = fdi_runner.campaign_spec(fdi_runner.validate_scenario(d))
    df_file, des_file = fdi.campaign(from_file, threads=1)
    df_core, des_core = fdi.campaign({**SMALL, "n_calibration": 2}, threads=2)
    pd.testing.assert_frame_equal(df_file, df_core, check_exact=True)
    assert des_file == des_core
    # the report reads the file: with MARINE_FDI_SEEDS unset it runs the file's spec
    assert set(from_file) >= {"duration", "dt", "control_dt", "master_seed", "law", "false_alarms_per_hour"}


def test_reproduce_reads_the_bundled_file(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MARINE_FDI_SEEDS", raising=False)
    spec = rfdi.campaign_spec()
    assert spec == fdi_runner.campaign_spec(fdi_runner.validate_scenario(_bundled()))
    monkeypatch.setenv("MARINE_FDI_SEEDS", "1")
    assert {k: rfdi.campaign_spec()[k] for k in ("n_seeds", "n_fault_free")} == {"n_seeds": 1, "n_fault_free": 2}


def test_marine_run_writes_the_table_and_its_metrics(tmp_path: Path) -> None:
    d = _bundled()
    d["faults"].update(SMALL)
    d["fdi"].update(n_calibration=2, reconfigure=False)
    p = tmp_path / "c.toml"
    p.write_text(_toml(d))
    res = run_scenario(str(p), tmp_path / "out")
    df = pd.read_parquet(tmp_path / "out" / "campaign.parquet")
    faulty = df[df["thruster"] >= 0]
    # 2 thrusters x (loss + 1 stall level) x 1 seed, each run with and without reconfiguration (one
    # row), and one fault-free run
    assert len(faulty) == 2 * 2 * 1 and len(df) - len(faulty) == 1
    m = res.summary
    assert list(m) == [x.name for x in fdi_runner.METRICS]
    # reconfigure = false: the excursion is the one with c0 kept
    assert m["max_excursion"] == float(faulty["max_pos_noreconf"].max())
    assert 0.0 <= m["detection_rate"] <= 1.0 and m["false_alarms_per_hour"] >= 0.0


def test_a_share_over_no_runs_is_not_applicable_in_the_summary(tmp_path: Path) -> None:
    # faults on a main propeller only: the azimuth group 5-6 has no faulty run, so its isolation
    # share is undefined (NaN in the table, "n/a" in summary.md); the other shares are finite
    d = _bundled()
    d["faults"].update(thrusters=[0], stall_fractions=[], n_seeds=1, n_fault_free=0)
    d["fdi"]["n_calibration"] = 2
    p = tmp_path / "c.toml"
    p.write_text(_toml(d))
    res = run_scenario(str(p), tmp_path / "out")
    m = res.summary
    assert np.isnan(m["isolation_rate_5_6"])
    assert all(np.isfinite(m[k]) for k in ("detection_rate", "isolation_rate_1_4", "max_excursion"))
    text = (tmp_path / "out" / "summary.md").read_text()
    assert "| isolation_rate_5_6 | n/a (no such runs) | 1 |" in text and "nan" not in text


def _toml(d: dict[str, Any]) -> str:
    def v(x: Any) -> str:
        if isinstance(x, bool):
            return "true" if x else "false"
        if isinstance(x, str):
            return f'"{x}"'
        if isinstance(x, list):
            return "[" + ", ".join(v(y) for y in x) + "]"
        return repr(x)

    lines = [f"{k} = {v(x)}" for k, x in d.items() if not isinstance(x, dict)]
    for k, x in d.items():
        if isinstance(x, dict):
            lines += [f"[{k}]", *(f"{kk} = {v(y)}" for kk, y in x.items())]
    return "\n".join(lines) + "\n"


def test_the_sea_and_ekf_defaults_are_the_core_s_and_the_bundled_file_states_them() -> None:
    core = fdi.spec_dict(fdi.campaign_spec())
    default = fdi_runner.validate_scenario({"kind": "fdi_campaign"})
    bundled = fdi_runner.validate_scenario(_bundled())
    for section in ("sea", "ekf"):
        model = {k: list(v) if isinstance(v, tuple) else v for k, v in getattr(default, section).model_dump().items()}
        assert model == core[section]
        assert getattr(bundled, section) == getattr(default, section)
        assert set(_bundled()[section]) == set(core[section])  # the file states every key


def test_a_sea_key_reaches_the_run() -> None:
    """``[sea] wf_std`` is the stationary std of the WF motion added to the position measurement:
    the measured-minus-true north of a run has the variance of the WF motion plus the GNSS noise
    (0.5 m std, independent), sqrt(2^2 + 0.5^2) = 2.06 m with wf_std 2 m (a 400 s record of a
    0.8 rad/s motion: ~50 periods, so 20 % covers the sampling spread of the std)."""
    d = _bundled()
    d["faults"].update(SMALL)
    d["fdi"]["n_calibration"] = 1
    d["run"]["duration"] = 400.0
    d["faults"].update(t_fault_min=200.0, t_fault_max=250.0)
    d["sea"]["wf_std"] = [2.0, 2.0, 0.0]
    spec = fdi_runner.campaign_spec(fdi_runner.validate_scenario(d))
    tr, _ = fdi.campaign_run(2, spec=spec)
    err = (tr["north_m"] - tr["north"]).to_numpy()[::2]  # GNSS at 1 Hz: one row in two is fresh
    assert abs(float(np.std(err)) / np.hypot(2.0, 0.5) - 1.0) < 0.2, float(np.std(err))


@pytest.mark.parametrize(
    ("spec", "field", "value"),
    [
        ({"sea": {"w0": -0.8}}, "campaign.sea.w0", "-0.8"),
        ({"sea": {"wf_std": [0.25, -1.0, 0.01]}}, "campaign.sea.wf_std[1]", "-1"),
        ({"sea": {"hs": 2.5}}, "campaign.sea.hs", "unknown key"),
        ({"sea": {"bias_mean": [1.0, 2.0]}}, "campaign.sea.bias_mean", "[1.0, 2.0]"),
        ({"ekf": {"r_pos": 0.0}}, "campaign.ekf.r_pos", "0"),
        ({"ekf": {"p0_bias_std": [2e5, 0.0, 2e6]}}, "campaign.ekf.p0_bias_std[1]", "0"),
        ({"ekf": 3.0}, "campaign.ekf", "3.0"),
    ],
)
def test_the_core_refuses_bad_sea_and_ekf_values_naming_field_and_value(spec: dict, field: str, value: str) -> None:
    with pytest.raises(marine.ConfigError) as e:
        fdi.check_campaign(spec)
    msg = str(e.value)
    assert msg.startswith(field + ":") and "expected" in msg and value in msg and "\n" not in msg, msg


@pytest.mark.parametrize(
    ("section", "change", "field"),
    [
        ("sea", {"w0": 0.0}, "sea.w0"),
        ("sea", {"wf_std": [0.25, 0.25, -0.01]}, "sea.wf_std[2]"),
        ("sea", {"current_speed": -0.5}, "sea.current_speed"),
        ("sea", {"hs": 2.5}, "sea.hs"),
        ("ekf", {"q_b": [1e8, -1.0, 6.25e10]}, "ekf.q_b[1]"),
        ("ekf", {"r_heading": 0.0}, "ekf.r_heading"),
        ("ekf", {"p0_bias_std": [2e5, 2e5, 0.0]}, "ekf.p0_bias_std[2]"),
        ("system", {"allocation": "pinv"}, "system.allocation"),
        ("system", {"estimator": "state"}, "system.estimator"),
        ("system", {"control_dt": 0.2}, "system.control_dt"),
        ("faults", {"thrusters": [6]}, "faults.thrusters[0]"),
        ("faults", {"stall_fractions": [1.5]}, "faults.stall_fractions[0]"),
        ("fdi", {"velocity_noise": [0.005, 0.0, 0.001]}, "fdi.velocity_noise"),
        ("vessel", {"model": "osv"}, "vessel.model"),
    ],
)
def test_an_invalid_campaign_file_names_the_field(section: str, change: dict[str, Any], field: str) -> None:
    d = _bundled()
    d[section].update(change)
    with pytest.raises(marine.ConfigError) as e:
        fdi_runner.validate_scenario(d)
    msg = str(e.value)
    assert field in msg and "\n" not in msg.strip(), msg


def test_the_core_checks_the_time_window_at_validate(tmp_path: Path) -> None:
    d = _bundled()
    d["faults"].update(t_fault_min=300.0, t_fault_max=250.0)
    p = tmp_path / "c.toml"
    p.write_text(_toml(d))
    with pytest.raises(marine.ConfigError, match=r"campaign\.t_fault_max"):
        check_scenario(str(p))
    # the bound it broke is named too: t_fault_min (scenario fuzz, seed 20261224, moved the minimum)
    d["faults"].update(t_fault_min=400.0, t_fault_max=350.0)
    p.write_text(_toml(d))
    with pytest.raises(
        marine.ConfigError, match=r"campaign\.t_fault_max: expected a time in \[t_fault_min = 400, duration = 600\] s"
    ):
        check_scenario(str(p))


def test_stepping_a_campaign_run_s_measurements_reproduces_its_commands() -> None:
    """Thruster 2 (index 1) stalls at +35 %: detection, isolation and reconfiguration all happen
    inside the 400 s run, so the supervisor's decisions are compared too."""
    spec = {"duration": 400.0, "t_fault_max": 250.0, "n_calibration": 2}
    design = fdi.campaign_design(spec, threads=1)
    stall = fdi.stall_value(1, 0.35)
    tr, out = fdi.campaign_run(3, thruster=1, stall=stall, spec=spec, design=design)
    assert out.detected and out.reconfigured, out
    dp = DpLoop.fdi_campaign(fdi.campaign_spec(spec), fdi.design_of(design), t_fault=out.t_fault)
    assert dp.estimator == "ekf" and dp.n_thrusters == 6
    names = dp.log_names()
    assert names[:3] == ["tau_cmd_x", "tau_cmd_y", "tau_cmd_n"] and "isolated" in names
    f_cmd = tr[[c for c in tr.columns if c.startswith("f_cmd_")]].to_numpy()
    sup = tr[[f"ctrl_{n}" for n in names]].to_numpy()
    n = len(tr) - 1  # the last row is the end of the run, not a control sample
    got_f, got_log = np.empty((n, 6)), np.empty((n, len(names)))
    for j in range(n):
        row = tr.iloc[j]
        _, thrust, _ = dp.step(
            row[["north_ref", "east_ref", "psi_ref"]].to_numpy(dtype=float),
            eta_m=row[["north_m", "east_m", "psi_m"]].to_numpy(dtype=float),
            eta_new=[j % 2 == 0, j % 2 == 0, True],  # GNSS 1 Hz, compass every 0.5 s sample
            nu_m=row[["ctrl_y_u", "ctrl_y_v", "ctrl_y_r"]].to_numpy(dtype=float),  # the chain's input
            t=float(row["t"]),
        )
        got_f[j] = thrust
        got_log[j] = dp.log()
    assert np.array_equal(got_f, f_cmd[:n]), "thrust commands differ from the campaign run's"
    assert np.array_equal(got_log, sup[:n], equal_nan=True), "supervisor channels differ from the run's"
    assert got_log[-1, names.index("isolated")] == 1.0  # thruster 2 isolated by the Python-stepped loop


def test_an_fdi_loop_needs_the_measured_velocity() -> None:
    dp = DpLoop.fdi_campaign(fdi.campaign_spec({"n_calibration": 1}))
    with pytest.raises(marine.ConfigError, match="^nu_m:"):
        dp.step([0.0, 0.0, 0.0], eta_m=[0.0, 0.0, 0.0])
    b = marine.dp.DpLoopBatch(dp, 2)
    with pytest.raises(marine.ConfigError, match="^nu_m:"):
        b.step(np.zeros((2, 3)), eta_m=np.zeros((2, 3)))
    with pytest.raises(marine.ConfigError, match="^t_fault:"):
        marine.dp.DpLoopBatch(dp, 2, t_fault=[200.0])
    with pytest.raises(marine.ConfigError, match="^t_fault:"):
        marine.dp.DpLoopBatch(DpLoop("supply", control_dt=0.5, law="pid"), 2, t_fault=[200.0, 300.0])


def test_a_batch_of_fdi_loops_equals_single_loops_for_any_thread_count() -> None:
    """Three fault-tolerant loops, each fed its own campaign run's measurements (thruster 2 stalls
    at +35 %, three seeds, three onsets): the batch gives each single loop's commands and
    supervisor channels bit for bit on 1, 2 and 3 threads, and isolates the fault in each."""
    spec = {"duration": 400.0, "t_fault_max": 250.0, "n_calibration": 2}
    design = fdi.campaign_design(spec, threads=1)
    stall = fdi.stall_value(1, 0.35)
    runs = [fdi.campaign_run(seed, thruster=1, stall=stall, spec=spec, design=design) for seed in (3, 4, 5)]
    onsets = [out.t_fault for _, out in runs]
    assert len(set(onsets)) == 3  # three different onsets: each supervisor classifies by its own
    n, steps = len(runs), len(runs[0][0]) - 1

    def rows(j: int, cols: list[str]) -> np.ndarray:
        return np.array([tr.iloc[j][cols].to_numpy(dtype=float) for tr, _ in runs])

    inputs = []
    for j in range(steps):
        inputs.append(
            {
                "eta_ref": rows(j, ["north_ref", "east_ref", "psi_ref"]),
                "eta_m": rows(j, ["north_m", "east_m", "psi_m"]),
                "eta_new": np.array([[j % 2 == 0, j % 2 == 0, True]] * n),
                "nu_m": rows(j, ["ctrl_y_u", "ctrl_y_v", "ctrl_y_r"]),
                "t": float(runs[0][0].iloc[j]["t"]),
            }
        )
    singles = [DpLoop.fdi_campaign(fdi.campaign_spec(spec), fdi.design_of(design), t_fault=t) for t in onsets]
    names = singles[0].log_names()
    want_out = np.empty((steps, n, 3 + 2 * 6))
    want_log = np.empty((steps, n, len(names)))
    for j, x in enumerate(inputs):
        for i, s in enumerate(singles):
            out = s.step(
                x["eta_ref"][i], eta_m=x["eta_m"][i], eta_new=x["eta_new"][i].tolist(), nu_m=x["nu_m"][i], t=x["t"]
            )
            want_out[j, i] = np.concatenate(out)
            want_log[j, i] = s.log()
    proto = DpLoop.fdi_campaign(fdi.campaign_spec(spec), fdi.design_of(design))
    for threads in (1, 2, 3):
        b = marine.dp.DpLoopBatch(proto, n, threads=threads, t_fault=onsets)
        assert b.log_names() == names
        for j, x in enumerate(inputs):
            out = b.step(**x)
            assert np.array_equal(np.concatenate(out, axis=1), want_out[j]), f"threads {threads}, sample {j}"
            assert np.array_equal(b.log(), want_log[j], equal_nan=True), f"threads {threads}, sample {j}"
    # the single loops are the campaign runs' own loops (their thrust is the runs' command) ...
    for i, (tr, _) in enumerate(runs):
        f_cmd = tr[[c for c in tr.columns if c.startswith("f_cmd_")]].to_numpy()[:steps]
        assert np.array_equal(want_out[:, i, 3:9], f_cmd)
    # ... and every one isolates thruster 2 (index 1)
    assert np.all(want_log[-1, :, names.index("isolated")] == 1.0)
