"""Section 2 of the search chapter: the symmetry prescription for a lighter right leg."""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

from ...chains.model import PointMass
from ...walkers.io import save_walker
from ...walkers.model import LEFT, RIGHT, Leg, Walker
from ..cells import computed, percent
from ..html import Cell, Markup, Section, bullet_list, code, para
from ..html import units as units_line
from .common import PROSTHESIS_FACTOR, SYM_CLI, SYM_SCENARIOS, Out, as_float

__all__ = ["prosthetic_walker", "section_symmetrize"]


def prosthetic_walker(base: Walker, factor: float = PROSTHESIS_FACTOR) -> Walker:
    """``base`` with every right-leg point mass scaled by ``factor`` (a lighter prosthesis).

    Parameters
    ----------
    base : passym.walkers.model.Walker
        The symmetric walker.
    factor : float, optional
        Scale of the right leg's point masses (dimensionless); their positions are kept.

    Returns
    -------
    passym.walkers.model.Walker
        The walker with the lighter right leg, renamed accordingly.
    """
    r = base.right
    leg = Leg(r.length, tuple(PointMass(p.mass * factor, p.along, p.across) for p in r.masses))
    return replace(base, right=leg, name=f"prosthetic walker (right leg masses × {factor:g})")


def _walker_rows(w: Walker) -> list[list[object]]:
    rows: list[list[object]] = [[w.name, "hip", "", w.hip_mass, 0.0, ""]]
    for side in (LEFT, RIGHT):
        leg = w.leg(side)
        for k, p in enumerate(leg.masses, start=1):
            rows.append([w.name, f"{side} leg", f"mass {k}", p.mass, p.along, leg.length])
    return rows


