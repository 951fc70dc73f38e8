"""Walking a walker from a start, and the start-state policy (where a walk begins when no
start is given).

The policy (:func:`default_start`): the walker's best gait found by
:func:`passym.walkers.cycle.find_cycles` (stable gaits first, then the longest step) on the
requested stance; if the search finds none, or fails, :data:`~passym.walkers.constants.
GENERIC_START`, its rates scaled by ``sqrt(g L0 / (g0 L))`` (``L0`` = 1 m, ``g0`` standard
gravity), the swing foot on the slope.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..chains.model import STANDARD_GRAVITY
from .constants import GENERIC_START, RTOL
from .gait import start_state
from .gait import walk as walk_from_state
from .model import LEFT, Walker
from .walk_result import Walk, WalkStart


def _cycle_start(walker: Walker, stance: str) -> WalkStart | str:
    """The start on the best gait found, or the search's message when it finds none."""
    from .cycle import find_cycles  # noqa: PLC0415 (a light walk needs no cycle search)

    search = find_cycles(walker, stance=stance)
    if not search.cycles:
        return str(search.message)
    c = search.cycles[0]
    kind = "stable" if c.stable else f"unstable (largest |multiplier| {c.max_multiplier:.3g})"
    note = (
        f"limit cycle: {kind} period-{c.period} gait from {c.stance} stance "
        f"(passym.walkers.cycle.find_cycles: {search.message})"
    )
    return WalkStart("limit cycle", note, stance, np.asarray(c.state, dtype=float))


def default_start(walker: Walker, stance: str = LEFT) -> WalkStart:
    """The start of a walk given none (the policy of the module docstring).

    Parameters
    ----------
    walker : Walker
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the first step.

    Returns
    -------
    WalkStart
        ``source`` ``"limit cycle"`` or ``"generic"``, with a note saying why.
    """
    try:
        got = _cycle_start(walker, stance)
        if isinstance(got, WalkStart):
            return got
        reason = got
    except ImportError:
        reason = "limit-cycle search not available"
    except Exception as exc:  # noqa: BLE001 - a failing search must not stop a simulation
        reason = f"limit-cycle search failed ({type(exc).__name__}: {exc})"
    L, g = walker.leg(stance).length, walker.gravity
    k = math.sqrt((g / STANDARD_GRAVITY) / L)
    phi, r_st, r_sw = GENERIC_START
    y = start_state(walker, stance, phi, r_st * k, r_sw * k)
    note = (
        f"generic start ({reason}): φ_st = {phi} rad, φ̇_st = {r_st * k:.4g} rad/s, "
        f"φ̇_sw = {r_sw * k:.4g} rad/s (rates scaled by sqrt(g L0 / (g0 L))), "
        "feet on the slope"
    )
    return WalkStart("generic", note, stance, y)


def walk(
    walker: Walker,
    start: WalkStart | ArrayLike | None = None,
    *,
    stance: str = LEFT,
    steps: int = 10,
    t_max: float = 5.0,
    rtol: float = RTOL,
) -> Walk:
    """Walk up to ``steps`` steps; by default from the walker's stable gait.

    Parameters
    ----------
    walker : Walker
    start : WalkStart or array_like of shape (4,), optional
        Where to start: a :class:`WalkStart`, or a post-impact chain state ``[θ1, θ2, θ̇1,
        θ̇2]`` of the ``stance`` chain (rad, rad/s; e.g. from
        :func:`passym.walkers.gait.start_state`); None: :func:`default_start`.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the first step (a :class:`WalkStart`
        brings its own).
    steps : int
        Number of steps to walk (fewer if the walker falls).
    t_max : float
        Longest step before it counts as a fall (s).
    rtol : float
        Relative tolerance of the integrator (absolute ``rtol · 1e-2``).

    Returns
    -------
    Walk
        The steps taken, how the walk ended, and its start.
    """
    if start is None:
        start = default_start(walker, stance)
    elif not isinstance(start, WalkStart):
        start = WalkStart("given", "given state", stance, np.asarray(start, dtype=float))
    w = walk_from_state(
        walker, start.state, stance=start.stance, steps=steps, t_max=t_max, rtol=rtol
    )
    return Walk(w.walker, w.steps, w.fell, w.fall_reason, w.start_stance, start, rtol)
