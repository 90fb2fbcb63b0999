"""A small Markdown report builder used by the reproduction sections."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from marine.reproduce.agreement import Agreement, AgreementTable, fmt_number
from marine.results import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["Comparison", "Report"]


def _fmt(x: Any) -> str:
    return fmt_number(x)


@dataclass
class Comparison:
    """A number computed here that the thesis does not print (listed, no verdict)."""

    quantity: str
    ours: float
    convention: str = ""
    unit: str = ""


@dataclass
class Report:
    """Markdown report with figures (PNG) and tables, written into its own folder."""

    folder: Path
    title: str
    _blocks: list[str] = field(default_factory=list)
    comparisons: list[Comparison] = field(default_factory=list)
    agreement: AgreementTable = field(default_factory=AgreementTable)

    def __post_init__(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)

    def text(self, markdown: str) -> None:
        """Append a paragraph of Markdown."""
        self._blocks.append(markdown.strip() + "\n")

    def heading(self, text: str, level: int = 2) -> None:
        """Append a heading."""
        self._blocks.append("#" * level + " " + text + "\n")

    def figure(self, fig: Figure, name: str, caption: str) -> Path:
        """Save ``fig`` as ``name``.png and reference it."""
        path = save_figure(fig, self.folder / f"{name}.png")
        self._blocks.append(f"![{caption}]({path.name})\n\n*{caption}*\n")
        return path

    def table(self, header: list[str], rows: list[list[Any]], caption: str = "") -> None:
        """Append a Markdown table."""
        lines = []
        if caption:
            lines.append(f"*{caption}*\n")
        lines.append("| " + " | ".join(header) + " |")
        lines.append("|" + "---|" * len(header))
        lines += ["| " + " | ".join(_fmt(c) for c in r) + " |" for r in rows]
        self._blocks.append("\n".join(lines) + "\n")

    def compare(
        self,
        quantity: str,
        ours: float,
        thesis: float | None,
        convention: str = "",
        unit: str = "",
        *,
        tol: float | None = None,
        relative: bool | None = None,
        because: str = "",
        claim: Literal["equal", "at_most"] = "equal",
    ) -> Agreement | None:
        """Record a number beside the thesis' value (one agreement table at the end of the report).

        ``thesis = None``: a number without a published counterpart (listed separately, no verdict).
        Default tolerance: 1 point for percentages (``unit="%"``), else 1 % of the thesis' value;
        ``because`` is printed when the row differs (give the reason with its numbers).
        """
        if thesis is None:
            self.comparisons.append(Comparison(quantity, float(ours), convention, unit))
            return None
        rel = (unit != "%" and float(thesis) != 0) if relative is None else relative
        t = (0.01 if rel else 1.0) if tol is None else tol
        return self.agreement.add(
            Agreement(quantity, float(ours), float(thesis), unit, t, rel, because, convention, claim)
        )

    def write(self) -> Path:
        """Write ``report.md``; returns its path."""
        out = [f"# {self.title}", ""]
        out += self._blocks
        if self.comparisons:
            out.append("## Numbers without a thesis value\n")
            out.append("| quantity | marine | unit | convention |")
            out.append("|---|---|---|---|")
            out += [f"| {c.quantity} | {_fmt(c.ours)} | {c.unit} | {c.convention} |" for c in self.comparisons]
            out.append("")
        table = self.agreement.markdown("Numbers beside the thesis: agreement table")
        if table:
            out.append(table)
        path = self.folder / "report.md"
        path.write_text("\n".join(out) + "\n", encoding="utf-8")
        return path
