"""halfcar.lti: exact linear analysis of half-car inerter suspensions.

Modules: :mod:`~lti.vehicle` (Table 2), :mod:`~lti.network` (strut expressions),
:mod:`~lti.presets` (S0-S3), :mod:`~lti.road` (ISO 8608), :mod:`~lti.model` (state space),
:mod:`~lti.norm` (exact RMS), :mod:`~lti.fitness` (eq 24), :mod:`~lti.swarm` (PSO).
Nothing here imports python-control at start-up, so quick checks stay fast.
"""

from .network import Network, Strut, parse_network
from .norm import UnstableDesignError, rms, rms_batch
from .presets import LAYOUTS, layout
from .road import Road
from .vehicle import HalfCar

__all__ = ["HalfCar", "Network", "Strut", "parse_network", "Road", "LAYOUTS", "layout", "rms",
           "rms_batch", "UnstableDesignError"]
