"""Scenario files: TOML parsed with :mod:`tomllib`, validated with pydantic.

Python owns the file format. Every field is validated (type, range, units); unknown keys are
errors; an error names the key path, the value and what was expected, e.g.::

    wave.hs: expected a number > 0, got -1.0

The validated models are passed to the Rust constructors, which check their own invariants.
Degrees appear only in keys ending ``_deg``; everything else is SI.

A scenario file has a top-level ``kind`` that selects the runner (``marine run``); the common
sections (``[run]``, ``[wave]``, ``[wind]``, ``[current]``) are defined here, the kind-specific
ones next to their runner.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from marine.errors import ConfigError

__all__ = [
    "AllocationName",
    "DtvscSection",
    "HydroCog",
    "HydroMass",
    "HydroRadii",
    "SystemSection",
    "MAX_CURRENT_SPEED",
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_LIST",
    "MAX_OMEGA",
    "MAX_POSITION",
    "MAX_PROBLEMS",
    "MAX_RECORDED",
    "MAX_SEEDS",
    "MAX_STEPS",
    "MAX_THREADS",
    "MAX_THRUSTERS",
    "MAX_WAVE_COMPONENTS",
    "MAX_WAVE_WORK",
    "MAX_WIND_SPEED",
    "SEED_MAX",
    "ConfigModel",
    "CurrentSection",
    "RunSection",
    "SymmetryTol",
    "Triple",
    "WaveSection",
    "WindSection",
    "bundled_scenarios",
    "check_steps",
    "format_validation_error",
    "given",
    "load_toml",
    "pair",
    "per_dof",
    "refuse_unused",
    "resolve_scenario",
    "sweep_run_validation",
    "triple",
    "validate",
]

M = TypeVar("M", bound=BaseModel)

# --------------------------------------------------------------------------- caps
# Every size a scenario file or a CLI option controls has a cap, checked here before anything is
# allocated (README "What is validated, and the caps"; docs/decisions/config.md gives the reasons).

#: Largest seed: seeds are u64 in the core.
SEED_MAX = 2**64 - 1
#: Most integration steps of one run, ``duration / dt`` (a DP step is ~1-10 us: <= a few minutes).
MAX_STEPS = 10_000_000
#: Most recorded samples of one run, ``steps / decimate + 1`` (the DP trajectory has ~50 channels:
#: 1e6 rows are ~0.4 GB of float64).
MAX_RECORDED = 1_000_000
#: Most wave components of one field, ``n_components * n_directions`` (~40 B each).
MAX_WAVE_COMPONENTS = 100_000
#: Most (sample, component) evaluations of one wave record, ``samples * components`` (~1 min).
MAX_WAVE_WORK = 10_000_000_000
#: Highest wave frequency, rad/s (a 0.06 s period; deep-water k = omega^2 / g = 1000 rad/m).
MAX_OMEGA = 100.0
#: Largest mean wind speed, m/s: above any sustained wind on record (~90 m/s); beyond it a DP run's
#: state overflowed (1e6 m/s: inf after 0.3 s), an error naming no field.
MAX_WIND_SPEED = 100.0
#: Largest current speed, m/s: twice the strongest tidal races (~5 m/s).
MAX_CURRENT_SPEED = 10.0
#: Largest position (north, east) of a start pose or a set-point, m (half the Earth's circumference).
MAX_POSITION = 2.0e7
#: Largest main dimension of a vessel (length, beam, draft, radius of gyration, centroid
#: position), m; with the capability's wind areas the loads stay far from overflow (1e152 m overflowed).
MAX_DIMENSION = 1e4
#: Smallest main dimension of a vessel (length, beam, draft, radius of gyration), m: a 1 cm model;
#: below it (down to subnormal lengths, which made a default centroid height overflow) the numbers
#: describe no vessel.
MIN_DIMENSION = 1e-2
#: Largest mass of a vessel given by hand (a database without inertia), kg.
MAX_MASS = 1e12
#: Largest wind area of a vessel, m^2.
MAX_AREA = 1e7
#: Smallest wind area of a vessel, m^2 (1 cm^2).
MIN_AREA = 1e-4
#: Most threads or workers of one command (rayon pools and executors).
MAX_THREADS = 256
#: Most seeds of one list of seeds (time-domain capability, ``--seeds``).
MAX_SEEDS = 1000
#: Most entries of a list in a scenario file (set-points, faults, dropouts, table rows, ...).
MAX_LIST = 10_000
#: Most thrusters of a custom layout (kind ``dp``) or of a capability file.
MAX_THRUSTERS = 64
#: Largest scenario file read, bytes.
MAX_FILE_BYTES = 16 * 2**20
#: Deepest nesting of arrays and tables in a scenario file.
MAX_DEPTH = 32
#: Most problems listed in one validation error (the rest are counted).
MAX_PROBLEMS = 10


class ConfigModel(BaseModel):
    """Base of every scenario section: unknown keys are errors, NaN/inf rejected, frozen, strict.

    Strict: an integer field takes only an integer, a number field only an integer or a float,
    a string field only a string, a boolean only ``true``/``false`` (``duration = "60"`` and
    ``hs = true`` are errors, not conversions). Fixed-length arrays are typed :data:`pair` /
    :data:`triple` (a TOML array becomes a tuple).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, validate_default=True, strict=True)


