"""Reading C3D motion-capture trials (markers, analog channels, force plates, events).

One array layout everywhere: **time on axis 0**. Markers are ``(n_frames, n_markers, 3)``
in metres (converted from the file's ``POINT:UNITS``), missing samples NaN; analog channels
are ``(n_samples, n_channels)`` in the file's own units after the file's ``ANALOG:OFFSET``,
``ANALOG:SCALE`` and ``ANALOG:GEN_SCALE`` (ezc3d applies ``(raw - offset) * scale *
gen_scale`` while reading); plate forces and moments are ``(n_samples, 3)`` in N and N·m in
the **lab frame**, as the ground reaction force *on the subject* (vertical component
positive while loaded).

Clock
    The file's clock, as the C3D ``EVENT:TIMES`` convention uses it: point frame ``i``
    (0-based index into the arrays) is at ``(first_frame + i) / point_rate`` with
    ``first_frame`` the 0-based first frame (the header's 1-based value minus one), and
    analog sample ``k`` at ``first_frame / point_rate + k / analog_rate``.

Force plates
    Forces and centre of pressure come from ezc3d's ``extract_forceplat_data=True``
    platform output (its C++ ``ForcePlatforms`` module, converted to arrays in bulk here
    because ezc3d's Python wrapper converts it frame by frame), which is right for TYPE 1-4
    plates: ezc3d rotates each plate's
    channels into the lab frame with the axes the C3D standard derives from
    ``FORCE_PLATFORM:CORNERS`` (x = c1 - c2, y = c1 - c4, z = x × y), applies
    ``CAL_MATRIX`` for TYPE 4 (file's first index = row; checked against the four real
    files: diagonal-dominant with small cross-talk), and moves moments from the transducer
    origin (``ORIGIN``) to the surface centre. Three things it does not do are done here:

    * the **vertical sign**: ezc3d only rotates, so a plate that stores the action force
      (on the plate) reads negative while loaded; such a plate is flipped as a whole
      vector and reported (``ForcePlate.flipped``);
    * ``FORCE_PLATFORM:ZERO`` baselines (1-based point-frame range): the mean over that
      range is subtracted from force and moment when the range is valid and the plate
      is unloaded there (``ForcePlate.zero_baseline``);
    * moment units: ezc3d adds ``force × origin`` in the point unit, which is only
      dimensionally right when the moment channels are in force × point units (N·mm for
      mm files). Otherwise moments and the centre of pressure are recomputed here.

A damaged or truncated file raises :class:`~passym.core.errors.InputError` naming the file.
The parameter section is walked here before ezc3d sees the file (ezc3d can crash on a file
cut inside its parameters) and the data section's length is checked against the frame
count afterwards (ezc3d silently returns fewer frames from a file cut inside its data).
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.errors import InputError
from ..core.units import ureg

G0 = 9.80665  # m/s^2, standard gravity (body-weight normalisation)

_BODY_MASS_KEYS = (
    ("PROCESSING", "Bodymass"),
    ("PROCESSING", "BodyMass"),
    ("PROCESSING", "BODYMASS"),
    ("SUBJECTS", "MASS"),
    ("SUBJECT", "MASS"),
    ("SUBJECTS", "WEIGHT"),
    ("SUBJECT", "WEIGHT"),
    ("SUBJECTS", "BODY_MASS"),
    ("SUBJECT", "BODY_MASS"),
)


@dataclass(frozen=True)
class Event:
    """One C3D ``EVENT`` entry, time on the file's clock (s).

    Attributes
    ----------
    label : str
        ``EVENT:LABELS`` entry, e.g. ``"Foot Strike"``.
    context : str
        ``EVENT:CONTEXTS`` entry, e.g. ``"Left"``.
    time : float
        Time on the file's clock (s), ``60 * minutes + seconds`` of ``EVENT:TIMES``.
    """

    label: str
    context: str
    time: float


@dataclass
class ForcePlate:
    """One force plate, lab frame, SI (N, N·m, m).

    Attributes
    ----------
    index : int
        1-based plate number as in the file (FP1, FP2, ...).
    type : int
        ``FORCE_PLATFORM:TYPE`` (1-4; 0 when the file gives none).
    corners : numpy.ndarray, shape (4, 3)
        Lab-frame corner positions (m) in the file's order.
    origin : numpy.ndarray, shape (3,)
        ``FORCE_PLATFORM:ORIGIN``, the offset between the transducer origin and the
        plate's surface centre, plate coordinates (m).
    channels : tuple of int
        1-based analog channels of the plate (``FORCE_PLATFORM:CHANNEL``).
    cal_matrix : numpy.ndarray, shape (6, 6) or None
        ``CAL_MATRIX`` for TYPE 4 plates, else None.
    force, moment : numpy.ndarray, shape (n_samples, 3)
        Ground reaction force on the subject (N) and moment about the plate's surface
        centre (N·m), lab frame, analog rate.
    cop : numpy.ndarray, shape (n_samples, 3)
        Centre of pressure (m), lab frame; meaningless while unloaded.
    flipped : bool
        Whether the whole force and moment were negated (the file stored the action force).
    zero_baseline : str or None
        Description of the ``FORCE_PLATFORM:ZERO`` baseline subtracted, or None.
    notes : list of str
        What was done to the plate's data and why.
    """

    index: int
    type: int
    corners: np.ndarray
    origin: np.ndarray
    channels: tuple[int, ...]
    cal_matrix: np.ndarray | None
    force: np.ndarray
    moment: np.ndarray
    cop: np.ndarray
    flipped: bool = False
    zero_baseline: str | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        """Plate name as in the file.

        Returns
        -------
        str
            ``"FP<index>"``.
        """
        return f"FP{self.index}"

    @property
    def centre(self) -> NDArray[np.float64]:
        """Mean of the four corners.

        Returns
        -------
        numpy.ndarray, shape (3,)
            Lab-frame position of the plate's surface centre (m).
        """
        centre: NDArray[np.float64] = self.corners.mean(axis=0)
        return centre

    def contains(self, xy: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Whether horizontal points ``(..., 2)`` lie over the plate (convex outline).

        Parameters
        ----------
        xy : numpy.ndarray, shape (..., 2)
            Lab-frame horizontal positions (m).
        margin : float, optional
            Grows the outline outwards by this distance (m) when > 0.

        Returns
        -------
        numpy.ndarray of bool, shape (...)
            True where a point lies over the (grown) plate outline.
        """
        return signed_distance_inside(self.corners[:, :2], np.asarray(xy, float)) >= -margin


