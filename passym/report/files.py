"""Where a report chapter writes its files, and the list of what it wrote.

Every chapter keeps its data beside the HTML (``root/<chapter>/``): CSV tables, PNG
figures, system or walker files. :class:`ChapterFiles` writes them atomically
(:func:`passym.core.files.write_atomic`), records each path relative to the report folder
(the chapter's summary lists them) and embeds figures; chapters subclass it to name their
folder, format CSV values and add their own file kinds.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, TypeVar

import numpy as np
from matplotlib.figure import Figure
from typing_extensions import override

from ..core.files import write_atomic
from ..plots import to_png
from .html import Cell, Markup, figure, para, table

__all__ = ["ChapterFiles", "Progress", "WalkerChapterFiles", "plain_value"]

#: ``progress(message)``, called at each stage of a chapter
Progress = Callable[[str], None]

_TAG = re.compile(r"<[^>]+>")
T = TypeVar("T")


def plain_value(v: object, *, empty_nonfinite: bool = False) -> object:
    """A table value as a CSV value: cells unwrapped, HTML tags dropped, booleans as
    yes/no, real numbers with 12 significant figures.

    Parameters
    ----------
    v : object
        A table value (see :func:`passym.report.html.table`).
    empty_nonfinite : bool, optional
        Write NaN and inf as empty cells (else as ``nan``, ``inf``).

    Returns
    -------
    object
        What :mod:`csv` should write.
    """
    if isinstance(v, Cell):
        v = v.value
    if empty_nonfinite and isinstance(v, (float, np.floating)) and not math.isfinite(float(v)):
        return ""
    if isinstance(v, Markup):
        v = _TAG.sub("", str(v))
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.12g}"
    return v


@dataclass
class ChapterFiles:
    """The files of one chapter under ``root/<FOLDER>``.

    Attributes
    ----------
    root : pathlib.Path
        The report folder.
    progress : callable
        ``progress(message)`` called at each stage.
    written : list of str
        Files written so far, relative to ``root`` (POSIX), each once.
    FOLDER : str
        The chapter's folder name (set by each subclass).
    """

    root: Path
    progress: Progress
    written: list[str] = field(default_factory=list)
    FOLDER: ClassVar[str] = ""

    @property
    def dir(self) -> Path:
        """The chapter's folder, ``root/<FOLDER>``.

        Returns
        -------
        pathlib.Path
            The folder.
        """
        return self.root / self.FOLDER

    def record(self, path: str | Path) -> str:
        """Note a file written under ``root``.

        Parameters
        ----------
        path : str or pathlib.Path
            The file.

        Returns
        -------
        str
            Its path relative to ``root`` (POSIX), as kept in :attr:`written`.
        """
        rel = Path(path).relative_to(self.root).as_posix()
        if rel not in self.written:
            self.written.append(rel)
        return rel

    def text(self, name: str, data: str | bytes) -> str:
        """Write a file into the chapter's folder (atomically) and note it.

        Parameters
        ----------
        name : str
            File name, relative to :attr:`dir`.
        data : str or bytes
            The contents.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        return self.record(write_atomic(self.dir / name, data))

    def save(self, save: Callable[[T, Path, str], Path], model: T, name: str, comment: str) -> str:
        """Save a model file (a system or a walker, TOML) into the chapter's folder, note it.

        Parameters
        ----------
        save : callable
            ``save(model, path, comment)`` writing the file, e.g.
            :func:`passym.chains.io.save_chain` or :func:`passym.walkers.io.save_walker`.
        model : object
            What to save.
        name : str
            File name, relative to :attr:`dir`.
        comment : str
            Comment written at the top of the file.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        return self.record(save(model, self.dir / name, comment))

    def csv_value(self, v: object) -> object:
        """How a table value is written to CSV (default: floats with 12 significant figures).

        Parameters
        ----------
        v : object
            A header or row value.

        Returns
        -------
        object
            What :mod:`csv` should write.
        """
        return f"{v:.12g}" if isinstance(v, float) else v

    def csv(self, name: str, header: Sequence[object], rows: Sequence[Sequence[object]]) -> str:
        """Write a CSV table into the chapter's folder.

        Parameters
        ----------
        name : str
            File name, relative to :attr:`dir`.
        header : sequence of object
            Column headings (with their units).
        rows : sequence of sequence of object
            The rows; every value goes through :meth:`csv_value`.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([self.csv_value(h) for h in header])
        w.writerows([self.csv_value(v) for v in row] for row in rows)
        return self.text(name, buf.getvalue())

    def table(
        self,
        name: str,
        header: Sequence[object],
        rows: Sequence[Sequence[object]],
        *,
        caption: str,
        digits: int = 6,
    ) -> Markup:
        """An HTML table, also written as CSV, with a note naming the file.

        Parameters
        ----------
        name : str
            CSV file name, relative to :attr:`dir`.
        header : sequence of object
            Column headings.
        rows : sequence of sequence of object
            The rows (see :func:`passym.report.html.table`).
        caption : str
            Table caption.
        digits : int, optional
            Significant figures of real numbers in the HTML table.

        Returns
        -------
        Markup
            The table and the data note.
        """
        rel = self.csv(name, header, rows)
        return Markup(
            table(header, rows, caption=caption, digits=digits)
            + para(f"Data: {rel}", class_="note")
        )

    def caption(self, caption: str, rel: str) -> str:
        """A figure's caption with the path of its file appended.

        Parameters
        ----------
        caption : str
            The caption.
        rel : str
            The image file, relative to ``root``.

        Returns
        -------
        str
            ``"caption [rel]"``.
        """
        return f"{caption} [{rel}]"

    def png(self, name: str, data: bytes, caption: str) -> Markup:
        """Write PNG bytes into the chapter's folder and embed them.

        Parameters
        ----------
        name : str
            PNG file name, relative to :attr:`dir`.
        data : bytes
            The image.
        caption : str
            Figure caption (see :meth:`caption`).

        Returns
        -------
        Markup
            The embedded figure.
        """
        return figure(data, self.caption(caption, self.text(name, data)))

    def figure(self, name: str, fig: Figure, caption: str, dpi: int = 100) -> Markup:
        """Write ``fig`` as PNG into the chapter's folder and embed it.

        Parameters
        ----------
        name : str
            PNG file name, relative to :attr:`dir`.
        fig : matplotlib.figure.Figure
            The figure.
        caption : str
            Figure caption (see :meth:`caption`).
        dpi : int, optional
            Resolution (dots per inch).

        Returns
        -------
        Markup
            The embedded figure.
        """
        return self.png(name, to_png(fig, dpi=dpi), caption)


@dataclass
class WalkerChapterFiles(ChapterFiles):
    """:class:`ChapterFiles` with CSV values via :func:`plain_value` (the walker chapters)."""

    @override
    def csv_value(self, v: object) -> object:
        return plain_value(v)
