"""Section (d): how many KMCs are independent (Table 3.1 and the numerical rank check)."""

from __future__ import annotations

from typing import Any

from ...chains.independence import counts, rank_check, relations
from ..cells import verdict
from ..html import Cell, Markup, Section, escape, para, table
from ..html import units as units_line
from .common import TABLE_3_1, Out


# -- (d) independence -----------------------------------------------------------------------
def _table_3_1(n: int) -> int:
    return TABLE_3_1[n] if n in TABLE_3_1 else _table_3_1(n - 1) + (n + 1)


def section_independence(out: Out) -> tuple[Section, list[dict[str, Any]]]:
    """Table 3.1's counts of distinct KMCs against the independent quantities.

    Parameters
    ----------
    out : Out

    Returns
    -------
    tuple of (Section, list of dict of str to object)
        The section and one record per chain size n = 1-4, with masses on and off the link
        axes: the printed count, the computed counts, the numerical ranks and the
        relations between dependent KMCs.
    """
    out.progress("chains: independence of the KMCs")
    sec = Section("Independence of the KMCs (Table 3.1)", id="chains-independence")
    sec.add(units_line("counts (dimensionless)."))
    sec.add(
        para(
            "Table 3.1 counts the distinct entries of the coefficient matrices. They are "
            "not independent: M_i,j = l_i·G_j for i < j, so the dependent ones follow from "
            "M_i,i, M_i,i+1 and G_i (3n − 1 quantities; 4n − 1 with masses off the link "
            "axes); torque-free motion depends only on their ratios (one fewer). The "
            "numerical check is the rank of ∂θ̈/∂(physical parameters) at random states of a "
            "generic chain with two masses per link (passym.chains.independence.rank_check)."
        )
    )
    rows, summary = [], []
    for off in (False, True):
        for n in range(1, 5):
            c = counts(n, off)
            rc = rank_check(n, off)
            printed = (
                (_table_3_1(n) if n in TABLE_3_1 else f"{_table_3_1(n)} (recursion)")
                if not off
                else "—"
            )
            agree = (
                rc.rank_with_torque == c["independent"] and rc.rank_passive == c["passive_ratios"]
            )
            rel = relations(n, off)
            summary.append(
                {
                    "n": n,
                    "off_axis": off,
                    "table_3_1": _table_3_1(n) if not off else None,
                    **c,
                    **rc.to_dict(),
                    "agree": agree,
                    "relations": rel,
                }
            )
            rows.append(
                [
                    n,
                    "yes" if off else "no",
                    Cell(printed, "printed"),
                    Cell(c["distinct"], "computed"),
                    Cell(c["independent"], "computed"),
                    Cell(c["passive_ratios"], "computed"),
                    rc.parameters,
                    rc.rank_with_torque,
                    rc.rank_passive,
                    verdict(agree, "agree", "DISAGREE"),
                    Markup("<br>".join(escape(r) for r in rel) or "—"),
                ]
            )
    sec.add(
        table(
            [
                "n",
                "off axis",
                "Table 3.1 (printed)",
                "distinct entries",
                "independent",
                "passive ratios",
                "physical parameters",
                "rank (with torque)",
                "rank (passive)",
                "rank = count",
                "relations",
            ],
            rows,
            caption="Distinct KMCs (Table 3.1) against independent quantities",
        )
    )
    out.csv(
        "independence.csv",
        [
            "n",
            "off_axis",
            "table_3_1_printed",
            "distinct",
            "independent",
            "passive_ratios",
            "parameters",
            "rank_with_torque",
            "rank_passive",
            "agree",
            "relations",
        ],
        [
            [
                s["n"],
                s["off_axis"],
                s["table_3_1"] if s["table_3_1"] is not None else "",
                s["distinct"],
                s["independent"],
                s["passive_ratios"],
                s["parameters"],
                s["rank_with_torque"],
                s["rank_passive"],
                s["agree"],
                "; ".join(s["relations"]),
            ]
            for s in summary
        ],
    )
    sec.add(
        para(
            "Table 3.1's printed values cover n = 1-3; n = 4 follows its printed recursion "
            "KMC_n = KMC_(n−1) + (n + 1)."
        ),
        out.csv_note("independence.csv"),
    )
    return sec, summary
