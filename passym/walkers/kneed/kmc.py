"""The KMCs of a kneed walker: which coefficients decide each phase and each impact.

Notes
-----
**Derivation** (first principles, from :mod:`passym.chains.coefficients`; appendix B of the
thesis prints the heel-strike letters with typos, see :mod:`passym.walkers.kmc_printed`).
Per leg k (``l``, ``r``) with thigh length ``Lt_k``, leg length ``L_k`` (hip to foot, knee
extended), thigh masses at ``a`` from the hip and shank masses at ``x`` from the knee
(``c`` across, either segment), let

    S1t_k = Σ_thigh m a + Lt m_shank          (thigh about the hip, shank lumped at the knee)
    S2t_k = Σ_thigh m (a² + c²) + Lt² m_shank
    S1s_k = Σ_shank m x,  S2s_k = Σ_shank m (x² + c²)     (shank about the knee)
    Ct_k = Σ_thigh m c,   Cs_k = Σ_shank m c               (across, 0 on axis)
    M_tot = hip + all four segments

The composite (locked) leg's moments about the hip are then
``S1_k = S1t_k + S1s_k``, ``S2_k = S2t_k + 2 Lt_k S1s_k + S2s_k``, ``C_k = Ct_k + Cs_k``.

**Unlocked swing** (stance st, swing sw; :meth:`KneedWalker.unlocked_chain`, links stance
leg / swing thigh / swing shank), prefix ``UL.`` (left stance) or ``UR.``:

    M1,1 = M_tot L_st² − 2 L_st S1_st + S2_st     G1 = M_tot L_st − S1_st
    M1,2 = L_st S1t_sw    M1,3 = L_st S1s_sw     M2,3 = Lt_sw S1s_sw
    M2,2 = S2t_sw         M3,3 = S2s_sw          G2 = S1t_sw       G3 = S1s_sw
    partners: M1,2s = L_st Ct_sw, M1,3s = L_st Cs_sw, M2,3s = Lt_sw Cs_sw,
              G1c = −C_st, G2c = Ct_sw, G3c = Cs_sw

**Knee strike** conserves the stance leg's generalised momentum ``p1`` and the swing leg's
angular momentum about the hip ``p2 + p3`` (``p = M(θ) θ̇``; the generalised momentum of an
absolute angle is the angular momentum of everything beyond that joint about it, minus
what lies beyond the next joint). With the knee extended, θ3 = θ2, so it reads only the
unlocked chain's coefficients (:func:`knee_strike_from_kmc`).

**Locked swing** (prefix ``L.``/``R.``, the compass KMCs of :mod:`passym.walkers.kmc` on
:meth:`KneedWalker.locked_walker`): the unlocked chain with links 2 and 3 glued,

    M1,1 = M1,1u   M1,2 = M1,2u + M1,3u   M2,2 = M2,2u + 2 M2,3u + M3,3u
    G1 = G1u       G2 = G2u + G3u         (partners: M1,2s = M1,2su + M1,3su, G2c = G2cu + G3cu)

(:func:`locked_from_unlocked`).

**Heel strike** is the compass impact of the locked walker: appendix B's six letters f, g,
h, i, j, k (``f = L_sw G1 − M1,2``, ``g = M1,1 − L_st G1``, ``h = M2,2 − L_sw G2``, ``i``,
``j``, ``k`` the new stance's M1,1, M2,2, −M1,2) are locked coefficients, so unlocked
ones; the release of the new swing knee (straight, no relative rate) has no parameter.

**Guards**: knee extension (θ2 = θ3, none), hip height and heel strike (L_st, L_sw, γ);
the lengths are ratios ``L_l = UL.M1,2 / UL.G2``, ``Lt_r = UL.M2,3 / UL.G3``.

So the two unlocked chains' 18 coefficients (30 off axis) with γ and g·G decide the whole
step; they depend on **13 quantities** (M_tot and per leg L, Lt, S1t, S2t, S1s, S2s; 17 off
axis with Ct, Cs), obey 5 relations (13 off axis), and a passive walker drops the common
mass scale: 12 (16) ratios. Checked numerically by
:func:`passym.walkers.kneed.kmc_rank.kneed_rank_check`.

**Freedom** (walkers that walk exactly alike, :func:`kneed_twin`): the hip mass and each
segment's total mass enter only through M_tot and the moments above. Mass may move between
the hip and the segments, and between points of one segment, as long as each thigh's
(S1t, S2t) and each shank's (S1s, S2s) stay; a shank may even gain mass δ at fixed moments
about the knee if its thigh gives up δ·Lt of S1t and δ·Lt² of S2t (the shank mass counts
in the thigh's moments as a point at the knee). Knee height Lt, leg length, and every
moment are not free.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import override

from ...chains.coefficients import ChainCoefficients, coefficients
from ...chains.dynamics import mass_matrix
from ...chains.model import PointMass
from ...core.results import Result
from ..kmc import walker_kmc
from ..kmc_printed import thesis_table_3_4
from ..model import LEFT, RIGHT
from .model import KneedLeg, KneedWalker, Segment

FloatArray = NDArray[np.float64]

SIDES = (LEFT, RIGHT)
#: Prefix of each unlocked chain's coefficients (by stance side).
UNLOCKED_PREFIX = {LEFT: "UL", RIGHT: "UR"}
#: Appendix B's heel-strike letters, as in :func:`passym.walkers.kmc_printed.thesis_table_3_4`.
HEEL_STRIKE_LETTERS = ("f", "g", "h", "i", "j", "k")
_SUFFIX = {LEFT: "l", RIGHT: "r"}
_LEG_NAMES = ("L", "Lt", "S1t", "S2t", "S1s", "S2s")
_ACROSS_NAMES = ("Ct", "Cs")
REDUCED_UNITS = {
    "M_tot": "kg",
    "L": "m",
    "Lt": "m",
    "S1t": "kg*m",
    "S2t": "kg*m^2",
    "S1s": "kg*m",
    "S2s": "kg*m^2",
    "Ct": "kg*m",
    "Cs": "kg*m",
}


def has_off_axis(walker: KneedWalker) -> bool:
    """Whether any segment mass sits off its segment's axis.

    Parameters
    ----------
    walker : KneedWalker

    Returns
    -------
    bool
        True when some point mass has a non-zero ``across`` offset.
    """
    return any(
        p.across != 0
        for side in SIDES
        for seg in (walker.leg(side).thigh, walker.leg(side).shank)
        for p in seg.masses
    )


def _side(s: str) -> str:
    return RIGHT if s == LEFT else LEFT


def unlocked_kmc(walker: KneedWalker, off_axis: bool | None = None) -> dict[str, float]:
    """Both unlocked chains' coefficients, ``UL.M1,1 … UR.G3`` (SI, G without g).

    Parameters
    ----------
    walker : KneedWalker
    off_axis : bool or None
        Include the partners (``M1,2s``, ``G1c`` …); None: when a mass is off axis.

    Returns
    -------
    dict of str to float
        9 coefficients per stance side (15 off axis), M in kg·m², G in kg·m.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    out: dict[str, float] = {}
    for side in SIDES:
        c = coefficients(walker.unlocked_chain(side))
        k = ChainCoefficients(c.Mc, c.Ms, c.Gs, c.Gc, c.gravity, off).kmc()
        out.update({f"{UNLOCKED_PREFIX[side]}.{n}": v for n, v in k.items()})
    return out


