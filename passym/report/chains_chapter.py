"""Report chapter: rotating chains (thesis §3.1, Tables 3.1-3.3, Figs 3.4-3.6).

Everything shown is *computed* by passym from the bundled system files
(``passym/examples/chains``), which hold the masses and positions exactly as printed in the
thesis; values *printed* in the thesis (the tables' "Coefficient Value" column, Table 3.1,
the measured frequency) are read from ``printed_tables.toml`` or quoted here and are always
labelled "printed". KMCs are shown in the thesis's units (g·cm², g·cm); the CSV files carry
the same units in their headers.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import combinations
from pathlib import Path
from typing import Any, ClassVar, cast

import numpy as np
import sympy as sp
from scipy.special import ellipk

from ..chains.coefficients import coefficients
from ..chains.compare import compare_chains
from ..chains.design import design_matched
from ..chains.frequencies import dominant_frequency, small_angle_frequencies
from ..chains.independence import counts, rank_check, relations
from ..chains.io import save_chain
from ..chains.model import Chain
from ..chains.printed import (
    TYPO_TOL,
    PrintedTable,
    TypoDiagnosis,
    kmc_rel_diff,
    load_printed_tables,
    typo_diagnosis,
)
from ..chains.simulate import Trajectory, simulate
from ..chains.symbolic import substitutions, symbolic_kmc
from ..chains.torques import PASSIVE, TorqueModel
from ..plots import chains as plots
from .files import ChapterFiles, Progress
from .html import Cell, Chapter, Markup, Section, bullet_list, code, escape, para, table
from .html import units as units_line

# -- settings (SI unless named otherwise) ---------------------------------------------------
DURATION = 12.0  # s, the thesis's double-pendulum trial length
RATE = 50.0  # Hz, the thesis's camera frame rate
CHECK_TOL = 0.01  # printed system vs its table
ROUND_TO = (1e-4, 1e-3)  # 0.1 g, 0.1 cm
DESIGN_K, DESIGN_COUNT, DESIGN_SEED = 2, 3, 0
VISCOUS = 5e-4  # N·m·s/rad, the same joint friction on every system
BEARING_ARM = 2e-3  # m, effective friction lever arm of the bearing (torque = arm × load)
DIVERGED = math.radians(1.0)  # rad, "drifted apart" threshold
MEASURED_HZ, MEASURED_SPREAD, MODEL_BELOW = 0.88, 0.04, 0.06  # printed in the thesis (§3.1.3.2)
TABLE_3_1 = {1: 2, 2: 5, 3: 9}  # printed; n = 4 follows the printed recursion

G_CM2, G_CM = 1e7, 1e5  # kg·m² -> g·cm², kg·m -> g·cm


def _thesis_unit(name: str) -> tuple[float, str]:
    return (G_CM2, "g·cm²") if name.startswith("M") else (G_CM, "g·cm")


def _thesis(name: str, si: float) -> float:
    return si * _thesis_unit(name)[0]


# -- output helpers -------------------------------------------------------------------------
class Out(ChapterFiles):
    """The chains chapter's files, under ``root/chains``."""

    FOLDER: ClassVar[str] = "chains"

    def chain(self, chain: Chain, name: str, comment: str) -> str:
        """Save a system file into the chapter's folder.

        Parameters
        ----------
        chain : passym.chains.model.Chain
            The system.
        name : str
            TOML file name, relative to :attr:`dir`.
        comment : str
            Comment written at the top of the file.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        return self.record(save_chain(chain, self.dir / name, comment=comment))

    def csv_note(self, *names: str) -> Markup:
        """A note naming the data files behind a section.

        Parameters
        ----------
        *names : str
            File names, relative to :attr:`dir`.

        Returns
        -------
        Markup
            A "Data: chains/…" paragraph.
        """
        return para(f"Data: {', '.join('chains/' + n for n in names)}", class_="note")


def _pct(x: float) -> str:
    return f"{100 * x:+.3f} %"


def _verdict(ok: bool, yes: str = "within 1 %", no: str = "not within 1 %") -> Cell:
    return Cell(yes if ok else no, "ok" if ok else "bad")


def _printed(v: object) -> Cell:
    return Cell(v, "printed")


def _computed(v: object) -> Cell:
    return Cell(v, "computed")


def _expr_html(expr: sp.Expr) -> Markup:
    """A sympy expression with sub/superscripts: ``l_11**2*m_11`` -> l₁₁²·m₁₁ in HTML."""
    s = escape(str(expr))
    s = s.replace("**", "^")
    s = s.replace("*", "·")
    s = re.sub(r"\^(\d+)", r"<sup>\1</sup>", s)
    s = re.sub(r"([A-Za-z]+)_([0-9,]+)", r"\1<sub>\2</sub>", s)
    return Markup(s)


# -- simulation helpers ---------------------------------------------------------------------
def run(
    chain: Chain,
    theta0_deg: Sequence[float],
    name: str | None = None,
    torque: TorqueModel = PASSIVE,
) -> Trajectory:
    """Release ``chain`` from rest at ``theta0_deg`` (deg); :data:`DURATION` s at :data:`RATE` Hz.

    Parameters
    ----------
    chain : passym.chains.model.Chain
        The system.
    theta0_deg : sequence of float
        Absolute release angle of each link (deg, from the downward vertical).
    name : str, optional
        Name of the run; default ``chain.name``.
    torque : passym.chains.torques.TorqueModel, optional
        Joint torques (default none: a passive run).

    Returns
    -------
    passym.chains.simulate.Trajectory
        The run, sampled at :data:`RATE` Hz.

    Raises
    ------
    RuntimeError
        If the integration fails.
    """
    tr = simulate(
        chain,
        np.radians(theta0_deg),
        duration=DURATION,
        rate=RATE,
        torque=torque,
        name=name or chain.name,
    )
    if not tr.ok:
        raise RuntimeError(f"simulation of {tr.name} failed: {tr.message}")
    return tr


def first_exceed(tr: Trajectory, ref: Trajectory, level: float = DIVERGED) -> float:
    """First time (s) any |Δθ| exceeds ``level`` rad; NaN when it never does.

    Parameters
    ----------
    tr : passym.chains.simulate.Trajectory
        The run.
    ref : passym.chains.simulate.Trajectory
        The reference run, sampled at the same times.
    level : float, optional
        Threshold on the largest |Δθ| over the links (rad).

    Returns
    -------
    float
        The first sample time (s) beyond ``level``, or NaN.
    """
    d = np.max(np.abs(tr.theta - ref.theta), axis=1)
    idx = np.flatnonzero(d > level)
    return float(tr.t[idx[0]]) if idx.size else float("nan")


def _traj_csv(out: Out, name: str, trajs: Sequence[Trajectory]) -> str:
    header = ["t (s)"] + [
        f"{tr.name} theta{i + 1} (deg)" for tr in trajs for i in range(tr.theta.shape[1])
    ]
    cols = [trajs[0].t] + [
        np.degrees(tr.theta[:, i]) for tr in trajs for i in range(tr.theta.shape[1])
    ]
    rows = np.column_stack(cols).tolist()
    return out.csv(name, header, rows)


def _params_rows(chain: Chain) -> list[list[object]]:
    rows = []
    for i, link in enumerate(chain.links):
        for p, q in enumerate(link.masses):
            rows.append(
                [
                    chain.name,
                    f"link {i + 1}",
                    f"m{i + 1}{p + 1}",
                    q.mass * 1e3,
                    f"l{i + 1}{p + 1}",
                    q.along * 1e2,
                    link.length * 1e2 if link.length is not None else float("nan"),
                ]
            )
    return rows


PARAM_HEADER = [
    "system",
    "link",
    "mass",
    "mass (g)",
    "position",
    "from pivot (cm)",
    "link length (cm)",
]


# -- (a) the printed tables -----------------------------------------------------------------
def section_table(out: Out, tab: PrintedTable, title: str) -> tuple[Section, dict[str, Any]]:
    """The KMCs of one printed table's systems, computed beside the printed values.

    Parameters
    ----------
    out : Out
        Where the section's files go.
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
        "printed": {k: _thesis(k, v) for k, v in tab.kmc.items()},
        "systems": {},
    }
    for k in names:
        _, unit = _thesis_unit(k)
        row = [k, unit, _printed(_thesis(k, tab.kmc[k]))]
        for c, kmc in zip(tab.systems, kmcs, strict=True):
            d = (kmc[k] - tab.kmc[k]) / abs(tab.kmc[k])
            row += [_computed(_thesis(k, kmc[k])), _pct(d)]
            csv_rows.append(
                [tab.label, c.name, k, unit, _thesis(k, tab.kmc[k]), _thesis(k, kmc[k]), d]
            )
        rows.append(row)
    for c, kmc in zip(tab.systems, kmcs, strict=True):
        summary["systems"][c.name] = {"kmc": {k: _thesis(k, kmc[k]) for k in names}}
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
            [r for c in tab.systems for r in _params_rows(c)],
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
        rows.append([k] + [_expr_html(e[k]) for e in exprs])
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
        Where the section's files go.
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
            rows.append([tab.label, c.name, worst, _pct(d[worst]), _verdict(ok)])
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
                _printed(x["printed"]),
                _computed(x["value"]),
                f"{100 * x['max_rel_residual']:.3g} %",
                _verdict(x["fixes"], "fixes every KMC", "no"),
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


