"""Case generation and checking for the `marine._core` API fuzz (tests/fuzz/test_api_fuzz.py).

Every public callable of `marine._core` (module functions, static constructors, instance methods)
and of its submodules (`marine._core.alloc`, ...) is enumerated from the modules themselves; argument
kinds come from the hand-written stubs `_core/*.pyi`, so a new function is fuzzed as soon as it
has a stub. Targets are named by their bare name (`QpAllocator.step`, `t_matrix`): the names are
unique across the submodules (`flat_core` checks it). A case is `(target, seed)`:
the worker rebuilds the arguments from the seed (nothing but two strings and an int crosses the
process boundary), so a failing case replays with `python -m tests.fuzz.api_cases TARGET SEED`.

A case starts from a plausible baseline call (values by argument name, a few per-function
overrides) and replaces one to three arguments by extreme, type-correct values. The property
(`run_case`): the call returns finite numbers, or raises a `marine.MarineError` whose message
names a field; anything else (another exception type, a panic, a non-finite float in the
result) is reported. Aborts and hangs are caught by the isolating harness around `run_case`.
"""

from __future__ import annotations

import ast
import inspect
import math
import random
import sys
import types
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, cast

import numpy as np

STUBS = Path(__file__).resolve().parents[2] / "python" / "marine" / "_core"


@cache
def flat_core() -> types.SimpleNamespace:
    """Every public name of `marine._core` and of its submodules, by bare name.

    Raises if two submodules export the same name (a target would be ambiguous).
    """
    from marine import _core

    out: dict[str, Any] = {}
    where: dict[str, str] = {}
    for mod_name, mod in [("", _core)] + [
        (n, m) for n, m in vars(_core).items() if isinstance(m, types.ModuleType) and not n.startswith("_")
    ]:
        for name, obj in vars(mod).items():
            if name.startswith("_") or isinstance(obj, types.ModuleType):
                continue
            if name in out and out[name] is not obj:
                raise RuntimeError(f"marine._core: {name!r} is in both {where[name]!r} and {mod_name!r}")
            out[name] = obj
            where[name] = mod_name
    return types.SimpleNamespace(**out)


# Callables never fuzzed, with the reason.
SKIP = {
    # full-length studies (minutes per call at their defaults): covered by the scenario tests
    "run_cs3_case",
    "run_fullscale_case",
    "fdi_campaign",
    "fdi_campaign_design",
    "fdi_campaign_run",
    "fin_rudder_study",
    "fin_rudder_batch",
    "fin_rudder_run",
    "rrd_evaluate",
    "TimeDomainProblem.footprints",
    "TimeDomainProblem.limit",
    "NavalVessel.open_loop_run",
    # builds a vessel, thrusters, controller and a wave/wind/current model per call (seconds);
    # its sizes (components, seeds, steps) are capped in the core and tested in test_capability_timedomain
    "TimeDomainProblem.__new__",
    "TimeDomainProblem.intensities",
    # draws a matplotlib figure; covered by tests/unit/test_results_api.py
    "WaveSeries.plot",
    # frozen results with fields only (no constructor, no method): made by the runs that return them
    "AutopilotMetrics",
    "AutopilotRun",
    "FinRudderMetrics",
    "DpRunMetrics",
    "DpJobRun",
    "FinRudderRun",
    "AllocResult",
    "AllocRun",
    "FixedQpResult",
    "FixedQpRun",
    "SolveStatus",
    "FallbackUse",
    "ThrusterConfig",
    "CusumStep",
    "CusumRun",
    "StructuralReport",
    "FdiRun",
    "ReconfigAllocation",
    "PidGains",
    "DtvscGains",
    "ReferenceState",
    "CapabilityBalance",
    "CapabilityPolar",
    "ConsequenceSeries",
    "Footprint",
    "TdLimit",
    "TdIntensities",
    "ThrustersRun",
    "DtvscStep",
    "UpdateReport",
    "EkfRun",
    "ZigZag",
    "NavalSeawayRun",
    "FinRudderSeries",
    "RollDampAnalysis",
    "FinRudderSetup",
    "FinRudderStudy",
    "CampaignTable",
    "CampaignOutcome",
    "RrdRun",
    "CumminsRun",
    "PairFit",
    "NavalParams",
    "OscillatoryMode",
    "ReducedStateSpace",
    "DiscreteMatrices",
    "WmoSeaState",
    "EncounterSpectrum",
    "WaveSample",
    "FetchSea",
    "MpmCoefficients",
    "RaoValue",
    "TorsethaugenPart",
    "RelativeWind",
    "BlendermannParams",
    "GustingWind",
    "RelativeVelocity",
    "RollSpectrum",
    "RollRms",
    "Nomoto",
    "PidHeadingGains",
}

INTS = [0, -1, 1, 2**31, 2**32 + 1, 2**53, 2**63, 2**64, -(2**63) - 1, 2**100]
FLOATS = [0.0, -0.0, -1.0, 1e-300, -1e-300, 5e-324, 1e300, -1e300, math.nan, math.inf, -math.inf, 1e15]


