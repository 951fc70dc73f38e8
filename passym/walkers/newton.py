"""Fixed points of the return map: Newton's method (optionally deflated) and Floquet
multipliers.

Notes
-----
A gait is a fixed point ``P(x*) = x*``, found by Newton's method on ``F(x) = P(x) − x`` with
a central-difference Jacobian (step 1e-6 rad, 1e-6·√(g/L) rad/s) to ``max|F| ≤ 1e-11``,
integrating at ``rtol = 1e-12``. Its Floquet multipliers are the eigenvalues of ``∂P/∂x`` at
``x*``; the gait is stable when all ``|λ| < 1``.

Deflation (Farrell, Birkisson & Funke 2015): Newton on ``F(x) · Π_j (1 + 1/|x − x_j|²)``
is pushed away from the fixed points ``x_j`` already found.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.results import Result
from .section import CYCLE_RTOL, Section, is_distinct, return_map

NEWTON_TOL = 1e-11  #: max |P(x) − x| of a converged fixed point (rad, rad/s)
FD_STEP = 1e-6  #: central-difference step (rad; times √(g/L) for rates)


class NewtonStatus(enum.StrEnum):
    """How :func:`newton` ended (:attr:`NewtonResult.message` says more)."""

    CONVERGED = "converged"
    FELL = "fell"  # the walker falls next to the iterate
    JOINED_KNOWN = "joined a known gait"
    SINGULAR = "singular jacobian"
    DIVERGED = "diverged"
    NOT_CONVERGED = "not converged"  # out of iterations


@dataclass(frozen=True, eq=False, repr=False)
class NewtonResult(Result):
    """Outcome of :func:`newton`.

    Attributes
    ----------
    x : numpy.ndarray, shape (3,)
        Last iterate, section coordinates ``(φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s).
    residual : float
        Undeflated ``max|P(x) − x|`` at ``x`` (rad, rad/s); NaN if the walker fell there.
    status : NewtonStatus
        Converged, or why Newton stopped.
    iterations : int
        Newton iterations done.
    jacobian : numpy.ndarray, shape (3, 3) or None
        ``∂P/∂x`` at the fixed point when converged; None otherwise.
    message : str
        ``"converged"``, or why Newton stopped.
    """

    x: NDArray[np.float64]
    residual: float
    status: NewtonStatus
    iterations: int
    jacobian: NDArray[np.float64] | None
    message: str

    @property
    def converged(self) -> bool:
        """Whether ``residual <= tol``."""
        return self.status is NewtonStatus.CONVERGED


def _jacobian(
    sec: Section,
    x: NDArray[np.float64],
    rtol: float,
    t_max: float | None,
    deflate: Sequence[NDArray[np.float64]] = (),
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(F(x), dF/dx) of F = (P(x) − x)·deflation by central differences (one batch call)."""
    h = FD_STEP * sec.scale
    pts = np.vstack([x] + [x + s * h[j] * np.eye(3)[j] for j in range(3) for s in (1.0, -1.0)])
    val = return_map(sec, pts, rtol=rtol, t_max=t_max) - pts
    if deflate:
        val = val * _deflation(sec, pts, deflate)[:, None]
    F = val[0]
    J = np.empty((3, 3))
    for j in range(3):
        J[:, j] = (val[1 + 2 * j] - val[2 + 2 * j]) / (2.0 * h[j])
    return F, J


def _deflation(
    sec: Section, pts: NDArray[np.float64], roots: Iterable[NDArray[np.float64]]
) -> NDArray[np.float64]:
    """Deflation factor Π (1 + 1/|x − r|²) in scaled coordinates, for each row of ``pts``."""
    m = np.ones(pts.shape[0])
    for r in roots:
        d2 = np.sum(((pts - r) / sec.scale) ** 2, axis=1)
        m *= 1.0 + 1.0 / np.maximum(d2, 1e-300)
    return m


def _merit(
    sec: Section,
    x: NDArray[np.float64],
    rtol: float,
    t_max: float | None,
    deflate: Sequence[NDArray[np.float64]],
) -> float:
    """max |F(x)| (deflated if asked), inf when the walker falls."""
    F = return_map(sec, x[None], rtol=rtol, t_max=t_max)[0] - x
    if deflate:
        F = F * _deflation(sec, x[None], deflate)[0]
    return float(np.max(np.abs(F))) if np.all(np.isfinite(F)) else math.inf


