"""The brute-force bifurcation diagram of a walker over slopes (Goswami, Thuilot & Espiau
1998).

Bifurcation diagram (:func:`bifurcation_diagram`)
    At each slope the return map is simply iterated: ``n_transient`` steps from the previous
    slope's attractor (the first from the continuation's gait), then the next ``n_record``
    step lengths and post-impact stance angles are recorded. One value per slope is a
    period-one gait, two a period-two gait, many chaos (or a slow transient); a walker that
    falls leaves the slope empty and the next slope starts again from the last attractor.

Slopes are in rad inside; CSV rows carry ``slope_deg``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import cycle as cyc
from .batch import run_batch
from .continuation import Progress, at_slope
from .model import LEFT, RIGHT, Walker


# =========================================================================================
# brute-force bifurcation diagram
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Diagram:
    """Iterated-map bifurcation diagram: ``lengths``, ``phi_st`` (post-impact stance angle,
    rad), ``times`` and ``stance`` (0 left, 1 right) of ``n_record`` steps after
    ``n_transient`` steps, one row per slope (NaN where the walker fell).

    Attributes
    ----------
    slopes : numpy.ndarray, shape (n,)
        Slope angles (rad).
    lengths : numpy.ndarray, shape (n, n_record)
        Recorded step lengths (m).
    phi_st : numpy.ndarray, shape (n, n_record)
        Post-impact stance angle at the start of each recorded step (rad, from the slope
        normal).
    times : numpy.ndarray, shape (n, n_record)
        Recorded step times (s).
    stance : numpy.ndarray of int, shape (n, n_record)
        Stance leg of each recorded step: 0 left, 1 right, −1 where the walker fell.
    fell : numpy.ndarray of bool, shape (n,)
        True where no start at that slope walked all ``n_transient + n_record`` steps
        (each fell, or was off the section).
    n_transient : int
        Steps walked before recording began.
    """

    slopes: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    phi_st: npt.NDArray[np.float64]
    times: npt.NDArray[np.float64]
    stance: npt.NDArray[np.int_]
    fell: npt.NDArray[np.bool_]
    n_transient: int

    def distinct(self, tol: float = 1e-6) -> npt.NDArray[np.int_]:
        """Number of distinct recorded step lengths per slope (the apparent period;
        0 where the walker fell).

        Parameters
        ----------
        tol : float
            Sorted step lengths further apart than this (m) count as distinct.

        Returns
        -------
        numpy.ndarray of int, shape (n,)
            The number of distinct step lengths at each slope.
        """
        out = np.zeros(len(self.slopes), dtype=int)
        for i, row in enumerate(self.lengths):
            v = np.sort(row[np.isfinite(row)])
            if v.size:
                out[i] = 1 + int(np.sum(np.diff(v) > tol))
        return out

    def rows(self) -> list[dict[str, Any]]:
        """CSV rows, one per slope and recorded step.

        Returns
        -------
        list of dict
            Per slope and step: ``slope_deg`` (deg), ``slope_rad`` (rad), ``step`` (1-based
            index among the recorded steps), ``stance`` (``"left"``, ``"right"`` or ``""``
            after a fall), ``step_length_m`` (m), ``step_time_s`` (s), ``phi_st_rad`` (rad)
            and ``fell`` (bool).
        """
        out = []
        for i, s in enumerate(self.slopes):
            for k in range(self.lengths.shape[1]):
                out.append(
                    {
                        "slope_deg": math.degrees(s),
                        "slope_rad": float(s),
                        "step": k + 1,
                        "stance": ("left", "right", "")[int(self.stance[i, k])]
                        if self.stance[i, k] in (0, 1)
                        else "",
                        "step_length_m": float(self.lengths[i, k]),
                        "step_time_s": float(self.times[i, k]),
                        "phi_st_rad": float(self.phi_st[i, k]),
                        "fell": bool(self.fell[i]),
                    }
                )
        return out


def bifurcation_diagram(
    walker: Walker,
    slopes: npt.ArrayLike,
    x0: npt.ArrayLike,
    *,
    stance: str = LEFT,
    n_transient: int = 150,
    n_record: int = 32,
    rtol: float = 1e-10,
    progress: Progress | None = None,
    restarts: dict[int, npt.NDArray[np.float64]] | None = None,
) -> Diagram:
    """Iterate the step map at each of ``slopes`` (see the module docstring).

    ``x0``: section point (φ_st, φ̇_st, φ̇_sw) to start from at ``slopes[0]``, on ``stance``.
    ``restarts``: optional section points by slope index, used when the walk from the
    previous attractor falls (e.g. the continuation's gait there).

    Parameters
    ----------
    walker : Walker
        The walker (its own slope is replaced by each of ``slopes``).
    slopes : array_like, shape (n,)
        Slope angles (rad), in the order to walk them (flattened).
    x0 : array_like, shape (3,)
        Section point φ_st (rad), φ̇_st, φ̇_sw (rad/s) to start from at ``slopes[0]``.
    stance : str
        Stance leg of the first step, ``"left"`` or ``"right"``; also the stance leg of
        the ``restarts``.
    n_transient : int
        Steps walked at each slope before recording.
    n_record : int
        Steps recorded at each slope.
    rtol : float
        Relative tolerance of the integrator.
    progress : callable or None
        ``progress(done, total)``, called after each slope.
    restarts : dict of int to numpy.ndarray, shape (3,), or None
        Section points by slope index (on ``stance``), tried when the walk from the previous
        attractor falls.

    Returns
    -------
    Diagram
        The recorded steps at each slope.
    """
    slopes = np.asarray(slopes, dtype=float).ravel()
    n = slopes.size
    K = n_transient + n_record
    Ls = np.full((n, n_record), np.nan)
    Ph = np.full((n, n_record), np.nan)
    Ts = np.full((n, n_record), np.nan)
    St = np.full((n, n_record), -1, dtype=int)
    fell = np.zeros(n, dtype=bool)
    x, side = np.asarray(x0, dtype=float), stance
    for i, s in enumerate(slopes):
        w = at_slope(walker, s)
        starts = [(x, side)]
        if restarts and i in restarts and np.all(np.isfinite(restarts[i])):
            starts.append((np.asarray(restarts[i], dtype=float), stance))
        for xs, ss in starts:
            sec = cyc.section(w, 1 if w.is_symmetric else 2, ss)
            y0 = sec.to_state(xs)
            if not np.all(np.isfinite(y0)):
                continue
            r = run_batch(
                sec.packed, y0, stance=ss, steps=K, rtol=rtol, t_max=cyc.step_time_limit(sec)
            )
            if r.n_done[0] == K:
                Ls[i] = r.length[0, n_transient:]
                Ts[i] = r.time[0, n_transient:]
                St[i] = r.stance[0, n_transient:]
                # the stance angle at the start of each recorded step
                ys = (
                    r.y_next[0, n_transient - 1 : K - 1]
                    if n_transient > 0
                    else np.vstack([y0, r.y_next[0, : K - 1]])
                )
                Ph[i] = sec.to_x(ys)[:, 0]
                x = sec.to_x(r.y_next[0, K - 1])[0]
                side = (LEFT, RIGHT)[(({LEFT: 0, RIGHT: 1}[ss]) + K) % 2]
                break
        else:
            fell[i] = True
        if progress:
            progress(i + 1, n)
    return Diagram(slopes, Ls, Ph, Ts, St, fell, n_transient)
