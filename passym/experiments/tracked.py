"""What the tracker found in a video: angles per frame, lost flags and the tracking geometry.

Angles are absolute link angles in rad (chain convention: from the downward vertical, CCW
positive), NaN where the link is lost; geometry is in px with image y down.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from typing_extensions import override

from ..core.results import Result, jsonable
from .angles_csv import angles_csv
from .colours import ColourRange

if TYPE_CHECKING:
    import pandas as pd


class PivotMethod(enum.StrEnum):
    """How the pivot was found (``pivot_info["method"]``)."""

    GIVEN = "given"
    AXIS_LINES = "axis-line intersection"
    REFINED = "axis-line intersection, refined by a through-pivot fit"


class JointMethod(enum.StrEnum):
    """How the pivot-to-joint distances were found."""

    NONE = "none (one link)"
    GIVEN = "given"
    AXIS_CROSSING = "axis crossing"
    BLOB_EXTENT = "blob extent (links never cross at > 20 deg)"


@dataclass(frozen=True, eq=False, repr=False)
class TrackResult(Result):
    """Angles per frame: ``theta`` (frames, n) rad with NaN where ``lost`` (frames, n) is set.

    Attributes
    ----------
    video : pathlib.Path
        The video tracked.
    t : numpy.ndarray, shape (frames,)
        Frame times (s), from 0.
    theta : numpy.ndarray, shape (frames, n)
        Absolute link angles (rad), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Whether each link was lost in each frame.
    area : numpy.ndarray, shape (frames, n)
        Weighted pixel area of each link's blob (px).
    fps : float
        Frame rate (Hz).
    size : tuple of int
        Frame size (width, height) in px.
    pivot : tuple of float
        Pivot (x, y) in px.
    pivot_info : dict of str to object
        How the pivot was found (``method``, a :class:`PivotMethod`), with diagnostics.
    joints : tuple of float
        Pivot-to-joint distance of links 1..n-1 (px).
    joint_method : JointMethod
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
    area: np.ndarray
    fps: float
    size: tuple[int, int]
    pivot: tuple[float, float]
    pivot_info: dict[str, Any]
    joints: tuple[float, ...]
    joint_method: JointMethod
    colours: tuple[ColourRange, ...]
    extent: tuple[float, ...]
    width: tuple[float, ...]
    joint_px: np.ndarray = field(repr=False)

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.theta.shape[1])

    def to_csv(self) -> str:
        """The angles as the tracker's CSV (:func:`passym.experiments.angles_csv.angles_csv`).

        Returns
        -------
        str
            Columns ``t`` (s), ``theta1``… (rad, ``nan`` where lost) and ``lost1``… (0/1).
        """
        return angles_csv(self.t, self.theta, self.lost)

    @override
    def to_dict(self) -> dict[str, Any]:
        """Video, frames, fps, size, colours, pivot and how it was found, joint distances,
        link extents and widths (px), lost and partial frame counts, median blob areas (px)
        per link. Partial frames: seen, but below 90 % of the median area."""
        return {
            "video": str(self.video),
            "frames": int(self.t.size),
            "fps": self.fps,
            "size_px": list(self.size),
            "links": self.n,
            "colours": [c.to_dict() for c in self.colours],
            "pivot_px": list(self.pivot),
            "pivot": jsonable(self.pivot_info),
            "joint_distance_px": list(self.joints),
            "joint_method": self.joint_method.value,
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

    @override
    def summary(self) -> dict[str, Any]:
        """Frames, fps, links, pivot method and lost frames."""
        return {
            "frames": int(self.t.size),
            "fps": self.fps,
            "links": self.n,
            "pivot": self.pivot_info.get("method"),
            "lost_frames": int(self.lost.any(axis=1).sum()),
        }

    def to_frame(self) -> pd.DataFrame:
        """The angles per frame as a table.

        Returns
        -------
        pandas.DataFrame
            Columns ``t`` (s), ``theta1``… (rad, NaN where lost) and ``lost1``… (bool).
        """
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        cols.update({f"theta{i + 1}": self.theta[:, i] for i in range(self.n)})
        cols.update({f"lost{i + 1}": self.lost[:, i] for i in range(self.n)})
        return pd.DataFrame(cols)
