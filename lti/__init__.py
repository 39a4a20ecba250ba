"""halfcar.lti: exact linear analysis of half-car inerter suspensions.

The names a user scripts, in one namespace::

    >>> import lti
    >>> a = lti.evaluate("S1", road="A", speed=10.0)
    >>> round(a.J, 4)
    0.9602

The car, the struts, the road
    :class:`HalfCar` (Table 2), :class:`Network`, :class:`Strut`, :func:`parse_network`,
    :data:`LAYOUTS` (S0-S3b with Table 3's values), :func:`layout`,
    :func:`resolve_layout`, :class:`Road` (ISO 8608).
Exact analysis
    :func:`rms`, :func:`rms_batch`, :func:`weighted_rms_batch` (ISO 2631-1 weighted),
    :func:`sweep`, :func:`statespace` (a python-control ``StateSpace``), :func:`modes`,
    :func:`evaluate` (everything ``halfcar check`` reports, :class:`Assessment`),
    :class:`UnstableDesignError`.
Design problems and searches
    :class:`DesignProblem`, :class:`Condition`, :class:`LoadCase`, :class:`Constraint`,
    :class:`EventCase`, :class:`Weights`, :func:`optimize_layout`, :func:`tune`,
    :class:`PSOOptions`, :class:`OptimizedLayout`, :func:`enumerate_networks`,
    :func:`search` (the catalogue search, :class:`SearchResult`), :func:`pareto_front`
    (:class:`ParetoFront`).
Road events
    :class:`Bump`, :class:`Pothole`, :class:`HalfSine`, :class:`Step`, :class:`Ramp`,
    :class:`MeasuredProfile`, :func:`event_response` (:class:`EventResponse`),
    :func:`event_metrics` (:class:`EventMetrics`), :func:`measurement_period` (the one
    window over which designs are compared).

The modules hold the rest: :mod:`~lti.outputs` (the output registry), :mod:`~lti.fitness`
(eq 24), :mod:`~lti.comfort` (ISO 2631-1), :mod:`~lti.static`, :mod:`~lti.transient` ...

The names are imported on first use (PEP 562, :mod:`lti._lazy`), so ``import lti`` itself
is instant and the command line can install its interrupt handler before numpy loads.
``lti.search``, ``lti.sweep``, ``lti.modes`` and ``lti.event_metrics`` are the functions;
their modules import as ``from lti.search import SearchResult``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._lazy import lazy_exports

#: Public name -> the module that defines it.
_EXPORTS = {
    "HalfCar": "vehicle", "Road": "road", "Suspension": "suspension", "Scenario": "scenario",
    "Objective": "fitness",
    "Network": "network", "Strut": "network", "parse_network": "network",
    "LAYOUTS": "presets", "layout": "presets", "resolve_layout": "presets",
    "rms": "norm", "rms_batch": "norm", "UnstableDesignError": "norm",
    "weighted_rms_batch": "comfort", "sweep": "sweep", "statespace": "model",
    "modes": "modes", "Modes": "modes",
    "evaluate": "assessment", "Assessment": "assessment",
    "DesignProblem": "problem", "Condition": "scenario", "LoadCase": "scenario",
    "Constraint": "problem", "EventCase": "scenario", "Weights": "fitness",
    "optimize": "swarm", "tune": "swarm", "PSOOptions": "swarm",
    "OptimizedLayout": "swarm",
    "enumerate_networks": "catalogue", "catalogue": "search", "CatalogueResult": "search",
    "pareto": "pareto", "ParetoFront": "pareto", "ParetoFronts": "pareto",
    "Bump": "events", "Pothole": "events", "HalfSine": "events", "Step": "events",
    "Ramp": "events", "MeasuredProfile": "events",
    "event_response": "transient", "EventResponse": "transient",
    "event_metrics": "event_metrics", "EventMetrics": "event_metrics",
    "measurement_period": "transient",
}

__all__ = ["HalfCar", "Road", "Suspension", "Scenario", "Objective", "Network", "Strut",
           "parse_network", "LAYOUTS", "layout",
           "resolve_layout", "rms", "rms_batch", "UnstableDesignError", "weighted_rms_batch",
           "sweep", "statespace", "modes", "Modes", "evaluate", "Assessment", "DesignProblem",
           "Condition", "LoadCase", "Constraint", "EventCase", "Weights", "optimize",
           "tune", "PSOOptions", "OptimizedLayout", "enumerate_networks", "catalogue", "CatalogueResult",
           "pareto", "ParetoFront", "ParetoFronts", "Bump", "Pothole", "HalfSine", "Step", "Ramp",
           "MeasuredProfile", "event_response", "EventResponse", "event_metrics", "EventMetrics",
           "measurement_period"]

if TYPE_CHECKING:  # pragma: no cover - for type checkers and editors only
    from .assessment import Assessment, evaluate
    from .catalogue import enumerate_networks
    from .comfort import weighted_rms_batch
    from .event_metrics import EventMetrics, event_metrics
    from .events import Bump, HalfSine, MeasuredProfile, Pothole, Ramp, Step
    from .fitness import Objective, Weights
    from .model import statespace
    from .modes import Modes, modes
    from .network import Network, Strut, parse_network
    from .norm import UnstableDesignError, rms, rms_batch
    from .pareto import ParetoFront, ParetoFronts, pareto
    from .presets import LAYOUTS, layout, resolve_layout
    from .problem import Constraint, DesignProblem
    from .road import Road
    from .scenario import Condition, EventCase, LoadCase, Scenario
    from .search import CatalogueResult, catalogue
    from .suspension import Suspension
    from .swarm import OptimizedLayout, PSOOptions, optimize, tune
    from .sweep import sweep
    from .transient import EventResponse, event_response, measurement_period
    from .vehicle import HalfCar

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
