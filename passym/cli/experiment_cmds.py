"""Experiment commands: ``track``, ``experiment render`` and ``experiment analyse``.

They register on :data:`passym.cli.main.app` (``track``) and on the ``experiment`` group.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import cast

import typer
from rich.table import Table

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.units import to_si
from .app import app, console, handle_errors, print_json
from .parse import quantity_list, split_list, torque_model

experiment_app = typer.Typer(
    name="experiment",
    help="Pendulum experiments: make test videos, analyse tracked angles against the model.",
    no_args_is_help=True,
)
app.add_typer(experiment_app)


def _numbers(text: str, count: int, option: str, what: str) -> list[float]:
    parts = (
        split_list(text.replace("x", ","))
        if "x" in text and option == "--size"
        else split_list(text)
    )
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise InputError(option, text, f"expected {what}") from None
    if len(vals) != count or not all(math.isfinite(v) for v in vals):
        raise InputError(option, text, f"expected {what}")
    return vals


@app.command()
@handle_errors
def track(
    video: Path = typer.Argument(..., help="Video of the pendulum (any format OpenCV reads)."),
    links: str = typer.Option(
        "red,blue",
        "--links",
        help="Link colours from the pivot out: "
        "names (red, blue, green, ...), picked values #rrggbb or windows "
        "h=340..20;s=90..255;v=60..255 (hue in degrees).",
    ),
    pivot: str = typer.Option(
        "auto", "--pivot", help="Pivot pixel X,Y (y down), or 'auto' to locate it from the motion."
    ),
    fps: float | None = typer.Option(None, "--fps", help="Frame rate (Hz); default the video's."),
    joints: str | None = typer.Option(
        None,
        "--joints",
        help="Pivot-to-joint distance of links 1..n-1 in px, e.g. '120'; default estimated.",
    ),
    min_area: float = typer.Option(
        0.5, "--min-area", help="A link is lost below this fraction of its median blob area."
    ),
    out: Path | None = typer.Option(
        None, "--out", help="CSV of t, theta1.., lost1.. (s, rad in the chain convention, 0/1)."
    ),
    overlay: Path | None = typer.Option(
        None, "--overlay", help="Check by eye: a video (.avi/.mp4/.mkv) or a contact sheet (.png)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Track coloured links in a video: each link's angle per frame (lost frames flagged)."""
    from ..experiments.colours import colour_ranges
    from ..experiments.overlay import write_overlay
    from ..experiments.track import track as track_links

    ranges = colour_ranges(links)
    piv = (
        None
        if pivot.strip().lower() == "auto"
        else _numbers(pivot, 2, "--pivot", "'auto' or X,Y in px")
    )
    jd = None
    if joints is not None:
        jd = [
            float(v)
            for v in _numbers(
                joints, len(ranges) - 1, "--joints", f"{len(ranges) - 1} distance(s) in px"
            )
        ]
    if fps is not None and not fps > 0:
        raise InputError("--fps", "", f"must be positive, got {fps}")
    res = track_links(video, ranges, pivot=piv, fps=fps, joints=jd, min_area_fraction=min_area)
    data = res.to_dict()
    if out is not None:
        data["csv"] = str(write_atomic(out, res.to_csv()))
    if overlay is not None:
        data["overlay"] = str(write_overlay(res, overlay))
    if json_out:
        print_json(data)
        return
    table = Table(title=f"Tracked {video}")
    for col in ("link", "colour", "lost frames", "median area (px)", "range (deg)"):
        table.add_column(col)
    import numpy as np

    for i, r in enumerate(res.colours):
        th = res.theta[:, i]
        rng = (
            f"{math.degrees(np.nanmin(th)):.1f} .. {math.degrees(np.nanmax(th)):.1f}"
            if np.isfinite(th).any()
            else "-"
        )
        table.add_row(
            str(i + 1), r.name, str(data["lost_frames"][i]), f"{data['median_area_px'][i]:.0f}", rng
        )
    console.print(table)
    console.print(
        f"{data['frames']} frames at {res.fps:g} fps; pivot ({res.pivot[0]:.2f}, "
        f"{res.pivot[1]:.2f}) px ({res.pivot_info['method']})",
        highlight=False,
    )
    for key in ("csv", "overlay"):
        if key in data:
            console.print(f"{key}: {data[key]}", highlight=False)


