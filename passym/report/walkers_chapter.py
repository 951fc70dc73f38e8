"""Report chapter: passive dynamic walkers (thesis §3.2: Table 3.4, Fig 3.8, Table 3.5, Fig 3.9).

Everything shown is *computed* by passym from the bundled walker files
(``passym/examples/walkers``) unless it is labelled *published* (quoted from Goswami, Thuilot
& Espiau 1998 and Garcia, Chatterjee, Ruina & Coleman 1998) or *printed* (quoted from the
thesis). The thesis prints no parameters for its Fig 3.8 walkers, so the base walker and its
asymmetric partners are passym's own pair: the Table 3.5 reproduction is ours, shown beside
the printed percentages, not a recomputation of the thesis's walkers.

Sections:

1. published gaits reproduced (classic compass gait, simplest walking model), with Floquet
   multipliers;
2. the base walker: its gait, its walker KMCs, counts and relations, which asymmetric walkers
   can match a symmetric one (with the 6 kg-left-leg example), and the typos of the printed
   Table 3.4 / appendix B formulas;
3. the asymmetric walkers against the base walker (exact and near match, Table 3.5, Fig 3.9);
4. the classic walker over slopes (bifurcation diagram, Floquet multipliers) and a basin of
   attraction;
5. an animation of the base walker (GIF, embedded) and a still frame.

Units: SI throughout (m, s, kg, rad, rad/s) with slopes also in degrees; every table is also
written as a CSV (same header, full precision) under ``out_dir/walkers/``.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`).
"""

from __future__ import annotations

import base64
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from importlib.resources import files
from pathlib import Path
from typing import Any, ClassVar, cast

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from ..chains.model import PointMass
from ..plots.chains import new_figure
from ..plots.walker_maps import basin_figure, sweep_figure
from ..plots.walkers import (
    animate_walk,
    joint_angle_figure,
    joint_angle_overlay,
    phase_portrait_figure,
    walker_frame,
)
from ..walkers import cycle as cyc
from ..walkers import kmc as wkmc
from ..walkers.basin import BasinMap, basin
from ..walkers.compare import compare_walkers
from ..walkers.gait import Step, StepTrajectory, Walk, sample_walk, walk, walker_angles
from ..walkers.io import load_walker
from ..walkers.match import matching_analysis
from ..walkers.model import LEFT, RIGHT, Leg, Walker
from ..walkers.sweep import Continuation, Diagram, SweepResult, continue_cycle, sweep
from .files import Progress, WalkerChapterFiles, plain_value
from .html import Cell, Chapter, Markup, Section, bullet_list, code, escape, para
from .html import units as units_line

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "walkers")

# -- settings -------------------------------------------------------------------------------
STEPS = 10  # the thesis compares its walkers "after ten steps" (§3.2.2)
SAMPLE_RATE = 200.0  # Hz, sampling of the swing phases for figures
SLOPES_DEG = (0.5, 6.0)  # classic-walker sweep range (deg)
N_SLOPES, N_TRANSIENT, N_RECORD = 100, 150, 32  # the CLI default is 200 slopes
BASIN_GRID = (60, 60)  # the CLI default (`passym walker basin`) is 200 x 200
BASIN_PHI = (0.15, 0.55)  # rad: window around the classic gait's thin basin
BASIN_RATE = (-2.1, -0.7)  # rad/s
BASIN_STEPS = 60
ANIM_STEPS, ANIM_FPS, ANIM_DPI = 6, 20, 72
MAX_GIF_BYTES = 1_500_000
SIMPLEST_PD_SLOPES = (0.013, 0.017, 9)  # rad: continuation of the simplest walker's gait
DIFF_FLOOR = 1e-16  # rad; smaller differences drawn at the floor (log scale)

#: Table 3.5 as printed (percent; the text of §3.2.3 says 9.6 % for the right step).
PRINTED_TABLE_3_5 = {"left": 2.5, "right": 9.5}

GOSWAMI = (
    "Goswami, Thuilot & Espiau (1998), A study of the passive gait of a compass-like "
    "biped robot: symmetry and chaos, Int. J. Robotics Research 17(12)"
)
GARCIA = (
    "Garcia, Chatterjee, Ruina & Coleman (1998), The simplest walking model: stability, "
    "complexity, and scaling, J. Biomech. Eng. 120(2)"
)

#: Published values: key -> (model, quantity, unit, value, tolerance used here, source).
PUBLISHED = {
    "classic_step_length": (
        "classic compass gait, 3°",
        "step length of the stable gait",
        "m",
        0.535,
        0.002,
        "G98",
    ),
    "classic_step_time": (
        "classic compass gait, 3°",
        "step time of the stable gait",
        "s",
        0.734,
        0.002,
        "G98",
    ),
    "classic_period_doubling": (
        "classic compass gait",
        "first period doubling (slope)",
        "deg",
        4.4,
        0.05,
        "G98",
    ),
    "simplest_long": (
        "simplest walking model, γ = 0.009 rad",
        "stance angle of the stable (long-period) gait",
        "rad",
        0.2003,
        0.0005,
        "Ga98",
    ),
    "simplest_short": (
        "simplest walking model, γ = 0.009 rad",
        "stance angle of the unstable (short-period) gait",
        "rad",
        0.1939,
        0.0005,
        "Ga98",
    ),
    "simplest_period_doubling": (
        "simplest walking model",
        ("period doubling of the long gait (slope)"),
        "rad",
        0.0151,
        2e-4,
        "Ga98",
    ),
}
SOURCES = {"G98": GOSWAMI, "Ga98": GARCIA}


