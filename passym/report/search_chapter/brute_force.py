"""Section 1 of the search chapter: the brute-force search on a local Dask cluster."""

from __future__ import annotations

import shutil
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from ...walkers.io import save_walker
from ...walkers.model import LEFT, RIGHT, Walker
from ...walkers.paths import SI_UNITS, path_kind
from ...walkers.published import PRINTED_TABLE_3_5
from ..cells import computed, percent
from ..html import Cell, Markup, Section, code, para
from ..html import units as units_line
from ..table_3_5 import ours_row, table_3_5
from .common import (
    CHUNK,
    EXAMPLES,
    METHOD,
    SEARCH_CLI,
    SEED,
    STEPS,
    TOP,
    Out,
    as_float,
)
from .exact import exact_match_section

__all__ = ["section_search"]


def _run_search(
    out: Out, base: Walker, space: Any, budget: int, workers: int
) -> tuple[Any, str, Path]:
    from ...walkers import search as S

    run_dir = out.dir / "run"
    if run_dir.exists():  # a fresh run each build (our own folder)
        shutil.rmtree(run_dir)
    cfg = S.resolve_config(space, method=METHOD, budget=budget, chunk_size=CHUNK, seed=SEED)
    if workers > 0:
        out.progress(f"search: starting a local Dask cluster ({workers} workers)")
    runner = S.make_runner(max(workers, 0), None)
    done = {"n": 0}

    def on_chunk(_chunk: Any, rows: int) -> None:
        done["n"] += rows
        if done["n"] % (8 * CHUNK) < rows or done["n"] == cfg.budget:
            out.progress(f"search: {done['n']}/{cfg.budget} candidates")

    try:
        summary = S.run_search(
            base,
            space,
            run_dir,
            cfg,
            runner=runner,
            base_file="passym/examples/walkers/base.toml",
            space_file="passym/examples/walkers/space.toml",
            on_chunk=on_chunk,
        )
        description = str(getattr(runner, "description", ""))
    finally:
        runner.close()
    for p in sorted((run_dir / "chunks").glob("chunk_*.parquet")):
        out.record(p)
    for name in ("search.json", "candidates.parquet", "summary.json"):
        if (run_dir / name).exists():
            out.record(run_dir / name)
    return summary, description, run_dir


def _space_rows(space: Any) -> list[list[object]]:
    rows: list[list[object]] = []
    for p in space.describe():
        rows.append([p["path"], "free", p["lower"], p["upper"], p["unit"]])
    for path, v in space.fixed.items():
        rows.append([path, "fixed", v, v, SI_UNITS[path_kind(path)]])
    return rows


