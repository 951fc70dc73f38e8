"""Walker search benchmark: candidates per second in-process and on 1 and 2 Dask workers,
the share of the search spent in the compiled kernel, and the plain-C reference's rate in the
same run (the goals of the search are ratios to it: candidates/s ≥ C walker-steps/s ÷ 60).

The search is base.toml against the example space (``passym/examples/walkers/space.toml``,
seven free parameters) by Sobol points, ``budget`` candidates in chunks of ``chunk_size``,
the same candidates on every runner. Each runner is warmed up first (a small search, so that
the workers have imported passym and loaded the compiled kernels); the timed run measures the
search alone. Used by ``passym bench search`` and ``benchmarks/bench_search.py``.
"""

from __future__ import annotations

import os
import platform
import tempfile
import time
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import Any, cast

import pandas as pd
from typing_extensions import override

from ..core.results import Result
from ..walkers import search as S
from ..walkers.io import load_walker
from ..walkers.space import load_space
from ..walkers.stride_kernel import kernel_seconds, walker_steps
from .c_reference import c_reference

__all__ = ["SearchBenchmark", "run"]

STEPS_PER_CANDIDATE_GOAL = 60  #: the issue's goal: candidates/s ≥ C steps/s ÷ 60


@dataclass(frozen=True, repr=False)
class SearchBenchmark(Result):
    """What :func:`run` measured: ``values`` by name (rates in candidates/s or
    walker-steps/s, times in s, fractions), the JSON ``passym bench search`` prints."""

    values: dict[str, object]

    @override
    def to_dict(self) -> dict[str, object]:
        return dict(self.values)

    @override
    def summary(self) -> dict[str, object]:
        keys = ("candidates_per_s", "kernel_fraction", "c_reference_steps_per_s", "goal_ratio")
        return {k: self.values.get(k) for k in keys}


def _timed(
    base: Any, space: Any, cfg: Any, runner: Any, root: Path, name: str
) -> tuple[float, float, pd.DataFrame, dict[str, int]]:
    """Seconds, kernel seconds, the dataset and the walker-steps by kind of this process's
    kernel calls (zero for a Dask run: the workers count their own)."""
    out = root / name
    k0 = kernel_seconds()
    s0 = walker_steps()
    t0 = time.perf_counter()
    S.run_search(base, space, out, cfg, runner=runner)
    dt = time.perf_counter() - t0
    s1 = walker_steps()
    work = {k: s1[k] - s0[k] for k in s1}
    return dt, kernel_seconds() - k0, pd.read_parquet(out / "candidates.parquet"), work


