"""Fuzz of scenario files: generated from the pydantic models and the bundled files, then mutated.

Property (issue 14): ``marine validate FILE`` / ``marine run FILE`` ends either with exit code 0
(and, for ``run``, a ``summary.md`` and finite printed numbers) or with exit code 2 and exactly one
line ``error: ...`` that names the mutated field (or the file, for byte-level damage). A traceback,
a panic, an abort (signal), a hang (time limit), an allocation above the memory limit, another
exit code or a non-finite number printed is a failure.

Cases:

* bases: every bundled scenario (``python/marine/scenarios``), the thesis data files
  (``python/marine/data/thesis``, given a ``kind``: not scenario files, so they must be refused
  cleanly), and a minimal file per kind;
* structural mutations, at a random path of the file or of the kind's ``model_json_schema`` (so
  optional keys absent from the bases are reached): wrong types, non-finite numbers, out-of-range
  and huge integers and numbers, two numbers of one table at opposite extremes, huge sizes,
  deleted keys, unknown keys, deep nesting;
* byte-level mutations: truncation, UTF-16 / Latin-1 re-encoding, random bytes, NUL.

Cost (the file runs in < 4 minutes on a loaded 2-core machine): every case runs
``marine validate`` (validation + construction of the Rust model objects, no simulation); a smaller
set runs ``marine run`` on cheap bases (dp with 20 s simulated and no plots, waves with 30 s and 16
components, fin_rudder with 40 s) with mutations outside ``[run]`` (the grid's caps are exercised by
the validate cases; a mutated grid could legally ask for minutes of simulation). Capability runs
(polar solves) and fault campaigns (hundreds of runs) are validated only.

Each case calls ``marine.cli.main(argv)`` in the isolated worker of :mod:`isolate` (3 GiB
address-space limit, a time limit per case): an abort or a segfault is a ``crash``, a time-out a
``hang``, both failures naming the case. Seeded: ``MARINE_FUZZ_SEED`` (default below) is printed;
hypothesis prints the failing file (``note``) and the shrunk example.
"""

from __future__ import annotations

import copy
import math
import os
import re
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, note, seed, settings
from hypothesis import strategies as st

from .isolate import Isolated, Outcome, describe

pytestmark = pytest.mark.slow

FUZZ_SEED = int(os.environ.get("MARINE_FUZZ_SEED", "20261216"))
N_VALIDATE = int(os.environ.get("MARINE_FUZZ_VALIDATE", "1000"))
N_RUN = int(os.environ.get("MARINE_FUZZ_RUN", "40"))

ROOT = Path(__file__).resolve().parents[2] / "python" / "marine"


# --------------------------------------------------------------------------- bases


def _bundled() -> dict[str, dict[str, Any]]:
    out = {}
    for p in sorted((ROOT / "scenarios").glob("*.toml")):
        with p.open("rb") as f:
            out[p.stem] = tomllib.load(f)
        hydro = out[p.stem].get("vessel", {}).get("hydro")
        if isinstance(hydro, str):  # relative to the bundled file; the cases are written elsewhere
            out[p.stem]["vessel"]["hydro"] = str((p.parent / hydro).resolve())
    thesis_kind = {"dp_cybership3": "dp", "fin_rudder_roll_damping": "fin_rudder", "sea_states": "waves"}
    for p in sorted((ROOT / "data" / "thesis").glob("*.toml")):
        with p.open("rb") as f:
            data = tomllib.load(f)
        data["kind"] = thesis_kind.get(p.stem, "capability")
        out["thesis_" + p.stem] = data
    out["min_dp"] = {"kind": "dp", "run": {"duration": 10.0, "dt": 0.1, "control_dt": 0.5}}
    out["min_waves"] = {
        "kind": "waves",
        "run": {"duration": 60.0, "dt": 0.5, "control_dt": 0.5},
        "wave": {"spectrum": "jonswap", "hs": 2.0, "tp": 8.0, "n_components": 32, "repetition": "ignore"},
    }
    out["min_waves_torsethaugen_1996"] = {
        "kind": "waves",
        "run": {"duration": 60.0, "dt": 0.5, "control_dt": 0.5},
        "wave": {"spectrum": "torsethaugen", "hs": 3.0, "tp": 12.0, "torsethaugen_model": "1996", "n_components": 32},
    }
    out["min_fin_rudder"] = {"kind": "fin_rudder", "run": {"duration": 40.0, "t_on": 10.0}}
    return out


