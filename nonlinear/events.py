"""Road events in the nonlinear simulator: fluid-inerter responses with a unilateral tyre
contact and bump stops (issue 17).

What is integrated
------------------
The input is the linear path's (:mod:`lti.transient`): at speed ``u`` the front wheel meets
``z(x0 + u t)`` and the rear wheel exactly ``z(x0 + u t - L)``, ``L`` the wheelbase, sampled
on :func:`lti.transient.event_grid`'s grid and linear between samples (a first-order hold,
the same interpolation and the same :data:`lti.transient.INPUT_TOL`); a full car's wheels on
``side`` meet it (:func:`lti.transient.side_inputs`: the left ones, the right ones or all
four), each with its own contact and bump stop.  The car starts at rest in its static
equilibrium.  The model is the simulator's (:mod:`nonlinear.simulator`):
the node-level model with the fluid inerters' ``c1 v|v| + f0 tanh(v/v_eps)`` (``c2`` in the
exact linear part), integrated by its ETD2 scheme with friction slope levels, the event
driving the road filters with exact coefficients
(:class:`~nonlinear.simulator.road_input.EventRoad`), plus the ISO 2631-1 weighting
filters as states (so ``body_acc_wk`` and
``point_acc_wk`` come out in time, as in the linear path), the unilateral tyre contact and
the optional bump stops (:mod:`nonlinear.simulator.contact`, where their laws, their
default stiffness and their step limit are documented).  With ideal inerters and no
lift-off or stop contact every force is zero and the scheme is the exact linear flow: the
run reproduces :func:`lti.transient.event_response` to rounding (measured in
``tests/test_nonlinear_events.py``).

The tyre load outputs are the load on the road minus the static load, ``max(0, W + d) - W
>= -W``: a wheel in the air carries ``-W``.  :attr:`FluidEventBatch.flights` gives every
flight (lift-off and landing times, interpolated between samples where ``W + d`` changes
sign, and the landing load: the largest tyre load on the road, static included, from the
landing to the next lift-off).  With ``unilateral=False`` the tyre is the linear model's
spring, and the flights are the intervals in which it pulls.

Time grid, duration and step
----------------------------
:func:`lti.transient.event_grid`'s rule (fine step to :data:`lti.transient.INPUT_TOL` on the
event, coarse steps where the road is level, ``duration="auto"``: until the slowest mode of
the linear part, vehicle and weighting filters with ``c2``, has decayed to
:data:`lti.transient.DECAY_FRACTION` after the rear wheel left the event), with every step
at most :data:`EVENT_STEP_MAX` (1 ms, or ``dt``): the nonlinear forces are explicit, and a
landing or a stop contact inside a step is a kink the scheme does not resolve.  Measured
against ``solve_ivp`` with three flights of each wheel, the outputs are then within 6e-4
of their peaks (below the 0.12 % within which the linear path samples a ringing peak,
:data:`lti.transient.SAMPLES_PER_PERIOD`), falling as the step squared (9e-5 at 0.5 ms,
:mod:`nonlinear.simulator.contact` gives the numbers).  A design whose linear
part does not decay within :data:`lti.transient.MAX_DECAY_TIME` is ``"slow"``: simulated
over the common run but left out of the automatic duration (:func:`event_simulation`
refuses it with ``duration="auto"``).

Cost
----
Before the run is started the grid's steps and memory are judged
(:data:`lti.transient.MAX_STEPS`, :data:`lti.transient.MAX_MEMORY`); then the run's own first
chunks are timed (:func:`nonlinear.simulator.cost.timed_chunks`, about 0.1 s) and a run
reported to ``on_estimate(estimate)`` (an :class:`lti.budget.Estimate`) before the run goes
on: the caller decides (the command line refuses beyond :data:`lti.budget.MAX_SECONDS`
unless forced, ``lti.app.policy.refuser``).
``progress(done_steps, total_steps)`` is called after every chunk and changes no number.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from lti import budget
from lti._validate import positive_finite
from lti.comfort import check_point
from lti.errors import InputError, InputTypeError
from lti.event_metrics import (
    EventMetrics,
    EventResult,
    EventRow,
    event,
    event_metrics,
    static_wheel_loads,
)
from lti.events import RoadEvent
from lti.full_car import FullCar
from lti.norm import UnstableDesignError, flag
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.transient import (
    DECAY_FRACTION,
    MAX_DECAY_TIME,
    SAMPLES_PER_PERIOD,
    EventBatch,
    EventResponse,
    event_grid,
    mode_summary,
    side_inputs,
)
from lti.vehicle import HalfCar

from .asymmetric_damper import check_ratio
from .fluid_inerter import DEFAULT_F0, DEFAULT_VEPS, FLUID_SETS
from .model import half_car_only
from .simulator.case import Case
from .simulator.contact import (
    CONTACT_GAIN_MAX,
    DEFAULT_BUMP_STOP_STIFFNESS,
    MAX_BUMP_STOP_STIFFNESS,
    ContactLaw,
    event_system,
    wheel_names,
)
from .simulator.cost import CHUNK_SECONDS, CHUNK_STEPS, WARM_STEPS, timed_chunks
from .simulator.event_run import EventRun
from .simulator.step_limits import check_stationary

if TYPE_CHECKING:  # pragma: no cover - for type checkers only (event_fluid imports it lazily)
    from .linearise import FluidFromB

__all__ = ["event_fluid", "fluid_text", "Flight", "FluidEventBatch", "FluidEventResponse",
           "event_simulation_batch", "event_simulation", "fluid_event_metrics",
           "EVENT_STEP_MAX", "EVENT_ROAD", "DEFAULT_BUMP_STOP_STIFFNESS"]

#: Largest step of an event run, s (module docstring; the tests measure its accuracy).
EVENT_STEP_MAX = 1e-3
#: The road whose filter the event drives: only its pole and gain enter (any road gives
#: the same response; ISO 8608 grade A).
EVENT_ROAD = Road.iso("A")


@dataclass(frozen=True)
class Flight:
    """One flight of a wheel.

    Attributes
    ----------
    wheel : str
        ``"front"`` or ``"rear"``, or a full car's corner (``"fl"`` ... ``"rr"``).
    lift_off, landing : float
        s; ``landing`` is inf if the wheel is still in the air when the run ends.
    landing_load : float
        Largest load on the road (static included), N, from the landing to the next lift-off
        or the end; nan without a landing.
    """

    wheel: str
    lift_off: float
    landing: float
    landing_load: float

    @property
    def duration(self) -> float:
        """Time in the air, s (inf if it has not landed)."""
        return self.landing - self.lift_off


@dataclass(frozen=True, eq=False)
class FluidEventBatch(EventBatch):
    """Nonlinear time responses of a batch of designs to one event.

    An :class:`lti.transient.EventBatch`, so :func:`lti.event_metrics.event_metrics` takes
    it (and :func:`fluid_event_metrics` with the flights); :func:`event_simulation_batch`
    returns it.

    Attributes
    ----------
    times : ndarray, shape (K,)
        Sample times, s.
    outputs : tuple of str
        Output names (:data:`lti.model.OUTPUTS`, then the weighted ones if asked).
    values : ndarray, shape (N, p, K)
        SI units (:attr:`units`); NaN rows for unstable designs.
    status : tuple of str
        Per design ``"ok"``, ``"slow"`` or ``"unstable"`` (:func:`event_simulation_batch`).
    decay_time : ndarray, shape (N,)
        Decay time of the linear part after the event, s; inf if it does not decay.
    grid : lti.transient.EventGrid
        The grid the run used (steps, road inputs).
    vehicle : HalfCar, optional
        The car of the run (its static wheel loads for :mod:`lti.event_metrics`).
    flights : tuple
        Per design, the tuple of its :class:`Flight` in time order.
    air_time : ndarray, shape (N, w)
        Time in the air of each wheel (:attr:`law`'s ``wheels``: the front and the rear
        one, or a full car's four corners), s (up to the end of the run).
    landing_load : ndarray, shape (N, w)
        Largest landing load of each wheel, N (nan without a landing).
    bump_stop_force : ndarray, shape (N, w)
        Largest bump-stop force of each strut, N.
    bump_stop_time : ndarray, shape (N, w)
        Time on the bump stop, s.
    contact_gain : ndarray, shape (N, 2 w)
        Explicit loop gain of each contact port
        (:attr:`~nonlinear.simulator.contact.ContactLaw.ports`) at the largest step (at most
        :data:`~nonlinear.simulator.contact.CONTACT_GAIN_MAX`).
    explicit_gain : ndarray, shape (N,)
        Largest loop gain of the explicit quadratic damping met.
    law : ContactLaw
        The force laws of the contact ports (tyre and bump stops) of the run.
    estimate : lti.budget.Estimate
        The wall time estimated before the run went on.
    window : float, optional
        End of the measurement period of the metrics, s (None: the run's end).
    extrema : None
        The samples' extrema are taken (the scheme is not exact between samples).
    at_window : None
        The outputs at ``window`` are interpolated linearly between samples.
    """

    flights: tuple
    air_time: np.ndarray
    landing_load: np.ndarray
    bump_stop_force: np.ndarray
    bump_stop_time: np.ndarray
    contact_gain: np.ndarray
    explicit_gain: np.ndarray
    law: ContactLaw
    estimate: budget.Estimate


@dataclass(frozen=True, eq=False)
class FluidEventResponse(EventResponse):
    """The nonlinear time response of one design to one event (SI units).

    An :class:`lti.transient.EventResponse` whose ``batch`` is a :class:`FluidEventBatch`;
    :func:`event_simulation` returns it.

    Attributes
    ----------
    times : ndarray, shape (K,)
        Sample times, s.
    outputs : Mapping[str, ndarray]
        Output name -> values at ``times`` (:attr:`units`).
    units : Mapping[str, str]
        Output name -> its SI unit.
    batch : FluidEventBatch
        The same run as a batch of one design (for :func:`fluid_event_metrics`).
    flights : tuple of Flight
        The wheels' flights in time order.
    air_time : ndarray, shape (w,)
        s, each wheel (the front and the rear one, or a full car's four).
    landing_load : ndarray, shape (w,)
        N (nan without a landing).
    """

    flights: tuple
    air_time: np.ndarray
    landing_load: np.ndarray


def _intervals(t: np.ndarray, g: np.ndarray) -> list[tuple[float, float, int, int]]:
    """``(start, end, k_start, k_end)`` of every interval where ``g < 0``: the crossings
    interpolated linearly between samples (end inf if it lasts to the end); ``k_*`` the
    first sample inside and the first sample after."""
    neg = g < 0
    edges = np.flatnonzero(np.diff(neg.astype(np.int8)))
    starts = list(edges[~neg[edges]] + 1)
    ends = list(edges[neg[edges]] + 1)
    if neg[0]:
        starts.insert(0, 0)
    out = []
    for k0 in starts:
        k1 = next((k for k in ends if k > k0), None)

        def cross(k):  # between samples k - 1 and k
            return t[k - 1] + (t[k] - t[k - 1]) * g[k - 1] / (g[k - 1] - g[k])

        start = cross(k0) if k0 > 0 else t[0]
        out.append((start, cross(k1) if k1 is not None else math.inf, k0,
                    k1 if k1 is not None else t.size))
    return out


def _flights(t, gap, load, wheels) -> tuple:
    """The flights of a design: ``gap`` (w, K) ``W + d``, ``load`` (w, K) the load on the
    road (static included), per wheel of ``wheels``."""
    out = []
    for w, wheel in enumerate(wheels):
        spans = _intervals(t, gap[w])
        for i, (start, end, _, k1) in enumerate(spans):
            nxt = spans[i + 1][2] if i + 1 < len(spans) else t.size
            landing = float(load[w, k1:nxt].max()) if k1 < nxt else math.nan
            out.append(Flight(wheel, float(start), float(end), landing))
    return tuple(sorted(out, key=lambda f: f.lift_off))


def _engaged_time(t, g) -> float:
    """Total time with ``g < 0`` (crossings interpolated), s."""
    return float(sum(min(end, t[-1]) - start for start, end, _, _ in _intervals(t, g)))


def _designs(designs) -> list:
    """The ``(Suspension, fluid)`` pairs, checked."""
    if isinstance(designs, (str, bytes)) or not isinstance(designs, Sequence):
        raise InputTypeError(f"designs must be a sequence of (Suspension, fluid) pairs, got "
                             f"{designs!r}"[:300])
    if not designs:
        raise InputError("designs must hold at least one (Suspension, fluid) pair")
    out = []
    for i, d in enumerate(designs):
        if not (isinstance(d, tuple) and len(d) == 2 and isinstance(d[0], Suspension)
                and d[0].single):
            raise InputTypeError(f"designs[{i}] must be a (Suspension, fluid) pair of one "
                                 f"design, got {d!r}"[:300])
        out.append(d)
    return out


def _law(vehicle: HalfCar, unilateral, travel_limit, stiffness) -> ContactLaw:
    unilateral = flag("unilateral", unilateral)
    if travel_limit is not None:
        travel_limit = positive_finite("travel_limit", travel_limit)
    stiffness = positive_finite("bump_stop_stiffness", stiffness)
    if stiffness > MAX_BUMP_STOP_STIFFNESS:
        raise InputError(f"bump_stop_stiffness must be at most MAX_BUMP_STOP_STIFFNESS = "
                         f"{MAX_BUMP_STOP_STIFFNESS:g} N/m (stiffer is a rigid limit), got "
                         f"{stiffness!r}")
    return ContactLaw(static_wheel_loads(vehicle), unilateral, travel_limit, stiffness,
                      wheel_names(vehicle))


def _grid(event, speed, vehicle, duration, dt, decay, ring, width):
    """The event grid with every step at most ``dt`` (default :data:`EVENT_STEP_MAX`)."""
    cap = EVENT_STEP_MAX if dt is None else dt
    ring = max(ring, 2 * math.pi / (SAMPLES_PER_PERIOD * cap) * (1 + 1e-12))
    return event_grid(event, speed, vehicle.wheelbase, duration=duration, decay=decay,
                      ring=ring, width=width)


def _refuse_gains(run: EventRun, labels) -> np.ndarray:
    gains = run.contact_gains()
    if gains.max(initial=0.0) > CONTACT_GAIN_MAX:
        b, p = np.unravel_index(np.argmax(gains), gains.shape)
        raise InputError(f"the explicit {run.law.ports[p]} force is too stiff for the step "
                         f"{max(run.steps):.3g} s in design {labels[b]!r}: its loop gain "
                         f"|Cv G0| * slope is {gains[b, p]:.3g} > CONTACT_GAIN_MAX = "
                         f"{CONTACT_GAIN_MAX:g}; give a smaller dt or a softer bump stop")
    return gains


def _measure(run: EventRun, started: float, progress, on_estimate) -> budget.Estimate:
    """Time the run's first chunks (they are part of the run) and report the estimate."""
    t = time.perf_counter()
    run.advance(min(WARM_STEPS, run.total_steps), progress)
    warm = max(time.perf_counter() - t - run.level_seconds, 0.0) / max(run.step, 1)
    run.chunk_steps = int(min(CHUNK_STEPS, max(1, CHUNK_SECONDS / max(warm, 1e-9))))
    per_step = timed_chunks(run, run.chunk_steps, progress)
    per_step = warm if math.isnan(per_step) else per_step
    seconds = time.perf_counter() - started + (run.total_steps - run.step) * per_step
    est = budget.Estimate(
        what=f"this event simulation ({len(run.labels)} design(s), {run.total_steps} steps)",
        value=seconds, limit=budget.MAX_SECONDS,
        basis=f"measured {per_step * 1e6:.3g} us per step on its first chunks")
    if on_estimate is not None:
        on_estimate(est)
    return est


def _check_progress(progress) -> None:
    if progress is not None and not callable(progress):
        raise InputTypeError(f"progress must be a callable progress(done_steps, total_steps) or "
                        f"None, got {progress!r}"[:300])


def event_simulation_batch(vehicle: HalfCar, designs: Sequence[tuple[Suspension, object]],
                           event: RoadEvent, speed: float, *, weighted: bool = False,
                           point: float | None = None, duration: float | str = "auto",
                           window: float | None = None,
                           dt: float | None = None, unilateral: bool = True,
                           travel_limit: float | None = None,
                           bump_stop_stiffness: float = DEFAULT_BUMP_STOP_STIFFNESS,
                           veps: float = DEFAULT_VEPS, damper_asymmetry: float = 1.0,
                           on_estimate: Callable[[budget.Estimate], object] | None = None,
                           progress: Callable[[int, int], object] | None = None,
                           side: str = "both") -> FluidEventBatch:
    """Nonlinear time responses of many designs to one road event, on one common grid.

    Parameters
    ----------
    vehicle : HalfCar or lti.full_car.FullCar
        The vehicle (its static loads set the tyre contact: each wheel's, a full car's four
        with a contact and a bump stop each).
    designs : sequence of (Suspension, fluid)
        Each design (one :class:`lti.suspension.Suspension`) and its fluid inerters (as for
        :class:`nonlinear.simulator.Case`: None or ``"ideal"``, a FluidParams for every
        inerter, or a dict ``{(axle, inerter name): FluidParams}``).
    event : lti.events.RoadEvent
        The road event (bump, pothole, ...) met by the front wheel, then the rear.
    speed : float
        Vehicle speed, m/s.
    weighted : bool, default False
        Also the ISO 2631-1 weighted accelerations (``body_acc_wk``, ``pitch_acc_we``).
    point : float, optional
        Body point ``x`` m ahead of the CG for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float, default "auto"
        Run length, s; ``"auto"`` until the slowest mode has decayed (module docstring).
    window : float, optional
        End of the measurement period of the metrics, s
        (:attr:`lti.transient.EventBatch.window`; at most the run's length); default the
        run's end.
    dt : float, optional
        Largest step, s; default :data:`EVENT_STEP_MAX` (the fine step on the event follows
        the input rule and may be shorter; :data:`lti.transient.STEP_MAX` bounds every
        step).
    unilateral : bool, default True
        The tyre only pushes (default); False: the linear model's bilateral tyre.
    travel_limit : float, optional
        Compression from the static position at which the bump stops engage, m (None: no
        bump stops).
    bump_stop_stiffness : float, default DEFAULT_BUMP_STOP_STIFFNESS
        Bump-stop stiffness, N/m (:mod:`nonlinear.simulator.contact` states the default).
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity of ``f0 tanh(v/veps)``, m/s.
    damper_asymmetry : float, default 1.0
        Rebound/bump ratio of every damper at the same mean coefficient
        (:mod:`nonlinear.asymmetric_damper`, :class:`nonlinear.simulator.Case`); 1: the
        linear damper, bit-identical to a run without it.
    on_estimate : callable, optional
        ``on_estimate(estimate)`` with the wall time estimated from the first chunks
        (:class:`lti.budget.Estimate`), before the run goes on; it may raise to stop it.
    progress : callable, optional
        ``progress(done_steps, total_steps)`` after every chunk.
    side : {"both", "left", "right"}, default "both"
        A full car's wheels that meet the event (:func:`lti.transient.side_inputs`; the
        others stay on level road); a half car takes ``"both"`` only.

    Returns
    -------
    FluidEventBatch
        ``status`` per design ``"ok"``, ``"slow"`` (its linear part decays slower than
        :data:`lti.transient.MAX_DECAY_TIME`, or not at all but the nonlinear damping
        dissipates it: simulated, left out of the automatic duration) or ``"unstable"``
        (no stationary response, :func:`nonlinear.simulator.step_limits.check_stationary`:
        not simulated, NaN rows).

    Raises
    ------
    TypeError, ValueError
        A wrong argument, a grid beyond :data:`lti.transient.MAX_STEPS` or
        :data:`~lti.transient.MAX_MEMORY`, or a step beyond a step limit.
    """
    return _batch(vehicle, designs, event, speed, weighted=weighted, point=point,
                  duration=duration, window=window, dt=dt, unilateral=unilateral,
                  travel_limit=travel_limit,
                  bump_stop_stiffness=bump_stop_stiffness, veps=veps,
                  damper_asymmetry=damper_asymmetry, on_estimate=on_estimate,
                  progress=progress, single=False, side=side)


def _systems(cases: list, weighted: bool, point, single: bool, auto: bool):
    """Per design: status, event system (None if unstable), decay time (s) and fastest
    ringing ``|lambda|`` (1/s) of the linear part; ``single`` refuses a design that is not
    ``"ok"`` (with ``auto`` a slow one) before anything is integrated."""
    N = len(cases)
    status, systems = ["ok"] * N, [None] * N  # type: list[str], list
    decay, ring = np.full(N, math.inf), np.zeros(N)
    for i, c in enumerate(cases):
        try:
            check_stationary(c)
        except UnstableDesignError:
            if single:
                raise
            status[i] = "unstable"
            continue
        systems[i] = event_system(c, weighted, point)
        st, dec, rg = mode_summary(systems[i].linear_A[None])
        decay[i], ring[i] = dec[0], rg[0]
        if not st[0] or (auto and dec[0] > MAX_DECAY_TIME):  # a given duration is the window
            status[i] = "slow"
            if single and auto:
                raise UnstableDesignError(
                    f"the design's linear part decays too slowly for duration='auto': it "
                    f"needs {dec[0]:.3g} s after the event to fall to DECAY_FRACTION = "
                    f"{DECAY_FRACTION:g}; at most MAX_DECAY_TIME = {MAX_DECAY_TIME:g} s (give "
                    "the duration in seconds)")
    return status, systems, decay, ring


def _summaries(run: EventRun, names, law: ContactLaw) -> dict:
    """Flights, air times, landing loads and bump-stop figures of a finished run."""
    t, W, wheels = run.grid.times, law.static_load, law.wheels
    n = len(wheels)
    rows = [names.index(f"tire_load_{w}") for w in wheels]
    out: dict[str, list] = {"flights": [], "air_time": [], "landing_load": [],
                            "bump_stop_force": [], "bump_stop_time": []}
    for j in range(run.values.shape[0]):
        fl = _flights(t, W[:, None] + run.ports[j, :n], W[:, None] + run.values[j, rows],
                      wheels)
        out["flights"].append(fl)
        out["air_time"].append([sum(min(f.landing, t[-1]) - f.lift_off for f in fl
                                    if f.wheel == w) for w in wheels])
        out["landing_load"].append([max((f.landing_load for f in fl if f.wheel == w
                                         and not math.isnan(f.landing_load)),
                                        default=math.nan) for w in wheels])
        out["bump_stop_force"].append(law.forces(run.ports[j].T).T[n:].max(axis=1))
        out["bump_stop_time"].append(
            [_engaged_time(t, run.ports[j, n + w] + law.travel_limit) for w in range(n)]
            if law.travel_limit is not None else [0.0] * n)
    return out


def _batch(vehicle, designs, event, speed, *, weighted, point, duration, window, dt,
           unilateral, travel_limit, bump_stop_stiffness, veps, damper_asymmetry, on_estimate,
           progress, single: bool, side: str = "both") -> FluidEventBatch:
    """:func:`event_simulation_batch`; ``single`` refuses a design that is not ``"ok"``
    before integrating (:func:`event_simulation`)."""
    started = time.perf_counter()
    if getattr(vehicle, "kind", None) == "quarter":
        half_car_only(vehicle)
    if not isinstance(vehicle, (HalfCar, FullCar)):
        raise InputTypeError(f"vehicle must be a HalfCar or a FullCar, got {vehicle!r}"[:300])
    vehicle = cast(HalfCar, vehicle)  # the vehicle protocol every model keeps (a FullCar too)
    S = side_inputs(vehicle, side)  # a full car's wheels that meet the event
    if not isinstance(event, RoadEvent):
        raise InputTypeError(f"event must be a RoadEvent (Bump, Step, ... of lti.events), got "
                        f"{event!r}"[:300])
    designs = _designs(designs)
    weighted = flag("weighted", weighted)
    if on_estimate is not None and not callable(on_estimate):
        raise InputTypeError(f"on_estimate must be a callable or None, got {on_estimate!r}"
                             [:300])
    point = check_point(vehicle, point)
    dt = None if dt is None else positive_finite("dt", dt)
    law = _law(vehicle, unilateral, travel_limit, bump_stop_stiffness)
    veps = positive_finite("veps", veps)
    window = None if window is None else positive_finite("window", window)
    _check_progress(progress)
    road = Scenario(EVENT_ROAD, speed, vehicle=vehicle, independent=True)
    cases = [Case(road, s, fluid, label=f"design {i}", damper_asymmetry=damper_asymmetry)
             for i, (s, fluid) in enumerate(designs)]
    status, systems, decay, ring = _systems(cases, weighted, point, single,
                                            isinstance(duration, str))
    live = [i for i, s in enumerate(status) if s != "unstable"]
    ok = [i for i in live if status[i] == "ok"]
    names = (systems[live[0]] if live else event_system(cases[0], weighted, point)).names
    width = sum(2 * systems[i].system.A.shape[0] + len(names) + 4 for i in live)
    grid = _grid(event, speed, vehicle, duration, dt, float(decay[ok].max()) if ok else 0.0,
                 float(ring[live].max()) if live else 0.0, max(width, 1))
    if window is not None and window > grid.times[-1] * (1 + 1e-12):
        raise InputError(f"window must lie within the run: at most {grid.times[-1]:g} s, got "
                         f"{window!r}")
    N, K, w = len(cases), grid.times.size, len(law.wheels)
    values = np.full((N, len(names), K), np.nan)
    per: dict[str, Any] = {"flights": [()] * N, **{k: np.full((N, w), np.nan) for k in
                                   ("air_time", "landing_load", "bump_stop_force",
                                    "bump_stop_time")}}
    gains, qgain = np.full((N, 2 * w), np.nan), np.full(N, np.nan)
    est = budget.Estimate("this event simulation (no design to simulate)", 0.0)
    if live:
        run = EventRun([cases[i] for i in live], [systems[i] for i in live], grid, law, veps,
                       inputs=None if S is None else grid.inputs @ S.T)
        gains[live] = _refuse_gains(run, [cases[i].label for i in live])
        why = run.asymmetry_refusal()
        if why:
            raise InputError(why)
        est = _measure(run, started, progress, on_estimate)
        run.advance(run.total_steps, progress)
        values[live], qgain[live] = run.values, run.quadratic_gain()
        for key, rows in _summaries(run, names, law).items():
            for j, i in enumerate(live):
                per[key][i] = rows[j]
    return FluidEventBatch(times=grid.times, outputs=tuple(names), values=values,
                           status=tuple(status), decay_time=decay, grid=grid,
                           flights=tuple(per["flights"]), air_time=per["air_time"],
                           landing_load=per["landing_load"],
                           bump_stop_force=per["bump_stop_force"],
                           bump_stop_time=per["bump_stop_time"], contact_gain=gains,
                           explicit_gain=qgain, law=law, estimate=est, window=window,
                           vehicle=vehicle)


def event_simulation(vehicle: HalfCar, suspension: Suspension, fluid: object, event: RoadEvent,
                     speed: float, *, weighted: bool = False, point: float | None = None,
                     duration: float | str = "auto", window: float | None = None,
                     dt: float | None = None,
                     unilateral: bool = True, travel_limit: float | None = None,
                     bump_stop_stiffness: float = DEFAULT_BUMP_STOP_STIFFNESS,
                     veps: float = DEFAULT_VEPS, damper_asymmetry: float = 1.0,
                     on_estimate: Callable[[budget.Estimate], object] | None = None,
                     progress: Callable[[int, int], object] | None = None,
                     side: str = "both") -> FluidEventResponse:
    """Nonlinear time response of one design to a road event (fluid inerters, if any).

    A network without an inerter has no fluid device: only the one-sided tyre contact (and
    the bump stops) are nonlinear.

    :func:`event_simulation_batch` with one design; the parameters are its parameters.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension
        One design (:class:`lti.suspension.Suspension`).
    fluid : None, "ideal", FluidParams or dict
        The fluid inerters, as for :class:`nonlinear.simulator.Case`.
    event : lti.events.RoadEvent
        The road event.
    speed : float
        Vehicle speed, m/s.
    weighted : bool, default False
        Also the ISO 2631-1 weighted accelerations.
    point : float, optional
        Body point, m ahead of the CG, for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float, default "auto"
        Run length, s.
    window : float, optional
        End of the measurement period of the metrics, s; default the run's end.
    dt : float, optional
        Largest step, s; default :data:`EVENT_STEP_MAX`.
    unilateral : bool, default True
        The tyre only pushes; False: the linear model's bilateral tyre.
    travel_limit : float, optional
        Compression from the static position at which the bump stops engage, m (None: no
        bump stops).
    bump_stop_stiffness : float, default DEFAULT_BUMP_STOP_STIFFNESS
        Bump-stop stiffness, N/m.
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity, m/s.
    damper_asymmetry : float, default 1.0
        Rebound/bump ratio of every damper at the same mean coefficient
        (:mod:`nonlinear.asymmetric_damper`, :class:`nonlinear.simulator.Case`); 1: the
        linear damper, bit-identical to a run without it.
    on_estimate : callable, optional
        ``on_estimate(estimate)`` before the run goes on (:func:`event_simulation_batch`).
    progress : callable, optional
        ``progress(done_steps, total_steps)`` after every chunk.
    side : {"both", "left", "right"}, default "both"
        A full car's wheels that meet the event, as for :func:`event_simulation_batch`.

    Returns
    -------
    FluidEventResponse
        The outputs in time, the flights, air times and landing loads.

    Raises
    ------
    UnstableDesignError
        A design without a stationary response, or (with ``duration="auto"``) one whose
        linear part does not decay within :data:`lti.transient.MAX_DECAY_TIME`.
    TypeError, ValueError
        As for :func:`event_simulation_batch`.

    Examples
    --------
    The paper's S1 with the Table 4 devices over a 5 cm bump at 10 m/s: both wheels lift
    off.

    >>> from lti.events import Bump
    >>> from lti.suspension import Suspension
    >>> from lti.vehicle import HalfCar
    >>> from nonlinear.events import event_simulation
    >>> from nonlinear.fluid_inerter import fluid_for
    >>> s1 = Suspension("S1")
    >>> fluid = fluid_for(s1, "table4")
    >>> r = event_simulation(HalfCar(), s1, fluid, Bump(0.05, 0.5), 10.0)
    >>> [(f.wheel, round(f.duration, 3)) for f in r.flights]  # s in the air
    [('front', 0.04), ('rear', 0.052)]
    """
    b = _batch(vehicle, [(suspension, fluid)], event, speed, weighted=weighted, point=point,
               duration=duration, window=window, dt=dt, unilateral=unilateral,
               travel_limit=travel_limit,
               bump_stop_stiffness=bump_stop_stiffness, veps=veps,
               damper_asymmetry=damper_asymmetry, on_estimate=on_estimate,
               progress=progress, single=True, side=side)
    out = MappingProxyType({n: b.values[0, i] for i, n in enumerate(b.outputs)})
    return FluidEventResponse(times=b.times, outputs=out, units=b.units, batch=b,
                              flights=b.flights[0], air_time=b.air_time[0],
                              landing_load=b.landing_load[0])


def fluid_event_metrics(result: FluidEventBatch | FluidEventResponse,
                        **options: Any) -> EventMetrics:
    """Compute the event metrics of a nonlinear run, with the lift-off from its flights.

    :func:`lti.event_metrics.event_metrics` on the run's batch.

    The tyre load outputs of a unilateral run never fall below minus the static load (a
    wheel in the air carries ``-W``), so the lift-off is taken from the flights (any time
    in the air), and ``linear_valid`` says whether the linear model would have described
    the run (no flight and no bump-stop contact).

    Parameters
    ----------
    result : FluidEventBatch or FluidEventResponse
        The nonlinear run (it carries its vehicle).
    **options : dict, optional
        Keywords of :func:`~lti.event_metrics.event_metrics` (``travel_limit``,
        ``settle_outputs``, ``settle_fraction``, ``mtvv_window``).

    Returns
    -------
    lti.event_metrics.EventMetrics
        The metrics, with ``lift_off`` (N, w), each wheel's, from the flights and
        ``linear_valid``; for a FluidEventResponse one design's
        (:meth:`~lti.event_metrics.EventMetrics.design`).

    Raises
    ------
    TypeError
        If ``result`` is not a FluidEventBatch or FluidEventResponse.
    """
    batch = result.batch if isinstance(result, FluidEventResponse) else result
    if not isinstance(batch, FluidEventBatch):
        raise InputTypeError(f"result must be a FluidEventBatch or FluidEventResponse, got "
                        f"{result!r}"[:300])
    m = event_metrics(batch, **options)
    lift = np.nan_to_num(batch.air_time, nan=0.0) > 0
    lift &= m.valid[:, None]
    m = replace(m, lift_off=lift,
                linear_valid=m.valid & ~lift.any(axis=1) & ~m.bump_stop.any(axis=1))
    return m.design(0) if isinstance(result, FluidEventResponse) else m


def fluid_text(fluid: FluidFromB) -> str:
    """The command line's fluid text of a :class:`nonlinear.linearise.FluidFromB`.

    Parameters
    ----------
    fluid : FluidFromB
        The fluid inerters' specification.

    Returns
    -------
    str
        Its device set (``fluid.mode``, e.g. ``"geometry"``), or the values it fixes,
        ``c1=..,c2=..,f0=..`` (N s^2/m^2, N s/m, N), prefixed by ``mode:`` for a set other
        than ``geometry``.
    """
    given = [f"{k}={getattr(fluid, k):g}" for k in ("c1", "c2") if getattr(fluid, k) is not None]
    if fluid.f0 != DEFAULT_F0:
        given.append(f"f0={fluid.f0:g}")
    if not given:
        return fluid.mode
    return ",".join(given) if fluid.mode == "geometry" else f"{fluid.mode}:{','.join(given)}"


def event_fluid(designs: Suspension | Sequence[Suspension] | Mapping[str, Suspension],
                scenario: Scenario, fluid: FluidFromB | str = "geometry", *,
                travel_limit: float | None = None, damper_asymmetry: float = 1.0,
                on_estimate: Callable[[budget.Estimate], object] | None = None,
                progress: Callable[[int, int], object] | None = None) -> EventResult:
    """:func:`lti.event_metrics.event`, and every design also by the nonlinear simulator.

    Each design on each car over each event, after its ideal row: the simulator
    (:func:`event_simulation`, one-sided tyre contact, a bump stop at ``travel_limit``) over
    the event's measurement period, model ``"fluid"`` with its fluid inerters, ``"contact"``
    for a network without an inerter (no fluid device, the contact alone).

    Parameters
    ----------
    designs : Suspension, sequence of Suspension or mapping str -> Suspension
        As for :func:`lti.event_metrics.event`.
    scenario : Scenario
        Its events, cars and point.
    fluid : FluidFromB or str, default "geometry"
        The fluid inerters (:class:`nonlinear.linearise.FluidFromB`, or a device set of
        :data:`nonlinear.fluid_inerter.FLUID_SETS`).
    travel_limit : float, optional
        Strut compression at the bump stop, m (a stiff stop in the simulation).
    damper_asymmetry : float, default 1.0
        Rebound/bump ratio of every damper in the simulated rows
        (:mod:`nonlinear.asymmetric_damper`; the ideal rows keep the linear damper); each
        simulated row's ``extra`` then holds it.  A design without a damper is refused.
    on_estimate : callable, optional
        ``on_estimate(estimate)`` before each simulation goes on (:func:`event_simulation`).
    progress : callable, optional
        ``progress(done_steps, total_steps)`` after every chunk.

    Returns
    -------
    EventResult
        The ideal rows, each followed by its simulated row.
    """
    from .linearise import FluidFromB  # lazy: the fluid spec only here

    damper_asymmetry = check_ratio(damper_asymmetry)
    if getattr(scenario, "car", "half") == "quarter":  # its one wheel: not built
        half_car_only(scenario.vehicle)
    spec = FluidFromB(fluid) if isinstance(fluid, str) else fluid
    if not isinstance(spec, FluidFromB):
        raise InputTypeError(f"fluid must be a FluidFromB or one of "
                             f"{', '.join(FLUID_SETS)}, got {fluid!r}"[:300])
    ideal = event(designs, scenario, travel_limit=travel_limit)
    rows = []
    for row in ideal.rows:
        s = row.suspension
        case, car = scenario.events[row.event], scenario.loads[row.car].vehicle
        has = bool(s.front.network.inerters or s.rear.network.inerters)
        res = event_simulation(car, s, spec.for_design(s) if has else None,
                               case.event, case.speed, weighted=True, point=scenario.point,
                               duration=case.duration, window=case.duration,
                               travel_limit=ideal.travel_limit,
                               damper_asymmetry=damper_asymmetry, on_estimate=on_estimate,
                               progress=progress, side=getattr(case, "side", "both"))
        m = fluid_event_metrics(res, travel_limit=ideal.travel_limit)
        wheels = wheel_names(car)
        extra: dict[str, Any] = {
            "air_time": {ax: float(t) for ax, t in zip(wheels, res.air_time)},
            "landing_load": {ax: float(x) for ax, x in zip(wheels, res.landing_load)}}
        if damper_asymmetry != 1:
            extra["damper_asymmetry"] = float(damper_asymmetry)
        rows += [row, EventRow(row.label, s, row.car, row.event, "fluid" if has else "contact",
                               m.to_dict(), res.times, dict(res.outputs), extra)]
    return replace(ideal, rows=tuple(rows), fluid=fluid_text(spec))
