"""The coefficients of the chain's equations of motion and their names (the KMCs).

Notes
-----
Derivation (first principles; the thesis's eqs. 3.4-3.8 carry typos):

With absolute angles (see :mod:`passym.chains.model`), a mass at (a, c) on link j moves with
velocity ``Σ_{k<j} l_k θ̇_k e_across(θ_k) + θ̇_j (a e_across(θ_j) - c e_along(θ_j))``, so the
kinetic energy ``½ θ̇ᵀ M(θ) θ̇`` has

    M_jj = J_j                                   J_j = Σ_j m (a² + c²) + l_j² m_{>j}
    M_ij = Mc_ij cos(θ_i - θ_j) + Ms_ij sin(θ_i - θ_j)      (i ≠ j)
    Mc_ij = l_i P_j,  Ms_ij = l_i Q_j            (i < j; Mc symmetric, Ms antisymmetric)
    P_j = Σ_j m a + l_j m_{>j},  Q_j = Σ_j m c

where ``m_{>j}`` is all mass beyond link j. The potential ``U = g Σ m y`` gives
``G_j = ∂U/∂θ_j = g (P_j sin θ_j + Q_j cos θ_j)``. Because M_ij depends on θ_i - θ_j only,
Lagrange's equations collapse to

    M(θ) θ̈ + N(θ) θ̇² + G(θ) = T,      N_ij = ∂M_ij/∂θ_j = Mc_ij sin(θ_i-θ_j) - Ms_ij cos(θ_i-θ_j)

with ``N_ii = 0`` and θ̇² taken element-wise.

Names (KMCs):

``M{i},{j}`` = Mc_ij for i ≤ j (kg·m²), ``G{i}`` = P_i (kg·m, *without* g), all 1-based. Off-axis
partners: ``M{i},{j}s`` = Ms_ij (i < j, kg·m²) and ``G{i}c`` = Q_i (kg·m); they exist, and are
listed, only for chains with a mass off a link's axis (an on-axis chain has them all zero).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .model import Chain

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ChainCoefficients:
    """Coefficient arrays of M θ̈ + N θ̇² + G = T for an n-link chain.

    Attributes
    ----------
    Mc : numpy.ndarray, shape (n, n)
        Symmetric; diagonal = J_i (kg·m²), off-diagonal cosine coefficients Mc_ij (kg·m²).
    Ms : numpy.ndarray, shape (n, n)
        Antisymmetric sine coefficients Ms_ij (kg·m²); zero for on-axis chains.
    Gs : numpy.ndarray, shape (n,)
        Sine gravity coefficients P_i (kg·m), without g.
    Gc : numpy.ndarray, shape (n,)
        Cosine gravity coefficients Q_i (kg·m), without g.
    gravity : float
        g (m/s²).
    off_axis : bool, default False
        Whether the partner coefficients are part of the KMC list.
    """

    Mc: FloatArray
    Ms: FloatArray
    Gs: FloatArray
    Gc: FloatArray
    gravity: float
    off_axis: bool = False

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.Gs.shape[0])

    def packed(self) -> FloatArray:
        """Flat float64 array ``[n, g, Mc (n²), Ms (n²), Gs (n), Gc (n)]`` for compiled kernels.

        Returns
        -------
        numpy.ndarray, shape (2 + 2 n² + 2 n,)
            ``n`` (as a float), g (m/s²), then ``Mc`` and ``Ms`` row-major (kg·m²), ``Gs``
            and ``Gc`` (kg·m).
        """
        n = self.n
        return np.concatenate(
            ([float(n), self.gravity], self.Mc.ravel(), self.Ms.ravel(), self.Gs, self.Gc)
        ).astype(np.float64)

    # -- names ---------------------------------------------------------------------------
    def kmc(self) -> dict[str, float]:
        """The KMCs by name (SI: kg·m² for M, kg·m for G), in a stable order.

        Returns
        -------
        dict of str to float
            ``M{i},{j}`` (i ≤ j), then ``G{i}``; for off-axis chains also ``M{i},{j}s``
            (i < j) and ``G{i}c``. Names are 1-based (see the module docstring).
        """
        n = self.n
        out: dict[str, float] = {}
        for i in range(n):
            for j in range(i, n):
                out[f"M{i + 1},{j + 1}"] = float(self.Mc[i, j])
        for i in range(n):
            out[f"G{i + 1}"] = float(self.Gs[i])
        if self.off_axis:
            for i in range(n):
                for j in range(i + 1, n):
                    out[f"M{i + 1},{j + 1}s"] = float(self.Ms[i, j])
            for i in range(n):
                out[f"G{i + 1}c"] = float(self.Gc[i])
        return out

    @classmethod
    def from_kmc(cls, kmc: dict[str, float], gravity: float) -> ChainCoefficients:
        """Rebuild the coefficient arrays from KMC names (missing partners are zero).

        Parameters
        ----------
        kmc : dict of str to float
            KMC values by name, as :meth:`kmc` gives them (kg·m² for M, kg·m for G); every
            ``M{i},{j}`` and ``G{i}`` must be present, partners may be missing.
        gravity : float
            g (m/s²).

        Returns
        -------
        ChainCoefficients
            The arrays; ``off_axis`` is set when any partner name is present.
        """
        n = sum(1 for k in kmc if k.startswith("G") and not k.endswith("c"))
        Mc, Ms = np.zeros((n, n)), np.zeros((n, n))
        Gs, Gc = np.zeros(n), np.zeros(n)
        for i in range(n):
            Gs[i] = kmc[f"G{i + 1}"]
            Gc[i] = kmc.get(f"G{i + 1}c", 0.0)
            for j in range(i, n):
                Mc[i, j] = Mc[j, i] = kmc[f"M{i + 1},{j + 1}"]
                if j > i:
                    Ms[i, j] = kmc.get(f"M{i + 1},{j + 1}s", 0.0)
                    Ms[j, i] = -Ms[i, j]
        off = any(k.endswith(("s", "c")) for k in kmc)
        return cls(Mc, Ms, Gs, Gc, gravity, off)


def reduced_parameters(chain: Chain) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(J, P, Q, l): per-link second moment, along/across first moments and joint lengths.

    ``l`` has n-1 entries (the last link's length plays no part in the motion).

    Parameters
    ----------
    chain : Chain
        Any chain, on or off axis, with or without rods.

    Returns
    -------
    J : numpy.ndarray, shape (n,)
        Second moment of everything link i moves about its pivot, ``J_i`` (kg·m²).
    P : numpy.ndarray, shape (n,)
        Along first moment ``P_i`` including the mass beyond the link (kg·m).
    Q : numpy.ndarray, shape (n,)
        Across first moment ``Q_i`` of the link's own masses (kg·m).
    l : numpy.ndarray, shape (n - 1,)
        Link lengths, pivot to next pivot (m).
    """
    n = chain.n
    J, P, Q = np.zeros(n), np.zeros(n), np.zeros(n)
    lengths = np.array([link.length for link in chain.links[:-1]], dtype=float)
    for j, link in enumerate(chain.links):
        beyond = chain.mass_beyond(j)
        a, c = link.own_first_moment
        lj = (link.length or 0.0) if j < n - 1 else 0.0  # Chain checks the length is set
        J[j] = link.own_second_moment + lj**2 * beyond
        P[j] = a + lj * beyond
        Q[j] = c
    return J, P, Q, lengths


