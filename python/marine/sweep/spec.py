"""Sweep definitions: the ``[sweep]`` table of a scenario file.

Example::

    [sweep]
    n_runs = 2000          # number of runs (for a pure grid: a multiple of the grid size)
    root_seed = 7          # default: [run].seed
    batch_size = 100       # runs per batch (one Parquet file each)

    [sweep.vary]
    "wave.hs" = { dist = "uniform", low = 1.0, high = 5.0 }
    "wave.tp" = { dist = "grid", values = [6.0, 8.0, 10.0] }
    "current.speed" = { dist = "normal", mean = 0.5, std = 0.1 }
    "wind.speed" = { dist = "loguniform", low = 2.0, high = 20.0 }
    "vessel.model" = { dist = "list", values = ["supply", "osv"] }

Semantics (documented choices):

* Run ``i`` (0-based) takes grid point ``i mod G`` of the Cartesian product of every ``grid``
  parameter (in the order the keys appear), ``G`` the grid size; ``n_runs`` must be a multiple of
  ``G`` so that every grid point gets the same number of repeats.
* Random parameters (``uniform``, ``normal``, ``loguniform``, ``list``) are drawn for run ``i``
  from its own generator ``numpy.random.Generator(PCG64(SeedSequence([root_seed, i, 0x5EED])))``,
  one draw per parameter in key order: a run's parameters depend only on ``(root_seed, i)``.
* The simulation seed of run ``i`` is :func:`run_seed` ``(root_seed, i)`` (SplitMix64 of
  ``root_seed + (i + 1) * 0x9E3779B97F4A7C15``), so any run can be re-run alone. The rule is the
  core's ``marine_core::parallel::run_seed`` (``marine._core.parallel.run_seed``), the one the FDI campaign
  and every Rust batch use.

Caps (checked when the table is validated, before anything is expanded, allocated or written;
see ``docs/decisions/sweep.md``):

=========================  =====================================================
``n_runs``                 1 .. :data:`MAX_RUNS` (1 000 000)
``root_seed``              0 .. 2**64 - 1
``batch_size``             1 .. :data:`MAX_BATCH_SIZE` (10 000 runs in memory at once)
``vary``                   at most :data:`MAX_VARY` (64) parameters
grid ``values`` / ``n``    at most :data:`MAX_GRID_POINTS` (100 000) points per parameter
grid size (product)        at most ``n_runs``
``keep_timeseries``        at most :data:`MAX_KEEP_TIMESERIES` (1 000) runs
``timeseries_decimate``    1 .. :data:`MAX_DECIMATE` (1 000 000)
``--workers`` (threads or  1 .. :data:`MAX_WORKERS` (256)
Dask workers)
``--only``                 at most ``n_runs`` distinct indices in [0, n_runs)
=========================  =====================================================
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from marine._core.parallel import run_seed
from marine.config import ConfigModel, sweep_run_validation, validate
from marine.errors import ConfigError

__all__ = [
    "MAX_BATCH_SIZE",
    "MAX_DECIMATE",
    "MAX_GRID_POINTS",
    "MAX_KEEP_TIMESERIES",
    "MAX_RUNS",
    "MAX_VARY",
    "MAX_WORKERS",
    "RunSpec",
    "SweepSection",
    "apply_overrides",
    "expand",
    "get_path",
    "resolve_file_keys",
    "run_seed",
    "sweep_hash",
]

#: most runs in one sweep (the expanded run list is held in memory: ~1 kB per run)
MAX_RUNS = 1_000_000
#: most runs per batch (one batch's outputs and table are held in memory at once)
MAX_BATCH_SIZE = 10_000
#: most varied parameters
MAX_VARY = 64
#: most points of one grid parameter
MAX_GRID_POINTS = 100_000
#: most runs whose time series are kept (one Parquet file each)
MAX_KEEP_TIMESERIES = 1_000
#: largest time-series decimation
MAX_DECIMATE = 1_000_000
#: most rayon threads (local) or Dask worker processes (``--workers``)
MAX_WORKERS = 256


class Uniform(ConfigModel):
    """Uniform on [low, high]."""

    dist: Literal["uniform"]
    low: float
    high: float

    @model_validator(mode="after")
    def _order(self) -> Uniform:
        if not self.low < self.high:
            raise ValueError(f"low < high (got low = {self.low}, high = {self.high})")
        if not math.isfinite(self.high - self.low):
            raise ValueError(f"a finite width high - low (got low = {self.low}, high = {self.high})")
        return self


class LogUniform(ConfigModel):
    """Log-uniform on [low, high], 0 < low < high."""

    dist: Literal["loguniform"]
    low: float = Field(gt=0)
    high: float = Field(gt=0)

    @model_validator(mode="after")
    def _order(self) -> LogUniform:
        if not self.low < self.high:
            raise ValueError(f"low < high (got low = {self.low}, high = {self.high})")
        return self


class Normal(ConfigModel):
    """Normal N(mean, std^2), optionally truncated to [low, high] by rejection."""

    dist: Literal["normal"]
    mean: float
    std: float = Field(gt=0)
    low: float | None = None
    high: float | None = None

    @model_validator(mode="after")
    def _order(self) -> Normal:
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"low < high (got low = {self.low}, high = {self.high})")
        return self


class Grid(ConfigModel):
    """Grid: explicit ``values`` or ``n`` points on [low, high] (``log = true`` for log spacing)."""

    dist: Literal["grid"]
    values: list[float | int | str] | None = Field(None, max_length=MAX_GRID_POINTS)
    low: float | None = None
    high: float | None = None
    n: int | None = Field(None, ge=1, le=MAX_GRID_POINTS)
    log: bool = False

    @property
    def size(self) -> int:
        """Number of grid points (without building them)."""
        return len(self.values) if self.values is not None else int(self.n or 0)

    @model_validator(mode="after")
    def _form(self) -> Grid:
        if self.values is not None:
            if self.low is not None or self.high is not None or self.n is not None:
                raise ValueError("either values or (low, high, n), not both")
            if not self.values:
                raise ValueError("at least one value")
            return self
        if self.low is None or self.high is None or self.n is None:
            raise ValueError("values, or all of low, high and n")
        if not self.low < self.high:
            raise ValueError(f"low < high (got low = {self.low}, high = {self.high})")
        if self.log and self.low <= 0:
            raise ValueError(f"low > 0 for a log grid (got {self.low})")
        if not self.log and not math.isfinite(self.high - self.low):
            raise ValueError(f"a finite width high - low (got low = {self.low}, high = {self.high})")
        return self

    def points(self) -> list[Any]:
        """The grid points."""
        if self.values is not None:
            return list(self.values)
        assert self.low is not None and self.high is not None and self.n is not None
        pts = np.geomspace(self.low, self.high, self.n) if self.log else np.linspace(self.low, self.high, self.n)
        return [float(p) for p in pts]


class ListChoice(ConfigModel):
    """Uniform random choice among ``values``."""

    dist: Literal["list"]
    values: list[float | int | str] = Field(min_length=1, max_length=MAX_GRID_POINTS)


Dist = Annotated[Uniform | LogUniform | Normal | Grid | ListChoice, Field(discriminator="dist")]


class SweepSection(ConfigModel):
    """``[sweep]``: what to vary, how many runs, seeds and batching."""

    n_runs: int = Field(gt=0, le=MAX_RUNS, description=f"number of runs (at most {MAX_RUNS})")
    root_seed: int | None = Field(None, ge=0, lt=2**64, description="default: [run].seed; in [0, 2**64)")
    batch_size: int = Field(
        100, gt=0, le=MAX_BATCH_SIZE, description=f"runs per batch / Parquet file (at most {MAX_BATCH_SIZE})"
    )
    vary: dict[str, Dist] = Field(
        default_factory=dict, max_length=MAX_VARY, description=f"at most {MAX_VARY} parameters"
    )
    keep_timeseries: list[int] = Field(
        default_factory=list,
        max_length=MAX_KEEP_TIMESERIES,
        description=f"run indices whose time series are kept (at most {MAX_KEEP_TIMESERIES})",
    )
    timeseries_decimate: int = Field(10, ge=1, le=MAX_DECIMATE, description=f"at most {MAX_DECIMATE}")

    @model_validator(mode="after")
    def _grid_multiple(self) -> SweepSection:
        g = self.grid_size
        if g > self.n_runs:
            raise ValueError(f"a grid of at most n_runs = {self.n_runs} points (got {g})")
        if self.n_runs % g:
            raise ValueError(f"n_runs to be a multiple of the grid size {g} (got n_runs = {self.n_runs})")
        bad = [i for i in self.keep_timeseries if not 0 <= i < self.n_runs]
        if bad:
            raise ValueError(f"keep_timeseries indices in [0, {self.n_runs}) (got {bad})")
        return self

    @property
    def grid_size(self) -> int:
        """Number of points of the Cartesian product of the grid parameters (1 if none)."""
        return math.prod(d.size for d in self.vary.values() if isinstance(d, Grid))


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: index, simulation seed and parameter values by key path."""

    index: int
    seed: int
    params: dict[str, Any]


