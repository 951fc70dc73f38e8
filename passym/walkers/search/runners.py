"""Where a search's chunk tasks run: the :class:`Runner` protocol and :class:`SerialRunner`.

Every kernel call is serial and per-candidate independent, so the dataset does not depend on
the runner, its number of workers or the order the chunks come back in.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any, Protocol, TypeVar

from typing_extensions import override

from .config import Chunk

__all__ = ["Call", "Runner", "SerialRunner"]

Call = tuple["Chunk", tuple[Any, ...], str]  #: (chunk, task arguments, task key)

T = TypeVar("T")


class Runner(Protocol):
    """What :func:`run_search` needs of a runner: :class:`SerialRunner`, or
    :class:`passym.walkers.distributed.DaskRunner`."""

    workers: int
    description: str

    def share(self, obj: Any) -> Any:
        """Make ``obj`` available to every task.

        Parameters
        ----------
        obj : object
            A (picklable) task argument shared by many tasks.

        Returns
        -------
        object
            What to pass to the tasks in its place.
        """
        ...

    def run(self, fn: Callable[..., T], calls: list[Call]) -> Iterator[tuple[Chunk, T]]:
        """Run ``fn(*args)`` for each ``(chunk, args, key)`` of ``calls``.

        Parameters
        ----------
        fn : callable
            The task function; returns one chunk's records (for the search: encoded,
            :class:`passym.walkers.search.store.ChunkRecords`).
        calls : list of tuple of (Chunk, tuple, str)
            Per task: its chunk, the arguments of ``fn`` and a key unique per run and chunk.

        Yields
        ------
        tuple of (Chunk, object)
            Each task's chunk and result, in any order.
        """
        ...

    def close(self) -> None:
        """Release the runner's resources."""
        ...


class SerialRunner(Runner):
    """Runs tasks in this process, one after another (tests, or no Dask)."""

    workers = 1
    description = "in-process (serial)"

    @override
    def share(self, obj: Any) -> Any:
        return obj

    @override
    def run(self, fn: Callable[..., T], calls: list[Call]) -> Iterator[tuple[Chunk, T]]:
        for tag, args, _key in calls:
            yield tag, fn(*args)

    @override
    def close(self) -> None:
        pass
