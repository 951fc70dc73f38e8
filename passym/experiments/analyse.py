"""Measured pendulum angles against the model (thesis §3.1.3.2 and §3.1.4.2).

Pipeline, as in the thesis: several releases of one system are **aligned** on their release
instants, **averaged** (with the spread between trials), **filtered** with a zero-lag
Butterworth low-pass (2nd order at 6 Hz by default), their **spectral peak** is found with an
uncertainty, and the **model** released from the measured release state is compared with the
measurement over time.

Conventions: angles in rad (absolute from the downward vertical, CCW positive), time in s,
frequencies in Hz. A trial is what :mod:`passym.experiments.track` writes (``t``,
``theta1``…, ``lost1``…); lost samples are NaN and stay NaN through every step but the
filter, which bridges them by linear interpolation and puts the NaN back afterwards.

Notes
-----
**Choices worth knowing.**

* **Release.** The hold value is the median of the still frames among the first ``window``
  s; the departure ``D(t) = |θ(t) − θ_hold|`` (all links) must exceed ``max(k·σ, floor)`` for
  three frames in a row (σ: the noise, from the robust spread of the second differences in
  that window; fewer than three still frames means the trial starts in motion). The frame-level release is the first of those
  frames; the *instant* is refined by fitting ``D = A·max(t − t_r, 0)²`` — released from
  rest, the departure starts quadratically — to the frames around it, which places t_r to a
  fraction of a frame.
* **Alignment.** Trials are resampled on the release (cubic splines), then shifted against
  each other (at most a frame) to match over the first second, keeping the mean release.
* **Filter.** ``scipy.signal.sosfiltfilt`` runs the Butterworth filter forward and backward:
  no lag, but the magnitude response is the square of the filter's (−6 dB at the cutoff).
* **Spectral peak.** Periodogram (Hann window, mean removed, zero-padded ×8) of the aligned
  record from release; the peak is refined by a parabola through the log power. Its
  uncertainty is the **spread over trials** (sample standard deviation of the per-trial
  peaks) when there are two trials or more, else **half the bin width** 1/(2T) of the
  unpadded record. Both are always reported. (Half the bin of a 12 s record is 0.042 Hz — the
  size of the thesis's ±0.04 Hz.)
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import make_interp_spline
from scipy.optimize import least_squares
from scipy.signal import butter, find_peaks, periodogram, sosfiltfilt

from ..chains.coefficients import ChainCoefficients, coefficients
from ..chains.frequencies import equilibrium
from ..chains.model import Chain
from ..chains.simulate import chain_rhs, pack
from ..chains.torques import PASSIVE, TorqueModel
from ..core.errors import InputError
from ..numerics import solve_dense
from .track import TrackResult, read_csv

if TYPE_CHECKING:
    from .friction import FrictionFit


# -- trials ----------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Trial:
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
        """Number of links.

        Returns
        -------
        int
            ``theta.shape[1]``.
        """
        return int(self.theta.shape[1])

    @property
    def rate(self) -> float:
        """Frame rate (Hz) from the median time step.

        Returns
        -------
        float
            ``1 / median(diff(t))`` (Hz).
        """
        return float(1.0 / np.median(np.diff(self.t)))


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
    return _checked(Trial(str(p), t, theta, lost))


def trial_from_track(res: TrackResult) -> Trial:
    """A :class:`Trial` from a tracking result in memory (arrays copied).

    Parameters
    ----------
    res : TrackResult
        Output of :func:`passym.experiments.track.track_video`.

    Returns
    -------
    Trial
        The checked trial, ``source`` the video path.

    Raises
    ------
    InputError
        If it has fewer than 16 samples or uneven spacing, or loses link 1 in every frame.
    """
    return _checked(Trial(str(res.video), res.t.copy(), res.theta.copy(), res.lost.copy()))


def _checked(tr: Trial) -> Trial:
    if tr.t.size < 16:
        raise InputError(tr.source, "", f"only {tr.t.size} samples; need at least 16")
    dt = np.diff(tr.t)
    if np.max(np.abs(dt - np.median(dt))) > 0.05 * np.median(dt):
        raise InputError(tr.source, "t", "samples must be evenly spaced (one per frame)")
    if np.all(tr.lost[:, 0]):
        raise InputError(tr.source, "lost1", "link 1 is lost in every frame")
    return tr


# -- release ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Release:
    """Where a trial's release was found (see the module docstring).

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
    method : str
        How ``time`` was found.
    """

    frame: int  # first frame that left the hold value
    time: float  # s, refined release instant
    hold: np.ndarray  # rad, the held angles
    threshold: float  # rad
    noise: float  # rad, robust σ in the hold window
    found: bool  # a hold period was seen before the motion
    method: str

    def as_dict(self) -> dict[str, Any]:
        """The release as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            ``frame``, ``time_s``, ``hold_rad``, ``threshold_rad``, ``noise_rad``,
            ``hold_found`` and ``method``.
        """
        return {
            "frame": self.frame,
            "time_s": self.time,
            "hold_rad": self.hold.tolist(),
            "threshold_rad": self.threshold,
            "noise_rad": self.noise,
            "hold_found": self.found,
            "method": self.method,
        }


def _fill(x: np.ndarray) -> np.ndarray:
    """Linear interpolation over NaN (nearest value beyond the ends), column by column."""
    out = np.array(x, float, copy=True)
    idx = np.arange(out.shape[0])
    for col in out.T if out.ndim == 2 else [out]:
        ok = np.isfinite(col)
        if ok.any() and not ok.all():
            col[~ok] = np.interp(idx[~ok], idx[ok], col[ok])
    return out


def detect_release(
    trial: Trial, *, window: float = 0.2, k: float = 6.0, floor: float = math.radians(0.3)
) -> Release:
    """Find the release of ``trial`` (see the module docstring).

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
    head = _fill(th[:first])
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
            "no hold period: the trial starts in motion",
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
                "threshold crossing, refined by a quadratic departure fit",
            )
    return Release(
        kr,
        float(t_guess),
        hold,
        thr,
        noise,
        True,
        "threshold crossing (one frame before the first frame beyond it)",
    )


