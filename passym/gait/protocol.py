"""The session plan of the walking study (thesis §4.1.1, Table 4.1).

Each subject walks 14 two-minute sessions, one per row of Table 4.1. Sessions 1 and 2 are
baseline walking without and with the distraction device, session 14 a final baseline (to
see adaptation); sessions 3–13 take combinations 3–13 in an order randomised per subject.

The leg-length device (platform shoe) goes on the **non-dominant** foot, the ankle weight on
the **dominant** leg (§4.1.1, §4.2).

Randomisation is deterministic and independent of library versions: the order of subject
``s`` under seed ``S`` is a Fisher–Yates shuffle driven by SHA-256 of
``"passym-protocol:{S}:{s}:{i}"`` (see :func:`session_order`), so a plan can be rebuilt
exactly years later, and adding subjects never changes the orders of the first ones.

Subject numbers and counts are integers ≥ 1, seeds integers ≥ 0: :func:`session_order`,
:func:`session_plan` and everything built on them raise
:class:`~passym.core.errors.InputError` otherwise.
"""

from __future__ import annotations

import hashlib
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
from typing_extensions import override

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.results import Result

#: The three settings of each physical parameter, in order.
LEVELS: tuple[str, ...] = ("none", "small", "large")
#: Platform-shoe heights (m), §4.1.1: 0.027 m (1.05 in) and 0.052 m (2.05 in).
LEG_LENGTH_M: dict[str, float] = {"none": 0.0, "small": 0.027, "large": 0.052}
#: Ankle weights (kg), §4.1.1: about 2.3 kg (5.07 lb) and 4.6 kg (10.14 lb).
WEIGHT_KG: dict[str, float] = {"none": 0.0, "small": 2.3, "large": 4.6}
#: Distraction device (§4.1.2): absent or included.
DISTRACTION: tuple[str, ...] = ("none", "included")
#: Sessions whose combination never moves (1, 2 and 14).
FIXED_SESSIONS: tuple[int, ...] = (1, 2, 14)
#: Combinations shuffled per subject into sessions 3–13.
RANDOMISED: tuple[int, ...] = tuple(range(3, 14))

#: The plan's columns that the protocol fills in.
SETTING_COLUMNS: tuple[str, ...] = (
    "subject",
    "session",
    "combination",
    "leg_length",
    "weight",
    "distraction",
    "leg_length_m",
    "weight_kg",
)
#: The plan's columns: the settings, then the manifest's (left blank in a plan).
PLAN_COLUMNS: tuple[str, ...] = (*SETTING_COLUMNS, "file", "dominant_side", "body_mass")


@dataclass(frozen=True)
class Combination:
    """One row of Table 4.1: a leg-length change, an ankle weight and the device.

    Attributes
    ----------
    number : int
        Combination number, 1–14 (the row of Table 4.1).
    leg_length : str
        Leg-length change on the non-dominant side, one of :data:`LEVELS`.
    weight : str
        Ankle weight on the dominant side, one of :data:`LEVELS`.
    distraction : str
        Distraction device, one of :data:`DISTRACTION`.

    Raises
    ------
    ValueError
        If a setting is not one of its allowed levels.
    """

    number: int
    leg_length: str
    weight: str
    distraction: str

    def __post_init__(self) -> None:
        if self.leg_length not in LEVELS:
            raise ValueError(f"leg_length must be one of {LEVELS}, got {self.leg_length!r}")
        if self.weight not in LEVELS:
            raise ValueError(f"weight must be one of {LEVELS}, got {self.weight!r}")
        if self.distraction not in DISTRACTION:
            raise ValueError(f"distraction must be one of {DISTRACTION}, got {self.distraction!r}")

    @property
    def leg_length_m(self) -> float:
        """Added leg length on the non-dominant side (m), :data:`LEG_LENGTH_M`."""
        return LEG_LENGTH_M[self.leg_length]

    @property
    def weight_kg(self) -> float:
        """Ankle weight on the dominant side (kg), :data:`WEIGHT_KG`."""
        return WEIGHT_KG[self.weight]

    @property
    def key(self) -> tuple[str, str, str]:
        """``(leg_length, weight, distraction)``, for lookups such as :func:`find_combination`."""
        return (self.leg_length, self.weight, self.distraction)

    @property
    def label(self) -> str:
        """Short label for figures, e.g. ``"L2 W0 D"`` (levels 0/1/2, D = device).

        Returns
        -------
        str
            ``"L<leg level> W<weight level>"``, ``" D"`` appended with the device.
        """
        d = " D" if self.distraction == "included" else ""
        return f"L{LEVELS.index(self.leg_length)} W{LEVELS.index(self.weight)}{d}"


