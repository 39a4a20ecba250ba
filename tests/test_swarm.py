import numpy as np
import pytest
from scipy.optimize import differential_evolution

from lti.fitness import Weights, fitness, travel_violation
from lti.model import OUTPUTS
from lti.network import Strut
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.problem import DesignProblem, default_bounds
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize, pso
from lti.vehicle import HalfCar


def sphere(X):
    return np.sum((X - 0.3) ** 2, axis=1)


def rastrigin(X):
    return 10 * X.shape[1] + np.sum(X**2 - 10 * np.cos(2 * np.pi * X), axis=1)


def test_pso_sphere():
    r = pso(sphere, -5 * np.ones(5), 5 * np.ones(5), PSOOptions(30, 300), seed=1)
    np.testing.assert_allclose(r.x, 0.3, atol=1e-6)  # known minimum at 0.3
    assert r.f < 1e-10
    assert np.all(np.diff(r.history) <= 0) and r.history.size == 301


def test_pso_rastrigin_global_minimum():
    # the global minimum of Rastrigin is 0 at the origin; many local minima at integers
    r = pso(rastrigin, -5.12 * np.ones(2), 5.12 * np.ones(2), PSOOptions(40, 300), seed=4)
    assert r.f < 1e-8
    np.testing.assert_allclose(r.x, 0.0, atol=1e-5)


def test_pso_bit_for_bit_reproducible_and_seed_matters():
    a = optimize("S1", options=PSOOptions(20, 30), seed=7, progress=False).result
    b = optimize("S1", options=PSOOptions(20, 30), seed=7, progress=False).result
    c = optimize("S1", options=PSOOptions(20, 30), seed=8, progress=False).result
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.history, b.history)
    assert not np.array_equal(a.x, c.x)


def test_pso_ignores_infeasible_points():
    def f(X):
        out = sphere(X)
        out[X[:, 0] < 0.5] = np.nan  # half the box is infeasible
        return out

    r = pso(f, np.zeros(2), np.ones(2), PSOOptions(20, 100), seed=0)
    assert np.isfinite(r.f) and r.x[0] >= 0.5
    np.testing.assert_allclose(r.x, [0.5, 0.3], atol=1e-4)


def test_pso_option_and_bound_errors():
    with pytest.raises(ValueError, match="particles must be a positive integer, got 0"):
        PSOOptions(particles=0)
    with pytest.raises(ValueError, match="inertia must be a non-negative finite number"):
        PSOOptions(inertia=-1.0)
    with pytest.raises(ValueError, match="lo and hi must be 1-d arrays"):
        pso(sphere, [1.0], [0.0])
    with pytest.raises(ValueError, match="bounds given for 'z'"):
        default_bounds("k | c", {"z": (1, 2)})
    with pytest.raises(ValueError, match=r"bounds of 'k' must satisfy 0 < lo <= hi < inf"):
        default_bounds("k | c", {"k": (5, 1)})
    with pytest.raises(ValueError, match="prefix must be 'front.' or 'rear.'"):
        optimize("S1", bounds={"middle.k": (1, 2)}, options=PSOOptions(2, 1))


def test_default_bounds_are_the_papers():
    """Per kind (every spring 1-100 kN/m); the main-spring range 10-100 kN/m comes from the
    static-stiffness constraint, exact as a bound on the spring that carries the car."""
    lo, hi = default_bounds(LAYOUTS["S2"].network)  # k1, c, b, k2
    np.testing.assert_array_equal(lo, [1e3, 500, 50, 1e3])
    np.testing.assert_array_equal(hi, [100e3, 5000, 800, 100e3])
    lo, hi = default_bounds("k | c", {"c": (100, 200)})
    np.testing.assert_array_equal(lo, [1e3, 100])
    p = DesignProblem("S2")  # the paper's box: k1 (the static path) 10-100 kN/m
    np.testing.assert_array_equal(p.xl, [10e3, 500, 50, 1e3] * 2)
    np.testing.assert_array_equal(p.xu, [100e3, 5000, 800, 100e3] * 2)
    assert p.constraints == () and len(p.as_bounds) == 4


