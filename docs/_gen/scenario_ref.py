"""The scenario file reference, generated from the pydantic models of every scenario kind.

The kinds are read from :data:`marine.kinds.KINDS`; the model of a kind is its ``scenario``
(the :class:`marine.config.ConfigModel` whose ``kind`` field is ``Literal[kind]``). Every
field of every (nested) section becomes one table row: key, type, default, range (from the
field's constraints), unit (from its description or its ``_deg``/``_hz`` suffix) and description.
"""

from __future__ import annotations

import importlib
import re
import types
import typing
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Literal, Union, get_args, get_origin

import annotated_types as at
from pydantic import BaseModel
from pydantic.fields import FieldInfo

__all__ = ["FieldRow", "iter_rows", "render", "scenario_models", "sweep_model"]


def _all_subclasses(cls: type) -> Iterator[type]:
    for sub in cls.__subclasses__():
        yield sub
        yield from _all_subclasses(sub)


def _config_model() -> type[BaseModel]:
    from marine.config import ConfigModel

    return ConfigModel


def scenario_models() -> dict[str, type[BaseModel]]:
    """kind -> its top-level model, for every kind in :data:`marine.kinds.KINDS`."""
    from marine.kinds import KINDS

    return {name: kind.scenario for name, kind in KINDS.items()}


def sweep_model() -> type[BaseModel]:
    """The model of the ``[sweep]`` table (``marine sweep``)."""
    importlib.import_module("marine.sweep")
    found = [c for c in _all_subclasses(_config_model()) if c.__name__ == "SweepSection"]
    if len(set(found)) != 1:
        raise RuntimeError(f"[sweep]: expected one ConfigModel named SweepSection, got {found}")
    return found[0]


# --------------------------------------------------------------------------- types


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _strip(tp: Any) -> tuple[Any, list[Any]]:
    """Remove ``Annotated`` layers; return the bare type and the metadata collected."""
    meta: list[Any] = []
    while get_origin(tp) is typing.Annotated:
        args = get_args(tp)
        tp, meta = args[0], [*meta, *args[1:]]
    return tp, meta


def _union_args(tp: Any) -> tuple[Any, ...] | None:
    if get_origin(tp) in (Union, types.UnionType):
        return get_args(tp)
    return None


_SCALARS = {float: "number", int: "integer", str: "string", bool: "boolean"}


def models_in(tp: Any) -> list[type[BaseModel]]:
    """Every model class a field type refers to (through lists, unions, dicts, Annotated)."""
    tp, _ = _strip(tp)
    if _is_model(tp):
        return [tp]
    out: list[type[BaseModel]] = []
    for a in get_args(tp):
        if a is not Ellipsis and not isinstance(a, (str, int, float, bool)):
            out += models_in(a)
    return out


def type_text(tp: Any, link: dict[type[BaseModel], str]) -> str:
    """A short, TOML-oriented description of a field type (Markdown)."""
    tp, meta = _strip(tp)
    each = _constraints(meta)
    suffix = f" ({each})" if each else ""
    if tp is type(None):
        return "none"
    if tp in _SCALARS:
        return _SCALARS[tp] + suffix
    if _is_model(tp):
        anchor = link.get(tp)
        return f"[table](#{anchor})" if anchor else "table"
    origin = get_origin(tp)
    if origin is Literal:
        return " or ".join(f"`{_value(a)}`" for a in get_args(tp))
    union = _union_args(tp)
    if union is not None:
        parts = [type_text(a, link) for a in union if a is not type(None)]
        return " or ".join(dict.fromkeys(parts))
    if origin in (list, set, frozenset):
        (item,) = get_args(tp) or (Any,)
        return f"array of {type_text(item, link)}"
    if origin is tuple:
        args = get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"array of {type_text(args[0], link)}"
        inner = [type_text(a, link) for a in args]
        if len(set(inner)) == 1:
            return f"array of {len(inner)} {inner[0]}s"
        return "array [" + ", ".join(inner) + "]"
    if origin is dict:
        _, val = get_args(tp)
        return f"table of key -> {type_text(val, link)}"
    if tp is Any:
        return "any"
    return str(getattr(tp, "__name__", tp)).replace("|", "or")


# --------------------------------------------------------------------------- constraints, units, defaults


def _num(x: Any) -> str:
    if isinstance(x, int) and not isinstance(x, bool) and abs(x) >= 10**6:
        if x & (x + 1) == 0 and x > 0:  # 2^k - 1
            return f"2^{x.bit_length()} - 1"
        if x & (x - 1) == 0:
            return f"2^{x.bit_length() - 1}"
        return f"{x:.3g}" if x % 10 ** (len(str(x)) - 3) else f"{x:,}".replace(",", "_")
    return repr(x) if isinstance(x, float) else str(x)