# -- alignment and averaging -----------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Aligned:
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
    release_times: np.ndarray = field(default_factory=lambda: np.zeros(0))  # s, as used

    @property
    def count(self) -> np.ndarray:
        """Number of trials that see each sample.

        Returns
        -------
        numpy.ndarray of int, shape (m, n)
            Finite samples over the trials.
        """
        count: np.ndarray = np.sum(np.isfinite(self.trials), axis=0)
        return count

    @property
    def mean(self) -> np.ndarray:
        """Mean over the trials that see each sample (NaN where none does).

        Returns
        -------
        numpy.ndarray, shape (m, n)
            Mean angles (rad).
        """
        c = self.count
        total = np.nansum(self.trials, axis=0)
        return np.where(c > 0, total / np.maximum(c, 1), np.nan)

    @property
    def sd(self) -> np.ndarray:
        """Sample standard deviation over trials (NaN with fewer than two).

        Returns
        -------
        numpy.ndarray, shape (m, n)
            Standard deviation of the angles (rad).
        """
        c = self.count
        ss = np.nansum((self.trials - self.mean) ** 2, axis=0)
        return np.where(c >= 2, np.sqrt(ss / np.maximum(c - 1, 1)), np.nan)


def _sampler(tr: Trial) -> Callable[[np.ndarray], np.ndarray]:
    """``f(times) -> (len, n)`` angles of ``tr`` by cubic splines through its valid samples;
    NaN where the frames either side of a time are lost (or outside the record)."""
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
    samplers = [_sampler(tr) for tr in trials]
    starts = np.array([r.time for r in releases], float)
    out = np.stack([f(t + s0) for f, s0 in zip(samplers, starts, strict=True)])
    k = len(trials)
    if refine and k >= 2:
        from scipy.optimize import minimize_scalar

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


