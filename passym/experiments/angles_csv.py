"""The tracker's angle file: CSV columns ``t`` (s), ``theta1``… (rad) and ``lost1``… (0/1).

Angles are absolute link angles in the chain convention (from the downward vertical, CCW
positive), ``nan`` where the link was lost; ``lost`` columns may be absent on reading.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..core.errors import InputError


def angles_csv(t: np.ndarray, theta: np.ndarray, lost: np.ndarray) -> str:
    """The angle file's text, as :func:`read_csv` reads it.

    Parameters
    ----------
    t : numpy.ndarray, shape (frames,)
        Frame times (s).
    theta : numpy.ndarray, shape (frames, n)
        Angles (rad), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Lost flags.

    Returns
    -------
    str
        Header and one row per frame (9 significant figures).
    """
    n = theta.shape[1]
    head = ",".join(
        ["t"] + [f"theta{i + 1}" for i in range(n)] + [f"lost{i + 1}" for i in range(n)]
    )
    rows = []
    for ti, th, lo in zip(t, theta, lost, strict=True):
        vals = [f"{ti:.9g}"] + ["nan" if not math.isfinite(v) else f"{v:.9g}" for v in th]
        rows.append(",".join(vals + [str(int(b)) for b in lo]))
    return head + "\n" + "\n".join(rows) + "\n"


def read_csv(text: str, source: str = "<angles>") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parse a tracker CSV (``t,theta1..,lost1..``) into (t, theta, lost); lost may be absent.

    Parameters
    ----------
    text : str
        CSV text; blank lines and ``#`` comments are skipped.
    source : str, optional
        Names the input in error messages.

    Returns
    -------
    t : numpy.ndarray, shape (frames,)
        Times (s), increasing.
    theta : numpy.ndarray, shape (frames, n)
        Angles (rad), NaN where lost.
    lost : numpy.ndarray of bool, shape (frames, n)
        Lost flags (also set where an angle is not finite).

    Raises
    ------
    InputError
        On a missing or malformed header, a row of the wrong length, a non-number, or
        times that are not finite and increasing.
    """
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 2:
        raise InputError(source, "", "no data rows")
    head = [h.strip() for h in lines[0].split(",")]
    if not head or head[0] != "t":
        raise InputError(source, "header", f"first column must be 't' (s), got {head[:1]}")
    th_cols = [i for i, h in enumerate(head) if re.fullmatch(r"theta\d+", h)]
    if not th_cols:
        raise InputError(source, "header", "no theta1.. columns (rad)")
    n = len(th_cols)
    expected = [f"theta{i + 1}" for i in range(n)]
    if [head[i] for i in th_cols] != expected:
        raise InputError(source, "header", f"theta columns must be {', '.join(expected)}")
    lost_cols = [head.index(f"lost{i + 1}") if f"lost{i + 1}" in head else None for i in range(n)]
    rows = []
    for ln_no, ln in enumerate(lines[1:], start=2):
        parts = ln.split(",")
        if len(parts) != len(head):
            raise InputError(
                source, f"line {ln_no}", f"has {len(parts)} fields, the header {len(head)}"
            )
        try:
            rows.append([float(v) for v in parts])
        except ValueError:
            raise InputError(source, f"line {ln_no}", "not a number") from None
    data = np.array(rows)
    t = data[:, 0]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(source, "t", "times must be finite and increasing")
    theta = data[:, th_cols]
    lost = np.zeros(theta.shape, bool)
    for i, c in enumerate(lost_cols):
        if c is not None:
            lost[:, i] = data[:, c] != 0
    lost |= ~np.isfinite(theta)
    theta = np.where(lost, np.nan, theta)
    return t, theta, lost
