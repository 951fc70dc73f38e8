"""The files of a run: ``search.json`` (the run's description), chunk files, the run id.

Chunk ``k`` is written as ``chunks/chunk_00000k.parquet`` atomically (temporary file +
rename), with the run id and its index range in the file's metadata. A task encodes its
chunk itself (:func:`encode_chunk`: the file's bytes and the same table as an Arrow IPC
stream), so the driver only writes bytes and decodes a compact table per chunk; pickling a
pandas DataFrame (and Dask's sizing of it) cost more than computing some chunks.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from ...core.errors import InputError
from ...core.files import write_atomic
from ..io import walker_to_dict
from ..model import Walker
from ..space import Space, walker_parts
from .config import Chunk, SearchConfig
from .evaluate import UNITS

__all__ = [
    "FORMAT",
    "ChunkRecords",
    "check_resume",
    "chunk_path",
    "combine_chunks",
    "encode_chunk",
    "load_manifest",
    "manifest",
    "read_chunk",
    "read_chunk_table",
    "run_id_of",
    "write_chunk",
    "write_chunk_file",
]

FORMAT = "passym.walker-search/1"

_CHUNK_KEYS = (b"passym.run_id", b"passym.chunk", b"passym.start", b"passym.stop")


class ChunkRecords(NamedTuple):
    """One chunk's records as a task returns them (:func:`encode_chunk`).

    Attributes
    ----------
    parquet : bytes
        The chunk file's contents (Parquet, the run id and index range in its metadata).
    arrow : bytes
        The same table as an Arrow IPC stream (decoded by :meth:`table` at little cost).
    """

    parquet: bytes
    arrow: bytes

    def table(self) -> pa.Table:
        """The chunk's records as an Arrow table (with the file's metadata).

        Returns
        -------
        pyarrow.Table
            One row per candidate, the columns of :func:`columns`.
        """
        with pa.ipc.open_stream(self.arrow) as reader:
            return reader.read_all()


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


def encode_chunk(chunk: Chunk, df: pd.DataFrame, run_id: str) -> ChunkRecords:
    """A chunk's records encoded for its file and for the driver (what a task returns).

    Parameters
    ----------
    chunk : Chunk
        The chunk (its id, start and stop go into the file's metadata).
    df : pandas.DataFrame
        The chunk's records.
    run_id : str
        The run's id (stored in the file's metadata).

    Returns
    -------
    ChunkRecords
        The Parquet file's bytes and the same table as an Arrow IPC stream.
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
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, table.schema) as writer:
        writer.write_table(table)
    return ChunkRecords(buf.getvalue(), sink.getvalue().to_pybytes())


def write_chunk_file(out: Path, chunk: Chunk, records: ChunkRecords) -> Path:
    """Write a chunk's file atomically (temporary file, rename) from its encoded records.

    Parameters
    ----------
    out : pathlib.Path
        The run's directory.
    chunk : Chunk
        The chunk.
    records : ChunkRecords
        Its records (:func:`encode_chunk`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    return write_atomic(chunk_path(out, chunk.id), records.parquet)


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
    return write_chunk_file(out, chunk, encode_chunk(chunk, df, run_id))


def combine_chunks(tables: list[pa.Table]) -> pa.Table:
    """The chunks' tables one after another, without the per-chunk file metadata.

    Parameters
    ----------
    tables : list of pyarrow.Table
        The chunks' records (:meth:`ChunkRecords.table`, :func:`read_chunk_table`), in
        chunk order; at least one.

    Returns
    -------
    pyarrow.Table
        All rows, with the pandas metadata of the first chunk (the same for every chunk:
        one column set and dtypes), so ``to_pandas()`` gives the frame
        ``pandas.concat`` of the chunks' frames would.
    """
    meta = {k: v for k, v in (tables[0].schema.metadata or {}).items() if k not in _CHUNK_KEYS}
    # "permissive": chunk files of an older pyarrow/pandas may type a column differently
    # (string vs large_string); identical schemas concatenate as they are
    return pa.concat_tables(
        [t.replace_schema_metadata(meta) for t in tables], promote_options="permissive"
    )


def read_chunk_table(path: Path, chunk: Chunk, run_id: str, cols: list[str]) -> pa.Table | None:
    """A finished chunk's records as an Arrow table, or None when the file is unreadable, of
    another run, or does not hold exactly the chunk's indices with the expected columns.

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
    pyarrow.Table or None
        The records (with the file's metadata), or None if the file is not this chunk of
        this run.
    """
    try:
        table = pq.ParquetFile(path).read()
        meta = table.schema.metadata or {}
        if meta.get(b"passym.run_id", b"").decode() != run_id:
            return None
        if table.schema.pandas_metadata is None:  # parses it: damaged metadata fails here
            return None
        if table.column_names != cols or table.num_rows != chunk.size:
            return None
        if not np.array_equal(table.column("index").to_numpy(), chunk.indices):
            return None
    except Exception:  # noqa: BLE001 - any damage means: compute it again
        return None
    return table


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
    table = read_chunk_table(path, chunk, run_id, cols)
    return None if table is None else table.to_pandas()


def run_id_of(base: Walker, space: Space, cfg: SearchConfig) -> str:
    """The run's id: a hash of the format, BASE, the SPACE data and the settings.

    Parameters
    ----------
    base : Walker
    space : Space
    cfg : SearchConfig

    Returns
    -------
    str
        The first 20 hex digits of the SHA-256 of their JSON.
    """
    blob = json.dumps(
        {"format": FORMAT, "base": walker_parts(base), "space": space.raw, "config": cfg.to_dict()},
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
    space : Space
    cfg : SearchConfig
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
        "config": cfg.to_dict(),
        "parameters": space.describe(),
        "columns": None,
        "units": UNITS,
    }


def load_manifest(out: Path) -> dict[str, Any] | None:
    """The run description ``out/search.json``.

    Parameters
    ----------
    out : pathlib.Path
        The run's directory.

    Returns
    -------
    dict or None
        Its contents; None when there is no ``search.json``.

    Raises
    ------
    passym.core.errors.InputError
        If the file cannot be read or is not JSON.
    """
    p = out / "search.json"
    if not p.exists():
        return None
    try:
        data: dict[str, Any] = json.loads(p.read_text(encoding="utf-8"))
        return data
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(str(p), "", f"cannot read the run description ({exc})") from None


def check_resume(old: dict[str, Any], new: dict[str, Any], out: Path) -> None:
    """Refuse to resume a run whose BASE, SPACE or settings differ from the stored ones.

    Parameters
    ----------
    old : dict
        The stored run description.
    new : dict
        The description of the run asked for (:func:`manifest`).
    out : pathlib.Path
        The run's directory (named in the error).

    Raises
    ------
    passym.core.errors.InputError
        Naming what differs.
    """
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
