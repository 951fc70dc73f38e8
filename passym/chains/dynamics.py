"""Compiled evaluation of M(θ), N(θ), G(θ) and the accelerations θ̈.

All kernels take the coefficient arrays of :class:`~passym.chains.coefficients.ChainCoefficients`
(never the masses), so two systems with equal KMCs evaluate to bit-identical right-hand sides.
They are ``numba.njit(cache=True)`` functions, callable from Python and from other kernels.

Their arguments, named alike everywhere: ``Mc``, ``Ms`` (n, n) the cosine (diagonal J_i) and
antisymmetric sine inertia coefficients (kg·m²); ``Gs``, ``Gc`` (n,) the sine and cosine
gravity coefficients (kg·m, without g); ``g`` (m/s²); ``theta`` (n,) absolute link angles from
the downward vertical (rad); ``omega`` (n,) their rates (rad/s).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .coefficients import ChainCoefficients

FloatArray = NDArray[np.float64]


@njit(cache=True)
def mass_matrix(Mc: FloatArray, Ms: FloatArray, theta: FloatArray) -> FloatArray:
    """M(θ), shape (n, n), kg·m².

    Parameters
    ----------
    Mc, Ms, theta : numpy.ndarray
        See the module docstring.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        The symmetric mass matrix ``M_ij = Mc_ij cos(θ_i − θ_j) + Ms_ij sin(θ_i − θ_j)``
        (kg·m²).
    """
    n = theta.shape[0]
    M = np.empty((n, n))
    for i in range(n):
        M[i, i] = Mc[i, i]
        for j in range(i + 1, n):
            d = theta[i] - theta[j]
            v = Mc[i, j] * np.cos(d) + Ms[i, j] * np.sin(d)
            M[i, j] = v
            M[j, i] = v
    return M


@njit(cache=True)
def velocity_matrix(Mc: FloatArray, Ms: FloatArray, theta: FloatArray) -> FloatArray:
    """N(θ), shape (n, n), kg·m²; multiplies θ̇² element-wise. Antisymmetric, zero diagonal.

    Parameters
    ----------
    Mc, Ms, theta : numpy.ndarray
        See the module docstring.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        ``N_ij = Mc_ij sin(θ_i − θ_j) − Ms_ij cos(θ_i − θ_j)`` for i ≠ j, 0 on the
        diagonal (kg·m²).
    """
    n = theta.shape[0]
    N = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            if i != j:
                d = theta[i] - theta[j]
                N[i, j] = Mc[i, j] * np.sin(d) - Ms[i, j] * np.cos(d)
    return N


@njit(cache=True)
def gravity_vector(Gs: FloatArray, Gc: FloatArray, g: float, theta: FloatArray) -> FloatArray:
    """G(θ), shape (n,), N·m (includes g).

    Parameters
    ----------
    Gs, Gc, g, theta
        See the module docstring.

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``G_i = g (P_i sin θ_i + Q_i cos θ_i)`` (N·m).
    """
    return g * (Gs * np.sin(theta) + Gc * np.cos(theta))


@njit(cache=True)
def solve_spd(M: FloatArray, b: FloatArray) -> FloatArray:
    """Solve M x = b for a small symmetric positive-definite M by Cholesky (no LAPACK call).

    Parameters
    ----------
    M : numpy.ndarray, shape (n, n)
        Symmetric positive-definite matrix (only its lower triangle is read).
    b : numpy.ndarray, shape (n,)
        Right-hand side.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The solution ``x`` (NaN entries when ``M`` is not positive definite).
    """
    n = b.shape[0]
    L = np.zeros((n, n))
    for j in range(n):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        L[j, j] = np.sqrt(s)
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]
    return x


@njit(cache=True)
def accelerations(
    Mc: FloatArray,
    Ms: FloatArray,
    Gs: FloatArray,
    Gc: FloatArray,
    g: float,
    theta: FloatArray,
    omega: FloatArray,
    torque: FloatArray,
) -> FloatArray:
    """θ̈ = M⁻¹ (T − N θ̇² − G), shape (n,), rad/s².

    Parameters
    ----------
    Mc, Ms, Gs, Gc, g, theta, omega
        See the module docstring.
    torque : numpy.ndarray, shape (n,)
        Generalised torques T on the absolute angles (N·m), e.g. from
        :func:`passym.chains.torques.applied_torque`.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Angular accelerations θ̈ (rad/s²).
    """
    M = mass_matrix(Mc, Ms, theta)
    N = velocity_matrix(Mc, Ms, theta)
    rhs = torque - N @ (omega * omega) - gravity_vector(Gs, Gc, g, theta)
    return solve_spd(M, rhs)


def energy(coeffs: ChainCoefficients, theta: FloatArray, omega: FloatArray) -> FloatArray:
    """Total mechanical energy (J) at states ``theta``, ``omega`` of shape (..., n).

    Potential energy is zero with every link hanging straight down.

    Parameters
    ----------
    coeffs : ChainCoefficients
        The chain's coefficients.
    theta : numpy.ndarray, shape (n,) or (k, n)
        Absolute link angles from the downward vertical (rad), one state or ``k`` states.
    omega : numpy.ndarray, shape (n,) or (k, n)
        Absolute angular rates (rad/s), shaped like ``theta``.

    Returns
    -------
    numpy.ndarray, shape (k,)
        Kinetic plus potential energy of each state (J); ``k = 1`` for a single state.
    """
    theta = np.atleast_2d(theta)
    omega = np.atleast_2d(omega)
    out = np.empty(theta.shape[0])
    for k in range(theta.shape[0]):
        M = mass_matrix(coeffs.Mc, coeffs.Ms, theta[k])
        kin = 0.5 * omega[k] @ M @ omega[k]
        # U = -g Σ (P_i cos θ_i - Q_i sin θ_i) + const; dU/dθ_i = G_i. Zero when hanging.
        pot = coeffs.gravity * np.sum(
            coeffs.Gs * (1 - np.cos(theta[k])) + coeffs.Gc * np.sin(theta[k])
        )
        out[k] = kin + pot
    return out
