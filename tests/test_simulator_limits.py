"""Limits of the simulator: independent roads, stationarity, step, stiff friction, cost.

References (independent of the simulator's own arithmetic):

* the exact Lyapunov RMS :func:`lti.norm.rms` (port-admittance realisation) in the linear
  limit, with ``independent=True`` for independent wheel inputs, and of the network with
  the inerter replaced by a rigid link ('k | c') for a friction-locked inerter;
* a run at a much finer step on the same white noise (``noise_dt``) for the convergence
  of the friction slope levels and of the explicit quadratic damping;
* second differences of the body position (from the travel and tyre-load outputs and the
  lever geometry) for the direct feed of an inerter force into the body acceleration.

The convergence study behind the documented limits (``nonlinear/simulator/``), measured
with these helpers (20 s after 2 s, seed 3, S1, on the noise of noise_dt = 1.25e-4 s;
trajectory error = max |y - y_ref| / RMS over the six outputs against dt = 1.25e-4 s):

=========  ======================  ======================  =========================
f0 (N)     dt = 4 ms               dt = 2 ms (default)     dt = 1 ms
=========  ======================  ======================  =========================
30   A10   9.6e-4 (RMS 3.5e-5)     2.0e-4 (1.9e-5)         4.6e-5 (4.8e-6)
300  C10   6.5e-3 (6.7e-5)         2.0e-3 (4.2e-5)         4.2e-4 (1.9e-6)
3e3  A10   4.8e-6 (7.3e-8)         4.4e-7 (5.8e-9)         9.7e-8 (1.7e-10)
3e5  A10   5.0e-6 (6.9e-8)         3.1e-7 (1.1e-8)         2.0e-8 (1.4e-10)
1e9  A10   5.0e-6 (6.9e-8)         3.1e-7 (1.1e-8)         2.0e-8 (1.2e-10)
=========  ======================  ======================  =========================

Without the slope levels the default step gave 0.75 m/s^2 body acceleration for f0 = 300 kN
and 2468 m/s^2 for 1e9 N (the locked value is 0.1464).  Explicit quadratic damping (S3b,
C20, c1 only): loop gain 0.43 / 0.78 / 1.44 / 1.78 gave trajectory errors 6.0e-4 / 8.5e-4
/ 5.0e-3 / 3.8e-2 (RMS 5e-5 / 5e-5 / 2.8e-4 / 2.2e-3); a gain near 2 diverged: hence
EXPLICIT_GAIN_MAX = 1.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from lti.app.policy import BudgetExceeded, refuser
from lti.model import OUTPUTS
from lti.network import Network, Strut
from lti.norm import UnstableDesignError, rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidParams
from nonlinear.simulator import (
    DEFAULT_DT,
    DEFAULT_VEPS,
    EXPLICIT_GAIN_MAX,
    LINEAR_BIAS_MAX,
    MAX_STEPS,
    Case,
    SimPlan,
    check_step,
    cost,
    default_dt,
    discretise,
    free_response,
    linear_bias,
    measure_step_cost,
    plan,
    simulate,
    step_limits,
)

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

V = HalfCar()
S1 = LAYOUTS["S1"]
A = Road.iso("A")
LOCKED_F = Strut("k | c", dict(k=10000.0, c=1759.0))  # S1 front with the inerter rigid
LOCKED_R = Strut("k | c", dict(k=10000.0, c=1325.0))
KB = Strut("k | b", dict(k=15000.0, b=300.0))  # no damper: only the fluid can damp it


def _vec(d):
    return np.array([d[k] for k in OUTPUTS])


# -- 1. independent roads, and 2. the linear part with c2 ----------------------------------


@pytest.fixture(scope="module")
def linear_runs():
    # 30 m/s: tau = 0.0933 s = 47 steps of 1.986 ms (default_dt), a sample every tau
    cases = [Case(Scenario(A, 30.0, independent=True), "S1", label="S1 indep"),
             Case(Scenario(A, 30.0), "S1", label="S1 delay"),
             Case(Scenario(A, 10.0), Suspension.of(KB, KB), FluidParams(c2=1500.0), label="k|b c2")]
    return cases, simulate(cases, 400.0, seeds=(11, 12), store_every=47)


def test_independent_roads_agree_with_exact_rms(linear_runs):
    cases, res = linear_runs
    assert res.dt == pytest.approx(2.8 / 30 / 47, rel=1e-12)
    exact_ind = _vec(rms(V, "S1", A, 30.0, independent=True))
    exact_del = _vec(rms(V, "S1", A, 30.0))
    for i, exact in ((0, exact_ind), (1, exact_del)):
        assert np.all(res.ci95[i][[0, 1, 4, 5]] / exact[[0, 1, 4, 5]] < 0.03)
        assert np.all(np.abs(res.rms[i] - exact) < 1.6 * res.ci95[i]), (i, res.rms[i], exact)
    # teeth: at 30 m/s the delay changes body and pitch acceleration by 5-6 %, outside the
    # independent run's interval
    assert np.all(np.abs(exact_ind - exact_del)[:2] > 1.6 * res.ci95[0][:2])
    # the front road is the delayed case's (after the burn-in the initial values have
    # decayed by e^-124); the rear one is the front's tau (one sample) later only with the
    # delay, and uncorrelated with it without
    yi, yd = res.y[0], res.y[1]
    np.testing.assert_allclose(yi[..., 6], yd[..., 6], rtol=0, atol=1e-9 * np.abs(yd).max())
    np.testing.assert_allclose(yd[:, 1:, 7], yd[:, :-1, 6], rtol=1e-9, atol=1e-14)
    assert abs(np.corrcoef(yi[0, 1:, 7], yi[0, :-1, 6])[0, 1]) < 0.1
    assert not np.allclose(res.rms[0], res.rms[1], rtol=1e-3)
    # the rear road is a road of the same grade: variance pi G n0^2 / (2 n1)
    assert np.var(yi[..., 7]) == pytest.approx(A.variance(), rel=0.15)


def test_independent_stream_does_not_depend_on_the_batch(linear_runs):
    cases, res = linear_runs
    ind = Case(Scenario(A, 10.0, independent=True), "S1", label="S1 indep")
    alone = simulate([ind], 40.0, seeds=(12,))
    other = simulate([Case(Scenario(A, 10.0, independent=True), "S2", label="x"), ind], 40.0,
                     seeds=(5, 12))
    np.testing.assert_allclose(other.y[1, 1], alone.y[0, 0], rtol=1e-12, atol=1e-15)
    # and no delay constraint on the step: 3 ms does not divide tau = 0.28 s
    r = simulate([ind], 6.0, dt=3e-3, burn_in=1.0, seeds=(1,))
    assert r.dt == 3e-3 and np.all(np.isfinite(r.rms))
    with pytest.raises(ValueError, match="dt must divide the wheelbase delay tau = 0.28 s"):
        simulate([Case(Scenario(A, 10.0), "S1", label="S1")], 6.0, dt=3e-3)


def test_linear_part_includes_c2(linear_runs):
    # 'k | b' has no damper: only the fluid inerter's c2 damps it; with c2 = 1500 N s/m it
    # is the linear network 'k | c | b'
    _, res = linear_runs
    kcb = Strut("k | c | b", dict(k=15000.0, c=1500.0, b=300.0))
    exact = _vec(rms(V, Suspension.of(kcb, kcb), A, 10.0))
    assert np.all(np.abs(res.rms[2] - exact) < 1.6 * res.ci95[2]), (res.rms[2], exact)


@pytest.mark.parametrize("expr, fluid, message", [
    ("k1 | k2", None, "no damper in either strut"),
    ("k | b", None, "no damper in either strut"),
    ("k | b", FluidParams(), "no damper in either strut"),
    ("c | b", FluidParams(f0=30.0), "has no static stiffness path"),
    ("c", None, "has no static stiffness path"),
])
def test_designs_without_stationary_rms_are_refused(expr, fluid, message):
    net = Network(expr)
    vals = {n: {"k": 1e4, "c": 1500.0, "b": 300.0}[n[0]] for n in net.names}
    s = Strut(net, vals)
    case = Case(Scenario(A, 10.0), Suspension.of(s, s), fluid, label="d")
    if fluid is None and "c" not in expr:  # the same refusal as lti.norm.rms
        with pytest.raises(UnstableDesignError, match=message):
            rms(V, Suspension.of(s, s), A, 10.0)
    t = time.perf_counter()
    for call in (lambda: simulate([case], 10.0), lambda: plan([case], 10.0),
                 lambda: default_dt(case), lambda: check_step(case, 2e-3)):
        with pytest.raises(UnstableDesignError, match=message):
            call()
    assert time.perf_counter() - t < 2.0  # refused before simulating


def test_nonlinear_damping_alone_is_a_legitimate_case():
    # 'k | b' with friction or quadratic damping only: every undamped mode of the linear
    # part moves the inerters, whose nonlinear force dissipates it (module docstring)
    for fl in (FluidParams(f0=30.0), FluidParams(c1=3000.0)):
        case = Case(Scenario(A, 10.0), Suspension.of(KB, KB), fl, label="kb")
        chk = check_step(case, 2e-3)
        assert chk.ok, chk.reason
        r = simulate([case], 10.0, burn_in=2.0)
        assert np.all(np.isfinite(r.rms)) and np.all(r.rms > 0)


# -- 3. the step -------------------------------------------------------------------------


def test_linear_bias_study_and_refusal():
    """The exact bias of the noise representation (S1, A10) shrinks fast with the step."""
    case = Case(Scenario(A, 10.0), "S1", label="S1")
    measured = {}
    for h in (0.28, 0.14, 0.07, 0.035, 0.01, 2e-3):
        d = discretise(case, h)
        measured[h] = (np.abs(linear_bias(d)).max(), d.residual)
    assert measured[0.28][0] == pytest.approx(0.43, abs=0.01)  # tire_load_rear, 43 % low
    assert measured[0.07][0] == pytest.approx(4.6e-3, rel=0.05)
    assert measured[0.035][0] < LINEAR_BIAS_MAX < measured[0.07][0]
    assert measured[2e-3][0] < 1e-13 and measured[2e-3][1] < 1e-9
    biases = [measured[h][0] for h in sorted(measured, reverse=True)]
    assert all(a > b for a, b in zip(biases, biases[1:]))
    for dt in (0.28, 0.07):
        with pytest.raises(ValueError, match=r"too coarse .* > LINEAR_BIAS_MAX = 0.0001"):
            simulate([case], 100.0, dt=dt)
    chk = check_step(case, 0.035)
    assert chk.ok and chk.fastest == pytest.approx(70.26, rel=1e-3)
    assert check_step(case, 2e-3).ok


def test_the_bias_formula_predicts_what_a_coarse_step_gives(monkeypatch):
    """dt = tau = 0.28 s, let through: the simulated RMS is the biased one predicted."""
    case = Case(Scenario(A, 10.0), "S1", label="S1")
    monkeypatch.setattr(step_limits, "LINEAR_BIAS_MAX", 1.0)
    res = simulate([case], 20000.0, dt=0.28, seeds=(1, 2), store=())
    exact = _vec(rms(V, "S1", A, 10.0))
    predicted = exact * (1 + linear_bias(discretise(case, 0.28)))
    assert predicted[0] == pytest.approx(0.1046, abs=2e-4)  # exact 0.1446
    for j in (0, 1, 4, 5):
        assert abs(res.rms[0, j] - predicted[j]) < 2 * res.ci95[0, j]
        assert abs(res.rms[0, j] - exact[j]) > 5 * res.ci95[0, j]


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_default_dt():
    c10 = Case(Scenario(A, 10.0), "S1", label="a")
    assert default_dt(c10) == DEFAULT_DT  # exactly 2 ms: 140 steps per tau
    c13 = Case(Scenario(A, 13.0), "S1", label="b")
    h = default_dt(c13)
    assert h <= DEFAULT_DT and c13.tau / h == pytest.approx(round(c13.tau / h), abs=1e-9)
    assert DEFAULT_DT / h < 1.01  # the largest such step
    assert default_dt([c10, Case(Scenario(A, 20.0), "S1", label="c")]) == DEFAULT_DT
    assert default_dt(Case(Scenario(A, 13.0, independent=True), "S1", label="d")) == DEFAULT_DT
    with pytest.raises(ValueError, match="have no common step"):
        default_dt([c10, Case(Scenario(A, 10.0 * math.pi), "S1", label="e")])
    # a stiff, lightly damped internal node (b = 1 kg on k2 = 1e8 N/m, 1.6 kHz) needs a
    # shorter step: the largest one dividing tau whose exact bias is within the limit
    s = Strut("k1 | c | (b - k2)", dict(k1=1e4, c=1500.0, b=1.0, k2=1e8))
    stiff = Case(Scenario(A, 10.0), Suspension.of(s, s), label="stiff")
    assert not check_step(stiff, DEFAULT_DT).ok
    h = default_dt(stiff)
    assert h < DEFAULT_DT / 2 and round(0.28 / h) == pytest.approx(0.28 / h, abs=1e-6)
    assert check_step(stiff, h).ok and not check_step(stiff, 0.28 / (round(0.28 / h) - 1)).ok
    assert simulate([stiff], 2.0, burn_in=0.5, store=()).dt == h


# -- 4. stiff seal friction --------------------------------------------------------------


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_friction_locked_inerter_is_the_rigid_link():
    """f0 = 300 kN and 1e9 N lock S1's inerters: the design becomes 'k | c' (exactly)."""
    cases = [Case(Scenario(A, 10.0), "S1", FluidParams(f0=3e5), label="3e5"),
             Case(Scenario(A, 10.0), "S1", FluidParams(f0=1e9), label="1e9"),
             Case(Scenario(A, 10.0), Suspension.of(LOCKED_F, LOCKED_R), label="rigid"),
             Case(Scenario(A, 10.0), "S1", label="ideal")]
    res = simulate(cases, 100.0, seeds=(4,))
    assert res.dt == DEFAULT_DT
    locked = _vec(rms(V, Suspension.of(LOCKED_F, LOCKED_R), A, 10.0))
    # regularisation bias: the seal's slope f0/veps is a damper across the inerter, so the
    # locked run is 'k | ((b | cl) - c)' with cl = f0/veps; its exact RMS differs from the
    # rigid link's by 3e-6 (f0 = 300 kN) and less for 1e9 N
    cl = 3e5 / DEFAULT_VEPS
    reg = [Strut("k | ((b | cl) - c)", dict(k=1e4, b=b, cl=cl, c=c))
           for b, c in ((800.0, 1759.0), (455.0, 1325.0))]
    bias = np.abs(_vec(rms(V, Suspension.of(*reg), A, 10.0)) / locked - 1).max()
    assert bias < 1e-5
    for i in (0, 1):
        assert np.all(np.abs(res.rms[i] - locked) < 1.6 * res.ci95[i] + 1e-5 * locked), (
            res.labels[i], res.rms[i], locked)
        # same road (common random numbers): the trajectories are the rigid link's
        y, ref = res.y[i, 0, :, :6], res.y[2, 0, :, :6]
        scale = np.sqrt((ref**2).mean(axis=0))
        assert np.all(np.abs(y - ref).max(axis=0) / scale < 1e-4)
    assert res.rms[0, 0] == pytest.approx(0.1464, abs=0.01)  # was 0.75 (and 2468) m/s^2
    # teeth: the free inerter is 3-12 % away from the rigid link along the trajectories
    ideal = np.abs(res.y[3, 0, :, :6] - res.y[2, 0, :, :6]).max(axis=0)
    assert np.all(ideal / np.sqrt((res.y[2, 0, :, :6] ** 2).mean(axis=0)) > 0.03)


