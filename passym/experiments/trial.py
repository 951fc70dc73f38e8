"""A recorded release: frame times, link angles and lost flags, from a CSV or the tracker.

Angles in rad (absolute, chain convention), NaN where lost; times in s, one per frame.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result
from .angles_csv import read_csv
from .tracked import TrackResult

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True, eq=False, repr=False)
class Trial(Result):
    """One recorded release: ``theta`` (frames, n) rad, NaN where ``lost``.

    Attributes
    ----------
    source : str
        Where the trial came from (a CSV path or the video).
    t : numpy.ndarray, shape (frames,)
        Frame times (s), evenly spaced.
    theta : numpy.ndarray, shape (frames, n)
        Absolute link angles (rad), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Whether each link was lost in each frame.
    """

    source: str
    t: np.ndarray
    theta: np.ndarray
    lost: np.ndarray

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.theta.shape[1])

    @property
    def rate(self) -> float:
        """Frame rate (Hz) from the median time step."""
        return float(1.0 / np.median(np.diff(self.t)))

    @override
    def to_dict(self) -> dict[str, Any]:
        """``source``, ``frames``, ``rate_hz`` and ``lost_frames`` per link."""
        return {
            "source": self.source,
            "frames": int(self.t.size),
            "rate_hz": self.rate,
            "lost_frames": [int(v) for v in self.lost.sum(axis=0)],
        }

    def to_frame(self) -> pd.DataFrame:
        """The samples as a table.

        Returns
        -------
        pandas.DataFrame
            Columns ``t`` (s), ``theta1``… (rad) and ``lost1``… (bool).
        """
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        cols.update({f"theta{i + 1}": self.theta[:, i] for i in range(self.n)})
        cols.update({f"lost{i + 1}": self.lost[:, i] for i in range(self.n)})
        return pd.DataFrame(cols)


def load_trial(path: str | os.PathLike[str]) -> Trial:
    """Read a tracker CSV (``t,theta1..,lost1..``, s and rad) as a :class:`Trial`.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV written by :mod:`passym.experiments.track`.

    Returns
    -------
    Trial
        The checked trial.

    Raises
    ------
    InputError
        If the file cannot be read, is malformed, has fewer than 16 samples or uneven
        spacing, or loses link 1 in every frame.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(p), "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(str(p), "", f"cannot read file ({exc})") from None
    t, theta, lost = read_csv(text, str(p))
    return checked_trial(Trial(str(p), t, theta, lost))


def trial_from_track(res: TrackResult) -> Trial:
    """A :class:`Trial` from a tracking result in memory (arrays copied).

    Parameters
    ----------
    res : TrackResult
        Output of :func:`passym.experiments.track.track`.

    Returns
    -------
    Trial
        The checked trial, ``source`` the video path.

    Raises
    ------
    InputError
        If it has fewer than 16 samples or uneven spacing, or loses link 1 in every frame.
    """
    return checked_trial(Trial(str(res.video), res.t.copy(), res.theta.copy(), res.lost.copy()))


def checked_trial(tr: Trial) -> Trial:
    """``tr`` if it can be analysed: InputError otherwise.

    Parameters
    ----------
    tr : Trial
        A trial.

    Returns
    -------
    Trial
        ``tr`` itself.

    Raises
    ------
    InputError
        If it has fewer than 16 samples or uneven spacing, or loses link 1 in every frame.
    """
    if tr.t.size < 16:
        raise InputError(tr.source, "", f"only {tr.t.size} samples; need at least 16")
    dt = np.diff(tr.t)
    if np.max(np.abs(dt - np.median(dt))) > 0.05 * np.median(dt):
        raise InputError(tr.source, "t", "samples must be evenly spaced (one per frame)")
    if np.all(tr.lost[:, 0]):
        raise InputError(tr.source, "lost1", "link 1 is lost in every frame")
    return tr
