"""Eq (24) against hand arithmetic (the expected values are worked out in the comments)."""

import numpy as np
import pytest

from lti.fitness import TRAVEL_PENALTY, Weights, baseline_rms, fitness, travel_violation
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar

BASE = np.array([0.2, 0.1, 0.002, 0.003, 100.0, 200.0])


def test_eq24_by_hand():
    r = np.array([0.1, 0.1, 0.004, 0.003, 50.0, 100.0])
    # ratios 0.5, 1, 2, 1, 0.5, 0.5 -> 0.4*0.5 + 0.2*1 + 0.1*(2 + 1) + 0.1*(0.5 + 0.5) = 0.8
    assert fitness(r, BASE)[0] == pytest.approx(0.8, rel=1e-15)


def test_travel_penalty_by_hand():
    r = np.array([0.1, 0.1, 0.004, 0.0015, 50.0, 100.0])
    # front travel 2x S0's (excess 1), rear half (no excess)
    assert travel_violation(r, BASE)[0] == pytest.approx(1.0)
    # 0.2 + 0.2 + 0.1*(2 + 0.5) + 0.1 = 0.75, plus the penalty 10 * 1
    assert fitness(r, BASE, travel="penalty")[0] == pytest.approx(0.75 + TRAVEL_PENALTY)
    assert fitness(r, BASE, travel="off")[0] == pytest.approx(0.75)


def test_baseline_scores_one_and_unstable_is_inf():
    assert fitness(BASE, BASE)[0] == pytest.approx(1.0, rel=1e-15)  # weights sum to 1
    r = np.vstack([BASE, np.full(6, np.inf)])
    assert fitness(r, BASE).tolist() == [pytest.approx(1.0), np.inf]


def test_baseline_is_s0_on_the_same_road():
    v, road = HalfCar(), Road.iso("C")
    b = baseline_rms(v, road, 20.0)
    lay = LAYOUTS["S0"]
    from lti.norm import rms

    r = rms(v, Suspension.of(lay.front, lay.rear), road, 20.0)
    assert b.tolist() == pytest.approx(list(r.values()), rel=1e-14)
    # a rougher road scales every RMS by the square root of the roughness ratio
    b_a = baseline_rms(v, Road.iso("A"), 20.0)
    assert b / b_a == pytest.approx(np.full(6, 4.0), rel=1e-12)  # (256/16)^0.5


@pytest.mark.parametrize("kw, msg", [
    (dict(w1=-1), "w1 must be a non-negative finite number"),
    (dict(w1=0, w2=0, w3=0, w4=0), "must not all be zero"),
    (dict(w2=float("nan")), "w2 must be a non-negative finite number"),
])
def test_weights_validated(kw, msg):
    with pytest.raises(ValueError, match=msg):
        Weights(**kw)


def test_travel_mode_validated():
    with pytest.raises(ValueError, match="travel must be one of penalty, off"):
        fitness(BASE, BASE, travel="on")
