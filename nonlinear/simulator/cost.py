"""What a simulation costs: steps, wall time and peak memory, estimated before running it
(:func:`plan`, :class:`SimPlan`), and the limits a request must stay within.

Cost and memory (:func:`plan`)
------------------------------
:func:`~nonlinear.simulator.simulate` estimates steps, wall time and peak memory first and
refuses requests beyond :data:`MAX_MEMORY` (a hard limit); the step count against
:data:`MAX_STEPS` and the wall time against :data:`MAX_SECONDS` go to the caller's
``on_estimate`` (the command line refuses them, unless forced).  Stored histories
can be dropped (``store=()``) or streamed to a ``sink``.  The step count and the memory
are judged first, from the request alone; the wall time after the step checks, from a
measurement.

Wall time, measured on the spot (:func:`timed_chunks`, :func:`measure_step_cost`)
---------------------------------------------------------------------------------
The wall time per step of a batch is measured on this machine now, on the real chunk loop
(:class:`~.batch.BatchRun`: the same engine, road inputs and output sums, all the runs
together), chunk by chunk: the least wall time per step of the first chunks (at least
:data:`CLEAN_CHUNKS`, :data:`CLEAN_SECONDS` in all) during which the process's other
threads were idle, without the discretisation of
friction slope levels met for the first time (cached for the rest of the run).  Idle
other threads matter: every step matrix comes from ``scipy.linalg.expm``, which leaves
OpenBLAS worker threads spinning for about 0.1 s; while they spin they slow the stepping
thread on a quiet machine and displace another job's thread on a busy one, so that a
chunk timed then was up to 2 x the run's cost per step either way (measured).  Where no
chunk is clean within :data:`QUIET_SECONDS` (friction slope levels met one after another,
each new one discretised), the cost of the last chunks is the stepping thread's CPU time
over the share of a core the whole process got (its spinning threads included, so that
what the machine's other load takes is kept; exact with one other busy core, low by the
fair-share model with more).

:func:`~nonlinear.simulator.simulate` times its own first chunks, exactly as it runs them
(the same chunk boundaries, so no number changes and no step is done twice), and judges
:data:`MAX_SECONDS` once they are timed.  :func:`plan` and :func:`measure_step_cost` time
a thrown-away replica of the request's first steps (the same engine on the same road;
chunks of about :data:`CHUNK_SECONDS`), 0.1-0.3 s in all.  Measuring changes no
number: the replica meets the friction slope levels the run meets first and refuses a
failing one as the run would.

The estimate is the wall time already spent (validation, discretisation, step checks,
the timed chunks) plus the remaining steps x the cost per step.  ``measure=False`` skips
the measurement and falls back on :data:`STEP_COST`, a model measured once on the
development machine.

Measured on the 2-core development machine (six requests of 0.7-10 s: S1 alone, S3b with
Table 4 fluid alone and with 16 seeds, 12 linear, 12 Table 4 and 4 locked-seal cases;
three passes each): :func:`~nonlinear.simulator.simulate`'s estimate was 0.88-1.09 x the
wall time on a quiet machine, 0.87-1.16 x with another job's two test workers running,
0.70-1.24 x with those and a busy loop besides (the runs then took twice as long); the
:data:`STEP_COST` model 0.75-1.42 x and 0.36-0.81 x.  :func:`plan`'s shorter replica
0.91-1.22 x quiet, 0.51-1.54 x under that load.  No estimate foresees load that starts
after it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from lti.budget import Estimate
from lti.errors import InputError, InputTypeError, count_text

from ..fluid_inerter import DEFAULT_VEPS
from ..model import build_fluid_model
from .batch import BatchRun
from .case import Case
from .integrator import FRICTION_GAIN_FREE, NB, delay_steps
from .settings import DEFAULT_BATCHES, DEFAULT_BURN_IN, Request, SimSettings, flag, request
from .step_limits import as_cases, check_design, checked_designs, designs_at

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from .event_run import EventRun

__all__ = ["MAX_STEPS", "MAX_SECONDS", "MAX_MEMORY", "STEP_COST", "CHUNK_STEPS",
           "CHUNK_BYTES", "WARM_STEPS", "CHUNK_SECONDS", "QUIET_SECONDS", "CLEAN_SHARE",
           "CLEAN_CHUNKS", "CLEAN_SECONDS", "SimPlan", "estimate", "planned", "timed_chunks",
           "with_cost", "measure_step_cost", "plan"]

#: Most steps integrated between two draws of white noise and two output reductions.
CHUNK_STEPS = 5000
#: Working memory aimed at per chunk, bytes (the chunk shrinks for big batches).
CHUNK_BYTES = 64 * 2**20
#: Most steps per run (burn-in included) before the command line refuses it (unless forced).
MAX_STEPS = 10_000_000
#: Longest estimated wall time before the command line refuses it (unless forced), s.
MAX_SECONDS = 1800.0
#: Largest estimated peak memory simulate accepts (a hard limit), bytes.
MAX_MEMORY = 2 * 2**30
#: Fallback cost model (``measure=False``), s, measured with ``simulate`` on the development
#: machine (2 cores, busy; +-50 %): per step ``fixed + per_run_n2 * runs * n^2`` for the
#: linear stepping, the nonlinear one and the one with friction slope levels;
#: ``per_noise`` per white-noise number drawn; ``setup`` per case (discretisation and step
#: checks), ``setup_levels`` with friction slope levels.  Measured: 2.9 / 4.4 / 9.5 / 32 us
#: per step for 1 / 4 / 16 / 64 linear runs of n = 12, nonlinear 13 / 16 / 24 / 57 us, with
#: levels 40 / 27 / 46 / 106 us.
STEP_COST: dict[str, Any] = {"linear": (2.5e-6, 3.2e-9), "nonlinear": (1.2e-5, 4.9e-9),
             "levels": (2.5e-5, 9.0e-9), "per_noise": 3e-8, "setup": 0.02,
             "setup_levels": 0.06}
#: Steps the replica of the cost measurement runs first, to size its chunks.
WARM_STEPS = 40
#: Wall time a chunk of the replica aims at, s (at most the plan's chunk).
CHUNK_SECONDS = 0.05
#: Longest the measurement waits for the process's other threads to go idle, s.
QUIET_SECONDS = 0.3
#: A chunk is timed when the process's other threads ran less than this share of it.
CLEAN_SHARE = 0.02
#: Fewest chunks timed, and their least wall time in all, s (the least cost per step
#: counts: robust to a few milliseconds the machine disturbed).
CLEAN_CHUNKS = 2
CLEAN_SECONDS = 0.05


@dataclass(frozen=True)
class SimPlan:
    """What a :func:`~nonlinear.simulator.simulate` request costs, estimated before starting it.

    Attributes
    ----------
    dt : float
        Step, s.
    burn_steps, run_steps, steps : int
        Steps per run in the burn-in, after it, and in all.
    runs : int
        Cases x seeds integrated together.
    states : int
        Largest augmented state size n.
    stored_samples : int
        Stored samples per run (0 with a sink: they are streamed).
    seconds : float
        Estimated wall time, s: ``setup_seconds`` plus the steps still to take times
        ``step_seconds`` (all ``steps``, except after the run's own timed chunks, which
        ``setup_seconds`` then holds).
    memory_bytes : int
        Estimated peak memory: ``stored_bytes + working_bytes`` (conservative: the peaks
        measured with tracemalloc were 0.4-0.6 of it).
    stored_bytes, working_bytes : int
        Stored histories (``t`` and ``y``), and the working arrays (state chunks, noise,
        its delay history, step matrices, noise aggregation).
    chunk_steps : int
        Steps per chunk.
    step_seconds : float
        Wall time of one step of all the runs together, s (measured, module docstring, or
        the :data:`STEP_COST` model).
    setup_seconds : float
        Wall time before the estimate, s (measured: already spent, the timed chunks
        included).
    measured : bool
        True: ``step_seconds`` measured on this machine (:func:`measure_step_cost`);
        False: the :data:`STEP_COST` model.
    """

    dt: float
    burn_steps: int
    run_steps: int
    steps: int
    runs: int
    states: int
    stored_samples: int
    seconds: float
    memory_bytes: int
    stored_bytes: int
    working_bytes: int
    chunk_steps: int
    step_seconds: float = float("nan")
    setup_seconds: float = float("nan")
    measured: bool = False

    def estimates(self, *, timed: bool = True) -> tuple[Estimate, ...]:
        """The estimates a caller judges before the run: the step count, then the wall time.

        The step count per run is judged against :data:`MAX_STEPS`, the wall time (s,
        with ``timed``) against :data:`MAX_SECONDS`.

        Parameters
        ----------
        timed : bool, default True
            Whether to give the wall time too (False: it is given once measured).

        Returns
        -------
        tuple of lti.budget.Estimate
        """
        steps = Estimate("this simulation", float(self.steps), limit=MAX_STEPS,
                         unit="steps per run", verb="need",
                         basis=f"dt = {self.dt:.4g} s, {count_text(self.burn_steps)} of "
                               "them burn-in")
        if not timed:
            return (steps,)
        basis = ("measured on this machine" if self.measured else
                 "the STEP_COST model") + f", {self.runs} runs"
        return steps, Estimate("this simulation", self.seconds, limit=MAX_SECONDS,
                               basis=basis)

    def check_memory(self) -> None:
        """Refuse a plan beyond :data:`MAX_MEMORY` (a hard limit: it protects the memory).

        Raises
        ------
        lti.errors.InputError
            Naming the estimate and what to change.
        """
        if self.memory_bytes > MAX_MEMORY:
            raise InputError(
                f"simulate refused: the request needs an estimated "
                f"{self.memory_bytes / 2**20:.4g} MiB ({self.stored_bytes / 2**20:.4g} MiB of "
                f"stored samples) > MAX_MEMORY = {MAX_MEMORY / 2**20:g} MiB; store fewer "
                "columns (store=()), a larger store_every, or stream them to a sink")


def _chunk_bytes_per_step(runs: int, n: int, n_seeds: int, p_sub: int) -> int:
    """Working bytes per step of a chunk: the noise vectors and their two einsum terms, the
    states and their post-burn-in copy (5 n per run), coefficients, outputs and forces
    (about 40 per run), and the fine-step normals and coefficients per seed."""
    return runs * (5 * n + 40) * 8 + n_seeds * (2 * p_sub * NB + 4 * NB) * 8


def _chunk_steps(runs: int, n: int, n_seeds: int, p_sub: int) -> int:
    per_step = _chunk_bytes_per_step(runs, n, n_seeds, p_sub)
    return int(max(1, min(CHUNK_STEPS, CHUNK_BYTES // per_step)))


def estimate(rq: Request) -> SimPlan:
    """Estimate the plan of a request from the request alone, the wall time from the model.

    Parameters
    ----------
    rq : Request
        The resolved request.

    Returns
    -------
    SimPlan
        Steps, memory and chunk size of the request; wall time from :data:`STEP_COST`
        (``measured`` False).
    """
    s = rq.settings
    sizes = [build_fluid_model(c.vehicle, c.suspension, c.fluid) for c in rq.cases]
    parts = max(_road_parts(c) for c in rq.cases)
    n = max(m.n_states + _road_states(c) for m, c in zip(sizes, rq.cases))
    mi = max(m.Bf.shape[1] for m in sizes)
    nonlinear = (any(p.c1 > 0 or p.f0 > 0 for m in sizes for p in m.fluid)
                 or any(c.damper_asymmetry != 1.0 for c in rq.cases))
    runs = len(rq.cases) * len(s.seeds)
    ns = len(s.seeds)
    lags = [delay_steps(c, rq.dt) for c in rq.cases]
    maxlag = max(lags)
    steps = rq.total_steps
    n_store = rq.n_run // s.store_every
    stored = 0 if s.sink is not None else n_store * 8 * (1 + runs * len(s.columns))
    k = _chunk_steps(runs, n, ns, rq.p_sub)
    # friction slope levels are likely when the plain explicit loop gain dt |Cv Bf| f0/veps
    # exceeds FRICTION_GAIN_FREE for some inerter (c2 only lowers it)
    levels = any(np.any(rq.dt * np.abs(np.diag(m.Cv @ m.Bf)) * np.array([p.f0 for p in m.fluid])
                        / s.veps > FRICTION_GAIN_FREE) for m in sizes if m.fluid)
    kind = "levels" if levels else "nonlinear" if nonlinear else "linear"
    fixed, per_run_n2 = STEP_COST[kind]
    sec_step = fixed + per_run_n2 * runs * n * n
    draws = parts * steps * ns * rq.p_sub * NB * (1 + any(c.independent for c in rq.cases))
    setup = STEP_COST["setup_levels" if levels else "setup"] * len(rq.cases)
    seconds = steps * sec_step + draws * STEP_COST["per_noise"] + setup
    working = (k * _chunk_bytes_per_step(runs, n, ns, rq.p_sub)  # one chunk's arrays
               + (maxlag + k) * ns * parts * NB * 8 * 3  # delay history, its concatenation
               + (3200 * rq.p_sub if rq.p_sub > 1 else 0)  # aggregation basis and map
               + runs * (n * n + 2 * n * mi + 2 * n * parts * NB + 8 * n + 6 * s.batches) * 8 * 2
               + maxlag * 8 * 2)  # initial road history of one run
    return SimPlan(dt=rq.dt, burn_steps=rq.n_burn, run_steps=rq.n_run, steps=steps, runs=runs,
                   states=n, stored_samples=0 if s.sink is not None else n_store,
                   seconds=float(seconds), memory_bytes=int(stored + working),
                   stored_bytes=int(stored), working_bytes=int(working), chunk_steps=k,
                   step_seconds=float(seconds - setup) / steps, setup_seconds=float(setup))


def planned(cases: list, settings: SimSettings) -> tuple[Request, SimPlan, dict]:
    """Resolve validated cases and settings and estimate the request's plan.

    Parameters
    ----------
    cases : list of Case
        Validated cases.
    settings : SimSettings
        Validated settings.

    Returns
    -------
    rq : Request
        The request (:func:`~.settings.request`).
    pl : SimPlan
        Its plan from the request alone (:func:`estimate`).
    cache : dict
        The designs built on the way, ``(case index, h) -> Design``.

    Raises
    ------
    UnstableDesignError, ValueError
        As :func:`~.settings.request`.
    """
    cache: dict = {}
    rq = request(cases, settings, cache)
    return rq, estimate(rq), cache


def _discard(t, y) -> None:
    """The replica's sink: the stored samples are gathered as in the run, then dropped."""


