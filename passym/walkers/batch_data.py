"""What the walker batches take and give: packed walkers, their results, and the scalar route.

:func:`passym.walkers.batch.run_batch` packs walkers (:func:`pack_walkers`, :class:`Packed`)
for the compiled kernels of :mod:`passym.walkers.batch` and returns a :class:`BatchResult`;
round-footed walkers by the rolling kernel (:mod:`passym.walkers.rolling_kernel`);
:func:`scalar_walks` walks any of them with the kernels' step rule through
:func:`passym.walkers.gait.take_step`, the reference route (:func:`route_of` says which
code :func:`~passym.walkers.batch.run_batch` takes). Array layouts and codes as in
:mod:`passym.walkers.batch` and :mod:`passym.walkers.batch_core`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .batch_core import (
    NOT_RUN,
    REACHED,
    fell_mask,
    last_codes,
    near_target,
    new_outputs,
)
from .gait import Phase, phase, take_step
from .model import LEFT, RIGHT, Walker, stack_particles
from .stepper import FALL_CODES, FALL_REASONS, OK

__all__ = [
    "COMPILED",
    "COMPILED_ROUND_FEET",
    "SCALAR_ROUND_FEET",
    "BatchResult",
    "Packed",
    "batch_result",
    "pack_walkers",
    "route_of",
    "scalar_walks",
]

#: :attr:`BatchResult.route` of walks by the compiled kernels (point feet)
COMPILED = "compiled"
#: :attr:`BatchResult.route` of walks by the scalar stepping path (:func:`scalar_walks`)
SCALAR_ROUND_FEET = "scalar: round feet"
#: :attr:`BatchResult.route` of round-footed walks by the compiled rolling kernel
#: (:mod:`passym.walkers.rolling_kernel`)
COMPILED_ROUND_FEET = "compiled: round feet"


@dataclass(frozen=True, eq=False)
class Packed:
    """Walkers packed for :func:`batch_walk`.

    Attributes
    ----------
    P : numpy.ndarray, shape (W, 2, n_p)
        Chain parameters of each (walker, stance), stance 0 = left, 1 = right: the
        swing-phase chain's packed parameters followed by ``[L_stance, L_swing, sin γ,
        cos γ]`` (leg lengths in m), as :attr:`passym.walkers.gait.Phase.p`.
    parts : numpy.ndarray, shape (W, 2, n_parts, 4)
        Swing-chain particles of each (walker, stance), rows ``(link, along, across,
        mass)`` (m, kg), padded with zero-mass rows to the largest count.
    legs : numpy.ndarray, shape (W, 2)
        Leg lengths (m), left and right.
    phases : tuple of dict of str to passym.walkers.gait.Phase
        Per walker, the :class:`~passym.walkers.gait.Phase` of each stance (``"left"``,
        ``"right"``) the arrays were packed from.
    """

    P: NDArray[np.float64]
    parts: NDArray[np.float64]
    legs: NDArray[np.float64]
    phases: tuple[dict[str, Phase], ...]

    @cached_property
    def lane_table(self) -> NDArray[np.float64]:
        """(W, 2, 8) coefficients for the lanes kernel (:func:`passym.walkers.lanes.lane_table`).

        Returns
        -------
        numpy.ndarray, shape (W, 2, 8)
            :func:`passym.chains.two_link.lane_coefficients` of each (walker, stance),
            computed once per pack.
        """
        from .lanes import lane_table

        return lane_table(self.P)

    @property
    def rolling(self) -> bool:
        """Whether a packed walker has a round foot (the compiled kernels do not walk it).

        Returns
        -------
        bool
            True when some phase is a rolling chain (:attr:`passym.walkers.gait.Phase.rolling`).
        """
        return any(ph[s].rolling for ph in self.phases for s in ph)

    @cached_property
    def passive_two_link(self) -> bool:
        """Whether every packed chain is a passive two-link chain (computed once per pack).

        Returns
        -------
        bool
            True when the lanes kernel and the specialised two-link RHS apply
            (:func:`passym.walkers.lanes.lanes_supported`).
        """
        from .lanes import lanes_supported

        return lanes_supported(self.P)


def pack_walkers(walkers: Walker | Sequence[Walker]) -> Packed:
    """Pack a walker or a sequence of walkers (see the module docstring for the layout).

    Parameters
    ----------
    walkers : passym.walkers.model.Walker or sequence of Walker
        The walkers; their chains must have parameter arrays of one size.

    Returns
    -------
    Packed
        The walkers' arrays, walker ``i`` at index ``i`` of the first axis.

    Raises
    ------
    ValueError
        If the walkers' chain parameters differ in size.
    """
    if isinstance(walkers, Walker):
        walkers = [walkers]
    phs = [{LEFT: phase(w, LEFT), RIGHT: phase(w, RIGHT)} for w in walkers]
    n_p = max(ph[s].p.size for ph in phs for s in (LEFT, RIGHT))
    n_parts = max(ph[s].parts.shape[0] for ph in phs for s in (LEFT, RIGHT))
    W = len(phs)
    if any(ph[s].p.size != n_p for ph in phs for s in (LEFT, RIGHT)):
        raise ValueError("all walkers must have chain parameters of the same size")
    P = np.array([[ph[s].p for s in (LEFT, RIGHT)] for ph in phs]).reshape(W, 2, n_p)
    legs = np.array([(w.left.length, w.right.length) for w in walkers], dtype=float).reshape(W, 2)
    parts = stack_particles([ph[s].parts for ph in phs for s in (LEFT, RIGHT)]).reshape(
        W, 2, n_parts, 4
    )
    return Packed(P, parts, legs, tuple(phs))


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Outcome of :func:`run_batch`; arrays as returned by :func:`batch_walk`.

    ``stance`` (N, K) is the stance of each step (0 left, 1 right, -1 not taken).

    Attributes
    ----------
    code : numpy.ndarray of int64, shape (N, K)
        Step outcome codes: :data:`OK`, a fall code (:data:`FALL_CODES`), :data:`REACHED`,
        or -1 after the end of a walk.
    time : numpy.ndarray, shape (N, K)
        Step times (s; for a fall, the time the step ended).
    length : numpy.ndarray, shape (N, K)
        Step lengths (m) along the slope, NaN for a fall.
    y_next : numpy.ndarray, shape (N, K, 4)
        Post-impact chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the next stance after each step
        (rad, rad/s; NaN for a fall).
    n_done : numpy.ndarray of int64, shape (N,)
        Completed steps per walk.
    stance : numpy.ndarray of int64, shape (N, K)
        Stance of each step (0 left, 1 right, -1 not taken).
    t_max : float
        Longest step the walks allowed (s), for the fall reasons.
    route : str
        Which code walked: :data:`COMPILED` (the batch or lanes kernel) or
        :data:`COMPILED_ROUND_FEET` (the rolling kernel, walkers with round feet) or
        :data:`SCALAR_ROUND_FEET` (:func:`scalar_walks`).
    """

    code: NDArray[np.int64]
    time: NDArray[np.float64]
    length: NDArray[np.float64]
    y_next: NDArray[np.float64]
    n_done: NDArray[np.int64]
    stance: NDArray[np.int64]
    t_max: float
    route: str = COMPILED

    @property
    def fell(self) -> NDArray[np.bool_]:
        """(N,) True where the walk ended in a fall.

        Returns
        -------
        numpy.ndarray of bool, shape (N,)
            True where the last step taken has a fall code.
        """
        return fell_mask(self.code, self.n_done, FALL_CODES)

    @property
    def fall_code(self) -> NDArray[np.int64]:
        """(N,) fall code of the last step (0 when the walk did not fall).

        Returns
        -------
        numpy.ndarray of int64, shape (N,)
            A code of :data:`FALL_CODES` where the walk fell, else 0.
        """
        return np.where(self.fell, last_codes(self.code, self.n_done), 0)

    @property
    def reached(self) -> NDArray[np.bool_]:
        """(N,) True where the walk stopped on a target. True where a step is marked
        :data:`REACHED`."""
        return np.any(self.code == REACHED, axis=1)  # type: ignore[no-any-return]  # numpy types == of arrays as Any

    def fall_reason(self, i: int) -> str:
        """Why walk ``i`` fell, in words.

        Parameters
        ----------
        i : int
            Index of the start (row of the arrays).

        Returns
        -------
        str
            The :data:`FALL_REASONS` text of its fall code, or ``""`` if it did not fall.
        """
        c = int(self.fall_code[i])
        return FALL_REASONS[c].format(t_max=self.t_max) if c else ""

    def fall_reasons(self) -> list[str]:
        """:meth:`fall_reason` of every walk (the fall codes found once).

        Returns
        -------
        list of str
            One text per walk, ``""`` where it did not fall.
        """
        return [
            FALL_REASONS[c].format(t_max=self.t_max) if c else "" for c in self.fall_code.tolist()
        ]

    def final_state(self) -> NDArray[np.float64]:
        """(N, 4) last post-impact state reached (NaN where no step completed).

        Returns
        -------
        numpy.ndarray, shape (N, 4)
            Chain state ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s) after each walk's last completed
            step, of the chain of the stance that step started.
        """
        idx = np.maximum(self.n_done - 1, 0)
        out = self.y_next[np.arange(self.code.shape[0]), idx].copy()
        out[self.n_done == 0] = np.nan
        return out


