"""Exact linear time responses of half-car designs to road events (issue 17).

The model and the input
-----------------------
``x' = A x + E w(t)``, ``y = C x + D w(t)`` with the road elevations ``w = [z_f, z_r]``
(m) of :mod:`lti.model` (the arrays of :func:`lti.norm.design_arrays`, optionally with the
ISO 2631-1 filters of :func:`lti.comfort.append_weighted` appended as states, so the
weighted accelerations are as exact in time as the plain ones).  At speed ``u`` the front
wheel meets ``z_f(t) = z(x0 + u t)`` and the rear wheel ``z_r(t) = z(x0 + u t - L)``, ``x0``
the start of the event's extent and ``L`` the wheelbase; both are evaluated exactly at every
sample time (no rounding of the delay to a whole number of samples).  The state starts at
rest: static equilibrium, zero deviation.

Discretisation: first-order hold, exact
---------------------------------------
Over a step of length ``h`` the input is taken as linear between its samples, and the state
is advanced exactly for that input::

    expm([[A, E, 0], [0, 0, I], [0, 0, 0]] h) = [[Phi, G0, G1], [0, I, h I], [0, 0, I]]
    x_{k+1} = Phi x_k + G0 w_k + G1 (w_{k+1} - w_k) / h

(no Euler step; fast modes are integrated exactly at any step).  The only approximation is
the linear interpolation of the input between samples.

The time grid and its rule (:func:`event_grid`)
-----------------------------------------------
* While a wheel is on the event (front: ``0 <= t <= T_e``, rear: ``tau <= t <= tau + T_e``,
  ``T_e`` = extent / ``u``, ``tau = L/u``) the fine step ``h_e`` is used.  It starts at
  ``min(T_e / 16, h_ring, STEP_MAX)`` and is halved until the input's interpolation error
  ``|z - z_lin|`` on each wheel's window (at every kink and at three points inside every
  interval) is at most :data:`INPUT_TOL` (1e-4) of the event's height.  The output error
  is the response to that interpolation error, ``|dy| <= ||g||_1 max|z - z_lin|`` for the
  impulse response ``g`` of the strictly proper part (the feed-through ``D w`` is exact at
  the samples), so it is of the same relative size or smaller: a smooth bump takes 256
  steps per wheel (``pi^2/4 (h/T_e)^2 <= 1e-4``), a ramp's slope kinks 4096
  (``h/(4 T_e) <= 1e-4``).  ``tests/test_transient.py`` halves the step and measures the
  change.
* Elsewhere the input is constant, so any step is exact; the coarse step
  ``h_c = 2^j h_e <= min(h_ring, STEP_MAX)`` only has to sample the outputs: ``h_ring =
  2 pi / (SAMPLES_PER_PERIOD |lambda|)`` for the fastest mode with damping ratio at most
  :data:`ZETA_RING` (the modes that ring on after the event), so a ringing peak is sampled
  within ``1 - cos(pi / 64) = 0.12 %``.  Its matrices are the fine ones squared ``j``
  times: one batched ``expm`` per group of designs.

Duration, decay and refusals
----------------------------
``duration="auto"`` runs until the rear wheel has left the event and then for
``max(MIN_TAIL, ln(1 / DECAY_FRACTION) / s)`` more, where ``-s`` is the real part of the
slowest eigenvalue of any design in the batch: its envelope has fallen to
:data:`DECAY_FRACTION` (0.1 %); at least to the end of the measurement period, and at most
:data:`MAX_DECAY_TIME` after the event.  The exact discretisation makes a long level tail
cheap (:func:`_tail_outputs`), so a lightly damped design is run until it has decayed
(:attr:`EventBatch.decayed` says whether the run got there, :attr:`EventBatch.decay_time`
how long it takes, :func:`slowest_ringing` which oscillation rings longest).  A design is
*unstable* when an eigenvalue has real part at or above ``-STAB_TOL (1 + max|lambda|)`` (no
decay; the criterion of :mod:`lti.norm`): the batched path marks it
(:attr:`EventBatch.status`; its rows are NaN, and :mod:`lti.event_metrics` gives it ``inf``
metrics, as ``rms_batch`` gives ``inf`` rows) and leaves it out of the auto duration;
:func:`event_response` refuses it with :func:`lti.norm.diagnose`'s reason.  Before anything
is integrated, the number of steps and the memory of the stored states and outputs are
estimated; a request beyond :data:`MAX_STEPS` or :data:`MAX_MEMORY` is refused, naming the
limit.

The measurement period
----------------------
Metrics are taken over one window ``[0, window]`` from the front wheel meeting the event
(ISO 2631-1's measurement period): the same for every design compared, so that a crest
factor, an RMS or a VDV never depends on how long another design rings or how far a run
goes on.  :func:`measurement_period` gives it for an event, a speed and a car: until S0
(Table 3 values) has decayed to :data:`DECAY_FRACTION`, at least :data:`MIN_TAIL` after the
rear wheel has left the event; the ``event`` and ``check`` commands and
:class:`lti.cases.EventCase` use it.  The outputs at the window's end are evaluated
exactly (:attr:`EventBatch.at_window`: the first-order hold over the part step).
:func:`event_runs` runs each design on the grid of its own ring (:func:`grid_rings`: its
fastest ringing ``|lambda|`` rounded up to a power of two), so that a design's numbers
depend on the design alone: the samples in the window do not depend on the other designs
or on how far the run goes on.

Peaks between samples
---------------------
The first-order-hold solution is exact between samples for the interpolated input:
``x(t_k + s) = Phi(s) x_k + G0(s) w_k + G1(s) (w_{k+1} - w_k) / h`` with the block
exponential of ``s``.  Every sampled local extremum of an output within 1 % of the output's
range of its sampled extreme (at most 32 per output and sign) is refined on both of its
steps: the exact response at :data:`SUBSTEPS` (16) points per step (one exponential of
``h / 16`` per step length and its powers), then the parabola through the best of them and
its neighbours.  :attr:`EventBatch.extrema` holds the result, the smallest and largest value
of every output over the window; the sampled extremes miss a ringing peak by up to ``1 -
cos(pi / 64) = 0.12 %``, the refined ones are within ``2e-5`` of each output's range of the
continuous response to the true road (measured against DOP853 in
``tests/test_transient.py``; the rest is the input's interpolation, :data:`INPUT_TOL`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import finite_number
from .comfort import append_weighted, check_point
from .errors import InputError, InputTypeError, count_text
from .events import RoadEvent
from .matrix_exponential import expm
from .network import Network, Strut
from .norm import STAB_TOL, UnstableDesignError, design_arrays, diagnose, flag
from .quarter_car import check_vehicle
from .suspension import Suspension
from .vehicle import HalfCar

__all__ = ["EventGrid", "EventBatch", "EventResponse", "event_grid", "foh_matrices",
           "simulate_event", "event_extrema", "event_response_batch", "event_response",
           "event_runs", "measurement_period", "mode_summary", "ring_rates", "grid_rings",
           "slowest_ringing", "side_inputs", "SIDES",
           "INPUT_TOL", "SAMPLES_PER_PERIOD", "SUBSTEPS", "ZETA_RING", "STEP_MAX",
           "DECAY_FRACTION", "MIN_TAIL", "MAX_DECAY_TIME", "MAX_STEPS", "MAX_MEMORY",
           "SHORTEN"]

#: Largest interpolation error of each wheel's input on the event, relative to its height.
INPUT_TOL = 1e-4
#: Samples per period of the fastest lightly damped mode.
SAMPLES_PER_PERIOD = 64
#: Modes with damping ratio at most this count as ringing (they set the coarse step).
ZETA_RING = 0.5
#: Largest step, s.
STEP_MAX = 0.01
#: Envelope of the slowest mode at the end of an automatic run.
DECAY_FRACTION = 1e-3
#: Shortest automatic run after the rear wheel leaves the event, s (one MTVV window).
MIN_TAIL = 1.0
#: Longest automatic run after the rear wheel leaves the event, s: a design that rings on
#: longer is run this far (its :attr:`EventBatch.decay_time` says how long it rings).
MAX_DECAY_TIME = 300.0
#: Most time steps of one run.
MAX_STEPS = 2_000_000
#: What a run beyond :data:`MAX_STEPS` is told to change (``speed``, ``duration``,
#: ``event``: the arguments of :func:`event_runs`; the command line puts its options).
SHORTEN = "raise the speed, shorten the duration or the event"
#: Most bytes of stored states and outputs of one run.
MAX_MEMORY = 2**30
#: Most halvings of the fine step.
_MAX_HALVINGS = 40
#: Subintervals per interval in the interpolation-error quadrature.
_SUB = 4


@dataclass(frozen=True, eq=False)
class EventGrid:
    """The sample times of a run and the road inputs at them.

    Attributes
    ----------
    times : ndarray, shape (K,)
        s, from 0.
    coarse : ndarray of bool, shape (K - 1,)
        Whether step ``k`` (from ``times[k]`` to ``times[k+1]``) is a coarse one.
    inputs : ndarray, shape (K, 2)
        Front and rear road elevation at each sample, m.
    fine_step : float
        ``h_e``, the step while a wheel is on the event, s.
    coarse_step : float
        ``h_c = 2^j h_e``, the step where the road is level, s.
    input_error : float
        Largest interpolation error of the two wheels' inputs, relative to the event's
        height (module docstring).
    event_end : float
        When the rear wheel leaves the event, s.
    """

    times: np.ndarray
    coarse: np.ndarray
    inputs: np.ndarray
    fine_step: float
    coarse_step: float
    input_error: float
    event_end: float

    @property
    def squarings(self) -> int:
        """``j`` with ``coarse_step = 2^j fine_step``."""
        return int(round(math.log2(self.coarse_step / self.fine_step)))


def ring_rates(vehicle: HalfCar, designs: Suspension, *, weighted: bool = False,
               point: float | None = None) -> np.ndarray:
    """Each design's fastest ringing ``|lambda|``, the rate :func:`event_response_batch` samples.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.
    weighted : bool
        Include the ISO 2631-1 weighting filters' modes.
    point : float, optional
        Body point ahead of the CG, m (implies ``weighted``).

    Returns
    -------
    ndarray, shape (N,)
        1/s; 0 for a design without a mode of damping ratio at most :data:`ZETA_RING`,
        inf for an unstable one.
    """
    point = check_point(vehicle, point)
    weighted = flag("weighted", weighted) or point is not None
    out = np.full(len(designs), np.nan)
    for idx, *_, lam in _groups(vehicle, *designs.arrays(), weighted, point,
                                designs.anti_roll):
        st, _, rg = _summary(lam)
        out[idx] = np.where(st, rg, np.inf)
    return out


#: Which wheels meet a road event: a full car's left or right track, or both (every other
#: vehicle model's events lie across its one track).
SIDES = ("both", "left", "right")


def side_inputs(vehicle: HalfCar, side: str = "both") -> np.ndarray | None:
    """How an event's front and rear elevation reach a vehicle's road inputs.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car.
    side : {"both", "left", "right"}, default "both"
        The wheels that meet the event: on a full car its left wheels (fl, rl), its right
        ones or all four; any other car takes ``"both"`` only (one track).

    Returns
    -------
    ndarray of shape (4, 2), or None
        A full car's map from ``[z_front, z_rear]`` to its four wheels (``lti.full_car``'s
        corner order); None for a car whose inputs are already front and rear.

    Raises
    ------
    ValueError
        For another side, or a one-sided event on a car with one track.
    """
    if side not in SIDES:
        raise InputError(f"side must be one of {', '.join(SIDES)}, got {str(side)[:40]!r}")
    if vehicle.kind != "full":
        if side != "both":
            raise InputError(f"side={side!r} is a full car's (its left or right wheels); a "
                             f"{vehicle.kind} car meets an event on its one track: leave side "
                             "out")
        return None
    on = {"both": (1.0, 1.0), "left": (1.0, 0.0), "right": (0.0, 1.0)}[side]
    return np.array([[on[0], 0.0], [on[1], 0.0], [0.0, on[0]], [0.0, on[1]]])


def _groups(vehicle: HalfCar, front, front_params, rear, rear_params, weighted: bool,
            point: float | None, anti_roll: tuple = ()) -> list[tuple]:
    """``(index, A, E, C, D, eigenvalues)`` of every group of :func:`lti.norm.design_arrays`,
    the weighting filters appended if ``weighted``: each design's eigenvalues computed once
    for its grid ring, its stability and its decay (:func:`_summary`)."""
    out = []
    for idx, A, E, C, D in design_arrays(vehicle, front, front_params, rear, rear_params,
                                         anti_roll=anti_roll):
        if weighted:
            A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
        out.append((idx, A, E, C, D, np.linalg.eigvals(_finite(A))))
    return out


def slowest_ringing(vehicle: HalfCar, designs: Suspension
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each design's slowest-decaying oscillation: how long it rings after an event.

    Among the car's modes (no weighting filters) with damping ratio at most
    :data:`ZETA_RING`, the one of the smallest decay rate ``s = zeta omega``; it rings for
    ``ln(1 / DECAY_FRACTION) / s``, until its envelope has fallen to
    :data:`DECAY_FRACTION` (0.1 %).

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.

    Returns
    -------
    time : ndarray, shape (N,)
        s after the excitation; 0 for a design without such a mode, inf if unstable.
    omega : ndarray, shape (N,)
        Its undamped natural frequency ``|lambda|``, rad/s (nan without one).
    zeta : ndarray, shape (N,)
        Its damping ratio (nan without one).
    """
    time, omega, zeta = np.zeros(len(designs)), np.full(len(designs), np.nan), \
        np.full(len(designs), np.nan)
    for idx, *_, lam in _groups(vehicle, *designs.arrays(), False, None, designs.anti_roll):
        time[idx], omega[idx], zeta[idx] = _slowest(lam)
    return time, omega, zeta


