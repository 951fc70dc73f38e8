"""Make an asymmetric walker walk symmetrically by adding point masses (and a shoe lift).

Say a walker's right leg is a lighter prosthesis. Which point masses, placed where on the
allowed leg(s), and which shoe lift, make its left and right steps equal in length and in
time, with a stable gait — using as little added mass as possible?

The algebra first (:mod:`passym.walkers.kmc`, :func:`passym.walkers.match.matching_analysis`)
---------------------------------------------------------------------------------------------
A walker walks exactly like a symmetric walker iff its legs have equal length L, equal first
moment S1 = Σ m a and equal second moment S2 = Σ m a² about the hip (and equal C = Σ m c off
axis). A point mass m added at ``a`` on leg k adds (m a, m a²) to (S1_k, S2_k): adding mass
can only *increase* a leg's S1 and S2, and masses placed within ``lo..hi`` add moments whose
ratio ΔS2/ΔS1 (a mass-weighted mean position) lies within ``[lo, hi]``. Hence:

* the legs need (ΔS1, ΔS2) = (S1_o − S1_k, S2_o − S2_k) added to leg k. If both are positive
  and r = ΔS2/ΔS1 is within the allowed positions, the least added mass is one point mass
  m = ΔS1²/ΔS2 at r from the hip (Cauchy-Schwarz: Σ m ≥ (Σ m a)²/Σ m a², equality for a
  single mass), and the walker then walks *exactly* symmetrically;
* if ΔS1 ≤ 0 or ΔS2 ≤ 0 the leg is already too heavy or its mass too far out: adding to it
  cannot fix that, but adding to the *other* leg can (a mass near the other hip mostly adds
  S1, one far out mostly S2); with masses allowed on both legs the least-mass exact answer is
  a linear programme over the allowed positions (solved on a fine grid, then the two masses
  it picks are solved for exactly);
* if r is outside the allowed positions no set of masses on that leg matches both moments;
* unequal leg lengths can never be fixed by masses (L = M1,2/G2 is a KMC ratio): only a lift
  of the shorter leg (or shortening the longer) within the ``--leg-length`` range can.

Then the dynamics
-----------------
When no exact answer exists within the ranges and ``max_added`` (or in addition to it), a
lighter answer may still equalise the *steps* without equal moments: the two conditions
(step-length and step-time asymmetry of the limit cycle, eq. 3.29) are solved numerically
for one added mass per allowed range (mass, position) and the lifts, minimising the added
mass (SLSQP from the best points of a Sobol scan; each evaluation finds the stride limit
cycle by :func:`passym.walkers.search.batch_cycles`). Such a walker has equal steps but its
legs still swing differently (the joint angles differ left to right). When even that fails,
the closest answer (least squares on the asymmetries) is reported with the reason.

Options are listed least added mass first; each says how close it comes (asymmetries of
step length and time after, stability, the remaining L/S1/S2 differences) and why.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares, linprog, minimize

from ..chains.model import PointMass
from ..core.errors import InputError
from ..core.units import to_si
from . import cycle as cyc
from .kmc import leg_moments
from .match import matching_analysis
from .model import LEFT, RIGHT, Leg, Walker, other
from .search import batch_cycles

__all__ = [
    "AddRange",
    "Added",
    "LiftRange",
    "SymOption",
    "SymmetrizeResult",
    "parse_add",
    "parse_lift",
    "symmetrize",
]

SYM_TOL = 1e-3  #: |asymmetry| (fraction) under which an option counts as symmetric (0.1 %)
SOLVE_TOL = 1e-8  #: asymmetry the numerical options are solved to
LP_GRID = 401  #: candidate positions per allowed range in the exact (linear) programme


@dataclass(frozen=True)
class AddRange:
    """Where masses may be added: on ``side``, ``lower..upper`` m from the hip.

    Attributes
    ----------
    side : str
        The leg, ``"left"`` or ``"right"``.
    lower : float
        Nearest allowed position, along the leg from the hip (m).
    upper : float
        Farthest allowed position, along the leg from the hip (m).
    """

    side: str
    lower: float
    upper: float


@dataclass(frozen=True)
class LiftRange:
    """Allowed change of ``side``'s leg length (m; positive = a lift under that foot).

    Attributes
    ----------
    side : str
        The leg, ``"left"`` or ``"right"``.
    lower : float
        Least length change (m; negative shortens the leg).
    upper : float
        Greatest length change (m).
    """

    side: str
    lower: float
    upper: float


def _side_and_range(text: str, option: str) -> tuple[str, str, str]:
    if ":" not in text:
        raise InputError(
            option, "", f'expected SIDE:LOW..HIGH, e.g. "right:0.1 m..0.9 m"; got {text!r}'
        )
    side, rng = (p.strip() for p in text.split(":", 1))
    if side not in (LEFT, RIGHT):
        raise InputError(option, "", f"side must be 'left' or 'right', got {side!r}")
    if ".." not in rng:
        raise InputError(option, side, f"expected LOW..HIGH with units, got {rng!r}")
    lo, hi = (p.strip() for p in rng.split("..", 1))
    return side, lo, hi


def parse_add(text: str, option: str = "--add") -> AddRange:
    """``"right:0.1 m..0.9 m"`` -> AddRange.

    Parameters
    ----------
    text : str
        ``SIDE:LOW..HIGH`` with units, e.g. ``"right:0.1 m..0.9 m"``.
    option : str
        The command-line option the text came from, named in errors.

    Returns
    -------
    AddRange
        The range (SI).

    Raises
    ------
    passym.core.errors.InputError
        If the text is malformed, a position is negative, or LOW is above HIGH.
    """
    side, lo_s, hi_s = _side_and_range(text, option)
    lo = to_si(lo_s, "length", source=option, field=side)
    hi = to_si(hi_s, "length", source=option, field=side)
    if lo < 0:
        raise InputError(
            option,
            side,
            f"positions are measured from the hip down the leg "
            f"and cannot be negative, got {lo_s!r}",
        )
    if not lo <= hi:
        raise InputError(option, side, f"empty range {lo_s}..{hi_s}: LOW must not be above HIGH")
    return AddRange(side, lo, hi)


def parse_lift(text: str, option: str = "--leg-length") -> LiftRange:
    """``"right:-3 cm..+3 cm"`` -> LiftRange.

    Parameters
    ----------
    text : str
        ``SIDE:LOW..HIGH`` with units, e.g. ``"right:-3 cm..+3 cm"``.
    option : str
        The command-line option the text came from, named in errors.

    Returns
    -------
    LiftRange
        The range (SI).

    Raises
    ------
    passym.core.errors.InputError
        If the text is malformed or LOW is not below HIGH.
    """
    side, lo_s, hi_s = _side_and_range(text, option)
    lo = to_si(lo_s, "length", source=option, field=side)
    hi = to_si(hi_s, "length", source=option, field=side)
    if not lo < hi:
        raise InputError(option, side, f"empty range {lo_s}..{hi_s}: LOW must be below HIGH")
    return LiftRange(side, lo, hi)


@dataclass(frozen=True)
class Added:
    """A point mass added on a leg's axis.

    Attributes
    ----------
    side : str
        The leg, ``"left"`` or ``"right"``.
    mass : float
        The added mass (kg).
    at : float
        Its position along the leg from the hip (m).
    """

    side: str
    mass: float
    at: float


def with_additions(
    walker: Walker, added: Iterable[Added], lift: dict[str, float] | None = None, name: str = ""
) -> Walker:
    """``walker`` with point masses ``added`` (on axis) and leg-length changes ``lift``.

    Parameters
    ----------
    walker : Walker
        The walker.
    added : iterable of Added
        The masses to add (those with zero mass are skipped).
    lift : dict of str to float or None
        Side to leg-length change (m; positive lengthens the leg, a lift under its foot).
    name : str
        Name of the new walker (default: ``walker``'s).

    Returns
    -------
    Walker
        The walker with the additions.

    Raises
    ------
    ValueError
        If a mass (original or added) lies beyond the end of its (changed) leg.
    """
    lift = lift or {}
    legs = {}
    for s in (LEFT, RIGHT):
        leg = walker.leg(s)
        L = leg.length + lift.get(s, 0.0)
        ms = list(leg.masses) + [
            PointMass(a.mass, a.at) for a in added if a.side == s and a.mass > 0
        ]
        for p in ms:
            if p.along > L + 1e-12:
                raise ValueError(
                    f"a mass at {p.along:g} m is beyond the end of the {L:g} m {s} leg"
                )
        legs[s] = Leg(L, tuple(ms))
    return Walker(
        walker.slope,
        walker.hip_mass,
        legs[LEFT],
        legs[RIGHT],
        gravity=walker.gravity,
        name=name or walker.name,
    )


@dataclass(frozen=True)
class SymOption:
    """One way of symmetrising: ``kind`` "exact" (equal L, S1, S2: walks exactly like a
    symmetric walker), "steps" (equal steps by the dynamics, moments still differ) or
    "closest" (the best the ranges allow, not symmetric).

    Attributes
    ----------
    kind : str
        ``"exact"``, ``"steps"`` or ``"closest"``.
    added : tuple of Added
        The added masses (non-zero only).
    lift : dict of str to float
        Side to leg-length change (m), non-zero only.
    total_added : float
        Total added mass (kg).
    walker : Walker
        The walker with the additions.
    asym_length : float
        Step-length asymmetry of its gait (fraction, eq. 3.29; NaN without a gait).
    asym_time : float
        Step-time asymmetry of its gait (fraction, eq. 3.29; NaN without a gait).
    gait : bool
        Whether a stride limit cycle was found.
    stable : bool
        Whether that gait is stable (all stride |λ| < 1).
    max_multiplier : float
        Largest stride Floquet multiplier modulus (NaN without a gait).
    conditions : dict of str to float
        The remaining matching conditions (``"L_l = L_r"``, ...) to their relative
        differences, see :func:`passym.walkers.match.matching_analysis`.
    within_limit : bool
        Whether ``total_added`` is within ``max_added``.
    explanation : str
        Why this option is what it is.
    """

    kind: str
    added: tuple[Added, ...]
    lift: dict[str, float]
    total_added: float
    walker: Walker = field(repr=False)
    asym_length: float
    asym_time: float
    gait: bool
    stable: bool
    max_multiplier: float
    conditions: dict[str, float]
    within_limit: bool
    explanation: str

    @property
    def symmetric(self) -> bool:
        """Whether the option has a gait with equal steps.

        Returns
        -------
        bool
            True if there is a gait and both asymmetries are within :data:`SYM_TOL`.
        """
        return self.gait and abs(self.asym_length) <= SYM_TOL and abs(self.asym_time) <= SYM_TOL

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the option.

        Returns
        -------
        dict
            The fields (SI; the asymmetries also in percent, non-finite values as None),
            ``symmetric``, and the conditions as ``conditions_after``.
        """
        return {
            "kind": self.kind,
            "added": [{"side": a.side, "mass": a.mass, "at": a.at} for a in self.added],
            "lift": dict(self.lift),
            "total_added": self.total_added,
            "asymmetry": {
                "length": _fin(self.asym_length),
                "time": _fin(self.asym_time),
                "length_percent": _pct(self.asym_length),
                "time_percent": _pct(self.asym_time),
            },
            "gait": self.gait,
            "stable": self.stable,
            "max_multiplier": _fin(self.max_multiplier),
            "symmetric": self.symmetric,
            "conditions_after": self.conditions,
            "within_limit": self.within_limit,
            "explanation": self.explanation,
        }


def _fin(v: Any) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def _pct(v: Any) -> float | None:
    return 100.0 * float(v) if v is not None and math.isfinite(v) else None


@dataclass(frozen=True)
class SymmetrizeResult:
    """Result of :func:`symmetrize`.

    Attributes
    ----------
    walker : Walker
        The walker as given.
    before : dict
        Its gait before: ``gait``, ``stable`` (bool), ``asym_length``, ``asym_time``
        (fraction) and in percent, ``max_multiplier``, ``conditions`` and a ``note``.
    needs : dict of str to float
        Left minus right leg differences: ``L_l - L_r`` (m), ``S1_l - S1_r``,
        ``C_l - C_r`` (kg m), ``S2_l - S2_r`` (kg m²), ``m_l - m_r`` (kg).
    analysis : tuple of str
        What the algebra says (see the module docstring).
    options : tuple of SymOption
        The options, symmetric-and-stable first, then within the limit, then by added mass.
    max_added : float
        The cap on the added mass (kg).
    message : str
        One line on the best option, or that there is none.
    """

    walker: Walker = field(repr=False)
    before: dict[str, Any]
    needs: dict[str, float]
    analysis: tuple[str, ...]
    options: tuple[SymOption, ...]
    max_added: float
    message: str

    @property
    def best(self) -> SymOption | None:
        """The first option that is symmetric, stable and within the limit.

        Returns
        -------
        SymOption or None
            That option, or None if there is none.
        """
        for o in self.options:
            if o.symmetric and o.stable and o.within_limit:
                return o
        return None

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the result.

        Returns
        -------
        dict
            The fields (the walker by name, options via :meth:`SymOption.as_dict`), ``best``
            as a 1-based option number or None, and the ``units`` used.
        """
        b = self.best
        return {
            "walker": self.walker.name,
            "before": self.before,
            "needs": self.needs,
            "analysis": list(self.analysis),
            "max_added": self.max_added,
            "options": [o.as_dict() for o in self.options],
            "best": None if b is None else self.options.index(b) + 1,
            "message": self.message,
            "units": {
                "mass": "kg",
                "at": "m from the hip",
                "lift": "m",
                "asymmetry": "fraction, eq. 3.29 (L - R)/(0.5 (L + R))",
                "S1": "kg*m",
                "S2": "kg*m^2",
            },
        }


# =========================================================================================
# evaluation of designs
# =========================================================================================
class _Designs:
    """Designs v = [m, a per add range..., lift per lift range...] -> walkers -> gaits."""

    def __init__(
        self,
        walker: Walker,
        adds: list[AddRange],
        lifts: list[LiftRange],
        max_added: float,
        x0: np.ndarray,
        t_max: float,
    ):
        self.walker, self.adds, self.lifts = walker, adds, lifts
        self.max_added, self.x0, self.t_max = max_added, x0, t_max
        lo, hi = [], []
        for r in adds:
            lo += [0.0, r.lower]
            hi += [max_added, r.upper]
        for q in lifts:
            lo.append(q.lower)
            hi.append(q.upper)
        self.lo, self.hi = np.array(lo), np.array(hi)
        self.n = self.lo.size
        self.cache: dict[bytes, tuple[float, ...]] = {}

    def split(self, v: np.ndarray) -> tuple[list[Added], dict[str, float]]:
        added = [
            Added(r.side, float(v[2 * i]), float(v[2 * i + 1])) for i, r in enumerate(self.adds)
        ]
        lift: dict[str, float] = {}
        for j, q in enumerate(self.lifts):
            lift[q.side] = lift.get(q.side, 0.0) + float(v[2 * len(self.adds) + j])
        return added, lift

    def walker_of(self, v: np.ndarray, name: str = "") -> Walker:
        added, lift = self.split(v)
        return with_additions(self.walker, added, lift, name=name)

    def evaluate(self, V: np.ndarray) -> np.ndarray:
        """(k, n) designs -> (k, 4): asym_length, asym_time, max |multiplier|, gait (1/0);
        NaN rows where the design is impossible or has no gait."""
        V = np.atleast_2d(V)
        out = np.full((V.shape[0], 4), np.nan)
        todo, ws = [], []
        for i, v in enumerate(V):
            key = np.asarray(v, dtype=float).tobytes()
            if key in self.cache:
                out[i] = self.cache[key]
                continue
            try:
                ws.append(self.walker_of(v))
                todo.append(i)
            except ValueError:
                out[i] = (np.nan, np.nan, np.nan, 0.0)
                self.cache[key] = tuple(out[i])
        if ws:
            bc = batch_cycles(ws, self.x0, self.t_max)
            for k, i in enumerate(todo):
                if bc.converged[k]:
                    al, at = bc.asymmetry(k)
                    row = (al, at, float(np.max(np.abs(bc.floquet(k)))), 1.0)
                else:
                    row = (np.nan, np.nan, np.nan, 0.0)
                out[i] = row
                self.cache[np.asarray(V[i], dtype=float).tobytes()] = row
        return out

    def residual_and_jacobian(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h = 1e-6 * np.maximum(self.hi - self.lo, 1e-3)
        pts = [v] + [
            np.minimum(v + h[j] * np.eye(self.n)[j], self.hi + 10 * h[j]) for j in range(self.n)
        ]
        ev = self.evaluate(np.array(pts))
        r0 = ev[0, :2]
        J = np.column_stack([(ev[1 + j, :2] - r0) / (pts[1 + j][j] - v[j]) for j in range(self.n)])
        return r0, J


# =========================================================================================
# the algebra
# =========================================================================================
def _moments(walker: Walker) -> dict[str, Any]:
    return {s: leg_moments(walker.leg(s)) for s in (LEFT, RIGHT)}


def _conditions(walker: Walker) -> dict[str, Any]:
    ma = matching_analysis(walker)
    return {k: float(v) for k, v in ma.conditions.items()}


def _exact_masses(
    walker: Walker, adds: list[AddRange], lengths: dict[str, Any]
) -> tuple[list[Added] | None, str]:
    """Least added mass making S1 and S2 equal (a linear programme over positions)."""
    mo = _moments(walker)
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


def _analysis(
    walker: Walker, adds: list[AddRange], lifts: list[LiftRange], max_added: float
) -> tuple[dict[str, float], list[str]]:
    mo = _moments(walker)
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


# =========================================================================================
# the search
# =========================================================================================
def _symmetric_gait(w: Walker, x0: np.ndarray, t_max: float) -> tuple[np.ndarray, str]:
    """(asym_length, asym_time, max |λ|, gait 1/0) of the *symmetric* gait of a walker with
    equal L, S1, S2: started from the period-1 gait of its symmetric equivalent (one mass
    per leg, :func:`passym.walkers.match.matching_analysis`), where the stride map of ``w``
    has a fixed point with equal steps; the walker's own start ``x0`` as a fallback."""
    note = ""
    start = x0
    se = matching_analysis(w).symmetric_equivalent
    if se is not None:
        fc = cyc.find_cycles(se, period=1)
        if fc.cycles:
            start = fc.cycles[0].x
        else:
            note = f"; its symmetric equivalent has no period-1 gait ({fc.message})"
    bc = batch_cycles([w], start, t_max)
    if not bc.converged[0]:
        return np.array([np.nan, np.nan, np.nan, 0.0]), note + "; but no gait was found"
    lam = float(np.max(np.abs(bc.floquet(0))))
    ev = np.array([*bc.asymmetry(0), lam, 1.0])
    if lam >= 1:
        note += (
            f"; but its symmetric gait is unstable (stride |λ| = {lam:.3g}): on this "
            "slope the symmetric walker it walks like has no stable gait"
        )
    return ev, note


def _option(
    kind: str,
    d: _Designs,
    added: list[Added],
    lift: dict[str, Any],
    ev: np.ndarray,
    explanation: str,
    name: str,
) -> SymOption:
    w = with_additions(d.walker, added, lift, name=name)
    total = float(sum(a.mass for a in added))
    gait = bool(ev[3] == 1.0)
    return SymOption(
        kind,
        tuple(a for a in added if a.mass > 0),
        {k: v for k, v in lift.items() if v != 0},
        total,
        w,
        float(ev[0]),
        float(ev[1]),
        gait,
        gait and bool(ev[2] < 1.0),
        float(ev[2]),
        _conditions(w),
        total <= d.max_added * (1 + 1e-9),
        explanation,
    )


def _vector(d: _Designs, added: list[Added], lift: dict[str, Any]) -> np.ndarray | None:
    """The design vector of an exact answer (one mass per range), or None if it has more."""
    v = np.zeros(d.n)
    used = [False] * len(d.adds)
    for a in added:
        for i, r in enumerate(d.adds):
            if not used[i] and r.side == a.side and r.lower - 1e-12 <= a.at <= r.upper + 1e-12:
                v[2 * i], v[2 * i + 1] = a.mass, a.at
                used[i] = True
                break
        else:
            return None
    for i, r in enumerate(d.adds):
        if not used[i]:
            v[2 * i + 1] = 0.5 * (r.lower + r.upper)
    seen: set[str] = set()
    for j, q in enumerate(d.lifts):  # the whole lift of a side on its first range
        if q.side not in seen:
            v[2 * len(d.adds) + j] = lift.get(q.side, 0.0)
            seen.add(q.side)
    return v


def _solve_steps(d: _Designs, starts: list[np.ndarray]) -> list[np.ndarray]:
    """Designs with zero step-length and step-time asymmetry, from each start: Gauss-Newton
    (least-norm steps) to a solution, then, when the design has more than two unknowns (a
    family of solutions), SLSQP along the family to the least added mass."""
    nm = 2 * len(d.adds)
    mass_idx = np.arange(0, nm, 2)
    sols = []

    def fun(v: np.ndarray) -> float:
        return float(np.sum(v[mass_idx]))

    def jac(v: np.ndarray) -> np.ndarray:
        g = np.zeros(d.n)
        g[mass_idx] = 1.0
        return g

    def ceq(v: np.ndarray) -> np.ndarray:
        r, _ = d.residual_and_jacobian(np.clip(v, d.lo, d.hi))
        return np.asarray(np.nan_to_num(r, nan=1.0) * 100.0, dtype=float)

    def ceq_j(v: np.ndarray) -> np.ndarray:
        _, J = d.residual_and_jacobian(np.clip(v, d.lo, d.hi))
        return np.asarray(np.nan_to_num(J, nan=0.0) * 100.0, dtype=float)

    cons = [{"type": "eq", "fun": ceq, "jac": ceq_j}]
    if len(d.adds) > 1:
        cons.append(
            {"type": "ineq", "fun": lambda v: d.max_added - fun(v), "jac": lambda v: -jac(v)}
        )
    for v0 in starts:
        v = _polish(d, np.clip(v0, d.lo, d.hi), iters=20)
        ev = d.evaluate(v[None])[0]
        if not (ev[3] == 1.0 and max(abs(ev[0]), abs(ev[1])) <= 1e-6):
            continue
        if d.n > 2:
            try:
                res = minimize(
                    fun,
                    v,
                    jac=jac,
                    bounds=list(zip(d.lo, d.hi, strict=True)),
                    constraints=cons,
                    method="SLSQP",
                    options={"maxiter": 40, "ftol": 1e-10},
                )
                vm = _polish(d, np.clip(res.x, d.lo, d.hi))
                em = d.evaluate(vm[None])[0]
                if em[3] == 1.0 and max(abs(em[0]), abs(em[1])) <= 1e-6 and fun(vm) < fun(v):
                    v = vm
            except (ValueError, np.linalg.LinAlgError):
                pass
        sols.append(v)
    return sols


def _polish(d: _Designs, v: np.ndarray, iters: int = 6) -> np.ndarray:
    """Gauss-Newton on the two asymmetries (least-norm steps, halved until the residual
    drops), within the bounds."""
    r, J = d.residual_and_jacobian(v)
    for _ in range(iters):
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(J))):
            break
        if np.max(np.abs(r)) <= SOLVE_TOL:
            break
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        lam = 1.0
        for _ in range(6):
            v_new = np.clip(v + lam * step, d.lo, d.hi)
            r_new = d.evaluate(v_new[None])[0, :2]
            if np.all(np.isfinite(r_new)) and np.max(np.abs(r_new)) < np.max(np.abs(r)):
                break
            lam *= 0.5
        else:
            break
        v = v_new
        r, J = d.residual_and_jacobian(v)
    return v


