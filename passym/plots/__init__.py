"""Figures for passym results (matplotlib, Agg backend, no pyplot global state).

Every figure function builds and returns a :class:`matplotlib.figure.Figure`; nothing is
shown on screen; :func:`to_png` renders one to PNG bytes (for files, HTML reports and
``IPython.display.Image``). One module per capability: :mod:`~passym.plots.chains` (also
the shared helpers ``new_figure``, ``to_png``, ``axes_or_new``, ``figure_of`` and the
per-link panels ``link_panels``, ``finish_link_panels``), :mod:`~passym.plots.walkers`
(angles, phase portraits, animations), :mod:`~passym.plots.walker_maps` (sweeps, basins,
Floquet, Pareto), :mod:`~passym.plots.experiments`, :mod:`~passym.plots.gait` (one trial)
and :mod:`~passym.plots.study` (a study's figures). Every function is also importable from
``passym.plots`` itself, loaded on first use (the names are listed in ``__init__.pyi``).
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
