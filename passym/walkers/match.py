"""Which physically different walkers walk alike, and designing them.

From the algebra (:mod:`passym.walkers.kmc`): a walker's motion is decided by its slope, g and
7 quantities, M_tot, L_l, L_r, S1_l, S2_l, S1_r, S2_r (+ C_l, C_r off axis); passively only
their ratios (a common mass factor changes nothing). Hence, for walkers on the same slope in
the same gravity:

* Two walkers match exactly iff, up to one common mass factor λ, they have the same leg
  lengths leg by leg, the same S1, S2 (and C) leg by leg, and the same total mass. How the
  total is split among hip, left leg and right leg is free.
* An asymmetric walker matches a symmetric one iff L_l = L_r, S1_l = S1_r, S2_l = S2_r
  (C_l = C_r): its legs may differ in mass and mass layout as long as these moments agree.
  Unequal leg lengths can never match a symmetric walker (L_k = M1,2/G2 is a KMC ratio).
* One mass per leg (the thesis's model): S1 and S2 fix that mass (m = S1²/S2) and its
  place (a = S2/S1), hence the hip mass too, so the only matches are the walker itself and
  its uniformly scaled copies; an asymmetric one-mass walker matches no symmetric walker.
  That is the thesis's "no exact match", true only under that assumption.
* With two or more masses per leg (or a hip mass to trade), matches are a family: each leg's
  mass can be anything with ``m_k ≥ S1_k²/S2_k`` (Cauchy-Schwarz, equality for a single mass;
  ``(S1² + C²)/S2`` off axis) and the hip takes the rest, ``m_hip = M_tot − m_l − m_r ≥ 0``.
  A 2-mass leg of given (m, S1, S2) has one free position parameter (mass placement along
  [0, L]), so an on-axis design with K masses per leg and nothing fixed has a solution family
  of dimension 4K − 4 (6K − 6 off axis).

:func:`design_matched_walker` finds such walkers by bounded least squares on the coefficients
(the approach of :mod:`passym.chains.design`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares

from ..chains.design import family_dimension
from ..chains.model import PointMass
from .kmc import SIDES, has_off_axis, kmc_values, leg_moments, reduced_quantities
from .model import LEFT, RIGHT, Leg, Walker

RTOL = 1e-9
DESIGN_TOL = 1e-10


# ---------------------------------------------------------------------------------------------
# analysis
# ---------------------------------------------------------------------------------------------
def _rel(a: float, b: float) -> float:
    den = max(abs(a), abs(b))
    return 0.0 if den == 0 else abs(a - b) / den


def min_leg_mass(leg: Leg) -> float:
    """Least mass of any leg with this leg's S1, C and S2 (a single point mass has it).

    Parameters
    ----------
    leg : Leg
        The leg.

    Returns
    -------
    float
        ``(S1² + C²) / S2`` (kg): S1, C the first moments along and across (kg m) and S2
        the second moment (kg m²) about the hip.
    """
    m = leg_moments(leg)
    return (m["S1"] ** 2 + m["C"] ** 2) / m["S2"]


def single_mass_leg(leg: Leg) -> Leg:
    """The one-mass leg with the same length, S1, C and S2 (mass ``min_leg_mass``).

    Parameters
    ----------
    leg : Leg
        The leg.

    Returns
    -------
    Leg
        A leg of the same length with one point mass ``(S1² + C²)/S2`` (kg) at
        ``S2 S1/(S1² + C²)`` along and ``S2 C/(S1² + C²)`` across (m, from the hip).
    """
    m = leg_moments(leg)
    r2 = m["S1"] ** 2 + m["C"] ** 2
    mass = r2 / m["S2"]
    return Leg(leg.length, (PointMass(mass, m["S2"] * m["S1"] / r2, m["S2"] * m["C"] / r2),))


@dataclass(frozen=True)
class MatchingAnalysis:
    """What the algebra says about matching ``walker`` (see the module docstring).

    Attributes
    ----------
    walker_name : str
        The walker's name.
    symmetric : bool
        Physically symmetric (identical legs).
    walks_like_symmetric : bool
        Has the coefficients of a symmetric walker.
    conditions : dict of str to float
        Condition (``"L_l = L_r"``, ``"S1_l = S1_r"``, ``"S2_l = S2_r"`` and, off axis,
        ``"C_l = C_r"``) to its relative difference (0 when met).
    reduced : dict of str to float
        The reduced quantities (:func:`passym.walkers.kmc.reduced_quantities`, off axis
        included): M_tot (kg), L (m), S1, C (kg m), S2 (kg m²) per leg.
    leg_mass_min : dict of str to float
        Side to the least possible leg mass with that leg's moments (kg).
    leg_mass_max : dict of str to float
        Side to the largest leg mass (kg), with the other leg at its least and no hip mass.
    hip_mass_max : float
        Largest hip mass of a match (kg): M_tot minus both least leg masses.
    slack : float
        M_tot − Σ least leg masses (kg): 0 means the walker is the only match.
    symmetric_equivalent : Walker or None
        A symmetric one-mass-per-leg walker that walks exactly alike, if there is one.
    by_masses_per_leg : dict of int to str
        Masses per leg K (1, 2) to a statement of which walkers match.
    notes : tuple of str
        Further statements for the report.
    """

    walker_name: str
    symmetric: bool  # physically symmetric (identical legs)
    walks_like_symmetric: bool  # coefficients of a symmetric walker
    conditions: dict[str, float]  # condition -> relative difference (0 when met)
    reduced: dict[str, float]
    leg_mass_min: dict[str, float]  # side -> least possible leg mass with this leg's moments
    leg_mass_max: dict[str, float]  # side -> largest, with the other leg at its least, no hip
    hip_mass_max: float
    slack: float  # M_tot − Σ least leg masses: 0 means the walker is the only match
    symmetric_equivalent: Walker | None
    by_masses_per_leg: dict[int, str]  # K -> statement
    notes: tuple[str, ...] = field(default=())

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the analysis.

        Returns
        -------
        dict
            The fields by name (``walker`` for ``walker_name``; the symmetric equivalent as
            its hip mass and one leg's ``length``, ``mass``, ``at``, ``across`` in SI, or
            None; ``by_masses_per_leg`` keyed by strings; ``notes`` as a list).
        """
        return {
            "walker": self.walker_name,
            "symmetric": self.symmetric,
            "walks_like_symmetric": self.walks_like_symmetric,
            "conditions": self.conditions,
            "reduced": self.reduced,
            "leg_mass_min": self.leg_mass_min,
            "leg_mass_max": self.leg_mass_max,
            "hip_mass_max": self.hip_mass_max,
            "slack": self.slack,
            "symmetric_equivalent": None
            if self.symmetric_equivalent is None
            else {
                "hip_mass": self.symmetric_equivalent.hip_mass,
                "leg": {
                    "length": self.symmetric_equivalent.left.length,
                    "mass": self.symmetric_equivalent.left.masses[0].mass,
                    "at": self.symmetric_equivalent.left.masses[0].along,
                    "across": self.symmetric_equivalent.left.masses[0].across,
                },
            },
            "by_masses_per_leg": {str(k): v for k, v in self.by_masses_per_leg.items()},
            "notes": list(self.notes),
        }


