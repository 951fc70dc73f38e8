"""One walking trial: events, per-step parameters, per-side summaries and symmetry.

Definitions (all stated again in every result under ``definitions``)
    * A **step** of side S starts at S's heel strike. Its **step time** is the time from
      the contralateral heel strike before it; its **step length** is the anterior-posterior
      (AP) distance from the contralateral heel to S's heel at S's heel strike, along the
      walking direction. This is the definition on a treadmill (AP heel-to-heel distance at
      heel strike, the belt axis being the AP axis) and overground (AP distance between the
      heels at heel strike) alike; the result says which environment was found.
    * **Stride time**: S's heel strike to its next heel strike. **Stance time**: heel strike
      to S's next toe-off. **Swing time**: that toe-off to S's next heel strike.
    * **Forces** are the ground reaction on the subject, low-passed, with any steady
      unloaded offset removed (flagged), from contacts that hold one foot
      only and start and end on the plate (clean). **Peak vertical**: maximum vertical
      force over stance. With ``F_ap`` the horizontal force along the walking direction
      (positive forwards), **peak braking** is the maximum of ``-F_ap`` over the first half
      of stance and **peak propulsive** (push-off) the maximum of ``+F_ap`` over the second
      half; both are reported as positive magnitudes. ``*_bw`` values are divided by body
      weight ``m g`` (g = 9.80665 m/s²).
    * Per-side **summaries** are means, sample SDs (n - 1) and counts of the steps whose
      heel strike lies in the window (and whose other events needed lie in it too).
    * **Symmetry** metrics use the per-side means L and R (see :data:`SYMMETRY_DEFINITIONS`).

Times are on the file's clock (first frame at ``first_frame / point_rate``); windows are
given in elapsed time from the first frame: ``"last 30 s"``, ``"first 10 s"``,
``"5 s..20 s"`` or ``"all"``.
"""

from __future__ import annotations

import math
import os
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result
from ..core.symmetry import asymmetry
from ..core.units import to_si
from .c3d import G0, C3DTrial, ForcePlate, read_trial
from .events import (
    KINDS,
    SIDES,
    Contact,
    EventSet,
    assign_sides,
    axis_name,
    combine,
    detect_contacts,
    disagreement_summary,
    pelvis_centre,
    plate_status,
    sample_at,
    walking_direction,
    zeni_events,
)
from .markers import MarkerMap, fill_gaps, load_marker_map, lowpass

if TYPE_CHECKING:
    import pandas as pd

#: ``flag(code, message)``: records a warning in the report's ``flags``.
_Flag = Callable[[str, str], None]
#: Side -> ``{"heel": ..., "toe": ...}`` trajectories ``(n_frames, 3)`` (m), those present.
_Feet = dict[str, dict[str, np.ndarray]]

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

DEFINITIONS: dict[str, str] = {
    "step_length": "AP distance (along the walking direction) from the contralateral heel to "
    "this side's heel at this side's heel strike",
    "step_time": "contralateral heel strike to this side's heel strike",
    "stride_time": "heel strike to the same side's next heel strike",
    "stance_time": "heel strike to the same side's next toe-off",
    "swing_time": "toe-off to the same side's next heel strike",
    "peak_vertical": "maximum vertical ground reaction force over stance (on the subject)",
    "peak_braking": "maximum of -F_ap over the first half of stance, positive magnitude "
    "(F_ap: horizontal GRF on the subject along the walking direction)",
    "peak_propulsive": "maximum of +F_ap over the second half of stance (push-off), positive",
    "*_bw": "force / (body mass x 9.80665 m/s^2)",
}

UNITS = {
    "time": "s",
    "length": "m",
    "force": "N",
    "force_normalised": "BW (body weights)",
    "mass": "kg",
    "speed": "m/s",
    "symmetry": "% except symmetry_ratio (dimensionless)",
}


@dataclass(frozen=True, repr=False)
class TrialAnalysis(Result):
    """The JSON-ready report plus the series the figure needs.

    Attributes
    ----------
    report : dict of str to object
        JSON-ready result (plain floats, lists and dicts; non-finite values as None):
        events, steps, per-side summaries, symmetry, definitions, settings and flags.
    series : dict of str to object
        NumPy series for the trial figure: point and analog times (s), low-passed plate
        forces (N), heel and pelvis AP positions (m), the walking direction, events,
        steps, the window (s) and the summary.
    """

    report: dict[str, Any]
    series: dict[str, Any] = field(default_factory=dict)

    @override
    def to_dict(self) -> dict[str, Any]:
        return self.report

    @override
    def summary(self) -> dict[str, Any]:
        return {
            "file": self.report["file"],
            "environment": self.report["environment"],
            "steps": len(self.report["steps"]),
            "flags": len(self.report["flags"]),
        }

    def to_frame(self) -> pd.DataFrame:
        """The steps in the window, one row per step (``report["steps"]``).

        Returns
        -------
        pandas.DataFrame
            Columns ``side, heel_strike, length, time, ...`` (s, m, N; NaN where missing).
        """
        import pandas as pd

        return pd.DataFrame(self.report["steps"])


