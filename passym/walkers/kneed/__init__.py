"""Kneed walkers (issue #12): the model, its impacts, steps and walks, period-1 gaits.

Model: ``KneedWalker``, ``KneedLeg``, ``Segment``; files: ``load_kneed_walker``,
``kneed_walker_from_dict``; impacts: ``knee_strike``, ``heel_strike``, ``expand``; steps and
walks: ``KneedPhases``, ``kneed_phases``, ``take_kneed_step``, ``walk_kneed``, ``KneedStep``,
``KneedWalk``; gaits: ``find_kneed_gait``, ``KneedGait``, ``KneedGaitStatus``,
``published_start``.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