# ------------------------------------------------------------------ signatures from the stubs
@cache
def stub_signatures() -> dict[str, list[tuple[str, str, bool]]]:
    """`qualname -> [(arg, annotation source, has default)]` for every stubbed callable."""
    out: dict[str, list[tuple[str, str, bool]]] = {}

    def args_of(fn: ast.FunctionDef, skip_first: bool) -> list[tuple[str, str, bool]]:
        a = fn.args
        pos = a.posonlyargs + a.args
        if skip_first:
            pos = pos[1:]
        n_def = len(a.defaults)
        res = [
            (p.arg, ast.unparse(p.annotation) if p.annotation else "Any", i >= len(pos) - n_def)
            for i, p in enumerate(pos)
        ]
        res += [
            (p.arg, ast.unparse(p.annotation) if p.annotation else "Any", d is not None)
            for p, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)
        ]
        return res

    body = [node for f in sorted(STUBS.glob("*.pyi")) for node in ast.parse(f.read_text()).body]
    for node in body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = args_of(node, False)
        elif isinstance(node, ast.ClassDef):
            for f in node.body:
                if not isinstance(f, ast.FunctionDef):
                    continue
                decos = {ast.unparse(d) for d in f.decorator_list}
                if "property" in decos or (f.name.startswith("__") and f.name not in ("__new__", "__len__")):
                    continue
                static = "staticmethod" in decos
                out[f"{node.name}.{f.name}"] = args_of(f, not static)
    return out


def targets() -> list[str]:
    """Every public callable of `marine._core` (found on the modules, kinds from the stubs)."""
    found: list[str] = []
    for name, obj in vars(flat_core()).items():
        if inspect.isclass(obj) and obj.__module__.startswith("marine"):
            found.append(f"{name}.__new__")
            for m in dir(obj):
                if m.startswith("_"):
                    continue
                attr = inspect.getattr_static(obj, m)
                if callable(attr) or isinstance(attr, staticmethod):
                    found.append(f"{name}.{m}")
        elif callable(obj):
            found.append(name)
    stubs = stub_signatures()
    # a class without a constructor (built by a static method) has no `__new__` stub
    return sorted(t for t in found if t not in SKIP and (t in stubs or not t.endswith(".__new__")))


# ------------------------------------------------------------------ baseline values by name
M3 = np.array([[25.8, 0.0, 0.0], [0.0, 33.8, 1.0], [0.0, 1.0, 2.76]])
D3 = np.array([[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]])
OMEGA = np.linspace(0.3, 2.0, 12)

ARRAY_BY_NAME: dict[str, Callable[[], Any]] = {
    "M": lambda: M3.copy(),
    "D": lambda: D3.copy(),
    "A": lambda: -np.eye(2),
    "B": lambda: np.ones((2, 1)),
    "C": lambda: np.ones((1, 2)),
    "Qc": lambda: np.eye(2),
    "Q": lambda: np.eye(2),
    "mat": lambda: M3.copy(),
    "t_bar": lambda: np.eye(3),
    "T": lambda: np.eye(3),
    "p0": lambda: np.eye(15),
    "x0": lambda: np.zeros(15),
    "omega": lambda: OMEGA.copy(),
    "s_omega": lambda: np.exp(-((OMEGA - 1.0) ** 2)),
    "s_elev": lambda: np.exp(-((OMEGA - 1.0) ** 2)),
    "amp": lambda: np.full(12, 0.1),
    "amplitude": lambda: np.full(12, 0.1),
    "eps": lambda: np.linspace(0.0, 3.0, 12),
    "phase": lambda: np.linspace(0.0, 3.0, 12),
    "beta": lambda: np.zeros(12),
    "t": lambda: np.linspace(0.0, 10.0, 21),
    "x": lambda: np.zeros(6),
    "y": lambda: np.zeros(3),
    "samples": lambda: np.sin(np.arange(50.0)),
    "signature": lambda: np.eye(3),
    "setpoints": lambda: np.array([[0.0, 0.0, 0.0, 0.0]]),
    "tau": lambda: np.array([1e3, 0.0, 0.0]),
    "available": lambda: np.ones((5, 3), dtype=bool),
    "cmd": lambda: np.zeros(20),
    "gz_phi": lambda: np.array([0.0, 0.2, 0.5]),
    "gz": lambda: np.array([0.0, 0.2, 0.4]),
    "psa": lambda: np.ones(3),
    "leu": lambda: np.ones(3),
    "heading": lambda: np.linspace(0.0, 5.0, 6),
    "coefficient": lambda: np.ones((1, 12, 6)),
    "r": lambda: np.array([0.01, 0.01, 1e-4]),
}
LEN6 = {"lx", "ly", "l_x", "l_y", "f_max", "alpha", "u_min", "u_max", "alpha_cmd", "f_cmd", "rate_max", "w_thrust"}
FLOAT_BY_NAME = {"h": 0.1, "dt": 0.1, "ts": 0.1, "control_dt": 0.1, "duration": 10.0, "hs": 2.0, "tp": 9.0}
INT_BY_NAME = {"n": 8, "n_steps": 8, "n_components": 16, "n_directions": 1, "threads": 1, "window": 5, "seed": 1}


# Per-target overrides of the baseline.
def _dp_job() -> Any:
    c = flat_core()

    return c.DpJob(
        c.Vessel3.builtin("supply"), c.Thrusters.supply_table_4_1(0.0, 0.0),
        c.Pid([1e5, 1e5, 1e7], [1e2, 1e2, 1e4], [1e6, 1e6, 1e8]), c.BasicEnvironment(),
        np.array([[0.0, 0.0, 0.0, 0.0]]), dt=0.1, control_dt=0.1, duration=5.0,
    )  # fmt: skip


