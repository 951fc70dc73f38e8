"""What :func:`passym.walkers.symmetrize.symmetrize` returns: added masses, options, result.

Asymmetries are eq. 3.29, left minus right, as fractions (``(L − R)/(0.5 (L + R))``).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from typing_extensions import override

from ...chains.model import PointMass
from ...core.results import Result
from ..model import LEFT, RIGHT, Leg, Walker

__all__ = [
    "SYM_TOL",
    "Added",
    "OptionKind",
    "SymOption",
    "SymmetrizeResult",
    "SymmetrizeStatus",
    "finite_or_none",
    "percent_or_none",
    "with_additions",
]

SYM_TOL = 1e-3  #: |asymmetry| (fraction) under which an option counts as symmetric (0.1 %)


class OptionKind(enum.StrEnum):
    """How an option symmetrises (see :class:`SymOption`)."""

    EXACT = "exact"  #: equal L, S1, S2: walks exactly like a symmetric walker
    STEPS = "steps"  #: equal steps by the dynamics; the moments still differ
    CLOSEST = "closest"  #: the least asymmetry the ranges allow; not symmetric


class SymmetrizeStatus(enum.StrEnum):
    """Whether :func:`passym.walkers.symmetrize.symmetrize` found a usable option."""

    SYMMETRIC = "symmetric"  #: an option is symmetric, stable and within the limit
    NO_OPTION = "no option"  #: none is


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


@dataclass(frozen=True, repr=False)
class SymOption(Result):
    """One way of symmetrising: ``kind`` "exact" (equal L, S1, S2: walks exactly like a
    symmetric walker), "steps" (equal steps by the dynamics, moments still differ) or
    "closest" (the best the ranges allow, not symmetric).

    Attributes
    ----------
    kind : str
        ``"exact"``, ``"steps"`` or ``"closest"`` (:class:`OptionKind`).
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

    kind: OptionKind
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
        """A gait with both |asymmetries| within :data:`SYM_TOL`."""
        return self.gait and abs(self.asym_length) <= SYM_TOL and abs(self.asym_time) <= SYM_TOL

    @override
    def to_dict(self) -> dict[str, Any]:
        """SI; the asymmetries also in percent; non-finite values as None."""
        return {
            "kind": str(self.kind),
            "added": [{"side": a.side, "mass": a.mass, "at": a.at} for a in self.added],
            "lift": dict(self.lift),
            "total_added": self.total_added,
            "asymmetry": {
                "length": finite_or_none(self.asym_length),
                "time": finite_or_none(self.asym_time),
                "length_percent": percent_or_none(self.asym_length),
                "time_percent": percent_or_none(self.asym_time),
            },
            "gait": self.gait,
            "stable": self.stable,
            "max_multiplier": finite_or_none(self.max_multiplier),
            "symmetric": self.symmetric,
            "conditions_after": self.conditions,
            "within_limit": self.within_limit,
            "explanation": self.explanation,
        }


def finite_or_none(v: Any) -> float | None:
    """``v`` as a float, None when it is None or not finite (JSON's missing value).

    Parameters
    ----------
    v : float or None
        A value.

    Returns
    -------
    float or None
        The value, or None.
    """
    return float(v) if v is not None and math.isfinite(v) else None


def percent_or_none(v: Any) -> float | None:
    """A fraction ``v`` in percent, None when it is None or not finite.

    Parameters
    ----------
    v : float or None
        A fraction.

    Returns
    -------
    float or None
        ``100 v``, or None.
    """
    return 100.0 * float(v) if v is not None and math.isfinite(v) else None


@dataclass(frozen=True, repr=False)
class SymmetrizeResult(Result):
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

    @property
    def status(self) -> SymmetrizeStatus:
        return SymmetrizeStatus.NO_OPTION if self.best is None else SymmetrizeStatus.SYMMETRIC

    @override
    def summary(self) -> dict[str, Any]:
        b = self.best
        return {
            "status": self.status,
            "walker": self.walker.name,
            "options": len(self.options),
            "best": None if b is None else self.options.index(b) + 1,
            "total_added": None if b is None else b.total_added,
        }

    @override
    def to_dict(self) -> dict[str, Any]:
        """The walker by name, ``best`` as a 1-based option number or None, the units."""
        b = self.best
        return {
            "walker": self.walker.name,
            "before": self.before,
            "needs": self.needs,
            "analysis": list(self.analysis),
            "max_added": self.max_added,
            "options": [o.to_dict() for o in self.options],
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
