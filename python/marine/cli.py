"""The ``marine`` command line.

marine run SCENARIO.toml [--out DIR] [--seed N] [--force]
marine validate SCENARIO.toml [--seed N]
marine reproduce [SECTION ...] [--out DIR]
marine sweep SCENARIO.toml [--out DIR] [--workers N]
marine capability VESSEL.toml [--out DIR] [--threads N]
marine scenarios
marine vessel import FILE --out DIR [--mass KG --cog X Y Z --radii-of-gyration RXX RYY RZZ]

Errors: every :class:`marine.MarineError` (bad input, numerical failure, solver failure) and every
:class:`OSError` (missing, unreadable or unwritable path, disk full) is printed as one line
``error: ...`` on stderr with exit code 2, as are typer's own usage errors (bad option values);
Ctrl-C prints ``interrupted`` with exit code 130. ``marine --debug ...`` (or ``MARINE_DEBUG=1``)
shows the traceback instead. Output is plain text: brackets in messages (``[sweep]``,
``marine[dask]``) are printed as they are, never read as markup.
"""

from __future__ import annotations

import functools
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer
from rich.console import Console
from rich.text import Text

from marine.config import MAX_SEEDS, MAX_THREADS, SEED_MAX
from marine.errors import MarineError, describe_os_error

app = typer.Typer(
    name="marine",
    help=(
        "Simulation, control and fault diagnosis of marine surface vessels.\n\n"
        "Start with `marine scenarios` (bundled examples), then `marine run NAME --out results/`, "
        "or `marine reproduce --out report/` to regenerate the thesis' figures and tables."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
console = Console(stderr=True)
_DEBUG = [os.environ.get("MARINE_DEBUG", "") not in ("", "0")]

#: Cap of ``marine sweep --batch-size``.
MAX_BATCH = 1_000_000


def _say(msg: str, style: str = "green") -> None:
    """One status line on stderr; ``msg`` is printed as it is (no markup), never wrapped."""
    console.print(Text(msg, style=style), soft_wrap=True)


def _int_range(lo: int, hi: int) -> Callable[[Any], Any]:
    """Option callback: an integer (or each of a list) in ``lo..hi``, else a message with the value."""

    def check(value: Any) -> Any:
        for v in value if isinstance(value, list | tuple) else [value]:
            if v is not None and not lo <= v <= hi:
                raise typer.BadParameter(f"expected an integer in {lo}..{hi}, got {v}")
        return value

    return check


def _float_range(lo: float, hi: float) -> Callable[[float | None], float | None]:
    """Option callback: a finite number in ``[lo, hi]``, else a message with the value."""

    def check(value: float | None) -> float | None:
        if value is not None and not (math.isfinite(value) and lo <= value <= hi):
            raise typer.BadParameter(f"expected a finite number in [{lo:g}, {hi:g}], got {value}")
        return value

    return check


SeedOption = Annotated[
    int | None,
    typer.Option(callback=_int_range(0, SEED_MAX), help=f"Override the scenario's [run].seed (0..{SEED_MAX})."),
]


@app.callback()
def _root(
    debug: Annotated[bool, typer.Option("--debug", help="Show the traceback of an error (or MARINE_DEBUG=1).")] = False,
) -> None:
    """Simulation, control and fault diagnosis of marine surface vessels."""
    if debug:
        _DEBUG[0] = True


@app.command()
def run(
    scenario: Annotated[str, typer.Argument(help="Scenario TOML file, or the name of a bundled scenario.")],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Folder for results and plots (must be new or empty, see --force).")
    ] = Path("results"),
    seed: SeedOption = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace a non-empty --out folder once the new results are complete.")
    ] = False,
) -> None:
    """Run one scenario: writes tables (Parquet/CSV), PNG plots (and a GIF animation where the file's
    [output] asks for one) and summary.md into --out.

    The results are written into a hidden sibling folder and renamed to --out at the end: a refused
    or failed run leaves nothing, and --out is never half-written. Long batches (a fault campaign,
    a study) show a bar of their jobs; Ctrl-C stops the run ("interrupted", exit code 130).
    """
    from marine import progress
    from marine.runners import run_scenario

    with progress.bar(console, "run"):
        res = run_scenario(scenario, out, seed, force=force)
    _say(f"wrote {len(res.files)} files to {res.out}")
    for k, v in res.summary.items():
        # NaN: a metric over no runs (e.g. the isolation share of a thruster group with no fault)
        _say(f"  {k} = {'n/a' if math.isnan(v) else format(v, '.6g')}", style="")


