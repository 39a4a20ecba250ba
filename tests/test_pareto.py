"""Pareto fronts: objectives, non-dominated sets, exact hypervolume, the epsilon sweep."""

from __future__ import annotations

import itertools
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from guards import capped

from lti.app.cli import parser as cli
from lti.budget import BudgetExceeded
from lti.norm import rms_batch
from lti.pareto import (
    MAX_RUNS,
    REFERENCE,
    check_objectives,
    evaluate_objectives,
    hypervolume,
    nondominated,
    pareto_front,
    problem_of,
)
from lti.presets import LAYOUTS
from lti.road import Road
from lti.swarm import PSOOptions
from lti.vehicle import HalfCar

FAST = PSOOptions(particles=10, iterations=15)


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
    return pareto_front("S1", ["body_acc", "tire_load_max"], points=4, options=FAST)


def test_front_is_nondominated_sorted_and_evaluated(s1_front):
    f = s1_front
    assert len(f.F) > 10 and np.all(nondominated(f.F))
    assert np.all(np.diff(f.F[:, 0]) >= 0) and np.all(np.diff(f.F[:, 1]) <= 0)
    assert f.hypervolume == pytest.approx(hypervolume(f.normalised, REFERENCE))
    assert len(f.runs) == 2 + 4
    # values re-evaluated independently: rms_batch and the max over the axles by hand
    net = LAYOUTS["S1"].network
    p = len(net.names)
    idx = [0, len(f.F) // 2, len(f.F) - 1]
    r = rms_batch(HalfCar(), net, f.X[idx, :p], net, f.X[idx, p:], Road.iso("A"), 10.0)
    assert np.allclose(f.F[idx, 0], r[:, 0], rtol=1e-12)
    assert np.allclose(f.F[idx, 1], np.maximum(r[:, 4], r[:, 5]), rtol=1e-12)
    s0 = LAYOUTS["S0"]
    r0 = rms_batch(HalfCar(), s0.network, s0.front.vector, s0.network, s0.rear.vector,
                   Road.iso("A"), 10.0)[0]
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
    f = pareto_front("S0", ["pitch_acc", "tire_load_sum"], points=3, options=FAST,
                     travel_limit=1.6e-3)
    net = LAYOUTS["S0"].network
    r = rms_batch(HalfCar(), net, f.X[:, :2], net, f.X[:, 2:], Road.iso("A"), 10.0)
    assert np.all(r[:, 2:4] <= 1.6e-3 * (1 + 1e-12))
    assert np.allclose(f.F[:, 1], r[:, 4] + r[:, 5], rtol=1e-12)
    g = pareto_front("S0", ["pitch_acc", "tire_load_sum"], points=3, options=FAST,
                     travel_limit="s0")
    s0 = g.problem.baseline[0, [g.problem.outputs.index(t)
                                for t in ("travel_front", "travel_rear")]]
    r = rms_batch(HalfCar(), net, g.X[:, :2], net, g.X[:, 2:], Road.iso("A"), 10.0)
    assert np.all(r[:, 2:4] <= s0 * (1 + 1e-12))
    with pytest.raises(ValueError, match="travel_limit must be a positive number"):
        pareto_front("S0", ["body_acc", "pitch_acc"], travel_limit=-1.0)


def test_three_objectives_and_weighted_outputs():
    f = pareto_front("S1", ["body_acc_wk", "tire_load_max", "travel_max"], points=2,
                     options=FAST)
    assert f.F.shape[1] == 3 and np.all(nondominated(f.F))
    assert len(f.runs) == 3 + 4
    assert 0 < f.hypervolume <= (REFERENCE - 0.0) ** 3
    lay = LAYOUTS["S1"]
    v = evaluate_objectives(f.problem, lay.front, lay.rear)
    assert v.shape == (3,) and np.all(v > 0)


def test_same_front_on_any_executor(s1_front):
    with ThreadPoolExecutor(2) as ex:
        g = pareto_front("S1", ["body_acc", "tire_load_max"], points=4, options=FAST,
                         executor=ex)
    assert np.array_equal(g.F, s1_front.F) and np.array_equal(g.X, s1_front.X)
    assert g.hypervolume == s1_front.hypervolume


def test_problem_errors():
    with pytest.raises(ValueError, match="unknown objective"):
        problem_of("k | c", ("body_acc", "nope"))
    with pytest.raises(ValueError, match="points must be a positive integer"):
        pareto_front("S0", ["body_acc", "pitch_acc"], points=0)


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
            pareto_front("S1", objectives, points=points, force=True)
    assert time.perf_counter() - t0 < 1


def test_at_most_max_runs_go_on_to_the_time_estimate():
    with pytest.raises(BudgetExceeded, match=f"{MAX_RUNS} PSO runs"):
        pareto_front("S1", ["body_acc", "pitch_acc"], points=MAX_RUNS - 2)


def test_the_command_line_refuses_a_huge_front_in_one_line(capsys):
    with capped(extra=256 * 2**20, seconds=20):
        code = cli.main(["pareto", "--points", "100000000"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "MAX_RUNS" in err[0]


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


def test_the_command_line_refuses_a_modal_objective_in_one_line(capsys):
    code = cli.main(["pareto", "--layout", "S1", "--objectives", "body_acc,bounce_damping_ratio"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and err == ["halfcar: error: --objectives: bounce_damping_ratio is a modal "
                                 "output: a Pareto objective is minimised; use --limit "
                                 "'bounce_damping_ratio>=0.2'"]
    assert cli.main(["pareto", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "outputs to minimise" in help_text and "bound those with --limit" in help_text


def test_body_damping_ratio_bounds_a_front():
    """body_damping_ratio, refused as an objective, is a constraint of a front like any
    output (pareto --limit 'body_damping_ratio>=0.2'): S3b as given (its 0.552 Hz body mode
    at zeta 0.043, tests/test_modes.py) violates it."""
    from lti.problem import Constraint

    s3b = LAYOUTS["S3b"]
    p = problem_of(s3b.network, ("body_acc", "tire_load_max"),
                   constraints=[Constraint("body_damping_ratio", ">=", 0.2)])
    ev = p.evaluate(np.atleast_2d(np.concatenate([s3b.front.vector, s3b.rear.vector])))
    (zeta,) = p.values_of(ev, "body_damping_ratio")[0][0]
    assert zeta == pytest.approx(0.0429, abs=1e-4)
    assert ev.G[0, 0] == pytest.approx(1 - zeta / 0.2, rel=1e-12)
