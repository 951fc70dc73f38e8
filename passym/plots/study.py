"""Figures of the walking study (thesis Figs 4.5–4.8).

Each function takes ``table``, the per-session outcomes of
:func:`passym.gait.study.run_study` (columns ``leg_length``, ``weight``, ``distraction`` and
``<measure>_asym`` in %, ...), and optionally an empty ``fig`` to draw on; it builds a
:class:`~matplotlib.figure.Figure` on the Agg canvas (never pyplot) and returns it. Bars are
means over sessions with ±1 standard deviation error bars; asymmetries are eq. 3.29 in
percent, positive when the non-dominant side's value is larger.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..core.files import write_atomic
from ..gait.outcomes import MEASURES
from ..gait.protocol import LEVELS
from .chains import new_figure, to_png

_MEASURE_LABELS = {m: label for m, (_, label) in MEASURES.items()}
_DEVICE_COLOR = {"none": "0.55", "included": "C1"}


def _settings(table: pd.DataFrame) -> list[tuple[str, str, str]]:
    """Distinct (leg length, weight, device) settings in Table 4.1 order."""
    present = {
        tuple(str(v) for v in k)
        for k in table[["leg_length", "weight", "distraction"]].itertuples(index=False)
    }
    order = [(lg, w, d) for lg in LEVELS for w in LEVELS for d in ("none", "included")]
    return [s for s in order if s in present]


def _label(setting: tuple[str, str, str]) -> str:
    lg, w, d = setting
    return f"L{LEVELS.index(lg)} W{LEVELS.index(w)}" + (" D" if d == "included" else "")


def _select(table: pd.DataFrame, setting: tuple[str, str, str]) -> pd.DataFrame:
    lg, w, d = setting
    return table[
        (table["leg_length"].astype(str) == lg)
        & (table["weight"].astype(str) == w)
        & (table["distraction"].astype(str) == d)
    ]


def _mean_sd(values: pd.Series) -> tuple[float, float]:
    v = values.dropna().to_numpy(dtype=float)
    if v.size == 0:
        return np.nan, np.nan
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0


def combination_bars(
    table: pd.DataFrame, measures: Sequence[str] | None = None, *, fig: Figure | None = None
) -> Figure:
    """Fig 4.5: asymmetry of each measure for every combination of settings.

    One panel per measure; one bar per setting (``L`` leg-length level, ``W`` weight level,
    ``D`` with the distraction device, orange), mean ± SD over subjects and repeats (the two
    baseline sessions 1 and 14 are pooled).

    Parameters
    ----------
    table : pandas.DataFrame
        The outcomes (module docstring).
    measures : sequence of str, optional
        Measures to show (``step_length``, ``step_time``, ``vertical``, ``push_off``,
        ``braking``); default every one with an ``_asym`` column in ``table``.
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on (default a new one).

    Returns
    -------
    matplotlib.figure.Figure
        One panel of bars (asymmetry in %) per measure, two columns when more than two.
    """
    measures = list(measures or [m for m in _MEASURE_LABELS if f"{m}_asym" in table])
    settings = _settings(table)
    n = len(measures)
    ncols = 2 if n > 2 else 1
    nrows = -(-n // ncols)
    fig = fig or new_figure(11.0, 2.6 * nrows + 0.6)
    axes = np.atleast_1d(fig.subplots(nrows, ncols, squeeze=False)).ravel()
    x = np.arange(len(settings))
    for ax, m in zip(axes, measures, strict=False):  # spare panels are hidden below
        stats = [_mean_sd(_select(table, s)[f"{m}_asym"]) for s in settings]
        ax.bar(
            x,
            [s[0] for s in stats],
            yerr=[s[1] for s in stats],
            capsize=3,
            color=[_DEVICE_COLOR[s[2]] for s in settings],
            edgecolor="k",
            linewidth=0.5,
        )
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_xticks(x, [_label(s) for s in settings], rotation=60, fontsize="x-small")
        ax.set_ylabel("asymmetry (%)")
        ax.set_title(_MEASURE_LABELS.get(m, m), fontsize="small")
        ax.grid(True, axis="y", alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(
        "Asymmetry by combination (eq. 3.29; L/W = leg-length/weight level, "
        "D = distraction device; mean ± SD)",
        fontsize="small",
    )
    return fig


def distraction_bars(
    table: pd.DataFrame,
    measures: Sequence[str] = ("step_length", "step_time"),
    *,
    fig: Figure | None = None,
) -> Figure:
    """Fig 4.6: conscious against distracted walking for the settings tried both ways.

    One panel per measure; for each (leg length, weight) setting that has sessions with and
    without the device, a grey (conscious) and an orange (distracted) bar, mean ± SD.

    Parameters
    ----------
    table : pandas.DataFrame
        The outcomes (module docstring).
    measures : sequence of str, optional
        Measures to show, one panel each.
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on (default a new one).

    Returns
    -------
    matplotlib.figure.Figure
        One panel of paired bars (asymmetry in %) per measure.
    """
    pairs = [
        (lg, w)
        for lg in LEVELS
        for w in LEVELS
        if len(_select(table, (lg, w, "none"))) and len(_select(table, (lg, w, "included")))
    ]
    fig = fig or new_figure(4.2 * len(measures) + 1.0, 3.8)
    axes = np.atleast_1d(fig.subplots(1, len(measures), squeeze=False)).ravel()
    x = np.arange(len(pairs))
    width = 0.38
    for ax, m in zip(axes, measures, strict=True):
        for k, device in enumerate(("none", "included")):
            stats = [_mean_sd(_select(table, (lg, w, device))[f"{m}_asym"]) for lg, w in pairs]
            ax.bar(
                x + (k - 0.5) * width,
                [s[0] for s in stats],
                width,
                yerr=[s[1] for s in stats],
                capsize=3,
                color=_DEVICE_COLOR[device],
                edgecolor="k",
                linewidth=0.5,
                label="conscious" if device == "none" else "distracted",
            )
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_xticks(x, [f"L{LEVELS.index(lg)} W{LEVELS.index(w)}" for lg, w in pairs])
        ax.set_ylabel("asymmetry (%)")
        ax.set_title(_MEASURE_LABELS.get(m, m), fontsize="small")
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize="small")
    fig.suptitle("Conscious vs distracted walking (mean ± SD)", fontsize="small")
    return fig


def leg_weight_3d(
    table: pd.DataFrame,
    measures: Sequence[str] = ("step_length", "step_time"),
    *,
    fig: Figure | None = None,
) -> Figure:
    """Fig 4.7: mean asymmetry over leg-length level × weight level (0 none, 1 small,
    2 large), 3-D bars, sessions without the distraction device.

    Parameters
    ----------
    table : pandas.DataFrame
        The outcomes (module docstring).
    measures : sequence of str, optional
        Measures to show, one 3-D panel each.
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on (default a new one).

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D bar panel (mean asymmetry in %) per measure.
    """
    conscious = table[table["distraction"].astype(str) == "none"]
    fig = fig or new_figure(5.4 * len(measures), 4.8)
    for k, m in enumerate(measures):
        ax = fig.add_subplot(1, len(measures), k + 1, projection="3d")
        xs, ys, zs = [], [], []
        for i, lg in enumerate(LEVELS):
            for j, w in enumerate(LEVELS):
                sel = conscious[
                    (conscious["leg_length"].astype(str) == lg)
                    & (conscious["weight"].astype(str) == w)
                ][f"{m}_asym"].dropna()
                if len(sel):
                    xs.append(i)
                    ys.append(j)
                    zs.append(float(sel.mean()))
        if zs:
            z = np.array(zs)
            colors = [f"C{int(x)}" for x in xs]
            # bar3d wants non-negative heights: a negative mean is a bar hanging below zero
            ax.bar3d(
                np.array(xs) - 0.3,
                np.array(ys) - 0.3,
                np.minimum(z, 0.0),
                0.6,
                0.6,
                np.abs(z),
                color=colors,
                alpha=0.85,
                shade=True,
            )
            lo, hi = min(0.0, float(z.min())), max(0.0, float(z.max()))
            pad = 0.05 * (hi - lo or 1.0)
            ax.set_zlim(lo - pad, hi + pad)
        ax.set_box_aspect(None, zoom=0.82)
        ax.set_xticks([0, 1, 2])
        ax.set_yticks([0, 1, 2])
        ax.set_xlabel("leg length level")
        ax.set_ylabel("weight level")
        ax.set_zlabel("asymmetry (%)")
        ax.set_title(_MEASURE_LABELS.get(m, m), fontsize="small")
    fig.suptitle("Mean asymmetry over leg length × weight (conscious walking)", fontsize="small")
    return fig


def force_curves(
    table: pd.DataFrame,
    curves: Mapping[int, Mapping[str, np.ndarray]],
    *,
    fig: Figure | None = None,
) -> Figure:
    """Fig 4.8: mean vertical ground-reaction force over stance for every combination.

    ``curves[i][side]`` is the vertical force (N) of the session in row position ``i`` of
    ``table``, sampled evenly from 0 to 100 % of stance; one panel per side (non-dominant,
    dominant), one line per setting, averaged over its sessions.

    Parameters
    ----------
    table : pandas.DataFrame
        The outcomes (module docstring).
    curves : mapping of int to mapping of str to numpy.ndarray
        ``curves[i][side]``: vertical force (N), shape (k,), of the session in row position
        ``i`` of ``table`` on side ``"nondominant"`` or ``"dominant"``.
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on (default a new one).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels (non-dominant, dominant side): force (N) against stance (%).
    """
    fig = fig or new_figure(11.0, 4.2)
    axes = fig.subplots(1, 2, sharey=True)
    settings = _settings(table)
    cmap = matplotlib.colormaps["tab20"]
    keys = [
        tuple(str(v) for v in k)
        for k in table[["leg_length", "weight", "distraction"]].itertuples(index=False)
    ]
    for ax, side in zip(axes, ("nondominant", "dominant"), strict=True):
        for k, s in enumerate(settings):
            rows = [c[side] for i, c in curves.items() if side in c and keys[i] == s]
            if not rows:
                continue
            length = min(len(r) for r in rows)
            mean = np.mean([np.asarray(r[:length], dtype=float) for r in rows], axis=0)
            ax.plot(
                np.linspace(0, 100, length),
                mean,
                color=cmap(k % cmap.N),
                linestyle="--" if s[2] == "included" else "-",
                linewidth=1.2,
                label=_label(s),
            )
        ax.set_xlabel("stance (%)")
        ax.set_title(side.replace("nond", "non-d"), fontsize="small")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("vertical force (N)")
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside right upper", fontsize="x-small")
    fig.suptitle(
        "Vertical ground-reaction force by combination (dashed: distraction device)",
        fontsize="small",
    )
    return fig


def write_figures(
    table: pd.DataFrame, curves: Mapping[int, Mapping[str, np.ndarray]], out: Path
) -> tuple[list[Path], list[str]]:
    """Write the study's figures into ``out``; the ``figures`` of :func:`~passym.gait.study.run_study`.

    ``combinations.png`` (Fig 4.5), ``leg_weight_3d.png`` (4.7), ``distraction.png`` (4.6,
    when a session has the device) and ``force_curves.png`` (4.8, when the trials give
    force curves).

    Parameters
    ----------
    table : pandas.DataFrame
        Per-session outcomes.
    curves : mapping of int to mapping of str to numpy.ndarray
        The sessions' mean vertical-force curves, as :func:`force_curves` takes them.
    out : pathlib.Path
        The folder (exists).

    Returns
    -------
    files : list of pathlib.Path
        The PNGs written.
    notes : list of str
        The figures not drawn and why.
    """
    written = [
        write_atomic(out / "combinations.png", to_png(combination_bars(table))),
        write_atomic(out / "leg_weight_3d.png", to_png(leg_weight_3d(table))),
    ]
    notes: list[str] = []
    if (table["distraction"] == "included").any():
        written.append(write_atomic(out / "distraction.png", to_png(distraction_bars(table))))
    else:
        notes.append("no session with the distraction device: no distraction figure")
    if curves:
        written.append(write_atomic(out / "force_curves.png", to_png(force_curves(table, curves))))
    else:
        notes.append("the trials give no force curves: no force-curve figure")
    return written, notes