BASES = _bundled()


def _cheap(name: str, data: dict[str, Any]) -> dict[str, Any] | None:
    """A cheap-to-run copy of a base (None: validate only)."""
    d = copy.deepcopy(data)
    d.pop("sweep", None)
    kind = d.get("kind")
    if name.startswith("thesis_") or kind in ("capability", "fdi_campaign"):  # polar solves, 500+ runs
        return None
    run = d.setdefault("run", {})
    if kind == "dp":
        run.update(duration=20.0, dt=0.1, control_dt=0.5, decimate=1)
        d["output"] = {"parquet": True, "csv": True, "plots": False, "csv_decimate": 10}
    elif kind == "waves":
        run.update(duration=30.0, dt=0.5, control_dt=0.5, decimate=1)
        d["wave"] = {**d.get("wave", {}), "n_components": 16, "repetition": "ignore"}
        d["wave"].pop("spreading", None)
    elif kind == "dp_study":
        d.pop("run")
        d.setdefault("study", {}).update(duration=20.0, t_metrics=0.0)
    elif kind == "fin_rudder":
        run.update(duration=40.0, dt=0.01, t_on=10.0, decimate=10)
        d.setdefault("heading", {})["step_time"] = 20.0
    return d


def _schemas() -> dict[str, dict[str, Any]]:
    """The JSON schema of every registered kind's scenario model (``marine.kinds``)."""
    from marine.kinds import KINDS

    return {name: kind.schema() for name, kind in KINDS.items()}


SCHEMAS = _schemas()


def _schema_paths(schema: dict[str, Any]) -> list[tuple[tuple[str | int, ...], dict[str, Any]]]:
    """Every (key path, leaf schema) of a model schema (``$ref`` resolved, arrays as index 0)."""
    defs = schema.get("$defs", {})
    out: list[tuple[tuple[str | int, ...], dict[str, Any]]] = []

    def resolve(s: dict[str, Any]) -> dict[str, Any]:
        if "$ref" in s:
            return resolve(defs[s["$ref"].split("/")[-1]])
        for alt in s.get("anyOf", []):
            if alt.get("type") != "null":
                return resolve(alt)
        return s

    def walk(s: dict[str, Any], path: tuple[str | int, ...], depth: int) -> None:
        s = resolve(s)
        out.append((path, s))
        if depth > 6:
            return
        for k, sub in s.get("properties", {}).items():
            walk(sub, (*path, k), depth + 1)
        if s.get("type") == "array" and isinstance(s.get("items"), dict):
            walk(s["items"], (*path, 0), depth + 1)

    walk(schema, (), 0)
    return [(p, s) for p, s in out if p]


SCHEMA_PATHS = {k: _schema_paths(v) for k, v in SCHEMAS.items()}


# --------------------------------------------------------------------------- TOML writing


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" for c in v) + '"'
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(type(v))


def _toml_key(k: Any) -> str:
    k = str(k)
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else _toml_value(k)


def to_toml(data: dict[str, Any]) -> str:
    """Top-level keys, one per line; tables and arrays of tables inline."""
    return "".join(f"{_toml_key(k)} = {_toml_value(v)}\n" for k, v in data.items())


# --------------------------------------------------------------------------- mutations

WRONG = st.sampled_from(["60", "", "nan", True, False, [], {}, [1.0, 2.0], {"x": 1}, "1e3", [[]], "[sweep]"])
NONFINITE = st.sampled_from([math.nan, math.inf, -math.inf])
NUMBERS = st.sampled_from(
    [0, -1, 1, -1.0, 0.0, 1e-300, -1e-300, 1e300, -1e300, 5e-324, 2**31, 2**63, 2**64, 2**64 - 1, 10**30, -(10**30)]
)
# Pairs for two numbers of one table (a range's low and high, a spectrum's hs and tp): a uniform
# draw on [-1e300, 1e300] overflowed numpy's high - low (OverflowError) although each end was valid.
SIBLINGS = [(-1e300, 1e300), (1e300, -1e300), (5e-324, 1e300), (1e300, 5e-324), (0.0, 5e-324)]
HUGE = st.sampled_from([10**6, 10**7, 10**9, 2**32, 2**53, 2**63 - 1, 10**12, 1e9, 1e15, 1e100])


