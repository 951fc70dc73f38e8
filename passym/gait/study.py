"""The walking study of thesis chapter 4: a manifest of trials to outcomes and ANOVA.

:func:`run_study` reads a **manifest** (CSV, one row per walking session), analyses each
session's trial, mirrors left-dominant subjects so that every subject's dominant side plays
the same role, tabulates the per-session outcomes, runs the N-way ANOVA of every asymmetry
outcome over leg length, weight, distraction device and subject (Type III, as thesis
appendix C) with Tukey–Kramer post-hoc comparisons; a caller's figure writer (e.g.
:func:`passym.plots.study.write_figures`, Figs 4.5–4.8) draws from the data.

Notes
-----
**Manifest columns.**

``subject``
    Subject label (any text; the ANOVA treats subjects as a factor).
``session``
    Session number, a positive integer, unique per subject (1–14 in Table 4.1).
``leg_length``
    Leg-length change on the non-dominant side: ``none``, ``small`` or ``large``, or a length
    such as ``"27 mm"`` matched to the nearest of 0, 0.027 and 0.052 m within 5 mm (a bare
    number is read in metres).
``weight``
    Ankle weight on the dominant side: ``none``, ``small``, ``large``, or a mass matched to
    0, 2.3 or 4.6 kg within 0.3 kg (bare numbers in kg).
``distraction``
    ``none`` or ``included`` (also accepted: no/yes, false/true, 0/1, off/on).
``file``
    The session's trial, relative to the manifest's folder: a C3D file (analysed by
    :mod:`passym.gait.trial`) or a *trial summary* CSV (see :func:`read_trial_summary`).
``dominant_side``
    ``left`` or ``right`` (``L``/``R``); the same on all of a subject's rows.
``body_mass``
    Body mass, e.g. ``"82.8 kg"`` (a bare number is kg); the same on all of a subject's rows.

Other columns (e.g. ``combination`` from :func:`passym.gait.protocol.write_plan`) are kept;
a non-blank ``combination`` must agree with the settings of that Table 4.1 row. Rows are
numbered from 1 after the header in error messages.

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
from ..core.units import to_si, ureg
from ..stats.anova import Anova, anova
from ..stats.posthoc import Posthoc, tukey_kramer
from .protocol import DISTRACTION, LEG_LENGTH_M, LEVELS, TABLE_4_1, WEIGHT_KG, find_combination

MANIFEST_COLUMNS: tuple[str, ...] = (
    "subject",
    "session",
    "leg_length",
    "weight",
    "distraction",
    "file",
    "dominant_side",
    "body_mass",
)
#: Measures, their SI unit and a label for tables and figures.
MEASURES: dict[str, tuple[str, str]] = {
    "step_length": ("m", "step length"),
    "step_time": ("s", "step time"),
    "vertical": ("N", "vertical force"),
    "push_off": ("N", "push-off force"),
    "braking": ("N", "braking force"),
}
SIDES: tuple[str, ...] = ("nondominant", "dominant")
#: Factors of the study ANOVA (appendix C: Leg Length, Weight, Device, Subject).
STUDY_FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction", "subject")
#: Factors compared post hoc.
POSTHOC_FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction")

#: The part of each session analysed (§4.1.1: the last thirty seconds).
DEFAULT_WINDOW = "last 30 s"
_LEG_TOL_M = 0.005
_WEIGHT_TOL_KG = 0.3
_DISTRACTION_WORDS = {
    "none": "none",
    "no": "none",
    "false": "none",
    "0": "none",
    "off": "none",
    "without": "none",
    "included": "included",
    "yes": "included",
    "true": "included",
    "1": "included",
    "on": "included",
    "with": "included",
    "device": "included",
}
_SIDE_WORDS = {"left": "left", "l": "left", "right": "right", "r": "right"}

TrialReader = Callable[[Path, float, str], Mapping[str, Any]]
#: ``figures(outcomes, curves, out_dir) -> (files written, notes)``: draws a study's figures.
FigureWriter = Callable[
    [pd.DataFrame, Mapping[int, Mapping[str, np.ndarray]], Path], tuple[list[Path], list[str]]
]


def to_dominance(values: Mapping[str, Any], dominant_side: str) -> dict[str, Any]:
    """Rename ``X_left``/``X_right`` to ``X_nondominant``/``X_dominant``.

    For a right-dominant subject left is the non-dominant side; a left-dominant subject is
    mirrored (his left side is the dominant one), as §4.2 does with the one left-footed
    participant. Keys without a side suffix are kept.

    Parameters
    ----------
    values : mapping of str to object
        Per-side values keyed ``<name>_left`` / ``<name>_right`` (and any others).
    dominant_side : str
        ``"left"`` or ``"right"``.

    Returns
    -------
    dict of str to object
        The same values keyed ``<name>_nondominant`` / ``<name>_dominant``.

    Raises
    ------
    ValueError
        If ``dominant_side`` is neither ``"left"`` nor ``"right"``.
    """
    if dominant_side not in ("left", "right"):
        raise ValueError(f"dominant_side must be 'left' or 'right', got {dominant_side!r}")
    role = (
        {"left": "nondominant", "right": "dominant"}
        if dominant_side == "right"
        else {"left": "dominant", "right": "nondominant"}
    )
    out: dict[str, Any] = {}
    for key, value in values.items():
        base, _, side = key.rpartition("_")
        out[f"{base}_{role[side]}" if base and side in role else key] = value
    return out


# ---------------------------------------------------------------------------- trial input


def read_trial_summary(path: Path) -> dict[str, float]:
    """A trial already reduced to per-side values.

    The CSV has columns ``measure, left, right, unit`` and one row per measure of
    :data:`MEASURES` (any unit of the right dimension, e.g. ``cm`` or ``ms``; converted to
    m, s, N).

    Parameters
    ----------
    path : pathlib.Path
        The trial summary CSV.

    Returns
    -------
    dict of str to float
        ``{"step_length_left": ..., "step_length_right": ..., ...}`` for every measure
        (m, s, N; forces as magnitudes; NaN for a blank cell).

    Raises
    ------
    InputError
        If the file cannot be read, or a column, measure, number or unit is wrong.
    """
    try:
        table = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(str(path), "", f"not a readable trial summary CSV ({exc})") from None
    need = ["measure", "left", "right", "unit"]
    for col in need:
        if col not in table.columns:
            raise InputError(
                str(path), col, "required column is missing (columns: measure, left, right, unit)"
            )
    out: dict[str, float] = {}
    for i, rec in enumerate(table.to_dict("records"), start=1):
        measure = rec["measure"].strip()
        if measure not in MEASURES:
            raise InputError(
                str(path),
                f"row {i}, column measure",
                f"unknown measure {measure!r} (known: {', '.join(MEASURES)})",
            )
        unit = MEASURES[measure][0]
        for side in ("left", "right"):
            text = rec[side].strip()
            if text == "" or text.lower() == "nan":
                out[f"{measure}_{side}"] = math.nan
                continue
            try:
                q = ureg.Quantity(float(text), ureg.Unit(rec["unit"].strip() or unit))
                value = float(q.to(unit).magnitude)
            except ValueError:
                raise InputError(
                    str(path), f"row {i}, column {side}", f"{text!r} is not a number"
                ) from None
            except Exception:  # pint: unknown unit or wrong dimension
                raise InputError(
                    str(path),
                    f"row {i}, column unit",
                    f"{rec['unit']!r} is not a unit of {MEASURES[measure][1]} "
                    f"(expected units like {unit})",
                ) from None
            out[f"{measure}_{side}"] = abs(value) if unit == "N" else value
    missing = [m for m in MEASURES if f"{m}_left" not in out]
    if missing:
        raise InputError(str(path), "measure", f"missing rows for {', '.join(missing)}")
    return out


def _trial_module() -> Any | None:
    try:
        from . import trial
    except ImportError:
        return None
    return trial


def outcomes_from_trial(
    path: str | Path, body_mass: float, dominant_side: str, *, window: str | None = DEFAULT_WINDOW
) -> dict[str, Any]:
    """Per-session outcomes of one trial, by dominance.

    Parameters
    ----------
    path : str or pathlib.Path
        A trial summary CSV (:func:`read_trial_summary`) or a C3D trial (analysed by
        :mod:`passym.gait.trial`).
    body_mass : float
        Subject body mass (kg), passed to the trial analysis.
    dominant_side : str
        ``"left"`` or ``"right"``.
    window : str or None, optional
        Part of a C3D trial to analyse (default the last 30 s, as §4.1.1 evaluates only the
        last thirty seconds of each session to avoid adaptation; a shorter file is used
        whole and flagged ``short_window``). Trial summaries are taken as they are.

    Returns
    -------
    dict
        ``{measure}_nondominant`` and ``{measure}_dominant`` for every measure of
        :data:`MEASURES` (m, s, N; forces as magnitudes), and optionally
        ``vertical_curve_nondominant``/``_dominant``: the mean vertical force over stance,
        sampled at 0–100 % of stance (N); from C3D trials also ``steps_*`` and
        ``contacts_*`` (how many steps and clean plate contacts the means use) and
        ``flags`` (the trial analysis's flag codes, ``;``-separated).
    """
    p = Path(path)
    if p.suffix.lower() == ".csv":
        return to_dominance(read_trial_summary(p), dominant_side)
    trial = _trial_module()
    if trial is None:
        raise InputError(
            str(p),
            "",
            "C3D trials need passym.gait.trial, which is not "
            "available; give a trial summary CSV instead",
        )
    return to_dominance(_from_trial_module(trial, p, body_mass, window), dominant_side)


#: Study measure -> parameter of :func:`passym.gait.trial.analyse_trial`'s summary.
TRIAL_PARAMETERS: dict[str, str] = {
    "step_length": "step_length",
    "step_time": "step_time",
    "vertical": "peak_vertical",
    "push_off": "peak_propulsive",
    "braking": "peak_braking",
}
#: Samples of the stance-normalised force curves (0, 1, ..., 100 % of stance).
CURVE_POINTS = 101


def _from_trial_module(
    trial: Any, path: Path, body_mass: float, window: str | None
) -> dict[str, Any]:
    """Adapter to :func:`passym.gait.trial.analyse_trial`: per-side means (left/right keys),
    the mean stance curve of the vertical force per side, the step counts and the flags."""
    analysis = trial.analyse_trial(
        path, window=window, body_mass=body_mass, allow_short_window=True
    )
    summary = analysis.report["summary"]
    out: dict[str, Any] = {}
    for measure, param in TRIAL_PARAMETERS.items():
        for side in ("left", "right"):
            mean = summary[side][param]["mean"]
            out[f"{measure}_{side}"] = math.nan if mean is None else float(mean)
            if measure in ("step_length", "vertical"):
                out[f"{'steps' if measure == 'step_length' else 'contacts'}_{side}"] = int(
                    summary[side][param]["n"]
                )
    out.update(_stance_curves(analysis.series))
    out["flags"] = ";".join(sorted({f["code"] for f in analysis.report.get("flags", [])}))
    return out


def _stance_curves(series: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """Mean vertical force (N) over the clean plate contacts of each side, resampled to
    :data:`CURVE_POINTS` points from heel strike to toe-off."""
    t = np.asarray(series.get("t_analog", []), dtype=float)
    forces = series.get("plate_forces", {})
    curves: dict[str, list[np.ndarray]] = {"left": [], "right": []}
    for step in series.get("steps", []):
        plate, hs, to = step.get("plate"), step.get("heel_strike"), step.get("toe_off")
        if plate is None or hs is None or to is None or plate not in forces:
            continue
        sel = (t >= hs) & (t <= to)
        if sel.sum() < 3:
            continue
        fz = np.asarray(forces[plate])[sel, 2]
        grid = np.linspace(hs, to, CURVE_POINTS)
        curves[step["side"]].append(np.interp(grid, t[sel], fz))
    return {f"vertical_curve_{side}": np.mean(c, axis=0) for side, c in curves.items() if c}


# ---------------------------------------------------------------------------- manifest


@dataclass(frozen=True)
class ManifestRow:
    """One validated manifest row (SI values).

    Attributes
    ----------
    row : int
        Row number, from 1 after the header.
    subject : str
        Subject label.
    session : int
        Session number (≥ 1, unique per subject).
    leg_length, weight : str
        Level names, one of :data:`~passym.gait.protocol.LEVELS`.
    distraction : str
        ``"none"`` or ``"included"``.
    file : pathlib.Path
        The session's trial (resolved against the manifest's folder; exists).
    dominant_side : str
        ``"left"`` or ``"right"``.
    body_mass : float
        Body mass (kg).
    extra : mapping of str to str
        The row's other columns (e.g. ``combination``).
    """

    row: int
    subject: str
    session: int
    leg_length: str
    weight: str
    distraction: str
    file: Path
    dominant_side: str
    body_mass: float
    extra: Mapping[str, str] = field(default_factory=dict)


def _where(i: int, col: str) -> str:
    return f"row {i}, column {col}"


def _quantity(text: str, kind: str, src: str, where: str) -> float:
    """``"80 kg"`` or a bare number (already in SI) to an SI float."""
    t = text.strip()
    try:
        bare = float(t)
    except ValueError:
        return to_si(t, kind, source=src, field=where)
    return to_si(bare, kind, source=src, field=where, allow_bare=True)


def _level(
    text: str, table: Mapping[str, float], kind: str, tol: float, src: str, where: str
) -> str:
    t = text.strip().lower()
    if t in table:
        return t
    if t == "":
        raise InputError(src, where, f"is blank; expected {', '.join(LEVELS)}")
    try:
        value = _quantity(text, kind, src, where)
    except InputError:
        raise InputError(
            src, where, f"{text!r} is not one of {', '.join(LEVELS)} or a {kind} with units"
        ) from None
    name, ref = min(table.items(), key=lambda kv: abs(kv[1] - value))
    if abs(ref - value) > tol:
        choices = ", ".join(f"{v:g}" for v in table.values())
        raise InputError(
            src, where, f"{text!r} is not one of the study's settings ({choices} in SI units)"
        )
    return name


def read_manifest(path: str | Path) -> list[ManifestRow]:
    """Read and check a manifest (see the module docstring for its columns).

    Parameters
    ----------
    path : str or pathlib.Path
        The manifest CSV.

    Returns
    -------
    list of ManifestRow
        The rows in file order.

    Raises
    ------
    InputError
        One line naming the row and column of the first problem.
    """
    p = Path(path)
    src = str(p)
    try:
        table = pd.read_csv(p, dtype=str, keep_default_na=False, skipinitialspace=True)
    except FileNotFoundError:
        raise InputError(src, "", "no such file") from None
    except pd.errors.EmptyDataError:
        raise InputError(src, "", "is empty") from None
    except (OSError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise InputError(
            src, "", f"not a readable CSV file ({' '.join(str(exc).split())})"
        ) from None
    table.columns = [str(c).strip() for c in table.columns]
    for col in MANIFEST_COLUMNS:
        if col not in table.columns:
            raise InputError(
                src, col, f"required column is missing (need {', '.join(MANIFEST_COLUMNS)})"
            )
    if table.empty:
        raise InputError(src, "", "has no rows")
    rows: list[ManifestRow] = []
    seen: dict[tuple[str, int], int] = {}
    per_subject: dict[str, tuple[int, str, float]] = {}
    for i, rec in enumerate(table.to_dict("records"), start=1):
        subject = rec["subject"].strip()
        if not subject:
            raise InputError(src, _where(i, "subject"), "is blank")
        try:
            session = int(rec["session"].strip())
        except ValueError:
            raise InputError(
                src, _where(i, "session"), f"{rec['session']!r} is not a whole number"
            ) from None
        if session < 1:
            raise InputError(src, _where(i, "session"), f"must be 1 or more, got {session}")
        if (subject, session) in seen:
            raise InputError(
                src,
                _where(i, "session"),
                f"subject {subject} session {session} is already on row {seen[(subject, session)]}",
            )
        seen[(subject, session)] = i
        leg = _level(
            rec["leg_length"], LEG_LENGTH_M, "length", _LEG_TOL_M, src, _where(i, "leg_length")
        )
        weight = _level(rec["weight"], WEIGHT_KG, "mass", _WEIGHT_TOL_KG, src, _where(i, "weight"))
        dtext = rec["distraction"].strip().lower()
        if dtext not in _DISTRACTION_WORDS:
            raise InputError(
                src,
                _where(i, "distraction"),
                f"{rec['distraction']!r} is not one of {', '.join(DISTRACTION)}",
            )
        distraction = _DISTRACTION_WORDS[dtext]
        side = _SIDE_WORDS.get(rec["dominant_side"].strip().lower())
        if side is None:
            raise InputError(
                src, _where(i, "dominant_side"), f"{rec['dominant_side']!r} is not left or right"
            )
        btext = rec["body_mass"].strip()
        if not btext:
            raise InputError(src, _where(i, "body_mass"), 'is blank; give e.g. "82.8 kg"')
        mass = _quantity(btext, "mass", src, _where(i, "body_mass"))
        if not mass > 0:
            raise InputError(src, _where(i, "body_mass"), f"must be positive, got {btext!r}")
        if subject in per_subject:
            first, side0, mass0 = per_subject[subject]
            if side != side0:
                raise InputError(
                    src,
                    _where(i, "dominant_side"),
                    f"subject {subject} is {side0}-dominant on row {first}",
                )
            if not math.isclose(mass, mass0, rel_tol=1e-9):
                raise InputError(
                    src,
                    _where(i, "body_mass"),
                    f"subject {subject} has body mass {mass0:g} kg on row {first}",
                )
        else:
            per_subject[subject] = (i, side, mass)
        ftext = rec["file"].strip()
        if not ftext:
            raise InputError(src, _where(i, "file"), "is blank; give the session's trial file")
        fpath = Path(ftext)
        if not fpath.is_absolute():
            fpath = p.parent / fpath
        if not fpath.is_file():
            raise InputError(src, _where(i, "file"), f"no such file {ftext!r}")
        extra = {k: str(v) for k, v in rec.items() if k not in MANIFEST_COLUMNS}
        comb = extra.get("combination", "").strip()
        if comb:
            number = int(comb) if comb.isdigit() else 0
            if not 1 <= number <= len(TABLE_4_1):
                raise InputError(
                    src,
                    _where(i, "combination"),
                    f"{comb!r} is not a Table 4.1 combination (1-{len(TABLE_4_1)})",
                )
            row = TABLE_4_1[number - 1]
            if row.key != (leg, weight, distraction):
                raise InputError(
                    src,
                    _where(i, "combination"),
                    f"combination {comb} is "
                    f"{'/'.join(row.key)}, but the row says {leg}/{weight}/"
                    f"{distraction}",
                )
        rows.append(
            ManifestRow(i, subject, session, leg, weight, distraction, fpath, side, mass, extra)
        )
    return rows


# ---------------------------------------------------------------------------- the study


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


def _combination_number(row: ManifestRow) -> int | None:
    comb = row.extra.get("combination", "").strip()
    if comb:
        return int(comb)
    c = find_combination(row.leg_length, row.weight, row.distraction)
    return None if c is None else c.number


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
            raise InputError(source, _where(r.row, "file"), str(exc)) from None
        rec: dict[str, Any] = {
            "subject": r.subject,
            "session": r.session,
            "combination": _combination_number(r),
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