# -- (c) pairwise comparison ----------------------------------------------------------------
def section_pairwise(
    out: Out, groups: list[tuple[str, list[Chain]]]
) -> tuple[Section, list[dict[str, Any]]]:
    """Compare every pair of systems within each group (passym.chains.compare.compare_chains).

    Parameters
    ----------
    out : Out
        Where the section's files go.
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
                    _pct(cp.max_rel_diff),
                    _verdict(cp.matched, "matched", "not matched"),
                    _pct(strict.max_rel_diff),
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


# -- (d) independence -----------------------------------------------------------------------
def _table_3_1(n: int) -> int:
    return TABLE_3_1[n] if n in TABLE_3_1 else _table_3_1(n - 1) + (n + 1)


def section_independence(out: Out) -> tuple[Section, list[dict[str, Any]]]:
    """Table 3.1's counts of distinct KMCs against the independent quantities.

    Parameters
    ----------
    out : Out
        Where the section's files go.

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
                    _printed(printed),
                    _computed(c["distinct"]),
                    _computed(c["independent"]),
                    _computed(c["passive_ratios"]),
                    rc.parameters,
                    rc.rank_with_torque,
                    rc.rank_passive,
                    _verdict(agree, "agree", "DISAGREE"),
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


# -- (e) designed alternatives ----------------------------------------------------------------
@dataclass
class DesignSet:
    """Systems designed with the KMCs of one printed system, and their files.

    Attributes
    ----------
    table : PrintedTable
        The printed table of the target.
    target : passym.chains.model.Chain
        The system matched.
    target_file : str
        Its system file.
    chains : list of passym.chains.model.Chain
        The designs.
    rounded : list of passym.chains.model.Chain
        The designs rounded to 0.1 g / 0.1 cm, one per design.
    records : list of dict of str to object
        One record per design: names, files and max relative KMC residuals (unrounded and
        rounded, dimensionless).
    family_dimension : int
        Dimension of the family of matching designs.
    message : str
        The designer's one-line summary.
    """

    table: PrintedTable
    target: Chain
    target_file: str
    chains: list[Chain]
    rounded: list[Chain]
    records: list[dict[str, Any]]
    family_dimension: int
    message: str


