"""Report chapter: the pendulum experiment pipeline end to end, on **synthetic** video.

The thesis filmed its pendulums (§3.1.3-3.1.4) and read each link's angle from its colour;
those videos are not available, so this chapter films the model instead: it renders
:data:`TRIALS` releases of the Table 3.2 system 2 pendulum, with a little joint friction, into
videos with background clutter, sensor noise and motion blur (MJPG in ``.avi``), tracks them
with :mod:`passym.experiments.track`, analyses them like the thesis (aligned, averaged,
2nd-order Butterworth at 6 Hz, spectral peak) against the undamped model, fits the friction
(:mod:`passym.experiments.friction`) and checks every step against the truth it made. Nothing
here is a measurement; every figure and table says so.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`).
"""

from __future__ import annotations

import math
import tempfile
from importlib.resources import files
from pathlib import Path
from typing import Any, ClassVar, cast

import numpy as np
from typing_extensions import override

from ..chains.io import load_chain
from ..chains.torques import TorqueModel
from ..experiments.analyse import analyse
from ..experiments.bearing import same_bearing_runs
from ..experiments.friction import FrictionFit
from ..experiments.overlay import write_overlay
from ..experiments.render import RenderSettings, render
from ..experiments.track import track
from ..plots import experiments as figs
from ..plots.chains import overlay_figure
from .files import ChapterFiles, Progress
from .html import Cell, Chapter, Section, bullet_list, para, table
from .html import units as units_line
from .pendulum import large_amplitude_frequency

# -- settings (SI) ---------------------------------------------------------------------------
TRIALS = 5  # the thesis recorded five releases of each pendulum
DURATION = 12.0  # s of video per release (the thesis's trial length)
FPS = 50.0  # frames/s, the thesis's camera
SIZE = (256, 256)  # px
NOISE = 4.0  # sensor noise SD, 8-bit levels
EXPOSURE = 0.4  # shutter-open fraction of a frame interval (motion blur)
BLUR_SAMPLES = 3
THETA0_DEG = 90.0  # release angle; each trial is released within ±RELEASE_SCATTER_DEG of it
RELEASE_SCATTER_DEG = 0.3
HOLDS = (0.30, 0.37, 0.45, 0.52, 0.61)  # s held before release (non-integer frame offsets)
#: The joint friction the synthetic pendulum is given (the truth the fit should recover).
TRUE_VISCOUS = 1.5e-4  # N·m·s/rad
TRUE_COULOMB = 4.0e-4  # N·m
CUTOFF, ORDER = 6.0, 2  # Hz; the thesis's filter
AGREE_DEG = 10.0
MEASURED_HZ, MEASURED_SPREAD = 0.88, 0.04  # printed in the thesis (§3.1.3.2)
SYNTHETIC = "SYNTHETIC (rendered by passym from the model, not a measurement)"

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "chains")


class _Out(ChapterFiles):
    """The experiments chapter's files (``root/experiments``); every figure is synthetic."""

    FOLDER: ClassVar[str] = "experiments"

    @override
    def caption(self, caption: str, rel: str) -> str:
        """``"SYNTHETIC ... caption [rel]"``."""
        return f"{SYNTHETIC}. {caption} [{rel}]"


def _deg(x: float) -> str:
    return f"{math.degrees(x):.3f}"


def _ok(flag: bool, yes: str = "yes", no: str = "no") -> Cell:
    return Cell(yes if flag else no, "ok" if flag else "bad")