def matching_analysis(walker: Walker, *, rtol: float = RTOL) -> MatchingAnalysis:
    """Whether ``walker`` walks like a symmetric walker, and which walkers can match it.

    Parameters
    ----------
    walker : Walker
        The walker to analyse.
    rtol : float
        Relative difference up to which a matching condition counts as met.

    Returns
    -------
    MatchingAnalysis
        The conditions, the mass bounds of a match and statements on the matches.
    """
    q = reduced_quantities(walker, off_axis=True)
    conditions = {
        "L_l = L_r": _rel(q["L_l"], q["L_r"]),
        "S1_l = S1_r": _rel(q["S1_l"], q["S1_r"]),
        "S2_l = S2_r": _rel(q["S2_l"], q["S2_r"]),
    }
    if has_off_axis(walker):
        c = max(abs(q["C_l"]), abs(q["C_r"]))
        conditions["C_l = C_r"] = (
            0.0 if c == 0 else abs(q["C_l"] - q["C_r"]) / max(c, abs(q["S1_l"]), abs(q["S1_r"]))
        )
    like_sym = all(v <= rtol for v in conditions.values())
    mins = {s: min_leg_mass(walker.leg(s)) for s in SIDES}
    M = walker.total_mass
    slack = M - mins[LEFT] - mins[RIGHT]
    maxs = {LEFT: M - mins[RIGHT], RIGHT: M - mins[LEFT]}
    sym_eq = None
    notes: list[str] = []
    if like_sym:
        leg = single_mass_leg(walker.left)
        sym_eq = Walker(
            walker.slope,
            M - 2 * leg.mass,
            leg,
            leg,
            gravity=walker.gravity,
            name=f"symmetric equivalent of {walker.name or 'walker'}",
        )
        notes.append(
            "walks exactly like a symmetric walker (e.g. symmetric_equivalent: one "
            "mass per leg at S2/S1 from the hip, the rest at the hip)"
        )
    else:
        bad = [k for k, v in conditions.items() if v > rtol]
        why = ", ".join(bad)
        if conditions["L_l = L_r"] > rtol:
            why += " (leg lengths are coefficient ratios: no mass layout can fix them)"
        notes.append(f"cannot walk exactly like any symmetric walker: {why}")
    one = (
        "one mass per leg: each mass and its place are forced (m = S1^2/S2 at S2/S1 from "
        "the hip) and the hip mass is the rest, so exactly one one-mass-per-leg walker "
        "matches (up to a common mass factor): "
    )
    if all(len(walker.leg(s).masses) == 1 and walker.leg(s).masses[0].across == 0 for s in SIDES):
        one += "this walker itself"
    else:
        one += f"legs of {mins[LEFT]:.6g} and {mins[RIGHT]:.6g} kg with a {slack:.6g} kg hip"
    if any(len(walker.leg(s).masses) == 1 for s in SIDES) and not walker.is_symmetric and like_sym:
        notes.append("note: legs of one mass each with equal S1, S2 are identical legs")
    if slack <= rtol * M:
        two = (
            "no physically different match with any number of masses per leg: every leg is "
            "at its least mass (a single point mass) and the hip mass is 0"
        )
    else:
        two = (
            f"a family of physically different matches: leg masses m_l in "
            f"[{mins[LEFT]:.6g}, {maxs[LEFT]:.6g}] kg and m_r in [{mins[RIGHT]:.6g}, "
            f"{maxs[RIGHT]:.6g}] kg with m_l + m_r <= {M:.6g} kg (the hip takes the rest); "
            "each 2-mass leg has one more free placement parameter; legs as long as these"
        )
    notes.append(
        "every match keeps the slope, the leg lengths and the ratios "
        "M_tot : S1 : S2 leg by leg (up to one common mass factor)"
    )
    return MatchingAnalysis(
        walker.name,
        walker.is_symmetric,
        like_sym,
        conditions,
        q,
        mins,
        maxs,
        slack,
        slack,
        sym_eq,
        {1: one, 2: two},
        tuple(notes),
    )


