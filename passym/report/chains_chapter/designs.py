"""Section (e): chains designed with the KMCs of a printed system."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np

from ...chains.design import design_matched
from ...chains.io import save_chain
from ...chains.model import Chain
from ...chains.printed import (
    PrintedTable,
)
from ...plots import chains as plots
from ..html import Markup, Section, code, para, table
from ..html import units as units_line
from .common import DESIGN_COUNT, DESIGN_K, DESIGN_SEED, PARAM_HEADER, ROUND_TO, Out, params_rows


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
        f = out.save(
            save_chain,
            ch,
            f"designs/{tab.key}_design{j}.toml",
            comment + f"Max relative KMC residual {d.max_residual:.3g} (unrounded).",
        )
        fr = out.save(
            save_chain,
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
            params = "; ".join(f"{r[2]} = {r[3]:.4g} g at {r[5]:.4g} cm" for r in params_rows(ch))
            params_r = "; ".join(f"{r[2]} = {r[3]:.1f} g at {r[5]:.1f} cm" for r in params_rows(rc))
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
            csv_rows += [[rec["name"], "designed"] + r[1:] for r in params_rows(ch)]
            csv_rows += [[rec["name"], "rounded"] + r[1:] for r in params_rows(rc)]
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
        ["design", "version", *PARAM_HEADER[1:]],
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
