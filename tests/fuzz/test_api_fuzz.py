"""Fuzz of every public callable of `marine._core` with extreme, type-correct arguments (issue 14).

Property, per case: a finite result, or a `marine.MarineError` whose message names a field;
never another exception type, a Rust panic, an abort, a hang or a silent NaN/inf. Each case runs
in the isolated worker of `isolate.py` (address-space limit, per-case time limit, restart after a
crash), so an abort or a hang fails the case instead of the run.

Cases are `(target, seed)` pairs (see `api_cases.py`), drawn by hypothesis with a fixed seed
(`derandomize`), so every CI run executes the same >= 1000 cases; a failure prints its pair,
and `python tests/fuzz/api_cases.py TARGET SEED` replays it in-process.
"""

from __future__ import annotations

import re

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from . import api_cases
from .isolate import Isolated, Outcome, describe
from .isolate import violation as _violation

pytestmark = pytest.mark.slow

TARGETS = api_cases.targets()
N_CASES = 2500

# Documented non-finite values in results: a table bound that is genuinely unbounded.
NONFINITE_OK = {
    # WMO Table 2.2: the last code ("phenomenal", Hs > 14 m) has no upper bound
    "wmo_sea_states": re.compile(r"result\[9\]\.hs_max"),
    "sea_state_code": re.compile(r"result\.hs_max"),
    # infinite water depth is deep water: the default and Capytaine's own value for it
    "HydroData.__new__": re.compile(r"result\.depth"),
}

CODE = "import api_cases\nresult = api_cases.invoke(target, seed)"
INT_CODE = "import api_cases\nresult = api_cases.invoke_int(target, name, k)"
# integer arguments whose baseline call is refused for another argument, with the reason
INT_BASELINE_REFUSED = {
    **dict.fromkeys(
        ["AutopilotSpec.__new__.n_components", "AutopilotSpec.__new__.compass_every", "AutopilotSpec.__new__.decimate"],
        "needs a list of scheduled changes (fuzzed through the autopilot scenario kind)",
    ),
    **dict.fromkeys(
        ["FinRudderSpec.__new__.record_every", "FinRudderSpec.__new__.rao_n"],
        "needs a list of seas (fuzzed through the fin_rudder scenario kind)",
    ),
    **dict.fromkeys(
        ["autopilot_batch.seeds", "autopilot_batch.threads"],
        "needs a list of AutopilotSpec (fuzzed through the autopilot sweep)",
    ),
    "CapabilityProblem.consequence_series.threads": "needs thruster groups and a trajectory",
}


def violation(target: str, outcome: Outcome) -> str | None:
    """Why an outcome breaks the property (None if it holds): :func:`isolate.violation` with the
    target's documented non-finite values."""
    return _violation(outcome, NONFINITE_OK.get(target))


def test_targets_cover_the_module() -> None:
    """Every public callable is enumerated, and has a stub giving its argument kinds."""
    stubs = api_cases.stub_signatures()
    assert len(TARGETS) > 200
    missing = [t for t in TARGETS if t not in stubs]
    assert missing == [], f"callables of marine._core without a stub: {missing}"
    names = {t.split(".")[0] for t in TARGETS}
    core = vars(api_cases.flat_core())
    public = {n for n, obj in core.items() if callable(obj)}
    skipped = {t.split(".")[0] for t in api_cases.SKIP}
    assert public - names - skipped == set()


@settings(
    max_examples=N_CASES,
    derandomize=True,
    deadline=None,
    database=None,
    phases=[Phase.generate],  # no shrinking: a failing (target, seed) is already minimal to replay
    suppress_health_check=list(HealthCheck),
)
@given(target=st.sampled_from(TARGETS), seed=st.integers(0, 2**32 - 1))
def test_api_call_is_finite_or_a_marine_error(isolated: Isolated, target: str, seed: int) -> None:
    outcome = isolated.exec(CODE, target=target, seed=seed)
    why = violation(target, outcome)
    assert why is None, f"{why}: " + describe((target, seed), outcome)


def test_every_integer_argument_at_every_extreme(isolated: Isolated) -> None:
    # not sampled: each integer argument (sizes, counts, indices, seeds) of each callable at each
    # extreme integer, where a bad value becomes an allocation; found a `capacity overflow` panic
    # and an allocation abort (wave-load series of 2^63 and 1e12 samples) that the sampled cases
    # above had not drawn
    cases = api_cases.int_cases()
    assert len(cases) > 500
    assert ("first_order_series", "n", api_cases.INTS.index(2**63)) in cases
    # the baselines get past the other arguments (else every case is a refusal of those)
    refused = set()
    for target, name in dict.fromkeys((t, n) for t, n, _ in cases):
        out = isolated.exec(INT_CODE, target=target, name=name, k=-1)
        if out.status != "ok":
            refused.add(f"{target}.{name}")
    assert refused == set(INT_BASELINE_REFUSED), sorted(refused ^ set(INT_BASELINE_REFUSED))
    failures = []
    for target, name, k in cases:
        out = isolated.exec(INT_CODE, target=target, name=name, k=k)
        why = violation(target, out)
        if why is not None:
            failures.append(f"{why}: " + describe((target, name, k), out).splitlines()[0][:300])
    assert failures == [], f"{len(failures)} cases:\n" + "\n".join(failures)


