"""Compare the KMCs of two chains: are they kinematically matched?

Relative difference of a KMC pair ``a``, ``b``: ``|a − b| / max(|a|, |b|)`` (0 when both are 0).
An off-axis partner (``M_i,js``, ``G_ic``) is measured against the magnitude of its pair
(``hypot(M_i,j, M_i,js)``), so a tiny partner against zero is not called a 100 % mismatch;
each row says what it is relative to (``relative_to``) and a partner that is not negligible
also carries its own relative difference (``own_rel_diff``).

Passive systems (no applied torque): multiplying every coefficient by one factor leaves the
motion unchanged, so ``b`` is first scaled by the best common factor ``scale`` (least squares
on the ratios ``a_k / b_k``) and the verdict is "matched up to scale". With ``passive=False``
the scale is fixed to 1: equal torques on both need equal coefficients.

When the two systems sit in different gravity, the G coefficients are compared as g·G
(scaled to system A's g), since only the product enters the motion.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import override

from ..core.results import Result
from .coefficients import coefficients, partner_of
from .constants import KMC_UNITS
from .independence import independent_names, relation_residuals
from .model import Chain

if TYPE_CHECKING:
    import pandas as pd

FloatArray = NDArray[np.float64]
NEGLIGIBLE = 1e-6  #: a partner below this fraction of its pair's magnitude has no own rel. diff


@dataclass(frozen=True, repr=False)
class KmcDiff(Result):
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
    relative_to : str, default "max(|a|, |b|)"
        What ``rel_diff`` is relative to: the pair's own magnitudes, or for an off-axis
        partner the magnitude of its pair, e.g. ``"hypot(G1, G1c)"``.
    own_rel_diff : float or None, default None
        For a partner, its difference against its own magnitudes ``max(|a|, |b|)`` (after
        scaling B); None for a non-partner or when the partner is negligible (below
        :data:`NEGLIGIBLE` of its pair's magnitude).
    """

    name: str
    a: float
    b: float
    rel_diff: float
    independent: bool
    relative_to: str = "max(|a|, |b|)"
    own_rel_diff: float | None = None


@dataclass(frozen=True, repr=False)
class KmcVerdict(Result):
    """The verdict of a comparison of chains or of walkers (the first fields of both).

    Attributes
    ----------
    matched : bool
        ``max_rel_diff <= tol``.
    scale : float
        Common factor B's coefficients were multiplied by (1 unless ``passive``).
    max_rel_diff : float
        Largest relative difference (dimensionless).
    tol : float
        Tolerance on the relative differences.
    passive : bool
        Whether the comparison allowed a common scale.
    """

    matched: bool
    scale: float
    max_rel_diff: float
    tol: float
    passive: bool


class KmcTable(KmcVerdict):
    """A verdict with its ``rows`` (tuple of :class:`KmcDiff`) and ``notes`` (tuple of str):
    the base of the comparisons, which declare those two fields last."""

    rows: tuple[KmcDiff, ...]
    notes: tuple[str, ...]

    def kmc_table(self) -> dict[str, Any]:
        """The JSON tail of a comparison: ``units``, the ``kmc`` table and the ``notes``.

        Returns
        -------
        dict of str to Any
            ``{"units": KMC_UNITS, "kmc": kmc_rows_dict(rows), "notes": [...]}``.
        """
        return {"units": KMC_UNITS, "kmc": kmc_rows_dict(self.rows), "notes": list(self.notes)}

    def to_frame(self) -> pd.DataFrame:
        """One row per coefficient: ``name``, ``a``, ``b`` (B unscaled), ``rel_diff``,
        ``independent``.

        Returns
        -------
        pandas.DataFrame
            The rows, in order.
        """
        import pandas as pd

        return pd.DataFrame([r.to_dict() for r in self.rows])


@dataclass(frozen=True, repr=False)
class Comparison(KmcTable):
    """Outcome of :func:`compare_chains`. ``b`` values are reported before scaling.

    Attributes
    ----------
    matched, scale, max_rel_diff, tol, passive
        The verdict (:class:`KmcVerdict`), over all KMCs.
    rows : tuple of KmcDiff
        One row per KMC, in :meth:`~passym.chains.coefficients.ChainCoefficients.kmc` order.
    notes : tuple of str, default ()
        Remarks: differing gravity, scaling, violated KMC identities.
    """

    rows: tuple[KmcDiff, ...]
    notes: tuple[str, ...] = field(default=())

    @override
    def to_dict(self) -> dict[str, Any]:
        return {
            "matched": self.matched,
            "scale": self.scale,
            "max_rel_diff": self.max_rel_diff,
            "tol": self.tol,
            "passive": self.passive,
            **self.kmc_table(),
        }


