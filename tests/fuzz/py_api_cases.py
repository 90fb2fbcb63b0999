"""Cases of the fuzz of marine's Python functions (tests/fuzz/test_python_api_fuzz.py).

`marine._core` is fuzzed by `api_cases`; this module covers the public functions written in
Python (`__all__` of every module of `marine` outside `_core`), where arithmetic happens in numpy
or `math` before (or instead of) the core. Targets are enumerated from the modules: a function is
fuzzed when each of its required arguments has a baseline value in `BASE` (by argument name, with
per-function overrides in `OVERRIDE`), and the modules and functions that are not (scenario
internals that take validated models, writers of files and figures) are listed in `SKIP_MODULES`
and `SKIP` with the reason.

A case is `(target, argument, k)`: the baseline call with the one argument replaced by the k-th
extreme value of its kind (`extremes`): NaN, infinities, +-1e308, -1, 0, the smallest subnormal
for numbers; negative, 0, 2^63 for integers; NaN-filled, negated, empty, one-element and 1e308
arrays; an unknown word for strings. Type-correct values only, as in `api_cases` (a wrong type
is mypy's to catch). The property: a finite result, or a `marine.MarineError` whose message names
a field (`name: ...`). A case replays with `python -m tests.fuzz.py_api_cases TARGET ARG K`.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import pkgutil
import sys
from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

# Modules never fuzzed here, with the reason.
SKIP_MODULES = {
    "marine.autopilot": "scenario kind (validated models); zigzag is a target",
    "marine.capability.report": "figures and report files of a validated result",
    "marine.capability.sweep": "scenario kind (validated models)",
    "marine.capability.timedomain": "takes a validated CapabilityScenario (scenario fuzz)",
    "marine.checks": "the argument checks themselves (tests/unit/test_checks.py)",
    "marine.cli": "the command line (test_cli_fuzz)",
    "marine.dp_runner": "scenario kind (validated models)",
    "marine.dp_study": "scenario kind (validated models)",
    "marine.fdi_runner": "scenario kind (validated models)",
    "marine.fin_rudder": "scenario kind (validated models)",
    "marine.hydro.fdi": "takes a validated vessel section (scenario fuzz)",
    "marine.hydro.runner": "scenario kind (validated models)",
    "marine.kinds": "the registry of scenario kinds",
    "marine.progress": "progress bars (no numbers)",
    "marine.results": "tables and figures of a finished result",
    "marine.runners": "scenario files (test_cli_fuzz, test_scenario_fuzz)",
    "marine.sweep.distributed": "Dask executors",
    "marine.sweep.engine": "sweep folders (test_sweep_folder_fuzz)",
    "marine.sweep.spec": "validated sweep sections (scenario fuzz)",
    "marine.sweep.store": "sweep folders (test_sweep_folder_fuzz)",
    "marine.sweep.summary": "sweep folders (test_sweep_folder_fuzz)",
    "marine.waves_runner": "scenario kind (validated models)",
}
# Functions of fuzzed modules that are not targets, with the reason.
SKIP = {
    "marine.animation.animate": "draws a figure of a finished SimResult",
    "marine.capability.model.as_scenario": "scenario files (scenario fuzz)",
    "marine.capability.model.run_capability": "scenario files (scenario fuzz)",
    "marine.config.load_toml": "scenario files (scenario fuzz)",
    "marine.config.given": "a validator's test of a model field (scenario fuzz, test_kinds round trip)",
    "marine.config.refuse_unused": "a validator's refusal of a given option (scenario fuzz, test_sim_dp_runner)",
    "marine.config.resolve_scenario": "scenario files (scenario fuzz)",
    "marine.config.validate": "scenario validation (scenario fuzz)",
    "marine.hydro.vessel.load_hydro": "BEM files (test_hydro_file_fuzz)",
    "marine.hydro.vessel.write_import_report": "BEM files (test_hydro_file_fuzz)",
    "marine.naval.seaway_run": "a 1000 s seaway by default; its core is fuzzed by api_cases",
    "marine.rolldamp.run_study": "the thesis' Ch. 3 study (minutes)",
    "marine.rolldamp.summarise": "the rows of a finished study",
    "marine.rrd.optimise.optimise_rrd": "scipy optimisation of a design (minutes)",
    "marine.rrd.plots.plot_bounds_vs_w1": "figure",
    "marine.rrd.plots.plot_sensitivities": "figure",
    "marine.capability.consequence.consequence_alarm": "a validated capability vessel and a finished trajectory",
    **{
        f"marine.capability.model.{n}": "takes a validated CapabilityScenario (scenario fuzz)"
        for n in (
            "build_problem",
            "current_vessel",
            "drift_coefficients",
            "imported_data",
            "imported_drift",
            "load_tables",
            "loads_note",
            "relation_of",
            "wind_model",
        )
    },  # fmt: skip
    "marine.config.check_steps": "a pydantic validator's helper (ValueError inside validation)",
    "marine.errors.describe_os_error": "formats an OSError (test_cli, test_sim's writer test)",
    "marine.errors.file_errors": "a context manager around file writes (test_sim, test_hydro_readers)",
    "marine.config.format_validation_error": "formats a pydantic ValidationError",
    "marine.fdi.campaign_summary": "the table of a finished campaign",
    "marine.fdi.design_dict": "a design object to a dict",
    "marine.fdi.design_of": "design dicts (validated by the core; api_cases fuzzes fdi_campaign)",
    "marine.fdi.spec_dict": "a validated CampaignSpec to a dict",
    "marine.fdi.design_fdi_chain": "fault-free series of a finished run; its core design is fuzzed by api_cases",
    **{
        f"marine.hydro.vessel.{n}": "a HydroData read from a BEM file (test_hydro_file_fuzz)"
        for n in ("horizontal_vessel", "hydro_path", "mean_drift_load", "natural_periods")
    },
    "marine.metrics.dp_metrics": "the channels of a finished run",
    "marine.metrics.pick": "the metric values of a finished run",
    "marine.rolldamp.run_case": "a validated StudyConfig",
    "marine.rrd.evaluate.roll_reduction": "two finished runs (marine.metrics.roll_reduction is a target)",
    "marine.rrd.evaluation.roll_reduction_linear": "a sensitivity given as a Python callable",
    "marine.rrd.imc.analyse_loop": "a designed RrdController",
    "marine.rrd.tf.as_transfer_function": "LTI objects (python-control interop, test_rrd_lti_interop)",
    "marine.rrd.tf.closed_loop_poles": "LTI objects (python-control interop, test_rrd_lti_interop)",
    "marine.sim.simulate": "model objects; its core (marine._core.sim) is fuzzed by api_cases",
    "marine.sim.simulate_batch": "model objects; its core (marine._core.sim) is fuzzed by api_cases",
    "marine.waves.wave_field_from_config": "a validated WaveSection (scenario fuzz)",
    "marine.waves.spectrum_from_config": "a validated WaveSection (scenario fuzz)",
}

W = np.linspace(0.2, 2.0, 20)

# Baseline values by argument name (factories: a fresh object per call).
BASE: dict[str, Callable[[], Any]] = {
    "omega": lambda: W.copy(),
    "s_elev": lambda: np.exp(-((W - 0.8) ** 2)),
    "amp": lambda: np.full(20, 0.1),
    "eps": lambda: np.linspace(0.0, 3.0, 20),
    "u": lambda: 5.0,
    "v": lambda: 0.5,
    "chi": lambda: 0.5,
    "hs": lambda: 2.0,
    "tp": lambda: 8.0,
    "t1": lambda: 7.5,
    "w0": lambda: 0.6,
    "zeta": lambda: 0.1,
    "h": lambda: 0.05,
    "n": lambda: 50,
    "dt": lambda: 0.1,
    "psi": lambda: 0.3,
    "phi": lambda: 0.1,
    "theta": lambda: 0.05,
    "seed": lambda: 1,
    "omega_e": lambda: 0.7,
    "direction_from_deg": lambda: 30.0,
    "direction_from": lambda: 0.5,
    "u10": lambda: 10.0,
    "speed": lambda: 5.0,
    "angle": lambda: np.array([0.4, 4.0, -7.0]),
    "a": lambda: np.array([1.0, 2.0, 3.0]),
    "eta": lambda: np.array([1.0, 2.0, 3.0, 0.1, 0.05, 0.3]),
    "A": lambda: np.array([[0.0, 1.0], [-1.0, -0.5]]),
    "B": lambda: np.array([[0.0], [1.0]]),
    "Qc": lambda: np.diag([0.0, 0.1]),
    "Q": lambda: np.diag([0.0, 0.1]),
    "x0": lambda: np.array([1.0, 0.0]),
    "n_steps": lambda: 20,
    "q_b": lambda: np.array([0.1, 0.1, 0.01]),
    "t_b": lambda: np.array([100.0, 100.0, 100.0]),
    "b0": lambda: np.zeros(3),
    "v_c": lambda: 0.5,
    "beta_c": lambda: 0.3,
    "nu": lambda: np.array([1.0, 0.2, 0.01]),
    "v_w": lambda: 10.0,
    "beta_w": lambda: 2.0,
    "speed_sigma": lambda: 0.05,
    "direction": lambda: 0.5,
    "direction_sigma": lambda: 0.05,
    "time_constant": lambda: 100.0,
    "lam": lambda: np.array([0.1, 0.1, 0.1]),
    "sigma_w": lambda: np.array([0.5, 0.5, 0.05]),
    "controlled": lambda: np.sin(np.linspace(0.0, 20.0, 200)) * 0.5,
    "uncontrolled": lambda: np.sin(np.linspace(0.0, 20.0, 200)),
    "x": lambda: np.sin(np.linspace(0.0, 20.0, 200)),
    "t": lambda: np.linspace(0.0, 20.0, 200),
    "e": lambda: np.cos(np.linspace(0.0, 20.0, 200)),
    "north": lambda: np.linspace(0.0, 1.0, 50),
    "east": lambda: np.linspace(0.0, -1.0, 50),
    "north_ref": lambda: np.zeros(50),
    "east_ref": lambda: np.zeros(50),
    "M": lambda: np.diag([6.0e6, 8.0e6, 3.0e9]),
    "D": lambda: np.diag([5.0e4, 2.0e5, 5.0e7]),
    "w_n": lambda: np.array([0.1, 0.1, 0.1]),
    "eta_d": lambda: np.zeros(3),
    "eta_d_dot": lambda: np.zeros(3),
    "k_p": lambda: np.array([0.1, 0.1, 0.1]),
    "p": lambda: 0.99,
    "dof": lambda: 3,
    "q": lambda: 0.5,
    "w": lambda: np.linspace(0.1, 3.0, 30),
    "mag": lambda: np.full(30, 1.2),
    "w1": lambda: 0.8,
    "w2": lambda: 1.4,
    "ws": lambda: 1.1,
    "wa": lambda: 0.8,
    "wb": lambda: 1.4,
    "M1": lambda: 0.5,
    "M3": lambda: 2.0,
    "delta_deg": lambda: 10.0,
    "psi_switch_deg": lambda: 10.0,
    "rows": lambda: 100,
    "frames": lambda: 10,
    "points": lambda: np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]),
    "length": lambda: 80.0,
    "mass": lambda: 3.2e5,
    "cog": lambda: [0.0, 0.0, 0.0],
    "radii_of_gyration": lambda: [3.0, 6.0, 6.0],
    "fault_free": lambda: np.random.default_rng(1).standard_normal(400),
    "arl0": lambda: 1.0e4,
    "alm": lambda: np.array([True, False, False, True, False, False]),
    "thruster": lambda: 2,
    "fraction": lambda: 0.5,
    "speeds": lambda: np.array([4.0, 8.0, 12.0]),
    "z_r": lambda: np.array([2.0, 3.0]),
    "response": lambda: np.array([1.0 + 1.0j, 0.5j, 2.0]),
    "l_x": lambda: np.array([30.0, -30.0]),
    "l_y": lambda: np.array([5.0, -5.0]),
    "thrust": lambda: np.array([1.0e5, 2.0e5]),
    "alpha": lambda: np.array([0.1, -0.2]),
    "rating": lambda: np.array([3.0e5, 3.0e5]),
    "scale": lambda: 1.0e-4,
    "ship_type": lambda: "offshore_supply_vessel",
}


def _spectrum() -> Any:
    from marine import waves

    return waves.spectrum("jonswap", 2.0, tp=8.0)


def _field() -> Any:
    from marine import waves

    return waves.wave_field(_spectrum(), n_components=20, seed=3)


def _rao() -> Any:
    from marine import waves

    w = np.linspace(0.1, 3.0, 12)
    heading = np.linspace(0.0, 2.0 * np.pi, 9, endpoint=False)
    amp = np.ones((12, 9, 3))
    return waves.rao_table(w, heading, amp, np.zeros((12, 9, 3)))


def _drift() -> Any:
    from marine import waves

    w = np.linspace(0.1, 3.0, 12)
    heading = np.linspace(0.0, 2.0 * np.pi, 9, endpoint=False)
    return waves.drift_table(w, heading, np.ones((12, 9, 3)))


def _plant() -> Any:
    from marine.rrd.plant import plant_from_naval

    return plant_from_naval(7.7)


def _sdes() -> Any:
    from marine.rrd.imc import DesiredSensitivity

    return DesiredSensitivity(ws=1.1, zeta_s=0.1, zeta_d=0.5)


def _roll() -> Any:
    from marine.seakeeping import LinearRoll

    return LinearRoll(2.0e7, 2.0e6, 2.0e7)


BASE.update(
    plant=_plant,
    sdes=_sdes,
    x=lambda: np.array([1.0, 0.18, 0.0, 1.0]),
    q1=lambda: 0.18,
    master=lambda: 1,
    index=lambda: 2,
    model=_roll,
)

# Per-function baselines (argument -> factory), over BASE.
OVERRIDE: dict[str, dict[str, Callable[[], Any]]] = {
    "marine.waves.wave_field": {"spec": _spectrum},
    "marine.waves.encounter_spectrum": {"spec": _spectrum},
    "marine.waves.first_order_response": {"table": _rao, "field": _field},
    "marine.waves.first_order_derivative": {"table": _rao, "field": _field},
    "marine.waves.slowly_varying_drift": {"table": _drift, "field": _field},
    "marine.waves.mean_drift": {"table": _drift, "field": _field},
    "marine.waves.rao_table": {
        "heading": lambda: np.linspace(0.0, 2.0 * np.pi, 9, endpoint=False),
        "amplitude": lambda: np.ones((20, 9, 3)),
        "phase": lambda: np.zeros((20, 9, 3)),
    },
    "marine.waves.drift_table": {
        "heading": lambda: np.linspace(0.0, 2.0 * np.pi, 9, endpoint=False),
        "coefficient": lambda: np.ones((20, 9, 3)),
    },
    "marine.waves.spectrum": {"kind": lambda: "jonswap", "hs": lambda: 2.0, "tp": lambda: 8.0},
    "marine.environment.gust_spectrum": {"kind": lambda: "harris"},
    "marine.environment.gusting_wind": {
        "kind": lambda: "harris",
        "omega_min": lambda: 0.01,
        "omega_max": lambda: 1.0,
        "n": lambda: 30,
    },
    "marine.environment.wf_stationary_variance": {"w0": lambda: 0.8, "lam": lambda: 0.1, "sigma_w": lambda: 0.5},
    "marine.environment.wave_frequency_motion": {"w0": lambda: np.array([0.8, 0.8, 0.8])},
    "marine.environment.relative_velocity": {"nu": lambda: np.array([1.0, 0.2, 0.01])},
    "marine.fdi.design_cusum": {"nu": lambda: 1.0},
    "marine.fdi.isolate_directional": {
        "t_bar": lambda: np.array(
            [[1.0, 0.0, 1.0, 0.0, 0.7, 0.7], [0.0, 1.0, 0.0, 1.0, 0.7, -0.7], [30.0, -5.0, -30.0, 5.0, 0.0, 10.0]]
        ),
        "r": lambda: np.array([1.0, 0.0, 30.0]),
    },
    "marine.fdi.isolate_table": {"alm": lambda: np.array([True, False, False, True, False])},
    "marine.dp.control.velocity_reference": {"eta": lambda: np.array([1.0, 2.0, 0.3])},
    "marine.rolldamp.zero_output_simulation": {"x0": lambda: np.array([0.5, 0.0, 0.0, 0.0, 0.0]), "n": lambda: 100},
    "marine.rrd.imc.min_zeta_d": {"M1": lambda: 0.5, "M3": lambda: 0.2},
    "marine.rrd.limits.assess_specification": {"M1": lambda: 0.5, "M3": lambda: 0.2},
    "marine.rrd.limits.triangle_bound": {"M1": lambda: 0.5, "M3": lambda: 0.2},
    "marine.naval.rudder_roll_tf": {"z_r": lambda: 2.97},
    "marine.rolldamp.roll_spectral_rms": {"w0": lambda: 0.957, "zeta": lambda: 0.122, "n": lambda: 2001},
    "marine.seakeeping.roll_time_series": {"chi": lambda: np.array([0.5]), "u": lambda: np.array([5.0])},
    "marine.dp.ekf.q_d_thesis_series": {"Q": lambda: np.diag([0.0, 0.1])},
    "marine.animation.place": {"north": lambda: 1.0, "east": lambda: 2.0},
    "marine.animation.thrust_arrows": {"north": lambda: 1.0, "east": lambda: 2.0},
    "marine.animation.hull_outline": {"length": lambda: 80.0},
    "marine.metrics.ise": {"e": lambda: np.cos(np.linspace(0.0, 20.0, 200))},
    "marine.rrd.limits.band_m2_bound": {"q": lambda: 0.5},
    "marine.rrd.limits.poisson_kernel": {"q": lambda: 0.5},
    "marine.capability.model.pm_peak_period": {"hs": lambda: 2.0},
    "marine.config.per_dof": {"name": lambda: "zeta", "value": lambda: 0.9},
    "marine.vessels.thrusters_for": {"vessel": lambda: "supply"},
    "marine.rrd.imc.loop_gain": {"w": lambda: np.linspace(0.1, 3.0, 30)},
}


def _controller() -> Any:
    from marine.rrd.imc import imc_controller

    return imc_controller(_plant(), _sdes())


def _tf() -> Any:
    from marine.rrd.tf import TransferFunction

    return TransferFunction(np.array([1.0, 0.5]), np.array([1.0, 2.0, 1.0]))


def _discrete() -> Any:
    from marine.rrd.discrete import DiscreteController

    return DiscreteController.from_transfer_function(_tf(), 0.1)


# Python classes whose constructor, class methods and methods are targets too
# (``module.Class``, ``module.Class.method``), with a factory of an instance for the methods.
CLASSES: dict[str, Callable[[], Any]] = {
    "marine.rrd.plant.RollPlant": _plant,
    "marine.rrd.imc.DesiredSensitivity": _sdes,
    "marine.rrd.imc.RrdController": _controller,
    "marine.rrd.tf.TransferFunction": _tf,
    "marine.rrd.discrete.DiscreteController": _discrete,
    "marine.rrd.optimise.OptSettings": lambda: None,  # fields only
}
BASE.update(
    k_roll=lambda: 0.14,
    q2=lambda: 0.33,
    p1=lambda: 0.42,
    p2=lambda: 0.04,
    w_phi=lambda: 1.14,
    zeta_phi=lambda: 0.094,
    zeta_s=lambda: 0.1,
    zeta_d=lambda: 0.5,
    poles=lambda: np.array([-0.4, -0.04, -0.1 + 1.1j, -0.1 - 1.1j]),
    c_phi=_tf,
    num=lambda: np.array([1.0, 0.5]),
    den=lambda: np.array([1.0, 2.0, 1.0]),
    tf=_tf,
    ts=lambda: 0.1,
    ctrl=_controller,
    y=lambda: 0.1,
    s=lambda: 1j * np.linspace(0.1, 3.0, 30),
    C=lambda: np.array([[1.0, 0.0]]),
)
OVERRIDE.update(
    {
        "marine.rrd.discrete.DiscreteController": {"D": lambda: np.array([[0.0]])},
        "marine.rrd.imc.DesiredSensitivity.from_spec": {"M1": lambda: 0.5, "M3": lambda: 0.2},
        "marine.rrd.discrete.DiscreteController.run": {"y": lambda: np.sin(np.linspace(0.0, 5.0, 50))},
    }
)


def _class_members(path: str) -> dict[str, Callable[..., Any]]:
    """``path`` (the constructor) and ``path.name`` of each public class method and method."""
    mn, cls_name = path.rsplit(".", 1)
    cls = getattr(importlib.import_module(mn), cls_name)
    out: dict[str, Callable[..., Any]] = {path: cls}
    for name, v in vars(cls).items():
        if name.startswith("_") or name in ("to_control", "to_scipy", "to_state_space", "describe"):
            continue  # the conversions are tested by test_rrd_lti_interop
        if isinstance(v, classmethod):
            out[f"{path}.{name}"] = getattr(cls, name)
        elif inspect.isfunction(v):
            out[f"{path}.{name}"] = v
    return out


@cache
def callables() -> dict[str, Callable[..., Any]]:
    """The functions of :func:`functions` and the members of :data:`CLASSES`."""
    out = dict(functions())
    for path in CLASSES:
        out.update(_class_members(path))
    return out


def _signature(target: str) -> list[inspect.Parameter]:
    params = list(inspect.signature(callables()[target]).parameters.values())
    if target.rsplit(".", 1)[0] in CLASSES and params and params[0].name == "self":
        params = params[1:]
    return params


def _public_modules() -> list[str]:
    import marine

    names = ["marine"]
    names += [m.name for m in pkgutil.walk_packages(marine.__path__, "marine.")]
    return [n for n in names if "._core" not in n and not n.startswith("marine.reproduce")]


@cache
def functions() -> dict[str, Callable[..., Any]]:
    """Every public function written in Python: ``module.name`` -> function (not classes)."""
    out: dict[str, Callable[..., Any]] = {}
    for mn in _public_modules():
        mod = importlib.import_module(mn)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name, None)
            if inspect.isfunction(obj) and obj.__module__ == mn:
                out[f"{mn}.{name}"] = obj
    return out


def baseline_factories(target: str) -> dict[str, Callable[[], Any]] | None:
    """The argument factories of a target's baseline call (None when an argument has none)."""
    over = OVERRIDE.get(target, {})
    args: dict[str, Callable[[], Any]] = {}
    for p in _signature(target):
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        if p.name in over:
            args[p.name] = over[p.name]
        elif p.default is not inspect.Parameter.empty:
            continue
        elif p.name in BASE:
            args[p.name] = BASE[p.name]
        else:
            return None
    return args