def test_bounds_override_per_axle_is_respected():
    out = optimize("S1", bounds={"rear.b": (50, 100), "c": (600, 700)},
                   options=PSOOptions(20, 40), progress=False)
    f, r = out.front, out.rear
    assert 50 <= r.as_dict()["b"] <= 100 and f.as_dict()["b"] > 100
    assert 600 <= f.as_dict()["c"] <= 700 and 600 <= r.as_dict()["c"] <= 700


def test_fitness_s0_is_one_and_weights():
    obj = DesignProblem(LAYOUTS["S0"].network)
    s0 = LAYOUTS["S0"]
    x = np.concatenate([s0.front.vector, s0.rear.vector])
    assert obj(x)[0] == pytest.approx(1.0, rel=1e-12)
    # hand-computed eq (24) for S1's Table 3 design; the denominators are S0's Table 3
    # design (k = 17000/22000 N/m, c = 2500/2000 N s/m) on the same road (NOTES 10)
    car, road = HalfCar(), Road.iso("A")
    r0 = rms(car, Suspension.of(Strut("k | c", dict(k=17000, c=2500)),
                                Strut("k | c", dict(k=22000, c=2000))), road, 10.0)
    base = np.array([r0[k] for k in OUTPUTS])
    r = rms(car, Suspension("S1"), road, 10.0)
    ratio = np.array([r[k] for k in OUTPUTS]) / base
    J = 0.4 * ratio[0] + 0.2 * ratio[1] + 0.1 * (ratio[2] + ratio[3]) + 0.1 * (ratio[4] + ratio[5])
    obj1 = DesignProblem(LAYOUTS["S1"].network)
    x1 = np.concatenate([LAYOUTS["S1"].front.vector, LAYOUTS["S1"].rear.vector])
    assert obj1(x1)[0] == pytest.approx(J, rel=1e-12)
    with pytest.raises(ValueError, match="w2 must be a non-negative finite number"):
        Weights(w2=-1)
    with pytest.raises(ValueError, match="must not all be zero"):
        Weights(0, 0, 0, 0)
    with pytest.raises(ValueError, match="travel must be one of penalty, off, got 'x'"):
        fitness(np.ones(6), np.ones(6), travel="x")


def test_travel_penalty_and_unstable():
    base = np.array([0.2, 0.1, 2e-3, 4e-3, 100.0, 200.0])
    ratios = np.array([[1, 1, 1.2, 0.9, 1, 1], [1, 1, 1, 1, 1, 1], [0.5, 1.5, 1.1, 1.3, 2, 1]])
    r = np.vstack([ratios * base, [np.inf] * 6])
    # only the excess over S0's travel counts: max(0, 1.2 - 1) + max(0, 0.9 - 1) = 0.2
    np.testing.assert_allclose(travel_violation(r, base), [0.2, 0.0, 0.4, np.inf])
    # eq (24) by hand, w = 0.4, 0.2, 0.1 (both travels), 0.1 (both tyre loads):
    # row 0: 0.4 + 0.2 + 0.1 (1.2 + 0.9) + 0.1 (1 + 1) = 1.01; row 1: 1;
    # row 2: 0.2 + 0.3 + 0.1 (2.4) + 0.1 (3) = 1.04
    np.testing.assert_allclose(fitness(r, base)[:3], [1.01, 1.0, 1.04], rtol=1e-12)
    # the penalty adds 10 x the excess (README, NOTES 11): 1.01 + 10 * 0.2, 1.04 + 10 * 0.4
    J = fitness(r, base, travel="penalty")
    np.testing.assert_allclose(J[:3], [3.01, 1.0, 5.04], rtol=1e-12)
    assert np.isinf(J[3]) and np.isinf(fitness(r, base)[3])  # unstable: J = inf
    # w1 alone: J = A/A0 = 0.5 (the weights are used as given, not renormalised)
    assert fitness(r[2], base, Weights(1, 0, 0, 0))[0] == pytest.approx(0.5)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["S1", "S3b"])
