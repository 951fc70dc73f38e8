"""Compare the coefficients of two walkers: will they walk alike?

Two walkers walk the same angles in time (every step's duration, every state) when their
slopes agree and their coefficients agree, both stance chains' (see
:mod:`passym.walkers.kmc`) — up to one common factor for passive walkers, since multiplying
every coefficient by one factor changes nothing. Gravity folds into the G's: G is compared as
g·G, scaled to walker A's g. With round feet (either walker) the foot coefficients ``GR``,
``MR`` of both chains count too (``GR`` read with the G's).

Relative difference of a pair ``a``, ``b``: ``|a − b| / max(|a|, |b|)`` (0 when both are 0);
an off-axis partner (``L.M1,2s``, ``L.G1c`` …) is measured against the magnitude of its pair,
as in :mod:`passym.chains.compare`. The slope is compared by its relative difference too and
counts in the verdict (a walker on another slope never walks the same).

Kneed walkers (:class:`~passym.walkers.kneed.model.KneedWalker`) are compared phase by
phase and impact by impact (:func:`passym.walkers.kneed.kmc_phases.phase_coefficients`):
the unlocked swing ``UL.*``/``UR.*``, the knee strike ``KL.*``/``KR.*``, the locked swing
``L.*``/``R.*`` and the heel strike ``HL.*``/``HR.*`` (with round feet their foot
coefficients and rolling products; all functions of the unlocked chains' coefficients, see
:mod:`passym.walkers.kneed.kmc`); ``phases`` says which phase differs most. And by walking: :func:`compare_kneed_walks` walks both
``walk_steps`` steps (ten by default, the thesis's test) from one start, walker A's gait
(:func:`passym.walkers.kneed.simulate.default_kneed_start`). Walkers with equal coefficients
(e.g. :func:`passym.walkers.kneed.kmc.kneed_twin`) walk alike to rounding. Both walkers of
one comparison must be of one kind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ..chains.compare import (
    KmcDiff,
    KmcTable,
    kmc_differences,
    rel_diff,
    rel_diffs,
    scaled_differences,
)
from ..core.results import Result
from .kmc import has_off_axis, independent_names, kmc_values, relation_residuals
from .kmc_algebra import kmc_arrays
from .kneed import kmc_algebra as kneed_algebra
from .kneed.kmc_phases import phase_coefficients
from .kneed.model import KneedWalker
from .kneed.simulate import default_kneed_start, simulate_kneed
from .model import Walker
from .walk_compare import max_state_difference, step_asymmetry
from .walk_result import WalkStart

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
    walks : KneedWalkPair or None
        Kneed walkers: both walked from one start (:func:`compare_kneed_walks`).
    phases : dict of str to dict of str to Any or None
        Kneed walkers: per phase and impact (:data:`passym.walkers.kneed.kmc_phases.PHASES`)
        its ``max_rel_diff``, ``worst`` coefficient and ``coefficients`` count.
    """

    slope_a: float
    slope_b: float
    slope_rel_diff: float
    rows: tuple[WalkerKmcDiff, ...]
    notes: tuple[str, ...] = field(default=())
    walks: KneedWalkPair | None = None
    phases: dict[str, dict[str, Any]] | None = None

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
            **({} if self.walks is None else {"model": "kneed", "walks": self.walks.to_dict()}),
            **({} if self.phases is None else {"phases": self.phases}),
        }


@dataclass(frozen=True, repr=False)
class KneedWalkPair(Result):
    """Two kneed walkers walked from one start (:func:`compare_kneed_walks`).

    Attributes
    ----------
    steps : int
        Steps asked for.
    steps_a, steps_b : int
        Steps each completed (fewer after a fall).
    max_state_difference : float
        Largest max-norm difference of the post-heel-strike states and step times
        (:func:`passym.walkers.walk_compare.max_state_difference`: rad, rad/s and s mixed;
        inf when one falls or they took different numbers of steps).
    step_asymmetry : dict of str to dict of str to float
        Per side, eq. 3.29 of A's and B's mean step lengths
        (:func:`passym.walkers.walk_compare.step_asymmetry`).
    start : passym.walkers.walk_result.WalkStart
        The common start.
    """

    steps: int
    steps_a: int
    steps_b: int
    max_state_difference: float
    step_asymmetry: dict[str, dict[str, float]]
    start: WalkStart

    @property
    def alike(self) -> bool:
        """Both walked every step and their states agree to 1e-9 (rad, rad/s, s)."""
        return self.max_state_difference <= 1e-9

    @override
    def to_dict(self) -> dict[str, Any]:
        d = self.max_state_difference
        return {
            "steps": self.steps,
            "steps_a": self.steps_a,
            "steps_b": self.steps_b,
            "max_state_difference": d if math.isfinite(d) else None,
            "alike": self.alike,
            "step_asymmetry": self.step_asymmetry,
            "start": {"stance": self.start.stance, "state": [float(v) for v in self.start.state],
                      "note": self.start.note},
            "units": {"max_state_difference": "rad, rad/s and s (max norm)",
                      "step_asymmetry": "fraction, eq. 3.29 (A - B)/(0.5 (A + B))"},
        }  # fmt: skip


