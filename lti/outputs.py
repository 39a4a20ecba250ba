"""The output registry: every quantity the tool reports, with its unit, kind and order.

Every output name is defined here and nowhere else (``tests/test_outputs.py`` fails on a
list of output names written elsewhere).  An output is one of seven kinds:

``raw``
    A column of the half-car model (:mod:`lti.model`), in the model's output order:
    body and pitch acceleration, front and rear suspension travel, front and rear dynamic
    tyre load; then ``seat_acc`` when the car has a seat (:class:`lti.vehicle.Seat`).
``weighted``
    An ISO 2631-1 frequency-weighted acceleration, from a weighting filter appended to
    the model (:mod:`lti.comfort`); ``point_acc_wk`` only when a body point is given,
    ``seat_acc_wk`` and ``floor_acc_wk`` only when the car has a seat.
``derived``
    Computed from other outputs after the solve, e.g. ``comfort_av``, the vibration
    total value of ISO 2631-1 clause 8.2, or ``tire_load_ratio_front``, the RMS dynamic
    tyre load over the static wheel load (these need the car in :class:`Context`).
``aggregate``
    An axle aggregate of two raw outputs: ``travel_max``, ``travel_sum``,
    ``tire_load_max``, ``tire_load_sum``.
``static``
    Follows from the element values and the car alone, not from the random-road solve:
    static stiffness, sag and the springs-only ride-frequency estimate per axle
    (:mod:`lti.static`).  These are computed by :func:`static_values`, not by
    :func:`derive`.
``modal``
    The body's bounce and pitch mode (:mod:`lti.modes`: for each, the mode with the
    largest share of that motion's kinetic energy): their natural frequencies (Hz) and
    damping ratios; and ``body_damping_ratio``, the smallest damping ratio of the modes in
    which bounce or pitch holds at least 20 % of the kinetic energy (the guard against a
    ringing body, whatever the mode's label).  From the eigenvalues of the design's model,
    like the static kind independent of the road (computed by :func:`modal_values`).
``event``
    A metric of the response to discrete road events (a bump, a pothole, a kerb:
    :mod:`lti.events`), by the exact transient of :mod:`lti.transient` and the metrics of
    :mod:`lti.event_metrics`: peaks, ISO 2631-1 VDV and MTVV, strut compression and
    extension, the smallest wheel load, the settling time; the worst over the events.
    Computed by :func:`event_values`.

The seat outputs (``seat_only``: ``seat_acc``, ``seat_acc_wk``, ``floor_acc_wk``, the
SEAT value ``seat_value`` and ``event_seat_acc_wk_vdv``) exist only for a car with a seat,
as ``point_acc_wk`` exists only with a point: :func:`names`, :func:`solved_columns` and
:func:`base_columns` list them only with ``seat=True``; :func:`check` refuses them with
``seat=False`` and, by default (``seat=None``, the car not yet known, as at a command
line), accepts them, for the verb that knows the car to check again.

Adding an output is one entry of :data:`REGISTRY`; every command, objective, Pareto axis
and constraint then accepts it.  Values are SI throughout (m/s^2, rad/s^2, m, N, N/m,
rad/s; ``-`` for ratios and probabilities), except the frequencies an engineer states in Hz
(``ride_frequency_*``, ``bounce_frequency``, ``pitch_frequency``) and the SEAT value, a
percentage (``%``) as ISO 10326-1 states it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InputError, InputTypeError

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from .suspension import Suspension
    from .vehicle import HalfCar

__all__ = ["Output", "REGISTRY", "KINDS", "RAW", "WEIGHTED", "POINT", "SEAT", "names",
           "raw_columns", "solved_columns", "check", "unit", "needs_weighting", "base_columns",
           "derive", "Context", "weighted_of", "label", "static_values", "modal_values",
           "event_values", "AXLE_SUFFIXES", "per_axle"]

KINDS = ("raw", "weighted", "derived", "aggregate", "static", "modal", "event")
#: A full car's corners (:data:`lti.full_car.CORNERS`), the suffixes of its per-corner
#: outputs, each with its axle (0 front, 1 rear) and its words.
CORNERS = ("fl", "fr", "rl", "rr")
FULL_AXLE = {"fl": 0, "fr": 0, "rl": 1, "rr": 1}
CORNER_WORDS = {"fl": "front-left", "fr": "front-right", "rl": "rear-left",
                "rr": "rear-right"}


@dataclass(frozen=True)
class Context:
    """What a derived output may need besides the solved columns.

    Attributes
    ----------
    vehicle : HalfCar or None
        The car (static loads for ratios to the static wheel load).
    point : float or None
        The body point of ``point_acc_wk``, m ahead of the CG.
    """

    vehicle: HalfCar | None = None
    point: float | None = None


@dataclass(frozen=True)
class Output:
    """One registered output.

    Attributes
    ----------
    name : str
        The output's name, the key of :data:`REGISTRY`.
    unit : str
        SI unit as printed (``m/s^2``, ``rad/s^2``, ``m``, ``N``, ``N/m``, ``rad/s``, ``s``,
        ``m/s^1.75``, ``Hz``, ``%``, ``-``).
    kind : {"raw", "weighted", "derived", "aggregate", "static", "modal", "event"}
        How the output is obtained (see the module docstring).
    description : str
        One line for help texts and reports.
    needs : tuple of str
        Outputs it is computed from (derived and aggregate kinds).
    compute : callable, optional
        Derived and aggregate kinds: ``compute(columns, context) -> ndarray (N,)`` from
        ``{name: ndarray (N,)}`` of :attr:`needs`.  Static kind: ``compute(static) ->
        ndarray (N,)`` from a :class:`lti.static.StaticResponse` of the batch.  Modal kind:
        ``compute(body) -> ndarray (N,)`` from a :class:`lti.modes.BodyModes`.  Event kind:
        ``compute(metrics) -> ndarray (N,)`` from an
        :class:`lti.event_metrics.EventMetrics`.
    point_only : bool
        Exists only when a body point is given.
    seat_only : bool
        Exists only for a car with a seat (:class:`lti.vehicle.Seat`).
    short : str
        A short label for table headers (default: the name).
    source, weighting : str
        Weighted kind: the raw acceleration it weights and the ISO 2631-1 weighting
        (``"Wk"``, ``"We"``) of :mod:`lti.weighting`.
    worst : {"max", "min"}
        Event kind: the worst of several events is the largest or the smallest value.
    parity : {"s", "a", "m", "seat"}
        On a full car (left-right symmetric): the road parts the output has, the symmetric
        only (``"s"``: heave, pitch), the antisymmetric only (``"a"``: roll), both
        (``"m"``), or the seat position's (``"seat"``: symmetric on the centreline, else
        both) — :func:`lti.tracks.parity_of`.
    car : str
        The vehicle models it exists for (:attr:`lti.vehicle.HalfCar.kind`,
        :class:`lti.quarter_car.QuarterCar`, :class:`lti.full_car.FullCar`): one kind
        (``"half"``, ``"quarter"``, ``"full"``), several separated by spaces
        (``"half full"``), or ``"any"`` for every one (:meth:`exists_on`).
    """

    name: str
    unit: str
    kind: str
    description: str
    needs: tuple = ()
    compute: Callable | None = None
    point_only: bool = False
    short: str = ""
    source: str = ""
    weighting: str = ""
    worst: str = "max"
    seat_only: bool = False
    car: str = "half"
    parity: str = "m"

    @property
    def label(self) -> str:
        """:attr:`short`, or the name."""
        return self.short or self.name

    def exists_on(self, car: str) -> bool:
        """Whether the output exists for the vehicle model ``car`` (its ``kind``).

        Parameters
        ----------
        car : str
            ``"half"``, ``"quarter"`` or ``"full"``.

        Returns
        -------
        bool
            True for ``"any"`` or a listed model.
        """
        return self.car == "any" or car in self.car.split()


def _vtv(cols: Mapping, ctx: Context) -> np.ndarray:
    # lazy: weighting is light, but this keeps the registry importable with no other module
    from .weighting import vibration_total_value

    if "roll_acc_we" in cols:  # a full car: at its seat position, three axes
        return np.asarray(vibration_total_value({"z": cols["seat_point_acc_wk"],
                                                 "ry": cols["pitch_acc_we"],
                                                 "rx": cols["roll_acc_we"]}))
    z = cols["point_acc_wk"] if ctx.point is not None else cols["body_acc_wk"]
    if "pitch_acc_we" not in cols:  # a quarter car does not pitch: a_v = a_wz (k_z = 1)
        return np.asarray(vibration_total_value({"z": z}, {"z": 1.0}))
    return np.asarray(vibration_total_value({"z": z, "ry": cols["pitch_acc_we"]}))


def _axle(how: str, names: tuple) -> Callable:
    """The larger or the sum of each axle's value (those of ``names`` the car has)."""
    op = np.maximum if how == "max" else np.add
    return lambda cols, ctx: functools.reduce(op, [cols[n] for n in names if n in cols])