def route_of(walker: Walker) -> str:
    """Which code :func:`run_batch` walks ``walker`` with.

    Parameters
    ----------
    walker : passym.walkers.model.Walker
        A compass walker.

    Returns
    -------
    str
        :data:`COMPILED_ROUND_FEET` for round feet, else :data:`COMPILED`.
    """
    return COMPILED_ROUND_FEET if walker.round_feet else COMPILED


def scalar_walks(
    pk: Packed,
    y0: NDArray[np.float64],
    st: NDArray[np.int64],
    wi: NDArray[np.int64],
    steps: int,
    t_max: float,
    rtol: float,
    targets: NDArray[np.float64],
    target_tol: float,
) -> BatchResult:
    """:func:`run_batch`'s walks by :func:`passym.walkers.gait.take_step`, one start at a time.

    The rule of the compiled kernels step for step (targets checked before every step but
    the first, a fall ends the walk): the reference route the kernels are tested against.

    Parameters
    ----------
    pk : Packed
        The walkers (their :attr:`Packed.phases` are walked).
    y0 : numpy.ndarray, shape (N, 4)
        Starts (rad, rad/s), as :func:`run_batch`'s.
    st, wi : numpy.ndarray of int64, shape (N,)
        First stance (0 left, 1 right) and walker of each start.
    steps : int
        Steps per walk at most.
    t_max : float
        Longest step (s).
    rtol : float
        Relative tolerance of the integrator.
    targets : numpy.ndarray, shape (W, T, 5)
        Early-stop rows (see the module docstring).
    target_tol : float
        Max-norm distance to a target row that stops a walk (0: none).

    Returns
    -------
    BatchResult
        As the kernels fill it, with ``route`` = :data:`SCALAR_ROUND_FEET`.
    """
    code, time, length, y_next, n_done = new_outputs(y0.shape[0], steps)
    codes = {FALL_REASONS[c].format(t_max=t_max): c for c in FALL_CODES}
    sides = (LEFT, RIGHT)
    for i in range(y0.shape[0]):
        y, side, ph = y0[i], int(st[i]), pk.phases[int(wi[i])]
        for k in range(steps):
            if target_tol > 0.0 and k > 0 and near_target(targets[wi[i]], side, y, target_tol):
                code[i, k] = REACHED
                break
            s = take_step(ph[sides[side]], ph[sides[1 - side]], y, t_max=t_max, rtol=rtol)
            code[i, k], time[i, k] = (codes[s.fall_reason] if s.fell else OK), s.time
            if s.fell or s.y_next is None:
                break
            length[i, k], y_next[i, k] = s.length, s.y_next
            n_done[i] = k + 1
            y, side = s.y_next, 1 - side
    r = batch_result(code, time, length, y_next, n_done, st, t_max)
    return dataclasses.replace(r, route=SCALAR_ROUND_FEET)


def batch_result(
    code: NDArray[np.int64],
    time: NDArray[np.float64],
    length: NDArray[np.float64],
    y_next: NDArray[np.float64],
    n_done: NDArray[np.int64],
    st: NDArray[np.int64],
    t_max: float,
) -> BatchResult:
    """:class:`BatchResult` of a kernel's outputs, with the stance of every step.

    Parameters
    ----------
    code, time, length, y_next, n_done : numpy.ndarray
        The kernel's outputs (:data:`passym.walkers.batch_core.OUTPUTS` layout).
    st : numpy.ndarray of int64, shape (N,)
        First stance of each start (0 left, 1 right).
    t_max : float
        Longest step (s).

    Returns
    -------
    BatchResult
        The result; stance −1 for steps not run or stopped at a target.
    """
    k = np.arange(code.shape[1])
    stance_arr = np.where(code == NOT_RUN, -1, (st[:, None] + k[None, :]) % 2)
    stance_arr = np.where(code == REACHED, -1, stance_arr)
    return BatchResult(code, time, length, y_next, n_done, stance_arr, float(t_max))
