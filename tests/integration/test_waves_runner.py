"""End-to-end: the ``waves`` scenario kind writes its tables, plots and summary."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import marine
from marine import waves
from marine.runners import bundled_scenarios, run_scenario

SCENARIO = """
kind = "waves"
[run]
duration = 3000.0
dt = 0.2
control_dt = 0.2
seed = 3
[wave]
spectrum = "mpm"
hs = 2.5
t1 = 8.0
n_components = 300
omega_min = 0.2
omega_max = 3.0
"""


def test_runner_end_to_end(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_text(SCENARIO)
    res = run_scenario(str(p), tmp_path / "out")
    names = {f.name for f in res.files}
    assert {
        "waves.parquet",
        "waves.csv",
        "spectrum.png",
        "timeseries.png",
        "autocorrelation.png",
        "summary.md",
    } <= names
    for f in res.files:
        assert f.stat().st_size > 0
    t = pq.read_table(tmp_path / "out" / "waves.parquet")
    assert t.column_names == ["t", "elevation", "slope_x", "slope_y"]
    e = t.column("elevation").to_numpy()
    assert len(e) == 15001
    # the runner reproduces the synthesis of the library (same seed, same field)
    f = waves.wave_field(
        waves.spectrum("mpm", hs=2.5, t1=8.0),
        n_components=300,
        omega_min=0.2,
        omega_max=3.0,
        beta=waves.propagation_direction(0.0),
        seed=3,
    )
    ref = f.time_series(0.2, 15001).elevation
    assert np.array_equal(e, ref)
    # Hs of the record near 2.5 (sampling variability of a 3000 s record: a few %)
    assert res.summary["hs_record"] == pytest.approx(2.5, rel=0.05)
    assert res.summary["hs_spectrum"] == pytest.approx(2.5, rel=1e-12)
    assert res.summary["tz_spectrum"] == pytest.approx(0.92050 * 8.0, rel=1e-5)
    assert res.summary["wmo_code"] == 5
    assert "Hs = 4 sqrt(m0)" in (tmp_path / "out" / "summary.md").read_text()


def test_bundled_rough_sea(tmp_path: Path) -> None:
    assert "sea_state_rough" in bundled_scenarios()
    res = run_scenario("sea_state_rough", tmp_path / "rough", seed=11)
    assert res.summary["hs_spectrum"] == pytest.approx(3.5, rel=0.01)
    assert res.summary["wmo_code"] == 5


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ("[wave]\nspectrum = 'mpm'\nhs = -1.0\nt1 = 8.0\n", "wave.hs"),
        ("[wave]\nspectrum = 'mpm'\nhs = 1.0\nt1 = 8.0\nfoo = 1\n", "wave.foo"),
        ("[wave]\nspectrum = 'pink'\nhs = 1.0\nt1 = 8.0\n", "wave.spectrum"),
        ("[wave]\nspectrum = 'mpm'\nhs = 1.0\nt1 = 0.0\n", "wave.t1"),
        (
            "[wave]\nspectrum = 'mpm'\nhs = 1.0\nt1 = 8.0\ndiscretisation = 'uniform'\nn_components = 20\n",
            "run.duration",
        ),
    ],
)
def test_runner_config_errors(tmp_path: Path, extra: str, field: str) -> None:
    p = tmp_path / "bad.toml"
    p.write_text("kind = 'waves'\n[run]\nduration = 600.0\ndt = 0.5\ncontrol_dt = 0.5\n" + extra)
    with pytest.raises(marine.ConfigError, match=field):
        run_scenario(str(p), tmp_path / "o")


def test_runner_moving_probe_short_crested(tmp_path: Path) -> None:
    p = tmp_path / "m.toml"
    p.write_text(
        "kind = 'waves'\n[run]\nduration = 400.0\ndt = 0.5\ncontrol_dt = 0.5\nseed = 4\n"
        "[wave]\nspectrum = 'torsethaugen'\nhs = 2.0\ntp = 8.0\ndirection_deg = 90.0\nn_components = 50\n"
        "[wave.spreading]\ns = 3.0\nn_directions = 5\n"
        "[probe]\nspeed = 5.0\nheading_deg = 45.0\n"
    )
    res = run_scenario(str(p), tmp_path / "out")
    e = pq.read_table(tmp_path / "out" / "waves.parquet").column("elevation").to_numpy()
    # same field sampled directly on the track x = 5 t cos 45 deg, y = 5 t sin 45 deg
    from marine.config import WaveSection

    sec = WaveSection(
        spectrum="torsethaugen",
        hs=2.0,
        tp=8.0,
        direction_deg=90.0,
        n_components=50,
        spreading={"s": 3.0, "n_directions": 5},  # type: ignore[arg-type]
    )
    f = waves.wave_field_from_config(sec, 4)
    assert f is not None and len(f) == 250
    t = 0.5 * np.arange(801)
    c = 5.0 / np.sqrt(2.0)
    ref = f.sample(c * t, c * t, t, with_slope=False).elevation
    np.testing.assert_allclose(e, ref, atol=1e-9)
    assert res.summary["n_components"] == 250


def test_runner_head_seas_encounter_plot(tmp_path: Path) -> None:
    p = tmp_path / "h.toml"
    p.write_text(
        "kind = 'waves'\n[run]\nduration = 300.0\ndt = 0.25\ncontrol_dt = 0.25\n"
        "[wave]\nspectrum = 'mpm'\nhs = 1.0\nt1 = 7.5\ndirection_deg = 0.0\nn_components = 80\n"
        "[probe]\nspeed = 7.0\nheading_deg = 0.0\n"
    )
    res = run_scenario(str(p), tmp_path / "out")
    assert (tmp_path / "out" / "spectrum.png").stat().st_size > 1000
    assert res.summary["hs_spectrum"] == pytest.approx(1.0, rel=1e-12)


def test_record_autocorrelation_by_fft_is_the_direct_time_average() -> None:
    from marine.waves_runner import _sample_autocorrelation

    e = np.random.default_rng(5).normal(size=1001)
    r = _sample_autocorrelation(e, 40)
    direct = [np.mean(e[: len(e) - k] * e[k:]) for k in range(40)]
    np.testing.assert_allclose(r, direct, rtol=1e-10, atol=1e-13)


def test_summary_states_the_record_autocorrelation_against_the_components(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_text(SCENARIO)
    run_scenario(str(p), tmp_path / "out")
    text = (tmp_path / "out" / "summary.md").read_text()
    assert "Autocorrelation (eq 2.6" in text and "lags up to 120 s" in text