def _other_threads_cpu() -> float:
    """CPU time of this process's threads other than the calling one, s."""
    return time.process_time() - time.thread_time()


def timed_chunks(run: BatchRun | EventRun, chunk_steps: int,
                 progress: Callable[[int, int], object] | None = None) -> float:
    """Advance a run chunk by chunk and measure its wall time per step.

    The run advances by chunks of ``chunk_steps`` until at least :data:`CLEAN_CHUNKS` of
    them, and :data:`CLEAN_SECONDS` in all, ran while the process's other threads were
    idle, or :data:`QUIET_SECONDS` have passed.  The discretisation of friction slope
    levels met for the first time is left out of the time.

    Parameters
    ----------
    run : BatchRun or EventRun
        A :class:`~.batch.BatchRun` or any run with its ``step``, ``total_steps``,
        ``stopped``, ``level_seconds``, ``level_cpu`` and ``advance`` (an event run);
        advanced in place.
    chunk_steps : int
        Steps per chunk.
    progress : callable, optional
        ``progress(done_steps, total_steps)``, as for :meth:`~.batch.BatchRun.advance`.

    Returns
    -------
    float
        The least wall time per step of the clean chunks, s; when none was clean, that of
        the last chunks from CPU times (module docstring); nan when the run ended before
        its first chunk.
    """
    clean: list[float] = []
    other: list[float] = []
    start, clean_wall = time.perf_counter(), 0.0
    while (run.step < run.total_steps and not run.stopped
           and (len(clean) < CLEAN_CHUNKS or clean_wall < CLEAN_SECONDS)):
        t, cpu, proc = time.perf_counter(), time.thread_time(), time.process_time()
        lev, lev_cpu, first = run.level_seconds, run.level_cpu, run.step
        run.advance(chunk_steps, progress)
        wall = time.perf_counter() - t
        steps, lev = run.step - first, run.level_seconds - lev
        cpu, proc = time.thread_time() - cpu, time.process_time() - proc
        if steps and proc - cpu <= CLEAN_SHARE * wall:
            clean.append(max(wall - lev, 0.0) / steps)
            clean_wall += wall
        elif steps:  # the stepping thread's CPU time over the process's share of a core
            share = max(min(1.0, proc / max(wall, 1e-9)), 0.05)
            other.append(max(cpu - (run.level_cpu - lev_cpu), 0.0) / steps / share)
        if time.perf_counter() - start > QUIET_SECONDS:
            break
    return min(clean or other[-CLEAN_CHUNKS:] or [float("nan")])


