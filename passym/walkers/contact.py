"""Contact geometry and the heel-strike impact map (compiled).

Arguments, the same for every function here (the guards have the event-guard signature
``guard(t, y, p)`` of :mod:`passym.numerics`): ``t`` time (s; unused); ``y`` chain state
``[θ1, θ2, θ̇1, θ̇2]`` of the swing-phase chain (rad, rad/s; absolute angles from the
downward vertical; only the angles are used); ``p`` the chain's packed parameters followed
by four walker numbers ``[..., L_stance, L_swing, sin γ, cos γ]`` (leg lengths in m; see
:attr:`passym.walkers.gait.Phase.p`). All positions are relative to the stance foot, in the
world frame (x forward, y up).

Round feet (:mod:`passym.chains.rolling`): ``p`` is the rolling chain's parameters
(:func:`~passym.chains.rolling.pack_rolling`) followed by six walker numbers
``[R_stance, R_swing, l_stance, l_swing, sin γ, cos γ]`` with ``l = L − R`` (hip to foot
centre); positions are then relative to the stance foot's centre, the chain's base, at
height ``R_stance`` above the slope. :func:`foot_radii` tells the two layouts apart by
length; the same guards serve both (with point feet the radii are exact zeros, so the
numbers are those of the point-foot formulas to the last digit). A round swing foot's
height above the slope is its lowest point's: centre height minus its radius.

The impact (instantaneous, inelastic, no slip, no rebound): angular momentum of the whole
walker about the new contact point, and of the trailing leg about the hip, are the same just
before and just after; positions do not change; the legs swap roles. Both momenta are summed
over the point masses directly (``Σ m (r − Q) × v``), not taken from the chain's coefficients,
so the impact is an independent piece of physics (the walker KMCs are checked against it).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..chains.rolling import packed_size
from ..numerics.vecmath import sincos

#: numbers after the chain's parameters: 4 walker numbers (point feet), or the rolling
#: chain's 4 and 6 walker numbers (round feet)
POINT_TAIL, ROLLING_TAIL = 4, 10


@njit(cache=True)
def walker_geometry(p: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """``(L_stance, L_swing, sin γ, cos γ)``: the four walker numbers at the end of ``p``.

    Parameters
    ----------
    p : numpy.ndarray

    Returns
    -------
    tuple of float
        Leg lengths (m), sine and cosine of the slope.
    """
    k = p.shape[0]
    return p[k - 4], p[k - 3], p[k - 2], p[k - 1]


@njit(cache=True)
def foot_radii(p: NDArray[np.float64]) -> tuple[float, float]:
    """``(R_stance, R_swing)`` (m): the foot radii in ``p``, ``(0.0, 0.0)`` for point feet.

    Parameters
    ----------
    p : numpy.ndarray

    Returns
    -------
    tuple of float
        Stance and swing foot radii (m).
    """
    k = p.shape[0]
    if k - packed_size(int(p[0])) >= ROLLING_TAIL:
        return p[k - 6], p[k - 5]
    return 0.0, 0.0


@njit(cache=True)
def swing_foot(y: NDArray[np.float64], L1: float, L2: float) -> tuple[float, float]:
    """(x, y) of the swing foot relative to the stance foot (m).

    Parameters
    ----------
    y : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s); only ``θ1`` and ``θ2`` are used.
    L1, L2 : float
        Stance and swing leg lengths (m).

    Returns
    -------
    tuple of (float, float)
        World-frame position of the swing foot (m; x forward, y up) relative to the stance
        foot.
    """
    return (L1 * np.sin(y[0]) + L2 * np.sin(y[1]), -L1 * np.cos(y[0]) - L2 * np.cos(y[1]))


@njit(cache=True)
def foot_height(t: float, y: np.ndarray, p: np.ndarray) -> float:
    """Height of the swing foot above the slope (m); negative below it.

    Parameters
    ----------
    t, y, p : float, numpy.ndarray, numpy.ndarray

    Returns
    -------
    height : float
        Distance of the swing foot (a round foot's lowest point) from the slope line along
        its upward normal (m).
    """
    L1, L2, sg, cg = walker_geometry(p)
    r1, r2 = foot_radii(p)
    fx, fy = swing_foot(y, L1, L2)
    return fx * sg + fy * cg + (r1 - r2)


@njit(cache=True)
def foot_ahead(y: np.ndarray, p: np.ndarray) -> float:
    """Distance of the swing foot ahead of the stance foot along the slope (m).

    Parameters
    ----------
    y, p : numpy.ndarray

    Returns
    -------
    ahead : float
        Component of the stance-foot→swing-foot vector along the downhill tangent (m);
        negative while the swing foot is behind.
    """
    L1, L2, sg, cg = walker_geometry(p)
    fx, fy = swing_foot(y, L1, L2)
    return fx * cg - fy * sg


@njit(cache=True)
def hip_height(y: np.ndarray, p: np.ndarray) -> float:
    """Height of the hip above the slope (m): negative once the stance leg is past horizontal.

    Parameters
    ----------
    y, p : numpy.ndarray

    Returns
    -------
    height : float
        Distance of the hip from the slope line along its upward normal (m), i.e.
        ``L_stance cos φ_st`` (round feet: ``l_stance cos φ_st + R_stance``).
    """
    L1, L2, sg, cg = walker_geometry(p)
    r1, _ = foot_radii(p)
    return L1 * np.sin(y[0]) * sg - L1 * np.cos(y[0]) * cg + r1  # type: ignore[no-any-return]  # numpy types ufuncs of array elements as Any


#: The mid-stance crossing is the swing foot passing this fraction of its leg length ahead
#: of the stance foot: a foot grazing the slope right beside the stance foot (legs together,
#: typical of a walker about to fall) is not taken for a heel strike.
MIDSTANCE_FRACTION = 0.01


@njit(cache=True)
def midstance_margin(p: np.ndarray) -> float:
    """How far ahead of the stance foot (m) the swing foot must be to be past mid-stance.

    Parameters
    ----------
    p : numpy.ndarray

    Returns
    -------
    float
        :data:`MIDSTANCE_FRACTION` times the swing leg's length (m).
    """
    _, r2 = foot_radii(p)
    return MIDSTANCE_FRACTION * (p[p.shape[0] - 3] + r2)  # type: ignore[no-any-return]  # numpy types array elements as Any


@njit(cache=True)
def guard_midstance(t: float, y: np.ndarray, p: np.ndarray) -> float:
    """Falls through zero when the swing foot passes mid-stance, or the hip lands.

    Parameters
    ----------
    t, y, p : float, numpy.ndarray, numpy.ndarray

    Returns
    -------
    margin : float
        ``min(margin − foot_ahead, hip_height)`` (m), with ``margin`` from
        :func:`midstance_margin`: positive before mid-stance with the hip above the slope.
    """
    return min(midstance_margin(p) - foot_ahead(y, p), hip_height(y, p))


@njit(cache=True)
def guard_heelstrike(t: float, y: np.ndarray, p: np.ndarray) -> float:
    """Falls through zero when the swing foot reaches the slope moving down, or the hip lands.

    Parameters
    ----------
    t, y, p : float, numpy.ndarray, numpy.ndarray

    Returns
    -------
    clearance : float
        ``min(foot_height, hip_height)`` (m): positive while both the swing foot and the hip
        are above the slope. The event direction (downward crossings only) is chosen by the
        caller.
    """
    return min(foot_height(t, y, p), hip_height(y, p))


@njit(cache=True, inline="always", error_model="numpy")
def lane_guard(
    th1: float,
    th2: float,
    L1: float,
    L2: float,
    sg: float,
    cg: float,
    r1: float,
    r2: float,
    margin: float,
    phase: float,
) -> float:
    """The guard of one phase from the two angles, branch-free (inlined into loops over
    lanes or samples, so that they vectorise).

    The formulas of :func:`guard_midstance` (phase 0), :func:`passym.walkers.stepper.guard_emerge`
    (phase 1) and :func:`guard_heelstrike` (phase 2), with the branch-free ``sincos`` of
    :mod:`passym.numerics.vecmath` (within 2 ulp of the C library's that the guards call).

    Parameters
    ----------
    th1, th2 : float
        Stance and swing angles ``θ1, θ2`` (rad).
    L1, L2, sg, cg, r1, r2, margin : float
        ``L_stance, L_swing`` (m), ``sin γ, cos γ``, the foot radii ``R_stance, R_swing``
        (m) and :func:`midstance_margin` (m).
    phase : float
        0 mid-stance, 1 emerge, 2 heel strike.

    Returns
    -------
    float
        The phase's guard (m).
    """
    s1, c1 = sincos(th1)
    s2, c2 = sincos(th2)
    fx = L1 * s1 + L2 * s2
    fy = -L1 * c1 - L2 * c2
    hip = L1 * s1 * sg - L1 * c1 * cg + r1
    height = fx * sg + fy * cg + (r1 - r2)
    g_mid = min(margin - (fx * cg - fy * sg), hip)
    g_heel = min(height, hip)
    g_emerge = min(-height, hip)
    return g_mid if phase == 0.0 else (g_emerge if phase == 1.0 else g_heel)


@njit(cache=True)
def _e1(th: float) -> tuple[float, float]:
    """Unit vector along a link at absolute angle ``th`` (rad from the downward vertical)."""
    return np.sin(th), -np.cos(th)


@njit(cache=True)
def _e2(th: float) -> tuple[float, float]:
    """Unit vector perpendicular to the link at ``th``, counter-clockwise of :func:`_e1`."""
    return np.cos(th), np.sin(th)


@njit(cache=True)
def momentum_rows(
    theta1: float,
    theta2: float,
    parts: NDArray[np.float64],
    L1: float,
    ox: float,
    oy: float,
    trailing_link: int,
) -> NDArray[np.float64]:
    """Rows (2, 2) of the linear maps θ̇ -> [H about (ox, oy) of all masses, H about the hip of
    the masses on ``trailing_link``] for a two-link chain with stance foot at the origin.

    ``parts`` rows are ``(link, along, across, mass)`` in the chain's link frames.

    Parameters
    ----------
    theta1, theta2 : float
        Absolute angles of link 1 (stance leg, foot→hip) and link 2 (swing leg, hip→foot)
        (rad, from the downward vertical, counter-clockwise positive).
    parts : numpy.ndarray, shape (n, 4)
        Point masses as from :meth:`passym.walkers.model.Walker.particles`: link index
        (0 or 1), along and across in that link's frame (m), mass (kg).
    L1 : float
        Length of link 1 (m): the hip is at ``L1 e1(θ1)``.
    ox, oy : float
        Point about which the whole-walker angular momentum is taken (m, world frame,
        relative to the stance foot).
    trailing_link : int
        Index (0 or 1) of the link whose masses make the second row's momentum about the hip.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        ``A`` with ``A @ [θ̇1, θ̇2]`` = [angular momentum of all masses about (ox, oy),
        angular momentum of ``trailing_link``'s masses about the hip] (kg·m²/s for rates in
        rad/s; entries in kg·m²).
    """
    return _momentum_rows(theta1, theta2, parts, L1, ox, oy, trailing_link, 0.0, 0.0)


@njit(cache=True)
def _momentum_rows(
    theta1: float,
    theta2: float,
    parts: NDArray[np.float64],
    L1: float,
    ox: float,
    oy: float,
    trailing_link: int,
    bx: float,
    by: float,
) -> NDArray[np.float64]:
    """:func:`momentum_rows` with the base moving at ``(bx, by) θ̇1`` (m/s per rad/s); with a
    fixed base (``0.0, 0.0``) the sums are those of the fixed pivot to the last digit."""
    A = np.zeros((2, 2))
    e1a, e1b = _e1(theta1)
    e2a, e2b = _e2(theta1)
    f1a, f1b = _e1(theta2)
    f2a, f2b = _e2(theta2)
    hx, hy = L1 * e1a, L1 * e1b
    for k in range(parts.shape[0]):
        link, a, c, m = int(parts[k, 0]), parts[k, 1], parts[k, 2], parts[k, 3]
        if link == 0:
            rx, ry = a * e1a + c * e2a, a * e1b + c * e2b
            c1x, c1y = a * e2a - c * e1a + bx, a * e2b - c * e1b + by
            c2x, c2y = 0.0, 0.0
        else:
            rx, ry = hx + a * f1a + c * f2a, hy + a * f1b + c * f2b
            c1x, c1y = L1 * e2a + bx, L1 * e2b + by
            c2x, c2y = a * f2a - c * f1a, a * f2b - c * f1b
        dx, dy = rx - ox, ry - oy
        A[0, 0] += m * (dx * c1y - dy * c1x)
        A[0, 1] += m * (dx * c2y - dy * c2x)
        if link == trailing_link:
            ex, ey = rx - hx, ry - hy
            A[1, 0] += m * (ex * c1y - ey * c1x)
            A[1, 1] += m * (ex * c2y - ey * c2x)
    return A


@njit(cache=True)
def impact(
    y_minus: NDArray[np.float64],
    parts_pre: NDArray[np.float64],
    parts_post: NDArray[np.float64],
    L_pre: float,
    L_post: float,
) -> NDArray[np.float64]:
    """Post-impact chain state of the new stance phase from the pre-impact state.

    ``parts_pre``/``parts_post``: particles of the old/new swing-phase chains;
    ``L_pre``/``L_post``: their stance-leg lengths (old stance leg, old swing leg).
    New angles: θ1⁺ = θ2⁻ + π (the old swing leg, now from its foot up), θ2⁺ = θ1⁻ + π.

    Parameters
    ----------
    y_minus : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the old stance chain just before the heel
        strike (rad, rad/s).
    parts_pre, parts_post : numpy.ndarray, shape (n, 4)
        Particles (:meth:`passym.walkers.model.Walker.particles`) of the old and the new
        swing-phase chains.
    L_pre, L_post : float
        Stance-leg lengths of the old and the new chain (m): the old stance leg and the
        old swing leg.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Chain state of the new stance chain just after the impact (rad, rad/s), with
        ``θ1⁺`` in [0, 2π) and ``θ2⁺`` in [−π, π).
    """
    th1, th2 = y_minus[0], y_minus[1]
    fx = L_pre * np.sin(th1) + L_post * np.sin(th2)
    fy = -L_pre * np.cos(th1) - L_post * np.cos(th2)
    A_pre = momentum_rows(th1, th2, parts_pre, L_pre, fx, fy, 0)
    b = A_pre @ y_minus[2:4]
    # keep the stance angle in [0, 2π) and the swing angle in [-π, π): only sines and
    # cosines of the angles enter the dynamics
    n1 = np.mod(th2 + np.pi, 2 * np.pi)
    n2 = np.mod(th1 + 2 * np.pi, 2 * np.pi) - np.pi
    A_post = momentum_rows(n1, n2, parts_post, L_post, 0.0, 0.0, 1)
    w = np.linalg.solve(A_post, b)
    out = np.empty(4)
    out[0], out[1], out[2], out[3] = n1, n2, w[0], w[1]
    return out


@njit(cache=True)
def rolling_momentum_rows(
    theta1: float,
    theta2: float,
    parts: NDArray[np.float64],
    l1: float,
    radius: float,
    sg: float,
    cg: float,
    ox: float,
    oy: float,
    trailing_link: int,
) -> NDArray[np.float64]:
    """:func:`momentum_rows` of a chain whose base (the stance foot's centre, the origin)
    rolls: every mass also moves with the base's velocity ``−R θ̇1 t``, ``t = (cos γ,
    −sin γ)``.

    Parameters
    ----------
    theta1, theta2, parts, ox, oy, trailing_link
        As :func:`momentum_rows`.
    l1 : float
        Length of link 1, foot centre to hip (m).
    radius : float
        Stance foot radius R (m).
    sg, cg : float
        Sine and cosine of the slope.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        As :func:`momentum_rows`, with the base's motion in the first column.
    """
    return _momentum_rows(
        theta1, theta2, parts, l1, ox, oy, trailing_link, -radius * cg, radius * sg
    )


@njit(cache=True)
def rolling_impact(
    y_minus: NDArray[np.float64],
    parts_pre: NDArray[np.float64],
    parts_post: NDArray[np.float64],
    l_pre: float,
    l_post: float,
    r_pre: float,
    r_post: float,
    sg: float,
    cg: float,
) -> NDArray[np.float64]:
    """:func:`impact` with round feet: angular momentum about the swing foot's contact point.

    Before the impact the stance foot rolls (radius ``r_pre``); the swing foot's arc (radius
    ``r_post``, centre ``C``) touches the slope at ``P = C − r_post n``. Conserved: the whole
    walker's angular momentum about P and the trailing leg's about the hip; afterwards the
    new stance foot rolls about P (its centre moves with ``−r_post θ̇1⁺ t``), the chain's
    base moves to ``C``. The angles change as in :func:`impact`.

    Parameters
    ----------
    y_minus, parts_pre, parts_post
        As :func:`impact` (particles of the rolling chains, link 1 from the foot centre).
    l_pre, l_post : float
        Hip to foot centre of the old and the new stance leg (m).
    r_pre, r_post : float
        Foot radii of the old and the new stance leg (m).
    sg, cg : float
        Sine and cosine of the slope.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Chain state of the new stance chain just after the impact (rad, rad/s).
    """
    th1, th2 = y_minus[0], y_minus[1]
    cx = l_pre * np.sin(th1) + l_post * np.sin(th2)
    cy = -l_pre * np.cos(th1) - l_post * np.cos(th2)
    A_pre = rolling_momentum_rows(
        th1, th2, parts_pre, l_pre, r_pre, sg, cg, cx - r_post * sg, cy - r_post * cg, 0
    )
    b = A_pre @ y_minus[2:4]
    n1 = np.mod(th2 + np.pi, 2 * np.pi)
    n2 = np.mod(th1 + 2 * np.pi, 2 * np.pi) - np.pi
    A_post = rolling_momentum_rows(
        n1, n2, parts_post, l_post, r_post, sg, cg, -r_post * sg, -r_post * cg, 1
    )
    w = np.linalg.solve(A_post, b)
    out = np.empty(4)
    out[0], out[1], out[2], out[3] = n1, n2, w[0], w[1]
    return out
