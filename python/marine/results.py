"""What every result object offers: ``to_pandas()``, ``plot()``, a short ``repr`` and Jupyter HTML.

A result class derives from :class:`Result` and defines :meth:`Result.to_pandas` (one row per
sample, direction or run, SI units and the ``_deg`` suffix as everywhere) and, if its natural
picture is not "every column against the first", :meth:`Result.plot`. :meth:`Result.summary`
gives the few numbers shown by ``repr`` and at the top of the Jupyter display.

matplotlib and pandas are imported when first needed.

Examples
--------
>>> from marine import waves
>>> res = waves.wave_field(waves.spectrum("jonswap", 2.0, tp=8.0), seed=1).time_series(0.5, 4)
>>> list(res.to_pandas().columns)
['t', 'elevation']
"""

from __future__ import annotations

import abc
import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from marine.errors import ConfigError, file_errors

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["Result", "RunOutput", "RunResult", "frame_html", "plot_frame", "save_figure"]

#: Rows shown by the Jupyter display (head and tail).
HTML_ROWS = 10


def plot_frame(df: pd.DataFrame, x: str | None = None, columns: list[str] | None = None, ax: Any = None) -> Any:
    """Plot ``columns`` (default: every numeric column but ``x``) of ``df`` against ``x``
    (default: the first column) on ``ax`` (default: a new figure); returns the axes."""
    import matplotlib.pyplot as plt

    if df.shape[1] == 0:
        raise ConfigError("columns: nothing to plot, the result has no columns")
    x = df.columns[0] if x is None else x
    cols = columns if columns is not None else [c for c in df.columns if c != x and df[c].dtype.kind in "fiu"]
    for name, c in [("x", x)] + [(f"columns[{i}]", c) for i, c in enumerate(cols)]:
        if c not in df.columns:
            raise ConfigError(f"{name}: expected one of the result's columns {list(map(str, df.columns))}, got {c!r}")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4))
    for c in cols:
        ax.plot(df[x], df[c], label=str(c))
    ax.set_xlabel(str(x))
    if len(cols) > 1:
        ax.legend(fontsize=8)
    elif cols:
        ax.set_ylabel(str(cols[0]))
    ax.grid(True, alpha=0.3)
    return ax


def save_figure(fig: Any, path: Path, dpi: int = 110) -> Path:
    """Write a matplotlib figure to a PNG file and close it (the run reports' one way to save a plot).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; closed afterwards (``pyplot.close``).
    path : pathlib.Path
        Output file.
    dpi : int
        Resolution, dots per inch (the bounding box is ``"tight"``).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    import matplotlib.pyplot as plt

    try:
        with file_errors(path):
            fig.savefig(path, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path


def frame_html(title: str, summary: dict[str, Any], df: pd.DataFrame) -> str:
    """HTML of a result for Jupyter: the title, the summary numbers, head and tail of ``df``."""
    items = "".join(f"<li>{html.escape(str(k))}: {html.escape(_fmt(v))}</li>" for k, v in summary.items())
    table = df.to_html(max_rows=HTML_ROWS, max_cols=12, float_format=lambda v: f"{v:.6g}")
    return f"<div><strong>{html.escape(title)}</strong><ul>{items}</ul>{table}</div>"


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


class Result(abc.ABC):
    """Base of the result classes: ``to_pandas()``, ``plot()``, ``repr`` and ``_repr_html_``.

    A subclass must define :meth:`to_pandas` (it cannot be instantiated otherwise).
    """

    @abc.abstractmethod
    def to_pandas(self) -> pd.DataFrame:
        """The result as a DataFrame (copies the data)."""

    def summary(self) -> dict[str, Any]:
        """The few numbers that describe the result (shown by ``repr``)."""
        return {}

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Every numeric column against the first one; returns the matplotlib axes."""
        return plot_frame(self.to_pandas(), ax=ax, **kwargs)

    def __repr__(self) -> str:
        s = ", ".join(f"{k}={_fmt(v)}" for k, v in self.summary().items())
        return f"{type(self).__name__}({s})"

    def _repr_html_(self) -> str:
        return frame_html(type(self).__name__, self.summary(), self.to_pandas())


@dataclass
class RunResult:
    """What ``marine run`` wrote: the output folder, its files and the run's metrics (the kind's
    :attr:`marine.kinds.Kind.metrics`, then any run-only numbers)."""

    out: Path
    files: list[Path] = field(default_factory=list)
    summary: dict[str, float] = field(default_factory=dict)


@dataclass
class RunOutput:
    """What one run of a sweep batch returns: the kind's metrics, optional decimated time series."""

    metrics: dict[str, float]
    timeseries: dict[str, Any] | None = None