# -- filter and spectrum ---------------------------------------------------------------------
def lowpass(x: np.ndarray, rate: float, cutoff: float = 6.0, order: int = 2) -> np.ndarray:
    """Zero-lag Butterworth low-pass along axis 0 (``sosfiltfilt``); NaN bridged and restored.

    Parameters
    ----------
    x : numpy.ndarray, shape (m,) or (m, n)
        Samples (e.g. angles in rad), time on axis 0.
    rate : float
        Sample rate (Hz).
    cutoff : float, optional
        Cutoff of the single-pass filter (Hz), below the Nyquist frequency.
    order : int, optional
        Order of the single-pass filter, 1–10.

    Returns
    -------
    numpy.ndarray, shape like ``x``
        Filtered samples, NaN where ``x`` is (all NaN when a column has no finite value).

    Raises
    ------
    InputError
        If ``cutoff`` or ``order`` is out of range.
    """
    if not 0 < cutoff < rate / 2:
        raise InputError(
            "--cutoff",
            "",
            f"must be between 0 and the Nyquist frequency {rate / 2:g} Hz, got {cutoff:g} Hz",
        )
    if not 1 <= order <= 10:
        raise InputError("--order", "", f"must be 1..10, got {order}")
    x = np.asarray(x, float)
    sos = butter(order, cutoff, btype="low", fs=rate, output="sos")
    nan = ~np.isfinite(x)
    filled = _fill(x)
    if not np.isfinite(filled).all():
        return np.full_like(x, np.nan)
    pad = min(3 * (2 * len(sos) + 1), x.shape[0] - 1)
    y: np.ndarray = sosfiltfilt(sos, filled, axis=0, padlen=pad)
    y[nan] = np.nan
    return y


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Periodogram of one angle record: ``f`` (Hz), ``power`` (rad²/Hz), ``peak`` (Hz).

    Attributes
    ----------
    f : numpy.ndarray, shape (nf,)
        Frequencies (Hz).
    power : numpy.ndarray, shape (nf,)
        Power spectral density (rad²/Hz).
    peak : float
        Refined frequency of the largest peak above DC (Hz; NaN for too short a record).
    bin_width : float
        1/T of the unpadded record (Hz).
    """

    f: np.ndarray
    power: np.ndarray
    peak: float
    bin_width: float  # Hz, 1/T of the unpadded record


def spectrum(x: np.ndarray, rate: float, pad: int = 8) -> Spectrum:
    """Hann-windowed, mean-removed periodogram, zero-padded ×``pad``.

    The peak (above DC) is refined by a parabola through the log power of the three bins
    around it.

    Parameters
    ----------
    x : numpy.ndarray, shape (m,)
        One angle record (rad); NaN bridged by linear interpolation.
    rate : float
        Sample rate (Hz).
    pad : int, optional
        Zero-padding factor (the FFT length is the next power of two).

    Returns
    -------
    Spectrum
        The periodogram and its peak; empty with a NaN peak for fewer than 8 samples.
    """
    x = np.asarray(x, float)
    x = _fill(x) if np.isfinite(x).any() else x
    x = x[np.isfinite(x)]
    if x.size < 8:
        return Spectrum(np.zeros(0), np.zeros(0), float("nan"), float("nan"))
    nfft = int(2 ** math.ceil(math.log2(x.size * pad)))
    f, p = periodogram(x - x.mean(), fs=rate, window="hann", nfft=nfft, detrend=False)
    k = int(np.argmax(p[1:])) + 1
    peak = float(f[k])
    if 1 <= k < p.size - 1 and np.all(p[k - 1 : k + 2] > 0):
        a, b, c = np.log(p[k - 1 : k + 2])
        den = a - 2 * b + c
        if den < 0:
            peak += 0.5 * (a - c) / den * (f[1] - f[0])
    return Spectrum(f, p, peak, rate / x.size)


@dataclass(frozen=True)
class PeakEstimate:
    """A spectral peak with its uncertainty and how that was obtained.

    Attributes
    ----------
    frequency : float
        Peak of the averaged, filtered record (Hz).
    uncertainty : float
        Its uncertainty (Hz): the spread over trials, else half a bin.
    method : str
        Which of the two ``uncertainty`` is.
    per_trial : tuple of float
        Peak of each trial (Hz).
    spread_over_trials : float
        Sample SD of the per-trial peaks (Hz; NaN with one trial).
    half_bin : float
        Half the bin width, 1/(2T) (Hz).
    """

    frequency: float  # Hz, of the averaged, filtered record
    uncertainty: float  # Hz
    method: str
    per_trial: tuple[float, ...]
    spread_over_trials: float  # Hz, sample SD of the per-trial peaks (NaN with one trial)
    half_bin: float  # Hz, 1/(2T)

    def as_dict(self) -> dict[str, Any]:
        """The estimate as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            ``frequency_hz``, ``uncertainty_hz``, ``method``, ``per_trial_hz``,
            ``spread_over_trials_hz`` and ``half_bin_hz``.
        """
        return {
            "frequency_hz": self.frequency,
            "uncertainty_hz": self.uncertainty,
            "method": self.method,
            "per_trial_hz": list(self.per_trial),
            "spread_over_trials_hz": self.spread_over_trials,
            "half_bin_hz": self.half_bin,
        }


def peak_estimate(mean: np.ndarray, trials: np.ndarray, rate: float) -> PeakEstimate:
    """Peak of ``mean`` (m,) with the spread of the peaks of ``trials`` (k, m).

    Parameters
    ----------
    mean : numpy.ndarray, shape (m,)
        Averaged (filtered) angle record of one link (rad).
    trials : numpy.ndarray, shape (k, m)
        The trials' records of that link (rad).
    rate : float
        Sample rate (Hz).

    Returns
    -------
    PeakEstimate
        The peak of ``mean`` (Hz) and its uncertainty.
    """
    sp = spectrum(mean, rate)
    per = tuple(spectrum(tr, rate).peak for tr in trials)
    finite = [v for v in per if math.isfinite(v)]
    spread = float(np.std(finite, ddof=1)) if len(finite) >= 2 else float("nan")
    half = sp.bin_width / 2
    if math.isfinite(spread):
        return PeakEstimate(
            sp.peak, spread, f"spread over {len(finite)} trials (sample SD)", per, spread, half
        )
    return PeakEstimate(
        sp.peak, half, "half the periodogram bin width 1/(2T) (one trial)", per, spread, half
    )


def envelope(t: np.ndarray, x: np.ndarray, rest: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Decay envelope: times (s) and sizes |x − rest| (rad) of the successive swing extremes.

    Parameters
    ----------
    t : numpy.ndarray, shape (m,)
        Sample times (s).
    x : numpy.ndarray, shape (m,)
        Angle record (rad); NaN bridged.
    rest : float, optional
        Rest angle (rad).

    Returns
    -------
    times : numpy.ndarray, shape (j,)
        Times of the swing extremes (s).
    sizes : numpy.ndarray, shape (j,)
        ``|x - rest|`` at them (rad); both empty when ``x`` has no finite value.
    """
    y = _fill(np.asarray(x, float)) - rest
    if not np.isfinite(y).all():
        return np.zeros(0), np.zeros(0)
    prom = 0.1 * float(np.nanmax(np.abs(y))) if y.size else 0.0
    hi, _ = find_peaks(y, prominence=prom)
    lo, _ = find_peaks(-y, prominence=prom)
    idx = np.sort(np.concatenate((hi, lo)))
    return t[idx], np.abs(y[idx])


