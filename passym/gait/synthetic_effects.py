"""The effects built into a synthetic walking study (invented, in % eq. 3.29 asymmetry).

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
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from .outcomes import MEASURES
from .protocol import LEVELS

#: Factors of the study, as the ANOVA names them, and the measures in order.
FACTORS: tuple[str, ...] = ("leg_length", "weight", "distraction", "subject")
MEASURE_NAMES: tuple[str, ...] = tuple(MEASURES)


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
        measure, factor : str
            As :meth:`levels`.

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