def _wheel_load(ctx: Context, axle: int, name: str) -> float:
    if ctx.vehicle is None:
        raise InputError(f"output {name!r} needs the vehicle in Context (its static wheel "
                         "load)")
    return float(ctx.vehicle.wheel_loads[axle])


def _load_ratio(axle: int, name: str, load: str = "") -> Callable:
    """RMS dynamic tyre load over the static wheel load of ``axle`` (0 front, 1 rear);
    ``load`` the tyre-load output (default ``tire_load_<axle>``)."""
    load = load or f"tire_load_{('front', 'rear')[axle]}"
    return lambda cols, ctx: cols[load] / _wheel_load(ctx, axle, name)


def _lift_off(ratio: str) -> Callable:
    """``P(F_dyn < -W) = Phi(-1/ratio)`` for a Gaussian dynamic tyre load (1.0 for a design
    without a stationary RMS, whose ratio is inf)."""
    def compute(cols, ctx):
        from scipy.special import ndtr  # lazy: scipy.special is needed only for this output

        r = np.asarray(cols[ratio], dtype=float)
        with np.errstate(divide="ignore"):  # ratio 0: no dynamic load, probability 0
            p = ndtr(-1.0 / r)
        return np.where(np.isfinite(r), p, 1.0)
    return compute


def _strut_travel(axle: int, name: str, travel: str = "") -> Callable:
    """The strut's travel, the motion ratio times the wheel's (``r x``: RMS and peaks scale
    alike); ``travel`` the wheel's output (default ``travel_<axle>``)."""
    travel = travel or f"travel_{('front', 'rear')[axle]}"

    def compute(cols, ctx):
        if ctx.vehicle is None:
            raise InputError(f"output {name!r} needs the vehicle in Context (its motion ratio)")
        return ctx.vehicle.motion_ratios[axle] * cols[travel]
    return compute


def _static(field: str, axle: int) -> Callable:
    """Static kind: one axle's column of a :class:`lti.static.StaticResponse` field."""
    return lambda static: getattr(static, field)[..., axle]


def _static_hz(axle: int) -> Callable:
    """Static kind: one axle's springs-only ride-frequency estimate, rad/s -> Hz."""
    return lambda static: static.ride_frequency_hz[..., axle]


def _modal(field: str, column: int) -> Callable:
    """Modal kind: the bounce (0) or pitch (1) column of a :class:`lti.modes.BodyModes`
    field."""
    return lambda body: getattr(body, field)[..., column]


def _aggregate(name: str, how: str, quantity: str, unit: str) -> Output:
    front, rear = f"{quantity}_front", f"{quantity}_rear"
    word = "larger" if how == "max" else "sum"
    corners = tuple(f"{quantity}_{c}" for c in CORNERS)
    return Output(name, unit, "aggregate", f"{'largest' if how == 'max' else word} of "
                  f"{front} and {rear} (a quarter car's: {quantity}; a full car's: over its "
                  "four corners)", (front, rear, quantity, *corners),
                  _axle(how, (front, rear, quantity, *corners)), car="any")


