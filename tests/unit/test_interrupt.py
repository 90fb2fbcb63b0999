"""Long calls: Ctrl-C and the progress display (docs/decisions/reliability.md, "Ctrl-C", "Progress").

A long Rust call runs on a worker thread while the calling thread looks at Python's signals; on
SIGINT the core is asked to stop, the call raises ``KeyboardInterrupt`` and the next call runs
normally. Each case runs in a child process that receives a real SIGINT. Bounds: the interrupted
call would run for minutes (1e8 plant steps, or a campaign of thousands of runs); the child gets
60 s to finish after the signal, so only a call that ignored it can fail the test.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

#: seconds the child gets after the signal (the interrupted work would take minutes)
AFTER_SIGNAL_S = 60.0

LONG_SIMULATE = """
import numpy as np
from marine.dp import Pid
from marine.sim import BasicEnvironment, simulate
from marine.vessels import Thrusters, Vessel3

v = Vessel3.builtin("supply")
th = Thrusters.supply_table_4_1(0.0, 0.0)
pid = Pid.from_bandwidth(v, 0.08, h=0.1)
env = BasicEnvironment(current_speed=0.3)
sp = np.array([[0.0, 5.0, -3.0, 0.2]])

def run(duration, decimate):
    return simulate(v, th, pid, env, sp, dt=0.01, control_dt=0.1, duration=duration, decimate=decimate,
                    channels=["north"])

short = run(50.0, 1)
print("ready", flush=True)
try:
    run(1e6, 10_000)  # 1e8 steps: minutes
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
# the request to stop is withdrawn: the next call runs to the end, with the same numbers
again = run(50.0, 1)
print("same" if np.array_equal(again.data, short.data) else "different", flush=True)
"""

#: wave synthesis: a record of 1e5 components x 1e6 samples with exact sin_cos (~1.5 h), and the
#: spectrum's autocorrelation at 100,000 long lags (~minutes)
LONG_WAVES = """
import numpy as np
from marine._core import waves

spec = waves.Spectrum.jonswap(3.0, 9.0)
field = waves.WaveField(spec, n_components=100_000, seed=1)
short = field.time_series(0.1, 50, recurrence=False).elevation
print("ready", flush=True)
try:
    if KIND == "time_series":
        field.time_series(0.1, 1_000_000, recurrence=False)
    else:
        spec.autocorrelation(np.linspace(100.0, 3000.0, 100_000))
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
again = field.time_series(0.1, 50, recurrence=False).elevation
print("same" if np.array_equal(again, short) else "different", flush=True)
"""

#: a QP allocation run over 1e7 demands (10-50 s; 240 MB of demands)
LONG_ALLOCATION = """
import numpy as np
from marine import dp

geometry = (np.array([-0.789, -0.789, 0.636]), np.array([-0.11, 0.11, 0.0]), np.array([21.9, 21.9, 10.0]))
alloc = dp.QpAllocator(*geometry, 0.1)
taus = np.tile([5.0, 2.0, 1.0], (10_000_000, 1))
short = alloc.run(taus[:50]).f
print("ready", flush=True)
try:
    alloc.run(taus)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