def _runs(case, dts, noise_dt, duration=10.0):
    out = {}
    for dt in dts:
        r = simulate([case], duration, dt=dt, burn_in=2.0, noise_dt=noise_dt, seeds=(3,),
                     store_every=int(round(4e-3 / dt)))
        out[dt] = r.y[0, 0, :, :6]
    return out


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_mid_range_friction_converges_at_order_2():
    """f0 = 300 N on C10: stick-slip; the slope levels at 4-1 ms against the plain explicit
    friction at 0.25 ms (loop gain 0.09 < FRICTION_GAIN_FREE), the same white noise."""
    case = Case(Scenario(Road.iso("C"), 10.0), "S1", FluidParams(f0=300.0), label="S1 f0=300")
    assert check_step(case, 2e-3).friction_levels != (0, 0)
    assert check_step(case, 2.5e-4).friction_levels == (0, 0)
    y = _runs(case, (4e-3, 2e-3, 1e-3, 2.5e-4), 2.5e-4)
    ref = y[2.5e-4]
    scale = np.sqrt((ref**2).mean(axis=0))
    err = [(np.abs(y[dt] - ref).max(axis=0) / scale).max() for dt in (4e-3, 2e-3, 1e-3)]
    assert err[1] < 3e-3  # the default step: trajectories within 0.3 % of the RMS
    assert 2.5 < err[0] / err[1] < 6.5 and 2.5 < err[1] / err[2] < 6.5  # order ~2
    rms_err = np.abs(np.sqrt((y[2e-3] ** 2).mean(axis=0)) / scale - 1).max()
    assert rms_err < 1e-4


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_stiff_friction_converges():
    """f0 = 3 kN (slope levels at every step here) on A10, against dt = 0.25 ms."""
    case = Case(Scenario(A, 10.0), "S1", FluidParams(f0=3e3), label="S1 f0=3e3")
    y = _runs(case, (2e-3, 2.5e-4), 2.5e-4, duration=6.0)
    scale = np.sqrt((y[2.5e-4] ** 2).mean(axis=0))
    assert np.all(np.abs(y[2e-3] - y[2.5e-4]).max(axis=0) / scale < 1e-5)