def newton(
    sec: Section,
    x0: ArrayLike,
    *,
    tol: float = NEWTON_TOL,
    max_iter: int = 40,
    rtol: float = CYCLE_RTOL,
    t_max: float | None = None,
    deflate: Iterable[ArrayLike] = (),
    max_step: float = 0.2,
    known: Sequence[NDArray[np.float64]] = (),
    known_tol: float = 1e-4,
    give_up: tuple[int, float] = (15, 1e-3),
) -> NewtonResult:
    """Newton's method for ``P(x) = x`` from ``x0``.

    Steps are capped at ``max_step`` (scaled coordinates) and halved while the residual grows
    by more than a factor 2 or the walker falls. Convergence is judged on the undeflated
    residual ``max|P(x) − x| <= tol``; ``jacobian`` is then ``∂P/∂x`` at the fixed point.

    Parameters
    ----------
    sec : Section
        The Poincaré section (walker, period, first stance leg).
    x0 : array_like, shape (3,)
        Start, section coordinates ``(φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s).
    tol : float
        Convergence threshold on ``max|P(x) − x|`` (rad, rad/s).
    max_iter : int
        Most Newton iterations.
    rtol : float
        Relative tolerance of the return map's integrator.
    t_max : float, optional
        Longest step before it counts as a fall (s); see :func:`return_map`.
    deflate : iterable of array_like, each shape (3,)
        Fixed points to steer away from (see the module docstring).
    max_step : float
        Largest Newton step, max norm in scaled coordinates (rad, rad per natural time
        unit).
    known : sequence of numpy.ndarray, each shape (3,)
        Fixed points already found; an iterate within ``known_tol`` (scaled max norm) of
        one stops the run (not converged, message "joined a known gait").
    known_tol : float
        Distance (scaled max norm) that counts as joining a known fixed point.
    give_up : tuple of (int, float)
        After ``give_up[0]`` iterations with the residual still above ``give_up[1]``, stop.

    Returns
    -------
    NewtonResult
        The last iterate, its residual, and whether (and why not) it converged.
    """
    x = np.asarray(x0, dtype=float).copy()
    roots = tuple(np.asarray(r, dtype=float) for r in deflate)
    res = math.nan
    for it in range(max_iter + 1):
        F, J = _jacobian(sec, x, rtol, t_max, roots)
        if not (np.all(np.isfinite(F)) and np.all(np.isfinite(J))):
            return NewtonResult(
                x,
                math.nan,
                NewtonStatus.FELL,
                it,
                None,
                "the walker falls next to the iterate (Newton left the gait's neighbourhood)",
            )
        merit = float(np.max(np.abs(F)))
        res = merit / _deflation(sec, x[None], roots)[0] if roots else merit
        if res <= tol:
            if roots:  # the Jacobian of the plain map at the fixed point
                _, J = _jacobian(sec, x, rtol, t_max)
            return NewtonResult(x, res, NewtonStatus.CONVERGED, it, J + np.eye(3), "converged")
        if it == max_iter or (it >= give_up[0] and res > give_up[1]):
            break
        if known and not is_distinct(sec, x, known, known_tol):
            return NewtonResult(x, res, NewtonStatus.JOINED_KNOWN, it, None, "joined a known gait")
        try:
            dx = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return NewtonResult(
                x, res, NewtonStatus.SINGULAR, it, None, "singular Jacobian (a multiplier is 1)"
            )
        if not np.all(np.isfinite(dx)):
            return NewtonResult(
                x, res, NewtonStatus.SINGULAR, it, None, "singular Jacobian (a multiplier is 1)"
            )
        lam = min(1.0, max_step / max(float(np.max(np.abs(dx / sec.scale))), 1e-300))
        for _ in range(8):
            trial = _merit(sec, x + lam * dx, rtol, t_max, roots)
            if trial <= 2.0 * merit:
                break
            lam *= 0.5
        else:
            return NewtonResult(
                x,
                res,
                NewtonStatus.DIVERGED,
                it,
                None,
                "Newton diverged (no step reduces the residual)",
            )
        x = x + lam * dx
    return NewtonResult(
        x,
        res,
        NewtonStatus.NOT_CONVERGED,
        it,
        None,
        f"Newton did not converge in {it} iterations (residual {res:.3g})",
    )


def floquet(jacobian: ArrayLike) -> NDArray[np.complex128]:
    """Floquet multipliers (eigenvalues of ∂P/∂x), largest modulus first.

    Parameters
    ----------
    jacobian : array_like, shape (3, 3) or (n, 3, 3)
        Jacobian ``∂P/∂x`` of the return map at a fixed point (section coordinates), or a
        stack of them.

    Returns
    -------
    numpy.ndarray of complex, shape (3,) or (n, 3)
        The eigenvalues (of each Jacobian), sorted by decreasing modulus (stable sort).
    """
    lam = np.linalg.eigvals(np.asarray(jacobian, dtype=float)).astype(complex)
    order = np.argsort(-np.abs(lam), axis=-1, kind="stable")
    out: NDArray[np.complex128] = np.take_along_axis(lam, order, axis=-1)
    return out
