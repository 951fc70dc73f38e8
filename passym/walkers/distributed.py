"""The Dask runner of the walker search, at its historical address.

It lives in :mod:`passym.walkers.search.dask_runner` (the only module of passym that imports
``dask``/``distributed``); importing this module imports Dask.
"""

from .search.dask_runner import DaskRunner

__all__ = ["DaskRunner"]
