"""Section (c): every pair of systems of a table compared (passym.chains.compare)."""

from __future__ import annotations

from itertools import combinations
from typing import Any

from ...chains.compare import compare_chains
from ...chains.model import Chain
from ..cells import verdict
from ..html import Section, para, table
from ..html import units as units_line
from .common import CHECK_TOL, Out, pct


# -- (c) pairwise comparison ----------------------------------------------------------------
def section_pairwise(
    out: Out, groups: list[tuple[str, list[Chain]]]
) -> tuple[Section, list[dict[str, Any]]]:
    """Compare every pair of systems within each group (passym.chains.compare.compare_chains).

    Parameters
    ----------
    out : Out
    groups : list of tuple of (str, list of passym.chains.model.Chain)
        Label and systems of each group (a table's systems).

    Returns
    -------
    tuple of (Section, list of dict of str to object)
        The section and one record per pair: ``table``, ``a``, ``b``, ``matched``, the
        common ``scale`` applied to B, ``max_rel_diff`` and ``strict_max_rel_diff``
        (scale 1), dimensionless, and the ``worst`` KMC.
    """
    out.progress("chains: pairwise comparison")
    sec = Section("Pairwise comparison", id="chains-compare")
    sec.add(
        units_line(
            "relative differences |a − b| / max(|a|, |b|), dimensionless; scale "
            "is the common factor applied to B (passive systems)."
        )
    )
    sec.add(
        para(
            "passym.chains.compare.compare_chains on each pair of a table's systems. "
            "Passive: B's KMCs are first scaled by the best common factor (a common "
            "factor leaves torque-free motion unchanged); the strict column uses scale 1 "
            "(needed when equal torques act on both)."
        )
    )
    rows, summary = [], []
    for label, systems in groups:
        for a, b in combinations(systems, 2):
            cp = compare_chains(a, b, tol=CHECK_TOL)
            strict = compare_chains(a, b, tol=CHECK_TOL, passive=False)
            worst = max(cp.rows, key=lambda r: r.rel_diff).name
            summary.append(
                {
                    "table": label,
                    "a": a.name,
                    "b": b.name,
                    "matched": cp.matched,
                    "scale": cp.scale,
                    "max_rel_diff": cp.max_rel_diff,
                    "worst": worst,
                    "strict_max_rel_diff": strict.max_rel_diff,
                }
            )
            rows.append(
                [
                    label,
                    a.name,
                    b.name,
                    cp.scale,
                    worst,
                    pct(cp.max_rel_diff),
                    verdict(cp.matched, "matched", "not matched"),
                    pct(strict.max_rel_diff),
                ]
            )
    sec.add(
        table(
            [
                "table",
                "A",
                "B",
                "scale",
                "worst KMC",
                "max rel. diff. (passive)",
                "within 1 %",
                "max rel. diff. (scale 1)",
            ],
            rows,
            caption="Computed pairwise comparison of KMCs",
        )
    )
    out.csv("pairwise.csv", list(summary[0]), [list(s.values()) for s in summary])
    sec.add(out.csv_note("pairwise.csv"))
    return sec, summary
