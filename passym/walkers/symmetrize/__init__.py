"""Make an asymmetric walker walk symmetrically by adding point masses (and a shoe lift).

Say a walker's right leg is a lighter prosthesis. Which point masses, placed where on the
allowed leg(s), and which shoe lift, make its left and right steps equal in length and in
time, with a stable gait — using as little added mass as possible?

The algebra first (:mod:`passym.walkers.kmc`, :func:`passym.walkers.match.matching_analysis`)
---------------------------------------------------------------------------------------------
A walker walks exactly like a symmetric walker iff its legs have equal length L, equal first
moment S1 = Σ m a and equal second moment S2 = Σ m a² about the hip (and equal C = Σ m c off
axis). A point mass m added at ``a`` on leg k adds (m a, m a²) to (S1_k, S2_k): adding mass
can only *increase* a leg's S1 and S2, and masses placed within ``lo..hi`` add moments whose
ratio ΔS2/ΔS1 (a mass-weighted mean position) lies within ``[lo, hi]``. Hence:

* the legs need (ΔS1, ΔS2) = (S1_o − S1_k, S2_o − S2_k) added to leg k. If both are positive
  and r = ΔS2/ΔS1 is within the allowed positions, the least added mass is one point mass
  m = ΔS1²/ΔS2 at r from the hip (Cauchy-Schwarz: Σ m ≥ (Σ m a)²/Σ m a², equality for a
  single mass), and the walker then walks *exactly* symmetrically;
* if ΔS1 ≤ 0 or ΔS2 ≤ 0 the leg is already too heavy or its mass too far out: adding to it
  cannot fix that, but adding to the *other* leg can (a mass near the other hip mostly adds
  S1, one far out mostly S2); with masses allowed on both legs the least-mass exact answer is
  a linear programme over the allowed positions (solved on a fine grid, then the two masses
  it picks are solved for exactly);
* if r is outside the allowed positions no set of masses on that leg matches both moments;
* unequal leg lengths can never be fixed by masses (L = M1,2/G2 is a KMC ratio): only a lift
  of the shorter leg (or shortening the longer) within the ``--leg-length`` range can.

Then the dynamics
-----------------
When no exact answer exists within the ranges and ``max_added`` (or in addition to it), a
lighter answer may still equalise the *steps* without equal moments: the two conditions
(step-length and step-time asymmetry of the limit cycle, eq. 3.29) are solved numerically
for one added mass per allowed range (mass, position) and the lifts, minimising the added
mass (SLSQP from the best points of a Sobol scan; each evaluation finds the stride limit
cycle by :func:`passym.walkers.stride_newton.batch_cycles`). Such a walker has equal steps but its
legs still swing differently (the joint angles differ left to right). When even that fails,
the closest answer (least squares on the asymmetries) is reported with the reason.

Options are listed least added mass first; each says how close it comes (asymmetries of
step length and time after, stability, the remaining L/S1/S2 differences) and why.

Modules: ``ranges`` (the ``SIDE:LOW..HIGH`` grammar), ``options`` (added masses, options,
the result), ``algebra`` (moments and the exact answer), ``designs`` (the numerical
designs and their gaits), ``solve`` (:func:`symmetrize`) and ``outputs`` (a walker file
symmetrised into a folder); the package exports their
public names.
"""

from .algebra import LP_GRID, analyse_needs, exact_masses, matching_conditions, moments_of
from .designs import SOLVE_TOL, Designs, design_vector, solve_steps, symmetric_gait
from .options import (
    SYM_TOL,
    Added,
    OptionKind,
    SymmetrizeResult,
    SymmetrizeStatus,
    SymOption,
    finite_or_none,
    percent_or_none,
    with_additions,
)
from .outputs import SymmetrizeRun, symmetrize_file
from .ranges import AddRange, LiftRange, parse_add, parse_lift
from .solve import symmetrize

__all__ = [
    "LP_GRID",
    "LiftRange",
    "SOLVE_TOL",
    "SYM_TOL",
    "AddRange",
    "Added",
    "Designs",
    "OptionKind",
    "SymOption",
    "SymmetrizeResult",
    "SymmetrizeRun",
    "SymmetrizeStatus",
    "analyse_needs",
    "design_vector",
    "exact_masses",
    "finite_or_none",
    "matching_conditions",
    "moments_of",
    "parse_add",
    "parse_lift",
    "percent_or_none",
    "solve_steps",
    "symmetric_gait",
    "symmetrize",
    "symmetrize_file",
    "with_additions",
]
