"""marine.checks: each check passes what is in range unchanged and refuses the rest naming the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

from marine import ConfigError, NumericalError, checks


def test_number_bounds_open_and_closed() -> None:
    assert checks.number("h", 0.1, 0.0, lo_open=True) == 0.1
    assert checks.number("x", 0.0, 0.0) == 0.0  # a closed end is accepted
    with pytest.raises(ConfigError, match=r"^h: expected a finite number > 0, got 0\.0$"):
        checks.number("h", 0.0, 0.0, lo_open=True)
    with pytest.raises(ConfigError, match=r"^w0: expected a finite number in \(0, 100\] rad/s, got 100\.5$"):
        checks.number("w0", 100.5, 0.0, 100.0, lo_open=True, unit="rad/s")
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ConfigError, match=r"^x: expected a finite number"):
            checks.number("x", bad)


def test_integer_refuses_bools_floats_and_out_of_range() -> None:
    assert checks.integer("seed", np.int64(5)) == 5
    for bad in (True, 1.5, "3"):
        with pytest.raises(ConfigError, match=r"^seed: expected an integer in \[0, 18446744073709551615\]"):
            checks.integer("seed", bad)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"^seed: expected an integer in \[0, \d+\], got -1$"):
        checks.integer("seed", -1)


def test_array_names_the_first_bad_entry() -> None:
    a = checks.array("omega", [0.5, 1.0], ndim=1, lo=0.0, lo_open=True)
    assert a.dtype == np.float64 and a.flags.c_contiguous and a.tolist() == [0.5, 1.0]
    with pytest.raises(ConfigError, match=r"^omega\[1\]: expected a finite number > 0, got nan$"):
        checks.array("omega", [0.5, math.nan], lo=0.0, lo_open=True)
    with pytest.raises(ConfigError, match=r"^m\[1, 0\]: expected a finite number in \[0, 1\]"):
        checks.array("m", [[0.5, 0.5], [2.0, 0.5]], lo=0.0, hi=1.0)
    with pytest.raises(ConfigError, match=r"^l_y: expected 2 entries, got shape \(3,\)$"):
        checks.array("l_y", [1.0, 2.0, 3.0], ndim=1, size=2)
    with pytest.raises(ConfigError, match=r"^w: expected a 1-D array, got shape \(2, 1\)$"):
        checks.array("w", [[1.0], [2.0]], ndim=1)
    with pytest.raises(ConfigError, match=r"^omega: expected at least 2 entries, got shape \(1,\)$"):
        checks.array("omega", [1.0], ndim=1, min_size=2)
    with pytest.raises(ConfigError, match=r"^x: expected an array of finite numbers"):
        checks.array("x", ["a"])


def test_complex_array_checks_both_parts_and_zero() -> None:
    a = checks.complex_array("s", [0.5j, 1.0])
    assert a.dtype == np.complex128 and a.tolist() == [0.5j, 1.0 + 0j]
    assert checks.complex_array("s", [0.0]).tolist() == [0j]  # zero allowed unless nonzero
    for bad in (complex(1.0, math.nan), complex(math.inf, 0.0), complex(0.0, -math.inf)):
        with pytest.raises(ConfigError, match=r"^s\[1\]: expected finite complex numbers, got "):
            checks.complex_array("s", [1j, bad])
    with pytest.raises(ConfigError, match=r"^h\[0, 1\]: expected finite non-zero complex numbers, got 0j$"):
        checks.complex_array("h", [[1.0, 0.0]], nonzero=True)
    with pytest.raises(ConfigError, match=r"^s: expected an array of finite complex numbers, got 'x'$"):
        checks.complex_array("s", "x")


def test_finite_result_passes_finite_and_names_the_overflow() -> None:
    ok = np.array([1.0, 2.0])
    assert checks.finite_result("rms", ok) is ok
    with pytest.raises(NumericalError, match=r"^rms: the result is not finite at \(1,\) \(inf\)"):
        checks.finite_result("rms", np.array([1.0, math.inf]))
