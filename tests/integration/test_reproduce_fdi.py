"""`marine reproduce fdi` writes the campaign report and its figures (quick mode: one seed)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


def test_reproduce_fdi_writes_report_and_pngs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MARINE_FDI_SEEDS", "1")
    monkeypatch.setenv("MARINE_THREADS", "2")
    out = tmp_path / "rep"
    res = subprocess.run(
        [sys.executable, "-m", "marine.cli", "reproduce", "fdi", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert res.returncode == 0, res.stderr
    report = (out / "fdi" / "report.md").read_text(encoding="utf-8")
    for name in ("fdi_time_history", "fdi_excursion_boxplot"):
        png = out / "fdi" / f"{name}.png"
        assert png.stat().st_size > 10_000
        assert f"({name}.png)" in report
    # one row per thruster x fault (4 kinds x 6 thrusters) + the fault-free row, with 1 run each
    assert report.count("| 1 | ") + report.count("| 2 | ") >= 8
    assert "| none | none | 2 |" in report
    assert "every single thruster failure detected" in report and "no (identical columns)" in report
    # issue 17 §4: Table 4.4 per fault class in both Leu readings, false alarms beside the design
    # with their measured cause, and the report ends with the agreement table
    assert "## Table 4.4 in the closed loop" in report and "Table 4.4 (sign)" in report
    assert "## False alarms: design vs measured, and why" in report and "Bartlett lags" in report
    tail = report.rstrip().split("\n## ")[-1]
    assert tail.startswith("Numbers beside the thesis: agreement table")
    assert "Table 4.4: thrusters 1-4 isolated (normalised Leu reading)" in tail
    assert "without a reason with numbers" not in tail and "differs (not explained)" not in tail
