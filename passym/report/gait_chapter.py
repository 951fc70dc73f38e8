"""Report chapter: the walking study of thesis chapter 4 and appendix C, on **synthetic** data.

The thesis's walking recordings are not available, so passym makes a study with effects it
chooses (:mod:`passym.gait.synthetic_study`: 10 subjects × the 14 sessions of Table 4.1,
each session a split-belt treadmill C3D trial), runs the chapter-4 pipeline on it
(:func:`passym.gait.study.run_study`: trial analysis, mirroring of left-dominant subjects,
eq. 3.29 asymmetries, Type III ANOVA like appendix C, Tukey–Kramer post hoc, Figs 4.5–4.8)
and sets what the ANOVA finds against what was built in. The built-in effects are invented
for demonstration, loosely shaped on §4.3; nothing here is a measurement and every table and
figure says so. The synthetic trials are written to a temporary folder and not kept
(``passym gait synth --subjects 10 --seed 2024 --out DIR`` writes them again).

One real public treadmill trial (``gaitalytics_treadmill_no_events.c3d`` from the shared
data folder) is analysed with :func:`passym.gait.trial.analyse_trial` when the file is
present; only derived numbers and a figure go into the report, never the data.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`).
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..core.files import write_atomic
from ..gait.protocol import LEVELS, TABLE_4_1
from ..gait.study import MEASURES, StudyResult, run_study
from ..gait.synthetic_study import (
    FACTORS,
    MEASURE_NAMES,
    Effects,
    SyntheticStudy,
    write_synthetic_study,
)
from ..plots.study import write_figures
from .files import ChapterFiles, Progress
from .html import Cell, Chapter, Markup, Section, bullet_list, code, para, table
from .html import units as units_line

# -- settings ---------------------------------------------------------------------------------
SUBJECTS = 10  # as §4.2
SEED = 2024
ALPHA = 0.05
REAL_TRIAL = Path("/work/shared/data/gait/gaitalytics_treadmill_no_events.c3d")
REAL_SOURCE = (
    "DART-Lab-LLUI/python-gaitalytics @ 4d6823a8, tests/treadmill_no_events.c3d "
    "(MIT licence, © 2024 André Böni); subject SI02 on a dual-belt treadmill"
)
SYNTHETIC = "SYNTHETIC (made by passym with built-in effects, not a measurement)"
FACTOR_NAMES = {
    "leg_length": "Leg Length",
    "weight": "Weight",
    "distraction": "Device",
    "subject": "Subject",
}
#: Appendix C as printed (real data, 10 subjects): F and Prob>F per measure and factor.
PRINTED_APPENDIX_C: dict[str, dict[str, tuple[float, float]]] = {
    "step_length": {
        "leg_length": (65.11, 0.0),
        "weight": (1.94, 0.1486),
        "distraction": (0.23, 0.6354),
        "subject": (8.91, 0.0),
    },
    "step_time": {
        "leg_length": (68.67, 0.0),
        "weight": (90.41, 0.0),
        "distraction": (1.18, 0.2796),
        "subject": (9.08, 0.0),
    },
    "vertical": {
        "leg_length": (111.52, 0.0),
        "weight": (19.15, 0.0),
        "distraction": (3.32, 0.0707),
        "subject": (8.28, 0.0),
    },
    "push_off": {
        "leg_length": (19.85, 0.0),
        "weight": (3.29, 0.0407),
        "distraction": (0.45, 0.505),
        "subject": (23.2, 0.0),
    },
    "braking": {
        "leg_length": (34.33, 1.30581e-12),
        "weight": (166.47, 5.70211e-36),
        "distraction": (16.52, 8.45256e-05),
        "subject": (13.85, 2.94456e-15),
    },
}


class _Out(ChapterFiles):
    """The gait chapter's files (``root/gait``)."""

    FOLDER: ClassVar[str] = "gait"

    def csv_value(self, v: object) -> object:
        """Floats with 10 significant figures.

        Parameters
        ----------
        v : object
            A header or row value.

        Returns
        -------
        object
            What :mod:`csv` should write.
        """
        return f"{v:.10g}" if isinstance(v, float) else v

    def png(self, name: str, data: bytes, caption: str, label: str = SYNTHETIC) -> Markup:
        """PNG bytes written and embedded, the caption labelled (synthetic by default).

        Parameters
        ----------
        name : str
            PNG file name, relative to :attr:`dir`.
        data : bytes
            The image.
        caption : str
            Figure caption.
        label : str, optional
            Put before the caption ("" for real data).

        Returns
        -------
        Markup
            The embedded figure.
        """
        return super().png(name, data, f"{label}. {caption}" if label else caption)


