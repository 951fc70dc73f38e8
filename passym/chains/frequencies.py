"""Frequencies: small-angle normal modes of the linearised chain, and spectral peaks of runs."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import eigh
from scipy.signal import periodogram

from .coefficients import ChainCoefficients
from .dynamics import mass_matrix


def equilibrium(c: ChainCoefficients) -> NDArray[np.float64]:
    """The hanging equilibrium θ* (rad): each G_i = g(P_i sin θ_i + Q_i cos θ_i) vanishes alone.

    Parameters
    ----------
    c : ChainCoefficients
        The chain's coefficients; only ``Gs`` and ``Gc`` matter.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Absolute link angles from the downward vertical at the stable equilibrium (rad);
        all zero for an on-axis chain.
    """
    theta: NDArray[np.float64] = np.arctan2(-c.Gc, c.Gs)
    return theta


def small_angle_frequencies(c: ChainCoefficients) -> NDArray[np.float64]:
    """Normal-mode frequencies (Hz, ascending) of M(θ*) δθ̈ + K δθ = 0 about the equilibrium.

    ``K = diag(g (P_i cos θ_i* − Q_i sin θ_i*))``; the N θ̇² term is second order and drops.

    Parameters
    ----------
    c : ChainCoefficients
        The chain's coefficients (their gravity sets the stiffness K).

    Returns
    -------
    numpy.ndarray, shape (n,)
        The n normal-mode frequencies (Hz), ascending (negative eigenvalues clipped to 0).
    """
    th = equilibrium(c)
    M = mass_matrix(c.Mc, c.Ms, th)
    K = np.diag(c.gravity * (c.Gs * np.cos(th) - c.Gc * np.sin(th)))
    lam = eigh(K, M, eigvals_only=True)
    freqs: NDArray[np.float64] = np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)
    return freqs


def dominant_frequency(signal: ArrayLike, rate: float) -> float:
    """Frequency (Hz) of the largest periodogram peak (Hann window, mean removed), refined by
    parabolic interpolation of the log power around the peak bin.

    Parameters
    ----------
    signal : array_like, shape (m,)
        Uniformly sampled signal (any unit, e.g. an angle in rad); non-finite samples are
        dropped.
    rate : float
        Sampling rate (Hz).

    Returns
    -------
    float
        Frequency of the largest peak above the zero bin (Hz); NaN with fewer than 8 finite
        samples.
    """
    x = np.asarray(signal, dtype=float)
    x = x[np.isfinite(x)]
    if x.size < 8:
        return float("nan")
    f, pxx = periodogram(x - x.mean(), fs=rate, window="hann", detrend=False)
    k = int(np.argmax(pxx[1:])) + 1
    if 1 <= k < len(pxx) - 1 and np.all(pxx[k - 1 : k + 2] > 0):
        a, b, cc = np.log(pxx[k - 1 : k + 2])
        den = a - 2 * b + cc
        delta = 0.5 * (a - cc) / den if den != 0 else 0.0
        return float(f[k] + delta * (f[1] - f[0]))
    return float(f[k])
