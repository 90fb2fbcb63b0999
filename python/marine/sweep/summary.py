"""Summary of a finished sweep: statistics table, histograms, parameter-metric scatter, sensitivity."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from marine.results import save_figure
from marine.sweep.store import load_results

__all__ = ["histogram_bins", "sensitivity", "summarise", "summary_table"]


def summary_table(df: pd.DataFrame, metrics: list[str]) -> pd.DataFrame:
    """Mean, standard deviation and quantiles (5, 25, 50, 75, 95 %) of each metric."""
    rows = []
    for m in metrics:
        x = df[m].to_numpy(dtype=float)
        x = x[np.isfinite(x)]
        q = np.quantile(x, [0.05, 0.25, 0.5, 0.75, 0.95]) if x.size else [np.nan] * 5
        rows.append(
            {
                "metric": m,
                "n": int(x.size),
                "mean": float(np.mean(x)) if x.size else np.nan,
                "std": float(np.std(x, ddof=1)) if x.size > 1 else np.nan,
                "min": float(np.min(x)) if x.size else np.nan,
                "q05": q[0],
                "q25": q[1],
                "median": q[2],
                "q75": q[3],
                "q95": q[4],
                "max": float(np.max(x)) if x.size else np.nan,
            }
        )
    return pd.DataFrame(rows)


def histogram_bins(x: np.ndarray, n_bins: int) -> tuple[int, tuple[float, float]] | None:
    """Bins and range for a histogram of the finite values of ``x``, or None if there are none.

    A column that is constant, or whose spread is too small for ``n_bins`` distinct float bin
    edges (a metric equal across runs up to rounding, e.g. 4e-16), gets one bin centred on its
    values, of half-width ``1e-6 max(|x|)`` (1 if x is all zero), instead of numpy's
    "Too many bins for data range".
    """
    x = x[np.isfinite(x)]
    if not x.size:
        return None
    lo, hi = float(np.min(x)), float(np.max(x))
    edges = np.linspace(lo, hi, n_bins + 1)
    if hi > lo and bool(np.all(np.diff(edges) > 0)):
        return n_bins, (lo, hi)
    w = 1e-6 * max(abs(lo), abs(hi)) or 1.0
    return 1, (lo - w, hi + w)


def _constant(x: np.ndarray) -> bool:
    """Equal to rounding: spread at most 64 ulp of the largest magnitude."""
    return bool(np.ptp(x) <= 64 * np.finfo(float).eps * np.max(np.abs(x))) if x.size else True


def _rank(x: np.ndarray) -> np.ndarray:
    return pd.Series(x).rank().to_numpy(dtype=float)


def sensitivity(df: pd.DataFrame, params: list[str], metrics: list[str]) -> pd.DataFrame:
    """Spearman rank correlation of every numeric parameter with every metric."""
    out = pd.DataFrame(index=params, columns=metrics, dtype=float)
    for p in params:
        if not pd.api.types.is_numeric_dtype(df[p]) or df[p].nunique() < 2:
            continue
        xp = df[p].to_numpy(dtype=float)
        for m in metrics:
            xm = df[m].to_numpy(dtype=float)
            ok = np.isfinite(xp) & np.isfinite(xm)  # runs with a non-finite metric are left out
            if ok.sum() < 2:
                continue
            if _constant(xp[ok]) or _constant(xm[ok]):
                continue  # ranks of rounding noise (a metric equal across runs to 1e-16) mean nothing
            rp, rm = _rank(xp[ok]), _rank(xm[ok])
            if np.std(rp) > 0 and np.std(rm) > 0:
                out.loc[p, m] = float(np.corrcoef(rp, rm)[0, 1])
    return out


def summarise(out: str | os.PathLike[str]) -> list[Path]:
    """Write ``summary.csv``, ``summary.md``, ``sensitivity.csv`` and PNG plots into ``out``."""
    out = Path(out)
    import matplotlib.pyplot as plt

    df = load_results(out).to_pandas()
    params = [c for c in df.columns if c.startswith("param.")]
    metrics = [c for c in df.columns if c not in ("run", "seed") and c not in params]
    files = []
    summ = summary_table(df, metrics)
    p = out / "summary.csv"
    summ.to_csv(p, index=False)
    files.append(p)
    sens = sensitivity(df, params, metrics) if params else pd.DataFrame()
    if params:
        p = out / "sensitivity.csv"
        sens.to_csv(p)
        files.append(p)
    lines = [
        f"# Sweep summary ({len(df)} runs)",
        "",
        "| metric | n | mean | std | q05 | median | q95 |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in summ.itertuples():
        lines.append(
            f"| {r.metric} | {r.n} | {r.mean:.6g} | {r.std:.4g} | {r.q05:.6g} | {r.median:.6g} | {r.q95:.6g} |"
        )
    if params:
        lines += [
            "",
            "Sensitivity (Spearman rank correlation, parameter vs metric):",
            "",
            "| parameter | " + " | ".join(metrics) + " |",
            "|---|" + "---|" * len(metrics),
        ]
        for prm in params:
            lines.append(
                f"| {prm} | "
                + " | ".join(f"{sens.loc[prm, m]:+.3f}" if np.isfinite(sens.loc[prm, m]) else "-" for m in metrics)
                + " |"
            )
    p = out / "summary.md"
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    files.append(p)

    n = len(metrics)
    if n:
        cols = min(3, n)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
        for ax, m in zip(axes.flat, metrics, strict=False):
            x = df[m].to_numpy(dtype=float)
            hb = histogram_bins(x, min(50, max(5, len(df) // 10)))
            if hb is None:
                ax.text(0.5, 0.5, "no finite values", ha="center", va="center", transform=ax.transAxes)
            else:
                ax.hist(x[np.isfinite(x)], bins=hb[0], range=hb[1], color="tab:blue", alpha=0.8)
            ax.set_title(m, fontsize=9)
        for ax in list(axes.flat)[n:]:
            ax.axis("off")
        fig.suptitle("metric histograms")
        fig.tight_layout()
        files.append(save_figure(fig, out / "histograms.png", 100))
    num_params = [q for q in params if pd.api.types.is_numeric_dtype(df[q])]
    if num_params and n:
        fig, axes = plt.subplots(n, len(num_params), figsize=(3.2 * len(num_params), 2.6 * n), squeeze=False)
        for i, m in enumerate(metrics):
            for j, q in enumerate(num_params):
                ax = axes[i, j]
                ax.scatter(df[q], df[m], s=4, alpha=0.5)
                if i == n - 1:
                    ax.set_xlabel(q.removeprefix("param."), fontsize=8)
                if j == 0:
                    ax.set_ylabel(m, fontsize=8)
        fig.tight_layout()
        files.append(save_figure(fig, out / "scatter.png", 100))
        fig, ax = plt.subplots(figsize=(1.5 + 1.2 * len(metrics), max(3.0, 1.5 + 0.5 * len(num_params))))
        vals = sens.loc[num_params, metrics].to_numpy(dtype=float)
        im = ax.imshow(np.nan_to_num(vals), cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
        ax.set_xticks(range(len(metrics)), metrics, rotation=45, ha="right", fontsize=8)
        ax.set_yticks(range(len(num_params)), [q.removeprefix("param.") for q in num_params], fontsize=8)
        fig.colorbar(im, ax=ax, label="Spearman rho")
        ax.set_title("sensitivity")
        fig.tight_layout()
        files.append(save_figure(fig, out / "sensitivity.png", 100))
    return files
