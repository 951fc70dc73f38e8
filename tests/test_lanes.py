"""The vector-lanes walker kernel and its parts, each against an independent route.

* :func:`passym.numerics.vecmath.sincos` against the C library's ``sin``/``cos`` (numpy);
* :func:`passym.chains.two_link.two_link_rhs` and its lanes variant against the general
  chain kernel and the readable dynamics (:func:`passym.chains.dynamics.accelerations`);
* the lanes kernel against the scalar batch kernel and the reference ``gait.walk`` on random
  walkers, falls included, whatever the number of lanes and threads.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_walker_batch import _random_starts, _random_walkers

from passym.chains.coefficients import coefficients
from passym.chains.dynamics import accelerations, mass_matrix
from passym.chains.model import Chain, Link, PointMass
from passym.chains.simulate import pack, rhs_value
from passym.chains.torques import TorqueModel
from passym.chains.two_link import (
    is_passive_two_link,
    lane_coefficients,
    two_link_rhs,
    two_link_rhs_lanes,
)
from passym.numerics.vecmath import sincos
from passym.walkers import batch, gait
from passym.walkers.lanes import lanes_supported

finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e5, 1e5, **finite))
def test_sincos_is_within_two_ulp_of_the_c_library(x: float) -> None:
    s, c = sincos(x)
    for got, ref in ((s, math.sin(x)), (c, math.cos(x))):
        assert abs(got - ref) <= _tol(x, ref), (x, got, ref)


def _tol(x: float, ref: float) -> float:
    """2 ulp of the result, plus the three-part reduction's 1e-30 per radian of argument."""
    return float(2 * np.spacing(abs(ref)) + 1e-30 * max(1.0, abs(x)))


def test_sincos_on_quadrant_boundaries() -> None:
    """Multiples of π/4 and their neighbours: the reduction and quadrant choice."""
    k = np.arange(-400, 401)
    x = np.concatenate([k * math.pi / 4, np.nextafter(k * math.pi / 4, np.inf)])
    for xi in x:
        s, c = sincos(float(xi))
        assert abs(s - math.sin(xi)) <= _tol(xi, math.sin(xi))
        assert abs(c - math.cos(xi)) <= _tol(xi, math.cos(xi))


def _two_link(data) -> Chain:
    links = []
    for i in range(2):
        ms = tuple(
            PointMass(
                data.draw(st.floats(1e-3, 5.0)),
                data.draw(st.floats(0.01, 1.0)) * data.draw(st.sampled_from([1, -1])),
                data.draw(st.floats(-0.1, 0.1)),
            )
            for _ in range(data.draw(st.integers(1, 3)))
        )
        links.append(Link(ms, data.draw(st.floats(0.1, 1.0)) if i == 0 else None))
    return Chain(tuple(links))


@settings(max_examples=80, deadline=None)
@given(st.data())
def test_two_link_rhs_equals_the_general_chain_kernel(data) -> None:
    c = coefficients(_two_link(data))
    y = np.array(data.draw(st.lists(st.floats(-6, 6, **finite), min_size=4, max_size=4)))
    p = pack(c)
    assert is_passive_two_link(p)
    got = np.empty(4)
    two_link_rhs(0.0, y, p, got)
    general = rhs_value(c, y)
    readable = accelerations(c.Mc, c.Ms, c.Gs, c.Gc, c.gravity, y[:2], y[2:], np.zeros(2))
    np.testing.assert_allclose(got, general, rtol=0, atol=_tol_rhs(c, y, general))
    np.testing.assert_allclose(got[2:], readable, rtol=0, atol=_tol_rhs(c, y, general))
    # the lanes variant: three copies of the chain side by side, each state different
    Y = np.stack([y, y + 0.3, -y], axis=1)
    C = np.repeat(lane_coefficients(p)[:, None], 3, axis=1)
    out = np.empty((4, 3))
    two_link_rhs_lanes(np.ascontiguousarray(Y), np.ascontiguousarray(C), out)
    for lane in range(3):
        ref = rhs_value(c, Y[:, lane])
        np.testing.assert_allclose(out[:, lane], ref, rtol=0, atol=_tol_rhs(c, Y[:, lane], ref))


def _tol_rhs(c, y, ref) -> float:
    """Two solution orders of one 2×2 system (Cramer, Cholesky) agree to rounding times the
    mass matrix's condition number (near-singular chains: light masses near a joint)."""
    cond = np.linalg.cond(mass_matrix(c.Mc, c.Ms, y[:2]))
    return float(1e-14 * cond * (np.max(np.abs(ref)) + 1.0))


