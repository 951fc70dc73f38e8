"""What a study's ANOVA recovers of a synthetic study's built-in effects.

A factor counts as *found* for a measure when its ANOVA p-value is below ``alpha``; the
verdict is *correct* when found equals built in (true positive or true negative).
"""

from __future__ import annotations

from typing import Any

from .study import StudyResult
from .synthetic_effects import FACTORS, MEASURE_NAMES
from .synthetic_study import SyntheticStudy


def truth_vs_recovered(
    result: StudyResult, study: SyntheticStudy, alpha: float = 0.05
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
            expected = study.effects.built_in(m, f)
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
