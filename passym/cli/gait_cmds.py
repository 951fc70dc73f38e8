"""Gait commands; they register on passym.cli.gait_app.gait_app."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer
from rich.table import Table

from ..core.errors import InputError
from ..core.files import write_atomic
from ..core.units import to_si
from .app import console, gait_app, handle_errors, print_json

_PLOT_FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}


@gait_app.command("trial")
@handle_errors
def trial_cmd(
    file: Path = typer.Argument(..., help="C3D trial (markers and/or force plates)."),
    window: str | None = typer.Option(
        None,
        "--window",
        help="Part to analyse, elapsed from "
        'the first frame: "last 30 s", "first 10 s", '
        '"5 s..20 s" or "all" (default).',
    ),
    markers: Path | None = typer.Option(
        None,
        "--markers",
        help="TOML marker map (\\[markers], optional \\[plates] and \\[processing]).",
    ),
    body_mass: str | None = typer.Option(
        None, "--body-mass", help='Body mass with units, e.g. "70 kg" (overrides the file\'s).'
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON instead of tables."),
    plot: Path | None = typer.Option(
        None, "--plot", help="Write the trial figure (.png, .pdf or .svg)."
    ),
) -> None:
    """Steps, stance/swing, GRF peaks and left/right symmetry of one walking trial.

    Events come from the force plates (vertical-force hysteresis) and from the markers
    (Zeni et al. 2008), their disagreement is reported; JSON times are on the file's clock
    (first frame at first_frame / rate), lengths in m, forces in N and body weights.
    """
    from ..gait.trial import analyse_trial

    mass = None
    if body_mass is not None:
        mass = to_si(body_mass, "mass", source="--body-mass")
        if not mass > 0:
            raise InputError("--body-mass", "", f"must be positive, got {body_mass!r}")
    fmt = None
    if plot is not None:
        fmt = _PLOT_FORMATS.get(plot.suffix.lower())
        if fmt is None:
            raise InputError(
                "--plot", "", f"unknown figure type {plot.suffix!r} (use .png, .pdf or .svg)"
            )
    res = analyse_trial(file, window=window, markers=markers, body_mass=mass)
    if plot is not None:
        from ..plots.gait import figure_bytes, trial_figure

        assert fmt is not None  # set from the suffix with --plot above
        write_atomic(plot, figure_bytes(trial_figure(res), fmt))
    rep = res.to_dict()
    if json_out:
        print_json(rep)
        return
    _print(rep, plot)


def _fmt(v: float | None, digits: int = 3) -> str:
    return "-" if v is None else f"{v:.{digits}g}" if abs(v) >= 1000 else f"{v:.{digits}f}"


def _print(rep: dict[str, Any], plot: Path | None) -> None:
    w = rep["window"]
    console.print(
        f"[bold]{rep['file']}[/bold]  {rep['environment']} ({rep['environment_basis']}); "
        f"window {w['request']} = {w['start']:.3f}..{w['end']:.3f} s (file clock); "
        f"events: {rep['sources']['detectors']}"
    )
    mass = rep["body_mass"]
    if mass["value"]:
        console.print(
            f"body mass {mass['value']:.1f} kg ({mass['source']}); walking direction "
            f"{rep['axes']['walking_direction']}"
        )
    table = Table(title="per side: mean ± SD (n)")
    table.add_column("parameter")
    table.add_column("unit")
    for side in ("left", "right"):
        table.add_column(side)
    table.add_column("% asym. (L−R)/(½(L+R))")
    table.add_column("GA 100 ln(L/R)")
    for key, unit in (
        ("step_length", "m"),
        ("step_time", "s"),
        ("stride_time", "s"),
        ("stance_time", "s"),
        ("swing_time", "s"),
        ("peak_vertical", "N"),
        ("peak_braking", "N"),
        ("peak_propulsive", "N"),
        ("peak_vertical_bw", "BW"),
        ("peak_braking_bw", "BW"),
        ("peak_propulsive_bw", "BW"),
    ):
        cells = []
        for side in ("left", "right"):
            s = rep["summary"][side][key]
            cells.append(f"{_fmt(s['mean'])} ± {_fmt(s['sd'])} ({s['n']})" if s["n"] else "-")
        sym = rep["symmetry"][key]
        table.add_row(
            key, unit, *cells, _fmt(sym["percent_asymmetry"], 2), _fmt(sym["gait_asymmetry"], 2)
        )
    console.print(table)
    for f in rep["flags"]:
        console.print(f"[yellow]flag[/yellow] {f['code']}: {f['message']}")
    if plot is not None:
        console.print(f"figure: {plot}")
