"""The evaluation of candidates: KMC residual, ten steps, limit cycle, gait distance, fitness.

See :mod:`passym.walkers.search` for what one candidate costs and yields.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
from numpy.typing import NDArray

from ...core.symmetry import asymmetry_array
from .. import cycle as cyc
from ..batch import pack_walkers
from ..compare import kmc_residuals
from ..model import LEFT, RIGHT, Walker
from ..space import Space
from ..stride_kernel import stride_gaits
from ..stride_newton import batch_cycles, stride_angles
from .candidates import candidate_unit
from .reference import Reference, per_side_mean_arrays, reference_gait

__all__ = [
    "CandidateStatus",
    "columns",
    "evaluate_chunk",
    "evaluate_points",
    "fitness",
    "objective_values",
]


class CandidateStatus(enum.StrEnum):
    """A candidate's ``status`` column: a gait found, or why not."""

    OK = "ok"  #: a stride gait found
    FELL = "fell"  #: no gait, and the ten steps from BASE's gait fall
    NO_CYCLE = "no cycle"  #: no gait found although it walks ten steps
    INVALID = "invalid"  #: the parameters make no walker (e.g. a mass beyond its leg)


STATUSES = tuple(s.value for s in CandidateStatus)
PENALTY = {"stable": 0.0, "unstable": 1.0, "no cycle": 10.0, "fell": 100.0, "invalid": 1000.0}


FLOAT_COLUMNS = (
    "kmc_residual",
    "kmc_scale",
    "max_multiplier",
    "mult_1",
    "mult_2",
    "mult_3",
    "cycle_phi",
    "cycle_rate_st",
    "cycle_rate_sw",
    "cycle_residual",
    "length_left",
    "length_right",
    "time_left",
    "time_right",
    "asym_length",
    "asym_time",
    "d_length_left",
    "d_length_right",
    "d_time_left",
    "d_time_right",
    "angle_rms",
    "angle_rms_rel",
    "gait_distance",
    "walk_length_left",
    "walk_length_right",
    "walk_time_left",
    "walk_time_right",
    "walk_asym_length",
    "walk_asym_time",
    "walk_d_length_left",
    "walk_d_length_right",
    "walk_d_time_left",
    "walk_d_time_right",
    "param_distance",
    "fitness",
)
INT_COLUMNS = ("newton_iterations", "walk_steps")
BOOL_COLUMNS = ("stable", "walk_fell")
STR_COLUMNS = ("status", "message", "kmc_worst")
UNITS = {
    "length": "m",
    "time": "s",
    "angle": "rad",
    "rate": "rad/s",
    "d_*, asym_*, kmc_residual, gait_distance, angle_rms_rel": "fraction",
    "parameters": "SI (kg, m, rad, m/s^2)",
}


def columns(space: Space) -> list[str]:
    """Column order of a chunk's records.

    Parameters
    ----------
    space : Space
        The search space (its parameter paths are columns).

    Returns
    -------
    list of str
        Bookkeeping columns, the parameters, then the string, bool, int and float columns.
    """
    return (
        ["index", "chunk", "generation", "seed", "method"]
        + space.names
        + list(STR_COLUMNS)
        + list(BOOL_COLUMNS)
        + list(INT_COLUMNS)
        + list(FLOAT_COLUMNS)
    )


def objective_values(rec: dict[str, Any]) -> dict[str, float]:
    """The objectives of one record (a missing gait counts as 1).

    Parameters
    ----------
    rec : dict
        One candidate's record (column name to value).

    Returns
    -------
    dict of str to float
        ``kmc``, ``gait``, ``asymmetry`` (fractions; 1 where missing) and ``multiplier``
        (2 where missing).
    """

    def fin(v: Any, dflt: float) -> float:
        return float(v) if v is not None and math.isfinite(v) else dflt

    asym = max(abs(fin(rec.get("asym_length"), 1.0)), abs(fin(rec.get("asym_time"), 1.0)))
    return {
        "kmc": fin(rec.get("kmc_residual"), 1.0),
        "gait": fin(rec.get("gait_distance"), 1.0),
        "asymmetry": asym,
        "multiplier": fin(rec.get("max_multiplier"), 2.0),
    }