def _slowest(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`slowest_ringing` of eigenvalues ``lam`` (k, n): time (s), omega (rad/s), zeta."""
    mag = np.maximum(np.abs(lam), np.finfo(float).tiny)
    z = -lam.real / mag
    ring = (lam.imag > 0) & (z <= ZETA_RING)
    rate = np.where(ring, -lam.real, np.inf)
    j = rate.argmin(axis=1)
    r = np.arange(lam.shape[0])
    has = ring[r, j]
    with np.errstate(divide="ignore"):
        t = np.where(rate[r, j] > 0, math.log(1.0 / DECAY_FRACTION) / rate[r, j], np.inf)
    return (np.where(has, t, 0.0), np.where(has, mag[r, j], np.nan),
            np.where(has, z[r, j], np.nan))


def mode_summary(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per design: (stable, decay time after the event in s, fastest ringing ``|lambda|``, 1/s).

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices, SI (eigenvalues in 1/s).

    Returns
    -------
    stable : ndarray of bool, shape (N,)
        Every eigenvalue's real part below ``-STAB_TOL (1 + max|lambda|)``.
    decay : ndarray, shape (N,)
        ``ln(1 / DECAY_FRACTION) / s`` for the slowest real part ``-s``; inf if unstable.
    ring : ndarray, shape (N,)
        Largest ``|lambda|`` of the modes with damping ratio at most :data:`ZETA_RING`
        (0 if none).

    Raises
    ------
    ValueError
        If ``A`` has non-finite entries.
    """
    return _summary(np.linalg.eigvals(_finite(A)))


def _finite(A) -> np.ndarray:
    A = np.asarray(A, dtype=float)
    if not np.all(np.isfinite(A)):
        raise InputError("A has non-finite entries: check the element values")
    return A


def _summary(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`mode_summary` of eigenvalues ``lam`` (N, n)."""
    mag = np.abs(lam)
    slow = lam.real.max(axis=1)
    stable = slow < -STAB_TOL * (1.0 + mag.max(axis=1))
    with np.errstate(divide="ignore"):
        decay = np.where(stable, math.log(1.0 / DECAY_FRACTION) / np.where(stable, -slow, 1.0),
                         np.inf)
    zeta = -lam.real / np.maximum(mag, np.finfo(float).tiny)
    ring = np.where(zeta <= ZETA_RING, mag, 0.0).max(axis=1)
    return stable, decay, ring


def _segments(T_e: float, tau: float, t_end: float, h: float, m: int):
    """Arithmetic runs ``(first, count, stride)`` of sample indices (units of ``h``): fine
    on both wheels' windows, steps of ``m`` where the input is constant; and the end index."""
    K1 = math.ceil(T_e / h - 1e-9)
    R0 = math.floor(tau / h + 1e-9)
    R1 = math.ceil((tau + T_e) / h - 1e-9)
    K_end = max(math.ceil(t_end / h - 1e-9), 1)
    runs = [(0, K1 + 1, 1)]
    cur = K1
    if R0 > K1:
        n_c = (R0 - K1) // m
        runs += [(cur + m, n_c, m), (cur + m * n_c + 1, R0 - cur - m * n_c, 1)]
        cur = R0
    runs.append((cur + 1, max(R1 - cur, 0), 1))
    cur = max(R1, cur)
    if K_end > cur:
        runs.append((cur + m, -(-(K_end - cur) // m), m))
    return [r for r in runs if r[1] > 0], K_end


def _index_grid(T_e: float, tau: float, t_end: float, h: float, m: int) -> np.ndarray:
    """Sample indices (units of ``h``) up to the first at or after the end."""
    runs, K_end = _segments(T_e, tau, t_end, h, m)
    idx = np.concatenate([first + stride * np.arange(n) for first, n, stride in runs])
    return idx[: np.searchsorted(idx, K_end) + 1]


def _count_steps(T_e: float, tau: float, t_end: float, h: float, m: int) -> int:
    """Number of steps of :func:`_index_grid`, without building it (for the estimate)."""
    runs, K_end = _segments(T_e, tau, t_end, h, m)
    below = sum(min(n, max(0, -(-(K_end - first) // stride))) for first, n, stride in runs)
    return min(below + 1, sum(n for _, n, _ in runs)) - 1


def _input_error(event: RoadEvent, speed: float, wheelbase: float, h: float, T_e: float,
                 tau: float) -> float:
    """Largest ``|z - z_lin|`` of the two wheels' inputs over their windows, relative to the
    event's height scale; at the kinks and at :data:`_SUB` points per interval."""
    x0 = event.extent[0]
    worst = 0.0
    bp = event.breakpoints
    for start, shift in ((0.0, 0.0), (tau, wheelbase)):
        k0, k1 = math.floor(start / h + 1e-9), math.ceil((start + T_e) / h - 1e-9)
        xs = x0 + speed * h * np.arange(k0, k1 + 1) - shift
        zs = event.elevation(xs)
        nodes = np.union1d(xs, bp[(bp > xs[0]) & (bp < xs[-1])])
        q = (nodes[:-1, None] + np.diff(nodes)[:, None] * (np.arange(1, _SUB) / _SUB)).ravel()
        q = np.concatenate([q, nodes])
        worst = max(worst, float(np.abs(event.elevation(q) - np.interp(q, xs, zs)).max()))
    return worst / event.height_scale


def _positive(name: str, value, unit: str) -> float:
    v = finite_number("", name, value, unit)
    if v <= 0:
        raise InputError(f"{name} must be positive ({unit}), got {value!r}")
    return v


def event_grid(event: RoadEvent, speed: float, wheelbase: float, *, duration: float | str = "auto",
               decay: float = 0.0, ring: float = 0.0, step: float | None = None,
               coarse: bool = True, width: int = 1,
               at_least: float | None = None) -> EventGrid:
    """The time grid of a run, by the rule of the module docstring.

    Parameters
    ----------
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s, positive.
    wheelbase : float
        Distance between the axles, m, positive (0: one road input, a quarter car's).
    duration : "auto" or float
        Length of the run, s; ``"auto"``: until ``decay`` after the rear wheel leaves (at
        least :data:`MIN_TAIL`).
    decay : float
        Decay time after the event, s (from :func:`mode_summary`).
    ring : float
        Fastest ringing ``|lambda|``, 1/s (from :func:`mode_summary`).
    step : float, optional
        Fine step, s; default by the rule (halving to :data:`INPUT_TOL`).
    coarse : bool
        Allow coarse steps where the input is constant (False: one uniform step).
    width : int
        Floats stored per sample (designs x (2 states + outputs)) for the memory estimate.
    at_least : float, optional
        With ``duration="auto"``, run at least this long, s (a measurement period).

    Returns
    -------
    EventGrid
        The sample times, the road inputs at them and the steps.

    Raises
    ------
    TypeError
        For an event that is not a RoadEvent, or a number or flag of the wrong kind.
    ValueError
        For a bad value; naming :data:`MAX_STEPS` or :data:`MAX_MEMORY` for a run beyond
        them (estimated before anything is integrated).

    Examples
    --------
    >>> from lti.events import Bump
    >>> from lti.transient import event_grid
    >>> g = event_grid(Bump(0.05, 1.0), 5.0, 2.5, ring=60.0)
    >>> print(f"fine step {g.fine_step:.3g} s, rear wheel off at {g.event_end:.3g} s")
    fine step 0.000818 s, rear wheel off at 0.7 s
    """
    if not isinstance(event, RoadEvent):
        raise InputTypeError(f"event must be a RoadEvent (Bump, Step, ... of lti.events), got "
                        f"{event!r}"[:300])
    speed = _positive("speed", speed, "m/s")
    wheelbase = finite_number("", "wheelbase", wheelbase, "m")
    if wheelbase < 0:
        raise InputError(f"wheelbase must be at least 0 (m), got {wheelbase!r}")
    coarse = flag("coarse", coarse)
    T_e, tau = event.duration(speed), wheelbase / speed
    t_act = tau + T_e
    if isinstance(duration, str) and duration == "auto":
        t_end = max(t_act + max(MIN_TAIL, decay), at_least or 0.0)
    elif isinstance(duration, str):
        raise InputError(f"duration must be 'auto' or a positive number of seconds, got "
                         f"{duration!r}")
    else:
        t_end = _positive("duration", duration, "s")
    h_ring = 2 * math.pi / (SAMPLES_PER_PERIOD * ring) if ring > 0 else math.inf
    h_cap = min(h_ring, STEP_MAX)
    def ratio(h):  # the coarse step in fine steps, a power of two
        return 2 ** max(int(math.floor(math.log2(h_cap / h) + 1e-9)), 0) if coarse else 1

    if step is None:
        h, err = min(T_e / 16, h_cap), math.inf
        for _ in range(_MAX_HALVINGS):
            _check_size(T_e, tau, t_end, h, ratio(h), width, event, speed)
            err = _input_error(event, speed, wheelbase, h, T_e, tau)
            if err <= INPUT_TOL:
                break
            h /= 2
        if err > INPUT_TOL:  # unreachable before MAX_STEPS in practice; never silent
            raise InputError(f"the input of {event}"[:200] + f" cannot be resolved to "
                             f"INPUT_TOL = {INPUT_TOL:g} within {_MAX_HALVINGS} halvings")
    else:
        h = _positive("step", step, "s")
        _check_size(T_e, tau, t_end, h, ratio(h), width, event, speed)
        err = _input_error(event, speed, wheelbase, h, T_e, tau)
    m = ratio(h)
    idx = _index_grid(T_e, tau, t_end, h, m)
    t = idx * h
    x0 = event.extent[0]
    inputs = np.column_stack([event.elevation(x0 + speed * t),
                              event.elevation(x0 + speed * t - wheelbase)])
    return EventGrid(times=t, coarse=np.diff(idx) > 1, inputs=inputs, fine_step=h,
                     coarse_step=m * h, input_error=float(err), event_end=t_act)


def _check_size(T_e, tau, t_end, h, m, width, event, speed) -> None:
    steps = _count_steps(T_e, tau, t_end, h, m)
    what = (f"{event}"[:200] + f" at {speed:g} m/s, {t_end:.3g} s with fine step "
            f"{h:.3g} s")
    if steps > MAX_STEPS:
        raise InputError(f"the run needs {count_text(steps)} steps ({what}); at most "
                         f"MAX_STEPS = {MAX_STEPS}: {SHORTEN}")
    mem = 8 * (steps + 1) * max(width, 1)
    if mem > MAX_MEMORY:
        raise InputError(f"the run needs about {mem / 2**20:.0f} MiB of states and outputs "
                         f"({count_text(steps)} steps, {what}); at most MAX_MEMORY = "
                         f"{MAX_MEMORY / 2**20:g} MiB: run fewer designs at a time")


def foh_matrices(A: np.ndarray, E: np.ndarray, h: float,
                 squarings: int = 0) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """First-order-hold step matrices of a batch, and those of ``2^squarings h``.

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices.
    E : ndarray, shape (N, n, m)
        Input matrices.
    h : float
        Step, s.
    squarings : int
        The coarse step is ``2^squarings h``.

    Returns
    -------
    fine, coarse : tuple of ndarray
        ``(Phi, G0, G1)`` of shapes (N, n, n), (N, n, m), (N, n, m) for ``h`` and for the
        coarse step: ``x_{k+1} = Phi x_k + G0 w_k + G1 (w_{k+1} - w_k) / h``.
    """
    N, n, mi = E.shape
    Z = np.zeros((N, n + 2 * mi, n + 2 * mi))
    Z[:, :n, :n], Z[:, :n, n:n + mi] = A * h, E * h
    Z[:, n:n + mi, n + mi:] = np.eye(mi) * h
    F = expm(Z)
    Fc = F.copy()
    for _ in range(squarings):
        Fc = Fc @ Fc

    def split(M):
        return M[:, :n, :n], M[:, :n, n:n + mi], M[:, :n, n + mi:]

    return split(F), split(Fc)


def _level_tail(grid: EventGrid) -> int:
    """First sample of the trailing run of equal steps with an exactly constant input."""
    K = grid.times.size
    if K < 2:
        return 0
    same = np.all(grid.inputs[:-1] == grid.inputs[-1], axis=1) & (grid.coarse
                                                                   == grid.coarse[-1])
    breaks = np.flatnonzero(~same)  # step k breaks the run if its start differs
    return int(breaks[-1]) + 1 if breaks.size else 0


def _tail_outputs(phi, d, C, y_level, x, steps: int) -> np.ndarray:
    """Outputs of ``x_{j+1} = phi x_j + d`` for ``steps`` steps after ``x`` (not included).

    Blocks of ``B`` steps: ``y_{b B + j} = C phi^j x_b + C v_j + y_level`` with ``v_j`` the
    response from rest, ``x_{b+1} = phi^B x_b + v_B``; ``C phi^j`` by the row recursion
    (``p n^2`` per step instead of ``n^2`` per step and design in Python), ``phi^B`` by
    squaring.  The same recursion as step by step, regrouped.
    """
    N, p, n = C.shape
    B = 1 << max(0, min(8, (steps - 1).bit_length() - 1))  # a power of two, at most 256
    rows = np.empty((N, B, p, n))
    resp = np.empty((N, B, p))
    r, v = C, np.zeros((N, n, 1))
    for j in range(B):
        r = r @ phi
        v = phi @ v + d
        rows[:, j], resp[:, j] = r, (C @ v)[:, :, 0] + y_level
    phiB = phi
    for _ in range(B.bit_length() - 1):
        phiB = phiB @ phiB
    rows = rows.reshape(N, B * p, n)
    out = np.empty((N, p, -(-steps // B) * B))
    for blk in range(-(-steps // B)):
        out[:, :, blk * B:(blk + 1) * B] = ((rows @ x)[:, :, 0].reshape(N, B, p)
                                            + resp).transpose(0, 2, 1)
        x = phiB @ x + v
    return out[:, :, :steps]


def simulate_event(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                   grid: EventGrid) -> np.ndarray:
    """Outputs of a batch of linear models on a grid, by the exact first-order hold.

    Step by step where the road changes; on the trailing level stretch (equal steps, the
    input exactly constant) the same recursion regrouped in blocks (:func:`_tail_outputs`).

    Parameters
    ----------
    A, E, C, D : ndarray, shapes (N, n, n), (N, n, 2), (N, p, n), (N, p, 2)
        ``x' = A x + E w``, ``y = C x + D w``, ``w`` the front and rear road elevation (m).
        Every design should be stable over the run (see :func:`mode_summary`).
    grid : EventGrid
        The sample times and the road inputs (:func:`event_grid`).

    Returns
    -------
    ndarray, shape (N, p, K)
        Outputs at ``grid.times``, starting from rest.
    """
    A, E, C, D = (np.asarray(M, dtype=float) for M in (A, E, C, D))
    return _simulate(A, E, C, D, grid)[0]


def event_extrema(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                  grid: EventGrid, window: float | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Extrema of the continuous first-order-hold response over ``[0, window]``.

    :func:`simulate_event`, then each sampled extremum refined between the samples (module
    docstring, "Peaks between samples").

    Parameters
    ----------
    A, E, C, D : ndarray
        As for :func:`simulate_event`.
    grid : EventGrid
        The sample times and the road inputs.
    window : float, optional
        End of the measurement period, s, within the grid; default its last sample.

    Returns
    -------
    extrema : ndarray, shape (N, p, 2)
        Smallest and largest value of every output, in its unit.
    at_window : ndarray, shape (N, p)
        The outputs exactly at ``window``.

    Raises
    ------
    ValueError
        For a window that is not positive or lies beyond the grid.
    """
    A, E, C, D = (np.asarray(M, dtype=float) for M in (A, E, C, D))
    end = float(grid.times[-1]) if window is None else _positive("window", window, "s")
    if end > grid.times[-1] * (1 + 1e-12):
        raise InputError(f"window must lie within the grid: at most {grid.times[-1]:g} s, "
                         f"got {window!r}")
    Y, run = _simulate(A, E, C, D, grid)
    kw, part, slope, last = _window_end(A, E, C, D, grid, run, end)
    return _extrema(A, E, C, D, grid, run, Y, kw, part, slope, last), last


@dataclass(frozen=True, eq=False)
class _Run:
    """What :func:`_simulate` keeps to give the state at any sample: the states of the
    stepped part (samples ``0..s``) and the level tail's ``x_{j+1} = phi x_j + d``."""

    states: np.ndarray  # (s + 1, N, n)
    phi: np.ndarray | None  # (N, n, n), the tail's step
    d: np.ndarray | None  # (N, n, 1)

    def at(self, b: np.ndarray, k: np.ndarray) -> np.ndarray:
        """States of designs ``b`` at samples ``k`` (arrays of equal length), (M, n)."""
        s = self.states.shape[0] - 1
        out = np.empty((b.size, self.states.shape[2]))
        head = k <= s
        out[head] = self.states[k[head], b[head]]
        if (~head).any():  # x_{s+j} - x_ss = phi^j (x_s - x_ss), x_ss = phi x_ss + d
            phi, d = self.phi, self.d
            assert phi is not None and d is not None  # samples after s: a level tail
            bt, j = b[~head], k[~head] - s
            n = phi.shape[1]
            xss = np.linalg.solve(np.eye(n) - phi[bt], d[bt])[..., 0]
            x = self.states[s, bt] - xss
            P = phi[bt]
            while np.any(j):
                odd = (j & 1).astype(bool)
                x[odd] = np.einsum("mij,mj->mi", P[odd], x[odd])
                j = j >> 1
                if np.any(j):
                    P = P @ P
            out[~head] = x + xss
        return out


def _simulate(A, E, C, D, grid: EventGrid) -> tuple[np.ndarray, _Run]:
    """:func:`simulate_event`, and the :class:`_Run` that gives the state at any sample."""
    N, n = A.shape[0], A.shape[1]
    K = grid.times.size
    fine, crs = foh_matrices(A, E, grid.fine_step, grid.squarings)
    s = _level_tail(grid)
    w, dt = grid.inputs, np.diff(grid.times)
    dw = np.diff(w[:s + 1], axis=0) / dt[:s, None]
    drive = np.empty((s + 1, N, n, 1))
    drive[0] = 0.0
    for mats, sel in ((fine, ~grid.coarse[:s]), (crs, grid.coarse[:s])):
        ks = np.flatnonzero(sel)
        if ks.size:  # one BLAS product: (steps, 2) @ (2, N n) for each of G0 and G1
            g0, g1 = (M.transpose(2, 0, 1).reshape(M.shape[2], N * n) for M in mats[1:])
            drive[ks + 1, :, :, 0] = (w[ks] @ g0 + dw[ks] @ g1).reshape(ks.size, N, n)
    phis = (fine[0], crs[0])
    which = grid.coarse.astype(int)
    tmp = np.empty((N, n, 1))
    for k in range(s):
        np.matmul(phis[which[k]], drive[k], out=tmp)
        drive[k + 1] += tmp
    Y = np.empty((N, C.shape[1], K))
    Y[:, :, :s + 1] = C @ drive[:, :, :, 0].transpose(1, 2, 0) + D @ w[:s + 1].T[None]
    phi = d = None
    if s < K - 1:
        mats = crs if grid.coarse[-1] else fine
        phi, d = mats[0], mats[1] @ w[-1][None, :, None]
        Y[:, :, s + 1:] = _tail_outputs(phi, d, C, D @ w[-1], drive[s], K - 1 - s)
    return Y, _Run(drive[:, :, :, 0], phi, d)


def _substeps(A: np.ndarray, E: np.ndarray, h: float, m: int) -> tuple[np.ndarray, ...]:
    """``(Phi, G0, G1)`` of the sub-steps ``j h / m``, ``j = 1 .. m - 1``, shapes
    (N, m - 1, n, n), (N, m - 1, n, 2), (N, m - 1, n, 2): one exponential of ``h / m``
    (the first-order-hold block matrix of :func:`foh_matrices`) and its powers, since
    ``expm(Z j delta) = expm(Z delta)^j``."""
    N, n, mi = E.shape
    Z = np.zeros((N, n + 2 * mi, n + 2 * mi))
    delta = h / m
    Z[:, :n, :n], Z[:, :n, n:n + mi] = A * delta, E * delta
    Z[:, n:n + mi, n + mi:] = np.eye(mi) * delta
    F = expm(Z)
    P = np.empty((N, m - 1) + F.shape[1:])
    P[:, 0] = F
    for j in range(1, m - 1):
        P[:, j] = P[:, j - 1] @ F
    return P[:, :, :n, :n], P[:, :, :n, n:n + mi], P[:, :, :n, n + mi:]


#: Sub-steps per step at which the exact response between samples is evaluated around each
#: sampled extremum (:func:`_extrema`).
SUBSTEPS = 16
#: Sampled local extrema within this fraction of the output's range of its sampled extreme
#: are refined between samples (the continuous peak exceeds the sampled one by at most
#: ``1 - cos(pi / SAMPLES_PER_PERIOD) = 0.12 %`` of a ringing amplitude).
_CANDIDATE_BAND = 0.01
#: Most sampled local extrema refined per output and sign (the highest).
_MAX_CANDIDATES = 32


def _window_end(A, E, C, D, grid: EventGrid, run: _Run, window: float):
    """The last sample at or before ``window``, its part step to the window's end (s, 0 if
    the window ends on a sample), the input's slope over it (m/s) and the outputs exactly
    at the window's end (N, p): the first-order hold from that sample over the part step."""
    t = grid.times
    kw = int(np.searchsorted(t, window * (1 + 1e-12), side="right")) - 1
    N = A.shape[0]
    x = run.at(np.arange(N), np.full(N, kw))
    part = window - t[kw] if kw < t.size - 1 else 0.0
    w0 = grid.inputs[kw]
    if part <= 0:
        return kw, 0.0, np.zeros(2), (C @ x[:, :, None])[:, :, 0] + D @ w0
    slope = (grid.inputs[kw + 1] - w0) / (t[kw + 1] - t[kw])
    Phi, G0, G1 = (M[:, 0] for M in _substeps(A, E, 2 * part, 2))  # the sub-step `part`
    xs = (Phi @ x[:, :, None] + G0 @ w0[None, :, None] + G1 @ slope[None, :, None])[:, :, 0]
    return kw, part, slope, (C @ xs[:, :, None])[:, :, 0] + D @ (w0 + slope * part)


def _extrema(A, E, C, D, grid: EventGrid, run: _Run, Y: np.ndarray, kw: int, part: float,
             slope_end: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Smallest and largest value of every output over ``[0, window]``, (N, p, 2), of the
    continuous first-order-hold response (module docstring, "Peaks between samples")."""
    # the window's samples, and its end as one more sample after a part step
    t, w, y = grid.times[:kw + 1], grid.inputs[:kw + 1], Y[:, :, :kw + 1]
    cls = np.where(grid.coarse[:kw], 1, 0)
    lengths = [grid.fine_step, grid.coarse_step]
    if part > 0:
        t = np.append(t, t[-1] + part)
        w = np.vstack([w, w[-1] + slope_end * part])
        y = np.concatenate([y, end[:, :, None]], axis=2)
        cls = np.append(cls, 2)
        lengths.append(part)
    out = np.stack([y.min(axis=2), y.max(axis=2)], axis=2)
    if t.size < 2:
        return out
    N, p, K = y.shape
    h = np.diff(t)
    # the sub-step matrices seen through each output: C Phi_j, C G0_j, C G1_j, (N, m-1, p, .)
    subs = [tuple(np.einsum("bpn,bjnk->bjpk", C, M) for M in _substeps(A, E, hs, SUBSTEPS))
            if np.any(cls == c) else None for c, hs in enumerate(lengths)]
    span = out[:, :, 1] - out[:, :, 0]
    for side, sign in ((1, 1.0), (0, -1.0)):
        z = sign * y
        best = sign * out[:, :, side]
        # sampled local extrema near the sampled extreme (an end counts with one neighbour)
        edge = np.full((N, p, 1), True)
        left = np.concatenate([edge, z[:, :, 1:] >= z[:, :, :-1]], axis=2)
        right = np.concatenate([z[:, :, :-1] >= z[:, :, 1:], edge], axis=2)
        cand = left & right & (z >= (best - _CANDIDATE_BAND * span)[:, :, None])
        cand &= (span > 0)[:, :, None]
        b, i, k = np.nonzero(cand)
        if b.size == 0:
            continue
        b, i, k = _top(b, i, k, z[b, i, k])
        # the steps on both sides of each candidate sample
        ks = np.concatenate([k - 1, k])
        bs, is_ = np.concatenate([b, b]), np.concatenate([i, i])
        keep = (ks >= 0) & (ks < K - 1)
        bs, is_, ks = bs[keep], is_[keep], ks[keep]
        x = run.at(bs, ks)
        w0 = w[ks]
        slope = (w[ks + 1] - w0) / h[ks][:, None]
        vals = np.empty((ks.size, SUBSTEPS + 1))
        vals[:, 0], vals[:, -1] = z[bs, is_, ks], z[bs, is_, ks + 1]
        for c, (hs, mats) in enumerate(zip(lengths, subs)):
            sel = np.flatnonzero(cls[ks] == c)
            if mats is None or sel.size == 0:
                continue
            CPhi, CG0, CG1 = (M[bs[sel], :, is_[sel]] for M in mats)  # (S, m - 1, .)
            Di = D[bs[sel], is_[sel]]  # (S, 2)
            xi = (np.einsum("sjk,sk->sj", CPhi, x[sel])
                  + np.einsum("sjk,sk->sj", CG0, w0[sel])
                  + np.einsum("sjk,sk->sj", CG1, slope[sel]))
            frac = np.arange(1, SUBSTEPS) * (hs / SUBSTEPS)
            feed = ((Di * w0[sel]).sum(axis=1)[:, None]
                    + (Di * slope[sel]).sum(axis=1)[:, None] * frac[None])
            vals[sel, 1:-1] = sign * (xi + feed)
        np.maximum.at(best, (bs, is_), _vertex(vals))
        out[:, :, side] = sign * best
    return out


def _top(b, i, k, v):
    """At most :data:`_MAX_CANDIDATES` candidates per (design, output), the highest."""
    order = np.lexsort((-v, i, b))
    b, i, k = b[order], i[order], k[order]
    first = np.r_[True, (b[1:] != b[:-1]) | (i[1:] != i[:-1])]
    rank = np.arange(b.size) - np.maximum.accumulate(np.where(first, np.arange(b.size), 0))
    keep = rank < _MAX_CANDIDATES
    return b[keep], i[keep], k[keep]


def _vertex(vals: np.ndarray) -> np.ndarray:
    """Largest value of each row of equally spaced samples, refined by the parabola through
    the best interior sample and its neighbours (a local optimisation of the smooth
    response between kinks; an end sample is taken as it is)."""
    j = vals.argmax(axis=1)
    r = np.arange(vals.shape[0])
    best = vals[r, j]
    inner = (j > 0) & (j < vals.shape[1] - 1)
    jm, jp = np.clip(j - 1, 0, None), np.clip(j + 1, None, vals.shape[1] - 1)
    a, c = vals[r, jm], vals[r, jp]
    curv = a - 2 * best + c
    with np.errstate(divide="ignore", invalid="ignore"):
        lift = np.where(inner & (curv < 0), -(c - a) ** 2 / (8 * curv), 0.0)
    # the vertex lies within half a sub-step of the best sample: never more than the
    # parabola's rise over its neighbours
    return best + np.clip(lift, 0.0, np.maximum(best - np.minimum(a, c), 0.0))


@dataclass(frozen=True, eq=False)
class EventBatch:
    """Time responses of a batch of designs to one event.

    Attributes
    ----------
    times : ndarray, shape (K,)
        s.
    outputs : tuple of str
        Output names (:func:`lti.outputs.raw_columns`: :data:`lti.model.OUTPUTS`, and
        ``seat_acc`` with a seat; then the weighted ones if asked).
    values : ndarray, shape (N, p, K)
        SI units (:attr:`units`); NaN rows for unstable designs.
    status : tuple of str
        Per design ``"ok"`` or ``"unstable"`` (no decay); the nonlinear simulator
        (:mod:`nonlinear.events`) adds ``"slow"``.
    decay_time : ndarray, shape (N,)
        Decay time after the event (module docstring): how long the design rings on after
        the rear wheel has left the event, s; inf if unstable.
    grid : EventGrid
        The grid the run used (steps, road inputs).
    window : float, optional
        End of the measurement period (module docstring), s: the metrics of
        :mod:`lti.event_metrics` are taken over ``[0, window]``; None: the whole run.
    extrema : ndarray, shape (N, p, 2), optional
        Smallest and largest value of every output over the measurement period, of the
        continuous response (module docstring, "Peaks between samples"); None: the
        samples' (the nonlinear simulator's runs).
    at_window : ndarray, shape (N, p), optional
        The outputs exactly at ``window``; None: interpolated linearly between samples.
    vehicle : HalfCar, optional
        The car of the run (its static wheel loads for :mod:`lti.event_metrics`).
    """

    times: np.ndarray
    outputs: tuple
    values: np.ndarray
    status: tuple
    decay_time: np.ndarray
    grid: EventGrid
    window: float | None = field(default=None, kw_only=True)
    extrema: np.ndarray | None = field(default=None, kw_only=True)
    at_window: np.ndarray | None = field(default=None, kw_only=True)
    vehicle: HalfCar | None = field(default=None, kw_only=True)

    @property
    def valid(self) -> np.ndarray:
        """The designs with valid responses (status ``"ok"``), bool, shape (N,)."""
        return np.array([s == "ok" for s in self.status], dtype=bool)

    @property
    def measurement_end(self) -> float:
        """End of the measurement period, s: :attr:`window`, or the run's end."""
        return float(self.times[-1]) if self.window is None else self.window

    @property
    def decayed(self) -> np.ndarray:
        """Whether the run reaches each design's decay (module docstring), bool, (N,)."""
        return self.times[-1] >= (self.grid.event_end + self.decay_time) * (1 - 1e-12)

    @property
    def units(self) -> Mapping[str, str]:
        """The SI unit of each output, by name."""
        return MappingProxyType({n: outputs.unit(n) for n in self.outputs})

    def output(self, name: str) -> np.ndarray:
        """Values of one output.

        Parameters
        ----------
        name : str
            One of :attr:`outputs`.

        Returns
        -------
        ndarray, shape (N, K)
            The output of every design at :attr:`times`, SI.

        Raises
        ------
        ValueError
            For a name that is not an output of the run.
        """
        if name not in self.outputs:
            raise InputError(f"unknown output {name!r}; the outputs are "
                             f"{', '.join(self.outputs)}")
        return self.values[:, self.outputs.index(name)]


def event_response_batch(vehicle: HalfCar, front: Network | str, front_params: npt.ArrayLike,
                         rear: Network | str, rear_params: npt.ArrayLike, event: RoadEvent,
                         speed: float, *, weighted: bool = False, point: float | None = None,
                         duration: float | str = "auto", window: float | None = None,
                         step: float | None = None, coarse: bool = True,
                         ring: float | None = None, side: str = "both",
                         anti_roll: tuple = ()) -> EventBatch:
    """Exact time responses of many designs to one road event, on one common grid.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Network or str
        The networks of the front and the rear struts.
    front_params, rear_params : array_like, shape (N, p_front), (N, p_rear)
        Element values (N/m, N s/m, kg), as for :func:`lti.norm.rms_batch`.
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s.
    weighted : bool
        Append the ISO 2631-1 weighted accelerations (``body_acc_wk``, ``pitch_acc_we``,
        and ``point_acc_wk`` for a ``point``).
    point : float, optional
        Body point ``x`` m ahead of the CG for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float
        Length of the run, s (module docstring); ``"auto"`` at least ``window``.
    window : float, optional
        End of the measurement period, s (module docstring; at most a given
        ``duration``); default the run's end.
    step : float, optional
        Fine step, s; default by the rule.
    coarse : bool
        Coarse steps where the input is constant (default True).
    ring : float, optional
        The fastest ringing ``|lambda|`` (1/s) the grid samples, instead of the batch's own
        (:func:`ring_rates`): a grid that depends on nothing but the event, the speed and
        this number, so that a design's response does not depend on the other designs of
        the batch.  Refused if a design rings faster.
    side : {"both", "left", "right"}, default "both"
        A full car's wheels that meet the event (:func:`side_inputs`).
    anti_roll : tuple, default ()
        A full car's anti-roll networks of the designs
        (:attr:`lti.suspension.Suspension.anti_roll`).

    Returns
    -------
    EventBatch
        Every design's outputs on the common grid, its status (``"ok"``, ``"unstable"``),
        decay time, and the extrema and end values over the measurement period.

    Raises
    ------
    TypeError
        For a vehicle, event, number or flag of the wrong kind.
    ValueError
        For bad values, a window beyond the given duration, or a run beyond
        :data:`MAX_STEPS` or :data:`MAX_MEMORY`.

    Examples
    --------
    >>> import numpy as np
    >>> from lti import Bump, HalfCar
    >>> from lti.transient import event_response_batch
    >>> values = np.array([[40e3, 2000.0], [60e3, 3000.0]])
    >>> b = event_response_batch(HalfCar(), "k | c", values, "k | c", values,
    ...                          Bump(0.05, 1.0), 5.0)
    >>> b.status
    ('ok', 'ok')
    >>> print(np.round(np.abs(b.output("body_acc")).max(axis=1), 3))
    [4.176 6.5  ]
    """
    check_vehicle(vehicle)
    weighted = flag("weighted", weighted)
    point = check_point(vehicle, point)
    weighted = weighted or point is not None
    window = None if window is None else _positive("window", window, "s")
    groups = _groups(vehicle, front, front_params, rear, rear_params, weighted, point,
                     tuple(anti_roll))
    return _run_groups(vehicle, groups, point if weighted else False, event, speed,
                       duration=duration, window=window, step=step, coarse=coarse, ring=ring,
                       side=side)


def _run_groups(vehicle: HalfCar, groups: list, point, event: RoadEvent, speed: float, *,
                duration, window, step, coarse, ring, side: str = "both") -> EventBatch:
    """:func:`event_response_batch` of the groups of :func:`_groups` (``point`` False for
    the unweighted outputs); a full car's four inputs taken to the event's front and rear
    elevation on ``side`` (:func:`side_inputs`)."""
    S = side_inputs(vehicle, side)
    if S is not None:
        groups = [(idx, A, E @ S, C, D @ S, lam) for idx, A, E, C, D, lam in groups]
    seat, car = vehicle.seat is not None, vehicle.kind
    names = outputs.raw_columns(seat, car) if point is False else \
        outputs.solved_columns(point, seat=seat, car=car)
    N = sum(len(g[0]) for g in groups)
    stable = np.zeros(N, dtype=bool)
    decay = np.full(N, np.inf)
    rings = np.zeros(N)
    for idx, *_, lam in groups:
        stable[idx], decay[idx], rings[idx] = _summary(lam)
    width = sum(len(g[0]) * (2 * g[1].shape[1] + len(names)) for g in groups)
    fastest = float(rings[stable].max()) if stable.any() else 0.0
    if ring is not None:
        ring = finite_number("", "ring", ring, "1/s")
        if ring < 0:
            raise InputError(f"ring must be at least 0 (1/s), got {ring!r}")
        if fastest > ring * (1 + 1e-12):
            raise InputError(f"ring must be at least the batch's fastest ringing |lambda|, "
                             f"{fastest:.6g} 1/s, got {ring!r}")
        fastest = ring
    if isinstance(duration, str) or window is None:
        length = duration
    else:
        length = _positive("duration", duration, "s")
        if window > length * (1 + 1e-12):
            raise InputError(f"window must lie within the run: at most duration = "
                             f"{length:g} s, got {window!r}")
    tail = min(float(decay[stable].max()), MAX_DECAY_TIME) if stable.any() else 0.0
    grid = event_grid(event, speed, vehicle.input_lag, duration=length, decay=tail,
                      ring=fastest, step=step, coarse=coarse, width=width, at_least=window)
    end = grid.times[-1] if window is None else window
    values = np.full((N, len(names), grid.times.size), np.nan)
    extrema = np.full((N, len(names), 2), np.nan)
    at_end = np.full((N, len(names)), np.nan)
    for idx, A, E, C, D, lam in groups:
        st = _summary(lam)[0]
        if st.any():
            args = (A[st], E[st], C[st], D[st], grid)
            Y, run = _simulate(*args)
            kw, part, slope, last = _window_end(*args, run, end)
            values[idx[st]] = Y
            extrema[idx[st]] = _extrema(*args, run, Y, kw, part, slope, last)
            at_end[idx[st]] = last
    if S is not None and side == "both":  # a symmetric car on a symmetric road: no roll
        for i, n in enumerate(names):  # (rounding would leave 1e-14 that a ratio divides)
            if n.startswith("roll_acc"):
                values[:, i], extrema[:, i], at_end[:, i] = (np.where(np.isnan(x), x, 0.0)
                                                             for x in (values[:, i],
                                                                       extrema[:, i],
                                                                       at_end[:, i]))
    status = tuple("ok" if s else "unstable" for s in stable)
    return EventBatch(times=grid.times, outputs=names, values=values, status=status,
                      decay_time=decay, grid=grid, window=window, extrema=extrema,
                      at_window=at_end, vehicle=vehicle)


@dataclass(frozen=True, eq=False)
class EventResponse:
    """The time response of one design to one event (SI units).

    Attributes
    ----------
    times : ndarray, shape (K,)
        s.
    outputs : Mapping[str, ndarray]
        Output name -> values at ``times`` (:attr:`units`).
    units : Mapping[str, str]
        Output name -> its SI unit.
    batch : EventBatch
        The same run as a batch of one design (for :mod:`lti.event_metrics`).
    """

    times: np.ndarray
    outputs: Mapping
    units: Mapping
    batch: EventBatch

    @property
    def fine_step(self) -> float:
        """Step on the event, s."""
        return self.batch.grid.fine_step

    @property
    def coarse_step(self) -> float:
        """Step where the road is level, s."""
        return self.batch.grid.coarse_step


def event_response(vehicle: HalfCar, suspension: Suspension, event: RoadEvent,
                   speed: float, *, weighted: bool = False, point: float | None = None,
                   duration: float | str = "auto", window: float | None = None,
                   step: float | None = None, ring: float | None = None,
                   side: str = "both") -> EventResponse:
    """Exact time response of one design to a road event.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    suspension : Suspension
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``.
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s.
    weighted : bool
        Add the ISO 2631-1 weighted accelerations (``body_acc_wk``, ``pitch_acc_we``).
    point : float, optional
        Body point ahead of the CG, m, for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float
        Length of the run, s; ``"auto"`` until the response has decayed (module docstring).
    window : float, optional
        End of the measurement period, s (:func:`event_response_batch`).
    step : float, optional
        Fine step, s; default by the rule of :func:`event_grid`.
    ring : float, optional
        The ringing rate the grid samples, 1/s (:func:`event_response_batch`).
    side : {"both", "left", "right"}, default "both"
        A full car's wheels that meet the event (:func:`side_inputs`).

    Returns
    -------
    EventResponse
        The outputs at the sample times, SI.

    Raises
    ------
    TypeError
        For a strut, vehicle or event of the wrong kind.
    ValueError
        For bad values, or a run beyond :data:`MAX_STEPS` or :data:`MAX_MEMORY`.
    UnstableDesignError
        If the design's response does not decay (:func:`lti.norm.diagnose` says why).

    Examples
    --------
    Layout S1 over a 5 cm, 1 m smooth bump at 5 m/s:

    >>> import numpy as np
    >>> from lti.events import Bump
    >>> from lti.suspension import Suspension
    >>> from lti.transient import event_response
    >>> from lti.vehicle import HalfCar
    >>> r = event_response(HalfCar(), Suspension("S1"), Bump(0.05, 1.0), 5.0)
    >>> round(float(np.abs(r.outputs["body_acc"]).max()), 3), r.units["body_acc"]
    (2.513, 'm/s^2')
    """
    front, rear = suspension.front, suspension.rear
    for axle, s in (("front", front), ("rear", rear)):
        if not isinstance(s, Strut):
            raise InputTypeError(f"{axle} must be a Strut, got {s!r}"[:300])
    b = event_response_batch(vehicle, front.network, front.vector, rear.network, rear.vector,
                             event, speed, weighted=weighted, point=point, duration=duration,
                             window=window, step=step, ring=ring, side=side,
                             anti_roll=suspension.anti_roll)
    if b.status[0] == "unstable":
        raise UnstableDesignError(f"the design's response to the event does not decay: "
                                  f"{diagnose(vehicle, front, rear)}")
    outputs = MappingProxyType({n: b.values[0, i] for i, n in enumerate(b.outputs)})
    return EventResponse(times=b.times, outputs=outputs, units=b.units, batch=b)


def measurement_period(vehicle: HalfCar, event: RoadEvent, speed: float) -> float:
    """The measurement period of an event's metrics, s: the same for every design.

    From the front wheel meeting the event (t = 0) until ``MIN_TAIL`` after the rear wheel
    has left it, or until S0 (Table 3 values, on this car) has decayed to
    :data:`DECAY_FRACTION` if that is later: ``L/u + T_e + max(MIN_TAIL, ln(1 /
    DECAY_FRACTION) / s_S0)``, ``-s_S0`` the real part of S0's slowest eigenvalue.  Only
    the event, the speed and the car enter, never the designs compared, so a design's
    metrics do not depend on what it is compared with (module docstring).

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    event : RoadEvent
        The road event.
    speed : float
        m/s, positive.

    Returns
    -------
    float
        s.

    Raises
    ------
    TypeError, ValueError
        For a vehicle or event of the wrong kind, or a speed that is not positive.

    Examples
    --------
    >>> from lti import Bump, HalfCar
    >>> round(measurement_period(HalfCar(), Bump(0.05, 0.5), 10.0), 3)
    2.783
    """
    from .presets import LAYOUTS  # lazy: presets import the network parser

    check_vehicle(vehicle)
    if not isinstance(event, RoadEvent):
        raise InputTypeError(f"event must be a RoadEvent (Bump, Step, ... of lti.events), got "
                        f"{event!r}"[:300])
    speed = _positive("speed", speed, "m/s")
    s0 = LAYOUTS["S0"]
    (_, A, *_), = design_arrays(vehicle, s0.network, s0.front.vector[None], s0.network,
                                s0.rear.vector[None])
    decay = float(mode_summary(A)[1][0])
    return event.duration(speed) + vehicle.input_lag / speed + max(MIN_TAIL, decay)


def grid_rings(vehicle: HalfCar, designs: Suspension, *, weighted: bool = False,
               point: float | None = None) -> np.ndarray:
    """The ``ring`` of each design's own grid: its :func:`ring_rates` rounded up to 2^k.

    1/s; 0 for a design that does not ring, nan for an unstable one.  Designs of equal
    grid ring share one grid (:func:`event_runs`), and a design's grid depends on the
    design alone.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.
    weighted : bool
        Include the ISO 2631-1 weighting filters' modes.
    point : float, optional
        Body point ahead of the CG, m (implies ``weighted``).

    Returns
    -------
    ndarray, shape (N,)
        1/s.
    """
    rates = ring_rates(vehicle, designs, weighted=weighted, point=point)
    out = np.full(rates.shape, np.nan)
    live = np.isfinite(rates)
    out[live] = _grid_ring(rates[live])
    return out


def event_runs(vehicle: HalfCar, designs: Suspension, event: RoadEvent,
               speed: float, *, window: float, duration: float | str = "auto",
               weighted: bool = False, point: float | None = None,
               side: str = "both") -> list[tuple[np.ndarray, EventBatch]]:
    """Every design on its own grid (:func:`grid_rings`), measured over one window.

    The one computation behind the ``event`` command and the event outputs of
    :class:`lti.problem.DesignProblem` (``check``, ``optimize``): a design's metrics depend
    on the design, the car, the event, the speed and the window alone, never on the other
    designs run with it (the samples in ``[0, window]`` do not depend on how far the run
    goes on).

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s.
    window : float
        End of the measurement period, s (:func:`measurement_period` for a comparison).
    duration : "auto" or float, default "auto"
        Length of the runs, s, at least ``window``; ``"auto"``: until the designs of a
        grid have decayed (at most :data:`MAX_DECAY_TIME` after the event).
    weighted : bool
        Append the ISO 2631-1 weighted accelerations.
    point : float, optional
        Body point ahead of the CG, m, for ``point_acc_wk`` (implies ``weighted``).
    side : {"both", "left", "right"}, default "both"
        A full car's wheels that meet the event (:func:`side_inputs`).

    Returns
    -------
    list of (ndarray, EventBatch)
        The designs (indices into the batch) of each grid, and their run.

    Raises
    ------
    TypeError, ValueError
        As for :func:`event_response_batch`.
    """
    check_vehicle(vehicle)
    point = check_point(vehicle, point)
    weighted = flag("weighted", weighted) or point is not None
    window = _positive("window", window, "s")
    groups = _groups(vehicle, *designs.arrays(), weighted, point, designs.anti_roll)
    rings = np.full(len(designs), np.nan)
    for idx, *_, lam in groups:
        st, _, rg = _summary(lam)
        rings[idx] = np.where(st, _grid_ring(rg), np.nan)
    key = np.where(np.isnan(rings), -1.0, rings)
    out = []
    for k in np.unique(key):
        idx = np.flatnonzero(key == k)
        part = []
        for g_idx, A, E, C, D, lam in groups:
            m = key[g_idx] == k
            if m.any():
                part.append((np.searchsorted(idx, g_idx[m]), A[m], E[m], C[m], D[m], lam[m]))
        out.append((idx, _run_groups(vehicle, part, point if weighted else False, event, speed,
                                     duration=duration, window=window, step=None, coarse=True,
                                     ring=None if k < 0 else float(k), side=side)))
    return out


def _grid_ring(rates: np.ndarray) -> np.ndarray:
    """Ringing rates (1/s, finite) rounded up to a power of two; 0 stays 0."""
    out = np.zeros(rates.shape)
    live = rates > 0
    out[live] = 2.0 ** np.ceil(np.log2(rates[live]))
    return out
