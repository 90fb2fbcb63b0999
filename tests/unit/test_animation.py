"""marine.animation: the hull and thrust-arrow geometry against hand geometry, the frame counts of
the animation and of the written GIF, every bad input as a ConfigError naming its field, and the
``dp`` scenario's ``[output] animation``.

The geometry references are independent of the code's formulas: a ship heading psi (clockwise
from north) has its bow at ``L/2`` along the unit vector ``(sin psi, cos psi)`` of the (east,
north) plane; a rotation preserves every distance; starboard is to the right of the bow (east
when heading north); a force at angle alpha from the bow points along ``psi + alpha``.
Tolerances: 1e-9 m on lengths of 1-100 m (a few float64 roundings of a sin/cos product).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

import marine
from marine import animation
from marine.animation import frame_rows, hull_outline, place, thrust_arrows
from marine.runners import run_scenario
from marine.sim import Pid, SimResult, simulate
from marine.vessels import Thrusters, Vessel3, thrusters_for

TOL = 1e-9
PSIS = [0.0, math.pi / 6, math.pi / 2, 2.0, math.pi, -2.3, 3 * math.pi / 2, 7.0]


def _heading(psi: float) -> np.ndarray:
    return np.array([math.sin(psi), math.cos(psi)])  # (east, north) of the bow direction


def _shoelace(p: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed area and centroid of a polygon (vertices in order)."""
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    a = cross.sum() / 2.0
    c = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * a)
    return float(a), c


@pytest.fixture(scope="module")
def supply_run() -> tuple[SimResult, Thrusters, Vessel3]:
    v = Vessel3.builtin("supply")
    th = thrusters_for("supply")
    r = simulate(
        v, th, Pid.from_bandwidth(v, 0.08), dt=0.1, control_dt=0.5, duration=2.0, eta0=[3.0, -2.0, 0.2]
    )  # 21 rows
    return r, th, v


# --------------------------------------------------------------------------- hull geometry


def test_hull_outline_is_a_ship_shape() -> None:
    length, beam = 80.0, 16.0
    p = hull_outline(length, beam)
    x, y = p[:, 0], p[:, 1]
    # pointed bow: one vertex at the stem (L/2, 0), the only one that far forward
    assert np.sum(np.isclose(x, length / 2)) == 1 and np.allclose(p[np.argmax(x)], [length / 2, 0.0])
    # square transom: exactly the two corners (-L/2, +-B/2)
    aft = p[np.isclose(x, -length / 2)]
    assert sorted(aft[:, 1].tolist()) == pytest.approx([-beam / 2, beam / 2])
    # beam B, symmetric about the centre line (the mirror image is the same vertex set)
    assert np.max(np.abs(y)) == pytest.approx(beam / 2)
    mirror = {(round(a, 9), round(-b, 9)) for a, b in p}
    assert mirror == {(round(a, 9), round(b, 9)) for a, b in p}
    # parallel mid-body: full beam from the transom to the shoulder, BOW_FRACTION of L short of the stem
    full = x[np.isclose(np.abs(y), beam / 2)]
    assert full.min() == pytest.approx(-length / 2)
    assert full.max() == pytest.approx(length / 2 - animation.BOW_FRACTION * length)
    # area between the mid-body box and the full box (the bow takes part of its last quarter)
    area, _ = _shoelace(p)
    assert (1 - animation.BOW_FRACTION) * length * beam < abs(area) < length * beam


def test_default_beam_is_the_stated_ratio() -> None:
    p = hull_outline(90.0)
    assert 2 * np.max(np.abs(p[:, 1])) == pytest.approx(90.0 / animation.DEFAULT_LENGTH_BEAM_RATIO)


