"""Your baseline (issue 25, item 5): J, changes and "S0" constraints relative to any design.

References: eq (24) written out by hand from single-design RMS (lti.norm.rms, itself
checked against frequency integration in test_norm.py) with the baseline's RMS as the
denominators; the static sag by hand, m g b/(a+b) / k (the strut's static stiffness);
the default's output compared with the result of an explicit S0 baseline and with the
absence of every baseline field (main's output was also diffed by hand: see the commit).
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import lti
from lti.model import OUTPUTS
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.problem import DEFAULT_CONSTRAINTS, Constraint, DesignProblem
from lti.road import Road
from lti.scenario import Condition, Scenario
from lti.search import Task, settings_of
from lti.suspension import Suspension
from lti.swarm import PSOOptions
from lti.vehicle import GRAVITY, HalfCar

SCEN = Scenario(road="B", speed=20.0)
#: A production design of another network than the tuned one (k | c against S1's).
PRODUCTION = Suspension("k | c", front={"k": 21000.0, "c": 1900.0},
                        rear={"k": 24000.0, "c": 1700.0})
TINY = PSOOptions(particles=6, iterations=3)


def eq24_by_hand(design, base, road="B", speed=20.0, vehicle=HalfCar()):
    """eq (24), default weights (summing to 1), ``base``'s RMS as the denominators."""
    r0 = rms(vehicle, base, Road.iso(road), speed)
    r = rms(vehicle, design, Road.iso(road), speed)
    q = {k: r[k] / r0[k] for k in OUTPUTS}
    return (0.4 * q["body_acc"] + 0.2 * q["pitch_acc"]
            + 0.1 * (q["travel_front"] + q["travel_rear"])
            + 0.1 * (q["tire_load_front"] + q["tire_load_rear"]))


@pytest.mark.parametrize("name", list(LAYOUTS))
@pytest.mark.parametrize("objective", [None, "comfort"])
def test_the_design_as_its_own_baseline_scores_one_exactly(name, objective):
    # the test: the same RMS in numerator and denominator, ratios of exactly 1
    s = Suspension(name)
    assert lti.evaluate(s, SCEN, objective=objective, baseline=s).J == 1.0
    other = Suspension("k | c", front={"k": 18000.0, "c": 2100.0},
                       rear={"k": 20000.0, "c": 1800.0})
    assert lti.evaluate(other, SCEN, objective=objective, baseline=other).J == 1.0


def test_j_is_eq24_over_the_baseline():
    a = lti.evaluate("S1", SCEN, baseline=PRODUCTION)
    assert a.J == pytest.approx(eq24_by_hand(Suspension("S1"), PRODUCTION), rel=1e-12)
    for k in OUTPUTS:  # the table's baseline column is the production design's RMS
        assert a.baseline[k] == pytest.approx(rms(HalfCar(), PRODUCTION, Road.iso("B"),
                                                  20.0)[k], rel=1e-12)
    text = str(a)
    assert "normalised so baseline = 1" in text
    assert "baseline: network k | c, front {'k': 21000.0, 'c': 1900.0}" in text
    d = a.to_dict()["baseline"]
    assert d["name"] == "baseline" and d["design"] == PRODUCTION.to_dict()
    assert d["breaks"] == []


def test_a_preset_baseline_is_named():
    a = lti.evaluate("S1", SCEN, baseline="S3b")
    assert a.J == pytest.approx(eq24_by_hand(Suspension("S1"), Suspension("S3b")), rel=1e-12)
    assert "normalised so S3b = 1" in str(a) and "baseline S3b (Table 3 values)" in str(a)


def test_a_profile_is_normalised_case_by_case():
    prof = Scenario(conditions=[Condition("A", 10.0, 0.7), Condition("C", 25.0, 0.3)])
    a = lti.evaluate("S2", prof, baseline=PRODUCTION)
    for c, road, speed in zip(a.cases, "AC", (10.0, 25.0)):
        assert c.J == pytest.approx(eq24_by_hand(Suspension("S2"), PRODUCTION, road, speed),
                                    rel=1e-12)
    assert "J of each case normalised by baseline on that case" in str(a)
    r = lti.sweep(Suspension("S2"), prof, baseline=PRODUCTION)
    np.testing.assert_allclose(r.J, [c.J for c in a.cases], rtol=1e-13)
    assert r.to_dict()["baseline"]["design"] == PRODUCTION.to_dict()


def test_an_s0_constraint_reads_the_baseline():
    base = rms(HalfCar(), PRODUCTION, Road.iso("B"), 20.0)["travel_front"]
    p = DesignProblem("S1", SCEN, constraints=[Constraint("travel_front", "<=", "baseline")],
                      baseline=PRODUCTION)
    assert p.constraints[0].value == "S0"  # one token: the baseline's own value
    assert float(p.limit(p.constraints[0])) == pytest.approx(base, rel=1e-12)
    ev = p.evaluate(Suspension("S1"))
    v = rms(HalfCar(), Suspension("S1"), Road.iso("B"), 20.0)["travel_front"]
    assert ev.G[0, 0] == pytest.approx(max(0.0, v / base - 1), abs=1e-12)
    assert p.baseline_breaks() == ()  # the baseline meets its own value


