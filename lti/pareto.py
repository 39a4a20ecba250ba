"""Pareto fronts of a layout over outputs to minimise, by an epsilon-constraint sweep of our PSO.

:func:`pareto` is the verb: a layout (or several), the objectives and a
:class:`lti.scenario.Scenario` give a :class:`ParetoFront` (or :class:`ParetoFronts`),
which renders itself (``to_dict()`` is the JSON ``halfcar pareto`` prints, ``str`` its
text).

Objectives
----------
A registered output of :mod:`lti.outputs` (the six plain RMS values, the ISO 2631-1
weighted ones, ``comfort_av``, the axle aggregates such as
``travel_max = max(travel_front, travel_rear)``, the static ones such as the sag).  Two or
three objectives, all minimised; so an output that is better when larger or that a
minimum misreads is refused, with the constraint to use instead
(:func:`objective_refusal`): the modal outputs (minimising ``bounce_damping_ratio`` builds
a front towards a ringing body) and the smallest wheel load of the events.  Values are
SI; internally (and for the hypervolume) each is divided by S0's value (Table 3 design,
same road and speed), so S0 sits at 1 in every objective, as in eq (24).

Constraints: the front's :class:`lti.problem.DesignProblem` carries them (by default each
strut's static stiffness within 10-100 kN/m); ``travel_limit`` in metres bounds each
axle's RMS travel (``max(travel_front, travel_rear) <= limit``), or ``"S0"`` bounds each
axle by S0's own (the travel condition of :mod:`lti.fitness`).  Only designs that meet
every constraint enter a front.

Method, and why
---------------
An epsilon-constraint sweep (Haimes et al. 1971; Miettinen 1999, ch. 3.2) of the batched
PSO of :mod:`lti.swarm`:

1. *anchors*: minimise each objective alone (one PSO run each);
2. *grid*: minimise the first objective subject to ``f_j <= eps_j`` for the others, with
   ``eps_j`` on ``points`` levels evenly spaced between the anchors' extremes (a
   ``points`` x ``points`` grid for three objectives); the epsilon bounds are
   constraints handled by Deb's rules, as the problem's own are (:mod:`lti.swarm`);
3. *archive*: every feasible design evaluated by any run (40 x 201 per run by default)
   enters a non-dominated archive; the front is the archive's non-dominated set.

Why not NSGA-II (pymoo): it would add a dependency for what the sweep does with our own
optimiser, it needs its own tuning (population, generations, operators), and its result
is a population without a per-point optimality statement; each epsilon-run here is an
ordinary single-objective PSO whose optimum is Pareto-optimal (weakly, strictly when
unique), so the front is anchored by proven points and filled in by the archive.  Unlike
a weighted-sum sweep it also finds non-convex parts of a front.  Every run is an
independent, seeded work unit, so the sweep runs on any executor (as the catalogue
search) with results independent of it.

Run policy: :func:`pareto` measures one swarm of each layout and reports the estimated
wall time to ``on_estimate`` before the runs start; it never refuses a long sweep (the
command line does, ``lti.app.policy``).  :data:`MAX_RUNS` is a hard limit, checked
before anything is measured or allocated.

Hypervolume
-----------
:func:`hypervolume` is exact in any dimension by slicing (HSO, While et al. 2006): in 2-D
a sort and a sum, in 3-D a sweep over the third objective with an exact 2-D area per
slab, ``O(n^2 log n)``.  It is computed in normalised units (S0 = 1) with the reference
point :data:`REFERENCE` in every objective (twice S0's RMS): points beyond it do not count.
"""

from __future__ import annotations

import bisect
import io
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from functools import partial

import numpy as np
import numpy.typing as npt

from . import outputs
from .assessment import baseline_json, baseline_lines
from .budget import MAX_SECONDS, Estimate, pool_seconds
from .errors import InputError, InputTypeError
from .executor import LocalPool, pool_size, run_units
from .network import ELEMENT_KINDS, Network
from .presets import Layout, ResolvedLayout, resolve_layout
from .problem import Constraint, DesignProblem, Infeasible, default_constraints
from .rendering import Result, inputs, strut_json, vehicle_lines
from .scenario import Scenario
from .suspension import Suspension, as_suspension
from .swarm import PSOOptions, derive_seed, pso, seconds_per_design, swarm_seconds_per_design

__all__ = ["REFERENCE", "MAX_OBJECTIVES", "MAX_RUNS", "DISTINCT_TOL", "check_objectives",
           "objective_refusal", "problem_of", "estimate", "travel_constraints",
           "ParetoFront", "ParetoFronts", "nondominated", "hypervolume", "pareto", "TEXT_ROWS",
           "evaluate_objectives", "EpsTask", "EpsRun", "run_eps", "thinned"]

