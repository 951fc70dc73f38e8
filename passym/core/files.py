"""Reading TOML input and writing outputs atomically.

Every output file is written to a temporary sibling and moved into place with
:func:`os.replace`, so a run killed mid-write never leaves a half-written file behind.
"""

from __future__ import annotations

import os
import tempfile
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import InputError


class StrictModel(BaseModel):
    """Base of passym's input-file schemas: unknown keys and loose types are errors.

    ``extra="forbid"`` (a misspelt key is reported, not ignored) and ``strict=True`` (``"3"``
    is not a number); :func:`validate` turns the first violation into a one-line
    :class:`~passym.core.errors.InputError` naming the file and the field.
    """

    model_config = ConfigDict(extra="forbid", strict=True)


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Parse a TOML file; a missing file or a syntax error becomes a one-line :class:`InputError`.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file to read (UTF-8).

    Returns
    -------
    dict of str to Any
        The parsed document (tables become nested dicts, as :func:`tomllib.loads` gives them).

    Raises
    ------
    InputError
        When the file is missing or unreadable, or is not valid TOML; the message names ``path``.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(p), "", "no such file") from None
    except OSError as exc:
        raise InputError(str(p), "", f"cannot read file ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(str(p), "", f"not valid TOML: {exc}") from None


def _loc_to_field(loc: tuple[Any, ...]) -> str:
    """Pydantic's error location to a dotted field with 1-based list indices: links[1].mass."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        elif part in ("str", "list[str]", "function-after[...]", "tagged-union"):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out


_FRIENDLY = {
    "extra_forbidden": "unknown key",
    "missing": "required field is missing",
    "string_type": 'expected a quoted string such as a quantity with units, e.g. "35 g"',
}


def validate(model: type[BaseModel], data: Any, source: str) -> Any:
    """Validate ``data`` against a pydantic ``model``; the first problem becomes an InputError.

    Parameters
    ----------
    model : type of pydantic.BaseModel
        The schema to validate against.
    data : Any
        Parsed input, usually the dict from :func:`read_toml`.
    source : str
        Where the input came from (a file path), named in the error message.

    Returns
    -------
    Any
        The validated ``model`` instance (typed ``Any`` so callers may annotate it with the
        concrete model class).

    Raises
    ------
    InputError
        For the first validation error, naming the dotted field (1-based list indices).
    """
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        problem = _FRIENDLY.get(err["type"], err["msg"])
        if err["type"] not in _FRIENDLY and "input" in err:
            problem += f" (got {err['input']!r})"
        raise InputError(source, _loc_to_field(tuple(err["loc"])), problem) from None


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temp file in the same folder, then rename).

    Parameters
    ----------
    path : str or os.PathLike
        Destination file; missing parent folders are created.
    data : str or bytes
        Text (written as UTF-8) or raw bytes.

    Returns
    -------
    pathlib.Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        if isinstance(data, bytes):
            with os.fdopen(fd, "wb") as fb:
                fb.write(data)
        else:
            with os.fdopen(fd, "w", encoding="utf-8") as ft:
                ft.write(data)
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return p