def symmetrize(
    walker: Walker,
    adds: list[AddRange],
    *,
    max_added: float | None = None,
    lifts: list[LiftRange] | None = None,
    n_starts: int = 4,
    seed: int = 0,
) -> SymmetrizeResult:
    """Options that make ``walker``'s left and right steps equal (see the module docstring).

    ``adds``: where masses may go; ``max_added`` (kg, default: the heavier leg's mass) caps
    the added mass; ``lifts``: allowed leg-length changes.

    Parameters
    ----------
    walker : Walker
        The (asymmetric) walker; it must have a gait.
    adds : list of AddRange
        Where masses may be added.
    max_added : float or None
        Cap on the total added mass (kg); default: the heavier leg's mass.
    lifts : list of LiftRange or None
        Allowed leg-length changes.
    n_starts : int
        Number of the Sobol scan's best points the numerical solve starts from.
    seed : int
        Seed of the scrambled Sobol scan.

    Returns
    -------
    SymmetrizeResult
        The analysis and the options, best first.

    Raises
    ------
    passym.core.errors.InputError
        If neither masses nor lifts are allowed, an add range starts beyond its leg, or
        ``max_added`` is not a positive mass.
    ValueError
        If ``walker`` has no gait to start from.
    """
    lifts = list(lifts or [])
    adds = list(adds)
    if not adds and not lifts:
        raise InputError(
            "--add", "", 'say where masses may be added, e.g. --add "right:0.1 m..0.9 m"'
        )
    for r in adds:
        if r.lower > walker.leg(r.side).length + max(
            (q.upper for q in lifts if q.side == r.side), default=0.0
        ):
            raise InputError(
                "--add",
                r.side,
                f"{r.lower:g} m is beyond the end of the "
                f"{walker.leg(r.side).length:g} m {r.side} leg",
            )
    if max_added is None:
        max_added = max(walker.left.mass, walker.right.mass)
    if not (math.isfinite(max_added) and max_added > 0):
        raise InputError("--max-added", "", f"must be a positive mass, got {max_added!r}")
    found = cyc.find_cycles(walker)
    if not found.cycles:
        raise ValueError(
            f"{walker.name or 'walker'}: {found.message}; symmetrising needs a gait to start from"
        )
    c = found.cycles[0]
    sec = cyc.section(walker, period=2)
    x0 = np.asarray(c.x, dtype=float)  # left stance (find_cycles' default)
    t_max = 20.0 / float(sec.scale[1])
    d = _Designs(walker, adds, lifts, float(max_added), x0, t_max)
    bc = batch_cycles([walker], x0, t_max)
    al, at = bc.asymmetry(0)
    before = {
        "gait": bool(bc.converged[0]),
        "asym_length": _fin(al),
        "asym_time": _fin(at),
        "asym_length_percent": _pct(al),
        "asym_time_percent": _pct(at),
        "stable": bool(bc.converged[0] and np.max(np.abs(bc.floquet(0))) < 1),
        "max_multiplier": _fin(float(np.max(np.abs(bc.floquet(0))))) if bc.converged[0] else None,
        "conditions": _conditions(walker),
        "note": found.message,
    }
    needs, notes = _analysis(walker, adds, lifts, float(max_added))
    options: list[SymOption] = []
    # 1. exact: lengths by a lift, moments by the linear programme
    mo = _moments(walker)
    dL = mo[LEFT]["L"] - mo[RIGHT]["L"]
    lift_exact: dict[str, Any] | None = {}
    if abs(dL) > 1e-12:
        lift_exact = None
        for lr in sorted(lifts, key=lambda q: 0 if q.side == (RIGHT if dL > 0 else LEFT) else 1):
            need = dL if lr.side == RIGHT else -dL
            if lr.lower <= need <= lr.upper:
                lift_exact = {lr.side: need}
                break
    exact_v = None
    if lift_exact is None:
        notes.append("no exact option: the leg lengths cannot be made equal within the ranges")
    elif abs(needs["C_l - C_r"]) > 1e-12:
        pass
    else:
        lengths = {s: walker.leg(s).length + lift_exact.get(s, 0.0) for s in (LEFT, RIGHT)}
        added, why = _exact_masses(walker, adds, lengths)
        if added is None:
            notes.append(f"no exact option: {why}")
        else:
            v = _vector(d, added, lift_exact)
            w = with_additions(walker, added, lift_exact)
            ev, gait_note = _symmetric_gait(w, x0, t_max)
            total = sum(a.mass for a in added)
            expl = (
                "equal L, S1 and S2 on both legs: walks exactly like a symmetric walker "
                f"(least added mass for that, {total:.4g} kg"
                + (" — more than --max-added" if total > max_added * (1 + 1e-9) else "")
                + ")"
                + gait_note
            )
            options.append(_option("exact", d, added, lift_exact, ev, expl, _name(walker, 1)))
            exact_v = v
    # 2. equal steps by the dynamics (least added mass), from a Sobol scan
    if d.n:
        from scipy.stats import qmc

        n_scan = 2 ** math.ceil(math.log2(32 * d.n))  # Sobol balance: a power of 2
        U = qmc.Sobol(d.n, scramble=True, rng=seed).random(n_scan)
        V = d.lo + U * (d.hi - d.lo)
        ev = d.evaluate(V)
        score = np.where(ev[:, 3] == 1.0, np.max(np.abs(ev[:, :2]), axis=1), np.inf)
        score = np.where(np.isfinite(score), score, np.inf)
        order = np.argsort(score, kind="stable")
        starts = [V[i] for i in order[:n_starts] if np.isfinite(score[i])]
        if exact_v is not None:
            starts.insert(0, exact_v)
        sols = _solve_steps(d, starts)
        seen = [o for o in options]
        for v in sorted(sols, key=lambda v: float(np.sum(v[0 : 2 * len(d.adds) : 2]))):
            added, lift = d.split(v)
            if any(_same(added, lift, o.added, o.lift, d.max_added) for o in seen):
                continue
            e = d.evaluate(v[None])[0]
            w = d.walker_of(v)
            cond = _conditions(w)
            bad = ", ".join(f"{k} off by {val:.3%}" for k, val in cond.items() if val > 1e-6)
            if not bad:
                expl = (
                    "equal L, S1 and S2 on both legs (found numerically): walks exactly "
                    "like a symmetric walker"
                )
                kind = "exact"
            else:
                expl = (
                    "equal step lengths and times by the dynamics (solved numerically), "
                    f"but the legs' moments still differ ({bad}): the legs swing "
                    "differently, the joint angles differ left to right"
                )
                kind = "steps"
            if e[2] >= 1:
                expl += f"; the gait is unstable (|λ| = {e[2]:.3g})"
            opt = _option(kind, d, added, lift, e, expl, _name(walker, 0))
            options.append(opt)
            seen.append(opt)
        if not any(o.symmetric for o in options):
            # 3. the closest the ranges allow
            i0 = order[0] if np.isfinite(score[order[0]]) else None
            if i0 is not None:
                v0 = V[i0]

                def fr(v: np.ndarray) -> np.ndarray:
                    return np.asarray(np.nan_to_num(d.residual_and_jacobian(v)[0], nan=1.0))

                def fj(v: np.ndarray) -> np.ndarray:
                    return np.asarray(np.nan_to_num(d.residual_and_jacobian(v)[1], nan=0.0))

                ls = least_squares(fr, v0, jac=fj, bounds=(d.lo, d.hi), max_nfev=30)
                v = ls.x
                e = d.evaluate(v[None])[0]
                added, lift = d.split(v)
                options.append(
                    _option(
                        "closest",
                        d,
                        added,
                        lift,
                        e,
                        "no option within the ranges equalises the steps: the "
                        "least asymmetry they allow (see the analysis for why)",
                        _name(walker, 0),
                    )
                )
    options.sort(
        key=lambda o: (
            not (o.symmetric and o.stable),
            not o.within_limit,
            o.total_added + (0.0 if o.kind == "exact" else 1e-12),
        )
    )
    options = [
        SymOption(
            o.kind,
            o.added,
            o.lift,
            o.total_added,
            with_additions(walker, o.added, o.lift, name=_name(walker, k)),
            o.asym_length,
            o.asym_time,
            o.gait,
            o.stable,
            o.max_multiplier,
            o.conditions,
            o.within_limit,
            o.explanation,
        )
        for k, o in enumerate(options, start=1)
    ]
    best = next((o for o in options if o.symmetric and o.stable and o.within_limit), None)
    if best is None:
        msg = "no option makes the steps equal with a stable gait within the limits"
    else:
        msg = (
            f"option {options.index(best) + 1} ({best.kind}): {best.total_added:.4g} kg added"
            + (
                f", lift {', '.join(f'{s} {v * 100:+.3g} cm' for s, v in best.lift.items())}"
                if best.lift
                else ""
            )
            + f"; asymmetry {_fmt(before['asym_length'])} -> {best.asym_length:+.2e} (length), "
            f"{_fmt(before['asym_time'])} -> {best.asym_time:+.2e} (time)"
        )
    return SymmetrizeResult(
        walker, before, needs, tuple(notes), tuple(options), float(max_added), msg
    )