#: Hypervolume reference point in every objective, in units of S0's value.
REFERENCE = 2.0
#: Largest hypervolume reference accepted, in units of S0's value (far beyond any front).
REFERENCE_MAX = 1e6
#: Most objectives of one front (the epsilon grid grows as points^(m-1)).
MAX_OBJECTIVES = 3
#: Most PSO runs of one layout's front (``m + points^(m-1)``), a hard limit: checked
#: before anything is measured or allocated (at 0.3 s a run, 100 000 runs are hours even
#: on 64 workers).
MAX_RUNS = 100_000
#: Most rows of a front's text (evenly spaced over the front, distinct to the digits shown).
TEXT_ROWS = 12
def check_objectives(names: Sequence[str], point: float | None = None,
                     car: str | None = None) -> tuple[str, ...]:
    """Check that ``names`` are 2 or 3 distinct registered outputs and return them as a tuple.

    Parameters
    ----------
    names : sequence of str
        Output names of :mod:`lti.outputs`.
    point : float, optional
        Body point, m ahead of the CG, for the objectives that need one (``point_acc_wk``).
    car : {"half", "quarter"} or None, default None
        The vehicle model whose outputs they are; None: any model's (the problem checks
        again, knowing the car).

    Returns
    -------
    tuple of str
        The objectives, in the given order.

    Raises
    ------
    TypeError
        If ``names`` is a string (split it in the caller) or holds non-strings.
    ValueError
        Naming the first unknown objective and listing the known ones, for the wrong
        count or a repeat, or for an output that a minimised objective cannot stand for (a
        modal output, a larger-is-better event output), naming the constraint to use.
    """
    names = outputs.check(names, point, what="objective", car=car)
    for n in names:
        refused = objective_refusal(n)
        if refused is not None:
            raise InputError(f"{refused[0]}; make it a constraint instead ({refused[1]})")
    if not 2 <= len(names) <= MAX_OBJECTIVES:
        raise InputError(f"give 2 or {MAX_OBJECTIVES} objectives, got {len(names)}: "
                         f"{', '.join(names) or 'none'}")
    if len(set(names)) != len(names):
        raise InputError(f"objectives must be distinct, got {', '.join(names)}")
    return names


#: An example bound of a modal output by its unit, for the refusal's hint (a damping ratio
#: is bounded from below, a frequency either way).
_MODAL_HINT = {"-": ">=0.2", "Hz": "<=1.5"}


def objective_refusal(name: str) -> tuple[str, str] | None:
    """Why an output cannot be a Pareto objective, and the constraint to use instead.

    Every objective is minimised, so a modal output (a small damping ratio is a ringing
    body, and the mode a body frequency belongs to jumps between modes, :mod:`lti.modes`)
    and an event output whose worst is its smallest (a wheel load: larger is better) are
    refused.

    Parameters
    ----------
    name : str
        An output name (an unknown one is not refused here).

    Returns
    -------
    tuple of str or None
        ``(reason, constraint)``, e.g. ``("bounce_damping_ratio is a modal output: a Pareto
        objective is minimised", "bounce_damping_ratio>=0.2")``; None when ``name`` can be
        an objective.
    """
    o = outputs.REGISTRY.get(name)
    if o is not None and o.kind == "modal":
        return (f"{name} is a modal output: a Pareto objective is minimised",
                f"{name}{_MODAL_HINT.get(o.unit, '>=0')}")
    if o is not None and o.kind == "event" and o.worst == "min":
        return (f"{name} is better when larger: a Pareto objective is minimised",
                f"{name}>=0")
    return None


def problem_of(network: str | Network, objectives: Sequence[str],
               scenario: Scenario | None = None, *,
               constraints: Sequence[Constraint] | None = None,
               travel_limit: float | str | None = None,
               bounds: Mapping | None = None,
               baseline: Suspension | str = "S0") -> DesignProblem:
    """Build the :class:`lti.problem.DesignProblem` of one front.

    The problem carries the objectives, the default (or given) constraints and the travel
    limit, which is a constraint like any other (``travel_front <= limit`` and
    ``travel_rear <= limit``; not added again if ``constraints`` hold it already).

    Parameters
    ----------
    network : str or Network
        A preset name or a network expression (:func:`lti.presets.resolve_layout`).
    objectives : sequence of str
        2 or 3 distinct registered outputs (:func:`check_objectives`).
    scenario : Scenario, optional
        Where and how the car is used (default ``Scenario()``: grade A at 10 m/s on the
        paper's car); its ``point`` (m ahead of the CG) serves ``point_acc_wk``.
    constraints : sequence of Constraint, optional
        Default :data:`lti.problem.DEFAULT_CONSTRAINTS` (each strut's static stiffness
        within 10-100 kN/m).
    travel_limit : float, "S0" or None, optional
        Bound on each axle's RMS travel, m, or ``"S0"`` for S0's own (the travel condition
        of :mod:`lti.fitness`); None for no bound.
    bounds : mapping, optional
        Per-element overrides of the paper's bounds (:class:`lti.problem.DesignProblem`).
    baseline : Suspension or str, default "S0"
        The design the objectives are normalised by (and whose travel ``"S0"`` reads).

    Returns
    -------
    DesignProblem
        The problem whose ``objectives`` are the front's.

    Raises
    ------
    lti.errors.InputError
        For bad objectives, a bad travel limit or a bad scenario, constraint or bound.
    """
    point = None if scenario is None else getattr(scenario, "point", None)
    car = getattr(scenario, "car", "half")  # not a Scenario: DesignProblem refuses it
    cons = tuple(default_constraints(car) if constraints is None else constraints)
    cons += tuple(c for c in travel_constraints(travel_limit, car) if c not in cons)
    return DesignProblem(network, scenario, objectives=check_objectives(objectives, point, car),
                         constraints=cons, bounds=bounds, baseline=baseline)


def travel_constraints(limit: float | str | None, car: str = "half") -> tuple[Constraint, ...]:
    """Return the constraints ``travel_front <= limit`` and ``travel_rear <= limit``.

    Parameters
    ----------
    limit : float, str or None
        The bound on each axle's RMS travel, m (positive and finite), or ``"S0"`` (any
        case) for S0's own travel; None for no constraint.
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's one constraint is on ``travel``.

    Returns
    -------
    tuple of Constraint
        Two constraints (one on a quarter car), or ``()`` for None.

    Raises
    ------
    ValueError
        If ``limit`` is neither a positive finite number, ``"S0"`` nor None.

    Examples
    --------
    >>> from lti.pareto import travel_constraints
    >>> [str(c) for c in travel_constraints(0.01)]
    ['travel_front <= 0.01 m', 'travel_rear <= 0.01 m']
    """
    if limit is None:
        return ()
    if isinstance(limit, str):
        if limit.strip().upper() != "S0":
            raise InputError(f"travel_limit must be a positive number of metres or 'S0', got "
                             f"{limit!r}")
        limit = "S0"
    elif isinstance(limit, bool) or not isinstance(limit, int | float) or not (
            math.isfinite(limit) and limit > 0):
        raise InputError(f"travel_limit must be a positive number of metres or 'S0', got "
                         f"{limit!r}")
    return tuple(Constraint(t, "<=", limit) for t in outputs.per_axle("travel", car))


