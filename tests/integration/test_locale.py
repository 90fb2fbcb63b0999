"""The command line under a locale whose encoding is not UTF-8 (Windows' cp1252, a POSIX/C
locale without UTF-8 coercion): a scenario with non-ASCII text still runs, and the Markdown it
writes is UTF-8. Found by running with ``LC_ALL=POSIX PYTHONUTF8=0 PYTHONCOERCECLOCALE=0``: the
capability report was written in the locale's encoding (ASCII) and ``marine run`` ended with a
``UnicodeEncodeError`` traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from marine.runners import resolve_scenario

TITLE = "Støttefartøy σ — capability"


#: The child's environment: the POSIX locale, no UTF-8 mode, no coercion to C.UTF-8.
ASCII_ENV = {"LC_ALL": "POSIX", "LANG": "POSIX", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0", "MPLBACKEND": "Agg"}


def _env() -> dict[str, str]:
    env = {**os.environ, **ASCII_ENV}
    env.pop("PYTHONIOENCODING", None)
    return env


def _ascii_locale_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run(
        [sys.executable, "-c", "from marine.cli import main; main()", *args],
        capture_output=True,
        timeout=600,
        check=False,
        cwd=cwd,
        env=_env(),
    )


def _child_encoding() -> str:
    code = "import locale; print(locale.getpreferredencoding(False))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), check=True)
    return out.stdout.strip().lower().replace("-", "").replace("_", "")


def test_a_non_ascii_scenario_runs_and_writes_utf8_under_an_ascii_locale(tmp_path: Path) -> None:
    # the premise: without it the run would pass for the wrong reason (glibc's POSIX locale is
    # ASCII; a system whose POSIX locale is UTF-8, as macOS's, cannot make the case)
    if _child_encoding() not in ("ansix3.41968", "ascii", "usascii"):
        pytest.skip(f"the POSIX locale here is {_child_encoding()!r}, not ASCII")
    text = resolve_scenario("capability_cybership3").read_text(encoding="utf-8")
    lines = [f'title = "{TITLE}"' if line.startswith("title = ") else line for line in text.splitlines()]
    assert any(line == f'title = "{TITLE}"' for line in lines)
    (tmp_path / "cap.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    for args in (("validate", "cap.toml"), ("run", "cap.toml", "--out", "out")):
        r = _ascii_locale_cli(*args, cwd=tmp_path)
        assert r.returncode == 0, r.stderr.decode("utf-8", "replace")
        assert b"Traceback" not in r.stderr
    summaries = list((tmp_path / "out").glob("*.md"))
    assert summaries, sorted(p.name for p in (tmp_path / "out").iterdir())
    assert any(TITLE in p.read_bytes().decode("utf-8") for p in summaries)