@experiment_app.command("render")
@handle_errors
def render(
    file: Path = typer.Argument(..., help="System file (TOML with units)."),
    theta0: str = typer.Option(
        ...,
        "--theta0",
        help="Release angles, e.g. '90 deg' or "
        "'90 deg,30 deg' (absolute from the downward vertical, CCW).",
    ),
    omega0: str | None = typer.Option(
        None, "--omega0", help="Initial rates (only with --hold 0), e.g. '0 rad/s'."
    ),
    duration: str = typer.Option("4 s", "--duration", help="Length of the video, e.g. '4 s'."),
    fps: float = typer.Option(50.0, "--fps", help="Frames per second."),
    size: str = typer.Option("240x240", "--size", help="Frame size WIDTHxHEIGHT in px."),
    scale: float | None = typer.Option(
        None, "--scale", help="Pixels per metre (default: the chain fills 42 % of the frame)."
    ),
    pivot: str | None = typer.Option(None, "--pivot", help="Pivot pixel X,Y (y down)."),
    colours: str = typer.Option("red,blue,green", "--colours", help="One colour per link."),
    noise: float = typer.Option(0.0, "--noise", help="Sensor noise SD in 8-bit levels."),
    blur: float = typer.Option(
        0.0, "--blur", help="Motion blur: the shutter-open fraction of a frame interval (0..1)."
    ),
    jpeg: int | None = typer.Option(
        None, "--jpeg", help="JPEG quality (1-100) each frame is compressed with before writing."
    ),
    hold: str = typer.Option("0.3 s", "--hold", help="Time held at theta0 before release."),
    occluder: str | None = typer.Option(
        None, "--occluder", help="A board in front: x0,y0,x1,y1 in px."
    ),
    clutter: int = typer.Option(14, "--clutter", help="Background objects (desaturated)."),
    torque: list[str] = typer.Option(
        [], "--torque", help="Joint friction etc. as for 'simulate', e.g. viscous=2e-4 N*m*s/rad."
    ),
    codec: str = typer.Option(
        "auto", "--codec", help="FourCC, or 'auto' (MJPG for .avi, mp4v for .mp4, FFV1 for .mkv)."
    ),
    seed: int = typer.Option(0, "--seed", help="Random seed of clutter and noise."),
    out: Path = typer.Option(..., "--out", help="Video file to write (.avi, .mp4, .mkv)."),
    truth: Path | None = typer.Option(
        None, "--truth", help="CSV of the true angles per frame (t, theta1.. in s, rad)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Render a simulated pendulum as a video with coloured links (to test the tracker)."""
    from ..chains.io import load_chain
    from ..experiments.render import RenderSettings
    from ..experiments.render import render as render_chain

    chain = load_chain(file)
    n = chain.n
    th0 = quantity_list(theta0, "angle", "--theta0")
    if len(th0) != n:
        raise InputError("--theta0", "", f"give {n} angle(s), one per link, got {len(th0)}")
    om0 = None
    if omega0 is not None:
        om0 = quantity_list(omega0, "angular_velocity", "--omega0")
        om0 = om0 * n if len(om0) == 1 else om0
        if len(om0) != n:
            raise InputError("--omega0", "", f"give {n} rate(s), got {len(om0)}")
    dur = to_si(duration, "time", source="--duration")
    hold_s = to_si(hold, "time", source="--hold")
    if om0 is not None and any(om0) and hold_s > 0:
        raise InputError("--omega0", "", "a held pendulum starts at rest; use --hold '0 s'")
    w, h = (int(v) for v in _numbers(size, 2, "--size", "WIDTHxHEIGHT, e.g. 240x240"))
    st = RenderSettings(
        fps=fps,
        size=(w, h),
        scale=scale,
        pivot=(
            cast(tuple[float, float], tuple(_numbers(pivot, 2, "--pivot", "X,Y in px")))
            if pivot
            else None
        ),  # _numbers checks the count
        colours=tuple(split_list(colours)),
        noise=noise,
        exposure=blur,
        jpeg_quality=jpeg,
        hold=hold_s,
        clutter=clutter,
        codec=codec,
        seed=seed,
        occluder=(
            cast(
                tuple[float, float, float, float],
                tuple(_numbers(occluder, 4, "--occluder", "x0,y0,x1,y1 in px")),
            )
            if occluder
            else None
        ),  # _numbers checks the count
    )
    res = render_chain(
        chain, th0, out, duration=dur, omega0=om0, settings=st, torque=torque_model(torque, n)
    )
    data = res.to_dict()
    if truth is not None:
        data["truth"] = str(write_atomic(truth, res.truth_csv()))
    if json_out:
        print_json(data)
        return
    console.print(
        f"wrote {res.path}: {res.frames} frames {w}x{h} at {fps:g} fps ({res.codec}), "
        f"pivot ({res.pivot[0]:.1f}, {res.pivot[1]:.1f}) px, {res.scale:.1f} px/m, "
        f"released at {res.release_time:g} s",
        highlight=False,
    )
    if truth is not None:
        console.print(f"true angles: {data['truth']}", highlight=False)


@experiment_app.command("analyse")
@handle_errors
def analyse_cmd(
    angles: list[Path] = typer.Argument(
        ..., help="Angle CSVs from 'passym track' (one per release of the same system)."
    ),
    system: Path = typer.Option(..., "--system", help="System file of the filmed pendulum."),
    cutoff: str = typer.Option(
        "6 Hz", "--cutoff", help="Low-pass cutoff (zero-lag Butterworth), e.g. '6 Hz'."
    ),
    order: int = typer.Option(2, "--order", help="Butterworth order."),
    agree: str = typer.Option(
        "10 deg",
        "--agree",
        help="Model and measurement 'agree' while they differ by less than this.",
    ),
    duration: str | None = typer.Option(
        None, "--duration", help="Analyse only this long after release, e.g. '12 s'."
    ),
    fit: bool = typer.Option(
        False,
        "--fit-friction",
        help="Fit viscous and Coulomb joint friction to the decay and compare the damped model.",
    ),
    drag: bool = typer.Option(
        False, "--drag", help="With --fit-friction: fit quadratic air drag too."
    ),
    out: Path | None = typer.Option(
        None, "--out", help="Folder for analysis.csv, analysis.json and the figures."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Align, average and filter releases; spectral peak; model vs measurement; friction."""
    from ..chains.io import load_chain
    from ..experiments.analyse import analyse, load_trial

    chain = load_chain(system)
    trials = [load_trial(p) for p in angles]
    fc = to_si(cutoff, "frequency", source="--cutoff")
    tol = to_si(agree, "angle", source="--agree")
    if not tol > 0:
        raise InputError("--agree", "", "must be positive")
    dur = to_si(duration, "time", source="--duration") if duration else None
    an = analyse(
        trials,
        chain,
        cutoff=fc,
        order=order,
        agree_tol=tol,
        duration=dur,
        fit=fit,
        fit_options={"drag": drag},
    )
    data = {"system_file": str(system), **an.to_dict()}
    if out is not None:
        from ..plots.experiments import write_analysis_files

        label = f"{chain.name or system.stem}: {len(trials)} release(s)"
        files = write_analysis_files(an, out, title=label)
        data["files"] = {k: str(v) for k, v in files.items()}
        write_atomic(out / "analysis.json", json.dumps(data, indent=2, default=float) + "\n")
    if json_out:
        print_json(data)
        return
    for i, pk in enumerate(an.peaks):
        console.print(
            f"link {i + 1}: spectral peak {pk.frequency:.4f} ± {pk.uncertainty:.4f} Hz "
            f"({pk.method})",
            highlight=False,
        )
    table = Table(title=f"{chain.name or system}: {len(trials)} release(s) vs the model")
    for col in ("link", "model", "rms error (deg)", "agree until (s)", "peak (Hz)"):
        table.add_column(col)
    for i in range(chain.n):
        for m in an.models.values():
            table.add_row(
                str(i + 1),
                m.name,
                f"{math.degrees(m.rms()[i]):.2f}",
                f"{m.agree_until()[i]:.2f}",
                f"{m.peaks[i]:.4f}",
            )
    console.print(table)
    if an.friction is not None:
        f = an.friction
        for nm, v, lo, hi in zip(f.names, f.values, f.ci_low, f.ci_high, strict=True):
            console.print(
                f"  {nm} = {v:.4g}  ({f.confidence:.0%} CI {lo:.4g} .. {hi:.4g})", highlight=False
            )
        console.print(
            f"  rms residual {math.degrees(f.rms):.3f} deg (undamped "
            f"{math.degrees(f.rms_start):.3f} deg)",
            highlight=False,
        )
    if out is not None:
        console.print(f"written to {out}", highlight=False)