@pytest.mark.parametrize("psi", PSIS)
def test_placed_bow_reference_point_and_congruence(psi: float) -> None:
    length, north, east = 76.2, 12.5, -40.0
    body = hull_outline(length)
    placed = place(body, north, east, psi)
    # the bow: the vertex farthest along the heading, L/2 from the reference point
    bow = placed[np.argmax((placed - [east, north]) @ _heading(psi))]
    assert bow == pytest.approx([east + length / 2 * math.sin(psi), north + length / 2 * math.cos(psi)], abs=TOL)
    # the reference point (body origin) is the pose's position
    assert place([[0.0, 0.0]], north, east, psi)[0] == pytest.approx([east, north], abs=TOL)
    # a rigid motion: every pairwise distance kept, and not a mirror image (same signed area)
    d_body = np.linalg.norm(body[:, None, :] - body[None, :, :], axis=-1)
    d_placed = np.linalg.norm(placed[:, None, :] - placed[None, :, :], axis=-1)
    assert np.allclose(d_body, d_placed, atol=TOL)
    # body (x, y) with y to starboard is a left-handed picture of (east, north): the area flips sign once
    a_body, c_body = _shoelace(body)
    a_placed, c_placed = _shoelace(placed)
    assert a_placed == pytest.approx(-a_body, rel=1e-12)
    # the area centroid lies on the centre line (symmetry) and moves with the hull
    assert c_body[1] == pytest.approx(0.0, abs=TOL)
    assert c_placed == pytest.approx(np.array([east, north]) + c_body[0] * _heading(psi), abs=TOL)


def test_cardinal_headings_by_hand() -> None:
    # psi = 0: bow north, starboard east; psi = pi/2: bow east, starboard south
    p = place([[10.0, 0.0], [0.0, 3.0]], north=1.0, east=2.0, psi=0.0)
    assert p == pytest.approx(np.array([[2.0, 11.0], [5.0, 1.0]]), abs=TOL)
    p = place([[10.0, 0.0], [0.0, 3.0]], north=1.0, east=2.0, psi=math.pi / 2)
    assert p == pytest.approx(np.array([[12.0, 1.0], [2.0, -2.0]]), abs=TOL)


# --------------------------------------------------------------------------- thrust arrows


@settings(max_examples=200, deadline=None)
@given(
    psi=st.floats(-10.0, 10.0),
    alpha=st.floats(-math.pi, math.pi),
    f=st.floats(1.0, 4e5),
    rating=st.floats(1e3, 1e6),
)
def test_arrow_points_along_psi_plus_alpha_with_length_proportional_to_thrust(
    psi: float, alpha: float, f: float, rating: float
) -> None:
    scale = 25.0
    tails, vec = thrust_arrows([-30.0], [4.0], [f], [alpha], [rating], 5.0, -7.0, psi, scale)
    assert np.linalg.norm(vec[0]) == pytest.approx(scale * f / rating, rel=1e-12)
    assert vec[0] / np.linalg.norm(vec[0]) == pytest.approx(_heading(psi + alpha), abs=1e-12)
    # the tail is the thruster's position, placed like the hull
    assert tails[0] == pytest.approx(place([[-30.0, 4.0]], 5.0, -7.0, psi)[0], abs=TOL)
    # a negative thrust points the other way, same length; twice the thrust, twice the arrow
    _, neg = thrust_arrows([-30.0], [4.0], [-f], [alpha], [rating], 5.0, -7.0, psi, scale)
    assert neg[0] == pytest.approx(-vec[0], abs=1e-12)
    _, dbl = thrust_arrows([-30.0], [4.0], [2 * f], [alpha], [rating], 5.0, -7.0, psi, scale)
    assert dbl[0] == pytest.approx(2 * vec[0], rel=1e-12, abs=1e-12)


def test_arrow_by_hand() -> None:
    # heading east, an azimuth 10 m forward and 2 m to starboard pushing to starboard (alpha = pi/2)
    # at its full rating: tail 10 m east and 2 m south of the reference point, arrow pointing south
    tails, vec = thrust_arrows([10.0], [2.0], [2e5], [math.pi / 2], [2e5], 0.0, 0.0, math.pi / 2, 20.0)
    assert tails[0] == pytest.approx([10.0, -2.0], abs=TOL)
    assert vec[0] == pytest.approx([0.0, -20.0], abs=TOL)


