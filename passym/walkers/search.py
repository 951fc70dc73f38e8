"""Brute-force (and smarter) search for physically different walkers that walk like a base
walker (thesis §3.2.2-3.2.3, Table 3.5), restartable, in chunks, on any number of workers.

What one candidate costs and yields
-----------------------------------
A candidate is the BASE walker with the free parameters of a SPACE file
(:mod:`passym.walkers.space`) set to one point. :func:`evaluate_chunk` evaluates a chunk of
candidates at once with the compiled batch kernel (:mod:`passym.walkers.batch`):

1. **KMC residual**: :func:`passym.walkers.compare.compare_walkers` against BASE (largest
   relative difference of the two stance chains' coefficients after the best common scale,
   and of the slope): ``kmc_residual`` and its ``kmc_worst`` coefficient.
2. **Ten steps** from BASE's gait (its post-impact state, the swing leg put on the slope for
   the candidate's leg lengths; where a shorter right leg cannot reach the slope, the stance
   angle raised to 0.02 rad beyond the least that can), at rtol 1e-10: the thesis's
   comparison "after ten steps". Mean step length/time per side (``walk_*``), ``walk_fell``.
3. **Limit cycle** (stride = left-stance step then right-stance step): Newton-Broyden on the
   stride map ``P(x) = x`` of the post-impact section (see :mod:`passym.walkers.cycle`),
   vectorised over the chunk, starting from BASE's gait; when that fails and the ten steps
   did not fall, once more from the state the walk reached. Forward-difference Jacobians
   (step 1e-6, scaled) at the start, after slow steps and at the fixed point, Broyden
   updates in between; steps capped at 0.2 (scaled) and halved while the residual grows
   (more than 2× with a fresh Jacobian); converged at ``max|P(x) − x| <= 1e-10`` (scaled),
   integrating at rtol 1e-12. **Floquet multipliers** are the eigenvalues of ∂P/∂x there;
   the gait is ``stable`` when all ``|λ| < 1``. Steps are limited to 4 of BASE's step times.
4. **Gait distance** from BASE's gait (found the same way from BASE itself, so identical
   walkers give exactly 0): the step length and step time of each side as eq. 3.29 relative
   differences ``(base − cand)/(0.5 (base + cand))`` (``d_length_left`` …; the ten steps'
   are ``walk_d_length_left`` …, Table 3.5's numbers), and the RMS of the
   walker angles φ_st, φ_sw over the stride, each step sampled at 41 points of its own
   duration (``angle_rms``, rad; ``angle_rms_rel`` = that over BASE's peak-to-peak stance
   angle). ``gait_distance`` is the largest of |d_length_*|, |d_time_*| and ``angle_rms_rel``.
   The candidate's own left/right asymmetry (eq. 3.29) of the cycle is ``asym_length``,
   ``asym_time``; a *left* step ends with the left foot landing.

``status``: ``ok`` (a gait found), ``fell`` (no gait and the ten steps fall), ``no cycle``
(no gait found although it walks ten steps), ``invalid`` (the parameters make no walker, e.g.
a mass beyond the end of its leg). ``fitness`` is the weighted sum of the SPACE file's
objectives (``kmc``, ``gait``, ``asymmetry``, ``multiplier``; a missing gait counts as 1)
plus 0 for a stable gait, 1 unstable, 10 no cycle, 100 fell, 1000 invalid. A **match** is a
stable ``ok`` candidate whose thresholded objectives are within the SPACE file's thresholds
(default 6 % each, the thesis's threshold).

Candidates, chunks, determinism
-------------------------------
Candidate ``i`` of a run is a pure function of (method, seed, i): ``grid`` (mixed radix over
``grid_levels`` values per parameter, first parameter slowest), ``random`` (uniform, from
``numpy.random.default_rng([seed, i])``), ``sobol`` (``scipy.stats.qmc.Sobol`` scrambled with
the seed, point ``i`` of the sequence). ``cmaes`` (:func:`cma_optimizer`, the ``cmaes`` library's
CMA-ES seeded with the seed) draws generation ``g`` from a state that is a pure function of
the earlier generations' records, so it is replayed exactly on resume (and checked against
the stored chunks). Chunk ``k`` holds a fixed index range (for
``cmaes`` a piece of one generation), is computed by a pure function and written by the
driver as ``chunks/chunk_00000k.parquet`` atomically (temporary file + rename): a run killed
at any moment loses at most the chunks in flight; ``resume`` reads the finished chunks
(checked: readable, this run's id, the expected indices) and computes only the missing
ones. Every kernel call is serial and per-candidate independent, so the dataset does not
depend on the number of workers or on how the chunks were scheduled.

Files of ``OUT/``: ``search.json`` (the run: base, space, settings, id), ``chunks/``,
``candidates.parquet`` (all rows by index, written when the run completes) and
``summary.json`` (counts, best candidate, throughput of the last session).
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
import time
import warnings
from collections.abc import Callable, Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from numpy.typing import NDArray

from ..chains.simulate import chain_rhs
from ..core.errors import InputError
from ..core.files import write_atomic
from ..numerics import solve_dense
from . import cycle as cyc
from .batch import BatchResult, Packed, pack_walkers, run_batch
from .compare import compare_walkers
from .gait import RTOL
from .io import walker_to_dict
from .model import LEFT, RIGHT, Walker
from .space import METHODS, Space, build_walker, space_from_dict, walker_parts

__all__ = [
    "cma_optimizer",
    "BatchCycles",
    "Chunk",
    "Reference",
    "SearchConfig",
    "SerialRunner",
    "batch_cycles",
    "evaluate_chunk",
    "evaluate_points",
    "load_results",
    "matches",
    "reference_gait",
    "resolve_config",
    "run_search",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
FORMAT = "passym.walker-search/1"
NEWTON_TOL = 1e-10  #: converged stride fixed point: max |P(x) − x| (scaled)
NEWTON_RTOL = cyc.CYCLE_RTOL  #: integration tolerance of Newton's stride map
NEWTON_MAX_ITER = 30
WALK_STEPS = 10  #: the thesis's ten steps
SAMPLES = 41  #: samples per step of the joint-angle comparison
STEP_TIME_LIMIT = 4.0  #: candidates' step-time limit, in BASE's step times
PENALTY = {"stable": 0.0, "unstable": 1.0, "no cycle": 10.0, "fell": 100.0, "invalid": 1000.0}
STATUSES = ("ok", "fell", "no cycle", "invalid")
DEFAULTS = {"method": "sobol", "budget": 256, "chunk_size": 64, "seed": 0, "sigma": 0.3}


# =========================================================================================
# settings and the chunk plan
# =========================================================================================
@dataclass(frozen=True)
class SearchConfig:
    """Settings of a run (``budget`` is the number of candidates actually planned).

    Attributes
    ----------
    method : str
        Candidate generator: ``"grid"``, ``"random"``, ``"sobol"`` or ``"cmaes"``.
    budget : int
        Number of candidates planned (for CMA-ES a whole number of generations).
    chunk_size : int
        Candidates per chunk (task and chunk file).
    seed : int
        Seed of the candidates (random, Sobol scrambling, CMA-ES draws).
    grid_levels : tuple of int
        Grid: values per parameter (one entry per free parameter); empty otherwise.
    population : int
        CMA-ES: λ, the candidates per generation; 0 otherwise.
    sigma : float
        CMA-ES: the first step size, as a fraction of each parameter's range.
    """

    method: str
    budget: int
    chunk_size: int
    seed: int
    grid_levels: tuple[int, ...] = ()
    population: int = 0
    sigma: float = 0.3

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the settings.

        Returns
        -------
        dict
            The fields by name (``grid_levels`` as a list).
        """
        d = asdict(self)
        d["grid_levels"] = list(self.grid_levels)
        return d


@dataclass(frozen=True)
class Chunk:
    """Chunk ``id``: candidate indices ``start .. stop-1`` (CMA-ES: of ``generation``).

    Attributes
    ----------
    id : int
        Chunk number (0-based; names the chunk file).
    start : int
        First candidate index.
    stop : int
        One past the last candidate index.
    generation : int
        CMA-ES generation the chunk belongs to; −1 for the other methods.
    """

    id: int
    start: int
    stop: int
    generation: int = -1

    @property
    def indices(self) -> IntArray:
        """The chunk's candidate indices.

        Returns
        -------
        numpy.ndarray of int64, shape (size,)
            ``start, start + 1, ..., stop − 1``.
        """
        return np.arange(self.start, self.stop, dtype=np.int64)

    @property
    def size(self) -> int:
        """Number of candidates in the chunk.

        Returns
        -------
        int
            ``stop − start``.
        """
        return self.stop - self.start


def default_population(d: int) -> int:
    """CMA-ES default λ = 4 + ⌊3 ln d⌋ (Hansen 2016).

    Parameters
    ----------
    d : int
        Number of free parameters (values below 1 count as 1).

    Returns
    -------
    int
        The population size λ.
    """
    return 4 + math.floor(3 * math.log(max(d, 1)))


