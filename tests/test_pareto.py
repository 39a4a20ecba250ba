"""Pareto fronts: objectives, non-dominated sets, exact hypervolume, the epsilon sweep."""

from __future__ import annotations

import itertools
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from guards import AT_ONCE, capped

from lti.app.policy import BudgetExceeded, refuser
from lti.norm import rms_batch
from lti.pareto import (
    MAX_RUNS,
    REFERENCE,
    ParetoFront,
    ParetoFronts,
    check_objectives,
    evaluate_objectives,
    hypervolume,
    nondominated,
    pareto,
    problem_of,
)
from lti.presets import LAYOUTS
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions
from lti.vehicle import HalfCar

FAST = PSOOptions(particles=10, iterations=15)


def rms_of(net, X, road="A", speed=10.0):
    """The six RMS values of designs ``X`` (front then rear values) by the kernel itself."""
    p = len(net.names)
    return rms_batch(HalfCar(), Suspension.batch(net, X[:, :p], X[:, p:]), Road.iso(road),
                     speed)


def brute_nondominated(F):
    n = len(F)
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        for j in range(n):
            if j != i and np.all(F[j] <= F[i]) and (np.any(F[j] < F[i]) or j < i):
                keep[i] = False
    return keep


def inclusion_exclusion(F, ref):
    """Volume of the union of the boxes [f, ref] by inclusion-exclusion (small n only)."""
    F = [f for f in F if np.all(f < ref)]
    total = 0.0
    for k in range(1, len(F) + 1):
        for sub in itertools.combinations(F, k):
            corner = np.max(sub, axis=0)
            total += (-1) ** (k + 1) * np.prod(ref - corner)
    return total


def test_objective_names():
    assert check_objectives(["body_acc", "tire_load_max"]) == ("body_acc", "tire_load_max")
    assert check_objectives(["comfort_av", "travel_sum", "pitch_acc_we"])
    assert check_objectives(["body_acc", "point_acc_wk"], point=0.5)
    with pytest.raises(TypeError, match="sequence of names"):
        check_objectives("body_acc,pitch_acc")


@pytest.mark.parametrize("text, message", [
    ("body_acc,tyre_load", r"unknown objective 'tyre_load': objectives are body_acc, "),
    ("body_acc", "give 2 or 3 objectives, got 1"),
    ("body_acc,pitch_acc,travel_max,tire_load_max", "got 4"),
    ("body_acc,body_acc", "must be distinct"),
    ("body_acc,point_acc_wk", "point_acc_wk needs a point"),
])
def test_objective_errors(text, message):
    with pytest.raises(ValueError, match=message):
        check_objectives(text.split(","))


@pytest.mark.parametrize("m", [2, 3, 4])
def test_nondominated_against_brute_force(m):
    rng = np.random.default_rng(m)
    for _ in range(20):
        F = np.round(rng.random((int(rng.integers(1, 40)), m)), 1)  # ties and duplicates
        assert np.array_equal(nondominated(F), brute_nondominated(F))


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_hypervolume_is_exact(m):
    rng = np.random.default_rng(10 + m)
    for _ in range(15):
        F = rng.random((int(rng.integers(1, 9)), m)) * 1.2  # some beyond the reference
        F[0] = np.round(F[0], 1)
        assert hypervolume(F, 1.0) == pytest.approx(inclusion_exclusion(F, np.ones(m)),
                                                    rel=1e-12, abs=1e-15)


def test_hypervolume_simple_cases():
    assert hypervolume([[0.5, 0.5]], 1.0) == pytest.approx(0.25)
    assert hypervolume([[0.0, 0.5], [0.5, 0.0]], [1.0, 1.0]) == pytest.approx(0.75)
    assert hypervolume([[0.5, 0.5, 0.5], [0.2, 0.9, 0.9]], 1.0) == pytest.approx(
        0.125 + 0.8 * 0.1 * 0.1 - 0.5 * 0.1 * 0.1)
    assert hypervolume([[1.5, 0.1]], 1.0) == 0.0  # beyond the reference
    F = np.random.default_rng(0).random((300, 3))
    assert hypervolume(F, 1.0) == pytest.approx(hypervolume(F[nondominated(F)], 1.0))
    # a Monte Carlo estimate agrees with the exact 3-D sweep
    P = np.random.default_rng(1).random((200_000, 3))
    dominated = np.zeros(len(P), dtype=bool)
    for f in F[nondominated(F)]:
        dominated |= np.all(P >= f, axis=1)
    assert dominated.mean() == pytest.approx(hypervolume(F, 1.0), abs=5e-3)


