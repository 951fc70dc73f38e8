"""Walker models: frozen values, and the chain each stance phase is.

Notes
-----
The walker walks in +x, down a slope of angle γ (ground line ``y = −x tan γ`` through the
stance foot; downhill tangent ``t = (cos γ, −sin γ)``, upward normal ``n = (sin γ, cos γ)``).
Each leg is a straight rigid link from the hip to its foot, of ``length`` L (hip to the
foot's lowest point); its point masses sit at ``along`` metres from the hip down the leg and
``across`` metres to the counter-clockwise side of the hip→foot direction. The hip carries a
point mass ``hip_mass``. A foot is a point (``foot_radius`` R = 0) or a circular arc of
radius R whose centre lies on the leg axis ``L − R`` from the hip; a round stance foot rolls
without slipping on the slope (:mod:`passym.chains.rolling`).

During a step, the swing phase is the two-link chain (see :mod:`passym.chains.model`):
link 1 = the stance leg from its foot (the pivot; with a round foot the foot's centre, which
rolls) up to the hip, carrying the hip mass at its top; link 2 = the swing leg from the hip
down to its foot. The chain's angles are absolute
from the downward vertical, CCW positive: ``θ1 ≈ π`` with the stance leg upright.

Walker angles (for reports and ``--start``): each leg's angle from the slope normal,
measured from the normal to the leg's foot→hip direction, counter-clockwise positive, so a
leg leaning back (foot ahead of the hip) is positive: ``φ_st = θ1 − π + γ``,
``φ_sw = θ2 + γ`` (wrapped to [−π, π)).

A ``side`` is ``"left"`` or ``"right"`` (:data:`LEFT`, :data:`RIGHT`); a ``stance`` is the
side of the leg on the ground.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..chains.coefficients import ChainCoefficients, coefficient_matrices, particle_reduced
from ..chains.model import STANDARD_GRAVITY, Chain, Link, PointMass
from .constants import LEFT as LEFT  # re-exported: the legs' names live in constants
from .constants import RIGHT as RIGHT


def other(side: str) -> str:
    """The other leg.

    Parameters
    ----------
    side : str

    Returns
    -------
    str
        ``"right"`` for ``"left"``, else ``"left"`` (any other string also gives ``"left"``).
    """
    return RIGHT if side == LEFT else LEFT


@dataclass(frozen=True)
class Leg:
    """A straight leg of ``length`` m (hip to foot) with point masses measured from the hip.

    Attributes
    ----------
    length : float
        Leg length from the hip to the foot's lowest point (m); positive and finite.
    masses : tuple of passym.chains.model.PointMass
        The leg's point masses: ``mass`` (kg), ``along`` (m, from the hip down the leg) and
        ``across`` (m, to the counter-clockwise side of the hip→foot direction). May be
        empty, but a :class:`Walker` needs each leg to have inertia about the hip.
    foot_radius : float, default 0.0
        Radius R of the round foot (m), ``0 ≤ R < length``; its centre is on the leg axis
        ``length − R`` from the hip. 0 is a point foot.

    Raises
    ------
    ValueError
        If ``length`` is not positive and finite, or the foot radius is out of range.
    """

    length: float
    masses: tuple[PointMass, ...] = ()
    foot_radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "masses", tuple(self.masses))
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"leg length must be positive, got {self.length!r}")
        if not (math.isfinite(self.foot_radius) and 0 <= self.foot_radius < self.length):
            raise ValueError(
                f"foot radius must be in [0, leg length {self.length!r}), got {self.foot_radius!r}"
            )

    @property
    def to_foot_centre(self) -> float:
        """Hip to the foot's centre (m): ``length − foot_radius``."""
        return self.length - self.foot_radius

    @property
    def mass(self) -> float:
        """Total leg mass. Sum of the point masses (kg)."""
        return sum(p.mass for p in self.masses)

    @property
    def first_moment(self) -> tuple[float, float]:
        """(along, across) first moment about the hip. ``(Σ m a, Σ m c)`` (kg·m), with ``a``
        along and ``c`` across the leg."""
        return (
            sum(p.mass * p.along for p in self.masses),
            sum(p.mass * p.across for p in self.masses),
        )

    @property
    def second_moment(self) -> float:
        """Moment of inertia about the hip. ``Σ m (a² + c²)`` (kg·m²)."""
        return sum(p.mass * (p.along**2 + p.across**2) for p in self.masses)


_MEMO = "_memo"  #: instance-dict key of what a walker computes once (not pickled)


