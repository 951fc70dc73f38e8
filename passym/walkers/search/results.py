"""What a run holds: its summary, the objectives and matches of its rows, its Pareto front."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from typing_extensions import override

from ...core.errors import InputError
from ...core.results import Result
from ..model import Walker
from ..space import Space, build_walker, space_from_dict
from .config import SearchConfig, plan
from .evaluate import STATUSES, CandidateStatus, columns
from .store import chunk_path, load_manifest, read_chunk

__all__ = [
    "SearchResults",
    "SearchSummary",
    "load_results",
    "matches",
    "objective_frame",
    "pareto_front",
    "row_summary",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, repr=False)
class SearchSummary(Result):
    """What :func:`run_search` did (also written to ``summary.json``).

    Attributes
    ----------
    out : str
        The run's directory.
    run_id : str
        The run's id.
    config : dict
        The settings (:meth:`SearchConfig.to_dict`).
    total : int
        Candidates in the run (the budget).
    reused : int
        Candidates read from finished chunk files.
    computed : int
        Candidates computed in this session.
    redone_bad : int
        Damaged or foreign chunk files set aside (renamed ``*.bad``) and recomputed.
    seconds : float
        Wall-clock time of this session's computation (s).
    rate : float
        Candidates computed per second in this session.
    workers : int
        Number of workers of the runner.
    counts : dict of str to int
        Candidates per status (``ok``, ``fell``, ``no cycle``, ``invalid``) and ``stable``.
    matches : int
        Number of matches (:func:`matches`).
    best : dict or None
        The best-fitness candidate's main values and parameters, None if there are no rows.
    reference : dict
        BASE's gait (:meth:`Reference.to_dict`).
    files : dict of str to str
        Paths of ``chunks``, ``candidates`` and ``summary``.
    """

    out: str
    run_id: str
    config: dict[str, Any]
    total: int
    reused: int
    computed: int
    redone_bad: int
    seconds: float
    rate: float
    workers: int
    counts: dict[str, int]
    matches: int
    best: dict[str, Any] | None
    reference: dict[str, Any]
    files: dict[str, str] = field(default_factory=dict)

    @override
    def summary(self) -> dict[str, Any]:
        return {
            "run_id": self.run_id,
            "total": self.total,
            "computed": self.computed,
            "matches": self.matches,
            "stable": self.counts.get("stable", 0),
            "seconds": self.seconds,
        }


def row_summary(r: pd.Series, space: Space) -> dict[str, Any]:
    """A candidate's main values and parameters, as plain JSON (non-finite numbers as None).

    Parameters
    ----------
    r : pandas.Series
        One row of a run's records.
    space : Space
        The run's search space (its parameter columns).

    Returns
    -------
    dict
        ``index``, ``status``, ``stable``, the objectives' columns, ``fitness``,
        ``message`` and ``parameters`` (path to SI value).
    """
    keys = [
        "index",
        "status",
        "stable",
        "kmc_residual",
        "kmc_worst",
        "gait_distance",
        "max_multiplier",
        "asym_length",
        "asym_time",
        "walk_d_length_left",
        "walk_d_length_right",
        "fitness",
        "message",
    ]
    out = {k: _plain(r[k]) for k in keys}
    out["parameters"] = {n: _plain(r[n]) for n in space.names}
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, (np.floating, float)):
        return None if not math.isfinite(float(v)) else float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def objective_frame(df: pd.DataFrame) -> pd.DataFrame:
    """The objectives of every row (vectorised :func:`objective_values`).

    Parameters
    ----------
    df : pandas.DataFrame
        Candidate records (:func:`columns`).

    Returns
    -------
    pandas.DataFrame
        Columns ``kmc``, ``gait``, ``asymmetry``, ``multiplier`` on ``df``'s index.
    """

    def fin(col: str, dflt: float) -> Any:
        return df[col].astype(float).where(np.isfinite(df[col].astype(float)), dflt)

    return pd.DataFrame(
        {
            "kmc": fin("kmc_residual", 1.0),
            "gait": fin("gait_distance", 1.0),
            "asymmetry": np.maximum(fin("asym_length", 1.0).abs(), fin("asym_time", 1.0).abs()),
            "multiplier": fin("max_multiplier", 2.0),
        },
        index=df.index,
    )


def matches(df: pd.DataFrame, space: Space) -> pd.DataFrame:
    """Stable ``ok`` rows within every threshold of the space, best fitness first.

    Parameters
    ----------
    df : pandas.DataFrame
        Candidate records.
    space : Space
        The search space (its thresholds).

    Returns
    -------
    pandas.DataFrame
        The matching rows, by fitness then index.
    """
    if not len(df):
        return df
    ok = (df["status"] == "ok") & df["stable"].astype(bool)
    obj = objective_frame(df)
    for name, thr in space.thresholds.items():
        ok &= obj[name] <= thr
    return df[ok].sort_values(["fitness", "index"], kind="stable")


@dataclass(frozen=True, eq=False, repr=False)
class SearchResults(Result):
    """A run's dataset (:func:`load_results`): every finished candidate, one row each.

    Attributes
    ----------
    out : str
        The run's directory.
    manifest : dict
        The contents of its ``search.json``.
    base : Walker
        BASE.
    space : Space
        SPACE.
    frame : pandas.DataFrame
        The records of every valid chunk file, in chunk order (chunks not yet done are
        missing); columns :func:`passym.walkers.search.columns`.
    """

    out: str
    manifest: dict[str, Any] = field(repr=False)
    base: Walker = field(repr=False)
    space: Space = field(repr=False)
    frame: pd.DataFrame = field(repr=False)

    @property
    def run_id(self) -> str:
        return str(self.manifest["run_id"])

    def matches(self) -> pd.DataFrame:
        """The matching rows, best fitness first (:func:`matches`).

        Returns
        -------
        pandas.DataFrame
            The rows of the stable ``ok`` candidates within every threshold.
        """
        return matches(self.frame, self.space)

    def counts(self) -> dict[str, int]:
        """Candidates per status.

        Returns
        -------
        dict of str to int
            ``ok``, ``fell``, ``no cycle``, ``invalid`` (every status, zeros included).
        """
        return {s: int((self.frame["status"] == s).sum()) for s in STATUSES}

    def stable(self) -> int:
        """Number of candidates with a stable gait.

        Returns
        -------
        int
            Rows with status ``ok`` and ``stable``.
        """
        df = self.frame
        return int(((df["status"] == CandidateStatus.OK) & df["stable"].astype(bool)).sum())

    @override
    def to_dict(self) -> dict[str, Any]:
        """The run's id, settings and counts (the rows are in :meth:`to_frame`)."""
        return {
            "results": self.out,
            "run_id": self.run_id,
            "config": self.manifest["config"],
            "finished": len(self.frame),
            "planned": int(self.manifest["config"]["budget"]),
            "counts": self.counts(),
            "stable": self.stable(),
            "matches": len(self.matches()),
        }

    def to_frame(self) -> pd.DataFrame:
        """The records, one row per finished candidate.

        Returns
        -------
        pandas.DataFrame
            A copy of :attr:`frame`.
        """
        return self.frame.copy()


