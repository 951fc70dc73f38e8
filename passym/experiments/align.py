"""Trials on a common time base, ``t = 0`` at each release, and their mean and spread.

Angles in rad, NaN where no trial sees a sample; times in s from the release.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.optimize import minimize_scalar
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result
from .release import Release
from .trial import Trial

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True, eq=False, repr=False)
class Aligned(Result):
    """Trials on a common time base, ``t = 0`` at each release: ``trials`` (k, m, n) rad.

    Attributes
    ----------
    t : numpy.ndarray, shape (m,)
        Time from the release (s).
    trials : numpy.ndarray, shape (k, m, n)
        Resampled angles of each trial (rad), NaN where not seen.
    rate : float
        Sample rate (Hz).
    release_times : numpy.ndarray, shape (k,)
        Release instants used, on each trial's own clock (s).
    """

    t: np.ndarray
    trials: np.ndarray
    rate: float
    release_times: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def count(self) -> np.ndarray:
        """Number of trials that see each sample, (m, n)."""
        return np.asarray(np.sum(np.isfinite(self.trials), axis=0))

    @property
    def mean(self) -> np.ndarray:
        """Mean over the trials that see each sample.

        Returns
        -------
        numpy.ndarray, shape (m, n)
            Mean angles (rad), NaN where no trial sees the sample.
        """
        c = self.count
        total = np.nansum(self.trials, axis=0)
        return np.where(c > 0, total / np.maximum(c, 1), np.nan)

    @property
    def sd(self) -> np.ndarray:
        """Sample standard deviation over the trials.

        Returns
        -------
        numpy.ndarray, shape (m, n)
            SD of the angles (rad), NaN where fewer than two trials see the sample.
        """
        c = self.count
        ss = np.nansum((self.trials - self.mean) ** 2, axis=0)
        return np.where(c >= 2, np.sqrt(ss / np.maximum(c - 1, 1)), np.nan)

    @override
    def to_dict(self) -> dict[str, Any]:
        """``samples``, ``duration_s``, ``rate_hz`` and each link's ``mean_sd_rad``, the SD
        over trials averaged over time (None where no sample has two trials)."""
        return {
            "samples": int(self.t.size),
            "duration_s": float(self.t[-1]),
            "rate_hz": self.rate,
            "mean_sd_rad": [
                float(np.nanmean(c)) if np.isfinite(c).any() else None for c in self.sd.T
            ],
        }

    def to_frame(self) -> pd.DataFrame:
        """The mean, SD and count over trials per sample.

        Returns
        -------
        pandas.DataFrame
            Columns ``t`` (s) and per link ``mean``, ``sd`` (rad) and ``count``.
        """
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        mean, sd, count = self.mean, self.sd, self.count
        for i in range(self.trials.shape[2]):
            cols[f"mean{i + 1}"] = mean[:, i]
            cols[f"sd{i + 1}"] = sd[:, i]
            cols[f"count{i + 1}"] = count[:, i]
        return pd.DataFrame(cols)


def trial_sampler(tr: Trial) -> Callable[[np.ndarray], np.ndarray]:
    """The angles of ``tr`` at any times, by cubic splines through its valid samples.

    Parameters
    ----------
    tr : Trial
        The trial.

    Returns
    -------
    callable
        ``f(times) -> (len(times), n)`` angles (rad); NaN where the frames either side of a
        time are lost, or outside the record.
    """
    splines: list[tuple[np.ndarray, Any]] = []
    for i in range(tr.n):
        ok = np.isfinite(tr.theta[:, i])
        splines.append(
            (ok, make_interp_spline(tr.t[ok], tr.theta[ok, i], k=3) if ok.sum() >= 4 else None)
        )

    def f(tq: np.ndarray) -> np.ndarray:
        pos = (tq - tr.t[0]) * tr.rate  # fractional frame index
        inside = (pos >= 0) & (pos <= tr.t.size - 1)
        lo = np.clip(np.floor(pos).astype(int), 0, tr.t.size - 1)
        hi = np.clip(lo + 1, 0, tr.t.size - 1)
        out = np.full((tq.size, tr.n), np.nan)
        for i, (ok, spl) in enumerate(splines):
            if spl is not None:
                good = inside & ok[lo] & ok[hi]
                out[good, i] = spl(tq[good])
        return out

    return f


def align(
    trials: list[Trial],
    releases: list[Release],
    *,
    rate: float | None = None,
    duration: float | None = None,
    refine: float | None = 1.0,
) -> Aligned:
    """Resample every trial at ``t_release + k / rate`` (cubic spline through its valid
    samples; a sample whose neighbouring frames are lost stays NaN), up to the shortest
    record (or ``duration``).

    With ``refine`` (s) and two trials or more, the release instants are then refined
    *relative to each other*: each trial is shifted (by at most one frame) to best match the
    mean of the others over the first ``refine`` s, where the motion is fastest and the
    trials most alike, and the shifts are re-centred so that their mean is zero (the common
    zero stays the mean detected release). A release found from its first few frames is good
    to ~0.1 frame; this brings the trials together to a few hundredths of a frame.

    Parameters
    ----------
    trials : list of Trial
        The trials, all with the same number of links.
    releases : list of Release
        One per trial, from :func:`detect_release`.
    rate : float or None, optional
        Output rate (Hz); default the first trial's frame rate.
    duration : float or None, optional
        Longest span kept after the release (s).
    refine : float or None, optional
        Length of the start of the record matched between trials (s); None or 0 skips
        the refinement.

    Returns
    -------
    Aligned
        The resampled trials and the release instants used.

    Raises
    ------
    InputError
        If there are no trials, their link counts differ, or they share fewer than 16
        samples after the release.
    """
    if not trials:
        raise InputError("trials", "", "give at least one trial")
    n = trials[0].n
    for tr in trials:
        if tr.n != n:
            raise InputError(tr.source, "header", f"has {tr.n} links, {trials[0].source} {n}")
    rate = rate or trials[0].rate
    span = min(tr.t[-1] - r.time for tr, r in zip(trials, releases, strict=True)) - 1.0 / rate
    if duration is not None:
        span = min(span, duration)
    if span * rate < 16:
        raise InputError("trials", "", f"only {span:.2f} s after release in common; need more")
    m = int(math.floor(span * rate + 1e-9)) + 1
    t = np.arange(m) / rate
    samplers = [trial_sampler(tr) for tr in trials]
    starts = np.array([r.time for r in releases], float)
    out = np.stack([f(t + s0) for f, s0 in zip(samplers, starts, strict=True)])
    k = len(trials)
    if refine and k >= 2:
        w = t <= refine
        dt = 1.0 / rate
        for _ in range(2):
            shifts = np.zeros(k)
            for j in range(k):
                others = np.nanmean(np.delete(out[:, w], j, axis=0), axis=0)

                def cost(
                    d: float, j: int = j, others: np.ndarray = others, s0: float = starts[j]
                ) -> float:
                    diff = samplers[j](t[w] + s0 + d) - others
                    return float(np.nanmean(diff**2)) if np.isfinite(diff).any() else 0.0

                shifts[j] = minimize_scalar(
                    cost, bounds=(-dt, dt), method="bounded", options={"xatol": 1e-6 * dt}
                ).x
            starts += shifts - shifts.mean()
            out = np.stack([f(t + s0) for f, s0 in zip(samplers, starts, strict=True)])
    return Aligned(t, out, float(rate), starts)
