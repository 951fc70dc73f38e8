"""passym: passive symmetry in rotating chains, walkers and human gait.

``import passym as ps``, then ``ps.chains``, ``ps.walkers``, ``ps.gait``, ``ps.stats``,
``ps.experiments`` (the capabilities), ``ps.plots`` (figures) and ``ps.examples`` (the
bundled example files); each is loaded on first use.

Notes
-----
Conventions, stated once and used everywhere:

* SI units inside the package: kg, m, s, rad. Inputs carry units and are converted at the
  boundary (:mod:`passym.core.units`); outputs say their units.
* Planar chains: link angles are *absolute*, measured from the downward vertical,
  counter-clockwise positive (x to the right, y up). A link's unit vector from its pivot
  along the link is ``e_along = (sin θ, -cos θ)``; the perpendicular ``e_across =
  (cos θ, sin θ)`` is ``e_along`` turned 90° counter-clockwise.
"""

from importlib.metadata import PackageNotFoundError, version

import lazy_loader

try:
    __version__ = version("passym")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0+unknown"

# ``import passym as ps`` loads nothing heavy: ``ps.chains`` (and every other capability)
# is imported on first use, by the names in __init__.pyi (lazy_loader).
__getattr__, __dir__, _lazy_all = lazy_loader.attach_stub(__name__, __file__)
__all__ = [*_lazy_all, "__version__"]