def _leaves(node: Any, path: tuple[str | int, ...] = ()) -> list[tuple[str | int, ...]]:
    out = [path] if path else []
    if len(path) > 8:
        return out
    if isinstance(node, dict):
        for k, v in node.items():
            out += _leaves(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node[:4]):
            out += _leaves(v, (*path, i))
    return out


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _get(data: Any, path: tuple[str | int, ...]) -> Any:
    for part in path:
        data = data[part]
    return data


def _set(data: dict[str, Any], path: tuple[str | int, ...], value: Any, delete: bool = False) -> bool:
    """Set (or delete) ``path``, creating tables on the way; False (and ``data`` unchanged) when the
    path cannot exist."""
    trial = copy.deepcopy(data)
    if not _set_in(trial, path, value, delete):
        return False
    data.clear()
    data.update(trial)
    return True


def _set_in(data: dict[str, Any], path: tuple[str | int, ...], value: Any, delete: bool) -> bool:
    node: Any = data
    for part in path[:-1]:
        if isinstance(part, int):
            if not isinstance(node, list):
                return False
            while len(node) <= part:
                node.append({})
            node = node[part]
        else:
            if not isinstance(node, dict):
                return False
            node = node.setdefault(part, {})
    last = path[-1]
    if isinstance(last, int):
        if not isinstance(node, list):
            return False
        while len(node) <= last:
            node.append(0.0)
        if delete:
            node.pop(last)
        else:
            node[last] = value
        return True
    if not isinstance(node, dict):
        return False
    if delete:
        node.pop(last, None)
    else:
        node[last] = value
    return True


def _value_for(schema: dict[str, Any]) -> st.SearchStrategy[Any]:
    """A plausible or hostile value for a leaf of type ``schema``."""
    t = schema.get("type")
    hostile = st.one_of(WRONG, NONFINITE, NUMBERS, HUGE)
    if t == "integer":
        return st.one_of(st.integers(-(2**70), 2**70), HUGE, hostile)
    if t == "number":
        return st.one_of(st.floats(allow_nan=True, allow_infinity=True), NUMBERS, hostile)
    if t == "array":
        return st.one_of(st.lists(st.one_of(NUMBERS, NONFINITE, WRONG), max_size=5), hostile)
    if "enum" in schema or "const" in schema:
        return st.one_of(st.sampled_from([*schema.get("enum", [schema.get("const")]), "none", "X"]), hostile)
    return st.one_of(st.text(max_size=20), hostile)