def _constraints(meta: list[Any]) -> str:
    parts: list[str] = []
    lo_len: int | None = None
    hi_len: int | None = None
    for m in meta:
        if isinstance(m, at.Gt):
            parts.append(f"> {_num(m.gt)}")
        elif isinstance(m, at.Ge):
            parts.append(f">= {_num(m.ge)}")
        elif isinstance(m, at.Lt):
            parts.append(f"< {_num(m.lt)}")
        elif isinstance(m, at.Le):
            parts.append(f"<= {_num(m.le)}")
        elif isinstance(m, at.MultipleOf):
            parts.append(f"multiple of {_num(m.multiple_of)}")
        elif isinstance(m, at.MinLen):
            lo_len = m.min_length
        elif isinstance(m, at.MaxLen):
            hi_len = m.max_length
        elif isinstance(m, at.Interval):
            parts.append(_constraints([at.Gt(m.gt), at.Ge(m.ge), at.Lt(m.lt), at.Le(m.le)]))
    if lo_len is not None and lo_len == hi_len:
        parts.append(f"length {lo_len}")
    else:
        if lo_len:
            parts.append(f"length >= {lo_len}")
        if hi_len is not None:
            parts.append(f"length <= {hi_len}")
    return ", ".join(p for p in parts if p and "None" not in p)


_UNIT_ATOMS = {"m", "s", "rad", "deg", "N", "kg", "Hz", "W", "kn", "sqrt", "Nm", "J", "Pa", "-", "m2", "m3"}
_UNIT_RE = re.compile(r"^[A-Za-z0-9^/()·*.-]+$")


def _is_unit(token: str) -> bool:
    if token == "-":
        return True
    if not _UNIT_RE.match(token) or not any(c.isalpha() for c in token):
        return False
    atoms = [a for a in re.split(r"[/()·*^.0-9-]+", token) if a]
    return bool(atoms) and all(a in _UNIT_ATOMS for a in atoms)


def unit_of(name: str, description: str | None, numeric: bool = True) -> str:
    """Unit of a field: from its description (``"..., unit"`` or ``"unit, ..."``) or, for a
    numeric field, its name suffix."""
    if description:
        segments = [s.strip() for s in description.split(",")]
        for seg in (segments[-1], segments[0]):
            first = seg.split(" ")[0] if seg else ""
            if first and _is_unit(first):
                return first
    for suffix, unit in (("_deg_s", "deg/s"), ("_deg", "deg"), ("_hz", "Hz")) if numeric else ():
        if name.endswith(suffix):
            return unit
    return ""


def _numeric(tp: Any) -> bool:
    """Whether a field holds numbers (possibly in arrays), i.e. can carry a unit."""
    tp, _ = _strip(tp)
    if tp in (float, int):
        return True
    if tp is bool or tp is str or _is_model(tp) or get_origin(tp) is Literal:
        return False
    args = [a for a in get_args(tp) if a is not Ellipsis and a is not type(None)]
    return bool(args) and all(_numeric(a) for a in args)


