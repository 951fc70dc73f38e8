"""Shared parts of the walkers chapter: the settings, the published values quoted, the
output files, and the cell and number formats."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from importlib.resources import files
from pathlib import Path
from typing import ClassVar, cast

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ...walkers import cycle as cyc
from ...walkers.gait import Step
from ...walkers.model import LEFT, RIGHT, Walker
from ..files import WalkerChapterFiles, plain_value
from ..html import Cell

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "walkers")

# -- settings -------------------------------------------------------------------------------
STEPS = 10  # the thesis compares its walkers "after ten steps" (§3.2.2)
SAMPLE_RATE = 200.0  # Hz, sampling of the swing phases for figures
SLOPES_DEG = (0.5, 6.0)  # classic-walker sweep range (deg)
N_SLOPES, N_TRANSIENT, N_RECORD = 100, 150, 32  # the CLI default is 200 slopes
BASIN_GRID = (60, 60)  # the CLI default (`passym walker basin`) is 200 x 200
BASIN_PHI = (0.15, 0.55)  # rad: window around the classic gait's thin basin
BASIN_RATE = (-2.1, -0.7)  # rad/s
BASIN_STEPS = 60
ANIM_STEPS, ANIM_FPS, ANIM_DPI = 6, 20, 72
MAX_GIF_BYTES = 1_500_000
SIMPLEST_PD_SLOPES = (0.013, 0.017, 9)  # rad: continuation of the simplest walker's gait
DIFF_FLOOR = 1e-16  # rad; smaller differences drawn at the floor (log scale)

GOSWAMI = (
    "Goswami, Thuilot & Espiau (1998), A study of the passive gait of a compass-like "
    "biped robot: symmetry and chaos, Int. J. Robotics Research 17(12)"
)
GARCIA = (
    "Garcia, Chatterjee, Ruina & Coleman (1998), The simplest walking model: stability, "
    "complexity, and scaling, J. Biomech. Eng. 120(2)"
)

#: Published values: key -> (model, quantity, unit, value, tolerance used here, source).
PUBLISHED = {
    "classic_step_length": (
        "classic compass gait, 3°",
        "step length of the stable gait",
        "m",
        0.535,
        0.002,
        "G98",
    ),
    "classic_step_time": (
        "classic compass gait, 3°",
        "step time of the stable gait",
        "s",
        0.734,
        0.002,
        "G98",
    ),
    "classic_period_doubling": (
        "classic compass gait",
        "first period doubling (slope)",
        "deg",
        4.4,
        0.05,
        "G98",
    ),
    "simplest_long": (
        "simplest walking model, γ = 0.009 rad",
        "stance angle of the stable (long-period) gait",
        "rad",
        0.2003,
        0.0005,
        "Ga98",
    ),
    "simplest_short": (
        "simplest walking model, γ = 0.009 rad",
        "stance angle of the unstable (short-period) gait",
        "rad",
        0.1939,
        0.0005,
        "Ga98",
    ),
    "simplest_period_doubling": (
        "simplest walking model",
        ("period doubling of the long gait (slope)"),
        "rad",
        0.0151,
        2e-4,
        "Ga98",
    ),
}
SOURCES = {"G98": GOSWAMI, "Ga98": GARCIA}


# -- output helpers -------------------------------------------------------------------------
class Out(WalkerChapterFiles):
    """The walkers chapter's files (``root/walkers``); Floquet multipliers (complex) as text."""

    FOLDER: ClassVar[str] = "walkers"

    @override
    def csv_value(self, v: object) -> object:
        """:func:`passym.report.files.plain_value`; complex numbers as ``a ± bi``."""
        if isinstance(v, Cell):
            v = v.value
        return complex_text(v, 12) if isinstance(v, complex) else plain_value(v)

    def dict_csv(self, name: str, rows: Sequence[Mapping[str, object]]) -> str:
        """Write records as a CSV table, one column per key of the first record.

        Parameters
        ----------
        name : str
            File name, relative to :attr:`dir`.
        rows : sequence of mapping of str to object
            The records, all with the first record's keys.

        Returns
        -------
        str
            The file's path relative to ``root``.
        """
        header = list(rows[0]) if rows else []
        return self.csv(name, header, [[r[k] for k in header] for r in rows])


def complex_text(z: complex, digits: int = 4) -> str:
    """A Floquet multiplier as text: ``0.1234``, or ``-0.21 + 0.55i`` (one of a pair).

    Parameters
    ----------
    z : complex
        The multiplier.
    digits : int
        Significant digits.

    Returns
    -------
    str
        The text (real when the imaginary part is below 1e-9 of the modulus).
    """
    z = complex(z)
    if abs(z.imag) <= 1e-9 * max(1.0, abs(z)):
        return f"{z.real:.{digits}g}"
    sign = "+" if z.imag >= 0 else "−"
    return f"{z.real:.{digits}g} {sign} {abs(z.imag):.{digits}g}i"


def multipliers_text(lam: Iterable[complex]) -> str:
    """Floquet multipliers as comma-separated :func:`complex_text`.

    Parameters
    ----------
    lam : iterable of complex
        The multipliers.

    Returns
    -------
    str
        The text.
    """
    return ", ".join(complex_text(z) for z in lam)


def y_next_state(step: Step) -> NDArray[np.float64]:
    """Post-impact state of a step that did not fall (only a fall leaves ``y_next`` None).

    Parameters
    ----------
    step : passym.walkers.gait.Step
        A completed step.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Its ``y_next``.
    """
    return cast(NDArray[np.float64], step.y_next)


def stable_gait(search: cyc.CycleSearch) -> cyc.Cycle:
    """The most stable gait (smallest max |λ|) of a search.

    Parameters
    ----------
    search : passym.walkers.cycle.CycleSearch
        The search.

    Returns
    -------
    passym.walkers.cycle.Cycle
        The gait.

    Raises
    ------
    RuntimeError
        If the search found no stable gait.
    """
    gait = search.most_stable()
    if gait is None:
        raise RuntimeError(f"{search.walker.name}: no stable gait ({search.message})")
    return gait


def walker_rows(w: Walker) -> list[list[object]]:
    """Rows of :data:`WALKER_HEADER` for ``w``: the hip, then each point mass of each leg.

    Parameters
    ----------
    w : passym.walkers.model.Walker

    Returns
    -------
    list of list
        One row per body (kg, m).
    """
    rows = [[w.name, "hip", "", w.hip_mass, 0.0, 0.0, ""]]
    for side in (LEFT, RIGHT):
        leg = w.leg(side)
        for k, p in enumerate(leg.masses, start=1):
            rows.append([w.name, f"{side} leg", f"mass {k}", p.mass, p.along, p.across, leg.length])
    return rows


WALKER_HEADER = [
    "walker",
    "body",
    "point mass",
    "mass (kg)",
    "from the hip along the leg (m)",
    "across (m)",
    "leg length (m)",
]