def _step(node: Any, part: str) -> tuple[bool, Any]:
    if isinstance(node, dict):
        return (part in node, node.get(part))
    if isinstance(node, list) and part.isdigit():
        i = int(part)
        return (i < len(node), node[i] if i < len(node) else None)
    return (False, None)


def get_path(data: dict[str, Any], path: str) -> Any:
    """Value at a dotted key path (integers index arrays: ``thrusters.0.f_max``).

    Raises :class:`ConfigError` naming the path if it does not exist.
    """
    node: Any = data
    parts = path.split(".")
    for i, part in enumerate(parts):
        ok, nxt = _step(node, part)
        if not ok:
            done = ".".join(parts[:i]) or "<root>"
            have = (
                sorted(node)
                if isinstance(node, dict)
                else (f"indices 0..{len(node) - 1}" if isinstance(node, list) else [])
            )
            raise ConfigError(
                f"sweep.vary.{path}: expected a key path of the scenario, "
                f"but {done!r} has no key {part!r} (keys: {have})"
            )
        node = nxt
    return node


#: Scenario keys holding a file path relative to the scenario file (``[vessel] hydro`` of kinds
#: ``dp``, ``capability``, ``hydro`` and ``fdi_campaign``), resolved by
#: :func:`marine.hydro.vessel.hydro_path` (a bundled database's bare name stays as it is).
FILE_KEYS: tuple[tuple[str, str], ...] = (("vessel", "hydro"),)


