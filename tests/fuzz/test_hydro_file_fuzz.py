"""Fuzz of the user's own BEM files: damaged WAMIT output and Capytaine NetCDF datasets.

Property (issue 14, for the files of issue 18): reading a database and building what every hydro
path builds from it (natural periods, the fluid-memory fit, the 3-DOF DP vessel, the mean drift
in a sea state, the motion-RAO table of a ``.4``) either gives finite numbers or raises a
``MarineError``; ``marine vessel import`` ends with exit code 0 or with exit code 2 and one
``error: ...`` line. A traceback, another exception type, a crash of the process (the NetCDF/HDF5
C library reads the damaged bytes), a hang or a non-finite number is a failure.

Bases: the bundled Capytaine box barge (``marine/data/hydro/box_barge.nc``), and the same database
written as WAMIT output (``.1``, ``.3``, ``.hst``, ``.8``) by :func:`marine.hydro.write_wamit`, with a
``.4`` of its motion RAOs (read by the ``motion_rao_source = "file"`` path).

* WAMIT: one to three text mutations of one file: a token replaced (non-finite, huge, tiny,
  fractional or out-of-range mode numbers, words, empty), a line deleted, duplicated, moved or cut
  short, columns added, a file emptied, truncated, replaced by random or non-UTF-8 bytes.
* Capytaine: structural mutations through xarray (a variable dropped, non-finite or huge values,
  words or arrays where numbers belong, frequencies negative, duplicated or unsorted, a DOF label
  renamed, a dimension cut to one entry)
  written back with the same engine, and byte-level damage behind the header (flipped bytes, a
  zeroed block, truncation).

Each case runs in the isolated worker of :mod:`isolate` (3 GiB address-space limit, a time limit
per case). The reader opens a NetCDF file in a child process under its own time limit
(``marine.hydro.capytaine._open_netcdf``): found here, 16 zeroed bytes at offset 2358 of the
barge's file make the NetCDF library loop for ever. Seeded: ``MARINE_FUZZ_SEED`` (default below);
``MARINE_FUZZ_HYDRO`` cases per test.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, note, seed, settings
from hypothesis import strategies as st

from .isolate import Isolated, Outcome, describe

pytestmark = pytest.mark.slow

FUZZ_SEED = int(os.environ.get("MARINE_FUZZ_SEED", "20261216"))
N_CASES = int(os.environ.get("MARINE_FUZZ_HYDRO", "60"))

BARGE = Path(__file__).resolve().parents[2] / "python" / "marine" / "data" / "hydro" / "box_barge.nc"
#: The barge's rigid-body mass as ``marine vessel import`` options (WAMIT files carry none).
MASS_ARGS = ["--mass", "320000", "--cog", "0", "0", "0", "--radii-of-gyration", "3", "6", "6"]
WAMIT_EXT = (".1", ".3", ".hst", ".8", ".4")

# what the worker builds from a database: the computations of every hydro path, no plots
BUILD = """
import numpy as np
from marine._core.hydro import FluidMemory
from marine.hydro.vessel import horizontal_vessel, load_hydro, mass_matrix, mean_drift_load, natural_periods

m_rb = None if not wamit else mass_matrix(320000.0, (0.0, 0.0, 0.0), (3.0, 6.0, 6.0))
data = load_hydro(path, m_rb=m_rb, symmetry_tol=0.2)
periods = natural_periods(data)
fm = FluidMemory(data, max_order=8, tol=0.2)
w = np.asarray(data.omega)
kernel = fm.kernel(np.geomspace(w[0], w[-1], 8))
vessel = horizontal_vessel(data, length=20.0)
drift = mean_drift_load(data, 2.0, 8.0) if data.drift is not None else None
rao = None
if wamit:
    from pathlib import Path

    from marine.hydro.runner import motion_rao_table

    table, _ = motion_rao_table(Path(path))
    rao = [table.interpolate(x, chi) for x in (0.3, 0.8, 1.5) for chi in (0.0, 1.0, 3.0)]
