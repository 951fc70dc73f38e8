"""Check the tracking by eye: the tracked axes drawn on the video's frames.

A contact sheet (``.png``: a dozen frames spread over the video, a few lost ones added) or
a whole video; each frame gets a caption bar above it with the frame number, the time and
each link's angle (degrees) or LOST.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import cv2
import numpy as np

from ..core.errors import InputError
from ..core.files import publish, write_atomic
from .tracked import TrackResult
from .video import AUTO_CODEC, open_video, open_writer

_GREEN, _RED, _WHITE = (40, 220, 40), (40, 40, 235), (255, 255, 255)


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
        :data:`passym.experiments.video.AUTO_CODEC`.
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
    ext = out.suffix.lower()
    if ext != ".png" and ext not in AUTO_CODEC:
        raise InputError(
            str(out),
            "",
            f"overlay must be .png (contact sheet) or a video ({', '.join(AUTO_CODEC)})",
        )
    reach = _reach(res)
    cap = open_video(res.video)
    try:
        if ext == ".png":
            return write_atomic(out, _contact_sheet(cap, res, reach, sheet_frames))
        height = res.size[1] + 14 * (res.n + 1) + 4  # the caption bar sits above each frame
        writer, tmp, _ = open_writer(out, "auto", res.fps, (res.size[0], height))
        try:
            k = 0
            while k < res.t.size:
                ok, frame = cap.read()
                if not ok:
                    break
                writer.write(_annotate(frame, res, k, reach))
                k += 1
        except BaseException:
            writer.release()
            tmp.unlink(missing_ok=True)
            raise
        writer.release()
        return publish(tmp, out)
    finally:
        cap.release()


def _contact_sheet(
    cap: cv2.VideoCapture, res: TrackResult, reach: list[float], sheet_frames: int
) -> bytes:
    """PNG bytes of ``sheet_frames`` frames spread over the video, plus up to 3 lost ones."""
    total = res.t.size
    pick = set(np.linspace(0, total - 1, min(sheet_frames, total)).round().astype(int))
    lost_idx = np.flatnonzero(res.lost.any(axis=1))
    if lost_idx.size:  # show where tracking gave up, too
        pick |= set(
            lost_idx[np.linspace(0, lost_idx.size - 1, min(3, lost_idx.size)).round().astype(int)]
        )
    picked = sorted(pick)
    tiles = []
    k = 0
    while k <= picked[-1]:
        ok, frame = cap.read()
        if not ok:
            break
        if k in picked:
            tiles.append(_annotate(frame, res, k, reach))
        k += 1
    cols = min(4, len(tiles))
    tiles = [
        cv2.copyMakeBorder(tl, 2, 2, 2, 2, cv2.BORDER_CONSTANT, value=(255, 255, 255))
        for tl in tiles
    ]
    blank = np.zeros_like(tiles[0])
    while len(tiles) % cols:
        tiles.append(blank)
    rows = [np.hstack(tiles[r : r + cols]) for r in range(0, len(tiles), cols)]
    _ok, buf = cv2.imencode(".png", np.vstack(rows))
    return bytes(buf.tobytes())