def _as_tuple(v: Any) -> Any:
    return tuple(v) if isinstance(v, list) else v


#: A TOML array of two numbers, as a tuple.
pair = Annotated[tuple[float, float], BeforeValidator(_as_tuple)]
_T = TypeVar("_T")
#: A TOML array of three values of one (constrained) type, as a tuple.
Triple = Annotated[tuple[_T, _T, _T], BeforeValidator(_as_tuple)]
#: A TOML array of three numbers, as a tuple.
triple = Triple[float]

#: ``[vessel]`` keys of an imported database (``hydro = "file"``) that the file may lack, shared by
#: kinds dp, fdi_campaign, hydro and capability (:func:`marine.hydro.vessel.mass_matrix`).
HydroMass = Annotated[float | None, Field(gt=0, le=MAX_MASS, description="kg, when the database has no inertia")]
HydroCog = Annotated[
    list[Annotated[float, Field(ge=-MAX_DIMENSION, le=MAX_DIMENSION)]] | None,
    Field(min_length=3, max_length=3, description="CG from the reference point, body axes z down, m"),
]
HydroRadii = Annotated[
    list[Annotated[float, Field(ge=MIN_DIMENSION, le=MAX_DIMENSION)]] | None,
    Field(min_length=3, max_length=3, description="about the CG, m"),
]
SymmetryTol = Annotated[float, Field(gt=0, le=1, description="accepted asymmetry of A and B (of the pair scale)")]


_EXPECT = {
    "greater_than": "a number > {gt}",
    "greater_than_equal": "a number >= {ge}",
    "less_than": "a number < {lt}",
    "less_than_equal": "a number <= {le}",
    "extra_forbidden": "no such key (unknown keys are errors)",
    "missing": "a value (this key is required)",
    "finite_number": "a finite number",
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "an integer",
    "int_parsing": "an integer",
    "int_from_float": "an integer",
    "tuple_type": "an array",
    "model_attributes_type": "a table",
    "too_short": "an array of at least {min_length} entries",
    "bool_type": "true or false",
    "string_type": "a string",
    "list_type": "an array",
    "too_long": "an array of at most {max_length} entries",
    "model_type": "a table",
    "dict_type": "a table",
}


