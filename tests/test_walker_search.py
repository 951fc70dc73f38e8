"""The walker search (thesis §3.2.2, Table 3.5) and symmetrising a walker.

* determinism: the same seed gives identical Parquet content on 1 and 2 Dask workers (and
  in this process);
* a run killed with SIGKILL after a few chunks resumes to the dataset of an uninterrupted
  run, without duplicates; damaged chunk files are redone; CMA-ES replays on resume;
* space-file errors exit 2 with one line naming the file and the key;
* a tiny grid containing asymmetric.toml's parameters finds that exact match (KMC residual
  and gait distance ~0);
* symmetrising a walker with a lighter right leg: the least added mass agrees with the
  algebra, derived by hand here.
"""

from __future__ import annotations

import importlib
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from importlib.resources import files
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from passym.cli.main import app
from passym.core.errors import InputError
from passym.walkers import search as S
from passym.walkers.io import load_walker
from passym.walkers.space import load_space

REPO = Path(__file__).resolve().parents[1]
EX = files("passym.examples") / "walkers"
BASE = Path(str(EX / "base.toml"))
ASYM = Path(str(EX / "asymmetric.toml"))
runner = CliRunner()

SMALL_SPACE = """
[free]
"hip.mass" = ["9 kg", "12 kg"]
"legs.left.masses.2.at" = ["0.7 m", "0.8 m"]
"legs.right.masses.2.mass" = ["1.8 kg", "2.3 kg"]
"""


def cli(*args):
    return runner.invoke(app, [str(a) for a in args])


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def dataset(out: Path) -> pd.DataFrame:
    """Every chunk file's rows, by index (what a run leaves on disk)."""
    frames = [
        pq.read_table(p).to_pandas() for p in sorted((out / "chunks").glob("chunk_*.parquet"))
    ]
    return pd.concat(frames, ignore_index=True).sort_values("index", ignore_index=True)


def serial_run(out: Path, space: Path, **opts) -> S.SearchSummary:
    base = load_walker(BASE)
    sp = load_space(space, base)
    cfg = S.resolve_config(sp, **opts)
    return S.run_search(base, sp, out, cfg, runner=S.SerialRunner(), resume=out.exists())


# -----------------------------------------------------------------------------------------
# determinism, resume, damaged chunks
# -----------------------------------------------------------------------------------------
def test_same_seed_same_parquet_on_1_and_2_workers(tmp_path):
    from passym.walkers.distributed import DaskRunner

    space = write(tmp_path / "space.toml", SMALL_SPACE)
    base = load_walker(BASE)
    sp = load_space(space, base)
    cfg = S.resolve_config(sp, method="sobol", budget=24, chunk_size=4, seed=7)
    got = {}
    for k in (1, 2):
        with DaskRunner(workers=k) as r:
            summ = S.run_search(base, sp, tmp_path / f"w{k}", cfg, runner=r)
        assert summ.computed == 24 and summ.workers == k
        got[k] = dataset(tmp_path / f"w{k}")
    S.run_search(base, sp, tmp_path / "serial", cfg, runner=S.SerialRunner())
    got[0] = dataset(tmp_path / "serial")
    assert len(got[1]) == 24 and got[1]["index"].tolist() == list(range(24))
    pd.testing.assert_frame_equal(got[1], got[2])
    pd.testing.assert_frame_equal(got[1], got[0])
    # a different seed gives other candidates
    other = S.evaluate_chunk(base, sp, range(4), 8, method="sobol")
    assert not np.allclose(other[sp.names].to_numpy(), got[1][sp.names].to_numpy()[:4])


def test_two_local_clusters_at_once_do_not_fight_over_a_port():
    """The scheduler's HTTP server takes a free port (no dashboard): a second cluster
    started beside a first (parallel tests, two searches) gives no port warning."""
    import warnings

    from passym.walkers.distributed import DaskRunner

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with DaskRunner(workers=1) as a, DaskRunner(workers=1) as b:
            ports = [r.client.scheduler_info()["services"].get("dashboard") for r in (a, b)]
    assert 8787 not in ports
    assert not [w for w in caught if "already in use" in str(w.message)]


