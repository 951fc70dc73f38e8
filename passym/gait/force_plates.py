"""Force plates of a C3D file: ezc3d's platforms to lab-frame forces on the subject.

What ezc3d does and what is done here (vertical sign, ``FORCE_PLATFORM:ZERO`` baselines,
moment units) is described in :mod:`passym.gait.c3d`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .c3d_file import unit_factor
from .recording import ForcePlate


def ezc3d_platforms(c: Any) -> list[dict[str, Any]]:
    """ezc3d's force-platform output, as ``extract_forceplat_data=True`` gives it.

    The same C++ computation (``ezc3d.ForcePlatforms``), converted to arrays here in bulk:
    ezc3d's Python wrapper converts it frame by frame, which takes seconds per plate on a
    two-minute trial.

    Parameters
    ----------
    c : Any
        The ezc3d object.

    Returns
    -------
    list of dict
        Per platform: ``force``, ``moment``, ``center_of_pressure`` (``(3, n)``), ``corners``,
        ``origin``, ``cal_matrix`` and the units, as ezc3d names them.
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


def read_plates(
    path: str,
    c: Any,
    platforms: list[dict[str, Any]],
    params: Any,
    analog_units: list[str],
    pos_factor: float,
    ratio: int,
) -> list[ForcePlate]:
    """The plates of the file in the lab frame, as the force on the subject (N, N·m, m).

    Parameters
    ----------
    path : str
        The file, for messages.
    c : Any
        The ezc3d object.
    platforms : list of dict
        :func:`ezc3d_platforms` output.
    params : Any
        ezc3d's parameters.
    analog_units : list of str
        ``ANALOG:UNITS`` per channel.
    pos_factor : float
        Point unit to m.
    ratio : int
        Analog samples per point frame.

    Returns
    -------
    list of ForcePlate
        One per platform, baselines removed and vertical sign fixed.
    """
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
        f_unit = unit_factor(pl["unit_force"] or "N", "N", path, "FORCE_PLATFORM:UNITS")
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
    m_fac = [unit_factor(u or "N*mm", "N*m", path, "ANALOG:UNITS") for u in m_units]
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
