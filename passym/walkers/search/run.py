"""Running (or resuming) a search into a folder, on any runner."""

from __future__ import annotations

import io
import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from numpy.typing import NDArray

from ...core.errors import InputError
from ...core.files import write_atomic
from ..model import Walker
from ..space import Space, build_walker, space_from_dict, walker_parts
from . import store
from .candidates import cma_optimizer
from .config import Chunk, SearchConfig, plan
from .evaluate import STATUSES, columns, evaluate_chunk
from .reference import Reference, reference_gait
from .results import SearchSummary, matches, row_summary
from .runners import Call, Runner, SerialRunner

__all__ = ["run_search"]

FloatArray = NDArray[np.float64]


_BUILT: dict[str, tuple[Walker, Space]] = {}


def _base_and_space(
    base_parts: dict[str, Any], base_name: str, space_raw: dict[str, Any], space_source: str
) -> tuple[Walker, Space]:
    """BASE and SPACE built from their plain data, memoised by that data's JSON (the units
    parsing costs ~30 ms a chunk otherwise)."""
    key = json.dumps([base_parts, base_name, space_raw, space_source], sort_keys=True, default=str)
    if key not in _BUILT:
        base = build_walker(base_parts, name=base_name)
        _BUILT.clear()
        _BUILT[key] = (base, space_from_dict(space_raw, base, source=space_source))
    return _BUILT[key]


def _task(
    base_parts: dict[str, Any],
    base_name: str,
    space_raw: dict[str, Any],
    space_source: str,
    chunk: Chunk,
    cfg: dict[str, Any],
    points: FloatArray | None,
    reference: Reference,
    run_id: str,
) -> store.ChunkRecords:
    """The pure task a worker runs: rebuild BASE and SPACE from plain data (once per process
    and content), evaluate, encode the chunk's file (:func:`store.encode_chunk`)."""
    base, space = _base_and_space(base_parts, base_name, space_raw, space_source)
    df = evaluate_chunk(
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
    return store.encode_chunk(chunk, df, run_id)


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
    space : Space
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
    run_id = store.run_id_of(base, space, cfg)
    new = store.manifest(base, space, cfg, run_id, base_file, space_file)
    cols = columns(space)
    new["columns"] = cols
    old = store.load_manifest(out)
    chunks_dir = out / "chunks"
    if old is not None or (chunks_dir.exists() and any(chunks_dir.glob("chunk_*.parquet"))):
        if not resume:
            raise InputError(
                str(out),
                "",
                "already holds a search: pass --resume to finish it, or choose another --out",
            )
        if old is not None:
            store.check_resume(old, new, out)
    write_atomic(out / "search.json", json.dumps(new, indent=2, default=str) + "\n")
    chunks_dir.mkdir(parents=True, exist_ok=True)
    for tmp in chunks_dir.glob(".chunk_*.tmp"):  # left by a killed run
        tmp.unlink(missing_ok=True)
    chunks = plan(cfg)
    done: dict[int, pa.Table] = {}
    bad = 0
    for c in chunks:
        p = store.chunk_path(out, c.id)
        if p.exists():
            table = store.read_chunk_table(p, c, run_id, cols)
            if table is None:
                bad += 1
                os.replace(p, p.with_name(p.name + ".bad"))
            else:
                done[c.id] = table
    reused = sum(t.num_rows for t in done.values())
    if on_start:
        on_start(reused, cfg.budget)
    ref = reference_gait(base, space.t_max())
    t0 = time.perf_counter()
    shared = [runner.share(v) for v in (walker_parts(base), base.name, space.raw, space.source)]
    ref_h = runner.share(ref)
    cfg_d = cfg.to_dict()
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
                (*shared, c, cfg_d, points.get(c.id), ref_h, run_id),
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
        for c, records in runner.run(_task, calls):
            store.write_chunk_file(out, c, records)
            done[c.id] = table = records.table()
            computed += table.num_rows
            if on_chunk:
                on_chunk(c, table.num_rows)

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
                    np.column_stack([done[c.id].column(n).to_numpy() for n in names]),
                    pts[c.id],
                    rtol=1e-12,
                    atol=0.0,
                ):
                    raise InputError(
                        str(store.chunk_path(out, c.id)),
                        "",
                        "holds other CMA-ES candidates than the replay gives (was the run "
                        "made with another version of cmaes?): use another --out",
                    )
            consume(calls_for([c for c in gen if c.id not in done], pts))
            fit = np.concatenate([done[c.id].column("fitness").to_numpy() for c in gen])
            fit = np.where(np.isfinite(fit), fit, 1e300)  # cmaes ranks finite values
            es.tell(list(zip(raw, fit.tolist(), strict=True)))
    seconds = time.perf_counter() - t0
    tables = [done[c.id] for c in chunks]
    if tables:
        all_table = store.combine_chunks(tables)
        all_df = all_table.to_pandas()
    else:
        all_df = pd.DataFrame(columns=cols)
        all_table = pa.Table.from_pandas(all_df, preserve_index=False)
    buf = io.BytesIO()
    pq.write_table(all_table, buf)
    write_atomic(out / "candidates.parquet", buf.getvalue())
    m = matches(all_df, space)
    counts = {s: int((all_df["status"] == s).sum()) for s in STATUSES}
    counts["stable"] = int(((all_df["status"] == "ok") & all_df["stable"]).sum())
    best = None
    if len(all_df):
        b = all_df.loc[all_df["fitness"].idxmin()]
        best = row_summary(b, space)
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
        ref.to_dict(),
        {
            "chunks": str(chunks_dir),
            "candidates": str(out / "candidates.parquet"),
            "summary": str(out / "summary.json"),
        },
    )
    write_atomic(out / "summary.json", json.dumps(summary.to_dict(), indent=2, default=str) + "\n")
    return summary
