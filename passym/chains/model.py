"""Frozen value objects describing a planar chain.

Notes
-----
Conventions:

Link ``i`` (0-based in code, 1-based in names and files) turns about its pivot, the joint
it shares with link ``i-1`` (link 0 turns about the fixed ground pivot). Its absolute angle
θ_i is measured from the downward vertical, counter-clockwise positive. A point mass sits at
``along`` metres from the pivot along the link and ``across`` metres to its
counter-clockwise side (``e_across = (cos θ, sin θ)``). ``length`` is the distance from the
link's pivot to the next link's pivot; the last link needs none. A :class:`Rod` is a uniform
thin rod from the pivot along the link. Everything is SI: kg, m, m/s².
"""

from __future__ import annotations

import math
from dataclasses import dataclass

STANDARD_GRAVITY = 9.80665  # m/s^2, CGPM 1901


def _check_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")


def _check_finite(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")


@dataclass(frozen=True)
class PointMass:
    """A point mass ``mass`` (kg) at (``along``, ``across``) (m) in its link's frame.

    Attributes
    ----------
    mass : float
        Mass (kg), positive.
    along : float
        Distance from the link's pivot along the link (m); any finite value.
    across : float, default 0.0
        Offset to the counter-clockwise side of the link (m).

    Raises
    ------
    ValueError
        On a non-positive mass or a non-finite position.
    """

    mass: float
    along: float
    across: float = 0.0

    def __post_init__(self) -> None:
        _check_positive("mass", self.mass)
        _check_finite("along", self.along)
        _check_finite("across", self.across)


@dataclass(frozen=True)
class Rod:
    """A uniform thin rod of ``mass`` (kg) and ``length`` (m) from the pivot along the link.

    Attributes
    ----------
    mass : float
        Rod mass (kg), positive.
    length : float
        Rod length from the pivot (m), positive.

    Raises
    ------
    ValueError
        On a non-positive or non-finite mass or length.
    """

    mass: float
    length: float

    def __post_init__(self) -> None:
        _check_positive("rod mass", self.mass)
        _check_positive("rod length", self.length)


@dataclass(frozen=True)
class Link:
    """One rigid link: its point masses, an optional uniform rod, and its pivot-to-joint length.

    Attributes
    ----------
    masses : tuple of PointMass, default ()
        The point masses carried by the link (a list is turned into a tuple).
    length : float or None, default None
        Distance from this link's pivot to the next link's pivot (m); required on every
        link but the last (checked by :class:`Chain`).
    rod : Rod or None, default None
        An optional uniform rod from the pivot along the link.

    Raises
    ------
    ValueError
        On a non-positive or non-finite ``length``.
    """

    masses: tuple[PointMass, ...] = ()
    length: float | None = None
    rod: Rod | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "masses", tuple(self.masses))
        if self.length is not None:
            _check_positive("length", self.length)

    @property
    def own_mass(self) -> float:
        """Mass carried by this link (kg).

        Returns
        -------
        float
            Sum of the point masses and the rod (kg).
        """
        rod = self.rod.mass if self.rod else 0.0
        return sum(p.mass for p in self.masses) + rod

    @property
    def own_first_moment(self) -> tuple[float, float]:
        """(along, across) first moment of this link's own mass about its pivot (kg·m).

        Returns
        -------
        along : float
            ``Σ m a`` plus the rod's ``m L / 2`` (kg·m).
        across : float
            ``Σ m c`` (kg·m).
        """
        rod = self.rod.mass * self.rod.length / 2 if self.rod else 0.0
        along = sum(p.mass * p.along for p in self.masses) + rod
        across = sum(p.mass * p.across for p in self.masses)
        return along, across

    @property
    def own_second_moment(self) -> float:
        """Moment of inertia of this link's own mass about its pivot (kg·m²).

        Returns
        -------
        float
            ``Σ m (a² + c²)`` plus the rod's ``m L² / 3`` (kg·m²).
        """
        rod = self.rod.mass * self.rod.length**2 / 3 if self.rod else 0.0
        return sum(p.mass * (p.along**2 + p.across**2) for p in self.masses) + rod


@dataclass(frozen=True)
class Chain:
    """A planar open chain of links hanging from a fixed pivot, in uniform gravity ``gravity``.

    Attributes
    ----------
    links : tuple of Link
        The links from the ground pivot outwards (at least one; a list is turned into a
        tuple). Every link but the last needs a ``length``.
    gravity : float, default STANDARD_GRAVITY
        Gravitational acceleration (m/s²), positive.
    name : str, default ""
        Label used in reports and file names.

    Raises
    ------
    ValueError
        When there are no links, a non-last link has no length, the last link carries no
        mass, or a link has no inertia about its pivot.
    """

    links: tuple[Link, ...]
    gravity: float = STANDARD_GRAVITY
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "links", tuple(self.links))
        if not self.links:
            raise ValueError("a chain needs at least one link")
        _check_positive("gravity", self.gravity)
        for i, link in enumerate(self.links[:-1]):
            if link.length is None:
                raise ValueError(f"link {i + 1} needs a length (it is not the last link)")
        for i, link in enumerate(self.links):
            if link.own_mass <= 0 and i == len(self.links) - 1:
                raise ValueError("the last link carries no mass")
            arm = (link.length or 0.0) if i < len(self.links) - 1 else 0.0
            if link.own_second_moment + arm**2 * self.mass_beyond(i) <= 0:
                raise ValueError(
                    f"link {i + 1} has no inertia about its pivot (all the mass it "
                    "moves sits on the pivot), so its motion is undefined"
                )

    @property
    def n(self) -> int:
        """Number of links (degrees of freedom)."""
        return len(self.links)

    @property
    def total_mass(self) -> float:
        """Total mass of the chain (kg)."""
        return sum(link.own_mass for link in self.links)

    def mass_beyond(self, i: int) -> float:
        """Mass carried by links after link ``i`` (0-based), kg.

        Parameters
        ----------
        i : int
            0-based link index.

        Returns
        -------
        float
            Sum of the own masses of links ``i + 1 ..`` (kg); 0 for the last link.
        """
        return sum(link.own_mass for link in self.links[i + 1 :])

    @property
    def has_off_axis(self) -> bool:
        """True when any point mass sits off its link's axis."""
        return any(p.across != 0.0 for link in self.links for p in link.masses)
