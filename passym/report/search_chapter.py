"""Report chapter: the walker search and the symmetry prescription (thesis §3.2.2–3.2.3).

1. **Brute-force search** (thesis §3.2.2): passym's walker search
   (:mod:`passym.walkers.search`) over the bundled ``space.toml`` around ``base.toml``, on a
   local Dask cluster (:class:`passym.walkers.distributed.DaskRunner`, ``workers`` worker
   processes), Sobol candidates, the thesis's 6 % threshold. Shown: how many candidates,
   how many within the threshold(s), how many stable; the Pareto view of KMC residual vs
   gait distance; the chosen (best stable) match's Table 3.5 (step-length asymmetry
   between the two systems after ten steps) beside the printed 2.5 % / 9.5 %; its
   Fig 3.9-like joint-angle overlay; and the algebra's point that an exact match
   (``asymmetric.toml``) lies inside the space although brute force rarely comes near it.
2. **Symmetry prescription** (:mod:`passym.walkers.symmetrize`): a walker with a lighter
   right leg (a prosthesis: the base walker's right-leg masses reduced), the options that
   make its left and right steps equal, least added mass first, with the asymmetry before
   and after, the walker files, and how close each option comes to exact symmetry and why.

The thesis prints no parameters for its walkers, so every computed number here is passym's
(marked 'computed'); the thesis's numbers are marked 'printed'.

Units: SI (kg, m, s, rad); KMC residuals, gait distances and asymmetries as fractions or %
as labelled. Every table is also a CSV under ``out_dir/search/``; the search's own files
(``search.json``, ``chunks/chunk_*.parquet``, ``candidates.parquet``, ``summary.json``)
are under ``out_dir/search/run/``.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`).
"""

from __future__ import annotations

import math
import shutil
import time
from dataclasses import replace
from importlib.resources import files
from pathlib import Path
from typing import Any, ClassVar, cast

import numpy as np

from ..chains.model import PointMass
from ..walkers.io import load_walker
from ..walkers.model import LEFT, RIGHT, Leg, Walker
from .files import Progress, WalkerChapterFiles, finite_or_empty
from .html import Cell, Chapter, Markup, Section, bullet_list, code, para
from .html import units as units_line

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "walkers")

# -- settings -------------------------------------------------------------------------------
#: Candidates of the report's search: about a minute on 2 cores with 2 Dask workers
#: (about 150 candidates/s on an idle machine, plus ~13 s to start the cluster); the CLI's
#: bigger runs are quoted in the text.
BUDGET = 8192
CHUNK = 64  #: candidates per chunk file / Dask task
METHOD = "sobol"  #: brute force over a space-filling (scrambled Sobol) sequence
SEED = 0
STEPS = 10  #: the thesis compares after ten steps
TOP = 10  #: best candidates listed
PRINTED_TABLE_3_5 = {"left": 2.5, "right": 9.5}  #: percent, thesis Table 3.5
PROSTHESIS_FACTOR = 0.6  #: the prosthetic right leg's masses, as a fraction of base.toml's
#: Where the symmetry prescription may add masses: (label, --add ranges).
SYM_SCENARIOS = (
    (
        "anywhere on the prosthesis, or on the thigh of the sound leg",
        ("right:0.1 m..0.9 m", "left:0.05 m..0.5 m"),
    ),
    ("a thigh cuff on the prosthesis only", ("right:0.1 m..0.4 m",)),
)

SEARCH_CLI = (
    "passym walker search base.toml space.toml --out results/ --method sobol "
    "--budget 65536 --workers 2"
)
SYM_CLI = 'passym walker symmetrize prosthetic.toml --add "right:0.1 m..0.9 m" --out sym/'


# -- output helpers -------------------------------------------------------------------------
class Out(WalkerChapterFiles):
    """The search chapter's files (``root/search``); non-finite numbers as empty CSV cells."""

    FOLDER: ClassVar[str] = "search"

    def csv_value(self, v: object) -> object:
        """See :func:`passym.report.files.finite_or_empty`.

        Parameters
        ----------
        v : object
            A header or row value.

        Returns
        -------
        object
            What :mod:`csv` should write.
        """
        return finite_or_empty(v)


def _c(v: object) -> Cell:
    return Cell(v, "computed")