def _chain(k: dict[str, float], side: str, gravity: float = 1.0) -> ChainCoefficients:
    """The unlocked chain of ``side`` rebuilt from prefixed coefficients."""
    p = UNLOCKED_PREFIX[side] + "."
    return ChainCoefficients.from_kmc(
        {n[len(p) :]: v for n, v in k.items() if n.startswith(p)}, gravity
    )


def locked_from_unlocked(k: dict[str, float]) -> dict[str, float]:
    """The locked walker's compass KMCs (``L.M1,1 … R.G2``) from the unlocked chains' alone.

    Parameters
    ----------
    k : dict of str to float
        Unlocked coefficients (:func:`unlocked_kmc`); partners, when present, are carried.

    Returns
    -------
    dict of str to float
        As :func:`passym.walkers.kmc.kmc_values` of the locked walker (module docstring).
    """
    out: dict[str, float] = {}
    partners: dict[str, float] = {}
    off = any(n.endswith(("s", "c")) for n in k)
    for side in SIDES:
        c = _chain(k, side)
        p = "L" if side == LEFT else "R"
        out[f"{p}.M1,1"] = float(c.Mc[0, 0])
        out[f"{p}.M1,2"] = float(c.Mc[0, 1] + c.Mc[0, 2])
        out[f"{p}.M2,2"] = float(c.Mc[1, 1] + 2 * c.Mc[1, 2] + c.Mc[2, 2])
        out[f"{p}.G1"] = float(c.Gs[0])
        out[f"{p}.G2"] = float(c.Gs[1] + c.Gs[2])
        partners[f"{p}.M1,2s"] = float(c.Ms[0, 1] + c.Ms[0, 2])
        partners[f"{p}.G1c"] = float(c.Gc[0])
        partners[f"{p}.G2c"] = float(c.Gc[1] + c.Gc[2])
    if off:
        for p in ("L", "R"):
            for n in ("M1,2s", "G1c", "G2c"):
                out[f"{p}.{n}"] = partners[f"{p}.{n}"]
    return out