def design_set(out: Out, tab: PrintedTable, target_index: int) -> DesignSet:
    """Design systems matched to one printed system and save them as system files.

    Parameters
    ----------
    out : Out
        Where the design files go (``designs/``).
    tab : PrintedTable
        The printed table.
    target_index : int
        Index (0-based) of the target system in ``tab.systems``.

    Returns
    -------
    DesignSet
        The designs, rounded and unrounded, with their records.
    """
    target = tab.systems[target_index]
    res = design_matched(target, DESIGN_K, count=DESIGN_COUNT, seed=DESIGN_SEED, round_to=ROUND_TO)
    chains: list[Chain] = []
    rounded: list[Chain] = []
    records: list[dict[str, Any]] = []
    for j, d in enumerate(res.designs, start=1):
        name = f"{tab.label} design {j}"
        ch = replace(d.chain, name=name)
        # round_to is given, so every design has its rounded version
        rc = replace(cast(Chain, d.rounded), name=f"{name} (rounded)")
        comment = (
            f"Designed by `passym reproduce` to match {target.name} "
            f"(K = {DESIGN_K} masses per link, seed {DESIGN_SEED}, design {j}).\n"
        )
        f = out.chain(
            ch,
            f"designs/{tab.key}_design{j}.toml",
            comment + f"Max relative KMC residual {d.max_residual:.3g} (unrounded).",
        )
        fr = out.chain(
            rc,
            f"designs/{tab.key}_design{j}_rounded.toml",
            comment + "Rounded to 0.1 g / 0.1 cm; max relative KMC residual "
            f"{d.rounded_max_residual:.3g}.",
        )
        chains.append(ch)
        rounded.append(rc)
        records.append(
            {
                "table": tab.label,
                "name": name,
                "target": target.name,
                "target_file": tab.files[target_index],
                "file": f,
                "rounded_file": fr,
                "max_residual": d.max_residual,
                "rounded_max_residual": d.rounded_max_residual,
            }
        )
    return DesignSet(
        tab,
        target,
        tab.files[target_index],
        chains,
        rounded,
        records,
        res.family_dimension,
        res.message,
    )


