"""Reader of Capytaine datasets (xarray in memory, or NetCDF as ``capytaine.export_dataset`` writes it).

Capytaine's conventions (CAPYTAINE_NOTES; checked again by tests/unit/test_hydro_readers.py):
time factor ``exp(-i w t)`` (conjugated here), ``wave_direction`` rad of propagation towards,
counter-clockwise from +x with z up (converted with :func:`from_source_heading`), z up / y port
(mirrored with ``SIGN``), matrices ``[influenced_dof, radiating_dof]`` selected by label, complex
values in NetCDF as a leading ``complex`` dimension (``re``, ``im``), ``omega = inf`` carries
A(inf) and ``omega = 0`` is dropped, moments and the inertia matrix about the rotation centre.
"""

from __future__ import annotations

import importlib.util
import os
import pickle
import subprocess
import sys
from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy as np

from marine._core.hydro import HydroData
from marine.errors import ConfigError
from marine.hydro.core import F64, SIGN, check_sizes, from_source_heading, make_hydro_data

DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]


def _complex(da: Any) -> Any:
    """A complex DataArray from Capytaine's real/imag ``complex`` dimension (if present)."""
    if "complex" in da.dims:
        labels = [str(v) for v in da.coords["complex"].values] if "complex" in da.coords else ["re", "im"]
        if "re" not in labels or "im" not in labels or da.sizes["complex"] != len(labels):
            raise ConfigError(
                f"capytaine.{da.name}.complex: expected the labels 're' and 'im' (real, imaginary), got {labels}"
            )
        re = da.isel(complex=labels.index("re"))
        im = da.isel(complex=labels.index("im"))
        return re + 1j * im
    return da


def _dofs(da: Any, name: str, dims: tuple[str, ...]) -> Any:
    for d in dims:
        if d not in da.dims:
            raise ConfigError(f"capytaine.{name}: expected dimension {d!r}, got dims {tuple(da.dims)}")
        labels = [str(v) for v in da.coords[d].values]
        missing = [x for x in DOFS if x not in labels]
        if missing:
            raise ConfigError(f"capytaine.{name}.{d}: expected the rigid-body DOFs {DOFS}, missing {missing}")
        da = da.sel({d: DOFS})
    return da


def _numeric(da: Any, name: str) -> Any:
    """``da`` with float64 values (complex ones kept); a ConfigError naming ``name`` when they are not numbers."""
    if np.issubdtype(da.dtype, np.complexfloating):
        return da
    try:
        return da.astype(np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"capytaine.{name}: expected numbers, got values of type {da.dtype}") from None


def _scalar(ds: Any, name: str, default: float | None) -> float:
    """The number ``ds[name]`` (``default`` when absent; None: required)."""
    if name not in ds.coords and name not in ds:
        if default is None:
            raise ConfigError(f"capytaine.{name}: expected the coordinate in the dataset")
        return default
    v = np.asarray(_numeric(ds[name], name).values).ravel()
    if v.size != 1:
        raise ConfigError(f"capytaine.{name}: expected one number, got {v.size} values")
    return float(v[0])


#: Cap on the size of a NetCDF file read (bytes), checked before reading.
MAX_FILE_BYTES = 500_000_000
#: Time a NetCDF file may take to read (s): this plus one second per 5 MB.
NETCDF_READ_SECONDS = 30.0

# A damaged file behind a valid header can crash the NetCDF/HDF5 C library or make it loop for
# ever (the fuzz met both), so a file is read in a child process of the same interpreter, under
# a time limit, and the loaded dataset comes back pickled (xarray objects of numpy arrays).
_READ_CHILD = r"""
import pickle
import sys

import xarray as xr

try:
    with xr.open_dataset(sys.argv[1]) as src:  # closed here: a handle left to the GC crashed a later open
        ds = src.load()
except Exception as e:  # noqa: BLE001 - reported to the parent as one line
    sys.stderr.write(f"{type(e).__name__}: {e}")
    sys.exit(3)
sys.stdout.buffer.write(pickle.dumps(ds, protocol=pickle.HIGHEST_PROTOCOL))
"""
# the last datasets read, by (resolved path, size, modification time): a file is read once per process
_CACHE: OrderedDict[tuple[str, int, int], Any] = OrderedDict()
_CACHE_SIZE = 4


