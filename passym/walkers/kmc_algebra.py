"""The walker's KMCs written out: coefficients of both stance chains, the 7 (9 off axis)
reduced quantities they are made of, their relations and counts, and the impact in
coefficients. The derivation is in :mod:`passym.walkers.kmc`.

Arguments, the same for every function here: ``walker`` the walker; ``off_axis`` include the
off-axis partners (``M1,2s``, ``G1c``, ``G2c``) and the across moments; where it may be
``None`` (the default), only when a mass sits off its leg's axis (:func:`has_off_axis`);
``round_feet`` include the foot coefficients ``GR = M_tot R_st`` and ``MR = M_tot R_st²``
of each stance chain (:data:`ROUND_NAMES`) and the radii ``R_l``, ``R_r``; where it may be
``None`` (the default), only when the walker has a round foot. With round feet the chains'
coefficients are those of the chain based at the stance foot's centre, so the leg-length
ratios ``M1,2/G2`` are ``l = L − R`` (hip to foot centre); at R = 0 nothing changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .constants import KMC_UNITS
from .model import LEFT, RIGHT, Leg, Walker, other, swing_coefficient_arrays

SIDES = (LEFT, RIGHT)
PREFIX = {LEFT: "L", RIGHT: "R"}
CHAIN_NAMES = ("M1,1", "M1,2", "M2,2", "G1", "G2")
PARTNER_NAMES = ("M1,2s", "G1c", "G2c")
#: the round-foot coefficients of each stance chain: ``GR = M_tot R_st`` (kg·m, read with
#: the G's: it enters the gravity row as ``g GR sin γ``) and ``MR = M_tot R_st²`` (kg·m²)
ROUND_NAMES = ("GR", "MR")
UNITS = KMC_UNITS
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
    "R_l": "m",
    "R_r": "m",
}


# ---------------------------------------------------------------------------------------------
# coefficients and reduced quantities
# ---------------------------------------------------------------------------------------------
def has_off_axis(walker: Walker) -> bool:
    """Whether any leg mass sits off its leg's axis.

    Parameters
    ----------
    walker : Walker

    Returns
    -------
    bool
        True when some point mass of either leg has a non-zero ``across`` offset.
    """
    return any(p.across != 0 for side in SIDES for p in walker.leg(side).masses)


def coefficient_names(off_axis: bool = False, round_feet: bool = False) -> list[str]:
    """``L.M1,1 … R.G2`` (and the partners ``L.M1,2s, L.G1c, L.G2c, R.…`` off axis; then
    ``L.GR, L.MR, R.GR, R.MR`` with round feet).

    Parameters
    ----------
    off_axis, round_feet : bool

    Returns
    -------
    names : list of str
        The 10 (16 off axis; 4 more with round feet) coefficient names, left-stance chain
        first.
    """
    names = [f"{PREFIX[s]}.{n}" for s in SIDES for n in CHAIN_NAMES]
    if off_axis:
        names += [f"{PREFIX[s]}.{n}" for s in SIDES for n in PARTNER_NAMES]
    if round_feet:
        names += [f"{PREFIX[s]}.{n}" for s in SIDES for n in ROUND_NAMES]
    return names


#: the last two walkers' values (walkers are frozen): a search compares BASE with every
#: candidate, so BASE's values are computed once
_LAST_KMC: list[tuple[Walker, tuple[bool, bool], dict[str, float]]] = []


def kmc_values(
    walker: Walker, off_axis: bool | None = None, round_feet: bool | None = None
) -> dict[str, float]:
    """Both stance chains' coefficients (SI, G without g), computed from the swing chains.

    Parameters
    ----------
    walker, off_axis, round_feet : Walker, bool or None

    Returns
    -------
    coefficients : dict of str to float
        Coefficients by name (:func:`coefficient_names` order): M (and MR) in kg·m², G (and
        GR) in kg·m; :func:`kmc_arrays` of the one walker.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    rf = walker.round_feet if round_feet is None else round_feet
    for last in tuple(_LAST_KMC):  # a snapshot: safe against another thread's write
        if last[0] is walker and last[1] == (off, rf):
            return dict(last[2])
    out = {k: float(v[0]) for k, v in kmc_arrays([walker], off, rf).items()}
    _LAST_KMC[:] = [(walker, (off, rf), dict(out)), *_LAST_KMC[:1]]
    return out