def _p(p: float | None) -> str:
    if p is None or not math.isfinite(p):
        return "—"
    return f"{p:.4f}" if p >= 1e-4 else f"{p:.3g}"


def _printed_p(p: float) -> str:
    return "0" if p == 0 else f"{p:.4g}"


def _levels_text(effects: Effects, m: str, f: str) -> str:
    lv = effects.levels(m, f)
    if f == "subject":
        return f"SD {lv[0]:g} %"
    if f == "distraction":
        return f"{lv[1]:+g} %" if lv[1] else "0"
    return " / ".join(f"{v:+g}" if v else "0" for v in lv) + " %"


def _verdict(expected: bool, found: bool) -> Cell:
    if expected and found:
        return Cell("found (true positive)", "ok")
    if not expected and not found:
        return Cell("not found (true negative)", "ok")
    if expected:
        return Cell("missed (false negative)", "bad")
    return Cell("found, not built in (false positive)", "bad")


def _true_level(effects: Effects, m: str, factor: str, level: str) -> float:
    lv = effects.levels(m, factor)
    if factor == "distraction":
        return lv[1] if level == "included" else lv[0]
    return lv[LEVELS.index(level)]


# -- sections -----------------------------------------------------------------------------------
def _section_built_in(study: SyntheticStudy) -> Section:
    eff, pop = study.effects, study.population
    sec = Section("What was built in", id="gait-truth")
    sec.add(
        units_line(
            "asymmetries: thesis eq. 3.29, 100 (L − R) / (½ (L + R)) in %, with L "
            "the non-dominant and R the dominant side; lengths m, times s, forces "
            "N, masses kg."
        )
    )
    sec.add(
        para(
            f"{SYNTHETIC}. Each session's asymmetry of each measure is the subject's own offset "
            "(normal, SD below) + the leg-length effect + the ankle-weight effect + the device "
            "effect + session noise (normal, SD below); the trial then adds step-to-step "
            "variability, marker and force noise. These effects are invented for demonstration, "
            "loosely shaped on the thesis's §4.3 findings (leg length changes every asymmetry; "
            "the weight changes step time and the forces — most of all braking — but not step "
            "length; the device changes only braking); they are not estimates from the thesis's "
            "data."
        )
    )
    rows: list[list[object]] = []
    for m in MEASURE_NAMES:
        rows.append(
            [
                MEASURES[m][1],
                _levels_text(eff, m, "leg_length"),
                _levels_text(eff, m, "weight"),
                _levels_text(eff, m, "distraction"),
                f"{eff.subject_sd[m]:g}",
                f"{eff.session_sd[m]:g}",
            ]
        )
    sec.add(
        table(
            [
                "asymmetry of",
                "leg length none / small / large",
                "weight none / small / large",
                "device included",
                "subject SD (%)",
                "session SD (%)",
            ],
            rows,
            caption=f"True effects on the asymmetry (%) — {SYNTHETIC}",
        )
    )
    n_left = sum(s.dominant_side == "left" for s in study.subjects)
    sec.add(
        bullet_list(
            [
                (
                    f"{len(study.subjects)} subjects × 14 sessions (Table 4.1, sessions 3–13 in an order "
                    f"randomised per subject), seed {study.seed}; {n_left} left-dominant subject(s), "
                    "mirrored by the pipeline as §4.2 mirrored its left-footed participant."
                ),
                (
                    f"Subjects: body mass {pop.body_mass[0]:g} ± {pop.body_mass[1]:g} kg, step length "
                    f"{pop.step_length[0]:g} ± {pop.step_length[1]:g} m, step time {pop.step_time[0]:g} ± "
                    f"{pop.step_time[1]:g} s, peak vertical / push-off / braking force "
                    f"{pop.vertical_bw[0]:g} / {pop.push_off_bw[0]:g} / {pop.braking_bw[0]:g} body "
                    "weights (mean ± SD)."
                ),
                (
                    f"Trials: {study.duration:g} s of split-belt treadmill walking each, markers at "
                    "100 Hz and two force plates at 200 Hz; the pipeline analyses the "
                    f"{study.window} of each (the thesis walked two-minute "
                    "sessions and analysed their last 30 s; the short trials keep this chapter under a "
                    "minute)."
                ),
            ]
        )
    )
    rows = [
        [
            s.subject,
            s.dominant_side,
            f"{s.body_mass:.1f}",
            f"{s.step_length:.3f}",
            f"{s.step_time:.3f}",
            f"{s.vertical:.0f}",
            f"{s.push_off:.0f}",
            f"{s.braking:.0f}",
            *[f"{s.offset[m]:+.2f}" for m in MEASURE_NAMES],
        ]
        for s in study.subjects
    ]
    sec.add(
        table(
            [
                "subject",
                "dominant",
                "mass (kg)",
                "step length (m)",
                "step time (s)",
                "vertical (N)",
                "push-off (N)",
                "braking (N)",
                *[f"offset {MEASURES[m][1]} (%)" for m in MEASURE_NAMES],
            ],
            rows,
            caption=f"The synthetic subjects — {SYNTHETIC}",
        )
    )
    return sec


