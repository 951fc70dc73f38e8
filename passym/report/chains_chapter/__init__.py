"""Report chapter: rotating chains (thesis §3.1, Tables 3.1-3.3, Figs 3.4-3.6).

A package of sections: :mod:`.tables` (a, b: the printed tables, the check, the typo
diagnosis), :mod:`.pairwise` (c), :mod:`.independence` (d), :mod:`.designs` (e),
:mod:`.motion` (f), :mod:`.frequencies` (g), :mod:`.friction` (h), assembled by
:func:`build` (:mod:`.chapter`); settings and helpers in :mod:`.common`.
"""

from .chapter import build

__all__ = ["build"]