def section_designs(out: Out, sets: list[DesignSet]) -> tuple[Section, list[dict[str, Any]]]:
    """The designed alternatives: their parameters, residuals, files and sketches.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    sets : list of DesignSet
        The designs of each target.

    Returns
    -------
    tuple of (Section, list of dict of str to object)
        The section and the designs' records (see :class:`DesignSet`).
    """
    out.progress("chains: designed alternatives")
    sec = Section("Designed alternatives", id="chains-designs")
    sec.add(
        units_line(
            "masses in g, positions and lengths in cm; residuals are relative KMC "
            "differences from the target (dimensionless)."
        )
    )
    sec.add(
        para(
            f"passym.chains.design.design_matched with K = {DESIGN_K} masses per link "
            f"finds {DESIGN_COUNT} new systems for each table's target (Table 3.2 system 2, "
            "Table 3.3 system 2), then rounds them to workshop precision (0.1 g, 0.1 cm). "
            "All values below are computed; the designs are saved as system files."
        )
    )
    rows, csv_rows, summary = [], [], []
    for ds in sets:
        for ch, rc, rec in zip(ds.chains, ds.rounded, ds.records, strict=True):
            params = "; ".join(f"{r[2]} = {r[3]:.4g} g at {r[5]:.4g} cm" for r in _params_rows(ch))
            params_r = "; ".join(
                f"{r[2]} = {r[3]:.1f} g at {r[5]:.1f} cm" for r in _params_rows(rc)
            )
            rows.append(
                [
                    ds.target.name,
                    rec["name"],
                    params,
                    params_r,
                    f"{rec['max_residual']:.2e}",
                    f"{rec['rounded_max_residual']:.2e}",
                    Markup(f"{code(rec['file'])}<br>{code(rec['rounded_file'])}"),
                ]
            )
            csv_rows += [[rec["name"], "designed"] + r[1:] for r in _params_rows(ch)]
            csv_rows += [[rec["name"], "rounded"] + r[1:] for r in _params_rows(rc)]
            summary.append(rec)
        sec.add(
            para(
                f"{ds.table.label}: {ds.message} (the family's dimension is the number "
                "of free parameters minus the rank of the KMC Jacobian)."
            )
        )
    sec.add(
        table(
            [
                "target",
                "design",
                "parameters (computed)",
                "rounded to 0.1 g / 0.1 cm",
                "max KMC residual",
                "after rounding",
                "files",
            ],
            rows,
            caption="Designed systems with the KMCs of the target",
        )
    )
    out.csv(
        "designs.csv",
        [
            "design",
            "version",
            "link",
            "mass",
            "mass (g)",
            "position",
            "from pivot (cm)",
            "link length (cm)",
        ],
        csv_rows,
    )
    out.csv(
        "designs_residuals.csv",
        [
            "table",
            "design",
            "target",
            "file",
            "rounded_file",
            "max_residual",
            "rounded_max_residual",
        ],
        [
            [
                r["table"],
                r["name"],
                r["target"],
                r["file"],
                r["rounded_file"],
                r["max_residual"],
                r["rounded_max_residual"],
            ]
            for r in summary
        ],
    )
    sec.add(_gallery(out, sets))
    sec.add(out.csv_note("designs.csv", "designs_residuals.csv"))
    return sec, summary


def _gallery(out: Out, sets: list[DesignSet]) -> Markup:
    parts = []
    for ds in sets:
        systems = list(ds.table.systems) + ds.chains
        fig = plots.new_figure(2.2 * len(systems), 3.4)
        axes = fig.subplots(1, len(systems))
        theta = np.radians([20.0] * ds.target.n) if ds.target.n == 1 else np.radians([20, 45])
        for ax, c in zip(axes, systems, strict=True):
            plots.chain_sketch(c, theta, ax=ax)
        parts.append(
            out.figure(
                f"{ds.table.key}_sketches.png",
                fig,
                f"{ds.table.label}: printed systems and designs, drawn at "
                f"{', '.join(f'{math.degrees(t):.0f}°' for t in theta)} "
                "(disc area ∝ mass).",
            )
        )
    return Markup("".join(parts))


