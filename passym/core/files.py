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


def temp_beside(path: str | os.PathLike[str], suffix: str = ".tmp") -> Path:
    """A new empty temporary file next to ``path`` (same folder, so a rename is atomic).

    Parameters
    ----------
    path : str or os.PathLike
        The destination the temporary file will become; missing parent folders are created.
    suffix : str
        The temporary file's ending (writers that choose a format by extension need it).

    Returns
    -------
    pathlib.Path
        The temporary file (hidden, ``.NAME.*SUFFIX``); hand it to :func:`publish`.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=suffix, dir=p.parent)
    os.close(fd)
    return Path(tmp)


def publish(tmp: str | os.PathLike[str], path: str | os.PathLike[str]) -> Path:
    """Give ``tmp`` the permissions a new file gets (``0o666`` less the umask), rename it to ``path``.

    Temporary files are created private (0600); an output must not stay so.

    Parameters
    ----------
    tmp : str or os.PathLike
        A finished temporary file in ``path``'s folder (see :func:`temp_beside`).
    path : str or os.PathLike
        The destination, replaced atomically.

    Returns
    -------
    pathlib.Path
        ``path`` as a :class:`~pathlib.Path`.
    """
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)
    return Path(path)


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temp file in the same folder, then rename).

    The file gets the permissions the umask gives a new file, as ``open(path, "w")`` would.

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
    tmp = temp_beside(path)
    try:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            tmp.write_text(data, encoding="utf-8")
        return publish(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
