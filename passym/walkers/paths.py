"""Parameter paths of a walker file and the walker as plain data ("parts").

A path names one value of a walker file, lists 1-based: ``slope``, ``gravity``,
``hip.mass``, ``legs.<left|right>.length``, ``legs.<side>.masses.<k>.mass``,
``legs.<side>.masses.<k>.at`` (distance from the hip along the leg; ``.at.1`` is the same and
``.at.2`` the distance across it). :func:`walker_parts` turns a walker into a mutable dict
(SI) that :func:`set_value`/:func:`get_value` address by path and :func:`build_walker` turns
back into a walker. Functions taking a ``path`` expect one accepted by :func:`check_path`;
``parts`` is a walker as :func:`walker_parts` gives it.
"""

from __future__ import annotations

import functools
import re
from typing import Any

from ..chains.model import PointMass
from ..core.errors import InputError
from .model import LEFT, RIGHT, Leg, Walker

__all__ = [
    "PATH_HELP",
    "PATH_KINDS",
    "SI_UNITS",
    "build_walker",
    "check_path",
    "copy_parts",
    "get_value",
    "parse_path",
    "path_kind",
    "set_value",
    "walker_parts",
]

PATH_KINDS = {
    "slope": "angle",
    "gravity": "acceleration",
    "mass": "mass",
    "length": "length",
    "at": "length",
}
SI_UNITS = {"angle": "rad", "acceleration": "m/s^2", "mass": "kg", "length": "m"}
_PATH = re.compile(
    r"^(?:(slope|gravity)|hip\.mass|legs\.(left|right)\.(?:(length)|"
    r"masses\.(\d+)\.(mass|at)(?:\.([12]))?))$"
)
PATH_HELP = (
    "use slope, gravity, hip.mass, legs.<left|right>.length, "
    "legs.<side>.masses.<k>.mass or legs.<side>.masses.<k>.at (1-based k)"
)


@functools.lru_cache(maxsize=1024)  # a search sets the same few paths on every candidate
def parse_path(path: str) -> re.Match[str]:
    """The parsed form of a path already checked by :func:`check_path`.

    Parameters
    ----------
    path : str

    Returns
    -------
    re.Match
        Groups: 1 slope/gravity, 2 side, 3 length, 4 mass number, 5 mass/at, 6 along/across.

    Raises
    ------
    ValueError
        If it is no parameter path.
    """
    m = _PATH.match(path)
    if m is None:
        raise ValueError(f"not a parameter path: {path!r}")
    return m


def walker_parts(w: Walker) -> dict[str, Any]:
    """A walker as a plain mutable dict (SI): slope, gravity, hip, legs[side] = {length,
    masses: [[mass, along, across], ...]}.

    Parameters
    ----------
    w : Walker

    Returns
    -------
    dict
        ``slope`` (rad), ``gravity`` (m/s²), ``hip`` (hip mass, kg) and ``legs``:
        ``"left"``/``"right"`` to ``{"length": m, "masses": [[kg, m, m], ...], "foot_radius":
        m}`` (mass, along and across from the hip; the foot radius is carried, not a path).
    """
    return {
        "slope": w.slope,
        "gravity": w.gravity,
        "hip": w.hip_mass,
        "legs": {
            s: {
                "length": w.leg(s).length,
                "masses": [[p.mass, p.along, p.across] for p in w.leg(s).masses],
                "foot_radius": w.leg(s).foot_radius,
            }
            for s in (LEFT, RIGHT)
        },
    }


def set_value(parts: dict[str, Any], path: str, value: float) -> None:
    """Set the value at ``path`` of walker ``parts`` (SI), in place.

    Parameters
    ----------
    parts : dict
    path : str
    value : float
        The value (SI).
    """
    m = parse_path(path)
    if m.group(1):
        parts[m.group(1)] = value
    elif m.group(2) is None:
        parts["hip"] = value
    elif m.group(3):
        parts["legs"][m.group(2)]["length"] = value
    else:
        row = parts["legs"][m.group(2)]["masses"][int(m.group(4)) - 1]
        row[0 if m.group(5) == "mass" else (2 if m.group(6) == "2" else 1)] = value


