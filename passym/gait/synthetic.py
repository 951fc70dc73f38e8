"""Synthetic split-belt treadmill trials written as C3D, from a known truth.

``write_synthetic_trial(path, truth, rng)`` writes markers ``LHEE RHEE LTOE RTOE LASI RASI
LPSI RPSI LKNE RKNE`` (mm) and two TYPE-2 force plates, one under each belt, as analog
channels ``Fx1 Fy1 Fz1 Mx1 My1 Mz1 Fx2 ...`` (N, N·mm, in each plate's own frame, which
has z pointing down into the plate, so a loaded plate reads Fz < 0 like the Vicon files)
with ``FORCE_PLATFORM`` parameters (corners, origin, channels), ``PROCESSING:Bodymass``
and ``SUBJECTS:NAMES``. It returns a :class:`SyntheticTruth`: every event time on the
file's clock and every step's length, times and force peaks as generated.

Model (lab frame: +Z up; the subject faces ``walking_direction``; the pelvis centre stays
over the lab origin while the belts carry the feet backwards at the belt speed ``v``)
    * Steps alternate left, right, ...; the step time of side S is the time from the
      contralateral heel strike to S's heel strike. Stance of S lasts
      ``stance_fraction[S] * stride`` (stride = step_time left + right).
    * During stance the foot is flat on the belt and moves backwards at ``v``; in swing it
      moves forwards with a minimum-jerk profile to its next landing point. Step length of
      S (AP heel-to-heel distance at S's heel strike) is then ``a_S - a_C + v t_S`` with
      ``a`` the landing points relative to the pelvis, so ``L_left + L_right = v * stride``:
      the belt speed follows from the step lengths and times (give ``belt_speed=None``) or,
      if given, must agree with them within 1 %.
    * Vertical force ``P (sin(pi u) + b sin(3 pi u)) / max`` over stance (u = 0..1), ``b``
      set so the mid-stance valley is ``vertical_valley * P``: two humps, peak exactly ``P``.
      AP force on the subject ``-B sin(2 pi u)`` for u < 1/2 (braking, peak ``B`` at
      u = 1/4) and ``-Pp sin(2 pi u)`` for u > 1/2 (propulsion, peak ``Pp`` at u = 3/4).
      A small medial force ``0.04 P sin(pi u)``. The centre of pressure runs from the heel
      to the toe along the foot.
    * ``markers=False`` writes no markers and ``plates=False`` no analog channels or
      plates (marker-only and force-only trials).
    * ``step_variability`` > 0 draws each step's time, landing point, stance and peaks with
      that relative SD (``rng``); the returned truth holds the realised values.

All lengths m, times s, forces N, masses kg (inputs and the truth); the file is in mm.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.files import publish, temp_beside
from .contacts import SIDES
from .synthetic_truth import AXES, SyntheticTruth, TrialTruth

__all__ = ["MARKERS", "SyntheticTruth", "TrialTruth", "write_synthetic_trial"]

MARKERS = ("LHEE", "RHEE", "LTOE", "RTOE", "LASI", "RASI", "LPSI", "RPSI", "LKNE", "RKNE")

FOOT = 0.20  # m, heel marker to toe marker
HEEL_Z = 0.06  # m, heel marker height on the ground
TOE_Z = 0.035  # m, toe marker height on the ground
BELT_HALF_LENGTH = 0.85  # m (plate 1.7 m long)
BELT_WIDTH = 0.50  # m

#: One scheduled step: ``hs``/``to`` heel strike and toe-off (s), ``a`` landing point AP
#: relative to the pelvis (m), ``P``/``B``/``Pp`` vertical, braking, propulsive peaks (N).
_Step = dict[str, float]


def _minjerk(u: ArrayLike) -> NDArray[np.float64]:
    uc: NDArray[np.float64] = np.clip(u, 0.0, 1.0)
    return uc**3 * (10 - 15 * uc + 6 * uc**2)


def _valley_b(valley: float) -> float:
    """``b`` in sin(pi u) + b sin(3 pi u) giving the requested valley / peak ratio."""
    u = np.linspace(0, 1, 4001)

    def ratio(b: float) -> float:
        s = np.sin(np.pi * u) + b * np.sin(3 * np.pi * u)
        return float((1 - b) / s.max())

    lo, hi = 0.0, 1.0
    if valley >= ratio(0.0):
        return 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if ratio(mid) > valley:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _vertical_shape(b: float) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    u = np.linspace(0, 1, 20001)
    norm = (np.sin(np.pi * u) + b * np.sin(3 * np.pi * u)).max()
    return lambda x: (np.sin(np.pi * x) + b * np.sin(3 * np.pi * x)) / norm


def _schedule(
    tt: TrialTruth, rng: np.random.Generator, t0: float, t_end: float
) -> tuple[dict[str, list[_Step]], float]:
    """Per-side lists of steps (heel strike, toe-off, landing point, peaks) covering the file."""
    var = tt.step_variability
    v = tt.speed()
    stride = tt.stride_time()
    c = v * 0.5 * (tt.stance_fraction[0] + tt.stance_fraction[1]) * stride * 0.5
    half_diff = 0.5 * (tt.step_length[0] - v * tt.step_time[0])
    land = {"left": c + half_diff, "right": c - half_diff}

    def jitter(x: float) -> float:
        return x * (1.0 + var * rng.standard_normal()) if var > 0 else x

    steps: dict[str, list[_Step]] = {s: [] for s in SIDES}
    t = t0 + tt.first_heel_strike - 2 * stride
    side_idx = 0
    while t < t_end + 2 * stride:
        side = SIDES[side_idx % 2]
        i = SIDES.index(side)
        stance = jitter(tt.stance_fraction[i] * stride)
        steps[side].append(
            {
                "hs": t,
                "to": t + stance,
                "a": land[side]
                + (var * tt.step_length[i] * rng.standard_normal() if var > 0 else 0.0),
                "P": jitter(tt.peak_vertical[i]),
                "B": jitter(tt.peak_braking[i]),
                "Pp": jitter(tt.peak_propulsive[i]),
            }
        )
        side_idx += 1
        nxt = SIDES[side_idx % 2]
        t += jitter(tt.step_time[SIDES.index(nxt)])
    for side in SIDES:  # swing must stay positive
        seq = steps[side]
        for a, b in itertools.pairwise(seq):
            if a["to"] >= b["hs"] - 0.05:
                raise ValueError(
                    "stance too long for the stride: no swing left (reduce "
                    "stance_fraction or step_variability)"
                )
    return steps, v


def _foot_ap(
    seq: Sequence[_Step], t: NDArray[np.float64], v: float
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Heel AP (relative to the pelvis) and a stance mask at times ``t``."""
    ap = np.full(t.shape, np.nan)
    stance = np.zeros(t.shape, bool)
    for k, s in enumerate(seq):
        m = (t >= s["hs"]) & (t < s["to"])
        ap[m] = s["a"] - v * (t[m] - s["hs"])
        stance |= m
        if k + 1 < len(seq):
            nxt = seq[k + 1]
            m2 = (t >= s["to"]) & (t < nxt["hs"])
            start = s["a"] - v * (s["to"] - s["hs"])
            u = (t[m2] - s["to"]) / (nxt["hs"] - s["to"])
            ap[m2] = start + (nxt["a"] - start) * _minjerk(u)
    return ap, stance


