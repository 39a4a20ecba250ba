"""Road events in the nonlinear simulator (issue 17): nonlinear.events.

References
----------
* Ideal inerters: :func:`lti.transient.event_response`, the exact first-order-hold
  response of the port-admittance state space (another realisation of the same car, another
  discretisation).  With every nonlinear force zero the ETD2 scheme is the exact linear flow
  and the event's coefficients are exact, so the two agree to rounding (measured: 1.4e-14 of
  each output's peak).
* Fluid inerters, lift-off, bump stops: the half-car with ``k | c | b`` struts written out
  below (:func:`_reference`, lumped masses: no node model of ours), the fluid inerter's
  ``F = b a + c1 v|v| + c2 v + f0 tanh(v/veps)``, the unilateral tyre ``max(0, W + k_t
  (z_road - z_wheel)) - W`` and the bump stop ``k_b max(0, -x - x_lim)``, integrated by
  ``scipy.integrate.solve_ivp`` (LSODA, rtol 1e-10) restarted at every lift-off, landing
  and stop contact (located by its event function) and at the kinks of the road, so each
  piece is smooth.  Radau at rtol 1e-11 gives the same outputs to 1.4e-9 of the peaks.  The
  ISO 2631-1 weighting filters of the reference are the states of
  :func:`lti.weighting.weighting_statespace` driven by the reference's own accelerations.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lti import budget
from lti.event_metrics import event_metrics
from lti.events import Bump, Pothole, Ramp
from lti.network import Strut
from lti.norm import UnstableDesignError
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.transient import event_response
from lti.vehicle import HalfCar
from lti.weighting import weighting_statespace
from nonlinear import events as nle
from nonlinear.events import (
    FluidEventBatch,
    event_simulation,
    event_simulation_batch,
    fluid_event_metrics,
)
from nonlinear.fluid_inerter import FluidParams
from nonlinear.simulator.contact import CONTACT_GAIN_MAX, DEFAULT_BUMP_STOP_STIFFNESS

GRAVITY = 9.80665  # m/s^2, ISO 80000-3
#: A light front wheel (30 kg instead of 40) on the Table 2 car.
LIGHT = HalfCar(front_unsprung_mass=30.0)
FRONT = {"k": 17000.0, "c": 1500.0, "b": 200.0}
REAR = {"k": 22000.0, "c": 1500.0, "b": 200.0}
#: c1 (N s^2/m^2), c2 (N s/m), f0 (N) of both fluid inerters.
FLUID = (150.0, 300.0, 30.0)
VEPS = 1e-3
#: An 8 cm bump, 0.5 m long, at 8 m/s: both wheels leave the road, several times.
BUMP, SPEED = Bump(0.08, 0.5), 8.0
RAW = ("body_acc", "pitch_acc", "travel_front", "travel_rear", "tire_load_front",
       "tire_load_rear")


def _struts():
    return Strut("k | c | b", FRONT), Strut("k | c | b", REAR)


def _bump(x: float) -> float:
    """The 8 cm cosine bump of :data:`BUMP`, ``H/2 (1 - cos(2 pi x / l))`` on ``[0, l]``, m."""
    return 0.04 * (1.0 - math.cos(2 * math.pi * x / 0.5)) if 0.0 <= x <= 0.5 else 0.0


def _reference(car: HalfCar, front, rear, fluid, speed, times, *, unilateral=True,
               limit=None, kbs=0.0, point=None, veps=VEPS, profile=_bump, length=0.5):
    """The half-car with parallel ``k | c | b`` fluid-inerter struts, by LSODA.

    Coordinates ``q = [z_v, phi, z_f, z_r]`` (eq 4 signs: the front strut extends by ``z_v
    - a phi - z_f``); strut tension ``T = k x + (c + c2) x' + c1 x'|x'| + f0 tanh(x'/veps)
    + b x''`` (the inerter's ``b x''`` moves into the mass matrix ``M + b g g^T``); the bump
    stop pushes the strut apart; the tyre's dynamic load ``max(0, W + k_t (z_road - z)) - W``
    with ``W`` the static wheel load ``g (m b/(a+b) + m_f)``; the road ``profile(x)`` (m)
    changes on ``[0, length]``.  Weighting states only with a ``point``.  Returns the
    outputs at ``times``, the crossings ``(t, kind, wheel)`` (kind "gap": a tyre's ``W + d``
    through zero; "stop": a stop's compression through its limit) and ``W``.
    """
    m, inertia, a, b = car.body_mass, car.pitch_inertia, car.a, car.b
    mu = np.array([car.front_unsprung_mass, car.rear_unsprung_mass])
    kt = np.array([car.front_tire_stiffness, car.rear_tire_stiffness])
    wb = a + b
    W = GRAVITY * (np.array([m * b / wb, m * a / wb]) + mu)
    levers = (np.array([1.0, -a, -1.0, 0.0]), np.array([1.0, b, 0.0, -1.0]))
    c1, c2, f0 = fluid
    M = np.diag([m, inertia, *mu]) + sum(s["b"] * np.outer(g, g)
                                         for g, s in zip(levers, (front, rear)))
    Minv = np.linalg.inv(M)
    filters = ((weighting_statespace("Wk"), weighting_statespace("We"),
                weighting_statespace("Wk")) if point is not None else ())
    cuts = np.cumsum([0] + [f[0].shape[0] for f in filters])

    def road(t):
        return np.array([profile(speed * t), profile(speed * t - wb)])

    def parts(t, y):
        q, qd = y[:4], y[4:8]
        d = kt * (road(t) - q[2:])
        load = np.maximum(W + d, 0.0) - W if unilateral else d
        Q = np.concatenate([[0.0, 0.0], load])
        travel, stop = [], []
        for g, s in zip(levers, (front, rear)):
            x, v = g @ q, g @ qd
            tension = s["k"] * x + (s["c"] + c2) * v + c1 * v * abs(v) + f0 * math.tanh(v / veps)
            fb = kbs * max(-x - limit, 0.0) if limit is not None else 0.0
            Q += (fb - tension) * g
            travel.append(x)
            stop.append(fb)
        return Minv @ Q, d, load, np.array(travel), np.array(stop)

    def rhs(t, y):
        qdd = parts(t, y)[0]
        acc = (qdd[0], qdd[1], qdd[0] - (point or 0.0) * qdd[1])
        dxi = [A @ y[8 + i:8 + j] + B[:, 0] * u for (A, B, _, _), u, i, j in
               zip(filters, acc, cuts, cuts[1:])]
        return np.concatenate([y[4:8], qdd, *dxi])

    def gap(w):
        return lambda t, y: W[w] + kt[w] * (road(t)[w] - y[2 + w])

    def stop(w):
        return lambda t, y: -(levers[w] @ y[:4]) - limit

    funcs = [("gap", 0, gap(0)), ("gap", 1, gap(1))]
    if limit is not None:
        funcs += [("stop", 0, stop(0)), ("stop", 1, stop(1))]
    for _, _, f in funcs:
        f.terminal = True
    t_e, tau, T = length / speed, wb / speed, times[-1]
    kinks = sorted({t for t in (t_e, tau, tau + t_e) if 0 < t < T} | {T})
    y, t0, pieces, crossings = np.zeros(8 + cuts[-1]), 0.0, [], []
    while t0 < T:
        t1 = next(k for k in kinks if k > t0 + 1e-12)
        sol = solve_ivp(rhs, (t0, t1), y, method="LSODA", rtol=1e-10, atol=1e-12,
                        dense_output=True, events=[f for _, _, f in funcs])
        assert sol.success, sol.message
        pieces.append((t0, sol.t[-1], sol.sol))
        hits = [(te[0], i) for i, te in enumerate(sol.t_events) if te.size]
        t0 = sol.t[-1]
        if hits:
            kind, wheel, _ = funcs[min(hits)[1]]
            crossings.append((t0, kind, wheel))
            t0 += 1e-13  # past the crossing: the next piece starts on its other side
            y = sol.sol(t0)
        else:
            y = sol.y[:, -1]
    out = {k: [] for k in RAW + ("body_acc_wk", "pitch_acc_we", "point_acc_wk", "d_front",
                                  "d_rear", "stop_front", "stop_rear")}
    for t in times:
        s0, s1, f = next(p for p in pieces if p[0] <= t <= p[1] + 1e-12)
        y = f(min(t, s1))
        qdd, d, load, travel, stopf = parts(t, y)
        weighted = [(C @ y[8 + i:8 + j])[0] for (_, _, C, _), i, j in
                    zip(filters, cuts, cuts[1:])] or [math.nan] * 3
        values = [qdd[0], qdd[1], *travel, *load, *weighted, *d, *stopf]
        for k, v in zip(out, values):
            out[k].append(v)
    return {k: np.array(v) for k, v in out.items()}, crossings, W


def _relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def _reference_flights(crossings, W, times, ref, wheel):
    """(lift-off, landing, landing load) of the reference's flights of one wheel; the load
    the largest sampled ``W + load`` from the landing to the next lift-off."""
    t = [c[0] for c in crossings if c[1] == "gap" and c[2] == wheel]
    name = ("front", "rear")[wheel]
    load = W[wheel] + ref[f"tire_load_{name}"]
    out = []
    for i in range(0, len(t), 2):
        land = t[i + 1] if i + 1 < len(t) else math.inf
        nxt = t[i + 2] if i + 2 < len(t) else math.inf
        on = (times >= land) & (times <= nxt)
        out.append((t[i], land, load[on].max() if on.any() else math.nan))
    return out


# -- ideal inerters: the linear path ---------------------------------------------------------

@pytest.mark.parametrize("layout,event,unilateral", [
    ("S1", Bump(0.06, 0.5), False),  # the linear tyre would pull: the contacts are off
    ("S0", Ramp(0.05, 2.0), True),  # no inerter; the road ends 5 cm higher
    ("S1", Pothole(0.02, 0.8), True),  # small: the wheels stay on the road
])
def test_ideal_inerters_reproduce_the_linear_transient(layout, event, unilateral):
    car, L = HalfCar(), LAYOUTS[layout]
    r = event_simulation(car, Suspension.of(L.front, L.rear), "ideal", event, SPEED, weighted=True,
                         point=0.6, duration=1.2, unilateral=unilateral)
    lin = event_response(car, Suspension.of(L.front, L.rear), event, SPEED, weighted=True,
                         point=0.6,
                         duration=1.2, step=r.fine_step)
    assert not r.flights or not unilateral
    _, i, j = np.intersect1d(r.times, lin.times, return_indices=True)
    assert i.size >= lin.times.size - 3  # its coarse steps are ours squared (all but the
    # last sample, and the one before each wheel's window where the strides part)
    for name in lin.outputs:
        assert _relative(r.outputs[name][i], lin.outputs[name][j]) < 1e-11, name


def test_automatic_duration_is_the_linear_rule():
    car, L = HalfCar(), LAYOUTS["S0"]
    r = event_simulation(car, Suspension.of(L.front, L.rear), None, Bump(0.02, 0.5), 10.0)
    lin = event_response(car, Suspension.of(L.front, L.rear), Bump(0.02, 0.5), 10.0,
                         step=r.fine_step)
    assert r.batch.decay_time[0] == pytest.approx(lin.batch.decay_time[0], rel=1e-9)
    assert abs(r.times[-1] - lin.times[-1]) <= lin.coarse_step
    assert r.coarse_step <= nle.EVENT_STEP_MAX * (1 + 1e-12)


# -- fluid inerters, lift-off and bump stops: the solve_ivp reference ----------------------

@pytest.fixture(scope="module")
def lift_off():
    f, r = _struts()
    res = event_simulation(LIGHT, Suspension.of(f, r), FluidParams(*FLUID), BUMP, SPEED,
                           weighted=True,
                           point=0.6, duration=0.7)
    ref = _reference(LIGHT, FRONT, REAR, FLUID, SPEED, res.times, point=0.6)
    return res, ref


def test_fluid_event_against_solve_ivp(lift_off):
    res, (ref, _, _) = lift_off
    # measured at most 6.0e-4 of the peaks at the default largest step (EVENT_STEP_MAX,
    # 1 ms; body_acc 4.6e-4), 1.2e-4 at 0.5 ms; below the 0.12 % within which the linear
    # path samples a ringing peak (lti.transient.SAMPLES_PER_PERIOD)
    assert nle.EVENT_STEP_MAX == 1e-3
    for name in RAW + ("body_acc_wk", "pitch_acc_we", "point_acc_wk"):
        assert _relative(res.outputs[name], ref[name]) < 1e-3, name


def test_lift_off_flight_times_and_landing_loads_against_solve_ivp(lift_off):
    res, (ref, crossings, W) = lift_off
    assert np.allclose(res.batch.law.static_load, W, rtol=1e-12)
    for wheel, name in enumerate(("front", "rear")):
        mine = [f for f in res.flights if f.wheel == name]
        theirs = _reference_flights(crossings, W, res.times, ref, wheel)
        assert len(mine) == len(theirs) >= 2
        for f, (t0, t1, load) in zip(mine, theirs):  # measured: 2.1e-5 s, 9e-5 of the load
            assert abs(f.lift_off - t0) < 5e-5  # s
            if math.isinf(t1):  # still in the air when the run ends
                assert math.isinf(f.landing) and math.isnan(f.landing_load)
                continue
            assert abs(f.landing - t1) < 5e-5
            assert f.landing_load == pytest.approx(load, rel=5e-4)
        air = sum(min(t1, res.times[-1]) - t0 for t0, t1, _ in theirs)
        assert res.air_time[wheel] == pytest.approx(air, abs=1e-4)
        # a wheel in the air carries nothing: the dynamic load is -W, never below
        assert res.outputs[f"tire_load_{name}"].min() == pytest.approx(-W[wheel], abs=1e-9)
    m = fluid_event_metrics(res)
    assert m.lift_off.all() and not m.linear_valid


def test_bump_stop_against_solve_ivp():
    f, r = _struts()
    res = event_simulation(LIGHT, Suspension.of(f, r), FluidParams(*FLUID), BUMP, SPEED,
                           duration=0.6,
                           travel_limit=0.03)
    ref, crossings, _ = _reference(LIGHT, FRONT, REAR, FLUID, SPEED, res.times, limit=0.03,
                                   kbs=DEFAULT_BUMP_STOP_STIFFNESS)
    for name in RAW:  # measured 4.0e-4 of the peaks
        assert _relative(res.outputs[name], ref[name]) < 1e-3, name
    for wheel, name in enumerate(("front", "rear")):  # measured 3.5e-6 s, 1.5e-5
        t = [c[0] for c in crossings if c[1] == "stop" and c[2] == wheel]
        on = sum(t[i + 1] - t[i] for i in range(0, len(t) - 1, 2))
        assert on > 0.03 and res.batch.bump_stop_time[0, wheel] == pytest.approx(on, abs=5e-5)
        assert res.batch.bump_stop_force[0, wheel] == pytest.approx(
            ref[f"stop_{name}"].max(), rel=5e-4)
    m = fluid_event_metrics(res, travel_limit=0.03)
    assert m.bump_stop.all()


def test_a_network_without_an_inerter_flies_like_the_reference():
    """Issue 23, item 8: ``halfcar event --fluid`` simulates every design; a ``k | c`` strut
    has no fluid device, only the one-sided tyre contact.  The reference with ``b = 0`` and
    no fluid terms: outputs within 1e-3 of the peaks, the flights within 5e-5 s."""
    car = LIGHT
    front, rear = {"k": 17000.0, "c": 1500.0, "b": 0.0}, {"k": 22000.0, "c": 1500.0, "b": 0.0}
    f = Strut("k | c", {"k": front["k"], "c": front["c"]})
    r = Strut("k | c", {"k": rear["k"], "c": rear["c"]})
    res = event_simulation(car, Suspension.of(f, r), None, BUMP, SPEED, weighted=True, duration=0.7,
                           window=0.65)
    ref, crossings, W = _reference(car, front, rear, (0.0, 0.0, 0.0), SPEED, res.times)
    for name in RAW:
        assert _relative(res.outputs[name], ref[name]) < 1e-3, name
    for wheel, name in enumerate(("front", "rear")):
        mine = [fl for fl in res.flights if fl.wheel == name]
        theirs = _reference_flights(crossings, W, res.times, ref, wheel)
        assert len(mine) == len(theirs) >= 1
        for fl, (t0, t1, _) in zip(mine, theirs):
            assert abs(fl.lift_off - t0) < 5e-5
            assert math.isinf(t1) or abs(fl.landing - t1) < 5e-5
    m = fluid_event_metrics(res)
    assert m.window == 0.65 and m.lift_off.all()
    with pytest.raises(ValueError, match="window must lie within the run"):
        event_simulation(car, Suspension.of(f, r), None, BUMP, SPEED, duration=0.5, window=0.6)


@pytest.mark.slow
def test_contact_error_falls_as_the_step_squared():
    """Largest errors against the reference at steps of 2, 1 and 0.5 ms (measured 1.8e-3,
    4.6e-4, 9.1e-5 of the peaks, 1.7e-5 at 0.25 ms): second order through the kinks of the
    contact law (lift-offs and landings inside steps)."""
    f, r = _struts()
    errs = []
    for dt in (2e-3, 1e-3, 5e-4):
        res = event_simulation(LIGHT, Suspension.of(f, r), FluidParams(*FLUID), BUMP, SPEED,
                               duration=1.0,
                               dt=dt)
        ref = _reference(LIGHT, FRONT, REAR, FLUID, SPEED, res.times)[0]
        errs.append(max(_relative(res.outputs[n], ref[n]) for n in RAW))
    assert errs[0] > 3 * errs[1] > 9 * errs[2]


# -- batches, statuses, progress, metrics ---------------------------------------------------

def test_batch_rows_equal_single_runs_and_statuses():
    car = HalfCar()
    f, r = _struts()
    undamped = Strut("k | b", {"k": 20000.0, "b": 100.0})
    # almost no damping: decays far slower than MAX_DECAY_TIME allows (test_transient.py)
    slow = Strut(LAYOUTS["S1"].network, {**LAYOUTS["S1"].front.as_dict(), "c": 1e-6})
    designs = [(Suspension.of(f, r), FluidParams(*FLUID)), (Suspension.of(slow, slow), None),
               (Suspension.of(undamped, undamped), None), (Suspension("S1"), None)]
    b = event_simulation_batch(car, designs, Bump(0.03, 0.5), SPEED, duration=0.4)
    assert isinstance(b, FluidEventBatch)
    # a given duration is the window: a slow design is simulated and valid over it
    assert b.status == ("ok", "ok", "unstable", "ok")
    assert np.all(np.isnan(b.values[2])) and np.all(np.isfinite(b.values[[0, 1, 3]]))
    for i in (0, 3):
        one = event_simulation(car, *designs[i], Bump(0.03, 0.5), SPEED, duration=0.4)
        assert np.array_equal(one.times, b.times)
        for k, name in enumerate(b.outputs):
            assert _relative(b.values[i, k], one.outputs[name]) < 1e-12
    m = event_metrics(b)
    assert np.all(np.isinf(m.peak[2])) and np.all(np.isfinite(m.peak[[0, 1, 3]]))
    auto = event_simulation_batch(car, designs, Bump(0.03, 0.5), SPEED)
    assert auto.status[1] == "slow"  # auto: it does not decay within MAX_DECAY_TIME
    with pytest.raises(UnstableDesignError, match="decays too slowly"):
        event_simulation(car, *designs[1], Bump(0.03, 0.5), SPEED)
    with pytest.raises(UnstableDesignError, match="stationary"):
        event_simulation(car, *designs[2], Bump(0.03, 0.5), SPEED, duration=0.6)


def test_progress_is_called_and_changes_nothing():
    f, r = _struts()
    calls = []
    a = event_simulation(HalfCar(), Suspension.of(f, r), FluidParams(*FLUID), BUMP, SPEED,
                         duration=0.3)
    b = event_simulation(HalfCar(), Suspension.of(f, r), FluidParams(*FLUID), BUMP, SPEED,
                         duration=0.3,
                         progress=lambda done, total: calls.append((done, total)))
    total = a.times.size - 1
    assert calls and calls[-1] == (total, total)
    assert all(x[0] < y[0] for x, y in zip(calls, calls[1:]))
    for name in a.outputs:
        assert np.array_equal(a.outputs[name], b.outputs[name])


# -- limits and hostile input ---------------------------------------------------------------

def test_time_estimate_is_reported_and_the_caller_refuses(monkeypatch):
    """Run policy is the caller's: the library reports its estimate through on_estimate
    and never refuses; the command line's refuser raises BudgetExceeded unless forced."""
    from lti.app.policy import BudgetExceeded, refuser

    design = Suspension.of(*_struts())
    monkeypatch.setattr(budget, "MAX_SECONDS", 1e-4)
    seen = []
    res = event_simulation(HalfCar(), design, None, BUMP, SPEED, duration=0.3,
                           on_estimate=seen.append)
    assert seen == [res.batch.estimate]
    assert res.batch.estimate.exceeded and res.batch.estimate.value > 0
    with pytest.raises(BudgetExceeded, match="force=True"):
        event_simulation(HalfCar(), design, None, BUMP, SPEED, duration=0.3,
                         on_estimate=refuser(False))
    event_simulation(HalfCar(), design, None, BUMP, SPEED, duration=0.3,
                     on_estimate=refuser(True))


def test_refusals_before_integrating():
    f, r = _struts()
    car = HalfCar()
    with pytest.raises(ValueError, match="MAX_STEPS"):
        event_simulation(car, Suspension.of(f, r), None, BUMP, SPEED, duration=1e5)
    with pytest.raises(ValueError, match="CONTACT_GAIN_MAX"):
        event_simulation(car, Suspension.of(f, r), None, BUMP, SPEED, duration=0.3,
                         travel_limit=0.03,
                         bump_stop_stiffness=1e9, dt=2e-3)
    assert CONTACT_GAIN_MAX < 1


@pytest.mark.parametrize("kwargs,error,match", [
    ({"speed": 0.0}, ValueError, "speed"),
    ({"speed": -3.0}, ValueError, "speed"),
    ({"speed": math.nan}, ValueError, "speed"),
    ({"speed": "8"}, TypeError, "speed"),
    ({"duration": -1.0}, ValueError, "duration"),
    ({"duration": 0.0}, ValueError, "duration"),
    ({"duration": "long"}, ValueError, "duration"),
    ({"dt": 0.0}, ValueError, "dt"),
    ({"dt": -1e-3}, ValueError, "dt"),
    ({"dt": "1e-3"}, TypeError, "dt"),
    ({"event": "bump"}, TypeError, "event"),
    ({"vehicle": "car"}, TypeError, "vehicle"),
    ({"suspension": "k | c"}, TypeError, "Suspension"),
    ({"fluid": 3.0}, TypeError, "fluid"),
    ({"weighted": "yes"}, TypeError, "weighted"),
    ({"point": 5.0}, ValueError, "point"),
    ({"unilateral": 1}, TypeError, "unilateral"),
    ({"travel_limit": -0.01}, ValueError, "travel_limit"),
    ({"bump_stop_stiffness": 0.0}, ValueError, "bump_stop_stiffness"),
    ({"bump_stop_stiffness": 1e12}, ValueError, "MAX_BUMP_STOP_STIFFNESS"),
    ({"veps": 0.0}, ValueError, "veps"),
    ({"on_estimate": 3}, TypeError, "on_estimate"),
    ({"progress": 3}, TypeError, "progress"),
])
def test_hostile_input(kwargs, error, match):
    f, r = _struts()
    args = {"vehicle": HalfCar(), "suspension": Suspension.of(f, r), "fluid": None, "event": BUMP,
            "speed": SPEED, "duration": 0.3, **kwargs}
    with pytest.raises(error, match=match):
        event_simulation(args.pop("vehicle"), args.pop("suspension"), args.pop("fluid"),
                         args.pop("event"), args.pop("speed"), **args)


@pytest.mark.parametrize("designs,error", [([], ValueError), ("S1", TypeError),
                                           ([(1, 2)], TypeError)])
def test_hostile_designs(designs, error):
    with pytest.raises(error, match="designs"):
        event_simulation_batch(HalfCar(), designs, BUMP, SPEED)
    with pytest.raises(TypeError, match="FluidEventBatch"):
        fluid_event_metrics("result")
