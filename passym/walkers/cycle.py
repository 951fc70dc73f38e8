"""Limit cycles (gaits) of a walker: Poincaré return map, Newton, Floquet multipliers, and a
search that needs no hand-given guess.

Notes
-----
**Section and coordinates.** The Poincaré section is the post-impact state, just after a
heel strike. Both feet are then on the slope, so the swing leg's angle follows from the
stance leg's (``L_st cos φ_st = L_sw cos φ_sw``, as in
:func:`passym.walkers.gait.start_state`) and the section has three coordinates ``x = (φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s; walker angles from the
slope normal, see :mod:`passym.walkers.model`).

The return map ``P`` is ``period`` steps, starting on the cycle's first stance leg:

* a symmetric walker (identical legs): one step is a return, since the next stance chain is
  the same chain with the legs' roles swapped; ``period = 1`` by default (``period = 2``
  looks for period-doubled gaits);
* an asymmetric walker: a stride (left step, then right step) is the shortest return;
  ``period = 2`` by default and it must be even.

A gait is a fixed point ``P(x*) = x*``, found by Newton's method on ``F(x) = P(x) − x`` with
a central-difference Jacobian (step 1e-6 rad, 1e-6·√(g/L) rad/s) to ``max|F| ≤ 1e-11``,
integrating at ``rtol = 1e-12``. Its Floquet multipliers are the eigenvalues of ``∂P/∂x`` at
``x*``; the gait is stable when all ``|λ| < 1``.

**Search** (:func:`find_cycles`):

1. evaluate ``P`` on a coarse 3-D grid of post-impact states with the compiled batch kernel
   (:mod:`passym.walkers.batch`); starts that fall are dropped;
2. keep the grid's local minima of the scaled residual ``|P(x) − x|`` (rates scaled by
   ``√(g/L)``), the best few overall, and the end states of walks iterated from the best
   ones (a stable gait attracts them);
3. run Newton from these candidates (best first) and keep distinct converged fixed points;
4. run Newton again from the same candidates on the *deflated* residual
   ``F(x) · Π_j (1 + 1/|x − x_j|²)`` (Farrell, Birkisson & Funke 2015), which pushes Newton
   away from the fixed points already found — this finds gaits lying close to another one,
   like the simplest walking model's unstable short-period gait next to its stable one.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import gait
from .batch import Packed, pack_walkers, run_batch
from .gait import Step
from .model import LEFT, Walker, other

__all__ = [
    "NEWTON_TOL",
    "Cycle",
    "CycleSearch",
    "Section",
    "find_cycles",
    "floquet",
    "newton",
    "return_map",
]

NEWTON_TOL = 1e-11  #: max |P(x) − x| of a converged fixed point (rad, rad/s)
CYCLE_RTOL = 1e-12  #: integration tolerance of the return map used by Newton
FD_STEP = 1e-6  #: central-difference step (rad; times √(g/L) for rates)


# =========================================================================================
# the section
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Section:
    """Post-impact section of ``walker`` for a return map of ``period`` steps from ``stance``.

    ``scale`` = (1, ω, ω) with ω = √(g/L) (L: mean leg length) makes the three coordinates
    comparable (rad, and rad per natural time unit).

    Attributes
    ----------
    walker : Walker
        The walker.
    period : int
        Steps of the return map (even for an asymmetric walker).
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the map's first step.
    packed : passym.walkers.batch.Packed
        The walker packed for the batch kernel.
    scale : numpy.ndarray, shape (3,)
        ``(1, ω, ω)`` with ω = √(g/L) (1/s).
    """

    walker: Walker
    period: int
    stance: str
    packed: Packed
    scale: NDArray[np.float64]

    def to_state(self, x: ArrayLike, stance: str | None = None) -> NDArray[np.float64]:
        """(M, 3) section points -> (M, 4) chain states ``[θ1, θ2, θ̇1, θ̇2]`` of ``stance``
        (NaN rows where the swing leg cannot reach the slope).

        Parameters
        ----------
        x : array_like, shape (M, 3) or (3,)
            Section points ``(φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s).
        stance : str, optional
            Stance leg of the chain; the section's :attr:`stance` by default.

        Returns
        -------
        numpy.ndarray, shape (M, 4)
            Chain states (rad, rad/s), the swing foot on the slope behind the stance foot.
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        side = stance or self.stance
        w = self.walker
        L_st, L_sw = w.leg(side).length, w.leg(other(side)).length
        ratio = L_st * np.cos(x[:, 0]) / L_sw
        with np.errstate(invalid="ignore"):
            phi_sw = np.where(np.abs(ratio) <= 1.0, -np.arccos(np.clip(ratio, -1, 1)), np.nan)
        return np.column_stack((x[:, 0] + math.pi - w.slope, phi_sw - w.slope, x[:, 1], x[:, 2]))

    def to_x(self, y: ArrayLike) -> NDArray[np.float64]:
        """(M, 4) chain states -> (M, 3) section points.

        Parameters
        ----------
        y : array_like, shape (M, 4) or (4,)
            Chain states ``[θ1, θ2, θ̇1, θ̇2]`` (rad, rad/s).

        Returns
        -------
        numpy.ndarray, shape (M, 3)
            Section points ``(φ_st, φ̇_st, φ̇_sw)``, ``φ_st`` wrapped to [−π, π) (rad, rad/s).
        """
        y = np.atleast_2d(np.asarray(y, dtype=float))
        phi = np.mod(y[:, 0] - math.pi + self.walker.slope + math.pi, 2 * math.pi) - math.pi
        return np.column_stack((phi, y[:, 2], y[:, 3]))