def signed_distance_inside(poly: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """Signed distance (m) of points inside a convex polygon's edges: > 0 inside, < 0 outside.

    Uses the smallest distance to any edge line (exact inside; a lower bound outside).

    Parameters
    ----------
    poly : numpy.ndarray, shape (m, 2)
        Vertices of a convex polygon in order (m).
    xy : numpy.ndarray, shape (..., 2)
        Points (m).

    Returns
    -------
    numpy.ndarray, shape (...)
        Signed distance (m) of each point from the nearest edge line.
    """
    pts = np.asarray(xy, float)
    centre = poly.mean(axis=0)
    out = np.full(pts.shape[:-1], np.inf)
    for k in range(len(poly)):
        a, b = poly[k], poly[(k + 1) % len(poly)]
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / (np.hypot(*edge) or 1.0)
        if np.dot(centre - a, normal) < 0:
            normal = -normal
        out = np.minimum(out, (pts - a) @ normal)
    return out


@dataclass
class C3DTrial:
    """Everything passym reads from one C3D file (see the module docstring for layout).

    Attributes
    ----------
    path : str
        The file read.
    point_rate : float
        Marker frame rate (Hz).
    first_frame : int
        0-based first frame (the header's 1-based value minus one).
    marker_labels : list of str
        One label per marker (``POINT:LABELS``, ``LABELS2``, ...; ``POINT<i>`` when missing).
    markers : numpy.ndarray, shape (n_frames, n_markers, 3)
        Marker positions (m), lab frame, missing samples NaN.
    analog_rate : float
        Analog sampling rate (Hz).
    analog_labels : list of str
        One label per analog channel.
    analog_units : list of str
        One unit per analog channel (``""`` when the file gives none).
    analogs : numpy.ndarray, shape (n_samples, n_channels)
        Analog channels in the file's units, offsets and scales applied.
    plates : list of ForcePlate
        Force plates (empty when not read or not present).
    body_mass : float or None
        Body mass (kg) from the file's parameters, or None.
    body_mass_source : str or None
        Which parameter gave ``body_mass``, e.g. ``"file PROCESSING:Bodymass"``.
    subject : str
        First ``SUBJECTS:NAMES`` entry, or ``""``.
    events : list of Event
        ``EVENT`` entries sorted by time.
    point_units : str
        The file's ``POINT:UNITS`` (positions are converted to m).
    notes : list of str
        Warnings raised while reading.
    """

    path: str
    point_rate: float
    first_frame: int
    marker_labels: list[str]
    markers: np.ndarray
    analog_rate: float
    analog_labels: list[str]
    analog_units: list[str]
    analogs: np.ndarray
    plates: list[ForcePlate]
    body_mass: float | None
    body_mass_source: str | None
    subject: str
    events: list[Event]
    point_units: str
    notes: list[str] = field(default_factory=list)

    @property
    def t0(self) -> float:
        """Time of the first point frame on the file's clock (s): first_frame / rate.

        Returns
        -------
        float
            ``first_frame / point_rate`` (s).
        """
        return self.first_frame / self.point_rate

    @property
    def n_frames(self) -> int:
        """Number of point frames.

        Returns
        -------
        int
            ``markers.shape[0]``.
        """
        return int(self.markers.shape[0])

    @property
    def duration(self) -> float:
        """Recorded span (s): number of point frames / point rate.

        Returns
        -------
        float
            ``n_frames / point_rate`` (s).
        """
        return self.n_frames / self.point_rate

    def point_times(self) -> NDArray[np.float64]:
        """Time of every point frame on the file's clock.

        Returns
        -------
        numpy.ndarray, shape (n_frames,)
            ``t0 + i / point_rate`` (s).
        """
        return self.t0 + np.arange(self.n_frames) / self.point_rate

    def analog_times(self) -> NDArray[np.float64]:
        """Time of every analog sample on the file's clock.

        Returns
        -------
        numpy.ndarray, shape (n_samples,)
            ``t0 + k / analog_rate`` (s).
        """
        return self.t0 + np.arange(self.analogs.shape[0]) / self.analog_rate

    def marker(self, name: str) -> np.ndarray | None:
        """``(n_frames, 3)`` trajectory (m) of the first marker with this label, or None.

        Parameters
        ----------
        name : str
            Marker label as in the file.

        Returns
        -------
        numpy.ndarray, shape (n_frames, 3) or None
            A view into :attr:`markers` (m, NaN where missing), or None when no marker
            has this label.
        """
        try:
            return self.markers[:, self.marker_labels.index(name), :]
        except ValueError:
            return None


# --------------------------------------------------------------------------- structure check

_PROC_LITTLE = {84: "<", 85: "<", 86: ">"}  # Intel, DEC (VAX floats), MIPS


def _check_structure(path: str, blob: bytes) -> tuple[str, int]:
    """Walk the header and parameter section and check the data section's length.

    Returns (endianness, processor type). The frame count comes from the file itself
    (header first/last frame, or ``TRIAL:ACTUAL_*_FIELD`` for long files), because ezc3d
    rewrites both to the frames it managed to read.
    """
    size = len(blob)
    if size < 512:
        raise InputError(
            path,
            "",
            f"truncated or not a C3D file: {size} bytes, shorter than the 512-byte C3D header",
        )
    if blob[1] != 0x50:
        raise InputError(path, "", f"not a C3D file (header byte 2 is {blob[1]}, expected 80)")
    pblock = blob[0]
    if pblock < 2:
        raise InputError(path, "", f"damaged C3D header: parameter block number {pblock}")
    pstart = (pblock - 1) * 512
    if pstart + 4 > size:
        raise InputError(
            path, "", f"truncated C3D file: {size} bytes, parameter section starts at byte {pstart}"
        )
    nblocks, proc = blob[pstart + 2], blob[pstart + 3]
    if proc not in _PROC_LITTLE:
        raise InputError(path, "", f"damaged C3D parameter section: unknown processor type {proc}")
    end = _PROC_LITTLE[proc]
    pend = pstart + nblocks * 512
    if nblocks == 0 or pend > size:
        raise InputError(
            path, "", f"truncated C3D file: {size} bytes but the parameter section needs {pend}"
        )
    pos = pstart + 4
    seen = 0
    group_names: dict[int, str] = {}
    trial_fields: dict[str, tuple[int, ...]] = {}
    while pos + 2 <= pend:
        nchar = struct.unpack_from("b", blob, pos)[0]
        if nchar == 0:
            break
        n = abs(nchar)
        noff = pos + 2 + n
        if noff + 2 > pend:
            raise InputError(path, "", f"damaged C3D parameter section at byte {pos}")
        name = blob[pos + 2 : noff]
        if not all(32 <= c < 127 for c in name):
            raise InputError(
                path, "", f"damaged C3D parameter section at byte {pos} (unreadable parameter name)"
            )
        offset = struct.unpack_from(end + "h", blob, noff)[0]
        gid = struct.unpack_from("b", blob, pos + 1)[0]
        if gid > 0:  # a parameter: type, dims, data, description must fit before the next entry
            q = noff + 2
            if q + 2 > pend:
                raise InputError(path, "", f"damaged C3D parameter section at byte {pos}")
            ptype, ndim = struct.unpack_from("bB", blob, q)
            if ptype not in (-1, 1, 2, 4):
                raise InputError(
                    path, "", f"damaged C3D parameter {name.decode()!r}: unknown data type {ptype}"
                )
            dims = blob[q + 2 : q + 2 + ndim]
            nbytes = abs(ptype) * (math.prod(dims) if ndim else 1)
            if q + 2 + ndim + nbytes > pend:
                raise InputError(
                    path,
                    "",
                    f"truncated or damaged C3D parameter "
                    f"{name.decode()!r} (its data run past the section)",
                )
            pname = name.decode().upper()
            if (
                group_names.get(gid) == "TRIAL"
                and pname in ("ACTUAL_START_FIELD", "ACTUAL_END_FIELD")
                and ptype == 2
                and nbytes >= 4
            ):
                trial_fields[pname] = struct.unpack_from(end + "HH", blob, q + 2 + ndim)
        else:
            group_names[-gid] = name.decode().upper()
        seen += 1
        if offset == 0:
            break
        nxt = noff + offset
        if nxt <= pos or nxt > pend:
            raise InputError(
                path,
                "",
                f"damaged C3D parameter section at byte {pos} (next-entry offset {offset})",
            )
        pos = nxt
    if seen == 0:
        raise InputError(path, "", "damaged C3D file: empty parameter section")
    _check_data_length(path, blob, end, proc, trial_fields)
    return end, proc


def _check_data_length(
    path: str, blob: bytes, end: str, proc: int, trial_fields: dict[str, tuple[int, ...]]
) -> None:
    n_points, analog_per_frame, first, last = struct.unpack_from(end + "HHHH", blob, 2)
    data_start = struct.unpack_from(end + "H", blob, 16)[0]
    sign_byte = {84: 15, 85: 13, 86: 12}[proc]
    is_float = bool(blob[sign_byte] & 0x80)
    n_frames = last - first + 1 if last >= first else 0
    if "ACTUAL_START_FIELD" in trial_fields and "ACTUAL_END_FIELD" in trial_fields:
        a = trial_fields["ACTUAL_START_FIELD"]
        b = trial_fields["ACTUAL_END_FIELD"]
        t_frames = (b[0] + 65536 * b[1]) - (a[0] + 65536 * a[1]) + 1
        if t_frames > n_frames and (last == 65535 or n_frames <= 0 or t_frames > 65535):
            n_frames = t_frames
    if data_start < 2 or n_frames <= 0:
        return
    word = 4 if is_float else 2
    need = (data_start - 1) * 512 + n_frames * (n_points * 4 + analog_per_frame) * word
    if len(blob) < need:
        have = max(0, len(blob) - (data_start - 1) * 512) // max(
            1, (n_points * 4 + analog_per_frame) * word
        )
        raise InputError(
            path,
            "",
            f"truncated C3D file: {len(blob)} bytes hold {have} of its "
            f"{n_frames} frames ({need} bytes needed)",
        )