# -- the model -------------------------------------------------------------------------------
def model_angles(
    chain: Chain | ChainCoefficients,
    theta0: ArrayLike,
    t: ArrayLike,
    *,
    omega0: ArrayLike | None = None,
    torque: TorqueModel = PASSIVE,
    shift: float = 0.0,
    rtol: float = 1e-10,
) -> np.ndarray:
    """The model's angles (len(t), n) rad at times ``t`` (s, ascending, from release).

    The model is released at ``shift`` s from (θ0, ω0); before the release it holds θ0.
    Samples past a failed integration are NaN.

    Parameters
    ----------
    chain : Chain or ChainCoefficients
        The pendulum chain, ``n`` links (or its coefficients).
    theta0 : array_like, shape (n,)
        Release angles (rad).
    t : array_like, shape (m,)
        Sample times (s), ascending.
    omega0 : array_like, shape (n,), optional
        Release angular rates (rad/s); default zero.
    torque : TorqueModel, optional
        Joint torques; default passive (none).
    shift : float, optional
        Release time (s).
    rtol : float, optional
        Relative tolerance of the integrator.

    Returns
    -------
    numpy.ndarray, shape (m, n)
        Absolute link angles (rad).
    """
    c = chain if isinstance(chain, ChainCoefficients) else coefficients(chain)
    n = c.n
    th0 = np.broadcast_to(np.asarray(theta0, float), (n,))
    om0 = np.zeros(n) if omega0 is None else np.broadcast_to(np.asarray(omega0, float), (n,))
    t = np.asarray(t, float)
    tau = t - shift
    out = np.empty((t.size, n))
    before = tau <= 0
    out[before] = th0
    if (~before).any():
        tt = np.concatenate(([0.0], tau[~before]))
        y, _status, _, _ = solve_dense(
            chain_rhs,
            0.0,
            np.concatenate((th0, om0)),
            tt,
            pack(c, torque),
            rtol,
            rtol * 1e-2,
            5_000_000,
        )
        out[~before] = y[1:, :n]
    return out


