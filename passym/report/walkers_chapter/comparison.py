"""Walkers chapter, section 3: the asymmetric walkers against the base walker (exact and near
match, Table 3.5, Fig 3.9)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ...core.symmetry import asymmetry
from ...plots.chains import new_figure
from ...plots.walkers import (
    joint_angle_overlay,
)
from ...walkers import cycle as cyc
from ...walkers.compare import compare_walkers
from ...walkers.gait import StepTrajectory, Walk, sample_walk, walk
from ...walkers.model import LEFT, RIGHT, Walker
from ...walkers.published import PRINTED_TABLE_3_5
from ...walkers.walk_compare import angle_differences, max_state_difference, step_asymmetry
from ..cells import computed
from ..html import Cell, Markup, Section, code, para
from ..html import units as units_line
from ..table_3_5 import ours_row, table_3_5
from .common import (
    DIFF_FLOOR,
    SAMPLE_RATE,
    STEPS,
    WALKER_HEADER,
    Out,
    multipliers_text,
    stable_gait,
    walker_rows,
    y_next_state,
)


# -- 3. comparison with the asymmetric walkers --------------------------------------------------
def difference_figure(
    pairs: Sequence[
        tuple[str, Walker, list[StepTrajectory], Walker, list[StepTrajectory], Walk, Walk]
    ],
) -> Figure:
    """|Δφ| (rad, log scale) of each pair's walks against time, with the post-impact state
    differences marked at each heel strike.

    Parameters
    ----------
    pairs : sequence of tuple
        Per pair: its label, walker A, A's sampled steps, walker B, B's sampled steps, and
        the two walks (:class:`~passym.walkers.gait.Walk`, neither falling). Times in s,
        chain states in rad and rad/s.

    Returns
    -------
    matplotlib.figure.Figure
        max |Δφ| within each step and max |Δ state| after each impact (log scale) against
        walker A's time (s).
    """
    fig = new_figure(9.0, 4.6)
    ax = fig.add_subplot()
    for k, (label, wa, ta, wb, tb, walk_a, walk_b) in enumerate(pairs):
        curves = angle_differences(wa, ta, wb, tb)
        for i, (t, d) in enumerate(curves):
            ax.plot(
                t,
                np.maximum(d, DIFF_FLOOR),
                color=f"C{k}",
                lw=1.2,
                label=f"{label}: max |Δφ| within each step" if i == 0 else None,
            )
        ti = np.cumsum([s.time for s in walk_a.steps])
        dy = [
            max(float(np.max(np.abs(y_next_state(sa) - y_next_state(sb)))), DIFF_FLOOR)
            for sa, sb in zip(walk_a.steps, walk_b.steps, strict=False)  # steps both have
            if not (sa.fell or sb.fell)  # a fall has no post-impact state
        ]
        ax.plot(
            ti[: len(dy)],
            dy,
            "o",
            color=f"C{k}",
            ms=4,
            mfc="none",
            label=f"{label}: max |Δ state| after each impact",
        )
    ax.set_yscale("log")
    ax.axhline(DIFF_FLOOR, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("time (s), base walker's clock")
    ax.set_ylabel("difference from the base walker (rad, rad/s)")
    ax.set_title(
        f"Asymmetric walkers against the base walker, {STEPS} steps from its gait "
        f"(floor {DIFF_FLOOR:g})",
        fontsize="medium",
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="center right", fontsize="small")
    return fig


def _short(w: Walker, name: str) -> Walker:
    """``w`` under a short name (figure legends)."""
    return replace(w, name=name)


def section_compare(
    out: Out,
    base: Walker,
    exact: Walker,
    near: Walker,
    base_gait: cyc.Cycle,
    searches: dict[str, cyc.CycleSearch],
) -> tuple[Section, dict[str, Any]]:
    """The asymmetric walkers against the base walker (Fig 3.8, Table 3.5, Fig 3.9).

    Parameters
    ----------
    out : Out
    base : passym.walkers.model.Walker
        The symmetric base walker.
    exact : passym.walkers.model.Walker
        Its exact asymmetric match (``asymmetric.toml``).
    near : passym.walkers.model.Walker
        The near match (``asymmetric_near.toml``, the exact one rounded).
    base_gait : passym.walkers.cycle.Cycle
        The base walker's stable gait, from which all three walk.
    searches : dict of str to passym.walkers.cycle.CycleSearch
        The gaits found for each walker, under ``"base"``, ``"exact"`` and ``"near"``.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the KMC comparisons, the largest walk differences,
        Table 3.5 (ours beside the printed %) and each walker's own stable gait.
    """
    out.progress("walkers: asymmetric walkers against the base walker")
    sec = Section(
        "Asymmetric walkers against the base walker (Fig 3.8, Table 3.5, Fig 3.9)",
        id="walkers-compare",
    )
    sec.add(
        units_line(
            "M in kg·m², G in kg·m; relative differences |a − b| / max(|a|, |b|); "
            "step lengths in m; asymmetries in % (eq. 3.29); angles in deg in the "
            "figures, differences in rad / rad/s on a log scale."
        )
    )
    sec.add(
        para(
            Markup(
                "Two asymmetric partners of the base walker, both with a heavier hip (11 kg) and a "
                "heavier left thigh mass (3.6 kg at 0.3 m), as the thesis's Fig 3.8b describes: the "
                f"<b>exact match</b> ({code('asymmetric.toml')}), whose other masses and places are "
                "solved so that every coefficient equals the base walker's "
                f"({code('passym.walkers.match.design_matched_walker')}, kept to 12 digits), and the "
                f"<b>near match</b> ({code('asymmetric_near.toml')}), the same walker rounded to "
                "0.1 kg and 1 cm."
            )
        )
    )
    sec.add(
        out.table(
            "asymmetric_walkers.csv",
            WALKER_HEADER,
            walker_rows(exact) + walker_rows(near),
            caption="The asymmetric walkers (inputs)",
        )
    )

    # coefficients
    ce, cn = compare_walkers(base, exact), compare_walkers(base, near)
    strict = (
        compare_walkers(base, exact, tol=1e-9).matched,
        compare_walkers(base, near, tol=1e-9).matched,
    )
    rows = []
    for re_, rn in zip(ce.rows, cn.rows, strict=True):
        unit = "kg·m²" if ".M" in re_.name else "kg·m"
        rows.append(
            [
                re_.name,
                unit,
                computed(re_.a),
                computed(re_.b),
                re_.rel_diff,
                computed(rn.b),
                rn.rel_diff,
            ]
        )

    def yn(b: bool) -> str:
        """Yes or no.

        Parameters
        ----------
        b : bool
            The flag.

        Returns
        -------
        str
            ``"yes"`` or ``"no"``.
        """
        return "yes" if b else "no"

    sec.sub(
        "Coefficients compared",
        Markup(
            out.table(
                "compare_kmc.csv",
                [
                    "coefficient",
                    "unit",
                    Cell("base", "computed"),
                    Cell("exact match", "computed"),
                    "rel. diff. (exact)",
                    Cell("near match", "computed"),
                    "rel. diff. (near)",
                ],
                rows,
                caption=f"Walker KMCs (passym.walkers.compare.compare_walkers; passive, B "
                f"scaled by the best common factor: exact {ce.scale:.12g}, near "
                f"{cn.scale:.6g})",
                digits=7,
            )
            + para(
                f"Largest relative difference: exact match {ce.max_rel_diff:.2g} ({ce.worst}), "
                f"near match {cn.max_rel_diff:.2g} ({cn.worst}). Matched at 1 % tolerance: "
                f"exact {yn(ce.matched)}, near {yn(cn.matched)}; at 1e-9: exact "
                f"{yn(strict[0])}, near {yn(strict[1])}.",
                class_="note",
            )
        ),
        id="walkers-compare-kmc",
    )

    # walking together
    y0 = base_gait.state
    ws = {"base": base, "exact": exact, "near": near}
    walks = {k: walk(w, y0, stance=base_gait.stance, steps=STEPS) for k, w in ws.items()}
    trajs = {k: sample_walk(w, walks[k], rate=SAMPLE_RATE) for k, w in ws.items()}
    short = {
        "base": _short(base, "base walker"),
        "exact": _short(exact, "exact match"),
        "near": _short(near, "near match"),
    }
    pairs = [
        (lbl, short["base"], trajs["base"], short[k], trajs[k], walks["base"], walks[k])
        for k, lbl in (("exact", "exact match"), ("near", "near match"))
    ]
    d_exact = max_state_difference(walks["base"], walks["exact"])
    d_near = max_state_difference(walks["base"], walks["near"])
    walk_sec = sec.sub("Walking from the same state", id="walkers-compare-walk")
    walk_sec.add(
        out.figure(
            "compare_difference.png",
            difference_figure(pairs),
            f"All three walkers start from the base walker's gait state (left stance) and walk "
            f"{STEPS} steps. Largest difference from the base walker (post-impact states and step "
            f"times, max norm): exact match {d_exact:.1g} (round-off: the same steps to the last "
            f"digits), near match {d_near:.2g} (rad, rad/s, s).",
        )
    )
    srows = [
        [k, i, s.stance, s.landing, s.length, s.time]
        for k, w in walks.items()
        for i, s in enumerate(w.steps, start=1)
    ]
    rel = out.csv(
        "compare_walks.csv",
        ["walker", "step", "stance leg", "landing foot", "length (m)", "time (s)"],
        srows,
    )
    walk_sec.add(para(f"Data: {rel} (every step of the three walks).", class_="note"))
    grows, own = [], {}
    for k, w in ws.items():
        c = stable_gait(searches[k])
        lengths = {s.landing: s.length for s in c.steps}
        la, lr = lengths.get(LEFT, c.steps[0].length), lengths.get(RIGHT, c.steps[0].length)
        own[k] = {
            "left_m": la,
            "right_m": lr,
            "asymmetry": asymmetry(la, lr),
            "period": c.period,
            "floquet": [[z.real, z.imag] for z in c.floquet],
        }
        grows.append(
            [
                w.name,
                c.period,
                la,
                lr,
                own[k]["asymmetry"],
                multipliers_text(c.floquet),
                c.max_multiplier,
            ]
        )
    walk_sec.add(
        out.table(
            "own_gaits.csv",
            [
                "walker",
                "return map (steps)",
                "left step (m)",
                "right step (m)",
                "left/right asymmetry (fraction, eq. 3.29)",
                "Floquet multipliers λ",
                "max |λ|",
            ],
            grows,
            caption="Each walker's own stable gait (computed): the exact match walks the base "
            "gait, the near match settles into a limping one",
            digits=5,
        )
    )
    lam_b = np.sort(np.abs(stable_gait(searches["base"]).floquet) ** 2)
    lam_e = np.sort(np.abs(stable_gait(searches["exact"]).floquet))
    walk_sec.add(
        para(
            "An asymmetric walker returns to its section only after a stride (two steps), so its "
            "multipliers are those of a two-step map: the exact match's |λ| equal the squares of "
            f"the base walker's one-step |λ| (largest difference {np.max(np.abs(lam_b - lam_e)):.1e}).",
            class_="note",
        )
    )

    # Table 3.5
    asym = {
        "exact": step_asymmetry(walks["base"], walks["exact"]),
        "near": step_asymmetry(walks["base"], walks["near"]),
    }
    t35 = [
        ours_row(
            label,
            {s: (a["mean_a_m"], a["mean_b_m"], a["fraction"]) for s, a in asym[k].items()},
            "computed (passym's pair)",
        )
        for k, label in (
            ("exact", "ours: base vs exact match"),
            ("near", "ours: base vs near match"),
        )
    ]
    sec.sub(
        "Table 3.5: step-length asymmetry between the systems",
        Markup(
            para(
                "Thesis eq. 3.29, (A − B) / (0.5 (A + B)), between the two systems' mean left "
                f"step lengths and between their mean right step lengths over {STEPS} steps "
                f"({STEPS // 2} left, {STEPS // 2} right), every walker starting from the base "
                "walker's gait state on the left stance leg; a left step ends with the left foot "
                "landing. The thesis's walkers' parameters were not printed: the printed row is "
                "theirs, the computed rows are passym's pair, not a recomputation of theirs."
            )
            + table_3_5(out, t35)
            + para(
                "The thesis's text (§3.2.3) gives 9.6 % for the right step, its Table 3.5 "
                "9.5 %. An exact match has no asymmetry to the last digits; rounding the exact "
                "match to workshop precision already gives differences of a few percent.",
                class_="note",
            )
        ),
        id="walkers-table3-5",
    )

    # Fig 3.9
    fig_sec = sec.sub("Fig 3.9: joint angles of the two systems", id="walkers-fig3-9")
    fig_sec.add(
        out.figure(
            "fig3_9_near.png",
            joint_angle_overlay(
                short["base"],
                trajs["base"],
                short["near"],
                trajs["near"],
                title="Fig 3.9 analogue: base walker (solid) vs near match (dashed)",
            ),
            f"Fig 3.9 analogue (ours): joint angles of the base walker and the near match over "
            f"{STEPS} steps, each step from its impact, steps overlaid and coloured by stance leg "
            "(blue left, red right); bottom: near − base of matching steps. Close, not equal.",
        )
    )
    fig_sec.add(
        out.figure(
            "fig3_9_exact.png",
            joint_angle_overlay(
                short["base"],
                trajs["base"],
                short["exact"],
                trajs["exact"],
                title="base walker (solid) vs exact match (dashed)",
            ),
            "The same for the exact match: the curves coincide and the difference is zero to "
            "round-off.",
        )
    )
    summary = {
        "kmc": {"exact": ce.to_dict(), "near": cn.to_dict()},
        "max_walk_difference": {"exact": d_exact, "near": d_near},
        "table3_5": {
            "printed_pct": PRINTED_TABLE_3_5,
            "printed_text_right_pct": 9.6,
            "ours": asym,
            "steps": STEPS,
            "note": "ours is passym's pair, not the thesis's walkers "
            "(their parameters were not printed)",
        },
        "own_gaits": own,
    }
    return sec, summary