def build(out_root: Path, progress: Progress | None = None) -> Chapter:
    """Render, track, analyse and fit into ``out_root/experiments``; return the chapter.

    A chapter builder (:mod:`passym.report.reproduce`).

    Parameters
    ----------
    out_root : pathlib.Path
        The report folder; the videos, CSV and PNG files go to ``out_root/experiments``.
    progress : callable, optional

    Returns
    -------
    passym.report.html.Chapter
        The chapter's section and its JSON-ready summary (tracking errors, release detection,
        spectral peaks in Hz, the friction fit against the truth, the same-bearing runs).
    """
    out = _Out(Path(out_root), progress or (lambda _msg: None))
    out.dir.mkdir(parents=True, exist_ok=True)
    chain = load_chain(EXAMPLES / "table3_2_system2.toml")
    others = [load_chain(EXAMPLES / f"table3_2_system{k}.toml") for k in (1, 3)]
    truth_torque = TorqueModel(viscous=(TRUE_VISCOUS,), coulomb=(TRUE_COULOMB,))
    chapter = Section(
        "Pendulum experiments on synthetic video (thesis §3.1.3-3.1.4)", id="experiments"
    )
    chapter.add(
        para(
            f"{SYNTHETIC}: the thesis's videos are not available, so passym films its own model "
            f"and runs the whole experiment pipeline on that footage — {TRIALS} releases of "
            f"{chain.name} from about {THETA0_DEG:g}° with a little joint friction, rendered at "
            f"{FPS:g} frames/s, tracked by colour, aligned, averaged, filtered (Butterworth, "
            f"order {ORDER}, {CUTOFF:g} Hz, zero lag), compared with the undamped model and fitted "
            "with joint friction. Because the truth is known, every step is checked against it."
        ),
        bullet_list(
            [
                f"Video: {SIZE[0]}×{SIZE[1]} px, MJPG in .avi, red link on a cluttered wall, sensor "
                f"noise σ = {NOISE:g} levels, motion blur over {EXPOSURE:.0%} of each frame "
                "interval, the pendulum held still before each release. Release 1's video is kept "
                "(experiments/release_1.avi); every release's tracked angles are kept as CSV "
                "(passym experiment analyse takes them).",
                f"True joint friction: viscous {TRUE_VISCOUS:g} N·m·s/rad and Coulomb "
                f"{TRUE_COULOMB:g} N·m.",
                "Angles: absolute from the downward vertical, counter-clockwise positive.",
            ]
        ),
    )

    # 1. render and track -----------------------------------------------------------------
    rng = np.random.default_rng(2024)
    renders, tracks = [], []
    scratch = tempfile.TemporaryDirectory(prefix="passym-videos-")  # all but release 1
    for k in range(TRIALS):
        out.progress(f"experiments: rendering and tracking release {k + 1}/{TRIALS}")
        th0 = math.radians(THETA0_DEG + rng.uniform(-RELEASE_SCATTER_DEG, RELEASE_SCATTER_DEG))
        st = RenderSettings(
            fps=FPS,
            size=SIZE,
            noise=NOISE,
            exposure=EXPOSURE,
            blur_samples=BLUR_SAMPLES,
            supersample=2,
            colours=("red",),
            hold=HOLDS[k % len(HOLDS)],
            seed=k + 1,
        )
        path = (out.dir if k == 0 else Path(scratch.name)) / f"release_{k + 1}.avi"
        r = render(
            chain, [th0], path, duration=DURATION + st.hold, settings=st, torque=truth_torque
        )
        if k == 0:
            out.record(path)
        out.text(f"release_{k + 1}_truth.csv", r.truth_csv())
        tr = track(path, ["red"])
        out.text(f"release_{k + 1}_angles.csv", tr.to_csv())
        renders.append(r)
        tracks.append(tr)
    sheet = write_overlay(tracks[0], out.dir / "release_1_check.png", sheet_frames=8)
    out.record(sheet)
    scratch.cleanup()
    sec = Section("Tracking the links by colour", id="experiments-tracking")
    sec.add(units_line("angles in degrees, pivot positions in px (image y down)."))
    rows, track_summary = [], []
    for k, (r, tr) in enumerate(zip(renders, tracks, strict=True)):
        err = tr.theta[:, 0] - r.theta[:, 0]
        rec = {
            "release": k + 1,
            "frames": int(tr.t.size),
            "lost": int(tr.lost.sum()),
            "max_error_rad": float(np.nanmax(np.abs(err))),
            "rms_error_rad": float(np.sqrt(np.nanmean(err**2))),
            "pivot_error_px": float(np.hypot(*(np.array(tr.pivot) - np.array(r.pivot)))),
        }
        track_summary.append(rec)
        rows.append(
            [
                k + 1,
                rec["frames"],
                rec["lost"],
                _deg(rec["max_error_rad"]),
                _deg(rec["rms_error_rad"]),
                f"{rec['pivot_error_px']:.3f}",
            ]
        )
    sec.add(
        table(
            [
                "release",
                "frames",
                "lost frames",
                "max |error| (deg)",
                "rms error (deg)",
                "pivot found off by (px)",
            ],
            rows,
            caption=f"Tracked against true angles — {SYNTHETIC}",
        )
    )
    sec.add(
        out.png(
            "release_1_check.png",
            sheet.read_bytes(),
            "Contact sheet of release 1: "
            "the tracked axis (green) and the pivot located from the motion (cross).",
        )
    )
    sec.add(
        out.figure(
            "tracking_error.png",
            figs.tracking_error_figure(
                renders[0].t,
                renders[0].theta,
                tracks[0].theta,
                tracks[0].lost,
                title="Release 1: tracked − true angle",
            ),
            "Tracking error of release 1, frame by frame.",
        )
    )
    chapter.subsections.append(sec)

    # 2. analyse ---------------------------------------------------------------------------
    out.progress("experiments: aligning, filtering and fitting friction")
    an = analyse(
        tracks,
        chain,
        cutoff=CUTOFF,
        order=ORDER,
        agree_tol=math.radians(AGREE_DEG),
        duration=DURATION - 0.5,
        fit=True,
    )
    out.text("analysis.csv", an.to_csv())
    sec = Section("Aligned, averaged, filtered — against the model", id="experiments-analysis")
    sec.add(units_line("angles in degrees, time in s since the release, frequencies in Hz."))
    rel_rows = [
        [
            k + 1,
            f"{r.release_time:.4f}",
            rel.frame,
            f"{rel.time:.4f}",
            f"{(rel.time - r.release_time) * FPS:+.3f}",
            f"{(ta - r.release_time) * FPS:+.3f}",
        ]
        for k, (r, rel, ta) in enumerate(
            zip(renders, an.releases, an.aligned.release_times, strict=True)
        )
    ]
    sec.add(
        table(
            [
                "release",
                "true release (s)",
                "first frame beyond the hold",
                "detected instant (s)",
                "error (frames)",
                "error after aligning the trials (frames)",
            ],
            rel_rows,
            caption="Release detection (quadratic departure fit), then the trials "
            "shifted against each other over the first second",
        )
    )
    sec.add(
        out.figure(
            "measurement.png",
            figs.measurement_figure(
                an, title=f"{chain.name}: {TRIALS} synthetic releases vs the model"
            ),
            "Aligned releases, their mean ± SD, the filtered mean, the undamped model and the model "
            "with the fitted friction.",
        )
    )
    sec.add(out.figure("error.png", figs.error_figure(an), "Measurement − model over time."))
    sec.add(out.figure("envelope.png", figs.envelope_figure(an), "Decay envelope."))
    sec.add(out.figure("spectrum.png", figs.spectrum_figure(an), "Spectra of link 1."))
    exact = large_amplitude_frequency(chain, an.theta0[0])
    pk = an.peaks[0]
    passive, damped = an.models["passive"], an.models["damped"]
    sec.add(
        table(
            ["quantity", "value (Hz)", "source"],
            [
                [
                    "spectral peak of the synthetic measurement",
                    Cell(f"{pk.frequency:.4f} ± {pk.uncertainty:.4f}", "computed"),
                    pk.method,
                ],
                [
                    "  half the periodogram bin (record resolution)",
                    Cell(f"{pk.half_bin:.4f}", "computed"),
                    "1/(2T)",
                ],
                [
                    "undamped model from the measured release state",
                    Cell(f"{passive.peak:.4f}", "computed"),
                    "model",
                ],
                [
                    "exact undamped frequency at that amplitude",
                    Cell(f"{exact:.4f}", "computed"),
                    "f0·π/(2K(sin²(θ0/2)))",
                ],
                ["model with the fitted friction", Cell(f"{damped.peak:.4f}", "computed"), "model"],
                [
                    "thesis: measured, three single pendulums",
                    Cell(f"{MEASURED_HZ:.2f} ± {MEASURED_SPREAD:.2f}", "printed"),
                    "printed (§3.1.3.2)",
                ],
            ],
            caption="Spectral peaks of link 1",
        )
    )
    sec.add(
        para(
            "Friction shrinks the swing, and a smaller swing is faster, so the damped "
            "pendulum's peak sits above the undamped model's — the direction of the "
            "thesis's finding that its models peaked 0.06 Hz below the measurement. The "
            "thesis's ±0.04 Hz is about half the bin of a 12 s record (0.042 Hz)."
        )
    )
    sec.add(
        table(
            [
                "model",
                "rms error (deg)",
                "max |error| (deg)",
                f"agrees within {AGREE_DEG:g}° until (s)",
            ],
            [
                [
                    m.name,
                    _deg(m.rms()[0]),
                    _deg(float(np.nanmax(np.abs(m.error[:, 0])))),
                    f"{m.agree_until()[0]:.2f}",
                ]
                for m in (passive, damped)
            ],
            caption="Model against the synthetic measurement",
        )
    )
    chapter.subsections.append(sec)

    # 3. friction ------------------------------------------------------------------------------
    ff = cast(FrictionFit, an.friction)  # analyse(..., fit=True) always fits the friction
    sec = Section("Fitted joint friction", id="experiments-friction")
    sec.add(
        units_line(
            "viscous N·m·s/rad, Coulomb N·m, release angle rad, release shift s; "
            f"intervals at {ff.confidence:.0%} from s²(JᵀJ)⁻¹."
        )
    )
    sec.add(
        para(
            "The releases are fitted one by one from their own release states rather than "
            "through their average: released at angles a few tenths of a degree apart, they "
            "swing at slightly different frequencies and drift out of phase, so the average "
            "decays faster than any release — extra damping a fit to the average would "
            "wrongly blame on friction. Each release's instant is fitted as well: found to "
            "~0.1 frame from the video, it would otherwise leave the model ~0.5° out of "
            "phase where the swing is fastest."
        )
    )
    truth = {"viscous1": TRUE_VISCOUS, "coulomb1": TRUE_COULOMB}
    rows = []
    fit_summary: dict[str, dict[str, Any]] = {}
    for nm in ff.names:
        lo, hi = ff.interval(nm)
        v = ff.value(nm)
        true = truth.get(nm)
        inside = None if true is None else bool(lo <= true <= hi)
        wide = None if true is None else bool(abs(true - v) <= ff.widening * (hi - v))
        fit_summary[nm] = {
            "value": v,
            "ci": [lo, hi],
            "true": true,
            "true_inside_ci": inside,
            "true_inside_ar1_widened_ci": wide,
        }
        if true is None and not nm.startswith(("theta0_1_t1", "shift_t1")):
            continue  # one trial's nuisance parameters stand for all
        rows.append(
            [
                nm,
                f"{v:.4g}",
                f"{lo:.4g} .. {hi:.4g}",
                "—" if true is None else f"{true:.4g}",
                "—" if inside is None else _ok(inside),
                "—" if wide is None else _ok(wide),
            ]
        )
    sec.add(
        table(
            [
                "parameter",
                "fitted",
                f"{ff.confidence:.0%} interval",
                "true (synthetic)",
                "true inside",
                f"inside when widened ×{ff.widening:.2f} (AR(1))",
            ],
            rows,
            caption=f"Least-squares friction fit to the {TRIALS} synthetic releases "
            "jointly (shared friction; each release's angle and instant fitted too — "
            "release 1's shown)",
        )
    )
    rel = {nm: abs(ff.value(nm) - v) / v for nm, v in truth.items()}
    covered = all(fit_summary[nm]["true_inside_ar1_widened_ci"] for nm in truth)
    sec.add(
        para(
            f"The fit lands within {rel['viscous1']:.1%} (viscous) and {rel['coulomb1']:.1%} "
            "(Coulomb) of the friction the video was made with. "
            + (
                "The intervals cover the truth."
                if covered
                else "The intervals, which assume random residuals, are narrower than that: what is "
                "left is mostly the tracker's error, which is systematic (it depends on how the "
                "bar sits on the pixel grid), not noise that averages away."
            )
        )
    )
    sec.add(
        para(
            f"The damped model's rms error is {math.degrees(ff.rms):.3f}° against "
            f"{math.degrees(ff.rms_start):.2f}° for the undamped one (×{ff.rms_start / ff.rms:.0f} "
            f"closer). Viscous and Coulomb friction trade off against each other over a decay this "
            f"short (correlation {ff.correlation[0, 1]:+.3f}); the intervals assume independent "
            f"residuals, and the residuals' lag-1 autocorrelation of {ff.lag1:.2f} (tracking error "
            f"is correlated from frame to frame) would widen them by about ×{ff.widening:.1f}."
        )
    )
    out.progress("experiments: same bearing on matched systems")
    runs = same_bearing_runs(
        ff.torque, chain, [chain] + others, an.theta0, duration=DURATION, rate=FPS
    )
    labels = [r.system.replace("Table 3.2, ", "") for r in runs]
    sec.add(
        out.figure(
            "same_bearing.png",
            figs.amplitude_bar_figure(
                labels,
                [r.amplitude_identical_rad for r in runs],
                [r.amplitude_same_bearing_rad for r in runs],
            ),
            "Table 3.2 systems 1-3 (matched KMCs) with the fitted friction: identical torques keep "
            "them identical; the same bearing, whose Coulomb friction grows with the weight it "
            "carries, lets the heavier systems lose amplitude faster.",
        )
    )
    sec.add(
        out.figure(
            "same_bearing_motion.png",
            overlay_figure(
                [r.same_bearing for r in runs], title="Same bearing (load-scaled Coulomb friction)"
            ),
            "Motion of the three matched systems with the same bearing.",
        )
    )
    sec.add(
        table(
            [
                "system",
                "total mass (g)",
                "end amplitude, identical torques (deg)",
                "end amplitude, same bearing (deg)",
                "max |Δθ| vs system 2, same bearing (deg)",
            ],
            [
                [
                    r.system,
                    f"{r.total_mass_kg * 1e3:.1f}",
                    _deg(r.amplitude_identical_rad),
                    _deg(r.amplitude_same_bearing_rad),
                    _deg(r.max_diff_same_bearing_rad),
                ]
                for r in runs
            ],
            caption="Matched kinematics need matched torques",
        )
    )
    chapter.subsections.append(sec)
    bearing = [r.to_dict() for r in runs]
    out.text(
        "summary_friction.csv",
        "parameter,value,ci_low,ci_high,true\n"
        + "".join(
            f"{nm},{d['value']:.10g},{d['ci'][0]:.10g},{d['ci'][1]:.10g},"
            f"{'' if d['true'] is None else d['true']}\n"
            for nm, d in fit_summary.items()
        ),
    )
    summary = {
        "synthetic": True,
        "label": SYNTHETIC,
        "trials": TRIALS,
        "fps": FPS,
        "size_px": list(SIZE),
        "tracking": track_summary,
        "release_error_frames": [
            (rel.time - r.release_time) * FPS for r, rel in zip(renders, an.releases, strict=True)
        ],
        "aligned_release_error_frames": [
            (ta - r.release_time) * FPS
            for r, ta in zip(renders, an.aligned.release_times, strict=True)
        ],
        "peak": pk.to_dict(),
        "model_peak_hz": passive.peak,
        "damped_peak_hz": damped.peak,
        "exact_undamped_hz": exact,
        "thesis_measured_hz": MEASURED_HZ,
        "rms_error_rad": {"passive": passive.rms()[0], "damped": damped.rms()[0]},
        "friction": fit_summary,
        "friction_fit": ff.to_dict(),
        "same_bearing": bearing,
        "friction_relative_error": rel,
        "files": list(out.written),
    }
    return Chapter("experiments", chapter, summary, list(out.written))
