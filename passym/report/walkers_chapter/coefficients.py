"""Walkers chapter, section 2b: the base walker's KMCs, which asymmetric walkers can match
a symmetric one, and the typos of the printed Table 3.4 / appendix B formulas."""

from __future__ import annotations

from typing import Any

from ...chains.model import PointMass
from ...walkers import cycle as cyc
from ...walkers import kmc as wkmc
from ...walkers.compare import compare_walkers
from ...walkers.gait import walk
from ...walkers.io import save_walker
from ...walkers.match import matching_analysis
from ...walkers.model import LEFT, RIGHT, Leg, Walker
from ...walkers.walk_compare import max_state_difference
from ..cells import computed, printed, verdict
from ..html import Cell, Markup, Section, bullet_list, code, para
from ..html import units as units_line
from .common import (
    STEPS,
    WALKER_HEADER,
    Out,
    walker_rows,
)


def section_kmc(out: Out, base: Walker) -> tuple[Section, dict[str, Any]]:
    """The walker KMCs of the base walker, their counts and relations.

    Parameters
    ----------
    out : Out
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
            computed(v),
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
        [k, data["reduced_units"][k].replace("*", "·").replace("^2", "²"), computed(v)]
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
        [r, computed(v)]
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
        [n, v["table_3_4"], v["kmc"], "kg·m" if n in "de" else "kg·m²", computed(v["value"])]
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


def section_matching(
    out: Out, walkers: dict[str, Walker], classic: Walker, classic_gait: cyc.Cycle
) -> tuple[Section, dict[str, Any]]:
    """Which asymmetric walkers can match a symmetric one, with the 6 kg-left-leg example.

    Parameters
    ----------
    out : Out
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
        summary[key] = ma.to_dict()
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
    out.save(
        save_walker,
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
            walker_rows(heavy),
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
                computed(r["derived"]),
                printed(r["printed"]),
                r["rel_diff"],
                verdict(ok, "right", "typo"),
                f"({_EQ_B[n]})" if n in _EQ_B else "—",
                printed(r["appendix_b"]) if "appendix_b" in r else "—",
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
            mrows.append([st, n, printed(v["printed"]), computed(v["derived"])])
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
