"""Matched systems with the same bearing: fitted joint torques moved to other chains.

Matched kinematics need matched torques. A bearing's Coulomb friction grows with the load it
carries (μ = friction arm × load), so the *same bearing* on a heavier KMC-matched twin is a
larger Coulomb torque, while viscous and drag terms stay. Torques in N·m (see
:class:`~passym.chains.torques.TorqueModel`), angles in rad, loads in N.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..chains.coefficients import coefficients
from ..chains.frequencies import equilibrium
from ..chains.model import Chain
from ..chains.simulate import Trajectory, simulate
from ..chains.torques import TorqueModel
from ..core.results import Result


def joint_loads(chain: Chain) -> np.ndarray:
    """Static load (N) on each joint: the weight of everything it carries.

    Parameters
    ----------
    chain : Chain
        The chain (its links' own masses in kg, its gravity in m/s²).

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``g`` times the total mass of links ``j..n`` for each joint ``j`` (N).
    """
    return np.array(
        [chain.gravity * sum(link.own_mass for link in chain.links[j:]) for j in range(chain.n)]
    )


def bearing_torque(fit_torque: TorqueModel, fitted: Chain, other: Chain) -> TorqueModel:
    """``fit_torque`` moved to ``other`` as the *same bearing*.

    Coulomb friction is scaled with the load each joint carries (μ = friction arm × load),
    viscous and drag unchanged.

    Parameters
    ----------
    fit_torque : TorqueModel
        Torques fitted on ``fitted``.
    fitted : Chain
        The chain the torques were fitted on.
    other : Chain
        The chain to move them to (same number of links).

    Returns
    -------
    TorqueModel
        ``fit_torque`` with each Coulomb torque (N m) multiplied by the ratio of the joint
        loads, other / fitted.
    """
    n = fitted.n
    mu = np.asarray(fit_torque.packed(n)[n : 2 * n])
    scale = joint_loads(other) / joint_loads(fitted)
    return TorqueModel(
        viscous=fit_torque.viscous,
        coulomb=tuple(mu * scale),
        drag=fit_torque.drag,
        coulomb_eps=fit_torque.coulomb_eps,
    )


def amplitude(tr: Trajectory, rest: np.ndarray, window: float = 1.5) -> float:
    """Largest |θ1 − rest| in the last ``window`` s of a run (rad).

    Parameters
    ----------
    tr : Trajectory
        A simulated run.
    rest : numpy.ndarray, shape (n,)
        Equilibrium angles (rad); only link 1 is used.
    window : float, optional
        Length of the end of the run looked at (s).

    Returns
    -------
    float
        Link 1's largest excursion from rest in that window (rad).
    """
    sel = tr.t >= tr.t[-1] - window
    return float(np.max(np.abs(tr.theta[sel, 0] - rest[0])))


@dataclass(frozen=True, eq=False, repr=False)
class SameBearingRun(Result):
    """One matched chain run with the fitted torques, identical and as the same bearing.

    Attributes
    ----------
    system : str
        The chain's name.
    total_mass_kg : float
        Its total mass (kg).
    coulomb_same_bearing_nm : list of float
        Its Coulomb torques as the same bearing (N·m).
    amplitude_identical_rad, amplitude_same_bearing_rad : float
        Link 1's end amplitude (:func:`amplitude`) with each torque model (rad).
    max_diff_identical_rad, max_diff_same_bearing_rad : float
        Largest angle difference from the fitted chain's own run (rad).
    identical, same_bearing : Trajectory
        The two runs (left out of :meth:`to_dict`).
    """

    system: str
    total_mass_kg: float
    coulomb_same_bearing_nm: list[float]
    amplitude_identical_rad: float
    amplitude_same_bearing_rad: float
    max_diff_identical_rad: float
    max_diff_same_bearing_rad: float
    identical: Trajectory = field(repr=False)
    same_bearing: Trajectory = field(repr=False)


def same_bearing_runs(
    fit_torque: TorqueModel,
    fitted: Chain,
    chains: list[Chain],
    theta0: ArrayLike,
    *,
    duration: float,
    rate: float,
) -> list[SameBearingRun]:
    """Each of ``chains`` (KMC-matched to ``fitted``) run from θ0 with two torque models.

    The two are (a) the identical fitted torques and (b) the same bearing (load-scaled
    Coulomb friction). Matched kinematics need matched torques: with (a) every matched
    system moves alike; with (b) the heavier ones lose amplitude faster — the thesis's
    slight amplitude differences.

    Parameters
    ----------
    fit_torque : TorqueModel
        The fitted torques (``FrictionFit.torque``).
    fitted : Chain
        Their chain, whose own run is the reference.
    chains : list of Chain
        Chains matched to ``fitted``.
    theta0 : array_like, shape (n,)
        Release angles (rad), released from rest.
    duration : float
        Length of each run (s).
    rate : float
        Output sample rate (Hz).

    Returns
    -------
    list of SameBearingRun
        One per chain, in order.
    """
    rest = equilibrium(coefficients(fitted))
    ref = simulate(
        fitted, theta0, duration=duration, rate=rate, torque=fit_torque, name=fitted.name
    )
    out = []
    for ch in chains:
        same = simulate(
            ch,
            theta0,
            duration=duration,
            rate=rate,
            torque=fit_torque,
            name=f"{ch.name}, identical torques",
        )
        bt = bearing_torque(fit_torque, fitted, ch)
        bear = simulate(
            ch, theta0, duration=duration, rate=rate, torque=bt, name=f"{ch.name}, same bearing"
        )
        out.append(
            SameBearingRun(
                ch.name,
                ch.total_mass,
                list(bt.coulomb),
                amplitude(same, rest),
                amplitude(bear, rest),
                float(np.max(np.abs(same.theta - ref.theta))),
                float(np.max(np.abs(bear.theta - ref.theta))),
                same,
                bear,
            )
        )
    return out