def can_match_symmetric(walker: Walker, *, rtol: float = RTOL) -> bool:
    """Whether ``walker`` (asymmetric or not) walks exactly like some symmetric walker.

    True iff L_l = L_r, S1_l = S1_r, S2_l = S2_r (and C_l = C_r): the legs' masses and how the
    total splits between hip and legs do not matter. An asymmetric walker with one mass per
    leg, or with legs of different lengths, never does.

    Parameters
    ----------
    walker : Walker
        The walker.
    rtol : float
        Relative difference up to which a matching condition counts as met.

    Returns
    -------
    bool
        True if ``walker`` has the coefficients of a symmetric walker.
    """
    return matching_analysis(walker, rtol=rtol).walks_like_symmetric


# ---------------------------------------------------------------------------------------------
# design
# ---------------------------------------------------------------------------------------------
_PARAM = re.compile(r"^(?:(hip)|(left|right)\.(m|a|c)(\d+))$")


@dataclass(frozen=True)
class WalkerParameter:
    """A design variable: ``hip`` (kg), or ``left.m1`` (kg), ``left.a1`` (m along from the hip),
    ``left.c1`` (m across) of mass 1 on the left leg, ...

    Attributes
    ----------
    name : str
        The normalised parameter name (see :func:`parse_parameter`).
    lower : float
        Lower bound (kg or m).
    upper : float
        Upper bound (kg or m).
    """

    name: str
    lower: float
    upper: float