def _foot_z(
    seq: Sequence[_Step], t: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Heel and toe marker heights (m)."""
    hz = np.full(t.shape, HEEL_Z)
    tz = np.full(t.shape, TOE_Z)
    for k, s in enumerate(seq):
        dur = s["to"] - s["hs"]
        ho = s["hs"] + 0.7 * dur  # heel-off
        m = (t >= ho) & (t < s["to"])
        hz[m] = HEEL_Z + 0.08 * _minjerk((t[m] - ho) / (s["to"] - ho))
        if k + 1 < len(seq):
            nxt = seq[k + 1]
            m2 = (t >= s["to"]) & (t < nxt["hs"])
            u = (t[m2] - s["to"]) / (nxt["hs"] - s["to"])
            hz[m2] = (
                (HEEL_Z + 0.08) * (1 - _minjerk(u))
                + HEEL_Z * _minjerk(u)
                + 0.10 * np.sin(np.pi * u)
            )
            tz[m2] = TOE_Z + 0.07 * np.sin(np.pi * u)
    return hz, tz


def write_synthetic_trial(
    path: str | os.PathLike[str], truth: TrialTruth, rng: np.random.Generator
) -> SyntheticTruth:
    """Write ``truth`` as a C3D file at ``path`` (atomically) and return the realised truth.

    Parameters
    ----------
    path : str or os.PathLike
        Destination C3D file (parent folders are created).
    truth : TrialTruth
        What to write (validated first).
    rng : numpy.random.Generator
        Source of the marker and force noise and the step variability.

    Returns
    -------
    SyntheticTruth
        Every event time and every step's values as generated.

    Raises
    ------
    ValueError
        If ``truth`` is invalid (see :meth:`TrialTruth.validate`) or leaves no swing.
    """
    import ezc3d

    truth.validate()
    rate, arate = truth.point_rate, truth.analog_rate
    ratio = int(round(arate / rate))
    n = int(round(truth.duration * rate))
    t0 = truth.first_frame / rate
    t_pts = t0 + np.arange(n) / rate
    t_an = t0 + np.arange(n * ratio) / arate
    t_end = t0 + n / rate
    sched, v = _schedule(truth, rng, t0, t_end)

    d = np.array([*AXES[truth.walking_direction], 0.0])
    up = np.array([0.0, 0.0, 1.0])
    left = np.cross(up, d)  # subject's left
    lat = {"left": 0.5 * truth.step_width, "right": -0.5 * truth.step_width}

    # ---- markers (m), lab frame
    pos: dict[str, NDArray[np.float64]] = {}
    for side in SIDES:
        ap, _ = _foot_ap(sched[side], t_pts, v)
        hz, tz = _foot_z(sched[side], t_pts)
        heel = ap[:, None] * d + lat[side] * left + hz[:, None] * up
        toe = (ap + FOOT)[:, None] * d + (lat[side] * 1.05) * left + tz[:, None] * up
        pos[side[0].upper() + "HEE"] = heel
        pos[side[0].upper() + "TOE"] = toe
    stride = truth.stride_time()
    bob = 0.95 + 0.012 * np.cos(4 * np.pi * (t_pts - t0) / stride)
    sway = 0.015 * np.sin(2 * np.pi * (t_pts - t0) / stride)
    centre = sway[:, None] * left + bob[:, None] * up
    for side, sgn in (("left", 1), ("right", -1)):
        tag = side[0].upper()
        pos[tag + "ASI"] = centre + 0.10 * d + sgn * 0.12 * left + 0.02 * up
        pos[tag + "PSI"] = centre - 0.07 * d + sgn * 0.05 * left + 0.03 * up
        heel = pos[tag + "HEE"]
        pos[tag + "KNE"] = 0.5 * (heel + centre) + sgn * 0.09 * left - 0.02 * up + 0.03 * d
    pts = np.ones((4, len(MARKERS), n))
    for j, name in enumerate(MARKERS):
        xyz = pos[name] + (
            truth.marker_noise * rng.standard_normal((n, 3)) if truth.marker_noise else 0.0
        )
        pts[:3, j, :] = (xyz * 1000.0).T

    # ---- plates: one per belt; plate j of plate_sides[j]
    origin_loc = np.array([0.0, 0.0, -0.040])  # surface centre from transducer, plate frame (m)
    analogs = np.zeros((12, len(t_an)))
    corners_all = np.zeros((3, 4, 2))
    b_shape = _vertical_shape(_valley_b(truth.vertical_valley))
    for j, side in enumerate(truth.plate_sides):
        lat_sign = 1.0 if side == "left" else -1.0
        lat_c = lat_sign * 0.5 * BELT_WIDTH
        ctr = lat_c * left
        hl, hw = BELT_HALF_LENGTH, 0.5 * BELT_WIDTH
        # lab-aligned rectangle; local x = +X, y = -Y, z = -Z (corner order per the C3D axes)
        ex, ey = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
        half_x = hl if abs(d[0]) else hw
        half_y = hw if abs(d[0]) else hl
        c0 = ctr + half_x * ex - half_y * ey
        c1 = ctr - half_x * ex - half_y * ey
        c2 = ctr - half_x * ex + half_y * ey
        c3 = ctr + half_x * ex + half_y * ey
        corners = np.stack([c0, c1, c2, c3])
        corners_all[:, :, j] = corners.T * 1000.0
        rot = np.stack(
            [np.array([1.0, 0, 0]), np.array([0, -1.0, 0]), np.array([0, 0, -1.0])], axis=1
        )
        force = np.zeros((len(t_an), 3))
        cop = np.tile(ctr, (len(t_an), 1))
        for s in sched[side]:
            m = (t_an >= s["hs"]) & (t_an <= s["to"])
            if not m.any():
                continue
            u = (t_an[m] - s["hs"]) / (s["to"] - s["hs"])
            fz = s["P"] * b_shape(u)
            fap = np.where(
                u < 0.5, -s["B"] * np.sin(2 * np.pi * u), -s["Pp"] * np.sin(2 * np.pi * u)
            )
            fml = -lat_sign * 0.04 * s["P"] * np.sin(np.pi * u)
            force[m] = fap[:, None] * d + fml[:, None] * left + fz[:, None] * up
            heel_ap = s["a"] - v * (t_an[m] - s["hs"])
            along = heel_ap + 0.02 + (FOOT - 0.02) * u
            cop[m] = along[:, None] * d + lat[side] * left
        f_loc = force @ rot  # rot columns are the local axes: local = R^T global
        r_loc = (cop - corners.mean(axis=0)) @ rot
        r_loc[:, 2] = 0.0
        m_c = np.cross(r_loc, f_loc)
        m_o = m_c - np.cross(f_loc, origin_loc)
        if truth.force_noise:
            f_loc = f_loc + truth.force_noise * rng.standard_normal(f_loc.shape)
            m_o = m_o + truth.force_noise * 0.01 * rng.standard_normal(m_o.shape)
        if truth.dead_plate == side:
            f_loc = np.zeros_like(f_loc)
            m_o = np.zeros_like(m_o)
        analogs[6 * j : 6 * j + 3] = f_loc.T
        analogs[6 * j + 3 : 6 * j + 6] = (m_o * 1000.0).T  # N*mm

    # ---- truth per step (steps whose events needed lie in the recording)
    hs = {s: np.array([x["hs"] for x in sched[s] if t0 <= x["hs"] < t_end]) for s in SIDES}
    to = {s: np.array([x["to"] for x in sched[s] if t0 <= x["to"] < t_end]) for s in SIDES}
    all_hs = sorted((x["hs"], s, k) for s in SIDES for k, x in enumerate(sched[s]))
    steps: list[dict[str, Any]] = []

    def inside(u: float | None) -> bool:
        """Whether a time lies inside the recording.

        Parameters
        ----------
        u : float or None
            Time on the file clock (s).

        Returns
        -------
        bool
            False for None, else ``t0 <= u < t_end``.
        """
        return u is not None and t0 <= u < t_end

    for idx, (t, side, k) in enumerate(all_hs):
        if not (t0 <= t < t_end) or idx == 0:
            continue
        other = "right" if side == "left" else "left"
        prev_t = all_hs[idx - 1][0]
        x = sched[side][k]
        nxt = sched[side][k + 1]["hs"] if k + 1 < len(sched[side]) else None
        ap_s = x["a"]
        ap_o, _ = _foot_ap(sched[other], np.array([t]), v)
        steps.append(
            {
                "side": side,
                "heel_strike": t,
                "toe_off": x["to"] if inside(x["to"]) else None,
                "length": float(ap_s - ap_o[0]),
                "time": float(t - prev_t) if inside(prev_t) else None,
                "stride_time": float(nxt - t) if nxt is not None and inside(nxt) else None,
                "stance_time": float(x["to"] - t) if inside(x["to"]) else None,
                "swing_time": (
                    float(nxt - x["to"])
                    if nxt is not None and inside(nxt) and inside(x["to"])
                    else None
                ),
                **{
                    k: (x[q] if inside(x["to"]) else None)
                    for k, q in (
                        ("peak_vertical", "P"),
                        ("peak_braking", "B"),
                        ("peak_propulsive", "Pp"),
                    )
                },
            }
        )

    # ---- write
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = list(MARKERS) if truth.markers else []
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c["data"]["points"] = pts if truth.markers else np.zeros((4, 0, n))
    c["parameters"]["ANALOG"]["RATE"]["value"] = [arate]
    if truth.plates:
        labels = [f"{q}{j + 1}" for j in range(2) for q in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
        c["parameters"]["ANALOG"]["LABELS"]["value"] = labels
        c["parameters"]["ANALOG"]["UNITS"]["value"] = ["N", "N", "N", "Nmm", "Nmm", "Nmm"] * 2
        c["data"]["analogs"] = analogs[None, :, :]
        _add_int(c, "FORCE_PLATFORM", "USED", [2])
        _add_int(c, "FORCE_PLATFORM", "TYPE", [2, 2])
        _add_int(c, "FORCE_PLATFORM", "ZERO", [1, 0])
        c.add_parameter("FORCE_PLATFORM", "CORNERS", corners_all)
        c.add_parameter("FORCE_PLATFORM", "ORIGIN", np.tile(origin_loc[:, None] * 1000.0, (1, 2)))
        _add_int(c, "FORCE_PLATFORM", "CHANNEL", np.arange(1, 13).reshape(2, 6).T)
    else:
        c["parameters"]["ANALOG"]["LABELS"]["value"] = []
        c["data"]["analogs"] = np.zeros((1, 0, n * ratio))
    if truth.body_mass is not None:
        c.add_parameter("PROCESSING", "Bodymass", np.array([float(truth.body_mass)]))
    c.add_parameter("SUBJECTS", "NAMES", [truth.subject])
    c["header"]["points"]["first_frame"] = int(truth.first_frame)
    p = Path(path)
    tmp = temp_beside(p, ".c3d")
    try:
        c.write(str(tmp))
        publish(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return SyntheticTruth(
        spec=truth,
        path=str(p),
        belt_speed=v,
        t0=t0,
        duration=n / rate,
        heel_strikes=hs,
        toe_offs=to,
        steps=steps,
    )


def _add_int(c: Any, group: str, name: str, values: ArrayLike) -> None:
    """An INT parameter (ezc3d's ``add_parameter`` stores Python ints as floats)."""
    c.add_parameter(group, name, np.asarray(values, float))
    c["parameters"][group][name]["type"] = 2
    c["parameters"][group][name]["value"] = np.asarray(values, int)