@st.composite
def structural_case(draw: st.DrawFn, cheap: bool) -> tuple[str, dict[str, Any], set[str]]:
    """(base name, mutated data, names of which one must appear in an error line)."""
    names = sorted(n for n in BASES if not cheap or _cheap(n, BASES[n]) is not None)
    name = draw(st.sampled_from(names))
    base = _cheap(name, BASES[name]) if cheap else copy.deepcopy(BASES[name])
    assert base is not None
    data: dict[str, Any] = base
    kind = str(data.get("kind"))
    touched: set[str] = set()
    for _ in range(draw(st.integers(0, 3))):
        op = draw(
            st.sampled_from(
                ["set_leaf", "schema", "schema", "delete", "unknown", "nest", "kind", "scale", "scale", "siblings"]
            )
        )
        if op == "siblings":  # two numbers of one table at opposite extremes: each alone may pass
            groups: dict[tuple[str | int, ...], list[tuple[str | int, ...]]] = {}
            for p in _leaves(data):
                if _is_number(_get(data, p)) and not (cheap and p[0] in ("run", "time_domain")):
                    groups.setdefault(p[:-1], []).append(p)
            pairs = [ps for ps in groups.values() if len(ps) >= 2]
            if not pairs:
                continue
            members = draw(st.sampled_from(pairs))
            a, b = draw(st.lists(st.sampled_from(members), min_size=2, max_size=2, unique=True))
            va, vb = draw(st.sampled_from(SIBLINGS))
            _set(data, a, va)
            _set(data, b, vb)
            touched |= {str(q) for q in (*a, *b) if isinstance(q, str)}
            touched |= {f"[{q}]" for q in (*a, *b) if isinstance(q, int)}
            continue
        if op == "scale":  # a plausible value: a number of the file scaled (most of these must run)
            nums = [p for p in _leaves(data) if _is_number(_get(data, p))]
            if cheap:
                nums = [p for p in nums if p[0] not in ("run", "time_domain")]
            if not nums:
                continue
            path = draw(st.sampled_from(nums))
            v = _get(data, path)
            f = draw(st.sampled_from([0.0, 0.1, 0.5, 0.9, 1.1, 2.0, 10.0, -1.0]))
            _set(data, path, type(v)(round(v * f)) if isinstance(v, int) else v * f)
            touched |= {str(p) for p in path if isinstance(p, str)} | {f"[{p}]" for p in path if isinstance(p, int)}
            continue
        if op == "kind":
            value = draw(st.sampled_from(["dp", "waves", "fin_rudder", "capability", "nope", 3, ""]))
            data["kind"] = value
            touched |= {"kind", "expected", "got"}
            continue
        if op in ("set_leaf", "delete"):
            leaves = [p for p in _leaves(data) if p != ("kind",)]
            if cheap:
                leaves = [p for p in leaves if p[0] not in ("run", "time_domain")]
            if not leaves:
                continue
            path = draw(st.sampled_from(leaves))
            if op == "delete":
                _set(data, path, None, delete=True)
            else:
                _set(data, path, draw(st.one_of(WRONG, NONFINITE, NUMBERS, HUGE)))
        elif op == "schema":
            paths = SCHEMA_PATHS.get(kind, [])
            if not paths:
                continue
            if cheap:
                paths = [(p, s) for p, s in paths if p[0] not in ("run", "time_domain", "output")]
            path, leaf = draw(st.sampled_from(paths))
            if not _set(data, path, draw(_value_for(leaf))):
                continue
        elif op == "unknown":
            leaves = [p for p in _leaves(data) if isinstance(p[-1], str)]
            parent = draw(st.sampled_from(leaves))[:-1] if leaves and draw(st.booleans()) else ()
            path = (*parent, draw(st.sampled_from(["hs_m", "durations", "x y", "[a]", "ü"])))
            if not _set(data, path, 1.0):
                continue
        else:  # deep nesting at a key
            depth = draw(st.sampled_from([3, 20, 33, 200]))
            value: Any = 1.0
            for _ in range(depth):
                value = [value] if draw(st.booleans()) else {"a": value}
            path = (draw(st.sampled_from(["run", "wave", "vessel", "nested"])),)
            data[str(path[0])] = value
        touched |= {str(p) for p in path if isinstance(p, str)}
        touched |= {"[" + str(p) + "]" for p in path if isinstance(p, int)}
    return name, data, touched


@st.composite
def byte_case(draw: st.DrawFn) -> tuple[str, bytes]:
    name = draw(st.sampled_from(sorted(BASES)))
    text = to_toml(BASES[name])
    raw = text.encode("utf-8")
    op = draw(st.sampled_from(["truncate", "utf16", "latin1", "bytes", "nul", "splice", "deep"]))
    if op == "truncate":
        raw = raw[: draw(st.integers(0, max(0, len(raw) - 1)))]
    elif op == "utf16":
        raw = text.encode(draw(st.sampled_from(["utf-16", "utf-16-be", "utf-32"])))
    elif op == "latin1":
        raw = (text + '\nnote = "é ß ü"\n').encode("latin-1", errors="replace")
    elif op == "bytes":
        raw = draw(st.binary(min_size=1, max_size=512))
    elif op == "nul":
        i = draw(st.integers(0, len(raw)))
        raw = raw[:i] + b"\x00" + raw[i:]
    elif op == "splice":
        i = draw(st.integers(0, len(raw)))
        raw = raw[:i] + draw(st.binary(min_size=1, max_size=16)) + raw[i:]
    else:  # nesting far beyond the recursion limit of a recursive parser
        n = draw(st.sampled_from([33, 1000, 5000, 50000]))
        opener, closer = draw(st.sampled_from([(b"[", b"]"), (b"{a = ", b"}")]))
        raw += b"deep = " + opener * n + b"1" + closer * n + b"\n"
    return op, raw