def kmc_arrays(
    walkers: Sequence[Walker], off_axis: bool = False, round_feet: bool = False
) -> dict[str, NDArray[np.float64]]:
    """:func:`kmc_values` of many walkers at once, one array entry per walker.

    The values are the walkers' swing-chain coefficients, computed on arrays for all
    walkers at once (:func:`passym.walkers.model.swing_coefficient_arrays`).

    Parameters
    ----------
    walkers : sequence of Walker
        The walkers (W of them).
    off_axis, round_feet : bool
        List the partners, the foot coefficients (for every walker alike).

    Returns
    -------
    dict of str to numpy.ndarray, shape (W,)
        Coefficient name (:func:`coefficient_names` order) to the walkers' values (M, MR in
        kg·m²; G, GR in kg·m).
    """
    Mc, Ms, Gs, Gc = swing_coefficient_arrays(walkers)
    # rows: M1,1 M1,2 M2,2 G1 G2 | M1,2s G1c G2c of the left-stance then right-stance chain
    vals = [
        (Mc[:, j, 0, 0], Mc[:, j, 0, 1], Mc[:, j, 1, 1], Gs[:, j, 0], Gs[:, j, 1],
         Ms[:, j, 0, 1], Gc[:, j, 0], Gc[:, j, 1])
        for j in range(2)
    ]  # fmt: skip
    out: dict[str, NDArray[np.float64]] = {}
    for j, side in enumerate(SIDES):
        for i, n in enumerate(CHAIN_NAMES):
            out[f"{PREFIX[side]}.{n}"] = vals[j][i]
    if off_axis:
        for j, side in enumerate(SIDES):
            for i, n in enumerate(PARTNER_NAMES):
                out[f"{PREFIX[side]}.{n}"] = vals[j][5 + i]
    if round_feet:
        for side in SIDES:
            MR = [(w.total_mass, w.leg(side).foot_radius) for w in walkers]
            out[f"{PREFIX[side]}.GR"] = np.array([M * R for M, R in MR], dtype=float)
            out[f"{PREFIX[side]}.MR"] = np.array([M * R**2 for M, R in MR], dtype=float)
    return out


def leg_moments(leg: Leg) -> dict[str, float]:
    """Length, mass, S1 = Σ m a, C = Σ m c and S2 = Σ m (a² + c²) of one leg about the hip.

    Parameters
    ----------
    leg : Leg

    Returns
    -------
    dict of str to float
        ``L`` (m), ``m`` (kg), ``S1`` (kg·m), ``C`` (kg·m) and ``S2`` (kg·m²).
    """
    s1, c1 = leg.first_moment
    return {"L": leg.length, "m": leg.mass, "S1": s1, "C": c1, "S2": leg.second_moment}


