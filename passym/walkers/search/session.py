"""A search as the command line runs it: files in, a runner chosen, stored settings honoured."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

from typing_extensions import override

from ...core.results import Result
from ..io import load_walker
from ..space import load_space
from .config import Chunk, resolve_config
from .results import SearchSummary
from .run import run_search
from .runners import Runner, SerialRunner

__all__ = ["SearchRun", "make_runner", "search_walkers", "stored_config"]


@dataclass(frozen=True, repr=False)
class SearchRun(Result):
    """A finished search session: where it ran and what it did.

    Attributes
    ----------
    runner : str
        The runner's description (``"in-process (serial)"``, the Dask cluster...).
    search : SearchSummary
        What :func:`passym.walkers.search.run_search` did.
    """

    runner: str
    search: SearchSummary

    @override
    def to_dict(self) -> dict[str, Any]:
        """``runner`` followed by the summary's fields (``passym walker search --json``)."""
        return {"runner": self.runner, **self.search.to_dict()}

    @override
    def summary(self) -> dict[str, Any]:
        return {"runner": self.runner, **self.search.summary()}


def stored_config(out: str | os.PathLike[str]) -> dict[str, Any]:
    """The settings stored in ``out/search.json``, or none.

    Parameters
    ----------
    out : str or os.PathLike
        A run's directory.

    Returns
    -------
    dict
        Its ``config`` (method, budget, chunk size, seed...); empty when there is no
        readable ``search.json``.
    """
    p = Path(out) / "search.json"
    if not p.exists():
        return {}
    try:
        return cast(dict[str, Any], json.loads(p.read_text(encoding="utf-8")).get("config", {}))
    except (OSError, json.JSONDecodeError):
        return {}


def make_runner(
    workers: int | None, scheduler: str | None, progress: Callable[[str], None] | None = None
) -> Runner:
    """The runner of a search: in this process for ``workers == 0``, else Dask.

    Parameters
    ----------
    workers : int or None
        Worker processes of a local Dask cluster (None: the CPUs; 0: no Dask).
    scheduler : str or None
        Address of an existing Dask scheduler (its workers are used).
    progress : callable or None
        ``progress(message)`` before a Dask cluster is started.

    Returns
    -------
    Runner
        A :class:`SerialRunner` or a :class:`passym.walkers.search.dask_runner.DaskRunner`.
    """
    if workers == 0:
        return SerialRunner()
    from .dask_runner import DaskRunner

    if progress:
        progress(
            "starting "
            + (f"Dask client of {scheduler}" if scheduler else "a local Dask cluster")
            + " ..."
        )
    return DaskRunner(scheduler=scheduler, workers=workers)


def search_walkers(
    base_file: str | os.PathLike[str],
    space_file: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    method: str | None = None,
    budget: int | None = None,
    chunk_size: int | None = None,
    seed: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
    on_start: Callable[[int, int], None] | None = None,
    on_chunk: Callable[[Chunk, int], None] | None = None,
) -> SearchRun:
    """Load BASE and SPACE, pick the runner and run (or resume) the search into ``out``.

    On ``resume``, the method, chunk size, seed and budget not given again are the stored
    run's (:func:`stored_config`); the rest is :func:`passym.walkers.search.resolve_config`.

    Parameters
    ----------
    base_file : str or os.PathLike
        The BASE walker file.
    space_file : str or os.PathLike
        The SPACE file.
    out : str or os.PathLike
        The run's directory.
    method, budget, chunk_size, seed : optional
        The settings (None: stored on resume, else the space file's, else the defaults).
    workers : int or None
        Local Dask worker processes (None: the CPUs; 0 runs in this process).
    scheduler : str or None
        Address of an existing Dask scheduler.
    resume : bool
        Finish a search already in ``out``.
    progress : callable or None
        ``progress(message)`` on starting a cluster.
    on_start : callable or None
        ``on_start(done, total)``, see :func:`passym.walkers.search.run_search`.
    on_chunk : callable or None
        ``on_chunk(chunk, rows)``, see :func:`passym.walkers.search.run_search`.

    Returns
    -------
    SearchRun
        The runner's description and the run's summary.
    """
    w = load_walker(base_file)
    sp = load_space(space_file, w)
    if resume:  # options not given again: as stored
        st = stored_config(out)
        method = method if method is not None else st.get("method")
        chunk_size = chunk_size if chunk_size is not None else st.get("chunk_size")
        seed = seed if seed is not None else st.get("seed")
        if budget is None and st.get("budget") is not None:
            budget = int(st["budget"])
    cfg = resolve_config(sp, method=method, budget=budget, chunk_size=chunk_size, seed=seed)
    runner = make_runner(workers, scheduler, progress)
    try:
        summary = run_search(
            w,
            sp,
            out,
            cfg,
            runner=runner,
            resume=resume,
            base_file=str(base_file),
            space_file=str(space_file),
            on_start=on_start,
            on_chunk=on_chunk,
        )
    finally:
        runner.close()
    return SearchRun(str(getattr(runner, "description", "")), summary)
