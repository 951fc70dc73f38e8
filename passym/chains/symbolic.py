"""Each KMC as an expression in the system's masses and lengths (the tables' equation column).

Symbols follow the thesis: ``m_ip`` is mass p on link i, ``l_ip`` its distance from the
link's pivot, ``c_ip`` its offset across the link, ``l_i`` link i's length, and ``mr_i``,
``Lr_i`` the mass and length of a uniform rod on link i.
"""

from __future__ import annotations

import sympy as sp

from .model import Chain


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, positive=True)


def symbolic_kmc(chain: Chain) -> dict[str, sp.Expr]:
    """KMC name -> sympy expression, built on the structure of ``chain`` (not its numbers).

    Parameters
    ----------
    chain : Chain
        The chain whose structure (links, masses per link, off-axis masses, rods) sets the
        symbols; its numeric values are not used.

    Returns
    -------
    dict of str to sympy.Expr
        Expanded expression of each KMC, named and ordered as
        :meth:`~passym.chains.coefficients.ChainCoefficients.kmc` (partners only for
        off-axis chains).
    """
    n = chain.n
    own_mass, own_a, own_c, own_j = [], [], [], []
    for i, link in enumerate(chain.links, start=1):
        sep = "," if max(n, len(link.masses)) > 9 else ""
        ms = [
            (
                _sym(f"m_{i}{sep}{p}"),
                _sym(f"l_{i}{sep}{p}"),
                sp.Symbol(f"c_{i}{sep}{p}", real=True) if q.across else sp.S.Zero,
            )
            for p, q in enumerate(link.masses, start=1)
        ]
        mass = sum((m for m, _, _ in ms), sp.S.Zero)
        a = sum((m * dist for m, dist, _ in ms), sp.S.Zero)
        c = sum((m * cc for m, _, cc in ms), sp.S.Zero)
        j = sum((m * (dist**2 + cc**2) for m, dist, cc in ms), sp.S.Zero)
        if link.rod is not None:
            mr, lr = _sym(f"mr_{i}"), _sym(f"Lr_{i}")
            mass, a, j = mass + mr, a + mr * lr / 2, j + mr * lr**2 / 3
        own_mass.append(mass)
        own_a.append(a)
        own_c.append(c)
        own_j.append(j)
    lengths = [_sym(f"l_{i}") for i in range(1, n)]
    beyond = [sum(own_mass[i + 1 :], sp.S.Zero) for i in range(n)]
    J = [own_j[i] + (lengths[i] ** 2 * beyond[i] if i < n - 1 else 0) for i in range(n)]
    P = [own_a[i] + (lengths[i] * beyond[i] if i < n - 1 else 0) for i in range(n)]
    out: dict[str, sp.Expr] = {}
    for i in range(n):
        for j in range(i, n):
            out[f"M{i + 1},{j + 1}"] = J[i] if i == j else lengths[i] * P[j]
    for i in range(n):
        out[f"G{i + 1}"] = P[i]
    if chain.has_off_axis:
        for i in range(n):
            for j in range(i + 1, n):
                out[f"M{i + 1},{j + 1}s"] = lengths[i] * own_c[j]
        for i in range(n):
            out[f"G{i + 1}c"] = own_c[i]
    return {k: sp.expand(v) for k, v in out.items()}


def substitutions(chain: Chain) -> dict[sp.Symbol, float]:
    """Numeric values (SI) of the symbols used by :func:`symbolic_kmc` for ``chain``.

    Parameters
    ----------
    chain : Chain
        The chain whose masses, positions and lengths the symbols stand for.

    Returns
    -------
    dict of sympy.Symbol to float
        Each mass (kg), position and offset (m), rod mass (kg) and length (m) and link
        length (m) under its symbol.
    """
    n = chain.n
    subs: dict[sp.Symbol, float] = {}
    for i, link in enumerate(chain.links, start=1):
        sep = "," if max(n, len(link.masses)) > 9 else ""
        for p, q in enumerate(link.masses, start=1):
            subs[_sym(f"m_{i}{sep}{p}")] = q.mass
            subs[_sym(f"l_{i}{sep}{p}")] = q.along
            if q.across:
                subs[sp.Symbol(f"c_{i}{sep}{p}", real=True)] = q.across
        if link.rod is not None:
            subs[_sym(f"mr_{i}")] = link.rod.mass
            subs[_sym(f"Lr_{i}")] = link.rod.length
        if i < n and link.length is not None:  # Chain requires it on all but the last
            subs[_sym(f"l_{i}")] = link.length
    return subs
