"""``passym reproduce``: regenerate the thesis's results as a report."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

from .app import app, console, handle_errors, print_json


@app.command()
@handle_errors
def reproduce(
    out: Path = typer.Option(
        Path("results"), "--out", help="Folder for index.html and the CSV/PNG files behind it."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Regenerate the thesis's results (bundled examples) as a self-contained HTML report."""
    from ..report.reproduce import reproduce as run

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
        disable=json_out,
    ) as progress:
        task = progress.add_task("starting", total=None)
        summary = run(out, progress=lambda msg: progress.update(task, description=msg))
    if json_out:
        print_json(summary)
    else:
        console.print(f"report written to {out / 'index.html'}", highlight=False)
