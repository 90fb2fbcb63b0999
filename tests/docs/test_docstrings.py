"""``help()`` on the public classes shows arguments with types and units and an example, and the
examples run (issue 19 §3.9).

Rust classes (``marine._core``) carry numpydoc text in their ``///`` comments; pyo3 gives them a
``__text_signature__`` so ``help()`` and ``inspect.signature`` show the constructor's arguments.
"""

from __future__ import annotations

import doctest
import inspect
import pydoc
import re
from typing import Any

import pytest

from marine import checks, config, results, waves
from marine.autopilot import core_config, zigzag
from marine.capability import CapabilityResult, TimeDomainResult, run_capability
from marine.metrics import pick
from marine.rolldamp import StudyConfig
from marine.rrd import DiscreteController, RollPlant, RrdController, TransferFunction, tf
from marine.sim import BasicEnvironment, Pid, SimResult
from marine.vessels import Thruster, Thrusters, Vessel3

#: Public classes a new user meets first, and whether they are Rust classes.
CLASSES: list[tuple[Any, bool]] = [
    (Vessel3, True),
    (Thruster, True),
    (Thrusters, True),
    (Pid, True),
    (BasicEnvironment, True),
    (waves.Spectrum, True),
    (waves.WaveField, True),
    (waves.WaveSeries, True),
    (SimResult, False),
    (CapabilityResult, False),
    (TimeDomainResult, False),
    (RollPlant, False),
    (TransferFunction, False),
    (RrdController, False),
    (DiscreteController, False),
]

#: Unit tokens: one at least must appear in the help text of each class.
UNITS = re.compile(r"\b(rad/s|rad|m/s|m\^2|kg|N m|N|s|deg|m)\b|, -")

ARGUMENT_SECTIONS = ("Parameters", "Constructor arguments", "Attributes")


@pytest.mark.parametrize(("cls", "rust"), CLASSES, ids=[c.__name__ for c, _ in CLASSES])
def test_help_shows_arguments_units_and_an_example(cls: Any, rust: bool) -> None:
    text = pydoc.render_doc(cls, renderer=pydoc.plaintext)
    doc = inspect.getdoc(cls) or ""
    assert any(f"{s}\n{'-' * len(s)}" in doc for s in ARGUMENT_SECTIONS), f"{cls.__name__}: no argument section"
    assert "Examples\n--------" in doc, f"{cls.__name__}: no example"
    assert UNITS.search(doc), f"{cls.__name__}: no units"
    assert cls.__name__ in text
    if rust and "Constructor arguments" in doc:
        # pyo3's text signature: help() and inspect show the constructor's argument names
        params = list(inspect.signature(cls).parameters)
        assert params, f"{cls.__name__}: no signature"
        for p in params:
            assert p in doc, f"{cls.__name__}: argument {p} is not documented"


def _examples() -> list[tuple[str, Any]]:
    objs: list[tuple[str, Any]] = [(c.__name__, c) for c, _ in CLASSES]
    objs += [
        ("Pid.from_bandwidth", Pid.from_bandwidth),
        ("Pid.pole_placement", Pid.pole_placement),
        ("WaveField.time_series", waves.WaveField.time_series),
        ("load_toml", config.load_toml),
        ("run_capability", run_capability),
        ("marine.results", results),
        ("marine.rrd.tf", tf),
        ("StudyConfig.spec", StudyConfig.spec),
        ("core_config", core_config),
        ("zigzag", zigzag),
        ("metrics.pick", pick),
        *((f"checks.{n}", getattr(checks, n)) for n in checks.__all__),
    ]
    return objs


@pytest.mark.parametrize(("name", "obj"), _examples(), ids=[n for n, _ in _examples()])
def test_docstring_examples_run(name: str, obj: Any) -> None:
    import matplotlib.pyplot as plt

    finder = doctest.DocTestFinder(recurse=False)
    tests = [t for t in finder.find(obj, name, globs={}) if t.examples]
    if not tests:
        pytest.skip(f"{name}: no examples (checked by the help test for the classes)")
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for t in tests:
        runner.run(t)
    plt.close("all")
    assert runner.failures == 0, f"{name}: {runner.failures} failing example(s)"
