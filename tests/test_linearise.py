"""Tests of the Gaussian-closure linearisation of the fluid inerter (nonlinear/linearise.py).

Reference values and where they come from:

* exact linear RMS: :func:`lti.norm.rms` on the port admittance of a network with the
  damper written out as an explicit element (a second realisation: port admittance, not
  the node model that the linearisation uses);
* RMS device velocity: numerical integration of ``w^2 S_travel(w)`` from
  :func:`lti.spectrum.output_psd` (frequency domain, port admittance);
* closure gains: numerical quadrature (scipy.integrate.quad) of ``E[v F(v)] / E[v^2]``
  over the Gaussian density;
* nonlinear RMS: the ETD2RK time simulator (:mod:`nonlinear.simulator`), validated in
  ``tests/test_simulator.py``, on the validation cases of
  :data:`nonlinear.validation.VALIDATION_CASES` (28 cases in which the ideal inerter is
  10-40 % away from the simulated RMS) and the friction-dominated
  :data:`~nonlinear.validation.STRESS_CASES`, linearised with the simulator's own
  friction law (``veps``).  Besides the plain comparison (linearised against simulated +-
  its 95 % interval), every nonlinear case is simulated together with the *linearised*
  model (``c2 = c_eq``, ``c1 = f0 = 0``) on the same road (common random numbers); the
  ratio of the two sample RMS estimates the closure error with a far smaller interval,
  because the sampling error of the road mostly cancels.  For the parallel inerter
  ``k | c | b`` only travel and tyre load are compared: the simulator's body and pitch
  accelerations leave out the direct feed of the nonlinear force.

Measured closure errors (1200 s, paired ratio; ``reports/linearisation.md``): at most
about 1.5 % (+- 1.2 %) over the 28 validation cases, 2-12 % for the friction-dominated
stress cases (the parallel inerter's travel with f0 = 100 N on A10 is 11.8 % too low).
The Gaussian closure underestimates the RMS in every clear case.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate
from scipy.stats import t as student

from lti.fitness import baseline_rms, fitness
from lti.model import OUTPUTS
from lti.network import Network, Strut
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.spectrum import output_psd
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidParams, fluid_for
from nonlinear.linearise import (
    FluidFromB,
    equivalent_damping,
    equivalent_network,
    equivalent_suspension,
    friction_damping,
    linearise,
    linearise_batch,
)
from nonlinear.simulator import DEFAULT_VEPS, Case, simulate
from nonlinear.validation import STRESS_CASES, VALIDATION_CASES

V = HalfCar()
PAR = Strut("k | c | b", dict(k=20000, c=600, b=300))  # parallel inerter, light damping
LOOSE = Strut("k1 | (b - (k2 | c))", dict(k1=15000, b=300, k2=20000, c=300))  # S3b, loose b
S1, S3B = LAYOUTS["S1"], LAYOUTS["S3b"]
A10, C20 = (Road.iso("A"), 10.0), (Road.iso("C"), 20.0)


def _vec(d) -> np.ndarray:
    return np.array([d[k] for k in OUTPUTS])


def _with_dampers(strut: Strut, c: dict) -> Strut:
    """``strut`` with a damper ``c[name]`` written in parallel with each inerter."""
    expr = strut.network.expression
    for n in strut.network.inerters:
        expr = expr.replace(n, f"({n} | cp{n})")
    return Strut(Network(expr), {**strut.as_dict(), **{f"cp{n}": c[n] for n in c}})


def _explicit_rms(front, rear, devices, c_eq, road, speed, independent=False) -> np.ndarray:
    cf = {n: float(c) for (ax, n), c in zip(devices, c_eq) if ax == "front"}
    cr = {n: float(c) for (ax, n), c in zip(devices, c_eq) if ax == "rear"}
    return _vec(rms(V, Suspension.of(_with_dampers(front, cf), _with_dampers(rear, cr)), road,
                    speed,
                    independent=independent))


# -- linear limit ------------------------------------------------------------------------------


@pytest.mark.parametrize("lay", ["S1", "S3b", "PAR"])
def test_linear_limit_is_the_exact_rms_with_an_explicit_damper(lay):
    front, rear = (PAR, PAR) if lay == "PAR" else (LAYOUTS[lay].front, LAYOUTS[lay].rear)
    road, speed = A10
    fluid = {("front", "b"): FluidParams(c2=750.0), ("rear", "b"): FluidParams(c2=320.0)}
    lin = linearise(V, Suspension.of(front, rear), fluid, road, speed)
    # e.g. S1: 'k | ((b | cpb) - c)' by the port admittance
    exact = _vec(rms(V, Suspension.of(_with_dampers(front, {"b": 750.0}),
                                      _with_dampers(rear, {"b": 320.0})),
                     road, speed))
    np.testing.assert_allclose(lin.rms, exact, rtol=1e-9)
    np.testing.assert_allclose(lin.c_eq, [750.0, 320.0])
    assert lin.iterations == 0 and lin.converged and not any(lin.friction_dominated)


def test_ideal_inerter_limit_is_the_exact_rms():
    road, speed = C20
    lin = linearise(V, "S1", None, road, speed)
    np.testing.assert_allclose(lin.rms, _vec(rms(V, Suspension("S1"), road, speed)), rtol=1e-9)


# -- closure gains ---------------------------------------------------------------------------


def _gaussian_gain(force, sigma: float) -> float:
    """E[v F(v)] / E[v^2] for v ~ N(0, sigma^2), by quadrature over u = v / sigma (F odd:
    twice the half line; the density is below 1e-300 beyond u = 40)."""
    pdf = lambda u: math.exp(-0.5 * u * u) / math.sqrt(2 * math.pi)  # noqa: E731
    num = 2 * integrate.quad(lambda u: u * sigma * force(u * sigma) * pdf(u), 0.0, 40.0,
                             epsabs=0.0, epsrel=1e-11, limit=200)[0]
    return num / sigma**2


@pytest.mark.parametrize("sigma", [1e-3, 0.05, 0.7])
def test_closure_gains_match_gaussian_quadrature(sigma):
    c1, f0 = 2300.0, 45.0
    quad_c1 = _gaussian_gain(lambda v: c1 * v * abs(v), sigma)
    quad_f0 = _gaussian_gain(lambda v: f0 * math.copysign(1.0, v), sigma)
    assert equivalent_damping(c1, 0.0, 0.0, sigma) == pytest.approx(quad_c1, rel=1e-9)
    assert equivalent_damping(0.0, 0.0, f0, sigma) == pytest.approx(quad_f0, rel=1e-9)
    assert equivalent_damping(c1, 10.0, f0, sigma) == pytest.approx(10.0 + quad_c1 + quad_f0,
                                                                   rel=1e-9)


def test_closure_is_the_least_squares_damper_monte_carlo():
    """Monte Carlo: the c minimising sum (F(v) - c v)^2 over Gaussian samples."""
    rng = np.random.default_rng(7)
    sigma, c1, f0 = 0.12, 1500.0, 60.0
    v = sigma * rng.standard_normal(1_000_000)
    F = c1 * v * np.abs(v) + f0 * np.sign(v)
    c_ls = np.linalg.lstsq(v[:, None], F, rcond=None)[0][0]
    # sampling error of the fit: a few 1e-3 relative for 1e6 samples
    assert equivalent_damping(c1, 0.0, f0, sigma) == pytest.approx(c_ls, rel=5e-3)


def test_fixed_point_matches_the_frequency_domain():
    """sigma_v of the parallel inerter is the strut velocity: int w^2 S_travel dw."""
    road, speed = C20
    fp = FluidParams(c1=800.0, c2=50.0, f0=40.0)
    # independent wheel inputs: a smooth spectrum that a plain quadrature integrates well
    lin = linearise(V, Suspension.of(PAR, PAR), fp, road, speed, independent=True)
    front = _with_dampers(PAR, {"b": float(lin.c_eq[0])})
    rear = _with_dampers(PAR, {"b": float(lin.c_eq[1])})
    w = np.geomspace(1e-4, 1e5, 20_001)
    # travel
    S = output_psd(V, Suspension.of(front, rear), road, speed, w, independent=True)[:, 2:4]
    sigma = np.sqrt(2 * integrate.simpson(w[:, None] ** 2 * S, x=w, axis=0))
    np.testing.assert_allclose(lin.sigma_v, sigma, rtol=1e-6)
    # ... and c_eq is the Gaussian-closure damper of that sigma_v
    ceq = fp.c2 + math.sqrt(8 / math.pi) * fp.c1 * sigma + math.sqrt(2 / math.pi) * fp.f0 / sigma
    np.testing.assert_allclose(lin.c_eq, ceq, rtol=1e-6)
    exact = _explicit_rms(PAR, PAR, lin.devices, lin.c_eq, road, speed, independent=True)
    np.testing.assert_allclose(lin.rms, exact, rtol=1e-9)


# -- regularised friction, the equivalent network, the stuck range -------------------------------


@pytest.mark.parametrize("ratio", [1e-4, 0.05, 0.2, 1.0, 1.7, 10.0, 300.0])
def test_regularised_friction_closure_matches_quadrature(ratio):
    veps = 1e-3
    sigma = ratio * veps
    quad = _gaussian_gain(lambda v: 45.0 * math.tanh(v / veps), sigma)
    assert friction_damping(45.0, sigma, veps) == pytest.approx(quad, rel=1e-9)
    # the limits: the slope f0/veps when stuck, the ideal sgn when sliding fast
    assert friction_damping(45.0, 1e-9, veps) == pytest.approx(45.0 / veps, rel=1e-6)
    assert friction_damping(45.0, 1.0, veps) == pytest.approx(
        friction_damping(45.0, 1.0, None), rel=1e-5)


def test_regularised_friction_has_no_lock_up():
    """S1 with 300 N seals locks under the ideal sgn; with the simulator's law the seal is a
    damper f0/veps at most, and the fixed point exists (flagged: f0 is far above the force
    the device carries, 0.26 mm/s is not yet the stuck range)."""
    road, speed = A10
    with pytest.raises(ValueError, match="locks device"):
        linearise(V, "S1", FluidParams(f0=300.0), road, speed)
    lin = linearise(V, "S1", FluidParams(f0=300.0), road, speed,
                    veps=DEFAULT_VEPS)
    assert np.all(lin.c_eq <= 300.0 / DEFAULT_VEPS * (1 + 1e-12))
    assert all(lin.friction_dominated) and np.all(lin.force_ratio > 10)
    exact = _explicit_rms(S1.front, S1.rear, lin.devices, lin.c_eq, road, speed)
    np.testing.assert_allclose(lin.rms, exact, rtol=1e-9)


def test_stuck_devices_are_not_flagged():
    """The paper's S2 with Table 4 devices: c2 alone holds the inerters to um/s."""
    s2 = LAYOUTS["S2"]
    lin = linearise(V, "S2", fluid_for("S2", "table4"), *A10, veps=DEFAULT_VEPS)
    assert np.all(lin.sigma_v < 1e-5) and np.all(lin.force_ratio > 1)
    assert not any(lin.friction_dominated)
    sgn = linearise_batch(V, s2.network, s2.front.vector, s2.rear.vector,
                          fluid_for(Suspension.of(s2.front, s2.rear), "table4"), *A10)
    assert sgn.status == ("locked",)  # the ideal sgn has no fixed point here


