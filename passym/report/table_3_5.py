"""Thesis Table 3.5, as the walkers and search chapters show it: the step-length asymmetry
(eq. 3.29) between two systems' mean left steps and between their mean right steps, the
printed row (the thesis's pair, whose parameters were not printed) above passym's rows.

Lengths in m; asymmetries as fractions, shown in % (:func:`passym.report.cells.percent`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..walkers.model import LEFT, RIGHT
from ..walkers.published import PRINTED_TABLE_3_5
from .cells import computed, percent, printed
from .files import ChapterFiles
from .html import Markup

__all__ = ["HEADER", "ours_row", "table_3_5"]

HEADER = [
    "systems",
    "left step A = base (m)",
    "left step B (m)",
    "left step asymmetry",
    "right step A = base (m)",
    "right step B (m)",
    "right step asymmetry",
    "source",
]


def _printed_row() -> list[object]:
    dash = printed("—")
    return [
        "thesis's pair (parameters not printed)",
        dash,
        dash,
        printed(f"{PRINTED_TABLE_3_5['left']:g} %"),
        dash,
        dash,
        printed(f"{PRINTED_TABLE_3_5['right']:g} %"),
        "printed (thesis Table 3.5)",
    ]


def ours_row(
    label: str, sides: Mapping[str, tuple[float, float, float | None]], source: str
) -> list[object]:
    """One computed row of :data:`HEADER`.

    Parameters
    ----------
    label : str
        The two systems.
    sides : mapping of str to tuple of (float, float, float or None)
        Per side (``"left"``, ``"right"``): mean step length of system A (the base walker) and of system B (m), and
        their asymmetry (fraction, eq. 3.29).
    source : str
        The last column.

    Returns
    -------
    list of object
        The row, its values styled computed.
    """
    cells = [v for side in (LEFT, RIGHT) for v in (*sides[side][:2], percent(sides[side][2]))]
    return [label, *(computed(v) for v in cells), source]


def table_3_5(out: ChapterFiles, ours: Sequence[list[object]]) -> Markup:
    """Table 3.5, the printed row first, then ``ours``, written as ``table3_5.csv``.

    Parameters
    ----------
    out : passym.report.files.ChapterFiles
        The chapter's files.
    ours : sequence of list of object
        Rows of :func:`ours_row`.

    Returns
    -------
    Markup
        The table and its data note.
    """
    return out.table(
        "table3_5.csv",
        HEADER,
        [_printed_row(), *ours],
        caption="Table 3.5: printed (thesis) and ours (computed)",
    )