def load_results(out: str | os.PathLike[str]) -> SearchResults:
    """The run description, BASE, SPACE and every finished chunk's rows of the run in ``out``.

    Parameters
    ----------
    out : str or os.PathLike
        The run's directory.

    Returns
    -------
    SearchResults
        The run's dataset.

    Raises
    ------
    passym.core.errors.InputError
        If ``out`` holds no search, or ``search.json`` cannot be read.
    """
    path = Path(out)
    man = load_manifest(path)
    if man is None:
        raise InputError(str(path), "", "no search here (search.json is missing)")
    base = build_walker(man["base_parts"], name=man.get("base_name", ""))
    space = space_from_dict(man["space"], base, source=man.get("space_source", "<space>"))
    cfg = SearchConfig(**{**man["config"], "grid_levels": tuple(man["config"]["grid_levels"])})
    cols = columns(space)
    frames = []
    for c in plan(cfg):
        p = chunk_path(path, c.id)
        if p.exists():
            df = read_chunk(p, c, man["run_id"], cols)
            if df is not None:
                frames.append(df)
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=cols)
    return SearchResults(str(out), man, base, space, df)


def pareto_front(x: FloatArray, y: FloatArray) -> NDArray[np.int_]:
    """Indices of the points not dominated in (x, y) (both minimised), by x.

    Parameters
    ----------
    x : numpy.ndarray, shape (n,)
        First objective.
    y : numpy.ndarray, shape (n,)
        Second objective.

    Returns
    -------
    numpy.ndarray of int
        Indices of the non-dominated points, in increasing ``x`` (ties: the least ``y``).
    """
    order = np.lexsort((y, x))
    keep, best = [], math.inf
    for i in order:
        if y[i] < best:
            keep.append(i)
            best = y[i]
    return np.array(keep, dtype=int)
