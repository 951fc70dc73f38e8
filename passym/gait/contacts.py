"""Force-plate contacts: when a foot loads a plate, and which foot it is.

Force plates
    Each plate's low-passed vertical force is thresholded with hysteresis: a *contact* is a
    run above ``contact_off`` (20 N) that reaches ``contact_on`` (50 N); runs separated by
    less than ``min_swing`` (0.02 s) are one contact and contacts shorter than
    ``min_contact`` (0.1 s) are ignored. The heel strike is the upward 20 N crossing that
    starts the contact and the toe-off the downward 20 N crossing that ends it, both
    linearly interpolated between analog samples. A plate already loaded when the recording
    starts gives no heel strike for that contact (and no toe-off if still loaded at the end).

Sides
    Unless a plate is mapped, each contact is given to the foot whose heel-to-toe segment
    (or its one visible marker) is nearest the centre of pressure while the plate is loaded
    above half its peak (``"cop"``); failing that, the foot whose heel is over the plate (``"heel over plate"``);
    failing that, the side whose heel is lowest during loading (``"lowest heel"``).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .markers import runs_true

if TYPE_CHECKING:
    from .c3d import ForcePlate
from .marker_events import sample_at

#: The two sides, in report order.
SIDES = ("left", "right")
#: The two event kinds.
KINDS = ("heel_strike", "toe_off")


@dataclass
class Contact:
    """One loading of one plate; times on the file clock (s).

    Attributes
    ----------
    plate : int
        1-based plate number.
    start, stop : int
        Analog sample range ``[start, stop)`` where the vertical force exceeds
        ``contact_off``.
    heel_strike : float or None
        Upward ``contact_off`` crossing (s), or None if the plate was loaded when the
        recording started.
    toe_off : float or None
        Downward ``contact_off`` crossing (s), or None if still loaded at the end.
    peak : float
        Peak vertical force of the contact (N).
    side : str or None
        ``"left"``, ``"right"`` or None (unassigned).
    side_method : str
        How the side was found (``"map"``, ``"cop"``, ``"heel over plate"``,
        ``"lowest heel"``, ...).
    clean_on, clean_off : bool
        Whether the heel strike (toe-off) force event is usable: the foot was over
        the plate and no second foot loaded it.
    shared : bool
        Whether the other foot struck or left while over this plate during the contact.
    notes : list of str
        Why an event of this contact was not used.
    """

    plate: int
    start: int
    stop: int
    heel_strike: float | None
    toe_off: float | None
    peak: float
    side: str | None = None
    side_method: str = ""
    clean_on: bool = True
    clean_off: bool = True
    shared: bool = False
    notes: list[str] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """Whether the contact has both its heel strike and its toe-off."""
        return self.heel_strike is not None and self.toe_off is not None


def detect_contacts(
    fz: np.ndarray,
    t: np.ndarray,
    *,
    on: float = 50.0,
    off: float = 20.0,
    min_contact: float = 0.1,
    min_swing: float = 0.02,
    plate: int = 0,
) -> list[Contact]:
    """Contacts of one plate from its vertical force ``fz`` (N) sampled at times ``t`` (s).

    Parameters
    ----------
    fz : numpy.ndarray, shape (n,)
        Low-passed vertical ground reaction force (N); NaN counts as unloaded.
    t : numpy.ndarray, shape (n,)
        Sample times on the file clock (s).
    on : float, optional
        Force a contact must reach to count (N).
    off : float, optional
        Force threshold that bounds a contact and times its events (N).
    min_contact : float, optional
        Shorter contacts are ignored (s).
    min_swing : float, optional
        Unloadings shorter than this are bridged (s).
    plate : int, optional
        Plate number stored in each contact.

    Returns
    -------
    list of Contact
        Contacts in time order, sides not yet assigned.
    """
    f = np.where(np.isfinite(fz), fz, 0.0)
    n = len(f)
    runs = [r for r in runs_true(f > off)]
    merged: list[list[int]] = []
    for s, e in runs:
        if merged and t[s] - t[merged[-1][1] - 1] < min_swing:
            merged[-1][1] = e
        else:
            merged.append([s, e])
    out = []
    for s, e in merged:
        peak = float(f[s:e].max())
        if peak <= on or t[e - 1] - t[s] < min_contact:
            continue
        hs = None
        if s > 0:
            a, b = f[s - 1], f[s]
            hs = (
                float(t[s - 1] + (off - a) / (b - a) * (t[s] - t[s - 1])) if b != a else float(t[s])
            )
        to = None
        if e < n:
            a, b = f[e - 1], f[e]
            to = (
                float(t[e - 1] + (a - off) / (a - b) * (t[e] - t[e - 1])) if a != b else float(t[e])
            )
        out.append(Contact(plate=plate, start=s, stop=e, heel_strike=hs, toe_off=to, peak=peak))
    return out


class PlateStatus(enum.StrEnum):
    """Whether a plate can give contacts: ``"ok"``, ``"unloaded"`` or ``"dead"`` (ignored)."""

    OK = "ok"
    UNLOADED = "unloaded"
    DEAD = "dead"


def plate_status(force: np.ndarray, on: float = 50.0) -> tuple[PlateStatus, str]:
    """The :class:`PlateStatus` of a plate from its raw lab-frame force, and why.

    Parameters
    ----------
    force : numpy.ndarray, shape (n, 3)
        Ground reaction force (N), lab frame.
    on : float, optional
        Contact threshold (N): a plate whose vertical force never exceeds it is unloaded.

    Returns
    -------
    status : PlateStatus
        ``DEAD`` (no or flat signal), ``UNLOADED`` or ``OK``.
    reason : str
        Why, for a status other than ``"ok"`` (else ``""``).
    """
    if force.size == 0 or not np.isfinite(force).any():
        return PlateStatus.DEAD, "no force samples"
    fz = force[:, 2]
    ptp = float(np.nanmax(fz) - np.nanmin(fz))
    if ptp < 1.0 or np.all(np.nanstd(force, axis=0) < 0.05):
        return PlateStatus.DEAD, f"vertical force is flat (peak-to-peak {ptp:.2g} N)"
    if np.nanmax(fz) <= on:
        return (
            PlateStatus.UNLOADED,
            f"vertical force never exceeds {on:g} N (max {np.nanmax(fz):.0f} N)",
        )
    return PlateStatus.OK, ""


# --------------------------------------------------------------------------- kinematics helpers


def assign_sides(
    contacts: list[Contact],
    plate: ForcePlate,
    t_analog: np.ndarray,
    t_pts: np.ndarray,
    feet: dict[str, dict[str, np.ndarray]],
    mapped: str | None = None,
) -> None:
    """Set ``side`` and ``side_method`` of each contact on ``plate`` (in place).

    Parameters
    ----------
    contacts : list of Contact
        Contacts of ``plate``; updated in place.
    plate : ForcePlate
        The plate (its force, centre of pressure and outline are used).
    t_analog : numpy.ndarray, shape (n_samples,)
        Analog sample times (s).
    t_pts : numpy.ndarray, shape (n_frames,)
        Point-frame times (s).
    feet : dict of str to dict of str to numpy.ndarray
        Side -> ``{"heel": ..., "toe": ...}`` trajectories ``(n_frames, 3)`` (m), those
        present.
    mapped : str or None, optional
        Side fixed by the marker map (``"left"``, ``"right"`` or ``"none"``); None
        assigns automatically (see the module docstring).
    """
    for c in contacts:
        if mapped is not None:
            c.side, c.side_method = (None if mapped == "none" else mapped), "map"
            continue
        fz = plate.force[c.start : c.stop, 2]
        idx = c.start + np.flatnonzero(fz >= 0.5 * c.peak)
        if len(idx) > 40:
            idx = idx[np.linspace(0, len(idx) - 1, 40).astype(int)]
        times = t_analog[idx]
        cop = plate.cop[idx, :2]
        dist: dict[str, float] = {}
        over: dict[str, float] = {}
        low: dict[str, float] = {}
        for side in SIDES:
            foot = feet.get(side, {})
            ends = [sample_at(foot[k], t_pts, times) for k in ("heel", "toe") if k in foot]
            if not ends:
                continue
            a, b = ends[0], ends[-1]  # heel-to-toe segment, or one marker as a point
            dd = _seg_dist(cop, a[:, :2], b[:, :2])
            ok = np.isfinite(dd)
            if ok.sum() >= 3:
                dist[side] = float(np.median(dd[ok]))
            okh = np.all(np.isfinite(a), axis=1)
            if okh.sum() >= 3:
                over[side] = float(plate.contains(a[okh, :2], margin=0.02).mean())
                low[side] = float(np.median(a[okh, 2]))
        c.side, c.side_method = None, "unassigned"
        if len(dist) == 2:
            near, far = sorted(dist, key=dist.__getitem__)
            if dist[near] < 0.15 and (
                dist[far] > 1.5 * dist[near] or dist[far] - dist[near] > 0.05
            ):
                c.side, c.side_method = near, "cop"
                continue
        if len(over) == 2:
            inside = [s for s in SIDES if over[s] > 0.5]
            if len(inside) == 1:
                c.side, c.side_method = inside[0], "heel over plate"
                continue
        if len(low) == 2 and abs(low["left"] - low["right"]) > 0.02:
            c.side, c.side_method = min(low, key=low.__getitem__), "lowest heel"
        elif len(dist) == 1:
            ((only, dv),) = dist.items()
            other = "right" if only == "left" else "left"
            if dv < 0.1:
                c.side, c.side_method = only, "cop (one foot visible)"
            elif dv > 0.25 and not feet.get(other):
                c.side, c.side_method = other, "cop (the visible foot is elsewhere)"


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    den = np.sum(ab * ab, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.clip(np.sum((p - a) * ab, axis=1) / den, 0, 1)
    u = np.where(den > 0, u, 0.0)
    closest = a + u[:, None] * ab
    dist: np.ndarray = np.hypot(*(p - closest).T)
    return dist


# --------------------------------------------------------------------------- combination
