"""``passym gait synth``: write a synthetic Table 4.1 walking study with known effects."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from ..core.errors import InputError
from .app import console, gait_app, handle_errors, print_json

#: passym.gait.synthetic_study's DEFAULT_DURATION and DEFAULT_WINDOW, restated so that the CLI
#: starts without pandas (tests/test_cli_startup.py checks that they agree).
DEFAULT_DURATION = 8.0
DEFAULT_WINDOW = "last 6 s"


@gait_app.command("synth")
@handle_errors
def synth_cmd(
    subjects: int = typer.Option(
        10,
        "--subjects",
        help="Number of synthetic subjects (numbered 1..N), 14 Table 4.1 sessions each.",
    ),
    seed: int = typer.Option(
        ...,
        "--seed",
        help="Seed (integer >= 0) of the session orders "
        "and every random draw; the same seed writes the same study.",
    ),
    out: Path = typer.Option(
        ...,
        "--out",
        help="Output folder: trials/*.c3d, manifest.csv, truth.json, truth_sessions.csv.",
    ),
    duration: float = typer.Option(
        DEFAULT_DURATION, "--duration", help="Length of each trial in s."
    ),
    window: str = typer.Option(
        DEFAULT_WINDOW,
        "--window",
        help="Part of each trial meant "
        "for analysis (checked to fit; pass it to 'passym gait study').",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON (the truth)."),
) -> None:
    """Synthetic walking study (SYNTHETIC data with invented effects, for demonstration):
    C3D trials of the Table 4.1 protocol, a manifest for 'passym gait study' and the truth."""
    from ..gait.synthetic_study import MEASURE_NAMES, write_synthetic_study

    if subjects < 1:
        raise InputError("--subjects", "", f"must be 1 or more, got {subjects}")
    if seed < 0:
        raise InputError("--seed", "", f"must be 0 or more, got {seed}")
    if not duration >= 3.0:
        raise InputError("--duration", "", f"must be at least 3 s, got {duration:g}")
    study = write_synthetic_study(out, subjects, seed, duration=duration, window=window)
    if json_out:
        print_json({"out": str(out), **study.to_dict()})
        return
    eff = study.effects
    table = Table(
        title=f"SYNTHETIC study: {subjects} subjects x 14 sessions, seed {seed}; "
        "true effects on eq. 3.29 asymmetry (%)"
    )
    table.caption = "leg length and weight: none / small / large; device: when included"
    for col in ("asymmetry", "leg length", "weight", "device", "subject SD", "session SD"):
        table.add_column(col, justify="left" if col == "asymmetry" else "right")
    for m in MEASURE_NAMES:
        table.add_row(
            m,
            " / ".join(f"{v:g}" for v in eff.leg_length[m]),
            " / ".join(f"{v:g}" for v in eff.weight[m]),
            f"{eff.distraction[m]:g}",
            f"{eff.subject_sd[m]:g}",
            f"{eff.session_sd[m]:g}",
        )
    console.print(table)
    left = [s.subject for s in study.subjects if s.dominant_side == "left"]
    console.print(f"left-dominant subjects: {', '.join(map(str, left)) or 'none'}", highlight=False)
    console.print(
        f"wrote {len(study.sessions)} trials, {study.manifest} and {study.truth_file}",
        highlight=False,
    )
    console.print(
        f"analyse with: passym gait study {study.manifest} --out "
        f'{Path(out) / "results"} --window "{study.window}"',
        highlight=False,
    )
