"""The catalogue: tune every network of :mod:`lti.catalogue` by PSO, rank them by J.

:func:`catalogue` is the verb (``halfcar catalogue``); it returns a
:class:`CatalogueResult`, which renders itself (``to_dict()``: the command line's
JSON; ``str``: its text).

Each network is one independent, deterministic work unit (:class:`Task` ->
:func:`tune` -> :class:`Row`), so the search runs on any
:class:`concurrent.futures.Executor`: by default a process pool on the local cores (one
worker runs in-process), on a cluster e.g. ``dask.distributed.Client(address)
.get_executor()``.  A task carries its scenario, objective and constraints as values
(picklable).  Results never depend on the executor, the worker count or the order in
which units finish.

What one unit does
------------------
* **Design problem**: the same :class:`lti.problem.DesignProblem` as ``halfcar
  optimize`` (the :class:`lti.scenario.Scenario`, the :class:`lti.fitness.Objective`:
  eq (24) normalised so that S0 scores 1 by default, and the constraints), so every row
  re-checks with ``halfcar check``.  By default each strut's static stiffness must lie
  within 10-100 kN/m (:data:`lti.problem.DEFAULT_CONSTRAINTS`): a design that cannot carry
  the car is never ranked.
* **Bounds**, generic per element kind (:data:`lti.problem.KIND_BOUNDS`, the paper's
  ranges): every spring 1-100 kN/m, every damper 500-5000 N s/m, every inerter 50-800 kg,
  front and rear independent.  ``kind_bounds`` overrides a kind for every network.
* **Seed**: :func:`network_seed`, the first 8 hex digits of SHA-256 of ``"<base seed>:
  <canonical expression>"``: stable across processes, machines and Python versions
  (unlike ``hash()``), and independent of which other networks are searched.
* **Restarts that detect stuck runs**: ``restarts`` PSO runs (seeds ``seed, seed + 1,
  ...``, as :func:`lti.swarm.tune`); the result is *confirmed* when a second run lands
  within :data:`lti.swarm.AGREE` (relative) of the best.  Otherwise more runs are made, up
  to ``max_restarts``; the row keeps every run's J (``restarts``), their relative
  ``spread`` and ``confirmed``.

Checkpoints and failures
------------------------
No finished row is lost, whatever stops the run:

* **Checkpoint.**  With ``checkpoint=path`` every finished row is appended to a JSON-lines
  file as it arrives (first line: the settings, :func:`settings_of`; :mod:`lti.checkpoint`:
  fsynced, never rewritten, a torn last line cut off, one run per file at a time); a later
  call with the same path and the same settings reuses those rows and runs only the rest;
  different settings are refused, naming the first value that differs.  A checkpoint of
  an older format (version 3, whose header held the problem's keywords) is refused with
  its version: rerun it with that halfcar, or start a new file.
* **Failed units** (a worker lost, the executor shut down, a unit's own error): the others
  go on, the rows that finished are kept (in the checkpoint and on the exception) and
  :class:`CatalogueIncomplete` is raised: rerun with the same checkpoint to resume.
* **A stalled run** (a stopped or unreachable worker): when no unit finishes for
  ``stall`` seconds (default :func:`lti.executor.stall_limit` of the estimated time of a
  unit) the watchdog gives up on the units still out; :class:`CatalogueIncomplete` names
  them, with the finished rows kept as above.
* **A checkpoint that cannot be written** (a full disk, a file-size limit): the run stops
  at once (the file keeps every row written before), and :class:`CatalogueIncomplete`
  holds every finished row, also the ones the file could not take (``unsaved``), and the
  error.
* **An interrupt** (Ctrl-C; the command line turns SIGTERM into one too): the units in
  flight are dropped (a local pool's workers are killed at once) and
  :class:`CatalogueInterrupted`, a ``KeyboardInterrupt``, carries the finished rows.

Size and time
-------------
:func:`estimate` predicts the wall time from one swarm evaluation of a network of every
size, timed on this machine now; :func:`catalogue` reports it to ``on_estimate`` before
any unit starts and never refuses for time (the command line does:
``lti.app.policy.refuser``).

One set of admittances, several networks
----------------------------------------
Networks that realise the same *set* of admittances with different values are searched
separately, not merged: the element bounds map to different bounds on the values that
set is realised with, so their optima differ.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shlex
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import CancelledError, Executor
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from . import checkpoint as ckpt
from . import swarm
from ._validate import positive_int
from .assessment import baseline_json, baseline_lines
from .budget import MAX_SECONDS, Estimate, pool_seconds
from .catalogue import Catalogue, canonical_key
from .errors import InputError, InputTypeError, RunIncomplete
from .executor import LocalPool, local_executor, pool_size, run_units, stall_limit, stop
from .fitness import Objective, WeightsSpec, as_objective
from .network import Network, parse_network
from .presets import LAYOUTS, resolve_layout
from .problem import (
    DEFAULT_CONSTRAINTS,
    KIND_BOUNDS,
    Constraint,
    DesignProblem,
    Infeasible,
    default_constraints,
    kind_of,
    static_summary,
)
from .rendering import Result, package_version, strut_json, vehicle_lines
from .road import DEFAULT_N1
from .scenario import Scenario
from .suspension import Suspension, as_suspension
from .swarm import PSOOptions, derive_seed, seconds_per_design, swarm_seconds_per_design
from .vehicle import HalfCar

_S0 = Suspension("S0")

__all__ = ["Task", "Row", "CatalogueResult", "CatalogueIncomplete", "CatalogueInterrupted",
           "KIND_BOUNDS", "PAPER_LAYOUTS", "network_seed", "check_command",
           "scenario_check_options", "vehicle_file_note", "VEHICLE_FILE",
           "tune", "catalogue", "estimate", "settings_of", "read_checkpoint",
           "check_checkpoint", "write_checkpoint"]

_CHECKPOINT_KIND = "halfcar-catalogue-checkpoint"
#: Version 4: the settings hold the scenario's and the objective's ``to_dict`` (3: the
#: design problem's description; 2: the road's key ``grade``).
_CHECKPOINT_VERSION = 4
#: The paper's layouts, located in every ranking.
PAPER_LAYOUTS = ("S0", "S1", "S2", "S3", "S3b")


def network_seed(network: str | Network, base: int = 0) -> int:
    """Return the deterministic PSO seed of one network.

    The seed is :func:`lti.swarm.derive_seed` of the base seed and the parsed expression
    (:attr:`lti.network.Network.expression`: spacing normalised, elements in the order
    written), so it does not depend on which other networks are searched.

    Parameters
    ----------
    network : str or Network
        A network expression (not a preset name) or a network.
    base : int, default 0
        The search's base seed.

    Returns
    -------
    int
        A seed in ``[0, 2**32)``.

    Raises
    ------
    lti.errors.InputError
        If ``network`` is not a well-formed expression.

    Examples
    --------
    >>> from lti.search import network_seed
    >>> network_seed("k | (b - c)") == network_seed("k|(b-c)")
    True
    """
    return derive_seed(base, parse_network(network).expression)


def _kind_overrides(net: Network, kind_bounds: Mapping | None) -> dict:
    """Per-element bounds of a network from per-kind overrides."""
    out = {}
    for kind, pair in dict(kind_bounds or {}).items():
        if kind not in KIND_BOUNDS:
            raise InputError(f"kind_bounds keys must be {', '.join(KIND_BOUNDS)}, got {kind!r}")
        for n in net.names:
            if kind_of(n) == kind:
                out[n] = tuple(pair)
    return out


@dataclass(frozen=True)
class Task:
    """One picklable work unit: a network and everything needed to tune it.

    Attributes
    ----------
    network : str
        The network's expression.
    scenario : Scenario
        Where and how the car is used.
    objective : Objective
        The objective J.
    constraints : tuple of Constraint
        The constraints (:data:`lti.problem.DEFAULT_CONSTRAINTS` by default).
    options : PSOOptions
        The swarm settings of every run.
    seed : int
        Seed of the first run (:func:`network_seed`); run ``i`` uses ``seed + i``.
    restarts : int, default 3
        PSO runs made in any case.
    max_restarts : int, default 6
        The most runs, made while no two agree within :data:`lti.swarm.AGREE`.
    kind_bounds : mapping, optional
        ``{"spring" | "damper" | "inerter": (lo, hi)}`` (SI) overriding
        :data:`lti.problem.KIND_BOUNDS` for every element of that kind.
    baseline : Suspension, optional
        The design J is relative to (default S0, :class:`lti.problem.DesignProblem`).
    """

    network: str
    scenario: Scenario
    objective: Objective
    constraints: tuple
    options: PSOOptions
    seed: int
    restarts: int = 3
    max_restarts: int = 6
    kind_bounds: Mapping | None = None
    baseline: Suspension | None = None

    def __reduce__(self):
        # an Objective's weights are a read-only mapping, which pickle cannot take: send
        # them as a dict (a process pool or a cluster pickles every task)
        obj = self.objective
        weights = dict(obj.weights) if isinstance(obj.weights, Mapping) else obj.weights
        return (_task, (self.network, self.scenario, weights, obj.travel, self.constraints,
                        self.options, self.seed, self.restarts, self.max_restarts,
                        self.kind_bounds, self.baseline))

    def problem(self) -> DesignProblem:
        """The design problem of this unit (bounds from :attr:`kind_bounds`).

        Returns
        -------
        DesignProblem
            The network in the scenario, with the objective and constraints.
        """
        net = parse_network(self.network)
        return DesignProblem(net, self.scenario, objective=self.objective,
                             constraints=self.constraints,
                             bounds=_kind_overrides(net, self.kind_bounds),
                             baseline=_S0 if self.baseline is None else self.baseline)


def _task(network, scenario, weights, travel, *rest) -> Task:
    return Task(network, scenario, Objective(weights, travel), *rest)


@dataclass(frozen=True)
class Row:
    """The tuned result of one network.

    Attributes
    ----------
    network : str
        Canonical expression (``halfcar check`` accepts it as the layout).
    J : float
        Objective at the best design (the ``J`` that ``halfcar check`` prints);
        ``inf`` if no restart found a design with a stationary RMS.
    front, rear : dict
        Element values, SI.
    rms : dict
        RMS of the objective's outputs (SI), eq (24)'s six first.
    restarts : tuple of float
        J of every PSO run, in seed order.
    seed : int
        Seed of the first run (:func:`network_seed`).
    confirmed : bool
        A second run reached the best J within :data:`lti.swarm.AGREE`.
    at_bounds : tuple of str
        Values that ended on a bound (``front.k``, ...).
    static : dict
        ``{"static_stiffness": {"front", "rear"}, "sag": {...}, "ride_omega": {...}}``
        of the best design on the first load case (N/m, m, rad/s;
        :func:`lti.problem.static_summary`); empty for an infeasible network.
    active : tuple of str
        Constraints active at the best design.
    infeasible : str
        Why no run met the constraints (then ``J`` is inf), else empty.
    seconds : float
        Wall time of the unit on its worker (not part of the result's identity).
    """

    network: str
    J: float
    front: dict
    rear: dict
    rms: dict
    restarts: tuple
    seed: int
    confirmed: bool
    at_bounds: tuple = ()
    static: dict = field(default_factory=dict)
    active: tuple = ()
    infeasible: str = ""
    seconds: float = field(default=0.0, compare=False)

    @property
    def spread(self) -> float:
        """``(max - min)/min`` of the restarts' J (0 for one run; inf if one failed)."""
        finite = [j for j in self.restarts if math.isfinite(j)]
        if not finite or len(finite) < len(self.restarts):
            return math.inf if len(self.restarts) > 1 else 0.0
        return (max(finite) - min(finite)) / min(finite)

    @property
    def elements(self) -> int:
        """Elements per strut."""
        return len(self.front)

    def to_json(self) -> dict:
        """Return the row as a JSON-able dict; :meth:`from_json` inverts it exactly.

        Returns
        -------
        dict
            The fields by name; non-finite numbers (J, restarts, RMS, static values) as
            None, tuples as lists.
        """
        d = dataclasses.asdict(self)
        d["J"] = _finite(self.J)
        d["restarts"] = [_finite(j) for j in self.restarts]
        d["rms"] = {k: _finite(v) for k, v in self.rms.items()}
        d["at_bounds"] = list(self.at_bounds)
        d["active"] = list(self.active)
        d["static"] = {k: {ax: _finite(x) for ax, x in v.items()} for k, v in self.static.items()}
        return d

    @classmethod
    def from_json(cls, d: Mapping) -> Row:
        """Rebuild a row from :meth:`to_json`'s dict (None read back as ``inf``).

        Parameters
        ----------
        d : mapping
            The dict, e.g. a line of a checkpoint file; ``at_bounds``, ``static``,
            ``active``, ``infeasible`` and ``seconds`` may be missing (older files).

        Returns
        -------
        Row
            The row.

        Raises
        ------
        KeyError
            If a required key is missing.
        TypeError, ValueError
            If a value cannot be converted (:class:`lti.errors.InputError` for a bad
            ``J``), or ``J`` is negative, NaN, or infinite (None)
            without the ``infeasible`` reason that explains it.
        """
        inf = math.inf
        J = inf if d["J"] is None else float(d["J"])
        if not (0 <= J < inf or (J == inf and d.get("infeasible"))):  # inf: no feasible design
            raise InputError(f"J must be finite and non-negative, got {d['J']!r}")
        return cls(network=d["network"], J=J,
                   front=dict(d["front"]), rear=dict(d["rear"]),
                   rms={k: inf if v is None else float(v) for k, v in d["rms"].items()},
                   restarts=tuple(inf if j is None else float(j) for j in d["restarts"]),
                   seed=int(d["seed"]), confirmed=bool(d["confirmed"]),
                   at_bounds=tuple(d.get("at_bounds", ())),
                   static={k: {ax: inf if x is None else float(x) for ax, x in v.items()}
                           for k, v in dict(d.get("static", {})).items()},
                   active=tuple(d.get("active", ())), infeasible=str(d.get("infeasible", "")),
                   seconds=float(d.get("seconds", 0.0)))


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


def tune(task: Task) -> Row:
    """Tune one network (the work unit; runs on any worker).

    ``task.restarts`` PSO runs, then more (up to ``task.max_restarts``) until two agree
    within :data:`lti.swarm.AGREE`; the best is kept (:func:`lti.swarm.tune`).  A network
    none of whose runs meets the constraints gives a row with ``J = inf`` and the reason in
    ``infeasible``.

    Parameters
    ----------
    task : Task
        The network and the settings.

    Returns
    -------
    Row
        The tuned row (``J = inf`` and the reason in ``infeasible`` for a network that
        cannot meet the constraints).
    """
    t0 = time.perf_counter()
    problem = task.problem()
    net = problem.network
    try:
        best = swarm.tune(problem, options=task.options, seed=task.seed, progress=False,
                          restarts=task.restarts, max_restarts=task.max_restarts)
    except Infeasible as e:  # no design of this network meets the constraints: ranked last
        return Row(network=net.expression, J=math.inf, front={}, rear={}, rms={},
                   restarts=(), seed=task.seed, confirmed=False, infeasible=str(e),
                   seconds=time.perf_counter() - t0)
    return Row(network=net.expression, **_fields_at(problem, best.result.x, best.result.f),
               restarts=tuple(float(j) for j in best.restarts), seed=task.seed,
               confirmed=best.confirmed, at_bounds=tuple(best.at_bounds),
               active=tuple(best.active), seconds=time.perf_counter() - t0)


def _fields_at(problem: DesignProblem, x: np.ndarray, J: float | None = None) -> dict:
    """A row's ``J`` (that of ``x`` unless given), values, RMS and static values at ``x``."""
    ev, design = problem.evaluate(x[None]), problem.split(x)
    return {"J": float(ev.J[0] if J is None else J), "front": design.front.as_dict(),
            "rear": design.rear.as_dict(),
            "rms": dict(zip(problem.outputs, (float(v) for v in ev.values[0, 0]))),
            "static": static_summary(problem, x)}


class CatalogueIncomplete(RunIncomplete):
    """Some work units did not finish, or the checkpoint could not be written.

    Parameters
    ----------
    message : str
        The one-line message.
    result : CatalogueResult
        Every row that finished.
    unsaved : int, default 0
        Finished rows that are not in the checkpoint.
    checkpoint_error : OSError or None, default None
        Why the checkpoint could not be written.

    Attributes
    ----------
    result : CatalogueResult
        Every row that finished (also in the checkpoint, if one was given, but for the
        ``unsaved`` ones); ``result.failed`` says what did not finish and why.
    unsaved : int
        Finished rows that are not in the checkpoint, because writing it failed.
    checkpoint_error : OSError or None
        Why the checkpoint could not be written.
    """

    def __init__(self, message: str, result: CatalogueResult, unsaved: int = 0,
                 checkpoint_error: OSError | None = None):
        super().__init__(message)
        self.result = result
        self.unsaved = unsaved
        self.checkpoint_error = checkpoint_error


class CatalogueInterrupted(KeyboardInterrupt):
    """The catalogue was interrupted; the rows that finished before are kept on it.

    Parameters
    ----------
    message : str
        The one-line message.
    result : CatalogueResult
        The rows that finished before the interrupt (also in the checkpoint, if one was
        given).
    interrupt : KeyboardInterrupt
        The interrupt itself (the command line's SIGTERM is a subclass).

    Attributes
    ----------
    result : CatalogueResult
        As given.
    interrupt : KeyboardInterrupt
        As given.
    """

    def __init__(self, message: str, result: CatalogueResult, interrupt: KeyboardInterrupt):
        super().__init__(message)
        self.result = result
        self.interrupt = interrupt


@dataclass(frozen=True, repr=False)  # Result's short repr
class CatalogueResult(Result):
    """Outcome of :func:`catalogue`: the ranked rows, and how they render.

    ``to_dict()`` is what ``halfcar catalogue`` prints as JSON, ``str()`` its text (the
    ranking's first :attr:`top` rows, where the paper's layouts rank and the ``halfcar
    check`` line that re-checks the best).

    Attributes
    ----------
    rows : tuple of Row
        Ranked: by J (non-finite last), ties by expression.
    settings : dict
        The JSON-able settings (:func:`settings_of`): what the checkpoint must match.
    failed : dict
        Network -> error message of units that did not finish.
    resumed : int
        Rows taken from the checkpoint.
    seconds : float
        Wall time of this call, s.
    workers : int
        Workers used for the estimate (the pool's size).
    scenario : Scenario
        Where the networks were tuned.
    objective : Objective
        Their objective.
    constraints : tuple of Constraint
        Their constraints.
    total : int
        Networks asked for.
    counts : mapping, optional
        The pruning counts of the :class:`lti.catalogue.Catalogue` searched (step ->
        networks left), None for a plain list of networks.
    request : tuple, optional
        That catalogue's ``(springs, dampers, inerters, max_elements)``.
    top : int, default 20
        Rows of the text (None: every row).
    check_options : tuple of str, optional
        The ``halfcar check`` options of the re-check line of the text (default: those of
        the scenario and the objective that a command line states: road grade and speed,
        the road filter's cut-off, independent inputs, the objective, travel and point).
    vehicle_lines : tuple of str, optional
        The text's lines about the car (default: each load case's car against Table 2's).
    baseline : Suspension, optional
        The design J is relative to (None: S0, Table 3).
    """

    rows: tuple
    settings: dict
    failed: dict = field(default_factory=dict)
    resumed: int = 0
    seconds: float = 0.0
    workers: int = 1
    scenario: Scenario = field(default_factory=Scenario)
    objective: Objective = field(default_factory=Objective)
    constraints: tuple = DEFAULT_CONSTRAINTS
    total: int = 0
    counts: Mapping | None = None
    request: tuple | None = None
    top: int | None = field(default=20, compare=False)
    check_options: tuple | None = field(default=None, compare=False)
    vehicle_lines: tuple | None = field(default=None, compare=False)
    baseline: Suspension | None = None

    @property
    def ranking(self) -> tuple[str, ...]:
        """Networks, best first."""
        return tuple(r.network for r in self.rows)

    def rank(self, network: str | Network) -> int | None:
        """Return the 1-based rank of a network (found up to renaming and reordering).

        Parameters
        ----------
        network : str or Network
            A network expression or a network.

        Returns
        -------
        int or None
            The rank (1 is the best), or None if the network is not in the result.
        """
        row = self.find(network)
        return None if row is None else self.rows.index(row) + 1

    def find(self, network: str | Network) -> Row | None:
        """Return the row of a network, found up to renaming and reordering.

        An exact expression match is preferred; otherwise the first row with the same
        :func:`lti.catalogue.canonical_key` is returned.

        Parameters
        ----------
        network : str or Network
            A network expression or a network.

        Returns
        -------
        Row or None
            The row, or None if the network is not in the result.
        """
        expr = parse_network(network).expression
        for r in self.rows:
            if r.network == expr:
                return r
        key = canonical_key(expr)
        same = [r for r in self.rows if canonical_key(r.network) == key]
        return same[0] if same else None

    def problem(self, network: str | Network) -> DesignProblem:
        """Return the design problem a network is tuned in here.

        Parameters
        ----------
        network : str or Network
            A network expression or a network.

        Returns
        -------
        DesignProblem
            Of :attr:`scenario`, :attr:`objective`, :attr:`constraints` and the settings'
            ``kind_bounds``.
        """
        net = parse_network(network)
        return DesignProblem(net, self.scenario, objective=self.objective,
                             constraints=self.constraints,
                             bounds=_kind_overrides(net, self.settings.get("kind_bounds")),
                             baseline=_S0 if self.baseline is None else self.baseline)

    @property
    def baseline_breaks(self) -> tuple[str, ...]:
        """The constraints the baseline (S0 by default) breaks, as text (``()``: none).

        Every network is held to the same constraints, and so is the baseline
        (:meth:`lti.problem.DesignProblem.baseline_breaks`).
        """
        return self.problem("k | c").baseline_breaks()

    def with_designs(self, choose: Callable[[DesignProblem, np.ndarray], np.ndarray]
                     ) -> CatalogueResult:
        """Return the result with every design moved to ``choose(problem, x)``, ranked again.

        E.g. each design rounded to the digits a report prints: a row's J, values, RMS,
        static values and active constraints become those of its new design in its
        problem (:meth:`problem`); a row without a feasible design stays as it is.

        Parameters
        ----------
        choose : callable
            ``choose(problem, x) -> x_new``, ``x`` the values front then rear (SI).

        Returns
        -------
        CatalogueResult
            Its rows ranked by J (non-finite last), ties by expression.
        """
        rows = []
        for r in self.rows:
            if math.isfinite(r.J):
                p = self.problem(r.network)
                names = p.network.names
                x0 = np.array([r.front[n] for n in names] + [r.rear[n] for n in names])
                x = np.asarray(choose(p, x0), dtype=np.float64)
                r = dataclasses.replace(r, **_fields_at(p, x), active=p.active(x))
            rows.append(r)
        return dataclasses.replace(self, rows=_rank(rows))

    # -- rendering -----------------------------------------------------------------------
    def inputs(self) -> dict:
        """The ``inputs`` echo of :meth:`to_dict`.

        Returns
        -------
        dict
            The car, the road (one case without events) or the whole ``problem`` (a
            profile, several loads or events), the objective, the catalogue's request and
            counts and the swarm's settings (SI).
        """
        s, obj = self.scenario, self.objective
        out: dict = {"command": "catalogue", "version": package_version(),
                     "vehicle": s.vehicle.as_dict()}
        profile = not s.single or bool(s.events)
        if not profile:
            out.update(road=s.conditions[0].road.as_dict(), speed=s.conditions[0].speed)
        out["independent"] = s.independent
        if s.coherence is not None:  # a full car's two tracks
            out["coherence"] = str(s.coherence)
        if profile:
            out["problem"] = self.problem("k | c").describe()
        out.update(weights=obj.mapping(s.point, s.car), travel=obj.travel, point=s.point)
        if self.request is not None:
            out.update(zip(("springs", "dampers", "inerters", "max_elements"), self.request))
        pso = self.settings["pso"]
        out.update(particles=pso["particles"], iterations=pso["iterations"],
                   restarts=self.settings["restarts"], seed=self.settings["seed"])
        if self.counts is not None:
            out["counts"] = dict(self.counts)
        return out

    def to_dict(self) -> dict:
        """``{"inputs", "networks", "rows"}``: what ``halfcar catalogue`` prints as JSON.

        Returns
        -------
        dict
            ``rows`` best first, each with ``network, J, front, rear, rms, restarts,
            confirmed, at_bounds, seed, static_stiffness`` (N/m), ``sag`` (m),
            ``ride_frequency`` (Hz) per axle (None for an infeasible network),
            ``active_constraints`` and ``infeasible`` (None, or why no design met the
            constraints); ``baseline`` (:func:`lti.assessment.baseline_json`) for a
            baseline other than S0 or one that breaks the constraints.
        """
        return {"inputs": self.inputs(), "networks": self.total or len(self.rows),
                "rows": [strut_json(_row_dict(r), self.scenario.car) for r in self.rows],
                **baseline_json(self.problem("k | c"), self.baseline_breaks)}

    def check_command(self, row: Row | None = None) -> str:
        """The ``halfcar check`` line that re-checks a row, with :attr:`check_options`.

        Parameters
        ----------
        row : Row, optional
            One of :attr:`rows` (default: the best).

        Returns
        -------
        str
            The command line, shell-quoted (:func:`check_command`).
        """
        row = self.rows[0] if row is None else row
        opts = scenario_check_options(self.scenario, self.objective) if self.check_options is None \
            else self.check_options
        return check_command(row, opts, self.scenario.car)

    def __str__(self) -> str:
        limits = "" if self.request is None else " ({})".format(" ".join(
            f"--{k} {v}" for k, v in zip(("springs", "dampers", "inerters", "max-elements"),
                                         self.request)))
        lines = [f"catalogue: {self.total or len(self.rows)} networks{limits}, "
                 f"{_where(self.scenario)}, {self.seconds:.1f} s on {self.workers} worker(s)"
                 + (f", {self.resumed} resumed" if self.resumed else "")]
        lines += self.vehicle_lines if self.vehicle_lines is not None else \
            vehicle_lines(self.scenario.loads)
        if self.counts is not None:
            lines.append("pruning: " + ", ".join(f"{k} {v}" for k, v in self.counts.items()))
        lines += baseline_lines(self.problem("k | c"), self.baseline_breaks)
        lines.append(f"{'rank':>4}  {'J':>8}  {'spread':>8}  network")
        shown = self.rows if self.top is None else self.rows[:self.top]
        lines += [f"{i:>4}  {r.J:>8.4f}  {r.spread:>8.1e}  {r.network}"
                  + ("" if r.confirmed else "  (restarts disagree)")
                  for i, r in enumerate(shown, start=1)]
        where = [f"{name} #{rank} (J = {self.rows[rank - 1].J:.4f})" for name in PAPER_LAYOUTS
                 if (rank := self.rank(LAYOUTS[name].network)) is not None]
        if where:
            lines.append("paper's layouts: " + ", ".join(where))
        if self.rows:
            command = self.check_command()
            lines.append(f"re-check the best (J = {self.rows[0].J:.4f}): {command}")
            lines += vehicle_file_note(command.split(), self.scenario)
        return "\n".join(lines)

    def to_markdown(self, title: str = "Catalogue search") -> str:
        """Return the ranking as markdown: the counts, every row, the paper's layouts' ranks.

        What ``halfcar catalogue`` writes to a markdown file on request.

        Parameters
        ----------
        title : str, default "Catalogue search"
            The heading.

        Returns
        -------
        str
            The text, values to 5 significant digits.
        """
        def values(v):
            return ", ".join(f"{k}={x:.5g}" for k, x in v.items())

        lines = [f"# {title}", ""]
        if self.counts is not None:
            lines += ["## Pruning counts", "",
                      *_md_table(["step", "networks left"], self.counts.items()), ""]
        lines += [f"## Ranking ({len(self.rows)} of {len(self.rows)})", "",
                  *_md_table(["rank", "network", "J", "restarts", "spread", "front", "rear"],
                             [[i, _code(r.network), _fixed(r.J), len(r.restarts),
                               f"{r.spread:.1e}" + ("" if r.confirmed else " (unconfirmed)"),
                               values(r.front), values(r.rear)]
                              for i, r in enumerate(self.rows, start=1)]),
                  "", "## The paper's layouts", ""]
        body = []
        for name in PAPER_LAYOUTS:
            net = LAYOUTS[name].network
            row, rank = self.find(net), self.rank(net)
            body.append([name, _code(net.expression), "-" if rank is None else rank,
                         "-" if row is None else _fixed(row.J)])
        return "\n".join([*lines, *_md_table(["layout", "network", "rank", "J"], body), ""]) \
            + "\n"


def _md_table(header, rows) -> list[str]:
    """Markdown table lines from a header and rows of cells."""
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(str(c) for c in row) + " |" for row in rows)]


