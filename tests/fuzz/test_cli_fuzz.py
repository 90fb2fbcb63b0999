"""Fuzz of the command line: random argument lists for every ``marine`` command.

Property: ``marine.cli.main(argv)`` ends in ``SystemExit`` with code 0 (done) or 2 (refused: a
usage error, a ``MarineError`` or an OS error), never with another exception, a crash, a hang or
code 1. A refusal says why in one ``error: ...`` line (or prints the help text when the command is
missing); nothing it prints is a traceback or a Rust panic. A refused command leaves no ``--out``
folder behind, and a finished one leaves the folder it named.

Each argument list is a command, then up to six tokens drawn from the command's options and a
list of odd values (empty, negative, huge, NaN, non-ASCII, paths to devices and folders, list
syntax); the scenario argument is a real file (the tiny DP sweep of the sweep tests, that file
with one line changed, the imported box barge), a bundled name, or an odd value. Slow commands
are left out: ``reproduce`` runs with ``--list`` only, ``capability`` without ``--time-domain``.
Each case runs ``main`` in the isolated worker of :mod:`isolate`, in a fresh working folder (the
commands' default ``--out`` folders are relative). Seeded: ``MARINE_FUZZ_SEED``;
``MARINE_FUZZ_CLI`` cases.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, note, seed, settings
from hypothesis import strategies as st

from .isolate import Isolated, describe

pytestmark = pytest.mark.slow

FUZZ_SEED = int(os.environ.get("MARINE_FUZZ_SEED", "20261216"))
N_CASES = int(os.environ.get("MARINE_FUZZ_CLI", "40"))

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "tests" / "data" / "tiny_dp_sweep.toml"
BARGE = ROOT / "python" / "marine" / "data" / "hydro" / "box_barge.nc"

# every command with the options it takes (``--out`` is replaced by a path in the case's folder)
COMMANDS: dict[tuple[str, ...], list[str]] = {
    ("run",): ["--out", "-o", "--seed", "--force", "--help"],
    ("validate",): ["--seed", "--help"],
    ("reproduce",): ["--out", "--help"],
    ("sweep",): ["--out", "--workers", "--batch-size", "--resume", "--no-resume", "--only", "--help"],
    ("capability",): ["--out", "--failures", "--no-failures", "--threads", "--step-deg", "--seeds", "--help"],
    ("scenarios",): ["--help"],
    ("vessel",): ["--help"],
    ("vessel", "import"): [
        "--out", "--mass", "--cog", "--radii-of-gyration", "--tol", "--max-order",
        "--coupling-threshold", "--symmetry-tol", "--force", "--help",
    ],
    (): ["--help"],
    ("bogus",): [],
}  # fmt: skip

ODD_PATHS = ["/", "/dev/null", "/dev/zero", "/proc/self/mem", "../..", "missing.toml", "tcp://127.0.0.1:1"]
ODD = [
    "", "-1", "0", "1", "3", "-0", "2.5", "1e400", "nan", "inf", "-inf", "9" * 30, "0x10", "1_000",
    "x", "é", "\u202e", "a,b", "1,2,3", "[1]", "{}", "--", "-", "~", "*", "%s%n", "-o", *ODD_PATHS,
]  # fmt: skip

# the commands whose finished run leaves the --out folder
WRITERS = {("run",), ("sweep",), ("capability",), ("vessel", "import")}

# the scenario / file argument of each command; "tiny*" and "barge" are written into the case folder
POSITIONAL: dict[str, list[str]] = {
    "run": ["tiny", "tiny*", "folder", "binary"],
    "validate": ["tiny", "tiny*", "dp_supply_station_keeping", "fdi_campaign", "capability_osv", "folder"],
    "sweep": ["tiny", "tiny*", "sea_state_rough", "binary"],
    "capability": ["capability_barge", "tiny", "binary"],
    "import": ["barge", "barge.1", "tiny", "folder"],
}

CASE = """
import os

from marine import cli

