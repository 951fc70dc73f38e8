"""BASE's gait as the candidates see it, re-found by the batched stride Newton."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ...core.results import Result
from .. import cycle as cyc
from ..batch import COMPILED, pack_walkers, route_of
from ..model import LEFT, RIGHT, Walker
from ..space import walker_parts
from ..stride_newton import (
    SectionGeometry,
    stride_angles,
    stride_newton,
    walk_steps,
)

__all__ = [
    "STEP_TIME_LIMIT",
    "Reference",
    "per_side_mean_arrays",
    "per_side_means",
    "reference_gait",
]

FloatArray = NDArray[np.float64]
STEP_TIME_LIMIT = 4.0  #: candidates' step-time limit, in BASE's step times


@dataclass(frozen=True, eq=False, repr=False)
class Reference(Result):
    """BASE's gait as the candidates see it (computed by the same batch code).

    Attributes
    ----------
    x : numpy.ndarray, shape (3,)
        Stride fixed point, left stance: φ_st (rad), φ̇_st, φ̇_sw (rad/s).
    length : dict of str to float
        Landing side to the cycle's step length (m); a ``"left"`` step lands the left foot.
    time : dict of str to float
        Landing side to the cycle's step time (s).
    angles : numpy.ndarray, shape (2, SAMPLES, 2)
        Walker angles φ_st, φ_sw (rad) of each of the stride's two steps, sampled at
        ``SAMPLES`` points of the step's own duration.
    angle_scale : float
        Peak-to-peak stance angle over the stride (rad).
    walk_length : dict of str to float
        Landing side to the mean step length of the ten steps (m).
    walk_time : dict of str to float
        Landing side to the mean step time of the ten steps (s).
    stable : bool
        Whether the stride's Floquet multipliers are all inside the unit circle.
    max_multiplier : float
        Largest stride multiplier modulus.
    t_max : float
        Step-time limit of the candidates (s).
    note : str
        Which gait this is and what the gait search found.
    route : str
        Which code walks BASE and the candidates (:func:`passym.walkers.batch.route_of`:
        ``"compiled"``, or ``"compiled: round feet"``).
    """

    x: FloatArray
    length: dict[str, float]
    time: dict[str, float]
    angles: FloatArray
    angle_scale: float
    walk_length: dict[str, float]
    walk_time: dict[str, float]
    stable: bool
    max_multiplier: float
    t_max: float
    note: str
    route: str = COMPILED

    @override
    def to_dict(self) -> dict[str, Any]:
        """The fields except the sampled ``angles``, SI."""
        return {
            "x": self.x.tolist(),
            "length": self.length,
            "time": self.time,
            "walk_length": self.walk_length,
            "walk_time": self.walk_time,
            "stable": self.stable,
            "max_multiplier": self.max_multiplier,
            "angle_scale": self.angle_scale,
            "t_max": self.t_max,
            "note": self.note,
            "route": self.route,
        }


_REF_CACHE: dict[str, Reference] = {}


def _key(base: Walker, t_max: float) -> str:
    return json.dumps([walker_parts(base), t_max], sort_keys=True)


def reference_gait(base: Walker, t_max: float | None = None) -> Reference:
    """BASE's gait (stable first, see :func:`passym.walkers.cycle.find_cycles`), re-found by
    this module's stride Newton so that BASE compared with itself gives exactly 0.

    ``t_max`` (default 20 √(L/g)) caps the steps; the candidates' step-time limit is the
    smaller of it and ``STEP_TIME_LIMIT`` (4) of BASE's step times (``Reference.t_max``).

    Parameters
    ----------
    base : Walker
    t_max : float or None
        Step-time limit (s); default 20 √(L/g), L the mean leg length.

    Returns
    -------
    Reference
        BASE's gait (cached per process by BASE and ``t_max``).

    Raises
    ------
    ValueError
        If BASE has no gait, or its gait does not converge as a stride.
    """
    sec = cyc.section(base)
    t_max = float(t_max) if t_max is not None else 20.0 / float(sec.scale[1])
    key = _key(base, t_max)
    if key in _REF_CACHE:
        return _REF_CACHE[key]
    found = cyc.find_cycles(base)
    if not found.cycles:
        raise ValueError(
            f"base walker {base.name or ''}: {found.message}; the search compares "
            "candidates with the base walker's gait".replace("  ", " ")
        )
    c = found.cycles[0]
    t_max = min(t_max, STEP_TIME_LIMIT * max(c.step_times))  # the candidates' limit
    pk = pack_walkers([base])
    geo = SectionGeometry.of([base])
    wi = np.array([0])
    nr = stride_newton(pk, geo, wi, c.x[None], t_max)
    if not nr.converged[0]:
        raise ValueError(f"base walker: its gait does not converge as a stride ({nr.message[0]})")
    wk = walk_steps(pk, geo, wi, nr.x[:1], t_max)
    ang = stride_angles(pk, geo, 0, nr.x[0], nr.y_mid[0], nr.time[0])
    mult = cyc.floquet(nr.jac[0])
    lengths, times = per_side_means(wk.length[0], wk.time[0], int(wk.n_done[0]))
    ref = Reference(
        nr.x[0].copy(),
        {LEFT: float(nr.length[0, 1]), RIGHT: float(nr.length[0, 0])},
        {LEFT: float(nr.time[0, 1]), RIGHT: float(nr.time[0, 0])},
        ang,
        float(np.ptp(ang[:, :, 0])),
        lengths,
        times,
        bool(np.all(np.abs(mult) < 1)),
        float(np.max(np.abs(mult))),
        t_max,
        f"base gait: {'stable' if c.stable else 'unstable'} period-{c.period} gait "
        f"({found.message})",
        route_of(base),
    )
    _REF_CACHE[key] = ref
    return ref


def per_side_means(
    length: np.ndarray, time_: np.ndarray, n: int
) -> tuple[dict[str, float], dict[str, float]]:
    """Mean step length and time per landing side of the first ``n`` steps.

    Parameters
    ----------
    length, time_ : numpy.ndarray, shape (steps,)
        Step lengths (m) and times (s) of a walk from the left stance: step k lands the
        right foot when k is even.
    n : int
        Steps taken.

    Returns
    -------
    tuple of (dict of str to float, dict of str to float)
        Side to mean length and to mean time (NaN for a side with no step);
        :func:`per_side_mean_arrays` of the one walk.
    """
    ml, mt = per_side_mean_arrays(length[None], time_[None], np.array([n]))
    return {s: float(v[0]) for s, v in ml.items()}, {s: float(v[0]) for s, v in mt.items()}


def per_side_mean_arrays(
    length: np.ndarray, time_: np.ndarray, n: np.ndarray
) -> tuple[dict[str, FloatArray], dict[str, FloatArray]]:
    """:func:`per_side_means` of many walks at once.

    Parameters
    ----------
    length, time_ : numpy.ndarray, shape (W, steps)
        Step lengths (m) and times (s) of walks from the left stance (step k lands the
        right foot when k is even).
    n : numpy.ndarray of int, shape (W,)
        Steps each walk took.

    Returns
    -------
    tuple of (dict of str to numpy.ndarray, dict of str to numpy.ndarray)
        Side to the walks' mean lengths and to their mean times, shape (W,) (NaN for a side
        with no step).
    """
    out_l: dict[str, FloatArray] = {}
    out_t: dict[str, FloatArray] = {}
    for side, par in ((RIGHT, 0), (LEFT, 1)):
        k = np.arange(par, length.shape[1], 2)  # this side's steps
        take = k[None, :] < np.asarray(n)[:, None]
        count = take.sum(axis=1)
        for out, v in ((out_l, length), (out_t, time_)):
            # a contiguous row per walk, zeros after its last step: NumPy's sum of each row
            # adds the same floats in the same order as np.mean of the steps alone
            tot = np.where(take, v[:, k], 0.0).sum(axis=1)
            out[side] = np.where(count > 0, tot / np.maximum(count, 1), np.nan)
    return out_l, out_t