def _loc(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<root>"


def _short_repr(v: Any, limit: int = 80) -> str:
    try:
        r = repr(v)
    except RecursionError:
        r = f"<{type(v).__name__} nested too deeply>"
    return r if len(r) <= limit else r[: limit - 3] + "..."


def format_validation_error(err: ValidationError, prefix: str = "") -> str:
    """One line per problem: ``key.path: expected ..., got ...``."""
    lines = []
    for e in err.errors(include_url=False):
        loc = tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith("function-")))
        # drop discriminator tags that pydantic inserts for tagged unions
        path = _loc(loc)
        if prefix:
            path = f"{prefix}.{path}" if path != "<root>" else prefix
        ctx = e.get("ctx") or {}
        template = _EXPECT.get(e["type"])
        if template is not None:
            try:
                expected = template.format(**ctx)
            except (KeyError, IndexError):
                expected = template
        elif e["type"] == "literal_error":
            expected = "one of " + str(ctx.get("expected", ""))
        elif e["type"] in ("value_error", "assertion_error"):
            msg = str(e["msg"])
            expected = msg.removeprefix("Value error, ").removeprefix("Assertion failed, ")
        else:
            expected = str(e["msg"])
        model_level = e["type"] in ("value_error", "assertion_error") and isinstance(e.get("input"), dict)
        if e["type"] == "missing" or model_level:  # a model-level message carries its own numbers
            lines.append(f"{path}: expected {expected}")
        else:
            lines.append(f"{path}: expected {expected}, got {_short_repr(e.get('input'))}")
    if len(lines) > MAX_PROBLEMS:
        lines = [*lines[:MAX_PROBLEMS], f"... and {len(lines) - MAX_PROBLEMS} more problems"]
    return "\n".join(lines)


def validate(model: type[M], data: Any, *, prefix: str = "", source: str | None = None) -> M:
    """Validate ``data`` against ``model``; raise :class:`ConfigError` naming every bad key."""
    try:
        return model.model_validate(data)
    except ValidationError as err:
        head = f"invalid scenario {source}:\n" if source else ""
        raise ConfigError(head + format_validation_error(err, prefix)) from None


