"""The half-car of the paper's Table 2, and the vehicle pieces every model is built from.

Coordinates and signs (NOTES point 1): ``q = [z_v, phi, z_f, z_r]``, body bounce at the
centre of gravity (m, up positive), pitch (rad), front and rear wheel (m, up positive).
Eq (4) is kept as printed: ``z_vf = z_v - a phi`` and ``z_vr = z_v + b phi``.  The strut's
relative displacement is ``x = g . q`` with the lever vectors of :meth:`HalfCar.levers`.

The pieces below (levers, mass matrix, tyre stiffness and road input, output rows) are
written here once and used by both the port-admittance state space of :mod:`lti.model`
and the node-level model of :mod:`nonlinear.model`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ._validate import finite_number, nonnegative_finite, positive_finite, shown, validate_fields
from .errors import InputError, InputTypeError
from .files import read_toml
from .network import Network, parse_network

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from .road import Road

__all__ = ["HalfCar", "TwoAxles", "Seat", "DEFAULT_TIRE_STIFFNESS", "N_COORDS", "GRAVITY", "AXLES",
           "MOUNT_NAMES", "INSTALLATION", "SEAT_RANGE", "tire_damping_refusal", "install"]

#: Standard gravity, m/s^2 (ISO 80000-3).
GRAVITY = 9.80665

#: Default tyre stiffness, N/m.  The paper gives none (NOTES point 6).  200 kN/m is the
#: value most often used for a passenger-car half-car with these masses (unsprung 40-45 kg,
#: wheel-hop near 11 Hz).  ``reports/reproduction.md`` shows how the tables move with it.
DEFAULT_TIRE_STIFFNESS = 200_000.0
#: The axles, front then rear: the order of every per-axle pair.
AXLES = ("front", "rear")
#: Number of vehicle coordinates q = [z_v, phi, z_f, z_r].
N_COORDS = 4
#: Supported vehicle parameters (far beyond any road vehicle, well inside the solver's range).
#: Largest vehicle file read, bytes.
VEHICLE_FILE_MAX = 1_000_000
VEHICLE_RANGE = {
    "body_mass": (1.0, 1e6, "kg"), "pitch_inertia": (1.0, 1e8, "kg m^2"),
    "front_unsprung_mass": (0.1, 1e5, "kg"), "rear_unsprung_mass": (0.1, 1e5, "kg"),
    "a": (0.01, 100.0, "m"), "b": (0.01, 100.0, "m"),
    "front_tire_stiffness": (1e3, 1e9, "N/m"), "rear_tire_stiffness": (1e3, 1e9, "N/m"),
    # the installation (issue 25): 1 and 0 are a strut at the wheel on a rigid mount
    "front_motion_ratio": (0.1, 10.0, "-"), "rear_motion_ratio": (0.1, 10.0, "-"),
    "front_tire_damping": (0.0, 1e6, "N s/m"), "rear_tire_damping": (0.0, 1e6, "N s/m"),
    "front_top_mount_stiffness": (1e3, 1e10, "N/m"),
    "rear_top_mount_stiffness": (1e3, 1e10, "N/m"),
    "front_top_mount_damping": (0.0, 1e6, "N s/m"),
    "rear_top_mount_damping": (0.0, 1e6, "N s/m"),
}
#: Fields that may be zero (the tyre and mount dampers) and that may be absent, None (a
#: rigid top mount).
NONNEGATIVE = ("front_tire_damping", "rear_tire_damping", "front_top_mount_damping",
               "rear_top_mount_damping")
OPTIONAL = ("front_top_mount_stiffness", "rear_top_mount_stiffness")
#: The element names a top mount adds to the strut's network at the wheel
#: (:meth:`HalfCar.installed`): reserved, a strut network may not use them.
MOUNT_NAMES = ("k_mount", "c_mount")
#: The installation fields (issue 25: motion ratios, tyre damping, top mounts).
INSTALLATION = ("front_motion_ratio", "rear_motion_ratio", "front_tire_damping",
                "rear_tire_damping", "front_top_mount_stiffness", "rear_top_mount_stiffness",
                "front_top_mount_damping", "rear_top_mount_damping")


#: Supported seat parameters (:class:`Seat`), ``(low, high, unit)``; the position is checked
#: against the car's axles instead (``-b <= position <= a``).
SEAT_RANGE = {
    "mass": (0.1, 1e4, "kg"), "stiffness": (1e2, 1e9, "N/m"), "damping": (0.0, 1e6, "N s/m"),
    "driver_mass": (0.0, 1e4, "kg"),
}
#: The keys a ``[seat]`` table must give (``driver_mass`` may be left out: no driver).
SEAT_REQUIRED = ("mass", "stiffness", "damping", "position")


def tire_damping_refusal(axle: str, network: str = "") -> InputError:
    """The refusal of a tyre damper under a strut whose inerter acts directly across it.

    Tyre damping feeds the road's velocity into the wheel; an inertance across the strut
    couples wheel and body in the mass matrix, so the body's acceleration would take the
    road velocity directly: white under an ISO 8608 road, its RMS unbounded.  Both
    realisations (:mod:`lti.model`, :mod:`lti.nodal`) raise it.

    Parameters
    ----------
    axle : {"front", "rear"}
        The damped tyre's axle.
    network : str, default ""
        The strut's network expression, when known.

    Returns
    -------
    InputError
        The error to raise, naming ``<axle>_tire_damping``, the rule and the way out.
    """
    which = (f"the {axle + ' ' if axle else ''}network {network!r}, whose inerter acts"
             if network else "an inerter acting")
    key = f"{axle}_tire_damping" if axle else "tire_damping"
    return InputError(f"{key} > 0 with {which} directly across the strut: the "
                      "body's acceleration would take the road's velocity directly (unbounded "
                      "RMS under a random road); put the inerter in series with an element, "
                      f"or set {key} = 0")


def install(network: Network | str, params: np.ndarray, ratio: float,
            mount: tuple[float, float] | None, prefix: str = "") -> tuple[Network, np.ndarray]:
    """A strut as its wheel sees it: in series with its top mount, scaled by ``ratio^2``.

    The installation of :meth:`HalfCar.installed` and :meth:`lti.quarter_car.QuarterCar.installed`.

    Parameters
    ----------
    network : Network or str
        The strut's network.
    params : ndarray, shape (N, p)
        Its element values at the strut (N/m, N s/m, kg), in ``network.names`` order.
    ratio : float
        The motion ratio ``r``, strut travel per unit wheel travel (``-``).
    mount : tuple of float, or None
        The top mount ``(k_m, c_m)`` (N/m, N s/m), or None for a rigid one.
    prefix : str, default ""
        The vehicle keys' prefix in messages (``"front_"``; ``""`` for a quarter car).

    Returns
    -------
    network : Network
        ``(network) - k_mount`` or ``(network) - (k_mount | c_mount)``; ``network`` itself
        without a mount.
    params : ndarray, shape (N, p) or (N, p + 1 or 2)
        The values at the wheel, every one times ``r^2``.

    Raises
    ------
    ValueError
        If the network uses a name the mount reserves (:data:`MOUNT_NAMES`).
    """
    net, r2 = parse_network(network), ratio ** 2
    if mount is not None:
        clash = sorted(set(MOUNT_NAMES) & set(net.names))
        if clash:
            where = f"{prefix.rstrip('_')} network" if prefix else "the strut network"
            raise InputError(f"{where} {net.expression!r}: the element name "
                             f"{clash[0]!r} is reserved for the top mount "
                             f"({prefix}top_mount_stiffness); rename it")
        k, c = mount
        tail = "k_mount" if c == 0 else "(k_mount | c_mount)"
        extra = [k] if c == 0 else [k, c]
        params = np.hstack([params, np.broadcast_to(extra, (params.shape[0], len(extra)))])
        net = parse_network(f"({net.expression}) - {tail}")
    return net, params if r2 == 1.0 else params * r2


@dataclass(frozen=True)
class Seat:
    """A seat on its cushion: one mass on a spring and a damper, on the body at a point.

    The seat and its occupant move as one mass ``m_s = mass + driver_mass`` on the cushion
    (spring ``k_s`` and damper ``c_s`` in parallel), which stands on the body point
    ``position`` m ahead of the centre of gravity (the floor, ``z_p = z_v - x phi``).  The
    cushion's force ``F_s = k_s (z_s - z_p) + c_s (z_s' - z_p')`` pushes the seat down and
    the floor up: the seat is a state of the model that loads the body there
    (:meth:`HalfCar.seat_matrices`).

    Parameters
    ----------
    mass : float
        The seat's own moving mass, kg (> 0).
    stiffness : float
        The cushion's stiffness ``k_s``, N/m.
    damping : float
        The cushion's damping ``c_s``, N s/m (0 allowed: the seat then loses energy only
        through the body).
    position : float
        Where the seat stands, m ahead of the centre of gravity (negative behind it); the
        car checks that it lies between the axles, ``-b <= position <= a``.
    driver_mass : float, default 0
        The occupant's mass moving with the seat, kg.

    Raises
    ------
    TypeError
        If a field is not a real number.
    ValueError
        If a field is not finite, a mass or the stiffness not positive, or a value lies
        outside :data:`SEAT_RANGE`; the message names the field.

    Examples
    --------
    >>> seat = Seat(mass=15.0, stiffness=30e3, damping=600.0, position=0.3, driver_mass=75.0)
    >>> seat.total_mass
    90.0
    >>> round(seat.frequency_hz, 3)  # the cushion on a fixed floor, sqrt(k_s/m_s)/2pi
    2.906
    """

    mass: float
    stiffness: float
    damping: float
    position: float
    driver_mass: float = 0.0

    def __post_init__(self) -> None:
        for name, check in (("mass", positive_finite), ("stiffness", positive_finite),
                            ("damping", nonnegative_finite), ("driver_mass", nonnegative_finite)):
            object.__setattr__(self, name, check(f"seat.{name}", getattr(self, name)))
        object.__setattr__(self, "position",
                           finite_number("seat", "position", self.position, "m"))
        for name, (lo, hi, unit) in SEAT_RANGE.items():
            v = getattr(self, name)
            if not lo <= v <= hi:
                raise InputError(f"seat.{name} must lie between {lo:g} and {hi:g} {unit}, "
                                 f"got {v:g}")

    @property
    def total_mass(self) -> float:
        """``m_s``, the seat and its occupant, kg."""
        return self.mass + self.driver_mass

    @property
    def frequency_hz(self) -> float:
        """``sqrt(k_s / m_s) / 2 pi``: the seat on its cushion over a fixed floor, Hz."""
        return math.sqrt(self.stiffness / self.total_mass) / (2 * math.pi)

    def as_dict(self) -> dict:
        """Serialise the seat: the ``[seat]`` table and the JSON's ``inputs.vehicle.seat``.

        Returns
        -------
        dict
            ``{field: value}``, SI units; :meth:`from_mapping` inverts it.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_mapping(cls, values: Mapping[str, object], source: str = "seat") -> Seat:
        """A seat from ``{field: value}``, ``driver_mass`` optional, the other keys required.

        Parameters
        ----------
        values : mapping of str to float
            Field name to value, SI units (kg, N/m, N s/m, m).
        source : str, default 'seat'
            Where the values came from, the prefix of every error message.

        Returns
        -------
        Seat
            The seat.

        Raises
        ------
        ValueError
            For a mapping that is not one, an unknown or missing key, a non-number or an
            out-of-range value; the message names the key and ``source``.
        """
        if not isinstance(values, Mapping):
            raise InputError(f"{source}: the seat must be a table of {', '.join(SEAT_REQUIRED)}"
                             f" (and optionally driver_mass), got {shown(values)}")
        names = [f.name for f in fields(cls)]
        for key, value in values.items():
            if key not in names:
                raise InputError(f"{source}: unknown seat key {shown(key)}; the keys are "
                                 f"{', '.join(names)}")
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{source}: seat.{key} must be a number, got {shown(value)}")
        missing = [k for k in SEAT_REQUIRED if k not in values]
        if missing:
            raise InputError(f"{source}: the seat needs {missing[0]} (its keys: "
                             f"{', '.join(SEAT_REQUIRED)}, and optionally driver_mass)")
        try:
            return cls(**values)  # type: ignore[arg-type]  # each checked a number above
        except ValueError as e:
            raise InputError(f"{source}: {e}") from None

    def describe(self) -> str:
        """The seat in words.

        Returns
        -------
        str
            E.g. ``"seat 15 kg + driver 75 kg on 30 kN/m, 600 N s/m at 0.3 m ahead of the
            CG"``.
        """
        driver = f" + driver {self.driver_mass:g} kg" if self.driver_mass else ""
        where = (f"{abs(self.position):g} m {'ahead of' if self.position >= 0 else 'behind'} "
                 "the CG")
        return (f"seat {self.mass:g} kg{driver} on {self.stiffness / 1e3:g} kN/m, "
                f"{self.damping:g} N s/m at {where}")