def test_differential_evolution_reaches_the_same_J(name):
    out = optimize(name, options=PSOOptions(40, 200), seed=2024, restarts=1, max_restarts=1,
                   progress=False)
    obj, res = out.problem, out.result
    bounds = list(zip(obj.xl, obj.xu))
    de = differential_evolution(lambda X: obj(X.T), bounds, seed=1, vectorized=True,
                                updating="deferred", tol=1e-10, maxiter=600, polish=False)
    assert res.f == pytest.approx(de.fun, rel=5e-3)


@pytest.mark.parametrize("name", ["S1", "S2", "S3", "S3b"])
def test_optimum_beats_papers_table_3(name):
    lay = LAYOUTS[name]
    out = optimize(name, options=PSOOptions(40, 200), seed=2024, restarts=1, max_restarts=1,
                   progress=False)
    obj, res = out.problem, out.result
    paper_x = np.concatenate([lay.front.vector, lay.rear.vector])  # Table 3 inputs
    assert res.f <= obj(paper_x)[0]


def test_progress_bar_when_asked(capsys):
    r = pso(sphere, -np.ones(2), np.ones(2), PSOOptions(5, 7), seed=0, progress=True)
    err = capsys.readouterr().err
    assert "PSO" in err and r.history.size == 8
    pso(sphere, -np.ones(2), np.ones(2), PSOOptions(5, 7), seed=0)  # not a TTY: silent
    assert capsys.readouterr().err == ""


# -- constraints: Deb's feasibility rules on CEC 2006 test problems --------------------------


def g06(X):
    """CEC 2006 g06 (Liang et al. 2006, "Problem definitions and evaluation criteria for the
    CEC 2006 special session on constrained real-parameter optimization"): minimise
    (x1 - 10)^3 + (x2 - 20)^3 subject to -(x1-5)^2 - (x2-5)^2 + 100 <= 0 and
    (x1-6)^2 + (x2-5)^2 - 82.81 <= 0, 13 <= x1 <= 100, 0 <= x2 <= 100.
    Known optimum f* = -6961.81387558015 at x* = (14.09500000000000064, 0.8429607892154795668).
    """
    x1, x2 = X[:, 0], X[:, 1]
    f = (x1 - 10) ** 3 + (x2 - 20) ** 3
    g1 = -((x1 - 5) ** 2) - (x2 - 5) ** 2 + 100
    g2 = (x1 - 6) ** 2 + (x2 - 5) ** 2 - 82.81
    return f, np.maximum(g1, 0) + np.maximum(g2, 0)


def g08(X):
    """CEC 2006 g08 (same reference): minimise -sin^3(2 pi x1) sin(2 pi x2) / (x1^3 (x1 + x2))
    subject to x1^2 - x2 + 1 <= 0 and 1 - x1 + (x2 - 4)^2 <= 0, 0 <= x1, x2 <= 10.
    Known optimum f* = -0.0958250414180359 at x* = (1.227971353, 4.245373366)."""
    x1, x2 = X[:, 0], X[:, 1]
    f = -np.sin(2 * np.pi * x1) ** 3 * np.sin(2 * np.pi * x2) / (x1 ** 3 * (x1 + x2))
    g1 = x1 ** 2 - x2 + 1
    g2 = 1 - x1 + (x2 - 4) ** 2
    return f, np.maximum(g1, 0) + np.maximum(g2, 0)


def test_constrained_pso_reaches_cec2006_g06():
    r = pso(g06, [13.0, 0.0], [100.0, 100.0], PSOOptions(60, 400), seed=3)
    assert r.violation <= 1e-9  # feasible
    assert r.f == pytest.approx(-6961.81387558015, rel=2e-3)