def evaluate_objectives(problem: DesignProblem, design: Suspension | str) -> np.ndarray:
    """Return the objective values of one design (any network) on the problem's cases.

    The values are normalised by S0 and aggregated over the cases as a front's points are,
    then multiplied by S0's values on the first case (so SI for a single case), for
    comparison with :attr:`ParetoFront.F`.

    Parameters
    ----------
    problem : DesignProblem
        The front's problem (:func:`problem_of`).
    design : Suspension or str
        One design, with a common front and rear network (which may differ from the
        problem's), or a preset name (its Table 3 values).

    Returns
    -------
    ndarray, shape (len(problem.objectives),)
        The objective values, in the objectives' units.
    """
    s = as_suspension(design)
    other = problem.with_network(s.network) if s.network != problem.network else problem
    return other.evaluate(s).objective_values()[0] * _scale(problem)


def _baseline_design_json(problem: DesignProblem) -> dict:
    """``{"baseline_design": ...}`` (:func:`lti.assessment.baseline_json`'s value), or
    ``{}`` for S0 that breaks no constraint (a front's ``baseline`` holds its values)."""
    found = baseline_json(problem, problem.baseline_breaks())
    return {"baseline_design": found["baseline"]} if found else {}


def _scale(problem: DesignProblem) -> np.ndarray:
    """The baseline's value of each objective on the first case (SI)."""
    out = []
    for name in problem.objectives:
        if name in problem.static_outputs:
            out.append(problem.static_baseline[0, problem.static_outputs.index(name)])
        else:
            out.append(problem.baseline[0, problem.outputs.index(name)])
    return np.array(out)


# ---------------------------------------------------------------------------------------
# non-dominated sets and the hypervolume


class _Staircase:
    """The 2-D non-dominated set of the points inserted so far (x ascending, y strictly
    descending), with the area it dominates up to ``ref`` kept up to date."""

    def __init__(self, ref=(math.inf, math.inf)):
        self.xs: list[float] = []
        self.ys: list[float] = []
        self.rx, self.ry = float(ref[0]), float(ref[1])
        self.area = 0.0

    def insert(self, x: float, y: float) -> bool:
        """Add a point; False (and no change) if an earlier point weakly dominates it."""
        xs, ys = self.xs, self.ys
        lo = bisect.bisect_left(xs, x)
        if lo > 0 and ys[lo - 1] <= y:
            return False
        if lo < len(xs) and xs[lo] == x and ys[lo] <= y:
            return False
        hi = lo
        while hi < len(xs) and ys[hi] >= y:
            hi += 1
        if math.isfinite(self.rx):
            h = ys[lo - 1] if lo > 0 else self.ry
            cur = x
            for k in range(lo, hi):
                self.area += (xs[k] - cur) * (h - y)
                cur, h = xs[k], ys[k]
            self.area += ((xs[hi] if hi < len(xs) else self.rx) - cur) * (h - y)
        del xs[lo:hi], ys[lo:hi]
        xs.insert(lo, x)
        ys.insert(lo, y)
        return True


#: Points of a front whose objectives all agree within this (relative) are one design.
DISTINCT_TOL = 1e-6


def _distinct(F: np.ndarray) -> np.ndarray:
    """Mask keeping the first of points that agree within :data:`DISTINCT_TOL` in every
    objective (near-copies found by different runs)."""
    keep = np.zeros(len(F), dtype=bool)
    kept: list[int] = []
    for i, f in enumerate(F):
        if kept:
            ref = F[kept]
            close = np.all(np.abs(ref - f) <= DISTINCT_TOL * np.maximum(np.abs(ref),
                                                                          np.abs(f)), axis=1)
            if close.any():
                continue
        kept.append(i)
        keep[i] = True
    return keep


def nondominated(F: npt.ArrayLike) -> np.ndarray:
    """Return the boolean mask of the non-dominated rows of ``F`` (minimisation).

    Of equal rows the first is kept.  ``O(n log n)`` for up to three objectives (a sort,
    then a running minimum in 2-D or a 2-D staircase of the points before in 3-D), a
    pairwise check beyond.

    Parameters
    ----------
    F : array_like, shape (n, m)
        Objective vectors, all minimised.

    Returns
    -------
    ndarray of bool, shape (n,)
        True for the rows no other row dominates.

    Examples
    --------
    >>> from lti.pareto import nondominated
    >>> nondominated([[1, 2], [2, 1], [2, 2], [1, 2]])
    array([ True,  True, False, False])
    """
    F = np.asarray(F, dtype=float)
    n, m = F.shape
    keep = np.zeros(n, dtype=bool)
    if n == 0:
        return keep
    order = np.lexsort(F.T[::-1])  # by the first objective, then the next ...
    if m == 1:
        keep[order[0]] = True
    elif m == 2:
        best = math.inf
        for i in order:
            if F[i, 1] < best:
                keep[i] = True
                best = F[i, 1]
    elif m == 3:
        stair = _Staircase()
        for i in order:
            keep[i] = stair.insert(F[i, 1], F[i, 2])
    else:
        kept: list[int] = []
        for i in order:
            if not (kept and np.any(np.all(F[kept] <= F[i], axis=1))):
                keep[i] = True
                kept.append(i)
    return keep


