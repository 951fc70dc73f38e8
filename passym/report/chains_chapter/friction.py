"""Section (h): joint friction, and why matched systems still drift apart."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ...chains.compare import compare_chains
from ...chains.model import Chain
from ...chains.printed import (
    PrintedTable,
)
from ...chains.simulate import Trajectory
from ...chains.torques import TorqueModel
from ...plots import chains as plots
from ..html import Section, para, table
from ..html import units as units_line
from .common import BEARING_ARM, VISCOUS, Out, run, traj_csv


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
    traj_csv(out, "sim_friction.csv", [passive] + viscous_runs + bearing_runs)
    out.csv("friction.csv", list(summary[0]), [list(r.values()) for r in summary])
    sec.add(out.csv_note("sim_friction.csv", "friction.csv"))
    return sec, summary
