"""Fuzz of marine's public functions (and design classes) written in Python: every case of `py_api_cases`.

Property (as for `marine._core` in test_api_fuzz): each call with one argument made extreme
returns finite numbers or raises a `marine.MarineError` whose message names a field; a numpy
overflow or invalid-value warning, another exception type, a non-finite number in the result, a
crash or a hang is a failure naming the case. Every case runs (no sampling: about 2,900 calls,
most of them refusals), in the isolated worker of :mod:`isolate`. Found here: a Rust panic
(`capacity overflow`) or an abort from `first_order_response` / `first_order_derivative` /
`slowly_varying_drift` with n = 2^63 or 1e12 samples and from `run_rrd` with 2^63 components;
`run_rrd(seed=-1)` raising `OverflowError`; NaN or inf from NaN, infinite or huge arguments of
the animation helpers, `propagation_direction`, `wf_stationary_variance`, `magnitude_db`, the
Poisson-integral bounds (`poisson_kernel`, `theta_q`, `rect_bound`, `triangle_bound`,
`band_m2_bound`), `min_zeta_d`, `loop_gain`, `cost_terms`, the LQG and MV designs,
`k_roll_estimate` and `components_from_spectrum`; a 7 TiB allocation from `per_dof(n=1e12)`; `math domain
error` from `pm_peak_period(-1)`, numpy errors from arrays of unequal length
(`thrust_arrows`, `band_m2_bound`) and numpy warnings (`roll_rms` of negative frequencies, a
second `rms` in `rrd.evaluate`, now `marine.metrics.rms`). Arguments are now checked by
:mod:`marine.checks`.
"""

from __future__ import annotations

import re
from typing import Any

import pytest

from . import py_api_cases
from .isolate import Isolated, Outcome, describe
from .isolate import violation as _violation

pytestmark = pytest.mark.slow

CODE = "import py_api_cases\nresult = py_api_cases.invoke(target, arg, k)"

# Documented non-finite values in results (each in the function's docstring).
NONFINITE_OK = {
    # WMO Table 2.2: the last code ("phenomenal", Hs > 14 m) has no upper bound
    "marine.waves.sea_state_code": re.compile(r"result\.hs_max"),
    "marine.waves.wmo_table": re.compile(r"result\[9\]\.hs_max"),
    # NaN where the rudder-to-roll transfer function has no such zero
    "marine.naval.rhp_zero_table": re.compile(r"result\.q[12]\[\(\d+, \d+\)\]"),
    # NaN: nothing detected after the onset (a fault-free run without a false alarm)
    "marine.fdi.campaign_run": re.compile(r"result\[1\]\.detection_delay"),
}


def violation(target: str, outcome: Outcome) -> str | None:
    """Why an outcome breaks the property (None if it holds): :func:`isolate.violation` with the
    target's documented non-finite values."""
    return _violation(outcome, NONFINITE_OK.get(target))


def test_every_public_function_is_fuzzed_or_skipped_with_a_reason() -> None:
    funcs = py_api_cases.functions()
    assert len(funcs) > 200
    targets = set(py_api_cases.targets())
    assert len(targets) > 100
    left = [
        t
        for t in funcs
        if t not in targets and t not in py_api_cases.SKIP and t.rsplit(".", 1)[0] not in py_api_cases.SKIP_MODULES
    ]
    assert left == [], f"public functions without a baseline (add one to BASE/OVERRIDE, or a SKIP reason): {left}"
    stale = [t for t in py_api_cases.SKIP if t not in funcs]
    assert stale == [], f"SKIP names functions that are gone: {stale}"


def test_every_baseline_call_is_finite(isolated: Isolated) -> None:
    # the cases start from a call that works: a refused baseline would make every case a refusal
    bad = []
    for t in py_api_cases.targets():
        out = isolated.exec(CODE, target=t, arg=None, k=0)
        if out.status != "ok" or violation(t, out) is not None:
            bad.append(describe(t, out))
    assert bad == [], "\n".join(bad)


def test_every_extreme_argument_gives_finite_numbers_or_a_marine_error(isolated: Isolated) -> None:
    failures: list[str] = []
    for target, arg, k in py_api_cases.cases():
        out = isolated.exec(CODE, target=target, arg=arg, k=k)
        why = violation(target, out)
        if why is not None:
            failures.append(f"{why}: " + describe((target, arg, k), out).splitlines()[0][:400])
    assert failures == [], f"{len(failures)} cases:\n" + "\n".join(failures)


def _value(target: str, arg: str, k: int) -> Any:
    return py_api_cases.build(target, arg, k)[1][arg]


def test_the_cases_reach_each_kind_of_extreme() -> None:
    # the cases replace numbers, integers, arrays and choices, each by every extreme of its kind
    cases = py_api_cases.cases()
    assert len(cases) > 2000
    kinds = {type(_value(t, a, k)).__name__ for t, a, k in cases}
    assert {"float", "int", "ndarray", "str", "list"} <= kinds
    psi = [_value(t, a, k) for t, a, k in cases if (t, a) == ("marine.math.rot_z", "psi")]
    assert len(psi) == 8 and any(v != v for v in psi) and 5e-324 in psi