@cache
def targets() -> list[str]:
    """The fuzzed functions: every public one with a baseline, outside the skipped ones."""
    funcs = [t for t in functions() if t.rsplit(".", 1)[0] not in SKIP_MODULES and t not in SKIP]
    members = [t for path in CLASSES for t in _class_members(path)]
    return sorted(t for t in funcs + members if baseline_factories(t) is not None)


def fuzzed_arguments(target: str) -> list[str]:
    """The arguments a case may replace: the baseline's and the defaulted numbers and strings."""
    names = list(baseline_factories(target) or {})
    for p in _signature(target):
        d = p.default
        number_tuple = isinstance(d, tuple) and d and all(isinstance(v, float) for v in d)
        if p.name not in names and not isinstance(d, bool) and (isinstance(d, int | float | str) or number_tuple):
            names.append(p.name)
    return names


def extremes(value: Any) -> list[Any]:
    """Extreme, type-correct replacements of one argument value."""
    if isinstance(value, bool) or value is None:
        return []
    if isinstance(value, int):
        return [-1, 0, 2**63, 10**12]
    if isinstance(value, float):
        return [math.nan, math.inf, -math.inf, 1e308, -1e308, -1.0, 0.0, 5e-324]
    if isinstance(value, str):
        return ["no_such_choice", ""]
    if isinstance(value, list):
        return [[math.nan] * len(value), [-1.0] * len(value), [], [1e308] * len(value)]
    if isinstance(value, tuple) and value and all(isinstance(v, float) for v in value):
        n = len(value)
        return [(math.nan,) * n, (-1.0,) * n, value[::-1], (1e308,) * n, (0.0,) * n]
    if isinstance(value, np.ndarray) and value.dtype.kind in "fc":
        return [value * np.nan, -value, value[:0], value[:1], np.full_like(value, 1e308), value[..., None]]
    if isinstance(value, np.ndarray) and value.dtype.kind == "b":
        return [value[:0], np.ones_like(value), value[:1]]
    return []


