"""The shared agreement table of the reproduction reports (marine.reproduce.agreement)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from marine.errors import ConfigError
from marine.reproduce.agreement import Agreement, AgreementTable
from marine.reproduce.report import Report


def test_points_verdict_and_difference() -> None:
    # Table 3.2 style: percentages compared in points
    ok = Agreement("RR Opt-RRD 90 deg", 51.2, 51.4, "%", tol=5.0, relative=False, because="x")
    assert ok.reproduced
    assert ok.verdict == "reproduced"
    assert ok.difference == pytest.approx(-0.2, abs=1e-12)
    assert ok.difference_text() == "-0.20 pt"
    bad = Agreement("RR Opt-RRD 45 deg", 6.7, 20.4, "%", tol=5.0, relative=False, because="cut-off 2 rad/s")
    assert not bad.reproduced
    assert bad.verdict == "differs, because cut-off 2 rad/s"
    assert Agreement("q", 1.0, 2.0, "", tol=0.1).verdict == "differs (not explained)"


def test_relative_difference_and_nan() -> None:
    a = Agreement("w*", 0.89893 * 1.002, 0.89893, "rad/s", tol=0.001)
    assert a.difference == pytest.approx(0.002, rel=1e-9)
    assert a.difference_text() == "+0.20 %"
    assert not a.reproduced
    assert not Agreement("q", float("nan"), 1.0).reproduced


@given(
    thesis=st.floats(min_value=-1e6, max_value=1e6).filter(lambda v: abs(v) > 1e-6),
    frac=st.floats(min_value=-2.0, max_value=2.0),
)
def test_relative_verdict_is_the_tolerance_test(thesis: float, frac: float) -> None:
    a = Agreement("q", thesis * (1 + frac), thesis, tol=1.0)
    if abs(frac) < 1 - 1e-9:
        assert a.reproduced
    elif abs(frac) > 1 + 1e-9:
        assert not a.reproduced


def test_bound_claims() -> None:
    # "the rudder angle is bounded within 5 deg" (Fig 3.12): a bound, not a value
    below = Agreement("rudder peak", 3.2, 5.0, "deg", tol=0.0, relative=False, claim="at_most")
    above = Agreement("rudder peak", 5.3, 5.0, "deg", tol=0.0, relative=False, claim="at_most", because="step")
    assert below.reproduced
    assert not above.reproduced
    assert "| rudder peak | 3.2 | <= 5 |" in AgreementTable([below]).markdown()


def test_bad_rows_are_config_errors() -> None:
    with pytest.raises(ConfigError, match="relative tolerance"):
        Agreement("q", 1.0, 0.0, relative=True)
    with pytest.raises(ConfigError, match="tol"):
        Agreement("q", 1.0, 1.0, tol=-1.0)
    with pytest.raises(ConfigError, match="finite"):
        Agreement("q", 1.0, float("inf"))


def test_markdown_counts_and_report_ends_with_the_table(tmp_path: Path) -> None:
    t = AgreementTable()
    assert t.markdown() == ""
    t.add(Agreement("a", 1.0, 1.0))
    t.add(Agreement("b", 3.0, 1.0, because="reason 3 vs 1"))
    md = t.markdown()
    assert "1 of 2 thesis numbers reproduced" in md
    assert "| b | 3 | 1 | +200.00 % | 1 % | differs, because reason 3 vs 1 |" in md

    rep = Report(tmp_path / "r", "title")
    rep.text("body")
    rep.compare("RSR 45", 86.0, 86.87, "MIMO", "%", tol=3.0)
    rep.compare("own number", 2.0, None, "no thesis value", "m")
    text = rep.write().read_text(encoding="utf-8")
    assert text.rstrip().splitlines()[-1].startswith("| RSR 45 | 86 | 86.87 | -0.87 pt | 3 pt | reproduced |")
    assert "Numbers without a thesis value" in text


def test_summary_names_the_rows_that_differ_without_numbers() -> None:
    t = AgreementTable()
    t.add(Agreement("a", 1.0, 1.0))
    t.add(Agreement("b", 3.0, 1.0, because="reason 3 vs 1"))
    assert t.rows[1].explained and t.rows[0].explained
    assert "1 differ, each with its reason and numbers." in t.markdown()
    t.add(Agreement("c", 3.0, 1.0, because="not given in the thesis"))
    t.add(Agreement("d", 3.0, 1.0))
    assert not t.rows[2].explained and not t.rows[3].explained
    assert "2 differ without a reason with numbers: c; d." in t.markdown()
