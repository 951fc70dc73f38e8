"""The thesis's symmetry measure (eq. 3.29), the one home of the formula.

``asymmetry(a, b) = (a − b) / (½ (a + b))``: the difference of two sides' values relative to
their mean, dimensionless (``percent=True`` multiplies by 100). Zero means symmetric; the sign
says which side is larger (positive when ``a > b``). Walkers compare left with right (or walker
A with walker B), gait studies non-dominant (L) with dominant (R).

Missing and degenerate values, one behaviour everywhere: when either value is ``None``, NaN
or infinite, or the mean ``½ (a + b)`` is zero, the asymmetry is undefined and the result is
NaN (never an exception, never ``None``). Equal values give exactly 0 (also ``a = b = 0``
when ``zero_when_equal``, the default: two walks with no step of that kind are alike).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def asymmetry(
    a: float | None, b: float | None, *, percent: bool = False, zero_when_equal: bool = True
) -> float:
    """Eq. 3.29, ``(a − b) / (½ (a + b))`` (fraction; ``percent`` for %).

    Parameters
    ----------
    a, b : float or None
        The two sides' values, in one unit (it cancels).
    percent : bool
        Return percent instead of a fraction.
    zero_when_equal : bool
        Two equal finite values give 0 even when both are 0 (else NaN for a zero mean).

    Returns
    -------
    float
        The asymmetry; NaN when undefined (see the module notes).
    """
    if a is None or b is None:
        return math.nan
    a, b = float(a), float(b)
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.nan
    if a == b and zero_when_equal:
        return 0.0
    total = a + b  # 2 × the mean (halving first would underflow subnormal sums to 0)
    if total == 0.0:
        return math.nan
    value = 2.0 * (a - b) / total
    return 100.0 * value if percent else value


def asymmetry_array(a: ArrayLike, b: ArrayLike, *, percent: bool = False) -> NDArray[np.float64]:
    """:func:`asymmetry` elementwise on arrays (NaN where undefined, 0 where equal).

    Parameters
    ----------
    a, b : array_like
        The two sides' values (broadcast together).
    percent : bool
        Return percent instead of fractions.

    Returns
    -------
    numpy.ndarray
        The asymmetries, float64.
    """
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    total = x + y
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(total != 0.0, 2.0 * (x - y) / np.where(total != 0.0, total, 1.0), np.nan)
    value = np.where(np.isfinite(x) & np.isfinite(y), value, np.nan)
    value = np.where(np.isfinite(x) & (x == y), 0.0, value)
    return np.asarray(100.0 * value if percent else value, dtype=np.float64)