def test_a_worker_killed_mid_task_costs_only_its_tasks(tmp_path):
    """SIGKILL one Dask worker while it holds a chunk: the scheduler reruns that chunk
    elsewhere (the nanny restarts the worker) and the dataset is the serial run's."""
    from passym.walkers.distributed import DaskRunner

    space = write(tmp_path / "space.toml", SMALL_SPACE)
    base = load_walker(BASE)
    sp = load_space(space, base)
    cfg = S.resolve_config(sp, method="sobol", budget=64, chunk_size=8, seed=11)
    killed: list[int] = []
    with DaskRunner(workers=2) as r:
        pids = r.client.run(os.getpid)  # worker address -> process id

        def kill_a_busy_worker(chunk, rows):
            if killed:
                return
            busy = [a for a, keys in r.client.processing().items() if keys and a in pids]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(pids[busy[0]])

        summ = S.run_search(base, sp, tmp_path / "dask", cfg, runner=r, on_chunk=kill_a_busy_worker)
    assert killed, "no worker held a task when the first chunk came back"
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0], 0)  # it is gone
    assert summ.computed == 64
    S.run_search(base, sp, tmp_path / "serial", cfg, runner=S.SerialRunner())
    pd.testing.assert_frame_equal(dataset(tmp_path / "dask"), dataset(tmp_path / "serial"))


def test_kill9_then_resume_equals_uninterrupted_run(tmp_path):
    space = write(tmp_path / "space.toml", SMALL_SPACE)
    out = tmp_path / "killed"
    args = [
        "walker",
        "search",
        str(BASE),
        str(space),
        "--out",
        str(out),
        "--budget",
        "160",
        "--chunk-size",
        "2",
        "--seed",
        "3",
        "--method",
        "random",
        "--workers",
        "1",
    ]
    code = (
        "import sys; from passym.cli.main import app; sys.argv = ['passym'] + sys.argv[1:]; app()"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, *args],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if len(list((out / "chunks").glob("chunk_*.parquet"))) >= 3:
                break
            time.sleep(0.01)
        assert proc.poll() is None, "the search ended before it could be killed"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)  # the run and its Dask workers, at once
        proc.wait(timeout=30)
    n_before = len(list((out / "chunks").glob("chunk_*.parquet")))
    assert 3 <= n_before < 80
    # resume (in this process this time: the number of workers must not matter)
    res = cli("walker", "search", BASE, space, "--out", out, "--resume", "--workers", "0", "--json")
    assert res.exit_code == 0, res.output
    summ = json.loads(res.stdout)
    assert summ["reused"] == 2 * n_before and summ["computed"] == 160 - 2 * n_before
    assert not list((out / "chunks").glob(".chunk_*"))  # temporary files cleaned
    killed = dataset(out)
    assert killed["index"].tolist() == list(range(160))  # all rows, no duplicates
    ref = tmp_path / "straight"
    serial_run(ref, space, method="random", budget=160, chunk_size=2, seed=3)
    pd.testing.assert_frame_equal(killed, dataset(ref))
    pd.testing.assert_frame_equal(
        pd.read_parquet(out / "candidates.parquet"), pd.read_parquet(ref / "candidates.parquet")
    )