def resolve_file_keys(data: dict[str, Any], scenario_file: Path) -> dict[str, Any]:
    """A copy of ``data`` whose relative :data:`FILE_KEYS` paths are joined to the folder of
    ``scenario_file``, as ``marine run`` resolves them (a batch gets the scenario without its file)."""
    from marine.hydro.vessel import hydro_path

    out = copy.deepcopy(data)
    for section, key in FILE_KEYS:
        node = out.get(section)
        if isinstance(node, dict) and isinstance(node.get(key), str):
            node[key] = str(hydro_path(node[key], scenario_file))
    return out


def apply_overrides(data: dict[str, Any], params: dict[str, Any], create: bool = False) -> dict[str, Any]:
    """A deep copy of ``data`` with each dotted key path set to its value.

    Paths must exist, unless ``create`` is true: then missing tables along the path are created
    (array indices must still exist), for keys that take their defaults in the scenario.
    """
    out = copy.deepcopy(data)
    for path, value in params.items():
        if not create:
            get_path(out, path)
        *head, last = path.split(".")
        node: Any = out
        for part in head:
            if isinstance(node, list):
                node = node[int(part)]
            else:
                if create and part not in node:
                    node[part] = {}
                node = node[part]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return out


def _draw(dist: Uniform | LogUniform | Normal | ListChoice, rng: np.random.Generator) -> Any:
    if isinstance(dist, Uniform):
        return float(rng.uniform(dist.low, dist.high))
    if isinstance(dist, LogUniform):
        return float(math.exp(rng.uniform(math.log(dist.low), math.log(dist.high))))
    if isinstance(dist, Normal):
        for _ in range(10_000):
            x = float(rng.normal(dist.mean, dist.std))
            if (dist.low is None or x >= dist.low) and (dist.high is None or x <= dist.high):
                return x
        raise ConfigError(f"sweep.vary: truncated normal {dist.model_dump()} rejects almost every draw")
    return dist.values[int(rng.integers(len(dist.values)))]