def _event(name: str, unit: str, description: str, compute: Callable, *, needs: tuple = (),
           point_only: bool = False, worst: str = "max", seat_only: bool = False,
           car: str = "half") -> Output:
    """An output of the response to road events (:mod:`lti.transient`,
    :mod:`lti.event_metrics`); ``compute(metrics) -> (N,)``, ``needs`` the time histories
    it reads besides the six raw ones."""
    return Output(name, unit, "event", description, needs, compute, point_only, worst=worst,
                  seat_only=seat_only, car=car)


def _seat_value(cols: Mapping, ctx: Context) -> np.ndarray:
    """SEAT value, %: the seat's Wk-weighted RMS over the floor's under it."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return 100.0 * np.asarray(cols["seat_acc_wk"]) / np.asarray(cols["floor_acc_wk"])


def _ev_peak(output: str) -> Callable:
    return lambda m: m.peak[:, m.outputs.index(output)]


def _ev_weighted(what: str, output: str) -> Callable:
    return lambda m: getattr(m, what)[:, m.weighted.index(output)]


def _ev_axle(what: str, i: int) -> Callable:
    return lambda m: getattr(m, what)[:, i]


def _ev_wheel(i: int) -> Callable:
    return lambda m: m.static_wheel_load[i] + m.tire_load_min[:, i]


def _ev_unload(i: int) -> Callable:
    return lambda m: np.maximum(-m.tire_load_min[:, i], 0.0) / m.static_wheel_load[i]


#: Every output, in column order within each kind.
REGISTRY: dict[str, Output] = {o.name: o for o in (
    Output("body_acc", "m/s^2", "raw", "vertical acceleration at the centre of gravity",
           short="body", car="any", parity="s"),
    Output("pitch_acc", "rad/s^2", "raw", "pitch acceleration", short="pitch",
           car="half full", parity="s"),
    Output("travel_front", "m", "raw", "front suspension travel (working space)",
           short="travel f"),
    Output("travel_rear", "m", "raw", "rear suspension travel (working space)",
           short="travel r"),
    Output("tire_load_front", "N", "raw",
           "front dynamic tyre load, the tyre spring's part k_t (z_w - z_f)", short="tyre f"),
    Output("tire_load_rear", "N", "raw",
           "rear dynamic tyre load, the tyre spring's part k_t (z_w - z_r)", short="tyre r"),
    Output("travel", "m", "raw", "suspension travel (working space) at the wheel, z_b - z_u",
           car="quarter"),
    Output("tire_load", "N", "raw",
           "dynamic tyre load, the tyre spring's part k_t (z_w - z_u)", short="tyre",
           car="quarter"),
    Output("roll_acc", "rad/s^2", "raw", "roll acceleration (positive raises the left side)",
           short="roll", car="full", parity="a"),
    *(Output(f"travel_{c}", "m", "raw", f"{CORNER_WORDS[c]} suspension travel (working "
             "space) at the wheel", short=f"travel {c}", car="full") for c in CORNERS),
    *(Output(f"tire_load_{c}", "N", "raw", f"{CORNER_WORDS[c]} dynamic tyre load, the tyre "
             "spring's part", short=f"tyre {c}", car="full") for c in CORNERS),
    Output("seat_acc", "m/s^2", "raw",
           "vertical acceleration of the seat (with its driver) on its cushion",
           short="seat", seat_only=True, car="any"),
    Output("body_acc_wk", "m/s^2", "weighted", "Wk-weighted vertical acceleration at the CG",
           source="body_acc", weighting="Wk", car="any", parity="s"),
    Output("pitch_acc_we", "rad/s^2", "weighted", "We-weighted pitch acceleration",
           source="pitch_acc", weighting="We", car="half full", parity="s"),
    Output("point_acc_wk", "m/s^2", "weighted",
           "Wk-weighted vertical acceleration of the body point", point_only=True,
           weighting="Wk"),
    Output("seat_acc_wk", "m/s^2", "weighted",
           "Wk-weighted vertical acceleration of the seat (ISO 2631-1, at the seat surface)",
           source="seat_acc", weighting="Wk", short="seat wk", seat_only=True, car="any"),
    Output("floor_acc_wk", "m/s^2", "weighted",
           "Wk-weighted vertical acceleration of the floor under the seat (the body point "
           "at the seat's position)", weighting="Wk", short="floor wk", seat_only=True,
           car="any"),
    Output("roll_acc_we", "rad/s^2", "weighted", "We-weighted roll acceleration",
           source="roll_acc", weighting="We", car="full", parity="a"),
    Output("seat_point_acc_wk", "m/s^2", "weighted",
           "Wk-weighted vertical acceleration of the body at the seat position (seat_x "
           "ahead of, seat_y left of the CG)", weighting="Wk", short="seat pt wk",
           car="full", parity="seat"),
    Output("comfort_av", "m/s^2", "derived",
           "ISO 2631-1 vibration total value (k_z = 1, k_ry = 0.4 m/rad; a full car's at "
           "its seat position with k_rx = 0.63 m/rad; a quarter car's: body_acc_wk)",
           ("body_acc_wk", "pitch_acc_we", "point_acc_wk", "roll_acc_we",
            "seat_point_acc_wk"), _vtv, car="any"),
    _aggregate("travel_max", "max", "travel", "m"),
    _aggregate("travel_sum", "sum", "travel", "m"),
    _aggregate("tire_load_max", "max", "tire_load", "N"),
    _aggregate("tire_load_sum", "sum", "tire_load", "N"),
    Output("tire_load_ratio_front", "-", "derived",
           "front RMS dynamic tyre load over the static wheel load", ("tire_load_front",),
           _load_ratio(0, "tire_load_ratio_front"), short="tyre/W f"),
    Output("tire_load_ratio_rear", "-", "derived",
           "rear RMS dynamic tyre load over the static wheel load", ("tire_load_rear",),
           _load_ratio(1, "tire_load_ratio_rear"), short="tyre/W r"),
    Output("lift_off_front", "-", "derived",
           "probability of front wheel lift-off, Phi(-1/ratio) for a Gaussian tyre load",
           ("tire_load_ratio_front",), _lift_off("tire_load_ratio_front"), short="lift f"),
    Output("lift_off_rear", "-", "derived",
           "probability of rear wheel lift-off, Phi(-1/ratio) for a Gaussian tyre load",
           ("tire_load_ratio_rear",), _lift_off("tire_load_ratio_rear"), short="lift r"),
    Output("strut_travel_front", "m", "derived",
           "front strut travel: front_motion_ratio x travel_front (the strut and its top "
           "mount together)", ("travel_front",), _strut_travel(0, "strut_travel_front"),
           short="strut f"),
    Output("strut_travel_rear", "m", "derived",
           "rear strut travel: rear_motion_ratio x travel_rear (the strut and its top mount "
           "together)",
           ("travel_rear",), _strut_travel(1, "strut_travel_rear"), short="strut r"),
    Output("seat_value", "%", "derived",
           "SEAT value: seat_acc_wk over floor_acc_wk, as a percentage (below 100: the "
           "seat isolates; ISO 10326-1)", ("seat_acc_wk", "floor_acc_wk"), _seat_value,
           short="SEAT %", seat_only=True, car="any"),
    *(Output(f"tire_load_ratio_{c}", "-", "derived", f"{CORNER_WORDS[c]} RMS dynamic tyre "
             "load over the static wheel load", (f"tire_load_{c}",),
             _load_ratio(FULL_AXLE[c], f"tire_load_ratio_{c}", f"tire_load_{c}"),
             short=f"tyre/W {c}", car="full") for c in CORNERS),
    *(Output(f"lift_off_{c}", "-", "derived", f"probability of {CORNER_WORDS[c]} wheel "
             "lift-off, Phi(-1/ratio) for a Gaussian tyre load", (f"tire_load_ratio_{c}",),
             _lift_off(f"tire_load_ratio_{c}"), short=f"lift {c}", car="full")
      for c in CORNERS),
    *(Output(f"strut_travel_{c}", "m", "derived", f"{CORNER_WORDS[c]} strut travel: the "
             f"axle's motion ratio x travel_{c}", (f"travel_{c}",),
             _strut_travel(FULL_AXLE[c], f"strut_travel_{c}", f"travel_{c}"),
             short=f"strut {c}", car="full") for c in CORNERS),
    Output("tire_load_ratio", "-", "derived",
           "RMS dynamic tyre load over the static wheel load", ("tire_load",),
           _load_ratio(0, "tire_load_ratio", "tire_load"), short="tyre/W", car="quarter"),
    Output("lift_off", "-", "derived",
           "probability of wheel lift-off, Phi(-1/ratio) for a Gaussian tyre load",
           ("tire_load_ratio",), _lift_off("tire_load_ratio"), short="lift", car="quarter"),
    Output("strut_travel", "m", "derived",
           "strut travel: motion_ratio x travel (the strut and its top mount together)",
           ("travel",),
           _strut_travel(0, "strut_travel", "travel"), short="strut", car="quarter"),
    Output("static_stiffness_front", "N/m", "static", "front strut static stiffness k0",
           compute=_static("stiffness", 0), short="k0 f", car="half full"),
    Output("static_stiffness_rear", "N/m", "static", "rear strut static stiffness k0",
           compute=_static("stiffness", 1), short="k0 r", car="half full"),
    Output("sag_front", "m", "static", "front static sag at the wheel, corner load over the "
           "wheel rate (strut load over k0 at motion ratio 1)",
           compute=_static("sag", 0), short="sag f", car="half full"),
    Output("sag_rear", "m", "static", "rear static sag at the wheel, corner load over the "
           "wheel rate (strut load over k0 at motion ratio 1)",
           compute=_static("sag", 1), short="sag r", car="half full"),
    Output("wheel_rate_front", "N/m", "static",
           "front static stiffness at the wheel, motion_ratio^2 x k0 (top mount in series)",
           compute=_static("wheel_rate", 0), short="k_w f", car="half full"),
    Output("wheel_rate_rear", "N/m", "static",
           "rear static stiffness at the wheel, motion_ratio^2 x k0 (top mount in series)",
           compute=_static("wheel_rate", 1), short="k_w r", car="half full"),
    Output("strut_sag_front", "m", "static", "front strut's own static compression, strut "
           "load over k0", compute=_static("strut_sag", 0), short="strut sag f", car="half full"),
    Output("strut_sag_rear", "m", "static", "rear strut's own static compression, strut "
           "load over k0", compute=_static("strut_sag", 1), short="strut sag r", car="half full"),
    Output("ride_omega_front", "rad/s", "static",
           "front springs-only ride-frequency estimate sqrt(k_ride/m_corner) (k_ride: strut "
           "and tyre in series; inerters left out)", compute=_static("omega", 0),
           short="ride f", car="half full"),
    Output("ride_omega_rear", "rad/s", "static",
           "rear springs-only ride-frequency estimate sqrt(k_ride/m_corner) (k_ride: strut "
           "and tyre in series; inerters left out)", compute=_static("omega", 1),
           short="ride r", car="half full"),
    Output("ride_frequency_front", "Hz", "static",
           "front springs-only ride-frequency estimate sqrt(k_ride/m_corner)/2pi, Hz (not a "
           "mode: see bounce_frequency)", compute=_static_hz(0), short="ride Hz f",
           car="half full"),
    Output("ride_frequency_rear", "Hz", "static",
           "rear springs-only ride-frequency estimate sqrt(k_ride/m_corner)/2pi, Hz (not a "
           "mode: see bounce_frequency)", compute=_static_hz(1), short="ride Hz r",
           car="half full"),
    Output("static_stiffness", "N/m", "static", "the strut's static stiffness k0",
           compute=_static("stiffness", 0), short="k0", car="quarter"),
    Output("sag", "m", "static", "static sag at the wheel, the sprung weight over the wheel "
           "rate", compute=_static("sag", 0), car="quarter"),
    Output("wheel_rate", "N/m", "static",
           "static stiffness at the wheel, motion_ratio^2 x k0 (top mount in series)",
           compute=_static("wheel_rate", 0), short="k_w", car="quarter"),
    Output("strut_sag", "m", "static", "the strut's own static compression, strut load over "
           "k0", compute=_static("strut_sag", 0), car="quarter"),
    Output("ride_omega", "rad/s", "static",
           "springs-only ride-frequency estimate sqrt(k_ride/m_s) (k_ride: strut and tyre in "
           "series; inerters left out)", compute=_static("omega", 0), short="ride",
           car="quarter"),
    Output("ride_frequency", "Hz", "static",
           "springs-only ride-frequency estimate sqrt(k_ride/m_s)/2pi, Hz (not a mode: see "
           "bounce_frequency)", compute=_static_hz(0), short="ride Hz", car="quarter"),
    Output("bounce_frequency", "Hz", "modal",
           "natural frequency of the body's bounce mode, the oscillating mode with the "
           "largest bounce share of kinetic energy, Hz (0: the bounce does not oscillate; "
           "lti.modes)", compute=_modal("frequency_hz", 0), short="bounce Hz", car="half quarter"),
    Output("pitch_frequency", "Hz", "modal",
           "natural frequency of the body's pitch mode, the oscillating mode with the "
           "largest pitch share of kinetic energy, Hz (0: the pitch does not oscillate; "
           "lti.modes)", compute=_modal("frequency_hz", 1), short="pitch Hz"),
    Output("bounce_damping_ratio", "-", "modal",
           "damping ratio of the body's bounce mode, that mode's own (1: the bounce does not "
           "oscillate; a ringing body: body_damping_ratio)",
           compute=_modal("zeta", 0), short="bounce zeta", car="half quarter"),
    Output("pitch_damping_ratio", "-", "modal",
           "damping ratio of the body's pitch mode, that mode's own (1: the pitch does not "
           "oscillate; a ringing body: body_damping_ratio)",
           compute=_modal("zeta", 1), short="pitch zeta"),
    Output("body_damping_ratio", "-", "modal",
           "the smallest damping ratio of the oscillating modes with at least 20 % of their "
           "kinetic energy in bounce or pitch, the bounce and pitch modes included: bound it "
           "to keep out a ringing body (1: none oscillates; lti.modes)",
           compute=lambda body: body.least_zeta, short="body zeta", car="half quarter"),
    _event("event_body_acc_peak", "m/s^2", "peak body acceleration over the road events",
           _ev_peak("body_acc"), car="any"),
    _event("event_pitch_acc_peak", "rad/s^2", "peak pitch acceleration over the events",
           _ev_peak("pitch_acc"), car="half full"),
    _event("event_roll_acc_peak", "rad/s^2", "peak roll acceleration over the events",
           _ev_peak("roll_acc"), car="full"),
    _event("event_seat_point_acc_wk_vdv", "m/s^1.75", "VDV of the Wk-weighted acceleration "
           "at the seat position", _ev_weighted("vdv", "seat_point_acc_wk"),
           needs=("seat_point_acc_wk",), car="full"),
    _event("event_body_acc_wk_vdv", "m/s^1.75", "VDV of the Wk-weighted body acceleration",
           _ev_weighted("vdv", "body_acc_wk"), needs=("body_acc_wk",), car="any"),
    _event("event_body_acc_wk_mtvv", "m/s^2", "MTVV of the Wk-weighted body acceleration",
           _ev_weighted("mtvv", "body_acc_wk"), needs=("body_acc_wk",), car="any"),
    _event("event_point_acc_wk_vdv", "m/s^1.75", "VDV of the Wk-weighted point acceleration",
           _ev_weighted("vdv", "point_acc_wk"), needs=("point_acc_wk",), point_only=True),
    _event("event_seat_acc_wk_vdv", "m/s^1.75", "VDV of the Wk-weighted seat acceleration",
           _ev_weighted("vdv", "seat_acc_wk"), needs=("seat_acc_wk",), seat_only=True,
           car="any"),
    _event("event_compression_front", "m",
           "largest front compression in the events, at the wheel (the strut's: times "
           "its motion ratio)",
           _ev_axle("compression", 0)),
    _event("event_compression_rear", "m",
           "largest rear compression in the events, at the wheel (the strut's: times "
           "its motion ratio)",
           _ev_axle("compression", 1)),
    _event("event_extension_front", "m",
           "largest front extension in the events, at the wheel (the strut's: times "
           "its motion ratio)",
           _ev_axle("extension", 0)),
    _event("event_extension_rear", "m",
           "largest rear extension in the events, at the wheel (the strut's: times "
           "its motion ratio)",
           _ev_axle("extension", 1)),
    _event("event_wheel_load_min_front", "N",
           "smallest front wheel load in the events (static + dynamic; below 0: lift-off)",
           _ev_wheel(0), worst="min"),
    _event("event_wheel_load_min_rear", "N",
           "smallest rear wheel load in the events (static + dynamic; below 0: lift-off)",
           _ev_wheel(1), worst="min"),
    _event("event_unload_ratio_front", "-",
           "largest loss of front wheel load in the events over the static wheel load "
           "(above 1: lift-off; <= 1 states 'no lift-off')", _ev_unload(0)),
    _event("event_unload_ratio_rear", "-",
           "largest loss of rear wheel load in the events over the static wheel load "
           "(above 1: lift-off; <= 1 states 'no lift-off')", _ev_unload(1)),
    *(_event(f"event_compression_{c}", "m", f"largest {CORNER_WORDS[c]} compression in the "
             "events, at the wheel", _ev_axle("compression", i), car="full")
      for i, c in enumerate(CORNERS)),
    *(_event(f"event_extension_{c}", "m", f"largest {CORNER_WORDS[c]} extension in the "
             "events, at the wheel", _ev_axle("extension", i), car="full")
      for i, c in enumerate(CORNERS)),
    *(_event(f"event_wheel_load_min_{c}", "N", f"smallest {CORNER_WORDS[c]} wheel load in the "
             "events (static + dynamic; below 0: lift-off)", _ev_wheel(i), worst="min",
             car="full") for i, c in enumerate(CORNERS)),
    *(_event(f"event_unload_ratio_{c}", "-", f"largest loss of {CORNER_WORDS[c]} wheel load "
             "in the events over the static wheel load (above 1: lift-off)", _ev_unload(i),
             car="full") for i, c in enumerate(CORNERS)),
    _event("event_compression", "m", "largest compression in the events, at the wheel (the "
           "strut's: times its motion ratio)", _ev_axle("compression", 0), car="quarter"),
    _event("event_extension", "m", "largest extension in the events, at the wheel (the "
           "strut's: times its motion ratio)", _ev_axle("extension", 0), car="quarter"),
    _event("event_wheel_load_min", "N", "smallest wheel load in the events (static + "
           "dynamic; below 0: lift-off)", _ev_wheel(0), worst="min", car="quarter"),
    _event("event_unload_ratio", "-", "largest loss of wheel load in the events over the "
           "static wheel load (above 1: lift-off; <= 1 states 'no lift-off')", _ev_unload(0),
           car="quarter"),
    _event("event_settling_time", "s", "time to settle within 5 % of the event's peaks",
           lambda m: m.settling_time, car="any"),
)}


def _compute(o: Output) -> Callable:
    """The output's ``compute``; ValueError for one that is solved, not computed."""
    if o.compute is None:
        raise InputError(f"output {o.name!r} is solved, not computed from other values")
    return o.compute


