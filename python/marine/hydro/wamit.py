"""Reader (and writer) of WAMIT output: ``.1``, ``.3``, ``.hst``, ``.8``/``.9`` (and ``.4``).

WAMIT's conventions (WAMIT User Manual, ch. 4 "Output"): time factor ``Re(X exp(+i w t))`` (no
conjugation needed), body axes z up (mirrored with ``SIGN``), ``BETA`` in degrees = propagation
towards, counter-clockwise from +x (converted with :func:`from_source_heading`), first column
``PER`` the period in s (``period_column="omega"`` when the run used IPERIO = 2, rad/s).
Non-dimensionalisation with the length ``ulen`` (L), ``rho`` and ``g``, ``k`` = 3 / 4 / 5 for
translation-translation / mixed / rotation-rotation pairs:

* ``.1``: ``A = Abar rho L^k``, ``B = Bbar rho L^k w``; ``PER = -1`` is w = 0 (dropped), ``PER = 0``
  is w = inf (A(inf)); columns ``I J`` = influenced, radiating (``ij_order="wamit"``); Capytaine's
  export writes them transposed (``ij_order="capytaine"``).
* ``.3``: ``X = Xbar rho g A L^m``, m = 2 forces, 3 moments (per A = 1 m).
* ``.hst``: ``C = Cbar rho g L^k``, k = 2 / 3 / 4 (Capytaine writes with ULEN = 1, unaffected).
* ``.8``/``.9``: mean drift ``F = Fbar rho g A^2 L^m``, m = 1 forces, 2 moments; the diagonal
  ``BETA1 = BETA2`` is kept, its real part.
* ``.4``: motion RAO ``xi = xibar A / L^n``, n = 0 translations, 1 rotations (:func:`read_wamit_rao`).

Mass properties are not in these files: pass ``m_rb`` (z down, about the WAMIT origin).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from marine import checks
from marine._core.hydro import HydroData
from marine.config import MAX_DIMENSION, MIN_DIMENSION
from marine.errors import ConfigError, file_errors
from marine.hydro.core import C128, F64, SIGN, check_sizes, from_source_heading, make_hydro_data
from marine.waves import RHO_WATER, G

ROT = np.array([False, False, False, True, True, True])
#: Cap on the size of one WAMIT file read (bytes), checked before reading.
MAX_FILE_BYTES = 200_000_000


def _k_pair(i: int, j: int, base: int) -> int:
    return base + int(ROT[i]) + int(ROT[j])


def _ulen(ulen: float, name: str = "wamit.ulen") -> float:
    """The length ``ulen`` within 1 cm .. 10 km (``MIN_DIMENSION`` .. ``MAX_DIMENSION``, for the
    readers and the writer): ``ulen**5`` scales the rotation pairs and stays well inside float range."""
    return checks.number(name, ulen, MIN_DIMENSION, MAX_DIMENSION, unit="m")


def _table(path: Path, min_cols: int) -> list[list[float]]:
    if not path.is_file():
        raise ConfigError(f"wamit.file: expected an existing file, got {str(path)!r}")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ConfigError(f"wamit.file: expected at most {MAX_FILE_BYTES} bytes, got {path.stat().st_size} ({path})")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:  # WAMIT writes ASCII: name the line and the byte
        line_no = raw.count(b"\n", 0, e.start) + 1
        raise ConfigError(
            f"wamit.{path.name}:{line_no}: expected ASCII text (numbers), got the byte {raw[e.start]:#04x}"
        ) from None
    rows = []
    for n, line in enumerate(text.splitlines(), start=1):
        parts = line.split()
        if not parts:
            continue
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            raise ConfigError(f"wamit.{path.name}:{n}: expected numbers, got {line.strip()!r}") from None
        if len(vals) < min_cols:
            raise ConfigError(f"wamit.{path.name}:{n}: expected at least {min_cols} columns, got {len(vals)}")
        if not np.all(np.isfinite(vals)):
            raise ConfigError(f"wamit.{path.name}:{n}: expected finite numbers, got {line.strip()!r}")
        rows.append(vals)
    return rows


def _omega(per: float, period_column: str, where: str) -> float:
    if not per > 0.0:
        raise ConfigError(f"{where}: expected a positive PER (a period in s, or omega in rad/s), got {per:g}")
    return per if period_column == "omega" else 2.0 * np.pi / per


def _mode(v: float) -> int:
    """The 0-based index of a WAMIT mode number (-1, out of range, for a non-integer: 1.5 is no mode)."""
    return int(v) - 1 if v == int(v) else -1


def _key(w: float) -> float:
    return float(f"{w:.9e}")


def read_wamit(
    stem: str | Path,
    *,
    m_rb: F64,
    ulen: float = 1.0,
    rho: float = RHO_WATER,
    g: float = G,
    depth: float = float("inf"),
    period_column: str = "period",
    ij_order: str = "wamit",
    drift_ext: str | None = None,
    reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0),
    symmetry_tol: float = 5e-2,
) -> HydroData:
    """A :class:`HydroData` from ``stem.1``, ``stem.3``, ``stem.hst`` (and ``stem.8`` or ``.9``)."""
    if period_column not in ("period", "omega"):
        raise ConfigError(f"wamit.period_column: expected 'period' or 'omega', got {period_column!r}")
    if ij_order not in ("wamit", "capytaine"):
        raise ConfigError(f"wamit.ij_order: expected 'wamit' or 'capytaine', got {ij_order!r}")
    ulen = _ulen(ulen)
    for name, v in (("rho", rho), ("g", g)):
        if not (np.isfinite(v) and v > 0):
            raise ConfigError(f"wamit.{name}: expected a finite number > 0, got {v}")
    stem = Path(stem)
    # .1: added mass and damping
    rad: dict[float, tuple[float, np.ndarray, np.ndarray]] = {}
    a_inf = np.zeros((6, 6))
    have_inf = False
    for n, r in enumerate(_table(stem.with_suffix(".1"), 4), start=1):
        per, i, j = r[0], _mode(r[1]), _mode(r[2])
        if not (0 <= i < 6 and 0 <= j < 6):
            raise ConfigError(f"wamit.{stem.name}.1:{n}: expected modes I, J in 1..6, got {r[1]:g}, {r[2]:g}")
        if ij_order == "capytaine":
            i, j = j, i
        k = _k_pair(i, j, 3)
        if per == 0.0 and period_column == "period":
            a_inf[i, j] = r[3] * rho * ulen**k
            have_inf = True
            continue
        if per < 0.0:
            continue
        if len(r) < 5:
            raise ConfigError(f"wamit.{stem.name}.1:{n}: expected 5 columns (PER I J A B) at a finite period")
        w = _omega(per, period_column, f"wamit.{stem.name}.1:{n}")
        entry = rad.setdefault(_key(w), (w, np.zeros((6, 6)), np.zeros((6, 6))))
        entry[1][i, j] = r[3] * rho * ulen**k
        entry[2][i, j] = r[4] * rho * ulen**k * w
    if not have_inf:
        raise ConfigError(f"wamit.{stem.name}.1: expected PER = 0 rows (infinite-frequency added mass)")
    keys = sorted(rad, key=lambda q: rad[q][0])
    omega = np.array([rad[q][0] for q in keys])
    # .3: excitation
    exc: dict[tuple[float, float], np.ndarray] = {}
    seen: dict[tuple[float, float], set[int]] = {}
    rows3 = _table(stem.with_suffix(".3"), 7)
    betas = sorted({round(r[1], 9) for r in rows3})
    check_sizes("wamit", len(keys), len(betas))
    for n, r in enumerate(rows3, start=1):
        w = _omega(r[0], period_column, f"wamit.{stem.name}.3:{n}")
        i = _mode(r[2])
        if not 0 <= i < 6:
            raise ConfigError(f"wamit.{stem.name}.3:{n}: expected mode I in 1..6, got {r[2]:g}")
        key = (_key(w), round(r[1], 9))
        m = 2 + int(ROT[i])
        exc.setdefault(key, np.zeros(6, dtype=np.complex128))[i] = (r[5] + 1j * r[6]) * rho * g * ulen**m
        seen.setdefault(key, set()).add(i)
    ex: C128 = np.zeros((len(keys), len(betas), 6), dtype=np.complex128)
    for a, q in enumerate(keys):
        for b, beta in enumerate(betas):
            got = seen.get((q, beta), set())
            if len(got) < 6:
                missing = sorted(set(range(6)) - got)
                raise ConfigError(
                    f"wamit.{stem.name}.3: expected all 6 modes at omega {rad[q][0]:.6g} rad/s, heading "
                    f"{beta:g} deg; missing modes {[x + 1 for x in missing]}"
                )
            ex[a, b] = exc[(q, beta)]
    # .hst
    c = np.zeros((6, 6))
    for n, r in enumerate(_table(stem.with_suffix(".hst"), 3), start=1):
        i, j = _mode(r[0]), _mode(r[1])
        if not (0 <= i < 6 and 0 <= j < 6):
            raise ConfigError(f"wamit.{stem.name}.hst:{n}: expected modes I, J in 1..6, got {r[0]:g}, {r[1]:g}")
        c[i, j] = r[2] * rho * g * ulen ** _k_pair(i, j, 2)
    # .8 / .9 mean drift (diagonal headings)
    drift = None
    exts = [drift_ext] if drift_ext else [".8", ".9"]
    for ext in exts:
        p = stem.with_suffix(ext)
        if not p.is_file():
            continue
        d = np.zeros((len(keys), len(betas), 6))
        index = {q: a for a, q in enumerate(keys)}
        bindex = {beta: b for b, beta in enumerate(betas)}
        for n, r in enumerate(_table(p, 8), start=1):
            if round(r[1], 9) != round(r[2], 9):
                continue
            w = _omega(r[0], period_column, f"wamit.{p.name}:{n}")
            q, beta, i = _key(w), round(r[1], 9), _mode(r[3])
            if q not in index or beta not in bindex or not 0 <= i < 6:
                raise ConfigError(f"wamit.{p.name}:{n}: frequency/heading/mode not in the .1/.3 grid: {r[:4]}")
            d[index[q], bindex[beta], i] = r[6] * rho * g * ulen ** (1 + int(ROT[i]))
        drift = d * SIGN
        break
    s2 = np.outer(SIGN, SIGN)
    return make_hydro_data(
        omega=omega,
        heading=from_source_heading(np.radians(np.array(betas))),
        added_mass=np.array([rad[q][1] for q in keys]) * s2,
        damping=np.array([rad[q][2] for q in keys]) * s2,
        added_mass_inf=a_inf * s2,
        hydrostatic=c * s2,
        m_rb=np.asarray(m_rb, dtype=np.float64),
        excitation=ex * SIGN,
        drift=drift,
        rho=rho,
        g=g,
        depth=depth,
        reference_point=reference_point,
        symmetry_tol=symmetry_tol,
    )


def read_wamit_rao(path: str | Path, *, ulen: float = 1.0, period_column: str = "period") -> tuple[F64, F64, C128]:
    """Motion RAO of a WAMIT ``.4`` file: (omega ascending, heading "from", RAO (n_omega, n_heading, 6)),
    dimensional per m amplitude (rad/m for rotations), project axes. Rows of the zero and infinite
    frequency (``PER`` -1 and 0) are dropped; every frequency and heading needs all 6 modes."""
    if period_column not in ("period", "omega"):
        raise ConfigError(f"wamit.period_column: expected 'period' or 'omega', got {period_column!r}")
    ulen = _ulen(ulen)
    name = Path(path).name
    rows = [r for r in _table(Path(path), 7) if r[0] > 0.0]
    if not rows:
        raise ConfigError(f"wamit.{name}: expected rows at finite frequencies (PER > 0), got none")
    ws = sorted({_key(_omega(r[0], period_column, f"wamit.{name}")) for r in rows})
    betas = sorted({round(r[1], 9) for r in rows})
    check_sizes("wamit", len(ws), len(betas))
    out: C128 = np.zeros((len(ws), len(betas), 6), dtype=np.complex128)
    seen = np.zeros((len(ws), len(betas), 6), dtype=bool)
    wi = {q: a for a, q in enumerate(ws)}
    bi = {b: k for k, b in enumerate(betas)}
    for n, r in enumerate(rows, start=1):
        i = _mode(r[2])
        if not 0 <= i < 6:
            raise ConfigError(f"wamit.{name}: expected mode I in 1..6, got {r[2]:g} (row {n})")
        a, b = wi[_key(_omega(r[0], period_column, f"wamit.{name}"))], bi[round(r[1], 9)]
        out[a, b, i] = (r[5] + 1j * r[6]) / ulen ** int(ROT[i])
        seen[a, b, i] = True
    if not seen.all():
        a, b = (int(x) for x in np.argwhere(~seen.all(axis=2))[0])
        missing = [int(m) + 1 for m in np.flatnonzero(~seen[a, b])]
        raise ConfigError(
            f"wamit.{name}: expected all 6 modes at omega {ws[a]:.6g} rad/s, heading {betas[b]:g} deg; "
            f"missing modes {missing}"
        )
    theta = from_source_heading(np.radians(np.array(betas)))
    order = np.argsort(theta, kind="stable")
    return np.array(ws), theta[order], (out * SIGN)[:, order, :]


def write_wamit(data: HydroData, stem: str | Path, *, ulen: float = 1.0) -> None:
    """Writes ``stem.1``, ``.3``, ``.hst`` (and ``.8`` with drift) in WAMIT's documented layout and
    non-dimensionalisation (z up, BETA towards in degrees, PER = period), 17 significant digits;
    ``ulen`` (m) within ``marine.config.MIN_DIMENSION`` .. ``MAX_DIMENSION`` (1 cm .. 10 km, so
    that ``ulen**5`` stays well inside float range). A file that cannot be written is a
    :class:`marine.FileError`."""
    stem = Path(stem)
    ulen = _ulen(ulen, "ulen")
    texts: dict[str, str] = {}
    rho, g = data.rho, data.g
    s2 = np.outer(SIGN, SIGN)
    a, b, ainf = data.added_mass * s2, data.damping * s2, data.added_mass_inf * s2
    re, im = data.excitation
    ex = (re + 1j * im) * SIGN
    beta_deg = np.degrees(np.mod(np.pi - data.heading, 2.0 * np.pi))
    lines = []
    for i in range(6):
        for j in range(6):
            lines.append(f"{0.0:.17e} {i + 1} {j + 1} {ainf[i, j] / (rho * ulen ** _k_pair(i, j, 3)):.17e}")
    for k, w in enumerate(data.omega):
        per = 2.0 * np.pi / w
        for i in range(6):
            for j in range(6):
                nd = rho * ulen ** _k_pair(i, j, 3)
                lines.append(f"{per:.17e} {i + 1} {j + 1} {a[k, i, j] / nd:.17e} {b[k, i, j] / (nd * w):.17e}")
    texts[".1"] = "\n".join(lines) + "\n"
    lines = []
    for k, w in enumerate(data.omega):
        per = 2.0 * np.pi / w
        for h, bd in enumerate(beta_deg):
            for i in range(6):
                x = ex[k, h, i] / (rho * g * ulen ** (2 + int(ROT[i])))
                pha = np.degrees(np.angle(x))
                lines.append(f"{per:.17e} {bd:.17e} {i + 1} {abs(x):.17e} {pha:.17e} {x.real:.17e} {x.imag:.17e}")
    texts[".3"] = "\n".join(lines) + "\n"
    c = data.hydrostatic * s2
    lines = [
        f"{i + 1} {j + 1} {c[i, j] / (rho * g * ulen ** _k_pair(i, j, 2)):.17e}" for i in range(6) for j in range(6)
    ]
    texts[".hst"] = "\n".join(lines) + "\n"
    drift = data.drift
    if drift is not None:
        dr = drift * SIGN
        lines = []
        for k, w in enumerate(data.omega):
            per = 2.0 * np.pi / w
            for h, bd in enumerate(beta_deg):
                for i in range(6):
                    x = dr[k, h, i] / (rho * g * ulen ** (1 + int(ROT[i])))
                    pha = 0.0 if x >= 0 else 180.0
                    lines.append(f"{per:.17e} {bd:.17e} {bd:.17e} {i + 1} {abs(x):.17e} {pha} {x:.17e} 0.0")
        texts[".8"] = "\n".join(lines) + "\n"
    with file_errors():
        for suffix, text in texts.items():
            stem.with_suffix(suffix).write_text(text, encoding="utf-8")