def _grid_point(axes: list[list[Any]], j: int) -> list[Any]:
    """Point ``j`` of the Cartesian product of ``axes`` in ``itertools.product`` order (last fastest)."""
    out = []
    for a in reversed(axes):
        j, k = divmod(j, len(a))
        out.append(a[k])
    return out[::-1]


def expand(sweep: SweepSection, root_seed: int, indices: list[int] | range | None = None) -> list[RunSpec]:
    """The :class:`RunSpec` of the given run indices (all if None); depends only on (root_seed, i)."""
    grid_keys = [k for k, d in sweep.vary.items() if isinstance(d, Grid)]
    axes = [sweep.vary[k].points() for k in grid_keys]  # type: ignore[union-attr]
    g = math.prod(len(a) for a in axes)
    rand_keys = [k for k, d in sweep.vary.items() if not isinstance(d, Grid)]
    idx = range(sweep.n_runs) if indices is None else indices
    out = []
    for i in idx:
        if not 0 <= i < sweep.n_runs:
            raise ConfigError(f"run index: expected 0 <= i < {sweep.n_runs}, got {i}")
        params: dict[str, Any] = dict(zip(grid_keys, _grid_point(axes, i % g), strict=True)) if grid_keys else {}
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([root_seed, i, 0x5EED])))
        for k in rand_keys:
            params[k] = _draw(sweep.vary[k], rng)  # type: ignore[arg-type]
        out.append(RunSpec(i, run_seed(root_seed, i), params))
    return out


def parse_sweep(
    data: dict[str, Any], source: str | None = None, validator: Callable[[dict[str, Any]], object] | None = None
) -> tuple[SweepSection, int]:
    """Validate the ``[sweep]`` table of a scenario dict; returns (section, root seed).

    Every key path must exist in the scenario, or, when the scenario kind provides a
    ``validator``, be a key the kind accepts with its default left out (checked by validating
    the scenario with run 0's values filled in).
    """
    if "sweep" not in data:
        raise ConfigError(f"sweep: expected a [sweep] table in the scenario{f' {source}' if source else ''}")
    sweep = validate(SweepSection, data["sweep"], prefix="sweep", source=source)
    missing = []
    for path in sweep.vary:
        try:
            get_path(data, path)
        except ConfigError:
            if validator is None:
                raise
            missing.append(path)
    if missing and validator is not None:
        root0 = sweep.root_seed if sweep.root_seed is not None else int(data.get("run", {}).get("seed", 0))
        first = expand(sweep, root0, [0])[0]
        trial = apply_overrides({k: v for k, v in data.items() if k != "sweep"}, first.params, create=True)
        try:
            with sweep_run_validation():  # run 0 alone: options left unused are judged over the sweep
                validator(trial)
        except ConfigError as err:
            raise ConfigError(
                f"sweep.vary: the key paths {missing} are not keys of this scenario kind:\n{err}"
            ) from None
    root = sweep.root_seed
    if root is None:
        root = int(data.get("run", {}).get("seed", 0))
    return sweep, root


def sweep_hash(data: dict[str, Any]) -> str:
    """SHA-256 of the canonical JSON of the scenario (sweep table included): identifies a sweep."""
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()