def fitness(rec: dict[str, Any], objectives: dict[str, float]) -> float:
    """Weighted objectives plus the status penalty (see the module docstring).

    Parameters
    ----------
    rec : dict
        One candidate's record (needs ``status``, ``stable`` and the objectives' columns).
    objectives : dict of str to float
        Objective name to weight (:attr:`Space.objectives`).

    Returns
    -------
    float
        Σ weight × objective + the ``PENALTY`` of the status.
    """
    ov = objective_values(rec)
    f = sum(w * ov[k] for k, w in objectives.items())
    st = rec["status"]
    pen = PENALTY[("stable" if rec["stable"] else "unstable") if st == CandidateStatus.OK else st]
    return float(f + pen)


#: the columns :func:`objective_values` reads
_OBJECTIVE_COLUMNS = ("asym_length", "asym_time", "kmc_residual", "gait_distance", "max_multiplier")


def evaluate_points(
    base: Walker,
    space: Space,
    indices: Iterable[int] | NDArray[np.integer[Any]],
    values: npt.ArrayLike,
    *,
    seed: int,
    method: str,
    chunk: int = -1,
    generation: int = -1,
    reference: Reference | None = None,
    compiled: bool = True,
) -> pd.DataFrame:
    """Evaluate candidates ``indices`` at parameter ``values`` (n, d; SI). Pure: the records
    depend on nothing but the arguments.

    Parameters
    ----------
    base : Walker
    space : Space
    indices : iterable of int or numpy.ndarray of int, shape (n,)
        The candidates' indices (recorded, not used to generate anything).
    values : array_like, shape (n, d)
        The candidates' parameter values (SI), in :attr:`Space.names` order.
    seed : int
        The run's seed (recorded).
    method : str
        The run's method (recorded).
    chunk : int
        Chunk id (recorded; −1 outside a run).
    generation : int
        CMA-ES generation (recorded; −1 otherwise).
    reference : Reference or None
        BASE's gait; None computes it (:func:`reference_gait`).
    compiled : bool
        Find the gaits in one compiled call (:func:`passym.walkers.stride_kernel.stride_gaits`,
        passive two-link walkers); False takes the Python route
        (:func:`passym.walkers.stride_newton.batch_cycles`), the reference the compiled one
        is tested against (same records to 1e-9).

    Returns
    -------
    pandas.DataFrame
        One row per candidate, columns :func:`columns` (units in ``UNITS``; see the
        module docstring).
    """
    idx = np.asarray(indices, dtype=np.int64)
    vals = np.atleast_2d(np.asarray(values, dtype=float)).reshape(idx.size, space.dim)
    ref = reference if reference is not None else reference_gait(base, space.t_max())
    t_max = ref.t_max
    n = idx.size
    rec: dict[str, Any] = {
        "index": idx.copy(),
        "chunk": np.full(n, chunk, dtype=np.int64),
        "generation": np.full(n, generation, dtype=np.int64),
        "seed": np.full(n, seed, dtype=np.int64),
        "method": np.full(n, method, dtype=object),
    }
    for j, name in enumerate(space.names):
        rec[name] = vals[:, j].copy()
    rec["status"] = np.full(n, None, dtype=object)
    rec["message"] = np.full(n, "", dtype=object)
    rec["kmc_worst"] = np.full(n, "", dtype=object)
    for c in BOOL_COLUMNS:
        rec[c] = np.zeros(n, dtype=np.bool_)
    for c in INT_COLUMNS:
        rec[c] = np.zeros(n, dtype=np.int64)
    for c in FLOAT_COLUMNS:
        rec[c] = np.full(n, math.nan)
    span = space.upper - space.lower
    rec["param_distance"] = np.max(np.abs(vals - space.base_values()) / span, axis=1)
    walkers: list[Walker] = []
    valid: list[int] = []
    for i in range(n):
        try:
            w = space.walker(vals[i], name=f"candidate {int(idx[i])}")
        except ValueError as exc:
            rec["status"][i], rec["message"][i] = CandidateStatus.INVALID.value, str(exc)
            continue
        walkers.append(w)
        valid.append(i)
    if walkers:
        rows = np.array(valid, dtype=np.int64)
        kr = kmc_residuals(base, walkers)
        rec["kmc_residual"][rows], rec["kmc_scale"][rows] = kr.max_rel_diff, kr.scale
        rec["kmc_worst"][rows] = kr.worst
        _gaits(walkers, rows, ref, t_max, rec, compiled)
    keys = ("status", "stable", *_OBJECTIVE_COLUMNS)
    for i in range(n):
        rec["fitness"][i] = fitness({k: rec[k][i] for k in keys}, space.objectives)
    cols = columns(space)
    return pd.DataFrame({c: rec[c] for c in cols}, columns=cols)