def _pid_spec() -> Any:
    """A Pid without a sample time: the controller of `simulate` at whatever control_dt is drawn."""
    c = flat_core()

    return c.Pid([1e5, 1e5, 1e7], [1e2, 1e2, 1e4], [1e6, 1e6, 1e8])


def _azimuth() -> Any:
    c = flat_core()

    return c.Thruster("az", "azimuth", -30.0, 0.0, 0.0, 2e5, 1.0, alpha_rate_max=0.2)


THRUSTER_LISTS: dict[str, Callable[[], Any]] = {
    "names": lambda: ["a", "b", "c"],
    "kinds": lambda: ["tunnel", "tunnel", "azimuth"],
    "l_x": lambda: [30.0, -30.0, -30.0],
    "l_y": lambda: [0.0, 0.0, 0.0],
    "x": lambda: [30.0, -30.0, -30.0],
    "y": lambda: [0.0, 0.0, 0.0],
    "f_min": lambda: [-1e5, -1e5, 0.0],
    "f_max": lambda: [1e5, 1e5, 2e5],
    "time_constant": lambda: [1.0, 1.0, 1.0],
    "alpha0": lambda: [math.pi / 2, math.pi / 2, 0.0],
    "alpha": lambda: [math.pi / 2, math.pi / 2, 0.0],
    "alpha_min": lambda: [math.pi / 2, math.pi / 2, -math.pi],
    "alpha_max": lambda: [math.pi / 2, math.pi / 2, math.pi],
    "alpha_rate_max": lambda: [0.0, 0.0, 0.2],
    "forbidden": lambda: [[], [], []],
    "reduced": lambda: [[], [], []],
    "relation": lambda: ([0.0, 10.0], [0.0, 20.0], [0.0, 4.0], [0.0, 1.0]),
}

OVERRIDES: dict[str, dict[str, Callable[[], Any]]] = {
    "Thrusters.from_lists": THRUSTER_LISTS,
    "Thrusters.__new__": {"thrusters": lambda: [instance_factories()["Thruster"](), _azimuth()]},
    "Thruster.__new__": {"name": lambda: "bow", "kind": lambda: "tunnel", "f_min": lambda: -1e5, "f_max": lambda: 1e5},
    "CapabilityProblem.__new__": THRUSTER_LISTS,
    "simulate_dp_batch": {"jobs": lambda: [_dp_job(), _dp_job()]},
    "WindLoadModel.blendermann": {"params": lambda: (0.55, 0.9, 0.4, 0.14, 1.0)},
    "TimeDomainProblem.__new__": {
        "vessel": lambda: "supply",
        "thrusters": lambda: [("a", "tunnel", 30.0, 0.0, -1e5, 1e5, math.pi / 2, 1.0, 0.0)],
        "relation": THRUSTER_LISTS["relation"],
        "tp": lambda: [5.0, 9.0],
    },
    "linear": {"x0": lambda: np.ones(2)},
    "Ekf.__new__": {"t_bar": lambda: np.eye(3)},
    "FdiChain.__new__": {"t_bar": lambda: np.ones((3, 6)), "lam": lambda: np.ones(3), "a": lambda: 0.5},
}


def hydro_arrays() -> dict[str, Any]:
    """A small consistent 6-DOF database (issue 18): per DOF the radiation kernel
    ``K(s) = c s / (s^2 + 2 zeta w0 s + w0^2)`` (``K(0) = 0``, relative degree 1, passive), so
    ``B = Re K(jw)`` and ``A = A(inf) + Im K(jw) / w``; restoring in heave, roll and pitch."""
    w = np.linspace(0.1, 4.0, 16)
    heading = np.array([0.0, math.pi / 2, math.pi, 1.5 * math.pi])
    m = np.array([3e5, 3e5, 3e5, 2e6, 1e7, 1e7])
    c = 0.5 * m
    k = c[None, :] * 1j * w[:, None] / (-(w[:, None] ** 2) + 1j * w[:, None] + 1.0)  # w0 = 1, zeta = 0.5
    a_inf = np.diag(0.3 * m)
    added = np.zeros((w.size, 6, 6))
    damp = np.zeros((w.size, 6, 6))
    for i in range(6):
        added[:, i, i] = a_inf[i, i] + k[:, i].imag / w
        damp[:, i, i] = k[:, i].real
    ex = np.ones((w.size, heading.size, 6)) * 1e4 * np.exp(-0.5 * w)[:, None, None]
    return {
        "omega": w,
        "heading": heading,
        "added_mass": added,
        "damping": damp,
        "added_mass_inf": a_inf,
        "hydrostatic": np.diag([0.0, 0.0, 1.6e6, 4e6, 2e7, 0.0]),
        "m_rb": np.diag(m),
        "excitation_re": ex,
        "excitation_im": 0.5 * ex,
        "drift": np.ones((w.size, heading.size, 6)) * 1e2,
    }


_HYDRO = {k: (lambda v=v: np.copy(v)) for k, v in hydro_arrays().items()}

