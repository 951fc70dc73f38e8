"""Compare the KMCs of two chains: are they kinematically matched?

Relative difference of a KMC pair ``a``, ``b``: ``|a − b| / max(|a|, |b|)`` (0 when both are 0).
An off-axis partner (``M_i,js``, ``G_ic``) is measured against the magnitude of its pair
(``hypot(M_i,j, M_i,js)``), so a tiny partner against zero is not called a 100 % mismatch.

Passive systems (no applied torque): multiplying every coefficient by one factor leaves the
motion unchanged, so ``b`` is first scaled by the best common factor ``scale`` (least squares
on the ratios ``a_k / b_k``) and the verdict is "matched up to scale". With ``passive=False``
the scale is fixed to 1: equal torques on both need equal coefficients.

When the two systems sit in different gravity, the G coefficients are compared as g·G
(scaled to system A's g), since only the product enters the motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from .coefficients import coefficients
from .independence import independent_names, relation_residuals
from .model import Chain


@dataclass(frozen=True)
class KmcDiff:
    """One KMC of both chains and their relative difference.

    Attributes
    ----------
    name : str
        KMC name, e.g. ``"M1,2"`` or ``"G2c"`` (1-based).
    a, b : float
        The KMC of chain A and of chain B, B's before scaling (kg·m² for M, kg·m for G).
    rel_diff : float
        Relative difference after scaling B (dimensionless, see the module docstring).
    independent : bool
        Whether the KMC is one of the independent set
        (:func:`~passym.chains.independence.independent_names`).
    """

    name: str
    a: float
    b: float
    rel_diff: float
    independent: bool


@dataclass(frozen=True)
class Comparison:
    """Outcome of :func:`compare_chains`. ``b`` values are reported before scaling.

    Attributes
    ----------
    matched : bool
        ``max_rel_diff <= tol``.
    scale : float
        Common factor B's KMCs were multiplied by (1 unless ``passive``).
    max_rel_diff : float
        Largest relative difference over all KMCs (dimensionless).
    tol : float
        Tolerance on the relative differences.
    passive : bool
        Whether the comparison allowed a common scale.
    rows : tuple of KmcDiff
        One row per KMC, in :meth:`~passym.chains.coefficients.ChainCoefficients.kmc` order.
    notes : tuple of str, default ()
        Remarks: differing gravity, scaling, violated KMC identities.
    """

    matched: bool
    scale: float
    max_rel_diff: float
    tol: float
    passive: bool
    rows: tuple[KmcDiff, ...]
    notes: tuple[str, ...] = field(default=())

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form, with the units of the M and G coefficients.

        Returns
        -------
        dict of str to Any
            The scalar fields, ``units``, ``kmc`` (name -> ``a``, ``b``, ``rel_diff``,
            ``independent``) and ``notes``.
        """
        return {
            "matched": self.matched,
            "scale": self.scale,
            "max_rel_diff": self.max_rel_diff,
            "tol": self.tol,
            "passive": self.passive,
            "units": {"M": "kg*m^2", "G": "kg*m"},
            "kmc": {
                r.name: {"a": r.a, "b": r.b, "rel_diff": r.rel_diff, "independent": r.independent}
                for r in self.rows
            },
            "notes": list(self.notes),
        }


def _partner_of(name: str) -> str | None:
    return name[:-1] if name.endswith(("s", "c")) else None


def best_common_scale(a: dict[str, float], b: dict[str, float], names: list[str]) -> float:
    """The factor ``s`` that makes ``s·b`` closest to ``a`` in relative terms.

    Passive motion depends on the coefficients' ratios only, so two systems whose
    coefficients differ by one common factor move alike; comparisons divide that factor
    out first. ``s`` minimises ``Σ (1 − s·b_k/a_k)²`` over the named coefficients (both
    non-zero), i.e. ``s = Σ r_k / Σ r_k²`` with ``r_k = b_k/a_k``.

    Parameters
    ----------
    a, b : dict of str to float
        Coefficients by name (SI, same units per name).
    names : list of str
        The coefficients to fit.

    Returns
    -------
    float
        The scale (1.0 when no coefficient pair is usable).
    """
    ratios = [b[k] / a[k] for k in names if a[k] != 0 and b[k] != 0]
    if not ratios:
        return 1.0
    return sum(ratios) / sum(r * r for r in ratios)


def rel_diff(
    a: float, b: float, scale_a: float | None = None, scale_b: float | None = None
) -> float:
    """Relative difference of two values, against their own (or the given) magnitudes.

    Parameters
    ----------
    a, b : float
        The two values (same unit).
    scale_a, scale_b : float or None, default None
        Magnitudes to measure against instead of ``|a|`` and ``|b|`` (e.g. the magnitude of
        an off-axis pair).

    Returns
    -------
    float
        ``|a − b| / max(scale_a, scale_b)`` (dimensionless); 0 when the denominator is 0.
    """
    den = max(abs(a) if scale_a is None else scale_a, abs(b) if scale_b is None else scale_b)
    return 0.0 if den == 0 else abs(a - b) / den


def compare_chains(a: Chain, b: Chain, *, tol: float = 0.01, passive: bool = True) -> Comparison:
    """Compare every KMC of ``a`` and ``b`` (see the module docstring for the measures).

    Parameters
    ----------
    a, b : Chain
        The two chains; they must have the same number of links.
    tol : float, default 0.01
        Largest relative difference still called matched (dimensionless; 0.01 = 1 %).
    passive : bool, default True
        Allow a common scale factor on B's KMCs (valid for motion with no applied torque).

    Returns
    -------
    Comparison
        The verdict, the scale, every KMC pair and notes.

    Raises
    ------
    ValueError
        When the chains have different numbers of links.
    """
    if a.n != b.n:
        raise ValueError(f"cannot compare a {a.n}-link chain with a {b.n}-link chain")
    off = a.has_off_axis or b.has_off_axis
    # both carry the partner names when either has a mass off its axis
    ka = replace(coefficients(a), off_axis=off).kmc()
    kb = replace(coefficients(b), off_axis=off).kmc()
    notes: list[str] = []
    kb_eff = dict(kb)
    if a.gravity != b.gravity:
        for k in kb_eff:
            if k.startswith("G"):
                kb_eff[k] *= b.gravity / a.gravity
        notes.append(f"gravity differs (A {a.gravity:g}, B {b.gravity:g} m/s^2): G compared as g*G")
    names = list(ka)
    scale = best_common_scale(ka, kb_eff, names) if passive else 1.0
    if passive:
        notes.append("passive systems: B's KMCs scaled by the best common factor before matching")
    indep = set(independent_names(a.n, off))
    rows = []
    for k in names:
        bs = kb_eff[k] * scale
        p = _partner_of(k)
        if p is not None:
            sa, sb = math.hypot(ka[p], ka[k]), math.hypot(kb_eff[p] * scale, bs)
            d = rel_diff(ka[k], bs, sa, sb)
        else:
            d = rel_diff(ka[k], bs)
        rows.append(KmcDiff(k, ka[k], kb[k], d, k in indep))
    worst = max(r.rel_diff for r in rows)
    for which, kmc in (("A", ka), ("B", kb)):
        bad = {r: v for r, v in relation_residuals(kmc, a.n, off).items() if v > 1e-9}
        if bad:
            notes.append(f"{which} violates {', '.join(bad)} (not a physical point-mass chain?)")
    return Comparison(worst <= tol, scale, worst, tol, passive, tuple(rows), tuple(notes))