def event_values(requested: Sequence[str], metrics: Sequence) -> np.ndarray:
    """Event outputs from the metrics of one or more road events, the worst over the events.

    The worst is the largest value, or the smallest for the outputs whose ``worst`` is
    ``"min"`` (the ``*_min`` wheel loads).

    Parameters
    ----------
    requested : sequence of str
        Names of event outputs.
    metrics : sequence of lti.event_metrics.EventMetrics
        One per road event, each for the same batch of ``N`` designs.

    Returns
    -------
    ndarray, shape (N, len(requested))
        SI units (:func:`unit`); shape ``(0, 0)`` when ``requested`` is empty.

    Raises
    ------
    ValueError
        For an unknown name or one that is not an event output.
    """
    cols = []
    for n in requested:
        o = _get(n)
        if o.kind != "event":
            raise InputError(f"output {n!r} is not an event output")
        v = np.stack([np.asarray(_compute(o)(m), dtype=float) for m in metrics], axis=1)
        cols.append(v.min(axis=1) if o.worst == "min" else v.max(axis=1))
    return np.column_stack(cols) if cols else np.zeros((0, 0))


def names(kinds: Iterable[str] = KINDS, point: float | None = None, *,
          seat: bool = False, car: str = "half") -> tuple[str, ...]:
    """Registered names of the given kinds, in registry order.

    Parameters
    ----------
    kinds : iterable of str, default KINDS
        Kinds to list, among :data:`KINDS`.
    point : float, optional
        The body point, m ahead of the CG; the point-only outputs (``point_acc_wk``,
        ``event_point_acc_wk_vdv``) are included only when it is given.
    seat : bool, default False
        Whether the car has a seat; the seat-only outputs (``seat_acc``, ``seat_acc_wk``,
        ``floor_acc_wk``, ``seat_value``, ``event_seat_acc_wk_vdv``) are included
        only then.
    car : {"half", "quarter"}, default "half"
        The vehicle model (its ``kind``): the outputs that exist for it (:attr:`Output.car`).

    Returns
    -------
    tuple of str
        The names.

    Raises
    ------
    ValueError
        For a kind that is not in :data:`KINDS`.

    Examples
    --------
    >>> names(("aggregate",))
    ('travel_max', 'travel_sum', 'tire_load_max', 'tire_load_sum')
    """
    kinds = tuple(kinds)
    bad = [k for k in kinds if k not in KINDS]
    if bad:
        raise InputError(f"kinds must be among {', '.join(KINDS)}, got {bad[0]!r}")
    return tuple(o.name for o in REGISTRY.values()
                 if o.kind in kinds and (point is not None or not o.point_only)
                 and (seat or not o.seat_only) and o.exists_on(car))