def kmc_rows_dict(rows: Sequence[KmcDiff]) -> dict[str, dict[str, Any]]:
    """Rows as ``name -> {a, b, rel_diff, relative_to, own_rel_diff, independent}`` (the
    JSON ``kmc`` table).

    Parameters
    ----------
    rows : sequence of KmcDiff
        The compared coefficients.

    Returns
    -------
    dict of str to dict
        One entry per row, in order.
    """
    return {
        r.name: {
            "a": r.a,
            "b": r.b,
            "rel_diff": r.rel_diff,
            "relative_to": r.relative_to,
            "own_rel_diff": r.own_rel_diff,
            "independent": r.independent,
        }
        for r in rows
    }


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
        The scale (1.0 when no coefficient pair is usable); :func:`best_common_scales`
        of one pair.
    """
    return float(best_common_scales(a, b, names))


def best_common_scales(
    a: Mapping[str, ArrayLike], b: Mapping[str, ArrayLike], names: Sequence[str]
) -> FloatArray:
    """:func:`best_common_scale` of many pairs at once (values broadcast together).

    The sums run over ``names`` in order, as a Python loop would (the same floats).

    Parameters
    ----------
    a, b : mapping of str to array_like
        Coefficients by name (SI), each a float or an array of one common shape.
    names : sequence of str
        The coefficients to fit.

    Returns
    -------
    numpy.ndarray
        The scale of each pair (1 where no coefficient pair is usable).
    """
    s1: FloatArray = np.zeros(())
    s2: FloatArray = np.zeros(())
    usable: NDArray[np.bool_] = np.zeros((), dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in names:
            ak, bk = np.asarray(a[k], dtype=float), np.asarray(b[k], dtype=float)
            ok = (ak != 0) & (bk != 0)
            r = np.where(ok, bk / np.where(ok, ak, 1.0), 0.0)
            s1, s2, usable = s1 + r, s2 + r * r, usable | ok
        return np.where(usable, s1 / np.where(usable, s2, 1.0), 1.0)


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
        ``|a − b| / max(scale_a, scale_b)`` (dimensionless); 0 when the denominator is 0
        (:func:`rel_diffs` of one pair).
    """
    return float(rel_diffs(a, b, scale_a, scale_b))


