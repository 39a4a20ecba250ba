"""The assessment of one design whose inerters are fluid inerters (``halfcar check`` with them).

:func:`evaluate_fluid` is :func:`lti.assessment.evaluate` with the fluid inerters replaced
by their statistical (Gaussian-closure) linearisation (:mod:`nonlinear.linearise`, with the
simulator's friction regularisation, so that the figures predict ``halfcar simulate``):

* on one road and speed, the design is linearised once
  (:func:`~nonlinear.linearise.linearise`) and the linearised design, each inerter with
  its equivalent damper in parallel (:func:`~nonlinear.linearise.equivalent_suspension`), is
  an ordinary linear strut: every output, J, the statics, the modes and the road events
  come from the same exact solver as without fluid inerters, and
  :attr:`FluidAssessment.linearisation` holds the devices' results;
* on an operating profile, every case is linearised on its own road and speed by the
  model strategy :class:`~nonlinear.fluid_tuning.LinearisedFluid` (the one the fluid-aware
  tuning minimises): ``evaluate(..., model=LinearisedFluid(fluid, veps))``; the statics and
  modes are those of the design with ideal inerters.

Ideal and fluid inerters side by side:

>>> from lti.scenario import Scenario
>>> from lti.assessment import evaluate
>>> from nonlinear.fluid_assessment import evaluate_fluid
>>> road = Scenario(road="A", speed=10.0)
>>> round(evaluate("S1", road).J, 4), round(evaluate_fluid("S1", road).J, 4)
(0.9602, 0.9418)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

from lti.assessment import Assessment, evaluate
from lti.errors import InputTypeError
from lti.fitness import Objective, WeightsSpec
from lti.norm import UnstableDesignError, diagnose
from lti.problem import Constraint
from lti.scenario import Scenario
from lti.suspension import Suspension, as_suspension

from .fluid_inerter import DEFAULT_F0, DEFAULT_VEPS
from .linearise import FluidFromB, FluidSpec, Linearised, equivalent_suspension, linearise

__all__ = ["FluidAssessment", "evaluate_fluid", "fluid_text", "fluid_source"]


def fluid_text(fluid: FluidSpec) -> str:
    """A fluid spec as the command line takes it: ``"geometry"``, ``"c1=1000,f0=20"`` ...

    Parameters
    ----------
    fluid : FluidSpec
        The devices' parameters.

    Returns
    -------
    str
        ``"geometry"`` or ``"table4"``, or the values given (``"c1=1000,f0=20"``);
        ``"given"`` for a spec that is not a :class:`~nonlinear.linearise.FluidFromB`.
    """
    if not isinstance(fluid, FluidFromB):
        return "given"
    vals = [f"{k}={v:.12g}" for k, v in (("c1", fluid.c1), ("c2", fluid.c2),
                                          ("f0", None if fluid.f0 == DEFAULT_F0 else fluid.f0))
            if v is not None]
    if not vals:
        return fluid.mode
    return ",".join(vals if fluid.mode == "geometry" else [fluid.mode, *vals])


def fluid_source(text: str) -> str:
    """Where the devices' parameters come from, in a few words.

    Parameters
    ----------
    text : str
        The spec as the command line gives it (:func:`fluid_text`).

    Returns
    -------
    str
    """
    t = text.strip()
    if t == "geometry":
        return "geometry: eqs 14 and 21 from each inerter's b, f0 = 30 N"
    if t == "table4":
        return "table4: the nearest row of the paper's Table 4"
    if t == "given":
        return "given: each device's parameters as given"
    return f"{t}; the names not given from the geometry"


@dataclass(frozen=True, repr=False, eq=False)
class FluidAssessment(Assessment):
    """:class:`lti.assessment.Assessment` of a design with fluid inerters.

    ``suspension`` is the design as given (its inerters' ``b``); the values are those of
    the linearised design.  Built by :func:`evaluate_fluid`; ``str()`` and ``to_dict()``
    are the text and JSON of ``halfcar check`` with fluid inerters.

    Attributes
    ----------
    linearisation : Linearised or None
        The linearisation on the single road and speed (per device: ``c_eq``, ``sigma_v``,
        the friction indicators; iterations and residual); None for a profile, whose cases
        are linearised one by one by the model strategy.
    veps : float or None
        Friction regularisation of the closure, m/s (None: the ideal ``f0 sgn v``).
    fluid : FluidSpec
        The devices' parameters as given.
    suspension, J, weighted_term, travel_penalty, cases, loads, constraints : object
        As :class:`~lti.assessment.Assessment`'s (``suspension``: the design as given).
    events, event_values, event_baseline, problem, evaluation : object
        As :class:`~lti.assessment.Assessment`'s (the linearised design's problem and
        evaluation).
    """

    linearisation: Linearised | None = None
    veps: float | None = DEFAULT_VEPS
    fluid: FluidSpec = FluidFromB()

    def _fluid_text(self) -> str:
        return fluid_text(self.fluid)

    def _fluid_json(self) -> dict:
        lin = self.linearisation
        if lin is None:
            return {}
        return {"fluid": {
            "method": "statistical linearisation (Gaussian closure)", "veps": self.veps,
            "iterations": lin.iterations, "residual": lin.residual,
            "devices": [{"axle": ax, "name": nm, "c1": p.c1, "c2": p.c2, "f0": p.f0,
                         "c_eq": float(lin.c_eq[k]), "sigma_v": float(lin.sigma_v[k]),
                         "sigma_force": float(lin.sigma_force[k]),
                         "friction_share": float(lin.friction_share[k]),
                         "force_ratio": float(lin.force_ratio[k]),
                         "friction_dominated": bool(lin.friction_dominated[k])}
                        for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))],
            "warnings": list(lin.warnings)}}

    def _fluid_lines(self) -> list[str]:
        lin = self.linearisation
        if lin is None:
            return []
        friction = ("f0 sgn(v)" if self.veps is None else
                    f"f0 tanh(v / {self.veps * 1e3:g} mm/s)")
        lines = [f"fluid inerters ({fluid_source(self._fluid_text())}) by statistical "
                 f"linearisation (Gaussian closure; friction {friction} as in `simulate`): "
                 f"converged in {lin.iterations} iterations; the RMS below are linearised",
                 f"{'device':<10}{'c1 N s2/m2':>12}{'c2 N s/m':>11}{'f0 N':>8}"
                 f"{'sigma_v m/s':>13}{'c_eq N s/m':>12}{'friction':>10}{'f0/sigma_F':>12}"]
        lines += [f"{ax + ' ' + nm:<10}{p.c1:>12.4g}{p.c2:>11.4g}{p.f0:>8.3g}"
                  f"{lin.sigma_v[k]:>13.4g}{lin.c_eq[k]:>12.4g}{lin.friction_share[k]:>10.2f}"
                  f"{lin.force_ratio[k]:>12.3g}"
                  for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))]
        return [*lines, "  friction: the seal friction's share of c_eq; f0/sigma_F: f0 over "
                "the RMS of the device's other (inertial and viscous) force; a device with a "
                "friction share above 0.5 and f0/sigma_F above 0.1 is friction-dominated, "
                "where the Gaussian linearisation is least reliable (reports/linearisation.md)",
                *(f"warning: {w}" for w in lin.warnings)]


def evaluate_fluid(suspension: Suspension | str, scenario: Scenario | None = None, *,
                   fluid: FluidSpec = FluidFromB(), veps: float | None = DEFAULT_VEPS,
                   objective: Objective | WeightsSpec | None = None,
                   constraints: Sequence[Constraint] | None = None) -> FluidAssessment:
    """Assess one design with its inerters as fluid inerters (statistical linearisation).

    On a single road and speed the design is linearised once and the linearised design
    (:func:`~nonlinear.linearise.equivalent_suspension`) is assessed exactly; on an operating
    profile every case is linearised on its own road and speed
    (``evaluate(..., model=LinearisedFluid(fluid, veps))``,
    :class:`~nonlinear.fluid_tuning.LinearisedFluid`).

    Parameters
    ----------
    suspension : Suspension or str
        One design, or a preset name, as for :func:`lti.assessment.evaluate`.
    scenario : Scenario, optional
        Where and how the car is used (default grade A at 10 m/s on Table 2's car).  Road
        events only on a single case (they are run on the linearised design).
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters (:data:`nonlinear.linearise.FluidSpec`); default
        eqs 14 and 21 from each inerter's own ``b``, f0 = 30 N.
    veps : float or None
        Friction regularisation of the closure, m/s (default the simulator's,
        :data:`~nonlinear.fluid_inerter.DEFAULT_VEPS`); None for the ideal ``f0 sgn v``.
    objective : Objective, Weights, mapping or str, optional
        As for :func:`lti.assessment.evaluate` (default eq 24).
    constraints : sequence of Constraint, optional
        Reported, not enforced; default :data:`lti.problem.DEFAULT_CONSTRAINTS`.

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
    >>> a = evaluate_fluid("S1")
    >>> round(a.J, 4)  # 0.9602 with ideal inerters
    0.9418
    >>> a.linearisation.devices
    (('front', 'b'), ('rear', 'b'))
    """
    design = as_suspension(suspension)
    scen = Scenario() if scenario is None else scenario
    if not isinstance(scen, Scenario):
        raise InputTypeError(f"scenario must be a Scenario, got {type(scen).__name__}")
    kw: dict = dict(objective=objective, constraints=constraints)
    _refuse_drift(design, scen)
    if scen.single and design.single:
        (ld, c), = scen.cases
        spec = fluid.for_design(design) if isinstance(fluid, FluidFromB) else fluid
        lin = linearise(ld.vehicle, design, spec, c.road, c.speed,
                        independent=scen.independent, veps=veps, coherence=scen.coherence)
        a = evaluate(equivalent_suspension(design, lin.devices, lin.c_eq), scen, **kw)
    else:
        from .fluid_tuning import LinearisedFluid  # lazy: only for a profile

        try:
            a = evaluate(design, scen, model=LinearisedFluid(fluid, veps), **kw)
        except UnstableDesignError as e:
            raise UnstableDesignError(f"{e} (or its linearisation failed there)") from None
        lin = None
    given = {f.name: getattr(a, f.name) for f in fields(Assessment)}
    return FluidAssessment(**{**given, "suspension": design}, linearisation=lin, veps=veps,
                           fluid=fluid)


def _refuse_drift(design: Suspension, scenario: Scenario) -> None:
    """Refuse a strut without a static stiffness path before linearising, in the words of
    :func:`lti.assessment.evaluate` (:func:`lti.norm.diagnose`; the linearisation would fail
    less clearly: the body drifts, and the closure has no stationary solution)."""
    if design.single and not (design.front_network.has_static_stiffness
                              and design.rear_network.has_static_stiffness):
        why = diagnose(scenario.loads[0].vehicle, design.front, design.rear)
        raise UnstableDesignError(f"design {design.front_network.expression!r}: {why}")
