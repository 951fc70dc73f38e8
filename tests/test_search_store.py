"""The search's run files as the tasks encode them (:mod:`passym.walkers.search.store`).

* ``candidates.parquet`` of a run equals the evaluated chunks concatenated by pandas (the
  route the driver took before tasks encoded their own chunk files), and each chunk file
  holds that chunk's frame with the run id in its metadata;
* a task's two encodings (the chunk file's Parquet and the Arrow IPC copy the driver reads)
  hold the same table;
* a chunk file of another run, with other rows or damaged is not reused;
* the default chunk size: ``budget // 8`` within [16, 256], unless given or in the space file.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from passym.walkers import search as S
from passym.walkers.io import load_walker
from passym.walkers.search import store
from passym.walkers.space import load_space

EX = files("passym.examples") / "walkers"
BASE = Path(str(EX / "base.toml"))
SPACE = """
[free]
"hip.mass" = ["9 kg", "12 kg"]
"legs.left.masses.2.at" = ["0.7 m", "0.8 m"]
"legs.right.masses.2.mass" = ["1.8 kg", "2.3 kg"]
"""


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("space")
    (d / "space.toml").write_text(SPACE, encoding="utf-8")
    base = load_walker(BASE)
    return base, load_space(d / "space.toml", base)


def test_the_dataset_is_the_evaluated_chunks_concatenated(inputs, tmp_path):
    base, sp = inputs
    cfg = S.resolve_config(sp, method="sobol", budget=20, chunk_size=8, seed=3)
    S.run_search(base, sp, tmp_path / "run", cfg)
    ref = S.reference_gait(base, sp.t_max())
    frames = [
        S.evaluate_chunk(
            base, sp, c.indices, 3, method="sobol", chunk=c.id, generation=-1, reference=ref
        )
        for c in S.plan(cfg)
    ]
    assert [len(f) for f in frames] == [8, 8, 4]
    expected = pd.concat(frames, ignore_index=True)
    got = pd.read_parquet(tmp_path / "run" / "candidates.parquet")
    pd.testing.assert_frame_equal(got, expected)
    run_id = S.run_id_of(base, sp, cfg)
    for c, f in zip(S.plan(cfg), frames, strict=True):
        t = pq.read_table(S.chunk_path(tmp_path / "run", c.id))
        assert t.schema.metadata[b"passym.run_id"] == run_id.encode()
        assert t.schema.metadata[b"passym.start"] == str(c.start).encode()
        pd.testing.assert_frame_equal(t.to_pandas(), f)
    # no chunk's metadata leaks into the whole dataset's file
    meta = pq.read_schema(tmp_path / "run" / "candidates.parquet").metadata
    assert b"passym.run_id" not in meta and b"pandas" in meta


def test_a_tasks_two_encodings_hold_the_same_table(inputs):
    base, sp = inputs
    cfg = S.resolve_config(sp, method="sobol", budget=6, chunk_size=6, seed=1)
    (c,) = S.plan(cfg)
    df = S.evaluate_chunk(base, sp, c.indices, 1, method="sobol", chunk=c.id)
    rec = store.encode_chunk(c, df, "abc")
    from_file = pq.read_table(pa.BufferReader(rec.parquet))
    assert rec.table().equals(from_file, check_metadata=True)
    pd.testing.assert_frame_equal(rec.table().to_pandas(), df)
    assert rec.table().schema.metadata[b"passym.chunk"] == b"0"


def test_chunk_files_of_another_run_other_rows_or_damaged_are_not_reused(inputs, tmp_path):
    base, sp = inputs
    cfg = S.resolve_config(sp, method="sobol", budget=8, chunk_size=4, seed=2)
    c0, c1 = S.plan(cfg)
    df = S.evaluate_chunk(base, sp, c0.indices, 2, method="sobol", chunk=0)
    cols = S.columns(sp)
    p = store.write_chunk(tmp_path, c0, df, "run-a")
    assert store.read_chunk_table(p, c0, "run-a", cols) is not None
    pd.testing.assert_frame_equal(store.read_chunk(p, c0, "run-a", cols), df)
    assert store.read_chunk_table(p, c0, "run-b", cols) is None  # another run
    assert store.read_chunk_table(p, c1, "run-a", cols) is None  # other indices
    assert store.read_chunk_table(p, c0, "run-a", cols[:-1]) is None  # other columns
    p.write_bytes(p.read_bytes()[:-40])  # truncated
    assert store.read_chunk_table(p, c0, "run-a", cols) is None


@pytest.mark.parametrize(
    ("budget", "size"), [(1, 16), (48, 16), (256, 32), (2048, 256), (10**6, 256)]
)
def test_default_chunk_size_is_an_eighth_of_the_budget_within_16_and_256(inputs, budget, size):
    _, sp = inputs
    assert S.default_chunk_size(budget) == size
    assert S.resolve_config(sp, method="sobol", budget=budget).chunk_size == size
    assert S.resolve_config(sp, method="sobol", budget=budget, chunk_size=5).chunk_size == 5


def test_the_space_files_chunk_size_beats_the_default(tmp_path):
    base = load_walker(BASE)
    (tmp_path / "s.toml").write_text(SPACE + "\n[search]\nchunk_size = 9\n", encoding="utf-8")
    sp = load_space(tmp_path / "s.toml", base)
    assert S.resolve_config(sp, method="sobol", budget=2048).chunk_size == 9


def test_combining_chunks_strips_their_metadata_and_widens_an_older_files_strings():
    meta = {b"pandas": b"{}", b"passym.run_id": b"r", b"passym.chunk": b"0"}
    a = pa.table({"s": pa.array(["a"], pa.string())}).replace_schema_metadata(meta)
    b = pa.table({"s": pa.array(["b"], pa.large_string())})
    t = store.combine_chunks([a, b])
    assert t.column("s").to_pylist() == ["a", "b"]
    assert t.schema.metadata == {b"pandas": b"{}"}
