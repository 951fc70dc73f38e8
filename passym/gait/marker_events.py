"""What the markers say: the pelvis centre, the walking direction and Zeni's events.

Markers (Zeni et al. 2008, Gait & Posture 27:710)
    With ``d`` the horizontal walking direction, a heel strike is a local maximum of
    ``(heel - pelvis centre) · d`` and a toe-off a local minimum of ``(toe - pelvis centre) · d``
    (pelvis centre: mean of LASI, RASI, LPSI, RPSI, or of the ASIS and the sacrum), refined
    to sub-frame time by a parabola through the extremum and its neighbours.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import find_peaks

from .markers import runs_true


def sample_at(traj: np.ndarray, t_pts: np.ndarray, times: ArrayLike) -> np.ndarray:
    """Linear interpolation of a ``(n, k)`` trajectory at ``times``; NaN near missing samples.

    Parameters
    ----------
    traj : numpy.ndarray, shape (n, k)
        Samples at ``t_pts`` (any unit, e.g. marker positions in m).
    t_pts : numpy.ndarray, shape (n,)
        Uniformly spaced sample times (s).
    times : array_like, shape (m,) or scalar
        Times to sample at (s).

    Returns
    -------
    numpy.ndarray, shape (m, k)
        Interpolated samples; NaN outside ``t_pts`` and next to missing samples.
    """
    times = np.atleast_1d(np.asarray(times, float))
    x = (times - t_pts[0]) / (t_pts[1] - t_pts[0]) if len(t_pts) > 1 else np.zeros_like(times)
    i0 = np.clip(np.floor(x).astype(int), 0, len(t_pts) - 1)
    i1 = np.clip(i0 + 1, 0, len(t_pts) - 1)
    w = (x - i0)[:, None]
    out: np.ndarray = traj[i0] * (1 - w) + traj[i1] * w
    outside = (x < -1e-9) | (x > len(t_pts) - 1 + 1e-9)
    out[outside] = np.nan
    return out


def pelvis_centre(m: dict[str, np.ndarray]) -> tuple[np.ndarray | None, str]:
    """Mean of the pelvis markers present (four, else ASIS + sacrum, else two PSIS).

    Parameters
    ----------
    m : dict of str to numpy.ndarray
        Marker role -> ``(n_frames, 3)`` trajectory (m).

    Returns
    -------
    centre : numpy.ndarray, shape (n_frames, 3) or None
        Pelvis centre (m), or None when no usable combination is present.
    combo : str
        The roles averaged, e.g. ``"LASI+RASI+LPSI+RPSI"`` (``""`` when none).
    """
    for combo in (
        ("LASI", "RASI", "LPSI", "RPSI"),
        ("LASI", "RASI", "SACR"),
        ("LPSI", "RPSI"),
        ("SACR",),
        ("LASI", "RASI"),
    ):
        if all(k in m for k in combo):
            return np.mean([m[k] for k in combo], axis=0), "+".join(combo)
    return None, ""


def axis_name(d: np.ndarray) -> str:
    """Name a horizontal direction: a lab axis, else its components.

    Parameters
    ----------
    d : numpy.ndarray, shape (2,)
        Unit horizontal direction (lab x, y).

    Returns
    -------
    str
        ``"+X"``, ``"-X"``, ``"+Y"``, ``"-Y"``, or ``"(dx, dy, 0)"`` to 3 decimals.
    """
    if abs(d[0]) == 1.0 and d[1] == 0:
        return "+X" if d[0] > 0 else "-X"
    if abs(d[1]) == 1.0 and d[0] == 0:
        return "+Y" if d[1] > 0 else "-Y"
    return f"({d[0]:.3f}, {d[1]:.3f}, 0)"


def _extrema(
    x: np.ndarray,
    t: np.ndarray,
    sign: int,
    min_stride: float,
    raw: np.ndarray | None = None,
    refine: int = 3,
) -> np.ndarray:
    """Times of the extrema (``sign`` +1 maxima, -1 minima) of ``x``, sub-frame.

    Found on ``x`` (filtered); when ``raw`` (the unfiltered signal) is given, each is moved
    to the extremum of ``raw`` within ``refine`` frames, because filtering shifts a sharp,
    asymmetric reversal such as the heel's at contact by a few frames.
    """
    rate = 1.0 / (t[1] - t[0])
    valid = np.isfinite(x)
    if valid.sum() < 10:
        return np.array([])
    spread = np.nanpercentile(x, 95) - np.nanpercentile(x, 5)
    prom = max(0.05, 0.25 * spread)
    found: list[float] = []
    for s, e in runs_true(valid):
        if e - s < 5:
            continue
        seg = sign * x[s:e]
        pk, _ = find_peaks(seg, prominence=prom, distance=max(1, int(min_stride * rate)))
        for p in pk:
            y = seg
            if raw is not None:
                r = sign * raw[s:e]
                lo, hi = max(1, p - refine), min(len(r) - 1, p + refine + 1)
                win = r[lo:hi]
                if np.isfinite(win).all() and np.isfinite(r[lo - 1 : hi + 1]).all():
                    p = lo + int(np.argmax(win))
                    y = r
            y0, y1, y2 = y[p - 1], y[p], y[p + 1]
            den = y0 - 2 * y1 + y2
            shift = 0.5 * (y0 - y2) / den if den != 0 else 0.0
            found.append(t[s + p] + float(np.clip(shift, -0.5, 0.5)) / rate)
    return np.array(sorted(found))


def zeni_events(
    heel: np.ndarray | None,
    toe: np.ndarray | None,
    pelvis: np.ndarray,
    d: np.ndarray,
    t: np.ndarray,
    min_stride: float = 0.5,
    raw: dict[str, np.ndarray | None] | None = None,
) -> dict[str, np.ndarray]:
    """Zeni heel strikes (max heel-pelvis AP) and toe-offs (min toe-pelvis AP), file clock.

    Parameters
    ----------
    heel, toe : numpy.ndarray, shape (n_frames, 3) or None
        Filtered heel and toe trajectories (m) of one foot; a missing one gives no events
        of its kind.
    pelvis : numpy.ndarray, shape (n_frames, 3)
        Filtered pelvis centre (m).
    d : numpy.ndarray, shape (2,)
        Unit horizontal walking direction.
    t : numpy.ndarray, shape (n_frames,)
        Point-frame times on the file clock (s).
    min_stride : float, optional
        Smallest time between two events of one kind (s).
    raw : dict of str to numpy.ndarray or None, optional
        The unfiltered ``"heel"``, ``"toe"`` and ``"pelvis"`` for the refinement
        described in :func:`_extrema`.

    Returns
    -------
    dict of str to numpy.ndarray
        ``"heel_strike"`` and ``"toe_off"`` -> sorted event times (s), sub-frame.
    """
    raw = raw or {}
    out = {"heel_strike": np.array([]), "toe_off": np.array([])}
    rp = raw.get("pelvis")
    for kind, traj, sign, key in (("heel_strike", heel, +1, "heel"), ("toe_off", toe, -1, "toe")):
        if traj is None:
            continue
        r = raw.get(key)
        rsig = (r - rp)[:, :2] @ d if r is not None and rp is not None else None
        out[kind] = _extrema((traj - pelvis)[:, :2] @ d, t, sign, min_stride, raw=rsig)
    return out


# --------------------------------------------------------------------------- plate sides
