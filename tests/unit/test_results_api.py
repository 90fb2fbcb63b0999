"""Results of every kind: ``to_pandas()``, ``plot()``, a readable repr and Jupyter HTML (issue 19 §3.7);
capability from Python without a TOML-shaped dict."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import marine
from marine import waves
from marine.capability import (
    CapabilityResult,
    CapabilityScenario,
    ThrusterSection,
    VesselSection,
    run_capability,
)
from marine.config import load_toml
from marine.sim import Pid, SimResult, simulate
from marine.vessels import Thrusters, Vessel3


def _check_result(res: Any, columns: list[str]) -> None:
    import matplotlib.pyplot as plt

    df = res.to_pandas()
    assert list(df.columns)[: len(columns)] == columns
    assert len(df) > 0
    html = res._repr_html_()
    assert html.startswith("<div><strong>") and "<table" in html
    assert type(res).__name__ in repr(res)
    ax = res.plot()
    assert ax.get_lines(), "plot() drew nothing"
    plt.close("all")


def _small_vessel() -> CapabilityScenario:
    return CapabilityScenario(
        vessel=VesselSection(
            name="box", length=80.0, beam=18.0, draft=6.0, frontal_wind_area=300.0, lateral_wind_area=900.0
        ),
        thrusters=[
            ThrusterSection(name="bow", kind="tunnel", x=35.0, y=0.0, f_max=2e5),
            ThrusterSection(name="az_p", kind="azimuth", x=-35.0, y=-6.0, f_max=5e5),
            ThrusterSection(name="az_s", kind="azimuth", x=-35.0, y=6.0, f_max=5e5),
        ],
        analysis={"direction_step_deg": 30.0},
    )


def test_capability_from_models_equals_capability_from_the_dict() -> None:
    sc = _small_vessel()
    from_models = run_capability(sc)
    from_dict = run_capability(sc.model_dump(exclude_none=True))
    np.testing.assert_array_equal(from_models.intact, from_dict.intact)
    assert from_models.single.keys() == {"bow", "az_p", "az_s"}
    # losing a thruster never raises the level held
    assert np.all(from_models.worst_single <= from_models.intact)


def test_capability_from_a_bundled_name_equals_the_loaded_file() -> None:
    a = run_capability("capability_osv", failures=False)
    b = run_capability(load_toml("capability_osv"), failures=False)
    np.testing.assert_array_equal(a.intact, b.intact)


def test_capability_result_is_readable() -> None:
    res = run_capability(_small_vessel())
    assert isinstance(res, CapabilityResult)
    s = res.summary()
    assert s["directions"] == 12 and s["failures"] == 3
    assert s["worst_single_min"] == pytest.approx(float(res.worst_single.min()))
    df = res.to_pandas()
    assert list(df.columns) == ["direction_deg", "intact", "fail:bow", "fail:az_p", "fail:az_s", "worst_single"]
    _check_result(res, ["direction_deg", "intact"])


def test_capability_rejects_other_objects() -> None:
    with pytest.raises(marine.ConfigError, match="scenario"):
        run_capability(3.0)  # type: ignore[arg-type]


def test_wave_series_result() -> None:
    rec = waves.wave_field(waves.spectrum("jonswap", 2.0, tp=8.0), seed=1).time_series(0.5, 40, with_slope=True)
    _check_result(rec, ["t", "elevation", "slope_x", "slope_y"])
    assert rec.summary()["hs_estimate"] == pytest.approx(4 * float(np.std(rec.elevation)), rel=1e-12)


def test_sim_result() -> None:
    v = Vessel3.builtin("supply")
    r = simulate(
        v,
        Thrusters.supply_table_4_1(0.0, 0.0),
        Pid.from_bandwidth(v, 0.08),
        dt=0.1,
        control_dt=0.1,
        duration=5.0,
    )
    assert isinstance(r, SimResult)
    _check_result(r, ["t"])
    assert "channels" in repr(r) and "rows" in repr(r)


def test_sweep_result(tmp_path: Path) -> None:
    from marine.sweep import load_results, run_sweep

    scen = tmp_path / "s.toml"
    text = load_toml("capability_osv")
    assert text["kind"] == "capability"
    scen.write_text(
        """kind = "capability"
[vessel]
length = 50.0
beam = 12.0
draft = 4.0
frontal_wind_area = 100.0
lateral_wind_area = 400.0
[[thrusters]]
name = "bow"
kind = "tunnel"
x = 20.0
y = 0.0
f_max = 8e4
[[thrusters]]
name = "aft"
kind = "azimuth"
x = -22.0
y = 0.0
f_max = 1.5e5
[analysis]
direction_step_deg = 90.0
tolerance = 1e-3
[sweep]
n_runs = 4
root_seed = 3
batch_size = 2
[sweep.vary]
"thrusters.0.f_max" = { dist = "grid", values = [5e4, 1e5] }
""",
        encoding="utf-8",
    )
    res = run_sweep(scen, tmp_path / "out", workers=1, summarise=False)
    df = res.to_pandas()
    assert df.equals(load_results(tmp_path / "out").to_pandas())
    assert list(df["run"]) == [0, 1, 2, 3]
    assert res.summary()["n_runs"] == 4
    _check_result(res, ["run"])


def test_zigzag_result() -> None:
    from marine.autopilot import zigzag

    z = zigzag(7.0, 10.0, 10.0, h=0.1, duration=120.0)
    df = z.to_pandas()
    assert list(df.columns) == list(z["channels"])
    np.testing.assert_array_equal(df.to_numpy(), np.asarray(z["data"]))
    _check_result(z, ["t"])


def test_a_result_class_must_define_to_pandas() -> None:
    from marine.results import Result

    class NoFrame(Result):
        pass

    with pytest.raises(TypeError, match="to_pandas"):
        NoFrame()
    assert Result.to_pandas.__isabstractmethod__
