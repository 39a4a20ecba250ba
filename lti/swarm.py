"""Particle swarm optimisation, vectorised over the swarm, and the tuner of a design problem.

PSO defaults (global-best topology, Clerc & Kennedy 2002 constriction values)
-----------------------------------------------------------------------------
* inertia ``w = 0.7298``, cognitive ``c1 = 1.49618``, social ``c2 = 1.49618``;
* positions are searched in the unit box (each parameter scaled by its bounds);
* velocity clamped to ``vmax = 0.2`` of each range per iteration;
* bounds handled by absorbing walls: a particle that leaves the box is put back on the
  wall and that velocity component is zeroed;
* the initial swarm is uniform in the box (the first particle can be seeded with a known
  design via ``x0``); initial velocities are uniform in ``[-vmax, vmax]``.

One call of the objective per iteration evaluates the whole swarm (an ``(N, d)`` array).
Everything random comes from ``numpy.random.default_rng(seed)``: the same seed gives the
same result bit for bit.  Non-finite objective values (unstable designs) are never chosen
as personal or global bests.

Constraints: the objective may return ``(f, violation)``; personal and global bests are
then chosen by Deb's feasibility rules (Deb 2000): feasible (violation 0) beats
infeasible, two feasible compare by ``f``, two infeasible by their violation.  Without
violations the comparisons are exactly the plain ones.

The tuner (:func:`tune`, :func:`optimize`) runs this PSO on a
:class:`lti.problem.DesignProblem`, with restarts that detect stuck runs, fixed values,
equal front and rear values and a start design; it never returns an infeasible design
(:class:`lti.problem.Infeasible`).  Its bounds are the problem's
(:func:`lti.problem.default_bounds`: the paper's ranges).

Runs that confirm themselves: :func:`run_plan` is the one rule of how many runs a tuning
makes (the catalogue's and ``halfcar optimize``'s): the runs asked for, then more while no
two agree within :data:`AGREE` (:func:`confirmed`), up to :data:`MORE_RUNS` times as many;
without a number, :data:`CONFIRM_RUNS` to begin with.

Interrupts: a ``KeyboardInterrupt`` (Ctrl-C) during :func:`pso` becomes
:class:`PSOInterrupted`, which carries the best position so far, and during :func:`tune`
:class:`TuningInterrupted`, which carries the best feasible design so far (re-evaluated,
never confirmed); both are ``KeyboardInterrupt`` subclasses.
"""

from __future__ import annotations

import hashlib
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import positive_int, validate_fields
from .assessment import (
    baseline_json,
    baseline_lines,
    evaluate,
    event_lines,
    events_json,
    flight_words,
)
from .budget import MAX_PARTICLES, MAX_SECONDS, Estimate, measure
from .errors import InputError
from .fitness import Objective, WeightsSpec
from .network import Network, Strut
from .norm import flag
from .problem import EXACT, Constraint, DesignProblem, Infeasible, StationaryModel
from .rendering import Result, inputs
from .scenario import Scenario
from .static import static_json, static_lines, static_response
from .suspension import Suspension

__all__ = ["PSOOptions", "PSOResult", "pso", "optimize", "OptimizedLayout", "tune",
           "estimate_tuning", "derive_seed", "confirmed", "AGREE", "ON_BOUND",
           "seconds_per_design", "swarm_seconds_per_design", "ESTIMATE_DESIGNS",
           "SWARM_MEASURE_MAX", "deb_order", "CONFIRM_RUNS", "MORE_RUNS", "run_plan",
           "PSOInterrupted", "TuningInterrupted", "case_rows", "events_of",
           "runs_text", "option", "SIMULATE_NOTE", "FLIGHT"]


@dataclass(frozen=True)
class PSOOptions:
    """PSO settings; see the module docstring for the meaning of each.

    Attributes
    ----------
    particles : int, default 40
        Swarm size, 1 to :data:`lti.budget.MAX_PARTICLES`.
    iterations : int, default 200
        Number of velocity updates after the initial swarm, at least 1.
    inertia : float, default 0.7298
        Inertia weight ``w`` (non-negative; Clerc & Kennedy 2002).
    cognitive : float, default 1.49618
        Cognitive (personal-best) acceleration ``c1``, non-negative.
    social : float, default 1.49618
        Social (global-best) acceleration ``c2``, non-negative.
    vmax : float, default 0.2
        Velocity clamp per iteration, as a fraction of each parameter's range.

    Raises
    ------
    TypeError
        If ``particles`` or ``iterations`` is not an integer, or a coefficient is not a
        number.
    ValueError
        If a count is out of range or a coefficient is negative or not finite.

    References
    ----------
    .. [1] M. Clerc and J. Kennedy, "The particle swarm -- explosion, stability, and
       convergence in a multidimensional complex space", IEEE Trans. Evolutionary
       Computation 6(1), 2002, 58-73.
    """

    particles: int = 40
    iterations: int = 200
    inertia: float = 0.7298
    cognitive: float = 1.49618
    social: float = 1.49618
    vmax: float = 0.2

    def __post_init__(self) -> None:
        object.__setattr__(self, "particles", positive_int("particles", self.particles,
                                                           MAX_PARTICLES))
        object.__setattr__(self, "iterations", positive_int("iterations", self.iterations))
        validate_fields(self, nonnegative=("inertia", "cognitive", "social", "vmax"))


@dataclass(frozen=True)
class PSOResult:
    """Outcome of :func:`pso`.

    Attributes
    ----------
    x : ndarray, shape (d,)
        Best position found (in the caller's units).
    f : float
        Its objective value.
    history : ndarray, shape (iterations + 1,)
        Global-best value after initialisation and after each iteration.
    evaluations : int
        Number of objective evaluations (designs), ``particles * (iterations + 1)``.
    violation : float
        The best position's constraint violation (0: feasible).
    """

    x: np.ndarray
    f: float
    history: np.ndarray
    evaluations: int
    violation: float = 0.0


