"""What one simulation case is: a design, its fluid inerters, a road and a speed (:class:`Case`).

``Case.fluid`` is validated here once, in the three forms the simulator accepts, so that
every later stage (discretisation, step limits, cost) can rely on it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from lti._validate import positive_finite
from lti.errors import InputError, InputTypeError
from lti.network import Strut
from lti.road import Road
from lti.vehicle import HalfCar

from ..fluid_inerter import FluidParams

__all__ = ["Case"]


def _fluid_form(fluid, front: Strut, rear: Strut):
    """Validated fluid spec: None, a FluidParams, or a dict {(axle, inerter): FluidParams}."""
    forms = ("None, 'ideal', a FluidParams for every inerter, or a dict {(axle, inerter "
             "name): FluidParams}")
    if fluid is None or isinstance(fluid, FluidParams):
        return fluid
    if isinstance(fluid, str):
        if fluid == "ideal":
            return FluidParams()
        raise InputTypeError(f"fluid must be {forms}, got the string {fluid!r}")
    if isinstance(fluid, Mapping):
        names = {(ax, n) for ax, s in (("front", front), ("rear", rear))
                 for n in s.network.inerters}
        for key, val in fluid.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise InputTypeError(f"fluid keys must be (axle, inerter name) tuples, got {key!r}")
            if not isinstance(val, FluidParams):
                raise InputTypeError(f"fluid[{key!r}] must be a FluidParams, got {val!r}")
            if key not in names:
                raise InputError(f"fluid is given for {key!r}, but the design has no such "
                                 f"inerter (it has {sorted(names) or 'none'})")
        return dict(fluid)
    raise InputTypeError(f"fluid must be {forms}, got {fluid!r}")


@dataclass(frozen=True)
class Case:
    """One simulation case: a design, its fluid inerters and a road.

    Attributes
    ----------
    label : str
        Name of the case in results and messages.
    front, rear : Strut
        The front and rear suspension struts (networks with values).
    road : Road
        The road; an ISO 8608 grade ``'A'``-``'H'`` is accepted and made a Road
        (:meth:`lti.road.Road.iso`).
    speed : float
        Vehicle speed, m/s.
    fluid : FluidParams, dict or None, default None
        None or ``"ideal"`` (ideal inerters; ``"ideal"`` is stored as ``FluidParams()``), a
        FluidParams for every inerter, or a dict ``{(axle, name): FluidParams}`` (unlisted
        inerters ideal).
    vehicle : HalfCar, default HalfCar()
        The vehicle body and wheels.
    independent : bool, default False
        The rear wheel gets its own road (independent white noise) instead of the front one
        ``tau`` later; the step then need not divide ``tau``.

    Raises
    ------
    TypeError
        If a field has the wrong type (``road`` neither a Road nor a grade string, ``fluid``
        in none of its forms).
    ValueError
        If ``speed`` is not positive and finite, a grade is unknown, or ``fluid`` names an
        inerter the design does not have.

    Examples
    --------
    >>> from lti.presets import LAYOUTS
    >>> from nonlinear.fluid_inerter import FluidParams
    >>> from nonlinear.simulator import Case
    >>> lay = LAYOUTS["S1"]
    >>> case = Case("S1", lay.front, lay.rear, "C", 20.0, fluid=FluidParams(f0=30.0))
    >>> round(case.tau, 4)
    0.14
    """

    label: str
    front: Strut
    rear: Strut
    road: Road
    speed: float
    fluid: FluidParams | dict | None = None
    vehicle: HalfCar = HalfCar()
    independent: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.label, str):
            raise InputTypeError(f"label must be a str, got {self.label!r}")
        for axle in ("front", "rear"):
            if not isinstance(getattr(self, axle), Strut):
                raise InputTypeError(f"{axle} must be a Strut (a network with values), got "
                                f"{getattr(self, axle)!r}")
        road = self.road
        if isinstance(road, str):
            road = Road.iso(road)
        if not isinstance(road, Road):
            raise InputTypeError(f"road must be a Road or an ISO 8608 grade 'A'-'H', got {road!r}")
        object.__setattr__(self, "road", road)
        object.__setattr__(self, "speed", positive_finite("speed", self.speed))
        if not isinstance(self.vehicle, HalfCar):
            raise InputTypeError(f"vehicle must be a HalfCar, got {self.vehicle!r}")
        if not isinstance(self.independent, (bool, np.bool_)):
            raise InputTypeError(f"independent must be True or False, got {self.independent!r}")
        object.__setattr__(self, "independent", bool(self.independent))
        object.__setattr__(self, "fluid", _fluid_form(self.fluid, self.front, self.rear))

    @property
    def tau(self) -> float:
        """Wheelbase delay ``(a + b)/u``, s."""
        return self.road.delay(self.vehicle.wheelbase, self.speed)