def test_equivalent_network_and_struts():
    net, added = equivalent_network("k1 | (b1 - c) | b2")
    assert net.expression == "k1 | ((b1 | c_eq_b1) - c) | (b2 | c_eq_b2)" or \
        set(net.names) == {"k1", "b1", "c_eq_b1", "c", "b2", "c_eq_b2"}
    assert added == ("c_eq_b1", "c_eq_b2")
    net2, added2 = equivalent_network("k | c_eq_b | b")  # a name that is taken
    assert added2 == ("c_eq_b_",) and "c_eq_b_" in net2.names
    with pytest.raises(ValueError, match="not an inerter"):
        equivalent_network("k | b", ["k"])
    road, speed = C20
    lin = linearise(V, Suspension("S3b"), {("front", "b"): FluidParams(c1=2000.0)}, road,
                    speed)
    eq = equivalent_suspension(Suspension("S3b"), lin.devices, lin.c_eq)
    assert "c_eq_b" in eq.front_network.names and eq.rear_network == S3B.rear.network  # rear
    assert eq.single  # is ideal
    np.testing.assert_allclose(_vec(rms(V, eq, road, speed)), lin.rms, rtol=1e-9)


def test_fluid_from_b_overrides():
    b = np.array([100.0, 800.0])
    c1, c2, f0 = FluidFromB("geometry", 12.0, c1=500.0)("front", "b", b)
    np.testing.assert_allclose(c1, 500.0)
    np.testing.assert_allclose(c2, FluidFromB("geometry")("front", "b", b)[1])
    np.testing.assert_allclose(f0, 12.0)
    c1, c2, _ = FluidFromB("table4", c2=7.0)("rear", "b", b)
    np.testing.assert_allclose(c2, 7.0)
    with pytest.raises(ValueError, match="c1"):
        FluidFromB(c1=-1.0)