def _replica_cost(rq: Request, designs: list, x0, chunk_steps: int) -> float:
    """:func:`timed_chunks` on a thrown-away replica of the request's first steps, in
    chunks of about :data:`CHUNK_SECONDS` (at most ``chunk_steps``, the plan's)."""
    probe = replace(rq, settings=replace(rq.settings, sink=_discard, batches=1), n_burn=0,
                    n_run=MAX_STEPS)  # every step counted: the outputs' cost too
    run = BatchRun(probe, designs, x0, chunk_steps, probe=True)
    t = time.perf_counter()
    run.advance(min(WARM_STEPS, chunk_steps))
    warm = max(time.perf_counter() - t - run.level_seconds, 0.0) / max(run.step, 1)
    chunk = int(min(chunk_steps, max(1, CHUNK_SECONDS / max(warm, 1e-9))))
    run.chunk_steps = chunk
    per_step = timed_chunks(run, chunk)
    return warm if math.isnan(per_step) else per_step


def with_cost(pl: SimPlan, per_step: float, started: float, remaining: int) -> SimPlan:
    """Return a plan with a measured cost per step.

    The estimate is the wall time since ``started`` plus ``remaining`` steps at
    ``per_step``.

    Parameters
    ----------
    pl : SimPlan
        The plan from the request alone.
    per_step : float
        Measured wall time per step of all the runs, s.
    started : float
        :func:`time.perf_counter` when the request started, s.
    remaining : int
        Steps per run still to integrate.

    Returns
    -------
    SimPlan
        ``pl`` with ``seconds``, ``step_seconds``, ``setup_seconds`` replaced and
        ``measured`` True.
    """
    setup = time.perf_counter() - started
    rest = remaining * per_step if remaining else 0.0
    return replace(pl, seconds=setup + rest, step_seconds=per_step, setup_seconds=setup,
                   measured=True)


