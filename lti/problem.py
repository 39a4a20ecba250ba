"""The design problem: one object that every search tunes (PSO, catalogue, Pareto, fluid).

A :class:`DesignProblem` holds the network, where and how the car is used (operating
conditions: road and speed; load cases: the vehicle), the objective, the bounds, the
constraints, the S0 baseline of every case and the batched evaluation, in the manner of
pymoo's ``Problem`` (``n_var``, ``xl``, ``xu``, a batched ``evaluate``).  The variables
are the element values, front then rear, in the order of ``network.names`` (SI: N/m,
N s/m, kg).

Objective
---------
On each case (condition x load) J is eq (24) or any weighted objective, normalised by
S0's RMS on that same case (:mod:`lti.fitness`), so S0 scores 1 everywhere.  The cases
are aggregated by their shares (``aggregate="mean"``, shares normalised to sum 1) or by
the worst case (``"max"``).  With one condition and one load this is exactly today's
eq (24).

Constraints and how they are handled
------------------------------------
A :class:`Constraint` bounds any registered output (:mod:`lti.outputs`) from above or
below, by a value in SI units or by ``"S0"`` (S0's own value on the same case), and holds
in every case.  Its violation is relative: ``max(0, v/limit - 1)`` for ``<=``,
``max(0, 1 - v/limit)`` for ``>=``, the worst over the cases; the total violation is the
sum over the constraints.  The search compares designs by Deb's feasibility rules (Deb
2000, "An efficient constraint handling method for genetic algorithms"): a feasible
design beats an infeasible one, two feasible ones compare by J, two infeasible ones by
their total violation; an infeasible design is never returned as an optimum
(:class:`Infeasible`).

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
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import positive_finite
from .comfort import append_weighted, check_point
from .errors import InputError, InputTypeError
from .fitness import TRAVEL_MODES, Weights, WeightsSpec, fitness_terms, weights_mapping
from .modes import body_modes_batch
from .network import Network, Strut, parse_network
from .norm import as_road, condition_variances, design_arrays, flag
from .presets import LAYOUTS, resolve_layout
from .road import Road, check_speed
from .static import AXLES, static_response
from .vehicle import HalfCar

if TYPE_CHECKING:  # pragma: no cover - for type checkers only (events load lazily)
    from .events import RoadEvent

__all__ = ["Condition", "LoadCase", "Constraint", "DesignProblem", "Evaluation", "EventCase",
           "Infeasible", "KIND_BOUNDS", "STATIC_STIFFNESS", "DEFAULT_CONSTRAINTS",
           "AGGREGATES", "default_bounds", "axle_bounds", "static_stiffness_constraints",
           "ACTIVE_TOL", "MAX_CASES", "kind_of", "static_summary", "DEFAULT_ROAD",
           "DEFAULT_SPEED"]

#: General bounds of every element by kind (SI), the paper's ranges.
KIND_BOUNDS = {"spring": (1e3, 100e3), "damper": (500.0, 5000.0), "inerter": (50.0, 800.0)}
_KIND_OF = {"k": "spring", "c": "damper", "b": "inerter"}
#: The paper's main-spring range, applied to each strut's static stiffness, N/m.
STATIC_STIFFNESS = (10e3, 100e3)
#: How the cases are combined.
AGGREGATES = ("mean", "max")
#: Relative margin within which a constraint counts as active at an optimum.
ACTIVE_TOL = 1e-3
#: Most cases (conditions x loads) of one problem.
MAX_CASES = 1000
#: The single case when neither a road nor conditions are given: ISO 8608 grade A at
#: 10 m/s.
DEFAULT_ROAD, DEFAULT_SPEED = "A", 10.0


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


# ---------------------------------------------------------------------------------------
# where and how the car is used


def _share(share) -> float:
    return positive_finite("share", share)


@dataclass(frozen=True)
class Condition:
    """An operating condition: a road at a speed, with its share of the use.

    Parameters
    ----------
    road : Road or str
        A road, or an ISO 8608 grade ``"A"``-``"H"``.
    speed : float
        m/s.
    share : float, default 1.0
        Positive weight of this condition (normalised over the conditions).
    name : str, default ""
        A label for reports and messages (default: ``grade@speed``, see :attr:`label`).

    Raises
    ------
    TypeError
        If ``name`` is not a string or ``road`` is not a road.
    ValueError
        For an unknown grade, a speed that is not positive and finite, or a share that is
        not positive and finite.
    """

    road: Road
    speed: float
    share: float = 1.0
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "road", as_road(self.road))
        object.__setattr__(self, "speed", check_speed(self.speed))
        object.__setattr__(self, "share", _share(self.share))
        if not isinstance(self.name, str):
            raise InputTypeError(f"name must be a string, got {self.name!r}")

    @property
    def label(self) -> str:
        """The name, or ``grade@speed`` (``B@13.9``)."""
        return self.name or f"{self.road.name or f'{self.road.gq0:g}'}@{self.speed:g}"


@dataclass(frozen=True)
class LoadCase:
    """A vehicle state (empty, laden ...) with its share of the use.

    Parameters
    ----------
    vehicle : HalfCar, default ``HalfCar()``
        The vehicle in this state (masses kg, inertia kg m^2, geometry m, stiffness N/m).
    share : float, default 1.0
        Positive weight of this load case (normalised over the load cases).
    name : str, default ""
        A label for reports and messages.

    Raises
    ------
    TypeError
        If ``vehicle`` is not a :class:`lti.vehicle.HalfCar` or ``name`` is not a string.
    ValueError
        If ``share`` is not positive and finite.
    """

    vehicle: HalfCar = HalfCar()
    share: float = 1.0
    name: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.vehicle, HalfCar):
            raise InputTypeError(f"vehicle must be a HalfCar, got {self.vehicle!r}")
        object.__setattr__(self, "share", _share(self.share))
        if not isinstance(self.name, str):
            raise InputTypeError(f"name must be a string, got {self.name!r}")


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
    value : float or "S0"
        The limit in the output's SI unit (positive and finite), or ``"S0"`` (any case):
        S0's own value on the same case.

    Raises
    ------
    TypeError
        If ``output`` is not a string or ``value`` is neither a number nor a string.
    ValueError
        For another ``op``, a string other than ``"S0"``, or a limit that is not positive
        and finite.  Whether ``output`` is registered is checked by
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
            if v.strip().upper() != "S0":
                raise InputError(f"constraint value must be a number or 'S0', got {v!r}")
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
        The axles constrained.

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
    return tuple(c for ax in axles for c in (Constraint(f"static_stiffness_{ax}", ">=", lo),
                                             Constraint(f"static_stiffness_{ax}", "<=", hi)))


#: The paper's main-spring range on each strut's static stiffness.
DEFAULT_CONSTRAINTS = static_stiffness_constraints()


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
                raise InputError(f"bounds key {k!r}: prefix must be 'front.' or 'rear.'")
            per[axle][name] = v
    flo, fhi = default_bounds(net, per["front"])
    rlo, rhi = default_bounds(net, per["rear"])
    return np.concatenate([flo, rlo]), np.concatenate([fhi, rhi])


# ---------------------------------------------------------------------------------------
# the problem


@dataclass(frozen=True)
class Evaluation:
    """The batched evaluation of designs.

    Attributes
    ----------
    J : ndarray (N,)
        The aggregated objective (weighted term plus travel penalty); ``inf`` for a
        design without a stationary response in any case.
    cases : ndarray (N, n_cases)
        J of each case, normalised by S0 on that case.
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
    """

    J: np.ndarray
    cases: np.ndarray
    terms: np.ndarray
    values: np.ndarray
    static: np.ndarray
    violation: np.ndarray
    G: np.ndarray
    worst: np.ndarray


@dataclass(frozen=True, init=False)
class DesignProblem:
    """A network to tune, where and how the car is used, the objective and the constraints.

    Parameters
    ----------
    network : str or Network, default "S1"
        A preset name (any case) or an expression; used for both struts.
    vehicle : HalfCar, optional
        The vehicle of a single load case, ``loads=[LoadCase(vehicle)]`` (default the
        paper's Table 2 car, ``HalfCar()``).
    road : Road or str, optional
        The road of a single condition, ``conditions=[Condition(road, speed)]``: a road or
        an ISO 8608 grade letter (default :data:`DEFAULT_ROAD`, grade A).
    speed : float, optional
        The speed of that condition, m/s (default :data:`DEFAULT_SPEED`, 10 m/s).
    conditions : sequence of Condition, optional
        The operating profile (instead of ``road`` and ``speed``).
    loads : sequence of LoadCase, optional
        The load cases (instead of ``vehicle``).
    weights : Weights, mapping of str to float, or str, default ``Weights()``
        The objective: eq (24)'s weights, weights on registered outputs, or ``"eq24"`` /
        ``"comfort"`` (:func:`lti.fitness.weights_mapping`).
    travel : {"off", "penalty"}, default "off"
        The travel condition of :mod:`lti.fitness`.
    aggregate : {"mean", "max"}, default "mean"
        How J combines over the cases: the share-weighted mean or the worst case.
    independent : bool, default False
        Independent wheel inputs instead of the wheelbase delay.
    point : float, optional
        Body point for ``point_acc_wk``, m ahead of the CG.
    constraints : sequence of Constraint, optional
        Default :data:`DEFAULT_CONSTRAINTS` (static stiffness 10-100 kN/m per strut);
        ``()`` for none.
    bounds : mapping, optional
        Per-element overrides as :func:`axle_bounds` takes them.
    objectives : sequence of str, optional
        Outputs to report per design as (normalised, aggregated) objective values, e.g. a
        Pareto front's axes (:meth:`objective_values`).
    events : sequence of EventCase, default ()
        Discrete road events; needed by the event outputs (``event_...``) in the weights,
        objectives or constraints.  A missing duration is set to S0's auto window.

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
    baseline : ndarray, shape (n_cases, len(outputs))
        S0's values (Table 3) of :attr:`outputs` on every case, SI.
    static_baseline : ndarray, shape (n_loads, len(static_outputs))
        S0's static values on every load case, SI.
    xl, xu : ndarray, shape (n_var,)
        The search box, front then rear values (N/m, N s/m, kg), after the constraints
        that are exact bounds have been applied.
    as_bounds : tuple of Constraint
        The static-stiffness constraints applied as bounds on a spring (not in
        :attr:`constraints`).
    shares : ndarray, shape (n_cases,)
        The share of every case (loads outer, conditions inner), summing to 1.

    Raises
    ------
    TypeError
        For a wrong type of argument (conditions, loads, constraints, events ...).
    ValueError
        For a bad value (unknown output, travel mode or aggregate, both ``conditions`` and
        ``road``/``speed``, more than :data:`MAX_CASES` cases, bad bounds ...), or when
        S0 itself has no stationary RMS on the vehicle.
    Infeasible
        If the static-stiffness limits leave no value of the spring they bound.

    See Also
    --------
    lti.swarm.tune : tune a problem by PSO.

    Examples
    --------
    >>> import numpy as np
    >>> from lti.presets import layout
    >>> from lti.problem import Condition, Constraint, DesignProblem
    >>> problem = DesignProblem("S1", road="B", speed=20.0)
    >>> problem.n_var, problem.network.names
    (6, ('k', 'b', 'c'))
    >>> s1 = layout("S1")
    >>> x = np.concatenate([s1.front.vector, s1.rear.vector])  # Table 3 values
    >>> ev = problem.evaluate(x[None])
    >>> np.round(ev.J, 4), ev.violation
    (array([0.946]), array([0.]))

    Two conditions and a travel constraint, with S1's Table 3 design infeasible:

    >>> problem = DesignProblem("S1", conditions=[Condition("A", 10.0, 0.7, "town"),
    ...                                           Condition("C", 25.0, 0.3)],
    ...                         constraints=[Constraint("travel_max", "<=", 0.01)])
    >>> problem.infeasibility(problem.evaluate(x[None]))
    'no design meets travel_max <= 0.01 m: the closest reached 0.0143 m'
    """

    network: Network
    conditions: tuple
    loads: tuple
    weights: dict
    travel: str
    aggregate: str
    independent: bool
    point: float | None
    constraints: tuple
    bounds: dict
    objectives: tuple
    outputs: tuple
    static_outputs: tuple
    baseline: np.ndarray
    static_baseline: np.ndarray
    xl: np.ndarray
    xu: np.ndarray
    as_bounds: tuple
    shares: np.ndarray
    events: tuple
    rms_outputs: tuple
    event_outputs: tuple

    def __init__(self, network: str | Network = "S1", *, vehicle: HalfCar | None = None,
                 road: Road | str | None = None, speed: float | None = None,
                 conditions: Sequence[Condition] | None = None,
                 loads: Sequence[LoadCase] | None = None, weights: WeightsSpec = Weights(),
                 travel: str = "off", aggregate: str = "mean", independent: bool = False,
                 point: float | None = None, constraints: Sequence[Constraint] | None = None,
                 bounds: Mapping | None = None, objectives: Sequence[str] = (),
                 events: Sequence[EventCase] = ()) -> None:
        net = resolve_layout(network).network
        evs = _events(events)
        conds = _conditions(conditions, road, speed)
        lds = _loads(loads, vehicle)
        evs = _event_windows(evs, lds)
        if len(conds) * len(lds) > MAX_CASES:
            raise InputError(f"{len(conds)} conditions x {len(lds)} loads is "
                             f"{len(conds) * len(lds)} cases; at most MAX_CASES = {MAX_CASES}")
        if travel not in TRAVEL_MODES:
            raise InputError(f"travel must be one of {', '.join(TRAVEL_MODES)}, got {travel!r}")
        if aggregate not in AGGREGATES:
            raise InputError(f"aggregate must be one of {', '.join(AGGREGATES)}, got "
                             f"{aggregate!r}")
        for ld in lds:
            point = check_point(ld.vehicle, point)
        w = weights_mapping(weights, point)
        cons = DEFAULT_CONSTRAINTS if constraints is None else tuple(constraints)
        for c in cons:
            if not isinstance(c, Constraint):
                raise InputTypeError(f"constraints must be Constraint objects, got {c!r}")
        outputs.check([c.output for c in cons], point, what="constraint output")
        objs = outputs.check(tuple(objectives), point, what="objective")
        named = (*w, *objs, *(c.output for c in cons))
        per_load = ("static", "modal")  # follow from the design and the car, not the road
        weighed = next((n for n in w if outputs.REGISTRY[n].kind in per_load), None)
        if weighed is not None:
            kind = outputs.REGISTRY[weighed].kind
            also = " or an objective of a Pareto front" if kind == "static" else ""
            raise InputError(f"{weighed} is a {kind} output (it does not depend on the road): "
                             f"it can be a constraint{also}, not a weight of J")
        dynamic = [n for n in named if outputs.REGISTRY[n].kind not in (*per_load, "event")]
        rms_cols = outputs.RAW + tuple(dict.fromkeys(n for n in dynamic
                                                     if n not in outputs.RAW))
        ev_cols = tuple(dict.fromkeys(n for n in named if outputs.REGISTRY[n].kind == "event"))
        if ev_cols and not evs:
            raise InputError(f"{ev_cols[0]} is an event output, but the problem has no road "
                             "events: give events")
        cols = rms_cols + ev_cols
        static = tuple(dict.fromkeys(n for n in (*objs, *(c.output for c in cons))
                                     if outputs.REGISTRY[n].kind in per_load))
        xl, xu = axle_bounds(net, bounds)
        xl, xu, cons, as_bounds = _bounds_from_constraints(net, xl, xu, cons)
        set_ = object.__setattr__
        for k, v in dict(network=net, conditions=conds, loads=lds, weights=w, travel=travel,
                         aggregate=aggregate, independent=flag("independent", independent),
                         point=point, constraints=cons, bounds=dict(bounds or {}),
                         objectives=objs, outputs=cols, static_outputs=static, xl=xl, xu=xu,
                         as_bounds=as_bounds, events=evs, rms_outputs=rms_cols,
                         event_outputs=ev_cols, shares=_case_shares(conds, lds)).items():
            set_(self, k, v)
        s0 = LAYOUTS["S0"]
        r0 = self._with_events(self._exact_rms(s0.network, s0.front.vector[None],
                                               s0.rear.vector[None]), s0.network,
                               s0.front.vector[None], s0.rear.vector[None])[0]
        r0_rms = r0[:, :len(rms_cols)]
        if not np.all(np.isfinite(r0_rms)):
            bad = [self.case_label(int(k))
                   for k in np.flatnonzero(~np.all(np.isfinite(r0_rms), axis=1))]
            raise InputError("the baseline S0 (Table 3 values, eq 24's denominators) has no "
                             "stationary RMS on this vehicle, so J cannot be normalised: "
                             f"check the vehicle parameters (case {', '.join(bad[:3])})")
        set_(self, "baseline", r0)
        set_(self, "static_baseline", self._static(s0.network, s0.front.vector[None],
                                                   s0.rear.vector[None])[0])

    # -- shape, pymoo style ----------------------------------------------------------------
    @property
    def n_var(self) -> int:
        """Number of variables: the element values, front then rear."""
        return 2 * len(self.network.names)

    dim = n_var

    @property
    def n_ieq_constr(self) -> int:
        """Number of inequality constraints (those not applied as bounds)."""
        return len(self.constraints)

    def case_label(self, k: int) -> str:
        """Return the label ``"condition / load"`` of case ``k`` (for messages).

        Parameters
        ----------
        k : int
            Index of the case (loads outer, conditions inner).

        Returns
        -------
        str
            E.g. ``"B@20 / load 1"``.
        """
        ld, c = self.cases[k]
        return f"{c.label} / {ld.name or 'load ' + str(self.loads.index(ld) + 1)}"

    @property
    def cases(self) -> tuple[tuple[LoadCase, Condition], ...]:
        """Every (load, condition), loads outer: the order of the case axis."""
        return tuple((ld, c) for ld in self.loads for c in self.conditions)

    # -- evaluation --------------------------------------------------------------------------
    def _exact_rms(self, net: Network, fp, rp) -> np.ndarray:
        """Exact RMS (N, n_cases, n_outputs) of designs on every case: per load, one
        batched solve over designs x conditions (:func:`lti.norm.condition_variances`)."""
        fp, rp = np.atleast_2d(fp), np.atleast_2d(rp)
        N, R = fp.shape[0], len(self.conditions)
        cols = self.rms_outputs
        weighted = outputs.needs_weighting(cols, self.point)
        solved = outputs.solved_columns(self.point, weighted)
        roads = [c.road for c in self.conditions]
        speeds = [c.speed for c in self.conditions]
        # every load's models stacked: one batched solve over loads x designs x conditions
        models, delays, ctx = [], [], []
        for ld in self.loads:
            v = ld.vehicle
            groups = design_arrays(v, net, fp, net, rp)
            if weighted:
                groups = [(idx, *append_weighted(A, E, C, D, v, self.point))
                          for idx, A, E, C, D in groups]
            models.append(groups)
            delays.append([c.road.delay(v.wheelbase, c.speed) for c in self.conditions])
            ctx.append(outputs.Context(v, self.point))
        var = np.zeros((len(self.loads), N, R, len(solved)))
        sizes = {g[1].shape[1] for groups in models for g in groups}
        for n_states in sizes:  # designs of equal state size go into one solve
            parts = [(i, g) for i, groups in enumerate(models) for g in groups
                     if g[1].shape[1] == n_states]
            A, E, C, D = (np.concatenate([g[k] for _, g in parts]) for k in range(1, 5))
            tau = np.concatenate([np.broadcast_to(delays[i], (len(g[0]), R))
                                  for i, g in parts])
            v = condition_variances(A, E, C, D, roads, speeds, tau,
                                    independent=self.independent)
            start = 0
            for i, g in parts:
                var[i, g[0]] = v[start:start + len(g[0])]
                start += len(g[0])
        out = np.zeros((N, len(self.loads) * R, len(cols)))
        for i in range(len(self.loads)):
            r = outputs.derive(np.sqrt(var[i]).reshape(N * R, -1), solved, cols, ctx[i])
            out[:, i * R:(i + 1) * R] = r.reshape(N, R, -1)
        return out

    def _static(self, net: Network, fp, rp) -> np.ndarray:
        """Static and modal outputs (N, n_loads, n_static) of designs on every load case (the
        modal ones by one batched eigen-decomposition per load, only when asked for)."""
        fp = np.atleast_2d(fp)
        out = np.zeros((fp.shape[0], len(self.loads), len(self.static_outputs)))
        cols = {kind: [j for j, n in enumerate(self.static_outputs)
                       if outputs.REGISTRY[n].kind == kind] for kind in ("static", "modal")}
        names = {kind: [self.static_outputs[j] for j in c] for kind, c in cols.items()}
        for i, ld in enumerate(self.loads):
            if cols["static"]:
                out[:, i, cols["static"]] = outputs.static_values(names["static"], ld.vehicle,
                                                                  net, fp, net, rp)
            if cols["modal"]:
                out[:, i, cols["modal"]] = outputs.modal_values(
                    names["modal"], body_modes_batch(ld.vehicle, net, fp, net, rp))
        return out

    def split_values(self, X: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Split designs into their front and rear values.

        Parameters
        ----------
        X : array_like, shape (N, 2p) or (2p,)
            Designs, front then rear values (N/m, N s/m, kg).

        Returns
        -------
        front, rear : ndarray, shape (N, p)
            The front and the rear values, in the order of ``network.names``.

        Raises
        ------
        ValueError
            If ``X`` does not have ``n_var`` columns.
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.ndim != 2 or X.shape[1] != self.n_var:
            raise InputError(f"designs must have shape (N, {self.n_var}) (front then rear "
                             f"values of {', '.join(self.network.names)}), got {X.shape}")
        p = len(self.network.names)
        return X[:, :p], X[:, p:]

    def evaluate(self, X: npt.ArrayLike, *, rms: np.ndarray | None = None) -> Evaluation:
        """Evaluate designs in one batch: J, the values on every case and the violations.

        Parameters
        ----------
        X : array_like, shape (N, 2p) or (2p,)
            Designs, front then rear values (N/m, N s/m, kg).
        rms : ndarray, shape (N, n_cases, len(rms_outputs)), optional
            Replaces the exact RMS (e.g. a fluid inerter's statistical linearisation,
            :mod:`nonlinear`); its ``inf`` rows mark failed designs.

        Returns
        -------
        Evaluation
            J, per-case J, terms, values, static values and constraint violations of
            every design.

        Raises
        ------
        ValueError
            If ``X`` does not have ``n_var`` columns.
        """
        fp, rp = self.split_values(X)
        R = self.case_rms(fp, rp) if rms is None else np.asarray(rms, float)
        R = self._with_events(R, self.network, fp, rp)
        return self._assess(R, self._static(self.network, fp, rp))

    def _with_events(self, R: np.ndarray, net: Network, fp, rp) -> np.ndarray:
        """``R`` (N, n_cases, n_rms_outputs) with the event outputs appended: the worst over
        the events of each load case, the same for every condition of that load.

        Each design's grid depends on the design alone (:func:`lti.transient.event_runs`),
        so a design scores the same in any batch."""
        if not self.event_outputs:
            return R
        fp, rp = np.atleast_2d(fp), np.atleast_2d(rp)
        E = np.empty((fp.shape[0], len(self.loads), len(self.event_outputs)))
        weighted = any(_reads_weighted(n) for n in self.event_outputs)
        for i, ld in enumerate(self.loads):
            metrics = [_event_metrics(ld.vehicle, net, fp, rp, e, weighted, self.point)
                       for e in self.events]
            E[:, i] = outputs.event_values(self.event_outputs, metrics)
        E = np.repeat(E, len(self.conditions), axis=1)  # loads outer, conditions inner
        return np.concatenate([R, E], axis=2)

    def case_rms(self, fp: np.ndarray, rp: np.ndarray) -> np.ndarray:
        """Return the stationary RMS of designs on every case.

        Exact (Lyapunov) for ideal elements; a subclass gives another model (the fluid
        inerter's statistical linearisation, :mod:`nonlinear.fluid_tuning`).

        Parameters
        ----------
        fp, rp : ndarray, shape (N, p)
            Front and rear values (N/m, N s/m, kg), in the order of ``network.names``.

        Returns
        -------
        ndarray, shape (N, n_cases, len(rms_outputs))
            RMS of :attr:`rms_outputs`, SI; ``inf`` for a design without a stationary
            response.
        """
        return self._exact_rms(self.network, fp, rp)

    def _assess(self, R: np.ndarray, S: np.ndarray) -> Evaluation:
        N, n_case, p = R.shape
        # every case in one call: each row against S0 on its own case
        base = np.broadcast_to(self.baseline[None], (N, n_case, p)).reshape(-1, p)
        J, pen = (t.reshape(N, n_case) for t in fitness_terms(
            R.reshape(-1, p), base, self.weights, self.travel, self.outputs, self.point))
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
                          G=G, worst=worst_v)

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

    def rms(self, X: npt.ArrayLike) -> np.ndarray:
        """Return the values of :attr:`outputs` on the first case.

        The first case is the only one of a single-condition, single-load problem.

        Parameters
        ----------
        X : array_like, shape (N, 2p) or (2p,)
            Designs, front then rear values (N/m, N s/m, kg).

        Returns
        -------
        ndarray, shape (N, len(outputs))
            SI values.
        """
        return self.evaluate(X).values[:, 0]

    def terms(self, X: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Return the aggregated weighted term and travel penalty of designs; J is their sum.

        Parameters
        ----------
        X : array_like, shape (N, 2p) or (2p,)
            Designs, front then rear values (N/m, N s/m, kg).

        Returns
        -------
        weighted, penalty : ndarray, shape (N,)
            The two terms of J (:func:`lti.fitness.fitness_terms`), aggregated over the
            cases.
        """
        t = self.evaluate(X).terms
        return t[:, 0], t[:, 1]

    def objective_values(self, ev: Evaluation) -> np.ndarray:
        """Return the ``objectives`` of evaluated designs, normalised by S0 (S0 scores 1).

        Each objective is divided by S0's value on its case and aggregated as J is (by the
        shares, or the worst case).

        Parameters
        ----------
        ev : Evaluation
            The evaluation of the designs (:meth:`evaluate`).

        Returns
        -------
        ndarray, shape (N, len(objectives))
            Dimensionless; ``inf`` for a design whose J is not finite.
        """
        cols = []
        for name in self.objectives:
            if name in self.static_outputs:
                i = self.static_outputs.index(name)
                v = ev.static[:, :, i] / self.static_baseline[:, i]
                v = np.repeat(v, len(self.conditions), axis=1)
            else:
                i = self.outputs.index(name)
                v = ev.values[:, :, i] / self.baseline[:, i]
            cols.append(v @ self.shares if self.aggregate == "mean" else v.max(axis=1))
        out = np.column_stack(cols) if cols else np.zeros((ev.J.size, 0))
        out[~np.isfinite(ev.J)] = np.inf
        return out

    def split(self, x: npt.ArrayLike) -> tuple[Strut, Strut]:
        """Return the front and rear struts of one design.

        Parameters
        ----------
        x : array_like, shape (2p,)
            Front then rear values (N/m, N s/m, kg).

        Returns
        -------
        (Strut, Strut)
            The front and rear :class:`~lti.network.Strut`.
        """
        fp, rp = self.split_values(np.asarray(x, dtype=float)[None])
        names = self.network.names
        return (Strut(self.network, dict(zip(names, fp[0]))),
                Strut(self.network, dict(zip(names, rp[0]))))

    def with_network(self, network: str | Network) -> DesignProblem:
        """Return the same problem (cases, objective, constraints) for another network.

        Its element bounds are the defaults: per-element bounds name this network's
        elements.  The constraints applied as bounds become constraints again.

        Parameters
        ----------
        network : str or Network
            A preset name or a network expression.

        Returns
        -------
        DesignProblem
            The new problem.
        """
        return DesignProblem(network, conditions=self.conditions, loads=self.loads,
                             weights=self.weights, travel=self.travel,
                             aggregate=self.aggregate, independent=self.independent,
                             point=self.point,
                             constraints=(*self.as_bounds, *self.constraints),
                             objectives=self.objectives, events=self.events)

    def describe(self) -> dict:
        """Return a JSON-able description of the problem.

        Cars and roads are serialised once, by :meth:`lti.vehicle.HalfCar.as_dict` and
        :meth:`lti.road.Road.as_dict`.

        Returns
        -------
        dict
            Keys ``conditions``, ``loads``, ``weights``, ``travel``, ``aggregate``,
            ``independent``, ``point``, ``constraints`` (as text, those applied as bounds
            first) and, with road events, ``events``.
        """
        return {
            "conditions": [{"road": c.road.as_dict(), "speed": c.speed, "share": c.share,
                            "name": c.name} for c in self.conditions],
            "loads": [{"vehicle": ld.vehicle.as_dict(), "share": ld.share, "name": ld.name}
                      for ld in self.loads],
            "weights": dict(self.weights),
            "travel": self.travel,
            "aggregate": self.aggregate,
            "independent": self.independent,
            "point": self.point,
            "constraints": [str(c) for c in (*self.as_bounds, *self.constraints)],
            **({"events": [e.as_dict() for e in self.events]} if self.events else {}),
        }

    # -- reading a result --------------------------------------------------------------------
    def values_of(self, ev: Evaluation, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Return the values of one output of the problem, and S0's, on every case.

        Parameters
        ----------
        ev : Evaluation
            The evaluation of the designs (:meth:`evaluate`).
        name : str
            A column of :attr:`outputs` or of :attr:`static_outputs`.

        Returns
        -------
        values : ndarray, shape (N, n_cases), or (N, n_loads) for a static output
            The designs' values, SI.
        baseline : ndarray, shape (n_cases,) or (n_loads,)
            S0's values, SI.

        Raises
        ------
        ValueError
            If ``name`` is not one of the problem's outputs.
        """
        if name in self.static_outputs:
            i = self.static_outputs.index(name)
            return ev.static[:, :, i], self.static_baseline[:, i]
        i = self.outputs.index(name)
        return ev.values[:, :, i], self.baseline[:, i]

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

        That is its value, or for ``"S0"`` S0's worst value over the cases (the largest for
        ``<=``, the smallest for ``>=``).

        Parameters
        ----------
        c : Constraint
            A constraint whose output is one of the problem's :attr:`outputs` or
            :attr:`static_outputs`.

        Returns
        -------
        float or ndarray of shape ()
            The limit, SI.

        Raises
        ------
        ValueError
            If ``c`` is an ``"S0"`` constraint on an output the problem does not compute.
        """
        if c.value != "S0":
            return np.asarray(c.value)
        if c.output in self.static_outputs:
            base = self.static_baseline[:, self.static_outputs.index(c.output)]
        else:
            base = self.baseline[:, self.outputs.index(c.output)]
        return base.max() if c.op == "<=" else base.min()

    def infeasibility(self, ev: Evaluation, i: int = 0) -> str:
        """Return one line naming the most violated constraint of design ``i`` and its value.

        Parameters
        ----------
        ev : Evaluation
            The evaluation of the designs (:meth:`evaluate`).
        i : int, default 0
            Index of the design.

        Returns
        -------
        str
            The message (for :class:`Infeasible`).
        """
        if not np.isfinite(ev.violation[i]):
            return "no design with a stationary response was found inside the bounds"
        j = int(np.argmax(ev.G[i]))
        c = self.constraints[j]
        return (f"no design meets {c}: the closest reached "
                f"{_quantity(ev.worst[i, j], c.output, '.4g')}")


@dataclass(frozen=True)
class EventCase:
    """A discrete road event (:mod:`lti.events`) passed at a speed.

    Parameters
    ----------
    event : lti.events.RoadEvent
        The event (a bump, a pothole, a measured profile ...).
    speed : float
        m/s.
    name : str, default ""
        A label for reports and messages.
    duration : float, optional
        The measurement period of every design's metrics, from the front wheel meeting
        the event, s.  By default the problem sets it to
        :func:`lti.transient.measurement_period` (until S0, Table 3 values, has decayed),
        the largest over the load cases: what ``halfcar event`` uses.  One window for
        every design, so that a design's metrics never depend on the other designs of a
        batch; a slower design is judged over the same window (its settling time is
        ``inf`` if it has not settled by then).
    """

    event: RoadEvent
    speed: float
    name: str = ""
    duration: float | None = None

    def __post_init__(self) -> None:
        from .events import RoadEvent  # lazy: events only when a problem has them

        if not isinstance(self.event, RoadEvent):
            raise InputTypeError(f"event must be a road event of lti.events, got {self.event!r}"
                            [:200])
        object.__setattr__(self, "speed", check_speed(self.speed))
        if self.duration is not None:
            object.__setattr__(self, "duration", positive_finite("duration", self.duration))

    def as_dict(self) -> dict:
        """Return a JSON-able description (event kind and fields, speed m/s, window s).

        Returns
        -------
        dict
            Keys ``event`` (``kind`` and the event's fields; a measured profile by its
            source, row count and SHA-256), ``speed``, ``name`` and ``duration``.
        """
        from .events import MeasuredProfile  # lazy: as above

        e = self.event
        if isinstance(e, MeasuredProfile):
            import hashlib  # lazy: only for measured profiles

            digest = hashlib.sha256(np.ascontiguousarray(e.distance, float).tobytes()
                                    + np.ascontiguousarray(e.height, float).tobytes())
            event = {"kind": "profile", "source": e.source, "rows": int(e.distance.size),
                     "sha256": digest.hexdigest()}
        else:
            event = {"kind": type(e).__name__.lower(),
                     # every event but a measured profile is a dataclass
                     **{f.name: getattr(e, f.name)
                        for f in fields(e)}}  # type: ignore[arg-type]
        return {"event": event, "speed": self.speed, "name": self.name,
                "duration": self.duration}


def _event_windows(events: tuple, loads: tuple) -> tuple:
    """``events`` with every missing duration set to the measurement period
    (:func:`lti.transient.measurement_period`: S0's decay on this car), the largest over
    the load cases."""
    if all(e.duration is not None for e in events):
        return events
    from .transient import measurement_period  # lazy: events only when a problem has them

    return tuple(e if e.duration is not None else
                 replace(e, duration=max(measurement_period(ld.vehicle, e.event, e.speed)
                                         for ld in loads)) for e in events)


def _reads_weighted(name: str) -> bool:
    """Whether an event output reads a weighted acceleration."""
    return any(outputs.REGISTRY[m].kind == "weighted" for m in outputs.REGISTRY[name].needs)


def _event_metrics(vehicle, net, fp, rp, case: EventCase, weighted: bool, point):
    """The metrics of designs on one event over its window, each on its own grid: the one
    computation of ``halfcar event`` (:func:`lti.transient.event_runs`)."""
    # lazy: the transient and its metrics load only for problems with road events
    from .event_metrics import runs_metrics
    from .transient import event_runs  # lazy: as above

    assert case.duration is not None  # the problem sets every window (_event_windows)
    runs = event_runs(vehicle, net, fp, net, rp, case.event, case.speed,
                      window=case.duration, duration=case.duration, weighted=weighted,
                      point=point)
    return runs_metrics(runs, vehicle)


def _events(events) -> tuple:
    if isinstance(events, (str, bytes)) or not isinstance(events, Sequence):
        raise InputTypeError(f"events must be a sequence of EventCase, got {events!r}"[:200])
    for e in events:
        if not isinstance(e, EventCase):
            raise InputTypeError(f"events must hold EventCase objects, got {e!r}"[:200])
    return tuple(events)


def _conditions(conditions, road, speed) -> tuple:
    if conditions is None:
        return (Condition(Road.iso(DEFAULT_ROAD) if road is None else road,
                          DEFAULT_SPEED if speed is None else speed),)
    if road is not None or speed is not None:
        raise InputError("give conditions, or road and speed, not both")
    if isinstance(conditions, (str, bytes)) or not isinstance(conditions, Sequence):
        raise InputTypeError(f"conditions must be a sequence of Condition, got {conditions!r}")
    conds = tuple(conditions)
    if not conds:
        raise InputError("conditions must not be empty")
    for c in conds:
        if not isinstance(c, Condition):
            raise InputTypeError(f"conditions must hold Condition objects, got {c!r}")
    return conds


def _loads(loads, vehicle) -> tuple:
    if loads is None:
        return (LoadCase(HalfCar() if vehicle is None else vehicle),)
    if vehicle is not None:
        raise InputError("give loads, or vehicle, not both")
    if isinstance(loads, (str, bytes)) or not isinstance(loads, Sequence):
        raise InputTypeError(f"loads must be a sequence of LoadCase, got {loads!r}")
    lds = tuple(loads)
    if not lds:
        raise InputError("loads must not be empty")
    for ld in lds:
        if not isinstance(ld, LoadCase):
            raise InputTypeError(f"loads must hold LoadCase objects, got {ld!r}")
    return lds


def _case_shares(conds, lds) -> np.ndarray:
    """Shares of every (load, condition), loads outer, normalised to sum 1."""
    c = np.array([x.share for x in conds])
    ld = np.array([x.share for x in lds])
    w = np.outer(ld / ld.sum(), c / c.sum()).ravel()
    return w if len(w) > 1 else np.ones(1)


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
    s = static_response(problem.loads[load].vehicle, *problem.split(x))
    return {name: dict(zip(AXLES, (float(v) for v in getattr(s, field))))
            for name, field in (("static_stiffness", "stiffness"), ("sag", "sag"),
                                ("ride_omega", "omega"))}
