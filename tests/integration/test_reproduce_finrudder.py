"""`marine reproduce finrudder` writes a report with the tables and figures (few seeds)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


def test_reproduce_finrudder_writes_report_and_pngs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MARINE_FINRUDDER_SEEDS", "2")
    out = tmp_path / "rep"
    res = subprocess.run(
        [sys.executable, "-m", "marine.cli", "reproduce", "finrudder", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert res.returncode == 0, res.stderr
    report = (out / "finrudder" / "report.md").read_text(encoding="utf-8")
    for name in ("fig3_11_roll_yaw", "fig3_12_effort", "fig3_13_zero_dynamics"):
        png = out / "finrudder" / f"{name}.png"
        assert png.stat().st_size > 10_000
        assert f"({name}.png)" in report
    # thesis numbers of Tables 3.3/3.4 printed beside ours
    assert "| RSR(phi) thesis | 89.05 | 95.23 | 93.91 |" in report
    assert "| RSR(phi) thesis | 86.87 | 90.88 | 93.36 |" in report
    assert "mean ± std over 2 seeds" in report
    # the agreement table ends the report and every row that differs says why, with numbers
    tail = report.rsplit("## ", 1)[-1]
    assert tail.startswith("Numbers beside the thesis: agreement table")
    assert "without a reason with numbers" not in tail and "differs (not explained)" not in tail
    assert "| Fig 3.12 rudder peak |" in tail and "| Fig 3.12 fin force peak |" in tail