#: The model's output columns (raw kind) of a car without a seat, in order.
RAW = names(("raw",))
#: The weighted outputs of every weighted solve (the point's and the seat's come after them).
WEIGHTED = names(("weighted",))
#: The weighted acceleration of the body point.
POINT = next(n for n in names(("weighted",), point=0.0) if REGISTRY[n].point_only)
#: The outputs of a seat, in registry order (:attr:`Output.seat_only`).
SEAT = tuple(o.name for o in REGISTRY.values() if o.seat_only)


#: How each vehicle model's per-axle outputs end: ``travel_front``, ``travel_rear`` on the
#: half car, ``travel`` on a quarter car (its one strut).
AXLE_SUFFIXES = {"half": ("_front", "_rear"), "quarter": ("",),
                 "full": tuple(f"_{c}" for c in CORNERS)}


def per_axle(quantity: str, car: str = "half") -> tuple[str, ...]:
    """The outputs of one quantity on each axle of a vehicle model.

    Parameters
    ----------
    quantity : str
        The quantity, e.g. ``"travel"``, ``"tire_load_ratio"``.
    car : {"half", "quarter"}, default "half"
        The vehicle model.

    Returns
    -------
    tuple of str
        E.g. ``("travel_front", "travel_rear")``, or ``("travel",)`` on a quarter car.

    Examples
    --------
    >>> per_axle("lift_off"), per_axle("lift_off", "quarter")
    (('lift_off_front', 'lift_off_rear'), ('lift_off',))
    """
    return tuple(f"{quantity}{s}" for s in AXLE_SUFFIXES[car])


