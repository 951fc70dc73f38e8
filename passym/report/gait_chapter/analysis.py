"""Sections: the per-session outcomes, the appendix C ANOVA tables and Figs 4.5–4.8."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ...gait.protocol import TABLE_4_1
from ...gait.study import MEASURES, StudyResult
from ...gait.synthetic_study import (
    MEASURE_NAMES,
    SyntheticStudy,
)
from ..html import Cell, Section, para, table
from ..html import units as units_line
from .common import (
    ALPHA,
    FACTOR_NAMES,
    PRINTED_APPENDIX_C,
    SYNTHETIC,
    GaitFiles,
    p_text,
    printed_p,
    true_level,
)


def section_outcomes(out: GaitFiles, result: StudyResult) -> Section:
    """The per-session outcomes: a table of means per combination, written as CSV.

    Parameters
    ----------
    out : GaitFiles
    result : StudyResult
        The study.

    Returns
    -------
    Section
        The section.
    """
    sec = Section("Outcomes", id="gait-outcomes")
    sec.add(
        units_line(
            "asymmetry eq. 3.29 in %, non-dominant minus dominant; mean ± SD over "
            "the sessions of each combination."
        )
    )
    t = result.outcomes
    rows = []
    for c in TABLE_4_1:
        sel = t[t.combination == c.number]
        cells = [c.number, c.label, len(sel)]
        for m in MEASURE_NAMES:
            v = sel[f"{m}_asym"].dropna().to_numpy(float)
            cells.append(
                f"{v.mean():+.2f} ± {v.std(ddof=1):.2f}"
                if v.size > 1
                else (f"{v.mean():+.2f}" if v.size else "—")
            )
        rows.append(cells)
    sec.add(
        table(
            [
                "combination",
                "setting",
                "sessions",
                *[f"{MEASURES[m][1]} (%)" for m in MEASURE_NAMES],
            ],
            rows,
            caption=f"Asymmetry by combination — {SYNTHETIC}",
        )
    )
    first = t[t.subject == t.subject.iloc[0]].sort_values("session")
    rows = [
        [
            int(r.session),
            int(r.combination),
            str(r.leg_length),
            str(r.weight),
            str(r.distraction),
            f"{r.step_length_nondominant:.4f}",
            f"{r.step_length_dominant:.4f}",
            f"{r.step_length_asym:+.2f}",
            f"{r.step_time_asym:+.2f}",
            f"{r.vertical_asym:+.2f}",
            f"{r.push_off_asym:+.2f}",
            f"{r.braking_asym:+.2f}",
            int(r.steps_nondominant),
            int(r.contacts_nondominant),
        ]
        for r in first.itertuples()
    ]
    sec.add(
        table(
            [
                "session",
                "comb.",
                "leg length",
                "weight",
                "device",
                "step length ND (m)",
                "step length D (m)",
                "step length (%)",
                "step time (%)",
                "vertical (%)",
                "push-off (%)",
                "braking (%)",
                "steps ND",
                "clean contacts ND",
            ],
            rows,
            caption=f"Subject {first.subject.iloc[0]}'s sessions as the pipeline "
            f"tabulates them (all {len(t)} sessions in gait/study/outcomes.csv) "
            f"— {SYNTHETIC}",
        )
    )
    return sec


def section_anova(result: StudyResult, study: SyntheticStudy) -> tuple[Section, dict[str, Any]]:
    """Every ANOVA table like appendix C, its post-hoc comparisons and appendix C as printed.

    Parameters
    ----------
    result : StudyResult
        The study.
    study : SyntheticStudy
        The truth (which effects were built in).

    Returns
    -------
    section : Section
        The section.
    summary : dict
        Per outcome: F and p per factor, error d.f. and the significant comparisons.
    """
    sec = Section("ANOVA and post-hoc comparisons (appendix C)", id="gait-anova")
    sec.add(
        units_line(
            "sums of squares in %², asymmetry differences in %; Type III sums of "
            "squares, linear model over leg length, weight, device and subject, "
            f"as appendix C; post hoc: Tukey–Kramer at family-wise α = {ALPHA:g}."
        )
    )
    sec.add(
        para(
            f"{SYNTHETIC}. The appendix C tables were computed on the thesis's real "
            "data; the 'thesis F' column quotes them (printed) beside the F of this "
            "synthetic study, to show how the invented effects compare in strength — "
            "the synthetic effects were not fitted to them."
        )
    )
    summary: dict[str, Any] = {}
    for m in MEASURE_NAMES:
        col = f"{m}_asym"
        a = result.anovas.get(col)
        sub = sec.sub(f"{MEASURES[m][1].capitalize()} asymmetry", id=f"gait-anova-{m}")
        if a is None:
            sub.add(para("No ANOVA (no values).", class_="note"))
            continue
        rows = []
        for r in a.rows:
            printed = PRINTED_APPENDIX_C[m].get(r.source)
            rows.append(
                [
                    FACTOR_NAMES.get(r.source, r.source),
                    f"{r.ss:.6g}",
                    r.df,
                    "" if r.ms is None else f"{r.ms:.6g}",
                    "" if r.f is None else f"{r.f:.4g}",
                    "" if r.p is None else p_text(r.p),
                    Cell(f"{printed[0]:g}", "printed") if printed else "",
                    Cell(printed_p(printed[1]), "printed") if printed else "",
                ]
            )
        sub.add(
            table(
                [
                    "Source",
                    "Sum Sq.",
                    "d.f.",
                    "Mean Sq.",
                    "F",
                    "Prob>F",
                    "thesis F (printed)",
                    "thesis Prob>F (printed)",
                ],
                rows,
                caption=f"{MEASURES[m][1].capitalize()} ANOVA — {SYNTHETIC}. "
                "Constrained (Type III) sums of squares.",
            )
        )
        prow = []
        for ph in result.posthocs.get(col, ()):
            f = ph.factors[0]
            for c in ph.comparisons:
                true = true_level(study.effects, m, f, c.group1) - true_level(
                    study.effects, m, f, c.group2
                )
                inside = c.lower <= true <= c.upper
                prow.append(
                    [
                        FACTOR_NAMES[f],
                        f"{c.group1} − {c.group2}",
                        f"{c.diff:+.2f}",
                        f"{c.lower:+.2f} .. {c.upper:+.2f}",
                        p_text(c.p),
                        Cell(
                            "yes" if c.p < ALPHA else "no",
                            "ok" if (c.p < ALPHA) == (true != 0) else "bad",
                        ),
                        f"{true:+g}" if true else "0",
                        Cell("yes" if inside else "no", "ok" if inside else "bad"),
                    ]
                )
        sub.add(
            table(
                [
                    "factor",
                    "comparison",
                    "difference (%)",
                    f"{1 - ALPHA:.0%} simultaneous interval",
                    "p (adjusted)",
                    f"differs at α = {ALPHA:g}",
                    "true difference (%)",
                    "truth inside",
                ],
                prow,
                caption=f"Tukey–Kramer comparisons of the marginal means — {SYNTHETIC}",
            )
        )
        summary[m] = {r.source: {"F": r.f, "p": r.p, "df": r.df} for r in a.rows if r.f is not None}
    return sec, summary


FIGURES = (
    (
        "combinations.png",
        (
            "Like Fig 4.5: asymmetry of every measure for each combination "
            "(L/W = leg-length/weight level 0-2, D = distraction device)."
        ),
    ),
    (
        "distraction.png",
        ("Like Fig 4.6: conscious against distracted walking, step length and step time."),
    ),
    (
        "leg_weight_3d.png",
        (
            "Like Fig 4.7: mean step-length and step-time asymmetry over "
            "leg-length level × weight level (conscious walking)."
        ),
    ),
    (
        "force_curves.png",
        (
            "Like Fig 4.8: mean vertical ground-reaction force over stance "
            "for every combination (non-dominant and dominant side)."
        ),
    ),
)


def section_figures(out: GaitFiles, study_dir: Path) -> Section:
    """Figs 4.5–4.8 from the study folder (a note for each one not drawn).

    Parameters
    ----------
    out : GaitFiles
    study_dir : pathlib.Path
        The folder :func:`passym.gait.study.run_study` wrote.

    Returns
    -------
    Section
        The section.
    """
    sec = Section("Figures 4.5–4.8", id="gait-figures")
    sec.add(units_line("asymmetry eq. 3.29 in %; forces N; bars mean ± SD over sessions."))
    for name, caption in FIGURES:
        path = study_dir / name
        if path.exists():
            sec.add(out.png(f"study/{name}", path.read_bytes(), caption))
        else:
            sec.add(para(f"{name} was not drawn (see the notes of the study).", class_="note"))
    return sec
