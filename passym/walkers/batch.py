"""Compiled batch walking: many walkers × many starts × many steps in one numba call.

The physics is that of :func:`passym.walkers.gait.take_step`: the same compiled step rule
(:func:`passym.walkers.stepper.step_to_heelstrike`) and impact
(:func:`~passym.walkers.contact.impact`), integrated by the same compiled DOP853 with the
same arguments (``atol = rtol·1e-2``, event time tolerance
1e-12 s, at most 10⁶ steps per phase). Given the same ``rtol`` a batch walk reproduces
:func:`~passym.walkers.gait.walk` to rounding (tested to 1e-9).

Layout
------
``W`` walkers are packed by :func:`pack_walkers` into arrays indexed ``[walker, stance]``
with stance 0 = left, 1 = right: chain parameters ``P (W, 2, n_p)``, swing-chain particles
``parts (W, 2, n_parts, 4)`` (padded with zero-mass rows, which add exactly nothing to the
impact's momenta) and leg lengths ``legs (W, 2)`` = (left, right). Each of ``N`` starts
names its walker, its first stance and its post-impact chain state
``[θ1, θ2, θ̇1, θ̇2]`` (of the chain of that stance).

Targets (optional early stop): rows ``(stance, θ1, θ2, θ̇1, θ̇2)`` per walker; a walk stops
with :data:`REACHED` as soon as a post-impact state is within ``target_tol`` (max norm over
the four components) of a target row of the stance about to start. Used by the basin scan;
pass ``target_tol = 0`` for none.

Caching: the kernel has an explicit signature and takes ``chain_rhs`` and the two guards as
first-class function arguments (see :mod:`passym.numerics.dop853`); use :func:`run_batch`
from Python. Parallel over starts (``prange``); ``numba.set_num_threads`` controls it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numba
import numpy as np
from numba import njit, prange, types

from ..chains.simulate import chain_rhs
from ..chains.two_link import two_link_rhs
from ..numerics import GUARD_TYPE, RHS_TYPE
from .contact import foot_ahead, guard_heelstrike, guard_midstance, impact
from .gait import RTOL, Phase, phase
from .model import LEFT, RIGHT, Walker
from .stepper import FALL_CODES, FALL_REASONS, OK, guard_emerge, step_to_heelstrike

__all__ = [
    "FALL_CODES",
    "FALL_REASONS",
    "OK",
    "REACHED",
    "BatchResult",
    "batch_walk",
    "batch_walk_serial",
    "pack_walkers",
    "run_batch",
]

REACHED = 6  # not a fall: the walk stopped on a target state before this step
NOT_RUN = -1  # the walk had already ended

_F8 = types.float64
_I8 = types.int64
_A1 = types.float64[::1]
_A2 = types.float64[:, ::1]
_A3 = types.float64[:, :, ::1]
_A4 = types.float64[:, :, :, ::1]
_I1 = types.int64[::1]
_I2 = types.int64[:, ::1]

#: (code (N, K), time (N, K), length (N, K), y_next (N, K, 4), n_done (N,))
_BATCH_SIG = types.Tuple((_I2, _A2, _A2, _A3, _I1))(
    RHS_TYPE,
    GUARD_TYPE,
    GUARD_TYPE,
    GUARD_TYPE,  # chain_rhs, mid-stance, heel-strike, emerge
    _A3,
    _A4,
    _A2,  # P (W, 2, n_p), parts (W, 2, n_parts, 4), legs (W, 2)
    _I1,
    _I1,
    _A2,  # walker (N,), stance (N,), y0 (N, 4)
    _I8,
    _F8,
    _F8,  # n_steps K, t_max, rtol
    _A3,
    _F8,  # targets (W, T, 5), target_tol
)


@njit(cache=True)
def _near_target(targets, stance, y, tol):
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
def _walk_one(
    rhs,
    g_mid,
    g_heel,
    g_emerge,
    P,
    parts,
    legs,
    i,
    w,
    side,
    y0,
    n_steps,
    t_max,
    rtol,
    targets,
    target_tol,
    code,
    time,
    length,
    y_next,
    n_done,
):
    """Walk start ``i`` (walker ``w``, first stance ``side``), writing row ``i`` of the outputs."""
    y = y0.copy()
    for k in range(n_steps):
        if target_tol > 0.0 and k > 0 and _near_target(targets[w], side, y, target_tol):
            code[i, k] = REACHED
            return
        p = P[w, side]
        c, t, y_pre = step_to_heelstrike(rhs, g_mid, g_heel, g_emerge, p, y, t_max, rtol)
        code[i, k] = c
        time[i, k] = t
        if c != OK:
            return
        length[i, k] = foot_ahead(y_pre, p)
        nxt = 1 - side
        y = impact(y_pre, parts[w, side], parts[w, nxt], legs[w, side], legs[w, nxt])
        for j in range(4):
            y_next[i, k, j] = y[j]
        n_done[i] = k + 1
        side = nxt


@njit(cache=True)
def _outputs(N, K):
    return (
        np.full((N, K), NOT_RUN, dtype=np.int64),
        np.full((N, K), np.nan),
        np.full((N, K), np.nan),
        np.full((N, K, 4), np.nan),
        np.zeros(N, dtype=np.int64),
    )


@njit(_BATCH_SIG, cache=True, parallel=True)
def batch_walk(
    rhs,
    g_mid,
    g_heel,
    g_emerge,
    P,
    parts,
    legs,
    walker,
    stance,
    y0,
    n_steps,
    t_max,
    rtol,
    targets,
    target_tol,
):
    """Walk every start for up to ``n_steps`` steps (see the module docstring), in parallel.

    Returns
    -------
    code : int64 (N, K)
        :data:`OK` for a completed step, a fall code (:data:`FALL_CODES`) for the step that
        fell, :data:`REACHED` for the step that was not taken because a target was reached,
        :data:`NOT_RUN` after the end of a walk.
    time : float64 (N, K)
        Step time (s; for a fall, the time the step ended).
    length : float64 (N, K)
        Step length (m) along the slope, NaN for a fall.
    y_next : float64 (N, K, 4)
        Post-impact chain state of the next stance after the step (NaN for a fall).
    n_done : int64 (N,)
        Completed steps.
    """
    code, time, length, y_next, n_done = _outputs(y0.shape[0], n_steps)
    for i in prange(y0.shape[0]):
        _walk_one(
            rhs,
            g_mid,
            g_heel,
            g_emerge,
            P,
            parts,
            legs,
            i,
            walker[i],
            stance[i],
            y0[i],
            n_steps,
            t_max,
            rtol,
            targets,
            target_tol,
            code,
            time,
            length,
            y_next,
            n_done,
        )
    return code, time, length, y_next, n_done


@njit(_BATCH_SIG, cache=True)
def batch_walk_serial(
    rhs,
    g_mid,
    g_heel,
    g_emerge,
    P,
    parts,
    legs,
    walker,
    stance,
    y0,
    n_steps,
    t_max,
    rtol,
    targets,
    target_tol,
):
    """:func:`batch_walk` on one thread (no thread-pool start-up: for a few starts)."""
    code, time, length, y_next, n_done = _outputs(y0.shape[0], n_steps)
    for i in range(y0.shape[0]):
        _walk_one(
            rhs,
            g_mid,
            g_heel,
            g_emerge,
            P,
            parts,
            legs,
            i,
            walker[i],
            stance[i],
            y0[i],
            n_steps,
            t_max,
            rtol,
            targets,
            target_tol,
            code,
            time,
            length,
            y_next,
            n_done,
        )
    return code, time, length, y_next, n_done


# =========================================================================================
# Python side
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Packed:
    """Walkers packed for :func:`batch_walk`."""

    P: np.ndarray
    parts: np.ndarray
    legs: np.ndarray
    phases: tuple[dict[str, Phase], ...]

    @cached_property
    def lane_table(self) -> np.ndarray:
        """(W, 2, 8) coefficients for the lanes kernel (:func:`passym.walkers.lanes.lane_table`)."""
        from .lanes import lane_table

        return lane_table(self.P)


def pack_walkers(walkers) -> Packed:
    """Pack a walker or a sequence of walkers (see the module docstring for the layout)."""
    if isinstance(walkers, Walker):
        walkers = [walkers]
    phs = [{LEFT: phase(w, LEFT), RIGHT: phase(w, RIGHT)} for w in walkers]
    n_p = max(ph[s].p.size for ph in phs for s in (LEFT, RIGHT))
    n_parts = max(ph[s].parts.shape[0] for ph in phs for s in (LEFT, RIGHT))
    W = len(phs)
    P = np.zeros((W, 2, n_p))
    parts = np.zeros((W, 2, n_parts, 4))
    legs = np.zeros((W, 2))
    for i, ph in enumerate(phs):
        for j, s in enumerate((LEFT, RIGHT)):
            if ph[s].p.size != n_p:
                raise ValueError("all walkers must have chain parameters of the same size")
            P[i, j] = ph[s].p
            m = ph[s].parts.shape[0]
            parts[i, j, :m] = ph[s].parts
            parts[i, j, m:, 0] = 1.0  # zero-mass padding rows (on the swing link)
        legs[i] = walkers[i].left.length, walkers[i].right.length
    return Packed(P, parts, legs, tuple(phs))


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Outcome of :func:`run_batch`; arrays as returned by :func:`batch_walk`.

    ``stance`` (N, K) is the stance of each step (0 left, 1 right, -1 not taken).
    """

    code: np.ndarray
    time: np.ndarray
    length: np.ndarray
    y_next: np.ndarray
    n_done: np.ndarray
    stance: np.ndarray
    t_max: float

    @property
    def fell(self) -> np.ndarray:
        """(N,) True where the walk ended in a fall."""
        last = self.code[
            np.arange(self.code.shape[0]), np.minimum(self.n_done, self.code.shape[1] - 1)
        ]
        return (self.n_done < self.code.shape[1]) & np.isin(last, FALL_CODES)

    @property
    def fall_code(self) -> np.ndarray:
        """(N,) fall code of the last step (0 when the walk did not fall)."""
        last = self.code[
            np.arange(self.code.shape[0]), np.minimum(self.n_done, self.code.shape[1] - 1)
        ]
        return np.where(self.fell, last, 0)

    @property
    def reached(self) -> np.ndarray:
        """(N,) True where the walk stopped on a target."""
        return np.any(self.code == REACHED, axis=1)

    def fall_reason(self, i: int) -> str:
        c = int(self.fall_code[i])
        return FALL_REASONS[c].format(t_max=self.t_max) if c else ""

    def final_state(self) -> np.ndarray:
        """(N, 4) last post-impact state reached (NaN where no step completed)."""
        idx = np.maximum(self.n_done - 1, 0)
        out = self.y_next[np.arange(self.code.shape[0]), idx].copy()
        out[self.n_done == 0] = np.nan
        return out


