"""Walkers chapter, sections 1-2a: the published gaits reproduced and the base walker's gait."""

from __future__ import annotations

import math
from typing import Any

from ...plots.walkers import (
    joint_angle_figure,
    phase_portrait_figure,
)
from ...walkers import cycle as cyc
from ...walkers.gait import StepTrajectory, sample_walk, walk, walker_angles
from ...walkers.model import Walker
from ...walkers.sweep import Continuation
from ..cells import computed, printed, verdict
from ..html import Cell, Markup, Section, bullet_list, code, para
from ..html import units as units_line
from .common import (
    GARCIA,
    GOSWAMI,
    PUBLISHED,
    SAMPLE_RATE,
    SOURCES,
    WALKER_HEADER,
    Out,
    multipliers_text,
    stable_gait,
    walker_rows,
    y_next_state,
)

#: Columns of a gait found: its post-impact walker state, first step and multipliers.
_GAIT_HEADER = [
    "φ_st (rad)",
    "φ_sw (rad)",
    "φ̇_st (rad/s)",
    "φ̇_sw (rad/s)",
    "step length (m)",
    "step time (s)",
    "Floquet multipliers λ",
    "max |λ|",
]


def _gait_cells(c: cyc.Cycle) -> list[object]:
    """A gait's values under :data:`_GAIT_HEADER`."""
    step = c.steps[0]
    return [*c.walker_angles, step.length, step.time, multipliers_text(c.floquet), c.max_multiplier]