def _code(expression: str) -> str:
    """A network expression as inline code that survives a markdown table."""
    return "`" + expression.replace("|", "\\|") + "`"


def _fixed(x: float) -> str:
    """A J for a table: 1 decimal from 100 up, 4 down to 1e-3, else scientific."""
    return f"{x:.1f}" if abs(x) >= 100 else f"{x:.4f}" if abs(x) >= 1e-3 else f"{x:.3e}"


def _row_dict(r: Row) -> dict:
    """One row of :meth:`CatalogueResult.to_dict` (the ride frequency in Hz)."""
    st = r.static
    static = {"static_stiffness": st["static_stiffness"], "sag": st["sag"],
              "ride_frequency": {ax: w / (2 * math.pi) for ax, w in st["ride_omega"].items()}
              } if st else dict.fromkeys(("static_stiffness", "sag", "ride_frequency"))
    return {"network": r.network, "J": r.J, "front": r.front, "rear": r.rear, "rms": r.rms,
            "restarts": list(r.restarts), "confirmed": r.confirmed,
            "at_bounds": list(r.at_bounds), "seed": r.seed, **static,
            "active_constraints": list(r.active), "infeasible": r.infeasible or None}


def _where(s: Scenario) -> str:
    """Where the designs are judged, in a few words."""
    c = s.conditions
    text = (f"road {c[0].road.name or c[0].road.gq0} at {c[0].speed:g} m/s" if len(c) == 1
            else f"{len(c)} conditions")
    if len(s.loads) > 1:
        text += f" x {len(s.loads)} loads ({s.aggregate} of J)"
    if s.events:
        text += f", {len(s.events)} road event(s)"
    return text