# -- the explicit quadratic damping and the force feed -------------------------------------


def test_explicit_quadratic_damping_gain_is_checked():
    lay = LAYOUTS["S3b"]
    case = Case(Scenario(Road.iso("C"), 20.0), Suspension.of(lay.front, lay.rear),
                FluidParams(c1=1e7), label="c1")
    with pytest.raises(ValueError, match=r"too stiff for dt = 0.004 s .* > EXPLICIT_GAIN_MAX"):
        simulate([case], 16.0, dt=4e-3, burn_in=4.0)
    r = simulate([case], 8.0, dt=5e-4, burn_in=2.0, store=())
    assert 0.1 < r.explicit_gain[0] <= EXPLICIT_GAIN_MAX
    # far beyond the stability bound it diverges, and says so
    bad = Case(Scenario(Road.iso("H"), 10.0), Suspension.of(lay.front, lay.rear),
               FluidParams(c1=1e9), label="z")
    with pytest.raises(ValueError, match="simulation diverged: reduce dt"):
        simulate([bad], 20.0, dt=0.028, burn_in=0.0)


def test_parallel_inerter_force_feeds_the_body_acceleration():
    """'k | c | b' with friction and quadratic damping: the body acceleration output
    against second differences of the body position (from travel and tyre load)."""
    s = Strut("k | c | b", dict(k=20000.0, c=600.0, b=300.0))
    fl = FluidParams(c1=500.0, f0=300.0)
    case = Case(Scenario(Road(1e-30), 10.0), Suspension.of(s, s), fl, label="par")
    dt = 2.5e-4
    d = discretise(case, dt)
    x0 = np.zeros((1, d.Phi.shape[0]))
    x0[0, :-2] = np.random.default_rng(2).standard_normal(d.Phi.shape[0] - 2) * 0.02
    res = simulate([case], 1.0, dt=dt, burn_in=0.0, x0=x0, store_every=1, batches=2)
    y = res.y[0, 0]
    kt = V.front_tire_stiffness
    zf, zr = -y[:, 4] / kt, -y[:, 5] / kt  # road ~ 0
    zvf, zvr = y[:, 2] + zf, y[:, 3] + zr
    zv = (V.b * zvf + V.a * zvr) / (V.a + V.b)
    fd = (zv[2:] - 2 * zv[1:-1] + zv[:-2]) / dt**2
    acc = y[1:-1, 0]
    scale = np.abs(acc).max()
    late = slice(40, None)  # after the first 10 ms (the friction's start-up transient)
    assert np.abs(acc - fd)[late].max() < 2e-3 * scale
    assert np.abs(acc - fd).max() < 5e-3 * scale
    # teeth: the states alone (C x, without the force feed) miss it
    X = free_response(case, x0[0], 1.0, dt)[1:]
    cx = (X @ d.C.T)[1:-1, 0]
    assert np.abs(cx - fd)[late].max() > 1e-2 * scale