def test_two_link_rhs_on_a_near_singular_chain() -> None:
    """A light mass next to the first joint and a heavy one far out (cond M ≈ 2e5), the case
    hypothesis found: Cramer's rule and the general kernel's Cholesky solve differ by
    rounding times cond M, not more."""
    ch = Chain((Link((PointMass(0.09375, 0.015625),), 1.0), Link((PointMass(1.0, 1.0),), None)))
    c = coefficients(ch)
    y = np.full(4, 0.3)
    ref = rhs_value(c, y)
    got = np.empty(4)
    two_link_rhs(0.0, y, pack(c), got)
    out = np.empty((4, 1))
    two_link_rhs_lanes(y[:, None].copy(), lane_coefficients(pack(c))[:, None].copy(), out)
    for a in (got, out[:, 0]):
        assert np.max(np.abs(a - ref)) <= _tol_rhs(c, y, ref)
    assert np.max(np.abs(out[:, 0] - ref)) / np.max(np.abs(ref)) < 1e-10


def test_two_link_kernel_refuses_torques_and_other_chains() -> None:
    ch = Chain((Link((PointMass(1.0, 0.5),), 1.0), Link((PointMass(1.0, 0.5),), None)))
    c = coefficients(ch)
    assert is_passive_two_link(pack(c))
    assert not is_passive_two_link(pack(c, TorqueModel(viscous=(0.1,))))
    three = Chain((*ch.links[:1], Link((PointMass(1.0, 0.5),), 1.0), ch.links[1]))
    assert not is_passive_two_link(pack(coefficients(three)))
    with pytest.raises(ValueError):
        lane_coefficients(pack(c, TorqueModel(constant=(0.2,))))


@pytest.mark.parametrize("lanes", [1, 3, 16])
def test_lanes_kernel_equals_the_scalar_kernel_on_random_walkers(lanes: int) -> None:
    """Same codes, times, lengths and post-impact states (1e-9) for any lane count, falls
    included; a lane that finishes takes the next start (more starts than lanes)."""
    rng = np.random.default_rng(99)
    walkers = _random_walkers(rng, 5)
    y0, wi, st_ = _random_starts(rng, walkers, 7)
    pk = batch.pack_walkers(walkers)
    assert lanes_supported(pk.P)
    kw = dict(stance=st_, walker_index=wi, steps=8, parallel=False)
    ref = batch.run_batch(pk, y0, kernel="scalar", **kw)
    got = batch.run_batch(pk, y0, kernel="lanes", lanes=lanes, **kw)
    np.testing.assert_array_equal(got.code, ref.code)
    np.testing.assert_array_equal(got.n_done, ref.n_done)
    assert got.fell.sum() >= 3 and (~got.fell).sum() >= 2  # both outcomes exercised
    for name in ("time", "length", "y_next"):
        a, b = getattr(got, name), getattr(ref, name)
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
        assert np.nanmax(np.abs(a - b)) <= 1e-9, name


def test_lanes_kernel_on_two_threads_and_with_targets_equals_gait_walk() -> None:
    """Chunks walked in parallel write the same rows; a target stop as in the scalar kernel."""
    rng = np.random.default_rng(5)
    walkers = _random_walkers(rng, 3)
    y0, wi, st_ = _random_starts(rng, walkers, 6)
    one = batch.run_batch(walkers, y0, stance=st_, walker_index=wi, steps=5, parallel=False)
    two = batch.run_batch(walkers, y0, stance=st_, walker_index=wi, steps=5, parallel=True)
    np.testing.assert_array_equal(one.code, two.code)
    np.testing.assert_array_equal(one.y_next, two.y_next)
    for i in (0, 7, 17):
        ref = gait.walk(walkers[wi[i]], y0[i], stance=st_[i], steps=5)
        for k, s in enumerate(ref.steps):
            assert abs(one.time[i, k] - s.time) <= 1e-9
    # targets: the first walker's own second post-impact state stops its walk there
    i = int(np.argmax((one.n_done >= 3) & (wi == 0)))
    side_next = int(one.stance[i, 2])
    tg = np.zeros((3, 1, 5))
    tg[:, 0, 0] = -1  # no target for the other walkers
    tg[0, 0] = [side_next, *one.y_next[i, 1]]
    kw = dict(stance=st_, walker_index=wi, steps=5, targets=tg, target_tol=1e-9)
    a = batch.run_batch(walkers, y0, kernel="lanes", **kw)
    b = batch.run_batch(walkers, y0, kernel="scalar", **kw)
    np.testing.assert_array_equal(a.code, b.code)
    assert a.reached[i] and a.n_done[i] == 2


