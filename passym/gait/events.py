"""Heel strikes and toe-offs from force plates and from markers, and their agreement.

Force-plate contacts are found by :mod:`passym.gait.contacts`, marker events by
:mod:`passym.gait.marker_events`; this module merges them.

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
from numpy.typing import NDArray

if TYPE_CHECKING:
    pass
from .contacts import KINDS, SIDES, Contact, assign_sides, detect_contacts, plate_status
from .marker_events import axis_name, pelvis_centre, sample_at, zeni_events
from .markers import runs_true

__all__ = [
    "KINDS",
    "SIDES",
    "Contact",
    "EventSet",
    "assign_sides",
    "axis_name",
    "combine",
    "detect_contacts",
    "disagreement_summary",
    "pelvis_centre",
    "plate_status",
    "runs_true",
    "sample_at",
    "zeni_events",
]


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
