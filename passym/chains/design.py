"""Design physically different chains with the KMCs of a target (thesis §3.1.2, generalised).

Unknowns are the masses and mass positions of K point masses per link; the link lengths
l_1..l_{n-1} are forced by the KMCs (``l_i = M_i,i+1 / G_i+1``, see
:mod:`passym.chains.independence`) and are kept from the target. The equations are the
*independent* KMCs only (3n − 1, or 4n − 1 off axis); the dependent ones then follow.

Each solution is found by bounded least squares (:func:`scipy.optimize.least_squares`, trust
region reflective) from a random start and polished until every independent KMC is within
``1e-9`` relative of the target. Different starts land on different points of the solution
family, whose dimension is the number of free parameters minus the rank of the residual's
Jacobian there (``2n(K − 1)`` for an on-axis chain with nothing fixed).

Device mode (:func:`design_additions`): keep an existing chain and only *add* point masses
at allowed positions, with the least total added mass (SLSQP with the KMC equalities).

Parameter names: ``m{i},{p}`` mass p on link i, ``l{i},{p}`` its distance along the link from
the pivot, ``c{i},{p}`` its offset across (1-based, as in the thesis's m_ip, l_ip).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares, minimize

from .coefficients import coefficients
from .independence import independent_names
from .model import Chain, Link, PointMass

_NAME = re.compile(r"^(m|l|c)_?(\d+),?(\d+)$")
DESIGN_TOL = 1e-9

FloatArray = NDArray[np.float64]
#: A residual function of the design variables: ``fn(x) -> residuals``.
ResidualFn = Callable[[FloatArray], FloatArray]


def _lengths(chain: Chain) -> tuple[float, ...]:
    """Link lengths l_1..l_{n-1} (m); :class:`Chain` guarantees they are set."""
    return tuple(link.length or 0.0 for link in chain.links[:-1])


@dataclass(frozen=True)
class Parameter:
    """One design variable: kind 'm' (kg), 'l' along (m) or 'c' across (m) of mass p on link i.

    Attributes
    ----------
    kind : str
        ``"m"`` mass (kg), ``"l"`` distance along the link from its pivot (m) or ``"c"``
        offset across it (m).
    link : int
        0-based link index.
    index : int
        0-based index of the point mass on its link.
    lower, upper : float
        Bounds of the variable (kg or m, as ``kind``).
    """

    kind: str
    link: int  # 0-based
    index: int  # 0-based
    lower: float
    upper: float

    @property
    def name(self) -> str:
        """The parameter's name, 1-based.

        Returns
        -------
        str
            E.g. ``"m1,2"`` for mass 2 on link 1.
        """
        return f"{self.kind}{self.link + 1},{self.index + 1}"


def parse_name(name: str, n: int, k: int) -> tuple[str, int, int]:
    """'m1,2' / 'm12' / 'm_12' -> ('m', 0, 1); checks the indices against n links, k masses.

    Parameters
    ----------
    name : str
        Parameter name: kind ``m``, ``l`` or ``c``, then the 1-based link and mass indices
        (the comma may be left out when both are below 10).
    n : int
        Number of links.
    k : int
        Number of point masses per link.

    Returns
    -------
    kind : str
        ``"m"``, ``"l"`` or ``"c"``.
    link : int
        0-based link index.
    index : int
        0-based mass index.

    Raises
    ------
    ValueError
        On a malformed or ambiguous name or an index out of range.
    """
    m = _NAME.match(name.strip())
    if not m:
        raise ValueError(f"{name!r} is not a design parameter (use m1,2, l1,2 or c1,2)")
    kind, a, b = m.group(1), m.group(2), m.group(3)
    if "," not in name and (n > 9 or k > 9):
        raise ValueError(f"{name!r} is ambiguous with more than 9 links or masses; write {kind}i,p")
    i, p = int(a) - 1, int(b) - 1
    if not (0 <= i < n and 0 <= p < k):
        raise ValueError(f"{name!r}: link must be 1..{n} and mass 1..{k}")
    return kind, i, p


def target_vector(chain: Chain, names: list[str]) -> FloatArray:
    """The KMCs ``names`` of ``chain`` as an array (a name the chain lacks counts as 0).

    Parameters
    ----------
    chain : Chain
        The chain.
    names : list of str
        KMC names, e.g. from :func:`~passym.chains.independence.independent_names`.

    Returns
    -------
    numpy.ndarray, shape (len(names),)
        The values (kg·m² for M, kg·m for G).
    """
    kmc = coefficients(chain).kmc()
    return np.array([kmc.get(nm, 0.0) for nm in names])


def _kmc_scales(chain: Chain, names: list[str]) -> FloatArray:
    """Magnitude each KMC residual is measured against (partners: their pair's magnitude)."""
    kmc = coefficients(chain).kmc()
    out = []
    for nm in names:
        if nm.endswith("c"):
            out.append(np.hypot(kmc[nm[:-1]], kmc.get(nm, 0.0)))
        else:
            out.append(abs(kmc[nm]))
    scales: FloatArray = np.maximum(np.array(out), 1e-300)
    return scales


@dataclass(frozen=True)
class Layout:
    """Maps a parameter vector to a chain of K masses per link with fixed link lengths.

    Attributes
    ----------
    n : int
        Number of links.
    k : int
        Number of point masses per link.
    lengths : tuple of float
        The n − 1 link lengths (m).
    off_axis : bool
        Whether offsets across the links are design variables.
    gravity : float
        Gravitational acceleration of the built chains (m/s²).
    free : tuple of Parameter
        The design variables, in the order of the parameter vector.
    fixed : dict, default {}
        ``(kind, link, index)`` (0-based) -> fixed value (kg or m) of every variable that is
        not free.
    """

    n: int
    k: int
    lengths: tuple[float, ...]  # n-1 link lengths
    off_axis: bool
    gravity: float
    free: tuple[Parameter, ...]
    fixed: dict[tuple[str, int, int], float] = field(default_factory=dict)  # (kind, i, p) -> value

    def build(self, x: FloatArray) -> Chain:
        """The chain of the parameter vector ``x``.

        Parameters
        ----------
        x : numpy.ndarray, shape (len(free),)
            Values of the free parameters (kg or m), in the order of ``free``.

        Returns
        -------
        Chain
            ``k`` point masses per link, the fixed link lengths and ``gravity``.
        """
        vals = dict(self.fixed)
        for prm, v in zip(self.free, x, strict=True):
            vals[(prm.kind, prm.link, prm.index)] = float(v)
        links = []
        for i in range(self.n):
            masses = tuple(
                PointMass(vals[("m", i, p)], vals[("l", i, p)], vals.get(("c", i, p), 0.0))
                for p in range(self.k)
            )
            links.append(Link(masses, self.lengths[i] if i < self.n - 1 else None))
        return Chain(tuple(links), gravity=self.gravity)


@dataclass(frozen=True)
class Design:
    """One designed chain with its KMC residuals (relative to the target's).

    Attributes
    ----------
    chain : Chain
        The designed chain.
    residuals : dict of str to float
        Relative residual of each independent KMC against the target (dimensionless).
    max_residual : float
        The largest of ``residuals``.
    rounded : Chain or None, default None
        The design rounded to workshop precision, when asked for.
    rounded_residuals : dict of str to float or None, default None
        The residuals of ``rounded``.
    """

    chain: Chain
    residuals: dict[str, float]
    max_residual: float
    rounded: Chain | None = None
    rounded_residuals: dict[str, float] | None = None

    @property
    def rounded_max_residual(self) -> float | None:
        """The largest residual of the rounded design.

        Returns
        -------
        float or None
            ``max(rounded_residuals)``; ``None`` without a rounded design.
        """
        return max(self.rounded_residuals.values()) if self.rounded_residuals else None


@dataclass(frozen=True)
class DesignResult:
    """Outcome of :func:`design_matched`.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"partial"`` (fewer designs than asked) or ``"infeasible"``.
    message : str
        One-line summary.
    designs : tuple of Design
        The matched designs found.
    family_dimension : int
        Dimension of the solution family at the first solution (or at the best attempt).
    free_parameters : tuple of str
        Names of the design variables.
    equations : tuple of str
        The KMC names that were matched.
    closest : Design or None, default None
        The best attempt when infeasible.
    """

    status: str  # "ok", "partial" (fewer than asked), "infeasible"
    message: str
    designs: tuple[Design, ...]
    family_dimension: int
    free_parameters: tuple[str, ...]
    equations: tuple[str, ...]
    closest: Design | None = None


def _residual_fn(
    layout: Layout, names: list[str], target: FloatArray, scales: FloatArray
) -> ResidualFn:
    def fn(x: FloatArray) -> FloatArray:
        kmc = coefficients(layout.build(x)).kmc()
        vals = np.array([kmc.get(nm, 0.0) for nm in names])
        return (vals - target) / scales

    return fn


def _residual_dict(chain: Chain, target: Chain, names: list[str]) -> dict[str, float]:
    a = np.array([coefficients(chain).kmc().get(nm, 0.0) for nm in names])
    t = target_vector(target, names)
    return dict(zip(names, (np.abs(a - t) / _kmc_scales(target, names)).tolist(), strict=True))


def round_chain(chain: Chain, mass_step: float, length_step: float) -> Chain:
    """Round every mass to ``mass_step`` (kg) and mass position to ``length_step`` (m).

    Parameters
    ----------
    chain : Chain
        The chain.
    mass_step : float
        Mass step (kg); 0 leaves masses as they are. A mass never rounds below one step.
    length_step : float
        Step of the positions along and across (m); 0 leaves them as they are.

    Returns
    -------
    Chain
        The rounded chain (link lengths, rods, gravity and name unchanged).
    """

    def _r(v: float, step: float) -> float:
        return float(np.round(v / step) * step) if step > 0 else v

    links = tuple(
        Link(
            tuple(
                PointMass(
                    max(_r(p.mass, mass_step), mass_step or p.mass),
                    _r(p.along, length_step),
                    _r(p.across, length_step),
                )
                for p in link.masses
            ),
            link.length,
            link.rod,
        )
        for link in chain.links
    )
    return Chain(links, gravity=chain.gravity, name=chain.name)


def default_layout(
    target: Chain,
    k: int,
    *,
    fixed: dict[str, float] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    max_last_length: float | None = None,
) -> Layout:
    """The free parameters, their bounds and the fixed values for a design of ``k`` masses/link.

    Default bounds: masses in [1e-4, 2] × the target's total mass, positions in [0, l_i] on
    links with a length and [0, ``max_last_length``] on the last (default 1.2 × the farthest
    mass of the target's last link); offsets across within ±l_i/2.

    Parameters
    ----------
    target : Chain
        The chain whose link lengths, gravity and axis layout the design keeps.
    k : int
        Number of point masses per link.
    fixed : dict of str to float or None, default None
        Parameter name (e.g. ``"m1,1"``) -> SI value held fixed (kg or m).
    bounds : dict of str to (float, float) or None, default None
        Per-kind (``"m"``, ``"l"``, ``"c"``) or per-name ``(lower, upper)`` in SI; positions
        along are always capped at the link's reach.
    max_last_length : float or None, default None
        Farthest position allowed on the last link (m).

    Returns
    -------
    Layout
        The free parameters with their bounds and the fixed values (offsets are fixed at 0
        for an on-axis target).

    Raises
    ------
    ValueError
        On a bad parameter name or an empty bounds interval.
    """
    n = target.n
    fixed = dict(fixed or {})
    bounds = dict(bounds or {})
    total = target.total_mass
    lengths = _lengths(target)
    last = max_last_length or 1.2 * max(
        [p.along for p in target.links[-1].masses]
        + ([target.links[-1].rod.length] if target.links[-1].rod else [])
    )
    fixed_vals: dict[tuple[str, int, int], float] = {}
    for nm, v in fixed.items():
        fixed_vals[parse_name(nm, n, k)] = v
    kind_bounds: dict[str, tuple[float, float]] = {
        kind: bounds.pop(kind) for kind in ("m", "l", "c") if kind in bounds
    }
    named_bounds = {parse_name(nm, n, k): b for nm, b in bounds.items()}
    free: list[Parameter] = []
    kinds = ("m", "l", "c") if target.has_off_axis else ("m", "l")
    for i in range(n):
        reach = lengths[i] if i < n - 1 else last
        for p in range(k):
            for kind in kinds:
                key = (kind, i, p)
                if key in fixed_vals:
                    continue
                lo, hi = {
                    "m": (1e-4 * total, 2 * total),
                    "l": (0.0, reach),
                    "c": (-reach / 2, reach / 2),
                }[kind]
                lo, hi = kind_bounds.get(kind, (lo, hi))
                lo, hi = named_bounds.get(key, (lo, hi))
                if kind == "l":
                    hi = min(hi, reach)
                if not lo < hi:
                    raise ValueError(f"empty bounds for {kind}{i + 1},{p + 1}: [{lo}, {hi}]")
                free.append(Parameter(kind, i, p, lo, hi))
    if "c" not in kinds:
        for i in range(n):
            for p in range(k):
                fixed_vals.setdefault(("c", i, p), 0.0)
    return Layout(n, k, lengths, target.has_off_axis, target.gravity, tuple(free), fixed_vals)


def _random_start(layout: Layout, rng: np.random.Generator) -> FloatArray:
    x = []
    for prm in layout.free:
        if prm.kind == "m" and prm.lower > 0:
            x.append(np.exp(rng.uniform(np.log(prm.lower), np.log(prm.upper))))
        else:
            x.append(rng.uniform(prm.lower, prm.upper))
    return np.array(x)


def _solve_from(fn: ResidualFn, x0: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    x_scale = np.maximum(np.abs(x0), 1e-3 * (hi - lo))
    sol = least_squares(
        fn,
        x0,
        bounds=(lo, hi),
        method="trf",
        x_scale=x_scale,
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=2000,
    )
    x: FloatArray = sol.x
    return x


def family_dimension(fn: ResidualFn, x: FloatArray) -> int:
    """Dimension of the solution family of ``fn(x) = 0`` at a solution ``x``: the number of
    unknowns minus the numerical rank (gap 1e-7) of the central-difference Jacobian, each
    column scaled by its variable's magnitude.

    Parameters
    ----------
    fn : callable
        ``fn(x) -> residuals``, a NumPy array of any length.
    x : numpy.ndarray, shape (p,)
        A solution (any units: each Jacobian column is scaled by ``|x_k|``).

    Returns
    -------
    int
        ``p`` minus the numerical rank of the Jacobian (0 for an isolated solution).
    """
    h = 1e-7 * np.maximum(np.abs(x), 1e-6)
    cols = [
        (fn(x + e) - fn(x - e)) / (2 * hh) * max(abs(xx), 1e-6)
        for e, hh, xx in ((np.eye(x.size)[k] * h[k], h[k], x[k]) for k in range(x.size))
    ]
    s = np.linalg.svd(np.array(cols).T, compute_uv=False)
    rank = int(np.sum(s > 1e-7 * s[0])) if s.size and s[0] > 0 else 0
    return x.size - rank


def design_matched(
    target: Chain,
    k: int,
    *,
    count: int = 5,
    seed: int = 0,
    fixed: dict[str, float] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    max_last_length: float | None = None,
    round_to: tuple[float, float] | None = None,
    max_starts: int | None = None,
) -> DesignResult:
    """Find ``count`` physically different chains of ``k`` masses/link with ``target``'s KMCs.

    Parameters
    ----------
    target : Chain
        The chain to match; its link lengths and gravity are kept.
    k : int
        Number of point masses per link of the designs.
    count : int, default 5
        Number of different designs wanted.
    seed : int, default 0
        Seed of the random starts.
    fixed : dict of str to float or None, default None
        Parameter name -> SI value held fixed (e.g. ``{"m1,1": 0.035}``).
    bounds : dict of str to (float, float) or None, default None
        Per-kind (``"m"``, ``"l"``, ``"c"``) or per-name ``(lower, upper)`` in SI.
    max_last_length : float or None, default None
        Farthest position allowed on the last link (m); see :func:`default_layout`.
    round_to : (float, float) or None, default None
        ``(mass step kg, length step m)``: also report each design rounded to workshop
        precision and the KMC error the rounding leaves.
    max_starts : int or None, default None
        Number of random starts tried at most (default ``40 * count + 40``).

    Returns
    -------
    DesignResult
        ``status`` is ``"ok"`` with ``count`` designs, ``"partial"`` with fewer, or
        ``"infeasible"`` with none and ``closest`` holding the best attempt and its residuals.
    """
    layout = default_layout(target, k, fixed=fixed, bounds=bounds, max_last_length=max_last_length)
    names = independent_names(target.n, target.has_off_axis)
    t = target_vector(target, names)
    scales = _kmc_scales(target, names)
    fn = _residual_fn(layout, names, t, scales)
    lo = np.array([p.lower for p in layout.free])
    hi = np.array([p.upper for p in layout.free])
    rng = np.random.default_rng(seed)
    found: list[FloatArray] = []
    best_x: FloatArray | None = None
    best_cost = np.inf
    family: int | None = None
    for _ in range(max_starts or 40 * count + 40):
        if len(found) >= count:
            break
        try:
            x = _solve_from(fn, _random_start(layout, rng), lo, hi)
        except ValueError:
            continue
        r = np.max(np.abs(fn(x)))
        if r < best_cost:
            best_x, best_cost = x, r
        if r > DESIGN_TOL:
            continue
        rel = np.abs(x - np.array([_value_of(target, p) for p in layout.free]))
        if np.all(rel <= 1e-6 * np.maximum(np.abs(x), 1e-9)):
            continue  # the target itself
        if any(np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-9)) < 1e-3 for y in found):
            continue
        found.append(x)
        if family is None:
            family = family_dimension(fn, x)
    free_names = tuple(p.name for p in layout.free)
    if family is None:
        family = family_dimension(fn, best_x) if best_x is not None else 0
    designs = tuple(
        _make_design(layout.build(x), target, names, round_to, i)
        for i, x in enumerate(found, start=1)
    )
    if not designs:
        closest = (
            _make_design(layout.build(best_x), target, names, round_to, 0)
            if best_x is not None
            else None
        )
        return DesignResult(
            "infeasible",
            "no chain within the bounds matches the target's KMCs "
            f"(best max relative residual {best_cost:.3g})",
            (),
            family,
            free_names,
            tuple(names),
            closest,
        )
    status = "ok" if len(designs) >= count else "partial"
    msg = f"{len(designs)} matched design(s); solution family of dimension {family}"
    if family == 0:
        msg += " (the solution is unique: add masses per link for more)"
    return DesignResult(status, msg, designs, family, free_names, tuple(names))


