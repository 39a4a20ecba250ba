"""The fluid-inerter car (half, quarter or full): the node-level model of :mod:`lti.nodal`
plus each inerter's fluid parameters (:class:`FluidNodeModel`, :func:`build_fluid_model`;
the linear core's own state space of the same car is :func:`lti.model.build_model`).

The linear part, including each fluid inerter's parasitic damping ``c2`` stamped in
parallel with its inerter, is :func:`lti.nodal.nodal_model`; the nonlinear part ``c1 v|v| +
f0 sgn v`` acts through the inerter ports ``Bf``, ``Cv`` (:mod:`.simulator`,
:mod:`.linearise`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.nodal import NodalModel, elements_of, nodal_model, observable_basis
from lti.norm import augment_arrays, delayed_covariance, two_inputs
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .fluid_inerter import FluidParams

__all__ = ["half_car_only", "output_rows", "FluidNodeModel", "build_fluid_model", "elements_of",
           "observable_basis", "inerter_velocity_ratio"]


@dataclass(frozen=True)
class FluidNodeModel(NodalModel):
    """:class:`lti.nodal.NodalModel` with the fluid parameters of each inerter.

    The reduced linear model ``x' = A x + E z_w + Bf F``, ``y = C x + D z_w + Df F``,
    ``v = Cv x``, in which ``F`` are the nonlinear parts ``c1 v|v| + f0 sgn v`` of the
    inerters' forces (``c2`` is already in ``A``).  Built by :func:`build_fluid_model`.

    Attributes
    ----------
    A : (n, n) ndarray
        State matrix, 1/s.
    E : (n, 2) ndarray
        Road elevation inputs (front, rear), m.
    C : (6, n) ndarray
        State to outputs of :data:`lti.model.OUTPUTS`.
    D : (6, 2) ndarray
        Road elevation to outputs.
    Bf : (n, m) ndarray
        Effect of the force pair across each of the m inerters (N), positive when it
        resists the inerter's extension.
    Cv : (m, n) ndarray
        Relative velocity across each inerter, m/s.
    inerters : tuple of (axle, name, b)
        The m inerters: axle ``"front"``/``"rear"``, element name and inertance, kg.
    W : (n, n) ndarray
        Energy matrix: ``1/2 x^T W x`` is the stored (kinetic + spring) energy, J.
    Df : (6, m) ndarray
        Direct feed of the port forces into the outputs (body and pitch acceleration).
    fluid : tuple of FluidParams
        One per inerter, in the order of :attr:`inerters`.
    corners : tuple of str
        A full car's: each inerter's corner (``"fl"`` ... ``"rr"``; an axle's inerter is
        on both of its corners, with the axle's fluid parameters); empty otherwise.  A full
        car's model has its four road inputs (``E``, ``D``: fl, fr, rl, rr) and its eleven
        raw outputs (``C``, ``D``, ``Df``: :attr:`lti.full_car.FullCar.outputs`).
    """

    fluid: tuple = ()


def _fluid_of(fluid, axle, name) -> FluidParams:
    if isinstance(fluid, dict):
        return fluid.get((axle, name), FluidParams())
    return fluid or FluidParams()


def output_rows(vehicle: HalfCar) -> dict[str, int]:
    """Where each output of the car is in the node model's six output rows.

    The model keeps the half car's six rows (:data:`lti.model.OUTPUTS`) for a half and a
    quarter car, so the simulator's sums and samples have one layout; a quarter car's
    ``body_acc``, ``travel`` and ``tire_load`` are rows 0, 2 and 4 (the others zero).  A
    full car's are its eleven raw outputs, in order.

    Parameters
    ----------
    vehicle : HalfCar or lti.quarter_car.QuarterCar
        The car.

    Returns
    -------
    dict of str to int
        ``{output name: row}``, in the car's output order.
    """
    names = outputs.raw_columns(car=vehicle.kind)
    if vehicle.kind == "quarter":
        return dict(zip(names, (0, 2, 4)))
    return dict(zip(names, range(len(names))))


def half_car_only(vehicle: HalfCar) -> None:
    """Refuse a vehicle model other than the half car on a nonlinear path that is its alone.

    The device design, events and asymmetric dampers (and, on a quarter car, the
    linearisation).

    Parameters
    ----------
    vehicle : HalfCar, lti.quarter_car.QuarterCar or lti.full_car.FullCar
        The car.

    Raises
    ------
    lti.errors.InputError
        For a quarter or a full car, naming what does take it.
    """
    if vehicle.kind == "full":
        raise InputError("the fluid inerter's device design and asymmetric dampers are the "
                         "half and the quarter car's so far: a full car takes the linear "
                         "analysis and its fluid inerters' linearisation (check and optimize "
                         "with fluid inerters), simulation (simulate) and events (event with "
                         "fluid inerters)")
    if vehicle.kind != "half":
        raise InputError(f"the fluid inerter's linearisation, device design and events, and "
                         f"asymmetric dampers, are the half car's so far: a {vehicle.kind} car "
                         "takes the linear analysis and the simulation of its fluid inerters "
                         "(halfcar simulate)")


def build_fluid_model(vehicle: HalfCar, suspension: Suspension,
                      fluid: FluidParams | dict | None = None) -> FluidNodeModel:
    """Assemble and reduce the node-level model with fluid inerters.

    Parameters
    ----------
    vehicle : HalfCar, lti.quarter_car.QuarterCar or lti.full_car.FullCar
        The vehicle; a full car's model puts each axle's strut on both of its corners
        (one port per corner's inerter, :attr:`FluidNodeModel.corners`) with its anti-roll
        networks, the vehicle's and the design's (their rotary inerters ideal).
    suspension : Suspension
        One design.
    fluid : FluidParams, or dict mapping ``(axle, inerter name)`` to FluidParams, optional
        Parasitic terms of the inerters (the same for all when a single FluidParams;
        inerters missing from a dict, and all with None, are ideal).  ``c2`` is stamped as
        a damper in parallel with the inerter.

    Returns
    -------
    FluidNodeModel
        The reduced model and each inerter's fluid parameters.

    Raises
    ------
    ValueError
        If ``fluid`` is a dict with a key that is not an inerter of the design, or the car
        has tyre damping or a seat (not in this model).  A quarter car's model reads its
        one strut, the design's front one.
    """
    struts = tuple(zip(vehicle.axles, (suspension.front, suspension.rear)))
    if vehicle.seat is not None:  # its outputs (seat_acc, 7 rows) are not in this model
        raise InputError("the nonlinear model (the fluid inerter's simulation, "
                         "linearisation and events) has no seat: give a car without [seat] "
                         "(the seat's outputs are the linear model's: check, optimize, "
                         "sweep, event)")
    for axle, ct in zip(vehicle.axles, vehicle.tire_dampings):
        if ct > 0:  # its state is x - F z_w (HalfCar.tire_road_velocity): Cv x is not v
            key = f"{axle}_tire_damping" if vehicle.kind != "quarter" else "tire_damping"
            raise InputError(f"{key} must be 0 for the nonlinear model (the "
                             "fluid inerter's simulation and linearisation leave tyre "
                             f"damping out), got {ct:g} N s/m")
    if isinstance(fluid, dict):
        if vehicle.kind != "half":  # the design's rear strut is not a quarter car's
            fluid = {k: v for k, v in fluid.items() if k[0] in vehicle.axles}
        names = {(ax, n) for ax, s in struts for n in s.network.inerters}
        unknown = sorted(set(fluid) - names)
        if unknown:
            raise InputError(f"fluid is given for {unknown[0]!r}, but the design has no such "
                             f"inerter (it has {sorted(names) or 'none'})")
    inerters = [(ax, n) for ax, s in struts for n in s.network.inerters]
    params = {key: _fluid_of(fluid, *key) for key in inerters}
    m = nodal_model(vehicle, suspension.front, suspension.rear,
                    {k: p.c2 for k, p in params.items()}, anti_roll=suspension.anti_roll)
    if vehicle.kind == "full":  # four road inputs, the full car's eleven rows
        return FluidNodeModel(A=m.A, E=m.E, C=m.C, D=m.D, Bf=m.Bf, Cv=m.Cv,
                              inerters=m.inerters, W=m.W, Df=m.Df, corners=m.corners,
                              fluid=tuple(params[(ax, n)] for ax, n, _ in m.inerters))
    E, C, D = two_inputs(m.C, m.D, E=m.E)  # a quarter car's second input is zero
    Df = m.Df
    if vehicle.kind != "half":  # the half car's six rows (output_rows)
        rows = list(output_rows(vehicle).values())
        C6, D6, Df6 = (np.zeros((6, x.shape[1])) for x in (C, D, Df))
        C6[rows], D6[rows], Df6[rows] = C, D, Df
        C, D, Df = C6, D6, Df6
    return FluidNodeModel(A=m.A, E=E, C=C, D=D, Bf=m.Bf, Cv=m.Cv, inerters=m.inerters,
                          W=m.W, Df=Df,
                          fluid=tuple(params[(ax, n)] for ax, n, _ in m.inerters))


def inerter_velocity_ratio(vehicle: HalfCar, suspension: Suspension,
                           fluid: FluidParams | dict | None, road: Road,
                           speed: float) -> np.ndarray:
    """RMS relative velocity across each inerter over its strut's, linear model (exact).

    The nonlinear terms are dropped (``c1 = f0 = 0``) and ``c2`` kept, so this shows what
    the parasitic damping alone does to the inerter's motion.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension
        One design.
    fluid : FluidParams, dict or None
        As for :func:`build_fluid_model`; only ``c2`` is used.
    road : Road
        The random road profile (ISO 8608 class).
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    ndarray, shape (m,)
        One ratio per inerter, in the order of :attr:`FluidNodeModel.inerters`
        (dimensionless).
    """
    if isinstance(fluid, dict):
        fluid = {k: FluidParams(c2=p.c2) for k, p in fluid.items()}
    elif fluid is not None:
        fluid = FluidParams(c2=fluid.c2)
    m = build_fluid_model(vehicle, suspension, fluid)
    # strut relative velocity = derivative of the travel outputs
    rows = np.vstack([m.Cv, m.C[2:4] @ m.A])
    feed = np.vstack([np.zeros((m.Cv.shape[0], 2)), m.C[2:4] @ m.E])
    A, B1, B2, Cy = augment_arrays(m.A, m.E, rows, feed, road, speed)
    T = observable_basis(A, Cy)
    P = delayed_covariance(T @ A @ T.T, T @ B1, T @ B2, road.delay(vehicle.wheelbase, speed))
    var = np.diag(Cy @ T.T @ P @ T @ Cy.T)
    axle = np.array([0 if ax == "front" else 1 for ax, _, _ in m.inerters], dtype=int)
    k = m.Cv.shape[0]
    return np.sqrt(var[:k] / var[k:][axle])