def rel_diffs(
    a: ArrayLike,
    b: ArrayLike,
    scale_a: ArrayLike | None = None,
    scale_b: ArrayLike | None = None,
) -> FloatArray:
    """:func:`rel_diff` elementwise on arrays (broadcast together).

    Parameters
    ----------
    a, b : array_like
        The values (same unit).
    scale_a, scale_b : array_like or None
        Magnitudes to measure against instead of ``|a|`` and ``|b|``.

    Returns
    -------
    numpy.ndarray
        ``|a − b| / max(scale_a, scale_b)`` (dimensionless; 0 where the denominator is 0).
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    den = np.maximum(
        np.abs(a) if scale_a is None else np.asarray(scale_a, dtype=float),
        np.abs(b) if scale_b is None else np.asarray(scale_b, dtype=float),
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den == 0, 0.0, np.abs(a - b) / np.where(den == 0, 1.0, den))


def scaled_differences(
    ka: Mapping[str, ArrayLike],
    kb: Mapping[str, ArrayLike],
    *,
    gravity_ratio: ArrayLike,
    is_gravity: Callable[[str], bool],
    passive: bool,
) -> tuple[FloatArray, dict[str, FloatArray], dict[str, FloatArray]]:
    """The relative differences of :func:`kmc_differences`, for many B at once.

    Parameters
    ----------
    ka, kb : mapping of str to array_like
        The coefficients of A and B by name (SI; the names of ``ka`` are compared), each a
        float or an array of one common shape (one entry per pair).
    gravity_ratio : array_like
        ``g_B / g_A`` of each pair (B's G coefficients are multiplied by it: 1 when the
        gravities agree).
    is_gravity : callable
        Whether a name is a gravity (G) coefficient.
    passive : bool
        Allow a common scale on B (:func:`best_common_scales`).

    Returns
    -------
    scale : numpy.ndarray
        B's common factor (1 unless ``passive``).
    diffs : dict of str to numpy.ndarray
        Name to the relative difference (a partner against its pair's magnitude).
    own : dict of str to numpy.ndarray
        Partner name to its own relative difference (NaN where it is negligible).
    """
    ratio = np.asarray(gravity_ratio, dtype=float)
    kb_eff = {
        k: np.asarray(v, dtype=float) * (ratio if is_gravity(k) else 1.0) for k, v in kb.items()
    }
    names = list(ka)
    scale = best_common_scales(ka, kb_eff, names) if passive else np.ones(ratio.shape)
    diffs: dict[str, FloatArray] = {}
    own: dict[str, FloatArray] = {}
    for k in names:
        ak, bs = np.asarray(ka[k], dtype=float), kb_eff[k] * scale
        p = partner_of(k)
        if p is None:
            diffs[k] = rel_diffs(ak, bs)
            continue
        pair_a = np.hypot(np.asarray(ka[p], dtype=float), ak)
        pair_b = np.hypot(kb_eff[p] * scale, bs)
        diffs[k] = rel_diffs(ak, bs, pair_a, pair_b)
        big = np.maximum(np.abs(ak), np.abs(bs)) > NEGLIGIBLE * np.maximum(pair_a, pair_b)
        own[k] = np.where(big, rel_diffs(ak, bs), np.nan)
    return scale, diffs, own


def kmc_differences(
    ka: Mapping[str, float],
    kb: Mapping[str, float],
    *,
    gravity_a: float,
    gravity_b: float,
    is_gravity: Callable[[str], bool],
    passive: bool,
    independent: set[str],
) -> tuple[float, tuple[KmcDiff, ...], list[str]]:
    """Every coefficient of A against B's, after folding gravity and B's common scale.

    The measures of the module docstring, shared by chains and walkers: B's G coefficients
    (``is_gravity``) become g·G scaled to A's g when the gravities differ; with ``passive``
    B is scaled by :func:`best_common_scale`; partners (:func:`partner_of`) are measured
    against their pair's magnitude (:func:`scaled_differences` of one pair).

    Parameters
    ----------
    ka, kb : mapping of str to float
        The coefficients of A and B by name (SI; the same names).
    gravity_a, gravity_b : float
        Their gravitational accelerations (m/s²).
    is_gravity : callable
        Whether a name is a gravity (G) coefficient.
    passive : bool
        Allow a common scale on B.
    independent : set of str
        The names of the independent set (flagged in the rows).

    Returns
    -------
    scale : float
        B's common factor (1 unless ``passive``).
    rows : tuple of KmcDiff
        One per name of ``ka``, B unscaled.
    notes : list of str
        The gravity note, when the gravities differ.
    """
    notes: list[str] = []
    if gravity_a != gravity_b:
        notes.append(f"gravity differs (A {gravity_a:g}, B {gravity_b:g} m/s^2): G compared as g*G")
    scale, diffs, own = scaled_differences(
        ka, kb, gravity_ratio=gravity_b / gravity_a, is_gravity=is_gravity, passive=passive
    )
    rows = []
    for k in ka:
        p = partner_of(k)
        d = float(diffs[k])
        if p is not None:
            o = float(own[k])
            rows.append(
                KmcDiff(k, ka[k], kb[k], d, k in independent, f"hypot({p}, {k})",
                        None if math.isnan(o) else o)
            )  # fmt: skip
        else:
            rows.append(KmcDiff(k, ka[k], kb[k], d, k in independent))
    return float(scale), tuple(rows), notes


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
    scale, rows, notes = kmc_differences(
        ka,
        kb,
        gravity_a=a.gravity,
        gravity_b=b.gravity,
        is_gravity=lambda k: k.startswith("G"),
        passive=passive,
        independent=set(independent_names(a.n, off)),
    )
    if passive:
        notes.append("passive systems: B's KMCs scaled by the best common factor before matching")
    worst = max(r.rel_diff for r in rows)
    for which, kmc in (("A", ka), ("B", kb)):
        bad = {r: v for r, v in relation_residuals(kmc, a.n, off).items() if v > 1e-9}
        if bad:
            notes.append(f"{which} violates {', '.join(bad)} (not a physical point-mass chain?)")
    return Comparison(worst <= tol, scale, worst, tol, passive, rows, tuple(notes))