# -- 5. cost, memory, streaming ----------------------------------------------------------


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_plan_estimates_and_refusals():
    case = Case(Scenario(A, 10.0), "S1", label="S1")
    p = plan([case], 600.0, seeds=(0, 1), store=(0, 1))
    assert isinstance(p, SimPlan)
    assert (p.dt, p.burn_steps, p.run_steps, p.steps, p.runs) == (2e-3, 10000, 300000, 310000,
                                                                   2)
    assert p.stored_samples == 60000
    assert p.stored_bytes == 60000 * 8 * (1 + 2 * 2)
    assert p.memory_bytes == p.stored_bytes + p.working_bytes and p.seconds > 0
    assert plan([case], 600.0, sink=lambda t, y: None).stored_bytes == 0
    with pytest.raises(ValueError, match="speed must lie between 0.01 and 1000 m/s"):
        _ = Case(Scenario(A, 1e9), "S1", label="x").tau  # speed 1e9: refused by the road range
    for kw, message in ((dict(duration=1e7, store=()), "5000010000 steps per run \\(dt = 0.002 s"),
                        (dict(duration=10.0, dt=1e-6, store=()),
                         "30000000 steps per run .*20000000 of them burn-in")):
        c = Case(Scenario(A, kw.pop("speed", 10.0)), "S1", label="x")
        t = time.perf_counter()
        with pytest.raises(BudgetExceeded, match=f"this simulation would need {message}.*, more "
                                                 "than the limit of 1e.07 steps per run"):
            simulate([c], on_estimate=refuser(False), **kw)
        assert time.perf_counter() - t < 2.0
    seen = []  # without a callback the library never refuses a long request: it reports it
    simulate([case], 4.0, on_estimate=seen.append)
    assert [e.unit for e in seen] == ["steps per run", "s"] and not seen[0].exceeded
    with pytest.raises(ValueError, match=r"MiB of stored samples\) > MAX_MEMORY"):
        simulate([case] * 50, 4000.0, seeds=range(10), store_every=1)


