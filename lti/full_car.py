"""The full car: heave, pitch and roll of the body on four wheels (issue 27, the model).

A vehicle model beside :class:`lti.vehicle.HalfCar` and :class:`lti.quarter_car.QuarterCar`:
the same pieces (levers, mass matrix, tyre matrices, an anti-roll matrix), from which the
port model of :mod:`lti.model` is to build it.  This module holds the model's mechanics;
its outputs, road tracks and commands come with the rest of issue 27.

Coordinates and signs
---------------------
``q = [z, phi, theta, z_fl, z_fr, z_rl, z_rr]``: the body's heave at the centre of gravity
(m, up positive), pitch (rad, positive lowers the front, as the half car's eq 4), roll (rad,
positive raises the left side) and the four wheels (m, up positive).  A body point ``x`` m
ahead of the CG and ``y`` m left of it moves ``z - x phi + y theta``.  The corners are
front left, front right, rear left, rear right, at ``x = a, a, -b, -b`` and ``y = t_f/2,
-t_f/2, t_r/2, -t_r/2``.  Each corner's strut extends by ``x_c = g_c . q`` (its body point
minus its wheel); its force, positive in tension, pulls the body down and the wheel up.

An anti-roll bar on an axle of track ``t`` twists by the body's roll relative to the axle,
``theta - (z_l - z_r)/t`` (rad): the difference of the two struts' extensions over the
track.  Its stiffness ``K_arb`` (N m/rad) stores ``K_arb/2 (theta - (z_l - z_r)/t)^2``.

The body's inertia is principal at the CG (no product of inertia between pitch and roll),
and left equals right: one design's front values on both front corners, its rear values on
both rear ones.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import ClassVar

import numpy as np

from ._validate import finite_number, validate_fields
from .errors import InputError
from .network import Network, Strut, parse_network
from .vehicle import DEFAULT_TIRE_STIFFNESS, GRAVITY, VEHICLE_RANGE, TwoAxles, install

__all__ = ["FullCar", "FULL_CAR_RANGE", "CORNERS", "DEFAULT_ROLL_INERTIA", "DEFAULT_TRACK"]

#: The corners, in the order of :meth:`FullCar.levers`, the wheels and the road inputs.
CORNERS = ("fl", "fr", "rl", "rr")
#: Default roll inertia of the whole body about its roll axis, kg m^2.  Our choice: the
#: paper gives none; 0.36 of the pitch inertia (2 x 1222 kg m^2) is a mid-size saloon's
#: ratio of the two (roll inertia 400-1000 kg m^2 at this mass).
DEFAULT_ROLL_INERTIA = 880.0
#: Default front and rear track, m (our choice: a mid-size saloon's; the paper's car is a
#: half car without one).
DEFAULT_TRACK = 1.5
#: Supported full-car parameters, ``(low, high, unit)``: the half car's for the same
#: quantities, and the roll inertia, the tracks and the anti-roll bars.
FULL_CAR_RANGE = {
    **{k: VEHICLE_RANGE[k] for k in (
        "body_mass", "pitch_inertia", "front_unsprung_mass", "rear_unsprung_mass", "a", "b",
        "front_tire_stiffness", "rear_tire_stiffness", "front_motion_ratio",
        "rear_motion_ratio", "front_tire_damping", "rear_tire_damping")},
    "roll_inertia": (1.0, 1e8, "kg m^2"),
    "track_front": (0.01, 100.0, "m"), "track_rear": (0.01, 100.0, "m"),
    "front_anti_roll_stiffness": (0.0, 1e9, "N m/rad"),
    "rear_anti_roll_stiffness": (0.0, 1e9, "N m/rad"),
    "seat_x": (-100.0, 100.0, "m"), "seat_y": (-50.0, 50.0, "m"),
}
#: Default comfort point, the driver's seat: ``(x, y)`` m ahead of and left of the CG (our
#: choice: a front seat of a mid-size saloon, 0.37 m off the centreline, near the CG's
#: station).
DEFAULT_SEAT = (0.2, 0.37)
_NONNEGATIVE = ("front_tire_damping", "rear_tire_damping", "front_anti_roll_stiffness",
                "rear_anti_roll_stiffness")
_SIGNED = ("seat_x", "seat_y")


def _anti_roll(value: object, where: str) -> Strut | None:
    """An anti-roll network from a file's table (``network`` and its values), or as is."""
    if value is None or isinstance(value, Strut):
        return value
    if not isinstance(value, Mapping) or "network" not in value:
        raise InputError(f"{where} must be a table with network = '...' and its values, got "
                         f"{str(value)[:60]!r}")
    values = {k: v for k, v in value.items() if k != "network"}
    try:
        return Strut(parse_network(str(value["network"])), values, where)
    except (ValueError, TypeError) as e:
        raise InputError(f"{where}: {e}") from None