def test_batch_with_regularised_friction_equals_single_design():
    P, R = _swarm(4, 5)
    spec = FluidFromB("geometry", f0=30.0)
    batch = linearise_batch(V, S1.network, P, R, spec, *A10, veps=DEFAULT_VEPS, tol=1e-11)
    for i in range(4):
        f = Strut(S1.network, dict(zip(S1.network.names, P[i])))
        r = Strut(S1.network, dict(zip(S1.network.names, R[i])))
        one = linearise(V, Suspension.of(f, r), spec, *A10, veps=DEFAULT_VEPS, tol=1e-11)
        np.testing.assert_allclose(batch.rms[i], one.rms, rtol=1e-9)
        np.testing.assert_allclose(batch.c_eq[i], one.c_eq, rtol=1e-9)
    with pytest.raises(ValueError, match="veps"):
        linearise(V, "S1", None, *A10, veps=0.0)


# -- against the simulator -------------------------------------------------------------------


def _dt(speed: float) -> float:
    tau = V.wheelbase / speed
    return tau / math.ceil(tau / 2e-3)


def _paired(bm_nl: np.ndarray, bm_lin: np.ndarray):
    """Ratio of the sample RMS (nonlinear / linearised model) and its 95 % half-width.

    Ratio estimator on the batch mean squares (the simulator's ``batch_ms``, common random
    numbers): ``R = mean(nl) / mean(lin)``, ``se(R) = std(nl - R lin) / sqrt(B) / mean(lin)``.
    Written here independently of :func:`nonlinear.validation.paired_ratio`.
    """
    B = bm_nl.shape[0]
    R = bm_nl.mean(axis=0) / bm_lin.mean(axis=0)
    se = (bm_nl - R * bm_lin).std(axis=0, ddof=1) / math.sqrt(B) / bm_lin.mean(axis=0)
    return np.sqrt(R), student.ppf(0.975, B - 1) * se / (2 * R)