def _first(params: Any, group: str, name: str, default: Any = None) -> Any:
    try:
        value = params[group][name]["value"]
    except (KeyError, TypeError):
        return default
    if isinstance(value, (list, tuple)):
        return value[0] if value else default
    arr = np.asarray(value)
    return arr.ravel()[0] if arr.size else default


def _unit_factor(unit: str, target: str, path: str, fld: str) -> float:
    text = unit.strip().replace("Nmm", "N*mm").replace("Nm", "N*m")
    try:
        return float(ureg.Quantity(1.0, text).to(target).magnitude)
    except Exception:
        raise InputError(
            path, fld, f"unknown unit {unit!r} (expected something convertible to {target})"
        ) from None


# --------------------------------------------------------------------------- reader


def read_trial(path: str | os.PathLike[str], *, plates: bool = True) -> C3DTrial:
    """Read a C3D file into a :class:`C3DTrial` (markers m, forces N, lab frame, file clock).

    Parameters
    ----------
    path : str or os.PathLike
        The C3D file.
    plates : bool, optional
        Read the force plates (False skips them, and their parameter checks).

    Returns
    -------
    C3DTrial
        Markers, analogs, plates, events and subject data of the file.

    Raises
    ------
    InputError
        Missing, truncated or damaged file, or plate parameters ezc3d cannot use.
    """
    import ezc3d

    p = str(Path(path))
    try:
        blob = Path(p).read_bytes()
    except FileNotFoundError:
        raise InputError(p, "", "no such file") from None
    except OSError as exc:
        raise InputError(p, "", f"cannot read file ({exc.strerror})") from None
    _check_structure(p, blob)

    notes: list[str] = []
    try:
        c = ezc3d.c3d(p)
    except Exception as exc:
        raise InputError(p, "", f"cannot read C3D ({' '.join(str(exc).split())})") from None
    platforms: list[dict[str, Any]] = []
    if plates and "FORCE_PLATFORM" in c["parameters"]:
        try:
            used = int(_first(c["parameters"], "FORCE_PLATFORM", "USED", 0) or 0)
        except (TypeError, ValueError):
            used = 0
        if used > 0:
            try:
                platforms = _ezc3d_platforms(c)
            except Exception as exc:
                raise InputError(
                    p,
                    "FORCE_PLATFORM",
                    f"force-plate parameters unusable ({' '.join(str(exc).split())})",
                ) from None
    params = c["parameters"]
    header = c["header"]

    point_rate = float(header["points"]["frame_rate"] or _first(params, "POINT", "RATE", 0.0))
    if not point_rate > 0:
        raise InputError(p, "POINT:RATE", "point rate missing or zero")
    first_frame = int(header["points"]["first_frame"])
    pts = np.asarray(c["data"]["points"], float)
    n_frames = pts.shape[2]
    n_markers = pts.shape[1]
    analog = np.asarray(c["data"]["analogs"], float)
    n_ch = analog.shape[1]
    analog_rate = float(header["analogs"]["frame_rate"] or 0.0)
    ratio = int(round(analog_rate / point_rate)) if n_ch else 0

    if n_frames == 0:
        raise InputError(p, "", "C3D file holds no frames")

    # markers -> (n_frames, n_markers, 3) metres; residual < 0 (ezc3d: NaN) or exact zeros missing
    labels = [str(s).strip() for s in params["POINT"]["LABELS"]["value"]] if n_markers else []
    k = 2
    while len(labels) < n_markers and f"LABELS{k}" in params["POINT"]:
        labels += [str(s).strip() for s in params["POINT"][f"LABELS{k}"]["value"]]
        k += 1
    labels += [f"POINT{i + 1}" for i in range(len(labels), n_markers)]
    labels = labels[:n_markers]
    units = str(_first(params, "POINT", "UNITS", "mm") or "mm").strip() or "mm"
    factor = _unit_factor(units, "m", p, "POINT:UNITS")
    xyz = np.transpose(pts[:3], (2, 1, 0)) * factor
    zero = np.all(xyz == 0.0, axis=2)
    xyz[zero] = np.nan
    dup = sorted({n for n in labels if labels.count(n) > 1})
    if dup:
        notes.append(f"duplicate marker labels {', '.join(dup)}: the first of each is used")

    analog_labels = [str(s).strip() for s in params["ANALOG"]["LABELS"]["value"]] if n_ch else []
    analog_labels += [f"ANALOG{i + 1}" for i in range(len(analog_labels), n_ch)]
    au = params["ANALOG"].get("UNITS", {}).get("value", []) if n_ch else []
    analog_units = [str(s).strip() for s in au] + [""] * (n_ch - len(au))
    analogs = analog[0].T.copy() if n_ch else np.zeros((0, 0))

    plate_list: list[ForcePlate] = []
    if platforms:
        plate_list = _plates(p, c, platforms, params, analog_units, factor, ratio, notes)

    mass, mass_src = None, None
    for grp, key in _BODY_MASS_KEYS:
        v = _first(params, grp, key)
        try:
            v = float(v)
        except (TypeError, ValueError):
            continue
        if math.isfinite(v) and v > 0:
            mass, mass_src = v, f"file {grp}:{key}"
            break
    names = (
        params.get("SUBJECTS", {}).get("NAMES", {}).get("value", []) if "SUBJECTS" in params else []
    )
    subject = str(names[0]).strip() if names else ""

    events = _events(params)
    return C3DTrial(
        path=p,
        point_rate=point_rate,
        first_frame=first_frame,
        marker_labels=labels,
        markers=xyz,
        analog_rate=analog_rate,
        analog_labels=analog_labels,
        analog_units=analog_units,
        analogs=analogs,
        plates=plate_list,
        body_mass=mass,
        body_mass_source=mass_src,
        subject=subject,
        events=events,
        point_units=units,
        notes=notes,
    )


