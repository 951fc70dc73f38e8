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
import numpy.typing as npt
from numpy.typing import NDArray

from .model import Chain, Link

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
        ).astype(np.float64, copy=False)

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

    Notes
    -----
    :func:`particle_reduced` of the chain's point masses, its rods as the extra moments.
    """
    rows = [
        (float(j), p.along, p.across, p.mass)
        for j, link in enumerate(chain.links)
        for p in link.masses
    ]
    extra = np.zeros((chain.n, 3))
    for j, link in enumerate(chain.links):
        if link.rod is not None:  # the rod's own moments, as the link states them
            rod = Link((), link.length, rod=link.rod)
            extra[j] = rod.own_mass, rod.own_first_moment[0], rod.own_second_moment
    # Chain checks every length but the last link's is set
    lengths = np.array([link.length or 0.0 for link in chain.links[:-1]], dtype=float)
    J, P, Q = particle_reduced(np.array(rows, dtype=float).reshape(-1, 4), lengths, extra)
    return J, P, Q, lengths


def particle_reduced(
    parts: npt.ArrayLike, lengths: npt.ArrayLike, extra: npt.ArrayLike | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(J, P, Q) of chains given by their point masses, many chains at once.

    ``J_j = Σ_j m (a² + c²) + l_j² m_{>j}``, ``P_j = Σ_j m a + l_j m_{>j}``,
    ``Q_j = Σ_j m c`` (module docstring); the sums run over the rows in order, as a Python
    loop would (the same floats for one chain).

    Parameters
    ----------
    parts : array_like, shape (..., m, 4)
        Point masses of each chain, rows ``(link, along, across, mass)``: the 0-based link
        index, the position on that link (m) and the mass (kg); zero-mass rows are padding.
    lengths : array_like, shape (..., n - 1)
        Link lengths, pivot to next pivot (m) (n links).
    extra : array_like, shape (..., n, 3), or None
        Further own moments of each link added after its point masses (its rod): mass (kg),
        along first moment (kg·m) and second moment (kg·m²).

    Returns
    -------
    J, P, Q : numpy.ndarray, shape (..., n)
        As :func:`reduced_parameters` (kg·m², kg·m, kg·m).
    """
    rows = np.asarray(parts, dtype=float)
    l_joint = np.asarray(lengths, dtype=float)
    n = l_joint.shape[-1] + 1
    lead = np.broadcast_shapes(rows.shape[:-2], l_joint.shape[:-1])
    on = rows[..., 0, None] == np.arange(n)  # (..., m, n): the row's link

    def _own(x: FloatArray) -> FloatArray:
        """Per link, the sum over its rows of ``x`` (..., m), in row order."""
        if rows.shape[-2] == 0:
            return np.zeros((*lead, n))
        out: FloatArray = np.cumsum(np.where(on, x[..., None], 0.0), axis=-2)[..., -1, :]
        return out

    a, c, m = rows[..., 1], rows[..., 2], rows[..., 3]
    own_m, own_a, own_c = _own(m), _own(m * a), _own(m * c)
    own_2 = _own(m * (_square(a) + _square(c)))
    if extra is not None:
        e = np.asarray(extra, dtype=float)
        own_m, own_a, own_2 = own_m + e[..., 0], own_a + e[..., 1], own_2 + e[..., 2]
    J, P = np.empty((*lead, n)), np.empty((*lead, n))
    for j in range(n):
        beyond = np.zeros(lead)
        for k in range(j + 1, n):
            beyond = beyond + own_m[..., k]
        lj = l_joint[..., j] if j < n - 1 else np.zeros(lead)
        J[..., j] = own_2[..., j] + _square(lj) * beyond
        P[..., j] = own_a[..., j] + lj * beyond
    return J, P, np.broadcast_to(own_c, (*lead, n)).copy()


def _square(x: FloatArray) -> FloatArray:
    """``x**2`` elementwise as Python floats square (C ``pow``; NumPy's ``x*x`` can differ
    in the last bit), so one chain's arrays equal its scalar moments exactly."""
    flat = [v**2 for v in np.asarray(x, dtype=float).ravel().tolist()]
    return np.array(flat, dtype=float).reshape(np.shape(x))


def coefficient_matrices(
    J: npt.ArrayLike, P: npt.ArrayLike, Q: npt.ArrayLike, lengths: npt.ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """``Mc`` and ``Ms`` from the reduced parameters, many chains at once.

    Parameters
    ----------
    J, P, Q : array_like, shape (..., n)
        As :func:`reduced_parameters` (kg·m², kg·m, kg·m).
    lengths : array_like, shape (..., n - 1)
        Link lengths (m).

    Returns
    -------
    Mc, Ms : numpy.ndarray, shape (..., n, n)
        ``Mc`` symmetric with ``J`` on the diagonal and ``Mc_ij = l_i P_j`` (i < j), ``Ms``
        antisymmetric with ``Ms_ij = l_i Q_j`` (kg·m²).
    """
    J, P, Q = (np.asarray(v, dtype=float) for v in (J, P, Q))
    lens = np.asarray(lengths, dtype=float)
    n = J.shape[-1]
    lead = np.broadcast_shapes(J.shape[:-1], lens.shape[:-1])
    Mc, Ms = np.zeros((*lead, n, n)), np.zeros((*lead, n, n))
    for i in range(n):
        Mc[..., i, i] = J[..., i]
        for j in range(i + 1, n):
            Mc[..., i, j] = Mc[..., j, i] = lens[..., i] * P[..., j]
            Ms[..., i, j] = lens[..., i] * Q[..., j]
            Ms[..., j, i] = -Ms[..., i, j]
    return Mc, Ms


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
    Mc, Ms = coefficient_matrices(J, P, Q, lengths)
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