def parse_parameter(name: str, k: int) -> str:
    """Normalise and check a parameter name against ``k`` masses per leg.

    Parameters
    ----------
    name : str
        A parameter name: ``hip``, or ``<side>.<m|a|c><i>`` (``_`` may stand for ``.``;
        case is ignored).
    k : int
        Number of masses per leg (``i`` must be in 1..k).

    Returns
    -------
    str
        The normalised name, e.g. ``"left.m1"``.

    Raises
    ------
    ValueError
        If ``name`` is no parameter name, or its mass number is out of range.
    """
    nm = name.strip().lower().replace("_", ".")
    m = _PARAM.match(nm)
    if not m:
        raise ValueError(
            f"{name!r} is not a walker design parameter (use hip, left.m1, "
            "left.a1, left.c1, right.m2, ...)"
        )
    if m.group(4) is not None and not 1 <= int(m.group(4)) <= k:
        raise ValueError(f"{name!r}: mass number must be 1..{k}")
    return nm


@dataclass(frozen=True)
class WalkerLayout:
    """The design variables of a walker with ``k`` masses per leg.

    Attributes
    ----------
    k : int
        Masses per leg.
    lengths : dict of str to float
        Side to leg length (m).
    off_axis : bool
        Whether the masses may sit off the leg's axis (``c`` parameters free).
    slope : float
        Slope angle (rad).
    gravity : float
        Gravitational acceleration (m/s²).
    free : tuple of WalkerParameter
        The free parameters, in the order of the design vector.
    fixed : dict of str to float
        Fixed parameters by name (kg or m); on axis this includes every offset at 0.
    """

    k: int
    lengths: dict[str, float]  # side -> leg length
    off_axis: bool
    slope: float
    gravity: float
    free: tuple[WalkerParameter, ...]
    fixed: dict[str, float]

    def build(self, x: Sequence[float] | npt.NDArray[np.float64], name: str = "") -> Walker:
        """The walker with the free parameters set to ``x``.

        Parameters
        ----------
        x : sequence of float or numpy.ndarray, shape (len(free),)
            Values of the free parameters, in the order of ``free`` (kg or m).
        name : str
            Name of the walker.

        Returns
        -------
        Walker
            The walker.
        """
        vals = dict(self.fixed)
        vals.update({p.name: float(v) for p, v in zip(self.free, x, strict=True)})
        legs = {}
        for s in SIDES:
            legs[s] = Leg(
                self.lengths[s],
                tuple(
                    PointMass(vals[f"{s}.m{p}"], vals[f"{s}.a{p}"], vals.get(f"{s}.c{p}", 0.0))
                    for p in range(1, self.k + 1)
                ),
            )
        return Walker(
            self.slope, vals["hip"], legs[LEFT], legs[RIGHT], gravity=self.gravity, name=name
        )