def compare_kneed_walks(
    a: KneedWalker, b: KneedWalker, *, steps: int = 10, start: WalkStart | None = None
) -> KneedWalkPair:
    """Walk kneed walkers ``a`` and ``b`` ``steps`` steps each from one start.

    Parameters
    ----------
    a, b : passym.walkers.kneed.model.KneedWalker
        The walkers.
    steps : int
        Steps to walk (the thesis compares after ten).
    start : passym.walkers.walk_result.WalkStart or None
        The common start (a locked post-heel-strike state); None: A's gait
        (:func:`passym.walkers.kneed.simulate.default_kneed_start`).

    Returns
    -------
    KneedWalkPair
        Steps completed, the largest state difference and the per-side asymmetries.
    """
    start = default_kneed_start(a) if start is None else start
    wa = simulate_kneed(a, start, steps=steps)
    wb = simulate_kneed(b, start, steps=steps)
    done = [sum(not s.fell for s in w.steps) for w in (wa, wb)]
    return KneedWalkPair(
        steps, done[0], done[1], max_state_difference(wa, wb), step_asymmetry(wa, wb), start
    )


#: prefixes of chain coefficients (whose G's are gravity terms): not the impacts' rows
_CHAIN_PREFIXES = ("L", "R", "UL", "UR")


def _is_gravity(name: str) -> bool:
    """A chain's G (or GR), read as g·G; impact rows such as ``HL.GRl`` are not."""
    prefix, _, part = name.partition(".")
    return prefix in _CHAIN_PREFIXES and part.startswith("G")


def _phase_summary(
    rows: tuple[WalkerKmcDiff, ...], phases: dict[str, list[str]]
) -> dict[str, dict[str, Any]]:
    """Per phase: its largest relative difference, where, and how many coefficients."""
    by = {r.name: r for r in rows}
    out: dict[str, dict[str, Any]] = {}
    for ph, names in phases.items():
        worst = max(names, key=lambda n: by[n].rel_diff)
        out[ph] = {"max_rel_diff": by[worst].rel_diff, "worst": worst, "coefficients": len(names)}
    return out


def _coefficients(
    a: Walker | KneedWalker, b: Walker | KneedWalker
) -> tuple[dict[str, float], dict[str, float], set[str], list[str], dict[str, list[str]] | None]:
    """Both walkers' coefficients, the independent set, notes on violated relations and
    (kneed) the names of each phase."""
    notes = []
    if isinstance(a, KneedWalker) and isinstance(b, KneedWalker):
        off = kneed_algebra.has_off_axis(a) or kneed_algebra.has_off_axis(b)
        rf = a.round_feet or b.round_feet
        pa, pb = phase_coefficients(a, off, rf), phase_coefficients(b, off, rf)
        for which, ph in (("A", pa), ("B", pb)):  # the relations: rebuilt from the reduced
            k = ph["unlocked swing"]
            back = kneed_algebra.unlocked_from_reduced(kneed_algebra.reduced_from_kmc(k))
            if max(rel_diff(k[n], back[n]) for n in k) > 1e-9:
                notes.append(f"{which} violates the kneed KMC relations (not a point-mass walker?)")
        ka = {n: v for d in pa.values() for n, v in d.items()}
        kb = {n: v for d in pb.values() for n, v in d.items()}
        names = {p: list(d) for p, d in pa.items()}
        return ka, kb, set(kneed_algebra.independent_names(off, rf)), notes, names
    if isinstance(a, Walker) and isinstance(b, Walker):
        off = has_off_axis(a) or has_off_axis(b)
        rf = a.round_feet or b.round_feet
        ka, kb = kmc_values(a, off, rf), kmc_values(b, off, rf)
        for which, kmc in (("A", ka), ("B", kb)):
            bad = {r: v for r, v in relation_residuals(kmc).items() if v > 1e-9}
            if bad:
                notes.append(f"{which} violates {', '.join(bad)} (not a point-mass walker?)")
        return ka, kb, set(independent_names(off, rf)), notes, None
    raise ValueError(
        "a kneed walker and a compass-gait walker have different coefficients: compare two "
        "walkers of one kind"
    )


