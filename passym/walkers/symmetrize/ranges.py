"""Where masses may go and how a leg may change length: ``SIDE:LOW..HIGH`` with units.

The parsers take the ``text`` and the command-line ``option`` it came from (named in errors).
"""

from __future__ import annotations

from dataclasses import dataclass

from ...core.errors import InputError
from ...core.units import to_si
from ..model import LEFT, RIGHT

__all__ = ["AddRange", "LiftRange", "parse_add", "parse_lift"]


@dataclass(frozen=True)
class AddRange:
    """Where masses may be added: on ``side``, ``lower..upper`` m from the hip.

    Attributes
    ----------
    side : str
        The leg, ``"left"`` or ``"right"``.
    lower : float
        Nearest allowed position, along the leg from the hip (m).
    upper : float
        Farthest allowed position, along the leg from the hip (m).
    """

    side: str
    lower: float
    upper: float


@dataclass(frozen=True)
class LiftRange:
    """Allowed change of ``side``'s leg length (m; positive = a lift under that foot).

    Attributes
    ----------
    side : str
        The leg, ``"left"`` or ``"right"``.
    lower : float
        Least length change (m; negative shortens the leg).
    upper : float
        Greatest length change (m).
    """

    side: str
    lower: float
    upper: float


def _side_and_range(text: str, option: str) -> tuple[str, float, float, str, str]:
    """(side, LOW, HIGH in m, LOW and HIGH as written) of ``SIDE:LOW..HIGH``."""
    if ":" not in text:
        raise InputError(
            option, "", f'expected SIDE:LOW..HIGH, e.g. "right:0.1 m..0.9 m"; got {text!r}'
        )
    side, rng = (p.strip() for p in text.split(":", 1))
    if side not in (LEFT, RIGHT):
        raise InputError(option, "", f"side must be 'left' or 'right', got {side!r}")
    if ".." not in rng:
        raise InputError(option, side, f"expected LOW..HIGH with units, got {rng!r}")
    lo_s, hi_s = (p.strip() for p in rng.split("..", 1))
    lo = to_si(lo_s, "length", source=option, field=side)
    return side, lo, to_si(hi_s, "length", source=option, field=side), lo_s, hi_s


def parse_add(text: str, option: str = "--add") -> AddRange:
    """``"right:0.1 m..0.9 m"`` -> AddRange.

    Parameters
    ----------
    text : str
        ``SIDE:LOW..HIGH`` with units, e.g. ``"right:0.1 m..0.9 m"``.
    option : str

    Returns
    -------
    AddRange
        The range (SI).

    Raises
    ------
    passym.core.errors.InputError
        If the text is malformed, a position is negative, or LOW is above HIGH.
    """
    side, lo, hi, lo_s, hi_s = _side_and_range(text, option)
    if lo < 0:
        raise InputError(
            option,
            side,
            f"positions are measured from the hip down the leg "
            f"and cannot be negative, got {lo_s!r}",
        )
    if not lo <= hi:
        raise InputError(option, side, f"empty range {lo_s}..{hi_s}: LOW must not be above HIGH")
    return AddRange(side, lo, hi)


def parse_lift(text: str, option: str = "--leg-length") -> LiftRange:
    """``"right:-3 cm..+3 cm"`` -> LiftRange.

    Parameters
    ----------
    text : str
        ``SIDE:LOW..HIGH`` with units, e.g. ``"right:-3 cm..+3 cm"``.
    option : str

    Returns
    -------
    LiftRange
        The range (SI).

    Raises
    ------
    passym.core.errors.InputError
        If the text is malformed or LOW is not below HIGH.
    """
    side, lo, hi, lo_s, hi_s = _side_and_range(text, option)
    if not lo < hi:
        raise InputError(option, side, f"empty range {lo_s}..{hi_s}: LOW must be below HIGH")
    return LiftRange(side, lo, hi)