# -- 1. published gaits -----------------------------------------------------------------------
def section_published(
    out: Out,
    classic: Walker,
    simplest: Walker,
    searches: dict[str, cyc.CycleSearch],
    classic_pd: float | None,
    simplest_cont: Continuation,
) -> tuple[Section, dict[str, Any]]:
    """The published gaits of the classic compass gait and the simplest walking model.

    Parameters
    ----------
    out : Out
    classic : passym.walkers.model.Walker
        The classic compass-gait walker (Goswami et al. 1998).
    simplest : passym.walkers.model.Walker
        The simplest walking model (Garcia et al. 1998).
    searches : dict of str to passym.walkers.cycle.CycleSearch
        The gaits found for each walker, under ``"classic"`` and ``"simplest"``.
    classic_pd : float or None
        Slope (rad) of the classic walker's first period doubling, from the sweep.
    simplest_cont : passym.walkers.sweep.Continuation
        The simplest walker's stable gait followed over slopes (rad).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: each published value (see :data:`PUBLISHED`) against
        the computed one, and every gait found (post-impact state, step length in m, step
        time in s, Floquet multipliers).
    """
    out.progress("walkers: published gaits")
    sec = Section("Published gaits reproduced", id="walkers-published")
    sec.add(
        units_line(
            "lengths in m along the slope, times in s, angles in rad (stance angle: "
            "post-impact angle of the stance leg from the slope normal), rates in "
            "rad/s, slopes in deg or rad as labelled; Floquet multipliers are "
            "dimensionless (a gait is stable when every |λ| < 1)."
        )
    )
    sec.add(
        para(
            Markup(
                "Two walkers whose gaits are published, found from scratch by "
                f"{code('passym.walkers.cycle.find_cycles')} (no initial guess: a grid of post-impact "
                "states, Newton on the step-to-step return map, deflation for nearby gaits). "
                f"<b>Classic compass gait</b> ({code('classic.toml')}): legs "
                "1 m with 5 kg at 0.5 m, hip 10 kg, on 3°. <b>Simplest walking model</b> "
                f"({code('simplest.toml')}): hip mass 1 kg, feet 10 mg (m/M = 1e-5, the paper's limit "
                "m/M → 0 to well below its quoted digits), legs 1 m, γ = 0.009 rad."
            )
        )
    )
    sc, ss = searches["classic"], searches["simplest"]
    c_st = stable_gait(sc)
    s_long = stable_gait(ss)
    s_short = next((c for c in ss.cycles if not c.stable), None)
    loss = simplest_cont.loss_of_stability()
    s_pd = simplest_cont.period_doubling()
    found = {
        "classic_step_length": c_st.steps[0].length,
        "classic_step_time": c_st.steps[0].time,
        "classic_period_doubling": math.degrees(classic_pd) if classic_pd is not None else math.nan,
        "simplest_long": float(s_long.x[0]),
        "simplest_short": float(s_short.x[0]) if s_short is not None else math.nan,
        "simplest_period_doubling": s_pd if s_pd is not None else math.nan,
    }
    rows, summary = [], {}
    for key, (model, qty, unit, pub, tol, src) in PUBLISHED.items():
        v = found[key]
        ok = bool(math.isfinite(v) and abs(v - pub) <= tol)
        summary[key] = {
            "model": model,
            "quantity": qty,
            "unit": unit,
            "published": pub,
            "computed": v,
            "tolerance": tol,
            "agrees": ok,
            "source": SOURCES[src],
        }
        rows.append(
            [
                model,
                qty,
                unit,
                printed(pub),
                computed(v),
                f"± {tol:g}",
                verdict(ok),
                src,
            ]
        )
    stab = ("stable" if c_st.stable else "unstable", "stable" if s_long.stable else "unstable")
    rows.append(
        [
            "classic compass gait, 3°",
            "stability of the published gait",
            "",
            printed("stable"),
            computed(stab[0]),
            "",
            verdict(c_st.stable),
            "G98",
        ]
    )
    rows.append(
        [
            "simplest walking model, γ = 0.009 rad",
            "stability of the long / short gait",
            "",
            printed("stable / unstable"),
            computed(f"{stab[1]} / {'unstable' if s_short and not s_short.stable else '?'}"),
            "",
            verdict(s_long.stable and s_short is not None and not s_short.stable),
            "Ga98",
        ]
    )
    if loss is not None:
        rows.append(
            [
                "simplest walking model",
                "long gait stable for γ below (rad)",
                "rad",
                printed(0.015),
                computed(loss[0]),
                "± 0.0002",
                verdict(abs(loss[0] - 0.015) <= 2e-4),
                "Ga98",
            ]
        )
        summary["simplest_stable_below"] = {
            "published": 0.015,
            "computed": loss[0],
            "kind": loss[1],
        }
    sec.add(
        out.table(
            "published_vs_computed.csv",
            [
                "model",
                "quantity",
                "unit",
                Cell("published", "printed"),
                Cell("computed (passym)", "computed"),
                "tolerance",
                "verdict",
                "source",
            ],
            rows,
            caption="Published vs computed",
            digits=5,
        )
    )
    sec.add(
        bullet_list(
            [
                f"G98: {GOSWAMI}.",
                f"Ga98: {GARCIA}.",
                (
                    "Period doubling: the slope where a real Floquet multiplier of the "
                    "followed period-one gait crosses −1 (continuation, "
                    "passym.walkers.sweep), interpolated between neighbouring slopes."
                ),
            ]
        )
    )
    grows = []
    for _label, w, search in (("classic", classic, sc), ("simplest", simplest, ss)):
        for c in search.cycles:
            grows.append([w.name, "stable" if c.stable else "unstable", *_gait_cells(c)])
    sec.add(
        out.table(
            "published_gaits.csv",
            ["walker", "gait", *_GAIT_HEADER],
            grows,
            caption="Every gait found (computed): post-impact walker state, step, "
            "Floquet multipliers",
            digits=5,
        )
    )
    sec.add(
        para(
            f"The simplest model's third multiplier is ~0 ({abs(s_long.floquet[2]):.1e}): the swing "
            "leg is massless in the limit, so its own dynamics leave no memory. The published "
            "papers give stability, not these multipliers' values; the multipliers are computed "
            "only (eigenvalues of the central-difference Jacobian of the return map at the gait).",
            class_="note",
        )
    )
    summary["gaits"] = {
        label: [
            {
                "stable": c.stable,
                "x": c.x.tolist(),
                "step_length_m": c.steps[0].length,
                "step_time_s": c.steps[0].time,
                "floquet": [[z.real, z.imag] for z in c.floquet],
                "max_abs_floquet": c.max_multiplier,
            }
            for c in s.cycles
        ]
        for label, s in (("classic", sc), ("simplest", ss))
    }
    return sec, summary


