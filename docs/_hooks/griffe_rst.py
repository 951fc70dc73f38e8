"""Griffe extension: read passym's reST-flavoured docstrings as Markdown for mkdocstrings.

passym's docstrings are written for people reading the source: Sphinx roles
(``:func:`~passym.walkers.gait.take_step```), ``::`` before literal blocks, underlined
headings (``Conventions`` / ``-----------``) and definition blocks (a term on its own line,
its text indented below). Markdown has none of these, so before griffe parses a docstring
this extension rewrites

* roles into optional cross-references (a link when the target is documented, plain code
  otherwise, never a warning), resolved against the docstring's own module;
* a trailing ``::`` into ``:``;
* an underlined heading that is not a numpydoc section into a bold line;
* a definition block outside numpydoc sections into a bold term followed by its text.

Numpydoc sections (``Parameters``, ``Returns``, ``Attributes`` ...) are left for griffe's
numpy parser. Only the docstring text given to mkdocstrings changes; the code does not.
"""

from __future__ import annotations

import re
import textwrap
from typing import Any

from griffe import Extension, Object

ROLE = re.compile(r":(?:func|class|mod|meth|data|attr|exc|obj|const):`(~?)([^`]+)`")
NUMPY_SECTIONS = {
    "parameters",
    "other parameters",
    "returns",
    "yields",
    "receives",
    "raises",
    "warns",
    "warnings",
    "attributes",
    "methods",
    "examples",
    "notes",
    "references",
    "see also",
    "functions",
    "classes",
    "modules",
    "deprecated",
    "type aliases",
    "type parameters",
}
#: numpydoc sections whose content is prose (rewritten like the docstring's body)
PROSE_SECTIONS = {"notes", "references"}
EXTERNAL = {
    "os",
    "sys",
    "math",
    "re",
    "numpy",
    "np",
    "scipy",
    "pint",
    "numba",
    "matplotlib",
    "pandas",
    "pd",
    "statsmodels",
    "ezc3d",
    "cv2",
    "typer",
    "pydantic",
    "dataclasses",
    "pathlib",
    "json",
    "tomllib",
    "dask",
    "distributed",
    "pyarrow",
    "sympy",
}


def _target(name: str, module: str) -> str:
    head = name.split(".")[0]
    if head == "passym" or head in EXTERNAL:
        return name
    return f"{module}.{name}"


def convert_roles(text: str, module: str, plain: bool = False) -> str:
    """Roles to optional cross-references; ``plain`` (numpydoc type fields): to bare names."""

    def sub(m: re.Match) -> str:
        short, name = m.group(1), m.group(2).strip()
        shown = name.split(".")[-1] if short else name
        if plain:
            return shown
        ident = _target(name, module)
        return f'<autoref identifier="{ident}" optional><code>{shown}</code></autoref>'

    return ROLE.sub(sub, text)


def _is_rule(line: str) -> bool:
    s = line.strip()
    return len(s) >= 3 and set(s) <= {"-"} or len(s) >= 3 and set(s) <= {"="}


ITEM = re.compile(r"^(\d+\.|[*-]) ")


def indent_lists(lines: list[str]) -> list[str]:
    """Python-Markdown wants list-item continuations (and nested blocks) indented by 4."""
    out: list[str] = []
    pad = 0
    for line in lines:
        m = ITEM.match(line)
        if m:
            pad = 4 - len(m.group(0))
            out.append(line)
        elif pad and line.startswith(" " * (4 - pad)):
            out.append(" " * pad + line)
        else:
            if line.strip():
                pad = 0
            out.append(line)
    return out


def restructure(text: str, module: str = "") -> str:
    """Headings, ``::``, lists and definition blocks (see the module docstring)."""
    lines = text.splitlines()
    out: list[str] = []
    numpy: list[bool] = []  # per output line: inside a numpydoc section (left alone)
    in_numpy = False

    def emit(items: list[str]) -> None:
        out.extend(items)
        numpy.extend([in_numpy] * len(items))

    i = 0
    after_term = False  # the previous line ended a definition's text: a new term may follow
    while i < len(lines):
        line = lines[i]
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        follows_term, after_term = after_term, False
        # underlined heading
        if line.strip() and not line.startswith(" ") and _is_rule(nxt) and not _is_rule(line):
            title = line.strip()
            if title.lower() in NUMPY_SECTIONS:
                in_numpy = True
                emit([line, nxt])
                # free-text sections: griffe takes the heading, their prose is rewritten
                in_numpy = title.lower() not in PROSE_SECTIONS
            else:
                in_numpy = False
                emit([f"**{title}**", ""])
            i += 2
            continue
        if in_numpy:
            emit([line])
            i += 1
            continue
        # definition block: a term at column 0 after a blank line, its text indented below
        prev_blank = not out or not out[-1].strip() or follows_term
        if (
            prev_blank
            and line.strip()
            and not line.startswith(" ")
            and nxt.startswith("    ")
            and nxt.strip()
            and not line.rstrip().endswith("::")
            and not ITEM.match(line)
            and not line.startswith(">>>")
        ):
            block = []
            j = i + 1
            while j < len(lines) and (lines[j].startswith("    ") or not lines[j].strip()):
                if (
                    not lines[j].strip()
                    and j + 1 < len(lines)
                    and lines[j + 1].strip()
                    and not lines[j + 1].startswith("    ")
                ):
                    break
                block.append(lines[j])
                j += 1
            body = textwrap.dedent("\n".join(block)).splitlines()
            emit([f"**{line.strip()}**", ""] + [_literal(b) for b in body] + [""])
            after_term = j < len(lines) and bool(lines[j].strip())
            i = j
            continue
        emit([_literal(line)])
        i += 1
    # lists, outside numpydoc sections
    result: list[str] = []
    k = 0
    while k < len(out):
        j = k
        while j < len(out) and numpy[j] == numpy[k]:
            j += 1
        seg = out[k:j]
        if numpy[k]:  # a declaration line "name : type" keeps its type as plain text
            result += [
                convert_roles(x, module, plain=bool(x.strip()) and not x[0].isspace()) for x in seg
            ]
        else:
            result += [convert_roles(x, module) for x in indent_lists(seg)]
        k = j
    return "\n".join(result)


def _literal(line: str) -> str:
    """``text::`` -> ``text:`` (a lone ``::`` disappears); the literal block follows."""
    if line.rstrip().endswith("::") and not line.lstrip().startswith(("@", ">>>")):
        stripped = line.rstrip()[:-2].rstrip()
        return stripped + ":" if stripped.strip() else ""
    return line


class RstToMarkdown(Extension):
    """Rewrite each docstring once, when its object is loaded."""

    def _fix(self, obj: Object) -> None:
        if obj.docstring is None:
            return
        module = obj.module.path if not obj.is_module else obj.path
        obj.docstring.value = restructure(obj.docstring.value, module)

    def on_instance(self, *, obj: Object, **kwargs: Any) -> None:
        self._fix(obj)
