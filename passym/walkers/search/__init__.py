"""Brute-force (and smarter) search for physically different walkers that walk like a base
walker (thesis §3.2.2-3.2.3, Table 3.5), restartable, in chunks, on any number of workers.

What one candidate costs and yields
-----------------------------------
A candidate is the BASE walker with the free parameters of a SPACE file
(:mod:`passym.walkers.space`) set to one point. :func:`evaluate_chunk` evaluates a chunk of
candidates at once with the compiled batch kernel (:mod:`passym.walkers.batch`) and the batched stride Newton
(:mod:`passym.walkers.stride_newton`):

1. **KMC residual**: :func:`passym.walkers.compare.compare_walkers` against BASE (largest
   relative difference of the two stance chains' coefficients after the best common scale,
   and of the slope): ``kmc_residual`` and its ``kmc_worst`` coefficient, computed for the
   whole chunk at once on arrays (:func:`passym.walkers.compare.kmc_residuals`, the same
   floats).
2. **Ten steps** from BASE's gait (its post-impact state, the swing leg put on the slope for
   the candidate's leg lengths; where a shorter right leg cannot reach the slope, the stance
   angle raised to 0.02 rad beyond the least that can), at rtol 1e-10: the thesis's
   comparison "after ten steps". Mean step length/time per side (``walk_*``), ``walk_fell``.
3. **Limit cycle** (stride = left-stance step then right-stance step): Newton-Broyden on the
   stride map ``P(x) = x`` of the post-impact section (see :mod:`passym.walkers.cycle`),
   vectorised over the chunk, starting from BASE's gait; when that fails and the ten steps
   did not fall, once more from the state the walk reached. Forward-difference Jacobians
   (step 1e-6, scaled) at the start, after slow steps and at the fixed point, Broyden
   updates in between; steps capped at 0.2 (scaled) and halved while the residual grows
   (more than 2× with a fresh Jacobian); converged at ``max|P(x) − x| <= 1e-10`` (scaled),
   integrating at rtol 1e-12. **Floquet multipliers** are the eigenvalues of ∂P/∂x there;
   the gait is ``stable`` when all ``|λ| < 1``. Steps are limited to 4 of BASE's step times.
4. **Gait distance** from BASE's gait (found the same way from BASE itself, so identical
   walkers give exactly 0): the step length and step time of each side as eq. 3.29 relative
   differences ``(base − cand)/(0.5 (base + cand))`` (``d_length_left`` …; the ten steps'
   are ``walk_d_length_left`` …, Table 3.5's numbers), and the RMS of the
   walker angles φ_st, φ_sw over the stride, each step sampled at 41 points of its own
   duration (``angle_rms``, rad; ``angle_rms_rel`` = that over BASE's peak-to-peak stance
   angle). ``gait_distance`` is the largest of |d_length_*|, |d_time_*| and ``angle_rms_rel``.
   The candidate's own left/right asymmetry (eq. 3.29) of the cycle is ``asym_length``,
   ``asym_time``; a *left* step ends with the left foot landing.

``status``: ``ok`` (a gait found), ``fell`` (no gait and the ten steps fall), ``no cycle``
(no gait found although it walks ten steps), ``invalid`` (the parameters make no walker, e.g.
a mass beyond the end of its leg). ``fitness`` is the weighted sum of the SPACE file's
objectives (``kmc``, ``gait``, ``asymmetry``, ``multiplier``; a missing gait counts as 1)
plus 0 for a stable gait, 1 unstable, 10 no cycle, 100 fell, 1000 invalid. A **match** is a
stable ``ok`` candidate whose thresholded objectives are within the SPACE file's thresholds
(default 6 % each, the thesis's threshold).

Candidates, chunks, determinism
-------------------------------
Candidate ``i`` of a run is a pure function of (method, seed, i): ``grid`` (mixed radix over
``grid_levels`` values per parameter, first parameter slowest), ``random`` (uniform, from
``numpy.random.default_rng([seed, i])``), ``sobol`` (``scipy.stats.qmc.Sobol`` scrambled with
the seed, point ``i`` of the sequence). ``cmaes`` (:func:`cma_optimizer`, the ``cmaes`` library's
CMA-ES seeded with the seed) draws generation ``g`` from a state that is a pure function of
the earlier generations' records, so it is replayed exactly on resume (and checked against
the stored chunks). Chunk ``k`` holds a fixed index range (for
``cmaes`` a piece of one generation), is computed by a pure function and written by the
driver as ``chunks/chunk_00000k.parquet`` atomically (temporary file + rename): a run killed
at any moment loses at most the chunks in flight; ``resume`` reads the finished chunks
(checked: readable, this run's id, the expected indices) and computes only the missing
ones. Every kernel call is serial and per-candidate independent, so the dataset does not
depend on the number of workers or on how the chunks were scheduled.

Files of ``OUT/``: ``search.json`` (the run: base, space, settings, id), ``chunks/``,
``candidates.parquet`` (all rows by index, written when the run completes) and
``summary.json`` (counts, best candidate, throughput of the last session).

Modules: ``config`` (settings, chunk plan), ``candidates`` (the points), ``reference``
(BASE's gait), ``evaluate`` (records of candidates), ``store`` (run files), ``runners``,
``run`` (:func:`run_search`), ``results`` (a run's dataset, matches, Pareto front) and
``review`` (the best candidates and the chosen match's Table 3.5); the package exports
their public names. Arguments, the same across the modules: ``base`` the BASE walker,
``space`` the search space (:class:`~passym.walkers.space.Space`), ``cfg`` the run's settings
(:class:`SearchConfig`, from :func:`resolve_config`).
"""