def walker_layout(
    target: Walker,
    k: int,
    *,
    fixed: Mapping[str, float] | None = None,
    bounds: Mapping[str, Sequence[float]] | None = None,
    lengths: Mapping[str, float] | None = None,
    off_axis: bool | None = None,
) -> WalkerLayout:
    """Free parameters and bounds: masses in [1e-4, 2] × M_tot (hip from 0), positions on the
    leg [0, L], offsets within ±L/4; leg lengths from the target unless ``lengths`` says.

    Parameters
    ----------
    target : Walker
        The walker to match (its total mass sets the mass bounds, its slope, gravity and
        leg lengths are kept).
    k : int
        Masses per leg, at least 1.
    fixed : mapping of str to float or None
        Parameters held fixed (kg or m), by name (see :func:`parse_parameter`).
    bounds : mapping of str to (float, float) or None
        Per-parameter ``(lower, upper)`` (kg or m) replacing the defaults; positions along
        the leg are still clipped to [0, L].
    lengths : mapping of str to float or None
        Side (``"left"``, ``"right"``) to leg length (m) replacing the target's.
    off_axis : bool or None
        Let the masses sit off the leg's axis; None: only if the target has off-axis masses.

    Returns
    -------
    WalkerLayout
        The free parameters with their bounds, and the fixed ones.

    Raises
    ------
    ValueError
        If ``k`` < 1, a length or parameter name is invalid, bounds are empty, or an offset
        is fixed without ``off_axis``.
    """
    if k < 1:
        raise ValueError("masses_per_leg must be at least 1")
    off = has_off_axis(target) if off_axis is None else off_axis
    M = target.total_mass
    lens = {s: target.leg(s).length for s in SIDES}
    for s, v in (lengths or {}).items():
        if s not in SIDES:
            raise ValueError(f"lengths: unknown leg {s!r} (use left or right)")
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"lengths: {s} leg length must be positive, got {v!r}")
        lens[s] = float(v)
    fixed_ = {parse_parameter(n, k): float(v) for n, v in (fixed or {}).items()}
    bounds_ = {parse_parameter(n, k): tuple(map(float, b)) for n, b in (bounds or {}).items()}
    names = ["hip"] + [
        f"{s}.{kind}{p}"
        for s in SIDES
        for p in range(1, k + 1)
        for kind in (("m", "a", "c") if off else ("m", "a"))
    ]
    free = []
    for nm in names:
        if nm in fixed_:
            continue
        side = nm.split(".")[0]
        kind = "h" if nm == "hip" else nm.split(".")[1][0]
        L = lens.get(side, 1.0)
        lo, hi = {"h": (0.0, 2 * M), "m": (1e-4 * M, 2 * M), "a": (0.0, L), "c": (-L / 4, L / 4)}[
            kind
        ]
        lo, hi = bounds_.get(nm, (lo, hi))
        if kind == "a":
            lo, hi = max(lo, 0.0), min(hi, L)
        if not lo < hi:
            raise ValueError(f"empty bounds for {nm}: [{lo}, {hi}]")
        free.append(WalkerParameter(nm, lo, hi))
    for nm in fixed_:
        if nm.split(".")[-1][0] == "c" and not off:
            raise ValueError(f"{nm}: offsets need off_axis=True")
    if not off:
        for s in SIDES:
            for p in range(1, k + 1):
                fixed_.setdefault(f"{s}.c{p}", 0.0)
    return WalkerLayout(k, lens, off, target.slope, target.gravity, tuple(free), fixed_)


@dataclass(frozen=True)
class WalkerDesign:
    """One designed walker.

    Attributes
    ----------
    walker : Walker
        The walker.
    residuals : dict of str to float
        Coefficient (KMC) name to its relative residual against the target's.
    max_residual : float
        The largest of ``residuals``.
    """

    walker: Walker
    residuals: dict[str, float]  # coefficient -> relative residual against the target
    max_residual: float


@dataclass(frozen=True)
class WalkerDesignResult:
    """Result of :func:`design_matched_walker`.

    Attributes
    ----------
    status : str
        ``"ok"`` (``count`` designs found), ``"partial"`` (fewer) or ``"infeasible"``
        (none).
    message : str
        What was found, or why nothing was.
    designs : tuple of WalkerDesign
        The matched walkers, physically different from the target and from each other.
    family_dimension : int
        Dimension of the solution family at the first design (or at the best point).
    free_parameters : tuple of str
        Names of the free parameters.
    equations : tuple of str
        Names of the coefficients matched.
    closest : WalkerDesign or None
        When infeasible: the least-squares best walker found.
    """

    status: str  # "ok", "partial", "infeasible"
    message: str
    designs: tuple[WalkerDesign, ...]
    family_dimension: int
    free_parameters: tuple[str, ...]
    equations: tuple[str, ...]
    closest: WalkerDesign | None = None


def _scales(kt: dict[str, float]) -> npt.NDArray[np.float64]:
    out = []
    for nm, v in kt.items():
        if nm.endswith(("s", "c")):
            out.append(math.hypot(kt[nm[:-1]], v))
        else:
            out.append(abs(v))
    sc: npt.NDArray[np.float64] = np.maximum(np.array(out), 1e-300)
    return sc


def _residual_dict(w: Walker, kt: dict[str, float], off: bool) -> dict[str, float]:
    kw = kmc_values(w, off)
    sc = _scales(kt)
    return {nm: float(abs(kw[nm] - kt[nm]) / s) for nm, s in zip(kt, sc, strict=True)}


