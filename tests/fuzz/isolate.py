"""Run fuzz cases in a persistent worker process with a memory limit and a per-case time limit.

An abort (e.g. a Rust allocation failure, exit 134), a segfault or a hang inside a case must be a
test failure that names the case, not a lost test run. :class:`Isolated` keeps one worker
subprocess (``_worker.py``) alive across cases, so the interpreter and ``marine`` are imported once;
when a case kills the worker or exceeds its time limit, the case is reported as ``crash`` or
``hang`` and a fresh worker is started for the next case.

The worker runs with ``RLIMIT_AS`` set (so a runaway allocation fails inside the case rather than
taking the machine down) and with one BLAS thread.
"""

from __future__ import annotations

import os
import pickle
import re
import resource
import select
import signal
import struct
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

WORKER = Path(__file__).with_name("_worker.py")

Status = Literal["ok", "raised", "exit", "crash", "hang"]


@dataclass(frozen=True)
class Outcome:
    """What one case did.

    ``status``: ``ok`` (returned; ``nonfinite`` names the first non-finite number in the result,
    if any), ``raised`` (an exception: ``exc_type``, ``is_marine_error``, ``message``), ``exit``
    (``SystemExit`` with ``exit_code``), ``crash`` (the worker died: ``exit_code`` is its return
    code, negative for a signal) or ``hang`` (no answer within the time limit).
    """

    status: Status
    exc_type: str | None = None
    is_marine_error: bool = False
    message: str = ""
    exit_code: int | None = None
    nonfinite: str | None = None
    stdout: str = ""
    stderr: str = ""
    traceback: str = ""
    seconds: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def clean(self) -> bool:
        """A finite result or a MarineError (the fuzz property of issue 14)."""
        if self.status == "ok":
            return self.nonfinite is None
        return self.status == "raised" and self.is_marine_error


def _limits(mem_bytes: int) -> None:  # runs in the child between fork and exec
    resource.setrlimit(resource.RLIMIT_AS, (mem_bytes, mem_bytes))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