# --------------------------------------------------------------------------- the property

FINITE_LINE = re.compile(r"^\s+\S+ = (\S+)$")


def _check(res: Outcome, names: set[str], path: Path, ran: bool, out: Path | None) -> None:
    note(f"outcome: {describe(path.name, res)}\nstderr:\n{res.stderr}")
    event(f"exit {res.exit_code}" if res.status == "exit" else res.status)
    assert res.status == "exit", describe(path.name, res)  # main() always ends in sys.exit
    assert res.exit_code in (0, 2), f"exit code {res.exit_code}"
    text = res.stderr + res.stdout
    assert "Traceback" not in text and "panicked" not in text
    if res.exit_code == 2:
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("error: "), "not one error line"
        line = lines[0]
        if names:
            assert any(n in line for n in names) or str(path) in line, f"the error names none of {sorted(names)}"
        return
    if ran:
        assert out is not None and (out / "summary.md").is_file(), "exit 0 without summary.md"
        for ln in res.stderr.splitlines():
            m = FINITE_LINE.match(ln)
            # "n/a": the CLI's word for a metric with nothing to measure (a zigzag whose second
            # overshoot never came, a share of an empty group), never printed as nan
            if m and m.group(1) != "n/a":
                assert math.isfinite(float(m.group(1))), f"non-finite result printed: {ln!r}"


def _settings(n: int) -> Any:
    return settings(
        max_examples=n,
        deadline=None,
        derandomize=False,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    )


def test_every_kind_is_fuzzed() -> None:
    # schema-driven mutations start from a base of the same kind: a kind without one is not fuzzed
    from marine.kinds import KINDS

    assert set(SCHEMAS) == set(KINDS)
    assert {d.get("kind") for d in BASES.values()} >= set(KINDS)


def test_fuzz_seed_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    with capsys.disabled():
        print(f"\nscenario fuzz: MARINE_FUZZ_SEED={FUZZ_SEED} ({N_VALIDATE} validate + {N_RUN} run cases)")
    assert len(BASES) >= 10 and all(SCHEMA_PATHS.values())


@seed(FUZZ_SEED)
@_settings(N_VALIDATE - N_VALIDATE // 5)
@given(case=structural_case(cheap=False))
def test_validate_structural(
    isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: tuple[str, dict[str, Any], set[str]]
) -> None:
    name, data, names = case
    path = tmp_path_factory.mktemp("v") / f"{name}.toml"
    path.write_text(to_toml(data), encoding="utf-8")
    note(f"base {name}; file:\n{path.read_text()[:4000]}")
    _check(isolated.call("marine.cli:main", ["validate", str(path)]), names, path, ran=False, out=None)


@seed(FUZZ_SEED + 1)
@_settings(N_VALIDATE // 5)
@given(case=byte_case())
def test_validate_bytes(isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: tuple[str, bytes]) -> None:
    op, raw = case
    path = tmp_path_factory.mktemp("b") / "damaged.toml"
    path.write_bytes(raw)
    note(f"byte mutation {op}: {raw[:300]!r}")
    res = isolated.call("marine.cli:main", ["validate", str(path)])
    # damaged bytes may still form a valid file (e.g. truncation at a line end): 0 is fine then
    _check(res, set(), path, ran=False, out=None)
    if res.exit_code == 2 and op in ("utf16", "latin1", "nul"):
        assert "UTF-8 TOML" in res.stderr and str(path) in res.stderr


@seed(FUZZ_SEED + 2)
@_settings(N_RUN)
@given(case=structural_case(cheap=True))
def test_run_structural(
    isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: tuple[str, dict[str, Any], set[str]]
) -> None:
    name, data, names = case
    d = tmp_path_factory.mktemp("r")
    path = d / f"{name}.toml"
    path.write_text(to_toml(data), encoding="utf-8")
    note(f"base {name}; file:\n{path.read_text()[:4000]}")
    out = d / "out"
    res = isolated.call("marine.cli:main", ["run", str(path), "--out", str(out)], timeout=120.0)
    _check(res, names, path, ran=True, out=out)
    if res.exit_code == 2:
        assert not out.exists(), "a refused run left its --out folder"