@app.command()
def validate(
    scenario: Annotated[str, typer.Argument(help="Scenario TOML file, or the name of a bundled scenario.")],
    seed: SeedOption = None,
) -> None:
    """Check a scenario file without running it: every field, every cap, and the model objects built
    from it. Exit code 0 when `marine run` would start, 2 (one line naming the field) otherwise."""
    from marine.runners import check_scenario, resolve_scenario

    kind = check_scenario(scenario, seed)
    _say(f"ok: {resolve_scenario(scenario)} (kind {kind!r})")


@app.command()
def reproduce(
    sections: Annotated[list[str] | None, typer.Argument(help="Sections to run (default: all). See --list.")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Report folder (Markdown + PNG).")] = Path("report"),
    list_: Annotated[bool, typer.Option("--list", help="List the sections and exit.")] = False,
) -> None:
    """Regenerate the thesis' figures and tables, each number beside the thesis' value."""
    from marine.reproduce import available_sections, run_sections

    if list_:
        for s in available_sections():
            typer.echo(f"{s.name:12s} {s.title}")
        return
    from marine import progress

    with progress.bar(console, "reproduce"):
        written = run_sections(list(sections or []), out)
    for p in written:
        _say(f"wrote {p}")


@app.command()
def sweep(
    scenario: Annotated[str, typer.Argument(help="Scenario TOML with a [sweep] table, or a bundled scenario name.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Result folder (Parquet per batch, summary, plots).")] = Path(
        "sweep"
    ),
    workers: Annotated[
        int,
        typer.Option(
            callback=_int_range(1, MAX_THREADS), help=f"Threads (local) or Dask worker processes (1..{MAX_THREADS})."
        ),
    ] = 1,
    batch_size: Annotated[
        int | None,
        typer.Option(
            callback=_int_range(1, MAX_BATCH), help=f"Runs per batch (default: [sweep].batch_size; 1..{MAX_BATCH})."
        ),
    ] = None,
    dask: Annotated[bool, typer.Option("--dask", help="Run on an embedded Dask LocalCluster.")] = False,
    scheduler: Annotated[
        str | None, typer.Option(help="Address of an existing Dask scheduler, tcp://host:8786.")
    ] = None,
    resume: Annotated[bool, typer.Option(help="Skip batches already written in --out.")] = False,
    only: Annotated[
        list[int] | None,
        typer.Option(callback=_int_range(0, 2**63 - 1), help="Re-run only these run indices (into only.parquet)."),
    ] = None,
) -> None:
    """Monte Carlo sweep: seeded runs in batches, one Parquet file per batch, resumable."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from marine.sweep import run_sweep

    with Progress(
        TextColumn("[bold]sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("runs {task.fields[rate]}"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        transient=True,  # erased at the end: an error stays one line, a success ends in the summary line
    ) as bar:
        task = bar.add_task("runs", total=None, rate="")
        import time

        t0 = time.perf_counter()
        first: list[int] = []

        def progress(done: int, total: int) -> None:
            if not first:
                first.append(done)
            dt = time.perf_counter() - t0
            rate = (done - first[0]) / dt if dt > 0 else 0.0
            bar.update(task, completed=done, total=total, rate=f"{rate:.1f}/s")

        res = run_sweep(
            scenario,
            out,
            workers=workers,
            batch_size=batch_size,
            scheduler=scheduler,
            use_dask=dask,
            resume=resume,
            only=only,
            progress=progress,
        )
    _say(
        f"{res.n_runs} runs in {res.n_batches} batches ({res.batches_run} run, {res.batches_skipped} skipped)"
        f" in {res.seconds:.1f} s -> {res.out}"
    )


@app.command()
def capability(
    vessel: Annotated[str, typer.Argument(help="Capability vessel TOML (kind = 'capability') or a bundled name.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the polar plot, table and report.")] = Path(
        "capability"
    ),
    failures: Annotated[bool, typer.Option("--failures/--no-failures", help="Every single failure + groups.")] = True,
    threads: Annotated[
        int, typer.Option(callback=_int_range(1, MAX_THREADS), help=f"rayon threads (1..{MAX_THREADS}).")
    ] = 2,
    time_domain: Annotated[
        bool, typer.Option("--time-domain", help="Also the time-domain (Level-3 style) limits and footprints.")
    ] = False,
    step_deg: Annotated[
        float | None,
        typer.Option(
            callback=_float_range(0.1, 180.0),
            help="Time-domain direction step, 0.1..180 deg (default: time_domain.direction_step_deg of the file).",
        ),
    ] = None,
    seeds: Annotated[
        int | None,
        typer.Option(
            callback=_int_range(1, MAX_SEEDS),
            help=f"Time-domain: use seeds 1..N, N <= {MAX_SEEDS} (default: time_domain.seeds).",
        ),
    ] = None,
) -> None:
    """Static DP capability polars (intact, single failures, worst single failure) and a report;
    with --time-domain also closed-loop limits per direction, both polars on one plot, footprints."""
    from marine.capability import run_capability, write_capability_report
    from marine.capability.model import CapabilityScenario
    from marine.config import load_toml, resolve_scenario, validate

    path = resolve_scenario(vessel)
    data = load_toml(path)
    title = str(data.get("title") or path.stem)
    sc = validate(CapabilityScenario, data, source=str(path))  # once: both analyses take the model
    res = run_capability(sc, failures=failures, source=str(path), threads=threads)
    files = write_capability_report(res, out, title)
    _say(f"wrote {len(files)} files to {out}")
    _say(f"  intact: min level {res.intact.min():.2f}; worst single failure: min {res.worst_single.min():.2f}", "")
    if not time_domain:
        return
    import numpy as np

    from marine import progress
    from marine.capability import run_time_domain, write_time_domain_report

    seed_list = list(range(1, seeds + 1)) if seeds is not None else None
    with progress.rich_bar(console, "time domain", "directions", eager=True) as update:
        td = run_time_domain(
            sc, source=str(path), threads=threads, direction_step_deg=step_deg, seeds=seed_list, progress=update
        )
    files = write_time_domain_report(td, out, title, sc.time_domain.radius_limit)
    _say(f"wrote {len(files)} time-domain files to {out}")
    _say(f"  time domain: min level {td.level.min():.2f}; time-domain/static ratio min {np.nanmin(td.ratio):.2f}", "")


@app.command()
def scenarios() -> None:
    """List the example scenarios bundled with marine."""
    from marine.runners import bundled_scenarios

    for name, path in bundled_scenarios().items():
        typer.echo(f"{name:24s} {path}")


vessel_app = typer.Typer(
    help="Imported vessels: hydrodynamic databases from BEM codes (Capytaine .nc, WAMIT stems).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
app.add_typer(vessel_app, name="vessel")


@vessel_app.command("import")
def vessel_import(
    file: Annotated[str, typer.Argument(help="Capytaine NetCDF (.nc) or WAMIT stem (stem.1, .3, .hst).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Report folder (must be new or empty, see --force).")] = Path(
        "vessel"
    ),
    mass: Annotated[
        float | None,
        typer.Option(callback=_float_range(1e-6, 1e12), help="Mass, kg (with --cog and --radii-of-gyration)."),
    ] = None,
    cog: Annotated[
        tuple[float, float, float] | None,
        typer.Option(help="CG x y z (body axes, z down) from the database's reference point, m."),
    ] = None,
    radii_of_gyration: Annotated[
        tuple[float, float, float] | None, typer.Option(help="Radii of gyration r_xx r_yy r_zz about the CG, m.")
    ] = None,
    tol: Annotated[
        float, typer.Option(callback=_float_range(1e-6, 0.5), help="Fluid-memory fit tolerance (max error / max|K|).")
    ] = 5e-2,
    max_order: Annotated[int, typer.Option(callback=_int_range(2, 10), help="Highest fit order per pair.")] = 10,
    coupling_threshold: Annotated[
        float,
        typer.Option(
            callback=_float_range(0.0, 1.0),
            help="Fit couplings above this fraction of the diagonals (1: diagonals only).",
        ),
    ] = 1.0,
    symmetry_tol: Annotated[
        float, typer.Option(callback=_float_range(0.0, 1.0), help="Accepted asymmetry of A and B (of the pair scale).")
    ] = 5e-2,
    force: Annotated[bool, typer.Option("--force", help="Replace a non-empty --out folder once complete.")] = False,
) -> None:
    """Import a BEM database and write a report: natural periods, fluid-memory fit (order and error
    per DOF pair) and plots of A(w), B(w), the force RAOs and the fitted kernel against the data.
    Mass properties come from the file (Capytaine inertia_matrix) unless given as options."""
    from marine.hydro.vessel import load_hydro, mass_matrix, write_import_report
    from marine.runners import staged_output

    m_rb = mass_matrix(mass, cog, radii_of_gyration)
    data = load_hydro(file, m_rb=m_rb, symmetry_tol=symmetry_tol)
    with staged_output(out, force) as tmp:
        files = write_import_report(
            data, tmp, source=Path(file).name, max_order=max_order, tol=tol, coupling_threshold=coupling_threshold
        )
    _say(f"wrote {len(files)} files to {out}")


def _one_line(msg: str) -> str:
    """A multi-line message (one line per bad key) joined into one line."""
    lines = [ln.strip() for ln in msg.splitlines() if ln.strip()]
    if len(lines) > 1 and lines[0].endswith(":"):
        return lines[0] + " " + "; ".join(lines[1:])
    return "; ".join(lines)


def _fail(msg: str, code: int) -> NoReturn:
    console.print(Text.assemble(("error: ", "bold red"), _one_line(msg)), soft_wrap=True)
    sys.exit(code)


@functools.cache
def _command() -> Any:
    """The click command of the app, built once (typer rebuilds it on every ``app()`` call)."""
    return typer.main.get_command(app)


def main(argv: Sequence[str] | None = None) -> None:
    """Entry point: run the app; marine errors, OS errors, usage errors and Ctrl-C end in one line."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        code = _command()(args=args, prog_name="marine", standalone_mode=False)
    except typer.Abort as err:
        if isinstance(err.__cause__, KeyboardInterrupt):
            _fail_interrupted()
        _fail("aborted", 1)
    except KeyboardInterrupt:
        _fail_interrupted()
    except typer.TyperException as err:  # typer's usage errors: bad option value, unknown option, ...
        if type(err).__name__ == "NoArgsIsHelpError":  # `marine` / `marine run` alone: the help text
            typer.echo(err.format_message(), err=True)
            sys.exit(2)
        if _DEBUG[0]:
            raise
        ctx = getattr(err, "ctx", None)
        hint = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
        _fail(err.format_message() + hint, err.exit_code)
    except MarineError as err:
        if _DEBUG[0]:
            raise
        _fail(str(err), 2)
    except OSError as err:
        if _DEBUG[0]:
            raise
        _fail(describe_os_error(err), 2)
    if code == 130:  # typer turns KeyboardInterrupt into Exit(130)
        _fail_interrupted()
    sys.exit(code if isinstance(code, int) else 0)


def _fail_interrupted() -> NoReturn:
    console.print(Text("interrupted", style="bold red"), soft_wrap=True)
    sys.exit(130)


if __name__ == "__main__":
    main()