_T6 = lambda: np.hstack([np.eye(3), np.eye(3)])  # noqa: E731
_GEOM = {"lx": lambda: np.array([-33.0, -33.0, 32.0, -30.0]), "ly": lambda: np.array([-5.0, 5.0, 0.0, 0.0]),
         "f_max": lambda: np.full(4, 1e5)}  # fmt: skip
_RAO = {"amplitude": lambda: np.ones((12, 2, 1)), "phase": lambda: np.zeros((12, 2, 1))}
_MORE: dict[str, dict[str, Callable[[], Any]]] = {
    "zero_output_sim": {"x0": lambda: np.zeros(5)},
    "fin_rudder_analyse": {"x0": lambda: np.zeros(5)},
    "CapabilityProblem.__new__": {"kinds": lambda: ["fixed", "fixed", "azimuth"]},
    "DiscreteLti.__new__": {"D": lambda: np.zeros((1, 1))},
    "DiscreteLti.run": {"y": lambda: np.ones((5, 1))},
    "DiscreteLti.set_state": {"x": lambda: np.zeros(2)},
    "DiscreteLti.step_vec": {"y": lambda: np.ones(1)},
    "StaticAllocator.__new__": _GEOM,
    "DynamicAllocator.__new__": _GEOM,
    "QpAllocator.__new__": _GEOM,
    "Ekf.run": {"u": lambda: np.ones((5, 3)), "z": lambda: np.zeros((5, 3))},
    "FixedQpAllocator.__new__": {"t_bar": _T6, "u_min": lambda: -np.ones(6), "u_max": lambda: np.ones(6)},
    "FixedQpAllocator.reset": {"u": lambda: np.zeros(6)},
    "FixedQpAllocator.run": {"tau": lambda: np.ones((5, 3))},
    "Reconfigurator.__new__": {"t_bar": _T6, "u_min": lambda: -np.ones(6), "u_max": lambda: np.ones(6)},
    "Reconfigurator.allocate": {"tau": lambda: np.ones(3)},
    "isolate_directional": {"t_bar": _T6},
    "isolate_table": {"alm": lambda: [True, False, True, False, True]},
    "ParityResidual.__new__": {"t_bar": _T6},
    "ParityResidual.run": {"nu": lambda: np.zeros((5, 3)), "u": lambda: np.zeros((5, 6))},
    "ParityResidual.step": {"u": lambda: np.zeros(6)},
    "LuenbergerResidual.__new__": {"t_bar": _T6},
    "LuenbergerResidual.run": {"nu": lambda: np.zeros((5, 3)), "u": lambda: np.zeros((5, 6))},
    "LuenbergerResidual.step": {"u": lambda: np.zeros(6)},
    "NavalVessel.coriolis_forces": {"nu": lambda: np.zeros(4)},
    "NavalVessel.hydrodynamic_forces": {"nu": lambda: np.zeros(4)},
    "NavalVessel.rk4_step": {"tau": lambda: np.zeros(4)},
    "NavalVessel.state_derivative": {"tau": lambda: np.zeros(4)},
    "NavalVessel.simulate": {"x0": lambda: np.zeros(8)},
    "ReducedModel.coriolis_matrix": {"x": lambda: np.zeros(5)},
    "ReducedModel.f": {"x": lambda: np.zeros(5)},
    "ReducedModel.h": {"x": lambda: np.zeros(5)},
    "ReducedModel.jacobian_f": {"x": lambda: np.zeros(5)},
    "ReducedModel.t_hyd": {"x": lambda: np.zeros(5)},
    "ReducedModel.simulate": {"x0": lambda: np.zeros(5)},
    "Pid.__new__": {"kp": lambda: np.eye(3), "kd": lambda: np.eye(3), "ki": lambda: np.eye(3), "h": lambda: 0.1},
    "ReferenceFilter.__new__": {"omega": lambda: np.full(3, 0.1)},
    "ReferenceFilter.run": {"r": lambda: np.zeros((5, 3))},
    "RaoTable.__new__": {
        **_RAO,
        "heading": lambda: np.array([0.0, math.pi]),
        "interpolation": lambda: "real_imaginary",
    },
    "RaoTable.drift": {"heading": lambda: np.array([0.0, math.pi]), "coefficient": lambda: np.ones((12, 2, 1))},
    "Spectrum.moment": {"n": lambda: 2},
    "Spectrum.mpm": {"tp": lambda: 9.0},
    "Thrusters.add_fault": {"kind": lambda: "loss", "thruster": lambda: 0},
    "Thrusters.run_commands": {"f_cmd": lambda: np.zeros((5, 6)), "alpha_cmd": lambda: np.zeros((5, 6))},
    "TimeDomainProblem.__new__": {"thrusters": lambda: [("a", "fixed", 30.0, 0.0, -1e5, 1e5, 1.5707963, 1.0, 0.0)]},
    "Vessel3.builtin": {"name": lambda: "osv", "surge_blend": lambda: "tanh"},
    "Spectrum.torsethaugen": {"model": lambda: "1996"},
    "first_order_derivative_series": {"order": lambda: 1},
    "blendermann_params": {"ship_type": lambda: "destroyer"},
    "chi2_quantile": {"p": lambda: 0.5},
    "cusum_threshold_for_arl": {"arl0": lambda: 100.0},
    "gust_spectrum": {"kind": lambda: "harris"},
    "ise": {"e": lambda: np.ones(21)},
    "j_6dof": {"eta": lambda: np.zeros(6)},
    "roll_time_series": {"chi": lambda: np.ones(1), "u": lambda: np.ones(1)},
    "simulate": {"controller": lambda: _pid_spec()},
    "VesselBatch.step": {
        "x": lambda: np.zeros((8, 6)),
        "tau": lambda: np.ones((8, 3)),
        "v_c_n": lambda: np.zeros((8, 2)),
    },
    "FdiChain.__new__": {"psa": lambda: np.ones((3, 4)), "leu": lambda: np.ones(3)},
    "StaticAllocator.run": {"tau": lambda: np.ones((5, 3))},
    "DynamicAllocator.run": {"tau": lambda: np.ones((5, 3))},
    "QpAllocator.run": {"tau": lambda: np.ones((5, 3))},
    "QpAllocator.reset": {"alpha": lambda: np.zeros(4)},
    "ReducedModel.derivative": {"x": lambda: np.zeros(5), "u": lambda: np.zeros(2)},
    "WaveField.sample": {"x": lambda: np.zeros(3), "t": lambda: np.zeros(3)},
    "gusting_wind": {"kind": lambda: "harris", "omega_max": lambda: 2.0, "omega_min": lambda: 0.1},
    "FinGeometry.lift": {"alpha": lambda: 0.1},
    "DpLoop.__new__": {
        "vessel": lambda: "supply",
        "law": lambda: "pid",
        "estimator": lambda: "state",
        "allocation": lambda: "pinv",
        "qp_solver": lambda: "active_set",
    },
    "DpLoop.cs3_case": {
        "law": lambda: "dtvsc",
        "estimator": lambda: "ekf",
        "allocation": lambda: "dynamic",
        "gains": lambda: "designed",
        "setting": lambda: "extension",
        "qp_solver": lambda: "active_set",
    },
    "DpLoop.step": {
        "eta_ref": lambda: np.zeros(3),
        "eta": lambda: np.array([1.0, -1.0, 0.1]),
        "nu": lambda: np.zeros(3),
        "eta_m": lambda: np.array([1.0, -1.0, 0.1]),
        "eta_new": lambda: [True, True, True],
    },
    "DpLoopBatch.step": {
        "eta_ref": lambda: np.zeros((4, 3)),
        "eta": lambda: np.ones((4, 3)),
        "nu": lambda: np.zeros((4, 3)),
        "eta_m": lambda: np.ones((4, 3)),
        "eta_new": lambda: np.ones((4, 3), dtype=bool),
    },
    "HydroData.__new__": _HYDRO,
    "HydroData.natural_frequency": {"dof": lambda: 2},
    "HydroData.motion_rao": {"d_lin": lambda: np.zeros((6, 6))},
    "FluidMemory.kernel": {"omega": lambda: np.linspace(0.1, 4.0, 8)},
    "FluidMemory.retardation": {"t": lambda: np.linspace(0.0, 20.0, 8)},
    "CumminsVessel.__new__": {"d_lin": lambda: np.zeros((6, 6)), "d_quad": lambda: np.zeros((6, 6))},
    "CumminsVessel.simulate": {
        "eta0": lambda: np.zeros(6),
        "nu0": lambda: np.zeros(6),
        "tau": lambda: np.zeros(6),
        "outside": lambda: "zero",
    },
}
# baselines that work (the integer pass needs the call to get past the other arguments)
for _t, _o in {
    "roll_spectral_rms": {"n": lambda: 101},
    "FluidMemory.__new__": {"max_order": lambda: 4},
    "WaveFilter.set_notch_frequency": {"i": lambda: 0},
    "simulate": {"dt": lambda: 0.1, "control_dt": lambda: 0.1, "duration": lambda: 1.0},
    "zigzag": {"nomoto": lambda: (0.1, 30.0)},
    "FdiChain.__new__": {"leu": lambda: np.ones(4), "leu_reading": lambda: "sign"},
    "DpJob.__new__": {
        "controller": lambda: _pid_spec(),
        "dt": lambda: 0.1,
        "control_dt": lambda: 0.1,
        "duration": lambda: 5.0,
    },
}.items():
    _MORE[_t] = {**_MORE.get(_t, {}), **_o}
