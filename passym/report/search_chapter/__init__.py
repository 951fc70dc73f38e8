"""Report chapter: the walker search and the symmetry prescription (thesis §3.2.2–3.2.3).

1. **Brute-force search** (thesis §3.2.2): passym's walker search
   (:mod:`passym.walkers.search`) over the bundled ``space.toml`` around ``base.toml``, on a
   local Dask cluster (:class:`passym.walkers.distributed.DaskRunner`, ``workers`` worker
   processes), Sobol candidates, the thesis's 6 % threshold. Shown: how many candidates,
   how many within the threshold(s), how many stable; the Pareto view of KMC residual vs
   gait distance; the chosen (best stable) match's Table 3.5 (step-length asymmetry
   between the two systems after ten steps) beside the printed 2.5 % / 9.5 %; its
   Fig 3.9-like joint-angle overlay; and the algebra's point that an exact match
   (``asymmetric.toml``) lies inside the space although brute force rarely comes near it.
2. **Symmetry prescription** (:mod:`passym.walkers.symmetrize`): a walker with a lighter
   right leg (a prosthesis: the base walker's right-leg masses reduced), the options that
   make its left and right steps equal, least added mass first, with the asymmetry before
   and after, the walker files, and how close each option comes to exact symmetry and why.

The thesis prints no parameters for its walkers, so every computed number here is passym's
(marked 'computed'); the thesis's numbers are marked 'printed'.

Units: SI (kg, m, s, rad); KMC residuals, gait distances and asymmetries as fractions or %
as labelled. Every table is also a CSV under ``out_dir/search/``; the search's own files
(``search.json``, ``chunks/chunk_*.parquet``, ``candidates.parquet``, ``summary.json``)
are under ``out_dir/search/run/``.

Entry point: :func:`build` (a :class:`~passym.report.html.Chapter`). Modules: ``common``
(settings, files, cells), ``brute_force`` (section 1), ``exact`` (its exact-match part),
``prosthesis`` (section 2), ``chapter`` (:func:`build`).
"""

from .brute_force import section_search
from .chapter import build
from .common import (
    BUDGET,
    CHUNK,
    EXAMPLES,
    METHOD,
    PROSTHESIS_FACTOR,
    SEED,
    STEPS,
    SYM_SCENARIOS,
    TOP,
    Out,
)
from .prosthesis import prosthetic_walker, section_symmetrize

__all__ = [
    "BUDGET",
    "CHUNK",
    "EXAMPLES",
    "METHOD",
    "PROSTHESIS_FACTOR",
    "SEED",
    "STEPS",
    "SYM_SCENARIOS",
    "TOP",
    "Out",
    "build",
    "prosthetic_walker",
    "section_search",
    "section_symmetrize",
]
