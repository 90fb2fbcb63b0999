"""Agreement table of a reproduction report: every thesis number, marine's value, the difference, a verdict.

One row per published number. The verdict is computed, not written by hand: a row is
*reproduced* when ``|marine - thesis|`` is within its tolerance (absolute, in the row's unit, or
relative to ``|thesis|``); otherwise it *differs*, and the reason the report gives (with its
numbers) is printed after "because". A row that differs without a recorded reason says so,
so an unexplained gap cannot hide in the table.

Percentages (RR, RSR) are compared in percentage points (``unit="%"``, absolute tolerance, the
difference printed as ``pt``); physical quantities relative to the thesis' value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from marine.errors import ConfigError

__all__ = ["Agreement", "AgreementTable", "fmt_number"]


def fmt_number(x: object) -> str:
    """Four significant digits, scientific outside [1e-3, 1e5); other objects via ``str``."""
    if isinstance(x, float):
        if not math.isfinite(x):
            return str(x)
        if x == 0 or (1e-3 <= abs(x) < 1e5):
            return f"{x:.4g}"
        return f"{x:.4e}"
    return str(x)


@dataclass(frozen=True)
class Agreement:
    """One thesis number beside marine's.

    Parameters
    ----------
    quantity : what is compared (names the table/figure and the case)
    marine : marine's value, in ``unit``
    thesis : the thesis' value, in ``unit``
    unit : unit of both values (``"%"`` for percentages: compared in points)
    tol : tolerance of the verdict: absolute in ``unit`` when ``relative`` is False, else a fraction
        of ``|thesis|``
    relative : whether ``tol`` (and the printed difference) is relative
    because : the reason when the row differs (should carry its numbers)
    convention : how marine's value was obtained (seeds, formula, setting)
    claim : ``"equal"`` (the thesis prints the value) or ``"at_most"`` (the thesis states a bound,
        e.g. "the rudder is bounded within 5 deg": reproduced when marine <= thesis + tolerance)
    """

    quantity: str
    marine: float
    thesis: float
    unit: str = ""
    tol: float = 0.01
    relative: bool = True
    because: str = ""
    convention: str = ""
    claim: Literal["equal", "at_most"] = "equal"

    def __post_init__(self) -> None:
        if not math.isfinite(self.thesis):
            raise ConfigError(f"{self.quantity}: thesis value must be finite, got {self.thesis}")
        if not (math.isfinite(self.tol) and self.tol >= 0):
            raise ConfigError(f"{self.quantity}: tol must be a finite number >= 0, got {self.tol}")
        if self.claim not in ("equal", "at_most"):
            raise ConfigError(f"{self.quantity}: claim must be 'equal' or 'at_most', got {self.claim!r}")
        if self.relative and self.thesis == 0:
            raise ConfigError(f"{self.quantity}: a relative tolerance needs a thesis value != 0, got 0")

    @property
    def difference(self) -> float:
        """marine - thesis (in ``unit``), or relative to ``|thesis|`` when ``relative``."""
        d = self.marine - self.thesis
        return d / abs(self.thesis) if self.relative else d

    @property
    def reproduced(self) -> bool:
        """Within tolerance (a non-finite marine value never is)."""
        if not math.isfinite(self.marine):
            return False
        d = self.difference
        return (d if self.claim == "at_most" else abs(d)) <= self.tol * (1 + 1e-12)

    @property
    def explained(self) -> bool:
        """Reproduced, or differs with a reason that carries a number (a digit in ``because``)."""
        return self.reproduced or any(ch.isdigit() for ch in self.because)

    @property
    def verdict(self) -> str:
        """``reproduced`` or ``differs, because ...`` (``differs (not explained)`` without a reason)."""
        if self.reproduced:
            return "reproduced"
        return f"differs, because {self.because}" if self.because else "differs (not explained)"

    def difference_text(self) -> str:
        """The difference as printed: ``+1.23 %`` (relative) or ``+1.2 pt`` / ``+0.01 deg`` (absolute)."""
        if not math.isfinite(self.marine):
            return "-"
        d = self.difference
        if self.relative:
            return f"{100 * d:+.2f} %"
        if self.unit == "%":
            return f"{d:+.2f} pt"
        return f"{d:+.4g} {self.unit}".rstrip()

    def tolerance_text(self) -> str:
        """The tolerance as printed."""
        if self.relative:
            return f"{100 * self.tol:.3g} %"
        return f"{self.tol:.3g} {'pt' if self.unit == '%' else self.unit}".rstrip()


@dataclass
class AgreementTable:
    """Rows of :class:`Agreement`, rendered as one Markdown table with a count of verdicts."""

    rows: list[Agreement] = field(default_factory=list)

    def add(self, row: Agreement) -> Agreement:
        """Append a row and return it."""
        self.rows.append(row)
        return row

    @property
    def n_reproduced(self) -> int:
        """Number of rows within tolerance."""
        return sum(r.reproduced for r in self.rows)

    def markdown(self, heading: str = "Agreement with the thesis") -> str:
        """The table with a heading and a one-line summary; empty string when there are no rows."""
        if not self.rows:
            return ""
        bare = [r.quantity for r in self.rows if not r.explained]
        n_diff = len(self.rows) - self.n_reproduced
        why = (
            f" {n_diff} differ, each with its reason and numbers."
            if not bare
            else f" {len(bare)} differ without a reason with numbers: {'; '.join(bare)}."
        )
        out = [
            f"## {heading}",
            "",
            f"{self.n_reproduced} of {len(self.rows)} thesis numbers reproduced within their tolerance."
            + (why if n_diff else ""),
            "",
            "| quantity | marine | thesis | difference | tolerance | verdict | unit | convention |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in self.rows:
            out.append(
                f"| {r.quantity} | {fmt_number(r.marine)} | {'<= ' if r.claim == 'at_most' else ''}"
                f"{fmt_number(r.thesis)} | {r.difference_text()} | "
                f"{r.tolerance_text()} | {r.verdict} | {r.unit} | {r.convention} |"
            )
        return "\n".join(out) + "\n"