for _t, _o in _MORE.items():
    OVERRIDES[_t] = {**OVERRIDES.get(_t, {}), **_o}
for _t in (
    "first_order_series",
    "first_order_derivative_series",
    "mean_drift",
    "slowly_varying_drift_series",
    "RaoTable.interpolate",
):
    # the bundled field's band is wider than the test table: components outside give zero
    OVERRIDES[_t] = {**OVERRIDES.get(_t, {}), "outside": lambda: "zero"}


def _instances() -> dict[str, Callable[[], Any]]:
    c = flat_core()
    from marine import autopilot, rolldamp

    def ekf() -> Any:
        return c.Ekf(
            M3, D3, np.eye(3), np.full(3, 0.8), np.full(3, 0.1), np.array([0.3, 0.3, 0.02]), np.ones(3),
            np.array([0.5, 0.5, 0.05]), np.array([0.5, 0.5, 0.05]), np.array([0.01, 0.01, 1e-4]), 0.1,
            np.zeros(15), np.eye(15),
        )  # fmt: skip

    def cap() -> Any:
        return c.CapabilityProblem(
            ["a", "b", "c"], ["fixed", "fixed", "azimuth"], [30.0, -30.0, -30.0], [0.0, 0.0, 0.0],
            [-1e5, -1e5, 0.0], [1e5, 1e5, 2e5], [math.pi / 2, math.pi / 2, 0.0], [[], [], []], [[], [], []],
            ([0.0, 10.0], [0.0, 20.0], [0.0, 4.0], [0.0, 1.0]),
            wind=([0.0, math.pi], [1e2, -1e2], [1e2, 1e2], [0.0, 0.0]),
        )  # fmt: skip

    hydro = lambda: c.HydroData(**{k: f() for k, f in _HYDRO.items()})  # noqa: E731
    memory = lambda: c.FluidMemory(hydro(), max_order=4, tol=0.05)  # noqa: E731
    spectrum = lambda: c.Spectrum.jonswap(2.0, 9.0)  # noqa: E731
    geom = lambda: (_GEOM["lx"](), _GEOM["ly"](), _GEOM["f_max"]())  # noqa: E731
    field = lambda: c.WaveField(spectrum(), n_components=16, seed=1)  # noqa: E731
    rao = lambda: c.RaoTable(OMEGA, np.array([0.0, math.pi]), np.ones((12, 2, 1)), np.zeros((12, 2, 1)))  # noqa: E731
    return {
        "Spectrum": spectrum,
        "WaveField": field,
        "RaoTable": rao,
        "WindLoadModel": lambda: c.WindLoadModel.isherwood(76.2, 18.8, 900.0, 300.0, 100.0, 100.0, 30.0, 2),
        "Vessel3": lambda: c.Vessel3.builtin("supply"),
        "VesselBatch": lambda: c.VesselBatch(c.Vessel3.builtin("supply"), 8),
        "DpLoop": lambda: c.DpLoop("supply", control_dt=0.5, law="pid"),
        "DpLoopBatch": lambda: c.DpLoopBatch(c.DpLoop("supply", control_dt=0.5, law="pid"), 4),
        "Thrusters": lambda: c.Thrusters.supply_table_4_1(0.0, 0.0),
        "Thruster": lambda: c.Thruster("bow", "tunnel", 30.0, 0.0, -1e5, 1e5, 1.0),
        "WaveSeries": lambda: field().time_series(0.5, 8, with_slope=True),
        # h = 1e-3: the sample time of the regression runs in test_api_fuzz.py (simulate and DpJob take
        # a Pid whose h is None or their control_dt)
        "Pid": lambda: c.Pid([1e5, 1e5, 1e7], [1e2, 1e2, 1e4], [1e6, 1e6, 1e8], h=1e-3),
        "BasicEnvironment": lambda: c.BasicEnvironment(),
        "SensorSpec": lambda: c.SensorSpec("gnss", 1.0, [0.1, 0.1]),
        "RudderGeometry": lambda: c.RudderGeometry(),
        "FinGeometry": lambda: c.FinGeometry(),
        "RudderMachinery": lambda: c.RudderMachinery(),
        "FinMachinery": lambda: c.FinMachinery(),
        "NavalVessel": lambda: c.NavalVessel(),
        "ReducedModel": lambda: c.ReducedModel(7.0),
        "SisoTf": lambda: c.ReducedModel(7.0).input_to_roll(0),
        "DiscreteLti": lambda: c.DiscreteLti(-np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0.1),
        "Ekf": ekf,
        "Dtvsc": lambda: c.Dtvsc(M3, D3, 0.1, np.full(3, 1.0), np.full(3, 0.2), np.full(3, 0.5), np.full(3, 0.1)),
        "ReferenceFilter": lambda: c.ReferenceFilter(np.full(3, 0.1), np.ones(3), 0.1, np.zeros(3)),
        "StaticAllocator": lambda: c.StaticAllocator(*geom(), 0.1),
        "DynamicAllocator": lambda: c.DynamicAllocator(*geom(), 0.1, np.ones(3), np.ones(3), np.full(3, 0.7)),
        "QpAllocator": lambda: c.QpAllocator(*geom(), 0.1),
        "FixedQpAllocator": lambda: (lambda s: c.FixedQpAllocator(s.t_bar, s.u_min, s.u_max, 0.1))(
            c.supply_six_thrusters()
        ),
        "CapabilityProblem": cap,
        "HydroData": hydro,
        "FluidMemory": memory,
        "CumminsVessel": lambda: c.CumminsVessel(hydro(), memory()),
        "ParityResidual": lambda: c.ParityResidual(M3, D3, np.ones((3, 6)), 0.5, 0.1),
        "LuenbergerResidual": lambda: c.LuenbergerResidual(M3, D3, np.ones((3, 6)), np.ones(3), 0.1),
        "Cusum": lambda: c.Cusum(0.0, 1.0, 1.0, 5.0),
        "Reconfigurator": lambda: c.Reconfigurator(_T6(), -np.ones(6), np.ones(6)),
        "FdiChain": lambda: c.FdiChain(
            M3, D3, _T6(), 0.5, np.ones(3), 0.1, np.ones((3, 4)), np.ones(4), 5, leu_reading="sign"
        ),
        # heading control and wave filtering (Nomoto K = -0.318 1/s, T = 23.7 s: the naval vessel at 7 m/s)
        "FirstOrderFilter": lambda: c.FirstOrderFilter(2.0, 0.1),
        "NotchFilter": lambda: c.NotchFilter(0.8, 0.5, 0.1),
        "WaveFilter": lambda: c.WaveFilter([0.8], 0.5, 0.1, t_lp=1.0),
        "HeadingEkf": lambda: c.HeadingEkf(-0.318, 23.7, 0.8, 0.1),
        "WaveFreqObserver": lambda: c.WaveFreqObserver(0.1),
        "HeadingReference": lambda: c.HeadingReference(0.1, 1.0, 0.02, 0.002, 0.1),
        "PidHeading": lambda: c.PidHeading(-0.318, 23.7, 0.05, 0.1),
        "HeadingSmc": lambda: c.HeadingSmc(-0.318, 23.7, 0.1, 0.5, 0.5, 0.05, 0.1),
        # the scenario kinds' typed specs, with short time lines
        "FinRudderSpec": lambda: rolldamp.StudyConfig(duration=20.0, t_on=5.0, t_step=10.0).spec(),
        "AutopilotSpec": lambda: autopilot.core_config(
            autopilot.validate_scenario({"kind": "autopilot", "run": {"duration": 20.0, "t_metrics": 10.0}}), 0
        ),
    }


