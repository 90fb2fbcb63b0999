"""``marine vessel import`` on the bundled box barge (no Capytaine solve): the report's natural
periods against an independent root find on the same data, the fit table, the mass-property
options and the CLI's error conventions (one line, exit 2, nothing written)."""

from __future__ import annotations

import math
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from marine import cli
from marine.hydro import read_capytaine, write_wamit

BARGE = Path(str(resources.files("marine.data") / "hydro" / "box_barge.nc"))
#: Capytaine's B couplings of the bundled barge are asymmetric by up to 15 % (docs/decisions/hydro.md).
SYM = 0.2


def _marine(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        cli.main(list(args))
    err = capsys.readouterr().err
    code = exc.value.code
    return (code if isinstance(code, int) else 0), err


def _table(md: str, header: str) -> list[list[str]]:
    """Rows of the first Markdown table after the line ``header``."""
    lines = md.splitlines()
    start = lines.index(header)
    rows = []
    for ln in lines[start + 1 :]:
        if ln.startswith("|") and not ln.startswith("|---"):
            rows.append([c.strip() for c in ln.strip("|").split("|")])
        elif rows and not ln.startswith("|"):
            break
    return rows[1:]  # without the column names


def test_import_report_natural_periods_match_an_independent_root_find(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "barge"
    code, err = _marine(capsys, "vessel", "import", str(BARGE), "--out", str(out), "--symmetry-tol", "0.2")
    assert code == 0, err
    assert {"summary.md", "added_mass.png", "damping.png", "force_rao.png", "kernel.png"} <= {
        p.name for p in out.iterdir()
    }
    md = (out / "summary.md").read_text()
    rows = _table(md, "## Natural periods")
    d = read_capytaine(BARGE, symmetry_tol=SYM)
    w, a, m, c = d.omega, d.added_mass, d.m_rb, d.hydrostatic
    names = d.dof_names
    got = {r[0]: float(r[5]) for r in rows}
    # independent: root of f(w) = w^2 (M_ii + A_ii(w)) - C_ii, A linear in the data (brentq, not a fixed point)
    expected = {}
    for i in range(6):
        if c[i, i] <= 0:
            continue

        def f(x: float, i: int = i) -> float:
            return float(x * x * (m[i, i] + float(np.interp(x, w, a[:, i, i]))) - c[i, i])

        if f(w[0]) < 0 < f(w[-1]):
            expected[names[i]] = 2 * math.pi / brentq(f, w[0], w[-1], xtol=1e-14)
    assert set(expected) == {"heave", "roll", "pitch"} or set(expected) == set(got), (expected, got)
    assert set(got) == set(expected)
    for k, t in expected.items():
        assert got[k] == pytest.approx(t, rel=1e-5), k  # the table has 6 significant digits
    # heave of a wall-sided box without added mass would be 2 pi sqrt(T/g): the added mass lengthens it
    assert got["heave"] > 2 * math.pi * math.sqrt(2.0 / 9.81)
    fit = _table(md, "## Fluid memory")
    assert [r[0] for r in fit] == [f"{n}-{n}" for n in names]  # diagonals only by default
    for r in fit:
        assert 2 <= int(r[1]) <= 10
        assert float(r[2]) < 5e-2  # the default tolerance (the 5 % of the data)


def test_mass_options_replace_the_file_inertia(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "r"
    mass = 2.0e5
    code, err = _marine(
        capsys, "vessel", "import", str(BARGE), "--out", str(out), "--symmetry-tol", "0.2",
        "--mass", str(mass), "--cog", "0", "0", "0", "--radii-of-gyration", "3", "6", "6",
    )  # fmt: skip
    assert code == 0, err
    rows = {r[0]: r for r in _table((out / "summary.md").read_text(), "## Natural periods")}
    assert float(rows["heave"][2]) == pytest.approx(mass, rel=1e-5)
    assert float(rows["roll"][2]) == pytest.approx(mass * 9.0, rel=1e-5)


def test_wamit_stem_needs_mass_properties(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    d = read_capytaine(BARGE, symmetry_tol=SYM)
    write_wamit(d, tmp_path / "barge")
    out = tmp_path / "r"
    code, err = _marine(capsys, "vessel", "import", str(tmp_path / "barge"), "--out", str(out), "--symmetry-tol", "0.2")
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: vessel.mass:"), err
    assert "--mass" in lines[0]
    assert not out.exists()
    # with them: the report, and the same heave period as the NetCDF import with the same M_RB
    m = d.m_rb
    rg = [math.sqrt(m[3, 3] / m[0, 0]), math.sqrt(m[4, 4] / m[0, 0]), math.sqrt(m[5, 5] / m[0, 0])]
    code, err = _marine(
        capsys, "vessel", "import", str(tmp_path / "barge"), "--out", str(out), "--symmetry-tol", "0.2",
        "--mass", repr(float(m[0, 0])), "--cog", "0", "0", "0", "--radii-of-gyration", *map(repr, rg),
    )  # fmt: skip
    assert code == 0, err
    heave = {r[0]: r for r in _table((out / "summary.md").read_text(), "## Natural periods")}["heave"]
    wn = d.natural_frequency(2)
    assert wn is not None
    assert float(heave[5]) == pytest.approx(2 * math.pi / wn, rel=1e-5)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--mass", "1e5"], "vessel.cog: expected mass, cog and radii_of_gyration together, got only vessel.mass"),
        (["--mass", "1e5", "--cog", "0", "0", "0", "--radii-of-gyration", "1", "-1", "1"], "vessel.radii_of_gyration"),
        # the scenario sections' bounds (a CG of 1e300 m overflowed m x_g^2: a NaN eigenvalue)
        (
            ["--mass", "1e5", "--cog", "1e300", "0", "0", "--radii-of-gyration", "1", "1", "1"],
            "vessel.cog[0]: expected a finite number in [-10000, 10000], got 1e+300",
        ),
        (
            ["--mass", "1e5", "--cog", "0", "0", "0", "--radii-of-gyration", "1e-300", "1", "1"],
            "vessel.radii_of_gyration[0]: expected a finite number in [0.01, 10000], got 1e-300",
        ),
        (["--tol", "2"], "expected a finite number in"),
        (["--max-order", "11"], "expected an integer in 2..10"),
    ],
)
def test_bad_options_are_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], needle: str
) -> None:
    out = tmp_path / "r"
    code, err = _marine(capsys, "vessel", "import", str(BARGE), "--out", str(out), "--symmetry-tol", "0.2", *args)
    assert code == 2, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert needle in lines[0]
    assert not out.exists()


