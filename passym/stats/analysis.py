"""An ANOVA with the post-hoc comparisons asked for: what ``passym stats anova`` reports.

The comparisons use the fitted model's error term (:func:`passym.stats.posthoc.tukey_kramer`).
A post-hoc request names one factor (``"A"``) or several (``"A,B"`` or ``"A*B"``: their
level combinations).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import pandas as pd
from typing_extensions import override

from ..core.errors import InputError
from ..core.results import Result
from .anova import Anova, anova
from .posthoc import Posthoc, tukey_kramer


@dataclass(frozen=True, repr=False)
class AnovaWithPosthoc(Result):
    """An ANOVA table and its Tukey–Kramer comparisons.

    Attributes
    ----------
    anova : Anova
        The table and the fitted model.
    posthocs : tuple of Posthoc
        One per post-hoc request, in order.
    """

    anova: Anova
    posthocs: tuple[Posthoc, ...] = ()

    @override
    def to_dict(self) -> dict[str, Any]:
        """The table (:meth:`Anova.to_dict`), ``posthoc`` rows and ``marginal_means``.

        Returns
        -------
        dict of str to Any
            JSON-ready: what ``passym stats anova --json`` prints after ``file``.
        """
        return {
            **self.anova.to_dict(),
            "posthoc": [row for ph in self.posthocs for row in ph.rows()],
            "marginal_means": [
                {"factors": "*".join(ph.factors), **m.to_dict()}
                for ph in self.posthocs
                for m in ph.means
            ],
        }

    @override
    def summary(self) -> dict[str, Any]:
        return {**self.anova.summary(), "posthoc": len(self.posthocs)}

    def to_frame(self) -> pd.DataFrame:
        """The ANOVA table (:meth:`Anova.to_frame`).

        Returns
        -------
        pandas.DataFrame
            One row per source.
        """
        return self.anova.to_frame()


def posthoc_factors(request: str) -> list[str]:
    """The factor names of one post-hoc request (``"A"``, ``"A,B"`` or ``"A*B"``).

    Parameters
    ----------
    request : str
        The request.

    Returns
    -------
    list of str
        The names, blanks dropped.
    """
    return [g.strip() for g in request.replace("*", ",").split(",") if g.strip()]


def anova_with_posthoc(
    data: pd.DataFrame,
    response: str,
    factors: Sequence[str],
    *,
    model: Literal["linear", "interaction"] = "linear",
    sstype: Literal[1, 2, 3] = 3,
    posthoc: Sequence[str] = (),
    alpha: float = 0.05,
    source: str = "data",
) -> AnovaWithPosthoc:
    """:func:`~passym.stats.anova.anova`, then Tukey–Kramer for every post-hoc request.

    Parameters
    ----------
    data, response, factors, model, sstype, source
        As :func:`~passym.stats.anova.anova`.
    posthoc : sequence of str, optional
        Post-hoc requests (see the module docstring); empty ones are skipped.
    alpha : float, default 0.05
        Family-wise level of the intervals.

    Returns
    -------
    AnovaWithPosthoc
        The table and the comparisons.

    Raises
    ------
    InputError
        As :func:`~passym.stats.anova.anova`, or for a post-hoc factor not in the model.
    """
    result = anova(data, response, factors, model=model, sstype=sstype, source=source)
    groups = [posthoc_factors(item) for item in posthoc]
    for g in groups:
        for f in g:
            if f not in result.factors:
                raise InputError(
                    "posthoc", f, f"is not one of the factors ({', '.join(result.factors)})"
                )
    return AnovaWithPosthoc(
        result, tuple(tukey_kramer(result, g, alpha=alpha) for g in groups if g)
    )