def _c(n: int, leg: str, weight: str, device: str) -> Combination:
    return Combination(n, leg, weight, device)


#: Table 4.1 exactly as printed: combination, leg length change, weight applied, device.
TABLE_4_1: tuple[Combination, ...] = (
    _c(1, "none", "none", "none"),
    _c(2, "none", "none", "included"),
    _c(3, "none", "small", "none"),
    _c(4, "none", "large", "none"),
    _c(5, "none", "large", "included"),
    _c(6, "small", "none", "none"),
    _c(7, "small", "small", "none"),
    _c(8, "small", "large", "none"),
    _c(9, "large", "none", "none"),
    _c(10, "large", "none", "included"),
    _c(11, "large", "small", "none"),
    _c(12, "large", "large", "none"),
    _c(13, "large", "large", "included"),
    _c(14, "none", "none", "none"),
)


def combination(number: int) -> Combination:
    """Row ``number`` (1–14) of Table 4.1.

    Parameters
    ----------
    number : int
        Combination number, 1–14.

    Returns
    -------
    Combination
        That row of :data:`TABLE_4_1`.

    Raises
    ------
    InputError
        If ``number`` is outside 1–14.
    """
    if not 1 <= number <= len(TABLE_4_1):
        raise InputError("Table 4.1", "combination", f"must be 1..{len(TABLE_4_1)}, got {number}")
    return TABLE_4_1[number - 1]


def find_combination(leg_length: str, weight: str, distraction: str) -> Combination | None:
    """The first Table 4.1 row with these settings (the baseline gives combination 1).

    Parameters
    ----------
    leg_length : str
        Leg-length level, one of :data:`LEVELS`.
    weight : str
        Ankle-weight level, one of :data:`LEVELS`.
    distraction : str
        Device setting, one of :data:`DISTRACTION`.

    Returns
    -------
    Combination or None
        The first matching row, or ``None`` if the study plan never uses these settings.
    """
    for c in TABLE_4_1:
        if c.key == (leg_length, weight, distraction):
            return c
    return None


@dataclass(frozen=True)
class Session:
    """Session ``session`` (1–14) of ``subject`` walks ``combination``.

    Attributes
    ----------
    subject : int
        Subject number (≥ 1).
    session : int
        Session number within the subject's plan, 1–14.
    combination : Combination
        The Table 4.1 row walked in this session.
    """

    subject: int
    session: int
    combination: Combination


def _draw(seed: int, subject: int, counter: int, n: int) -> int:
    """A uniform integer in [0, n) from SHA-256 (rejection sampling: exactly uniform)."""
    limit = (1 << 64) - ((1 << 64) % n)
    attempt = 0
    while True:
        digest = hashlib.sha256(
            f"passym-protocol:{seed}:{subject}:{counter}:{attempt}".encode()
        ).digest()
        value = int.from_bytes(digest[:8], "big")
        if value < limit:
            return value % n
        attempt += 1


