"""What one simulation case is: a scenario's single case, a design and its fluid inerters
(:class:`Case`).

``Case.fluid`` is validated here once, in the three forms the simulator accepts, so that
every later stage (discretisation, step limits, cost) can rely on it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from lti.errors import InputError, InputTypeError
from lti.network import Strut
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension, as_suspension
from lti.vehicle import HalfCar

from ..asymmetric_damper import check_ratio, damper_ports
from ..fluid_inerter import FluidParams

__all__ = ["Case"]


def _fluid_form(fluid, suspension: Suspension):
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
        names = {(ax, n) for ax, net in (("front", suspension.front_network),
                                         ("rear", suspension.rear_network))
                 for n in net.inerters}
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


def _check_asymmetry(case) -> None:
    """Validate ``case.damper_asymmetry`` (stored as a float) against the design."""
    r = check_ratio(case.damper_asymmetry)
    object.__setattr__(case, "damper_asymmetry", r)
    if r == 1.0:
        return
    s = case.suspension
    if not (s.front_network.dampers or s.rear_network.dampers):
        raise InputError(f"damper_asymmetry = {r:g} needs a damper, but the design "
                         f"(front {s.front_network.expression!r}, rear "
                         f"{s.rear_network.expression!r}) has none: give damper_asymmetry=1")
    damper_ports(case.vehicle, s, case.parallel, r)  # refuses a damper at a massless node


@dataclass(frozen=True)
class Case:
    """One simulation case: a single-case scenario, a design and its fluid inerters.

    Parameters
    ----------
    scenario : Scenario
        One road at one speed on one vehicle (:attr:`lti.scenario.Scenario.single`), with
        its road input model (``independent``: the rear wheel gets its own road, and the
        step need not divide ``tau``).
    suspension : Suspension or str
        One design (a preset name gives its Table 3 values).
    fluid : FluidParams, dict or None, default None
        None or ``"ideal"`` (ideal inerters; ``"ideal"`` is stored as ``FluidParams()``), a
        FluidParams for every inerter, or a dict ``{(axle, name): FluidParams}`` (unlisted
        inerters ideal).
    label : str, optional
        Name of the case in results and messages (default: the suspension's layout).
    damper_asymmetry : float, default 1.0
        Rebound/bump ratio ``R = c_reb / c_bump`` of every damper of both struts at the
        same mean coefficient (:mod:`nonlinear.asymmetric_damper`); 1 is the linear damper
        (the run is then bit-identical to one without it).

    Attributes
    ----------
    front, rear : Strut
        The design's struts.
    road : Road
        The scenario's road.
    speed : float
        The scenario's speed, m/s.
    vehicle : HalfCar
        The scenario's vehicle.
    independent : bool
        The scenario's.

    Raises
    ------
    TypeError
        If a field has the wrong type (``fluid`` in none of its forms).
    ValueError
        If the scenario has more than one case, the suspension is a batch, ``fluid``
        names an inerter the design does not have, ``damper_asymmetry`` is not positive and
        finite, or it is not 1 for a design without a damper (or with a damper at a
        massless internal node, :func:`~nonlinear.asymmetric_damper.damper_ports`).

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from lti.suspension import Suspension
    >>> from nonlinear.fluid_inerter import FluidParams
    >>> from nonlinear.simulator import Case
    >>> case = Case(Scenario(road="C", speed=20.0), Suspension("S1"), FluidParams(f0=30.0))
    >>> case.label, round(case.tau, 4)
    ('S1', 0.14)
    """

    scenario: Scenario
    suspension: Suspension
    fluid: FluidParams | dict | None = None
    label: str | None = None
    damper_asymmetry: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario):
            raise InputTypeError(f"scenario must be a Scenario, got {self.scenario!r}"[:200])
        if not (self.scenario.single and len(self.scenario.loads) == 1):
            raise InputError(f"a simulation case has one road, speed and vehicle; the scenario "
                             f"has {self.scenario.n_cases} cases")
        s = as_suspension(self.suspension)
        if not s.single:
            raise InputError(f"a simulation case has one design; the suspension is a batch of "
                             f"{len(s)} (take one with suspension[i])")
        object.__setattr__(self, "suspension", s)
        if self.label is None:
            object.__setattr__(self, "label", s.layout)
        if not isinstance(self.label, str):
            raise InputTypeError(f"label must be a str, got {self.label!r}")
        object.__setattr__(self, "fluid", _fluid_form(self.fluid, s))
        _check_asymmetry(self)
        for k, v in (("front", s.front), ("rear", s.rear)):  # Struts built once
            object.__setattr__(self, "_" + k, v)

    @property
    def front(self) -> Strut:
        """The front strut."""
        return self._front  # type: ignore[attr-defined]

    @property
    def rear(self) -> Strut:
        """The rear strut."""
        return self._rear  # type: ignore[attr-defined]

    @property
    def road(self) -> Road:
        """The road."""
        return self.scenario.conditions[0].road

    @property
    def speed(self) -> float:
        """Vehicle speed, m/s."""
        return self.scenario.conditions[0].speed

    @property
    def vehicle(self) -> HalfCar:
        """The vehicle body and wheels."""
        return self.scenario.vehicle

    @property
    def independent(self) -> bool:
        """Independent front and rear road inputs instead of the wheelbase delay.

        True for a quarter car: its one road input (its second input column is zero).
        """
        return self.scenario.independent or self.vehicle.kind == "quarter"

    @property
    def parallel(self) -> dict:
        """``{(axle, inerter name): c2}`` of the fluid inerters, N s/m.

        As :func:`nonlinear.model.build_fluid_model` stamps them in parallel with the
        inerters.
        """
        f = self.fluid
        names = [(ax, n) for ax, net in zip(self.vehicle.axles,
                                            (self.suspension.front_network,
                                             self.suspension.rear_network))
                 for n in net.inerters]
        if isinstance(f, dict):
            return {k: f.get(k, FluidParams()).c2 for k in names}
        return {k: (f or FluidParams()).c2 for k in names}

    @property
    def tau(self) -> float:
        """Wheelbase delay ``(a + b)/u``, s (0 for a quarter car)."""
        return self.vehicle.input_delay(self.road, self.speed)
