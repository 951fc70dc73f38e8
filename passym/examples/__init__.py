"""The example files bundled with passym: chains and walkers from the thesis, a notebook.

``passym.examples.path("chains/table3_3_system2.toml")`` is the installed file's path, so
scripts and notebooks need no source checkout.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..core.errors import InputError


def path(name: str) -> Path:
    """The bundled example ``name`` (relative to the examples folder) as a file path.

    Parameters
    ----------
    name : str
        E.g. ``"chains/table3_3_system2.toml"`` or ``"walkers/classic.toml"``.

    Returns
    -------
    pathlib.Path
        The file in the installed package.

    Raises
    ------
    passym.core.errors.InputError
        When there is no such example (the message lists what there is).
    """
    root = resources.files(__name__)
    target = root.joinpath(*Path(name).parts)
    if not target.is_file():
        raise InputError(name, "", f"no such bundled example (there are: {', '.join(names())})")
    return Path(str(target))


def names() -> list[str]:
    """Every bundled example file, relative to the examples folder.

    Returns
    -------
    list of str
        E.g. ``["chains/printed_tables.toml", ..., "walkers/space.toml"]``, sorted.
    """
    root = Path(str(resources.files(__name__)))
    return sorted(
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and p.suffix in {".toml", ".ipynb"} and ".ipynb_checkpoints" not in p.parts
    )