result = (periods, kernel, np.asarray(vessel.M), np.asarray(vessel.D), drift, rao)
"""


# --------------------------------------------------------------------------- bases


def _bases() -> dict[str, Any]:
    """The WAMIT files' text (by extension) and the NetCDF bytes of the bundled barge."""
    import tempfile

    from marine._core.hydro import HydroData
    from marine.hydro import read_capytaine, write_wamit

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        b = read_capytaine(BARGE, symmetry_tol=0.2)
        re, im = b.excitation
        # the barge has no drift: a made-up one (finite, the shape of |X|^2) so that the .8 reader is fuzzed too
        drift = -1e-3 * (np.asarray(re) ** 2 + np.asarray(im) ** 2) / (b.rho * b.g * 20.0)
        with_drift = HydroData(
            b.omega, b.heading, b.added_mass, b.damping, b.added_mass_inf, b.hydrostatic, b.m_rb, re, im,
            drift=drift, rho=b.rho, g=b.g, depth=b.depth, reference_point=b.reference_point, symmetry_tol=0.2,
        )  # fmt: skip
        write_wamit(with_drift, d / "barge")
        # a .4 (motion RAO, WAMIT's axes and heading, ULEN = 1) of the barge's own solve
        rao_re, rao_im = (np.asarray(x) for x in b.motion_rao(np.diag([1e4, 1e4, 1e5, 1e6, 1e7, 1e7])))
        sign = np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
        beta = np.degrees(np.mod(np.pi - np.asarray(b.heading), 2.0 * np.pi))
        rows = []
        for a, w in enumerate(np.asarray(b.omega)):
            for k, bk in enumerate(beta):
                for i in range(6):
                    x = complex(rao_re[a, k, i], rao_im[a, k, i]) * sign[i]
                    rows.append(f"{2 * np.pi / w:.17e} {bk:.17e} {i + 1} {abs(x):.17e} 0.0 {x.real:.17e} {x.imag:.17e}")
        (d / "barge.4").write_text("\n".join(rows) + "\n")
        wamit = {ext: (d / f"barge{ext}").read_text() for ext in WAMIT_EXT if (d / f"barge{ext}").is_file()}
    assert set(wamit) == set(WAMIT_EXT), sorted(wamit)
    return {"wamit": wamit, "nc": BARGE.read_bytes()}


BASES = _bases()


TOKENS = [
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "-1",
    "7",
    "1.5",
    "0.5",
    "1e12",
    "abc",
    "",
    "1e999",
    "0x10",
    "1_000",
    "9" * 400,
]


WAMIT_OPS = ["token", "token", "token", "delete", "duplicate", "move", "cut", "columns", "empty", "bytes", "latin1"]


@st.composite
def wamit_case(draw: st.DrawFn) -> list[tuple[Any, ...]]:
    """One to three mutations ``(file extension, op, u, v, token, n, blob)``, applied by
    :func:`apply_wamit` (``u``, ``v`` in [0, 1) pick lines and positions; the case's repr stays small)."""
    unit = st.floats(0.0, 1.0, exclude_max=True)
    return [
        (
            draw(st.sampled_from(WAMIT_EXT)),
            draw(st.sampled_from(WAMIT_OPS)),
            draw(unit),
            draw(unit),
            draw(st.sampled_from(TOKENS)),
            draw(st.integers(1, 40)),
            draw(st.binary(min_size=1, max_size=64)),
        )
        for _ in range(draw(st.integers(1, 3)))
    ]


def apply_wamit(ops: list[tuple[Any, ...]]) -> dict[str, bytes]:
    """The four files' bytes after the mutations of :func:`wamit_case`."""
    files = {ext: t.encode() for ext, t in BASES["wamit"].items()}
    for ext, op, u, v, token, n, blob in ops:
        raw = files[ext]
        lines = raw.decode("utf-8", errors="replace").splitlines()
        if op in ("empty", "bytes", "latin1") or not lines:
            if op == "empty":
                files[ext] = b""
            elif op == "bytes":
                at = int(u * (len(raw) + 1))
                files[ext] = raw[:at] + blob + raw[at + 8 :]
            elif op == "latin1":
                files[ext] = raw + "\n1.0 1 1 é\n".encode("latin-1")
            continue
        i = int(u * len(lines))
        parts = lines[i].split()
        if op == "token" and parts:
            parts[int(v * len(parts))] = token
            lines[i] = " ".join(parts)
        elif op == "delete":
            del lines[i]
        elif op == "duplicate":
            lines.insert(int(v * (len(lines) + 1)), lines[i])
        elif op == "move":
            moved = lines.pop(i)
            lines.insert(int(v * (len(lines) + 1)), moved)
        elif op == "cut" and parts:
            lines[i] = " ".join(parts[: int(v * len(parts))])
        elif op == "columns":
            lines[i] += " " + " ".join([TOKENS[int(v * 13)]] * n)
        files[ext] = ("\n".join(lines) + "\n").encode()
    return files