def test_force_overrides_the_plan_limits(monkeypatch):
    case = Case(Scenario(A, 10.0), "S1", label="S1")
    monkeypatch.setattr(cost, "MAX_STEPS", 1000)
    with pytest.raises(BudgetExceeded, match="limit of 1000 steps per run"):
        simulate([case], 4.0, burn_in=0.0, on_estimate=refuser(False))
    r = simulate([case], 4.0, burn_in=0.0, on_estimate=refuser(True))
    assert r.plan.steps == 2000 and np.all(np.isfinite(r.rms))
    assert MAX_STEPS == 10_000_000


@pytest.mark.slow  # a simulation, 1.2 s; test-slow (CI) runs it
def test_sink_streams_the_stored_samples():
    cases = [Case(Scenario(A, 10.0), "S1", label="a"),
             Case(Scenario(A, 10.0), "S3b", FluidParams(c1=1000.0, f0=30.0), label="b")]
    kw = dict(seeds=(1, 2), burn_in=1.0, store=(0, 6), store_every=3)
    full = simulate(cases, 24.0, **kw)
    chunks = []
    streamed = simulate(cases, 24.0, sink=lambda t, y: chunks.append((t.copy(), y.copy())),
                        **kw)
    assert len(chunks) > 1  # 12500 steps in chunks of at most 5000
    assert streamed.y.shape == (2, 2, 0, 2) and streamed.t.size == 0
    np.testing.assert_array_equal(np.concatenate([c[0] for c in chunks]), full.t)
    np.testing.assert_array_equal(np.concatenate([c[1] for c in chunks], axis=2), full.y)
    np.testing.assert_array_equal(streamed.rms, full.rms)
    none = simulate(cases, 24.0, **{**kw, "store": ()})
    assert none.y.shape == (2, 2, 4000, 0)
    np.testing.assert_array_equal(none.rms, full.rms)


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_progress_is_reported_per_chunk_and_changes_nothing():
    cases = [Case(Scenario(A, 10.0), "S1", label="a"),
             Case(Scenario(A, 10.0), "S1", FluidParams(f0=3e5), label="lock")]
    kw = dict(seeds=(1, 2), burn_in=1.0, store=(0, 6), store_every=3)
    calls = []
    got = simulate(cases, 24.0, progress=lambda done, total: calls.append((done, total)), **kw)
    plain = simulate(cases, 24.0, **kw)
    total = got.plan.steps
    assert total == 12500 and len(calls) == 3  # chunks of at most 5000 steps, no other call
    assert all(t == total for _, t in calls) and calls[-1][0] == total
    assert all(b > a for (a, _), (b, _) in zip(calls, calls[1:]))
    for name in ("rms", "ci95", "t", "y", "batch_ms", "explicit_gain"):
        assert np.array_equal(getattr(got, name), getattr(plain, name)), name
    with pytest.raises(TypeError, match="progress must be a callable"):
        simulate(cases, 24.0, progress=3, **kw)