#: The vehicle file a library-made re-check line names for a car other than the paper's.
VEHICLE_FILE = "VEHICLE.toml"


def vehicle_file_note(options: Sequence[str], scenario: Scenario) -> list[str]:
    """The line that says how to write :data:`VEHICLE_FILE` when ``options`` name it.

    Parameters
    ----------
    options : sequence of str
        The re-check lines' option tokens (:func:`scenario_check_options`).
    scenario : Scenario
        Their scenario, whose vehicle the file holds.

    Returns
    -------
    list of str
        One line, or none when the options do not name the file.
    """
    return ([f"{VEHICLE_FILE} in the re-check lines: this scenario's car "
             f"({scenario.vehicle.kind} car), written by scenario.vehicle.to_toml()"]
            if VEHICLE_FILE in options else [])


def scenario_check_options(s: Scenario, obj: Objective) -> tuple[str, ...]:
    """The ``halfcar check`` options of a single-condition scenario and an objective.

    Parameters
    ----------
    s : Scenario
        The scenario (its road, speed, input model and body point).
    obj : Objective
        The objective (written out when it is not the car's default).

    Returns
    -------
    tuple of str
        Option tokens (numbers at full precision); a car other than the paper's is the
        vehicle file :data:`VEHICLE_FILE`, which :func:`vehicle_file_note` says how to write.
    """
    out: list[str] = []
    if len(s.loads) == 1 and s.vehicle != HalfCar():  # no option spells another car
        out += ["--vehicle", VEHICLE_FILE]
    if s.single and s.conditions[0].road.name:
        c = s.conditions[0]
        out += ["--road", c.road.name, "--speed", repr(c.speed)]
        if c.road.n1 != DEFAULT_N1:
            out += ["--n1", repr(c.road.n1)]
    if s.independent:
        out.append("--independent")
    if s.coherence is not None:  # a full car's tracks
        out += ["--coherence", str(s.coherence).replace("constant ", "")]
    if obj.mapping(s.point, s.car) != as_objective(None, s.car).mapping(car=s.car):
        out += ["--objective", obj.weights if isinstance(obj.weights, str) else
                ",".join(f"{k}={v!r}" for k, v in obj.mapping(s.point, s.car).items())]
    if obj.travel != "off":
        out += ["--travel", obj.travel]
    if s.point is not None:
        out += ["--point", repr(s.point)]
    return tuple(out)


