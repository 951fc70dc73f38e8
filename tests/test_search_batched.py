"""A search chunk's batched bookkeeping against the per-walker routes: KMC residuals on
arrays (:func:`passym.walkers.compare.kmc_residuals`) equal :func:`compare_walkers` walker by
walker, the swing chains' coefficients of many walkers at once equal each chain's own (and a
sympy derivation), the per-side means and the stacked Floquet multipliers equal their
one-at-a-time forms."""

from __future__ import annotations

import math
import pathlib
import statistics
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from passym.chains import Chain, Link, PointMass, Rod, coefficients
from passym.chains.coefficients import coefficient_matrices, particle_reduced
from passym.chains.dynamics import mass_matrix
from passym.walkers.compare import compare_walkers, kmc_residuals
from passym.walkers.cycle import floquet
from passym.walkers.kmc_algebra import kmc_arrays, kmc_values
from passym.walkers.model import LEFT, RIGHT, Leg, Walker, swing_coefficient_arrays
from passym.walkers.search.reference import per_side_mean_arrays, per_side_means

_TESTS = str(pathlib.Path(__file__).resolve().parent)
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)


def _walker(rng: np.random.Generator, off_axis: bool, round_feet: bool, k: int) -> Walker:
    legs = []
    for _ in range(2):
        L = rng.uniform(0.8, 1.2)
        masses = tuple(
            PointMass(
                rng.uniform(0.5, 4),
                rng.uniform(0.05, L),
                rng.uniform(-0.1, 0.1) if off_axis else 0.0,
            )
            for _ in range(k)
        )
        legs.append(Leg(L, masses, rng.uniform(0, 0.3) if round_feet else 0.0))
    g = 9.81 if rng.random() < 0.5 else rng.uniform(1.0, 20.0)
    hip = 0.0 if rng.random() < 0.2 else rng.uniform(0, 12)
    return Walker(math.radians(rng.uniform(0, 6)), hip, legs[0], legs[1], gravity=g)


walker_sets = st.tuples(
    st.integers(0, 2**32 - 1), st.booleans(), st.booleans(), st.integers(1, 3), st.integers(1, 6)
)


@settings(max_examples=40, deadline=None)
@given(walker_sets)
def test_kmc_residuals_equal_compare_walkers_walker_by_walker(case) -> None:
    seed, off_axis, round_feet, k, n = case
    rng = np.random.default_rng(seed)
    base = _walker(rng, off_axis and rng.random() < 0.5, round_feet and rng.random() < 0.5, 2)
    ws = [
        _walker(rng, off_axis and rng.random() < 0.5, round_feet and rng.random() < 0.5, k)
        for _ in range(n)
    ]
    got = kmc_residuals(base, ws)
    for i, w in enumerate(ws):
        cmp = compare_walkers(base, w)
        assert got.max_rel_diff[i] == pytest.approx(cmp.max_rel_diff, rel=1e-13, abs=1e-15)
        assert got.scale[i] == pytest.approx(cmp.scale, rel=1e-13)
        assert got.worst[i] == cmp.worst


def test_kmc_residuals_of_base_itself_are_zero_and_see_the_slope() -> None:
    rng = np.random.default_rng(4)
    base = _walker(rng, False, False, 2)
    steeper = Walker(2 * base.slope, base.hip_mass, base.left, base.right)
    got = kmc_residuals(base, [base, steeper])
    assert got.max_rel_diff[0] == 0.0
    assert got.worst[1] == "slope"
    assert got.max_rel_diff[1] == pytest.approx(0.5, rel=1e-15)  # |γ − 2γ| / 2γ