# --------------------------------------------------------------------------- frames


@pytest.mark.parametrize(("rows", "frames"), [(1, 1), (1, 5), (2, 2), (21, 5), (21, 21), (21, 50), (4001, 200), (7, 6)])
def test_frame_rows_spread_evenly(rows: int, frames: int) -> None:
    idx = frame_rows(rows, frames)
    n = min(rows, frames)
    assert len(idx) == n and idx[0] == 0
    if n > 1:
        gaps = np.diff(idx)
        assert idx[-1] == rows - 1 and gaps.min() >= 1
        # even: the gaps are the two integers around (rows - 1) / (n - 1)
        assert gaps.max() - gaps.min() <= 1
        assert gaps.min() <= (rows - 1) / (n - 1) <= gaps.max()


def test_animation_and_gif_frame_counts(supply_run: Any, tmp_path: Path) -> None:
    r, th, v = supply_run
    rows = r.data.shape[0]
    anim = animation.animate(r, th, length=v.length, frames=5)
    assert len(list(anim.new_frame_seq())) == 5
    anim = r.animate(th, length=v.length, frames=rows + 30)  # more asked than rows: one per row
    assert list(anim.new_frame_seq()) == list(range(rows))
    p = tmp_path / "run.gif"
    animation.animate(r, th, length=v.length, frames=4, fps=5.0, path=p, dpi=40)
    with Image.open(p) as im:
        assert im.n_frames == 4
        assert im.size == (int(6 * 40), int(6 * 40))
        assert im.info["duration"] == 200  # ms per frame at 5 frames/s
    p1 = tmp_path / "one.gif"
    animation.animate(r, th, length=v.length, frames=1, path=p1, dpi=30)
    with Image.open(p1) as im:
        assert im.n_frames == 1
    p2 = tmp_path / "all.GIF"
    animation.animate(r, None, length=v.length, frames=1000, path=p2, dpi=30, trail=False)
    with Image.open(p2) as im:
        assert im.n_frames == rows


# --------------------------------------------------------------------------- errors


def _bad_cases(r: SimResult, th: Thrusters, v: Vessel3, tmp: Path) -> list[tuple[dict[str, Any], str]]:
    length = v.length
    return [
        ({"frames": 0}, "frames"),
        ({"frames": animation.MAX_FRAMES + 1}, "frames"),
        ({"frames": 2.5}, "frames"),
        ({"frames": True}, "frames"),
        ({"fps": 0.0}, "fps"),
        ({"fps": -1.0}, "fps"),
        ({"fps": math.nan}, "fps"),
        ({"fps": animation.MAX_FPS * 2}, "fps"),
        ({"length": 0.0}, "length"),
        ({"length": -5.0}, "length"),
        ({"length": math.nan}, "length"),
        ({"length": math.inf}, "length"),
        ({"length": 1e308}, "length"),  # beyond MAX_DIMENSION: the axis ticks would overflow
        ({"length": 5e-324}, "length"),
        ({"arrow_scale": 1e308}, "arrow_scale"),
        ({"beam": 0.0}, "beam"),
        ({"beam": 2 * length}, "beam"),
        ({"arrow_scale": -1.0}, "arrow_scale"),
        ({"dpi": 5}, "dpi"),
        ({"path": tmp / "run.mp4"}, "path"),
        ({"path": tmp / "run"}, "path"),
        ({"path": tmp / "no_such_folder" / "run.gif"}, "path"),
        ({"path": tmp / "big.gif", "frames": animation.MAX_FRAMES, "dpi": animation.MAX_DPI}, "frames"),
        ({"thrusters": thrusters_for("cybership3")}, "thrusters"),
    ]