def _check_int(value: object, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise InputError("protocol", name, f"must be an integer >= {minimum}, got {value!r}")
    return value


def _check_args(name: str, subject: object, seed: object) -> tuple[int, int]:
    """``subject`` (named ``name`` in errors) checked ≥ 1 and ``seed`` ≥ 0."""
    return _check_int(subject, name, 1), _check_int(seed, "seed", 0)


def session_order(subject: int, seed: int) -> tuple[int, ...]:
    """Combination numbers of sessions 1–14 for ``subject`` (≥ 1) under ``seed`` (≥ 0).

    Sessions 1, 2 and 14 keep combinations 1, 2 and 14; sessions 3–13 get a permutation of
    combinations 3–13 by the Fisher–Yates shuffle: for ``i = 10, 9, ..., 1`` swap position
    ``i`` with position ``j``, ``j`` uniform in ``0..i`` drawn by :func:`_draw` with counter
    ``i``.

    Parameters
    ----------
    subject : int
        Subject number.
    seed : int
        Randomisation seed.

    Returns
    -------
    tuple of int
        14 combination numbers, one per session 1–14.
    """
    subject, seed = _check_args("subject", subject, seed)
    middle = list(RANDOMISED)
    for i in range(len(middle) - 1, 0, -1):
        j = _draw(seed, subject, i, i + 1)
        middle[i], middle[j] = middle[j], middle[i]
    return (1, 2, *middle, 14)


def session_plan(subjects: int, seed: int) -> list[Session]:
    """The plan of subjects ``1..subjects``: 14 sessions each, in session order.

    Parameters
    ----------
    subjects : int
        Number of subjects.
    seed : int
        Randomisation seed, see :func:`session_order`.

    Returns
    -------
    list of Session
        ``14 * subjects`` sessions, by subject then session number.
    """
    subjects, seed = _check_args("subjects", subjects, seed)
    return [
        Session(s, k + 1, combination(c))
        for s in range(1, subjects + 1)
        for k, c in enumerate(session_order(s, seed))
    ]


def plan_frame(plan: list[Session]) -> pd.DataFrame:
    """The plan as a table with :data:`PLAN_COLUMNS`.

    ``file``, ``dominant_side`` and ``body_mass`` are left blank: fill them in and the plan
    is a manifest for :func:`passym.gait.study.run_study`.

    Parameters
    ----------
    plan : list of Session
        Sessions, e.g. from :func:`session_plan`.

    Returns
    -------
    pandas.DataFrame
        One row per session with the columns :data:`PLAN_COLUMNS` (``leg_length_m`` in m,
        ``weight_kg`` in kg).
    """
    rows = [
        {
            "subject": s.subject,
            "session": s.session,
            "combination": s.combination.number,
            "leg_length": s.combination.leg_length,
            "weight": s.combination.weight,
            "distraction": s.combination.distraction,
            "leg_length_m": s.combination.leg_length_m,
            "weight_kg": s.combination.weight_kg,
            "file": "",
            "dominant_side": "",
            "body_mass": "",
        }
        for s in plan
    ]
    return pd.DataFrame(rows, columns=list(PLAN_COLUMNS))


def plan_csv(plan: list[Session]) -> str:
    """CSV text of :func:`plan_frame` (lengths in m, masses in kg).

    Parameters
    ----------
    plan : list of Session
        As :func:`plan_frame`.

    Returns
    -------
    str
        The CSV text, header row first, ``\\n`` line endings, no index column.
    """
    buf = io.StringIO()
    plan_frame(plan).to_csv(buf, index=False, lineterminator="\n")
    return buf.getvalue()


def write_plan(path: str | Path, subjects: int, seed: int) -> Path:
    """Write the plan of ``subjects`` subjects under ``seed`` to ``path`` (CSV, atomically).

    Parameters
    ----------
    path : str or pathlib.Path
        Destination CSV file.
    subjects, seed : int
        As :func:`session_plan`.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return write_atomic(path, plan_csv(session_plan(subjects, seed)))


@dataclass(frozen=True, repr=False)
class SessionPlan(Result):
    """The plan of a study: every subject's 14 sessions (:func:`session_plan`).

    Attributes
    ----------
    subjects : int
        Number of subjects.
    seed : int
        Randomisation seed.
    sessions : tuple of Session
        By subject then session number.
    """

    subjects: int
    seed: int
    sessions: tuple[Session, ...]

    def to_frame(self) -> pd.DataFrame:
        """The plan as a table (:func:`plan_frame`).

        Returns
        -------
        pandas.DataFrame
            One row per session, columns :data:`PLAN_COLUMNS`.
        """
        return plan_frame(list(self.sessions))

    @override
    def to_dict(self) -> dict[str, Any]:
        """``subjects``, ``seed``, each subject's combination ``orders`` and the ``sessions``.

        Returns
        -------
        dict of str to Any
            JSON-ready; ``sessions`` has the :data:`SETTING_COLUMNS` of every session.
        """
        frame = self.to_frame()
        orders = {
            str(s): [int(c) for c in frame[frame.subject == s].combination]
            for s in frame.subject.unique()
        }
        return {
            "subjects": self.subjects,
            "seed": self.seed,
            "orders": orders,
            "sessions": frame[list(SETTING_COLUMNS)].to_dict("records"),
        }

    @override
    def summary(self) -> dict[str, Any]:
        return {"subjects": self.subjects, "seed": self.seed, "sessions": len(self.sessions)}


def plan(subjects: int, seed: int) -> SessionPlan:
    """The :class:`SessionPlan` of subjects ``1..subjects`` under ``seed``.

    Parameters
    ----------
    subjects, seed : int
        As :func:`session_plan`.

    Returns
    -------
    SessionPlan
        The sessions, as :func:`session_plan` orders them.
    """
    return SessionPlan(subjects, seed, tuple(session_plan(subjects, seed)))
