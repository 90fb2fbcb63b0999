"""`marine reproduce dp` writes the Table 5.3 report and the Ch. 5 figures (one seed)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


def test_reproduce_dp_writes_report_and_pngs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MARINE_DP_SEEDS", "1")
    out = tmp_path / "rep"
    res = subprocess.run(
        [sys.executable, "-m", "marine.cli", "reproduce", "dp", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert res.returncode == 0, res.stderr
    report = (out / "dp" / "report.md").read_text(encoding="utf-8")
    for name in (
        "fig5_2_case1",
        "fig5_3_case3",
        "fig5_4_thrusters",
        "fig4_3_sliding_surfaces",
        "fullscale_station_keeping",
    ):
        png = out / "dp" / f"{name}.png"
        assert png.stat().st_size > 10_000
        assert f"({name}.png)" in report
    # thesis Table 5.3 numbers printed beside ours
    assert "| 1 | DTVSC |" in report and "| 0.0023 | 7.4700e-06 | 1.5100e-05 |" in report
    assert "mean ± std over 1 seeds" in report
    # headline in the thesis' setting: the 18 Table 5.3 entries in the agreement table, with a
    # factor-2 verdict each, and the EKF configuration as the extension
    assert "Table 5.3, thesis setting (smoothed reference)" in report
    assert "Extension (EKF in the loop), smoothed reference" in report
    rows = [ln for ln in report.splitlines() if ln.startswith("| Table 5.3 case ")]
    assert len(rows) == 18, rows
    assert all("+100 % / -50 %" in r for r in rows)
    assert all(("reproduced" in r) or ("differs, because marine/thesis = " in r) for r in rows)
    assert "DTVSC has the lower smoothed-reference ISE in 9 of 9 entries" in report
    assert "Fig 5.4: case 3 (thesis setting)" in report
    assert "| supply | DTVSC |" in report and "| osv | PID |" in report
    assert "| 1 | qp |" in report and "| 3 | pinv |" in report


def test_cs3_case_reaches_setpoint_and_ise_matches_numpy() -> None:
    import numpy as np

    from marine import _core
    from marine.reproduce.dp import _ise

    names, data = _core.studies.run_cs3_case(3, "pid", 2, duration=600.0)
    col = {n: data[:, j] for j, n in enumerate(names)}
    # case 3 first window (Table 5.1): (5, 3), heading atan2(3, 5)
    assert abs(col["north"][-1] - 5.0) < 0.1 and abs(col["east"][-1] - 3.0) < 0.1
    assert abs(col["psi"][-1] - np.arctan2(3.0, 5.0)) < np.radians(2.0)
    # _ise against numpy's trapezoid on the same samples
    e = col["ctrl_north_d"] - col["north"]
    assert _ise(col["t"], e) == pytest.approx(np.trapezoid(e**2, col["t"]) / (col["t"][-1] - col["t"][0]), rel=1e-12)
    with pytest.raises(Exception, match="case"):
        _core.studies.run_cs3_case(4, "pid", 1)


@pytest.mark.parametrize(
    ("vessel", "law", "max_m", "max_deg"),
    [
        ("supply", "dtvsc", 1.0, 0.55),
        ("supply", "pid", 0.9, 0.4),
        ("osv", "dtvsc", 1.5, 0.4),
        ("osv", "pid", 1.4, 0.15),
    ],
)
def test_fullscale_station_keeping_is_bounded(vessel: str, law: str, max_m: float, max_deg: float) -> None:
    """Full-scale vessel, moderate sea (Hs 2 m, wind 10 m/s, current 0.5 m/s): after the 300 s
    start-up the LF position and heading stay within the bounds of `tests/dp_fullscale.rs` (1.5x the
    maxima over seeds 1-3 of 1200 s runs; a 900 s run is a prefix of the same realisation)."""
    import numpy as np

    from marine import _core

    names, data = _core.studies.run_fullscale_case(vessel, law, 1, duration=900.0)
    col = {n: data[:, j] for j, n in enumerate(names)}
    late = col["t"] >= 300.0
    assert np.hypot(col["north"][late], col["east"][late]).max() < max_m
    assert np.degrees(np.abs(col["psi"][late])).max() < max_deg


def test_fullscale_bad_vessel_is_an_error() -> None:
    from marine import _core

    with pytest.raises(Exception, match="vessel"):
        _core.studies.run_fullscale_case("tanker", "pid", 1)