# --------------------------------------------------------------------------- windows


def parse_window(
    text: str | None,
    duration: float,
    *,
    source: str = "--window",
    allow_short: bool = False,
    file: str = "",
) -> tuple[float, float, str | None]:
    """Elapsed-time window ``(start, end)`` in s from the first frame, and a flag message.

    A window longer than the file is an :class:`InputError` unless ``allow_short``, when it
    is clipped to the file and the flag message says so.

    Parameters
    ----------
    text : str or None
        ``"last 30 s"``, ``"first 10 s"``, ``"5 s..20 s"`` or ``"all"``; None, ``""``,
        ``"all"`` and ``"whole"`` mean the whole file. Times carry units.
    duration : float
        Recorded span of the file (s).
    source : str, optional
        Names the input in error messages (e.g. the CLI option).
    allow_short : bool, optional
        Clip a window longer than the file instead of raising.
    file : str, optional
        File name for the messages.

    Returns
    -------
    start, end : float
        Window in elapsed time from the first frame (s), within ``[0, duration]``.
    message : str or None
        Flag message when the window was clipped, else None.

    Raises
    ------
    InputError
        If the window cannot be read, is empty or negative, or (without
        ``allow_short``) is longer than the file.
    """
    if text is None or text.strip().lower() in ("", "all", "whole"):
        return 0.0, duration, None
    s = text.strip()
    m = re.fullmatch(r"(?i)(last|first)\s+(.+)", s)
    if m:
        length = to_si(m.group(2), "time", source=source, field="")
        if not length > 0:
            raise InputError(source, "", f"window length must be positive, got {s!r}")
        start, end = (
            (duration - length, duration) if m.group(1).lower() == "last" else (0.0, length)
        )
        need = length
    elif ".." in s:
        a, b = s.split("..", 1)
        start = to_si(a, "time", source=source, field="")
        end = to_si(b, "time", source=source, field="")
        if not end > start or start < 0:
            raise InputError(source, "", f"window {s!r} must be START..END with 0 <= START < END")
        need = end
    else:
        raise InputError(
            source,
            "",
            f'cannot read window {s!r} (expected "last 30 s", "first 10 s", "5 s..20 s" or "all")',
        )
    tol = 1e-6
    if need > duration + tol:
        msg = (
            f"window {s!r} needs {need:g} s of data but {file or 'the file'} holds {duration:.3f} s"
        )
        if not allow_short:
            raise InputError(source, "", msg)
        return max(0.0, start), min(duration, end), msg + "; clipped to the file"
    return max(0.0, start), min(duration, end), None


# --------------------------------------------------------------------------- symmetry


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


# --------------------------------------------------------------------------- analysis