def _median_run(
    timings: list[tuple[float, float, pd.DataFrame, dict[str, int]]],
) -> tuple[float, float, pd.DataFrame, dict[str, int]]:
    """The run of median time (the lower middle one for an even count)."""
    return sorted(timings, key=lambda t: t[0])[(len(timings) - 1) // 2]


def _evaluate_seconds(
    base: Any, space: Any, ref: Any, n: int, chunk_size: int, compiled: bool
) -> float:
    """Seconds to evaluate Sobol candidates 0..n-1 (seed 0) chunk by chunk, in-process."""
    t0 = time.perf_counter()
    for first in range(0, n, chunk_size):
        idx = list(range(first, min(n, first + chunk_size)))
        S.evaluate_chunk(base, space, idx, 0, method="sobol", reference=ref, compiled=compiled)
    return time.perf_counter() - t0


def run(
    *,
    budget: int = 2048,
    chunk_size: int | None = None,
    workers: tuple[int, ...] = (1, 2),
    route_candidates: int = 512,
    repeats: int = 3,
) -> SearchBenchmark:
    """Time the same Sobol search in-process and on Dask LocalClusters of ``workers``.

    Parameters
    ----------
    budget : int
        Candidates of the timed search.
    chunk_size : int or None
        Candidates per chunk (task); None: the search's default for ``budget``
        (:func:`passym.walkers.search.default_chunk_size`).
    workers : tuple of int
        Worker counts of the Dask runs (one thread each); empty for none.
    route_candidates : int
        Candidates evaluated by both the compiled route and the Python route it replaced
        (``evaluate_chunk(..., compiled=False)``), back to back, for ``route_speedup``
        (0: skip).
    repeats : int
        Timed searches per runner, back to back; a runner's figures are those of its
        median-time run (every run's seconds in ``runs[...]["seconds_runs"]``). A search of
        2048 candidates takes about a second in-process and half that on two workers, so
        one run alone is at the mercy of whatever else the machine does.

    Returns
    -------
    SearchBenchmark
        ``candidates_per_s`` (in-process, one core), ``runs`` (per runner: seconds,
        candidates/s, cluster start time), ``kernel_fraction`` (in-process: time inside the
        compiled stride kernel / search time), ``c_reference_steps_per_s`` (median of runs
        just before and after the in-process search) and ``goal_ratio`` = candidates/s ÷
        (C steps/s ÷ 60) (≥ 1 meets the goal), ``dask_2_over_in_process``,
        ``route_speedup`` (the compiled route over the Python one, same run),
        ``walker_steps_per_candidate`` (in-process: steps the kernel integrated), the statuses
        of the candidates and whether every runner gave the identical dataset.
    """
    from ..walkers.distributed import DaskRunner

    ex = files("passym.examples") / "walkers"
    base = load_walker(cast(Path, ex / "base.toml"))
    space = load_space(cast(Path, ex / "space.toml"), base)
    chunk_size = chunk_size or S.default_chunk_size(budget)
    cfg = S.resolve_config(space, method="sobol", budget=budget, chunk_size=chunk_size, seed=0)
    warm = S.resolve_config(
        space, method="sobol", budget=2 * chunk_size, chunk_size=chunk_size, seed=1
    )
    runs: dict[str, dict[str, object]] = {}
    frames: dict[str, pd.DataFrame] = {}
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        gait = S.reference_gait(base, space.t_max())
        serial = S.SerialRunner()
        _timed(base, space, warm, serial, root, "warm-serial")
        route: dict[str, object] = {"candidates": route_candidates}
        if route_candidates > 0:
            _evaluate_seconds(base, space, gait, chunk_size, chunk_size, False)  # warm
            t_py = _evaluate_seconds(base, space, gait, route_candidates, chunk_size, False)
            t_cc = _evaluate_seconds(base, space, gait, route_candidates, chunk_size, True)
            route |= {
                "python_route_candidates_per_s": route_candidates / t_py,
                "compiled_route_candidates_per_s": route_candidates / t_cc,
            }
        c_before = c_reference()
        timings = [_timed(base, space, cfg, serial, root, f"serial-{i}") for i in range(repeats)]
        c_after = c_reference()
        dt, k_dt, df, work = _median_run(timings)
        runs["in-process"] = {
            "workers": 1,
            "seconds": dt,
            "seconds_runs": [t[0] for t in timings],
            "candidates_per_s": len(df) / dt,
            "kernel_seconds": k_dt,
        }
        frames |= {f"in-process-{i}": t[2] for i, t in enumerate(timings)}
        for k in workers:
            t0 = time.perf_counter()
            with DaskRunner(workers=k) as r:
                start = time.perf_counter() - t0
                _timed(base, space, warm, r, root, f"warm-{k}")
                timings_k = [
                    _timed(base, space, cfg, r, root, f"dask-{k}-{i}") for i in range(repeats)
                ]
            dt_k, _, df_k, _ = _median_run(timings_k)
            runs[f"dask-{k}"] = {
                "workers": k,
                "seconds": dt_k,
                "seconds_runs": [t[0] for t in timings_k],
                "candidates_per_s": len(df_k) / dt_k,
                "cluster_start_s": start,
            }
            frames |= {f"dask-{k}-{i}": t[2] for i, t in enumerate(timings_k)}
    rates = [
        cast(float, c["c_reference_steps_per_s"])
        for c in (c_before, c_after)
        if c["c_reference_steps_per_s"]
    ]
    c_rate = sum(rates) / len(rates) if rates else None
    cps = len(df) / dt
    ref = frames["in-process-0"]

    def _per_s(name: str) -> float | None:
        return cast(float, runs[name]["candidates_per_s"]) if name in runs else None

    d1, d2 = _per_s("dask-1"), _per_s("dask-2")
    return SearchBenchmark(
        {
            "benchmark": "walker search, candidates per second",
            "space": "passym/examples/walkers/space.toml (7 free parameters) vs base.toml",
            "method": "sobol",
            "budget": budget,
            "chunk_size": chunk_size,
            "candidates_per_s": cps,
            "candidates_per_s_dask_1": d1,
            "candidates_per_s_dask_2": d2,
            "kernel_fraction": k_dt / dt,
            "c_reference_steps_per_s": c_rate,
            "c_reference_runs": [
                c_before["c_reference_steps_per_s"],
                c_after["c_reference_steps_per_s"],
            ],
            "c_reference_skipped": c_before["c_reference_skipped"],
            "goal_candidates_per_s": c_rate / STEPS_PER_CANDIDATE_GOAL if c_rate else None,
            "goal_ratio": cps / (c_rate / STEPS_PER_CANDIDATE_GOAL) if c_rate else None,
            "c_steps_per_candidate": c_rate / cps if c_rate else None,
            "walker_steps_per_candidate": (work["walk"] + work["newton"] + work["jacobian"])
            / len(df),
            "work_per_candidate": {k: v / len(df) for k, v in work.items()},
            "dask_2_over_in_process": d2 / cps if d2 else None,
            "dask_2_over_1": d2 / d1 if d1 and d2 else None,
            "route_speedup": (
                cast(float, route["compiled_route_candidates_per_s"])
                / cast(float, route["python_route_candidates_per_s"])
                if "python_route_candidates_per_s" in route
                else None
            ),
            "route_comparison": route,
            "runs": runs,
            "statuses": {s: int((ref["status"] == s).sum()) for s in S.STATUSES},
            "stable": int(((ref["status"] == "ok") & ref["stable"]).sum()),
            "identical_datasets": {
                name: all(v.equals(ref) for k, v in frames.items() if k.rsplit("-", 1)[0] == name)
                for name in runs
            },
            "machine": {
                "cpus": os.cpu_count(),
                "python": platform.python_version(),
                "platform": platform.platform(),
                "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
            },
            "repeats": repeats,
            "note": "in-process = one core without Dask; each runner's figures are its "
            "median-time run of `repeats`; kernel_fraction counts the compiled "
            "stride-gait call (walk, Newton, Jacobians, joint angles); the C reference is "
            "measured just before and after the in-process search and averaged; "
            "walker_steps_per_candidate counts the steps the kernel integrated (ten-step walk, "
            "every stride map of Newton and its forward-difference Jacobians; by kind in "
            "work_per_candidate, with the joint angles' one-step integrations), "
            "c_steps_per_candidate the C reference's steps in the time of one candidate",
        }
    )
