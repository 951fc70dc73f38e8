"""The walking study of thesis chapter 4: a manifest of trials to outcomes and ANOVA.

:func:`run_study` reads a **manifest** (CSV, one row per walking session), analyses each
session's trial, mirrors left-dominant subjects so that every subject's dominant side plays
the same role, tabulates the per-session outcomes, runs the N-way ANOVA of every asymmetry
outcome over leg length, weight, distraction device and subject (Type III, as thesis
appendix C) with Tukey–Kramer post-hoc comparisons; a caller's figure writer (e.g.
:func:`passym.plots.study.write_figures`, Figs 4.5–4.8) draws from the data.

Notes
-----
The manifest's columns are in :mod:`passym.gait.manifest`; a session's outcomes come from
:mod:`passym.gait.outcomes`.

**Outcomes.** For each measure — step length (m), step time (s), and the peak vertical, push-off
(propulsive) and braking ground-reaction forces (N, magnitudes) — the table holds the
non-dominant and dominant values, their difference ``_diff = non-dominant − dominant`` and
the asymmetry by thesis eq. 3.29 (:func:`passym.core.symmetry.asymmetry`),

    ``_asym = 100 · (L − R) / (0.5 (L + R))``  (percent; NaN when a side has no value or
    the mean is zero, also for two zeros: a session without that measure),

with L the non-dominant and R the dominant side: for the nine right-dominant subjects of
§4.2 that is exactly (left − right), and the left-dominant subject is mirrored. The
``combination`` column is the manifest's, or else the first Table 4.1 row with the same
settings (a baseline session is then combination 1).
"""

from __future__ import annotations

import functools
import io
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from typing_extensions import override

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.results import Result
from ..core.symmetry import asymmetry
from ..stats.anova import Anova, anova
from ..stats.posthoc import Posthoc, tukey_kramer
from .manifest import MANIFEST_COLUMNS, ManifestRow, cell, read_manifest
from .outcomes import (
    CURVE_POINTS,
    DEFAULT_WINDOW,
    MEASURES,
    SIDES,
    TRIAL_PARAMETERS,
    TrialReader,
    outcomes_from_trial,
    read_trial_summary,
    to_dominance,
)
from .protocol import DISTRACTION, LEG_LENGTH_M, LEVELS, WEIGHT_KG

__all__ = [
    "CURVE_POINTS",
    "DEFAULT_WINDOW",
    "MANIFEST_COLUMNS",
    "MEASURES",
    "POSTHOC_FACTORS",
    "SIDES",
    "STUDY_FACTORS",
    "TRIAL_PARAMETERS",
    "FigureWriter",
    "ManifestRow",
    "StudyResult",
    "TrialReader",
    "analyse",
    "outcome_columns",
    "outcomes_from_trial",
    "read_manifest",
    "read_trial_summary",
    "run_study",
    "tabulate",
    "to_dominance",
]

#: Factors of the study ANOVA (appendix C: Leg Length, Weight, Device, Subject).
STUDY_FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction", "subject")
#: Factors compared post hoc.
POSTHOC_FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction")
#: ``figures(outcomes, curves, out_dir) -> (files written, notes)``: draws a study's figures.
FigureWriter = Callable[
    [pd.DataFrame, Mapping[int, Mapping[str, np.ndarray]], Path], tuple[list[Path], list[str]]
]


@dataclass(frozen=True, repr=False)
class StudyResult(Result):
    """Everything :func:`run_study` computed and wrote.

    ``outcomes`` has one row per session; ``anovas`` and ``posthocs`` are keyed by outcome
    column (``step_length_asym``, ...); ``curves`` holds the mean vertical-force curves
    by position of the session in ``outcomes`` and side, when the trials provide them;
    ``files`` lists what was written.

    Attributes
    ----------
    outcomes : pandas.DataFrame
        One row per session: settings, per-side values (m, s, N), ``_diff`` and ``_asym``
        (%) columns of every measure.
    anovas : mapping of str to Anova
        Outcome column -> its Type III ANOVA.
    posthocs : mapping of str to tuple of Posthoc
        Outcome column -> Tukey–Kramer comparisons, one per post-hoc factor used.
    factors : tuple of str
        The ANOVA factors used (single-level factors are left out).
    files : tuple of pathlib.Path
        Every file written.
    notes : tuple of str
        What was left out and why.
    curves : mapping of int to mapping of str to numpy.ndarray
        Session position -> side (``"nondominant"``/``"dominant"``) -> mean vertical force
        over stance, shape ``(CURVE_POINTS,)`` (N).
    """

    outcomes: pd.DataFrame
    anovas: Mapping[str, Anova]
    posthocs: Mapping[str, tuple[Posthoc, ...]]
    factors: tuple[str, ...]
    files: tuple[Path, ...]
    notes: tuple[str, ...]
    curves: Mapping[int, Mapping[str, np.ndarray]] = field(repr=False, default_factory=dict)

    def to_frame(self) -> pd.DataFrame:
        """The outcomes table, one row per session.

        Returns
        -------
        pandas.DataFrame
            :attr:`outcomes`.
        """
        return self.outcomes

    @override
    def summary(self) -> dict[str, Any]:
        return {
            "sessions": int(len(self.outcomes)),
            "subjects": int(self.outcomes["subject"].nunique()),
            "outcomes": len(self.anovas),
            "notes": len(self.notes),
        }

    @override
    def to_dict(self) -> dict[str, Any]:
        """The result as a JSON-ready summary.

        Returns
        -------
        dict of str to object
            ``sessions`` and ``subjects`` counts, ``factors``, every ``anova`` and
            ``posthoc`` table (as dicts and rows), ``files`` (str) and ``notes``.
        """
        return {
            "sessions": int(len(self.outcomes)),
            "subjects": int(self.outcomes["subject"].nunique()),
            "factors": list(self.factors),
            "anova": {k: a.to_dict() for k, a in self.anovas.items()},
            "posthoc": {
                k: [row for ph in v for row in ph.rows()] for k, v in self.posthocs.items()
            },
            "files": [str(f) for f in self.files],
            "notes": list(self.notes),
        }