os.chdir(cwd)
cli._DEBUG[0] = False
cli.main(argv)
"""


def _mutate(text: str, line: int, value: str) -> str:
    """The TOML text with the value of its ``line``-th ``key = value`` line replaced."""
    lines = text.splitlines()
    keyed = [i for i, ln in enumerate(lines) if re.match(r"^\s*[\"\w.]+\s*=", ln)]
    i = keyed[line % len(keyed)]
    key = lines[i].split("=", 1)[0]
    lines[i] = f"{key}= {value}"
    return "\n".join(lines) + "\n"


TOML_VALUES = ["-1", "0", "1e400", "nan", '"x"', "[]", "{}", "1e-320", "true", "9" * 25, '"é"', "[[1]]"]


@st.composite
def argv_cases(draw: st.DrawFn) -> tuple[tuple[str, ...], list[str], int, str]:
    """(command, tokens, mutated line, its new value) of one case."""
    cmd = draw(st.sampled_from(sorted(COMMANDS)))
    options = COMMANDS[cmd]
    tokens: list[str] = []
    leaf = cmd[-1] if cmd else ""
    if leaf in POSITIONAL and draw(st.integers(0, 9)) < 8:
        tokens.append(draw(st.sampled_from(POSITIONAL[leaf])))
    for _ in range(draw(st.integers(0, 6))):
        if options and draw(st.booleans()):
            tokens.append(draw(st.sampled_from(options)))
        tokens.append(draw(st.sampled_from(ODD)))
    return cmd, tokens, draw(st.integers(0, 1000)), draw(st.sampled_from(TOML_VALUES))


def _argv(
    cmd: tuple[str, ...], tokens: list[str], work: Path, line: int, value: str
) -> tuple[list[str], list[Path], Path | None]:
    """The argument list with files written into ``work``, the new ``--out`` folders it names, and
    the one the command writes to (the last ``--out``; None when that is an odd value)."""
    outs: list[Path] = []
    final: Path | None = None
    argv = list(cmd)
    for k, tok in enumerate(tokens):
        if tok == "tiny":
            tok = str(TINY)
        elif tok == "tiny*":
            f = work / "mutated.toml"
            f.write_text(_mutate(TINY.read_text(), line, value))
            tok = str(f)
        elif tok in ("barge", "barge.1"):
            tok = str(BARGE) if tok == "barge" else str(work / "missing_stem")
        elif tok == "folder":
            tok = str(work)
        elif tok == "binary":
            f = work / "binary.toml"
            f.write_bytes(bytes(range(256)))
            tok = str(f)
        elif argv[-1:] in (["--out"], ["-o"]):
            final = None
            if tok not in ODD_PATHS:
                tok = str(work / f"out{k}{tok}".replace("/", "_"))
                outs.append(final := Path(tok))
        argv.append(tok)
    if cmd == ("reproduce",) and "--help" not in argv:
        argv.append("--list")  # the sections themselves take minutes; their own tests run them
    return argv, outs, final


@seed(FUZZ_SEED + 30)
@settings(
    max_examples=N_CASES,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(case=argv_cases())
def test_every_command_line_exits_0_or_2_with_one_error_line(
    isolated: Isolated,
    tmp_path_factory: pytest.TempPathFactory,
    case: tuple[tuple[str, ...], list[str], int, str],
) -> None:
    cmd, tokens, line, value = case
    work = tmp_path_factory.mktemp("cli")
    argv, outs, final = _argv(cmd, tokens, work, line, value)
    note(f"marine {' '.join(argv)}")
    res = isolated.exec(CASE, timeout=180.0, argv=argv, cwd=str(work))
    wrote = res.exit_code == 0 and final is not None and final.is_dir()
    event(f"exit {res.exit_code}{' (--out written)' if wrote else ''}" if res.status == "exit" else res.status)
    what = describe(argv, res) + f"\nstderr: {res.stderr[-1500:]}"
    assert res.status == "exit", what
    assert res.exit_code in (0, 2), what
    printed = res.stdout + res.stderr
    assert "Traceback" not in printed and "panicked" not in printed, what
    if res.exit_code == 2:
        last = [ln for ln in res.stderr.splitlines() if ln.strip()][-1:] or [""]
        assert last[0].startswith("error: ") or "Usage: marine" in printed, what
        for out in outs:
            assert not out.exists() or not any(out.iterdir()), f"{what}\n{out} left behind"
    elif final is not None and "--help" not in argv and cmd in WRITERS:
        assert final.is_dir() and any(final.iterdir()), f"{what}\n{final} not written"


def test_the_property_sees_a_finished_and_a_refused_run(isolated: Isolated, tmp_path: Path) -> None:
    # the harness observes both outcomes of a real command: done (0, the folder written) and
    # refused (2, one error line naming the option, no folder)
    argv, outs, final = _argv(("run",), ["tiny", "--out", "r"], tmp_path, 0, "")
    assert argv == ["run", str(TINY), "--out", str(tmp_path / "out2r")] and outs == [final]
    done = isolated.exec(CASE, timeout=180.0, argv=argv, cwd=str(tmp_path))
    assert (done.status, done.exit_code) == ("exit", 0), describe(argv, done)
    assert final is not None and (final / "summary.md").is_file()
    argv, outs, final = _argv(("run",), ["tiny", "--seed", "-1", "--out", "s"], tmp_path, 0, "")
    refused = isolated.exec(CASE, timeout=180.0, argv=argv, cwd=str(tmp_path))
    assert (refused.status, refused.exit_code) == ("exit", 2), describe(argv, refused)
    assert refused.stderr.strip().startswith("error: ") and "--seed" in refused.stderr
    assert final is not None and not final.exists()
