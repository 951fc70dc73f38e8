"""The output shared by ``passym compare`` and ``passym walker compare``.

Both check ``--tol`` the same way, print one row per KMC (A, B, relative difference, unit),
the notes and a verdict; the commands exit 0 when matched, 1 when not.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from rich.table import Table

from ..core.errors import InputError
from .app import console

if TYPE_CHECKING:
    from ..chains.compare import KmcDiff


def check_tol(tol: float) -> None:
    """Refuse a ``--tol`` that is negative or not finite.

    Parameters
    ----------
    tol : float
        The largest relative difference still matched.

    Raises
    ------
    InputError
        If ``tol`` is negative or not finite.
    """
    if not (tol >= 0 and math.isfinite(tol)):
        raise InputError("--tol", "", f"must be a non-negative number, got {tol}")


def kmc_table(title: str, rows: Iterable[KmcDiff], unit: Callable[[str], str]) -> Table:
    """A table of the KMC rows: name, A, B, relative difference (percent) and unit.

    Parameters
    ----------
    title : str
        The table's title.
    rows : iterable of KmcDiff
        The compared coefficients, in order.
    unit : callable
        The SI unit of a coefficient, from its name.

    Returns
    -------
    rich.table.Table
        The table, for the caller to add rows to and print.
    """
    table = Table(title=title)
    for col in ("KMC", "A", "B", "rel. diff", "unit"):
        table.add_column(col)
    for r in rows:
        table.add_row(r.name, f"{r.a:.6g}", f"{r.b:.6g}", f"{r.rel_diff:.3%}", unit(r.name))
    return table


def print_verdict(table: Table, notes: Iterable[str], matched: bool, summary: str) -> None:
    """Print the table, the notes and the verdict line.

    Parameters
    ----------
    table : rich.table.Table
        The filled table (:func:`kmc_table`).
    notes : iterable of str
        The comparison's notes, one line each.
    matched : bool
        Whether the systems matched within the tolerance.
    summary : str
        What follows ``MATCHED:`` / ``NOT matched:`` on the verdict line.
    """
    console.print(table)
    for note in notes:
        console.print(f"note: {note}", highlight=False)
    verdict = "MATCHED" if matched else "NOT matched"
    console.print(f"{verdict}: {summary}", highlight=False)
