"""The passive two-link chain's right-hand side, specialised for speed.

:func:`passym.chains.simulate.chain_rhs` serves every chain (any ``n``, applied torques); a
passive two-link chain (the swing phase of every compass-gait walker) needs much less:
four transcendental functions (``sin``/``cos`` of both absolute angles; the relative angle's
follow from the addition theorems), a 2×2 solve by Cramer's rule and no scratch memory.
Same state, same parameter array, same equations as :func:`~passym.chains.simulate.chain_rhs`
(tested against it to rounding); valid only where the torque part of ``p`` is all zero,
which :func:`is_passive_two_link` checks.

Conventions as in :mod:`passym.chains.simulate`: ``y = [θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s),
absolute angles from the downward vertical; ``p = [2, g, Mc (4), Ms (4), Gs (2), Gc (2),
torques (15), ...]`` in SI units (entries after the torque block are ignored, so the
walkers' packed phase parameters can be passed unchanged).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit

from ..numerics import RHS_SIG
from ..numerics.vecmath import sincos
from .torques import is_passive, passive_rows


@njit(RHS_SIG, cache=True, error_model="numpy")
def two_link_rhs(
    t: float, y: npt.NDArray[np.float64], p: npt.NDArray[np.float64], out: npt.NDArray[np.float64]
) -> None:
    """dy/dt of a passive two-link chain, written into ``out``.

    Parameters
    ----------
    t : float
        Time (s); unused (the passive chain is autonomous), kept for the RHS signature.
    y : numpy.ndarray, shape (4,)
        ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s).
    p : numpy.ndarray, shape (>= 29,)
        Chain parameters as packed by :func:`passym.chains.simulate.pack`; the torque
        block must be zero (see :func:`is_passive_two_link`).
    out : numpy.ndarray, shape (4,)
        Receives ``[θ̇1, θ̇2, θ̈1, θ̈2]`` (rad/s, rad/s²).
    """
    g = p[1]
    s1, c1 = sincos(y[0])
    s2, c2 = sincos(y[1])
    sd = s1 * c2 - c1 * s2  # sin(θ1 - θ2)
    cd = c1 * c2 + s1 * s2  # cos(θ1 - θ2)
    m11, m12c, m22 = p[2], p[3], p[5]
    m12s = p[7]  # Ms[0, 1]
    m12 = m12c * cd + m12s * sd
    n12 = m12c * sd - m12s * cd
    w1, w2 = y[2], y[3]
    b1 = -g * (p[10] * s1 + p[12] * c1) - n12 * w2 * w2
    b2 = -g * (p[11] * s2 + p[13] * c2) + n12 * w1 * w1
    inv = 1.0 / (m11 * m22 - m12 * m12)
    out[0] = w1
    out[1] = w2
    out[2] = (m22 * b1 - m12 * b2) * inv
    out[3] = (m11 * b2 - m12 * b1) * inv


def is_passive_two_link(p: npt.NDArray[np.float64]) -> bool:
    """True when ``p`` describes a two-link chain with no applied torque.

    Parameters
    ----------
    p : numpy.ndarray, shape (>= 29,)
        Packed chain parameters (see :func:`passym.chains.simulate.pack`).

    Returns
    -------
    bool
        Whether :func:`two_link_rhs` computes the same as
        :func:`~passym.chains.simulate.chain_rhs` for ``p``.
    """
    return is_passive(p, 2)


#: rows of the per-lane coefficient array of :func:`two_link_rhs_lanes`
LANE_ROWS = ("M1,1", "M1,2", "M1,2s", "M2,2", "g G1", "g G1c", "g G2", "g G2c")


def lane_coefficients(p: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The eight numbers of a passive two-link chain that :func:`two_link_rhs_lanes` needs.

    Parameters
    ----------
    p : numpy.ndarray, shape (..., k)
        Packed parameters (:func:`passym.chains.simulate.pack`) of a passive two-link chain,
        or a stack of them (one per row).

    Returns
    -------
    numpy.ndarray, shape (..., 8)
        ``M1,1, M1,2, M1,2s, M2,2`` (kg m²) and ``g·G1, g·G1c, g·G2, g·G2c`` (N m), the
        order of :data:`LANE_ROWS`.

    Raises
    ------
    ValueError
        When ``p`` is not a passive two-link chain.
    """
    if not np.all(passive_rows(p, 2)):
        raise ValueError("lane_coefficients needs a passive two-link chain")
    g = p[..., 1]
    rows = (p[..., 2], p[..., 3], p[..., 7], p[..., 5])
    return np.stack(
        (*rows, g * p[..., 10], g * p[..., 12], g * p[..., 11], g * p[..., 13]), axis=-1
    )