def _defaults(target: str) -> dict[str, Any]:
    return {p.name: p.default for p in _signature(target) if p.default is not p.empty}


def cases() -> list[tuple[str, str, int]]:
    """Every ``(target, argument, k)``."""
    out = []
    for t in targets():
        base = {**_defaults(t), **{k: f() for k, f in (baseline_factories(t) or {}).items()}}
        for name in fuzzed_arguments(t):
            out += [(t, name, k) for k in range(len(extremes(base[name])))]
    return out


def build(target: str, arg: str | None, k: int) -> tuple[Callable[..., Any], dict[str, Any]]:
    """The function and keyword arguments of one case (``arg`` None: the baseline call)."""
    fn = callables()[target]
    owner = target.rsplit(".", 1)[0]
    if owner in CLASSES and inspect.isfunction(fn):
        fn = getattr(CLASSES[owner](), target.rsplit(".", 1)[1])  # bound to a fresh instance
    kwargs = {name: f() for name, f in (baseline_factories(target) or {}).items()}
    if arg is not None:
        value = kwargs[arg] if arg in kwargs else _defaults(target)[arg]
        kwargs[arg] = extremes(value)[k]
    return fn, kwargs


def invoke(target: str, arg: str | None, k: int) -> Any:
    """Call one case (in the isolated worker)."""
    import warnings

    fn, kwargs = build(target, arg, k)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy overflow or invalid-value warning is a finding
        return fn(**kwargs)


def non_finite(x: Any, path: str = "result", depth: int = 0) -> str | None:
    """Path of the first non-finite number in a result (None if all are finite)."""
    if depth > 4:
        return None
    if isinstance(x, bool | int | str) or x is None:
        return None
    if isinstance(x, float | complex | np.floating | np.complexfloating):
        return None if np.isfinite(x) else path
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc" and not np.all(np.isfinite(x)):
            return f"{path}[{tuple(int(i) for i in np.argwhere(~np.isfinite(x))[0])}]"
        return None
    if isinstance(x, list | tuple):
        for i, v in enumerate(x):
            hit = non_finite(v, f"{path}[{i}]", depth + 1)
            if hit:
                return hit
        return None
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        for f in dataclasses.fields(x):
            hit = non_finite(getattr(x, f.name), f"{path}.{f.name}", depth + 1)
            if hit:
                return hit
    return None


if __name__ == "__main__":  # replay: python -m tests.fuzz.py_api_cases TARGET ARG K
    target, arg, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    print(repr(invoke(target, arg, k)))
