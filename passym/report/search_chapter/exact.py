"""The search chapter's exact-match part: the algebra's exact match, which brute force misses."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ...walkers.model import Walker
from ..cells import computed
from ..html import Cell, Markup, Section, code, para
from .common import METHOD, SEED, Out, as_float

__all__ = ["exact_match_section"]


def exact_match_section(
    sec: Section,
    out: Out,
    base: Walker,
    exact: Walker,
    space: Any,
    df: pd.DataFrame,
    obj: pd.DataFrame,
    ref: Any,
) -> dict[str, Any]:
    """Add the exact match's subsection to ``sec``: the match against the search's nearest.

    Parameters
    ----------
    sec : passym.report.html.Section
        The brute-force section.
    out : Out
        Where the tables go.
    base : passym.walkers.model.Walker
        The base walker.
    exact : passym.walkers.model.Walker
        Its exact asymmetric match (``asymmetric.toml``).
    space : passym.walkers.space.Space
        The search space.
    df : pandas.DataFrame
        The search's records.
    obj : pandas.DataFrame
        Their objectives (:func:`passym.walkers.search.objective_frame`).
    ref : passym.walkers.search.Reference
        The base walker's gait.

    Returns
    -------
    dict
        ``kmc_residual``, ``gait_distance``, ``in_space``, ``nearest_candidate_distance``
        (unit cube) and ``fraction_within_kmc``.
    """
    from ...walkers import search as S
    from ...walkers.compare import compare_walkers
    from ...walkers.space import space_from_dict

    n = len(df)
    xsp = space_from_dict(space.raw, exact, source="asymmetric.toml")
    xv = xsp.base_values()
    ce = compare_walkers(base, exact)
    xrow = S.evaluate_points(
        base, space, np.array([-1]), xv[None], seed=SEED, method=METHOD, reference=ref
    ).iloc[0]
    u = space.to_unit(df[space.names].to_numpy(float))
    ux = space.to_unit(xv[None])[0]
    dist = np.sqrt(np.sum((u - ux) ** 2, axis=1)) if n else np.zeros(0)
    near = int(np.argmin(dist)) if n else -1
    kres = obj["kmc"].to_numpy(float)
    best_k = int(np.argmin(kres)) if n else -1
    in_box = bool(np.all((ux >= 0) & (ux <= 1)))
    frac = {
        f"{t:g}": float(np.mean(kres <= t)) if n else math.nan for t in (0.06, 0.02, 0.01, 0.001)
    }
    xsec = sec.sub("An exact match exists, which brute force rarely hits", id="search-exact")
    xsec.add(
        para(
            Markup(
                f"The KMC algebra (thesis §3.2.1, {code('passym.walkers.match')}) gives an asymmetric "
                f"walker whose every coefficient equals the base walker's: {code('asymmetric.toml')}, "
                f"inside this search space ({'yes' if in_box else 'no'}: at unit-cube position "
                + ", ".join(f"{v:.3f}" for v in ux)
                + "). It walks exactly like the base walker "
                f"(KMC residual {ce.max_rel_diff:.1e}; evaluated by the same search code: gait "
                f"distance {as_float(xrow['gait_distance']):.1e}, "
                f"{'stable' if xrow['stable'] else 'not stable'}). The walkers that match exactly "
                "form a thin set of lower dimension than the 7 free parameters (the moment conditions "
                "fix all but a few combinations), so it has zero volume: random or Sobol points land "
                "only near it, and the nearer one wants to land, the more points it takes (the "
                "fraction of candidates within a KMC residual ε falls fast with ε, below). Solving "
                "the algebra, or a local optimiser such as the space file's CMA-ES, reaches it "
                "directly."
            )
        )
    )
    xrows = [
        [
            "exact match (asymmetric.toml)",
            "algebra",
            computed(ce.max_rel_diff),
            computed(as_float(xrow["gait_distance"])),
            bool(xrow["stable"]),
            0.0,
        ],
        [
            f"closest candidate in parameter space (#{int(df.iloc[near]['index'])})" if n else "—",
            "search",
            computed(as_float(df.iloc[near]["kmc_residual"]) if n else math.nan),
            computed(as_float(df.iloc[near]["gait_distance"]) if n else math.nan),
            bool(df.iloc[near]["stable"]) if n else False,
            float(dist[near]) if n else math.nan,
        ],
        [
            f"lowest KMC residual found (#{int(df.iloc[best_k]['index'])})" if n else "—",
            "search",
            computed(float(kres[best_k]) if n else math.nan),
            computed(as_float(df.iloc[best_k]["gait_distance"]) if n else math.nan),
            bool(df.iloc[best_k]["stable"]) if n else False,
            float(dist[best_k]) if n else math.nan,
        ],
    ]
    xsec.add(
        out.table(
            "exact_vs_search.csv",
            [
                "walker",
                "found by",
                Cell("KMC residual (fraction)", "computed"),
                Cell("gait distance (fraction)", "computed"),
                "stable",
                "distance from the exact match (unit cube)",
            ],
            xrows,
            caption="The exact match against the search's closest candidates",
            digits=4,
        )
    )
    xsec.add(
        out.table(
            "kmc_residual_fractions.csv",
            [
                "KMC residual at most",
                Cell("fraction of the candidates", "computed"),
                Cell("candidates", "computed"),
            ],
            [[f"{100 * float(t):g} %", v, int(round(v * n)) if n else 0] for t, v in frac.items()],
            caption=f"How often {n} brute-force candidates come near the "
            "coefficients of the base walker",
            digits=4,
        )
    )
    return {
        "kmc_residual": ce.max_rel_diff,
        "gait_distance": as_float(xrow["gait_distance"]),
        "in_space": in_box,
        "nearest_candidate_distance": float(dist[near]) if n else None,
        "fraction_within_kmc": frac,
    }
