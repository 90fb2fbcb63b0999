"""Lines of code of the library at two commits, per top-level module (issue 15, "the code is smaller").

Counts, for ``crates/marine-core/src``, ``crates/marine-py/src`` and ``python/marine`` (``.rs``,
``.py``, ``.pyi``; read with ``git show``, so the working tree does not matter), the lines that hold
code: not blank, not a comment (Rust ``//``, ``///``, ``//!``, ``/* */``; Python ``#``) and not a
Python docstring; Rust items under ``#[cfg(test)]`` (the unit-test modules) and test files
(``tests.rs``, ``test_*.py``, anything under a ``tests/`` folder) are left out.

The "after" commit is split into (a) the scope that existed at the base commit and (b) the
capabilities added since by other issues (:data:`ADDED`: path prefixes with the issue that added
them). Code those issues added inside files of scope (a) (e.g. new types in an existing module)
stays in (a), so (a) is an upper bound of the like-for-like size.

Usage (stdlib only)::

    python benches/python/loc_report.py [--base 7d8edce] [--after HEAD] [--markdown]
"""

from __future__ import annotations

import argparse
import ast
import io
import re
import subprocess
import sys
import tokenize
from collections import defaultdict
from pathlib import PurePosixPath

ROOTS = ("crates/marine-core/src", "crates/marine-py/src", "python/marine")

#: Capabilities added after the base commit by other issues: path prefix (under the root) -> issue.
ADDED: dict[str, tuple[tuple[str, str], ...]] = {
    "crates/marine-core/src": (
        ("hydro/", "18 hydrodynamic data, 6-DOF Cummins vessel"),
        ("course/", "20 course keeping"),
        ("quaternion.rs", "20 quaternions"),
        ("control/autopilot.rs", "20 heading autopilots"),
        ("control/heading_smc.rs", "20 heading autopilots"),
        ("estimate/heading_ekf.rs", "20 heading EKF"),
        ("estimate/wave_filter.rs", "20 wave filters"),
        ("estimate/wave_freq_observer.rs", "20 wave-frequency observer"),
        ("alloc/active_set.rs", "21 active-set QP"),
        ("sim/external.rs", "21 external-controller stepping"),
        ("waves/seastate.rs", "20 sea-state relations"),
        ("caps.rs", "16 size and step caps"),
    ),
    "crates/marine-py/src": (
        ("hydro.rs", "18 hydrodynamic data"),
        ("course.rs", "20 course keeping"),
        ("quaternion.rs", "20 quaternions"),
        ("wave_filter.rs", "20 wave filters"),
        ("seastate.rs", "20 sea-state relations"),
        ("arg_names.rs", "16 named argument extractors"),
        ("dpsystem.rs", "21 DpLoop / DpLoopBatch stepping API"),
    ),
    "python/marine": (
        ("hydro/", "18 hydrodynamic data"),
        ("kinds/hydro.py", "18 hydrodynamic data"),
        ("autopilot.py", "20 course keeping"),
        ("kinds/autopilot.py", "20 course keeping"),
        ("filters.py", "20 wave filters"),
        ("quaternion.py", "20 quaternions"),
        ("seastate.py", "20 sea-state relations"),
    ),
}


def git(*args: str) -> str:
    return subprocess.run(["git", *args], check=True, capture_output=True, text=True).stdout


def files_at(rev: str, root: str) -> list[str]:
    names = git("ls-tree", "-r", "--name-only", rev, "--", root).splitlines()
    return [n for n in names if n.endswith((".rs", ".py", ".pyi")) and not is_test(n)]


def is_test(path: str) -> bool:
    p = PurePosixPath(path)
    return "tests" in p.parts[:-1] or p.name == "tests.rs" or p.name.startswith("test_")


def rust_code(src: str) -> list[str]:
    """Each line with comments removed and string/char contents blanked (braces inside them gone)."""
    out: list[str] = []
    cur: list[str] = []
    i, n, depth = 0, len(src), 0  # depth: nested block comments
    while i < n:
        c = src[i]
        if c == "\n":
            out.append("".join(cur))
            cur = []
            i += 1
        elif depth:
            if src.startswith("*/", i):
                depth -= 1
                i += 2
            elif src.startswith("/*", i):
                depth += 1
                i += 2
            else:
                i += 1
        elif src.startswith("//", i):
            while i < n and src[i] != "\n":
                i += 1
        elif src.startswith("/*", i):
            depth, i = 1, i + 2
        elif c == '"' or (c in "rb" and re.match(r'(b?r#*"|b")', src[i:])):
            m = re.match(r'b?r(#*)"', src[i:])
            if m:  # raw string: ends at "###
                end = src.find('"' + m.group(1), i + len(m.group(0)))
                end = n if end < 0 else end + 1 + len(m.group(1))
            else:
                j = i + (2 if c == "b" else 1)
                while j < n and src[j] != '"':
                    j += 2 if src[j] == "\\" else 1
                end = min(j + 1, n)
            text = src[i:end]
            cur.append('""')
            for _ in range(text.count("\n")):  # a multi-line string: its lines hold code
                out.append("".join(cur))
                cur = ['""']
            i = end
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", src[i:])
            if m:
                cur.append("' '")
                i += len(m.group(0))
            else:  # a lifetime
                cur.append(c)
                i += 1
        else:
            cur.append(c)
            i += 1
    out.append("".join(cur))
    return out


CFG_TEST = re.compile(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]")