def _against_simulator(cases, duration, seeds):
    """Linearise each :class:`~nonlinear.validation.ValidationCase` (the simulator's
    friction law) and simulate it with its linearised counterpart, one batch per speed;
    returns rows (case, lin, sim, ci95, closure error, its ci)."""
    rows = {}
    for speed in sorted({c.speed for c in cases}):
        group = [c for c in cases if c.speed == speed]
        lins = [linearise(V, c.suspension, c.fluid, c.road, speed, veps=DEFAULT_VEPS)
                for c in group]
        sim_cases = []
        for c, lin in zip(group, lins):
            twin = {d: FluidParams(c2=float(ce)) for d, ce in zip(lin.devices, lin.c_eq)}
            where = c.scenario(V)
            sim_cases += [Case(where, c.suspension, c.fluid, label=c.label),
                          Case(where, c.suspension, twin, label=c.label + " (linearised)")]
        res = simulate(sim_cases, duration, dt=_dt(speed), seeds=seeds)
        for k, (c, lin) in enumerate(zip(group, lins)):
            rho, ci_rho = _paired(res.batch_ms[2 * k], res.batch_ms[2 * k + 1])
            # closure error lin/true - 1 = 1/rho - 1 (the counterpart's exact RMS is lin.rms)
            rows[id(c)] = (c, lin, res.rms[2 * k], res.ci95[2 * k], 1 / rho - 1, ci_rho)
    return [rows[id(c)] for c in cases]