def _p(v: object) -> Cell:
    return Cell(v, "printed")


def _pct(x: float | None, digits: int = 3) -> str:
    return "—" if x is None or not math.isfinite(float(x)) else f"{100 * float(x):+.{digits}g} %"


def _upct(x: float | None, digits: int = 3) -> str:
    """An unsigned fraction in % (residuals, distances)."""
    return "—" if x is None or not math.isfinite(float(x)) else f"{100 * float(x):.{digits}g} %"


def _fin(x: Any) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v


def _rel29(a: float, b: float) -> float:
    """Thesis eq. 3.29: (A − B) / (0.5 (A + B))."""
    return (a - b) / (0.5 * (a + b)) if math.isfinite(a) and math.isfinite(b) else math.nan


# -- 1. the search --------------------------------------------------------------------------
def _run_search(
    out: Out, base: Walker, space: Any, budget: int, workers: int
) -> tuple[Any, str, Path]:
    from ..walkers import search as S

    run_dir = out.dir / "run"
    if run_dir.exists():  # a fresh run each build (our own folder)
        shutil.rmtree(run_dir)
    cfg = S.resolve_config(space, method=METHOD, budget=budget, chunk_size=CHUNK, seed=SEED)
    if workers <= 0:
        runner: Any = S.SerialRunner()
    else:
        from ..walkers.distributed import DaskRunner

        out.progress(f"search: starting a local Dask cluster ({workers} workers)")
        runner = DaskRunner(workers=workers)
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
        unit = (
            "kg"
            if path.endswith("mass")
            else "m"
            if (path.endswith(".at") or path.endswith("length"))
            else ""
        )
        rows.append([path, "fixed", v, v, unit])
    return rows


def _ten_steps(base: Walker, cand: Walker, ref: Any) -> dict[str, Any]:
    from ..walkers import cycle as cyc
    from ..walkers.gait import RTOL, walk

    out = {}
    for key, w in (("base", base), ("match", cand)):
        sec = cyc.section(w, period=2)
        y0 = sec.to_state(np.asarray(ref.x)[None])[0]
        out[key] = walk(w, y0, stance=LEFT, steps=STEPS, rtol=RTOL, t_max=ref.t_max)
    return out


