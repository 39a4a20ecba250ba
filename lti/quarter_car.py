"""The quarter car: one corner's sprung and unsprung mass, one strut, one tyre.

The literature's standard benchmark (Smith & Wang 2004 compare inerter struts on it) and an
engineer's first sanity check.  A vehicle model beside :class:`lti.vehicle.HalfCar`: it
gives the same pieces (levers, mass matrix, tyre matrices, output rows), so the port model
of :mod:`lti.model` and the exact RMS of :mod:`lti.norm` build it as they build the half
car, and its outputs are the registry's quarter-car ones (:func:`lti.outputs.names` with
``car="quarter"``): ``body_acc``, ``travel``, ``tire_load``, then ``seat_acc`` with a seat.

Coordinates and signs
---------------------
``q = [z_b, z_u]``: the sprung (body) and the unsprung mass (m, up positive).  The
strut's extension is ``x = z_b - z_u`` at the wheel (``g = [1, -1]``); its force, positive in
tension, pulls the body down and the wheel up::

    m_s z_b'' = -F
    m_u z_u'' =  F - k_t (z_u - z_w) - c_t (z_u' - z_w')

with the road elevation ``z_w`` (m) the one input.  A seat stands on the sprung mass.

The half car decouples into two such corners when ``pitch_inertia = body_mass a b`` and
the road inputs are independent (``tests/test_quarter_car.py`` checks it to 1e-9): the
default corner is the front of the paper's Table 2 car, sprung mass ``690 x 1.5 / 2.8``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ._validate import shown, validate_fields
from .errors import InputError, InputTypeError
from .files import read_toml
from .network import Network
from .road import Road
from .vehicle import (
    DEFAULT_TIRE_STIFFNESS,
    GRAVITY,
    SEAT_REQUIRED,
    VEHICLE_FILE_MAX,
    VEHICLE_RANGE,
    HalfCar,
    Seat,
    install,
)

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from .full_car import FullCar

__all__ = ["QuarterCar", "QUARTER_RANGE", "read_vehicle", "read_vehicles", "DEFAULT_SPRUNG_MASS",
           "check_vehicle"]

#: The default sprung mass: the front corner of the paper's Table 2 car, ``m b / (a + b)``
#: = 690 kg x 1.5 m / 2.8 m, kg.
DEFAULT_SPRUNG_MASS = 690.0 * 1.5 / 2.8

#: Supported quarter-car parameters, ``(low, high, unit)``: the half car's ranges
#: (``lti.vehicle.VEHICLE_RANGE``) for the same quantities.
QUARTER_RANGE = {
    "sprung_mass": VEHICLE_RANGE["body_mass"],
    "unsprung_mass": VEHICLE_RANGE["front_unsprung_mass"],
    "tire_stiffness": VEHICLE_RANGE["front_tire_stiffness"],
    "tire_damping": VEHICLE_RANGE["front_tire_damping"],
    "motion_ratio": VEHICLE_RANGE["front_motion_ratio"],
    "top_mount_stiffness": VEHICLE_RANGE["front_top_mount_stiffness"],
    "top_mount_damping": VEHICLE_RANGE["front_top_mount_damping"],
}
_NONNEGATIVE = ("tire_damping", "top_mount_damping")
_INSTALLATION = ("motion_ratio", "tire_damping", "top_mount_stiffness", "top_mount_damping")


@dataclass(frozen=True)
class QuarterCar:
    """Quarter-car parameters: a sprung mass on one strut, an unsprung mass on one tyre.

    Defaults are the front corner of the paper's Table 2 car (sprung mass
    :data:`DEFAULT_SPRUNG_MASS`, the front unsprung mass, tyres 200 kN/m: our choice, as on
    the half car).

    Parameters
    ----------
    sprung_mass : float
        ``m_s``, the body mass the strut carries, kg.
    unsprung_mass : float
        ``m_u``, kg.
    tire_stiffness : float
        ``k_t``, N/m.
    tire_damping : float, default 0
        ``c_t``, N s/m, in parallel with the tyre spring; ``tire_load`` stays the spring's
        part ``k_t (z_w - z_u)`` (a tyre damper's force is white under an ISO 8608 road).
    motion_ratio : float, default 1
        Strut travel per unit wheel travel (``-``, 0.1 to 10); the strut's elements act at
        the wheel as ``r^2`` times their values (:func:`lti.vehicle.install`).
    top_mount_stiffness : float or None, default None
        ``k_m``, N/m, a mount in series with the strut; None: rigid.
    top_mount_damping : float, default 0
        ``c_m``, N s/m, in parallel with the mount's stiffness (needs one).
    seat : Seat or None, default None
        A seat on its cushion on the sprung mass (its ``position`` must be 0: the quarter
        car's body is a point).

    Raises
    ------
    TypeError
        If a field is not a real number, or the seat not a :class:`lti.vehicle.Seat`.
    ValueError
        If a field is not finite and positive (non-negative for the dampers), lies outside
        :data:`QUARTER_RANGE`, a mount damper has no mount spring, or the seat's position
        is not 0; the message names the field.

    Examples
    --------
    >>> car = QuarterCar()
    >>> round(car.sprung_mass, 3), car.axles
    (369.643, ('front',))
    >>> np.round(car.strut_loads, 1)  # the sprung weight, N
    array([3625.])
    """

    sprung_mass: float = DEFAULT_SPRUNG_MASS
    unsprung_mass: float = 40.0
    tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    tire_damping: float = 0.0
    motion_ratio: float = 1.0
    top_mount_stiffness: float | None = None
    top_mount_damping: float = 0.0
    seat: Seat | None = None

    kind: ClassVar[str] = "quarter"
    #: One strut: a design's front values (``--front``, alias ``--strut``).
    axles: ClassVar[tuple[str, ...]] = ("front",)
    coordinates: ClassVar[tuple[str, ...]] = ("z_b", "z_u")
    inputs: ClassVar[tuple[str, ...]] = ("road",)
    wheels: ClassVar[tuple[int, ...]] = (1,)

    def __post_init__(self) -> None:
        names = [n for n in QUARTER_RANGE if not (n == "top_mount_stiffness"
                                                   and self.top_mount_stiffness is None)]
        validate_fields(self, positive=[n for n in names if n not in _NONNEGATIVE],
                        nonnegative=_NONNEGATIVE)
        for name, (lo, hi, unit) in QUARTER_RANGE.items():
            v = getattr(self, name)
            if v is not None and not lo <= v <= hi:
                unit = "" if unit == "-" else f" {unit}"
                raise InputError(f"{name} must lie between {lo:g} and {hi:g}{unit}, got {v:g}")
        if self.top_mount_damping > 0 and self.top_mount_stiffness is None:
            raise InputError("top_mount_damping needs top_mount_stiffness: a mount of a damper "
                             "alone cannot carry the car, got top_mount_damping = "
                             f"{self.top_mount_damping:g} N s/m and no stiffness")
        if self.seat is not None:
            if not isinstance(self.seat, Seat):
                raise InputTypeError(f"seat must be a Seat or None, got {shown(self.seat)}")
            if self.seat.position != 0:
                raise InputError("seat.position must be 0 on a quarter car (its body is one "
                                 f"mass, not a beam), got {self.seat.position:g} m")

    # -- files -------------------------------------------------------------------------------
    @classmethod
    def from_mapping(cls, values: Mapping[str, object],
                     source: str = "quarter_car") -> QuarterCar:
        """A quarter car from ``{field: value}``; missing fields keep the defaults.

        Parameters
        ----------
        values : mapping of str to float
            Field name to value, SI units; ``seat`` a :class:`lti.vehicle.Seat` or its
            mapping (``position`` may be left out: 0).
        source : str, default 'quarter_car'
            The prefix of every error message.

        Returns
        -------
        QuarterCar
            The car.

        Raises
        ------
        ValueError
            For an unknown key, a non-number or an out-of-range value, naming the key and
            ``source``.
        """
        names = [f.name for f in fields(cls)]
        values = dict(values)
        for key, value in values.items():
            if key not in names:
                raise InputError(f"{source}: unknown key {shown(key)}; the keys are "
                                 f"{', '.join(names)}")
            if value is None and key in ("top_mount_stiffness", "seat"):
                continue
            if key == "seat":
                if not isinstance(value, Seat):  # a mapping's position may be left out: 0
                    given = {"position": 0.0, **value} if isinstance(value, Mapping) else value
                    values[key] = Seat.from_mapping(given, source)  # type: ignore[arg-type]
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{source}: {key} must be a number, got {shown(value)}")
        try:
            return cls(**values)  # type: ignore[arg-type]  # each checked above
        except ValueError as e:
            raise InputError(f"{source}: {e}") from None

    def as_dict(self) -> dict:
        """Serialise the car (JSON inputs): ``{field: value}``, SI, ``seat`` as a dict.

        Returns
        -------
        dict
            :meth:`from_mapping` inverts it.
        """
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["seat"] = None if self.seat is None else self.seat.as_dict()
        return out

    def changes(self, base: QuarterCar | None = None) -> dict:
        """The fields that differ from ``base`` (the defaults when omitted), SI.

        Parameters
        ----------
        base : QuarterCar, optional
            The car compared with.

        Returns
        -------
        dict
            ``{field: value}``.
        """
        base = QuarterCar() if base is None else base
        return {k: v for k, v in self.as_dict().items() if v != getattr(base, k)}

    def describe(self, name: str = "") -> str:
        """The car in words: the quarter car and its values.

        Parameters
        ----------
        name : str, default ""
            Where it comes from (a file), said first.

        Returns
        -------
        str
            E.g. ``"quarter car: sprung 369.6 kg, unsprung 40 kg, tyre 200 kN/m"``.
        """
        where = f"{name}: " if name else ""
        parts = [f"sprung {self.sprung_mass:.4g} kg", f"unsprung {self.unsprung_mass:.4g} kg",
                 f"tyre {self.tire_stiffness / 1e3:.4g} kN/m"]
        if self.tire_damping:
            parts.append(f"tyre damping {self.tire_damping:g} N s/m")
        if self.motion_ratio != 1.0:
            parts.append(f"motion ratio {self.motion_ratio:g}")
        if self.top_mount_stiffness is not None:
            parts.append(f"top mount {self.top_mount_stiffness / 1e3:g} kN/m, "
                         f"{self.top_mount_damping:g} N s/m")
        if self.seat is not None:
            parts.append(self.seat.describe().replace(" at 0 m ahead of the CG", ""))
        return f"{where}quarter car: " + ", ".join(parts)

    def to_toml(self) -> str:
        """This car as a ``[quarter_car]`` TOML table (and its ``[seat]``), units in comments.

        Returns
        -------
        str
            The text of a vehicle file that :func:`read_vehicle` reads back.
        """
        lines = ["# halfcar quarter-car file: SI units; missing keys keep the defaults (the "
                 "front corner of the paper's Table 2 car, tyres 200 kN/m)", "[quarter_car]"]
        for f in fields(self):
            value, unit = getattr(self, f.name), QUARTER_RANGE.get(f.name, ("", "", ""))[2]
            unit = "strut travel per wheel travel" if unit == "-" else unit
            if f.name != "seat":
                lines.append(f"# {f.name} = 1e6  # N/m; absent: a rigid mount" if value is None
                             else f"{f.name} = {value!r}  # {unit}")
        if self.seat is not None:  # on the sprung mass: no position
            lines += ["", "# the seat on its cushion, on the sprung mass", "[seat]"]
            lines += [f"{k} = {v!r}" for k, v in self.seat.as_dict().items() if k != "position"]
        else:  # how to add one (comments: the file reads back as this car)
            lines += ["", "# a seat on its cushion on the sprung mass (outputs seat_acc, "
                      "seat_acc_wk, seat_value):", "# [seat]", "# mass = 15.0  # kg",
                      "# stiffness = 30000.0  # N/m", "# damping = 600.0  # N s/m",
                      "# driver_mass = 75.0  # kg"]
        return "\n".join(lines) + "\n"

    def with_tire_stiffness(self, kt: float) -> QuarterCar:
        """A copy with the tyre stiffness ``kt``, N/m.

        Parameters
        ----------
        kt : float
            N/m.

        Returns
        -------
        QuarterCar
            The copy.
        """
        return replace(self, tire_stiffness=kt)

    # -- statics -----------------------------------------------------------------------------
    @property
    def corner_masses(self) -> np.ndarray:
        """``[m_s]`` (with a seat, its mass too), kg, shape (1,)."""
        seat = 0.0 if self.seat is None else self.seat.total_mass
        return np.array([self.sprung_mass + seat])

    @property
    def corner_loads(self) -> np.ndarray:
        """The sprung weight on the wheel, N, shape (1,)."""
        return GRAVITY * self.corner_masses

    @property
    def strut_loads(self) -> np.ndarray:
        """The strut's load, :attr:`corner_loads` over the motion ratio, N, shape (1,)."""
        return self.corner_loads / self.motion_ratio

    @property
    def wheel_loads(self) -> np.ndarray:
        """The tyre's static load, sprung and unsprung weight, N, shape (1,)."""
        return self.corner_loads + GRAVITY * self.unsprung_mass

    @property
    def motion_ratios(self) -> np.ndarray:
        """``[r]``, shape (1,)."""
        return np.array([self.motion_ratio])

    @property
    def tire_stiffnesses(self) -> np.ndarray:
        """``[k_t]``, N/m, shape (1,)."""
        return np.array([self.tire_stiffness])

    @property
    def tire_dampings(self) -> np.ndarray:
        """``[c_t]``, N s/m, shape (1,)."""
        return np.array([self.tire_damping])

    def top_mount(self, axle: str = "front") -> tuple[float, float] | None:
        """The top mount ``(k_m, c_m)`` (N/m, N s/m), or None when rigid.

        Parameters
        ----------
        axle : {"front"}
            The one strut.

        Returns
        -------
        tuple of float, or None
            The mount.
        """
        k = self.top_mount_stiffness
        return None if k is None else (k, self.top_mount_damping)

    @property
    def struts_off_the_wheel(self) -> bool:
        """Whether the strut moves otherwise than the wheel (a ratio or a mount)."""
        return self.motion_ratio != 1.0 or self.top_mount_stiffness is not None

    @property
    def input_lag(self) -> float:
        """0 m: one wheel (the models' second input column, and so its lag, is nothing)."""
        return 0.0

    def input_delay(self, road: Road, speed: float) -> float:
        """0: one wheel, one road input (the models' second input column is zero).

        Parameters
        ----------
        road : lti.road.Road
            The road (the speed is checked by it).
        speed : float
            m/s.

        Returns
        -------
        float
            0.0, s.
        """
        road.delay(1.0, speed)  # the speed's check
        return 0.0

    # -- the pieces of the model -------------------------------------------------------------
    def installed(self, axle: str, network: Network | str,
                  params: np.ndarray) -> tuple[Network, np.ndarray]:
        """The strut as the wheel sees it (:func:`lti.vehicle.install`).

        Parameters
        ----------
        axle : {"front"}
            The one strut.
        network : Network or str
            Its network.
        params : ndarray, shape (N, p)
            Its values at the strut (N/m, N s/m, kg).

        Returns
        -------
        network : Network
            At the wheel (with the mount in series).
        params : ndarray
            At the wheel (times ``r^2``).
        """
        return install(network, params, self.motion_ratio, self.top_mount(), "")

    def levers(self) -> tuple[np.ndarray]:
        """The strut's lever.

        Returns
        -------
        tuple of one ndarray, shape (2,)
            ``g = [1, -1]``: the extension ``x = g . q = z_b - z_u``, m.
        """
        return (np.array([1.0, -1.0]),)

    def point_lever(self, x: float = 0.0) -> np.ndarray:
        """The row of the body's displacement (the body is one mass).

        Parameters
        ----------
        x : float, default 0
            A seat's position, m; unused (a quarter car's seat stands at 0).

        Returns
        -------
        ndarray, shape (2,)
            ``[1, 0]``.
        """
        return np.array([1.0, 0.0])

    def mass_matrix(self) -> np.ndarray:
        """The mass matrix of ``q = [z_b, z_u]``.

        Returns
        -------
        ndarray, shape (2, 2)
            ``diag(m_s, m_u)``, kg.
        """
        return np.diag([self.sprung_mass, self.unsprung_mass])

    def tire_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Tyre stiffness and road input matrices: ``K_t q = T_w z_w`` at rest.

        Returns
        -------
        K_t : ndarray, shape (2, 2)
            ``diag(0, k_t)``, N/m.
        T_w : ndarray, shape (2, 1)
            ``[0, k_t]^T``, N/m.
        """
        return np.diag([0.0, self.tire_stiffness]), np.array([[0.0], [self.tire_stiffness]])

    def tire_damping_matrix(self) -> np.ndarray:
        """Tyre damping on the coordinates.

        Returns
        -------
        ndarray, shape (2, 2)
            ``diag(0, c_t)``, N s/m.
        """
        return np.diag([0.0, self.tire_damping])

    def tire_road_velocity(self) -> np.ndarray:
        """The road velocity to generalised forces through the tyre damper.

        As :meth:`lti.vehicle.HalfCar.tire_road_velocity`.

        Returns
        -------
        ndarray, shape (2, 1)
            ``F_c = [0, c_t]^T``, N s/m.
        """
        return np.array([[0.0], [self.tire_damping]])

    def output_rows(self, pos: np.ndarray, acc: np.ndarray,
                    acc_road: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows of ``body_acc``, ``travel`` and ``tire_load`` from the coordinates.

        Parameters
        ----------
        pos, acc : ndarray, shape (..., 2, n)
            Map the state to ``q`` (m) and to ``q''`` (m/s^2).
        acc_road : ndarray, shape (..., 2, 1)
            Direct feed of the road elevation into ``q''``.

        Returns
        -------
        C : ndarray, shape (..., 3, n)
        D : ndarray, shape (..., 3, 1)
            ``z_b''`` (m/s^2), ``z_b - z_u`` (m), ``k_t (z_w - z_u)`` (N).
        """
        shape, n = pos.shape[:-2], pos.shape[-1]
        C, D = np.zeros(shape + (3, n)), np.zeros(shape + (3, 1))
        C[..., 0, :], D[..., 0, :] = acc[..., 0, :], acc_road[..., 0, :]
        C[..., 1, :] = pos[..., 0, :] - pos[..., 1, :]
        C[..., 2, :], D[..., 2, 0] = -self.tire_stiffness * pos[..., 1, :], self.tire_stiffness
        return C, D


def read_vehicle(path: str | os.PathLike) -> HalfCar | QuarterCar | FullCar:
    """Read a vehicle file: a ``[vehicle]``, ``[quarter_car]`` or ``[full_car]`` table.

    Either with an optional ``[seat]`` beside it (on a quarter car its ``position`` may be
    left out: the seat stands on the sprung mass).

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file (at most ``VEHICLE_FILE_MAX`` bytes).

    Returns
    -------
    HalfCar or QuarterCar
        The car.

    Raises
    ------
    ValueError
        As :meth:`lti.vehicle.HalfCar.from_toml`, and for a file with both tables.
    """
    data = read_toml(path, VEHICLE_FILE_MAX, f"vehicle file {path}",
                     hint=" (see `halfcar vehicle` for the format)",
                     limit_name="VEHICLE_FILE_MAX")
    if "full_car" in data:
        from .full_car import FullCar  # lazy: as in check_vehicle

        extra = [k for k in data if k != "full_car"]
        if extra or not isinstance(data["full_car"], dict):
            raise InputError(f"vehicle file {path}: a full car's file holds one [full_car] "
                             "table" + (f", found {str(extra[0])[:40]!r}" if extra else ""))
        return FullCar.from_mapping(data["full_car"], f"vehicle file {path}: [full_car]")
    if "quarter_car" not in data:
        return HalfCar.from_data(data, path)
    extra = [k for k in data if k not in ("quarter_car", "seat")]
    if extra or not isinstance(data["quarter_car"], dict):
        raise InputError(f"vehicle file {path}: a quarter car's file holds one [quarter_car] "
                         "table, and optionally a [seat] table"
                         + (f", found {extra[0]!r}" if extra else ""))
    if "seat" in data["quarter_car"]:
        raise InputError(f"vehicle file {path}: the seat is a table of its own, [seat], "
                         "beside [quarter_car], not a key of it")
    values = dict(data["quarter_car"])
    if "seat" in data:
        if not isinstance(data["seat"], dict):
            raise InputError(f"vehicle file {path}: seat must be a [seat] table of "
                             f"{', '.join(SEAT_REQUIRED)}, got {shown(data['seat'])}")
        values["seat"] = Seat.from_mapping({"position": 0.0, **data["seat"]},
                                           f"vehicle file {path}: [seat]")
    return QuarterCar.from_mapping(values, f"vehicle file {path}: [quarter_car]")


def read_vehicles(files: Sequence[str | os.PathLike],
                  tire_stiffness: float | None = None) -> list[HalfCar | QuarterCar | FullCar]:
    """The cars of vehicle files (:func:`read_vehicle`), or Table 2's car for none.

    Parameters
    ----------
    files : sequence of str or os.PathLike
        The files, in order (one load case each).
    tire_stiffness : float, optional
        A tyre stiffness for every car's tyres, N/m (``with_tire_stiffness``); None keeps
        each file's.

    Returns
    -------
    list of HalfCar or QuarterCar
        One car per file; ``[HalfCar()]`` for no file.

    Raises
    ------
    ValueError
        As :func:`read_vehicle`, or for a tyre stiffness out of range.
    """
    cars = [read_vehicle(f) for f in files] or [HalfCar()]
    return cars if tire_stiffness is None else [v.with_tire_stiffness(tire_stiffness)
                                                for v in cars]


def check_vehicle(vehicle: object) -> HalfCar | QuarterCar | FullCar:
    """``vehicle`` itself if it is a vehicle model, else TypeError naming what it is.

    Parameters
    ----------
    vehicle : object
        A :class:`lti.vehicle.HalfCar` or a :class:`QuarterCar`.

    Returns
    -------
    HalfCar or QuarterCar
        ``vehicle``.

    Raises
    ------
    TypeError
        For anything else.
    """
    from .full_car import FullCar  # lazy: full_car imports this module's neighbours

    if not isinstance(vehicle, (HalfCar, QuarterCar, FullCar)):
        raise InputTypeError(f"vehicle must be a HalfCar, a QuarterCar or a FullCar, got "
                             f"{type(vehicle).__name__}")
    return vehicle
