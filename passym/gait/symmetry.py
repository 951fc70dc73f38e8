"""Per-side summaries of a trial's steps and the symmetry metrics of the two sides' means.

Per-side **summaries** are means, sample SDs (n - 1) and counts of the steps in the window;
**symmetry** metrics compare the means L (left) and R (right), see
:data:`SYMMETRY_DEFINITIONS`; eq. 3.29 is :func:`passym.core.symmetry.asymmetry`.
A metric is None where it is undefined (a side without values, a zero denominator, or L, R
not both positive for the logarithmic and angle metrics).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..core.symmetry import asymmetry
from .events import SIDES
from .flags import Flags

#: Parameters reported per step and per side, with their units.
PARAMETERS: dict[str, str] = {
    "step_length": "m",
    "step_time": "s",
    "stride_time": "s",
    "stance_time": "s",
    "swing_time": "s",
    "peak_vertical": "N",
    "peak_braking": "N",
    "peak_propulsive": "N",
    "peak_vertical_bw": "BW",
    "peak_braking_bw": "BW",
    "peak_propulsive_bw": "BW",
}

#: Summary parameter -> key in each step record.
STEP_KEY = {"step_length": "length", "step_time": "time"}

SYMMETRY_DEFINITIONS: dict[str, str] = {
    "percent_asymmetry": "thesis eq. 3.29: 100 (L - R) / (0.5 (L + R)), % (0 = symmetric)",
    "robinson_si": "Robinson et al. 1987 symmetry index: 100 (R - L) / (0.5 (R + L)), % "
    "(0 = symmetric; equals -percent_asymmetry)",
    "symmetry_ratio": "L / R (1 = symmetric)",
    "gait_asymmetry": "log-ratio gait asymmetry (Plotnik et al. 2007; Patterson et al. 2010): "
    "100 ln(L / R), % (0 = symmetric); needs L, R > 0",
    "symmetry_angle": "Zifchock et al. 2008 symmetry angle: (45 deg - atan(L / R)) / 90 deg "
    "x 100, % (0 = symmetric); needs L, R > 0",
}


def symmetry_metrics(left: float | None, right: float | None) -> dict[str, float | None]:
    """All symmetry metrics of :data:`SYMMETRY_DEFINITIONS` for per-side values L, R.

    Parameters
    ----------
    left, right : float or None
        Per-side means L and R (any one unit).

    Returns
    -------
    dict of str to float or None
        Each metric of :data:`SYMMETRY_DEFINITIONS` (% except ``symmetry_ratio``); None
        where a value is missing or non-finite or the metric is undefined (zero
        denominator, or L, R not both positive for the logarithmic and angle metrics).
    """
    out: dict[str, float | None] = {k: None for k in SYMMETRY_DEFINITIONS}
    if left is None or right is None or not (math.isfinite(left) and math.isfinite(right)):
        return out
    if left + right != 0:
        out["percent_asymmetry"] = asymmetry(left, right, percent=True)
        out["robinson_si"] = asymmetry(right, left, percent=True)
    if right != 0:
        out["symmetry_ratio"] = left / right
    if left > 0 and right > 0:
        out["gait_asymmetry"] = 100.0 * math.log(left / right)
        out["symmetry_angle"] = (45.0 - math.degrees(math.atan(left / right))) / 90.0 * 100.0
    return out


def _stats(values: list[float]) -> dict[str, Any]:
    v = np.array([x for x in values if x is not None and math.isfinite(x)], float)
    return {
        "mean": float(v.mean()) if v.size else None,
        "sd": float(v.std(ddof=1)) if v.size > 1 else None,
        "n": int(v.size),
    }


def summarise(
    steps: list[dict[str, Any]], flags: Flags
) -> tuple[dict[str, dict[str, Any]], dict[str, dict[str, Any]]]:
    """Per-side summaries of every parameter and the symmetry of their means.

    A parameter that only one side has is flagged ``one_sided``.

    Parameters
    ----------
    steps : list of dict
        The step records (``side`` and the keys of :data:`PARAMETERS` via :data:`STEP_KEY`).
    flags : Flags
        Receives the ``one_sided`` flag.

    Returns
    -------
    summary : dict
        ``summary[side][parameter]``: ``mean``, ``sd``, ``n`` and ``unit``.
    symmetry : dict
        ``symmetry[parameter]``: ``left``, ``right`` (the means) and every metric.
    """
    summary = {
        side: {
            p: {**_stats([s[STEP_KEY.get(p, p)] for s in steps if s["side"] == side]), "unit": u}
            for p, u in PARAMETERS.items()
        }
        for side in SIDES
    }
    symmetry = {}
    one_sided: dict[str, list[str]] = {"left": [], "right": []}
    for p in PARAMETERS:
        lm, rm = summary["left"][p]["mean"], summary["right"][p]["mean"]
        symmetry[p] = {"left": lm, "right": rm, **symmetry_metrics(lm, rm)}
        if (lm is None) != (rm is None):
            one_sided["left" if lm is not None else "right"].append(p)
    for side, ps in one_sided.items():
        if ps:
            flags(
                "one_sided",
                f"only the {side} side has {', '.join(ps)}: no symmetry for "
                f"{'it' if len(ps) == 1 else 'them'}",
            )
    return summary, symmetry