def reduced_quantities(walker: KneedWalker, off_axis: bool | None = None) -> dict[str, float]:
    """The 13 (17 off axis) quantities a kneed walker's motion depends on (module docstring).

    Parameters
    ----------
    walker : KneedWalker
    off_axis : bool or None
        Include ``Ct_*``, ``Cs_*``; None: when a mass is off axis.

    Returns
    -------
    dict of str to float
        ``M_tot``, then per leg (``_l``, ``_r``) ``L``, ``Lt``, ``S1t``, ``S2t``, ``S1s``,
        ``S2s``, then off axis ``Ct_l``, ``Cs_l``, ``Ct_r``, ``Cs_r``; units :data:`REDUCED_UNITS` by the name's stem.
    """
    off = has_off_axis(walker) if off_axis is None else off_axis
    out = {"M_tot": walker.total_mass}
    for side in SIDES:
        leg, s = walker.leg(side), _SUFFIX[side]
        th, sh, lt = leg.thigh, leg.shank, leg.thigh.length
        out[f"L_{s}"] = leg.length
        out[f"Lt_{s}"] = lt
        out[f"S1t_{s}"] = sum(p.mass * p.along for p in th.masses) + lt * sh.mass
        out[f"S2t_{s}"] = sum(p.mass * (p.along**2 + p.across**2) for p in th.masses)
        out[f"S2t_{s}"] += lt**2 * sh.mass
        out[f"S1s_{s}"] = sum(p.mass * p.along for p in sh.masses)
        out[f"S2s_{s}"] = sum(p.mass * (p.along**2 + p.across**2) for p in sh.masses)
    for side in SIDES if off else ():
        leg, s = walker.leg(side), _SUFFIX[side]
        out[f"Ct_{s}"] = sum(p.mass * p.across for p in leg.thigh.masses)
        out[f"Cs_{s}"] = sum(p.mass * p.across for p in leg.shank.masses)
    return out