def raw_columns(seat: bool = False, car: str = "half") -> tuple[str, ...]:
    """The model's output columns: :data:`RAW`, then ``seat_acc`` for a car with a seat.

    Parameters
    ----------
    seat : bool, default False
        Whether the car has a seat (``vehicle.seat is not None``).
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's are ``body_acc``, ``travel``, ``tire_load``.

    Returns
    -------
    tuple of str
        The rows of :attr:`lti.model.HalfCarModel.C`, in order.
    """
    return names(("raw",), seat=seat, car=car)


def solved_columns(point: float | None = None, weighted: bool = True, *,
                   seat: bool = False, car: str = "half") -> tuple[str, ...]:
    """Columns of one solve: the raw outputs, then (``weighted``) the weighted ones.

    Parameters
    ----------
    point : float, optional
        The body point, m ahead of the CG; adds ``point_acc_wk`` to the weighted columns.
    weighted : bool, default True
        Whether the solve appends the ISO 2631-1 weighting filters.
    seat : bool, default False
        Whether the car has a seat: adds ``seat_acc`` to the raw columns and
        ``seat_acc_wk``, ``floor_acc_wk`` after the other weighted ones.
    car : {"half", "quarter"}, default "half"
        The vehicle model (a quarter car has no pitch and no body point).

    Returns
    -------
    tuple of str
        Column names in solve order.
    """
    if car != "half":
        point = None
    return raw_columns(seat, car) + (names(("weighted",), point, seat=seat, car=car)
                                     if weighted else ())


