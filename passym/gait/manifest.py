"""The manifest of a walking study: one CSV row per session, checked and in SI.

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
    :mod:`passym.gait.trial`) or a *trial summary* CSV (see :func:`passym.gait.outcomes.read_trial_summary`).
``dominant_side``
    ``left`` or ``right`` (``L``/``R``); the same on all of a subject's rows.
``body_mass``
    Body mass, e.g. ``"82.8 kg"`` (a bare number is kg); the same on all of a subject's rows.

Other columns (e.g. ``combination`` from :func:`passym.gait.protocol.write_plan`) are kept;
a non-blank ``combination`` must agree with the settings of that Table 4.1 row. Rows are
numbered from 1 after the header in error messages.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..core.errors import InputError
from ..core.units import to_si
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

    @property
    def combination(self) -> int | None:
        """The Table 4.1 combination: the manifest's, else the first with these settings.

        Returns
        -------
        int or None
            The combination number (None when no Table 4.1 row has these settings).
        """
        comb = self.extra.get("combination", "").strip()
        if comb:
            return int(comb)
        c = find_combination(self.leg_length, self.weight, self.distraction)
        return None if c is None else c.number


def cell(i: int, col: str) -> str:
    """``row i, column col``: where a manifest error is (rows from 1 after the header).

    Parameters
    ----------
    i : int
        Row number.
    col : str
        Column name.

    Returns
    -------
    str
        The place, for :class:`~passym.core.errors.InputError`.
    """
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
            raise InputError(src, cell(i, "subject"), "is blank")
        try:
            session = int(rec["session"].strip())
        except ValueError:
            raise InputError(
                src, cell(i, "session"), f"{rec['session']!r} is not a whole number"
            ) from None
        if session < 1:
            raise InputError(src, cell(i, "session"), f"must be 1 or more, got {session}")
        if (subject, session) in seen:
            raise InputError(
                src,
                cell(i, "session"),
                f"subject {subject} session {session} is already on row {seen[(subject, session)]}",
            )
        seen[(subject, session)] = i
        leg = _level(
            rec["leg_length"], LEG_LENGTH_M, "length", _LEG_TOL_M, src, cell(i, "leg_length")
        )
        weight = _level(rec["weight"], WEIGHT_KG, "mass", _WEIGHT_TOL_KG, src, cell(i, "weight"))
        dtext = rec["distraction"].strip().lower()
        if dtext not in _DISTRACTION_WORDS:
            raise InputError(
                src,
                cell(i, "distraction"),
                f"{rec['distraction']!r} is not one of {', '.join(DISTRACTION)}",
            )
        distraction = _DISTRACTION_WORDS[dtext]
        side = _SIDE_WORDS.get(rec["dominant_side"].strip().lower())
        if side is None:
            raise InputError(
                src, cell(i, "dominant_side"), f"{rec['dominant_side']!r} is not left or right"
            )
        btext = rec["body_mass"].strip()
        if not btext:
            raise InputError(src, cell(i, "body_mass"), 'is blank; give e.g. "82.8 kg"')
        mass = _quantity(btext, "mass", src, cell(i, "body_mass"))
        if not mass > 0:
            raise InputError(src, cell(i, "body_mass"), f"must be positive, got {btext!r}")
        if subject in per_subject:
            first, side0, mass0 = per_subject[subject]
            if side != side0:
                raise InputError(
                    src,
                    cell(i, "dominant_side"),
                    f"subject {subject} is {side0}-dominant on row {first}",
                )
            if not math.isclose(mass, mass0, rel_tol=1e-9):
                raise InputError(
                    src,
                    cell(i, "body_mass"),
                    f"subject {subject} has body mass {mass0:g} kg on row {first}",
                )
        else:
            per_subject[subject] = (i, side, mass)
        ftext = rec["file"].strip()
        if not ftext:
            raise InputError(src, cell(i, "file"), "is blank; give the session's trial file")
        fpath = Path(ftext)
        if not fpath.is_absolute():
            fpath = p.parent / fpath
        if not fpath.is_file():
            raise InputError(src, cell(i, "file"), f"no such file {ftext!r}")
        extra = {k: str(v) for k, v in rec.items() if k not in MANIFEST_COLUMNS}
        comb = extra.get("combination", "").strip()
        if comb:
            number = int(comb) if comb.isdigit() else 0
            if not 1 <= number <= len(TABLE_4_1):
                raise InputError(
                    src,
                    cell(i, "combination"),
                    f"{comb!r} is not a Table 4.1 combination (1-{len(TABLE_4_1)})",
                )
            row = TABLE_4_1[number - 1]
            if row.key != (leg, weight, distraction):
                raise InputError(
                    src,
                    cell(i, "combination"),
                    f"combination {comb} is "
                    f"{'/'.join(row.key)}, but the row says {leg}/{weight}/"
                    f"{distraction}",
                )
        rows.append(
            ManifestRow(i, subject, session, leg, weight, distraction, fpath, side, mass, extra)
        )
    return rows