def test_kernel_choice_is_validated() -> None:
    w = _random_walkers(np.random.default_rng(1), 1)[0]
    y = gait.start_state(w, "left", 0.27, -1.09, -0.38)[None]
    with pytest.raises(ValueError, match="kernel"):
        batch.run_batch(w, y, kernel="gpu")
    with pytest.raises(ValueError, match="lanes"):
        batch.run_batch(w, y, kernel="lanes", lanes=0)


def test_functions_passed_by_address_give_the_dispatchers_results() -> None:
    """A kernel called with CompiledFunction arguments computes what it computes with the
    numba dispatchers themselves (the address is that of the same machine code)."""
    from passym.chains.simulate import chain_rhs
    from passym.numerics import RHS_SIG, solve_to_event
    from passym.numerics.first_class import CompiledFunction
    from passym.walkers.contact import guard_heelstrike

    w = _random_walkers(np.random.default_rng(3), 1)[0]
    ph = gait.phase(w, "left")
    y0 = gait.start_state(w, "left", 0.3, -1.1, -0.4)
    by_address = CompiledFunction(chain_rhs, RHS_SIG)
    assert by_address.signature() == RHS_SIG and by_address.__wrapper_address__() > 0
    out_a, out_b = np.empty(4), np.empty(4)
    by_address(0.0, y0, ph.p, out_a)
    chain_rhs(0.0, y0, ph.p, out_b)
    np.testing.assert_array_equal(out_a, out_b)
    from passym.numerics.first_class import by_address as lookup

    assert lookup(chain_rhs, RHS_SIG) is lookup(chain_rhs, RHS_SIG)  # made once per pair
    assert lookup(by_address, RHS_SIG) is by_address  # non-dispatchers pass through
    a = solve_to_event(by_address, guard_heelstrike, 0.0, y0, 2.0, ph.p, rtol=1e-9)
    b = solve_to_event(chain_rhs, guard_heelstrike, 0.0, y0, 2.0, ph.p, rtol=1e-9)
    assert a[0] == b[0] and np.array_equal(a[1], b[1])


def test_simulate_takes_the_two_link_rhs_only_where_it_is_the_same_motion() -> None:
    """A passive double pendulum simulated (specialised RHS) equals the general kernel's
    run; with friction the general kernel is used and the run differs."""
    from passym.chains.simulate import chain_rhs, simulate
    from passym.numerics import solve_dense

    ch = Chain((Link((PointMass(0.3, 0.2),), 0.25), Link((PointMass(0.2, 0.15),), None)))
    c = coefficients(ch)
    run = simulate(ch, [1.2, -0.4], duration=3.0, rate=100)
    y0 = np.array([1.2, -0.4, 0.0, 0.0])
    y, status, _, _ = solve_dense(chain_rhs, 0.0, y0, run.t, pack(c), 1e-10, 1e-12, 10**6)
    assert status == 0
    assert np.max(np.abs(run.theta - y[:, :2])) < 1e-9
    damped = simulate(ch, [1.2, -0.4], duration=3.0, rate=100, torque=TorqueModel(viscous=(1e-3,)))
    assert np.max(np.abs(damped.theta - run.theta)) > 1e-4


def test_generated_lane_step_is_the_generators_text() -> None:
    """``lanes_rk.py`` is generated: edits go to ``lanes_codegen`` (then regenerate)."""
    from passym.walkers import lanes_codegen

    assert lanes_codegen.TARGET.read_text() == lanes_codegen.source()