class Isolated:
    """A worker subprocess that runs cases one by one under a memory and time limit.

    Parameters
    ----------
    mem_bytes : address-space limit of the worker, bytes (default 3 GiB)
    timeout : seconds one case may take before it counts as a hang
    start_timeout : seconds the worker may take to start (import marine)
    """

    def __init__(self, mem_bytes: int = 3 << 30, timeout: float = 30.0, start_timeout: float = 120.0) -> None:
        self.mem_bytes = mem_bytes
        self.timeout = timeout
        self.start_timeout = start_timeout
        self.proc: subprocess.Popen[bytes] | None = None
        self.restarts = 0
        self.cases = 0

    # -- process management -------------------------------------------------------------------
    def _start(self) -> subprocess.Popen[bytes]:
        env = dict(os.environ)
        env.update(
            OPENBLAS_NUM_THREADS="1",
            OMP_NUM_THREADS="1",
            MKL_NUM_THREADS="1",
            RAYON_NUM_THREADS="2",
            MPLBACKEND="Agg",
            PYTHONFAULTHANDLER="0",
        )
        mem = self.mem_bytes
        proc = subprocess.Popen(  # noqa: S603 - our own interpreter and script
            [sys.executable, str(WORKER)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
            preexec_fn=lambda: _limits(mem),  # noqa: PLW1509 - no threads are started before this
        )
        ready = self._read(proc, self.start_timeout)
        if not isinstance(ready, bytes) or ready != b"":
            self._kill(proc)
            raise RuntimeError(f"fuzz worker did not start (got {ready!r})")
        return proc

    @staticmethod
    def _kill(proc: subprocess.Popen[bytes]) -> None:
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
        proc.wait()
        for stream in (proc.stdin, proc.stdout):
            if stream is not None:
                stream.close()

    @staticmethod
    def _read(proc: subprocess.Popen[bytes], timeout: float) -> bytes | Literal["eof", "timeout"]:
        """One length-prefixed message, or why there is none."""
        assert proc.stdout is not None
        fd = proc.stdout.fileno()
        deadline = time.monotonic() + timeout
        buf = b""
        need = 8
        size: int | None = None
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return "timeout"
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                return "timeout"
            chunk = os.read(fd, max(need - len(buf), 1 << 16))
            if not chunk:
                return "eof"
            buf += chunk
            if size is None and len(buf) >= 8:
                (size,) = struct.unpack("<Q", buf[:8])
                buf = buf[8:]
                need = size
            if size is not None and len(buf) >= size:
                return buf[:size]

    def close(self) -> None:
        """Stop the worker."""
        if self.proc is not None:
            self._kill(self.proc)
            self.proc = None

    def __enter__(self) -> Isolated:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- cases --------------------------------------------------------------------------------
    def _submit(self, kind: str, payload: dict[str, Any], timeout: float | None) -> Outcome:
        if self.proc is None or self.proc.poll() is not None:
            if self.proc is not None:
                self._kill(self.proc)
                self.restarts += 1
            self.proc = self._start()
        proc = self.proc
        assert proc.stdin is not None
        data = pickle.dumps((kind, payload))
        t0 = time.monotonic()
        self.cases += 1
        try:
            proc.stdin.write(struct.pack("<Q", len(data)) + data)
            proc.stdin.flush()
        except BrokenPipeError:
            pass
        reply = self._read(proc, self.timeout if timeout is None else timeout)
        seconds = time.monotonic() - t0
        if not isinstance(reply, bytes):
            if reply == "eof":
                try:  # the worker closed its end: it is dying, collect its return code
                    proc.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    pass
            self._kill(proc)
            self.proc = None
            self.restarts += 1
            if reply == "timeout":
                return Outcome(status="hang", seconds=seconds)
            return Outcome(status="crash", exit_code=proc.returncode, seconds=seconds)
        fields = pickle.loads(reply)  # noqa: S301 - from our own worker
        return Outcome(seconds=seconds, **fields)

    def call(self, target: str, *args: Any, timeout: float | None = None, **kwargs: Any) -> Outcome:
        """Call ``module:qualname`` (e.g. ``"marine._core:Spectrum.jonswap"``) with the arguments."""
        return self._submit("call", {"target": target, "args": args, "kwargs": kwargs}, timeout)

    def exec(self, code: str, timeout: float | None = None, **namespace: Any) -> Outcome:
        """Run ``code`` with ``namespace`` as globals; the value left in ``result`` is checked."""
        return self._submit("exec", {"code": code, "namespace": namespace}, timeout)


def violation(outcome: Outcome, nonfinite_ok: re.Pattern[str] | None = None) -> str | None:
    """Why an outcome breaks the API fuzz property (None if it holds): a finite result (or one
    whose only non-finite value is at a path ``nonfinite_ok`` matches: a documented meaning), or
    a MarineError whose message names a field (``"<field>: expected ..."``, or its context)."""
    if outcome.status == "ok":
        if outcome.nonfinite is None:
            return None
        ok = nonfinite_ok is not None and nonfinite_ok.fullmatch(outcome.nonfinite)
        return None if ok else "silent non-finite value"
    if outcome.status == "raised" and outcome.is_marine_error:
        return None if re.match(r"^\S[^:]*:", outcome.message) else "MarineError without a field name"
    return outcome.status


def describe(case: object, outcome: Outcome) -> str:
    """One paragraph for an assertion message: the case and what went wrong."""
    text = f"case {case!r}: {outcome.status}"
    if outcome.status == "raised":
        text += f" {outcome.exc_type}: {outcome.message}\n{outcome.traceback}"
    elif outcome.status in ("crash", "exit"):
        text += f" (exit code {outcome.exit_code})"
    elif outcome.nonfinite:
        text += f" (non-finite value at {outcome.nonfinite})"
    return text
