"""Branch-free ``sin``/``cos`` that the compiler can vectorise across SIMD lanes.

Why this exists: numba calls the C library's scalar ``sin``/``cos`` unless llvmlite is
built with Intel's SVML (pip's llvmlite is not: ``numba -s`` shows ``SVML State: False``),
so a loop over many walkers that calls ``np.sin`` cannot be vectorised. :func:`sincos` is
the classic fdlibm construction written without branches (Cody–Waite reduction by π/2 in
three parts, the fdlibm kernel polynomials on [−π/4, π/4], quadrant selection by
``select``), so LLVM turns a loop of calls into AVX2/AVX-512 code. Accuracy (tested for
``|x| <= 1e5`` rad): within 2 ulp of the C library's ``sin``/``cos``, plus an absolute
1e-30 per radian of argument from the reduction (it shows only next to the zeros of large
arguments); the walker kernels see ``|x| < 10``. ``benchmarks/bench_walker.py`` measures what it buys.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# 2/π and π/2 split in three 33-bit parts (fdlibm's pio2_1, pio2_2, pio2_3): q·part is
# exact for |q| < 2²⁰, so the reduced argument is accurate to ~1e-30·|q|.
_TWO_OVER_PI = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624871116645580e-21
# fdlibm __kernel_sin / __kernel_cos minimax coefficients on [−π/4, π/4]
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11


@njit(cache=True, inline="always", error_model="numpy")
def sincos(x: float) -> tuple[float, float]:
    """``(sin x, cos x)`` without branches (see the module docstring).

    Parameters
    ----------
    x : float
        Angle (rad), ``|x| <= 1e5`` for the stated accuracy.

    Returns
    -------
    s, c : float
        ``sin(x)`` and ``cos(x)``, each within 2 ulp (plus ``1e-30·|x|`` absolute) of
        the C library's.
    """
    q = np.rint(x * _TWO_OVER_PI)  # nearest quadrant (ties to even), an integer in float
    r = ((x - q * _PIO2_1) - q * _PIO2_2) - q * _PIO2_3
    z = r * r
    s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (
        ((1.0 - w) - hz) + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    )
    n = int(q) & 3
    swap = (n & 1) == 1
    sin_x = c if swap else s
    cos_x = s if swap else c
    if n >= 2:  # a select, not a branch, once vectorised
        sin_x = -sin_x
    if n == 1 or n == 2:
        cos_x = -cos_x
    return sin_x, cos_x
