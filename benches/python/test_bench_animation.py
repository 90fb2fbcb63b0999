"""Time to write the animation of a DP run (docs/decisions/animation.md records the numbers).

Run (not part of the test suite)::

    .venv/bin/python -m pytest benches/python/test_bench_animation.py -m benchmark --benchmark-enable \\
        -p no:cacheprovider --benchmark-columns=median,iqr,rounds

Group ``gif``: a 200-frame GIF (480 x 480 pixels, 80 dpi) of the bundled supply case
(``dp_supply_station_keeping``, 1200 s, 12,001 rows) written by :func:`marine.animation.animate`
(frames blitted over a background drawn once, Pillow's GIF encoder), against the same animation
saved by matplotlib's ``Animation.save`` with ``PillowWriter`` (a full figure draw per frame, and
one more for the frame it grabs); ``figure``: :func:`marine.animation.animate` without a file (the
figure, its artists and the first frame). Nothing is asserted about time; both GIFs are checked to
hold 200 frames.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from marine import dp_runner
from marine.animation import animate
from marine.config import load_toml, resolve_scenario

pytestmark = pytest.mark.benchmark

_DATA = load_toml(resolve_scenario("dp_supply_station_keeping"))
_DATA.pop("sweep", None)
SC = dp_runner.validate_scenario(_DATA)
(VESSEL, BANK, *_), _ = dp_runner._parts(SC, SC.run.seed)
RES = dp_runner.build(SC, SC.run.seed)


def _frames(p: Path) -> int:
    with Image.open(p) as im:
        return int(im.n_frames)


@pytest.mark.benchmark(group="gif")
def test_gif_blitted(benchmark: Any, tmp_path: Path) -> None:
    p = tmp_path / "a.gif"
    benchmark.pedantic(lambda: animate(RES, BANK, length=VESSEL.length, frames=200, path=p), rounds=3, iterations=1)
    assert _frames(p) == 200


@pytest.mark.benchmark(group="gif")
def test_gif_pillowwriter_save(benchmark: Any, tmp_path: Path) -> None:
    from matplotlib.animation import PillowWriter

    p = tmp_path / "b.gif"

    def run() -> None:
        anim = animate(RES, BANK, length=VESSEL.length, frames=200)
        anim.save(str(p), writer=PillowWriter(fps=10), dpi=80)

    benchmark.pedantic(run, rounds=3, iterations=1)
    assert _frames(p) == 200


@pytest.mark.benchmark(group="figure")
def test_figure_only(benchmark: Any) -> None:
    benchmark.pedantic(lambda: animate(RES, BANK, length=VESSEL.length, frames=200), rounds=5, iterations=1)