# -- (f) simulated motion ---------------------------------------------------------------------
def section_motion(
    out: Out,
    single: tuple[list[Trajectory], Trajectory],
    double: dict[str, Trajectory],
    design_double: list[Trajectory],
) -> tuple[Section, dict[str, Any]]:
    """Figures of the simulated motion (Figs 3.4 and 3.6) and how far the runs drift apart.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    single : tuple of (list of Trajectory, Trajectory)
        The single-pendulum runs (Table 3.2 systems and designs) and their reference
        (system 2), released from 90°.
    double : dict of str to Trajectory
        Double-pendulum runs released from (90°, 0°): ``printed1``, ``printed2`` and,
        when a typo was fixed, ``corrected1``.
    design_double : list of Trajectory
        Runs of the designs matched to Table 3.3 system 2.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and, for ``table3_2`` and ``table3_3``, per run: the reference, the
        max |Δθ| (rad), the first time |Δθ| > 1° (s) and the energy drift (J).
    """
    out.progress("chains: figures of the simulated motion")
    sec = Section("Simulated motion (Figs 3.4 and 3.6)", id="chains-motion")
    sec.add(
        units_line(
            f"angles in degrees (absolute, from the downward vertical), differences "
            f"in rad, time in s; passive (torque-free) runs of {DURATION:g} s sampled "
            f"at {RATE:g} Hz, DOP853 with rtol 1e-10."
        )
    )
    sec.add(
        para(
            "All curves are computed (the thesis's measured curves are not reproduced). "
            "Exactly matched systems must overlap; distinct line styles keep the hidden "
            "ones visible."
        )
    )
    summary: dict[str, Any] = {}
    runs32, ref32 = single
    sec.add(
        out.figure(
            "fig3_4_single.png",
            plots.overlay_figure(
                runs32, title="Table 3.2 pendulums and designed alternatives, released from 90°"
            ),
            "Computed analogue of Fig 3.4: Table 3.2 systems 1-3 (as printed) and the three "
            "designs matched to system 2.",
        )
    )
    others = [ref32] + [t for t in runs32 if t is not ref32]
    summary["table3_2"] = d32 = _diff_summary(others)
    sec.add(
        out.figure(
            "fig3_4_difference.png",
            plots.difference_figure(others, title="Angle difference from Table 3.2 system 2"),
            f"The designs (exact KMCs) stay within {_worst(d32, 'design'):.1g} rad of system 2 "
            "over the run; printed systems 1 and 3, whose KMC ratios differ slightly, drift "
            f"slowly (up to {_worst(d32, 'system'):.2g} rad). Thin: |Δθ|; bold: its running "
            "maximum.",
        )
    )
    _traj_csv(out, "sim_table3_2.csv", runs32)
    s1, s2 = double["printed1"], double["printed2"]
    sec.add(
        out.figure(
            "fig3_6_printed.png",
            plots.overlay_figure(
                [s1, s2], title="Table 3.3 systems as printed, released from (90°, 0°)"
            ),
            "Computed analogue of Fig 3.6 with the printed parameters: system 1 as printed "
            "(m11 = 5.0 g) is not matched to system 2, and the chaotic motion separates.",
        )
    )
    if "corrected1" in double:
        sec.add(
            out.figure(
                "fig3_6_corrected.png",
                plots.overlay_figure(
                    [double["corrected1"], s2], title="Table 3.3 system 1 corrected vs system 2"
                ),
                "System 1 with the diagnosed correction against system 2 (KMCs within 0.4 %).",
            )
        )
    sec.add(
        out.figure(
            "fig3_6_design.png",
            plots.overlay_figure(
                [s2, design_double[0]], title="Designed exact match vs Table 3.3 system 2"
            ),
            "A designed system with exactly the KMCs of system 2: the curves coincide.",
        )
    )
    diffs = [s2, s1] + ([double["corrected1"]] if "corrected1" in double else []) + design_double
    summary["table3_3"] = d33 = _diff_summary(diffs)
    p1 = d33[s1.name]
    text = (
        f"Exact matches (designs) stay within {_worst(d33, 'design'):.1g} rad of system 2 "
        "for the whole run (their coefficients agree to round-off, so the integrator "
        "takes the same steps); the printed system 1 separates by more than 1° after "
        f"{p1['first_exceeds_1deg_s']} s and reaches {p1['max_abs_diff_rad']:.2g} rad "
        "(chaos amplifies its KMC mismatch)."
    )
    if "corrected1" in double:
        c1 = d33[double["corrected1"].name]
        text += (
            f" The corrected system 1 (KMCs within 0.4 % of system 2's) grows to "
            f"{c1['max_abs_diff_rad']:.2g} rad."
        )
    sec.add(
        out.figure(
            "fig3_6_difference.png",
            plots.difference_figure(diffs, title="Angle difference from Table 3.3 system 2"),
            text + " Thin: |Δθ|; bold: its running maximum.",
        )
    )
    _traj_csv(out, "sim_table3_3.csv", [s1, s2] + diffs[2:])
    sec.add(
        out.figure(
            "table3_3_phase.png",
            plots.phase_portrait(s2),
            "Phase portrait of Table 3.3 system 2 (computed).",
        )
    )
    rows = [
        [
            v["reference"],
            k,
            f"{v['max_abs_diff_rad']:.3g}",
            v["first_exceeds_1deg_s"],
            f"{v['energy_drift_J']:.2g}",
        ]
        for grp in summary.values()
        for k, v in grp.items()
    ]
    sec.add(
        table(
            ["reference", "system", "max |Δθ| (rad)", "first |Δθ| > 1° (s)", "energy drift (J)"],
            rows,
            caption="Computed divergence from the reference over the run",
        )
    )
    out.csv(
        "divergence.csv",
        ["reference", "system", "max_abs_diff_rad", "first_exceeds_1deg_s", "energy_drift_J"],
        [[r[0], r[1], r[2], r[3], r[4]] for r in rows],
    )
    sec.add(out.csv_note("sim_table3_2.csv", "sim_table3_3.csv", "divergence.csv"))
    return sec, summary


def _worst(diffs: dict[str, Any], contains: str) -> float:
    vals = [v["max_abs_diff_rad"] for k, v in diffs.items() if contains in k]
    return max(vals) if vals else float("nan")