def _same(
    added_a: Iterable[Added],
    lift_a: dict[str, float],
    added_b: Iterable[Added],
    lift_b: dict[str, float],
    scale: float,
) -> bool:
    """Whether two options add the same masses at the same places and the same lifts."""

    def norm(
        added: Iterable[Added], lift: dict[str, float]
    ) -> tuple[list[tuple[str, float, float]], dict[str, float]]:
        ms = sorted((a.side, a.at, a.mass) for a in added if a.mass > 1e-9 * scale)
        return ms, {k: v for k, v in lift.items() if abs(v) > 1e-9}

    (ma, la), (mb, lb) = norm(added_a, lift_a), norm(added_b, lift_b)
    if len(ma) != len(mb) or set(la) != set(lb):
        return False
    for (sa, aa, wa), (sb, ab, wb) in zip(ma, mb, strict=True):
        if sa != sb or abs(aa - ab) > 1e-5 or abs(wa - wb) > 1e-5 * max(scale, 1e-9):
            return False
    return all(abs(la[k] - lb[k]) <= 1e-6 for k in la)


def _fmt(v: Any) -> str:
    return "n/a" if v is None else f"{v:+.2e}"


def _name(walker: Walker, k: int) -> str:
    base = walker.name or "walker"
    return f"{base}, symmetrised (option {k})" if k else f"{base}, symmetrised"