def check_command(row: Row, options: Sequence[str] = (), car: str = "half") -> str:
    """The ``halfcar check`` command line of a row's network and values, shell-quoted.

    The values are written at full precision (N/m, N s/m, kg), followed by the given option
    tokens.

    Parameters
    ----------
    row : Row
        A catalogue row.
    options : sequence of str
        Further tokens of the command line (the road, the speed ...).
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's one strut, its front values alone.

    Returns
    -------
    str
    """
    def values(v):
        return ",".join(f"{k}={x!r}" for k, x in v.items())

    rear = ["--rear", values(row.rear)] if car != "quarter" else []
    argv = ["halfcar", "check", "--layout", row.network, "--front", values(row.front),
            *rear, *options]
    return " ".join(shlex.quote(a) for a in argv)


def _rank(rows: Iterable[Row]) -> tuple:
    return tuple(sorted(rows, key=lambda r: (not math.isfinite(r.J), r.J, r.network)))


def _constraints(constraints: Sequence[Constraint] | None, car: str = "half") -> tuple:
    if constraints is None:
        return default_constraints(car)
    if isinstance(constraints, Constraint | str) or not isinstance(constraints, Iterable):
        raise InputTypeError(f"constraints must be a sequence of Constraint, got "
                             f"{type(constraints).__name__}")
    return tuple(constraints)


