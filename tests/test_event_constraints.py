"""Road events inside the design problem (issue 17, item 6): ``EventCase`` windows,
``--event`` / ``--event-speed`` / ``--no-lift-off`` / ``--event-travel-max`` on ``check`` and
``optimize``.  The transient and its metrics are checked against independent references in
test_transient.py and test_event_metrics.py; here the plumbing and the invariants."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import run_cli

from lti.events import Bump
from lti.norm import design_arrays
from lti.presets import LAYOUTS
from lti.problem import Constraint, DesignProblem
from lti.scenario import EventCase, Scenario
from lti.suspension import Suspension
from lti.transient import event_response
from lti.vehicle import HalfCar

HUMP = "bump:height=0.08,length=3.7"  # a round-top road hump, 80 mm over 3.7 m



def _x(name):
    lay = LAYOUTS[name]
    return np.concatenate([lay.front.vector, lay.rear.vector])


def test_the_window_is_the_measurement_period_of_halfcar_event():
    """S0's decay on the car: the rear wheel leaves the hump at (3.7 + L)/u, then S0's
    slowest mode (numpy's eigenvalues) falls to 0.1 % in ln(1000)/s; S0's own automatic run
    ends within a coarse step of it."""
    s0, car = LAYOUTS["S0"], HalfCar()
    (_, A, *_), = design_arrays(car, s0.network, s0.front.vector[None], s0.network,
                                s0.rear.vector[None])
    rate = -np.linalg.eigvals(A[0]).real.max()
    window = (3.7 + car.wheelbase) / 8.0 + max(1.0, math.log(1e3) / rate)
    p = DesignProblem("S3b", Scenario(events=(EventCase(Bump(0.08, 3.7), 8.0),)),
                      objectives=("event_body_acc_wk_vdv",), constraints=())
    assert p.events[0].duration == pytest.approx(window, rel=1e-12)
    auto = event_response(car, Suspension("S0"), Bump(0.08, 3.7), 8.0)
    assert 0 <= auto.times[-1] - window <= auto.coarse_step
    assert p.describe()["events"][0]["event"] == {"kind": "bump", "height": 0.08,
                                                 "length": 3.7}
    given = EventCase(Bump(0.08, 3.7), 8.0, duration=2.0)
    assert DesignProblem("S3b", Scenario(events=(given,)),
                         constraints=()).events[0].duration == 2.0


def test_event_values_do_not_depend_on_the_batch():
    p = DesignProblem("S3b", Scenario(events=(EventCase(Bump(0.08, 3.7), 8.0),)), constraints=(),
                      objectives=("event_compression_front", "event_body_acc_wk_vdv",
                                  "event_settling_time"))
    x = _x("S3b")
    slow = x.copy()
    slow[[3, 7]] = 600.0  # small dampers: a slow decay that would widen an auto window
    alone = p.evaluate(x[None]).values[0]
    together = p.evaluate(np.vstack([x, slow])).values[0]
    np.testing.assert_array_equal(alone, together)


def test_unload_ratio_is_the_lost_wheel_load_over_the_static_load(capsys):
    code, out, err = run_cli(capsys, "event", "--layout", "S0", "--event", HUMP, "--speed", "8",
                         "--json")
    assert code == 0, err
    m = json.loads(out)["designs"][0]["metrics"]
    code, out, err = run_cli(capsys, "check", "--layout", "S0", "--event", HUMP, "--event-speed",
                         "8", "--json")
    assert code == 0, err
    d = json.loads(out)
    vals = d["events"]["values"]
    car = HalfCar()
    # one computation (issue 23, item 9): `event` and the problem agree to rounding
    for i, ax in enumerate(("front", "rear")):
        lost = max(-m[f"tire_load_{ax}"]["min"], 0.0)
        assert vals[f"event_unload_ratio_{ax}"]["design"] == pytest.approx(
            lost / car.wheel_loads[i], rel=1e-9)
        assert vals[f"event_compression_{ax}"]["design"] == pytest.approx(
            m[f"travel_{ax}"]["compression"], rel=1e-9)
    # S0 beside itself
    assert vals["event_body_acc_peak"]["design"] == vals["event_body_acc_peak"]["S0"]


def test_check_prints_the_events_and_the_constraints(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S3b", "--event", HUMP, "--event-speed",
                       "8", "--no-lift-off", "--event-travel-max", "0.04")
    assert code == 1  # a constraint is not met (issue 23)
    assert "road events (1; the worst over them" in out
    assert "constraint event_unload_ratio_front <= 1: met" in out
    assert "constraint event_compression_front <= 0.04 m: NOT MET" in out  # 46.6 mm


def test_optimize_meets_the_event_constraints(capsys):
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--event", HUMP,
                         "--event-speed", "8", "--no-lift-off", "--event-travel-max", "0.045",
                         "--particles", "12", "--iterations", "15", "--restarts", "1",
                         "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["rms"]["event_compression_front"] <= 0.045 * (1 + 1e-9)
    assert d["rms"]["event_unload_ratio_rear"] <= 1.0
    front = ",".join(f"{k}={v!r}" for k, v in d["front"].items())
    rear = ",".join(f"{k}={v!r}" for k, v in d["rear"].items())
    code, out, err = run_cli(capsys, "check", "--layout", "S1", "--front", front, "--rear", rear,
                         "--event", HUMP, "--event-speed", "8", "--no-lift-off",
                         "--event-travel-max", "0.045", "--json")
    assert code == 0, err
    c = json.loads(out)
    assert c["J"] == pytest.approx(d["J"], rel=1e-12)  # the re-check reproduces J
    assert all(x["met"] for x in c["constraints"])


def test_a_ratio_constraint_has_no_unit():
    assert str(Constraint("event_unload_ratio_front", "<=", 1.0)) == \
        "event_unload_ratio_front <= 1"


@pytest.mark.parametrize("argv, message", [
    (["check", "--layout", "S1", "--no-lift-off"],
     "--no-lift-off constrains the road-event output event_unload_ratio_front: give the "
     "events with --event"),
    (["check", "--layout", "S1", "--event-travel-max", "0.05"],
     "--event-travel-max constrains the road-event output"),
    (["check", "--layout", "S1", "--limit", "event_body_acc_peak<=3"],
     "--limit constrains the road-event output event_body_acc_peak"),
    (["check", "--layout", "S1", "--event-speed", "8"], "--event-speed is given without --event"),
    (["check", "--layout", "S1", "--event", HUMP, "--event-travel-max", "-1"],
     "--event-travel-max must be a positive number of metres, got -1"),
    (["check", "--layout", "S1", "--event", "bump:height=0.08"], "--event"),
    (["optimize", "--layout", "S1", "--event", HUMP, "--fluid", "geometry"],
     "road events are not linearised"),
])
def test_refusals(capsys, argv, message):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and message in err and err.count("\n") == 1, err
