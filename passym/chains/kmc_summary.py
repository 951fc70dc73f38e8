"""Everything ``passym kmc`` says about a chain's KMCs, as one result."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from typing_extensions import override

from ..core.results import Result
from .coefficients import coefficients
from .constants import KMC_UNITS
from .independence import RankCheck, counts, independent_names, rank_check, relations
from .model import Chain


@dataclass(frozen=True, repr=False)
class KmcSummary(Result):
    """The KMCs of a chain (SI), how many are independent, and the numerical check.

    Attributes
    ----------
    name : str
        The chain's name.
    links : int
        Number of links.
    gravity : float
        g (m/s²).
    kmc : dict of str to float
        KMC name to value (kg·m² for M, kg·m for G).
    counts : dict of str to int
        ``distinct``, ``independent``, ``passive_ratios``
        (:func:`~passym.chains.independence.counts`).
    independent_set : tuple of str
        The independent KMC names.
    relations : tuple of str
        The identities of the dependent ones.
    numerical_check : RankCheck
        The numerical rank check of the count.
    symbolic : dict of str to str or None, default None
        Each KMC's expression in the chain's masses and lengths, when asked for.
    """

    name: str
    links: int
    gravity: float
    kmc: dict[str, float]
    counts: dict[str, int]
    independent_set: tuple[str, ...]
    relations: tuple[str, ...]
    numerical_check: RankCheck
    symbolic: dict[str, str] | None = None

    @override
    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {
            "name": self.name,
            "links": self.links,
            "gravity": self.gravity,
            "kmc": self.kmc,
            "units": KMC_UNITS,
            "distinct": self.counts["distinct"],
            "independent": self.counts["independent"],
            "passive_ratios": self.counts["passive_ratios"],
            "independent_set": list(self.independent_set),
            "relations": list(self.relations),
            "numerical_check": self.numerical_check.to_dict(),
        }
        if self.symbolic is not None:
            data["symbolic"] = self.symbolic
        return data


def kmc_summary(chain: Chain, *, symbolic: bool = False) -> KmcSummary:
    """The KMCs of ``chain`` with their counts, relations and numerical rank check.

    Parameters
    ----------
    chain : Chain
        The chain.
    symbolic : bool, default False
        Also give each KMC's expression (sympy) in the chain's masses and lengths.

    Returns
    -------
    KmcSummary
        The summary.
    """
    off = chain.has_off_axis
    expr = None
    if symbolic:
        from .symbolic import symbolic_kmc

        expr = {k: str(v) for k, v in symbolic_kmc(chain).items()}
    return KmcSummary(
        chain.name,
        chain.n,
        chain.gravity,
        coefficients(chain).kmc(),
        counts(chain.n, off),
        tuple(independent_names(chain.n, off)),
        tuple(relations(chain.n, off)),
        rank_check(chain.n, off),
        expr,
    )