def section_symmetrize(out: Out, base: Walker) -> tuple[Section, dict[str, Any]]:
    """Prescribe added masses that make the prosthetic walker symmetric, and report them.

    Parameters
    ----------
    out : Out
    base : passym.walkers.model.Walker
        The symmetric walker whose right leg is made lighter (:func:`prosthetic_walker`).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its JSON-ready summary: the prosthetic walker's file and, for each
        scenario of :data:`SYM_SCENARIOS`, the options (added masses in kg at m from the
        hip, asymmetries before and after).
    """
    from ...walkers.symmetrize import parse_add, symmetrize

    out.progress("search: symmetry prescription")
    pw = prosthetic_walker(base)
    sec = Section("Symmetry prescription: a walker with a lighter right leg", id="search-sym")
    sec.add(
        units_line(
            "masses in kg, positions in m from the hip along the leg, leg lengths "
            "in m; S1 = Σ m a in kg·m, S2 = Σ m a² in kg·m²; asymmetries of the "
            "walker's own limit cycle, left vs right, in % (eq. 3.29, "
            "(L − R)/(0.5 (L + R)))."
        )
    )
    rel_p = out.save(
        save_walker,
        pw,
        "prosthetic.toml",
        f"base.toml with the right leg's point masses × {PROSTHESIS_FACTOR:g} "
        "(a lighter prosthesis), made by passym's report",
    )
    sec.add(
        para(
            Markup(
                f"A prosthetic leg is lighter than the sound one. The walker here is "
                f"{code('base.toml')} with the right leg's masses reduced to "
                f"{100 * PROSTHESIS_FACTOR:g} % ({code(rel_p)}). "
                f"{code('passym.walkers.symmetrize.symmetrize')} (CLI: "
                f"{code(SYM_CLI)}) "
                "lists the added point masses that make its left and right steps equal, least added "
                "mass first: first the algebra (equal leg length L and moments S1, S2 on both legs "
                "make the walker walk exactly like a symmetric one; a single mass m = ΔS1²/ΔS2 at "
                "ΔS2/ΔS1 is the least that does it), then, where the allowed places make that "
                "impossible, the dynamics (equal steps without equal moments) or the closest the "
                "places allow."
            )
        )
    )
    sec.add(
        out.table(
            "prosthetic_walker.csv",
            ["walker", "body", "point mass", "mass (kg)", "from the hip (m)", "leg length (m)"],
            _walker_rows(base) + _walker_rows(pw),
            caption="The base walker and the prosthetic walker (inputs)",
        )
    )
    rows: list[list[object]] = []
    data: dict[str, Any] = {"walker": rel_p, "factor": PROSTHESIS_FACTOR, "scenarios": []}
    before = None
    for k, (label, adds) in enumerate(SYM_SCENARIOS, start=1):
        t0 = time.perf_counter()
        res = symmetrize(pw, [parse_add(a) for a in adds])
        secs = time.perf_counter() - t0
        before = res.before
        sc: dict[str, Any] = {
            "label": label,
            "add": list(adds),
            "seconds": secs,
            "message": res.message,
            "analysis": list(res.analysis),
            "before": res.before,
            "options": [],
        }
        sub = sec.sub(f"Masses allowed: {label}", id=f"search-sym-{k}")
        sub.add(
            para(
                Markup(
                    "Allowed: "
                    + ", ".join(code(f'--add "{a}"') for a in adds)
                    + f". Result: {res.message}."
                )
            )
        )
        sub.add(bullet_list([f"algebra: {n}" for n in res.analysis]))
        for j, o in enumerate(res.options, start=1):
            fname = f"symmetrized_{k}_option_{j}.toml"
            added = "; ".join(f"{a.mass:.4g} kg at {a.at:.4g} m ({a.side})" for a in o.added)
            rel = out.save(
                save_walker,
                o.walker,
                fname,
                f"prosthetic walker symmetrised, scenario {k} ({label}), option "
                f"{j} ({o.kind}): {added or 'no mass'}\nasymmetry after: step "
                f"length {o.asym_length:+.3e}, step time {o.asym_time:+.3e}",
            )
            cond = o.conditions
            remaining = (
                ", ".join(f"{c} off by {v:.2%}" for c, v in cond.items() if v > 1e-6)
                or "none (exact)"
            )
            rows.append(
                [
                    k,
                    j,
                    o.kind,
                    added or "—",
                    computed(o.total_added),
                    computed(percent(res.before["asym_length"])),
                    computed(percent(o.asym_length)),
                    computed(percent(res.before["asym_time"])),
                    computed(percent(o.asym_time)),
                    o.stable,
                    o.symmetric,
                    remaining,
                    o.explanation,
                    rel,
                ]
            )
            sc["options"].append({**o.to_dict(), "file": rel, "remaining": remaining})
        data["scenarios"].append(sc)
    if before is not None:
        sec.add(
            para(
                f"Before: the prosthetic walker's own gait limps, step-length asymmetry "
                f"{percent(before['asym_length'])} and step-time asymmetry "
                f"{percent(before['asym_time'])}, "
                f"{'stable' if before['stable'] else 'unstable'} (max |λ| "
                f"{as_float(before['max_multiplier']):.3g}); {before['note']}."
            )
        )
        data["before"] = before
    tab = out.table(
        "symmetrize_options.csv",
        [
            "scenario",
            "option",
            "kind",
            "added masses",
            Cell("total added (kg)", "computed"),
            "length asym. before",
            Cell("length asym. after", "computed"),
            "time asym. before",
            Cell("time asym. after", "computed"),
            "stable",
            "symmetric (< 0.1 %)",
            "remaining L/S1/S2 differences",
            "why",
            "walker file",
        ],
        rows,
        caption="Options, least added mass first within each scenario (computed)",
        digits=4,
    )
    sec.add(tab)
    sec.add(
        bullet_list(
            [
                "exact: equal L, S1 and S2 on both legs. The walker's coefficients are those of a "
                "symmetric walker, so it walks exactly symmetrically (asymmetry at round-off).",
                "steps: equal step lengths and times, solved numerically, with the moments still "
                "different. The legs swing differently, so the joint angles differ left to right.",
                "closest: no mass within the allowed places can give the light leg both the S1 and "
                "the S2 it lacks (a mass at a adds S2/S1 = a, so the places bound the ratio), and "
                "the dynamics cannot equalise both step length and time either. The least asymmetry "
                "they allow is reported.",
            ]
        )
    )
    return sec, data
