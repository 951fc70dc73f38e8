"""Designed systems match their target: KMCs, right-hand sides and trajectories."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from passym.chains.coefficients import coefficients
from passym.chains.compare import compare_chains
from passym.chains.design import Addition, design_additions, design_matched
from passym.chains.model import Chain, Link, PointMass
from passym.chains.simulate import rhs_value, simulate
from passym.chains.torques import TorqueModel


def random_chain(rng: np.random.Generator, n: int, k: int) -> Chain:
    links = []
    for i in range(n):
        length = rng.uniform(0.15, 0.4)
        ms = tuple(PointMass(rng.uniform(0.01, 0.08), rng.uniform(0.02, length)) for _ in range(k))
        links.append(Link(ms, length if i < n - 1 else None))
    return Chain(tuple(links), name="random")


def physical_difference(a: Chain, b: Chain) -> float:
    pa = np.array([(p.mass, p.along) for link in a.links for p in link.masses])
    pb = np.array([(p.mass, p.along) for link in b.links for p in link.masses])
    return float(np.max(np.abs(pa - pb) / np.abs(pa))) if pa.shape == pb.shape else np.inf


@pytest.fixture(scope="module")
def pair():
    rng = np.random.default_rng(2024)
    target = random_chain(rng, 2, 2)
    result = design_matched(target, 2, count=2, seed=7)
    assert result.status == "ok"
    return target, result


def test_designs_match_the_target_kmcs_and_are_physically_different(pair) -> None:
    target, result = pair
    for d in result.designs:
        assert d.max_residual <= 1e-9
        assert compare_chains(target, d.chain, tol=1e-9, passive=False).matched
        assert physical_difference(target, d.chain) > 1e-2
        for link, tlink in zip(d.chain.links, target.links, strict=False):
            assert link.length == tlink.length
            reach = link.length if link.length is not None else np.inf
            assert all(p.mass > 0 and 0 <= p.along <= reach for p in link.masses)


def test_family_dimension_is_2n_times_k_minus_1(pair) -> None:
    # unknowns 2nK, independent equations 3n-1, but n-1 of them fix link lengths that are
    # not unknowns here: 2nK - 2n = 2n(K-1) = 4 for n = K = 2
    assert pair[1].family_dimension == 4


def test_right_hand_sides_agree_at_random_states(pair) -> None:
    target, result = pair
    rng = np.random.default_rng(1)
    torque = TorqueModel(
        viscous=(1e-3,), coulomb=(2e-4,), drag=(1e-5,), amplitude=(1e-2,), frequency=(0.7,)
    )
    for _ in range(50):
        y = np.concatenate((rng.uniform(-np.pi, np.pi, 2), rng.uniform(-5, 5, 2)))
        t = rng.uniform(0, 10)
        for d in result.designs:
            for tm in (TorqueModel(), torque):
                a, b = rhs_value(target, y, t, tm), rhs_value(d.chain, y, t, tm)
                assert np.max(np.abs(a - b)) <= 1e-12 * max(1.0, np.max(np.abs(a)))


def test_trajectories_agree_over_three_seconds(pair) -> None:
    # rtol 1e-10 on a chaotic double pendulum: the two runs differ only by rounding in the
    # KMCs (~1e-16), amplified by the Lyapunov growth over 3 s; 1e-6 rad is the bound
    target, result = pair
    ref = simulate(target, np.radians([120.0, -30.0]), duration=3.0, rate=200)
    for d in result.designs:
        tr = simulate(d.chain, np.radians([120.0, -30.0]), duration=3.0, rate=200)
        assert np.max(np.abs(tr.theta - ref.theta)) < 1e-6


def test_scaling_every_mass_keeps_passive_motion(pair) -> None:
    # a common factor on all masses multiplies every KMC by it: passive motion is unchanged
    target, _ = pair
    heavier = Chain(
        tuple(
            Link(tuple(PointMass(p.mass * 1.02, p.along) for p in link.masses), link.length)
            for link in target.links
        )
    )
    ref = simulate(target, np.radians([120.0, -30.0]), duration=3.0, rate=200)
    tr = simulate(heavier, np.radians([120.0, -30.0]), duration=3.0, rate=200)
    assert np.max(np.abs(tr.theta - ref.theta)) < 1e-6


def test_an_unmatched_system_drifts_apart(pair) -> None:
    # moving one mass by 2 % breaks the match; the chaotic pair separates by > 1 mrad in 3 s
    target, _ = pair
    m = target.links[1].masses
    moved = Chain((target.links[0], Link((PointMass(m[0].mass, m[0].along * 1.02), m[1]))))
    ref = simulate(target, np.radians([120.0, -30.0]), duration=3.0, rate=200)
    tr = simulate(moved, np.radians([120.0, -30.0]), duration=3.0, rate=200)
    assert np.max(np.abs(tr.theta - ref.theta)) > 1e-3


def test_fixed_values_are_honoured() -> None:
    rng = np.random.default_rng(5)
    target = random_chain(rng, 2, 2)
    result = design_matched(target, 2, count=2, seed=3, fixed={"m1,1": 0.03, "l2,2": 0.2})
    assert result.status == "ok"
    for d in result.designs:
        assert d.chain.links[0].masses[0].mass == 0.03
        assert d.chain.links[1].masses[1].along == 0.2
        assert d.max_residual <= 1e-9


def test_infeasible_bounds_give_the_closest_design() -> None:
    rng = np.random.default_rng(9)
    target = random_chain(rng, 1, 2)
    # every mass capped at 1 g cannot reach the target's first moment
    result = design_matched(target, 2, count=1, seed=0, bounds={"m": (1e-4, 1e-3)}, max_starts=10)
    assert result.status == "infeasible"
    assert result.closest is not None and result.closest.max_residual > 1e-3


def test_rounding_reports_the_error_it_leaves(pair) -> None:
    target, _ = pair
    result = design_matched(target, 2, count=1, seed=11, round_to=(1e-4, 1e-3))
    d = result.designs[0]
    assert d.rounded_max_residual is not None and d.rounded_max_residual > d.max_residual
    for link in d.rounded.links:
        for p in link.masses:
            assert abs(p.mass / 1e-4 - round(p.mass / 1e-4)) < 1e-6


def test_additions_match_a_hand_solved_case() -> None:
    # Target: Table 3.3 system 1 corrected (m11 = 35 g). Existing: the same system without its
    # 35 g mass at 7 cm. Adding one mass to link 1 must give back exactly 35 g at 7 cm:
    # dM1,1 = m a^2 = 1715 g cm^2 and dG1 = m a = 245 g cm -> a = 7 cm, m = 35 g.
    l2 = (PointMass(0.014, 0.10), PointMass(0.035, 0.30))
    target = Chain((Link((PointMass(0.035, 0.07), PointMass(0.035, 0.14)), 0.2), Link(l2)))
    existing = Chain((Link((PointMass(0.035, 0.14),), 0.2), Link(l2)))
    r = design_additions(existing, target, [Addition(0, 0.0, 0.2)])
    assert r.status == "ok"
    assert r.added[0].mass == pytest.approx(0.035, rel=1e-7)
    assert r.added[0].along == pytest.approx(0.07, rel=1e-7)


def test_additions_cannot_change_link_lengths() -> None:
    a = Chain((Link((PointMass(0.03, 0.1),), 0.2), Link((PointMass(0.03, 0.1),))))
    b = Chain((Link((PointMass(0.03, 0.1),), 0.25), Link((PointMass(0.03, 0.1),))))
    r = design_additions(a, b, [Addition(0, 0, 0.2)])
    assert r.status == "infeasible" and "length" in r.message


def test_compare_scale_for_passive_systems() -> None:
    a = Chain((Link((PointMass(0.03, 0.1), PointMass(0.02, 0.3))),))
    b = Chain((Link((PointMass(0.06, 0.1), PointMass(0.04, 0.3))),))
    passive = compare_chains(a, b, tol=1e-12)
    assert passive.matched and passive.scale == pytest.approx(0.5)
    assert not compare_chains(a, b, tol=1e-12, passive=False).matched
    ka, kb = coefficients(a).kmc(), coefficients(b).kmc()
    assert kb["G1"] == pytest.approx(2 * ka["G1"])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.1, 10.0), min_size=1, max_size=8), st.floats(0.2, 5.0), st.data())
def test_best_common_scale_is_the_least_squares_factor(values, factor, data) -> None:
    """The scale minimises Σ(1 − s·b/a)², checked by scipy's scalar minimiser."""
    from scipy.optimize import minimize_scalar

    from passym.chains.compare import best_common_scale

    a = {f"k{i}": v for i, v in enumerate(values)}
    b = {k: v * factor * data.draw(st.floats(0.8, 1.25)) for k, v in a.items()}
    s = best_common_scale(a, b, list(a))
    res = minimize_scalar(
        lambda t: sum((1 - t * b[k] / a[k]) ** 2 for k in a),
        bracket=(0.01, 100.0),
        tol=1e-12,
    )
    assert abs(s - res.x) <= 1e-6 * abs(res.x)