def _value_of(chain: Chain, prm: Parameter) -> float:
    masses = chain.links[prm.link].masses
    if prm.index >= len(masses):
        return np.nan
    p = masses[prm.index]
    return {"m": p.mass, "l": p.along, "c": p.across}[prm.kind]


def _make_design(
    chain: Chain,
    target: Chain,
    names: Sequence[str],
    round_to: tuple[float, float] | None,
    idx: int,
) -> Design:
    base = target.name or "target"
    chain = Chain(chain.links, gravity=chain.gravity, name=f"design {idx} matched to {base}")
    res = _residual_dict(chain, target, list(names))
    rounded = rres = None
    if round_to is not None:
        rounded = round_chain(chain, *round_to)
        rounded = Chain(rounded.links, gravity=rounded.gravity, name=chain.name + " (rounded)")
        rres = _residual_dict(rounded, target, list(names))
    return Design(chain, res, max(res.values()), rounded, rres)


@dataclass(frozen=True)
class Addition:
    """A mass to add on ``link`` (0-based) somewhere in [``lower``, ``upper``] along it (m).

    Attributes
    ----------
    link : int
        0-based link index.
    lower, upper : float
        Allowed distances from the link's pivot along the link (m).
    """

    link: int
    lower: float
    upper: float


@dataclass(frozen=True)
class AdditionResult:
    """Outcome of :func:`design_additions`.

    Attributes
    ----------
    status : str
        ``"ok"`` or ``"infeasible"``.
    message : str
        One-line summary.
    chain : Chain
        The existing chain with the added masses (the closest one when infeasible).
    added : tuple of PointMass or None
        Per :class:`Addition`, the mass to add (kg, at m along the link); ``None`` when
        it is not needed.
    total_added : float
        Total added mass (kg).
    scale : float
        Factor on the target's KMCs that was matched (1 unless ``up_to_scale``).
    residuals : dict of str to float
        Relative residual of each independent KMC (dimensionless).
    """

    status: str  # "ok" or "infeasible"
    message: str
    chain: Chain  # existing + added masses (the closest one when infeasible)
    added: tuple[PointMass | None, ...]  # per Addition; None when not needed
    total_added: float
    scale: float
    residuals: dict[str, float]