def analyse_trial(
    path: str | os.PathLike[str],
    *,
    window: str | None = None,
    markers: MarkerMap | str | os.PathLike[str] | None = None,
    body_mass: float | None = None,
    allow_short_window: bool = False,
    trial: C3DTrial | None = None,
) -> TrialAnalysis:
    """Analyse one C3D walking trial (see the module docstring for every definition).

    Parameters
    ----------
    path : str or os.PathLike
        The C3D file.
    window : str or None, optional
        Elapsed-time window, e.g. ``"last 30 s"``; ``None`` = whole file.
    markers : MarkerMap or str or os.PathLike or None, optional
        A :class:`MarkerMap`, a TOML path, or ``None`` for the defaults.
    body_mass : float or None, optional
        Body mass (kg); overrides the file's subject mass (a disagreement > 5 % is flagged).
    allow_short_window : bool, optional
        Clip a window longer than the file (flagged) instead of raising.
    trial : C3DTrial or None, optional
        An already-read trial (skips reading ``path``).

    Returns
    -------
    TrialAnalysis
        The JSON-ready report and the series for the figure.

    Raises
    ------
    InputError
        If the file cannot be read, the window is invalid, the lab vertical is not +Z,
        no gait event can be detected, or a plate's side cannot be told.
    """
    mm = markers if isinstance(markers, MarkerMap) else load_marker_map(markers)
    st = mm.settings
    tr = trial if trial is not None else read_trial(path)
    flags: list[dict[str, str]] = []

    def flag(code: str, message: str) -> None:
        """Record a warning in the report's ``flags``.

        Parameters
        ----------
        code : str
            Machine-readable flag code, e.g. ``"long_gap"``.
        message : str
            One-line explanation.
        """
        flags.append({"code": code, "message": message})

    for note in tr.notes:
        flag("file_note", note)
    w0, w1, wmsg = parse_window(window, tr.duration, allow_short=allow_short_window, file=tr.path)
    if wmsg:
        flag("short_window", wmsg)
    ws, we = tr.t0 + w0, tr.t0 + w1

    # ---- markers
    t_pts = tr.point_times()
    roles = mm.resolve(tr.marker_labels)
    proc: dict[str, np.ndarray] = {}
    rawfill: dict[str, np.ndarray] = {}
    gap_report: dict[str, Any] = {}
    used_roles = ("LHEE", "RHEE", "LTOE", "RTOE", "LASI", "RASI", "LPSI", "RPSI", "SACR")
    for role in used_roles:
        if role not in roles:
            continue
        raw = tr.marker(roles[role])
        if raw is None or not np.isfinite(raw).any():
            continue
        filled, gaps = fill_gaps(raw, tr.point_rate, st.max_gap)
        smooth, _ = lowpass(filled, tr.point_rate, st.marker_cutoff, st.filter_order)
        proc[role] = smooth
        rawfill[role] = filled
        inwin = [
            g for g in gaps if t_pts[min(g.stop, len(t_pts)) - 1] >= ws and t_pts[g.start] <= we
        ]
        unfilled = [g for g in inwin if not g.filled]
        gap_report[roles[role]] = {
            "role": role,
            "filled": sum(g.filled for g in inwin),
            "unfilled": len(unfilled),
            "missing_s": round(sum(g.length for g in unfilled) / tr.point_rate, 4),
        }
        interior = [g for g in unfilled if not g.edge]
        if interior:
            flag(
                "long_gap",
                f"{roles[role]} ({role}): {len(interior)} gap(s) longer than "
                f"{st.max_gap:g} s left unfilled ({sum(g.length for g in interior) / tr.point_rate:.2f} s)",
            )
    feet = {
        side: {
            k: proc[f"{side[0].upper()}{r}"]
            for k, r in (("heel", "HEE"), ("toe", "TOE"))
            if f"{side[0].upper()}{r}" in proc
        }
        for side in SIDES
    }
    if not tr.marker_labels:
        flag(
            "no_markers",
            "the file has no markers: no step lengths, no marker events, plates "
            "must be mapped to sides",
        )
    for side in SIDES:
        for part, role in (("heel", "HEE"), ("toe", "TOE")):
            if part not in feet[side] and tr.marker_labels:
                flag(
                    "missing_marker",
                    f"no {side} {part} marker ({side[0].upper()}{role} or an "
                    "alias) in the file: "
                    + (
                        "step lengths unavailable"
                        if part == "heel"
                        else "marker toe-offs unavailable"
                    ),
                )
    pelvis, pelvis_how = pelvis_centre(proc)
    if pelvis is not None:
        heels = [feet[s_]["heel"] for s_ in SIDES if "heel" in feet[s_]]
        if heels:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                rise = np.nanmedian(pelvis - np.nanmean(heels, axis=0), axis=0)
            if np.isfinite(rise).all() and not (
                rise[2] > 0.4 and rise[2] >= np.abs(rise[:2]).max()
            ):
                raise InputError(
                    tr.path,
                    "POINT",
                    "the pelvis is not above the heels along +Z "
                    f"(pelvis - heel = {rise[0]:.2f}, {rise[1]:.2f}, {rise[2]:.2f} m): "
                    "passym needs the lab vertical to be +Z",
                )
    if pelvis is None and tr.marker_labels:
        flag(
            "missing_marker",
            "no pelvis markers (LASI/RASI/LPSI/RPSI or SACR): marker-based events unavailable",
        )

    # ---- plates
    t_an = tr.analog_times()
    plates_out = []
    contacts: list[Contact] = []
    plate_forces: dict[int, np.ndarray] = {}
    for pl in tr.plates:
        status, why = plate_status(pl.force, st.contact_on)
        info: dict[str, Any] = {
            "plate": pl.index,
            "type": pl.type,
            "status": status,
            "flipped": pl.flipped,
            "zero_baseline": pl.zero_baseline,
            "notes": list(pl.notes),
        }
        plates_out.append(info)
        if status == "dead":
            flag("dead_plate", f"{pl.name}: {why}; plate ignored")
            continue
        f_s, _ = lowpass(pl.force, tr.analog_rate, st.force_cutoff, st.filter_order)
        if pl.zero_baseline is None:
            base = _unloaded_baseline(f_s[:, 2] if len(f_s) else f_s, f_s, st.contact_on)
            if base is not None:
                f_s = f_s - base
                info["baseline_removed"] = [round(float(b), 2) for b in base]
                flag(
                    "plate_baseline",
                    f"{pl.name}: unloaded force was ({base[0]:.1f}, "
                    f"{base[1]:.1f}, {base[2]:.1f}) N, not 0, and no FORCE_PLATFORM:ZERO range "
                    "applies: subtracted (median of the lowest 20 % of vertical-force samples)",
                )
        plate_forces[pl.index] = f_s
        info["peak_vertical"] = round(float(np.nanmax(f_s[:, 2])), 2)
        if status == "unloaded":
            info["notes"].append(why)
            continue
        cs = detect_contacts(
            f_s[:, 2],
            t_an,
            on=st.contact_on,
            off=st.contact_off,
            min_contact=st.min_contact,
            min_swing=st.min_swing,
            plate=pl.index,
        )
        mapped = mm.plate_sides.get(pl.index)
        assign_sides(cs, pl, t_an, t_pts, feet, mapped)
        for c in cs:
            _clean_ends(c, pl, feet, t_pts)
        contacts += cs
        if cs and mapped is None and all(c.side is None for c in cs) and not any(feet.values()):
            raise InputError(
                tr.path,
                f"FORCE_PLATFORM {pl.name}",
                "cannot tell which foot is on "
                "this plate without heel/toe markers: map it in [plates] of --markers "
                '(e.g. 1 = "left")',
            )
        by = {s: sum(c.side == s for c in cs) for s in SIDES}
        by["unassigned"] = sum(c.side is None for c in cs)
        plate_side = max(SIDES, key=lambda s: by[s]) if (by["left"] or by["right"]) else None
        methods = sorted({c.side_method for c in cs if c.side})
        info.update(
            {
                "side": plate_side,
                "method": ", ".join(methods) or "unassigned",
                "contacts": len(cs),
                "contacts_by_side": by,
            }
        )
        if by["unassigned"]:
            flag(
                "unassigned_contact",
                f"{pl.name}: {by['unassigned']} contact(s) could not be "
                "given to a foot (map the plate in [plates] of --markers)",
            )
    if not tr.plates:
        flag("no_plates", "no force plates: events from markers only, no forces")
    elif not contacts:
        flag("no_contacts", "no usable force-plate contacts")

    # ---- walking direction and environment
    d, d_how = walking_direction(
        proc,
        pelvis,
        [(plate_forces[c], [x for x in contacts if x.plate == c]) for c in plate_forces],
    )
    if d is None:
        if not contacts and pelvis is None:
            raise InputError(
                tr.path,
                "",
                "no force-plate contacts and no pelvis markers: cannot detect any gait event",
            )
        d = np.array([1.0, 0.0])
        d_how = "unknown: assumed +X"
        flag(
            "direction_unknown",
            "walking direction unknown (no pelvis markers, no plate "
            "contacts): +X assumed; AP forces and step lengths may have the wrong sign",
        )
    env, env_how = _environment(st.environment, pelvis, feet, d, t_pts)

    # ---- events
    marker_ev: dict[str, dict[str, np.ndarray]] = {}
    if pelvis is not None:
        pelvis_raw, _ = pelvis_centre(rawfill)
        for side in SIDES:
            tag = side[0].upper()
            marker_ev[side] = zeni_events(
                feet[side].get("heel"),
                feet[side].get("toe"),
                pelvis,
                d,
                t_pts,
                raw={
                    "heel": rawfill.get(tag + "HEE"),
                    "toe": rawfill.get(tag + "TOE"),
                    "pelvis": pelvis_raw,
                },
            )

    def visible(side: str, kind: str, t: float) -> bool:
        """Whether the markers the marker detector needs are visible around ``t``.

        Parameters
        ----------
        side : str
            ``"left"`` or ``"right"``.
        kind : str
            ``"heel_strike"`` (needs the heel) or ``"toe_off"`` (needs the toe).
        t : float
            Event time on the file clock (s).

        Returns
        -------
        bool
            True when that marker and the pelvis are finite throughout
            ``t ± event_tolerance`` and that span lies within the recording.
        """
        part = "heel" if kind == "heel_strike" else "toe"
        traj = feet[side].get(part)
        if traj is None or pelvis is None:
            return False
        lo, hi = t - st.event_tolerance, t + st.event_tolerance
        if lo < t_pts[0] or hi > t_pts[-1]:  # too near the ends for the marker detector
            return False
        sel = (t_pts >= lo) & (t_pts <= hi)
        return bool(
            sel.any() and np.isfinite(traj[sel, 0]).all() and np.isfinite(pelvis[sel, 0]).all()
        )

    if not contacts and not any(len(v) for s in marker_ev.values() for v in s.values()):
        flag("no_events", "no gait events found")
    _long_contacts(contacts, marker_ev)
    ev = combine(contacts, marker_ev, visible, st.event_tolerance)
    for r in ev.rejected:
        flag(
            "force_event_rejected",
            f"{r['side']} {r['kind'].replace('_', ' ')} at "
            f"{r['time']:.3f} s on FP{r['plate']}: {r['reason']}",
        )
    _mark_shared(contacts, ev, tr, feet, t_pts)

    # ---- steps
    mass, mass_src = _body_mass(tr, body_mass, flag)
    heels_raw = {side: rawfill.get(f"{side[0].upper()}HEE") for side in SIDES}
    steps = _steps(ev, contacts, plate_forces, heels_raw, d, t_pts, ws, we, mass, flag)
    if not steps:
        flag("no_steps", "no steps with a heel strike in the window")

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
            flag(
                "one_sided",
                f"only the {side} side has {', '.join(ps)}: no symmetry for "
                f"{'it' if len(ps) == 1 else 'them'}",
            )
    _check_alternation(ev, ws, we, flag)

    events_win = {
        s: {k: [t for t in ev.times[s][k] if ws - 1e-9 <= t <= we + 1e-9] for k in KINDS}
        for s in SIDES
    }
    sources_win = {
        s: {
            k: [
                src
                for t, src in zip(ev.times[s][k], ev.sources[s][k], strict=True)
                if ws - 1e-9 <= t <= we + 1e-9
            ]
            for k in KINDS
        }
        for s in SIDES
    }
    speed = _speed(env, pelvis, feet, d, t_pts, ev, ws, we)
    report = {
        "file": tr.path,
        "subject": tr.subject,
        "environment": env,
        "environment_basis": env_how,
        "step_length_definition": (
            "treadmill: AP heel-to-heel distance at heel strike along the belt axis"
            if env == "treadmill"
            else "overground: AP distance between the heels at heel strike along "
            "the walking direction"
        ),
        "clock": {
            "t0": tr.t0,
            "first_frame": tr.first_frame,
            "point_rate": tr.point_rate,
            "analog_rate": tr.analog_rate,
            "duration": tr.duration,
            "note": "times on the file's clock: first frame at first_frame / point_rate",
        },
        "window": {
            "request": window or "all",
            "start": ws,
            "end": we,
            "elapsed_start": w0,
            "elapsed_end": w1,
        },
        "units": UNITS,
        "body_mass": {"value": mass, "source": mass_src},
        "axes": {
            "vertical": "+Z",
            "walking_direction": axis_name(d),
            "walking_direction_vector": [float(d[0]), float(d[1]), 0.0],
            "walking_direction_basis": d_how,
            "ap_force_sign": "F_ap > 0 pushes the subject forwards (propulsive), < 0 brakes",
        },
        "speed": speed,
        "plates": plates_out,
        "markers": {"map": mm.source, "roles": roles, "pelvis": pelvis_how, "gaps": gap_report},
        "events": events_win,
        "sources": {
            "detectors": ev.detectors,
            "force": f"vertical force hysteresis per plate (on {st.contact_on:g} N, "
            f"off {st.contact_off:g} N)",
            "markers": "Zeni et al. 2008: heel max / toe min AP relative to the pelvis centre",
            "left": sources_win["left"],
            "right": sources_win["right"],
            "disagreement": ev.disagreement,
            "disagreement_summary": disagreement_summary(ev),
            "marker_offsets": ev.marker_offsets,
            "rejected_force_events": ev.rejected,
            "file_events": _file_events(tr, ev),
        },
        "steps": steps,
        "summary": summary,
        "symmetry": symmetry,
        "symmetry_definitions": SYMMETRY_DEFINITIONS,
        "definitions": DEFINITIONS,
        "settings": st.to_dict(),
        "flags": flags,
    }
    series = {
        "t_pts": t_pts,
        "t_analog": t_an,
        "plate_forces": plate_forces,
        "plate_sides": {p["plate"]: p.get("side") for p in plates_out},
        "direction": d,
        "heel_ap": {s: (feet[s]["heel"][:, :2] @ d) if "heel" in feet[s] else None for s in SIDES},
        "pelvis_ap": pelvis[:, :2] @ d if pelvis is not None else None,
        "events": ev.times,
        "steps": steps,
        "window": (ws, we),
        "summary": summary,
    }
    return TrialAnalysis(report=_clean_json(report), series=series)


