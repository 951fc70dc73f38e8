"""The symmetry prescription of a walker file, written out: option walker files and JSON."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from typing_extensions import override

from ...core.errors import InputError
from ...core.files import write_atomic
from ...core.results import Result
from ...core.units import to_si
from ..io import load_walker, save_walker
from .options import SymmetrizeResult
from .ranges import parse_add, parse_lift
from .solve import symmetrize

__all__ = ["SymmetrizeRun", "symmetrize_file"]


@dataclass(frozen=True, repr=False)
class SymmetrizeRun(Result):
    """A walker file symmetrised into a folder (``passym walker symmetrize``).

    Attributes
    ----------
    source : str
        The walker file.
    result : SymmetrizeResult
        The analysis and the options.
    files : tuple of str
        The options' walker files (``option_<k>.toml``), then ``symmetrize.json``.
    """

    source: str
    result: SymmetrizeResult
    files: tuple[str, ...]

    @override
    def to_dict(self) -> dict[str, Any]:
        """``file``, the result's fields and ``files`` (``symmetrize --json``)."""
        return {"file": self.source, **self.result.to_dict(), "files": list(self.files)}

    @override
    def summary(self) -> dict[str, Any]:
        return {"source": self.source, **self.result.summary()}


def symmetrize_file(
    walker_file: str | os.PathLike[str],
    add: list[str],
    out: str | os.PathLike[str],
    *,
    max_added: str | None = None,
    leg_length: list[str] | None = None,
) -> SymmetrizeRun:
    """Symmetrise the walker of ``walker_file`` and write its options into ``out``.

    Parameters
    ----------
    walker_file : str or os.PathLike
        The (asymmetric) walker file.
    add : list of str
        Where masses may go, ``"SIDE:LOW..HIGH"`` (:func:`parse_add`).
    out : str or os.PathLike
        Folder for ``option_<k>.toml`` and ``symmetrize.json``.
    max_added : str or None
        Cap on the added mass with its unit, e.g. ``"2 kg"`` (default: the heavier leg's).
    leg_length : list of str or None
        Allowed leg-length changes, ``"SIDE:LOW..HIGH"`` (:func:`parse_lift`).

    Returns
    -------
    SymmetrizeRun
        The result and the files written; ``symmetrize.json`` holds :meth:`SymmetrizeRun.to_dict`
        without its own path.

    Raises
    ------
    passym.core.errors.InputError
        If a range or ``max_added`` is malformed, see :func:`symmetrize`.
    """
    src, folder = Path(walker_file), Path(out)
    w = load_walker(src)
    adds = [parse_add(a) for a in add]
    lifts = [parse_lift(x) for x in leg_length or []]
    m = None
    if max_added is not None:
        m = to_si(max_added, "mass", source="--max-added", field="")
        if not m > 0:
            raise InputError("--max-added", "", f"must be a positive mass, got {max_added!r}")
    res = symmetrize(w, adds, max_added=m, lifts=lifts)
    files = []
    for k, o in enumerate(res.options, start=1):
        extra = (
            ", ".join(f"{a.mass:.6g} kg at {a.at:.6g} m on the {a.side} leg" for a in o.added)
            or "no mass"
        )
        if o.lift:
            extra += "; " + ", ".join(f"{s} leg {v * 100:+.4g} cm" for s, v in o.lift.items())
        p = save_walker(
            o.walker,
            folder / f"option_{k}.toml",
            comment=(
                f"symmetrised {src.name}, option {k} ({o.kind}): {extra}\n"
                f"asymmetry after: step length {o.asym_length:+.3e}, step time {o.asym_time:+.3e}"
                f" (fractions, eq. 3.29); {'stable' if o.stable else 'not stable'}"
            ),
        )
        files.append(str(p))
    written = SymmetrizeRun(str(walker_file), res, tuple(files))
    write_atomic(
        folder / "symmetrize.json", json.dumps(written.to_dict(), indent=2, default=float) + "\n"
    )
    return SymmetrizeRun(str(walker_file), res, (*files, str(folder / "symmetrize.json")))
