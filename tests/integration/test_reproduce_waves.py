"""``marine.reproduce.run_sections(["waves"], out)`` writes report.md and its figures (the other
sections' tests go through the ``marine reproduce`` command)."""

from __future__ import annotations

import re
from pathlib import Path

from marine.reproduce import run_sections


def test_reproduce_waves(tmp_path: Path) -> None:
    # a str path, as a user types it, is as good as a Path
    assert run_sections(["waves"], str(tmp_path)) == [tmp_path / "waves" / "report.md"]
    report = (tmp_path / "waves" / "report.md").read_text()
    for png in ("fig2_5_mpm_spectra", "fig2_6_synthesis", "fig2_9_encounter"):
        assert (tmp_path / "waves" / f"{png}.png").stat().st_size > 1000
        assert f"{png}.png" in report
    assert "Table 2.2" in report
    # every comparison row: relative differences of the recomputed spec values below 0.05 %
    rows = re.findall(r"^\| (.+?) \| .+? \| .+? \| ([+-]\d+\.\d+) % \|", report, flags=re.M)
    assert len(rows) > 40
    bad = [
        (q, d)
        for q, d in rows
        if abs(float(d)) > 0.05 and "WMO code of frd_sea_state_3" not in q and "Fig 3.11" not in q
    ]
    assert not bad, bad
    # §8 #9: the 0.3 m "sea state 3" is code 2
    assert any("frd_sea_state_3" in q and float(d) < -30 for q, d in rows)