def unlocked_from_reduced(q: dict[str, float]) -> dict[str, float]:
    """The unlocked chains' coefficients written out from the reduced quantities.

    Parameters
    ----------
    q : dict of str to float
        As :func:`reduced_quantities`; with ``Ct_l`` present the partners are written too.

    Returns
    -------
    dict of str to float
        ``UL.*`` and ``UR.*`` in :func:`unlocked_kmc` order (M kg·m², G kg·m).
    """
    out: dict[str, float] = {}
    off = "Ct_l" in q
    for side in SIDES:
        st, sw, p = _SUFFIX[side], _SUFFIX[_side(side)], UNLOCKED_PREFIX[side]
        L = q[f"L_{st}"]
        s1 = q[f"S1t_{st}"] + q[f"S1s_{st}"]
        s2 = q[f"S2t_{st}"] + 2 * q[f"Lt_{st}"] * q[f"S1s_{st}"] + q[f"S2s_{st}"]
        out[f"{p}.M1,1"] = q["M_tot"] * L**2 - 2 * L * s1 + s2
        out[f"{p}.M1,2"] = L * q[f"S1t_{sw}"]
        out[f"{p}.M1,3"] = L * q[f"S1s_{sw}"]
        out[f"{p}.M2,2"] = q[f"S2t_{sw}"]
        out[f"{p}.M2,3"] = q[f"Lt_{sw}"] * q[f"S1s_{sw}"]
        out[f"{p}.M3,3"] = q[f"S2s_{sw}"]
        out[f"{p}.G1"] = q["M_tot"] * L - s1
        out[f"{p}.G2"] = q[f"S1t_{sw}"]
        out[f"{p}.G3"] = q[f"S1s_{sw}"]
        if off:
            out[f"{p}.M1,2s"] = L * q[f"Ct_{sw}"]
            out[f"{p}.M1,3s"] = L * q[f"Cs_{sw}"]
            out[f"{p}.M2,3s"] = q[f"Lt_{sw}"] * q[f"Cs_{sw}"]
            out[f"{p}.G1c"] = -(q[f"Ct_{st}"] + q[f"Cs_{st}"])
            out[f"{p}.G2c"] = q[f"Ct_{sw}"]
            out[f"{p}.G3c"] = q[f"Cs_{sw}"]
    return out


def independent_names(off_axis: bool = False) -> list[str]:
    """13 (17) unlocked coefficients that fix all others (:func:`reduced_from_kmc` reads them).

    Parameters
    ----------
    off_axis : bool

    Returns
    -------
    list of str
        ``UL.M1,2, UL.M2,2, UL.M2,3, UL.M3,3, UL.G1, UL.G2, UL.G3``, the same for ``UR``
        without ``G1`` (and the ``G2c``, ``G3c`` of both off axis).
    """
    names = []
    for side in SIDES:
        p = UNLOCKED_PREFIX[side]
        names += [f"{p}.{n}" for n in ("M1,2", "M2,2", "M2,3", "M3,3")]
        names += [f"{p}.{n}" for n in (("G1", "G2", "G3") if side == LEFT else ("G2", "G3"))]
    if off_axis:
        names += [f"{UNLOCKED_PREFIX[s]}.{n}" for s in SIDES for n in ("G2c", "G3c")]
    return names


def reduced_from_kmc(k: dict[str, float]) -> dict[str, float]:
    """Invert :func:`unlocked_from_reduced` from the :func:`independent_names` only.

    Parameters
    ----------
    k : dict of str to float
        Unlocked coefficients (kg·m², kg·m); partners read when ``UL.G2c`` is present.

    Returns
    -------
    dict of str to float
        The reduced quantities, as :func:`reduced_quantities`.
    """
    out: dict[str, float] = {}
    for side in SIDES:  # the chain of this stance describes the other leg's segments
        p, sw = UNLOCKED_PREFIX[side], _SUFFIX[_side(side)]
        out[f"L_{_SUFFIX[side]}"] = k[f"{p}.M1,2"] / k[f"{p}.G2"]
        out[f"Lt_{sw}"] = k[f"{p}.M2,3"] / k[f"{p}.G3"]
        out[f"S1t_{sw}"], out[f"S2t_{sw}"] = k[f"{p}.G2"], k[f"{p}.M2,2"]
        out[f"S1s_{sw}"], out[f"S2s_{sw}"] = k[f"{p}.G3"], k[f"{p}.M3,3"]
        if f"{p}.G2c" in k:
            out[f"Ct_{sw}"], out[f"Cs_{sw}"] = k[f"{p}.G2c"], k[f"{p}.G3c"]
    out["M_tot"] = (k["UL.G1"] + out["S1t_l"] + out["S1s_l"]) / out["L_l"]
    names = ["M_tot"] + [f"{n}_{_SUFFIX[s]}" for s in SIDES for n in _LEG_NAMES]
    if "Ct_l" in out:
        names += [f"{n}_{_SUFFIX[s]}" for s in SIDES for n in _ACROSS_NAMES]
    return {n: out[n] for n in names}


