"""A tiny self-contained HTML builder: sections, tables, figures as base64 PNG data URIs.

No external CSS or JavaScript: the document carries its own small style sheet, so one
``index.html`` can be mailed or archived on its own. Text passed in is HTML-escaped unless
it is wrapped in :class:`Markup` (trusted, already-formed HTML).

Structure
---------
A :class:`Section` has an id, a title, body parts and subsections; :func:`document` renders
the sections under a header with a table of contents. A report *chapter* is a top-level
section plus a JSON-ready summary (:class:`Chapter`).
"""

from __future__ import annotations

import base64
import html as _html
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from numbers import Integral, Real
from typing import Any

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:1.5em auto;padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #345}h2{border-bottom:1px solid #aab;margin-top:2em}
h3{margin-top:1.6em}h4{margin-top:1.2em}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.9em}
th,td{border:1px solid #ccd;padding:.25em .55em;text-align:right;vertical-align:top}
th{background:#eef1f6}td.l,th.l{text-align:left}
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #dde}
figcaption{font-size:.9em;color:#444}
.units{color:#335;font-size:.92em;background:#f4f6fa;padding:.3em .6em;border-left:3px solid #89a}
.printed{background:#fff8e6}.computed{background:#eef8ee}
.ok{color:#176317;font-weight:600}.bad{color:#a11;font-weight:600}
.note{font-size:.92em;color:#444}code{font-size:.92em}
nav.toc ul{list-style:none;padding-left:1.1em}nav.toc>ul{padding-left:0}
.meta{color:#555}
"""


class Markup(str):
    """A string of trusted HTML, inserted without escaping."""

    __slots__ = ()


def escape(value: object) -> str:
    """HTML-escape ``value`` (Markup passes through unchanged).

    Parameters
    ----------
    value : object
        Text or any value (converted with ``str``); a :class:`Markup` is trusted.

    Returns
    -------
    str
        The escaped text (quotes included), or the Markup's own text.
    """
    if isinstance(value, Markup):
        return str(value)
    return _html.escape(str(value), quote=True)


def slug(text: str) -> str:
    """A lower-case id made of letters, digits and dashes.

    Parameters
    ----------
    text : str
        A title.

    Returns
    -------
    str
        ``text`` lower-cased, every run of other characters replaced by one dash, leading
        and trailing dashes removed; ``"section"`` if nothing is left.
    """
    s = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return s or "section"


def fmt(value: object, digits: int = 6) -> str:
    """Numbers to ``digits`` significant figures; NaN as an em dash; other values as str.

    Parameters
    ----------
    value : object
        A bool (written "yes"/"no"), integer, real number or anything else.
    digits : int, optional
        Significant figures of real numbers.

    Returns
    -------
    str
        The formatted value.
    """
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, Integral):
        return str(int(value))
    if isinstance(value, Real):
        v = float(value)
        if math.isnan(v):
            return "—"
        return f"{v:.{digits}g}"
    return str(value)


def tag(name: str, content: object = "", **attrs: object) -> Markup:
    """``<name attrs>content</name>``; ``class_`` is written as ``class``.

    Parameters
    ----------
    name : str
        Element name, e.g. ``"p"``.
    content : object, optional
        Element content, escaped unless it is :class:`Markup`.
    **attrs : object
        Attributes (values escaped); trailing underscores are dropped from the names and
        attributes whose value is None are left out.

    Returns
    -------
    Markup
        The element.
    """
    parts = "".join(f' {k.rstrip("_")}="{escape(v)}"' for k, v in attrs.items() if v is not None)
    return Markup(f"<{name}{parts}>{escape(content)}</{name}>")


def para(text: object, class_: str | None = None) -> Markup:
    """A paragraph.

    Parameters
    ----------
    text : object
        Its content, escaped unless it is :class:`Markup`.
    class_ : str, optional
        CSS class, e.g. ``"note"``.

    Returns
    -------
    Markup
        The ``<p>`` element.
    """
    return tag("p", text, class_=class_)


def units(text: object) -> Markup:
    """The "Units:" line every section starts with.

    Parameters
    ----------
    text : object
        The units statement, escaped unless it is :class:`Markup`.

    Returns
    -------
    Markup
        A ``<p class="units">`` starting with a bold "Units.".
    """
    return tag("p", Markup(f"<b>Units.</b> {escape(text)}"), class_="units")


def code(text: object) -> Markup:
    """Inline code.

    Parameters
    ----------
    text : object
        The code text, escaped unless it is :class:`Markup`.

    Returns
    -------
    Markup
        The ``<code>`` element.
    """
    return tag("code", text)


def join(*parts: object) -> Markup:
    """Concatenate text and markup.

    Parameters
    ----------
    *parts : object
        The pieces, each escaped unless it is :class:`Markup`.

    Returns
    -------
    Markup
        The pieces joined without separators.
    """
    return Markup("".join(escape(p) for p in parts))


def bullet_list(items: Iterable[object]) -> Markup:
    """An unordered list.

    Parameters
    ----------
    items : iterable of object
        The list items, each escaped unless it is :class:`Markup`.

    Returns
    -------
    Markup
        The ``<ul>`` element.
    """
    return Markup("<ul>" + "".join(f"<li>{escape(i)}</li>" for i in items) + "</ul>")


@dataclass(frozen=True)
class Cell:
    """A table cell with a CSS class: ``printed``, ``computed``, ``ok``, ``bad`` or ``l``.

    Attributes
    ----------
    value : object
        The cell's value, formatted like any other cell (see :func:`table`).
    class_ : str or None
        CSS class of the cell (``l`` left-aligns it).
    """

    value: object
    class_: str | None = None


_NUMERIC = re.compile(r"^[+\-−]?\d")  # numeric-looking text is right-aligned


def _cell(value: object, kind: str = "td", digits: int = 6) -> str:
    cls = None
    if isinstance(value, Cell):
        cls, value = value.class_, value.value
    if isinstance(value, str) and not isinstance(value, Markup) and not _NUMERIC.match(value):
        cls = f"{cls} l" if cls else "l"
    text = escape(value) if isinstance(value, str) else escape(fmt(value, digits))
    return f"<{kind}{f' class={chr(34)}{cls}{chr(34)}' if cls else ''}>{text}</{kind}>"


def table(
    header: Sequence[object],
    rows: Iterable[Sequence[object]],
    *,
    caption: object | None = None,
    digits: int = 6,
) -> Markup:
    """An HTML table; numbers are formatted with ``digits`` significant figures.

    Parameters
    ----------
    header : sequence of object
        Column headings.
    rows : iterable of sequence of object
        The rows' cells: numbers (formatted by :func:`fmt`), text (left-aligned unless it
        looks numeric), :class:`Markup` or :class:`Cell` (a value with a CSS class).
    caption : object, optional
        Table caption.
    digits : int, optional
        Significant figures of real numbers.

    Returns
    -------
    Markup
        The ``<table>`` element.
    """
    out = ["<table>"]
    if caption is not None:
        out.append(f"<caption>{escape(caption)}</caption>")
    out.append("<thead><tr>" + "".join(_cell(h, "th", digits) for h in header) + "</tr></thead>")
    out.append("<tbody>")
    for row in rows:
        out.append("<tr>" + "".join(_cell(v, "td", digits) for v in row) + "</tr>")
    out.append("</tbody></table>")
    return Markup("".join(out))


def data_uri(png: bytes) -> str:
    """``data:image/png;base64,…`` for PNG bytes (checked by signature).

    Parameters
    ----------
    png : bytes
        A PNG file's content.

    Returns
    -------
    str
        The data URI.

    Raises
    ------
    ValueError
        If ``png`` does not start with the PNG signature.
    """
    if not png.startswith(PNG_SIGNATURE):
        raise ValueError("not PNG data")
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def figure(png: bytes, caption: object = "", alt: str | None = None) -> Markup:
    """An embedded PNG with a caption.

    Parameters
    ----------
    png : bytes
        A PNG file's content, embedded as a data URI.
    caption : object, optional
        Figure caption (none if empty).
    alt : str, optional
        Alternative text; default the caption's first 200 characters.

    Returns
    -------
    Markup
        The ``<figure>`` element.
    """
    alt = alt if alt is not None else str(caption)[:200]
    img = f'<img src="{data_uri(png)}" alt="{escape(alt)}">'
    cap = f"<figcaption>{escape(caption)}</figcaption>" if caption else ""
    return Markup(f"<figure>{img}{cap}</figure>")


@dataclass
class Section:
    """A titled part of the document; ``id`` defaults to the slug of ``title``.

    Attributes
    ----------
    title : str
        The heading.
    parts : list of object
        Body parts in order: :class:`Markup` or text (escaped when rendered).
    subsections : list of Section
        Nested sections, rendered after the body.
    id : str
        HTML id (anchor of the table of contents); default ``slug(title)``.
    """

    title: str
    parts: list[object] = field(default_factory=list)
    subsections: list[Section] = field(default_factory=list)
    id: str = ""

    def __post_init__(self) -> None:
        self.id = self.id or slug(self.title)

    def add(self, *parts: object) -> Section:
        """Append body parts.

        Parameters
        ----------
        *parts : object
            :class:`Markup` or text (escaped when rendered).

        Returns
        -------
        Section
            This section, for chaining.
        """
        self.parts.extend(parts)
        return self

    def sub(self, title: str, *parts: object, id: str = "") -> Section:
        """Append and return a new subsection.

        Parameters
        ----------
        title : str
            The subsection's heading.
        *parts : object
            Its first body parts.
        id : str, optional
            Its HTML id; default ``<this id>-<slug(title)>``.

        Returns
        -------
        Section
            The new subsection.
        """
        s = Section(title, list(parts), id=id or f"{self.id}-{slug(title)}")
        self.subsections.append(s)
        return s

    def render(self, level: int = 2) -> str:
        """This section and its subsections as HTML.

        Parameters
        ----------
        level : int, optional
            Heading level of this section (``<h2>`` by default); subsections go one deeper,
            capped at ``<h6>``.

        Returns
        -------
        str
            The ``<section>`` element.
        """
        h = min(level, 6)
        body = "".join(escape(p) for p in self.parts)
        subs = "".join(s.render(level + 1) for s in self.subsections)
        return (
            f'<section id="{escape(self.id)}"><h{h}>{escape(self.title)}</h{h}>'
            f"{body}{subs}</section>"
        )

    def toc(self, depth: int = 2) -> str:
        """This section's table-of-contents entry.

        Parameters
        ----------
        depth : int, optional
            Levels of subsections to list (1: this section only).

        Returns
        -------
        str
            An ``<li>`` linking to the section, with a nested list of its subsections.
        """
        inner = ""
        if depth > 1 and self.subsections:
            inner = "<ul>" + "".join(s.toc(depth - 1) for s in self.subsections) + "</ul>"
        return f'<li><a href="#{escape(self.id)}">{escape(self.title)}</a>{inner}</li>'

    def headings(self) -> list[str]:
        """Every title in this section and below (depth first).

        Returns
        -------
        list of str
            This section's title, then its subsections' headings in order.
        """
        return [self.title] + [t for s in self.subsections for t in s.headings()]


@dataclass
class Chapter:
    """One report chapter: its top-level section and a JSON-ready summary of its results.

    Attributes
    ----------
    key : str
        Short name; the chapter's summary sits under ``chapters[key]`` in summary.json.
    section : Section
        The chapter's top-level section.
    summary : dict of str to object
        JSON-ready results of the chapter.
    files : list of str
        Files the chapter wrote (paths relative to the report folder).
    """

    key: str
    section: Section
    summary: dict[str, Any]
    files: list[str] = field(default_factory=list)


def document(
    title: str, sections: Sequence[Section], *, meta: Sequence[object] = (), toc_depth: int = 2
) -> str:
    """The full HTML page: header (title, ``meta`` lines), table of contents, sections.

    Parameters
    ----------
    title : str
        Page title and top heading.
    sections : sequence of Section
        The top-level sections (rendered as ``<h2>``).
    meta : sequence of object, optional
        Lines under the title (e.g. version and date).
    toc_depth : int, optional
        Levels of the table of contents.

    Returns
    -------
    str
        The complete HTML document (ends with a newline).
    """
    head = (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
        f'<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>"
    )
    header = (
        f"<header><h1>{escape(title)}</h1>"
        + "".join(f'<p class="meta">{escape(m)}</p>' for m in meta)
        + "</header>"
    )
    toc = (
        '<nav class="toc"><h2>Contents</h2><ul>'
        + "".join(s.toc(toc_depth) for s in sections)
        + "</ul></nav>"
    )
    body = "".join(s.render(2) for s in sections)
    return head + header + toc + "<main>" + body + "</main></body></html>\n"