def _print(rows):
    for c, lin, sim, ci, err, ci_err in rows:
        for j in c.outputs:
            print(f"{c.where} {c.label:34s} {OUTPUTS[j]:15s} lin {lin.rms[j]:.5g} sim "
                  f"{sim[j]:.5g} +- {ci[j]:.2g} ({(lin.rms[j] / sim[j] - 1):+.2%}); paired "
                  f"closure error {err[j]:+.2%} +- {ci_err[j]:.2%}  "
                  f"flag {lin.friction_dominated} ratio {np.round(lin.force_ratio, 3)}")


#: Closure error allowed for devices not flagged friction-dominated: the slow run (1500 s x
#: 2 seeds) measures at most about 1.5 % +- 1 % over the 28 validation cases.
CLOSURE_TOL = 0.02
#: ... and for flagged ones (measured up to 11.8 % +- 1.1 %: the parallel inerter, f0 =
#: 100 N, A10 travel).
CLOSURE_TOL_FRICTION = 0.15


def _check(rows, z_direct=2.0, z_paired=2.0):
    for c, lin, sim, ci, err, ci_err in rows:
        tol = CLOSURE_TOL_FRICTION if any(lin.friction_dominated) else CLOSURE_TOL
        j = list(c.outputs)
        # plain comparison: simulated +- z ci95, plus the closure error
        assert np.all(np.abs(lin.rms - sim)[j] <= (z_direct * ci + tol * lin.rms)[j]), (
            c.label, c.where, lin.rms, sim, ci)
        # paired: the closure error itself
        assert np.all(np.abs(err[j]) <= z_paired * ci_err[j] + tol), (c.label, err, ci_err)


def _gap(c, sim) -> float:
    """Largest |ideal / simulated - 1| over the compared body, pitch and travel."""
    ideal = _vec(rms(V, c.suspension, c.road, c.speed))
    j = [k for k in c.outputs if k < 4]
    return float(np.max(np.abs(ideal / sim - 1)[j]))


#: A representative subset (one per family, spread over the four roads); the others run in
#: the slow test, and four more in tests/test_device_design.py.
FAST = [c for c in VALIDATION_CASES
        if (c.family, c.where) in {("parallel, c1", "A10"), ("parallel, mixed", "C20"),
                                   ("loose S3b, c1", "C10"), ("loose S3b, f0", "A20")}]


@pytest.mark.slow
def test_agrees_with_simulator():
    rows = _against_simulator(FAST, duration=200.0, seeds=(3,))
    _print(rows)
    # the check has teeth: the ideal inerter is 10-40 % away from the simulated RMS of body
    # acceleration or travel in every case
    for c, _, sim, *_ in rows:
        assert 0.1 < _gap(c, sim) < 0.4, c.label
    _check(rows)


