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

Falls are results: the hip reaching the slope (= the stance leg past horizontal) in either
phase, or no heel strike within ``t_max``, end the walk with the step and the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..chains.coefficients import ChainCoefficients, coefficients
from ..chains.dynamics import energy, mass_matrix
from ..chains.simulate import chain_rhs
from ..chains.simulate import pack as pack_chain
from ..numerics import GUARD_SIG, RHS_SIG, solve_dense
from ..numerics.first_class import by_address
from .constants import RTOL
from .contact import foot_ahead, guard_heelstrike, guard_midstance, impact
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
    "phases",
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
        :mod:`passym.walkers.contact` expect.
    parts : numpy.ndarray, shape (n, 4)
        Swing-chain particles, rows ``(link, along, across, mass)`` (m, kg), see
        :meth:`passym.walkers.model.Walker.particles`.
    length_stance, length_swing : float
        Stance and swing leg lengths (m).
    coeffs : passym.chains.coefficients.ChainCoefficients
        Coefficients of the swing-phase chain (for energies).
    """

    stance: str
    p: NDArray[np.float64]  # chain parameters + [L_st, L_sw, sin γ, cos γ]
    parts: NDArray[np.float64]  # swing-chain particles (link, along, across, mass)
    length_stance: float
    length_swing: float
    coeffs: ChainCoefficients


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
    chain = walker.swing_chain(stance)
    c = coefficients(chain)
    L_st, L_sw = walker.leg(stance).length, walker.leg(other(stance)).length
    p = np.concatenate(
        (pack_chain(c), [L_st, L_sw, math.sin(walker.slope), math.cos(walker.slope)])
    )
    return Phase(stance, p, walker.particles(stance), L_st, L_sw, c)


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
        Kinetic energy (J).
    """
    M = mass_matrix(ph.coeffs.Mc, ph.coeffs.Ms, y[:2])
    return 0.5 * float(y[2:] @ M @ y[2:])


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
        float(energy(ph.coeffs, y[:2], y[2:])[0]),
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
        by_address(chain_rhs, RHS_SIG),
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
        float(energy(ph.coeffs, y[:2], y[2:])[0]),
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
        L_sw)``, the swing foot on the slope behind the stance foot.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the ``stance`` chain (rad, rad/s).

    Raises
    ------
    ValueError
        If ``phi_sw`` is not given and the swing leg cannot reach the slope.
    """
    L_st, L_sw = walker.leg(stance).length, walker.leg(other(stance)).length
    if phi_sw is None:
        ratio = L_st * math.cos(phi_st) / L_sw
        if abs(ratio) > 1:
            raise ValueError("the swing leg cannot reach the slope at this stance angle")
        phi_sw = -math.acos(ratio)
    th1, th2 = to_chain_angles(walker, phi_st, phi_sw)
    return np.array([th1, th2, rate_st, rate_sw])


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
    ph = phases(walker)
    out, x = [], 0.0
    for s in w.steps:
        t = np.append(np.arange(0.0, s.time, 1.0 / rate), s.time)
        y, _, _, _ = solve_dense(
            chain_rhs, 0.0, s.y_start, t, ph[s.stance].p, rtol, rtol * 1e-2, 1_000_000
        )
        out.append(StepTrajectory(s.stance, t, y, x))
        if not s.fell:
            x += s.length
    return out
