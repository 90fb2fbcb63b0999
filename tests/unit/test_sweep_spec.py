"""The [sweep] table: validation errors, seeds, grid and random expansion."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import marine
from marine.sweep import apply_overrides, expand, parse_sweep, run_seed

BASE: dict[str, Any] = {
    "kind": "waves",
    "run": {"duration": 10.0, "seed": 3},
    "wave": {"spectrum": "mpm", "hs": 1.0, "t1": 8.0},
    "current": {"speed": 0.2},
}


def scen(**sweep: Any) -> dict[str, Any]:
    return {**BASE, "sweep": sweep}


def splitmix64_reference(root: int, i: int) -> int:
    # Vigna's SplitMix64 (next() after state += golden), written independently with Python ints
    mask = (1 << 64) - 1
    state = (root + (i + 1) * 0x9E3779B97F4A7C15) & mask
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    return z ^ (z >> 31)


def test_run_seed_is_splitmix64_of_the_stream() -> None:
    # SplitMix64 with seed 0: first outputs are published (Vigna): 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4
    assert run_seed(0, 0) == 0xE220A8397B1DCDAF
    assert run_seed(0, 1) == 0x6E789E6AA1B965F4
    for i in range(50):
        assert run_seed(12345, i) == splitmix64_reference(12345, i)


def test_sweep_seeds_are_the_core_rule() -> None:
    # one rule, in Rust: the sweep's seeds are marine._core.parallel.run_seed, and they equal SplitMix64
    # written from its definition, wrapping at 2**64 included
    assert run_seed is marine._core.parallel.run_seed
    for root in (0, 1, 7, 20130121, 2**63, 2**64 - 1):
        sweep, _ = parse_sweep(scen(n_runs=40, root_seed=root))
        runs = expand(sweep, root, [0, 1, 2, 39])
        assert [r.seed for r in runs] == [splitmix64_reference(root, i) for i in (0, 1, 2, 39)]
    with pytest.raises(marine.ConfigError, match=r"root_seed: expected an integer in \[0, 18446744073709551615\]"):
        run_seed(-1, 0)


@pytest.mark.parametrize(
    ("sweep", "needle"),
    [
        ({"n_runs": 0}, "sweep.n_runs: expected a number > 0"),
        ({"n_runs": 5, "vary": {"wave.hs": {"dist": "uniform", "low": 2.0, "high": 1.0}}}, "low < high"),
        # numpy's uniform draws low + (high - low) u: a width past the float range is refused up front
        (
            {"n_runs": 5, "vary": {"wave.hs": {"dist": "uniform", "low": -1e308, "high": 1e308}}},
            "sweep.vary.wave.hs.uniform: expected a finite width high - low",
        ),
        (
            {"n_runs": 3, "vary": {"wave.hs": {"dist": "grid", "low": -1e308, "high": 1e308, "n": 3}}},
            "sweep.vary.wave.hs.grid: expected a finite width high - low",
        ),
        ({"n_runs": 5, "vary": {"wave.hz": {"dist": "uniform", "low": 1.0, "high": 2.0}}}, "sweep.vary.wave.hz"),
        ({"n_runs": 5, "vary": {"wave.hs": {"dist": "beta", "a": 1}}}, "sweep.vary.wave.hs"),
        ({"n_runs": 5, "vary": {"wave.hs": {"dist": "grid", "values": [1.0, 2.0]}}}, "multiple of the grid size 2"),
        ({"n_runs": 4, "vary": {"wave.hs": {"dist": "loguniform", "low": 0.0, "high": 2.0}}}, "sweep.vary.wave.hs"),
        ({"n_runs": 4, "batch": 3}, "sweep.batch: expected no such key"),
    ],
)
def test_bad_sweeps_name_the_field(sweep: dict[str, Any], needle: str) -> None:
    with pytest.raises(marine.ConfigError) as exc:
        parse_sweep(scen(**sweep))
    assert needle in str(exc.value)


def test_missing_sweep_table() -> None:
    with pytest.raises(marine.ConfigError, match=r"\[sweep\] table"):
        parse_sweep(dict(BASE))


def test_grid_cycles_and_random_draws_depend_only_on_root_and_index() -> None:
    data = scen(
        n_runs=12,
        vary={
            "wave.t1": {"dist": "grid", "values": [6.0, 8.0, 10.0]},
            "current.speed": {"dist": "grid", "low": 0.0, "high": 1.0, "n": 2},
            "wave.hs": {"dist": "uniform", "low": 1.0, "high": 3.0},
        },
    )
    sweep, root = parse_sweep(data)
    assert root == 3 and sweep.grid_size == 6
    runs = expand(sweep, root)
    grid = [(r.params["wave.t1"], r.params["current.speed"]) for r in runs]
    assert grid[:6] == [(6.0, 0.0), (6.0, 1.0), (8.0, 0.0), (8.0, 1.0), (10.0, 0.0), (10.0, 1.0)]
    assert grid[6:] == grid[:6]
    # a run re-expanded alone gives the same parameters and seed
    for i in (0, 7, 11):
        (alone,) = expand(sweep, root, [i])
        assert alone == runs[i]
    hs = np.array([r.params["wave.hs"] for r in runs])
    assert np.all((hs >= 1.0) & (hs <= 3.0)) and len(set(hs)) == 12


@given(st.integers(0, 2**32), st.integers(1, 200))
def test_uniform_draws_are_reproducible(root: int, n: int) -> None:
    data = scen(n_runs=n, vary={"wave.hs": {"dist": "uniform", "low": 1.0, "high": 2.0}})
    sweep, _ = parse_sweep(data)
    a = expand(sweep, root)
    b = expand(sweep, root, list(range(n - 1, -1, -1)))[::-1]
    assert a == b


def test_normal_truncation_and_list_choice() -> None:
    data = scen(
        n_runs=400,
        vary={
            "current.speed": {"dist": "normal", "mean": 0.5, "std": 0.2, "low": 0.0, "high": 1.0},
            "wave.spectrum": {"dist": "list", "values": ["mpm", "jonswap"]},
        },
    )
    sweep, root = parse_sweep(data)
    runs = expand(sweep, root)
    v = np.array([r.params["current.speed"] for r in runs])
    assert v.min() >= 0.0 and v.max() <= 1.0
    assert abs(v.mean() - 0.5) < 0.05
    kinds = [r.params["wave.spectrum"] for r in runs]
    assert 150 < kinds.count("mpm") < 250


def test_apply_overrides_sets_paths_without_touching_the_base() -> None:
    out = apply_overrides(BASE, {"wave.hs": 2.5, "current.speed": 0.0})
    assert out["wave"]["hs"] == 2.5 and BASE["wave"]["hs"] == 1.0
    with pytest.raises(marine.ConfigError, match="sweep.vary.wind.speed"):
        apply_overrides(BASE, {"wind.speed": 3.0})