@pytest.mark.slow
def test_agrees_with_simulator_long():
    rows = _against_simulator(VALIDATION_CASES + STRESS_CASES, duration=1500.0, seeds=(0, 1))
    _print(rows)
    _check(rows)
    assert len(VALIDATION_CASES) >= 24
    for c, _, sim, *_ in rows[: len(VALIDATION_CASES)]:
        assert 0.1 < _gap(c, sim) < 0.4, (c.label, c.where)
    # the flag is honest: every case whose closure error is clearly beyond CLOSURE_TOL is
    # flagged friction-dominated, and the validation cases are not
    for c, lin, _, _, err, ci_err in rows:
        j = list(c.outputs)
        if np.any(np.abs(err[j]) - 2 * ci_err[j] > CLOSURE_TOL):
            assert any(lin.friction_dominated), (c.label, c.where)
    assert not any(any(r[1].friction_dominated) for r in rows[: len(VALIDATION_CASES)])


# -- batch, convergence, friction flag -------------------------------------------------------


def _swarm(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    lo, hi = np.array([10000.0, 50.0, 500.0]), np.array([50000.0, 800.0, 5000.0])  # k, b, c
    return lo + (hi - lo) * rng.random((n, 3)), lo + (hi - lo) * rng.random((n, 3))


def test_batch_equals_single_design():
    road, speed = A10
    P, R = _swarm(5, 1)
    P[2, 1] = 790.0  # a heavy front inerter with huge friction: locks (see below)
    spec = FluidFromB("table4", f0=30.0)

    def with_lock(axle, name, b):
        c1, c2, f0 = spec(axle, name, b)
        return c1 * 1e-3, c2 * 1e-3, np.where(b == 790.0, 3000.0, f0)

    batch = linearise_batch(V, S1.network, P, R, with_lock, road, speed, tol=1e-11)
    for i in range(5):
        front = Strut(S1.network, dict(zip(S1.network.names, P[i])))
        rear = Strut(S1.network, dict(zip(S1.network.names, R[i])))
        fluid = {k: FluidParams(p.c1 * 1e-3, p.c2 * 1e-3, 3000.0 if i == 2 and k[0] == "front"
                                else p.f0)
                 for k, p in fluid_for(Suspension.of(front, rear), "table4", 30.0).items()}
        if i == 2:
            assert batch.status[i] == "locked" and not batch.converged[i]
            assert np.all(np.isinf(batch.rms[i])) and np.all(np.isnan(batch.c_eq[i]))
            with pytest.raises(ValueError, match="locks device front b"):
                linearise(V, Suspension.of(front, rear), fluid, road, speed, tol=1e-11)
            continue
        one = linearise(V, Suspension.of(front, rear), fluid, road, speed, tol=1e-11)
        assert batch.status[i] == "converged"
        np.testing.assert_allclose(batch.rms[i], one.rms, rtol=1e-9)
        np.testing.assert_allclose(batch.c_eq[i], one.c_eq, rtol=1e-9)
        np.testing.assert_allclose(batch.sigma_v[i], one.sigma_v, rtol=1e-9)
        assert tuple(batch.friction_dominated[i]) == one.friction_dominated
    J = batch.fitness(baseline_rms(V, road, speed))
    assert np.isinf(J[2]) and np.all(np.isfinite(np.delete(J, 2)))
    np.testing.assert_allclose(np.delete(J, 2), fitness(np.delete(batch.rms, 2, axis=0),
                                                        baseline_rms(V, road, speed)))


def test_fluid_from_b_matches_fluid_for():
    P, R = _swarm(3, 2)
    for mode in ("geometry", "table4"):
        spec = FluidFromB(mode, f0=25.0)
        for i in range(3):
            front = Strut(S1.network, dict(zip(S1.network.names, P[i])))
            ref = fluid_for(Suspension.of(front, front), mode, 25.0)[("front", "b")]
            got = spec("front", "b", P[:, 1])
            assert [g[i] for g in got] == pytest.approx([ref.c1, ref.c2, ref.f0], rel=1e-12)


def test_non_convergence_is_reported():
    road, speed = C20
    fp = FluidParams(c1=3000.0, f0=30.0)
    with pytest.raises(ValueError, match="max_iter=2"):
        linearise(V, Suspension.of(PAR, PAR), fp, road, speed, max_iter=2)
    P = np.tile(PAR.vector, (3, 1))
    batch = linearise_batch(V, PAR.network, P, P, fp, road, speed, max_iter=2)
    assert batch.status == ("max_iter",) * 3 and not np.any(batch.converged)
    assert np.all(np.isinf(batch.rms)) and np.all(np.isnan(batch.sigma_v))
    assert np.all(np.isinf(batch.fitness(baseline_rms(V, road, speed))))
    # a strongly under-relaxed fixed iteration does not get there in 5 steps either
    with pytest.raises(ValueError, match="did not converge"):
        linearise(V, Suspension.of(PAR, PAR), fp, road, speed, max_iter=5, relax=0.05)
    # friction beyond what the struts can drive through S1's series inerter: lock-up
    with pytest.raises(ValueError, match="locks device"):
        linearise(V, "S1", FluidParams(f0=300.0), *A10)


def test_fixed_relaxation_reaches_the_same_fixed_point():
    road, speed = C20
    fp = FluidParams(c1=3000.0, f0=10.0)
    a = linearise(V, Suspension.of(LOOSE, LOOSE), fp, road, speed, tol=1e-11)
    b = linearise(V, Suspension.of(LOOSE, LOOSE), fp, road, speed, tol=1e-11, relax=0.5,
                  max_iter=200)
    np.testing.assert_allclose(a.rms, b.rms, rtol=1e-9)
    assert a.iterations < b.iterations


def test_friction_dominated_is_flagged():
    road, speed = A10
    big = linearise(V, Suspension.of(PAR, PAR), FluidParams(f0=300.0), road, speed)
    assert big.friction_dominated == (True, True)
    assert len(big.warnings) == 2 and "friction-dominated" in big.warnings[0]
    assert np.all(big.force_ratio > 1) and np.all(big.friction_share > 0.99)
    small = linearise(V, Suspension.of(PAR, PAR), FluidParams(c1=1000.0, f0=3.0), road, speed)
    assert small.friction_dominated == (False, False) and small.warnings == ()


# -- input validation ------------------------------------------------------------------------


def test_bad_input():
    road, speed = A10
    with pytest.raises(ValueError, match="c1"):
        FluidParams(c1=-1.0)
    with pytest.raises(ValueError, match="f0"):
        FluidParams(f0=float("nan"))
    with pytest.raises(ValueError, match="'b2'"):
        linearise(V, "S1", {("front", "b2"): FluidParams()}, road, speed)
    with pytest.raises(ValueError, match="no inerter"):
        linearise(V, "S0", FluidParams(), road, speed)
    P = np.tile(LAYOUTS["S0"].front.vector, (2, 1))
    with pytest.raises(ValueError, match="no inerter"):
        linearise_batch(V, "k | c", P, P, None, road, speed)
    P = np.tile(S1.front.vector, (2, 1))
    with pytest.raises(ValueError, match="c2"):
        linearise_batch(V, S1.network, P, P, lambda a, n, b: (0 * b, -b, 0 * b), road, speed)
    with pytest.raises(ValueError, match="f0"):
        linearise_batch(V, S1.network, P, P, lambda a, n, b: (0 * b, b, np.inf * b), road,
                        speed)
    with pytest.raises(ValueError, match="fluid"):
        linearise(V, "S1", "oil", road, speed)
    with pytest.raises(ValueError, match="same number of rows"):
        linearise_batch(V, S1.network, P, P[:1], None, road, speed)
    with pytest.raises(ValueError, match="relax"):
        linearise(V, "S1", None, road, speed, relax=1.5)
    with pytest.raises(ValueError, match="max_iter"):
        linearise(V, "S1", None, road, speed, max_iter=0)
    with pytest.raises(ValueError, match="tol"):
        linearise(V, "S1", None, road, speed, tol=-1.0)
    with pytest.raises(ValueError, match="speed"):
        linearise(V, "S1", None, road, 0.0)
    with pytest.raises(ValueError, match="mode"):
        FluidFromB("oil")
