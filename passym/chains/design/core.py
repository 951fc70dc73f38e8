"""The bounded least-squares design core shared by chain design and walker matching.

A design problem is a residual function ``fn(x)`` of the bounded design variables ``x``
(masses in kg, positions in m), each residual a coefficient's difference from the target's
divided by its scale (:func:`residual_scales`). Solutions are found by multistart bounded
least squares (:func:`scipy.optimize.least_squares`, trust region reflective) and kept when
every residual is within the tolerance, they are not the target itself and they differ from
every solution kept before by more than 1e-3 relative. The solution family's dimension at a
solution is the number of unknowns minus the rank of the residual's Jacobian there.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from ...core.results import Result
from ..coefficients import partner_of

FloatArray = NDArray[np.float64]
#: A residual function of the design variables: ``fn(x) -> residuals``.
ResidualFn = Callable[[FloatArray], FloatArray]


class DesignStatus(enum.StrEnum):
    """Outcome of a design: all designs asked for, fewer, or none."""

    OK = "ok"
    PARTIAL = "partial"
    INFEASIBLE = "infeasible"


def residual_scales(kmc: Mapping[str, float], names: Sequence[str]) -> FloatArray:
    """Magnitude each coefficient's residual is measured against.

    An off-axis partner (``M1,2s``, ``G1c``, ``L.M1,2s``: see
    :func:`~passym.chains.coefficients.partner_of`) is measured against its pair's magnitude
    ``hypot(pair, partner)``, every other coefficient against its own ``|value|`` (a name
    ``kmc`` lacks counts as 0; the floor is 1e-300).

    Parameters
    ----------
    kmc : mapping of str to float
        The target's coefficients by name (SI).
    names : sequence of str
        The coefficients matched.

    Returns
    -------
    numpy.ndarray, shape (len(names),)
        The scales, in each coefficient's unit.
    """
    out = []
    for nm in names:
        pair = partner_of(nm)
        value = kmc.get(nm, 0.0)
        out.append(math.hypot(kmc[pair], value) if pair is not None else abs(value))
    scales: FloatArray = np.maximum(np.array(out, dtype=float), 1e-300)
    return scales


def relative_residuals(
    values: Mapping[str, float], target: Mapping[str, float], names: Sequence[str]
) -> dict[str, float]:
    """``|values − target| / scale`` per name (:func:`residual_scales` of ``target``).

    Parameters
    ----------
    values, target : mapping of str to float
        Coefficients of the design and of the target (SI; a missing name counts as 0).
    names : sequence of str
        The coefficients matched.

    Returns
    -------
    dict of str to float
        Name to relative residual (dimensionless).
    """
    scales = residual_scales(target, names)
    return {
        nm: float(abs(values.get(nm, 0.0) - target.get(nm, 0.0)) / s)
        for nm, s in zip(names, scales, strict=True)
    }


def random_start(
    rng: np.random.Generator, lower: FloatArray, upper: FloatArray, log_lower: FloatArray
) -> FloatArray:
    """A start inside the bounds, one draw of ``rng`` per variable, in order.

    Parameters
    ----------
    rng : numpy.random.Generator
        The random source.
    lower, upper : numpy.ndarray, shape (p,)
        Bounds (kg or m).
    log_lower : numpy.ndarray, shape (p,)
        Where finite (masses), the draw is log-uniform in [log_lower, upper]; where NaN,
        uniform in [lower, upper].

    Returns
    -------
    numpy.ndarray, shape (p,)
        The start, clipped to the bounds.
    """
    x = [
        np.exp(rng.uniform(np.log(a), np.log(hi))) if math.isfinite(a) else rng.uniform(lo, hi)
        for lo, hi, a in zip(lower, upper, log_lower, strict=True)
    ]
    start: FloatArray = np.clip(np.array(x, dtype=float), lower, upper)
    return start


def solve_bounded(
    fn: ResidualFn, x0: FloatArray, lower: FloatArray, upper: FloatArray, max_nfev: int
) -> FloatArray:
    """Bounded least squares from ``x0`` to tolerances 1e-15, variables scaled by ``|x0|``.

    Parameters
    ----------
    fn : callable
        Residuals of a design vector.
    x0 : numpy.ndarray, shape (p,)
        Start, within the bounds.
    lower, upper : numpy.ndarray, shape (p,)
        Bounds.
    max_nfev : int
        Residual evaluations at most.

    Returns
    -------
    numpy.ndarray, shape (p,)
        The least-squares point.
    """
    x_scale = np.maximum(np.abs(x0), 1e-3 * (upper - lower))
    sol = least_squares(
        fn,
        x0,
        bounds=(lower, upper),
        method="trf",
        x_scale=x_scale,
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=max_nfev,
    )
    x: FloatArray = sol.x
    return x


def family_dimension(fn: ResidualFn, x: FloatArray) -> int:
    """Dimension of the solution family of ``fn(x) = 0`` at a solution ``x``.

    Parameters
    ----------
    fn : callable
        ``fn(x) -> residuals``, a NumPy array of any length.
    x : numpy.ndarray, shape (p,)
        A solution (any units: each Jacobian column is scaled by ``|x_k|``).

    Returns
    -------
    int
        ``p`` minus the numerical rank (gap 1e-7) of the central-difference Jacobian (0 for
        an isolated solution).
    """
    h = 1e-7 * np.maximum(np.abs(x), 1e-6)
    cols = [
        (fn(x + e) - fn(x - e)) / (2 * hh) * max(abs(xx), 1e-6)
        for e, hh, xx in ((np.eye(x.size)[k] * h[k], h[k], x[k]) for k in range(x.size))
    ]
    s = np.linalg.svd(np.array(cols).T, compute_uv=False)
    rank = int(np.sum(s > 1e-7 * s[0])) if s.size and s[0] > 0 else 0
    return x.size - rank


@dataclass(frozen=True, repr=False)
class Multistart(Result):
    """What :func:`multistart_designs` found.

    Attributes
    ----------
    found : tuple of numpy.ndarray
        The distinct solutions (design vectors).
    best : numpy.ndarray or None
        The attempt of least max residual (None when every start failed).
    best_cost : float
        Its largest absolute residual.
    family : int
        Solution family dimension at the first solution (or at ``best``; 0 without one).
    hit_target : bool
        Whether a start converged to the target itself.
    """

    found: tuple[FloatArray, ...]
    best: FloatArray | None
    best_cost: float
    family: int
    hit_target: bool

    def status(self, count: int) -> DesignStatus:
        """OK with ``count`` solutions, PARTIAL with fewer, INFEASIBLE with none.

        Parameters
        ----------
        count : int
            Solutions asked for.

        Returns
        -------
        DesignStatus
            The status.
        """
        if not self.found:
            return DesignStatus.INFEASIBLE
        return DesignStatus.OK if len(self.found) >= count else DesignStatus.PARTIAL


def multistart_designs(
    fn: ResidualFn,
    lower: FloatArray,
    upper: FloatArray,
    log_lower: FloatArray,
    *,
    count: int,
    seed: int,
    tol: float,
    max_nfev: int,
    max_starts: int | None = None,
    target: FloatArray | None = None,
) -> Multistart:
    """Up to ``count`` distinct solutions of ``fn(x) = 0`` within the bounds.

    Parameters
    ----------
    fn : callable
        Scaled residuals of a design vector.
    lower, upper : numpy.ndarray, shape (p,)
        Bounds of the design variables (kg or m).
    log_lower : numpy.ndarray, shape (p,)
        Lower end of a log-uniform start per variable, NaN for a uniform start
        (:func:`random_start`).
    count : int
        Solutions wanted.
    seed : int
        Seed of the random starts.
    tol : float
        Largest absolute scaled residual of a solution.
    max_nfev : int
        Residual evaluations per least-squares run at most.
    max_starts : int or None, default None
        Starts at most (default ``40 count + 40``).
    target : numpy.ndarray or None, default None
        The target's own design vector, if it has one: converging to it (within 1e-6
        relative) is not a new design.

    Returns
    -------
    Multistart
        The solutions, the best attempt and the family dimension.
    """
    rng = np.random.default_rng(seed)
    found: list[FloatArray] = []
    best: FloatArray | None = None
    best_cost = np.inf
    family: int | None = None
    hit_target = False
    for _ in range(max_starts or 40 * count + 40):
        if len(found) >= count:
            break
        try:
            x = solve_bounded(
                fn, random_start(rng, lower, upper, log_lower), lower, upper, max_nfev
            )
        except ValueError:
            continue
        r = float(np.max(np.abs(fn(x))))
        if r < best_cost:
            best, best_cost = x, r
        if r > tol:
            continue
        if target is not None and np.all(np.abs(x - target) <= 1e-6 * np.maximum(np.abs(x), 1e-9)):
            hit_target = True
            continue
        if any(np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-9)) < 1e-3 for y in found):
            continue
        found.append(x)
        if family is None:
            family = family_dimension(fn, x)
    if family is None:
        family = family_dimension(fn, best) if best is not None else 0
    return Multistart(tuple(found), best, float(best_cost), family, hit_target)
