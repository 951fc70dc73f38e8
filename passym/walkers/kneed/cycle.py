"""Kneed gaits found without a user's guess: the guess policy and the search.

Guesses (:func:`kneed_guesses`), in order, as section points ``(φ_st, θ̇1, θ̇2)`` of
:mod:`passym.walkers.kneed.gait` from the slope normal:

1. Hsu Chen 2007's published gait (:data:`HSU_CHEN_SECTION`, for a 1 m leg at standard
   gravity), its rates scaled by ``sqrt(g L0 / (g0 L))`` to the walker's gravity ``g`` and
   the stance leg length ``L`` (``L0`` = 1 m, ``g0`` standard gravity);
2. the gaits of the locked walker, the compass gait with both knees straight
   (:func:`passym.walkers.cycle.find_cycles`), each from its own stance leg.

Each guess is refined by :func:`passym.walkers.kneed.gait.find_kneed_gait`; converged gaits
are kept once (section points within 1e-6 rad, rad/s), stable before unstable, then the
longest first step first.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ...chains.model import STANDARD_GRAVITY
from ...core.results import Result
from ..model import LEFT
from .gait import KneedGait, KneedGaitStatus, find_kneed_gait
from .impacts import expand
from .model import KneedWalker

FloatArray = NDArray[np.float64]

#: Hsu Chen 2007's gait at their slope 0.0504 rad, as a section point from the slope normal:
#: ``(q_st + γ, q̇_st, q̇_swing)`` (rad, rad/s) with q = (0.1877, −0.2884, −0.2884) rad and
#: q̇ = (−1.1014, −0.0399, −0.0399) rad/s.
HSU_CHEN_SECTION = (0.1877 + 0.0504, -1.1014, -0.0399)
#: distinct gaits: section points farther apart than this (rad, rad/s; max norm)
DISTINCT = 1e-6
#: units of :meth:`KneedCycleSearch.to_dict`
UNITS = {
    "length": "m",
    "advance": "m",
    "time": "s",
    "knee_strike_time": "s after the heel strike that began the step",
    "energy": "J",
    "state": "[θ1, θ2, θ3, θ̇1, θ̇2, θ̇3] rad and rad/s from the downward vertical, CCW",
    "section": "(φ_st, θ̇1, θ̇2) rad and rad/s, φ_st from the slope normal",
}


def default_period(walker: KneedWalker) -> int:
    """1 for a symmetric walker, 2 (a stride) for an asymmetric one.

    Parameters
    ----------
    walker : KneedWalker
        Symmetric when its legs are equal (:attr:`KneedWalker.is_symmetric`).

    Returns
    -------
    int
        Steps of the return map.
    """
    return 1 if walker.left == walker.right else 2


def published_guess(walker: KneedWalker, stance: str = LEFT) -> tuple[FloatArray, str]:
    """Guess 1 of the module docstring, and a sentence saying what it is.

    Parameters
    ----------
    walker : KneedWalker
        The walker (its gravity and ``stance`` leg length scale the rates).
    stance : str
        ``"left"`` or ``"right"``: the stance leg.

    Returns
    -------
    section : numpy.ndarray, shape (3,)
        ``(φ_st, θ̇1, θ̇2)`` (rad, rad/s).
    note : str
        What the guess is.
    """
    k = math.sqrt((walker.gravity / STANDARD_GRAVITY) / walker.leg(stance).length)
    phi, r1, r2 = HSU_CHEN_SECTION
    return np.array([phi, r1 * k, r2 * k]), "Hsu Chen 2007's published gait"


def kneed_guesses(
    walker: KneedWalker, period: int, stance: str = LEFT
) -> Iterator[tuple[FloatArray, str, str]]:
    """The guesses of the module docstring, lazily (the compass-gait search runs only if
    the published guess is not enough for the caller).

    Parameters
    ----------
    walker : KneedWalker
        The walker.
    period : int
        Steps of the return map.
    stance : str
        Stance leg of the published guess.

    Yields
    ------
    guess : numpy.ndarray, shape (3,) or (6,)
        A section point or a post-heel-strike unlocked state.
    stance : str
        Its stance leg.
    note : str
        Where it comes from.
    """
    g, note = published_guess(walker, stance)
    yield g, stance, note
    from ..cycle import find_cycles  # noqa: PLC0415 (only when the first guess is not enough)

    search = find_cycles(walker.locked_walker(), period=period, stance=stance)
    for c in search.cycles:
        kind = "stable" if c.stable else "unstable"
        yield expand(np.asarray(c.state, dtype=float)), c.stance, f"the locked walker's {kind} gait"


@dataclass(frozen=True, repr=False)
class KneedCycleSearch(Result):
    """The kneed gaits found from the guesses of the module docstring.

    Attributes
    ----------
    walker : KneedWalker
        The walker.
    period : int
        Steps of the return map.
    gaits : tuple of passym.walkers.kneed.gait.KneedGait
        Distinct converged gaits, stable first, then by first step length (longest first).
    sources : tuple of str
        Per gait, the guess it was found from.
    message : str
        A sentence: how many gaits, how many stable.
    """

    walker: KneedWalker
    period: int
    gaits: tuple[KneedGait, ...]
    sources: tuple[str, ...]
    message: str

    @override
    def summary(self) -> dict[str, Any]:
        return {"walker": self.walker.name, "period": self.period, "message": self.message}

    @override
    def to_dict(self) -> dict[str, Any]:
        gaits = [
            {**g.to_dict(), "found_from": src}
            for g, src in zip(self.gaits, self.sources, strict=True)
        ]
        first = gaits[0] if gaits else {}
        return {
            "name": self.walker.name,
            "model": "kneed",
            "slope_rad": self.walker.slope,
            "slope_deg": math.degrees(self.walker.slope),
            "found": bool(gaits),
            "message": self.message,
            **{k: first.get(k) for k in ("period", "steps", "floquet", "stable", "state")},
            "cycles": gaits,
            "units": UNITS,
        }


def _sort_key(g: KneedGait) -> tuple[bool, float]:
    """Stable first, then the longest first step."""
    return (not g.stable, -g.steps[0].length)


def find_kneed_cycles(
    walker: KneedWalker,
    *,
    period: int | None = None,
    max_cycles: int = 4,
    stance: str = LEFT,
    first_only: bool = False,
) -> KneedCycleSearch:
    """The walker's gaits from the guesses of the module docstring.

    Parameters
    ----------
    walker : KneedWalker
        The walker.
    period : int, optional
        Steps of the return map; :func:`default_period` when None.
    max_cycles : int
        Most gaits to keep.
    stance : str
        Stance leg of the published guess.
    first_only : bool
        Stop at the first stable gait (the published guess's, when it converges to one).

    Returns
    -------
    KneedCycleSearch
        The gaits found (possibly none) and a message.
    """
    period = default_period(walker) if period is None else period
    found: list[tuple[KneedGait, str]] = []
    for guess, side, note in kneed_guesses(walker, period, stance):
        g = find_kneed_gait(walker, guess, stance=side, period=period)
        if g.status != KneedGaitStatus.CONVERGED or not g.steps:
            continue
        if all(
            o.stance != g.stance or np.max(np.abs(o.section - g.section)) > DISTINCT
            for o, _ in found
        ):
            found.append((g, f"{note} (stance {side})"))
        if first_only and g.stable:
            break
    found.sort(key=lambda gs: _sort_key(gs[0]))
    found = found[:max_cycles]
    n_stable = sum(g.stable for g, _ in found)
    message = (
        f"found {len(found)} kneed gait(s) of period {period} ({n_stable} stable, "
        f"{len(found) - n_stable} unstable)"
        if found
        else f"no kneed gait of period {period} found from the published or compass-gait guesses"
    )
    return KneedCycleSearch(
        walker,
        period,
        tuple(g for g, _ in found),
        tuple(s for _, s in found),
        message,
    )