def section_search(
    out: Out, base: Walker, exact: Walker, budget: int, workers: int
) -> tuple[Section, dict[str, Any]]:
    """Run the brute-force search and report it (thesis §3.2.2).

    Parameters
    ----------
    out : Out
    base : passym.walkers.model.Walker
        The symmetric base walker (``base.toml``).
    exact : passym.walkers.model.Walker
        An exact asymmetric match of ``base`` (``asymmetric.toml``), for comparison.
    budget : int
        Number of candidates searched.
    workers : int
        Dask worker processes (0: run in this process).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its JSON-ready summary (candidate counts, the chosen match and
        its Table 3.5 asymmetries, timings in s).
    """
    from ...plots.walker_maps import pareto_figure
    from ...plots.walkers import joint_angle_overlay
    from ...walkers import search as S
    from ...walkers.gait import sample_walk
    from ...walkers.space import load_space

    space = load_space(EXAMPLES / "space.toml", base)
    thr = dict(space.thresholds)
    t0 = time.perf_counter()
    summary, runner_desc, run_dir = _run_search(out, base, space, budget, workers)
    search_s = time.perf_counter() - t0
    results = S.load_results(run_dir)
    man, df = results.manifest, results.frame
    n = len(df)
    obj = S.objective_frame(df)
    ok = (df["status"] == "ok").to_numpy(bool)
    stable = ok & df["stable"].astype(bool).to_numpy()
    in_kmc = (obj["kmc"] <= thr.get("kmc", 0.06)).to_numpy()
    in_gait = (obj["gait"] <= thr.get("gait", 0.06)).to_numpy()
    matched = S.matches(df, space)
    counts = {s: int((df["status"] == s).sum()) for s in S.STATUSES}

    sec = Section("Brute-force search on a local Dask cluster (thesis §3.2.2)", id="search-brute")
    sec.add(
        units_line(
            "parameters in SI (kg, m); KMC residual = largest relative difference "
            "of a candidate's walker KMCs from base.toml's (fraction); gait distance "
            "= largest relative difference of step lengths/times per side and of the "
            "joint angles' RMS over a stride from base.toml's gait (fraction); "
            "asymmetries in % (thesis eq. 3.29); time in s."
        )
    )
    cfg = summary.config
    sec.add(
        para(
            Markup(
                f"The thesis searched by brute force for asymmetric walkers that walk like its "
                f"symmetric one. Here {code('passym.walkers.search.run_search')} evaluates "
                f"<b>{n}</b> {cfg['method']} candidates (seed {cfg['seed']}, chunks of "
                f"{cfg['chunk_size']}) of the bundled {code('space.toml')} around {code('base.toml')} "
                f"on {runner_desc or 'a runner'} in {summary.seconds:.1f} s "
                f"({summary.rate:.0f} candidates/s; {search_s:.1f} s with the cluster's start). "
                f"Each candidate: its walker KMC residual, ten steps from the base gait, its own "
                f"limit cycle (Newton) with Floquet multipliers, and its gait distance. A <b>match</b> "
                f"is a stable candidate within the thesis's threshold, "
                + ", ".join(f"{k} ≤ {100 * v:g} %" for k, v in thr.items())
                + ". "
                f"The budget is kept to about a minute on 2 cores; a bigger run is "
                f"{code(SEARCH_CLI)} "
                f"(restartable with {code('--resume')}; {code('--scheduler tcp://host:8786')} for a "
                f"cluster; {code('--method cmaes')} is the space file's default and homes in on the "
                f"exact match), then {code('passym walker search-report results/')}."
            )
        )
    )
    sec.add(
        out.table(
            "search_space.csv",
            ["parameter", "role", "low", "high", "unit"],
            _space_rows(space),
            caption="The search space (space.toml; everything else as base.toml)",
        )
    )
    crow = [
        ["candidates evaluated", computed(n), ""],
        ["with a gait (status ok)", computed(counts["ok"]), ""],
        ["  of them stable (all |λ| < 1)", computed(int(stable.sum())), ""],
        ["fell within ten steps, no gait", computed(counts["fell"]), ""],
        ["walk ten steps, no gait found", computed(counts["no cycle"]), ""],
        ["invalid (not a walker)", computed(counts["invalid"]), ""],
        [
            f"KMC residual ≤ {100 * thr.get('kmc', 0.06):g} %",
            computed(int(in_kmc.sum())),
            "any status",
        ],
        [
            f"gait distance ≤ {100 * thr.get('gait', 0.06):g} %",
            computed(int(in_gait.sum())),
            "any status",
        ],
        ["within both thresholds", computed(int((in_kmc & in_gait).sum())), "any status"],
        ["matches: stable and within every threshold", computed(len(matched)), "thesis's 6 %"],
    ]
    sec.add(
        out.table(
            "search_counts.csv",
            ["candidates", Cell("count", "computed"), "note"],
            crow,
            caption=f"What the search found ({n} candidates)",
        )
    )
    kmc_stable = int((in_kmc & stable).sum())
    sec.add(
        para(
            Markup(
                "The thesis (§3.2.2, printed) compared the KMCs against its 6 % threshold: "
                "<i>“Hundreds of successful semi-symmetric systems were found, but not all were able "
                "to show a consistent and stable gait pattern.”</i> Ours (computed): "
                f"{int(in_kmc.sum())} of {n} candidates within 6 % in the KMCs, {kmc_stable} of them "
                f"with a stable gait, and {len(matched)} of those also within 6 % in the gait "
                "itself (the gait distance, which the thesis checked afterwards on step lengths and "
                "joint angles)."
            )
        )
    )

    # chosen candidate: the best match, else the best stable, else the best
    notes: list[str] = []
    chosen, kind = S.choose_candidate(df, matched)
    if kind == "match":
        how = "the best match (lowest fitness = KMC residual + gait distance)"
    else:
        how = (
            "no candidate is within the thresholds: the best "
            + ("stable " if kind == "best stable" else "")
            + "candidate by fitness"
        )
        notes.append(how)
    row = df.loc[chosen]
    cidx = int(row["index"])

    # Pareto view
    okdf, front = S.pareto_rows(df)
    pareto = sec.sub("Pareto view: KMC residual vs gait distance", id="search-pareto")
    pareto.add(
        out.figure(
            "pareto.png",
            pareto_figure(df, space, front, chosen if row["status"] == "ok" else None),
            "Every candidate with a gait: KMC residual (x) against gait distance (y), log scales; "
            "blue stable, grey unstable; red: the Pareto front (no candidate better in both); "
            "dashed/dotted: the 6 % thresholds; star: the chosen candidate (computed).",
            dpi=110,
        )
    )
    frows = []
    for k in front:
        r = okdf.iloc[int(k)]
        frows.append(
            [
                int(r["index"]),
                bool(r["stable"]),
                computed(as_float(r["kmc_residual"])),
                computed(as_float(r["gait_distance"])),
                as_float(r["max_multiplier"]),
            ]
        )
    pareto.add(
        out.table(
            "pareto_front.csv",
            [
                "candidate",
                "stable",
                Cell("KMC residual (fraction)", "computed"),
                Cell("gait distance (fraction)", "computed"),
                "max |λ|",
            ],
            frows,
            caption="The Pareto front (computed)",
            digits=4,
        )
    )
    matched_ids = set(matched.index)
    ranked = S.rank_candidates(df, matched).head(TOP)
    brows = []
    for i, r in ranked.iterrows():
        brows.append(
            [
                int(r["index"]),
                "yes" if i in matched_ids else "no",
                r["status"],
                bool(r["stable"]),
                computed(as_float(r["kmc_residual"])),
                computed(as_float(r["gait_distance"])),
                as_float(r["max_multiplier"]),
                as_float(r["asym_length"]),
                as_float(r["asym_time"]),
            ]
            + [as_float(r[p]) for p in space.names]
        )
    pareto.add(
        out.table(
            "best_candidates.csv",
            [
                "candidate",
                "match",
                "status",
                "stable",
                Cell("KMC residual", "computed"),
                Cell("gait distance", "computed"),
                "max |λ|",
                "own asymmetry, length",
                "own asymmetry, time",
            ]
            + [f"{p} ({d['unit']})" for p, d in zip(space.names, space.describe(), strict=True)],
            brows,
            caption=f"The best {len(brows)} candidates (matches first, then by fitness); "
            "residuals, distances and asymmetries as fractions",
            digits=4,
        )
    )

    # Table 3.5 of the chosen candidate
    cand = space.walker(row[space.names].to_numpy(float), name=f"candidate {cidx}")
    rel_w = out.save(
        save_walker,
        cand,
        "chosen_match.toml",
        f"candidate {cidx} of the report's walker search (run {man['run_id']})\n"
        f"KMC residual {as_float(row['kmc_residual']):.6g}, gait distance "
        f"{as_float(row['gait_distance']):.6g}, status {row['status']}",
    )
    ref = S.reference_gait(base, space.t_max())
    walks = S.ten_steps(base, cand, ref)
    t35: dict[str, Any] = {side: walks.side(side) for side in (LEFT, RIGHT)}
    trows = [
        ours_row(
            f"ours: base vs candidate {cidx}",
            {s: (t35[s]["base_m"], t35[s]["match_m"], t35[s]["asymmetry"]) for s in t35},
            "computed (passym's search)",
        )
    ]
    tsec = sec.sub("Table 3.5 for the chosen match", id="search-table3-5")
    tsec.add(
        para(
            Markup(
                f"Chosen: candidate {cidx}, {how}: KMC residual {percent(as_float(row['kmc_residual']), signed=False)}, "
                f"gait distance {percent(as_float(row['gait_distance']), signed=False)}, "
                f"{'stable' if row['stable'] else 'not stable'} (max |λ| "
                f"{as_float(row['max_multiplier']):.3g}); walker file {code(rel_w)}. Both walkers start "
                f"from the base walker's gait state on the left stance leg and walk {STEPS} steps; "
                "eq. 3.29, (A − B)/(0.5 (A + B)), between the two systems' mean left step lengths and "
                "between their mean right step lengths (a left step ends with the left foot landing). "
                "<b>The thesis's walkers were not printed, so ours differ</b>: the printed row is "
                "theirs, the computed row passym's search's best, not a recomputation of theirs."
            )
        )
    )
    tsec.add(table_3_5(out, trows))
    tsec.add(
        out.table(
            "table3_5_times.csv",
            [
                "side",
                "base mean step time (s)",
                "match mean step time (s)",
                "step-time asymmetry",
                "match's steps of this side",
            ],
            [
                [
                    s,
                    computed(t35[s]["base_time_s"]),
                    computed(t35[s]["match_time_s"]),
                    computed(percent(t35[s]["time_asymmetry"])),
                    t35[s]["steps"],
                ]
                for s in (LEFT, RIGHT)
            ],
            caption="The same ten steps: step times (computed, not in the thesis)",
        )
    )
    if walks.match.fell:
        tsec.add(
            para(
                f"Note: the candidate falls within ten steps ({walks.match.fall_reason}).",
                class_="note",
            )
        )
    fsec = sec.sub("Fig 3.9-like joint-angle overlay of the chosen match", id="search-fig3-9")
    fsec.add(
        out.figure(
            "fig3_9_overlay.png",
            joint_angle_overlay(
                replace(base, name="base walker"),
                sample_walk(base, walks.base),
                replace(cand, name=f"candidate {cidx}"),
                sample_walk(cand, walks.match),
                title=f"Fig 3.9-like: base (solid) vs candidate {cidx} (dashed), {STEPS} steps",
            ),
            f"Joint angles (deg) of the base walker and candidate {cidx} over {STEPS} steps from "
            "the base gait, each step from its impact, coloured by stance leg (blue left, red "
            "right); bottom: candidate − base of matching steps (computed).",
            dpi=100,
        )
    )

    exact_data = exact_match_section(sec, out, base, exact, space, df, obj, ref)
    data = {
        "budget": int(cfg["budget"]),
        "method": cfg["method"],
        "seed": cfg["seed"],
        "chunk_size": cfg["chunk_size"],
        "workers": workers,
        "runner": runner_desc,
        "seconds": summary.seconds,
        "seconds_with_start": search_s,
        "rate": summary.rate,
        "candidates": n,
        "counts": counts,
        "stable": int(stable.sum()),
        "within_kmc": int(in_kmc.sum()),
        "within_gait": int(in_gait.sum()),
        "within_both": int((in_kmc & in_gait).sum()),
        "matches": len(matched),
        "within_kmc_and_stable": int((in_kmc & stable).sum()),
        "thresholds": thr,
        "chosen": {
            "index": cidx,
            "how": how,
            "kmc_residual": as_float(row["kmc_residual"]),
            "gait_distance": as_float(row["gait_distance"]),
            "stable": bool(row["stable"]),
        },
        "table_3_5": {
            "ours": t35,
            "printed_pct": PRINTED_TABLE_3_5,
            "note": "the thesis's walkers were not printed, so ours differ",
        },
        "pareto": [int(okdf.iloc[int(k)]["index"]) for k in front],
        "exact_match": exact_data,
        "run_dir": run_dir.relative_to(out.root).as_posix(),
        "chunks": len(list((run_dir / "chunks").glob("chunk_*.parquet"))),
        "notes": notes,
    }
    return sec, data