again = dp.QpAllocator(*geometry, 0.1).run(taus[:50]).f
print("same" if np.array_equal(again, short) else "different", flush=True)
"""

#: a fault campaign from the command line: the bundled one with 25x its seeds (~24,000 runs, minutes)
CLI_CAMPAIGN = """
import sys
import marine.cli
print("ready", flush=True)
marine.cli.main(["run", sys.argv[1], "--out", sys.argv[2], "--force"])
"""


def _interrupt(code: str, *args: str, delay: float = 0.5) -> tuple[int, str, str]:
    """Runs ``code`` in a child, sends SIGINT ``delay`` s after it prints ``ready``; (rc, out, err)."""
    p = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(code), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        # a child of a shell without job control would inherit SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert p.stdout is not None
    lines = []
    for line in p.stdout:
        lines.append(line)
        if line.strip() == "ready":
            break
    else:
        p.wait()
        pytest.fail(f"child ended before 'ready': {''.join(lines)} {p.stderr.read() if p.stderr else ''}")
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=AFTER_SIGNAL_S)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        pytest.fail(f"the child ignored SIGINT for {AFTER_SIGNAL_S} s: {out} {err}")
    return p.returncode, "".join(lines) + out, err


def test_ctrl_c_stops_a_long_simulation_and_the_next_call_runs() -> None:
    rc, out, err = _interrupt(LONG_SIMULATE)
    assert rc == 0, err
    assert out.split() == ["ready", "interrupted", "same"], (out, err)
    assert "PanicException" not in err and "panicked" not in err, err


@pytest.mark.parametrize("kind", ["time_series", "autocorrelation"])
def test_ctrl_c_stops_wave_synthesis(kind: str) -> None:
    rc, out, err = _interrupt(f"KIND = {kind!r}\n" + textwrap.dedent(LONG_WAVES))
    assert rc == 0, err
    assert out.split() == ["ready", "interrupted", "same"], (out, err)


def test_ctrl_c_stops_an_allocation_run() -> None:
    rc, out, err = _interrupt(LONG_ALLOCATION)
    assert rc == 0, err
    assert out.split() == ["ready", "interrupted", "same"], (out, err)


@pytest.mark.parametrize("delay", [0.5, 4.0])
def test_ctrl_c_during_a_campaign_ends_the_cli_with_interrupted(tmp_path: Path, delay: float) -> None:
    # 0.5 s: in the command's imports and set-up; 4 s: in the Rust campaign. Before, the latter's
    # pending KeyboardInterrupt surfaced in rust-numpy's first use of NumPy's C API after the
    # campaign, as a PanicException with a traceback, and the former escaped main() as a traceback
    from marine.config import bundled_scenarios

    text = bundled_scenarios()["fdi_campaign"].read_text(encoding="utf-8")
    big = tmp_path / "campaign.toml"
    big.write_text(re.sub(r"(?m)^n_seeds = 20\b", "n_seeds = 500", text, count=1), encoding="utf-8")
    assert "n_seeds = 500" in big.read_text(encoding="utf-8")
    rc, out, err = _interrupt(CLI_CAMPAIGN, str(big), str(tmp_path / "out"), delay=delay)
    assert rc == 130, (out, err)
    assert "interrupted" in out + err
    assert "Traceback" not in out + err and "Panic" not in out + err, (out, err)


# ----------------------------------------------------------------- progress of long calls


def _batch(n_seeds: int, duration: float) -> Any:
    from marine.dp import Pid
    from marine.sim import BasicEnvironment, simulate_batch
    from marine.vessels import Thrusters, Vessel3

    v = Vessel3.builtin("supply")
    th = Thrusters.supply_table_4_1(0.0, 0.0)
    env = BasicEnvironment(current_speed=0.3, bias_noise=[300.0, 300.0, 3e3])
    return simulate_batch(
        v,
        th,
        Pid.from_bandwidth(v, 0.08, h=0.5),
        env,
        np.array([[0.0, 5.0, -3.0, 0.2]]),
        seeds=np.arange(n_seeds),
        dt=0.1,
        control_dt=0.5,
        duration=duration,
    )


def test_progress_reports_every_job_of_a_batch_once_done() -> None:
    from marine import progress

    seen: list[tuple[int, int]] = []
    with progress.report(lambda done, total: seen.append((done, total))):
        _batch(64, 600.0)
    # counts only grow, never past the 64 announced jobs, and the last report is all of them
    assert seen and seen[-1] == (64, 64)
    assert all(t == 64 and 0 <= d <= 64 for d, t in seen)
    assert [d for d, _ in seen] == sorted({d for d, _ in seen})
    # cleared on leaving the block
    n = len(seen)
    _batch(4, 60.0)
    assert len(seen) == n


def test_nested_progress_blocks_restore_the_outer_callback() -> None:
    from marine import progress

    outer: list[tuple[int, int]] = []
    inner: list[tuple[int, int]] = []
    with progress.report(lambda d, t: outer.append((d, t))):
        with progress.report(lambda d, t: inner.append((d, t))):
            _batch(64, 600.0)
        assert inner and inner[-1] == (64, 64) and not outer
        _batch(32, 600.0)  # the outer block's callback reports again
    assert outer and outer[-1][1] == 32
    n = len(outer)
    _batch(4, 60.0)
    assert len(outer) == n


def test_a_raising_progress_callback_stops_the_call_and_the_next_call_runs() -> None:
    from marine import progress

    class StopError(Exception):
        pass

    def stop(done: int, total: int) -> None:
        raise StopError(f"{done}/{total}")

    with pytest.raises(StopError), progress.report(stop):
        _batch(64, 600.0)
    # the request to stop is withdrawn with the call: the same batch runs to the end, as before
    a, b = _batch(3, 60.0), _batch(3, 60.0)
    assert a.values.shape == (3, len(a.names))
    np.testing.assert_array_equal(a.values, b.values)


def test_set_progress_takes_a_callable_or_none() -> None:
    import marine
    from marine import _core

    with pytest.raises(marine.ConfigError, match="callback: expected a callable"):
        _core.parallel.set_progress(3)  # type: ignore[arg-type]
    _core.parallel.set_progress(None)