@cache
def instance_factories() -> dict[str, Callable[[], Any]]:
    return _instances()


def _kind(ann: str) -> str:
    a = ann.replace(" ", "")
    if a.endswith("|None"):
        a = a[: -len("|None")]
    if a in ("_F64",) or a.startswith("npt.NDArray[np.float64]"):
        return "array"
    if a.startswith("npt.NDArray[np.bool_]") or a == "_B":
        return "bool_array"
    if a == "int":
        return "int"
    if a == "float":
        return "float"
    if a == "bool":
        return "bool"
    if a.startswith("list[float]") or a.startswith("tuple[float") or a.startswith("float|Sequence[float]"):
        return "float_list"
    if a.startswith("list[int]"):
        return "int_list"
    if a.startswith("list[bool]") or a.startswith("tuple[bool"):
        return "bool_list"
    if a.startswith("Literal[") or a == "str":
        return "str"
    head = a.split("[")[0]
    if head in instance_factories():
        return "instance:" + head
    return "other"


def baseline(target: str, name: str, ann: str, rng: random.Random) -> Any:
    over = OVERRIDES.get(target, {})
    if name in over:
        return over[name]()
    kind = _kind(ann)
    if kind == "array":
        if name in ARRAY_BY_NAME:
            return ARRAY_BY_NAME[name]()
        return np.ones(6) if name in LEN6 else np.full(3, 0.5)
    if kind == "bool_array":
        return ARRAY_BY_NAME.get(name, lambda: np.ones(3, dtype=bool))()
    if kind == "int":
        return INT_BY_NAME.get(name, 1)
    if kind == "float":
        return FLOAT_BY_NAME.get(name, 1.0)
    if kind == "bool":
        return False
    if kind == "float_list":
        return [1.0, 1.0, 1.0]
    if kind == "int_list":
        return [0]
    if kind == "bool_list":
        return [True, False, True]
    if kind == "str":
        lit = ann.split("Literal[")[1].split(",")[0].strip("]\" '") if "Literal[" in ann else "dnv"
        return lit
    if kind.startswith("instance:"):
        return instance_factories()[kind.split(":")[1]]()
    return None


