"""The thesis's printed Tables 3.2 and 3.3, and the diagnosis of their typos.

The bundled ``printed_tables.toml`` holds each table's systems (system files in
``passym/examples/chains``, parameters exactly as printed) and its printed KMC values. A
printed system that misses its table is diagnosed by solving, for each single physical
parameter (each mass, each mass position, each link length) in turn, for the one value that
best reproduces every printed KMC: Table 3.3's system 1 as printed has m11 = 5.0 g, and
35.0 g reproduces the table's M1,1 and G1. Values of a diagnosis are in the thesis's units
(g, cm).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from scipy.optimize import least_squares
from typing_extensions import override

from ..core.files import read_toml
from ..core.results import Result
from ..core.units import ureg
from .coefficients import coefficients
from .io import load_chain
from .model import Chain

#: Largest |relative residual| a single-parameter change may leave on any KMC to be a fix.
TYPO_TOL = 0.005

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "chains")

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True)
class PrintedTable:
    """One thesis table: its systems (as printed) and its printed KMC values (SI).

    Attributes
    ----------
    key : str
        Short name, e.g. ``"table3_2"`` (also the stem of the chapter's file names).
    title : str
        The table's title, e.g. ``"Table 3.2: ..."``.
    files : tuple of str
        The system files (in ``passym/examples/chains``), one per system.
    systems : tuple of Chain
        The systems, with their parameters as printed.
    kmc : dict of str to float
        The printed KMC values in SI units (``M…`` kg·m², ``G…`` kg·m).
    """

    key: str
    title: str
    files: tuple[str, ...]
    systems: tuple[Chain, ...]
    kmc: dict[str, float]

    @property
    def label(self) -> str:
        """The table's name, e.g. "Table 3.2"."""
        return self.title.split(":")[0]


def _printed_si(name: str, text: str) -> float:
    unit = "kg*m**2" if name.startswith("M") else "kg*m"
    return float(ureg.Quantity(text).to(unit).magnitude)


def load_printed_tables() -> list[PrintedTable]:
    """Tables 3.2 and 3.3 from the bundled examples.

    Returns
    -------
    list of PrintedTable
        The tables of ``printed_tables.toml``, in file order, with their systems loaded.
    """
    data = read_toml(EXAMPLES / "printed_tables.toml")
    out = []
    for key, spec in data.items():
        systems = tuple(load_chain(EXAMPLES / f) for f in spec["systems"])
        kmc = {k: _printed_si(k, v) for k, v in spec["kmc"].items()}
        out.append(PrintedTable(key, spec["title"], tuple(spec["systems"]), systems, kmc))
    return out


@dataclass(frozen=True)
class Param:
    """A printed parameter: mass ``m`` / position ``l`` of mass p on link i, or length ``L``.

    Attributes
    ----------
    kind : str
        ``"m"`` (a point mass), ``"l"`` (its distance from the link's pivot) or ``"L"``
        (a link's length).
    link : int
        Link index i (0-based).
    index : int
        Index p of the point mass on its link (0-based); unused for ``"L"``.
    """

    kind: str
    link: int
    index: int = 0

    @property
    def label(self) -> str:
        """Thesis notation: m11, l12, l1.

        Returns
        -------
        str
            The parameter's name with 1-based link (and mass) numbers.
        """
        if self.kind == "L":
            return f"l{self.link + 1}"
        return f"{self.kind}{self.link + 1}{self.index + 1}"

    @property
    def unit(self) -> tuple[float, str]:
        """Factor from SI and the thesis's unit: ``(1e3, "g")`` for masses, ``(1e2, "cm")`` else."""
        return (1e3, "g") if self.kind == "m" else (1e2, "cm")


def physical_parameters(chain: Chain) -> list[Param]:
    """Every mass, mass position and link length of ``chain`` (the last link's length excluded).

    Parameters
    ----------
    chain : Chain
        The system as printed (point masses on axis; rods are not parameters).

    Returns
    -------
    list of Param
        Per link, each point mass and its position, then the lengths of all links but the
        last.
    """
    out = []
    for i, link in enumerate(chain.links):
        for p in range(len(link.masses)):
            out += [Param("m", i, p), Param("l", i, p)]
    out += [Param("L", i) for i in range(chain.n - 1)]
    return out


def get_param(chain: Chain, prm: Param) -> float:
    """The value of one physical parameter of ``chain``.

    Parameters
    ----------
    chain : Chain
        The system.
    prm : Param
        The parameter.

    Returns
    -------
    float
        Its value in SI units (kg for a mass, m for a position or a length).
    """
    link = chain.links[prm.link]
    if prm.kind == "L":
        # "L" parameters exist only for the links that have a length (all but the last)
        return float(cast(float, link.length))
    q = link.masses[prm.index]
    return q.mass if prm.kind == "m" else q.along


def set_param(chain: Chain, prm: Param, value: float, name: str | None = None) -> Chain:
    """A copy of ``chain`` with one parameter changed.

    Parameters
    ----------
    chain : Chain
        The system.
    prm : Param
        The parameter to change.
    value : float
        Its new value in SI units (kg or m).
    name : str, optional
        Name of the copy; default ``chain.name``.

    Returns
    -------
    Chain
        The changed copy (``chain`` is not modified).
    """
    links = list(chain.links)
    link = links[prm.link]
    if prm.kind == "L":
        links[prm.link] = replace(link, length=value)
    else:
        masses = list(link.masses)
        field_ = "mass" if prm.kind == "m" else "along"
        masses[prm.index] = replace(masses[prm.index], **{field_: value})
        links[prm.link] = replace(link, masses=tuple(masses))
    return replace(chain, links=tuple(links), name=chain.name if name is None else name)


def kmc_rel_diff(chain: Chain, printed: dict[str, float]) -> dict[str, float]:
    """Signed relative difference (computed − printed) / |printed| of every printed KMC.

    Parameters
    ----------
    chain : Chain
        The system whose KMCs are computed.
    printed : dict of str to float
        Printed KMC values in SI units (``M…`` kg·m², ``G…`` kg·m).

    Returns
    -------
    dict of str to float
        The relative difference (dimensionless) of each KMC of ``printed``.
    """
    kmc = coefficients(chain).kmc()
    return {k: (kmc[k] - v) / abs(v) for k, v in printed.items()}


def _bounds(chain: Chain, prm: Param, v0: float) -> tuple[float, float]:
    if prm.kind == "m":
        return 1e-9, max(20 * v0, 2 * chain.total_mass)
    scale = max(
        [link.length or 0.0 for link in chain.links]
        + [q.along for link in chain.links for q in link.masses]
    )
    return (1e-9 if prm.kind == "L" else 0.0), max(20 * v0, 3 * scale)


def best_single_change(chain: Chain, prm: Param, printed: dict[str, float]) -> tuple[float, float]:
    """(value, max |rel. residual|) of the one value of ``prm`` that best fits ``printed``.

    1-D bounded least squares on the relative residuals of every printed KMC; KMCs are
    quadratic in a parameter, so several starts guard against a local minimum.

    Parameters
    ----------
    chain : Chain
        The system as printed.
    prm : Param
        The parameter that is varied.
    printed : dict of str to float
        Printed KMC values in SI units (``M…`` kg·m², ``G…`` kg·m).

    Returns
    -------
    tuple of (float, float)
        The best value of ``prm`` (SI: kg or m) and the largest |relative residual| of the
        KMCs with it (dimensionless); the printed value if no start improves on it.
    """
    v0 = get_param(chain, prm)
    lo, hi = _bounds(chain, prm, v0)

    def res(x: np.ndarray) -> np.ndarray:
        # relative KMC residuals with ``prm`` set to ``x[0]``
        return np.array(list(kmc_rel_diff(set_param(chain, prm, float(x[0])), printed).values()))

    best = (v0, float(np.max(np.abs(res(np.array([v0]))))))
    cost = float(np.sum(res(np.array([v0])) ** 2))
    for f in (1.0, 0.25, 3.0, 10.0):
        x0 = float(np.clip(v0 * f, lo + 1e-12, hi - 1e-12))
        sol = least_squares(res, [x0], bounds=([lo], [hi]), xtol=1e-14, ftol=1e-14, gtol=1e-14)
        c = float(np.sum(sol.fun**2))
        if c < cost:
            cost, best = c, (float(sol.x[0]), float(np.max(np.abs(sol.fun))))
    return best


@dataclass(frozen=True, repr=False)
class TypoCandidate(Result):
    """The best single change of one parameter (thesis units: g, cm).

    Attributes
    ----------
    parameter : str
        Thesis notation, e.g. ``"m11"``.
    kind : str
        ``"m"``, ``"l"`` or ``"L"`` (see :class:`Param`).
    link, index : int
        1-based link and mass numbers.
    unit : str
        ``"g"`` or ``"cm"``.
    printed : float
        The printed value.
    value : float
        The value that best reproduces the printed KMCs.
    max_rel_residual : float
        Largest |relative residual| of the KMCs with ``value``.
    fixes : bool
        Whether that is within the diagnosis's tolerance.
    """

    parameter: str
    kind: str
    link: int
    index: int
    unit: str
    printed: float
    value: float
    max_rel_residual: float
    fixes: bool


@dataclass(frozen=True, repr=False)
class TypoDiagnosis(Result):
    """Outcome of :func:`typo_diagnosis`.

    Attributes
    ----------
    tolerance : float
        Largest |relative residual| of a fix.
    candidates : tuple of TypoCandidate
        One per physical parameter, best first.
    """

    tolerance: float
    candidates: tuple[TypoCandidate, ...]

    @property
    def fixes(self) -> tuple[TypoCandidate, ...]:
        """The candidates within the tolerance, best first."""
        return tuple(c for c in self.candidates if c.fixes)

    @override
    def summary(self) -> dict[str, Any]:
        best = self.candidates[0] if self.candidates else None
        return {
            "fixes": len(self.fixes),
            "best": None if best is None else f"{best.parameter} = {best.value:.4g} {best.unit}",
            "tolerance": self.tolerance,
        }

    @override
    def to_dict(self) -> dict[str, Any]:
        return {
            "tolerance": self.tolerance,
            "candidates": [c.to_dict() for c in self.candidates],
            "fixes": [c.to_dict() for c in self.fixes],
        }

    def to_frame(self) -> pd.DataFrame:
        """One row per candidate parameter, best first (the fields of :class:`TypoCandidate`).

        Returns
        -------
        pandas.DataFrame
            The candidates.
        """
        import pandas as pd

        return pd.DataFrame([c.to_dict() for c in self.candidates])

    def corrected(self, chain: Chain) -> Chain | None:
        """``chain`` with its best fix applied (value rounded to the printed 0.1 g / 0.1 cm).

        Parameters
        ----------
        chain : Chain
            The system as printed (the one diagnosed).

        Returns
        -------
        Chain or None
            The corrected system, named after the fix; None if no single change fixes it.
        """
        if not self.fixes:
            return None
        fx = self.fixes[0]
        prm = Param(fx.kind, fx.link - 1, fx.index - 1)
        f, unit = prm.unit
        value = round(fx.value, 1)
        name = f"{chain.name} corrected ({fx.parameter} = {value:g} {unit})"
        return set_param(chain, prm, value / f, name=name)


def typo_diagnosis(chain: Chain, printed: dict[str, float], tol: float = TYPO_TOL) -> TypoDiagnosis:
    """For each single physical parameter, the value that best reproduces the printed KMCs.

    Parameters
    ----------
    chain : Chain
        The system as printed.
    printed : dict of str to float
        Printed KMC values in SI units (``M…`` kg·m², ``G…`` kg·m).
    tol : float, default TYPO_TOL
        Largest |relative residual| (dimensionless) a fix may leave on any KMC.

    Returns
    -------
    TypoDiagnosis
        Every parameter's best change, sorted by ``max_rel_residual``.
    """
    cands: list[TypoCandidate] = []
    for prm in physical_parameters(chain):
        value, worst = best_single_change(chain, prm, printed)
        f, unit = prm.unit
        cands.append(
            TypoCandidate(
                prm.label,
                prm.kind,
                prm.link + 1,
                prm.index + 1,
                unit,
                round(get_param(chain, prm) * f, 9),
                value * f,
                worst,
                worst <= tol,
            )
        )
    cands.sort(key=lambda c: c.max_rel_residual)
    return TypoDiagnosis(tol, tuple(cands))
