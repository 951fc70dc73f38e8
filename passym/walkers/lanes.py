"""Walkers side by side in SIMD lanes: the batch kernel's vectorised variant.

One walker's step is a chain of dependent evaluations (12 stages per Runge–Kutta step, each
needing the previous), so a scalar kernel is bound by the latency of that chain. Here ``W``
walkers (lanes) advance together: every Runge–Kutta attempt, with its right-hand side
(:func:`passym.chains.two_link.two_link_accel`, branch-free ``sin``/``cos`` from
:mod:`passym.numerics.vecmath`) and error norm, is one vectorised loop over lanes
(:mod:`passym.walkers.lanes_rk`, AVX-512 blocks of eight lanes), while each lane keeps its
*own* time, step size, accept/reject decision, event scan and heel-strike rule
(:mod:`passym.walkers.lanes_chunk`). A lane whose walk ends takes the next start from the
queue, so the lanes stay full until the queue runs dry.

Same physics and same numerics as :mod:`passym.walkers.batch` (tested to 1e-9, measured to
~1e-13): scipy's DOP853 controller with ``atol = rtol·1e-2`` as in
:mod:`passym.numerics.dop853` step for step, the same event scan and Brent location on the
7th-order interpolant, the same step rule as :func:`passym.walkers.stepper.step_to_heelstrike`
(re-expressed as a per-lane state machine, because a lane cannot block in a loop), the same
impact (:func:`passym.walkers.contact.impact`). Only passive two-link walkers (every walker
passym builds) qualify; :func:`lanes_supported` says whether a pack does.

Kernels: ``lanes_walk(rhs, g_mid, g_heel, g_emerge, P, CT, parts, legs, walker, stance, y0,
n_steps, t_max, rtol, targets, target_tol, lanes, chunks)``: the arguments, layout and
outputs of :mod:`passym.walkers.batch` plus ``CT`` (:func:`lane_table` of ``P``), ``lanes``
(walkers advanced together per chunk) and ``chunks`` (contiguous blocks of starts walked in
parallel, one per thread is best); ``lanes_walk_serial`` walks one chunk on the calling
thread. Both are compiled from one body, each on first use (:func:`lanes_kernel`; the module
attributes ``lanes_walk`` and ``lanes_walk_serial`` are looked up through it). Use
:func:`passym.walkers.batch.run_batch` (``lanes=``) from Python.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import numpy.typing as npt
from numba import njit, prange

from ..chains.torques import passive_rows
from ..chains.two_link import lane_coefficients
from ..numerics import GUARD_TYPE, RHS_TYPE
from .batch_core import A2, A3, A4, F8, I1, I8, OUTPUTS, Outputs, new_outputs
from .lanes_chunk import lanes_chunk

__all__ = [
    "DEFAULT_LANES",
    "lane_table",
    "lanes_kernel",
    "lanes_supported",
]

#: lanes per thread: enough independent work to hide the latency of the vectorised RHS
#: (measured on the classic compass gait: 8 lanes 51 k, 16 lanes 85 k, 32 lanes 85 k steps/s)
DEFAULT_LANES = 16


def lanes_supported(P: npt.NDArray[np.float64]) -> bool:
    """Whether every packed chain of a walker pack is a passive two-link chain.

    Parameters
    ----------
    P : numpy.ndarray, shape (W, 2, n_p)
        Packed stance-chain parameters (:attr:`passym.walkers.batch.Packed.P`).

    Returns
    -------
    bool
        True when :func:`lanes_walk` can walk these walkers.
    """
    return bool(np.all(passive_rows(P, 2)))


def lane_table(P: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Per-lane coefficients of every packed chain.

    Parameters
    ----------
    P : numpy.ndarray, shape (W, 2, n_p)
        Packed stance-chain parameters.

    Returns
    -------
    numpy.ndarray, shape (W, 2, 8)
        :func:`passym.chains.two_link.lane_coefficients` of each (walker, stance).
    """
    return lane_coefficients(P)


#: (rhs, mid-stance, heel-strike and emerge guards, P, lane table, parts, legs, walker,
#:  stance, y0, n_steps, t_max, rtol, targets, target_tol, lanes, chunks)
#:  -> (code, time, length, y_next, n_done)
_LANES_SIG = OUTPUTS(
    RHS_TYPE,
    GUARD_TYPE,
    GUARD_TYPE,
    GUARD_TYPE,
    A3,
    A3,
    A4,
    A2,
    I1,
    I1,
    A2,
    I8,
    F8,
    F8,
    A3,
    F8,
    I8,
    I8,
)


def _lanes_kernel(parallel: bool) -> Any:
    """``lanes_walk`` (``parallel``: chunks of starts over threads) or ``lanes_walk_serial``
    (one chunk on the calling thread), compiled from one body as two distinct functions (own
    names and closure cells: numba caches each under its own entry)."""
    loop = prange if parallel else range

    def kernel(
        rhs: Any,
        g_mid: Any,
        g_heel: Any,
        g_emerge: Any,
        P: npt.NDArray[np.float64],
        CT: npt.NDArray[np.float64],
        parts: npt.NDArray[np.float64],
        legs: npt.NDArray[np.float64],
        walker: npt.NDArray[np.int64],
        stance: npt.NDArray[np.int64],
        y0: npt.NDArray[np.float64],
        n_steps: int,
        t_max: float,
        rtol: float,
        targets: npt.NDArray[np.float64],
        target_tol: float,
        lanes: int,
        chunks: int,
    ) -> Outputs:
        """Walk every start for up to ``n_steps`` steps on ``lanes`` lanes per chunk."""
        N = y0.shape[0]
        code, time, length, y_next, n_done = new_outputs(N, n_steps)
        n_chunks = max(1, min(chunks, N)) if parallel else 1
        for c in loop(n_chunks):
            first = c * N // n_chunks
            last = (c + 1) * N // n_chunks
            lanes_chunk(
                rhs, g_mid, g_heel, g_emerge, P, CT, parts, legs, walker, stance, y0, first,
                last, n_steps, t_max, rtol, targets, target_tol, code, time, length, y_next,
                n_done, lanes,
            )  # fmt: skip
        return code, time, length, y_next, n_done

    kernel.__name__ = kernel.__qualname__ = "lanes_walk" if parallel else "lanes_walk_serial"
    return njit(_LANES_SIG, cache=True, parallel=parallel)(kernel)


@functools.cache
def lanes_kernel(parallel: bool) -> Any:
    """``lanes_walk`` or ``lanes_walk_serial``, compiled (or loaded from numba's cache) on
    first use, not on import: a cold compile of the parallel variant (parfors) alone takes
    ~18 s of CPU, which a process that only walks on one thread (a Dask worker, a small
    batch) need not pay.

    Parameters
    ----------
    parallel : bool
        True: chunks of starts in parallel (one per thread is best); False: one chunk on
        the calling thread (small batches, Dask workers with one task per core).

    Returns
    -------
    numba.core.registry.CPUDispatcher
        The compiled kernel.
    """
    return _lanes_kernel(parallel)


def __getattr__(name: str) -> Any:
    # ``lanes_walk`` / ``lanes_walk_serial``: the kernels of :func:`lanes_kernel`, on first use
    if name in ("lanes_walk", "lanes_walk_serial"):
        return lanes_kernel(name == "lanes_walk")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
