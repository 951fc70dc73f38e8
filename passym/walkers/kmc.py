"""The walker's kinematically matched coefficients (KMCs): what decides how it walks.

Notes
-----
**Derivation** (first principles; the printed walker formulas of the thesis carry typos).
Per leg k (``l`` left, ``r`` right) with point masses at ``a`` along the leg from the hip
and ``c`` across it, let

    L_k  = leg length (hip to foot)
    S1_k = Σ m a          (along first moment about the hip, kg·m)
    C_k  = Σ m c          (across first moment about the hip, kg·m; 0 on axis)
    S2_k = Σ m (a² + c²)  (moment of inertia about the hip, kg·m²)
    M_tot = m_hip + m_l + m_r

**Swing phase.** With the left leg on the ground the walker *is* the two-link chain of
:meth:`~passym.walkers.model.Walker.swing_chain` (link 1 = the stance leg foot→hip carrying
the hip mass, link 2 = the swing leg hip→foot), whose coefficients
(:mod:`passym.chains.coefficients`) are

    L.M1,1 = M_tot L_l² − 2 L_l S1_l + S2_l      L.G1 = M_tot L_l − S1_l
    L.M1,2 = L_l S1_r                            L.G2 = S1_r
    L.M2,2 = S2_r
    partners (off axis):  L.M1,2s = L_l C_r,   L.G1c = −C_l,   L.G2c = C_r

and the right-stance chain ``R.*`` is the mirror (l ↔ r). The individual leg masses and
the hip mass enter only through M_tot.

**Impact** (instantaneous, inelastic, no slip; derived from the point masses in
:mod:`passym.walkers.contact`). With Δ = θ1 − θ2 of the old chain and L1, L2 the old stance
and swing leg lengths:

* the trailing (old stance) leg's momentum about the hip is
  ``θ̇1 Σ_link1 m (r − h)·r = θ̇1 (M1,1 − L1 G1)`` (the hip mass sits at the hip);
* the whole walker's momentum about the new contact Q = L1 e1 + L2 e2 is
  ``H_O − Q × p`` with ``H_O = 1ᵀ M θ̇`` and linear momentum ``p = ẑ × (θ̇1 Γ1 + θ̇2 Γ2)``,
  Γ_i = G_i e_i + G_ic e_i⊥, which gives

      θ̇1 [(M1,1 − L1 G1) + cos Δ (M1,2 − L2 G1) + sin Δ (M1,2s + L2 G1c)] + θ̇2 (M2,2 − L2 G2)

  (the θ̇2 cross terms cancel because M1,2 = L1 G2, M1,2s = L1 G2c);
* just after, in the new chain (θ1⁺ = θ2⁻ + π, θ2⁺ = θ1⁻ + π), the same two momenta are
  ``1ᵀ M⁺ θ̇⁺`` and ``(M⁺ θ̇⁺)₂`` (generalised momenta of absolute angles are angular
  momenta about the link's pivot).

**Guards** (mid-stance and heel strike) use only L_l, L_r and γ; the lengths are KMC ratios,
``L_l = L.M1,2 / L.G2`` and ``L_r = R.M1,2 / R.G2``.

So the motion is decided by the two chains' 10 coefficients (16 off axis) plus γ and g,
and those depend on 7 quantities (M_tot, L_l, L_r, S1_l, S2_l, S1_r, S2_r), 9 off axis
(+ C_l, C_r). The 10 coefficients obey 3 relations (16 obey 7); a passive walker is unchanged
by a common mass factor, so 6 (8) ratios decide its motion. ``g`` folds into the G's: only
g·G enters (a walker κ× longer in κ× stronger gravity walks the same angles in time).

Checked numerically by :func:`rank_check` (rank of the stride map's sensitivity to the
11 (15 off axis) physical parameters of a generic two-mass-per-leg walker) and, in the
tests, by recomputing the impact from these KMCs against the point-mass impact.

The thesis's Table 3.4 and appendix B (:func:`thesis_table_3_4`, :func:`printed_formula_check`,
checked on random walkers in the tests). Read with the stance leg as LL/m2p and the swing leg
as LR/m1p, distances from the feet, legs' angles foot→hip (so b = −M1,2): b, c, e, h, i
(3.12, 3.13, 3.17, 3.25, 3.28) are right; a, d, f, g, j, k (3.11, 3.16, 3.23, 3.24, 3.26,
3.27) are not (index swaps and a misread segment length, see :data:`PRINTED_TYPOS`), while
appendix B's reduced forms B.13-B.18 are right; the table itself omits M2,2 = c, gives
Q_post2,1 = j + k cos for j, and eq. 3.15 has sin θ1 in G2 (:data:`TABLE_TYPOS`). Matching
on the printed formulas calls the exact pair base.toml / asymmetric.toml up to 22.5 % apart.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..chains.coefficients import coefficients
from ..chains.model import PointMass
from ..chains.simulate import pack as pack_chain
from ..chains.torques import TorqueModel
from .gait import Phase, take_step
from .model import LEFT, RIGHT, Leg, Walker, other

SIDES = (LEFT, RIGHT)
PREFIX = {LEFT: "L", RIGHT: "R"}
CHAIN_NAMES = ("M1,1", "M1,2", "M2,2", "G1", "G2")
PARTNER_NAMES = ("M1,2s", "G1c", "G2c")
UNITS = {"M": "kg*m^2", "G": "kg*m"}
REDUCED_UNITS = {
    "M_tot": "kg",
    "L_l": "m",
    "L_r": "m",
    "S1_l": "kg*m",
    "S2_l": "kg*m^2",
    "S1_r": "kg*m",
    "S2_r": "kg*m^2",
    "C_l": "kg*m",
    "C_r": "kg*m",
}


# ---------------------------------------------------------------------------------------------
# coefficients and reduced quantities
# ---------------------------------------------------------------------------------------------
def has_off_axis(walker: Walker) -> bool:
    """Whether any leg mass sits off its leg's axis.

    Parameters
    ----------
    walker : Walker
        The walker.

    Returns
    -------
    bool
        True when some point mass of either leg has a non-zero ``across`` offset.
    """
    return any(p.across != 0 for side in SIDES for p in walker.leg(side).masses)


def coefficient_names(off_axis: bool = False) -> list[str]:
    """``L.M1,1 … R.G2`` (and the partners ``L.M1,2s, L.G1c, L.G2c, R.…`` off axis).

    Parameters
    ----------
    off_axis : bool
        Include the off-axis partners (``M1,2s``, ``G1c``, ``G2c``) and the across moments.

    Returns
    -------
    list of str
        The 10 (16 off axis) coefficient names, left-stance chain first.
    """
    names = [f"{PREFIX[s]}.{n}" for s in SIDES for n in CHAIN_NAMES]
    if off_axis:
        names += [f"{PREFIX[s]}.{n}" for s in SIDES for n in PARTNER_NAMES]
    return names


def kmc_values(walker: Walker, off_axis: bool | None = None) -> dict[str, float]:
    """Both stance chains' coefficients (SI, G without g), computed from the swing chains.

    Parameters
    ----------
    walker : Walker
        The walker.
    off_axis : bool, optional
        Include the off-axis partners; by default only when a mass sits off its leg's axis
        (:func:`has_off_axis`).

    Returns
    -------
    dict of str to float
        Coefficients by name (:func:`coefficient_names` order): M in kg·m², G in kg·m.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    out: dict[str, float] = {}
    partners: dict[str, float] = {}
    for side in SIDES:
        c = coefficients(walker.swing_chain(side))
        p = PREFIX[side]
        out[f"{p}.M1,1"] = float(c.Mc[0, 0])
        out[f"{p}.M1,2"] = float(c.Mc[0, 1])
        out[f"{p}.M2,2"] = float(c.Mc[1, 1])
        out[f"{p}.G1"] = float(c.Gs[0])
        out[f"{p}.G2"] = float(c.Gs[1])
        partners[f"{p}.M1,2s"] = float(c.Ms[0, 1])
        partners[f"{p}.G1c"] = float(c.Gc[0])
        partners[f"{p}.G2c"] = float(c.Gc[1])
    if off:
        for side in SIDES:
            for n in PARTNER_NAMES:
                out[f"{PREFIX[side]}.{n}"] = partners[f"{PREFIX[side]}.{n}"]
    return out


