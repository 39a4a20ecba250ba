"""The cases of a scenario: an operating condition, a load case, a road event.

:class:`Condition` (a road at a speed, with a share of the use), :class:`LoadCase` (a
vehicle, with a share) and :class:`EventCase` (a road event at a speed) are the parts a
:class:`lti.scenario.Scenario` combines; profile files and texts (:mod:`lti.profile`) are
read into them.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

from ._validate import positive_finite
from .errors import InputError, InputTypeError
from .norm import as_road
from .road import Road, check_speed
from .vehicle import HalfCar

if TYPE_CHECKING:  # pragma: no cover - for type checkers only (events load lazily)
    from .events import RoadEvent

__all__ = ["Condition", "LoadCase", "EventCase"]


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
    vehicle : HalfCar or QuarterCar, default ``HalfCar()``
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
        from .quarter_car import check_vehicle  # lazy: a vehicle model beside the half car

        check_vehicle(self.vehicle)
        object.__setattr__(self, "share", _share(self.share))
        if not isinstance(self.name, str):
            raise InputTypeError(f"name must be a string, got {self.name!r}")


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
    side : {"both", "left", "right"}, default "both"
        The wheels that meet the event: a full car's left track, its right one, or both
        (:func:`lti.transient.side_inputs`); any other car meets it on its one track.
    """

    event: RoadEvent
    speed: float
    name: str = ""
    duration: float | None = None
    side: str = "both"

    def __post_init__(self) -> None:
        from .events import RoadEvent  # lazy: events only when a problem has them

        if not isinstance(self.event, RoadEvent):
            raise InputTypeError(f"event must be a road event of lti.events, got {self.event!r}"
                            [:200])
        object.__setattr__(self, "speed", check_speed(self.speed))
        if self.side not in ("both", "left", "right"):
            raise InputError(f"side must be one of both, left, right, got "
                             f"{str(self.side)[:40]!r}")
        if self.duration is not None:
            object.__setattr__(self, "duration", positive_finite("duration", self.duration))

    def as_dict(self) -> dict:
        """Return a JSON-able description (event kind and fields, speed m/s, window s).

        Returns
        -------
        dict
            Keys ``event`` (``kind`` and the event's fields; a measured profile by its
            source, row count and SHA-256), ``speed``, ``name``, ``duration`` and, for a
            one-sided event, ``side``.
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
                "duration": self.duration, **({"side": self.side} if self.side != "both" else {})}