def _diff_summary(trajs: list[Trajectory]) -> dict[str, Any]:
    ref = trajs[0]
    return {
        t.name: {
            "reference": ref.name,
            "max_abs_diff_rad": float(np.max(np.abs(t.theta - ref.theta))),
            "first_exceeds_1deg_s": first_exceed(t, ref),
            "energy_drift_J": t.energy_drift,
        }
        for t in trajs[1:]
    }


# -- (g) frequencies --------------------------------------------------------------------------
def section_frequencies(
    out: Out, runs: list[tuple[Chain, Trajectory]]
) -> tuple[Section, dict[str, Any]]:
    """Small-angle, spectral and exact frequencies of the runs, against the thesis.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    runs : list of tuple of (passym.chains.model.Chain, Trajectory)
        Each system and its run.

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary (Hz): per system the small-angle normal modes, the
        dominant spectral peak of each link and the exact large-amplitude frequency (single
        pendulums); the mean single-pendulum peak and the thesis's values.
    """
    out.progress("chains: frequencies")
    sec = Section("Frequencies", id="chains-frequencies")
    sec.add(
        units_line(
            "frequencies in Hz; runs released from rest at 90° (single) or "
            f"(90°, 0°) (double), {DURATION:g} s at {RATE:g} Hz, so the periodogram "
            f"bin is {1 / DURATION:.3f} Hz (peak refined by parabolic interpolation)."
        )
    )
    rows, csv_rows = [], []
    summary: dict[str, Any] = {"systems": []}
    for chain, tr in runs:
        fa = small_angle_frequencies(coefficients(chain))
        dom = [dominant_frequency(tr.theta[:, i], RATE) for i in range(chain.n)]
        exact = _exact_single(chain, tr) if chain.n == 1 else float("nan")
        summary["systems"].append(
            {
                "system": chain.name,
                "small_angle_hz": fa.tolist(),
                "dominant_hz": dom,
                "exact_large_amplitude_hz": exact,
            }
        )
        rows.append(
            [
                chain.name,
                ", ".join(f"{f:.4f}" for f in fa),
                ", ".join(f"{f:.4f}" for f in dom),
                exact,
            ]
        )
        csv_rows.append(
            [chain.name, ";".join(f"{f:.6f}" for f in fa), ";".join(f"{f:.6f}" for f in dom), exact]
        )
    sec.add(
        table(
            [
                "system",
                "small-angle normal modes (Hz)",
                "dominant spectral peak per link (Hz)",
                "exact frequency at the 90° amplitude, single pendulum (Hz)",
            ],
            rows,
            caption="Computed frequencies",
            digits=5,
        )
    )
    singles = [s["dominant_hz"][0] for s in summary["systems"] if len(s["dominant_hz"]) == 1]
    mean = float(np.mean(singles)) if singles else float("nan")
    summary.update(
        {
            "single_dominant_mean_hz": mean,
            "thesis_measured_hz": MEASURED_HZ,
            "thesis_model_hz": MEASURED_HZ - MODEL_BELOW,
        }
    )
    sec.add(
        table(
            ["quantity", "value (Hz)", "source"],
            [
                [
                    "measured frequency of the three single pendulums",
                    _printed(f"{MEASURED_HZ:.2f} ± {MEASURED_SPREAD:.2f}"),
                    "printed (thesis §3.1.3.2)",
                ],
                [
                    "undamped model peak, 0.06 Hz below the measured peak",
                    _printed(f"{MEASURED_HZ - MODEL_BELOW:.2f}"),
                    "derived from the printed text",
                ],
                [
                    "mean dominant peak of the computed single-pendulum runs",
                    _computed(f"{mean:.3f}"),
                    "computed",
                ],
            ],
            caption="Single pendulum: thesis against computation",
        )
    )
    sec.add(
        para(
            "The small-angle frequency (~0.965 Hz) is well above the 90° release "
            "frequency: the exact period of a 90° swing is 2K(sin²45°)/π ≈ 1.18 times the "
            "small-angle one. The computed large-amplitude peak agrees with the thesis's "
            "undamped model (0.88 − 0.06 = 0.82 Hz)."
        )
    )
    out.csv(
        "frequencies.csv",
        ["system", "small_angle_hz", "dominant_hz", "exact_large_amplitude_hz"],
        csv_rows,
    )
    sec.add(out.csv_note("frequencies.csv"))
    return sec, summary


def _exact_single(chain: Chain, tr: Trajectory) -> float:
    """Exact frequency (Hz) of a single pendulum swinging with the run's amplitude."""
    f0 = small_angle_frequencies(coefficients(chain))[0]
    k2 = math.sin(abs(tr.theta[0, 0]) / 2) ** 2
    return float(f0 * math.pi / (2 * ellipk(k2)))


# -- (h) friction -----------------------------------------------------------------------------
def _scaled(chain: Chain, factor: float, name: str) -> Chain:
    links = tuple(
        replace(link, masses=tuple(replace(q, mass=q.mass * factor) for q in link.masses))
        for link in chain.links
    )
    return replace(chain, links=links, name=name)


