"""Heel strikes and toe-offs from force plates and from markers, and their agreement.

Force plates
    Each plate's low-passed vertical force is thresholded with hysteresis: a *contact* is a
    run above ``contact_off`` (20 N) that reaches ``contact_on`` (50 N); runs separated by
    less than ``min_swing`` (0.02 s) are one contact and contacts shorter than
    ``min_contact`` (0.1 s) are ignored. The heel strike is the upward 20 N crossing that
    starts the contact and the toe-off the downward 20 N crossing that ends it, both
    linearly interpolated between analog samples. A plate already loaded when the recording
    starts gives no heel strike for that contact (and no toe-off if still loaded at the end).

Markers (Zeni et al. 2008, Gait & Posture 27:710)
    With ``d`` the horizontal walking direction, a heel strike is a local maximum of
    ``(heel - pelvis centre) · d`` and a toe-off a local minimum of ``(toe - pelvis centre) · d``
    (pelvis centre: mean of LASI, RASI, LPSI, RPSI, or of the ASIS and the sacrum), refined
    to sub-frame time by a parabola through the extremum and its neighbours.

Sides
    Unless a plate is mapped, each contact is given to the foot whose heel-to-toe segment
    (or its one visible marker) is nearest the centre of pressure while the plate is loaded
    above half its peak (``"cop"``); failing that, the foot whose heel is over the plate (``"heel over plate"``);
    failing that, the side whose heel is lowest during loading (``"lowest heel"``).

Both
    When both exist, every force event is matched to the marker event of the same side and
    kind nearest in time (within ``event_tolerance``, default 0.2 s). The reported event is
    the force event when it is matched and *clean* (heel over the plate at heel strike, toe
    over it at toe-off), otherwise the marker event; unmatched force events where the
    markers were visible are rejected (typically a second foot landing on the plate, as on
    a split-belt treadmill when a foot crosses the belt gap), and so are unclean force
    events with no marker event to stand in. The disagreement, marker time minus force time
    (s), is reported for every matched pair. Marker events standing in for force events are
    shifted by the median disagreement of their side and kind when at least three clean
    pairs give one, else by the other side's (Zeni's detector is biased by a few frames;
    the shift is reported). With no plates the marker events are used as detected.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.signal import find_peaks

from .markers import nan_runs

if TYPE_CHECKING:
    from .c3d import ForcePlate

SIDES = ("left", "right")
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
        """Whether the contact has both its heel strike and its toe-off.

        Returns
        -------
        bool
            True when neither time is None.
        """
        return self.heel_strike is not None and self.toe_off is not None


def runs_true(mask: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` runs where ``mask`` is True.

    Parameters
    ----------
    mask : numpy.ndarray, shape (n,)
        Per-sample flags (cast to bool).

    Returns
    -------
    list of tuple of int
        ``(start, stop)`` of each run of True samples, in order.
    """
    return nan_runs(~np.asarray(mask, bool))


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


def plate_status(force: np.ndarray, on: float = 50.0) -> tuple[str, str]:
    """``("dead" | "unloaded" | "ok", reason)`` from a plate's raw lab-frame force.

    Parameters
    ----------
    force : numpy.ndarray, shape (n, 3)
        Ground reaction force (N), lab frame.
    on : float, optional
        Contact threshold (N): a plate whose vertical force never exceeds it is unloaded.

    Returns
    -------
    status : str
        ``"dead"`` (no or flat signal), ``"unloaded"`` or ``"ok"``.
    reason : str
        Why, for a status other than ``"ok"`` (else ``""``).
    """
    if force.size == 0 or not np.isfinite(force).any():
        return "dead", "no force samples"
    fz = force[:, 2]
    ptp = float(np.nanmax(fz) - np.nanmin(fz))
    if ptp < 1.0 or np.all(np.nanstd(force, axis=0) < 0.05):
        return "dead", f"vertical force is flat (peak-to-peak {ptp:.2g} N)"
    if np.nanmax(fz) <= on:
        return "unloaded", f"vertical force never exceeds {on:g} N (max {np.nanmax(fz):.0f} N)"
    return "ok", ""


# --------------------------------------------------------------------------- kinematics helpers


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


