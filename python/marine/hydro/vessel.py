"""An imported vessel: loading a BEM database with its mass properties, the import report
(``marine vessel import``) and the horizontal 3-DOF projection used by the DP runners.

Decisions and numbers: docs/decisions/hydro.md (sections "Import report" and "3-DOF projection").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from marine import checks
from marine._core.hydro import FluidMemory, HydroData, rigid_body_mass_matrix
from marine._core.vessel import Vessel3
from marine.config import MAX_DIMENSION, MAX_MASS, MIN_DIMENSION
from marine.errors import ConfigError
from marine.hydro.capytaine import read_capytaine
from marine.hydro.core import F64
from marine.hydro.wamit import read_wamit
from marine.results import save_figure

__all__ = [
    "HORIZONTAL",
    "horizontal_vessel",
    "hydro_path",
    "load_hydro",
    "mass_matrix",
    "mean_drift_load",
    "natural_periods",
    "write_import_report",
]

#: Surge, sway and yaw: the DOFs of the horizontal projection.
HORIZONTAL = (0, 1, 5)
#: Finest / coarsest kernel plot grid.
_N_PLOT = 400
_WAMIT_EXT = (".1", ".3", ".hst")


#: Frequency points of the drift integral over the database's band.
_N_DRIFT = 4001


def hydro_path(hydro: str | Path, source: str | Path | None) -> Path:
    """``[vessel] hydro`` resolved against the folder of the scenario file ``source`` (as given
    when ``hydro`` is absolute or there is no scenario file). A bare name with no such file beside
    the scenario is kept as it is, so a bundled database (``box_barge``) is found by
    :func:`load_hydro` from any scenario file."""
    p = Path(hydro)
    if not p.is_absolute() and source:
        q = Path(source).parent / p
        if len(p.parts) == 1 and not _exists(q) and _bundled(p) != p:
            return p
        return q
    return p


def mean_drift_load(data: HydroData, hs: float, tp: float, gamma: float = 1.0) -> F64:
    """Mean second-order wave force (n_heading, 6) of a long-crested JONSWAP sea (``hs`` m,
    ``tp`` s, peak enhancement ``gamma``; 1 = Pierson-Moskowitz) from each heading of the data:
    ``F = 2 int S(w) D(w, theta) dw`` (the time mean of ``sum_k a_k^2 D(w_k)`` with
    ``a_k^2 = 2 S(w_k) dw``), ``D`` the drift per m^2 of amplitude interpolated linearly in ``w`` on
    the database's band and the trapezoidal rule on 4001 points; the spectrum outside the band
    (where ``D`` is unknown) is left out. Zero for ``hs = 0``; a ConfigError without drift data."""
    from marine._core.waves import Spectrum

    d = data.drift
    if d is None:
        raise ConfigError("vessel.hydro: expected a database with mean-drift coefficients, got none")
    if not (math.isfinite(hs) and hs >= 0):
        raise ConfigError(f"hs: expected a significant wave height >= 0 m, got {hs}")
    drift = np.asarray(d)
    w = np.asarray(data.omega)
    if hs == 0:
        return np.zeros((drift.shape[1], 6))
    spec = Spectrum.jonswap(hs, tp, gamma)
    wg = np.linspace(w[0], w[-1], _N_DRIFT)
    s = np.asarray(spec(wg), dtype=np.float64)
    out = np.empty((drift.shape[1], 6))
    for k in range(drift.shape[1]):
        for j in range(6):
            out[k, j] = 2.0 * np.trapezoid(s * np.interp(wg, w, drift[:, k, j]), wg)
    return out


def mass_matrix(
    mass: float | None, cog: Sequence[float] | None, radii_of_gyration: Sequence[float] | None
) -> F64 | None:
    """``M_RB`` at the reference point from mass (kg), CG (body axes, z down, m, relative to the
    database's reference point) and radii of gyration about the CG (m); None when none is given."""
    given = {"mass": mass, "cog": cog, "radii_of_gyration": radii_of_gyration}
    if all(v is None for v in given.values()):
        return None
    missing = [k for k, v in given.items() if v is None]
    if missing:
        raise ConfigError(
            f"vessel.{missing[0]}: expected mass, cog and radii_of_gyration together, got only "
            + ", ".join(f"vessel.{k}" for k, v in given.items() if v is not None)
        )
    assert mass is not None and cog is not None and radii_of_gyration is not None
    # the bounds of the scenario sections (HydroMass, HydroCog, HydroRadii), for the command line
    # and Python callers too: a CG of 1e300 m overflowed m x_g^2 into a NaN eigenvalue
    m = checks.number("vessel.mass", mass, 0.0, MAX_MASS, lo_open=True, unit="kg")
    r_g = checks.array("vessel.cog", cog, ndim=1, size=3, lo=-MAX_DIMENSION, hi=MAX_DIMENSION)
    radii = checks.array(
        "vessel.radii_of_gyration", radii_of_gyration, ndim=1, size=3, lo=MIN_DIMENSION, hi=MAX_DIMENSION
    )
    return np.asarray(rigid_body_mass_matrix(m, r_g, np.diag(m * radii * radii)))


def load_hydro(
    path: str | Path,
    *,
    m_rb: F64 | None = None,
    symmetry_tol: float = 5e-2,
) -> HydroData:
    """A database from a Capytaine NetCDF file (``*.nc``) or a WAMIT stem (``stem`` with ``stem.1``,
    ``stem.3``, ``stem.hst``). ``m_rb`` overrides the file's inertia (required for WAMIT, which has none)."""
    try:
        return _load(_bundled(Path(path)), m_rb, symmetry_tol)
    except ConfigError as e:
        msg = str(e)
        if msg.startswith("vessel."):
            raise
        if "expected a symmetric matrix within" in msg:
            msg += f" (vessel.symmetry_tol = {symmetry_tol:g}: raise it to accept the source's asymmetry)"
        raise ConfigError(f"vessel.hydro {str(path)!r}: {msg}") from None


#: Databases shipped with marine (``marine/data/hydro``), usable by name (``box_barge``).
BUNDLED_HYDRO = Path(__file__).resolve().parent.parent / "data" / "hydro"


def _exists(p: Path) -> bool:
    """A file ``p`` or a WAMIT stem ``p`` (``p.1``, ...)."""
    return p.exists() or any(Path(f"{p}{ext}").exists() for ext in _WAMIT_EXT)


def _bundled(p: Path) -> Path:
    """``p`` itself when it exists (a local file wins), else a bundled database of that name."""
    if _exists(p) or len(p.parts) != 1:
        return p
    candidate = BUNDLED_HYDRO / (p.name if p.suffix == ".nc" else f"{p.name}.nc")
    return candidate if candidate.is_file() else p


def _load(p: Path, m_rb: F64 | None, symmetry_tol: float) -> HydroData:
    if p.suffix == ".nc":
        if not p.is_file():
            raise ConfigError(f"vessel.hydro: expected an existing Capytaine .nc file, got {str(p)!r}")
        try:
            return read_capytaine(p, m_rb=m_rb, symmetry_tol=symmetry_tol)
        except ConfigError as e:
            if str(e).startswith("capytaine.inertia_matrix"):
                raise ConfigError(
                    f"vessel.mass: the file {str(p)!r} has no inertia_matrix; expected the mass properties "
                    "(--mass, --cog, --radii-of-gyration, or [vessel] mass/cog/radii_of_gyration)"
                ) from None
            raise
    stem = p.with_suffix("") if p.suffix in _WAMIT_EXT else p
    missing = [ext for ext in _WAMIT_EXT if not Path(f"{stem}{ext}").is_file()]
    if missing:
        raise ConfigError(
            f"vessel.hydro: expected a Capytaine .nc file or a WAMIT stem with {', '.join(_WAMIT_EXT)}, "
            f"got {str(p)!r} (missing {', '.join(f'{stem}{m}' for m in missing)})"
        )
    if m_rb is None:
        raise ConfigError(
            f"vessel.mass: WAMIT output {str(stem)!r} has no mass properties; expected them "
            "(--mass, --cog, --radii-of-gyration, or [vessel] mass/cog/radii_of_gyration)"
        )
    return read_wamit(stem, m_rb=m_rb, symmetry_tol=symmetry_tol)


def natural_periods(data: HydroData) -> dict[int, tuple[float, float, float]]:
    """Per DOF with restoring (``C_ii > 0``): (w_n rad/s, T_n s, A_ii(w_n)) of the undamped
    uncoupled natural frequency ``w_n = sqrt(C_ii / (M_ii + A_ii(w_n)))`` (fixed point in the core)."""
    out: dict[int, tuple[float, float, float]] = {}
    a = np.asarray(data.added_mass)
    w = np.asarray(data.omega)
    for i in range(6):
        wn = data.natural_frequency(i)
        if wn is not None:
            out[i] = (wn, 2.0 * math.pi / wn, float(np.interp(wn, w, a[:, i, i])))
    return out


def horizontal_vessel(
    data: HydroData,
    *,
    name: str = "imported",
    length: float,
    added_mass: str = "low_frequency",
    omega_low: float | None = None,
    d_user: F64 | None = None,
) -> Vessel3:
    """The 3-DOF (surge, sway, yaw) linear DP vessel of a database, rows and columns 0, 1, 5 of the
    6x6 matrices: ``M = sym(M_RB + A)`` with ``A = A(omega_low)`` (``added_mass = "low_frequency"``,
    the default) or ``A(inf)`` (``"infinite"``), and ``D = sym(B(omega_low)) + d_user``.
    ``omega_low`` defaults to the lowest frequency of the data; values inside the data's range are
    interpolated linearly (docs/decisions/hydro.md, "3-DOF projection")."""
    if added_mass not in ("low_frequency", "infinite"):
        raise ConfigError(f"vessel.added_mass: expected 'low_frequency' or 'infinite', got {added_mass!r}")
    w = np.asarray(data.omega)
    wl = float(w[0]) if omega_low is None else float(omega_low)
    if not (math.isfinite(wl) and w[0] <= wl <= w[-1]):
        raise ConfigError(
            f"vessel.low_frequency: expected a frequency in the data's range [{w[0]:g}, {w[-1]:g}] rad/s, got {wl}"
        )
    ix = np.ix_(HORIZONTAL, HORIZONTAL)

    def at(mats: F64) -> F64:
        flat = mats[:, ix[0], ix[1]].reshape(len(w), 9)
        return np.array([np.interp(wl, w, flat[:, k]) for k in range(9)]).reshape(3, 3)

    a = np.asarray(data.added_mass_inf)[ix] if added_mass == "infinite" else at(np.asarray(data.added_mass))
    m = np.asarray(data.m_rb)[ix] + a
    b = at(np.asarray(data.damping))
    d = 0.5 * (b + b.T)
    if d_user is not None:
        du = np.asarray(d_user, dtype=np.float64)
        if du.shape != (3, 3) or not np.all(np.isfinite(du)):
            raise ConfigError(f"vessel.damping: expected a finite 3x3 matrix, got shape {du.shape}")
        d = d + du
    return Vessel3(name, length, 0.5 * (m + m.T), d)


def write_import_report(
    data: HydroData,
    out: Path,
    *,
    source: str,
    max_order: int = 10,
    tol: float = 5e-2,
    coupling_threshold: float = 1.0,
) -> list[Path]:
    """``summary.md`` (natural periods, fluid-memory orders and errors) and PNG plots of A(w), B(w),
    the force RAOs and the fitted kernel into ``out`` (which must exist). Raises the fit's
    :class:`marine.NumericalError` when no order meets ``tol``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fm = FluidMemory(data, max_order=max_order, tol=tol, coupling_threshold=coupling_threshold)
    names = data.dof_names
    w = np.asarray(data.omega)
    a = np.asarray(data.added_mass)
    b = np.asarray(data.damping)
    a_inf = np.asarray(data.added_mass_inf)
    wg = np.geomspace(w[0], w[-1], _N_PLOT)
    k_re, k_im = (np.asarray(x) for x in fm.kernel(wg))
    pairs = fm.pairs
    files: list[Path] = []

    def save(fig: object, name: str) -> None:
        files.append(save_figure(fig, out / name))

    # A(w) and B(w): source samples, and the fitted model's A = A(inf) + Im K / w, B = Re K
    for key, vals, title, unit in (("added_mass", a, "added mass A", "A"), ("damping", b, "radiation damping B", "B")):
        fig, axs = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
        for i, ax in enumerate(axs.ravel()):
            ax.plot(w, vals[:, i, i], "o", ms=3, label="source data")
            fitted = any(p.i == i and p.j == i for p in pairs)
            if fitted:
                model = a_inf[i, i] + k_im[:, i, i] / wg if key == "added_mass" else k_re[:, i, i]
                ax.plot(wg, model, "-", lw=1, label="fluid-memory fit")
            if key == "added_mass":
                ax.axhline(a_inf[i, i], color="k", ls="--", lw=0.8, label="A(inf)")
            ax.set_title(f"{unit}[{names[i]}, {names[i]}]")
            ax.grid(True, alpha=0.3)
        for ax in axs[-1]:
            ax.set_xlabel("omega [rad/s]")
        axs[0, 0].legend(fontsize=7)
        fig.suptitle(f"{source}: {title} (SI, about the reference point)")
        save(fig, f"{key}.png")

    # force RAOs per DOF, every heading
    ex_re, ex_im = (np.asarray(x) for x in data.excitation)
    mag = np.hypot(ex_re, ex_im)
    heading = np.degrees(np.asarray(data.heading))
    fig, axs = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    for i, ax in enumerate(axs.ravel()):
        for k, h in enumerate(heading):
            ax.plot(w, mag[:, k, i], ".-", ms=3, lw=0.8, label=f"{h:.0f} deg")
        ax.set_title(f"|F {names[i]}| per m wave amplitude")
        ax.grid(True, alpha=0.3)
    for ax in axs[-1]:
        ax.set_xlabel("omega [rad/s]")
    axs[0, 0].legend(fontsize=6, ncol=2, title="from")
    fig.suptitle(f"{source}: first-order excitation (source data)")
    save(fig, "force_rao.png")

    # fitted kernel K(jw) vs the data K = B + jw (A - A(inf))
    fig, axs = plt.subplots(len(pairs), 2, figsize=(10, 2.6 * max(len(pairs), 1)), squeeze=False)
    for r, pair in enumerate(pairs):
        i, j, order, err = pair.i, pair.j, pair.order, pair.rel_error
        bij = 0.5 * (b[:, i, j] + b[:, j, i])
        aij = 0.5 * (a[:, i, j] + a[:, j, i]) - 0.5 * (a_inf[i, j] + a_inf[j, i])
        axs[r, 0].plot(w, bij, "o", ms=3, label="data Re K = B")
        axs[r, 0].plot(wg, k_re[:, i, j], "-", lw=1, label=f"fit, order {order}")
        axs[r, 1].plot(w, w * aij, "o", ms=3, label="data Im K = w (A - A(inf))")
        axs[r, 1].plot(wg, k_im[:, i, j], "-", lw=1, label=f"fit (error {err:.2%})")
        for ax in axs[r]:
            ax.set_title(f"K[{names[i]}, {names[j]}]")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    for ax in axs[-1]:
        ax.set_xlabel("omega [rad/s]")
    fig.suptitle(f"{source}: fluid-memory kernel K(jw), fit vs data")
    save(fig, "kernel.png")

    periods = natural_periods(data)
    m_rb = np.asarray(data.m_rb)
    c = np.asarray(data.hydrostatic)
    lines = [
        f"# Imported vessel: {source}",
        "",
        f"{len(w)} frequencies {w[0]:g}..{w[-1]:g} rad/s, {len(heading)} headings (from, deg): "
        + ", ".join(f"{h:g}" for h in heading)
        + f"; rho = {data.rho:g} kg/m^3, g = {data.g:g} m/s^2, reference point "
        f"{tuple(round(x, 6) + 0.0 for x in data.reference_point)} m (z down).",
        "",
        "## Natural periods",
        "",
        "Undamped, uncoupled: w_n = sqrt(C_ii / (M_ii + A_ii(w_n))) (fixed point), per DOF with restoring.",
        "",
        "| DOF | C_ii | M_ii | A_ii(w_n) | w_n [rad/s] | T_n [s] |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {names[i]} | {c[i, i]:.6g} | {m_rb[i, i]:.6g} | {ai:.6g} | {wn:.6g} | {tn:.6g} |"
        for i, (wn, tn, ai) in periods.items()
    ]
    lines += [
        "",
        "## Fluid memory",
        "",
        f"Fit of K(jw) = B(w) + jw (A(w) - A(inf)) per DOF pair, tol {tol:g}, max order {max_order}, "
        f"coupling threshold {coupling_threshold:g}; {fm.n_states} states, largest pole real part "
        f"{fm.max_pole_real_part:.4g} rad/s, smallest passivity eigenvalue {fm.min_passivity_eigenvalue:.3g}.",
        "",
        "| pair | order | max error / max abs K |",
        "|---|---|---|",
    ]
    lines += [f"| {names[q.i]}-{names[q.j]} | {q.order} | {q.rel_error:.4g} |" for q in pairs]
    lines += ["", "Files: " + ", ".join(f"`{f.name}`" for f in files), ""]
    p = out / "summary.md"
    p.write_text("\n".join(lines), encoding="utf-8")
    files.append(p)
    return files
