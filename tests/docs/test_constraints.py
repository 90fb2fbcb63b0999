"""constraints.txt, the package set `make demo` and `make check` install (docs/decisions/reliability.md).

pip refuses a constraint that contradicts a requirement only when it installs, on a fresh machine,
with a resolver error naming neither file. These tests say it first: every pin must satisfy every
range of ``pyproject.toml`` that names the same package, every package the project asks for directly
must be pinned (else a fresh clone would take the newest release of it), and the Makefile must hand
the file to pip.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[2]


def _pins() -> dict[str, Version]:
    pins: dict[str, Version] = {}
    for n, line in enumerate((ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, sep, version = line.partition("==")
        assert sep and version, f"constraints.txt line {n}: {line!r} is not 'name==version'"
        key = canonicalize_name(name)
        assert key not in pins, f"constraints.txt line {n}: {name} pinned twice"
        pins[key] = Version(version)
    return pins


def _requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    reqs = list(project["project"]["dependencies"])
    for extra in project["project"]["optional-dependencies"].values():
        reqs += extra
    reqs += project["build-system"]["requires"]
    return [Requirement(r) for r in reqs]


def test_every_pin_satisfies_every_range_of_pyproject() -> None:
    pins = _pins()
    bad = [
        f"{r} (pinned {pins[canonicalize_name(r.name)]})"
        for r in _requirements()
        if canonicalize_name(r.name) in pins
        and not r.specifier.contains(pins[canonicalize_name(r.name)], prereleases=True)
    ]
    assert not bad, f"constraints.txt contradicts pyproject.toml: {bad}; run `make constraints`"


def test_every_direct_requirement_is_pinned() -> None:
    pins = _pins()
    missing = sorted({r.name for r in _requirements() if canonicalize_name(r.name) not in pins})
    assert not missing, f"not in constraints.txt (a fresh clone would take the newest release): {missing}"


def test_the_makefile_hands_the_file_to_pip() -> None:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert re.search(r"^CONSTRAINTS \?= constraints\.txt$", makefile, re.M)
    assert re.search(r"^export PIP_CONSTRAINT := \$\(abspath \$\(CONSTRAINTS\)\)$", makefile, re.M)
    # the refresh target and the oldest-releases run are the only places that run pip without it
    unconstrained = [line for line in makefile.splitlines() if "env -u PIP_CONSTRAINT" in line]
    assert unconstrained and all("$(CVENV)" in line or "$(OVENV)" in line for line in unconstrained)
