"""``reproduce``: regenerate the thesis's results as one self-contained HTML report.

The report is a list of chapters (:data:`CHAPTERS`). A chapter is a function
``build(out_root, progress) -> Chapter`` that writes its CSV/PNG/TOML files under
``out_root/<chapter>/`` (``out_root`` is the report folder), calls ``progress(message)`` at
each stage, and returns its top-level :class:`~passym.report.html.Section` and a JSON-ready
summary dict. Each chapter's sections are functions taking the chapter's files (a
:class:`~passym.report.files.ChapterFiles`, ``out``) first.
Adding a chapter means appending one such function to :data:`CHAPTERS` (or passing
``chapters=`` to :func:`reproduce`).

Output layout::

    out_dir/index.html         the report (figures embedded as base64 PNG, no external files)
    out_dir/summary.json       the summary dict returned by reproduce()
    out_dir/<chapter>/...      the CSV, PNG and system files behind each chapter
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, cast

import numpy as np

import passym

from ..core.files import write_atomic
from . import chains_chapter, experiments_chapter, gait_chapter, search_chapter, walkers_chapter
from .files import Progress
from .html import Chapter, document

ChapterBuilder = Callable[[Path, Progress], Chapter]

#: The report's chapters, in order.
CHAPTERS: list[ChapterBuilder] = [
    chains_chapter.build,
    experiments_chapter.build,
    walkers_chapter.build,
    search_chapter.build,
    gait_chapter.build,
]

TITLE = "passym: reproduction of the thesis results"


def jsonable(value: object) -> object:
    """``value`` with numpy scalars/arrays, tuples and Paths made JSON-ready; NaN/inf -> None.

    Parameters
    ----------
    value : object
        Nested dicts, lists and tuples of numbers (Python or numpy), arrays, paths and other
        values.

    Returns
    -------
    object
        The same structure with dict keys as str, tuples and arrays as lists, numpy scalars
        as Python bool/int/float, non-finite floats as None and paths as POSIX strings;
        other values unchanged.
    """
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, Path):
        return value.as_posix()
    return value


def reproduce(
    out_dir: Path,
    *,
    progress: Progress | None = None,
    chapters: Sequence[ChapterBuilder] | None = None,
) -> dict[str, Any]:
    """Build every chapter into ``out_dir`` and write ``out_dir/index.html``.

    Parameters
    ----------
    out_dir : pathlib.Path
        Output folder (created if needed); existing files of the same names are replaced.
    progress : callable, optional
        ``progress(message)`` called at each stage.
    chapters : sequence of callable, optional
        Chapter builders ``build(out_dir, progress) -> Chapter`` to run (default
        :data:`CHAPTERS`).

    Returns
    -------
    dict of str to object
        JSON-ready summary: version, date, elapsed seconds, the index path and each
        chapter's summary under ``chapters[key]``.
    """
    report = progress or (lambda _msg: None)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    now = datetime.now(UTC).replace(microsecond=0)
    built: list[Chapter] = []
    for build in chapters if chapters is not None else CHAPTERS:
        built.append(build(out_dir, report))
    report("writing index.html")
    elapsed = time.perf_counter() - start
    meta = [
        f"passym version {passym.__version__}",
        f"generated {now.isoformat()} (UTC) in {elapsed:.1f} s",
        "Values computed by passym are marked 'computed'; values quoted from the thesis "
        "are marked 'printed'. Each chapter's data files sit beside this page.",
    ]
    html = document(TITLE, [c.section for c in built], meta=meta)
    index = write_atomic(out_dir / "index.html", html)
    summary = cast(  # jsonable maps a dict to a dict
        "dict[str, Any]",
        jsonable(
            {
                "version": passym.__version__,
                "date": now.isoformat(),
                "elapsed_s": elapsed,
                "out_dir": out_dir.as_posix(),
                "index": index.as_posix(),
                "chapters": {
                    c.key: {"title": c.section.title, "headings": c.section.headings(), **c.summary}
                    for c in built
                },
            }
        ),
    )
    write_atomic(out_dir / "summary.json", json.dumps(summary, indent=2) + "\n")
    report(f"report written to {index} in {elapsed:.1f} s")
    return summary