def _gaits(
    walkers: list[Walker],
    rows: NDArray[np.int64],
    ref: Reference,
    t_max: float,
    rec: dict[str, Any],
    compiled: bool,
) -> None:
    """Fill the gait columns of candidates ``rows`` (the valid ones, walkers in order)."""
    angles: NDArray[np.float64] | None = None
    packed = pack_walkers(walkers) if compiled else None
    if packed is not None and packed.passive_two_link and not packed.rolling:
        bc, angles = stride_gaits(walkers, ref.x, t_max, packed=packed)
    else:
        bc = batch_cycles(walkers, ref.x, t_max)
    pk, geo, wk, nr = bc.packed, bc.geometry, bc.walk, bc
    fell = wk.fell
    n_done = wk.n_done.astype(np.int64)
    wl, wt = per_side_mean_arrays(wk.length, wk.time, n_done)
    rec["walk_steps"][rows] = n_done
    rec["walk_fell"][rows] = fell
    for side in (LEFT, RIGHT):
        rec[f"walk_length_{side}"][rows], rec[f"walk_time_{side}"][rows] = wl[side], wt[side]
        rec[f"walk_d_length_{side}"][rows] = asymmetry_array(ref.walk_length[side], wl[side])
        rec[f"walk_d_time_{side}"][rows] = asymmetry_array(ref.walk_time[side], wt[side])
    rec["walk_asym_length"][rows] = asymmetry_array(wl[LEFT], wl[RIGHT])
    rec["walk_asym_time"][rows] = asymmetry_array(wt[LEFT], wt[RIGHT])
    rec["newton_iterations"][rows] = nr.iterations
    reasons = wk.fall_reasons()
    conv = np.asarray(nr.converged, dtype=bool)
    for w in np.flatnonzero(~conv):
        i, why = rows[w], nr.message[w]
        if fell[w]:
            rec["status"][i] = CandidateStatus.FELL.value
            rec["message"][i] = (
                f"ten steps from the base gait fall in step {n_done[w] + 1} "
                f"({reasons[w]}); no gait: {why}"
            )
        else:
            rec["status"][i] = CandidateStatus.NO_CYCLE.value
            rec["message"][i] = f"no gait found: {why}"
    ok = np.flatnonzero(conv)
    if ok.size == 0:
        return
    r = rows[ok]
    rec["status"][r] = CandidateStatus.OK.value
    for w in ok[fell[ok]]:
        rec["message"][rows[w]] = (
            f"gait found, but ten steps from the base gait fall ({reasons[w]})"
        )
    am = np.abs(cyc.floquet(nr.jac[ok]))
    rec["stable"][r] = np.all(am < 1.0, axis=1)
    rec["max_multiplier"][r] = am[:, 0]
    rec["mult_1"][r], rec["mult_2"][r], rec["mult_3"][r] = am[:, 0], am[:, 1], am[:, 2]
    x = nr.x[ok]
    rec["cycle_phi"][r], rec["cycle_rate_st"][r], rec["cycle_rate_sw"][r] = (
        x[:, 0],
        x[:, 1],
        x[:, 2],
    )
    rec["cycle_residual"][r] = nr.residual[ok]
    L = {LEFT: nr.length[ok, 1], RIGHT: nr.length[ok, 0]}
    T = {LEFT: nr.time[ok, 1], RIGHT: nr.time[ok, 0]}
    rec["length_left"][r], rec["length_right"][r] = L[LEFT], L[RIGHT]
    rec["time_left"][r], rec["time_right"][r] = T[LEFT], T[RIGHT]
    rec["asym_length"][r] = asymmetry_array(L[LEFT], L[RIGHT])
    rec["asym_time"][r] = asymmetry_array(T[LEFT], T[RIGHT])
    ds = []
    for side in (LEFT, RIGHT):
        dl = asymmetry_array(ref.length[side], L[side])
        dt = asymmetry_array(ref.time[side], T[side])
        rec[f"d_length_{side}"][r], rec[f"d_time_{side}"][r] = dl, dt
        ds += [np.abs(dl), np.abs(dt)]
    if angles is not None:
        ang = angles[ok]
    else:
        ang = np.array(
            [stride_angles(pk, geo, int(w), nr.x[w], nr.y_mid[w], nr.time[w]) for w in ok]
        )
    rms = np.sqrt(np.mean((ang - ref.angles) ** 2, axis=(1, 2, 3)))
    rec["angle_rms"][r] = rms
    rec["angle_rms_rel"][r] = rms / ref.angle_scale
    rec["gait_distance"][r] = np.max(np.column_stack([*ds, rms / ref.angle_scale]), axis=1)