def test_damaged_chunks_are_redone_and_resume_needs_the_same_inputs(tmp_path):
    space = write(tmp_path / "space.toml", SMALL_SPACE)
    out = tmp_path / "run"
    serial_run(out, space, method="sobol", budget=12, chunk_size=4, seed=1)
    good = dataset(out)
    c1, c2 = S.chunk_path(out, 1), S.chunk_path(out, 2)
    c1.write_bytes(c1.read_bytes()[: len(c1.read_bytes()) // 2])  # a torn file
    c2.write_bytes(b"not parquet at all")
    (out / "chunks" / ".chunk_000000.parquet.abc.tmp").write_bytes(b"half")  # a killed write
    res = cli("walker", "search", BASE, space, "--out", out, "--resume", "--workers", "0", "--json")
    assert res.exit_code == 0, res.output
    summ = json.loads(res.stdout)
    assert summ["redone_bad"] == 2 and summ["reused"] == 4 and summ["computed"] == 8
    pd.testing.assert_frame_equal(dataset(out), good)
    # without --resume the folder is refused; with other inputs too
    res = cli("walker", "search", BASE, space, "--out", out, "--workers", "0")
    assert res.exit_code == 2 and "--resume" in res.stderr
    res = cli(
        "walker", "search", BASE, space, "--out", out, "--resume", "--seed", "2", "--workers", "0"
    )
    assert res.exit_code == 2 and "seed" in res.stderr and len(res.stderr.splitlines()) == 1


def test_cmaes_is_replayed_on_resume(tmp_path):
    space = write(tmp_path / "space.toml", SMALL_SPACE + "\n[search]\npopulation = 6\n")
    out = tmp_path / "cma"
    summ = serial_run(out, space, method="cmaes", budget=24, chunk_size=4, seed=5)
    assert summ.total == 24  # 4 generations of 6, each in chunks of 4 and 2
    full = dataset(out)
    assert full["generation"].tolist() == [g for g in range(4) for _ in range(6)]
    for k in (5, 6, 7):  # generation 2's second chunk (2 rows), all of generation 3 (6)
        S.chunk_path(out, k).unlink()
    summ = serial_run(out, space, method="cmaes", budget=24, chunk_size=4, seed=5)
    assert summ.computed == 2 + 6
    pd.testing.assert_frame_equal(dataset(out), full)
    # later generations moved: they are not the first generation's points
    assert not np.allclose(
        full[full.generation == 3].iloc[:, 5:8].to_numpy(),
        full[full.generation == 0].iloc[:, 5:8].to_numpy(),
    )


def test_cmaes_resume_refuses_chunks_the_replay_does_not_give(tmp_path):
    """A stored chunk whose candidates differ from the seeded replay (another cmaes, a
    hand-edited file) is refused with a one-line error, not silently mixed in."""
    import pyarrow as pa

    space = write(tmp_path / "space.toml", SMALL_SPACE + "\n[search]\npopulation = 6\n")
    out = tmp_path / "cma"
    serial_run(out, space, method="cmaes", budget=12, chunk_size=6, seed=3)
    p = S.chunk_path(out, 0)
    table = pq.read_table(p)
    name = load_space(space, load_walker(BASE)).names[0]
    col = table.column(name).to_numpy() * (1 + 1e-6)
    table = table.set_column(table.schema.get_field_index(name), name, pa.array(col))
    pq.write_table(table, p)
    S.chunk_path(out, 1).unlink()
    with pytest.raises(InputError, match="CMA-ES candidates"):
        serial_run(out, space, method="cmaes", budget=12, chunk_size=6, seed=3)


# -----------------------------------------------------------------------------------------
# space files
# -----------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "body, key, words",
    [
        ('[free]\n"hip.mas" = ["8 kg", "14 kg"]\n', 'free."hip.mas"', "unknown parameter path"),
        (
            '[free]\n"legs.left.masses.3.at" = ["0.1 m", "0.9 m"]\n',
            "legs.left.masses.3.at",
            "2 mass(es)",
        ),
        ('[free]\n"hip.mass" = [8, 14]\n', 'free."hip.mass"', "no unit"),
        (
            '[free]\n"legs.right.length" = ["1.05 m", "0.95 m"]\n',
            'free."legs.right.length"',
            "empty range",
        ),
        ('[free]\n"hip.mass" = ["8 kg", "8 kg"]\n', 'free."hip.mass"', "empty range"),
        ('[free]\n"hip.mass" = ["8 m", "9 m"]\n', 'free."hip.mass"', ""),
        (
            '[free]\n"hip.mass" = ["8 kg", "9 kg"]\n[thresholds]\nfoo = "6 %"\n',
            "thresholds.foo",
            "unknown objective",
        ),
        ('[fre]\n"hip.mass" = ["8 kg", "9 kg"]\n', "fre", "unknown key"),
    ],
)
def test_space_file_errors_exit_2_with_one_line(tmp_path, body, key, words):
    space = write(tmp_path / "bad_space.toml", body)
    res = cli("walker", "search", BASE, space, "--out", tmp_path / "o", "--workers", "0")
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("passym: error:")
    assert "bad_space.toml" in lines[0] and key in lines[0] and words in lines[0]
    assert not (tmp_path / "o").exists()


# -----------------------------------------------------------------------------------------
# the known exact match, and the report
# -----------------------------------------------------------------------------------------
def test_grid_finds_the_exact_match_and_reports_it(tmp_path):
    asym = tomllib.loads(ASYM.read_text(encoding="utf-8"))
    L, R = asym["legs"]["left"]["masses"], asym["legs"]["right"]["masses"]
    m_l2 = float(L[1]["mass"].split()[0])
    a_r2 = float(R[1]["at"].split()[0])
    space = write(
        tmp_path / "space.toml",
        f"""
[fixed]
"hip.mass" = "{asym["hip"]["mass"]}"
"legs.left.masses.1.mass" = "{L[0]["mass"]}"
"legs.left.masses.1.at" = "{L[0]["at"]}"
"legs.left.masses.2.at" = "{L[1]["at"]}"
"legs.right.masses.1.mass" = "{R[0]["mass"]}"
"legs.right.masses.1.at" = "{R[0]["at"]}"
"legs.right.masses.2.mass" = "{R[1]["mass"]}"
[free]   # a 3 x 3 grid whose centre is asymmetric.toml
"legs.left.masses.2.mass" = ["{m_l2 - 0.3!r} kg", "{m_l2 + 0.3!r} kg"]
"legs.right.masses.2.at" = ["{a_r2 - 0.05!r} m", "{a_r2 + 0.05!r} m"]
[search]
grid_levels = 3
""",
    )
    out = tmp_path / "grid"
    res = cli(
        "walker",
        "search",
        BASE,
        space,
        "--out",
        out,
        "--method",
        "grid",
        "--chunk-size",
        "4",
        "--workers",
        "0",
        "--json",
    )
    assert res.exit_code == 0, res.output
    summ = json.loads(res.stdout)
    assert summ["total"] == 9 and summ["best"]["index"] == 4
    df = pd.read_parquet(out / "candidates.parquet")
    centre = df[df["index"] == 4].iloc[0]
    assert centre["legs.left.masses.2.mass"] == pytest.approx(m_l2, abs=1e-15)
    assert centre["status"] == "ok" and centre["stable"]
    assert centre["kmc_residual"] < 1e-9
    assert centre["gait_distance"] < 1e-7 and centre["angle_rms"] < 1e-7
    assert abs(centre["walk_d_length_left"]) < 1e-7 and abs(centre["walk_d_length_right"]) < 1e-7
    others = df[df["index"] != 4]
    assert (others["kmc_residual"] > 1e-3).all()
    assert summ["matches"] >= 1
    # the report: the chosen match is the exact one, with a Table 3.5 of zeros
    res = cli("walker", "search-report", out, "--json")
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["chosen"]["index"] == 4 and rep["chosen"]["match"]
    t = rep["table_3_5"]
    assert abs(t["left"]["asymmetry"]) < 1e-7 and abs(t["right"]["asymmetry"]) < 1e-7
    assert 4 in rep["pareto"]
    for name in ("pareto.png", "fig3_9_overlay.png", "match.toml", "report.json"):
        assert (out / "report" / name).stat().st_size > 0
    assert load_walker(out / "report" / "match.toml").hip_mass == pytest.approx(11.0)


# -----------------------------------------------------------------------------------------
# symmetrize
# -----------------------------------------------------------------------------------------
LIGHT = """
name = "lighter right leg (a prosthesis)"
slope = "3 deg"
[hip]
mass = "10 kg"
[legs.left]
length = "1 m"
masses = [ { mass = "3 kg", at = "0.25 m" }, { mass = "2 kg", at = "0.75 m" } ]
[legs.right]
length = "1 m"
masses = [ { mass = "3 kg", at = "0.25 m" }, { mass = "1.2 kg", at = "0.8 m" } ]
"""


def test_symmetrize_a_lighter_leg_with_the_mass_the_algebra_says(tmp_path):
    walker = write(tmp_path / "light.toml", LIGHT)
    # by hand: the right leg lacks S1 = 2*0.75 - 1.2*0.8 = 0.54 kg m and
    # S2 = 2*0.75^2 - 1.2*0.8^2 = 0.357 kg m^2; one mass m at a supplies both when
    # m a = 0.54 and m a^2 = 0.357: a = 0.357/0.54 = 0.6611 m, m = 0.54^2/0.357 = 0.8168 kg
    # (the least mass that can, by Cauchy-Schwarz)
    dS1, dS2 = 2 * 0.75 - 1.2 * 0.8, 2 * 0.75**2 - 1.2 * 0.8**2
    m_hand, a_hand = dS1**2 / dS2, dS2 / dS1
    out = tmp_path / "sym"
    res = cli(
        "walker",
        "symmetrize",
        walker,
        "--add",
        "right:0.1 m..0.9 m",
        "--max-added",
        "2 kg",
        "--out",
        out,
        "--json",
    )
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    assert abs(d["before"]["asym_length"]) > 0.01 and abs(d["before"]["asym_time"]) > 0.01
    best = d["options"][d["best"] - 1]
    assert best["kind"] == "exact" and best["stable"]
    assert abs(best["asymmetry"]["length"]) < 1e-3 and abs(best["asymmetry"]["time"]) < 1e-3
    (added,) = best["added"]
    assert added["side"] == "right"
    assert added["mass"] == pytest.approx(m_hand, rel=1e-9)
    assert added["at"] == pytest.approx(a_hand, rel=1e-9)
    assert max(best["conditions_after"].values()) < 1e-9
    assert any("adding mass only increases S1 and S2" in n for n in d["analysis"])
    w = load_walker(out / f"option_{d['best']}.toml")
    assert w.right.mass == pytest.approx(4.2 + m_hand, rel=1e-9)
    # masses allowed only on the (heavier) left leg cannot fix it: said, and not symmetric
    res = cli(
        "walker",
        "symmetrize",
        walker,
        "--add",
        "left:0.1 m..0.9 m",
        "--max-added",
        "2 kg",
        "--out",
        tmp_path / "sym2",
        "--json",
    )
    assert res.exit_code == 0, res.output
    d2 = json.loads(res.stdout)
    assert d2["best"] is None
    assert not any(o["kind"] == "exact" for o in d2["options"])
    assert any("left leg" in n and "cannot make the legs equal" in n for n in d2["analysis"])


def test_symmetrize_option_errors(tmp_path):
    walker = write(tmp_path / "light.toml", LIGHT)
    for args, words in (
        (["--add", "middle:0.1 m..0.9 m"], "side must be"),
        (["--add", "right:0.1..0.9 m"], "no unit"),
        (["--add", "right:0.1 m..0.9 m", "--max-added", "-1 kg"], "positive"),
        (["--add", "right:0.1 m..0.9 m", "--leg-length", "right:3 cm..-3 cm"], "empty range"),
    ):
        res = cli("walker", "symmetrize", walker, *args, "--out", tmp_path / "x")
        assert res.exit_code == 2, (args, res.output)
        assert len(res.stderr.strip().splitlines()) == 1 and words in res.stderr


@pytest.mark.slow
def test_symmetrize_needs_both_legs_when_the_light_leg_lacks_mass_near_the_hip(tmp_path):
    # right shank 1.5 kg at 0.85 m instead of 2 kg at 0.75 m: the right leg lacks
    # (S1, S2) = (0.225 kg m, 0.04125 kg m^2), which one mass supplies only at
    # S2/S1 = 0.183 m from the hip; with right masses allowed only from 0.3 m, the left leg
    # must get some S2 too (a mass far out), the right one a mass near its hip
    walker = write(
        tmp_path / "near.toml",
        LIGHT.replace('{ mass = "1.2 kg", at = "0.8 m" }', '{ mass = "1.5 kg", at = "0.85 m" }'),
    )
    res = cli(
        "walker",
        "symmetrize",
        walker,
        "--add",
        "left:0.1 m..0.9 m",
        "--add",
        "right:0.3 m..0.9 m",
        "--max-added",
        "3 kg",
        "--out",
        tmp_path / "s",
        "--json",
    )
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    assert any("outside the allowed positions" in n for n in d["analysis"])
    exact = [o for o in d["options"] if o["kind"] == "exact"]
    assert exact and {a["side"] for a in exact[0]["added"]} == {"left", "right"}
    # by hand: a right mass m at b and a left mass n at a: m b - n a = 0.225,
    # m b^2 - n a^2 = 0.04125, so m = (0.225 a - 0.04125)/(b (a - b)),
    # n = (0.225 b - 0.04125)/(a (a - b)); the total falls as a grows (a = 0.9 m, the end
    # of the range) and is least where d(m + n)/db = 0
    from scipy.optimize import minimize_scalar

    N1, N2, a = 0.225, 0.04125, 0.9
    total = minimize_scalar(
        lambda b: (N1 * a - N2) / (b * (a - b)) + (N1 * b - N2) / (a * (a - b)),
        bounds=(0.3, 0.89),
        method="bounded",
        options={"xatol": 1e-10},
    )
    assert exact[0]["total_added"] == pytest.approx(total.fun, rel=1e-6)
    left = next(x for x in exact[0]["added"] if x["side"] == "left")
    right = next(x for x in exact[0]["added"] if x["side"] == "right")
    assert left["at"] == pytest.approx(0.9) and right["at"] == pytest.approx(total.x, abs=1e-4)
    assert abs(exact[0]["asymmetry"]["length"]) < 1e-6 and exact[0]["stable"]


# -----------------------------------------------------------------------------------------
# the library face: packages, results, one eq. 3.29
# -----------------------------------------------------------------------------------------
#: public names of the single-module search.py / symmetrize.py that code and docs import
OLD_SEARCH_NAMES = (
    "BatchCycles Chunk Reference SearchConfig SearchSummary SerialRunner Runner Call "
    "batch_cycles candidate_unit chunk_path cma_optimizer columns default_population "
    "evaluate_chunk evaluate_points fitness load_results manifest matches objective_frame "
    "objective_values pareto_front plan read_chunk reference_gait resolve_config run_id_of "
    "run_search write_chunk FORMAT STATUSES PENALTY UNITS DEFAULTS NEWTON_TOL NEWTON_RTOL "
    "NEWTON_MAX_ITER WALK_STEPS SAMPLES STEP_TIME_LIMIT FLOAT_COLUMNS INT_COLUMNS "
    "BOOL_COLUMNS STR_COLUMNS"
).split()
OLD_SYMMETRIZE_NAMES = (
    "AddRange Added LiftRange SymOption SymmetrizeResult parse_add parse_lift symmetrize "
    "with_additions SYM_TOL SOLVE_TOL LP_GRID"
).split()


def test_every_public_name_resolves_at_its_old_address():
    # the modules themselves: `import passym.walkers.symmetrize as m` would give the function
    # that passym.walkers exports under the module's name
    search = importlib.import_module("passym.walkers.search")
    space = importlib.import_module("passym.walkers.space")
    symmetrize = importlib.import_module("passym.walkers.symmetrize")

    for mod, old in ((search, OLD_SEARCH_NAMES), (symmetrize, OLD_SYMMETRIZE_NAMES)):
        assert set(old) <= set(mod.__all__)
        for name in mod.__all__:
            assert getattr(mod, name) is not None, name
    for name in space.__all__:
        assert getattr(space, name) is not None, name
    from passym.walkers.distributed import DaskRunner
    from passym.walkers.search.dask_runner import DaskRunner as same

    assert DaskRunner is same


def test_statuses_are_str_enums_equal_to_their_strings():
    from passym.walkers.symmetrize import OptionKind, SymmetrizeStatus

    assert S.STATUSES == ("ok", "fell", "no cycle", "invalid")
    assert [str(s) for s in S.CandidateStatus] == list(S.STATUSES)
    assert S.CandidateStatus.NO_CYCLE == "no cycle"
    assert {str(k) for k in OptionKind} == {"exact", "steps", "closest"}
    assert SymmetrizeStatus.NO_OPTION == "no option"


def test_search_results_are_results_with_one_row_per_candidate(tmp_path):
    space = write(tmp_path / "space.toml", SMALL_SPACE)
    out = tmp_path / "run"
    summ = serial_run(out, space, method="sobol", budget=6, chunk_size=4, seed=3)
    res = S.load_results(out)
    frame = res.to_frame()
    assert len(frame) == 6 and list(frame["index"]) == list(range(6))
    d = res.to_dict()
    assert d["finished"] == d["planned"] == 6 and sum(d["counts"].values()) == 6
    assert d["counts"] == {k: v for k, v in summ.counts.items() if k != "stable"}
    assert d["stable"] == summ.counts["stable"] and d["matches"] == summ.matches
    assert json.loads((out / "summary.json").read_text(encoding="utf-8")) == json.loads(
        json.dumps(summ.to_dict())
    )
    for obj in (res, summ, S.reference_gait(load_walker(BASE))):
        text = repr(obj)
        assert text.startswith(type(obj).__name__ + "(") and len(text) < 400
    review = S.review_search(out, top=3)
    rd = review.to_dict()
    assert len(rd["best"]) == 3 and rd["finished"] == 6
    assert rd["chosen"]["index"] == int(review.row["index"])
    sp = load_space(space, load_walker(BASE))
    assert sp.to_frame()["path"].tolist() == sp.names
    assert sp.to_dict()["parameters"] == sp.describe()


def test_ten_step_table_is_eq_3_29_of_the_walks_mean_steps():
    base = load_walker(BASE)
    asym = load_walker(ASYM)
    ref = S.reference_gait(base)
    walks = S.ten_steps(base, asym, ref)
    for side in ("left", "right"):
        row = walks.side(side)
        a = float(np.mean(walks.base.lengths(side)))
        b = float(np.mean(walks.match.lengths(side)))
        assert row["base_m"] == a and row["match_m"] == b
        assert row["asymmetry"] == pytest.approx((a - b) / (0.5 * (a + b)), rel=1e-12, abs=1e-15)
    t = walks.to_dict()
    assert t["thesis_percent"] == {"left": 2.5, "right": 9.5}


def test_batch_cycles_asymmetry_is_left_minus_right_over_the_mean():
    from passym.walkers.stride_newton import batch_cycles

    w = load_walker(ASYM)
    ref = S.reference_gait(load_walker(BASE))
    bc = batch_cycles([w], ref.x, ref.t_max)
    assert bc.converged[0]
    (L_r, L_l), (T_r, T_l) = bc.length[0], bc.time[0]
    al, at = bc.asymmetry(0)
    assert al == pytest.approx((L_l - L_r) / (0.5 * (L_l + L_r)), rel=1e-12, abs=1e-15)
    assert at == pytest.approx((T_l - T_r) / (0.5 * (T_l + T_r)), rel=1e-12, abs=1e-15)
    assert bc.summary() == {"walkers": 1, "converged": 1}
