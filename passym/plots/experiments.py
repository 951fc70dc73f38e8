"""Figures of pendulum experiments: measurement vs model, error, spectrum, decay envelope.

The functions take an analysis object by its attributes (duck typing, so this module imports
nothing from :mod:`passym.experiments`): ``t`` (s), ``aligned.trials`` (k, m, n) rad,
``aligned.mean`` / ``aligned.sd`` (m, n), ``filtered`` (m, n), ``models`` (name → object with
``name``, ``theta`` and ``error``), ``spectra`` / ``peaks`` per link, ``model_spectra(link)``
``envelopes(link)`` and ``to_csv()``. Angles are drawn in degrees, frequencies in Hz.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from matplotlib.figure import Figure

from ..core.files import write_atomic
from .chains import finish_link_panels, link_panels, new_figure, to_png

if TYPE_CHECKING:  # for the annotations only: nothing is imported at run time
    from ..experiments.analyse import Analysis

MODEL_STYLE: dict[str, dict[str, Any]] = {
    "passive": {"color": "C3", "linestyle": (0, (6, 3)), "linewidth": 1.6},
    "damped": {"color": "C2", "linestyle": (0, (1, 1.5)), "linewidth": 2.0},
}


def _mstyle(key: str, k: int) -> dict[str, Any]:
    return MODEL_STYLE.get(key, {"color": f"C{4 + k}", "linestyle": "--", "linewidth": 1.4})


def measurement_figure(an: Analysis, title: str = "") -> Figure:
    """Every aligned trial (thin grey), the mean ± one SD over trials (band), the filtered
    mean (bold) and each model (dashed / dotted), one panel per link, against time.

    Parameters
    ----------
    an : passym.experiments.analyse.Analysis
        The analysis (or any object with its attributes, see the module docstring): times
        ``t`` (m,) in s since release, angles in rad of shape (m, n).
    title : str, optional
        Figure title (none if empty).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per link, angles in degrees against time since release in s.
    """
    fig, axes = link_panels(an.filtered.shape[1], 2.5, pad=0.9)
    t = an.t
    for i, ax in enumerate(axes):
        for j, tr in enumerate(an.aligned.trials):
            ax.plot(
                t,
                np.degrees(tr[:, i]),
                color="0.6",
                linewidth=0.6,
                label="trials" if j == 0 else None,
            )
        m, sd = an.aligned.mean[:, i], an.aligned.sd[:, i]
        if np.isfinite(sd).any():
            ax.fill_between(
                t,
                np.degrees(m - sd),
                np.degrees(m + sd),
                color="C0",
                alpha=0.25,
                linewidth=0,
                label="mean ± 1 SD",
            )
        ax.plot(
            t,
            np.degrees(an.filtered[:, i]),
            color="C0",
            linewidth=2.4,
            label="measured (mean, filtered)",
        )
        for k, (key, mod) in enumerate(an.models.items()):
            ax.plot(t, np.degrees(mod.theta[:, i]), label=mod.name, **_mstyle(key, k))
        ax.set_ylabel(f"θ{i + 1} (deg)")
        ax.grid(True, alpha=0.3)
    return finish_link_panels(fig, axes, "time since release (s)", title)


def error_figure(an: Analysis, title: str = "") -> Figure:
    """Measurement − model (deg) against time for each model, one panel per link.

    Parameters
    ----------
    an : passym.experiments.analyse.Analysis
        The analysis: times ``t`` (m,) in s and each model's ``error`` (m, n) in rad.
    title : str, optional
        Figure title; default "measurement − model".

    Returns
    -------
    matplotlib.figure.Figure
        One panel per link, errors in degrees against time since release in s.
    """
    fig, axes = link_panels(an.filtered.shape[1], 2.3, pad=0.9)
    for i, ax in enumerate(axes):
        for k, (key, mod) in enumerate(an.models.items()):
            ax.plot(an.t, np.degrees(mod.error[:, i]), label=mod.name, **_mstyle(key, k))
        ax.axhline(0.0, color="k", linewidth=0.6)
        ax.set_ylabel(f"Δθ{i + 1} (deg)")
        ax.grid(True, alpha=0.3)
    return finish_link_panels(fig, axes, "time since release (s)", title or "measurement − model")


def spectrum_figure(
    an: Analysis, link: int = 0, title: str = "", f_max: float | None = None
) -> Figure:
    """Periodograms (log power) of the filtered measurement and of each model for one link,
    with the measured peak and its uncertainty band.

    Parameters
    ----------
    an : passym.experiments.analyse.Analysis
        The analysis: measured ``spectra`` and ``peaks`` per link, ``model_spectra(link)``.
    link : int, optional
        Link index (0-based).
    title : str, optional
        Axes title; default "spectrum of link <link + 1>".
    f_max : float, optional
        Upper end of the frequency axis (Hz); default four times the measured peak, at
        least 3 Hz.

    Returns
    -------
    matplotlib.figure.Figure
        Power (rad²/Hz, log scale) against frequency (Hz).
    """
    fig = new_figure(8.0, 4.0)
    ax = fig.add_subplot()
    sp, pk = an.spectra[link], an.peaks[link]
    top = f_max or max(3.0, 4 * pk.frequency if np.isfinite(pk.frequency) else 3.0)
    sel = (sp.f > 0) & (sp.f <= top)
    ax.semilogy(sp.f[sel], sp.power[sel], color="C0", linewidth=2.0, label="measured")
    for k, (key, msp) in enumerate(an.model_spectra(link).items()):
        s = (msp.f > 0) & (msp.f <= top)
        ax.semilogy(
            msp.f[s],
            msp.power[s],
            label=f"{an.models[key].name}: {msp.peak:.4f} Hz",
            **_mstyle(key, k),
        )
    ax.axvspan(pk.frequency - pk.uncertainty, pk.frequency + pk.uncertainty, color="C0", alpha=0.15)
    ax.axvline(
        pk.frequency,
        color="C0",
        linewidth=0.8,
        label=f"measured peak {pk.frequency:.4f} ± {pk.uncertainty:.2g} Hz",
    )
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"power of θ{link + 1} (rad²/Hz)")
    ax.set_xlim(0, top)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title or f"spectrum of link {link + 1}", fontsize="small")
    return fig


def envelope_figure(an: Analysis, link: int = 0, title: str = "") -> Figure:
    """Sizes of the successive swing extremes (deg) against time: how fast the motion decays
    in the measurement and in each model.

    Parameters
    ----------
    an : passym.experiments.analyse.Analysis
        The analysis: ``envelopes(link)`` gives the (times in s, |angle − rest| in rad) of
        the extremes of the measurement and of each model.
    link : int, optional
        Link index (0-based).
    title : str, optional
        Axes title; default "decay envelope".

    Returns
    -------
    matplotlib.figure.Figure
        Extreme sizes (deg) against time since release (s).
    """
    fig = new_figure(8.0, 4.0)
    ax = fig.add_subplot()
    env = an.envelopes(link)
    tm, am = env.pop("measured")
    for k, (key, (te, ae)) in enumerate(env.items()):
        ax.plot(te, np.degrees(ae), marker=".", label=an.models[key].name, **_mstyle(key, k))
    ax.plot(
        tm,
        np.degrees(am),
        "o",
        color="C0",
        markersize=7,
        markerfacecolor="none",
        markeredgewidth=1.5,
        label="measured",
        zorder=5,
    )
    ax.set_xlabel("time since release (s)")
    ax.set_ylabel(f"|θ{link + 1} − rest| at the extremes (deg)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title or "decay envelope", fontsize="small")
    return fig


def tracking_error_figure(
    t: npt.NDArray[np.float64],
    truth: npt.NDArray[np.float64],
    tracked: npt.NDArray[np.float64],
    lost: npt.NDArray[np.bool_] | None = None,
    title: str = "",
) -> Figure:
    """Tracked − true angle (deg) per frame for each link; lost frames marked on the axis.

    Parameters
    ----------
    t : numpy.ndarray, shape (m,)
        Frame times (s).
    truth : numpy.ndarray, shape (m, n)
        True link angles (rad).
    tracked : numpy.ndarray, shape (m, n)
        Tracked link angles (rad).
    lost : numpy.ndarray of bool, shape (m, n), optional
        Frames where the tracker lost each link, marked on the zero line.
    title : str, optional
        Figure title; default "tracking error (tracked − true)".

    Returns
    -------
    matplotlib.figure.Figure
        One panel per link, error in degrees against time in s.
    """
    n = truth.shape[1]
    fig, axes = link_panels(n, 2.0, pad=0.9)
    for i, ax in enumerate(axes):
        ax.plot(t, np.degrees(tracked[:, i] - truth[:, i]), color=f"C{i}", linewidth=0.9)
        if lost is not None and lost[:, i].any():
            ax.plot(
                t[lost[:, i]],
                np.zeros(int(lost[:, i].sum())),
                "|",
                color="C3",
                markersize=10,
                label="lost",
            )
            ax.legend(fontsize="small")
        ax.axhline(0.0, color="k", linewidth=0.5)
        ax.set_ylabel(f"error θ{i + 1} (deg)")
        ax.grid(True, alpha=0.3)
    return finish_link_panels(
        fig, axes, "time (s)", title or "tracking error (tracked − true)", legend=False
    )


def amplitude_bar_figure(
    labels: Sequence[str], identical: Sequence[float], bearing: Sequence[float], title: str = ""
) -> Figure:
    """End amplitudes (deg) of matched systems with identical torques vs the same bearing.

    Parameters
    ----------
    labels : sequence of str
        System names, one per bar pair.
    identical : sequence of float
        End amplitude (rad) of each system with identical joint torques.
    bearing : sequence of float
        End amplitude (rad) of each system with the same (load-scaled Coulomb) bearing.
    title : str, optional
        Axes title; default "matched kinematics need matched torques".

    Returns
    -------
    matplotlib.figure.Figure
        Paired bars of the end amplitudes in degrees.
    """
    fig = new_figure(8.0, 3.6)
    ax = fig.add_subplot()
    x = np.arange(len(labels))
    ax.bar(x - 0.2, np.degrees(identical), 0.4, label="identical torques", color="C0")
    ax.bar(
        x + 0.2, np.degrees(bearing), 0.4, label="same bearing (load-scaled Coulomb)", color="C1"
    )
    ax.set_xticks(x, labels, fontsize="small")
    ax.set_ylabel("amplitude at the end (deg)")
    lo = min(np.degrees(list(identical) + list(bearing)))
    hi = max(np.degrees(list(identical) + list(bearing)))
    ax.set_ylim(max(0.0, lo - 0.6 * (hi - lo + 0.5)), hi + 0.4 * (hi - lo + 0.5))
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title or "matched kinematics need matched torques", fontsize="small")
    return fig


def write_analysis_files(
    an: Analysis, folder: Path, title: str = "", dpi: int = 110
) -> dict[str, Path]:
    """Write an analysis's series (``analysis.csv``) and its four figures into ``folder``.

    Parameters
    ----------
    an : Analysis
        The analysis (:func:`passym.experiments.analyse.analyse`).
    folder : pathlib.Path
        Where to write (created if missing).
    title : str, optional
        Title of the measurement figure.
    dpi : int, optional
        Resolution of the PNG files.

    Returns
    -------
    dict of str to pathlib.Path
        ``csv`` and each PNG's name to the file written.
    """
    files = {"csv": write_atomic(folder / "analysis.csv", an.to_csv())}
    for name, fig in (
        ("measurement.png", measurement_figure(an, title=title)),
        ("error.png", error_figure(an)),
        ("spectrum.png", spectrum_figure(an)),
        ("envelope.png", envelope_figure(an)),
    ):
        files[name] = write_atomic(folder / name, to_png(fig, dpi=dpi))
    return files