def test_the_cost_measurement_changes_no_number():
    """The measurement replicates the run's first steps (and caches its friction levels)."""
    cases = [Case(Scenario(A, 10.0), "S1", FluidParams(c1=500.0, f0=30.0), label="a"),
             Case(Scenario(A, 10.0), "S1", FluidParams(f0=3e5), label="lock")]
    kw = dict(seeds=(3,), burn_in=0.5, store=(0, 1, 7))
    measured = simulate(cases, 6.0, **kw)
    fallback = simulate(cases, 6.0, measure=False, **kw)
    assert measured.plan.measured and not fallback.plan.measured
    for name in ("rms", "ci95", "t", "y", "batch_ms", "explicit_gain"):
        assert np.array_equal(getattr(measured, name), getattr(fallback, name)), name
    p = plan(cases, 6.0, measure=False, **kw)
    assert p.seconds == fallback.plan.seconds and p.step_seconds > 0  # the STEP_COST model
    with pytest.raises(TypeError, match="measure must be True or False"):
        simulate(cases, 6.0, measure="yes", **kw)


@pytest.mark.slow  # timed chunks, 1.2 s; test-slow (CI) runs it
def test_the_time_limit_is_judged_on_the_first_timed_chunks(monkeypatch):
    case = Case(Scenario(A, 10.0), "S1", FluidParams(c1=500.0, f0=30.0), label="S1")
    monkeypatch.setattr(cost, "MAX_SECONDS", 0.05)
    calls = []
    t = time.perf_counter()
    with pytest.raises(BudgetExceeded, match=r"this simulation would take about .* \(measured "
                                             r"on this machine, 1 runs\), more than the limit "
                                             r"of 0.05 s"):
        simulate([case], 600.0, store=(), progress=lambda d, n: calls.append(d),
                 on_estimate=refuser(False))
    assert time.perf_counter() - t < 2.0 and 1 <= len(calls) <= 40  # a few chunks, not 62
    assert plan([case], 600.0, store=()).estimates()[1].exceeded
    r = simulate([case], 20.0, store=(), on_estimate=refuser(True))
    assert r.plan.measured and r.plan.seconds > 0.05 and np.all(np.isfinite(r.rms))


