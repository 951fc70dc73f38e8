"""Section: one real public treadmill trial, analysed with :func:`passym.gait.trial.analyse_trial`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..html import Section, bullet_list, para, table
from ..html import units as units_line
from .common import (
    REAL_SOURCE,
    GaitFiles,
)

REAL_PARAMS = (
    ("step_length", "step length", "m", 3),
    ("step_time", "step time", "s", 3),
    ("stance_time", "stance time", "s", 3),
    ("peak_vertical", "peak vertical force", "N", 1),
    ("peak_braking", "peak braking force", "N", 1),
    ("peak_propulsive", "peak push-off force", "N", 1),
)


def section_real(out: GaitFiles, path: Path) -> tuple[Section, dict[str, Any]]:
    """One real treadmill trial analysed (a note when the file is absent).

    Parameters
    ----------
    out : GaitFiles
    path : pathlib.Path
        The C3D file.

    Returns
    -------
    section : Section
        The section.
    summary : dict
        The file, window, events, per-side summary and percent asymmetries (or why not).
    """
    sec = Section("A real treadmill trial", id="gait-real")
    if not path.is_file():
        sec.add(
            para(
                f"The public trial {path.name} was absent ({path} not found), so no "
                "real trial is analysed in this build; everything above is synthetic.",
                class_="note",
            )
        )
        return sec, {"present": False, "path": str(path)}
    from ...gait.trial import analyse_trial
    from ...plots.gait import figure_bytes, trial_figure

    out.progress("gait: analysing the real treadmill trial")
    res = analyse_trial(path)
    rep = res.report
    sec.add(
        units_line(
            "lengths m, times s, forces N; asymmetry eq. 3.29 in %, left minus "
            "right (this subject's dominant side is not known)."
        )
    )
    sec.add(
        para(
            f"REAL DATA: {path.name} — {REAL_SOURCE}. Read from the shared data folder "
            "and analysed with passym.gait.trial.analyse_trial (whole file); only the "
            "derived numbers and the figure below are kept, not the data."
        )
    )
    summ, sym = rep["summary"], rep["symmetry"]
    rows, csv_rows = [], []
    for key, name, unit, dig in REAL_PARAMS:
        cells = [f"{name} ({unit})"]
        for side in ("left", "right"):
            st = summ[side][key]
            cells.append(
                "—"
                if st["mean"] is None
                else f"{st['mean']:.{dig}f} ± {(st['sd'] or 0.0):.{dig}f} ({st['n']})"
            )
        pa = sym.get(key, {}).get("percent_asymmetry")
        cells.append("—" if pa is None else f"{pa:+.2f}")
        rows.append(cells)
        csv_rows.append(
            [
                key,
                unit,
                summ["left"][key]["mean"],
                summ["left"][key]["sd"],
                summ["left"][key]["n"],
                summ["right"][key]["mean"],
                summ["right"][key]["sd"],
                summ["right"][key]["n"],
                pa,
            ]
        )
    name = out.csv(
        "real_trial_summary.csv",
        [
            "parameter",
            "unit",
            "left_mean",
            "left_sd",
            "left_n",
            "right_mean",
            "right_sd",
            "right_n",
            "percent_asymmetry",
        ],
        [[("" if v is None else v) for v in r] for r in csv_rows],
    )
    sec.add(
        table(
            ["parameter", "left: mean ± SD (n)", "right: mean ± SD (n)", "asymmetry (%)"],
            rows,
            caption=f"REAL DATA: {path.name}, {rep['environment']}, "
            f"window {rep['window']['request']} [{name}]",
        )
    )
    speed = rep["speed"]["value"]
    mass = rep["body_mass"]["value"]
    flags = sorted({f["code"] for f in rep.get("flags", [])})
    sec.add(
        bullet_list(
            [
                (
                    f"Environment: {rep['environment']} ({rep['environment_basis']}); walking direction "
                    f"{rep['axes']['walking_direction']}; events from {rep['sources']['detectors']}."
                ),
                "Belt speed: "
                + (
                    "unavailable"
                    if speed is None
                    else f"{speed:.3f} m/s ({rep['speed']['method'].removeprefix('belt speed: ')})."
                ),
                "Body mass: "
                + (
                    f"{mass:.1f} kg ({rep['body_mass']['source']})."
                    if mass
                    else "not in the file (forces not normalised)."
                ),
                "Flags: " + (", ".join(flags) if flags else "none") + ".",
            ]
        )
    )
    png = figure_bytes(trial_figure(res, title=f"{path.name} (real data)"), "png", dpi=90)
    sec.add(
        out.png(
            "real_trial.png",
            png,
            "Plate forces with the detected events, heel "
            "trajectories and per-side means of the real trial.",
            label="REAL DATA",
        )
    )
    return sec, {
        "present": True,
        "path": str(path),
        "source": REAL_SOURCE,
        "environment": rep["environment"],
        "speed_m_s": speed,
        "flags": flags,
        "summary": {k: {s: summ[s][k] for s in ("left", "right")} for k, *_ in REAL_PARAMS},
        "percent_asymmetry": {k: sym.get(k, {}).get("percent_asymmetry") for k, *_ in REAL_PARAMS},
    }
