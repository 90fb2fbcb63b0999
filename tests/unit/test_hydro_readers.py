"""WAMIT and Capytaine readers: conventions checked on files whose dimensional content is known."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from marine.errors import ConfigError, FileError, MarineError
from marine.hydro import from_source_heading, read_capytaine, read_wamit, write_wamit
from marine.hydro.core import make_hydro_data

RHO, G, L = 1000.0, 9.8, 2.0
M_RB = np.diag([1e3, 1e3, 1e3, 1e4, 2e4, 2e4])
BARGE = Path(__file__).resolve().parents[2] / "python" / "marine" / "data" / "hydro" / "box_barge.nc"
SYM = 0.2  # the bundled barge is refused at the default 0.05 (test_hydro_import_cli: symmetry tolerance)


def _wamit_files(stem: Path, drop_mode: int | None = None) -> None:
    """One frequency (T = 2 pi s, w = 1 rad/s), headings 180 and 90 deg, known non-dimensional values."""
    a_inf = {(i, i): 1.0 for i in range(1, 7)}
    rows = [f"0.0 {i} {j} {v}" for (i, j), v in a_inf.items()]
    rows.append("-1.0 1 1 9.0")  # omega = 0: dropped
    per = 2 * np.pi
    a = {(i, i): 1.0 for i in range(1, 7)}
    a[(3, 3)] = 0.5
    a[(1, 5)] = a[(5, 1)] = 0.2
    b = {(i, i): 0.01 for i in range(1, 7)}
    b[(3, 3)] = 0.1
    for (i, j), v in a.items():
        rows.append(f"{per!r} {i} {j} {v} {b.get((i, j), 0.0)}")
    stem.with_suffix(".1").write_text("\n".join(rows) + "\n")
    rows = []
    for beta in (180.0, 90.0):
        for i in range(1, 7):
            if i == drop_mode and beta == 90.0:
                continue
            re, im = (1.0, 0.5) if i == 3 else (0.0, 0.0)
            if i == 2 and beta == 90.0:
                re, im = 0.3, 0.0
            rows.append(f"{per!r} {beta} {i} {abs(re + 1j * im)} 0.0 {re} {im}")
    stem.with_suffix(".3").write_text("\n".join(rows) + "\n")
    stem.with_suffix(".hst").write_text("3 3 3.0\n4 4 1.5\n5 5 20.0\n")


def test_wamit_dimensionalisation_frame_and_headings(tmp_path: Path) -> None:
    stem = tmp_path / "body"
    _wamit_files(stem)
    d = read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)
    assert d.omega.tolist() == pytest.approx([1.0], rel=1e-15)
    # WAMIT BETA 180 (towards -x: from the bow) -> 0; BETA 90 (towards +y = port) -> from starboard
    assert d.heading.tolist() == pytest.approx([0.0, np.pi / 2], abs=1e-12)
    A, B = d.added_mass[0], d.damping[0]
    assert A[2, 2] == pytest.approx(0.5 * RHO * L**3)
    assert B[2, 2] == pytest.approx(0.1 * RHO * L**3 * 1.0)
    # surge-pitch: L^4 and the z-up -> z-down sign (+1 * -1)
    assert A[0, 4] == pytest.approx(-0.2 * RHO * L**4)
    assert A[3, 3] == pytest.approx(1.0 * RHO * L**5)
    assert d.added_mass_inf[5, 5] == pytest.approx(RHO * L**5)
    C = d.hydrostatic
    assert C[2, 2] == pytest.approx(3.0 * RHO * G * L**2)
    assert C[3, 3] == pytest.approx(1.5 * RHO * G * L**4)
    re, im = d.excitation
    # heave force (z up) (1 + 0.5i) rho g A L^2 -> z down: negated; e^{+iwt} kept
    assert re[0, 0, 2] == pytest.approx(-RHO * G * L**2)
    assert im[0, 0, 2] == pytest.approx(-0.5 * RHO * G * L**2)
    # sway force (y port) -> y starboard: negated
    assert re[0, 1, 1] == pytest.approx(-0.3 * RHO * G * L**2)


def test_wamit_missing_mode_is_rejected(tmp_path: Path) -> None:
    stem = tmp_path / "body"
    _wamit_files(stem, drop_mode=4)
    with pytest.raises(ConfigError, match=r"missing modes \[4\]"):
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)


def test_wamit_asymmetric_added_mass_is_rejected(tmp_path: Path) -> None:
    stem = tmp_path / "body"
    _wamit_files(stem)
    text = stem.with_suffix(".1").read_text().replace(" 5 1 0.2 ", " 5 1 0.9 ")
    stem.with_suffix(".1").write_text(text)
    with pytest.raises(ConfigError, match=r"added_mass\[0\]\[surge\]\[pitch\]"):
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)


@pytest.mark.parametrize("ulen", [1e200, 1e-200, 0.0, float("nan")])
def test_wamit_readers_refuse_a_length_outside_the_writers_range(tmp_path: Path, ulen: float) -> None:
    # ulen**5 scales the rotation pairs: 1e200 overflowed Python's float power (OverflowError)
    from marine.hydro.wamit import read_wamit_rao

    stem = tmp_path / "body"
    _wamit_files(stem)
    with pytest.raises(ConfigError, match=r"^wamit\.ulen: expected a finite number in \[0\.01, 10000\] m, got "):
        read_wamit(stem, m_rb=M_RB, ulen=ulen, rho=RHO, g=G)
    with pytest.raises(ConfigError, match=r"^wamit\.ulen: "):
        read_wamit_rao(stem.with_suffix(".4"), ulen=ulen)


def test_a_tiny_density_is_refused_with_a_compact_message(tmp_path: Path) -> None:
    # the asymmetry check sees every value times 1e-300: the message writes them as 1e-300, not as
    # 300 zeros (the core's error messages compact long numbers wherever they appear)
    stem = tmp_path / "body"
    _wamit_files(stem)
    text = stem.with_suffix(".1").read_text().replace(" 5 1 0.2 ", " 5 1 0.9 ")
    stem.with_suffix(".1").write_text(text)
    with pytest.raises(ConfigError, match=r"added_mass\[0\]\[surge\]\[pitch\]") as err:
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=1e-300, g=G)
    assert len(str(err.value)) < 300 and "0000000000" not in str(err.value), str(err.value)


def _random_data(seed: int) -> object:
    rng = np.random.default_rng(seed)
    nw, nh = 7, 5
    omega = np.sort(rng.uniform(0.2, 3.0, nw))
    heading = np.sort(rng.uniform(0.0, 2 * np.pi, nh))

    def sym(scale: float, n: int) -> np.ndarray:
        x = rng.normal(size=(n, 6, 6))
        return (x + np.transpose(x, (0, 2, 1))) * scale + np.eye(6) * 10 * scale

    a = sym(1e3, nw)
    b = np.abs(sym(1e2, nw))
    ex = rng.normal(size=(nw, nh, 6)) + 1j * rng.normal(size=(nw, nh, 6))
    return make_hydro_data(
        omega=omega,
        heading=heading,
        added_mass=a,
        damping=b,
        added_mass_inf=sym(1e3, 1)[0],
        hydrostatic=sym(1e4, 1)[0],
        m_rb=np.diag([5e4, 5e4, 5e4, 1e6, 2e6, 2e6]),
        excitation=ex * 1e4,
        drift=rng.normal(size=(nw, nh, 6)) * 1e2,
        rho=1025.0,
        g=9.81,
        depth=float("inf"),
        reference_point=(0.0, 0.0, 0.0),
    )


@pytest.mark.parametrize("ulen", [1.0, 3.5])
def test_wamit_write_read_round_trip(tmp_path: Path, ulen: float) -> None:
    d = _random_data(3)
    write_wamit(d, tmp_path / "x", ulen=ulen)  # type: ignore[arg-type]
    r = read_wamit(tmp_path / "x", m_rb=d.m_rb, ulen=ulen, rho=d.rho, g=d.g)  # type: ignore[attr-defined]
    for name in ("omega", "heading", "added_mass", "damping", "added_mass_inf", "hydrostatic", "drift"):
        np.testing.assert_allclose(getattr(r, name), getattr(d, name), rtol=1e-12, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(r.excitation, d.excitation, rtol=1e-12, atol=1e-9)  # type: ignore[attr-defined]


def test_wamit_writer_refuses_bad_lengths_and_unwritable_paths(tmp_path: Path) -> None:
    d = _random_data(3)
    for bad in (0.0, -1.0, float("nan"), float("inf"), 1e-3, 1e5):
        with pytest.raises(ConfigError, match=r"^ulen: expected a finite number in \[0\.01, 10000\] m, got "):
            write_wamit(d, tmp_path / "x", ulen=bad)  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(FileError, match=r"no_folder/x\.1'.*\(ENOENT\): ") as err:
        write_wamit(d, tmp_path / "no_folder" / "x")  # type: ignore[arg-type]
    assert isinstance(err.value, OSError)


def _fake_capytaine(shuffle: bool) -> object:
    """A dataset laid out as Capytaine 3.0 writes it (complex as a leading re/im dimension)."""
    xr = pytest.importorskip("xarray")
    dofs = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    order = [3, 0, 5, 1, 4, 2] if shuffle else list(range(6))
    lab = [dofs[k] for k in order]
    omega = np.array([0.0, 0.5, 1.0, np.inf])
    beta = np.radians([0.0, 90.0])
    a = np.zeros((4, 6, 6))
    b = np.zeros((4, 6, 6))
    for k in range(4):
        a[k] = np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * (1 + k)
        b[k] = np.diag([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]) * (k if k < 3 else 0)
    a[:, 1, 3] = a[:, 3, 1] = 0.7  # sway-roll (z up, y port): sign of the product (-1)(+1) flips
    ex = np.zeros((4, 2, 6), dtype=complex)
    ex[:, :, 2] = 2.0 + 1.0j  # heave, e^{-iwt}
    ex[:, 1, 1] = 0.5 - 0.25j  # sway at beta = 90 deg
    ex[0] = np.nan
    ex[3] = np.nan
    a_l = a[:, order][:, :, order]
    b_l = b[:, order][:, :, order]
    ex_l = ex[:, :, order]
    c = np.diag([0, 0, 10.0, 20.0, 30.0, 0])[order][:, order]
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "influenced_dof", "radiating_dof"), a_l),
            "radiation_damping": (("omega", "influenced_dof", "radiating_dof"), b_l),
            "excitation_force": (
                ("complex", "omega", "wave_direction", "influenced_dof"),
                np.stack([ex_l.real, ex_l.imag]),
            ),
            "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), c),
            "inertia_matrix": (("influenced_dof", "radiating_dof"), np.eye(6)[order][:, order] * 100.0),
        },
        coords={
            "omega": omega,
            "wave_direction": beta,
            "influenced_dof": lab,
            "radiating_dof": lab,
            "complex": ["re", "im"],
            "rho": 1025.0,
            "g": 9.81,
            "water_depth": np.inf,
            "forward_speed": 0.0,
            "rotation_center": ("space_coordinate", [1.0, 2.0, 3.0]),
        },
    )
    return ds


@pytest.mark.parametrize("shuffle", [False, True])
def test_capytaine_conventions(shuffle: bool, tmp_path: Path) -> None:
    ds = _fake_capytaine(shuffle)
    path = tmp_path / "c.nc"
    pytest.importorskip("netCDF4")
    ds.to_netcdf(path)  # type: ignore[attr-defined]
    d = read_capytaine(path)
    assert d.omega.tolist() == [0.5, 1.0]  # omega = 0 dropped, inf -> A(inf)
    assert d.added_mass_inf[2, 2] == pytest.approx(12.0)
    assert d.added_mass[1, 4, 4] == pytest.approx(15.0)
    assert d.damping[1, 3, 3] == pytest.approx(0.8)
    assert d.added_mass[0, 1, 3] == pytest.approx(-0.7)
    # beta 0 (towards +x: following seas) -> from astern (pi); beta 90 (towards port) -> from starboard
    assert d.heading.tolist() == pytest.approx([np.pi / 2, np.pi])
    re, im = d.excitation
    # heave z up (2 + i) e^{-iwt} -> e^{+iwt}: 2 - i -> z down: -2 + i
    assert (re[0, 1, 2], im[0, 1, 2]) == pytest.approx((-2.0, 1.0))
    # sway y port (0.5 - 0.25i) at beta 90 (heading index 0 = pi/2) -> (0.5 + 0.25i) -> y stbd: negated
    assert (re[1, 0, 1], im[1, 0, 1]) == pytest.approx((-0.5, -0.25))
    assert d.hydrostatic[3, 3] == pytest.approx(20.0)
    assert d.reference_point == pytest.approx((1.0, -2.0, -3.0))


def test_capytaine_without_infinite_frequency_is_rejected() -> None:
    ds = _fake_capytaine(False)
    ds = ds.isel(omega=[0, 1, 2])  # type: ignore[attr-defined]
    with pytest.raises(ConfigError, match="omega = inf"):
        read_capytaine(ds)


def test_from_source_heading_mirrors_not_shifts() -> None:
    beta = np.radians([0.0, 45.0, 90.0, 180.0, 270.0])
    assert np.degrees(from_source_heading(beta)).tolist() == pytest.approx([180.0, 135.0, 90.0, 0.0, 270.0])


def test_missing_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(MarineError, match="existing"):
        read_wamit(tmp_path / "nope", m_rb=M_RB)


# Damaged files (found by tests/fuzz/test_hydro_file_fuzz.py): each a ConfigError naming the file
# and, for the text files, the line.


def test_wamit_non_ascii_byte_names_the_line(tmp_path: Path) -> None:
    stem = tmp_path / "body"
    _wamit_files(stem)
    raw = stem.with_suffix(".1").read_bytes().splitlines(keepends=True)
    raw.insert(2, "1.0 1 1 \u00e9\n".encode("latin-1"))
    stem.with_suffix(".1").write_bytes(b"".join(raw))
    with pytest.raises(ConfigError, match=r"wamit\.body\.1:3: expected ASCII text .* 0xe9"):
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)


@pytest.mark.parametrize(("ext", "period"), [(".3", "0.0"), (".3", "-1.0")])
def test_wamit_excitation_at_a_non_positive_period_names_the_line(tmp_path: Path, ext: str, period: str) -> None:
    # PER = 0 / -1 mark the infinite / zero frequency in the .1 file only: 2 pi / PER was a ZeroDivisionError
    stem = tmp_path / "body"
    _wamit_files(stem)
    lines = stem.with_suffix(ext).read_text().splitlines()
    parts = lines[4].split()
    parts[0] = period
    lines[4] = " ".join(parts)
    stem.with_suffix(ext).write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match=rf"wamit\.body\{ext}:5: expected a positive PER .* got {float(period):g}"):
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)


@pytest.mark.parametrize(("ext", "col"), [(".1", 1), (".3", 2), (".hst", 0)])
def test_wamit_fractional_mode_is_rejected(tmp_path: Path, ext: str, col: int) -> None:
    # int(1.5) would read mode 1.5 as mode 1
    stem = tmp_path / "body"
    _wamit_files(stem)
    lines = stem.with_suffix(ext).read_text().splitlines()
    parts = lines[0].split()
    parts[col] = "1.5"
    lines[0] = " ".join(parts)
    stem.with_suffix(ext).write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match=rf"wamit\.body\{ext}:1: expected modes? I.* in 1\.\.6, got .*1\.5"):
        read_wamit(stem, m_rb=M_RB, ulen=L, rho=RHO, g=G)


def test_capytaine_complex_dimension_without_im_is_rejected() -> None:
    ds = _fake_capytaine(False).isel(complex=[0])  # type: ignore[attr-defined]
    with pytest.raises(ConfigError, match=r"capytaine\.\w+\.complex: expected the labels 're' and 'im'"):
        read_capytaine(ds)


@pytest.mark.parametrize(
    ("child", "expected"),
    [
        # the NetCDF library raises what it likes on damaged bytes behind a valid header (the fuzz
        # met AttributeError "NetCDF: Can't open HDF5 attribute")
        (
            'import sys; sys.stderr.write("AttributeError: NetCDF: Can\'t open HDF5 attribute"); sys.exit(3)',
            r"\(AttributeError: NetCDF: Can't open HDF5 attribute\)",
        ),
        # ... or loops for ever (16 zeroed bytes at offset 2358 of the barge's file) ...
        ("import time; time.sleep(60)", r"did not finish reading it within 1 s"),
        # ... or crashes the process
        ("import os; os.abort()", r"crashed reading it \(signal 6\)"),
    ],
)
def test_capytaine_library_failure_on_a_damaged_file_is_a_config_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, child: str, expected: str
) -> None:
    # the file is read in a child process under a time limit: whatever happens there names the file
    import marine.hydro.capytaine as cap

    path = tmp_path / "damaged.nc"
    path.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(64))
    monkeypatch.setattr(cap, "_READ_CHILD", child)
    monkeypatch.setattr(cap, "NETCDF_READ_SECONDS", 1.0)
    with pytest.raises(
        ConfigError, match=r"capytaine\.file: expected a readable NetCDF dataset, got .*damaged\.nc.*" + expected
    ):
        read_capytaine(path)


def test_capytaine_file_is_read_once_per_process(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    # a second read of an unchanged file comes from the cache (no child), a changed file is read again
    import shutil

    import marine.hydro.capytaine as cap

    path = tmp_path / "barge.nc"
    shutil.copy(BARGE, path)
    first = read_capytaine(path, symmetry_tol=SYM)
    monkeypatch.setattr(cap, "_READ_CHILD", "import sys; sys.exit(3)")
    again = read_capytaine(path, symmetry_tol=SYM)
    assert np.array_equal(np.asarray(again.added_mass), np.asarray(first.added_mass))
    path.write_bytes(path.read_bytes() + b"\0")  # another size: not the cached file
    with pytest.raises(ConfigError, match="exit code 3"):
        read_capytaine(path, symmetry_tol=SYM)


def test_capytaine_file_that_hangs_the_netcdf_library_is_a_config_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # found by the hydro file fuzz: 16 zeroed bytes at offset 2358 of the barge's file made the
    # NetCDF library loop for ever inside open; whatever a library version does with them
    # (loop, fail, crash), the reader ends with a ConfigError naming the file
    import marine.hydro.capytaine as cap

    raw = bytearray(BARGE.read_bytes())
    raw[2358:2374] = bytes(16)
    path = tmp_path / "zeroed.nc"
    path.write_bytes(bytes(raw))
    monkeypatch.setattr(cap, "NETCDF_READ_SECONDS", 3.0)
    with pytest.raises(ConfigError, match=r"capytaine\.file: expected a readable NetCDF dataset, got .*zeroed\.nc"):
        read_capytaine(path)


def test_capytaine_file_without_the_hydro_extra_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "netCDF4" else real(name, *a))
    with pytest.raises(ConfigError, match=r"expected the 'hydro' extra .*marine-gnc\[hydro\]"):
        read_capytaine(BARGE)


CAP = r"capytaine\."
WRONG_FIELDS = [
    (lambda d: d.assign_coords(forward_speed="fast"), CAP + r"forward_speed: expected numbers"),
    (lambda d: d.assign_coords(rho=("omega", np.ones(4))), CAP + r"rho: expected one number, got 4"),
    (lambda d: d.assign_coords(water_depth="deep"), CAP + r"water_depth: expected numbers"),
    (lambda d: d.drop_vars("g"), CAP + r"g: expected the coordinate"),
    (lambda d: d.assign(added_mass=d.added_mass.astype(str).where(False, "x")), CAP + r"added_mass: expected numbers"),
    (lambda d: d.assign_coords(rotation_center=("space_coordinate", list("abc"))), CAP + "rotation_center: expected n"),
    (lambda d: d.assign_coords(rotation_center=("p", [1.0, 2.0])), CAP + r"rotation_center: expected 3 coordinates"),
]


@pytest.mark.parametrize(("mutate", "expected"), WRONG_FIELDS)
def test_capytaine_fields_of_the_wrong_type_or_shape_are_named(mutate: Any, expected: str) -> None:
    # a dataset edited by hand or written by another tool: strings or arrays where numbers belong
    # were ValueError / TypeError / UFuncTypeError / KeyError
    with pytest.raises(ConfigError, match=expected):
        read_capytaine(mutate(_fake_capytaine(False)))
