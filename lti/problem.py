"""The design problem: one object that every search tunes (PSO, catalogue, Pareto, fluid).

A :class:`DesignProblem` holds the network, where and how the car is used (operating
conditions: road and speed; load cases: the vehicle), the objective, the bounds, the
constraints, the baseline of every case and the batched evaluation, in the manner of
pymoo's ``Problem`` (``n_var``, ``xl``, ``xu``, a batched ``evaluate``).  The variables
are the element values, front then rear, in the order of ``network.names`` (SI: N/m,
N s/m, kg).

Objective
---------
On each case (condition x load) J is eq (24) or any weighted objective, normalised by
the baseline's RMS on that same case (:mod:`lti.fitness`), so the baseline scores 1
everywhere.  The baseline is the paper's S0 (Table 3) unless another design is given
(``baseline=``: e.g. the car's production design, of any network).  The cases are
aggregated by their shares (``aggregate="mean"``, shares normalised to sum 1) or by the
worst case (``"max"``).  With one condition and one load this is exactly today's eq (24).

Constraints and how they are handled
------------------------------------
A :class:`Constraint` bounds any registered output (:mod:`lti.outputs`) from above or
below, by a value in SI units or by ``"S0"`` (the baseline's own value on the same case:
S0's by default; ``"baseline"`` is accepted for the same), and holds in every case.  Its
violation is relative: ``max(0, v/limit - 1)`` for ``<=``, ``max(0, 1 - v/limit)`` for
``>=``, the worst over the cases; the total violation is the sum over the constraints.
The search compares designs by Deb's feasibility rules (Deb 2000, "An efficient
constraint handling method for genetic algorithms"): a feasible
design beats an infeasible one, two feasible ones compare by J, two infeasible ones by
their total violation; an infeasible design is never returned as an optimum
(:class:`Infeasible`).  The baseline is held to the same constraints: it is not refused
for breaking them, and :meth:`DesignProblem.baseline_breaks` names those it breaks.

A static-stiffness constraint on a strut whose static stiffness *is* one spring
(:meth:`lti.network.Network.static_path`, e.g. ``k1`` of ``k1 | (b - (k2 | c))``) is
exact as a bound on that spring, and is applied so: the search box then is the paper's
(main spring 10-100 kN/m), and the paper's layouts S0-S3b tune exactly as before.

Default bounds and constraints (the paper's ranges)
---------------------------------------------------
Every spring 1-100 kN/m, damper 500-5000 N s/m, inerter 50-800 kg
(:data:`KIND_BOUNDS`); the static stiffness of each strut 10-100 kN/m
(:data:`DEFAULT_CONSTRAINTS`), the paper's main-spring range applied to what the strut
carries, not to an element's name.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import positive_finite
from .comfort import append_weighted
from .errors import InputError, InputTypeError
from .fitness import Objective, WeightsSpec, as_objective, fitness_terms
from .modes import body_modes_batch
from .network import Network, parse_network
from .norm import condition_variances, design_arrays, diagnose
from .presets import resolve_layout
from .scenario import Condition, EventCase, LoadCase, Scenario
from .static import AXLES, static_response
from .suspension import Suspension
from .tracks import parity_of, track_variances, track_width

__all__ = ["Constraint", "DesignProblem", "Evaluation", "Infeasible", "KIND_BOUNDS",
           "STATIC_STIFFNESS", "DEFAULT_CONSTRAINTS", "default_bounds", "axle_bounds",
           "QUARTER_CONSTRAINTS", "default_constraints", "axle_constraints",
           "static_stiffness_constraints", "ACTIVE_TOL", "kind_of", "static_summary",
           "StationaryModel", "Exact", "EXACT", "exact_rms", "evaluate_designs"]

#: General bounds of every element by kind (SI), the paper's ranges.
KIND_BOUNDS = {"spring": (1e3, 100e3), "damper": (500.0, 5000.0), "inerter": (50.0, 800.0)}
#: Default bounds of an anti-roll network's elements on an axle's twist: springs 1-100 kN
#: m/rad (a passenger car's bars are 10-60), dampers 10-5000 N m s/rad, rotary inerters
#: 0.1-50 kg m^2.
ANTI_ROLL_BOUNDS = {"spring": (1e3, 100e3), "damper": (10.0, 5000.0), "inerter": (0.1, 50.0)}
_KIND_OF = {"k": "spring", "c": "damper", "b": "inerter"}
#: The paper's main-spring range, applied to each strut's static stiffness, N/m.
STATIC_STIFFNESS = (10e3, 100e3)
#: Relative margin within which a constraint counts as active at an optimum.
ACTIVE_TOL = 1e-3

def kind_of(name: str) -> str:
    """Return the kind of an element from its name: ``"spring"``, ``"damper"`` or ``"inerter"``.

    Parameters
    ----------
    name : str
        An element name of a network: ``k...`` (spring), ``c...`` (damper) or ``b...``
        (inerter).

    Returns
    -------
    str
        The element's kind, a key of :data:`KIND_BOUNDS`.

    Examples
    --------
    >>> from lti.problem import kind_of
    >>> kind_of("k2"), kind_of("b")
    ('spring', 'inerter')
    """
    return _KIND_OF[name[0]]


class Infeasible(InputError):
    """No design of the search met the constraints.

    The message names the constraint and the closest value reached (or the bounds that do
    not overlap).
    """


OPS = ("<=", ">=")


@dataclass(frozen=True)
class Constraint:
    """``output <= value`` or ``output >= value`` in every case.

    Parameters
    ----------
    output : str
        A registered output (:mod:`lti.outputs`), e.g. ``"sag_front"`` or
        ``"tire_load_front"``.
    op : {"<=", ">="}
        Upper (``"<="``) or lower (``">="``) bound.
    value : float, "S0" or "baseline"
        The limit in the output's SI unit (positive and finite), or ``"S0"`` (any case;
        ``"baseline"`` is the same): the problem's baseline's own value on the same case.
        The baseline is S0 (Table 3) unless the problem is given another
        (:class:`DesignProblem`'s ``baseline``); the value is kept as ``"S0"`` either way.

    Raises
    ------
    TypeError
        If ``output`` is not a string or ``value`` is neither a number nor a string.
    ValueError
        For another ``op``, a string other than ``"S0"`` or ``"baseline"``, or a limit that
        is not positive and finite.  Whether ``output`` is registered is checked by
        :class:`DesignProblem`.

    Examples
    --------
    >>> from lti.problem import Constraint
    >>> str(Constraint("travel_max", "<=", 0.01)), str(Constraint("sag_front", "<=", "s0"))
    ('travel_max <= 0.01 m', 'sag_front <= S0')
    """

    output: str
    op: str
    value: float | str

    def __post_init__(self) -> None:
        if not isinstance(self.output, str):
            raise InputTypeError(f"constraint output must be a name, got {self.output!r}")
        if self.op not in OPS:
            raise InputError(f"constraint op must be '<=' or '>=', got {self.op!r}")
        v = self.value
        if isinstance(v, str):
            if v.strip().upper() not in ("S0", "BASELINE"):
                raise InputError(f"constraint value must be a number or 'S0' (the baseline's "
                                 f"own value; 'baseline' is the same), got {v!r}")
            object.__setattr__(self, "value", "S0")
        else:
            object.__setattr__(self, "value", positive_finite(f"limit of {self.output}", v))

    def __str__(self) -> str:
        limit = "S0" if isinstance(self.value, str) else _quantity(self.value, self.output, ".6g")
        return f"{self.output} {self.op} {limit}"


def _quantity(value: float, output: str, spec: str) -> str:
    """``value`` formatted with the output's unit (none for a ratio)."""
    unit = outputs.unit(output)
    return f"{value:{spec}}" + ("" if unit == "-" else f" {unit}")


def static_stiffness_constraints(lo: float = STATIC_STIFFNESS[0], hi: float = STATIC_STIFFNESS[1],
                                 axles: Sequence[str] = ("front", "rear")) -> tuple:
    """Return the constraints ``lo <= static stiffness <= hi`` on the given axles.

    Parameters
    ----------
    lo, hi : float, default ``STATIC_STIFFNESS``
        The limits on each strut's static stiffness, N/m, positive and finite with
        ``lo <= hi`` (default 10-100 kN/m, the paper's main-spring range).
    axles : sequence of str, default ("front", "rear")
        The axles constrained; ``""`` names a quarter car's one strut
        (``static_stiffness``).

    Returns
    -------
    tuple of Constraint
        A ``>=`` and a ``<=`` constraint per axle, in axle order.

    Raises
    ------
    TypeError
        If a limit is not a number.
    ValueError
        If a limit is not positive and finite, or ``lo > hi``.
    """
    lo, hi = positive_finite("static stiffness lower limit", lo), positive_finite(
        "static stiffness upper limit", hi)
    if lo > hi:
        raise InputError(f"static stiffness limits must satisfy lo <= hi, got {lo:g} and "
                         f"{hi:g} N/m")
    names = [f"static_stiffness_{ax}" if ax else "static_stiffness" for ax in axles]
    return tuple(c for n in names for c in (Constraint(n, ">=", lo), Constraint(n, "<=", hi)))


def axle_constraints(quantity: str, limit: float | str | Mapping,
                     car: str = "half") -> tuple[Constraint, ...]:
    """Constraints on a quantity of each axle: at most ``limit``, or within a range per axle.

    Parameters
    ----------
    quantity : str
        The per-axle quantity, e.g. ``"sag"`` (``sag_front``, ``sag_rear``; a quarter car's
        ``sag``: :func:`lti.outputs.per_axle`).
    limit : float, "S0" or mapping
        An upper limit (SI units, or ``"S0"``), or ``{axle: (lo, hi)}`` over the axles
        ``front``, ``rear`` (a quarter car reads ``front``, its one strut's).
    car : {"half", "quarter"}, default "half"
        The vehicle model.

    Returns
    -------
    tuple of Constraint
        Per axle ``<= limit``, or ``>= lo`` and ``<= hi``, in axle order.

    Examples
    --------
    >>> [str(c) for c in axle_constraints("sag", 0.15, "quarter")]
    ['sag <= 0.15 m']
    """
    names = outputs.per_axle(quantity, car)
    axles: tuple[str, ...] = ("front", "rear")
    if car == "full":  # per corner, but a static quantity per axle (left equals right)
        if names[0] not in outputs.REGISTRY:
            names = outputs.per_axle(quantity, "half")
        else:
            axles = tuple(axles[outputs.FULL_AXLE[n.rsplit("_", 1)[1]]] for n in names)
    if not isinstance(limit, Mapping):
        return tuple(Constraint(n, "<=", limit) for n in names)
    return tuple(Constraint(n, op, v) for n, ax in zip(names, axles)
                 for op, v in zip((">=", "<="), limit[ax]))


#: The paper's main-spring range on each strut's static stiffness.
DEFAULT_CONSTRAINTS = static_stiffness_constraints()
#: The same range on a quarter car's one strut (``static_stiffness``).
QUARTER_CONSTRAINTS = static_stiffness_constraints(axles=("",))


def default_constraints(car: str = "half") -> tuple:
    """The default constraints of a vehicle model: the main-spring range on each strut.

    Parameters
    ----------
    car : {"half", "quarter"}, default "half"
        The vehicle model (its ``kind``).

    Returns
    -------
    tuple of Constraint
        :data:`DEFAULT_CONSTRAINTS`, or :data:`QUARTER_CONSTRAINTS` on a quarter car.
    """
    return QUARTER_CONSTRAINTS if car == "quarter" else DEFAULT_CONSTRAINTS


# ---------------------------------------------------------------------------------------
# bounds


def _pair(name, value) -> tuple[float, float]:
    try:
        a, b = (float(x) for x in value)
    except (TypeError, ValueError):
        raise InputError(f"bounds of {name!r} must be a (lo, hi) pair of numbers, got "
                         f"{value!r}") from None
    if not (0 < a <= b < np.inf):
        raise InputError(f"bounds of {name!r} must satisfy 0 < lo <= hi < inf (lo == hi "
                         f"fixes the value), got {value!r}")
    return a, b


def default_bounds(network: Network | str,
                   overrides: Mapping[str, tuple] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Return the bounds of a network's elements, in the order of its names.

    Each element gets :data:`KIND_BOUNDS` of its kind (springs 1-100 kN/m, dampers
    500-5000 N s/m, inerters 50-800 kg) unless ``overrides`` gives its own.

    Parameters
    ----------
    network : Network or str
        The network, or its expression.
    overrides : mapping of str to (float, float), optional
        Element name -> ``(lo, hi)`` in SI units (N/m, N s/m, kg), ``0 < lo <= hi < inf``;
        ``lo == hi`` fixes the value.

    Returns
    -------
    lo, hi : ndarray, shape (len(network.names),)
        The lower and upper bounds, SI.

    Raises
    ------
    ValueError
        If an override names no element of the network or is not a valid ``(lo, hi)``
        pair.

    Examples
    --------
    >>> from lti.problem import default_bounds
    >>> lo, hi = default_bounds("k | (b - c)", {"b": (100.0, 400.0)})
    >>> lo.tolist(), hi.tolist()
    ([1000.0, 100.0, 500.0], [100000.0, 400.0, 5000.0])
    """
    net = parse_network(network)
    overrides = dict(overrides or {})
    unknown = [n for n in overrides if n not in net.names]
    if unknown:
        raise InputError(f"bounds given for {unknown[0]!r} but network {net.expression!r} has "
                         f"no element of that name")
    pairs = [_pair(n, overrides[n]) if n in overrides else KIND_BOUNDS[_KIND_OF[n[0]]]
             for n in net.names]
    return np.array([a for a, _ in pairs]), np.array([b for _, b in pairs])


def axle_bounds(net: Network,
                bounds: Mapping[str, tuple] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Return the bounds of the front then rear values, with per-element overrides.

    Parameters
    ----------
    net : Network
        The network of both struts.
    bounds : mapping of str to (float, float), optional
        ``name`` (both axles), ``"front.name"`` or ``"rear.name"`` -> ``(lo, hi)`` in SI
        units (N/m, N s/m, kg); an axle's key overrides the plain name on that axle.  The
        rest keep :func:`default_bounds`.

    Returns
    -------
    lo, hi : ndarray, shape (2p,)
        The lower and upper bounds, front values then rear values (``p`` elements each).

    Raises
    ------
    ValueError
        For a prefix other than ``front.`` / ``rear.``, an unknown element or a bad pair.
    """
    both = {k: v for k, v in (bounds or {}).items() if "." not in k}
    per = {"front": dict(both), "rear": dict(both)}
    for k, v in (bounds or {}).items():
        if "." in k:
            axle, _, name = k.partition(".")
            if axle not in per:
                raise InputError(f"bounds key {k!r}: prefix must be 'front.' or 'rear.' (a "
                                 "full car's tuned anti-roll network: 'anti_roll.', "
                                 "'anti_roll_front.' or 'anti_roll_rear.')")
            per[axle][name] = v
    flo, fhi = default_bounds(net, per["front"])
    rlo, rhi = default_bounds(net, per["rear"])
    return np.concatenate([flo, rlo]), np.concatenate([fhi, rhi])


# ---------------------------------------------------------------------------------------
# the problem


@dataclass(frozen=True)
class Evaluation:
    """The batched evaluation of designs, and the readers of its values.

    Attributes
    ----------
    J : ndarray (N,)
        The aggregated objective (weighted term plus travel penalty); ``inf`` for a
        design without a stationary response in any case.
    cases : ndarray (N, n_cases)
        J of each case, normalised by the baseline (S0 by default) on that case.
    terms : ndarray (N, 2)
        Aggregated (weighted term, travel penalty).
    values : ndarray (N, n_cases, n_outputs)
        SI values of ``problem.outputs`` on every case.
    static : ndarray (N, n_loads, n_static)
        Values of ``problem.static_outputs`` (static and modal) on every load case.
    violation : ndarray (N,)
        Total relative constraint violation (0 feasible, ``inf`` for an unstable design).
    G : ndarray (N, n_constraints)
        Each constraint's worst relative violation over the cases.
    worst : ndarray (N, n_constraints)
        Each constraint's worst value over the cases (SI).
    problem : DesignProblem
        The problem evaluated (its outputs name the columns).
    """

    J: np.ndarray
    cases: np.ndarray
    terms: np.ndarray
    values: np.ndarray
    static: np.ndarray
    violation: np.ndarray
    G: np.ndarray
    worst: np.ndarray
    problem: DesignProblem = field(repr=False, compare=False)

    def values_of(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Return the values of one output, and the baseline's, on every case.

        Parameters
        ----------
        name : str
            A column of the problem's ``outputs`` or ``static_outputs``.

        Returns
        -------
        values : ndarray, shape (N, n_cases), or (N, n_loads) for a static output
            The designs' values, SI.
        baseline : ndarray, shape (n_cases,) or (n_loads,)
            The baseline's values (S0's by default), SI.

        Raises
        ------
        ValueError
            If ``name`` is not one of the problem's outputs.
        """
        p = self.problem
        if name in p.static_outputs:
            i = p.static_outputs.index(name)
            return self.static[:, :, i], p.static_baseline[:, i]
        if name not in p.outputs:
            raise InputError(f"{name!r} is not an output of this problem; outputs: "
                             f"{', '.join((*p.outputs, *p.static_outputs))}")
        i = p.outputs.index(name)
        return self.values[:, :, i], p.baseline[:, i]

    def objective_values(self) -> np.ndarray:
        """Return the problem's ``objectives`` of the designs, normalised by the baseline.

        The baseline (S0 by default) scores 1.  Each objective is divided by the baseline's
        value on its case and aggregated as J is (by the
        shares, or the worst case).

        Returns
        -------
        ndarray, shape (N, len(objectives))
            Dimensionless; ``inf`` for a design whose J is not finite.
        """
        p = self.problem
        cols = []
        for name in p.objectives:
            v, base = self.values_of(name)
            v = v / base
            if name in p.static_outputs:
                v = np.repeat(v, len(p.conditions), axis=1)
            cols.append(v @ p.shares if p.aggregate == "mean" else v.max(axis=1))
        out = np.column_stack(cols) if cols else np.zeros((self.J.size, 0))
        out[~np.isfinite(self.J)] = np.inf
        return out

    def infeasibility(self, i: int = 0) -> str:
        """Return one line naming the most violated constraint of design ``i`` and its value.

        Parameters
        ----------
        i : int, default 0
            Index of the design.

        Returns
        -------
        str
            The message (for :class:`Infeasible`).
        """
        if not np.isfinite(self.violation[i]):
            return "no design with a stationary response was found inside the bounds"
        j = int(np.argmax(self.G[i]))
        c = self.problem.constraints[j]
        return (f"no design meets {c}: the closest reached "
                f"{_quantity(self.worst[i, j], c.output, '.4g')}")


class StationaryModel(Protocol):
    """How a problem computes the stationary RMS of designs (a model strategy).

    :data:`EXACT` (Lyapunov, ideal elements) by default; the fluid inerter's statistical
    linearisation is :class:`nonlinear.fluid_tuning.LinearisedFluid`.  A model is any
    object with a ``name`` and an ``rms`` method of this signature.

    Parameters
    ----------
    *args, **kwargs : object
        None taken: a protocol is not instantiated (``typing.Protocol``'s constructor
        refuses); :class:`Exact` and ``LinearisedFluid`` implement it.
    """

    @property
    def name(self) -> str:
        """The model's name in reports (``"exact"``, ``"linearised"``)."""
        ...

    def rms(self, problem: DesignProblem, designs: Suspension) -> np.ndarray:
        """RMS of the designs on every case of the problem, SI units.

        Parameters
        ----------
        problem : DesignProblem
            The scenario (its cases) and the outputs (:attr:`DesignProblem.rms_outputs`).
        designs : Suspension
            The designs (a batch or one).

        Returns
        -------
        ndarray, shape (N, n_cases, len(problem.rms_outputs))
            SI units (m/s^2, rad/s^2, m, N ...); ``inf`` rows for designs without a
            stationary response.
        """
        ...


@dataclass(frozen=True)
class Exact:
    """The exact model of ideal springs, dampers and inerters: RMS by Lyapunov equations.

    The equations are :func:`lti.norm.condition_variances`'s, one batched solve per state
    size.

    Parameters
    ----------
    name : str, default "exact"
        The model's name in results and messages.
    """

    name: str = "exact"

    def rms(self, problem: DesignProblem, designs: Suspension) -> np.ndarray:
        """Exact RMS of designs on every case (:func:`exact_rms`).

        One batched solve over loads x designs x conditions.

        Parameters
        ----------
        problem : DesignProblem
            The scenario (its cases) and the outputs (:attr:`DesignProblem.rms_outputs`).
        designs : Suspension
            The designs (a batch or one).

        Returns
        -------
        ndarray, shape (N, n_cases, len(problem.rms_outputs))
            SI units (m/s^2, rad/s^2, m, N ...); ``inf`` for a design without a stationary
            response.
        """
        return exact_rms(problem, designs)


#: The default model strategy: exact RMS of ideal elements.
EXACT = Exact()


def exact_rms(problem: DesignProblem, designs: Suspension) -> np.ndarray:
    """Exact RMS ``(N, n_cases, len(problem.rms_outputs))`` of designs on every case.

    Parameters
    ----------
    problem : DesignProblem
        The scenario and the outputs.
    designs : Suspension
        The designs (a batch or one).

    Returns
    -------
    ndarray
        SI; ``inf`` for a design without a stationary response.
    """
    fnet, fp, rnet, rp = (designs.front_network, designs.front_values, designs.rear_network,
                          designs.rear_values)
    N, R = fp.shape[0], len(problem.conditions)
    cols, point, seat = problem.rms_outputs, problem.point, problem.scenario.seat
    car = problem.scenario.car
    weighted = outputs.needs_weighting(cols, point, seat=seat, car=car)
    solved = outputs.solved_columns(point, weighted, seat=seat, car=car)
    roads = [c.road for c in problem.conditions]
    speeds = [c.speed for c in problem.conditions]
    # every load's models stacked: one batched solve over loads x designs x conditions
    models, delays, ctx = [], [], []
    for ld in problem.loads:
        v = ld.vehicle
        groups = design_arrays(v, fnet, fp, rnet, rp, anti_roll=designs.anti_roll)
        if weighted:
            groups = [(idx, *append_weighted(A, E, C, D, v, point))
                      for idx, A, E, C, D in groups]
        if v.seat is not None and not seat:  # a seat on some loads only: its rows unused
            own = outputs.solved_columns(point, weighted, seat=True, car=car)
            rows = [own.index(n) for n in solved]
            groups = [(idx, A, E, C[:, rows], D[:, rows]) for idx, A, E, C, D in groups]
        models.append(groups)
        delays.append([v.input_delay(c.road, c.speed) for c in problem.conditions])
        ctx.append(outputs.Context(v, point))
    var = np.zeros((len(problem.loads), N, R, len(solved)))
    if car == "full":  # two tracks: each load's own width, both parts (lti.tracks)
        for i, groups in enumerate(models):
            width = track_width(problem.loads[i].vehicle)
            for idx, A, E, C, D in groups:
                var[i, idx] = track_variances(
                    A, E, C, D, roads, speeds, delays[i], problem.scenario.coherence, width,
                    independent=problem.independent,
                    parity=parity_of(solved, problem.loads[i].vehicle))
    else:
        _one_track_variances(var, models, delays, roads, speeds, problem.independent)
    out = np.zeros((N, len(problem.loads) * R, len(cols)))
    for i in range(len(problem.loads)):
        r = outputs.derive(np.sqrt(var[i]).reshape(N * R, -1), solved, cols, ctx[i])
        out[:, i * R:(i + 1) * R] = r.reshape(N, R, -1)
    return out


def _one_track_variances(var: np.ndarray, models: list, delays: list, roads: list,
                         speeds: list, independent: bool) -> None:
    """Fill ``var`` (loads, N, R, p) of cars on one road track: the designs of every load
    with equal state size in one batched solve (:func:`lti.norm.condition_variances`)."""
    R = len(roads)
    for n_states in {g[1].shape[1] for groups in models for g in groups}:
        parts = [(i, g) for i, groups in enumerate(models) for g in groups
                 if g[1].shape[1] == n_states]
        A, E, C, D = (np.concatenate([g[k] for _, g in parts]) for k in range(1, 5))
        tau = np.concatenate([np.broadcast_to(delays[i], (len(g[0]), R)) for i, g in parts])
        v = condition_variances(A, E, C, D, roads, speeds, tau, independent=independent)
        start = 0
        for i, g in parts:
            var[i, g[0]] = v[start:start + len(g[0])]
            start += len(g[0])


@dataclass(frozen=True, init=False)
class DesignProblem:
    """A network to tune in a scenario, with an objective, constraints and bounds.

    Parameters
    ----------
    network : str or Network, default "S1"
        A preset name (any case) or an expression; used for both struts.
    scenario : Scenario, optional
        Where and how the car is used (default ``Scenario()``: grade A at 10 m/s on the
        paper's car).
    objective : Objective, Weights, mapping or str, optional
        The objective (default eq 24, :class:`lti.fitness.Objective`).
    constraints : sequence of Constraint, optional
        Default :data:`DEFAULT_CONSTRAINTS` (static stiffness 10-100 kN/m per strut);
        ``()`` for none.
    bounds : mapping, optional
        Per-element overrides as :func:`axle_bounds` takes them.
    objectives : sequence of str, optional
        Outputs to report per design as (normalised, aggregated) objective values, e.g. a
        Pareto front's axes (:meth:`Evaluation.objective_values`).
    model : StationaryModel, default EXACT
        How the stationary RMS is computed: :data:`EXACT` (Lyapunov) for ideal elements,
        :class:`nonlinear.fluid_tuning.LinearisedFluid` for fluid inerters.
    baseline : Suspension or str, default "S0"
        The design J and every change are relative to, and whose own values a constraint
        of value ``"S0"`` reads: one design of any network (a preset name gives its Table
        3 values).  Default the paper's S0, as before.  It is evaluated by the exact model
        (ideal elements), on every case, once per scenario; it is held to the same
        constraints (:meth:`baseline_breaks`) but not refused for breaking them.
    anti_roll : str or Network, optional
        A full car's anti-roll network to tune on both axles with the struts, e.g.
        ``"k"`` (a bar: its stiffness becomes a variable) or ``"k | b"`` (a bar with a
        rotary inerter): its values on the front then the rear axle follow the struts'
        in ``X`` (:attr:`variables`), within :data:`ANTI_ROLL_BOUNDS` unless ``bounds``
        gives ``anti_roll.NAME`` (both axles) or ``anti_roll_front.NAME``.  The cars must
        have no bar of their own.

    Attributes
    ----------
    outputs : tuple of str
        The columns of :attr:`Evaluation.values`: :attr:`rms_outputs` then
        :attr:`event_outputs`.
    rms_outputs : tuple of str
        The stationary RMS outputs evaluated: the six raw ones and every other one the
        weights, objectives or constraints name.
    event_outputs : tuple of str
        The event outputs named by the weights, objectives or constraints.
    static_outputs : tuple of str
        The static outputs (stiffness, sag, springs-only ride frequency) and the modal ones
        (the body's bounce and pitch modes) named by the objectives or constraints, the
        columns of :attr:`Evaluation.static` (they depend on the load case, not the road).
    weights : dict
        The objective's ``{output: weight}``.
    baseline_design : Suspension
        The baseline design (S0's Table 3 values by default).
    baseline_name : str
        How outputs name the baseline: its preset's name for a preset with its Table 3
        values (``"S0"`` by default), else ``"baseline"``.
    baseline : ndarray, shape (n_cases, len(outputs))
        The baseline design's values of :attr:`outputs` on every case, SI: computed on
        first use and cached for the scenario (keyed by the baseline design).
    static_baseline : ndarray, shape (n_loads, len(static_outputs))
        The baseline design's static values on every load case, SI (as :attr:`baseline`).
    xl, xu : ndarray, shape (n_var,)
        The search box, front then rear values (N/m, N s/m, kg), after the constraints
        that are exact bounds have been applied.
    as_bounds : tuple of Constraint
        The static-stiffness constraints applied as bounds on a spring (not in
        :attr:`constraints`).

    Raises
    ------
    TypeError
        For a wrong type of argument (scenario, constraints ...).
    ValueError
        For a bad value (unknown output, bad bounds, an event output without events ...).
    Infeasible
        If the static-stiffness limits leave no value of the spring they bound.

    See Also
    --------
    lti.swarm.tune : tune a problem by PSO.

    Examples
    --------
    >>> from lti.problem import Constraint, DesignProblem
    >>> from lti.scenario import Condition, Scenario
    >>> from lti.suspension import Suspension
    >>> problem = DesignProblem("S1", Scenario(road="B", speed=20.0))
    >>> problem.n_var, problem.network.names
    (6, ('k', 'b', 'c'))
    >>> ev = problem.evaluate(Suspension("S1"))  # Table 3 values
    >>> np.round(ev.J, 4), ev.violation
    (array([0.946]), array([0.]))

    Two conditions and a travel constraint, with S1's Table 3 design infeasible:

    >>> profile = Scenario(conditions=[Condition("A", 10.0, 0.7, "town"),
    ...                                Condition("C", 25.0, 0.3)])
    >>> problem = DesignProblem("S1", profile,
    ...                         constraints=[Constraint("travel_max", "<=", 0.01)])
    >>> problem.evaluate(Suspension("S1")).infeasibility()
    'no design meets travel_max <= 0.01 m: the closest reached 0.0143 m'
    """

    network: Network
    scenario: Scenario
    objective: Objective
    weights: dict
    constraints: tuple
    bounds: dict
    objectives: tuple
    model: StationaryModel
    outputs: tuple
    rms_outputs: tuple
    event_outputs: tuple
    static_outputs: tuple
    xl: np.ndarray
    xu: np.ndarray
    as_bounds: tuple
    baseline_design: Suspension
    anti_roll: Network | None

    def __init__(self, network: str | Network = "S1", scenario: Scenario | None = None, *,
                 objective: Objective | WeightsSpec | None = None,
                 constraints: Sequence[Constraint] | None = None,
                 bounds: Mapping | None = None, objectives: Sequence[str] = (),
                 model: StationaryModel = EXACT,
                 baseline: Suspension | str = "S0",
                 anti_roll: str | Network | None = None) -> None:
        net = resolve_layout(network).network
        base = _baseline_design(baseline)
        scen = Scenario() if scenario is None else scenario
        if not isinstance(scen, Scenario):
            raise InputTypeError(f"scenario must be a Scenario, got {type(scen).__name__}")
        car = scen.car
        obj = as_objective(objective, car)
        if not callable(getattr(model, "rms", None)):
            raise InputTypeError(f"model must be a stationary model (with an rms method, e.g. "
                                 f"EXACT), got {type(model).__name__}")
        point, seat = scen.point, scen.seat
        w = obj.mapping(point, car)
        outputs.check(tuple(w), point, what="weighted output", seat=seat, car=car)
        if car != "half" and obj.travel != "off":  # eq 24's condition: the half car's
            raise InputError(f"travel={obj.travel!r} is the half car's condition on both "
                             f"axles' travel: on a {car} car bound travel by a constraint "
                             f"({outputs.per_axle('travel', car)[0]} <= limit, or travel_max "
                             "<= limit)" if car == "full" else
                             f"travel={obj.travel!r} is the half car's condition on both "
                             "axles' travel: on a quarter car bound travel by a constraint "
                             "(travel <= limit)")
        cons = default_constraints(car) if constraints is None else tuple(constraints)
        for c in cons:
            if not isinstance(c, Constraint):
                raise InputTypeError(f"constraints must be Constraint objects, got {c!r}")
        outputs.check([c.output for c in cons], point, what="constraint output", seat=seat,
                      car=car)
        objs = outputs.check(tuple(objectives), point, what="objective", seat=seat, car=car)
        named = (*w, *objs, *(c.output for c in cons))
        per_load = ("static", "modal")  # follow from the design and the car, not the road
        weighed = next((n for n in w if outputs.REGISTRY[n].kind in per_load), None)
        if weighed is not None:
            kind = outputs.REGISTRY[weighed].kind
            also = " or an objective of a Pareto front" if kind == "static" else ""
            raise InputError(f"{weighed} is a {kind} output (it does not depend on the road): "
                             f"it can be a constraint{also}, not a weight of J")
        dynamic = [n for n in named if outputs.REGISTRY[n].kind not in (*per_load, "event")]
        raw = outputs.raw_columns(car=car)
        rms_cols = raw + tuple(dict.fromkeys(n for n in dynamic if n not in raw))
        ev_cols = tuple(dict.fromkeys(n for n in named if outputs.REGISTRY[n].kind == "event"))
        if ev_cols and not scen.events:
            raise InputError(f"{ev_cols[0]} is an event output, but the scenario has no road "
                             "events: give events")
        static = tuple(dict.fromkeys(n for n in (*objs, *(c.output for c in cons))
                                     if outputs.REGISTRY[n].kind in per_load))
        rear = next((k for k in (bounds or {}) if str(k).startswith("rear.")), None)
        if car == "quarter" and rear is not None:
            raise InputError(f"bounds: a quarter car has one strut, got {rear!r} (give "
                             "'name' or 'front.name')")
        arb, arb_bounds = _anti_roll_of(anti_roll, scen, bounds)
        given = dict(bounds or {})
        bounds = {k: v for k, v in given.items() if not str(k).startswith("anti_roll")}
        xl, xu = axle_bounds(net, bounds)
        if car == "quarter":  # one strut: its front values
            xl, xu = xl[:len(net.names)], xu[:len(net.names)]
        xl, xu, cons, as_bounds = _bounds_from_constraints(net, xl, xu, cons)
        if arb is not None:
            xl, xu = np.concatenate([xl, arb_bounds[0]]), np.concatenate([xu, arb_bounds[1]])
        for k, v in dict(anti_roll=arb, network=net, scenario=scen, objective=obj, weights=w,
                         constraints=cons, bounds=given, objectives=objs,
                         model=model, outputs=rms_cols + ev_cols, rms_outputs=rms_cols,
                         event_outputs=ev_cols, static_outputs=static, xl=xl, xu=xu,
                         as_bounds=as_bounds, baseline_design=base).items():
            object.__setattr__(self, k, v)
        # not a field: what keys the baseline's values in the scenario's cache, built once
        # (every evaluation reads the baseline)
        object.__setattr__(self, "_baseline_key", _design_key(base))

    # -- the scenario's parts ----------------------------------------------------------
    @property
    def conditions(self) -> tuple:
        """The scenario's operating conditions."""
        return self.scenario.conditions

    @property
    def loads(self) -> tuple:
        """The scenario's load cases."""
        return self.scenario.loads

    @property
    def events(self) -> tuple:
        """The scenario's road events."""
        return self.scenario.events

    @property
    def aggregate(self) -> str:
        """How J combines over the cases (``mean`` or ``max``)."""
        return self.scenario.aggregate

    @property
    def independent(self) -> bool:
        """Independent wheel inputs instead of the wheelbase delay."""
        return self.scenario.independent

    @property
    def point(self) -> float | None:
        """The body point of ``point_acc_wk``, m ahead of the CG."""
        return self.scenario.point

    @property
    def shares(self) -> np.ndarray:
        """The share of every case (loads outer), summing to 1."""
        return self.scenario.shares

    @property
    def cases(self) -> tuple[tuple[LoadCase, Condition], ...]:
        """Every (load, condition), loads outer: the order of the case axis."""
        return self.scenario.cases

    @property
    def travel(self) -> str:
        """The travel condition."""
        return self.objective.travel

    def case_label(self, k: int) -> str:
        """The label ``"condition / load"`` of case ``k`` (:meth:`Scenario.case_label`).

        Parameters
        ----------
        k : int
            Index of the case (loads outer, conditions inner).

        Returns
        -------
        str
            E.g. ``"B@20 / load 1"``.
        """
        return self.scenario.case_label(k)

    # -- shape, pymoo style ----------------------------------------------------------------
    @property
    def n_var(self) -> int:
        """Number of variables: the struts' values, then any anti-roll network's (front, rear)."""
        q = 0 if self.anti_roll is None else 2 * len(self.anti_roll.names)
        return len(self.scenario.vehicle.axles) * len(self.network.names) + q

    @property
    def variables(self) -> tuple[str, ...]:
        """The variables' names in ``X``'s column order (``front.k`` ... ``anti_roll_rear.k``)."""
        names = self.network.names
        axles = ("front",) if len(self.scenario.vehicle.axles) == 1 else ("front", "rear")
        arb = () if self.anti_roll is None else tuple(
            f"anti_roll_{ax}.{n}" for ax in ("front", "rear") for n in self.anti_roll.names)
        return (*(f"{ax}.{n}" for ax in axles for n in names), *arb)

    dim = n_var

    @property
    def n_ieq_constr(self) -> int:
        """Number of inequality constraints (those not applied as bounds)."""
        return len(self.constraints)

    # -- the baseline, once per scenario ---------------------------------------------------
    @property
    def baseline_name(self) -> str:
        """How outputs name the baseline: a preset's name (``"S0"``), else ``"baseline"``."""
        return _baseline_name(self.baseline_design)

    def _base(self) -> tuple[np.ndarray, np.ndarray]:
        """The baseline's (values, static values), computed and checked once per scenario,
        baseline design and outputs: every evaluation reads them (the hot path of a
        search)."""
        key = ("baseline", self.__dict__["_baseline_key"], self.rms_outputs,
               self.event_outputs, self.static_outputs)
        return self.scenario.cached(key, self._compute_base)

    def _compute_base(self) -> tuple[np.ndarray, np.ndarray]:
        s0 = self.baseline_design
        r0 = self._with_events(exact_rms(self, s0), s0)[0]
        stationary = np.all(np.isfinite(r0[:, :len(self.rms_outputs)]), axis=1)
        if not np.all(stationary):
            bad = [self.case_label(int(k)) for k in np.flatnonzero(~stationary)]
            what = ("the baseline S0 (Table 3 values, eq 24's denominators)"
                    if _is_s0(s0) else f"the baseline {_design_text(s0)}")
            car = self.cases[int(np.flatnonzero(~stationary)[0])][0].vehicle
            raise InputError(f"{what} has no stationary RMS on this vehicle, so J cannot be "
                             "normalised: check the vehicle parameters"
                             + ("" if _is_s0(s0) else " or choose another baseline")
                             + f" (case {', '.join(bad[:3])}: "
                             f"{diagnose(car, s0.front, s0.rear)})")
        cols = [self.outputs.index(n) for n, w in self.weights.items()
                if n in self.outputs and w > 0]
        if cols:  # J's terms leave out what the baseline lacks: not all of them
            zero = np.all(r0[:, cols] == 0, axis=1)
            if np.any(zero):
                k = int(np.flatnonzero(zero)[0])
                named = ", ".join(n for n, w in self.weights.items() if w > 0)
                raise InputError(f"every weighted output ({named}) is zero "
                                 f"for the baseline on case {self.case_label(k)} (e.g. roll on "
                                 "identical tracks), so J cannot be normalised: weigh an "
                                 "output that moves, or choose another coherence")
        return r0, self._static(s0)[0]

    @property
    def baseline(self) -> np.ndarray:
        """The baseline's values of :attr:`outputs` on every case, (n_cases, n_outputs), SI."""
        return self._base()[0]

    @property
    def static_baseline(self) -> np.ndarray:
        """The baseline's static values on every load case, (n_loads, n_static), SI."""
        return self._base()[1]

    def baseline_breaks(self, constraints: Sequence[Constraint] | None = None,
                        tol: float = 1e-12) -> tuple[str, ...]:
        """Return the constraints the baseline design breaks, as text.

        The baseline is held to the same constraints as the designs (each in every case:
        its worst value against the limit); a baseline that breaks them is still the
        baseline, and the outputs say so.

        Parameters
        ----------
        constraints : sequence of Constraint, optional
            Default the problem's own: those applied as bounds, then :attr:`constraints`.
            Each output must be one of :attr:`outputs` or :attr:`static_outputs`.
        tol : float, default 1e-12
            Relative margin counted as met (:data:`lti.assessment.MET_TOL`'s).

        Returns
        -------
        tuple of str
            E.g. ``("sag_front <= 0.15 m (S0 has 0.1731 m)",)``; ``()`` if it meets them.

        Raises
        ------
        ValueError
            For a constraint whose output the problem does not evaluate.
        """
        cons = (*self.as_bounds, *self.constraints) if constraints is None else tuple(constraints)
        out = []
        for c in cons:
            base, _ = self._baseline_of(c.output)
            v = float(base.max() if c.op == "<=" else base.min())
            lim = float(self.limit(c))
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                rel = v / lim - 1.0 if c.op == "<=" else 1.0 - v / lim
            if not rel <= tol:  # NaN breaks too
                out.append(f"{c} ({self.baseline_name} has "
                           f"{_quantity(v, c.output, '.4g')})")
        return tuple(out)

    def _baseline_of(self, name: str) -> tuple[np.ndarray, bool]:
        """The baseline's values of one output on every case (or load), and whether it is
        a static output."""
        if name in self.static_outputs:
            return self.static_baseline[:, self.static_outputs.index(name)], True
        if name not in self.outputs:
            raise InputError(f"{name!r} is not an output of this problem; outputs: "
                             f"{', '.join((*self.outputs, *self.static_outputs))}")
        return self.baseline[:, self.outputs.index(name)], False

    # -- evaluation --------------------------------------------------------------------------
    def designs(self, X: npt.ArrayLike | Suspension) -> Suspension:
        """The designs ``X`` as a batch of this problem's network.

        Parameters
        ----------
        X : array_like of shape (N, 2p) or (2p,), or Suspension
            Front then rear values (N/m, N s/m, kg), or the designs themselves.

        Returns
        -------
        Suspension
            A batch (``single`` for one design given as a suspension or a 1-D vector).

        Raises
        ------
        ValueError
            If ``X`` does not have ``n_var`` columns, or a suspension has another network.
        """
        if isinstance(X, Suspension):
            if X.front_network != self.network or X.rear_network != self.network:
                raise InputError(f"the designs' networks ({X.front_network.expression!r}, "
                                 f"{X.rear_network.expression!r}) are not the problem's "
                                 f"({self.network.expression!r})")
            if self.anti_roll is not None and [(a, n) for a, n, _ in X.anti_roll] != [
                    ("front", self.anti_roll), ("rear", self.anti_roll)]:
                raise InputError(f"the designs must carry the problem's anti-roll network "
                                 f"{self.anti_roll.expression!r} on both axles "
                                 "(Suspension.with_anti_roll)")
            return X
        if self.anti_roll is None:
            return Suspension.from_vector(self.network, self._both(X))
        X = np.asarray(X, dtype=float)
        one = X.ndim == 1
        X = np.atleast_2d(X)
        if X.ndim != 2 or X.shape[1] != self.n_var:
            raise InputError(f"X must have {self.n_var} columns ({', '.join(self.variables)}), "
                             f"got shape {np.shape(X)}")
        p, q = 2 * len(self.network.names), len(self.anti_roll.names)
        s = Suspension.from_vector(self.network, X[0, :p] if one else X[:, :p])
        return s.with_anti_roll({"front": (self.anti_roll, X[:, p:p + q]),
                                 "rear": (self.anti_roll, X[:, p + q:])})

    def _both(self, X: npt.ArrayLike) -> np.ndarray:
        """Front then rear values: a quarter car's one strut's values, given twice (its
        model reads the front's)."""
        X = np.asarray(X, dtype=float)
        if len(self.scenario.vehicle.axles) == 2:
            return X
        p = len(self.network.names)
        if X.shape[-1] != p:
            raise InputError(f"X must have {p} columns, the values of "
                             f"{', '.join(self.network.names)} of the quarter car's strut, got "
                             f"shape {X.shape}")
        return np.concatenate([X, X], axis=-1)

    def evaluate(self, X: npt.ArrayLike | Suspension) -> Evaluation:
        """Evaluate designs in one batch: J, the values on every case and the violations.

        Parameters
        ----------
        X : array_like of shape (N, 2p) or (2p,), or Suspension
            Designs: front then rear values (N/m, N s/m, kg), or a suspension of this
            problem's network.

        Returns
        -------
        Evaluation
            J, per-case J, terms, values, static values and constraint violations of
            every design, by this problem's model.

        Raises
        ------
        ValueError
            If ``X`` does not have ``n_var`` columns.
        """
        return evaluate_designs(self, self.designs(X), self.model)

    def _with_events(self, R: np.ndarray, designs: Suspension) -> np.ndarray:
        """``R`` (N, n_cases, n_rms_outputs) with the event outputs appended: the worst over
        the events of each load case, the same for every condition of that load.

        Each design's grid depends on the design alone (:func:`lti.transient.event_runs`),
        so a design scores the same in any batch."""
        if not self.event_outputs:
            return R
        E = np.empty((len(designs), len(self.loads), len(self.event_outputs)))
        weighted = any(_reads_weighted(n) for n in self.event_outputs)
        for i, ld in enumerate(self.loads):
            metrics = [_event_metrics(ld.vehicle, designs, e, weighted, self.point)
                       for e in self.events]
            E[:, i] = outputs.event_values(self.event_outputs, metrics)
        E = np.repeat(E, len(self.conditions), axis=1)  # loads outer, conditions inner
        return np.concatenate([R, E], axis=2)

    def _static(self, designs: Suspension) -> np.ndarray:
        """Static and modal outputs (N, n_loads, n_static) of designs on every load case (the
        modal ones by one batched eigen-decomposition per load, only when asked for)."""
        out = np.zeros((len(designs), len(self.loads), len(self.static_outputs)))
        cols = {kind: [j for j, n in enumerate(self.static_outputs)
                       if outputs.REGISTRY[n].kind == kind] for kind in ("static", "modal")}
        names = {kind: [self.static_outputs[j] for j in c] for kind, c in cols.items()}
        for i, ld in enumerate(self.loads):
            if cols["static"]:
                out[:, i, cols["static"]] = outputs.static_values(names["static"], ld.vehicle,
                                                                  designs)
            if cols["modal"]:
                out[:, i, cols["modal"]] = outputs.modal_values(
                    names["modal"], body_modes_batch(ld.vehicle, designs))
        return out

    def _assess(self, R: np.ndarray, S: np.ndarray) -> Evaluation:
        N, n_case, p = R.shape
        # every case in one call: each row against S0 on its own case
        base = np.broadcast_to(self.baseline[None], (N, n_case, p)).reshape(-1, p)
        J, pen = (t.reshape(N, n_case) for t in fitness_terms(
            R.reshape(-1, p), base, self.weights, self.travel, self.outputs, self.point,
            car=self.scenario.car))
        # no stationary response (the RMS columns; an event output may be inf by right, e.g.
        # a settling time past the window), or a NaN anywhere
        n_rms = len(self.rms_outputs)
        bad = ~np.all(np.isfinite(R[:, :, :n_rms]), axis=(1, 2)) | np.isnan(R).any(axis=(1, 2))
        total = J + pen
        if self.aggregate == "mean":
            Jt = total @ self.shares
            terms = np.column_stack([J @ self.shares, pen @ self.shares])
        else:
            worst = np.argmax(total, axis=1)
            Jt = total[np.arange(N), worst]
            terms = np.column_stack([J[np.arange(N), worst], pen[np.arange(N), worst]])
        Jt[bad] = np.inf
        G, worst_v = self._violations(R, S)
        viol = G.sum(axis=1) if G.shape[1] else np.zeros(N)
        viol[bad] = np.inf
        return Evaluation(J=Jt, cases=total, terms=terms, values=R, static=S, violation=viol,
                          G=G, worst=worst_v, problem=self)

    def _violations(self, R: np.ndarray, S: np.ndarray):
        N = R.shape[0]
        G = np.zeros((N, len(self.constraints)))
        W = np.zeros((N, len(self.constraints)))
        for j, c in enumerate(self.constraints):
            if c.output in self.static_outputs:
                col = self.static_outputs.index(c.output)
                v = S[:, :, col]  # (N, loads)
                lim = self.static_baseline[:, col] if c.value == "S0" else c.value
            else:
                col = self.outputs.index(c.output)
                v = R[:, :, col]  # (N, cases)
                lim = self.baseline[:, col] if c.value == "S0" else c.value
            lim = np.broadcast_to(np.asarray(lim, dtype=float), v.shape[1:])
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                rel = v / lim - 1.0 if c.op == "<=" else 1.0 - v / lim
            rel = np.where(np.isnan(rel), np.inf, rel)
            G[:, j] = np.maximum(rel.max(axis=1), 0.0)
            W[:, j] = v.max(axis=1) if c.op == "<=" else v.min(axis=1)
        return G, W

    def __call__(self, X: npt.ArrayLike) -> np.ndarray:
        """J (N,) of designs ``X`` (N, 2p); the constraints are not applied here."""
        return self.evaluate(X).J

    def split(self, x: npt.ArrayLike) -> Suspension:
        """Return one design as a suspension.

        Parameters
        ----------
        x : array_like, shape (2p,)
            Front then rear values (N/m, N s/m, kg).

        Returns
        -------
        Suspension
            One design (``single``) of this problem's network.
        """
        return self.designs(np.asarray(x, dtype=float).ravel())

    def with_network(self, network: str | Network) -> DesignProblem:
        """Return the same problem (scenario, objective, constraints) for another network.

        Its element bounds are the defaults: per-element bounds name this network's
        elements.  The constraints applied as bounds become constraints again.

        Parameters
        ----------
        network : str or Network
            A preset name or a network expression.

        Returns
        -------
        DesignProblem
            The new problem (the baseline's values are shared through the scenario).
        """
        return DesignProblem(network, self.scenario, objective=self.objective,
                             constraints=(*self.as_bounds, *self.constraints),
                             objectives=self.objectives, model=self.model,
                             baseline=self.baseline_design, anti_roll=self.anti_roll,
                             bounds={k: v for k, v in self.bounds.items()
                                     if str(k).startswith("anti_roll")} or None)

    def describe(self) -> dict:
        """Return a JSON-able description of the problem.

        Returns
        -------
        dict
            The scenario's :meth:`~lti.scenario.Scenario.to_dict` keys, ``weights``,
            ``travel`` and ``constraints`` (as text, those applied as bounds first).
        """
        s = self.scenario.to_dict()
        events = s.pop("events", None)
        return {**{k: s[k] for k in ("conditions", "loads")}, "weights": dict(self.weights),
                "travel": self.travel, "aggregate": s["aggregate"],
                "independent": s["independent"], "point": s["point"],
                "constraints": [str(c) for c in (*self.as_bounds, *self.constraints)],
                **({"coherence": s["coherence"]} if "coherence" in s else {}),
                **({"anti_roll": self.anti_roll.expression} if self.anti_roll else {}),
                **({"events": events} if events else {})}

    def active(self, x: npt.ArrayLike, tol: float = ACTIVE_TOL) -> tuple[str, ...]:
        """Return the constraints active at design ``x``, as text.

        A constraint is active when its worst value over the cases is within ``tol``
        (relative) of its limit.  Constraints applied as bounds are reported by the
        search's on-a-bound list instead.

        Parameters
        ----------
        x : array_like, shape (2p,)
            The design, front then rear values (N/m, N s/m, kg).
        tol : float, default ``ACTIVE_TOL``
            Relative margin.

        Returns
        -------
        tuple of str
            E.g. ``("sag_front <= 0.1 m (at 0.09995 m)",)``; ``()`` if none is active.
        """
        ev = self.evaluate(np.asarray(x, dtype=float)[None])
        out = []
        for j, c in enumerate(self.constraints):
            v = ev.worst[0, j]
            lim = self.limit(c)
            if np.all(np.isfinite(lim)) and np.any(np.abs(v / lim - 1.0) <= tol):
                out.append(f"{c} (at {_quantity(v, c.output, '.6g')})")
        return tuple(out)

    def limit(self, c: Constraint) -> np.ndarray:
        """Return the limit of constraint ``c`` in its output's SI unit.

        That is its value, or for ``"S0"`` the baseline's worst value over the cases (the
        largest for ``<=``, the smallest for ``>=``).

        Parameters
        ----------
        c : Constraint
            A constraint whose output is one of the problem's :attr:`outputs` or
            :attr:`static_outputs`.

        Returns
        -------
        float or ndarray of shape ()
            The limit, SI.
        """
        if c.value != "S0":
            return np.asarray(c.value)
        base, _ = self._baseline_of(c.output)
        return base.max() if c.op == "<=" else base.min()


_S0 = Suspension("S0")


def _baseline_design(baseline: Suspension | str) -> Suspension:
    """The baseline as one design (a preset name: its Table 3 values)."""
    if isinstance(baseline, str):
        return _S0 if baseline.strip().upper() == "S0" else Suspension(baseline)
    if not isinstance(baseline, Suspension):
        raise InputTypeError(f"baseline must be a Suspension or a preset name, got "
                             f"{type(baseline).__name__}")
    if not baseline.single:
        raise InputError(f"baseline must be one design, got a batch of {len(baseline)} (take "
                         "one with suspension[i])")
    return baseline


def _is_s0(design: Suspension) -> bool:
    """Whether a design is the paper's S0 with its Table 3 values."""
    return design.is_preset() and design.name == "S0"


def _baseline_name(design: Suspension) -> str:
    """A preset's name for a preset with its Table 3 values, else ``"baseline"``."""
    return design.name if design.is_preset() and design.name else "baseline"


def _design_text(design: Suspension) -> str:
    """``S3b`` for a preset with its values, else the network with its values."""
    if design.is_preset():
        return str(design.name)
    return (f"{design.front_network.expression!r} (front {design.front.as_dict()}, rear "
            f"{design.rear.as_dict()})")


def _design_key(design: Suspension) -> tuple:
    """What identifies one design's values exactly (a cache key)."""
    return (design.front_network.expression, design.front_values.tobytes(),
            design.rear_network.expression, design.rear_values.tobytes())


def evaluate_designs(problem: DesignProblem, designs: Suspension,
                     model: StationaryModel | None = None) -> Evaluation:
    """Evaluate a batch of designs of a problem by a model: the one evaluation of every verb.

    Parameters
    ----------
    problem : DesignProblem
        The scenario, objective and constraints.
    designs : Suspension
        Designs of the problem's network.
    model : StationaryModel, optional
        How the stationary RMS is computed (default the problem's).

    Returns
    -------
    Evaluation
        J, per-case J, terms, values, static values and constraint violations.
    """
    model = problem.model if model is None else model
    R = np.asarray(model.rms(problem, designs), dtype=float)
    R = problem._with_events(R, designs)
    return problem._assess(R, problem._static(designs))


def _reads_weighted(name: str) -> bool:
    """Whether an event output reads a weighted acceleration."""
    return any(outputs.REGISTRY[m].kind == "weighted" for m in outputs.REGISTRY[name].needs)


def _event_metrics(vehicle, designs: Suspension, case: EventCase, weighted: bool, point):
    """The metrics of designs on one event over its window, each on its own grid: the one
    computation of ``halfcar event`` (:func:`lti.transient.event_runs`)."""
    # lazy: the transient and its metrics load only for problems with road events
    from .event_metrics import runs_metrics
    from .transient import event_runs  # lazy: as above

    assert case.duration is not None  # the problem sets every window (_event_windows)
    runs = event_runs(vehicle, designs, case.event, case.speed,
                      window=case.duration, duration=case.duration, weighted=weighted,
                      point=point, side=case.side)
    return runs_metrics(runs)


def _anti_roll_of(anti_roll, scen: Scenario, bounds) -> tuple:
    """The problem's anti-roll network and its variables' bounds (front then rear), or
    ``(None, None)``."""
    keys = [k for k in (bounds or {}) if str(k).startswith("anti_roll")]
    if anti_roll is None:
        if keys:
            raise InputError(f"bounds: {keys[0]!r} bounds an anti-roll network, but none is "
                             "tuned (give anti_roll)")
        return None, None
    net = parse_network(anti_roll)
    if scen.car != "full":
        raise InputError(f"anti_roll tunes a full car's anti-roll network; a {scen.car} car "
                         "has none")
    for ld in scen.loads:
        v = ld.vehicle
        own = [ax for ax in ("front", "rear") if getattr(v, f"{ax}_anti_roll_stiffness") > 0
               or getattr(v, f"{ax}_anti_roll") is not None]
        if own:
            raise InputError(f"anti_roll tunes the bars, but the car has its own {own[0]} "
                             f"bar: set {own[0]}_anti_roll_stiffness to 0 (and leave out its "
                             f"{own[0]}_anti_roll network)")
    lo, hi = [], []
    for ax in ("front", "rear"):
        for n in net.names:
            given = next((bounds[k] for k in (f"anti_roll_{ax}.{n}", f"anti_roll.{n}")
                          if k in (bounds or {})), None)
            a, b = (_pair(f"anti_roll_{ax}.{n}", given) if given is not None
                    else ANTI_ROLL_BOUNDS[_KIND_OF[n[0]]])
            lo.append(a)
            hi.append(b)
    unknown = [k for k in keys if k.split(".", 1)[-1] not in net.names
               or k.split(".", 1)[0] not in ("anti_roll", "anti_roll_front", "anti_roll_rear")]
    if unknown:
        raise InputError(f"bounds: {unknown[0]!r} names no element of the anti-roll network "
                         f"{net.expression!r} (give anti_roll.NAME or anti_roll_front.NAME)")
    return net, (np.array(lo), np.array(hi))


def _bounds_from_constraints(net: Network, xl, xu, cons):
    """Static-stiffness constraints that are exact bounds on one spring, applied as such."""
    path = net.static_path()
    if path is None:
        return xl, xu, cons, ()
    p = len(net.names)
    i = net.names.index(path)
    xl, xu = xl.copy(), xu.copy()
    kept, applied = [], []
    for c in cons:
        ax = {f"static_stiffness_{axle}": offset
              for axle, offset in (("front", 0), ("rear", p))}.get(c.output)
        if c.output == "static_stiffness":  # a quarter car's one strut
            ax = 0
        if ax is None or c.value == "S0":
            kept.append(c)
            continue
        if c.op == ">=":
            xl[ax + i] = max(xl[ax + i], c.value)
        else:
            xu[ax + i] = min(xu[ax + i], c.value)
        applied.append(c)
    if np.any(xl > xu):
        j = int(np.argmax(xl > xu))
        axle = "front" if j < p else "rear"
        raise Infeasible(f"the static stiffness limits leave no value of {axle}.{path} (its "
                         f"bounds {xl[j]:g} to {xu[j]:g} N/m do not overlap)")
    return xl, xu, tuple(kept), tuple(applied)


def static_summary(problem: DesignProblem, x: npt.ArrayLike, load: int = 0) -> dict:
    """Return the static stiffness, sag and springs-only ride frequency of a design per axle.

    A view of its :class:`lti.static.StaticResponse` on one of the problem's load cases.

    Parameters
    ----------
    problem : DesignProblem
        The problem, for its network and load cases.
    x : array_like, shape (2p,)
        The design, front then rear values (N/m, N s/m, kg).
    load : int, default 0
        Index of the load case.

    Returns
    -------
    dict
        ``{"static_stiffness": {"front": N/m, "rear": N/m}, "sag": {... m},
        "ride_omega": {... rad/s}}``.
    """
    s = static_response(problem.loads[load].vehicle, problem.split(x))
    return {name: dict(zip(AXLES, (float(v) for v in getattr(s, field))))
            for name, field in (("static_stiffness", "stiffness"), ("sag", "sag"),
                                ("ride_omega", "omega"))}
