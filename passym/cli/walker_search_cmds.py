"""Walker search commands (walker_search_cmds): ``passym walker search``, ``search-report``
and ``symmetrize``; they register on :data:`passym.cli.walker_app.walker_app`.

* ``search BASE.toml SPACE.toml --out results/``: brute-force (grid, random, Sobol) or CMA-ES
  search for physically different walkers that walk like BASE (thesis §3.2.2), in chunks on
  a Dask cluster, restartable with ``--resume`` (:mod:`passym.walkers.search`);
* ``search-report results/``: the best candidates, a Pareto view (KMC residual vs gait
  distance), a Table 3.5-like comparison and a Fig 3.9-like joint-angle overlay of the chosen
  match;
* ``symmetrize WALKER.toml --add "right:0.1 m..0.9 m"``: added point masses (and a shoe
  lift) that make the left and right steps equal (:mod:`passym.walkers.symmetrize`).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich import box
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table
from rich.text import Text

from ..core.errors import InputError
from ..core.files import write_atomic
from ..walkers.constants import LEFT, RIGHT
from .app import console, handle_errors, print_json, walker_app

if TYPE_CHECKING:
    from ..walkers.kneed.model import KneedWalker
    from ..walkers.search import Chunk
    from ..walkers.space import Space

err_console = Console(stderr=True)


# =========================================================================================
# search
# =========================================================================================
class _RateColumn(ProgressColumn):
    """Candidates per second computed in this session."""

    def render(self, task: Task) -> Text:
        rate = task.fields.get("rate")
        return Text("" if not rate else f"{rate:.1f} cand/s", style="progress.data.speed")


@walker_app.command("search")
@handle_errors
def search_cmd(
    base: Path = typer.Argument(..., help="Base walker file (TOML with units)."),
    space: Path = typer.Argument(
        ..., help="Search space file (SPACE.toml, see passym.walkers.space)."
    ),
    out: Path = typer.Option(
        ...,
        "--out",
        help="Results folder (chunks/, candidates.parquet, search.json, summary.json).",
    ),
    budget: int | None = typer.Option(
        None,
        "--budget",
        help="Number of candidates "
        "(default: the space file's, else 256; a grid stops "
        "at its size).",
    ),
    method: str | None = typer.Option(
        None,
        "--method",
        help="grid | random | sobol | cmaes (default: the space file's, else sobol).",
    ),
    chunk_size: int | None = typer.Option(
        None,
        "--chunk-size",
        help="Candidates per chunk file/task (default budget/8 within 16..256).",
    ),
    seed: int | None = typer.Option(None, "--seed", help="Seed of the candidates (default 0)."),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="Address of an existing Dask scheduler, e.g. tcp://host:8786."
    ),
    workers: int | None = typer.Option(
        None,
        "--workers",
        help="Worker processes of the "
        "local Dask cluster (default: the CPUs; 0 runs in "
        "this process without Dask).",
    ),
    resume: bool = typer.Option(
        False,
        "--resume",
        help="Finish an interrupted search in OUT: "
        "keep its finished chunks, compute only the missing ones.",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Search for physically different walkers that walk like BASE (thesis §3.2.2).

    Each candidate gets its KMC residual against BASE, its limit cycle (Newton from BASE's
    gait), Floquet multipliers, a gait distance (step lengths and times per side, joint-angle
    RMS over a stride) and BASE's ten-step comparison (Table 3.5). Chunks are written
    atomically: kill the run at any moment and --resume it; the dataset is the same.
    """
    from ..walkers.kneed.io import load_any_walker
    from ..walkers.kneed.model import KneedWalker
    from ..walkers.search import search_walkers

    base_walker = load_any_walker(base)
    if isinstance(base_walker, KneedWalker):
        _search_kneed(base_walker, space, out, budget, method, seed, json_out)
        return
    for name, v, lo in (
        ("--budget", budget, 1),
        ("--chunk-size", chunk_size, 1),
        ("--seed", seed, 0),
        ("--workers", workers, 0),
    ):
        if v is not None and v < lo:
            raise InputError(name, "", f"must be a whole number >= {lo}, got {v}")
    if scheduler and workers is not None:
        raise InputError(
            "--workers",
            "",
            "give --scheduler or --workers, not both (the scheduler's workers are its own)",
        )
    progress = Progress(
        TextColumn("[bold]search[/]"),
        BarColumn(),
        MofNCompleteColumn(),
        _RateColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        TimeElapsedColumn(),
        console=err_console,
        transient=False,
    )
    state = _ProgressState()

    def on_start(done: int, total: int) -> None:
        progress.start()
        state.task = progress.add_task("search", total=total, completed=done, rate=None)
        state.t0 = time.perf_counter()

    def on_chunk(chunk: Chunk, rows: int) -> None:
        state.new += rows
        dt = time.perf_counter() - state.t0
        if state.task is not None:  # on_start comes first
            progress.update(state.task, advance=rows, rate=state.new / dt if dt > 0 else None)

    try:
        run = search_walkers(
            base,
            space,
            out,
            method=method,
            budget=budget,
            chunk_size=chunk_size,
            seed=seed,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            progress=lambda msg: err_console.print(msg, highlight=False),
            on_start=on_start,
            on_chunk=on_chunk,
        )
    finally:
        if state.task is not None:
            progress.stop()
    data = run.to_dict()
    if json_out:
        print_json(data)
        return
    _print_summary(data)