def settings_of(scenario: Scenario | None = None, objective: Objective | WeightsSpec | None = None,
                constraints: Sequence[Constraint] | None = None, *,
                options: PSOOptions = PSOOptions(), seed: int = 0, restarts: int = 3,
                max_restarts: int = 6, kind_bounds: Mapping | None = None,
                baseline: Suspension | str = "S0") -> dict:
    """Return a JSON-able description of everything that decides a row (checkpoint header).

    Parameters
    ----------
    scenario : Scenario, optional
        Default ``Scenario()``.
    objective : Objective, weights or str, optional
        Default eq (24).
    constraints : sequence of Constraint, optional
        Default :data:`lti.problem.DEFAULT_CONSTRAINTS`.
    options : PSOOptions
        The swarm settings of every run.
    seed : int
        The base seed.
    restarts, max_restarts : int
        Runs per network, and the most when they disagree.
    kind_bounds : mapping, optional
        Per-kind bound overrides (SI).
    baseline : Suspension or str, default "S0"
        The design J is relative to.

    Returns
    -------
    dict
        ``scenario`` (:meth:`lti.scenario.Scenario.to_dict`), ``objective``
        (:meth:`lti.fitness.Objective.to_dict`), ``constraints`` (as text, those applied
        as bounds first), ``pso``, ``seed``, ``restarts``, ``max_restarts`` and
        ``kind_bounds``; ``baseline`` (:meth:`lti.suspension.Suspension.to_dict`) for a
        baseline other than S0 (a checkpoint of the default S0 is as before).
    """
    scen = Scenario() if scenario is None else scenario
    car = getattr(scen, "car", "half")  # not a Scenario: DesignProblem refuses it
    obj = as_objective(objective, car)
    problem = DesignProblem("k | c", scen, objective=obj,
                            constraints=_constraints(constraints, car), baseline=baseline)
    extra = ({} if problem.baseline_name == "S0" else
             {"baseline": problem.baseline_design.to_dict()})
    return {
        "scenario": scen.to_dict(),
        "objective": obj.to_dict(scen.point),
        "constraints": [str(c) for c in (*problem.as_bounds, *problem.constraints)],
        "pso": dataclasses.asdict(options),
        "seed": int(seed),
        "restarts": int(restarts),
        "max_restarts": int(max_restarts),
        "kind_bounds": {k: list(map(float, v)) for k, v in
                        sorted(dict(kind_bounds or {}).items())},
        **extra,
    }