@st.composite
def nc_case(draw: st.DrawFn) -> tuple[str, Any]:
    """("bytes", (op, positions)) of damage behind the header (:func:`damage_nc`) or ("struct",
    (variable, op, seed)) of one xarray mutation (``MUTATE_NC``)."""
    if draw(st.booleans()):
        size = len(BASES["nc"])
        op = draw(st.sampled_from(["flip", "flip", "zero", "truncate"]))
        if op == "truncate":
            return "bytes", (op, [draw(st.integers(8, size - 1))])
        if op == "zero":
            return "bytes", (op, [draw(st.integers(8, size - 1)), draw(st.sampled_from([16, 512, 4096]))])
        n = draw(st.sampled_from([1, 4, 32]))
        return "bytes", (op, [draw(st.integers(8, size - 1)) * 8 + draw(st.integers(0, 7)) for _ in range(n)])
    var = draw(
        st.sampled_from(
            ["added_mass", "radiation_damping", "hydrostatic_stiffness", "inertia_matrix", "diffraction_force",
             "Froude_Krylov_force", "omega", "wave_direction", "drift_force", "rho", "g", "water_depth",
             "forward_speed", "rotation_center"]
        )
    )  # fmt: skip
    ops = ["drop", "nan", "inf", "huge", "negative", "zero", "duplicate", "reverse", "label", "cut", "string", "array"]
    op = draw(st.sampled_from(ops))
    return "struct", (var, op, draw(st.integers(0, 10_000)))


def damage_nc(op: str, at: list[int]) -> bytes:
    """The barge's NetCDF bytes truncated at ``at[0]``, zeroed over ``at[1]`` bytes from ``at[0]``,
    or with the bits ``at`` (byte * 8 + bit) flipped."""
    data = bytearray(BASES["nc"])
    if op == "truncate":
        return bytes(data[: at[0]])
    if op == "zero":
        data[at[0] : at[0] + at[1]] = bytes(len(data[at[0] : at[0] + at[1]]))
        return bytes(data)
    for b in at:
        data[b // 8] ^= 1 << (b % 8)
    return bytes(data)


# --------------------------------------------------------------------------- the property

FINITE_LINE = re.compile(r"^\s+\S+ = (\S+)$")


def _check_api(res: Outcome, what: str) -> None:
    note(f"outcome: {describe(what, res)}")
    event(res.status if res.status != "raised" else f"raised {res.exc_type}")
    assert res.clean, describe(what, res)


def _check_cli(res: Outcome, what: str, out: Path) -> None:
    note(f"outcome: {describe(what, res)}\nstderr:\n{res.stderr}")
    assert res.status == "exit", describe(what, res)
    assert res.exit_code in (0, 2), f"exit code {res.exit_code}: {res.stderr}"
    text = res.stderr + res.stdout
    assert "Traceback" not in text and "panicked" not in text, text
    if res.exit_code == 2:
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("error: "), f"not one error line: {lines}"
    else:
        assert (out / "summary.md").is_file(), "exit 0 without summary.md"
        assert "nan" not in (out / "summary.md").read_text().lower().split(), "nan in the report"


def _settings(n: int) -> Any:
    return settings(
        max_examples=n,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.function_scoped_fixture],
    )


def _write_wamit(d: Path, files: dict[str, bytes]) -> Path:
    for ext, raw in files.items():
        (d / f"barge{ext}").write_bytes(raw)
    return d / "barge"


