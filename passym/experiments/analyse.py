"""Measured pendulum angles against the model (thesis §3.1.3.2 and §3.1.4.2).

Pipeline, as in the thesis: several releases of one system are **aligned** on their release
instants, **averaged** (with the spread between trials), **filtered** with a zero-lag
Butterworth low-pass (2nd order at 6 Hz by default), their **spectral peak** is found with an
uncertainty, and the **model** released from the measured release state is compared with the
measurement over time.

The steps live in their own modules — trials (:mod:`~passym.experiments.trial`), release
(:mod:`~passym.experiments.release`), alignment (:mod:`~passym.experiments.align`), filter
and spectrum (:mod:`~passym.experiments.signals`), the model
(:mod:`~passym.experiments.model`) — and their public names stay importable from here.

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
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from typing_extensions import override

from ..chains.coefficients import coefficients
from ..chains.frequencies import equilibrium
from ..chains.io import load_chain
from ..chains.model import Chain
from ..core.errors import InputError
from ..core.results import Result
from .align import Aligned, align, trial_sampler
from .friction import FrictionFit, fit_friction
from .model import ModelComparison, compare_model, model_angles
from .release import Release, ReleaseMethod, detect_release
from .signals import (
    PeakEstimate,
    Spectrum,
    envelope,
    fill_gaps,
    lowpass,
    peak_estimate,
    spectrum,
)
from .tracked import TrackResult
from .trial import Trial, checked_trial, load_trial, trial_from_track

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Aligned",
    "Analysis",
    "ModelComparison",
    "PeakEstimate",
    "Release",
    "ReleaseMethod",
    "Spectrum",
    "Trial",
    "align",
    "analyse",
    "checked_trial",
    "compare_model",
    "detect_release",
    "envelope",
    "fill_gaps",
    "load_trial",
    "lowpass",
    "model_angles",
    "peak_estimate",
    "release_state",
    "spectrum",
    "trial_from_track",
    "trial_sampler",
    "trial_states",
]


@dataclass(frozen=True, eq=False, repr=False)
class Analysis(Result):
    """Everything :func:`analyse` found; ``to_dict`` is what ``--json`` prints, ``to_csv`` the series.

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
    filtered: np.ndarray
    trials_filtered: np.ndarray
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
        """Aligned time base (s from the release)."""
        return self.aligned.t

    @property
    def rate(self) -> float:
        """Sample rate of the aligned record (Hz)."""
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
            Which link (0 is the first).

        Returns
        -------
        dict of str to Spectrum
            Model name -> periodogram.
        """
        return {k: spectrum(m.theta[:, link], self.rate) for k, m in self.models.items()}

    @override
    def to_dict(self) -> dict[str, Any]:
        """System, trials (with releases), alignment, filter, release state, peaks, models,
        units and, when fitted, the friction fit."""
        d: dict[str, Any] = {
            "system": self.chain.name,
            "links": self.chain.n,
            "trials": [
                {
                    **tr.to_dict(),
                    "release": r.to_dict(),
                    "aligned_release_time_s": float(ta),
                }
                for tr, r, ta in zip(
                    self.trials, self.releases, self.aligned.release_times, strict=True
                )
            ],
            "aligned": self.aligned.to_dict(),
            "filter": {
                "kind": "Butterworth low-pass, zero lag (sosfiltfilt)",
                "order": self.order,
                "cutoff_hz": self.cutoff,
            },
            "release_state": {
                "theta0_rad": self.theta0.tolist(),
                "omega0_rad_s": self.omega0.tolist(),
            },
            "peaks": [p.to_dict() for p in self.peaks],
            "models": {k: m.to_dict() for k, m in self.models.items()},
            "units": {"angle": "rad", "time": "s", "frequency": "Hz"},
        }
        if self.friction is not None:
            d["friction"] = self.friction.to_dict()
        return d

    @override
    def summary(self) -> dict[str, Any]:
        """System, trials, link 1's peak and uncertainty (Hz), each model's rms error (rad)."""
        out: dict[str, Any] = {
            "system": self.chain.name,
            "trials": len(self.trials),
            "peak_hz": self.peaks[0].frequency,
            "peak_uncertainty_hz": self.peaks[0].uncertainty,
        }
        out.update({f"rms_{k}_rad": m.rms()[0] for k, m in self.models.items()})
        return out

    def _columns(self) -> dict[str, np.ndarray]:
        cols = {"t": self.t}
        mean, sd, count = self.aligned.mean, self.aligned.sd, self.aligned.count
        for i in range(self.chain.n):
            cols[f"mean{i + 1}"] = mean[:, i]
            cols[f"sd{i + 1}"] = sd[:, i]
            cols[f"count{i + 1}"] = count[:, i]
            cols[f"filtered{i + 1}"] = self.filtered[:, i]
            for k, m in self.models.items():
                cols[f"{k}{i + 1}"] = m.theta[:, i]
                cols[f"error_{k}{i + 1}"] = m.error[:, i]
        return cols

    def to_frame(self) -> pd.DataFrame:
        """The series as a table (the columns of :meth:`to_csv`).

        Returns
        -------
        pandas.DataFrame
            ``t`` (s), and per link ``mean``, ``sd``, ``count``, ``filtered`` and each
            model's angles and ``error_`` (rad).
        """
        import pandas as pd

        return pd.DataFrame(self._columns())

    def to_csv(self) -> str:
        """The series as CSV text.

        Returns
        -------
        str
            The columns of :meth:`to_frame`, ``nan`` for missing values.
        """
        cols = self._columns()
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
    th0 = fill_gaps(filtered)[0]
    om0 = np.gradient(fill_gaps(filtered), 1.0 / aligned.rate, axis=0)[0]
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
        One per trial, in the order of ``filtered_trials``.
    aligned : Aligned
        The trials aligned (its rate gives the slopes).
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
            f = fill_gaps(ft)
            th.append(f[0])
            om.append(np.gradient(f, 1.0 / aligned.rate, axis=0)[0])
    return np.array(th), np.array(om)


def as_trial(item: Trial | TrackResult | str | os.PathLike[str]) -> Trial:
    """A :class:`Trial` from a trial, a tracking result or a tracker CSV's path.

    Parameters
    ----------
    item : Trial or TrackResult or str or os.PathLike
        The recorded release, in any of these forms.

    Returns
    -------
    Trial
        The trial (checked unless it was one already).
    """
    if isinstance(item, Trial):
        return item
    if isinstance(item, TrackResult):
        return trial_from_track(item)
    return load_trial(item)


def analyse(
    trials: Sequence[Trial | TrackResult | str | os.PathLike[str]],
    chain: Chain | str | os.PathLike[str],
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
    trials : sequence of Trial or TrackResult or path
        Recorded releases of one system: trials, tracking results
        (:func:`passym.experiments.track.track`) or tracker CSV files.
    chain : Chain or path
        The system's model (as many links as the trials), or its TOML file.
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
    recs = [as_trial(tr) for tr in trials]
    chain = chain if isinstance(chain, Chain) else load_chain(chain)
    for tr in recs:
        if tr.n != chain.n:
            raise InputError(
                tr.source, "header", f"has {tr.n} link angles but the system has {chain.n} links"
            )
    releases = [detect_release(tr) for tr in recs]
    al = align(recs, releases, duration=duration, refine=refine)
    rate = al.rate
    filt = lowpass(al.mean, rate, cutoff, order)
    trf = np.stack([lowpass(tr, rate, cutoff, order) for tr in al.trials])
    th0, om0 = release_state(releases, al, filt)
    peaks = [peak_estimate(filt[:, i], trf[:, :, i], rate) for i in range(chain.n)]
    spectra = [spectrum(filt[:, i], rate) for i in range(chain.n)]
    c = coefficients(chain)
    passive = model_angles(c, th0, al.t, omega0=om0)
    models = {"passive": compare_model("undamped model", al.t, filt, passive, rate, agree_tol)}
    ff = None
    if fit:
        # every trial from its own release state, sharing the friction (see fit_friction)
        th0s, om0s = trial_states(releases, al, trf)
        ff = fit_friction(chain, al.t, al.trials, th0s, om0s, **(fit_options or {}))
        starts = np.reshape(ff.theta0, (-1, chain.n))
        shifts = np.broadcast_to(np.asarray(ff.shift, float), (starts.shape[0],))
        runs = [
            model_angles(c, st, al.t, omega0=om, torque=ff.torque, shift=sh)
            for st, om, sh in zip(starts, om0s, shifts, strict=True)
        ]
        damped = np.mean(runs, axis=0)
        models["damped"] = compare_model(
            "model with fitted friction", al.t, filt, damped, rate, agree_tol
        )
    return Analysis(
        chain,
        recs,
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
        models,
        ff,
        equilibrium(c),
    )
