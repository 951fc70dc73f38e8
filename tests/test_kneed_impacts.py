"""Kneed walker: impacts against the floating-base reference, energy within each phase, and
the compass gait as the knee-locked, massless-shank case."""

from __future__ import annotations

import math

import numpy as np
import pytest

from passym.chains.model import PointMass
from passym.walkers.gait import walk as compass_walk
from passym.walkers.kneed.impacts import expand, heel_strike, knee_strike
from passym.walkers.kneed.model import KneedLeg, KneedWalker, Segment
from passym.walkers.kneed.step import kneed_phases, take_kneed_step, walk_kneed
from passym.walkers.model import Leg, Walker
from tests.reference import kneed_reference as ref

#: Hsu Chen 2007's stable gait after heel strike (stance, swing thigh, swing shank), with the
#: stance angle from the upward vertical: passym's θ1 = π + q1
HC_Q = (0.1877, -0.2884, -0.2884)
HC_QD = (-1.1014, -0.0399, -0.0399)


def hsu_chen() -> KneedWalker:
    leg = KneedLeg(Segment(0.5, (PointMass(0.5, 0.325),)), Segment(0.5, (PointMass(0.05, 0.125),)))
    return KneedWalker(0.0504, 0.5, leg, leg, name="Hsu Chen 2007")


def lopsided() -> KneedWalker:
    """Asymmetric, off-axis masses, unequal segments: nothing cancels by symmetry."""
    left = KneedLeg(
        Segment(0.45, (PointMass(0.7, 0.2, 0.03), PointMass(0.2, 0.4))),
        Segment(0.5, (PointMass(0.15, 0.1, -0.02),)),
    )
    right = KneedLeg(
        Segment(0.55, (PointMass(0.4, 0.3),)),
        Segment(0.42, (PointMass(0.08, 0.2, 0.01), PointMass(0.05, 0.4))),
    )
    return KneedWalker(0.03, 1.3, left, right, gravity=9.81)


def hc_start() -> np.ndarray:
    return np.array([math.pi + HC_Q[0], HC_Q[1], HC_Q[2], *HC_QD])


@pytest.mark.parametrize("stance", ["left", "right"])
def test_knee_strike_equals_floating_base_reference(stance: str) -> None:
    rng = np.random.default_rng(1)
    w = lopsided()
    for _ in range(5):
        th1 = math.pi + rng.uniform(-0.3, 0.3)
        th2 = rng.uniform(-0.4, 0.4)
        y = np.array([th1, th2, th2, *rng.uniform(-2, 2, 3)])
        got = knee_strike(w, stance, y)
        want = ref.knee_strike(w, stance, y)
        assert want[1] == pytest.approx(want[2], abs=1e-13)  # the knee is locked
        np.testing.assert_allclose(got[:2], y[:2], rtol=0, atol=0)
        np.testing.assert_allclose(got[2:], want[:2], rtol=0, atol=1e-12)


@pytest.mark.parametrize("stance", ["left", "right"])
def test_heel_strike_equals_floating_base_reference(stance: str) -> None:
    rng = np.random.default_rng(2)
    w = lopsided()
    for _ in range(5):
        th1 = math.pi + rng.uniform(-0.3, 0.3)
        th2 = rng.uniform(-0.4, 0.4)
        y4 = np.array([th1, th2, *rng.uniform(-2, 2, 2)])
        got = heel_strike(w, stance, y4)
        qd_plus, _ = ref.heel_strike(w, stance, expand(y4))
        rates = qd_plus[2:]
        # the new stance leg is the old swing leg from its foot up; the new swing leg the old
        # stance leg from the hip down, straight, with no relative rate
        assert math.cos(got[0] - (th2 + math.pi)) == pytest.approx(1.0, abs=1e-15)
        assert math.cos(got[1] - (th1 - math.pi)) == pytest.approx(1.0, abs=1e-15)
        assert got[2] == got[1] and got[5] == got[4]
        np.testing.assert_allclose(got[3], rates[1], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[3], rates[2], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[4], rates[0], rtol=0, atol=1e-12)


def test_energy_conserved_within_each_phase() -> None:
    w = hsu_chen()
    s = take_kneed_step(kneed_phases(w), "left", hc_start(), rtol=1e-12)
    assert s.y_knee is not None and s.y_locked is not None and s.y_end is not None
    g = w.gravity
    # unlocked swing, by the independent energy of the floating reference
    e0, e1 = ref.energy(w, "left", hc_start(), g), ref.energy(w, "left", s.y_knee, g)
    assert abs(e1 - e0) < 1e-10
    # locked swing: the knee-locked states as unlocked states with a straight knee
    e2, e3 = ref.energy(w, "left", expand(s.y_locked), g), ref.energy(w, "left", expand(s.y_end), g)
    assert abs(e3 - e2) < 1e-10
    # the impacts lose exactly the step's reported energies
    assert e1 - e2 == pytest.approx(s.energy_lost_knee, abs=1e-12)
    assert s.energy_lost_knee > 0 and s.energy_lost_heel > 0
    assert 0 < s.knee_strike_time < s.time


def test_heel_strike_loss_is_the_reference_loss() -> None:
    w = hsu_chen()
    s = take_kneed_step(kneed_phases(w), "left", hc_start())
    assert s.y_end is not None and s.y_next is not None
    qd_plus, foot_v = ref.heel_strike(w, "left", expand(s.y_end))
    q, qd_minus = ref.floating_state(w, "left", expand(s.y_end))
    M = ref.mass_matrix(w, "left", q)
    lost = 0.5 * qd_minus @ M @ qd_minus - 0.5 * qd_plus @ M @ qd_plus
    assert lost == pytest.approx(s.energy_lost_heel, abs=1e-12)
    # the old stance foot leaves the slope (its velocity points away from it)
    normal = np.array([math.sin(w.slope), math.cos(w.slope)])
    assert foot_v @ normal > 0


def test_massless_shanks_with_locked_knees_walk_the_compass_gait() -> None:
    thigh = Segment(0.6, (PointMass(2.0, 0.25), PointMass(1.0, 0.55, 0.01)))
    shank = Segment(0.4)
    kneed = KneedWalker(0.05, 4.0, KneedLeg(thigh, shank), KneedLeg(thigh, shank), gravity=9.81)
    compass = Walker(
        0.05,
        4.0,
        Leg(1.0, (PointMass(2.0, 0.25), PointMass(1.0, 0.55, 0.01))),
        Leg(1.0, (PointMass(2.0, 0.25), PointMass(1.0, 0.55, 0.01))),
        gravity=9.81,
    )
    assert kneed.locked_walker() == compass
    y4 = np.array([math.pi + 0.2, -0.3, -1.2, -0.1])
    a = walk_kneed(kneed, expand(y4), steps=6)
    b = compass_walk(compass, y4, steps=6)
    assert len(a.steps) == len(b.steps) == 6
    for ks, cs in zip(a.steps, b.steps, strict=True):
        assert ks.knee_strike_time == 0.0 and ks.energy_lost_knee == 0.0
        assert ks.time == pytest.approx(cs.time, abs=1e-12)
        assert ks.length == pytest.approx(cs.length, abs=1e-12)
        assert ks.energy_lost_heel == pytest.approx(cs.energy_lost, abs=1e-12)
        assert ks.y_next is not None and cs.y_next is not None
        np.testing.assert_allclose(ks.y_next[[0, 1, 3, 4]], cs.y_next, rtol=0, atol=1e-12)