def design_matched_walker(
    target: Walker,
    masses_per_leg: int = 2,
    *,
    fixed: dict[str, float] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    lengths: dict[str, float] | None = None,
    off_axis: bool | None = None,
    count: int = 1,
    seed: int = 0,
    max_starts: int | None = None,
    name: str = "",
) -> WalkerDesignResult:
    """Find physically different walkers with every coefficient of ``target`` (scale 1).

    Parameters
    ----------
    target : Walker
        The walker to match.
    masses_per_leg : int
        Point masses on each leg of the designs.
    fixed : dict of str to float or None
        e.g. ``{"hip": 11.0, "left.m1": 3.6}`` (SI) held fixed: a heavier hip and left thigh.
    bounds : dict of str to (float, float) or None
        per-parameter ``(lower, upper)`` (SI).
    lengths : dict of str to float or None
        override leg lengths (m; default: the target's, which an exact match needs); a
        different length makes the design infeasible and ``closest`` the least-squares best.
    off_axis : bool or None
        Let the masses sit off the leg's axis; None: only if the target has off-axis masses.
    count : int
        Number of different designs wanted.
    seed : int
        Seed of the random starting points.
    max_starts : int or None
        Most least-squares starts (default ``40 count + 40``).
    name : str
        Name of the designs (default ``"matched to <target name>"``; later ones get
        ``" (2)"``, ...).

    Returns
    -------
    WalkerDesignResult
        ``status`` "ok" (``count`` designs), "partial" or "infeasible" (with ``closest``).
        Each design's KMCs are within ``1e-10`` relative of the target's.

    Raises
    ------
    ValueError
        If every parameter is fixed, or the layout is invalid (see :func:`walker_layout`).
    """
    layout = walker_layout(
        target, masses_per_leg, fixed=fixed, bounds=bounds, lengths=lengths, off_axis=off_axis
    )
    off = layout.off_axis
    kt = kmc_values(target, off)
    names = list(kt)
    t = np.array([kt[n] for n in names])
    sc = _scales(kt)

    def fn(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Scaled coefficient residuals of the design ``x``.

        Parameters
        ----------
        x : numpy.ndarray, shape (len(layout.free),)
            Values of the free parameters (kg or m).

        Returns
        -------
        numpy.ndarray, shape (len(names),)
            (KMC of the design − target KMC) / scale; 1e3 everywhere if ``x`` is no walker.
        """
        try:
            kw = kmc_values(layout.build(x), off)
        except ValueError:  # e.g. an inertia-free leg
            return np.full(t.size, 1e3)
        res: npt.NDArray[np.float64] = (np.array([kw[n] for n in names]) - t) / sc
        return res

    lo = np.array([p.lower for p in layout.free])
    hi = np.array([p.upper for p in layout.free])
    if lo.size == 0:
        raise ValueError("nothing left to design: every parameter is fixed")
    rng = np.random.default_rng(seed)
    found: list[npt.NDArray[np.float64]] = []
    best_x, best_cost, family = None, np.inf, None
    target_x = _target_vector(target, layout)
    hit_target = False
    for _ in range(max_starts or 40 * count + 40):
        if len(found) >= count:
            break
        x0 = np.array(
            [
                np.exp(rng.uniform(np.log(max(p.lower, 1e-3)), np.log(p.upper)))
                if p.name.split(".")[-1][0] in "hm"
                else rng.uniform(p.lower, p.upper)
                for p in layout.free
            ]
        )
        x0 = np.clip(x0, lo, hi)
        x_scale = np.maximum(np.abs(x0), 1e-3 * (hi - lo))
        sol = least_squares(
            fn,
            x0,
            bounds=(lo, hi),
            method="trf",
            x_scale=x_scale,
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=3000,
        )
        x = sol.x
        r = float(np.max(np.abs(fn(x))))
        if r < best_cost:
            best_x, best_cost = x, r
        if r > DESIGN_TOL:
            continue
        if target_x is not None and np.all(
            np.abs(x - target_x) <= 1e-6 * np.maximum(np.abs(x), 1e-9)
        ):
            hit_target = True  # the target itself
            continue
        if any(np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-9)) < 1e-3 for y in found):
            continue
        found.append(x)
        if family is None:
            family = family_dimension(fn, x)
    free_names = tuple(p.name for p in layout.free)
    if family is None:
        family = family_dimension(fn, best_x) if best_x is not None else 0
    base = name or f"matched to {target.name or 'target'}"

    def make(x: npt.NDArray[np.float64], i: int) -> WalkerDesign:
        """The :class:`WalkerDesign` of the design vector ``x``.

        Parameters
        ----------
        x : numpy.ndarray, shape (len(layout.free),)
            Values of the free parameters (kg or m).
        i : int
            Design number (1 for the first; 0 for the closest of an infeasible design).

        Returns
        -------
        WalkerDesign
            The walker and its residuals against the target.
        """
        w = layout.build(x, name=base if i <= 1 else f"{base} ({i})")
        res = _residual_dict(w, kt, off)
        return WalkerDesign(w, res, max(res.values()))

    designs = tuple(make(x, i) for i, x in enumerate(found, start=1))
    if not designs:
        closest = make(best_x, 0) if best_x is not None else None
        why = ""
        if any(abs(layout.lengths[s] - target.leg(s).length) > 1e-12 for s in SIDES):
            why = " (leg lengths differ from the target's; L = M1,2/G2 cannot match)"
        if hit_target and family == 0:
            return WalkerDesignResult(
                "infeasible",
                "the only walker of this layout with the target's coefficients is "
                "the target itself (with one mass per leg S1 and S2 fix each mass and its place; "
                "allow more masses per leg)",
                (),
                family,
                free_names,
                tuple(names),
                closest,
            )
        return WalkerDesignResult(
            "infeasible",
            "no walker within the bounds matches the target's "
            f"coefficients (best max relative residual {best_cost:.3g}){why}",
            (),
            family,
            free_names,
            tuple(names),
            closest,
        )
    status = "ok" if len(designs) >= count else "partial"
    msg = f"{len(designs)} matched walker(s); solution family of dimension {family}"
    if family == 0:
        msg += " (the solution is unique: add masses per leg for more)"
    return WalkerDesignResult(status, msg, designs, family, free_names, tuple(names))


def _target_vector(target: Walker, layout: WalkerLayout) -> npt.NDArray[np.float64] | None:
    vals = {"hip": target.hip_mass}
    for s in SIDES:
        ms = target.leg(s).masses
        if len(ms) != layout.k:
            return None
        for p, pm in enumerate(ms, start=1):
            vals[f"{s}.m{p}"], vals[f"{s}.a{p}"], vals[f"{s}.c{p}"] = pm.mass, pm.along, pm.across
    return np.array([vals[p.name] for p in layout.free])


def round_walker(walker: Walker, mass_step: float, length_step: float, name: str = "") -> Walker:
    """Every mass rounded to ``mass_step`` (kg), every position to ``length_step`` (m).

    Parameters
    ----------
    walker : Walker
        The walker.
    mass_step : float
        Mass rounding step (kg); 0 leaves masses as they are. A leg mass never rounds
        below one step.
    length_step : float
        Position rounding step (m), along and across; 0 leaves positions as they are.
    name : str
        Name of the rounded walker (default: ``walker``'s).

    Returns
    -------
    Walker
        The rounded walker (leg lengths, slope and gravity unchanged).
    """

    def r(v: float, step: float) -> float:
        """``v`` rounded to a multiple of ``step`` (``v`` itself if ``step`` ≤ 0).

        Parameters
        ----------
        v : float
            The value.
        step : float
            The rounding step, in ``v``'s unit.

        Returns
        -------
        float
            The rounded value.
        """
        return float(np.round(v / step) * step) if step > 0 else v

    legs = {
        s: Leg(
            walker.leg(s).length,
            tuple(
                PointMass(
                    max(r(p.mass, mass_step), mass_step or p.mass),
                    r(p.along, length_step),
                    r(p.across, length_step),
                )
                for p in walker.leg(s).masses
            ),
        )
        for s in SIDES
    }
    return Walker(
        walker.slope,
        r(walker.hip_mass, mass_step),
        legs[LEFT],
        legs[RIGHT],
        gravity=walker.gravity,
        name=name or walker.name,
    )