def _section_protocol(study: SyntheticStudy) -> Section:
    sec = Section("Protocol (Table 4.1)", id="gait-protocol")
    sec.add(
        para(
            "The fourteen combinations of Table 4.1 exactly as printed; the leg-length "
            "device (0.027 m small, 0.052 m large) goes on the non-dominant foot, the "
            "ankle weight (2.3 kg small, 4.6 kg large) on the dominant leg."
        )
    )
    sec.add(
        table(
            ["combination", "leg length change", "weight applied", "distraction device"],
            [
                [
                    Cell(c.number, "printed"),
                    Cell(c.leg_length, "printed"),
                    Cell(c.weight, "printed"),
                    Cell(c.distraction, "printed"),
                ]
                for c in TABLE_4_1
            ],
            caption="Table 4.1 (printed)",
        )
    )
    s = study.sessions
    rows = [
        [subj, *[int(c) for c in s[s.subject == subj].sort_values("session").combination]]
        for subj in sorted(s.subject.unique())
    ]
    sec.add(
        table(
            ["subject", *[str(k) for k in range(1, 15)]],
            rows,
            caption=f"Combination walked in each session 1–14 (seed {study.seed}; "
            "computed by passym.gait.protocol)",
        )
    )
    return sec


def _section_outcomes(out: _Out, result: StudyResult) -> Section:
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


