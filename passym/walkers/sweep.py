"""Gaits over a range of slopes: continuation with Floquet multipliers, the first period
doubling, and the brute-force bifurcation diagram (Goswami, Thuilot & Espiau 1998).

Continuation (:func:`continue_cycle`)
    The gait at the first slope (found by :func:`passym.walkers.cycle.find_cycles`, the most
    stable one, unless given) is followed slope by slope with Newton's method, the guess
    extrapolated linearly from the two previous solutions. Each point records the gait and its
    Floquet multipliers; the continuation stops where Newton fails. The first *period
    doubling* is where a real multiplier crosses −1 between two neighbouring slopes; its
    slope is interpolated linearly in the multiplier. The period-one gait continues past it
    (unstable), so the curve of multipliers shows the crossing.

Bifurcation diagram (:func:`bifurcation_diagram`)
    At each slope the return map is simply iterated: ``n_transient`` steps from the previous
    slope's attractor (the first from the continuation's gait), then the next ``n_record``
    step lengths and post-impact stance angles are recorded. One value per slope is a
    period-one gait, two a period-two gait, many chaos (or a slow transient); a walker that
    falls leaves the slope empty and the next slope starts again from the last attractor.

Slopes are in rad inside; CSV rows carry ``slope_deg``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from typing_extensions import override

from ..core.results import Result
from . import cycle as cyc
from .batch import run_batch
from .model import LEFT, RIGHT, Walker

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Continuation",
    "Diagram",
    "SweepResult",
    "bifurcation_diagram",
    "continue_cycle",
    "sweep",
]

Progress = Callable[[int, int], None]


def at_slope(walker: Walker, slope: float) -> Walker:
    """``walker`` on another slope (rad).

    Parameters
    ----------
    walker : Walker
        The walker.
    slope : float
        The new slope angle (rad).

    Returns
    -------
    Walker
        A copy of ``walker`` with ``slope`` replaced.
    """
    return dataclasses.replace(walker, slope=float(slope))


# =========================================================================================
# continuation
# =========================================================================================
@dataclass(frozen=True, eq=False)
class Continuation:
    """A gait followed over ``slopes`` (rad). Arrays have one row per slope (NaN after the
    continuation was lost): ``x`` (n, 3) section points (φ_st, φ̇_st, φ̇_sw), ``lengths`` and
    ``times`` (n, period) of each step, ``floquet`` (n, 3) complex multipliers (largest
    modulus first).

    Attributes
    ----------
    walker : Walker
        The walker (its own slope is ignored; each row uses ``slopes[i]``).
    period : int
        Steps per return of the gait followed.
    slopes : numpy.ndarray, shape (n,)
        Slope angles (rad).
    x : numpy.ndarray, shape (n, 3)
        Section point of the gait at each slope: φ_st (rad), φ̇_st, φ̇_sw (rad/s); NaN
        after the continuation was lost.
    lengths : numpy.ndarray, shape (n, period)
        Step lengths (m).
    times : numpy.ndarray, shape (n, period)
        Step times (s).
    floquet : numpy.ndarray of complex, shape (n, 3)
        Floquet multipliers, largest modulus first.
    message : str
        What the continuation did (how far it followed the gait, and why it stopped).
    cycles : list of passym.walkers.cycle.Cycle
        The gait at each slope reached, if kept (``keep_cycles``); empty otherwise.
    """

    walker: Walker
    period: int
    slopes: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    times: npt.NDArray[np.float64]
    floquet: npt.NDArray[np.complex128]
    message: str
    cycles: list[cyc.Cycle] = field(default_factory=list, repr=False)

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """Slopes where the gait was found.

        Returns
        -------
        numpy.ndarray of bool, shape (n,)
            True where the row holds a gait (finite section point).
        """
        ok: npt.NDArray[np.bool_] = np.all(np.isfinite(self.x), axis=1)
        return ok

    @property
    def max_multiplier(self) -> npt.NDArray[np.float64]:
        """Largest Floquet multiplier modulus at each slope.

        Returns
        -------
        numpy.ndarray, shape (n,)
            max |λ| per slope (NaN where the gait was lost).
        """
        m: npt.NDArray[np.float64] = np.max(np.abs(self.floquet), axis=1)
        return m

    @property
    def stable(self) -> npt.NDArray[np.bool_]:
        """Slopes where the gait is stable. True where the gait was found and all |λ| < 1."""
        return self.ok & (self.max_multiplier < 1.0)

    def period_doubling(self) -> float | None:
        """Slope (rad) where a real multiplier first crosses −1, interpolated; None if none.

        Returns
        -------
        float or None
            The slope (rad), linearly interpolated in the multiplier between the two
            neighbouring slopes, or None if no real multiplier crosses −1.
        """
        lam = _most_negative_real(self.floquet)
        for i in range(1, len(self.slopes)):
            a, b = lam[i - 1], lam[i]
            if np.isfinite(a) and np.isfinite(b) and a > -1.0 >= b:
                s0, s1 = self.slopes[i - 1], self.slopes[i]
                return float(s0 + (-1.0 - a) * (s1 - s0) / (b - a))
        return None

    def loss_of_stability(self) -> tuple[float, str] | None:
        """First slope (rad) where max |λ| crosses 1 (interpolated), and how:
        "period doubling" (λ → −1), "fold" (λ → +1) or "Neimark-Sacker" (complex pair).

        Returns
        -------
        tuple of (float, str) or None
            The slope (rad), linearly interpolated in max |λ|, and the kind of bifurcation;
            None if the gait stays stable (or unstable) over the whole range.
        """
        m = self.max_multiplier
        for i in range(1, len(self.slopes)):
            if np.isfinite(m[i - 1]) and np.isfinite(m[i]) and m[i - 1] < 1.0 <= m[i]:
                s0, s1 = self.slopes[i - 1], self.slopes[i]
                s = float(s0 + (1.0 - m[i - 1]) * (s1 - s0) / (m[i] - m[i - 1]))
                lead = self.floquet[i, 0]
                if abs(lead.imag) > 1e-9 * max(1.0, abs(lead)):
                    kind = "Neimark-Sacker"
                else:
                    kind = "period doubling" if lead.real < 0 else "fold"
                return s, kind
        return None

    def rows(self) -> list[dict[str, Any]]:
        """CSV rows: slope, the gait (first step and period means) and its multipliers.

        Returns
        -------
        list of dict
            One row per slope: ``slope_deg`` (deg), ``slope_rad`` (rad), ``step_length_m``
            (m) and ``step_time_s`` (s) as period means, the section point
            ``phi_st_rad`` (rad), ``phi_st_rate_rad_s`` and ``phi_sw_rate_rad_s`` (rad/s),
            ``length_k_m`` (m) for each step k of the period, ``lambda_k_re`` and
            ``lambda_k_im`` for each multiplier, ``max_abs_lambda`` and ``stable`` (bool).
        """
        out = []
        for i, s in enumerate(self.slopes):
            row = {
                "slope_deg": math.degrees(s),
                "slope_rad": float(s),
                "step_length_m": float(np.mean(self.lengths[i])),
                "step_time_s": float(np.mean(self.times[i])),
                "phi_st_rad": float(self.x[i, 0]),
                "phi_st_rate_rad_s": float(self.x[i, 1]),
                "phi_sw_rate_rad_s": float(self.x[i, 2]),
            }
            for k in range(self.period):
                row[f"length_{k + 1}_m"] = float(self.lengths[i, k])
            for k in range(self.floquet.shape[1]):
                row[f"lambda_{k + 1}_re"] = float(self.floquet[i, k].real)
                row[f"lambda_{k + 1}_im"] = float(self.floquet[i, k].imag)
            row["max_abs_lambda"] = float(self.max_multiplier[i])
            row["stable"] = bool(self.stable[i])
            out.append(row)
        return out


def _most_negative_real(floquet: npt.NDArray[np.complex128]) -> npt.NDArray[np.float64]:
    """Per row, the most negative real multiplier (|imag| ≤ 1e-9), NaN if none is real."""
    out = np.full(floquet.shape[0], np.nan)
    for i, lam in enumerate(floquet):
        real = lam.real[np.abs(lam.imag) <= 1e-9 * np.maximum(1.0, np.abs(lam))]
        real = real[np.isfinite(real)]
        if real.size:
            out[i] = float(real.min())
    return out


def _pick(search: cyc.CycleSearch) -> cyc.Cycle | None:
    """The most stable gait of a search (or the first one)."""
    if not search.cycles:
        return None
    return min(search.cycles, key=lambda c: c.max_multiplier)


def continue_cycle(
    walker: Walker,
    slopes: npt.ArrayLike,
    *,
    start: cyc.Cycle | None = None,
    period: int | None = None,
    progress: Progress | None = None,
    keep_cycles: bool = False,
) -> Continuation:
    """Follow a gait of ``walker`` over ``slopes`` (rad; see the module docstring).

    ``start``: the gait at ``slopes[0]`` (default: the most stable one found there).

    Parameters
    ----------
    walker : Walker
        The walker (its own slope is replaced by each of ``slopes``).
    slopes : array_like, shape (n,)
        Slope angles (rad), in the order to follow them (flattened).
    start : passym.walkers.cycle.Cycle or None
        The gait at ``slopes[0]``; None finds the gaits there and takes the most stable.
    period : int or None
        Period of the gait searched for when ``start`` is None (default: 1 for a symmetric
        walker, 2 for an asymmetric one); ignored when ``start`` is given.
    progress : callable or None
        ``progress(done, total)``, called after each slope followed.
    keep_cycles : bool
        Keep each slope's :class:`~passym.walkers.cycle.Cycle` in ``Continuation.cycles``.

    Returns
    -------
    Continuation
        The gait at each slope (NaN rows after it was lost).

    Raises
    ------
    ValueError
        If ``slopes`` is empty, or no gait is found at the first slope.
    """
    slopes = np.asarray(slopes, dtype=float).ravel()
    if slopes.size == 0:
        raise ValueError("no slopes given")
    n = slopes.size
    if start is None:
        search = cyc.find_cycles(at_slope(walker, slopes[0]), period=period)
        start = _pick(search)
        if start is None:
            raise ValueError(
                f"no gait to follow at {math.degrees(slopes[0]):.4g} deg: {search.message}"
            )
    per = start.period
    X = np.full((n, 3), np.nan)
    L = np.full((n, per), np.nan)
    T = np.full((n, per), np.nan)
    F = np.full((n, 3), np.nan + 0j, dtype=complex)
    kept: list[cyc.Cycle] = []
    message = f"followed the gait over all {n} slopes"
    prev: list[np.ndarray] = []
    for i, s in enumerate(slopes):
        sec = cyc.section(at_slope(walker, s), per, start.stance)
        if i == 0:
            guesses = [start.x]
        elif len(prev) >= 2 and i >= 2:
            ds0 = slopes[i - 1] - slopes[i - 2]
            r = (s - slopes[i - 1]) / ds0 if ds0 != 0 else 0.0
            guesses = [prev[-1] + r * (prev[-1] - prev[-2]), prev[-1]]
        else:
            guesses = [prev[-1]]
        nr = None
        for g in guesses:
            nr = cyc.newton(sec, g, max_step=0.05)
            if nr.converged:
                break
        if nr is None or not nr.converged:
            message = (
                f"lost the gait at {math.degrees(s):.4g} deg "
                f"({nr.message if nr else 'no guess'}); followed {i} of {n} slopes"
            )
            break
        c = cyc.make_cycle(sec, nr)
        X[i] = c.x
        L[i] = c.step_lengths
        T[i] = c.step_times
        F[i] = c.floquet
        prev.append(c.x)
        if keep_cycles:
            kept.append(c)
        if progress:
            progress(i + 1, n)
    return Continuation(walker, per, slopes, X, L, T, F, message, kept)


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


# =========================================================================================
# both
# =========================================================================================
@dataclass(frozen=True, eq=False, repr=False)
class SweepResult(Result):
    """:func:`sweep`'s result: the continuation, the diagram and the detected slopes (rad).

    Attributes
    ----------
    continuation : Continuation
        The gait followed over the slopes.
    diagram : Diagram or None
        The brute-force bifurcation diagram, None if not computed.
    period_doubling : float or None
        First period-doubling slope (rad), see :meth:`Continuation.period_doubling`.
    loss_of_stability : tuple of (float, str) or None
        First slope (rad) where the gait loses stability and how, see
        :meth:`Continuation.loss_of_stability`.
    """

    continuation: Continuation
    diagram: Diagram | None
    period_doubling: float | None
    loss_of_stability: tuple[float, str] | None

    @property
    def message(self) -> str:
        """One line on the continuation and the period doubling.

        Returns
        -------
        str
            The continuation's message and the period-doubling slope (deg and rad), if any.
        """
        pd = self.period_doubling
        tail = (
            f"first period doubling at {math.degrees(pd):.4f} deg ({pd:.6f} rad)"
            if pd is not None
            else "no period doubling in the range"
        )
        return f"{self.continuation.message}; {tail}"

    @override
    def summary(self) -> dict[str, Any]:
        d = self.to_dict()
        return {k: d[k] for k in ("name", "period", "period_doubling_deg", "followed_slopes")}

    @override
    def to_dict(self) -> dict[str, Any]:
        """The sweep as ``passym walker sweep --json`` prints it (without the file names).

        Returns
        -------
        dict of str to Any
            ``name, message, slopes`` (from_deg, to_deg, count), ``period``,
            ``period_doubling_deg/_rad``, ``loss_of_stability`` (slope_deg, slope_rad,
            kind; or None), ``followed_slopes`` and ``diagram_fell_slopes`` (None without a
            diagram).
        """
        c, doubling, loss = self.continuation, self.period_doubling, self.loss_of_stability
        return {
            "name": c.walker.name,
            "message": self.message,
            "slopes": {
                "from_deg": math.degrees(c.slopes[0]),
                "to_deg": math.degrees(c.slopes[-1]),
                "count": int(c.slopes.size),
            },
            "period": c.period,
            "period_doubling_deg": math.degrees(doubling) if doubling is not None else None,
            "period_doubling_rad": doubling,
            "loss_of_stability": (
                {"slope_deg": math.degrees(loss[0]), "slope_rad": loss[0], "kind": loss[1]}
                if loss
                else None
            ),
            "followed_slopes": int(c.ok.sum()),
            "diagram_fell_slopes": None if self.diagram is None else int(self.diagram.fell.sum()),
        }

    def to_frame(self) -> pd.DataFrame:
        """The followed gait, one row per slope (:meth:`Continuation.rows`).

        Returns
        -------
        pandas.DataFrame
            The continuation's CSV columns.
        """
        import pandas as pd

        return pd.DataFrame(self.continuation.rows())


def sweep(
    walker: Walker,
    slopes: npt.ArrayLike,
    *,
    period: int | None = None,
    diagram: bool = True,
    n_transient: int = 150,
    n_record: int = 32,
    start: cyc.Cycle | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """Continuation and (if ``diagram``) the brute-force diagram over ``slopes`` (rad).

    ``progress(done, total)`` is called after each slope of each part (total = 2 × slopes).

    Parameters
    ----------
    walker : Walker
        The walker (its own slope is replaced by each of ``slopes``).
    slopes : array_like, shape (n,)
        Slope angles (rad), in order (flattened).
    period : int or None
        Period of the gait to follow when ``start`` is None (see :func:`continue_cycle`).
    diagram : bool
        Also compute the brute-force bifurcation diagram.
    n_transient : int
        Diagram: steps walked at each slope before recording.
    n_record : int
        Diagram: steps recorded at each slope.
    start : passym.walkers.cycle.Cycle or None
        The gait at ``slopes[0]``; None finds the most stable one there.
    progress : callable or None
        ``progress(done, total)``, called after each slope of each part (total = 2n with
        the diagram, n without).

    Returns
    -------
    SweepResult
        The continuation, the diagram (None if not asked for) and the detected slopes.
    """
    slopes = np.asarray(slopes, dtype=float).ravel()
    n = slopes.size
    prog_c = (lambda k, _n: progress(k, 2 * n if diagram else n)) if progress else None
    cont = continue_cycle(walker, slopes, start=start, period=period, progress=prog_c)
    dia = None
    if diagram:
        prog_d = (lambda k, _n: progress(n + k, 2 * n)) if progress else None
        restarts = {i: cont.x[i] for i in range(n) if cont.ok[i]}
        x0 = cont.x[0]
        dia = bifurcation_diagram(
            walker,
            slopes,
            x0,
            stance=LEFT,
            n_transient=n_transient,
            n_record=n_record,
            progress=prog_d,
            restarts=restarts,
        )
    return SweepResult(cont, dia, cont.period_doubling(), cont.loss_of_stability())
