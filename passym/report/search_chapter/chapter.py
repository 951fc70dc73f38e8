"""The search chapter: its two sections in one :class:`~passym.report.html.Chapter`."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ...walkers.io import load_walker
from ..files import Progress
from ..html import Chapter, Section, para
from .brute_force import section_search
from .common import BUDGET, EXAMPLES, Out
from .prosthesis import section_symmetrize

__all__ = ["build"]


def build(
    out_root: Path, progress: Progress | None = None, *, budget: int = BUDGET, workers: int = 2
) -> Chapter:
    """Build the search chapter into ``out_root/search`` and return it.

    A chapter builder (:mod:`passym.report.reproduce`).

    ``budget``: candidates of the search (default :data:`BUDGET`, about a minute on 2 cores);
    ``workers``: Dask worker processes of the local cluster (0 runs in this process, for
    tests).

    Parameters
    ----------
    out_root : pathlib.Path
    progress : callable, optional
    budget : int, optional
        Number of candidates searched.
    workers : int, optional
        Dask worker processes of the local cluster; 0 runs the search in this process.

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (``search``, ``symmetrize``,
        ``timings_s`` in s and ``files``).
    """
    out = Out(Path(out_root), progress or (lambda _msg: None))
    out.dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    base = load_walker(EXAMPLES / "base.toml")
    exact = load_walker(EXAMPLES / "asymmetric.toml")
    chapter = Section(
        "Walker search and symmetry prescription (thesis §3.2.2–3.2.3)",
        [
            para(
                "The thesis's brute-force search for asymmetric walkers that walk "
                "like a symmetric one, reproduced with passym's restartable search "
                "on a local Dask cluster, and the converse question: which added "
                "masses make an asymmetric walker (a lighter prosthetic leg) walk "
                "symmetrically. Computed values are green, printed (thesis) "
                "values yellow."
            )
        ],
        id="search",
    )
    summary: dict[str, Any] = {}
    timings: dict[str, float] = {}
    out.progress(f"search: {budget} candidates on {workers or 'no'} Dask worker(s)")
    sec, summary["search"] = section_search(out, base, exact, budget, workers)
    chapter.subsections.append(sec)
    timings["search_section_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    sec, summary["symmetrize"] = section_symmetrize(out, base)
    chapter.subsections.append(sec)
    timings["symmetrize_s"] = time.perf_counter() - t1
    timings["total_s"] = time.perf_counter() - t0
    out.progress(f"search: chapter built in {timings['total_s']:.1f} s")
    summary["timings_s"] = timings
    summary["files"] = list(out.written)
    return Chapter("search", chapter, summary, list(out.written))
