"""Hostile input to the Python API: the obvious forms work, the rest raise a TypeError or
ValueError that names the parameter and the rule (issue 8's list)."""

import numpy as np
import pytest

from lti import HalfCar, Road, Strut, Suspension, rms, rms_batch
from lti.swarm import PSOOptions, optimize


def test_obvious_forms_are_accepted():
    a = rms(HalfCar(), "S1", "A", 10.0)
    b = rms(HalfCar(), Suspension("s1"), Road.iso("a"), 10.0)
    assert a == b


def _batch(net, front, rear):
    return Suspension.batch(net, front, rear)


@pytest.mark.parametrize("call, exc, msg", [
    (lambda: rms(HalfCar(), "k|c", Road.iso("A"), 10), ValueError,
     "layout 'k | c' is not a preset, so front and rear must give values for k, c"),
    (lambda: rms(HalfCar(), ("S1", "S1"), "A", 10), TypeError,
     "a design must be a Suspension or a preset name, got tuple"),
    (lambda: rms(HalfCar(), _batch("k | c", [[1e4, 1e3]] * 2, [[1e4, 1e3]] * 2), "A", 10),
     ValueError, "this suspension is a batch of 2"),
    (lambda: rms(HalfCar(), "S1", "A", 10, independent="no"), TypeError,
     "independent must be True or False"),
    (lambda: rms("car", "S1", "A", 10), TypeError, "vehicle must be a HalfCar"),
    (lambda: rms(HalfCar(), "S1", "A", -1), ValueError,
     "speed must be a positive finite number"),
    (lambda: rms(HalfCar(), "S1", "Z", 10), ValueError, "road grade must be one of A-H"),
    (lambda: _batch("k | c", [[1.0, np.nan]], [[1.0, 1.0]]), ValueError,
     "front_values must hold positive finite values"),
    (lambda: _batch("k | c", [[1e4, 1e3]], [[1e4, 1e3], [1e4, 1e3]]), ValueError,
     "the same number of designs"),
    (lambda: _batch("k | c", [[1e4, 1e3, 5.0]], [[1e4, 1e3]]), ValueError,
     "front_values must have shape \\(N, 2\\)"),
    (lambda: rms_batch(HalfCar(), _batch("k | (b - c)", [[1e4, -300.0, 1e3]],
                                         [[1e4, 300.0, 1e3]]), "A", 10), ValueError,
     "passive elements"),
    (lambda: rms_batch(HalfCar(), "S1", "A", 10, threads="x"), TypeError, "threads"),
    (lambda: Strut("k | c", {"k": 1e4, "c": 1e300}), ValueError,
     "c = 1e\\+300 N s/m is outside the supported damper range"),
    (lambda: Strut("k | c", {"k": 1e4}), ValueError, "parameter 'c' .* has no value"),
    (lambda: optimize("S1", bounds={"k": 5}, options=PSOOptions(2, 1)), ValueError,
     "bounds of 'k' must be a \\(lo, hi\\) pair of numbers"),
    (lambda: optimize("S1", restarts=0, options=PSOOptions(2, 1)), ValueError,
     "restarts must be a positive integer"),
    (lambda: PSOOptions(particles=2.5), TypeError, "particles must be a positive integer"),
    (lambda: HalfCar(a=float("inf")), ValueError, "a must be a positive finite number"),
])
def test_hostile_api_input(call, exc, msg):
    with pytest.raises(exc, match=msg):
        call()


@pytest.mark.parametrize("call, exc, msg", [
    (lambda: _evaluate()(("S1", "S1")), TypeError,
     "a design must be a Suspension or a preset name, got tuple"),
    (lambda: _evaluate()("S1", {"road": "A"}), TypeError, "scenario must be a Scenario"),
    (lambda: _evaluate()("S1", constraints=[("sag_front", "<=", 0.3)]), TypeError,
     "constraints must hold Constraint objects"),
    (lambda: _evaluate()("S1", objective="smooth"), ValueError,
     "objective must be one of eq24, comfort, quarter, full or weights on outputs, got 'smooth'"),
    (lambda: _evaluate()("S1", model="exact"), TypeError, "model must be a stationary model"),
])
def test_hostile_evaluate_input(call, exc, msg):
    """lti.evaluate names the parameter, the rule and the value."""
    with pytest.raises(exc, match=msg):
        call()


def _evaluate():
    from lti.assessment import evaluate  # lazy: this file's other tests need no assessment

    return evaluate