def rust_lines(src: str) -> int:
    """Code lines of a Rust file without the items under ``#[cfg(test)]``."""
    lines = rust_code(src)
    count, k = 0, 0
    while k < len(lines):
        line = lines[k]
        m = CFG_TEST.search(line)
        if not m:
            count += bool(line.strip())
            k += 1
            continue
        # skip the attributed item: up to a ';' before any '{', or the '}' closing its first '{'
        count += bool(line[: m.start()].strip())
        depth, opened, j, col = 0, False, k, m.end()
        while j < len(lines):
            seg = lines[j][col:]
            done = False
            for p, ch in enumerate(seg):
                if ch == "{":
                    depth, opened = depth + 1, True
                elif ch == "}":
                    depth -= 1
                    if opened and depth == 0:
                        done = True
                elif ch == ";" and not opened:
                    done = True
                if done:
                    rest = seg[p + 1 :]
                    break
            if done:
                break
            j, col = j + 1, 0
        count += bool(done and rest.strip())
        k = j + 1
    return count


def python_lines(src: str) -> int:
    """Lines of a Python file holding code: not blank, not only a comment, not a docstring."""
    doc: set[int] = set()
    try:
        tree = ast.parse(src)
    except SyntaxError:
        tree = None
    if tree is not None:
        for node in ast.walk(tree):
            body = getattr(node, "body", None)
            if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body:
                first = body[0]
                if (
                    isinstance(first, ast.Expr)
                    and isinstance(first.value, ast.Constant)
                    and isinstance(first.value.value, str)
                ):
                    doc.update(range(first.lineno, (first.end_lineno or first.lineno) + 1))
            # attribute docstrings (a string statement after an assignment) are documentation too
            if isinstance(body, list):
                for prev, stmt in zip(body, body[1:], strict=False):
                    if (
                        isinstance(prev, (ast.Assign, ast.AnnAssign))
                        and isinstance(stmt, ast.Expr)
                        and isinstance(stmt.value, ast.Constant)
                        and isinstance(stmt.value.value, str)
                    ):
                        doc.update(range(stmt.lineno, (stmt.end_lineno or stmt.lineno) + 1))
    code: set[int] = set()
    try:
        for tok in tokenize.generate_tokens(io.StringIO(src).readline):
            if tok.type in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT):
                continue
            if tok.type == tokenize.ENDMARKER:
                continue
            code.update(range(tok.start[0], tok.end[0] + 1))
    except (tokenize.TokenError, SyntaxError):
        code = {i + 1 for i, line in enumerate(src.splitlines()) if line.strip() and not line.strip().startswith("#")}
    return len(code - doc)


def count_file(rev: str, path: str) -> int:
    src = git("show", f"{rev}:{path}")
    return rust_lines(src) if path.endswith(".rs") else python_lines(src)


def module_of(root: str, path: str) -> str:
    rel = PurePosixPath(path).relative_to(root)
    top = rel.parts[0]
    return top if len(rel.parts) > 1 else PurePosixPath(top).stem


def added_issue(root: str, path: str) -> str | None:
    rel = str(PurePosixPath(path).relative_to(root))
    for prefix, issue in ADDED.get(root, ()):
        if rel == prefix or (prefix.endswith("/") and rel.startswith(prefix)):
            return issue
    return None


def report(base: str, after: str) -> dict[str, dict[str, dict[str, int]]]:
    """root -> module -> {"before", "after_a", "after_b"}."""
    out: dict[str, dict[str, dict[str, int]]] = {}
    for root in ROOTS:
        mods: dict[str, dict[str, int]] = defaultdict(lambda: {"before": 0, "after_a": 0, "after_b": 0})
        for p in files_at(base, root):
            mods[module_of(root, p)]["before"] += count_file(base, p)
        for p in files_at(after, root):
            key = "after_b" if added_issue(root, p) else "after_a"
            mods[module_of(root, p)][key] += count_file(after, p)
        out[root] = dict(sorted(mods.items()))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="7d8edce", help="the tree before the consolidation")
    ap.add_argument("--after", default="HEAD")
    ap.add_argument("--modules", action="store_true", help="a row per top-level module")
    args = ap.parse_args(argv)
    rep = report(args.base, args.after)
    w = sys.stdout.write
    w("code lines (not blank, not comment or docstring, no #[cfg(test)] items or test files), ")
    w(f"{args.base} -> {args.after}\n\n")
    w("| tree | before | after, all | after, scope (a) | after, added (b) | (a) - before |\n")
    w("|---|---|---|---|---|---|\n")
    tot = [0, 0, 0]
    for root, mods in rep.items():
        b = sum(m["before"] for m in mods.values())
        a = sum(m["after_a"] for m in mods.values())
        x = sum(m["after_b"] for m in mods.values())
        tot = [tot[0] + b, tot[1] + a, tot[2] + x]
        w(f"| `{root}` | {b} | {a + x} | {a} | {x} | {a - b:+d} |\n")
    w(f"| total | {tot[0]} | {tot[1] + tot[2]} | {tot[1]} | {tot[2]} | {tot[1] - tot[0]:+d} |\n")
    if args.modules:
        for root, mods in rep.items():
            w(f"\n`{root}`\n\n| module | before | after (a) | after (b) | (a) - before |\n|---|---|---|---|---|\n")
            for name, m in mods.items():
                w(f"| {name} | {m['before']} | {m['after_a']} | {m['after_b']} | {m['after_a'] - m['before']:+d} |\n")
    w("\n(b), added since the base by other issues:\n")
    for root, items in ADDED.items():
        for prefix, issue in items:
            w(f"- `{root}/{prefix}`: issue {issue}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
