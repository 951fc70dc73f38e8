"""What the compiled walker kernels (:mod:`passym.walkers.batch`, :mod:`passym.walkers.lanes`)
share: the extra step codes, the target check and the output arrays."""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

REACHED = 6  # not a fall: the walk stopped on a target state before this step
NOT_RUN = -1  # the walk had already ended


@njit(cache=True)
def near_target(
    targets: NDArray[np.float64], stance: int, y: NDArray[np.float64], tol: float
) -> bool:
    """Whether ``y`` is within ``tol`` (max norm) of a row of ``targets`` for ``stance``.

    Parameters
    ----------
    targets : numpy.ndarray, shape (T, 5)
        One walker's target rows ``(stance, θ1, θ2, θ̇1, θ̇2)``.
    stance : int
        The stance about to start (0 left, 1 right).
    y : numpy.ndarray, shape (4,)
        A post-impact chain state (rad, rad/s).
    tol : float
        The distance that counts as reached.

    Returns
    -------
    bool
        True when a target row of ``stance`` is that close.
    """
    for r in range(targets.shape[0]):
        if int(targets[r, 0]) != stance:
            continue
        d = 0.0
        for i in range(4):
            d = max(d, abs(y[i] - targets[r, 1 + i]))
        if d <= tol:
            return True
    return False


@njit(cache=True)
def new_outputs(
    N: int, K: int
) -> tuple[
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.int64],
]:
    """Fresh outputs of a kernel for ``N`` walks of ``K`` steps.

    Parameters
    ----------
    N, K : int
        Walks and steps per walk.

    Returns
    -------
    tuple of numpy.ndarray
        ``(code, time, length, y_next, n_done)`` (layout: :mod:`passym.walkers.batch`)
        filled with :data:`NOT_RUN`, NaN, NaN, NaN and 0.
    """
    return (
        np.full((N, K), NOT_RUN, dtype=np.int64),
        np.full((N, K), np.nan),
        np.full((N, K), np.nan),
        np.full((N, K, 4), np.nan),
        np.zeros(N, dtype=np.int64),
    )