def test_every_bad_input_is_a_config_error_naming_its_field(supply_run: Any, tmp_path: Path) -> None:
    r, th, v = supply_run
    for kw, field in _bad_cases(r, th, v, tmp_path):
        args: dict[str, Any] = {"thrusters": th, "length": v.length, **kw}
        with pytest.raises(marine.ConfigError, match=field) as e:
            animation.animate(r, **args)
        assert field in str(e.value).split(":")[0], (kw, str(e.value))
    assert not list(tmp_path.iterdir())  # nothing written by a refused call


def test_missing_and_non_finite_channels(supply_run: Any) -> None:
    r, th, v = supply_run
    few = simulate(
        v, th, Pid.from_bandwidth(v, 0.08), dt=0.1, control_dt=0.5, duration=1.0, channels=["t", "north", "east", "psi"]
    )
    with pytest.raises(marine.ConfigError, match="north_ref, east_ref, psi_ref"):
        animation.animate(few, length=v.length)
    no_thrust = simulate(
        v,
        th,
        Pid.from_bandwidth(v, 0.08),
        dt=0.1,
        control_dt=0.5,
        duration=1.0,
        channels=["t", "north", "east", "psi", "north_ref", "east_ref", "psi_ref"],
    )
    animation.animate(no_thrust, length=v.length, frames=2)  # no bank: no thrust channels needed
    with pytest.raises(marine.ConfigError, match="f_port_main, alpha_port_main"):
        animation.animate(no_thrust, th, length=v.length, frames=2)
    # a run recorded with the thrust channels but not the commands: the bank is matched by name
    only = simulate(
        v,
        th,
        Pid.from_bandwidth(v, 0.08),
        dt=0.1,
        control_dt=0.5,
        duration=1.0,
        channels=["t", "north", "east", "psi", "north_ref", "east_ref", "psi_ref"]
        + [f"{p}{n}" for n in th.names for p in ("f_", "alpha_")],
    )
    assert len(list(animation.animate(only, th, length=v.length, frames=3).new_frame_seq())) == 3
    data = r.data.copy()
    data[3, r.names.index("north")] = math.nan
    with pytest.raises(marine.ConfigError, match=r"result\['north'\].*row 3"):
        animation.animate(SimResult(r.names, data), th, length=v.length)
    with pytest.raises(marine.ConfigError, match="result"):
        animation.animate({"t": np.zeros(3)}, length=v.length)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- scenario output

SCENARIO = """kind = "dp"
title = "tiny"

[run]
duration = 3.0
dt = 0.1
control_dt = 0.5
seed = 1

[vessel]
model = "supply"
eta0 = [3.0, -2.0, 5.0]

[output]
parquet = false
csv = false
plots = false
"""


def test_dp_scenario_writes_trajectory_gif(tmp_path: Path) -> None:
    src = tmp_path / "tiny.toml"
    src.write_text(SCENARIO + "animation = true\nanimation_frames = 6\n", encoding="utf-8")
    res = run_scenario(str(src), tmp_path / "out")
    gif = tmp_path / "out" / "trajectory.gif"
    assert gif in res.files
    with Image.open(gif) as im:
        assert im.n_frames == 6
    # the default writes no animation (existing scenarios' output is unchanged)
    src.write_text(SCENARIO, encoding="utf-8")
    res = run_scenario(str(src), tmp_path / "plain")
    assert not (tmp_path / "plain" / "trajectory.gif").exists()
    assert [f.name for f in res.files] == ["summary.md"]


@pytest.mark.parametrize("frames", [0, animation.MAX_FRAMES + 1])
def test_dp_scenario_animation_frames_bounded(tmp_path: Path, frames: int) -> None:
    src = tmp_path / "bad.toml"
    src.write_text(SCENARIO + f"animation = true\nanimation_frames = {frames}\n", encoding="utf-8")
    with pytest.raises(marine.ConfigError, match="output.animation_frames"):
        run_scenario(str(src), tmp_path / "out")
    assert not (tmp_path / "out").exists()
