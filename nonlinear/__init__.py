"""halfcar.nonlinear: the fluid inerter (eqs 9-21) by time simulation.

Reuses :mod:`lti`'s vehicle, networks and road; adds the fluid inerter's parasitic quadratic
and linear damping and seal friction, a node-level model of any strut network, an
exponential integrator batched over cases, and Welch PSDs.
"""

from .fluid_inerter import FluidInerter, FluidParams, HelixGeometry, Oil

__all__ = ["FluidInerter", "FluidParams", "Oil", "HelixGeometry"]