def pso(func: Callable[[np.ndarray], np.ndarray], lo: npt.ArrayLike, hi: npt.ArrayLike,
        options: PSOOptions = PSOOptions(), *, seed: int | None = 0,
        x0: npt.ArrayLike | None = None, progress: bool | None = None) -> PSOResult:
    """Minimise ``func`` over the box ``[lo, hi]`` with a vectorised global-best PSO.

    Parameters
    ----------
    func : callable
        Maps an ``(N, d)`` array of positions to ``(N,)`` values, or to a pair of ``(N,)``
        arrays ``(values, violations)`` (0 feasible; Deb's rules, module docstring);
        ``inf``/``nan`` mark points without a value.
    lo, hi : array_like, shape (d,)
        Bounds (``lo < hi``).
    options : PSOOptions, default ``PSOOptions()``
        Swarm size, iterations and coefficients.
    seed : int, optional
        Seed of ``numpy.random.default_rng`` (default 0; None draws fresh entropy).
    x0 : array_like, shape (d,), optional
        A known design to place as the first particle.
    progress : bool, optional
        Show a tqdm progress bar; default: only when stderr is a terminal.

    Returns
    -------
    PSOResult
        The best position, its value and violation, and the global-best history.

    Raises
    ------
    ValueError
        If ``lo`` and ``hi`` are not 1-d arrays of equal length with ``lo < hi``.

    References
    ----------
    .. [1] M. Clerc and J. Kennedy, "The particle swarm -- explosion, stability, and
       convergence in a multidimensional complex space", IEEE Trans. Evolutionary
       Computation 6(1), 2002, 58-73.
    .. [2] K. Deb, "An efficient constraint handling method for genetic algorithms",
       Computer Methods in Applied Mechanics and Engineering 186, 2000, 311-338.

    Examples
    --------
    The minimum of ``sum((x - 0.3)**2)`` is at ``x = (0.3, 0.3)``:

    >>> import numpy as np
    >>> from lti.swarm import PSOOptions, pso
    >>> res = pso(lambda X: ((X - 0.3) ** 2).sum(axis=1), [-1, -1], [1, 1],
    ...           PSOOptions(particles=10, iterations=30), seed=0, progress=False)
    >>> np.round(res.x, 2), res.evaluations
    (array([0.3, 0.3]), 310)
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != hi.shape or lo.ndim != 1 or not np.all(lo < hi):
        raise InputError("lo and hi must be 1-d arrays of equal length with lo < hi")
    rng = np.random.default_rng(seed)
    d, n = lo.size, options.particles
    span = hi - lo

    def evaluate(u):
        out = func(lo + u * span)
        f, v = (out if isinstance(out, tuple) else (out, None))
        f = np.asarray(f, dtype=float)
        f = np.where(np.isfinite(f), f, np.inf)
        v = np.zeros(f.shape) if v is None else np.asarray(v, dtype=float)
        return f, np.where(np.isnan(v), np.inf, v)

    u = rng.random((n, d))
    if x0 is not None:
        u[0] = np.clip((np.asarray(x0, dtype=float) - lo) / span, 0.0, 1.0)
    vel = rng.uniform(-options.vmax, options.vmax, (n, d))
    if progress is None:
        progress = sys.stderr.isatty()
    history: list[float] = []
    pbest = pval = pviol = np.empty(0)
    steps = range(options.iterations)
    try:
        f, v = evaluate(u)
        pbest, pval, pviol = u.copy(), f.copy(), v.copy()
        g = _best(pval, pviol)
        history.append(pval[g])
        if progress:
            from tqdm import tqdm  # lazy: only on a terminal

            steps = tqdm(steps, desc="PSO", unit="it", leave=False)
        for _ in steps:
            r1, r2 = rng.random((n, d)), rng.random((n, d))
            vel = (options.inertia * vel + options.cognitive * r1 * (pbest - u)
                   + options.social * r2 * (pbest[g] - u))
            np.clip(vel, -options.vmax, options.vmax, out=vel)
            u = u + vel
            out = (u < 0.0) | (u > 1.0)
            vel[out] = 0.0
            np.clip(u, 0.0, 1.0, out=u)
            f, v = evaluate(u)
            better = np.where((v == 0.0) & (pviol == 0.0), f < pval, v < pviol)
            pbest[better], pval[better], pviol[better] = u[better], f[better], v[better]
            g = _best(pval, pviol)
            history.append(pval[g])
    except KeyboardInterrupt as e:
        partial = None
        if history:  # the swarm was evaluated: its bests are set
            g = _best(pval, pviol)
            partial = PSOResult(x=lo + pbest[g] * span, f=float(pval[g]),
                                history=np.array(history), evaluations=n * len(history),
                                violation=float(pviol[g]))
        raise PSOInterrupted(partial, e) from None
    finally:
        if hasattr(steps, "close"):  # a tqdm bar: cleared also on an interrupt
            steps.close()
    return PSOResult(x=lo + pbest[g] * span, f=float(pval[g]), history=np.array(history),
                     evaluations=n * (options.iterations + 1), violation=float(pviol[g]))


class PSOInterrupted(KeyboardInterrupt):
    """A :func:`pso` run was interrupted (Ctrl-C); its best position so far is kept.

    Parameters
    ----------
    result : PSOResult or None
        The best position after the last complete evaluation of the swarm (``history``
        and ``evaluations`` so far; its ``f`` and ``violation`` as recorded, which an
        interrupt in the middle of an update may leave stale: re-evaluate ``x`` to be
        sure); None if the interrupt came before the first evaluation.
    interrupt : KeyboardInterrupt, optional
        The interrupt itself (the command line's SIGTERM is a subclass).

    Attributes
    ----------
    result : PSOResult or None
        As given.
    interrupt : KeyboardInterrupt
        As given (a plain ``KeyboardInterrupt`` if none was).
    """

    def __init__(self, result: PSOResult | None = None,
                 interrupt: KeyboardInterrupt | None = None):
        super().__init__("interrupted")
        self.result = result
        self.interrupt = KeyboardInterrupt() if interrupt is None else interrupt


def deb_order(f: npt.ArrayLike, violation: npt.ArrayLike) -> np.ndarray:
    """Return the indices that sort candidates by Deb's feasibility rules.

    Feasible candidates (violation 0) come first, by ``f``; then the infeasible ones by
    violation, equal violations by ``f``; full ties keep their order.

    Parameters
    ----------
    f : array_like, shape (N,)
        Objective values.
    violation : array_like, shape (N,)
        Constraint violations, 0 for a feasible candidate.

    Returns
    -------
    ndarray of int, shape (N,)
        The sorting indices, best first.

    References
    ----------
    .. [1] K. Deb, "An efficient constraint handling method for genetic algorithms",
       Computer Methods in Applied Mechanics and Engineering 186, 2000, 311-338.

    Examples
    --------
    >>> from lti.swarm import deb_order
    >>> deb_order([3.0, 1.0, 2.0, 0.5], [0.0, 0.0, 0.1, 0.2])
    array([1, 0, 2, 3])
    """
    return np.lexsort((np.asarray(f, dtype=float), np.asarray(violation, dtype=float)))


def _best(f: np.ndarray, violation: np.ndarray) -> int:
    if not np.any(violation):  # no constraint violated: the plain argmin, bit for bit
        return int(np.argmin(f))
    return int(deb_order(f, violation)[0])


@dataclass(frozen=True, repr=False)
class OptimizedLayout(Result):
    """Outcome of :func:`optimize` and :func:`tune`: the best design and how it was found.

    ``to_dict()`` is the JSON ``halfcar optimize`` prints and ``str()`` its text.

    Attributes
    ----------
    problem : DesignProblem
        What was minimised (scenario, objective, constraints, bounds, model).
    result : PSOResult
        The best run, with ``x`` holding every value (front then rear).
    suspension : Suspension
        The best design (one design: :attr:`front`, :attr:`rear`).
    restarts : tuple of float
        Best J of every run, in seed order (``seed, seed + 1, ...``): their spread shows a
        stuck run.
    at_bounds : tuple of str
        Values that ended within :data:`ON_BOUND` of a bound (``"front.k"``, ...;
        ``"both.k"`` with ``same_front_rear``): the bound, not the physics, decided them.
    confirmed : bool
        A second run reached the best J within :data:`AGREE` (relative).
    active : tuple of str
        Constraints active at the optimum (:meth:`lti.problem.DesignProblem.active`).
    plan : (int, int)
        The runs asked for and the most that could be made (:func:`run_plan`).
    options : PSOOptions
        The swarm of every run.
    seed : int or None
        Seed of the first run.
    same_front_rear : bool
        Whether the values were held equal on both axles.
    interrupted : str or None
        For the best design of an interrupted tuning: which run was interrupted.
    details : object or None
        The model's report on the design (a fluid inerter's linearisation,
        :meth:`nonlinear.fluid_tuning.LinearisedFluid.details`): ``to_dict()`` and ``lines()``.
    events : dict or None
        With road events: ``{"events": [...], "values": {output: {"design", "S0"}}}``, the
        worst over the events of the design and of the baseline (SI; the key
        ``"baseline"`` for a baseline other than S0).
    names : mapping
        How the caller names its inputs, for the text and the ``inputs`` echo
        (:meth:`named`): ``layout`` and ``fluid`` (as typed), ``vehicle`` (the vehicle
        lines), ``options`` (``{parameter: the caller's name}``, e.g. ``restarts``, used in
        the warnings), ``recheck`` (a command that re-checks the design by simulation),
        ``simulate_note`` and ``flight`` (where to go beyond the linear model's range).
    """

    problem: DesignProblem
    result: PSOResult
    suspension: Suspension
    restarts: tuple = ()
    at_bounds: tuple = ()
    confirmed: bool = False
    active: tuple = ()
    plan: tuple = (1, 1)
    options: PSOOptions = PSOOptions()
    seed: int | None = 0
    same_front_rear: bool = False
    interrupted: str | None = None
    details: Any = None
    events: dict | None = None
    names: Mapping = field(default_factory=dict)

    @property
    def J(self) -> float:
        """The best objective value."""
        return self.result.f

    @property
    def front(self) -> Strut:
        """The best design's front strut."""
        return self.suspension.front

    @property
    def rear(self) -> Strut:
        """The best design's rear strut."""
        return self.suspension.rear

    def named(self, **names: Any) -> OptimizedLayout:
        """The same result, with the caller's names of its inputs (:attr:`names`).

        Parameters
        ----------
        **names : dict, optional
            Keys of :attr:`names` (``layout``, ``fluid``, ``vehicle``, ``options``,
            ``recheck``, ``simulate_note``, ``flight``), replacing those given before.

        Returns
        -------
        OptimizedLayout
            A copy; the design and its figures are the same.
        """
        return replace(self, names={**self.names, **names})

    @cached_property
    def _ev(self):
        return self.problem.evaluate(np.asarray(self.result.x, dtype=float)[None])

    @property
    def baseline_breaks(self) -> tuple[str, ...]:
        """The constraints the problem's baseline breaks, as text (``()``: none).

        :meth:`lti.problem.DesignProblem.baseline_breaks`: the baseline (S0 by default) is
        held to the constraints the design is; J is relative to it all the same.
        """
        return self.problem.baseline_breaks()

    @property
    def _fluid(self) -> bool:
        return getattr(self.problem.model, "name", "exact") != "exact"

    def warnings(self) -> list[str]:
        """What keeps the result from being a confirmed optimum, then the range warnings.

        Returns
        -------
        list of str
            The confirmation's warnings (an interrupted tuning, runs that disagree), then
            each case and axle where the design's figures are beyond the linear model's
            range (:func:`lti.assessment.range_warnings_of`, the rule of ``check``).
        """
        return self._confirmation() + self._ranges()

    def _confirmation(self) -> list[str]:
        if self.interrupted is not None:
            return [f"{self.interrupted}: the best design found so far, not an optimum"]
        if self.result.evaluations == 1 or self.confirmed:  # all values fixed, or two agree
            return []
        js = self.restarts
        if len(js) == 1:
            return [f"one run only ({option(self.names, 'restarts')} {len(js)}): no second "
                    f"run confirms that J = {self.J:.6g} is the optimum; without "
                    f"{option(self.names, 'restarts')}, runs are made until two agree"]
        return [f"the {len(js)} runs disagree (J from {min(js):.6g} to {max(js):.6g}; no "
                f"two within {100 * AGREE:g} %): the best found may not be the optimum; add "
                f"{option(self.names, 'restarts')} or {option(self.names, 'iterations')}"]

    def _ranges(self) -> list[str]:
        from .assessment import range_warnings_of  # lazy: the assessment's rule

        p, many, out = self.problem, len(self.problem.cases) > 1, []
        for k, (ld, c) in enumerate(p.cases):
            values = {n: float(self._ev.values[0, k, i]) for i, n in enumerate(p.outputs)}
            label = f"{c.label} / {ld.name or 'vehicle'}"
            sag = static_response(ld.vehicle, self.suspension).sag
            out += [w.message for w in range_warnings_of(ld.vehicle, values, sag, label,
                                                         f" on {label}" if many else "")]
        return out

    def _statics(self) -> list[dict]:
        return [static_json(static_response(ld.vehicle, self.suspension), ld.vehicle)
                for ld in self.problem.loads]

    def _inputs(self) -> dict:
        p = self.problem
        ld, c = p.cases[0]
        coherence = p.scenario.coherence
        return inputs("optimize", vehicle=ld.vehicle.as_dict(), road=c.road.as_dict(),
                      speed=c.speed, independent=p.independent,
                      **({"coherence": str(coherence)} if coherence is not None else {}),
                      **({"anti_roll": p.anti_roll.expression} if p.anti_roll else {}),
                      layout=self.names.get("layout", self.suspension.layout),
                      weights=dict(p.weights), travel=p.travel,
                      particles=self.options.particles, iterations=self.options.iterations,
                      seed=self.seed, restarts=self.plan[0], max_restarts=self.plan[1],
                      same_front_rear=self.same_front_rear, bounds=dict(p.bounds),
                      fluid=self.names.get("fluid", getattr(p.model, "label", None)),
                      constraints=p.describe()["constraints"])

    def to_dict(self) -> dict:
        """Every value of the JSON ``halfcar optimize`` prints (SI units).

        Returns
        -------
        dict
            ``layout``, ``front``, ``rear``, ``J``, ``rms``, ``J_terms``, ``restarts``,
            ``confirmed``, ``at_bounds``, ``static``, ``active_constraints``, ``warnings``;
            as they apply ``interrupted``, ``static_by_load``, ``fluid`` (the model's
            details), ``conditions`` and ``aggregate`` (several cases), ``events``; then
            ``inputs``.
        """
        p, ev = self.problem, self._ev
        statics = self._statics()
        rear = {"rear": self.rear.as_dict()} if p.scenario.car != "quarter" else {}  # 1 strut
        if p.anti_roll is not None:  # a full car's tuned anti-roll networks
            rear["anti_roll"] = self.suspension.to_dict()["anti_roll"]
        out = {"layout": p.network.expression, "front": self.front.as_dict(), **rear,
               "J": self.result.f,
               "rms": {n: float(v) for n, v in zip(p.outputs, ev.values[0, 0])},
               "J_terms": {"weighted": float(ev.terms[0, 0]),
                           "travel_penalty": float(ev.terms[0, 1])},
               "restarts": list(self.restarts), "confirmed": bool(self.confirmed),
               "at_bounds": list(self.at_bounds), "static": statics[0],
               "active_constraints": list(self.active), "warnings": self.warnings()}
        if self.interrupted is not None:
            out["interrupted"] = self.interrupted
        if len(p.loads) > 1:
            out["static_by_load"] = {ld.name or f"load {i + 1}": st
                                     for i, (ld, st) in enumerate(zip(p.loads, statics))}
        if self.details is not None:
            out["fluid"] = self.details.to_dict()
        if len(p.cases) > 1:
            out["conditions"] = case_rows(p, self.result.x)
            out["aggregate"] = {"J": self.result.f, "method": p.aggregate}
        if self.events is not None:
            out["events"] = self.events
        out.update(baseline_json(p, self.baseline_breaks))
        out["inputs"] = self._inputs()
        return out

    def __str__(self) -> str:
        p, ev, opts = self.problem, self._ev, self.options
        cond, one = p.conditions[0], len(p.cases) == 1
        rms = {n: float(v) for n, v in zip(p.outputs, ev.values[0, 0])}
        J, pen = (float(v) for v in ev.terms[0])
        lines = []
        if self.interrupted is not None:
            lines.append(f"{self.interrupted}: the best design found so far (not an optimum)")
        lines.append(f"layout {self.names.get('layout', self.suspension.layout)}  network "
                     f"{p.network.expression}")
        lines += list(self.names.get("vehicle", ()))
        fluid = self.names.get("fluid", getattr(p.model, "label", None))
        lines.append(f"PSO: {opts.particles} particles x {opts.iterations} iterations x "
                     f"{runs_text(self.plan)} from seed {self.seed}, travel condition "
                     f"{p.travel}, "
                     + (f"road {cond.road.name} at {cond.speed:g} m/s" if one else
                        f"{len(p.conditions)} condition(s) x {len(p.loads)} load(s) "
                        f"({p.aggregate} of J over the cases)")
                     + ("" if p.scenario.coherence is None else
                        f", two tracks of coherence {p.scenario.coherence}")
                     + (f", fluid inerters ({fluid}) by statistical linearisation"
                        if self._fluid else ""))
        lines += ([f"front {_values_text(self.front)}", f"rear  {_values_text(self.rear)}"]
                  if p.scenario.car != "quarter" else [f"strut {_values_text(self.front)}"])
        lines += [f"anti-roll {ax} {s.network.expression!r} {_values_text(s)}"
                  for ax, s in self.suspension.anti_roll_struts().items()]
        if self.details is not None:
            lines += self.details.lines()
        if not one:
            lines.append("per case (condition, load, share, J): " + "; ".join(
                f"{r['condition']} {r['load']} {r['share']:.3g} {r['J']:.4f}"
                for r in case_rows(p, self.result.x)))
            lines.append("RMS on the first case:")
        w = max(16, *(len(k) + 2 for k in p.outputs))
        name = p.baseline_name
        lines.append(f"{'output':<{w}}{'unit':<9}{'value':>12}{name:>12}{'change':>9}")
        for k, b in zip(p.outputs, p.baseline[0]):
            change = (f"{100 * (rms[k] / b - 1):>8.1f}%" if b and np.isfinite(b * rms[k])
                      else "")
            lines.append(f"{k:<{w}}{outputs.unit(k):<9}{rms[k]:>12.5g}{b:>12.5g}{change}")
        if p.event_outputs:
            lines.append("(RMS on the random road; the event_* rows: the worst over the road "
                         "events, each over a window of "
                         + ", ".join(f"{e.duration:.3g} s" for e in p.events) + ")")
        lines.append(f"J (normalised so {name} = 1{', linearised' if self._fluid else ''}): "
                     f"{J:.4f}" + (f"  + travel penalty {pen:.4f} = {J + pen:.4f}"
                                   if p.travel == "penalty" else ""))
        js = self.restarts
        if len(js) > 1:
            spread = max(js) - min(js)
            lines.append(f"restarts: J from {min(js):.4f} to {max(js):.4f}"
                         + (" (consistent)" if spread <= AGREE * min(js) else
                            f" (spread {spread:.4f}: some runs got stuck"
                            + ("; the two best agree)" if self.confirmed else ")")))
        if self.interrupted is None:  # an interrupt: said on top
            lines += [f"warning: {t}" for t in self._confirmation()]
        ranges = self._ranges()
        lines += [f"warning: {t}" for t in ranges]
        if ranges:
            lines.append(f"  {self.names.get('simulate_note', SIMULATE_NOTE)}")
        if self.events is not None:
            lines += event_lines(self.events, flight_words(p.scenario,
                                                           self.names.get("flight", FLIGHT)))
        for ld_, st in zip(p.loads, self._statics()):
            if len(p.loads) > 1:
                lines.append(f"load case {ld_.name or '?'}:")
            lines += static_lines(st)
        if self.at_bounds:
            lines.append("on a bound (the bound, not the physics, decided these; widen "
                         f"{option(self.names, 'bounds')}): " + ", ".join(self.at_bounds))
        if self.active:
            lines.append("constraints active at the optimum (they, not the physics, decided "
                         "it): " + "; ".join(self.active))
        lines += baseline_lines(p, self.baseline_breaks)
        if self._fluid and "recheck" in self.names:
            where = " (the first case of the profile)" if not one else ""
            lines.append(f"verify by simulation{where}: {self.names['recheck']}")
        return "\n".join(lines)


#: Where to go when the linear model is out of its range (after the range warnings); the
#: command line says it in its own words (:attr:`OptimizedLayout.names`).
SIMULATE_NOTE = ("the simulator (nonlinear.simulator) integrates the design's nonlinear (fluid) "
                 "inerters on this road, with the same two-sided tyre and no stops; "
                 "nonlinear.event_simulation simulates a wheel leaving the road and the bump "
                 "stops over a discrete obstacle")
#: What simulates a wheel's flight over a road event.
FLIGHT = "nonlinear.event_simulation simulates the flight"


def option(names: Mapping, name: str) -> str:
    """How the caller names parameter ``name`` (``names["options"]``), else ``name``.

    Parameters
    ----------
    names : mapping
        An :attr:`OptimizedLayout.names`.
    name : str
        A parameter's name, e.g. ``"restarts"``.

    Returns
    -------
    str
        The caller's name of it (e.g. a command-line option), else ``name``.

    Examples
    --------
    >>> option({"options": {"restarts": "runs"}}, "restarts"), option({}, "bounds")
    ('runs', 'bounds')
    """
    return names.get("options", {}).get(name, name)


def _values_text(strut: Strut) -> str:
    return ", ".join(f"{k}={v:.6g}" for k, v in strut.as_dict().items())


def runs_text(plan: tuple[int, int]) -> str:
    """The runs of a plan, in words.

    Parameters
    ----------
    plan : (int, int)
        The runs asked for and the most that can be made (:func:`run_plan`).

    Returns
    -------
    str
        ``"2 run(s)"``, or ``"2 to 4 runs (until two agree within 0.1 %)"``.
    """
    n, most = plan
    return (f"{n} run(s)" if n == most else
            f"{n} to {most} runs (until two agree within {100 * AGREE:g} %)")


def case_rows(problem: DesignProblem, x: npt.ArrayLike) -> list[dict]:
    """J and the values of one design on every case of the problem's scenario (SI).

    Parameters
    ----------
    problem : DesignProblem
        The scenario (its cases) and the outputs.
    x : array_like, shape (n_var,)
        The design's values, front then rear (N/m, N s/m, kg).

    Returns
    -------
    list of dict
        Per case: ``road``, ``speed`` (m/s), ``share``, ``condition``, ``load``, ``J`` and
        every output of the problem (SI).
    """
    p = problem
    ev = p.evaluate(np.asarray(x, dtype=float)[None])
    return [{"road": c.road.name or c.road.gq0, "speed": c.speed, "share": float(share),
             "condition": c.label, "load": ld.name or "vehicle", "J": float(ev.cases[0, k]),
             **{n: float(ev.values[0, k, i]) for i, n in enumerate(p.outputs)}}
            for k, ((ld, c), share) in enumerate(zip(p.cases, p.shares))]


def events_of(problem: DesignProblem, suspension: Suspension) -> dict | None:
    """The event metrics of a design beside the baseline's, the worst over events and loads.

    They are the assessment's (:func:`lti.assessment.evaluate`).

    Parameters
    ----------
    problem : DesignProblem
        The scenario (its road events and loads) and the objective.
    suspension : Suspension
        One design.

    Returns
    -------
    dict or None
        ``{"events": [...], "values": {output: {"design", "S0"}}}`` (SI, the assessment's
        JSON); None without road events.
    """
    if not problem.events:
        return None
    a = evaluate(suspension, problem.scenario, objective=problem.objective, constraints=(),
                 baseline=problem.baseline_design)
    return events_json(a)["events"]


#: Relative distance from a bound below which a value counts as on it.
ON_BOUND = 1e-3
#: Two runs within this relative distance of the best J confirm it.
AGREE = 1e-3
#: Runs a tuning that must confirm itself starts with: the fewest that can agree.
CONFIRM_RUNS = 2
#: While no two runs agree, more are made, up to this many times the runs asked for.
MORE_RUNS = 2
#: Designs timed for the up-front estimate (the swarm's first ones).
ESTIMATE_DESIGNS = 64
#: A larger swarm is timed again at its own size when one such batch costs at most this, s
#: (a batch's cost per design falls with its size: 64 designs overestimate 200 by ~1.5x).
SWARM_MEASURE_MAX = 0.05


def run_plan(restarts: int | None = None) -> tuple[int, int]:
    """Return the runs of a tuning that confirms itself: the first ones and the most.

    The rule of every search that repeats its PSO (the catalogue, ``halfcar optimize``
    by default): ``restarts`` runs (:data:`CONFIRM_RUNS` if not given), then more while no
    two agree within :data:`AGREE` (:func:`confirmed`), up to :data:`MORE_RUNS` times as
    many.  Pass the pair to :func:`tune` as ``restarts, max_restarts``.

    Parameters
    ----------
    restarts : int, optional
        The runs made in any case (default :data:`CONFIRM_RUNS`).

    Returns
    -------
    (int, int)
        ``(restarts, max_restarts)``.

    Raises
    ------
    TypeError, ValueError
        If ``restarts`` is not a positive integer.

    Examples
    --------
    >>> from lti.swarm import run_plan
    >>> run_plan(), run_plan(3)
    ((2, 4), (3, 6))
    """
    n = CONFIRM_RUNS if restarts is None else positive_int("restarts", restarts)
    return n, MORE_RUNS * n


class TuningInterrupted(KeyboardInterrupt):
    """A :func:`tune` was interrupted (Ctrl-C); the best feasible design so far is kept.

    Parameters
    ----------
    message : str
        The one-line message (which run was interrupted).
    best : OptimizedLayout or None
        The best feasible design among the finished runs and the interrupted one's best
        so far, re-evaluated (``confirmed`` False; ``restarts`` the finished runs' J);
        None if there was none yet.
    interrupt : KeyboardInterrupt, optional
        The interrupt itself (the command line's SIGTERM is a subclass).
    finished : int, default 0
        Runs that finished before the interrupt.

    Attributes
    ----------
    best : OptimizedLayout or None
        As given.
    interrupt : KeyboardInterrupt
        As given (a plain ``KeyboardInterrupt`` if none was).
    finished : int
        As given.
    """

    def __init__(self, message: str = "interrupted", best: OptimizedLayout | None = None,
                 interrupt: KeyboardInterrupt | None = None, finished: int = 0):
        super().__init__(message)
        self.best = best
        self.interrupt = KeyboardInterrupt() if interrupt is None else interrupt
        self.finished = finished


def derive_seed(base: int, *parts: object) -> int:
    """Return a deterministic 32-bit seed from a base seed and labels.

    The seed is the first 32 bits of the SHA-256 of ``"base:part1:part2..."``.  Stable
    across processes, machines and Python versions (unlike ``hash()``), so a work unit's
    seed depends only on what it is, never on which other units run or where.

    Parameters
    ----------
    base : int
        The run's base seed.
    *parts : object
        Labels of the work unit (e.g. a network expression, a run number), joined by their
        ``str``.

    Returns
    -------
    int
        A seed in ``[0, 2**32)``.
    """
    text = ":".join(str(p) for p in (int(base), *parts))
    return int(hashlib.sha256(text.encode()).hexdigest()[:8], 16)


def optimize(layout: str | Network, scenario: Scenario | None = None, *,
             objective: Objective | WeightsSpec | None = None,
             constraints: Sequence[Constraint] | None = None,
             bounds: Mapping[str, tuple] | None = None, model: StationaryModel = EXACT,
             options: PSOOptions = PSOOptions(), seed: int | None = 0,
             restarts: int = CONFIRM_RUNS, max_restarts: int | None = None,
             same_front_rear: bool = False, start: Suspension | None = None,
             baseline: Suspension | str = "S0", progress: bool | None = None,
             on_estimate: Callable[[Estimate], object] | None = None,
             on_run: Callable[[int, PSOResult], object] | None = None,
             anti_roll: str | Network | None = None) -> OptimizedLayout:
    """Tune a layout's front and rear values by PSO in a scenario.

    Runs until two runs agree by default (:func:`run_plan`: ``restarts`` runs, then more
    while no two agree within :data:`AGREE`, up to ``max_restarts``).  With road events
    in the scenario the result also holds the optimum's event metrics beside the baseline's.

    Parameters
    ----------
    layout : str or Network
        A preset name (any case) or a network expression (:func:`lti.presets.resolve_layout`).
    scenario : Scenario, optional
        Where and how the car is used (default ``Scenario()``: grade A at 10 m/s).
    objective : Objective, Weights, mapping or str, optional
        The objective (default eq 24, :class:`lti.fitness.Objective`).
    constraints : sequence of Constraint, optional
        Default :data:`lti.problem.DEFAULT_CONSTRAINTS` (static stiffness 10-100 kN/m).
    bounds : mapping, optional
        Per-element overrides ``{name: (lo, hi)}``; ``"front.name"`` or ``"rear.name"``
        restricts an override to one axle; ``lo == hi`` fixes the value (N/m, N s/m, kg).
    model : StationaryModel, default EXACT
        How the RMS is computed: :data:`lti.problem.EXACT` for ideal elements,
        :class:`nonlinear.fluid_tuning.LinearisedFluid` for fluid inerters (the network must
        have an inerter).
    options : PSOOptions, default ``PSOOptions()``
        Swarm size, iterations and coefficients of every run.
    seed : int, optional
        Seed of the first run (default 0); run ``i`` uses ``seed + i``; None draws fresh
        entropy for every run.
    restarts : int, default CONFIRM_RUNS
        Runs made in any case; the best is returned, all their J in ``restarts``.
    max_restarts : int, optional
        Keep adding runs while no two agree, up to this many (default ``MORE_RUNS *
        restarts``, :func:`run_plan`); ``max_restarts=restarts`` makes exactly
        ``restarts`` runs.
    same_front_rear : bool, default False
        Hold every value equal on both axles (half the search dimensions).
    start : Suspension, optional
        A known design (clipped to the bounds) placed as the first particle of every run.
    baseline : Suspension or str, default "S0"
        The design J and the changes are relative to (any network; a preset name gives its
        Table 3 values), held to the same constraints
        (:attr:`OptimizedLayout.baseline_breaks`); :class:`lti.problem.DesignProblem`.
    progress : bool, optional
        Show a tqdm progress bar; default: only when stderr is a terminal.
    on_estimate : callable, optional
        Called with the measured :class:`lti.budget.Estimate` of the runs asked for, before
        the first run (the caller may refuse it by raising).
    on_run : callable, optional
        ``on_run(done, result)`` after each finished run.
    anti_roll : str or Network, optional
        A full car's anti-roll network tuned on both axles with the struts (``"k"``: the
        bars' stiffnesses; :class:`lti.problem.DesignProblem`).

    Returns
    -------
    OptimizedLayout
        The best design, its J, every run's J, the values on a bound and the active
        constraints; ``to_dict()`` and ``str()`` are ``halfcar optimize``'s.

    Raises
    ------
    lti.errors.InputError
        For a bad layout, option or objective (the message names it); a fluid model on a
        network without an inerter; no design with a stationary RMS inside the bounds.
    lti.problem.Infeasible
        If no design of the search meets the constraints.
    TuningInterrupted
        On a ``KeyboardInterrupt`` during the runs, with the best design so far.

    See Also
    --------
    tune : the same on a ready :class:`lti.problem.DesignProblem`.

    Examples
    --------
    A tiny swarm, to show the call (a real tuning uses the default options, and then beats
    S0's J = 1):

    >>> from lti.scenario import Scenario
    >>> from lti.swarm import PSOOptions, optimize
    >>> r = optimize("S1", Scenario(road="A", speed=10.0),
    ...              options=PSOOptions(particles=6, iterations=3), seed=1, progress=False)
    >>> r.front.network.expression, len(r.restarts), round(r.J, 4)
    ('k | (b - c)', 4, 1.0531)
    """
    problem = DesignProblem(layout, scenario, objective=objective, constraints=constraints,
                            bounds=bounds, model=model, baseline=baseline,
                            anti_roll=anti_roll)
    if getattr(model, "name", "exact") != "exact" and not problem.network.inerters:
        raise InputError(f"network {problem.network.expression!r} has no inerter: there is "
                         f"no fluid inerter to tune with")
    restarts = positive_int("restarts", restarts)
    if max_restarts is None:
        max_restarts = run_plan(restarts)[1]
    names = {"layout": layout if isinstance(layout, str) else problem.network.expression}
    try:
        res = tune(problem, options=options, seed=seed, progress=progress,
                   same_front_rear=same_front_rear, start=start, restarts=restarts,
                   max_restarts=max_restarts, on_estimate=on_estimate, on_run=on_run)
    except TuningInterrupted as e:
        if e.best is not None:
            try:
                e.best = _dressed(e.best, names, str(e))
            except InputError:  # the interrupted run's best: report it bare
                e.best = replace(e.best, names=names, interrupted=str(e))
        raise
    if not np.all(np.isfinite(res._ev.values[0, 0])):
        raise InputError("no design with a stationary RMS was found inside the bounds"
                         + (" (with the fluid model: none whose linearisation converged)"
                            if res._fluid else ""))
    return _dressed(res, names)


def _dressed(res: OptimizedLayout, names: dict, interrupted: str | None = None
             ) -> OptimizedLayout:
    """The tuning's result with the model's report and the road events of its design."""
    details = getattr(res.problem.model, "details", None)
    return replace(res, names=names, interrupted=interrupted,
                   details=None if details is None else details(res.problem, res.suspension),
                   events=None if res._fluid else events_of(res.problem, res.suspension))


@dataclass(frozen=True)
class _Space:
    """The search box of front and rear values, with fixed values and ``same_front_rear``."""

    lo: np.ndarray
    hi: np.ndarray
    free: np.ndarray
    same: bool

    def full(self, u: np.ndarray) -> np.ndarray:
        """Free coordinates (N, f) -> every value (N, 2p), front then rear."""
        x = np.broadcast_to(self.lo, (u.shape[0], self.lo.size)).copy()
        x[:, self.free] = u
        return np.hstack([x, x]) if self.same else x


def _space(problem, same_front_rear: bool) -> _Space:
    lo, hi = problem.xl, problem.xu
    net = problem.network
    p = len(net.names)
    if same_front_rear and lo.size == p:
        raise InputError("same_front_rear: a quarter car has one strut (its values are the "
                         "design's front ones)")
    if same_front_rear and problem.anti_roll is not None:
        raise InputError("same_front_rear: the problem tunes an anti-roll network too; tune "
                         "the front and rear values apart")
    if same_front_rear:
        lo, hi = np.maximum(lo[:p], lo[p:]), np.minimum(hi[:p], hi[p:])
        if np.any(lo > hi):
            n = net.names[int(np.argmax(lo > hi))]
            raise InputError(f"same_front_rear: the front and rear bounds of {n!r} do not "
                             "overlap")
    return _Space(lo, hi, lo < hi, same_front_rear)


def seconds_per_design(problem: DesignProblem, designs: int = ESTIMATE_DESIGNS,
                       space: _Space | None = None) -> float:
    """Measure the wall time of one design evaluation of ``problem`` inside a batch.

    A batch of ``designs`` designs drawn uniformly in the problem's bounds with a fixed
    seed is timed by :func:`lti.budget.measure`.

    Parameters
    ----------
    problem : DesignProblem
        The problem whose ``evaluate`` is timed.
    designs : int, default ``ESTIMATE_DESIGNS``
        The batch size.
    space : _Space, optional
        The search box (fixed values, ``same_front_rear``); default the problem's bounds.

    Returns
    -------
    float
        Seconds per design on this machine now.
    """
    space = _space(problem, False) if space is None else space
    u = np.random.default_rng(0).random((designs, int(space.free.sum())))
    X = space.full(space.lo[space.free] + u * (space.hi - space.lo)[space.free])
    return measure(lambda: problem.evaluate(X)) / designs


def swarm_seconds_per_design(time_batch: Callable[[int], float], particles: int) -> float:
    """Measure the wall time of one design evaluation inside a swarm of ``particles``.

    A batch of :data:`ESTIMATE_DESIGNS` designs is timed first; a larger swarm whose own
    batch is cheap (at most :data:`SWARM_MEASURE_MAX` by that first measurement) is timed
    again at its own size, since a batched evaluation's cost per design falls with the
    batch.  Every estimate of a swarm search times its designs this way.

    Parameters
    ----------
    time_batch : callable
        ``time_batch(n)``: the measured seconds per design of a batch of ``n`` designs,
        e.g. ``lambda n: seconds_per_design(problem, n)``.
    particles : int
        The swarm's size.

    Returns
    -------
    float
        Seconds per design on this machine now.

    Examples
    --------
    >>> from lti.problem import DesignProblem
    >>> from lti.swarm import seconds_per_design, swarm_seconds_per_design
    >>> p = DesignProblem("S1")
    >>> swarm_seconds_per_design(lambda n: seconds_per_design(p, n), 40) > 0
    True
    """
    per = time_batch(min(particles, ESTIMATE_DESIGNS))
    if particles > ESTIMATE_DESIGNS and per * particles <= SWARM_MEASURE_MAX:
        per = time_batch(particles)
    return per


def estimate_tuning(problem: DesignProblem, options: PSOOptions = PSOOptions(), restarts: int = 1,
                    *, space: _Space | None = None, what: str = "this optimization") -> Estimate:
    """Wall time of a PSO tuning of ``problem``, measured on the spot.

    The problem's designs are timed in a batch (:func:`seconds_per_design`, sized by
    :func:`swarm_seconds_per_design`); the run makes ``options.particles *
    (options.iterations + 1) * restarts`` design evaluations.  Extra restarts of
    unconfirmed runs are not counted.

    Parameters
    ----------
    problem : DesignProblem
        The problem to tune.
    options : PSOOptions, default ``PSOOptions()``
        The swarm's size and iterations.
    restarts : int, default 1
        The number of PSO runs.
    space : _Space, optional
        The search box (fixed values, ``same_front_rear``); default the problem's bounds.
    what : str, default "this optimization"
        What the estimate is of, for its message.

    Returns
    -------
    lti.budget.Estimate
        The estimated wall time, s, against :data:`lti.budget.MAX_SECONDS`.
    """
    per = swarm_seconds_per_design(lambda n: seconds_per_design(problem, n, space),
                                   options.particles)
    total = per * options.particles * (options.iterations + 1) * restarts
    return Estimate(what, total, MAX_SECONDS,
                    basis=f"measured {per * 1e6:.0f} us per design on this machine now")


def tune(problem: DesignProblem, *, options: PSOOptions = PSOOptions(), seed: int | None = 0,
         progress: bool | None = None, same_front_rear: bool = False,
         start: Suspension | None = None, restarts: int = 1, max_restarts: int | None = None,
         evaluate: Callable | None = None,
         on_estimate: Callable[[Estimate], object] | None = None,
         on_run: Callable[[int, PSOResult], object] | None = None) -> OptimizedLayout:
    """Tune a design problem's front and rear values by PSO.

    Runs ``restarts`` PSO runs (restart ``i`` from seed ``seed + i``), adds runs while no
    two agree (up to ``max_restarts``; :func:`run_plan` is the rule of the searches that
    confirm themselves) and returns the best by Deb's rules.  Without a free value (every
    bound fixed) the one design is evaluated.  With ``on_estimate``, the measured estimate
    (:func:`estimate_tuning`) is handed over before the first run.  A
    ``KeyboardInterrupt`` during the runs raises :class:`TuningInterrupted` with the best
    feasible design found so far.

    Parameters
    ----------
    problem : DesignProblem
        Or any object with its ``network``, ``xl``, ``xu``, ``evaluate`` (returning an
        :class:`lti.problem.Evaluation`), ``split`` and ``active``.
    options : PSOOptions, default ``PSOOptions()``
        Swarm size, iterations and coefficients of every restart.
    seed : int, optional
        Seed of the first restart (default 0); restart ``i`` uses ``seed + i``; None
        draws fresh entropy for every restart.
    progress : bool, optional
        Show a tqdm progress bar; default: only when stderr is a terminal.
    same_front_rear : bool, default False
        Hold every value equal on both axles (half the search dimensions).
    start : Suspension, optional
        A known design (clipped to the bounds) placed as the first particle of every
        restart.
    restarts : int, default 1
        Independent PSO runs; the best is returned, all their J in ``restarts``.
    max_restarts : int, optional
        Keep adding runs while no two agree within :data:`AGREE`, up to this many
        (default ``restarts``: no extra runs); at least ``restarts``.
    evaluate : callable, optional
        ``evaluate(X) -> Evaluation`` instead of ``problem.evaluate`` (the same designs);
        the time estimate still times ``problem.evaluate``.
    on_estimate : callable, optional
        Called with the measured :class:`lti.budget.Estimate` of ``restarts`` runs before
        the first run (the caller may refuse it by raising, e.g.
        ``lti.app.policy.refuser``); not called without a free value.
    on_run : callable, optional
        ``on_run(done, result)`` after each finished run: the runs done so far and that
        run's :class:`PSOResult` (its ``x`` the free values only).

    Returns
    -------
    OptimizedLayout
        The best design, its J, every restart's J, the values on a bound and the active
        constraints.

    Raises
    ------
    TypeError
        If ``restarts``, ``max_restarts`` is not an integer, or a flag is not a bool.
    ValueError
        If ``restarts`` or ``max_restarts`` is below 1, ``max_restarts < restarts``, or
        with ``same_front_rear`` the front and rear bounds of a value do not overlap.
    lti.problem.Infeasible
        If the best design found violates a constraint or has no finite J.
    TuningInterrupted
        On a ``KeyboardInterrupt`` during the runs, with the best design so far.

    Examples
    --------
    A tiny swarm, to show the call (a real tuning uses the default options):

    >>> from lti.problem import DesignProblem
    >>> from lti.swarm import PSOOptions, tune
    >>> from lti.scenario import Scenario
    >>> problem = DesignProblem("k | c", Scenario(road="B", speed=20.0))
    >>> r = tune(problem, options=PSOOptions(particles=6, iterations=3), seed=1,
    ...          progress=False, same_front_rear=True)
    >>> r.front.as_dict() == r.rear.as_dict(), round(r.J, 4)
    (True, 0.9801)
    """
    net = problem.network
    ev_of = problem.evaluate if evaluate is None else evaluate
    restarts = positive_int("restarts", restarts)
    max_restarts = restarts if max_restarts is None else positive_int("max_restarts",
                                                                     max_restarts)
    if max_restarts < restarts:
        raise InputError(f"max_restarts must be >= restarts ({restarts}), got {max_restarts}")
    same_front_rear = flag("same_front_rear", same_front_rear)
    plan: dict[str, Any] = dict(plan=(restarts, max_restarts), options=options, seed=seed,
                                same_front_rear=same_front_rear)  # OptimizedLayout's fields
    if progress is not None:
        progress = flag("progress", progress)
    space = _space(problem, same_front_rear)
    p = len(net.names)
    runs: list[PSOResult] = []
    x0 = None
    if start is not None:
        x0 = np.asarray(start.vector, dtype=float)
        if problem.anti_roll is not None and start.anti_roll:  # its anti-roll values follow
            x0 = np.concatenate([x0, *(v[0] for _, _, v in problem.designs(start).anti_roll)])
        elif problem.anti_roll is not None:  # a start of struts alone: the bars mid-range
            q = 2 * len(problem.anti_roll.names)
            x0 = np.concatenate([x0, np.sqrt(problem.xl[-q:] * problem.xu[-q:])])
        x0 = x0[:p] if same_front_rear else x0
        x0 = np.clip(x0, space.lo, space.hi)[space.free]
    if not np.any(space.free):
        X = space.full(np.zeros((1, 0)))
        ev = ev_of(X)
        res = PSOResult(x=X[0], f=float(ev.J[0]), history=ev.J[:1].copy(), evaluations=1,
                        violation=float(ev.violation[0]))
        runs = [res]
    else:
        if on_estimate is not None:
            on_estimate(estimate_tuning(problem, options, restarts, space=space))

        def func(u):
            ev = ev_of(space.full(u))
            return ev.J, ev.violation

        def run():
            runs.append(pso(func, space.lo[space.free], space.hi[space.free], options,
                            seed=_seed(seed, len(runs)), x0=x0, progress=progress))
            if on_run is not None:
                on_run(len(runs), runs[-1])

        try:
            while len(runs) < restarts or (not confirmed(_feasible_js(runs))
                                           and len(runs) < max_restarts):
                run()
        except KeyboardInterrupt as e:
            raise _interrupted(problem, space, ev_of, runs, e, plan) from None
        best = runs[int(deb_order([r.f for r in runs], [r.violation for r in runs])[0])]
        x = space.full(best.x[None])[0]
        res = PSOResult(x=x, f=best.f, history=best.history,
                        evaluations=sum(r.evaluations for r in runs), violation=best.violation)
    if res.violation > 0 or not math.isfinite(res.f):
        raise Infeasible(ev_of(res.x[None]).infeasibility())
    return OptimizedLayout(problem, res, problem.split(res.x),
                           restarts=tuple(r.f for r in runs),
                           at_bounds=_on_bounds(problem, res.x, space),
                           confirmed=confirmed(_feasible_js(runs)),
                           active=problem.active(res.x), **plan)


def _interrupted(problem: DesignProblem, space: _Space, ev_of: Callable,
                 runs: list[PSOResult], e: KeyboardInterrupt, plan: dict) -> TuningInterrupted:
    """The :class:`TuningInterrupted` of an interrupt during run ``len(runs) + 1``: the best
    of the finished runs and the interrupted one's best so far, re-evaluated."""
    partial: PSOResult | None = getattr(e, "result", None)
    interrupt = getattr(e, "interrupt", e)
    where = (f"interrupted in run {len(runs) + 1} of at most {plan['plan'][1]} "
             f"({len(runs)} finished)")
    candidates = [r.x for r in runs] + ([partial.x] if partial is not None else [])
    if not candidates:
        return TuningInterrupted(where, None, interrupt, len(runs))
    X = space.full(np.array(candidates))
    evs = [ev_of(x[None]) for x in X]  # one at a time: J as a re-check computes it
    J, viol = (np.array([float(getattr(e, a)[0]) for e in evs]) for a in ("J", "violation"))
    k = int(deb_order(J, viol)[0])
    if viol[k] > 0 or not math.isfinite(J[k]):
        return TuningInterrupted(where, None, interrupt, len(runs))
    done = runs + ([partial] if partial is not None else [])
    res = PSOResult(x=X[k], f=float(J[k]), history=done[k].history,
                    evaluations=sum(r.evaluations for r in done), violation=0.0)
    best = OptimizedLayout(problem, res, problem.split(res.x),
                           restarts=tuple(r.f for r in runs),
                           at_bounds=_on_bounds(problem, res.x, space),
                           confirmed=False, active=problem.active(res.x), **plan)
    return TuningInterrupted(where, best, interrupt, len(runs))


def _feasible_js(runs) -> list[float]:
    return [r.f if r.violation == 0 else math.inf for r in runs]


def confirmed(js: Sequence[float]) -> bool:
    """Tell whether the two best finite values of ``js`` agree within :data:`AGREE` (relative).

    Parameters
    ----------
    js : sequence of float
        The best J of each run; non-finite ones (failed or infeasible runs) are ignored.

    Returns
    -------
    bool
        True if at least two values are finite and the second best is within
        ``AGREE * |best|`` of the best.

    Examples
    --------
    >>> from lti.swarm import confirmed
    >>> confirmed([1.0, 1.0005, 2.0]), confirmed([1.0, 1.1]), confirmed([1.0, float("inf")])
    (True, False, False)
    """
    js = sorted(j for j in js if math.isfinite(j))
    return len(js) >= 2 and js[1] - js[0] <= AGREE * abs(js[0])


def _seed(seed, i):
    return None if seed is None else seed + i


def _on_bounds(problem, x, space: _Space):
    net = problem.network
    names = [f"both.{n}" for n in net.names] if space.same else list(problem.variables)
    lo, hi, free = space.lo, space.hi, space.free
    span = np.where(free, hi - lo, 1.0)
    xv = x[: len(names)]
    hit = free & ((xv - lo <= ON_BOUND * span) | (hi - xv <= ON_BOUND * span))
    return tuple(n for n, h in zip(names, hit) if h)