def test_constrained_pso_reaches_cec2006_g08():
    r = pso(g08, [1e-3, 1e-3], [10.0, 10.0], PSOOptions(40, 200), seed=1)
    assert r.violation == 0.0
    assert r.f == pytest.approx(-0.0958250414180359, rel=1e-6)
    np.testing.assert_allclose(r.x, [1.227971353, 4.245373366], rtol=1e-4)


def test_deb_rules_without_violations_are_the_plain_pso():
    """A zero violation everywhere gives exactly the unconstrained run (bit for bit)."""
    plain = pso(sphere, -np.ones(3), np.ones(3), PSOOptions(8, 30), seed=5)
    with_v = pso(lambda X: (sphere(X), np.zeros(len(X))), -np.ones(3), np.ones(3),
                 PSOOptions(8, 30), seed=5)
    assert np.array_equal(plain.history, with_v.history) and np.array_equal(plain.x, with_v.x)


def test_an_infeasible_request_is_refused_with_the_closest_value():
    from lti.problem import Constraint, Infeasible

    with pytest.raises(Infeasible, match=r"no design meets travel_front <= 1e-05 m: the "
                                         r"closest reached [0-9.e-]+ m"):
        optimize("S1", options=PSOOptions(6, 3), progress=False,
                 constraints=[Constraint("travel_front", "<=", 1e-5)])


# -- runs that confirm themselves, progress callbacks, interrupts (issue 23, items 5, 11) ----


def test_run_plan_is_the_catalogues_rule():
    from lti.swarm import CONFIRM_RUNS, MORE_RUNS, run_plan

    assert run_plan() == (CONFIRM_RUNS, MORE_RUNS * CONFIRM_RUNS) == (2, 4)
    assert run_plan(3) == (3, 6)  # catalogue --restarts 3: up to twice as many
    with pytest.raises(ValueError, match="restarts must be a positive integer"):
        run_plan(0)


def test_tune_reports_its_estimate_and_every_run():
    """on_estimate gets the measured estimate of the runs asked for; on_run every finished
    run, whose J is the one in ``restarts``; the library never refuses (no force)."""
    from lti.swarm import tune

    seen, runs = [], []
    problem = DesignProblem("S1")
    r = tune(problem, options=PSOOptions(8, 10), seed=3, progress=False, restarts=2,
             max_restarts=4, on_estimate=seen.append,
             on_run=lambda done, res: runs.append((done, res.f)))
    assert len(seen) == 1 and seen[0].value > 0 and "per design" in seen[0].basis
    assert [d for d, _ in runs] == list(range(1, len(r.restarts) + 1))
    assert tuple(j for _, j in runs) == r.restarts
    import inspect

    from lti.swarm import optimize as verb
    assert "force" not in inspect.signature(tune).parameters
    assert "force" not in inspect.signature(verb).parameters
    huge = tune(problem, options=PSOOptions(4, 2), progress=False, on_estimate=seen.append)
    assert np.isfinite(huge.J)  # without on_estimate nothing is measured, nothing refused


class _Interrupting:
    """``problem.evaluate`` that raises KeyboardInterrupt at its ``at``-th call."""

    def __init__(self, problem, at):
        self.problem, self.at, self.calls = problem, at, 0

    def __call__(self, X):
        self.calls += 1
        if self.calls == self.at:
            raise KeyboardInterrupt
        return self.problem.evaluate(X)