def _events(params: Any) -> list[Event]:
    if "EVENT" not in params:
        return []
    ev = params["EVENT"]
    used = int(_first(params, "EVENT", "USED", 0) or 0)
    if used <= 0 or "TIMES" not in ev:
        return []
    times = (
        np.asarray(ev["TIMES"]["value"], float).reshape(2, -1)
        if np.size(ev["TIMES"]["value"])
        else None
    )
    if times is None:
        return []
    labels = list(ev.get("LABELS", {}).get("value", []))
    contexts = list(ev.get("CONTEXTS", {}).get("value", []))
    out = []
    for i in range(min(used, times.shape[1])):
        t = 60.0 * times[0, i] + times[1, i]
        out.append(
            Event(
                label=str(labels[i]).strip() if i < len(labels) else "",
                context=str(contexts[i]).strip() if i < len(contexts) else "",
                time=float(t),
            )
        )
    return sorted(out, key=lambda e: e.time)


def _ezc3d_platforms(c: Any) -> list[dict[str, Any]]:
    """ezc3d's force-platform output, as ``extract_forceplat_data=True`` gives it.

    The same C++ computation (``ezc3d.ForcePlatforms``), converted to arrays here in bulk:
    ezc3d's Python wrapper converts it frame by frame, which takes seconds per plate on a
    two-minute trial.
    """
    from ezc3d import ezc3d as swig

    out = []
    for pf in swig.ForcePlatforms(c.c3d_swig).forcePlatforms():

        def _arr(vectors: Any) -> NDArray[np.float64]:
            return np.array([v.to_array()[:, 0] for v in vectors], float).reshape(-1, 3).T

        out.append(
            {
                "unit_force": pf.forceUnit(),
                "unit_moment": pf.momentUnit(),
                "unit_position": pf.positionUnit(),
                "cal_matrix": pf.calMatrix().to_array(),
                "corners": _arr(pf.corners()),
                "origin": pf.origin().to_array()[:, 0],
                "force": _arr(pf.forces()),
                "moment": _arr(pf.moments()),
                "center_of_pressure": _arr(pf.CoP()),
            }
        )
    return out


