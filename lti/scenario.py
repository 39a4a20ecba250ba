"""The scenario: where and how the car is used, and how its cases combine.

A :class:`Scenario` is the one way every verb (:func:`lti.evaluate`, :func:`lti.optimize`,
:func:`lti.catalogue`, :func:`lti.pareto`, :func:`lti.sweep`, :func:`lti.event`) takes
the conditions of use:

* the operating conditions (:class:`Condition`: a road at a speed, with a share);
* the load cases (:class:`LoadCase`: a vehicle, with a share);
* the road events (:class:`EventCase`: a bump, a pothole ... at a speed);
* the aggregate rule over the cases (``"mean"`` by the shares, or ``"max"``), the road
  input model (wheelbase delay, or independent wheel inputs) and the body point whose
  ISO 2631-1 weighted acceleration is reported (``point``, m ahead of the CG).

``Scenario(road="A", speed=10.0)`` is the paper's case on the paper's car (Table 2);
:meth:`Scenario.from_profile` builds the general one from a profile text
(``"B@13.9:0.4,B@22.2:0.3,A@33.3:0.3"``) or a TOML profile file (:mod:`lti.profile`).
The cases are loads outer, conditions inner; road events belong to every load case.

Examples
--------
>>> from lti.scenario import Scenario
>>> s = Scenario(road="B", speed=20.0)
>>> s
Scenario(road='B', speed=20.0)
>>> p = Scenario.from_profile("A@10:0.7,C@25:0.3")
>>> p.n_cases, p.shares.tolist(), p.case_label(1)
(2, [0.7, 0.3], 'C@25 / load 1')
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from .cases import Condition, EventCase, LoadCase
from .coherence import Coherence
from .comfort import check_point
from .errors import InputError, InputTypeError
from .norm import as_road, flag
from .road import Road, check_speed
from .vehicle import HalfCar

if TYPE_CHECKING:  # pragma: no cover - for type checkers only (events load lazily)
    pass

__all__ = ["Scenario", "AGGREGATES", "MAX_CASES", "MAX_SWEEP_ROWS", "DEFAULT_ROAD",
           "DEFAULT_SPEED", "single_case"]

#: How the cases are combined.
AGGREGATES = ("mean", "max")
#: Most cases (conditions x loads) of one scenario.
MAX_CASES = 1000
#: Most (road, speed) rows of one grid scenario (:meth:`Scenario.grid`, a sweep: one design,
#: one batched solve).
MAX_SWEEP_ROWS = 20_000
#: The cache key under which a grid scenario keeps its roads and speeds.
_GRID = ("grid",)
#: The single case when neither a road nor conditions are given: ISO 8608 grade A at
#: 10 m/s.
DEFAULT_ROAD, DEFAULT_SPEED = "A", 10.0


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
    kinds = [ld.vehicle.kind for ld in lds]
    if len(set(kinds)) > 1:
        raise InputError(f"loads must all be one vehicle model, got a {kinds[0]} car and a "
                         f"{next(k for k in kinds if k != kinds[0])} car")
    return lds


def _case_shares(conds, lds) -> np.ndarray:
    """Shares of every (load, condition), loads outer, normalised to sum 1."""
    c = np.array([x.share for x in conds])
    ld = np.array([x.share for x in lds])
    w = np.outer(ld / ld.sum(), c / c.sum()).ravel()
    return w if len(w) > 1 else np.ones(1)


@dataclass(frozen=True, init=False, repr=False)
class Scenario:
    """Where and how the car is used: conditions x load cases, road events, the rules.

    Parameters
    ----------
    road : Road or str, optional
        The road of a single condition: a road or an ISO 8608 grade ``"A"``-``"H"``
        (default :data:`DEFAULT_ROAD`, grade A).
    speed : float, optional
        The speed of that condition, m/s (default :data:`DEFAULT_SPEED`, 10 m/s).
    vehicle : HalfCar, optional
        The vehicle of a single load case (default the paper's Table 2 car).
    conditions : sequence of Condition, optional
        The operating profile, instead of ``road`` and ``speed``.
    loads : sequence of LoadCase, optional
        The load cases, instead of ``vehicle``.
    events : sequence of EventCase, default ()
        Discrete road events.  A missing duration is set to the measurement period
        (:func:`lti.transient.measurement_period`, S0's decay on the car), the largest
        over the load cases.
    aggregate : {"mean", "max"}, default "mean"
        How a result combines over the cases: the share-weighted mean or the worst case.
    independent : bool, default False
        Independent front and rear road inputs instead of the wheelbase delay.
    point : float, optional
        A body point, m ahead of the CG (between the axles of every load case), whose
        ISO 2631-1 weighted acceleration ``point_acc_wk`` is reported.
    coherence : Coherence or str, optional
        A full car's left-right road coherence (:class:`lti.coherence.Coherence`, or its
        text for :meth:`~lti.coherence.Coherence.parse`: ``"identical"``,
        ``"independent"``, ``"isotropic"``, a number in [-1, 1]); default
        :data:`lti.coherence.DEFAULT` on a full car.  A half or a quarter car has one
        track: refused there.

    Attributes
    ----------
    conditions, loads, events : tuple
        As given (events with their windows, s).
    shares : ndarray, shape (n_cases,)
        The share of every case (loads outer, conditions inner), summing to 1.

    Raises
    ------
    TypeError
        For an argument of the wrong kind.
    ValueError
        For a bad value, both ``conditions`` and ``road``/``speed`` (or ``loads`` and
        ``vehicle``), more than :data:`MAX_CASES` cases, or a point off the wheelbase.
    """

    conditions: tuple
    loads: tuple
    events: tuple
    aggregate: str
    independent: bool
    point: float | None
    coherence: Coherence | None
    _cache: dict = field(compare=False)

    def __init__(self, road: Road | str | None = None, speed: float | None = None, *,
                 vehicle: HalfCar | None = None, conditions: Sequence[Condition] | None = None,
                 loads: Sequence[LoadCase] | None = None, events: Sequence[EventCase] = (),
                 aggregate: str = "mean", independent: bool = False,
                 point: float | None = None,
                 coherence: Coherence | str | None = None) -> None:
        conds = _conditions(conditions, road, speed)
        lds = _loads(loads, vehicle)
        if len(conds) * len(lds) > MAX_CASES:
            raise InputError(f"{len(conds)} conditions x {len(lds)} loads is "
                             f"{len(conds) * len(lds)} cases; at most MAX_CASES = {MAX_CASES}")
        if aggregate not in AGGREGATES:
            raise InputError(f"aggregate must be one of {', '.join(AGGREGATES)}, got "
                             f"{aggregate!r}")
        for ld in lds:
            point = check_point(ld.vehicle, point)
        if flag("independent", independent) and lds[0].vehicle.kind == "quarter":
            raise InputError("independent=True is the half car's choice of road inputs (front "
                             "and rear); a quarter car has one: leave it out")
        if lds[0].vehicle.kind == "full":
            coherence = Coherence.parse(coherence)
        elif coherence is not None:
            raise InputError(f"coherence is the left and the right track's, a full car's; a "
                             f"{lds[0].vehicle.kind} car runs on one track: leave it out, "
                             f"got {str(coherence)[:40]!r}")
        evs = _event_windows(_events(events), lds)
        for k, v in dict(conditions=conds, loads=lds, events=evs, aggregate=aggregate,
                         independent=flag("independent", independent), point=point,
                         coherence=coherence, _cache={}).items():
            object.__setattr__(self, k, v)

    @classmethod
    def from_profile(cls, profile: str | os.PathLike, *, vehicle: HalfCar | None = None,
                     n1: float | None = None, **options: Any) -> Scenario:
        """The scenario of an operating profile: a profile text or a TOML profile file.

        Parameters
        ----------
        profile : str or os.PathLike
            ``"ROAD@SPEED[:SHARE],..."`` (:func:`lti.profile.parse_profile`: an ISO 8608
            grade or a roughness in m^3, a speed in m/s or with a unit, a share), or the
            path of a ``.toml`` profile (:func:`lti.profile.read_profile`: conditions and
            optionally load cases).
        vehicle : HalfCar, optional
            The car (default Table 2's); a file's ``[[load]]`` tables change it.
        n1 : float, optional
            The road filter's cut-off spatial frequency, cycle/m (default
            :data:`lti.road.DEFAULT_N1`).
        **options : dict, optional
            ``events``, ``aggregate``, ``independent``, ``point`` as for
            :class:`Scenario`; ``loads`` (instead of ``vehicle``) for a profile text.

        Returns
        -------
        Scenario

        Raises
        ------
        ValueError
            For a malformed profile (the message names the item or the file's table and
            key).
        """
        from .profile import parse_profile, read_profile  # lazy: only for profiles
        from .road import DEFAULT_N1  # lazy: as above

        n1 = DEFAULT_N1 if n1 is None else n1
        car = HalfCar() if vehicle is None else vehicle
        if isinstance(profile, os.PathLike) or str(profile).strip().lower().endswith(".toml"):
            conds, lds = read_profile(profile, car, n1=n1)
            if lds and "loads" in options:
                raise InputError("give the load cases as [[load]] tables in the profile file "
                                 "or as loads, not both")
            if not conds:
                conds = (Condition(Road.iso(DEFAULT_ROAD, n1=n1), DEFAULT_SPEED),)
            return cls(conditions=conds, **({"loads": lds} if lds else
                                            {"loads": options.pop("loads", None) or
                                             (LoadCase(car),)}), **options)
        conds = parse_profile(str(profile), n1)
        loads = options.pop("loads", None) or (LoadCase(car),)
        return cls(conditions=conds, loads=loads, **options)

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes : dict, optional
            New values of fields: ``conditions``, ``loads``, ``events``, ``aggregate``,
            ``independent``, ``point``, ``coherence`` (as :class:`Scenario` takes them).

        Returns
        -------
        Scenario
            Validated again.
        """
        kw = {f.name: getattr(self, f.name) for f in fields(self) if not f.name.startswith("_")}
        unknown = sorted(set(changes) - set(kw))
        if unknown:
            raise InputError(f"Scenario has no field {unknown[0]!r}; fields: {', '.join(kw)}")
        kw.update(changes)
        return Scenario(**kw)

    # -- the cases ---------------------------------------------------------------------
    @property
    def cases(self) -> tuple[tuple[LoadCase, Condition], ...]:
        """Every (load, condition), loads outer: the order of the case axis."""
        return tuple((ld, c) for ld in self.loads for c in self.conditions)

    @property
    def n_cases(self) -> int:
        """Number of cases (conditions x loads)."""
        return len(self.conditions) * len(self.loads)

    @property
    def shares(self) -> np.ndarray:
        """Share of every case, loads outer, summing to 1, shape ``(n_cases,)``."""
        return _case_shares(self.conditions, self.loads)

    @property
    def single(self) -> bool:
        """One condition and one load case."""
        return self.n_cases == 1

    @property
    def vehicle(self) -> HalfCar:
        """The vehicle of the first load case (the only one of a single-load scenario)."""
        return self.loads[0].vehicle

    @property
    def car(self) -> str:
        """The vehicle model of every load (its ``kind``: half, quarter or full)."""
        return self.loads[0].vehicle.kind

    @property
    def seat(self) -> bool:
        """Whether every load's car has a seat (the seat outputs exist only then).

        The seat outputs are :data:`lti.outputs.SEAT` (``seat_acc``, ``seat_value`` ...).
        """
        return all(ld.vehicle.seat is not None for ld in self.loads)

    def case_label(self, k: int) -> str:
        """The label ``"condition / load"`` of case ``k`` (for messages).

        Parameters
        ----------
        k : int
            Index of the case (loads outer, conditions inner; :attr:`cases`).

        Returns
        -------
        str
            E.g. ``"B@20 / load 1"``: the condition's label and the load case's name (or
            ``load i``).
        """
        ld, c = self.cases[k]
        return f"{c.label} / {ld.name or 'load ' + str(self.loads.index(ld) + 1)}"

    def cached(self, key: tuple, compute: Callable[[], Any]) -> Any:
        """``compute()``, computed once per ``key`` for this scenario (S0's baseline).

        Parameters
        ----------
        key : tuple
            What is computed (hashable); the same key gives the first value again.
        compute : callable
            Called without arguments, the first time only.

        Returns
        -------
        object
            What ``compute()`` returned for this key.
        """
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    # -- rendering ---------------------------------------------------------------------
    def to_dict(self) -> dict:
        """A JSON-able description (cars and roads by their ``as_dict``).

        Returns
        -------
        dict
            Keys ``conditions``, ``loads``, ``aggregate``, ``independent``, ``point`` and,
            with road events, ``events``.
        """
        return {
            "conditions": [{"road": c.road.as_dict(), "speed": c.speed, "share": c.share,
                            "name": c.name} for c in self.conditions],
            "loads": [{"vehicle": ld.vehicle.as_dict(), "share": ld.share, "name": ld.name}
                      for ld in self.loads],
            "aggregate": self.aggregate,
            "independent": self.independent,
            "point": self.point,
            **({"coherence": str(self.coherence)} if self.coherence is not None else {}),
            **({"events": [e.as_dict() for e in self.events]} if self.events else {}),
        }

    def __repr__(self) -> str:
        extra = "".join(f", {k}={getattr(self, k)!r}" for k, d in
                        (("independent", False), ("point", None)) if getattr(self, k) != d)
        if self.coherence is not None:
            extra += f", coherence={str(self.coherence)!r}"
        if self.events:
            extra += f", events=<{len(self.events)} events>"
        if self.single:
            c, ld = self.conditions[0], self.loads[0]
            car = "" if ld.vehicle == HalfCar() else \
                f", vehicle=<{type(ld.vehicle).__name__}>"
            road = c.road.name or c.road.gq0
            return f"Scenario(road={road!r}, speed={c.speed!r}{car}{extra})"
        return (f"<Scenario: {len(self.conditions)} conditions x {len(self.loads)} loads, "
                f"aggregate={self.aggregate!r}{extra}>")

    @classmethod
    def grid(cls, roads: Sequence[Road | str], speeds: Sequence[float], *,
             vehicle: HalfCar | None = None, independent: bool = False,
             point: float | None = None,
             coherence: Coherence | str | None = None) -> Scenario:
        """A sweep's scenario: every road at every speed (roads outer), one load case.

        Its roads and speeds are :func:`lti.sweep.grid_axes`; :func:`lti.sweep.sweep` solves
        it in one batched solve.  A grid may hold more than :data:`MAX_CASES` conditions (up
        to :data:`MAX_SWEEP_ROWS`: one design, one batched solve).

        Parameters
        ----------
        roads : sequence of Road or str
            Roads, or ISO 8608 grades ``"A"``-``"H"``; not empty.
        speeds : sequence of float
            Speeds, m/s, each positive and finite; not empty.
        vehicle : HalfCar, optional
            The car (default Table 2's).
        independent : bool, default False
            Independent front and rear road inputs instead of the wheelbase delay.
        point : float, optional
            A body point, m ahead of the CG, for ``point_acc_wk``.
        coherence : Coherence or str, optional
            A full car's road coherence (as :class:`Scenario`).

        Returns
        -------
        Scenario
            ``len(roads) * len(speeds)`` conditions of share 1.

        Raises
        ------
        TypeError
            If ``roads`` or ``speeds`` is text or not a sequence.
        ValueError
            If either is empty, a speed is not positive and finite, or the grid has more
            than ``MAX_SWEEP_ROWS`` rows.

        Examples
        --------
        >>> g = Scenario.grid(["A", "C"], [10.0, 20.0, 30.0])
        >>> g.n_cases, g.case_label(4)
        (6, 'C@20 / load 1')
        """
        axes: list[list] = []  # the roads, then the speeds
        for name, seq, what in (("roads", roads, "roads or ISO 8608 grades"),
                                ("speeds", speeds, "numbers (m/s)")):
            if isinstance(seq, (str, bytes)) or not hasattr(seq, "__iter__"):
                raise InputTypeError(f"{name} must be a sequence of {what}, got {seq!r}"[:200])
            axes.append(list(seq))
            if not axes[-1]:
                raise InputError(f"{name} must not be empty")
        if len(axes[0]) * len(axes[1]) > MAX_SWEEP_ROWS:
            raise InputError(f"the sweep has {len(axes[0]) * len(axes[1])} rows; at most "
                             f"MAX_SWEEP_ROWS = {MAX_SWEEP_ROWS}")
        grades = tuple(as_road(r) for r in axes[0])
        speeds = tuple(check_speed(u) for u in axes[1])
        s = cls(grades[0], speeds[0], vehicle=vehicle, independent=independent, point=point,
                coherence=coherence)
        object.__setattr__(s, "conditions", tuple(Condition(r, u) for r in grades
                                                  for u in speeds))  # past MAX_CASES: above
        s.cached(_GRID, lambda: (grades, speeds))
        return s

    def grid_axes(self) -> tuple[tuple[Road, ...], tuple[float, ...]] | None:
        """The roads and speeds of a grid scenario (:meth:`grid`), roads outer.

        Returns
        -------
        tuple of (tuple of Road, tuple of float) or None
            The roads and the speeds, m/s; None for a scenario that is not a grid.
        """
        return self.cached(_GRID, lambda: None)


def single_case(scenario: Scenario | None, who: str) -> Scenario:
    """The scenario of a verb that takes one road at one speed on one car, without events.

    Parameters
    ----------
    scenario : Scenario or None
        The scenario (None: ``Scenario()``).
    who : str
        The verb, named in the message.

    Returns
    -------
    Scenario
        ``scenario``, checked.

    Raises
    ------
    TypeError
        If ``scenario`` is not a Scenario.
    ValueError
        For several cases (conditions x loads) or road events.
    """
    scen = Scenario() if scenario is None else scenario
    if not isinstance(scen, Scenario):
        raise InputTypeError(f"scenario must be a Scenario, got {type(scen).__name__}")
    if not scen.single or scen.events:
        raise InputError(f"{who} takes one road at one speed on one car, without road events; "
                         f"the scenario has {scen.n_cases} cases and {len(scen.events)} events")
    return scen
