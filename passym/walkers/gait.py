"""Steps and walks: swing phases integrated with the chain's compiled right-hand side, cut by
heel-strike events, joined by the impact map.

Heel strike (the standard compass-gait rule; foot scuffing ignored): a step has two phases.
Phase A runs from the impact until the swing foot passes the stance foot along the slope
(the mid-stance crossing, taken 1 % of the swing leg's length ahead of the stance foot so
that a foot grazing the slope beside the stance foot is not a heel strike); the swing foot
may dip below the slope during this phase (scuffing), which is ignored. Phase B then runs until the swing foot's height above the slope falls
through zero: that is the heel strike, located on the integrator's dense output to 1e-12 s.
A swing foot that is below the slope at mid-stance (e.g. a longer swing leg) must first
come up through it; only the downward crossing counts, and only with the foot still past
mid-stance (a foot swinging back to the stance foot, legs parallel, does not strike).

Round feet (:attr:`passym.walkers.model.Leg.foot_radius` > 0): the stance phase is the
rolling chain of :mod:`passym.chains.rolling` (its base the stance foot's centre), the
guards measure the swing foot's lowest point, the impact is
:func:`passym.walkers.contact.rolling_impact`. A step's ``length`` is the distance between
the two contact points at the heel strike; its ``advance`` adds how far the stance foot
rolled (``R_st (θ1_start − θ1_end)``). Point feet keep the fixed-pivot code path.

Falls are results: the hip reaching the slope (= the stance leg past horizontal) in either
phase, or no heel strike within ``t_max``, end the walk with the step and the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..chains.coefficients import ChainCoefficients
from ..chains.dynamics import energy, mass_matrix
from ..chains.rolling import pack_rolling, rolling_energy, rolling_rhs, rolling_terms
from ..chains.simulate import chain_rhs
from ..chains.simulate import pack as pack_chain
from ..numerics import GUARD_SIG, RHS_SIG
from ..numerics.first_class import by_address
from .constants import RTOL
from .contact import foot_ahead, guard_heelstrike, guard_midstance, impact, rolling_impact
from .model import LEFT, Walker, other, to_chain_angles
from .stepper import FALL_REASONS, OK, guard_emerge, heel_strike_step
from .walk_result import Step, Walk, walker_angles

__all__ = [
    "RTOL",
    "Phase",
    "Step",
    "StepTrajectory",
    "Walk",
    "kinetic_energy",
    "phase",
    "phase_energy",
    "phases",
    "rolled",
    "sample_walk",
    "start_state",
    "take_step",
    "walk",
    "walker_angles",
]


@dataclass(frozen=True, eq=False)
class Phase:
    """Everything the compiled kernels need for one stance side of one walker.

    Attributes
    ----------
    stance : str
        ``"left"`` or ``"right"``: the leg on the ground.
    p : numpy.ndarray, shape (k,)
        The swing chain's packed parameters (:func:`passym.chains.simulate.pack`) followed
        by ``[L_st, L_sw, sin γ, cos γ]`` (leg lengths in m), as the guards of
        :mod:`passym.walkers.contact` expect; with round feet the rolling chain's
        (:func:`passym.chains.rolling.pack_rolling`) followed by ``[R_st, R_sw, l_st, l_sw,
        sin γ, cos γ]`` (``l = L − R``).
    parts : numpy.ndarray, shape (n, 4)
        Swing-chain particles, rows ``(link, along, across, mass)`` (m, kg), see
        :meth:`passym.walkers.model.Walker.particles`.
    length_stance, length_swing : float
        Stance and swing leg lengths (m).
    coeffs : passym.chains.coefficients.ChainCoefficients
        Coefficients of the swing-phase chain (for energies).
    radius_stance, radius_swing : float, default 0.0
        Stance and swing foot radii (m); both 0 for point feet.
    """

    stance: str
    p: NDArray[np.float64]  # chain parameters + [L_st, L_sw, sin γ, cos γ]
    parts: NDArray[np.float64]  # swing-chain particles (link, along, across, mass)
    length_stance: float
    length_swing: float
    coeffs: ChainCoefficients
    radius_stance: float = 0.0
    radius_swing: float = 0.0

    @property
    def rolling(self) -> bool:
        """Whether either foot is round (the rolling chain and impact apply)."""
        return self.radius_stance > 0 or self.radius_swing > 0

    @property
    def rhs(self) -> Any:
        """The compiled right-hand side of the stance phase: rolling or fixed pivot."""
        return rolling_rhs if self.rolling else chain_rhs


def phase(walker: Walker, stance: str) -> Phase:
    """Compiled-kernel data for ``walker`` standing on ``stance``.

    Parameters
    ----------
    walker : Walker
    stance : str
        ``"left"`` or ``"right"``: the leg on the ground.

    Returns
    -------
    Phase
        The swing chain's packed parameters with the walker's geometry, its particles and
        coefficients (passive: no torques).
    """
    c = walker.swing_coefficients(stance)
    st, sw = walker.leg(stance), walker.leg(other(stance))
    L_st, L_sw = st.length, sw.length
    sg, cg = math.sin(walker.slope), math.cos(walker.slope)
    if not walker.round_feet:
        p = np.concatenate((pack_chain(c), [L_st, L_sw, sg, cg]))
        return Phase(stance, p, walker.particles(stance), L_st, L_sw, c)
    R_st, R_sw = st.foot_radius, sw.foot_radius
    p = np.concatenate(
        (
            pack_rolling(c, walker.swing_chain(stance).total_mass, R_st, walker.slope),
            [R_st, R_sw, st.to_foot_centre, sw.to_foot_centre, sg, cg],
        )
    )
    return Phase(stance, p, walker.particles(stance), L_st, L_sw, c, R_st, R_sw)


def phases(walker: Walker) -> dict[str, Phase]:
    """Both stance sides' kernel data.

    Parameters
    ----------
    walker : Walker

    Returns
    -------
    dict of str to Phase
        ``{"left": phase(walker, "left"), "right": phase(walker, "right")}``.
    """
    return {side: phase(walker, side) for side in ("left", "right")}


def kinetic_energy(ph: Phase, y: NDArray[np.float64]) -> float:
    """Kinetic energy ``½ θ̇ᵀ M(θ) θ̇`` of the swing-phase chain.

    Parameters
    ----------
    ph : Phase
        Kernel data of the stance side whose chain ``y`` belongs to.
    y : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s).

    Returns
    -------
    float
        Kinetic energy (J), the rolling base's motion included for round feet.
    """
    if ph.rolling:
        M, _ = rolling_terms(ph.p, np.ascontiguousarray(y[:2]), np.zeros(2))
    else:
        M = mass_matrix(ph.coeffs.Mc, ph.coeffs.Ms, y[:2])
    return 0.5 * float(y[2:] @ M @ y[2:])


def phase_energy(ph: Phase, y: NDArray[np.float64]) -> float:
    """Total mechanical energy (J) of chain state ``y`` of ``ph``'s stance phase.

    Parameters
    ----------
    ph : Phase
        Kernel data of the stance side.
    y : numpy.ndarray, shape (4,)
        Chain state (rad, rad/s).

    Returns
    -------
    float
        :func:`passym.chains.dynamics.energy` (point feet) or
        :func:`passym.chains.rolling.rolling_energy` (round feet; conserved in the phase).
    """
    if ph.rolling:
        return rolling_energy(ph.p, y[:2], y[2:])
    return float(energy(ph.coeffs, y[:2], y[2:])[0])


def rolled(ph: Phase, y0: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """How far the stance foot's contact point rolled forward along the slope (m).

    Parameters
    ----------
    ph : Phase
        Kernel data of the stance side.
    y0, y : numpy.ndarray, shape (4,)
        Chain states at the start and at the end (rad, rad/s).

    Returns
    -------
    float
        ``R_st (θ1(y0) − θ1(y))``; 0 for a point foot.
    """
    if ph.radius_stance == 0:
        return 0.0
    return ph.radius_stance * float(y0[0] - y[0])


def _fall(
    ph: Phase, y0: NDArray[np.float64], t: float, y: NDArray[np.float64], reason: str
) -> Step:
    return Step(
        ph.stance,
        t,
        float("nan"),
        y0,
        y,
        None,
        float("nan"),
        phase_energy(ph, y),
        True,
        reason,
    )


def take_step(
    ph: Phase,
    next_ph: Phase,
    y0: NDArray[np.float64],
    *,
    t_max: float = 5.0,
    rtol: float = RTOL,
) -> Step:
    """Integrate one step from post-impact state ``y0`` (chain state of ``ph``).

    The heel-strike rule is :func:`passym.walkers.stepper.step_to_heelstrike`, shared with
    the batch kernels.

    Parameters
    ----------
    ph : Phase
        Kernel data of this step's stance side.
    next_ph : Phase
        Kernel data of the other side (the next stance), for the impact map.
    y0 : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of ``ph``'s chain at the start (rad, rad/s).
    t_max : float
        Longest step before it counts as a fall (s).
    rtol : float
        Relative tolerance of the integrator (absolute tolerance ``rtol · 1e-2``).

    Returns
    -------
    Step
        The step, ending with the impact into ``next_ph``'s chain, or with a fall.
    """
    y0 = np.ascontiguousarray(y0, dtype=float)
    code, t, y = heel_strike_step(
        by_address(ph.rhs, RHS_SIG),
        by_address(guard_midstance, GUARD_SIG),
        by_address(guard_heelstrike, GUARD_SIG),
        by_address(guard_emerge, GUARD_SIG),
        ph.p,
        y0,
        float(t_max),
        float(rtol),
    )
    if code != OK:
        return _fall(ph, y0, t, y, FALL_REASONS[code].format(t_max=t_max))
    if ph.rolling:
        k = ph.p.shape[0]
        y_next = rolling_impact(
            y, ph.parts, next_ph.parts, ph.p[k - 4], ph.p[k - 3],
            ph.radius_stance, ph.radius_swing, ph.p[k - 2], ph.p[k - 1],
        )  # fmt: skip
    else:
        y_next = impact(y, ph.parts, next_ph.parts, ph.length_stance, ph.length_swing)
    lost = kinetic_energy(ph, y) - kinetic_energy(next_ph, y_next)
    return Step(
        ph.stance,
        float(t),
        float(foot_ahead(y, ph.p)),
        y0,
        y,
        y_next,
        float(lost),
        phase_energy(ph, y),
        roll=rolled(ph, y0, y),
    )


def walk(
    walker: Walker,
    y0: NDArray[np.float64],
    *,
    stance: str = LEFT,
    steps: int = 10,
    t_max: float = 5.0,
    rtol: float = RTOL,
    ph: dict[str, Phase] | None = None,
) -> Walk:
    """Walk up to ``steps`` steps from post-impact chain state ``y0`` on ``stance``.

    Parameters
    ----------
    walker : Walker
    y0 : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the ``stance`` chain just after an impact
        (rad, rad/s), e.g. from :func:`start_state`.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the first step.
    steps : int
        Number of steps to walk (fewer if the walker falls).
    t_max : float
        Longest step before it counts as a fall (s).
    rtol : float
        Relative tolerance of the integrator.
    ph : dict of str to Phase, optional
        Precomputed :func:`phases` of ``walker`` (computed when None).

    Returns
    -------
    Walk
        The steps taken, and whether and why the walker fell.
    """
    ph = ph or phases(walker)
    out = []
    y, side = np.asarray(y0, dtype=float), stance
    for _ in range(steps):
        s = take_step(ph[side], ph[other(side)], y, t_max=t_max, rtol=rtol)
        out.append(s)
        if s.fell:
            return Walk(walker, tuple(out), True, s.fall_reason, stance, rtol=rtol)
        assert s.y_next is not None  # only a fall has no next state
        y, side = s.y_next, other(side)
    return Walk(walker, tuple(out), False, "", stance, rtol=rtol)


def start_state(
    walker: Walker,
    stance: str,
    phi_st: float,
    rate_st: float,
    rate_sw: float,
    phi_sw: float | None = None,
) -> NDArray[np.float64]:
    """Post-impact chain state from walker angles; ``phi_sw`` defaults to the angle that puts
    the swing foot on the slope behind the stance foot (both feet down, as after an impact).

    Parameters
    ----------
    walker : Walker
    stance : str
        ``"left"`` or ``"right"``: the leg on the ground.
    phi_st : float
        Stance leg angle from the slope normal (rad, counter-clockwise positive: leaning
        back is positive).
    rate_st, rate_sw : float
        Angular rates of the stance and swing legs (rad/s); walker and chain rates are
        equal (the angles differ by constants).
    phi_sw : float, optional
        Swing leg angle from the slope normal (rad); by default ``−acos(L_st cos φ_st /
        L_sw)``, the swing foot on the slope behind the stance foot (round feet:
        ``−acos((l_st cos φ_st + R_st − R_sw) / l_sw)``, ``l = L − R``).

    Returns
    -------
    numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the ``stance`` chain (rad, rad/s).

    Raises
    ------
    ValueError
        If ``phi_sw`` is not given and the swing leg cannot reach the slope.
    """
    if phi_sw is None:
        ratio = swing_on_slope_cos(walker, stance, math.cos(phi_st))
        if abs(ratio) > 1:
            raise ValueError("the swing leg cannot reach the slope at this stance angle")
        phi_sw = -math.acos(ratio)
    th1, th2 = to_chain_angles(walker, phi_st, phi_sw)
    return np.array([th1, th2, rate_st, rate_sw])


def swing_on_slope_cos(walker: Walker, stance: str, cos_st: Any) -> Any:
    """``cos φ_sw`` that puts the swing foot on the slope, given ``cos φ_st`` (any array).

    Parameters
    ----------
    walker : Walker
        The walker.
    stance : str
        ``"left"`` or ``"right"``: the stance leg.
    cos_st : float or numpy.ndarray
        Cosine of the stance leg's angle from the slope normal.

    Returns
    -------
    float or numpy.ndarray
        ``(l_st cos φ_st + R_st − R_sw) / l_sw`` with ``l = L − R`` (point feet:
        ``L_st cos φ_st / L_sw``); beyond ±1 the swing leg cannot reach the slope.
    """
    st, sw = walker.leg(stance), walker.leg(other(stance))
    if not walker.round_feet:
        return st.length * cos_st / sw.length
    return (st.to_foot_centre * cos_st + st.foot_radius - sw.foot_radius) / sw.to_foot_centre


@dataclass(frozen=True, eq=False)
class StepTrajectory:
    """Sampled swing phase of one step: ``t`` (s), ``y`` (len(t), 4) chain states.

    Attributes
    ----------
    stance : str
        ``"left"`` or ``"right"``: the leg on the ground.
    t : numpy.ndarray, shape (m,)
        Sample times from the start of the step (s).
    y : numpy.ndarray, shape (m, 4)
        Chain states ``[θ1, θ2, θ̇1, θ̇2]`` at ``t`` (rad, rad/s).
    foot_x : float
        Position of the stance foot along the slope from the first stance foot (m).
    extra : dict
        Free-form extra data (empty by default).
    """

    stance: str
    t: NDArray[np.float64]
    y: NDArray[np.float64]
    foot_x: float = 0.0  # world position of the stance foot along the slope (m)
    extra: dict[str, object] = field(default_factory=dict)


def sample_walk(
    walker: Walker, w: Walk, *, rate: float = 200.0, rtol: float = RTOL
) -> list[StepTrajectory]:
    """Re-integrate each step of ``w`` on a grid of ``rate`` Hz (plus its end) for figures.

    Parameters
    ----------
    walker : Walker
        The walker that walked ``w``.
    w : Walk
        The walk to sample (each step restarts from its ``y_start``).
    rate : float
        Sampling rate (Hz).
    rtol : float
        Relative tolerance of the integrator (absolute tolerance ``rtol · 1e-2``).

    Returns
    -------
    list of StepTrajectory
        One sampled trajectory per step, with the stance foot's position along the slope.
    """
    from ..numerics import solve_dense  # the integrator only when sampling

    ph = phases(walker)
    out, x = [], 0.0
    for s in w.steps:
        t = np.append(np.arange(0.0, s.time, 1.0 / rate), s.time)
        rhs = rolling_rhs if ph[s.stance].rolling else chain_rhs
        y, _, _, _ = solve_dense(
            rhs, 0.0, s.y_start, t, ph[s.stance].p, rtol, rtol * 1e-2, 1_000_000
        )
        out.append(StepTrajectory(s.stance, t, y, x))
        if not s.fell:
            x += s.advance
    return out