def walking_direction(
    m: dict[str, np.ndarray],
    pelvis: np.ndarray | None,
    forces: list[tuple[np.ndarray, list[Contact]]] | None = None,
) -> tuple[np.ndarray | None, str]:
    """Unit horizontal walking direction ``(dx, dy)`` and how it was found.

    From the pelvis (ASIS midpoint minus PSIS midpoint or sacrum), else from the pelvis
    travel, else from the force plates (the early-stance horizontal force brakes, so it
    points backwards). Within 10° of a lab axis it is snapped onto that axis.

    Parameters
    ----------
    m : dict of str to numpy.ndarray
        Marker role -> ``(n_frames, 3)`` trajectory (m).
    pelvis : numpy.ndarray, shape (n_frames, 3) or None
        Pelvis centre (m) from :func:`pelvis_centre`.
    forces : list of tuple, optional
        ``(force, contacts)`` per plate: ``(n_samples, 3)`` force (N) and its contacts.

    Returns
    -------
    direction : numpy.ndarray, shape (2,) or None
        Unit horizontal direction (lab x, y), or None when it cannot be found.
    how : str
        What it was found from (``"unknown"`` when None).
    """
    vec, how = None, ""
    front = [m[k] for k in ("LASI", "RASI") if k in m]
    back = [m[k] for k in ("LPSI", "RPSI") if k in m] or ([m["SACR"]] if "SACR" in m else [])
    if len(front) == 2 and back:
        v = (np.mean(front, axis=0) - np.mean(back, axis=0))[:, :2]
        v = v[np.all(np.isfinite(v), axis=1)]
        if len(v):
            vec, how = np.median(v, axis=0), "pelvis orientation (ASIS midpoint - PSIS/sacrum)"
    if vec is None and pelvis is not None:
        ok = np.flatnonzero(np.all(np.isfinite(pelvis[:, :2]), axis=1))
        if len(ok) > 1 and np.hypot(*(pelvis[ok[-1], :2] - pelvis[ok[0], :2])) > 0.5:
            vec, how = pelvis[ok[-1], :2] - pelvis[ok[0], :2], "pelvis travel"
    if vec is None and forces:
        acc = np.zeros(2)
        for force, contacts in forces:
            for c in contacts:
                if c.complete:
                    n = c.stop - c.start
                    acc += force[c.start : c.start + max(1, n // 5), :2].sum(axis=0)
        if np.hypot(*acc) > 0:
            vec, how = -acc, "force plates (early-stance braking force)"
    if vec is None or not np.hypot(*vec) > 0:
        return None, "unknown"
    u = vec / np.hypot(*vec)
    for axis in (np.array([1.0, 0]), np.array([0, 1.0])):
        for sgn in (1, -1):
            if np.dot(u, sgn * axis) > np.cos(np.radians(10)):
                return sgn * axis, how + " (snapped to the lab axis)"
    return u, how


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


@dataclass
class EventSet:
    """Final events per side and kind, each with the detector it came from.

    Attributes
    ----------
    times : dict of str to dict of str to list of float
        ``times[side][kind]``: sorted event times (s, file clock).
    sources : dict of str to dict of str to list of str
        ``sources[side][kind][i]``: the detector of ``times[side][kind][i]`` (``"force"``
        or ``"markers"``, possibly offset-corrected).
    disagreement : dict of str to dict of str to list of dict
        Every matched force/marker pair: ``force``, ``markers`` and ``difference``
        (marker - force) times (s), ``plate``, and which one was ``used``.
    rejected : list of dict
        Force events not used: ``side``, ``kind``, ``time`` (s), ``plate``, ``reason``.
    detectors : str
        The detectors that gave events, e.g. ``"force plates + markers (Zeni et al. 2008)"``.
    marker_offsets : dict of str to dict of str to dict
        ``marker_offsets[side][kind]``: median marker - force ``offset`` (s, or None),
        the number ``n`` of pairs it came from and the side (``from``) they were on.
    """

    times: dict[str, dict[str, list[float]]]
    sources: dict[str, dict[str, list[str]]]
    disagreement: dict[str, dict[str, list[dict[str, Any]]]]
    rejected: list[dict[str, Any]]
    detectors: str
    marker_offsets: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)

    def sorted_all(self, kind: str) -> list[tuple[float, str]]:
        """Events of one kind of both sides, in time order.

        Parameters
        ----------
        kind : str
            ``"heel_strike"`` or ``"toe_off"``.

        Returns
        -------
        list of tuple of (float, str)
            ``(time (s), side)`` pairs sorted by time.
        """
        return sorted((t, s) for s in SIDES for t in self.times[s][kind])


def _match(force_t: list[float], marker_t: np.ndarray, tol: float) -> dict[int, int]:
    """One-to-one nearest matching within ``tol``: force index -> marker index."""
    pairs = sorted(
        (abs(ft - mt), i, j)
        for i, ft in enumerate(force_t)
        for j, mt in enumerate(marker_t)
        if abs(ft - mt) <= tol
    )
    used_f: set[int] = set()
    used_m: set[int] = set()
    out: dict[int, int] = {}
    for _, i, j in pairs:
        if i in used_f or j in used_m:
            continue
        out[i] = j
        used_f.add(i)
        used_m.add(j)
    return out


def combine(
    contacts: list[Contact],
    marker: dict[str, dict[str, np.ndarray]],
    marker_visible: Callable[[str, str, float], bool],
    tol: float,
    min_pairs: int = 3,
) -> EventSet:
    """Merge force and marker events (see the module docstring).

    ``marker[side][kind]`` are the marker event times; ``marker_visible(side, kind, t)``
    says whether the markers that detector needs were visible around ``t``. Marker times
    standing in for force times are corrected by the median marker - force offset of the
    clean matched pairs of that side and kind when there are at least ``min_pairs`` of
    them, else of the other side's (e.g. behind a dead plate); the offsets are reported.

    Parameters
    ----------
    contacts : list of Contact
        Force-plate contacts of all plates, sides assigned; ``clean_on``/``clean_off``
        of rejected events are cleared in place.
    marker : dict of str to dict of str to numpy.ndarray
        ``marker[side][kind]``: marker event times (s), as from :func:`zeni_events`.
    marker_visible : callable
        ``marker_visible(side, kind, t) -> bool``.
    tol : float
        Largest force/marker time difference that still matches (s).
    min_pairs : int, optional
        Clean matched pairs needed for an offset correction.

    Returns
    -------
    EventSet
        The chosen events, their sources, disagreements, rejections and offsets.
    """
    times: dict[str, dict[str, list[float]]] = {s: {k: [] for k in KINDS} for s in SIDES}
    sources: dict[str, dict[str, list[str]]] = {s: {k: [] for k in KINDS} for s in SIDES}
    disagreement: dict[str, dict[str, list[dict[str, Any]]]] = {
        s: {k: [] for k in KINDS} for s in SIDES
    }
    offsets: dict[str, dict[str, dict[str, Any]]] = {s: {} for s in SIDES}
    rejected: list[dict[str, Any]] = []
    have_force = any(c.side for c in contacts)
    have_markers = any(len(marker.get(s, {}).get(k, [])) for s in SIDES for k in KINDS)

    def _ftime(c: Contact, kind: str) -> float | None:
        return c.heel_strike if kind == "heel_strike" else c.toe_off

    def _fclean(c: Contact, kind: str) -> bool:
        return c.clean_on if kind == "heel_strike" else c.clean_off

    plan: dict[
        tuple[str, str], tuple[list[tuple[float, Contact]], NDArray[np.float64], dict[int, int]]
    ] = {}
    pairs: dict[tuple[str, str], list[float]] = {}
    for side in SIDES:
        for kind in KINDS:
            fev = [
                (ft, c) for c in contacts if c.side == side and (ft := _ftime(c, kind)) is not None
            ]
            mt = np.asarray(marker.get(side, {}).get(kind, []), float)
            m = _match([t for t, _ in fev], mt, tol) if len(mt) else {}
            plan[(side, kind)] = (fev, mt, m)
            pairs[(side, kind)] = [
                float(mt[j]) - fev[i][0] for i, j in m.items() if _fclean(fev[i][1], kind)
            ]
    for side in SIDES:
        other = "right" if side == "left" else "left"
        for kind in KINDS:
            own, alt = pairs[(side, kind)], pairs[(other, kind)]
            if len(own) >= min_pairs:
                offsets[side][kind] = {"offset": float(np.median(own)), "n": len(own), "from": side}
            elif len(alt) >= min_pairs:
                offsets[side][kind] = {
                    "offset": float(np.median(alt)),
                    "n": len(alt),
                    "from": other,
                }
            else:
                offsets[side][kind] = {"offset": None, "n": 0, "from": None}

    for side in SIDES:
        for kind in KINDS:
            fev, mt, m = plan[(side, kind)]
            off = offsets[side][kind]["offset"]
            msrc = (
                "markers"
                if off is None
                else "markers (offset-corrected)"
                if offsets[side][kind]["from"] == side
                else "markers (offset from the other side)"
            )

            def _mtime(j: int, mt: NDArray[np.float64] = mt, off: float | None = off) -> float:
                return float(mt[j]) - (off or 0.0)

            chosen: list[tuple[float, str]] = []
            used_m: set[int] = set()
            for i, (t, c) in enumerate(fev):
                clean = _fclean(c, kind)
                if i in m:
                    j = m[i]
                    used_m.add(j)
                    disagreement[side][kind].append(
                        {
                            "force": round(t, 5),
                            "markers": round(float(mt[j]), 5),
                            "difference": round(float(mt[j]) - t, 5),
                            "plate": c.plate,
                            "used": "force" if clean else "markers",
                        }
                    )
                    if clean:
                        chosen.append((t, "force"))
                    else:
                        chosen.append((_mtime(j), msrc))
                        rejected.append(
                            {
                                "side": side,
                                "kind": kind,
                                "time": round(t, 5),
                                "plate": c.plate,
                                "reason": "foot not over the plate at this event: marker time used",
                            }
                        )
                        _mark(c, kind)
                elif len(mt) and marker_visible(side, kind, t):
                    rejected.append(
                        {
                            "side": side,
                            "kind": kind,
                            "time": round(t, 5),
                            "plate": c.plate,
                            "reason": f"no marker {kind.replace('_', ' ')} "
                            f"within {tol:g} s (another foot on the plate?)",
                        }
                    )
                    _mark(c, kind)
                elif not clean:
                    rejected.append(
                        {
                            "side": side,
                            "kind": kind,
                            "time": round(t, 5),
                            "plate": c.plate,
                            "reason": (
                                c.notes[-1] if c.notes else "foot not over the plate at this event"
                            )
                            + "; no marker event to replace it",
                        }
                    )
                    _mark(c, kind)
                else:
                    chosen.append((t, "force"))
            for j in range(len(mt)):
                if j not in used_m:
                    chosen.append((_mtime(j), msrc))
            chosen.sort()
            times[side][kind] = [round(t, 5) for t, _ in chosen]
            sources[side][kind] = [s for _, s in chosen]
    det = (
        "force plates + markers (Zeni et al. 2008)"
        if have_force and have_markers
        else "force plates"
        if have_force
        else "markers (Zeni et al. 2008)"
        if have_markers
        else "none"
    )
    return EventSet(times, sources, disagreement, rejected, det, offsets)


def _mark(c: Contact, kind: str) -> None:
    if kind == "heel_strike":
        c.clean_on = False
    else:
        c.clean_off = False


def disagreement_summary(ev: EventSet) -> dict[str, dict[str, dict[str, Any]]]:
    """Mean, SD, max |.| and count of marker - force differences per side and kind (s).

    Parameters
    ----------
    ev : EventSet
        Combined events, from :func:`combine`.

    Returns
    -------
    dict
        ``out[side][kind]`` with ``n`` (pairs), ``mean``, ``sd`` (ddof 1) and ``max_abs``
        of the marker - force differences (s; None when too few pairs).
    """
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for side in SIDES:
        out[side] = {}
        for kind in KINDS:
            d = np.array([x["difference"] for x in ev.disagreement[side][kind]], float)
            out[side][kind] = {
                "n": int(d.size),
                "mean": float(d.mean()) if d.size else None,
                "sd": float(d.std(ddof=1)) if d.size > 1 else None,
                "max_abs": float(np.abs(d).max()) if d.size else None,
            }
    return out
