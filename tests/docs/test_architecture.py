"""docs/ARCHITECTURE.md and docs/ambiguities.md stay true to the code.

* the layer table of ARCHITECTURE.md is the ``LAYERS`` table of ``crates/marine-core/tests/layering.rs``;
* every row of the equation index names an existing file that defines the named item
  (``name`` or ``Type::method``);
* every ``§8 #N`` cited in the code, tests or docs has an entry ``#N`` in docs/ambiguities.md.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ARCH = ROOT / "docs" / "ARCHITECTURE.md"
AMBIG = ROOT / "docs" / "ambiguities.md"
LAYERING = ROOT / "crates" / "marine-core" / "tests" / "layering.rs"


def _section(text: str, heading: str) -> str:
    start = text.index(f"## {heading}")
    nxt = text.find("\n## ", start + 1)
    return text[start : nxt if nxt >= 0 else len(text)]


def _rows(section: str) -> list[list[str]]:
    rows = []
    for line in section.splitlines():
        if line.startswith("|") and not re.match(r"^\|[-| ]+\|$", line):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    return rows[1:]  # without the header


def _code(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def test_layer_table_matches_layering_test() -> None:
    src = LAYERING.read_text(encoding="utf-8")
    table = src[src.index("const LAYERS") : src.index("];", src.index("const LAYERS"))]
    expected = {m: int(layer) for m, layer in re.findall(r'\("([a-z_0-9]+)",\s*(\d)\)', table)}
    assert expected, "no LAYERS table found in layering.rs"
    documented: dict[str, int] = {}
    for row in _rows(_section(ARCH.read_text(encoding="utf-8"), "Layers of the core")):
        for module in _code(row[2]):
            documented[module] = int(row[0])
    assert documented == expected


def _index() -> list[tuple[str, str, str]]:
    rows = _rows(_section(ARCH.read_text(encoding="utf-8"), "Equation index"))
    out = []
    for row in rows:
        (path,), (item,) = _code(row[2]), _code(row[3])
        out.append((row[0], path, item))
    return out


INDEX = _index()


def _defines(text: str, name: str) -> bool:
    kw = r"(?:pub(?:\([a-z]+\))?\s+)?(?:const\s+)?(?:fn|struct|enum|trait|const|static|type|def|class)"
    return re.search(rf"^\s*{kw}\s+{re.escape(name)}\b", text, flags=re.M) is not None


def test_equation_index_is_not_empty() -> None:
    assert len(INDEX) >= 50
    assert all(re.match(r"^(eqs? |Table |Theorem )", ref) for ref, _, _ in INDEX)


#: The last equation of each chapter and its tables, in the thesis' own numbering ((2.29) closes
#: Ch. 2, ..., Ch. 5 has (5.1)-(5.3); Tables 2.1-2.2, 3.1-3.4, 4.1-4.4, 5.1-5.3).
LAST_EQUATION = {2: 29, 3: 86, 4: 76, 5: 3}
LAST_TABLE = {2: 2, 3: 4, 4: 4, 5: 3}
#: Table 2.1 is the SNAME nomenclature, a naming rule (docs/conventions.md), not code.
NOT_CODE = {("Table", 2, 1)}


def _numbers(ref: str) -> set[tuple[int, int]]:
    """The (chapter, number) pairs a reference cell names: ``eq 2.1``, ``eqs 2.20, 2.22``, ``eqs 3.12-3.16``."""
    out: set[tuple[int, int]] = set()
    for m in re.finditer(r"(\d)\.(\d+)(?:\s*-\s*(?:(\d)\.)?(\d+))?", ref):
        c, a = int(m.group(1)), int(m.group(2))
        b = int(m.group(4)) if m.group(4) else a
        assert m.group(3) is None or int(m.group(3)) == c, f"{ref}: a range across chapters"
        out |= {(c, i) for i in range(a, b + 1)}
    return out


def test_equation_index_covers_every_equation_and_table() -> None:
    named: dict[str, set[tuple[int, int]]] = {"eq": set(), "Table": set()}
    for ref, _, _ in INDEX:
        named["Table" if ref.startswith("Table") else "eq"] |= _numbers(ref)
    for kind, last in (("eq", LAST_EQUATION), ("Table", LAST_TABLE)):
        missing = [
            f"{kind} {c}.{i}"
            for c, n in last.items()
            for i in range(1, n + 1)
            if (c, i) not in named[kind] and (kind, c, i) not in NOT_CODE
        ]
        assert not missing, f"not in the equation index of docs/ARCHITECTURE.md: {missing}"
        beyond = sorted(f"{kind} {c}.{i}" for c, i in named[kind] if i > last.get(c, 0))
        assert not beyond, f"the index names numbers the thesis does not have: {beyond}"


@pytest.mark.parametrize(("ref", "path", "item"), INDEX, ids=[f"{r}:{i}" for r, _, i in INDEX])
def test_equation_index_entry_resolves(ref: str, path: str, item: str) -> None:
    f = ROOT / path
    assert f.is_file(), f"{ref}: {path} does not exist"
    text = f.read_text(encoding="utf-8")
    owner, _, member = item.rpartition("::")
    if owner:
        assert re.search(rf"\b(?:struct|enum|trait|class)\s+{owner}\b|\bimpl(?:<[^>]*>)?\s+{owner}\b", text), (
            f"{ref}: {path} has no type {owner}"
        )
    assert _defines(text, member), f"{ref}: {path} does not define {member}"


CITE = re.compile(r"§8 #(\d+)((?:\s*(?:,|and|/|&)\s*#\d+)*)")


def _citations() -> dict[int, list[str]]:
    out: dict[int, list[str]] = {}
    roots = [ROOT / "crates", ROOT / "python", ROOT / "tests", ROOT / "docs", ROOT / "benches", ROOT / "examples"]
    files = [p for r in roots if r.exists() for p in r.rglob("*") if p.suffix in {".rs", ".py", ".md", ".toml"}]
    files += [ROOT / "README.md"] + ([ROOT / "DESIGN.md"] if (ROOT / "DESIGN.md").exists() else [])
    for p in files:
        if "target" in p.parts or p == AMBIG:
            continue
        text = p.read_text(encoding="utf-8", errors="replace")
        for m in CITE.finditer(text):
            nums = [int(m.group(1)), *(int(n) for n in re.findall(r"#(\d+)", m.group(2)))]
            for n in nums:
                out.setdefault(n, []).append(str(p.relative_to(ROOT)))
    return out


def test_every_cited_ambiguity_has_an_entry() -> None:
    entries = {int(n) for n in re.findall(r"^## #(\d+) \{#entry-\1\}$", AMBIG.read_text(encoding="utf-8"), re.M)}
    cited = _citations()
    assert len(cited) >= 20, "expected the code to cite the register"
    missing = {n: files[:3] for n, files in cited.items() if n not in entries}
    assert not missing, f"cited but not in docs/ambiguities.md: {missing}"
    # the register is numbered 1..N without gaps
    assert entries == set(range(1, max(entries) + 1))