def _value(v: Any) -> str:
    """A value written as in a TOML file."""
    if isinstance(v, BaseModel):
        return _value(v.model_dump())
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, (int, float)):
        return _num(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + "}"
    return str(v)


def default_text(f: FieldInfo) -> str:
    """``required``, or the default written as in a TOML file (``none`` = not set)."""
    if f.is_required():
        return "required"
    d = f.get_default(call_default_factory=True, validated_data={})
    if d is None:
        return "unset"
    if isinstance(d, BaseModel):
        return "(defaults below)"
    return f"`{_value(d)}`"


# --------------------------------------------------------------------------- rows and pages


@dataclass(frozen=True)
class FieldRow:
    """One documented key."""

    path: str  # dotted key path inside the file, e.g. "wave.hs"
    type: str
    default: str
    range: str
    unit: str
    description: str


def _toml_head(path: str, array: bool) -> str:
    return f"[[{path}]]" if array else f"[{path}]"


@dataclass
class _Section:
    path: str
    model: type[BaseModel]
    array: bool
    anchor: str


def _sections(model: type[BaseModel], prefix: str, anchor: str) -> list[_Section]:
    """Depth-first list of the nested sections of ``model`` (``prefix`` = its key path)."""
    out: list[_Section] = []
    for name, f in model.model_fields.items():
        path = f"{prefix}.{name}" if prefix else name
        for sub in models_in(f.annotation):
            tp, _ = _strip(f.annotation)
            array = get_origin(tp) in (list, tuple)
            variant = _union_args(tp) is not None and len(models_in(f.annotation)) > 1
            is_dict = get_origin(tp) is dict
            sub_path = f"{path}.<key>" if is_dict else path
            sub_anchor = f"{anchor}-{path.replace('.', '-')}".replace("_", "-")
            if variant or (is_dict and len(models_in(f.annotation)) > 1):
                sub_anchor += "-" + sub.__name__.lower()
            out.append(_Section(sub_path, sub, array, sub_anchor))
            out += _sections(sub, sub_path, anchor)
    return out


def iter_rows(model: type[BaseModel], link: dict[type[BaseModel], str], prefix: str = "") -> Iterator[FieldRow]:
    """The rows of one model's own fields (not of nested sections)."""
    for name, f in model.model_fields.items():
        path = f"{prefix}.{name}" if prefix else name
        desc = md_text(f.description or "")
        yield FieldRow(
            path=path,
            type=type_text(f.annotation, link),
            default=default_text(f),
            range=_constraints(list(f.metadata)),
            unit=unit_of(name, f.description, _numeric(f.annotation)),
            description=desc,
        )


def md_text(text: str) -> str:
    """Escape ``[`` and ``]`` outside code spans (so ``[run].seed`` is not read as a link) and ``|``."""
    parts = re.split(r"(`+[^`]*`+)", text)
    return "".join(p if p.startswith("`") else p.replace("[", "\\[").replace("]", "\\]") for p in parts).replace(
        "|", "\\|"
    )


def _doc(model: type[BaseModel]) -> str:
    doc = (model.__doc__ or "").strip()
    if doc.startswith("Usage docs:") or model.__doc__ == BaseModel.__doc__:
        return ""
    return md_text(re.sub(r"\n\s+", "\n", doc))


def _table(rows: list[FieldRow], prefix: str) -> list[str]:
    lines = ["| key | type | default | range | unit | description |", "|---|---|---|---|---|---|"]
    for r in rows:
        key = r.path[len(prefix) + 1 :] if prefix else r.path
        lines.append(
            f"| `{key}` | {r.type} | {r.default} | {r.range} | {r.unit} | {r.description} |".replace("  ", " ")
        )
    return lines


def _render_model(title: str, anchor: str, model: type[BaseModel], prefix: str = "") -> list[str]:
    out: list[str] = []
    secs = _sections(model, prefix, anchor)
    # A model class that occurs at several paths links to its first section.
    link: dict[type[BaseModel], str] = {}
    for s in secs:
        link.setdefault(s.model, s.anchor)
    out += [f"## {title} {{#{anchor}}}", "", _doc(model), ""]
    out += _table(list(iter_rows(model, link, prefix)), prefix)
    out.append("")
    for s in secs:
        sub_link = dict(link)
        variant = f" ({s.model.__name__})" if s.anchor.endswith("-" + s.model.__name__.lower()) else ""
        out += [f"### `{_toml_head(s.path, s.array)}`{variant} {{#{s.anchor}}}", ""]
        doc = _doc(s.model)
        if doc:
            out += [doc, ""]
        out += _table(list(iter_rows(s.model, sub_link, s.path)), s.path)
        out.append("")
    return out


def render() -> str:
    """The whole scenario reference page (Markdown)."""
    from marine.runners import bundled_scenarios

    models = scenario_models()
    lines = [
        "# Scenario file reference",
        "",
        "Generated at build time from the pydantic models of the scenario kinds registered in "
        "`marine.kinds.KINDS` (the table of each section follows its model, so it cannot drift). "
        "A scenario file is TOML; its top-level `kind` selects the model. Unknown keys are errors, "
        "NaN and infinity are refused, and every error names the key path, the value and what was "
        "expected. Units are SI and angles radians, except in keys ending `_deg`.",
        "",
        "*range* comes from the field's constraints; *unit* is read from the field's description "
        '(`"..., m"`) or its name (`_deg`, `_hz`); an empty unit means dimensionless or a count. '
        "Rules that tie several keys together (e.g. exactly one wave period) are stated in the "
        "section's description and enforced with a message that names the keys.",
        "",
        "Kinds: " + ", ".join(f"[`{k}`](#kind-{k.replace('_', '-')})" for k in models) + "; the "
        "[`[sweep]`](#sweep) table is read by `marine sweep` for any kind.",
        "",
    ]
    for kind, model in models.items():
        lines += _render_model(f'`kind = "{kind}"`', f"kind-{kind.replace('_', '-')}", model)
    lines += _render_model("`[sweep]`", "sweep", sweep_model(), "sweep")
    lines += ["## Bundled scenarios", "", "The files that `marine scenarios` lists, as shipped:", ""]
    for name, path in bundled_scenarios().items():
        lines += [f"### `{name}`", "", '```toml title="' + path.name + '"', path.read_text("utf-8").rstrip(), "```", ""]
    return "\n".join(lines) + "\n"


def all_paths(model: type[BaseModel], prefix: str = "") -> Iterator[str]:
    """Every key path of ``model`` and its nested sections (for the tests)."""
    for s in [_Section(prefix, model, False, ""), *_sections(model, prefix, "")]:
        for name in s.model.model_fields:
            yield f"{s.path}.{name}" if s.path else name