@dataclass(frozen=True)
class FullCar(TwoAxles):
    """Full-car vehicle parameters: a body that heaves, pitches and rolls, four wheels.

    Defaults: the paper's Table 2 car made whole (body mass and pitch inertia doubled, the
    same axles and unsprung masses at each corner), with a stated roll inertia and track
    (:data:`DEFAULT_ROLL_INERTIA`, :data:`DEFAULT_TRACK`) and no anti-roll bars.

    Parameters
    ----------
    body_mass : float
        Sprung mass of the whole body, kg.
    pitch_inertia, roll_inertia : float
        The body's moments of inertia about its pitch and roll axes through the CG, kg m^2.
    a, b : float
        Distances of the front and the rear axle from the CG, m.
    track_front, track_rear : float
        Distances between the left and the right wheel of each axle, m.
    front_unsprung_mass, rear_unsprung_mass : float
        Unsprung mass of each front and each rear corner, kg.
    front_tire_stiffness, rear_tire_stiffness : float
        Each tyre's vertical stiffness, N/m.
    front_tire_damping, rear_tire_damping : float
        Each tyre's damping, N s/m (0: none).
    front_motion_ratio, rear_motion_ratio : float
        Strut travel per unit wheel travel, ``-``.
    front_anti_roll_stiffness, rear_anti_roll_stiffness : float
        Each axle's anti-roll bar, N m/rad of body roll relative to the axle (0: none).
    front_anti_roll, rear_anti_roll : Strut, optional
        An axle's anti-roll *network* instead of a plain bar: springs (N m/rad), dampers
        (N m s/rad) and inerters (kg m^2) on the axle's twist, as a strut's network acts
        on its travel, e.g. ``Strut("k | b", {"k": 15000.0, "b": 3.0})`` (a bar with a
        rotary inerter across it).  Not with the axle's ``*_anti_roll_stiffness``; in a
        file a ``[full_car.front_anti_roll]`` table with ``network = "k | b"`` and the
        values.
    seat_x, seat_y : float
        The comfort point (the floor under the driver's seat), m ahead of and left of the
        CG, on the body: ``-b <= seat_x <= a``, ``|seat_y|`` at most half the wider track
        (default :data:`DEFAULT_SEAT`).  Its Wk-weighted acceleration is
        ``seat_point_acc_wk``; ``comfort_av`` combines it with the We-weighted pitch and
        roll (ISO 2631-1 clause 8.2).
    """

    body_mass: float = 1380.0
    pitch_inertia: float = 2444.0
    roll_inertia: float = DEFAULT_ROLL_INERTIA
    a: float = 1.3
    b: float = 1.5
    track_front: float = DEFAULT_TRACK
    track_rear: float = DEFAULT_TRACK
    front_unsprung_mass: float = 40.0
    rear_unsprung_mass: float = 45.0
    front_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    rear_tire_stiffness: float = DEFAULT_TIRE_STIFFNESS
    front_tire_damping: float = 0.0
    rear_tire_damping: float = 0.0
    front_motion_ratio: float = 1.0
    rear_motion_ratio: float = 1.0
    front_anti_roll_stiffness: float = 0.0
    rear_anti_roll_stiffness: float = 0.0
    seat_x: float = DEFAULT_SEAT[0]
    seat_y: float = DEFAULT_SEAT[1]
    front_anti_roll: Strut | None = None
    rear_anti_roll: Strut | None = None

    #: The vehicle model (the registry's outputs of a full car come with issue 27).
    kind: ClassVar[str] = "full"
    #: The axles whose values a design gives (left equals right).
    axles: ClassVar[tuple[str, ...]] = ("front", "rear")
    #: The corners, each one strut: the order of :meth:`levers`.
    corners: ClassVar[tuple[str, ...]] = CORNERS
    #: Each corner's axle (an index into :attr:`axles`).
    corner_axles: ClassVar[tuple[int, ...]] = (0, 0, 1, 1)
    #: The coordinates ``q`` of :meth:`mass_matrix`.
    coordinates: ClassVar[tuple[str, ...]] = ("z", "phi", "theta", "z_fl", "z_fr", "z_rl",
                                              "z_rr")
    #: The road inputs, the columns of :meth:`tire_matrices`' ``T_w``.
    inputs: ClassVar[tuple[str, ...]] = ("road_fl", "road_fr", "road_rl", "road_rr")
    #: The wheels' coordinates (indices into ``q``), one per corner.
    wheels: ClassVar[tuple[int, ...]] = (3, 4, 5, 6)
    #: No seat yet (the model's seat states come with issue 27's comfort at ``(x, y)``).
    seat: ClassVar[None] = None
    #: The raw outputs of :meth:`output_rows`, in order (m/s^2, rad/s^2, m, N).
    outputs: ClassVar[tuple[str, ...]] = (
        "body_acc", "pitch_acc", "roll_acc", *(f"travel_{c}" for c in CORNERS),
        *(f"tire_load_{c}" for c in CORNERS))

    def __post_init__(self) -> None:
        names = [f.name for f in fields(self)]
        networks = ("front_anti_roll", "rear_anti_roll")
        for axle in ("front", "rear"):
            net = getattr(self, f"{axle}_anti_roll")
            if net is not None and not isinstance(net, Strut):
                raise InputError(f"{axle}_anti_roll must be a Strut (a network with its "
                                 f"values) or None, got {str(net)[:60]!r}")
        validate_fields(self, positive=[n for n in names
                                        if n not in (*_NONNEGATIVE, *_SIGNED, *networks)],
                        nonnegative=list(_NONNEGATIVE))
        for axle in ("front", "rear"):
            if getattr(self, f"{axle}_anti_roll") is not None and \
                    getattr(self, f"{axle}_anti_roll_stiffness") > 0:
                raise InputError(f"give {axle}_anti_roll_stiffness or a {axle}_anti_roll "
                                 "network, not both (a bar is the network 'k')")
        for name in _SIGNED:
            object.__setattr__(self, name, finite_number("", name, getattr(self, name), "m"))
        for name, (lo, hi, unit) in FULL_CAR_RANGE.items():
            v = getattr(self, name)
            if not lo <= v <= hi:
                unit = "" if unit == "-" else f" {unit}"
                raise InputError(f"{name} must lie between {lo:g} and {hi:g}{unit}, got {v:g}")
        half = max(self.track_front, self.track_rear) / 2
        if not -self.b <= self.seat_x <= self.a or abs(self.seat_y) > half:
            raise InputError(f"the seat must lie on the body: -b <= seat_x <= a (-{self.b:g} "
                             f"to {self.a:g} m) and |seat_y| <= max(track_front, track_rear)/2 "
                             f"({half:g} m), got seat_x = {self.seat_x:g} m, seat_y = "
                             f"{self.seat_y:g} m")

    @classmethod
    def from_mapping(cls, values: Mapping[str, object], source: str = "[full_car]") -> FullCar:
        """A car from a ``[full_car]`` table's ``{key: value}``; missing keys keep the defaults.

        Parameters
        ----------
        values : mapping of str to float
            The table (SI units).
        source : str, default "[full_car]"
            The prefix of every error message (a file's name and table).

        Returns
        -------
        FullCar
            The validated car.

        Raises
        ------
        ValueError
            For a key that is not a full car's (named with the known ones), a non-number or
            an out-of-range value, the message prefixed ``source``.
        """
        known = [f.name for f in fields(cls)]
        values = dict(values)
        for key, value in values.items():
            if key not in known:
                raise InputError(f"{source} has no key {str(key)[:40]!r}; the keys are "
                                 + ", ".join(known))
            if key.endswith("_anti_roll"):
                values[key] = _anti_roll(value, f"{source}.{key}")
            elif isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{source}: {key} must be a number, got {str(value)[:40]!r}")
        try:
            return cls(**values)  # type: ignore[arg-type]  # each checked above
        except ValueError as e:
            raise InputError(f"{source}: {e}") from None

    # -- geometry ----------------------------------------------------------------------------
    def corner_points(self) -> np.ndarray:
        """The corners' positions on the body.

        Returns
        -------
        ndarray, shape (4, 2)
            Each corner's ``(x, y)`` (:data:`CORNERS` order): m ahead of and left of the CG.
        """
        tf, tr = self.track_front / 2, self.track_rear / 2
        return np.array([[self.a, tf], [self.a, -tf], [-self.b, tr], [-self.b, -tr]])

    def point_lever(self, x: float, y: float = 0.0) -> np.ndarray:
        """Row giving the vertical displacement of a body point.

        Parameters
        ----------
        x, y : float
            The point's position ahead of and left of the CG, m.

        Returns
        -------
        ndarray, shape (7,)
            ``r`` with displacement ``r . q`` (m): ``[1, -x, y, 0, 0, 0, 0]``.
        """
        r = np.zeros(len(self.coordinates))
        r[:3] = 1.0, -float(x), float(y)
        return r

    def levers(self) -> tuple[np.ndarray, ...]:
        """Lever vectors of the four struts (:data:`CORNERS`).

        Returns
        -------
        tuple of 4 ndarray, shape (7,)
            Strut extension at the wheel ``x_c = g_c . q`` (m): the corner's body point
            minus its wheel.
        """
        out = []
        for i, (x, y) in enumerate(self.corner_points()):
            g = self.point_lever(x, y)
            g[self.wheels[i]] = -1.0
            out.append(g)
        return tuple(out)

    def mass_matrix(self) -> np.ndarray:
        """Mass matrix of ``q`` (the body principal at its CG).

        Returns
        -------
        ndarray, shape (7, 7)
            ``diag(m, I_pitch, I_roll, m_uf, m_uf, m_ur, m_ur)``, kg and kg m^2.
        """
        return np.diag([self.body_mass, self.pitch_inertia, self.roll_inertia,
                        self.front_unsprung_mass, self.front_unsprung_mass,
                        self.rear_unsprung_mass, self.rear_unsprung_mass])

    @property
    def tire_stiffnesses(self) -> np.ndarray:
        """Each axle's tyre stiffness ``[k_tf, k_tr]``, N/m (every vehicle model's name)."""
        return np.array([self.front_tire_stiffness, self.rear_tire_stiffness])

    @property
    def tire_dampings(self) -> np.ndarray:
        """Each axle's tyre damping ``[c_tf, c_tr]``, N s/m (every vehicle model's name)."""
        return np.array([self.front_tire_damping, self.rear_tire_damping])

    def per_corner(self, values: np.ndarray) -> np.ndarray:
        """Per-axle values on the four corners (:data:`CORNERS` order).

        Parameters
        ----------
        values : array_like, shape (..., 2)
            Front then rear.

        Returns
        -------
        ndarray, shape (..., 4)
            ``[front, front, rear, rear]``.
        """
        return np.asarray(values)[..., list(self.corner_axles)]

    @property
    def motion_ratios(self) -> np.ndarray:
        """Each axle's ``[r_f, r_r]``: strut travel per unit wheel travel, ``-``."""
        return np.array([self.front_motion_ratio, self.rear_motion_ratio])

    def tire_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Tyre stiffness and road input matrices: generalised tyre force ``T_w z_w - K_t q``.

        Returns
        -------
        K_t : ndarray, shape (7, 7)
            Tyre stiffness on the coordinates, N/m.
        T_w : ndarray, shape (7, 4)
            Road elevations under the four wheels (:attr:`inputs`) to generalised forces,
            N/m.
        """
        kt = self.per_corner(self.tire_stiffnesses)
        Kt = np.zeros((7, 7))
        Tw = np.zeros((7, 4))
        for i, w in enumerate(self.wheels):
            Kt[w, w] = Tw[w, i] = kt[i]
        return Kt, Tw

    def tire_damping_matrix(self) -> np.ndarray:
        """Tyre damping on the coordinates.

        Returns
        -------
        ndarray, shape (7, 7)
            The wheels' tyre dampers on the diagonal, N s/m.
        """
        C = np.zeros((7, 7))
        for i, w in enumerate(self.wheels):
            C[w, w] = self.per_corner(self.tire_dampings)[i]
        return C

    def tire_road_velocity(self) -> np.ndarray:
        """Road velocities to generalised forces through the tyre dampers.

        As :meth:`lti.vehicle.HalfCar.tire_road_velocity`: the models take road elevations
        only and use the state ``x - F z_w``.

        Returns
        -------
        ndarray, shape (7, 4)
            ``F_c``, N s/m: each corner's ``c_t`` on its wheel's row.
        """
        Tc = np.zeros((7, 4))
        for i, w in enumerate(self.wheels):
            Tc[w, i] = self.per_corner(self.tire_dampings)[i]
        return Tc

    def output_rows(self, pos: np.ndarray, acc: np.ndarray,
                    acc_road: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows of the raw outputs (:attr:`outputs`) from the coordinates.

        Parameters
        ----------
        pos : ndarray, shape (..., 7, n)
            Maps the state to ``q`` (m, rad).
        acc : ndarray, shape (..., 7, n)
            Maps the state to ``q''``.
        acc_road : ndarray, shape (..., 7, 4)
            Direct feed of the road elevations into ``q''``.

        Returns
        -------
        C : ndarray, shape (..., 11, n)
            Output rows on the state.
        D : ndarray, shape (..., 11, 4)
            Direct feed of the road elevations: ``y = C x + D z_w`` gives the heave, pitch
            and roll accelerations (m/s^2, rad/s^2), each corner's travel ``g_c . q`` (m)
            and dynamic tyre load ``k_t (z_w - z)`` (N), the tyre spring's part.
        """
        shape, n = pos.shape[:-2], pos.shape[-1]
        C = np.zeros(shape + (11, n))
        D = np.zeros(shape + (11, 4))
        C[..., 0:3, :] = acc[..., 0:3, :]
        D[..., 0:3, :] = acc_road[..., 0:3, :]
        kt = self.per_corner(self.tire_stiffnesses)
        for i, (g, w) in enumerate(zip(self.levers(), self.wheels)):
            C[..., 3 + i, :] = np.einsum("i,...in->...n", g, pos)
            C[..., 7 + i, :] = -kt[i] * pos[..., w, :]
            D[..., 7 + i, i] = kt[i]
        return C, D

    def twist_lever(self, axle: str) -> np.ndarray:
        """Row of an axle's twist, the body's roll relative to the axle.

        Parameters
        ----------
        axle : {"front", "rear"}
            Which axle.

        Returns
        -------
        ndarray, shape (7,)
            ``h`` with ``h . q = theta - (z_l - z_r)/t``, rad.
        """
        t, (left, right) = ((self.track_front, (3, 4)) if axle == "front"
                            else (self.track_rear, (5, 6)))
        h = np.zeros(7)
        h[2], h[left], h[right] = 1.0, -1.0 / t, 1.0 / t
        return h

    def anti_roll_networks(self) -> list[tuple[str, Strut]]:
        """The axles' anti-roll networks.

        Returns
        -------
        list of (str, Strut)
            ``(axle, network with values)`` of the axles that have one.
        """
        return [(ax, s) for ax in ("front", "rear")
                if (s := getattr(self, f"{ax}_anti_roll")) is not None]

    def anti_roll_matrix(self) -> np.ndarray:
        """The anti-roll bars' stiffness on the coordinates.

        Returns
        -------
        ndarray, shape (7, 7)
            ``sum_axles K_arb h h^T`` with the twist ``h . q = theta - (z_l - z_r)/t``,
            N m/rad on roll, N/m on the wheels.
        """
        K = np.zeros((7, 7))
        for k, t, (left, right) in ((self.front_anti_roll_stiffness, self.track_front, (3, 4)),
                                    (self.rear_anti_roll_stiffness, self.track_rear, (5, 6))):
            h = np.zeros(7)
            h[2], h[left], h[right] = 1.0, -1.0 / t, 1.0 / t
            K += k * np.outer(h, h)
        return K

    def installed(self, axle: str, network: Network | str,
                  params: np.ndarray) -> tuple[Network, np.ndarray]:
        """One axle's strut as its wheels see it: every element value times ``r^2``.

        :func:`lti.vehicle.install` without a mount (no top mounts on the full car yet).

        Parameters
        ----------
        axle : {"front", "rear"}
            Which axle's strut (both of its corners).
        network : Network or str
            The strut's network.
        params : ndarray, shape (N, p)
            Its element values at the strut (N/m, N s/m, kg).

        Returns
        -------
        network : Network
            The network at the wheel.
        params : ndarray, shape (N, p)
            Its values at the wheel.
        """
        return install(network, params, getattr(self, f"{axle}_motion_ratio"), None,
                       f"{axle}_")

    def seat_lever(self) -> np.ndarray:
        """Row of the comfort point's vertical displacement.

        Returns
        -------
        ndarray, shape (7,)
            :meth:`point_lever` at ``(seat_x, seat_y)``.
        """
        return self.point_lever(self.seat_x, self.seat_y)

    # -- the vehicle protocol (TwoAxles: wheelbase, input_lag, input_delay) ----------------
    def top_mount(self, axle: str) -> None:
        """No top mounts on the full car yet: always None (a rigid mount).

        Parameters
        ----------
        axle : {"front", "rear"}
            Which axle.
        """
        return None

    @property
    def struts_off_the_wheel(self) -> bool:
        """Whether a strut moves otherwise than its wheel (a motion ratio other than 1)."""
        return bool(np.any(self.motion_ratios != 1.0))

    def with_tire_stiffness(self, kt: float) -> FullCar:
        """A copy with every tyre's stiffness ``kt``, N/m.

        Parameters
        ----------
        kt : float
            N/m.

        Returns
        -------
        FullCar
            The copy.
        """
        return replace(self, front_tire_stiffness=kt, rear_tire_stiffness=kt)

    def as_dict(self) -> dict:
        """``{field: value}``, SI (:meth:`from_mapping` inverts it).

        Returns
        -------
        dict
            Every field; an anti-roll network as ``{"network": ..., name: value ...}``.
        """
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for key in ("front_anti_roll", "rear_anti_roll"):
            net = out[key]
            out[key] = None if net is None else {"network": net.network.expression,
                                                 **net.as_dict()}
        return out

    def changes(self, base: FullCar | None = None) -> dict:
        """The fields that differ from ``base`` (the defaults when omitted), SI.

        Parameters
        ----------
        base : FullCar, optional
            The car compared with.

        Returns
        -------
        dict
            ``{field: value}``.
        """
        base = FullCar() if base is None else base
        return {k: v for k, v in self.as_dict().items() if v != getattr(base, k)}

    def describe(self, name: str = "") -> str:
        """The car in words.

        Parameters
        ----------
        name : str, default ""
            Where it comes from (a file), said first.

        Returns
        -------
        str
            E.g. ``"full car: body 1380 kg, pitch 2444 kg m^2, roll 880 kg m^2, ..."``.
        """
        where = f"{name}: " if name else ""
        parts = [f"body {self.body_mass:.4g} kg", f"pitch {self.pitch_inertia:.4g} kg m^2",
                 f"roll {self.roll_inertia:.4g} kg m^2",
                 f"tracks {self.track_front:g}/{self.track_rear:g} m",
                 f"seat at ({self.seat_x:g}, {self.seat_y:g}) m"]
        bars = (self.front_anti_roll_stiffness, self.rear_anti_roll_stiffness)
        if any(bars):
            parts.append(f"anti-roll bars {bars[0] / 1e3:g}/{bars[1] / 1e3:g} kN m/rad")
        parts += [f"{ax} anti-roll network {s.network.expression!r} {s.as_dict()}"
                  for ax, s in self.anti_roll_networks()]
        changed = {k: v for k, v in self.changes().items() if k not in (
            "body_mass", "pitch_inertia", "roll_inertia", "track_front", "track_rear",
            "seat_x", "seat_y", "front_anti_roll_stiffness", "rear_anti_roll_stiffness",
            "front_anti_roll", "rear_anti_roll")}
        parts += [f"{k} {v:g}" for k, v in changed.items()]
        return f"{where}full car: " + ", ".join(parts)

    def to_toml(self) -> str:
        """This car as a ``[full_car]`` TOML table, units in comments.

        Returns
        -------
        str
            The text of a vehicle file that :func:`lti.read_vehicle` reads back.
        """
        lines = ["# halfcar full-car file: SI units; missing keys keep the defaults (the "
                 "paper's Table 2 car made whole: mass and pitch inertia doubled; roll "
                 "inertia, tracks and seat our stated choices)", "[full_car]"]
        nets = []
        for f in fields(self):
            if f.name.endswith("_anti_roll"):
                if getattr(self, f.name) is not None:
                    nets.append(f.name)
                continue
            unit = FULL_CAR_RANGE[f.name][2]
            unit = "strut travel per wheel travel" if unit == "-" else unit
            lines.append(f"{f.name} = {getattr(self, f.name)!r}  # {unit}")
        for key in nets:
            net = getattr(self, key)
            lines += ["", f"# {key.split('_')[0]} anti-roll network on the axle's twist (N m/rad, "
                      "N m s/rad, kg m^2)", f"[full_car.{key}]",
                      f"network = {net.network.expression!r}",
                      *(f"{k} = {v!r}" for k, v in net.as_dict().items())]
        if not nets:
            lines += ["", "# an anti-roll network instead of a plain bar, e.g. a bar with a "
                      "rotary inerter across it:", "# [full_car.front_anti_roll]",
                      "# network = 'k | b'", "# k = 15000.0  # N m/rad", "# b = 3.0  # kg m^2"]
        return "\n".join(lines) + "\n"

    # -- statics -----------------------------------------------------------------------------
    @property
    def corner_masses(self) -> np.ndarray:
        """Sprung mass on one corner of each axle, ``m [b, a]/(2 (a + b))``, kg (shape (2,)).

        The CG lies on the centreline and the car is left-right symmetric, so each axle's
        share of the body splits equally between its two wheels whatever the springs and
        the anti-roll bars (which do not twist at rest); :meth:`per_corner` spreads any
        per-axle value over the four corners.
        """
        return self.body_mass * np.array([self.b, self.a]) / (2 * self.wheelbase)

    @property
    def corner_loads(self) -> np.ndarray:
        """Static load the body puts on one wheel of each axle, N (shape (2,))."""
        return GRAVITY * self.corner_masses

    @property
    def strut_loads(self) -> np.ndarray:
        """Static load of one strut of each axle (corner load over motion ratio), N (2,)."""
        return self.corner_loads / self.motion_ratios

    @property
    def wheel_loads(self) -> np.ndarray:
        """Static load of one tyre of each axle on the road (body and wheel), N (2,)."""
        return self.corner_loads + GRAVITY * np.array([self.front_unsprung_mass,
                                                       self.rear_unsprung_mass])
