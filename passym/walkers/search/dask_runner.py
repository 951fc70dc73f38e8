"""The Dask layer of the walker search (:mod:`passym.walkers.search`): the only module of
passym that imports ``dask``/``distributed``.

:class:`DaskRunner` runs the search's chunk tasks on

* a :class:`distributed.LocalCluster` by default: ``workers`` processes (default: the number
  of CPUs), one thread each (the compiled kernels are called serially per task, so one
  thread per process uses one core), no dashboard; or
* an existing scheduler (``scheduler="tcp://host:8786"``), whose workers must be able to
  import passym.

Tasks are pure functions of their arguments (BASE, SPACE, the chunk, the settings, the
reference gait and, for CMA-ES, the generation's points); each is submitted with a key naming
the run and the chunk, ``pure=True`` and ``retries=2``. The arguments travel **by value**
inside each task (a few kB): a task depends on no other key, so nothing a worker holds is
needed by another worker's task. (Scattered data is not recomputable: a ``scatter(...,
broadcast=True)`` copy does not stay on every worker, since the scheduler's active memory
manager drops the extra replicas within seconds, and a SIGKILL of the one worker left holding
it cancelled every waiting task with "lost dependencies".) A task that raises is retried
twice; a worker that dies mid-task costs only the tasks it held, which the scheduler reruns
elsewhere (up to ``distributed.scheduler.allowed-failures`` worker deaths per task). A task
returns its chunk already encoded (:class:`passym.walkers.search.store.ChunkRecords`: the
chunk file's bytes and an Arrow IPC copy): bytes cost Dask nothing to size and pickle, where a
pandas DataFrame cost the worker ~20 ms a task. They come back to the client, which writes
each chunk file as it arrives, so the workers need no shared file system. All tasks go to the
scheduler as one graph (``Client.map``), their results come with their completions.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterator
from typing import Any, Self, TypeVar

import dask
from distributed import Client, Future, LocalCluster, as_completed

from .config import Chunk
from .runners import Call

__all__ = ["DaskRunner"]

T = TypeVar("T")

#: Dask settings of the LocalCluster (scheduler, nannies and workers, restarts included).
#: The workers' statistical profiler (a stack sample every 10 ms, a few % of a worker's CPU)
#: and the system monitor's time series (psutil every 500 ms, disk I/O included; ~1.5 % of
#: a worker's CPU) only feed the dashboard, which is off: no profiler, a sample every 2 s
#: (the memory the scheduler sees), no disk I/O. The event-loop health tick every 200 ms
#: instead of 20 ms (an idle 2-worker cluster then costs ~2 % of a core in this process, not
#: ~5 %; blocked loops are still reported, after 3 s).
LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.system-monitor.disk": False,
    "distributed.admin.tick.interval": "200ms",
}


class DaskRunner:
    """Run search tasks on a Dask cluster (see the module docstring).

    Parameters
    ----------
    scheduler : str or None
        Address of an existing Dask scheduler (e.g. ``"tcp://host:8786"``); None starts a
        :class:`distributed.LocalCluster`.
    workers : int or None
        Worker processes of the local cluster (one thread each; default: the number of
        CPUs); ignored with ``scheduler``.

    Attributes
    ----------
    client : distributed.Client
        The client connected to the scheduler.
    cluster : distributed.LocalCluster or None
        The local cluster this runner started, None with ``scheduler``.
    description : str
        One line naming the cluster, for logs and reports.
    workers : int
        Number of workers the scheduler reported at start (at least 1).
    """

    def __init__(self, scheduler: str | None = None, workers: int | None = None) -> None:
        self.cluster: LocalCluster | None = None
        if scheduler:
            self.client = Client(scheduler, timeout="30s")  # type: ignore[no-untyped-call]
            self.description = f"Dask scheduler {scheduler}"
        else:
            n = int(workers or os.cpu_count() or 1)
            with dask.config.set(LOCAL_CLUSTER_CONFIG):
                self.cluster = self._local_cluster(n)
            self.client = Client(self.cluster)  # type: ignore[no-untyped-call]
            self.description = f"Dask LocalCluster, {n} worker process(es) x 1 thread"
        info = self.client.scheduler_info()
        self.workers = max(1, len(info.get("workers", {})))

    @staticmethod
    def _local_cluster(n: int) -> LocalCluster:
        """A LocalCluster of ``n`` single-thread worker processes, no dashboard, quiet."""
        return LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # the scheduler's HTTP server starts even without a dashboard, on 8787 by
            # default: a free port instead, so concurrent clusters do not collide
            scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
            silence_logs=logging.ERROR,
        )

    def share(self, obj: Any) -> Any:
        """``obj`` itself: shared task arguments travel by value (see the module docstring).

        Parameters
        ----------
        obj : object
            Any small picklable object (e.g. the search's BASE walker or its SPACE).

        Returns
        -------
        object
            ``obj``; every task that takes it carries a copy, so no task depends on data
            held by one worker.
        """
        return obj

    def run(self, fn: Callable[..., T], calls: list[Call]) -> Iterator[tuple[Chunk, T]]:
        """Submit ``fn(*args)`` for each ``(tag, args, key)`` and yield ``(tag, result)`` as
        they finish (in any order). Unfinished tasks are cancelled when the caller stops.

        Parameters
        ----------
        fn : callable
            The task function; returns one chunk's records (compact: bytes travel cheaply,
            a pandas DataFrame costs the worker a sizing and a pickling).
        calls : list of tuple of (Chunk, tuple, str)
            Per task: its chunk (the tag handed back), the arguments of ``fn`` and the
            task's key (unique per run and chunk).

        Yields
        ------
        tuple of (Chunk, object)
            Each task's chunk and ``fn``'s result, in order of completion.
        """
        if not calls:
            return
        tags, arglists, keys = zip(*calls, strict=True)
        # one graph for all tasks (one message to the scheduler, not one per task)
        futs: list[Future[T]] = self.client.map(
            fn, *zip(*arglists, strict=True), key=list(keys), pure=True, retries=2
        )
        futures = dict(zip(futs, tags, strict=True))
        try:
            done = as_completed(futs, with_results=True)  # type: ignore[no-untyped-call]
            for fut, result in done:
                tag = futures.pop(fut)
                fut.release()
                yield tag, result
        finally:
            if futures:
                self.client.cancel(list(futures))  # type: ignore[no-untyped-call]

    def close(self) -> None:
        """Close the client, then the local cluster if this runner started one."""
        try:
            self.client.close()  # type: ignore[no-untyped-call]
        finally:
            if self.cluster is not None:
                self.cluster.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