MUTABLE = {"int", "float", "array", "bool_array", "float_list", "int_list", "bool_list"}


def extreme(kind: str, rng: random.Random, base: Any) -> Any:
    if kind == "int":
        return rng.choice(INTS)
    if kind == "float":
        return rng.choice(FLOATS)
    if kind in ("array", "bool_array"):
        shape = np.shape(base) if isinstance(base, np.ndarray) else (3,)
        options: list[Callable[[], Any]] = [
            lambda: np.empty((0,) * max(len(shape), 1)),
            lambda: np.full(shape, rng.choice(FLOATS)),
            lambda: np.full(shape + (2,), 1.0),  # one dimension too many
            lambda: np.ones(shape[:-1]) if len(shape) > 1 else np.float64(1.0) * np.ones(()),  # one too few
            lambda: np.ones(tuple(s + 1 for s in shape)),  # wrong length
            lambda: np.ones(shape, dtype=np.int64),  # wrong dtype
            lambda: np.where(np.arange(int(np.prod(shape))).reshape(shape) == 0, rng.choice(FLOATS), 1.0),
        ]
        return rng.choice(options)()
    if kind == "float_list":
        n = len(base) if isinstance(base, list | tuple) else 3
        return rng.choice([[], [rng.choice(FLOATS)] * n, [1.0] * (n + 1), [rng.choice(FLOATS)]])
    if kind == "int_list":
        return rng.choice([[], [rng.choice(INTS)], [0, 0], list(range(5))])
    if kind == "bool_list":
        return rng.choice([[], [True] * 7])
    return base


def callable_of(target: str) -> Callable[..., Any]:
    """What a target names: a function, a constructor, a static method, or a method bound to a
    fresh instance of its class."""
    cls_name, _, meth = target.partition(".")
    obj = getattr(flat_core(), cls_name)
    if meth == "__new__" or not meth:
        return cast("Callable[..., Any]", obj)
    static = isinstance(inspect.getattr_static(obj, meth), staticmethod)
    return cast("Callable[..., Any]", getattr(obj, meth) if static else getattr(instance_factories()[cls_name](), meth))


