"""The algebra of symmetrising: leg moments, the exact least-mass answer, what it needs.

See :mod:`passym.walkers.symmetrize` for the reasoning (equal L, S1 = Σ m a, S2 = Σ m a²).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import linprog, minimize

from ..kmc import leg_moments
from ..match import matching_analysis
from ..model import LEFT, RIGHT, Walker, other
from .options import Added
from .ranges import AddRange, LiftRange

__all__ = ["LP_GRID", "analyse_needs", "exact_masses", "matching_conditions", "moments_of"]

LP_GRID = 401  #: candidate positions per allowed range in the exact (linear) programme


def moments_of(walker: Walker) -> dict[str, Any]:
    """Each leg's moments (:func:`passym.walkers.kmc.leg_moments`).

    Parameters
    ----------
    walker : Walker

    Returns
    -------
    dict
        Side to ``L``, ``m``, ``S1``, ``S2``, ``C`` (SI).
    """
    return {s: leg_moments(walker.leg(s)) for s in (LEFT, RIGHT)}


def matching_conditions(walker: Walker) -> dict[str, Any]:
    """The matching conditions' relative differences (``"L_l = L_r"``...).

    Parameters
    ----------
    walker : Walker

    Returns
    -------
    dict of str to float
        See :func:`passym.walkers.match.matching_analysis`.
    """
    ma = matching_analysis(walker)
    return {k: float(v) for k, v in ma.conditions.items()}


def exact_masses(
    walker: Walker, adds: list[AddRange], lengths: dict[str, Any]
) -> tuple[list[Added] | None, str]:
    """Least added mass making S1 and S2 equal (a linear programme over positions).

    Parameters
    ----------
    walker : Walker
    adds : list of AddRange
        Where masses may go.
    lengths : dict of str to float
        Side to leg length after the lift (m).

    Returns
    -------
    tuple of (list of Added or None, str)
        The masses (empty: none needed), or None and why there is no exact answer.
    """
    mo = moments_of(walker)
    N1 = mo[RIGHT]["S1"] - mo[LEFT]["S1"]  # the left leg must gain N1 relative to the right
    N2 = mo[RIGHT]["S2"] - mo[LEFT]["S2"]
    if abs(N1) <= 1e-12 * max(abs(mo[LEFT]["S1"]), 1e-12) and abs(N2) <= 1e-12 * max(
        abs(mo[LEFT]["S2"]), 1e-12
    ):
        return [], "the legs' S1 and S2 are already equal: no mass is needed"
    grids: list[np.ndarray] = []
    sgn: list[np.ndarray] = []
    side: list[str] = []
    for r in adds:
        hi = min(r.upper, lengths[r.side])
        if hi < r.lower:
            continue
        grid = np.unique(
            np.concatenate((np.linspace(r.lower, hi, LP_GRID), _star(N1, N2, r.side, r.lower, hi)))
        )
        grids.append(grid)
        sgn.append(np.full(grid.size, 1.0 if r.side == LEFT else -1.0))
        side += [r.side] * grid.size
    if not grids:
        return None, "no allowed position lies on the leg"
    a = np.concatenate(grids)
    s = np.concatenate(sgn)
    A = np.vstack((s * a, s * a * a))
    sc = np.array([max(abs(N1), 1e-9), max(abs(N2), 1e-9)])
    lp = linprog(
        np.ones(a.size),
        A_eq=A / sc[:, None],
        b_eq=np.array([N1, N2]) / sc,
        bounds=(0, None),
        method="highs",
    )
    if lp.status != 0:
        return None, "no masses at the allowed positions give both legs the same S1 and S2"
    sup = np.flatnonzero(lp.x > 1e-10 * max(lp.x.max(), 1e-300))
    # solve the support exactly (one mass: from S1 and S2 alone; two: a 2x2 system)
    if sup.size == 1:
        k = sup[0]
        m = (s[k] * N1) ** 2 / (s[k] * N2)
        at = (s[k] * N2) / (s[k] * N1)
        return [Added(side[k], float(m), float(at))], ""
    sup = sup[np.argsort(-lp.x[sup])][:2]
    sides = [side[k] for k in sup]
    sg = s[sup]
    rng = [_range_of(adds, side[k], a[k], lengths) for k in sup]

    def masses(pos: np.ndarray) -> np.ndarray:
        M = np.vstack((sg * pos, sg * pos * pos))
        try:
            return np.linalg.solve(M, np.array([N1, N2]))
        except np.linalg.LinAlgError:
            return np.full(2, np.inf)

    def total(pos: np.ndarray) -> float:
        ms = masses(pos)
        return float(np.sum(ms)) if np.all(np.isfinite(ms)) and np.all(ms >= 0) else 1e300

    # the grid's two positions, then the best positions near them (continuous)
    pos = a[sup].astype(float)
    best = minimize(
        total, pos, method="L-BFGS-B", bounds=rng, options={"ftol": 1e-15, "gtol": 1e-12}
    )
    if best.fun < total(pos):
        pos = np.clip(best.x, [r[0] for r in rng], [r[1] for r in rng])
    ms = masses(pos)
    if not (np.all(np.isfinite(ms)) and np.all(ms >= 0)):
        ms, pos = lp.x[sup], a[sup]
    return [Added(sd, float(m), float(p)) for sd, m, p in zip(sides, ms, pos, strict=True)], ""


def _range_of(
    adds: list[AddRange], side: str, at: float, lengths: dict[str, Any]
) -> tuple[float, float]:
    for r in adds:
        hi = min(r.upper, lengths[r.side])
        if r.side == side and r.lower - 1e-12 <= at <= hi + 1e-12:
            return (r.lower, hi)
    return (at, at)


def _star(N1: float, N2: float, side: str, lo: float, hi: float) -> np.ndarray:
    """The single-mass position ΔS2/ΔS1 for ``side`` when it lies in [lo, hi]."""
    d1, d2 = (N1, N2) if side == LEFT else (-N1, -N2)
    if d1 > 0 and d2 > 0 and lo <= d2 / d1 <= hi:
        return np.array([d2 / d1])
    return np.zeros(0)


def analyse_needs(
    walker: Walker, adds: list[AddRange], lifts: list[LiftRange], max_added: float
) -> tuple[dict[str, float], list[str]]:
    """What the legs need to be equal, and what the algebra says about the allowed ranges.

    Parameters
    ----------
    walker : Walker
    adds : list of AddRange
        Where masses may go.
    lifts : list of LiftRange
        Allowed leg-length changes.
    max_added : float
        Cap on the added mass (kg).

    Returns
    -------
    tuple of (dict of str to float, list of str)
        Left minus right differences (:attr:`SymmetrizeResult.needs`) and the notes.
    """
    mo = moments_of(walker)
    dL = mo[LEFT]["L"] - mo[RIGHT]["L"]
    d1 = mo[LEFT]["S1"] - mo[RIGHT]["S1"]
    d2 = mo[LEFT]["S2"] - mo[RIGHT]["S2"]
    needs = {
        "L_l - L_r": dL,
        "S1_l - S1_r": d1,
        "S2_l - S2_r": d2,
        "m_l - m_r": mo[LEFT]["m"] - mo[RIGHT]["m"],
        "C_l - C_r": mo[LEFT]["C"] - mo[RIGHT]["C"],
    }
    notes = [
        (
            f"exact symmetry needs equal L, S1 = Σ m a and S2 = Σ m a² per leg; now "
            f"L_l − L_r = {dL * 100:+.4g} cm, S1_l − S1_r = {d1:+.4g} kg·m, "
            f"S2_l − S2_r = {d2:+.4g} kg·m² (leg masses {mo[LEFT]['m']:.4g} and "
            f"{mo[RIGHT]['m']:.4g} kg)"
        )
    ]
    if abs(needs["C_l - C_r"]) > 1e-12:
        notes.append(
            f"the legs' across moments differ (C_l − C_r = {needs['C_l - C_r']:+.4g} "
            "kg·m): on-axis masses cannot change C, so no exact fix exists"
        )
    for side in (LEFT, RIGHT):
        o = other(side)
        g1 = mo[o]["S1"] - mo[side]["S1"]
        g2 = mo[o]["S2"] - mo[side]["S2"]
        rngs = [r for r in adds if r.side == side]
        allowed = (
            " (allowed: " + ", ".join(f"{r.lower:g}..{r.upper:g} m" for r in rngs) + ")"
            if rngs
            else " (not allowed by --add)"
        )
        if abs(g1) < 1e-12 and abs(g2) < 1e-12:
            continue
        if g1 <= 0 or g2 <= 0:
            what = (
                "heavier"
                if g1 <= 0 and g2 <= 0
                else "too heavy near the hip (its S1 is larger)"
                if g1 <= 0
                else "too heavy far out (its S2 is larger)"
            )
            notes.append(
                f"{side} leg{allowed}: it would need S1 {g1:+.4g} kg·m and S2 "
                f"{g2:+.4g} kg·m², but adding mass only increases S1 and S2: it is "
                f"already {what}, so adding to the {side} leg alone cannot make the "
                f"legs equal"
                + (
                    f" — add to the {o} leg instead"
                    if g1 <= 0 and g2 <= 0
                    else f" — add to both legs (the {o} leg "
                    + ("near its hip" if g1 <= 0 else "far out")
                    + ")"
                )
            )
            continue
        r = g2 / g1
        m = g1 * g1 / g2
        txt = (
            f"{side} leg{allowed}: needs S1 +{g1:.4g} kg·m and S2 +{g2:.4g} kg·m²: one "
            f"{m:.4g} kg mass at {r:.4g} m from the hip does both, the least mass that can "
            f"(Cauchy-Schwarz: Σ m ≥ (Σ m a)²/Σ m a²)"
        )
        if rngs and not any(rr.lower <= r <= rr.upper for rr in rngs):
            txt += (
                f"; but {r:.4g} m is outside the allowed positions, and masses within "
                "them have ΔS2/ΔS1 within the range, so no masses on this leg alone match "
                "both moments"
            )
        if m > max_added:
            txt += f"; more than --max-added ({max_added:.4g} kg)"
        notes.append(txt)
    if abs(dL) > 1e-12:
        short = RIGHT if dL > 0 else LEFT
        ok = [
            r
            for r in lifts
            if (r.side == short and r.lower <= abs(dL) <= r.upper)
            or (r.side == other(short) and r.lower <= -abs(dL) <= r.upper)
        ]
        notes.append(
            f"the legs differ in length by {abs(dL) * 100:.4g} cm: no mass layout can "
            "fix that (L = M1,2/G2 is a KMC ratio); "
            + (
                f"a {abs(dL) * 100:.4g} cm lift under the {short} foot (or shortening "
                f"the {other(short)} leg) can"
                + ("" if ok else ", but the --leg-length range does not allow it")
            )
        )
    return needs, notes