def test_generated_lane_step_equals_the_scalar_dop853_step() -> None:
    """Every lane of the vectorised step against the scalar DOP853 step and error norm
    (:mod:`passym.numerics.dop853_kernel`) with the scalar two-link RHS, and its guard at
    the new state against the walker guards, on random chains, walkers and states, a width
    that leaves a short block."""
    from passym.numerics import RHS_SIG
    from passym.numerics.dop853_kernel import N_STAGES_EXTENDED, _error_norm, _rk_step
    from passym.numerics.first_class import by_address
    from passym.walkers.contact import guard_heelstrike, guard_midstance, midstance_margin
    from passym.walkers.lanes_rk import (
        BLOCK,
        R_CL,
        R_ERR,
        R_FAC,
        R_GEO,
        R_GN,
        R_H,
        R_K,
        R_Y,
        R_YN,
        rk_step_lanes,
    )
    from passym.walkers.stepper import guard_emerge

    rng = np.random.default_rng(7)
    W = 11
    ps = []
    for _ in range(W):
        c = coefficients(
            Chain(
                (
                    Link((PointMass(rng.uniform(1, 5), rng.uniform(0.2, 0.8), 0.0),), 1.0),
                    Link((PointMass(rng.uniform(1, 5), rng.uniform(0.2, 0.8), 0.0),), None),
                )
            )
        )
        ps.append(pack(c))
    CL = np.ascontiguousarray(np.stack([lane_coefficients(p) for p in ps], axis=1))
    Y = rng.uniform(-0.5, 0.5, (4, W))
    HS = rng.uniform(1e-3, 5e-2, W)
    KS = np.zeros((13, 4, W))
    rhs = by_address(two_link_rhs, RHS_SIG)
    for lane in range(W):
        out = np.empty(4)
        two_link_rhs(0.0, np.ascontiguousarray(Y[:, lane]), ps[lane], out)
        KS[0, :, lane] = out
    GEO, pw = np.zeros((8, W)), []
    for lane in range(W):
        L1, L2, slope = rng.uniform(0.5, 1.2), rng.uniform(0.5, 1.2), rng.uniform(-0.1, 0.1)
        pw.append(np.concatenate([ps[lane], [L1, L2, math.sin(slope), math.cos(slope)]]))
        GEO[:, lane] = [L1, L2, math.sin(slope), math.cos(slope), 0, 0, 0, lane % 3]
        GEO[6, lane] = midstance_margin(pw[lane])
    S = _blocks(W)
    for lane in range(W):
        b, j = divmod(lane, BLOCK)
        S[b, R_Y : R_Y + 4, j], S[b, R_H, j], S[b, R_K : R_K + 4, j] = (
            Y[:, lane],
            HS[lane],
            KS[0, :, lane],
        )
        S[b, R_CL : R_CL + 8, j], S[b, R_GEO : R_GEO + 8, j] = CL[:, lane], GEO[:, lane]
    rk_step_lanes(S, 1e-9, 1e-11)
    YN, ERR, GN, FAC = np.zeros((4, W)), np.zeros(W), np.zeros(W), np.zeros(W)
    for lane in range(W):
        b, j = divmod(lane, BLOCK)
        KS[:, :, lane] = S[b, R_K : R_K + 52, j].reshape(13, 4)
        YN[:, lane], ERR[lane] = S[b, R_YN : R_YN + 4, j], S[b, R_ERR, j]
        GN[lane], FAC[lane] = S[b, R_GN, j], S[b, R_FAC, j]
    for lane in range(W):
        K = np.zeros((N_STAGES_EXTENDED, 4))
        K[0] = KS[0, :, lane]
        y = np.ascontiguousarray(Y[:, lane])
        y_new, ys = np.empty(4), np.empty(4)
        _rk_step(rhs, 0.0, y, HS[lane], ps[lane], K, ys, y_new)
        np.testing.assert_allclose(YN[:, lane], y_new, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(KS[:, :, lane], K[:13], rtol=1e-12, atol=1e-13)
        err = _error_norm(K, HS[lane], y, y_new, 1e-9, 1e-11)
        # the norm is a difference of stages over rtol·|y|: the two RHS routes' rounding
        # (g·G products formed before or after) shows at ~1e-5 of it
        assert abs(ERR[lane] - err) <= 1e-3 * err + 1e-9, (lane, ERR[lane], err)
        assert abs(FAC[lane] - ERR[lane] ** -0.125) <= 4e-16 * FAC[lane], lane  # three sqrt
        guard = (guard_midstance, guard_emerge, guard_heelstrike)[lane % 3]
        assert abs(GN[lane] - guard(0.0, y_new, pw[lane])) <= 1e-14, lane


def test_probe_guards_equal_the_walker_guards_on_the_dense_output() -> None:
    """The vectorised probe samples (two angles of the continuous extension, the branch-free
    guard) against ``dense_eval`` and the scalar walker guards at the same times."""
    from passym.numerics.dop853_kernel import N_DENSE, N_PROBE, dense_eval
    from passym.walkers.contact import guard_heelstrike, guard_midstance, midstance_margin
    from passym.walkers.lanes_chunk import _probe_guards
    from passym.walkers.lanes_rk import R_GEO
    from passym.walkers.stepper import guard_emerge

    rng = np.random.default_rng(11)
    for trial in range(30):
        F = rng.normal(0.0, 0.05, (N_DENSE, 4))
        y_old = rng.uniform(-0.6, 0.6, 4)
        t, h = rng.uniform(0, 1), rng.uniform(1e-3, 5e-2)
        L1, L2, slope = rng.uniform(0.5, 1.2), rng.uniform(0.5, 1.2), rng.uniform(-0.1, 0.1)
        chain = Chain(
            (Link((PointMass(2.0, 0.5, 0.0),), 1.0), Link((PointMass(2.0, 0.5, 0.0),), None))
        )
        pw = np.concatenate([pack(coefficients(chain)), [L1, L2, math.sin(slope), math.cos(slope)]])
        phase = trial % 3
        S = _blocks(11)
        geo = [L1, L2, math.sin(slope), math.cos(slope), 0, 0, midstance_margin(pw), phase]
        S[1, R_GEO : R_GEO + 8, 2] = geo
        out = np.empty(N_PROBE)
        _probe_guards(F, y_old, t, h, S, 1, 2, out)
        guard = (guard_midstance, guard_emerge, guard_heelstrike)[phase]
        yb = np.empty(4)
        for j in range(N_PROBE):
            t_c = t + h * ((j + 1) / (N_PROBE + 1))
            dense_eval(F, y_old, t, h, t_c, yb)
            assert abs(out[j] - guard(t_c, yb, pw)) <= 1e-14, (trial, j)


def test_lane_dense_equals_the_scalar_dense_coefficients() -> None:
    """The generated per-lane continuous extension against ``dense_coefficients`` with the
    scalar two-link RHS, on the stages of a real step of random chains."""
    from passym.numerics import RHS_SIG
    from passym.numerics.dop853_kernel import (
        N_DENSE,
        N_STAGES_EXTENDED,
        _rk_step,
        dense_coefficients,
    )
    from passym.numerics.first_class import by_address
    from passym.walkers.lanes_rk import BLOCK, R_CL, R_K, lane_dense

    rng = np.random.default_rng(17)
    rhs = by_address(two_link_rhs, RHS_SIG)
    W = 11
    ps = []
    for _ in range(W):
        links = (
            Link((PointMass(rng.uniform(1, 5), rng.uniform(0.2, 0.8), 0.0),), 1.0),
            Link((PointMass(rng.uniform(1, 5), rng.uniform(0.2, 0.8), 0.0),), None),
        )
        ps.append(pack(coefficients(Chain(links))))
    S = _blocks(W)
    for lane in range(W):
        b, j = divmod(lane, BLOCK)
        S[b, R_CL : R_CL + 8, j] = lane_coefficients(ps[lane])
        y, h = rng.uniform(-0.5, 0.5, 4), rng.uniform(1e-3, 5e-2)
        K = np.zeros((N_STAGES_EXTENDED, 4))
        two_link_rhs(0.0, y, ps[lane], K[0])
        y_new, ys = np.empty(4), np.empty(4)
        _rk_step(rhs, 0.0, y, h, ps[lane], K, ys, y_new)
        S[b, R_K : R_K + 52, j] = K[:13].ravel()
        F_ref = np.empty((N_DENSE, 4))
        dense_coefficients(rhs, 0.0, h, y, y_new, ps[lane], K, F_ref, ys)
        F = np.empty((N_DENSE, 4))
        lane_dense(S, b, j, h, y, y_new, F)
        # high rows are sums of large terms that cancel: an absolute 1e-13 (rad, rad/s) per
        # row bounds the interpolant's difference by 7e-13 anywhere in the step
        np.testing.assert_allclose(F, F_ref, rtol=1e-9, atol=1e-13)


def _blocks(W: int) -> np.ndarray:
    """Zeroed lane blocks of :mod:`passym.walkers.lanes_rk` for ``W`` lanes."""
    from passym.walkers.lanes_rk import BLOCK, ROWS

    return np.zeros(((W + BLOCK - 1) // BLOCK, ROWS, BLOCK))
