"""The simulation driver: :func:`simulate` (random roads, batched, with statistics) and
:func:`free_response` (deterministic, for convergence checks).

:func:`simulate` validates the request (:class:`~.settings.SimSettings`), judges its step
count and memory (:func:`~.cost.estimate`), builds and checks every case's step matrices
(:mod:`.step_limits`), integrates all cases x seeds together (:class:`~.batch.BatchRun`),
reporting the wall time to ``on_estimate`` once its first chunks are timed
(:func:`~.cost.timed_chunks`), and
reduces the batch means to RMS values with 95 % confidence intervals.  ``progress(done_steps,
total_steps)`` is called after each chunk and changes no number.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy.stats import t as student

from lti._validate import positive_finite
from lti.errors import InputError, InputTypeError, count_text

from ..fluid_inerter import DEFAULT_VEPS
from .batch import BatchRun
from .case import Case
from .cost import MAX_STEPS, SimPlan, planned, timed_chunks, with_cost
from .integrator import Design, Engine, discretise, etd2_step
from .settings import DEFAULT_BATCHES, DEFAULT_BURN_IN, SimSettings, flag
from .step_limits import as_cases, checked_designs, level_refusal

__all__ = ["SimResult", "simulate", "free_response"]


@dataclass(frozen=True)
class SimResult:
    """Simulation output for a batch of cases.

    Attributes
    ----------
    labels : list of str
        The cases' labels, in order.
    rms : ndarray, shape (cases, p)
        RMS over all seeds after the burn-in (the last ``n_run mod batches`` steps are not
        counted), SI units: the half car's six outputs (:data:`lti.model.OUTPUTS`; a quarter
        car's in the same rows), a full car's eleven (:attr:`lti.full_car.FullCar.outputs`).
    ci95 : ndarray, shape (cases, p)
        Half-width of the 95 % confidence interval of ``rms`` (batch means).
    t : ndarray
        Times of the stored samples, s (from the start, burn-in included; runs with
        different ``dt`` and the same ``store_every * dt`` share this grid).  Empty when
        the samples went to a ``sink``.
    y : ndarray, shape (cases, seeds, len(t), len(store))
        Stored samples (every ``store_every`` steps) of the outputs (``rms``'s), then the
        road elevation under each wheel (m: front and rear, a full car's fl, fr, rl, rr),
        the columns picked by ``store``.
    dt : float
        Integration step used, s.
    noise_residual : float
        Largest fraction of a state's per-step noise variance not represented
        (:mod:`.integrator`, "Noise basis").
    batch_ms : ndarray, shape (cases, seeds * batches, p)
        Mean square of each output over each batch of every seed (the batch means that
        ``rms`` and ``ci95`` are made from), SI units squared.
    explicit_gain : ndarray, shape (cases,)
        Largest loop gain ``2 c1 |v| |diag(Cv G0)|`` of the explicit quadratic damping met
        (at most :data:`~.step_limits.EXPLICIT_GAIN_MAX`).
    plan : SimPlan
        The estimate made before the run.
    mean : ndarray, shape (cases, p) or None
        Mean of each output over all seeds after the burn-in, SI units (the travels' mean
        is the strut's mean deflection from its static position: the jacking of asymmetric
        dampers, :mod:`nonlinear.asymmetric_damper`).
    mean_ci95 : ndarray, shape (cases, p) or None
        Half-width of the 95 % confidence interval of ``mean`` (batch means, Student t).
    batch_mean : ndarray, shape (cases, seeds * batches, p) or None
        Mean of each output over each batch of every seed.
    """

    labels: list
    rms: np.ndarray
    ci95: np.ndarray
    t: np.ndarray
    y: np.ndarray
    dt: float
    noise_residual: float
    batch_ms: np.ndarray = field(repr=False)
    explicit_gain: np.ndarray | None = None
    plan: SimPlan | None = None
    mean: np.ndarray | None = None
    mean_ci95: np.ndarray | None = None
    batch_mean: np.ndarray | None = field(default=None, repr=False)


def _statistics(batch_ms: np.ndarray, n_cases: int, n_seeds: int):
    """RMS, 95 % CI half-width (batch means, Student t) and the per-batch mean squares."""
    bm = batch_ms.reshape(n_cases, n_seeds * batch_ms.shape[1], batch_ms.shape[2])
    rms = np.sqrt(bm.mean(axis=1))
    se_ms = bm.std(axis=1, ddof=1) / math.sqrt(bm.shape[1])
    half = student.ppf(0.975, bm.shape[1] - 1) * se_ms  # a zero row (a quarter car's): 0
    return rms, np.divide(half, 2 * rms, out=np.zeros_like(rms), where=rms > 0), bm


def simulate(cases: list[Case], duration: float, *, dt: float | None = None,
             seeds: Sequence[int] = (0,), burn_in: float = DEFAULT_BURN_IN,
             veps: float = DEFAULT_VEPS, store_every: int = 5, batches: int = DEFAULT_BATCHES,
             x0: np.ndarray | None = None, noise_dt: float | None = None,
             store: Sequence[int] | None = None, sink: Callable | None = None,
             progress: Callable[[int, int], object] | None = None,
             measure: bool = True, on_estimate: Callable | None = None) -> SimResult:
    """Simulate every case for every seed, batched, with common random numbers.

    Parameters
    ----------
    cases : Case or list of Case
        All delayed cases must share the speed's delay grid: ``tau/dt`` integer for each.
    duration : float
        Simulated time after the burn-in, s.
    dt : float, optional
        Step, s; default :func:`~.step_limits.default_dt` of the cases.  A step beyond the
        limits of :func:`~.step_limits.check_step` is refused.
    seeds : sequence of int
        Distinct non-negative integers: one white-noise realisation per seed, shared by
        all cases.
    burn_in : float
        Discarded initial time, s (the vehicle starts at rest, the road stationary).
    veps : float
        Friction regularisation velocity, m/s.
    store_every : int
        Keep every n-th sample of the outputs.
    batches : int
        Batch means per seed for the confidence intervals.
    x0 : ndarray, optional
        Initial state, shape (cases × seeds, n), case-major (all seeds of the first case
        first), n the largest augmented state size; for deterministic checks.
    noise_dt : float, optional
        Generate the white noise on this finer grid (``dt`` must be an integer multiple of
        it) and aggregate it exactly, so that runs with different ``dt`` see the same road.
    store : sequence of int, optional
        Which of the columns to keep in ``y`` (the half car's eight: six outputs, front and
        rear road; a full car's fifteen: eleven outputs, the road under each wheel);
        default all; ``()`` keeps none.
    sink : callable, optional
        ``sink(t, y)`` receives each chunk of stored samples (``t`` (k,), ``y`` (cases,
        seeds, k, len(store))) instead of the result holding them (``SimResult.t`` and
        ``y`` are then empty): for streaming long runs to a file.
    progress : callable, optional
        ``progress(done_steps, total_steps)``, steps per run with the burn-in, called after
        each chunk (at most 5000 steps; the last call has ``done_steps == total_steps``),
        e.g. to draw a progress bar.  It changes no number.
    measure : bool
        Measure the wall time per step on this machine on the run's own first chunks
        (:func:`~.cost.timed_chunks`, at most about 0.3 s of them) and report it then (a
        run refused then may have streamed its first samples to the ``sink``); False:
        estimate it from :data:`~.cost.STEP_COST` before starting.  Either way no number
        changes.
    on_estimate : callable, optional
        ``on_estimate(estimate)`` with each :class:`lti.budget.Estimate`
        (:meth:`~.cost.SimPlan.estimates`): the step count per run (against
        :data:`~.cost.MAX_STEPS`) before the step checks, then the wall time (against
        :data:`~.cost.MAX_SECONDS`) once measured; it may raise to stop the run (the
        command line refuses an estimate beyond its limit unless forced).  The
        library itself refuses only a request beyond :data:`~.cost.MAX_MEMORY`.

    Returns
    -------
    SimResult
        RMS values with 95 % confidence intervals, the stored samples and the plan.

    Raises
    ------
    lti.norm.UnstableDesignError
        A design without a stationary response (:mod:`.step_limits`).
    ValueError, TypeError
        Invalid arguments, a step beyond the limits, a request beyond
        :data:`~.cost.MAX_MEMORY`, or a run whose explicit force was too stiff for the step
        (detected while running).

    See Also
    --------
    plan : the cost of a request, before running it.
    lti.norm.rms : the exact stationary RMS of the linear model.

    Notes
    -----
    The RMS is the square root of the mean of the batch mean squares; the confidence
    interval is Student's t on the batch means of the mean square, carried to the RMS to
    first order (``t se / (2 rms)``).

    Examples
    --------
    Four seconds of ISO 8608 class C road at 20 m/s, after two of burn-in, for two seeds,
    with a fluid inerter that has quadratic damping and seal friction:

    >>> import numpy as np
    >>> from lti.scenario import Scenario
    >>> from nonlinear.fluid_inerter import FluidParams
    >>> from nonlinear.simulator import Case, simulate
    >>> case = Case(Scenario(road="C", speed=20.0), "S1", FluidParams(c1=100.0, f0=30.0))
    >>> res = simulate([case], 4.0, burn_in=2.0, seeds=(0, 1), batches=4)
    >>> res.labels, res.dt, res.y.shape
    (['S1'], 0.002, (1, 2, 400, 8))
    >>> [f"{x:.3g}" for x in res.rms[0]]  # body_acc, pitch_acc, travels, tyre loads
    ['0.798', '0.637', '0.0102', '0.0113', '794', '897']
    >>> bool(np.all(res.ci95 < res.rms))
    True
    """
    started = time.perf_counter()
    measure = flag("measure", measure)
    for name, fn in (("progress", progress), ("on_estimate", on_estimate)):
        if fn is not None and not callable(fn):
            raise InputTypeError(f"{name} must be a callable or None, got {fn!r}")
    report = on_estimate or (lambda estimate: None)
    cases = as_cases(cases)
    settings = SimSettings(duration=duration, dt=dt, seeds=seeds, burn_in=burn_in, veps=veps,
                           store_every=store_every, batches=batches, noise_dt=noise_dt,
                           store=store, sink=sink)
    rq, pl, cache = planned(cases, settings)
    for est in pl.estimates(timed=not measure):
        report(est)
    pl.check_memory()
    designs = checked_designs(rq.cases, rq.dt, settings.veps, cache)
    run = BatchRun(rq, designs, x0, pl.chunk_steps)
    if measure:  # the run's own first chunks, as it would run them: no number changes
        per_step = timed_chunks(run, pl.chunk_steps, progress)
        pl = with_cost(pl, per_step, started, rq.total_steps - run.step)
        report(pl.estimates()[1])
    run.advance(rq.total_steps, progress)
    return _result(run, pl)


def _result(run: BatchRun, pl: SimPlan) -> SimResult:
    """The statistics and stored samples of a finished run."""
    rq, out, s = run.rq, run.outputs, run.rq.settings
    nc, ns = len(rq.cases), len(s.seeds)
    rms, ci, bm = _statistics(out.batch_ms / out.per_batch, nc, ns)
    bmean = (out.batch_sum / out.per_batch).reshape(nc, ns * s.batches, out.p)
    mean = bmean.mean(axis=1)
    nb = bmean.shape[1]
    mean_ci = (student.ppf(0.975, nb - 1) * bmean.std(axis=1, ddof=1) / math.sqrt(nb)
               if nb > 1 else np.full(mean.shape, np.nan))
    t = (rq.n_burn * rq.dt + (np.arange(out.n_store) + 1) * s.store_every * rq.dt
         if s.sink is None else np.zeros(0))
    gain = run.eng.quadratic_gain().max(axis=1, initial=0.0).reshape(nc, ns).max(axis=1)
    return SimResult(labels=[c.label for c in rq.cases], rms=rms, ci95=ci, t=t,
                     y=out.y.reshape(nc, ns, out.y.shape[1], len(s.columns)),
                     dt=rq.dt, noise_residual=run.eng.residual, batch_ms=bm,
                     explicit_gain=gain, plan=pl, mean=mean, mean_ci95=mean_ci,
                     batch_mean=bmean)


def free_response(case: Case, x0: npt.ArrayLike, t_end: float, dt: float,
                  force: Callable[[np.ndarray], np.ndarray] | None = None,
                  veps: float = DEFAULT_VEPS) -> np.ndarray:
    """Deterministic ETD2RK integration without road noise (for convergence checks).

    Parameters
    ----------
    case : Case
        The case; its road enters only through the road filter states of ``x0``.
    x0 : ndarray, shape (n,)
        Initial state of the augmented model (vehicle states, then the two road filters; a
        full car's: its states, the coherence filters', then the road filters,
        :func:`~.integrator.two_tracks`).
    t_end, dt : float
        s.
    force : callable, optional
        ``F(v)`` for the inerter ports, N, integrated fully explicitly; default the case's
        fluid law with friction slope levels, as :func:`simulate` does.
    veps : float
        Friction regularisation velocity, m/s.

    Returns
    -------
    ndarray, shape (steps + 1, n)
        The state at ``t = 0, dt, ..., steps * dt``, ``steps = round(t_end / dt)``.

    Raises
    ------
    ValueError
        If ``t_end`` or ``dt`` is not positive and finite, the step count exceeds
        :data:`~.cost.MAX_STEPS`, ``x0`` has the wrong size, ``dt`` does not divide the
        wheelbase delay, or the integration diverged.
    """
    t_end, dt = positive_finite("t_end", t_end), positive_finite("dt", dt)
    steps = int(round(t_end / dt))
    if steps > MAX_STEPS:
        raise InputError(f"t_end/dt = {count_text(steps)} steps > MAX_STEPS = {MAX_STEPS}")
    x = np.asarray(x0, dtype=float).ravel()
    out = np.empty((steps + 1, x.size))
    out[0] = x
    X = x[None, :, None]
    with np.errstate(over="ignore", invalid="ignore"):
        if force is not None:
            d = discretise(case, dt, veps)
            if x.size != d.Phi.shape[0]:
                raise InputError(f"x0 must have {d.Phi.shape[0]} entries, got {x.size}")
            for k in range(steps):
                X = etd2_step(X, d.Phi[None], d.G0[None], d.G1h[None], d.Cv[None], force)
                out[k + 1] = X[0, :, 0]
        else:
            eng = Engine([Design(case, dt, veps)], np.array([0]), veps, level_refusal)
            if x.size != eng.n:
                raise InputError(f"x0 must have {eng.n} entries, got {x.size}")
            for k in range(steps):
                X = eng.step(X)
                out[k + 1] = X[0, :, 0]
    if not np.all(np.isfinite(out[-1])):
        raise InputError(f"simulation diverged: reduce dt (dt = {dt:g} s, case {case.label!r})")
    return out
