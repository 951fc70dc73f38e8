"""Settings of a walker search and its chunk plan (see :mod:`passym.walkers.search`)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ...core.errors import InputError
from ...core.results import Result
from ..space import METHODS, Space

__all__ = [
    "Chunk",
    "SearchConfig",
    "default_chunk_size",
    "default_population",
    "plan",
    "resolve_config",
]

IntArray = NDArray[np.int64]
DEFAULTS = {"method": "sobol", "budget": 256, "seed": 0, "sigma": 0.3}
CHUNKS_AT_LEAST, CHUNK_MIN, CHUNK_MAX = 8, 16, 256  #: the default chunk size's rule


@dataclass(frozen=True, repr=False)
class SearchConfig(Result):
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

    @override
    def to_dict(self) -> dict[str, Any]:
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
        return np.arange(self.start, self.stop, dtype=np.int64)

    @property
    def size(self) -> int:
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


def default_chunk_size(budget: int) -> int:
    """The chunk size of a run whose options and SPACE file give none: ``budget // 8``
    within [16, 256].

    The compiled batch kernel is faster per candidate the more candidates it holds (its
    lanes stay full while some candidates still iterate; 2048 candidates of the example
    space took ~25 % less CPU in chunks of 256 than in chunks of 64, in-process), and each
    chunk also costs a task, a Parquet file and its encoding, so chunks are large, up to 256
    (beyond, the gain is a few % while a lost worker, a killed run and the progress bar lose
    more). At least 8 chunks, so that a few workers all get work and the run's tail (the
    last chunk finishing alone) stays short.

    Parameters
    ----------
    budget : int
        The run's candidates.

    Returns
    -------
    int
        Candidates per chunk.
    """
    return min(CHUNK_MAX, max(CHUNK_MIN, int(budget) // CHUNKS_AT_LEAST))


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
        Candidates per chunk; None: the space's, else :func:`default_chunk_size` of the
        budget.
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
        return given if given is not None else s.get(name, DEFAULTS.get(name))

    method = pick("method", method)
    if method not in METHODS:
        raise InputError("--method", "", f"unknown method {method!r} (use {', '.join(METHODS)})")
    chunk_pick, seed = pick("chunk_size", chunk_size), int(pick("seed", seed))
    if chunk_pick is not None and int(chunk_pick) < 1:
        raise InputError("--chunk-size", "", f"must be a positive whole number, got {chunk_pick}")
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
    chunk_size = int(chunk_pick) if chunk_pick is not None else default_chunk_size(budget)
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