@dataclass(frozen=True)
class Walker:
    """A compass-gait walker: hip point mass, two legs, a slope (rad) and gravity (m/s²).

    Attributes
    ----------
    slope : float
        Slope angle γ (rad), positive downhill in +x; ``|γ| < π/2``.
    hip_mass : float
        Point mass at the hip (kg), non-negative.
    left, right : Leg
        The two legs; each needs a point mass away from the hip (inertia about the hip).
    gravity : float
        Gravitational acceleration (m/s²), positive; standard gravity by default.
    name : str
        Free-text name used in reports and chain names.

    Raises
    ------
    ValueError
        If the slope, hip mass or gravity is out of range, a leg has no inertia about the
        hip, or the walker has no mass.
    """

    slope: float
    hip_mass: float
    left: Leg
    right: Leg
    gravity: float = STANDARD_GRAVITY
    name: str = ""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.slope) and abs(self.slope) < math.pi / 2):
            raise ValueError(f"slope must be within ±90°, got {self.slope!r} rad")
        if not (math.isfinite(self.hip_mass) and self.hip_mass >= 0):
            raise ValueError(f"hip mass must be non-negative, got {self.hip_mass!r}")
        if not (math.isfinite(self.gravity) and self.gravity > 0):
            raise ValueError(f"gravity must be positive, got {self.gravity!r}")
        for side in (LEFT, RIGHT):
            leg = self.leg(side)
            if leg.second_moment <= 0:
                raise ValueError(
                    f"the {side} leg has no inertia about the hip (it needs a "
                    "point mass away from the hip)"
                )
        if self.total_mass <= 0:
            raise ValueError("the walker has no mass")

    def leg(self, side: str) -> Leg:
        """The ``"left"`` or ``"right"`` leg.

        Parameters
        ----------
        side : str

        Returns
        -------
        Leg
            That leg.

        Raises
        ------
        ValueError
            If ``side`` is neither.
        """
        if side == LEFT:
            return self.left
        if side == RIGHT:
            return self.right
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")

    @property
    def total_mass(self) -> float:
        """Total mass of the walker. Hip mass plus both legs' masses (kg)."""
        return self.hip_mass + self.left.mass + self.right.mass

    @property
    def is_symmetric(self) -> bool:
        """Same leg on both sides (exactly). True when the left and right :class:`Leg` compare
        equal (length, masses and foot radius)."""
        return self.left == self.right

    @property
    def round_feet(self) -> bool:
        """Whether either foot is round (a positive :attr:`Leg.foot_radius`)."""
        return self.left.foot_radius > 0 or self.right.foot_radius > 0

    def swing_coefficients(self, stance: str) -> ChainCoefficients:
        """:func:`passym.chains.coefficients.coefficients` of :meth:`swing_chain`, computed
        once per walker and stance (walkers are frozen; the arrays are read-only).

        Parameters
        ----------
        stance : str

        Returns
        -------
        passym.chains.coefficients.ChainCoefficients
            The swing chain's exact coefficient arrays (:func:`swing_coefficient_arrays` of
            the one walker: from its particles, the same floats as from the chain).
        """
        memo = self.__dict__.setdefault(_MEMO, {})
        key = ("coefficients", stance)
        if key not in memo:
            swing_coefficient_arrays([self])
        out: ChainCoefficients = memo[key]
        return out

    def __getstate__(self) -> dict[str, object]:
        """Pickled without the memo of :meth:`swing_chain` (rebuilt on demand)."""
        return {k: v for k, v in self.__dict__.items() if k != _MEMO}

    def swing_chain(self, stance: str) -> Chain:
        """The two-link chain of the swing phase with ``stance`` leg on the ground.

        Parameters
        ----------
        stance : str

        Returns
        -------
        passym.chains.model.Chain
            Link 1 = the stance leg from its foot's centre up to the hip (length
            ``l = L − R``; its masses at ``l − along`` along and ``−across`` across, the hip
            mass at ``l``); link 2 = the swing leg from the hip down (masses as given). Same
            gravity as the walker. With a point foot ``l = L``. Its masses are the rows of
            :meth:`particles`.
        """
        memo = self.__dict__.setdefault(_MEMO, {})  # walkers are frozen: build it once
        if ("chain", stance) in memo:
            chain: Chain = memo[("chain", stance)]
            return chain
        rows = self.particles(stance)
        links = tuple(
            tuple(PointMass(float(m), float(a), float(c)) for li, a, c, m in rows if li == k)
            for k in (0, 1)
        )
        chain = Chain(
            (Link(links[0], self.leg(stance).to_foot_centre),
             Link(links[1], self.leg(other(stance)).length)),
            gravity=self.gravity,
            name=f"{self.name or 'walker'}, {stance} stance",
        )  # fmt: skip
        memo[("chain", stance)] = chain
        return chain

    def particles(self, stance: str) -> NDArray[np.float64]:
        """Point masses of the swing-phase chain as rows ``(link 0|1, along, across, mass)``.

        Parameters
        ----------
        stance : str

        Returns
        -------
        numpy.ndarray, shape (n, 4)
            One row per point mass of :meth:`swing_chain`: link index (0 = stance leg, 1 =
            swing leg), ``along`` and ``across`` in that link's frame (m) and mass (kg); the
            stance leg's masses, then the hip mass (when positive), then the swing leg's.
            Read-only, computed once per walker and stance.
        """
        memo = self.__dict__.setdefault(_MEMO, {})
        key = ("particles", stance)
        if key not in memo:
            st, sw = self.leg(stance), self.leg(other(stance))
            ls = st.to_foot_centre  # the stance link: foot centre up to the hip
            rows = [(0.0, ls - p.along, -p.across, p.mass) for p in st.masses]
            if self.hip_mass > 0:
                rows.append((0.0, ls, 0.0, self.hip_mass))
            rows += [(1.0, p.along, p.across, p.mass) for p in sw.masses]
            arr = np.array(rows, dtype=float).reshape(-1, 4)
            arr.flags.writeable = False
            memo[key] = arr
        out: NDArray[np.float64] = memo[key]
        return out


