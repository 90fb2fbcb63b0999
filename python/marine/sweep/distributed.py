"""The Dask path of :func:`marine.sweep.engine.run_sweep`.

An embedded ``LocalCluster`` (worker processes, one thread each, nannies restart killed
workers) by default, or an existing scheduler by address. One task per batch of run indices;
tasks whose worker dies are re-run by the scheduler (up to ``distributed.scheduler.allowed-failures``
times), and exceptions are retried ``retries`` times. Results (Arrow tables) come back to the
client, which writes them, so a finished batch is on disk as soon as it returns.

The executor is opened (Dask imported, cluster started or scheduler reached) before the sweep
writes anything. While waiting for results the client polls the scheduler's worker count; if it
stays zero for ``no_worker_timeout`` seconds (every worker died and none came back) the sweep
fails with :class:`~marine.sweep.store.SweepIOError` instead of waiting forever. Finished
batches are on disk, so ``--resume`` continues once workers are back.
"""

from __future__ import annotations

import queue
import time
from collections.abc import Callable
from typing import Any

import pyarrow as pa

from marine.errors import ConfigError, MarineError
from marine.sweep.store import SweepIOError

__all__ = ["CONNECT_TIMEOUT_S", "POLL_S", "DaskExecutor"]

#: s to reach a scheduler given by address
CONNECT_TIMEOUT_S = 30.0
#: s between checks of the scheduler's worker count while no batch completes
POLL_S = 1.0


class DaskExecutor:
    """A Dask client (and, without ``scheduler``, its embedded ``LocalCluster``)."""

    def __init__(self, workers: int, scheduler: str | None) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ConfigError(
                "--scheduler/--dask: expected the 'dask' extra (pip install 'marine-gnc[dask]')"
            ) from None
        self.cluster: Any = None
        self.where = scheduler or "embedded LocalCluster"
        try:
            if scheduler is None:
                self.cluster = LocalCluster(
                    n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
                )
                self.client: Any = Client(self.cluster)
            else:
                self.client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except OSError as err:  # includes TimeoutError
            self.close()
            raise SweepIOError(
                f"--scheduler {self.where}: could not connect within {CONNECT_TIMEOUT_S:.0f} s ({err}); "
                "start the scheduler or check the address"
            ) from None

    def close(self) -> None:
        """Close the client and the embedded cluster."""
        if getattr(self, "client", None) is not None:
            self.client.close()
            self.client = None
        if self.cluster is not None:
            self.cluster.close()
            self.cluster = None

    def _n_workers(self) -> int:
        return len(self.client.nthreads())

    def run(
        self,
        compute: Callable[..., tuple[pa.Table, dict[int, dict[str, Any]]]],
        scenario: dict[str, Any],
        sweep_data: dict[str, Any],
        root: int,
        batches: list[list[int]],
        pending: list[int],
        meta: dict[str, str],
        finish: Callable[[int, pa.Table, dict[int, dict[str, Any]]], None],
        no_worker_timeout: float,
    ) -> None:
        """Run the pending batches, calling ``finish(b, table, ts)`` as each completes.

        ``compute(scenario, sweep_data, root, indices, threads, meta) -> (table, ts)`` computes one
        batch in a worker (one thread each): a module-level function, so that Dask ships it by name.
        """
        done: queue.Queue[Any] = queue.Queue()
        todo = {}
        for b in pending:
            fut = self.client.submit(
                compute,
                scenario,
                sweep_data,
                root,
                batches[b],
                1,
                meta,
                key=f"marine-batch-{meta['marine.sweep_hash'][:12]}-{b}",
                retries=2,
                pure=False,
            )
            todo[fut.key] = (b, fut)
            fut.add_done_callback(done.put)  # called from a Dask thread when the task ends
        self._idle_since: float | None = None
        while todo:
            try:
                fut = done.get(timeout=POLL_S)
            except queue.Empty:
                self._check_workers(no_worker_timeout, len(todo))
                continue
            if fut.key not in todo:
                continue
            b, _ = todo.pop(fut.key)
            finish(b, *self._result(fut, b, no_worker_timeout, len(todo) + 1))

    def _check_workers(self, no_worker_timeout: float, n_todo: int) -> None:
        """Raise if the scheduler has had no worker for ``no_worker_timeout`` seconds."""
        if self._n_workers() > 0:
            self._idle_since = None
            return
        now = time.monotonic()
        if self._idle_since is None:
            self._idle_since = now
        if now - self._idle_since >= no_worker_timeout:
            raise SweepIOError(
                f"Dask scheduler {self.where}: no worker left for {no_worker_timeout:.0f} s with "
                f"{n_todo} batches to go; start workers, then rerun with --resume (finished batches are kept)"
            )

    def _result(self, fut: Any, b: int, no_worker_timeout: float, n_todo: int) -> Any:
        """The result of a finished task; its data may be lost with its worker, then it is recomputed."""
        while True:
            try:
                return fut.result(timeout=POLL_S)
            except TimeoutError:
                self._check_workers(no_worker_timeout, n_todo)
            except MarineError:
                raise
            except Exception as err:  # KilledWorker after allowed-failures, lost data, ...
                raise SweepIOError(
                    f"Dask scheduler {self.where}: batch {b} failed ({type(err).__name__}: {err}); "
                    "rerun with --resume (finished batches are kept)"
                ) from None
