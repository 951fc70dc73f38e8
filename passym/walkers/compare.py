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

from typing_extensions import override

from ..chains.compare import KmcDiff, KmcTable, kmc_differences, rel_diff
from .kmc import has_off_axis, independent_names, kmc_values, relation_residuals
from .model import Walker

#: One coefficient of a :class:`WalkerComparison` (B unscaled, G without g): the chains' row.
WalkerKmcDiff = KmcDiff


@dataclass(frozen=True, repr=False)
class WalkerComparison(KmcTable):
    """Outcome of :func:`compare_walkers`; ``b`` values are reported before scaling.

    Attributes
    ----------
    matched, scale, max_rel_diff, tol, passive
        The verdict (:class:`~passym.chains.compare.KmcVerdict`), over the coefficients and
        the slope: ``matched`` when every relative difference, the slope's included, is
        within ``tol``.
    slope_a, slope_b : float
        The walkers' slopes (rad).
    slope_rel_diff : float
        Relative difference of the slopes.
    rows : tuple of WalkerKmcDiff
        One row per coefficient, in :func:`passym.walkers.kmc.coefficient_names` order.
    notes : tuple of str
        Remarks: gravity folding, scaling, differing slopes, violated relations.
    """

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

    @override
    def to_dict(self) -> dict[str, Any]:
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
            **self.kmc_table(),
        }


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
    scale, rows, notes = kmc_differences(
        ka,
        kb,
        gravity_a=a.gravity,
        gravity_b=b.gravity,
        is_gravity=lambda k: ".G" in k,
        passive=passive,
        independent=set(independent_names(off)),
    )
    if passive:
        notes.append(
            "passive walkers: B's coefficients scaled by the best common factor before matching"
        )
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
        rows,
        tuple(notes),
    )
