"""Reviewing a run: the best candidates, the Pareto front, the chosen match and its Table 3.5.

The chosen candidate is the one asked for, else the best match (lowest fitness), else the
best stable candidate by fitness, else the best by fitness. Table 3.5 (thesis §3.2.3)
compares BASE and the chosen candidate after ten steps from BASE's gait state on the left
stance leg: eq. 3.29 ``(A − B)/(0.5 (A + B))``, A = BASE, B = the candidate, between the
mean step lengths (and times) of each side; a left step ends with the left foot landing.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from typing_extensions import override

from ...core.errors import InputError
from ...core.results import Result, jsonable
from ...core.symmetry import asymmetry
from .. import cycle as cyc
from ..gait import RTOL, Walk, walk
from ..model import LEFT, RIGHT, Walker
from ..published import PRINTED_TABLE_3_5
from ..stride_newton import WALK_STEPS
from .evaluate import STATUSES, CandidateStatus
from .reference import Reference, reference_gait
from .results import SearchResults, load_results, objective_frame, pareto_front, row_summary

__all__ = [
    "SearchReview",
    "TenSteps",
    "choose_candidate",
    "pareto_rows",
    "rank_candidates",
    "review_search",
    "ten_steps",
]

TABLE_3_5_FORMULA = (
    "(A - B)/(0.5 (A + B)), A = base, B = match, mean step of each "
    "side over ten steps from the base gait (thesis eq. 3.29)"
)


def rank_candidates(df: pd.DataFrame, matched: pd.DataFrame) -> pd.DataFrame:
    """Rows ranked: matches first, then by fitness, then by index.

    Parameters
    ----------
    df : pandas.DataFrame
        A run's records.
    matched : pandas.DataFrame
        Its matching rows (:func:`passym.walkers.search.matches`).

    Returns
    -------
    pandas.DataFrame
        ``df``'s rows in that order (same index).
    """
    return (
        df.assign(_match=df.index.isin(matched.index))
        .sort_values(["_match", "fitness", "index"], ascending=[False, True, True], kind="stable")
        .drop(columns="_match")
    )


def pareto_rows(df: pd.DataFrame) -> tuple[pd.DataFrame, NDArray[np.int_]]:
    """The rows with a gait and the positions (in them) of their Pareto front.

    Parameters
    ----------
    df : pandas.DataFrame
        A run's records.

    Returns
    -------
    tuple of (pandas.DataFrame, numpy.ndarray of int)
        The ``ok`` rows and the positions of those not dominated in (KMC residual, gait
        distance), by KMC residual.
    """
    ok = df[df["status"] == CandidateStatus.OK]
    front = (
        pareto_front(ok["kmc_residual"].to_numpy(float), ok["gait_distance"].to_numpy(float))
        if len(ok)
        else np.zeros(0, int)
    )
    return ok, front


def choose_candidate(
    df: pd.DataFrame, matched: pd.DataFrame, index: int | None = None
) -> tuple[Any, str]:
    """The candidate to compare in detail, and how it was chosen.

    Parameters
    ----------
    df : pandas.DataFrame
        A run's records.
    matched : pandas.DataFrame
        Its matching rows, best first.
    index : int or None
        A candidate index asked for.

    Returns
    -------
    tuple of (object, str)
        The row label in ``df`` and ``"index"``, ``"match"``, ``"best stable"`` or ``"best"``.

    Raises
    ------
    KeyError
        If ``index`` is not a finished candidate.
    """
    if index is not None:
        sel = df[df["index"] == index]
        if not len(sel):
            raise KeyError(index)
        return sel.index[0], "index"
    if len(matched):
        return matched.index[0], "match"
    stable = df[(df["status"] == CandidateStatus.OK) & df["stable"].astype(bool)]
    pool = stable if len(stable) else df
    label = pool.sort_values(["fitness", "index"], kind="stable").index[0]
    return label, "best stable" if len(stable) else "best"


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else math.nan


@dataclass(frozen=True, eq=False, repr=False)
class TenSteps(Result):
    """BASE and a candidate walking ten steps from BASE's gait state (Table 3.5).

    Attributes
    ----------
    base : passym.walkers.gait.Walk
        BASE's walk.
    match : passym.walkers.gait.Walk
        The candidate's walk.
    """

    base: Walk = field(repr=False)
    match: Walk = field(repr=False)

    def side(self, side: str) -> dict[str, Any]:
        """One side's row: mean steps (m, s) and their eq. 3.29 asymmetries (NaN: no step).

        Parameters
        ----------
        side : str
            ``"left"`` or ``"right"`` (the landing foot).

        Returns
        -------
        dict
            ``base_m``, ``match_m``, ``asymmetry``, ``base_time_s``, ``match_time_s``,
            ``time_asymmetry`` and ``steps`` (the candidate's steps of that side).
        """
        ma, mb = _mean(self.base.lengths(side)), _mean(self.match.lengths(side))
        ta, tb = _mean(self.base.times(side)), _mean(self.match.times(side))
        return {
            "base_m": ma,
            "match_m": mb,
            "asymmetry": asymmetry(ma, mb),
            "base_time_s": ta,
            "match_time_s": tb,
            "time_asymmetry": asymmetry(ta, tb),
            "steps": len(self.match.lengths(side)),
        }

    @override
    def to_dict(self) -> dict[str, Any]:
        """The table as ``search-report --json`` prints it (missing values as None)."""

        def none_for_nan(row: dict[str, Any]) -> dict[str, Any]:
            return {
                k: None if isinstance(v, float) and not math.isfinite(v) else v
                for k, v in row.items()
            }

        return {
            "formula": TABLE_3_5_FORMULA,
            "left": none_for_nan(self.side(LEFT)),
            "right": none_for_nan(self.side(RIGHT)),
            "thesis_percent": dict(PRINTED_TABLE_3_5),
            "match_fell": self.match.fell,
            "match_fall_reason": self.match.fall_reason or None,
        }


def ten_steps(base: Walker, candidate: Walker, reference: Reference) -> TenSteps:
    """Walk BASE and ``candidate`` ten steps from BASE's gait state (left stance).

    Parameters
    ----------
    base : Walker
        BASE.
    candidate : Walker
        The candidate.
    reference : Reference
        BASE's gait (:func:`passym.walkers.search.reference_gait`): the start and the
        step-time limit.

    Returns
    -------
    TenSteps
        The two walks, at the walk's rtol.
    """
    walks = []
    for w in (base, candidate):
        sec = cyc.section(w, period=2)
        y0 = sec.to_state(np.asarray(reference.x)[None])[0]
        walks.append(walk(w, y0, stance=LEFT, steps=WALK_STEPS, rtol=RTOL, t_max=reference.t_max))
    return TenSteps(walks[0], walks[1])


@dataclass(frozen=True, eq=False, repr=False)
class SearchReview(Result):
    """A run reviewed (``passym walker search-report``).

    Attributes
    ----------
    results : SearchResults
        The run's dataset.
    top : int
        How many of the best candidates are listed.
    chosen : object
        Row label of the chosen candidate.
    how : str
        How it was chosen (see :func:`choose_candidate`).
    candidate : Walker
        The chosen candidate's walker.
    reference : Reference
        BASE's gait.
    walks : TenSteps or None
        BASE and the candidate after ten steps; None for an invalid candidate.
    files : dict of str to str
        The files written of the review (figures, walker file, ``report.json``).
    """

    results: SearchResults = field(repr=False)
    top: int
    chosen: Any
    how: str
    candidate: Walker = field(repr=False)
    reference: Reference = field(repr=False)
    walks: TenSteps | None = field(repr=False)
    files: dict[str, str] = field(default_factory=dict)

    @property
    def row(self) -> pd.Series:
        return self.results.frame.loc[self.chosen]

    @property
    def notes(self) -> list[str]:
        """Why the chosen candidate is not a match, when it is not.

        Returns
        -------
        list of str
            Empty for a match or a candidate asked for.
        """
        if self.how not in ("best stable", "best"):
            return []
        return [
            "no candidate is within the thresholds: the chosen one is the best "
            + ("stable" if self.how == "best stable" else "")
            + " candidate by fitness"
        ]

    @override
    def to_dict(self) -> dict[str, Any]:
        """What ``search-report --json`` prints (``report.json`` plus its own path)."""
        res = self.results
        df, space = res.frame, res.space
        matched = res.matches()
        obj = objective_frame(df)
        ok, front = pareto_rows(df)

        def rec(r: pd.Series) -> dict[str, Any]:
            d = row_summary(r, space)
            d["match"] = bool(r.name in matched.index)
            d["objectives"] = {k: float(v) for k, v in obj.loc[r.name].items()}
            return d

        data: dict[str, Any] = jsonable(
            {
                "results": res.out,
                "run_id": res.run_id,
                "config": res.manifest["config"],
                "finished": len(df),
                "planned": int(res.manifest["config"]["budget"]),
                "counts": {s: int((df["status"] == s).sum()) for s in STATUSES},
                "stable": res.stable(),
                "matches": len(matched),
                "thresholds": space.thresholds,
                "objectives": space.objectives,
                "best": [rec(r) for _, r in rank_candidates(df, matched).head(self.top).iterrows()],
                "pareto": [int(ok.iloc[k]["index"]) for k in front],
                "chosen": rec(self.row),
                "table_3_5": None if self.walks is None else self.walks.to_dict(),
                "reference": self.reference.to_dict(),
                "files": dict(self.files),
                "notes": self.notes,
            }
        )
        return data

    @override
    def summary(self) -> dict[str, Any]:
        return {
            "run_id": self.results.run_id,
            "finished": len(self.results.frame),
            "chosen": int(self.row["index"]),
            "how": self.how,
        }


def review_search(
    results: str | os.PathLike[str], *, top: int = 10, index: int | None = None
) -> SearchReview:
    """Review the run in ``results``: rank, choose a candidate, walk it beside BASE.

    Parameters
    ----------
    results : str or os.PathLike
        The run's directory.
    top : int
        How many of the best candidates to list (at least 1).
    index : int or None
        Candidate to compare in detail (default: see :func:`choose_candidate`).

    Returns
    -------
    SearchReview
        The review (no files written yet: ``files`` is empty).

    Raises
    ------
    passym.core.errors.InputError
        If ``top`` is not positive, the run has no finished chunk, or ``index`` is not a
        finished candidate.
    """
    if top < 1:
        raise InputError("--top", "", f"must be a positive whole number, got {top}")
    res = load_results(results)
    df, space = res.frame, res.space
    if not len(df):
        raise InputError(str(results), "", "no finished chunks to report on")
    try:
        chosen, how = choose_candidate(df, res.matches(), index)
    except KeyError:
        raise InputError("--index", "", f"no finished candidate {index} in {results}") from None
    row = df.loc[chosen]
    cand = space.walker(row[space.names].to_numpy(float), name=f"candidate {int(row['index'])}")
    ref = reference_gait(res.base, space.t_max())
    walks = None if row["status"] == CandidateStatus.INVALID else ten_steps(res.base, cand, ref)
    return SearchReview(res, top, chosen, how, cand, ref, walks)