def outcome_columns() -> list[str]:
    """The asymmetry outcomes analysed by ANOVA, in order.

    Returns
    -------
    list of str
        ``<measure>_asym`` for every measure of :data:`MEASURES`.
    """
    return [f"{m}_asym" for m in MEASURES]


def tabulate(
    rows: Sequence[ManifestRow], reader: TrialReader, *, source: str = "manifest"
) -> tuple[pd.DataFrame, dict[int, dict[str, np.ndarray]]]:
    """Analyse every session's trial; the outcomes table and any force curves.

    A trial the analysis refuses is reported as an error of its manifest row.

    Parameters
    ----------
    rows : sequence of ManifestRow
        The sessions, from :func:`read_manifest`.
    reader : callable
        ``reader(path, body_mass, dominant_side) -> mapping``, as
        :func:`outcomes_from_trial`.
    source : str, optional
        Names the manifest in error messages.

    Returns
    -------
    table : pandas.DataFrame
        The outcomes, one row per session (levels as ordered categoricals).
    curves : dict of int to dict of str to numpy.ndarray
        Row position -> side -> mean vertical-force curve over stance (N), where the
        reader gives one.

    Raises
    ------
    InputError
        Naming the manifest row whose trial the analysis refused.
    """
    records: list[dict[str, Any]] = []
    curves: dict[int, dict[str, np.ndarray]] = {}
    for r in rows:
        try:
            values = dict(reader(r.file, r.body_mass, r.dominant_side))
        except InputError as exc:
            raise InputError(source, cell(r.row, "file"), str(exc)) from None
        rec: dict[str, Any] = {
            "subject": r.subject,
            "session": r.session,
            "combination": r.combination,
            "leg_length": r.leg_length,
            "weight": r.weight,
            "distraction": r.distraction,
            "leg_length_m": LEG_LENGTH_M[r.leg_length],
            "weight_kg": WEIGHT_KG[r.weight],
            "dominant_side": r.dominant_side,
            "mirrored": r.dominant_side == "left",
            "body_mass": r.body_mass,
            "file": str(r.file),
        }
        for m in MEASURES:
            nd = float(values.get(f"{m}_nondominant", math.nan))
            d = float(values.get(f"{m}_dominant", math.nan))
            rec[f"{m}_nondominant"], rec[f"{m}_dominant"] = nd, d
            rec[f"{m}_diff"] = nd - d
            rec[f"{m}_asym"] = asymmetry(nd, d, percent=True, zero_when_equal=False)
        for side in SIDES:
            for count in ("steps", "contacts"):
                if f"{count}_{side}" in values:
                    rec[f"{count}_{side}"] = int(values[f"{count}_{side}"])
            c = values.get(f"vertical_curve_{side}")
            if c is not None:
                curves.setdefault(len(records), {})[side] = np.asarray(c, dtype=float)
        if "flags" in values:
            rec["flags"] = str(values["flags"])
        records.append(rec)
    table = pd.DataFrame(records)
    table["leg_length"] = pd.Categorical(table["leg_length"], categories=list(LEVELS))
    table["weight"] = pd.Categorical(table["weight"], categories=list(LEVELS))
    table["distraction"] = pd.Categorical(table["distraction"], categories=list(DISTRACTION))
    table["combination"] = table["combination"].astype("Int64")
    return table, curves