def coefficients(chain: Chain) -> ChainCoefficients:
    """The exact coefficient arrays of ``chain`` (see the module docstring for the algebra).

    Parameters
    ----------
    chain : Chain
        Any chain; its gravity is carried along, not folded into G.

    Returns
    -------
    ChainCoefficients
        ``Mc``, ``Ms`` (kg·m²), ``Gs``, ``Gc`` (kg·m) and the chain's gravity; ``off_axis``
        when a mass sits off its link's axis.
    """
    J, P, Q, lengths = reduced_parameters(chain)
    n = chain.n
    Mc, Ms = np.diag(J), np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            Mc[i, j] = Mc[j, i] = lengths[i] * P[j]
            Ms[i, j] = lengths[i] * Q[j]
            Ms[j, i] = -Ms[i, j]
    return ChainCoefficients(Mc, Ms, P.copy(), Q.copy(), chain.gravity, chain.has_off_axis)


def kmc_values(chain: Chain) -> dict[str, float]:
    """The KMCs of ``chain``: ``coefficients(chain).kmc()``.

    Parameters
    ----------
    chain : Chain
        Any chain; the partners are listed only when a mass sits off axis.

    Returns
    -------
    dict of str to float
        KMC name to value (kg·m² for M, kg·m for G).
    """
    return coefficients(chain).kmc()


def partner_of(name: str) -> str | None:
    """The coefficient an off-axis partner pairs with, ``None`` for a non-partner.

    The one definition of a partner: a name ending in ``s`` (``M1,2s`` → ``M1,2``) or ``c``
    (``G1c`` → ``G1``), for chain KMC names and walker coefficient names (``L.M1,2s``)
    alike. Comparisons and designs measure a partner against its pair's magnitude.

    Parameters
    ----------
    name : str
        A coefficient name.

    Returns
    -------
    str or None
        The pair's name.
    """
    return name[:-1] if name.endswith(("s", "c")) else None
