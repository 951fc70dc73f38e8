"""A synthetic walking study with known effects: C3D trials of the Table 4.1 protocol.

:func:`write_synthetic_study` makes ``subjects`` simulated people walk the 14 sessions of
Table 4.1 (:mod:`passym.gait.protocol`, the order of sessions 3–13 randomised per subject by
the same seed), writes every session as a split-belt treadmill C3D trial with
:func:`passym.gait.synthetic.write_synthetic_trial`, and writes a manifest that
:func:`passym.gait.study.run_study` reads. It returns the truth: the effects built in, each
subject's make-up and each session's intended and realised asymmetries.

The effects built in are :mod:`passym.gait.synthetic_effects` (**invented for
demonstration**), the subjects :mod:`passym.gait.synthetic_subjects`.

Trials are short — by default 8 s of which the last 6 s (:data:`DEFAULT_WINDOW`) are meant
to be analysed, instead of the thesis's two-minute sessions with their last 30 s — so a
10 subject × 14 session study writes and analyses in well under a minute. Pass
``window=study.window`` to ``run_study``.

Determinism: everything follows from ``seed``. The draws of subject ``s`` come from
``numpy.random.default_rng([seed, s, k])`` (``k = 0`` for the subject, ``k`` = session
number for a session), so adding subjects never changes the first ones.

All values SI (m, s, N, kg) except asymmetries (%).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.results import Result
from ..core.symmetry import asymmetry
from .outcomes import TRIAL_PARAMETERS
from .protocol import DISTRACTION, LEVELS, PLAN_COLUMNS, SETTING_COLUMNS, plan_frame, session_plan
from .symmetry import STEP_KEY
from .synthetic import SyntheticTruth, TrialTruth, write_synthetic_trial
from .synthetic_effects import FACTORS, MEASURE_NAMES, Effects, effect_rows
from .synthetic_subjects import Population, SubjectTruth, make_subject, split_asymmetry, to_sides

__all__ = [
    "DEFAULT_DURATION",
    "DEFAULT_WINDOW",
    "FACTORS",
    "MEASURE_NAMES",
    "Effects",
    "Population",
    "SubjectTruth",
    "SyntheticStudy",
    "effect_rows",
    "make_subject",
    "write_synthetic_study",
]

#: The part of each synthetic trial meant to be analysed (the trials last DEFAULT_DURATION s).
DEFAULT_WINDOW = "last 6 s"
DEFAULT_DURATION = 8.0
#: Study measure -> (TrialTruth field, realised-step key): the trial analysis's names.
_TRUTH_FIELD = {m: (p, STEP_KEY.get(p, p)) for m, p in TRIAL_PARAMETERS.items()}


@dataclass(frozen=True, repr=False)
class SyntheticStudy(Result):
    """What :func:`write_synthetic_study` wrote and the truth behind it.

    ``sessions`` has one row per session: the plan's columns, ``dominant_side``,
    ``body_mass``, ``file`` and per measure ``{m}_true_asym`` (the intended asymmetry,
    before per-step variability) and ``{m}_realised_asym`` (from the steps the trial
    actually holds in :attr:`window`, as generated).

    Attributes
    ----------
    out_dir : pathlib.Path
        The folder written.
    manifest : pathlib.Path
        ``manifest.csv`` for :func:`passym.gait.study.run_study`.
    truth_file : pathlib.Path
        ``truth.json``: effects, population and subjects.
    seed : int
        The seed everything follows from.
    window : str
        The part of each trial meant for analysis, e.g. ``"last 6 s"``.
    duration : float
        Length of each trial (s).
    effects : Effects
        The effects built in.
    population : Population
        How the subjects were drawn.
    subjects : tuple of SubjectTruth
        Each subject's make-up.
    sessions : pandas.DataFrame
        One row per session (see above).
    files : tuple of pathlib.Path
        Every file written.
    """

    out_dir: Path
    manifest: Path
    truth_file: Path
    seed: int
    window: str
    duration: float
    effects: Effects
    population: Population
    subjects: tuple[SubjectTruth, ...]
    sessions: pd.DataFrame = field(repr=False)
    files: tuple[Path, ...] = field(repr=False, default=())

    def to_dict(self) -> dict[str, Any]:
        """The truth as a JSON-ready mapping (what ``truth.json`` holds).

        Returns
        -------
        dict of str to object
            Seed, counts, window, duration (s), file names, effects, population, every
            subject's truth and a note that the effects are invented.
        """
        return {
            "synthetic": True,
            "seed": self.seed,
            "subjects": len(self.subjects),
            "sessions": len(self.sessions),
            "window": self.window,
            "duration_s": self.duration,
            "manifest": self.manifest.name,
            "truth": self.truth_file.name,
            "effects": self.effects.to_dict(),
            "population": asdict(self.population),
            "subject_truth": [s.to_dict() for s in self.subjects],
            "note": "invented effects for demonstration (loosely shaped on thesis §4.3); "
            "asymmetries are eq. 3.29 in %, non-dominant minus dominant",
        }


def _realised(truth: SyntheticTruth, w0: float, w1: float) -> dict[str, float]:
    """Per-side means of the generated steps whose heel strike lies in the window."""
    lo, hi = truth.t0 + w0 - 1e-9, truth.t0 + w1 + 1e-9
    out: dict[str, float] = {}
    for measure, (_, key) in _TRUTH_FIELD.items():
        for side in ("left", "right"):
            vals = []
            for s in truth.steps:
                if s["side"] != side or not lo <= s["heel_strike"] <= hi or s[key] is None:
                    continue
                if key == "time" and s["heel_strike"] - s["time"] < lo:
                    continue
                if key.startswith("peak") and (s["toe_off"] is None or s["toe_off"] > hi):
                    continue
                vals.append(s[key])
            out[f"{measure}_{side}"] = float(np.mean(vals)) if vals else math.nan
    return out


def write_synthetic_study(
    out_dir: str | Path,
    subjects: int = 10,
    seed: int = 0,
    *,
    effects: Effects | None = None,
    population: Population | None = None,
    duration: float = DEFAULT_DURATION,
    window: str = DEFAULT_WINDOW,
    point_rate: float = 100.0,
    analog_rate: float = 200.0,
    step_variability: float = 0.01,
) -> SyntheticStudy:
    """Write a synthetic Table 4.1 study under ``out_dir`` and return its truth.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        Folder (created): ``trials/sNN_sessionMM.c3d``, ``manifest.csv`` (for
        :func:`passym.gait.study.run_study`), ``truth.json`` (effects, subjects) and
        ``truth_sessions.csv`` (intended and realised asymmetry of every session).
    subjects, seed : int
        Number of subjects (numbered 1..N) and the seed (integer >= 0) of the session
        orders and of every random draw.
    effects : Effects or None, optional
        The built-in effects (default: invented, see :class:`Effects`).
    population : Population or None, optional
        How subjects are drawn (default: see :class:`Population`).
    duration : float, optional
        Length of each trial (s), at least 3 s.
    window : str, optional
        The part meant for analysis (``run_study``'s ``window``, e.g. ``"last 6 s"``); it
        must fit in the trial.
    point_rate, analog_rate : float, optional
        Marker and force-plate sample rates (Hz).
    step_variability : float, optional
        Relative SD of each step's time, landing point, stance and force peaks, in
        ``[0, 0.1]``.

    Returns
    -------
    SyntheticStudy
        The files written and the truth behind them.

    Raises
    ------
    InputError
        On a bad number of subjects, seed, duration, step variability or window.
    """
    from .trial import parse_window

    if isinstance(subjects, bool) or not isinstance(subjects, int) or subjects < 1:
        raise InputError(
            "synthetic study", "subjects", f"must be an integer >= 1, got {subjects!r}"
        )
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("synthetic study", "seed", f"must be an integer >= 0, got {seed!r}")
    if not (math.isfinite(duration) and duration >= 3.0):
        raise InputError("synthetic study", "duration", f"must be at least 3 s, got {duration!r}")
    if not 0 <= step_variability <= 0.1:
        raise InputError(
            "synthetic study", "step_variability", f"must be in [0, 0.1], got {step_variability!r}"
        )
    w0, w1, _ = parse_window(window, duration, source="window")
    effects = effects or Effects()
    population = population or Population()
    out = Path(out_dir)
    (out / "trials").mkdir(parents=True, exist_ok=True)
    every = population.left_dominant_every
    left_shift = int(np.random.default_rng([seed, 0, 0]).integers(every)) if every else 0
    people = tuple(
        make_subject(seed, s, population, effects, left_shift) for s in range(1, subjects + 1)
    )
    plan = plan_frame(session_plan(subjects, seed))
    rows, written = [], []
    for rec in plan.to_dict("records"):
        person = people[rec["subject"] - 1]
        rng = np.random.default_rng([seed, rec["subject"], rec["session"]])
        true_asym = {
            m: (
                person.offset[m]
                + effects.effect(m, rec["leg_length"], rec["weight"], rec["distraction"])
                + effects.session_sd[m] * rng.standard_normal()
            )
            for m in MEASURE_NAMES
        }

        pairs = {
            _TRUTH_FIELD[m][0]: to_sides(
                split_asymmetry(person.baseline(m), true_asym[m]), person.dominant_side
            )
            for m in MEASURE_NAMES
        }
        spec = TrialTruth(
            step_length=pairs["step_length"],
            step_time=pairs["step_time"],
            peak_vertical=pairs["peak_vertical"],
            peak_braking=pairs["peak_braking"],
            peak_propulsive=pairs["peak_propulsive"],
            body_mass=round(person.body_mass, 3),
            duration=duration,
            point_rate=point_rate,
            analog_rate=analog_rate,
            step_variability=step_variability,
            first_heel_strike=float(0.1 + 0.4 * rng.random()),
            subject=f"SYN{rec['subject']:02d}",
        )
        name = f"trials/s{rec['subject']:02d}_session{rec['session']:02d}.c3d"
        truth = write_synthetic_trial(out / name, spec, rng)
        written.append(out / name)
        real = _realised(truth, w0, w1)
        row = {
            **{k: rec[k] for k in SETTING_COLUMNS},
            "file": name,
            "dominant_side": person.dominant_side,
            "body_mass": f"{person.body_mass:.3f} kg",
        }
        for m in MEASURE_NAMES:
            row[f"{m}_true_asym"] = true_asym[m]
            left, right = real[f"{m}_left"], real[f"{m}_right"]
            nd, d = (left, right) if person.dominant_side == "right" else (right, left)
            row[f"{m}_realised_asym"] = asymmetry(nd, d, percent=True, zero_when_equal=False)
        rows.append(row)
    sessions = pd.DataFrame(rows)
    manifest_cols = list(PLAN_COLUMNS)
    manifest = write_atomic(
        out / "manifest.csv", sessions[manifest_cols].to_csv(index=False, lineterminator="\n")
    )
    sess_csv = write_atomic(
        out / "truth_sessions.csv",
        sessions.to_csv(index=False, lineterminator="\n", float_format="%.10g"),
    )
    sessions["leg_length"] = pd.Categorical(sessions["leg_length"], categories=list(LEVELS))
    sessions["weight"] = pd.Categorical(sessions["weight"], categories=list(LEVELS))
    sessions["distraction"] = pd.Categorical(sessions["distraction"], categories=list(DISTRACTION))
    result = SyntheticStudy(
        out,
        manifest,
        out / "truth.json",
        seed,
        window,
        float(duration),
        effects,
        population,
        people,
        sessions,
    )
    truth_file = write_atomic(out / "truth.json", json.dumps(result.to_dict(), indent=2) + "\n")
    return dataclasses.replace(
        result, truth_file=truth_file, files=(*written, manifest, sess_csv, truth_file)
    )
