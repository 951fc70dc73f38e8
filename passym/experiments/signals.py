"""Signal processing of angle records: gap filling, zero-lag low-pass, spectra, envelopes.

Records are sampled evenly at ``rate`` (Hz) with time on axis 0; angles in rad, NaN where
lost. See :mod:`passym.experiments.analyse` (Notes) for the filter and the spectral peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.signal import butter, find_peaks, periodogram, sosfiltfilt
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result

if TYPE_CHECKING:
    import pandas as pd


def fill_gaps(x: np.ndarray) -> np.ndarray:
    """Linear interpolation over NaN (nearest value beyond the ends), column by column.

    Parameters
    ----------
    x : numpy.ndarray, shape (m,) or (m, n)
        Samples, time on axis 0.

    Returns
    -------
    numpy.ndarray, shape like ``x``
        A filled copy; a column without a finite value stays NaN.
    """
    out = np.array(x, float, copy=True)
    idx = np.arange(out.shape[0])
    for col in out.T if out.ndim == 2 else [out]:
        ok = np.isfinite(col)
        if ok.any() and not ok.all():
            col[~ok] = np.interp(idx[~ok], idx[ok], col[ok])
    return out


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
    filled = fill_gaps(x)
    if not np.isfinite(filled).all():
        return np.full_like(x, np.nan)
    pad = min(3 * (2 * len(sos) + 1), x.shape[0] - 1)
    y: np.ndarray = sosfiltfilt(sos, filled, axis=0, padlen=pad)
    y[nan] = np.nan
    return y


@dataclass(frozen=True, eq=False, repr=False)
class Spectrum(Result):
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
    bin_width: float

    @override
    def to_dict(self) -> dict[str, Any]:
        """``peak_hz``, ``bin_width_hz``, ``f_hz`` and ``power_rad2_per_hz``."""
        return {
            "peak_hz": self.peak,
            "bin_width_hz": self.bin_width,
            "f_hz": self.f.tolist(),
            "power_rad2_per_hz": self.power.tolist(),
        }

    def to_frame(self) -> pd.DataFrame:
        """The periodogram as a table.

        Returns
        -------
        pandas.DataFrame
            Columns ``f`` (Hz) and ``power`` (rad²/Hz).
        """
        import pandas as pd

        return pd.DataFrame({"f": self.f, "power": self.power})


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
    x = fill_gaps(x) if np.isfinite(x).any() else x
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


@dataclass(frozen=True, repr=False)
class PeakEstimate(Result):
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

    frequency: float
    uncertainty: float
    method: str
    per_trial: tuple[float, ...]
    spread_over_trials: float
    half_bin: float

    @override
    def to_dict(self) -> dict[str, Any]:
        """``frequency_hz``, ``uncertainty_hz``, ``method``, ``per_trial_hz``,
        ``spread_over_trials_hz`` and ``half_bin_hz``."""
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
    y = fill_gaps(np.asarray(x, float)) - rest
    if not np.isfinite(y).all():
        return np.zeros(0), np.zeros(0)
    prom = 0.1 * float(np.nanmax(np.abs(y))) if y.size else 0.0
    hi, _ = find_peaks(y, prominence=prom)
    lo, _ = find_peaks(-y, prominence=prom)
    idx = np.sort(np.concatenate((hi, lo)))
    return t[idx], np.abs(y[idx])