def get_value(parts: dict[str, Any], path: str) -> float:
    """The value at ``path`` of walker ``parts``.

    Parameters
    ----------
    parts : dict
    path : str

    Returns
    -------
    float
        The value (SI).
    """
    m = parse_path(path)
    if m.group(1):
        return float(parts[m.group(1)])
    if m.group(2) is None:
        return float(parts["hip"])
    if m.group(3):
        return float(parts["legs"][m.group(2)]["length"])
    row = parts["legs"][m.group(2)]["masses"][int(m.group(4)) - 1]
    return float(row[0 if m.group(5) == "mass" else (2 if m.group(6) == "2" else 1)])


def build_walker(parts: dict[str, Any], name: str = "") -> Walker:
    """A :class:`Walker` from :func:`walker_parts`-style data (``ValueError`` if impossible:
    a mass off its leg, a non-positive mass or length, a leg without inertia, ...).

    Parameters
    ----------
    parts : dict
        The walker in the form :func:`walker_parts` returns (SI).
    name : str
        Name of the walker.

    Returns
    -------
    Walker
        The walker.

    Raises
    ------
    ValueError
        If the data make no walker.
    """
    legs = {}
    for s in (LEFT, RIGHT):
        lg = parts["legs"][s]
        L = float(lg["length"])
        ms = []
        for k, (m, a, c) in enumerate(lg["masses"], start=1):
            if not m > 0:
                raise ValueError(f"legs.{s}.masses.{k}.mass must be positive, got {m:.6g} kg")
            if not -1e-12 <= a <= L + 1e-12:
                raise ValueError(f"legs.{s}.masses.{k}.at = {a:.6g} m is not on the {L:.6g} m leg")
            ms.append(PointMass(float(m), float(a), float(c)))
        legs[s] = Leg(L, tuple(ms), float(lg.get("foot_radius", 0.0)))
    return Walker(
        float(parts["slope"]),
        float(parts["hip"]),
        legs[LEFT],
        legs[RIGHT],
        gravity=float(parts["gravity"]),
        name=name,
    )


def copy_parts(p: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of walker parts.

    Parameters
    ----------
    p : dict
        A walker as :func:`walker_parts` gives it.

    Returns
    -------
    dict
        The same values in new lists and dicts.
    """
    return {
        "slope": p["slope"],
        "gravity": p["gravity"],
        "hip": p["hip"],
        "legs": {
            s: {
                "length": p["legs"][s]["length"],
                "masses": [list(r) for r in p["legs"][s]["masses"]],
                "foot_radius": p["legs"][s].get("foot_radius", 0.0),
            }
            for s in (LEFT, RIGHT)
        },
    }


def check_path(path: str, base: Walker, source: str, where: str) -> str:
    """``path`` stripped, checked to be a path of ``base`` (mass ``k`` must exist).

    Parameters
    ----------
    path : str
        The path as written.
    base : Walker
        The walker it refers to.
    source : str
        File named in errors.
    where : str
        Key named in errors.

    Returns
    -------
    str
        The path.

    Raises
    ------
    passym.core.errors.InputError
        If it is no path, or names a mass ``base`` does not have.
    """
    m = _PATH.match(path.strip()) if isinstance(path, str) else None
    if not m:
        raise InputError(source, where, f"unknown parameter path ({PATH_HELP})")
    if m.group(4) is not None:
        side, k = m.group(2), int(m.group(4))
        n = len(base.leg(side).masses)
        if not 1 <= k <= n:
            raise InputError(source, where, f"BASE has {n} mass(es) on the {side} leg (k = 1..{n})")
    return path.strip()


def path_kind(path: str) -> str:
    """The quantity kind of a path's value.

    Parameters
    ----------
    path : str

    Returns
    -------
    str
        ``"angle"``, ``"acceleration"``, ``"mass"`` or ``"length"`` (:data:`SI_UNITS` keys).
    """
    m = parse_path(path)
    if m.group(1):
        return PATH_KINDS[m.group(1)]
    if m.group(2) is None:
        return "mass"
    if m.group(3):
        return "length"
    return PATH_KINDS[m.group(5)]