def section_search(
    out: Out, base: Walker, exact: Walker, budget: int, workers: int
) -> tuple[Section, dict[str, Any]]:
    """Run the brute-force search and report it (thesis §3.2.2).

    Parameters
    ----------
    out : Out
        Where the section's files go.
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
    from ..plots.walker_maps import pareto_figure
    from ..plots.walkers import joint_angle_overlay
    from ..walkers import search as S
    from ..walkers.compare import compare_walkers
    from ..walkers.gait import sample_walk
    from ..walkers.search import pareto_front
    from ..walkers.space import load_space, space_from_dict

    space = load_space(EXAMPLES / "space.toml", base)
    thr = dict(space.thresholds)
    t0 = time.perf_counter()
    summary, runner_desc, run_dir = _run_search(out, base, space, budget, workers)
    search_s = time.perf_counter() - t0
    man, _b, _sp, df = S.load_results(run_dir)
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
        ["candidates evaluated", _c(n), ""],
        ["with a gait (status ok)", _c(counts["ok"]), ""],
        ["  of them stable (all |λ| < 1)", _c(int(stable.sum())), ""],
        ["fell within ten steps, no gait", _c(counts["fell"]), ""],
        ["walk ten steps, no gait found", _c(counts["no cycle"]), ""],
        ["invalid (not a walker)", _c(counts["invalid"]), ""],
        [f"KMC residual ≤ {100 * thr.get('kmc', 0.06):g} %", _c(int(in_kmc.sum())), "any status"],
        [
            f"gait distance ≤ {100 * thr.get('gait', 0.06):g} %",
            _c(int(in_gait.sum())),
            "any status",
        ],
        ["within both thresholds", _c(int((in_kmc & in_gait).sum())), "any status"],
        ["matches: stable and within every threshold", _c(len(matched)), "thesis's 6 %"],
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
    if len(matched):
        chosen = matched.index[0]
        how = "the best match (lowest fitness = KMC residual + gait distance)"
    else:
        st = df[(df["status"] == "ok") & df["stable"].astype(bool)]
        pool = st if len(st) else df
        chosen = pool.sort_values(["fitness", "index"], kind="stable").index[0]
        how = (
            "no candidate is within the thresholds: the best "
            + ("stable " if len(st) else "")
            + "candidate by fitness"
        )
        notes.append(how)
    row = df.loc[chosen]
    cidx = int(row["index"])

    # Pareto view
    okdf = df[df["status"] == "ok"]
    front = (
        pareto_front(okdf["kmc_residual"].to_numpy(float), okdf["gait_distance"].to_numpy(float))
        if len(okdf)
        else np.zeros(0, int)
    )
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
                _c(_fin(r["kmc_residual"])),
                _c(_fin(r["gait_distance"])),
                _fin(r["max_multiplier"]),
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
    ranked = (
        df.assign(_m=df.index.isin(matched_ids))
        .sort_values(["_m", "fitness", "index"], ascending=[False, True, True], kind="stable")
        .head(TOP)
    )
    brows = []
    for i, r in ranked.iterrows():
        brows.append(
            [
                int(r["index"]),
                "yes" if i in matched_ids else "no",
                r["status"],
                bool(r["stable"]),
                _c(_fin(r["kmc_residual"])),
                _c(_fin(r["gait_distance"])),
                _fin(r["max_multiplier"]),
                _fin(r["asym_length"]),
                _fin(r["asym_time"]),
            ]
            + [_fin(r[p]) for p in space.names]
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
    rel_w = out.walker(
        cand,
        "chosen_match.toml",
        f"candidate {cidx} of the report's walker search (run {man['run_id']})\n"
        f"KMC residual {_fin(row['kmc_residual']):.6g}, gait distance "
        f"{_fin(row['gait_distance']):.6g}, status {row['status']}",
    )
    ref = S.reference_gait(base, space.t_max())
    walks = _ten_steps(base, cand, ref)
    t35: dict[str, Any] = {}
    for side in (LEFT, RIGHT):
        a, b = walks["base"].lengths(side), walks["match"].lengths(side)
        ma = float(np.mean(a)) if a else math.nan
        mb = float(np.mean(b)) if b else math.nan
        ta, tb = walks["base"].times(side), walks["match"].times(side)
        mta = float(np.mean(ta)) if ta else math.nan
        mtb = float(np.mean(tb)) if tb else math.nan
        t35[side] = {
            "base_m": ma,
            "match_m": mb,
            "asymmetry": _rel29(ma, mb),
            "base_time_s": mta,
            "match_time_s": mtb,
            "time_asymmetry": _rel29(mta, mtb),
            "steps": len(b),
        }
    dash = _p("—")
    trows = [
        [
            "thesis's pair (parameters not printed)",
            dash,
            dash,
            _p(f"{PRINTED_TABLE_3_5['left']:g} %"),
            dash,
            dash,
            _p(f"{PRINTED_TABLE_3_5['right']:g} %"),
            "printed (thesis Table 3.5)",
        ],
        [
            f"ours: base vs candidate {cidx}",
            _c(t35[LEFT]["base_m"]),
            _c(t35[LEFT]["match_m"]),
            _c(_pct(t35[LEFT]["asymmetry"])),
            _c(t35[RIGHT]["base_m"]),
            _c(t35[RIGHT]["match_m"]),
            _c(_pct(t35[RIGHT]["asymmetry"])),
            "computed (passym's search)",
        ],
    ]
    tsec = sec.sub("Table 3.5 for the chosen match", id="search-table3-5")
    tsec.add(
        para(
            Markup(
                f"Chosen: candidate {cidx}, {how}: KMC residual {_upct(_fin(row['kmc_residual']))}, "
                f"gait distance {_upct(_fin(row['gait_distance']))}, "
                f"{'stable' if row['stable'] else 'not stable'} (max |λ| "
                f"{_fin(row['max_multiplier']):.3g}); walker file {code(rel_w)}. Both walkers start "
                f"from the base walker's gait state on the left stance leg and walk {STEPS} steps; "
                "eq. 3.29, (A − B)/(0.5 (A + B)), between the two systems' mean left step lengths and "
                "between their mean right step lengths (a left step ends with the left foot landing). "
                "<b>The thesis's walkers were not printed, so ours differ</b>: the printed row is "
                "theirs, the computed row passym's search's best, not a recomputation of theirs."
            )
        )
    )
    tsec.add(
        out.table(
            "table3_5.csv",
            [
                "systems",
                "left step A = base (m)",
                "left step B (m)",
                "left step asymmetry",
                "right step A = base (m)",
                "right step B (m)",
                "right step asymmetry",
                "source",
            ],
            trows,
            caption="Table 3.5: printed (thesis) and ours (computed)",
        )
    )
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
                    _c(t35[s]["base_time_s"]),
                    _c(t35[s]["match_time_s"]),
                    _c(_pct(t35[s]["time_asymmetry"])),
                    t35[s]["steps"],
                ]
                for s in (LEFT, RIGHT)
            ],
            caption="The same ten steps: step times (computed, not in the thesis)",
        )
    )
    if walks["match"].fell:
        tsec.add(
            para(
                f"Note: the candidate falls within ten steps ({walks['match'].fall_reason}).",
                class_="note",
            )
        )
    fsec = sec.sub("Fig 3.9-like joint-angle overlay of the chosen match", id="search-fig3-9")
    fsec.add(
        out.figure(
            "fig3_9_overlay.png",
            joint_angle_overlay(
                replace(base, name="base walker"),
                sample_walk(base, walks["base"]),
                replace(cand, name=f"candidate {cidx}"),
                sample_walk(cand, walks["match"]),
                title=f"Fig 3.9-like: base (solid) vs candidate {cidx} (dashed), {STEPS} steps",
            ),
            f"Joint angles (deg) of the base walker and candidate {cidx} over {STEPS} steps from "
            "the base gait, each step from its impact, coloured by stance leg (blue left, red "
            "right); bottom: candidate − base of matching steps (computed).",
            dpi=100,
        )
    )

    # the exact match
    xsp = space_from_dict(space.raw, exact, source="asymmetric.toml")
    xv = xsp.base_values()
    ce = compare_walkers(base, exact)
    xrow = S.evaluate_points(
        base, space, np.array([-1]), xv[None], seed=SEED, method=METHOD, reference=ref
    ).iloc[0]
    u = space.to_unit(df[space.names].to_numpy(float))
    ux = space.to_unit(xv[None])[0]
    dist = np.sqrt(np.sum((u - ux) ** 2, axis=1)) if n else np.zeros(0)
    near = int(np.argmin(dist)) if n else -1
    kres = obj["kmc"].to_numpy(float)
    best_k = int(np.argmin(kres)) if n else -1
    in_box = bool(np.all((ux >= 0) & (ux <= 1)))
    frac = {
        f"{t:g}": float(np.mean(kres <= t)) if n else math.nan for t in (0.06, 0.02, 0.01, 0.001)
    }
    xsec = sec.sub("An exact match exists, which brute force rarely hits", id="search-exact")
    xsec.add(
        para(
            Markup(
                f"The KMC algebra (thesis §3.2.1, {code('passym.walkers.match')}) gives an asymmetric "
                f"walker whose every coefficient equals the base walker's: {code('asymmetric.toml')}, "
                f"inside this search space ({'yes' if in_box else 'no'}: at unit-cube position "
                + ", ".join(f"{v:.3f}" for v in ux)
                + "). It walks exactly like the base walker "
                f"(KMC residual {ce.max_rel_diff:.1e}; evaluated by the same search code: gait "
                f"distance {_fin(xrow['gait_distance']):.1e}, "
                f"{'stable' if xrow['stable'] else 'not stable'}). The walkers that match exactly "
                "form a thin set of lower dimension than the 7 free parameters (the moment conditions "
                "fix all but a few combinations), so it has zero volume: random or Sobol points land "
                "only near it, and the nearer one wants to land, the more points it takes (the "
                "fraction of candidates within a KMC residual ε falls fast with ε, below). Solving "
                "the algebra, or a local optimiser such as the space file's CMA-ES, reaches it "
                "directly."
            )
        )
    )
    xrows = [
        [
            "exact match (asymmetric.toml)",
            "algebra",
            _c(ce.max_rel_diff),
            _c(_fin(xrow["gait_distance"])),
            bool(xrow["stable"]),
            0.0,
        ],
        [
            f"closest candidate in parameter space (#{int(df.iloc[near]['index'])})" if n else "—",
            "search",
            _c(_fin(df.iloc[near]["kmc_residual"]) if n else math.nan),
            _c(_fin(df.iloc[near]["gait_distance"]) if n else math.nan),
            bool(df.iloc[near]["stable"]) if n else False,
            float(dist[near]) if n else math.nan,
        ],
        [
            f"lowest KMC residual found (#{int(df.iloc[best_k]['index'])})" if n else "—",
            "search",
            _c(float(kres[best_k]) if n else math.nan),
            _c(_fin(df.iloc[best_k]["gait_distance"]) if n else math.nan),
            bool(df.iloc[best_k]["stable"]) if n else False,
            float(dist[best_k]) if n else math.nan,
        ],
    ]
    xsec.add(
        out.table(
            "exact_vs_search.csv",
            [
                "walker",
                "found by",
                Cell("KMC residual (fraction)", "computed"),
                Cell("gait distance (fraction)", "computed"),
                "stable",
                "distance from the exact match (unit cube)",
            ],
            xrows,
            caption="The exact match against the search's closest candidates",
            digits=4,
        )
    )
    xsec.add(
        out.table(
            "kmc_residual_fractions.csv",
            [
                "KMC residual at most",
                Cell("fraction of the candidates", "computed"),
                Cell("candidates", "computed"),
            ],
            [[f"{100 * float(t):g} %", v, int(round(v * n)) if n else 0] for t, v in frac.items()],
            caption=f"How often {n} brute-force candidates come near the "
            "coefficients of the base walker",
            digits=4,
        )
    )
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
            "kmc_residual": _fin(row["kmc_residual"]),
            "gait_distance": _fin(row["gait_distance"]),
            "stable": bool(row["stable"]),
        },
        "table_3_5": {
            "ours": t35,
            "printed_pct": PRINTED_TABLE_3_5,
            "note": "the thesis's walkers were not printed, so ours differ",
        },
        "pareto": [int(okdf.iloc[int(k)]["index"]) for k in front],
        "exact_match": {
            "kmc_residual": ce.max_rel_diff,
            "gait_distance": _fin(xrow["gait_distance"]),
            "in_space": in_box,
            "nearest_candidate_distance": float(dist[near]) if n else None,
            "fraction_within_kmc": frac,
        },
        "run_dir": run_dir.relative_to(out.root).as_posix(),
        "chunks": len(list((run_dir / "chunks").glob("chunk_*.parquet"))),
        "notes": notes,
    }
    return sec, data


# -- 2. the symmetry prescription -------------------------------------------------------------
def prosthetic_walker(base: Walker, factor: float = PROSTHESIS_FACTOR) -> Walker:
    """``base`` with every right-leg point mass scaled by ``factor`` (a lighter prosthesis).

    Parameters
    ----------
    base : passym.walkers.model.Walker
        The symmetric walker.
    factor : float, optional
        Scale of the right leg's point masses (dimensionless); their positions are kept.

    Returns
    -------
    passym.walkers.model.Walker
        The walker with the lighter right leg, renamed accordingly.
    """
    r = base.right
    leg = Leg(r.length, tuple(PointMass(p.mass * factor, p.along, p.across) for p in r.masses))
    return replace(base, right=leg, name=f"prosthetic walker (right leg masses × {factor:g})")


def _walker_rows(w: Walker) -> list[list[object]]:
    rows: list[list[object]] = [[w.name, "hip", "", w.hip_mass, 0.0, ""]]
    for side in (LEFT, RIGHT):
        leg = w.leg(side)
        for k, p in enumerate(leg.masses, start=1):
            rows.append([w.name, f"{side} leg", f"mass {k}", p.mass, p.along, leg.length])
    return rows


def section_symmetrize(out: Out, base: Walker) -> tuple[Section, dict[str, Any]]:
    """Prescribe added masses that make the prosthetic walker symmetric, and report them.

    Parameters
    ----------
    out : Out
        Where the section's files go.
    base : passym.walkers.model.Walker
        The symmetric walker whose right leg is made lighter (:func:`prosthetic_walker`).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its JSON-ready summary: the prosthetic walker's file and, for each
        scenario of :data:`SYM_SCENARIOS`, the options (added masses in kg at m from the
        hip, asymmetries before and after).
    """
    from ..walkers.symmetrize import parse_add, symmetrize

    out.progress("search: symmetry prescription")
    pw = prosthetic_walker(base)
    sec = Section("Symmetry prescription: a walker with a lighter right leg", id="search-sym")
    sec.add(
        units_line(
            "masses in kg, positions in m from the hip along the leg, leg lengths "
            "in m; S1 = Σ m a in kg·m, S2 = Σ m a² in kg·m²; asymmetries of the "
            "walker's own limit cycle, left vs right, in % (eq. 3.29, "
            "(L − R)/(0.5 (L + R)))."
        )
    )
    rel_p = out.walker(
        pw,
        "prosthetic.toml",
        f"base.toml with the right leg's point masses × {PROSTHESIS_FACTOR:g} "
        "(a lighter prosthesis), made by passym's report",
    )
    sec.add(
        para(
            Markup(
                f"A prosthetic leg is lighter than the sound one. The walker here is "
                f"{code('base.toml')} with the right leg's masses reduced to "
                f"{100 * PROSTHESIS_FACTOR:g} % ({code(rel_p)}). "
                f"{code('passym.walkers.symmetrize.symmetrize')} (CLI: "
                f"{code(SYM_CLI)}) "
                "lists the added point masses that make its left and right steps equal, least added "
                "mass first: first the algebra (equal leg length L and moments S1, S2 on both legs "
                "make the walker walk exactly like a symmetric one; a single mass m = ΔS1²/ΔS2 at "
                "ΔS2/ΔS1 is the least that does it), then, where the allowed places make that "
                "impossible, the dynamics (equal steps without equal moments) or the closest the "
                "places allow."
            )
        )
    )
    sec.add(
        out.table(
            "prosthetic_walker.csv",
            ["walker", "body", "point mass", "mass (kg)", "from the hip (m)", "leg length (m)"],
            _walker_rows(base) + _walker_rows(pw),
            caption="The base walker and the prosthetic walker (inputs)",
        )
    )
    rows: list[list[object]] = []
    data: dict[str, Any] = {"walker": rel_p, "factor": PROSTHESIS_FACTOR, "scenarios": []}
    before = None
    for k, (label, adds) in enumerate(SYM_SCENARIOS, start=1):
        t0 = time.perf_counter()
        res = symmetrize(pw, [parse_add(a) for a in adds])
        secs = time.perf_counter() - t0
        before = res.before
        sc: dict[str, Any] = {
            "label": label,
            "add": list(adds),
            "seconds": secs,
            "message": res.message,
            "analysis": list(res.analysis),
            "before": res.before,
            "options": [],
        }
        sub = sec.sub(f"Masses allowed: {label}", id=f"search-sym-{k}")
        sub.add(
            para(
                Markup(
                    "Allowed: "
                    + ", ".join(code(f'--add "{a}"') for a in adds)
                    + f". Result: {res.message}."
                )
            )
        )
        sub.add(bullet_list([f"algebra: {n}" for n in res.analysis]))
        for j, o in enumerate(res.options, start=1):
            fname = f"symmetrized_{k}_option_{j}.toml"
            added = "; ".join(f"{a.mass:.4g} kg at {a.at:.4g} m ({a.side})" for a in o.added)
            rel = out.walker(
                o.walker,
                fname,
                f"prosthetic walker symmetrised, scenario {k} ({label}), option "
                f"{j} ({o.kind}): {added or 'no mass'}\nasymmetry after: step "
                f"length {o.asym_length:+.3e}, step time {o.asym_time:+.3e}",
            )
            cond = o.conditions
            remaining = (
                ", ".join(f"{c} off by {v:.2%}" for c, v in cond.items() if v > 1e-6)
                or "none (exact)"
            )
            rows.append(
                [
                    k,
                    j,
                    o.kind,
                    added or "—",
                    _c(o.total_added),
                    _c(_pct(res.before["asym_length"])),
                    _c(_pct(o.asym_length)),
                    _c(_pct(res.before["asym_time"])),
                    _c(_pct(o.asym_time)),
                    o.stable,
                    o.symmetric,
                    remaining,
                    o.explanation,
                    rel,
                ]
            )
            sc["options"].append({**o.as_dict(), "file": rel, "remaining": remaining})
        data["scenarios"].append(sc)
    if before is not None:
        sec.add(
            para(
                f"Before: the prosthetic walker's own gait limps, step-length asymmetry "
                f"{_pct(before['asym_length'])} and step-time asymmetry "
                f"{_pct(before['asym_time'])}, "
                f"{'stable' if before['stable'] else 'unstable'} (max |λ| "
                f"{_fin(before['max_multiplier']):.3g}); {before['note']}."
            )
        )
        data["before"] = before
    tab = out.table(
        "symmetrize_options.csv",
        [
            "scenario",
            "option",
            "kind",
            "added masses",
            Cell("total added (kg)", "computed"),
            "length asym. before",
            Cell("length asym. after", "computed"),
            "time asym. before",
            Cell("time asym. after", "computed"),
            "stable",
            "symmetric (< 0.1 %)",
            "remaining L/S1/S2 differences",
            "why",
            "walker file",
        ],
        rows,
        caption="Options, least added mass first within each scenario (computed)",
        digits=4,
    )
    sec.add(tab)
    sec.add(
        bullet_list(
            [
                "exact: equal L, S1 and S2 on both legs. The walker's coefficients are those of a "
                "symmetric walker, so it walks exactly symmetrically (asymmetry at round-off).",
                "steps: equal step lengths and times, solved numerically, with the moments still "
                "different. The legs swing differently, so the joint angles differ left to right.",
                "closest: no mass within the allowed places can give the light leg both the S1 and "
                "the S2 it lacks (a mass at a adds S2/S1 = a, so the places bound the ratio), and "
                "the dynamics cannot equalise both step length and time either. The least asymmetry "
                "they allow is reported.",
            ]
        )
    )
    return sec, data


# -- the chapter ----------------------------------------------------------------------------
def build(
    out_root: Path, progress: Progress | None = None, *, budget: int = BUDGET, workers: int = 2
) -> Chapter:
    """Build the search chapter into ``out_root/search`` and return it.

    ``budget``: candidates of the search (default :data:`BUDGET`, about a minute on 2 cores);
    ``workers``: Dask worker processes of the local cluster (0 runs in this process, for
    tests).

    Parameters
    ----------
    out_root : pathlib.Path
        The report folder; the chapter's files go to ``out_root/search``.
    progress : callable, optional
        ``progress(message)`` called at each stage.
    budget : int, optional
        Number of candidates searched.
    workers : int, optional
        Dask worker processes of the local cluster; 0 runs the search in this process.

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (``search``, ``symmetrize``,
        ``timings_s`` in s and ``files``).
    """
    out = Out(Path(out_root), progress or (lambda _msg: None))
    out.dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    base = load_walker(EXAMPLES / "base.toml")
    exact = load_walker(EXAMPLES / "asymmetric.toml")
    chapter = Section(
        "Walker search and symmetry prescription (thesis §3.2.2–3.2.3)",
        [
            para(
                "The thesis's brute-force search for asymmetric walkers that walk "
                "like a symmetric one, reproduced with passym's restartable search "
                "on a local Dask cluster, and the converse question: which added "
                "masses make an asymmetric walker (a lighter prosthetic leg) walk "
                "symmetrically. Computed values are green, printed (thesis) "
                "values yellow."
            )
        ],
        id="search",
    )
    summary: dict[str, Any] = {}
    timings: dict[str, float] = {}
    out.progress(f"search: {budget} candidates on {workers or 'no'} Dask worker(s)")
    sec, summary["search"] = section_search(out, base, exact, budget, workers)
    chapter.subsections.append(sec)
    timings["search_section_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    sec, summary["symmetrize"] = section_symmetrize(out, base)
    chapter.subsections.append(sec)
    timings["symmetrize_s"] = time.perf_counter() - t1
    timings["total_s"] = time.perf_counter() - t0
    out.progress(f"search: chapter built in {timings['total_s']:.1f} s")
    summary["timings_s"] = timings
    summary["files"] = list(out.written)
    return Chapter("search", chapter, summary, list(out.written))