def test_pso_keeps_its_best_on_an_interrupt():
    from lti.swarm import PSOInterrupted

    calls = [0]

    def f(X):
        calls[0] += 1
        if calls[0] == 11:  # the 10th iteration
            raise KeyboardInterrupt
        return sphere(X)

    with pytest.raises(PSOInterrupted) as e:
        pso(f, -np.ones(2), np.ones(2), PSOOptions(6, 50), seed=0)
    part = e.value.result
    full = pso(sphere, -np.ones(2), np.ones(2), PSOOptions(6, 9), seed=0)  # 10 evaluations
    assert part.evaluations == 60 and np.array_equal(part.history, full.history)
    assert np.array_equal(part.x, full.x) and part.f == full.f
    with pytest.raises(PSOInterrupted) as e:  # before the first evaluation: nothing kept
        pso(lambda X: (_ for _ in ()).throw(KeyboardInterrupt), -np.ones(2), np.ones(2))
    assert e.value.result is None and isinstance(e.value, KeyboardInterrupt)


def test_tune_keeps_the_best_feasible_design_on_an_interrupt():
    """Interrupted in its second run: the best of run 1 and of run 2 so far, re-evaluated
    (its J is problem.evaluate's for that design), feasible, never confirmed."""
    from lti.problem import Constraint
    from lti.swarm import TuningInterrupted, tune

    problem = DesignProblem("S1", constraints=[Constraint("sag_front", "<=", 0.2)])
    ev = _Interrupting(problem, 11 + 5)  # run 1: 11 evaluations of the swarm
    with pytest.raises(TuningInterrupted) as e:
        tune(problem, options=PSOOptions(8, 10), seed=0, progress=False, restarts=2,
             evaluate=ev)
    best = e.value.best
    assert e.value.finished == 1 and str(e.value) == ("interrupted in run 2 of at most 2 "
                                                      "(1 finished)")
    assert best.confirmed is False and len(best.restarts) == 1
    assert best.J <= best.restarts[0] * (1 + 1e-12)  # re-evaluated: to the last bits
    check = problem.evaluate(best.result.x[None])
    assert check.J[0] == best.J and check.violation[0] == 0.0
    assert HalfCar().strut_loads[0] / best.front.as_dict()["k"] <= 0.2 * (1 + 1e-12)
    with pytest.raises(TuningInterrupted) as e:  # in the first swarm: no design yet
        tune(problem, options=PSOOptions(8, 10), progress=False,
             evaluate=_Interrupting(problem, 1))
    assert e.value.best is None and e.value.finished == 0


def test_the_result_prints_in_a_few_lines():
    # issue 24: print(result) dumped the problem, a 200-value history and parse trees; now
    # str is optimize's text, repr its first lines, to_dict the JSON
    r = optimize("S1", options=PSOOptions(particles=8, iterations=5), progress=False)
    text = repr(r)
    assert text.count("\n") < 20 and len(text) <= 1500
    assert text.startswith("<OptimizedLayout>\nlayout S1  network k | (b - c)")
    assert f"J (normalised so S0 = 1): {r.J:.4f}" in str(r) and "history" not in text
    assert isinstance(r.J, float) and r.suspension.single
    assert r.to_dict()["front"] == r.front.as_dict() == r.suspension.front.as_dict()


def test_optimize_takes_a_scenario_an_objective_and_a_start():
    """The verb's nouns: the scenario, the objective (with the travel penalty) and a start
    suspension give the problem tune sees, the same J."""
    from lti.fitness import Objective
    from lti.swarm import tune

    scen = Scenario(road="B", speed=20.0)
    obj = Objective("eq24", travel="penalty")
    r = optimize("S1", scen, objective=obj, options=PSOOptions(6, 4), seed=3,
                 start=Suspension("S1"), progress=False)
    t = tune(DesignProblem("S1", scen, objective=obj), options=PSOOptions(6, 4), seed=3,
             start=Suspension("S1"), restarts=2, max_restarts=4, progress=False)
    assert r.J == t.J and r.restarts == t.restarts and r.plan == (2, 4)
    assert r.problem.scenario is scen and r.problem.travel == "penalty"
    assert r.J <= r.problem.evaluate(Suspension("S1")).J[0]  # the start is a particle
    with pytest.raises(ValueError, match="restarts must be a positive integer"):
        optimize("S1", restarts=0, options=PSOOptions(2, 1))
