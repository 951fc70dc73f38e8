"""Sections: what the ANOVA recovers against the truth built in, and the analysis error."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...gait.study import MEASURES, StudyResult
from ...gait.synthetic_study import (
    MEASURE_NAMES,
    SyntheticStudy,
)
from ..html import Section, para, table
from ..html import units as units_line
from .common import (
    ALPHA,
    FACTOR_NAMES,
    SYNTHETIC,
    GaitFiles,
    levels_text,
    p_text,
    verdict,
)


def section_truth(
    out: GaitFiles, rows: list[dict[str, Any]], study: SyntheticStudy
) -> tuple[Section, dict[str, Any]]:
    """Built-in against recovered effects, with a verdict per measure and factor.

    Parameters
    ----------
    out : GaitFiles
    rows : list of dict
        :func:`truth_vs_recovered`.
    study : SyntheticStudy
        The truth.

    Returns
    -------
    section : Section
        The section.
    counts : dict
        How many verdicts of each kind.
    """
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
        true_text = levels_text(study.effects, m, f)
        table_rows.append(
            [
                MEASURES[m][1],
                FACTOR_NAMES[f],
                true_text,
                est_text,
                "—" if r["F"] is None else f"{r['F']:.4g}",
                p_text(r["p"]),
                verdict(r["built_in"], r["found"]),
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


def section_accuracy(
    out: GaitFiles, result: StudyResult, study: SyntheticStudy
) -> tuple[Section, dict[str, Any]]:
    """The trial analysis's error against the generated steps, per measure.

    Parameters
    ----------
    out : GaitFiles
    result : StudyResult
        The study.
    study : SyntheticStudy
        The truth (realised asymmetries per session).

    Returns
    -------
    section : Section
        The section.
    accuracy : dict
        Per measure: the error of the recovered asymmetry (percentage points).
    """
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