@dataclass(frozen=True, eq=False)
class ModelComparison:
    """One model run against the (filtered, averaged) measurement.

    Attributes
    ----------
    name : str
        Label of the model.
    theta : numpy.ndarray, shape (m, n)
        Model angles (rad).
    error : numpy.ndarray, shape (m, n)
        Measurement − model (rad).
    peaks : tuple of float
        Spectral peak of each link of the model (Hz).
    agree_tol : float
        Largest |error| counted as agreement (rad).
    """

    name: str
    theta: np.ndarray  # (m, n) rad
    error: np.ndarray  # (m, n) rad, measurement − model
    peaks: tuple[float, ...]  # Hz, spectral peak of each link of the model

    @property
    def peak(self) -> float:
        """Spectral peak of link 1 (Hz).

        Returns
        -------
        float
            ``peaks[0]`` (Hz).
        """
        return self.peaks[0]

    agree_tol: float  # rad

    def rms(self, until: float | None = None, t: np.ndarray | None = None) -> list[float]:
        """RMS error of each link, over the whole record or up to ``until``.

        Parameters
        ----------
        until : float or None, optional
            Last time included (s); with ``t``.
        t : numpy.ndarray, shape (m,), optional
            Sample times (s); both ``until`` and ``t`` are needed to cut the record.

        Returns
        -------
        list of float
            RMS of the finite errors per link (rad).
        """
        e = self.error if until is None or t is None else self.error[t <= until]
        return [float(np.sqrt(np.nanmean(col**2))) for col in e.T]

    def agree_until(self, t: np.ndarray) -> list[float]:
        """First time (s) |error| exceeds ``agree_tol``, per link (the record's end if never).

        Parameters
        ----------
        t : numpy.ndarray, shape (m,)
            Sample times (s).

        Returns
        -------
        list of float
            One time per link (s).
        """
        out = []
        for col in self.error.T:
            idx = np.flatnonzero(np.abs(np.nan_to_num(col)) > self.agree_tol)
            out.append(float(t[idx[0]]) if idx.size else float(t[-1]))
        return out

    def as_dict(self, t: np.ndarray) -> dict[str, Any]:
        """The comparison as a JSON-ready mapping.

        Parameters
        ----------
        t : numpy.ndarray, shape (m,)
            Sample times (s).

        Returns
        -------
        dict of str to object
            ``name``, per-link ``rms_error_rad``, ``max_abs_error_rad``, ``agree_until_s``,
            ``agrees_throughout`` and ``peak_hz``, and ``agree_tol_rad``.
        """
        until = self.agree_until(t)
        return {
            "name": self.name,
            "rms_error_rad": self.rms(),
            "max_abs_error_rad": [float(np.nanmax(np.abs(c))) for c in self.error.T],
            "agree_until_s": until,
            "agree_tol_rad": self.agree_tol,
            "agrees_throughout": [
                bool(np.nanmax(np.abs(c)) <= self.agree_tol) for c in self.error.T
            ],
            "peak_hz": list(self.peaks),
        }