def build(target: str, seed: int) -> tuple[Callable[..., Any], list[Any], dict[str, Any], list[str]]:
    """The callable and arguments of case `(target, seed)`, and the names of the mutated arguments."""
    rng = random.Random(f"{target}:{seed}")
    sig = stub_signatures().get(target, [])
    fn = callable_of(target)
    args: dict[str, Any] = {}
    for name, ann, has_default in sig:
        if has_default and rng.random() < 0.5:
            continue
        args[name] = baseline(target, name, ann, rng)
    mutable = [(n, a) for n, a, _ in sig if _kind(a) in MUTABLE]
    mutated: list[str] = []
    if mutable:
        for name, ann in rng.sample(mutable, k=min(len(mutable), rng.choice([1, 1, 1, 2, 3]))):
            base = args[name] if name in args else baseline(target, name, ann, rng)
            value = extreme(_kind(ann), rng, base)
            args[name] = tuple(value) if ann.startswith("tuple[") and isinstance(value, list) else value
            mutated.append(name)
    return fn, [], args, mutated


def int_values(kind: str) -> list[Any]:
    """Every extreme of an integer argument (``int``) or integer list (``int_list``)."""
    if kind == "int":
        return list(INTS)
    if kind == "int_list":
        return [[], [0, 0], list(range(5)), *([i] for i in INTS)]
    return []


def int_cases() -> list[tuple[str, str, int]]:
    """Every ``(target, argument, k)``: each integer argument of each target set to its k-th
    extreme (sizes, counts, indices and seeds: where a bad value becomes an allocation)."""
    out = []
    for t in targets():
        for name, ann, _ in stub_signatures().get(t, []):
            out += [(t, name, k) for k in range(len(int_values(_kind(ann))))]
    return out


def invoke_int(target: str, name: str, k: int) -> Any:
    """The baseline call of ``target`` (its required arguments and those with an override) with
    ``name`` at its k-th extreme (``k = -1``: at its baseline value)."""
    rng = random.Random(f"{target}:int")
    fn = callable_of(target)
    args: dict[str, Any] = {}
    for n, ann, has_default in stub_signatures().get(target, []):
        if n == name:
            args[n] = int_values(_kind(ann))[k] if k >= 0 else baseline(target, n, ann, rng)
        elif not has_default or n in OVERRIDES.get(target, {}):
            args[n] = baseline(target, n, ann, rng)
    return fn(**args)


def invoke(target: str, seed: int) -> Any:
    """Runs case `(target, seed)` and returns its result (exceptions propagate to the harness)."""
    fn, pos, kw, _ = build(target, seed)
    return fn(*pos, **kw)


def non_finite(x: Any, path: str = "result", depth: int = 0) -> str | None:
    """Path of the first non-finite float inside a result, or None (the worker's rule: the fields
    of the module's result classes are read too)."""
    if depth > 4:
        return None
    if isinstance(x, bool | int | str | bytes) or x is None:
        return None
    if isinstance(x, float | complex):
        return None if np.isfinite(x) else f"{path} = {x}"
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc" and not np.all(np.isfinite(x)):
            return f"{path} has non-finite entries"
        return None
    if isinstance(x, np.generic):
        return non_finite(x.item(), path, depth + 1)
    if isinstance(x, dict):
        for k, v in x.items():
            if (r := non_finite(v, f"{path}[{k!r}]", depth + 1)) is not None:
                return r
        return None
    if isinstance(x, list | tuple):
        for i, v in enumerate(x):
            if (r := non_finite(v, f"{path}[{i}]", depth + 1)) is not None:
                return r
        return None
    if (getattr(type(x), "__module__", "") or "").startswith("marine"):
        # pyclasses expose results as getters: read the public, non-callable attributes
        for name in dir(x):
            if name.startswith("_"):
                continue
            try:
                attr = getattr(x, name)
            except Exception:  # noqa: BLE001 - a failing getter is not a non-finite value
                continue
            if not callable(attr) and (r := non_finite(attr, f"{path}.{name}", depth + 1)) is not None:
                return r
    return None


def run_case(target: str, seed: int) -> str | None:
    """Runs one case; None if the property holds, else a description of the violation."""
    import marine

    try:
        fn, pos, kw, mutated = build(target, seed)
    except marine.MarineError:
        return None  # the baseline instance itself rejected (a factory out of date): nothing to test
    try:
        out = fn(*pos, **kw)
    except marine.MarineError as e:
        msg = str(e)
        if not msg or ":" not in msg:
            return f"{target}[{seed}] mutated {mutated}: {type(e).__name__} without a field: {msg!r}"
        return None
    except BaseException as e:  # noqa: BLE001 - the property is about every other exception
        return f"{target}[{seed}] mutated {mutated}: {type(e).__module__}.{type(e).__name__}: {e}"[:600]
    bad = non_finite(out)
    if bad is not None:
        return f"{target}[{seed}] mutated {mutated}: silent non-finite value: {bad}"
    return None


if __name__ == "__main__":
    if len(sys.argv) == 3:
        print(run_case(sys.argv[1], int(sys.argv[2])))
    else:
        for t in targets():
            print(t, [a for a, *_ in stub_signatures().get(t, [])])
