"""Statistics commands on ``stats_app``: ``passym stats anova``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Literal, cast

import typer
from rich.table import Table

from ..core.errors import InputError
from .app import console, handle_errors, print_json, stats_app

if TYPE_CHECKING:
    import pandas as pd

    from ..stats.anova import Anova
    from ..stats.posthoc import Posthoc


def read_table(path: Path) -> pd.DataFrame:
    """A CSV file as a DataFrame; a missing or unreadable file is a one-line InputError."""
    import pandas as pd

    try:
        return pd.read_csv(path, skipinitialspace=True)
    except FileNotFoundError:
        raise InputError(str(path), "", "no such file") from None
    except IsADirectoryError:
        raise InputError(str(path), "", "is a folder, not a CSV file") from None
    except pd.errors.EmptyDataError:
        raise InputError(str(path), "", "is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise InputError(
            str(path), "", f"not a readable CSV file ({' '.join(str(exc).split())})"
        ) from None


def _names(values: list[str] | None) -> list[str]:
    """``["a,b", "c"]`` -> ``["a", "b", "c"]``."""
    out: list[str] = []
    for v in values or []:
        out.extend(p.strip() for p in v.split(",") if p.strip())
    return out


def _num(v: float | None, digits: str = ".6g") -> str:
    return "" if v is None or not math.isfinite(v) else format(v, digits)


def _p(v: float | None) -> str:
    if v is None or not math.isfinite(v):
        return ""
    return f"{v:.4f}" if v >= 1e-4 else f"{v:.3g}"


def anova_table(result: Anova, title: str) -> Table:
    """A rich table laid out like anovan's (thesis appendix C)."""
    from ..stats.anova import HEADINGS

    table = Table(
        title=title,
        caption=f"Type {result.sstype} sums of squares; "
        f"{result.nobs} observations"
        + (f", {result.dropped} skipped (no response)" if result.dropped else ""),
    )
    for h in HEADINGS:
        table.add_column(h, justify="left" if h == "Source" else "right")
    for r in result.rows:
        table.add_row(r.source, _num(r.ss), str(r.df), _num(r.ms), _num(r.f, ".4g"), _p(r.p))
    return table


def posthoc_table(ph: Posthoc) -> Table:
    table = Table(
        title=f"Tukey–Kramer comparisons of {' × '.join(ph.factors)} "
        f"({1 - ph.alpha:.0%} simultaneous intervals, error d.f. {ph.df_error})"
    )
    for h in ("group 1", "group 2", "difference", "lower", "upper", "p"):
        table.add_column(h, justify="left" if h.startswith("group") else "right")
    for c in ph.comparisons:
        table.add_row(
            c.group1,
            c.group2,
            _num(c.diff, ".4g"),
            _num(c.lower, ".4g"),
            _num(c.upper, ".4g"),
            _p(c.p),
        )
    return table


@stats_app.command("anova")
@handle_errors
def anova_cmd(
    data: Path = typer.Argument(..., help="CSV file, one row per observation, with a header."),
    more: list[str] | None = typer.Argument(
        None, hidden=True, help="Further factor names after --factors."
    ),
    response: str = typer.Option(..., "--response", "-y", help="Numeric response column."),
    factors: list[str] = typer.Option(
        ...,
        "--factors",
        "-f",
        help="Factor columns: --factors A B C (after DATA), --factors A,B,C or repeated.",
    ),
    model: str = typer.Option(
        "linear",
        "--model",
        help="linear (main effects) or interaction (plus all two-way interactions).",
    ),
    sstype: int = typer.Option(
        3,
        "--sstype",
        help="Sums of squares: 1 sequential, 2 hierarchical, 3 constrained (anovan's default).",
    ),
    posthoc: list[str] | None = typer.Option(
        None,
        "--posthoc",
        help="Tukey–Kramer "
        "comparisons over a factor's levels; A,B for "
        "level combinations; repeat for several.",
    ),
    alpha: float = typer.Option(
        0.05, "--alpha", help="Family-wise level of the post-hoc intervals."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """N-way ANOVA over categorical factors (MATLAB anovan's table) and Tukey–Kramer post hoc.

    Post-hoc comparisons use the fitted model's error term (MSE and error d.f.)."""
    from ..stats.analysis import anova_with_posthoc
    from ..stats.anova import MODELS

    if model not in MODELS:
        raise InputError("--model", "", f"must be one of {', '.join(MODELS)}, got {model!r}")
    if sstype not in (1, 2, 3):
        raise InputError("--sstype", "", f"must be 1, 2 or 3, got {sstype}")
    if not (0 < alpha < 1):
        raise InputError("--alpha", "", f"must be between 0 and 1, got {alpha}")
    names = _names(factors) + _names(more)
    frame = read_table(data)
    study = anova_with_posthoc(
        frame,
        response,
        names,
        model=cast(Literal["linear", "interaction"], model),  # checked above
        sstype=cast(Literal[1, 2, 3], sstype),  # checked above
        posthoc=posthoc or [],
        alpha=alpha,
        source=str(data),
    )
    if json_out:
        print_json({"file": str(data), **study.to_dict()})
        return
    result = study.anova
    console.print(anova_table(result, f"Analysis of Variance: {response}"))
    for ph in study.posthocs:
        console.print(posthoc_table(ph))
