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

from .errors import InputError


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
