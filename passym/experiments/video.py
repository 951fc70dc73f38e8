"""Video files through OpenCV: open one for reading, write one through a temporary sibling.

``codec="auto"`` picks a FourCC from the extension (:data:`AUTO_CODEC`). A writer writes to a
temporary file beside the destination (:func:`passym.core.files.temp_beside`); the caller
moves it into place with :func:`passym.core.files.publish` once every frame is written
(the renderer first reads it back with :func:`check_readable`).
"""

from __future__ import annotations

from pathlib import Path

import cv2

from ..core.errors import InputError
from ..core.files import temp_beside

#: FourCC chosen by ``codec="auto"`` for each container extension.
AUTO_CODEC = {".avi": "MJPG", ".mp4": "mp4v", ".mkv": "FFV1"}


def open_video(video: Path) -> cv2.VideoCapture:
    """An open capture of ``video``; InputError if the file is missing or unreadable.

    Parameters
    ----------
    video : pathlib.Path
        The video file.

    Returns
    -------
    cv2.VideoCapture
        The opened capture (the caller releases it).

    Raises
    ------
    InputError
        If there is no such file or OpenCV cannot open it.
    """
    if not video.is_file():
        raise InputError(str(video), "", "no such video file")
    cap = cv2.VideoCapture(str(video))
    if not cap.isOpened():
        raise InputError(str(video), "", "OpenCV cannot open this video")
    return cap


def open_writer(
    path: Path, codec: str, fps: float, size: tuple[int, int]
) -> tuple[cv2.VideoWriter, Path, str]:
    """A writer of ``size`` (width, height) px frames into a temporary file beside ``path``.

    Parameters
    ----------
    path : pathlib.Path
        The destination (its extension chooses the codec when ``codec`` is ``"auto"``).
    codec : str
        A FourCC or ``"auto"``.
    fps : float
        Frame rate (Hz).
    size : tuple of int
        Frame (width, height) in px.

    Returns
    -------
    writer : cv2.VideoWriter
        The open writer.
    tmp : pathlib.Path
        The temporary file it writes; :func:`passym.core.files.publish` it to ``path``.
    fourcc : str
        The FourCC used.

    Raises
    ------
    InputError
        On an extension without an automatic codec, a FourCC not four characters long, or
        a codec this OpenCV build cannot write.
    """
    ext = path.suffix.lower()
    fourcc = AUTO_CODEC.get(ext) if codec == "auto" else codec
    if fourcc is None:
        raise InputError(
            str(path),
            "",
            f"unknown video extension {ext!r} for codec 'auto' "
            f"(use {', '.join(AUTO_CODEC)}, or name a --codec)",
        )
    if len(fourcc) != 4:
        raise InputError("--codec", fourcc, "a FourCC has exactly four characters, e.g. MJPG")
    tmp = temp_beside(path, ext)
    writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter.fourcc(*fourcc), float(fps), size)
    if not writer.isOpened():
        tmp.unlink(missing_ok=True)
        raise InputError(
            str(path),
            "codec",
            f"this OpenCV build cannot write {fourcc} into "
            f"{ext} files (try .avi with MJPG, .mp4 with mp4v or .mkv with FFV1)",
        )
    return writer, tmp, fourcc


def check_readable(tmp: Path, frames: int, path: Path, fourcc: str) -> None:
    """Refuse (and delete) a written ``tmp`` that does not read back with ``frames`` ± 1 frames.

    Parameters
    ----------
    tmp : pathlib.Path
        The file just written.
    frames : int
        Frames written.
    path : pathlib.Path
        Its destination (named in the error).
    fourcc : str
        The codec used (named in the error).

    Raises
    ------
    InputError
        If OpenCV cannot read the file back or counts other frames.
    """
    cap = cv2.VideoCapture(str(tmp))
    ok, _ = cap.read() if cap.isOpened() else (False, None)
    count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if ok else 0
    cap.release()
    if not ok or (count and abs(count - frames) > 1):
        tmp.unlink(missing_ok=True)
        raise InputError(
            str(path),
            "codec",
            f"{fourcc} video written by this OpenCV build "
            "does not read back; choose another codec or extension",
        )