def _open_netcdf(path: Path) -> Any:
    """The dataset of a NetCDF file, loaded into memory (see ``_READ_CHILD``)."""
    if not path.is_file():
        raise ConfigError(f"capytaine.file: expected an existing NetCDF file, got {str(path)!r}")
    st = path.stat()
    if st.st_size > MAX_FILE_BYTES:
        raise ConfigError(f"capytaine.file: expected at most {MAX_FILE_BYTES} bytes, got {st.st_size} ({path})")
    with path.open("rb") as f:
        magic = f.read(8)
    if not (magic[:3] == b"CDF" or magic == b"\x89HDF\r\n\x1a\n"):
        raise ConfigError(
            f"capytaine.file: expected a NetCDF dataset (CDF or HDF5 header), got {str(path)!r} starting with {magic!r}"
        )
    if importlib.util.find_spec("xarray") is None or importlib.util.find_spec("netCDF4") is None:
        raise ConfigError("capytaine.file: expected the 'hydro' extra to read NetCDF (pip install 'marine-gnc[hydro]')")
    key = (str(path.resolve()), st.st_size, st.st_mtime_ns)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key].copy(deep=True)
    bad = f"capytaine.file: expected a readable NetCDF dataset, got {str(path)!r}"
    limit = NETCDF_READ_SECONDS + st.st_size / 5e6
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", PYTHONWARNINGS="ignore")
    try:
        done = subprocess.run(  # noqa: S603 - this interpreter, our own script, the path as one argument
            [sys.executable, "-c", _READ_CHILD, str(path)], capture_output=True, timeout=limit, env=env, check=False
        )
    except subprocess.TimeoutExpired:
        raise ConfigError(f"{bad}: the NetCDF library did not finish reading it within {limit:.0f} s") from None
    if done.returncode < 0:
        raise ConfigError(f"{bad}: the NetCDF library crashed reading it (signal {-done.returncode})")
    if done.returncode != 0:
        why = done.stderr.decode("utf-8", errors="replace").strip().splitlines()
        raise ConfigError(f"{bad} ({why[-1] if why else f'exit code {done.returncode}'})")
    ds = pickle.loads(done.stdout)  # noqa: S301 - made by our own child from the loaded dataset
    _CACHE[key] = ds
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return ds.copy(deep=True)


