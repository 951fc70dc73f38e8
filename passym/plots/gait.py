"""Figure of one walking trial: forces with events, heel trajectories, left-vs-right bars.

Same conventions as :mod:`passym.plots.chains`: a :class:`~matplotlib.figure.Figure` on the
Agg canvas (never pyplot), every axis labelled with its unit. Left is blue, right red;
heel strikes are solid vertical lines, toe-offs dashed; the analysis window is shaded.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from .chains import new_figure

if TYPE_CHECKING:
    from ..gait.trial import TrialAnalysis

SIDE_COLOUR = {"left": "C0", "right": "C3", None: "0.5"}
BARS = (
    ("step_length", "step length", "m"),
    ("step_time", "step time", "s"),
    ("stance_time", "stance", "s"),
    ("peak_vertical", "peak vertical", "N"),
    ("peak_braking", "peak braking", "N"),
    ("peak_propulsive", "peak propulsive", "N"),
)


def trial_figure(analysis: TrialAnalysis, title: str = "", *, fig: Figure | None = None) -> Figure:
    """Vertical and AP plate forces with events, heel AP trajectories and per-side bars.

    ``analysis`` is a :class:`passym.gait.trial.TrialAnalysis`.

    Parameters
    ----------
    analysis : passym.gait.trial.TrialAnalysis
        The analysed trial: its ``series`` (plate forces in N on the analog clock, heel and
        pelvis AP positions in m, events and the analysis window in s) and its ``report``.
    title : str, optional
        Heading of the figure title; default the report's file name.
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on; by default a new 11 × 10 inch one.

    Returns
    -------
    matplotlib.figure.Figure
        Three time panels (vertical GRF, AP GRF, heel AP position) above one bar panel per
        measure (left/right mean ± SD).
    """
    s = analysis.series
    rep = analysis.report
    fig = fig or new_figure(11.0, 10.0)
    gs = fig.add_gridspec(4, len(BARS), height_ratios=[1.0, 1.0, 1.0, 0.9])
    ax_v = fig.add_subplot(gs[0, :])
    ax_ap = fig.add_subplot(gs[1, :], sharex=ax_v)
    ax_h = fig.add_subplot(gs[2, :], sharex=ax_v)
    t_an = s["t_analog"]
    d = s["direction"]
    for plate, f in sorted(s["plate_forces"].items()):
        side = s["plate_sides"].get(plate)
        col = SIDE_COLOUR.get(side, "0.5")
        lab = f"FP{plate}" + (f" ({side})" if side else "")
        ax_v.plot(
            t_an, f[:, 2], color=col, lw=1.0, label=lab, ls="-" if plate % 2 else (0, (4, 1.5))
        )
        ax_ap.plot(
            t_an, f[:, :2] @ d, color=col, lw=1.0, label=lab, ls="-" if plate % 2 else (0, (4, 1.5))
        )
    t_pts = s["t_pts"]
    for side in ("left", "right"):
        h = s["heel_ap"].get(side)
        if h is not None:
            ax_h.plot(t_pts, h, color=SIDE_COLOUR[side], lw=1.2, label=f"{side} heel")
        for kind, ls in (("heel_strike", "-"), ("toe_off", "--")):
            for t in s["events"][side][kind]:
                for ax in (ax_v, ax_ap, ax_h):
                    ax.axvline(t, color=SIDE_COLOUR[side], lw=0.6, ls=ls, alpha=0.45)
        if h is not None:
            hs = np.asarray(s["events"][side]["heel_strike"], float)
            if hs.size:
                ax_h.plot(
                    hs,
                    np.interp(hs, t_pts, np.nan_to_num(h, nan=np.nanmean(h))),
                    "o",
                    color=SIDE_COLOUR[side],
                    ms=3.5,
                )
    if s.get("pelvis_ap") is not None:
        ax_h.plot(t_pts, s["pelvis_ap"], color="0.4", lw=0.9, ls=":", label="pelvis centre")
    ws, we = s["window"]
    for ax in (ax_v, ax_ap, ax_h):
        ax.axvspan(ws, we, color="0.92", zorder=0)
        ax.grid(alpha=0.3)
    ax_v.set_ylabel("vertical GRF (N)")
    ax_ap.set_ylabel("AP GRF (N)\n+ propulsive, − braking")
    ax_h.set_ylabel(f"heel AP along {rep['axes']['walking_direction']} (m)")
    ax_h.set_xlabel("time on the file's clock (s)")
    for ax in (ax_v, ax_ap, ax_h):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=7, ncol=4)
    summary = s["summary"]
    for k, (key, name, unit) in enumerate(BARS):
        ax = fig.add_subplot(gs[3, k])
        means = [summary[side][key]["mean"] for side in ("left", "right")]
        sds = [summary[side][key]["sd"] or 0.0 for side in ("left", "right")]
        ns = [summary[side][key]["n"] for side in ("left", "right")]
        vals = [m if m is not None else 0.0 for m in means]
        ax.bar(
            [0, 1],
            vals,
            yerr=sds,
            color=[SIDE_COLOUR["left"], SIDE_COLOUR["right"]],
            capsize=3,
            alpha=0.85,
        )
        ax.set_xticks([0, 1], [f"L\nn={ns[0]}", f"R\nn={ns[1]}"], fontsize=7)
        ax.set_title(name, fontsize=8)
        ax.set_ylabel(unit, fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
        asym = rep["symmetry"].get(key, {}).get("percent_asymmetry")
        if asym is not None:
            ax.text(
                0.5,
                0.98,
                f"{asym:+.1f} %",
                transform=ax.transAxes,
                ha="center",
                va="top",
                fontsize=7,
            )
        for i, m in enumerate(means):
            if m is None:
                ax.text(i, 0, "n/a", ha="center", va="bottom", fontsize=7)
    head = title or rep.get("file", "")
    fig.suptitle(
        f"{head} — {rep['environment']}, window {rep['window']['request']}; "
        "bars: mean ± SD, % = eq. 3.29 (L−R)/(½(L+R))",
        fontsize=9,
    )
    return fig


def figure_bytes(fig: Figure, fmt: str = "png", dpi: int = 110) -> bytes:
    """Render ``fig`` in ``fmt`` (png, pdf or svg).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to render.
    fmt : str, optional
        File format: ``"png"``, ``"pdf"`` or ``"svg"``.
    dpi : int, optional
        Resolution (dots per inch) of raster output.

    Returns
    -------
    bytes
        The rendered file's content.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    return buf.getvalue()
