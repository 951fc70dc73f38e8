"""A session's outcomes: per-side values of one trial, renamed by dominance.

A trial is a C3D file (analysed by :func:`passym.gait.trial.analyse_trial`) or a *trial
summary* CSV (:func:`read_trial_summary`). Left and right become non-dominant and dominant
(:func:`to_dominance`), so that a left-dominant subject is mirrored.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..core.errors import InputError
from ..core.units import ureg
from .trial import analyse_trial

#: Measures, their SI unit and a label for tables and figures.
MEASURES: dict[str, tuple[str, str]] = {
    "step_length": ("m", "step length"),
    "step_time": ("s", "step time"),
    "vertical": ("N", "vertical force"),
    "push_off": ("N", "push-off force"),
    "braking": ("N", "braking force"),
}
SIDES: tuple[str, ...] = ("nondominant", "dominant")
#: The part of each session analysed (§4.1.1: the last thirty seconds).
DEFAULT_WINDOW = "last 30 s"

TrialReader = Callable[[Path, float, str], Mapping[str, Any]]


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
    return to_dominance(_from_trial(p, body_mass, window), dominant_side)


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


def _from_trial(path: Path, body_mass: float, window: str | None) -> dict[str, Any]:
    """Per-side means (left/right keys) of :func:`passym.gait.trial.analyse_trial`, the mean
    stance curve of the vertical force per side, the step counts and the flags."""
    analysis = analyse_trial(path, window=window, body_mass=body_mass, allow_short_window=True)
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