def read_capytaine(
    source: str | Path | Any,
    *,
    m_rb: F64 | None = None,
    symmetry_tol: float = 5e-2,
) -> HydroData:
    """A :class:`HydroData` from a Capytaine dataset or NetCDF file.

    ``m_rb``: the rigid-body mass matrix at the rotation centre in the project's axes (z down),
    overriding the dataset's ``inertia_matrix`` (Capytaine's ``compute_rigid_body_inertia`` is
    wrong for a clipped hull whose rotation centre is below the waterline: give it explicitly).
    """
    ds = _open_netcdf(Path(source)) if isinstance(source, (str, Path)) else source
    present = sorted(str(v) for v in ds.data_vars)
    for v in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness"):
        if v not in ds:
            raise ConfigError(f"capytaine.{v}: expected the variable in the dataset, got {present}")
    if "omega" not in ds.dims:
        raise ConfigError(f"capytaine.omega: expected 'omega' as a dimension, got dims {tuple(ds.dims)}")
    if "wave_direction" not in ds.dims:
        raise ConfigError("capytaine.wave_direction: expected 'wave_direction' as a dimension (excitation per heading)")
    forward_speed = _scalar(ds, "forward_speed", 0.0)
    if forward_speed != 0.0:
        raise ConfigError(f"capytaine.forward_speed: expected 0, got {forward_speed}")
    omega_all = np.asarray(_numeric(ds["omega"], "omega").values, dtype=np.float64)
    n_beta = int(ds.sizes["wave_direction"])
    check_sizes("capytaine", omega_all.size, n_beta)
    finite = np.isfinite(omega_all) & (omega_all > 0.0)
    if not np.any(np.isinf(omega_all)):
        raise ConfigError("capytaine.omega: expected omega = inf among the frequencies (A(inf) for the fluid memory)")
    i_inf = int(np.flatnonzero(np.isinf(omega_all))[0])
    order = np.argsort(omega_all[finite])
    idx = np.flatnonzero(finite)[order]
    omega = omega_all[idx]

    s2 = np.outer(SIGN, SIGN)
    am = _dofs(_numeric(ds["added_mass"], "added_mass"), "added_mass", ("influenced_dof", "radiating_dof"))
    am = am.transpose("omega", "influenced_dof", "radiating_dof").values
    bd = _dofs(
        _numeric(ds["radiation_damping"], "radiation_damping"), "radiation_damping", ("influenced_dof", "radiating_dof")
    )
    bd = bd.transpose("omega", "influenced_dof", "radiating_dof").values
    added_mass = am[idx] * s2
    damping = bd[idx] * s2
    added_mass_inf = am[i_inf] * s2
    ex = _dofs(_complex(_numeric(ds["excitation_force"], "excitation_force")), "excitation_force", ("influenced_dof",))
    ex = np.conj(ex.transpose("omega", "wave_direction", "influenced_dof").values[idx]) * SIGN
    c = _dofs(
        _numeric(ds["hydrostatic_stiffness"], "hydrostatic_stiffness"),
        "hydrostatic_stiffness",
        ("influenced_dof", "radiating_dof"),
    )
    c = c.transpose("influenced_dof", "radiating_dof").values * s2
    if m_rb is None:
        if "inertia_matrix" not in ds:
            raise ConfigError("capytaine.inertia_matrix: expected the variable, or pass m_rb")
        mi = _dofs(
            _numeric(ds["inertia_matrix"], "inertia_matrix"), "inertia_matrix", ("influenced_dof", "radiating_dof")
        )
        m_rb = mi.transpose("influenced_dof", "radiating_dof").values * s2
    drift = None
    for name in ds.data_vars:
        da = ds[name]
        if "drift" in str(name) and "influenced_dof" in da.dims and "omega" in da.dims:
            da = _complex(_numeric(da, str(name)))
            if "wave_direction" in da.dims:
                arr = _dofs(da, str(name), ("influenced_dof",)).transpose("omega", "wave_direction", "influenced_dof")
                drift = np.real(arr.values[idx]) * SIGN
                break
    beta = np.asarray(_numeric(ds["wave_direction"], "wave_direction").values, dtype=np.float64)
    rc = (0.0, 0.0, 0.0)
    if "rotation_center" in ds.coords or "rotation_center" in ds:
        r = np.asarray(_numeric(ds["rotation_center"], "rotation_center").values, dtype=np.float64).ravel()
        if r.size != 3:
            raise ConfigError(f"capytaine.rotation_center: expected 3 coordinates, got {r.size}")
        rc = (float(r[0]), float(-r[1]), float(-r[2]))
    depth = _scalar(ds, "water_depth", float("inf"))
    return make_hydro_data(
        omega=omega,
        heading=from_source_heading(beta),
        added_mass=added_mass,
        damping=damping,
        added_mass_inf=added_mass_inf,
        hydrostatic=c,
        m_rb=np.asarray(m_rb, dtype=np.float64),
        excitation=ex,
        drift=drift,
        rho=_scalar(ds, "rho", None),
        g=_scalar(ds, "g", None),
        depth=depth,
        reference_point=rc,
        symmetry_tol=symmetry_tol,
    )