def test_missing_file_and_failed_fit_leave_nothing(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "r"
    code, err = _marine(capsys, "vessel", "import", str(tmp_path / "nope"), "--out", str(out))
    assert code == 2 and re.match(r"error: vessel\.hydro: expected a Capytaine \.nc file", err), err
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"not a netcdf file")
    code, err = _marine(capsys, "vessel", "import", str(bad), "--out", str(out))
    assert code == 2 and re.match(r"error: vessel\.hydro '.*bad\.nc': capytaine\.file: expected a NetCDF", err), err
    bad.unlink()
    code, err = _marine(
        capsys,
        "vessel",
        "import",
        str(BARGE),
        "--out",
        str(out),
        "--symmetry-tol",
        "0.2",
        "--max-order",
        "2",
        "--tol",
        "1e-6",
    )
    assert code == 2, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert not out.exists() and not any(tmp_path.iterdir())


def test_default_symmetry_tolerance_refuses_the_barge_and_says_which_option(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "r"
    code, err = _marine(capsys, "vessel", "import", str(BARGE), "--out", str(out))
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "expected a symmetric matrix within 0.05" in lines[0], err
    assert "vessel.symmetry_tol = 0.05" in lines[0]
    assert not out.exists()


def test_bundled_database_by_name_and_a_local_file_wins(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from marine import ConfigError
    from marine.hydro.vessel import load_hydro

    monkeypatch.chdir(tmp_path)
    by_name = load_hydro("box_barge", symmetry_tol=0.2)
    by_path = read_capytaine(BARGE, symmetry_tol=0.2)
    assert np.array_equal(np.asarray(by_name.omega), np.asarray(by_path.omega))
    assert np.array_equal(np.asarray(by_name.added_mass), np.asarray(by_path.added_mass))
    # a file of that name in the working folder is read instead (here: not NetCDF, so refused)
    (tmp_path / "box_barge.nc").write_bytes(b"not a netcdf file")
    with pytest.raises(ConfigError, match="box_barge.nc"):
        load_hydro("box_barge.nc", symmetry_tol=0.2)
