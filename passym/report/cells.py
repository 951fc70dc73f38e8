"""Table cells and number texts shared by the chapters.

A value computed by passym sits in a cell styled ``computed``, a value quoted from the thesis
or a paper in one styled ``printed``; a verdict is styled ``ok`` or ``bad``. Percentages are
fractions printed × 100, with a dash where the fraction is undefined (None, NaN or inf).
"""

from __future__ import annotations

import math
from functools import partial

from .html import Cell

__all__ = ["computed", "percent", "printed", "verdict"]


#: ``computed(v)``: a :class:`~passym.report.html.Cell` styled as computed by passym.
computed = partial(Cell, class_="computed")
#: ``printed(v)``: a :class:`~passym.report.html.Cell` styled as printed (quoted from the
#: thesis or a paper).
printed = partial(Cell, class_="printed")


def verdict(ok: bool, yes: str = "agrees", no: str = "does not agree") -> Cell:
    """``yes`` styled ok, or ``no`` styled bad.

    Parameters
    ----------
    ok : bool
        The verdict.
    yes, no : str
        The words for either.

    Returns
    -------
    Cell
        The cell.
    """
    return Cell(yes if ok else no, "ok" if ok else "bad")


def percent(x: float | None, digits: int = 3, *, signed: bool = True) -> str:
    """A fraction in %: signed for asymmetries, unsigned for distances.

    Parameters
    ----------
    x : float or None
        The fraction.
    digits : int
        Significant digits.
    signed : bool
        Print the sign of positive values.

    Returns
    -------
    str
        E.g. ``+2.51 %``, or ``—`` for None, NaN or inf.
    """
    if x is None or not math.isfinite(float(x)):
        return "—"
    return f"{100 * float(x):{'+' if signed else ''}.{digits}g} %"