def test_a_baseline_that_breaks_a_sag_limit_is_reported():
    # the case: --sag-max 0.15 with S0, whose front sag is m g b/(a+b) / k = 0.213 m
    car = HalfCar()
    sag = car.body_mass * GRAVITY * car.b / (car.a + car.b) / LAYOUTS["S0"].front.as_dict()["k"]
    cons = [Constraint("sag_front", "<=", 0.15)]
    a = lti.evaluate("S3b", SCEN, constraints=cons)
    assert a.baseline_breaks == (f"sag_front <= 0.15 m (S0 has {sag:.4g} m)",)
    assert a.to_dict()["baseline"]["breaks"] == list(a.baseline_breaks)
    assert (f"warning: the baseline S0 breaks the constraints the designs are held to: "
            f"sag_front <= 0.15 m (S0 has {sag:.4g} m)") in str(a)
    r = lti.optimize("S1", SCEN, constraints=[*DEFAULT_CONSTRAINTS, *cons], options=TINY,
                     restarts=1, max_restarts=1, progress=False)
    assert r.baseline_breaks == a.baseline_breaks
    assert "warning: the baseline S0 breaks" in str(r)
    assert r.to_dict()["baseline"]["breaks"] == list(a.baseline_breaks)
    # a baseline that meets it is not flagged
    stiff = Suspension("S0", front={"k": 40000.0})
    assert lti.evaluate("S3b", SCEN, constraints=cons, baseline=stiff).baseline_breaks == ()


def test_the_default_is_s0_as_before():
    # the default renders no baseline field or line; an explicit S0 is the default
    for a, b in ((lti.evaluate("S1", SCEN), lti.evaluate("S1", SCEN, baseline="S0")),
                 (lti.evaluate("S1", SCEN), lti.evaluate("S1", SCEN, baseline=Suspension("S0")))):
        assert str(a) == str(b) and a.to_dict() == b.to_dict()
        assert "baseline" not in a.to_dict() and "baseline" not in str(a)
    assert lti.evaluate("S1", SCEN).J == pytest.approx(eq24_by_hand(Suspension("S1"),
                                                                    Suspension("S0")),
                                                       rel=1e-12)
    r = lti.optimize("S1", SCEN, options=TINY, restarts=1, max_restarts=1, progress=False)
    assert "baseline" not in r.to_dict() and "baseline" not in str(r)
    assert "normalised so S0 = 1" in str(r)
    assert "baseline" not in settings_of(SCEN)  # a checkpoint header as before


def test_optimize_and_catalogue_are_relative_to_the_baseline():
    r = lti.optimize("S1", SCEN, options=TINY, restarts=1, max_restarts=1, progress=False,
                     baseline=PRODUCTION)
    assert r.J == pytest.approx(eq24_by_hand(r.suspension, PRODUCTION), rel=1e-12)
    assert "normalised so baseline = 1" in str(r)
    res = lti.catalogue(["k | c", "S1"], SCEN, options=TINY, restarts=1, max_restarts=1,
                        workers=1, baseline=PRODUCTION)
    for row in res.rows:
        net = lti.parse_network(row.network)
        s = Suspension(net, front=row.front, rear=row.rear)
        assert row.J == pytest.approx(eq24_by_hand(s, PRODUCTION), rel=1e-12)
    assert res.to_dict()["baseline"]["design"] == PRODUCTION.to_dict()
    assert res.settings["baseline"] == PRODUCTION.to_dict()
    task = Task("k | c", SCEN, lti.Objective(), DEFAULT_CONSTRAINTS, TINY, 0,
                baseline=PRODUCTION)
    back = pickle.loads(pickle.dumps(task))  # a worker's copy keeps the baseline
    assert back.baseline == PRODUCTION and back.problem().baseline_design == PRODUCTION


def test_a_pareto_front_is_normalised_by_the_baseline():
    f = lti.pareto("S1", ["body_acc", "travel_max"], SCEN, points=3, options=TINY,
                   baseline=PRODUCTION)
    r0 = rms(HalfCar(), PRODUCTION, Road.iso("B"), 20.0)
    np.testing.assert_allclose(f.baseline, [r0["body_acc"],
                                            max(r0["travel_front"], r0["travel_rear"])],
                               rtol=1e-12)
    np.testing.assert_allclose(f.marks["baseline"], f.baseline, rtol=1e-12)
    assert "normalised by baseline's values" in str(f)
    head = next(line for line in f.to_csv().splitlines() if not line.startswith("#"))
    assert head.startswith("body_acc,travel_max,body_acc_over_baseline,")
    assert f.to_dict()["baseline_design"]["design"] == PRODUCTION.to_dict()


def test_the_baseline_values_are_cached_per_baseline():
    scen = Scenario(road="A", speed=15.0)
    a = DesignProblem("S1", scen, baseline=PRODUCTION)
    b = DesignProblem("S2", scen, baseline=PRODUCTION)
    c = DesignProblem("S1", scen)
    assert a.baseline is b.baseline  # one solve for the scenario and baseline
    assert not np.array_equal(a.baseline, c.baseline)
    assert a.with_network("S3").baseline_design == PRODUCTION


@pytest.mark.parametrize("bad, kind, words", [
    (Suspension.batch("k | c", [[2e4, 1e3], [3e4, 1e3]], [[2e4, 1e3], [3e4, 1e3]]),
     lti.errors.InputError, "baseline must be one design, got a batch of 2"),
    (3.0, lti.errors.InputTypeError, "baseline must be a Suspension or a preset name"),
    ("S9", lti.errors.InputError, "layout 'S9' is neither a preset"),
])
def test_a_bad_baseline_is_refused(bad, kind, words):
    with pytest.raises(kind, match=words):
        DesignProblem("S1", baseline=bad)


def test_a_baseline_without_a_stationary_response_is_refused():
    # an inerter alone carries no static load: the body drifts, no stationary RMS
    drift = Suspension("b", front={"b": 100.0}, rear={"b": 100.0})
    with pytest.raises(lti.errors.InputError, match="the baseline 'b' .* has no stationary "
                                                    "RMS .* or choose another baseline"):
        lti.evaluate("S1", SCEN, baseline=drift)