def reduced_quantities(
    walker: Walker, off_axis: bool | None = None, round_feet: bool | None = None
) -> dict[str, float]:
    """The 7 (9 off axis; 2 more with round feet) quantities the walker's motion depends on
    (see the module docstring).

    Parameters
    ----------
    walker, off_axis, round_feet : Walker, bool or None

    Returns
    -------
    dict of str to float
        ``M_tot``, ``L_l``, ``L_r`` (hip to the foot's lowest point), ``S1_l``, ``S2_l``,
        ``S1_r``, ``S2_r`` (and ``C_l``, ``C_r`` off axis; ``R_l``, ``R_r`` the foot radii
        with round feet), in the units of :data:`REDUCED_UNITS`.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    rf = walker.round_feet if round_feet is None else round_feet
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
    if rf:
        out["R_l"], out["R_r"] = walker.left.foot_radius, walker.right.foot_radius
    return out


def kmc_from_reduced(q: dict[str, float]) -> dict[str, float]:
    """The coefficients written out from the reduced quantities (the hand formulas).

    Parameters
    ----------
    q : dict of str to float
        Reduced quantities as from :func:`reduced_quantities` (units of
        :data:`REDUCED_UNITS`); with ``C_l`` and ``C_r`` the partners are written too, with
        ``R_l`` and ``R_r`` the foot coefficients (and the chains' lengths are ``L − R``).

    Returns
    -------
    dict of str to float
        Both stance chains' coefficients (M in kg·m², G in kg·m, without g).
    """
    out: dict[str, float] = {}
    for st, sw, p in (("l", "r", "L"), ("r", "l", "R")):
        L = q[f"L_{st}"] - q.get(f"R_{st}", 0.0)
        out[f"{p}.M1,1"] = q["M_tot"] * L**2 - 2 * L * q[f"S1_{st}"] + q[f"S2_{st}"]
        out[f"{p}.M1,2"] = L * q[f"S1_{sw}"]
        out[f"{p}.M2,2"] = q[f"S2_{sw}"]
        out[f"{p}.G1"] = q["M_tot"] * L - q[f"S1_{st}"]
        out[f"{p}.G2"] = q[f"S1_{sw}"]
    if "C_l" in q:
        for st, sw, p in (("l", "r", "L"), ("r", "l", "R")):
            out[f"{p}.M1,2s"] = (q[f"L_{st}"] - q.get(f"R_{st}", 0.0)) * q[f"C_{sw}"]
            out[f"{p}.G1c"] = -q[f"C_{st}"]
            out[f"{p}.G2c"] = q[f"C_{sw}"]
    if "R_l" in q:
        for st, p in (("l", "L"), ("r", "R")):
            out[f"{p}.GR"] = q["M_tot"] * q[f"R_{st}"]
            out[f"{p}.MR"] = q["M_tot"] * q[f"R_{st}"] ** 2
    return out


def reduced_from_kmc(k: dict[str, float]) -> dict[str, float]:
    """Invert :func:`kmc_from_reduced` from the independent coefficients.

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients (M in kg·m², G in kg·m). Read: ``L.M1,2``, ``L.M2,2``,
        ``L.G1``, ``L.G2``, ``R.M1,2``, ``R.M2,2``, ``R.G2`` (and ``L.G1c``, ``R.G1c``,
        ``L.GR``, ``R.GR`` when present); the others are not used.

    Returns
    -------
    dict of str to float
        The reduced quantities (see :func:`reduced_quantities`; units of
        :data:`REDUCED_UNITS`), with ``C_l``, ``C_r`` when ``k`` has the partners and
        ``R_l``, ``R_r`` when it has the foot coefficients.
    """
    l_l = k["L.M1,2"] / k["L.G2"]  # hip to foot centre: L − R
    l_r = k["R.M1,2"] / k["R.G2"]
    S1_l, S2_l, S1_r, S2_r = k["R.G2"], k["R.M2,2"], k["L.G2"], k["L.M2,2"]
    M_tot = (k["L.G1"] + S1_l) / l_l
    R_l, R_r = k.get("L.GR", 0.0) / M_tot, k.get("R.GR", 0.0) / M_tot
    q = {
        "M_tot": M_tot,
        "L_l": l_l + R_l,
        "L_r": l_r + R_r,
        "S1_l": S1_l,
        "S2_l": S2_l,
        "S1_r": S1_r,
        "S2_r": S2_r,
    }
    if "L.G1c" in k:
        q["C_l"], q["C_r"] = -k["L.G1c"], -k["R.G1c"]
    if "L.GR" in k:
        q["R_l"], q["R_r"] = R_l, R_r
    return q


def independent_names(off_axis: bool = False, round_feet: bool = False) -> list[str]:
    """One independent set: every left-stance coefficient plus R.M1,2, R.M2,2 (and L.G1c,
    R.G1c; L.GR, R.GR with round feet).

    From them: S1_r = L.G2, S2_r = L.M2,2, l_l = L.M1,2/L.G2, S2_l = R.M2,2,
    S1_l = (S2_l − L.M1,1 + l_l L.G1)/l_l, M_tot = (L.G1 + S1_l)/l_l, l_r = R.M1,2/S1_l,
    R_l = L.GR/M_tot, R_r = R.GR/M_tot (``l = L − R``; ``l = L`` for point feet).

    Parameters
    ----------
    off_axis, round_feet : bool

    Returns
    -------
    independent : list of str
        The 7 (9 off axis; 2 more with round feet) coefficient names.
    """
    names = ["L.M1,1", "L.M1,2", "L.M2,2", "L.G1", "L.G2", "R.M1,2", "R.M2,2"]
    if off_axis:
        names += ["L.G1c", "R.G1c"]
    if round_feet:
        names += ["L.GR", "R.GR"]
    return names


def relations(off_axis: bool = False, round_feet: bool = False) -> list[str]:
    """The identities the coefficients obey (L_l = L.M1,2/L.G2, L_r = R.M1,2/R.G2: with round
    feet these are the hip-to-foot-centre lengths L − R).

    Parameters
    ----------
    off_axis, round_feet : bool

    Returns
    -------
    identities : list of str
        3 (7 off axis; 2 more with round feet) identities as readable text, each optionally
        followed by three spaces and a comment in parentheses.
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
    if round_feet:
        out += [
            "L.MR*(L.G1 + R.G2) = L_l*L.GR^2   (= M_tot R_l^2, times M_tot L_l)",
            "R.MR*(R.G1 + L.G2) = L_r*R.GR^2   (= M_tot R_r^2, times M_tot L_r)",
        ]
    return out


def relation_residuals(k: dict[str, float]) -> dict[str, float]:
    """Relative residual of each identity in :func:`relations` for the coefficients ``k``.

    Parameters
    ----------
    k : dict of str to float
        Walker coefficients (M in kg·m², G in kg·m); off axis when ``L.G1c`` is present,
        round feet when ``L.GR`` is.

    Returns
    -------
    dict of str to float
        Identity text (without its comment) to ``|a − b| / max(|a|, |b|, |s|)``
        (dimensionless), with ``s`` the identity's reference magnitude: M1,1 for the
        trailing-leg identities, the pair's magnitude for the partners, none for M_tot; 0
        where the denominator vanishes.
    """
    off, rf = "L.G1c" in k, "L.GR" in k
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
    if rf:
        pairs += [
            (k["L.MR"] * (k["L.G1"] + k["R.G2"]), L_l * k["L.GR"] ** 2, None),
            (k["R.MR"] * (k["R.G1"] + k["L.G2"]), L_r * k["R.GR"] ** 2, None),
        ]
    out = {}
    for rel, (a, b, scale) in zip(relations(off, rf), pairs, strict=True):
        den = max(abs(a), abs(b)) if scale is None else max(abs(scale), abs(a), abs(b))
        out[rel.split("   ")[0]] = 0.0 if den == 0 else abs(a - b) / den
    return out


def counts(off_axis: bool = False, round_feet: bool = False) -> dict[str, int]:
    """Coefficients (both chains), independent quantities, and ratios for passive motion.

    Parameters
    ----------
    off_axis : bool
        Count for a walker with off-axis masses.
    round_feet : bool
        Count for a walker with round feet (4 more coefficients, 2 more independent).

    Returns
    -------
    dict of str to int
        ``coefficients`` (10 or 16; +4), ``n_relations`` (3 or 7; +2), ``independent`` (7 or
        9; +2) and ``passive_ratios`` (6 or 8; +2: the common mass scale drops out).
    """
    n_coef = (16 if off_axis else 10) + (4 if round_feet else 0)
    independent = (9 if off_axis else 7) + (2 if round_feet else 0)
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

    Raises
    ------
    ValueError
        For coefficients with a non-zero foot radius (``L.GR``, ``R.GR``): the rolling
        impact is :func:`passym.walkers.contact.rolling_impact`.
    """
    if k.get("L.GR", 0.0) or k.get("R.GR", 0.0):
        raise ValueError("impact_matrices: the point-foot impact; round feet roll (rolling_impact)")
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