@settings(max_examples=30, deadline=None)
@given(walker_sets)
def test_kmc_arrays_equal_hand_formulas_of_each_walker(case) -> None:
    """Against the coefficients written out by hand from the point masses (independent)."""
    seed, off_axis, round_feet, k, n = case
    rng = np.random.default_rng(seed)
    ws = [_walker(rng, off_axis, round_feet, k) for _ in range(n)]
    got = kmc_arrays(ws, True, round_feet)
    for i, w in enumerate(ws):
        M = w.total_mass
        for st_, pre in ((LEFT, "L"), (RIGHT, "R")):
            a, b = w.leg(st_), w.leg(RIGHT if st_ == LEFT else LEFT)
            S1a = sum(p.mass * p.along for p in a.masses)
            S2a = sum(p.mass * (p.along**2 + p.across**2) for p in a.masses)
            ell = a.length - a.foot_radius
            hand = {
                "M1,1": M * ell**2 - 2 * ell * S1a + S2a,
                "M1,2": ell * sum(p.mass * p.along for p in b.masses),
                "M2,2": sum(p.mass * (p.along**2 + p.across**2) for p in b.masses),
                "G1": M * ell - S1a,
                "G2": sum(p.mass * p.along for p in b.masses),
                "G1c": -sum(p.mass * p.across for p in a.masses),
                "G2c": sum(p.mass * p.across for p in b.masses),
            }
            for name, v in hand.items():
                assert got[f"{pre}.{name}"][i] == pytest.approx(v, rel=1e-12, abs=1e-12)
        one = kmc_values(w, True, round_feet)
        assert {key: float(v[i]) for key, v in got.items()} == one  # the same floats


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 4), st.booleans())
def test_particle_reduced_of_many_chains_equals_each_chain(seed, n, rods) -> None:
    rng = np.random.default_rng(seed)
    chains = []
    for _ in range(3):
        links = []
        for j in range(n):
            L = rng.uniform(0.2, 1.0)
            ms = tuple(
                PointMass(rng.uniform(0.1, 3), rng.uniform(0, L), rng.uniform(-0.2, 0.2))
                for _ in range(int(rng.integers(1, 3)))
            )
            rod = Rod(rng.uniform(0.1, 2), L) if rods and rng.random() < 0.5 else None
            links.append(Link(ms, L if j < n - 1 else None, rod))
        chains.append(Chain(tuple(links)))
    for ch in chains:  # no rods: one batched call over the padded particle rows
        if any(link.rod for link in ch.links):
            continue
        rows = [(j, p.along, p.across, p.mass) for j, li in enumerate(ch.links) for p in li.masses]
        pad = np.zeros((2, len(rows) + 2, 4))
        pad[:, : len(rows)] = rows
        lengths = np.tile([li.length for li in ch.links[:-1]], (2, 1)).reshape(2, n - 1)
        J, P, Q = particle_reduced(pad, lengths)
        Mc, Ms = coefficient_matrices(J, P, Q, lengths)
        c = coefficients(ch)
        for i in range(2):
            np.testing.assert_array_equal(Mc[i], c.Mc)
            np.testing.assert_array_equal(Ms[i], c.Ms)
            np.testing.assert_array_equal(P[i], c.Gs)
            np.testing.assert_array_equal(Q[i], c.Gc)
    for ch in chains:  # with rods: against the moments written out per link
        c = coefficients(ch)
        for j, link in enumerate(ch.links):
            beyond = sum(li.own_mass for li in ch.links[j + 1 :])
            lj = link.length if j < n - 1 else 0.0
            rod2 = link.rod.mass * link.rod.length**2 / 3 if link.rod else 0.0
            rod1 = link.rod.mass * link.rod.length / 2 if link.rod else 0.0
            own2 = sum(p.mass * (p.along**2 + p.across**2) for p in link.masses) + rod2
            own1 = sum(p.mass * p.along for p in link.masses) + rod1
            assert c.Mc[j, j] == pytest.approx(own2 + lj**2 * beyond, rel=1e-13)
            assert c.Gs[j] == pytest.approx(own1 + lj * beyond, rel=1e-13)


