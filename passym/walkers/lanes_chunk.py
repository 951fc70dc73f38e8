"""The per-lane state machine of the lanes kernel: ``W`` walkers walked side by side.

:func:`lanes_chunk` walks a contiguous block of starts on ``W`` lanes (what it computes,
arguments and outputs: :mod:`passym.walkers.lanes`). Each lane keeps its own time, step
size, accept/reject decision, event scan and heel-strike rule (the step rule of
:func:`passym.walkers.stepper.step_to_heelstrike`, re-expressed as a per-lane state machine
because a lane cannot block in a loop); between the scalar sections that settle the lanes,
one vectorised Runge–Kutta attempt (:func:`passym.walkers.lanes_rk.rk_step_lanes`) advances
every lane. A lane whose walk ends takes the next start from the queue, so the lanes stay
full until the queue runs dry.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from numba import njit

from ..numerics.dop853_kernel import (
    MAX_FACTOR,
    MIN_FACTOR,
    N_DENSE,
    N_PROBE,
    N_STAGES,
    SAFETY,
    all_finite,
    brent_on_interp,
    dense_eval,
    select_initial_step,
    sign,
)
from .batch_core import REACHED, near_target
from .contact import (
    foot_ahead,
    foot_height,
    foot_radii,
    guard_heelstrike,
    guard_midstance,
    hip_height,
    impact,
    lane_guard,
    midstance_margin,
    walker_geometry,
)
from .lanes_rk import (
    BLOCK,
    R_CL,
    R_ERR,
    R_FAC,
    R_GEO,
    R_GN,
    R_H,
    R_K,
    R_Y,
    R_YN,
    ROWS,
    lane_dense,
    rk_step_lanes,
)
from .stepper import (
    FAILED,
    HIP_HEELSTRIKE,
    HIP_MIDSTANCE,
    MAX_STEPS,
    NO_HEELSTRIKE,
    NO_MIDSTANCE,
    OK,
    T_TOL,
    foot_height_rate,
    guard_emerge,
)

__all__ = ["lanes_chunk"]

# integration phases of the step rule (which guard a lane is integrating to)
_MID, _EMERGE, _HEEL = 0, 1, 2
# what a lane must do before it can take part in the next vector step
_NONE = 0  # integrating
_LOAD = 1  # take the next start from the queue
_BEGIN = 2  # begin a step (target check)
_TOP = 3  # top of the step rule: mid-stance reached yet?
_AFTER_MID = 4  # scuffing (foot below the slope) or straight to the heel-strike phase
_START = 5  # start integrating phase ``phase[l]``
_EVENT = 6  # the phase's guard crossed zero at (t, y)
_ENDED = 7  # the phase ended without an event (status in ``status[l]``)
_OUTCOME = 8  # the step ended with code ``outcome[l]``


@njit(cache=True)
def _guard(ph: int, t: float, y: npt.NDArray[np.float64], p: npt.NDArray[np.float64]) -> float:
    """The guard of phase ``ph`` at ``(t, y)``: the guards the kernel is handed
    (:func:`~passym.walkers.contact.guard_midstance`, :func:`~passym.walkers.stepper.guard_emerge`,
    :func:`~passym.walkers.contact.guard_heelstrike`), called directly: through their
    addresses a call costs ~300 cycles more, and the scan makes ~30 per walker-step."""
    if ph == _MID:
        return guard_midstance(t, y, p)
    if ph == _EMERGE:
        return guard_emerge(t, y, p)
    return guard_heelstrike(t, y, p)


@njit(cache=True, error_model="numpy")
def _probe_guards(
    F: npt.NDArray[np.float64],
    y_old: npt.NDArray[np.float64],
    t: float,
    h: float,
    S: npt.NDArray[np.float64],
    b: int,
    j: int,
    out: npt.NDArray[np.float64],
) -> None:
    """The phase's guard at the ``N_PROBE`` interior samples ``t + h·q/(N_PROBE + 1)`` of a
    probe step (``q = 1 .. N_PROBE`` into ``out[q - 1]``), on the step's continuous extension
    ``F`` (:func:`~passym.numerics.dop853_kernel.dense_eval`'s arithmetic, the two angles
    only), all samples in one vectorised loop with :func:`~passym.walkers.contact.lane_guard`
    (the geometry and phase of the lane in column ``j`` of block ``b`` of ``S``)."""
    L1, L2, sg, cg = S[b, R_GEO, j], S[b, R_GEO + 1, j], S[b, R_GEO + 2, j], S[b, R_GEO + 3, j]
    r1, r2 = S[b, R_GEO + 4, j], S[b, R_GEO + 5, j]
    margin, phase = S[b, R_GEO + 6, j], S[b, R_GEO + 7, j]
    a0, a1, a2, a3, a4, a5, a6 = F[0, 0], F[1, 0], F[2, 0], F[3, 0], F[4, 0], F[5, 0], F[6, 0]
    b0, b1, b2, b3, b4, b5, b6 = F[0, 1], F[1, 1], F[2, 1], F[3, 1], F[4, 1], F[5, 1], F[6, 1]
    y0, y1 = y_old[0], y_old[1]
    n = N_PROBE + 1
    for q in range(N_PROBE):
        x = ((t + h * ((q + 1) / n)) - t) / h
        u = 1.0 - x
        th1 = ((((((a6 * x + a5) * u + a4) * x + a3) * u + a2) * x + a1) * u + a0) * x + y0
        th2 = ((((((b6 * x + b5) * u + b4) * x + b3) * u + b2) * x + b1) * u + b0) * x + y1
        out[q] = lane_guard(th1, th2, L1, L2, sg, cg, r1, r2, margin, phase)


@njit(cache=True)
def lanes_chunk(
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
    first: int,
    last: int,
    n_steps: int,
    t_max: float,
    rtol: float,
    targets: npt.NDArray[np.float64],
    target_tol: float,
    code: npt.NDArray[np.int64],
    time: npt.NDArray[np.float64],
    length: npt.NDArray[np.float64],
    y_next: npt.NDArray[np.float64],
    n_done: npt.NDArray[np.int64],
    W: int,
) -> None:
    """Walk starts ``first .. last-1`` on ``W`` lanes, writing their rows of the outputs.

    Parameters
    ----------
    rhs, g_mid, g_heel, g_emerge : RHS_TYPE, GUARD_TYPE
        The passive two-link RHS and the walker guards, by address (as the batch kernels
        take them; ``rhs`` starts each phase, Brent calls the guard); the scan calls the
        same guards directly, and the vector step, its dense output
        (:func:`~passym.walkers.lanes_rk.lane_dense`) and the probe samples compute the
        RHS and the guards themselves, so they must be
        :func:`~passym.chains.two_link.two_link_rhs` and the guards of
        :mod:`passym.walkers.contact` / :mod:`passym.walkers.stepper`.
    P, CT, parts, legs, walker, stance, y0 : numpy.ndarray
        The pack, its lane table and the starts, as :mod:`passym.walkers.lanes` describes.
    first, last : int
        The block of starts to walk.
    n_steps, t_max, rtol, targets, target_tol
        As :mod:`passym.walkers.batch`: steps per start, time limit per step (s), tolerance,
        target states and their tolerance.
    code, time, length, y_next, n_done : numpy.ndarray
        The outputs (:func:`passym.walkers.batch_core.new_outputs`), rows ``first .. last-1``
        written here.
    W : int
        Lanes (at most ``last - first`` are used).
    """
    atol = rtol * 1e-2
    W = max(1, min(W, last - first))  # no idle lanes for a short queue
    # vector state (structure of arrays: lanes last)
    # vector state: blocks of BLOCK lanes (lanes_rk's layout), lane l at [l // BLOCK, :, l % BLOCK]
    S = np.zeros(((W + BLOCK - 1) // BLOCK, ROWS, BLOCK))
    S[:, R_CL, :] = 1.0  # harmless coefficients for idle lanes (M = identity)
    S[:, R_CL + 3, :] = 1.0
    S[:, R_GEO, :] = 1.0  # harmless geometry for idle lanes
    S[:, R_GEO + 1, :] = 1.0
    # per-lane scalar state
    T = np.zeros(W)
    T0 = np.zeros(W)  # start of the current phase
    TN = np.zeros(W)
    H = np.zeros(W)  # proposed |h|
    GP = np.zeros(W)  # guard at the last accepted point
    SIDE = np.zeros(W, dtype=np.int64)  # last non-zero guard sign
    NST = np.zeros(W, dtype=np.int64)  # accepted steps in this phase
    REJ = np.zeros(W, dtype=np.bool_)
    ACT = np.zeros(W, dtype=np.bool_)
    PH = np.zeros(W, dtype=np.int64)
    JOB = np.zeros(W, dtype=np.int64)
    KSTEP = np.zeros(W, dtype=np.int64)
    LSIDE = np.zeros(W, dtype=np.int64)
    LW = np.zeros(W, dtype=np.int64)
    STATUS = np.zeros(W, dtype=np.int64)
    OUTC = np.zeros(W, dtype=np.int64)
    ENTRY = np.full(W, _LOAD, dtype=np.int64)
    # scalar scratch for one lane at a time
    yl = np.empty(4)
    GPR = np.empty(N_PROBE)  # guards at a probe step's interior samples
    ynl = np.empty(4)
    yb = np.empty(4)
    ys = np.empty(4)
    f1 = np.empty(4)
    Kl = np.empty((1, 4))
    Fl = np.empty((N_DENSE, 4))
    nxt_job = first

    while True:
        # ---- scalar section: settle every lane that is not mid-integration --------------
        n_active = 0
        for lane in range(W):
            bk, jl = lane // BLOCK, lane % BLOCK
            e = ENTRY[lane]
            while e != _NONE:
                if e == _LOAD:
                    if nxt_job >= last:
                        ACT[lane] = False
                        S[bk, R_H, jl] = 0.0
                        e = _NONE
                        continue
                    i = nxt_job
                    nxt_job += 1
                    JOB[lane], LW[lane], LSIDE[lane], KSTEP[lane] = i, walker[i], stance[i], 0
                    for c in range(4):
                        S[bk, R_Y + c, jl] = y0[i, c]
                    e = _BEGIN
                elif e == _BEGIN:
                    i, w, side, k = JOB[lane], LW[lane], LSIDE[lane], KSTEP[lane]
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    if target_tol > 0.0 and k > 0 and near_target(targets[w], side, yl, target_tol):
                        code[i, k] = REACHED
                        e = _LOAD
                        continue
                    for c in range(8):
                        S[bk, R_CL + c, jl] = CT[w, side, c]
                    p = P[w, side]
                    L1, L2, sg, cg = walker_geometry(p)
                    r1, r2 = foot_radii(p)
                    (
                        S[bk, R_GEO + 0, jl],
                        S[bk, R_GEO + 1, jl],
                        S[bk, R_GEO + 2, jl],
                        S[bk, R_GEO + 3, jl],
                    ) = L1, L2, sg, cg
                    S[bk, R_GEO + 4, jl], S[bk, R_GEO + 5, jl] = r1, r2
                    S[bk, R_GEO + 6, jl] = midstance_margin(p)
                    T[lane] = 0.0
                    e = _TOP
                elif e == _TOP:
                    p = P[LW[lane], LSIDE[lane]]
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    if foot_ahead(yl, p) < midstance_margin(p):
                        PH[lane] = _MID
                        e = _START
                    else:
                        e = _AFTER_MID
                elif e == _AFTER_MID:
                    p = P[LW[lane], LSIDE[lane]]
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    hgt = foot_height(T[lane], yl, p)
                    if hgt < 0.0 or (hgt == 0.0 and foot_height_rate(yl, p) <= 0.0):
                        PH[lane] = _EMERGE
                    else:
                        PH[lane] = _HEEL
                    e = _START
                elif e == _START:  # integrate_to_event's set-up
                    p = P[LW[lane], LSIDE[lane]]
                    t = T[lane]
                    if t >= t_max:
                        STATUS[lane] = 0
                        e = _ENDED
                        continue
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    rhs(t, yl, p, Kl[0])
                    if not all_finite(Kl[0]):
                        OUTC[lane] = FAILED
                        e = _OUTCOME
                        continue
                    for c in range(4):
                        S[bk, R_K + c, jl] = Kl[0, c]
                    H[lane] = select_initial_step(
                        rhs, t, yl, Kl[0], p, t_max, 1.0, rtol, atol, ys, f1
                    )
                    ph = PH[lane]
                    g = _guard(ph, t, yl, p)
                    S[bk, R_GEO + 7, jl] = ph
                    GP[lane] = g
                    SIDE[lane] = sign(g)
                    T0[lane] = t
                    NST[lane] = 0
                    REJ[lane] = False
                    ACT[lane] = True
                    e = _NONE
                elif e == _EVENT:
                    p = P[LW[lane], LSIDE[lane]]
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    ph = PH[lane]
                    if hip_height(yl, p) <= 1e-9:
                        OUTC[lane] = HIP_MIDSTANCE if ph == _MID else HIP_HEELSTRIKE
                        e = _OUTCOME
                    elif ph == _MID:
                        e = _AFTER_MID
                    elif ph == _EMERGE:
                        PH[lane] = _HEEL
                        e = _START
                    elif foot_ahead(yl, p) >= midstance_margin(p):
                        OUTC[lane] = OK
                        e = _OUTCOME
                    else:
                        e = _TOP
                elif e == _ENDED:
                    if STATUS[lane] == 0:
                        OUTC[lane] = NO_MIDSTANCE if PH[lane] == _MID else NO_HEELSTRIKE
                    else:
                        OUTC[lane] = FAILED
                    e = _OUTCOME
                else:  # _OUTCOME
                    i, w, side, k = JOB[lane], LW[lane], LSIDE[lane], KSTEP[lane]
                    cde = OUTC[lane]
                    code[i, k] = cde
                    time[i, k] = T[lane]
                    if cde != OK:
                        e = _LOAD
                        continue
                    p = P[w, side]
                    for c in range(4):
                        yl[c] = S[bk, R_Y + c, jl]
                    length[i, k] = foot_ahead(yl, p)
                    nxt = 1 - side
                    yn = impact(yl, parts[w, side], parts[w, nxt], legs[w, side], legs[w, nxt])
                    for c in range(4):
                        y_next[i, k, c] = yn[c]
                        S[bk, R_Y + c, jl] = yn[c]
                    n_done[i] = k + 1
                    LSIDE[lane] = nxt
                    KSTEP[lane] = k + 1
                    e = _LOAD if k + 1 >= n_steps else _BEGIN
            ENTRY[lane] = _NONE
            if ACT[lane]:
                n_active += 1
        if n_active == 0:
            return

        # ---- step sizes (scipy's _adaptive_step, one attempt per lane) ------------------
        for lane in range(W):
            bk, jl = lane // BLOCK, lane % BLOCK
            if not ACT[lane]:
                S[bk, R_H, jl] = 0.0
                continue
            t = T[lane]
            min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
            h_abs = H[lane]
            if not REJ[lane] and h_abs < min_step:
                h_abs = min_step
            if h_abs < min_step:  # step-size underflow
                STATUS[lane] = -2
                ACT[lane] = False
                ENTRY[lane] = _ENDED
                S[bk, R_H, jl] = 0.0
                continue
            t_new = t + h_abs
            if t_new > t_max:
                t_new = t_max
            TN[lane] = t_new
            S[bk, R_H, jl] = t_new - t
            H[lane] = abs(t_new - t)

        # ---- vector section: one Runge-Kutta attempt on every lane ----------------------
        rk_step_lanes(S, rtol, atol)

        # ---- scalar section: accept or reject, scan for the phase's event ----------------
        for lane in range(W):
            bk, jl = lane // BLOCK, lane % BLOCK
            if not ACT[lane]:
                continue
            err = S[bk, R_ERR, jl]
            finite = np.isfinite(err)
            for c in range(4):
                finite = (
                    finite
                    and np.isfinite(S[bk, R_YN + c, jl])
                    and np.isfinite(S[bk, R_K + 4 * N_STAGES + c, jl])
                )
            if not (finite and err < 1.0):
                if finite:
                    H[lane] *= max(MIN_FACTOR, SAFETY * S[bk, R_FAC, jl])
                else:
                    H[lane] *= MIN_FACTOR
                REJ[lane] = True
                continue
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * S[bk, R_FAC, jl])
            if REJ[lane]:
                factor = min(1.0, factor)
            REJ[lane] = False
            H[lane] *= factor
            NST[lane] += 1
            t, t_new = T[lane], TN[lane]
            h = t_new - t
            ph = PH[lane]
            probe = NST[lane] == 1 or GP[lane] == 0.0
            t_a = t
            g_a = GP[lane]
            side = SIDE[lane]
            s_end = sign(S[bk, R_GN, jl])
            if not probe and not (side > 0 and s_end != side):
                # the common case: no interior samples and no crossing at the step's end
                # (the loop below with one sample, without touching the lane's arrays)
                if s_end != 0:
                    side = s_end
                SIDE[lane] = side
                GP[lane] = S[bk, R_GN, jl]
                T[lane] = t_new
                for c in range(4):
                    S[bk, R_Y + c, jl] = S[bk, R_YN + c, jl]
                    S[bk, R_K + c, jl] = S[bk, R_K + 4 * N_STAGES + c, jl]
                if t_new == t_max:
                    STATUS[lane] = 0
                    ACT[lane] = False
                    ENTRY[lane] = _ENDED
                elif NST[lane] >= MAX_STEPS:
                    STATUS[lane] = -1
                    ACT[lane] = False
                    ENTRY[lane] = _ENDED
                continue
            p = P[LW[lane], LSIDE[lane]]
            guard = g_mid if ph == _MID else (g_emerge if ph == _EMERGE else g_heel)
            for c in range(4):
                yl[c] = S[bk, R_Y + c, jl]
                ynl[c] = S[bk, R_YN + c, jl]
            dense_ready = False
            if probe:
                lane_dense(S, bk, jl, h, yl, ynl, Fl)
                dense_ready = True
                _probe_guards(Fl, yl, t, h, S, bk, jl, GPR)
            n_samples = N_PROBE + 1 if probe else 1
            found = False
            t_ev = 0.0
            for si in range(1, n_samples + 1):
                if si == n_samples:  # the step's end, computed in the vector step
                    t_c, g_c = t_new, S[bk, R_GN, jl]
                else:  # an interior sample of a probe step
                    t_c = t + h * (si / n_samples)
                    g_c = GPR[si - 1]
                s_c = sign(g_c)
                if side != 0 and s_c != side and side > 0:  # a falling crossing (direction -1)
                    if s_c == 0:
                        t_ev = t_c
                    else:
                        if not dense_ready:
                            lane_dense(S, bk, jl, h, yl, ynl, Fl)
                            dense_ready = True
                        t_ev = brent_on_interp(
                            guard, t_a, g_a, t_c, g_c, T_TOL, Fl, yl, t, h, p, yb
                        )
                    if t_ev - T0[lane] > T_TOL:
                        found = True
                        break
                if s_c != 0:
                    side = s_c
                t_a = t_c
                g_a = g_c
            if found:
                if t_ev == t_new:
                    for c in range(4):
                        S[bk, R_Y + c, jl] = ynl[c]
                else:
                    dense_eval(Fl, yl, t, h, t_ev, yb)
                    for c in range(4):
                        S[bk, R_Y + c, jl] = yb[c]
                T[lane] = t_ev
                ACT[lane] = False
                ENTRY[lane] = _EVENT
                continue
            SIDE[lane] = side
            GP[lane] = g_a
            T[lane] = t_new
            for c in range(4):
                S[bk, R_Y + c, jl] = ynl[c]
                S[bk, R_K + c, jl] = S[bk, R_K + 4 * N_STAGES + c, jl]
            if t_new == t_max:
                STATUS[lane] = 0
                ACT[lane] = False
                ENTRY[lane] = _ENDED
            elif NST[lane] >= MAX_STEPS:
                STATUS[lane] = -1
                ACT[lane] = False
                ENTRY[lane] = _ENDED