@njit(cache=True, error_model="numpy")
def two_link_rhs_lanes(
    Y: npt.NDArray[np.float64], C: npt.NDArray[np.float64], out: npt.NDArray[np.float64]
) -> None:
    """:func:`two_link_rhs` for ``W`` chains side by side (one per SIMD lane).

    Structure-of-arrays layout so that the loop over lanes vectorises (see
    :mod:`passym.numerics.vecmath`).

    Parameters
    ----------
    Y : numpy.ndarray, shape (4, W)
        Column ``l`` is chain ``l``'s ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s).
    C : numpy.ndarray, shape (8, W)
        Column ``l`` is :func:`lane_coefficients` of chain ``l``.
    out : numpy.ndarray, shape (4, W)
        Receives the columns ``[θ̇1, θ̇2, θ̈1, θ̈2]`` (rad/s, rad/s²).
    """
    for lane in range(Y.shape[1]):
        a1, a2 = two_link_accel(
            Y[0, lane], Y[1, lane], Y[2, lane], Y[3, lane], C[0, lane], C[1, lane],
            C[2, lane], C[3, lane], C[4, lane], C[5, lane], C[6, lane], C[7, lane],
        )  # fmt: skip
        out[0, lane] = Y[2, lane]
        out[1, lane] = Y[3, lane]
        out[2, lane] = a1
        out[3, lane] = a2


@njit(cache=True, inline="always", error_model="numpy")
def two_link_accel(
    th1: float,
    th2: float,
    w1: float,
    w2: float,
    m11: float,
    m12c: float,
    m12s: float,
    m22: float,
    g1s: float,
    g1c: float,
    g2s: float,
    g2c: float,
) -> tuple[float, float]:
    """Angular accelerations of one passive two-link chain from its lane coefficients.

    The body of :func:`two_link_rhs_lanes` for one lane, inlined into loops over lanes
    (and into the generated step of :mod:`passym.walkers.lanes_rk`) so that they vectorise.

    Parameters
    ----------
    th1, th2, w1, w2 : float
        ``θ1, θ2`` (rad) and ``θ̇1, θ̇2`` (rad/s).
    m11, m12c, m12s, m22, g1s, g1c, g2s, g2c : float
        :func:`lane_coefficients` of the chain (kg m², N m), in the order of :data:`LANE_ROWS`.

    Returns
    -------
    a1, a2 : float
        ``θ̈1, θ̈2`` (rad/s²).
    """
    s1, c1 = sincos(th1)
    s2, c2 = sincos(th2)
    sd = s1 * c2 - c1 * s2  # sin(θ1 - θ2)
    cd = c1 * c2 + s1 * s2  # cos(θ1 - θ2)
    m12 = m12c * cd + m12s * sd
    n12 = m12c * sd - m12s * cd
    b1 = -(g1s * s1 + g1c * c1) - n12 * w2 * w2
    b2 = -(g2s * s2 + g2c * c2) + n12 * w1 * w1
    inv = 1.0 / (m11 * m22 - m12 * m12)
    return (m22 * b1 - m12 * b2) * inv, (m11 * b2 - m12 * b1) * inv
