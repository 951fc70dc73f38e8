"""Marker names, gap filling and zero-lag low-pass filtering.

Marker map
    passym looks markers up by *role* (``LHEE``, ``RTOE``, ``LASI`` ...). Each role has a
    list of candidate labels tried in order (:data:`DEFAULT_MARKERS`, e.g. the left toe is
    ``LTOE``, else ``LMT2``, ``LMT1``...). A TOML map (``--markers MAP.toml``) overrides any
    role and can also fix plate sides and processing settings::

        [markers]            # role = label, or a list of labels tried in order
        LHEE = "LCAL"
        RTOE = ["RMT2", "RTOE"]

        [plates]             # optional: plate number -> side (skips automatic assignment)
        1 = "left"
        2 = "right"

        [processing]         # optional; quantities carry units
        max_gap = "0.1 s"            # longest marker gap filled by cubic spline
        marker_cutoff = "6 Hz"       # zero-lag Butterworth, markers
        force_cutoff = "20 Hz"       # zero-lag Butterworth, forces
        filter_order = 4             # order of the complete (forward + backward) filter
        contact_on = "50 N"          # vertical force that confirms a contact
        contact_off = "20 N"         # vertical force that ends one (and times both events)
        min_contact = "0.1 s"        # shorter loadings are ignored
        min_swing = "0.02 s"         # shorter unloadings are bridged
        event_tolerance = "0.2 s"    # force and marker events further apart do not match
        environment = "auto"         # "treadmill", "overground" or "auto"

Signals
    :func:`fill_gaps` and :func:`lowpass` take samples ``x`` of shape ``(n,)`` or ``(n, k)``,
    time on axis 0, in any unit, NaN marking a missing sample, and their sampling ``rate``
    (Hz).

Gaps
    Short gaps (at most ``max_gap``, default 0.1 s) *inside* a trajectory are filled with a
    cubic spline through the valid samples on either side; longer gaps, and gaps at the
    start or end, stay NaN and are reported. Nothing is silently bridged.

Filtering
    Zero-lag Butterworth low-pass: ``scipy.signal.butter(order // 2, ...)`` as second-order
    sections run forward and backward (``sosfiltfilt``), so the complete filter has the
    stated order (default 4) and no phase lag. The cutoff given is the -3 dB frequency of
    the *complete* filter: the single-pass design cutoff is raised by Winter's correction
    ``1 / (2**(1/2) - 1)**(1/(2 n))`` (n = single-pass order) to compensate for the
    double pass. Defaults: markers 6 Hz, forces 20 Hz. NaN runs are never filtered across:
    each valid segment is filtered on its own (segments too short for the filter's padding
    are kept unfiltered and reported).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, sosfiltfilt

from ..core.errors import InputError
from ..core.files import read_toml
from ..core.units import to_si

#: Candidate labels for each marker role, tried in order.
DEFAULT_MARKERS: dict[str, tuple[str, ...]] = {
    "LHEE": ("LHEE", "LCAL", "LHEEL", "L_HEE", "L.Heel", "LHeel"),
    "RHEE": ("RHEE", "RCAL", "RHEEL", "R_HEE", "R.Heel", "RHeel"),
    "LTOE": ("LTOE", "LMT2", "LMT1", "LTOE1", "LMT5", "L_TOE", "L.Toe", "LToe"),
    "RTOE": ("RTOE", "RMT2", "RMT1", "RTOE1", "RMT5", "R_TOE", "R.Toe", "RToe"),
    "LKNE": ("LKNE", "LLEK", "LLFC", "LKNEE", "L_KNE"),
    "RKNE": ("RKNE", "RLEK", "RLFC", "RKNEE", "R_KNE"),
    "LANK": ("LANK", "LLM", "LLMAL", "L_ANK"),
    "RANK": ("RANK", "RLM", "RLMAL", "R_ANK"),
    "LASI": ("LASI", "LASIS", "L_ASI", "L.ASIS"),
    "RASI": ("RASI", "RASIS", "R_ASI", "R.ASIS"),
    "LPSI": ("LPSI", "LPSIS", "L_PSI", "L.PSIS"),
    "RPSI": ("RPSI", "RPSIS", "R_PSI", "R.PSIS"),
    "SACR": ("SACR", "VSAC", "SACRUM", "S1"),
}

_SETTING_KINDS = {
    "max_gap": "time",
    "marker_cutoff": "frequency",
    "force_cutoff": "frequency",
    "contact_on": "force",
    "contact_off": "force",
    "min_contact": "time",
    "min_swing": "time",
    "event_tolerance": "time",
}


@dataclass(frozen=True)
class Settings:
    """Processing settings (SI). Defaults as stated in the module docstring.

    Attributes
    ----------
    max_gap : float
        Longest interior marker gap filled by cubic spline (s).
    marker_cutoff : float
        -3 dB cutoff of the complete zero-lag marker filter (Hz).
    force_cutoff : float
        -3 dB cutoff of the complete zero-lag force filter (Hz).
    filter_order : int
        Order of the complete (forward + backward) Butterworth filter; even, ≥ 2.
    contact_on : float
        Vertical force that confirms a foot contact (N).
    contact_off : float
        Vertical force that ends a contact and times both events (N); below
        ``contact_on`` (hysteresis).
    min_contact : float
        Shorter loadings are ignored (s).
    min_swing : float
        Shorter unloadings are bridged (s).
    event_tolerance : float
        Force and marker events further apart than this do not match (s).
    environment : str
        ``"treadmill"``, ``"overground"`` or ``"auto"`` (decided from the data).
    """

    max_gap: float = 0.1  # s
    marker_cutoff: float = 6.0  # Hz
    force_cutoff: float = 20.0  # Hz
    filter_order: int = 4  # complete zero-lag filter
    contact_on: float = 50.0  # N
    contact_off: float = 20.0  # N
    min_contact: float = 0.1  # s
    min_swing: float = 0.02  # s
    event_tolerance: float = 0.2  # s
    environment: str = "auto"

    def to_dict(self) -> dict[str, Any]:
        """The settings as a JSON-ready mapping, with units in the key names.

        Returns
        -------
        dict of str to object
            ``max_gap_s``, ``marker_cutoff_hz``, ``force_cutoff_hz``, a ``filter``
            description, ``contact_on_n``, ``contact_off_n``, ``min_contact_s``,
            ``min_swing_s``, ``event_tolerance_s`` and ``environment``.
        """
        return {
            "max_gap_s": self.max_gap,
            "marker_cutoff_hz": self.marker_cutoff,
            "force_cutoff_hz": self.force_cutoff,
            "filter": f"Butterworth low-pass, order "
            f"{self.filter_order} zero-lag (sosfiltfilt), cutoff = -3 dB of the complete filter",
            "contact_on_n": self.contact_on,
            "contact_off_n": self.contact_off,
            "min_contact_s": self.min_contact,
            "min_swing_s": self.min_swing,
            "event_tolerance_s": self.event_tolerance,
            "environment": self.environment,
        }


@dataclass(frozen=True)
class MarkerMap:
    """Role -> candidate labels, optional plate sides and settings.

    Attributes
    ----------
    roles : dict of str to tuple of str
        Marker role (``"LHEE"``, ...) -> candidate labels, tried in order.
    plate_sides : dict of int to str
        Force-plate number -> ``"left"``, ``"right"`` or ``"none"``; empty means
        automatic assignment.
    settings : Settings
        Processing settings.
    source : str
        Where the map came from (the TOML path, or ``"defaults"``).
    """

    roles: dict[str, tuple[str, ...]] = field(default_factory=lambda: dict(DEFAULT_MARKERS))
    plate_sides: dict[int, str] = field(default_factory=dict)
    settings: Settings = field(default_factory=Settings)
    source: str = "defaults"

    def resolve(self, labels: list[str]) -> dict[str, str]:
        """Role -> the first candidate label present in ``labels`` (roles with none omitted).

        Parameters
        ----------
        labels : list of str
            Marker labels present in a trial.

        Returns
        -------
        dict of str to str
            Role -> the label found for it.
        """
        present = set(labels)
        out = {}
        for role, cands in self.roles.items():
            for c in cands:
                if c in present:
                    out[role] = c
                    break
        return out


def load_marker_map(path: str | os.PathLike[str] | None) -> MarkerMap:
    """Read a TOML marker map (see the module docstring); ``None`` gives the defaults.

    Parameters
    ----------
    path : str or os.PathLike or None
        The TOML file, or ``None`` for :data:`DEFAULT_MARKERS` and default settings.

    Returns
    -------
    MarkerMap
        The defaults with the file's roles, plate sides and settings applied (SI).

    Raises
    ------
    InputError
        On an unknown table or setting, a malformed value, or ``contact_off`` not below
        ``contact_on``.
    """
    if path is None:
        return MarkerMap()
    src = str(Path(path))
    data = read_toml(src)
    unknown = set(data) - {"markers", "plates", "processing"}
    if unknown:
        raise InputError(
            src, sorted(unknown)[0], "unknown table (expected markers, plates, processing)"
        )
    roles = dict(DEFAULT_MARKERS)
    for role, value in (data.get("markers") or {}).items():
        if isinstance(value, str):
            cands = (value,)
        elif isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            cands = tuple(value)
        else:
            raise InputError(src, f"markers.{role}", "expected a label or a list of labels")
        roles[str(role).upper()] = cands
    sides: dict[int, str] = {}
    for key, value in (data.get("plates") or {}).items():
        try:
            num = int(str(key).upper().removeprefix("FP"))
        except ValueError:
            raise InputError(
                src, f"plates.{key}", "expected a plate number such as 1 or FP1"
            ) from None
        side = str(value).strip().lower()
        if side not in ("left", "right", "none"):
            raise InputError(
                src, f"plates.{key}", f'side must be "left", "right" or "none", got {value!r}'
            )
        sides[num] = side
    kw: dict[str, Any] = {}
    for key, value in (data.get("processing") or {}).items():
        if key in _SETTING_KINDS:
            kind = _SETTING_KINDS[key]
            if kind == "force":
                kw[key] = _force(value, src, f"processing.{key}")
            else:
                kw[key] = to_si(value, kind, source=src, field=f"processing.{key}")
            if not kw[key] > 0:
                raise InputError(src, f"processing.{key}", "must be positive")
        elif key == "filter_order":
            if not isinstance(value, int) or value < 2 or value % 2:
                raise InputError(src, "processing.filter_order", "expected an even integer >= 2")
            kw[key] = value
        elif key == "environment":
            if value not in ("auto", "treadmill", "overground"):
                raise InputError(
                    src, "processing.environment", 'expected "auto", "treadmill" or "overground"'
                )
            kw[key] = value
        else:
            raise InputError(src, f"processing.{key}", "unknown setting")
    settings = replace(Settings(), **kw)
    if settings.contact_off >= settings.contact_on:
        raise InputError(src, "processing.contact_off", "must be below contact_on (hysteresis)")
    return MarkerMap(roles=roles, plate_sides=sides, settings=settings, source=src)


def _force(value: Any, src: str, fld: str) -> float:
    from ..core.units import ureg

    if not isinstance(value, str):
        raise InputError(src, fld, f'expected a force with units, e.g. "50 N", got {value!r}')
    try:
        return float(ureg.Quantity(value).to("N").magnitude)
    except Exception:
        raise InputError(src, fld, f"{value!r} is not a force (expected units like N)") from None


# --------------------------------------------------------------------------- gaps


@dataclass(frozen=True)
class Gap:
    """A run of missing samples ``[start, stop)`` (frame indices).

    Attributes
    ----------
    start : int
        First missing frame.
    stop : int
        One past the last missing frame.
    filled : bool
        Whether the gap was filled by spline.
    edge : bool
        Whether the gap touches the start or end of the trajectory.
    """

    start: int
    stop: int
    filled: bool
    edge: bool

    @property
    def length(self) -> int:
        """Number of missing frames."""
        return self.stop - self.start


def nan_runs(valid: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` index runs where ``valid`` is False.

    Parameters
    ----------
    valid : numpy.ndarray, shape (n,)
        Per-sample validity (cast to bool).

    Returns
    -------
    list of tuple of int
        ``(start, stop)`` of each run of invalid samples, in order.
    """
    bad = ~np.asarray(valid, bool)
    if not bad.any():
        return []
    d = np.diff(np.concatenate([[0], bad.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist(), strict=True))


def runs_true(mask: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` runs where ``mask`` (cast to bool) is True, in order.

    Parameters
    ----------
    mask : numpy.ndarray, shape (n,)

    Returns
    -------
    list of tuple of int
        The :func:`nan_runs` of ``~mask``.
    """
    return nan_runs(~np.asarray(mask, bool))


def fill_gaps(
    x: np.ndarray, rate: float, max_gap: float = 0.1, context: int = 10
) -> tuple[np.ndarray, list[Gap]]:
    """Fill interior NaN gaps of at most ``max_gap`` seconds by cubic spline.

    ``x`` is ``(n,)`` or ``(n, k)`` (time on axis 0); a sample is missing when any
    component is NaN. The spline runs through up to ``context`` valid samples on each side
    of the gap. Longer gaps and gaps touching either end are left NaN.

    Parameters
    ----------
    x, rate
        The samples and their rate, see the module docstring (Signals).
    max_gap : float, optional
        Longest gap filled (s).
    context : int, optional
        Valid samples used on each side of a gap.

    Returns
    -------
    filled : numpy.ndarray, shape like ``x``
        Float copy of ``x`` with the short interior gaps filled.
    gaps : list of Gap
        Every gap found (``filled`` says which were filled).
    """
    arr = np.array(x, float, copy=True)
    two_d = arr.ndim == 2
    a2 = arr if two_d else arr[:, None]
    valid = np.all(np.isfinite(a2), axis=1)
    n = len(valid)
    gaps: list[Gap] = []
    max_len = int(np.floor(max_gap * rate + 1e-9))
    for start, stop in nan_runs(valid):
        edge = start == 0 or stop == n
        fill = (not edge) and (stop - start) <= max_len
        if fill:
            lo = np.flatnonzero(valid[max(0, start - 4 * context) : start])[-context:] + max(
                0, start - 4 * context
            )
            hi = np.flatnonzero(valid[stop : stop + 4 * context])[:context] + stop
            idx = np.concatenate([lo, hi])
            if len(lo) < 2 or len(hi) < 2:
                fill = False
            else:
                spline = CubicSpline(idx, a2[idx], axis=0)
                a2[start:stop] = spline(np.arange(start, stop))
        gaps.append(Gap(start, stop, fill, edge))
    return (a2 if two_d else a2[:, 0]), gaps


# --------------------------------------------------------------------------- filtering


def butter_sos(cutoff: float, rate: float, order: int = 4) -> np.ndarray:
    """Second-order sections of the single pass of a zero-lag filter of complete ``order``.

    The design cutoff is Winter's corrected one so that the forward-backward filter is
    -3 dB at ``cutoff``.

    Parameters
    ----------
    cutoff : float
        -3 dB frequency of the complete forward-backward filter (Hz).
    rate : float
        Sampling rate (Hz).
    order : int, optional
        Order of the complete filter (even, ≥ 2); a single pass has ``order // 2``.

    Returns
    -------
    numpy.ndarray, shape (ceil(order / 4), 6)
        Second-order sections for :func:`scipy.signal.sosfiltfilt`.

    Raises
    ------
    ValueError
        If ``order`` is not an even integer ≥ 2, or the corrected cutoff is not below
        the Nyquist frequency.
    """
    if order < 2 or order % 2:
        raise ValueError(f"zero-lag filter order must be an even integer >= 2, got {order}")
    n = order // 2
    corrected = cutoff / (2.0**0.5 - 1.0) ** (1.0 / (2 * n))
    nyq = 0.5 * rate
    if not 0 < corrected < nyq:
        raise ValueError(
            f"cutoff {cutoff:g} Hz (corrected {corrected:.3g} Hz) must be below "
            f"the Nyquist frequency {nyq:g} Hz"
        )
    sos: np.ndarray = butter(n, corrected / nyq, btype="low", output="sos")
    return sos


def lowpass(x: np.ndarray, rate: float, cutoff: float, order: int = 4) -> tuple[np.ndarray, int]:
    """Zero-lag low-pass along axis 0, segment by segment between NaN runs.

    Parameters
    ----------
    x, rate
        The samples and their rate, see the module docstring (Signals).
    cutoff : float
        -3 dB frequency of the complete zero-lag filter (Hz).
    order : int, optional
        Order of the complete filter (even, ≥ 2).

    Returns
    -------
    filtered : numpy.ndarray, shape like ``x``
        Filtered float copy; NaN samples stay NaN.
    skipped : int
        Samples left unfiltered because their valid segment was too short for the
        filter's padding.
    """
    sos = butter_sos(cutoff, rate, order)
    arr = np.array(x, float, copy=True)
    two_d = arr.ndim == 2
    a2 = arr if two_d else arr[:, None]
    valid = np.all(np.isfinite(a2), axis=1)
    padlen = 3 * (2 * len(sos) + 1)  # scipy's default for these sections
    skipped = 0
    for start, stop in nan_runs(~valid):  # runs of *valid* samples
        seg = a2[start:stop]
        if len(seg) > 6:
            a2[start:stop] = sosfiltfilt(sos, seg, axis=0, padlen=min(padlen, len(seg) - 1))
        else:
            skipped += len(seg)
    return (a2 if two_d else a2[:, 0]), skipped