def _hv2(P: np.ndarray, ref: np.ndarray) -> float:
    P = P[np.lexsort((P[:, 1], P[:, 0]))]
    best = np.minimum.accumulate(P[:, 1])
    # each point's x extends until the next distinct x; its height is ref_y - best y so far
    x = np.append(P[:, 0], ref[0])
    return float(np.sum((x[1:] - x[:-1]) * (ref[1] - best)))


def _hv3(P: np.ndarray, ref: np.ndarray) -> float:
    P = P[np.argsort(P[:, 2], kind="stable")]
    z = np.append(P[:, 2], ref[2])
    stair = _Staircase(ref[:2])
    total = 0.0
    for i in range(len(P)):
        stair.insert(P[i, 0], P[i, 1])
        total += stair.area * (z[i + 1] - z[i])
    return float(total)


def thinned(x: npt.ArrayLike, points: int) -> np.ndarray:
    """Return the points of a sorted front nearest evenly spaced levels of one objective.

    A point added or dropped elsewhere (another machine's swarm) leaves the choice as it
    is, unlike a choice by rank.

    Parameters
    ----------
    x : array_like, shape (n,)
        One objective's values, sorted (e.g. ``front.normalised[:, 0]``).
    points : int
        Levels, evenly spaced between the ends of ``x``.

    Returns
    -------
    ndarray of int
        Indices (ascending, distinct) of the values nearest the levels: every index when
        ``n <= points``.

    Examples
    --------
    >>> from lti.pareto import thinned
    >>> thinned([0.0, 0.1, 0.5, 0.9, 1.0], 3).tolist()
    [0, 2, 4]
    """
    x = np.asarray(x, dtype=float)
    if len(x) <= points:
        return np.arange(len(x))
    levels = np.linspace(x[0], x[-1], points)
    j = np.clip(np.searchsorted(x, levels), 1, len(x) - 1)
    return np.unique(np.where(levels - x[j - 1] <= x[j] - levels, j - 1, j))