def measure_step_cost(cases: Case | Sequence[Case], settings: SimSettings | None = None, *,
                      x0: np.ndarray | None = None) -> float:
    """Wall time of one step of a batch, s, measured now on this machine (module docstring).

    Parameters
    ----------
    cases : Case or sequence of Case
        The cases, integrated together for all the seeds of ``settings``.
    settings : SimSettings, optional
        The request (its step, seeds, veps, noise grid and stored columns matter; default
        ``SimSettings(60.0)``).
    x0 : ndarray, optional
        Initial state, as for :func:`~nonlinear.simulator.simulate`.

    Returns
    -------
    float
        Seconds per step of all the runs (cases x seeds) together.

    Raises
    ------
    TypeError
        If ``settings`` is not a SimSettings or None, or ``cases`` is not a Case or a
        sequence of Case.
    UnstableDesignError, ValueError
        As :func:`~nonlinear.simulator.simulate`: a design without a stationary response,
        or a step beyond the limits.
    """
    cases = as_cases(cases)
    if settings is None:
        settings = SimSettings(60.0)
    if not isinstance(settings, SimSettings):
        raise InputTypeError(f"settings must be a SimSettings or None, got {settings!r}")
    rq, pl, cache = planned(cases, settings)
    designs = checked_designs(rq.cases, rq.dt, settings.veps, cache)
    return _replica_cost(rq, designs, x0, pl.chunk_steps)