def estimate(networks: Iterable[str | Network], scenario: Scenario | None = None, *,
             objective: Objective | WeightsSpec | None = None,
             constraints: Sequence[Constraint] | None = None,
             options: PSOOptions = PSOOptions(), restarts: int = 3,
             kind_bounds: Mapping | None = None, workers: int = 1,
             local: bool = True) -> Estimate:
    """Estimate the wall time of :func:`catalogue`, measured on the spot.

    One swarm evaluation is timed for one network of every size (elements per strut and
    number of states, which decide the cost) on this machine now; each network's runs
    make ``options.particles * (options.iterations + 1) * restarts`` design evaluations.
    Extra restarts of unconfirmed runs are not counted.  The wall time divides by the
    workers, as they take the networks longest first (:func:`lti.budget.makespan`); a
    local pool (``local``) shares the cores with the other work running now
    (:func:`lti.budget.busy_cores`, :func:`lti.budget.fair_share`), a cluster does not.

    Parameters
    ----------
    networks : iterable of str or Network
        The networks (preset names or expressions).
    scenario : Scenario, optional
        As :func:`catalogue` takes it (default ``Scenario()``).
    objective : Objective, weights or str, optional
        As :func:`catalogue` takes it (default eq 24).
    constraints : sequence of Constraint, optional
        As :func:`catalogue` takes them (default :data:`lti.problem.DEFAULT_CONSTRAINTS`).
    options : PSOOptions, default ``PSOOptions()``
        The swarm settings of every run.
    restarts : int, default 3
        Runs per network.
    kind_bounds : mapping, optional
        Per-kind bound overrides (SI).
    workers : int, default 1
        Workers the networks share.
    local : bool, default True
        Whether the workers are a local pool (sharing this machine's cores) rather than
        a cluster's.

    Returns
    -------
    lti.budget.Estimate
        The estimated wall time, s, against :data:`lti.budget.MAX_SECONDS`.
    """
    nets = [resolve_layout(n).network for n in networks]
    groups: dict[tuple, list[Network]] = {}
    for n in nets:
        groups.setdefault((len(n.names), n.realize(np.ones((1, len(n.names)))).order),
                          []).append(n)
    calls = options.particles * (options.iterations + 1) * restarts
    units = []
    for members in groups.values():
        net = members[0]
        problem = DesignProblem(net, scenario, objective=objective,
                                constraints=_constraints(constraints),
                                bounds=_kind_overrides(net, kind_bounds))
        per = swarm_seconds_per_design(partial(seconds_per_design, problem), options.particles)
        units += [per * calls] * len(members)
    return Estimate(f"{len(nets)} networks", pool_seconds(units, workers, local), MAX_SECONDS,
                    basis=f"measured one swarm of each of {len(groups)} network sizes on "
                          "this machine now", workers=workers)


