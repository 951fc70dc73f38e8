"""Sections: the effects built into the synthetic study and its Table 4.1 protocol."""

from __future__ import annotations

from ...gait.protocol import TABLE_4_1
from ...gait.study import MEASURES
from ...gait.synthetic_study import (
    MEASURE_NAMES,
    SyntheticStudy,
)
from ..html import Cell, Section, bullet_list, para, table
from ..html import units as units_line
from .common import (
    SYNTHETIC,
    levels_text,
)


def section_built_in(study: SyntheticStudy) -> Section:
    """The effects and the population built into the synthetic study.

    Parameters
    ----------
    study : SyntheticStudy
        The study and its truth.

    Returns
    -------
    Section
        The section.
    """
    eff, pop = study.effects, study.population
    sec = Section("What was built in", id="gait-truth")
    sec.add(
        units_line(
            "asymmetries: thesis eq. 3.29, 100 (L − R) / (½ (L + R)) in %, with L "
            "the non-dominant and R the dominant side; lengths m, times s, forces "
            "N, masses kg."
        )
    )
    sec.add(
        para(
            f"{SYNTHETIC}. Each session's asymmetry of each measure is the subject's own offset "
            "(normal, SD below) + the leg-length effect + the ankle-weight effect + the device "
            "effect + session noise (normal, SD below); the trial then adds step-to-step "
            "variability, marker and force noise. These effects are invented for demonstration, "
            "loosely shaped on the thesis's §4.3 findings (leg length changes every asymmetry; "
            "the weight changes step time and the forces — most of all braking — but not step "
            "length; the device changes only braking); they are not estimates from the thesis's "
            "data."
        )
    )
    rows: list[list[object]] = []
    for m in MEASURE_NAMES:
        rows.append(
            [
                MEASURES[m][1],
                levels_text(eff, m, "leg_length"),
                levels_text(eff, m, "weight"),
                levels_text(eff, m, "distraction"),
                f"{eff.subject_sd[m]:g}",
                f"{eff.session_sd[m]:g}",
            ]
        )
    sec.add(
        table(
            [
                "asymmetry of",
                "leg length none / small / large",
                "weight none / small / large",
                "device included",
                "subject SD (%)",
                "session SD (%)",
            ],
            rows,
            caption=f"True effects on the asymmetry (%) — {SYNTHETIC}",
        )
    )
    n_left = sum(s.dominant_side == "left" for s in study.subjects)
    sec.add(
        bullet_list(
            [
                (
                    f"{len(study.subjects)} subjects × 14 sessions (Table 4.1, sessions 3–13 in an order "
                    f"randomised per subject), seed {study.seed}; {n_left} left-dominant subject(s), "
                    "mirrored by the pipeline as §4.2 mirrored its left-footed participant."
                ),
                (
                    f"Subjects: body mass {pop.body_mass[0]:g} ± {pop.body_mass[1]:g} kg, step length "
                    f"{pop.step_length[0]:g} ± {pop.step_length[1]:g} m, step time {pop.step_time[0]:g} ± "
                    f"{pop.step_time[1]:g} s, peak vertical / push-off / braking force "
                    f"{pop.vertical_bw[0]:g} / {pop.push_off_bw[0]:g} / {pop.braking_bw[0]:g} body "
                    "weights (mean ± SD)."
                ),
                (
                    f"Trials: {study.duration:g} s of split-belt treadmill walking each, markers at "
                    "100 Hz and two force plates at 200 Hz; the pipeline analyses the "
                    f"{study.window} of each (the thesis walked two-minute "
                    "sessions and analysed their last 30 s; the short trials keep this chapter under a "
                    "minute)."
                ),
            ]
        )
    )
    rows = [
        [
            s.subject,
            s.dominant_side,
            f"{s.body_mass:.1f}",
            f"{s.step_length:.3f}",
            f"{s.step_time:.3f}",
            f"{s.vertical:.0f}",
            f"{s.push_off:.0f}",
            f"{s.braking:.0f}",
            *[f"{s.offset[m]:+.2f}" for m in MEASURE_NAMES],
        ]
        for s in study.subjects
    ]
    sec.add(
        table(
            [
                "subject",
                "dominant",
                "mass (kg)",
                "step length (m)",
                "step time (s)",
                "vertical (N)",
                "push-off (N)",
                "braking (N)",
                *[f"offset {MEASURES[m][1]} (%)" for m in MEASURE_NAMES],
            ],
            rows,
            caption=f"The synthetic subjects — {SYNTHETIC}",
        )
    )
    return sec


def section_protocol(study: SyntheticStudy) -> Section:
    """The Table 4.1 combinations and each subject's randomised session order.

    Parameters
    ----------
    study : SyntheticStudy
        The study.

    Returns
    -------
    Section
        The section.
    """
    sec = Section("Protocol (Table 4.1)", id="gait-protocol")
    sec.add(
        para(
            "The fourteen combinations of Table 4.1 exactly as printed; the leg-length "
            "device (0.027 m small, 0.052 m large) goes on the non-dominant foot, the "
            "ankle weight (2.3 kg small, 4.6 kg large) on the dominant leg."
        )
    )
    sec.add(
        table(
            ["combination", "leg length change", "weight applied", "distraction device"],
            [
                [
                    Cell(c.number, "printed"),
                    Cell(c.leg_length, "printed"),
                    Cell(c.weight, "printed"),
                    Cell(c.distraction, "printed"),
                ]
                for c in TABLE_4_1
            ],
            caption="Table 4.1 (printed)",
        )
    )
    s = study.sessions
    rows = [
        [subj, *[int(c) for c in s[s.subject == subj].sort_values("session").combination]]
        for subj in sorted(s.subject.unique())
    ]
    sec.add(
        table(
            ["subject", *[str(k) for k in range(1, 15)]],
            rows,
            caption=f"Combination walked in each session 1–14 (seed {study.seed}; "
            "computed by passym.gait.protocol)",
        )
    )
    return sec