def _section_anova(result: StudyResult, study: SyntheticStudy) -> tuple[Section, dict[str, Any]]:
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
                    "" if r.p is None else _p(r.p),
                    Cell(f"{printed[0]:g}", "printed") if printed else "",
                    Cell(_printed_p(printed[1]), "printed") if printed else "",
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
                true = _true_level(study.effects, m, f, c.group1) - _true_level(
                    study.effects, m, f, c.group2
                )
                inside = c.lower <= true <= c.upper
                prow.append(
                    [
                        FACTOR_NAMES[f],
                        f"{c.group1} − {c.group2}",
                        f"{c.diff:+.2f}",
                        f"{c.lower:+.2f} .. {c.upper:+.2f}",
                        _p(c.p),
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


_FIGURES = (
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


def _section_figures(out: _Out, study_dir: Path) -> Section:
    sec = Section("Figures 4.5–4.8", id="gait-figures")
    sec.add(units_line("asymmetry eq. 3.29 in %; forces N; bars mean ± SD over sessions."))
    for name, caption in _FIGURES:
        path = study_dir / name
        if path.exists():
            sec.add(out.png(f"study/{name}", path.read_bytes(), caption))
        else:
            sec.add(para(f"{name} was not drawn (see the notes of the study).", class_="note"))
    return sec


def truth_vs_recovered(
    result: StudyResult, study: SyntheticStudy, alpha: float = ALPHA
) -> list[dict[str, Any]]:
    """One record per measure and factor: built in?, ANOVA F and p, found at ``alpha``?

    Parameters
    ----------
    result : passym.gait.study.StudyResult
        The study's analysis (ANOVAs and post-hoc tests of each ``<measure>_asym``).
    study : passym.gait.synthetic_study.SyntheticStudy
        The synthetic study, which knows which effects were built in.
    alpha : float, optional
        Significance level at which an effect counts as found.

    Returns
    -------
    list of dict of str to object
        One record per measure and factor: ``measure``, ``factor``, ``true_levels`` (the
        built-in asymmetry per level, %), ``built_in`` (bool), ANOVA ``F`` and ``p`` (None if the
        factor was not tested), ``found`` (p < alpha), ``correct`` (found == built in) and
        ``estimated_vs_none`` (each level's mean asymmetry minus that of ``"none"``, in
        percentage points; None without post-hoc means).
    """
    rows = []
    for m in MEASURE_NAMES:
        a = result.anovas.get(f"{m}_asym")
        for f in FACTORS:
            expected = study.expected(m, f)
            r = None
            if a is not None and f in result.factors:
                r = a.row(f)
            p = None if r is None else r.p
            found = p is not None and p < alpha
            est = None
            if a is not None and f != "subject":
                ph = {x.factors[0]: x for x in result.posthocs.get(f"{m}_asym", ())}.get(f)
                if ph is not None:
                    means = {mm.group: mm.mean for mm in ph.means}
                    base = "none"
                    est = {g: means[g] - means[base] for g in means if g != base}
            rows.append(
                {
                    "measure": m,
                    "factor": f,
                    "true_levels": study.effects.levels(m, f),
                    "built_in": expected,
                    "F": None if r is None else r.f,
                    "p": p,
                    "found": found,
                    "correct": found == expected,
                    "estimated_vs_none": est,
                }
            )
    return rows


def _section_truth(
    out: _Out, rows: list[dict[str, Any]], study: SyntheticStudy
) -> tuple[Section, dict[str, Any]]:
    sec = Section("Truth vs recovered", id="gait-truth-vs-recovered")
    sec.add(
        units_line(
            f"asymmetry in %; an effect is 'found' when its ANOVA Prob>F < "
            f"{ALPHA:g}; estimates are differences of the Tukey–Kramer marginal "
            "means from the 'none' level."
        )
    )
    table_rows, csv_rows = [], []
    counts = {"true_positive": 0, "false_negative": 0, "true_negative": 0, "false_positive": 0}
    for r in rows:
        m, f = r["measure"], r["factor"]
        key = (
            "true_positive"
            if r["built_in"] and r["found"]
            else "false_negative"
            if r["built_in"]
            else "false_positive"
            if r["found"]
            else "true_negative"
        )
        counts[key] += 1
        est = r["estimated_vs_none"]
        if est is None:
            est_text = "—"
        elif f == "distraction":
            est_text = f"{est.get('included', math.nan):+.2f}"
        else:
            est_text = " / ".join(f"{est.get(g, math.nan):+.2f}" for g in ("small", "large"))
        true_text = _levels_text(study.effects, m, f)
        table_rows.append(
            [
                MEASURES[m][1],
                FACTOR_NAMES[f],
                true_text,
                est_text,
                "—" if r["F"] is None else f"{r['F']:.4g}",
                _p(r["p"]),
                _verdict(r["built_in"], r["found"]),
            ]
        )
        csv_rows.append(
            [
                m,
                f,
                " ".join(f"{v:g}" for v in r["true_levels"]),
                int(r["built_in"]),
                "" if r["F"] is None else r["F"],
                "" if r["p"] is None else r["p"],
                int(r["found"]),
                int(r["correct"]),
            ]
        )
    name = out.csv(
        "truth_vs_recovered.csv",
        ["measure", "factor", "true_levels_pct", "built_in", "F", "p", "found", "correct"],
        csv_rows,
    )
    sec.add(
        table(
            [
                "asymmetry of",
                "factor",
                "built in (none / small / large)",
                "estimated (small / large − none)",
                "F",
                "Prob>F",
                "verdict",
            ],
            table_rows,
            caption=f"Which effects the ANOVA finds vs which were built in — {SYNTHETIC} [{name}]",
        )
    )
    n = len(rows)
    sec.add(
        para(
            f"{counts['true_positive'] + counts['true_negative']} of {n} verdicts agree with the "
            f"truth: {counts['true_positive']} built-in effects found, "
            f"{counts['true_negative']} absent effects not found, {counts['false_negative']} "
            f"missed, {counts['false_positive']} false alarm(s). At α = {ALPHA:g} each absent "
            f"effect has a {ALPHA:.0%} chance of a false alarm, so among the "
            f"{sum(not r['built_in'] for r in rows)} absent ones about "
            f"{ALPHA * sum(not r['built_in'] for r in rows):.1f} is expected by chance; a small "
            "built-in effect (e.g. the ankle weight on push-off) may be missed with ten "
            "subjects."
        )
    )
    return sec, counts


def _section_accuracy(
    out: _Out, result: StudyResult, study: SyntheticStudy
) -> tuple[Section, dict[str, Any]]:
    sec = Section("Trial analysis against the generated steps", id="gait-accuracy")
    sec.add(units_line("asymmetry in % (eq. 3.29)."))
    t = result.outcomes.reset_index(drop=True)
    s = study.sessions.reset_index(drop=True)
    rows, summary = [], {}
    for m in MEASURE_NAMES:
        got = t[f"{m}_asym"].to_numpy(float)
        real = s[f"{m}_realised_asym"].to_numpy(float)
        intended = s[f"{m}_true_asym"].to_numpy(float)
        e = got - real
        ok = np.isfinite(e)
        rec = {
            "rms_vs_realised": float(np.sqrt(np.mean(e[ok] ** 2))),
            "max_abs_vs_realised": float(np.max(np.abs(e[ok]))),
            "mean_vs_realised": float(np.mean(e[ok])),
            "rms_vs_intended": float(np.sqrt(np.nanmean((got - intended) ** 2))),
            "sessions": int(ok.sum()),
        }
        summary[m] = rec
        rows.append(
            [
                MEASURES[m][1],
                rec["sessions"],
                f"{rec['mean_vs_realised']:+.3f}",
                f"{rec['rms_vs_realised']:.3f}",
                f"{rec['max_abs_vs_realised']:.3f}",
                f"{rec['rms_vs_intended']:.3f}",
            ]
        )
    sec.add(
        para(
            "Every session's asymmetry as the trial analysis measures it (events from "
            "the plates and markers, step lengths from the heel markers, force peaks from "
            "clean plate contacts) against the asymmetry of the steps the generator "
            "actually wrote in the analysed window ('realised') and against the "
            "intended session value (before step-to-step variability)."
        )
    )
    sec.add(
        table(
            [
                "asymmetry of",
                "sessions",
                "mean error vs realised",
                "rms error vs realised",
                "max |error| vs realised",
                "rms vs intended",
            ],
            rows,
            caption=f"Measured − generated asymmetry (%) — {SYNTHETIC}",
        )
    )
    return sec, summary


_REAL_PARAMS = (
    ("step_length", "step length", "m", 3),
    ("step_time", "step time", "s", 3),
    ("stance_time", "stance time", "s", 3),
    ("peak_vertical", "peak vertical force", "N", 1),
    ("peak_braking", "peak braking force", "N", 1),
    ("peak_propulsive", "peak push-off force", "N", 1),
)


def _section_real(out: _Out, path: Path) -> tuple[Section, dict[str, Any]]:
    sec = Section("A real treadmill trial", id="gait-real")
    if not path.is_file():
        sec.add(
            para(
                f"The public trial {path.name} was absent ({path} not found), so no "
                "real trial is analysed in this build; everything above is synthetic.",
                class_="note",
            )
        )
        return sec, {"present": False, "path": str(path)}
    from ..gait.trial import analyse_trial
    from ..plots.gait import figure_bytes, trial_figure

    out.progress("gait: analysing the real treadmill trial")
    res = analyse_trial(path)
    rep = res.report
    sec.add(
        units_line(
            "lengths m, times s, forces N; asymmetry eq. 3.29 in %, left minus "
            "right (this subject's dominant side is not known)."
        )
    )
    sec.add(
        para(
            f"REAL DATA: {path.name} — {REAL_SOURCE}. Read from the shared data folder "
            "and analysed with passym.gait.trial.analyse_trial (whole file); only the "
            "derived numbers and the figure below are kept, not the data."
        )
    )
    summ, sym = rep["summary"], rep["symmetry"]
    rows, csv_rows = [], []
    for key, name, unit, dig in _REAL_PARAMS:
        cells = [f"{name} ({unit})"]
        for side in ("left", "right"):
            st = summ[side][key]
            cells.append(
                "—"
                if st["mean"] is None
                else f"{st['mean']:.{dig}f} ± {(st['sd'] or 0.0):.{dig}f} ({st['n']})"
            )
        pa = sym.get(key, {}).get("percent_asymmetry")
        cells.append("—" if pa is None else f"{pa:+.2f}")
        rows.append(cells)
        csv_rows.append(
            [
                key,
                unit,
                summ["left"][key]["mean"],
                summ["left"][key]["sd"],
                summ["left"][key]["n"],
                summ["right"][key]["mean"],
                summ["right"][key]["sd"],
                summ["right"][key]["n"],
                pa,
            ]
        )
    name = out.csv(
        "real_trial_summary.csv",
        [
            "parameter",
            "unit",
            "left_mean",
            "left_sd",
            "left_n",
            "right_mean",
            "right_sd",
            "right_n",
            "percent_asymmetry",
        ],
        [[("" if v is None else v) for v in r] for r in csv_rows],
    )
    sec.add(
        table(
            ["parameter", "left: mean ± SD (n)", "right: mean ± SD (n)", "asymmetry (%)"],
            rows,
            caption=f"REAL DATA: {path.name}, {rep['environment']}, "
            f"window {rep['window']['request']} [{name}]",
        )
    )
    speed = rep["speed"]["value"]
    mass = rep["body_mass"]["value"]
    flags = sorted({f["code"] for f in rep.get("flags", [])})
    sec.add(
        bullet_list(
            [
                (
                    f"Environment: {rep['environment']} ({rep['environment_basis']}); walking direction "
                    f"{rep['axes']['walking_direction']}; events from {rep['sources']['detectors']}."
                ),
                "Belt speed: "
                + (
                    "unavailable"
                    if speed is None
                    else f"{speed:.3f} m/s ({rep['speed']['method'].removeprefix('belt speed: ')})."
                ),
                "Body mass: "
                + (
                    f"{mass:.1f} kg ({rep['body_mass']['source']})."
                    if mass
                    else "not in the file (forces not normalised)."
                ),
                "Flags: " + (", ".join(flags) if flags else "none") + ".",
            ]
        )
    )
    png = figure_bytes(trial_figure(res, title=f"{path.name} (real data)"), "png", dpi=90)
    sec.add(
        out.png(
            "real_trial.png",
            png,
            "Plate forces with the detected events, heel "
            "trajectories and per-side means of the real trial.",
            label="REAL DATA",
        )
    )
    return sec, {
        "present": True,
        "path": str(path),
        "source": REAL_SOURCE,
        "environment": rep["environment"],
        "speed_m_s": speed,
        "flags": flags,
        "summary": {k: {s: summ[s][k] for s in ("left", "right")} for k, *_ in _REAL_PARAMS},
        "percent_asymmetry": {k: sym.get(k, {}).get("percent_asymmetry") for k, *_ in _REAL_PARAMS},
    }


def _synthetic_trial_figure(out: _Out, study: SyntheticStudy) -> Markup:
    """One synthetic trial (subject 1, combination 12: large leg length and weight)."""
    from ..gait.trial import analyse_trial
    from ..plots.gait import figure_bytes, trial_figure

    s = study.sessions
    row = s[(s.subject == s.subject.iloc[0]) & (s.combination == 12)].iloc[0]
    res = analyse_trial(study.out_dir / row.file, window=study.window)
    png = figure_bytes(
        trial_figure(
            res, title=f"synthetic subject {row.subject}, session {row.session} (combination 12)"
        ),
        "png",
        dpi=90,
    )
    return out.png(
        "synthetic_trial.png",
        png,
        f"One synthetic trial as the pipeline sees "
        f"it: subject {row.subject}, session {row.session}, combination 12 (large "
        "leg-length change on the non-dominant side, large ankle weight on the "
        "dominant one); the shaded part is the analysed window.",
    )


# -- entry point --------------------------------------------------------------------------------
def build(
    out_root: Path,
    progress: Progress | None = None,
    *,
    subjects: int = SUBJECTS,
    seed: int = SEED,
    real_trial: Path | str | None = REAL_TRIAL,
) -> Chapter:
    """Generate, analyse and report the synthetic walking study into ``out_root/gait``.

    ``subjects`` and ``seed`` choose the synthetic study (the report uses 10 and 2024);
    ``real_trial`` is the public treadmill trial to analyse (skipped, with a note, when
    absent or ``None``).

    Parameters
    ----------
    out_root : pathlib.Path
        The report folder; the chapter's files go to ``out_root/gait``.
    progress : callable, optional
        ``progress(message)`` called at each stage.
    subjects : int, optional
        Number of synthetic subjects.
    seed : int, optional
        Seed of the synthetic study's random numbers.
    real_trial : pathlib.Path or str or None, optional
        C3D file of a real treadmill trial to analyse as well; None to skip it.

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (ANOVA results, truth against
        recovered effects, timings in s, the real trial's analysis).
    """
    out = _Out(Path(out_root), progress or (lambda _msg: None))
    out.dir.mkdir(parents=True, exist_ok=True)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    chapter = Section("Walking study on synthetic data (thesis chapter 4, appendix C)", id="gait")
    chapter.add(
        para(
            f"{SYNTHETIC}. The thesis's walking recordings are not available, so passym builds a "
            f"study whose effects it chooses — {subjects} simulated subjects walking the 14 "
            "sessions of Table 4.1 on a split-belt treadmill, every session written as a C3D "
            "trial with markers and force plates — and runs the chapter-4 pipeline on it: trial "
            "analysis, mirroring of left-dominant subjects, eq. 3.29 asymmetries, the Type III "
            "ANOVA of appendix C and Tukey–Kramer post-hoc comparisons, Figs 4.5–4.8. Because the "
            "truth is known, the last tables check what the pipeline recovers. A real public "
            "treadmill trial closes the chapter."
        )
    )
    synth_cmd = f"passym gait synth --subjects {subjects} --seed {seed} --out DIR"
    study_cmd = "passym gait study DIR/manifest.csv --out OUT --window 'last 6 s'"
    chapter.add(
        para(
            Markup(
                f"The trials ({subjects * 14} C3D files) are written to a temporary folder and not "
                f"kept: {code(synth_cmd)} writes the same study again and {code(study_cmd)} reruns "
                "the analysis."
            ),
            class_="note",
        )
    )
    with tempfile.TemporaryDirectory(prefix="passym-gait-") as tmp:
        out.progress(f"gait: writing the synthetic study ({subjects} subjects × 14 sessions)")
        study = write_synthetic_study(Path(tmp) / "study", subjects, seed)
        timings["generate_s"] = time.perf_counter() - t0
        for name in ("manifest.csv", "truth.json", "truth_sessions.csv"):
            out.text(name, (study.out_dir / name).read_bytes())
        out.progress("gait: analysing the trials, ANOVA, post hoc and figures")
        t1 = time.perf_counter()
        study_dir = out.dir / "study"
        result = run_study(
            study.manifest, study_dir, alpha=ALPHA, window=study.window, figures=write_figures
        )
        timings["study_s"] = time.perf_counter() - t1
        # the table names the temporary trial files: keep their names relative to the study
        rel = [os.path.relpath(f, study.out_dir) for f in result.outcomes["file"]]
        write_atomic(
            study_dir / "outcomes.csv",
            result.outcomes.assign(file=rel).to_csv(index=False, lineterminator="\n"),
        )
        for f in result.files:
            out.record(f)
        trial_fig = _synthetic_trial_figure(out, study)

    chapter.subsections.append(_section_built_in(study))
    chapter.subsections.append(_section_protocol(study))
    out_sec = _section_outcomes(out, result)
    out_sec.add(trial_fig)
    chapter.subsections.append(out_sec)
    sec, anova_summary = _section_anova(result, study)
    if result.notes:
        sec.add(para("Notes of the study: " + "; ".join(result.notes), class_="note"))
    chapter.subsections.append(sec)
    chapter.subsections.append(_section_figures(out, study_dir))
    records = truth_vs_recovered(result, study)
    sec, counts = _section_truth(out, records, study)
    chapter.subsections.append(sec)
    sec, accuracy = _section_accuracy(out, result, study)
    chapter.subsections.append(sec)
    t2 = time.perf_counter()
    sec, real = _section_real(
        out, Path(real_trial) if real_trial is not None else Path("(no real trial given)")
    )
    timings["real_trial_s"] = time.perf_counter() - t2
    chapter.subsections.append(sec)
    timings["total_s"] = time.perf_counter() - t0
    out.progress(f"gait: chapter built in {timings['total_s']:.1f} s")
    summary = {
        "synthetic": True,
        "label": SYNTHETIC,
        "seed": seed,
        "subjects": subjects,
        "sessions": len(result.outcomes),
        "window": study.window,
        "trial_duration_s": study.duration,
        "alpha": ALPHA,
        "effects": study.effects.to_dict(),
        "dominant_sides": [s.dominant_side for s in study.subjects],
        "anova": anova_summary,
        "truth_vs_recovered": records,
        "verdicts": counts,
        "analysis_error_pct": accuracy,
        "notes": list(result.notes),
        "real_trial": real,
        "timings_s": timings,
        "files": list(out.written),
    }
    return Chapter("gait", chapter, summary, list(out.written))
