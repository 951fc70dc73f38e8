"""Where link 1 hangs and where each further link is jointed, from the blobs' moments.

Moments are the per-frame raw moments of :mod:`passym.experiments.blobs` (px, y down); see
:mod:`passym.experiments.track` for the method.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..core.errors import InputError
from .blobs import central_moments, major_axis, moments_about
from .tracked import JointMethod, PivotMethod


def locate_pivot(moments: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
    """Least-squares intersection of link 1's axis lines (see :mod:`passym.experiments.track`).

    Parameters
    ----------
    moments : numpy.ndarray, shape (frames, 6)
        Weighted raw moments of link 1 (area, Σx, Σy, Σx², Σxy, Σy²; px).
    valid : numpy.ndarray of bool, shape (frames,)
        Frames where link 1 is seen.

    Returns
    -------
    pivot : numpy.ndarray, shape (2,)
        The pivot (x, y) in px, y down.
    info : dict of str to object
        Diagnostics: lines used, rms distance of the lines from the pivot (px), the axis
        angle spread (deg), and the circle-fit centre of the centroids (px).

    Raises
    ------
    InputError
        If too few frames show an elongated link 1, or it turns less than 4°.
    """
    idx = np.flatnonzero(valid)
    if idx.size < 3:
        raise InputError(
            "--pivot", "auto", "too few frames show link 1 to locate the pivot; give it as X,Y (px)"
        )
    cs_l: list[np.ndarray] = []
    es_l: list[np.ndarray] = []
    for k in idx:
        c, cov = central_moments(moments[k])
        w, v = np.linalg.eigh(cov)
        if w[1] < 2.0 * max(w[0], 1e-9):  # not elongated: no reliable axis
            continue
        cs_l.append(c)
        es_l.append(v[:, 1])
    if len(cs_l) < 3:
        raise InputError(
            "--pivot",
            "auto",
            "link 1's blob is not elongated enough to find its axis; give the pivot as X,Y (px)",
        )
    cs, es = np.array(cs_l), np.array(es_l)
    ang = np.unwrap(2 * np.arctan2(es[:, 0], es[:, 1])) / 2
    spread = float(np.degrees(ang.max() - ang.min()))
    if spread < 4.0:
        raise InputError(
            "--pivot",
            "auto",
            f"link 1 turned only {spread:.1f} deg, too little "
            "to locate the pivot from the motion; give it as X,Y (px)",
        )
    use = np.ones(len(cs), bool)
    for _ in range(2):
        P = np.eye(2)[None] - es[:, :, None] * es[:, None, :]  # projectors across each line
        A = P[use].sum(axis=0)
        b = np.einsum("kij,kj->i", P[use], cs[use])
        p = np.linalg.solve(A, b)
        d = np.abs(es[:, 0] * (p[1] - cs[:, 1]) - es[:, 1] * (p[0] - cs[:, 0]))
        med = np.median(d[use])
        mad = 1.4826 * np.median(np.abs(d[use] - med)) + 1e-6
        use = d <= med + 3 * mad
    # cross-check: circle through the centroids (algebraic fit)
    x, y = cs[:, 0], cs[:, 1]
    M = np.column_stack((x, y, np.ones_like(x)))
    sol, *_ = np.linalg.lstsq(M, x**2 + y**2, rcond=None)
    centre = [sol[0] / 2, sol[1] / 2]
    info = {
        "method": PivotMethod.AXIS_LINES,
        "lines": int(use.sum()),
        "rms_line_distance_px": float(np.sqrt(np.mean(d[use] ** 2))),
        "axis_spread_deg": spread,
        "circle_fit_centre_px": [float(v) for v in centre],
    }
    return p, info


def refine_pivot(
    moments: np.ndarray, valid: np.ndarray, p0: np.ndarray
) -> tuple[np.ndarray, float]:
    """The point p minimising Σ_k λ_min(S_k(p)).

    That is the pixels' summed squared distance from the best line *through p* in each
    frame (every link-1 axis passes through the pivot).

    Parameters
    ----------
    moments : numpy.ndarray, shape (frames, 6)
        Weighted raw moments of link 1 (px).
    valid : numpy.ndarray of bool, shape (frames,)
        Frames where link 1 is seen.
    p0 : numpy.ndarray, shape (2,)
        Starting point (px).

    Returns
    -------
    pivot : numpy.ndarray, shape (2,)
        The refined pivot (px); ``p0`` with fewer than three usable frames.
    rms : float
        RMS across-axis distance of the pixels (px; NaN with fewer than three frames).
    """
    from scipy.optimize import minimize

    m = moments[valid & (moments[:, 0] > 0)]
    if m.shape[0] < 3:
        return p0, float("nan")
    a = m[:, 0]

    def _cost(p: np.ndarray) -> float:
        sxx = m[:, 3] - 2 * p[0] * m[:, 1] + a * p[0] ** 2
        sxy = m[:, 4] - p[0] * m[:, 2] - p[1] * m[:, 1] + a * p[0] * p[1]
        syy = m[:, 5] - 2 * p[1] * m[:, 2] + a * p[1] ** 2
        tr, det = sxx + syy, sxx * syy - sxy**2
        lam = tr / 2 - np.sqrt(np.maximum(tr**2 / 4 - det, 0.0))
        return float(lam.sum())

    res = minimize(
        _cost,
        np.asarray(p0, float),
        method="Nelder-Mead",
        options={"xatol": 1e-4, "fatol": 1e-9 * _cost(p0), "maxiter": 400},
    )
    return res.x, float(math.sqrt(max(res.fun, 0.0) / a.sum()))


def joint_distance(
    mom_a: np.ndarray,
    mom_b: np.ndarray,
    theta_a: np.ndarray,
    pivot_a: np.ndarray,
    valid: np.ndarray,
) -> tuple[float, JointMethod]:
    """Pivot-to-joint distance (px) of link a from where link b's axis crosses link a's axis.

    Parameters
    ----------
    mom_a, mom_b : numpy.ndarray, shape (frames, 6)
        Weighted raw moments of links a and b (px).
    theta_a : numpy.ndarray, shape (frames,)
        Angles of link a (rad).
    pivot_a : numpy.ndarray, shape (frames, 2)
        Pivot of link a in each frame (px).
    valid : numpy.ndarray of bool, shape (frames,)
        Frames where both links are seen.

    Returns
    -------
    distance : float
        Median pivot-to-joint distance (px).
    method : JointMethod
        ``AXIS_CROSSING``, or ``BLOB_EXTENT`` when the axes never cross at more than 20°.

    Raises
    ------
    InputError
        If the links are never seen together.
    """
    est: list[float] = []
    for k in np.flatnonzero(valid):
        u = np.array([math.sin(theta_a[k]), math.cos(theta_a[k])])
        c, cov = central_moments(mom_b[k])
        e = major_axis(cov)
        den = u[0] * e[1] - u[1] * e[0]  # sin of the angle between the axes
        if abs(den) < math.sin(math.radians(20)):
            continue
        r = c - pivot_a[k]
        s = (r[0] * e[1] - r[1] * e[0]) / den  # pivot_a + s u lies on b's axis
        if s > 0:
            est.append(s)
    if len(est) >= 3:
        return float(np.median(est)), JointMethod.AXIS_CROSSING
    lengths = [
        math.sqrt(3 * np.linalg.eigvalsh(moments_about(mom_a[k], pivot_a[k]))[1])
        for k in np.flatnonzero(valid)
    ]
    if not lengths:
        raise InputError(
            "--joint",
            "auto",
            "the links are never seen together; give the pivot-to-joint distance in px",
        )
    return float(np.median(lengths)), JointMethod.BLOB_EXTENT
