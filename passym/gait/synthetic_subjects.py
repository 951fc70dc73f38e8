"""The synthetic subjects: how they are drawn and each one's make-up (SI, offsets in %).

Subject ``s`` is drawn from ``numpy.random.default_rng([seed, s, 0])``; its baseline value
``M`` of a measure is split into non-dominant ``M (1 + a/200)`` and dominant
``M (1 − a/200)`` (:func:`split_asymmetry`), mirrored for a left-dominant subject.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .recording import G0
from .synthetic_effects import MEASURE_NAMES, Effects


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


def _draw(rng: np.random.Generator, pair: tuple[float, float]) -> float:
    mean, sd = pair
    return float(mean + sd * np.clip(rng.standard_normal(), -3.0, 3.0))


def split_asymmetry(mean: float, asym_pct: float) -> tuple[float, float]:
    """(non-dominant, dominant) values about ``mean`` with eq. 3.29 asymmetry exactly ``asym_pct``.

    Parameters
    ----------
    mean : float
        The mean of the two sides (any unit).
    asym_pct : float
        The asymmetry (%).

    Returns
    -------
    tuple of float
        ``mean (1 + a/200)``, ``mean (1 − a/200)``.
    """
    return mean * (1 + asym_pct / 200.0), mean * (1 - asym_pct / 200.0)


def to_sides(pair: tuple[float, float], dominant_side: str) -> tuple[float, float]:
    """(non-dominant, dominant) as (left, right).

    Parameters
    ----------
    pair : tuple of float
        Non-dominant and dominant values.
    dominant_side : str
        ``"left"`` or ``"right"``.

    Returns
    -------
    tuple of float
        Left and right values.
    """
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
