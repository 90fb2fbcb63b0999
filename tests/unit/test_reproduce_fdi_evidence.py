"""Failure categories of the Table 4.4 section of `marine reproduce fdi` (alarm vectors as bits)."""

from __future__ import annotations

import pandas as pd
import pytest

from marine.reproduce.fdi import alarm_text, failure_category, table_4_4_failures

PSA1, PSA2, PSA3, LEU1, LEU2 = 1, 2, 4, 8, 16


@pytest.mark.parametrize(
    ("bits", "want"),
    [
        (0, "no PSA group"),  # no alarm at all
        (LEU1, "no PSA group"),
        (PSA1 | PSA2 | LEU1, "no PSA group"),  # two parity alarms: not a Table 4.3 pattern
        (PSA1 | LEU1 | LEU2, "both Leu"),
        (PSA2, "no Leu"),
        (PSA3 | LEU1, "partner"),
        (PSA1 | LEU2, "partner"),
    ],
)
def test_failure_category_of_decided_alarm_vectors(bits: int, want: str) -> None:
    assert failure_category(bits) == want


def test_categories_add_up_to_the_failure_counts() -> None:
    # thrusters 0-3 (zero-based); decided vectors of failing and isolated runs
    rows = [
        (0, "loss", 0, -1),
        (0, "loss", PSA1 | LEU1, 0),
        (1, "stall", PSA1 | LEU1 | LEU2, -1),
        (2, "loss", PSA2, -1),
        (3, "loss", PSA2 | LEU1, 2),
        (3, "stall", PSA2 | LEU2, 3),
    ]
    df = pd.DataFrame(rows, columns=["thruster", "kind", "table_alm_normalised", "table_isolated_normalised"])
    f = table_4_4_failures(df)
    bad = df[df["table_isolated_normalised"] != df["thruster"]]
    cats = [failure_category(int(b)) for b in bad["table_alm_normalised"]]
    assert f["failed"] == len(bad) == 4
    assert (f["no_psa_group"], f["both_leu"], f["no_leu"], f["partner"]) == (
        cats.count("no PSA group"),
        cats.count("both Leu"),
        cats.count("no Leu"),
        cats.count("partner"),
    )
    assert f["main_losses"] == 1 and f["tunnels"] == 2
    assert alarm_text(PSA1 | LEU2) == "PSA1+Leu2" and alarm_text(-1) == "no decision"