# -- 2. the base walker -----------------------------------------------------------------------
def section_base(
    out: Out, base: Walker, search: cyc.CycleSearch, walk_steps: int
) -> tuple[Section, dict[str, Any], list[StepTrajectory]]:
    """The base walker: its parameters, gaits, steps on the stable gait and their figures.

    Parameters
    ----------
    out : Out
    base : passym.walkers.model.Walker
        The symmetric base walker (``base.toml``).
    search : passym.walkers.cycle.CycleSearch
        Its gaits.
    walk_steps : int
        Steps walked from the stable gait.

    Returns
    -------
    tuple of (Section, dict of str to object, list of passym.walkers.gait.StepTrajectory)
        The section; its summary (the stable gait's state, walker angles, step length in
        m, step time in s and Floquet multipliers, the number of gaits, the walk's
        asymmetry); and the sampled steps of the walk.
    """
    out.progress("walkers: base walker gait")
    sec = Section("The base walker (Fig 3.8a)", id="walkers-base")
    sec.add(
        units_line(
            "masses in kg, distances in m (from the hip, along the leg), angles "
            "in rad or deg as labelled (walker angles: each leg's foot→hip "
            "direction from the slope normal, counter-clockwise positive), rates "
            "in rad/s, times in s, energies in J."
        )
    )
    sec.add(
        para(
            Markup(
                "The thesis prints no parameters for its Fig 3.8 walkers. passym's base walker "
                f"({code('base.toml')}) is a symmetric compass gait with two masses per leg (a 3 kg "
                "thigh mass 0.25 m and a 2 kg shank mass 0.75 m below the hip), a 10 kg hip mass and "
                "1 m legs on a 3° slope."
            )
        )
    )
    sec.add(
        out.table(
            "base_walker.csv",
            WALKER_HEADER,
            walker_rows(base),
            caption="Base walker parameters (input, base.toml)",
        )
    )
    g = stable_gait(search)
    rows = []
    for c in search.cycles:
        rows.append(["stable" if c.stable else "unstable", c.period, *_gait_cells(c)])
    sec.add(
        out.table(
            "base_gaits.csv",
            ["gait", "period (steps)", *_GAIT_HEADER],
            rows,
            caption="Gaits of the base walker (computed, found from scratch)",
            digits=5,
        )
    )
    w = walk(base, g.state, stance=g.stance, steps=walk_steps)
    srows = []
    for k, s in enumerate(w.steps, start=1):
        a = walker_angles(base, y_next_state(s))  # walked on the stable gait: no step falls
        srows.append([k, s.stance, s.landing, s.length, s.time, s.energy_lost, a[0], a[2], a[3]])
    sec.add(
        out.table(
            "base_steps.csv",
            [
                "step",
                "stance leg",
                "landing foot (names the step)",
                "length (m)",
                "time (s)",
                "energy lost at impact (J)",
                "φ_st after (rad)",
                "φ̇_st after (rad/s)",
                "φ̇_sw after (rad/s)",
            ],
            srows,
            caption=f"{walk_steps} steps walked from the stable gait (computed): "
            "every step the same",
            digits=7,
        )
    )
    trajs = sample_walk(base, w, rate=SAMPLE_RATE)
    sec.add(
        out.figure(
            "base_joint_angles.png",
            joint_angle_figure(
                base, trajs, title=f"joint angles: {base.name}, {walk_steps} steps on the gait"
            ),
            "Joint angles of the base walker on its stable gait, each step from its impact; left "
            "(blue) and right (red) stance steps coincide, so the bottom panel (each step minus "
            "the previous one) is zero.",
        )
    )
    sec.add(
        out.figure(
            "base_phase_portrait.png",
            phase_portrait_figure(base, trajs, title=f"phase portrait: {base.name}"),
            "Phase portrait of the base walker's gait: each leg's angle against its rate, stance "
            "solid, swing dashed, impact jumps grey; the loop closes (a period-one gait).",
        )
    )
    summary = {
        "gait": {
            "x": g.x.tolist(),
            "walker_angles": list(g.walker_angles),
            "step_length_m": g.steps[0].length,
            "step_time_s": g.steps[0].time,
            "floquet": [[z.real, z.imag] for z in g.floquet],
            "max_abs_floquet": g.max_multiplier,
            "stable": g.stable,
        },
        "n_gaits": len(search.cycles),
        "message": search.message,
        "walk_asymmetry": w.asymmetry(),
    }
    return sec, summary, trajs