def _plates(
    path: str,
    c: Any,
    platforms: list[dict[str, Any]],
    params: Any,
    analog_units: list[str],
    pos_factor: float,
    ratio: int,
    notes: list[str],
) -> list[ForcePlate]:
    fp = params["FORCE_PLATFORM"]
    types = np.asarray(fp["TYPE"]["value"]).ravel()
    chan = np.asarray(fp["CHANNEL"]["value"])
    if chan.ndim == 1:
        chan = chan.reshape(-1, 1)
    zero = np.asarray(fp.get("ZERO", {}).get("value", [1, 0])).ravel()
    out: list[ForcePlate] = []
    for i, pl in enumerate(platforms):
        ptype = int(types[i]) if i < len(types) else 0
        channels = tuple(int(x) for x in chan[:, i]) if i < chan.shape[1] else ()
        f_unit = _unit_factor(pl["unit_force"] or "N", "N", path, "FORCE_PLATFORM:UNITS")
        force = np.asarray(pl["force"], float).T * f_unit
        moment_raw = np.asarray(pl["moment"], float).T
        cop = np.asarray(pl["center_of_pressure"], float).T * pos_factor
        corners = np.asarray(pl["corners"], float).T * pos_factor
        origin = np.asarray(pl["origin"], float) * pos_factor
        cal = np.asarray(pl["cal_matrix"], float) if ptype == 4 else None
        note: list[str] = []
        # moment units: ezc3d's transfer is right only for moment channels in force*position units
        m_units = [
            analog_units[ch - 1] if 0 < ch <= len(analog_units) else "" for ch in channels[3:6]
        ]
        expected = (pl["unit_force"] or "N") + (pl["unit_position"] or "mm")
        if (
            ptype in (2, 4)
            and m_units
            and all(
                u.replace(" ", "").replace("·", "").replace("*", "") in (expected, "")
                for u in m_units
            )
        ):
            moment = moment_raw * f_unit * pos_factor
        elif ptype in (2, 4) and len(channels) >= 6:
            moment, cop = _recompute(
                c, pl, ptype, channels, m_units, cal, pos_factor, f_unit, corners, origin, path
            )
            note.append(f"moments and COP recomputed (moment channels in {m_units[0]!r})")
        else:
            moment = moment_raw * f_unit * pos_factor
        plate = ForcePlate(
            index=i + 1,
            type=ptype,
            corners=corners,
            origin=origin,
            channels=channels,
            cal_matrix=cal,
            force=force,
            moment=moment,
            cop=cop,
            notes=note,
        )
        _zero_baseline(plate, zero, ratio)
        _orient(plate)
        out.append(plate)
    return out


