"""One link's blob in a frame: its pixels, their weighted moments and principal axes.

Pixel rows are ``(x, y, weight)`` in image coordinates (px, y down). Raw moments are the
weighted ``[area, Σx, Σy, Σx², Σxy, Σy²]`` of a blob (px powers), kept per frame so that
the pivot and the axes about any point follow without the pixels.
"""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import numpy as np

from .colours import ColourRange


def blob_pixels(
    hsv: np.ndarray, rng: ColourRange, min_pixels: int, kernel: np.ndarray
) -> np.ndarray:
    """Pixel rows (x, y, weight) of one link's blob in an OpenCV HSV frame.

    The blob is the colour window's mask after a 3×3 opening, keeping the connected pieces of
    at least ``min_pixels`` and 10 % of the largest. Each pixel of the blob grown by one pixel
    whose hue is in the window is weighted by its saturation, ramped from 0 at S = 30 to 1 at
    the window's lower saturation + 60: an edge pixel the bar only partly covers counts in
    proportion, which keeps sub-pixel information that a hard threshold throws away.

    Parameters
    ----------
    hsv : numpy.ndarray of uint8, shape (h, w, 3)
        The frame in OpenCV HSV.
    rng : ColourRange
        The link's colour window.
    min_pixels : int
        Smallest connected piece kept (px).
    kernel : numpy.ndarray of uint8
        Structuring element of the opening and the growth (3×3 ones).

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        The rows; empty when nothing matches.
    """
    mask = cv2.morphologyEx(rng.mask(hsv), cv2.MORPH_OPEN, kernel)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if count <= 1:
        return np.zeros((0, 3))
    areas = stats[1:, cv2.CC_STAT_AREA]
    keep = np.flatnonzero(areas >= max(min_pixels, 0.1 * areas.max())) + 1
    if keep.size == 0:
        return np.zeros((0, 3))
    sel = np.isin(labels, keep) if keep.size < count - 1 else labels > 0
    grown = cv2.dilate(sel.astype(np.uint8), kernel).astype(bool)
    loose = replace(rng, sat=(30, rng.sat[1]), val=(max(20, rng.val[0] // 2), rng.val[1]))
    grown &= loose.mask(hsv) > 0
    ys, xs = np.nonzero(grown)
    s0, s1 = 30.0, float(rng.sat[0] + 60)
    w = np.clip((hsv[ys, xs, 1].astype(float) - s0) / (s1 - s0), 0.0, 1.0)
    return np.column_stack((xs, ys, w)).astype(float)


def raw_moments(px: np.ndarray) -> np.ndarray:
    """Weighted raw moments of pixel rows.

    Parameters
    ----------
    px : numpy.ndarray, shape (N, 3)
        Pixel rows (x, y, weight).

    Returns
    -------
    numpy.ndarray, shape (6,)
        ``[area, Σx, Σy, Σx², Σxy, Σy²]`` (weighted; zeros for no pixels).
    """
    x, y, w = px[:, 0], px[:, 1], px[:, 2]
    wx, wy = w * x, w * y
    return np.array([w.sum(), wx.sum(), wy.sum(), (wx * x).sum(), (wx * y).sum(), (wy * y).sum()])


def central_moments(mom: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centroid and covariance of a blob from its raw moments.

    Parameters
    ----------
    mom : numpy.ndarray, shape (6,)
        Raw moments (area > 0).

    Returns
    -------
    centroid : numpy.ndarray, shape (2,)
        (x, y) px.
    covariance : numpy.ndarray, shape (2, 2)
        px².
    """
    a = mom[0]
    c = mom[1:3] / a
    cov = np.array(
        [
            [mom[3] / a - c[0] ** 2, mom[4] / a - c[0] * c[1]],
            [mom[4] / a - c[0] * c[1], mom[5] / a - c[1] ** 2],
        ]
    )
    return c, cov


def moments_about(mom: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Second-moment matrix of a blob about a point.

    Parameters
    ----------
    mom : numpy.ndarray, shape (6,)
        Raw moments (area > 0).
    p : numpy.ndarray, shape (2,)
        The point (px).

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        ``Σ w (x − p)(x − p)ᵀ / area`` (px²).
    """
    c, cov = central_moments(mom)
    d = c - p
    return cov + np.outer(d, d)


def major_axis(S: np.ndarray) -> np.ndarray:
    """Unit eigenvector of the larger eigenvalue of a symmetric 2×2 matrix.

    Parameters
    ----------
    S : numpy.ndarray, shape (2, 2)
        A second-moment matrix.

    Returns
    -------
    numpy.ndarray, shape (2,)
        The principal axis (sign arbitrary).
    """
    w, v = np.linalg.eigh(S)
    return v[:, int(np.argmax(w))]


def axis_angle(px: np.ndarray, p: np.ndarray, r_min: float = 0.0, r_max: float = math.inf) -> float:
    """Angle (rad, chain convention) of the principal axis of the weighted pixels about ``p``.

    The axis is signed toward the blob and uses the pixels at distance ``r_min``..``r_max``
    from ``p`` (all of them when fewer than 8 fall inside).

    Parameters
    ----------
    px : numpy.ndarray, shape (N, 3)
        Pixel rows (x, y, weight), image coordinates (px, y down).
    p : numpy.ndarray, shape (2,)
        The point the axis goes through (px).
    r_min, r_max : float, optional
        Distance window from ``p`` (px).

    Returns
    -------
    float
        ``atan2(dx, dy)`` of the axis (rad, from the downward vertical); NaN without pixels.
    """
    d = px[:, :2] - p
    w = px[:, 2]
    if r_min > 0 or math.isfinite(r_max):
        r2 = np.einsum("ij,ij->i", d, d)
        sel = (r2 >= r_min * r_min) & (r2 <= r_max * r_max)
        if sel.sum() >= 8:
            d, w = d[sel], w[sel]
    if d.shape[0] == 0 or w.sum() <= 0:
        return float("nan")
    e = major_axis((d * w[:, None]).T @ d)
    if np.dot(e, w @ d) < 0:
        e = -e
    return float(math.atan2(e[0], e[1]))