def section(walker: Walker, period: int | None = None, stance: str = LEFT) -> Section:
    """The :class:`Section` of ``walker`` (default period: 1 symmetric, 2 asymmetric).

    Parameters
    ----------
    walker : Walker
        The walker.
    period : int, optional
        Steps of the return map; 1 for a symmetric walker and 2 otherwise by default.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the map's first step.

    Returns
    -------
    Section
        The section, with the walker packed for the batch kernel and ω = √(g/L) from the
        mean leg length.

    Raises
    ------
    ValueError
        If ``period`` is below 1, or odd for an asymmetric walker.
    """
    if period is None:
        period = 1 if walker.is_symmetric else 2
    period = int(period)
    if period < 1:
        raise ValueError(f"period must be at least 1, got {period}")
    if not walker.is_symmetric and period % 2:
        raise ValueError(
            f"an asymmetric walker returns to its section only after a stride: "
            f"period must be even, got {period}"
        )
    L = 0.5 * (walker.left.length + walker.right.length)
    om = math.sqrt(walker.gravity / L)
    return Section(walker, period, stance, pack_walkers(walker), np.array([1.0, om, om]))


def return_map(
    sec: Section,
    x: ArrayLike,
    *,
    rtol: float = CYCLE_RTOL,
    periods: int = 1,
    t_max: float | None = None,
    min_length: float = 0.0,
) -> NDArray[np.float64]:
    """``P^periods`` at the (M, 3) points ``x``; rows that fall, start off the section, or
    take a step shorter than ``min_length`` (m) are NaN.

    Parameters
    ----------
    sec : Section
        The Poincaré section (walker, period, first stance leg).
    x : array_like, shape (M, 3) or (3,)
        Section points ``(φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s).
    rtol : float
        Relative tolerance of the batch integrator.
    periods : int
        Number of applications of ``P`` (``sec.period · periods`` steps in all).
    t_max : float, optional
        Longest step before it counts as a fall (s); 20 natural time units √(L/g) by
        default.
    min_length : float
        Shortest acceptable step (m).

    Returns
    -------
    numpy.ndarray, shape (M, 3)
        The section points after ``periods`` returns (rad, rad/s), NaN rows as above.
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    y0 = sec.to_state(x)
    ok = np.all(np.isfinite(y0), axis=1)
    out = np.full_like(x, np.nan)
    if not ok.any():
        return out
    k = sec.period * periods
    r = run_batch(
        sec.packed, y0[ok], stance=sec.stance, steps=k, rtol=rtol, t_max=_t_max(sec, t_max)
    )
    done = r.n_done == k
    if min_length > 0:
        with np.errstate(invalid="ignore"):
            done &= np.all(r.length >= min_length, axis=1)
    out_ok = np.full((int(ok.sum()), 3), np.nan)
    out_ok[done] = sec.to_x(r.y_next[done, k - 1])
    out[ok] = out_ok
    return out


def _t_max(sec: Section, t_max: float | None) -> float:
    """Default step time limit: 20 natural time units √(L/g) (the classic gait: 6.4 s)."""
    return float(t_max) if t_max is not None else 20.0 / float(sec.scale[1])


# =========================================================================================
# Newton
# =========================================================================================
@dataclass(frozen=True, eq=False)
class NewtonResult:
    """Outcome of :func:`newton`.

    Attributes
    ----------
    x : numpy.ndarray, shape (3,)
        Last iterate, section coordinates ``(φ_st, φ̇_st, φ̇_sw)`` (rad, rad/s).
    residual : float
        Undeflated ``max|P(x) − x|`` at ``x`` (rad, rad/s); NaN if the walker fell there.
    converged : bool
        Whether ``residual <= tol``.
    iterations : int
        Newton iterations done.
    jacobian : numpy.ndarray, shape (3, 3) or None
        ``∂P/∂x`` at the fixed point when converged; None otherwise.
    message : str
        ``"converged"``, or why Newton stopped.
    """

    x: NDArray[np.float64]
    residual: float
    converged: bool
    iterations: int
    jacobian: NDArray[np.float64] | None
    message: str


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
                False,
                it,
                None,
                "the walker falls next to the iterate (Newton left the gait's neighbourhood)",
            )
        merit = float(np.max(np.abs(F)))
        res = merit / _deflation(sec, x[None], roots)[0] if roots else merit
        if res <= tol:
            if roots:  # the Jacobian of the plain map at the fixed point
                _, J = _jacobian(sec, x, rtol, t_max)
            return NewtonResult(x, res, True, it, J + np.eye(3), "converged")
        if it == max_iter or (it >= give_up[0] and res > give_up[1]):
            break
        if known and not _distinct(sec, x, list(known), known_tol):
            return NewtonResult(x, res, False, it, None, "joined a known gait")
        try:
            dx = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return NewtonResult(x, res, False, it, None, "singular Jacobian (a multiplier is 1)")
        if not np.all(np.isfinite(dx)):
            return NewtonResult(x, res, False, it, None, "singular Jacobian (a multiplier is 1)")
        lam = min(1.0, max_step / max(float(np.max(np.abs(dx / sec.scale))), 1e-300))
        for _ in range(8):
            trial = _merit(sec, x + lam * dx, rtol, t_max, roots)
            if trial <= 2.0 * merit:
                break
            lam *= 0.5
        else:
            return NewtonResult(
                x, res, False, it, None, "Newton diverged (no step reduces the residual)"
            )
        x = x + lam * dx
    return NewtonResult(
        x, res, False, it, None, f"Newton did not converge in {it} iterations (residual {res:.3g})"
    )


def floquet(jacobian: ArrayLike) -> NDArray[np.complex128]:
    """Floquet multipliers (eigenvalues of ∂P/∂x), largest modulus first.

    Parameters
    ----------
    jacobian : array_like, shape (3, 3)
        Jacobian ``∂P/∂x`` of the return map at a fixed point (section coordinates).

    Returns
    -------
    numpy.ndarray of complex, shape (3,)
        The eigenvalues, sorted by decreasing modulus (stable sort).
    """
    lam = np.linalg.eigvals(np.asarray(jacobian, dtype=float)).astype(complex)
    return lam[np.argsort(-np.abs(lam), kind="stable")]


# =========================================================================================
# cycles
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Cycle:
    """A gait: fixed point of the ``period``-step return map.

    ``state``: post-impact chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the first step (of the
    ``stance`` leg's chain); ``x``: its section coordinates (φ_st, φ̇_st, φ̇_sw);
    ``steps``: the ``period`` steps of the gait (:class:`passym.walkers.gait.Step`);
    ``floquet``: multipliers, largest modulus first; ``jacobian``: ∂P/∂x at ``x``.

    Attributes
    ----------
    period : int
        Steps of the return map whose fixed point this is.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the first step.
    state : numpy.ndarray, shape (4,)
        Post-impact chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the first step (rad, rad/s).
    x : numpy.ndarray, shape (3,)
        Section coordinates ``(φ_st, φ̇_st, φ̇_sw)`` of ``state`` (rad, rad/s).
    steps : list of passym.walkers.gait.Step
        The ``period`` steps of the gait.
    floquet : numpy.ndarray of complex, shape (3,)
        Floquet multipliers, largest modulus first.
    jacobian : numpy.ndarray, shape (3, 3)
        ``∂P/∂x`` at ``x``.
    residual : float
        ``max|P(x) − x|`` of the fixed point (rad, rad/s).
    walker : Walker
        The walker.
    """

    period: int
    stance: str
    state: NDArray[np.float64]
    x: NDArray[np.float64]
    steps: list[Step]
    floquet: NDArray[np.complex128]
    jacobian: NDArray[np.float64]
    residual: float
    walker: Walker = field(repr=False)

    @property
    def stable(self) -> bool:
        """Whether the gait is stable.

        Returns
        -------
        bool
            True when every Floquet multiplier has modulus below 1.
        """
        return bool(np.all(np.abs(self.floquet) < 1.0))

    @property
    def max_multiplier(self) -> float:
        """The largest modulus of the Floquet multipliers.

        Returns
        -------
        float
            ``max |λ|`` (dimensionless; below 1 for a stable gait).
        """
        return float(np.max(np.abs(self.floquet)))

    @property
    def walker_angles(self) -> tuple[float, float, float, float]:
        """(φ_st, φ_sw, φ̇_st, φ̇_sw) of ``state``.

        Returns
        -------
        tuple of (float, float, float, float)
            Leg angles from the slope normal (rad) and their rates (rad/s).
        """
        return gait.walker_angles(self.walker, self.state)

    @property
    def step_lengths(self) -> list[float]:
        """Lengths of the gait's steps.

        Returns
        -------
        list of float
            Step lengths along the slope (m), in order.
        """
        return [s.length for s in self.steps]

    @property
    def step_times(self) -> list[float]:
        """Durations of the gait's steps.

        Returns
        -------
        list of float
            Step times (s), in order.
        """
        return [s.time for s in self.steps]

    @property
    def minimal_period(self) -> int:
        """The smallest number of steps after which the same leg stands on the same state
        (for a symmetric walker a "period-2" search may return a period-1 gait).

        Returns
        -------
        int
            A divisor of ``len(steps)`` (even for an asymmetric walker) at which every
            step's start state repeats to 1e-7.
        """
        n = len(self.steps)
        for d in range(1, n + 1):
            if n % d or (not self.walker.is_symmetric and d % 2):
                continue
            ok = all(
                np.max(np.abs(self.steps[k].y_start - self.steps[(k + d) % n].y_start)) < 1e-7
                for k in range(n)
            )
            if ok:
                return d
        return n


def make_cycle(sec: Section, nr: NewtonResult, *, rtol: float = CYCLE_RTOL) -> Cycle:
    """A :class:`Cycle` from a converged Newton result (walks its steps once more).

    Parameters
    ----------
    sec : Section
        The Poincaré section (walker, period, first stance leg).
    nr : NewtonResult
        A converged result of :func:`newton` on ``sec``.
    rtol : float
        Relative tolerance of the integrator for the steps.

    Returns
    -------
    Cycle
        The gait, with its steps, Floquet multipliers and Jacobian.

    Raises
    ------
    ValueError
        If ``nr`` has no Jacobian (Newton did not converge).
    """
    if nr.jacobian is None:
        raise ValueError(f"make_cycle needs a converged Newton result ({nr.message})")
    y = sec.to_state(nr.x)[0]
    w = gait.walk(
        sec.walker,
        y,
        stance=sec.stance,
        steps=sec.period,
        rtol=rtol,
        t_max=_t_max(sec, None),
        ph=sec.packed.phases[0],
    )
    return Cycle(
        sec.period,
        sec.stance,
        y,
        nr.x.copy(),
        list(w.steps),
        floquet(nr.jacobian),
        nr.jacobian,
        nr.residual,
        sec.walker,
    )


@dataclass(frozen=True, eq=False)
class CycleSearch:
    """Result of :func:`find_cycles`: ``cycles`` (stable ones first, then by step length)
    and a ``message`` saying what was found, or why nothing was.

    Attributes
    ----------
    walker : Walker
        The walker searched.
    period : int
        Steps of the return map searched.
    cycles : list of Cycle
        Distinct gaits of minimal period ``period``: stable ones first, then by decreasing
        mean step length.
    message : str
        What was found, or why nothing was.
    n_grid : int
        Points of the search grid.
    n_walking : int
        Grid starts that walked ``period`` steps.
    n_newton : int
        Newton runs started.
    """

    walker: Walker
    period: int
    cycles: list[Cycle]
    message: str
    n_grid: int = 0
    n_walking: int = 0
    n_newton: int = 0

    @property
    def stable(self) -> list[Cycle]:
        """The stable gaits.

        Returns
        -------
        list of Cycle
            The :attr:`cycles` that are stable, in order.
        """
        return [c for c in self.cycles if c.stable]


def _grid(sec: Section, n: tuple[int, int, int]) -> NDArray[np.float64]:
    """Coarse grid of section points: φ_st 0.03..0.7 rad, φ̇_st −1.6ω..−0.02ω,
    φ̇_sw −1.6ω..+0.6ω (ω = √(g/L))."""
    om = float(sec.scale[1])
    a = np.linspace(0.03, 0.7, n[0])
    b = np.linspace(-1.6, -0.02, n[1]) * om
    c = np.linspace(-1.6, 0.6, n[2]) * om
    A, B, C = np.meshgrid(a, b, c, indexing="ij")
    return np.column_stack((A.ravel(), B.ravel(), C.ravel()))


def _local_minima(res: NDArray[np.float64], shape: tuple[int, int, int]) -> NDArray[np.intp]:
    """Flat indices of grid points whose residual is below all finite 6-neighbours'."""
    R = res.reshape(shape)
    good = np.isfinite(R)
    is_min = good.copy()
    for ax in range(3):
        for s in (1, -1):
            nb = np.roll(R, s, axis=ax)
            edge: list[slice | int] = [slice(None)] * 3
            edge[ax] = 0 if s == 1 else -1
            nb[tuple(edge)] = np.inf
            nb = np.where(np.isfinite(nb), nb, np.inf)
            is_min &= R <= nb
    idx = np.flatnonzero(is_min.ravel())
    return idx[np.argsort(res[idx])]


def _orbit_points(sec: Section, c: Cycle) -> NDArray[np.float64]:
    """Section points of the cycle's orbit that are fixed points of the same map: every
    step's start for a symmetric walker (legs interchangeable), every stride's start
    otherwise (the search always starts on the same leg)."""
    hop = 1 if sec.walker.is_symmetric else 2
    ys = [c.steps[k].y_start for k in range(0, len(c.steps), hop)]
    return sec.to_x(np.array(ys))


def _new_orbit(
    sec: Section,
    x: NDArray[np.float64],
    orbits: Iterable[NDArray[np.float64]],
    tol: float = 1e-6,
) -> bool:
    return all(_distinct(sec, x, list(orb), tol) for orb in orbits)


def _distinct(
    sec: Section, x: NDArray[np.float64], found: list[NDArray[np.float64]], tol: float = 1e-6
) -> bool:
    return all(np.max(np.abs((x - f) / sec.scale)) > tol for f in found)


def find_cycles(
    walker: Walker,
    *,
    period: int | None = None,
    max_cycles: int = 4,
    grid: tuple[int, int, int] = (14, 14, 12),
    n_candidates: int = 8,
    iterate_steps: int = 40,
    deflation: bool = True,
    n_deflated: int = 4,
    min_step: float = 0.01,
    stance: str = LEFT,
) -> CycleSearch:
    """Find up to ``max_cycles`` gaits of ``walker`` from scratch (see the module docstring).

    Parameters
    ----------
    walker : Walker
        The walker.
    period : int, optional
        Steps of the return map (see :func:`section`; 1 symmetric, 2 asymmetric by default).
    max_cycles : int
        Most gaits to find.
    grid : tuple of (int, int, int)
        Points along (φ_st, φ̇_st, φ̇_sw) of the coarse search grid.
    n_candidates : int
        Newton starts from the residual landscape (local minima, and the best points).
    iterate_steps : int
        Return-map iterations from the best grid points (stable gaits attract them); 0
        skips them.
    deflation : bool
        Also run deflated Newton from the best ``n_deflated`` candidates.
    n_deflated : int
        Candidates for deflated Newton.
    min_step : float
        Shortest step of a gait, in leg lengths (a guard against degenerate feet-together
        "steps"; the heel-strike rule of :mod:`passym.walkers.gait` already asks for the
        swing foot 1 % of its leg past the stance foot).
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the gait's first step.

    Returns
    -------
    CycleSearch
        The gaits found (stable first, then by step length) and a message.
    """
    sec = section(walker, period, stance)
    min_len = min_step * min(walker.left.length, walker.right.length)
    X = _grid(sec, grid)
    PX = return_map(sec, X, rtol=1e-9, min_length=min_len)
    res = np.max(np.abs((PX - X) / sec.scale), axis=1)
    res = np.where(np.isfinite(res), res, np.inf)
    walking = np.isfinite(res)
    n_walk = int(walking.sum())
    if n_walk == 0:
        return CycleSearch(
            walker,
            sec.period,
            [],
            f"no gait: every one of the {X.shape[0]} "
            f"starts on the search grid falls within {sec.period} step(s)",
            X.shape[0],
            0,
            0,
        )
    # candidates: local minima, then the best overall, then attractors of iteration
    order = np.argsort(res)
    cand: list[np.ndarray] = []
    for i in list(_local_minima(res, grid)[:n_candidates]) + list(order[:n_candidates]):
        if _distinct(sec, X[i], cand, 1e-12):
            cand.append(X[i])
    top = X[order[: 4 * n_candidates]]
    if iterate_steps > 0:
        it = return_map(sec, top, rtol=1e-9, periods=iterate_steps, min_length=min_len)
        for xe in it[np.all(np.isfinite(it), axis=1)]:
            if _distinct(sec, xe, cand, 1e-3):
                cand.insert(0, xe)
    found: list[NewtonResult] = []
    cycles: list[Cycle] = []
    shorter: list[Cycle] = []  # fixed points of P whose minimal period divides the period
    orbits: list[np.ndarray] = []
    messages: list[str] = []
    n_newton = 0

    def _try_from(x0: NDArray[np.float64], deflate: Sequence[NDArray[np.float64]]) -> None:
        nonlocal n_newton
        n_newton += 1
        nr = newton(
            sec,
            x0,
            deflate=deflate,
            known=[o for orb in orbits for o in orb],
            max_iter=25 if deflate else 40,
        )
        if nr.converged and _new_orbit(sec, nr.x, orbits):
            if not np.all(np.isfinite(return_map(sec, nr.x[None], min_length=min_len))):
                messages.append("Newton converged on a degenerate zero-length step")
                return
            c = make_cycle(sec, nr)
            orbits.append(_orbit_points(sec, c))
            if c.minimal_period < sec.period:
                shorter.append(c)
                return
            found.append(nr)
            cycles.append(c)
        elif not nr.converged and nr.message != "joined a known gait":
            messages.append(nr.message)

    for x0 in cand:
        if len(found) >= max_cycles:
            break
        _try_from(x0, ())
    if deflation:
        for x0 in cand[:n_deflated]:
            if len(found) >= max_cycles or not orbits:
                break
            _try_from(x0, [o for orb in orbits for o in orb])
    cycles.sort(key=lambda c: (not c.stable, -float(np.mean(c.step_lengths))))
    if cycles:
        ns = sum(c.stable for c in cycles)
        msg = (
            f"found {len(cycles)} gait(s) of period {sec.period} ({ns} stable, "
            f"{len(cycles) - ns} unstable)"
        )
    elif shorter:
        msg = (
            f"no gait of minimal period {sec.period}: the {len(shorter)} fixed point(s) "
            f"found repeat after {sorted({c.minimal_period for c in shorter})} step(s)"
        )
    else:
        why = max(set(messages), key=messages.count) if messages else "no candidate"
        msg = (
            f"no gait found: {n_walk} of {X.shape[0]} grid starts walk {sec.period} "
            f"step(s), but Newton from {n_newton} candidates failed (mostly: {why})"
        )
    return CycleSearch(walker, sec.period, cycles, msg, X.shape[0], n_walk, n_newton)