def analyse(
    table: pd.DataFrame,
    *,
    factors: Sequence[str] = STUDY_FACTORS,
    posthoc_factors: Sequence[str] = POSTHOC_FACTORS,
    alpha: float = 0.05,
    source: str = "study",
) -> tuple[dict[str, Anova], dict[str, tuple[Posthoc, ...]], tuple[str, ...], list[str]]:
    """ANOVA (linear model, Type III) of every asymmetry outcome, and post-hoc tests.

    Factors with a single level in the data (e.g. one subject, no device sessions) are left
    out, with a note.

    Parameters
    ----------
    table : pandas.DataFrame
        Outcomes table, from :func:`tabulate`.
    factors : sequence of str, optional
        ANOVA factors (columns of ``table``).
    posthoc_factors : sequence of str, optional
        Factors compared post hoc (those used in the ANOVA).
    alpha : float, optional
        Family-wise level of the post-hoc intervals.
    source : str, optional
        Names the data in error messages.

    Returns
    -------
    anovas : dict of str to Anova
        Outcome column -> ANOVA (outcomes with no value are skipped).
    posthocs : dict of str to tuple of Posthoc
        Outcome column -> Tukey–Kramer comparisons.
    used : tuple of str
        The factors used.
    notes : list of str
        What was left out and why.
    """
    notes: list[str] = []
    used = []
    for f in factors:
        n = table[f].nunique(dropna=True)
        if n < 2:
            notes.append(f"factor {f} has a single level in the data and is left out of the ANOVA")
        else:
            used.append(f)
    anovas: dict[str, Anova] = {}
    posthocs: dict[str, tuple[Posthoc, ...]] = {}
    for col in outcome_columns():
        if table[col].notna().sum() == 0:
            notes.append(f"{col}: no session has a value; no ANOVA")
            continue
        try:
            result = anova(table, col, used, model="linear", sstype=3, source=source)
        except InputError as exc:
            notes.append(f"{col}: no ANOVA ({exc.problem})")
            continue
        anovas[col] = result
        if result.dropped:
            notes.append(f"{col}: {result.dropped} session(s) without a value were skipped")
        posthocs[col] = tuple(
            tukey_kramer(result, f, alpha=alpha) for f in posthoc_factors if f in used
        )
    return anovas, posthocs, tuple(used), notes


def _csv(frame: pd.DataFrame) -> str:
    buf = io.StringIO()
    frame.to_csv(buf, index=False, lineterminator="\n")
    return buf.getvalue()


def run_study(
    manifest_csv: str | Path,
    out_dir: str | Path,
    *,
    alpha: float = 0.05,
    window: str | None = DEFAULT_WINDOW,
    figures: FigureWriter | None = None,
    reader: TrialReader | None = None,
) -> StudyResult:
    """Run the chapter-4 analysis of the sessions listed in ``manifest_csv``.

    Parameters
    ----------
    manifest_csv : str or pathlib.Path
        The manifest (columns in the module docstring).
    out_dir : str or pathlib.Path
        Folder for the outputs (created): ``outcomes.csv`` (one row per session),
        ``anova.txt`` (every table as in appendix C), ``anova_<outcome>.csv`` and
        ``posthoc_<outcome>.csv`` per asymmetry outcome, ``summary.json``, and what
        ``figures`` draws.
    alpha : float, optional
        Family-wise level of the post-hoc intervals.
    window : str or None, optional
        Part of each C3D trial analysed (default the last 30 s, §4.1.1); ``None`` or
        ``"all"`` for the whole file.
    figures : callable or None, optional
        Draws the figures, ``figures(outcomes, curves, out_dir) -> (files, notes)`` (e.g.
        :func:`passym.plots.study.write_figures`); ``None`` draws none.
    reader : callable or None, optional
        The trial analysis, ``reader(path, body_mass, dominant_side) -> dict``; default
        :func:`outcomes_from_trial`.

    Returns
    -------
    StudyResult
        The outcomes, ANOVAs, post-hoc tests, files written and notes.

    Raises
    ------
    InputError
        On a bad manifest row or a trial the analysis refuses.
    """
    rows = read_manifest(manifest_csv)
    table, curves = tabulate(
        rows,
        reader or functools.partial(outcomes_from_trial, window=window),
        source=str(manifest_csv),
    )
    anovas, posthocs, used, notes = analyse(table, alpha=alpha, source=str(manifest_csv))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [write_atomic(out / "outcomes.csv", _csv(table))]
    texts = []
    for col, result in anovas.items():
        texts.append(
            result.format(title=f"{MEASURES[col[:-5]][1].capitalize()} asymmetry (%) ANOVA")
        )
        written.append(write_atomic(out / f"anova_{col}.csv", _csv(result.to_frame())))
        ph = posthocs.get(col, ())
        frame = (
            pd.concat([p.to_frame() for p in ph], ignore_index=True)
            if ph
            else pd.DataFrame(
                columns=["factors", "group1", "group2", "diff", "lower", "upper", "p"]
            )
        )
        written.append(write_atomic(out / f"posthoc_{col}.csv", _csv(frame)))
    if texts:
        written.append(write_atomic(out / "anova.txt", "\n\n".join(texts) + "\n"))
    if figures is not None:
        drawn, figure_notes = figures(table, curves, out)
        written.extend(drawn)
        notes.extend(figure_notes)
    study = StudyResult(table, anovas, posthocs, used, tuple(written), tuple(notes), curves)
    summary = study.to_dict()
    summary["files"].append(str(out / "summary.json"))
    written.append(
        write_atomic(out / "summary.json", json.dumps(summary, indent=2, default=float) + "\n")
    )
    return StudyResult(table, anovas, posthocs, used, tuple(written), tuple(notes), curves)