def hypervolume(F: npt.ArrayLike, reference: npt.ArrayLike) -> float:
    """Exact hypervolume dominated by the rows of ``F`` and bounded by ``reference``.

    2-D: a sort and a sum; 3-D: a sweep over the third objective, each slab's exact 2-D
    area kept up to date in a staircase (``O(n log n)`` plus list moves); 4-D and more:
    slicing (HSO) down to 3-D.

    Parameters
    ----------
    F : array_like, shape (n, m)
        Objective vectors (minimised), any m >= 1.
    reference : float or array_like, shape (m,)
        Reference point; rows not strictly below it in every objective add nothing.

    Returns
    -------
    float
        The hypervolume, in the product of the objectives' units.

    References
    ----------
    .. [1] L. While, P. Hingston, L. Barone and S. Huband, "A faster algorithm for
       calculating hypervolume", IEEE Trans. Evolutionary Computation 10(1), 2006, 29-38.

    Examples
    --------
    Two squares of area 0.75 each overlapping in 0.25:

    >>> from lti.pareto import hypervolume
    >>> hypervolume([[0.5, 1.5], [1.5, 0.5]], 2.0)
    1.25
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    m = F.shape[1]
    ref = np.broadcast_to(np.asarray(reference, dtype=float), (m,))
    F = F[np.all(F < ref, axis=1)]
    if not len(F):
        return 0.0
    if m == 1:
        return float(ref[0] - F[:, 0].min())
    if m == 2:
        return _hv2(F, ref)
    if m == 3:
        return _hv3(F, ref)
    F = F[np.argsort(F[:, -1], kind="stable")]
    z = np.append(F[:, -1], ref[-1])
    total = 0.0
    for i in range(len(F)):
        h = z[i + 1] - z[i]
        if h > 0:
            total += h * hypervolume(F[: i + 1, :-1], ref[:-1])
    return float(total)


# ---------------------------------------------------------------------------------------
# the epsilon-constraint sweep


@dataclass(frozen=True)
class EpsTask:
    """One PSO run of the epsilon-constraint sweep (a picklable work unit).

    The run minimises objective ``primary`` (normalised) subject to ``F_j/F0_j <= eps[j]``
    and the problem's constraints (the travel limit among them).

    Attributes
    ----------
    problem : DesignProblem
        The front's problem (:func:`problem_of`).
    primary : int
        Index of the objective minimised.
    eps : tuple of float or None
        Upper bound of each objective, normalised (S0 = 1); None leaves it free.
    options : PSOOptions
        The run's swarm settings.
    seed : int
        The run's seed (:func:`lti.swarm.derive_seed`).
    """

    problem: DesignProblem
    primary: int
    eps: tuple
    options: PSOOptions
    seed: int


@dataclass(frozen=True)
class EpsRun:
    """Outcome of one epsilon-constraint run: its best point and its feasible archive.

    Attributes
    ----------
    task_eps : tuple
        The run's epsilon bounds (:attr:`EpsTask.eps`), ``None`` on the primary objective.
    primary : int
        Index of the objective the run minimised.
    best_F : ndarray, shape (m,)
        The best point's objectives, normalised (S0 = 1); ``inf`` if no point was feasible.
    feasible : bool
        Whether the run found a feasible point.
    F : ndarray, shape (n, m)
        The non-dominated feasible points it evaluated, normalised objectives.
    X : ndarray, shape (n, 2p)
        Their values, front then rear (N/m, N s/m, kg).
    """

    task_eps: tuple
    primary: int
    best_F: np.ndarray  # normalised, inf if infeasible
    feasible: bool
    F: np.ndarray
    X: np.ndarray


class _Archive:
    """Feasible points collected in batches, reduced to their non-dominated set."""

    def __init__(self, m: int, d: int):
        self.parts_F: list[np.ndarray] = [np.empty((0, m))]
        self.parts_X: list[np.ndarray] = [np.empty((0, d))]

    def add(self, F: np.ndarray, X: np.ndarray) -> None:
        if len(F):
            self.parts_F.append(np.asarray(F, dtype=float))
            self.parts_X.append(np.asarray(X, dtype=float))

    def front(self) -> tuple[np.ndarray, np.ndarray]:
        """(F, X) of the non-dominated points, sorted by the first objective."""
        F, X = np.vstack(self.parts_F), np.vstack(self.parts_X)
        keep = nondominated(F)
        F, X = F[keep], X[keep]
        order = np.lexsort(F.T[::-1])
        F, X = F[order], X[order]
        distinct = _distinct(F)
        return F[distinct], X[distinct]


def run_eps(task: EpsTask) -> EpsRun:
    """Run one epsilon-constrained PSO (a work unit for any executor).

    The epsilon bounds are constraints like the problem's own: Deb's rules decide between
    infeasible designs (:mod:`lti.swarm`).  Every feasible design the run evaluates enters
    its archive.

    Parameters
    ----------
    task : EpsTask
        The run.

    Returns
    -------
    EpsRun
        The best point (normalised objectives), whether it meets every bound, and the
        non-dominated archive of feasible points (normalised F and values X).
    """
    prob = task.problem
    m = len(prob.objectives)
    archive = _Archive(m, prob.xl.size)
    eps = np.array([np.inf if e is None else e for e in task.eps])

    def func(X):
        ev = prob.evaluate(X)
        Fn = ev.objective_values()
        ok = ev.violation == 0.0
        archive.add(Fn[ok], X[ok])
        with np.errstate(invalid="ignore"):
            over = np.where(np.isfinite(eps), np.maximum(Fn / eps - 1.0, 0.0), 0.0).sum(axis=1)
        return Fn[:, task.primary], np.where(np.isnan(over), np.inf, ev.violation + over)

    res = pso(func, prob.xl, prob.xu, task.options, seed=task.seed, progress=False)
    ev = prob.evaluate(res.x[None])
    Fn = ev.objective_values()[0]
    with np.errstate(invalid="ignore"):
        feasible = bool(ev.violation[0] == 0.0 and np.all(Fn <= eps * (1 + 1e-9)))
    AF, AX = archive.front()
    return EpsRun(task.eps, task.primary, Fn, feasible, AF, AX)




@dataclass(frozen=True, repr=False, eq=False)
class ParetoFront(Result):
    """A layout's front, with what :func:`pareto` was asked for.

    ``to_dict()`` is the JSON ``halfcar pareto`` prints and ``str()`` its text.

    Attributes
    ----------
    problem : DesignProblem
        The front's problem (:func:`problem_of`): objectives, scenario and constraints.
    F : ndarray, shape (n, m)
        Objective values of the non-dominated designs, sorted by the first: normalised by
        S0 and aggregated over the cases, times S0's value on the first case (so SI for a
        single case).
    X : ndarray, shape (n, 2p)
        Their values, front then rear (N/m, N s/m, kg).
    reference : ndarray, shape (m,)
        Hypervolume reference point, normalised (S0 = 1).
    hypervolume : float
        Of :attr:`normalised` (S0 = 1) up to ``reference``.
    runs : tuple of EpsRun
        Anchors first, then the grid.
    name : str
        The layout's name: the preset's, the mapping's key, or the expression.
    layout : str
        The layout as given (a preset name or an expression).
    travel_limit : float, "S0" or None
        The bound on each axle's RMS travel, m (:func:`problem_of`).
    points : int
        Epsilon levels per constrained objective.
    options : PSOOptions
        The swarm settings of every run.
    seed : int
        The base seed.
    marks : dict of str to ndarray
        The objective values (as :attr:`F`) of S0's Table 3 design and, for a preset
        layout, of the preset's: ``{"S0 (Table 3)": ..., "S1 (Table 3)": ...}``; and of
        the baseline when it is another design (``"baseline"``, or its preset's name).
    """

    problem: DesignProblem
    F: np.ndarray
    X: np.ndarray
    reference: np.ndarray
    hypervolume: float
    runs: tuple = ()
    name: str = ""
    layout: str = ""
    travel_limit: float | str | None = None
    points: int = 0
    options: PSOOptions = PSOOptions()
    seed: int = 0
    marks: dict = field(default_factory=dict)

    @property
    def objectives(self) -> tuple[str, ...]:
        """The objectives, in order."""
        return self.problem.objectives

    @property
    def units(self) -> list[str]:
        """The SI unit of each objective (``"m/s^2"``, ``"N"`` ...)."""
        return [outputs.unit(o) for o in self.objectives]

    @property
    def baseline(self) -> np.ndarray:
        """The baseline's value of each objective on the first case (SI): ``F / normalised``.

        The baseline is S0 (Table 3) by default."""
        return _scale(self.problem)

    @property
    def normalised(self) -> np.ndarray:
        """``F`` divided by the baseline's values (baseline = 1 in every objective)."""
        return self.F / _scale(self.problem)

    @property
    def anchors(self) -> np.ndarray:
        """Normalised best point of each single-objective run (rows)."""
        return np.array([r.best_F for r in self.runs[: len(self.problem.objectives)]])

    def design(self, i: int) -> Suspension:
        """Return the ``i``-th point's design.

        Parameters
        ----------
        i : int
            Index of the point (row of ``F`` and ``X``).

        Returns
        -------
        Suspension
            One design (``.front``, ``.rear``: N/m, N s/m, kg).
        """
        return self.problem.split(self.X[i])

    def _inputs(self) -> dict:
        p = self.problem
        ld, cond = p.cases[0]
        ref = self.reference
        coherence = p.scenario.coherence
        return inputs("pareto", vehicle=ld.vehicle.as_dict(), road=cond.road.as_dict(),
                      speed=cond.speed, independent=p.independent, layout=self.layout,
                      **({"coherence": str(coherence)} if coherence is not None else {}),
                      profile=p.describe(), network=p.network.expression,
                      objectives=list(self.objectives), travel_limit=self.travel_limit,
                      points=self.points, particles=self.options.particles,
                      iterations=self.options.iterations, seed=self.seed,
                      reference=float(ref[0]) if np.all(ref == ref[0]) else ref.tolist(),
                      point=p.point)

    def to_dict(self) -> dict:
        """The JSON ``halfcar pareto`` prints.

        Returns
        -------
        dict
            ``inputs`` (the echo), ``objectives``, ``units``, ``baseline`` (the baseline's
            values, SI: S0's by default), ``reference``, ``hypervolume``, ``marks`` and
            ``points`` (each with its ``values``, SI, and its ``front`` and ``rear``
            element values); ``baseline_design`` (``name``, ``design``, ``breaks``:
            :func:`lti.assessment.baseline_json`) for a baseline other than S0 or one that
            breaks the constraints.
        """
        o = self.objectives
        designs = [self.design(i) for i in range(len(self.F))]
        return {"inputs": self._inputs(), "objectives": list(o), "units": self.units,
                "baseline": dict(zip(o, self.baseline.tolist())),
                "reference": self.reference.tolist(), "hypervolume": self.hypervolume,
                "marks": {k: dict(zip(o, v.tolist())) for k, v in self.marks.items()},
                "points": [strut_json({"values": dict(zip(o, f.tolist())),
                                       "front": s.front.as_dict(), "rear": s.rear.as_dict()},
                                      self.problem.scenario.car)
                           for f, s in zip(self.F, designs)],
                **_baseline_design_json(self.problem)}

    def to_csv(self) -> str:
        """The front as CSV text.

        Returns
        -------
        str
            ``#`` lines of the inputs and the hypervolume, a header, a units row, then per
            point its values (SI), normalised values and element values (N/m, N s/m, kg).
        """
        p, o = self.problem, self.objectives
        names = p.network.names
        buf = io.StringIO()
        for k, v in self._inputs().items():
            buf.write(f"# {k}: {v}\n")
        buf.write(f"# hypervolume: {self.hypervolume!r} (normalised, reference "
                  f"{self.reference.tolist()})\n")
        axles = p.scenario.vehicle.axles  # a quarter car's: front, its one strut
        head = ([*o, *(f"{n}_over_{p.baseline_name}" for n in o)]
                + [f"{ax}.{n}" for ax in axles for n in names])
        buf.write(",".join(head) + "\n")
        buf.write(",".join(self.units + ["-"] * len(o)
                           + [ELEMENT_KINDS[n[0]][1] for n in names] * len(axles)) + "\n")
        for f, fn, x in zip(self.F, self.normalised, self.X):
            buf.write(",".join(f"{v:.10g}" for v in (*f, *fn, *x)) + "\n")
        return buf.getvalue()

    def __str__(self) -> str:
        p, o = self.problem, self.objectives
        if len(p.cases) == 1:
            c = p.conditions[0]
            where = f"road {c.road.name} at {c.speed:g} m/s"
        else:
            where = f"{len(p.cases)} cases, {p.aggregate} of the normalised values"
        lim = self.travel_limit
        where += ("" if lim is None else ", travel limit "
                  + (f"{p.baseline_name} (each axle)" if lim == "S0" else f"{lim:g} m"))
        ref = self.reference
        ref_text = f"{ref[0]:g}" if np.all(ref == ref[0]) else ", ".join(f"{r:g}" for r in ref)
        lines = [f"pareto front of {self.name} ({p.network.expression}): {', '.join(o)}; "
                 f"{where}", *vehicle_lines(p.loads),
                 f"{len(self.F)} distinct non-dominated designs from {len(self.runs)} PSO "
                 f"runs; hypervolume {self.hypervolume:.5g} (normalised by "
                 f"{p.baseline_name}'s values, reference {ref_text})",
                 *baseline_lines(p, p.baseline_breaks()),
                 "  ".join(f"{n + ' (' + u + ')':>22}" for n, u in zip(o, self.units))]
        idx = np.unique(np.linspace(0, len(self.F) - 1, min(TEXT_ROWS, len(self.F)))
                        .astype(int))
        rows = [("  ".join(f"{v:>22.5g}" for v in self.F[i])) for i in idx]
        lines += dict.fromkeys(rows)  # distinct only: neighbours can agree to the digits shown
        lines += [f"{k}: " + ", ".join(f"{n} = {x:.5g}" for n, x in zip(o, v))
                  for k, v in self.marks.items()]
        return "\n".join(lines)


class ParetoFronts(Result, Mapping):
    """The fronts of several layouts (:func:`pareto`), by name.

    A mapping of name to :class:`ParetoFront`, in the order given.

    Parameters
    ----------
    fronts : mapping of str to ParetoFront
        The fronts, by layout name.
    """

    def __init__(self, fronts: Mapping[str, ParetoFront]) -> None:
        self._fronts = dict(fronts)

    def __getitem__(self, name: str) -> ParetoFront:
        return self._fronts[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._fronts)

    def __len__(self) -> int:
        return len(self._fronts)

    def to_dict(self) -> dict:
        """Every front's :meth:`ParetoFront.to_dict`, by name.

        Returns
        -------
        dict
            ``{"fronts": {name: front.to_dict(), ...}}``.
        """
        return {"fronts": {k: f.to_dict() for k, f in self._fronts.items()}}

    def __str__(self) -> str:
        return "\n\n".join(str(f) for f in self._fronts.values())


def _map(fn, tasks, executor, progress, done: list) -> list:
    """Results of ``fn`` over ``tasks`` in submission order (deterministic merge); the first
    failure is raised once every unit has finished."""
    out: list = [None] * len(tasks)
    first = None
    for i, result, error in run_units(fn, tasks, executor):
        if error is not None:
            first = first or error
            continue
        out[i] = result
        done[0] += 1
        if progress is not None:
            progress(done[0], done[1])
    if first is not None:
        raise first
    return out

def estimate(problems: Sequence[DesignProblem], runs: int, options: PSOOptions = PSOOptions(), *,
             workers: int = 1, local: bool = True) -> Estimate:
    """Estimate the wall time of a sweep of ``runs`` PSO runs per problem, measured on the spot.

    One swarm evaluation of each problem is timed on this machine now (as
    :func:`lti.swarm.estimate_tuning` does); the runs go to the workers longest first
    (:func:`lti.budget.makespan`), a local pool sharing the cores with the other work
    running now (:func:`lti.budget.fair_share`).

    Parameters
    ----------
    problems : sequence of DesignProblem
        One per layout.
    runs : int
        PSO runs per problem (anchors and grid).
    options : PSOOptions, default ``PSOOptions()``
        The swarm settings of every run.
    workers : int, default 1
        Workers the runs share.
    local : bool, default True
        Whether the workers are a local pool (sharing this machine's cores with the other
        work running now) rather than a cluster's.

    Returns
    -------
    lti.budget.Estimate
        The estimated wall time, s, against :data:`lti.budget.MAX_SECONDS`.
    """
    units = []
    for prob in problems:
        per = swarm_seconds_per_design(partial(seconds_per_design, prob), options.particles)
        units += [per * options.particles * (options.iterations + 1)] * runs
    return Estimate(f"{runs * len(problems)} PSO runs", pool_seconds(units, workers, local),
                    MAX_SECONDS,
                    basis="measured one swarm of each layout on this machine now",
                    workers=workers)


def _grid(anchors: np.ndarray, points: int) -> list[tuple]:
    """eps tuples (None for the primary) between the anchors' extremes, ends excluded."""
    m = anchors.shape[1]
    levels = []
    for j in range(1, m):
        col = anchors[:, j]
        col = col[np.isfinite(col)]
        lo, hi = (col.min(), col.max()) if len(col) else (1.0, 1.0)
        if not hi > lo:
            levels.append([hi])
            continue
        levels.append(list(lo + (hi - lo) * (np.arange(1, points + 1) / (points + 1))))
    grid: list[tuple] = [()]
    for lv in levels:
        grid = [g + (e,) for g in grid for e in lv]
    return [(None, *g) for g in grid]




_ONE = (str, Network, Layout, ResolvedLayout)


def _named(layouts) -> dict[str, tuple[str, ResolvedLayout]]:
    """``{name: (layout as given, resolved)}`` of one layout or several."""
    if isinstance(layouts, _ONE):
        r = resolve_layout(layouts)
        return {r.label: (layouts if isinstance(layouts, str) else r.label, r)}
    if isinstance(layouts, Mapping):
        items = list(layouts.items())
    elif isinstance(layouts, Sequence):
        items = [(str(x), x) for x in layouts]
    else:
        raise InputTypeError(f"layouts must be a preset name, an expression, a Network, or a "
                             f"sequence or mapping of them, got {type(layouts).__name__}")
    if not items:
        raise InputError("layouts must not be empty")
    out = {}
    for name, lay in items:
        r = resolve_layout(lay)
        out[str(name)] = (lay if isinstance(lay, str) else r.label, r)
    return out


def pareto(layouts: str | Network | Sequence | Mapping, objectives: Sequence[str],
           scenario: Scenario | None = None, *,
           constraints: Sequence[Constraint] | None = None,
           travel_limit: float | str | None = None, points: int | None = None,
           options: PSOOptions = PSOOptions(), seed: int = 0,
           reference: float | Sequence[float] = REFERENCE, bounds: Mapping | None = None,
           executor: Executor | None = None, workers: int | None = None,
           progress: Callable[[int, int], None] | None = None,
           on_estimate: Callable[[Estimate], None] | None = None,
           baseline: Suspension | str = "S0") -> ParetoFront | ParetoFronts:
    """Pareto front of a layout (or fronts of several) by an epsilon-constraint PSO sweep.

    Parameters
    ----------
    layouts : str, Network, or sequence or mapping of them
        One layout (a preset name or a network expression) gives a :class:`ParetoFront`;
        several (a sequence, keyed by their ``str``, or a mapping of name to layout) give
        :class:`ParetoFronts`, every run of one stage submitted together.
    objectives : sequence of str
        2 or 3 registered outputs (:mod:`lti.outputs`), all minimised.
    scenario : Scenario, optional
        Where and how the car is used (default ``Scenario()``: grade A at 10 m/s on the
        paper's car); the objectives combine over its cases by its ``aggregate`` rule.
    constraints : sequence of Constraint, optional
        Default :data:`lti.problem.DEFAULT_CONSTRAINTS`.
    travel_limit : float, "S0" or None, optional
        Bound on each axle's RMS travel, m, or ``"S0"`` for S0's own (:func:`problem_of`).
    points : int, optional
        Epsilon levels per constrained objective (default 12 for two objectives, 5 for
        three); ``m + points^(m-1)`` runs per layout, at most :data:`MAX_RUNS`.
    options : PSOOptions, default ``PSOOptions()``
        Of every run.
    seed : int, default 0
        Base seed; each run's seed is a hash of it, the network, the objectives and the
        run's index (:func:`lti.swarm.derive_seed`).
    reference : float or sequence of float, default ``REFERENCE``
        Hypervolume reference point, normalised (S0 = 1), in ``(0, REFERENCE_MAX]``.
    bounds : mapping, optional
        Per-element overrides of the paper's bounds.
    executor : Executor, optional
        Where the runs go (default: in this process).
    workers : int, optional
        Workers the time estimate counts on (default: every local core with an executor,
        1 without).
    progress : callable, optional
        ``progress(done, total)`` after each finished run.
    on_estimate : callable, optional
        Called with the measured time estimate (:func:`estimate`, s) before any run
        starts; it may raise to stop the sweep (the command line's refusal,
        ``lti.app.policy.refuser``).
    baseline : Suspension or str, default "S0"
        The design the objectives are normalised by (any network; a preset name gives its
        Table 3 values), held to the same constraints: :func:`problem_of`.

    Returns
    -------
    ParetoFront or ParetoFronts
        The layout's front, or the fronts by name.

    Raises
    ------
    lti.errors.InputError
        For bad objectives, layouts, scenario, options, ``points`` (also more than
        :data:`MAX_RUNS` runs) or ``reference`` (the message names the parameter).
    lti.problem.Infeasible
        If no design of a layout met the constraints.

    Examples
    --------
    A tiny sweep, to show the call (2 anchors and 2 epsilon levels of a 6-particle swarm;
    a real front uses the default options):

    >>> import numpy as np
    >>> from lti.pareto import pareto
    >>> from lti.scenario import Scenario
    >>> from lti.swarm import PSOOptions
    >>> f = pareto("S1", ["body_acc", "travel_max"], Scenario(road="A", speed=10.0),
    ...            points=2, options=PSOOptions(particles=6, iterations=3), seed=0)
    >>> f.F.shape, len(f.runs)
    ((12, 2), 4)
    >>> np.round(f.baseline, 4)  # S0: body acceleration m/s^2, travel m
    array([0.1794, 0.0017])
    >>> np.round(f.normalised[0], 4), round(f.hypervolume, 4)
    (array([0.8185, 1.3308]), 1.202)
    """
    named = _named(layouts)
    point = None if scenario is None else getattr(scenario, "point", None)
    objs = check_objectives(objectives, point)
    m = len(objs)
    if points is None:
        points = 12 if m == 2 else 5
    if isinstance(points, bool) or not isinstance(points, int) or points < 1:
        raise InputError(f"points must be a positive integer, got {points!r}")
    runs = m + points ** (m - 1)
    if runs > MAX_RUNS:  # before the estimate: its per-run list alone would fill the memory
        raise InputError(f"points: {points} levels make {runs} PSO runs per layout ({m} "
                         f"anchors and {points}^{m - 1} epsilon runs); at most MAX_RUNS = "
                         f"{MAX_RUNS}")
    problems = {name: problem_of(r.network, objs, scenario, constraints=constraints,
                                 travel_limit=travel_limit, bounds=bounds, baseline=baseline)
                for name, (_, r) in named.items()}
    ref = np.broadcast_to(np.asarray(reference, dtype=float), (m,)).copy()
    if not (np.all(ref > 0) and np.all(ref <= REFERENCE_MAX)):
        raise InputError(f"reference must lie in (0, {REFERENCE_MAX:g}] (in units of S0's "
                         f"value, in every objective), got {reference!r}")
    pool = 1 if executor is None and workers is None else pool_size(executor, workers)
    est = estimate(list(problems.values()), runs, options, workers=pool,
                   local=executor is None or workers is None
                   or isinstance(executor, LocalPool))
    if on_estimate is not None:
        on_estimate(est)
    all_runs = _sweep(problems, objs, points, options, seed, executor, progress, runs)
    limit = travel_constraints(travel_limit)[0].value if travel_limit is not None else None
    out = {}
    for name, prob in problems.items():
        arch = _Archive(m, prob.xl.size)
        for run in all_runs[name]:
            arch.add(run.F, run.X)
        Fn, X = arch.front()
        if not len(Fn):
            cons = "; ".join(str(c) for c in (*prob.as_bounds, *prob.constraints))
            raise Infeasible(f"no design of {name} met the constraints ({cons}) in "
                             f"{len(all_runs[name])} PSO runs: relax them")
        given, r = named[name]
        base = prob.baseline_design
        preset = base.name if base.is_preset() else None
        marks = {f"{k} (Table 3)": evaluate_objectives(prob, k)
                 for k in dict.fromkeys(("S0", r.name, preset)) if k is not None}
        if preset is None:
            marks["baseline"] = evaluate_objectives(prob, base)
        out[name] = ParetoFront(prob, Fn * _scale(prob), X, ref, hypervolume(Fn, ref),
                                tuple(all_runs[name]), name=name, layout=given,
                                travel_limit=limit, points=points, options=options,
                                seed=seed, marks=marks)
    return out[next(iter(out))] if isinstance(layouts, _ONE) else ParetoFronts(out)


def _sweep(problems: dict, objs: tuple, points: int, options: PSOOptions, seed: int,
           executor, progress, runs: int) -> dict[str, list[EpsRun]]:
    """Every layout's runs, anchors first: the anchors of all layouts, then their grids."""
    m = len(objs)
    done = [0, runs * len(problems)]
    anchor_tasks = [EpsTask(p, j, (None,) * m, options, derive_seed(
        seed, p.network.expression, objs, "anchor", j)) for p in problems.values()
        for j in range(m)]
    anchor_runs = _map(run_eps, anchor_tasks, executor, progress, done)
    by_layout = {name: anchor_runs[i * m:(i + 1) * m] for i, name in enumerate(problems)}
    grid_tasks, owner = [], []
    for name, prob in problems.items():
        anchors = np.array([r.best_F for r in by_layout[name]])
        for g, eps in enumerate(_grid(anchors, points)):
            grid_tasks.append(EpsTask(prob, 0, eps, options, derive_seed(
                seed, prob.network.expression, objs, "grid", g)))
            owner.append(name)
    done[1] = done[0] + len(grid_tasks)
    grid_runs = _map(run_eps, grid_tasks, executor, progress, done)
    return {name: by_layout[name] + [r for r, o in zip(grid_runs, owner) if o == name]
            for name in problems}
