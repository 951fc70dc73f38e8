"""``passym bench ...``: performance measurements (JSON)."""

from __future__ import annotations

import typer

from ..core.errors import InputError
from .app import app, console, handle_errors, print_json

bench_app = typer.Typer(
    name="bench", help="Benchmarks: compiled kernels against the naive route.", no_args_is_help=True
)
app.add_typer(bench_app)


@bench_app.command("walker")
@handle_errors
def walker(
    seconds: float = typer.Option(
        2.0, "--seconds", min=0.05, help="Time budget per measurement (s)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
    model: str = typer.Option(
        "compass",
        "--model",
        help="compass: the classic compass gait; kneed: Hsu Chen 2007's kneed walker.",
    ),
    feet: str = typer.Option(
        "point",
        "--feet",
        help="point: point feet; round: round feet (compass: round_feet.toml; kneed: "
        "Hsu Chen's walker on 10 cm feet), the rolling kernels.",
    ),
) -> None:
    """Walker-steps per second of the batch kernels (1 and 2 cores) vs solve_ivp, rtol 1e-9."""
    if model not in ("compass", "kneed"):
        raise InputError("--model", "", f"must be 'compass' or 'kneed', got {model!r}")
    if feet not in ("point", "round"):
        raise InputError("--feet", "", f"must be 'point' or 'round', got {feet!r}")
    if feet == "round":
        from ..bench.round_feet import run_round

        result = run_round(model, seconds=seconds)
        keys: tuple[str, ...] = (
            "kernel_steps_per_s",
            "kernel_steps_per_s_2cores",
            "python_route_steps_per_s",
            "solve_ivp_steps_per_s",
            "max_error_vs_python_route",
        )
    elif model == "kneed":
        from ..bench.kneed_walker import run_kneed

        result = run_kneed(seconds=seconds)
        keys = (
            "kernel_steps_per_s",
            "kernel_steps_per_s_2cores",
            "python_orchestrated_steps_per_s",
            "solve_ivp_steps_per_s",
        )
    else:
        from ..bench.walker import run

        result = run(seconds=seconds)
        keys = (
            "kernel_steps_per_s",
            "kernel_steps_per_s_2cores",
            "scalar_kernel_steps_per_s",
            "scalar_general_rhs_steps_per_s",
            "solve_ivp_steps_per_s",
            "solve_ivp_numpy_rhs_steps_per_s",
        )
    if json_out:
        print_json(result.to_dict())
        return
    for key in (*keys, "ratio", "rtol", "max_error_vs_reference"):
        console.print(f"{key:28s} {result.values[key]:.6g}", highlight=False)


@bench_app.command("cli")
@handle_errors
def cli(
    command: list[str] = typer.Option(
        [], "--command", help="Only these commands (repeatable), e.g. 'walker cycle'."
    ),
    cold: bool = typer.Option(
        True, "--cold/--warm-only", help="Also time each command with an empty kernel cache."
    ),
    repeat: int = typer.Option(2, "--repeat", min=1, help="Warm runs per command (best kept)."),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Each main command's wall-clock time, cold (empty kernel cache) and warm, in seconds;
    the warm run's CPU time and time spent importing (python -X importtime)."""
    from ..bench.commands import CommandTiming, run

    def row(t: CommandTiming) -> None:
        if not json_out:
            c = "-" if t.cold_s is None else f"{t.cold_s:.2f}"
            imp = "-" if t.warm_import_s is None else f"{t.warm_import_s:.2f}"
            console.print(
                f"{t.command:21s} cold {c:>6s} s  warm {t.warm_s:5.2f} s "
                f"(CPU {t.warm_cpu_s:.2f}, imports {imp})",
                highlight=False,
            )

    result = run(command or None, cold=cold, repeat=repeat, on_command=row)
    if json_out:
        print_json(result.to_dict())
        return
    console.print(f"load average {result.load_average}", highlight=False)


@bench_app.command("search")
@handle_errors
def search(
    budget: int = typer.Option(2048, "--budget", min=1, help="Candidates of the timed search."),
    chunk_size: int | None = typer.Option(
        None, "--chunk-size", min=1, help="Candidates per chunk (default: the search's)."
    ),
    workers: list[int] = typer.Option(
        [1, 2], "--workers", help="Dask worker counts to time (repeat the option)."
    ),
    repeats: int = typer.Option(
        3, "--repeats", min=1, help="Timed searches per runner (its median run counts)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Candidates/s of a Sobol walker search (in-process, 1 and 2 Dask workers) vs plain C."""
    from ..bench.search import run

    result = run(budget=budget, chunk_size=chunk_size, workers=tuple(workers), repeats=repeats)
    if json_out:
        print_json(result.to_dict())
        return
    for key, value in result.summary().items():
        console.print(f"{key:28s} {value}", highlight=False)
