"""Sections (a)-(b): the printed Tables 3.2 and 3.3, the check against them and the typo diagnosis."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ...chains.coefficients import coefficients
from ...chains.model import Chain
from ...chains.printed import (
    TYPO_TOL,
    PrintedTable,
    TypoDiagnosis,
    kmc_rel_diff,
    typo_diagnosis,
)
from ...chains.symbolic import substitutions, symbolic_kmc
from ...plots import chains as plots
from ..cells import verdict
from ..html import Cell, Markup, Section, escape, para, table
from ..html import units as units_line
from .common import (
    CHECK_TOL,
    PARAM_HEADER,
    Out,
    expr_html,
    params_rows,
    pct,
    thesis_unit,
    thesis_value,
)


# -- (a) the printed tables -----------------------------------------------------------------
def section_table(out: Out, tab: PrintedTable, title: str) -> tuple[Section, dict[str, Any]]:
    """The KMCs of one printed table's systems, computed beside the printed values.

    Parameters
    ----------
    out : Out
    tab : PrintedTable
        The printed table.
    title : str
        The section's title.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: ``title``, the ``printed`` KMCs and each system's
        computed ``kmc`` (g·cm² / g·cm), and whether the symbolic expressions match.
    """
    out.progress(f"chains: KMCs of {tab.label}")
    sec = Section(title, id=tab.key)
    sec.add(
        units_line(
            "masses in g, positions and lengths in cm, M coefficients in g·cm², "
            "G coefficients in g·cm (G without g, as in the thesis); relative "
            "difference = (computed − printed) / printed."
        )
    )
    names = list(tab.kmc)
    kmcs = [coefficients(c).kmc() for c in tab.systems]
    header = ["KMC", "unit", Cell("printed (thesis)", "printed")]
    for c in tab.systems:
        header += [Cell(f"{c.name}: computed", "computed"), "rel. diff."]
    rows, csv_rows = [], []
    summary: dict[str, Any] = {
        "title": tab.title,
        "printed": {k: thesis_value(k, v) for k, v in tab.kmc.items()},
        "systems": {},
    }
    for k in names:
        _, unit = thesis_unit(k)
        row = [k, unit, Cell(thesis_value(k, tab.kmc[k]), "printed")]
        for c, kmc in zip(tab.systems, kmcs, strict=True):
            d = (kmc[k] - tab.kmc[k]) / abs(tab.kmc[k])
            row += [Cell(thesis_value(k, kmc[k]), "computed"), pct(d)]
            csv_rows.append(
                [
                    tab.label,
                    c.name,
                    k,
                    unit,
                    thesis_value(k, tab.kmc[k]),
                    thesis_value(k, kmc[k]),
                    d,
                ]
            )
        rows.append(row)
    for c, kmc in zip(tab.systems, kmcs, strict=True):
        summary["systems"][c.name] = {"kmc": {k: thesis_value(k, kmc[k]) for k in names}}
    f = out.csv(
        f"{tab.key}_kmc.csv",
        ["table", "system", "kmc", "unit", "printed (thesis)", "computed", "rel_diff"],
        csv_rows,
    )
    sec.add(
        table(
            header,
            rows,
            caption=f"{tab.label}: KMCs computed from the printed "
            "parameters, beside the printed coefficient values",
        )
    )
    sec.add(
        table(
            PARAM_HEADER,
            [r for c in tab.systems for r in params_rows(c)],
            caption="Parameters of each system as printed in the thesis (inputs)",
        )
    )
    sec.add(_symbolic_table(out, tab, summary))
    fig = plots.kmc_bar_figure(
        {c.name: k for c, k in zip(tab.systems, kmcs, strict=True)},
        title=f"{tab.label}: computed KMCs and printed values",
        reference=tab.kmc,
    )
    sec.add(
        out.figure(
            f"{tab.key}_kmc.png",
            fig,
            f"{tab.label}: computed KMCs (bars) and the printed table values (black marks).",
        )
    )
    sec.add(out.csv_note(Path(f).name, f"{tab.key}_symbolic.csv"))
    return sec, summary


def _symbolic_table(out: Out, tab: PrintedTable, summary: dict[str, Any]) -> Markup:
    header = ["KMC"] + [f"{c.name}" for c in tab.systems]
    exprs = [symbolic_kmc(c) for c in tab.systems]
    rows, csv_rows, agree = [], [], True
    for k in tab.kmc:
        rows.append([k] + [expr_html(e[k]) for e in exprs])
        for c, e in zip(tab.systems, exprs, strict=True):
            val = float(e[k].subs(substitutions(c)))
            ref = coefficients(c).kmc()[k]
            agree &= abs(val - ref) <= 1e-12 * abs(ref)
            csv_rows.append([c.name, k, str(e[k])])
    out.csv(f"{tab.key}_symbolic.csv", ["system", "kmc", "expression (SI symbols)"], csv_rows)
    summary["symbolic_matches_numeric"] = bool(agree)
    note = (
        "m<sub>ip</sub>: mass p on link i; l<sub>ip</sub>: its distance from the link's "
        "pivot; l<sub>i</sub>: length of link i. Evaluated at the printed parameters, every "
        f"expression equals the computed KMC: {'yes' if agree else 'NO'}."
    )
    return Markup(
        table(header, rows, caption="Symbolic KMC expressions (computed by passym.chains.symbolic)")
        + para(Markup(note))
    )


# -- (b) check against the tables and the typo diagnosis --------------------------------------
def section_check(
    out: Out, tables: list[PrintedTable]
) -> tuple[Section, dict[str, Any], dict[str, TypoDiagnosis]]:
    """Check each printed system against its table's printed KMCs and diagnose typos.

    Parameters
    ----------
    out : Out
    tables : list of PrintedTable
        The printed tables.

    Returns
    -------
    tuple of (Section, dict of str to object, dict of str to TypoDiagnosis)
        The section, its summary (``checks``: per system, relative differences, the worst
        KMC, within 1 %?; ``typo_diagnosis``: per failing system, see
        :func:`passym.chains.printed.typo_diagnosis`) and the diagnoses by system name.
    """
    out.progress("chains: checking printed systems against their tables")
    sec = Section("Printed systems against their tables", id="chains-check")
    sec.add(units_line("relative differences (computed − printed) / printed, in %; tolerance 1 %."))
    rows = []
    checks: dict[str, dict[str, Any]] = {}
    for tab in tables:
        for c in tab.systems:
            d = kmc_rel_diff(c, tab.kmc)
            worst = max(d, key=lambda k: abs(d[k]))
            ok = abs(d[worst]) <= CHECK_TOL
            checks[c.name] = {
                "table": tab.label,
                "rel_diff": d,
                "max_abs_rel_diff": abs(d[worst]),
                "worst": worst,
                "within_1pct": ok,
            }
            rows.append(
                [
                    tab.label,
                    c.name,
                    worst,
                    pct(d[worst]),
                    verdict(ok, "within 1 %", "not within 1 %"),
                ]
            )
    sec.add(
        table(
            ["table", "system (as printed)", "worst KMC", "its rel. diff.", "verdict"],
            rows,
            caption="Does each printed system reproduce its table's printed KMCs?",
        )
    )
    out.csv(
        "printed_check.csv",
        ["table", "system", "kmc", "rel_diff"],
        [[v["table"], s, k, x] for s, v in checks.items() for k, x in v["rel_diff"].items()],
    )
    sec.add(out.csv_note("printed_check.csv"))
    failing = [(tab, c) for tab in tables for c in tab.systems if not checks[c.name]["within_1pct"]]
    sub, diagnoses = _typo_section(out, failing)
    sec.subsections.append(sub)
    diag = {name: d.to_dict() for name, d in diagnoses.items()}
    return sec, {"checks": checks, "typo_diagnosis": diag}, diagnoses


def _typo_section(
    out: Out, failing: list[tuple[PrintedTable, Chain]]
) -> tuple[Section, dict[str, TypoDiagnosis]]:
    out.progress("chains: typo diagnosis")
    sec = Section("Typo diagnosis", id="chains-typo")
    sec.add(
        units_line(
            "masses in g, positions and lengths in cm; residuals relative to the printed KMCs."
        )
    )
    sec.add(
        para(
            "For every printed system that misses its table, each single physical "
            "parameter (each mass, each mass position, the link length) is in turn "
            "solved for the one value that best reproduces all of the table's printed "
            "KMCs (1-D bounded least squares on the relative residuals, "
            "scipy.optimize.least_squares). A change that brings every KMC within "
            f"{100 * TYPO_TOL:g} % is reported as a likely typo."
        )
    )
    diag: dict[str, TypoDiagnosis] = {}
    csv_rows: list[list[object]] = []
    if not failing:
        sec.add(para("Every printed system reproduces its table; nothing to diagnose."))
    for tab, c in failing:
        diag[c.name] = typo_diagnosis(c, tab.kmc)
        d = diag[c.name].to_dict()
        rows = [
            [
                x["parameter"],
                x["unit"],
                Cell(x["printed"], "printed"),
                Cell(x["value"], "computed"),
                f"{100 * x['max_rel_residual']:.3g} %",
                verdict(x["fixes"], "fixes every KMC", "no"),
            ]
            for x in d["candidates"]
        ]
        csv_rows += [
            [
                c.name,
                x["parameter"],
                x["unit"],
                x["printed"],
                x["value"],
                x["max_rel_residual"],
                x["fixes"],
            ]
            for x in d["candidates"]
        ]
        sec.add(
            table(
                [
                    "parameter",
                    "unit",
                    "printed (thesis)",
                    "best single value (computed)",
                    "max |rel. residual| after",
                    "verdict",
                ],
                rows,
                caption=f"{c.name}: best single-parameter change",
            )
        )
        if d["fixes"]:
            fx = d["fixes"][0]
            sec.add(
                para(
                    Markup(
                        f"<b>Diagnosis:</b> {escape(c.name)} as printed has {escape(fx['parameter'])} = "
                        f"{fx['printed']:.4g} {escape(fx['unit'])}; {escape(fx['parameter'])} = "
                        f"<b>{fx['value']:.4g} {escape(fx['unit'])}</b> reproduces every printed KMC "
                        f"(max residual {100 * fx['max_rel_residual']:.2g} %). The printed value is "
                        "most likely a typo."
                    )
                )
            )
        else:
            sec.add(
                para(
                    f"No single change brings every KMC of {c.name} within {100 * TYPO_TOL:g} %.",
                    class_="bad",
                )
            )
    out.csv(
        "typo_diagnosis.csv",
        ["system", "parameter", "unit", "printed", "best value", "max_rel_residual", "fixes"],
        csv_rows,
    )
    sec.add(out.csv_note("typo_diagnosis.csv"))
    return sec, diag
