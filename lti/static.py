"""The car at rest on its struts: static stiffness, loads, sag, ride rate and the springs-only
ride-frequency estimate per axle.

These are the quantities a suspension engineer looks at first.  They follow from the
element values and the car alone (no road):

* the static stiffness ``k0 = lim_{s->0} s Y(s)`` of each strut (N/m,
  :meth:`lti.network.Network.static_stiffness`: dampers and inerters carry no static load);
* the static strut load (N, :attr:`lti.vehicle.HalfCar.strut_loads`, the share of the body
  weight the strut carries) and wheel load (N, :attr:`lti.vehicle.HalfCar.wheel_loads`,
  the strut load plus the unsprung weight);
* the wheel rate ``k_w = r^2 k0`` (N/m) with the motion ratio ``r`` of
  :class:`lti.vehicle.HalfCar` (``r^2 k0 k_m/(k0 + k_m)`` with a top mount ``k_m`` in
  series): the static stiffness the wheel feels;
* the sag at the wheel, the body's corner load over ``k_w`` (m; ``strut load / k0`` for a
  strut at the wheel), the static drop of the body under its weight from the unloaded
  strut (``inf`` when ``k0 = 0``: the strut cannot carry the car), and the strut's own
  compression ``strut load / k0`` (``r`` times the sag at the wheel without a mount; the
  strut load is the corner load over ``r``);
* the ride rate ``k_ride = k_w k_t / (k_w + k_t)`` (N/m), the wheel rate and the tyre in
  series: the vertical stiffness of the corner under the body;
* the springs-only ride-frequency estimate ``omega = sqrt(k_ride / m_corner)`` (rad/s; Hz
  at the command line), with the corner mass ``m_corner`` of
  :attr:`lti.vehicle.HalfCar.corner_masses` (the body mass the strut carries), ``0`` when
  ``k0 = 0``.  It is the uncoupled single-corner estimate of the body mode with the springs
  alone: an inerter adds effective mass (and a damper damping) that it leaves out, so the
  body's real bounce and pitch modes can lie well below it (S1: bounce 0.630 Hz against a
  front estimate of 0.808 Hz).  The body's modes are :func:`lti.modes.body_modes_batch`
  (the outputs ``bounce_frequency``, ``pitch_frequency`` ... of :mod:`lti.outputs`).

Every field is an array whose last axis is the axle, :data:`AXLES` = (front, rear).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .suspension import Suspension, as_suspension
from .vehicle import HalfCar

__all__ = ["StaticResponse", "static_response", "static_response_batch", "static_json",
           "static_lines", "AXLES"]

#: The axles, in the order of the last axis of every :class:`StaticResponse` field.
AXLES = ("front", "rear")


@dataclass(frozen=True)
class StaticResponse:
    """Static quantities of one design (fields shape (2,)) or a batch (fields (N, 2)).

    The last axis is the axle, :data:`AXLES` = (front, rear).

    Attributes
    ----------
    stiffness : ndarray
        Static stiffness ``k0`` of each strut, N/m (0 without a spring path).
    strut_load : ndarray
        Static strut load, N.
    wheel_load : ndarray
        Static wheel (tyre) load, N.
    sag : ndarray
        The sag at the wheel, the body's corner load over the wheel rate, m (``inf`` for
        ``k0 = 0``); ``strut_load / stiffness`` for a strut at the wheel (motion ratio 1,
        rigid mount).
    ride_stiffness : ndarray
        The ride rate ``k_w k_t / (k_w + k_t)``, the wheel rate and the tyre in series, N/m.
    omega : ndarray
        The springs-only ride-frequency estimate ``sqrt(ride_stiffness / corner mass)``,
        rad/s (inerters and dampers left out: not the body's mode); in Hz
        :attr:`ride_frequency_hz`.
    wheel_rate : ndarray
        The static stiffness at the wheel, ``k_w = r^2 k0`` (``r`` the motion ratio; with a
        top mount of stiffness ``k_m``, ``r^2 k0 k_m / (k0 + k_m)``), N/m.
    strut_sag : ndarray
        The strut's own static compression ``strut_load / k0``, m: ``r`` times the sag at
        the wheel without a mount (the mount's compression is left out of it).
    """

    stiffness: np.ndarray
    strut_load: np.ndarray
    wheel_load: np.ndarray
    sag: np.ndarray
    ride_stiffness: np.ndarray
    omega: np.ndarray
    wheel_rate: np.ndarray
    strut_sag: np.ndarray

    @property
    def ride_frequency_hz(self) -> np.ndarray:
        """The springs-only ride-frequency estimate ``omega / 2 pi``, Hz.

        It is the output ``ride_frequency_front``/``_rear`` and the JSON's
        ``ride_frequency``.
        """
        return self.omega / (2 * np.pi)


def _response(vehicle: HalfCar, k0: np.ndarray) -> StaticResponse:
    """The static quantities from the struts' static stiffness ``k0`` (..., 2), N/m (a
    quarter car's one strut: (..., 1))."""
    from .quarter_car import check_vehicle  # lazy: a vehicle model beside the half car

    check_vehicle(vehicle)
    k0 = k0[..., :len(vehicle.axles)]
    kt = vehicle.tire_stiffnesses
    load = np.broadcast_to(vehicle.strut_loads, k0.shape)
    mounts = [vehicle.top_mount(ax) for ax in vehicle.axles]
    with np.errstate(divide="ignore"):  # k0 = 0: no static path, sag inf, ride rate 0
        strut = k0 if not any(mounts) else 1.0 / (1.0 / k0 + np.array(
            [1.0 / m[0] if m else 0.0 for m in mounts]))  # the mount in series
        rate = strut * vehicle.motion_ratios ** 2
        sag = vehicle.corner_loads / rate
        ride = 1.0 / (1.0 / rate + 1.0 / kt)
        strut_sag = load / k0
    return StaticResponse(stiffness=k0, strut_load=load.copy(),
                          wheel_load=np.broadcast_to(vehicle.wheel_loads, k0.shape).copy(),
                          sag=sag, ride_stiffness=ride,
                          omega=np.sqrt(ride / vehicle.corner_masses),
                          wheel_rate=rate, strut_sag=strut_sag)


def static_response(vehicle: HalfCar, suspension: Suspension | str) -> StaticResponse:
    """Static stiffness, loads, sag, ride rate and springs-only ride frequency of one design.

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``, or a
        preset's name for its Table 3 values.

    Returns
    -------
    StaticResponse
        Fields of shape (2,): front, rear.

    Raises
    ------
    TypeError
        If ``vehicle`` is not a HalfCar or ``suspension`` is not a Suspension.
    ValueError
        If ``suspension`` is a batch (:func:`static_response_batch` takes one).

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> values = {"k": 22000.0, "c": 1500.0}
    >>> r = static_response(HalfCar(), Suspension("k | c", front=values, rear=values))
    >>> np.round(r.sag * 1e3, 1)  # front, rear sag, mm
    array([164.8, 142.8])
    >>> np.round(r.ride_frequency_hz, 3)  # springs-only estimate, Hz
    array([1.165, 1.252])
    """
    suspension = as_suspension(suspension)
    k0 = np.array([s.network.static_stiffness(s.as_dict())
                   for s in (suspension.front, suspension.rear)])
    return _response(vehicle, k0)


def static_response_batch(vehicle: HalfCar, designs: Suspension) -> StaticResponse:
    """Static stiffness, loads, sag, ride rate and springs-only ride frequency of a batch.

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.

    Returns
    -------
    StaticResponse
        Fields of shape (N, 2): front, rear.

    Raises
    ------
    TypeError
        For a vehicle that is not a HalfCar, a network that is not a Network or string, or
        values that are not arrays of numbers.
    ValueError
        For a malformed network, a wrong shape, a value that is not positive and finite, or
        different numbers of front and rear designs.
    """
    fnet, fp, rnet, rp = as_suspension(designs).arrays()
    return _response(vehicle, np.stack([fnet.static_stiffness(fp), rnet.static_stiffness(rp)],
                                       axis=-1))


def static_json(static: StaticResponse, vehicle: object = None) -> dict:
    """The static quantities of one design on one car, per axle, as every command's JSON.

    Parameters
    ----------
    static : StaticResponse
        Of one design (:func:`static_response`; rad/s inside).
    vehicle : FullCar, optional
        A full car's: the quantities per corner (``fl`` ... ``rr``, each its axle's: the car
        is left-right symmetric with its CG on the centreline).

    Returns
    -------
    dict
        ``{"front": {"stiffness", "strut_load", "wheel_load", "sag", "ride_frequency",
        "wheel_rate", "strut_sag"}, "rear": ...}``: N/m, N, N, m, Hz (Hz at this edge), N/m
        and m; a full car's keyed ``fl``, ``fr``, ``rl``, ``rr``.
    """
    if getattr(vehicle, "kind", None) == "full":
        axles = static_json(static)
        return {c: dict(axles[AXLES[a]]) for c, a in zip(vehicle.corners,  # type: ignore
                                                          vehicle.corner_axles)}  # type: ignore
    return {ax: {"stiffness": float(static.stiffness[i]),
                 "strut_load": float(static.strut_load[i]),
                 "wheel_load": float(static.wheel_load[i]), "sag": float(static.sag[i]),
                 "ride_frequency": float(static.omega[i]) / (2 * math.pi),
                 "wheel_rate": float(static.wheel_rate[i]),
                 "strut_sag": float(static.strut_sag[i])}
            for i, ax in enumerate(AXLES[:len(static.stiffness)])}


def static_lines(static: Mapping) -> list[str]:
    """One line of text per axle: static stiffness, strut load, sag, ride frequency.

    The ride frequency is the springs-only estimate; the text's units are N/m, N, mm and Hz.

    Parameters
    ----------
    static : mapping
        :func:`static_json`'s dictionary.

    Returns
    -------
    list of str
    """
    return [f"static{f' {ax:<5}' if len(static) > 1 else ''}: stiffness "
            f"{v['stiffness']:.5g} N/m, strut load "
            f"{v['strut_load']:.4g} N, sag {v['sag'] * 1e3:.4g} mm, springs-only ride "
            f"frequency {v['ride_frequency']:.3g} Hz" + _installed(v) for ax, v in static.items()]


def _installed(v: Mapping) -> str:
    """The wheel rate and the strut's own sag, when they differ from the strut's (a motion
    ratio or a top mount)."""
    rate, sag = v.get("wheel_rate", v["stiffness"]), v.get("strut_sag", v["sag"])
    if rate == v["stiffness"] and sag == v["sag"]:
        return ""
    return (f"; wheel rate {rate:.5g} N/m (the sag is at the wheel; the strut itself "
            f"compresses {sag * 1e3:.4g} mm)")
