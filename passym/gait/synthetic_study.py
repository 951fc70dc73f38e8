"""A synthetic walking study with known effects: C3D trials of the Table 4.1 protocol.

:func:`write_synthetic_study` makes ``subjects`` simulated people walk the 14 sessions of
Table 4.1 (:mod:`passym.gait.protocol`, the order of sessions 3–13 randomised per subject by
the same seed), writes every session as a split-belt treadmill C3D trial with
:func:`passym.gait.synthetic.write_synthetic_trial`, and writes a manifest that
:func:`passym.gait.study.run_study` reads. It returns the truth: the effects built in, each
subject's make-up and each session's intended and realised asymmetries.

**The effects and population below are invented for demonstration.** Their defaults are only
loosely shaped on the thesis's §4.3 findings (leg length changes every asymmetry; the ankle
weight changes step time and the forces, most of all braking, but not step length; the
distraction device changes only braking force; subjects differ) — they are not estimates
from the thesis's data, which are not available.

Model of one session (asymmetries are thesis eq. 3.29 in percent, non-dominant − dominant,
as :mod:`passym.gait.study` reports them)::

    asym[m] = subject_offset[m] + leg_length[m][level] + weight[m][level]
              + distraction[m] (device included) + session_noise[m]

for each measure ``m`` of :data:`passym.gait.study.MEASURES`, with ``subject_offset ~
N(0, subject_sd[m])`` drawn once per subject and ``session_noise ~ N(0, session_sd[m])`` per
session. The subject's baseline value ``M`` of each measure (step length, step time, peak
vertical / push-off / braking force, the forces from body-weight multiples) is split into
non-dominant ``M (1 + a/200)`` and dominant ``M (1 − a/200)``, so the eq. 3.29 asymmetry is
exactly ``a``; a left-dominant subject has the pair mirrored onto his left/right sides. The
trial then adds per-step variability (``step_variability``), marker and force noise.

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

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.results import Result
from ..core.symmetry import asymmetry
from .protocol import DISTRACTION, LEVELS, plan_frame, session_plan
from .recording import G0
from .study import MEASURES
from .synthetic import SyntheticTruth, TrialTruth, write_synthetic_trial

#: The part of each synthetic trial meant to be analysed (the trials last DEFAULT_DURATION s).
DEFAULT_WINDOW = "last 6 s"
DEFAULT_DURATION = 8.0
#: Factors of the study, as the ANOVA names them, and the measures in order.
FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction", "subject")
MEASURE_NAMES: tuple[str, ...] = tuple(MEASURES)
#: Study measure -> (TrialTruth field, realised-step key).
_TRUTH_FIELD = {
    "step_length": ("step_length", "length"),
    "step_time": ("step_time", "time"),
    "vertical": ("peak_vertical", "peak_vertical"),
    "push_off": ("peak_propulsive", "peak_propulsive"),
    "braking": ("peak_braking", "peak_braking"),
}


def _levels3(x: Any, name: str) -> tuple[float, float, float]:
    t = tuple(float(v) for v in x)
    if len(t) != 3 or not all(math.isfinite(v) for v in t):
        raise ValueError(f"{name} must be three finite numbers (none, small, large), got {x!r}")
    return t


def _fill(
    given: Mapping[str, Any] | None,
    default: Mapping[str, Any],
    name: str,
    conv: Callable[[Any, str], Any],
) -> dict[str, Any]:
    given = dict(given or {})
    unknown = set(given) - set(MEASURE_NAMES)
    if unknown:
        raise ValueError(
            f"{name}: unknown measure(s) {sorted(unknown)} (known: {', '.join(MEASURE_NAMES)})"
        )
    return {m: conv(given[m] if m in given else default[m], f"{name}[{m}]") for m in MEASURE_NAMES}


def _finite(x: Any, name: str) -> float:
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return v


def _nonneg(x: Any, name: str) -> float:
    v = _finite(x, name)
    if v < 0:
        raise ValueError(f"{name} must be >= 0, got {x!r}")
    return v


# Invented defaults (percent asymmetry, eq. 3.29, non-dominant − dominant), loosely shaped on
# §4.3: see the module docstring.
_LEG = {
    "step_length": (0.0, 3.0, 6.0),
    "step_time": (0.0, -2.0, -4.0),
    "vertical": (0.0, 4.0, 8.0),
    "push_off": (0.0, 3.0, 6.0),
    "braking": (0.0, 3.0, 6.0),
}
_WEIGHT = {
    "step_length": (0.0, 0.0, 0.0),
    "step_time": (0.0, -2.5, -5.0),
    "vertical": (0.0, -1.5, -3.0),
    "push_off": (0.0, -1.5, -3.0),
    "braking": (0.0, -6.0, -12.0),
}
_DEVICE = {"step_length": 0.0, "step_time": 0.0, "vertical": 0.0, "push_off": 0.0, "braking": 3.0}
_SUBJECT_SD = {
    "step_length": 1.5,
    "step_time": 1.0,
    "vertical": 1.5,
    "push_off": 4.0,
    "braking": 3.0,
}
_SESSION_SD = {
    "step_length": 2.0,
    "step_time": 1.5,
    "vertical": 2.0,
    "push_off": 4.0,
    "braking": 3.5,
}


@dataclass(frozen=True)
class Effects:
    """The effects built into a synthetic study, in percent eq. 3.29 asymmetry.

    ``leg_length[m]`` and ``weight[m]`` are the asymmetries added at the levels
    (none, small, large); ``distraction[m]`` is added when the device is included;
    ``subject_sd[m]`` and ``session_sd[m]`` are the SDs of the per-subject offset and the
    per-session noise. Measures left out of a mapping keep the defaults (invented for
    demonstration, loosely shaped on thesis §4.3); :meth:`null` has no effects at all.

    Attributes
    ----------
    leg_length, weight : mapping of str to tuple of float
        Measure -> asymmetry (%) added at the levels (none, small, large).
    distraction : mapping of str to float
        Measure -> asymmetry (%) added when the device is included.
    subject_sd : mapping of str to float
        Measure -> SD of the per-subject offset (%).
    session_sd : mapping of str to float
        Measure -> SD of the per-session noise (%).

    Raises
    ------
    ValueError
        On an unknown measure, a non-finite value or a negative SD.
    """

    leg_length: Mapping[str, tuple[float, float, float]] = field(default_factory=dict)
    weight: Mapping[str, tuple[float, float, float]] = field(default_factory=dict)
    distraction: Mapping[str, float] = field(default_factory=dict)
    subject_sd: Mapping[str, float] = field(default_factory=dict)
    session_sd: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "leg_length", _fill(self.leg_length, _LEG, "leg_length", _levels3))
        object.__setattr__(self, "weight", _fill(self.weight, _WEIGHT, "weight", _levels3))
        object.__setattr__(
            self, "distraction", _fill(self.distraction, _DEVICE, "distraction", _finite)
        )
        object.__setattr__(
            self, "subject_sd", _fill(self.subject_sd, _SUBJECT_SD, "subject_sd", _nonneg)
        )
        object.__setattr__(
            self, "session_sd", _fill(self.session_sd, _SESSION_SD, "session_sd", _nonneg)
        )

    @classmethod
    def null(cls, subject_sd: float = 1.0, session_sd: float = 1.0) -> Effects:
        """No factor effects at all: only subject offsets and session noise.

        Parameters
        ----------
        subject_sd : float, optional
            SD of the per-subject offset of every measure (%).
        session_sd : float, optional
            SD of the per-session noise of every measure (%).

        Returns
        -------
        Effects
            Zero leg-length, weight and device effects for every measure.
        """
        z3, z = (0.0, 0.0, 0.0), 0.0
        return cls(
            leg_length={m: z3 for m in MEASURE_NAMES},
            weight={m: z3 for m in MEASURE_NAMES},
            distraction={m: z for m in MEASURE_NAMES},
            subject_sd={m: subject_sd for m in MEASURE_NAMES},
            session_sd={m: session_sd for m in MEASURE_NAMES},
        )

    def effect(self, measure: str, leg_length: str, weight: str, distraction: str) -> float:
        """The asymmetry (%) the factors add in one session.

        Parameters
        ----------
        measure : str
            A measure of :data:`passym.gait.study.MEASURES`.
        leg_length, weight : str
            Levels, one of :data:`~passym.gait.protocol.LEVELS`.
        distraction : str
            ``"none"`` or ``"included"``.

        Returns
        -------
        float
            Sum of the leg-length, weight and device effects (%).
        """
        return (
            self.leg_length[measure][LEVELS.index(leg_length)]
            + self.weight[measure][LEVELS.index(weight)]
            + (self.distraction[measure] if distraction == "included" else 0.0)
        )

    def levels(self, measure: str, factor: str) -> tuple[float, ...]:
        """The built-in asymmetry (%) at each level of ``factor`` (subject: ``(sd,)``).

        Parameters
        ----------
        measure : str
            A measure of :data:`passym.gait.study.MEASURES`.
        factor : str
            One of :data:`FACTORS`.

        Returns
        -------
        tuple of float
            Three values for leg length and weight, ``(0, device effect)`` for
            distraction, ``(subject_sd,)`` for subject (%).

        Raises
        ------
        KeyError
            If ``factor`` is unknown.
        """
        if factor == "leg_length":
            return tuple(self.leg_length[measure])
        if factor == "weight":
            return tuple(self.weight[measure])
        if factor == "distraction":
            return (0.0, float(self.distraction[measure]))
        if factor == "subject":
            return (float(self.subject_sd[measure]),)
        raise KeyError(f"unknown factor {factor!r} (known: {', '.join(FACTORS)})")

    def built_in(self, measure: str, factor: str) -> bool:
        """Whether ``factor`` changes ``measure`` at all (levels differ, or subject SD > 0).

        Parameters
        ----------
        measure : str
            A measure of :data:`passym.gait.study.MEASURES`.
        factor : str
            One of :data:`FACTORS`.

        Returns
        -------
        bool
            True when an effect is built in.
        """
        lv = self.levels(measure, factor)
        if factor == "subject":
            return lv[0] > 0
        return max(lv) - min(lv) > 0

    def to_dict(self) -> dict[str, Any]:
        """The effects as a JSON-ready mapping.

        Returns
        -------
        dict of str to dict
            Field name -> measure -> value (level triples as lists, %).
        """
        return {
            k: {m: (list(v) if isinstance(v, tuple) else v) for m, v in d.items()}
            for k, d in asdict(self).items()
        }


@dataclass(frozen=True)
class Population:
    """How the synthetic subjects are drawn (mean, SD pairs; normal, clipped to 3 SD).

    Defaults: body mass about the §4.2 mean of 82.8 kg; step length 0.65 m and step time
    0.55 s (a belt speed near the §4.2 mean of 1.22 m/s); peak vertical, push-off and
    braking forces as body-weight multiples. One subject in every ``left_dominant_every``
    (the thesis had one left-footed subject in ten) is left-dominant: subjects ``s`` with
    ``(s + k) % left_dominant_every == 0``, ``k`` drawn from the seed; 0 = all right-dominant.

    Attributes
    ----------
    body_mass : tuple of float
        Mean and SD of the body mass (kg).
    step_length : tuple of float
        Mean and SD of the baseline step length (m).
    step_time : tuple of float
        Mean and SD of the baseline step time (s).
    vertical_bw, push_off_bw, braking_bw : tuple of float
        Mean and SD of the peak vertical, push-off and braking forces (body weights).
    left_dominant_every : int
        One subject in this many is left-dominant (0: none).

    Raises
    ------
    ValueError
        If a mean is not positive, an SD not in ``[0, mean / 3)``, or
        ``left_dominant_every`` is negative.
    """

    body_mass: tuple[float, float] = (82.8, 9.0)
    step_length: tuple[float, float] = (0.65, 0.035)
    step_time: tuple[float, float] = (0.55, 0.025)
    vertical_bw: tuple[float, float] = (1.10, 0.04)
    push_off_bw: tuple[float, float] = (0.20, 0.02)
    braking_bw: tuple[float, float] = (0.17, 0.02)
    left_dominant_every: int = 10

    def __post_init__(self) -> None:
        for name in (
            "body_mass",
            "step_length",
            "step_time",
            "vertical_bw",
            "push_off_bw",
            "braking_bw",
        ):
            mean, sd = getattr(self, name)
            if not (math.isfinite(mean) and math.isfinite(sd) and mean > 0 and 0 <= sd < mean / 3):
                raise ValueError(
                    f"{name} must be (mean > 0, 0 <= SD < mean / 3), got {(mean, sd)!r}"
                )
        if self.left_dominant_every < 0:
            raise ValueError("left_dominant_every must be >= 0")


@dataclass(frozen=True)
class SubjectTruth:
    """One synthetic subject (SI; ``offset`` in % asymmetry per measure).

    Attributes
    ----------
    subject : int
        Subject number (from 1).
    body_mass : float
        Body mass (kg).
    dominant_side : str
        ``"left"`` or ``"right"``.
    step_length : float
        Baseline step length, mean of both sides (m).
    step_time : float
        Baseline step time (s).
    vertical, push_off, braking : float
        Baseline peak vertical, push-off and braking forces (N).
    offset : mapping of str to float
        Measure -> the subject's own asymmetry offset (%).
    """

    subject: int
    body_mass: float
    dominant_side: str
    step_length: float
    step_time: float
    vertical: float
    push_off: float
    braking: float
    offset: Mapping[str, float]

    def baseline(self, measure: str) -> float:
        """The subject's baseline value of one measure.

        Parameters
        ----------
        measure : str
            A measure of :data:`passym.gait.study.MEASURES`.

        Returns
        -------
        float
            The mean of both sides (m, s or N).
        """
        return float(getattr(self, measure))

    def to_dict(self) -> dict[str, Any]:
        """The subject as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            Every field, ``offset`` as a plain dict.
        """
        d = asdict(self)
        d["offset"] = dict(self.offset)
        return d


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

    def expected(self, measure: str, factor: str) -> bool:
        """Whether the ANOVA *should* find ``factor`` for ``measure`` (an effect built in).

        Parameters
        ----------
        measure : str
            A measure of :data:`passym.gait.study.MEASURES`.
        factor : str
            One of :data:`FACTORS`.

        Returns
        -------
        bool
            :meth:`Effects.built_in` of the study's effects.
        """
        return self.effects.built_in(measure, factor)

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


def _draw(rng: np.random.Generator, pair: tuple[float, float]) -> float:
    mean, sd = pair
    return float(mean + sd * np.clip(rng.standard_normal(), -3.0, 3.0))


def _split(mean: float, asym_pct: float) -> tuple[float, float]:
    """(non-dominant, dominant) with eq. 3.29 asymmetry exactly ``asym_pct``."""
    return mean * (1 + asym_pct / 200.0), mean * (1 - asym_pct / 200.0)


def _sides(pair: tuple[float, float], dominant_side: str) -> tuple[float, float]:
    """(non-dominant, dominant) -> (left, right)."""
    return pair if dominant_side == "right" else (pair[1], pair[0])


def make_subject(
    seed: int, subject: int, population: Population, effects: Effects, left_shift: int
) -> SubjectTruth:
    """Subject ``subject``'s make-up, from ``default_rng([seed, subject, 0])``.

    Parameters
    ----------
    seed : int
        Study seed (≥ 0).
    subject : int
        Subject number (from 1).
    population : Population
        How subjects are drawn.
    effects : Effects
        Gives the SD of the subject's asymmetry offsets.
    left_shift : int
        ``k`` in the left-dominance rule of :class:`Population`.

    Returns
    -------
    SubjectTruth
        Body mass (kg), dominance, baseline measures (m, s, N) and offsets (%).
    """
    rng = np.random.default_rng([seed, subject, 0])
    mass = _draw(rng, population.body_mass)
    weight_n = mass * G0
    every = population.left_dominant_every
    side = "left" if every and (subject + left_shift) % every == 0 else "right"
    values = {
        "step_length": _draw(rng, population.step_length),
        "step_time": _draw(rng, population.step_time),
        "vertical": _draw(rng, population.vertical_bw) * weight_n,
        "push_off": _draw(rng, population.push_off_bw) * weight_n,
        "braking": _draw(rng, population.braking_bw) * weight_n,
    }
    offset = {m: float(effects.subject_sd[m] * rng.standard_normal()) for m in MEASURE_NAMES}
    return SubjectTruth(subject, mass, side, offset=offset, **values)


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
            _TRUTH_FIELD[m][0]: _sides(
                _split(person.baseline(m), true_asym[m]), person.dominant_side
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
            **{
                k: rec[k]
                for k in (
                    "subject",
                    "session",
                    "combination",
                    "leg_length",
                    "weight",
                    "distraction",
                    "leg_length_m",
                    "weight_kg",
                )
            },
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
    manifest_cols = [
        "subject",
        "session",
        "combination",
        "leg_length",
        "weight",
        "distraction",
        "leg_length_m",
        "weight_kg",
        "file",
        "dominant_side",
        "body_mass",
    ]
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
    return SyntheticStudy(
        out,
        manifest,
        truth_file,
        seed,
        window,
        float(duration),
        effects,
        population,
        people,
        sessions,
        tuple(written) + (manifest, sess_csv, truth_file),
    )


def effect_rows(effects: Effects, measures: Sequence[str] = MEASURE_NAMES) -> list[dict[str, Any]]:
    """The built-in effects as records (measure, factor, levels, built in) for tables.

    Parameters
    ----------
    effects : Effects
        The effects.
    measures : sequence of str, optional
        Measures to list, in order.

    Returns
    -------
    list of dict
        One record per measure and factor of :data:`FACTORS`: ``measure``, ``factor``,
        ``levels`` (:meth:`Effects.levels`, %) and ``built_in`` (bool).
    """
    rows = []
    for m in measures:
        for f in FACTORS:
            rows.append(
                {
                    "measure": m,
                    "factor": f,
                    "levels": effects.levels(m, f),
                    "built_in": effects.built_in(m, f),
                }
            )
    return rows
