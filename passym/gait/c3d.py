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
from pathlib import Path
from typing import Any

import numpy as np

from ..core.errors import InputError
from .c3d_file import check_structure, first_param, unit_factor
from .force_plates import ezc3d_platforms, read_plates
from .recording import G0, C3DTrial, Event, ForcePlate, signed_distance_inside

__all__ = ["G0", "C3DTrial", "Event", "ForcePlate", "read_trial", "signed_distance_inside"]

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
    check_structure(p, blob)

    notes: list[str] = []
    try:
        c = ezc3d.c3d(p)
    except Exception as exc:
        raise InputError(p, "", f"cannot read C3D ({' '.join(str(exc).split())})") from None
    platforms: list[dict[str, Any]] = []
    if plates and "FORCE_PLATFORM" in c["parameters"]:
        try:
            used = int(first_param(c["parameters"], "FORCE_PLATFORM", "USED", 0) or 0)
        except (TypeError, ValueError):
            used = 0
        if used > 0:
            try:
                platforms = ezc3d_platforms(c)
            except Exception as exc:
                raise InputError(
                    p,
                    "FORCE_PLATFORM",
                    f"force-plate parameters unusable ({' '.join(str(exc).split())})",
                ) from None
    params = c["parameters"]
    header = c["header"]

    point_rate = float(header["points"]["frame_rate"] or first_param(params, "POINT", "RATE", 0.0))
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
    units = str(first_param(params, "POINT", "UNITS", "mm") or "mm").strip() or "mm"
    factor = unit_factor(units, "m", p, "POINT:UNITS")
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
        plate_list = read_plates(p, c, platforms, params, analog_units, factor, ratio)

    mass, mass_src = None, None
    for grp, key in _BODY_MASS_KEYS:
        v = first_param(params, grp, key)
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
    used = int(first_param(params, "EVENT", "USED", 0) or 0)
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