def _search_kneed(
    base: KneedWalker,
    space_file: Path,
    out: Path,
    budget: int | None,
    method: str | None,
    seed: int | None,
    json_out: bool,
) -> None:
    """``walker search`` with a kneed BASE: in this process, all candidates in memory."""
    from ..core.files import write_atomic
    from ..walkers.search.kneed import search_kneed
    from ..walkers.space import load_space

    sp = load_space(space_file, base)
    method = method or sp.search.get("method", "sobol")
    if method not in ("grid", "random", "sobol"):
        raise InputError(
            "--method", "", f"a kneed search takes grid, random or sobol, got {method!r}"
        )
    budget = budget if budget is not None else sp.search.get("budget", 32)
    seed = seed if seed is not None else sp.search.get("seed", 0)
    if budget < 1 or seed < 0:
        raise InputError("--budget/--seed", "", "need --budget >= 1 and --seed >= 0")
    levels = (sp.search["grid_levels"],) * sp.dim if "grid_levels" in sp.search else ()
    with Progress(TextColumn("[bold]kneed search[/]"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=err_console, transient=True,
                  disable=json_out) as prog:  # fmt: skip
        task = prog.add_task("search", total=budget)
        try:
            res = search_kneed(
                base, sp, method=method, budget=budget, seed=seed, grid_levels=levels,
                progress=lambda k, n: prog.update(task, completed=k, total=n),
            )  # fmt: skip
        except ValueError as exc:
            raise InputError(str(space_file), "", str(exc)) from None
    out.mkdir(parents=True, exist_ok=True)
    data = res.to_dict()
    files = {
        "json": str(write_atomic(out / "kneed_search.json", json.dumps(data, indent=2))),
        "csv": str(write_atomic(out / "candidates.csv", res.frame.to_csv(index=False))),
    }
    data = {"base": str(base.name), **data, "files": files}
    if json_out:
        print_json(data)
        return
    b = data["best"]
    console.print(
        f"kneed search ({method}, seed {seed}): {data['total']} candidates, "
        f"{len(data['matches'])} match(es) {data['matches'][:10]}; best #{b['index']} "
        f"(KMC residual {_pct(b.get('kmc_residual'))}, gait distance {_pct(b.get('gait_distance'))})",
        highlight=False,
    )
    for f in files.values():
        console.print(f"written {f}", highlight=False)


def _pct(v: Any) -> str:
    return "-" if v is None else f"{100 * v:.3g} %"


@dataclass
class _ProgressState:
    """The search's progress bar task, its start time (s) and candidates computed since."""

    task: TaskID | None = None
    t0: float = 0.0
    new: int = 0


def _print_summary(d: dict[str, Any]) -> None:
    c = d["config"]
    console.print(
        f"search {d['run_id']} ({c['method']}, seed {c['seed']}, {d['total']} "
        f"candidates in chunks of {c['chunk_size']}) on {d['runner']}",
        highlight=False,
    )
    console.print(
        f"reused {d['reused']} finished, computed {d['computed']} in "
        f"{d['seconds']:.1f} s ({d['rate']:.1f} candidates/s)"
        + (f"; {d['redone_bad']} damaged chunk file(s) redone" if d["redone_bad"] else ""),
        highlight=False,
    )
    cnt = d["counts"]
    console.print(
        f"status: {cnt['ok']} with a gait ({cnt['stable']} stable), {cnt['fell']} "
        f"fell, {cnt['no cycle']} no cycle, {cnt['invalid']} invalid; "
        f"{d['matches']} match(es) within the thresholds",
        highlight=False,
    )
    b = d["best"]
    if b:
        params = ", ".join(f"{k} = {v:.6g}" for k, v in b["parameters"].items())
        console.print(
            f"best: candidate {b['index']} ({params}): KMC residual "
            f"{_p(b['kmc_residual'])}, gait distance {_p(b['gait_distance'])}, "
            f"{'stable' if b['stable'] else 'unstable'}",
            highlight=False,
        )
    console.print(
        f"written {d['files']['candidates']} (all rows), {d['files']['chunks']}/", highlight=False
    )


def _p(v: float | None) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{100 * v:.3g} %"


# =========================================================================================
# search-report
# =========================================================================================
@walker_app.command("search-report")
@handle_errors
def search_report_cmd(
    results: Path = typer.Argument(..., help="Results folder of `passym walker search`."),
    top: int = typer.Option(10, "--top", help="How many of the best candidates to list."),
    index: int | None = typer.Option(
        None, "--index", help="Candidate to compare in detail (default: the best match)."
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="Folder for the figures, the "
        "match's walker file and report.json (default "
        "RESULTS/report).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Best candidates, Pareto view (KMC residual vs gait distance), a Table 3.5-like
    comparison and a Fig 3.9-like joint-angle overlay of the chosen match."""
    from ..plots.chains import to_png
    from ..plots.walker_maps import pareto_figure
    from ..plots.walkers import joint_angle_overlay
    from ..walkers.gait import sample_walk
    from ..walkers.io import save_walker
    from ..walkers.search import pareto_rows, review_search

    review = review_search(results, top=top, index=index)
    out = out or (results / "report")
    res, row, cand = review.results, review.row, review.candidate
    figs: dict[str, str] = {}
    fig = pareto_figure(
        res.frame,
        res.space,
        pareto_rows(res.frame)[1],
        review.chosen if row["status"] == "ok" else None,
    )
    figs["pareto"] = str(write_atomic(out / "pareto.png", to_png(fig, dpi=110)))
    if review.walks is not None:
        fig = joint_angle_overlay(
            res.base,
            sample_walk(res.base, review.walks.base),
            cand,
            sample_walk(cand, review.walks.match),
            title=f"Fig 3.9-like: base (solid) vs candidate "
            f"{int(row['index'])} (dashed), ten steps",
        )
        figs["overlay"] = str(write_atomic(out / "fig3_9_overlay.png", to_png(fig, dpi=110)))
    man = res.manifest
    wpath = save_walker(
        cand,
        out / "match.toml",
        comment=(
            f"candidate {int(row['index'])} of passym walker search {man['run_id']} "
            f"(base {man.get('base_file') or res.base.name}, space {man.get('space_file')})\n"
            f"KMC residual {row['kmc_residual']:.6g}, gait distance {row['gait_distance']:.6g}, "
            f"status {row['status']}, {'stable' if row['stable'] else 'not stable'}"
        ),
    )
    figs["match_walker"] = str(wpath)
    report = out / "report.json"
    write_atomic(report, json.dumps(replace(review, files=figs).to_dict(), indent=2) + "\n")
    data = replace(review, files={**figs, "report": str(report)}).to_dict()
    if json_out:
        print_json(data)
        return
    _print_report(data, res.space)


def _print_report(d: dict[str, Any], space: Space) -> None:
    c = d["counts"]
    console.print(
        f"search {d['run_id']}: {d['finished']} of {d['planned']} candidates "
        f"finished; {c['ok']} with a gait ({d['stable']} stable), {c['fell']} fell, "
        f"{c['no cycle']} no cycle, {c['invalid']} invalid; {d['matches']} "
        f"match(es) (stable, "
        + ", ".join(f"{k} <= {100 * v:.3g} %" for k, v in d["thresholds"].items())
        + ")",
        highlight=False,
    )
    t = Table(title=f"best {len(d['best'])} candidates", box=box.SIMPLE_HEAD)
    for col in ("#", "match", "status", "KMC resid.", "gait dist.", "max |λ|", "asym L", "asym T"):
        t.add_column(col, justify="right")
    for r in d["best"]:
        t.add_row(
            str(r["index"]),
            "yes" if r["match"] else "",
            r["status"]
            + ("" if r["status"] != "ok" else (" stable" if r["stable"] else " unstable")),
            _p(r["kmc_residual"]),
            _p(r["gait_distance"]),
            "-" if r["max_multiplier"] is None else f"{r['max_multiplier']:.3g}",
            _p(r["asym_length"]),
            _p(r["asym_time"]),
        )
    console.print(t)
    shown = d["best"][:5]
    pt = Table(title="their parameters (SI)", box=box.SIMPLE_HEAD)
    pt.add_column("parameter")
    for r in shown:
        pt.add_column(f"#{r['index']}", justify="right")
    for n in space.names:
        pt.add_row(n, *[f"{r['parameters'][n]:.5g}" for r in shown])
    console.print(pt)
    console.print(
        f"Pareto front (KMC residual vs gait distance): candidates "
        f"{', '.join(map(str, d['pareto'])) or 'none'}",
        highlight=False,
    )
    t35 = d["table_3_5"]
    ch = d["chosen"]
    console.print(
        f"chosen: candidate {ch['index']} ({'a match' if ch['match'] else 'not a match'})",
        highlight=False,
    )
    if t35:
        tt = Table(
            title="Table 3.5-like: base vs chosen match, ten steps from the base gait",
            box=box.SIMPLE_HEAD,
        )
        for col in ("", "base (m)", "match (m)", "asymmetry (eq. 3.29)", "thesis"):
            tt.add_column(col, justify="right")
        for side in (LEFT, RIGHT):
            r = t35[side]
            tt.add_row(
                f"{side} step length",
                _f(r["base_m"]),
                _f(r["match_m"]),
                _p(r["asymmetry"]),
                f"{t35['thesis_percent'][side]:g} %",
            )
        console.print(tt)
        if t35["match_fell"]:
            console.print(
                f"note: the match falls within ten steps ({t35['match_fall_reason']})",
                highlight=False,
            )
    for n in d["notes"]:
        console.print(f"note: {n}", highlight=False)
    for v in d["files"].values():
        console.print(f"written {v}", highlight=False)


def _f(v: float | None) -> str:
    return "-" if v is None else f"{v:.5f}"


# =========================================================================================
# symmetrize
# =========================================================================================
@walker_app.command("symmetrize")
@handle_errors
def symmetrize_cmd(
    walker_file: Path = typer.Argument(..., help="Asymmetric walker file (TOML with units)."),
    add: list[str] = typer.Option(
        [],
        "--add",
        help="Where masses may be added, "
        '"SIDE:LOW..HIGH" from the hip, e.g. "right:0.1 m..0.9 '
        'm" (repeatable: one mass per range; compass-gait walkers, needed there).',
    ),
    max_added: str | None = typer.Option(
        None,
        "--max-added",
        help='Most mass to add in all, e.g. "2 kg" (default: the heavier leg\'s mass).',
    ),
    leg_length: list[str] = typer.Option(
        [],
        "--leg-length",
        help="Allowed leg-length change "
        '(shoe lift), "SIDE:LOW..HIGH", e.g. '
        '"right:-3 cm..+3 cm" (repeatable).',
    ),
    out: Path = typer.Option(
        ..., "--out", help="Folder for the options' walker files and symmetrize.json."
    ),
    side: str | None = typer.Option(
        None, "--side", help="Kneed walkers: the leg to change (default: the lighter one)."
    ),
    max_mass: str = typer.Option("0.5 kg", "--max-mass", help="Kneed: heaviest added mass."),
    max_lift: str = typer.Option("5 cm", "--max-lift", help="Kneed: highest shoe lift."),
    lift_mass: str = typer.Option("0 kg", "--lift-mass", help="Kneed: the shoe lift's mass."),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Added point masses (least mass first) and optionally a shoe lift that make the left
    and right steps equal in length and time with a stable gait; with what the algebra says
    (equal L, S1, S2 per leg make a walker walk exactly symmetrically). Kneed walkers: which
    of the prosthetist's levers (thigh mass, shank mass, knee height, shoe lift, foot radius) do it."""
    from ..walkers.kneed.io import load_any_walker
    from ..walkers.kneed.model import KneedWalker
    from ..walkers.symmetrize import symmetrize_file

    any_walker = load_any_walker(walker_file)
    if isinstance(any_walker, KneedWalker):
        _symmetrize_kneed(any_walker, walker_file, out, side, (max_mass, max_lift, lift_mass),
                          json_out)  # fmt: skip
        return
    if not add:
        raise InputError("--add", "", 'give where masses may be added, e.g. "right:0.1 m..0.9 m"')

    run = symmetrize_file(walker_file, add, out, max_added=max_added, leg_length=leg_length)
    res = run.result
    data = run.to_dict()
    if json_out:
        print_json(data)
        return
    b = res.before
    name = res.walker.name or walker_file
    if b["gait"]:
        console.print(
            f"{name}: asymmetry before {_p(b['asym_length'])} step length, "
            f"{_p(b['asym_time'])} step time ({'stable' if b['stable'] else 'unstable'} gait)",
            highlight=False,
        )
    else:
        console.print(f"{name}: no gait before ({b['note']})", highlight=False)
    for n in res.analysis:
        console.print(f"algebra: {n}", highlight=False)
    t = Table(title="options (least added mass first)", box=box.SIMPLE_HEAD)
    cols = (
        "#",
        "kind",
        "added: kg @ m from hip",
        "lift (cm)",
        "asym L (%)",
        "asym T (%)",
        "stable",
    )
    for col in cols:
        left = col.startswith("added") or col == "kind"
        t.add_column(col, justify="left" if left else "right", no_wrap=not left)
    for k, o in enumerate(res.options, start=1):
        t.add_row(
            str(k),
            o.kind,
            ", ".join(f"{a.mass:.4g} @ {a.at:.4g} {a.side}" for a in o.added) or "-",
            ", ".join(f"{s} {v * 100:+.3g}" for s, v in o.lift.items()) or "-",
            f"{100 * o.asym_length:.3g}" if o.gait else "-",
            f"{100 * o.asym_time:.3g}" if o.gait else "-",
            ("yes" if o.stable else "no") if o.gait else "no gait",
        )
    console.print(t)
    for k, o in enumerate(res.options, start=1):
        console.print(f"why {k}: {o.explanation}", highlight=False)
    console.print(res.message, highlight=False)
    for f in data["files"]:
        console.print(f"written {f}", highlight=False)


def _symmetrize_kneed(
    walker: KneedWalker,
    file: Path,
    out: Path,
    side: str | None,
    limits: tuple[str, str, str],
    json_out: bool,
) -> None:
    """``walker symmetrize`` of a kneed walker file: one verified option per lever."""
    from ..core.files import write_atomic
    from ..core.units import to_si
    from ..walkers.kneed.symmetrize import symmetrize_kneed

    if side is not None and side not in ("left", "right"):
        raise InputError("--side", "", f"must be left or right, got {side!r}")
    names = ("--max-mass", "--max-lift", "--lift-mass")
    kinds = ("mass", "length", "mass")
    mm, ml, lm = (
        to_si(v, k, source=n, field="") for v, k, n in zip(limits, kinds, names, strict=True)
    )
    for n, v in zip(names, (mm, ml, lm), strict=True):
        if not v >= 0:
            raise InputError(n, "", f"must not be negative, got {v!r}")
    res = symmetrize_kneed(walker, side=side, max_mass=mm, max_lift=ml, lift_mass=lm)
    out.mkdir(parents=True, exist_ok=True)
    path = write_atomic(out / "symmetrize.json", json.dumps(res.to_dict(), indent=2))
    data = {"file": str(file), **res.to_dict(), "files": [str(path)]}
    if json_out:
        print_json(data)
        return
    t = Table(title="levers (each alone)", box=box.SIMPLE_HEAD)
    for col in ("lever", "values", "asym L", "asym T", "equal L", "equal T", "stable"):
        t.add_column(col)
    for o in res.options:
        t.add_row(
            o.lever.name,
            ", ".join(f"{p} {v:.4g}" for p, v in zip(o.lever.params, o.values, strict=True)),
            f"{o.asym_length:+.2e}", f"{o.asym_time:+.2e}",
            "yes" if o.equal_lengths else "no", "yes" if o.equal_times else "no",
            "yes" if o.stable else "no",
        )  # fmt: skip
    console.print(t)
    console.print(res.message, highlight=False)
    console.print(f"written {path}", highlight=False)
