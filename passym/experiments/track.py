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
   ``to_dict()["partial_frames"]`` counts the frames below 90 % of the median area.

Accuracy (measured in ``tests/test_experiments.py`` on rendered video, 240×240 px): a clean
single pendulum (100 px bar) to ~0.1°; a double pendulum whose link 1 is only ~37 px long to
~0.3° lossless and ~0.9° through MJPG; with sensor noise, motion blur and JPEG on top ~0.2°
(single) and ~1.4° (double, link 1). The codecs' 4:2:0 chroma subsampling puts colour edges
on a 2-pixel grid, which matters most when a short bar lies along a pixel row or column:
about ±0.5 px over its usable length.

Output: :class:`~passym.experiments.tracked.TrackResult` (``to_csv``: columns ``t``,
``theta1``…, ``lost1``… in s, rad and 0/1), and an overlay to check it by eye
(:func:`~passym.experiments.overlay.write_overlay`: a video, or a contact sheet when the name
ends in ``.png``).

The pieces live in their own modules: colour windows (:mod:`~passym.experiments.colours`),
blob pixels and moments (:mod:`~passym.experiments.blobs`), pivot and joints
(:mod:`~passym.experiments.pivot`), the angle file (:mod:`~passym.experiments.angles_csv`);
their public names stay importable from here.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from .angles_csv import angles_csv, read_csv
from .blobs import axis_angle, blob_pixels, central_moments, moments_about, raw_moments
from .colours import HUE_HALF_WIDTH, SAT_MIN, VAL_MIN, ColourRange, colour_range, colour_ranges
from .overlay import write_overlay
from .pivot import joint_distance, locate_pivot, refine_pivot
from .tracked import JointMethod, PivotMethod, TrackResult
from .video import open_video

__all__ = [
    "HUE_HALF_WIDTH",
    "SAT_MIN",
    "VAL_MIN",
    "ColourRange",
    "JointMethod",
    "PivotMethod",
    "TrackResult",
    "angles_csv",
    "axis_angle",
    "colour_range",
    "colour_ranges",
    "joint_distance",
    "locate_pivot",
    "read_csv",
    "refine_pivot",
    "track",
    "track_video",
    "write_overlay",
]


def track(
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
    cap = open_video(video)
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
        pix.append([blob_pixels(hsv, r, min_pixels, kernel) for r in ranges])
    cap.release()
    if not pix:
        raise InputError(str(video), "", "no frames could be read")
    frames = len(pix)
    mom = np.array([[raw_moments(xy) for xy in row] for row in pix])  # (frames, n, 6)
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
            np.linalg.eigvalsh(central_moments(mom[k, i])[1])[0]
            for k in np.flatnonzero(~lost[:, i])
        ]
        if across:
            width[i] = math.sqrt(12 * max(float(np.median(across)), 0.0))
    for i in range(1, n):
        lost[:, i] |= lost[:, i - 1]
    wid = np.nan_to_num(width)
    given = pivot is not None
    if given:
        p = np.asarray(pivot, float)
        pinfo: dict[str, Any] = {"method": PivotMethod.GIVEN}
    else:
        p, pinfo = locate_pivot(mom[:, 0], ~lost[:, 0])
        p, rms = refine_pivot(mom[:, 0], ~lost[:, 0], p)
        pinfo = {
            **pinfo,
            "method": PivotMethod.REFINED,
            "rms_across_axis_px": rms,
        }
    # pass 1 uses every pixel of each blob (it gives the joint distances); pass 2 skips the
    # axle / bearing disc (one bar width) and, on a link that carries another, the bar width
    # before the joint, where the next link's bar may hide this one. (The pivot is located
    # from whole blobs: trimmed ones are shorter and give noisier axis lines.)
    dists: list[float] = []
    method = JointMethod.NONE
    theta, piv = _angles(pix, lost, p, dists, [(0.0, math.inf)] * n)
    for i in range(1, n):
        if joints is not None and len(joints) >= i:
            d, method = float(joints[i - 1]), JointMethod.GIVEN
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
        ext = [
            math.sqrt(3 * np.linalg.eigvalsh(moments_about(mom[k, i], piv[k, i]))[1])
            for k in seen_k
        ]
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


#: The former name of :func:`track`.
track_video = track
