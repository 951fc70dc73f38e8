"""Compiled adaptive Dormand–Prince 8(5,3) integrator ("DOP853") with dense output and events.

The step, the error estimate and the step-size controller are those of
``scipy.integrate.solve_ivp(method="DOP853")`` (scipy ``_ivp/rk.py``): the same Butcher
tableau (imported from :mod:`scipy.integrate._ivp.dop853_coefficients` at import time,
never copied by hand), the combined 3rd/5th-order error norm, safety factor 0.9, step
factor limited to [0.2, 10], no growth right after a rejection, the minimum step
``10 * |nextafter(t, ±inf) - t|`` and the initial step of scipy's ``select_initial_step``.
Given the same problem and tolerances it takes the same steps as scipy (up to the
floating-point summation order). Output comes from DOP853's 7th-order continuous
extension; steps are *not* forced onto output times.

Notes
-----
How to use it: the caching pattern.

The integrators take the right-hand side (and the event guard) as *first-class function
values* of a fixed signature, ``numba.types.FunctionType``. They are compiled once, with
an explicit signature, for every rhs there is, and cached on disk next to this file.

1. Write the rhs (and guard) as top-level ``@njit(cache=True)`` functions in any module::

       @njit(cache=True)
       def pendulum_rhs(t, y, p, out):   # t float; y, p, out float64[::1]; returns None
           out[0] = y[1]
           out[1] = -p[0] * np.sin(y[0])

       @njit(cache=True)
       def angle_guard(t, y, p):         # -> float; the event is a zero crossing
           return y[0]

2. From Python, pass them to the integrators (or to the coercing wrappers
   :func:`solve_dense` / :func:`solve_to_event`)::

       y, status, n_steps, n_rhs = integrate_dense(pendulum_rhs, 0.0, y0, t_out, p,
                                                   1e-10, 1e-12, 100_000)

   numba converts the dispatcher to a function pointer at the call (compiling, or loading
   from the rhs module's own cache, the rhs for :data:`RHS_SIG`).

3. In other jitted code (batch kernels), take the rhs as an *argument* typed
   :data:`RHS_TYPE` / :data:`GUARD_TYPE` and give the kernel an explicit signature::

       @njit(types.float64[:, ::1](RHS_TYPE, types.float64[:, ::1], VEC, VEC), cache=True)
       def final_states(rhs, params, y0, t_out):
           out = np.empty((params.shape[0], y0.shape[0]))
           for i in range(params.shape[0]):
               y, status, _, _ = integrate_dense(rhs, 0.0, y0, t_out, params[i],
                                                 1e-10, 1e-12, 100_000)
               out[i] = y[-1]
           return out

   and call it from Python with the rhs dispatcher: ``final_states(pendulum_rhs, P, y0, t)``.

Rules (each one was found by measurement, numba 0.68.1)
    * Never use a dispatcher as a *value* inside cached jitted code (e.g.
      ``integrate_dense(pendulum_rhs, ...)`` with ``pendulum_rhs`` a global of the
      kernel): numba lowers a dispatcher constant as a process-specific address ("dynamic
      global"), so the enclosing function silently stops being cached. Pass it in as an
      argument instead (rule 3).
    * Do not give cached kernels a lazily-typed rhs parameter (``@njit(cache=True)``
      without signature, called with a dispatcher): the argument is then typed
      ``types.Dispatcher``, whose pickled form carries a per-process random UUID, so the
      cache never hits and its index grows by one entry per process.
    * Factories building jitted closures over the rhs are not cacheable either: the cache
      key hashes the pickled closure cells, which contain that UUID.
    * Arrays must be float64 and C-contiguous (``VEC`` = ``float64[::1]``), scalars float64
      (``max_steps``, ``direction``: int64). The explicit signatures convert Python scalars
      but reject other arrays; :func:`solve_dense` / :func:`solve_to_event` coerce.
    * ``rhs`` must write every entry of ``out`` and return nothing; ``y`` and ``out`` are
      scratch buffers reused by the integrator, so do not keep references to them.
    * numba's cache does not track dependencies across files: after editing a helper that
      a cached rhs calls in another module, clear that module's ``__pycache__/*.nb[ic]``.
      Editing the rhs itself is safe (the rhs is compiled into its own module's cache and
      called through a pointer, never baked into the integrator's cache).
    * Calls through the pointer cannot be inlined; this costs ~10 ns per rhs evaluation,
      and converting the dispatcher costs ~50-100 µs per call from Python (not per call
      from jitted code).

Conventions
    * ``n`` is the state dimension, ``y`` has shape ``(n,)``; ``p`` is a flat float64
      parameter array handed unchanged to ``rhs`` and ``guard`` (may be empty).
    * ``rtol`` and ``atol`` are scalars; the local error of each component is kept below
      ``atol + rtol * |y_i|`` in scipy's RMS sense.
    * ``max_steps`` bounds the number of *accepted* steps; rejected attempts are not
      counted (they are bounded by the step-size underflow test).
    * ``n_rhs`` counts every call of ``rhs``: 1 at ``t0``, 1 for the initial step size, 12
      per attempted step and 3 per step whose dense output was used.
    * Integration runs forward or backward (the sign of ``t_out[-1] - t0`` or
      ``t_max - t0``); output times must be monotone in that direction.

Status codes
    ``STATUS_EVENT = 1``, ``STATUS_SUCCESS = 0``, ``STATUS_MAX_STEPS = -1``,
    ``STATUS_STEP_UNDERFLOW = -2`` (the step size fell below the minimum step, which is
    also how a non-finite state or derivative ends the integration).

Events
    ``integrate_to_event`` checks the sign of ``guard`` after every accepted step and, in
    the first step and in any step that starts exactly on ``guard == 0``, also at
    ``N_PROBE`` interior points of the dense output. A crossing is rising when the guard
    goes from < 0 to >= 0 and falling when it goes from > 0 to <= 0; ``direction`` selects
    +1 rising, -1 falling, 0 either. It is located on the 7th-order interpolant with
    Brent's method to ``|Δt| <= t_tol + 4 eps |t|``. A crossing at the start is ignored:
    when ``guard(t0, y0) == 0`` the first non-zero sign seen is taken as the initial side,
    and a crossing located within ``t_tol`` of ``t0`` counts as being at ``t0``. So
    restarting from a located event (e.g. after a heel-strike map, where the guard is 0 or
    a rounding error away from it) never re-detects that event. Two crossings between
    consecutive checks cancel and are not seen (as in scipy).

Kernel API (for compiled integrators built on the same method, e.g. the SIMD-lane walker
kernel :mod:`passym.walkers.lanes`)
    The tableau ``A, B, E3, E5`` with ``N_STAGES`` (12) and ``N_STAGES_EXTENDED`` (16),
    ``N_DENSE`` rows of dense-output coefficients; the controller's ``SAFETY``,
    ``MIN_FACTOR``, ``MAX_FACTOR``, ``ERROR_EXPONENT``; ``N_PROBE`` guard samples; and the
    compiled pieces :func:`select_initial_step`, :func:`dense_coefficients`,
    :func:`dense_eval`, :func:`guard_on_interp`, :func:`brent_on_interp`, :func:`all_finite`
    and :func:`sign`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, types
from numpy.typing import ArrayLike, NDArray
from scipy.integrate._ivp import dop853_coefficients as _coef

from .first_class import by_address

__all__ = [
    "A",
    "B",
    "DENSE_SIG",
    "E3",
    "E5",
    "ERROR_EXPONENT",
    "MAX_FACTOR",
    "MIN_FACTOR",
    "N_DENSE",
    "N_PROBE",
    "N_STAGES",
    "N_STAGES_EXTENDED",
    "SAFETY",
    "all_finite",
    "brent_on_interp",
    "dense_coefficients",
    "dense_eval",
    "guard_on_interp",
    "select_initial_step",
    "sign",
    "EVENT_SIG",
    "GUARD_SIG",
    "GUARD_TYPE",
    "RHS_SIG",
    "RHS_TYPE",
    "STATUS_EVENT",
    "STATUS_MAX_STEPS",
    "STATUS_STEP_UNDERFLOW",
    "STATUS_SUCCESS",
    "VEC",
    "integrate_dense",
    "integrate_to_event",
    "solve_dense",
    "solve_to_event",
]

#: Annotations only (numba compiles from the argument types, not from these).
Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

STATUS_EVENT = 1
STATUS_SUCCESS = 0
STATUS_MAX_STEPS = -1
STATUS_STEP_UNDERFLOW = -2

# --- first-class function types and the explicit signatures -------------------------------
VEC = types.float64[::1]  #: float64, 1-D, C-contiguous
RHS_SIG = types.void(types.float64, VEC, VEC, VEC)  #: ``rhs(t, y, p, out) -> None``
GUARD_SIG = types.float64(types.float64, VEC, VEC)  #: ``guard(t, y, p) -> float``
RHS_TYPE = types.FunctionType(RHS_SIG)
GUARD_TYPE = types.FunctionType(GUARD_SIG)
#: ``integrate_dense(rhs, t0, y0, t_out, p, rtol, atol, max_steps)``
DENSE_SIG = types.Tuple(  # type: ignore[no-untyped-call]  # numba's types are partly untyped
    (types.float64[:, ::1], types.int64, types.int64, types.int64)
)(RHS_TYPE, types.float64, VEC, VEC, VEC, types.float64, types.float64, types.int64)
#: ``integrate_to_event(rhs, guard, t0, y0, t_max, p, rtol, atol, max_steps, direction, t_tol)``
EVENT_SIG = types.Tuple(  # type: ignore[no-untyped-call]  # numba's types are partly untyped
    (types.float64, VEC, types.int64, types.int64, types.int64)
)(
    RHS_TYPE,
    GUARD_TYPE,
    types.float64,
    VEC,
    types.float64,
    VEC,
    types.float64,
    types.float64,
    types.int64,
    types.int64,
    types.float64,
)

# --- Butcher tableau, taken from scipy at import time --------------------------------------
# Arrays must be C-contiguous float64: numba freezes such globals into the compiled code as
# constants (a non-contiguous global would become a "dynamic global" and disable caching).
N_STAGES = int(_coef.N_STAGES)  # 12 stages of the 8th-order step
N_STAGES_EXTENDED = int(_coef.N_STAGES_EXTENDED)  # 16 incl. f_new and 3 dense-output stages
A = np.ascontiguousarray(_coef.A[:N_STAGES, :N_STAGES], dtype=np.float64)
B = np.ascontiguousarray(_coef.B, dtype=np.float64)
_C = np.ascontiguousarray(_coef.C[:N_STAGES], dtype=np.float64)
E3 = np.ascontiguousarray(_coef.E3, dtype=np.float64)  # length N_STAGES + 1
E5 = np.ascontiguousarray(_coef.E5, dtype=np.float64)  # length N_STAGES + 1
_D = np.ascontiguousarray(_coef.D, dtype=np.float64)  # (INTERPOLATOR_POWER - 3, 16)
_A_EXTRA = np.ascontiguousarray(_coef.A[N_STAGES + 1 :], dtype=np.float64)  # (3, 16)
_C_EXTRA = np.ascontiguousarray(_coef.C[N_STAGES + 1 :], dtype=np.float64)  # (3,)
N_DENSE = int(_coef.INTERPOLATOR_POWER)  # 7 rows of dense-output coefficients

# --- controller constants, as in scipy's rk.py ---------------------------------------------
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 8.0  # -1 / (error_estimator_order + 1), error order 7

N_PROBE = 8  # interior guard samples in a step that starts on the guard (see Events)
_BRENT_MAXITER = 200
_EPS = float(np.finfo(np.float64).eps)


# =========================================================================================
# single steps
# =========================================================================================
@njit(cache=True)
def _rms(x: Vec, scale: Vec) -> float:
    """RMS norm of ``x / scale``; both of shape ``(n,)``."""
    acc = 0.0
    for i in range(x.shape[0]):
        r = x[i] / scale[i]
        acc += r * r
    return float(np.sqrt(acc / x.shape[0]))


@njit(cache=True)
def select_initial_step(
    rhs: Any,
    t0: float,
    y0: Vec,
    f0: Vec,
    p: Vec,
    t_bound: float,
    direction: float,
    rtol: float,
    atol: float,
    y1: Vec,
    f1: Vec,
) -> float:
    """Initial step size, scipy's ``select_initial_step`` (Hairer, Nørsett & Wanner II.4).

    Parameters
    ----------
    rhs : :data:`RHS_TYPE`, ``rhs(t, y, p, out) -> None``.
    t0, t_bound : float
        Start and end of the integration interval.
    y0, f0 : ndarray, shape (n,)
        State and derivative at ``t0``.
    p : ndarray
        Parameters passed to ``rhs``.
    direction : float
        +1.0 or -1.0.
    rtol, atol : float
        Tolerances.
    y1, f1 : ndarray, shape (n,)
        Scratch buffers (overwritten).

    Returns
    -------
    h_abs : float
        Suggested absolute step size (``0.0`` for an empty interval).
    """
    n = y0.shape[0]
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = np.empty(n)
    for i in range(n):
        scale[i] = atol + abs(y0[i]) * rtol
    d0 = _rms(y0, scale)
    d1 = _rms(f0, scale)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, interval)
    for i in range(n):
        y1[i] = y0[i] + h0 * direction * f0[i]
    rhs(t0 + h0 * direction, y1, p, f1)
    for i in range(n):
        y1[i] = f1[i] - f0[i]  # reuse y1 for the difference
    d2 = _rms(y1, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, interval)


@njit(cache=True)
def _rk_step(
    rhs: Any, t: float, y: Vec, h: float, p: Vec, K: Mat, y_stage: Vec, y_new: Vec
) -> None:
    """One explicit DOP853 step of size ``h`` from ``(t, y)``.

    Parameters
    ----------
    K : ndarray, shape (16, n)
        Stage derivatives. On entry ``K[0] = f(t, y)``; on exit rows 0..11 hold the stages
        and ``K[12] = f(t + h, y_new)``. Rows 13..15 are left for the dense output.
    y_stage : ndarray, shape (n,)
        Scratch buffer.
    y_new : ndarray, shape (n,)
        Receives the 8th-order solution at ``t + h``.
    """
    n = y.shape[0]
    for s in range(1, N_STAGES):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += K[j, i] * A[s, j]
            y_stage[i] = y[i] + acc * h
        rhs(t + _C[s] * h, y_stage, p, K[s])
    for i in range(n):
        acc = 0.0
        for j in range(N_STAGES):
            acc += K[j, i] * B[j]
        y_new[i] = y[i] + h * acc
    rhs(t + h, y_new, p, K[N_STAGES])


@njit(cache=True)
def _error_norm(K: Mat, h: float, y: Vec, y_new: Vec, rtol: float, atol: float) -> float:
    """scipy's DOP853 error norm: 5th-order estimate corrected by the 3rd-order one.

    Returns ``|h| * |e5|^2 / sqrt((|e5|^2 + 0.01 |e3|^2) * n)`` with both estimates scaled
    by ``atol + rtol * max(|y|, |y_new|)``; NaN or inf signal a non-finite state.
    """
    n = y.shape[0]
    e5_sq = 0.0
    e3_sq = 0.0
    for i in range(n):
        scale = atol + max(abs(y[i]), abs(y_new[i])) * rtol
        e5 = 0.0
        e3 = 0.0
        for j in range(N_STAGES + 1):
            e5 += K[j, i] * E5[j]
            e3 += K[j, i] * E3[j]
        e5 /= scale
        e3 /= scale
        e5_sq += e5 * e5
        e3_sq += e3 * e3
    if e5_sq == 0.0 and e3_sq == 0.0:
        return 0.0
    return float(abs(h) * e5_sq / np.sqrt((e5_sq + 0.01 * e3_sq) * n))


@njit(cache=True)
def all_finite(x: Vec) -> bool:
    """Whether every entry of ``x`` is finite.

    Parameters
    ----------
    x : numpy.ndarray, shape (n,)
        The array.

    Returns
    -------
    bool
        True when no entry is NaN or infinite.
    """
    for i in range(x.shape[0]):
        if not np.isfinite(x[i]):
            return False
    return True


@njit(cache=True)
def _adaptive_step(
    rhs: Any,
    t: float,
    y: Vec,
    h_abs: float,
    t_bound: float,
    direction: float,
    p: Vec,
    rtol: float,
    atol: float,
    K: Mat,
    y_stage: Vec,
    y_new: Vec,
) -> tuple[bool, float, float, int]:
    """Advance by one *accepted* step, retrying with smaller steps as scipy does.

    Parameters
    ----------
    t, y : float, ndarray (n,)
        Current time and state; ``K[0]`` must hold ``f(t, y)``.
    h_abs : float
        Proposed absolute step size.
    t_bound : float
        The step is clipped so as not to pass ``t_bound``.
    direction : float
        +1.0 or -1.0.
    K, y_stage, y_new : ndarray
        See :func:`_rk_step`; on success ``y_new`` and ``K`` describe the accepted step.

    Returns
    -------
    ok : bool
        False on step-size underflow (also caused by a non-finite state).
    t_new : float
        End of the accepted step.
    h_abs_next : float
        Step size proposed for the next step.
    n_rhs : int
        Number of ``rhs`` evaluations spent.
    """
    min_step = 10.0 * abs(np.nextafter(t, direction * np.inf) - t)
    if h_abs < min_step:
        h_abs = min_step
    rejected = False
    n_rhs = 0
    while True:
        if h_abs < min_step:
            return False, t, h_abs, n_rhs
        t_new = t + h_abs * direction
        if direction * (t_new - t_bound) > 0.0:
            t_new = t_bound
        h = t_new - t
        h_abs = abs(h)
        _rk_step(rhs, t, y, h, p, K, y_stage, y_new)
        n_rhs += N_STAGES
        err = _error_norm(K, h, y, y_new, rtol, atol)
        finite = np.isfinite(err) and all_finite(y_new) and all_finite(K[N_STAGES])
        if finite and err < 1.0:
            if err == 0.0:
                factor = MAX_FACTOR
            else:
                factor = min(MAX_FACTOR, SAFETY * err**ERROR_EXPONENT)
            if rejected:
                factor = min(1.0, factor)
            return True, t_new, h_abs * factor, n_rhs
        if finite:
            h_abs *= max(MIN_FACTOR, SAFETY * err**ERROR_EXPONENT)
        else:  # NaN/inf: shrink by the minimum factor (scipy: max(0.2, nan) is 0.2)
            h_abs *= MIN_FACTOR
        rejected = True


# =========================================================================================
# dense output
# =========================================================================================
@njit(cache=True)
def dense_coefficients(
    rhs: Any,
    t_old: float,
    h: float,
    y_old: Vec,
    y_new: Vec,
    p: Vec,
    K: Mat,
    F: Mat,
    y_stage: Vec,
) -> int:
    """Extra stages and coefficients of the 7th-order continuous extension of a step.

    Parameters
    ----------
    rhs : RHS_TYPE
        The right-hand side ``rhs(t, y, p, out)``, with its parameters ``p``.
    p : numpy.ndarray
        Parameters handed to ``rhs``.
    t_old, h : float
        Start and signed size of the accepted step.
    y_old, y_new : ndarray, shape (n,)
        States at ``t_old`` and ``t_old + h``.
    K : ndarray, shape (16, n)
        Stages of the step (rows 0..12); rows 13..15 are filled here.
    F : ndarray, shape (7, n)
        Receives the interpolation coefficients (as scipy's ``Dop853DenseOutput.F``).
    y_stage : ndarray, shape (n,)
        Scratch buffer.

    Returns
    -------
    n_rhs : int
        Number of ``rhs`` evaluations (3).
    """
    n = y_old.shape[0]
    for k in range(_A_EXTRA.shape[0]):
        s = N_STAGES + 1 + k
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += K[j, i] * _A_EXTRA[k, j]
            y_stage[i] = y_old[i] + acc * h
        rhs(t_old + _C_EXTRA[k] * h, y_stage, p, K[s])
    for i in range(n):
        dy = y_new[i] - y_old[i]
        F[0, i] = dy
        F[1, i] = h * K[0, i] - dy
        F[2, i] = 2.0 * dy - h * (K[N_STAGES, i] + K[0, i])
        for r in range(_D.shape[0]):
            acc = 0.0
            for j in range(N_STAGES_EXTENDED):
                acc += _D[r, j] * K[j, i]
            F[3 + r, i] = h * acc
    return int(_A_EXTRA.shape[0])


@njit(cache=True)
def dense_eval(F: Mat, y_old: Vec, t_old: float, h: float, t: float, out: Vec) -> None:
    """Evaluate the continuous extension of a step at time ``t`` into ``out``.

    Parameters
    ----------
    F : numpy.ndarray, shape (7, n)
        The step's interpolation coefficients (:func:`dense_coefficients`).
    y_old : numpy.ndarray, shape (n,)
        State at the start of the step.
    t_old, h : float
        Start and signed size of the step.
    t : float
        Time within the step.
    out : numpy.ndarray, shape (n,)
        Receives ``y(t)``.
    """
    x = (t - t_old) / h
    for i in range(y_old.shape[0]):
        acc = 0.0
        for k in range(N_DENSE):
            acc += F[N_DENSE - 1 - k, i]
            if k % 2 == 0:
                acc *= x
            else:
                acc *= 1.0 - x
        out[i] = acc + y_old[i]


# =========================================================================================
# integrate to output times
# =========================================================================================
@njit(DENSE_SIG, cache=True)
def integrate_dense(
    rhs: Any,
    t0: float,
    y0: Vec,
    t_out: Vec,
    p: Vec,
    rtol: float,
    atol: float,
    max_steps: int,
) -> tuple[Mat, int, int, int]:
    """Integrate ``y' = rhs(t, y, p)`` and sample the dense output at ``t_out``.

    Parameters
    ----------
    rhs : :data:`RHS_TYPE`, ``rhs(t, y, p, out) -> None``
        Writes ``dy/dt`` at ``(t, y)`` into ``out``; a ``@njit`` dispatcher from Python.
    t0 : float
        Initial time.
    y0 : ndarray, shape (n,)
        Initial state (float64).
    t_out : ndarray, shape (m,)
        Output times, monotone in the integration direction; ``t_out[0]`` may equal
        ``t0``. Integration stops at ``t_out[-1]``.
    p : ndarray
        Flat float64 parameter array passed to ``rhs``.
    rtol, atol : float
        Relative and absolute tolerance.
    max_steps : int
        Maximum number of accepted steps.

    Returns
    -------
    y_out : ndarray, shape (m, n)
        State at each output time; rows not reached are NaN.
    status : int
        0 success, -1 ``max_steps`` exceeded, -2 step-size underflow or non-finite state.
    n_steps : int
        Accepted steps.
    n_rhs : int
        Evaluations of ``rhs``.
    """
    n = y0.shape[0]
    m = t_out.shape[0]
    y_out = np.full((m, n), np.nan)
    if m == 0:
        return y_out, STATUS_SUCCESS, 0, 0
    t_end = t_out[m - 1]
    direction = 1.0 if t_end >= t0 else -1.0
    for k in range(m):
        if direction * (t_out[k] - t0) < 0.0 or (
            k > 0 and direction * (t_out[k] - t_out[k - 1]) < 0.0
        ):
            raise ValueError("t_out must be monotone in the direction of integration from t0")

    K = np.empty((N_STAGES_EXTENDED, n))
    F = np.empty((N_DENSE, n))
    y = y0.copy()
    y_new = np.empty(n)
    y_stage = np.empty(n)
    y_tmp = np.empty(n)

    k = 0  # next output row
    while k < m and t_out[k] == t0:
        y_out[k] = y0
        k += 1
    if k == m:
        return y_out, STATUS_SUCCESS, 0, 0

    rhs(t0, y, p, K[0])
    n_rhs = 1
    if not all_finite(K[0]):
        return y_out, STATUS_STEP_UNDERFLOW, 0, n_rhs
    h_abs = select_initial_step(rhs, t0, y, K[0], p, t_end, direction, rtol, atol, y_stage, y_tmp)
    n_rhs += 1

    t = t0
    n_steps = 0
    while k < m:
        if n_steps >= max_steps:
            return y_out, STATUS_MAX_STEPS, n_steps, n_rhs
        ok, t_new, h_abs, nr = _adaptive_step(
            rhs, t, y, h_abs, t_end, direction, p, rtol, atol, K, y_stage, y_new
        )
        n_rhs += nr
        if not ok:
            return y_out, STATUS_STEP_UNDERFLOW, n_steps, n_rhs
        n_steps += 1
        h = t_new - t
        if direction * (t_out[k] - t_new) <= 0.0:  # this step covers output times
            n_rhs += dense_coefficients(rhs, t, h, y, y_new, p, K, F, y_stage)
            while k < m and direction * (t_out[k] - t_new) <= 0.0:
                if t_out[k] == t_new:
                    y_out[k] = y_new
                else:
                    dense_eval(F, y, t, h, t_out[k], y_out[k])
                k += 1
        t = t_new
        y[:] = y_new
        K[0] = K[N_STAGES]  # FSAL: f(t_new, y_new)
    return y_out, STATUS_SUCCESS, n_steps, n_rhs


# =========================================================================================
# events
# =========================================================================================
@njit(cache=True)
def guard_on_interp(
    guard: Any, t: float, F: Mat, y_old: Vec, t_old: float, h: float, p: Vec, y_buf: Vec
) -> float:
    """``guard(t, y(t), p)`` with ``y(t)`` from the continuous extension of the step.

    Parameters
    ----------
    guard : GUARD_TYPE
        The event guard, with its parameters ``p``.
    t : float
        Time within the step.
    F : numpy.ndarray, shape (7, n)
        The step's interpolation coefficients (:func:`dense_coefficients`).
    y_old : numpy.ndarray, shape (n,)
        State at the start of the step.
    t_old, h : float
        Start and signed size of the step.
    p : numpy.ndarray
        Parameters handed to ``guard``.
    y_buf : numpy.ndarray, shape (n,)
        Scratch buffer for ``y(t)``.

    Returns
    -------
    float
        The guard's value.
    """
    dense_eval(F, y_old, t_old, h, t, y_buf)
    return float(guard(t, y_buf, p))


@njit(cache=True)
def brent_on_interp(
    guard: Any,
    ta: float,
    ga: float,
    tb: float,
    gb: float,
    t_tol: float,
    F: Mat,
    y_old: Vec,
    t_old: float,
    h: float,
    p: Vec,
    y_buf: Vec,
) -> float:
    """Root of the guard on the interpolant in ``[ta, tb]`` (``ga``, ``gb`` of opposite sign).

    Brent's method as in scipy's ``brentq`` (C implementation), with absolute tolerance
    ``t_tol`` and relative tolerance ``4 eps``: the returned time is within
    ``t_tol + 4 eps |t|`` of a sign change of the interpolated guard.

    Parameters
    ----------
    guard : GUARD_TYPE
        The event guard, with its parameters ``p``.
    ta, ga, tb, gb : float
        The bracket's ends and the guard's values there.
    t_tol : float
        Absolute time tolerance (s).
    F : numpy.ndarray, shape (7, n)
        The step's interpolation coefficients (:func:`dense_coefficients`).
    y_old : numpy.ndarray, shape (n,)
        State at the start of the step.
    t_old, h : float
        Start and signed size of the step.
    p : numpy.ndarray
        Parameters handed to ``guard``.
    y_buf : numpy.ndarray, shape (n,)
        Scratch buffer.

    Returns
    -------
    float
        The located crossing time.
    """
    rtol = 4.0 * _EPS
    xpre, xcur, fpre, fcur = ta, tb, ga, gb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    for _ in range(_BRENT_MAXITER):
        if fpre != 0.0 and fcur != 0.0 and (np.signbit(fpre) != np.signbit(fcur)):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (t_tol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic interpolation
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0.0 else -delta
        fcur = guard_on_interp(guard, xcur, F, y_old, t_old, h, p, y_buf)
    return xcur


@njit(cache=True)
def sign(x: float) -> int:
    """The sign of ``x``.

    Parameters
    ----------
    x : float
        A number.

    Returns
    -------
    int
        -1, 0 or +1 (0 only for an exact zero).
    """
    if x > 0.0:
        return 1
    if x < 0.0:
        return -1
    return 0


@njit(EVENT_SIG, cache=True)
def integrate_to_event(
    rhs: Any,
    guard: Any,
    t0: float,
    y0: Vec,
    t_max: float,
    p: Vec,
    rtol: float,
    atol: float,
    max_steps: int,
    direction: int,
    t_tol: float,
) -> tuple[float, Vec, int, int, int]:
    """Integrate ``y' = rhs(t, y, p)`` until ``guard(t, y, p)`` crosses zero.

    Parameters
    ----------
    rhs : :data:`RHS_TYPE`, ``rhs(t, y, p, out) -> None``
        Right-hand side, see :func:`integrate_dense`.
    guard : :data:`GUARD_TYPE`, ``guard(t, y, p) -> float``
        Event function; the event is a zero crossing.
    t0 : float
        Initial time.
    y0 : ndarray, shape (n,)
        Initial state.
    t_max : float
        Final time if no event occurs (may be below ``t0`` for backward integration).
    p : ndarray
        Flat float64 parameters passed to ``rhs`` and ``guard``.
    rtol, atol : float
        Tolerances.
    max_steps : int
        Maximum number of accepted steps.
    direction : int
        +1 rising crossings only (``guard`` from < 0 to >= 0), -1 falling only, 0 either.
    t_tol : float
        Absolute tolerance on the event time (e.g. 1e-12). Crossings located within
        ``t_tol`` of ``t0``, and a guard that is exactly 0 at ``t0``, are ignored.

    Returns
    -------
    t_event : float
        Event time (status 1), ``t_max`` (status 0), or the last time reached (status < 0).
    y_event : ndarray, shape (n,)
        State at ``t_event`` (from the 7th-order interpolant for an event).
    status : int
        1 event found, 0 reached ``t_max`` without event, -1 ``max_steps`` exceeded,
        -2 step-size underflow or non-finite state.
    n_steps : int
        Accepted steps.
    n_rhs : int
        Evaluations of ``rhs``.
    """
    n = y0.shape[0]
    dir_t = 1.0 if t_max >= t0 else -1.0
    K = np.empty((N_STAGES_EXTENDED, n))
    F = np.empty((N_DENSE, n))
    y = y0.copy()
    y_new = np.empty(n)
    y_stage = np.empty(n)
    y_buf = np.empty(n)
    if t_max == t0:
        return t0, y, STATUS_SUCCESS, 0, 0

    rhs(t0, y, p, K[0])
    n_rhs = 1
    if not all_finite(K[0]):
        return t0, y, STATUS_STEP_UNDERFLOW, 0, n_rhs
    h_abs = select_initial_step(rhs, t0, y, K[0], p, t_max, dir_t, rtol, atol, y_stage, y_buf)
    n_rhs += 1

    g_prev = guard(t0, y, p)
    side = sign(g_prev)  # last non-zero sign seen; 0 = not yet known
    t = t0
    n_steps = 0
    while True:
        if n_steps >= max_steps:
            return t, y, STATUS_MAX_STEPS, n_steps, n_rhs
        ok, t_new, h_abs, nr = _adaptive_step(
            rhs, t, y, h_abs, t_max, dir_t, p, rtol, atol, K, y_stage, y_new
        )
        n_rhs += nr
        if not ok:
            return t, y, STATUS_STEP_UNDERFLOW, n_steps, n_rhs
        n_steps += 1
        h = t_new - t
        probe = n_steps == 1 or g_prev == 0.0
        dense_ready = False
        if probe:
            n_rhs += dense_coefficients(rhs, t, h, y, y_new, p, K, F, y_stage)
            dense_ready = True
        # scan the samples t_a < t_c of this step for the first qualifying sign change
        t_a = t
        g_a = g_prev
        n_samples = N_PROBE + 1 if probe else 1
        for i in range(1, n_samples + 1):
            if i == n_samples:
                t_c = t_new
                g_c = guard(t_new, y_new, p)
            else:
                t_c = t + h * (i / n_samples)
                g_c = guard_on_interp(guard, t_c, F, y, t, h, p, y_buf)
            s_c = sign(g_c)
            if side != 0 and s_c != side:  # crossed (or reached) zero
                rising = side < 0
                if direction == 0 or (direction > 0) == rising:
                    if s_c == 0:
                        t_ev = t_c
                    else:
                        if not dense_ready:
                            n_rhs += dense_coefficients(rhs, t, h, y, y_new, p, K, F, y_stage)
                            dense_ready = True
                        t_ev = brent_on_interp(
                            guard, t_a, g_a, t_c, g_c, t_tol, F, y, t, h, p, y_buf
                        )
                    if dir_t * (t_ev - t0) > t_tol:  # a genuine crossing, not the start
                        if t_ev == t_new:
                            y_buf[:] = y_new
                        else:
                            dense_eval(F, y, t, h, t_ev, y_buf)
                        return t_ev, y_buf, STATUS_EVENT, n_steps, n_rhs
            if s_c != 0:
                side = s_c
            t_a = t_c
            g_a = g_c
        g_prev = g_a
        t = t_new
        y[:] = y_new
        K[0] = K[N_STAGES]
        if t == t_max:
            return t, y, STATUS_SUCCESS, n_steps, n_rhs


# =========================================================================================
# Python-friendly wrappers
# =========================================================================================
def _as_f64(a: ArrayLike, name: str) -> Vec:
    """Flat, C-contiguous float64 copy-if-needed of ``a``."""
    arr = np.ascontiguousarray(np.asarray(a, dtype=np.float64).reshape(-1))
    if name == "y0" and arr.size == 0:
        raise ValueError("y0 must have at least one component")
    return arr


def solve_dense(
    rhs: Any,
    t0: float,
    y0: ArrayLike,
    t_out: ArrayLike,
    p: ArrayLike | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_steps: int = 100_000,
) -> tuple[Mat, int, int, int]:
    """Python wrapper of :func:`integrate_dense` that coerces argument types.

    Coercing keeps one compiled specialisation per ``rhs`` (float64, C-contiguous arrays,
    float scalars, int ``max_steps``). Returns ``(y_out, status, n_steps, n_rhs)`` exactly
    as :func:`integrate_dense`; ``p=None`` passes an empty parameter array.

    Parameters
    ----------
    rhs : numba dispatcher of signature :data:`RHS_SIG`
        ``rhs(t, y, p, out) -> None`` writing ``dy/dt`` into ``out`` (an ``@njit``
        function; see the module docstring for the caching pattern).
    t0 : float
        Initial time (in the time unit of ``rhs``, s for every passym model).
    y0 : array_like, shape (n,)
        Initial state; flattened and converted to float64.
    t_out : array_like, shape (m,)
        Output times, monotone in the integration direction; integration stops at
        ``t_out[-1]``.
    p : array_like or None, default None
        Flat parameter array handed to ``rhs`` unchanged; ``None`` for none.
    rtol, atol : float, default 1e-8, 1e-10
        Relative and absolute tolerance (``atol`` in the units of ``y``).
    max_steps : int, default 100_000
        Maximum number of accepted steps.

    Returns
    -------
    y_out : numpy.ndarray, shape (m, n)
        State at each output time; rows not reached are NaN.
    status : int
        :data:`STATUS_SUCCESS` (0), :data:`STATUS_MAX_STEPS` (-1) or
        :data:`STATUS_STEP_UNDERFLOW` (-2, also a non-finite state).
    n_steps : int
        Accepted steps.
    n_rhs : int
        Evaluations of ``rhs``.

    Raises
    ------
    ValueError
        When ``y0`` is empty or ``t_out`` is not monotone in the direction of integration.
    """
    p_arr = np.zeros(0) if p is None else _as_f64(p, "p")
    return integrate_dense(
        by_address(rhs, RHS_SIG),
        float(t0),
        _as_f64(y0, "y0"),
        _as_f64(t_out, "t_out"),
        p_arr,
        float(rtol),
        float(atol),
        int(max_steps),
    )


def solve_to_event(
    rhs: Any,
    guard: Any,
    t0: float,
    y0: ArrayLike,
    t_max: float,
    p: ArrayLike | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_steps: int = 100_000,
    direction: int = 0,
    t_tol: float = 1e-12,
) -> tuple[float, Vec, int, int, int]:
    """Python wrapper of :func:`integrate_to_event` that coerces argument types.

    Returns ``(t_event, y_event, status, n_steps, n_rhs)`` exactly as
    :func:`integrate_to_event`; ``p=None`` passes an empty parameter array.

    Parameters
    ----------
    rhs : numba dispatcher of signature :data:`RHS_SIG`
        ``rhs(t, y, p, out) -> None`` writing ``dy/dt`` into ``out``.
    guard : numba dispatcher of signature :data:`GUARD_SIG`
        ``guard(t, y, p) -> float``; the event is a zero crossing of it.
    t0 : float
        Initial time (s for every passym model).
    y0 : array_like, shape (n,)
        Initial state; flattened and converted to float64.
    t_max : float
        Final time if no event occurs (below ``t0`` integrates backward).
    p : array_like or None, default None
        Flat parameter array handed to ``rhs`` and ``guard``; ``None`` for none.
    rtol, atol : float, default 1e-8, 1e-10
        Relative and absolute tolerance (``atol`` in the units of ``y``).
    max_steps : int, default 100_000
        Maximum number of accepted steps.
    direction : int, default 0
        +1 rising crossings only (``guard`` from < 0 to >= 0), -1 falling only, 0 either.
    t_tol : float, default 1e-12
        Absolute tolerance on the event time; crossings within ``t_tol`` of ``t0`` are
        ignored (see the module docstring, "Events").

    Returns
    -------
    t_event : float
        Event time (status 1), ``t_max`` (status 0), or the last time reached (status < 0).
    y_event : numpy.ndarray, shape (n,)
        State at ``t_event``.
    status : int
        :data:`STATUS_EVENT` (1), :data:`STATUS_SUCCESS` (0), :data:`STATUS_MAX_STEPS` (-1)
        or :data:`STATUS_STEP_UNDERFLOW` (-2).
    n_steps : int
        Accepted steps.
    n_rhs : int
        Evaluations of ``rhs``.
    """
    p_arr = np.zeros(0) if p is None else _as_f64(p, "p")
    return integrate_to_event(
        by_address(rhs, RHS_SIG),
        by_address(guard, GUARD_SIG),
        float(t0),
        _as_f64(y0, "y0"),
        float(t_max),
        p_arr,
        float(rtol),
        float(atol),
        int(max_steps),
        int(direction),
        float(t_tol),
    )