def catalogue(networks: Iterable[str | Network], scenario: Scenario | None = None, *,
              objective: Objective | WeightsSpec | None = None,
              constraints: Sequence[Constraint] | None = None,
              options: PSOOptions = PSOOptions(), seed: int = 0, restarts: int = 3,
              max_restarts: int = 6, kind_bounds: Mapping | None = None,
              executor: Executor | None = None, workers: int | None = None,
              checkpoint: str | Path | None = None,
              progress: Callable[[int, int, Row], None] | None = None,
              on_estimate: Callable[[Estimate], object] | None = None,
              stall: float | None = None,
              baseline: Suspension | str = "S0") -> CatalogueResult:
    """Tune every network by PSO and rank them by J.

    Parameters
    ----------
    networks : iterable of str or Network
        E.g. ``lti.catalogue.enumerate_networks()`` (a :class:`lti.catalogue.Catalogue`:
        its request and pruning counts are echoed by the result); each structure once (a
        repeat, up to order and names, is an error).
    scenario : Scenario, optional
        Where and how the car is used (default ``Scenario()``: road A at 10 m/s, Table 2
        car).
    objective : Objective, weights or str, optional
        Default eq (24) (:class:`lti.fitness.Objective`).
    constraints : sequence of Constraint, optional
        Default :data:`lti.problem.DEFAULT_CONSTRAINTS` (static stiffness 10-100 kN/m per
        strut); ``()`` for none.
    options : PSOOptions
        Of every PSO run.
    seed : int
        Base seed (:func:`network_seed`).
    restarts, max_restarts : int
        Runs per network, and the most when they disagree (see the module notes).
    kind_bounds : mapping, optional
        ``{"spring" | "damper" | "inerter": (lo, hi)}`` overriding
        :data:`lti.problem.KIND_BOUNDS` for every network.
    executor : concurrent.futures.Executor, optional
        Where the units run (not shut down here).  Default: with ``workers == 1``
        in-process, else a local process pool (:func:`lti.executor.local_executor`) of
        ``workers`` (default every core), shut down at the end.
    workers : int, optional
        Pool size; with an ``executor``, only used for the time estimate.
    checkpoint : path, optional
        JSON-lines file of finished rows (created, or resumed if it matches).
    progress : callable, optional
        ``progress(done, total, row)`` after each finished row (in the caller's process).
    on_estimate : callable, optional
        Called with the :func:`estimate` of the networks still to do, before any work
        starts (it may raise to refuse the run, as the command line's
        ``lti.app.policy.refuser`` does).
    stall : float, optional
        Watchdog: give up on the units still out once none has finished for this long, s
        (default :func:`lti.executor.stall_limit` of the estimated mean time of one unit;
        ``math.inf``: wait for ever).  Not used with ``workers == 1`` in-process.
    baseline : Suspension or str, default "S0"
        The design every network's J is relative to (any network; a preset name gives
        its Table 3 values), held to the same constraints
        (:attr:`CatalogueResult.baseline_breaks`; :class:`lti.problem.DesignProblem`).

    Returns
    -------
    CatalogueResult

    Raises
    ------
    lti.errors.InputError, lti.errors.InputTypeError
        Bad arguments or a checkpoint of other settings.
    CatalogueIncomplete
        Some units failed or stalled, or the checkpoint could not be written; the finished
        rows are kept on it (and in the checkpoint, but for its ``unsaved`` ones).
    CatalogueInterrupted
        A ``KeyboardInterrupt`` during the run; the finished rows are kept on it.

    Examples
    --------
    >>> from lti.search import catalogue
    >>> from lti.swarm import PSOOptions
    >>> res = catalogue(["k | c", "k | (b - c)"], options=PSOOptions(particles=6, iterations=3),
    ...                 workers=1)
    >>> res.ranking
    ('k | c', 'k | (b - c)')
    """
    t0 = time.perf_counter()
    networks = list(networks) if not isinstance(networks, Catalogue) else networks
    nets = [resolve_layout(n).network for n in networks]
    scenario = Scenario() if scenario is None else scenario
    nets, counts = _tyres_allow(nets, scenario, networks)
    exprs = [n.expression for n in nets]
    keys = [canonical_key(n) for n in nets]
    if len(set(keys)) != len(keys):
        dup = next(e for e, k in zip(exprs, keys) if keys.count(k) > 1)
        raise InputError(f"network {dup!r} is listed twice (up to order and names)")
    restarts = positive_int("restarts", restarts)
    max_restarts = positive_int("max_restarts", max_restarts)
    if max_restarts < restarts:
        raise InputError(f"max_restarts must be >= restarts ({restarts}), got {max_restarts}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise InputTypeError(f"seed must be a non-negative integer, got {seed!r}")
    if seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    car = getattr(scenario, "car", "half")  # not a Scenario: refused below
    objective = as_objective(objective, car)
    constraints = _constraints(constraints, car)
    for n in nets:
        _kind_overrides(n, kind_bounds)  # validates the keys
    # validates the problem here, not on every worker
    given = as_suspension(baseline)
    settings = settings_of(scenario, objective, constraints, options=options, seed=seed,
                           restarts=restarts, max_restarts=max_restarts,
                           kind_bounds=kind_bounds, baseline=given)
    base = None if given == _S0 else given  # the default travels as None
    stall = None if stall is None else _positive_seconds("stall", stall)
    pool = pool_size(executor, workers)
    saved, rows = (None, []) if checkpoint is None else read_checkpoint(checkpoint)
    if saved is not None and saved != json.loads(json.dumps(settings)):
        raise InputError(f"checkpoint {str(checkpoint)!r} was written for other settings "
                         f"({ckpt.difference(saved, settings)}): use another file "
                         "or the same settings")
    done = {r.network: r for r in rows if r.network in set(exprs)}
    todo = [e for e in exprs if e not in done]
    est = estimate(todo, scenario, objective=objective, constraints=constraints,
                   options=options, restarts=restarts, kind_bounds=kind_bounds, workers=pool,
                   local=executor is None or isinstance(executor, LocalPool))
    if on_estimate is not None:
        on_estimate(est)
    tasks = [Task(e, scenario, objective, constraints, options, network_seed(e, seed),
                  restarts, max_restarts, kind_bounds, base) for e in todo]
    if stall is None:
        stall = stall_limit(est.value * est.workers / max(1, len(todo)))
    run = _Run(done, len(exprs), progress)
    own = executor is None and pool > 1
    ck = None if checkpoint is None else ckpt.Appender(checkpoint, _CHECKPOINT_KIND,
                                                       _CHECKPOINT_VERSION, settings,
                                                       Row.from_json)
    cat = networks if isinstance(networks, Catalogue) else None

    def result(failed: dict) -> CatalogueResult:
        return CatalogueResult(
            rows=_rank(done[e] for e in exprs if e in done), settings=settings,
            failed=dict(failed), resumed=len(exprs) - len(todo),
            seconds=time.perf_counter() - t0, workers=pool, scenario=scenario,
            objective=objective, constraints=constraints, total=len(exprs),
            counts=counts,
            request=tuple(cat.request) if cat is not None else None, baseline=base)

    ex = local_executor(pool) if own else executor
    finished = False
    try:
        run.collect(run_units(tune, tasks, ex, None if math.isinf(stall) else stall), tasks,
                    ck)
        finished = run.error is None
    except KeyboardInterrupt as e:
        partial_result = result({})
        raise CatalogueInterrupted(_interrupted_message(partial_result, len(exprs),
                                                        checkpoint), partial_result, e) \
            from None
    finally:
        if ck is not None:
            ck.close()
        if own and ex is not None:
            stop(ex, now=not finished)
    res = result(run.failed)
    if run.error is not None:
        raise CatalogueIncomplete(_unsaved_message(run, res, len(exprs)), res, run.unsaved,
                                  run.error)
    if run.failed:
        raise CatalogueIncomplete(_failed_message(res, len(exprs), checkpoint), res)
    return res


def _tyres_allow(nets: list, scenario, networks) -> tuple[list, dict | None]:
    """The networks a car's damped tyres allow, and the pruning counts with that step.

    A tyre damper under a strut whose inerter acts directly across it would feed the
    road's white velocity into the body (unbounded RMS:
    :func:`lti.vehicle.tire_damping_refusal`): such a network is left out (step
    ``tire_damping``), not tuned to an error."""
    counts = dict(networks.counts) if isinstance(networks, Catalogue) else None
    cars = [ld.vehicle for ld in getattr(scenario, "loads", ())]

    def across(net) -> bool:  # an inerter directly across a strut on a damped tyre
        ones = np.ones((1, len(net.names)))
        for car in cars:
            for ax, ct in zip(car.axles, car.tire_dampings):
                wheel, values = car.installed(ax, net, ones) if ct > 0 else (None, None)
                if wheel is not None and np.any(wheel.realize(values).beta != 0):
                    return True
        return False

    kept = [n for n in nets if not across(n)]
    if len(kept) < len(nets):  # said in the counts, never dropped silently
        counts = {**(counts or {"given": len(nets)}), "tire_damping": len(kept)}
    return kept, counts


class _Run:
    """Collects the finished rows of a catalogue, appending each to the checkpoint."""

    def __init__(self, done: dict, total: int, progress):
        self.done, self.total, self.progress = done, total, progress
        self.failed: dict[str, str] = {}
        self.error: OSError | None = None
        self.unsaved = 0

    def collect(self, units, tasks, ck) -> None:
        for i, row, error in units:
            if error is not None:
                self.failed[tasks[i].network] = _why(error)
                continue
            self.done[row.network] = row
            if ck is not None:
                try:
                    ck.write(row.to_json())
                except OSError as e:  # a full disk, a size limit: stop, keep the rows
                    self.error, self.unsaved = e, 1
                    return
            if self.progress is not None:
                self.progress(len(self.done), self.total, row)


def _why(error: BaseException) -> str:
    """One phrase of why a unit did not finish."""
    if isinstance(error, CancelledError):
        return "cancelled (the executor was shut down, or the cluster lost its scheduler)"
    text = str(error)
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def _positive_seconds(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise InputTypeError(f"{name} must be a positive number of seconds, got {value!r}")
    if not value > 0:
        raise InputError(f"{name} must be a positive number of seconds, got {value!r}")
    return float(value)


def _failed_message(result: CatalogueResult, total: int, checkpoint) -> str:
    names = list(result.failed)
    shown = ", ".join(repr(n) for n in names[:3]) + (", ..." if len(names) > 3 else "")
    why = next(iter(result.failed.values()))
    where = f"; they are in {str(checkpoint)!r}: run again with it to resume" \
        if checkpoint is not None else ""
    return (f"{len(names)} of {total} networks did not finish ({shown}: {why}); "
            f"{len(result.rows)} finished{where}")


def _unsaved_message(run: _Run, result: CatalogueResult, total: int) -> str:
    e = run.error
    assert e is not None  # called only after a failed checkpoint write
    return (f"checkpoint {str(e.filename)!r} could not be written ({e.strerror}): stopped "
            f"with {len(result.rows)} of {total} networks finished, "
            f"{len(result.rows) - run.unsaved} of them in the file")


def _interrupted_message(result: CatalogueResult, total: int, checkpoint) -> str:
    where = f"; they are in {str(checkpoint)!r}: run again with it to resume" \
        if checkpoint is not None and result.rows else ""
    return f"interrupted with {len(result.rows)} of {total} networks finished{where}"


def read_checkpoint(path: str | Path) -> tuple[dict | None, list[Row]]:
    """Read a catalogue checkpoint file.

    See :mod:`lti.checkpoint` for the file format and how torn lines are handled.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.

    Returns
    -------
    settings : dict or None
        The settings it was written for (:func:`settings_of`), None if the file does not
        exist.
    rows : list of Row
        Its rows, in file order; ``[]`` if the file does not exist.

    Raises
    ------
    lti.errors.InputError
        For a file that is not such a checkpoint (also one of an older version) or has a
        malformed line before the last.
    """
    return ckpt.read(path, _CHECKPOINT_KIND, _CHECKPOINT_VERSION, Row.from_json)


def check_checkpoint(path: str | Path) -> dict | None:
    """The settings of a catalogue checkpoint, from its first line alone.

    A file that is not such a checkpoint is refused in milliseconds, whatever its size
    (:func:`lti.checkpoint.header`), e.g. before a command starts any work.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.

    Returns
    -------
    dict or None
        The settings it was written for; None if the file does not exist or is empty.

    Raises
    ------
    lti.errors.InputError
        For a file that is not a catalogue checkpoint (as :func:`read_checkpoint`).
    """
    return ckpt.header(path, _CHECKPOINT_KIND, _CHECKPOINT_VERSION)


def write_checkpoint(path: str | Path, result: CatalogueResult, replace: bool = True) -> None:
    """Write a result's rows as a checkpoint file, atomically, for :func:`catalogue` to resume.

    E.g. the rows kept by :class:`CatalogueIncomplete`.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    result : CatalogueResult
        The rows and their settings.
    replace : bool, default True
        Whether an existing file may be replaced.

    Raises
    ------
    FileExistsError
        If the file exists and ``replace`` is False.
    OSError
        If the file cannot be written.
    """
    ckpt.write(path, _CHECKPOINT_KIND, _CHECKPOINT_VERSION, result.settings,
               [r.to_json() for r in result.rows], replace)
