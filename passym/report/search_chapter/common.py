"""Settings, the chapter's files and cell helpers of the search chapter."""

from __future__ import annotations

import math
from importlib.resources import files
from pathlib import Path
from typing import Any, ClassVar, cast

from typing_extensions import override

from ..files import WalkerChapterFiles, plain_value

# the package is installed as files, so this Traversable is a pathlib.Path
EXAMPLES = cast(Path, files("passym") / "examples" / "walkers")

# -- settings -------------------------------------------------------------------------------
#: Candidates of the report's search: about a minute on 2 cores with 2 Dask workers
#: (about 150 candidates/s on an idle machine, plus ~13 s to start the cluster); the CLI's
#: bigger runs are quoted in the text.
BUDGET = 8192
CHUNK = 64  #: candidates per chunk file / Dask task
METHOD = "sobol"  #: brute force over a space-filling (scrambled Sobol) sequence
SEED = 0
STEPS = 10  #: the thesis compares after ten steps
TOP = 10  #: best candidates listed
PROSTHESIS_FACTOR = 0.6  #: the prosthetic right leg's masses, as a fraction of base.toml's
#: Where the symmetry prescription may add masses: (label, --add ranges).
SYM_SCENARIOS = (
    (
        "anywhere on the prosthesis, or on the thigh of the sound leg",
        ("right:0.1 m..0.9 m", "left:0.05 m..0.5 m"),
    ),
    ("a thigh cuff on the prosthesis only", ("right:0.1 m..0.4 m",)),
)

SEARCH_CLI = (
    "passym walker search base.toml space.toml --out results/ --method sobol "
    "--budget 65536 --workers 2"
)
SYM_CLI = 'passym walker symmetrize prosthetic.toml --add "right:0.1 m..0.9 m" --out sym/'


class Out(WalkerChapterFiles):
    """The search chapter's files (``root/search``); non-finite numbers as empty CSV cells."""

    FOLDER: ClassVar[str] = "search"

    @override
    def csv_value(self, v: object) -> object:
        return plain_value(v, empty_nonfinite=True)


def as_float(x: Any) -> float:
    """``x`` (a value of a search record) as a float, NaN when it is not a number.

    Parameters
    ----------
    x : object

    Returns
    -------
    float
    """
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v