# --------------------------------------------------------------------------- pieces


def _clean_ends(c: Contact, plate: ForcePlate, feet: _Feet, t_pts: np.ndarray) -> None:
    if c.side is None:
        return
    foot = feet.get(c.side, {})
    for attr, part, t in (("clean_on", "heel", c.heel_strike), ("clean_off", "toe", c.toe_off)):
        traj = foot.get(part)
        if t is None or traj is None:
            continue
        p = sample_at(traj, t_pts, [t])[0]
        if np.all(np.isfinite(p[:2])) and not plate.contains(p[None, :2], margin=0.03)[0]:
            setattr(c, attr, False)


def _unloaded_baseline(fz: np.ndarray, force: np.ndarray, on: float) -> np.ndarray | None:
    """Offset of an unloaded plate: median force over the lowest 20 % of vertical samples.

    Used only when those samples are steady (IQR of Fz under 10 N), clearly below the
    contact threshold, and the offset exceeds 5 N; else None (nothing subtracted).
    """
    ok = np.isfinite(fz)
    if ok.sum() < 50:
        return None
    cut = np.percentile(fz[ok], 20)
    low = ok & (fz <= cut)
    q1, q3 = np.percentile(fz[low], [25, 75])
    base: np.ndarray = np.median(force[low], axis=0)
    if q3 - q1 > 10.0 or base[2] > 0.5 * on or abs(base[2]) <= 5.0:
        return None
    return base