def _amplitude(tr: Trajectory, window: float = 1.5) -> float:
    """Largest |θ1| (deg) in the last ``window`` s of the run."""
    return float(np.degrees(np.max(np.abs(tr.theta[tr.t >= tr.t[-1] - window, 0]))))


def section_friction(out: Out, tab: PrintedTable) -> tuple[Section, list[dict[str, Any]]]:
    """Runs with joint friction: matched kinematics need matched torques.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    tab : PrintedTable
        Table 3.2 (its three single pendulums).

    Returns
    -------
    tuple of (Section, list of dict of str to object)
        The section and one record per run: its friction, total mass (g), KMC scale
        against system 2, end amplitude (deg) and max |Δθ| (rad) against system 2 with
        viscous friction.
    """
    out.progress("chains: friction runs")
    sec = Section("Friction: matched kinematics need matched torques", id="chains-friction")
    sec.add(
        units_line(
            f"angles in degrees, time in s; viscous joint friction c = {VISCOUS:g} "
            f"N·m·s/rad; bearing friction torque μ = {BEARING_ARM * 1e3:g} mm × "
            "weight (N·m); amplitude = largest |θ| in the last 1.5 s (deg)."
        )
    )
    sec.add(
        para(
            "The thesis's physical pendulums lost amplitude at slightly different rates "
            "(§3.1.3.2): matched KMCs give matched motion only if the torques are matched "
            "too (scaled by the same factor as the KMCs). Three computed experiments from "
            "90°: (1) the same viscous friction on Table 3.2 systems 1-3, whose KMCs match "
            "with scale 1, keeps them together; (2) system 2 with every mass doubled has "
            "twice the KMCs (passively matched), so the same c damps it half as fast, and "
            "2c restores the match; (3) a bearing friction proportional to each system's "
            "weight (47-81 g) differs between systems, so their amplitudes drift apart "
            "although their KMCs match."
        )
    )
    s1, s2, s3 = tab.systems
    heavy = _scaled(s2, 2.0, "system 2, masses ×2")
    visc, visc2 = TorqueModel(viscous=(VISCOUS,)), TorqueModel(viscous=(2 * VISCOUS,))
    viscous_runs = [run(c, [90.0], f"{c.name}, c", visc) for c in (s2, s1, s3)]
    viscous_runs += [
        run(heavy, [90.0], "system 2 masses ×2, c", visc),
        run(heavy, [90.0], "system 2 masses ×2, 2c", visc2),
    ]
    bearing_runs = [
        run(
            c,
            [90.0],
            f"{c.name}, bearing",
            TorqueModel(coulomb=(BEARING_ARM * c.total_mass * c.gravity,)),
        )
        for c in (s2, s1, s3)
    ]
    passive = run(s2, [90.0], f"{s2.name}, no friction")
    sec.add(
        out.figure(
            "friction_viscous.png",
            plots.overlay_figure([passive] + viscous_runs, title="Same viscous joint friction"),
            "Viscous friction: systems 1-3 stay together; the doubled-mass twin needs doubled "
            "friction to match.",
        )
    )
    sec.add(
        out.figure(
            "friction_viscous_difference.png",
            plots.difference_figure(
                viscous_runs, title="Difference from system 2 with viscous friction c"
            ),
            "Angle difference from Table 3.2 system 2 with friction c.",
        )
    )
    sec.add(
        out.figure(
            "friction_bearing.png",
            plots.overlay_figure(
                [passive] + bearing_runs, title="Bearing friction proportional to weight"
            ),
            "Load-dependent bearing friction: heavier systems lose amplitude faster.",
        )
    )
    ref = viscous_runs[0]
    rows, summary = [], []
    for tr, model, chain in (
        [(passive, "none", s2)]
        + [(t, "viscous", c) for t, c in zip(viscous_runs, (s2, s1, s3, heavy, heavy), strict=True)]
        + [(t, "bearing", c) for t, c in zip(bearing_runs, (s2, s1, s3), strict=True)]
    ):
        cmp = compare_chains(s2, chain, passive=True)
        rec = {
            "run": tr.name,
            "friction": model,
            "total_mass_g": chain.total_mass * 1e3,
            "kmc_scale": 1 / cmp.scale,
            "amplitude_deg": _amplitude(tr),
            "max_abs_diff_vs_viscous_ref_rad": float(np.max(np.abs(tr.theta - ref.theta))),
        }
        summary.append(rec)
        rows.append(
            [
                rec["run"],
                model,
                rec["total_mass_g"],
                rec["kmc_scale"],
                rec["amplitude_deg"],
                f"{rec['max_abs_diff_vs_viscous_ref_rad']:.3g}",
            ]
        )
    sec.add(
        table(
            [
                "run",
                "friction",
                "total mass (g)",
                "KMC scale vs system 2",
                "amplitude at 12 s (deg)",
                "max |Δθ| vs system 2 with c (rad)",
            ],
            rows,
            caption="Computed friction runs",
            digits=4,
        )
    )
    _traj_csv(out, "sim_friction.csv", [passive] + viscous_runs + bearing_runs)
    out.csv("friction.csv", list(summary[0]), [list(r.values()) for r in summary])
    sec.add(out.csv_note("sim_friction.csv", "friction.csv"))
    return sec, summary


