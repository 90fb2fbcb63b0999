"""Capability polar plots, tables and a short report."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from marine.capability.model import CapabilityResult
from marine.capability.timedomain import TimeDomainResult
from marine.results import save_figure

__all__ = [
    "footprint_figure",
    "polar_figure",
    "result_table",
    "time_domain_polar_figure",
    "time_domain_table",
    "write_capability_report",
    "write_time_domain_report",
]


def result_table(res: CapabilityResult) -> pd.DataFrame:
    """One row per direction: intact, each single failure, each group, worst single failure."""
    cols: dict[str, object] = {"direction_deg": res.directions_deg, "intact": res.intact}
    for k, v in res.single.items():
        cols[f"fail:{k}"] = v
    for k, v in res.groups.items():
        cols[f"group:{k}"] = v
    if res.single:
        cols["worst_single"] = res.worst_single
    return pd.DataFrame(cols)


def _polar_axes(directions_deg: np.ndarray) -> tuple[Any, Any, np.ndarray]:
    """A capability polar (0 deg = from ahead at the top, clockwise) and its closed angle array, rad."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.5, 6.5))
    ax: Any = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    return fig, ax, np.radians(_closed(directions_deg))


def _finish_polar(ax: Any, title: str) -> None:
    ax.set_rlim(0, 12.5)
    ax.set_rticks(range(0, 13, 2))
    ax.set_title(title, pad=18)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)


def _closed(v: np.ndarray) -> np.ndarray:
    """``v`` with its first value appended (a closed polar curve)."""
    return np.append(v, v[0])


def polar_figure(res: CapabilityResult, title: str):  # type: ignore[no-untyped-def]
    """Polar capability plot: Beaufort level held versus the direction the environment comes from."""
    fig, ax, th = _polar_axes(res.directions_deg)
    ax.plot(th, _closed(res.intact), color="k", lw=2.2, label="intact")
    for k, v in res.single.items():
        ax.plot(th, _closed(v), lw=0.9, alpha=0.8, label=f"fail {k}")
    for k, v in res.groups.items():
        ax.plot(th, _closed(v), lw=1.2, ls="--", label=f"group {k}")
    if res.single:
        ax.fill(th, _closed(res.worst_single), color="tab:red", alpha=0.15, label="worst single failure")
    _finish_polar(ax, title)
    return fig


def write_capability_report(res: CapabilityResult, out: Path, title: str, notes: str = "") -> list[Path]:
    """Write ``capability.csv``, ``capability.parquet``, ``capability_polar.png`` and ``report.md``."""
    out.mkdir(parents=True, exist_ok=True)
    df = result_table(res)
    files = [out / "capability.csv", out / "capability.parquet", out / "capability_polar.png", out / "report.md"]
    df.to_csv(files[0], index=False)
    df.to_parquet(files[1], index=False)
    save_figure(polar_figure(res, title), files[2])
    lines = [
        f"# DP capability: {title}",
        "",
        "Static (DNV-ST-0111 Level-1 style) capability: the highest environment",
        "level (Beaufort number of the stand-in relation) whose mean load the thrusters balance, per",
        "direction the environment comes from (0 deg = from ahead, 90 deg = from starboard).",
        "",
    ]
    if notes:
        lines += [notes, ""]
    lines += [
        "![capability polar](capability_polar.png)",
        "",
        "| case | min level | direction of min | mean level |",
        "|---|---|---|---|",
    ]
    for col in df.columns[1:]:
        v = df[col].to_numpy()
        k = int(np.argmin(v))
        lines.append(f"| {col} | {v[k]:.2f} | {df['direction_deg'][k]:.0f} | {np.mean(v):.2f} |")
    files[3].write_text("\n".join(lines) + "\n", encoding="utf-8")
    return files


def time_domain_table(res: TimeDomainResult) -> pd.DataFrame:
    """One row per direction: time-domain and static limits, their ratio, footprint statistics."""
    return pd.DataFrame(
        {
            "direction_deg": res.directions_deg,
            "time_domain": res.level,
            "static": res.static,
            "ratio": res.ratio,
            "limited": res.limited,
            "radius_m": res.radius,
            "heading_deg": res.heading_deg,
            "levels_simulated": res.evaluations,
        }
    )


def time_domain_polar_figure(res: TimeDomainResult, title: str):  # type: ignore[no-untyped-def]
    """Both polars on one capability plot: static (Level-1 style) and time-domain limits."""
    fig, ax, th = _polar_axes(res.directions_deg)
    ax.plot(th, _closed(res.static), color="k", lw=2.0, label="static (intact)")
    ax.plot(th, _closed(res.level), color="tab:blue", lw=2.0, marker="o", label="time domain")
    _finish_polar(ax, title)
    return fig


def footprint_figure(res: TimeDomainResult, direction_deg: float, radius_limit: float):  # type: ignore[no-untyped-def]
    """Scatter of the low-frequency positions of every seed at the limiting level of one direction."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    k = int(np.argmin(np.abs(res.directions_deg - direction_deg)))
    for i, (north, east) in enumerate(res.footprints[direction_deg]):
        ax.scatter(east, north, s=3, alpha=0.5, label=f"seed {res.seeds[i]}")
    circ = np.linspace(0, 2 * np.pi, 200)
    ax.plot(radius_limit * np.sin(circ), radius_limit * np.cos(circ), "k--", lw=1, label="limit")
    ax.set_aspect("equal")
    ax.set_xlabel("east, m")
    ax.set_ylabel("north, m")
    ax.set_title(f"footprint, environment from {direction_deg:.0f} deg, level {res.level[k]:.2f}")
    ax.legend(fontsize=7, loc="upper right")
    return fig


def write_time_domain_report(res: TimeDomainResult, out: Path, title: str, radius_limit: float) -> list[Path]:
    """Write ``timedomain.csv``/``.parquet``, ``capability_td_polar.png``, one ``footprint_<deg>.png``
    per kept direction and ``report_time_domain.md``."""
    out.mkdir(parents=True, exist_ok=True)
    df = time_domain_table(res)
    files = [out / "timedomain.csv", out / "timedomain.parquet", out / "capability_td_polar.png"]
    df.to_csv(files[0], index=False)
    df.to_parquet(files[1], index=False)
    save_figure(time_domain_polar_figure(res, title), files[2])
    for d in res.footprints:
        files.append(save_figure(footprint_figure(res, d, radius_limit), out / f"footprint_{d:.0f}.png"))
    ratio = res.ratio
    lines = [
        f"# Time-domain DP capability: {title}",
        "",
        "Largest environment level (same relation and loads as the static analysis) at which closed-loop",
        f"simulations with seeds {res.seeds} keep the position within {radius_limit:g} m and the heading within",
        "its limit, next to the static (Level-1 style) intact limit.",
        "",
        "![polars](capability_td_polar.png)",
        "",
        f"Time-domain / static ratio: min {np.nanmin(ratio):.2f}, mean {np.nanmean(ratio):.2f}, "
        f"max {np.nanmax(ratio):.2f}.",
        "",
        "| direction deg | time domain | static | ratio | radius m | heading deg |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in df.iterrows():
        lines.append(
            f"| {r['direction_deg']:.0f} | {r['time_domain']:.2f} | {r['static']:.2f} | {r['ratio']:.2f} | "
            f"{r['radius_m']:.2f} | {r['heading_deg']:.2f} |"
        )
    for d in res.footprints:
        lines += ["", f"![footprint {d:.0f} deg](footprint_{d:.0f}.png)"]
    p = out / "report_time_domain.md"
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    files.append(p)
    return files