def leg_moments(leg: Leg) -> dict[str, float]:
    """Length, mass, S1 = Σ m a, C = Σ m c and S2 = Σ m (a² + c²) of one leg about the hip.

    Parameters
    ----------
    leg : Leg
        The leg.

    Returns
    -------
    dict of str to float
        ``L`` (m), ``m`` (kg), ``S1`` (kg·m), ``C`` (kg·m) and ``S2`` (kg·m²).
    """
    s1, c1 = leg.first_moment
    return {"L": leg.length, "m": leg.mass, "S1": s1, "C": c1, "S2": leg.second_moment}


def reduced_quantities(walker: Walker, off_axis: bool | None = None) -> dict[str, float]:
    """The 7 (9 off axis) quantities the walker's motion depends on (see the module docstring).

    Parameters
    ----------
    walker : Walker
        The walker.
    off_axis : bool, optional
        Include the off-axis partners; by default only when a mass sits off its leg's axis
        (:func:`has_off_axis`).

    Returns
    -------
    dict of str to float
        ``M_tot``, ``L_l``, ``L_r``, ``S1_l``, ``S2_l``, ``S1_r``, ``S2_r`` (and ``C_l``,
        ``C_r`` off axis), in the units of :data:`REDUCED_UNITS`.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    lm, rm = leg_moments(walker.left), leg_moments(walker.right)
    out = {
        "M_tot": walker.total_mass,
        "L_l": lm["L"],
        "L_r": rm["L"],
        "S1_l": lm["S1"],
        "S2_l": lm["S2"],
        "S1_r": rm["S1"],
        "S2_r": rm["S2"],
    }
    if off:
        out["C_l"], out["C_r"] = lm["C"], rm["C"]
    return out


def kmc_from_reduced(q: dict[str, float]) -> dict[str, float]:
    """The coefficients written out from the reduced quantities (the hand formulas).

    Parameters
    ----------
    q : dict of str to float
        Reduced quantities as from :func:`reduced_quantities` (units of
        :data:`REDUCED_UNITS`); with ``C_l`` and ``C_r`` the partners are written too.

    Returns
    -------
    dict of str to float
        Both stance chains' coefficients (M in kg·m², G in kg·m, without g).
    """
    out: dict[str, float] = {}
    for st, sw, p in (("l", "r", "L"), ("r", "l", "R")):
        L = q[f"L_{st}"]
        out[f"{p}.M1,1"] = q["M_tot"] * L**2 - 2 * L * q[f"S1_{st}"] + q[f"S2_{st}"]
        out[f"{p}.M1,2"] = L * q[f"S1_{sw}"]
        out[f"{p}.M2,2"] = q[f"S2_{sw}"]
        out[f"{p}.G1"] = q["M_tot"] * L - q[f"S1_{st}"]
        out[f"{p}.G2"] = q[f"S1_{sw}"]
    if "C_l" in q:
        for st, sw, p in (("l", "r", "L"), ("r", "l", "R")):
            out[f"{p}.M1,2s"] = q[f"L_{st}"] * q[f"C_{sw}"]
            out[f"{p}.G1c"] = -q[f"C_{st}"]
            out[f"{p}.G2c"] = q[f"C_{sw}"]
    return out


def reduced_from_kmc(k: dict[str, float]) -> dict[str, float]:
    """Invert :func:`kmc_from_reduced` from the independent coefficients.

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients (M in kg·m², G in kg·m). Read: ``L.M1,2``, ``L.M2,2``,
        ``L.G1``, ``L.G2``, ``R.M1,2``, ``R.M2,2``, ``R.G2`` (and ``L.G1c``, ``R.G1c`` when
        present); the others are not used.

    Returns
    -------
    dict of str to float
        The reduced quantities (see :func:`reduced_quantities`; units of
        :data:`REDUCED_UNITS`), with ``C_l``, ``C_r`` when ``k`` has the partners.
    """
    L_l = k["L.M1,2"] / k["L.G2"]
    L_r = k["R.M1,2"] / k["R.G2"]
    S1_l, S2_l, S1_r, S2_r = k["R.G2"], k["R.M2,2"], k["L.G2"], k["L.M2,2"]
    q = {
        "M_tot": (k["L.G1"] + S1_l) / L_l,
        "L_l": L_l,
        "L_r": L_r,
        "S1_l": S1_l,
        "S2_l": S2_l,
        "S1_r": S1_r,
        "S2_r": S2_r,
    }
    if "L.G1c" in k:
        q["C_l"], q["C_r"] = -k["L.G1c"], -k["R.G1c"]
    return q


def independent_names(off_axis: bool = False) -> list[str]:
    """One independent set: every left-stance coefficient plus R.M1,2, R.M2,2 (and L.G1c, R.G1c).

    From them: S1_r = L.G2, S2_r = L.M2,2, L_l = L.M1,2/L.G2, S2_l = R.M2,2,
    S1_l = (S2_l − L.M1,1 + L_l L.G1)/L_l, M_tot = (L.G1 + S1_l)/L_l, L_r = R.M1,2/S1_l.

    Parameters
    ----------
    off_axis : bool
        Include the off-axis partners (``M1,2s``, ``G1c``, ``G2c``) and the across moments.

    Returns
    -------
    list of str
        The 7 (9 off axis) coefficient names.
    """
    names = ["L.M1,1", "L.M1,2", "L.M2,2", "L.G1", "L.G2", "R.M1,2", "R.M2,2"]
    if off_axis:
        names += ["L.G1c", "R.G1c"]
    return names


def relations(off_axis: bool = False) -> list[str]:
    """The identities the coefficients obey (L_l = L.M1,2/L.G2, L_r = R.M1,2/R.G2).

    Parameters
    ----------
    off_axis : bool
        Include the off-axis partners (``M1,2s``, ``G1c``, ``G2c``) and the across moments.

    Returns
    -------
    list of str
        3 (7 off axis) identities as readable text, each optionally followed by three spaces
        and a comment in parentheses.
    """
    out = [
        "L.M1,1 - L_l*L.G1 = R.M2,2 - L_l*R.G2   (= S2_l - L_l*S1_l, the trailing left leg)",
        "R.M1,1 - L_r*R.G1 = L.M2,2 - L_r*L.G2   (= S2_r - L_r*S1_r, the trailing right leg)",
        "(L.G1 + R.G2)/L_l = (R.G1 + L.G2)/L_r   (= M_tot)",
    ]
    if off_axis:
        out += [
            "L.M1,2s = L_l*L.G2c",
            "R.M1,2s = L_r*R.G2c",
            "L.G1c = -R.G2c   (= -C_l)",
            "R.G1c = -L.G2c   (= -C_r)",
        ]
    return out


def relation_residuals(k: dict[str, float]) -> dict[str, float]:
    """Relative residual of each identity in :func:`relations` for the coefficients ``k``.

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients (M in kg·m², G in kg·m); off axis when ``L.G1c`` is present.

    Returns
    -------
    dict of str to float
        Identity text (without its comment) to ``|a − b| / max(|a|, |b|, |s|)``
        (dimensionless), with ``s`` the identity's reference magnitude: M1,1 for the
        trailing-leg identities, the pair's magnitude for the partners, none for M_tot; 0
        where the denominator vanishes.
    """
    off = "L.G1c" in k
    L_l, L_r = k["L.M1,2"] / k["L.G2"], k["R.M1,2"] / k["R.G2"]
    pairs = [
        (k["L.M1,1"] - L_l * k["L.G1"], k["R.M2,2"] - L_l * k["R.G2"], k["L.M1,1"]),
        (k["R.M1,1"] - L_r * k["R.G1"], k["L.M2,2"] - L_r * k["L.G2"], k["R.M1,1"]),
        ((k["L.G1"] + k["R.G2"]) / L_l, (k["R.G1"] + k["L.G2"]) / L_r, None),
    ]
    if off:
        pairs += [
            (k["L.M1,2s"], L_l * k["L.G2c"], math.hypot(k["L.M1,2"], k["L.M1,2s"])),
            (k["R.M1,2s"], L_r * k["R.G2c"], math.hypot(k["R.M1,2"], k["R.M1,2s"])),
            (k["L.G1c"], -k["R.G2c"], math.hypot(k["L.G1"], k["L.G1c"])),
            (k["R.G1c"], -k["L.G2c"], math.hypot(k["R.G1"], k["R.G1c"])),
        ]
    out = {}
    for rel, (a, b, scale) in zip(relations(off), pairs, strict=True):
        den = max(abs(a), abs(b)) if scale is None else max(abs(scale), abs(a), abs(b))
        out[rel.split("   ")[0]] = 0.0 if den == 0 else abs(a - b) / den
    return out


def counts(off_axis: bool = False) -> dict[str, int]:
    """Coefficients (both chains), independent quantities, and ratios for passive motion.

    Parameters
    ----------
    off_axis : bool
        Count for a walker with off-axis masses.

    Returns
    -------
    dict of str to int
        ``coefficients`` (10 or 16), ``n_relations`` (3 or 7), ``independent`` (7 or 9) and
        ``passive_ratios`` (6 or 8: the common mass scale drops out).
    """
    n_coef = 16 if off_axis else 10
    independent = 9 if off_axis else 7
    return {
        "coefficients": n_coef,
        "n_relations": n_coef - independent,
        "independent": independent,
        "passive_ratios": independent - 1,
    }


# ---------------------------------------------------------------------------------------------
# the impact written in coefficients
# ---------------------------------------------------------------------------------------------
def impact_matrices(
    k: dict[str, float], stance: str, y_minus: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(Q_pre, Q_post, y_plus_angles)`` of the heel strike ending a ``stance`` step, from the
    coefficients only: rows = [whole walker about the new contact, trailing leg about the hip],
    so that ``Q_pre θ̇⁻ = Q_post θ̇⁺`` (chain rates of the old and new stance chains).

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients (:func:`kmc_values`; M in kg·m², G in kg·m); missing partners
        count as 0.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step that ends.
    y_minus : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the old stance chain just before the heel
        strike (rad, rad/s); only the angles are used.

    Returns
    -------
    Q_pre : numpy.ndarray, shape (2, 2)
        Map from the old chain's rates to the two angular momenta (kg·m²).
    Q_post : numpy.ndarray, shape (2, 2)
        Map from the new chain's rates to the same momenta (kg·m²).
    y_plus_angles : numpy.ndarray, shape (2,)
        New chain angles ``θ1⁺`` in [0, 2π) and ``θ2⁺`` in [−π, π) (rad).
    """
    o, n = PREFIX[stance], PREFIX[other(stance)]

    def _get(p: str, nm: str) -> float:
        """Coefficient ``nm`` of chain ``p`` (``"L"`` or ``"R"``), 0.0 when absent."""
        return k.get(f"{p}.{nm}", 0.0)

    L1 = _get(o, "M1,2") / _get(o, "G2")  # old stance leg
    L2 = _get(n, "M1,2") / _get(n, "G2")  # old swing leg = new stance leg
    th1, th2 = float(y_minus[0]), float(y_minus[1])
    d = th1 - th2
    cd, sd = math.cos(d), math.sin(d)
    trailing = _get(o, "M1,1") - L1 * _get(o, "G1")
    q_pre = np.array(
        [
            [
                trailing
                + cd * (_get(o, "M1,2") - L2 * _get(o, "G1"))
                + sd * (_get(o, "M1,2s") + L2 * _get(o, "G1c")),
                _get(o, "M2,2") - L2 * _get(o, "G2"),
            ],
            [trailing, 0.0],
        ]
    )
    n1 = (th2 + math.pi) % (2 * math.pi)
    n2 = (th1 + 2 * math.pi) % (2 * math.pi) - math.pi
    dp = n1 - n2
    m12 = _get(n, "M1,2") * math.cos(dp) + _get(n, "M1,2s") * math.sin(dp)
    q_post = np.array([[_get(n, "M1,1") + m12, m12 + _get(n, "M2,2")], [m12, _get(n, "M2,2")]])
    return q_pre, q_post, np.array([n1, n2])


