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

from marine.runners import resolve_scenario

TITLE = "Støttefartøy σ — capability"


def _ascii_locale_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[bytes]:
    env = {**os.environ, "LC_ALL": "POSIX", "LANG": "POSIX", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0"}
    env.pop("PYTHONIOENCODING", None)
    env["MPLBACKEND"] = "Agg"
    return subprocess.run(
        [sys.executable, "-c", "from marine.cli import main; main()", *args],
        capture_output=True,
        timeout=600,
        check=False,
        cwd=cwd,
        env=env,
    )


def test_the_locale_really_is_ascii(tmp_path: Path) -> None:
    # the premise of the test below: without it the run would pass for the wrong reason
    env = {**os.environ, "LC_ALL": "POSIX", "LANG": "POSIX", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0"}
    code = "import locale; print(locale.getpreferredencoding(False))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert out.stdout.strip().lower().replace("-", "").replace("_", "") in ("ansix3.41968", "ascii", "usascii")


def test_a_non_ascii_scenario_runs_and_writes_utf8_under_an_ascii_locale(tmp_path: Path) -> None:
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