# -- the chapter ------------------------------------------------------------------------------
def _overview() -> Markup:
    return Markup(
        para(
            "Reproduction of thesis section 3.1 (passive kinematic synchronisation of rotating "
            "chains). The system files in passym/examples/chains hold the parameters exactly as "
            "printed in Tables 3.2 and 3.3; every other number is computed by passym unless it is "
            "marked \u201cprinted\u201d (highlighted in yellow; computed values in green)."
        )
        + bullet_list(
            [
                "Angles are absolute, from the downward vertical, counter-clockwise positive.",
                "KMC names: M i,j (inertia, g·cm²), G i (gravity, g·cm, without g).",
            ]
        )
    )


def build(out_root: Path, progress: Progress | None = None) -> Chapter:
    """Compute the chains chapter into ``out_root/chains`` and return it.

    Parameters
    ----------
    out_root : pathlib.Path
        The report folder; the chapter's files go to ``out_root/chains``.
    progress : callable, optional
        ``progress(message)`` called at each stage.

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (tables, checks, typo diagnosis,
        pairwise comparison, independence, designs, simulations, frequencies, friction).
    """
    out = Out(Path(out_root), progress or (lambda _msg: None))
    tables = load_printed_tables()
    t32, t33 = (next(t for t in tables if t.key == k) for k in ("table3_2", "table3_3"))
    chapter = Section("Rotating chains (thesis §3.1)", [_overview()], id="chains")
    summary: dict[str, Any] = {"tables": {}}
    for tab in (t32, t33):
        sec, s = section_table(out, tab, tab.title)
        chapter.subsections.append(sec)
        summary["tables"][tab.key] = s
    sec, s, diagnoses = section_check(out, tables)
    chapter.subsections.append(sec)
    summary.update(s)
    corrected = {}
    for name, diagnosis in diagnoses.items():
        chain = next(c for t in tables for c in t.systems if c.name == name)
        fixed = diagnosis.corrected(chain)
        if fixed is not None:
            corrected[name] = fixed
            slugname = next(
                f for t in tables for f, c in zip(t.files, t.systems, strict=True) if c is chain
            )
            out.chain(
                fixed,
                slugname.replace(".toml", "_corrected.toml"),
                f"{name} with the typo diagnosed by `passym reproduce` corrected.",
            )
    s33_1 = corrected.get(t33.systems[0].name)
    groups = [(t32.label, list(t32.systems)), (t33.label, list(t33.systems))]
    if s33_1 is not None:
        groups.append((t33.label + " (corrected)", [s33_1, t33.systems[1]]))
    sec, summary["pairwise"] = section_pairwise(out, groups)
    chapter.subsections.append(sec)
    sec, summary["independence"] = section_independence(out)
    chapter.subsections.append(sec)
    out.progress("chains: designing matched systems")
    sets = [design_set(out, t32, 1), design_set(out, t33, 1)]
    sec, summary["designs"] = section_designs(out, sets)
    chapter.subsections.append(sec)

    out.progress("chains: simulating (first run compiles the integrator)")
    runs32 = [run(c, [90.0]) for c in t32.systems] + [run(c, [90.0]) for c in sets[0].chains]
    ref32 = runs32[1]
    double = {
        "printed1": run(t33.systems[0], [90.0, 0.0]),
        "printed2": run(t33.systems[1], [90.0, 0.0]),
    }
    if s33_1 is not None:
        double["corrected1"] = run(s33_1, [90.0, 0.0])
    design_double = [run(c, [90.0, 0.0]) for c in sets[1].chains]
    sec, summary["simulations"] = section_motion(out, (runs32, ref32), double, design_double)
    chapter.subsections.append(sec)
    freq_runs = (
        [(c, t) for c, t in zip(list(t32.systems) + sets[0].chains, runs32, strict=True)]
        + [(t33.systems[0], double["printed1"]), (t33.systems[1], double["printed2"])]
        + ([(s33_1, double["corrected1"])] if s33_1 is not None else [])
        + list(zip(sets[1].chains, design_double, strict=True))
    )
    sec, summary["frequencies"] = section_frequencies(out, freq_runs)
    chapter.subsections.append(sec)
    sec, summary["friction"] = section_friction(out, t32)
    chapter.subsections.append(sec)
    summary["corrected"] = {k: v.name for k, v in corrected.items()}
    summary["files"] = list(out.written)
    return Chapter("chains", chapter, summary, list(out.written))