def _recompute(
    c: Any,
    pl: dict[str, Any],
    ptype: int,
    channels: tuple[int, ...],
    m_units: list[str],
    cal: NDArray[np.float64] | None,
    pos_factor: float,
    f_unit: float,
    corners: NDArray[np.float64],
    origin: NDArray[np.float64],
    path: str,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Moments about the surface centre and COP from the raw channels, in SI."""
    a = np.asarray(c["data"]["analogs"], float)[0]
    raw = np.stack([a[ch - 1] for ch in channels[:6]], axis=1)
    if ptype == 4 and cal is not None:
        raw = raw @ cal.T
    f_loc = raw[:, :3] * f_unit
    m_fac = [_unit_factor(u or "N*mm", "N*m", path, "ANALOG:UNITS") for u in m_units]
    m_loc = raw[:, 3:6] * np.asarray(m_fac)
    m_loc = m_loc + np.cross(f_loc, origin)
    x = corners[0] - corners[1]
    y = corners[0] - corners[3]
    z = np.cross(x, y)
    y = np.cross(z, x)
    rot = np.stack([v / np.linalg.norm(v) for v in (x, y, z)], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        cop_loc = np.stack(
            [-m_loc[:, 1] / f_loc[:, 2], m_loc[:, 0] / f_loc[:, 2], np.zeros(len(f_loc))], axis=1
        )
    return m_loc @ rot.T, cop_loc @ rot.T + corners.mean(axis=0)


def _zero_baseline(plate: ForcePlate, zero: np.ndarray, ratio: int) -> None:
    if len(zero) < 2 or ratio <= 0:
        return
    start, stop = int(zero[0]), int(zero[1])
    if start < 1 or stop < start:
        return
    a, b = (start - 1) * ratio, stop * ratio
    if b > len(plate.force):
        plate.notes.append(f"FORCE_PLATFORM:ZERO {start}..{stop} beyond the data; not applied")
        return
    seg = plate.force[a:b]
    if (
        np.nanmax(np.abs(seg[:, 2])) > 50.0
        and np.nanmax(np.abs(seg[:, 2] - np.nanmedian(seg[:, 2]))) > 20.0
    ):
        plate.notes.append(f"FORCE_PLATFORM:ZERO frames {start}..{stop} are loaded; not applied")
        return
    f0 = np.nanmean(seg, axis=0)
    m0 = np.nanmean(plate.moment[a:b], axis=0)
    plate.force = plate.force - f0
    plate.moment = plate.moment - m0
    plate.zero_baseline = (
        f"FORCE_PLATFORM:ZERO frames {start}..{stop}: subtracted "
        f"({f0[0]:.1f}, {f0[1]:.1f}, {f0[2]:.1f}) N"
    )


def _orient(plate: ForcePlate) -> None:
    """Make the vertical force positive while loaded (ground reaction on the subject)."""
    fz = plate.force[:, 2]
    if fz.size == 0 or not np.isfinite(fz).any():
        return
    hi, lo = np.nanpercentile(fz, 99.5), np.nanpercentile(fz, 0.5)
    if -lo > 2.0 * max(hi, 0.0) and -lo > 50.0:
        plate.force = -plate.force
        plate.moment = -plate.moment
        plate.flipped = True
        plate.notes.append(
            "vertical force negative while loaded (action force stored): "
            "sign flipped to the reaction on the subject"
        )
