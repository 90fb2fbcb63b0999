"""Animation of a DP run: the hull moving in the north-east plane, its thrust arrows, the set-point.

:func:`animate` turns a :class:`marine.sim.SimResult` into a
:class:`matplotlib.animation.FuncAnimation` (Agg canvas, no window) and, given a ``.gif`` path,
writes it as a looping GIF with Pillow (a matplotlib dependency: no video encoder is needed), the
frames blitted over a background drawn once. The drawing rests on three pure functions that the
tests check against hand geometry:

* :func:`hull_outline`: a ship-shaped polygon in the body frame (x forward, y starboard, origin at
  the reference point midships): pointed bow at ``x = +L/2``, parallel mid-body of beam ``B``,
  square transom at ``x = -L/2``;
* :func:`place`: body points to the plot plane for a pose ``(north, east, psi)``: plot
  ``x = east``, ``y = north`` (a chart: north up), rotated by ``psi`` (0: bow to the north, pi/2:
  bow to the east);
* :func:`thrust_arrows`: per thruster, an arrow from its position ``(l_x, l_y)`` placed the same
  way, along ``psi + alpha`` (the direction of the force on the hull), of length
  ``scale * f / max(|f_min|, f_max)`` (a negative thrust points the other way).

The vessel models carry no beam: unless ``beam`` is given, the drawn hull has
``B = L / DEFAULT_LENGTH_BEAM_RATIO`` (4.5, about the ratio of the built-in OSV, 83 m by 18 m,
and of CyberShip II, 1.255 m by 0.29 m). Only the picture depends on it.

Examples
--------
>>> import numpy as np
>>> from marine.animation import hull_outline, place
>>> bow = place(hull_outline(80.0)[:1], north=10.0, east=5.0, psi=np.pi / 2)[0]
>>> [round(float(c), 6) for c in bow]  # psi = pi/2: the bow 40 m east of the reference point
[45.0, 10.0]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from marine import checks
from marine.config import MAX_DIMENSION, MIN_DIMENSION
from marine.errors import ConfigError, file_errors

if TYPE_CHECKING:
    from matplotlib.animation import FuncAnimation

    from marine._core.vessel import Thrusters
    from marine.sim import SimResult

__all__ = [
    "BOW_FRACTION",
    "DEFAULT_ARROW_FRACTION",
    "DEFAULT_LENGTH_BEAM_RATIO",
    "FIGURE_INCHES",
    "MAX_DPI",
    "MAX_FPS",
    "MAX_FRAMES",
    "MAX_GIF_PIXELS",
    "animate",
    "frame_rows",
    "hull_outline",
    "place",
    "thrust_arrows",
]

_F = npt.NDArray[np.float64]

#: Length-to-beam ratio of the drawn hull when ``beam`` is not given (the models carry no beam).
DEFAULT_LENGTH_BEAM_RATIO = 4.5
#: Share of the length over which the bow tapers from the full beam to the stem.
BOW_FRACTION = 0.25
#: Arrow length of a thruster at its rating, as a share of the hull length (default ``arrow_scale``).
DEFAULT_ARROW_FRACTION = 1.0 / 3.0
#: Most frames of one animation (a 200-frame GIF of the supply case takes seconds; see
#: docs/decisions/animation.md).
MAX_FRAMES = 2000
#: Highest resolution, dots per inch of the 6 x 6 inch frames.
MAX_DPI = 200
#: Size of the square figure, inches.
FIGURE_INCHES = 6.0
#: Most pixels of all frames of one GIF (held as 1-byte palette images until written): 2000 frames
#: at the default 80 dpi (480 x 480 pixels), fewer at a higher dpi.
MAX_GIF_PIXELS = 500_000_000
#: Highest frame rate, frames/s (GIF frame durations are whole hundredths of a second).
MAX_FPS = 100.0
#: Largest coordinate, length, thrust or rating the drawing helpers take (m or N; beyond it the
#: arrows and outlines overflow).
MAX_PLOT = 1e12
#: Vertices per side of the tapered bow (the stem excluded).
_BOW_POINTS = 6


def _positive(field: str, value: Any, what: str) -> float:
    """``value`` as a finite float > 0, else a ConfigError naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ConfigError(f"{field}: expected {what}, got {type(value).__name__} {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ConfigError(f"{field}: expected {what}, got {v}")
    return v


def hull_outline(length: float, beam: float | None = None) -> _F:
    """The hull's outline in the body frame, a closed polygon (first vertex not repeated).

    Parameters
    ----------
    length : float
        Hull length L, m (finite, > 0).
    beam : float, optional
        Beam B, m (finite, 0 < B <= L); default ``L / DEFAULT_LENGTH_BEAM_RATIO``.

    Returns
    -------
    numpy.ndarray
        Vertices ``(n, 2)`` as ``[x, y]`` (m; x forward, y starboard, origin midships on the
        centre line), in order: the stem ``(L/2, 0)`` first, then the starboard side aft to the
        transom corners ``(-L/2, B/2)`` and ``(-L/2, -B/2)``, then the port side forward. The
        forward ``BOW_FRACTION`` of the length tapers as ``y = B/2 (1 - s^2)`` (s from 0 at the
        shoulder to 1 at the stem); the rest is parallel mid-body of beam ``B`` ending in a square transom.
    """
    length = _positive("length", length, "a finite hull length > 0 m")
    b = length / DEFAULT_LENGTH_BEAM_RATIO if beam is None else _positive("beam", beam, "a finite beam > 0 m")
    if b > length:
        raise ConfigError(f"beam: expected a beam <= the hull length {length:g} m, got {b:g}")
    x_sh = length / 2.0 - BOW_FRACTION * length  # shoulder: where the taper starts
    s = np.linspace(0.0, 1.0, _BOW_POINTS, endpoint=False)  # shoulder .. just short of the stem
    x_bow = x_sh + s * (length / 2.0 - x_sh)
    y_bow = b / 2.0 * (1.0 - s**2)
    stbd = np.column_stack([x_bow[::-1], y_bow[::-1]])  # from near the stem aft to the shoulder
    port = np.column_stack([x_bow, -y_bow])  # from the shoulder forward
    pts = np.vstack(
        [
            [[length / 2.0, 0.0]],
            stbd,
            [[-length / 2.0, b / 2.0], [-length / 2.0, -b / 2.0]],
            port,
        ]
    )
    return np.ascontiguousarray(pts, dtype=np.float64)


def place(points: npt.ArrayLike, north: float, east: float, psi: float) -> _F:
    """Body-frame points in the plot plane of the pose ``(north, east, psi)``.

    Parameters
    ----------
    points : array_like
        ``(n, 2)`` body coordinates ``[x, y]``, m (x forward, y starboard).
    north, east : float
        Position of the body origin, m (NED).
    psi : float
        Heading, rad (0: x points north; pi/2: x points east).

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` plot coordinates ``[east, north]``, m: ``north + x cos psi - y sin psi`` and
        ``east + x sin psi + y cos psi`` (the rotation R(psi) of the NED frame), east first.
    """
    p = checks.array("points", points, lo=-MAX_PLOT, hi=MAX_PLOT).reshape(-1, 2)
    north = checks.number("north", north, -MAX_PLOT, MAX_PLOT)
    east = checks.number("east", east, -MAX_PLOT, MAX_PLOT)
    psi = checks.number("psi", psi)
    c, s = math.cos(psi), math.sin(psi)
    n = north + p[:, 0] * c - p[:, 1] * s
    e = east + p[:, 0] * s + p[:, 1] * c
    return np.column_stack([e, n])


def thrust_arrows(
    l_x: npt.ArrayLike,
    l_y: npt.ArrayLike,
    thrust: npt.ArrayLike,
    alpha: npt.ArrayLike,
    rating: npt.ArrayLike,
    north: float,
    east: float,
    psi: float,
    scale: float,
) -> tuple[_F, _F]:
    """Thrust arrows in the plot plane: their tails and their vectors.

    Parameters
    ----------
    l_x, l_y : array_like
        ``(k,)`` thruster positions in the body frame, m.
    thrust : array_like
        ``(k,)`` delivered thrust, N (signed).
    alpha : array_like
        ``(k,)`` thrust direction in the body frame, rad (0: forward, pi/2: to starboard).
    rating : array_like
        ``(k,)`` thrust that draws an arrow of length ``scale``, N (> 0): the bank's
        ``max(|f_min|, f_max)``.
    north, east, psi : float
        Pose of the vessel (m, m, rad).
    scale : float
        Arrow length of a thruster at its rating, m.

    Returns
    -------
    tails : numpy.ndarray
        ``(k, 2)`` plot coordinates ``[east, north]`` of each thruster (:func:`place`).
    vectors : numpy.ndarray
        ``(k, 2)`` arrow components ``[d_east, d_north]``, m: ``scale * f / rating`` along
        ``psi + alpha``, i.e. ``[sin(psi + alpha), cos(psi + alpha)]`` times that length.
    """
    lx = checks.array("l_x", l_x, ndim=1, lo=-MAX_PLOT, hi=MAX_PLOT)
    k = lx.size
    ly = checks.array("l_y", l_y, ndim=1, size=k, lo=-MAX_PLOT, hi=MAX_PLOT)
    f = checks.array("thrust", thrust, ndim=1, size=k, lo=-MAX_PLOT, hi=MAX_PLOT)
    a = checks.array("alpha", alpha, ndim=1, size=k)
    r = checks.array("rating", rating, ndim=1, size=k, lo=1.0 / MAX_PLOT, hi=MAX_PLOT)
    scale = checks.number("scale", scale, 0.0, MAX_PLOT, lo_open=True)
    tails = place(np.column_stack([lx, ly]), north, east, psi)
    size = scale * f / r
    vectors = np.column_stack([size * np.sin(psi + a), size * np.cos(psi + a)])
    return tails, vectors


def frame_rows(rows: int, frames: int) -> npt.NDArray[np.int64]:
    """Row indices of ``min(frames, rows)`` frames spread evenly over ``rows`` rows.

    Parameters
    ----------
    rows : int
        Rows of the result (>= 1).
    frames : int
        Frames asked for (>= 1).

    Returns
    -------
    numpy.ndarray
        Strictly increasing int64 indices, the first 0 and (with two frames or more) the last
        ``rows - 1``: ``floor(j (rows - 1) / (n - 1) + 1/2)`` for ``j = 0 .. n - 1``; their
        spacing is at least 1, so no row repeats.
    """
    n = min(frames, rows)
    if n == 1:
        return np.zeros(1, dtype=np.int64)
    j = np.arange(n, dtype=np.int64)
    return (j * (rows - 1) * 2 + (n - 1)) // (2 * (n - 1))  # floor(j (rows-1)/(n-1) + 1/2), exact


def _channels(result: SimResult, names: Sequence[str]) -> dict[str, _F]:
    missing = [n for n in names if n not in result.names]
    if missing:
        raise ConfigError(
            f"result: expected the channels {', '.join(missing)} (a marine.sim.simulate run records them; "
            f"channels= left them out?), got {len(result.names)} channels"
        )
    out = {}
    for n in names:
        col = np.asarray(result[n], dtype=np.float64)
        bad = np.flatnonzero(~np.isfinite(col))
        if bad.size:
            raise ConfigError(f"result[{n!r}]: expected finite values, got {col[bad[0]]} at row {int(bad[0])}")
        out[n] = col
    return out


def _bank(thrusters: Thrusters, result: SimResult) -> dict[str, Any]:
    spec = thrusters.specs()
    names = list(spec["name"])
    # the result's thrusters: every f_<name> that has its f_cmd_<name> (the engine logs both)
    logged = [n[2:] for n in result.names if n.startswith("f_") and f"f_cmd_{n[2:]}" in result.names]
    if logged and sorted(names) != sorted(logged):  # without f_cmd_ channels: the f_/alpha_ check names them
        raise ConfigError(
            f"thrusters: expected the bank of the run (its f_ channels name {logged}), got thrusters {names}"
        )
    rating = np.maximum(np.abs(np.asarray(spec["f_min"], dtype=np.float64)), np.asarray(spec["f_max"]))
    if np.any(~(rating > 0.0)):
        raise ConfigError(f"thrusters: expected max(|f_min|, f_max) > 0 N for every thruster, got {rating.tolist()}")
    return {"names": names, "l_x": spec["l_x"], "l_y": spec["l_y"], "rating": rating}


def _gif_path(path: str | Path) -> Path:
    p = Path(path)
    if p.suffix.lower() != ".gif":
        raise ConfigError(
            f"path: expected a file name ending in .gif (a looping GIF written with Pillow; "
            f"no video encoder is used), got {str(path)!r}"
        )
    if not p.parent.is_dir():
        raise ConfigError(f"path: expected a file in an existing folder, got {str(path)!r} ({p.parent} is none)")
    return p


def animate(
    result: SimResult,
    thrusters: Thrusters | None = None,
    *,
    length: float,
    beam: float | None = None,
    frames: int = 200,
    fps: float = 10.0,
    trail: bool = True,
    arrow_scale: float | None = None,
    path: str | Path | None = None,
    dpi: int = 80,
    title: str | None = None,
) -> FuncAnimation:
    """An animation of a DP run in the north-east plane (north up, east right).

    Each frame shows the low-frequency track up to that time (``trail``), the set-point (a cross
    and the dashed hull outline at the set-point heading), the hull at the low-frequency pose,
    one thrust arrow per thruster when ``thrusters`` is given (:func:`thrust_arrows`, delivered
    thrust ``f_<name>`` along ``alpha_<name>``), and the time. The axes are fixed over the run.

    Parameters
    ----------
    result : marine.sim.SimResult
        The run; needs the channels ``t``, ``north``, ``east``, ``psi``, ``north_ref``,
        ``east_ref``, ``psi_ref`` and, with ``thrusters``, ``f_<name>`` and ``alpha_<name>`` of
        every thruster (finite values).
    thrusters : marine.vessels.Thrusters, optional
        The bank of the run (positions and ratings); its names must be those of the run.
    length : float
        Hull length, m (``Vessel3.length``; within ``marine.config.MIN_DIMENSION`` ..
        ``MAX_DIMENSION``, 1 cm .. 10 km).
    beam : float, optional
        Beam, m (0 < beam <= length); default ``length / DEFAULT_LENGTH_BEAM_RATIO`` (4.5).
    frames : int
        Frames, 1 .. :data:`MAX_FRAMES`; spread evenly over the rows (:func:`frame_rows`), at
        most one per row.
    fps : float
        Frames per second of playback, 0 < fps <= :data:`MAX_FPS`.
    trail : bool
        Draw the track so far.
    arrow_scale : float, optional
        Arrow length of a thruster at its rating, m (0 < arrow_scale <= ``MAX_DIMENSION``; default
        ``DEFAULT_ARROW_FRACTION * length``).
    path : str or pathlib.Path, optional
        Write the animation there as a looping GIF (Pillow); the name must end in ``.gif`` and
        its folder must exist.
    dpi : int
        Dots per inch of the 6 x 6 inch frames, 20 .. :data:`MAX_DPI` (80: 480 x 480 pixels);
        with ``path``, ``frames * (6 dpi)^2 <=`` :data:`MAX_GIF_PIXELS`.
    title : str, optional
        Title above the axes.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        On a figure with an Agg canvas (not registered with pyplot, nothing to close); its first
        frame is drawn. ``list(anim.new_frame_seq())`` are the rows shown.

    Raises
    ------
    marine.ConfigError
        A missing or non-finite channel, a bank that does not match the run, or a parameter out
        of range (the message names it).
    marine.FileError
        The GIF could not be written (permissions, a full disk).

    Examples
    --------
    >>> from marine.sim import Pid, simulate
    >>> from marine.vessels import Vessel3, thrusters_for
    >>> v = Vessel3.builtin("supply")
    >>> r = simulate(v, thrusters_for("supply"), Pid.from_bandwidth(v, 0.08), dt=0.1, control_dt=0.5,
    ...              duration=5.0, eta0=[2.0, 1.0, 0.1])
    >>> anim = animate(r, thrusters_for("supply"), length=v.length, frames=4)
    >>> len(list(anim.new_frame_seq()))
    4
    """
    # every check before anything is drawn or allocated
    if isinstance(frames, bool) or not isinstance(frames, int | np.integer) or not 1 <= frames <= MAX_FRAMES:
        raise ConfigError(f"frames: expected an integer in 1 .. {MAX_FRAMES}, got {frames!r}")
    fps = _positive("fps", fps, f"a frame rate in (0, {MAX_FPS:g}] frames/s")
    if fps > MAX_FPS:
        raise ConfigError(f"fps: expected a frame rate in (0, {MAX_FPS:g}] frames/s, got {fps:g}")
    if isinstance(dpi, bool) or not isinstance(dpi, int | np.integer) or not 20 <= dpi <= MAX_DPI:
        raise ConfigError(f"dpi: expected an integer in 20 .. {MAX_DPI}, got {dpi!r}")
    pixels = int(frames) * (int(dpi * FIGURE_INCHES) ** 2)
    if path is not None and pixels > MAX_GIF_PIXELS:
        raise ConfigError(
            f"frames: expected frames * (6 dpi)^2 <= {MAX_GIF_PIXELS:.0e} pixels of GIF frames held in memory, "
            f"got {int(frames)} frames at dpi {int(dpi)} ({pixels:.3g} pixels; fewer frames or a lower dpi)"
        )
    length = checks.number("length", length, MIN_DIMENSION, MAX_DIMENSION, unit="m (the hull length)")
    outline = hull_outline(length, beam)
    scale = (
        DEFAULT_ARROW_FRACTION * length
        if arrow_scale is None
        else checks.number("arrow_scale", arrow_scale, 0.0, MAX_DIMENSION, lo_open=True, unit="m")
    )
    gif = None if path is None else _gif_path(path)
    names = getattr(result, "names", None)
    if not isinstance(names, tuple) or not hasattr(result, "data"):
        raise ConfigError(f"result: expected a marine.sim.SimResult, got {type(result).__name__}")
    bank = None if thrusters is None else _bank(thrusters, result)
    wanted = ["t", "north", "east", "psi", "north_ref", "east_ref", "psi_ref"]
    if bank is not None:
        wanted += [f"{p}{n}" for n in bank["names"] for p in ("f_", "alpha_")]
    ch = _channels(result, wanted)
    rows = int(result.data.shape[0])
    if rows < 1:
        raise ConfigError("result: expected at least one row, got 0")
    idx = frame_rows(rows, int(frames))

    from matplotlib.animation import FuncAnimation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon

    fig = Figure(figsize=(FIGURE_INCHES, FIGURE_INCHES), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    t, n, e, psi = ch["t"], ch["north"], ch["east"], ch["psi"]
    n_ref, e_ref, psi_ref = ch["north_ref"], ch["east_ref"], ch["psi_ref"]
    # fixed square axes: every position and set-point, plus the hull and a full arrow around them
    margin = 0.5 * length + scale + 0.05 * length
    lo_e, hi_e = min(e.min(), e_ref.min()) - margin, max(e.max(), e_ref.max()) + margin
    lo_n, hi_n = min(n.min(), n_ref.min()) - margin, max(n.max(), n_ref.max()) + margin
    half = max(hi_e - lo_e, hi_n - lo_n) / 2.0
    ce, cn = (lo_e + hi_e) / 2.0, (lo_n + hi_n) / 2.0
    ax.set_xlim(ce - half, ce + half)
    ax.set_ylim(cn - half, cn + half)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title)

    (track,) = ax.plot([], [], lw=1.0, color="C0", label="low-frequency track")
    (sp_mark,) = ax.plot([], [], "k+", ms=12, mew=2, label="set-point")
    sp_hull = Polygon(outline, closed=True, fill=False, ls="--", ec="0.5", lw=0.8)
    hull = Polygon(outline, closed=True, fc="C0", ec="k", alpha=0.35, lw=1.0)
    ax.add_patch(sp_hull)
    ax.add_patch(hull)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", family="monospace")
    moving: list[Any] = [track, sp_mark, sp_hull, hull, label]
    quiv = None
    f_cols = a_cols = np.zeros((rows, 0))
    if bank is not None:
        k = len(bank["names"])
        zero = np.zeros(k)
        quiv = ax.quiver(zero, zero, zero, zero, angles="xy", scale_units="xy", scale=1.0, color="C3", width=0.006)
        f_cols = np.column_stack([ch[f"f_{m}"] for m in bank["names"]])
        a_cols = np.column_stack([ch[f"alpha_{m}"] for m in bank["names"]])
        moving.append(quiv)
    ax.legend(loc="lower right", fontsize=8)
    # enough decimals that the labels of two frames differ (a GIF writer merges equal frames)
    step = float(np.min(np.diff(t[idx]))) if idx.size > 1 else 1.0
    digits = min(6, max(1, math.ceil(-math.log10(step)) + 1)) if step > 0 else 6

    def draw(i: int) -> list[Any]:
        track.set_data(e[: i + 1] if trail else [], n[: i + 1] if trail else [])
        sp_mark.set_data([e_ref[i]], [n_ref[i]])
        sp_hull.set_xy(place(outline, n_ref[i], e_ref[i], psi_ref[i]))
        hull.set_xy(place(outline, n[i], e[i], psi[i]))
        if quiv is not None and bank is not None:
            tails, vec = thrust_arrows(
                bank["l_x"], bank["l_y"], f_cols[i], a_cols[i], bank["rating"], n[i], e[i], psi[i], scale
            )
            quiv.set_offsets(tails)
            quiv.set_UVC(vec[:, 0], vec[:, 1])
        label.set_text(f"t = {t[i]:.{digits}f} s")
        return moving

    for a in moving:  # drawn over a cached background (blitting), here and in an interactive window
        a.set_animated(True)
    anim = FuncAnimation(fig, draw, frames=idx.tolist(), interval=1000.0 / fps, blit=True, repeat=True)
    fig.canvas.draw()  # starts the animation: its first frame (no "deleted without rendering" warning)
    if gif is not None:
        _write_gif(fig, ax, draw, moving, idx, fps, gif)
    return anim


def _write_gif(
    fig: Any, ax: Any, draw: Any, moving: list[Any], idx: npt.NDArray[np.int64], fps: float, p: Path
) -> None:
    """Every frame blitted over the static background drawn once, quantised to its own 256-colour
    palette (fast octree) and written by Pillow's GIF encoder with the arguments of matplotlib's
    ``PillowWriter`` (``save_all``, ``duration = 1000 / fps`` ms, ``loop = 0``), which instead
    redraws the whole figure for every frame (docs/decisions/animation.md)."""
    from PIL import Image

    canvas = fig.canvas
    canvas.draw()  # the static part: axes, grid, labels, legend (animated artists left out)
    background = canvas.copy_from_bbox(fig.bbox)
    size = canvas.get_width_height()

    def frame(i: int) -> Any:
        canvas.restore_region(background)
        draw(i)
        for a in moving:
            ax.draw_artist(a)
        rgba = Image.frombuffer("RGBA", size, bytes(canvas.buffer_rgba()), "raw", "RGBA", 0, 1)
        return rgba.convert("RGB").quantize(256, method=Image.Quantize.FASTOCTREE)  # 2 ms/frame, median cut 16

    rows = idx.tolist()
    # the frames are drawn as the encoder asks for them (it keeps its own copy of each)
    first = frame(rows[0])
    with file_errors(p):
        first.save(p, save_all=True, append_images=(frame(i) for i in rows[1:]), duration=int(1000.0 / fps), loop=0)
