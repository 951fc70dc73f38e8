"""Where a trial was released: the held angles and the instant the pendulum left them.

See :mod:`passym.experiments.analyse` (Notes, *Release*) for the method. Angles in rad,
times in s on the trial's own clock.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result
from .signals import fill_gaps
from .trial import Trial


class ReleaseMethod(enum.StrEnum):
    """How a release instant was found."""

    REFINED = "threshold crossing, refined by a quadratic departure fit"
    THRESHOLD = "threshold crossing (one frame before the first frame beyond it)"
    NO_HOLD = "no hold period: the trial starts in motion"


@dataclass(frozen=True, repr=False)
class Release(Result):
    """Where a trial's release was found (see :mod:`passym.experiments.analyse`, Notes).

    Attributes
    ----------
    frame : int
        First frame that left the hold value.
    time : float
        Refined release instant (s, the trial's clock).
    hold : numpy.ndarray, shape (n,)
        The held angles (rad).
    threshold : float
        Departure threshold used (rad).
    noise : float
        Robust σ of the angles in the hold window (rad).
    found : bool
        Whether a hold period was seen before the motion.
    method : ReleaseMethod
        How ``time`` was found.
    """

    frame: int
    time: float
    hold: np.ndarray
    threshold: float
    noise: float
    found: bool
    method: ReleaseMethod

    @override
    def to_dict(self) -> dict[str, Any]:
        """``frame``, ``time_s``, ``hold_rad``, ``threshold_rad``, ``noise_rad``,
        ``hold_found`` and ``method``."""
        return {
            "frame": self.frame,
            "time_s": self.time,
            "hold_rad": self.hold.tolist(),
            "threshold_rad": self.threshold,
            "noise_rad": self.noise,
            "hold_found": self.found,
            "method": self.method.value,
        }

    @override
    def summary(self) -> dict[str, Any]:
        """Frame, instant (s), whether a hold was found, and the method's name."""
        return {
            "frame": self.frame,
            "time_s": self.time,
            "hold_found": self.found,
            "method": self.method.name,
        }


def detect_release(
    trial: Trial, *, window: float = 0.2, k: float = 6.0, floor: float = math.radians(0.3)
) -> Release:
    """Find the release of ``trial`` (see :mod:`passym.experiments.analyse`, Notes).

    Never raises on a trial without a hold period — it reports ``found=False`` and the
    first frame instead.

    Parameters
    ----------
    trial : Trial
        The recorded release.
    window : float, optional
        Length of the start of the trial searched for the hold (s).
    k : float, optional
        Threshold as a multiple of the noise σ.
    floor : float, optional
        Smallest threshold (rad).

    Returns
    -------
    Release
        Release frame, refined instant (s), held angles (rad) and how they were found.

    Raises
    ------
    InputError
        If the pendulum never leaves its starting angle by more than the threshold.
    """
    t, th = trial.t, trial.theta
    first = max(5, int(round(window * trial.rate)))
    head = fill_gaps(th[:first])
    # noise from second differences: a smooth motion barely moves them, so a trial that is
    # already swinging does not inflate the threshold meant to catch its departure
    d2 = np.diff(head, 2, axis=0)
    d2 = d2[np.isfinite(d2)]
    noise = float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / math.sqrt(6)) if d2.size else 0.0
    thr = max(k * noise, floor)

    def _departure(ref: np.ndarray) -> np.ndarray:
        dv: np.ndarray = np.sqrt(np.nansum((th - ref) ** 2, axis=1))
        dv[~np.isfinite(th).any(axis=1)] = np.nan
        return dv

    start = np.nanmedian(head[:3], axis=0)
    early = np.flatnonzero(np.nan_to_num(_departure(start)[:first], nan=0.0) > thr)
    still = int(early[0]) if early.size else first  # frames held still at the start
    if still < 3:
        return Release(
            0,
            float(t[0]),
            th[0].copy(),
            thr,
            noise,
            False,
            ReleaseMethod.NO_HOLD,
        )
    hold = np.nanmedian(th[:still], axis=0)
    hold = np.where(np.isfinite(hold), hold, start)
    dev = _departure(hold)
    above = np.nan_to_num(dev, nan=0.0) > thr
    run3 = above[:-2] & above[1:-1] & above[2:]
    starts = np.flatnonzero(run3)
    if starts.size == 0:
        raise InputError(
            trial.source,
            "theta",
            "the pendulum never leaves its starting angle "
            f"by more than {math.degrees(thr):.2f} deg",
        )
    kr = int(starts[0])
    # refine: D = A max(t - t_r, 0)^2 on the frames around the release, D below 0.15 rad
    hi = kr
    while hi + 1 < t.size and np.isfinite(dev[hi + 1]) and dev[hi + 1] < 0.15 and hi - kr < 8:
        hi += 1
    sel = np.arange(max(0, kr - 4), hi + 1)
    sel = sel[np.isfinite(dev[sel])]
    dt = 1.0 / trial.rate
    t_guess = t[kr] - dt
    if sel.size >= 4 and hi > kr:
        a_guess = max(dev[hi], thr) / max((t[hi] - t_guess) ** 2, dt * dt)

        def resid(p: NDArray[np.float64]) -> NDArray[np.float64]:
            res: NDArray[np.float64] = p[0] * np.maximum(t[sel] - p[1], 0.0) ** 2 - dev[sel]
            return res

        fit = least_squares(
            resid,
            [a_guess, t_guess],
            x_scale=[a_guess, dt],
            bounds=([0.0, t[max(0, kr - 4)] - dt], [np.inf, t[kr]]),
        )
        if fit.success:
            return Release(
                kr,
                float(fit.x[1]),
                hold,
                thr,
                noise,
                True,
                ReleaseMethod.REFINED,
            )
    return Release(
        kr,
        float(t_guess),
        hold,
        thr,
        noise,
        True,
        ReleaseMethod.THRESHOLD,
    )