def compare_walkers(
    a: Walker | KneedWalker,
    b: Walker | KneedWalker,
    *,
    tol: float = 0.01,
    passive: bool = True,
    walk_steps: int = 10,
) -> WalkerComparison:
    """Compare every coefficient of walkers ``a`` and ``b`` and their slopes.

    ``passive=False`` fixes the common scale to 1 (e.g. walkers driven by equal torques).

    Parameters
    ----------
    a, b : Walker or passym.walkers.kneed.model.KneedWalker
        The walkers, of one kind; A is the reference (B's G's are scaled to A's gravity).
        Kneed walkers are compared by their unlocked chains' coefficients and walked
        (module docstring).
    tol : float
        Largest relative difference of a match (dimensionless, non-negative).
    passive : bool
        Allow one common factor ``s`` on B's coefficients: the one minimising
        ``Σ (1 − s·b/a)²`` over the coefficients non-zero in both walkers.
    walk_steps : int
        Kneed walkers: steps walked by :func:`compare_kneed_walks` (0: no walk).

    Returns
    -------
    WalkerComparison
        Per-coefficient differences, the slope difference and the verdict (kneed: and
        ``walks``).

    Raises
    ------
    ValueError
        If ``tol`` is negative or not finite, or the walkers are of two kinds.
    """
    if not (tol >= 0 and math.isfinite(tol)):
        raise ValueError(f"tol must be a non-negative number, got {tol}")
    ka, kb, independent, relation_notes, phase_names = _coefficients(a, b)
    scale, rows, notes = kmc_differences(
        ka,
        kb,
        gravity_a=a.gravity,
        gravity_b=b.gravity,
        is_gravity=_is_gravity,
        passive=passive,
        independent=independent,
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
    notes += relation_notes
    walks = None
    if isinstance(a, KneedWalker) and isinstance(b, KneedWalker) and walk_steps > 0:
        walks = compare_kneed_walks(a, b, steps=walk_steps)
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
        walks,
        None if phase_names is None else _phase_summary(rows, phase_names),
    )


@dataclass(frozen=True, repr=False)
class KmcResiduals(Result):
    """The verdicts of :func:`compare_walkers` of one walker A with many walkers B.

    Attributes
    ----------
    max_rel_diff : numpy.ndarray, shape (W,)
        Each B's :attr:`WalkerComparison.max_rel_diff` (dimensionless; the slope counts).
    worst : tuple of str
        Each B's :attr:`WalkerComparison.worst` (a coefficient name or ``"slope"``).
    scale : numpy.ndarray, shape (W,)
        Each B's common factor (:attr:`WalkerComparison.scale`).
    """

    max_rel_diff: NDArray[np.float64]
    worst: tuple[str, ...]
    scale: NDArray[np.float64]

    @override
    def to_dict(self) -> dict[str, Any]:
        return {
            "max_rel_diff": self.max_rel_diff.tolist(),
            "worst": list(self.worst),
            "scale": self.scale.tolist(),
        }


def kmc_residuals(a: Walker, walkers: list[Walker], *, passive: bool = True) -> KmcResiduals:
    """:func:`compare_walkers` of ``a`` with each of ``walkers``, the verdicts only, at once.

    The same measures (and floats) as :func:`compare_walkers`, computed on arrays over the
    walkers (:func:`passym.walkers.kmc_algebra.kmc_arrays`,
    :func:`passym.chains.compare.scaled_differences`); a walker search compares BASE with
    every candidate this way.

    Parameters
    ----------
    a : Walker
        Walker A, the reference.
    walkers : list of Walker
        The walkers B (compass-gait walkers, W of them).
    passive : bool
        Allow one common factor on each B's coefficients (see :func:`compare_walkers`).

    Returns
    -------
    KmcResiduals
        Per B: the largest relative difference, where, and the common factor.
    """
    W = len(walkers)
    worst_rd = np.zeros(W)
    scale = np.ones(W)
    worst: list[str] = [""] * W
    off_a = has_off_axis(a)
    groups: dict[tuple[bool, bool], list[int]] = {}
    for i, b in enumerate(walkers):
        key = (off_a or has_off_axis(b), a.round_feet or b.round_feet)
        groups.setdefault(key, []).append(i)
    for (off, rf), idx in groups.items():
        bs = [walkers[i] for i in idx]
        ka, kb = kmc_values(a, off, rf), kmc_arrays(bs, off, rf)
        g_b = np.array([b.gravity for b in bs], dtype=float)
        sc, diffs, _ = scaled_differences(
            ka, kb, gravity_ratio=g_b / a.gravity, is_gravity=_is_gravity, passive=passive
        )
        slope_d = rel_diffs(a.slope, np.array([b.slope for b in bs], dtype=float))
        names = [*ka, "slope"]
        table = np.column_stack([*(diffs[k] for k in ka), slope_d])
        at = np.argmax(table, axis=1)  # the first largest, as max() over the rows
        worst_rd[idx] = table[np.arange(len(idx)), at]
        scale[idx] = sc
        for j, i in enumerate(idx):
            worst[i] = names[int(at[j])]
    return KmcResiduals(worst_rd, tuple(worst), scale)