def _long_contacts(contacts: list[Contact], marker_ev: dict[str, dict[str, np.ndarray]]) -> None:
    """Without marker toe-offs, a contact much longer than its side's median holds two feet."""
    for side in SIDES:
        if len(marker_ev.get(side, {}).get("toe_off", [])):
            continue
        cs = [c for c in contacts if c.side == side and c.complete]
        if len(cs) < 3:
            continue
        dur = np.array(
            [
                c.toe_off - c.heel_strike
                for c in cs
                if c.toe_off is not None and c.heel_strike is not None
            ]
        )
        med = float(np.median(dur))
        for c, x in zip(cs, dur, strict=True):
            if x > 1.4 * med:
                c.clean_off = False
                c.notes.append(
                    f"contact lasts {x:.3f} s, over 1.4 x the median {med:.3f} s: "
                    "probably a second foot on the plate"
                )


def _mark_shared(
    contacts: list[Contact], ev: EventSet, tr: C3DTrial, feet: _Feet, t_pts: np.ndarray
) -> None:
    """A contact is shared when the other foot strikes or leaves while over that plate."""
    plates = {p.index: p for p in tr.plates}
    for c in contacts:
        if c.side is None or c.heel_strike is None or c.toe_off is None:
            continue
        other = "right" if c.side == "left" else "left"
        for kind, part in (("heel_strike", "heel"), ("toe_off", "toe")):
            traj = feet.get(other, {}).get(part)
            if traj is None:
                continue
            for t in ev.times[other][kind]:
                if c.heel_strike < t < c.toe_off:
                    p = sample_at(traj, t_pts, [t])[0]
                    if (
                        np.all(np.isfinite(p[:2]))
                        and plates[c.plate].contains(p[None, :2], margin=-0.02)[0]
                    ):
                        c.shared = True


