"""The candidates of a run: a pure function of (method, seed, index), or CMA-ES's draws.

Candidate ``i`` of a run is a pure function of (method, seed, i): ``grid`` (mixed radix over
``grid_levels`` values per parameter, first parameter slowest), ``random`` (uniform, from
``numpy.random.default_rng([seed, i])``), ``sobol`` (``scipy.stats.qmc.Sobol`` scrambled with
the seed, point ``i`` of the sequence). ``cmaes`` (:func:`cma_optimizer`) draws generation ``g``
from a state that is a pure function of the earlier generations' records.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["candidate_unit", "cma_optimizer"]

FloatArray = NDArray[np.float64]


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