from ..stride_newton import (
    NEWTON_MAX_ITER,
    NEWTON_RTOL,
    NEWTON_TOL,
    SAMPLES,
    WALK_STEPS,
    BatchCycles,
    batch_cycles,
)
from .candidates import candidate_unit, cma_optimizer
from .config import (
    DEFAULTS,
    Chunk,
    SearchConfig,
    default_chunk_size,
    default_population,
    plan,
    resolve_config,
)
from .evaluate import (
    BOOL_COLUMNS,
    FLOAT_COLUMNS,
    INT_COLUMNS,
    PENALTY,
    STATUSES,
    STR_COLUMNS,
    UNITS,
    CandidateStatus,
    columns,
    evaluate_chunk,
    evaluate_points,
    fitness,
    objective_values,
)
from .reference import STEP_TIME_LIMIT, Reference, reference_gait
from .results import (
    SearchResults,
    SearchSummary,
    load_results,
    matches,
    objective_frame,
    pareto_front,
    row_summary,
)
from .review import (
    SearchReview,
    TenSteps,
    choose_candidate,
    pareto_rows,
    rank_candidates,
    review_search,
    ten_steps,
)
from .run import run_search
from .runners import Call, Runner, SerialRunner
from .session import SearchRun, make_runner, search_walkers, stored_config
from .store import (
    FORMAT,
    check_resume,
    chunk_path,
    load_manifest,
    manifest,
    read_chunk,
    run_id_of,
    write_chunk,
)

__all__ = [
    "stored_config",
    "search_walkers",
    "make_runner",
    "SearchRun",
    "ten_steps",
    "review_search",
    "rank_candidates",
    "pareto_rows",
    "choose_candidate",
    "TenSteps",
    "SearchReview",
    "BOOL_COLUMNS",
    "DEFAULTS",
    "NEWTON_MAX_ITER",
    "NEWTON_RTOL",
    "NEWTON_TOL",
    "SAMPLES",
    "WALK_STEPS",
    "FLOAT_COLUMNS",
    "FORMAT",
    "INT_COLUMNS",
    "PENALTY",
    "STATUSES",
    "STEP_TIME_LIMIT",
    "STR_COLUMNS",
    "UNITS",
    "BatchCycles",
    "Call",
    "CandidateStatus",
    "Chunk",
    "Reference",
    "Runner",
    "SearchConfig",
    "SearchResults",
    "SearchSummary",
    "SerialRunner",
    "batch_cycles",
    "candidate_unit",
    "check_resume",
    "chunk_path",
    "cma_optimizer",
    "columns",
    "default_chunk_size",
    "default_population",
    "evaluate_chunk",
    "evaluate_points",
    "fitness",
    "load_manifest",
    "load_results",
    "manifest",
    "matches",
    "objective_frame",
    "objective_values",
    "pareto_front",
    "plan",
    "read_chunk",
    "reference_gait",
    "resolve_config",
    "row_summary",
    "run_id_of",
    "run_search",
    "write_chunk",
]