def impact_from_kmc(
    k: dict[str, float], stance: str, y_minus: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Post-impact state of the new stance chain, computed from the coefficients alone.

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients as from :func:`kmc_values` (M in kg·m², G in kg·m, without g).
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step that ends.
    y_minus : numpy.ndarray, shape (4,)
        Chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the old stance chain just before the heel
        strike (rad, rad/s).

    Returns
    -------
    numpy.ndarray, shape (4,)
        Chain state of the new stance chain just after the impact (rad, rad/s); equals
        :func:`passym.walkers.contact.impact` for a point-mass walker.
    """
    q_pre, q_post, ang = impact_matrices(k, stance, y_minus)
    w = np.linalg.solve(q_post, q_pre @ np.asarray(y_minus[2:4], dtype=float))
    return np.concatenate((ang, w))


# ---------------------------------------------------------------------------------------------
# numerical check: rank of the stride map's sensitivity to the physical parameters
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WalkerRankCheck:
    """Numerical ranks at one generic walker (two masses per leg, hip mass, leg lengths).

    Attributes
    ----------
    off_axis : bool
        Whether the walker's masses sit off the leg axes (and the partners are counted).
    parameters : int
        Number of physical parameters varied (11, or 15 off axis).
    outputs : int
        Rows of the stride-map Jacobian (6 per start: two step times and the final state).
    rank_coefficients : int
        Rank of the coefficients' Jacobian with respect to the parameters.
    rank_with_torque : int
        Rank of the stride map's Jacobian with a known hip torque (expected 7, 9 off axis).
    rank_passive : int
        Rank of the passive stride map's Jacobian (expected 6, 8 off axis).
    singular_values_with_torque, singular_values_passive : tuple of float
        Singular values of those Jacobians relative to the largest, descending.
    """

    off_axis: bool
    parameters: int
    outputs: int
    rank_coefficients: int
    rank_with_torque: int
    rank_passive: int
    singular_values_with_torque: tuple[float, ...]
    singular_values_passive: tuple[float, ...]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the singular values are left out).

        Returns
        -------
        dict of str to Any
            The counts and ranks by field name, and ``what``: a sentence saying what was
            measured.
        """
        return {
            "off_axis": self.off_axis,
            "parameters": self.parameters,
            "outputs": self.outputs,
            "rank_coefficients": self.rank_coefficients,
            "rank_with_torque": self.rank_with_torque,
            "rank_passive": self.rank_passive,
            "what": "rank of d(stride map)/d(physical parameters) of a generic walker: "
            "post-impact state after a left+right stride and both step times, "
            "from several starts; 'with torque' adds a known 0.3 N*m hip torque "
            "so the common mass scale shows",
        }


def generic_walker(
    x: NDArray[np.float64], off_axis: bool, slope: float = math.radians(3.0)
) -> Walker:
    """Walker from ``[hip, (m, a[, c]) × 2 left, × 2 right, L_l, L_r]``.

    Parameters
    ----------
    x : numpy.ndarray, shape (11,) or (15,)
        Hip mass (kg); for each leg (left, then right) two masses as ``(m, a)`` or, off axis,
        ``(m, a, c)`` (kg, m along from the hip, m across); then the leg lengths (m).
    off_axis : bool
        Whether ``x`` holds the across offsets ``c`` (15 entries) or not (11).
    slope : float
        Slope angle (rad).

    Returns
    -------
    Walker
        The walker (standard gravity, no name).
    """
    per = 3 if off_axis else 2
    legs = []
    k = 1
    for _side in SIDES:
        ms = []
        for _ in range(2):
            ms.append(PointMass(float(x[k]), float(x[k + 1]), float(x[k + 2]) if off_axis else 0.0))
            k += per
        legs.append(ms)
    L_l, L_r = float(x[k]), float(x[k + 1])
    return Walker(slope, float(x[0]), Leg(L_l, tuple(legs[0])), Leg(L_r, tuple(legs[1])))


def _phases(walker: Walker, hip_torque: float) -> dict[str, Phase]:
    torque = TorqueModel(constant=(0.0, hip_torque))
    out: dict[str, Phase] = {}
    for side in SIDES:
        c = coefficients(walker.swing_chain(side))
        L_st, L_sw = walker.leg(side).length, walker.leg(other(side)).length
        p = np.concatenate(
            (pack_chain(c, torque), [L_st, L_sw, math.sin(walker.slope), math.cos(walker.slope)])
        )
        out[side] = Phase(side, p, walker.particles(side), L_st, L_sw, c)
    return out


def stride_map(
    walker: Walker, y0: NDArray[np.float64], *, hip_torque: float = 0.0, rtol: float = 1e-12
) -> NDArray[np.float64]:
    """``[t_left, t_right, y⁺ (4)]``: a left step then a right step from left-stance ``y0``.

    Parameters
    ----------
    walker : Walker
        The walker.
    y0 : numpy.ndarray, shape (4,)
        Post-impact chain state ``[θ1, θ2, θ̇1, θ̇2]`` of the left-stance chain (rad, rad/s).
    hip_torque : float
        Constant torque at the hip joint (N·m; on the swing leg, and its reaction on the
        stance leg, see :class:`passym.chains.torques.TorqueModel`).
    rtol : float
        Relative tolerance of the integrator.

    Returns
    -------
    numpy.ndarray, shape (6,)
        Durations of the left-stance and right-stance steps (s), then the chain state of the
        left-stance chain after the second impact (rad, rad/s).

    Raises
    ------
    RuntimeError
        If either step falls.
    """
    ph = _phases(walker, hip_torque)
    a = take_step(ph[LEFT], ph[RIGHT], y0, rtol=rtol)
    if a.fell:
        raise RuntimeError(f"left step fell: {a.fall_reason}")
    assert a.y_next is not None  # only a fall has no next state
    b = take_step(ph[RIGHT], ph[LEFT], a.y_next, rtol=rtol)
    if b.fell:
        raise RuntimeError(f"right step fell: {b.fall_reason}")
    assert b.y_next is not None
    return np.concatenate(([a.time, b.time], b.y_next))


def _svd_rank(J: NDArray[np.float64], gap: float = 1e-7) -> tuple[int, NDArray[np.float64]]:
    # finite differences of strides integrated at rtol 1e-12 leave ~1e-11 relative noise in
    # null directions; the true directions of a generic walker sit above 1e-5
    s = np.linalg.svd(J, compute_uv=False)
    s = s / s[0]
    return int(np.sum(s > gap)), s


@lru_cache(maxsize=8)
def rank_check(
    off_axis: bool = False, *, seed: int = 0, starts: int = 3, hip_torque: float = 0.3
) -> WalkerRankCheck:
    """Count how many combinations of physical parameters a walker's strides depend on.

    A generic walker near the classic compass gait (2 masses per leg, random positions,
    off the axis when asked; hip mass; unequal leg lengths) walks one left+right stride from
    ``starts`` post-impact states; the Jacobian of [step times, final state] with respect to
    every physical parameter (central differences, columns scaled by the parameter) has a
    clear gap in its singular values. Expected: 7 with a known hip torque, 6 passive (9 and 8
    off axis), equal to :func:`counts`.

    Parameters
    ----------
    off_axis : bool
        Use a walker with masses off the leg axes (15 parameters instead of 11).
    seed : int
        Seed of the random walker and starts.
    starts : int
        Number of post-impact starts whose strides make the Jacobian's rows.
    hip_torque : float
        Known constant hip torque (N·m) of the "with torque" rank.

    Returns
    -------
    WalkerRankCheck
        The ranks and singular values (cached per argument set).

    Raises
    ------
    RuntimeError
        If no start completes a stride for the generic walker.
    """
    rng = np.random.default_rng(seed)
    x0_list = [rng.uniform(8.0, 12.0)]
    for _side in SIDES:
        for a_lo, a_hi in ((0.15, 0.4), (0.5, 0.8)):
            x0_list += [rng.uniform(2.0, 3.0), rng.uniform(a_lo, a_hi)]
            if off_axis:
                x0_list.append(rng.uniform(-0.04, 0.04))
    x0_list += [rng.uniform(0.97, 1.0), rng.uniform(0.97, 1.0)]
    x0 = np.array(x0_list)
    w0 = generic_walker(x0, off_axis)
    y_starts: list[np.ndarray] = []
    for _ in range(200 * starts):
        if len(y_starts) == starts:
            break
        y = np.array(
            [
                math.pi + rng.uniform(0.23, 0.29) - math.radians(3.0),
                -rng.uniform(0.23, 0.29) - math.radians(3.0),
                rng.uniform(-1.15, -1.0),
                rng.uniform(-0.5, -0.2),
            ]
        )
        try:  # keep starts whose stride completes, with and without the torque
            stride_map(w0, y, hip_torque=hip_torque, rtol=1e-9)
            stride_map(w0, y, rtol=1e-9)
        except RuntimeError:
            continue
        y_starts.append(y)
    if len(y_starts) < starts:
        raise RuntimeError("no start completes a stride for the generic walker; try another seed")

    def _out(x: NDArray[np.float64], torque: float) -> NDArray[np.float64]:
        w = generic_walker(x, off_axis)
        return np.concatenate([stride_map(w, y, hip_torque=torque) for y in y_starts])

    def _coef(x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.array(list(kmc_values(generic_walker(x, off_axis), off_axis).values()))

    def _jac(fn: Callable[[NDArray[np.float64]], NDArray[np.float64]]) -> NDArray[np.float64]:
        cols = []
        for i in range(x0.size):
            h = 1e-5 * max(abs(x0[i]), 1e-2)
            xp, xm = x0.copy(), x0.copy()
            xp[i] += h
            xm[i] -= h
            cols.append((fn(xp) - fn(xm)) / (2 * h) * max(abs(x0[i]), 1e-2))
        return np.array(cols).T

    r_c, _ = _svd_rank(_jac(_coef), 1e-8)
    J_t = _jac(lambda x: _out(x, hip_torque))
    J_p = _jac(lambda x: _out(x, 0.0))
    r_t, s_t = _svd_rank(J_t)
    r_p, s_p = _svd_rank(J_p)
    return WalkerRankCheck(
        off_axis,
        int(x0.size),
        int(J_t.shape[0]),
        r_c,
        r_t,
        r_p,
        tuple(float(v) for v in s_t),
        tuple(float(v) for v in s_p),
    )


# ---------------------------------------------------------------------------------------------
# the complete set
# ---------------------------------------------------------------------------------------------
def walker_kmc(walker: Walker, *, check: bool = True) -> dict[str, Any]:
    """Everything that decides the walker's motion, as one JSON-ready dict (SI units).

    Keys: ``kmc`` (both stance chains, G without g; partners when a mass is off axis),
    ``slope`` (rad), ``slope_deg``, ``gravity``, ``reduced`` (the 7/9 quantities) with their
    ``units``, ``independent_set``, ``relations`` and their ``relation_residuals``,
    ``coefficients``/``independent``/``passive_ratios`` counts, ``thesis_table_3_4`` and,
    when ``check``, ``numerical_check`` (:func:`rank_check` for this kind of walker).

    Parameters
    ----------
    walker : Walker
        The walker.
    check : bool
        Add ``numerical_check`` (a :func:`rank_check`; takes seconds the first time).

    Returns
    -------
    dict of str to Any
        The keys above, plus ``name``, ``off_axis``, ``leg_masses`` (hip, left, right; kg),
        ``reduced_units``, ``n_relations`` and ``notes``.
    """
    off = has_off_axis(walker)
    k = kmc_values(walker, off)
    cnt = counts(off)
    data = {
        "name": walker.name,
        "slope": walker.slope,
        "slope_deg": math.degrees(walker.slope),
        "gravity": walker.gravity,
        "off_axis": off,
        "kmc": k,
        "units": dict(UNITS),
        "reduced": reduced_quantities(walker, off),
        "reduced_units": {n: REDUCED_UNITS[n] for n in reduced_quantities(walker, off)},
        "leg_masses": {
            "hip": walker.hip_mass,
            "left": walker.left.mass,
            "right": walker.right.mass,
        },
        "independent_set": independent_names(off),
        "relations": relations(off),
        "relation_residuals": relation_residuals(k),
        **cnt,
        "thesis_table_3_4": {
            s: {n: v["value"] for n, v in thesis_table_3_4(walker, s).items()} for s in SIDES
        },
        "notes": [
            "the walker's motion is decided by these coefficients with the slope and g*G; "
            "leg masses and the hip mass enter only through M_tot",
            "leg lengths are coefficient ratios: L_l = L.M1,2/L.G2, L_r = R.M1,2/R.G2",
        ],
    }
    if check:
        data["numerical_check"] = rank_check(off).as_dict()
    return data


# ---------------------------------------------------------------------------------------------
# the thesis's Table 3.4 (eqs 3.10-3.28) and appendix B
# ---------------------------------------------------------------------------------------------
TABLE_3_4 = {
    # letter: (Table 3.4 entry, our coefficient expression)
    "a": ("M1,1", "M1,1"),
    "b": ("M1,2 = b cos(θ1 − θ2)", "−M1,2"),
    "c": ("M2,2 (missing from the printed table)", "M2,2"),
    "d": ("G1 = d g sin θ1", "G1"),
    "e": ("G2 = e g sin θ2 (printed sin θ1)", "G2"),
    "f": ("Q_pre1,1 = f cos(θ1 − θ2) + g", "L_sw·G1 − M1,2"),
    "g": ("Q_pre1,1 and Q_pre2,1 = g", "M1,1 − L_st·G1"),
    "h": ("Q_pre1,2 = h", "M2,2 − L_sw·G2"),
    "i": ("Q_post1,2 = i + k cos(θ1 − θ2)", "M⁺1,1 (the other stance's M1,1)"),
    "j": ("Q_post1,1 = j + k cos(θ1 − θ2), Q_post2,1 = j", "M⁺2,2 (the other stance's M2,2)"),
    "k": ("Q_post·· = k cos(θ1 − θ2)", "−M⁺1,2 (minus the other stance's M1,2)"),
}


def thesis_table_3_4(walker: Walker, stance: str = LEFT) -> dict[str, dict[str, Any]]:
    """The thesis's coefficients a…k for a ``stance`` step, recomputed from first principles.

    The thesis measures both leg angles along foot→hip, so its cos(θ1 − θ2) is minus ours:
    b, f·cos and k·cos carry that sign. Its Q matrices have rows [whole walker about the new
    contact, trailing leg about the hip] and columns ordered by leg (stance leg, then swing
    leg, before and after the impact alike):

        Q_pre  = [[f cos + g, h], [g, 0]]          Q_post = [[j + k cos, i + k cos], [j, k cos]]

    Off-axis partners have no letter in the thesis (its legs are on axis).

    Parameters
    ----------
    walker : Walker
        The walker.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step (default left).

    Returns
    -------
    dict of str to dict
        Per letter ``"a"`` … ``"k"``: ``value`` (float; kg·m for d and e, kg·m² otherwise,
        off-axis partners ignored), ``table_3_4`` (the thesis's entry) and ``kmc`` (the
        expression in our coefficients).
    """
    k = kmc_values(walker, off_axis=False)
    o, n = PREFIX[stance], PREFIX[other(stance)]
    L_st, L_sw = walker.leg(stance).length, walker.leg(other(stance)).length
    vals = {
        "a": k[f"{o}.M1,1"],
        "b": -k[f"{o}.M1,2"],
        "c": k[f"{o}.M2,2"],
        "d": k[f"{o}.G1"],
        "e": k[f"{o}.G2"],
        "f": L_sw * k[f"{o}.G1"] - k[f"{o}.M1,2"],
        "g": k[f"{o}.M1,1"] - L_st * k[f"{o}.G1"],
        "h": k[f"{o}.M2,2"] - L_sw * k[f"{o}.G2"],
        "i": k[f"{n}.M1,1"],
        "j": k[f"{n}.M2,2"],
        "k": -k[f"{n}.M1,2"],
    }
    return {
        name: {"value": v, "table_3_4": TABLE_3_4[name][0], "kmc": TABLE_3_4[name][1]}
        for name, v in vals.items()
    }


def _thesis_symbols(walker: Walker, stance: str) -> dict[str, float]:
    """The thesis's symbols for a ``stance`` step of a walker with ≤ 2 on-axis masses per leg.

    The only reading under which its correct formulas (b, c, e, h, i) hold: the stance leg has
    length LL and masses m21, m22 at L21, L22 *from its foot*; the swing leg has length LR and
    masses m11, m12 at L11, L12 from its foot; mh is the hip mass. (The thesis's names of the
    legs are not consistent: Fig 3.8 calls m12 the left thigh mass.)
    """
    sym = {"mh": walker.hip_mass}
    for leg_no, side, Lname in ((2, stance, "LL"), (1, other(stance), "LR")):
        leg = walker.leg(side)
        if len(leg.masses) > 2 or any(p.across != 0 for p in leg.masses):
            raise ValueError(
                "the thesis's printed formulas are for at most two on-axis masses per leg"
            )
        ms = list(leg.masses) + [PointMass(1.0, 0.0)] * (2 - len(leg.masses))
        sym[Lname] = leg.length
        for p, pm in enumerate(ms, start=1):
            real = p <= len(leg.masses)
            sym[f"m{leg_no}{p}"] = pm.mass if real else 0.0
            sym[f"L{leg_no}{p}"] = leg.length - pm.along if real else leg.length
    return sym


def printed_formulas(walker: Walker, stance: str = LEFT) -> dict[str, float]:
    """Eqs 3.11-3.13, 3.16-3.17 and 3.23-3.28 exactly as printed, in the thesis's symbols.

    Parameters
    ----------
    walker : Walker
        A walker with at most two on-axis masses per leg.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step (default left).

    Returns
    -------
    dict of str to float
        Letters ``"a"`` … ``"k"`` (kg·m for d and e, kg·m² otherwise), typos included.

    Raises
    ------
    ValueError
        If a leg has more than two masses or a mass off its axis.
    """
    s = _thesis_symbols(walker, stance)
    mh, LL, LR = s["mh"], s["LL"], s["LR"]
    m11, m12, m21, m22 = s["m11"], s["m12"], s["m21"], s["m22"]
    L11, L12, L21, L22 = s["L11"], s["L12"], s["L21"], s["L22"]
    return {
        "a": m22 * L21**2 + m21 * L22**2 + LL**2 * (mh + m12 + m11),  # (3.11)
        "b": -LL * ((LR - L12) * m12 + m11 * (LR - L11)),  # (3.12)
        "c": m12 * (LR - L12) ** 2 + m11 * (LR - L11) ** 2,  # (3.13)
        "d": m22 * L21 + m21 * L22 + LL * (mh + m12 + m11),  # (3.16)
        "e": m12 * (LR - L12) + m11 * (LR - L11),  # (3.17)
        "f": (
            LL * m22 * L11 + m21 * LR * L22 + LL * m12 * L12 + LL * LR * mh + m22 * LR * L21
        ),  # (3.23)
        "g": -m21 * (LL - L21) * L21 - m22 * (LL - L22) * L21,  # (3.24)
        "h": -(LR - L12) * m12 * L12 - m11 * (LR - L11) * L11,  # (3.25)
        "j": (
            (LL - L21) ** 2 * m21 + (LL - L22) ** 2 * m22 + 2 * (LL - L21) * (LL - L22) * m22
        ),  # (3.26)
        "k": -LR * ((LL - L21) * (m21 + m22) + (LL - L22) * m22),  # (3.27)
        "i": m11 * L11**2 + m12 * L12**2 + LR**2 * mh + LR**2 * m22 + LR**2 * m21,  # (3.28)
    }


def appendix_b_formulas(walker: Walker, stance: str = LEFT) -> dict[str, float]:
    """Eqs B.13-B.18 as printed (the nine-mass model with shanks removed), on ≤ 2 masses per leg.

    Per leg X, thigh masses mt1X at a2X and mt2X at a2X + b2X from the hip; the sums
    (a1X + b1X + b2X + c1X + c2X) and (a1X + b1X + c1X + c2X) are those masses' distances from
    the foot. The stance leg is "L" (length LL), the swing leg "R".

    Parameters
    ----------
    walker : Walker
        A walker with at most two on-axis masses per leg.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step (default left).

    Returns
    -------
    dict of str to float
        Letters ``"f"``, ``"g"``, ``"h"``, ``"j"``, ``"k"``, ``"i"`` (kg·m²).

    Raises
    ------
    ValueError
        If a leg has more than two masses or a mass off its axis.
    """
    s = _thesis_symbols(walker, stance)
    mh, LL, LR = s["mh"], s["LL"], s["LR"]
    # stance leg (L): mt1L, mt2L with distances from the hip a2L, a2L + b2L
    mt1L, mt2L = s["m21"], s["m22"]
    a2L, b2L = LL - s["L21"], s["L21"] - s["L22"]
    dL1, dL2 = s["L21"], s["L22"]  # (a1L+b1L+b2L+c1L+c2L), (a1L+b1L+c1L+c2L)
    mt1R, mt2R = s["m11"], s["m12"]
    a2R, b2R = LR - s["L11"], s["L11"] - s["L12"]
    dR1, dR2 = s["L11"], s["L12"]
    return {
        "f": LL * mt2R * dR2 + mt1L * LR * dL1 + LL * mt1R * dR1 + LL * LR * mh + mt2L * LR * dL2,
        "g": -mt1L * a2L * dL1 - mt2L * (a2L + b2L) * dL2,
        "h": -a2R * mt1R * dR1 - mt2R * (a2R + b2R) * dR2,
        "j": a2L**2 * mt1L + a2L**2 * mt2L + b2L**2 * mt2L + 2 * a2L * b2L * mt2L,
        "k": -LR * (a2L * mt1L + a2L * mt2L + b2L * mt2L),
        "i": mt2R * dR2**2 + mt1R * dR1**2 + LR**2 * mh + LR**2 * mt2L + LR**2 * mt1L,
    }


def appendix_b_q_post_12(
    walker: Walker, q1: float, q2: float, *, corrected: bool, stance: str = LEFT
) -> float:
    """Eq. B.8 (Q_post1,2 before simplification) at thesis angles q1, q2, read literally
    (``corrected=False``) or with its parenthesis moved and the sign of its first mt1L term
    reversed (``corrected=True``), which then equals ``i + k cos(q1 − q2)`` (B.18, B.17).

    Parameters
    ----------
    walker : Walker
        A walker with at most two on-axis masses per leg.
    q1, q2 : float
        The thesis's leg angles (rad).
    corrected : bool
        Evaluate the corrected form instead of the literal print.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step (default left).

    Returns
    -------
    float
        Q_post1,2 (kg·m²).

    Raises
    ------
    ValueError
        If a leg has more than two masses or a mass off its axis.
    """
    s = _thesis_symbols(walker, stance)
    mh, LR = s["mh"], s["LR"]
    mt1L, mt2L = s["m21"], s["m22"]
    a2L, b2L = s["LL"] - s["L21"], s["L21"] - s["L22"]
    mt1R, mt2R, dR1, dR2 = s["m11"], s["m12"], s["L11"], s["L12"]
    c1, c2, s1, s2 = math.cos(q1), math.cos(q2), math.sin(q1), math.sin(q2)
    head = mt2R * dR2**2 + mt1R * dR1**2 + LR**2 * mh
    if corrected:
        return (
            head
            - LR * mt2L * c2 * (c1 * (a2L + b2L) - LR * c2)
            - LR * mt2L * s2 * (s1 * (a2L + b2L) - LR * s2)
            + LR * mt1L * c2 * (LR * c2 - a2L * c1)
            + LR * mt1L * s2 * (LR * s2 - a2L * s1)
        )
    return (
        head
        - LR * mt2L * c2 * (c1 * (a2L + b2L))
        - LR * c2
        - LR * mt2L * s2 * (s1 * (a2L + b2L))
        - LR * mt1L * c2 * (LR * c2 - a2L * c1)
        + LR * mt1L * s2 * (LR * s2 - a2L * s1)
    )


PRINTED_TYPOS = {
    "a": "(3.11) m22·L21² + m21·L22²: stance-leg mass indices swapped; "
    "should be m21·L21² + m22·L22²",
    "d": "(3.16) m22·L21 + m21·L22: the same swap; should be m21·L21 + m22·L22",
    "f": "(3.23) LL·m22·L11, m21·LR·L22 and m22·LR·L21 should be LL·m11·L11, m21·LR·L21 "
    "and m22·LR·L22 (B.13 is right)",
    "g": "(3.24) second term −m22(LL − L22)·L21 should end in L22 (B.14 is right)",
    "j": "(3.26) the term 2(LL − L21)(LL − L22)·m22 is spurious: B.16's (a2 + b2)² was "
    "expanded with b2 read as LL − L22 instead of L21 − L22 (B.16 is right)",
    "k": "(3.27) (LL − L21)(m21 + m22) should be (LL − L21)·m21, the same misreading "
    "(B.17 is right)",
}
TABLE_TYPOS = (
    "Table 3.4 lists M2,1 = b cos(θ1 − θ2) twice over (M1,2 and M2,1) and omits M2,2 = c",
    "Table 3.4 gives Q_post2,1 = j + k cos(θ1 − θ2); eq. 3.22 (and B.9) have j",
    "eq. 3.15 gives G2 = e sin(θ1) g; the swing leg's term is e sin(θ2) g",
    "eq. B.8 (Q_post1,2) as printed has a misplaced parenthesis in the mt2L term and the sign of "
    "the mt1L cos(q2) term reversed; only then does it reduce to i + k cos(q1 − q2) (B.18, B.17)",
    "§3.2.2 solves 'eleven KMC equations' (a…k): they depend on only 7 quantities (6 ratios "
    "for passive motion), so 11 equations in the thesis's unknowns are dependent",
)


def printed_formula_check(walker: Walker, stance: str = LEFT) -> dict[str, dict[str, Any]]:
    """Each printed formula (3.11-3.28 and B.13-B.18) against the derivation, with the typo.

    Returns per letter ``derived``, ``printed`` (eq. 3.x), ``rel_diff``, ``appendix_b``
    (where B gives it) and its ``rel_diff_b``, and ``typo`` (None where the print is right).

    Parameters
    ----------
    walker : Walker
        A walker with at most two on-axis masses per leg.
    stance : str
        ``"left"`` or ``"right"``: the stance leg of the step (default left).

    Returns
    -------
    dict of str to dict
        Per letter ``"a"`` … ``"k"`` the entries above (values in kg·m or kg·m², relative
        differences dimensionless, ``typo`` a str or None).

    Raises
    ------
    ValueError
        If a leg has more than two masses or a mass off its axis.
    """
    derived = {n: v["value"] for n, v in thesis_table_3_4(walker, stance).items()}
    printed = printed_formulas(walker, stance)
    appb = appendix_b_formulas(walker, stance)
    out: dict[str, dict[str, Any]] = {}
    for name, d in derived.items():
        p = printed[name]
        den = max(abs(d), abs(p))
        row: dict[str, Any] = {
            "derived": d,
            "printed": p,
            "rel_diff": 0.0 if den == 0 else abs(p - d) / den,
            "typo": PRINTED_TYPOS.get(name),
        }
        if name in appb:
            b = appb[name]
            den = max(abs(d), abs(b))
            row["appendix_b"] = b
            row["rel_diff_b"] = 0.0 if den == 0 else abs(b - d) / den
        out[name] = row
    return out


def printed_formula_mismatch(a: Walker, b: Walker) -> dict[str, dict[str, dict[str, float]]]:
    """Per stance and letter, the relative difference of walkers ``a`` and ``b`` by the printed
    formulas (``printed``) and by the derivation (``derived``). For an exact pair the derived
    differences vanish while the printed ones need not: matching on the printed formulas
    rejects exact matches (e.g. base.toml vs asymmetric.toml differ by up to ~22.5 % in j).

    Parameters
    ----------
    a, b : Walker
        The two walkers (each with at most two on-axis masses per leg).

    Returns
    -------
    dict
        ``out[stance][letter] = {"printed": d_p, "derived": d_d}`` for stance ``"left"``
        and ``"right"``: relative differences ``|x − y| / max(|x|, |y|)`` (0 when both vanish).

    Raises
    ------
    ValueError
        If a leg has more than two masses or a mass off its axis.
    """
    out: dict[str, dict[str, dict[str, float]]] = {}
    for st in SIDES:
        pa, pb = printed_formulas(a, st), printed_formulas(b, st)
        da = {n: v["value"] for n, v in thesis_table_3_4(a, st).items()}
        db = {n: v["value"] for n, v in thesis_table_3_4(b, st).items()}

        def rel(x: float, y: float) -> float:
            den = max(abs(x), abs(y))
            return 0.0 if den == 0 else abs(x - y) / den

        out[st] = {n: {"printed": rel(pa[n], pb[n]), "derived": rel(da[n], db[n])} for n in da}
    return out