def counts(off_axis: bool = False) -> dict[str, int]:
    """Coefficients of the two unlocked chains, independent quantities, passive ratios.

    Parameters
    ----------
    off_axis : bool

    Returns
    -------
    dict of str to int
        ``coefficients`` (18 or 30), ``n_relations`` (5 or 13), ``independent`` (13 or 17),
        ``passive_ratios`` (12 or 16).
    """
    n_coef, independent = (30, 17) if off_axis else (18, 13)
    return {
        "coefficients": n_coef,
        "n_relations": n_coef - independent,
        "independent": independent,
        "passive_ratios": independent - 1,
    }


def knee_strike_from_kmc(k: dict[str, float], stance: str, y: FloatArray) -> FloatArray:
    """The knee strike from the unlocked chain's coefficients alone (module docstring).

    Parameters
    ----------
    k : dict of str to float
        Unlocked coefficients (:func:`unlocked_kmc`; kg·m², kg·m).
    stance : str
        ``"left"`` or ``"right"``.
    y : numpy.ndarray, shape (6,)
        Unlocked state ``[θ1, θ2, θ3, θ̇1, θ̇2, θ̇3]`` at the strike (θ3 taken as θ2).

    Returns
    -------
    numpy.ndarray, shape (4,)
        Locked state ``[θ1, θ2, θ̇1, θ̇2]``; equals
        :func:`passym.walkers.kneed.impacts.knee_strike`.
    """
    c = _chain(k, stance)
    th = np.array([y[0], y[1], y[1]], dtype=float)
    glue = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])  # rows p1, p2 + p3
    b = glue @ mass_matrix(c.Mc, c.Ms, th) @ np.asarray(y[3:6], dtype=float)
    A = glue @ mass_matrix(c.Mc, c.Ms, th) @ glue.T  # rates θ̇2 = θ̇3 after the lock
    w = np.linalg.solve(A, b)
    return np.array([float(y[0]), float(y[1]), w[0], w[1]])


# ---------------------------------------------------------------------------------------------
# walkers that walk alike
# ---------------------------------------------------------------------------------------------
def _two_masses(s1: float, s2: float, at: tuple[float, float], what: str) -> tuple[PointMass, ...]:
    """Two on-axis masses at ``at`` with first and second moments ``s1``, ``s2``."""
    a, b = at
    m = np.linalg.solve(np.array([[a, b], [a * a, b * b]]), np.array([s1, s2]))
    if not np.all(m > 0):
        raise ValueError(f"the {what}'s twin needs a non-positive mass ({m[0]:.4g}, {m[1]:.4g} kg)")
    return (PointMass(float(m[0]), a), PointMass(float(m[1]), b))


def kneed_twin(
    walker: KneedWalker,
    thigh_at: tuple[float, float],
    shank_at: tuple[float, float],
) -> KneedWalker:
    """A physically different walker with the same reduced quantities: it walks alike.

    Each segment's masses are replaced by two masses at the given positions (from the hip
    on the thigh, from the knee on the shank) that keep the shank's (S1s, S2s) and the
    thigh's (S1t, S2t) (which counts the new shank mass at the knee); the hip mass takes
    up the change of the total. Both legs are treated alike.

    Parameters
    ----------
    walker : KneedWalker
        An on-axis walker.
    thigh_at, shank_at : tuple of float
        Two distinct non-zero positions on each segment (m).

    Returns
    -------
    KneedWalker
        The twin (name ``"<name> twin"``).

    Raises
    ------
    ValueError
        For an off-axis walker, or when a segment mass would not be positive, the hip mass
        negative, or a position off its segment.
    """
    if has_off_axis(walker):
        raise ValueError("kneed_twin moves on-axis masses only")
    q = reduced_quantities(walker, off_axis=False)
    legs = {}
    for side in SIDES:
        s, leg = _SUFFIX[side], walker.leg(side)
        shank = _two_masses(q[f"S1s_{s}"], q[f"S2s_{s}"], shank_at, f"{side} shank")
        m_sh = sum(p.mass for p in shank)
        lt = leg.thigh.length
        thigh = _two_masses(
            q[f"S1t_{s}"] - lt * m_sh, q[f"S2t_{s}"] - lt**2 * m_sh, thigh_at, f"{side} thigh"
        )
        legs[side] = KneedLeg(Segment(lt, thigh), Segment(leg.shank.length, shank))
    hip = q["M_tot"] - sum(
        p.mass for lg in legs.values() for seg in (lg.thigh, lg.shank) for p in seg.masses
    )
    if hip < 0:
        raise ValueError(f"the twin needs a non-positive hip mass ({hip:.4g} kg)")
    return KneedWalker(
        walker.slope, hip, legs[LEFT], legs[RIGHT], walker.gravity, f"{walker.name} twin"
    )