_SETUP = "import math, numpy as np, api_cases\n_core = api_cases.flat_core()\nmake = api_cases.instance_factories()\n"

# The defects of issue 14, one case each: (code leaving a value in `result`, exception class,
# text the message must contain: the argument or the numbers).
REGRESSIONS = {
    "alloc abort, bias_wiener n = 2^32 + 1": (
        "result = _core.bias_wiener(np.ones(3), np.zeros(3), 0.1, 2**32 + 1, 0)",
        "ConfigError",
        "n: expected at most",
    ),
    "OverflowError, negative count": (
        "result = _core.bias_wiener(np.ones(3), np.zeros(3), 0.1, -1, 0)",
        "ConfigError",
        "n: expected an integer in [0, 18446744073709551615], got -1",
    ),
    "OverflowError, seed 2^64": (
        "result = _core.bias_wiener(np.ones(3), np.zeros(3), 0.1, 5, 2**64)",
        "ConfigError",
        "seed: expected an integer",
    ),
    "capacity overflow, count 2^63": (
        "result = _core.linear(-np.eye(2), np.ones(2), 0.1, 2**63)",
        "ConfigError",
        "n_steps",
    ),
    "empty state, 2^32 + 1 steps (hung)": (
        "result = _core.linear(np.zeros((0, 0)), np.zeros(0), 0.1, 2**32 + 1)",
        "ConfigError",
        "x0",
    ),
    "wave period 1e-300 (moment over [0, 1.6e301])": (
        "result = _core.Spectrum.jonswap(3.5, 1e-300)",
        "ConfigError",
        "wave.tp",
    ),
    "dp run of 1e10 steps": (
        "j = api_cases._dp_job()\n"
        "result = _core.simulate(_core.Vessel3.builtin('supply'), _core.Thrusters.supply_table_4_1(0.0, 0.0),"
        " make['Pid'](), _core.BasicEnvironment(), np.zeros((1, 4)), dt=1e-3, control_dt=1e-3,"
        " duration=1e7)",
        "ConfigError",
        "run.duration",
    ),
    "waves: components x directions": (
        "result = _core.WaveField(_core.Spectrum.jonswap(2.0, 9.0), n_components=10**6, spreading_s=2.0,"
        " n_directions=10**4)",
        "ConfigError",
        "n_directions",
    ),
    "wrong-dimension array": ("result = _core.smtrx(np.ones((3, 3)))", "ConfigError", "a: expected a 1-D numpy array"),
    "NaN capability level (panic)": (
        "result = make['CapabilityProblem']().balance(0.0, math.nan)",
        "ConfigError",
        "level",
    ),
    "capability tolerance 1e-300 (hang)": (
        "result = make['CapabilityProblem']().polar([0.0, 1.0], tol=1e-300)",
        "ConfigError",
        "tol: expected a tolerance >=",
    ),
    "Ekf.step u = 1e300 (hang)": (
        "result = make['Ekf']().step(np.array([1e300, 0.0, 0.0]), (0.0, 0.0, 0.0), (True, True, True))",
        "NumericalError",
        "matrix exponential",
    ),
    "rk4_step h = inf": (
        "result = make['NavalVessel']().rk4_step(np.zeros(6), np.zeros(4), math.inf)",
        "ConfigError",
        "h:",
    ),
    "siegmund_arl out of its domain": ("result = _core.siegmund_arl(-1e300, 1.0)", "NumericalError", "entry 0"),
    "unstable DiscreteLti.run": (
        "lti = _core.DiscreteLti(2.0 * np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0.1)\n"
        "result = lti.run(np.ones((10000, 1)))",
        "NumericalError",
        "returned values",
    ),
    "thread count 2^31": ("result = _core.simulate_dp_batch([api_cases._dp_job()], 2**31)", "ConfigError", "threads"),
}


@pytest.mark.parametrize("case", sorted(REGRESSIONS))
def test_issue_14_regressions(isolated: Isolated, case: str) -> None:
    code, exc, text = REGRESSIONS[case]
    outcome = isolated.exec(_SETUP + code)
    assert outcome.status == "raised", describe(case, outcome)
    assert outcome.exc_type == f"marine.errors.{exc}", describe(case, outcome)
    assert text in outcome.message, outcome.message
