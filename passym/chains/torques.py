"""Applied torques T(t, θ, θ̇) on a chain: joint friction, air drag and actuators.

Joint j (1-based) joins link j-1 to link j (joint 1 is the ground pivot). Its relative rate
is ``φ̇_j = θ̇_j − θ̇_{j−1}`` (θ̇_0 = 0). A joint torque τ_j acts +τ_j on link j and −τ_j on
link j−1, so in absolute coordinates the generalised torque is ``T_i = τ_i − τ_{i+1}``.

* viscous joint friction  ``τ_j = −c_j φ̇_j``                       c in N·m·s/rad
* Coulomb joint friction  ``τ_j = −μ_j tanh(φ̇_j / ε)``             μ in N·m, ε in rad/s
  (a smooth stand-in for sign(φ̇); ε = 1e-3 rad/s by default)
* quadratic air drag      ``T_i = −k_i |θ̇_i| θ̇_i`` on link i        k in N·m·s²/rad²
  (exact for a link turning about a fixed pivot; the translation of lower pivots is ignored)
* actuator                ``τ_j = τ0_j + A_j sin(2π f_j t + φ_j)``   τ0, A in N·m, f in Hz
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def _zeros() -> tuple[float, ...]:
    return ()


@dataclass(frozen=True)
class TorqueModel:
    """Per-joint (or per-link, for drag) torque parameters; empty tuples mean zero.

    Each tuple holds one value (used for every joint) or one per joint (link, for drag);
    see the module docstring for the formulas.

    Attributes
    ----------
    viscous : tuple of float, default ()
        Viscous joint friction ``c_j`` (N·m·s/rad).
    coulomb : tuple of float, default ()
        Coulomb joint friction ``μ_j`` (N·m).
    coulomb_eps : float, default 1e-3
        Smoothing rate ``ε`` of the Coulomb term (rad/s).
    drag : tuple of float, default ()
        Quadratic air drag ``k_i`` per link (N·m·s²/rad²).
    constant : tuple of float, default ()
        Constant actuator torque ``τ0_j`` (N·m).
    amplitude : tuple of float, default ()
        Sinusoidal actuator amplitude ``A_j`` (N·m).
    frequency : tuple of float, default ()
        Actuator frequency ``f_j`` (Hz).
    phase : tuple of float, default ()
        Actuator phase ``φ_j`` (rad).
    """

    viscous: tuple[float, ...] = field(default_factory=_zeros)
    coulomb: tuple[float, ...] = field(default_factory=_zeros)
    coulomb_eps: float = 1e-3
    drag: tuple[float, ...] = field(default_factory=_zeros)
    constant: tuple[float, ...] = field(default_factory=_zeros)
    amplitude: tuple[float, ...] = field(default_factory=_zeros)
    frequency: tuple[float, ...] = field(default_factory=_zeros)
    phase: tuple[float, ...] = field(default_factory=_zeros)

    @property
    def is_passive(self) -> bool:
        """True when no torque of any kind is applied."""
        return not any(
            any(v != 0 for v in getattr(self, f))
            for f in ("viscous", "coulomb", "drag", "constant", "amplitude")
        )

    def packed(self, n: int) -> FloatArray:
        """``[viscous, coulomb, drag, constant, amplitude, frequency, phase]`` (n each), ε.

        Parameters
        ----------
        n : int
            Number of links (and joints) of the chain.

        Returns
        -------
        numpy.ndarray, shape (7 n + 1,)
            The parameters in SI units, each broadcast to ``n`` values, then ``coulomb_eps``;
            the ``q`` array of :func:`applied_torque`.

        Raises
        ------
        ValueError
            When a tuple has neither 1 nor ``n`` values.
        """
        memo: dict[int, FloatArray] = self.__dict__.setdefault("_packed", {})
        if n not in memo:  # the model is frozen: pack it once per link count
            memo[n] = _packed(self, n)
        return memo[n].copy()


def _packed(model: TorqueModel, n: int) -> FloatArray:
    """The body of :meth:`TorqueModel.packed`."""
    parts = []
    for name in ("viscous", "coulomb", "drag", "constant", "amplitude", "frequency", "phase"):
        v = np.zeros(n)
        vals = getattr(model, name)
        if len(vals) == 1:
            v[:] = vals[0]
        elif len(vals) == n:
            v[:] = vals
        elif len(vals):
            raise ValueError(f"{name}: give 1 value or one per joint ({n}), got {len(vals)}")
        parts.append(v)
    parts.append(np.array([model.coulomb_eps]))
    return np.concatenate(parts)


PASSIVE = TorqueModel()


@njit(cache=True)
def applied_torque(t: float, theta: FloatArray, omega: FloatArray, q: FloatArray) -> FloatArray:
    """Generalised torque T (n,), N·m, from packed parameters ``q`` (see :meth:`TorqueModel.packed`).

    Parameters
    ----------
    t : float
        Time (s), for the actuators.
    theta : numpy.ndarray, shape (n,)
        Absolute link angles from the downward vertical (rad); only its length is used.
    omega : numpy.ndarray, shape (n,)
        Absolute angular rates (rad/s).
    q : numpy.ndarray, shape (7 n + 1,)
        Packed torque parameters from :meth:`TorqueModel.packed`.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Generalised torque on each absolute angle, ``T_i = τ_i − τ_{i+1}`` minus the drag
        on link i (N·m).
    """
    n = theta.shape[0]
    eps = q[7 * n]
    tau = np.zeros(n + 1)  # joint torques, tau[n] = 0 beyond the tip
    for j in range(n):
        rel = omega[j] - (omega[j - 1] if j > 0 else 0.0)
        tau[j] = (
            -q[j] * rel
            - q[n + j] * np.tanh(rel / eps)
            + q[3 * n + j]
            + q[4 * n + j] * np.sin(2.0 * np.pi * q[5 * n + j] * t + q[6 * n + j])
        )
    T = np.empty(n)
    for i in range(n):
        T[i] = tau[i] - tau[i + 1] - q[2 * n + i] * abs(omega[i]) * omega[i]
    return T


def is_passive(p: NDArray[np.float64], n: int) -> bool:
    """True when packed chain parameters ``p`` describe an ``n``-link chain with no torque.

    Parameters
    ----------
    p : numpy.ndarray
        Packed parameters (:func:`passym.chains.simulate.pack`): ``[n, g, Mc (n²), Ms (n²),
        Gs (n), Gc (n), torques (7 n + 1), ...]``.
    n : int
        The number of links expected.

    Returns
    -------
    bool
        Whether ``p`` is for ``n`` links and every torque coefficient (all but the last
        entry of the torque block, the friction smoothing ε) is zero.
    """
    return bool(passive_rows(p, n))


def passive_rows(P: NDArray[np.float64], n: int) -> NDArray[np.bool_]:
    """:func:`is_passive` of every row of a stack of packed chain parameters.

    Parameters
    ----------
    P : numpy.ndarray, shape (..., k)
        Packed parameters, one chain per row (last axis).
    n : int
        The number of links expected.

    Returns
    -------
    numpy.ndarray of bool, shape (...)
        Per row, whether it is an ``n``-link chain with no torque.
    """
    start = 2 + 2 * n * n + 2 * n
    if P.shape[-1] < start + 7 * n + 1:
        return np.zeros(P.shape[:-1], dtype=bool)
    out: NDArray[np.bool_] = (P[..., 0].astype(np.int64) == n) & np.all(
        P[..., start : start + 7 * n] == 0.0, axis=-1
    )
    return out