def plan(cases: Case | Sequence[Case], duration: float, *, dt: float | None = None,
         seeds: Sequence[int] = (0,), burn_in: float = DEFAULT_BURN_IN, veps: float = DEFAULT_VEPS,
         store_every: int = 5, batches: int = DEFAULT_BATCHES, noise_dt: float | None = None,
         store: Sequence[int] | None = None, sink: Callable | None = None,
         measure: bool = True) -> SimPlan:
    """Estimate the steps, wall time and peak memory of a simulate request.

    Takes the arguments of :func:`~nonlinear.simulator.simulate` (validated the same way)
    and integrates only the short measurement of :func:`measure_step_cost` (``measure=False``:
    nothing, and the wall time from :data:`STEP_COST`).  Neither is done for a request
    already beyond :data:`MAX_STEPS` or :data:`MAX_MEMORY`, nor for one whose step fails
    the step limits (``simulate`` refuses it); the plan then keeps the :data:`STEP_COST`
    wall time (``measured`` False).  ``SimPlan.estimates()`` gives the step count and the
    wall time to judge against :data:`MAX_STEPS` and :data:`MAX_SECONDS`.

    Parameters
    ----------
    cases : Case or sequence of Case
        The cases of the request.
    duration : float
        Simulated time after the burn-in, s.
    dt : float, optional
        Step, s; default :func:`~.step_limits.default_dt` of the cases.
    seeds : sequence of int, default (0,)
        Distinct non-negative seeds.
    burn_in : float, default DEFAULT_BURN_IN
        Discarded initial time, s.
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity, m/s.
    store_every : int, default 5
        Keep every n-th sample of the outputs.
    batches : int, default DEFAULT_BATCHES
        Batch means per seed.
    noise_dt : float, optional
        Finer white-noise grid, s (``dt`` an integer multiple of it).
    store : sequence of int, optional
        Stored columns (default all: eight, a full car's fifteen).
    sink : callable, optional
        ``sink(t, y)`` streaming the stored samples (then none are held).
    measure : bool, default True
        Measure the wall time per step on this machine; False: the :data:`STEP_COST`
        model.

    Returns
    -------
    SimPlan
        The estimate.

    Raises
    ------
    UnstableDesignError
        If a design has no stationary response.
    ValueError, TypeError
        Invalid arguments, as :func:`~nonlinear.simulator.simulate`.

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.simulator import Case, plan
    >>> p = plan(Case(Scenario(road="C", speed=20.0), "S1"), 60.0, seeds=(0, 1, 2, 3),
    ...          measure=False)
    >>> p.dt, p.steps, p.runs, p.states, p.stored_samples
    (0.002, 40000, 4, 12, 6000)
    >>> [e.exceeded for e in p.estimates()]
    [False, False]
    """
    started = time.perf_counter()
    measure = flag("measure", measure)
    cases = as_cases(cases)
    settings = SimSettings(duration=duration, dt=dt, seeds=seeds, burn_in=burn_in, veps=veps,
                           store_every=store_every, batches=batches, noise_dt=noise_dt,
                           store=store, sink=sink)
    rq, pl, cache = planned(cases, settings)
    if not measure or pl.steps > MAX_STEPS or pl.memory_bytes > MAX_MEMORY:
        return pl
    designs = designs_at(rq.cases, rq.dt, settings.veps, cache)
    if not all(check_design(d).ok for d in designs):
        return pl
    return with_cost(pl, _replica_cost(rq, designs, None, pl.chunk_steps), started, pl.steps)


def _road_filters(case: Case) -> list:
    """The denominators of a case's road parts' coherence filters: the half (and quarter)
    car's one part without one, a full car's of nonzero spectrum
    (:func:`lti.tracks.road_parts`)."""
    if case.vehicle.kind != "full":
        return [np.ones(1)]
    from lti.tracks import road_parts, track_width  # lazy: a full car's only

    coherence = case.scenario.coherence
    assert coherence is not None  # a full car's scenario sets it
    return [den for _, (_, den) in road_parts(coherence, track_width(case.vehicle),  # type: ignore[arg-type]
                                              case.speed)]


def _road_parts(case: Case) -> int:
    """A case's independent road parts: 1, or a full car's of nonzero spectrum."""
    return len(_road_filters(case))


def _road_states(case: Case) -> int:
    """The states a case's road adds to its model: per part, its front and rear copy of the
    road filter and of its coherence filter (as many states as its poles)."""
    return sum(2 * len(den) for den in _road_filters(case))
