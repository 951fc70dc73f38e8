"""Walkers chapter, section 4: the classic walker over slopes (bifurcation diagram, Floquet
multipliers) and a basin of attraction."""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from ...plots.walker_maps import basin_figure, sweep_figure
from ...walkers import cycle as cyc
from ...walkers.basin import BasinMap
from ...walkers.model import Walker
from ...walkers.sweep import Diagram, SweepResult
from ..cells import computed, printed
from ..html import Cell, Markup, Section, code, para
from ..html import units as units_line
from .common import (
    BASIN_PHI,
    BASIN_RATE,
    SLOPES_DEG,
    Out,
)


# -- 4. sweep and basin --------------------------------------------------------------------------
def section_sweep(
    out: Out,
    classic: Walker,
    gait: cyc.Cycle,
    res: SweepResult,
    bm: BasinMap,
    n_slopes: int,
    grid: tuple[int, int],
) -> tuple[Section, dict[str, Any]]:
    """The classic walker over slopes (bifurcation diagram, Floquet multipliers) and a basin.

    Parameters
    ----------
    out : Out
    classic : passym.walkers.model.Walker
        The classic compass-gait walker.
    gait : passym.walkers.cycle.Cycle
        Its stable gait at its own slope.
    res : passym.walkers.sweep.SweepResult
        The sweep over slopes (with its diagram).
    bm : passym.walkers.basin.BasinMap
        The basin of attraction of ``gait``.
    n_slopes : int
        Number of slopes swept.
    grid : tuple of (int, int)
        Size of the basin's grid.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the slope range, the period doubling and loss of
        stability (deg), the first slopes with period two, chaos and a fall, and the
        basin's class fractions.
    """
    out.progress("walkers: bifurcation diagram and basin")
    sec = Section("The classic walker over slopes; basin of attraction", id="walkers-sweep")
    sec.add(
        units_line(
            "slopes in deg, step lengths in m, Floquet multipliers dimensionless; "
            "basin axes: post-impact stance angle (rad) and rate (rad/s)."
        )
    )
    # the sweep records a diagram (n_record > 0)
    cont, dia = res.continuation, cast(Diagram, res.diagram)
    pd = res.period_doubling
    loss = res.loss_of_stability
    sec.add(
        para(
            Markup(
                f"{code('passym.walkers.sweep.sweep')} over {n_slopes} slopes from {SLOPES_DEG[0]:g}° "
                f"to {SLOPES_DEG[1]:g}° (the CLI's {code('passym walker sweep')} default is 200): the "
                "period-one gait followed by continuation (Newton from the extrapolated previous "
                "gait, Floquet multipliers at each slope) and the brute-force diagram (the return map "
                f"iterated {dia.n_transient} steps, then {dia.lengths.shape[1]} step lengths recorded "
                "per slope, each slope starting from the previous attractor)."
            )
        )
    )
    sec.add(
        out.figure(
            "classic_sweep.png",
            sweep_figure(res, title=f"{classic.name}: bifurcation diagram (computed)"),
            "Top: step lengths after the transient (dots) and the followed period-one gait "
            "(stable solid, unstable dashed). Bottom: the gait's Floquet multipliers, |λ| and "
            "Re λ; the period doubling is where a real multiplier crosses −1.",
        )
    )
    n = dia.distinct(1e-5)
    deg = np.degrees(dia.slopes)
    first2 = next((float(d) for d, k in zip(deg, n, strict=True) if k == 2), math.nan)
    chaos = next((float(d) for d, k in zip(deg, n, strict=True) if k > 4), math.nan)
    fell = next((float(d) for d, f in zip(deg, dia.fell, strict=True) if f), math.nan)
    rows = [
        [
            "first period doubling (continuation)",
            "deg",
            printed(4.4),
            computed(math.degrees(pd) if pd is not None else math.nan),
        ],
        [
            "gait loses stability (kind)",
            "deg",
            printed("≈ 4.4 (period doubling)"),
            computed(f"{math.degrees(loss[0]):.4f} ({loss[1]})" if loss else "—"),
        ],
        ["first slope with 2 distinct step lengths (diagram)", "deg", "—", computed(first2)],
        ["first slope with more than 4 (period 8+ or chaos)", "deg", "—", computed(chaos)],
        ["first slope where the walker falls", "deg", "—", computed(fell)],
        ["slopes followed by continuation", "", "—", computed(int(cont.ok.sum()))],
    ]
    sec.add(
        out.table(
            "classic_sweep_summary.csv",
            ["quantity", "unit", Cell("published (G98)", "printed"), Cell("computed", "computed")],
            rows,
            caption="Bifurcation diagram of the classic walker",
            digits=5,
        )
    )
    rel_c = out.dict_csv("classic_sweep_cycle.csv", cont.rows())
    rel_d = out.dict_csv("classic_sweep_bifurcation.csv", dia.rows())
    sec.add(
        para(
            f"Data: {rel_c} (the followed gait and its multipliers per slope), {rel_d} "
            "(the diagram's recorded steps).",
            class_="note",
        )
    )
    sub = sec.sub("Basin of attraction", id="walkers-basin")
    cli = (
        f'--phi "{BASIN_PHI[0]:g} rad..{BASIN_PHI[1]:g} rad" '
        f'--rate "{BASIN_RATE[0]:g} rad/s..{BASIN_RATE[1]:g} rad/s"'
    )
    sub.add(
        para(
            Markup(
                f"{code('passym.walkers.basin.basin')} on a {grid[0]}×{grid[1]} grid of post-impact "
                f"states (stance angle × stance rate, the swing rate held at the gait's "
                f"{bm.rate_sw:.4g} rad/s, both feet on the slope), each start walked up to "
                f"{bm.max_steps} steps and called converged within {bm.tol:g} (max norm) of the gait. "
                f"The window is φ_st {BASIN_PHI[0]:g}…{BASIN_PHI[1]:g} rad × φ̇_st {BASIN_RATE[0]:g}…"
                f"{BASIN_RATE[1]:g} rad/s, around the thin basin. The report keeps the grid modest; "
                f"{code('passym walker basin classic.toml')} draws 200×200 by default (the same "
                f"window with {code(cli)})."
            )
        )
    )
    sub.add(
        out.figure(
            "classic_basin.png",
            basin_figure(
                bm, title=f"{classic.name}: basin of attraction ({grid[0]}×{grid[1]}, computed)"
            ),
            "Basin of attraction of the classic walker's stable gait (cross): the thin blue "
            "region converges, white falls.",
        )
    )
    frac = bm.fraction
    sub.add(
        out.table(
            "classic_basin_fractions.csv",
            ["class", Cell("fraction of the grid (computed)", "computed")],
            [[k, v] for k, v in frac.items()],
            caption="Basin classes",
            digits=4,
        )
    )
    rel_b = out.dict_csv("classic_basin.csv", bm.rows())
    sub.add(para(f"Data: {rel_b} (every grid point and its class).", class_="note"))
    return sec, {
        "slopes_deg": [float(deg[0]), float(deg[-1])],
        "n_slopes": int(deg.size),
        "period_doubling_deg": math.degrees(pd) if pd is not None else None,
        "loss_of_stability": (
            {"slope_deg": math.degrees(loss[0]), "kind": loss[1]} if loss else None
        ),
        "first_period_two_deg": first2,
        "first_chaos_deg": chaos,
        "first_fall_deg": fell,
        "followed": int(cont.ok.sum()),
        "basin": {
            "grid": list(grid),
            "fraction": frac,
            "seconds": bm.seconds,
            "max_steps": bm.max_steps,
            "tol": bm.tol,
        },
    }