def _depth(data: Any) -> int:
    """Deepest nesting of lists and dicts in ``data`` (iterative: no recursion limit)."""
    deepest = 0
    stack: list[tuple[Any, int]] = [(data, 0)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        if d > MAX_DEPTH:
            break
        if isinstance(node, dict):
            stack.extend((v, d + 1) for v in node.values())
        elif isinstance(node, list):
            stack.extend((v, d + 1) for v in node)
    return deepest


def bundled_scenarios() -> dict[str, Path]:
    """Example scenarios shipped inside the package (``marine scenarios``): name -> path."""
    root = resources.files("marine.scenarios")
    out = {}
    for entry in root.iterdir():
        if entry.name.endswith(".toml"):
            out[entry.name.removesuffix(".toml")] = Path(str(entry))
    return dict(sorted(out.items()))


def resolve_scenario(name_or_path: str | Path) -> Path:
    """A path to an existing file, or the name of a bundled scenario (with or without ``.toml``).

    An existing file wins over a bundled scenario of the same name, as in the command line.

    Raises
    ------
    ConfigError
        Neither an existing file nor a bundled name; the message lists the bundled names.
    """
    p = Path(name_or_path)
    if p.is_file():
        return p
    bundled = bundled_scenarios()
    key = str(name_or_path).removesuffix(".toml")
    if key in bundled:
        return bundled[key]
    raise ConfigError(
        f"scenario: expected a TOML file or one of the bundled scenarios {list(bundled)}, got {str(name_or_path)!r}"
    )


def load_toml(path: str | Path) -> dict[str, Any]:
    """Read a UTF-8 TOML scenario file; every problem becomes one :class:`ConfigError` naming the file.

    ``path`` is a file, or the name of a bundled scenario (``"capability_osv"`` or
    ``"capability_osv.toml"``, see :func:`bundled_scenarios`) when no such file exists: the same
    resolution as the command line, from any working directory.

    Refused: a missing or unreadable file, more than :data:`MAX_FILE_BYTES`, bytes that are not
    UTF-8 (UTF-16, binary), NUL characters, a TOML syntax error (with line and column), nesting
    deeper than :data:`MAX_DEPTH`. A UTF-8 byte-order mark is skipped.

    Examples
    --------
    >>> from marine.config import load_toml
    >>> load_toml("capability_osv")["kind"]
    'capability'
    """
    p = Path(path)
    if not p.exists() and p.name == str(path) and str(path).removesuffix(".toml") in bundled_scenarios():
        p = bundled_scenarios()[str(path).removesuffix(".toml")]
    expected = "expected a UTF-8 TOML file"
    try:
        with p.open("rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise ConfigError(f"scenario: expected an existing TOML file, got {str(p)!r}") from None
    except IsADirectoryError:
        raise ConfigError(f"{p}: {expected}, got a directory") from None
    except OSError as err:
        raise ConfigError(
            f"{p}: {expected} that can be read, got {err.strerror or err}: check its permissions"
        ) from None
    if len(raw) > MAX_FILE_BYTES:
        raise ConfigError(f"{p}: {expected} of at most {MAX_FILE_BYTES // 2**20} MiB, got a larger file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        hint = (
            "; it starts with a UTF-16 byte-order mark: save it as UTF-8"
            if raw[:2] in (b"\xff\xfe", b"\xfe\xff")
            else ""
        )
        raise ConfigError(
            f"{p}: {expected}, got byte 0x{raw[err.start]:02x} at offset {err.start} that is not UTF-8{hint}"
        ) from None
    text = text.removeprefix("\ufeff")
    nul = text.find("\x00")
    if nul >= 0:
        raise ConfigError(f"{p}: {expected}, got a NUL character at offset {nul} (a binary file?)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{p}: not valid TOML ({expected}): {err}") from None
    except RecursionError:
        raise ConfigError(f"{p}: {expected} nested at most {MAX_DEPTH} levels deep, got deeper nesting") from None
    if _depth(data) > MAX_DEPTH:
        raise ConfigError(f"{p}: {expected} nested at most {MAX_DEPTH} levels deep, got deeper nesting")
    return data


# --------------------------------------------------------------------------- common sections


class RunSection(ConfigModel):
    """``[run]``: time grid and seed."""

    duration: float = Field(gt=0, description="simulated time, s")
    dt: float = Field(0.01, gt=0, description="plant integration step, s")
    control_dt: float = Field(0.1, gt=0, description="controller / estimator sample time, s")
    seed: int = Field(0, ge=0, le=SEED_MAX, description="root seed of every random draw")
    decimate: int = Field(1, ge=1, le=MAX_STEPS, description="keep every n-th plant sample in the output")

    @property
    def steps(self) -> float:
        """``duration / dt`` (a float: checked against :data:`MAX_STEPS` before any rounding)."""
        return self.duration / self.dt

    @model_validator(mode="after")
    def _grid(self) -> RunSection:
        check_steps(self.duration, self.dt, self.decimate, "")
        ratio = self.control_dt / self.dt
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
            raise ValueError(f"control_dt / dt to be an integer (control_dt = {self.control_dt}, dt = {self.dt})")
        if self.duration < self.dt:
            raise ValueError(f"duration >= dt (duration = {self.duration}, dt = {self.dt})")
        return self


#: None: options a run would not use are refused; a list: they are collected (a sweep's runs)
_UNUSED: ContextVar[list[str] | None] = ContextVar("marine_unused_options", default=None)


def given(model: BaseModel, key: str) -> bool:
    """Whether the file gives ``model.key`` a value other than its default (``model_fields_set``
    alone would also count the default written out, as a ``model_dump()`` round trip does)."""
    if key not in model.model_fields_set:
        return False
    return bool(getattr(model, key) != type(model).model_fields[key].get_default(call_default_factory=True))


def refuse_unused(model: BaseModel, keys: Iterable[str], why: str, prefix: str = "") -> None:
    """A model validator's refusal of an option the file gives but the run would not use:
    ``ValueError("KEY only WHY")`` for the ``keys`` of ``model`` given (``model_fields_set``)
    with a value other than the default, so the user learns it instead of seeing it ignored (the
    default given again, as a ``model_dump()`` round trip does, is no error); ``prefix`` goes
    before each key. Within :func:`sweep_run_validation` the message is collected instead: a
    sweep refuses an option that none of its runs uses."""
    extra = [prefix + k for k in keys if given(model, k)]
    if not extra:
        return
    msg = f"{', '.join(extra)} only {why}"
    collected = _UNUSED.get()
    if collected is None:
        raise ValueError(msg)
    collected.append(msg)


@contextmanager
def sweep_run_validation() -> Iterator[list[str]]:
    """Validation of one run a sweep expands: the messages of :func:`refuse_unused` are collected
    into the list yielded, not raised. A run whose varied choice leaves an option of the file
    unused (``controller.feedback`` varied to ``"state"`` with a ``filter_time_constant`` for the
    ``"measured"`` runs) is valid; the sweep refuses the option when every run leaves it unused."""
    collected: list[str] = []
    token = _UNUSED.set(collected)
    try:
        yield collected
    finally:
        _UNUSED.reset(token)


def per_dof(name: str, value: Any, n: int = 3) -> Any:
    """``value`` as a float64 array of ``n`` entries: one number is used for every DOF, a sequence
    must have exactly ``n`` finite entries (the rule of every per-DOF argument, Python and Rust).

    Raises
    ------
    ConfigError
        Naming ``name``, what was received and "a float or a sequence of n floats".

    Examples
    --------
    >>> per_dof("zeta", 0.9).tolist()
    [0.9, 0.9, 0.9]
    """
    import numpy as np

    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_LIST:
        raise ConfigError(f"n: expected an integer in [1, {MAX_LIST}], got {n!r}")
    what = f"a float or a sequence of {n} floats (one per DOF)"
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected {what}, got {value!r}") from None
    if isinstance(value, bool) or a.ndim > 1 or (a.ndim == 1 and a.size != n):
        raise ConfigError(f"{name}: expected {what}, got {value!r}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{name}: expected finite values, got {value!r}")
    return np.ascontiguousarray(np.broadcast_to(a, (n,)))


def check_wind_areas(areas: list[float] | None) -> None:
    """``[vessel] wind_areas`` ``[A_F, A_L, L_oa, s_H, s_L]`` of every vessel section (ValueError if not
    A_F, A_L in [MIN_AREA, MAX_AREA], L_oa in [MIN_DIMENSION, MAX_DIMENSION], s_H in [0, MAX_DIMENSION]
    and s_L in [-L_oa, L_oa]); None passes (the model's default)."""
    if areas is not None:
        a_f, a_l, l_oa, s_h, s_l = areas
        area, dim = MIN_AREA <= a_f <= MAX_AREA and MIN_AREA <= a_l <= MAX_AREA, MIN_DIMENSION <= l_oa <= MAX_DIMENSION
        if not (area and dim and 0 <= s_h <= MAX_DIMENSION and -l_oa <= s_l <= l_oa):
            raise ValueError(
                f"wind_areas = [A_F m^2, A_L m^2 in [{MIN_AREA:g}, {MAX_AREA:g}], L_oa m in [{MIN_DIMENSION:g}, "
                f"{MAX_DIMENSION:g}], s_H m in [0, {MAX_DIMENSION:g}], s_L m in [-L_oa, L_oa]] (got {areas})"
            )


def check_steps(duration: float, dt: float, decimate: int, where: str) -> None:
    """Refuse a time grid above :data:`MAX_STEPS` steps or :data:`MAX_RECORDED` recorded samples."""
    steps = duration / dt
    if not steps <= MAX_STEPS:
        raise ValueError(
            f"{where}duration / {where}dt <= {MAX_STEPS} steps (got {duration:g} / {dt:g} = {steps:.3g} steps): "
            "shorten the run or increase dt"
        )
    recorded = steps / decimate + 1
    if recorded > MAX_RECORDED:
        raise ValueError(
            f"{where}duration / ({where}dt * {where}decimate) + 1 <= {MAX_RECORDED} recorded samples "
            f"(got {recorded:.3g}): increase decimate"
        )


class SpreadingSection(ConfigModel):
    """``[wave.spreading]``: directional spreading D(theta) = cos^(2s)((theta - theta0)/2)."""

    s: float = Field(gt=0, description="spreading exponent (cos-2s), -")
    n_directions: int = Field(gt=0, le=181, description="number of discrete directions")


class WaveSection(ConfigModel):
    """``[wave]``: a sea state and how it is synthesised.

    ``spectrum`` selects the formula; its period is given in exactly one convention:
    ``tp`` (peak), ``t1`` (mean, 2 pi m0/m1), ``tz`` (zero crossing) or ``w0`` (modal
    frequency, rad/s, MPM only).
    """

    spectrum: Literal["none", "mpm", "pm", "jonswap", "torsethaugen"] = "mpm"
    hs: float = Field(0.0, ge=0, description="significant wave height, m")
    tp: float | None = Field(None, gt=0, description="peak period, s")
    t1: float | None = Field(None, gt=0, description="mean period, s")
    tz: float | None = Field(None, gt=0, description="zero-crossing period, s")
    w0: float | None = Field(None, gt=0, description="modal (peak) frequency, rad/s")
    wind_speed: float | None = Field(None, gt=0, description="wind speed at 19.5 m for 'pm', m/s")
    gamma: float = Field(3.3, ge=1, le=20, description="JONSWAP peak enhancement, -")
    dnv_normalisation: bool = Field(True, description="JONSWAP: scale by 1 - 0.287 ln(gamma)")
    normalisation: Literal["none", "dnv", "exact"] | None = Field(
        None, description="JONSWAP normalisation; overrides dnv_normalisation when given"
    )
    torsethaugen_model: Literal["2004", "1996"] | None = Field(
        None,
        description="Torsethaugen: '2004' (simplified, DNV-RP-C205 3.5.7; the default) or '1996' (full model)",
    )
    sigma_a: float = Field(0.07, gt=0, le=1, description="JONSWAP width below the peak, -")
    sigma_b: float = Field(0.09, gt=0, le=1, description="JONSWAP width above the peak, -")
    repetition: Literal["ignore", "error"] = Field(
        "error", description="record longer than the repetition period 2 pi/dw of a uniform grid"
    )
    direction_deg: float = Field(0.0, ge=-360, le=360, description="direction the waves come from, deg")
    n_components: int = Field(200, gt=0, le=100_000, description="number of frequency components")
    omega_min: float = Field(0.1, gt=0, description="lower frequency bound, rad/s")
    omega_max: float = Field(3.0, gt=0, le=MAX_OMEGA, description="upper frequency bound, rad/s")
    discretisation: Literal["uniform", "random_in_band", "equal_energy"] = "random_in_band"
    spreading: SpreadingSection | None = None

    @field_validator("hs")
    @classmethod
    def _hs_finite(cls, v: float) -> float:
        if not math.isfinite(v):
            raise ValueError(f"a finite height in m, got {v!r}")
        return v

    @model_validator(mode="after")
    def _period(self) -> WaveSection:
        n_dir = 1 if self.spreading is None else self.spreading.n_directions
        if self.n_components * n_dir > MAX_WAVE_COMPONENTS:
            raise ValueError(
                f"n_components * spreading.n_directions <= {MAX_WAVE_COMPONENTS} wave components "
                f"(got {self.n_components} * {n_dir})"
            )
        if self.omega_max <= self.omega_min:
            raise ValueError(f"omega_max > omega_min (got omega_min = {self.omega_min}, omega_max = {self.omega_max})")
        if self.torsethaugen_model is not None and self.spectrum != "torsethaugen":
            raise ValueError(f"torsethaugen_model only with spectrum 'torsethaugen' (got spectrum {self.spectrum!r})")
        if self.spectrum == "none":
            return self
        if self.hs <= 0 and self.spectrum != "pm":
            raise ValueError(f"hs > 0 for spectrum {self.spectrum!r} (got hs = {self.hs})")
        given = [k for k in ("tp", "t1", "tz", "w0") if getattr(self, k) is not None]
        if self.spectrum == "pm":
            if self.wind_speed is None and not given:
                raise ValueError("wind_speed (or one period tp/t1/tz/w0) for spectrum 'pm'")
            return self
        if len(given) != 1:
            raise ValueError(f"exactly one of tp, t1, tz, w0 for spectrum {self.spectrum!r} (got {given or 'none'})")
        if self.spectrum == "torsethaugen" and given != ["tp"]:
            raise ValueError("tp (peak period) for spectrum 'torsethaugen'")
        return self


class WindSection(ConfigModel):
    """``[wind]``: mean wind, its gust spectrum and the load coefficient model."""

    speed: float = Field(0.0, ge=0, le=MAX_WIND_SPEED, description="mean wind speed at 10 m, m/s")
    direction_deg: float = Field(0.0, ge=-360, le=360, description="direction the wind comes from, deg")
    gust_spectrum: Literal["none", "harris", "norsok"] = "none"
    coefficients: Literal["isherwood", "blendermann"] = "isherwood"
    n_gust_components: int = Field(100, gt=0, le=10_000)

    @model_validator(mode="after")
    def _gusts(self) -> WindSection:
        if self.gust_spectrum == "none":
            refuse_unused(self, ("n_gust_components",), "with a gust_spectrum (got gust_spectrum 'none')")
        return self


class CurrentSection(ConfigModel):
    """``[current]``: constant, irrotational ocean current (eqs 2.28-2.29)."""

    speed: float = Field(0.0, ge=0, le=MAX_CURRENT_SPEED, description="current speed, m/s")
    direction_deg: float = Field(0.0, ge=-360, le=360, description="direction the current flows towards, deg")


class DtvscSection(ConfigModel):
    """``[system.dtvsc]``: DTVSC gains placed for the control sample time (CyberShip 3 ``dp_study``)."""

    gains: Literal["designed", "fixed"] = Field(
        "designed", description="'designed' for control_dt, or 'fixed' (the 0.5 s surface of the thesis)"
    )
    omega_v: float = Field(1.0, gt=0.0, allow_inf_nan=False, description="velocity-loop bandwidth, rad/s")
    surface_root: float = Field(0.0, ge=0.0, lt=1.0, description="double root of the sliding surface")
    omega_i: float = Field(0.01, ge=0.0, allow_inf_nan=False, description="integral gain, 1/s^2")


#: ``[system] allocation`` values.
AllocationName = Literal["dynamic", "pinv", "qp", "fixed_qp", "static", "reconfig"]


class SystemSection(ConfigModel):
    """``[system]``: the DP system, estimator -> law -> allocation (``DpSystemSpec`` of the core).

    One model for the scenario kinds ``dp`` and ``dp_study``; a key left out takes the kind's
    (and vessel's) own choice, and each kind refuses, naming the field, what it does not run.
    Which thruster layouts an allocation takes (``static``, ``dynamic`` and ``qp`` steerable
    azimuths only, ``fixed_qp`` and ``reconfig``, the bank c0..c6 of eq 4.63, fixed-direction
    thrusters only) is checked by the core's ``DpSystemSpec::check``.
    """

    setting: Literal["extension", "thesis"] = Field(
        "extension", description="CyberShip 3 dp_study: the preset the other keys override"
    )
    estimator: Literal["ekf", "state"] | None = Field(
        None, description="'ekf' (15-state wave-filtering EKF) or 'state' (true LF state); None: the kind's"
    )
    law: Literal["dtvsc", "pid"] | None = Field(None, description="'dtvsc' (Theorem 1) or 'pid'; None: the kind's")
    allocation: AllocationName | None = Field(None, description="thrust allocation; None: the kind's")
    qp_solver: Literal["active_set", "clarabel"] = Field(
        "active_set", description="solver of allocation 'qp' / 'fixed_qp' (active set, Clarabel as fallback)"
    )
    control_dt: float | None = Field(None, gt=0.0, le=10.0, description="control and EKF sample time, s")
    dtvsc: DtvscSection = Field(default_factory=lambda: DtvscSection())

    @model_validator(mode="after")
    def _solver(self) -> SystemSection:
        if given(self, "qp_solver") and self.allocation not in ("qp", "fixed_qp"):
            raise ValueError(
                f"system.qp_solver: a QP solver applies to allocation = 'qp' or 'fixed_qp' only, "
                f"got allocation = {self.allocation!r}"
            )
        return self