def compare_model(
    name: str, t: np.ndarray, measured: np.ndarray, model: np.ndarray, rate: float, agree_tol: float
) -> ModelComparison:
    """Compare a model run with the measurement.

    Parameters
    ----------
    name : str
        Label of the model.
    t : numpy.ndarray, shape (m,)
        Sample times (s); not used by the comparison itself.
    measured : numpy.ndarray, shape (m, n)
        Measured (filtered, averaged) angles (rad).
    model : numpy.ndarray, shape (m, n)
        Model angles at the same times (rad).
    rate : float
        Sample rate (Hz), for the model's spectral peaks.
    agree_tol : float
        Largest |error| counted as agreement (rad).

    Returns
    -------
    ModelComparison
        The model, its error and its spectral peaks.
    """
    return ModelComparison(
        name, model, measured - model, tuple(spectrum(col, rate).peak for col in model.T), agree_tol
    )


# -- the whole analysis ----------------------------------------------------------------------
@dataclass(eq=False)
class Analysis:
    """Everything :func:`analyse` found; ``as_dict`` is JSON-ready, ``to_csv`` the series.

    Attributes
    ----------
    chain : Chain
        The system modelled (``n`` links).
    trials : list of Trial
        The recorded releases (``k``).
    releases : list of Release
        Release of each trial.
    aligned : Aligned
        The trials on the common time base.
    filtered : numpy.ndarray, shape (m, n)
        Filtered mean angles (rad).
    trials_filtered : numpy.ndarray, shape (k, m, n)
        Filtered angles of each trial (rad).
    cutoff : float
        Filter cutoff (Hz).
    order : int
        Filter order.
    theta0 : numpy.ndarray, shape (n,)
        Release angles the model starts from (rad).
    omega0 : numpy.ndarray, shape (n,)
        Release rates the model starts from (rad/s).
    peaks : list of PeakEstimate
        Spectral peak of each link.
    spectra : list of Spectrum
        Periodogram of each link's filtered mean.
    models : dict of str to ModelComparison
        ``"passive"`` and, with a friction fit, ``"damped"``.
    friction : FrictionFit or None
        The joint-friction fit, when asked for.
    rest : numpy.ndarray, shape (n,)
        Equilibrium angles of the chain (rad).
    """

    chain: Chain
    trials: list[Trial]
    releases: list[Release]
    aligned: Aligned
    filtered: np.ndarray  # (m, n) rad, filtered mean
    trials_filtered: np.ndarray  # (k, m, n)
    cutoff: float
    order: int
    theta0: np.ndarray
    omega0: np.ndarray
    peaks: list[PeakEstimate]
    spectra: list[Spectrum]
    models: dict[str, ModelComparison] = field(default_factory=dict)
    friction: FrictionFit | None = None
    rest: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def t(self) -> np.ndarray:
        """Aligned time base.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Time from the release (s).
        """
        return self.aligned.t

    @property
    def rate(self) -> float:
        """Sample rate of the aligned record.

        Returns
        -------
        float
            Rate (Hz).
        """
        return self.aligned.rate

    def envelopes(self, link: int = 0) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Decay envelopes of link ``link`` (0-based): measured and each model.

        Parameters
        ----------
        link : int, optional
            0-based link index.

        Returns
        -------
        dict of str to tuple of numpy.ndarray
            ``"measured"`` and each model name -> (times (s), sizes (rad)) of
            :func:`envelope`, about the rest angle.
        """
        rest = float(self.rest[link]) if self.rest.size else 0.0
        out = {"measured": envelope(self.t, self.filtered[:, link], rest)}
        for k, m in self.models.items():
            out[k] = envelope(self.t, m.theta[:, link], rest)
        return out

    def model_spectra(self, link: int = 0) -> dict[str, Spectrum]:
        """Periodograms of each model's link ``link`` (0-based) over the aligned record.

        Parameters
        ----------
        link : int, optional
            0-based link index.

        Returns
        -------
        dict of str to Spectrum
            Model name -> periodogram.
        """
        return {k: spectrum(m.theta[:, link], self.rate) for k, m in self.models.items()}

    def as_dict(self) -> dict[str, Any]:
        """The analysis as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            System, trials (with releases), alignment, filter, release state, peaks,
            models, units and, when fitted, the friction fit.
        """
        d: dict[str, Any] = {
            "system": self.chain.name,
            "links": self.chain.n,
            "trials": [
                {
                    "source": tr.source,
                    "frames": int(tr.t.size),
                    "rate_hz": tr.rate,
                    "lost_frames": [int(v) for v in tr.lost.sum(axis=0)],
                    "release": r.as_dict(),
                    "aligned_release_time_s": float(ta),
                }
                for tr, r, ta in zip(
                    self.trials, self.releases, self.aligned.release_times, strict=True
                )
            ],
            "aligned": {
                "samples": int(self.t.size),
                "duration_s": float(self.t[-1]),
                "rate_hz": self.rate,
                "mean_sd_rad": [
                    float(np.nanmean(c)) if np.isfinite(c).any() else None
                    for c in self.aligned.sd.T
                ],
            },
            "filter": {
                "kind": "Butterworth low-pass, zero lag (sosfiltfilt)",
                "order": self.order,
                "cutoff_hz": self.cutoff,
            },
            "release_state": {
                "theta0_rad": self.theta0.tolist(),
                "omega0_rad_s": self.omega0.tolist(),
            },
            "peaks": [p.as_dict() for p in self.peaks],
            "models": {k: m.as_dict(self.t) for k, m in self.models.items()},
            "units": {"angle": "rad", "time": "s", "frequency": "Hz"},
        }
        if self.friction is not None:
            d["friction"] = self.friction.as_dict()
        return d

    def to_csv(self) -> str:
        """The series as CSV text.

        Returns
        -------
        str
            Columns ``t`` (s), and per link ``mean``, ``sd``, ``count``, ``filtered`` and
            each model's angles and ``error_`` (rad), ``nan`` for missing values.
        """
        n = self.chain.n
        cols = {"t": self.t}
        mean, sd = self.aligned.mean, self.aligned.sd
        for i in range(n):
            cols[f"mean{i + 1}"] = mean[:, i]
            cols[f"sd{i + 1}"] = sd[:, i]
            cols[f"count{i + 1}"] = self.aligned.count[:, i]
            cols[f"filtered{i + 1}"] = self.filtered[:, i]
            for k, m in self.models.items():
                cols[f"{k}{i + 1}"] = m.theta[:, i]
                cols[f"error_{k}{i + 1}"] = m.error[:, i]
        head = ",".join(cols)
        rows = np.column_stack(list(cols.values()))
        body = "\n".join(
            ",".join("nan" if not math.isfinite(v) else f"{v:.9g}" for v in r) for r in rows
        )
        return head + "\n" + body + "\n"


def release_state(
    releases: list[Release], aligned: Aligned, filtered: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(θ0, ω0): the mean held angles, at rest, when every trial had a hold period.

    Otherwise the filtered mean and its slope at the first aligned sample.

    Parameters
    ----------
    releases : list of Release
        Release of each trial.
    aligned : Aligned
        The aligned trials (for the rate).
    filtered : numpy.ndarray, shape (m, n)
        Filtered mean angles (rad).

    Returns
    -------
    theta0 : numpy.ndarray, shape (n,)
        Release angles (rad).
    omega0 : numpy.ndarray, shape (n,)
        Release rates (rad/s).
    """
    if all(r.found for r in releases):
        return np.mean([r.hold for r in releases], axis=0), np.zeros(filtered.shape[1])
    th0 = _fill(filtered)[0]
    om0 = np.gradient(_fill(filtered), 1.0 / aligned.rate, axis=0)[0]
    return th0, om0


