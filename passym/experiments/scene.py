"""The picture of a chain: the wall behind it, the bars, weights, joints and axle, a board.

Drawing happens on a supersampled canvas (``ss`` canvas pixels per output pixel a side) in
OpenCV fixed point (:data:`SHIFT` fractional bits) and is then reduced, which anti-aliases
the edges. Output pixels are x to the right, y down (see :mod:`passym.experiments.render`
for the geometry). ``geo`` is the picture's geometry: ``ss``, ``scale`` (px/m), ``width``
(bar width, px), ``pivot`` (px), ``lengths`` (m), ``bgr`` (one colour per link) and
``occluder`` (a board's box in px, or None).
"""

from __future__ import annotations

import math
from typing import Any, cast

import cv2
import numpy as np

from ..chains.model import Chain
from .colours import hsv_to_bgr


def link_lengths(chain: Chain) -> tuple[list[float], float]:
    """Drawn length of every link and the chain's total reach.

    Parameters
    ----------
    chain : Chain
        The chain drawn (every link but the last has a length).

    Returns
    -------
    lengths : list of float
        Pivot-to-joint length of each link; the last reaches 8 % past its farthest mass or
        rod end (m).
    reach : float
        Their sum (m).
    """
    lengths = []
    for i, link in enumerate(chain.links):
        if i < chain.n - 1:
            # Chain guarantees every link but the last a length
            lengths.append(float(cast(float, link.length)))
        else:
            far = [p.along for p in link.masses] + ([link.rod.length] if link.rod else [])
            lengths.append(max(far) * 1.08 if far else 0.05)
    return lengths, float(sum(lengths))


def background(
    w: int, h: int, ss: int, clutter: int, rng: np.random.Generator, pivot: tuple[float, float]
) -> np.ndarray:
    """The supersampled background: a wall, desaturated clutter and the stand.

    Parameters
    ----------
    w, h : int
        Output frame size (px).
    ss : int
        Supersampling factor.
    clutter : int
        Number of background objects (saturation <= 60, never a link colour).
    rng : numpy.random.Generator
        Draws the clutter.
    pivot : tuple of float
        Pivot (x, y) in output px; the stand's post ends there.

    Returns
    -------
    numpy.ndarray of uint8, shape (h·ss, w·ss, 3)
        The BGR canvas.
    """
    W, H = w * ss, h * ss
    yy = np.linspace(0.0, 1.0, H)[:, None]
    xx = np.linspace(0.0, 1.0, W)[None, :]
    base = 150 + 45 * yy - 20 * xx
    img = np.empty((H, W, 3), np.float32)
    for c, tint in enumerate((0.92, 0.98, 1.04)):  # a warm grey wall
        img[..., c] = base * tint
    img = np.clip(img, 0, 255).astype(np.uint8)
    for _ in range(clutter):
        hue = rng.uniform(0, 360)
        sat = int(rng.uniform(0, 60))
        val = int(rng.uniform(40, 240))
        col = hsv_to_bgr(hue, sat, val)
        kind = rng.integers(3)
        x, y = int(rng.uniform(0, W)), int(rng.uniform(0, H))
        if kind == 0:
            dx, dy = int(rng.uniform(0.05, 0.3) * W), int(rng.uniform(0.05, 0.3) * H)
            cv2.rectangle(img, (x, y), (x + dx, y + dy), col, -1, cv2.LINE_AA)
        elif kind == 1:
            cv2.circle(img, (x, y), int(rng.uniform(0.03, 0.12) * W), col, -1, cv2.LINE_AA)
        else:
            x2, y2 = int(rng.uniform(0, W)), int(rng.uniform(0, H))
            cv2.line(img, (x, y), (x2, y2), col, max(1, int(rng.uniform(1, 4) * ss)), cv2.LINE_AA)
    # the stand: a dark vertical post ending at the pivot, and its clamp
    px, py = pivot[0] * ss, pivot[1] * ss
    cv2.rectangle(
        img, (int(px - 3 * ss), 0), (int(px + 3 * ss), int(py)), (70, 70, 75), -1, cv2.LINE_AA
    )
    return img


SHIFT = 4  # fixed-point bits for sub-pixel drawing
ONE = 1 << SHIFT


def _pt(x: float, y: float) -> tuple[int, int]:
    return int(round(x * ONE)), int(round(y * ONE))


def chain_points(chain: Chain, theta: np.ndarray, geo: dict[str, Any]) -> list[np.ndarray]:
    """Pivot, joints and far end of the chain at ``theta``.

    Parameters
    ----------
    chain : Chain
        The chain.
    theta : numpy.ndarray, shape (n,)
        Link angles (rad).
    geo : dict of str to object
        The picture's geometry (see the module docstring).

    Returns
    -------
    list of numpy.ndarray, shape (2,)
        ``n + 1`` points in output px.
    """
    p = np.array(geo["pivot"], float)
    pts = [p]
    for i, th in enumerate(theta):
        p = p + geo["lengths"][i] * geo["scale"] * np.array([math.sin(th), math.cos(th)])
        pts.append(p)
    return pts