def test_the_measured_estimate_matches_the_wall_time():
    """Reference: the wall time of the run itself, measured here around the call."""
    case = Case(Scenario(A, 10.0), "S3b", FluidParams(c1=1000.0, f0=30.0), label="S3b")
    t = time.perf_counter()
    per_step = measure_step_cost([case])
    probe = time.perf_counter() - t
    assert probe < 0.5 and per_step > 0
    t = time.perf_counter()
    res = simulate([case], 20.0, store=())
    wall = time.perf_counter() - t
    assert res.plan.measured and res.plan.steps == 20000
    assert 0.5 < res.plan.seconds / wall < 2.0, (res.plan.seconds, wall)


# -- 6. validation -------------------------------------------------------------------------


def _case(fluid=None, **kw):
    return Case(Scenario(A, 10.0, **kw), "S1", fluid, label="x")


@pytest.mark.parametrize("kw, exc, message", [
    (dict(seeds=()), ValueError, "seeds must hold at least one seed"),
    (dict(seeds=(1.5,)), TypeError, "seeds must hold non-negative integers, got 1.5"),
    (dict(seeds=(-1,)), ValueError, "seeds must hold non-negative integers, got -1"),
    (dict(seeds=(True,)), TypeError, "seeds must hold non-negative integers, got True"),
    (dict(seeds=(3, 3)), ValueError, "seeds must be distinct"),
    (dict(seeds=5), TypeError, "seeds must be a sequence"),
    (dict(batches=0), ValueError, "batches must be a positive integer, got 0"),
    (dict(store_every=0), ValueError, "store_every must be a positive integer, got 0"),
    (dict(burn_in=-1.0), ValueError, "burn_in must be a non-negative finite number, got -1.0"),
    (dict(veps=0.0), ValueError, "veps must be a positive finite number, got 0.0"),
    (dict(dt=float("nan")), ValueError, "dt must be a positive finite number"),
    (dict(noise_dt=-1e-3), ValueError, "noise_dt must be a positive finite number"),
    (dict(store=(8,)), ValueError, "store must hold column indices 0-7"),
    (dict(store=(0, 0)), ValueError, "store must not repeat a column"),
    (dict(sink=3), TypeError, "sink must be a callable"),
    (dict(on_estimate="yes"), TypeError, "on_estimate must be a callable or None"),
    (dict(x0=np.zeros(3)), ValueError, "x0 must hold 1 x 12 finite values"),
])
def test_simulate_argument_errors(kw, exc, message):
    with pytest.raises(exc, match=message):
        simulate([_case()], 10.0, **kw)