def test_swing_coefficient_arrays_equal_a_sympy_derivation() -> None:
    """The batched swing-chain coefficients give the mass matrix Kane's method derives
    (``tests/reference/sympy_chain.py``, independent of passym's coefficients)."""
    from reference.sympy_chain import reference

    rng = np.random.default_rng(11)
    ws = [_walker(rng, True, False, 2) for _ in range(3)]
    ws = [Walker(w.slope, 5.0, w.left, w.right, gravity=w.gravity) for w in ws]  # hip mass
    Mc, Ms, _, _ = swing_coefficient_arrays(ws)
    for i, w in enumerate(ws):
        for j, side in enumerate((LEFT, RIGHT)):
            ref = reference(w.swing_chain(side))
            for theta in rng.uniform(-3, 3, (3, 2)):
                np.testing.assert_allclose(
                    mass_matrix(Mc[i, j], Ms[i, j], theta), ref.mass_matrix(theta),
                    rtol=1e-12, atol=1e-13 * float(np.max(np.abs(Mc[i, j]))),
                )  # fmt: skip


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 8))
def test_per_side_mean_arrays_equal_the_means_of_each_walk(seed, W) -> None:
    rng = np.random.default_rng(seed)
    length, time_ = rng.uniform(0.1, 1, (W, 10)), rng.uniform(0.3, 2, (W, 10))
    n = rng.integers(0, 11, W)
    ml, mt = per_side_mean_arrays(length, time_, n)
    for w in range(W):
        one = per_side_means(length[w], time_[w], int(n[w]))
        for side, par in ((RIGHT, 0), (LEFT, 1)):
            ks = [k for k in range(int(n[w])) if k % 2 == par]
            want_l = statistics.fmean(length[w, ks]) if ks else math.nan
            want_t = statistics.fmean(time_[w, ks]) if ks else math.nan
            assert ml[side][w] == pytest.approx(want_l, rel=1e-14, nan_ok=True)
            assert mt[side][w] == pytest.approx(want_t, rel=1e-14, nan_ok=True)
            assert one[0][side] == pytest.approx(ml[side][w], rel=0, nan_ok=True)


def test_floquet_of_a_stack_equals_each_jacobian() -> None:
    rng = np.random.default_rng(5)
    J = rng.normal(size=(20, 3, 3))
    got = floquet(J)
    for i in range(20):
        np.testing.assert_array_equal(got[i], floquet(J[i]))
        assert np.all(np.diff(np.abs(got[i])) <= 0)


def test_lane_table_and_passive_rows_equal_each_chain() -> None:
    """The stacked lane coefficients and passivity checks equal the per-chain ones (and a
    chain with a torque is not passive)."""
    from passym.chains.simulate import pack
    from passym.chains.torques import PASSIVE, TorqueModel, is_passive, passive_rows
    from passym.chains.two_link import lane_coefficients
    from passym.walkers.batch import pack_walkers
    from passym.walkers.lanes import lane_table, lanes_supported

    rng = np.random.default_rng(8)
    pk = pack_walkers([_walker(rng, True, False, 2) for _ in range(5)])
    table = lane_table(pk.P)
    for w in range(5):
        for s in range(2):
            np.testing.assert_array_equal(table[w, s], lane_coefficients(pk.P[w, s]))
            g, p = pk.P[w, s, 1], pk.P[w, s]
            assert table[w, s, 4] == g * p[10] and table[w, s, 0] == p[2]  # g·G1, M1,1
    assert lanes_supported(pk.P)
    c = _walker(rng, False, False, 1).swing_coefficients(LEFT)
    rows = np.stack([pack(c, PASSIVE), pack(c, TorqueModel(viscous=(0.1,)))])
    assert passive_rows(rows, 2).tolist() == [True, False]
    assert [is_passive(r, 2) for r in rows] == [True, False]
    assert not passive_rows(rows, 3).any()
    with pytest.raises(ValueError, match="passive two-link"):
        lane_coefficients(rows)