def trial_states(
    releases: list[Release], aligned: Aligned, filtered_trials: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(θ0, ω0) of each trial (k, n): its held angles at rest.

    Without a hold period, a trial's filtered angles and their slope at the first aligned
    sample are used instead.

    Parameters
    ----------
    releases : list of Release
        Release of each trial.
    aligned : Aligned
        The aligned trials (for the rate).
    filtered_trials : numpy.ndarray, shape (k, m, n)
        Filtered angles of each trial (rad).

    Returns
    -------
    theta0 : numpy.ndarray, shape (k, n)
        Release angles (rad).
    omega0 : numpy.ndarray, shape (k, n)
        Release rates (rad/s).
    """
    th, om = [], []
    for r, ft in zip(releases, filtered_trials, strict=True):
        if r.found:
            th.append(r.hold)
            om.append(np.zeros(ft.shape[1]))
        else:
            f = _fill(ft)
            th.append(f[0])
            om.append(np.gradient(f, 1.0 / aligned.rate, axis=0)[0])
    return np.array(th), np.array(om)


def analyse(
    trials: list[Trial],
    chain: Chain,
    *,
    cutoff: float = 6.0,
    order: int = 2,
    agree_tol: float = math.radians(10.0),
    duration: float | None = None,
    refine: float | None = 1.0,
    fit: bool = False,
    fit_options: dict[str, Any] | None = None,
) -> Analysis:
    """Align, average, filter and take the spectrum of ``trials``; compare with the model.

    ``chain``'s model is released from the measured state; with ``fit``, joint friction is
    fitted to the trials jointly (:func:`passym.experiments.friction.fit_friction`) and the
    damped model is compared too — the mean of its runs from each trial's fitted release
    angles, so that it is averaged the way the measurement is.

    Parameters
    ----------
    trials : list of Trial
        Recorded releases of one system.
    chain : Chain
        The system's model (as many links as the trials).
    cutoff : float, optional
        Filter cutoff (Hz).
    order : int, optional
        Filter order.
    agree_tol : float, optional
        Largest |measurement − model| counted as agreement (rad).
    duration : float or None, optional
        Longest span analysed after the release (s).
    refine : float or None, optional
        Span matched between trials when aligning (s), see :func:`align`.
    fit : bool, optional
        Fit joint friction and compare the damped model.
    fit_options : dict or None, optional
        Keyword arguments for :func:`passym.experiments.friction.fit_friction`.

    Returns
    -------
    Analysis
        Everything found.

    Raises
    ------
    InputError
        If there are no trials, their link counts differ from the chain's, or a step
        of the pipeline rejects them.
    """
    if not trials:
        raise InputError("angles", "", "give at least one angles CSV")
    for tr in trials:
        if tr.n != chain.n:
            raise InputError(
                tr.source, "header", f"has {tr.n} link angles but the system has {chain.n} links"
            )
    releases = [detect_release(tr) for tr in trials]
    al = align(trials, releases, duration=duration, refine=refine)
    rate = al.rate
    filt = lowpass(al.mean, rate, cutoff, order)
    trf = np.stack([lowpass(tr, rate, cutoff, order) for tr in al.trials])
    th0, om0 = release_state(releases, al, filt)
    peaks = [peak_estimate(filt[:, i], trf[:, :, i], rate) for i in range(chain.n)]
    spectra = [spectrum(filt[:, i], rate) for i in range(chain.n)]
    c = coefficients(chain)
    an = Analysis(
        chain,
        trials,
        releases,
        al,
        filt,
        trf,
        cutoff,
        order,
        th0,
        om0,
        peaks,
        spectra,
        rest=equilibrium(c),
    )
    passive = model_angles(c, th0, al.t, omega0=om0)
    an.models["passive"] = compare_model("undamped model", al.t, filt, passive, rate, agree_tol)
    if fit:
        from .friction import fit_friction

        # every trial from its own release state, sharing the friction (see fit_friction)
        th0s, om0s = trial_states(releases, al, trf)
        ff = fit_friction(chain, al.t, al.trials, th0s, om0s, **(fit_options or {}))
        an.friction = ff
        starts = np.reshape(ff.theta0, (-1, chain.n))
        shifts = np.broadcast_to(np.asarray(ff.shift, float), (starts.shape[0],))
        runs = [
            model_angles(c, st, al.t, omega0=om, torque=ff.torque, shift=sh)
            for st, om, sh in zip(starts, om0s, shifts, strict=True)
        ]
        damped = np.mean(runs, axis=0)
        an.models["damped"] = compare_model(
            "model with fitted friction", al.t, filt, damped, rate, agree_tol
        )
    return an