def _side_code(s) -> int:
    if s in (0, 1):
        return int(s)
    if s == LEFT:
        return 0
    if s == RIGHT:
        return 1
    raise ValueError(f"stance must be 'left' or 'right', got {s!r}")


def run_batch(
    walkers,
    y0,
    *,
    stance=LEFT,
    walker_index=None,
    steps: int = 10,
    t_max: float = 5.0,
    rtol: float = RTOL,
    targets=None,
    target_tol: float = 0.0,
    parallel: bool | None = None,
    kernel: str = "auto",
    lanes: int | None = None,
) -> BatchResult:
    """Walk starts ``y0`` (N, 4) of ``walkers`` (a walker, a list, or a :class:`Packed`).

    ``stance``: one side for all starts or one per start (``"left"``/``"right"`` or 0/1);
    ``walker_index`` (N,) picks each start's walker (default 0); ``targets`` (W, T, 5) rows
    ``(stance 0/1, θ1, θ2, θ̇1, θ̇2)`` for the early stop (see the module docstring).

    ``kernel``: ``"scalar"`` (:func:`batch_walk`, one walker per thread at a time),
    ``"lanes"`` (:func:`passym.walkers.lanes.lanes_walk`, ``lanes`` walkers side by side,
    default :data:`~passym.walkers.lanes.DEFAULT_LANES`) or ``"auto"`` (lanes for four or
    more starts of passive two-link walkers, else scalar). Both give the same walks to
    rounding. ``parallel`` (default: 16 or more starts) uses every numba thread.
    """
    pk = walkers if isinstance(walkers, Packed) else pack_walkers(walkers)
    y0 = np.ascontiguousarray(np.atleast_2d(np.asarray(y0, dtype=np.float64)))
    if y0.ndim != 2 or y0.shape[1] != 4:
        raise ValueError(f"y0 must have shape (N, 4), got {y0.shape}")
    N = y0.shape[0]
    if isinstance(stance, (str, int, np.integer)):
        st = np.full(N, _side_code(stance), dtype=np.int64)
    else:
        st = np.ascontiguousarray([_side_code(s) for s in stance], dtype=np.int64)
    wi = (
        np.zeros(N, dtype=np.int64)
        if walker_index is None
        else np.ascontiguousarray(walker_index, dtype=np.int64)
    )
    if st.shape != (N,) or wi.shape != (N,):
        raise ValueError("stance and walker_index need one entry per start")
    from .lanes import DEFAULT_LANES, lanes_supported, lanes_walk

    W = pk.P.shape[0]
    if N and (wi.min() < 0 or wi.max() >= W):
        raise ValueError("walker_index out of range")
    tg = np.zeros((W, 0, 5)) if targets is None else np.ascontiguousarray(targets, dtype=np.float64)
    if tg.ndim != 3 or tg.shape[0] != W or tg.shape[2] != 5:
        raise ValueError("targets must have shape (W, T, 5)")
    if kernel not in ("auto", "scalar", "lanes"):
        raise ValueError(f"kernel must be 'auto', 'scalar' or 'lanes', got {kernel!r}")
    passive2 = lanes_supported(pk.P)
    if kernel == "lanes" and not passive2:
        raise ValueError("the lanes kernel needs passive two-link walkers")
    par = parallel if parallel is not None else N >= 16
    rhs = two_link_rhs if passive2 else chain_rhs
    if kernel == "lanes" or (kernel == "auto" and passive2 and N >= 4):
        n_lanes = DEFAULT_LANES if lanes is None else int(lanes)
        if n_lanes < 1:
            raise ValueError("lanes must be at least 1")
        code, time, length, y_next, n_done = lanes_walk(
            rhs,
            guard_midstance,
            guard_heelstrike,
            guard_emerge,
            pk.P,
            pk.lane_table,
            pk.parts,
            pk.legs,
            wi,
            st,
            y0,
            int(steps),
            float(t_max),
            float(rtol),
            tg,
            float(target_tol),
            n_lanes,
            numba.get_num_threads() if par else 1,
        )
        return _result(code, time, length, y_next, n_done, st, t_max)
    kern = batch_walk if par else batch_walk_serial
    code, time, length, y_next, n_done = kern(
        rhs,
        guard_midstance,
        guard_heelstrike,
        guard_emerge,
        pk.P,
        pk.parts,
        pk.legs,
        wi,
        st,
        y0,
        int(steps),
        float(t_max),
        float(rtol),
        tg,
        float(target_tol),
    )
    return _result(code, time, length, y_next, n_done, st, t_max)


def _result(code, time, length, y_next, n_done, st, t_max) -> BatchResult:
    k = np.arange(code.shape[1])
    stance_arr = np.where(code == NOT_RUN, -1, (st[:, None] + k[None, :]) % 2)
    stance_arr = np.where(code == REACHED, -1, stance_arr)
    return BatchResult(code, time, length, y_next, n_done, stance_arr, float(t_max))
