"""The assessment of one design whose inerters are fluid inerters (`halfcar check` with them).

:func:`evaluate_fluid` is :func:`lti.assessment.evaluate` with the fluid inerters replaced
by their statistical (Gaussian-closure) linearisation (:mod:`nonlinear.linearise`, with the
simulator's friction regularisation, so that the figures predict ``halfcar simulate``):

* on one road and speed, the design is linearised once
  (:func:`~nonlinear.linearise.linearise`) and the linearised design, each inerter with
  its equivalent damper in parallel (:func:`~nonlinear.linearise.equivalent_struts`), is
  an ordinary linear strut:
  every output, J, the statics and the modes come from the same exact solver as without
  fluid inerters, and :attr:`FluidAssessment.linearisation` holds the devices' results;
* on an operating profile, every case is linearised on its own road and speed inside
  :class:`~nonlinear.fluid_tuning.LinearisedProblem` (the problem the fluid-aware tuning
  minimises); the statics and modes are those of the design with ideal inerters.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

from lti.assessment import Assessment, evaluate
from lti.fitness import WeightsSpec
from lti.network import Strut
from lti.norm import UnstableDesignError, as_road, flag
from lti.presets import Layout, resolve_design
from lti.problem import Constraint
from lti.road import Road, check_speed
from lti.scenario import DEFAULT_ROAD, DEFAULT_SPEED, Condition, EventCase, LoadCase
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_VEPS
from .fluid_tuning import LinearisedProblem
from .linearise import FluidFromB, FluidSpec, Linearised, equivalent_struts, linearise

__all__ = ["FluidAssessment", "evaluate_fluid"]


@dataclass(frozen=True, repr=False)
class FluidAssessment(Assessment):
    """:class:`lti.assessment.Assessment` of a design with fluid inerters.

    ``front`` and ``rear`` are the design as given (its inerters' ``b``); the values are
    those of the linearised design.  Built by :func:`evaluate_fluid`.

    Attributes
    ----------
    front, rear : Strut
        The design as given (ideal-inerter struts, not the linearised ones).
    J : float
        The objective aggregated over the cases (share-weighted mean or worst case), each
        case normalised by S0 on that case (S0 = 1).
    weighted_term, travel_penalty : float
        J's terms, aggregated as J is; ``J = weighted_term + travel_penalty``.
    cases : tuple of CaseResult
        Every case, loads outer, conditions inner (one for a single road and speed).
    loads : tuple of LoadResult
        Static quantities and modes on each load case.
    constraints : tuple of ConstraintStatus
        The status of every constraint asked for (reported, not enforced).
    events : tuple of EventCase
        The road events (each with its time window set), empty without.
    event_values, event_baseline : Mapping[str, float]
        Every event output of the design and of S0: the worst over the events and the
        load cases (SI); empty without events.
    problem : DesignProblem
        The problem the design was evaluated on (cases, objective, S0 baseline).
    evaluation : Evaluation
        The problem's evaluation of the design (a batch of one), which the fields above
        name.
    linearisation : Linearised or None
        The linearisation on the single road and speed (per device: ``c_eq``, ``sigma_v``,
        the friction indicators; iterations and residual); None for a profile, whose cases
        are linearised one by one inside the problem.
    veps : float or None
        Friction regularisation of the closure, m/s (None: the ideal ``f0 sgn v``).
    """

    linearisation: Linearised | None = None
    veps: float | None = DEFAULT_VEPS

    def __repr__(self) -> str:
        lines = [super().__repr__()]
        lin = self.linearisation
        if lin is None:
            lines.append("  fluid inerters: linearised on each case of the profile")
        else:
            lines.append(f"  fluid inerters (statistical linearisation, {lin.iterations} "
                         "iterations): " + "; ".join(
                             f"{ax} {nm} c_eq {lin.c_eq[k]:.4g} N s/m, sigma_v "
                             f"{lin.sigma_v[k]:.4g} m/s" for k, (ax, nm) in
                             enumerate(lin.devices)))
            lines += [f"  warning: {w}" for w in lin.warnings]
        return "\n".join(lines)


def evaluate_fluid(front: str | Layout | Strut, rear: Strut | None = None,
                   fluid: FluidSpec = FluidFromB(), *, vehicle: HalfCar | None = None,
                   road: Road | str | None = None, speed: float | None = None,
                   conditions: Sequence[Condition] | None = None,
                   loads: Sequence[LoadCase] | None = None, weights: WeightsSpec = "eq24",
                   travel: str = "off", point: float | None = None, independent: bool = False,
                   constraints: Sequence[Constraint] | None = None,
                   events: Sequence[EventCase] = (), aggregate: str = "mean",
                   veps: float | None = DEFAULT_VEPS) -> FluidAssessment:
    """Assess one design with its inerters as fluid inerters (statistical linearisation).

    On a single road and speed the design is linearised once and the linearised design
    (:func:`~nonlinear.linearise.equivalent_struts`) is assessed exactly; on an operating
    profile every case is linearised on its own road and speed
    (:class:`~nonlinear.fluid_tuning.LinearisedProblem`).

    Parameters
    ----------
    front : str, Layout or Strut
        A preset name (``"S1"``) or the front strut, as for :func:`lti.assessment.evaluate`.
    rear : Strut, optional
        The rear strut (required with a Strut front, not allowed with a preset name).
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters (:data:`nonlinear.linearise.FluidSpec`); default
        eqs 14 and 21 from each inerter's own ``b``, f0 = 30 N.  A :class:`FluidFromB` is
        resolved per design (:func:`~nonlinear.fluid_inerter.fluid_for`) on a single case.
    vehicle : HalfCar, optional
        The car of a single case (default Table 2's).
    road : Road or str, optional
        The road of a single case: a Road or an ISO 8608 grade (default ``"A"``).
    speed : float, optional
        The speed of a single case, m/s (default 10).
    conditions : sequence of Condition, optional
        An operating profile's roads and speeds, instead of ``road`` and ``speed``.
    loads : sequence of LoadCase, optional
        An operating profile's load cases, instead of ``vehicle``.
    weights : Weights, mapping of output -> weight, or "eq24" / "comfort"
        The objective (:func:`lti.fitness.weights_mapping`).
    travel : {"off", "penalty"}
        The travel condition of :mod:`lti.fitness`.
    point : float, optional
        Body point ``point`` m ahead of the CG whose Wk-weighted acceleration is added.
    independent : bool, default False
        Independent front and rear road inputs instead of the wheelbase delay.
    constraints : sequence of Constraint, optional
        Reported, not enforced; default :data:`lti.problem.DEFAULT_CONSTRAINTS`.
    events : sequence of EventCase, default ()
        Road events whose outputs are added (the worst over them); only on a single case
        (the events are run on the linearised design).
    aggregate : {"mean", "max"}
        J over the cases: the share-weighted mean or the worst case.
    veps : float or None
        Friction regularisation of the closure, m/s (default the simulator's,
        :data:`~nonlinear.fluid_inerter.DEFAULT_VEPS`); None for the ideal ``f0 sgn v``.

    Returns
    -------
    FluidAssessment
        The assessment of the linearised design, with the design as given and, on a
        single case, the linearisation.

    Raises
    ------
    TypeError, ValueError
        As :func:`lti.assessment.evaluate`; ValueError also for road events on a profile.
    LinearisationError
        If the single case's linearisation does not converge (a ValueError).
    UnstableDesignError
        If the (linearised) design has no stationary response on some case.

    Examples
    --------
    >>> from nonlinear.fluid_assessment import evaluate_fluid
    >>> a = evaluate_fluid("S1", road="A", speed=10.0)
    >>> round(a.J, 4)  # 0.9602 with ideal inerters
    0.9418
    >>> a.linearisation.devices
    (('front', 'b'), ('rear', 'b'))
    """
    front_s, rear_s = resolve_design(front, rear)
    kw: dict = dict(weights=weights, travel=travel, point=point, independent=independent,
                    constraints=constraints, events=events)
    if conditions is None and loads is None:
        car = LoadCase(HalfCar() if vehicle is None else vehicle).vehicle
        spec = fluid.for_design(front_s, rear_s) if isinstance(fluid, FluidFromB) else fluid
        lin = linearise(car, front_s, rear_s, spec,
                        as_road(DEFAULT_ROAD if road is None else road),
                        check_speed(DEFAULT_SPEED if speed is None else speed),
                        independent=flag("independent", independent), veps=veps)
        eqf, eqr = equivalent_struts(front_s, rear_s, lin.devices, lin.c_eq)
        a = evaluate(eqf, eqr, vehicle=vehicle, road=road, speed=speed, **kw)
    else:
        factory = functools.partial(LinearisedProblem, fluid=fluid, veps=veps)
        try:
            a = evaluate(front_s, rear_s, conditions=conditions, loads=loads,
                         aggregate=aggregate, vehicle=vehicle, road=road, speed=speed,
                         problem_factory=factory, **kw)
        except UnstableDesignError as e:
            raise UnstableDesignError(f"{e} (or its linearisation failed there)") from None
        lin = None
    given: Mapping = {f.name: getattr(a, f.name) for f in fields(Assessment)}
    return FluidAssessment(**{**given, "front": front_s, "rear": rear_s}, linearisation=lin,
                           veps=veps)