def _environment(
    setting: str, pelvis: np.ndarray | None, feet: _Feet, d: np.ndarray, t_pts: np.ndarray
) -> tuple[str, str]:
    if setting in ("treadmill", "overground"):
        return setting, "set in [processing] of the marker map"
    track = pelvis
    if track is None:
        hs = [feet[s]["heel"] for s in SIDES if "heel" in feet[s]]
        track = np.nanmean(hs, axis=0) if hs else None
    if track is None:
        return "unknown", "no pelvis or heel markers"
    ap = track[:, :2] @ d
    ok = np.isfinite(ap)
    if ok.sum() < 2:
        return "unknown", "pelvis not visible"
    span = float(np.nanmax(ap) - np.nanmin(ap))
    dur = float(t_pts[ok][-1] - t_pts[ok][0])
    if span < 1.0 and dur > 1.0:
        return "treadmill", f"pelvis AP travel {span:.2f} m over {dur:.1f} s"
    return "overground", f"pelvis AP travel {span:.2f} m over {dur:.1f} s"


def _body_mass(tr: C3DTrial, given: float | None, flag: _Flag) -> tuple[float | None, str | None]:
    if given is not None:
        if tr.body_mass and abs(given - tr.body_mass) > 0.05 * tr.body_mass:
            flag(
                "body_mass_mismatch",
                f"--body-mass {given:g} kg differs from the file's "
                f"{tr.body_mass:.1f} kg ({tr.body_mass_source}); --body-mass used",
            )
        return given, "--body-mass"
    if tr.body_mass:
        return tr.body_mass, tr.body_mass_source
    flag("no_body_mass", "no body mass in the file and no --body-mass: forces not normalised")
    return None, None