@pytest.mark.parametrize("cases, exc, message", [
    ([], ValueError, "cases must not be empty"),
    ([_case(), "S1"], TypeError, "cases\\[1\\] must be a Case, got 'S1'"),
    ("S1", TypeError, "cases must be a Case or a sequence of Case"),
])
def test_cases_errors(cases, exc, message):
    for f in (simulate, plan):
        with pytest.raises(exc, match=message):
            f(cases, 10.0)


def test_case_errors():
    assert _case(fluid="ideal").fluid == FluidParams()
    with pytest.raises(TypeError, match="fluid must be None, 'ideal', a FluidParams for every "
                                        "inerter, or a dict .* got the string 'table4'"):
        _case(fluid="table4")
    with pytest.raises(TypeError, match="fluid must be None, 'ideal'"):
        _case(fluid=3.0)
    with pytest.raises(TypeError, match=r"fluid\[\('front', 'b'\)\] must be a FluidParams"):
        _case(fluid={("front", "b"): 3.0})
    with pytest.raises(ValueError, match="fluid is given for \\('front', 'q'\\)"):
        _case(fluid={("front", "q"): FluidParams()})
    with pytest.raises(TypeError, match="independent must be True or False, got 'yes'"):
        _case(independent="yes")
    with pytest.raises(ValueError, match="speed must be a positive finite number, got -1"):
        Case(Scenario(A, -1), "S1", label="x")
    with pytest.raises(TypeError, match="a design must be a Suspension or a preset name"):
        Case(Scenario(A, 10.0), S1.front, label="x")
    with pytest.raises(TypeError, match="scenario must be a Scenario"):
        Case("A", "S1")
    with pytest.raises(ValueError, match="a simulation case has one road, speed and vehicle; "
                                         "the scenario has 2 cases"):
        Case(Scenario.from_profile("A@10,B@20"), "S1")
    with pytest.raises(ValueError, match="a simulation case has one design"):
        Case(Scenario(A, 10.0), Suspension.batch("S1", [S1.front.vector] * 2,
                                                 [S1.rear.vector] * 2))
    assert Case(Scenario("c", 10.0), "S1", label="x").road == Road.iso("C")
    assert Case(Scenario(A, 10.0), "S3b").label == "S3b"


def test_a_duration_beyond_any_step_count_is_refused_not_an_overflow():
    """audit 9: duration / dt beyond the floats (1e308 s / 1e-6 s) is a one-line refusal
    naming MAX_STEPS, not an OverflowError."""
    from lti.errors import InputError
    from lti.presets import LAYOUTS
    from lti.road import Road
    from lti.vehicle import HalfCar
    from nonlinear.simulator import Case, simulate

    s1 = LAYOUTS["S1"]
    case = Case(Scenario(Road.iso("A"), 10.0, vehicle=HalfCar()),
                Suspension.of(s1.front, s1.rear), label="S1")
    with pytest.raises(InputError, match=r"needs 1\.0e\+314 steps .*beyond the float range "
                                         "and MAX_STEPS"):
        simulate([case], 1e308, dt=1e-6)
