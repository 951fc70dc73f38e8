"""The exact frequency of a single pendulum at a large amplitude, which the chains and
experiments chapters both set beside a spectral peak.

Undamped, a single pendulum released from rest at ``amplitude`` (rad) swings at
``f0·π / (2 K(sin²(amplitude/2)))``, with ``f0`` its small-angle frequency (Hz) and ``K`` the
complete elliptic integral of the first kind (parameter m = k²). This belongs in
:mod:`passym.chains.frequencies`; it lives here until the library has it.
"""

from __future__ import annotations

import math

from scipy.special import ellipk

from ..chains.coefficients import coefficients
from ..chains.frequencies import small_angle_frequencies
from ..chains.model import Chain

__all__ = ["large_amplitude_frequency"]


def large_amplitude_frequency(chain: Chain, amplitude: float) -> float:
    """The undamped frequency (Hz) of the single pendulum ``chain`` swinging to ``amplitude``.

    Parameters
    ----------
    chain : passym.chains.model.Chain
        A one-link chain.
    amplitude : float
        Release angle from rest (rad); its sign does not matter.

    Returns
    -------
    float
        ``f0·π / (2 K(sin²(|amplitude|/2)))`` in Hz.
    """
    f0 = small_angle_frequencies(coefficients(chain))[0]
    k2 = math.sin(abs(amplitude) / 2) ** 2
    return float(f0 * math.pi / (2 * ellipk(k2)))