def _steps(
    ev: EventSet,
    contacts: list[Contact],
    plate_forces: dict[int, np.ndarray],
    heels: dict[str, np.ndarray | None],
    d: np.ndarray,
    t_pts: np.ndarray,
    ws: float,
    we: float,
    mass: float | None,
    flag: _Flag,
) -> list[dict[str, Any]]:
    eps = 1e-6

    def inwin(t: float | None) -> bool:
        return t is not None and ws - eps <= t <= we + eps

    by_hs: dict[tuple[str, float], Contact] = {}
    for ct in contacts:
        if ct.side and ct.heel_strike is not None:
            by_hs[(ct.side, round(ct.heel_strike, 5))] = ct
    steps: list[dict[str, Any]] = []
    excluded = 0
    seq = sorted((t, s) for s in SIDES for t in ev.times[s]["heel_strike"])
    for k, (t, side) in enumerate(seq):
        if not inwin(t):
            continue
        other = "right" if side == "left" else "left"
        prev = seq[k - 1] if k > 0 else None
        step_time = (t - prev[0]) if prev and prev[1] == other and inwin(prev[0]) else None
        nxt = next((u for u in ev.times[side]["heel_strike"] if u > t + eps), None)
        stride = (nxt - t) if nxt is not None and inwin(nxt) else None
        limit = nxt if nxt is not None else math.inf
        to = next((u for u in ev.times[side]["toe_off"] if t + eps < u < limit), None)
        stance = (to - t) if to is not None and inwin(to) else None
        swing = (
            (nxt - to)
            if (to is not None and nxt is not None and inwin(to) and inwin(nxt))
            else None
        )
        length = None
        heel_s, heel_o = heels[side], heels[other]
        if heel_s is not None and heel_o is not None:
            a = _landing(heel_s, t_pts, t)
            b = sample_at(heel_o, t_pts, [t])[0]
            if np.all(np.isfinite(a[:2])) and np.all(np.isfinite(b[:2])):
                length = float((a[:2] - b[:2]) @ d)
        step: dict[str, Any] = {
            "side": side,
            "heel_strike": round(t, 5),
            "length": length,
            "time": step_time,
            "stride_time": stride,
            "stance_time": stance,
            "swing_time": swing,
            "toe_off": round(to, 5) if to is not None else None,
            "source": ev.sources[side]["heel_strike"][ev.times[side]["heel_strike"].index(t)],
            "plate": None,
            "peak_vertical": None,
            "peak_braking": None,
            "peak_propulsive": None,
            "peak_vertical_bw": None,
            "peak_braking_bw": None,
            "peak_propulsive_bw": None,
            "force_note": None,
        }
        c = by_hs.get((side, round(t, 5)))
        if c is not None:
            ok = (
                c.complete
                and c.clean_on
                and c.clean_off
                and not c.shared
                and step["source"] == "force"
            )
            ok = ok and to is not None and c.toe_off is not None and abs(to - c.toe_off) < 1e-4
            if ok:
                f = plate_forces[c.plate][c.start : c.stop]
                fap = f[:, :2] @ d
                half = max(1, len(f) // 2)
                step.update(
                    {
                        "plate": c.plate,
                        "peak_vertical": float(np.max(f[:, 2])),
                        "peak_braking": float(max(0.0, np.max(-fap[:half]))),
                        "peak_propulsive": float(max(0.0, np.max(fap[half:]))),
                    }
                )
                if mass:
                    bw = mass * G0
                    for p in ("peak_vertical", "peak_braking", "peak_propulsive"):
                        step[p + "_bw"] = step[p] / bw
            else:
                why = (
                    "another foot on the plate"
                    if c.shared
                    else "toe-off not on the plate or not confirmed"
                    if not c.clean_off
                    else "heel strike not on the plate"
                    if not c.clean_on
                    else "incomplete contact (recording ends)"
                    if not c.complete
                    else "toe-off outside the window"
                )
                if c.complete and not why.startswith("toe-off outside"):
                    excluded += 1
                step["force_note"] = f"FP{c.plate} contact not clean ({why}): no force peaks"
        steps.append(step)
    if excluded:
        flag(
            "unclean_contacts",
            f"{excluded} plate contact(s) in the window held more than one "
            "foot or left the plate: their force peaks are excluded",
        )
    return steps


def _landing(heel: np.ndarray, t_pts: np.ndarray, t: float, n: int = 4) -> np.ndarray:
    """Striking heel at its heel strike, from the stance side of the contact.

    The heel reverses sharply at contact, so interpolating across the event mixes swing
    and stance; instead a straight line fitted to the ``n`` frames from the event on (early
    stance, the foot on the ground) is evaluated at ``t``.
    """
    dt = t_pts[1] - t_pts[0]
    i = int(np.ceil((t - t_pts[0]) / dt - 1e-9))
    seg = heel[i : i + n] if i >= 0 else heel[:0]
    if len(seg) < 2 or not np.isfinite(seg).all():
        at: np.ndarray = sample_at(heel, t_pts, [t])[0]
        return at
    x = t_pts[i : i + len(seg)] - t
    coef = np.polyfit(x, seg, 1)
    landing: np.ndarray = coef[1]
    return landing


def _check_alternation(ev: EventSet, ws: float, we: float, flag: _Flag) -> None:
    seq = [(t, s) for t, s in ev.sorted_all("heel_strike") if ws <= t <= we]
    bad = [round(seq[i][0], 3) for i in range(1, len(seq)) if seq[i][1] == seq[i - 1][1]]
    if bad:
        flag(
            "non_alternating",
            f"{len(bad)} heel strike(s) follow one of the same side "
            f"(at {', '.join(f'{b:.3f}' for b in bad[:5])} s): those steps have no step time",
        )


def _speed(
    env: str,
    pelvis: np.ndarray | None,
    feet: _Feet,
    d: np.ndarray,
    t_pts: np.ndarray,
    ev: EventSet,
    ws: float,
    we: float,
) -> dict[str, Any]:
    if env == "overground" and pelvis is not None:
        ap = pelvis[:, :2] @ d
        ok = np.isfinite(ap) & (t_pts >= ws) & (t_pts <= we)
        if ok.sum() > 10:
            return {
                "value": float(np.polyfit(t_pts[ok], ap[ok], 1)[0]),
                "method": "pelvis AP velocity (least-squares slope)",
            }
    if env == "treadmill":
        v = []
        for side in SIDES:
            heel = feet[side].get("heel")
            if heel is None:
                continue
            ap = heel[:, :2] @ d
            vel = np.gradient(ap, t_pts)
            for t in ev.times[side]["heel_strike"]:
                to = next((u for u in ev.times[side]["toe_off"] if u > t), None)
                if to is None or not (ws <= t and to <= we):
                    continue
                sel = (t_pts >= t + 0.3 * (to - t)) & (t_pts <= t + 0.5 * (to - t))
                if sel.any() and np.isfinite(vel[sel]).all():
                    v.append(-float(np.median(vel[sel])))
        if v:
            return {
                "value": float(np.median(v)),
                "method": "belt speed: heel AP velocity in 30-50 % of stance (median)",
            }
    return {"value": None, "method": "unavailable"}


_FILE_KINDS = {
    "foot strike": "heel_strike",
    "heel strike": "heel_strike",
    "foot off": "toe_off",
    "toe off": "toe_off",
}


def _file_events(tr: C3DTrial, ev: EventSet) -> dict[str, Any] | None:
    """The file's own EVENT entries (Foot Strike / Foot Off) and their distance to ours."""
    if not tr.events:
        return None
    out: dict[str, Any] = {s: {k: [] for k in KINDS} for s in SIDES}
    other = []
    for e in tr.events:
        kind = _FILE_KINDS.get(e.label.lower())
        side = e.context.lower() if e.context.lower() in SIDES else None
        if kind and side:
            out[side][kind].append(round(e.time, 5))
        else:
            other.append({"label": e.label, "context": e.context, "time": e.time})
    diffs = []
    for side in SIDES:
        for kind in KINDS:
            ours = np.asarray(ev.times[side][kind], float)
            for t in out[side][kind]:
                if ours.size:
                    j = int(np.argmin(np.abs(ours - t)))
                    if abs(ours[j] - t) <= 0.2:
                        diffs.append(float(ours[j] - t))
    out["other"] = other
    out["detected_minus_file"] = {
        "n": len(diffs),
        "mean": float(np.mean(diffs)) if diffs else None,
        "max_abs": float(np.max(np.abs(diffs))) if diffs else None,
        "note": "each file event paired with the nearest detected event of its side and kind "
        "within 0.2 s",
    }
    return out


def _clean_json(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _clean_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean_json(v) for v in x]
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.ndarray):
        return _clean_json(x.tolist())
    return x
