"""Side-by-side benchmark of two revisions (issue 15: "not slower than before, side by side in one run").

Builds the criterion benches of a base revision (in a temporary git worktree) and of this checkout
with the same profile (fat LTO, one codegen unit, set through ``CARGO_PROFILE_BENCH_*`` so that a
base with another ``[profile.bench]`` is built the same way), then runs each benchmark id
alternately in the two builds for ``--rounds`` rounds (base, current, base, current, ...), so that
both see the same machine load. For each id it prints criterion's median of every round, the median
over the rounds for each revision, and the ratio current / base. Nothing is asserted.

Usage::

    python benches/python/ab_compare.py                          # base: the pre-consolidation commit
    python benches/python/ab_compare.py --base main~3 --rounds 5 --out ab.md
    python benches/python/ab_compare.py --ids dp:dtvsc_step      # one benchmark

``--ids`` entries are ``BENCH:ID`` with ``BENCH`` the file in benches/benches and ``ID`` criterion's
id (``group/function`` for grouped benches). The default set is the issue's four: the DP control
cycle (its three blocks: the 21-state EKF, DTVSC, QP over six azimuths), the 2000 s CyberShip 3
case, one fault-campaign run and a sweep batch.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

# The commit before the DP-system consolidation of issue 15 (the merge that brought in `consolidate`
# is c098b22; its first parent is the last state with the per-study DP loops).
DEFAULT_BASE = "7d8edce"
DEFAULT_IDS = [
    "dp:ekf_predict_update_n21_supply",
    "dp:dtvsc_step",
    "dp:qp_warm_6_azimuths",
    "dp:cs3_case/cs3_case1_2000s_ekf_dynamic_dtvsc",
    "dp:cs3_case/cs3_case1_2000s_ekf_dynamic_pid",
    "fdi_campaign:fdi_campaign_one_run_600s",
    "sweep:sweep/fin_rudder_batch8_200s_threads1",
]
MAX_ROUNDS = 50
PROFILE_ENV = {
    "CARGO_PROFILE_BENCH_LTO": "fat",
    "CARGO_PROFILE_BENCH_CODEGEN_UNITS": "1",
    "CARGO_PROFILE_BENCH_OPT_LEVEL": "3",
    "CARGO_PROFILE_BENCH_DEBUG": "false",
    "CARGO_TERM_COLOR": "never",
}


def _run(cmd: list[str], cwd: Path, target: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, **PROFILE_ENV, "CARGO_TARGET_DIR": str(target)}
    return subprocess.run(cmd, cwd=cwd, env=env, text=True, capture_output=True, check=False)


def _median_ns(target: Path, bench_id: str) -> float:
    est = target / "criterion" / bench_id / "new" / "estimates.json"
    data = json.loads(est.read_text())
    return float(data["median"]["point_estimate"])


def _measure(tree: Path, target: Path, bench: str, bench_id: str, quick: bool, boost: bool) -> float:
    cmd = (["nice", "-n", "-15"] if boost else []) + [
        "cargo",
        "bench",
        "-q",
        "-p",
        "marine-benches",
        "--bench",
        bench,
        "--",
        "--exact",
        bench_id,
    ]
    if quick:
        cmd += ["--warm-up-time", "1", "--measurement-time", "3"]
    out = _run(cmd, tree, target)
    if out.returncode != 0:
        raise SystemExit(f"ab_compare: `{' '.join(cmd)}` failed in {tree}:\n{out.stderr[-3000:]}")
    return _median_ns(target, bench_id)


def _fmt(ns: float) -> str:
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--base", default=DEFAULT_BASE, help="git revision to compare against (default %(default)s)")
    p.add_argument("--ids", nargs="+", default=DEFAULT_IDS, help="BENCH:ID entries (default: the issue's set)")
    p.add_argument("--rounds", type=int, default=3, help=f"alternating rounds, 1-{MAX_ROUNDS} (default 3)")
    p.add_argument("--quick", action="store_true", help="criterion warm-up 1 s, measurement 3 s")
    p.add_argument("--boost", action="store_true", help="measure at nice -15 (root only): ahead of other builds")
    p.add_argument("--out", type=Path, help="also write the table (markdown) to this file")
    args = p.parse_args(argv)
    if not 1 <= args.rounds <= MAX_ROUNDS:
        p.error(f"--rounds: {args.rounds} is outside 1-{MAX_ROUNDS}")
    pairs = []
    for entry in args.ids:
        bench, sep, bench_id = entry.partition(":")
        if not sep or not bench or not bench_id:
            p.error(f"--ids: {entry!r} is not BENCH:ID")
        pairs.append((bench, bench_id))

    here = Path(__file__).resolve().parents[2]
    rev = subprocess.run(["git", "rev-parse", "--short", args.base], cwd=here, text=True, capture_output=True)
    if rev.returncode != 0:
        p.error(f"--base: {args.base!r} is not a revision of {here}")
    work = Path(tempfile.mkdtemp(prefix="marine-ab-"))
    base_tree = work / "base"
    try:
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(base_tree), args.base], cwd=here, check=True)
        trees = {"base": (base_tree, work / "target-base"), "current": (here, work / "target-current")}
        for name, (tree, target) in trees.items():
            for bench in sorted({b for b, _ in pairs}):
                print(f"building {name} bench {bench} ...", file=sys.stderr, flush=True)
                out = _run(["cargo", "bench", "-q", "-p", "marine-benches", "--bench", bench, "--no-run"], tree, target)
                if out.returncode != 0:
                    raise SystemExit(f"ab_compare: build of {bench} failed in {tree}:\n{out.stderr[-3000:]}")
        results: dict[tuple[str, str], dict[str, list[float]]] = {pr: {"base": [], "current": []} for pr in pairs}
        for r in range(args.rounds):
            for bench, bench_id in pairs:
                for name, (tree, target) in trees.items():
                    print(f"round {r + 1}/{args.rounds} {name} {bench}:{bench_id}", file=sys.stderr, flush=True)
                    results[(bench, bench_id)][name].append(
                        _measure(tree, target, bench, bench_id, args.quick, args.boost)
                    )
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", str(base_tree)], cwd=here, check=False)
        shutil.rmtree(work, ignore_errors=True)

    load = os.getloadavg()
    lines = [
        f"Base {rev.stdout.strip()} vs current, same profile (fat LTO, 1 codegen unit), {args.rounds} "
        f"alternating rounds; load average at the end {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f}.",
        "",
        "| benchmark | base (median of rounds) | current | current / base | rounds base | rounds current |",
        "|---|---|---|---|---|---|",
    ]
    for (bench, bench_id), res in results.items():
        b, c = statistics.median(res["base"]), statistics.median(res["current"])
        lines.append(
            f"| {bench}:{bench_id} | {_fmt(b)} | {_fmt(c)} | {c / b:.3f} | "
            + ", ".join(_fmt(x) for x in res["base"])
            + " | "
            + ", ".join(_fmt(x) for x in res["current"])
            + " |"
        )
    text = "\n".join(lines)
    print(text)
    if args.out:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
