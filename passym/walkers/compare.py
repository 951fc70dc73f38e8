"""Compare the coefficients of two walkers: will they walk alike?

Two walkers walk the same angles in time (every step's duration, every state) when their
slopes agree and their coefficients agree, both stance chains' (see
:mod:`passym.walkers.kmc`) — up to one common factor for passive walkers, since multiplying
every coefficient by one factor changes nothing. Gravity folds into the G's: G is compared as
g·G, scaled to walker A's g.

Relative difference of a pair ``a``, ``b``: ``|a − b| / max(|a|, |b|)`` (0 when both are 0);
an off-axis partner (``L.M1,2s``, ``L.G1c`` …) is measured against the magnitude of its pair,
as in :mod:`passym.chains.compare`. The slope is compared by its relative difference too and
counts in the verdict (a walker on another slope never walks the same).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..chains.compare import best_common_scale, rel_diff
from .kmc import has_off_axis, independent_names, kmc_values, relation_residuals
from .model import Walker


@dataclass(frozen=True)
class WalkerKmcDiff:
    """One coefficient of a :class:`WalkerComparison`.

    Attributes
    ----------
    name : str
        Coefficient name, e.g. ``"L.M1,1"`` (see :func:`passym.walkers.kmc.coefficient_names`).
    a, b : float
        Its values for walkers A and B (kg·m² for M, kg·m for G; B unscaled, G without g).
    rel_diff : float
        Relative difference after gravity folding and B's common scale (dimensionless).
    independent : bool
        Whether the coefficient belongs to :func:`passym.walkers.kmc.independent_names`.
    """

    name: str
    a: float
    b: float
    rel_diff: float
    independent: bool


@dataclass(frozen=True)
class WalkerComparison:
    """Outcome of :func:`compare_walkers`; ``b`` values are reported before scaling.

    Attributes
    ----------
    matched : bool
        Whether every relative difference, the slope's included, is within ``tol``.
    scale : float
        Common factor applied to B's coefficients (1 when not ``passive``).
    max_rel_diff : float
        Largest relative difference (coefficients and slope; dimensionless).
    tol : float
        Tolerance on the relative differences.
    passive : bool
        Whether a common scale was allowed (passive walkers).
    slope_a, slope_b : float
        The walkers' slopes (rad).
    slope_rel_diff : float
        Relative difference of the slopes.
    rows : tuple of WalkerKmcDiff
        One row per coefficient, in :func:`passym.walkers.kmc.coefficient_names` order.
    notes : tuple of str
        Remarks: gravity folding, scaling, differing slopes, violated relations.
    """

    matched: bool
    scale: float
    max_rel_diff: float
    tol: float
    passive: bool
    slope_a: float
    slope_b: float
    slope_rel_diff: float
    rows: tuple[WalkerKmcDiff, ...]
    notes: tuple[str, ...] = field(default=())

    @property
    def worst(self) -> str:
        """Name of the coefficient (or ``slope``) with the largest relative difference.

        Returns
        -------
        str
            A coefficient name, or ``"slope"``.
        """
        cands = [(r.rel_diff, r.name) for r in self.rows] + [(self.slope_rel_diff, "slope")]
        return max(cands, key=lambda c: c[0])[1]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form, with the units of the M and G coefficients.

        Returns
        -------
        dict of str to Any
            The fields, ``worst``, ``slope`` (``a``, ``b`` in rad and ``rel_diff``),
            ``units`` and ``kmc`` (per coefficient ``a``, ``b``, ``rel_diff``,
            ``independent``).
        """
        return {
            "matched": self.matched,
            "scale": self.scale,
            "max_rel_diff": self.max_rel_diff,
            "worst": self.worst,
            "tol": self.tol,
            "passive": self.passive,
            "slope": {
                "a": self.slope_a,
                "b": self.slope_b,
                "rel_diff": self.slope_rel_diff,
                "unit": "rad",
            },
            "units": {"M": "kg*m^2", "G": "kg*m"},
            "kmc": {
                r.name: {"a": r.a, "b": r.b, "rel_diff": r.rel_diff, "independent": r.independent}
                for r in self.rows
            },
            "notes": list(self.notes),
        }


def _partner_of(name: str) -> str | None:
    return name[:-1] if name.endswith(("s", "c")) else None


def compare_walkers(
    a: Walker, b: Walker, *, tol: float = 0.01, passive: bool = True
) -> WalkerComparison:
    """Compare every coefficient of walkers ``a`` and ``b`` and their slopes.

    ``passive=False`` fixes the common scale to 1 (e.g. walkers driven by equal torques).

    Parameters
    ----------
    a, b : Walker
        The walkers; A is the reference (B's G's are scaled to A's gravity).
    tol : float
        Largest relative difference of a match (dimensionless, non-negative).
    passive : bool
        Allow one common factor ``s`` on B's coefficients: the one minimising
        ``Σ (1 − s·b/a)²`` over the coefficients non-zero in both walkers.

    Returns
    -------
    WalkerComparison
        Per-coefficient differences, the slope difference and the verdict.

    Raises
    ------
    ValueError
        If ``tol`` is negative or not finite.
    """
    if not (tol >= 0 and math.isfinite(tol)):
        raise ValueError(f"tol must be a non-negative number, got {tol}")
    off = has_off_axis(a) or has_off_axis(b)
    ka, kb = kmc_values(a, off), kmc_values(b, off)
    notes: list[str] = []
    kb_eff = dict(kb)
    if a.gravity != b.gravity:
        for k in kb_eff:
            if ".G" in k:
                kb_eff[k] *= b.gravity / a.gravity
        notes.append(f"gravity differs (A {a.gravity:g}, B {b.gravity:g} m/s^2): G compared as g*G")
    names = list(ka)
    scale = best_common_scale(ka, kb_eff, names) if passive else 1.0
    if passive:
        notes.append(
            "passive walkers: B's coefficients scaled by the best common factor before matching"
        )
    indep = set(independent_names(off))
    rows = []
    for k in names:
        bs = kb_eff[k] * scale
        p = _partner_of(k)
        if p is not None:
            d = rel_diff(ka[k], bs, math.hypot(ka[p], ka[k]), math.hypot(kb_eff[p] * scale, bs))
        else:
            d = rel_diff(ka[k], bs)
        rows.append(WalkerKmcDiff(k, ka[k], kb[k], d, k in indep))
    slope_d = rel_diff(a.slope, b.slope)
    if slope_d > 0:
        notes.append(
            f"slopes differ ({math.degrees(a.slope):g} vs {math.degrees(b.slope):g} "
            "deg): the walkers cannot walk alike"
        )
    worst = max([r.rel_diff for r in rows] + [slope_d])
    for which, kmc in (("A", ka), ("B", kb)):
        bad = {r: v for r, v in relation_residuals(kmc).items() if v > 1e-9}
        if bad:
            notes.append(f"{which} violates {', '.join(bad)} (not a point-mass walker?)")
    return WalkerComparison(
        worst <= tol,
        scale,
        worst,
        tol,
        passive,
        a.slope,
        b.slope,
        slope_d,
        tuple(rows),
        tuple(notes),
    )
