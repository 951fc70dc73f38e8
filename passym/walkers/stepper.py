"""The heel-strike rule of one step, compiled once and used by every walker code path.

:func:`step_to_heelstrike` integrates a swing phase from a post-impact state until a valid
heel strike or a fall (see :mod:`passym.walkers.gait` for the rule in words):

* phase A: until the swing foot is past mid-stance (guard
  :func:`~passym.walkers.contact.guard_midstance`);
* if the swing foot is then below the slope (scuffing), until it comes up through it
  (:func:`guard_emerge`); the hip reaching the slope meanwhile is a fall;
* phase B: until the foot comes down through the slope
  (:func:`~passym.walkers.contact.guard_heelstrike`);
* a touch-down behind mid-stance (a foot swinging back, legs parallel) is no heel strike:
  back to phase A.

Each guard includes the hip's height, so a hip reaching the slope is seen in every phase.
Both :func:`passym.walkers.gait.take_step` and the batch kernels call this one function.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, types
from numpy.typing import NDArray

from ..numerics import GUARD_TYPE, RHS_TYPE, STATUS_EVENT, integrate_to_event
from .contact import foot_ahead, foot_height, hip_height, midstance_margin, walker_geometry

#: step outcome codes; 0 = a completed step (heel strike past mid-stance)
OK = 0
HIP_MIDSTANCE = 1  # hip reached the slope before mid-stance
NO_MIDSTANCE = 2  # no mid-stance crossing within t_max
FAILED = 3  # integration failed (step underflow, non-finite, too many steps)
HIP_HEELSTRIKE = 4  # hip reached the slope after mid-stance, before a heel strike
NO_HEELSTRIKE = 5  # no heel strike within t_max

#: fall reasons, worded for people
FALL_REASONS = {
    HIP_MIDSTANCE: "hip hit the ground (stance leg past horizontal)",
    NO_MIDSTANCE: "no mid-stance crossing within {t_max:g} s",
    FAILED: "integration failed",
    HIP_HEELSTRIKE: "hip hit the ground (stance leg past horizontal)",
    NO_HEELSTRIKE: "no heel strike within {t_max:g} s",
}
FALL_CODES = (HIP_MIDSTANCE, NO_MIDSTANCE, FAILED, HIP_HEELSTRIKE, NO_HEELSTRIKE)

T_TOL = 1e-12  # event time tolerance (s)
MAX_STEPS = 1_000_000  # integrator steps per phase


@njit(cache=True)
def foot_height_rate(y: NDArray[np.float64], p: NDArray[np.float64]) -> float:
    """d/dt of the swing foot's height above the slope (m/s).

    Parameters
    ----------
    y, p : numpy.ndarray
        Chain state and parameters, as for the guards of :mod:`passym.walkers.contact`.

    Returns
    -------
    float
        Rate of change of :func:`~passym.walkers.contact.foot_height` (m/s); positive while
        the swing foot rises away from the slope.
    """
    L1, L2, sg, cg = walker_geometry(p)
    vx = L1 * np.cos(y[0]) * y[2] + L2 * np.cos(y[1]) * y[3]
    vy = L1 * np.sin(y[0]) * y[2] + L2 * np.sin(y[1]) * y[3]
    return vx * sg + vy * cg  # type: ignore[no-any-return]  # numpy types array elements as Any


@njit(cache=True)
def guard_emerge(t: float, y: NDArray[np.float64], p: NDArray[np.float64]) -> float:
    """Falls through zero when a swing foot below the slope comes up to it, or the hip lands.

    Parameters
    ----------
    t, y, p : float, numpy.ndarray, numpy.ndarray
        The guard arguments of :mod:`passym.walkers.contact`.

    Returns
    -------
    float
        ``min(−foot_height, hip_height)`` (m): positive while the swing foot is below the
        slope and the hip above it.
    """
    return min(-foot_height(t, y, p), hip_height(y, p))


@njit(cache=True)
def step_to_heelstrike(
    rhs: Any,
    g_mid: Any,
    g_heel: Any,
    g_emerge: Any,
    p: NDArray[np.float64],
    y0: NDArray[np.float64],
    t_max: float,
    rtol: float,
) -> tuple[int, float, NDArray[np.float64]]:
    """(code, t, y) at the end of the step from post-impact state ``y0`` (see module doc).

    ``rhs``/guards are passed in (first-class functions; see :mod:`passym.numerics`):
    ``chain_rhs``, ``guard_midstance``, ``guard_heelstrike``, :func:`guard_emerge`.

    Parameters
    ----------
    rhs : :data:`~passym.numerics.RHS_TYPE`
        Swing-phase right-hand side ``rhs(t, y, p, out)``, e.g.
        :func:`passym.chains.simulate.chain_rhs` or
        :func:`passym.chains.two_link.two_link_rhs`.
    g_mid, g_heel, g_emerge : :data:`~passym.numerics.GUARD_TYPE`
        Guards ``guard(t, y, p) -> float`` of the three phases: mid-stance
        (:func:`~passym.walkers.contact.guard_midstance`), heel strike
        (:func:`~passym.walkers.contact.guard_heelstrike`) and a scuffing foot coming up
        (:func:`guard_emerge`); each event is a falling zero crossing.
    p : numpy.ndarray, shape (k,)
        The swing-phase chain's packed parameters followed by
        ``[L_stance, L_swing, sin γ, cos γ]`` (leg lengths in m; see
        :mod:`passym.walkers.contact`).
    y0 : numpy.ndarray, shape (4,)
        Post-impact chain state ``[θ1, θ2, θ̇1, θ̇2]`` at the start of the step (rad,
        rad/s).
    t_max : float
        Longest step (s): without a heel strike by then the walk counts as a fall.
    rtol : float
        Relative tolerance of the integrator (``atol = rtol·1e-2``).

    Returns
    -------
    code : int
        :data:`OK` for a heel strike past mid-stance, else the fall code
        (:data:`FALL_CODES`, worded in :data:`FALL_REASONS`).
    t : float
        Time the step ended (s from its start): the heel strike, or where it failed.
    y : numpy.ndarray, shape (4,)
        Chain state at ``t`` (rad, rad/s): the pre-impact state for :data:`OK`.
    """
    atol = rtol * 1e-2
    t = 0.0
    y = y0
    margin = midstance_margin(p)
    while True:
        if foot_ahead(y, p) < margin:
            t, y, status, _, _ = integrate_to_event(
                rhs, g_mid, t, y, t_max, p, rtol, atol, MAX_STEPS, -1, T_TOL
            )
            if status != STATUS_EVENT:
                return (NO_MIDSTANCE if status == 0 else FAILED), t, y
            if hip_height(y, p) <= 1e-9:
                return HIP_MIDSTANCE, t, y
        h = foot_height(t, y, p)
        if h < 0.0 or (h == 0.0 and foot_height_rate(y, p) <= 0.0):
            t, y, status, _, _ = integrate_to_event(
                rhs, g_emerge, t, y, t_max, p, rtol, atol, MAX_STEPS, -1, T_TOL
            )
            if status != STATUS_EVENT:
                return (NO_HEELSTRIKE if status == 0 else FAILED), t, y
            if hip_height(y, p) <= 1e-9:
                return HIP_HEELSTRIKE, t, y
        t, y, status, _, _ = integrate_to_event(
            rhs, g_heel, t, y, t_max, p, rtol, atol, MAX_STEPS, -1, T_TOL
        )
        if status != STATUS_EVENT:
            return (NO_HEELSTRIKE if status == 0 else FAILED), t, y
        if hip_height(y, p) <= 1e-9:
            return HIP_HEELSTRIKE, t, y
        if foot_ahead(y, p) >= margin:
            return OK, t, y


_A1 = types.float64[::1]
_STEP_SIG = types.Tuple(  # type: ignore[no-untyped-call]  # numba's types are partly untyped
    (types.int64, types.float64, _A1)
)(RHS_TYPE, GUARD_TYPE, GUARD_TYPE, GUARD_TYPE, _A1, _A1, types.float64, types.float64)


@njit(_STEP_SIG, cache=True)
def heel_strike_step(
    rhs: Any,
    g_mid: Any,
    g_heel: Any,
    g_emerge: Any,
    p: NDArray[np.float64],
    y0: NDArray[np.float64],
    t_max: float,
    rtol: float,
) -> tuple[int, float, NDArray[np.float64]]:
    """:func:`step_to_heelstrike` with an explicit signature: the cached entry for Python.

    Parameters
    ----------
    rhs, g_mid, g_heel, g_emerge, p, y0, t_max, rtol : see step_to_heelstrike
        As for :func:`step_to_heelstrike`.

    Returns
    -------
    tuple of (int, float, numpy.ndarray)
        ``(code, t, y)`` as :func:`step_to_heelstrike`.
    """
    return step_to_heelstrike(rhs, g_mid, g_heel, g_emerge, p, y0, t_max, rtol)
