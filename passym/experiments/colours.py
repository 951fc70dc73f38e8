"""Link colours: the named colours the renderer paints and the HSV windows the tracker looks for.

Hue in degrees (0-360), saturation and value 0-255. OpenCV stores hue halved (0-179); the
conversion happens here only. A window with ``hue_lo > hue_hi`` wraps through 0 (red).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result

#: Named link colours: hue (degrees, 0-360), saturation and value (0-255) as rendered.
#: The tracker's default HSV windows are centred on these hues.
COLOURS: dict[str, tuple[float, int, int]] = {
    "red": (0.0, 220, 210),
    "orange": (28.0, 230, 235),
    "yellow": (55.0, 220, 225),
    "green": (125.0, 210, 170),
    "cyan": (185.0, 220, 200),
    "blue": (225.0, 220, 210),
    "purple": (272.0, 190, 180),
    "magenta": (315.0, 210, 210),
}


def hsv_to_bgr(hue_deg: float, sat: int, val: int) -> tuple[int, int, int]:
    """One HSV colour (hue in degrees, S and V 0-255) as an 8-bit BGR triple.

    Parameters
    ----------
    hue_deg : float
        Hue (degrees, 0-360).
    sat : int
        Saturation (0-255).
    val : int
        Value (0-255).

    Returns
    -------
    tuple of int
        ``(blue, green, red)``, each 0-255.
    """
    px = np.array([[[int(round(hue_deg / 2.0)) % 180, sat, val]]], dtype=np.uint8)
    b, g, r = cv2.cvtColor(px, cv2.COLOR_HSV2BGR)[0, 0]
    return int(b), int(g), int(r)


def colour_bgr(name: str, source: str = "--colours") -> tuple[int, int, int]:
    """BGR of a named colour (see :data:`COLOURS`); an unknown name is an InputError.

    Parameters
    ----------
    name : str
        A key of :data:`COLOURS` (case and surrounding spaces ignored).
    source : str, optional
        Names the input in error messages.

    Returns
    -------
    tuple of int
        ``(blue, green, red)``, each 0-255.

    Raises
    ------
    InputError
        If the name is not in :data:`COLOURS`.
    """
    key = name.strip().lower()
    if key not in COLOURS:
        raise InputError(source, name, f"unknown colour (use one of {', '.join(COLOURS)})")
    return hsv_to_bgr(*COLOURS[key])


HUE_HALF_WIDTH = 16.0  # deg, half-width of a named colour's hue window
SAT_MIN, VAL_MIN = 90, 60  # 0-255; clutter and motion-blurred edges below these are background


@dataclass(frozen=True, repr=False)
class ColourRange(Result):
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

    @override
    def to_dict(self) -> dict[str, Any]:
        """``name``, ``hue_deg`` ([low, high]), ``sat`` and ``val`` (0-255)."""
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