@pytest.fixture(scope="module")
def s1_front():
    return pareto("S1", ["body_acc", "tire_load_max"], points=4, options=FAST)


def test_front_is_nondominated_sorted_and_evaluated(s1_front):
    f = s1_front
    assert len(f.F) > 10 and np.all(nondominated(f.F))
    assert np.all(np.diff(f.F[:, 0]) >= 0) and np.all(np.diff(f.F[:, 1]) <= 0)
    assert f.hypervolume == pytest.approx(hypervolume(f.normalised, REFERENCE))
    assert len(f.runs) == 2 + 4
    # values re-evaluated independently: rms_batch and the max over the axles by hand
    net = LAYOUTS["S1"].network
    idx = [0, len(f.F) // 2, len(f.F) - 1]
    r = rms_of(net, f.X[idx])
    assert np.allclose(f.F[idx, 0], r[:, 0], rtol=1e-12)
    assert np.allclose(f.F[idx, 1], np.maximum(r[:, 4], r[:, 5]), rtol=1e-12)
    r0 = rms_of(LAYOUTS["S0"].network, Suspension("S0").vector[None])[0]
    assert np.allclose(f.F[0] / f.normalised[0], [r0[0], max(r0[4], r0[5])], rtol=1e-12)


def test_sweep_points_lie_on_the_front(s1_front):
    """Each feasible epsilon-run optimum is on (or weakly dominated by) the front, and the
    anchors bound it."""
    Fn = s1_front.normalised
    for run in s1_front.runs:
        if run.feasible:
            assert np.any(np.all(Fn <= run.best_F * (1 + 1e-12), axis=1))
    a = s1_front.anchors
    assert Fn[:, 0].min() <= a[0, 0] * (1 + 1e-12)
    assert Fn[:, 1].min() <= a[1, 1] * (1 + 1e-12)


def test_travel_limit_holds_on_every_point():
    f = pareto("S0", ["pitch_acc", "tire_load_sum"], points=3, options=FAST,
               travel_limit=1.6e-3)
    net = LAYOUTS["S0"].network
    r = rms_of(net, f.X)
    assert np.all(r[:, 2:4] <= 1.6e-3 * (1 + 1e-12))
    assert np.allclose(f.F[:, 1], r[:, 4] + r[:, 5], rtol=1e-12)
    g = pareto("S0", ["pitch_acc", "tire_load_sum"], points=3, options=FAST,
               travel_limit="s0")
    assert g.travel_limit == "S0" and "travel limit S0 (each axle)" in str(g)
    s0 = g.problem.baseline[0, [g.problem.outputs.index(t)
                                for t in ("travel_front", "travel_rear")]]
    r = rms_of(net, g.X)
    assert np.all(r[:, 2:4] <= s0 * (1 + 1e-12))
    with pytest.raises(ValueError, match="travel_limit must be a positive number"):
        pareto("S0", ["body_acc", "pitch_acc"], travel_limit=-1.0)


@pytest.mark.slow  # a three-objective front, 1 s; test-slow (CI) runs it
def test_three_objectives_and_weighted_outputs():
    f = pareto("S1", ["body_acc_wk", "tire_load_max", "travel_max"], points=2, options=FAST)
    assert f.F.shape[1] == 3 and np.all(nondominated(f.F))
    assert len(f.runs) == 3 + 4
    assert 0 < f.hypervolume <= (REFERENCE - 0.0) ** 3
    v = evaluate_objectives(f.problem, Suspension("S1"))
    assert v.shape == (3,) and np.all(v > 0)
    assert np.array_equal(v, f.marks["S1 (Table 3)"])
    assert np.array_equal(evaluate_objectives(f.problem, "S1"), v)


def test_same_front_on_any_executor(s1_front):
    with ThreadPoolExecutor(2) as ex:
        g = pareto("S1", ["body_acc", "tire_load_max"], points=4, options=FAST, executor=ex)
    assert np.array_equal(g.F, s1_front.F) and np.array_equal(g.X, s1_front.X)
    assert g.hypervolume == s1_front.hypervolume


def test_problem_errors():
    with pytest.raises(ValueError, match="unknown objective"):
        problem_of("k | c", ("body_acc", "nope"))
    with pytest.raises(ValueError, match="points must be a positive integer"):
        pareto("S0", ["body_acc", "pitch_acc"], points=0)


def test_near_copies_are_one_design():
    """Two runs that find the same design (to rounding) give one point of the front."""
    from lti.pareto import DISTINCT_TOL, _Archive

    ar = _Archive(2, 1)
    ar.add(np.array([[1.0, 2.0], [1.0 + 1e-9, 2.0 - 1e-9], [1.5, 1.0]]),
           np.array([[0.0], [1.0], [2.0]]))
    F, X = ar.front()
    assert len(F) == 2 and X[:, 0].tolist() == [0.0, 2.0]
    ar.add(np.array([[1.0 + 10 * DISTINCT_TOL, 2.0 - 10 * DISTINCT_TOL]]), np.array([[3.0]]))
    assert len(ar.front()[0]) == 3  # beyond the tolerance: a design of its own


@pytest.mark.parametrize("objectives, points", [(["body_acc", "pitch_acc"], 100_000_000),
                                                (["body_acc", "pitch_acc", "travel_max"],
                                                 1000)])
def test_too_many_runs_are_refused_before_anything_is_allocated(objectives, points):
    """``--points 100000000`` allocated 1.5 GB and took 8 s before its refusal: the run
    count is bounded first, under a memory and time cap here."""
    t0 = time.perf_counter()
    with capped(extra=256 * 2**20, seconds=20):
        with pytest.raises(ValueError, match=rf"points: {points} levels make \d+ PSO runs "
                                             rf"per layout .*at most MAX_RUNS = {MAX_RUNS}"):
            pareto("S1", objectives, points=points)
    assert time.perf_counter() - t0 < AT_ONCE


def test_at_most_max_runs_go_on_to_the_time_estimate():
    """MAX_RUNS runs are measured and reported to on_estimate (before any run starts); the
    command line's policy refuses them."""
    with pytest.raises(BudgetExceeded, match=f"{MAX_RUNS} PSO runs"):
        pareto("S1", ["body_acc", "pitch_acc"], points=MAX_RUNS - 2,
               on_estimate=refuser(False))


def test_the_library_reports_the_estimate_and_never_refuses():
    """No refusal in the library: the estimate goes to on_estimate, then the runs start."""
    seen, steps = [], []
    f = pareto("S0", ["body_acc", "pitch_acc"], points=1, options=PSOOptions(4, 2),
               on_estimate=lambda est: seen.append((est, len(steps))),
               progress=lambda done, total: steps.append((done, total)))
    (est, before), = seen
    assert before == 0 and est.what == "3 PSO runs" and est.value > 0 and est.workers == 1
    assert steps == [(1, 3), (2, 3), (3, 3)] and len(f.runs) == 3

    class Stop(Exception):
        pass

    def stop(est):
        raise Stop(est.what)

    with pytest.raises(Stop, match=f"{MAX_RUNS} PSO runs"):  # a huge sweep is not refused
        pareto("S1", ["body_acc", "pitch_acc"], points=MAX_RUNS - 2, on_estimate=stop)


@pytest.mark.parametrize("name, hint", [
    ("bounce_damping_ratio", "make it a constraint instead (bounce_damping_ratio>=0.2)"),
    ("pitch_frequency", "make it a constraint instead (pitch_frequency<=1.5)"),
    ("body_damping_ratio", "make it a constraint instead (body_damping_ratio>=0.2)"),
])
def test_modal_objectives_are_refused(name, hint):
    """Audit finding 2: a Pareto objective is minimised, so bounce_damping_ratio built a
    front towards zeta = 0.004 (a ringing body). Refused, naming the constraint to use."""
    with pytest.raises(ValueError, match=f"{name} is a modal output: a Pareto objective is "
                                         "minimised"):
        check_objectives(["body_acc", name])
    with pytest.raises(ValueError, match="better when larger"):
        check_objectives(["body_acc", "event_wheel_load_min_front"])
    try:
        check_objectives(["body_acc", name])
    except ValueError as e:
        assert hint in str(e)


def test_body_damping_ratio_bounds_a_front():
    """body_damping_ratio, refused as an objective, is a constraint of a front like any
    output (pareto --limit 'body_damping_ratio>=0.2'): S3b as given (its 0.552 Hz body mode
    at zeta 0.043, tests/test_modes.py) violates it."""
    from lti.problem import Constraint

    s3b = LAYOUTS["S3b"]
    p = problem_of(s3b.network, ("body_acc", "tire_load_max"),
                   constraints=[Constraint("body_damping_ratio", ">=", 0.2)])
    ev = p.evaluate(Suspension("S3b"))
    (zeta,) = ev.values_of("body_damping_ratio")[0][0]
    assert zeta == pytest.approx(0.0429, abs=1e-4)
    assert ev.G[0, 0] == pytest.approx(1 - zeta / 0.2, rel=1e-12)


@pytest.mark.slow  # three fronts, 2 s; test-slow (CI) runs it
def test_several_layouts_give_the_fronts_each_alone_gives(s1_front):
    """A sequence (keyed by str) or a mapping of layouts gives a ParetoFronts mapping whose
    fronts are those of each layout alone (every run's seed follows from its network)."""
    fronts = pareto(["S1", "k | c"], ["body_acc", "tire_load_max"], points=4, options=FAST)
    assert isinstance(fronts, ParetoFronts) and list(fronts) == ["S1", "k | c"]
    assert isinstance(fronts["S1"], ParetoFront) and len(fronts) == 2
    assert np.array_equal(fronts["S1"].F, s1_front.F)
    assert np.array_equal(fronts["S1"].X, s1_front.X)
    assert fronts["S1"].to_dict() == s1_front.to_dict()
    assert list(fronts["k | c"].marks) == ["S0 (Table 3)"]  # an expression: no preset's mark
    named = pareto({"mine": "k | c"}, ["body_acc", "tire_load_max"], points=4, options=FAST)
    assert np.array_equal(named["mine"].F, fronts["k | c"].F)
    assert named["mine"].name == "mine" and named["mine"].layout == "k | c"
    assert fronts.to_dict()["fronts"]["S1"] == s1_front.to_dict()
    assert str(fronts) == str(fronts["S1"]) + "\n\n" + str(fronts["k | c"])
    with pytest.raises(TypeError, match="layouts must be"):
        pareto(3, ["body_acc", "tire_load_max"])
    with pytest.raises(ValueError, match="layouts must not be empty"):
        pareto([], ["body_acc", "tire_load_max"])


def test_a_front_in_a_scenario():
    """The scenario carries the road, the speed and the body point of point_acc_wk: S0's
    values (the baseline) are those of the kernel on that road, the point is echoed."""
    small = PSOOptions(particles=6, iterations=3)
    f = pareto("S0", ["body_acc", "point_acc_wk"], Scenario(road="B", speed=20.0, point=0.5),
               points=1, options=small)
    r0 = rms_of(LAYOUTS["S0"].network, Suspension("S0").vector[None], "B", 20.0)[0]
    assert f.baseline[0] == pytest.approx(r0[0], rel=1e-12)
    d = f.to_dict()["inputs"]
    assert (d["road"]["grade"], d["speed"], d["point"]) == ("B", 20.0, 0.5)
    assert str(f).splitlines()[0].endswith("road B at 20 m/s")
    with pytest.raises(ValueError, match="point_acc_wk needs a point"):
        pareto("S0", ["body_acc", "point_acc_wk"], Scenario(road="B", speed=20.0))
    with pytest.raises(TypeError, match="scenario must be a Scenario"):
        pareto("S0", ["body_acc", "pitch_acc"], "B", points=1, options=small)