def evaluate_chunk(
    base: Walker,
    space: Space,
    indices: Iterable[int] | NDArray[np.integer[Any]],
    seed: int,
    *,
    method: str = "sobol",
    grid_levels: tuple[int, ...] = (),
    points: npt.ArrayLike | None = None,
    chunk: int = -1,
    generation: int = -1,
    reference: Reference | None = None,
    compiled: bool = True,
) -> pd.DataFrame:
    """Records of candidates ``indices`` of a run with ``seed`` (see the module docstring).

    The candidates are generated from (method, seed, index) for grid/random/sobol; CMA-ES
    passes its generation's ``points`` (SI values, one row per index). ``reference``
    (BASE's gait) is computed once per process when not given.

    Parameters
    ----------
    base : Walker
    space : Space
    indices : iterable of int or numpy.ndarray of int, shape (n,)
        The candidates' indices.
    seed : int
        The run's seed.
    method : str
        The run's method (``"grid"``, ``"random"``, ``"sobol"``, ``"cmaes"``).
    grid_levels : tuple of int
        Grid: values per parameter.
    points : array_like, shape (n, d), or None
        The candidates' parameter values (SI); required for CMA-ES, else None to generate
        them from (method, seed, index).
    chunk : int
        Chunk id (recorded).
    generation : int
        CMA-ES generation (recorded; −1 otherwise).
    reference : Reference or None
        BASE's gait; None computes it.
    compiled : bool
        The compiled route (default) or the Python one (see :func:`evaluate_points`).

    Returns
    -------
    pandas.DataFrame
        One row per candidate (see :func:`evaluate_points`).
    """
    idx = np.asarray(indices, dtype=np.int64)
    if points is None:
        values = space.from_unit(candidate_unit(method, space.dim, seed, idx, grid_levels))
    else:
        values = np.asarray(points, dtype=float)
    return evaluate_points(
        base,
        space,
        idx,
        values,
        seed=seed,
        method=method,
        chunk=chunk,
        generation=generation,
        reference=reference,
        compiled=compiled,
    )
