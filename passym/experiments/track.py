"""Track coloured pendulum links in a video: each link's angle per frame from its colour.

Notes
-----
**Method.**

1. Every frame is converted to HSV and each link's colour window is thresholded
   (:class:`ColourRange`; red wraps around hue 0). A 3×3 opening removes speckle, and
   connected pieces smaller than ``min_pixels`` or than 10 % of the largest piece are dropped.
   The raw moments (area, Σx, Σy, Σx², Σxy, Σy²) of what is left are kept per frame.
2. **Pivot.** Given, or located from the motion: link 1's blob axis (its principal axis about
   its own centroid) passes through the pivot in every frame, so the pivot is the least-squares
   intersection of those lines over the frames (outlying lines beyond 3 robust σ dropped,
   once). The centre of the circle fitted to link 1's centroids is reported beside it as a
   cross-check (it is biased whenever link 1 is partly hidden, the lines are not).
3. **Angles.** Link 1's angle is the principal axis of its pixels' second moments taken
   *about the pivot*, signed to point at the blob; link i > 1 is the same about its joint,
   the end of link i-1 at the pivot-to-joint distance (given, or the median distance along
   link i-1's axis to where link i's axis crosses it, over frames where the two axes meet at
   more than 20°). ``θ = atan2(Δx, Δy)`` with image y down is the chain convention (absolute
   from the downward vertical, CCW positive as seen with y up); angles are unwrapped in time.
4. **Lost frames.** A link whose blob has fewer than ``min_pixels`` pixels or less than
   ``min_area_fraction`` (default 50 %) of its median area (it left the frame or is hidden)
   is *lost*: its angle is NaN and its ``lost`` flag 1 — never interpolated. A link is lost
   too when the link carrying its joint is lost. A link seen in part (more than the
   fraction, less than all) is still measured, but the cut biases its axis: in the tests a
   bar half hidden by a board or by the frame edge was off by up to ~2.6° (0.8° at the edge);
   ``summary()["partial_frames"]`` counts the frames below 90 % of the median area.

Accuracy (measured in ``tests/test_experiments.py`` on rendered video, 240×240 px): a clean
single pendulum (100 px bar) to ~0.1°; a double pendulum whose link 1 is only ~37 px long to
~0.3° lossless and ~0.9° through MJPG; with sensor noise, motion blur and JPEG on top ~0.2°
(single) and ~1.4° (double, link 1). The codecs' 4:2:0 chroma subsampling puts colour edges
on a 2-pixel grid, which matters most when a short bar lies along a pixel row or column:
about ±0.5 px over its usable length.

Output: :class:`TrackResult` (``to_csv``: columns ``t``, ``theta1``…, ``lost1``… in s, rad and
0/1), and an overlay (video, or a contact sheet when the name ends in ``.png``).
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.files import publish, write_atomic
from .render import AUTO_CODEC, COLOURS

HUE_HALF_WIDTH = 16.0  # deg, half-width of a named colour's hue window
SAT_MIN, VAL_MIN = 90, 60  # 0-255; clutter and motion-blurred edges below these are background


@dataclass(frozen=True)
class ColourRange:
    """An HSV window: hue in degrees (0-360, ``hue_lo > hue_hi`` wraps through 0), S, V 0-255.

    Attributes
    ----------
    name : str
        The spec it came from (a colour name, ``#rrggbb`` or an explicit window).
    hue_lo, hue_hi : float
        Hue window (degrees, 0-360); ``hue_lo > hue_hi`` wraps through 0.
    sat : tuple of int
        Saturation window (0-255).
    val : tuple of int
        Value window (0-255).
    """

    name: str
    hue_lo: float
    hue_hi: float
    sat: tuple[int, int] = (SAT_MIN, 255)
    val: tuple[int, int] = (VAL_MIN, 255)

    def mask(self, hsv: np.ndarray) -> np.ndarray:
        """uint8 mask (255 inside) of an OpenCV HSV image (H in 0-179).

        Parameters
        ----------
        hsv : numpy.ndarray of uint8, shape (h, w, 3)
            Image in OpenCV HSV (H 0-179, S and V 0-255).

        Returns
        -------
        numpy.ndarray of uint8, shape (h, w)
            255 where the pixel is inside the window, else 0.
        """
        lo_h, hi_h = self.hue_lo / 2.0, self.hue_hi / 2.0

        def _rng(a: float, b: float) -> np.ndarray:
            lo = np.array([math.floor(a), self.sat[0], self.val[0]], np.uint8)
            hi = np.array([min(179, math.ceil(b)), self.sat[1], self.val[1]], np.uint8)
            return cv2.inRange(hsv, lo, hi)

        if lo_h <= hi_h:
            return _rng(lo_h, hi_h)
        return cv2.bitwise_or(_rng(lo_h, 179.0), _rng(0.0, hi_h))

    def as_dict(self) -> dict[str, Any]:
        """The window as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            ``name``, ``hue_deg`` ([low, high], degrees), ``sat`` and ``val`` (0-255).
        """
        return {
            "name": self.name,
            "hue_deg": [self.hue_lo, self.hue_hi],
            "sat": list(self.sat),
            "val": list(self.val),
        }


_HEX = re.compile(r"^#?([0-9a-fA-F]{6})$")
_EXPLICIT = re.compile(
    r"^h\s*=\s*([\d.]+)\s*\.\.\s*([\d.]+)"
    r"(?:\s*[;/]\s*s\s*=\s*(\d+)\s*\.\.\s*(\d+))?"
    r"(?:\s*[;/]\s*v\s*=\s*(\d+)\s*\.\.\s*(\d+))?$"
)


def colour_range(spec: str, source: str = "--links") -> ColourRange:
    """A colour window from a name, a picked value or an explicit window.

    Parameters
    ----------
    spec : str
        A name (``red``), a picked value (``#c83232``, hue ± 16°) or an explicit window
        ``h=340..20;s=90..255;v=60..255`` (hue in degrees).
    source : str, optional
        Names the input in error messages.

    Returns
    -------
    ColourRange
        The HSV window.

    Raises
    ------
    InputError
        If ``spec`` is none of these, the picked colour is too grey, or a window is out
        of range.
    """
    text = spec.strip().lower()
    if text in COLOURS:
        hue = COLOURS[text][0]
        return ColourRange(text, (hue - HUE_HALF_WIDTH) % 360, (hue + HUE_HALF_WIDTH) % 360)
    m = _HEX.match(text)
    if m:
        rgb = bytes.fromhex(m.group(1))
        px = np.array([[[rgb[2], rgb[1], rgb[0]]]], np.uint8)
        h, s, v = (int(x) for x in cv2.cvtColor(px, cv2.COLOR_BGR2HSV)[0, 0])
        if s < SAT_MIN + 10:
            raise InputError(
                source,
                spec,
                f"picked colour is too grey to track (saturation {s}"
                f" of 255; need > {SAT_MIN + 10})",
            )
        hue = 2.0 * h
        return ColourRange(
            text,
            (hue - HUE_HALF_WIDTH) % 360,
            (hue + HUE_HALF_WIDTH) % 360,
            (max(SAT_MIN, s // 2), 255),
            (max(VAL_MIN // 2, v // 3), 255),
        )
    m = _EXPLICIT.match(text)
    if m:
        h0, h1 = float(m.group(1)), float(m.group(2))
        if not (0 <= h0 <= 360 and 0 <= h1 <= 360):
            raise InputError(source, spec, "hue must be in 0..360 degrees")
        sat = (int(m.group(3)), int(m.group(4))) if m.group(3) else (SAT_MIN, 255)
        val = (int(m.group(5)), int(m.group(6))) if m.group(5) else (VAL_MIN, 255)
        for lo, hi in (sat, val):
            if not 0 <= lo <= hi <= 255:
                raise InputError(source, spec, "s and v ranges must be LOW..HIGH within 0..255")
        return ColourRange(text, h0, h1, sat, val)
    raise InputError(
        source,
        spec,
        f"not a colour: use a name ({', '.join(COLOURS)}), a picked "
        "value #rrggbb, or h=LOW..HIGH;s=LOW..HIGH;v=LOW..HIGH",
    )


def colour_ranges(specs: str | Sequence[str], source: str = "--links") -> list[ColourRange]:
    """Colour windows from a comma-separated list or a sequence of specs.

    Parameters
    ----------
    specs : str or sequence of str
        Specs as :func:`colour_range` reads them, e.g. ``"red,blue"``; blank ones skipped.
    source : str, optional
        Names the input in error messages.

    Returns
    -------
    list of ColourRange
        One window per spec, in order.

    Raises
    ------
    InputError
        If there is no spec, or one cannot be read.
    """
    items = [s for s in (specs.split(",") if isinstance(specs, str) else specs) if s.strip()]
    if not items:
        raise InputError(source, "", "give at least one link colour, e.g. red,blue")
    return [colour_range(s, source) for s in items]


# -- pixels and moments ----------------------------------------------------------------------
def _pixels(hsv: np.ndarray, rng: ColourRange, min_pixels: int, kernel: np.ndarray) -> np.ndarray:
    """(N, 3) rows (x, y, weight) of one link's blob in an HSV frame.

    The blob is the colour window's mask after a 3×3 opening, keeping the connected pieces of
    at least ``min_pixels`` and 10 % of the largest. Each pixel of the blob grown by one pixel
    whose hue is in the window is weighted by its saturation, ramped from 0 at S = 30 to 1 at
    the window's lower saturation + 60: an edge pixel the bar only partly covers counts in
    proportion, which keeps sub-pixel information that a hard threshold throws away.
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


def _moments(px: np.ndarray) -> np.ndarray:
    """Weighted [area, Σx, Σy, Σx², Σxy, Σy²] of pixel rows (x, y, weight)."""
    x, y, w = px[:, 0], px[:, 1], px[:, 2]
    wx, wy = w * x, w * y
    return np.array([w.sum(), wx.sum(), wy.sum(), (wx * x).sum(), (wx * y).sum(), (wy * y).sum()])


def _central(mom: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centroid (x, y) and covariance (2×2) of the pixels with moments ``mom``."""
    a = mom[0]
    c = mom[1:3] / a
    cov = np.array(
        [
            [mom[3] / a - c[0] ** 2, mom[4] / a - c[0] * c[1]],
            [mom[4] / a - c[0] * c[1], mom[5] / a - c[1] ** 2],
        ]
    )
    return c, cov


def _about(mom: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Second-moment matrix Σ (x−p)(x−p)ᵀ / area of the pixels about point ``p``."""
    c, cov = _central(mom)
    d = c - p
    return cov + np.outer(d, d)


def _major(S: np.ndarray) -> np.ndarray:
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
    e = _major((d * w[:, None]).T @ d)
    if np.dot(e, w @ d) < 0:
        e = -e
    return float(math.atan2(e[0], e[1]))


# -- pivot and joints -------------------------------------------------------------------------
def locate_pivot(moments: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
    """Least-squares intersection of link 1's axis lines (see the module docstring).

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
        c, cov = _central(moments[k])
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
        "method": "axis-line intersection",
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
) -> tuple[float, str]:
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
    method : str
        ``"axis crossing"``, or the blob-extent fallback when the axes never cross at
        more than 20°.

    Raises
    ------
    InputError
        If the links are never seen together.
    """
    est: list[float] = []
    for k in np.flatnonzero(valid):
        u = np.array([math.sin(theta_a[k]), math.cos(theta_a[k])])
        c, cov = _central(mom_b[k])
        e = _major(cov)
        den = u[0] * e[1] - u[1] * e[0]  # sin of the angle between the axes
        if abs(den) < math.sin(math.radians(20)):
            continue
        r = c - pivot_a[k]
        s = (r[0] * e[1] - r[1] * e[0]) / den  # pivot_a + s u lies on b's axis
        if s > 0:
            est.append(s)
    if len(est) >= 3:
        return float(np.median(est)), "axis crossing"
    lengths = [
        math.sqrt(3 * np.linalg.eigvalsh(_about(mom_a[k], pivot_a[k]))[1])
        for k in np.flatnonzero(valid)
    ]
    if not lengths:
        raise InputError(
            "--joint",
            "auto",
            "the links are never seen together; give the pivot-to-joint distance in px",
        )
    return float(np.median(lengths)), "blob extent (links never cross at > 20 deg)"


# -- the tracker -----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TrackResult:
    """Angles per frame: ``theta`` (frames, n) rad with NaN where ``lost`` (frames, n) is set.

    Attributes
    ----------
    video : pathlib.Path
        The video tracked.
    t : numpy.ndarray, shape (frames,)
        Frame times (s), from 0.
    theta : numpy.ndarray, shape (frames, n)
        Absolute link angles (rad, from the downward vertical), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Whether each link was lost in each frame.
    area : numpy.ndarray, shape (frames, n)
        Weighted pixel area of each link's blob (px).
    fps : float
        Frame rate (Hz).
    size : tuple of int
        Frame size (width, height) in px.
    pivot : tuple of float
        Pivot (x, y) in px, y down.
    pivot_info : dict of str to object
        How the pivot was found, with diagnostics.
    joints : tuple of float
        Pivot-to-joint distance of links 1..n-1 (px).
    joint_method : str
        How the joint distances were found.
    colours : tuple of ColourRange
        Colour window of each link.
    extent : tuple of float
        Median length of each link's blob from its pivot (px).
    width : tuple of float
        Median width of each link's bar (px).
    joint_px : numpy.ndarray, shape (frames, n, 2)
        Pivot of each link in each frame (px).
    """

    video: Path
    t: np.ndarray
    theta: np.ndarray
    lost: np.ndarray
    area: np.ndarray  # (frames, n) px of each link's blob
    fps: float
    size: tuple[int, int]
    pivot: tuple[float, float]
    pivot_info: dict[str, Any]
    joints: tuple[float, ...]  # px pivot-to-joint distance of links 1..n-1
    joint_method: str
    colours: tuple[ColourRange, ...]
    extent: tuple[float, ...]  # px, median length of each link's blob from its pivot
    width: tuple[float, ...]  # px, median width of each link's bar
    joint_px: np.ndarray = field(repr=False)  # (frames, n, 2) pivot of each link per frame

    @property
    def n(self) -> int:
        """Number of links.

        Returns
        -------
        int
            ``theta.shape[1]``.
        """
        return int(self.theta.shape[1])

    def to_csv(self) -> str:
        """The angles as CSV text, as :func:`read_csv` reads them.

        Returns
        -------
        str
            Columns ``t`` (s), ``theta1``… (rad, ``nan`` where lost) and ``lost1``… (0/1).
        """
        head = ",".join(
            ["t"]
            + [f"theta{i + 1}" for i in range(self.n)]
            + [f"lost{i + 1}" for i in range(self.n)]
        )
        rows = []
        for t, th, lo in zip(self.t, self.theta, self.lost, strict=True):
            vals = [f"{t:.9g}"] + ["nan" if not math.isfinite(v) else f"{v:.9g}" for v in th]
            rows.append(",".join(vals + [str(int(b)) for b in lo]))
        return head + "\n" + "\n".join(rows) + "\n"

    def summary(self) -> dict[str, Any]:
        """Tracking summary as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            Video, frame count, fps, size, links, colours, pivot (px) and how it was found,
            joint distances (px), link extents and widths (px), lost and partial frame
            counts and median blob areas (px) per link.
        """
        return {
            "video": str(self.video),
            "frames": int(self.t.size),
            "fps": self.fps,
            "size_px": list(self.size),
            "links": self.n,
            "colours": [c.as_dict() for c in self.colours],
            "pivot_px": list(self.pivot),
            "pivot": self.pivot_info,
            "joint_distance_px": list(self.joints),
            "joint_method": self.joint_method,
            "link_extent_px": list(self.extent),
            "link_width_px": list(self.width),
            "lost_frames": [int(v) for v in self.lost.sum(axis=0)],
            "partial_frames": [
                int(((a < 0.9 * np.median(a[a > 0])) & ~lo).sum()) if (a > 0).any() else 0
                for a, lo in zip(self.area.T, self.lost.T, strict=True)
            ],
            "median_area_px": [
                float(np.median(a[a > 0])) if (a > 0).any() else 0.0 for a in self.area.T
            ],
        }


def _open(video: Path) -> cv2.VideoCapture:
    if not video.is_file():
        raise InputError(str(video), "", "no such video file")
    cap = cv2.VideoCapture(str(video))
    if not cap.isOpened():
        raise InputError(str(video), "", "OpenCV cannot open this video")
    return cap


def track_video(
    video: str | os.PathLike[str],
    colours: str | Sequence[str | ColourRange],
    *,
    pivot: ArrayLike | None = None,
    fps: float | None = None,
    joints: list[float] | None = None,
    min_pixels: int = 12,
    min_area_fraction: float = 0.5,
) -> TrackResult:
    """Track one coloured link per entry of ``colours`` (see the module docstring).

    Parameters
    ----------
    video : str or os.PathLike
        Path of the video.
    colours : str or sequence of str or ColourRange
        Colour specs (names, ``#rrggbb`` or explicit windows, comma-separated in a string)
        or :class:`ColourRange` objects, one per link from the pivot outwards.
    pivot : array_like, shape (2,), optional
        (x, y) px with y down, or ``None`` to locate it from the motion.
    fps : float or None, optional
        Frame rate (Hz); default the container's.
    joints : list of float or None, optional
        Pivot-to-joint distances (px) of links 1..n-1; default estimated.
    min_pixels : int, optional
        A blob with fewer pixels is lost.
    min_area_fraction : float, optional
        A blob below this fraction of its median area is lost, in (0, 1).

    Returns
    -------
    TrackResult
        Angles (rad), lost flags and tracking geometry (px) per frame.

    Raises
    ------
    InputError
        If the video cannot be read, a colour is never seen, no frame rate is known, or
        the pivot or a joint cannot be located.
    """
    video = Path(video)
    ranges = [
        c if isinstance(c, ColourRange) else colour_range(c)
        for c in (colours.split(",") if isinstance(colours, str) else colours)
    ]
    n = len(ranges)
    if n == 0:
        raise InputError("--links", "", "give at least one link colour")
    if not 0 < min_area_fraction < 1:
        raise InputError("--min-area", "", f"must be between 0 and 1, got {min_area_fraction}")
    cap = _open(video)
    rate = float(fps) if fps else float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
    if not rate > 0:
        raise InputError(str(video), "fps", "the video does not say its frame rate; give --fps")
    kernel = np.ones((3, 3), np.uint8)
    pix: list[list[np.ndarray]] = []
    size: tuple[int, int] = (0, 0)
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        size = (frame.shape[1], frame.shape[0])
        hsv = cv2.cvtColor(frame, cv2.COLOR_BGR2HSV)
        pix.append([_pixels(hsv, r, min_pixels, kernel) for r in ranges])
    cap.release()
    if not pix:
        raise InputError(str(video), "", "no frames could be read")
    frames = len(pix)
    mom = np.array([[_moments(xy) for xy in row] for row in pix])  # (frames, n, 6)
    area = mom[:, :, 0]
    lost = np.zeros((frames, n), bool)
    width = np.full(n, np.nan)
    for i in range(n):
        seen = area[:, i] > 0
        if not seen.any():
            raise InputError(
                str(video),
                f"link {i + 1}",
                f"colour {ranges[i].name!r} is never "
                "seen; check the colour or pick it from a frame (#rrggbb)",
            )
        med = np.median(area[seen, i])
        lost[:, i] = (area[:, i] < min_pixels) | (area[:, i] < min_area_fraction * med)
        # bar width from the spread across the axis: a bar of width w has variance w^2/12
        across = [
            np.linalg.eigvalsh(_central(mom[k, i])[1])[0] for k in np.flatnonzero(~lost[:, i])
        ]
        if across:
            width[i] = math.sqrt(12 * max(float(np.median(across)), 0.0))
    for i in range(1, n):
        lost[:, i] |= lost[:, i - 1]
    wid = np.nan_to_num(width)
    given = pivot is not None
    if given:
        p = np.asarray(pivot, float)
        pinfo: dict[str, Any] = {"method": "given"}
    else:
        p, pinfo = locate_pivot(mom[:, 0], ~lost[:, 0])
        p, rms = refine_pivot(mom[:, 0], ~lost[:, 0], p)
        pinfo = {
            **pinfo,
            "method": "axis-line intersection, refined by a through-pivot fit",
            "rms_across_axis_px": rms,
        }
    # pass 1 uses every pixel of each blob (it gives the joint distances); pass 2 skips the
    # axle / bearing disc (one bar width) and, on a link that carries another, the bar width
    # before the joint, where the next link's bar may hide this one. (The pivot is located
    # from whole blobs: trimmed ones are shorter and give noisier axis lines.)
    dists: list[float] = []
    method = "none (one link)" if n == 1 else ""
    theta, piv = _angles(pix, lost, p, dists, [(0.0, math.inf)] * n)
    for i in range(1, n):
        if joints is not None and len(joints) >= i:
            d, method = float(joints[i - 1]), "given"
        else:
            d, method = joint_distance(
                mom[:, i - 1], mom[:, i], theta[:, i - 1], piv[:, i - 1], ~lost[:, i]
            )
        dists.append(d)
        theta, piv = _angles(pix, lost, p, dists, [(0.0, math.inf)] * n)
    windows = [(wid[i], dists[i] - wid[i] if i < n - 1 else math.inf) for i in range(n)]
    theta, piv = _angles(pix, lost, p, dists, windows)
    extent = []
    for i in range(n):  # a uniform bar from its pivot to L has <s^2> = L^2 / 3
        seen_k = np.flatnonzero(~lost[:, i])
        ext = [math.sqrt(3 * np.linalg.eigvalsh(_about(mom[k, i], piv[k, i]))[1]) for k in seen_k]
        extent.append(float(np.median(ext)) if ext else float("nan"))
    t = np.arange(frames) / rate
    return TrackResult(
        video,
        t,
        theta,
        lost,
        area,
        rate,
        size,
        (float(p[0]), float(p[1])),
        pinfo,
        tuple(dists),
        method,
        tuple(ranges),
        tuple(extent),
        tuple(float(v) for v in width),
        piv,
    )


def _window(px: np.ndarray, p: np.ndarray, r_min: float, r_max: float) -> np.ndarray:
    """The pixel rows of ``px`` at distance ``r_min``..``r_max`` from ``p`` (all if < 8)."""
    d = px[:, :2] - p
    r2 = np.einsum("ij,ij->i", d, d)
    sel = (r2 >= r_min * r_min) & (r2 <= r_max * r_max)
    return px[sel] if sel.sum() >= 8 else px


def _angles(
    pix: list[list[np.ndarray]],
    lost: np.ndarray,
    p: np.ndarray,
    dists: list[float],
    windows: list[tuple[float, float]],
) -> tuple[np.ndarray, np.ndarray]:
    """Angles (frames, n) and link pivots (frames, n, 2) for the links whose joint distances
    are known (``len(dists) + 1`` of them; the rest stay NaN)."""
    frames, n = lost.shape
    theta = np.full((frames, n), np.nan)
    piv = np.full((frames, n, 2), np.nan)
    piv[:, 0] = p
    for i in range(min(n, len(dists) + 1)):
        if i > 0:
            u = np.column_stack((np.sin(theta[:, i - 1]), np.cos(theta[:, i - 1])))
            piv[:, i] = piv[:, i - 1] + dists[i - 1] * u
        for k in np.flatnonzero(~lost[:, i]):
            theta[k, i] = axis_angle(pix[k][i], piv[k, i], *windows[i])
        theta[:, i] = _unwrap(theta[:, i])
    return theta, piv


def _unwrap(x: np.ndarray) -> np.ndarray:
    """Unwrap the finite samples of ``x`` in order (NaN stay NaN)."""
    out = x.copy()
    ok = np.isfinite(x)
    if ok.any():
        out[ok] = np.unwrap(x[ok])
        # start on the principal branch
        shift = 2 * np.pi * np.round(out[ok][0] / (2 * np.pi))
        out[ok] -= shift
    return out


def read_csv(text: str, source: str = "<angles>") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parse a tracker CSV (``t,theta1..,lost1..``) into (t, theta, lost); lost may be absent.

    Parameters
    ----------
    text : str
        CSV text; blank lines and ``#`` comments are skipped.
    source : str, optional
        Names the input in error messages.

    Returns
    -------
    t : numpy.ndarray, shape (frames,)
        Times (s), increasing.
    theta : numpy.ndarray, shape (frames, n)
        Angles (rad), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Lost flags (also set where an angle is not finite).

    Raises
    ------
    InputError
        On a missing or malformed header, a row of the wrong length, a non-number, or
        times that are not finite and increasing.
    """
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 2:
        raise InputError(source, "", "no data rows")
    head = [h.strip() for h in lines[0].split(",")]
    if not head or head[0] != "t":
        raise InputError(source, "header", f"first column must be 't' (s), got {head[:1]}")
    th_cols = [i for i, h in enumerate(head) if re.fullmatch(r"theta\d+", h)]
    if not th_cols:
        raise InputError(source, "header", "no theta1.. columns (rad)")
    n = len(th_cols)
    expected = [f"theta{i + 1}" for i in range(n)]
    if [head[i] for i in th_cols] != expected:
        raise InputError(source, "header", f"theta columns must be {', '.join(expected)}")
    lost_cols = [head.index(f"lost{i + 1}") if f"lost{i + 1}" in head else None for i in range(n)]
    rows = []
    for ln_no, ln in enumerate(lines[1:], start=2):
        parts = ln.split(",")
        if len(parts) != len(head):
            raise InputError(
                source, f"line {ln_no}", f"has {len(parts)} fields, the header {len(head)}"
            )
        try:
            rows.append([float(v) for v in parts])
        except ValueError:
            raise InputError(source, f"line {ln_no}", "not a number") from None
    data = np.array(rows)
    t = data[:, 0]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(source, "t", "times must be finite and increasing")
    theta = data[:, th_cols]
    lost = np.zeros(theta.shape, bool)
    for i, c in enumerate(lost_cols):
        if c is not None:
            lost[:, i] = data[:, c] != 0
    lost |= ~np.isfinite(theta)
    theta = np.where(lost, np.nan, theta)
    return t, theta, lost


# -- checking by eye -------------------------------------------------------------------------
_GREEN, _RED, _WHITE, _BLACK = (40, 220, 40), (40, 40, 235), (255, 255, 255), (0, 0, 0)


def _annotate(frame: np.ndarray, res: TrackResult, k: int, reach: list[float]) -> np.ndarray:
    img = frame.copy()
    p = np.array(res.pivot)
    for i in range(res.n):
        if res.lost[k, i]:
            continue
        a = res.joint_px[k, i]
        th = res.theta[k, i]
        b = a + reach[i] * np.array([math.sin(th), math.cos(th)])
        cv2.line(
            img,
            tuple(int(round(v)) for v in a),
            tuple(int(round(v)) for v in b),
            _GREEN,
            1,
            cv2.LINE_AA,
        )
        cv2.circle(img, tuple(int(round(v)) for v in a), 3, _GREEN, 1, cv2.LINE_AA)
    cv2.drawMarker(img, (int(round(p[0])), int(round(p[1]))), _WHITE, cv2.MARKER_CROSS, 9, 1)
    # a caption bar above the frame: frame number, time and each link's angle or LOST
    bar = np.zeros((14 * (res.n + 1) + 4, img.shape[1], 3), np.uint8)
    cv2.putText(
        bar,
        f"frame {k}  t = {res.t[k]:.2f} s",
        (4, 13),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.4,
        _WHITE,
        1,
        cv2.LINE_AA,
    )
    for i in range(res.n):
        lab = (
            f"link {i + 1}: LOST"
            if res.lost[k, i]
            else f"link {i + 1}: {math.degrees(res.theta[k, i]):+.1f} deg"
        )
        cv2.putText(
            bar,
            lab,
            (4, 27 + 14 * i),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.4,
            _RED if res.lost[k, i] else _GREEN,
            1,
            cv2.LINE_AA,
        )
    return np.vstack((bar, img))


def _reach(res: TrackResult) -> list[float]:
    return list(res.joints) + [res.extent[-1] if math.isfinite(res.extent[-1]) else 50.0]


def write_overlay(res: TrackResult, out: str | os.PathLike[str], *, sheet_frames: int = 12) -> Path:
    """Draw the tracked axes on the video: a contact sheet (``.png``) or a video.

    Parameters
    ----------
    res : TrackResult
        The tracking result (its video is read again).
    out : str or os.PathLike
        Destination: ``.png`` for a contact sheet of ``sheet_frames`` frames spread over
        the video (lost frames included), else a video with a codec of
        :data:`passym.experiments.render.AUTO_CODEC`.
    sheet_frames : int, optional
        Frames on the contact sheet (a few lost frames are added).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        If the extension is not supported, the video cannot be read, or OpenCV cannot
        write the codec.
    """
    out = Path(out)
    reach = _reach(res)
    cap = _open(res.video)
    ext = out.suffix.lower()
    if ext == ".png":
        total = res.t.size
        pick = set(np.linspace(0, total - 1, min(sheet_frames, total)).round().astype(int))
        lost_idx = np.flatnonzero(res.lost.any(axis=1))
        if lost_idx.size:  # show where tracking gave up, too
            pick |= set(
                lost_idx[
                    np.linspace(0, lost_idx.size - 1, min(3, lost_idx.size)).round().astype(int)
                ]
            )
        picked = sorted(pick)
        tiles = []
        k = 0
        while True:
            ok, frame = cap.read()
            if not ok or k > picked[-1]:
                break
            if k in picked:
                tiles.append(_annotate(frame, res, k, reach))
            k += 1
        cap.release()
        cols = min(4, len(tiles))
        tiles = [
            cv2.copyMakeBorder(tl, 2, 2, 2, 2, cv2.BORDER_CONSTANT, value=(255, 255, 255))
            for tl in tiles
        ]
        blank = np.zeros_like(tiles[0])
        while len(tiles) % cols:
            tiles.append(blank)
        rows = [np.hstack(tiles[r : r + cols]) for r in range(0, len(tiles), cols)]
        ok, buf = cv2.imencode(".png", np.vstack(rows))
        return write_atomic(out, buf.tobytes())
    fourcc = AUTO_CODEC.get(ext)
    if fourcc is None:
        raise InputError(
            str(out),
            "",
            f"overlay must be .png (contact sheet) or a video ({', '.join(AUTO_CODEC)})",
        )
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.stem}.", suffix=ext, dir=out.parent)
    os.close(fd)
    height = res.size[1] + 14 * (res.n + 1) + 4  # the caption bar sits above each frame
    writer = cv2.VideoWriter(tmp, cv2.VideoWriter.fourcc(*fourcc), res.fps, (res.size[0], height))
    try:
        if not writer.isOpened():
            raise InputError(str(out), "", f"this OpenCV build cannot write {fourcc} video")
        k = 0
        while True:
            ok, frame = cap.read()
            if not ok or k >= res.t.size:
                break
            writer.write(_annotate(frame, res, k, reach))
            k += 1
    except BaseException:
        writer.release()
        cap.release()
        Path(tmp).unlink(missing_ok=True)
        raise
    writer.release()
    cap.release()
    publish(tmp, out)
    return out