def draw_chain(
    img: np.ndarray,
    chain: Chain,
    theta: np.ndarray,
    geo: dict[str, Any],
    origin: tuple[int, int] = (0, 0),
) -> None:
    """Draw the chain at ``theta`` onto ``img`` (in place), then the board if any.

    A block of ss × ss canvas pixels reduces to one output pixel centred on the block's middle,
    so canvas coordinates are shifted by (ss − 1)/2: output pixel centres then sit at integer
    coordinates, the convention of image moments.

    Parameters
    ----------
    img : numpy.ndarray of uint8
        A supersampled canvas (part of the frame).
    chain : Chain
        The chain drawn (its masses become the lead weights).
    theta : numpy.ndarray, shape (n,)
        The chain's angles in this (sub-)frame (rad).
    geo : dict of str to object
        Geometry of the picture, as for :func:`chain_points`.
    origin : tuple of int, optional
        The canvas's top-left corner in supersampled pixels of the whole frame.
    """
    ss, s = geo["ss"], geo["scale"] * geo["ss"]
    width = geo["width"] * ss
    o = np.array(origin, float) - (ss - 1) / 2.0
    p0 = np.array(geo["pivot"], float) * ss - o
    p = p0.copy()
    heaviest = max((q.mass for link in chain.links for q in link.masses), default=1.0)
    joints: list[np.ndarray] = []
    segments: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for i, th in enumerate(theta):
        u = np.array([math.sin(th), math.cos(th)])  # image direction (y down)
        end = p + geo["lengths"][i] * s * u
        segments.append((p.copy(), end.copy(), u))
        if i < chain.n - 1:
            joints.append(end.copy())
            p = end
    # lead weights sit on the back of the links: dark discs peeking out either side of the bar
    for (a, _, u), link in zip(segments, chain.links, strict=True):
        for q in link.masses:
            c = a + q.along * s * u + q.across * s * np.array([u[1], -u[0]])
            r = width * (0.55 + 0.3 * math.sqrt(q.mass / heaviest))
            cv2.circle(img, _pt(*c), int(round(r * ONE)), (55, 55, 60), -1, cv2.LINE_AA, SHIFT)
    for (a, b, _), bgr in zip(segments, geo["bgr"], strict=True):
        cv2.line(img, _pt(*a), _pt(*b), bgr, max(1, int(round(width))), cv2.LINE_AA, SHIFT)
    for j in joints:  # the small bearing between links
        cv2.circle(
            img, _pt(*j), int(round(0.4 * width * ONE)), (200, 200, 205), -1, cv2.LINE_AA, SHIFT
        )
    r_axle = int(round(0.6 * width * ONE))  # the axle
    cv2.circle(img, _pt(*p0), r_axle, (185, 185, 190), -1, cv2.LINE_AA, SHIFT)
    cv2.circle(img, _pt(*p0), r_axle, (90, 90, 95), max(1, ss), cv2.LINE_AA, SHIFT)
    draw_occluder(img, geo, o)


def draw_occluder(img: np.ndarray, geo: dict[str, Any], o: np.ndarray | None = None) -> None:
    """Draw the board ``geo["occluder"]`` (if any) onto a supersampled canvas, in place.

    Parameters
    ----------
    img : numpy.ndarray of uint8
        The canvas.
    geo : dict of str to object
        The picture's geometry (see the module docstring).
    o : numpy.ndarray, shape (2,), optional
        The canvas origin with the half-block shift of :func:`draw_chain`; default the
        whole frame's.
    """
    if o is None:
        o = np.full(2, -(geo["ss"] - 1) / 2.0)
    if geo["occluder"] is not None:
        x0, y0, x1, y1 = (v * geo["ss"] for v in geo["occluder"])
        cv2.rectangle(
            img,
            _pt(x0 - o[0], y0 - o[1]),
            _pt(x1 - o[0], y1 - o[1]),
            (120, 125, 125),
            -1,
            cv2.LINE_AA,
            SHIFT,
        )


def sweep_box(points: np.ndarray, pad: float, w: int, h: int) -> tuple[int, int, int, int]:
    """The output-px box a drawing needs: around ``points``, padded, clipped to the frame.

    Parameters
    ----------
    points : numpy.ndarray, shape (k, 2)
        Points (output px).
    pad : float
        Margin (px).
    w, h : int
        Frame size (px).

    Returns
    -------
    tuple of int
        ``(x0, y0, x1, y1)``, at least one pixel wide and high.
    """
    x0 = int(max(0, math.floor(points[:, 0].min() - pad)))
    y0 = int(max(0, math.floor(points[:, 1].min() - pad)))
    x1 = int(min(w, math.ceil(points[:, 0].max() + pad)))
    y1 = int(min(h, math.ceil(points[:, 1].max() + pad)))
    return x0, y0, max(x1, x0 + 1), max(y1, y0 + 1)