def resolve_config(
    space: Space,
    *,
    method: str | None = None,
    budget: int | None = None,
    chunk_size: int | None = None,
    seed: int | None = None,
) -> SearchConfig:
    """Options given > the SPACE file's ``[search]`` > defaults; the grid's size and CMA-ES's
    generations decide the effective budget.

    Parameters
    ----------
    space : Space
        The search space (its ``[search]`` table gives defaults; its dimension sizes the
        grid and the CMA-ES population).
    method : str or None
        ``"grid"``, ``"random"``, ``"sobol"`` or ``"cmaes"``; None: the space's, else sobol.
    budget : int or None
        Candidates wanted; None: the space's, else 256. A grid takes the largest full grid
        within it (or all ``grid_levels``^d points, at most ``budget``); CMA-ES rounds it
        down to whole generations (at least one).
    chunk_size : int or None
        Candidates per chunk; None: the space's, else 64.
    seed : int or None
        Seed of the candidates; None: the space's, else 0.

    Returns
    -------
    SearchConfig
        The settings of the run.

    Raises
    ------
    passym.core.errors.InputError
        If the method is unknown, or the budget, chunk size, seed or population is out of
        range.
    """
    s = space.search

    def pick(name: str, given: Any) -> Any:
        """The option ``name``: as ``given``, else the space's, else the default.

        Parameters
        ----------
        name : str
            Option name (a key of ``[search]`` and of ``DEFAULTS``).
        given : object
            The value given to :func:`resolve_config`, or None.

        Returns
        -------
        object
            The value to use (None if there is none).
        """
        return given if given is not None else s.get(name, DEFAULTS.get(name))

    method = pick("method", method)
    if method not in METHODS:
        raise InputError("--method", "", f"unknown method {method!r} (use {', '.join(METHODS)})")
    chunk_size, seed = int(pick("chunk_size", chunk_size)), int(pick("seed", seed))
    if chunk_size < 1:
        raise InputError("--chunk-size", "", f"must be a positive whole number, got {chunk_size}")
    if seed < 0:
        raise InputError("--seed", "", f"must be a non-negative whole number, got {seed}")
    d = space.dim
    levels: tuple[int, ...] = ()
    population = 0
    if method == "grid":
        if "grid_levels" in s:
            levels = (int(s["grid_levels"]),) * d
            size = int(np.prod(levels))
            budget = size if budget is None else min(int(budget), size)
        else:
            b = int(pick("budget", budget))
            n = max(2, math.floor(b ** (1.0 / d) + 1e-9))
            levels = (n,) * d
            budget = min(b, n**d)
    else:
        budget = int(pick("budget", budget))
        if method == "cmaes":
            population = int(s.get("population", default_population(d)))
            if population < 2:
                raise InputError(space.source, "search.population", "CMA-ES needs at least 2")
            budget = max(1, budget // population) * population
    if budget < 1:
        raise InputError("--budget", "", f"must be a positive whole number, got {budget}")
    return SearchConfig(
        method,
        int(budget),
        chunk_size,
        seed,
        levels,
        population,
        float(s.get("sigma", DEFAULTS["sigma"])),
    )


def plan(cfg: SearchConfig) -> list[Chunk]:
    """The run's chunks, in id order.

    Parameters
    ----------
    cfg : SearchConfig
        The run's settings.

    Returns
    -------
    list of Chunk
        Consecutive index ranges of at most ``chunk_size`` candidates covering
        ``0 .. budget − 1``; for CMA-ES each generation is split on its own.
    """
    out: list[Chunk] = []
    if cfg.method == "cmaes":
        lam = cfg.population
        for g in range(cfg.budget // lam):
            for a in range(g * lam, (g + 1) * lam, cfg.chunk_size):
                out.append(Chunk(len(out), a, min(a + cfg.chunk_size, (g + 1) * lam), g))
        return out
    for k, a in enumerate(range(0, cfg.budget, cfg.chunk_size)):
        out.append(Chunk(k, a, min(a + cfg.chunk_size, cfg.budget)))
    return out


# =========================================================================================
# candidates
# =========================================================================================
def candidate_unit(
    method: str,
    d: int,
    seed: int,
    indices: Iterable[int] | NDArray[np.integer[Any]],
    grid_levels: tuple[int, ...] | list[int] = (),
) -> FloatArray:
    """Unit-cube points (n, d) of candidates ``indices`` of a grid/random/sobol run.

    Parameters
    ----------
    method : str
        ``"grid"``, ``"random"`` or ``"sobol"``.
    d : int
        Number of free parameters.
    seed : int
        The run's seed (random and sobol).
    indices : iterable of int or numpy.ndarray of int, shape (n,)
        Candidate indices (non-negative).
    grid_levels : tuple or list of int
        Grid: values per parameter (length d).

    Returns
    -------
    numpy.ndarray, shape (n, d)
        The points of the unit cube (a grid parameter with one level sits at 0.5).

    Raises
    ------
    ValueError
        For ``"cmaes"`` or an unknown method: its candidates are not a function of the
        index alone.
    """
    idx = np.asarray(indices, dtype=np.int64)
    if idx.size == 0:
        return np.zeros((0, d))
    if method == "grid":
        lv = np.asarray(grid_levels, dtype=np.int64)
        multi = np.array(np.unravel_index(idx, tuple(lv))).T  # first parameter slowest
        return np.where(lv > 1, multi / np.maximum(lv - 1, 1), 0.5)
    if method == "random":
        return np.array([np.random.default_rng([seed, int(i)]).random(d) for i in idx])
    if method == "sobol":
        from scipy.stats import qmc

        a, b = int(idx.min()), int(idx.max()) + 1
        eng = qmc.Sobol(d, scramble=True, rng=seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # balance properties need powers of 2: not used
            if a:
                eng.fast_forward(a)
            pts = eng.random(b - a)
        return np.asarray(pts, dtype=float)[idx - a]
    raise ValueError(f"candidates of method {method!r} are not a function of the index alone")


def cma_optimizer(space_dim: int, population: int, sigma: float, seed: int) -> Any:
    """The CMA-ES of the ``cmaes`` method: ``cmaes.CMA`` on the unit cube of the free parameters.

    Parameters
    ----------
    space_dim : int
        Number of free parameters (at least 1).
    population : int
        Population size λ (points per generation), at least 2.
    sigma : float
        First step size σ, in unit-cube coordinates (a fraction of each parameter's range).
    seed : int
        Seed of the optimizer's draws.

    Returns
    -------
    cmaes.CMA
        Mean at the centre of the cube, covariance I, bounds [0, 1] per parameter (points
        outside are redrawn, then clipped). Its ask/tell sequence is a pure function of the
        seed and the fitness values told, so a resumed run replays it exactly.

    Notes
    -----
    `cmaes <https://github.com/CyberAgentAILab/cmaes>`_ (Nomura & Shibata, 2024)
    implements Hansen's (μ/μ_w, λ)-CMA-ES ("The CMA Evolution Strategy: A Tutorial").
    """
    from cmaes import CMA

    bounds = np.tile(np.array([0.0, 1.0]), (space_dim, 1))
    return CMA(
        mean=np.full(space_dim, 0.5),
        sigma=float(sigma),
        bounds=bounds,
        seed=int(seed),
        population_size=int(population),
    )


# =========================================================================================
# batch gaits: section, stride map, vectorised Newton
# =========================================================================================
@dataclass(frozen=True, eq=False)
class _Geometry:
    """Per-walker section data of a packed batch (left stance first)."""

    L_left: np.ndarray
    L_right: np.ndarray
    slope: np.ndarray
    scale: np.ndarray  # (W, 3)

    @classmethod
    def of(cls, walkers: list[Walker]) -> _Geometry:
        Ll = np.array([w.left.length for w in walkers])
        Lr = np.array([w.right.length for w in walkers])
        sl = np.array([w.slope for w in walkers])
        om = np.sqrt(np.array([w.gravity for w in walkers]) / (0.5 * (Ll + Lr)))
        return cls(Ll, Lr, sl, np.column_stack((np.ones_like(om), om, om)))


def _to_state(geo: _Geometry, wi: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Section points (n, 3) of walkers ``wi`` -> left-stance chain states (NaN: no reach)."""
    ratio = geo.L_left[wi] * np.cos(x[:, 0]) / geo.L_right[wi]
    with np.errstate(invalid="ignore"):
        phi_sw = np.where(np.abs(ratio) <= 1.0, -np.arccos(np.clip(ratio, -1, 1)), np.nan)
    g = geo.slope[wi]
    return np.column_stack((x[:, 0] + math.pi - g, phi_sw - g, x[:, 1], x[:, 2]))


def _to_x(geo: _Geometry, wi: np.ndarray, y: np.ndarray) -> np.ndarray:
    phi = np.mod(y[:, 0] + geo.slope[wi], 2 * math.pi) - math.pi
    return np.column_stack((phi, y[:, 2], y[:, 3]))


@dataclass
class _Stride:
    """Central-point data of a stride-map call."""

    Px: np.ndarray  # (n, 3) P(x) (NaN where it falls)
    length: np.ndarray  # (n, 2)
    time: np.ndarray  # (n, 2)
    y_mid: np.ndarray  # (n, 4) state after step 1 (right-stance chain)


def _stride_map(
    pk: Packed,
    geo: _Geometry,
    wi: np.ndarray,
    x: np.ndarray,
    t_max: float,
    rtol: float = NEWTON_RTOL,
) -> _Stride:
    n = x.shape[0]
    out = _Stride(
        np.full((n, 3), np.nan),
        np.full((n, 2), np.nan),
        np.full((n, 2), np.nan),
        np.full((n, 4), np.nan),
    )
    y0 = _to_state(geo, wi, x)
    ok = np.all(np.isfinite(y0), axis=1)
    if not ok.any():
        return out
    r = run_batch(
        pk, y0[ok], stance=0, walker_index=wi[ok], steps=2, t_max=t_max, rtol=rtol, parallel=False
    )
    done = r.n_done == 2
    rows = np.flatnonzero(ok)[done]
    out.Px[rows] = _to_x(geo, wi[rows], r.y_next[done, 1])
    out.length[rows] = r.length[done]
    out.time[rows] = r.time[done]
    out.y_mid[rows] = r.y_next[done, 0]
    return out


@dataclass
class _Newton:
    converged: np.ndarray
    x: np.ndarray
    jac: np.ndarray  # ∂P/∂x at the fixed point
    residual: np.ndarray
    iterations: np.ndarray
    length: np.ndarray
    time: np.ndarray
    y_mid: np.ndarray
    message: list[str]


def _fd_jacobian(
    pk: Packed, geo: _Geometry, act: np.ndarray, x: np.ndarray, G: np.ndarray, t_max: float
) -> np.ndarray:
    """Forward-difference ∂G/∂x (n, 3, 3) of G(x) = P(x) − x at ``x`` (G given): one batch
    call of 3 points per walker (steps 1e-6, scaled); NaN where a neighbour falls."""
    n = act.size
    h = cyc.FD_STEP * geo.scale[act]
    pts = np.repeat(x[:, None, :], 3, axis=1)
    for j in range(3):
        pts[:, j, j] += h[:, j]
    flat = pts.reshape(-1, 3)
    Gp = (_stride_map(pk, geo, np.repeat(act, 3), flat, t_max).Px - flat).reshape(n, 3, 3)
    return np.transpose((Gp - G[:, None, :]) / h[:, :, None], (0, 2, 1))


def _newton(
    pk: Packed,
    geo: _Geometry,
    which: np.ndarray,
    x0: np.ndarray,
    t_max: float,
    res: _Newton | None = None,
) -> _Newton:
    """Stride fixed points of walkers ``which`` from ``x0`` (len(which), 3), all at once.

    Newton-Broyden on G(x) = P(x) − x: the Jacobian is a forward difference at the start,
    then Broyden rank-one updates; it is recomputed by differences when a step fails to
    reduce the residual by 10 %, when the line search fails, and at the fixed point (whose
    ∂P/∂x gives the Floquet multipliers). Steps are capped at 0.2 (scaled) and halved
    (8 times at most) while the residual grows (more than 2× with a fresh Jacobian, at all
    with a Broyden one; a failed search with a Broyden Jacobian is retried with a fresh
    one). Converged at
    max|G| <= ``NEWTON_TOL``; given up after ``NEWTON_MAX_ITER`` iterations, or after 15
    with the residual still above 1e-3. Fills/updates ``res`` (indexed by walker).
    """
    W = geo.slope.size
    if res is None:
        res = _Newton(
            np.zeros(W, bool),
            np.full((W, 3), np.nan),
            np.full((W, 3, 3), np.nan),
            np.full(W, np.nan),
            np.zeros(W, np.int64),
            np.full((W, 2), np.nan),
            np.full((W, 2), np.nan),
            np.full((W, 4), np.nan),
            [""] * W,
        )
    act = np.asarray(which, dtype=np.int64)
    x = np.asarray(x0, dtype=float).copy()
    st = _stride_map(pk, geo, act, x, t_max)
    G = st.Px - x
    B = _fd_jacobian(pk, geo, act, x, G, t_max)
    fresh = np.ones(act.size, bool)
    eye = np.eye(3)
    for it in range(NEWTON_MAX_ITER + 1):
        if act.size == 0:
            break
        finite = np.all(np.isfinite(G), axis=1)
        merit = np.where(finite, np.max(np.abs(np.where(finite[:, None], G, 0.0)), axis=1), np.inf)
        done = finite & (merit <= NEWTON_TOL)
        stale = done & ~fresh
        if stale.any():  # the Jacobian at the fixed point itself
            ks = np.flatnonzero(stale)
            B[ks] = _fd_jacobian(pk, geo, act[ks], x[ks], G[ks], t_max)
            fresh[ks] = True
        for k in np.flatnonzero(done):
            w = int(act[k])
            if not np.all(np.isfinite(B[k])):
                res.message[w] = "the walker falls next to the fixed point"
                continue
            res.converged[w] = True
            res.x[w], res.jac[w], res.residual[w], res.iterations[w] = (
                x[k],
                B[k] + eye,
                merit[k],
                it,
            )
            res.length[w], res.time[w], res.y_mid[w] = st.length[k], st.time[k], st.y_mid[k]
            res.message[w] = "converged"
        for k in np.flatnonzero(~finite):
            res.message[act[k]] = "the walker falls from the iterate (Newton left the gait)"
        give_up = finite & ~done & ((it == NEWTON_MAX_ITER) | ((it >= 15) & (merit > 1e-3)))
        for k in np.flatnonzero(give_up):
            res.message[act[k]] = f"Newton did not converge (residual {merit[k]:.3g})"
            res.residual[act[k]] = merit[k]
        go = np.flatnonzero(finite & ~done & ~give_up)
        # a stale Jacobian that is not finite: recompute it
        bad_b = go[~np.all(np.isfinite(B[go]), axis=(1, 2)) & ~fresh[go]]
        if bad_b.size:
            B[bad_b] = _fd_jacobian(pk, geo, act[bad_b], x[bad_b], G[bad_b], t_max)
            fresh[bad_b] = True
        dx = np.full((go.size, 3), np.nan)
        for i, k in enumerate(go):
            if np.all(np.isfinite(B[k])):
                try:
                    dx[i] = np.linalg.solve(B[k], -G[k])
                except np.linalg.LinAlgError:
                    pass
        sing = ~np.all(np.isfinite(dx), axis=1)
        for i in map(int, np.flatnonzero(sing)):
            res.message[act[go[i]]] = (
                "singular Jacobian (a multiplier is 1)"
                if np.all(np.isfinite(B[go[i]]))
                else "the walker falls next to the iterate"
            )
        go, dx = go[~sing], dx[~sing]
        sc = geo.scale[act[go]]
        lam = np.minimum(1.0, 0.2 / np.maximum(np.max(np.abs(dx / sc), axis=1), 1e-300))
        pending = np.ones(go.size, bool)
        xt = np.full((go.size, 3), np.nan)
        new = _Stride(
            np.full((go.size, 3), np.nan),
            np.full((go.size, 2), np.nan),
            np.full((go.size, 2), np.nan),
            np.full((go.size, 4), np.nan),
        )
        for _ in range(8):
            p = np.flatnonzero(pending)
            if p.size == 0:
                break
            xp = x[go[p]] + lam[p, None] * dx[p]
            sp_ = _stride_map(pk, geo, act[go[p]], xp, t_max)
            Gt = sp_.Px - xp
            tm = np.where(np.all(np.isfinite(Gt), axis=1), np.max(np.abs(Gt), axis=1), np.inf)
            ok = tm <= np.where(fresh[go[p]], 2.0, 1.0) * merit[go[p]]
            q = p[ok]
            xt[q] = xp[ok]
            new.Px[q], new.length[q], new.time[q], new.y_mid[q] = (
                sp_.Px[ok],
                sp_.length[ok],
                sp_.time[ok],
                sp_.y_mid[ok],
            )
            pending[q] = False
            lam[p[~ok]] *= 0.5
        # failed line searches: retry with a fresh Jacobian, or give up if it was fresh
        retry = go[pending & ~fresh[go]]
        for i in map(int, np.flatnonzero(pending & fresh[go])):
            res.message[act[go[i]]] = "Newton diverged (no step reduces the residual)"
        acc = ~pending
        k_acc = go[acc]
        s = xt[acc] - x[k_acc]
        G_new = new.Px[acc] - xt[acc]
        y = G_new - G[k_acc]
        Bs = np.einsum("nij,nj->ni", B[k_acc], s)
        B_new = B[k_acc] + np.einsum("ni,nj->nij", y - Bs, s) / np.sum(s * s, axis=1)[:, None, None]
        slow = np.max(np.abs(G_new), axis=1) > 0.9 * merit[k_acc]
        keep = np.concatenate((k_acc, retry))
        x_next = np.concatenate((xt[acc], x[retry]))
        G_next = np.concatenate((G_new, G[retry]))
        st_next = _Stride(
            np.concatenate((new.Px[acc], st.Px[retry])),
            np.concatenate((new.length[acc], st.length[retry])),
            np.concatenate((new.time[acc], st.time[retry])),
            np.concatenate((new.y_mid[acc], st.y_mid[retry])),
        )
        B_next = np.concatenate((B_new, B[retry]))
        need = np.concatenate((slow, np.ones(retry.size, bool)))
        act, x, G, st, B = act[keep], x_next, G_next, st_next, B_next
        fresh = np.zeros(act.size, bool)
        if need.any():
            ks = np.flatnonzero(need & np.all(np.isfinite(G), axis=1))
            if ks.size:
                B[ks] = _fd_jacobian(pk, geo, act[ks], x[ks], G[ks], t_max)
                fresh[ks] = True
    return res


def _walk(pk: Packed, geo: _Geometry, wi: np.ndarray, x: np.ndarray, t_max: float) -> BatchResult:
    """Ten steps from section points ``x`` (left stance) at rtol 1e-10."""
    y0 = _to_state(geo, wi, x)
    return run_batch(
        pk, y0, stance=0, walker_index=wi, steps=WALK_STEPS, t_max=t_max, rtol=RTOL, parallel=False
    )


def _angles(
    pk: Packed, geo: _Geometry, w: int, x: np.ndarray, y_mid: np.ndarray, times: np.ndarray
) -> np.ndarray:
    """Walker angles (2, SAMPLES, 2) of the stride from fixed point ``x`` of walker ``w``."""
    out = np.empty((2, SAMPLES, 2))
    starts = (_to_state(geo, np.array([w]), x[None])[0], y_mid)
    u = np.linspace(0.0, 1.0, SAMPLES)
    g = geo.slope[w]
    for k in range(2):
        y, _, _, _ = solve_dense(
            chain_rhs,
            0.0,
            starts[k],
            u * times[k],
            pk.P[w, k],
            NEWTON_RTOL,
            NEWTON_RTOL * 1e-2,
            1_000_000,
        )
        out[k, :, 0] = np.mod(y[:, 0] + g, 2 * math.pi) - math.pi
        out[k, :, 1] = np.mod(y[:, 1] + g + math.pi, 2 * math.pi) - math.pi
    return out


# =========================================================================================
# the reference (BASE's gait)
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Reference:
    """BASE's gait as the candidates see it (computed by the same batch code).

    Attributes
    ----------
    x : numpy.ndarray, shape (3,)
        Stride fixed point, left stance: φ_st (rad), φ̇_st, φ̇_sw (rad/s).
    length : dict of str to float
        Landing side to the cycle's step length (m); a ``"left"`` step lands the left foot.
    time : dict of str to float
        Landing side to the cycle's step time (s).
    angles : numpy.ndarray, shape (2, SAMPLES, 2)
        Walker angles φ_st, φ_sw (rad) of each of the stride's two steps, sampled at
        ``SAMPLES`` points of the step's own duration.
    angle_scale : float
        Peak-to-peak stance angle over the stride (rad).
    walk_length : dict of str to float
        Landing side to the mean step length of the ten steps (m).
    walk_time : dict of str to float
        Landing side to the mean step time of the ten steps (s).
    stable : bool
        Whether the stride's Floquet multipliers are all inside the unit circle.
    max_multiplier : float
        Largest stride multiplier modulus.
    t_max : float
        Step-time limit of the candidates (s).
    note : str
        Which gait this is and what the gait search found.
    """

    x: FloatArray  # stride fixed point, left stance (φ_st, φ̇_st, φ̇_sw)
    length: dict[str, float]  # side -> cycle step length (m); a 'left' step lands the left foot
    time: dict[str, float]
    angles: FloatArray  # (2, SAMPLES, 2)
    angle_scale: float  # peak-to-peak stance angle (rad)
    walk_length: dict[str, float]  # side -> mean of the ten steps
    walk_time: dict[str, float]
    stable: bool
    max_multiplier: float
    t_max: float  # step-time limit of the candidates
    note: str

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the reference (without the sampled angles).

        Returns
        -------
        dict
            The fields by name except ``angles`` (``x`` as a list), SI.
        """
        return {
            "x": self.x.tolist(),
            "length": self.length,
            "time": self.time,
            "walk_length": self.walk_length,
            "walk_time": self.walk_time,
            "stable": self.stable,
            "max_multiplier": self.max_multiplier,
            "angle_scale": self.angle_scale,
            "t_max": self.t_max,
            "note": self.note,
        }


_REF_CACHE: dict[str, Reference] = {}


def _key(base: Walker, t_max: float) -> str:
    return json.dumps([walker_parts(base), t_max], sort_keys=True)


def reference_gait(base: Walker, t_max: float | None = None) -> Reference:
    """BASE's gait (stable first, see :func:`passym.walkers.cycle.find_cycles`), re-found by
    this module's stride Newton so that BASE compared with itself gives exactly 0.

    ``t_max`` (default 20 √(L/g)) caps the steps; the candidates' step-time limit is the
    smaller of it and ``STEP_TIME_LIMIT`` (4) of BASE's step times (``Reference.t_max``).

    Parameters
    ----------
    base : Walker
        The BASE walker.
    t_max : float or None
        Step-time limit (s); default 20 √(L/g), L the mean leg length.

    Returns
    -------
    Reference
        BASE's gait (cached per process by BASE and ``t_max``).

    Raises
    ------
    ValueError
        If BASE has no gait, or its gait does not converge as a stride.
    """
    sec = cyc.section(base)
    t_max = float(t_max) if t_max is not None else 20.0 / float(sec.scale[1])
    key = _key(base, t_max)
    if key in _REF_CACHE:
        return _REF_CACHE[key]
    found = cyc.find_cycles(base)
    if not found.cycles:
        raise ValueError(
            f"base walker {base.name or ''}: {found.message}; the search compares "
            "candidates with the base walker's gait".replace("  ", " ")
        )
    c = found.cycles[0]
    t_max = min(t_max, STEP_TIME_LIMIT * max(c.step_times))  # the candidates' limit
    pk = pack_walkers([base])
    geo = _Geometry.of([base])
    wi = np.array([0])
    nr = _newton(pk, geo, wi, c.x[None], t_max)
    if not nr.converged[0]:
        raise ValueError(f"base walker: its gait does not converge as a stride ({nr.message[0]})")
    wk = _walk(pk, geo, wi, nr.x[:1], t_max)
    ang = _angles(pk, geo, 0, nr.x[0], nr.y_mid[0], nr.time[0])
    mult = cyc.floquet(nr.jac[0])
    lengths, times = _per_side(wk.length[0], wk.time[0], int(wk.n_done[0]))
    ref = Reference(
        nr.x[0].copy(),
        {LEFT: float(nr.length[0, 1]), RIGHT: float(nr.length[0, 0])},
        {LEFT: float(nr.time[0, 1]), RIGHT: float(nr.time[0, 0])},
        ang,
        float(np.ptp(ang[:, :, 0])),
        lengths,
        times,
        bool(np.all(np.abs(mult) < 1)),
        float(np.max(np.abs(mult))),
        t_max,
        f"base gait: {'stable' if c.stable else 'unstable'} period-{c.period} gait "
        f"({found.message})",
    )
    _REF_CACHE[key] = ref
    return ref


def _per_side(
    length: np.ndarray, time_: np.ndarray, n: int
) -> tuple[dict[str, float], dict[str, float]]:
    """Mean step length/time per landing side of the first ``n`` steps (left stance first:
    step k lands the right foot when k is even)."""
    out_l: dict[str, float] = {}
    out_t: dict[str, float] = {}
    for side, par in ((RIGHT, 0), (LEFT, 1)):
        ks = [k for k in range(n) if k % 2 == par]
        out_l[side] = float(np.mean(length[ks])) if ks else math.nan
        out_t[side] = float(np.mean(time_[ks])) if ks else math.nan
    return out_l, out_t


def _rel29(a: float, b: float) -> float:
    """Eq. 3.29 between two values: (a − b)/(0.5 (a + b))."""
    s = 0.5 * (a + b)
    return (a - b) / s if s != 0 else math.nan


# =========================================================================================
# evaluation
# =========================================================================================
FLOAT_COLUMNS = (
    "kmc_residual",
    "kmc_scale",
    "max_multiplier",
    "mult_1",
    "mult_2",
    "mult_3",
    "cycle_phi",
    "cycle_rate_st",
    "cycle_rate_sw",
    "cycle_residual",
    "length_left",
    "length_right",
    "time_left",
    "time_right",
    "asym_length",
    "asym_time",
    "d_length_left",
    "d_length_right",
    "d_time_left",
    "d_time_right",
    "angle_rms",
    "angle_rms_rel",
    "gait_distance",
    "walk_length_left",
    "walk_length_right",
    "walk_time_left",
    "walk_time_right",
    "walk_asym_length",
    "walk_asym_time",
    "walk_d_length_left",
    "walk_d_length_right",
    "walk_d_time_left",
    "walk_d_time_right",
    "param_distance",
    "fitness",
)
INT_COLUMNS = ("newton_iterations", "walk_steps")
BOOL_COLUMNS = ("stable", "walk_fell")
STR_COLUMNS = ("status", "message", "kmc_worst")
UNITS = {
    "length": "m",
    "time": "s",
    "angle": "rad",
    "rate": "rad/s",
    "d_*, asym_*, kmc_residual, gait_distance, angle_rms_rel": "fraction",
    "parameters": "SI (kg, m, rad, m/s^2)",
}


def columns(space: Space) -> list[str]:
    """Column order of a chunk's records.

    Parameters
    ----------
    space : Space
        The search space (its parameter paths are columns).

    Returns
    -------
    list of str
        Bookkeeping columns, the parameters, then the string, bool, int and float columns.
    """
    return (
        ["index", "chunk", "generation", "seed", "method"]
        + space.names
        + list(STR_COLUMNS)
        + list(BOOL_COLUMNS)
        + list(INT_COLUMNS)
        + list(FLOAT_COLUMNS)
    )


def objective_values(rec: dict[str, Any]) -> dict[str, float]:
    """The objectives of one record (a missing gait counts as 1).

    Parameters
    ----------
    rec : dict
        One candidate's record (column name to value).

    Returns
    -------
    dict of str to float
        ``kmc``, ``gait``, ``asymmetry`` (fractions; 1 where missing) and ``multiplier``
        (2 where missing).
    """

    def fin(v: Any, dflt: float) -> float:
        """``v`` as a float, or ``dflt`` when it is None or not finite.

        Parameters
        ----------
        v : object
            A record's value (float, None or NaN).
        dflt : float
            The value for a missing one.

        Returns
        -------
        float
            The value.
        """
        return float(v) if v is not None and math.isfinite(v) else dflt

    asym = max(abs(fin(rec.get("asym_length"), 1.0)), abs(fin(rec.get("asym_time"), 1.0)))
    return {
        "kmc": fin(rec.get("kmc_residual"), 1.0),
        "gait": fin(rec.get("gait_distance"), 1.0),
        "asymmetry": asym,
        "multiplier": fin(rec.get("max_multiplier"), 2.0),
    }


def fitness(rec: dict[str, Any], objectives: dict[str, float]) -> float:
    """Weighted objectives plus the status penalty (see the module docstring).

    Parameters
    ----------
    rec : dict
        One candidate's record (needs ``status``, ``stable`` and the objectives' columns).
    objectives : dict of str to float
        Objective name to weight (:attr:`Space.objectives`).

    Returns
    -------
    float
        Σ weight × objective + the ``PENALTY`` of the status.
    """
    ov = objective_values(rec)
    f = sum(w * ov[k] for k, w in objectives.items())
    st = rec["status"]
    pen = PENALTY[("stable" if rec["stable"] else "unstable") if st == "ok" else st]
    return float(f + pen)


def evaluate_points(
    base: Walker,
    space: Space,
    indices: Iterable[int] | NDArray[np.integer[Any]],
    values: npt.ArrayLike,
    *,
    seed: int,
    method: str,
    chunk: int = -1,
    generation: int = -1,
    reference: Reference | None = None,
) -> pd.DataFrame:
    """Evaluate candidates ``indices`` at parameter ``values`` (n, d; SI). Pure: the records
    depend on nothing but the arguments.

    Parameters
    ----------
    base : Walker
        The BASE walker.
    space : Space
        The search space.
    indices : iterable of int or numpy.ndarray of int, shape (n,)
        The candidates' indices (recorded, not used to generate anything).
    values : array_like, shape (n, d)
        The candidates' parameter values (SI), in :attr:`Space.names` order.
    seed : int
        The run's seed (recorded).
    method : str
        The run's method (recorded).
    chunk : int
        Chunk id (recorded; −1 outside a run).
    generation : int
        CMA-ES generation (recorded; −1 otherwise).
    reference : Reference or None
        BASE's gait; None computes it (:func:`reference_gait`).

    Returns
    -------
    pandas.DataFrame
        One row per candidate, columns :func:`columns` (units in ``UNITS``; see the
        module docstring).
    """
    idx = np.asarray(indices, dtype=np.int64)
    vals = np.atleast_2d(np.asarray(values, dtype=float)).reshape(idx.size, space.dim)
    ref = reference if reference is not None else reference_gait(base, space.t_max())
    t_max = ref.t_max
    n = idx.size
    rec: dict[str, list[Any]] = {c: [None] * n for c in columns(space)}
    for i in range(n):
        rec["index"][i], rec["chunk"][i], rec["generation"][i] = int(idx[i]), chunk, generation
        rec["seed"][i], rec["method"][i] = seed, method
        for j, name in enumerate(space.names):
            rec[name][i] = float(vals[i, j])
        for c in FLOAT_COLUMNS:
            rec[c][i] = math.nan
        for c in INT_COLUMNS:
            rec[c][i] = 0
        for c in BOOL_COLUMNS:
            rec[c][i] = False
        rec["message"][i], rec["kmc_worst"][i] = "", ""
    base_vals = space.base_values()
    span = space.upper - space.lower
    walkers: list[Walker] = []
    valid: list[int] = []
    for i in range(n):
        rec["param_distance"][i] = float(np.max(np.abs(vals[i] - base_vals) / span))
        try:
            w = space.walker(vals[i], name=f"candidate {int(idx[i])}")
        except ValueError as exc:
            rec["status"][i], rec["message"][i] = "invalid", str(exc)
            continue
        cmp = compare_walkers(base, w)
        rec["kmc_residual"][i], rec["kmc_worst"][i] = cmp.max_rel_diff, cmp.worst
        rec["kmc_scale"][i] = cmp.scale
        walkers.append(w)
        valid.append(i)
    if walkers:
        _gaits(walkers, valid, ref, t_max, rec)
    for i in range(n):
        r = {k: rec[k][i] for k in rec}
        rec["fitness"][i] = fitness(r, space.objectives)
    df = pd.DataFrame(rec, columns=columns(space))
    for c in ("index", "chunk", "generation", "seed") + INT_COLUMNS:
        df[c] = df[c].astype("int64")
    for c in BOOL_COLUMNS:
        df[c] = df[c].astype(bool)
    for c in FLOAT_COLUMNS + tuple(space.names):
        df[c] = df[c].astype("float64")
    for c in STR_COLUMNS + ("method",):
        df[c] = df[c].astype(object)
    return df


@dataclass(frozen=True, eq=False)
class BatchCycles:
    """Stride gaits of many walkers (:func:`batch_cycles`); per walker ``w``:
    ``converged[w]``, fixed point ``x[w]`` (left stance), ``length[w]``/``time[w]`` =
    (step 1 on the left leg, landing right; step 2 landing left), ``jac[w]`` (∂P/∂x),
    ``message[w]``; ``walk`` is the ten-step walk from the start.

    Attributes
    ----------
    converged : numpy.ndarray of bool, shape (W,)
        Whether a (non-degenerate) stride gait was found.
    x : numpy.ndarray, shape (W, 3)
        Stride fixed point, left stance: φ_st (rad), φ̇_st, φ̇_sw (rad/s).
    length : numpy.ndarray, shape (W, 2)
        Step lengths (m): step 1 (left stance, landing right), step 2 (landing left).
    time : numpy.ndarray, shape (W, 2)
        Step times (s), as ``length``.
    jac : numpy.ndarray, shape (W, 3, 3)
        ∂P/∂x of the stride map at the fixed point.
    residual : numpy.ndarray, shape (W,)
        Final max |P(x) − x| (scaled).
    iterations : numpy.ndarray of int64, shape (W,)
        Newton iterations to convergence.
    y_mid : numpy.ndarray, shape (W, 4)
        Chain state after step 1 (right-stance chain) ``[θ1, θ2, θ̇1, θ̇2]``.
    message : list of str
        Per walker: ``"converged"`` or why not.
    walk : passym.walkers.batch.BatchResult
        The ten-step walk from the start.
    packed : passym.walkers.batch.Packed
        The walkers packed for the batch kernel.
    geometry : _Geometry
        Per-walker section data.
    """

    converged: NDArray[np.bool_]
    x: FloatArray
    length: FloatArray
    time: FloatArray
    jac: FloatArray
    residual: FloatArray
    iterations: IntArray
    y_mid: FloatArray
    message: list[str]
    walk: BatchResult
    packed: Packed = field(repr=False)
    geometry: _Geometry = field(repr=False)

    def floquet(self, w: int) -> NDArray[np.complex128]:
        """Floquet multipliers of walker ``w``'s stride gait.

        Parameters
        ----------
        w : int
            Walker number.

        Returns
        -------
        numpy.ndarray of complex, shape (3,)
            Eigenvalues of ``jac[w]``, largest modulus first (NaN where no gait).
        """
        mult: NDArray[np.complex128] = cyc.floquet(self.jac[w])
        return mult

    def asymmetry(self, w: int) -> tuple[float, float]:
        """Eq. 3.29 (left − right) of the gait's step length and time (NaN: no gait).

        Parameters
        ----------
        w : int
            Walker number.

        Returns
        -------
        tuple of (float, float)
            Step-length and step-time asymmetry (fractions).
        """
        if not self.converged[w]:
            return math.nan, math.nan
        return (
            _rel29(self.length[w, 1], self.length[w, 0]),
            _rel29(self.time[w, 1], self.time[w, 0]),
        )


def batch_cycles(walkers: list[Walker], x0: npt.ArrayLike, t_max: float) -> BatchCycles:
    """Stride gaits of ``walkers`` by the vectorised Newton-Broyden of this module, from
    section point(s) ``x0`` ((3,) or (W, 3), left stance), with a second try from where ten
    steps from ``x0`` lead; a degenerate zero-length step (under 1 % of the leg) is no gait.
    Where the right (swing) leg is shorter and cannot reach the slope at ``x0``'s stance angle,
    the start's stance angle is raised to 0.02 rad beyond the smallest that exists.

    Parameters
    ----------
    walkers : list of Walker
        The walkers (W of them).
    x0 : array_like, shape (3,) or (W, 3)
        Start section point(s), left stance: φ_st (rad), φ̇_st, φ̇_sw (rad/s).
    t_max : float
        Step-time limit (s).

    Returns
    -------
    BatchCycles
        The walkers' stride gaits.
    """
    pk = pack_walkers(walkers)
    geo = _Geometry.of(walkers)
    W = len(walkers)
    wi = np.arange(W)
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (W, 3)).copy()
    # a shorter swing leg cannot reach the slope at a small stance angle: start from the
    # nearest post-impact state that exists (both feet on the slope), 0.02 rad beyond it
    ratio = geo.L_right / geo.L_left
    need = np.where(ratio < 1.0, np.arccos(np.clip(ratio, -1.0, 1.0)) + 0.02, -np.inf)
    x0[:, 0] = np.maximum(x0[:, 0], need)
    wk = _walk(pk, geo, wi, x0, t_max)
    nr = _newton(pk, geo, wi, x0, t_max)
    # second chance: from where the ten steps went (a stable gait attracts them)
    retry = np.flatnonzero(~nr.converged & (wk.n_done == WALK_STEPS))
    if retry.size:
        first = [nr.message[w] for w in retry]
        x2 = _to_x(geo, retry, wk.y_next[retry, WALK_STEPS - 1])
        nr = _newton(pk, geo, retry, x2, t_max, nr)
        for w, m in zip(map(int, retry), first, strict=True):
            if not nr.converged[w]:
                nr.message[w] = f"{m}; from the state after ten steps: {nr.message[w]}"
    min_len = 0.01 * np.minimum(geo.L_left, geo.L_right)
    conv = nr.converged.copy()
    for w in range(W):
        if conv[w] and not np.all(nr.length[w] >= min_len[w]):
            conv[w] = False
            nr.message[w] = "a degenerate zero-length step"
    return BatchCycles(
        conv,
        nr.x,
        nr.length,
        nr.time,
        nr.jac,
        nr.residual,
        nr.iterations,
        nr.y_mid,
        nr.message,
        wk,
        pk,
        geo,
    )


def _gaits(
    walkers: list[Walker], rows: list[int], ref: Reference, t_max: float, rec: dict[str, Any]
) -> None:
    bc = batch_cycles(walkers, ref.x, t_max)
    pk, geo, wk, nr = bc.packed, bc.geometry, bc.walk, bc
    W = len(walkers)
    for w in range(W):
        i = rows[w]
        n_done = int(wk.n_done[w])
        wl, wt = _per_side(wk.length[w], wk.time[w], n_done)
        rec["walk_steps"][i] = n_done
        rec["walk_fell"][i] = bool(wk.fell[w])
        rec["walk_length_left"][i], rec["walk_length_right"][i] = wl[LEFT], wl[RIGHT]
        rec["walk_time_left"][i], rec["walk_time_right"][i] = wt[LEFT], wt[RIGHT]
        rec["walk_asym_length"][i] = _rel29(wl[LEFT], wl[RIGHT])
        rec["walk_asym_time"][i] = _rel29(wt[LEFT], wt[RIGHT])
        for side in (LEFT, RIGHT):
            rec[f"walk_d_length_{side}"][i] = _rel29(ref.walk_length[side], wl[side])
            rec[f"walk_d_time_{side}"][i] = _rel29(ref.walk_time[side], wt[side])
        rec["newton_iterations"][i] = int(nr.iterations[w])
        if not nr.converged[w]:
            why = nr.message[w]
            if wk.fell[w]:
                rec["status"][i] = "fell"
                rec["message"][i] = (
                    f"ten steps from the base gait fall in step {n_done + 1} "
                    f"({wk.fall_reason(w)}); no gait: {why}"
                )
            else:
                rec["status"][i] = "no cycle"
                rec["message"][i] = f"no gait found: {why}"
            continue
        mult = cyc.floquet(nr.jac[w])
        am = np.abs(mult)
        rec["status"][i] = "ok"
        rec["message"][i] = (
            ""
            if not wk.fell[w]
            else (f"gait found, but ten steps from the base gait fall ({wk.fall_reason(w)})")
        )
        rec["stable"][i] = bool(np.all(am < 1.0))
        rec["max_multiplier"][i] = float(am[0])
        rec["mult_1"][i], rec["mult_2"][i], rec["mult_3"][i] = (float(v) for v in am)
        rec["cycle_phi"][i], rec["cycle_rate_st"][i], rec["cycle_rate_sw"][i] = (
            float(v) for v in nr.x[w]
        )
        rec["cycle_residual"][i] = float(nr.residual[w])
        L = {LEFT: float(nr.length[w, 1]), RIGHT: float(nr.length[w, 0])}
        T = {LEFT: float(nr.time[w, 1]), RIGHT: float(nr.time[w, 0])}
        rec["length_left"][i], rec["length_right"][i] = L[LEFT], L[RIGHT]
        rec["time_left"][i], rec["time_right"][i] = T[LEFT], T[RIGHT]
        rec["asym_length"][i] = _rel29(L[LEFT], L[RIGHT])
        rec["asym_time"][i] = _rel29(T[LEFT], T[RIGHT])
        ds = []
        for side in (LEFT, RIGHT):
            dl, dt = _rel29(ref.length[side], L[side]), _rel29(ref.time[side], T[side])
            rec[f"d_length_{side}"][i], rec[f"d_time_{side}"][i] = dl, dt
            ds += [abs(dl), abs(dt)]
        ang = _angles(pk, geo, w, nr.x[w], nr.y_mid[w], nr.time[w])
        rms = float(np.sqrt(np.mean((ang - ref.angles) ** 2)))
        rec["angle_rms"][i] = rms
        rec["angle_rms_rel"][i] = rms / ref.angle_scale
        rec["gait_distance"][i] = float(max(ds + [rms / ref.angle_scale]))


def evaluate_chunk(
    base: Walker,
    space: Space,
    indices: Iterable[int] | NDArray[np.integer[Any]],
    seed: int,
    *,
    method: str = "sobol",
    grid_levels: tuple[int, ...] = (),
    points: npt.ArrayLike | None = None,
    chunk: int = -1,
    generation: int = -1,
    reference: Reference | None = None,
) -> pd.DataFrame:
    """Records of candidates ``indices`` of a run with ``seed`` (see the module docstring).

    The candidates are generated from (method, seed, index) for grid/random/sobol; CMA-ES
    passes its generation's ``points`` (SI values, one row per index). ``reference``
    (BASE's gait) is computed once per process when not given.

    Parameters
    ----------
    base : Walker
        The BASE walker.
    space : Space
        The search space.
    indices : iterable of int or numpy.ndarray of int, shape (n,)
        The candidates' indices.
    seed : int
        The run's seed.
    method : str
        The run's method (``"grid"``, ``"random"``, ``"sobol"``, ``"cmaes"``).
    grid_levels : tuple of int
        Grid: values per parameter.
    points : array_like, shape (n, d), or None
        The candidates' parameter values (SI); required for CMA-ES, else None to generate
        them from (method, seed, index).
    chunk : int
        Chunk id (recorded).
    generation : int
        CMA-ES generation (recorded; −1 otherwise).
    reference : Reference or None
        BASE's gait; None computes it.

    Returns
    -------
    pandas.DataFrame
        One row per candidate (see :func:`evaluate_points`).
    """
    idx = np.asarray(indices, dtype=np.int64)
    if points is None:
        values = space.from_unit(candidate_unit(method, space.dim, seed, idx, grid_levels))
    else:
        values = np.asarray(points, dtype=float)
    return evaluate_points(
        base,
        space,
        idx,
        values,
        seed=seed,
        method=method,
        chunk=chunk,
        generation=generation,
        reference=reference,
    )


def _task(
    base_parts: dict[str, Any],
    base_name: str,
    space_raw: dict[str, Any],
    space_source: str,
    chunk: Chunk,
    cfg: dict[str, Any],
    points: FloatArray | None,
    reference: Reference,
) -> pd.DataFrame:
    """The pure task a worker runs: rebuild BASE and SPACE from plain data, evaluate."""
    base = build_walker(base_parts, name=base_name)
    space = space_from_dict(space_raw, base, source=space_source)
    return evaluate_chunk(
        base,
        space,
        chunk.indices,
        cfg["seed"],
        method=cfg["method"],
        grid_levels=tuple(cfg["grid_levels"]),
        points=points,
        chunk=chunk.id,
        generation=chunk.generation,
        reference=reference,
    )


# =========================================================================================
# chunk files
# =========================================================================================
def chunk_path(out: Path, k: int) -> Path:
    """The file of chunk ``k`` of the run in ``out``.

    Parameters
    ----------
    out : pathlib.Path
        The run's directory.
    k : int
        Chunk id.

    Returns
    -------
    pathlib.Path
        ``out/chunks/chunk_<k, 6 digits>.parquet``.
    """
    return Path(out) / "chunks" / f"chunk_{k:06d}.parquet"


def write_chunk(out: Path, chunk: Chunk, df: pd.DataFrame, run_id: str) -> Path:
    """Write a chunk's records atomically (Parquet in memory, temporary file, rename).

    Parameters
    ----------
    out : pathlib.Path
        The run's directory.
    chunk : Chunk
        The chunk (its id, start and stop go into the file's metadata).
    df : pandas.DataFrame
        The chunk's records.
    run_id : str
        The run's id (stored in the file's metadata).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta.update(
        {
            b"passym.run_id": run_id.encode(),
            b"passym.chunk": str(chunk.id).encode(),
            b"passym.start": str(chunk.start).encode(),
            b"passym.stop": str(chunk.stop).encode(),
        }
    )
    table = table.replace_schema_metadata(meta)
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return write_atomic(chunk_path(out, chunk.id), buf.getvalue())


def read_chunk(path: Path, chunk: Chunk, run_id: str, cols: list[str]) -> pd.DataFrame | None:
    """A finished chunk's records, or None when the file is unreadable, of another run, or
    does not hold exactly the chunk's indices with the expected columns.

    Parameters
    ----------
    path : pathlib.Path
        The chunk file.
    chunk : Chunk
        The chunk it should hold.
    run_id : str
        The run's id it should carry.
    cols : list of str
        The columns it should have, in order (:func:`columns`).

    Returns
    -------
    pandas.DataFrame or None
        The records, or None if the file is not this chunk of this run.
    """
    try:
        table = pq.read_table(path)
        meta = table.schema.metadata or {}
        if meta.get(b"passym.run_id", b"").decode() != run_id:
            return None
        df = table.to_pandas()
    except Exception:  # noqa: BLE001 - any damage means: compute it again
        return None
    if list(df.columns) != cols or len(df) != chunk.size:
        return None
    if not np.array_equal(df["index"].to_numpy(), chunk.indices):
        return None
    return df


# =========================================================================================
# runs
# =========================================================================================
def run_id_of(base: Walker, space: Space, cfg: SearchConfig) -> str:
    """The run's id: a hash of the format, BASE, the SPACE data and the settings.

    Parameters
    ----------
    base : Walker
        The BASE walker.
    space : Space
        The search space.
    cfg : SearchConfig
        The run's settings.

    Returns
    -------
    str
        The first 20 hex digits of the SHA-256 of their JSON.
    """
    blob = json.dumps(
        {"format": FORMAT, "base": walker_parts(base), "space": space.raw, "config": cfg.as_dict()},
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def manifest(
    base: Walker, space: Space, cfg: SearchConfig, run_id: str, base_file: str, space_file: str
) -> dict[str, Any]:
    """The run description written to ``search.json``.

    Parameters
    ----------
    base : Walker
        The BASE walker.
    space : Space
        The search space.
    cfg : SearchConfig
        The run's settings.
    run_id : str
        The run's id (:func:`run_id_of`).
    base_file : str
        Name of the BASE walker file (recorded).
    space_file : str
        Name of the SPACE file (recorded).

    Returns
    -------
    dict
        Format, id, files, BASE (as parts and as a walker file), SPACE data, settings,
        parameters, ``columns`` (None; :func:`run_search` fills it in) and ``UNITS``.
    """
    return {
        "format": FORMAT,
        "run_id": run_id,
        "base_file": base_file,
        "space_file": space_file,
        "base_name": base.name,
        "base_parts": walker_parts(base),
        "base": walker_to_dict(base),
        "space": space.raw,
        "space_source": space.source,
        "config": cfg.as_dict(),
        "parameters": space.describe(),
        "columns": None,
        "units": UNITS,
    }


Call = tuple["Chunk", tuple[Any, ...], str]  #: (chunk, task arguments, task key)


class Runner(Protocol):
    """What :func:`run_search` needs of a runner: :class:`SerialRunner`, or
    :class:`passym.walkers.distributed.DaskRunner`."""

    workers: int
    description: str

    def share(self, obj: Any) -> Any:
        """Make ``obj`` available to every task.

        Parameters
        ----------
        obj : object
            A (picklable) task argument shared by many tasks.

        Returns
        -------
        object
            What to pass to the tasks in its place.
        """
        ...

    def run(
        self, fn: Callable[..., pd.DataFrame], calls: list[Call]
    ) -> Iterator[tuple[Chunk, pd.DataFrame]]:
        """Run ``fn(*args)`` for each ``(chunk, args, key)`` of ``calls``.

        Parameters
        ----------
        fn : callable
            The task function; returns one chunk's records.
        calls : list of tuple of (Chunk, tuple, str)
            Per task: its chunk, the arguments of ``fn`` and a key unique per run and chunk.

        Yields
        ------
        tuple of (Chunk, pandas.DataFrame)
            Each task's chunk and result, in any order.
        """
        ...

    def close(self) -> None:
        """Release the runner's resources."""
        ...


class SerialRunner:
    """Runs tasks in this process, one after another (tests, or no Dask)."""

    workers = 1
    description = "in-process (serial)"

    def share(self, obj: Any) -> Any:
        """Nothing to share in one process.

        Parameters
        ----------
        obj : object
            A task argument.

        Returns
        -------
        object
            ``obj`` itself.
        """
        return obj

    def run(
        self, fn: Callable[..., pd.DataFrame], calls: list[Call]
    ) -> Iterator[tuple[Chunk, pd.DataFrame]]:
        """Run ``fn(*args)`` for each ``(chunk, args, key)``, in order.

        Parameters
        ----------
        fn : callable
            The task function; returns one chunk's records.
        calls : list of tuple of (Chunk, tuple, str)
            Per task: its chunk, the arguments of ``fn`` and its key (unused here).

        Yields
        ------
        tuple of (Chunk, pandas.DataFrame)
            Each task's chunk and result, in the order of ``calls``.
        """
        for tag, args, _key in calls:
            yield tag, fn(*args)

    def close(self) -> None:
        """Nothing to release."""


@dataclass
class SearchSummary:
    """What :func:`run_search` did (also written to ``summary.json``).

    Attributes
    ----------
    out : str
        The run's directory.
    run_id : str
        The run's id.
    config : dict
        The settings (:meth:`SearchConfig.as_dict`).
    total : int
        Candidates in the run (the budget).
    reused : int
        Candidates read from finished chunk files.
    computed : int
        Candidates computed in this session.
    redone_bad : int
        Damaged or foreign chunk files set aside (renamed ``*.bad``) and recomputed.
    seconds : float
        Wall-clock time of this session's computation (s).
    rate : float
        Candidates computed per second in this session.
    workers : int
        Number of workers of the runner.
    counts : dict of str to int
        Candidates per status (``ok``, ``fell``, ``no cycle``, ``invalid``) and ``stable``.
    matches : int
        Number of matches (:func:`matches`).
    best : dict or None
        The best-fitness candidate's main values and parameters, None if there are no rows.
    reference : dict
        BASE's gait (:meth:`Reference.as_dict`).
    files : dict of str to str
        Paths of ``chunks``, ``candidates`` and ``summary``.
    """

    out: str
    run_id: str
    config: dict[str, Any]
    total: int
    reused: int
    computed: int
    redone_bad: int
    seconds: float
    rate: float
    workers: int
    counts: dict[str, int]
    matches: int
    best: dict[str, Any] | None
    reference: dict[str, Any]
    files: dict[str, str] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form of the summary.

        Returns
        -------
        dict
            The fields by name.
        """
        return asdict(self)


def _load_manifest(out: Path) -> dict[str, Any] | None:
    p = out / "search.json"
    if not p.exists():
        return None
    try:
        data: dict[str, Any] = json.loads(p.read_text(encoding="utf-8"))
        return data
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(str(p), "", f"cannot read the run description ({exc})") from None


def _check_resume(old: dict[str, Any], new: dict[str, Any], out: Path) -> None:
    for key, what in (
        ("base_parts", "another base walker"),
        ("space", "another space file"),
        ("config", "other search settings"),
    ):
        if old.get(key) != new.get(key):
            detail = ""
            if key == "config":
                diff = [
                    f"{k} {old['config'].get(k)!r} -> {v!r}"
                    for k, v in new["config"].items()
                    if old["config"].get(k) != v
                ]
                detail = f" ({', '.join(diff)})"
            raise InputError(
                str(out),
                "--resume",
                f"it holds a search with {what}{detail}; "
                "resume it with the same inputs or use another --out",
            )


def run_search(
    base: Walker,
    space: Space,
    out: str | os.PathLike[str],
    cfg: SearchConfig,
    *,
    runner: Runner | None = None,
    resume: bool = False,
    base_file: str = "",
    space_file: str = "",
    on_start: Callable[[int, int], None] | None = None,
    on_chunk: Callable[[Chunk, int], None] | None = None,
) -> SearchSummary:
    """Run (or resume) a search into ``out`` (see the module docstring).

    ``runner``: :class:`SerialRunner` (default) or :class:`passym.walkers.distributed.DaskRunner`;
    ``on_start(done, total)`` and ``on_chunk(chunk, rows)`` report progress.

    Parameters
    ----------
    base : Walker
        The BASE walker.
    space : Space
        The search space.
    out : str or os.PathLike
        The run's directory (created if missing).
    cfg : SearchConfig
        The run's settings (:func:`resolve_config`).
    runner : Runner or None
        Where the tasks run; None: :class:`SerialRunner`.
    resume : bool
        Finish a search already in ``out`` (which must have the same inputs).
    base_file : str
        Name of the BASE walker file, recorded in ``search.json``.
    space_file : str
        Name of the SPACE file, recorded in ``search.json``.
    on_start : callable or None
        ``on_start(done, total)``: candidates already done and in all, called once.
    on_chunk : callable or None
        ``on_chunk(chunk, rows)``, called after each chunk computed and written.

    Returns
    -------
    SearchSummary
        What the run holds and what this session did.

    Raises
    ------
    passym.core.errors.InputError
        If ``out`` holds a search and ``resume`` is not set, or holds one with other
        inputs.
    ValueError
        If BASE has no gait (see :func:`reference_gait`).
    """
    out = Path(out)
    runner = runner or SerialRunner()
    run_id = run_id_of(base, space, cfg)
    new = manifest(base, space, cfg, run_id, base_file, space_file)
    cols = columns(space)
    new["columns"] = cols
    old = _load_manifest(out)
    chunks_dir = out / "chunks"
    if old is not None or (chunks_dir.exists() and any(chunks_dir.glob("chunk_*.parquet"))):
        if not resume:
            raise InputError(
                str(out),
                "",
                "already holds a search: pass --resume to finish it, or choose another --out",
            )
        if old is not None:
            _check_resume(old, new, out)
    write_atomic(out / "search.json", json.dumps(new, indent=2, default=str) + "\n")
    chunks_dir.mkdir(parents=True, exist_ok=True)
    for tmp in chunks_dir.glob(".chunk_*.tmp"):  # left by a killed run
        tmp.unlink(missing_ok=True)
    chunks = plan(cfg)
    done: dict[int, pd.DataFrame] = {}
    bad = 0
    for c in chunks:
        p = chunk_path(out, c.id)
        if p.exists():
            df = read_chunk(p, c, run_id, cols)
            if df is None:
                bad += 1
                os.replace(p, p.with_name(p.name + ".bad"))
            else:
                done[c.id] = df
    reused = sum(len(d) for d in done.values())
    if on_start:
        on_start(reused, cfg.budget)
    ref = reference_gait(base, space.t_max())
    t0 = time.perf_counter()
    shared = [runner.share(v) for v in (walker_parts(base), base.name, space.raw, space.source)]
    ref_h = runner.share(ref)
    cfg_d = cfg.as_dict()
    computed = 0

    def calls_for(todo: list[Chunk], points: dict[int, FloatArray]) -> list[Call]:
        """The task calls of the chunks ``todo``.

        Parameters
        ----------
        todo : list of Chunk
            The chunks to compute.
        points : dict of int to numpy.ndarray, shape (chunk.size, d)
            CMA-ES: chunk id to its candidates' values (SI); empty for the other methods.

        Returns
        -------
        list of tuple of (Chunk, tuple, str)
            Per chunk: the chunk, the arguments of the task and its key.
        """
        return [
            (
                c,
                (*shared, c, cfg_d, points.get(c.id), ref_h),
                f"passym-search-{run_id}-chunk-{c.id}",
            )
            for c in todo
        ]

    def consume(calls: list[Call]) -> None:
        """Run ``calls`` and write each chunk's records as they arrive.

        Parameters
        ----------
        calls : list of tuple of (Chunk, tuple, str)
            The task calls (:func:`calls_for`).
        """
        nonlocal computed
        for c, df in runner.run(_task, calls):
            write_chunk(out, c, df, run_id)
            done[c.id] = df
            computed += len(df)
            if on_chunk:
                on_chunk(c, len(df))

    if cfg.method != "cmaes":
        consume(calls_for([c for c in chunks if c.id not in done], {}))
    else:
        es = cma_optimizer(space.dim, cfg.population, cfg.sigma, cfg.seed)
        names = space.names
        for g in range(cfg.budget // cfg.population):
            gen = [c for c in chunks if c.generation == g]
            raw = np.array([es.ask() for _ in range(cfg.population)])
            vals = space.from_unit(raw)
            a0 = g * cfg.population
            pts = {c.id: vals[c.start - a0 : c.stop - a0] for c in gen}
            for c in gen:  # a resumed chunk must be the replay's (same seed, same cmaes)
                if c.id in done and not np.allclose(
                    done[c.id][names].to_numpy(dtype=float), pts[c.id], rtol=1e-12, atol=0.0
                ):
                    raise InputError(
                        str(chunk_path(out, c.id)),
                        "",
                        "holds other CMA-ES candidates than the replay gives (was the run "
                        "made with another version of cmaes?): use another --out",
                    )
            consume(calls_for([c for c in gen if c.id not in done], pts))
            fit = np.concatenate([done[c.id]["fitness"].to_numpy() for c in gen])
            fit = np.where(np.isfinite(fit), fit, 1e300)  # cmaes ranks finite values
            es.tell(list(zip(raw, fit.tolist(), strict=True)))
    seconds = time.perf_counter() - t0
    frames = [done[c.id] for c in chunks]
    all_df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=cols)
    buf = io.BytesIO()
    pq.write_table(pa.Table.from_pandas(all_df, preserve_index=False), buf)
    write_atomic(out / "candidates.parquet", buf.getvalue())
    m = matches(all_df, space)
    counts = {s: int((all_df["status"] == s).sum()) for s in STATUSES}
    counts["stable"] = int(((all_df["status"] == "ok") & all_df["stable"]).sum())
    best = None
    if len(all_df):
        b = all_df.loc[all_df["fitness"].idxmin()]
        best = _row_summary(b, space)
    summary = SearchSummary(
        str(out),
        run_id,
        cfg_d,
        cfg.budget,
        reused,
        computed,
        bad,
        seconds,
        computed / seconds if seconds > 0 else 0.0,
        int(getattr(runner, "workers", 1)),
        counts,
        len(m),
        best,
        ref.as_dict(),
        {
            "chunks": str(chunks_dir),
            "candidates": str(out / "candidates.parquet"),
            "summary": str(out / "summary.json"),
        },
    )
    write_atomic(
        out / "summary.json", json.dumps(summary.as_dict(), indent=2, default=_json_default) + "\n"
    )
    return summary


def _json_default(v: Any) -> Any:
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, np.bool_):
        return bool(v)
    return str(v)


def _row_summary(r: pd.Series, space: Space) -> dict[str, Any]:
    keys = [
        "index",
        "status",
        "stable",
        "kmc_residual",
        "kmc_worst",
        "gait_distance",
        "max_multiplier",
        "asym_length",
        "asym_time",
        "walk_d_length_left",
        "walk_d_length_right",
        "fitness",
        "message",
    ]
    out = {k: _plain(r[k]) for k in keys}
    out["parameters"] = {n: _plain(r[n]) for n in space.names}
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, (np.floating, float)):
        return None if not math.isfinite(float(v)) else float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def objective_frame(df: pd.DataFrame) -> pd.DataFrame:
    """The objectives of every row (vectorised :func:`objective_values`).

    Parameters
    ----------
    df : pandas.DataFrame
        Candidate records (:func:`columns`).

    Returns
    -------
    pandas.DataFrame
        Columns ``kmc``, ``gait``, ``asymmetry``, ``multiplier`` on ``df``'s index.
    """

    def fin(col: str, dflt: float) -> Any:
        """Column ``col`` as floats, ``dflt`` where not finite.

        Parameters
        ----------
        col : str
            Column name.
        dflt : float
            The value for a missing entry.

        Returns
        -------
        pandas.Series
            The column.
        """
        return df[col].astype(float).where(np.isfinite(df[col].astype(float)), dflt)

    return pd.DataFrame(
        {
            "kmc": fin("kmc_residual", 1.0),
            "gait": fin("gait_distance", 1.0),
            "asymmetry": np.maximum(fin("asym_length", 1.0).abs(), fin("asym_time", 1.0).abs()),
            "multiplier": fin("max_multiplier", 2.0),
        },
        index=df.index,
    )


def matches(df: pd.DataFrame, space: Space) -> pd.DataFrame:
    """Stable ``ok`` rows within every threshold of the space, best fitness first.

    Parameters
    ----------
    df : pandas.DataFrame
        Candidate records.
    space : Space
        The search space (its thresholds).

    Returns
    -------
    pandas.DataFrame
        The matching rows, by fitness then index.
    """
    if not len(df):
        return df
    ok = (df["status"] == "ok") & df["stable"].astype(bool)
    obj = objective_frame(df)
    for name, thr in space.thresholds.items():
        ok &= obj[name] <= thr
    return df[ok].sort_values(["fitness", "index"], kind="stable")


def load_results(out: str | os.PathLike[str]) -> tuple[dict[str, Any], Walker, Space, pd.DataFrame]:
    """(run description, BASE, SPACE, every finished chunk's rows by index) of ``out``.

    Parameters
    ----------
    out : str or os.PathLike
        The run's directory.

    Returns
    -------
    tuple of (dict, Walker, Space, pandas.DataFrame)
        The contents of ``search.json``, BASE, SPACE and the records of every valid chunk
        file (in chunk order; chunks not yet done are missing).

    Raises
    ------
    passym.core.errors.InputError
        If ``out`` holds no search, or ``search.json`` cannot be read.
    """
    out = Path(out)
    man = _load_manifest(out)
    if man is None:
        raise InputError(str(out), "", "no search here (search.json is missing)")
    base = build_walker(man["base_parts"], name=man.get("base_name", ""))
    space = space_from_dict(man["space"], base, source=man.get("space_source", "<space>"))
    cfg = SearchConfig(**{**man["config"], "grid_levels": tuple(man["config"]["grid_levels"])})
    cols = columns(space)
    frames = []
    for c in plan(cfg):
        p = chunk_path(out, c.id)
        if p.exists():
            df = read_chunk(p, c, man["run_id"], cols)
            if df is not None:
                frames.append(df)
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=cols)
    return man, base, space, df


def pareto_front(x: FloatArray, y: FloatArray) -> NDArray[np.int_]:
    """Indices of the points not dominated in (x, y) (both minimised), by x.

    Parameters
    ----------
    x : numpy.ndarray, shape (n,)
        First objective.
    y : numpy.ndarray, shape (n,)
        Second objective.

    Returns
    -------
    numpy.ndarray of int
        Indices of the non-dominated points, in increasing ``x`` (ties: the least ``y``).
    """
    order = np.lexsort((y, x))
    keep, best = [], math.inf
    for i in order:
        if y[i] < best:
            keep.append(i)
            best = y[i]
    return np.array(keep, dtype=int)
