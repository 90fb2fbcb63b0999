"""Regenerate the thesis' figures and tables from code (``marine reproduce``).

Each section is a module of this package that defines ``SECTION`` (its name on the command
line), ``TITLE`` and ``run(report: Report) -> None``. Sections are discovered, not listed, so
adding one is adding a file. Every number is written beside the thesis' value (from
``marine.data.published()``) with the convention used.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Protocol, cast

from marine.errors import ConfigError
from marine.reproduce.report import Report

__all__ = ["Report", "Section", "available_sections", "run_sections"]


class _SectionModule(Protocol):
    SECTION: str
    TITLE: str

    def run(self, report: Report) -> None: ...


@dataclass(frozen=True)
class Section:
    """A discovered reproduction section."""

    name: str
    title: str
    module: str


def _modules() -> list[ModuleType]:
    mods = []
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_") or info.name == "report":
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(mod, "SECTION") and hasattr(mod, "run"):
            mods.append(mod)
    return mods


def available_sections() -> list[Section]:
    """Every section found in this package, sorted by name."""
    secs = [Section(m.SECTION, getattr(m, "TITLE", m.SECTION), m.__name__) for m in _modules()]
    return sorted(secs, key=lambda s: s.name)


def run_sections(names: list[str] | None, out: str | os.PathLike[str]) -> list[Path]:
    """Run the named sections (all if ``names`` is empty) into ``out``; returns report paths."""
    out = Path(out)
    secs = {s.name: s for s in available_sections()}
    chosen = names or sorted(secs)
    unknown = [n for n in chosen if n not in secs]
    if unknown:
        raise ConfigError(f"section: expected one of {sorted(secs)}, got {unknown}")
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in chosen:
        mod = cast(_SectionModule, importlib.import_module(secs[name].module))
        report = Report(out / name, title=mod.TITLE)
        mod.run(report)
        paths.append(report.write())
    index = out / "README.md"
    lines = ["# marine: reproduction of Raspa (2013)", ""]
    lines += [f"* [{secs[n].title}]({n}/report.md)" for n in chosen]
    index.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return paths