def stack_particles(rows: Sequence[NDArray[np.float64]]) -> NDArray[np.float64]:
    """Particle arrays (:meth:`Walker.particles`) stacked into one, shorter ones padded with
    zero-mass rows on the swing link (index 1), which add nothing to any moment.

    Parameters
    ----------
    rows : sequence of numpy.ndarray, shape (m_i, 4)
        The particle rows of each swing chain.

    Returns
    -------
    numpy.ndarray, shape (len(rows), max m_i, 4)
        The rows, in order.
    """
    m = max((r.shape[0] for r in rows), default=0)
    if all(r.shape[0] == m for r in rows):  # the usual batch: one layout for every walker
        return np.stack(rows) if rows else np.zeros((0, m, 4))
    parts = np.zeros((len(rows), m, 4))
    for i, r in enumerate(rows):
        parts[i, : r.shape[0]] = r
        parts[i, r.shape[0] :, 0] = 1.0
    return parts


def swing_coefficient_arrays(walkers: Sequence[Walker]) -> tuple[NDArray[np.float64], ...]:
    """Both swing chains' coefficients of many walkers, in one array computation.

    :func:`passym.chains.coefficients.particle_reduced` and
    :func:`~passym.chains.coefficients.coefficient_matrices` of the walkers'
    :meth:`Walker.particles` (padded with zero-mass rows): the floats
    :func:`passym.chains.coefficients.coefficients` gives for each :meth:`Walker.swing_chain`.
    A walker without them yet keeps them as its :meth:`Walker.swing_coefficients`
    (read-only views).

    Parameters
    ----------
    walkers : sequence of Walker
        The walkers (W of them).

    Returns
    -------
    Mc, Ms : numpy.ndarray, shape (W, 2, 2, 2)
        Per walker and stance (0 left, 1 right) the cosine and sine mass coefficients (kg·m²).
    Gs, Gc : numpy.ndarray, shape (W, 2, 2)
        The gravity coefficients (kg·m, without g).
    """
    W = len(walkers)
    parts = stack_particles([w.particles(s) for w in walkers for s in (LEFT, RIGHT)])
    lengths = np.array(
        [[w.leg(s).to_foot_centre] for w in walkers for s in (LEFT, RIGHT)], dtype=float
    ).reshape(W * 2, 1)
    J, P, Q = particle_reduced(parts, lengths)
    Mc, Ms = coefficient_matrices(J, P, Q, lengths)
    for a in (Mc, Ms, P, Q):
        a.flags.writeable = False
    off = np.any(parts[:, :, 2] != 0.0, axis=1).tolist()
    for i in range(W * 2):
        memo = walkers[i // 2].__dict__.setdefault(_MEMO, {})
        key = ("coefficients", LEFT if i % 2 == 0 else RIGHT)
        if key not in memo:
            g = walkers[i // 2].gravity
            memo[key] = ChainCoefficients(Mc[i], Ms[i], P[i], Q[i], g, bool(off[i]))
    return (
        Mc.reshape(W, 2, 2, 2),
        Ms.reshape(W, 2, 2, 2),
        P.reshape(W, 2, 2),
        Q.reshape(W, 2, 2),
    )


def _wrap(a: float) -> float:
    """Angle ``a`` (rad) wrapped to [−π, π)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def to_walker_angles(walker: Walker, theta1: float, theta2: float) -> tuple[float, float]:
    """Chain angles (θ1, θ2) -> walker angles (φ_st, φ_sw), see the module docstring.

    Parameters
    ----------
    walker : Walker
        The walker (its slope γ is used).
    theta1, theta2 : float
        Absolute angles of the stance and swing links of the swing-phase chain (rad, from
        the downward vertical, counter-clockwise positive).

    Returns
    -------
    tuple of (float, float)
        ``(φ_st, φ_sw)``: each leg's angle from the slope normal (rad, counter-clockwise
        positive, a leg leaning back is positive), wrapped to [−π, π).
    """
    g = walker.slope
    return _wrap(theta1 - math.pi + g), _wrap(theta2 + g)


def to_chain_angles(walker: Walker, phi_st: float, phi_sw: float) -> tuple[float, float]:
    """Walker angles (φ_st, φ_sw) -> chain angles (θ1, θ2).

    Parameters
    ----------
    walker : Walker
        The walker (its slope γ is used).
    phi_st, phi_sw : float
        Stance and swing leg angles from the slope normal (rad, counter-clockwise positive).

    Returns
    -------
    tuple of (float, float)
        ``(θ1, θ2) = (φ_st + π − γ, φ_sw − γ)`` (rad, from the downward vertical; not
        wrapped).
    """
    return phi_st + math.pi - walker.slope, phi_sw - walker.slope