# -- output helpers -------------------------------------------------------------------------
class Out(WalkerChapterFiles):
    """The walkers chapter's files (``root/walkers``); Floquet multipliers (complex) as text."""

    FOLDER: ClassVar[str] = "walkers"

    def csv_value(self, v: object) -> object:
        """See :func:`passym.report.files.plain_value`; complex numbers as ``a ± bi``.

        Parameters
        ----------
        v : object
            A header or row value.

        Returns
        -------
        object
            What :mod:`csv` should write.
        """
        if isinstance(v, Cell):
            v = v.value
        return _cfmt(v, 12) if isinstance(v, complex) else plain_value(v)

    def dict_csv(self, name: str, rows: Sequence[Mapping[str, object]]) -> str:
        """Write records as a CSV table, one column per key of the first record.

        Parameters
        ----------
        name : str
            File name, relative to :attr:`dir`.
        rows : sequence of mapping of str to object
            The records, all with the first record's keys.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        header = list(rows[0]) if rows else []
        return self.csv(name, header, [[r[k] for k in header] for r in rows])


def _cfmt(z: complex, digits: int = 4) -> str:
    """A Floquet multiplier: ``0.1234`` or ``-0.21 ± 0.55i`` style (one of a pair)."""
    z = complex(z)
    if abs(z.imag) <= 1e-9 * max(1.0, abs(z)):
        return f"{z.real:.{digits}g}"
    sign = "+" if z.imag >= 0 else "−"
    return f"{z.real:.{digits}g} {sign} {abs(z.imag):.{digits}g}i"


def _multipliers(lam: Iterable[complex]) -> str:
    return ", ".join(_cfmt(z) for z in lam)


def _published(v: object) -> Cell:
    return Cell(v, "printed")


def _computed(v: object) -> Cell:
    return Cell(v, "computed")


def _verdict(ok: bool, yes: str = "agrees", no: str = "does not agree") -> Cell:
    return Cell(yes if ok else no, "ok" if ok else "bad")


def _pct(x: float | None, digits: int = 3) -> str:
    return "—" if x is None or not math.isfinite(x) else f"{100 * x:+.{digits}g} %"


def _y_next(step: Step) -> NDArray[np.float64]:
    """Post-impact state of a step that did not fall (only a fall leaves ``y_next`` None)."""
    return cast(NDArray[np.float64], step.y_next)


def _stable_gait(search: cyc.CycleSearch) -> cyc.Cycle:
    stable = search.stable
    if not stable:
        raise RuntimeError(f"{search.walker.name}: no stable gait ({search.message})")
    return min(stable, key=lambda c: c.max_multiplier)


def _walker_rows(w: Walker) -> list[list[object]]:
    rows = [[w.name, "hip", "", w.hip_mass, 0.0, 0.0, ""]]
    for side in (LEFT, RIGHT):
        leg = w.leg(side)
        for k, p in enumerate(leg.masses, start=1):
            rows.append([w.name, f"{side} leg", f"mass {k}", p.mass, p.along, p.across, leg.length])
    return rows


WALKER_HEADER = [
    "walker",
    "body",
    "point mass",
    "mass (kg)",
    "from the hip along the leg (m)",
    "across (m)",
    "leg length (m)",
]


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
        Where the section's files go.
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
    c_st = _stable_gait(sc)
    s_long = _stable_gait(ss)
    s_short = next((c for c in ss.cycles if not c.stable), None)
    loss = simplest_cont.loss_of_stability()
    s_pd = simplest_cont.period_doubling()
    computed = {
        "classic_step_length": c_st.steps[0].length,
        "classic_step_time": c_st.steps[0].time,
        "classic_period_doubling": math.degrees(classic_pd) if classic_pd is not None else math.nan,
        "simplest_long": float(s_long.x[0]),
        "simplest_short": float(s_short.x[0]) if s_short is not None else math.nan,
        "simplest_period_doubling": s_pd if s_pd is not None else math.nan,
    }
    rows, summary = [], {}
    for key, (model, qty, unit, pub, tol, src) in PUBLISHED.items():
        v = computed[key]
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
            [model, qty, unit, _published(pub), _computed(v), f"± {tol:g}", _verdict(ok), src]
        )
    stab = ("stable" if c_st.stable else "unstable", "stable" if s_long.stable else "unstable")
    rows.append(
        [
            "classic compass gait, 3°",
            "stability of the published gait",
            "",
            _published("stable"),
            _computed(stab[0]),
            "",
            _verdict(c_st.stable),
            "G98",
        ]
    )
    rows.append(
        [
            "simplest walking model, γ = 0.009 rad",
            "stability of the long / short gait",
            "",
            _published("stable / unstable"),
            _computed(f"{stab[1]} / {'unstable' if s_short and not s_short.stable else '?'}"),
            "",
            _verdict(s_long.stable and s_short is not None and not s_short.stable),
            "Ga98",
        ]
    )
    if loss is not None:
        rows.append(
            [
                "simplest walking model",
                "long gait stable for γ below (rad)",
                "rad",
                _published(0.015),
                _computed(loss[0]),
                "± 0.0002",
                _verdict(abs(loss[0] - 0.015) <= 2e-4),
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
            a = c.walker_angles
            grows.append(
                [
                    w.name,
                    "stable" if c.stable else "unstable",
                    a[0],
                    a[1],
                    a[2],
                    a[3],
                    c.steps[0].length,
                    c.steps[0].time,
                    _multipliers(c.floquet),
                    c.max_multiplier,
                ]
            )
    sec.add(
        out.table(
            "published_gaits.csv",
            [
                "walker",
                "gait",
                "φ_st (rad)",
                "φ_sw (rad)",
                "φ̇_st (rad/s)",
                "φ̇_sw (rad/s)",
                "step length (m)",
                "step time (s)",
                "Floquet multipliers λ",
                "max |λ|",
            ],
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
        Where the section's files go.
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
            _walker_rows(base),
            caption="Base walker parameters (input, base.toml)",
        )
    )
    g = _stable_gait(search)
    rows = []
    for c in search.cycles:
        a = c.walker_angles
        rows.append(
            [
                "stable" if c.stable else "unstable",
                c.period,
                a[0],
                a[1],
                a[2],
                a[3],
                c.steps[0].length,
                c.steps[0].time,
                _multipliers(c.floquet),
                c.max_multiplier,
            ]
        )
    sec.add(
        out.table(
            "base_gaits.csv",
            [
                "gait",
                "period (steps)",
                "φ_st (rad)",
                "φ_sw (rad)",
                "φ̇_st (rad/s)",
                "φ̇_sw (rad/s)",
                "step length (m)",
                "step time (s)",
                "Floquet multipliers λ",
                "max |λ|",
            ],
            rows,
            caption="Gaits of the base walker (computed, found from scratch)",
            digits=5,
        )
    )
    w = walk(base, g.state, stance=g.stance, steps=walk_steps)
    srows = []
    for k, s in enumerate(w.steps, start=1):
        a = walker_angles(base, _y_next(s))  # walked on the stable gait: no step falls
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


def section_kmc(out: Out, base: Walker) -> tuple[Section, dict[str, Any]]:
    """The walker KMCs of the base walker, their counts and relations.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    base : passym.walkers.model.Walker
        The base walker.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary (see :func:`passym.walkers.kmc.walker_kmc`): ``kmc``
        (M in kg·m², G in kg·m), ``reduced``, the counts, the relations' residuals and the
        numerical rank check.
    """
    out.progress("walkers: KMCs, counts and relations")
    sec = Section("Walker KMCs, counts and relations", id="walkers-kmc")
    sec.add(
        units_line(
            "M coefficients in kg·m², G coefficients in kg·m (without g), reduced "
            "quantities in the units listed; residuals relative (dimensionless)."
        )
    )
    data = wkmc.walker_kmc(base)
    sec.add(
        para(
            Markup(
                f"{code('passym.walkers.kmc.walker_kmc')}: during a step the walker is a two-link "
                "chain (stance leg foot→hip carrying the hip mass, swing leg hip→foot), so a walker has "
                "two stance chains, L (left leg on the ground) and R, each with the coefficients "
                "M1,1, M1,2, M2,2, G1, G2. The impact, derived from the point masses, is written in "
                "the same coefficients and the leg lengths (L_l = L.M1,2/L.G2), so these ten numbers, "
                "the slope and g decide the motion."
            )
        )
    )
    rows = [
        [
            k,
            data["units"]["M" if ".M" in k else "G"].replace("*", "·").replace("^2", "²"),
            _computed(v),
            k in data["independent_set"],
        ]
        for k, v in data["kmc"].items()
    ]
    sec.add(
        out.table(
            "base_kmc.csv",
            ["coefficient", "unit", Cell("value (computed)", "computed"), "in the independent set"],
            rows,
            caption="Walker KMCs of the base walker (both stance chains)",
        )
    )
    red = [
        [k, data["reduced_units"][k].replace("*", "·").replace("^2", "²"), _computed(v)]
        for k, v in data["reduced"].items()
    ]
    sec.add(
        out.table(
            "base_reduced.csv",
            ["quantity", "unit", Cell("value (computed)", "computed")],
            red,
            caption="The 7 quantities the coefficients depend on: total mass, leg "
            "lengths, each leg's first (S1 = Σ m a) and second "
            "(S2 = Σ m a²) moment about the hip",
        )
    )
    nc = data["numerical_check"]
    crow = [
        [
            "coefficients (both stance chains)",
            data["coefficients"],
            "",
            "on-axis masses; 16 with masses off the leg axis",
        ],
        ["relations among them", data["n_relations"], "", "listed below"],
        [
            "independent quantities (with a known torque)",
            data["independent"],
            nc["rank_with_torque"],
            "rank of the stride map's sensitivity, generic walker",
        ],
        [
            "ratios deciding passive motion",
            data["passive_ratios"],
            nc["rank_passive"],
            "a common mass factor changes nothing",
        ],
        [
            "rank of the coefficients in the physical parameters",
            data["independent"],
            nc["rank_coefficients"],
            f"{nc['parameters']} physical parameters",
        ],
    ]
    sec.add(
        out.table(
            "kmc_counts.csv",
            ["count", "from the algebra", Cell("numerical rank (computed)", "computed"), "note"],
            crow,
            caption="Counts: algebra against a numerical rank check "
            "(passym.walkers.kmc.rank_check)",
        )
    )
    rel = [
        [r, _computed(v)]
        for r, v in zip(data["relations"], data["relation_residuals"].values(), strict=True)
    ]
    sec.add(
        out.table(
            "kmc_relations.csv",
            ["relation", Cell("relative residual (computed)", "computed")],
            rel,
            caption="The relations the coefficients obey, checked on the base walker",
        )
    )
    t34 = wkmc.thesis_table_3_4(base, LEFT)
    trow = [
        [n, v["table_3_4"], v["kmc"], "kg·m" if n in "de" else "kg·m²", _computed(v["value"])]
        for n, v in t34.items()
    ]
    sec.add(
        out.table(
            "table3_4_letters.csv",
            [
                "letter",
                "Table 3.4 entry (thesis)",
                "in passym's coefficients",
                "unit",
                Cell("value, left stance (computed)", "computed"),
            ],
            trow,
            caption="The thesis's Table 3.4 coefficients a…k for the base walker, "
            "from the derivation",
        )
    )
    sec.add(
        para(
            "The thesis solves 'eleven KMC equations' a…k (§3.2.2). They are functions of "
            f"only {data['independent']} quantities ({data['passive_ratios']} ratios for "
            "passive motion), so the eleven are dependent: b = −L_st·e, f, g, h are "
            "combinations of a…e and the leg lengths, and i, j, k are the other stance's "
            "M1,1, M2,2, −M1,2.",
            class_="note",
        )
    )
    return sec, {
        k: data[k]
        for k in (
            "kmc",
            "reduced",
            "coefficients",
            "n_relations",
            "independent",
            "passive_ratios",
            "relation_residuals",
            "numerical_check",
        )
    }


def heavy_left_walker(classic: Walker) -> Walker:
    """The 6 kg-left-leg walker: the classic walker's right leg, a 9 kg hip, and a left leg of
    125/81 kg at 0.1 m and 361/81 kg at 10/19 m (S1 = 2.5 kg·m, S2 = 1.25 kg·m², as the classic
    leg's 5 kg at 0.5 m).

    Parameters
    ----------
    classic : passym.walkers.model.Walker
        The classic compass-gait walker (5 kg at 0.5 m on each 1 m leg, 10 kg hip).

    Returns
    -------
    passym.walkers.model.Walker
        The asymmetric walker with the classic walker's KMCs.
    """
    left = Leg(classic.left.length, (PointMass(125 / 81, 0.1), PointMass(361 / 81, 10 / 19)))
    return Walker(
        classic.slope,
        classic.hip_mass - 1.0,
        left,
        classic.right,
        gravity=classic.gravity,
        name="6 kg left leg, 9 kg hip",
    )


def max_state_difference(a: Walk, b: Walk) -> float:
    """Largest max-norm difference of the post-impact states and step times of two walks.

    Parameters
    ----------
    a : passym.walkers.gait.Walk
        One walk.
    b : passym.walkers.gait.Walk
        The other.

    Returns
    -------
    float
        The largest difference over the steps (rad, rad/s and s mixed, max norm); inf if
        either walk falls or they have different numbers of steps.
    """
    d = 0.0
    for sa, sb in zip(a.steps, b.steps, strict=False):  # unequal lengths give inf below
        if sa.fell or sb.fell:
            return math.inf
        d = max(d, float(np.max(np.abs(_y_next(sa) - _y_next(sb)))), abs(sa.time - sb.time))
    return d if len(a.steps) == len(b.steps) else math.inf


def section_matching(
    out: Out, walkers: dict[str, Walker], classic: Walker, classic_gait: cyc.Cycle
) -> tuple[Section, dict[str, Any]]:
    """Which asymmetric walkers can match a symmetric one, with the 6 kg-left-leg example.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    walkers : dict of str to passym.walkers.model.Walker
        The walkers analysed (:func:`passym.walkers.match.matching_analysis`), by label.
    classic : passym.walkers.model.Walker
        The classic walker, partner of :func:`heavy_left_walker`.
    classic_gait : passym.walkers.cycle.Cycle
        Its stable gait, from which both walk.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the matching analysis of each walker and the
        6 kg-left-leg walker's KMC difference and walk difference from the classic walker
        (masses in kg).
    """
    out.progress("walkers: which asymmetric walkers can match a symmetric one")
    sec = Section("Which asymmetric walkers can match a symmetric one", id="walkers-matching")
    sec.add(
        units_line(
            "relative differences (dimensionless), masses in kg, state "
            "differences in rad, rad/s and s (max norm)."
        )
    )
    sec.add(
        para(
            "From the algebra (passym.walkers.match.matching_analysis): an asymmetric walker walks "
            "exactly like a symmetric one if and only if its legs have equal lengths and equal "
            "first and second moments about the hip (L_l = L_r, S1_l = S1_r, S2_l = S2_r); how "
            "the mass is split between hip, left leg and right leg is free, and so is the layout "
            "along each leg. Each leg's mass is bounded below by S1²/S2 (a single point mass), "
            "the hip takes the rest. With one mass per leg (the thesis's model) S1 and S2 fix that "
            "mass and its place, so no physically different one-mass walker matches: the thesis's "
            "'no exact match' holds only under that assumption. With two masses per leg the "
            "matches form a family."
        )
    )
    heavy = heavy_left_walker(classic)
    ws = dict(walkers)
    ws["heavy"] = heavy
    rows, summary = [], {}
    for key, w in ws.items():
        ma = matching_analysis(w)
        c = ma.conditions
        rows.append(
            [
                w.name,
                ma.symmetric,
                ma.walks_like_symmetric,
                c["L_l = L_r"],
                c["S1_l = S1_r"],
                c["S2_l = S2_r"],
                w.left.mass,
                w.right.mass,
                ma.leg_mass_min[LEFT],
                ma.leg_mass_min[RIGHT],
                ma.slack,
            ]
        )
        summary[key] = ma.as_dict()
    sec.add(
        out.table(
            "matching_analysis.csv",
            [
                "walker",
                "physically symmetric",
                "walks like a symmetric walker",
                "rel. diff. L_l, L_r",
                "rel. diff. S1_l, S1_r",
                "rel. diff. S2_l, S2_r",
                "left leg mass (kg)",
                "right leg mass (kg)",
                "least left leg mass (kg)",
                "least right leg mass (kg)",
                "mass free to trade (kg)",
            ],
            rows,
            caption="Matching analysis (computed)",
            digits=4,
        )
    )
    ma_base = matching_analysis(walkers["base"])
    ma_classic = matching_analysis(classic)
    sec.add(
        bullet_list(
            [
                f"Base walker, one mass per leg: {ma_base.by_masses_per_leg[1]}.",
                f"Base walker, two masses per leg: {ma_base.by_masses_per_leg[2]}.",
                (
                    f"Classic walker (one 5 kg mass per leg), one mass per leg: "
                    f"{ma_classic.by_masses_per_leg[1]}."
                ),
            ]
        )
    )
    # the 6 kg left-leg example
    out.walker(
        heavy,
        "heavy_left_leg.toml",
        "The 6 kg-left-leg walker of the walkers chapter: the classic walker's right leg\n"
        "and slope, a 9 kg hip, and a left leg of 125/81 kg at 0.1 m and 361/81 kg at\n"
        "10/19 m, whose S1 and S2 equal the classic leg's. It walks like the classic.",
    )
    cmp = compare_walkers(classic, heavy, tol=1e-9)
    wa = walk(classic, classic_gait.state, steps=STEPS)
    wb = walk(heavy, classic_gait.state, steps=STEPS)
    d = max_state_difference(wa, wb)
    sub = sec.sub("Example: a 6 kg left leg", id="walkers-heavy-left")
    sub.add(
        para(
            "The classic walker has 5 kg legs (one mass at 0.5 m: S1 = 2.5 kg·m, S2 = 1.25 kg·m²) "
            "and a 10 kg hip. Give the left leg 6 kg instead — 125/81 kg at 0.1 m and 361/81 kg "
            "at 10/19 m have the same S1 and S2 — and take 1 kg from the hip: the total mass, the "
            "leg lengths and every leg moment are unchanged, so every KMC is, and the walker walks "
            "like the classic one although its legs differ by 1 kg."
        )
    )
    sub.add(
        out.table(
            "heavy_left_leg.csv",
            WALKER_HEADER,
            _walker_rows(heavy),
            caption="The 6 kg-left-leg walker (input; written as heavy_left_leg.toml)",
        )
    )
    sub.add(
        out.table(
            "heavy_left_leg_result.csv",
            ["check", Cell("computed", "computed")],
            [
                ["largest KMC relative difference from the classic walker", cmp.max_rel_diff],
                ["matched (tolerance 1e-9)", cmp.matched],
                [
                    f"largest difference over {STEPS} steps from the classic gait (state, step time)",
                    d,
                ],
                ["left / right leg mass (kg)", f"{heavy.left.mass:.6g} / {heavy.right.mass:.6g}"],
            ],
            caption="The 6 kg-left-leg walker against the classic walker",
        )
    )
    summary["heavy_left_leg"] = {
        "max_rel_diff": cmp.max_rel_diff,
        "matched": cmp.matched,
        "max_walk_difference": d,
        "left_mass": heavy.left.mass,
        "right_mass": heavy.right.mass,
        "hip_mass": heavy.hip_mass,
    }
    return sec, summary


_EQ = {
    "a": "3.11",
    "b": "3.12",
    "c": "3.13",
    "d": "3.16",
    "e": "3.17",
    "f": "3.23",
    "g": "3.24",
    "h": "3.25",
    "i": "3.28",
    "j": "3.26",
    "k": "3.27",
}
_EQ_B = {"f": "B.13", "g": "B.14", "h": "B.15", "j": "B.16", "k": "B.17", "i": "B.18"}


def section_typos(out: Out, base: Walker, exact: Walker) -> tuple[Section, dict[str, Any]]:
    """The printed Table 3.4 / appendix B formulas checked against the derivation.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    base : passym.walkers.model.Walker
        The base walker, on which the formulas are evaluated.
    exact : passym.walkers.model.Walker
        Its exact asymmetric match, compared letter by letter.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the check of every letter, the number of typos and
        their letters, whether appendix B has them right, the exact pair's largest
        difference by the printed formulas, and the known table typos.
    """
    out.progress("walkers: printed formulas against the derivation")
    sec = Section("Typos in the printed Table 3.4 / appendix B formulas", id="walkers-typos")
    sec.add(
        units_line(
            "a, b, c, f…k in kg·m², d, e in kg·m; relative difference "
            "|printed − derived| / max(|printed|, |derived|)."
        )
    )
    sec.add(
        para(
            Markup(
                "Each printed formula (eqs 3.11-3.28 and appendix B's B.13-B.18) evaluated on the base "
                "walker, left stance, in the thesis's symbols (stance leg LL with m21, m22 at L21, L22 "
                "from its foot; swing leg LR with m11, m12; hip mh) against the same coefficient "
                f"derived from first principles ({code('passym.walkers.kmc.printed_formula_check')})."
            )
        )
    )
    chk = wkmc.printed_formula_check(base, LEFT)
    rows = []
    for n, r in chk.items():
        ok = r["rel_diff"] <= 1e-12
        rows.append(
            [
                n,
                f"({_EQ[n]})",
                _computed(r["derived"]),
                _published(r["printed"]),
                r["rel_diff"],
                _verdict(ok, "right", "typo"),
                f"({_EQ_B[n]})" if n in _EQ_B else "—",
                _published(r["appendix_b"]) if "appendix_b" in r else "—",
                r.get("rel_diff_b", float("nan")),
                r["typo"] or "",
            ]
        )
    sec.add(
        out.table(
            "printed_formula_check.csv",
            [
                "letter",
                "eq.",
                Cell("derived (computed)", "computed"),
                Cell("printed formula, evaluated", "printed"),
                "rel. diff.",
                "verdict",
                "appendix B eq.",
                Cell("appendix B formula, evaluated", "printed"),
                "rel. diff. (B)",
                "the typo",
            ],
            rows,
            caption="Printed formulas against the derivation (base walker, left stance)",
            digits=5,
        )
    )
    sec.add(para("Further typos in the printed table and text:"))
    sec.add(bullet_list(wkmc.TABLE_TYPOS))
    mm = wkmc.printed_formula_mismatch(base, exact)
    mrows, worst = [], (0.0, "", "")
    for st, d in mm.items():
        for n, v in d.items():
            mrows.append([st, n, _published(v["printed"]), _computed(v["derived"])])
            if v["printed"] > worst[0]:
                worst = (v["printed"], st, n)
    sec.add(
        out.table(
            "printed_formula_mismatch.csv",
            [
                "stance",
                "letter",
                Cell("rel. diff. by the printed formulas", "printed"),
                Cell("rel. diff. by the derivation", "computed"),
            ],
            mrows,
            caption=f"{base.name} vs {exact.name}: the exact pair compared letter by letter",
            digits=4,
        )
    )
    sec.add(
        para(
            f"By the derivation the exact pair differs by at most "
            f"{max(v['derived'] for d in mm.values() for v in d.values()):.1e} in any "
            f"letter; by the printed formulas it differs by up to {100 * worst[0]:.1f} % "
            f"({worst[2]}, {worst[1]} stance): matching on the printed formulas rejects an "
            "exact match (a possible reason the thesis found none).",
            class_="note",
        )
    )
    n_typo = sum(1 for r in chk.values() if r["rel_diff"] > 1e-12)
    return sec, {
        "check": chk,
        "n_typos": n_typo,
        "typo_letters": [n for n, r in chk.items() if r["rel_diff"] > 1e-12],
        "appendix_b_right": all(r.get("rel_diff_b", 0.0) <= 1e-12 for r in chk.values()),
        "exact_pair_printed_max": {"rel_diff": worst[0], "stance": worst[1], "letter": worst[2]},
        "table_typos": list(wkmc.TABLE_TYPOS),
    }


# -- 3. comparison with the asymmetric walkers --------------------------------------------------
def step_asymmetry(a: Walk, b: Walk) -> dict[str, dict[str, float]]:
    """Eq. 3.29 between two walks: (A − B)/(0.5 (A + B)) of the mean left and the mean right
    step lengths (fractions); a left step ends with the left foot landing.

    Parameters
    ----------
    a : passym.walkers.gait.Walk
        Walk A.
    b : passym.walkers.gait.Walk
        Walk B.

    Returns
    -------
    dict of str to dict of str to float
        Per side (``"left"``, ``"right"``): ``mean_a_m`` and ``mean_b_m`` (m, NaN if a walk
        has no such step), ``fraction`` (eq. 3.29, dimensionless) and ``steps`` (A's
        number of steps on that side).
    """
    out = {}
    for side in (LEFT, RIGHT):
        la, lb = a.lengths(side), b.lengths(side)
        ma, mb = (float(np.mean(la)), float(np.mean(lb))) if la and lb else (math.nan, math.nan)
        out[side] = {
            "mean_a_m": ma,
            "mean_b_m": mb,
            "fraction": (ma - mb) / (0.5 * (ma + mb)),
            "steps": len(la),
        }
    return out


def _step_differences(
    wa: Walker, ta: list[StepTrajectory], wb: Walker, tb: list[StepTrajectory]
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Per step: (global time of A, max |Δφ| over both legs), within the time both walkers'
    steps last, B resampled on A's samples."""
    curves, t0 = [], 0.0
    for a, b in zip(ta, tb, strict=False):  # the steps both walks have
        end = min(a.t[-1], b.t[-1])
        t = a.t[a.t <= end]
        pa = np.array([walker_angles(wa, y)[:2] for y in a.y[: t.size]])
        yb = np.column_stack([np.interp(t, b.t, b.y[:, i]) for i in range(4)])
        pb = np.array([walker_angles(wb, y)[:2] for y in yb])
        curves.append((t0 + t, np.max(np.abs(pb - pa), axis=1)))
        t0 += float(a.t[-1])
    return curves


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
        curves = _step_differences(wa, ta, wb, tb)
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
            max(float(np.max(np.abs(_y_next(sa) - _y_next(sb)))), DIFF_FLOOR)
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
        Where the section's files go.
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
            _walker_rows(exact) + _walker_rows(near),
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
                _computed(re_.a),
                _computed(re_.b),
                re_.rel_diff,
                _computed(rn.b),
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
        c = _stable_gait(searches[k])
        lengths = {s.landing: s.length for s in c.steps}
        la, lr = lengths.get(LEFT, c.steps[0].length), lengths.get(RIGHT, c.steps[0].length)
        own[k] = {
            "left_m": la,
            "right_m": lr,
            "asymmetry": (la - lr) / (0.5 * (la + lr)),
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
                _multipliers(c.floquet),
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
    lam_b = np.sort(np.abs(_stable_gait(searches["base"]).floquet) ** 2)
    lam_e = np.sort(np.abs(_stable_gait(searches["exact"]).floquet))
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
    dash = Cell("—", "printed")
    t35 = [
        [
            "thesis's pair (parameters not printed)",
            dash,
            dash,
            _published(f"{PRINTED_TABLE_3_5['left']:g} %"),
            dash,
            dash,
            _published(f"{PRINTED_TABLE_3_5['right']:g} %"),
            "printed (thesis Table 3.5)",
        ]
    ]
    for k, label in (("exact", "ours: base vs exact match"), ("near", "ours: base vs near match")):
        a = asym[k]
        t35.append(
            [
                label,
                _computed(a[LEFT]["mean_a_m"]),
                _computed(a[LEFT]["mean_b_m"]),
                _computed(_pct(a[LEFT]["fraction"])),
                _computed(a[RIGHT]["mean_a_m"]),
                _computed(a[RIGHT]["mean_b_m"]),
                _computed(_pct(a[RIGHT]["fraction"])),
                "computed (passym's pair)",
            ]
        )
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
            + out.table(
                "table3_5.csv",
                [
                    "systems",
                    "left step A = base (m)",
                    "left step B (m)",
                    "left step asymmetry",
                    "right step A = base (m)",
                    "right step B (m)",
                    "right step asymmetry",
                    "source",
                ],
                t35,
                caption="Table 3.5: printed (thesis) and ours (computed)",
                digits=6,
            )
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
        "kmc": {"exact": ce.as_dict(), "near": cn.as_dict()},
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
        Where the section's files go.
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
            _published(4.4),
            _computed(math.degrees(pd) if pd is not None else math.nan),
        ],
        [
            "gait loses stability (kind)",
            "deg",
            _published("≈ 4.4 (period doubling)"),
            _computed(f"{math.degrees(loss[0]):.4f} ({loss[1]})" if loss else "—"),
        ],
        ["first slope with 2 distinct step lengths (diagram)", "deg", "—", _computed(first2)],
        ["first slope with more than 4 (period 8+ or chaos)", "deg", "—", _computed(chaos)],
        ["first slope where the walker falls", "deg", "—", _computed(fell)],
        ["slopes followed by continuation", "", "—", _computed(int(cont.ok.sum()))],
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


# -- 5. animation --------------------------------------------------------------------------------
def gif_figure(gif: bytes, caption: str, href: str, alt: str) -> Markup:
    """An embedded GIF (base64 data URI) with a caption and a link to the file.

    Parameters
    ----------
    gif : bytes
        The GIF file's content.
    caption : str
        Figure caption; the link follows it.
    href : str
        Link to the GIF file (relative to the report).
    alt : str
        Alternative text.

    Returns
    -------
    Markup
        The ``<figure>`` element.

    Raises
    ------
    ValueError
        If ``gif`` does not start with a GIF signature.
    """
    if not gif.startswith((b"GIF87a", b"GIF89a")):
        raise ValueError("not GIF data")
    uri = "data:image/gif;base64," + base64.b64encode(gif).decode("ascii")
    return Markup(
        f'<figure><img src="{uri}" alt="{escape(alt)}"><figcaption>'
        f'{escape(caption)} <a href="{escape(href)}">{escape(href)}</a>'
        "</figcaption></figure>"
    )


def section_animation(
    out: Out, base: Walker, gait: cyc.Cycle, steps: int, fps: float
) -> tuple[Section, dict[str, Any]]:
    """An animation of the base walker on its gait (GIF, embedded) and a still frame.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    base : passym.walkers.model.Walker
        The base walker.
    gait : passym.walkers.cycle.Cycle
        Its stable gait, from which it walks.
    steps : int
        Steps animated.
    fps : float
        Frames per second of the GIF (real time).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the GIF's file, size in bytes, steps and fps.

    Raises
    ------
    RuntimeError
        If the GIF is larger than :data:`MAX_GIF_BYTES`.
    """
    out.progress("walkers: animation")
    sec = Section("Animation", id="walkers-animation")
    sec.add(
        units_line(
            f"world frame in m (x down the slope's direction, y up); real time at "
            f"{fps:g} frames per second; slope ticks every 0.5 m."
        )
    )
    w = walk(base, gait.state, stance=gait.stance, steps=steps)
    trajs = sample_walk(base, w, rate=SAMPLE_RATE)
    path = animate_walk(base, trajs, out.dir / "base_walk.gif", fps=fps, dpi=ANIM_DPI)
    rel = out.record(path)
    gif = path.read_bytes()
    if len(gif) > MAX_GIF_BYTES:
        raise RuntimeError(f"the animation is {len(gif)} bytes, above {MAX_GIF_BYTES}")
    sec.add(
        gif_figure(
            gif,
            f"The base walker walking {steps} steps on its stable gait "
            "(computed; left leg blue, right red, stance leg thick, discs sized "
            "by mass; the camera follows the hip). File:",
            rel,
            f"animation of {base.name}",
        )
    )
    k = min(1, len(trajs) - 1)
    tr = trajs[k]
    i = tr.t.size // 4
    fig = new_figure(6.0, 4.0)
    walker_frame(
        fig.add_subplot(),
        base,
        tr.y[i],
        tr.foot_x,
        stance=tr.stance,
        slope_extent=1.6,
        time=float(sum(t.t[-1] for t in trajs[:k]) + tr.t[i]),
    )
    sec.add(
        out.figure(
            "base_walk_still.png",
            fig,
            f"Still frame: a quarter into step {k + 1} ({tr.stance} stance).",
        )
    )
    return sec, {"file": rel, "bytes": len(gif), "steps": steps, "fps": fps}


# -- the chapter ------------------------------------------------------------------------------
def _overview() -> Markup:
    return Markup(
        para(
            "Reproduction of thesis §3.2 (kinematically matched coefficients of passive dynamic "
            "walkers: Table 3.4, Fig 3.8, Table 3.5, Fig 3.9), preceded by two published gaits "
            "that check the walker physics. The walker files in passym/examples/walkers are the "
            "inputs; every other number is computed by passym unless it is marked 'published' "
            "(from the cited papers) or 'printed' (from the thesis), highlighted in yellow; "
            "computed values in green."
        )
        + bullet_list(
            [
                (
                    "Walker: a hip point mass, two straight legs with point masses, point feet, "
                    "inelastic heel strikes, foot scuffing ignored (the standard compass gait)."
                ),
                (
                    "Walker angles: each leg's foot→hip direction from the slope normal, "
                    "counter-clockwise positive; a step is named by the foot that lands."
                ),
                (
                    "The thesis prints no parameters for its Fig 3.8 walkers: the base walker and its "
                    "asymmetric partners are passym's choice."
                ),
            ]
        )
    )


def build(out_root: Path, progress: Progress | None = None, *, quick: bool = False) -> Chapter:
    """Compute the walkers chapter into ``out_root/walkers`` and return it.

    ``quick`` builds a reduced version (fewer slopes, a coarse basin, a shorter and sparser
    animation) for tests; the published values, the KMC algebra and Table 3.5 are the same.

    Parameters
    ----------
    out_root : pathlib.Path
        The report folder; the chapter's files go to ``out_root/walkers``.
    progress : callable, optional
        ``progress(message)`` called at each stage.
    quick : bool, optional
        Build the reduced version.

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (published gaits, base walker,
        KMCs, matching, printed formulas, comparison, sweep, animation, timings in s).
    """
    out = Out(Path(out_root), progress or (lambda _msg: None))
    out.dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    timings: dict[str, float] = {}
    n_slopes, n_tr, n_rec = (16, 40, 8) if quick else (N_SLOPES, N_TRANSIENT, N_RECORD)
    grid = (12, 12) if quick else BASIN_GRID
    anim_steps, anim_fps = (2, 8) if quick else (ANIM_STEPS, ANIM_FPS)
    walk_steps = 4 if quick else 6

    names = {
        "classic": "classic.toml",
        "simplest": "simplest.toml",
        "base": "base.toml",
        "exact": "asymmetric.toml",
        "near": "asymmetric_near.toml",
    }
    walkers = {k: load_walker(EXAMPLES / f) for k, f in names.items()}
    out.progress("walkers: finding gaits (first run compiles the kernels)")
    searches = {
        k: cyc.find_cycles(w, max_cycles=4 if w.is_symmetric else 1) for k, w in walkers.items()
    }
    timings["gaits_s"] = time.perf_counter() - t0
    classic, simplest, base = walkers["classic"], walkers["simplest"], walkers["base"]
    exact, near = walkers["exact"], walkers["near"]
    c_gait, b_gait = _stable_gait(searches["classic"]), _stable_gait(searches["base"])

    t1 = time.perf_counter()
    out.progress(f"walkers: sweeping the classic walker over {n_slopes} slopes")
    slopes = np.radians(np.linspace(*SLOPES_DEG, n_slopes))
    res = sweep(classic, slopes, start=c_gait, n_transient=n_tr, n_record=n_rec)
    simplest_cont = continue_cycle(
        simplest, np.linspace(*SIMPLEST_PD_SLOPES[:2], SIMPLEST_PD_SLOPES[2])
    )
    timings["sweep_s"] = time.perf_counter() - t1

    chapter = Section("Passive dynamic walkers (thesis §3.2)", [_overview()], id="walkers")
    summary: dict[str, Any] = {"quick": quick}
    sec, summary["published"] = section_published(
        out, classic, simplest, searches, res.period_doubling, simplest_cont
    )
    chapter.subsections.append(sec)

    base_sec, summary["base"], _ = section_base(out, base, searches["base"], walk_steps)
    sub, summary["kmc"] = section_kmc(out, base)
    base_sec.subsections.append(sub)
    sub, summary["matching"] = section_matching(
        out, {"base": base, "exact": exact, "near": near, "classic": classic}, classic, c_gait
    )
    base_sec.subsections.append(sub)
    sub, summary["printed_formulas"] = section_typos(out, base, exact)
    base_sec.subsections.append(sub)
    chapter.subsections.append(base_sec)

    sec, summary["compare"] = section_compare(out, base, exact, near, b_gait, searches)
    chapter.subsections.append(sec)

    t2 = time.perf_counter()
    out.progress(f"walkers: basin of attraction ({grid[0]}x{grid[1]})")
    bm = basin(
        classic,
        c_gait,
        grid=grid,
        phi_range=BASIN_PHI,
        rate_range=BASIN_RATE,
        max_steps=BASIN_STEPS,
    )
    timings["basin_s"] = time.perf_counter() - t2
    sec, summary["sweep"] = section_sweep(out, classic, c_gait, res, bm, n_slopes, grid)
    chapter.subsections.append(sec)

    t3 = time.perf_counter()
    sec, summary["animation"] = section_animation(out, base, b_gait, anim_steps, anim_fps)
    timings["animation_s"] = time.perf_counter() - t3
    chapter.subsections.append(sec)

    timings["total_s"] = time.perf_counter() - t0
    out.progress(f"walkers: chapter built in {timings['total_s']:.1f} s")
    summary["timings_s"] = timings
    summary["files"] = list(out.written)
    return Chapter("walkers", chapter, summary, list(out.written))