def weighted_of(raw: str) -> str | None:
    """The weighted output of a raw acceleration (``"body_acc"`` -> ``"body_acc_wk"``).

    Parameters
    ----------
    raw : str
        Name of a raw output.

    Returns
    -------
    str or None
        The weighted output whose ``source`` is ``raw``, or None when there is none.
    """
    return next((o.name for o in REGISTRY.values() if o.source == raw), None)


def unit(name: str) -> str:
    """SI unit of a registered output.

    Parameters
    ----------
    name : str
        A registered output name.

    Returns
    -------
    str
        The unit as printed, e.g. ``"m/s^2"``.

    Raises
    ------
    ValueError
        For an unknown name (never ``KeyError``).
    """
    return _get(name).unit


def label(name: str) -> str:
    """Short table label of a registered output.

    Parameters
    ----------
    name : str
        A registered output name.

    Returns
    -------
    str
        The output's ``short`` label, or its name when it has none.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    return _get(name).label


def _get(name: str) -> Output:
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown output {name!r}: outputs are {', '.join(REGISTRY)}") \
            from None


def check(requested: Iterable[str], point: float | None = None,
          kinds: Iterable[str] = KINDS, what: str = "output", *,
          seat: bool | None = None, car: str | None = "half") -> tuple[str, ...]:
    """Check that every requested name is a known output of ``kinds``.

    Parameters
    ----------
    requested : iterable of str
        Output names (not a single string).
    point : float, optional
        The body point, m ahead of the CG; the point-only outputs are known only with it.
    kinds : iterable of str, default KINDS
        The kinds accepted, among :data:`KINDS`.
    what : str, default 'output'
        What the names are, in error messages (e.g. ``"objective"``).
    seat : bool or None, default None
        Whether the car has a seat: False refuses the seat-only outputs, True accepts
        them; None (the car not known yet, as at a command line) accepts them, for the
        verb that knows the car to check again.
    car : {"half", "quarter"} or None, default "half"
        The vehicle model: another model's outputs are refused, saying whose they are;
        None (the car not known yet) accepts every model's, for the verb that knows the
        car to check again.

    Returns
    -------
    tuple of str
        ``requested`` as a tuple.

    Raises
    ------
    TypeError
        If ``requested`` is a string or holds a name that is not a string.
    ValueError
        Naming the first unknown name (with the hint that ``point_acc_wk`` needs a point,
        or that a seat output needs a seat), or for a kind not in :data:`KINDS`.
    """
    if isinstance(requested, str):
        raise InputTypeError(f"{what}s must be a sequence of names, got the string {requested!r}")
    requested = tuple(requested)
    cars = tuple(dict.fromkeys(AXLE_SUFFIXES)) if car is None else (car,)
    known = tuple(dict.fromkeys(n for c in cars
                                for n in names(kinds, point, seat=seat is not False, car=c)))
    for n in requested:
        if not isinstance(n, str):
            raise InputTypeError(f"{what} names must be strings, got {n!r}")
        if n not in known:
            other = REGISTRY[n].car if n in REGISTRY and car is not None else "any"
            hint = (f" ({n} is an output of the {' and the '.join(other.split())} car, "
                    f"not of the {car} car)" if other != "any" and car not in other.split()
                    else
                    " (point_acc_wk needs a point)" if n in REGISTRY and
                    REGISTRY[n].point_only else
                    f" ({n} needs a car with a seat: a [seat] table in the vehicle file, on "
                    "every load)" if n in REGISTRY and REGISTRY[n].seat_only else "")
            raise InputError(f"unknown {what} {n[:80]!r}: {what}s are {', '.join(known)}{hint}")
    return requested


def base_columns(requested: Sequence[str], point: float | None = None, *,
                 seat: bool = False, car: str = "half") -> tuple[str, ...]:
    """The solved columns that ``requested`` needs, in solve order.

    Parameters
    ----------
    requested : sequence of str
        Output names of any kind.
    point : float, optional
        The body point, m ahead of the CG; without it ``point_acc_wk`` is not needed
        (``comfort_av`` then uses the CG's acceleration).
    seat : bool, default False
        Whether the car has a seat (the seat's columns are solved only then).
    car : {"half", "quarter"}, default "half"
        The vehicle model.

    Returns
    -------
    tuple of str
        The raw and weighted columns that ``requested`` is computed from.

    Raises
    ------
    ValueError
        For an unknown name.

    Examples
    --------
    >>> base_columns(["comfort_av", "travel_max"])
    ('travel_front', 'travel_rear', 'body_acc_wk', 'pitch_acc_we')
    """
    need: set[str] = set()

    def add(n):
        o = _get(n)
        if o.kind in ("raw", "weighted"):
            need.add(n)
        for m in o.needs:
            if m != POINT or point is not None:
                add(m)

    for n in requested:
        add(n)
    return tuple(n for n in solved_columns(point, seat=seat, car=car) if n in need)


def needs_weighting(requested: Sequence[str], point: float | None = None, *,
                    seat: bool = False, car: str = "half") -> bool:
    """Whether any of ``requested`` needs the weighting filters.

    Parameters
    ----------
    requested : sequence of str
        Output names of any kind.
    point : float, optional
        The body point, m ahead of the CG.
    seat : bool, default False
        Whether the car has a seat.
    car : {"half", "quarter"}, default "half"
        The vehicle model.

    Returns
    -------
    bool
        True when a weighted column is among :func:`base_columns`.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    return any(REGISTRY[n].kind == "weighted"
               for n in base_columns(requested, point, seat=seat, car=car))


def derive(values: np.ndarray, columns: Sequence[str], requested: Sequence[str],
           context: Context = Context()) -> np.ndarray:
    """The ``requested`` outputs from solved ``values`` whose columns are ``columns``.

    Parameters
    ----------
    values : ndarray, shape (N, len(columns))
        Solved RMS (or any statistic that the derived outputs combine the same way).
    columns : sequence of str
        Names of the columns of ``values``.
    requested : sequence of str
        Output names: solved columns, or derived and aggregate outputs computed from them.
    context : Context, optional
        The car and the body point, for the outputs that need them.

    Returns
    -------
    ndarray, shape (N, len(requested))
        The outputs, SI units (:func:`unit`).

    Raises
    ------
    ValueError
        For an unknown name, a static, modal or event output, a solved output missing from
        ``columns``, or a ratio to the wheel load without ``context.vehicle``.

    Examples
    --------
    >>> cols = ("travel_front", "travel_rear", "tire_load_front", "tire_load_rear")
    >>> derive([[0.01, 0.02, 300.0, 500.0]], cols, ["travel_max", "tire_load_sum"])
    array([[2.e-02, 8.e+02]])
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    cols = {n: values[:, i] for i, n in enumerate(columns)}

    def get(n):
        if n not in cols:
            o = _get(n)
            if o.kind == "static":
                raise InputError(f"output {n!r} is static (it follows from the element values "
                                 "and the car, not from the solve): use static_values")
            if o.kind == "modal":
                raise InputError(f"output {n!r} is modal (it follows from the eigenvalues of "
                                 "the design's model, not from the solve): use modal_values")
            if o.kind == "event":
                raise InputError(f"output {n!r} is a road-event output (from the transient, "
                                 "not from the random-road solve): use event_values")
            if o.compute is None:
                raise InputError(f"output {n!r} was not solved (columns: {', '.join(columns)})")
            car = "half" if context.vehicle is None else context.vehicle.kind
            with np.errstate(invalid="ignore", over="ignore"):  # needs of another car: none
                cols[n] = np.asarray(o.compute({m: get(m) for m in o.needs
                                                if (m != POINT or context.point is not None)
                                                and REGISTRY[m].exists_on(car)},
                                               context), dtype=float)
        return cols[n]

    if not len(requested):
        return np.zeros((values.shape[0], 0))
    return np.column_stack([get(n) for n in requested])


def static_values(requested: Sequence[str], vehicle: HalfCar, designs: Suspension) -> np.ndarray:
    """The ``requested`` static outputs of a batch of designs.

    The entry point of the ``static`` kind (:func:`derive` works on solved RMS columns):
    the outputs follow from the element values and the car (:mod:`lti.static`).

    Parameters
    ----------
    requested : sequence of str
        Names of static outputs.
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.

    Returns
    -------
    ndarray, shape (N, len(requested))
        SI units (N/m, m, rad/s); a sag is ``inf`` for a strut without static stiffness.

    Raises
    ------
    TypeError
        If ``requested`` is a string, or for designs of the wrong type (:mod:`lti.static`).
    ValueError
        For a name that is not a static output, or invalid designs (:mod:`lti.static`).
    """
    from .static import static_response_batch  # lazy: keeps the registry free of imports

    requested = check(requested, kinds=("static",), what="static output", car=vehicle.kind)
    static = static_response_batch(vehicle, designs)
    if not requested:
        return np.zeros((static.stiffness.shape[0], 0))
    return np.column_stack([_compute(REGISTRY[n])(static) for n in requested])


def modal_values(requested: Sequence[str], body: Any) -> np.ndarray:
    """The ``requested`` modal outputs of a batch of designs from their body modes.

    The entry point of the ``modal`` kind, as :func:`event_values` is of the event kind:
    ``body`` is the :class:`lti.modes.BodyModes` of the batch
    (:func:`lti.modes.body_modes_batch`, one batched eigen-decomposition, computed by the
    caller only when a modal output is requested).

    Parameters
    ----------
    requested : sequence of str
        Names of modal outputs.
    body : lti.modes.BodyModes
        The body's bounce and pitch modes of ``N`` designs.

    Returns
    -------
    ndarray, shape (N, len(requested))
        Frequencies in Hz, damping ratios dimensionless; shape ``(N, 0)`` when
        ``requested`` is empty.

    Raises
    ------
    TypeError
        If ``requested`` is a string.
    ValueError
        For a name that is not a modal output.
    """
    requested = check(requested, kinds=("modal",), what="modal output")
    if not requested:
        return np.zeros((body.omega.shape[0], 0))
    return np.column_stack([_compute(REGISTRY[n])(body) for n in requested])