class TwoAxles:
    """The wheelbase and the rear wheels' delay of a two-axle vehicle model.

    A vehicle with its front axle ``a`` m ahead of the CG and its rear axle ``b`` m behind
    it (:class:`HalfCar`, :class:`lti.full_car.FullCar`; fields of the dataclass).
    """

    a: float
    b: float

    @property
    def wheelbase(self) -> float:
        """``a + b``, m."""
        return self.a + self.b

    @property
    def input_lag(self) -> float:
        """How far behind the first road input the second one is, m: the wheelbase."""
        return self.wheelbase

    def input_delay(self, road: Road, speed: float) -> float:
        """The rear wheel's delay behind the front one, ``(a + b) / speed``, s.

        Parameters
        ----------
        road : lti.road.Road
            The road (:meth:`lti.road.Road.delay` checks the speed).
        speed : float
            Forward speed, m/s.

        Returns
        -------
        float
            The delay, s.
        """
        return road.delay(self.wheelbase, speed)


@dataclass(frozen=True)
class HalfCar(TwoAxles):
    """Half-car vehicle parameters (bounce + pitch, two unsprung masses, tyre springs).

    Defaults are the paper's Table 2; the tyre stiffness is our documented choice.

    Parameters
    ----------
    body_mass : float
        Sprung mass ``m_v``, kg.
    pitch_inertia : float
        Pitch moment of inertia ``I_v`` about the centre of gravity, kg m^2.
    front_unsprung_mass, rear_unsprung_mass : float
        ``m_f``, ``m_r``, kg.
    a, b : float
        Distance from the centre of gravity to the front and the rear axle, m.
    front_tire_stiffness, rear_tire_stiffness : float
        ``k_tf``, ``k_tr``, N/m.
    front_motion_ratio, rear_motion_ratio : float, default 1
        Installation (motion) ratio ``r`` of the strut: strut travel per unit wheel travel
        (``-``, 0.1 to 10).  The strut's elements act at the wheel as ``r^2`` times their
        values (wheel rate = ``r^2`` spring rate, likewise damping and inertance), the
        strut carries ``1/r`` of the corner's load and moves ``r`` times the wheel.
    front_tire_damping, rear_tire_damping : float, default 0
        ``c_tf``, ``c_tr``, N s/m: a damper in parallel with the tyre spring.  The outputs
        ``tire_load_*`` stay the spring part ``k_t (z_w - z)`` (a tyre damper's force under
        an ISO 8608 road is white: its RMS is unbounded).
    front_top_mount_stiffness, rear_top_mount_stiffness : float or None, default None
        ``k_m``, N/m: a top-mount bushing in series with the strut (between the strut's top
        and the body), or None for a rigid mount.
    front_top_mount_damping, rear_top_mount_damping : float, default 0
        ``c_m``, N s/m, in parallel with the mount's stiffness (needs one).
    seat : Seat or None, default None
        A seat on its cushion (:class:`Seat`, a ``[seat]`` table of a vehicle file), or
        None for none.  With a seat the model has the seat's mass as two more states and
        the output ``seat_acc``; its weight adds to the corner loads (:attr:`corner_masses`).

    Raises
    ------
    TypeError
        If a field is not a real number.
    ValueError
        If a field is not a positive finite number or lies outside its supported range
        (``VEHICLE_RANGE``); the message names the field.

    Notes
    -----
    Units: SI throughout (kg, kg m^2, m, N/m).

    References
    ----------
    The paper "Suspension Performance Analysis of a Half Car Model with a Fluid Inerter",
    Table 2.

    Examples
    --------
    >>> car = HalfCar()
    >>> car.body_mass, car.wheelbase
    (690.0, 2.8)
    >>> np.round(car.strut_loads, 1)
    array([3625. , 3141.6])
    >>> HalfCar(body_mass=800.0).changes()
    {'body_mass': 800.0}
    """

    body_mass: float = 690.0
    pitch_inertia: float = 1222.0
    front_unsprung_mass: float = 40.0
    rear_unsprung_mass: float = 45.0
    a: float = 1.3
    b: float = 1.5
    front_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    rear_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    front_motion_ratio: float = 1.0
    rear_motion_ratio: float = 1.0
    front_tire_damping: float = 0.0
    rear_tire_damping: float = 0.0
    front_top_mount_stiffness: float | None = None
    rear_top_mount_stiffness: float | None = None
    front_top_mount_damping: float = 0.0
    rear_top_mount_damping: float = 0.0
    seat: Seat | None = None

    #: The vehicle model (:class:`lti.quarter_car.QuarterCar` is ``"quarter"``): it selects
    #: the outputs of the registry (:func:`lti.outputs.names`).
    kind: ClassVar[str] = "half"
    #: The struts' axles, in the order of :meth:`levers` (a design's front then rear).
    axles: ClassVar[tuple[str, ...]] = AXLES
    #: The coordinates ``q`` of :meth:`mass_matrix`.
    coordinates: ClassVar[tuple[str, ...]] = ("z_v", "phi", "z_f", "z_r")
    #: The road inputs, the columns of :meth:`tire_matrices`' ``T_w``.
    inputs: ClassVar[tuple[str, ...]] = ("road_front", "road_rear")
    #: The wheels' coordinates (indices into ``q``), one per axle; the others are the body's.
    wheels: ClassVar[tuple[int, ...]] = (2, 3)

    def __post_init__(self) -> None:
        names = [f.name for f in fields(self) if f.name != "seat"]
        validate_fields(self, positive=[n for n in names if n not in NONNEGATIVE + OPTIONAL
                                        or getattr(self, n) is not None and n in OPTIONAL],
                        nonnegative=NONNEGATIVE)
        for name, (lo, hi, unit) in VEHICLE_RANGE.items():
            v = getattr(self, name)
            if v is not None and not lo <= v <= hi:
                unit = "" if unit == "-" else f" {unit}"
                raise InputError(f"{name} must lie between {lo:g} and {hi:g}{unit}, got {v:g}")
        for axle in AXLES:
            if (getattr(self, f"{axle}_top_mount_damping") > 0
                    and getattr(self, f"{axle}_top_mount_stiffness") is None):
                raise InputError(f"{axle}_top_mount_damping needs {axle}_top_mount_stiffness: "
                                 "a mount of a damper alone cannot carry the car, got "
                                 f"{axle}_top_mount_damping = "
                                 f"{getattr(self, f'{axle}_top_mount_damping'):g} N s/m "
                                 "and no stiffness")
        if self.seat is not None:
            if not isinstance(self.seat, Seat):
                raise InputTypeError(f"seat must be a Seat or None, got {shown(self.seat)}")
            if not -self.b <= self.seat.position <= self.a:
                raise InputError(f"seat.position must lie on the body between the axles, "
                                 f"-b <= position <= a (-{self.b:g} to {self.a:g} m), got "
                                 f"{self.seat.position:g} m")


    @classmethod
    def from_mapping(cls, values: Mapping[str, object], source: str = "vehicle") -> HalfCar:
        """A car from ``{field: value}``; missing fields keep the Table 2 defaults.

        Parameters
        ----------
        values : mapping of str to float
            Field name to value, SI units (kg, kg m^2, m, N/m).
        source : str, default 'vehicle'
            Where the values came from, the prefix of every error message.

        Returns
        -------
        HalfCar
            The car.

        Raises
        ------
        ValueError
            For an unknown key, a non-number or an out-of-range value; the message names
            the key and ``source``.
        """
        names = [f.name for f in fields(cls)]
        values = dict(values)
        for key, value in values.items():
            if key not in names:
                raise InputError(f"{source}: unknown key {key!r}; the keys are "
                                 f"{', '.join(names)}")
            if value is None and key in OPTIONAL + ("seat",):
                continue  # as_dict's form of an absent (rigid) top mount, or of no seat
            if key == "seat":
                if not isinstance(value, Seat):  # as_dict's form: the seat's own mapping
                    values[key] = Seat.from_mapping(value, source)  # type: ignore[arg-type]
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{source}: {key} must be a number, got {value!r}")
        try:
            car = cls(**values)  # type: ignore[arg-type]  # each checked a number above
        except ValueError as e:
            raise InputError(f"{source}: {e}") from None
        return car._given_as(frozenset(values))

    def _given_as(self, keys: frozenset | None) -> HalfCar:
        # not a field: it takes no part in equality, hashing, as_dict or the JSON
        object.__setattr__(self, "_given", keys)
        return self

    @property
    def given_keys(self) -> frozenset | None:
        """The fields a file or mapping gave, or None for a car built otherwise.

        :meth:`from_mapping` and :meth:`from_toml` record them (the others are Table 2's
        defaults); :meth:`with_tire_stiffness` adds the tyres.  What a report needs to say
        whether a value equal to Table 2's was given or left out; it takes no part in
        equality (two cars with the same values are equal).

        Examples
        --------
        >>> sorted(HalfCar.from_mapping({"body_mass": 800.0}).given_keys)
        ['body_mass']
        >>> HalfCar().given_keys is None
        True
        """
        return self.__dict__.get("_given")

    @classmethod
    def from_toml(cls, path: str | os.PathLike) -> HalfCar:
        """Read a ``[vehicle]`` table of the field names (SI units) and an optional ``[seat]``.

        The ``[seat]`` table beside ``[vehicle]`` holds :class:`Seat`'s fields.

        Parameters
        ----------
        path : str or os.PathLike
            The TOML file (at most ``VEHICLE_FILE_MAX`` bytes, UTF-8 with or without BOM).

        Returns
        -------
        HalfCar
            The car; keys the file leaves out keep the Table 2 defaults.

        Raises
        ------
        TypeError
            If ``path`` is not a str or path-like.
        ValueError
            If the file cannot be read or parsed, has no ``[vehicle]`` table (a ``[seat]``
            alone is refused: it needs the car it sits in), or a key is unknown, missing
            (of the seat), not a number or out of range (the message names the file and
            key).
        """
        data = read_toml(path, VEHICLE_FILE_MAX, f"vehicle file {path}",
                         hint=" (see `halfcar vehicle` for the format)",
                         limit_name="VEHICLE_FILE_MAX")
        return cls.from_data(data, path)

    @classmethod
    def from_data(cls, data: Mapping, path: str | os.PathLike) -> HalfCar:
        """The car of a vehicle file's parsed TOML (:meth:`from_toml`'s checks).

        Parameters
        ----------
        data : mapping
            The file's tables.
        path : str or os.PathLike
            The file, named by the messages.

        Returns
        -------
        HalfCar
            The car.

        Raises
        ------
        ValueError
            As :meth:`from_toml`.
        """
        extra = [k for k in data if k not in ("vehicle", "seat")]
        if "vehicle" not in data or not isinstance(data["vehicle"], dict) or extra:
            seat = " (a [seat] needs the [vehicle] it sits in; an empty [vehicle] is Table " \
                   "2's car)" if "seat" in data and "vehicle" not in data else ""
            raise InputError(f"vehicle file {path}: the file must hold exactly one [vehicle] "
                             f"table, and optionally a [seat] table"
                             f"{'' if not extra else f', found {extra[0]!r}'}{seat}")
        if "seat" in data["vehicle"]:
            raise InputError(f"vehicle file {path}: the seat is a table of its own, [seat], "
                             "beside [vehicle], not a key of it")
        if "seat" in data and not isinstance(data["seat"], dict):
            raise InputError(f"vehicle file {path}: seat must be a [seat] table of "
                             f"{', '.join(SEAT_REQUIRED)} (and optionally driver_mass), got "
                             f"{shown(data['seat'])}")
        values = dict(data["vehicle"])
        if "seat" in data:
            values["seat"] = Seat.from_mapping(data["seat"], f"vehicle file {path}: [seat]")
        return cls.from_mapping(values, f"vehicle file {path}")

    def as_dict(self) -> dict:
        """Serialise the car: the one form used for JSON inputs and checkpoints.

        Returns
        -------
        dict
            ``{field: value}`` in SI units, ``seat`` as the seat's own dict (or None);
            :meth:`from_mapping` inverts it.
        """
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["seat"] = None if self.seat is None else self.seat.as_dict()
        return out

    def changes(self, base: HalfCar | None = None) -> dict:
        """The fields that differ from ``base``.

        Parameters
        ----------
        base : HalfCar, optional
            The car to compare with; the Table 2 defaults when omitted.

        Returns
        -------
        dict
            ``{field: value}`` of this car's differing fields, SI units.
        """
        base = HalfCar() if base is None else base
        return {k: v for k, v in self.as_dict().items() if v != getattr(base, k)}

    def describe(self, name: str = "") -> str:
        """Which car this is, in words: the values that differ from Table 2.

        Parameters
        ----------
        name : str, default ""
            Where the car comes from (a file or a load case's name), said first.

        Returns
        -------
        str
            ``"Table 2 car (tyres 200 kN/m, ...)"``, or ``"laden.toml: body_mass 850 kg
            (the rest as Table 2)"``; "the rest as Table 2" only when keys were left out
            (:attr:`given_keys`), else the other values are said to equal Table 2's.

        Examples
        --------
        >>> HalfCar().describe()
        'Table 2 car (tyres 200 kN/m, our choice: Table 2 gives none)'
        >>> HalfCar.from_mapping({"body_mass": 850.0}).describe("laden")
        'laden: body_mass 850 kg (the rest as Table 2)'
        """
        changed = self.changes()
        where = f"{name}: " if name else ""
        given = self.given_keys or frozenset()
        # the installation's defaults (a strut at the wheel on a rigid mount, an undamped
        # tyre) are not Table 2's values: they are not "the rest"
        keys = {k for k in self.as_dict() if k not in INSTALLATION + ("seat",) or k in changed}
        every = given >= keys
        if not changed:
            kt = self.front_tire_stiffness
            if every:
                return f"{where}every key given, each equal to Table 2's (tyres {kt / 1e3:g} kN/m)"
            tyres = ("" if {"front_tire_stiffness", "rear_tire_stiffness"} <= given
                     else ", our choice: Table 2 gives none")
            return f"{where}Table 2 car (tyres {kt / 1e3:g} kN/m{tyres})"
        parts = [self.seat.describe() if k == "seat" and self.seat is not None else
                 f"{k} {v:g}" + ("" if VEHICLE_RANGE[k][2] == "-" else f" {VEHICLE_RANGE[k][2]}")
                 for k, v in changed.items()]
        rest = ("" if len(changed) == len(keys) else
                " (every other key given, each equal to Table 2's)" if every else
                " (the rest as Table 2)")
        return f"{where}" + ", ".join(parts) + rest

    def to_toml(self) -> str:
        """This car as a ``[vehicle]`` TOML table (and its ``[seat]``), with units in comments.

        Returns
        -------
        str
            The text of a vehicle file that :meth:`from_toml` reads back.
        """
        notes = {"a": "m, CG to front axle", "b": "m, CG to rear axle",
                 "front_motion_ratio": "strut travel per wheel travel",
                 "rear_motion_ratio": "strut travel per wheel travel"}
        lines = ["# halfcar vehicle file: SI units; missing keys keep the defaults "
                 "(the paper's Table 2, tyres 200 kN/m)", "[vehicle]"]
        for f in fields(self):
            if f.name == "seat":
                continue
            value, note = getattr(self, f.name), notes.get(f.name, VEHICLE_RANGE[f.name][2])
            lines.append(f"# {f.name} = 1e6  # N/m; absent: a rigid mount" if value is None
                         else f"{f.name} = {value!r}  # {note}")
        if self.seat is not None:
            seat_notes = {"position": "m ahead of the CG", "driver_mass": "kg, moving with "
                          "the seat"}
            lines += ["", "# the seat on its cushion, at a point of the body", "[seat]"]
            lines += [f"{k} = {v!r}  # {seat_notes.get(k) or SEAT_RANGE[k][2]}"
                      for k, v in self.seat.as_dict().items()]
        else:  # how to add one (comments: the file reads back as this car)
            lines += ["", "# a seat on its cushion at a body point (outputs seat_acc, "
                      "seat_acc_wk, seat_value):", "# [seat]", "# mass = 15.0  # kg",
                      "# stiffness = 30000.0  # N/m", "# damping = 600.0  # N s/m",
                      "# position = 0.3  # m ahead of the CG", "# driver_mass = 75.0  # kg"]
        return "\n".join(lines) + "\n"

    @property
    def corner_masses(self) -> np.ndarray:
        """Sprung mass carried by the front and the rear strut, ``[m b, m a]/(a + b)``, kg.

        With a seat of mass ``m_s`` (seat and driver) at ``x`` m ahead of the CG, its
        share too: ``+ m_s [b + x, a - x]/(a + b)`` (the balance of forces and of moments
        about either axle; the cushion carries the seat's weight onto the body there).
        """
        masses = self.body_mass * np.array([self.b, self.a]) / self.wheelbase
        if self.seat is not None:
            x = self.seat.position
            masses = masses + self.seat.total_mass * np.array([self.b + x, self.a - x]) \
                / self.wheelbase
        return masses

    @property
    def corner_loads(self) -> np.ndarray:
        """Static load the body puts on the front and the rear wheel, N.

        ``g m [b, a]/(a + b)``, from the balance of forces and of moments about the CG at
        rest, plus a seat's share ``g m_s [b + x, a - x]/(a + b)`` (:attr:`corner_masses`);
        the strut's own load is this over the motion ratio (:attr:`strut_loads`).
        """
        return GRAVITY * self.corner_masses

    @property
    def strut_loads(self) -> np.ndarray:
        """Static load of the front and the rear strut, N.

        :attr:`corner_loads` over the motion ratio (the strut's lever: a strut moving ``r``
        times the wheel carries ``1/r`` of its load); equal to :attr:`corner_loads` at
        ``r = 1``.
        """
        return self.corner_loads / self.motion_ratios

    @property
    def wheel_loads(self) -> np.ndarray:
        """Static load of the front and the rear tyre on the road, N.

        The body's corner load plus the unsprung weight, shape (2,).
        """
        return self.corner_loads + GRAVITY * np.array([self.front_unsprung_mass,
                                                       self.rear_unsprung_mass])

    @property
    def motion_ratios(self) -> np.ndarray:
        """``[r_f, r_r]``: strut travel per unit wheel travel, ``-``."""
        return np.array([self.front_motion_ratio, self.rear_motion_ratio])

    @property
    def tire_damping(self) -> np.ndarray:
        """``[c_tf, c_tr]``, N s/m."""
        return np.array([self.front_tire_damping, self.rear_tire_damping])

    @property
    def tire_dampings(self) -> np.ndarray:
        """``[c_tf, c_tr]``, N s/m, one per axle (every vehicle model's name)."""
        return self.tire_damping

    @property
    def tire_stiffnesses(self) -> np.ndarray:
        """``[k_tf, k_tr]``, N/m, one per axle (every vehicle model's name)."""
        return self.tire_stiffness

    def top_mount(self, axle: str) -> tuple[float, float] | None:
        """The top mount of one axle: ``(k_m, c_m)`` (N/m, N s/m), or None when rigid.

        Parameters
        ----------
        axle : {"front", "rear"}
            Which strut's mount.

        Returns
        -------
        tuple of float, or None
            ``(k_m, c_m)``, or None for a rigid mount.
        """
        k = getattr(self, f"{axle}_top_mount_stiffness")
        return None if k is None else (k, getattr(self, f"{axle}_top_mount_damping"))

    @property
    def struts_off_the_wheel(self) -> bool:
        """Whether a strut moves otherwise than its wheel.

        True for a motion ratio other than 1 or a top mount: the strut's travel then
        differs from the wheel's.
        """
        return bool(np.any(self.motion_ratios != 1.0)) or any(
            self.top_mount(ax) is not None for ax in AXLES)

    def with_tire_stiffness(self, kt: float) -> HalfCar:
        """Return a copy with both tyre stiffnesses set to ``kt``.

        Parameters
        ----------
        kt : float
            Tyre stiffness of both axles, N/m.

        Returns
        -------
        HalfCar
            The copy (validated like any car).
        """
        given = self.given_keys
        return replace(self, front_tire_stiffness=kt, rear_tire_stiffness=kt)._given_as(
            None if given is None else given | {"front_tire_stiffness", "rear_tire_stiffness"})

    # -- the pieces of every model ---------------------------------------------------------
    def installed(self, axle: str, network: Network | str,
                  params: np.ndarray) -> tuple[Network, np.ndarray]:
        """The strut of one axle as the wheel sees it (the port model's installation).

        The strut network in series with the top mount (``(network) - k_mount``, or
        ``(network) - (k_mount | c_mount)`` with mount damping), every element value
        times ``r^2`` (``r`` the motion ratio): a strut moving ``r`` times the wheel with
        force ``F`` pushes the wheel with ``r F``, so its admittance at the wheel is
        ``r^2 Y(s)``, and scaling every spring, damper and inerter of a network by ``r^2``
        scales its admittance by ``r^2``.

        Parameters
        ----------
        axle : {"front", "rear"}
            Which strut.
        network : Network or str
            The strut's network.
        params : ndarray, shape (N, p)
            Its element values at the strut (N/m, N s/m, kg), in ``network.names`` order.

        Returns
        -------
        network : Network
            The network at the wheel (``network`` itself without a mount).
        params : ndarray, shape (N, p) or (N, p + 1 or 2)
            Its values at the wheel (``params`` itself at ``r = 1`` without a mount).

        Raises
        ------
        ValueError
            If the network uses a name the mount reserves (:data:`MOUNT_NAMES`).
        """
        return install(network, params, getattr(self, f"{axle}_motion_ratio"),
                       self.top_mount(axle), f"{axle}_")

    def levers(self) -> tuple[np.ndarray, np.ndarray]:
        """Lever vectors of the front and the rear strut.

        Returns
        -------
        g_f, g_r : ndarray, shape (4,)
            Strut extension ``x = g . q`` (m) from ``q = [z_v, phi, z_f, z_r]``.
        """
        return (np.array([1.0, -self.a, -1.0, 0.0]), np.array([1.0, self.b, 0.0, -1.0]))

    def point_lever(self, x: float) -> np.ndarray:
        """Row giving the vertical displacement of a body point.

        Parameters
        ----------
        x : float
            Position of the point ahead of the centre of gravity, m (negative behind it).

        Returns
        -------
        ndarray, shape (4,)
            Row ``r`` with displacement ``r . q`` (m), ``r = [1, -x, 0, 0]``.
        """
        return np.array([1.0, -float(x), 0.0, 0.0])

    def mass_matrix(self) -> np.ndarray:
        """Mass matrix of ``q = [z_v, phi, z_f, z_r]``.

        Returns
        -------
        ndarray, shape (4, 4)
            ``diag(m_v, I_v, m_f, m_r)``, kg and kg m^2.
        """
        return np.diag([self.body_mass, self.pitch_inertia, self.front_unsprung_mass,
                        self.rear_unsprung_mass])

    @property
    def tire_stiffness(self) -> np.ndarray:
        """``[k_tf, k_tr]``, N/m."""
        return np.array([self.front_tire_stiffness, self.rear_tire_stiffness])

    def tire_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Tyre stiffness and road input matrices: ``K_t q = T_w z_w`` at rest.

        The generalised tyre force is ``T_w z_w - K_t q`` with road elevations
        ``z_w = [z_wf, z_wr]`` (m).

        Returns
        -------
        K_t : ndarray, shape (4, 4)
            Tyre stiffness on the coordinates, N/m.
        T_w : ndarray, shape (4, 2)
            Road elevations to generalised forces, N/m.
        """
        kt = self.tire_stiffness
        Kt = np.diag([0.0, 0.0, *kt])
        Tw = np.zeros((N_COORDS, 2))
        Tw[2, 0], Tw[3, 1] = kt
        return Kt, Tw

    def tire_damping_matrix(self) -> np.ndarray:
        """Tyre damping on the coordinates.

        Returns
        -------
        ndarray, shape (4, 4)
            ``diag(0, 0, c_tf, c_tr)``, N s/m.
        """
        return np.diag([0.0, 0.0, *self.tire_damping])

    def tire_road_velocity(self) -> np.ndarray:
        """Road velocities to generalised forces through the tyre dampers.

        The tyre force is ``k_t (z_w - z) + c_t (z_w' - z')``.  The models take road
        elevations only: with ``x' = A x + E z_w + F z_w'`` (``F`` this matrix through the
        inverse mass matrix, on the velocity rows) they use the state ``x~ = x - F z_w``,
        for which ``x~' = A x~ + (E + A F) z_w`` exactly (``F z_w'`` cancels); the
        velocity states are then ``q' - M^-1 F_c z_w``, the positions unchanged.

        Returns
        -------
        ndarray, shape (4, 2)
            ``F_c``, N s/m: ``c_tf`` and ``c_tr`` on the wheel rows.
        """
        Tc = np.zeros((N_COORDS, 2))
        Tc[2, 0], Tc[3, 1] = self.tire_damping
        return Tc

    def output_rows(self, pos: np.ndarray, acc: np.ndarray,
                    acc_road: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows of the six outputs of :data:`lti.model.OUTPUTS` from the coordinates.

        Parameters
        ----------
        pos : ndarray, shape (..., 4, n)
            Maps the state to ``q`` (m, rad).
        acc : ndarray, shape (..., 4, n)
            Maps the state to ``q''``.
        acc_road : ndarray, shape (..., 4, 2)
            Direct feed of the road elevations into ``q''``.

        Returns
        -------
        C : ndarray, shape (..., 6, n)
            Output rows on the state.
        D : ndarray, shape (..., 6, 2)
            Direct feed of the road elevations: ``y = C x + D z_w`` gives the body and
            pitch acceleration (m/s^2, rad/s^2), front and rear travel ``g . q`` (m), front
            and rear dynamic tyre load ``k_t (z_w - z)`` (N).
        """
        gf, gr = self.levers()
        kt = self.tire_stiffness
        shape = pos.shape[:-2]
        n = pos.shape[-1]
        C = np.zeros(shape + (6, n))
        D = np.zeros(shape + (6, 2))
        C[..., 0:2, :] = acc[..., 0:2, :]
        D[..., 0:2, :] = acc_road[..., 0:2, :]
        C[..., 2, :] = np.einsum("i,...in->...n", gf, pos)
        C[..., 3, :] = np.einsum("i,...in->...n", gr, pos)
        C[..., 4, :] = -kt[0] * pos[..., 2, :]
        C[..., 5, :] = -kt[1] * pos[..., 3, :]
        D[..., 4, 0], D[..., 5, 1] = kt
        return C, D