# ---------------------------------------------------------------------------------------------
# the result
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class KneedKmc(Result):
    """What decides a kneed walker's motion, per phase and impact (:func:`kneed_kmc`).

    Attributes
    ----------
    name : str
        The walker's name.
    off_axis : bool
        Whether partners and across moments are counted.
    slope, gravity : float
        γ (rad) and g (m/s²).
    unlocked : dict of str to float
        Both unlocked chains' coefficients (``UL.*``, ``UR.*``): the unlocked swing, and
        the knee strike.
    locked : dict of str to float
        The locked walker's compass KMCs (``L.*``, ``R.*``): the locked swing.
    heel_strike : dict of str to dict of str to float
        Per stance side, appendix B's letters f…k of the locked walker.
    reduced : dict of str to float
        The 13 (17) reduced quantities.
    independent_set : list of str
        Unlocked coefficients that fix the rest.
    counts : dict of str to int
        As :func:`counts`.
    compass : dict of str to Any
        :func:`passym.walkers.kmc.walker_kmc` of the locked walker (its own counts).
    rank_check : dict of str to Any or None
        :class:`passym.walkers.kneed.kmc_rank.KneedRankCheck` as a dict, when checked.
    """

    name: str
    off_axis: bool
    slope: float
    gravity: float
    unlocked: dict[str, float]
    locked: dict[str, float]
    heel_strike: dict[str, dict[str, float]]
    reduced: dict[str, float]
    independent_set: list[str]
    counts: dict[str, int]
    compass: dict[str, Any]
    rank_check: dict[str, Any] | None

    @override
    def summary(self) -> dict[str, Any]:
        return {"name": self.name, "off_axis": self.off_axis, **self.counts}


def kneed_kmc(walker: KneedWalker, *, check: bool = False) -> KneedKmc:
    """The KMCs of each phase and impact of ``walker``, its reduced quantities and counts.

    Parameters
    ----------
    walker : KneedWalker
    check : bool
        Add the numerical rank check (:func:`passym.walkers.kneed.kmc_rank.kneed_rank_check`
        for this kind of walker; about a minute the first time, then cached).

    Returns
    -------
    KneedKmc
        The result (module docstring for the algebra).
    """
    from .kmc_rank import kneed_rank_check  # the rank check needs the step kernels

    off = has_off_axis(walker)
    locked = walker.locked_walker()
    compass = walker_kmc(locked, check=False).to_dict()
    heel = {
        s: {n: float(v["value"]) for n, v in thesis_table_3_4(locked, s).items()} for s in SIDES
    }
    return KneedKmc(
        name=walker.name,
        off_axis=off,
        slope=walker.slope,
        gravity=walker.gravity,
        unlocked=unlocked_kmc(walker, off),
        locked=dict(compass["kmc"]),
        heel_strike={s: {n: heel[s][n] for n in HEEL_STRIKE_LETTERS} for s in SIDES},
        reduced=reduced_quantities(walker, off),
        independent_set=independent_names(off),
        counts=counts(off),
        compass={k: compass[k] for k in ("reduced", "independent", "passive_ratios")},
        rank_check=kneed_rank_check(off).to_dict() if check else None,
    )