MUTATE_NC = """
import numpy as np
import xarray as xr

with xr.open_dataset(src) as f:
    ds = f.load()
var, op, k = case
rng = np.random.default_rng(k)
if op in ("string", "array"):  # words, or an array where a number or another shape belongs
    if var in ds.variables:
        da = ds[var]
        new = (da.dims, np.full(da.shape, "x")) if op == "string" else (("extra",), np.ones(3))
        ds = ds.assign_coords({var: new}) if var in ds.coords else ds.assign({var: new})
elif var in ("omega", "wave_direction"):
    c = ds.coords[var].values.astype(float)
    if op == "drop" or op == "cut":
        ds = ds.isel({var: [int(rng.integers(len(c)))]})
    elif op == "label":
        ds = ds.rename({var: var + "_x"})
    else:
        v = c.copy()
        j = int(rng.integers(len(v)))
        v[j] = {"nan": np.nan, "inf": np.inf, "huge": 1e300, "negative": -abs(v[j]) - 1.0, "zero": 0.0,
                "duplicate": v[(j + 1) % len(v)], "reverse": v[j]}[op]
        if op == "reverse":
            v = v[::-1]
        ds = ds.assign_coords({var: v})
elif var not in ds:
    pass
elif op == "drop":
    ds = ds.drop_vars(var)
elif op == "label":
    dofs = [d for d in ds[var].dims if d.endswith("dof")]
    if dofs:
        labels = [str(x) for x in ds.coords[dofs[0]].values]
        labels[int(rng.integers(len(labels)))] = "Wobble"
        ds = ds.assign_coords({dofs[0]: labels})
elif op == "cut":
    d0 = ds[var].dims[0]
    ds = ds.isel({d0: [0]})
else:
    a = ds[var].values.astype(float).copy()
    flat = a.reshape(-1)
    j = rng.integers(flat.size, size=max(1, flat.size // 50))
    flat[j] = {"nan": np.nan, "inf": np.inf, "huge": 1e300, "negative": -np.abs(flat[j]) * 1e3, "zero": 0.0,
               "duplicate": flat[(j + 1) % flat.size], "reverse": flat[j][::-1]}[op]
    ds[var] = (ds[var].dims, a)
ds.to_netcdf(dst)
result = None
"""


# --------------------------------------------------------------------------- tests


def test_bases_build_cleanly(isolated: Isolated, tmp_path: Path) -> None:
    # the unmutated files must build (else every mutation would be refused for the wrong reason)
    stem = _write_wamit(tmp_path, {ext: t.encode() for ext, t in BASES["wamit"].items()})
    for path, wamit in ((str(BARGE), False), (str(stem), True)):
        res = isolated.exec(BUILD, timeout=120.0, path=path, wamit=wamit)
        assert res.status == "ok" and res.nonfinite is None, describe(path, res)


@seed(FUZZ_SEED + 10)
@_settings(N_CASES)
@given(case=wamit_case())
def test_wamit_files(isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: list[tuple[Any, ...]]) -> None:
    stem = _write_wamit(tmp_path_factory.mktemp("w"), apply_wamit(case))
    done = [op[:2] for op in case]
    _check_api(isolated.exec(BUILD, timeout=120.0, path=str(stem), wamit=True), f"wamit {done}")


@seed(FUZZ_SEED + 11)
@_settings(max(2, N_CASES // 2))  # each damaged file costs a child process (~1.2 s): fewer cases
@given(case=nc_case())
def test_capytaine_files(isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: tuple[str, Any]) -> None:
    how, what = case
    path = tmp_path_factory.mktemp("c") / "barge.nc"
    if how == "bytes":
        path.write_bytes(damage_nc(*what))
    else:
        note(f"structural {what}")
        made = isolated.exec(MUTATE_NC, timeout=120.0, src=str(BARGE), dst=str(path), case=what)
        written = made.status == "ok" and path.is_file()
        event("mutated" if written else "mutation not writable")
        if not written:
            return
    label = f"capytaine {how} {what[0]} {what[1] if how == 'struct' else ''}"
    _check_api(isolated.exec(BUILD, timeout=120.0, path=str(path), wamit=False), label)


@seed(FUZZ_SEED + 12)
@_settings(max(2, N_CASES // 10))
@given(case=wamit_case())
def test_vessel_import_cli(
    isolated: Isolated, tmp_path_factory: pytest.TempPathFactory, case: list[tuple[Any, ...]]
) -> None:
    d = tmp_path_factory.mktemp("i")
    stem = _write_wamit(d, apply_wamit(case))
    out = d / "report"
    done = [op[:2] for op in case]
    argv = ["vessel", "import", str(stem), "--out", str(out), "--symmetry-tol", "0.2", *MASS_ARGS]
    argv += ["--max-order", "8", "--tol", "0.2"]
    _check_cli(isolated.call("marine.cli:main", argv, timeout=180.0), f"vessel import {done}", out)