def design_additions(
    existing: Chain,
    target: Chain,
    additions: list[Addition],
    *,
    max_added: float | None = None,
    up_to_scale: bool = False,
    seed: int = 0,
    starts: int = 20,
) -> AdditionResult:
    """Add point masses to ``existing`` (never remove) so its KMCs equal ``target``'s.

    Minimises the total added mass subject to every independent KMC matching (or matching
    ``scale × target`` for a free ``scale`` when ``up_to_scale``, valid for passive motion).

    Parameters
    ----------
    existing : Chain
        The chain to add to; it must have the target's link lengths.
    target : Chain
        The chain whose KMCs are to be matched.
    additions : list of Addition
        Where masses may be added (on-axis, one per entry).
    max_added : float or None, default None
        Upper bound of each added mass (kg); default 5 × the target's total mass.
    up_to_scale : bool, default False
        Match ``scale × target`` for a free ``scale`` in [0.1, 10].
    seed : int, default 0
        Seed of the random starts.
    starts : int, default 20
        Number of random starts.

    Returns
    -------
    AdditionResult
        The masses to add and the resulting chain; ``"infeasible"`` (with the closest
        attempt) when no additions within the limits match, or when the link lengths differ.

    Raises
    ------
    ValueError
        When the chains have different numbers of links.
    """
    if existing.n != target.n:
        raise ValueError("existing and target chains have different numbers of links")
    for i, (la, lb) in enumerate(zip(_lengths(existing), _lengths(target), strict=True)):
        if abs(la - lb) > 1e-12 * max(la, lb):
            names = independent_names(target.n, target.has_off_axis)
            return AdditionResult(
                "infeasible",
                f"link {i + 1} lengths differ ({la:g} vs "
                f"{lb:g} m); M{i + 1},{i + 2}/G{i + 2} equals the link "
                "length, which adding masses cannot change",
                existing,
                tuple(None for _ in additions),
                0.0,
                1.0,
                _residual_dict(existing, target, names),
            )
    off = target.has_off_axis or existing.has_off_axis
    names = independent_names(target.n, off)
    t = target_vector(target, names)
    scales = _kmc_scales(target, names)
    cap = max_added or 5 * target.total_mass

    def _build(x: FloatArray) -> Chain:
        links = [list(link.masses) for link in existing.links]
        for add, m, a in zip(additions, x[0::2], x[1::2], strict=True):
            if m > 0:
                links[add.link].append(PointMass(float(m), float(a)))
        return Chain(
            tuple(
                Link(tuple(ms), old.length, old.rod)
                for ms, old in zip(links, existing.links, strict=True)
            ),
            gravity=existing.gravity,
            name=f"{existing.name or 'existing'} + added masses",
        )

    base = coefficients(existing).kmc()
    base_vals = np.array([base.get(nm, 0.0) for nm in names])
    lengths = list(_lengths(existing))

    def _kmc_of(x: FloatArray) -> FloatArray:
        # linear in each added mass at its position, so masses may reach 0 in the optimiser
        vals = base_vals.copy()
        for add, m, a in zip(
            additions, x[0 : 2 * len(additions) : 2], x[1 : 2 * len(additions) : 2], strict=True
        ):
            vals = vals + m * _unit_contribution(lengths, existing.n, add.link, float(a), names)
        return vals

    def _eq(x: FloatArray) -> FloatArray:
        s = x[-1] if up_to_scale else 1.0
        return (_kmc_of(x) - s * t) / scales

    lo = np.concatenate([[0.0, a.lower] for a in additions] + ([[0.1]] if up_to_scale else []))
    hi = np.concatenate([[cap, a.upper] for a in additions] + ([[10.0]] if up_to_scale else []))
    rng = np.random.default_rng(seed)
    span = hi - lo
    n_add = len(additions)

    def _total(x: FloatArray) -> float:
        return float(np.sum(x[0 : 2 * n_add : 2]))

    def _eq_u(u: FloatArray) -> FloatArray:  # work in the unit box for good scaling
        return _eq(lo + u * span)

    best: FloatArray | None = None
    best_key: tuple[float, float] = (np.inf, np.inf)
    for _ in range(starts):
        # first reach the constraint surface, then slide along it to the least added mass
        u = least_squares(
            _eq_u, rng.uniform(0, 1, lo.size), bounds=(0, 1), xtol=1e-15, ftol=1e-15, gtol=1e-15
        ).x
        if np.max(np.abs(_eq_u(u))) < 1e-8:
            sol = minimize(
                lambda v: _total(lo + v * span) / cap,
                u,
                method="SLSQP",
                bounds=[(0, 1)] * lo.size,
                constraints=[{"type": "eq", "fun": _eq_u}],
                options={"maxiter": 500, "ftol": 1e-15},
            )
            if np.max(np.abs(_eq_u(np.clip(sol.x, 0, 1)))) < 1e-8:
                u = np.clip(sol.x, 0, 1)
        x = lo + u * span
        r = float(np.max(np.abs(_eq(x))))
        key = (0.0 if r < 1e-8 else r, _total(x))
        if key < best_key:
            best, best_key = x, key
    assert best is not None  # starts >= 1
    feasible = best_key[0] == 0.0
    s = float(best[-1]) if up_to_scale else 1.0
    chain = _build(best[: 2 * len(additions)])
    added = tuple(
        PointMass(float(m), float(a)) if m > 1e-12 else None
        for m, a in zip(
            best[0 : 2 * len(additions) : 2], best[1 : 2 * len(additions) : 2], strict=True
        )
    )
    res = dict(zip(names, np.abs(_eq(best)).tolist(), strict=True))
    msg = (
        f"matched with {_total(best):.6g} kg added"
        if feasible
        else f"no additions within the limits match the target (closest max residual {best_key[0]:.3g})"
    )
    return AdditionResult(
        "ok" if feasible else "infeasible", msg, chain, added, _total(best), s, res
    )


def _unit_contribution(
    lengths: list[float], n: int, link: int, along: float, names: list[str]
) -> FloatArray:
    """KMC increments from a 1 kg on-axis mass at ``along`` on ``link`` (KMCs are linear in it).

    It adds ``P_j`` = along (j = link) or l_j (j < link), ``J_j = P_j·(P_j if j = link else l_j)``
    and ``M_j,k = l_j P_k`` for j < k.
    """
    P = np.array([along if j == link else (lengths[j] if j < link else 0.0) for j in range(n)])
    out = {}
    for a in range(n):
        out[f"G{a + 1}"] = P[a]
        for b in range(a, n):
            out[f"M{a + 1},{b + 1}"] = P[a] ** 2 if a == b else lengths[a] * P[b]
    return np.array([out.get(nm, 0.0) for nm in names])
