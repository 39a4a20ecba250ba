"""halfcar.nonlinear: the fluid inerter (eqs 9-21) by time simulation and linearisation.

Reuses :mod:`lti`'s vehicle, networks and road; adds the fluid inerter's parasitic quadratic
and linear damping and seal friction, a node-level model of any strut network, an
exponential integrator batched over cases (:mod:`nonlinear.simulator`), the statistical
linearisation, and on it the fluid-aware tuning (:mod:`nonlinear.fluid_tuning`), the
assessment of a design (:mod:`nonlinear.fluid_assessment`), the device design
(:mod:`nonlinear.device_geometry`), the simulated check of a design
(:mod:`nonlinear.sim_check`) and the validation study (:mod:`nonlinear.validation`).

The names a user scripts, in one namespace (imported on first use, as :mod:`lti`'s):

The fluid inerter
    :class:`FluidInerter` (geometry and oil -> b, c1, c2), :class:`FluidParams`,
    :class:`Oil`, :class:`HelixGeometry`, :func:`fluid_for`, :class:`FluidFromB`,
    :func:`design_inerter`.
Simulation
    :func:`simulate`, :class:`Case`, :class:`SimResult`, :func:`event_simulation`,
    :func:`event_fluid` (``halfcar event`` with fluid inerters: :class:`lti.EventResult`
    with simulator rows), :func:`simulate_design` (``halfcar simulate``:
    :class:`Simulation`); each takes ``damper_asymmetry`` (asymmetric dampers,
    :mod:`nonlinear.asymmetric_damper`), whose mean offset :func:`jacking` predicts
    (:class:`Jacking`).
Linearisation
    :func:`linearise` (:class:`Linearised`), :class:`LinearisationError`,
    :class:`LinearisedFluid` (the model strategy of fluid inerters for every verb:
    ``lti.optimize(layout, model=LinearisedFluid(fluid))``), :func:`evaluate_fluid`
    (:class:`FluidAssessment`).

``nonlinear.linearise`` is the function; its module imports as
``from nonlinear.linearise import LinearisedBatch``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lti._lazy import lazy_exports

#: Public name -> the module that defines it.
_EXPORTS = {
    "FluidInerter": "fluid_inerter", "FluidParams": "fluid_inerter", "Oil": "fluid_inerter",
    "HelixGeometry": "fluid_inerter", "fluid_for": "fluid_inerter",
    "FluidFromB": "linearise", "linearise": "linearise", "Linearised": "linearise",
    "LinearisationError": "linearise",
    "simulate": "simulator", "Case": "simulator", "SimResult": "simulator",
    "event_simulation": "events", "event_fluid": "events",
    "simulate_design": "sim_check", "Simulation": "sim_check",
    "evaluate_fluid": "fluid_assessment", "FluidAssessment": "fluid_assessment",
    "LinearisedFluid": "fluid_tuning", "design_inerter": "device_geometry",
    "jacking": "asymmetric_damper", "Jacking": "asymmetric_damper",
}

__all__ = ["FluidInerter", "FluidParams", "Oil", "HelixGeometry", "fluid_for", "FluidFromB",
           "linearise", "Linearised", "LinearisationError", "simulate", "Case", "SimResult",
           "event_simulation", "event_fluid", "simulate_design", "Simulation",
           "evaluate_fluid", "FluidAssessment", "LinearisedFluid", "design_inerter",
           "jacking", "Jacking"]

if TYPE_CHECKING:  # pragma: no cover - for type checkers and editors only
    from .asymmetric_damper import Jacking, jacking
    from .device_geometry import design_inerter
    from .events import event_fluid, event_simulation
    from .fluid_assessment import FluidAssessment, evaluate_fluid
    from .fluid_inerter import FluidInerter, FluidParams, HelixGeometry, Oil, fluid_for
    from .fluid_tuning import LinearisedFluid
    from .linearise import FluidFromB, LinearisationError, Linearised, linearise
    from .sim_check import Simulation, simulate_design
    from .simulator import Case, SimResult, simulate

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
