"""Progress of long Rust calls: the jobs of the batches inside one call, for a progress bar.

A long call of the core (an FDI campaign, a DP or fin/rudder batch, a study, a capability polar,
an autopilot batch) counts the jobs its batches announce and finish; while it runs, the calling
thread hands ``(done, total)`` to the callback set here, at most every 20 ms and only when the
counts changed (``marine._core.parallel.set_progress``). The ``marine run`` and ``marine
reproduce`` commands show it as a bar. A callback that raises stops the call, like Ctrl-C, and its
exception propagates.

>>> from marine import progress
>>> seen = []
>>> with progress.report(lambda done, total: seen.append((done, total))):
...     pass  # long calls made here report into ``seen``
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from marine import _core

if TYPE_CHECKING:
    from rich.console import Console

__all__ = ["bar", "report", "rich_bar"]


# the callbacks of the ``report`` blocks open now, innermost last (the core holds only the innermost)
_ACTIVE: list[Callable[[int, int], object]] = []


@contextmanager
def report(callback: Callable[[int, int], object]) -> Iterator[None]:
    """Long calls made inside the block report ``callback(done, total)``; on exit the callback of
    an enclosing block (if any) reports again, else none."""
    _ACTIVE.append(callback)
    _core.parallel.set_progress(callback)
    try:
        yield
    finally:
        _ACTIVE.pop()
        _core.parallel.set_progress(_ACTIVE[-1] if _ACTIVE else None)


@contextmanager
def rich_bar(
    console: Console, label: str, unit: str = "jobs", *, eager: bool = False
) -> Iterator[Callable[[int, int], None]]:
    """A transient rich bar ``label  [####   ] done/total unit  elapsed``; yields its
    ``update(done, total)``. ``eager``: shown (without a total) from the start; else it appears
    with the first update (a short call shows nothing). Erased at the end, so the command's own
    output follows it."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TaskID, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn(f"[bold]{label}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn(unit),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as p:
        task: list[TaskID] = [p.add_task(label, total=None)] if eager else []

        def update(done: int, total: int) -> None:
            if not task:
                task.append(p.add_task(label, total=total))
            p.update(task[0], completed=done, total=total)

        yield update


@contextmanager
def bar(console: Console, label: str) -> Iterator[None]:
    """:func:`rich_bar` fed by :func:`report`: the jobs of the long calls made inside the block."""
    with rich_bar(console, label) as update, report(update):
        yield
